//! Band matrices stored diagonal by diagonal, and the fused products of
//! [`super::FeTransient`]'s residual over them.
//!
//! Diagonal d = j − i ∈ [−kl, ku] of an n × n band matrix is one contiguous run of n values
//! (row i at `(d + kl)·n + i`); the entries that fall outside the matrix are kept zero. A
//! product then runs kl + ku + 1 loops of length ≈ n over equal-length slices (no index
//! arithmetic, no bounds checks inside), which the compiler vectorises; the column-wise band
//! layout instead gives loops of length kl + ku + 1. Diagonals that are entirely zero (in a
//! node-by-node FE numbering, e.g. the odd diagonals of M and K, which couple the x–z and
//! y–z bending planes) are skipped.

use crate::linalg::band::BandMatrix;

/// An n × n band matrix in diagonal-wise storage.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Dia {
    n: usize,
    kl: usize,
    ku: usize,
    data: Vec<f64>,
    /// Diagonals holding a nonzero entry (kept by [`Dia::refresh`]).
    active: Vec<bool>,
}

impl Dia {
    /// The zero matrix with `kl` sub- and `ku` superdiagonals.
    pub(crate) fn zeros(n: usize, kl: usize, ku: usize) -> Dia {
        Dia {
            n,
            kl,
            ku,
            data: vec![0.0; n * (kl + ku + 1)],
            active: vec![false; kl + ku + 1],
        }
    }

    /// Marks the diagonals that hold a nonzero entry (after the values changed).
    pub(crate) fn refresh(&mut self) {
        let n = self.n;
        for (k, a) in self.active.iter_mut().enumerate() {
            *a = self.data[k * n..(k + 1) * n].iter().any(|&v| v != 0.0);
        }
    }

    /// The same matrix as a (LAPACK-layout) [`BandMatrix`] of the same bandwidths.
    pub(crate) fn from_band(b: &BandMatrix<f64>) -> Dia {
        let mut d = Dia::zeros(b.n, b.kl, b.ku);
        for k in 0..d.kl + d.ku + 1 {
            let (lo, hi) = d.rows(k);
            for i in lo..hi {
                let j = i + k - d.kl;
                d.data[k * d.n + i] = b.get(i, j);
            }
        }
        d.refresh();
        d
    }

    /// Valid rows `lo..hi` of diagonal index `k` (diagonal d = k − kl).
    #[inline]
    fn rows(&self, k: usize) -> (usize, usize) {
        let n = self.n;
        if k < self.kl {
            ((self.kl - k).min(n), n)
        } else {
            (0, n.saturating_sub(k - self.kl))
        }
    }

    /// Adds `v` to entry (i, j), which must lie in the band (call [`Dia::refresh`] after).
    pub(crate) fn add(&mut self, i: usize, j: usize, v: f64) {
        assert!(
            i < self.n && j < self.n && i + self.ku >= j && j + self.kl >= i,
            "({i}, {j}) is outside the band (n = {}, kl = {}, ku = {})",
            self.n,
            self.kl,
            self.ku
        );
        self.data[(j + self.kl - i) * self.n + i] += v;
    }

    /// Entry (i, j) (zero outside the band).
    #[cfg(test)]
    pub(crate) fn get(&self, i: usize, j: usize) -> f64 {
        if i < self.n && j < self.n && i + self.ku >= j && j + self.kl >= i {
            self.data[(j + self.kl - i) * self.n + i]
        } else {
            0.0
        }
    }

    /// self = a + s·b (all three of the same shape; call [`Dia::refresh`] after).
    pub(crate) fn set_combination(&mut self, a: &Dia, s: f64, b: &Dia) {
        debug_assert!(a.data.len() == self.data.len() && b.data.len() == self.data.len());
        for ((o, x), y) in self.data.iter_mut().zip(&a.data).zip(&b.data) {
            *o = x + s * y;
        }
    }

    /// self += s · b (same layout).
    pub(crate) fn add_scaled(&mut self, s: f64, b: &Dia) {
        debug_assert!(b.data.len() == self.data.len());
        for (o, y) in self.data.iter_mut().zip(&b.data) {
            *o += s * y;
        }
    }

    /// Writes Σ c_k A_k into the band matrix `s` (same bandwidths as the terms).
    pub(crate) fn write_band(terms: &[(f64, &Dia)], s: &mut BandMatrix<f64>) {
        let d0 = terms[0].1;
        let (n, kl, ku) = (d0.n, d0.kl, d0.ku);
        assert!(s.n == n && s.kl == kl && s.ku == ku, "band shapes differ");
        let ld = s.ld();
        s.data.fill(0.0);
        for k in 0..kl + ku + 1 {
            let (lo, hi) = d0.rows(k);
            for i in lo..hi {
                let j = i + k - kl;
                let v: f64 = terms.iter().map(|(c, a)| c * a.data[k * n + i]).sum();
                s.data[j * ld + ku + i - j] = v;
            }
        }
    }

    /// The diagonal pieces of one product: for diagonal `k`, (y rows, A values, x values).
    #[inline]
    fn span(&self, k: usize) -> (usize, usize, usize) {
        let (lo, hi) = self.rows(k);
        // x index of row lo on this diagonal: lo + d, d = k − kl.
        (lo, hi, lo + k - self.kl)
    }
}

/// y += a x on one diagonal's slices.
#[inline(always)]
fn k1(y: &mut [f64], a: &[f64], x: &[f64]) {
    for ((yi, ai), xi) in y.iter_mut().zip(a).zip(x) {
        *yi += ai * xi;
    }
}

/// y += a x + b u on one diagonal's slices.
#[inline(always)]
fn k2(y: &mut [f64], a: &[f64], x: &[f64], b: &[f64], u: &[f64]) {
    for ((((yi, ai), xi), bi), ui) in y.iter_mut().zip(a).zip(x).zip(b).zip(u) {
        *yi += ai * xi + bi * ui;
    }
}

/// y += a x + b u + c w on one diagonal's slices.
#[inline(always)]
fn k3(y: &mut [f64], a: &[f64], x: &[f64], b: &[f64], u: &[f64], c: &[f64], w: &[f64]) {
    for (((((yi, ai), xi), (bi, ui)), ci), wi) in y
        .iter_mut()
        .zip(a)
        .zip(x)
        .zip(b.iter().zip(u))
        .zip(c)
        .zip(w)
    {
        *yi += ai * xi + bi * ui + ci * wi;
    }
}

/// y += Σ A_t x_t over the terms (all of one shape), one pass over the diagonals, each
/// diagonal with the terms that are nonzero on it.
fn fused(terms: &[(&Dia, &[f64])], y: &mut [f64]) {
    let a0 = terms[0].0;
    let n = a0.n;
    assert!(y.len() == n, "dimension mismatch");
    for (a, x) in terms {
        assert!(
            a.n == n && a.kl == a0.kl && a.ku == a0.ku,
            "band shapes differ"
        );
        assert!(x.len() == n, "dimension mismatch");
    }
    // At most three terms: pick the active ones per diagonal without allocating.
    assert!(terms.len() <= 3, "at most three terms");
    for k in 0..a0.kl + a0.ku + 1 {
        let (lo, hi, xo) = a0.span(k);
        let len = hi - lo;
        let mut act: [(&[f64], &[f64]); 3] = [(&[], &[]); 3];
        let mut na = 0;
        for (a, x) in terms {
            if a.active[k] {
                act[na] = (&a.data[k * n + lo..k * n + hi], &x[xo..xo + len]);
                na += 1;
            }
        }
        let ys = &mut y[lo..hi];
        match na {
            0 => {}
            1 => k1(ys, act[0].0, act[0].1),
            2 => k2(ys, act[0].0, act[0].1, act[1].0, act[1].1),
            _ => k3(
                ys, act[0].0, act[0].1, act[1].0, act[1].1, act[2].0, act[2].1,
            ),
        }
    }
}

/// y += A x.
pub(crate) fn mul_add(a: &Dia, x: &[f64], y: &mut [f64]) {
    fused(&[(a, x)], y);
}

/// y += A x + B u (same shapes), one pass over the diagonals.
pub(crate) fn mul_add2(a: &Dia, x: &[f64], b: &Dia, u: &[f64], y: &mut [f64]) {
    fused(&[(a, x), (b, u)], y);
}

/// y += A x + B u + C w (same shapes), one pass over the diagonals.
#[allow(clippy::too_many_arguments)]
pub(crate) fn mul_add3(a: &Dia, x: &[f64], b: &Dia, u: &[f64], c: &Dia, w: &[f64], y: &mut [f64]) {
    fused(&[(a, x), (b, u), (c, w)], y);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A band matrix with pseudo-random entries, some diagonals entirely zero.
    fn band(n: usize, kl: usize, ku: usize, seed: f64) -> BandMatrix<f64> {
        let mut b = BandMatrix::zeros(n, kl, ku);
        for j in 0..n {
            for i in j.saturating_sub(ku)..(j + kl + 1).min(n) {
                if (i + 2 * j) % 5 != 1 {
                    let v = ((i * n + j) as f64 * seed).sin();
                    b.add(i, j, v);
                }
            }
        }
        // Clear diagonal +1 completely so it is skipped.
        for i in 0..n - 1 {
            let v = b.get(i, i + 1);
            b.add(i, i + 1, -v);
        }
        b
    }

    #[test]
    fn products_and_band_copies_equal_the_band_matrix() {
        let (n, kl, ku) = (13, 3, 4);
        let (a, b, c) = (
            band(n, kl, ku, 0.37),
            band(n, kl, ku, 1.1),
            band(n, kl, ku, 2.9),
        );
        let (da, db, dc) = (Dia::from_band(&a), Dia::from_band(&b), Dia::from_band(&c));
        assert!(!da.active[kl + 1] && da.active[kl]);
        for i in 0..n {
            for j in 0..n {
                assert_eq!(da.get(i, j), a.get(i, j), "({i}, {j})");
            }
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
        let u: Vec<f64> = (0..n).map(|i| (i as f64 * 1.9).sin()).collect();
        let w: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let (mut ax, mut bu, mut cw) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        a.mul_vec(&x, &mut ax);
        b.mul_vec(&u, &mut bu);
        c.mul_vec(&w, &mut cw);
        let mut y = vec![0.0; n];
        mul_add3(&da, &x, &db, &u, &dc, &w, &mut y);
        for i in 0..n {
            let e = ax[i] + bu[i] + cw[i];
            // Same products summed in another order: round-off only.
            assert!(
                (y[i] - e).abs() < 1e-13 * (1.0 + e.abs()),
                "{i}: {} vs {e}",
                y[i]
            );
        }
        // Σ c_k A_k written back to band storage.
        let mut s = BandMatrix::zeros(n, kl, ku);
        Dia::write_band(&[(2.0, &da), (-0.5, &db)], &mut s);
        for i in 0..n {
            for j in 0..n {
                let e = 2.0 * a.get(i, j) - 0.5 * b.get(i, j);
                assert!((s.get(i, j) - e).abs() < 1e-15, "({i}, {j})");
            }
        }
    }
}
