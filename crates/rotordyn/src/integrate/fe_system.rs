//! The finite-element rotor as a [`SecondOrderSystem`] for time integration:
//!
//! M q̈ + (C + C_b(Ω) + Ω(t) G) q̇ + (K + K_b(Ω) + Ω̇(t) K_acc) q = f_ext(t) + Σ f_nl(q, q̇)
//!
//! with bearings evaluated at the current speed, unbalance (with the angular-acceleration
//! term on run-up), gravity, harmonic forces and nonlinear elements. All matrices are kept in
//! one band layout (LAPACK band storage) wide enough for the nonlinear elements' DOFs, so the
//! Newton matrix is one banded LU and the explicit acceleration one banded solve with the
//! prefactored mass matrix. Derivations: docs/theory/time-integration.md.

use faer::Mat;

use super::{SecondOrderSystem, SpeedProfile};
use crate::analysis::unbalance::Unbalance;
use crate::assembly::{Dof, DofMap, RotorSystem};
use crate::elements::bearing::{stamp, BearingCoefficients};
use crate::elements::nonlinear::{NlInput, NlOutput, NonlinearElement};
use crate::error::{Error, Result};
use crate::linalg::band::{bandwidths, BandLu, BandMatrix};
use crate::model::Bearing;

/// A harmonic force F = A cos(ω t + φ) on one DOF of a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicForce {
    /// Node it acts on.
    pub node: usize,
    /// Which DOF of the node (force for x, y, z; moment for rx, ry, rz).
    pub dof: Dof,
    /// Amplitude A, N or N·m (0-peak).
    pub amplitude: f64,
    /// Angular frequency ω, rad/s.
    pub frequency_rad_s: f64,
    /// Phase φ, degrees.
    pub phase_deg: f64,
}

/// Excitations and speed of a transient run.
#[derive(Debug, Clone)]
pub struct FeOptions {
    /// Rotor speed Ω(t).
    pub speed: SpeedProfile,
    /// Unbalances (same convention as [`crate::analysis::unbalance`]).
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
}

/// Energy content and power flows at one state (for energy-balance checks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyTerms {
    /// Kinetic energy ½ q̇ᵀ M q̇, J.
    pub kinetic: f64,
    /// Strain energy of the linear part ½ qᵀ (K + K_b) q, J.
    pub potential: f64,
    /// Power of the external forces f_extᵀ q̇, W.
    pub power_external: f64,
    /// Power of the nonlinear forces f_nlᵀ q̇, W.
    pub power_nonlinear: f64,
    /// Power dissipated by the linear damping q̇ᵀ (C + C_b) q̇, W.
    pub power_dissipated: f64,
    /// Power of the angular-acceleration stiffness −Ω̇ q̇ᵀ K_acc q, W.
    pub power_acceleration: f64,
}

/// The finite-element rotor with excitations and nonlinear elements, ready to integrate.
#[derive(Debug)]
pub struct FeTransient {
    n: usize,
    kl: usize,
    ku: usize,
    m: Vec<f64>,
    c0: Vec<f64>,
    k0: Vec<f64>,
    g: Vec<f64>,
    kacc: Vec<f64>,
    m_lu: BandLu<f64>,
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
    rhs: Vec<f64>,
    s: BandMatrix<f64>,
    s_lu: BandLu<f64>,
    names: Vec<String>,
    index: Vec<[Option<usize>; 6]>,
    dofs: DofMap,
    /// When true only gravity and the nonlinear forces act (static equilibrium).
    static_only: bool,
}

fn lateral_of(dofs: &DofMap, node: usize, what: &str) -> Result<[usize; 2]> {
    match (dofs.get(node, Dof::X), dofs.get(node, Dof::Y)) {
        (Some(x), Some(y)) => Ok([x, y]),
        _ => Err(Error::Argument(format!(
            "transient: {what} at node {node}: the node has no lateral DOFs"
        ))),
    }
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

/// The angular-acceleration stiffness K_acc: the entries of G in rows of the y–z bending
/// plane (y, rx) and columns of the x–z plane (x, ry) (docs/theory/time-integration.md).
pub fn acceleration_stiffness(sys: &RotorSystem) -> Mat<f64> {
    let n = sys.n();
    // 1: x–z plane (x, ry), 2: y–z plane (y, rx), 0: other.
    let plane: Vec<u8> = (0..n)
        .map(|i| match sys.dofs.describe(i).map(|d| d.1) {
            Some(Dof::X) | Some(Dof::Ry) => 1,
            Some(Dof::Y) | Some(Dof::Rx) => 2,
            _ => 0,
        })
        .collect();
    Mat::from_fn(n, n, |i, j| {
        if plane[i] == 2 && plane[j] == 1 {
            sys.g[(i, j)]
        } else {
            0.0
        }
    })
}

/// The linear part of a system in its own coordinates: speed-independent matrices, bearing
/// stamps and the node/DOF lookup (the full FE rotor, or a reduced model of it).
#[derive(Debug, Clone)]
pub(crate) struct LinearParts {
    pub m0: Mat<f64>,
    pub c0: Mat<f64>,
    pub k0: Mat<f64>,
    pub g: Mat<f64>,
    pub kacc: Mat<f64>,
    /// Weight per unit gravity along x and along y (force vectors in these coordinates).
    pub weight: [Vec<f64>; 2],
    /// Bearings with their (node, link) x/y indices in these coordinates.
    pub bearings: Vec<(Bearing, [usize; 2], Option<[usize; 2]>)>,
    /// Coordinate of (node, DOF), if it is one of this system's coordinates.
    pub index: Vec<[Option<usize>; 6]>,
    /// Coordinate of each full-model DOF (identity for the full model).
    pub from_global: Vec<Option<usize>>,
    pub names: Vec<String>,
}

impl LinearParts {
    /// The full finite-element rotor.
    pub(crate) fn of(sys: &RotorSystem) -> Result<LinearParts> {
        let n = sys.n();
        let dofs = &sys.dofs;
        let mut bearings = Vec::new();
        for b in sys.bearing_models() {
            let node = lateral_of(dofs, b.node, &format!("bearing '{}'", b.tag))?;
            let link = match b.link {
                Some(l) => Some(lateral_of(dofs, l, &format!("bearing '{}' link", b.tag))?),
                None => None,
            };
            bearings.push((b.clone(), node, link));
        }
        let mut weight = [vec![0.0; n], vec![0.0; n]];
        for (c, d) in [Dof::X, Dof::Y].into_iter().enumerate() {
            let mut acc = vec![0.0; n];
            for node in 0..dofs.n_nodes() {
                if let Some(i) = dofs.get(node, d) {
                    acc[i] = 1.0;
                }
            }
            for i in 0..n {
                weight[c][i] = (0..n).map(|j| sys.m0[(i, j)] * acc[j]).sum();
            }
        }
        Ok(LinearParts {
            m0: sys.m0.clone(),
            c0: sys.c0.clone(),
            k0: sys.k0.clone(),
            g: sys.g.clone(),
            kacc: acceleration_stiffness(sys),
            weight,
            bearings,
            index: (0..dofs.n_nodes()).map(|nd| dofs.node(nd)).collect(),
            from_global: (0..n).map(Some).collect(),
            names: (0..n)
                .map(|i| match dofs.describe(i) {
                    Some((node, d)) => format!("node {node} {}", d.name()),
                    None => format!("dof {i}"),
                })
                .collect(),
        })
    }

    fn get(&self, node: usize, d: Dof) -> Option<usize> {
        self.index.get(node).and_then(|x| x[d as usize])
    }

    fn lateral(&self, node: usize, what: &str) -> Result<[usize; 2]> {
        match (self.get(node, Dof::X), self.get(node, Dof::Y)) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(Error::Argument(format!(
                "transient: {what} at node {node}: the node has no lateral DOFs in this model (or they were reduced away)"
            ))),
        }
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
        }
        let (mut kl, mut ku) = (0, 0);
        for a in [&lin.m0, &lin.c0, &lin.k0, &lin.g, &lin.kacc] {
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
        let band =
            |a: &Mat<f64>| -> Result<Vec<f64>> { Ok(BandMatrix::from_dense_with(a, kl, ku)?.data) };
        let mut m = BandMatrix::from_dense_with(&lin.m0, kl, ku)?;
        // Bearing added mass at the initial speed (held for the run; see the theory notes).
        let w0 = opts.speed.speed(0.0);
        for s in &bearings {
            let bc = BearingCoefficients::of(&s.bearing, w0);
            stamp(&bc.m, s.node, s.link, &mut |i, j, v| m.add(i, j, v));
        }
        let m_lu = m.lu().map_err(|e| {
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
            m: m.data,
            c0: band(&lin.c0)?,
            k0: band(&lin.k0)?,
            g: band(&lin.g)?,
            kacc: band(&lin.kacc)?,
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
            rhs: vec![0.0; n],
            s: BandMatrix::zeros(n, kl, ku),
            s_lu: BandLu::empty(),
            names: lin.names,
            index: lin.index,
            dofs,
            static_only: false,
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

    /// Rotor angle η(t), rad.
    pub fn angle(&self, t: f64) -> f64 {
        self.speed.angle(t)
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

    #[inline]
    fn ld(&self) -> usize {
        self.kl + self.ku + 1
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
        let (w, wd, eta) = (
            self.speed.speed(t),
            self.speed.accel(t),
            self.speed.angle(t),
        );
        for &([dx, dy], u, ph) in &self.unbalances {
            // Inertial reaction of m e at angle η + φ: m e (Ω² cos + Ω̇ sin, Ω² sin − Ω̇ cos).
            let (s, c) = (eta + ph).sin_cos();
            f[dx] += u * (w * w * c + wd * s);
            f[dy] += u * (w * w * s - wd * c);
        }
        for &(i, a, om, ph) in &self.harmonics {
            f[i] += a * (om * t + ph).cos();
        }
    }

    /// Evaluates the nonlinear elements at (t, q, v) into their buffers; adds forces to `f`.
    fn eval_nonlinear(&mut self, t: f64, q: &[f64], v: &[f64], f: Option<&mut [f64]>) {
        let (speed, angle) = (self.speed.speed(t), self.speed.angle(t));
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

    /// F(t, q, v) = f_ext + f_nl − (C + C_b + ΩG) v − (K + K_b + Ω̇ K_acc) q into `f`.
    fn force(&mut self, t: f64, q: &[f64], v: &[f64], f: &mut [f64]) {
        let (w, wd) = if self.static_only {
            (self.speed.speed(t), 0.0)
        } else {
            (self.speed.speed(t), self.speed.accel(t))
        };
        self.update_bearings(w);
        f.fill(0.0);
        self.add_external(t, f);
        self.eval_nonlinear(t, q, v, Some(f));
        let (n, ku, ld) = (self.n, self.ku, self.ld());
        // Column by column over the band; equal-length slices let the loops vectorise.
        for j in 0..n {
            let (qj, vj) = (q[j], v[j]);
            let i0 = j.saturating_sub(ku);
            let len = (j + self.kl).min(n - 1) + 1 - i0;
            let p0 = j * ld + ku + i0 - j;
            let fs = &mut f[i0..i0 + len];
            let (k0, c0, g) = (
                &self.k0[p0..p0 + len],
                &self.c0[p0..p0 + len],
                &self.g[p0..p0 + len],
            );
            for (((fi, k), c), gg) in fs.iter_mut().zip(k0).zip(c0).zip(g) {
                *fi -= k * qj + (c + w * gg) * vj;
            }
            if wd != 0.0 {
                let ka = &self.kacc[p0..p0 + len];
                for (fi, k) in f[i0..i0 + len].iter_mut().zip(ka) {
                    *fi -= wd * k * qj;
                }
            }
        }
        for s in &self.bearings {
            stamp(&s.k, s.node, s.link, &mut |i, j, val| f[i] -= val * q[j]);
            stamp(&s.c, s.node, s.link, &mut |i, j, val| f[i] -= val * v[j]);
        }
    }

    /// y = M x (banded).
    fn mass_times(&self, x: &[f64], y: &mut [f64]) {
        let (n, ku, ld) = (self.n, self.ku, self.ld());
        y.fill(0.0);
        for j in 0..n {
            let xj = x[j];
            let i0 = j.saturating_sub(ku);
            let len = (j + self.kl).min(n - 1) + 1 - i0;
            let p0 = j * ld + ku + i0 - j;
            for (yi, m) in y[i0..i0 + len].iter_mut().zip(&self.m[p0..p0 + len]) {
                *yi += m * xj;
            }
        }
    }

    /// Energies and powers at (t, q, v) (see [`EnergyTerms`]).
    pub fn energy_terms(&mut self, t: f64, q: &[f64], v: &[f64]) -> EnergyTerms {
        let n = self.n;
        let mut tmp = vec![0.0; n];
        self.mass_times(v, &mut tmp);
        let kinetic = 0.5 * dot(v, &tmp);
        let (w, wd) = (self.speed.speed(t), self.speed.accel(t));
        self.update_bearings(w);
        let (ku, ld) = (self.ku, self.ld());
        let (mut kq, mut cv, mut aq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for j in 0..n {
            let i0 = j.saturating_sub(ku);
            let i1 = (j + self.kl).min(n - 1);
            let base = j * ld + ku - j;
            for i in i0..=i1 {
                kq[i] += self.k0[base + i] * q[j];
                cv[i] += self.c0[base + i] * v[j];
                aq[i] += self.kacc[base + i] * q[j];
            }
        }
        for s in &self.bearings {
            stamp(&s.k, s.node, s.link, &mut |i, j, val| kq[i] += val * q[j]);
            stamp(&s.c, s.node, s.link, &mut |i, j, val| cv[i] += val * v[j]);
        }
        tmp.fill(0.0);
        self.add_external(t, &mut tmp);
        let power_external = dot(&tmp, v);
        tmp.fill(0.0);
        self.eval_nonlinear(t, q, v, Some(&mut tmp));
        EnergyTerms {
            kinetic,
            potential: 0.5 * dot(q, &kq),
            power_external,
            power_nonlinear: dot(&tmp, v),
            power_dissipated: dot(v, &cv),
            power_acceleration: -wd * dot(v, &aq),
        }
    }

    /// Static equilibrium under gravity and the nonlinear forces at time `t` (speed Ω(t),
    /// no unbalance or harmonic forces), by Newton's method from `q_guess`.
    pub fn static_equilibrium(&mut self, t: f64, q_guess: &[f64]) -> Result<Vec<f64>> {
        let n = self.n;
        if q_guess.len() != n {
            return Err(Error::Argument(format!(
                "static equilibrium: guess has {} entries, the system has {n}",
                q_guess.len()
            )));
        }
        self.static_only = true;
        let out = self.static_newton(t, q_guess);
        self.static_only = false;
        out
    }

    fn static_newton(&mut self, t: f64, q_guess: &[f64]) -> Result<Vec<f64>> {
        let n = self.n;
        let mut q = q_guess.to_vec();
        let z = vec![0.0; n];
        let mut r = vec![0.0; n];
        for _ in 0..50 {
            self.residual(t, &q, &z, &z, &mut r)?;
            self.factor_newton(t, &q, &z, &z, 0.0, 0.0, 1.0).map_err(|e| {
                Error::Numerical(format!(
                    "static equilibrium: stiffness is singular ({e}); a DOF has no support (free torsion or axial motion?)"
                ))
            })?;
            self.solve_newton(&mut r)?;
            let mut dmax = 0.0f64;
            let mut qmax = 0.0f64;
            for (qi, di) in q.iter_mut().zip(&r) {
                *qi -= di;
                dmax = dmax.max(di.abs());
                qmax = qmax.max(qi.abs());
            }
            if !dmax.is_finite() {
                break;
            }
            if dmax <= 1e-12 * qmax.max(1e-9) {
                return Ok(q);
            }
        }
        Err(Error::Numerical(
            "static equilibrium: Newton's method did not converge in 50 iterations".into(),
        ))
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl SecondOrderSystem for FeTransient {
    fn dim(&self) -> usize {
        self.n
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<()> {
        self.force(t, q, v, a);
        self.m_lu.solve_in_place(a);
        Ok(())
    }

    fn residual(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()> {
        let mut f = std::mem::take(&mut self.rhs);
        self.force(t, q, v, &mut f);
        self.mass_times(a, r);
        for (ri, fi) in r.iter_mut().zip(&f) {
            *ri -= fi;
        }
        self.rhs = f;
        Ok(())
    }

    fn factor_newton(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        _a: &[f64],
        ca: f64,
        cv: f64,
        cq: f64,
    ) -> Result<()> {
        let w = self.speed.speed(t);
        let wd = if self.static_only {
            0.0
        } else {
            self.speed.accel(t)
        };
        self.update_bearings(w);
        self.eval_nonlinear(t, q, v, None);
        for (p, s) in self.s.data.iter_mut().enumerate() {
            *s = ca * self.m[p]
                + cv * (self.c0[p] + w * self.g[p])
                + cq * (self.k0[p] + wd * self.kacc[p]);
        }
        let sm = &mut self.s;
        for b in &self.bearings {
            stamp(&b.k, b.node, b.link, &mut |i, j, val| {
                sm.add(i, j, cq * val)
            });
            stamp(&b.c, b.node, b.link, &mut |i, j, val| {
                sm.add(i, j, cv * val)
            });
        }
        for e in 0..self.nl.len() {
            let d = &self.nl_map[self.nl_off[e]..self.nl_off[e + 1]];
            let nd = d.len();
            let ja = self.nl_joff[e];
            for (r, &i) in d.iter().enumerate() {
                for (c, &j) in d.iter().enumerate() {
                    let p = ja + r * nd + c;
                    let val = cq * self.nl_dq[p] + cv * self.nl_dv[p];
                    if val != 0.0 {
                        sm.add(i, j, -val);
                    }
                }
            }
        }
        self.s_lu.factor(&self.s)
    }

    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()> {
        if self.s_lu.n() != self.n {
            return Err(Error::Numerical(
                "transient: solve_newton called before factor_newton".into(),
            ));
        }
        self.s_lu.solve_in_place(b);
        Ok(())
    }

    fn dof_name(&self, i: usize) -> String {
        self.names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("dof {i}"))
    }
}

#[cfg(test)]
mod tests;
