//! Lowest eigenpairs of (λ²M + λD + K) x = 0 for large banded systems.
//!
//! The problem is projected on a few undamped modes ([`ReducedBasis`]), the small projected
//! problem is solved densely, and every wanted eigenvalue is then refined on the full banded
//! problem by inverse iteration on the first-order form with a Rayleigh-functional shift
//! update. For the state matrix A = [[0, I], [−M⁻¹K, −M⁻¹D]], (A − σI)[x; v] = [a; b] is
//! equivalent to T(σ) x = −M b − D a − σ M a, v = a + σ x with T(σ) = σ²M + σD + K, so one
//! step costs one complex banded LU of order n.

use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{c64, Accum, Mat, Par, Side};

use super::band::{bandwidths, BandLu, BandMatrix};
use super::eig::{dense_quadratic_eigen, QuadraticEigen};
use crate::error::{Error, Result};

/// Relative residual below which an eigenpair counts as converged.
pub const REFINE_TOLERANCE: f64 = 1e-12;

/// Maximum number of inverse-iteration steps per eigenvalue.
const MAX_STEPS: usize = 16;

/// Eigenvalues with |λ| below this fraction of the frequency scale are rigid-body modes.
pub const RIGID_FRACTION: f64 = 1e-6;

/// Eigenvalues with Im λ above this fraction of the frequency scale are oscillating modes.
pub const OSCILLATING_FRACTION: f64 = 1e-9;

/// Number of basis vectors per stiffness for `n_wanted` modes of an `n`-DOF system.
pub fn default_basis_size(n_wanted: usize, n: usize) -> usize {
    (3 * n_wanted).max(n_wanted + 20).min(n)
}

/// Frequency scale √(max K_ii / M_ii), at least 1 (as in `analysis::modal::frequency_scale`).
#[cfg(test)]
fn frequency_scale(m: &Mat<f64>, k: &Mat<f64>) -> f64 {
    (0..m.nrows())
        .filter(|&i| m[(i, i)] > 0.0)
        .map(|i| (k[(i, i)].abs() / m[(i, i)]).sqrt())
        .fold(0.0, f64::max)
        .max(1.0)
}

/// An M-orthonormal basis of low undamped modes, built once per system.
#[derive(Debug, Clone)]
pub struct ReducedBasis {
    phi: Mat<f64>,
}

impl ReducedBasis {
    /// The `size` lowest modes of (sym K, M) for each K of `k_list`, merged and M-orthonormalized.
    ///
    /// sym K = (K + Kᵀ)/2; zero-frequency (rigid-body) modes are included. Vectors that are
    /// numerically dependent on earlier ones are dropped, so [`ReducedBasis::len`] may be less
    /// than `size · k_list.len()`. Errors: [`Error::Argument`] for inconsistent sizes or an
    /// empty list, [`Error::Numerical`] when M is not positive definite or the symmetric
    /// eigensolver fails.
    pub fn new(m: &Mat<f64>, k_list: &[Mat<f64>], size: usize) -> Result<ReducedBasis> {
        let n = m.nrows();
        if n == 0 || m.ncols() != n {
            return Err(Error::Argument(format!(
                "mass matrix must be square and non-empty, got {}×{}",
                n,
                m.ncols()
            )));
        }
        if k_list.is_empty() {
            return Err(Error::Argument(
                "reduced basis needs at least one stiffness matrix".into(),
            ));
        }
        if let Some(k) = k_list.iter().find(|k| k.nrows() != n || k.ncols() != n) {
            return Err(Error::Argument(format!(
                "stiffness is {}×{}, mass is {n}×{n}",
                k.nrows(),
                k.ncols()
            )));
        }
        if size == 0 {
            return Err(Error::Argument(
                "reduced basis size must be at least 1".into(),
            ));
        }
        let size = size.min(n);
        let llt = m
            .llt(Side::Lower)
            .map_err(|_| Error::Numerical("mass matrix is not positive definite".into()))?;
        let l = llt.L();
        let mut candidates = Mat::<f64>::zeros(n, size * k_list.len());
        for (ik, k) in k_list.iter().enumerate() {
            // A = L⁻¹ sym(K) L⁻ᵀ = L⁻¹ (L⁻¹ sym(K))ᵀ.
            let mut x = Mat::from_fn(n, n, |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
            solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
            let mut a = x.transpose().to_owned();
            solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
            let a = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
            let evd = a
                .self_adjoint_eigen(Side::Lower)
                .map_err(|e| Error::Numerical(format!("symmetric eigensolver failed: {e:?}")))?;
            let mut v = evd.U().subcols(0, size).to_owned();
            solve_upper_triangular_in_place(l.transpose(), v.as_mut(), Par::Seq);
            for j in 0..size {
                for i in 0..n {
                    candidates[(i, ik * size + j)] = v[(i, j)];
                }
            }
        }
        let mb = BandMatrix::from_dense(m)?;
        Ok(ReducedBasis {
            phi: m_orthonormalize(&mb, &candidates),
        })
    }

    /// Number of basis vectors.
    pub fn len(&self) -> usize {
        self.phi.ncols()
    }

    /// True when the basis has no vectors.
    pub fn is_empty(&self) -> bool {
        self.phi.ncols() == 0
    }

    /// Number of degrees of freedom of the full system.
    pub fn n(&self) -> usize {
        self.phi.nrows()
    }

    /// The basis vectors as columns (M-orthonormal).
    pub fn vectors(&self) -> &Mat<f64> {
        &self.phi
    }
}

/// Modified Gram–Schmidt in the M inner product, twice, dropping dependent columns.
fn m_orthonormalize(m: &BandMatrix<f64>, v: &Mat<f64>) -> Mat<f64> {
    let n = v.nrows();
    let mut q: Vec<Vec<f64>> = Vec::new();
    let mut mq: Vec<Vec<f64>> = Vec::new();
    let mut mw = vec![0.0; n];
    let m_norm = |w: &[f64], mw: &mut [f64]| -> f64 {
        m.mul_vec(w, mw);
        w.iter()
            .zip(mw.iter())
            .map(|(a, b)| a * b)
            .sum::<f64>()
            .max(0.0)
            .sqrt()
    };
    for j in 0..v.ncols() {
        let mut w: Vec<f64> = (0..n).map(|i| v[(i, j)]).collect();
        let norm0 = m_norm(&w, &mut mw);
        if norm0 == 0.0 || !norm0.is_finite() {
            continue;
        }
        for _ in 0..2 {
            for (qk, mqk) in q.iter().zip(&mq) {
                let c: f64 = w.iter().zip(mqk).map(|(a, b)| a * b).sum();
                for (wi, qi) in w.iter_mut().zip(qk) {
                    *wi -= c * qi;
                }
            }
        }
        let norm = m_norm(&w, &mut mw);
        if norm <= 1e-8 * norm0 {
            continue;
        }
        w.iter_mut().for_each(|x| *x /= norm);
        mw.iter_mut().for_each(|x| *x /= norm);
        q.push(w);
        mq.push(mw.clone());
    }
    Mat::from_fn(n, q.len(), |i, j| q[j][i])
}

/// Eigenpairs from [`lowest_quadratic_eigen_detailed`], with their accuracy.
#[derive(Debug, Clone)]
pub struct LowestEigen {
    /// Rigid-body pairs first, then the oscillating pairs by increasing |λ|.
    pub eigen: QuadraticEigen,
    /// Relative residual of each pair (see [`residual`]).
    pub residuals: Vec<f64>,
    /// Whether each pair was refined on the full problem to [`REFINE_TOLERANCE`].
    pub converged: Vec<bool>,
    /// Number of leading rigid-body pairs.
    pub n_rigid: usize,
}

/// Relative residual ‖T(λ)x‖ / ((|λ|²‖M‖ + |λ|‖D‖ + ‖K‖)‖x‖) of an eigenpair, Frobenius norms.
pub fn residual(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>, lambda: c64, x: &[c64]) -> f64 {
    let n = m.nrows();
    assert_eq!(x.len(), n, "residual: vector has the wrong length");
    let fro = |a: &Mat<f64>| {
        let mut s = 0.0;
        for j in 0..n {
            for i in 0..n {
                s += a[(i, j)] * a[(i, j)];
            }
        }
        s.sqrt()
    };
    let l2 = lambda * lambda;
    let mut r2 = 0.0;
    for i in 0..n {
        let mut s = c64::new(0.0, 0.0);
        for j in 0..n {
            s += (l2 * m[(i, j)] + lambda * d[(i, j)] + k[(i, j)]) * x[j];
        }
        r2 += s.norm_sqr();
    }
    let xn = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    let denom = (lambda.norm_sqr() * fro(m) + lambda.norm() * fro(d) + fro(k)) * xn;
    if denom == 0.0 {
        return if r2 == 0.0 { 0.0 } else { f64::INFINITY };
    }
    r2.sqrt() / denom
}

/// The lowest `n_wanted` oscillating eigenpairs (and the rigid-body pairs) of
/// (λ²M + λD + K) x = 0, refined on the full problem.
///
/// See [`lowest_quadratic_eigen_detailed`] for the contract; this drops the accuracy report.
pub fn lowest_quadratic_eigen(
    m: &Mat<f64>,
    d: &Mat<f64>,
    k: &Mat<f64>,
    n_wanted: usize,
    basis: &ReducedBasis,
) -> Result<QuadraticEigen> {
    Ok(lowest_quadratic_eigen_detailed(m, d, k, n_wanted, basis)?.eigen)
}

/// Banded M, D, K with a common band, and their norms.
#[derive(Debug, Clone)]
pub struct BandSystem {
    pub(crate) m: BandMatrix<f64>,
    pub(crate) d: BandMatrix<f64>,
    pub(crate) k: BandMatrix<f64>,
    pub(crate) norms: [f64; 3],
}

impl BandSystem {
    /// The problem λ²M + λD + K from band matrices of equal size and band.
    pub fn new(m: BandMatrix<f64>, d: BandMatrix<f64>, k: BandMatrix<f64>) -> BandSystem {
        BandSystem {
            norms: [m.norm_frobenius(), d.norm_frobenius(), k.norm_frobenius()],
            m,
            d,
            k,
        }
    }

    /// The banded problem of dense M, D, K (common band from their nonzeros).
    pub fn from_dense(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> Result<BandSystem> {
        let (kl, ku) = [m, d, k]
            .iter()
            .map(|a| bandwidths(a))
            .fold((0, 0), |(l, u), (kl, ku)| (l.max(kl), u.max(ku)));
        Ok(BandSystem::new(
            BandMatrix::from_dense_with(m, kl, ku)?,
            BandMatrix::from_dense_with(d, kl, ku)?,
            BandMatrix::from_dense_with(k, kl, ku)?,
        ))
    }

    /// Order of the problem.
    pub fn n(&self) -> usize {
        self.m.n
    }

    /// Frequency scale √(max K_ii / M_ii), at least 1 (as [`frequency_scale`]).
    pub(crate) fn frequency_scale(&self) -> f64 {
        (0..self.m.n)
            .filter(|&i| self.m.get(i, i) > 0.0)
            .map(|i| (self.k.get(i, i).abs() / self.m.get(i, i)).sqrt())
            .fold(0.0, f64::max)
            .max(1.0)
    }
}

/// Scratch space of the refinement of one eigenvalue.
pub(crate) struct Work {
    t: BandMatrix<c64>,
    lu: BandLu<c64>,
    pub(crate) mx: Vec<c64>,
    pub(crate) dx: Vec<c64>,
    pub(crate) kx: Vec<c64>,
    mv: Vec<c64>,
    rhs: Vec<c64>,
}

impl Work {
    /// Scratch for a system of order `n` with bandwidths `kl`, `ku`.
    pub(crate) fn new(n: usize, kl: usize, ku: usize) -> Work {
        Work {
            t: BandMatrix::zeros(n, kl, ku),
            lu: BandLu::empty(),
            mx: vec![c64::new(0.0, 0.0); n],
            dx: vec![c64::new(0.0, 0.0); n],
            kx: vec![c64::new(0.0, 0.0); n],
            mv: vec![c64::new(0.0, 0.0); n],
            rhs: vec![c64::new(0.0, 0.0); n],
        }
    }
}

fn dot(a: &[c64], b: &[c64]) -> c64 {
    a.iter().zip(b).map(|(x, y)| x.conj() * y).sum()
}

fn norm2(a: &[c64]) -> f64 {
    a.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt()
}

impl BandSystem {
    /// Computes M x, D x, K x into the work vectors.
    pub(crate) fn apply(&self, x: &[c64], w: &mut Work) {
        // One pass over the common band for all three products.
        let (n, kl, ku) = (self.m.n, self.m.kl, self.m.ku);
        let ld = kl + ku + 1;
        let zero = c64::new(0.0, 0.0);
        w.mx.fill(zero);
        w.dx.fill(zero);
        w.kx.fill(zero);
        let (md, dd, kd) = (&self.m.data, &self.d.data, &self.k.data);
        for (j, &xj) in x.iter().enumerate() {
            let i0 = j.saturating_sub(ku);
            let i1 = (j + kl).min(n - 1);
            let base = j * ld + ku - j;
            for i in i0..=i1 {
                let e = base + i;
                w.mx[i] += xj * md[e];
                w.dx[i] += xj * dd[e];
                w.kx[i] += xj * kd[e];
            }
        }
    }

    /// Relative residual of (λ, x) from the products in `w`.
    pub(crate) fn residual(&self, lambda: c64, x: &[c64], w: &Work) -> f64 {
        let l2 = lambda * lambda;
        let r: f64 = (0..x.len())
            .map(|i| (l2 * w.mx[i] + lambda * w.dx[i] + w.kx[i]).norm_sqr())
            .sum::<f64>()
            .sqrt();
        let [nm, nd, nk] = self.norms;
        let denom = (lambda.norm_sqr() * nm + lambda.norm() * nd + nk) * norm2(x);
        if denom == 0.0 {
            f64::INFINITY
        } else {
            r / denom
        }
    }

    /// Root of λ² x*Mx + λ x*Dx + x*Kx = 0 nearest `sigma` (one-sided Rayleigh functional).
    pub(crate) fn rayleigh(&self, x: &[c64], sigma: c64, w: &Work) -> c64 {
        let a = dot(x, &w.mx);
        let b = dot(x, &w.dx);
        let c = dot(x, &w.kx);
        if a.norm() == 0.0 {
            return sigma;
        }
        let disc = (b * b - 4.0 * a * c).sqrt();
        // Stable pair of roots: q = −(b ± √disc)/2 with the sign avoiding cancellation.
        let q = if (b.conj() * disc).re >= 0.0 {
            -(b + disc) * 0.5
        } else {
            -(b - disc) * 0.5
        };
        let r1 = q / a;
        let r2 = if q.norm() == 0.0 { r1 } else { c / q };
        let pick = if (r1 - sigma).norm() <= (r2 - sigma).norm() {
            r1
        } else {
            r2
        };
        if pick.re.is_finite() && pick.im.is_finite() {
            pick
        } else {
            sigma
        }
    }

    /// Inverse iteration with shift `sigma0` from `x0`; the shift follows the Rayleigh
    /// functional after `fixed_steps` steps. Returns the pair with the smallest residual.
    pub(crate) fn refine(
        &self,
        sigma0: c64,
        x0: &[c64],
        fixed_steps: usize,
        w: &mut Work,
    ) -> (c64, Vec<c64>, f64) {
        let n = x0.len();
        let s = 1.0 / norm2(x0);
        let mut x: Vec<c64> = x0.iter().map(|v| v * s).collect();
        let mut v: Vec<c64> = x.iter().map(|xi| sigma0 * xi).collect();
        let mut sigma = sigma0;
        let mut best = (sigma0, x.clone(), f64::INFINITY);
        let mut prev = f64::INFINITY;
        let mut last = sigma0;
        let mut settled = 0;
        for step in 0..=MAX_STEPS {
            self.apply(&x, w);
            let lambda = if step == 0 {
                sigma0
            } else {
                self.rayleigh(&x, sigma, w)
            };
            let res = self.residual(lambda, &x, w);
            if res < best.2 {
                best = (lambda, x.clone(), res);
            }
            if step == MAX_STEPS {
                break;
            }
            if res < REFINE_TOLERANCE {
                // The residual is normwise; low modes of stiff FE models gain accuracy in λ
                // for a step or two beyond it, until λ settles.
                settled += 1;
                if settled > 1 || (lambda - last).norm() <= 1e-14 * lambda.norm() {
                    break;
                }
            } else if step > fixed_steps + 3 && res > 0.5 * prev {
                break; // stagnation at the attainable accuracy
            }
            prev = res;
            last = lambda;
            // Once converged, further steps reuse the factors: σ is then so close to λ that
            // fixed-shift inverse iteration converges at once.
            if settled == 0 || step == 0 {
                if step >= fixed_steps {
                    sigma = lambda;
                }
                let (s2, tm, td, tk) = (sigma * sigma, &self.m.data, &self.d.data, &self.k.data);
                for (i, t) in w.t.data.iter_mut().enumerate() {
                    *t = s2 * tm[i] + sigma * td[i] + tk[i];
                }
                if w.lu.factor(&w.t).is_err() {
                    break; // σ is an eigenvalue to working precision
                }
            }
            // a = x, b = v: T(σ) x' = −M v − D x − σ M x, v' = x + σ x'.
            self.m.mul_vec(&v, &mut w.mv);
            for i in 0..n {
                w.rhs[i] = -(w.mv[i] + w.dx[i] + sigma * w.mx[i]);
            }
            w.lu.solve_in_place(&mut w.rhs);
            let nrm = norm2(&w.rhs);
            if nrm == 0.0 || !nrm.is_finite() {
                break;
            }
            let s = 1.0 / nrm;
            for i in 0..n {
                let xn = w.rhs[i] * s;
                v[i] = (x[i] + sigma * w.rhs[i]) * s;
                x[i] = xn;
            }
        }
        best
    }
}

/// True when unit vectors `a` and `b` are parallel to about 1e-6 in angle² terms.
fn parallel(a: &[c64], b: &[c64]) -> bool {
    dot(a, b).norm() > (1.0 - 1e-6) * norm2(a) * norm2(b)
}

/// The lowest `n_wanted` oscillating eigenpairs and the rigid-body pairs of
/// (λ²M + λD + K) x = 0, with residuals.
///
/// Contract:
/// * M is symmetric positive definite, D and K are real and general; all three are banded
///   (the common band is found from the nonzeros, so dense-but-banded input is fine).
/// * Let s = √(max K_ii/M_ii) (at least 1). The result holds first the eigenpairs of the
///   projected problem with |λ| < [`RIGID_FRACTION`]·s, unrefined and as the dense solver
///   returns them (a zero eigenvalue of the second-order problem appears as a ± pair), then up
///   to `n_wanted` eigenpairs with Im λ > [`OSCILLATING_FRACTION`]·s sorted by |λ|, each
///   refined on the full problem until its relative [`residual`] is below
///   [`REFINE_TOLERANCE`]. Conjugate pairs (λ̄, x̄) and real (overdamped) eigenvalues are not
///   returned. Fewer than `n_wanted` oscillating pairs come back when the basis holds fewer.
/// * Vectors are the displacement parts, unit 2-norm, one column per eigenvalue.
/// * A pair whose refinement fails or lands on an eigenpair already found (same λ, parallel
///   vector) is retried from the projected estimate with a fixed shift; if that fails too the
///   projected estimate is kept and flagged in [`LowestEigen::converged`].
/// * The eigenvalues are the lowest of the full problem only as far as the basis captures
///   them: a mode far from the span of the undamped modes can be missed.
///
/// Errors: [`Error::Argument`] for sizes that disagree with the basis, [`Error::Numerical`]
/// when the projected eigenproblem fails.
pub fn lowest_quadratic_eigen_detailed(
    m: &Mat<f64>,
    d: &Mat<f64>,
    k: &Mat<f64>,
    n_wanted: usize,
    basis: &ReducedBasis,
) -> Result<LowestEigen> {
    let n = basis.n();
    for (name, a) in [("mass", m), ("damping", d), ("stiffness", k)] {
        if a.nrows() != n || a.ncols() != n {
            return Err(Error::Argument(format!(
                "{name} matrix is {}×{}, the reduced basis has {n} DOFs",
                a.nrows(),
                a.ncols()
            )));
        }
    }
    let (kl, ku) = [m, d, k]
        .iter()
        .map(|a| bandwidths(a))
        .fold((0, 0), |(l, u), (kl, ku)| (l.max(kl), u.max(ku)));
    let sys = BandSystem::new(
        BandMatrix::from_dense_with(m, kl, ku)?,
        BandMatrix::from_dense_with(d, kl, ku)?,
        BandMatrix::from_dense_with(k, kl, ku)?,
    );
    let (mr, dr, kr) = (
        project(&sys.m, &basis.phi),
        project(&sys.d, &basis.phi),
        project(&sys.k, &basis.phi),
    );
    lowest_from_projection(&sys, [&mr, &dr, &kr], n_wanted, basis)
}

/// Φᵀ A Φ for a banded A.
pub fn project(a: &BandMatrix<f64>, phi: &Mat<f64>) -> Mat<f64> {
    let (n, nb) = (phi.nrows(), phi.ncols());
    let mut aphi = Mat::<f64>::zeros(n, nb);
    for j in 0..nb {
        a.mul_vec(phi.col_as_slice(j), aphi.col_as_slice_mut(j));
    }
    let mut r = Mat::<f64>::zeros(nb, nb);
    matmul(
        r.as_mut(),
        Accum::Replace,
        phi.transpose(),
        aphi.as_ref(),
        1.0,
        Par::Seq,
    );
    r
}

/// [`lowest_quadratic_eigen_detailed`] for a banded problem whose projections
/// `[ΦᵀMΦ, ΦᵀDΦ, ΦᵀKΦ]` on `basis` are already known.
pub fn lowest_from_projection(
    sys: &BandSystem,
    projected: [&Mat<f64>; 3],
    n_wanted: usize,
    basis: &ReducedBasis,
) -> Result<LowestEigen> {
    let n = basis.n();
    let (kl, ku) = (sys.m.kl, sys.m.ku);
    let phi = &basis.phi;
    let nb = phi.ncols();
    let [mr, dr, kr] = projected;
    let red = dense_quadratic_eigen(mr, dr, kr)?;

    let lift = |j: usize| -> Vec<c64> {
        let mut x = vec![c64::new(0.0, 0.0); n];
        for c in 0..nb {
            let y = red.vectors[(c, j)];
            if y == c64::new(0.0, 0.0) {
                continue;
            }
            for (xi, &p) in x.iter_mut().zip(phi.col_as_slice(c)) {
                *xi += y * p;
            }
        }
        let s = norm2(&x);
        if s > 0.0 {
            x.iter_mut().for_each(|v| *v /= s);
        }
        x
    };

    let scale = sys.frequency_scale();
    let rigid_tol = RIGID_FRACTION * scale;
    let osc_tol = OSCILLATING_FRACTION * scale;
    let mut work = Work::new(n, kl, ku);

    let mut values = Vec::new();
    let mut vecs: Vec<Vec<c64>> = Vec::new();
    let mut residuals = Vec::new();
    let mut converged = Vec::new();
    let mut cands = Vec::new();
    for (j, &lam) in red.values.iter().enumerate() {
        if lam.norm() < rigid_tol {
            let x = lift(j);
            sys.apply(&x, &mut work);
            residuals.push(sys.residual(lam, &x, &work));
            converged.push(false);
            values.push(lam);
            vecs.push(x);
        } else if lam.im > osc_tol {
            cands.push(j);
        }
    }
    let n_rigid = values.len();
    cands.sort_by(|&a, &b| red.values[a].norm().total_cmp(&red.values[b].norm()));
    // Keep the wanted ones plus any tied with the last of them (the order may swap on refinement).
    if cands.len() > n_wanted {
        let cut = if n_wanted == 0 {
            0
        } else {
            let last = red.values[cands[n_wanted - 1]].norm();
            n_wanted
                + cands[n_wanted..]
                    .iter()
                    .take_while(|&&j| red.values[j].norm() <= last * (1.0 + 1e-3))
                    .count()
        };
        cands.truncate(cut);
    }

    struct Found {
        lambda: c64,
        x: Vec<c64>,
        res: f64,
        ok: bool,
    }
    let mut found: Vec<Found> = Vec::new();
    let acceptable =
        |lam: c64, res: f64| res < REFINE_TOLERANCE && lam.im > osc_tol && lam.norm() >= rigid_tol;
    for &j in &cands {
        let sigma0 = red.values[j];
        let x0 = lift(j);
        let duplicate_of = |lam: c64, x: &[c64], found: &[Found]| {
            found
                .iter()
                .any(|f| (f.lambda - lam).norm() <= 1e-8 * lam.norm() && parallel(&f.x, x))
        };
        let (mut lam, mut x, mut res) = sys.refine(sigma0, &x0, 0, &mut work);
        let mut ok = acceptable(lam, res) && !duplicate_of(lam, &x, &found);
        if !ok {
            // Retry from the projected estimate: start orthogonal to the pairs it collided with
            // and hold the shift for a few steps so the nearest eigenvalue wins.
            let mut start = x0.clone();
            for f in found
                .iter()
                .filter(|f| (f.lambda - lam).norm() <= 1e-8 * lam.norm())
            {
                let c = dot(&f.x, &start);
                for (s, fx) in start.iter_mut().zip(&f.x) {
                    *s -= c * fx;
                }
            }
            if norm2(&start) < 1e-3 {
                start = x0.clone();
            }
            let (l2, x2, r2) = sys.refine(sigma0, &start, 4, &mut work);
            if acceptable(l2, r2) && !duplicate_of(l2, &x2, &found) {
                (lam, x, res, ok) = (l2, x2, r2, true);
            } else {
                // Keep the projected estimate.
                sys.apply(&x0, &mut work);
                res = sys.residual(sigma0, &x0, &work);
                (lam, x) = (sigma0, x0);
            }
        }
        found.push(Found {
            lambda: lam,
            x,
            res,
            ok,
        });
    }
    found.sort_by(|a, b| a.lambda.norm().total_cmp(&b.lambda.norm()));
    found.truncate(n_wanted);
    for f in found {
        values.push(f.lambda);
        vecs.push(f.x);
        residuals.push(f.res);
        converged.push(f.ok);
    }
    let vectors = Mat::from_fn(n, vecs.len(), |i, j| vecs[j][i]);
    Ok(LowestEigen {
        eigen: QuadraticEigen { values, vectors },
        residuals,
        converged,
        n_rigid,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::RotorSystem;
    use crate::model::{examples, Bearing, BearingKind, Coefficient, Model};

    fn damping(sys: &RotorSystem, speed: f64) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
        let mats = sys.matrices_at(speed);
        let d = Mat::from_fn(sys.n(), sys.n(), |i, j| {
            mats.c[(i, j)] + speed * mats.g[(i, j)]
        });
        (mats.m, d, mats.k)
    }

    /// Oscillating eigenvalues of the dense solver, by |λ|, optionally with λ = sμ scaled.
    fn dense_oscillating(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>, scaled: bool) -> Vec<c64> {
        let s = frequency_scale(m, k);
        let g = if scaled { s } else { 1.0 };
        let ms = Mat::from_fn(m.nrows(), m.ncols(), |i, j| g * g * m[(i, j)]);
        let ds = Mat::from_fn(m.nrows(), m.ncols(), |i, j| g * d[(i, j)]);
        let e = dense_quadratic_eigen(&ms, &ds, k).unwrap();
        let mut v: Vec<c64> = e
            .values
            .into_iter()
            .map(|l| l * g)
            .filter(|l| l.norm() >= RIGID_FRACTION * s && l.im > OSCILLATING_FRACTION * s)
            .collect();
        v.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        v
    }

    fn osc_err(a: &[c64], b: &[c64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(a, b)| (a - b).norm() / b.norm())
            .fold(0.0, f64::max)
    }

    fn dense_rigid_count(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> usize {
        let e = dense_quadratic_eigen(m, d, k).unwrap();
        let s = frequency_scale(m, k);
        e.values
            .iter()
            .filter(|l| l.norm() < RIGID_FRACTION * s)
            .count()
    }

    /// Checks the reduced solver against the dense one at each speed; returns the worst error.
    fn compare(model: &Model, speeds: &[f64], n_wanted: usize, tol: f64) -> f64 {
        let sys = RotorSystem::assemble(model).unwrap();
        let n = sys.n();
        let ks: Vec<Mat<f64>> = [speeds[0], *speeds.last().unwrap()]
            .iter()
            .map(|&s| sys.matrices_at(s).k)
            .collect();
        let m0 = sys.matrices_at(0.0).m;
        let basis = ReducedBasis::new(&m0, &ks, default_basis_size(n_wanted, n)).unwrap();
        let mut worst = 0.0f64;
        for &speed in speeds {
            let (m, d, k) = damping(&sys, speed);
            let out = lowest_quadratic_eigen_detailed(&m, &d, &k, n_wanted, &basis).unwrap();
            let dense = dense_oscillating(&m, &d, &k, true);
            let plain = dense_oscillating(&m, &d, &k, false);
            let plain_err = osc_err(&out.eigen.values[out.n_rigid..], &plain);
            eprintln!("n = {n}, speed {speed}: unscaled dense differs by {plain_err:.1e}");
            assert!(plain_err < 1e-7, "unscaled dense differs by {plain_err:e}");
            assert_eq!(
                out.n_rigid,
                dense_rigid_count(&m, &d, &k),
                "rigid count at {speed}"
            );
            let osc = &out.eigen.values[out.n_rigid..];
            assert_eq!(osc.len(), n_wanted);
            for (i, (a, b)) in osc.iter().zip(&dense).enumerate() {
                let rel = (a - b).norm() / b.norm();
                worst = worst.max(rel);
                assert!(
                    rel < tol,
                    "speed {speed}, mode {i}: reduced {a}, dense {b}, rel {rel:e}"
                );
                assert!(
                    out.converged[out.n_rigid + i],
                    "mode {i} at {speed} not converged"
                );
            }
            // Residuals reported agree with the dense check and are small.
            for (j, &r) in out.residuals.iter().enumerate().skip(out.n_rigid) {
                let x: Vec<c64> = (0..n).map(|i| out.eigen.vectors[(i, j)]).collect();
                let rd = residual(&m, &d, &k, out.eigen.values[j], &x);
                assert!(
                    r < REFINE_TOLERANCE && rd < 1e-11,
                    "residual {r:e} / {rd:e}"
                );
            }
        }
        worst
    }

    fn modified_bearings(mut model: Model) -> Model {
        use Coefficient::Constant as C;
        let nodes: Vec<usize> = model.bearings.iter().map(|b| b.node).collect();
        model.bearings = nodes
            .iter()
            .enumerate()
            .map(|(i, &node)| Bearing {
                node,
                link: None,
                kind: BearingKind::Bearing,
                speeds: vec![],
                k: [C(1.0e6 + 2e5 * i as f64), C(3.0e5), C(-4.0e5), C(1.4e6)],
                c: [C(800.0), C(50.0), C(70.0), C(1200.0)],
                m: [C(0.0), C(0.0), C(0.0), C(0.0)],
                axial: [C(0.0), C(0.0)],
                tag: format!("bearing {i}"),
            })
            .collect();
        model
    }

    #[test]
    fn friswell_matches_dense() {
        for elements in [6, 60] {
            let worst = compare(&examples::friswell_5_9_1(elements), &[0.0, 800.0], 12, 1e-9);
            eprintln!("friswell {elements}: worst relative difference {worst:e}");
        }
    }

    #[test]
    fn damped_cross_coupled_bearings_match_dense() {
        for elements in [6, 60] {
            let model = modified_bearings(examples::friswell_5_9_1(elements));
            let worst = compare(&model, &[0.0, 800.0], 12, 1e-9);
            eprintln!("cross-coupled {elements}: worst relative difference {worst:e}");
        }
    }

    #[test]
    fn free_free_rotor_has_rigid_modes() {
        let mut model = examples::friswell_5_9_1(12);
        model.bearings.clear();
        let worst = compare(&model, &[0.0, 800.0], 12, 1e-9);
        eprintln!("free-free: worst relative difference {worst:e}");
        let sys = RotorSystem::assemble(&model).unwrap();
        let (m, d, k) = damping(&sys, 0.0);
        let basis = ReducedBasis::new(&m, &[k.clone()], 36).unwrap();
        let out = lowest_quadratic_eigen_detailed(&m, &d, &k, 4, &basis).unwrap();
        // Six rigid-body motions, each a double zero of the first-order form.
        assert_eq!(out.n_rigid, 12);
    }

    #[test]
    fn basis_is_m_orthonormal() {
        let sys = RotorSystem::assemble(&examples::friswell_5_9_1(12)).unwrap();
        let a = sys.matrices_at(0.0);
        let b = sys.matrices_at(1000.0);
        let k2 = Mat::from_fn(sys.n(), sys.n(), |i, j| 2.0 * b.k[(i, j)]);
        let basis = ReducedBasis::new(&a.m, &[a.k.clone(), k2], 20).unwrap();
        assert!(basis.len() >= 20 && basis.len() <= 40);
        let p = basis.vectors();
        let g = p.transpose() * &a.m * p;
        for i in 0..basis.len() {
            for j in 0..basis.len() {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (g[(i, j)] - e).abs() < 1e-10,
                    "gram ({i}, {j}) = {}",
                    g[(i, j)]
                );
            }
        }
    }

    #[test]
    fn bad_sizes_are_errors() {
        let m = Mat::<f64>::identity(3, 3);
        assert!(ReducedBasis::new(&m, &[], 2).is_err());
        assert!(ReducedBasis::new(&m, &[Mat::zeros(2, 2)], 2).is_err());
        let notpd = Mat::<f64>::zeros(3, 3);
        assert!(matches!(
            ReducedBasis::new(&notpd, &[m.clone()], 2),
            Err(Error::Numerical(_))
        ));
        let basis = ReducedBasis::new(&m, &[m.clone()], 2).unwrap();
        let z = Mat::<f64>::zeros(4, 4);
        assert!(lowest_quadratic_eigen(&z, &z, &z, 1, &basis).is_err());
    }

    #[test]
    fn default_size_rule() {
        assert_eq!(default_basis_size(12, 1000), 36);
        assert_eq!(default_basis_size(2, 1000), 22);
        assert_eq!(default_basis_size(12, 30), 30);
    }
}
