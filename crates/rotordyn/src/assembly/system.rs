//! The assembled linear system M q̈ + (C + Ω G) q̇ + K q = f of a model.

use faer::Mat;

use std::sync::Arc;

use super::dofs::{Dof, DofMap};
use super::element::{spread, LinearElement, Part};
use super::lazy_dense::LazyDense;
use super::linear::model_elements;
use crate::error::{Error, Result};
use crate::linalg::band::BandMatrix;
use crate::model::{Bearing, Drive, Model};

/// Global matrices at one speed.
#[derive(Debug, Clone)]
pub struct SystemMatrices {
    /// Mass, including bearing added mass.
    pub m: Mat<f64>,
    /// Damping, without the gyroscopic part.
    pub c: Mat<f64>,
    /// Gyroscopic matrix (to be multiplied by Ω).
    pub g: Mat<f64>,
    /// Stiffness, including bearings (not symmetric with cross-coupling).
    pub k: Mat<f64>,
}

/// A model assembled once: speed-independent matrices plus the elements evaluated per speed
/// (bearings, seals, supports).
///
/// The matrices are stored banded (node-by-node numbering); their dense views are built on
/// first use only (see [`LazyDense`]).
#[derive(Debug)]
pub struct RotorSystem {
    /// The DOF numbering.
    pub dofs: DofMap,
    /// Speed-independent mass (shaft, disks, point masses).
    pub m0: LazyDense,
    /// Speed-independent stiffness (shaft, drives, axial bearing stiffness).
    pub k0: LazyDense,
    /// Speed-independent damping (proportional damping of shaft elements, drives, axial
    /// bearing damping).
    pub c0: LazyDense,
    /// Gyroscopic matrix.
    pub g: LazyDense,
    /// Stiffness per Ω² (flexible disks: prestress, spin softening, fixed-frame terms);
    /// `matrices_at` adds Ω² k2 to the stiffness.
    pub k2: LazyDense,
    /// The elements that depend on speed, in assembly order.
    at_speed: Vec<Arc<dyn LinearElement>>,
    drives: Vec<Drive>,
    /// Some element added Ω² stiffness (a flexible disk, or any element's K₂ entry).
    spin_stiffness: bool,
}

impl RotorSystem {
    /// Assembles a validated model: one loop over its linear elements.
    pub fn assemble(model: &Model) -> Result<RotorSystem> {
        RotorSystem::assemble_with(model, Vec::new())
    }

    /// Assembles a validated model with further linear elements on its DOFs (added after
    /// the model's own, in the order given).
    pub fn assemble_with(model: &Model, extra: Vec<Arc<dyn LinearElement>>) -> Result<RotorSystem> {
        let dofs = DofMap::new(model);
        let n = dofs.len();
        if n == 0 {
            return Err(Error::Argument("model has no degrees of freedom".into()));
        }
        let mut elements = model_elements(model);
        elements.extend(extra);
        for e in &elements {
            e.check(&dofs)?;
        }
        let w = structure_bandwidth(&elements, &dofs);
        // Indexed like `Part`: M, C, G, K, K₂.
        let mut parts: [Band; 5] = std::array::from_fn(|_| Band(BandMatrix::zeros(n, w, w)));
        let mut spin_stiffness = !dofs.flexible.is_empty();
        for e in &elements {
            e.add_constant(&dofs, &mut |p, i, j, v| {
                spin_stiffness |= p == Part::K2 && v != 0.0;
                parts[p as usize][(i, j)] += v
            });
        }
        let [m0, c0, g, k0, k2] = parts.map(|b| LazyDense::new(b.0));
        Ok(RotorSystem {
            dofs,
            m0,
            k0,
            c0,
            g,
            k2,
            at_speed: elements
                .into_iter()
                .filter(|e| e.depends_on_speed())
                .collect(),
            drives: model.drives.clone(),
            spin_stiffness,
        })
    }

    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.dofs.len()
    }

    /// Calls `f(part, i, j, v)` for every entry of the speed-dependent elements at `speed`
    /// (global indices; parts M, C and K).
    fn for_each_speed_entry(&self, speed: f64, f: &mut dyn FnMut(Part, usize, usize, f64)) {
        for e in &self.at_speed {
            e.add_at_speed(speed, &self.dofs, f);
        }
    }

    /// M, C, G, K at `speed` restricted to the DOFs `idx` (rows and columns in that order),
    /// without forming the global matrices.
    pub fn block_matrices_at(&self, speed: f64, idx: &[usize]) -> SystemMatrices {
        let sub = |a: &LazyDense| Mat::from_fn(idx.len(), idx.len(), |i, j| a.at(idx[i], idx[j]));
        let (mut m, mut c) = (sub(&self.m0), sub(&self.c0));
        let s2 = speed * speed;
        let mut k = Mat::from_fn(idx.len(), idx.len(), |i, j| {
            self.k0.at(idx[i], idx[j]) + s2 * self.k2.at(idx[i], idx[j])
        });
        let mut local = vec![usize::MAX; self.n()];
        for (l, &g) in idx.iter().enumerate() {
            local[g] = l;
        }
        const OUT: usize = usize::MAX;
        self.for_each_speed_entry(speed, &mut |p, i, j, v| {
            if local[i] != OUT && local[j] != OUT {
                pick(p, [&mut m, &mut c, &mut k])[(local[i], local[j])] += v;
            }
        });
        SystemMatrices {
            m,
            c,
            g: sub(&self.g),
            k,
        }
    }

    /// Calls `f(kind, i, j, v)` for every nonzero entry of the speed-dependent elements
    /// (bearings, seals, supports) at `speed` (global indices; kind 0 = stiffness,
    /// 1 = damping, 2 = added mass).
    pub fn for_each_bearing_entry(&self, speed: f64, mut f: impl FnMut(usize, usize, usize, f64)) {
        self.for_each_speed_entry(speed, &mut |p, i, j, v| {
            let kind = match p {
                Part::K => 0,
                Part::C => 1,
                _ => 2,
            };
            if v != 0.0 {
                f(kind, i, j, v);
            }
        });
    }

    /// Diagonals of M and K at `speed`.
    pub fn diagonals_at(&self, speed: f64) -> (Vec<f64>, Vec<f64>) {
        let n = self.n();
        let mut md: Vec<f64> = (0..n).map(|i| self.m0.at(i, i)).collect();
        let s2 = speed * speed;
        let mut kd: Vec<f64> = (0..n)
            .map(|i| self.k0.at(i, i) + s2 * self.k2.at(i, i))
            .collect();
        self.for_each_speed_entry(speed, &mut |p, i, j, v| match p {
            Part::K if i == j => kd[i] += v,
            Part::M if i == j => md[i] += v,
            _ => {}
        });
        (md, kd)
    }

    /// Global M, C, G, K at rotor speed `speed` (rad/s).
    pub fn matrices_at(&self, speed: f64) -> SystemMatrices {
        let mut m = (*self.m0).clone();
        let mut c = (*self.c0).clone();
        let mut k = (*self.k0).clone();
        if self.has_spin_stiffness() {
            k += speed * speed * &*self.k2;
        }
        self.for_each_speed_entry(speed, &mut |p, i, j, v| {
            pick(p, [&mut m, &mut c, &mut k])[(i, j)] += v
        });
        SystemMatrices {
            m,
            c,
            g: (*self.g).clone(),
            k,
        }
    }

    /// The same system with every bearing replaced by an isotropic spring `k` without damping
    /// or cross-coupling, seals dropped and supports kept, for the undamped critical speed map.
    pub fn with_bearing_stiffness(&self, k: f64) -> RotorSystem {
        use crate::model::BearingKind;
        let mut s = self.clone();
        s.at_speed = self
            .at_speed
            .iter()
            .filter_map(|e| match e.bearing() {
                Some(b) if b.kind == BearingKind::Seal => None,
                Some(b) if b.kind == BearingKind::Bearing => {
                    let mut spring = Bearing::isotropic(b.node, k, 0.0, &b.tag);
                    spring.link = b.link;
                    Some(Arc::new(spring) as Arc<dyn LinearElement>)
                }
                _ => Some(e.clone()),
            })
            .collect();
        s
    }
}

impl RotorSystem {
    /// Warnings for the bearings and seals whose coefficient tables do not cover the rotor
    /// speeds `lo..=hi` (rad/s): outside a table its end values are held.
    pub fn table_warnings(&self, lo: f64, hi: f64) -> Vec<String> {
        self.bearing_models()
            .filter_map(|b| b.out_of_table(lo).or_else(|| b.out_of_table(hi)))
            .collect()
    }

    /// True when some stiffness depends on Ω² (a flexible disk, or an element with K₂).
    pub fn has_spin_stiffness(&self) -> bool {
        self.spin_stiffness
    }

    /// The bearing models, in model order.
    pub fn bearing_models(&self) -> impl Iterator<Item = &Bearing> {
        self.at_speed.iter().filter_map(|e| e.bearing())
    }

    /// The torsional drives (included in K and C), in model order.
    pub fn drives(&self) -> &[Drive] {
        &self.drives
    }

    /// Global indices of every torsion (rz) DOF, in DOF order.
    pub fn torsion_dofs(&self) -> Vec<usize> {
        (0..self.n())
            .filter(|&i| matches!(self.dofs.describe(i), Some((_, Dof::Rz))))
            .collect()
    }

    /// J = e_rzᵀ M e_rz: the polar inertia of the rigid spin (shaft and disks), kg·m².
    pub fn spin_inertia(&self) -> f64 {
        let rz = self.torsion_dofs();
        rz.iter()
            .map(|&i| rz.iter().map(|&j| self.m0.at(i, j)).sum::<f64>())
            .sum()
    }
}

impl Clone for RotorSystem {
    fn clone(&self) -> RotorSystem {
        RotorSystem {
            dofs: self.dofs.clone(),
            m0: self.m0.duplicate(),
            k0: self.k0.duplicate(),
            c0: self.c0.duplicate(),
            g: self.g.duplicate(),
            k2: self.k2.duplicate(),
            at_speed: self.at_speed.clone(),
            drives: self.drives.clone(),
            spin_stiffness: self.spin_stiffness,
        }
    }
}

/// A band matrix indexed like a dense one during assembly (entries must lie in the band).
struct Band(BandMatrix<f64>);

impl std::ops::Index<(usize, usize)> for Band {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        let b = &self.0;
        assert!(b.in_band(i, j), "assembly: ({i}, {j}) outside the band");
        &b.data[j * b.ld() + b.ku + i - j]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Band {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        let b = &mut self.0;
        assert!(b.in_band(i, j), "assembly: ({i}, {j}) outside the band");
        let ld = b.ld();
        &mut b.data[j * ld + b.ku + i - j]
    }
}

/// The target of a speed-dependent entry among `[m, c, k]` (the only parts evaluated at a
/// speed).
fn pick<'a>(p: Part, [m, c, k]: [&'a mut Mat<f64>; 3]) -> &'a mut Mat<f64> {
    match p {
        Part::M => m,
        Part::C => c,
        Part::K => k,
        Part::G | Part::K2 => unreachable!("G and K₂ are speed-independent parts"),
    }
}

/// Half-bandwidth of the speed-independent matrices: the widest index distance within one
/// element or one node.
fn structure_bandwidth(elements: &[Arc<dyn LinearElement>], dofs: &DofMap) -> usize {
    let nodes = (0..dofs.n_nodes()).map(|node| spread(dofs.node(node).into_iter().flatten()));
    let elements = elements.iter().map(|e| e.bandwidth(dofs));
    nodes.chain(elements).max().unwrap_or(0)
}
