//! The factorisation of the FE Newton matrix: banded LU without row interchanges when that
//! is accurate, else the pivoted banded LU.
//!
//! S = M + c_v D + c_q K is dominated by its symmetric positive definite part (mass, damping,
//! stiffness); for such matrices Gaussian elimination needs no pivoting (Golub & Van Loan,
//! Matrix Computations, 4th ed., §4.2–4.4), and without interchanges U keeps the k_u
//! superdiagonals of S instead of k_l + k_u, so each solve costs a third less. Partial
//! pivoting would still swap rows here (translation and rotation rows have entries of very
//! different size), so the unpivoted factors are accepted only after a check: one solve of
//! S x = b for a test vector must have a componentwise backward error
//! max_i |S x − b|_i / (|S| |x| + |b|)_i (Oettli–Prager) below [`BACKWARD_TOL`]; otherwise the
//! pivoted [`BandLu`] is used.

use crate::error::Result;
use crate::linalg::band::{BandLu, BandMatrix};

/// Largest componentwise backward error accepted from the unpivoted factors (a few hundred
/// unit round-offs: what a backward-stable elimination of a 200-DOF band gives).
pub(crate) const BACKWARD_TOL: f64 = 1e-13;

/// Factors of the Newton matrix (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct NewtonLu {
    n: usize,
    kl: usize,
    ku: usize,
    /// Unpivoted L\U in band storage (leading dimension kl + ku + 1, diagonal at row ku).
    plain: Vec<f64>,
    /// Reciprocals of U's diagonal (a multiplication instead of a division in the chain of
    /// dependent operations of the back substitution).
    inv_diag: Vec<f64>,
    /// Row-wise copies of the factors for the substitutions: n × kl entries of L (row j:
    /// columns j − kl .. j − 1) then n × ku of D⁻¹U (row j: columns j + ku down to j + 1).
    rows: Vec<f64>,
    use_plain: bool,
    pivoted: BandLu<f64>,
    /// Test vectors of the check (3 n).
    work: Vec<f64>,
}

impl NewtonLu {
    /// Nothing factored yet.
    pub(crate) fn empty() -> NewtonLu {
        NewtonLu {
            n: 0,
            kl: 0,
            ku: 0,
            plain: Vec::new(),
            inv_diag: Vec::new(),
            rows: Vec::new(),
            use_plain: false,
            pivoted: BandLu::empty(),
            work: Vec::new(),
        }
    }

    /// True when the last factorisation is the unpivoted one.
    #[cfg(test)]
    pub(crate) fn is_plain(&self) -> bool {
        self.use_plain
    }

    /// Factors `s` (errors as [`BandLu::factor`] when even the pivoted LU fails).
    pub(crate) fn factor(&mut self, s: &BandMatrix<f64>) -> Result<()> {
        self.n = 0;
        self.use_plain = self.factor_plain(s) && self.check(s);
        if !self.use_plain {
            self.pivoted.factor(s)?;
        }
        self.n = s.n;
        Ok(())
    }

    /// Unpivoted elimination into `plain`; false at a zero or non-finite pivot.
    fn factor_plain(&mut self, s: &BandMatrix<f64>) -> bool {
        let (n, kl, ku) = (s.n, s.kl, s.ku);
        let ld = kl + ku + 1;
        self.kl = kl;
        self.ku = ku;
        self.plain.clear();
        self.plain.extend_from_slice(&s.data);
        let a = &mut self.plain;
        for j in 0..n {
            let d = j * ld + ku;
            let piv = a[d];
            if piv == 0.0 || !piv.is_finite() {
                return false;
            }
            let km = kl.min(n - 1 - j);
            let inv = 1.0 / piv;
            for l in &mut a[d + 1..=d + km] {
                *l *= inv;
            }
            for c in j + 1..=(j + ku).min(n - 1) {
                let t = a[c * ld + ku + j - c];
                if t == 0.0 {
                    continue;
                }
                // Rows j+1..=j+km of column c follow row j of it; column j lies before.
                let dst = c * ld + ku + j + 1 - c;
                let (lo, hi) = a.split_at_mut(dst);
                for (u, l) in hi[..km].iter_mut().zip(&lo[d + 1..=d + km]) {
                    *u -= l * t;
                }
            }
        }
        if !a.iter().all(|v| v.is_finite()) {
            return false;
        }
        self.inv_diag.clear();
        self.inv_diag
            .extend((0..n).map(|j| 1.0 / self.plain[j * ld + ku]));
        let a = &self.plain;
        self.rows.clear();
        self.rows.resize(n * (kl + ku), 0.0);
        let (l, u) = self.rows.split_at_mut(n * kl);
        for j in 0..n {
            for k in 1..=kl.min(j) {
                l[j * kl + kl - k] = a[(j - k) * ld + ku + k];
            }
            for k in 1..=ku.min(n - 1 - j) {
                u[j * ku + ku - k] = a[(j + k) * ld + ku - k] * self.inv_diag[j];
            }
        }
        true
    }

    /// Componentwise backward error of one unpivoted solve below [`BACKWARD_TOL`].
    fn check(&mut self, s: &BandMatrix<f64>) -> bool {
        let n = s.n;
        self.n = n;
        let mut work = std::mem::take(&mut self.work);
        work.clear();
        work.resize(3 * n, 0.0);
        let (x, rest) = work.split_at_mut(n);
        let (r, scale) = rest.split_at_mut(n);
        for i in 0..n {
            let b = 1.0 + 0.5 * (i as f64 * 0.61).sin();
            x[i] = b;
            r[i] = b;
            scale[i] = b.abs();
        }
        self.solve_plain(x);
        let ld = s.ld();
        for (j, &xj) in x.iter().enumerate() {
            for i in j.saturating_sub(s.ku)..(j + s.kl + 1).min(n) {
                let v = s.data[j * ld + s.ku + i - j] * xj;
                r[i] -= v;
                scale[i] += v.abs();
            }
        }
        let ok = r
            .iter()
            .zip(scale.iter())
            .all(|(ri, si)| ri.abs() <= BACKWARD_TOL * si);
        self.work = work;
        ok
    }

    /// Forward and back substitution with the unpivoted factors, column by column (axpy
    /// updates over contiguous columns of L and U; measured faster here than row-wise dot
    /// products, whose sums form one dependency chain per row).
    fn solve_plain(&self, x: &mut [f64]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let (l, u) = self.rows.split_at(n * kl);
        // Row-wise substitutions with the bandwidth a compile-time constant (loops unrolled)
        // and the last two unknowns kept in registers: the chain of dependent operations
        // from one unknown to the next is then one multiply and one subtract, where the
        // column-wise form also waits for a store and a reload. The subtractions run in the
        // column-wise order (oldest unknown first), so the results are the same.
        macro_rules! fixed {
            ($f:ident, $w:expr, $args:tt, $($k:literal)*) => {
                match $w {
                    $($k => { $f::<$k> $args; true })*
                    _ => false,
                }
            };
        }
        let done = fixed!(forward_rows, kl, (l, x), 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
        if !done {
            for j in 0..n {
                self.forward_column(j, x);
            }
        }
        let done =
            fixed!(back_rows, ku, (u, &self.inv_diag, x), 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
        if !done {
            for j in (0..n).rev() {
                self.back_column(j, x);
            }
        }
    }

    /// Column `j` of the forward substitution with the unpivoted factors (L y = b).
    #[inline(always)]
    fn forward_column(&self, j: usize, x: &mut [f64]) {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let xj = x[j];
        if xj == 0.0 {
            return;
        }
        let km = kl.min(n - 1 - j);
        let d = j * (kl + ku + 1) + ku;
        for (xi, l) in x[j + 1..=j + km]
            .iter_mut()
            .zip(&self.plain[d + 1..=d + km])
        {
            *xi -= l * xj;
        }
    }

    /// Column `j` of the back substitution with the unpivoted factors (U x = y), after
    /// columns j + 1.. .
    #[inline(always)]
    fn back_column(&self, j: usize, x: &mut [f64]) {
        let (kl, ku) = (self.kl, self.ku);
        let d = j * (kl + ku + 1) + ku;
        let xj = x[j] * self.inv_diag[j];
        x[j] = xj;
        if xj == 0.0 {
            return;
        }
        let i0 = j.saturating_sub(ku);
        for (xi, u) in x[i0..j].iter_mut().zip(&self.plain[d - (j - i0)..d]) {
            *xi -= u * xj;
        }
    }

    /// Solves S x = b in place (`x` holds b on entry).
    pub(crate) fn solve_in_place(&mut self, x: &mut [f64]) {
        assert_eq!(x.len(), self.n, "right-hand side has the wrong length");
        if self.use_plain {
            self.solve_plain(x);
        } else {
            self.pivoted.solve_in_place(x);
        }
    }
}

/// L y = b in place by rows, W = kl (`l`: row j holds columns j − W .. j − 1).
fn forward_rows<const W: usize>(l: &[f64], x: &mut [f64]) {
    let n = x.len();
    for j in 0..W.min(n) {
        let mut s = x[j];
        for t in W - j..W {
            s -= l[j * W + t] * x[j + t - W];
        }
        x[j] = s;
    }
    if n <= W {
        return;
    }
    let (mut p2, mut p1) = (if W >= 2 { x[W - 2] } else { 0.0 }, x[W - 1]);
    for j in W..n {
        let lr: &[f64; W] = l[j * W..(j + 1) * W].try_into().expect("row of L");
        let xs = &x[j - W..j];
        let mut s = x[j];
        for t in 0..W.saturating_sub(2) {
            s -= lr[t] * xs[t];
        }
        if W >= 2 {
            s -= lr[W - 2] * p2;
        }
        s -= lr[W - 1] * p1;
        x[j] = s;
        p2 = p1;
        p1 = s;
    }
}

/// D U' x = y in place by rows, W = ku (`u`: row j holds U's columns j + W down to j + 1
/// divided by the pivot, `inv`: reciprocal pivots).
fn back_rows<const W: usize>(u: &[f64], inv: &[f64], x: &mut [f64]) {
    let n = x.len();
    let tail = W.min(n);
    for j in (n - tail..n).rev() {
        let mut s = x[j] * inv[j];
        for t in 0..W {
            let k = j + W - t;
            if k < n {
                s -= u[j * W + t] * x[k];
            }
        }
        x[j] = s;
    }
    if n <= W {
        return;
    }
    let (mut p2, mut p1) = (if W >= 2 { x[n - W + 1] } else { 0.0 }, x[n - W]);
    for j in (0..n - W).rev() {
        let ur: &[f64; W] = u[j * W..(j + 1) * W].try_into().expect("row of U");
        let xs = &x[j + 1..j + W + 1];
        let mut s = x[j] * inv[j];
        for t in 0..W.saturating_sub(2) {
            s -= ur[t] * xs[W - 1 - t];
        }
        if W >= 2 {
            s -= ur[W - 2] * p2;
        }
        s -= ur[W - 1] * p1;
        x[j] = s;
        p2 = p1;
        p1 = s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn band_from(
        n: usize,
        kl: usize,
        ku: usize,
        f: impl Fn(usize, usize) -> f64,
    ) -> BandMatrix<f64> {
        let mut b = BandMatrix::zeros(n, kl, ku);
        for j in 0..n {
            for i in j.saturating_sub(ku)..(j + kl + 1).min(n) {
                b.add(i, j, f(i, j));
            }
        }
        b
    }

    fn solve_error(lu: &mut NewtonLu, s: &BandMatrix<f64>) -> f64 {
        let n = s.n;
        let xt: Vec<f64> = (0..n).map(|i| (i as f64 * 0.3).cos()).collect();
        let mut b = vec![0.0; n];
        s.mul_vec(&xt, &mut b);
        lu.solve_in_place(&mut b);
        b.iter()
            .zip(&xt)
            .fold(0.0f64, |m, (x, t)| m.max((x - t).abs()))
    }

    #[test]
    fn unpivoted_factors_are_used_only_when_accurate() {
        let (n, kl, ku) = (30, 3, 2);
        // Symmetric-part dominant (diagonal 4, small skew part): no pivoting needed.
        let spd = band_from(n, kl, ku, |i, j| {
            if i == j {
                4.0 + (i as f64).sin()
            } else {
                0.3 / (1 + i + j) as f64 + if i > j { 0.2 } else { -0.2 }
            }
        });
        let mut lu = NewtonLu::empty();
        lu.factor(&spd).unwrap();
        assert!(lu.is_plain());
        // Accurate to round-off amplified by a small condition number.
        assert!(solve_error(&mut lu, &spd) < 1e-13);
        // A zero diagonal needs interchanges: the pivoted LU takes over and is accurate.
        // Rows of a diagonally dominant A swapped in pairs: P A has zeros on its diagonal.
        let a = |i: usize, j: usize| match j as isize - i as isize {
            0 => 4.0,
            1 => 1.0,
            -2 => 0.5,
            _ => 0.0,
        };
        let swap = band_from(n, kl, ku, |i, j| a(i ^ 1, j));
        lu.factor(&swap).unwrap();
        assert!(!lu.is_plain());
        assert!(solve_error(&mut lu, &swap) < 1e-10);
        // A tiny, non-zero pivot (growth 1e14) fails the backward-error check.
        let tiny = band_from(n, kl, ku, |i, j| match (i, j) {
            (0, 0) => 1e-14,
            _ if i == j => 4.0,
            _ => 1.0,
        });
        lu.factor(&tiny).unwrap();
        assert!(!lu.is_plain());
        assert!(solve_error(&mut lu, &tiny) < 1e-8);
    }
}
