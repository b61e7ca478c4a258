//! Eigen-solution strategy for one assembled system: uncoupled DOF blocks, each solved
//! densely (small blocks, or all modes wanted) or by shift-invert Krylov–Schur on its band
//! (large blocks, few modes), with the dense solver as the fallback of a failed Krylov solve.
//! Nothing n×n is formed for large blocks.

use std::sync::atomic::{AtomicUsize, Ordering};

use faer::{c64, Mat};

use crate::assembly::RotorSystem;
use crate::error::Result;
use crate::linalg::eig::{dense_quadratic_eigen, undamped_symmetric_eigen, QuadraticEigen};
use crate::linalg::krylov::{lowest_quadratic_krylov, KrylovOptions};

use super::band_cache::{band_blocks, BlockBands};
use super::reduced_cache::BandCache;
use crate::linalg::reduced::{
    default_basis_size, lowest_from_projection, lowest_quadratic_eigen_detailed, ReducedBasis,
};

/// Blocks with more DOFs than this use the Krylov solver when only some modes are wanted
/// (crossover measured on uniform shafts and the ROSS compressor: docs/benchmarks.md).
pub const DENSE_LIMIT: usize = 120;

/// Speed sweeps over blocks up to this size use the reduced basis of the lowest undamped
/// modes (built once, O(n³), then a few banded refinements per speed), cheaper per speed
/// than a Krylov solve; larger blocks use Krylov at every speed (linear in n).
pub const REDUCED_LIMIT: usize = 1200;

enum Method {
    Dense,
    Krylov,
    /// Reduced basis for a sweep, with its banded cache.
    Reduced(ReducedBasis, Option<Box<BandCache>>),
    /// Nothing in the block depends on speed: solved once.
    Fixed(QuadraticEigen),
}

struct Block {
    bands: BlockBands,
    method: Method,
}

/// Which solver the blocks use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// Dense for blocks up to [`DENSE_LIMIT`] DOFs or when all modes are wanted, else Krylov.
    Auto,
    /// Dense for every block.
    Dense,
    /// Krylov for every block when some modes are wanted (dense only as the fallback).
    Krylov,
}

/// Eigen-solver set up for a system and a speed range.
pub struct EigenSolver<'a> {
    sys: &'a RotorSystem,
    blocks: Vec<Block>,
    n_wanted: Option<usize>,
    fallbacks: AtomicUsize,
}

impl<'a> EigenSolver<'a> {
    /// Prepares to solve at `speeds` for the lowest `n_wanted` modes (`None`: all modes).
    pub fn new(
        sys: &'a RotorSystem,
        speeds: &[f64],
        n_wanted: Option<usize>,
    ) -> Result<EigenSolver<'a>> {
        Self::with_strategy(sys, speeds, n_wanted, Strategy::Auto)
    }

    /// [`EigenSolver::new`] with the block solvers chosen by `strategy`.
    pub fn with_strategy(
        sys: &'a RotorSystem,
        speeds: &[f64],
        n_wanted: Option<usize>,
        strategy: Strategy,
    ) -> Result<EigenSolver<'a>> {
        let fallbacks = AtomicUsize::new(0);
        let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
        let ends = [lo, hi];
        let pattern: &[f64] = if speeds.is_empty() { &ends } else { speeds };
        let blocks = band_blocks(sys, &ends)
            .into_iter()
            .map(|idx| {
                let bands = BlockBands::new(sys, idx, pattern);
                let large = n_wanted.is_some()
                    && match strategy {
                        Strategy::Auto => bands.len() > DENSE_LIMIT,
                        Strategy::Dense => false,
                        Strategy::Krylov => true,
                    };
                let method = if speeds.len() > 1 && bands.is_constant(sys, lo, hi) {
                    Method::Fixed(fixed_solve(sys, &bands, lo, n_wanted, large, &fallbacks)?)
                } else if large
                    && strategy == Strategy::Auto
                    && speeds.len() > 1
                    && bands.len() <= REDUCED_LIMIT
                {
                    reduced_method(sys, &bands.idx, speeds, n_wanted.unwrap_or(0))?
                } else if large {
                    Method::Krylov
                } else {
                    Method::Dense
                };
                Ok(Block { bands, method })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(EigenSolver {
            sys,
            blocks,
            n_wanted,
            fallbacks,
        })
    }

    /// How many Krylov block solves so far fell back to the dense solver.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks.load(Ordering::Relaxed)
    }

    /// Eigenpairs at `speed`, displacement parts embedded in the full DOF vector.
    pub fn solve(&self, speed: f64) -> Result<QuadraticEigen> {
        let n = self.sys.n();
        let mut parts: Vec<(std::borrow::Cow<QuadraticEigen>, &[usize])> = Vec::new();
        for b in &self.blocks {
            let e = match &b.method {
                Method::Fixed(e) => std::borrow::Cow::Borrowed(e),
                Method::Krylov => std::borrow::Cow::Owned(krylov_or_dense(
                    self.sys,
                    &b.bands,
                    speed,
                    self.n_wanted.unwrap_or(0),
                    &self.fallbacks,
                )?),
                Method::Dense => {
                    let [m, d, k] = b.bands.dense_at(self.sys, speed);
                    std::borrow::Cow::Owned(dense_quadratic_eigen(&m, &d, &k)?)
                }
                Method::Reduced(basis, cache) => std::borrow::Cow::Owned(reduced_solve(
                    self.sys,
                    &b.bands,
                    basis,
                    cache.as_deref(),
                    speed,
                    self.n_wanted.unwrap_or(0),
                )?),
            };
            parts.push((e, &b.bands.idx));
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
}

/// The Krylov solution of a block at `speed`, or the dense one when Krylov fails or the
/// speed's bearing entries leave the cached band.
fn krylov_or_dense(
    sys: &RotorSystem,
    bands: &BlockBands,
    speed: f64,
    n_wanted: usize,
    fallbacks: &AtomicUsize,
) -> Result<QuadraticEigen> {
    if let Some(band) = bands.at(sys, speed) {
        if let Ok(r) = lowest_quadratic_krylov(&band, &KrylovOptions::lowest(n_wanted)) {
            return Ok(r.eigen);
        }
    }
    fallbacks.fetch_add(1, Ordering::Relaxed);
    let [m, d, k] = bands.dense_at(sys, speed);
    dense_quadratic_eigen(&m, &d, &k)
}

/// The eigenpairs of a speed-independent block, solved once at `speed`.
fn fixed_solve(
    sys: &RotorSystem,
    bands: &BlockBands,
    speed: f64,
    n_wanted: Option<usize>,
    large: bool,
    fallbacks: &AtomicUsize,
) -> Result<QuadraticEigen> {
    if large {
        return krylov_or_dense(sys, bands, speed, n_wanted.unwrap_or(0), fallbacks);
    }
    let [m, c, k] = bands.dense_at(sys, speed);
    let scale = (0..m.nrows())
        .filter(|&i| m[(i, i)] > 0.0)
        .map(|i| (k[(i, i)].abs() / m[(i, i)]).sqrt())
        .fold(1.0, f64::max);
    let undamped = c.col_iter().all(|col| col.iter().all(|v| *v == 0.0));
    let e = match undamped.then(|| undamped_symmetric_eigen(&m, &k)) {
        Some(Some(e)) => e,
        _ => dense_quadratic_eigen(&m, &c, &k)?,
    };
    Ok(lowest_only(e, n_wanted, scale))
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

/// The reduced-basis method of a sweep over the block `idx` (issue 2's path): the lowest
/// undamped modes at both ends of the range, projections cached on the band.
fn reduced_method(sys: &RotorSystem, idx: &[usize], speeds: &[f64], w: usize) -> Result<Method> {
    let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (a, b) = (
        sys.block_matrices_at(lo, idx),
        sys.block_matrices_at(hi, idx),
    );
    let size = default_basis_size(w, idx.len());
    let (ks, size) = if a.k != b.k {
        (vec![a.k, b.k], size.div_ceil(2))
    } else {
        (vec![a.k], size)
    };
    let basis = ReducedBasis::new(&a.m, &ks, size)?;
    let cache = BandCache::new(sys, idx, &basis, speeds).map(Box::new);
    Ok(Method::Reduced(basis, cache))
}

/// A reduced solve of a block at `speed` (cached band if it applies), dense on failure.
fn reduced_solve(
    sys: &RotorSystem,
    bands: &BlockBands,
    basis: &ReducedBasis,
    cache: Option<&BandCache>,
    speed: f64,
    w: usize,
) -> Result<QuadraticEigen> {
    if let Some(p) = cache.and_then(|c| c.at(sys, speed, basis.vectors())) {
        let [pm, pd, pk] = &p.projected;
        if let Some(e) = accept_reduced(lowest_from_projection(&p.system, [pm, pd, pk], w, basis)?)
        {
            return Ok(e);
        }
    }
    let [m, d, k] = bands.dense_at(sys, speed);
    let r = lowest_quadratic_eigen_detailed(&m, &d, &k, w, basis)?;
    accept_reduced(r).map_or_else(|| dense_quadratic_eigen(&m, &d, &k), Ok)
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
