//! Local degrees of freedom of a node, as models and loads name them.

use serde::Serialize;

/// A local degree of freedom of a node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Dof {
    /// Lateral displacement x.
    X = 0,
    /// Lateral displacement y.
    Y = 1,
    /// Axial displacement z.
    Z = 2,
    /// Bending rotation about x.
    Rx = 3,
    /// Bending rotation about y.
    Ry = 4,
    /// Torsional rotation about the spin axis z.
    Rz = 5,
}

/// The group a DOF belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DofGroup {
    /// x, y, rx, ry.
    Lateral,
    /// rz.
    Torsion,
    /// z.
    Axial,
    /// A flexible disk's own (ring-element) DOFs.
    Disk,
}

impl Dof {
    /// All six in local order.
    pub const ALL: [Dof; 6] = [Dof::X, Dof::Y, Dof::Z, Dof::Rx, Dof::Ry, Dof::Rz];

    /// The group of this DOF.
    pub fn group(self) -> DofGroup {
        match self {
            Dof::X | Dof::Y | Dof::Rx | Dof::Ry => DofGroup::Lateral,
            Dof::Rz => DofGroup::Torsion,
            Dof::Z => DofGroup::Axial,
        }
    }

    /// Short name as printed in tables.
    pub fn name(self) -> &'static str {
        ["x", "y", "z", "rx", "ry", "rz"][self as usize]
    }
}
