//! Banded matrices and their LU factorization with partial pivoting.
//!
//! Storage follows LAPACK's band format: column `j` holds rows `j − ku ..= j + kl`
//! contiguously, so entry `(i, j)` lives at `data[j·ld + ku + i − j]` with `ld = kl + ku + 1`.
//! The factorization ([`BandLu`]) keeps `kl` extra superdiagonals for the fill-in caused by
//! row interchanges, as `gbtrf` does.

use std::fmt::Debug;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use faer::{c64, Mat};

use crate::error::{Error, Result};

/// Scalars a [`BandMatrix`] can hold: `f64` and `c64`.
pub trait BandScalar:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// The additive identity.
    const ZERO: Self;
    /// The multiplicative identity.
    const ONE: Self;
    /// Cheap magnitude used for pivot selection (|re| + |im| for complex numbers).
    fn pivot_abs(self) -> f64;
    /// Squared modulus.
    fn abs2(self) -> f64;
    /// True when every component is finite.
    fn finite(self) -> bool;
}

impl BandScalar for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline]
    fn pivot_abs(self) -> f64 {
        self.abs()
    }
    #[inline]
    fn abs2(self) -> f64 {
        self * self
    }
    #[inline]
    fn finite(self) -> bool {
        self.is_finite()
    }
}

impl BandScalar for c64 {
    const ZERO: Self = c64::new(0.0, 0.0);
    const ONE: Self = c64::new(1.0, 0.0);
    #[inline]
    fn pivot_abs(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
    #[inline]
    fn abs2(self) -> f64 {
        self.norm_sqr()
    }
    #[inline]
    fn finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

/// Lower and upper half-bandwidths `(kl, ku)` of the nonzeros of a dense matrix.
pub fn bandwidths<T: Copy + PartialEq + Default>(a: &Mat<T>) -> (usize, usize) {
    let zero = T::default();
    let (mut kl, mut ku) = (0, 0);
    for j in 0..a.ncols() {
        let col = a.col_as_slice(j);
        if let Some(first) = col.iter().position(|v| *v != zero) {
            let last = col.iter().rposition(|v| *v != zero).unwrap_or(first);
            ku = ku.max(j.saturating_sub(first));
            kl = kl.max(last.saturating_sub(j));
        }
    }
    (kl, ku)
}

/// A square banded matrix with `kl` subdiagonals and `ku` superdiagonals.
#[derive(Debug, Clone, PartialEq)]
pub struct BandMatrix<T> {
    /// Order.
    pub n: usize,
    /// Number of subdiagonals.
    pub kl: usize,
    /// Number of superdiagonals.
    pub ku: usize,
    /// Column-major band storage, `n · (kl + ku + 1)` entries (see the module docs).
    pub data: Vec<T>,
}

impl BandMatrix<f64> {
    /// self += s · b, both in the same band layout.
    pub fn add_scaled(&mut self, s: f64, b: &BandMatrix<f64>) {
        assert!(
            (self.n, self.kl, self.ku) == (b.n, b.kl, b.ku),
            "band layouts differ"
        );
        for (x, y) in self.data.iter_mut().zip(&b.data) {
            *x += s * y;
        }
    }
}

impl<T: BandScalar> BandMatrix<T> {
    /// The zero matrix of order `n` with the given bandwidths.
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        BandMatrix {
            n,
            kl,
            ku,
            data: vec![T::ZERO; n * (kl + ku + 1)],
        }
    }

    /// Leading dimension of the band storage.
    #[inline]
    pub fn ld(&self) -> usize {
        self.kl + self.ku + 1
    }

    /// True when `(i, j)` lies inside the band.
    #[inline]
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && i + self.ku >= j && j + self.kl >= i
    }

    #[inline]
    fn index(&self, i: usize, j: usize) -> usize {
        j * self.ld() + self.ku + i - j
    }

    /// Entry `(i, j)`; zero outside the band.
    #[inline]
    pub fn get(&self, i: usize, j: usize) -> T {
        if self.in_band(i, j) {
            self.data[self.index(i, j)]
        } else {
            T::ZERO
        }
    }

    /// Adds `v` to entry `(i, j)`; panics when `(i, j)` is outside the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: T) {
        assert!(
            self.in_band(i, j),
            "({i}, {j}) is outside the band (n = {}, kl = {}, ku = {})",
            self.n,
            self.kl,
            self.ku
        );
        let idx = self.index(i, j);
        self.data[idx] += v;
    }

    /// The band `kl`, `ku` of a dense square matrix; entries outside it must be zero.
    ///
    /// Returns [`Error::Argument`] when the matrix is not square or has a nonzero outside the
    /// band.
    pub fn from_dense_with(a: &Mat<T>, kl: usize, ku: usize) -> Result<Self> {
        let n = a.nrows();
        if a.ncols() != n {
            return Err(Error::Argument(format!(
                "band matrix must be square, got {}×{}",
                n,
                a.ncols()
            )));
        }
        let mut b = Self::zeros(n, kl, ku);
        let ld = b.ld();
        for j in 0..n {
            let col = a.col_as_slice(j);
            let i0 = j.saturating_sub(ku);
            let i1 = (j + kl).min(n - 1);
            if let Some(i) = col[..i0]
                .iter()
                .chain(&col[i1 + 1..])
                .position(|v| *v != T::ZERO)
            {
                let i = if i < i0 { i } else { i - i0 + i1 + 1 };
                return Err(Error::Argument(format!(
                    "entry ({i}, {j}) lies outside the band kl = {kl}, ku = {ku}"
                )));
            }
            b.data[j * ld + ku + i0 - j..=j * ld + ku + i1 - j].copy_from_slice(&col[i0..=i1]);
        }
        Ok(b)
    }

    /// A dense square matrix in band form, bandwidths taken from its nonzeros.
    pub fn from_dense(a: &Mat<T>) -> Result<Self>
    where
        T: Default,
    {
        let (kl, ku) = bandwidths(a);
        Self::from_dense_with(a, kl, ku)
    }

    /// The dense copy of the matrix.
    pub fn to_dense(&self) -> Mat<T> {
        Mat::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }

    /// y = A x, for a vector of this or a wider scalar type (e.g. real A times complex x).
    pub fn mul_vec<X>(&self, x: &[X], y: &mut [X])
    where
        X: BandScalar + Mul<T, Output = X>,
    {
        let n = self.n;
        assert_eq!(x.len(), n, "mul_vec: x has the wrong length");
        assert_eq!(y.len(), n, "mul_vec: y has the wrong length");
        y.fill(X::ZERO);
        let ld = self.ld();
        for j in 0..n {
            let xj = x[j];
            if xj == X::ZERO {
                continue;
            }
            let i0 = j.saturating_sub(self.ku);
            let i1 = (j + self.kl).min(n - 1);
            let col = &self.data[j * ld + self.ku + i0 - j..=j * ld + self.ku + i1 - j];
            for (yi, &a) in y[i0..=i1].iter_mut().zip(col) {
                *yi += xj * a;
            }
        }
    }

    /// Frobenius norm.
    pub fn norm_frobenius(&self) -> f64 {
        self.data.iter().map(|v| v.abs2()).sum::<f64>().sqrt()
    }

    /// LU factorization with partial pivoting.
    pub fn lu(&self) -> Result<BandLu<T>> {
        let mut f = BandLu::empty();
        f.factor(self)?;
        Ok(f)
    }
}

/// LU factors P A = L U of a [`BandMatrix`] with partial (row) pivoting, `gbtrf`-style.
///
/// U has `kl + ku` superdiagonals; the multipliers of L stay in the `kl` subdiagonals with
/// the interchanges applied as they were made.
#[derive(Debug, Clone)]
pub struct BandLu<T> {
    n: usize,
    kl: usize,
    ku: usize,
    /// Column-major storage with leading dimension `2·kl + ku + 1`; diagonal at row `kl + ku`.
    data: Vec<T>,
    /// Row exchanged with row `j` at step `j`.
    piv: Vec<usize>,
}

impl<T: BandScalar> BandLu<T> {
    /// A factorization holding nothing yet, to be filled by [`BandLu::factor`].
    pub fn empty() -> Self {
        BandLu {
            n: 0,
            kl: 0,
            ku: 0,
            data: Vec::new(),
            piv: Vec::new(),
        }
    }

    /// Order of the factored matrix.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Factors `a` into `self`, reusing its storage.
    ///
    /// Returns [`Error::Numerical`] when a pivot column is exactly zero (the matrix is
    /// singular) or the factors are not finite.
    pub fn factor(&mut self, a: &BandMatrix<T>) -> Result<()> {
        let (n, kl, ku) = (a.n, a.kl, a.ku);
        let kv = kl + ku; // superdiagonals of U
        let ld = 2 * kl + ku + 1;
        self.n = n;
        self.kl = kl;
        self.ku = ku;
        self.data.clear();
        self.data.resize(n * ld, T::ZERO);
        self.piv.clear();
        self.piv.resize(n, 0);
        let ald = a.ld();
        for j in 0..n {
            let src = &a.data[j * ald..(j + 1) * ald];
            self.data[j * ld + kl..j * ld + kl + ald].copy_from_slice(src);
        }
        let data = &mut self.data;
        // Position of (i, j) in the factor storage.
        let at = |i: usize, j: usize| j * ld + kv + i - j;
        let mut ju = 0usize; // last column touched by U so far
        for j in 0..n {
            let km = kl.min(n - 1 - j);
            // Pivot search in column j, rows j..=j+km.
            let base = at(j, j);
            let mut p = 0;
            let mut best = data[base].pivot_abs();
            for i in 1..=km {
                let v = data[base + i].pivot_abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.piv[j] = j + p;
            if best == 0.0 || !best.is_finite() {
                return Err(Error::Numerical(format!(
                    "band LU: matrix is singular (zero or non-finite pivot in column {j} of {n})"
                )));
            }
            ju = ju.max((j + ku + p).min(n - 1));
            if p != 0 {
                for c in j..=ju {
                    data.swap(at(j, c), at(j + p, c));
                }
            }
            if km == 0 {
                continue;
            }
            let inv = T::ONE / data[base];
            for i in 1..=km {
                data[base + i] *= inv;
            }
            for c in j + 1..=ju {
                let t = data[at(j, c)];
                if t == T::ZERO {
                    continue;
                }
                let dst = at(j + 1, c);
                // Column j below the diagonal lies before column c in memory.
                let (lo, hi) = data.split_at_mut(dst);
                let l = &lo[base + 1..=base + km];
                for (u, &li) in hi[..km].iter_mut().zip(l) {
                    *u -= li * t;
                }
            }
        }
        if !self.data.iter().all(|v| v.finite()) {
            return Err(Error::Numerical("band LU: factors are not finite".into()));
        }
        Ok(())
    }

    /// Solves A x = b in place (`rhs` holds b on entry, x on exit) without allocating.
    pub fn solve_in_place(&self, rhs: &mut [T]) {
        let (n, kl) = (self.n, self.kl);
        assert_eq!(
            rhs.len(),
            n,
            "solve_in_place: right-hand side has the wrong length"
        );
        let kv = kl + self.ku;
        let ld = 2 * kl + self.ku + 1;
        let data = &self.data;
        // Forward: apply interchanges and L.
        if kl > 0 {
            for j in 0..n {
                let p = self.piv[j];
                if p != j {
                    rhs.swap(j, p);
                }
                let bj = rhs[j];
                if bj == T::ZERO {
                    continue;
                }
                let km = kl.min(n - 1 - j);
                let base = j * ld + kv + 1;
                for (r, &l) in rhs[j + 1..=j + km].iter_mut().zip(&data[base..base + km]) {
                    *r -= l * bj;
                }
            }
        }
        // Backward: U with kv superdiagonals, column-oriented.
        for j in (0..n).rev() {
            let col = j * ld;
            let xj = rhs[j] / data[col + kv];
            rhs[j] = xj;
            if xj == T::ZERO {
                continue;
            }
            let i0 = j.saturating_sub(kv);
            let off = col + kv - (j - i0);
            for (r, &u) in rhs[i0..j].iter_mut().zip(&data[off..col + kv]) {
                *r -= u * xj;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::Solve;

    /// Deterministic pseudo-random numbers in [−1, 1).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
        fn c(&mut self) -> c64 {
            c64::new(self.next(), self.next())
        }
    }

    fn random_band(n: usize, kl: usize, ku: usize, rng: &mut Lcg) -> Mat<c64> {
        Mat::from_fn(n, n, |i, j| {
            if i <= j + kl && j <= i + ku {
                rng.c()
            } else {
                c64::new(0.0, 0.0)
            }
        })
    }

    fn residual(a: &Mat<c64>, x: &[c64], b: &[c64]) -> f64 {
        let n = a.nrows();
        let mut r = 0.0f64;
        let mut bn = 0.0f64;
        for i in 0..n {
            let mut s = -b[i];
            for j in 0..n {
                s += a[(i, j)] * x[j];
            }
            r = r.max(s.norm());
            bn = bn.max(b[i].norm());
        }
        let an = (0..n)
            .map(|i| (0..n).map(|j| a[(i, j)].norm()).sum::<f64>())
            .fold(0.0, f64::max);
        let xn = x.iter().map(|v| v.norm()).fold(0.0, f64::max);
        r / (an * xn + bn)
    }

    #[test]
    fn random_complex_systems_match_dense_lu() {
        let mut rng = Lcg(7);
        for &(n, kl, ku) in &[
            (1, 0, 0),
            (5, 1, 2),
            (40, 3, 3),
            (60, 11, 11),
            (50, 0, 4),
            (45, 5, 0),
            (30, 7, 2),
        ] {
            let a = random_band(n, kl, ku, &mut rng);
            let band = BandMatrix::from_dense(&a).unwrap();
            assert!(band.kl <= kl && band.ku <= ku);
            let b: Vec<c64> = (0..n).map(|_| rng.c()).collect();
            let mut x = b.clone();
            band.lu().unwrap().solve_in_place(&mut x);
            let rhs = Mat::from_fn(n, 1, |i, _| b[i]);
            let xd = a.partial_piv_lu().solve(&rhs);
            let res = residual(&a, &x, &b);
            assert!(res < 1e-13, "n = {n}: residual {res}");
            // Random triangular-like bands are badly conditioned, so compare backward errors.
            let xd: Vec<c64> = (0..n).map(|i| xd[(i, 0)]).collect();
            let res_dense = residual(&a, &xd, &b);
            assert!(
                res <= 10.0 * res_dense + 1e-15,
                "n = {n}: {res} vs dense {res_dense}"
            );
        }
    }

    #[test]
    fn real_systems_and_mul_vec() {
        let mut rng = Lcg(11);
        let n = 30;
        let a = Mat::from_fn(n, n, |i, j| {
            if i <= j + 2 && j <= i + 3 {
                rng.next()
            } else {
                0.0
            }
        });
        let band = BandMatrix::from_dense(&a).unwrap();
        assert_eq!(band.to_dense(), a);
        let x: Vec<f64> = (0..n).map(|_| rng.next()).collect();
        let mut b = vec![0.0; n];
        band.mul_vec(&x, &mut b);
        for i in 0..n {
            let s: f64 = (0..n).map(|j| a[(i, j)] * x[j]).sum();
            assert!((s - b[i]).abs() < 1e-14);
        }
        let mut y = b.clone();
        band.lu().unwrap().solve_in_place(&mut y);
        let err = x
            .iter()
            .zip(&y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-10, "error {err}");
        // Real band times complex vector.
        let xc: Vec<c64> = x.iter().map(|&v| c64::new(v, -2.0 * v)).collect();
        let mut bc = vec![c64::new(0.0, 0.0); n];
        band.mul_vec(&xc, &mut bc);
        for i in 0..n {
            assert!((bc[i] - c64::new(b[i], -2.0 * b[i])).norm() < 1e-13);
        }
    }

    #[test]
    fn zero_diagonal_needs_pivoting() {
        // Tridiagonal with a zero diagonal: unpivoted elimination fails at the first step.
        let n = 9;
        let a = Mat::from_fn(n, n, |i, j| {
            if i == j {
                c64::new(0.0, 0.0)
            } else if i + 1 == j || j + 1 == i {
                c64::new(1.0 + i as f64, 0.5 * j as f64)
            } else {
                c64::new(0.0, 0.0)
            }
        });
        // n odd → this matrix is singular; make it regular by one nonzero diagonal entry.
        let mut a = a;
        a[(n - 1, n - 1)] = c64::new(2.0, 0.0);
        let band = BandMatrix::from_dense(&a).unwrap();
        assert_eq!((band.kl, band.ku), (1, 1));
        let b: Vec<c64> = (0..n).map(|i| c64::new(i as f64, 1.0)).collect();
        let mut x = b.clone();
        band.lu().unwrap().solve_in_place(&mut x);
        assert!(x.iter().all(|v| v.re.is_finite() && v.im.is_finite()));
        assert!(residual(&a, &x, &b) < 1e-14);
    }

    #[test]
    fn singular_matrix_is_an_error() {
        // Two equal rows.
        let mut b = BandMatrix::<c64>::zeros(4, 1, 1);
        for (i, j, v) in [
            (0, 0, 1.0),
            (0, 1, 2.0),
            (1, 0, 1.0),
            (1, 1, 2.0),
            (2, 2, 3.0),
            (3, 3, 1.0),
            (2, 3, 1.0),
            (3, 2, 1.0),
        ] {
            b.add(i, j, c64::new(v, 0.0));
        }
        assert!(matches!(b.lu(), Err(Error::Numerical(_))));
        // A zero column.
        let mut z = BandMatrix::<f64>::zeros(3, 1, 1);
        z.add(0, 0, 1.0);
        z.add(2, 2, 1.0);
        assert!(matches!(z.lu(), Err(Error::Numerical(_))));
        // Non-finite entries.
        let mut f = BandMatrix::<f64>::zeros(2, 0, 0);
        f.add(0, 0, f64::NAN);
        f.add(1, 1, 1.0);
        assert!(f.lu().is_err());
    }

    #[test]
    fn outside_band_is_rejected() {
        let mut a = Mat::<f64>::zeros(4, 4);
        a[(3, 0)] = 1.0;
        assert!(BandMatrix::from_dense_with(&a, 1, 1).is_err());
        assert_eq!(BandMatrix::from_dense(&a).unwrap().kl, 3);
    }
}
