//! Modal analysis of a rotor with blade stages: Coleman (multi-blade) coordinates when every
//! stage has n ≥ 3 identical, evenly spaced blades, Floquet theory otherwise.
//!
//! Both methods describe a mode by its exponent λ and the harmonic components of its shape,
//! z(t) = Σ_m P_m e^{(λ + jmΩ)t} in the original coordinates (rotor inertial, blades rotating).
//! The reported frequency is that of the dominant component (largest mass-weighted energy),
//! so every mode is reported in the frame of the coordinates that carry it: rotor-dominated
//! modes in the inertial frame, blade-dominated modes in the rotating (blade) frame. One
//! classifier ([`classify`]) serves both methods. See docs/theory/coleman-floquet.md.

use faer::c64;
use serde::Serialize;

use super::coleman;
use super::floquet::{self, FloquetOptions};
use super::modal::{node_whirl, normalize_shape, ModeKind, Whirl};
use crate::assembly::bladed::BladedSystem;
use crate::error::{Error, Result};

/// How the modes were computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BladedMethod {
    /// Multi-blade (Coleman) coordinates: a constant-coefficient eigenproblem.
    Coleman,
    /// Floquet exponents of the monodromy matrix over one revolution.
    Floquet,
    /// The plain eigenproblem (the system is time-invariant at zero speed).
    Eigen,
}

/// Choice of method for [`bladed_modal`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MethodChoice {
    /// Coleman where it applies, else Floquet.
    #[default]
    Auto,
    /// Coleman (an error where it does not apply).
    Coleman,
    /// Floquet (at zero speed the plain eigenproblem).
    Floquet,
}

/// Which rotor motion a blade-involving mode couples with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// No rotor motion (relative rotor energy below 1e-8).
    None,
    /// Shaft bending (lateral hub motion).
    Lateral,
    /// Shaft torsion.
    Torsion,
}

/// Frame in which a mode's frequency is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    /// Inertial (rotor coordinates).
    Inertial,
    /// Rotating with the rotor (blade coordinates).
    Rotating,
}

/// One mode of the bladed system.
#[derive(Debug, Clone, Serialize)]
pub struct BladedMode {
    /// Real part of the exponent λ, 1/s.
    pub eigenvalue_re: f64,
    /// Imaginary part of λ (the dominant component's frequency), rad/s.
    pub eigenvalue_im: f64,
    /// Natural frequency |λ|, rad/s.
    pub natural_frequency_rad_s: f64,
    /// Damped frequency Im λ, rad/s.
    pub damped_frequency_rad_s: f64,
    /// Damping ratio ζ = −Re λ / |λ|.
    pub damping_ratio: f64,
    /// Logarithmic decrement 2π(−Re λ)/Im λ.
    pub log_dec: f64,
    /// Whirl of the rotor motion (forward/backward for rotor-dominated modes).
    pub whirl: Whirl,
    /// `lateral`, `torsional` (rotor-dominated), `blade` or `coupled`.
    pub kind: ModeKind,
    /// A rigid-body (zero-frequency) mode.
    pub rigid_body: bool,
    /// Fraction of the modal (mass-weighted) energy in the blade coordinates.
    pub blade_energy_fraction: f64,
    /// Dominant nodal diameter of the blade motion (blade and coupled modes).
    pub nodal_diameter: Option<usize>,
    /// Rotor motion a blade-involving mode couples with.
    pub couples_with: Option<Coupling>,
    /// Frame of the coordinates that carry the dominant component (its frequency is
    /// measured there): `inertial` (rotor) or `rotating` (blades).
    pub frame: Frame,
    /// Fraction of the energy in the dominant harmonic component (1 = single frequency).
    pub harmonic_purity: f64,
    /// Estimated error of the frequency from the time integration (Floquet), rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_estimate_rad_s: Option<f64>,
    /// Displacement at t = 0 in the original coordinates, largest entry 1 (for tracking).
    #[serde(skip)]
    pub shape: Vec<c64>,
}

/// All modes at one speed, sorted by natural frequency (rigid-body modes first).
#[derive(Debug, Clone, Serialize)]
pub struct BladedModalResult {
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Method used.
    pub method: BladedMethod,
    /// Approximations made (e.g. eccentricity ignored by Coleman).
    pub notes: Vec<String>,
    /// The modes.
    pub modes: Vec<BladedMode>,
}

impl BladedModalResult {
    /// The modes that are not rigid-body modes.
    pub fn flexible(&self) -> impl Iterator<Item = &BladedMode> {
        self.modes.iter().filter(|m| !m.rigid_body)
    }
}

/// Options of [`bladed_modal`].
#[derive(Debug, Clone, Default)]
pub struct BladedModalOptions {
    /// Keep only the lowest `n` modes (after rigid-body modes); `None` keeps all.
    pub n_modes: Option<usize>,
    /// Method choice.
    pub method: MethodChoice,
    /// Floquet integration settings.
    pub floquet: FloquetOptions,
}

/// Modes of the bladed system at constant rotor speed `speed` (rad/s).
pub fn bladed_modal(
    sys: &BladedSystem,
    speed: f64,
    opts: &BladedModalOptions,
) -> Result<BladedModalResult> {
    if !speed.is_finite() {
        return Err(Error::Argument(format!(
            "bladed modal: speed = {speed}: must be a finite number (rad/s)"
        )));
    }
    if sys.n() == 0 {
        return Err(Error::Argument(
            "bladed modal: the system has no coordinates".into(),
        ));
    }
    let use_coleman = match opts.method {
        MethodChoice::Auto => coleman::applicable(sys).is_ok(),
        MethodChoice::Coleman => {
            coleman::applicable(sys).map_err(Error::Argument)?;
            true
        }
        MethodChoice::Floquet => false,
    };
    if use_coleman {
        coleman::coleman_modal(sys, speed, opts.n_modes)
    } else {
        floquet::floquet_modal(sys, speed, opts.n_modes, &opts.floquet)
    }
}

/// Mass weights of the original coordinates used to compare components of a mode.
pub(crate) struct Weights {
    /// Time-averaged diagonal of the rotor mass block.
    pub rotor_diag: Vec<f64>,
    /// Rotor coordinate is a torsion angle.
    pub torsion: Vec<bool>,
    /// (x, y) pairs of rotor coordinates for whirl.
    pub pairs: Vec<(usize, usize)>,
}

impl Weights {
    /// Weights of `sys` at `speed`.
    pub fn new(sys: &BladedSystem, speed: f64) -> Weights {
        let nr = sys.n_rotor();
        let mut rotor_diag = vec![0.0; nr];
        // M(t) holds only first harmonics of the rotor angle: four angles average exactly.
        for q in 0..4 {
            let pm = sys.periodic_matrices(q as f64 * std::f64::consts::FRAC_PI_2, speed, 0.0);
            for (i, d) in rotor_diag.iter_mut().enumerate() {
                *d += 0.25 * pm.m[(i, i)];
            }
        }
        let mut torsion = vec![false; nr];
        for &t in &sys.torsion {
            if t < nr {
                torsion[t] = true;
            }
        }
        for st in &sys.stages {
            if st.phi < nr {
                torsion[st.phi] = true;
            }
        }
        Weights {
            rotor_diag,
            torsion,
            pairs: xy_pairs(sys),
        }
    }
}

/// Pairs of rotor coordinates (x, y) of one station: the hubs, and names ending in x / y.
pub(crate) fn xy_pairs(sys: &BladedSystem) -> Vec<(usize, usize)> {
    let mut pairs: Vec<(usize, usize)> = sys.stages.iter().map(|s| (s.x, s.y)).collect();
    for (i, a) in sys.rotor_names.iter().enumerate() {
        let a = a.trim();
        if let Some(stem) = a.strip_suffix('x') {
            let want = format!("{stem}y");
            if let Some(j) = sys.rotor_names.iter().position(|b| b.trim() == want) {
                pairs.push((i, j));
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

/// Energies of one component P (original coordinates): [lateral, torsion, blade] and the
/// blade energy per nodal diameter.
fn component_energy(sys: &BladedSystem, w: &Weights, p: &[c64], nd: &mut [f64]) -> [f64; 3] {
    let nr = sys.n_rotor();
    let (mut lat, mut tor) = (0.0, 0.0);
    for i in 0..nr {
        let e = w.rotor_diag[i] * p[i].norm_sqr();
        if w.torsion[i] {
            tor += e;
        } else {
            lat += e;
        }
    }
    let mut blade = 0.0;
    let mut u: Vec<c64> = Vec::new();
    for (si, st) in sys.stages.iter().enumerate() {
        let n = st.blades.len();
        for (bi, bl) in st.blades.iter().enumerate() {
            let off = sys.blade_offset(si, bi);
            blade += quad(&bl.m, &p[off..off + bl.n()]);
        }
        // Spatial DFT over the blades: U_k = Σ_i u_i e^{−jkϑ_i}, ND = min(k, n − k).
        let nb = st.blades[0].n();
        u.resize(nb, c64::new(0.0, 0.0));
        for k in 0..n {
            u.iter_mut().for_each(|x| *x = c64::new(0.0, 0.0));
            for bi in 0..n {
                let off = sys.blade_offset(si, bi);
                let (s, c) = (-(k as f64) * st.angles[bi]).sin_cos();
                let ph = c64::new(c, s);
                for a in 0..nb {
                    u[a] += p[off + a] * ph;
                }
            }
            let d = k.min(n - k);
            if d < nd.len() {
                nd[d] += quad(&st.blades[0].m, &u) / n as f64;
            }
        }
    }
    [lat, tor, blade]
}

/// Re(xᴴ A x) for a real symmetric A.
fn quad(a: &faer::Mat<f64>, x: &[c64]) -> f64 {
    let n = x.len();
    let mut s = 0.0;
    for j in 0..n {
        let mut ax = c64::new(0.0, 0.0);
        for i in 0..n {
            ax += x[i] * a[(i, j)];
        }
        s += (x[j].conj() * ax).re;
    }
    s
}

/// Largest nodal diameter over the stages, plus one (length of the ND energy vector).
fn nd_len(sys: &BladedSystem) -> usize {
    sys.stages
        .iter()
        .map(|s| s.blades.len() / 2 + 1)
        .max()
        .unwrap_or(0)
}

/// A mode from its principal exponent `lambda` and its harmonic components `comps`
/// (harmonic m, original coordinates), at rotor speed `speed`.
///
/// The dominant component (largest energy) sets λ' = λ + jmΩ. When Im λ' < 0 the mode is the
/// conjugate of another and `None` is returned unless `real_solution` (the solution is real,
/// e.g. a real Floquet multiplier), in which case the conjugate description is used.
pub(crate) fn classify(
    sys: &BladedSystem,
    w: &Weights,
    lambda: c64,
    speed: f64,
    comps: &[(i32, Vec<c64>)],
    real_solution: bool,
) -> Option<(BladedMode, f64)> {
    let mut nd = vec![0.0; nd_len(sys)];
    let mut tot = [0.0; 3];
    let mut best = (0usize, -1.0);
    let mut rotor_best = (0usize, -1.0);
    let mut all = 0.0;
    for (c, (_, p)) in comps.iter().enumerate() {
        let e = component_energy(sys, w, p, &mut nd);
        let s = e[0] + e[1] + e[2];
        // Ties (a real vector's ±m) go to the lower index: callers list m ≥ 0 first.
        if s > best.1 * (1.0 + 1e-9) {
            best = (c, s);
        }
        if e[0] + e[1] > rotor_best.1 * (1.0 + 1e-9) {
            rotor_best = (c, e[0] + e[1]);
        }
        for i in 0..3 {
            tot[i] += e[i];
        }
        all += s;
    }
    if all <= 0.0 {
        return None;
    }
    let dom_blade = {
        let mut t = vec![0.0; nd_len(sys)];
        let e = component_energy(sys, w, &comps[best.0].1, &mut t);
        e[2] > e[0] + e[1]
    };
    let mut lam = lambda + c64::new(0.0, comps[best.0].0 as f64 * speed);
    // Tracking shape: the displacement at t = 0, z(0) = Σ_m P_m (independent of how the
    // exponent is represented, and a degenerate standstill pair keeps MAC 0.5 with both of
    // the forward and backward modes it splits into).
    let mut shape = vec![c64::new(0.0, 0.0); comps[0].1.len()];
    for (_, p) in comps {
        for (s, x) in shape.iter_mut().zip(p) {
            *s += *x;
        }
    }
    let mut rotor = comps[rotor_best.0].1.clone();
    let mut rotor_freq = lambda.im + comps[rotor_best.0].0 as f64 * speed;
    if lam.im < 0.0 {
        if !real_solution {
            return None;
        }
        // The same real solution described by its conjugate exponent and component.
        lam = lam.conj();
        shape.iter_mut().for_each(|x| *x = x.conj());
        rotor.iter_mut().for_each(|x| *x = x.conj());
        rotor_freq = -rotor_freq;
    }
    let frac = [tot[0] / all, tot[1] / all, tot[2] / all];
    let kind = match frac
        .iter()
        .cloned()
        .enumerate()
        .fold((0, -1.0), |a, (i, v)| if v > a.1 { (i, v) } else { a })
    {
        (_, v) if v < 0.9 => ModeKind::Coupled,
        (0, _) => ModeKind::Lateral,
        (1, _) => ModeKind::Torsional,
        _ => ModeKind::Blade,
    };
    let whirl = if matches!(kind, ModeKind::Torsional) || frac[0] < 1e-8 {
        Whirl::Mixed
    } else {
        whirl_of(w, &rotor, rotor_freq)
    };
    let blade_involved = matches!(kind, ModeKind::Blade | ModeKind::Coupled);
    let nodal_diameter = if blade_involved && !nd.is_empty() {
        Some(
            nd.iter()
                .enumerate()
                .fold((0, -1.0), |a, (i, &v)| if v > a.1 { (i, v) } else { a })
                .0,
        )
    } else {
        None
    };
    let couples_with = blade_involved.then(|| {
        if frac[0] + frac[1] < 1e-8 {
            Coupling::None
        } else if frac[0] >= frac[1] {
            Coupling::Lateral
        } else {
            Coupling::Torsion
        }
    });
    normalize_shape(&mut shape);
    let wn = lam.norm();
    let mode = BladedMode {
        eigenvalue_re: lam.re,
        eigenvalue_im: lam.im,
        natural_frequency_rad_s: wn,
        damped_frequency_rad_s: lam.im,
        damping_ratio: if wn > 0.0 { -lam.re / wn } else { 0.0 },
        log_dec: if lam.im > 0.0 {
            -2.0 * std::f64::consts::PI * lam.re / lam.im
        } else {
            0.0
        },
        whirl,
        kind,
        rigid_body: false,
        blade_energy_fraction: frac[2],
        nodal_diameter,
        couples_with,
        frame: if dom_blade {
            Frame::Rotating
        } else {
            Frame::Inertial
        },
        harmonic_purity: best.1 / all,
        error_estimate_rad_s: None,
        shape,
    };
    Some((mode, all))
}

/// Whirl of the rotor component `p` oscillating at `freq` rad/s.
fn whirl_of(w: &Weights, p: &[c64], freq: f64) -> Whirl {
    let amax = w
        .pairs
        .iter()
        .map(|&(x, y)| p[x].norm_sqr() + p[y].norm_sqr())
        .fold(0.0, f64::max);
    if amax == 0.0 || freq == 0.0 {
        return Whirl::Mixed;
    }
    let (mut fwd, mut bwd) = (0, 0);
    for &(x, y) in &w.pairs {
        if p[x].norm_sqr() + p[y].norm_sqr() < 1e-4 * amax {
            continue;
        }
        let s = node_whirl(p[x], p[y]) * freq.signum();
        if s > 0.0 {
            fwd += 1;
        } else if s < 0.0 {
            bwd += 1;
        }
    }
    match (fwd, bwd) {
        (f, 0) if f > 0 => Whirl::Forward,
        (0, b) if b > 0 => Whirl::Backward,
        _ => Whirl::Mixed,
    }
}

/// Sorts modes, marks rigid-body modes (|λ| below `rigid_tol`; a double zero of the
/// first-order form counts once), drops non-oscillating flexible ones and truncates.
pub(crate) fn finish(
    mut modes: Vec<BladedMode>,
    rigid_tol: f64,
    n_modes: Option<usize>,
) -> Vec<BladedMode> {
    let mut rigid: Vec<BladedMode> = Vec::new();
    let mut osc: Vec<BladedMode> = Vec::new();
    for mut m in modes.drain(..) {
        if m.natural_frequency_rad_s < rigid_tol {
            m.rigid_body = true;
            m.eigenvalue_re = 0.0;
            m.eigenvalue_im = 0.0;
            m.natural_frequency_rad_s = 0.0;
            m.damped_frequency_rad_s = 0.0;
            m.damping_ratio = 0.0;
            m.log_dec = 0.0;
            rigid.push(m);
        } else if m.damped_frequency_rad_s > 1e-9 * rigid_tol / 1e-6 {
            osc.push(m);
        }
    }
    let nr = rigid.len().div_ceil(2);
    rigid.truncate(nr);
    osc.sort_by(|a, b| {
        a.natural_frequency_rad_s
            .total_cmp(&b.natural_frequency_rad_s)
    });
    if let Some(k) = n_modes {
        osc.truncate(k);
    }
    rigid.extend(osc);
    rigid
}
