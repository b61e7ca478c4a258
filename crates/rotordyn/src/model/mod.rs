//! Model layer: what a rotor is made of, independent of any solver.
//!
//! A [`Model`] is built from a native TOML file ([`native`]), a ROSS file ([`ross`]), a built-in
//! example ([`examples`]) or directly in Rust, and checked by [`Model::validate`].

pub mod blades;
mod checks;
pub mod dof;
pub mod drive;
pub mod examples;
pub mod flexible_disk;
pub mod loads;
pub mod lumped;
pub mod native;
pub mod nonlinear;
pub mod plausible;
pub mod ross;
mod validate;

use serde::Serialize;
use std::path::Path;

pub use crate::elements::bearing::{interp_linear, Bearing, BearingKind, Coefficient};
pub use crate::elements::disk::{Disk, PointMass};
pub use crate::elements::drive::Drive;
pub use crate::elements::shaft::{Material, ShaftElement};
use crate::error::{Error, Result};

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

/// The form a model describes (a file describes exactly one; validation refuses a mix).
#[derive(Debug, Clone, Copy)]
pub enum ModelForm<'a> {
    /// A finite-element rotor without blades.
    Fe,
    /// Blade rows on disks of a finite-element rotor.
    BladedFe,
    /// The seed paper's lumped blade-rotor-bearing model.
    Lumped(&'a lumped::LumpedModel),
}

impl Model {
    /// The form of the model: the one place that reads it from the tables present.
    pub fn form(&self) -> ModelForm<'_> {
        match &self.lumped {
            Some(l) => ModelForm::Lumped(l),
            None if !self.blades.is_empty() => ModelForm::BladedFe,
            None => ModelForm::Fe,
        }
    }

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

    /// True for a Jeffcott rotor: no shaft elements and no lumped model, one node 0 moving
    /// in x and y only (its disks and point masses give mass, no rotary inertia).
    pub fn is_jeffcott(&self) -> bool {
        self.shaft.is_empty() && self.lumped.is_none()
    }

    /// Number of shaft nodes (one more than the last shaft element's left node; 1 for a
    /// Jeffcott rotor).
    pub fn n_shaft_nodes(&self) -> usize {
        if self.is_jeffcott() {
            return 1;
        }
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
