//! The arithmetic of a Krylov basis: real (`f64`) when the shift is real, so that the
//! operator (A − σI)⁻¹ is real, and complex (`c64`) otherwise.

use faer::{c64, Mat, MatRef};

use crate::error::{Error, Result};
use crate::linalg::band::BandScalar;

/// Scalars of a Krylov basis and its shift-invert operator.
pub(crate) trait KrylovScalar:
    BandScalar + faer::traits::ComplexField<Real = f64> + std::ops::Mul<f64, Output = Self>
{
    /// The value as a complex number.
    fn to_c64(self) -> c64;
    /// The real number `x`.
    fn from_f64(x: f64) -> Self;
    /// The shift `sigma` in this arithmetic; `None` when it is complex and this is real.
    fn from_shift(sigma: c64) -> Option<Self>;
    /// Eigenvalues and eigenvectors (columns) of a square matrix.
    fn eigen(h: MatRef<'_, Self>) -> Result<(Vec<c64>, Mat<c64>)>;
    /// Vectors of this arithmetic spanning the eigenvectors `keep` (columns of `y`, of the
    /// eigenvalues `theta`), in order. For real arithmetic a complex eigenvector gives Re y
    /// and Im y, which also span ȳ, and an eigenvector whose conjugate partner is kept gives
    /// nothing more; a real eigenvalue gives one real vector.
    fn span_of(theta: &[c64], y: &Mat<c64>, keep: &[usize]) -> Vec<Vec<Self>>;
    /// The inner product aᴴ b.
    fn dot(a: &[Self], b: &[Self]) -> Self;
    /// The value divided by the real number `x`.
    fn div_real(self, x: f64) -> Self;
}

fn eig_err(e: impl std::fmt::Debug) -> Error {
    Error::Numerical(format!("Krylov: projected eigenproblem failed: {e:?}"))
}

fn eigen_parts(evd: faer::linalg::solvers::Eigen<f64>) -> (Vec<c64>, Mat<c64>) {
    let theta = evd.S().column_vector().iter().copied().collect();
    (theta, evd.U().to_owned())
}

impl KrylovScalar for f64 {
    fn to_c64(self) -> c64 {
        c64::new(self, 0.0)
    }
    fn from_f64(x: f64) -> Self {
        x
    }
    fn from_shift(sigma: c64) -> Option<Self> {
        (sigma.im == 0.0).then_some(sigma.re)
    }
    fn eigen(h: MatRef<'_, f64>) -> Result<(Vec<c64>, Mat<c64>)> {
        // The complex solver on the real matrix: its eigenvectors of near-multiple pairs
        // (x/y planes) are accurate enough to span invariant subspaces, which those of the
        // real solver are not always. H is at most a few dozen columns.
        let hc = Mat::from_fn(h.nrows(), h.ncols(), |i, j| c64::new(h[(i, j)], 0.0));
        hc.eigen().map(eigen_parts).map_err(eig_err)
    }
    fn span_of(theta: &[c64], y: &Mat<c64>, keep: &[usize]) -> Vec<Vec<f64>> {
        let mut out = Vec::with_capacity(2 * keep.len());
        let n2 = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>();
        for &c in keep {
            let t = theta[c];
            let tol = 1e-8 * t.norm();
            let real = t.im.abs() <= tol;
            let partner_kept = keep
                .iter()
                .any(|&d| theta[d].im > tol && (theta[d] - t.conj()).norm() <= tol);
            if t.im < -tol && partner_kept {
                continue;
            }
            let col = y.col_as_slice(c);
            let re: Vec<f64> = col.iter().map(|v| v.re).collect();
            let im: Vec<f64> = col.iter().map(|v| v.im).collect();
            if real {
                // A real eigenvalue has a real eigenvector up to a phase: its larger part.
                out.push(if n2(&re) >= n2(&im) { re } else { im });
            } else {
                out.extend([re, im]);
            }
        }
        out
    }
    fn div_real(self, x: f64) -> f64 {
        self / x
    }
    fn dot(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| x * y).sum()
    }
}

impl KrylovScalar for c64 {
    fn to_c64(self) -> c64 {
        self
    }
    fn from_f64(x: f64) -> Self {
        c64::new(x, 0.0)
    }
    fn from_shift(sigma: c64) -> Option<Self> {
        Some(sigma)
    }
    fn eigen(h: MatRef<'_, c64>) -> Result<(Vec<c64>, Mat<c64>)> {
        h.to_owned().eigen().map(eigen_parts).map_err(eig_err)
    }
    fn span_of(_theta: &[c64], y: &Mat<c64>, keep: &[usize]) -> Vec<Vec<c64>> {
        keep.iter().map(|&c| y.col_as_slice(c).to_vec()).collect()
    }
    fn div_real(self, x: f64) -> c64 {
        self / x
    }
    fn dot(a: &[c64], b: &[c64]) -> c64 {
        a.iter().zip(b).map(|(x, y)| x.conj() * y).sum()
    }
}
