//! Stability of a harmonic-balance solution by Hill's method.
//!
//! A perturbation y = e^{λt} p(t), p periodic with harmonics P, of the linearised equations
//! M ÿ + D ẏ + K y = J_q(t) y + J_v(t) ẏ gives the quadratic Hill eigenproblem
//! (λ² M_H + λ Δ₁ + Δ₀) P = 0 with M_H = I ⊗ M, Δ₁ = 2 M_H ∇ + D_H − Ĵ_v and
//! Δ₀ = M_H ∇² + D_H ∇ + K_H − Ĵ_q − Ĵ_v ∇ (the HB Jacobian), ∇ the derivative operator on
//! the harmonics and Ĵ the Galerkin matrices of the periodic element Jacobians.
//!
//! The linear part is represented on a Craig–Bampton basis: the nonlinear coordinates stay
//! physical, the others are their static constraint modes plus the lowest fixed-interface
//! modes (all of them when few: then the representation is exact). Of the 2r(2H+1)
//! eigenvalues the 2r whose eigenvectors weigh most on harmonic 0 are the Floquet exponents
//! (an eigenvalue shifted by a multiple of iω from one already taken is the same exponent and
//! is skipped); the sorting margin is the weight gap between the last exponent taken and the
//! first eigenvalue left.

use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use serde::Serialize;

use super::aft::{cos_block, sin_block};
use super::system::LinearMatrices;
use crate::error::{Error, Result};
use crate::linalg::band::BandMatrix;
use crate::linalg::eig::{balance, dense_quadratic_eigen, submatrix};
use crate::linalg::reduced::ReducedBasis;

/// Floquet stability of one periodic solution.
#[derive(Debug, Clone, Serialize)]
pub struct Stability {
    /// All Floquet multipliers |μ| < 1.
    pub stable: bool,
    /// Largest |μ|.
    pub max_multiplier_modulus: f64,
    /// Number of multipliers outside the unit circle.
    pub unstable: usize,
    /// Floquet multipliers μ = e^{λT} (T = 2πν/Ω), [re, im], largest modulus first.
    pub multipliers: Vec<[f64; 2]>,
    /// Floquet exponents λ, 1/s, [re, im], in the order of `multipliers`.
    pub exponents: Vec<[f64; 2]>,
    /// Weight on harmonic 0 of the last exponent taken minus that of the first eigenvalue
    /// left (0…1; small values mean an ambiguous sorting).
    pub sorting_margin: f64,
}

impl Stability {
    /// The multipliers as complex numbers.
    pub fn multipliers_c(&self) -> Vec<c64> {
        self.multipliers
            .iter()
            .map(|m| c64::new(m[0], m[1]))
            .collect()
    }
}

/// The reduction basis of the stability problem: coordinates q = T r, r = [nonlinear
/// coordinates, modal coordinates].
#[derive(Debug, Clone)]
pub(crate) struct StabilityBasis {
    t: Mat<f64>,
    /// Number of nonlinear (boundary) coordinates, the first reduced coordinates.
    pub nb: usize,
    /// Coordinates that nothing couples to the nonlinear ones (a linear time-invariant part:
    /// its multipliers are e^{λT} of its own eigenvalues).
    decoupled: Vec<usize>,
}

/// The coordinates connected to `seeds` through the nonzeros of M, D, K (sorted).
fn coupled_component(lin: &LinearMatrices, seeds: &[usize]) -> Vec<usize> {
    let n = lin.k.n;
    let mut seen = vec![false; n];
    let mut stack: Vec<usize> = seeds.to_vec();
    for &s in seeds {
        seen[s] = true;
    }
    let (kl, ku) = (lin.k.kl, lin.k.ku);
    while let Some(i) = stack.pop() {
        let lo = i.saturating_sub(kl.max(ku));
        let hi = (i + kl.max(ku)).min(n - 1);
        for j in lo..=hi {
            if seen[j] {
                continue;
            }
            let nz = [&lin.m, &lin.d, &lin.k]
                .iter()
                .any(|a| a.get(i, j) != 0.0 || a.get(j, i) != 0.0);
            if nz {
                seen[j] = true;
                stack.push(j);
            }
        }
    }
    (0..n).filter(|&i| seen[i]).collect()
}

impl StabilityBasis {
    /// The basis for the nonlinear coordinates `coords` of `lin` with `modes` fixed-interface
    /// modes (all interior coordinates exactly when there are at most that many).
    pub fn new(lin: &LinearMatrices, coords: &[usize], modes: usize) -> Result<StabilityBasis> {
        let n = lin.k.n;
        let nb = coords.len();
        let coupled = coupled_component(lin, coords);
        let decoupled: Vec<usize> = (0..n)
            .filter(|i| coupled.binary_search(i).is_err())
            .collect();
        let interior: Vec<usize> = coupled
            .iter()
            .copied()
            .filter(|i| coords.binary_search(i).is_err())
            .collect();
        let ni = interior.len();
        if ni <= modes {
            // Exact: the identity in the order [coords, interior].
            let mut t = Mat::<f64>::zeros(n, nb + ni);
            for (j, &c) in coords.iter().chain(&interior).enumerate() {
                t[(c, j)] = 1.0;
            }
            return Ok(StabilityBasis { t, nb, decoupled });
        }
        let sym = |a: &BandMatrix<f64>| {
            let d = a.to_dense();
            Mat::from_fn(n, n, |i, j| 0.5 * (d[(i, j)] + d[(j, i)]))
        };
        let (k, m) = (sym(&lin.k), sym(&lin.m));
        let mut kii = submatrix(&k, &interior);
        let mii = submatrix(&m, &interior);
        let kib = Mat::from_fn(ni, nb, |i, j| k[(interior[i], coords[j])]);
        // A small mass shift keeps the constraint modes defined when the interior is free.
        let shift = (0..ni)
            .filter(|&i| mii[(i, i)] > 0.0)
            .map(|i| kii[(i, i)].abs() / mii[(i, i)])
            .fold(0.0, f64::max)
            * 1e-9;
        for i in 0..ni {
            for j in 0..ni {
                kii[(i, j)] += shift * mii[(i, j)];
            }
        }
        let psi = -kii.partial_piv_lu().solve(&kib);
        if psi.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
            return Err(Error::Numerical(
                "stability: the constraint modes of the reduction are not finite".into(),
            ));
        }
        let phi = ReducedBasis::new(&mii, &[kii], modes)
            .map_err(|e| Error::Numerical(format!("stability: fixed-interface modes: {e}")))?;
        let phi = phi.vectors();
        let r = nb + phi.ncols();
        let mut t = Mat::<f64>::zeros(n, r);
        for (j, &c) in coords.iter().enumerate() {
            t[(c, j)] = 1.0;
            for (i, &g) in interior.iter().enumerate() {
                t[(g, j)] = psi[(i, j)];
            }
        }
        for a in 0..phi.ncols() {
            for (i, &g) in interior.iter().enumerate() {
                t[(g, nb + a)] = phi[(i, a)];
            }
        }
        Ok(StabilityBasis { t, nb, decoupled })
    }

    /// Number of reduced coordinates.
    pub fn dim(&self) -> usize {
        self.t.ncols()
    }

    /// Tᵀ A T.
    fn project(&self, a: &BandMatrix<f64>) -> Mat<f64> {
        let (n, r) = (self.t.nrows(), self.t.ncols());
        let mut at = Mat::<f64>::zeros(n, r);
        let mut y = vec![0.0; n];
        for j in 0..r {
            let col: Vec<f64> = (0..n).map(|i| self.t[(i, j)]).collect();
            a.mul_vec(&col, &mut y);
            for i in 0..n {
                at[(i, j)] = y[i];
            }
        }
        self.t.transpose() * &at
    }
}

/// Hill's method at one solution: `dg` = ∂G/∂X and `gv` = Galerkin(∂f/∂q̇) on the nonlinear
/// coordinates (block layout, `nb` coordinates), base frequency `omega`, `h` harmonics.
pub(crate) fn hill(
    basis: &StabilityBasis,
    lin: &LinearMatrices,
    dg: &Mat<f64>,
    gv: &Mat<f64>,
    h: usize,
    omega: f64,
) -> Result<Stability> {
    let r = basis.dim();
    let nb = basis.nb;
    let (m, d, k) = (
        basis.project(&lin.m),
        basis.project(&lin.d),
        basis.project(&lin.k),
    );
    let nblk = 2 * h + 1;
    let nh = r * nblk;
    // Δ₀ and Δ₁ in the reduced block layout (block b, coordinate i → b·r + i).
    let mut d0 = Mat::<f64>::zeros(nh, nh);
    let mut d1 = Mat::<f64>::zeros(nh, nh);
    for b in 0..nblk {
        for i in 0..r {
            for j in 0..r {
                d0[(b * r + i, b * r + j)] = k[(i, j)];
                d1[(b * r + i, b * r + j)] = d[(i, j)];
            }
        }
    }
    for kk in 1..=h {
        let kw = kk as f64 * omega;
        let (cb, sb) = (cos_block(kk) * r, sin_block(kk) * r);
        for i in 0..r {
            for j in 0..r {
                // M ∇²: −(kω)² M on both blocks; D ∇: cos ← kω D sin, sin ← −kω D cos.
                d0[(cb + i, cb + j)] -= kw * kw * m[(i, j)];
                d0[(sb + i, sb + j)] -= kw * kw * m[(i, j)];
                d0[(cb + i, sb + j)] += kw * d[(i, j)];
                d0[(sb + i, cb + j)] -= kw * d[(i, j)];
                d1[(cb + i, sb + j)] += 2.0 * kw * m[(i, j)];
                d1[(sb + i, cb + j)] -= 2.0 * kw * m[(i, j)];
            }
        }
    }
    for ba in 0..nblk {
        for a in 0..nb {
            for bb in 0..nblk {
                for b in 0..nb {
                    d0[(ba * r + a, bb * r + b)] -= dg[(ba * nb + a, bb * nb + b)];
                    d1[(ba * r + a, bb * r + b)] -= gv[(ba * nb + a, bb * nb + b)];
                }
            }
        }
    }
    // First-order form [[0, I], [−M_H⁻¹Δ₀, −M_H⁻¹Δ₁]].
    let mlu = m.partial_piv_lu();
    let minv = mlu.solve(Mat::<f64>::identity(r, r));
    if minv.col_iter().any(|c| c.iter().any(|v| !v.is_finite())) {
        return Err(Error::Numerical(
            "stability: the mass matrix is singular (every coordinate needs mass)".into(),
        ));
    }
    let mut a = Mat::<f64>::zeros(2 * nh, 2 * nh);
    for i in 0..nh {
        a[(i, nh + i)] = 1.0;
    }
    for b in 0..nblk {
        let rows = b * r..(b + 1) * r;
        let p0 = &minv * d0.subrows(rows.start, r);
        let p1 = &minv * d1.subrows(rows.start, r);
        for i in 0..r {
            for j in 0..nh {
                a[(nh + rows.start + i, j)] = -p0[(i, j)];
                a[(nh + rows.start + i, nh + j)] = -p1[(i, j)];
            }
        }
    }
    let scale = balance(&mut a);
    let evd = a
        .eigen()
        .map_err(|e| Error::Numerical(format!("stability: Hill eigenvalues: {e:?}")))?;
    let vals: Vec<c64> = evd.S().column_vector().iter().copied().collect();
    let u = evd.U();
    // Weight on harmonic 0 of each eigenvector's displacement part.
    let mut cand: Vec<(f64, c64)> = (0..vals.len())
        .map(|e| {
            let (mut w0, mut wk) = (0.0, 0.0);
            for i in 0..nh {
                let v = (u[(i, e)] * scale[i]).norm_sqr();
                if i < r {
                    w0 += v;
                } else {
                    wk += 0.5 * v;
                }
            }
            let tot = w0 + wk;
            (if tot > 0.0 { w0 / tot } else { 0.0 }, vals[e])
        })
        .collect();
    cand.sort_by(|x, y| y.0.total_cmp(&x.0));
    let want = 2 * r;
    let mut picked: Vec<(f64, c64)> = Vec::with_capacity(want);
    let mut margin = 1.0;
    for &(w, l) in &cand {
        let dup = picked.iter().any(|&(_, p)| {
            let dq = (l.im - p.im) / omega;
            let m = dq.round();
            m != 0.0
                && (dq - m).abs() < 1e-3
                && (l.re - p.re).abs() <= 1e-6 * (omega + l.norm() + p.norm())
        });
        if dup {
            continue;
        }
        if picked.len() == want {
            margin = picked.last().map_or(1.0, |p| p.0) - w;
            break;
        }
        picked.push((w, l));
    }
    if picked.len() < want {
        return Err(Error::Numerical(format!(
            "stability: only {} of {want} Floquet exponents could be sorted out",
            picked.len()
        )));
    }
    let period = 2.0 * std::f64::consts::PI / omega;
    let mut out: Vec<(c64, c64)> = picked
        .iter()
        .map(|&(_, l)| (l, (l * period).exp()))
        .collect();
    if !basis.decoupled.is_empty() {
        let d = &basis.decoupled;
        let sub = |a: &BandMatrix<f64>| Mat::from_fn(d.len(), d.len(), |i, j| a.get(d[i], d[j]));
        let e = dense_quadratic_eigen(&sub(&lin.m), &sub(&lin.d), &sub(&lin.k))?;
        out.extend(e.values.iter().map(|&l| (l, (l * period).exp())));
    }
    out.sort_by(|x, y| y.1.norm().total_cmp(&x.1.norm()));
    let max = out.first().map_or(0.0, |x| x.1.norm());
    let unstable = out.iter().filter(|x| x.1.norm() > 1.0).count();
    Ok(Stability {
        stable: max <= 1.0,
        max_multiplier_modulus: max,
        unstable,
        multipliers: out.iter().map(|x| [x.1.re, x.1.im]).collect(),
        exponents: out.iter().map(|x| [x.0.re, x.0.im]).collect(),
        sorting_margin: margin,
    })
}
