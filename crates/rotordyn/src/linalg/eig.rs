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

/// Balances `a` in place by a diagonal similarity D⁻¹AD with powers of two (Parlett &
/// Reinsch 1969), so that row and column norms match; returns D.
///
/// The state matrix of a finite-element rotor mixes translations and rotations and has
/// entries of order ω_max² beside ones; without balancing, the eigenvalue iteration loses
/// about eps·ω_max² of absolute accuracy, which is visible on the lowest modes.
pub fn balance(a: &mut Mat<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    for _sweep in 0..50 {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            // Sums that overflowed (or NaN) cannot be balanced: the doubling loops below
            // would never end on an infinite sum. Such a matrix is refused by the caller.
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            let mut f = 1.0;
            let s = c + r;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / 2.0 {
                cc *= 2.0;
                rr /= 2.0;
                f *= 2.0;
            }
            while cc >= rr * 2.0 {
                cc /= 2.0;
                rr *= 2.0;
                f /= 2.0;
            }
            if cc + rr < 0.95 * s {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    d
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
    if let Some(v) = (0..2 * n)
        .flat_map(|i| (0..2 * n).map(move |j| (i, j)))
        .map(|(i, j)| a[(i, j)])
        .find(|v| !v.is_finite())
    {
        return Err(Error::Numerical(format!(
            "the state matrix M⁻¹K, M⁻¹D has an entry {v}: the model's stiffness, damping or mass values overflow (check extreme E, rho, bearing coefficients or damping)"
        )));
    }
    let scale = balance(&mut a);
    let evd = a
        .eigen()
        .map_err(|e| Error::Numerical(format!("eigenvalue iteration did not converge: {e:?}")))?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let values: Vec<c64> = s.iter().copied().collect();
    let mut vectors = Mat::<c64>::zeros(n, 2 * n);
    for j in 0..2 * n {
        for i in 0..n {
            vectors[(i, j)] = u[(i, j)] * scale[i];
        }
    }
    Ok(QuadraticEigen { values, vectors })
}

/// All eigenpairs of (λ²M + K) x = 0 for symmetric M (positive definite) and K, through the
/// symmetric eigenproblem of L⁻¹KL⁻ᵀ (M = LLᵀ): λ = ±i√μ, or ±√(−μ) for μ < 0.
///
/// Returns `None` when M or K is not symmetric or M is not positive definite (the caller
/// then uses [`dense_quadratic_eigen`]). Same layout as that function: 2n values, one
/// displacement vector per value.
pub fn undamped_symmetric_eigen(m: &Mat<f64>, k: &Mat<f64>) -> Option<QuadraticEigen> {
    use faer::linalg::triangular_solve::{
        solve_lower_triangular_in_place, solve_upper_triangular_in_place,
    };
    let n = m.nrows();
    let sym = |a: &Mat<f64>| (0..n).all(|j| (0..j).all(|i| a[(i, j)] == a[(j, i)]));
    if !sym(m) || !sym(k) {
        return None;
    }
    let llt = m.llt(faer::Side::Lower).ok()?;
    let l = llt.L();
    let mut x = k.clone();
    solve_lower_triangular_in_place(l, x.as_mut(), faer::Par::Seq);
    let mut a = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, a.as_mut(), faer::Par::Seq);
    let a = Mat::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let evd = a.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let mut v = evd.U().to_owned();
    solve_upper_triangular_in_place(l.transpose(), v.as_mut(), faer::Par::Seq);
    let mu = evd.S().column_vector();
    let mut values = Vec::with_capacity(2 * n);
    let mut vectors = Mat::<c64>::zeros(n, 2 * n);
    for j in 0..n {
        let root = mu[j].abs().sqrt();
        let (p, q) = if mu[j] >= 0.0 {
            (c64::new(0.0, root), c64::new(0.0, -root))
        } else {
            (c64::new(root, 0.0), c64::new(-root, 0.0))
        };
        for (c, val) in [(2 * j, p), (2 * j + 1, q)] {
            values.push(val);
            for i in 0..n {
                vectors[(i, c)] = c64::new(v[(i, j)], 0.0);
            }
        }
    }
    Some(QuadraticEigen { values, vectors })
}

/// Groups of DOFs that no nonzero of M, D or K couples to each other (connected components of
/// the coupling graph), each sorted.
pub fn uncoupled_blocks(mats: &[&Mat<f64>]) -> Vec<Vec<usize>> {
    let n = mats[0].nrows();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for a in mats {
        for j in 0..n {
            for i in 0..n {
                if i != j && a[(i, j)] != 0.0 {
                    let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
                    if ri != rj {
                        parent[ri.max(rj)] = ri.min(rj);
                    }
                }
            }
        }
    }
    let mut blocks: Vec<Vec<usize>> = Vec::new();
    let mut slot = vec![usize::MAX; n];
    for i in 0..n {
        let r = root(&mut parent, i);
        if slot[r] == usize::MAX {
            slot[r] = blocks.len();
            blocks.push(vec![]);
        }
        blocks[slot[r]].push(i);
    }
    blocks
}

/// Copies the rows and columns `idx` of `a`.
pub fn submatrix(a: &Mat<f64>, idx: &[usize]) -> Mat<f64> {
    Mat::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])])
}

/// All eigenpairs of (λ²M + λD + K) x = 0, solving each uncoupled block of DOFs on its own.
///
/// Lateral, torsional and axial motion of a linear rotor are uncoupled unless blades couple
/// them; solving the blocks apart is faster and avoids eigenvalue iterations on needlessly
/// large, highly structured matrices.
pub fn block_quadratic_eigen(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> Result<QuadraticEigen> {
    let blocks = uncoupled_blocks(&[m, d, k]);
    if blocks.len() == 1 {
        return dense_quadratic_eigen(m, d, k);
    }
    let n = m.nrows();
    let mut values = Vec::with_capacity(2 * n);
    let mut vectors = Mat::<c64>::zeros(n, 2 * n);
    for b in &blocks {
        let e = dense_quadratic_eigen(&submatrix(m, b), &submatrix(d, b), &submatrix(k, b))?;
        for (j, &v) in e.values.iter().enumerate() {
            let col = values.len();
            values.push(v);
            for (i, &gi) in b.iter().enumerate() {
                vectors[(gi, col)] = e.vectors[(i, j)];
            }
        }
    }
    Ok(QuadraticEigen { values, vectors })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balance_ends_on_infinite_sums() {
        let mut a = Mat::<f64>::zeros(3, 3);
        a[(0, 1)] = f64::MAX;
        a[(0, 2)] = f64::MAX;
        a[(1, 0)] = 1.0;
        a[(2, 0)] = 1e-300;
        let d = balance(&mut a);
        assert!(d.iter().all(|v| v.is_finite()), "{d:?}");
    }

    #[test]
    fn undamped_symmetric_matches_the_state_matrix() {
        // Torsion block of the Friswell rotor (undamped, symmetric, with a rigid-body mode).
        let model = crate::model::examples::friswell_5_9_1(6);
        let sys = crate::assembly::RotorSystem::assemble(&model).unwrap();
        let idx: Vec<usize> = (0..sys.n())
            .filter(|&i| sys.dofs.groups()[i] == crate::assembly::DofGroup::Torsion)
            .collect();
        let (m, k) = (submatrix(&sys.m0, &idx), submatrix(&sys.k0, &idx));
        let zero = Mat::<f64>::zeros(idx.len(), idx.len());
        let sorted = |e: &QuadraticEigen| {
            let mut v: Vec<f64> = e.values.iter().map(|l| l.norm()).collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let a = sorted(&undamped_symmetric_eigen(&m, &k).unwrap());
        let b = sorted(&dense_quadratic_eigen(&m, &zero, &k).unwrap());
        let top = b.iter().fold(0.0f64, |x, y| x.max(y.abs()));
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            // Both are backward stable; the double zero (rigid-body) eigenvalue is perturbed to
            // O(√ε)·scale ≈ 1e-8·top in the first-order form, the others to O(ε)·top.
            assert!((x - y).abs() < 1e-7 * top, "{x} vs {y}");
        }
    }

    #[test]
    fn blocks_give_the_same_eigenvalues_as_the_whole() {
        let model = crate::model::examples::friswell_5_9_1(6);
        let sys = crate::assembly::RotorSystem::assemble(&model).unwrap();
        let mats = sys.matrices_at(300.0);
        let d = Mat::from_fn(sys.n(), sys.n(), |i, j| {
            mats.c[(i, j)] + 300.0 * mats.g[(i, j)]
        });
        let blocks = uncoupled_blocks(&[&mats.m, &d, &mats.k]);
        // Lateral, torsion and axial are three separate blocks.
        assert_eq!(blocks.len(), 3);
        let whole = dense_quadratic_eigen(&mats.m, &d, &mats.k).unwrap();
        let split = block_quadratic_eigen(&mats.m, &d, &mats.k).unwrap();
        let key = |v: &Vec<c64>| {
            let mut s: Vec<(f64, f64)> = v
                .iter()
                .filter(|l| l.norm() > 1.0)
                .map(|l| (l.im, l.re))
                .collect();
            s.sort_by(|a, b| a.partial_cmp(b).unwrap());
            s
        };
        let (a, b) = (key(&whole.values), key(&split.values));
        assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x.0 - y.0).abs() < 1e-8 * x.0.abs().max(1.0),
                "{x:?} vs {y:?}"
            );
        }
    }
}
