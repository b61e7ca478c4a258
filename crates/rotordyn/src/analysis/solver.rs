//! Eigen-solution strategy for one assembled system: uncoupled DOF blocks, each solved
//! densely (small blocks, or all modes wanted) or by the reduced basis with refinement
//! (large blocks, few modes), the basis built once for a whole speed sweep.

use faer::{c64, Mat};

use crate::assembly::{RotorSystem, SystemMatrices};
use crate::error::Result;
use crate::linalg::eig::{dense_quadratic_eigen, submatrix, uncoupled_blocks, QuadraticEigen};
use crate::linalg::reduced::{default_basis_size, lowest_quadratic_eigen_detailed, ReducedBasis};

/// Blocks with more DOFs than this use the reduced solver when only some modes are wanted.
pub const DENSE_LIMIT: usize = 120;

enum Method {
    Dense,
    Reduced(ReducedBasis),
    /// Nothing in the block depends on speed: solved once.
    Fixed(QuadraticEigen),
}

struct Block {
    idx: Vec<usize>,
    method: Method,
}

/// Eigen-solver set up for a system and a speed range.
pub struct EigenSolver<'a> {
    sys: &'a RotorSystem,
    blocks: Vec<Block>,
    n_wanted: Option<usize>,
}

impl<'a> EigenSolver<'a> {
    /// Prepares to solve at `speeds` for the lowest `n_wanted` modes (`None`: all modes).
    pub fn new(
        sys: &'a RotorSystem,
        speeds: &[f64],
        n_wanted: Option<usize>,
    ) -> Result<EigenSolver<'a>> {
        let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
        let at_lo = sys.matrices_at(lo);
        let at_hi = sys.matrices_at(hi);
        // Couplings from every matrix at both ends of the range, gyroscopics included.
        let blocks = uncoupled_blocks(&[
            &at_lo.m, &at_lo.c, &at_lo.k, &at_hi.m, &at_hi.c, &at_hi.k, &sys.g,
        ]);
        let blocks = blocks
            .into_iter()
            .map(|idx| {
                let sub = |a: &Mat<f64>| submatrix(a, &idx);
                let constant = sub(&sys.g).col_iter().all(|c| c.iter().all(|v| *v == 0.0))
                    && [
                        (&at_lo.m, &at_hi.m),
                        (&at_lo.c, &at_hi.c),
                        (&at_lo.k, &at_hi.k),
                    ]
                    .iter()
                    .all(|(a, b)| sub(a) == sub(b));
                let method = match n_wanted {
                    _ if constant && speeds.len() > 1 => Method::Fixed(dense_quadratic_eigen(
                        &sub(&at_lo.m),
                        &sub(&at_lo.c),
                        &sub(&at_lo.k),
                    )?),
                    Some(w) if idx.len() > DENSE_LIMIT => {
                        let m = sub(&at_lo.m);
                        let size = default_basis_size(w, idx.len());
                        // Speed-dependent bearings: half the basis from each end of the range.
                        let (ks, size) = if sub(&at_lo.k) != sub(&at_hi.k) {
                            (vec![sub(&at_lo.k), sub(&at_hi.k)], size.div_ceil(2))
                        } else {
                            (vec![sub(&at_lo.k)], size)
                        };
                        Method::Reduced(ReducedBasis::new(&m, &ks, size)?)
                    }
                    _ => Method::Dense,
                };
                Ok(Block { idx, method })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(EigenSolver {
            sys,
            blocks,
            n_wanted,
        })
    }

    /// Eigenpairs at `speed`, displacement parts embedded in the full DOF vector.
    pub fn solve(&self, speed: f64) -> Result<QuadraticEigen> {
        let n = self.sys.n();
        let mut values = Vec::new();
        let mut cols: Vec<(usize, Vec<c64>)> = Vec::new();
        for b in &self.blocks {
            let solved;
            let e = match &b.method {
                Method::Fixed(e) => e,
                method => {
                    let SystemMatrices { m, c, g, k } = self.sys.block_matrices_at(speed, &b.idx);
                    let d = Mat::from_fn(b.idx.len(), b.idx.len(), |i, j| {
                        c[(i, j)] + speed * g[(i, j)]
                    });
                    solved = match method {
                        Method::Reduced(basis) => {
                            let w = self.n_wanted.unwrap_or(0);
                            let r = lowest_quadratic_eigen_detailed(&m, &d, &k, w, basis)?;
                            accept_reduced(r)
                                .map_or_else(|| dense_quadratic_eigen(&m, &d, &k), Ok)?
                        }
                        _ => dense_quadratic_eigen(&m, &d, &k)?,
                    };
                    &solved
                }
            };
            for (j, &v) in e.values.iter().enumerate() {
                values.push(v);
                cols.push((
                    cols.len(),
                    b.idx
                        .iter()
                        .enumerate()
                        .map(|(i, _)| e.vectors[(i, j)])
                        .collect(),
                ));
            }
            let start = cols.len() - e.values.len();
            for c in &mut cols[start..] {
                let mut full = vec![c64::new(0.0, 0.0); n];
                for (i, &gi) in b.idx.iter().enumerate() {
                    full[gi] = c.1[i];
                }
                c.1 = full;
            }
        }
        let mut vectors = Mat::<c64>::zeros(n, values.len());
        for (j, (_, col)) in cols.iter().enumerate() {
            for i in 0..n {
                vectors[(i, j)] = col[i];
            }
        }
        Ok(QuadraticEigen { values, vectors })
    }
}

/// The refined eigenpairs of a reduced solve, or `None` when a pair failed to refine.
///
/// A projected estimate that is nearly real (ζ > 0.9) and does not refine to an oscillating
/// pair is the shadow of an overdamped (real) eigenvalue of the full problem, which modal
/// analysis does not report: it is dropped. Any other failure asks for a dense solve.
fn accept_reduced(r: crate::linalg::reduced::LowestEigen) -> Option<QuadraticEigen> {
    let keep: Vec<usize> = (0..r.eigen.values.len())
        .filter(|&j| {
            let l = r.eigen.values[j];
            j < r.n_rigid || r.converged[j] || -l.re / l.norm() <= 0.9
        })
        .collect();
    if keep.iter().any(|&j| j >= r.n_rigid && !r.converged[j]) {
        return None;
    }
    let n = r.eigen.vectors.nrows();
    Some(QuadraticEigen {
        values: keep.iter().map(|&j| r.eigen.values[j]).collect(),
        vectors: Mat::from_fn(n, keep.len(), |i, c| r.eigen.vectors[(i, keep[c])]),
    })
}
