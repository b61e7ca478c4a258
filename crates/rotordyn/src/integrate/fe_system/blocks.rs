//! Band factorisations split over the uncoupled groups of coordinates.
//!
//! The coordinates of an FE rotor fall into groups that no matrix entry couples unless an
//! element does: lateral (x, y, rx, ry), torsion (rz) and axial (z). In the node-by-node
//! numbering the three groups interleave, so the Newton and mass matrices have half-bandwidth
//! ~10; each group on its own, in the same node-by-node order, has ~7 (lateral) and 1
//! (torsion, axial). [`Split`] finds the groups as the connected components of the union of
//! the sparsity patterns of every matrix and element that enters the system (from the
//! assembled structure, not from the DOF kinds), and [`BlockLu`] factors and solves each
//! group as its own band, gathering and scattering the right-hand side through the
//! permutation; the public numbering of the system is unchanged. With one component it is
//! the plain band factorisation in the public ordering.

use super::newton_lu::NewtonLu;
use crate::error::Result;
use crate::linalg::band::BandMatrix;

/// The uncoupled groups of coordinates and each group's band.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Split {
    /// Coordinates of each group, increasing.
    groups: Vec<Vec<usize>>,
    /// Lower and upper half-bandwidth of each group in its own numbering.
    bands: Vec<(usize, usize)>,
}

/// Representative of `i` in the union–find forest `p` (with path halving).
fn root(p: &mut [usize], mut i: usize) -> usize {
    while p[i] != i {
        p[i] = p[p[i]];
        i = p[i];
    }
    i
}

/// The couplings of a system: the nonzero entries of `mats` (n × n) and every pair within
/// each of `cliques` (the coordinates of a bearing or nonlinear element).
pub(crate) fn couplings<'a>(
    mats: &[&faer::Mat<f64>],
    cliques: impl Iterator<Item = &'a [usize]>,
) -> Vec<(usize, usize)> {
    let mut pairs = Vec::new();
    if let Some(a0) = mats.first() {
        let n = a0.nrows();
        for j in 0..n {
            for i in 0..n {
                if mats.iter().any(|a| a[(i, j)] != 0.0) {
                    pairs.push((i, j));
                }
            }
        }
    }
    for c in cliques {
        for &i in c {
            for &j in c {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

impl Split {
    /// The connected components of the coordinates `0..n` under the couplings `pairs`
    /// (entries (i, j) that may be nonzero in any matrix); `None` when there is only one.
    pub(crate) fn find(n: usize, pairs: &[(usize, usize)]) -> Option<Split> {
        let mut p: Vec<usize> = (0..n).collect();
        for &(i, j) in pairs {
            let (a, b) = (root(&mut p, i), root(&mut p, j));
            if a != b {
                p[a.max(b)] = a.min(b);
            }
        }
        // Group index of each component in the order of its first coordinate.
        let mut group_of = vec![usize::MAX; n];
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut local = vec![0usize; n];
        for (i, li) in local.iter_mut().enumerate() {
            let r = root(&mut p, i);
            if group_of[r] == usize::MAX {
                group_of[r] = groups.len();
                groups.push(Vec::new());
            }
            let g = group_of[r];
            *li = groups[g].len();
            groups[g].push(i);
        }
        if groups.len() <= 1 {
            return None;
        }
        let mut bands = vec![(0, 0); groups.len()];
        for &(i, j) in pairs {
            let g = group_of[root(&mut p, i)];
            let (li, lj) = (local[i], local[j]);
            let b = &mut bands[g];
            if li > lj {
                b.0 = b.0.max(li - lj);
            } else {
                b.1 = b.1.max(lj - li);
            }
        }
        Some(Split { groups, bands })
    }

    /// Largest lower and upper half-bandwidths over the groups.
    pub(crate) fn bandwidths(&self) -> (usize, usize) {
        self.bands
            .iter()
            .fold((0, 0), |(l, u), &(a, b)| (l.max(a), u.max(b)))
    }

    /// Number of groups.
    pub(crate) fn len(&self) -> usize {
        self.groups.len()
    }
}

/// One group: its coordinates, its band (in its own numbering) and factors.
#[derive(Debug, Clone)]
struct Part {
    idx: Vec<usize>,
    band: BandMatrix<f64>,
    lu: NewtonLu,
    x: Vec<f64>,
}

/// A band factorisation in the public ordering, or split over the groups of a [`Split`].
#[derive(Debug, Clone)]
pub(crate) struct BlockLu {
    n: usize,
    /// Empty: one band in the public ordering (`whole`).
    parts: Vec<Part>,
    whole: NewtonLu,
}

impl BlockLu {
    /// Nothing factored yet; split over `split`'s groups when given.
    pub(crate) fn new(split: Option<&Split>) -> BlockLu {
        let parts = split
            .map(|s| {
                s.groups
                    .iter()
                    .zip(&s.bands)
                    .map(|(g, &(kl, ku))| Part {
                        idx: g.clone(),
                        band: BandMatrix::zeros(g.len(), kl, ku),
                        lu: NewtonLu::empty(),
                        x: vec![0.0; g.len()],
                    })
                    .collect()
            })
            .unwrap_or_default();
        BlockLu {
            n: 0,
            parts,
            whole: NewtonLu::empty(),
        }
    }

    /// Order of the factored matrix (0 before the first factorisation).
    pub(crate) fn n(&self) -> usize {
        self.n
    }

    /// True when the factorisation is split over groups.
    pub(crate) fn is_split(&self) -> bool {
        !self.parts.is_empty()
    }

    /// True when every factor is the unpivoted one (see [`NewtonLu`]).
    #[cfg(test)]
    pub(crate) fn is_plain(&self) -> bool {
        if self.parts.is_empty() {
            self.whole.is_plain()
        } else {
            self.parts.iter().all(|p| p.lu.is_plain())
        }
    }

    /// Factors `s` (public ordering; its entries between different groups must be zero).
    pub(crate) fn factor(&mut self, s: &BandMatrix<f64>) -> Result<()> {
        self.n = 0;
        if self.parts.is_empty() {
            self.whole.factor(s)?;
        } else {
            for p in &mut self.parts {
                let (m, kl, ku) = (p.idx.len(), p.band.kl, p.band.ku);
                let ld = p.band.ld();
                for c in 0..m {
                    let gc = p.idx[c];
                    for r in c.saturating_sub(ku)..(c + kl + 1).min(m) {
                        p.band.data[c * ld + ku + r - c] = s.get(p.idx[r], gc);
                    }
                }
                p.lu.factor(&p.band)?;
            }
        }
        self.n = s.n;
        Ok(())
    }

    /// Solves S x = b in place (`x` holds b on entry) with the last factorisation.
    pub(crate) fn solve_in_place(&mut self, x: &mut [f64]) {
        assert_eq!(x.len(), self.n, "right-hand side has the wrong length");
        if self.parts.is_empty() {
            self.whole.solve_in_place(x);
            return;
        }
        for p in &mut self.parts {
            for (w, &i) in p.x.iter_mut().zip(&p.idx) {
                *w = x[i];
            }
        }
        for p in &mut self.parts {
            // A group with no load has no response (e.g. torsion and axial under lateral
            // forces only).
            if p.x.iter().any(|&v| v != 0.0) {
                p.lu.solve_in_place(&mut p.x);
            }
        }
        for p in &self.parts {
            for (w, &i) in p.x.iter().zip(&p.idx) {
                x[i] = *w;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_and_their_bands_are_found_from_the_pattern() {
        // Two interleaved chains 0–2–4 and 1–3 plus the isolated 5: three groups whose own
        // numberings are tridiagonal although the interleaved band has half-width 2.
        let pairs = [(0, 2), (2, 4), (3, 1), (0, 0), (5, 5)];
        let s = Split::find(6, &pairs).unwrap();
        assert_eq!(s.groups, vec![vec![0, 2, 4], vec![1, 3], vec![5]]);
        assert_eq!(s.bands, vec![(0, 1), (1, 0), (0, 0)]);
        // The same with the symmetric pattern of the matrix below.
        let sym: Vec<_> = pairs.iter().flat_map(|&(i, j)| [(i, j), (j, i)]).collect();
        let s = Split::find(6, &sym).unwrap();
        assert_eq!(s.bands, vec![(1, 1), (1, 1), (0, 0)]);
        assert!(Split::find(3, &[(0, 1), (2, 1)]).is_none());
        // A block-diagonal matrix in the interleaved order: split and whole solves agree.
        let n = 6;
        let mut a = BandMatrix::zeros(n, 2, 2);
        for &(i, j) in &[(0, 2), (2, 4), (1, 3)] {
            a.add(i, j, 0.3 + i as f64 * 0.1);
            a.add(j, i, -0.2);
        }
        for i in 0..n {
            a.add(i, i, 3.0 + i as f64);
        }
        let (mut split, mut whole) = (BlockLu::new(Some(&s)), BlockLu::new(None));
        split.factor(&a).unwrap();
        whole.factor(&a).unwrap();
        assert!(split.is_split() && !whole.is_split());
        let b: Vec<f64> = (0..n).map(|i| (i as f64).cos()).collect();
        let (mut x1, mut x2) = (b.clone(), b.clone());
        split.solve_in_place(&mut x1);
        whole.solve_in_place(&mut x2);
        let mut r = vec![0.0; n];
        a.mul_vec(&x1, &mut r);
        for i in 0..n {
            // Residual and difference of two backward-stable solves of a well-conditioned
            // 6 × 6 system: a few unit round-offs.
            assert!((r[i] - b[i]).abs() < 1e-14, "{i}: {} vs {}", r[i], b[i]);
            assert!((x1[i] - x2[i]).abs() < 1e-14, "{i}");
        }
    }
}
