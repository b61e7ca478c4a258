//! Banded matrices of the uncoupled DOF blocks of a system, kept for a whole speed sweep:
//! only the bearing entries are restamped at each speed (the stamping helpers here serve
//! `reduced_cache` too). Nothing here is n×n.

use faer::Mat;

use crate::assembly::RotorSystem;
use crate::linalg::band::BandMatrix;
use crate::linalg::reduced::BandSystem;

/// Groups of DOFs that no nonzero of M, C, G, K (bearings at any of `speeds` included)
/// couples to each other, each sorted; found from the bands in O(n · bandwidth).
pub(crate) fn band_blocks(sys: &RotorSystem, speeds: &[f64]) -> Vec<Vec<usize>> {
    let n = sys.n();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    let join = |p: &mut Vec<usize>, i: usize, j: usize| {
        let (ri, rj) = (root(p, i), root(p, j));
        if ri != rj {
            p[ri.max(rj)] = ri.min(rj);
        }
    };
    for a in [&sys.m0, &sys.c0, &sys.g, &sys.k0] {
        let b = a.band();
        for j in 0..n {
            let i0 = j.saturating_sub(b.ku);
            let i1 = (j + b.kl).min(n - 1);
            for i in i0..=i1 {
                if i != j && b.get(i, j) != 0.0 {
                    join(&mut parent, i, j);
                }
            }
        }
    }
    for &w in speeds {
        sys.for_each_bearing_entry(w, |_, i, j, v| {
            if i != j && v != 0.0 {
                join(&mut parent, i, j);
            }
        });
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

/// Global index → position in the block `idx` (usize::MAX outside).
pub(crate) fn block_positions(n: usize, idx: &[usize]) -> Vec<usize> {
    let mut local = vec![usize::MAX; n];
    for (l, &g) in idx.iter().enumerate() {
        local[g] = l;
    }
    local
}

/// Calls `f(kind, i, j, v)` for the bearing entries at `speed` that fall in the block of
/// positions `local`, in block positions (kind 0 = stiffness, 1 = damping, 2 = mass).
pub(crate) fn block_bearing_entries(
    sys: &RotorSystem,
    local: &[usize],
    speed: f64,
    mut f: impl FnMut(usize, usize, usize, f64),
) {
    sys.for_each_bearing_entry(speed, |kind, i, j, v| {
        let (i, j) = (local[i], local[j]);
        if i != usize::MAX && j != usize::MAX {
            f(kind, i, j, v);
        }
    });
}

/// Widens the half-bandwidths `(kl, ku)` of a block to hold its bearing entries at every
/// speed of `speeds`; `each(i, j)` sees every such entry's block position.
pub(crate) fn widen_for_bearings(
    sys: &RotorSystem,
    local: &[usize],
    speeds: &[f64],
    (kl, ku): (&mut usize, &mut usize),
    mut each: impl FnMut(usize, usize),
) {
    for &w in speeds {
        block_bearing_entries(sys, local, w, |_, i, j, _| {
            *kl = (*kl).max(i.saturating_sub(j));
            *ku = (*ku).max(j.saturating_sub(i));
            each(i, j);
        });
    }
}

/// Adds the block's bearing entries at `speed` into the bands `[k, c, m]`; false when an
/// entry falls outside its band or `also(kind, i, j, v)` refuses it (the entry is then not
/// added).
pub(crate) fn stamp_bearings(
    sys: &RotorSystem,
    local: &[usize],
    speed: f64,
    [k, c, m]: [&mut BandMatrix<f64>; 3],
    mut also: impl FnMut(usize, usize, usize, f64) -> bool,
) -> bool {
    let mut inside = true;
    block_bearing_entries(sys, local, speed, |kind, i, j, v| {
        let band = match kind {
            0 => &mut *k,
            1 => &mut *c,
            _ => &mut *m,
        };
        if band.in_band(i, j) && also(kind, i, j, v) {
            band.add(i, j, v);
        } else {
            inside = false;
        }
    });
    inside
}

/// The speed-independent band matrices of one block and where bearings stamp into it.
pub(crate) struct BlockBands {
    /// Global DOF indices of the block, sorted.
    pub idx: Vec<usize>,
    /// Global index → position in the block (usize::MAX outside).
    local: Vec<usize>,
    /// M, C, G, K and K₂ (stiffness per Ω², flexible disks) without bearings, on a band that
    /// also holds the bearing entries.
    parts: [BandMatrix<f64>; 5],
}

impl BlockBands {
    /// The block `idx` of `sys`, its band wide enough for the bearing entries at `speeds`.
    pub fn new(sys: &RotorSystem, idx: Vec<usize>, speeds: &[f64]) -> BlockBands {
        let local = block_positions(sys.n(), &idx);
        let globals = [&sys.m0, &sys.c0, &sys.g, &sys.k0, &sys.k2].map(|a| a.band());
        let (mut kl, mut ku) = (0, 0);
        let visit = |f: &mut dyn FnMut(usize, usize, usize, f64)| {
            for (p, b) in globals.iter().enumerate() {
                for (lj, &gj) in idx.iter().enumerate() {
                    let i0 = gj.saturating_sub(b.ku);
                    let i1 = (gj + b.kl).min(b.n - 1);
                    for gi in i0..=i1 {
                        let li = local[gi];
                        let v = b.get(gi, gj);
                        if li != usize::MAX && v != 0.0 {
                            f(p, li, lj, v);
                        }
                    }
                }
            }
        };
        visit(&mut |_, i, j, _| {
            kl = kl.max(i.saturating_sub(j));
            ku = ku.max(j.saturating_sub(i));
        });
        widen_for_bearings(sys, &local, speeds, (&mut kl, &mut ku), |_, _| {});
        let nb = idx.len();
        let mut parts = std::array::from_fn(|_| BandMatrix::zeros(nb, kl, ku));
        visit(&mut |p, i, j, v| parts[p].add(i, j, v));
        BlockBands { idx, local, parts }
    }

    /// Number of DOFs of the block.
    pub fn len(&self) -> usize {
        self.idx.len()
    }

    /// M, D = C + ΩG and K of the block at `speed`, banded; `None` when a bearing entry
    /// falls outside the band (a speed whose bearing pattern was not seen by `new`).
    pub fn at(&self, sys: &RotorSystem, speed: f64) -> Option<BandSystem> {
        let [m0, c0, g, k0, k2] = &self.parts;
        let (mut m, mut d, mut k) = (m0.clone(), c0.clone(), k0.clone());
        d.add_scaled(speed, g);
        k.add_scaled(speed * speed, k2);
        let inside = stamp_bearings(
            sys,
            &self.local,
            speed,
            [&mut k, &mut d, &mut m],
            |_, _, _, _| true,
        );
        inside.then(|| BandSystem::new(m, d, k))
    }

    /// Dense M, D, K of the block at `speed` (for small blocks).
    pub fn dense_at(&self, sys: &RotorSystem, speed: f64) -> [Mat<f64>; 3] {
        let nb = self.len();
        let [m0, c0, g, k0, k2] = &self.parts;
        let mut m = m0.to_dense();
        let mut d = Mat::from_fn(nb, nb, |i, j| c0.get(i, j) + speed * g.get(i, j));
        let s2 = speed * speed;
        let mut k = Mat::from_fn(nb, nb, |i, j| k0.get(i, j) + s2 * k2.get(i, j));
        block_bearing_entries(sys, &self.local, speed, |kind, i, j, v| match kind {
            0 => k[(i, j)] += v,
            1 => d[(i, j)] += v,
            _ => m[(i, j)] += v,
        });
        [m, d, k]
    }

    /// True when nothing in the block depends on speed between `lo` and `hi`: no gyroscopic
    /// or spin-stiffness entries, and the same bearing entries at both ends.
    pub fn is_constant(&self, sys: &RotorSystem, lo: f64, hi: f64) -> bool {
        if [2, 4]
            .iter()
            .any(|&p| self.parts[p].data.iter().any(|v| *v != 0.0))
        {
            return false;
        }
        let entries = |w: f64| {
            let mut e = Vec::new();
            block_bearing_entries(sys, &self.local, w, |kind, i, j, v| e.push((kind, i, j, v)));
            e
        };
        entries(lo) == entries(hi)
    }
}
