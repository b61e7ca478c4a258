//! Eigenvalues of the first-order form of M q̈ + D q̇ + K q = 0.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat, Side};

use crate::error::{Error, Result};

/// Eigenvalues λ and the displacement part of their eigenvectors (columns).
#[derive(Debug, Clone)]
pub struct QuadraticEigen {
    /// Eigenvalues.
    pub values: Vec<c64>,
    /// Displacement parts of the right eigenvectors, one column per eigenvalue.
    pub vectors: Mat<c64>,
}

/// Solves M⁻¹ X for a symmetric positive definite (else general) M.
fn mass_solve(m: &Mat<f64>, rhs: &Mat<f64>) -> Result<Mat<f64>> {
    match m.llt(Side::Lower) {
        Ok(llt) => Ok(llt.solve(rhs)),
        Err(_) => {
            let lu = m.partial_piv_lu();
            let x = lu.solve(rhs);
            if x.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
                return Err(Error::Numerical(
                    "mass matrix is singular: every degree of freedom needs mass or inertia".into(),
                ));
            }
            Ok(x)
        }
    }
}

/// All eigenpairs of (λ²M + λD + K) x = 0 through the dense 2n×2n state matrix.
pub fn dense_quadratic_eigen(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> Result<QuadraticEigen> {
    let n = m.nrows();
    let mk = mass_solve(m, k)?;
    let md = mass_solve(m, d)?;
    let mut a = Mat::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -mk[(i, j)];
            a[(n + i, n + j)] = -md[(i, j)];
        }
    }
    let evd = a
        .eigen()
        .map_err(|e| Error::Numerical(format!("eigenvalue iteration did not converge: {e:?}")))?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let values: Vec<c64> = s.iter().copied().collect();
    let mut vectors = Mat::<c64>::zeros(n, 2 * n);
    for j in 0..2 * n {
        for i in 0..n {
            vectors[(i, j)] = u[(i, j)];
        }
    }
    Ok(QuadraticEigen { values, vectors })
}
