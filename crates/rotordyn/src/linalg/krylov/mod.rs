//! Lowest eigenpairs of (λ²M + λD + K) x = 0 for banded M, D, K by shift-invert
//! Krylov–Schur on the first-order form (theory: docs/theory/eigensolver.md).
//!
//! The operator (A − σI)⁻¹ is applied through one banded complex LU of
//! T(σ) = σ²M + σD + K ([`operator`]); the eigenvalues nearest σ are the largest of the
//! operator and converge first. The basis is restarted by keeping a partial Schur basis of
//! the wanted Ritz values ([`basis`]); converged pairs are locked by zeroing their coupling
//! to the residual vector, and a fresh start vector orthogonal to them then checks that no
//! eigenvalue inside the wanted disk was missed (a Krylov space of one start vector holds
//! only one vector of each multiple eigenvalue, e.g. the x and y planes of an isotropic rotor
//! at rest). Every reported pair is checked on the quadratic problem.

mod basis;
mod operator;
mod scalar;
#[cfg(test)]
mod tests;

use std::cmp::Ordering::{Equal, Less};

use faer::{c64, Mat};

use self::basis::KrylovBasis;
use self::operator::ShiftInvert;
use self::scalar::KrylovScalar;
use super::eig::QuadraticEigen;
use super::reduced::{BandSystem, Work, OSCILLATING_FRACTION, REFINE_TOLERANCE, RIGID_FRACTION};
use crate::error::{Error, Result};

/// Relative Arnoldi residual ‖S z − θ z‖ / |θ| below which a Ritz pair has converged.
///
/// Shift-invert Ritz values of the wanted (largest) θ reach about ε·|θ_max| absolute, so
/// 1e-12 relative to the pair's own θ is attainable for pairs within ~10³ of the largest;
/// the pair is then checked (and if need be polished) on the quadratic problem.
pub const ARNOLDI_TOLERANCE: f64 = 1e-12;

/// Relative Arnoldi residual accepted for rigid-body pairs (a double zero of the
/// second-order problem is a Jordan block of the first-order form: its Ritz values converge
/// only to about √ε).
const RIGID_ARNOLDI_TOLERANCE: f64 = 1e-6;

/// Relative residual on the quadratic problem accepted for rigid-body pairs (√ε, as the
/// Jordan block of a double zero allows).
const RIGID_RESIDUAL: f64 = 1e-7;

/// Options of [`lowest_quadratic_krylov`].
#[derive(Debug, Clone)]
pub struct KrylovOptions {
    /// Number of oscillating pairs (Im λ > 0) wanted, lowest |λ| first.
    pub n_wanted: usize,
    /// Maximum number of restarts before giving up.
    pub max_restarts: usize,
    /// Basis size (None: from `n_wanted`).
    pub max_dim: Option<usize>,
    /// Centre σ of the wanted disk (None: 0, or just below 0 when K is singular).
    pub shift: Option<c64>,
    /// Complex arithmetic even for a real shift (a real shift otherwise runs in `f64`).
    pub complex: bool,
}

impl KrylovOptions {
    /// The lowest `n_wanted` modes with default limits.
    pub fn lowest(n_wanted: usize) -> KrylovOptions {
        KrylovOptions {
            n_wanted,
            max_restarts: 80,
            max_dim: None,
            shift: None,
            complex: false,
        }
    }
}

/// Result of [`lowest_quadratic_krylov`].
#[derive(Debug, Clone)]
pub struct KrylovEigen {
    /// Rigid-body pairs first (|λ| < RIGID_FRACTION·s, both members of each double zero),
    /// then the oscillating pairs by increasing |λ|.
    pub eigen: QuadraticEigen,
    /// Relative residual of each pair on the quadratic problem.
    pub residuals: Vec<f64>,
    /// Number of leading rigid-body pairs.
    pub n_rigid: usize,
    /// Operator applications (banded solves).
    pub applications: usize,
    /// Restarts of the basis.
    pub restarts: usize,
}

/// The rigid-body pairs and the lowest `opts.n_wanted` oscillating pairs of
/// (λ²M + λD + K) x = 0, with every eigenvalue of smaller modulus among them.
///
/// Contract (s = √(max K_ii/M_ii), at least 1): eigenvalues with |λ| < RIGID_FRACTION·s are
/// rigid-body pairs (residual below √ε); of the others, those with
/// Im λ > OSCILLATING_FRACTION·s are reported (conjugates and real, overdamped eigenvalues are
/// not), each with relative residual below [`REFINE_TOLERANCE`] (polished by inverse
/// iteration when the Ritz pair alone does not reach it). Modes tied with the last wanted one
/// may be returned too. Vectors are displacement parts of unit 2-norm.
///
/// Errors ([`Error::Numerical`]) when T(σ) cannot be factored at any trial shift, the
/// iteration does not converge within `max_restarts`, or a pair fails its residual check:
/// the caller then uses the dense solver.
///
/// A real shift (the default) runs the Arnoldi process in real arithmetic, as the operator
/// is then real; complex pairs come from the complex eigenvectors of the real projected
/// matrix, and a restart keeps the real and imaginary parts of the wanted ones.
pub fn lowest_quadratic_krylov(sys: &BandSystem, opts: &KrylovOptions) -> Result<KrylovEigen> {
    let real = !opts.complex && opts.shift.is_none_or(|s| s.im == 0.0);
    if real {
        // Rounding differs between the two arithmetics; on the rare spectra where the real
        // basis fails a check (e.g. Ritz values near the precision limit of a basis
        // dominated by rigid-body θ), the complex one is tried before the caller's dense
        // fallback.
        solve::<f64>(sys, opts).or_else(|_| solve::<c64>(sys, opts))
    } else {
        solve::<c64>(sys, opts)
    }
}

/// The operator at the wanted shift, its velocity scale set.
fn initial_operator<T: KrylovScalar>(
    sys: &BandSystem,
    shift: Option<c64>,
) -> Result<ShiftInvert<'_, T>> {
    let scale_hi = sys.frequency_scale();
    let rigid_tol = RIGID_FRACTION * scale_hi;
    let real = |x: f64| T::from_f64(x);
    let mut op = match shift {
        Some(s) => {
            let s = T::from_shift(s).ok_or_else(|| {
                Error::Argument("Krylov: a complex shift needs complex arithmetic".into())
            })?;
            ShiftInvert::new(sys, s, 1.0)?
        }
        // σ = 0 orders the eigenvalues by |λ|; a singular K (rigid-body modes) moves it off.
        None => match ShiftInvert::new(sys, real(0.0), 1.0) {
            Ok(op) => op,
            Err(_) => ShiftInvert::new(sys, real(-rigid_tol), 1.0)?,
        },
    };
    let mut vscale = velocity_scale(&mut op);
    if shift.is_none() && op.sigma() == real(0.0) && vscale < rigid_tol {
        // K is singular to working precision (rigid-body modes): at σ = 0 their θ would
        // dwarf the flexible ones beyond the precision of the basis. At σ = −RIGID_FRACTION·s
        // they stay within a modest factor of the lowest flexible modes.
        op.refactor(real(-rigid_tol))?;
        vscale = velocity_scale(&mut op);
    }
    op.set_scale(vscale.max(rigid_tol).max(1e-3 * scale_hi));
    Ok(op)
}

/// [`lowest_quadratic_krylov`] in the arithmetic `T`.
fn solve<T: KrylovScalar>(sys: &BandSystem, opts: &KrylovOptions) -> Result<KrylovEigen> {
    let n = sys.m.n;
    let n_state = 2 * n;
    let scale_hi = sys.frequency_scale();
    let rigid_tol = RIGID_FRACTION * scale_hi;
    let osc_tol = OSCILLATING_FRACTION * scale_hi;
    let mut op = initial_operator::<T>(sys, opts.shift)?;
    let sigma = op.sigma().to_c64();

    let target = 2 * opts.n_wanted + 4;
    let m = opts
        .max_dim
        .unwrap_or((2 * target + 12).max(24))
        .min(n_state);
    let mut basis = KrylovBasis::<T>::new(n_state, m, 0x005e_ed0f_7a11);
    basis.start_random();
    // Radius of the wanted disk at the last check with a fresh vector.
    let mut checked_radius: Option<f64> = None;
    let mut restarts = 0;
    loop {
        basis.expand(&mut op, m)?;
        let ritz = basis.ritz()?;
        let k = ritz.theta.len();
        let mut order: Vec<usize> = (0..k).collect();
        order.sort_by(|&a, &b| ritz.theta[b].norm().total_cmp(&ritz.theta[a].norm()));
        let lam = |i: usize| sigma + 1.0 / ritz.theta[i];
        // Rigid-body pairs are never kept over a restart: a double zero is a Jordan block
        // whose two Ritz vectors are nearly parallel, so their span is not an invariant
        // subspace of H to working precision. They reconverge within each expansion.
        let not_rigid = |set: &[usize]| -> Vec<usize> {
            set.iter()
                .copied()
                .filter(|&i| lam(i).norm() >= rigid_tol)
                .collect()
        };
        // Longest converged prefix (nearest σ first) up to the wanted count and its ties.
        let (mut prefix, mut n_osc, mut radius) = (0, 0, 0.0f64);
        for &i in &order {
            let th = ritz.theta[i].norm();
            let l = lam(i);
            let dist = (l - sigma).norm();
            if n_osc >= opts.n_wanted && dist > radius * (1.0 + 1e-9) {
                break;
            }
            let tol = if l.norm() < rigid_tol {
                RIGID_ARNOLDI_TOLERANCE
            } else {
                ARNOLDI_TOLERANCE
            };
            // Not converged, NaN included.
            if !matches!(
                ritz.residual[i].partial_cmp(&(tol * th)),
                Some(Less | Equal)
            ) {
                break;
            }
            prefix += 1;
            radius = dist;
            if l.im > osc_tol && l.norm() >= rigid_tol {
                n_osc += 1;
            }
        }
        let done = n_osc >= opts.n_wanted || prefix == n_state;
        if done {
            let confirmed = checked_radius.is_some_and(|r| radius >= r * (1.0 - 1e-9));
            if confirmed || prefix == n_state {
                return finish(
                    sys,
                    &basis,
                    &ritz,
                    &order[..prefix],
                    sigma,
                    op.scale(),
                    restarts,
                    op.applications,
                );
            }
            // Lock the converged pairs and look again from a fresh vector.
            checked_radius = Some(radius);
            let locked = not_rigid(&order[..prefix]);
            basis.restart(&ritz, &locked, true)?;
            if !basis.fresh_residual() {
                return finish(
                    sys,
                    &basis,
                    &ritz,
                    &order[..prefix],
                    sigma,
                    op.scale(),
                    restarts,
                    op.applications,
                );
            }
        } else {
            if prefix + 4 >= m || restarts >= opts.max_restarts {
                return Err(Error::Numerical(format!(
                    "Krylov: {n_osc} of {} wanted pairs converged after {restarts} restarts \
                     (basis {m}, {prefix} locked)",
                    opts.n_wanted
                )));
            }
            let keep = (prefix + (m - prefix) / 2)
                .max(target.min(m - 2))
                .min(m - 2);
            basis.restart(&ritz, &not_rigid(&order[..keep]), false)?;
        }
        restarts += 1;
    }
}

/// Estimate of the smallest |λ − σ| from three power steps of S (operator counts reset).
fn velocity_scale<T: KrylovScalar>(op: &mut ShiftInvert<T>) -> f64 {
    let n = op.dim();
    let mut rng = basis::Lcg(0x0ddba11);
    let mut z: Vec<T> = (0..n).map(|_| T::from_f64(rng.next())).collect();
    let mut w = vec![T::ZERO; n];
    let mut theta = 0.0;
    for _ in 0..3 {
        let nz = z.iter().map(|v| v.abs2()).sum::<f64>().sqrt();
        op.apply(&z, &mut w);
        let nw = w.iter().map(|v| v.abs2()).sum::<f64>().sqrt();
        if !(nw.is_finite() && nw > 0.0) {
            return 0.0;
        }
        theta = nw / nz;
        std::mem::swap(&mut z, &mut w);
    }
    op.applications = 0;
    1.0 / theta
}

/// Extracts, checks and sorts the converged pairs `chosen` of the basis.
#[allow(clippy::too_many_arguments)]
fn finish<T: KrylovScalar>(
    sys: &BandSystem,
    basis: &KrylovBasis<T>,
    ritz: &basis::Ritz,
    chosen: &[usize],
    sigma: c64,
    _scale: f64,
    restarts: usize,
    applications: usize,
) -> Result<KrylovEigen> {
    let n = sys.m.n;
    let scale_hi = sys.frequency_scale();
    let rigid_tol = RIGID_FRACTION * scale_hi;
    let osc_tol = OSCILLATING_FRACTION * scale_hi;
    let mut work = Work::new(n, sys.m.kl, sys.m.ku);
    let mut z = vec![c64::new(0.0, 0.0); 2 * n];
    let mut rigid: Vec<(c64, Vec<c64>, f64)> = Vec::new();
    let mut osc: Vec<(c64, Vec<c64>, f64)> = Vec::new();
    for &i in chosen {
        let l0 = sigma + 1.0 / ritz.theta[i];
        if l0.norm() >= rigid_tol && l0.im <= osc_tol {
            continue; // conjugate or overdamped
        }
        basis.lift(ritz.y.col_as_slice(i), &mut z);
        let mut x = z[..n].to_vec();
        let nx = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if !(nx > 0.0 && nx.is_finite()) {
            return Err(Error::Numerical(
                "Krylov: a Ritz vector has no displacement part".into(),
            ));
        }
        x.iter_mut().for_each(|v| *v /= nx);
        sys.apply(&x, &mut work);
        if l0.norm() < rigid_tol {
            // A rigid-body vector satisfies K x ≈ 0 to about √ε (Jordan block); anything
            // worse is a Ritz value lost below the working precision of the spectrum.
            let res = sys.residual(l0, &x, &work);
            if res.partial_cmp(&RIGID_RESIDUAL) != Some(Less) {
                return Err(Error::Numerical(format!(
                    "Krylov: near-zero pair {l0} has residual {res:.1e}"
                )));
            }
            rigid.push((l0, x, res));
            continue;
        }
        let l1 = sys.rayleigh(&x, l0, &work);
        let res = sys.residual(l1, &x, &work);
        if res < REFINE_TOLERANCE {
            osc.push((l1, x, res));
            continue;
        }
        let (l2, x2, r2) = sys.refine(l1, &x, 0, &mut work);
        // The Ritz value θ may be off by cond(θ)·residual (the state matrix is far from
        // normal in the Euclidean inner product), but the Ritz vector is accurate and its
        // Rayleigh functional l1 is accurate to its square: polishing must stay at l1, or
        // near it with the same vector (a Ritz vector that mixes in a little of a close
        // neighbour has its Rayleigh value between the two; two vectors polished onto one
        // pair are caught below).
        let same: c64 = x.iter().zip(&x2).map(|(p, q)| p.conj() * q).sum();
        let near = (l2 - l1).norm() <= 1e-6 * l1.norm()
            || (same.norm() >= 0.99 && (l2 - l1).norm() <= 1e-4 * l1.norm());
        if r2 >= REFINE_TOLERANCE || !near {
            return Err(Error::Numerical(format!(
                "Krylov: pair {l0} failed its residual check ({r2:.1e} after polishing to {l2}; Rayleigh {l1} residual {res:.1e})"
            )));
        }
        osc.push((l2, x2, r2));
    }
    osc.sort_by(|a, b| a.0.norm().total_cmp(&b.0.norm()));
    // Two Ritz vectors must not have polished onto the same eigenpair.
    for w in osc.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let overlap: c64 = a.1.iter().zip(&b.1).map(|(p, q)| p.conj() * q).sum();
        if (a.0 - b.0).norm() <= 1e-10 * a.0.norm() && overlap.norm() > 1.0 - 1e-6 {
            return Err(Error::Numerical(format!(
                "Krylov: two Ritz pairs converged to the same eigenpair {}",
                a.0
            )));
        }
    }
    let n_rigid = rigid.len();
    let all: Vec<(c64, Vec<c64>, f64)> = rigid.into_iter().chain(osc).collect();
    let vectors = Mat::from_fn(n, all.len(), |i, j| all[j].1[i]);
    Ok(KrylovEigen {
        eigen: QuadraticEigen {
            values: all.iter().map(|p| p.0).collect(),
            vectors,
        },
        residuals: all.iter().map(|p| p.2).collect(),
        n_rigid,
        applications,
        restarts,
    })
}
