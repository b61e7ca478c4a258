//! Model layer: what a rotor is made of, independent of any solver.
//!
//! A [`Model`] is built from a native TOML file ([`native`]), a ROSS file ([`ross`]), a built-in
//! example ([`examples`]) or directly in Rust, and checked by [`Model::validate`].

pub mod blades;
pub mod drive;
pub mod examples;
pub mod flexible_disk;
pub mod lumped;
pub mod native;
pub mod nonlinear;
pub mod ross;
mod validate;

use serde::Serialize;
use std::path::Path;

use crate::error::{Error, Result};
pub use drive::Drive;

/// An isotropic elastic material.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Material {
    /// Name used in the model file.
    pub name: String,
    /// Young's modulus, Pa.
    pub e: f64,
    /// Shear modulus, Pa.
    pub g: f64,
    /// Density, kg/m³.
    pub rho: f64,
}

impl Material {
    /// Poisson's ratio ν = E/(2G) − 1.
    pub fn poisson(&self) -> f64 {
        self.e / (2.0 * self.g) - 1.0
    }
}

/// One Timoshenko shaft element between node `node` and `node + 1`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShaftElement {
    /// Left node index.
    pub node: usize,
    /// Length, m.
    pub length: f64,
    /// Inner diameter at the left end, m.
    pub id_left: f64,
    /// Outer diameter at the left end, m.
    pub od_left: f64,
    /// Inner diameter at the right end, m.
    pub id_right: f64,
    /// Outer diameter at the right end, m.
    pub od_right: f64,
    /// Material.
    pub material: Material,
    /// Include shear deformation.
    pub shear: bool,
    /// Include rotary inertia.
    pub rotary_inertia: bool,
    /// Include gyroscopic terms.
    pub gyroscopic: bool,
    /// Shear coefficient; `None` means Cowper's formula.
    pub shear_coefficient: Option<f64>,
    /// Mass-proportional damping factor α (C_e = α M_e + β K_e), 1/s.
    pub alpha: f64,
    /// Stiffness-proportional damping factor β, s.
    pub beta: f64,
    /// Label shown in messages.
    pub tag: String,
}

/// A rigid disk at a node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Disk {
    /// Node index.
    pub node: usize,
    /// Mass, kg.
    pub mass: f64,
    /// Diametral (transverse) moment of inertia, kg·m².
    pub id: f64,
    /// Polar moment of inertia, kg·m².
    pub ip: f64,
    /// Label shown in messages.
    pub tag: String,
}

impl Disk {
    /// A solid-of-revolution disk from width, outer and bore diameters and density.
    pub fn from_geometry(node: usize, width: f64, od: f64, bore: f64, rho: f64, tag: &str) -> Disk {
        let mass = rho * std::f64::consts::PI / 4.0 * (od * od - bore * bore) * width;
        let ip = mass / 8.0 * (od * od + bore * bore);
        let id = ip / 2.0 + mass * width * width / 12.0;
        Disk {
            node,
            mass,
            id,
            ip,
            tag: tag.to_string(),
        }
    }
}

/// A point mass at a node (shaft node or support node).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointMass {
    /// Node index.
    pub node: usize,
    /// Mass acting in x, kg.
    pub mx: f64,
    /// Mass acting in y, kg.
    pub my: f64,
    /// Label shown in messages.
    pub tag: String,
}

/// What a linear bearing element represents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BearingKind {
    /// A bearing.
    Bearing,
    /// An annular seal.
    Seal,
    /// A support (pedestal) spring to ground.
    Support,
}

/// A bearing coefficient: constant, or one value per entry of the bearing's speed table.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Coefficient {
    /// The same at all speeds.
    Constant(f64),
    /// One value per speed of [`Bearing::speeds`].
    Table(Vec<f64>),
}

impl Coefficient {
    /// Value at `speed`, interpolated (and extrapolated) linearly in the table.
    pub fn at(&self, speeds: &[f64], speed: f64) -> f64 {
        match self {
            Coefficient::Constant(v) => *v,
            Coefficient::Table(values) => interp_linear(speeds, values, speed),
        }
    }

    /// True when the coefficient is zero at every speed.
    pub fn is_zero(&self) -> bool {
        match self {
            Coefficient::Constant(v) => *v == 0.0,
            Coefficient::Table(v) => v.iter().all(|x| *x == 0.0),
        }
    }
}

/// Piecewise-linear interpolation with linear extrapolation beyond the ends.
pub fn interp_linear(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    match xs.len() {
        0 => 0.0,
        1 => ys[0],
        n => {
            let i = match xs.iter().position(|&xi| xi > x) {
                Some(0) => 0,
                Some(i) => i - 1,
                None => n - 2,
            }
            .min(n - 2);
            let t = (x - xs[i]) / (xs[i + 1] - xs[i]);
            ys[i] + t * (ys[i + 1] - ys[i])
        }
    }
}

/// Linear 2×2 bearing, seal or support between a node and ground or a support node.
///
/// Coefficients are ordered `[xx, xy, yx, yy]`; the force on the node is
/// `−K (q − q_link) − C (q̇ − q̇_link) − M q̈`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bearing {
    /// Node index the bearing acts on.
    pub node: usize,
    /// Node on the other side (a support node), or `None` for ground.
    pub link: Option<usize>,
    /// Bearing, seal or support.
    pub kind: BearingKind,
    /// Rotor speeds of the coefficient tables, rad/s (empty when all are constant).
    pub speeds: Vec<f64>,
    /// Stiffness `[kxx, kxy, kyx, kyy]`, N/m.
    pub k: [Coefficient; 4],
    /// Damping `[cxx, cxy, cyx, cyy]`, N·s/m.
    pub c: [Coefficient; 4],
    /// Added mass `[mxx, mxy, myx, myy]`, kg.
    pub m: [Coefficient; 4],
    /// Label shown in messages.
    pub tag: String,
}

impl Bearing {
    /// A bearing to ground with constant, uncoupled stiffness and damping.
    pub fn isotropic(node: usize, k: f64, c: f64, tag: &str) -> Bearing {
        use Coefficient::Constant as C;
        Bearing {
            node,
            link: None,
            kind: BearingKind::Bearing,
            speeds: vec![],
            k: [C(k), C(0.0), C(0.0), C(k)],
            c: [C(c), C(0.0), C(0.0), C(c)],
            m: [C(0.0), C(0.0), C(0.0), C(0.0)],
            tag: tag.to_string(),
        }
    }

    /// Stiffness, damping and mass 2×2 matrices (row-major) at `speed`.
    pub fn coefficients_at(&self, speed: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
        let eval = |a: &[Coefficient; 4]| {
            [
                a[0].at(&self.speeds, speed),
                a[1].at(&self.speeds, speed),
                a[2].at(&self.speeds, speed),
                a[3].at(&self.speeds, speed),
            ]
        };
        (eval(&self.k), eval(&self.c), eval(&self.m))
    }
}

/// Which groups of degrees of freedom the model keeps at each shaft node.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct DofSelection {
    /// x, y and the two bending rotations.
    pub lateral: bool,
    /// Rotation about the spin axis (torsion).
    pub torsion: bool,
    /// Displacement along the spin axis.
    pub axial: bool,
}

impl Default for DofSelection {
    fn default() -> Self {
        DofSelection {
            lateral: true,
            torsion: true,
            axial: true,
        }
    }
}

/// A complete linear rotor model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Model {
    /// Name shown in reports.
    pub name: String,
    /// Shaft elements.
    pub shaft: Vec<ShaftElement>,
    /// Rigid disks.
    pub disks: Vec<Disk>,
    /// Point masses.
    pub point_masses: Vec<PointMass>,
    /// Bearings, seals and supports.
    pub bearings: Vec<Bearing>,
    /// Torsional drives (motor couplings) that impose the speed on the torsion DOFs.
    pub drives: Vec<Drive>,
    /// Degree-of-freedom groups kept.
    pub dofs: DofSelection,
    /// Blade stages on disk nodes.
    pub blades: Vec<blades::BladeSet>,
    /// Flexible (shell) disks clamped to shaft nodes.
    pub flexible_disks: Vec<flexible_disk::FlexibleDisk>,
    /// Nonlinear elements (squeeze-film dampers, rub, ball bearings).
    pub nonlinear: nonlinear::NonlinearSpecs,
    /// The paper's lumped blade–rotor–bearing model, when the file describes one instead of
    /// (or besides) a shaft.
    pub lumped: Option<lumped::LumpedModel>,
}

impl Model {
    /// Reads a model file, native or ROSS (detected from its content).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Model> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let name = path.display().to_string();
        Model::from_toml_str(&text, &name)
    }

    /// Parses model text; `origin` names the source in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Model> {
        let model = if ross::looks_like_ross(text) {
            ross::parse(text, origin)?
        } else {
            native::parse(text, origin)?
        };
        model.validate(origin)?;
        Ok(model)
    }

    /// Number of shaft nodes (one more than the last shaft element's left node).
    pub fn n_shaft_nodes(&self) -> usize {
        self.shaft.iter().map(|e| e.node + 2).max().unwrap_or(0)
    }

    /// Axial position of every shaft node, m.
    pub fn node_positions(&self) -> Vec<f64> {
        let n = self.n_shaft_nodes();
        let mut z = vec![0.0; n];
        let mut set = vec![false; n];
        if n > 0 {
            set[0] = true;
        }
        let mut elems: Vec<&ShaftElement> = self.shaft.iter().collect();
        elems.sort_by_key(|e| e.node);
        for e in elems {
            if !set[e.node + 1] {
                z[e.node + 1] = z[e.node] + e.length;
                set[e.node + 1] = true;
            }
        }
        z
    }

    /// Support node indices (nodes beyond the shaft referenced by bearings or point masses), sorted.
    pub fn support_nodes(&self) -> Vec<usize> {
        let ns = self.n_shaft_nodes();
        let mut v: Vec<usize> = self
            .bearings
            .iter()
            .flat_map(|b| [Some(b.node), b.link])
            .flatten()
            .chain(self.point_masses.iter().map(|p| p.node))
            .filter(|&n| n >= ns)
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// Total mass of shaft, disks and point masses (x direction), kg.
    pub fn total_mass(&self) -> f64 {
        let shaft: f64 = self
            .shaft
            .iter()
            .map(|e| {
                e.material.rho
                    * crate::elements::section::Section::of_element(e).mean_area()
                    * e.length
            })
            .sum();
        shaft
            + self.disks.iter().map(|d| d.mass).sum::<f64>()
            + self.point_masses.iter().map(|p| p.mx).sum::<f64>()
    }
}
