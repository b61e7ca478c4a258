//! Map from (node, local DOF) to global equation index.

use serde::Serialize;

use crate::model::Model;

pub use crate::model::dof::{Dof, DofGroup};

/// Global numbering of the model's degrees of freedom, node by node (banded order).
#[derive(Debug, Clone, Serialize)]
pub struct DofMap {
    index: Vec<[Option<usize>; 6]>,
    /// Node ids in equation order.
    order: Vec<usize>,
    n: usize,
    n_shaft_nodes: usize,
    /// Axial position of shaft nodes, m.
    pub node_z: Vec<f64>,
    /// DOF ranges of the flexible disks' harmonics (after their shaft node's DOFs).
    pub flexible: Vec<FlexibleRange>,
    /// Tag of each flexible disk (indexed like `Model::flexible_disks`).
    pub flexible_tags: Vec<String>,
}

/// The global DOFs of one harmonic of one flexible disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct FlexibleRange {
    /// Index into `Model::flexible_disks`.
    pub disk: usize,
    /// Harmonic (number of nodal diameters).
    pub n: usize,
    /// First global index.
    pub start: usize,
    /// Number of DOFs.
    pub len: usize,
}

impl DofMap {
    /// Numbers the DOFs of a (validated) model; support nodes follow the shaft node they connect to.
    pub fn new(model: &Model) -> DofMap {
        let ns = model.n_shaft_nodes();
        // A Jeffcott rotor's node moves in x and y only, like a support node.
        let jeffcott = model.is_jeffcott();
        let supports = model.support_nodes();
        let max_node = supports.iter().copied().max().map_or(ns, |m| m + 1).max(ns);
        // Anchor each support node to the lowest shaft node reachable through bearings.
        let mut anchor: Vec<usize> = (0..max_node).collect();
        for _ in 0..supports.len() + 1 {
            for b in &model.bearings {
                if let Some(l) = b.link {
                    let (a, c) = (anchor[b.node], anchor[l]);
                    let m = a.min(c);
                    anchor[b.node] = m;
                    anchor[l] = m;
                }
            }
        }
        let mut order: Vec<usize> = (0..ns).chain(supports.iter().copied()).collect();
        order.sort_by_key(|&n| (anchor[n].min(ns.saturating_sub(1)), n >= ns, n));
        let mut index = vec![[None; 6]; max_node];
        let mut n = 0;
        let mut flexible = Vec::new();
        for &node in &order {
            for d in Dof::ALL {
                let on = if node < ns && !jeffcott {
                    match d.group() {
                        DofGroup::Lateral => model.dofs.lateral,
                        DofGroup::Torsion => model.dofs.torsion,
                        DofGroup::Axial => model.dofs.axial,
                        DofGroup::Disk => false,
                    }
                } else {
                    matches!(d, Dof::X | Dof::Y)
                };
                if on {
                    index[node][d as usize] = Some(n);
                    n += 1;
                }
            }
            for (disk, fd) in model.flexible_disks.iter().enumerate() {
                if fd.node != node || node >= ns {
                    continue;
                }
                for &h in &fd.nodal_diameters {
                    let len = fd.harmonic_dofs(h);
                    flexible.push(FlexibleRange {
                        disk,
                        n: h,
                        start: n,
                        len,
                    });
                    n += len;
                }
            }
        }
        DofMap {
            index,
            order,
            n,
            n_shaft_nodes: ns,
            node_z: model.node_positions(),
            flexible,
            flexible_tags: model.flexible_disks.iter().map(|d| d.tag.clone()).collect(),
        }
    }

    /// Number of global DOFs.
    pub fn len(&self) -> usize {
        self.n
    }

    /// True when there are no DOFs.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Number of shaft nodes.
    pub fn n_shaft_nodes(&self) -> usize {
        self.n_shaft_nodes
    }

    /// Number of node slots (shaft and support node ids).
    pub fn n_nodes(&self) -> usize {
        self.index.len()
    }

    /// Global index of a node's DOF, if kept.
    pub fn get(&self, node: usize, dof: Dof) -> Option<usize> {
        self.index.get(node).and_then(|d| d[dof as usize])
    }

    /// Node and local DOF of a global index.
    pub fn describe(&self, global: usize) -> Option<(usize, Dof)> {
        for &node in &self.order {
            for d in Dof::ALL {
                if self.index[node][d as usize] == Some(global) {
                    return Some((node, d));
                }
            }
        }
        None
    }

    /// The flexible-disk harmonic with the largest Σ `energy(i)` over its DOFs i, if any has
    /// a positive one.
    pub fn dominant_flexible(&self, energy: impl Fn(usize) -> f64) -> Option<&FlexibleRange> {
        self.flexible
            .iter()
            .map(|r| (r, (r.start..r.start + r.len).map(&energy).sum::<f64>()))
            .filter(|(_, e)| *e > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(r, _)| r)
    }

    /// The flexible-disk harmonic a global DOF belongs to, if any.
    pub fn flexible_of(&self, global: usize) -> Option<&FlexibleRange> {
        self.flexible
            .iter()
            .find(|r| (r.start..r.start + r.len).contains(&global))
    }

    /// Group of every global DOF, in equation order.
    pub fn groups(&self) -> Vec<DofGroup> {
        let mut g = vec![DofGroup::Lateral; self.n];
        for r in &self.flexible {
            g[r.start..r.start + r.len].fill(DofGroup::Disk);
        }
        for node in &self.order {
            for d in Dof::ALL {
                if let Some(i) = self.index[*node][d as usize] {
                    g[i] = d.group();
                }
            }
        }
        g
    }

    /// Global indices of the DOFs of one group, in equation order.
    pub fn group_indices(&self, group: DofGroup) -> Vec<usize> {
        self.groups()
            .iter()
            .enumerate()
            .filter(|(_, g)| **g == group)
            .map(|(i, _)| i)
            .collect()
    }

    /// Global indices of a two-node element's 12 local DOFs (None where dropped).
    pub fn element(&self, left: usize, right: usize) -> [Option<usize>; 12] {
        let mut out = [None; 12];
        out[..6].copy_from_slice(&self.index[left]);
        out[6..].copy_from_slice(&self.index[right]);
        out
    }

    /// Global indices of one node's 6 local DOFs.
    pub fn node(&self, node: usize) -> [Option<usize>; 6] {
        self.index[node]
    }
}
