//! Multi-blade (Coleman) coordinates: for stages of n ≥ 3 identical, evenly spaced blades the
//! substitution q_i = a0 + Σ_k (a_k cos kθ_i + b_k sin kθ_i) [+ a_{n/2} (−1)^i], θ_i = Ωt + ϑ_i,
//! turns the time-periodic equations of a [`BladedSystem`] into constant-coefficient ones.
//!
//! With z = T(t) w: M̃ = TᵀMT, C̃ = Tᵀ(CT + 2MṪ), K̃ = Tᵀ(KT + CṪ + MT̈), evaluated at rotor
//! angle 0 (any angle gives the same matrices; tested). See docs/theory/coleman-floquet.md.
//! The transformation acts on each blade DOF alike, whatever the blade's node layout
//! (one direction or staggered); the hub's tilts, like x and y, stay in the inertial frame.

use faer::{c64, Mat};

use super::bladed_modal::classify::{classify, finish, Weights};
use super::modal::blades::{BladedMethod, BladedSolution};
use super::modal::fe::frequency_scale;
use super::modal::types::ModalResult;
use crate::assembly::bladed::BladedSystem;
use crate::error::Result;
use crate::linalg::eig::block_quadratic_eigen;

/// What a Coleman coordinate of a stage describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Harmonic {
    /// a0: all blades alike (zero nodal diameters).
    Collective,
    /// a_k: cos kθ_i.
    Cos(usize),
    /// b_k: sin kθ_i.
    Sin(usize),
    /// a_{n/2}: alternating blades (even n).
    Differential,
}

impl Harmonic {
    /// Nodal diameter of the pattern (n = blade count).
    pub fn nodal_diameter(self, n: usize) -> usize {
        match self {
            Harmonic::Collective => 0,
            Harmonic::Cos(k) | Harmonic::Sin(k) => k,
            Harmonic::Differential => n / 2,
        }
    }
}

/// The harmonics of an n-blade stage, in Coleman coordinate order.
pub fn harmonics(n: usize) -> Vec<Harmonic> {
    let mut h = vec![Harmonic::Collective];
    for k in 1..n.div_ceil(2) {
        h.push(Harmonic::Cos(k));
        h.push(Harmonic::Sin(k));
    }
    if n.is_multiple_of(2) {
        h.push(Harmonic::Differential);
    }
    h
}

/// Why Coleman coordinates do not apply to `sys` (Ok when they do): every stage needs
/// n ≥ 3 identical blades (same matrices) at evenly spaced angles.
pub fn applicable(sys: &BladedSystem) -> std::result::Result<(), String> {
    for st in &sys.stages {
        let n = st.blades.len();
        if n < 3 {
            return Err(format!(
                "{}: {n} blade(s): Coleman coordinates need at least 3",
                st.label
            ));
        }
        let b0 = &st.blades[0];
        let same = |a: &Mat<f64>, b: &Mat<f64>| {
            let s = a.norm_max().max(f64::MIN_POSITIVE);
            a.nrows() == b.nrows() && a.ncols() == b.ncols() && (a - b).norm_max() <= 1e-12 * s
        };
        let vsame = |a: &[f64], b: &[f64]| {
            let s = a
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                .max(f64::MIN_POSITIVE);
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12 * s)
        };
        for (i, b) in st.blades.iter().enumerate().skip(1) {
            let ok = same(&b0.m, &b.m)
                && same(&b0.k, &b.k)
                && same(&b0.kg, &b.kg)
                && same(&b0.ms, &b.ms)
                && same(&b0.c, &b.c)
                && vsame(&b0.p_n, &b.p_n)
                && vsame(&b0.p_rn, &b.p_rn)
                && vsame(&b0.p_w, &b.p_w)
                && vsame(&b0.p_rw, &b.p_rw)
                && b0.node_dofs == b.node_dofs
                && (b0.mass - b.mass).abs() <= 1e-12 * b0.mass.abs()
                && (b0.s1 - b.s1).abs() <= 1e-12 * b0.s1.abs()
                && (b0.s2 - b.s2).abs() <= 1e-12 * b0.s2.abs();
            if !ok {
                return Err(format!(
                    "{}: blade {} differs from blade 1 (mistuned): Coleman coordinates need identical blades",
                    st.label,
                    i + 1
                ));
            }
        }
        // Evenly spaced: (ϑ_i − ϑ_0) n / 2π are distinct integers modulo n.
        let mut seen = vec![false; n];
        for &a in &st.angles {
            let x = (a - st.angles[0]) * n as f64 / std::f64::consts::TAU;
            let r = x.round();
            if (x - r).abs() > 1e-9 {
                return Err(format!(
                    "{}: blade angles are not evenly spaced: Coleman coordinates need ϑ_i = ϑ_1 + 2π(i − 1)/n",
                    st.label
                ));
            }
            let j = (r as i64).rem_euclid(n as i64) as usize;
            if seen[j] {
                return Err(format!("{}: two blades at the same angle", st.label));
            }
            seen[j] = true;
        }
    }
    Ok(())
}

/// Value and first two derivatives (per unit rotor angle) of the Coleman basis function
/// `h` for blade angle `th` (θ_i) and hub angle offset `rel` (ϑ_i − ϑ_1).
fn basis(h: Harmonic, n: usize, th: f64, rel: f64) -> [f64; 3] {
    match h {
        Harmonic::Collective => [1.0, 0.0, 0.0],
        Harmonic::Cos(k) => {
            let k = k as f64;
            let (s, c) = (k * th).sin_cos();
            [c, -k * s, -k * k * c]
        }
        Harmonic::Sin(k) => {
            let k = k as f64;
            let (s, c) = (k * th).sin_cos();
            [s, k * c, -k * k * s]
        }
        Harmonic::Differential => [(0.5 * n as f64 * rel).cos().round(), 0.0, 0.0],
    }
}

/// The transformation z = T w at rotor angle `angle`: [T, dT/dη, d²T/dη²].
pub fn transformation(sys: &BladedSystem, angle: f64) -> [Mat<f64>; 3] {
    let n = sys.n();
    let mut t = [Mat::zeros(n, n), Mat::zeros(n, n), Mat::zeros(n, n)];
    for i in 0..sys.n_rotor() {
        t[0][(i, i)] = 1.0;
    }
    for (si, st) in sys.stages.iter().enumerate() {
        let nbl = st.blades.len();
        let nb = st.blades[0].n();
        let col0 = sys.blade_offset(si, 0);
        for bi in 0..nbl {
            let row = sys.blade_offset(si, bi);
            let th = angle + st.angles[bi];
            let rel = st.angles[bi] - st.angles[0];
            for (j, &h) in harmonics(nbl).iter().enumerate() {
                let v = basis(h, nbl, th, rel);
                for a in 0..nb {
                    for d in 0..3 {
                        t[d][(row + a, col0 + j * nb + a)] = v[d];
                    }
                }
            }
        }
    }
    t
}

/// The constant Coleman matrices of a system.
#[derive(Debug, Clone)]
pub struct ColemanMatrices {
    /// M̃.
    pub m: Mat<f64>,
    /// C̃ (damping, gyroscopic, Coriolis and the frame terms 2MṪ).
    pub c: Mat<f64>,
    /// K̃.
    pub k: Mat<f64>,
}

/// A transformation as sparse columns: for each column, its (row, value) entries.
type SparseCols = Vec<Vec<(usize, f64)>>;

/// The nonzeros of T, dT/dη, d²T/dη² (same pattern) scaled by 1, Ω, Ω².
fn sparse_transformation(sys: &BladedSystem, angle: f64, speed: f64) -> [SparseCols; 3] {
    let n = sys.n();
    let mut t: [SparseCols; 3] = [vec![vec![]; n], vec![vec![]; n], vec![vec![]; n]];
    for i in 0..sys.n_rotor() {
        t[0][i].push((i, 1.0));
    }
    let scale = [1.0, speed, speed * speed];
    for (si, st) in sys.stages.iter().enumerate() {
        let nbl = st.blades.len();
        let nb = st.blades[0].n();
        let col0 = sys.blade_offset(si, 0);
        for bi in 0..nbl {
            let row = sys.blade_offset(si, bi);
            let th = angle + st.angles[bi];
            let rel = st.angles[bi] - st.angles[0];
            for (j, &h) in harmonics(nbl).iter().enumerate() {
                let v = basis(h, nbl, th, rel);
                for a in 0..nb {
                    for d in 0..3 {
                        if v[d] != 0.0 {
                            t[d][col0 + j * nb + a].push((row + a, v[d] * scale[d]));
                        }
                    }
                }
            }
        }
    }
    t
}

/// Adds X·T' to `out` and |X|·|T'| to `bound` (T' sparse by columns).
fn x_times(x: &Mat<f64>, t: &SparseCols, out: &mut Mat<f64>, bound: &mut Mat<f64>) {
    let n = x.nrows();
    for (j, col) in t.iter().enumerate() {
        for &(r, v) in col {
            for i in 0..n {
                let p = x[(i, r)] * v;
                out[(i, j)] += p;
                bound[(i, j)] += p.abs();
            }
        }
    }
}

/// Tᵀ·Y and |T|ᵀ·B for sparse T.
fn t_transpose_times(t: &SparseCols, y: &Mat<f64>, b: &Mat<f64>) -> (Mat<f64>, Mat<f64>) {
    let n = y.ncols();
    let mut out = Mat::zeros(t.len(), n);
    let mut bound = Mat::zeros(t.len(), n);
    for j in 0..n {
        for (i, col) in t.iter().enumerate() {
            let (mut s, mut sb) = (0.0, 0.0);
            for &(r, v) in col {
                s += v * y[(r, j)];
                sb += v.abs() * b[(r, j)];
            }
            out[(i, j)] = s;
            bound[(i, j)] = sb;
        }
    }
    (out, bound)
}

/// Sets to zero the entries of `a` below 1e-12 of the sum of the magnitudes behind them
/// (exact cancellations of harmonics that vanish for n ≥ 3), so that uncoupled
/// nodal-diameter groups separate into blocks.
fn clean(a: &mut Mat<f64>, bound: &Mat<f64>) {
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if a[(i, j)].abs() <= 1e-12 * bound[(i, j)] {
                a[(i, j)] = 0.0;
            }
        }
    }
}

/// Coleman matrices at constant speed `speed` (rad/s), transformed at rotor angle `angle`.
///
/// Eccentric masses are replaced by their time average (their polar inertia m e² only): the
/// periodic inertia coupling they add cannot be made constant. Coleman coordinates must apply
/// ([`applicable`]); otherwise the result depends on `angle`.
pub fn coleman_matrices_at(sys: &BladedSystem, speed: f64, angle: f64) -> ColemanMatrices {
    let averaged;
    let s = if sys.eccentricities.iter().any(|e| e.me != 0.0) {
        let mut a = sys.clone();
        a.eccentricities.iter_mut().for_each(|e| e.me = 0.0);
        averaged = a;
        &averaged
    } else {
        sys
    };
    let n = s.n();
    let pm = s.periodic_matrices(angle, speed, 0.0);
    let [t, dt, ddt] = sparse_transformation(s, angle, speed);
    let m2 = &pm.m * 2.0;
    // M̃ = TᵀMT, C̃ = Tᵀ(CT + 2MṪ), K̃ = Tᵀ(KT + CṪ + MT̈).
    let product = |terms: &[(&Mat<f64>, &SparseCols)]| {
        let (mut y, mut b) = (Mat::zeros(n, n), Mat::zeros(n, n));
        for (x, tt) in terms {
            x_times(x, tt, &mut y, &mut b);
        }
        let (mut r, rb) = t_transpose_times(&t, &y, &b);
        clean(&mut r, &rb);
        r
    };
    let m = product(&[(&pm.m, &t)]);
    let c = product(&[(&pm.c, &t), (&m2, &dt)]);
    let k = product(&[(&pm.k, &t), (&pm.c, &dt), (&pm.m, &ddt)]);
    // M̃ is symmetric in exact arithmetic.
    let m = Mat::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
    ColemanMatrices { m, c, k }
}

/// Coleman matrices at constant speed `speed` (rad/s).
pub fn coleman_matrices(sys: &BladedSystem, speed: f64) -> ColemanMatrices {
    coleman_matrices_at(sys, speed, 0.0)
}

/// Modes by Coleman coordinates (Coleman must apply, see [`applicable`]).
pub(crate) fn coleman_modal(
    sys: &BladedSystem,
    speed: f64,
    n_modes: Option<usize>,
) -> Result<ModalResult> {
    let cm = coleman_matrices(sys, speed);
    let eig = block_quadratic_eigen(&cm.m, &cm.c, &cm.k)?;
    let w = Weights::new(sys, speed);
    let rigid_tol = 1e-6 * frequency_scale(&cm.m, &cm.k);
    let n = sys.n();
    let nr = sys.n_rotor();
    // Classifying is the costly part: only exponents that can end up among the lowest
    // `n_modes` (the frequency rule shifts them by at most n/2 Ω) are classified.
    let kmax = sys
        .stages
        .iter()
        .map(|s| s.blades.len() / 2)
        .max()
        .unwrap_or(0) as f64;
    let cutoff = match n_modes {
        Some(k) => {
            let mut norms: Vec<f64> = eig.values.iter().map(|l| l.norm()).collect();
            norms.sort_by(f64::total_cmp);
            norms[(4 * k + 16).min(norms.len() - 1)] + 2.0 * kmax * speed.abs()
        }
        None => f64::INFINITY,
    };
    let mut modes = Vec::new();
    for (j, &lam) in eig.values.iter().enumerate() {
        if lam.norm() > cutoff {
            continue;
        }
        let v: Vec<c64> = (0..n).map(|i| eig.vectors[(i, j)]).collect();
        let comps = components(sys, &v, nr);
        let real = lam.norm() < rigid_tol || lam.im.abs() <= 1e-12 * lam.norm();
        if let Some((mode, _)) = classify(sys, &w, lam, speed, &comps, real) {
            modes.push(mode);
        }
    }
    let mut notes = Vec::new();
    if sys.eccentricities.iter().any(|e| e.me != 0.0) {
        notes.push(
            "Coleman: the eccentric masses' periodic inertia coupling is averaged out (only their \
             polar inertia m e² is kept); use the Floquet method to keep it"
                .to_string(),
        );
    }
    Ok(ModalResult {
        speed_rad_s: speed,
        bladed: Some(BladedSolution {
            method: BladedMethod::Coleman,
            notes,
        }),
        modes: finish(modes, rigid_tol, n_modes),
    })
}

/// Harmonic components (m, original coordinates at t = 0 phase) of a Coleman vector `v`:
/// rotor, collective and differential parts at m = 0; (a_k − j b_k)/2 · e^{jkϑ_i} at m = +k
/// and (a_k + j b_k)/2 · e^{−jkϑ_i} at m = −k for blade i.
fn components(sys: &BladedSystem, v: &[c64], nr: usize) -> Vec<(i32, Vec<c64>)> {
    let n = sys.n();
    let kmax = sys
        .stages
        .iter()
        .map(|s| s.blades.len() / 2)
        .max()
        .unwrap_or(0) as i32;
    let zero = c64::new(0.0, 0.0);
    // Index m + kmax.
    let mut comps: Vec<Vec<c64>> = vec![vec![zero; n]; (2 * kmax + 1) as usize];
    let c0 = kmax as usize;
    comps[c0][..nr].copy_from_slice(&v[..nr]);
    for (si, st) in sys.stages.iter().enumerate() {
        let nbl = st.blades.len();
        let nb = st.blades[0].n();
        let col0 = sys.blade_offset(si, 0);
        let hs = harmonics(nbl);
        for bi in 0..nbl {
            let row = sys.blade_offset(si, bi);
            let rel = st.angles[bi] - st.angles[0];
            for (j, &h) in hs.iter().enumerate() {
                let src = &v[col0 + j * nb..col0 + (j + 1) * nb];
                match h {
                    Harmonic::Collective | Harmonic::Differential => {
                        let f = basis(h, nbl, 0.0, rel)[0];
                        for a in 0..nb {
                            comps[c0][row + a] += src[a] * f;
                        }
                    }
                    Harmonic::Cos(k) | Harmonic::Sin(k) => {
                        let (s, c) = (k as f64 * st.angles[bi]).sin_cos();
                        let e = c64::new(c, s); // e^{jkϑ_i}
                                                // cos kθ = (e^{jkθ} + e^{−jkθ})/2, sin kθ = (e^{jkθ} − e^{−jkθ})/2j.
                        let (fp, fm) = if matches!(h, Harmonic::Cos(_)) {
                            (e * 0.5, e.conj() * 0.5)
                        } else {
                            (e * c64::new(0.0, -0.5), e.conj() * c64::new(0.0, 0.5))
                        };
                        for a in 0..nb {
                            comps[c0 + k][row + a] += src[a] * fp;
                            comps[c0 - k][row + a] += src[a] * fm;
                        }
                    }
                }
            }
        }
    }
    // m = 0 first, then +1, −1, +2, … (ties between ±m go to the earlier entry).
    let mut out = Vec::with_capacity(comps.len());
    let mut order = vec![0i32];
    for k in 1..=kmax {
        order.push(k);
        order.push(-k);
    }
    for m in order {
        let p = std::mem::take(&mut comps[(m + kmax) as usize]);
        if p.iter().any(|x| x.norm_sqr() > 0.0) {
            out.push((m, p));
        }
    }
    out
}
