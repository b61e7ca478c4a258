//! The finite-element rotor as a [`SecondOrderSystem`] for time integration:
//!
//! M q̈ + (C + C_b(Ω) + Ω(t) G) q̇ + (K + K_b(Ω) + Ω̇(t) K_acc) q = f_ext(t) + Σ f_nl(q, q̇)
//!
//! with bearings evaluated at the current speed, unbalance (with the angular-acceleration
//! term on run-up), gravity, harmonic forces and nonlinear elements. All matrices share one
//! band wide enough for the nonlinear elements' DOFs, so the Newton matrix is one banded LU
//! and the explicit acceleration one banded solve with the prefactored mass matrix. The
//! residual is one fused pass M a + D v + K q over diagonal-wise copies with the damping
//! D = C + C_b + Ω G and stiffness K + K_b + Ω̇ K_acc combined once per (Ω, Ω̇) (`dia`); the
//! Newton solve follows the nonlinear elements' Jacobians by a low-rank update of the
//! factorisation (`lowrank`). Derivations: docs/theory/time-integration.md.

use super::SpeedProfile;
use crate::assembly::{Dof, DofMap, RotorSystem};
use crate::elements::bearing::{stamp, BearingCoefficients};
use crate::elements::nonlinear::{NlInput, NlOutput, NonlinearElement};
use crate::error::{Error, Result};
use crate::linalg::band::{bandwidths, BandMatrix};
use crate::model::loads::Unbalance;
use crate::model::Bearing;

mod blocks;
mod dia;
mod energy;
mod lowrank;
mod newton_lu;
mod parts;
mod system;
mod torque;
use blocks::{BlockLu, Split};
use dia::{mul_add2, mul_add3, Dia};
pub use energy::EnergyTerms;
use lowrank::LowRank;
pub use parts::acceleration_stiffness;
pub(crate) use parts::LinearParts;
pub use torque::check_run_up;

pub use crate::model::loads::HarmonicForce;

/// Excitations and speed of a transient run.
#[derive(Debug, Clone)]
pub struct FeOptions {
    /// Rotor speed Ω(t).
    pub speed: SpeedProfile,
    /// Unbalances (same convention as the unbalance response).
    pub unbalances: Vec<Unbalance>,
    /// Gravitational acceleration `[gx, gy]`, m/s² (`None`: no gravity; y up ⇒ `[0, −9.81]`).
    pub gravity: Option<[f64; 2]>,
    /// Harmonic forces.
    pub harmonics: Vec<HarmonicForce>,
}

impl Default for FeOptions {
    fn default() -> Self {
        FeOptions {
            speed: SpeedProfile::Constant(0.0),
            unbalances: vec![],
            gravity: None,
            harmonics: vec![],
        }
    }
}

#[derive(Debug, Clone)]
struct Stamped {
    node: [usize; 2],
    link: Option<[usize; 2]>,
    bearing: Bearing,
    k: [f64; 4],
    c: [f64; 4],
    m: [f64; 4],
}

/// The finite-element rotor with excitations and nonlinear elements, ready to integrate.
#[derive(Debug)]
pub struct FeTransient {
    n: usize,
    kl: usize,
    ku: usize,
    /// M (with the bearing added mass at Ω = `mass_speed`), C, K, G and K_acc, diagonal-wise.
    m: Dia,
    /// M without the bearing added mass.
    m_shaft: Dia,
    /// True when the bearing added mass changes over the run (speed-dependent tables on a
    /// run-up): M then follows Ω(t).
    mass_varies: bool,
    mass_speed: f64,
    /// Speed of the bearing mass in `m_lu`, and band storage to refactor it.
    m_lu_speed: f64,
    m_band: BandMatrix<f64>,
    c0: Dia,
    k0: Dia,
    g: Dia,
    kacc: Dia,
    /// Stiffness per Ω² (flexible disks: prestress, spin softening), if any.
    k2: Option<Dia>,
    /// D = C + C_b + Ω G and K + K_b + Ω̇ K_acc at `comb_at` = (Ω, Ω̇).
    d_eff: Dia,
    k_eff: Dia,
    comb_at: (f64, f64),
    m_lu: BlockLu,
    bearings: Vec<Stamped>,
    bearing_speed: f64,
    speed: SpeedProfile,
    unbalances: Vec<([usize; 2], f64, f64)>,
    gravity: Vec<f64>,
    harmonics: Vec<(usize, f64, f64, f64)>,
    nl: Vec<Box<dyn NonlinearElement>>,
    nl_off: Vec<usize>,
    nl_joff: Vec<usize>,
    /// This system's coordinate of each nonlinear element's local DOF (flat).
    nl_map: Vec<usize>,
    nl_q: Vec<f64>,
    nl_v: Vec<f64>,
    nl_f: Vec<f64>,
    nl_dq: Vec<f64>,
    nl_dv: Vec<f64>,
    s: BandMatrix<f64>,
    s_lu: BlockLu,
    /// Uncoupled coordinate groups the mass and Newton matrices are factored over.
    split: Option<Split>,
    /// Nonlinear forces held fixed (lagged-force steps), in this system's coordinates.
    lag: Option<Vec<f64>>,
    /// [ca, cv, cq, Ω, Ω̇, bearing-mass speed] of the last Newton factorisation.
    s_at: [f64; 6],
    /// Low-rank update of `s_lu` for the nonlinear elements' current Jacobians.
    lowrank: LowRank,
    tangent_update: bool,
    names: Vec<String>,
    index: Vec<[Option<usize>; 6]>,
    dofs: DofMap,
    /// When true only gravity and the nonlinear forces act (static equilibrium).
    static_only: bool,
    /// Rotor angle at t = 0, rad (a run continued from a state).
    angle0: f64,
    /// M e_rz: the run-up torque is −Ω̇ times it (`torque`; empty without torsion).
    spin: Vec<f64>,
}

fn finite(what: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::Argument(format!(
            "transient: {what} = {v}: must be a finite number"
        )))
    }
}

impl FeTransient {
    /// Sets up the rotor `sys` with the excitations `opts` and nonlinear elements `nl`.
    pub fn new(
        sys: &RotorSystem,
        opts: &FeOptions,
        nl: Vec<Box<dyn NonlinearElement>>,
    ) -> Result<FeTransient> {
        Self::from_parts(LinearParts::of(sys)?, sys.dofs.clone(), opts, nl)
    }

    /// Sets up a system from its linear parts (full or reduced).
    pub(crate) fn from_parts(
        lin: LinearParts,
        dofs: DofMap,
        opts: &FeOptions,
        nl: Vec<Box<dyn NonlinearElement>>,
    ) -> Result<FeTransient> {
        let n = lin.m0.nrows();
        lin.spin.check(&opts.speed)?;
        match opts.speed {
            SpeedProfile::Constant(w) => finite("speed", w)?,
            SpeedProfile::Linear { from, to, duration } => {
                finite("run-up start speed", from)?;
                finite("run-up end speed", to)?;
                if !(duration.is_finite() && duration > 0.0) {
                    return Err(Error::Argument(format!(
                        "transient: run-up duration = {duration}: must be a finite number > 0 s"
                    )));
                }
            }
            // Checked when built (Piecewise::new).
            SpeedProfile::Piecewise(_) => {}
        }
        let (mut kl, mut ku) = (0, 0);
        for a in [&lin.m0, &lin.c0, &lin.k0, &lin.g, &lin.kacc]
            .into_iter()
            .chain(lin.k2.as_ref())
        {
            let (l, u) = bandwidths(a);
            kl = kl.max(l);
            ku = ku.max(u);
        }
        let mut bearings = Vec::new();
        for (b, node, link) in &lin.bearings {
            let all: Vec<usize> = node.iter().chain(link.iter().flatten()).copied().collect();
            let span = all.iter().max().unwrap() - all.iter().min().unwrap();
            kl = kl.max(span);
            ku = ku.max(span);
            bearings.push(Stamped {
                node: *node,
                link: *link,
                bearing: b.clone(),
                k: [0.0; 4],
                c: [0.0; 4],
                m: [0.0; 4],
            });
        }
        let (mut nl_off, mut nl_joff, mut nl_map) = (vec![0], vec![0], vec![]);
        for e in &nl {
            let d = e.dofs();
            for &g in d {
                match lin.from_global.get(g).copied().flatten() {
                    Some(i) => nl_map.push(i),
                    None => {
                        return Err(Error::Argument(format!(
                            "transient: nonlinear element '{}' acts on DOF {g}, which {}",
                            e.label(),
                            if g < lin.from_global.len() {
                                "the reduced model does not retain"
                            } else {
                                "the rotor does not have"
                            }
                        )))
                    }
                }
            }
            let mapped = &nl_map[*nl_off.last().unwrap()..];
            if let (Some(lo), Some(hi)) = (mapped.iter().min(), mapped.iter().max()) {
                kl = kl.max(hi - lo);
                ku = ku.max(hi - lo);
            }
            nl_off.push(nl_off.last().unwrap() + d.len());
            nl_joff.push(nl_joff.last().unwrap() + d.len() * d.len());
        }
        let mut unbalances = Vec::new();
        for u in &opts.unbalances {
            let d = lin.lateral(u.node, "unbalance")?;
            finite("unbalance magnitude", u.magnitude_kg_m)?;
            finite("unbalance phase", u.phase_deg)?;
            unbalances.push((d, u.magnitude_kg_m, u.phase_deg.to_radians()));
        }
        let mut harmonics = Vec::new();
        for h in &opts.harmonics {
            let i = lin.get(h.node, h.dof).ok_or_else(|| {
                Error::Argument(format!(
                    "transient: harmonic force at node {} {}: no such DOF in the model (or reduced away)",
                    h.node,
                    h.dof.name()
                ))
            })?;
            finite("harmonic force amplitude", h.amplitude)?;
            finite("harmonic force frequency", h.frequency_rad_s)?;
            finite("harmonic force phase", h.phase_deg)?;
            harmonics.push((i, h.amplitude, h.frequency_rad_s, h.phase_deg.to_radians()));
        }
        let mut gravity = Vec::new();
        if let Some([gx, gy]) = opts.gravity {
            finite("gravity x", gx)?;
            finite("gravity y", gy)?;
            // Weight f = M0 a with a = g on every x/y DOF (bearing added mass has no weight).
            gravity = (0..n)
                .map(|i| gx * lin.weight[0][i] + gy * lin.weight[1][i])
                .collect();
        }
        let band = |a: &faer::Mat<f64>| -> Result<Dia> {
            Ok(Dia::from_band(&BandMatrix::from_dense_with(a, kl, ku)?))
        };
        let mut m = BandMatrix::from_dense_with(&lin.m0, kl, ku)?;
        let m_shaft = Dia::from_band(&m);
        // Bearing added mass at Ω(0); re-evaluated at Ω(t) when it depends on the speed and
        // the speed changes (then the mass LU is refactored when Ω changed).
        let w0 = opts.speed.speed(0.0);
        let mass_varies = match opts.speed {
            SpeedProfile::Constant(_) => false,
            _ => {
                opts.speed.varies()
                    && bearings.iter().any(|s| {
                        s.bearing
                            .m
                            .iter()
                            .any(|c| matches!(c, crate::model::Coefficient::Table(v) if v.windows(2).any(|p| p[0] != p[1])))
                    })
            }
        };
        for s in &bearings {
            let bc = BearingCoefficients::of(&s.bearing, w0);
            stamp(&bc.m, s.node, s.link, &mut |i, j, v| m.add(i, j, v));
        }
        // Groups of coordinates that nothing couples, from the assembled structure.
        let bearing_dofs: Vec<Vec<usize>> = bearings
            .iter()
            .map(|s| {
                s.node
                    .iter()
                    .chain(s.link.iter().flatten())
                    .copied()
                    .collect()
            })
            .collect();
        let mut coupled = vec![&lin.m0, &lin.c0, &lin.k0, &lin.g, &lin.kacc];
        coupled.extend(lin.k2.as_ref());
        let pairs = blocks::couplings(
            &coupled,
            bearing_dofs
                .iter()
                .map(|v| v.as_slice())
                .chain(nl_off.windows(2).map(|w| &nl_map[w[0]..w[1]])),
        );
        let split = Split::find(n, &pairs);
        let mut m_lu = BlockLu::new(split.as_ref());
        m_lu.factor(&m).map_err(|e| {
            Error::Numerical(format!(
                "transient: the mass matrix is singular ({e}); every DOF needs mass or inertia"
            ))
        })?;
        let nj = *nl_joff.last().unwrap();
        let nd = *nl_off.last().unwrap();
        Ok(FeTransient {
            n,
            kl,
            ku,
            m: Dia::from_band(&m),
            m_shaft,
            mass_varies,
            mass_speed: w0,
            m_lu_speed: w0,
            m_band: if mass_varies {
                m.clone()
            } else {
                BandMatrix::zeros(0, 0, 0)
            },
            c0: band(&lin.c0)?,
            k0: band(&lin.k0)?,
            g: band(&lin.g)?,
            kacc: band(&lin.kacc)?,
            k2: lin.k2.as_ref().map(band).transpose()?,
            d_eff: Dia::zeros(n, kl, ku),
            k_eff: Dia::zeros(n, kl, ku),
            comb_at: (f64::NAN, f64::NAN),
            m_lu,
            bearings,
            bearing_speed: f64::NAN,
            speed: opts.speed,
            unbalances,
            gravity,
            harmonics,
            nl,
            nl_off,
            nl_joff,
            nl_map,
            nl_q: vec![0.0; nd],
            nl_v: vec![0.0; nd],
            nl_f: vec![0.0; nd],
            nl_dq: vec![0.0; nj],
            nl_dv: vec![0.0; nj],
            s: BandMatrix::zeros(n, kl, ku),
            s_lu: BlockLu::new(split.as_ref()),
            split,
            lag: None,
            s_at: [f64::NAN; 6],
            lowrank: LowRank::default(),
            tangent_update: true,
            names: lin.names,
            index: lin.index,
            dofs,
            static_only: false,
            angle0: 0.0,
            spin: lin.spin.m_erz,
        })
    }

    /// This system's coordinate of a node's DOF, if it has one.
    pub fn index_of(&self, node: usize, d: Dof) -> Option<usize> {
        self.index.get(node).and_then(|x| x[d as usize])
    }

    /// The speed profile.
    pub fn speed_profile(&self) -> SpeedProfile {
        self.speed
    }

    /// Rotor angle η(t) = η(0) + ∫₀ᵗ Ω dt, rad.
    pub fn angle(&self, t: f64) -> f64 {
        self.angle0 + self.speed.angle(t)
    }

    /// Sets the rotor angle η(0) at t = 0 (0 unless a run continues from a state), rad.
    pub fn set_start_angle(&mut self, angle: f64) {
        self.angle0 = angle;
    }

    /// The DOF numbering of the full model (for a reduced system use [`Self::index_of`]).
    pub fn dof_map(&self) -> &DofMap {
        &self.dofs
    }

    /// Lower and upper half-bandwidths of the band layout.
    pub fn bandwidths(&self) -> (usize, usize) {
        (self.kl, self.ku)
    }

    /// The nonlinear elements.
    pub fn nonlinear_elements(&self) -> &[Box<dyn NonlinearElement>] {
        &self.nl
    }

    /// Re-evaluates the bearing coefficients when the speed changed.
    fn update_bearings(&mut self, w: f64) {
        if w == self.bearing_speed {
            return;
        }
        for s in &mut self.bearings {
            let bc = BearingCoefficients::of(&s.bearing, w);
            s.k = bc.k;
            s.c = bc.c;
            s.m = bc.m;
        }
        self.bearing_speed = w;
    }

    /// External force f_ext(t) added into `f`.
    fn add_external(&self, t: f64, f: &mut [f64]) {
        if !self.gravity.is_empty() {
            for (fi, gi) in f.iter_mut().zip(&self.gravity) {
                *fi += gi;
            }
        }
        if self.static_only {
            return;
        }
        let (w, wd, eta) = (self.speed.speed(t), self.speed.accel(t), self.angle(t));
        for &([dx, dy], u, ph) in &self.unbalances {
            // Inertial reaction of m e at angle η + φ: m e (Ω² cos + Ω̇ sin, Ω² sin − Ω̇ cos).
            let (s, c) = (eta + ph).sin_cos();
            f[dx] += u * (w * w * c + wd * s);
            f[dy] += u * (w * w * s - wd * c);
        }
        for &(i, a, om, ph) in &self.harmonics {
            f[i] += a * (om * t + ph).cos();
        }
        if wd != 0.0 {
            // The rigid spin's acceleration Ω̇ e_rz of the twist coordinates (`torque`).
            for (fi, s) in f.iter_mut().zip(&self.spin) {
                *fi -= s * wd;
            }
        }
    }

    /// Evaluates the nonlinear elements at (t, q, v) into their buffers; adds forces to `f`.
    fn eval_nonlinear(&mut self, t: f64, q: &[f64], v: &[f64], f: Option<&mut [f64]>) {
        let (speed, angle) = (self.speed.speed(t), self.angle(t));
        for (e, el) in self.nl.iter().enumerate() {
            let (a, b) = (self.nl_off[e], self.nl_off[e + 1]);
            let (ja, jb) = (self.nl_joff[e], self.nl_joff[e + 1]);
            for k in a..b {
                let i = self.nl_map[k];
                self.nl_q[k] = q[i];
                self.nl_v[k] = v[i];
            }
            el.evaluate(
                &NlInput {
                    t,
                    angle,
                    speed,
                    q: &self.nl_q[a..b],
                    v: &self.nl_v[a..b],
                },
                &mut NlOutput {
                    f: &mut self.nl_f[a..b],
                    dfdq: &mut self.nl_dq[ja..jb],
                    dfdv: &mut self.nl_dv[ja..jb],
                },
            );
        }
        if let Some(f) = f {
            for (k, &i) in self.nl_map.iter().enumerate() {
                f[i] += self.nl_f[k];
            }
        }
    }

    /// Switches the low-rank tangent update of [`SecondOrderSystem::solve_newton`] on (the
    /// default) or off (plain modified Newton with the nonlinear Jacobians of the last
    /// factorisation).
    pub fn set_tangent_update(&mut self, on: bool) {
        self.tangent_update = on;
    }

    /// Speed and angular acceleration the linear part sees at `t`.
    fn speeds(&self, t: f64) -> (f64, f64) {
        if self.static_only {
            (self.speed.speed(t), 0.0)
        } else {
            (self.speed.speed(t), self.speed.accel(t))
        }
    }

    /// Brings D = C + C_b + Ω G and K + K_b + Ω̇ K_acc + Ω² K₂ to (Ω, Ω̇) = (w, wd).
    fn prepare(&mut self, w: f64, wd: f64) {
        if self.comb_at == (w, wd) {
            return;
        }
        self.update_bearings(w);
        self.d_eff.set_combination(&self.c0, w, &self.g);
        self.k_eff.set_combination(&self.k0, wd, &self.kacc);
        if let Some(k2) = &self.k2 {
            self.k_eff.add_scaled(w * w, k2);
        }
        for s in &self.bearings {
            let (d, k) = (&mut self.d_eff, &mut self.k_eff);
            stamp(&s.c, s.node, s.link, &mut |i, j, val| d.add(i, j, val));
            stamp(&s.k, s.node, s.link, &mut |i, j, val| k.add(i, j, val));
        }
        self.d_eff.refresh();
        self.k_eff.refresh();
        if self.mass_varies && self.mass_speed != w {
            self.m.set_combination(&self.m_shaft, 0.0, &self.m_shaft);
            for s in &self.bearings {
                let m = &mut self.m;
                stamp(&s.m, s.node, s.link, &mut |i, j, val| m.add(i, j, val));
            }
            self.m.refresh();
            self.mass_speed = w;
        }
        self.comb_at = (w, wd);
    }

    /// out = [M a] + D v + K q − f_ext − f_nl at t (the residual; without `a`, −F).
    fn eval(&mut self, t: f64, q: &[f64], v: &[f64], a: Option<&[f64]>, out: &mut [f64]) {
        let (w, wd) = self.speeds(t);
        self.prepare(w, wd);
        out.fill(0.0);
        self.add_external(t, out);
        match &self.lag {
            Some(f) => out.iter_mut().zip(f).for_each(|(o, fi)| *o += fi),
            None => self.eval_nonlinear(t, q, v, Some(&mut *out)),
        }
        for o in out.iter_mut() {
            *o = -*o;
        }
        match a {
            Some(a) => mul_add3(&self.m, a, &self.d_eff, v, &self.k_eff, q, out),
            None => mul_add2(&self.d_eff, v, &self.k_eff, q, out),
        }
    }
}

#[cfg(test)]
mod tests;
