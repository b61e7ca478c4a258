//! The assembled linear system M q̈ + (C + Ω G) q̇ + K q = f of a model.

use faer::Mat;

use super::dofs::{Dof, DofMap};
use super::lazy_dense::LazyDense;
use crate::elements::bearing::{stamp, BearingCoefficients};
use crate::elements::disk::{disk_matrices, point_mass_matrix};
use crate::elements::drive::drive_matrices;
use crate::elements::shaft::shaft_matrices;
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

/// A bearing with its global DOF indices.
#[derive(Debug, Clone)]
struct BearingStamp {
    node: [usize; 2],
    link: Option<[usize; 2]>,
    bearing: Bearing,
}

/// A model assembled once: speed-independent matrices plus bearings evaluated per speed.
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
    bearings: Vec<BearingStamp>,
    drives: Vec<Drive>,
}

fn lateral_pair(dofs: &DofMap, node: usize) -> Option<[usize; 2]> {
    Some([dofs.get(node, Dof::X)?, dofs.get(node, Dof::Y)?])
}

impl RotorSystem {
    /// Assembles a validated model.
    pub fn assemble(model: &Model) -> Result<RotorSystem> {
        let dofs = DofMap::new(model);
        let n = dofs.len();
        if n == 0 {
            return Err(Error::Argument("model has no degrees of freedom".into()));
        }
        let w = structure_bandwidth(model, &dofs);
        let mut m0 = Band(BandMatrix::<f64>::zeros(n, w, w));
        let mut k0 = Band(BandMatrix::<f64>::zeros(n, w, w));
        let mut g = Band(BandMatrix::<f64>::zeros(n, w, w));
        let mut c0 = Band(BandMatrix::<f64>::zeros(n, w, w));
        let mut k2 = Band(BandMatrix::<f64>::zeros(n, w, w));
        super::flexible::add(model, &dofs, [&mut m0, &mut g, &mut k0, &mut k2]);
        for e in &model.shaft {
            let em = shaft_matrices(e);
            let idx = dofs.element(e.node, e.node + 1);
            for a in 0..12 {
                let Some(i) = idx[a] else { continue };
                for b in 0..12 {
                    let Some(j) = idx[b] else { continue };
                    m0[(i, j)] += em.m[a][b];
                    k0[(i, j)] += em.k[a][b];
                    g[(i, j)] += em.g[a][b];
                    c0[(i, j)] += e.alpha * em.m[a][b] + e.beta * em.k[a][b];
                }
            }
        }
        let mut add_node = |node: usize, mm: &[[f64; 6]; 6], gg: Option<&[[f64; 6]; 6]>| {
            let idx = dofs.node(node);
            for a in 0..6 {
                let Some(i) = idx[a] else { continue };
                for b in 0..6 {
                    let Some(j) = idx[b] else { continue };
                    m0[(i, j)] += mm[a][b];
                    if let Some(gg) = gg {
                        g[(i, j)] += gg[a][b];
                    }
                }
            }
        };
        for d in &model.disks {
            let (mm, gg) = disk_matrices(d);
            add_node(d.node, &mm, Some(&gg));
        }
        for p in &model.point_masses {
            add_node(p.node, &point_mass_matrix(p), None);
        }
        for d in &model.drives {
            let idx = dofs.node(d.node);
            if idx[Dof::Rz as usize].is_none() {
                return Err(Error::Argument(format!(
                    "drive '{}' at node {} needs the torsion DOF rz, which the model switched off",
                    d.tag, d.node
                )));
            }
            let (kd, cd) = drive_matrices(d);
            for a in 0..6 {
                let Some(i) = idx[a] else { continue };
                for b in 0..6 {
                    let Some(j) = idx[b] else { continue };
                    k0[(i, j)] += kd[a][b];
                    c0[(i, j)] += cd[a][b];
                }
            }
        }
        // Axial bearing coefficients (speed-independent, see validation) on z: to the link's
        // z when it has one (a shaft node), else to ground (support nodes carry x, y only).
        for b in &model.bearings {
            let Some(i) = dofs.get(b.node, Dof::Z) else {
                continue;
            };
            let j = b.link.and_then(|l| dofs.get(l, Dof::Z));
            for (c, target) in b.axial.iter().zip([&mut k0, &mut c0]) {
                let v = c.constant().unwrap_or(0.0);
                if v == 0.0 {
                    continue;
                }
                target[(i, i)] += v;
                if let Some(j) = j {
                    target[(j, j)] += v;
                    target[(i, j)] -= v;
                    target[(j, i)] -= v;
                }
            }
        }
        let mut bearings = Vec::new();
        for b in &model.bearings {
            let node = lateral_pair(&dofs, b.node).ok_or_else(|| {
                Error::Argument(format!(
                    "bearing '{}' at node {} needs lateral DOFs, which the model switched off",
                    b.tag, b.node
                ))
            })?;
            let link = match b.link {
                Some(l) => Some(lateral_pair(&dofs, l).ok_or_else(|| {
                    Error::Argument(format!(
                        "bearing '{}': link node {l} has no lateral DOFs",
                        b.tag
                    ))
                })?),
                None => None,
            };
            bearings.push(BearingStamp {
                node,
                link,
                bearing: b.clone(),
            });
        }
        Ok(RotorSystem {
            dofs,
            m0: LazyDense::new(m0.0),
            k0: LazyDense::new(k0.0),
            c0: LazyDense::new(c0.0),
            g: LazyDense::new(g.0),
            k2: LazyDense::new(k2.0),
            bearings,
            drives: model.drives.clone(),
        })
    }

    /// Number of DOFs.
    pub fn n(&self) -> usize {
        self.dofs.len()
    }

    /// Adds the bearings' coefficients at `speed` into M, C and K (scaled by `scale`).
    fn add_bearings(&self, speed: f64, m: &mut Mat<f64>, c: &mut Mat<f64>, k: &mut Mat<f64>) {
        for s in &self.bearings {
            let bc = BearingCoefficients::of(&s.bearing, speed);
            stamp(&bc.k, s.node, s.link, &mut |i, j, v| k[(i, j)] += v);
            stamp(&bc.c, s.node, s.link, &mut |i, j, v| c[(i, j)] += v);
            stamp(&bc.m, s.node, s.link, &mut |i, j, v| m[(i, j)] += v);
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
        for s in &self.bearings {
            let bc = BearingCoefficients::of(&s.bearing, speed);
            for (a, target) in [(&bc.k, &mut k), (&bc.c, &mut c), (&bc.m, &mut m)] {
                stamp(a, s.node, s.link, &mut |i, j, v| {
                    if local[i] != OUT && local[j] != OUT {
                        target[(local[i], local[j])] += v;
                    }
                });
            }
        }
        SystemMatrices {
            m,
            c,
            g: sub(&self.g),
            k,
        }
    }

    /// Calls `f(kind, i, j, v)` for every nonzero bearing entry at `speed` (global indices;
    /// kind 0 = stiffness, 1 = damping, 2 = added mass).
    pub fn for_each_bearing_entry(&self, speed: f64, mut f: impl FnMut(usize, usize, usize, f64)) {
        for s in &self.bearings {
            let bc = BearingCoefficients::of(&s.bearing, speed);
            for (kind, a) in [&bc.k, &bc.c, &bc.m].into_iter().enumerate() {
                stamp(a, s.node, s.link, &mut |i, j, v| f(kind, i, j, v));
            }
        }
    }

    /// Diagonals of M and K at `speed`.
    pub fn diagonals_at(&self, speed: f64) -> (Vec<f64>, Vec<f64>) {
        let n = self.n();
        let mut md: Vec<f64> = (0..n).map(|i| self.m0.at(i, i)).collect();
        let s2 = speed * speed;
        let mut kd: Vec<f64> = (0..n)
            .map(|i| self.k0.at(i, i) + s2 * self.k2.at(i, i))
            .collect();
        for s in &self.bearings {
            let bc = BearingCoefficients::of(&s.bearing, speed);
            stamp(&bc.k, s.node, s.link, &mut |i, j, v| {
                if i == j {
                    kd[i] += v
                }
            });
            stamp(&bc.m, s.node, s.link, &mut |i, j, v| {
                if i == j {
                    md[i] += v
                }
            });
        }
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
        self.add_bearings(speed, &mut m, &mut c, &mut k);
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
        let mut s = self.clone();
        s.bearings
            .retain(|st| st.bearing.kind != crate::model::BearingKind::Seal);
        for st in &mut s.bearings {
            if st.bearing.kind == crate::model::BearingKind::Bearing {
                let mut b = Bearing::isotropic(st.bearing.node, k, 0.0, &st.bearing.tag);
                b.link = st.bearing.link;
                st.bearing = b;
            }
        }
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

    /// True when some stiffness depends on Ω² (a flexible disk is present).
    pub fn has_spin_stiffness(&self) -> bool {
        !self.dofs.flexible.is_empty()
    }

    /// The bearing models, in model order.
    pub fn bearing_models(&self) -> impl Iterator<Item = &Bearing> {
        self.bearings.iter().map(|s| &s.bearing)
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
            bearings: self.bearings.clone(),
            drives: self.drives.clone(),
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

/// Half-bandwidth of the speed-independent matrices: the widest index distance within one
/// shaft element or one node (disks, point masses, drives act on single nodes).
fn structure_bandwidth(model: &Model, dofs: &DofMap) -> usize {
    let spread = |idx: &[Option<usize>]| {
        let (lo, hi) = idx
            .iter()
            .flatten()
            .fold((usize::MAX, 0), |(lo, hi), &i| (lo.min(i), hi.max(i)));
        if lo == usize::MAX {
            0
        } else {
            hi - lo
        }
    };
    let mut w = 0;
    for e in &model.shaft {
        w = w.max(spread(&dofs.element(e.node, e.node + 1)));
    }
    for node in 0..dofs.n_nodes() {
        w = w.max(spread(&dofs.node(node)));
    }
    // A flexible disk's harmonics couple its DOFs to the shaft node's rigid motion.
    for fd in &dofs.flexible {
        let node = dofs.node(model.flexible_disks[fd.disk].node);
        let lo = node.iter().flatten().copied().min().unwrap_or(fd.start);
        w = w.max(fd.start + fd.len - 1 - lo.min(fd.start));
    }
    w
}
