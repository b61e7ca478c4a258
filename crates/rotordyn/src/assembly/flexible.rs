//! Flexible disks as linear elements: each kept harmonic's fixed-frame ring-element
//! matrices, with the bore node's fields expressed by the rigid motion of the shaft node
//! (n = 0: axial z and torsion rz; n = 1: x, y, rx, ry; n ≥ 2: clamped).

use super::dofs::DofMap;
use super::element::{LinearElement, Part, Sink};
use crate::elements::flexible_disk::{block_matrices, fixed_frame, rigid_field, Prestress};
use crate::model::flexible_disk::FlexibleDisk;

/// One flexible disk of a model with its index (its harmonics' DOF ranges carry it).
#[derive(Debug, Clone)]
pub struct FlexibleDiskElement {
    /// Index into `Model::flexible_disks`.
    pub index: usize,
    /// The disk.
    pub disk: FlexibleDisk,
}

impl LinearElement for FlexibleDiskElement {
    /// A harmonic couples its DOFs to the shaft node's rigid motion.
    fn bandwidth(&self, dofs: &DofMap) -> usize {
        let node = dofs.node(self.disk.node);
        let lo = node.iter().flatten().copied().min();
        dofs.flexible
            .iter()
            .filter(|r| r.disk == self.index)
            .map(|r| r.start + r.len - 1 - lo.unwrap_or(r.start).min(r.start))
            .max()
            .unwrap_or(0)
    }

    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        let fd = &self.disk;
        let pre = Prestress::centrifugal(&fd.geometry);
        let node = dofs.node(fd.node);
        for range in dofs.flexible.iter().filter(|r| r.disk == self.index) {
            let n = range.n;
            let fields = FlexibleDisk::fields(n);
            let blk = block_matrices(&fd.geometry, fields, &pre);
            let f = fixed_frame(&blk);
            let (per, bl) = (fields.per_node(), f.block_len);
            // Local DOF → (global index, coefficient) list.
            let mut map: Vec<Vec<(usize, f64)>> = vec![Vec::new(); f.len()];
            let mut next = range.start;
            for (l, entry) in map.iter_mut().enumerate() {
                let (block, local) = (l / bl, l % bl);
                let (radial, field) = (local / per, local % per);
                if radial == 0 {
                    let c = rigid_field(n, block, field, blk.nodes[0]);
                    for (d, &cd) in c.iter().enumerate() {
                        if let (true, Some(gi)) = (cd != 0.0, node[d]) {
                            entry.push((gi, cd));
                        }
                    }
                } else {
                    entry.push((next, 1.0));
                    next += 1;
                }
            }
            debug_assert_eq!(next, range.start + range.len);
            for a in 0..f.len() {
                for b in 0..f.len() {
                    let v = [f.m[(a, b)], f.g[(a, b)], f.k0[(a, b)], f.k2[(a, b)]];
                    if v.iter().all(|x| *x == 0.0) {
                        continue;
                    }
                    for &(i, ci) in &map[a] {
                        for &(j, cj) in &map[b] {
                            let c = ci * cj;
                            for (p, vp) in [Part::M, Part::G, Part::K, Part::K2].into_iter().zip(v)
                            {
                                out(p, i, j, c * vp);
                            }
                        }
                    }
                }
            }
        }
    }
}
