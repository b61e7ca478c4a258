//! The linear part of a transient system (speed-independent matrices, bearings, DOF lookup)
//! and the angular-acceleration stiffness.

use faer::Mat;

use crate::assembly::{Dof, DofMap, RotorSystem};
use crate::error::{Error, Result};
use crate::model::Bearing;

fn lateral_of(dofs: &DofMap, node: usize, what: &str) -> Result<[usize; 2]> {
    match (dofs.get(node, Dof::X), dofs.get(node, Dof::Y)) {
        (Some(x), Some(y)) => Ok([x, y]),
        _ => Err(Error::Argument(format!(
            "transient: {what} at node {node}: the node has no lateral DOFs"
        ))),
    }
}

/// The angular-acceleration stiffness K_acc: the entries of G in rows of the y–z bending
/// plane (y, rx) and columns of the x–z plane (x, ry) (docs/theory/time-integration.md).
pub fn acceleration_stiffness(sys: &RotorSystem) -> Mat<f64> {
    let n = sys.n();
    // 1: x–z plane (x, ry), 2: y–z plane (y, rx), 0: other.
    let plane: Vec<u8> = (0..n)
        .map(|i| match sys.dofs.describe(i).map(|d| d.1) {
            Some(Dof::X) | Some(Dof::Ry) => 1,
            Some(Dof::Y) | Some(Dof::Rx) => 2,
            _ => 0,
        })
        .collect();
    Mat::from_fn(n, n, |i, j| {
        if plane[i] == 2 && plane[j] == 1 {
            sys.g[(i, j)]
        } else {
            0.0
        }
    })
}

/// The linear part of a system in its own coordinates: speed-independent matrices, bearing
/// stamps and the node/DOF lookup (the full FE rotor, or a reduced model of it).
#[derive(Debug, Clone)]
pub(crate) struct LinearParts {
    pub m0: Mat<f64>,
    pub c0: Mat<f64>,
    pub k0: Mat<f64>,
    pub g: Mat<f64>,
    pub kacc: Mat<f64>,
    /// Stiffness per Ω² (flexible disks), None when nothing depends on Ω².
    pub k2: Option<Mat<f64>>,
    /// Weight per unit gravity along x and along y (force vectors in these coordinates).
    pub weight: [Vec<f64>; 2],
    /// Bearings with their (node, link) x/y indices in these coordinates.
    pub bearings: Vec<(Bearing, [usize; 2], Option<[usize; 2]>)>,
    /// Coordinate of (node, DOF), if it is one of this system's coordinates.
    pub index: Vec<[Option<usize>; 6]>,
    /// Coordinate of each full-model DOF (identity for the full model).
    pub from_global: Vec<Option<usize>>,
    pub names: Vec<String>,
    /// The rigid spin's mass column M e_rz and whether a drive restrains torsion.
    pub spin: super::torque::SpinLoad,
}

impl LinearParts {
    /// The full finite-element rotor.
    pub(crate) fn of(sys: &RotorSystem) -> Result<LinearParts> {
        let n = sys.n();
        let dofs = &sys.dofs;
        let mut bearings = Vec::new();
        for b in sys.bearing_models() {
            let node = lateral_of(dofs, b.node, &format!("bearing '{}'", b.tag))?;
            let link = match b.link {
                Some(l) => Some(lateral_of(dofs, l, &format!("bearing '{}' link", b.tag))?),
                None => None,
            };
            bearings.push((b.clone(), node, link));
        }
        let mut weight = [vec![0.0; n], vec![0.0; n]];
        for (c, d) in [Dof::X, Dof::Y].into_iter().enumerate() {
            let mut acc = vec![0.0; n];
            for node in 0..dofs.n_nodes() {
                if let Some(i) = dofs.get(node, d) {
                    acc[i] = 1.0;
                }
            }
            for i in 0..n {
                weight[c][i] = (0..n).map(|j| sys.m0[(i, j)] * acc[j]).sum();
            }
        }
        Ok(LinearParts {
            m0: sys.m0.clone(),
            c0: sys.c0.clone(),
            k0: sys.k0.clone(),
            g: sys.g.clone(),
            kacc: acceleration_stiffness(sys),
            k2: sys.has_spin_stiffness().then(|| sys.k2.clone()),
            weight,
            bearings,
            index: (0..dofs.n_nodes()).map(|nd| dofs.node(nd)).collect(),
            from_global: (0..n).map(Some).collect(),
            names: (0..n)
                .map(|i| match dofs.describe(i) {
                    Some((node, d)) => format!("node {node} {}", d.name()),
                    None => format!("dof {i}"),
                })
                .collect(),
            spin: super::torque::SpinLoad::of(sys),
        })
    }

    pub(crate) fn get(&self, node: usize, d: Dof) -> Option<usize> {
        self.index.get(node).and_then(|x| x[d as usize])
    }

    pub(crate) fn lateral(&self, node: usize, what: &str) -> Result<[usize; 2]> {
        match (self.get(node, Dof::X), self.get(node, Dof::Y)) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(Error::Argument(format!(
                "transient: {what} at node {node}: the node has no lateral DOFs in this model (or they were reduced away)"
            ))),
        }
    }
}
