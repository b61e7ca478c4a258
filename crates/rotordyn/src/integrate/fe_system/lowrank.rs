//! Low-rank update of a factored Newton matrix for the nonlinear elements' current Jacobians.
//!
//! The factored matrix is S_f = S_lin − E J₀ Eᵀ, with E the columns of the unit matrix on
//! the m nonlinear DOFs (one per element DOF, flat) and J₀ = cq ∂f/∂q + cv ∂f/∂q̇ block
//! diagonal (one block per element) at the factorisation. The current Newton matrix is
//! S = S_lin − E J Eᵀ = S_f + E Γ Eᵀ with Γ = J₀ − J, so by the Sherman–Morrison–Woodbury
//! identity (Golub & Van Loan, Matrix Computations, 4th ed., §2.1.4)
//!
//!   S⁻¹ b = y − Z (I + Γ W)⁻¹ Γ Eᵀ y,  y = S_f⁻¹ b,  Z = S_f⁻¹ E,  W = Eᵀ Z,
//!
//! one band solve plus an m × m dense solve; Z (m band solves) is formed once per
//! factorisation. I + Γ W is singular exactly when S is (det S = det S_f · det(I + Γ W)).

use super::blocks::BlockLu;

/// Largest number of nonlinear DOFs the update is used for (cost m³/3 per solve).
pub(crate) const MAX_RANK: usize = 24;

/// Work and factors of the update (see the module docs).
#[derive(Debug, Clone, Default)]
pub(crate) struct LowRank {
    /// Z = S_f⁻¹ E, column-major n × m.
    z: Vec<f64>,
    /// W = Eᵀ Z, row-major m × m.
    w: Vec<f64>,
    /// J₀ (flat per-element row-major blocks).
    j0: Vec<f64>,
    /// Coefficients (cq, cv) of the factorisation.
    cq: f64,
    cv: f64,
    /// Z, W and J₀ belong to the current factorisation.
    ready: bool,
    gamma: Vec<f64>,
    t: Vec<f64>,
    s: Vec<f64>,
    u: Vec<f64>,
}

/// The nonlinear elements' DOF map and Jacobian buffers, as held by the system.
pub(crate) struct NlBlocks<'a> {
    /// System coordinate of each element DOF (flat).
    pub map: &'a [usize],
    /// Offsets of each element's DOFs in `map` (elements + 1 entries).
    pub off: &'a [usize],
    /// Offsets of each element's Jacobian block (elements + 1 entries).
    pub joff: &'a [usize],
    /// ∂f/∂q blocks, row-major.
    pub dq: &'a [f64],
    /// ∂f/∂q̇ blocks, row-major.
    pub dv: &'a [f64],
}

impl LowRank {
    /// Forgets the factors (after a factorisation the update does not support).
    pub(crate) fn clear(&mut self) {
        self.ready = false;
    }

    /// Sets up Z, W and J₀ for the factorisation `lu` made with coefficients (cq, cv) and the
    /// Jacobians in `nl`.
    pub(crate) fn prepare(&mut self, lu: &mut BlockLu, nl: &NlBlocks, cq: f64, cv: f64) {
        let m = nl.map.len();
        self.ready = false;
        if m == 0 || m > MAX_RANK {
            return;
        }
        let n = lu.n();
        self.z.clear();
        self.z.resize(n * m, 0.0);
        for (c, &i) in nl.map.iter().enumerate() {
            let col = &mut self.z[c * n..(c + 1) * n];
            col[i] = 1.0;
            lu.solve_in_place(col);
        }
        self.w.clear();
        self.w.resize(m * m, 0.0);
        for (r, &i) in nl.map.iter().enumerate() {
            for c in 0..m {
                self.w[r * m + c] = self.z[c * n + i];
            }
        }
        self.j0.clear();
        self.j0
            .extend(nl.dq.iter().zip(nl.dv).map(|(q, v)| cq * q + cv * v));
        self.cq = cq;
        self.cv = cv;
        self.gamma.resize(m * m, 0.0);
        self.t.resize(m * m, 0.0);
        self.s.resize(m, 0.0);
        self.u.resize(m, 0.0);
        self.ready = true;
    }

    /// Turns y = S_f⁻¹ b into S⁻¹ b for the Jacobians now in `nl`. Returns false (y left
    /// as it is) when the update is not set up or I + Γ W is numerically singular.
    pub(crate) fn correct(&mut self, nl: &NlBlocks, y: &mut [f64]) -> bool {
        if !self.ready {
            return false;
        }
        let m = nl.map.len();
        let n = y.len();
        // Γ = J₀ − J, block diagonal, expanded to m × m.
        self.gamma.fill(0.0);
        let mut any = false;
        for e in 0..nl.off.len() - 1 {
            let (a, b) = (nl.off[e], nl.off[e + 1]);
            let nd = b - a;
            let ja = nl.joff[e];
            for r in 0..nd {
                for c in 0..nd {
                    let p = ja + r * nd + c;
                    let g = self.j0[p] - (self.cq * nl.dq[p] + self.cv * nl.dv[p]);
                    if g != 0.0 {
                        any = true;
                    }
                    self.gamma[(a + r) * m + a + c] = g;
                }
            }
        }
        if !any {
            return true;
        }
        for (k, &i) in nl.map.iter().enumerate() {
            self.u[k] = y[i];
        }
        // T = I + Γ W, s = Γ u.
        for r in 0..m {
            let mut su = 0.0;
            for c in 0..m {
                let g = self.gamma[r * m + c];
                su += g * self.u[c];
                let mut acc = 0.0;
                for k in 0..m {
                    acc += self.gamma[r * m + k] * self.w[k * m + c];
                }
                self.t[r * m + c] = acc + if r == c { 1.0 } else { 0.0 };
            }
            self.s[r] = su;
        }
        if !dense_solve(&mut self.t, &mut self.s, m) {
            return false;
        }
        for (c, &sc) in self.s.iter().enumerate() {
            if sc != 0.0 {
                for (yi, zi) in y.iter_mut().zip(&self.z[c * n..(c + 1) * n]) {
                    *yi -= zi * sc;
                }
            }
        }
        true
    }
}

/// Solves the row-major m × m system `a x = b` in place (b ← x) by Gaussian elimination with
/// partial pivoting; false if a pivot is zero or not finite.
fn dense_solve(a: &mut [f64], b: &mut [f64], m: usize) -> bool {
    for j in 0..m {
        let p = (j..m)
            .max_by(|&r, &s| a[r * m + j].abs().total_cmp(&a[s * m + j].abs()))
            .unwrap();
        let piv = a[p * m + j];
        if piv == 0.0 || !piv.is_finite() {
            return false;
        }
        if p != j {
            for c in 0..m {
                a.swap(j * m + c, p * m + c);
            }
            b.swap(j, p);
        }
        for r in j + 1..m {
            let l = a[r * m + j] / piv;
            if l != 0.0 {
                for c in j..m {
                    a[r * m + c] -= l * a[j * m + c];
                }
                b[r] -= l * b[j];
            }
        }
    }
    for j in (0..m).rev() {
        let mut x = b[j];
        for c in j + 1..m {
            x -= a[j * m + c] * b[c];
        }
        b[j] = x / a[j * m + j];
    }
    b.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::dense_solve;

    #[test]
    fn dense_solve_needs_pivoting_and_detects_singularity() {
        // [[0, 2], [3, 1]] x = [4, 5]: x = (1, 2); the zero (0, 0) entry needs a swap.
        let mut a = vec![0.0, 2.0, 3.0, 1.0];
        let mut b = vec![4.0, 5.0];
        assert!(dense_solve(&mut a, &mut b, 2));
        assert!(
            (b[0] - 1.0).abs() < 1e-15 && (b[1] - 2.0).abs() < 1e-15,
            "{b:?}"
        );
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        let mut b = vec![1.0, 1.0];
        assert!(!dense_solve(&mut a, &mut b, 2));
    }
}
