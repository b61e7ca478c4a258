//! Builders of [`BladedSystem`]: the paper's lumped rotor, or blade rows on disk nodes of the
//! finite-element rotor. Derivation: docs/theory/brsb-lumped-model.md.

use faer::Mat;

use super::bladed::{BladeStage, BladedSystem, ClampedBlade, Eccentricity};
use super::{Dof, RotorSystem};
use crate::elements::blade::{blade_matrices, staggered_blade_matrices, BladeGeometry};
use crate::error::{Error, Result};
use crate::model::blades::BladeRow;
use crate::model::lumped::LumpedModel;
use crate::model::Model;

/// Names of the lumped rotor coordinates D (eq. 25), in order.
pub const LUMPED_NAMES: [&str; 7] = ["x1", "y1", "x2", "y2", "phi", "x3", "y3"];

/// Index of x2 (disk centre) in the lumped coordinates.
pub const LUMPED_X2: usize = 2;
/// Index of y2 in the lumped coordinates.
pub const LUMPED_Y2: usize = 3;
/// Index of the disk torsion φ in the lumped coordinates.
pub const LUMPED_PHI: usize = 4;
/// The lateral (x, y) coordinate pairs of the lumped rotor D = {x1, y1, x2, y2, φ, x3, y3}.
pub const LUMPED_PAIRS: [(usize, usize); 3] = [(0, 1), (2, 3), (5, 6)];
/// Names of the lumped model's stations 1, 2, 3.
pub const LUMPED_STATIONS: [&str; 3] = [
    "station 1 (bearing)",
    "station 2 (disk)",
    "station 3 (bearing)",
];

/// Clamped blade matrices of every blade of `row` (computed once when the row is tuned).
pub fn clamped_blades(row: &BladeRow) -> Result<Vec<ClampedBlade>> {
    let matrices = |g: &BladeGeometry| match row.stagger {
        Some(beta) => staggered_blade_matrices(g, beta),
        None => blade_matrices(g, row.direction),
    };
    let tuned = row
        .e_factors
        .iter()
        .chain(&row.mass_factors)
        .all(|&f| f == 1.0);
    if tuned {
        let bm = matrices(&row.geometry)?;
        let b = ClampedBlade::from_matrices(&bm, row.alpha, row.beta);
        return Ok(vec![b; row.count()]);
    }
    (0..row.count())
        .map(|i| {
            let bm = matrices(&row.blade_geometry(i))?;
            Ok(ClampedBlade::from_matrices(&bm, row.alpha, row.beta))
        })
        .collect()
}

/// A stage for `row` on the hub coordinates (x, y, φ), with the hub's axial z and tilts
/// (rx, ry) when it has them.
pub fn stage(
    row: &BladeRow,
    label: &str,
    (x, y, phi): (usize, usize, usize),
    z: Option<usize>,
    tilt: Option<(usize, usize)>,
) -> Result<BladeStage> {
    Ok(BladeStage {
        label: label.to_string(),
        x,
        y,
        phi,
        z,
        tilt,
        angles: row.angles.clone(),
        blades: clamped_blades(row)?,
        direction: row.direction,
    })
}

impl BladedSystem {
    /// The paper's lumped blade–rotor–bearing system: rotor coordinates
    /// D = {x1, y1, x2, y2, φ, x3, y3}, then the blades' clamped coordinates.
    pub fn from_lumped(l: &LumpedModel) -> Result<BladedSystem> {
        l.validate("lumped model")?;
        let n = 7;
        let (x1, y1, x2, y2, p, x3, y3) = (0, 1, 2, 3, 4, 5, 6);
        let mut m = Mat::<f64>::zeros(n, n);
        let mut c = Mat::<f64>::zeros(n, n);
        let mut k = Mat::<f64>::zeros(n, n);
        for (i, v) in [l.m1, l.m1, l.m2, l.m2, l.j, l.m3, l.m3]
            .into_iter()
            .enumerate()
        {
            m[(i, i)] = v;
        }
        for (i, v) in [l.c1, l.c1, l.c2, l.c2, l.c_t, l.c3, l.c3]
            .into_iter()
            .enumerate()
        {
            c[(i, i)] = v;
        }
        // Shaft springs between the disk centre and each station, supports to ground.
        let mut spring = |a: usize, b: usize, kv: f64| {
            k[(a, a)] += kv;
            k[(b, b)] += kv;
            k[(a, b)] -= kv;
            k[(b, a)] -= kv;
        };
        spring(x1, x2, l.k13);
        spring(y1, y2, l.k13);
        spring(x3, x2, l.k23);
        spring(y3, y2, l.k23);
        k[(x1, x1)] += l.kb1[0];
        k[(y1, y1)] += l.kb1[1];
        k[(x3, x3)] += l.kb3[0];
        k[(y3, y3)] += l.kb3[1];
        k[(p, p)] += l.k_phi;
        let mut rotor_force = vec![0.0; n];
        rotor_force[y1] = -l.m1 * l.gravity;
        rotor_force[y2] = -l.m2 * l.gravity;
        rotor_force[y3] = -l.m3 * l.gravity;
        let eccentricities = if l.e > 0.0 {
            vec![Eccentricity {
                x: x2,
                y: y2,
                phi: p,
                me: l.m2 * l.e,
                me2: l.m2 * l.e * l.e,
                phase: l.e_phase,
            }]
        } else {
            vec![]
        };
        let stages = match &l.blades {
            Some(row) => vec![stage(row, &row.tag, (x2, y2, p), None, None)?],
            None => vec![],
        };
        Ok(BladedSystem {
            m,
            c,
            g: Mat::zeros(n, n),
            k,
            rotor_force,
            torsion: vec![p],
            rotor_names: LUMPED_NAMES.iter().map(|s| s.to_string()).collect(),
            stages,
            eccentricities,
            gravity: l.gravity,
        })
    }

    /// Blade rows of `model` on the disk nodes of its finite-element rotor `sys`, with the
    /// rotor matrices (bearings included) evaluated at `speed` (rad/s). No gravity (see
    /// [`Self::add_gravity`]). The
    /// blades couple to the node's x, y, torsion rz, tilts rx, ry and (when on) axial z.
    pub fn from_model(model: &Model, sys: &RotorSystem, speed: f64) -> Result<BladedSystem> {
        if model.blades.is_empty() {
            return Err(Error::invalid(
                &model.name,
                "blades",
                "none",
                "the model has no [[blades]] rows on its disks",
            ));
        }
        let sm = sys.matrices_at(speed);
        let nr = sys.n();
        let dofs = &sys.dofs;
        let rotor_names = (0..nr)
            .map(|i| match dofs.describe(i) {
                Some((node, d)) => format!("node {node} {}", d.name()),
                None => format!("coordinate {i}"),
            })
            .collect();
        let torsion = (0..nr)
            .filter(|&i| matches!(dofs.describe(i), Some((_, Dof::Rz))))
            .collect();
        let mut stages = Vec::new();
        for (i, set) in model.blades.iter().enumerate() {
            let loc = format!("{}: blades {i} '{}'", model.name, set.row.tag);
            let get = |d: Dof, what: &str| {
                dofs.get(set.node, d).ok_or_else(|| {
                    Error::invalid(
                        &loc,
                        "node",
                        set.node,
                        format!(
                            "blades couple to the disk's x, y, rx, ry (lateral) and torsion \
                             (rz) DOFs, but {what} is switched off in [dofs]"
                        ),
                    )
                })
            };
            let x = get(Dof::X, "lateral")?;
            let y = get(Dof::Y, "lateral")?;
            let p = get(Dof::Rz, "torsion")?;
            let tilt = (get(Dof::Rx, "lateral")?, get(Dof::Ry, "lateral")?);
            // The axial DOF is optional: without it the hub does not move axially.
            let z = dofs.get(set.node, Dof::Z);
            let label = format!("{} (node {})", set.row.tag, set.node);
            stages.push(stage(&set.row, &label, (x, y, p), z, Some(tilt))?);
        }
        Ok(BladedSystem {
            m: sm.m,
            c: sm.c,
            g: sm.g,
            k: sm.k,
            rotor_force: vec![0.0; nr],
            torsion,
            rotor_names,
            stages,
            eccentricities: vec![],
            gravity: 0.0,
        })
    }

    /// Adds gravity `g` (m/s², along −y) to a system built by [`Self::from_model`] on `sys`:
    /// the weight of the rotor's masses and of every blade (hub load, torque, blade bending).
    pub fn add_gravity(&mut self, sys: &RotorSystem, g: f64) -> Result<()> {
        if !g.is_finite() {
            return Err(Error::Argument(format!(
                "gravity = {g}: must be a finite acceleration in m/s²"
            )));
        }
        let nr = sys.n();
        if self.n_rotor() != nr {
            return Err(Error::Argument(format!(
                "gravity: the bladed system has {} rotor coordinates but the rotor has {nr};                  build it with BladedSystem::from_model on the same rotor",
                self.n_rotor()
            )));
        }
        // Weight of the rotor = M0 a with a = −g on every y DOF (shaft, disks, supports);
        // bearing added mass is fluid inertia, not weight (as in the static analysis).
        let dofs = &sys.dofs;
        let ys: Vec<usize> = (0..dofs.n_nodes())
            .filter_map(|node| dofs.get(node, Dof::Y))
            .collect();
        for (i, f) in self.rotor_force.iter_mut().enumerate() {
            *f -= g * ys.iter().map(|&j| sys.m0[(i, j)]).sum::<f64>();
        }
        // The blades' weight enters through the gravity field of the periodic terms.
        self.gravity += g;
        Ok(())
    }
}
