//! Classification of a bladed mode from its harmonic components: kind, nodal diameter,
//! coupling, whirl, frame and the frequencies in both frames; energy weights; sorting.

use faer::c64;

use crate::analysis::modal::blades::{BladeMotion, Coupling, Frame};
use crate::analysis::modal::fe::{node_whirl, normalize_shape};
use crate::analysis::modal::types::{Mode, ModeKind, Whirl};
use crate::assembly::bladed::BladedSystem;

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
) -> Option<(Mode, f64)> {
    let mut nd = vec![0.0; nd_len(sys)];
    let mut tot = [0.0; 3];
    let mut best = (0usize, -1.0);
    let mut rotor_best = (0usize, -1.0);
    let mut blade_best = (0usize, -1.0);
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
        if e[2] > blade_best.1 * (1.0 + 1e-9) {
            blade_best = (c, e[2]);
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
    let mut blade_freq = lambda.im + comps[blade_best.0].0 as f64 * speed;
    if lam.im < 0.0 {
        if !real_solution {
            return None;
        }
        // The same real solution described by its conjugate exponent and component.
        lam = lam.conj();
        shape.iter_mut().for_each(|x| *x = x.conj());
        rotor.iter_mut().for_each(|x| *x = x.conj());
        rotor_freq = -rotor_freq;
        blade_freq = -blade_freq;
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
        Whirl::None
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
    let weighted_shape = mass_weighted(sys, w, &shape);
    let wn = lam.norm();
    let mode = Mode {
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
        nodal_diameters: None,
        blades: Some(BladeMotion {
            blade_energy_fraction: frac[2],
            nodal_diameter,
            couples_with,
            frame: if dom_blade {
                Frame::Rotating
            } else {
                Frame::Inertial
            },
            harmonic_purity: best.1 / all,
            // A component at a negative frequency is, with its conjugate, a motion at |f|.
            inertial_frequency_rad_s: (frac[0] + frac[1] >= 1e-8).then_some(rotor_freq.abs()),
            rotating_frequency_rad_s: (frac[2] >= 1e-8).then_some(blade_freq.abs()),
            error_estimate_rad_s: None,
            weighted_shape,
        }),
        shape,
    };
    Some((mode, all))
}

/// `z` scaled by √(diagonal mass) per coordinate (rotor: time average; blades: M_b).
fn mass_weighted(sys: &BladedSystem, w: &Weights, z: &[c64]) -> Vec<c64> {
    let mut out = z.to_vec();
    for (x, d) in out.iter_mut().zip(&w.rotor_diag) {
        *x *= d.max(0.0).sqrt();
    }
    for (si, st) in sys.stages.iter().enumerate() {
        for (bi, bl) in st.blades.iter().enumerate() {
            let off = sys.blade_offset(si, bi);
            for a in 0..bl.n() {
                out[off + a] *= bl.m[(a, a)].max(0.0).sqrt();
            }
        }
    }
    out
}

/// Recomputes each mode's mass-weighted shape from its shape (after repeated pairs were
/// recombined).
pub(crate) fn reweight(sys: &BladedSystem, speed: f64, modes: &mut [Mode]) {
    let w = Weights::new(sys, speed);
    for m in modes {
        let ws = mass_weighted(sys, &w, &m.shape);
        if let Some(b) = &mut m.blades {
            b.weighted_shape = ws;
        }
    }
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
pub(crate) fn finish(mut modes: Vec<Mode>, rigid_tol: f64, n_modes: Option<usize>) -> Vec<Mode> {
    let mut rigid: Vec<Mode> = Vec::new();
    let mut osc: Vec<Mode> = Vec::new();
    for mut m in modes.drain(..) {
        if m.natural_frequency_rad_s < rigid_tol {
            m.rigid_body = true;
            m.eigenvalue_re = 0.0;
            m.eigenvalue_im = 0.0;
            m.natural_frequency_rad_s = 0.0;
            m.damped_frequency_rad_s = 0.0;
            m.damping_ratio = 0.0;
            m.log_dec = 0.0;
            if let Some(b) = &mut m.blades {
                b.inertial_frequency_rad_s = b.inertial_frequency_rad_s.map(|_| 0.0);
                b.rotating_frequency_rad_s = b.rotating_frequency_rad_s.map(|_| 0.0);
            }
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
