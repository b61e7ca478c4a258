//! Banded matrices of one DOF block and their projections on a reduced basis (the
//! reduced-basis path of speed sweeps over moderate blocks), kept for a
//! whole speed sweep: only the bearing entries are restamped at each speed.

use faer::Mat;

use super::band_cache::{block_positions, stamp_bearings, widen_for_bearings};
use crate::assembly::RotorSystem;
use crate::linalg::band::{bandwidths, BandMatrix};
use crate::linalg::eig::submatrix;
use crate::linalg::reduced::{project, BandSystem, ReducedBasis};

/// The speed-independent part of a block, banded and projected.
pub(crate) struct BandCache {
    /// Global index → position in the block (usize::MAX outside).
    local: Vec<usize>,
    /// M, C, G, K without bearings.
    parts: [BandMatrix<f64>; 4],
    /// Their projections Φᵀ A Φ.
    projected: [Mat<f64>; 4],
    /// Block position → row of `phi_rows` for the DOFs bearings touch (usize::MAX otherwise).
    bearing_row: Vec<usize>,
    /// The basis rows of those DOFs, row-major (r × nb).
    phi_rows: Vec<f64>,
}

/// A block's banded problem at one speed, with its projections [M, D, K].
pub(crate) struct BlockProblem {
    /// λ²M + λD + K, banded.
    pub system: BandSystem,
    /// Φᵀ M Φ, Φᵀ D Φ, Φᵀ K Φ.
    pub projected: [Mat<f64>; 3],
}

impl BandCache {
    /// Caches the block `idx` of `sys`; `None` when some bearing entry at `speeds` falls
    /// outside the band of the structure or the rotor has Ω²-dependent stiffness (the
    /// caller then uses dense blocks).
    pub fn new(
        sys: &RotorSystem,
        idx: &[usize],
        basis: &ReducedBasis,
        speeds: &[f64],
    ) -> Option<BandCache> {
        if sys.has_spin_stiffness() {
            // Ω²-dependent (flexible-disk) stiffness is not in this cache: dense blocks.
            return None;
        }
        let local = block_positions(sys.n(), idx);
        let dense = [&sys.m0, &sys.c0, &sys.g, &sys.k0].map(|a| submatrix(a, idx));
        let (mut kl, mut ku) = (0, 0);
        for a in &dense {
            let (l, u) = bandwidths(a);
            kl = kl.max(l);
            ku = ku.max(u);
        }
        let mut bearing_row = vec![usize::MAX; idx.len()];
        let mut rows = Vec::new();
        widen_for_bearings(sys, &local, speeds, (&mut kl, &mut ku), |i, j| {
            for r in [i, j] {
                if bearing_row[r] == usize::MAX {
                    bearing_row[r] = rows.len();
                    rows.push(r);
                }
            }
        });
        let parts = dense
            .each_ref()
            .map(|a| BandMatrix::from_dense_with(a, kl, ku).expect("band from its own widths"));
        let phi = basis.vectors();
        let projected = parts.each_ref().map(|a| project(a, phi));
        let nb = phi.ncols();
        let mut phi_rows = Vec::with_capacity(rows.len() * nb);
        for &r in &rows {
            phi_rows.extend((0..nb).map(|a| phi[(r, a)]));
        }
        Some(BandCache {
            local,
            parts,
            projected,
            bearing_row,
            phi_rows,
        })
    }

    /// The block's problem at `speed` with basis `phi`; `None` if a bearing entry leaves
    /// the cached band (a speed outside those given to [`BandCache::new`]).
    pub fn at(&self, sys: &RotorSystem, speed: f64, phi: &Mat<f64>) -> Option<BlockProblem> {
        let [m0, c0, g, k0] = &self.parts;
        let (mut m, mut c, mut k) = (m0.clone(), c0.clone(), k0.clone());
        let [pm0, pc0, pg, pk0] = &self.projected;
        let (mut pm, mut pc, mut pk) = (pm0.clone(), pc0.clone(), pk0.clone());
        let nb = phi.ncols();
        let r = self.phi_rows.len() / nb.max(1);
        // Bearing entries per kind on the bearing rows: B (r × r), then Φ_Rᵀ B Φ_R.
        let mut b = [vec![0.0; r * r], vec![0.0; r * r], vec![0.0; r * r]];
        let inside = stamp_bearings(
            sys,
            &self.local,
            speed,
            [&mut k, &mut c, &mut m],
            |kind, i, j, v| {
                let (ri, rj) = (self.bearing_row[i], self.bearing_row[j]);
                if ri == usize::MAX || rj == usize::MAX {
                    return false;
                }
                b[kind.min(2)][ri * r + rj] += v;
                true
            },
        );
        let pr = &self.phi_rows;
        let mut t = vec![0.0; nb];
        for (kind, proj) in [(0, &mut pk), (1, &mut pc), (2, &mut pm)] {
            for ri in 0..r {
                // t = Σ_j B[ri, j] φ_j
                t.fill(0.0);
                let mut any = false;
                for rj in 0..r {
                    let v = b[kind][ri * r + rj];
                    if v != 0.0 {
                        any = true;
                        for (ta, pa) in t.iter_mut().zip(&pr[rj * nb..(rj + 1) * nb]) {
                            *ta += v * pa;
                        }
                    }
                }
                if !any {
                    continue;
                }
                let phi_i = &pr[ri * nb..(ri + 1) * nb];
                for (bcol, &tb) in t.iter().enumerate() {
                    if tb == 0.0 {
                        continue;
                    }
                    let col = proj.col_as_slice_mut(bcol);
                    for (pa, &fa) in col.iter_mut().zip(phi_i) {
                        *pa += fa * tb;
                    }
                }
            }
        }
        if !inside {
            return None;
        }
        for (ci, gi) in c.data.iter_mut().zip(&g.data) {
            *ci += speed * gi;
        }
        let pd = Mat::from_fn(nb, nb, |a, b| pc[(a, b)] + speed * pg[(a, b)]);
        Some(BlockProblem {
            system: BandSystem::new(m, c, k),
            projected: [pm, pd, pk],
        })
    }
}
