//! Nonzero column runs of small dense blocks, and the blade blocks of a bladed system as
//! one banded matrix stored by diagonals.

use super::Blade;

/// (column, first row, end row) runs of an n × n pattern `nz` holding all its nonzeros,
/// gaps of up to two zero rows merged (cheaper to multiply than to split).
pub(super) fn runs_of(n: usize, nz: impl Fn(usize, usize) -> bool) -> Vec<(usize, usize, usize)> {
    let mut runs = Vec::new();
    for j in 0..n {
        push_runs(j, (0..n).filter(|&i| nz(i, j)), &mut runs);
    }
    runs
}

/// Appends to `runs` the (column `j`, first row, end row) runs covering the increasing
/// nonzero `rows`, gaps of up to two zero rows merged.
pub(in crate::integrate::bladed) fn push_runs(
    j: usize,
    rows: impl Iterator<Item = usize>,
    runs: &mut Vec<(usize, usize, usize)>,
) {
    let mut open: Option<(usize, usize)> = None;
    for i in rows {
        open = match open {
            Some((a, b)) if i <= b + 2 => Some((a, i + 1)),
            Some((a, b)) => {
                runs.push((j, a, b));
                Some((i, i + 1))
            }
            None => Some((i, i + 1)),
        };
    }
    if let Some((a, b)) = open {
        runs.push((j, a, b));
    }
}

/// The blade blocks together as one banded block-diagonal matrix, stored by diagonals:
/// the products then run over long contiguous slices.
#[derive(Debug, Clone)]
pub(super) struct Band {
    /// Half bandwidth b.
    pub b: usize,
    /// Number of blade coordinates (the region after the rotor's).
    len: usize,
    /// Diagonals d = −b..=b of M, C, K: entry (i, i + d) of the region at (d + b)·len + i
    /// (zero across blade boundaries).
    diag: [Vec<f64>; 3],
}

impl Band {
    /// The band form of `blades` (contiguous from `nr`), if its work (2b + 1)·len is at most
    /// twice the nonzero runs' (the band loops vectorise, the short runs do not).
    pub fn of(blades: &[Blade], nr: usize) -> Option<Band> {
        let mut next = nr;
        let (mut b, mut work) = (0usize, 0usize);
        for bl in blades {
            if bl.off != next {
                return None;
            }
            next += bl.m;
            for &(j, lo, hi) in &bl.runs {
                work += hi - lo;
                b = b.max(j.saturating_sub(lo)).max((hi - 1).saturating_sub(j));
            }
        }
        let len = next - nr;
        if len == 0 || (2 * b + 1) * len > 2 * work {
            return None;
        }
        let mut diag = [(); 3].map(|_| vec![0.0; (2 * b + 1) * len]);
        for bl in blades {
            for &(j, lo, hi) in &bl.runs {
                for i in lo..hi {
                    // Entry (i, j) of the block: diagonal d = j − i, region row off − nr + i.
                    let k = (j + b - i) * len + bl.off - nr + i;
                    for (dst, src) in diag.iter_mut().zip(&bl.mck) {
                        dst[k] = src[i + j * bl.m];
                    }
                }
            }
        }
        Some(Band { b, len, diag })
    }

    /// r += M a + C v + K q over the region (all slices of length `len`).
    pub fn apply(&self, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) {
        let len = self.len;
        for k in 0..2 * self.b + 1 {
            // Diagonal d = k − b: rows i0..i1 read columns i0 + d…
            let (i0, j0) = if k < self.b {
                (self.b - k, 0)
            } else {
                (0, k - self.b)
            };
            let w = len - i0.max(j0);
            let base = k * len + i0;
            let (dm, dc, dk) = (
                &self.diag[0][base..base + w],
                &self.diag[1][base..base + w],
                &self.diag[2][base..base + w],
            );
            let (aa, vv, qq) = (&a[j0..j0 + w], &v[j0..j0 + w], &q[j0..j0 + w]);
            let rr = &mut r[i0..i0 + w];
            for i in 0..w {
                rr[i] += dm[i] * aa[i] + dc[i] * vv[i] + dk[i] * qq[i];
            }
        }
    }
}
