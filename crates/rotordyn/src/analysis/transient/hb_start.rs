//! The start of a run on a harmonic-balance periodic orbit: the state q(0), q̇(0) of the
//! orbit that [`crate::analysis::hb`] finds at the run's constant speed, on every coordinate.

use serde::Serialize;

use crate::analysis::hb::{
    self, FeExcitation, FeHb, HbForce, HbOptions, HbSystem, LinearMatrices, OrbitPoint,
    OrbitSummary,
};
use crate::assembly::{Rotor, RotorSystem};
use crate::elements::nonlinear::NonlinearElement;
use crate::error::{Error, Result};
use crate::integrate::SpeedProfile;
use crate::model::loads::HarmonicForce;

/// The harmonic-balance solution a run starts from, for the report.
#[derive(Debug, Clone, Serialize)]
pub struct HbStart {
    /// Rotor speed of the orbit, rad/s.
    pub speed_rad_s: f64,
    /// Harmonics H of the solution.
    pub harmonics: usize,
    /// ‖R‖∞ over the force scale at the solution.
    pub residual: f64,
    /// Energy share of the top harmonics (truncation estimate).
    pub truncation: f64,
    /// The orbits of the recorded nodes by harmonic balance.
    pub orbits: Vec<OrbitSummary>,
}

/// The finite-element rotor of the harmonic balance, reporting every coordinate as half of
/// an orbit point so the solution's harmonics come out on all of them.
struct AllCoordinates<'a> {
    inner: &'a FeHb,
    points: Vec<OrbitPoint>,
}

impl HbSystem for AllCoordinates<'_> {
    fn dim(&self) -> usize {
        self.inner.dim()
    }
    fn linear(&self, speed: f64) -> Result<LinearMatrices> {
        self.inner.linear(speed)
    }
    fn nonlinear(&self) -> &[Box<dyn NonlinearElement>] {
        self.inner.nonlinear()
    }
    fn coordinate(&self, dof: usize) -> Option<usize> {
        self.inner.coordinate(dof)
    }
    fn excitations(&self, speed: f64) -> Result<Vec<hb::Excitation>> {
        self.inner.excitations(speed)
    }
    fn orbit_points(&self) -> Vec<OrbitPoint> {
        self.points.clone()
    }
}

/// Value and time derivative at t = 0 of block-layout harmonics [a₀, a₁, b₁, …] of base
/// frequency `omega`: a₀ + Σ a_k and Σ k ω b_k.
fn at_zero(c: &[f64], omega: f64) -> (f64, f64) {
    let h = (c.len() - 1) / 2;
    let q = c[0] + (1..=h).map(|k| c[2 * k - 1]).sum::<f64>();
    let v = (1..=h).map(|k| k as f64 * omega * c[2 * k]).sum::<f64>();
    (q, v)
}

/// Refuses a harmonic-balance start where it does not apply, naming why.
pub(crate) fn check_applies(rotor: &Rotor, speed: &SpeedProfile) -> Result<f64> {
    let why = match rotor {
        Rotor::Fe { .. } => None,
        Rotor::BladedFe { .. } => Some("a finite-element rotor with blade rows"),
        Rotor::Lumped { .. } => Some("the lumped blade–rotor–bearing model"),
    };
    if let Some(what) = why {
        return Err(Error::Argument(format!(
            "transient: --from-hb: this model is {what}; its equations are periodic in the \
             rotor angle (blades in the rotating frame), which the harmonic balance does not \
             model: it applies to finite-element rotors without blade rows. Start from rest \
             or from a state file (--initial)"
        )));
    }
    speed.constant_speed().ok_or_else(|| {
        Error::Argument(
            "transient: --from-hb needs a constant --speed: the orbit is periodic at one speed, \
             a run-up or speed profile has none"
                .into(),
        )
    })
}

/// The state at t = 0 of the harmonic-balance orbit of `sys` (a finite-element rotor with
/// nonlinear elements `nl`) at the constant speed of `speed` under the unbalances, gravity
/// and harmonic forces of the run, as (global DOF, q, v) triples of the DOFs the harmonic
/// balance keeps (the others are 0), with the orbits of `nodes`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hb_state(
    sys: &RotorSystem,
    nl: Vec<Box<dyn NonlinearElement>>,
    w: f64,
    unbalances: &[crate::analysis::unbalance::Unbalance],
    gravity: bool,
    harmonics: &[HarmonicForce],
    nodes: &[usize],
    opts: &HbOptions,
) -> Result<(Vec<(usize, f64, f64)>, HbStart)> {
    let forces = harmonics
        .iter()
        .map(|h| HbForce {
            node: h.node,
            dof: h.dof,
            amplitude: h.amplitude,
            order: h.frequency_rad_s / w,
            phase_deg: h.phase_deg,
        })
        .collect();
    let exc = FeExcitation {
        unbalances: unbalances.to_vec(),
        gravity,
        forces,
    };
    let fail = |e: Error| Error::Argument(format!("transient: --from-hb: {e}"));
    let fe = FeHb::new(sys, nl, &exc, nodes).map_err(fail)?;
    let mut points = fe.orbit_points();
    let n_named = points.len();
    let n = fe.dim();
    for i in (0..n).step_by(2) {
        points.push(OrbitPoint {
            node: 0,
            label: format!("coordinate {i}"),
            x: i,
            y: (i + 1).min(n - 1),
        });
    }
    let all = AllCoordinates { inner: &fe, points };
    let p = hb::solve(&all, w, opts, None).map_err(|e| {
        Error::Argument(format!(
            "transient: --from-hb: no harmonic-balance orbit at {w} rad/s: {e}"
        ))
    })?;
    let omega = w / opts.subharmonic as f64;
    let mut state = Vec::with_capacity(n);
    for (j, o) in p.orbits[n_named..].iter().enumerate() {
        for (c, i) in [(&o.x, 2 * j), (&o.y, 2 * j + 1)] {
            if i < n {
                let (q, v) = at_zero(c, omega);
                state.push((fe.kept()[i], q, v));
            }
        }
    }
    let info = HbStart {
        speed_rad_s: w,
        harmonics: opts.harmonics,
        residual: p.residual,
        truncation: p.truncation,
        orbits: p.orbits[..n_named].to_vec(),
    };
    Ok((state, info))
}

#[cfg(test)]
mod tests {
    #[test]
    fn value_and_rate_at_zero() {
        // 1 + 2 cos ωt + 3 sin ωt + 4 cos 2ωt + 5 sin 2ωt at t = 0: 7, rate 3ω + 10ω.
        let (q, v) = super::at_zero(&[1.0, 2.0, 3.0, 4.0, 5.0], 2.0);
        assert_eq!((q, v), (7.0, 26.0));
    }
}
