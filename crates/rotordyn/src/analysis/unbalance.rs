//! Steady-state synchronous unbalance response over a speed range, and frequency response
//! functions at a fixed speed: one complex banded solve per speed or frequency.
//!
//! Conventions: the response is q(t) = Re(X e^{iΩt}); an unbalance U (kg·m) at phase φ,
//! rotating with the spin (x toward y), applies F_x = U Ω² cos(Ωt + φ), F_y = U Ω² sin(Ωt + φ),
//! i.e. complex amplitudes F_x = U Ω² e^{iφ}, F_y = −i U Ω² e^{iφ}.

mod dynamic;
mod frf;

pub use dynamic::DynamicStiffness;
pub use frf::{frf, FrfKind, FrfResult};

use faer::c64;
use rayon::prelude::*;
use serde::Serialize;

use super::modal::node_whirl;
use crate::assembly::{Dof, RotorSystem};
use crate::error::{Error, Result};
use crate::linalg::band::BandLu;

pub use crate::model::loads::Unbalance;

/// A displacement probe: the response along a direction in the x–y plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Probe {
    /// Node it reads.
    pub node: usize,
    /// Direction from x toward y, degrees (0 = x, 90 = y).
    pub angle_deg: f64,
}

/// Options of [`unbalance_response`].
#[derive(Debug, Clone, Default)]
pub struct UnbalanceOptions {
    /// The unbalances (at least one).
    pub unbalances: Vec<Unbalance>,
    /// Rotor speeds, rad/s (finite, ≥ 0).
    pub speeds: Vec<f64>,
    /// Probes whose amplitude and phase are reported at every speed.
    pub probes: Vec<Probe>,
    /// Speed of the deflected shape, rad/s (none when `None`).
    pub shape_speed: Option<f64>,
}

/// Response of one probe over the speeds.
#[derive(Debug, Clone, Serialize)]
pub struct ProbeResponse {
    /// Node read.
    pub node: usize,
    /// Direction from x toward y, degrees.
    pub angle_deg: f64,
    /// Amplitude, zero-to-peak, m.
    pub amplitude_m_0pk: Vec<f64>,
    /// Amplitude, peak-to-peak, m.
    pub amplitude_m_pkpk: Vec<f64>,
    /// Phase lead of the response relative to the unbalance reference (angle 0 at t = 0),
    /// arg(r) in (−180, 180], degrees.
    pub phase_deg: Vec<f64>,
    /// Phase lag, −arg(r) in [0, 360), degrees.
    pub phase_lag_deg: Vec<f64>,
    /// Real part of the complex amplitude r, m.
    pub re_m: Vec<f64>,
    /// Imaginary part of the complex amplitude r, m.
    pub im_m: Vec<f64>,
}

/// Direction of an orbit relative to the spin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum OrbitWhirl {
    /// With the spin (x toward y).
    Forward,
    /// Against the spin.
    Backward,
    /// A straight line (or no motion).
    Planar,
}

/// Shape of an elliptical orbit x = Re(X e^{iΩt}), y = Re(Y e^{iΩt}).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Orbit {
    /// Major semi-axis (zero-to-peak), m.
    pub major_m_0pk: f64,
    /// Minor semi-axis (zero-to-peak), m.
    pub minor_m_0pk: f64,
    /// Angle of the major axis from x toward y, degrees in (−90, 90].
    pub major_angle_deg: f64,
    /// Whirl direction.
    pub whirl: OrbitWhirl,
}

impl Orbit {
    /// The orbit of complex amplitudes `x`, `y`.
    pub fn of(x: c64, y: c64) -> Orbit {
        let i = c64::new(0.0, 1.0);
        // x + iy = R_f e^{iΩt} + R_b e^{−iΩt}, R_f = (X + iY)/2, R_b = conj(X − iY)/2.
        let rf = (x + i * y) * 0.5;
        let rb = (x - i * y).conj() * 0.5;
        let (af, ab) = (rf.norm(), rb.norm());
        let angle = if af + ab > 0.0 {
            let mut a = 0.5 * (rf.arg() + rb.arg()).to_degrees();
            while a > 90.0 {
                a -= 180.0;
            }
            while a <= -90.0 {
                a += 180.0;
            }
            a
        } else {
            0.0
        };
        let w = node_whirl(x, y);
        Orbit {
            major_m_0pk: af + ab,
            minor_m_0pk: (af - ab).abs(),
            major_angle_deg: angle,
            whirl: if w > 0.0 {
                OrbitWhirl::Forward
            } else if w < 0.0 {
                OrbitWhirl::Backward
            } else {
                OrbitWhirl::Planar
            },
        }
    }
}

/// Orbits of one node over the speeds.
#[derive(Debug, Clone, Serialize)]
pub struct NodeOrbits {
    /// Node.
    pub node: usize,
    /// Orbit at each speed.
    pub orbits: Vec<Orbit>,
}

/// Deflected shape of the shaft at one speed.
#[derive(Debug, Clone, Serialize)]
pub struct DeflectedShape {
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Shaft node ids.
    pub nodes: Vec<usize>,
    /// Axial positions, m.
    pub z_m: Vec<f64>,
    /// Real part of X, m.
    pub x_re_m: Vec<f64>,
    /// Imaginary part of X, m.
    pub x_im_m: Vec<f64>,
    /// Real part of Y, m.
    pub y_re_m: Vec<f64>,
    /// Imaginary part of Y, m.
    pub y_im_m: Vec<f64>,
    /// Orbit at each node.
    pub orbits: Vec<Orbit>,
}

/// Result of [`unbalance_response`].
#[derive(Debug, Clone, Serialize)]
pub struct UnbalanceResult {
    /// Rotor speeds, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// The unbalances applied.
    pub unbalances: Vec<Unbalance>,
    /// Probe responses, in the order given.
    pub probes: Vec<ProbeResponse>,
    /// Orbits of every node with lateral DOFs (shaft and support nodes).
    pub nodes: Vec<NodeOrbits>,
    /// Deflected shape at the requested speed.
    pub deflected_shape: Option<DeflectedShape>,
}

fn lateral_dofs(sys: &RotorSystem, node: usize, what: &str) -> Result<[usize; 2]> {
    match (sys.dofs.get(node, Dof::X), sys.dofs.get(node, Dof::Y)) {
        (Some(x), Some(y)) => Ok([x, y]),
        _ => Err(Error::Argument(format!(
            "{what}: node {node} has no lateral DOFs (shaft nodes are 0 to {}; support nodes follow)",
            sys.dofs.n_shaft_nodes().saturating_sub(1)
        ))),
    }
}

fn check_finite(what: &str, v: f64, allowed: &str, ok: bool) -> Result<()> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(Error::Argument(format!("{what} = {v}: {allowed}")))
    }
}

/// Probe response r = X cos α + Y sin α of complex amplitudes X, Y.
pub fn probe_value(x: c64, y: c64, angle_deg: f64) -> c64 {
    let a = angle_deg.to_radians();
    x * a.cos() + y * a.sin()
}

/// Unbalance force vector at speed Ω (complex amplitudes, global DOF order).
fn force(n: usize, at: &[([usize; 2], Unbalance)], speed: f64) -> Vec<c64> {
    let mut f = vec![c64::new(0.0, 0.0); n];
    for (d, u) in at {
        let a = c64::from_polar(u.magnitude_kg_m * speed * speed, u.phase_deg.to_radians());
        f[d[0]] += a;
        f[d[1]] += c64::new(0.0, -1.0) * a;
    }
    f
}

/// Complex response vectors (global DOF order) to the unbalances at each speed; `progress`
/// receives the fraction of the speeds solved.
pub fn unbalance_vectors(
    sys: &RotorSystem,
    unbalances: &[Unbalance],
    speeds: &[f64],
    progress: &crate::analysis::Progress<'_>,
) -> Result<Vec<Vec<c64>>> {
    if unbalances.is_empty() {
        return Err(Error::Argument(
            "unbalance: no unbalance given (at least one NODE:MAGNITUDE:PHASE_DEG)".into(),
        ));
    }
    let mut at = Vec::with_capacity(unbalances.len());
    for u in unbalances {
        let d = lateral_dofs(sys, u.node, "unbalance")?;
        check_finite(
            "unbalance magnitude",
            u.magnitude_kg_m,
            "must be a finite number ≥ 0 (kg·m)",
            u.magnitude_kg_m >= 0.0,
        )?;
        check_finite(
            "unbalance phase",
            u.phase_deg,
            "must be finite (degrees)",
            true,
        )?;
        at.push((d, *u));
    }
    if speeds.is_empty() {
        return Err(Error::Argument("unbalance: no speeds given".into()));
    }
    for &s in speeds {
        check_finite(
            "unbalance speed",
            s,
            "speeds must be finite and ≥ 0 rad/s",
            s >= 0.0,
        )?;
    }
    // Only the DOFs coupled to the forced ones move (lateral, not torsion or axial, on a
    // linear rotor): solve that block alone and leave the rest at zero.
    let seeds: Vec<usize> = at.iter().flat_map(|(d, _)| d.iter().copied()).collect();
    let keep = DynamicStiffness::coupled_to(sys, &seeds)?;
    let ds = DynamicStiffness::restricted(sys, &keep)?;
    let n = sys.n();
    let done = crate::analysis::progress::Counter::new(speeds.len(), progress);
    speeds
        .par_iter()
        .map_init(
            || (ds.workspace(), BandLu::empty(), Vec::new()),
            |(a, lu, xr), &w| {
                let mut x = force(n, &at, w);
                // At standstill the force vanishes and so does the response (K may be singular).
                if w > 0.0 {
                    xr.clear();
                    xr.extend(keep.iter().map(|&g| x[g]));
                    ds.solve(w, w, xr, a, lu)?;
                    for (&g, &v) in keep.iter().zip(xr.iter()) {
                        x[g] = v;
                    }
                }
                done.tick();
                Ok(x)
            },
        )
        .collect()
}

/// Steady-state synchronous unbalance response over `opts.speeds`.
pub fn unbalance_response(sys: &RotorSystem, opts: &UnbalanceOptions) -> Result<UnbalanceResult> {
    unbalance_response_with_progress(sys, opts, &|_| {})
}

/// [`unbalance_response`]; `progress` receives the fraction of the speeds solved.
pub fn unbalance_response_with_progress(
    sys: &RotorSystem,
    opts: &UnbalanceOptions,
    progress: &crate::analysis::Progress<'_>,
) -> Result<UnbalanceResult> {
    for u in &opts.unbalances {
        lateral_dofs(sys, u.node, "unbalance")?;
    }
    let mut probe_dofs = Vec::with_capacity(opts.probes.len());
    for p in &opts.probes {
        probe_dofs.push(lateral_dofs(sys, p.node, "probe")?);
        check_finite("probe angle", p.angle_deg, "must be finite (degrees)", true)?;
    }
    if let Some(s) = opts.shape_speed {
        check_finite(
            "deflected shape speed",
            s,
            "must be finite and ≥ 0 rad/s",
            s >= 0.0,
        )?;
    }
    let xs = unbalance_vectors(sys, &opts.unbalances, &opts.speeds, progress)?;
    let probes = opts
        .probes
        .iter()
        .zip(&probe_dofs)
        .map(|(p, d)| {
            let r: Vec<c64> = xs
                .iter()
                .map(|x| probe_value(x[d[0]], x[d[1]], p.angle_deg))
                .collect();
            let amp: Vec<f64> = r.iter().map(|v| v.norm()).collect();
            let phase: Vec<f64> = r
                .iter()
                .map(|v| {
                    if v.norm() == 0.0 {
                        0.0
                    } else {
                        v.arg().to_degrees()
                    }
                })
                .collect();
            ProbeResponse {
                node: p.node,
                angle_deg: p.angle_deg,
                amplitude_m_pkpk: amp.iter().map(|a| 2.0 * a).collect(),
                amplitude_m_0pk: amp,
                phase_lag_deg: phase.iter().map(|p| (-p).rem_euclid(360.0)).collect(),
                phase_deg: phase,
                re_m: r.iter().map(|v| v.re).collect(),
                im_m: r.iter().map(|v| v.im).collect(),
            }
        })
        .collect();
    let nodes = (0..sys.dofs.n_nodes())
        .filter_map(|node| {
            let (dx, dy) = (sys.dofs.get(node, Dof::X)?, sys.dofs.get(node, Dof::Y)?);
            Some(NodeOrbits {
                node,
                orbits: xs.iter().map(|x| Orbit::of(x[dx], x[dy])).collect(),
            })
        })
        .collect();
    let deflected_shape = match opts.shape_speed {
        Some(s) => Some(deflected_shape(sys, &opts.unbalances, s)?),
        None => None,
    };
    Ok(UnbalanceResult {
        speeds_rad_s: opts.speeds.clone(),
        unbalances: opts.unbalances.clone(),
        probes,
        nodes,
        deflected_shape,
    })
}

/// Deflected shape of the shaft nodes at one speed.
pub fn deflected_shape(
    sys: &RotorSystem,
    unbalances: &[Unbalance],
    speed: f64,
) -> Result<DeflectedShape> {
    let x = unbalance_vectors(sys, unbalances, &[speed], &|_| {})?.remove(0);
    let mut s = DeflectedShape {
        speed_rad_s: speed,
        nodes: vec![],
        z_m: vec![],
        x_re_m: vec![],
        x_im_m: vec![],
        y_re_m: vec![],
        y_im_m: vec![],
        orbits: vec![],
    };
    for node in 0..sys.dofs.n_shaft_nodes() {
        let (Some(dx), Some(dy)) = (sys.dofs.get(node, Dof::X), sys.dofs.get(node, Dof::Y)) else {
            continue;
        };
        let (a, b) = (x[dx], x[dy]);
        s.nodes.push(node);
        s.z_m.push(sys.dofs.node_z[node]);
        s.x_re_m.push(a.re);
        s.x_im_m.push(a.im);
        s.y_re_m.push(b.re);
        s.y_im_m.push(b.im);
        s.orbits.push(Orbit::of(a, b));
    }
    Ok(s)
}
