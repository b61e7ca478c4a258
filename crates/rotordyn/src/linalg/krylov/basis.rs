//! A Krylov decomposition S V_k = V_k H_k + v_k bᴴ with orthonormal columns, expanded by
//! Arnoldi steps and restarted by the Krylov–Schur rule (keep a partial Schur basis of the
//! wanted Ritz values).

use faer::linalg::matmul::matmul;
use faer::{c64, Accum, Mat, Par};

use super::operator::ShiftInvert;
use super::scalar::KrylovScalar;
use crate::error::{Error, Result};

/// Deterministic pseudo-random numbers in [−1, 1) for start vectors.
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// The next number.
    pub(crate) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

/// Ritz values θ, unit Ritz vectors Y (columns, in the basis) and residual norms
/// ‖S V y − θ V y‖ = |β| |y_m| of the current basis.
pub(crate) struct Ritz {
    pub(crate) theta: Vec<c64>,
    pub(crate) y: Mat<c64>,
    pub(crate) residual: Vec<f64>,
}

/// The basis V (N × (m+1)) and the projected matrix H ((m+1) × m), real or complex.
pub(crate) struct KrylovBasis<T: KrylovScalar> {
    v: Mat<T>,
    h: Mat<T>,
    /// Columns of V that carry the decomposition; column `k` is the next (residual) vector.
    k: usize,
    w: Mat<T>,
    coef: Mat<T>,
    rng: Lcg,
}

impl<T: KrylovScalar> KrylovBasis<T> {
    /// Storage for bases of up to `m` vectors of length `n_state`.
    pub(crate) fn new(n_state: usize, m: usize, seed: u64) -> KrylovBasis<T> {
        KrylovBasis {
            v: Mat::zeros(n_state, m + 1),
            h: Mat::zeros(m + 1, m),
            k: 0,
            w: Mat::zeros(n_state, 1),
            coef: Mat::zeros(m + 1, 1),
            rng: Lcg(seed),
        }
    }

    /// Maximum basis size m.
    pub(crate) fn max_dim(&self) -> usize {
        self.h.ncols()
    }

    /// Starts from a real pseudo-random vector (a real start keeps the Krylov space of a real
    /// operator closed under conjugation, so conjugate pairs converge together).
    pub(crate) fn start_random(&mut self) {
        self.k = 0;
        self.h.fill(T::ZERO);
        for i in 0..self.v.nrows() {
            self.v[(i, 0)] = T::from_f64(self.rng.next());
        }
        normalize_col(&mut self.v, 0);
    }

    /// Arnoldi steps until the basis has `m` vectors.
    pub(crate) fn expand(&mut self, op: &mut ShiftInvert<T>, m: usize) -> Result<()> {
        let n = self.v.nrows();
        let m = m.min(self.max_dim()).min(n);
        let one = T::ONE;
        while self.k < m {
            let j = self.k;
            op.apply(self.v.col_as_slice(j), self.w.col_as_slice_mut(0));
            if !self.w.col_as_slice(0).iter().all(|v| v.finite()) {
                return Err(Error::Numerical(
                    "Krylov: the shift-invert operator produced non-finite values".into(),
                ));
            }
            let before = col_norm(self.w.col_as_slice(0));
            // h_{0..=j, j} = V_{0..=j}ᴴ w over two Gram–Schmidt passes.
            for i in 0..=j {
                self.h[(i, j)] = T::ZERO;
            }
            for _pass in 0..2 {
                let vj = self.v.as_ref().subcols(0, j + 1);
                let mut c = self.coef.as_mut().subrows_mut(0, j + 1);
                matmul(
                    c.as_mut(),
                    Accum::Replace,
                    vj.adjoint(),
                    self.w.as_ref(),
                    one,
                    Par::Seq,
                );
                matmul(self.w.as_mut(), Accum::Add, vj, c.as_ref(), -one, Par::Seq);
                for i in 0..=j {
                    self.h[(i, j)] += self.coef[(i, 0)];
                }
            }
            let beta = col_norm(self.w.col_as_slice(0));
            if beta <= 1e-13 * before || beta == 0.0 {
                // Invariant subspace: continue from a fresh vector orthogonal to the basis.
                self.h[(j + 1, j)] = T::ZERO;
                self.k = j + 1;
                if !self.fresh_residual() {
                    return Ok(());
                }
                continue;
            }
            self.h[(j + 1, j)] = T::from_f64(beta);
            let inv = 1.0 / beta;
            for i in 0..n {
                self.v[(i, j + 1)] = self.w[(i, 0)] * inv;
            }
            self.k = j + 1;
        }
        Ok(())
    }

    /// Replaces the residual vector (column k) by a pseudo-random real vector orthogonal to
    /// the basis and zeroes its coupling row of H; false when no such vector exists.
    pub(crate) fn fresh_residual(&mut self) -> bool {
        let (n, k) = (self.v.nrows(), self.k);
        if k >= n {
            return false;
        }
        let one = T::ONE;
        for _attempt in 0..3 {
            for i in 0..n {
                self.w[(i, 0)] = T::from_f64(self.rng.next());
            }
            let before = col_norm(self.w.col_as_slice(0));
            for _pass in 0..2 {
                let vk = self.v.as_ref().subcols(0, k);
                let mut c = self.coef.as_mut().subrows_mut(0, k);
                matmul(
                    c.as_mut(),
                    Accum::Replace,
                    vk.adjoint(),
                    self.w.as_ref(),
                    one,
                    Par::Seq,
                );
                matmul(self.w.as_mut(), Accum::Add, vk, c.as_ref(), -one, Par::Seq);
            }
            let after = col_norm(self.w.col_as_slice(0));
            if after > 1e-6 * before {
                for i in 0..n {
                    self.v[(i, k)] = self.w[(i, 0)].div_real(after);
                }
                for c in 0..k.min(self.h.ncols()) {
                    self.h[(k, c)] = T::ZERO;
                }
                return true;
            }
        }
        false
    }

    /// Ritz pairs of the current basis (size k).
    pub(crate) fn ritz(&self) -> Result<Ritz> {
        let k = self.k;
        let (theta, mut y) = T::eigen(self.h.as_ref().submatrix(0, 0, k, k))?;
        // Residual coupling: row k of H (the b row after a restart, β e_kᵀ after Arnoldi).
        let mut residual = Vec::with_capacity(k);
        for c in 0..k {
            let nrm = col_norm(y.col_as_slice(c));
            let s = if nrm > 0.0 { 1.0 / nrm } else { 0.0 };
            y.col_as_slice_mut(c).iter_mut().for_each(|v| *v *= s);
            let mut r = c64::new(0.0, 0.0);
            for i in 0..k {
                r += self.h[(k, i)].to_c64() * y[(i, c)];
            }
            residual.push(r.norm());
        }
        Ok(Ritz { theta, y, residual })
    }

    /// Keeps the span of the Ritz vectors `keep` (columns of `ritz.y`, most wanted first):
    /// Q = their orthonormalization (a partial Schur basis of H), V ← V Q, H ← Qᴴ H Q, and
    /// the coupling row b = row k of H times Q, zeroed when `lock_all` (deflation of pairs
    /// that have converged). Returns the new size.
    ///
    /// Errors when the kept vectors do not span an invariant subspace of H to 1e-10 (a
    /// nearly defective cluster): the decomposition would no longer hold.
    pub(crate) fn restart(&mut self, ritz: &Ritz, keep: &[usize], lock_all: bool) -> Result<usize> {
        let (n, k) = (self.v.nrows(), self.k);
        // Orthonormalize the kept Ritz vectors in order (modified Gram–Schmidt, twice); in
        // real arithmetic a complex Ritz vector contributes Re y and Im y, and its conjugate
        // nothing more.
        let cand = T::span_of(&ritz.theta, &ritz.y, keep);
        let mut q: Vec<Vec<T>> = Vec::with_capacity(cand.len());
        for mut u in cand {
            let n0 = col_norm(&u);
            for _ in 0..2 {
                for qi in &q {
                    let d = T::dot(qi, &u);
                    for (ui, &a) in u.iter_mut().zip(qi) {
                        *ui -= d * a;
                    }
                }
            }
            let nu = col_norm(&u);
            if nu > 1e-8 * n0 {
                u.iter_mut().for_each(|v| *v = v.div_real(nu));
                q.push(u);
            }
        }
        let p = q.len();
        let qm = Mat::from_fn(k, p, |i, j| q[j][i]);
        // New H block R = Qᴴ H_k Q and coupling row b = h_k Q.
        let hk = self.h.as_ref().submatrix(0, 0, k, k);
        let hq = hk * &qm;
        let r = qm.adjoint() * &hq;
        let defect = (&hq - &qm * &r).norm_l2();
        let hnorm = hk.norm_l2();
        if defect > 1e-10 * hnorm {
            return Err(Error::Numerical(format!(
                "Krylov: kept Ritz vectors are not invariant ({:.1e} relative)",
                defect / hnorm
            )));
        }
        let b: Vec<T> = (0..p)
            .map(|j| (0..k).fold(T::ZERO, |acc, i| acc + self.h[(k, i)] * qm[(i, j)]))
            .collect();
        let vq = self.v.as_ref().subcols(0, k) * &qm;
        for j in 0..p {
            for i in 0..n {
                self.v[(i, j)] = vq[(i, j)];
            }
        }
        for i in 0..n {
            self.v[(i, p)] = self.v[(i, k)];
        }
        self.h.fill(T::ZERO);
        for j in 0..p {
            for i in 0..p {
                self.h[(i, j)] = r[(i, j)];
            }
            self.h[(p, j)] = if lock_all { T::ZERO } else { b[j] };
        }
        self.k = p;
        Ok(p)
    }

    /// The state vector V y for a Ritz vector y of the current basis.
    pub(crate) fn lift(&self, y: &[c64], out: &mut [c64]) {
        out.fill(c64::new(0.0, 0.0));
        for (c, &yc) in y.iter().enumerate() {
            if yc == c64::new(0.0, 0.0) {
                continue;
            }
            for (o, &v) in out.iter_mut().zip(self.v.col_as_slice(c)) {
                *o += yc * v.to_c64();
            }
        }
    }
}

fn col_norm<T: KrylovScalar>(x: &[T]) -> f64 {
    x.iter().map(|v| v.abs2()).sum::<f64>().sqrt()
}

fn normalize_col<T: KrylovScalar>(v: &mut Mat<T>, j: usize) {
    let s = col_norm(v.col_as_slice(j));
    if s > 0.0 {
        v.col_as_slice_mut(j)
            .iter_mut()
            .for_each(|x| *x = x.div_real(s));
    }
}
