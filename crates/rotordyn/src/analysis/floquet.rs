//! Floquet analysis of a [`BladedSystem`] at constant speed: the monodromy matrix of the
//! first-order form over one revolution T = 2π/|Ω|, integrated with the 3-stage Gauss–Legendre
//! method (order 6, A-stable), its multipliers μ, the exponents λ = ln μ / T and the harmonic
//! content of each Floquet mode, which resolves the ambiguity λ + jmΩ (see
//! [`super::bladed_modal`] and docs/theory/coleman-floquet.md).
//!
//! The matrices of a [`BladedSystem`] hold only first harmonics of the rotor angle η:
//! X(η) = X0 + cos η Xc + sin η Xs (checked at set-up). The integration runs in a basis of
//! undamped modes of the time-averaged system, so each stage needs only small products. By
//! default the basis is truncated to the modes up to `basis_cutoff` times the highest wanted
//! frequency (plus the blade harmonics' shift): the step count and the cost per step
//! (a dense 3m × 3m solve) fall with the basis size m.

use faer::linalg::matmul::matmul;
use faer::linalg::solvers::Solve;
use faer::{c64, Accum, Mat, Par, Side};

mod modal;

pub use super::modal::blades::FloquetOptions;
pub(crate) use modal::floquet_modal;

use crate::assembly::bladed::BladedSystem;
use crate::error::{Error, Result};
use crate::linalg::eig::balance;

/// Gauss–Legendre 3-stage coefficients: nodes c, matrix a, weights b.
fn gauss3() -> ([f64; 3], [[f64; 3]; 3], [f64; 3]) {
    let r = 15f64.sqrt();
    (
        [0.5 - r / 10.0, 0.5, 0.5 + r / 10.0],
        [
            [5.0 / 36.0, 2.0 / 9.0 - r / 15.0, 5.0 / 36.0 - r / 30.0],
            [5.0 / 36.0 + r / 24.0, 2.0 / 9.0, 5.0 / 36.0 - r / 24.0],
            [5.0 / 36.0 + r / 30.0, 2.0 / 9.0 + r / 15.0, 5.0 / 36.0],
        ],
        [5.0 / 18.0, 4.0 / 9.0, 5.0 / 18.0],
    )
}

/// Phase error per step of the method on ẏ = jωy at ω h = x: |arg R(jx) − x|, with R the
/// (3,3) Padé approximant of the exponential.
pub fn phase_error(x: f64) -> f64 {
    if x < 0.2 {
        // Leading term (3!)²/(6!·7!)·x⁷ (the direct form cancels below this).
        return 36.0 / (720.0 * 5040.0) * x.powi(7);
    }
    let p = c64::new(1.0 - x * x / 10.0, x / 2.0 - x * x * x / 120.0);
    (2.0 * p.arg() - x).abs()
}

/// A matrix X(η) = X0 + cos η Xc + sin η Xs.
struct Harm {
    x0: Mat<f64>,
    xc: Mat<f64>,
    xs: Mat<f64>,
}

impl Harm {
    fn at(&self, eta: f64, out: &mut Mat<f64>) {
        let (s, c) = eta.sin_cos();
        for j in 0..out.ncols() {
            for i in 0..out.nrows() {
                out[(i, j)] = self.x0[(i, j)] + c * self.xc[(i, j)] + s * self.xs[(i, j)];
            }
        }
    }
    /// Qᵀ X Q for each part.
    fn reduce(&self, q: &Mat<f64>) -> Harm {
        let r = |a: &Mat<f64>| q.transpose() * a * q;
        Harm {
            x0: r(&self.x0),
            xc: r(&self.xc),
            xs: r(&self.xs),
        }
    }
}

/// Splits M(η), C(η), K(η) at `speed` into harmonics and checks the split at a fourth angle.
fn harmonic_split(sys: &BladedSystem, speed: f64) -> Result<[Harm; 3]> {
    use std::f64::consts::{FRAC_PI_2, PI};
    let (a, b, c) = (
        sys.periodic_matrices(0.0, speed, 0.0),
        sys.periodic_matrices(FRAC_PI_2, speed, 0.0),
        sys.periodic_matrices(PI, speed, 0.0),
    );
    let split = |x0: &Mat<f64>, x1: &Mat<f64>, x2: &Mat<f64>| {
        let m0 = (x0 + x2) * 0.5;
        let mc = (x0 - x2) * 0.5;
        let ms = x1 - &m0;
        Harm {
            x0: m0,
            xc: mc,
            xs: ms,
        }
    };
    let h = [
        split(&a.m, &b.m, &c.m),
        split(&a.c, &b.c, &c.c),
        split(&a.k, &b.k, &c.k),
    ];
    let eta = 1.234_567;
    let d = sys.periodic_matrices(eta, speed, 0.0);
    let n = sys.n();
    let mut tmp = Mat::zeros(n, n);
    for (hh, x) in h.iter().zip([&d.m, &d.c, &d.k]) {
        hh.at(eta, &mut tmp);
        let err = (&tmp - x).norm_max();
        if err > 1e-10 * x.norm_max().max(f64::MIN_POSITIVE) {
            return Err(Error::Numerical(format!(
                "Floquet: the system matrices are not first harmonics of the rotor angle \
                 (mismatch {err:e}); the monodromy integration assumes they are"
            )));
        }
    }
    Ok(h)
}

/// Undamped modes of the time-averaged system, lowest first: (ω² per mode, M0-normalised Q).
fn averaged_basis(m0: &Mat<f64>, k0: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>)> {
    let n = m0.nrows();
    let ms = Mat::from_fn(n, n, |i, j| 0.5 * (m0[(i, j)] + m0[(j, i)]));
    let ks = Mat::from_fn(n, n, |i, j| 0.5 * (k0[(i, j)] + k0[(j, i)]));
    let llt = ms.llt(Side::Lower).map_err(|_| {
        Error::Numerical("Floquet: the time-averaged mass matrix is not positive definite".into())
    })?;
    let l = llt.L().to_owned();
    let mut z = ks.clone();
    l.as_ref().solve_lower_triangular_in_place(z.as_mut());
    let mut s = z.transpose().to_owned();
    l.as_ref().solve_lower_triangular_in_place(s.as_mut());
    let s = Mat::from_fn(n, n, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
    let evd = s
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| Error::Numerical(format!("Floquet basis: {e:?}")))?;
    let w2: Vec<f64> = evd.S().column_vector().iter().copied().collect();
    let mut q = evd.U().to_owned();
    l.transpose().solve_upper_triangular_in_place(q.as_mut());
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| w2[a].total_cmp(&w2[b]));
    let q = Mat::from_fn(n, n, |i, j| q[(i, order[j])]);
    Ok((order.iter().map(|&j| w2[j]).collect(), q))
}

/// The monodromy matrix and what is needed to analyse its eigenvectors.
pub struct Monodromy {
    /// Φ(T) of the reduced first-order state [r; ṙ], 2m × 2m.
    pub phi: Mat<f64>,
    /// Period T = 2π/|Ω|, s.
    pub period: f64,
    /// Integration steps over the period.
    pub steps: usize,
    /// Basis Q (n × m): z = Q r.
    pub basis: Mat<f64>,
    /// Displacement rows of Φ(t_s) at the sample times t_s = s T / S, m × 2m each.
    samples: Vec<Mat<f64>>,
    /// ω h of the fastest basis mode.
    pub resolution: f64,
    /// Step size, s.
    pub h: f64,
    /// ω² of the basis modes.
    basis_w2: Vec<f64>,
    speed: f64,
    nmax: f64,
}

impl Monodromy {
    /// Relative frequency error of the integration at frequency `w` (rad/s) including the
    /// blade harmonics' shifts.
    fn relative_error(&self, w: f64) -> f64 {
        let x = (w + (0.5 * self.nmax + 1.0) * self.speed) * self.h;
        phase_error(x) / x.max(f64::MIN_POSITIVE)
    }
}

/// Integrates the monodromy matrix of `sys` at constant speed `speed` ≠ 0 (rad/s).
pub fn monodromy(sys: &BladedSystem, speed: f64, opts: &FloquetOptions) -> Result<Monodromy> {
    monodromy_for(sys, speed, opts, None)
}

/// [`monodromy`] with steps chosen to resolve the lowest `wanted` modes (`None`: all).
pub(crate) fn monodromy_for(
    sys: &BladedSystem,
    speed: f64,
    opts: &FloquetOptions,
    wanted: Option<usize>,
) -> Result<Monodromy> {
    if speed == 0.0 || !speed.is_finite() {
        return Err(Error::Argument(format!(
            "Floquet: speed = {speed}: the monodromy needs a finite, non-zero speed"
        )));
    }
    if !(opts.resolution > 0.0 && opts.resolution <= 2.0) {
        return Err(Error::Argument(format!(
            "Floquet: resolution = {}: allowed 0 < ω h ≤ 2",
            opts.resolution
        )));
    }
    let n = sys.n();
    let [hm, hc, hk] = harmonic_split(sys, speed)?;
    let (w2, qfull) = averaged_basis(&hm.x0, &hk.x0)?;
    if !(opts.basis_cutoff.is_finite() && opts.basis_cutoff >= 1.0) {
        return Err(Error::Argument(format!(
            "Floquet: basis_cutoff = {}: allowed a finite factor ≥ 1",
            opts.basis_cutoff
        )));
    }
    let nmax = sys.stages.iter().map(|s| s.blades.len()).max().unwrap_or(0) as f64;
    let m = match (opts.basis_modes, wanted) {
        (Some(k), _) => k.clamp(1, n),
        (None, Some(k)) if opts.reduce => {
            let top = (k + 6).min(n - 1);
            let cutoff =
                opts.basis_cutoff * (w2[top].abs().sqrt() + (0.5 * nmax + 1.0) * speed.abs());
            let within = w2.iter().filter(|v| v.abs().sqrt() <= cutoff).count();
            within.max(top + 7).min(n)
        }
        _ => n,
    };
    let q = qfull.subcols(0, m).to_owned();
    let (rm, rc, rk) = (hm.reduce(&q), hc.reduce(&q), hk.reduce(&q));
    let basis_w2 = w2[..m].to_vec();
    let period = std::f64::consts::TAU / speed.abs();
    // Fastest rate in the reduced system: stiffness, damping/gyroscopics, blade harmonics.
    // Highest basis frequency to resolve: all, or 1.5× the (wanted + 6)-th; the blade
    // harmonics shift frequencies by up to n/2 Ω. Faster modes are found unresolved
    // afterwards (their basis frequency) and dropped.
    let top = match wanted {
        Some(k) => (k + 6).min(m - 1),
        None => m - 1,
    };
    let wmax = w2[..=top].iter().fold(0.0f64, |a, v| a.max(v.abs())).sqrt()
        * if top < m - 1 { 1.5 } else { 1.0 };
    let wcap = wmax + (0.5 * nmax + 2.0) * speed.abs();
    let mut steps = opts
        .steps
        .unwrap_or_else(|| (wcap * period / opts.resolution).ceil() as usize)
        .max(16);
    if steps > 2_000_000 {
        return Err(Error::Argument(format!(
            "Floquet: {steps} steps per revolution needed at {speed} rad/s (fastest basis mode \
             {wmax:.4e} rad/s): use fewer basis modes or a higher speed"
        )));
    }
    // Samples resolve harmonics up to the fastest mode plus the blade harmonics.
    let s_min = 2 * ((wcap / speed.abs()).ceil() as usize) + 2 * nmax as usize + 8;
    let stride = (steps / s_min).max(1);
    steps = steps.div_ceil(stride) * stride;
    let n_samples = steps / stride;
    let bytes = n_samples as f64 * (m * 2 * m) as f64 * 8.0;
    if bytes > 1.0e9 {
        return Err(Error::Argument(format!(
            "Floquet: {n_samples} samples of a {m}-mode basis need {:.1} GB: use fewer basis modes",
            bytes / 1e9
        )));
    }
    let h = period / steps as f64;
    let (c, a, b) = gauss3();
    let mut a2 = [[0.0; 3]; 3];
    let mut ba = [0.0; 3];
    for i in 0..3 {
        for j in 0..3 {
            a2[i][j] = (0..3).map(|l| a[i][l] * a[l][j]).sum();
            ba[j] += b[i] * a[i][j];
        }
    }
    let two = 2 * m;
    let mut pd = Mat::<f64>::zeros(m, two);
    let mut pv = Mat::<f64>::zeros(m, two);
    for i in 0..m {
        pd[(i, i)] = 1.0;
        pv[(i, m + i)] = 1.0;
    }
    let mut mi = [Mat::zeros(m, m), Mat::zeros(m, m), Mat::zeros(m, m)];
    let mut ci = mi.clone();
    let mut ki = mi.clone();
    let mut g = Mat::<f64>::zeros(3 * m, 3 * m);
    let mut rhs = Mat::<f64>::zeros(3 * m, two);
    let mut x1 = Mat::<f64>::zeros(m, two);
    let mut samples = Vec::with_capacity(n_samples);
    for step in 0..steps {
        if step % stride == 0 {
            samples.push(pd.clone());
        }
        let t = step as f64 * h;
        for s in 0..3 {
            let eta = speed * (t + c[s] * h);
            rm.at(eta, &mut mi[s]);
            rc.at(eta, &mut ci[s]);
            rk.at(eta, &mut ki[s]);
        }
        for i in 0..3 {
            for j in 0..3 {
                let (ha, h2a) = (h * a[i][j], h * h * a2[i][j]);
                let d = if i == j { 1.0 } else { 0.0 };
                for cc in 0..m {
                    for r in 0..m {
                        g[(i * m + r, j * m + cc)] =
                            d * mi[i][(r, cc)] + ha * ci[i][(r, cc)] + h2a * ki[i][(r, cc)];
                    }
                }
            }
            // RHS_i = −C_i Φ_v − K_i (Φ_d + h c_i Φ_v).
            for cc in 0..two {
                for r in 0..m {
                    x1[(r, cc)] = pd[(r, cc)] + h * c[i] * pv[(r, cc)];
                }
            }
            matmul(
                rhs.as_mut().subrows_mut(i * m, m),
                Accum::Replace,
                ci[i].as_ref(),
                pv.as_ref(),
                -1.0,
                Par::Seq,
            );
            matmul(
                rhs.as_mut().subrows_mut(i * m, m),
                Accum::Add,
                ki[i].as_ref(),
                x1.as_ref(),
                -1.0,
                Par::Seq,
            );
        }
        let lu = g.partial_piv_lu();
        lu.solve_in_place(rhs.as_mut());
        for i in 0..3 {
            let vi = rhs.as_ref().subrows(i * m, m);
            // Φ_d += h Φ_v + h² Σ (bᵀa)_i V_i, then Φ_v += h Σ b_i V_i.
            if i == 0 {
                for cc in 0..two {
                    for r in 0..m {
                        pd[(r, cc)] += h * pv[(r, cc)];
                    }
                }
            }
            let (fd, fv) = (h * h * ba[i], h * b[i]);
            for cc in 0..two {
                for r in 0..m {
                    pd[(r, cc)] += fd * vi[(r, cc)];
                    pv[(r, cc)] += fv * vi[(r, cc)];
                }
            }
        }
        if !pd[(0, 0)].is_finite() {
            return Err(Error::Diverged {
                time: t,
                dof: "monodromy".into(),
                value: pd[(0, 0)],
                reason: "Floquet integration produced a non-finite value".into(),
            });
        }
    }
    let mut phi = Mat::<f64>::zeros(two, two);
    phi.as_mut().subrows_mut(0, m).copy_from(&pd);
    phi.as_mut().subrows_mut(m, m).copy_from(&pv);
    Ok(Monodromy {
        phi,
        period,
        steps,
        basis: q,
        samples,
        resolution: wcap * h,
        h,
        basis_w2,
        speed: speed.abs(),
        nmax,
    })
}

/// Principal Floquet exponents λ = ln μ / T (Im λ in (−Ω/2, Ω/2]) of `sys` at `speed`.
pub fn floquet_exponents(
    sys: &BladedSystem,
    speed: f64,
    opts: &FloquetOptions,
) -> Result<Vec<c64>> {
    let mono = monodromy(sys, speed, opts)?;
    let (mu, _) = eigen_balanced(&mono.phi)?;
    Ok(mu.iter().map(|&u| log_c(u) / mono.period).collect())
}

fn log_c(u: c64) -> c64 {
    c64::new(u.norm().ln(), u.arg())
}

/// Eigenvalues and eigenvectors of a real matrix, balanced first.
fn eigen_balanced(a: &Mat<f64>) -> Result<(Vec<c64>, Mat<c64>)> {
    let mut b = a.clone();
    let d = balance(&mut b);
    let evd = b
        .eigen()
        .map_err(|e| Error::Numerical(format!("Floquet: eigenvalues of the monodromy: {e:?}")))?;
    let vals: Vec<c64> = evd.S().column_vector().iter().copied().collect();
    let u = evd.U();
    let v = Mat::from_fn(a.nrows(), a.ncols(), |i, j| u[(i, j)] * d[i]);
    Ok((vals, v))
}
