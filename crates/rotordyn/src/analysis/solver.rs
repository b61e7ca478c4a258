//! Eigen-solution strategy for one assembled system: uncoupled DOF blocks, each solved
//! densely (small blocks, or all modes wanted) or by the reduced basis with refinement
//! (large blocks, few modes), the basis built once for a whole speed sweep.

use faer::{c64, Mat};

use crate::assembly::{RotorSystem, SystemMatrices};
use crate::error::Result;
use crate::linalg::eig::{
    dense_quadratic_eigen, submatrix, uncoupled_blocks, undamped_symmetric_eigen, QuadraticEigen,
};
use crate::linalg::reduced::{
    default_basis_size, lowest_from_projection, lowest_quadratic_eigen_detailed, ReducedBasis,
};

use super::band_cache::BandCache;

/// Blocks with more DOFs than this use the reduced solver when only some modes are wanted.
pub const DENSE_LIMIT: usize = 120;

enum Method {
    Dense,
    Reduced(ReducedBasis, Option<Box<BandCache>>),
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
                    _ if constant && speeds.len() > 1 => {
                        let (m, k) = (sub(&at_lo.m), sub(&at_lo.k));
                        let scale = (0..m.nrows())
                            .filter(|&i| m[(i, i)] > 0.0)
                            .map(|i| (k[(i, i)].abs() / m[(i, i)]).sqrt())
                            .fold(1.0, f64::max);
                        let c = sub(&at_lo.c);
                        let undamped = c.col_iter().all(|col| col.iter().all(|v| *v == 0.0));
                        let e = match undamped.then(|| undamped_symmetric_eigen(&m, &k)) {
                            Some(Some(e)) => e,
                            _ => dense_quadratic_eigen(&m, &c, &k)?,
                        };
                        Method::Fixed(lowest_only(e, n_wanted, scale))
                    }
                    Some(w) if idx.len() > DENSE_LIMIT => {
                        let m = sub(&at_lo.m);
                        let size = default_basis_size(w, idx.len());
                        // Speed-dependent bearings: half the basis from each end of the range.
                        let (ks, size) = if sub(&at_lo.k) != sub(&at_hi.k) {
                            (vec![sub(&at_lo.k), sub(&at_hi.k)], size.div_ceil(2))
                        } else {
                            (vec![sub(&at_lo.k)], size)
                        };
                        let basis = ReducedBasis::new(&m, &ks, size)?;
                        let cache = BandCache::new(sys, &idx, &basis, speeds).map(Box::new);
                        Method::Reduced(basis, cache)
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
        let mut parts: Vec<(std::borrow::Cow<QuadraticEigen>, &[usize])> = Vec::new();
        for b in &self.blocks {
            let e = match &b.method {
                Method::Fixed(e) => std::borrow::Cow::Borrowed(e),
                method => {
                    let cached = match method {
                        Method::Reduced(basis, Some(cache)) => self.cached(cache, speed, basis)?,
                        _ => None,
                    };
                    std::borrow::Cow::Owned(match cached {
                        Some(e) => e,
                        None => self.block_solve(method, speed, &b.idx)?,
                    })
                }
            };
            parts.push((e, &b.idx));
        }
        let total: usize = parts.iter().map(|(e, _)| e.values.len()).sum();
        let mut values = Vec::with_capacity(total);
        let mut vectors = Mat::<c64>::zeros(n, total);
        for (e, idx) in &parts {
            for (j, &v) in e.values.iter().enumerate() {
                let col = values.len();
                values.push(v);
                for (i, &gi) in idx.iter().enumerate() {
                    vectors[(gi, col)] = e.vectors[(i, j)];
                }
            }
        }
        Ok(QuadraticEigen { values, vectors })
    }

    /// A block solved from its dense matrices at `speed` (reduced with a dense fallback, or dense).
    fn block_solve(&self, method: &Method, speed: f64, idx: &[usize]) -> Result<QuadraticEigen> {
        let SystemMatrices { m, c, g, k } = self.sys.block_matrices_at(speed, idx);
        let d = Mat::from_fn(idx.len(), idx.len(), |i, j| c[(i, j)] + speed * g[(i, j)]);
        match method {
            Method::Reduced(basis, _) => {
                let w = self.n_wanted.unwrap_or(0);
                let r = lowest_quadratic_eigen_detailed(&m, &d, &k, w, basis)?;
                accept_reduced(r).map_or_else(|| dense_quadratic_eigen(&m, &d, &k), Ok)
            }
            _ => dense_quadratic_eigen(&m, &d, &k),
        }
    }
}

impl EigenSolver<'_> {
    /// A reduced solve from the cached banded block; `None` when the cache does not apply
    /// or a pair failed to refine (the caller then solves the block from dense matrices).
    fn cached(
        &self,
        cache: &BandCache,
        speed: f64,
        basis: &ReducedBasis,
    ) -> Result<Option<QuadraticEigen>> {
        let Some(p) = cache.at(self.sys, speed, basis.vectors()) else {
            return Ok(None);
        };
        let w = self.n_wanted.unwrap_or(0);
        let [pm, pd, pk] = &p.projected;
        Ok(accept_reduced(lowest_from_projection(
            &p.system,
            [pm, pd, pk],
            w,
            basis,
        )?))
    }
}

/// Margin of extra eigenvalues a fixed block keeps beyond the wanted ones (rigid-body pairs
/// and ties at the cut).
const FIXED_MARGIN: usize = 4;

/// The eigenpairs of a speed-independent block that a sweep for `n_wanted` modes can use:
/// the lowest `n_wanted` + margin by |λ| of those with Im λ ≥ 0 (conjugates of oscillating
/// modes are never reported) or near zero (rigid-body pairs are counted in twos), where
/// `scale` is the block's frequency scale √(max K_ii/M_ii).
fn lowest_only(e: QuadraticEigen, n_wanted: Option<usize>, scale: f64) -> QuadraticEigen {
    let Some(w) = n_wanted else { return e };
    let mut keep: Vec<usize> = (0..e.values.len())
        .filter(|&j| e.values[j].im >= 0.0 || e.values[j].norm() < 1e-3 * scale)
        .collect();
    keep.sort_by(|&a, &b| e.values[a].norm().total_cmp(&e.values[b].norm()));
    keep.truncate(2 * w + FIXED_MARGIN);
    keep.sort_unstable();
    QuadraticEigen {
        values: keep.iter().map(|&j| e.values[j]).collect(),
        vectors: Mat::from_fn(e.vectors.nrows(), keep.len(), |i, c| {
            e.vectors[(i, keep[c])]
        }),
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
