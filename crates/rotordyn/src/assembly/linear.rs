//! The model's linear elements behind [`LinearElement`]: shaft elements, rigid disks, point
//! masses, drives, bearings (seals, supports) and flexible disks, listed in assembly order.

use std::sync::Arc;

use super::dofs::{Dof, DofMap};
use super::element::{spread, LinearElement, Part, Sink};
use super::flexible::FlexibleDiskElement;
use crate::elements::bearing::{stamp, BearingCoefficients};
use crate::elements::disk::{disk_matrices, point_mass_matrix, Mat6};
use crate::elements::drive::drive_matrices;
use crate::elements::shaft::shaft_matrices;
use crate::error::{Error, Result};
use crate::model::{Bearing, Disk, Drive, Model, PointMass, ShaftElement};

/// The linear elements of a model in the order they are assembled (flexible disks, shaft
/// elements, disks, point masses, drives, bearings).
pub fn model_elements(model: &Model) -> Vec<Arc<dyn LinearElement>> {
    let mut v: Vec<Arc<dyn LinearElement>> = Vec::new();
    for (index, disk) in model.flexible_disks.iter().enumerate() {
        v.push(Arc::new(FlexibleDiskElement {
            index,
            disk: disk.clone(),
        }));
    }
    v.extend(model.shaft.iter().map(|e| Arc::new(e.clone()) as _));
    v.extend(model.disks.iter().map(|d| Arc::new(d.clone()) as _));
    v.extend(model.point_masses.iter().map(|p| Arc::new(p.clone()) as _));
    v.extend(model.drives.iter().map(|d| Arc::new(d.clone()) as _));
    v.extend(model.bearings.iter().map(|b| Arc::new(b.clone()) as _));
    v
}

/// Scatters the 6×6 node matrices `mats` (with their parts) onto `node`'s kept DOFs.
fn add_node(dofs: &DofMap, node: usize, mats: &[(Part, &Mat6)], out: &mut Sink) {
    let idx = dofs.node(node);
    for a in 0..6 {
        let Some(i) = idx[a] else { continue };
        for b in 0..6 {
            let Some(j) = idx[b] else { continue };
            for (p, mm) in mats {
                out(*p, i, j, mm[a][b]);
            }
        }
    }
}

impl LinearElement for ShaftElement {
    fn bandwidth(&self, dofs: &DofMap) -> usize {
        spread(dofs.element(self.node, self.node + 1).into_iter().flatten())
    }

    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        let em = shaft_matrices(self);
        let idx = dofs.element(self.node, self.node + 1);
        for a in 0..12 {
            let Some(i) = idx[a] else { continue };
            for b in 0..12 {
                let Some(j) = idx[b] else { continue };
                out(Part::M, i, j, em.m[a][b]);
                out(Part::K, i, j, em.k[a][b]);
                out(Part::G, i, j, em.g[a][b]);
                out(
                    Part::C,
                    i,
                    j,
                    self.alpha * em.m[a][b] + self.beta * em.k[a][b],
                );
            }
        }
    }
}

impl LinearElement for Disk {
    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        let (m, g) = disk_matrices(self);
        add_node(dofs, self.node, &[(Part::M, &m), (Part::G, &g)], out);
    }
}

impl LinearElement for PointMass {
    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        add_node(dofs, self.node, &[(Part::M, &point_mass_matrix(self))], out);
    }
}

impl LinearElement for Drive {
    fn check(&self, dofs: &DofMap) -> Result<()> {
        match dofs.get(self.node, Dof::Rz) {
            Some(_) => Ok(()),
            None => Err(Error::Argument(format!(
                "drive '{}' at node {} needs the torsion DOF rz, which the model switched off",
                self.tag, self.node
            ))),
        }
    }

    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        let (k, c) = drive_matrices(self);
        add_node(dofs, self.node, &[(Part::K, &k), (Part::C, &c)], out);
    }
}

fn lateral_pair(dofs: &DofMap, node: usize) -> Option<[usize; 2]> {
    Some([dofs.get(node, Dof::X)?, dofs.get(node, Dof::Y)?])
}

impl LinearElement for Bearing {
    fn check(&self, dofs: &DofMap) -> Result<()> {
        if lateral_pair(dofs, self.node).is_none() {
            return Err(Error::Argument(format!(
                "bearing '{}' at node {} needs lateral DOFs, which the model switched off",
                self.tag, self.node
            )));
        }
        match self.link {
            Some(l) if lateral_pair(dofs, l).is_none() => Err(Error::Argument(format!(
                "bearing '{}': link node {l} has no lateral DOFs",
                self.tag
            ))),
            _ => Ok(()),
        }
    }

    /// The axial coefficients (speed-independent, see validation) on z: to the link's z when
    /// it has one (a shaft node), else to ground (support nodes carry x, y only).
    fn add_constant(&self, dofs: &DofMap, out: &mut Sink) {
        let Some(i) = dofs.get(self.node, Dof::Z) else {
            return;
        };
        let j = self.link.and_then(|l| dofs.get(l, Dof::Z));
        for (c, part) in self.axial.iter().zip([Part::K, Part::C]) {
            let v = c.constant().unwrap_or(0.0);
            if v == 0.0 {
                continue;
            }
            out(part, i, i, v);
            if let Some(j) = j {
                out(part, j, j, v);
                out(part, i, j, -v);
                out(part, j, i, -v);
            }
        }
    }

    fn depends_on_speed(&self) -> bool {
        true
    }

    /// The lateral 2×2 stiffness, damping and added mass at `speed`.
    fn add_at_speed(&self, speed: f64, dofs: &DofMap, out: &mut Sink) {
        let Some(node) = lateral_pair(dofs, self.node) else {
            return;
        };
        let link = self.link.and_then(|l| lateral_pair(dofs, l));
        let bc = BearingCoefficients::of(self, speed);
        for (a, part) in [(&bc.k, Part::K), (&bc.c, Part::C), (&bc.m, Part::M)] {
            stamp(a, node, link, &mut |i, j, v| out(part, i, j, v));
        }
    }

    fn bearing(&self) -> Option<&Bearing> {
        Some(self)
    }
}
