//! [`Rotor`]: a model assembled in the one form its file describes — the only place outside
//! `model/` that asks which form a model has.
//!
//! The three forms are a finite-element rotor ([`Rotor::Fe`]), blade rows on the disks of a
//! finite-element rotor ([`Rotor::BladedFe`]) and the seed paper's lumped blade–rotor–bearing
//! model ([`Rotor::Lumped`]). Analyses take `&Rotor`; what differs between the forms (node
//! names, coordinates, nonlinear elements, the bladed system at a speed) is answered here.

use serde::Serialize;

use super::bladed::BladedSystem;
use super::bladed_build::{LUMPED_PAIRS, LUMPED_PHI, LUMPED_STATIONS};
use super::nonlinear_build::{build_lumped_nonlinear, build_model_blade_rubs, build_nonlinear};
use super::{Dof, RotorSystem};
use crate::elements::nonlinear::NonlinearElement;
use crate::error::{Error, Result};
use crate::model::{Model, ModelForm};

/// A model assembled in the one form its file describes.
#[derive(Debug, Clone)]
pub enum Rotor {
    /// Finite-element rotor without blades: constant M, C, G, K; bearings per speed.
    Fe {
        /// The model it was assembled from.
        model: Box<Model>,
        /// The assembled finite-element system.
        sys: RotorSystem,
    },
    /// Blade rows on finite-element disks: the bladed system is rebuilt per speed (bearing
    /// coefficients depend on speed).
    BladedFe {
        /// The model it was assembled from.
        model: Box<Model>,
        /// The finite-element rotor the blades sit on.
        sys: RotorSystem,
    },
    /// The seed paper's lumped blade–rotor–bearing model (stations 1, 2, 3).
    Lumped {
        /// The model it was assembled from.
        model: Box<Model>,
        /// The bladed system (speed-independent).
        sys: BladedSystem,
    },
}

/// A recorded lateral (x, y) coordinate pair of a rotor: a shaft node or a lumped station.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Channel {
    /// Name, e.g. `node 2` or `station 2 (disk)`.
    pub label: String,
    /// Node of a finite-element rotor (station number 1–3 of a lumped model).
    pub node: usize,
    /// Column of x in the recorded result.
    pub x: usize,
    /// Column of y.
    pub y: usize,
}

/// What `rotordyn check` reports of a rotor.
#[derive(Debug, Clone, Serialize)]
pub struct RotorSummary {
    /// Model name.
    pub name: String,
    /// `finite-element rotor`, `finite-element rotor with blade rows` or
    /// `lumped blade-rotor-bearing model`.
    pub form: String,
    /// Number of shaft elements (finite-element forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shaft_elements: Option<usize>,
    /// Number of shaft nodes (finite-element forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shaft_nodes: Option<usize>,
    /// Support (pedestal) nodes (finite-element forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub support_nodes: Option<Vec<usize>>,
    /// Rigid disks (finite-element forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub disks: Option<usize>,
    /// Point masses (finite-element forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub point_masses: Option<usize>,
    /// Bearings, seals and supports (finite-element forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bearings: Option<usize>,
    /// Torsional drives (finite-element forms), by tag.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub drives: Vec<String>,
    /// Rotor coordinates of a bladed system (without the blades').
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotor_coordinates: Option<usize>,
    /// Number of blades (bladed forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blades: Option<usize>,
    /// Degrees of freedom of the system analyses solve.
    pub dofs: usize,
    /// Rotor length, m (finite-element forms).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Total mass, kg (blades included).
    pub total_mass_kg: f64,
    /// Labels of the nonlinear elements.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub nonlinear_elements: Vec<String>,
    /// Values a unit slip usually produces ([`Model::plausibility_warnings`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

impl Rotor {
    /// Assembles `model` in the form it describes (see [`Model::form`]).
    pub fn assemble(model: &Model) -> Result<Rotor> {
        let boxed = Box::new(model.clone());
        Ok(match model.form() {
            ModelForm::Lumped(l) => Rotor::Lumped {
                sys: BladedSystem::from_lumped(l)?,
                model: boxed,
            },
            ModelForm::BladedFe => Rotor::BladedFe {
                sys: RotorSystem::assemble(model)?,
                model: boxed,
            },
            ModelForm::Fe => Rotor::Fe {
                sys: RotorSystem::assemble(model)?,
                model: boxed,
            },
        })
    }

    /// Reads, validates and assembles a model file.
    pub fn from_file(path: impl AsRef<std::path::Path>) -> Result<Rotor> {
        Rotor::assemble(&Model::from_file(path)?)
    }

    /// The model the rotor was assembled from.
    pub fn model(&self) -> &Model {
        match self {
            Rotor::Fe { model, .. }
            | Rotor::BladedFe { model, .. }
            | Rotor::Lumped { model, .. } => model,
        }
    }

    /// Human name of the form, as `check` prints it.
    pub fn form_name(&self) -> &'static str {
        match self {
            Rotor::Fe { .. } => "finite-element rotor",
            Rotor::BladedFe { .. } => "finite-element rotor with blade rows",
            Rotor::Lumped { .. } => "lumped blade-rotor-bearing model",
        }
    }

    /// The rotor has blades (Coleman/Floquet analyses, rotating-frame coordinates).
    pub fn is_bladed(&self) -> bool {
        !matches!(self, Rotor::Fe { .. })
    }

    /// The finite-element system, when the rotor has one.
    pub fn fe(&self) -> Option<&RotorSystem> {
        match self {
            Rotor::Fe { sys, .. } | Rotor::BladedFe { sys, .. } => Some(sys),
            Rotor::Lumped { .. } => None,
        }
    }

    /// The finite-element system for an analysis that only finite-element rotors have
    /// (`analysis` names it in the error of a lumped model).
    pub fn fe_for(&self, analysis: &str) -> Result<&RotorSystem> {
        self.fe().ok_or_else(|| {
            Error::Argument(format!(
                "{analysis}: needs a finite-element rotor; '{}' is the lumped blade-rotor-bearing \
                 model (stations 1-3): use modal, campbell or transient on it",
                self.model().name
            ))
        })
    }

    /// The finite-element system for an analysis of a time-invariant rotor (harmonic
    /// balance): a rotor with blades is time-periodic in the fixed frame and is refused,
    /// naming its form.
    pub fn time_invariant_fe_for(&self, analysis: &str) -> Result<&RotorSystem> {
        if self.is_bladed() {
            return Err(Error::Argument(format!(
                "{analysis} takes finite-element rotors without blade rows for now ('{}' is a \
                 {}, time-periodic in the fixed frame; use `rotordyn sweep` or `transient`)",
                self.model().name,
                self.form_name()
            )));
        }
        self.fe_for(analysis)
    }

    /// The rotor has modes far stiffer than its motion (blades, the ring modes of flexible
    /// disks), which an explicit integrator would have to resolve.
    pub fn has_stiff_modes(&self) -> bool {
        self.is_bladed() || !self.model().flexible_disks.is_empty()
    }

    /// What an analysis of the finite-element system alone leaves out of this rotor (empty
    /// for a rotor without blades).
    pub fn fe_only_warnings(&self, analysis: &str) -> Vec<String> {
        match self {
            Rotor::BladedFe { model, .. } => vec![format!(
                "{analysis}: the {} blade row(s) are left out (this analysis sees the \
                 finite-element rotor only; modal, campbell and transient include the blades)",
                model.blades.len()
            )],
            _ => vec![],
        }
    }

    /// The bladed system at `speed` (rad/s), or None for a rotor without blades.
    pub fn bladed_at(&self, speed: f64) -> Result<Option<BladedSystem>> {
        Ok(match self {
            Rotor::Fe { .. } => None,
            Rotor::BladedFe { model, sys } => Some(BladedSystem::from_model(model, sys, speed)?),
            Rotor::Lumped { sys, .. } => Some(sys.clone()),
        })
    }

    /// Number of coordinates a transient integrates (blades included).
    pub fn n_dofs(&self) -> Result<usize> {
        Ok(match self {
            Rotor::Fe { sys, .. } => sys.n(),
            Rotor::BladedFe { .. } => self.bladed_at(0.0)?.map_or(0, |b| b.n()),
            Rotor::Lumped { sys, .. } => sys.n(),
        })
    }

    /// Every nonlinear element of the model on the coordinates of the system a transient
    /// integrates (`bladed`: the bladed system of a bladed rotor, needed for blade rubs).
    pub fn nonlinear_elements(
        &self,
        bladed: Option<&BladedSystem>,
    ) -> Result<Vec<Box<dyn NonlinearElement>>> {
        match self {
            Rotor::Fe { model, sys } => build_nonlinear(model, sys),
            Rotor::BladedFe { model, sys } => {
                let mut nl = build_nonlinear(model, sys)?;
                let owned;
                let b = match bladed {
                    Some(b) => b,
                    None => {
                        owned = BladedSystem::from_model(model, sys, 0.0)?;
                        &owned
                    }
                };
                nl.extend(build_model_blade_rubs(model, b)?);
                Ok(nl)
            }
            Rotor::Lumped { model, sys } => build_lumped_nonlinear(model, bladed.unwrap_or(sys)),
        }
    }

    /// Global coordinate of `dof` at `node` (a shaft node, or a lumped station 1–3: x, y at
    /// each, rz at the disk, station 2).
    pub fn coordinate(&self, node: usize, dof: Dof) -> Result<usize> {
        match self {
            Rotor::Fe { sys, .. } | Rotor::BladedFe { sys, .. } => {
                sys.dofs.get(node, dof).ok_or_else(|| {
                    let n = sys.dofs.n_nodes();
                    let why = if node >= n {
                        format!("the rotor has nodes 0..{}", n.saturating_sub(1))
                    } else {
                        "the node has no such DOF (its group is switched off, or it is a \
                         support node with x, y only)"
                            .to_string()
                    };
                    Error::Argument(format!("node {node} {}: {why}", dof.name()))
                })
            }
            Rotor::Lumped { .. } => match (node, dof) {
                (1..=3, Dof::X) => Ok(LUMPED_PAIRS[node - 1].0),
                (1..=3, Dof::Y) => Ok(LUMPED_PAIRS[node - 1].1),
                (2, Dof::Rz) => Ok(LUMPED_PHI),
                _ => Err(Error::Argument(format!(
                    "station {node} {}: the lumped model has x, y at stations 1 (bearing), \
                     2 (disk), 3 (bearing) and rz at station 2",
                    dof.name()
                ))),
            },
        }
    }

    /// Name of a node or station, e.g. `node 3` or `station 2 (disk)`.
    pub fn node_label(&self, node: usize) -> String {
        match self {
            Rotor::Lumped { .. } => {
                match node.checked_sub(1).and_then(|i| LUMPED_STATIONS.get(i)) {
                    Some(s) => s.to_string(),
                    None => format!("station {node}"),
                }
            }
            _ => format!("node {node}"),
        }
    }

    /// The x, y coordinates of `node` as a channel recorded at columns `column`, `column + 1`.
    pub fn channel(&self, node: usize, column: usize) -> Result<Channel> {
        let lateral = self
            .coordinate(node, Dof::X)
            .and_then(|x| Ok((x, self.coordinate(node, Dof::Y)?)));
        if let Err(e) = lateral {
            return Err(Error::Argument(format!("channel: {e}")));
        }
        Ok(Channel {
            label: self.node_label(node),
            node,
            x: column,
            y: column + 1,
        })
    }

    /// Nodes recorded when none are asked for: every shaft node, or the three lumped stations.
    pub fn default_nodes(&self) -> Vec<usize> {
        match self {
            Rotor::Fe { sys, .. } | Rotor::BladedFe { sys, .. } => {
                (0..sys.dofs.n_shaft_nodes()).collect()
            }
            Rotor::Lumped { .. } => vec![1, 2, 3],
        }
    }

    /// What `rotordyn check` prints.
    pub fn summary(&self) -> Result<RotorSummary> {
        let model = self.model();
        let nonlinear = self
            .nonlinear_elements(None)?
            .iter()
            .map(|e| e.label().to_string())
            .collect();
        Ok(match self {
            Rotor::Lumped { sys, .. } => {
                let l = model
                    .lumped
                    .as_ref()
                    .expect("a lumped rotor has a lumped model");
                let blade_mass: f64 = sys
                    .stages
                    .iter()
                    .flat_map(|s| &s.blades)
                    .map(|b| b.mass)
                    .sum();
                RotorSummary {
                    name: model.name.clone(),
                    form: self.form_name().into(),
                    shaft_elements: None,
                    shaft_nodes: None,
                    support_nodes: None,
                    disks: None,
                    point_masses: None,
                    bearings: None,
                    drives: vec![],
                    rotor_coordinates: Some(sys.n_rotor()),
                    blades: Some(sys.stages.iter().map(|s| s.blades.len()).sum()),
                    dofs: sys.n(),
                    length_m: None,
                    total_mass_kg: l.m1 + l.m2 + l.m3 + blade_mass,
                    nonlinear_elements: nonlinear,
                    warnings: model.plausibility_warnings(),
                }
            }
            Rotor::Fe { sys, .. } | Rotor::BladedFe { sys, .. } => {
                let bladed = self.bladed_at(0.0)?;
                let blade_mass: f64 = bladed
                    .iter()
                    .flat_map(|b| &b.stages)
                    .flat_map(|s| &s.blades)
                    .map(|b| b.mass)
                    .sum();
                RotorSummary {
                    name: model.name.clone(),
                    form: self.form_name().into(),
                    shaft_elements: Some(model.shaft.len()),
                    shaft_nodes: Some(model.n_shaft_nodes()),
                    support_nodes: Some(model.support_nodes()),
                    disks: Some(model.disks.len()),
                    point_masses: Some(model.point_masses.len()),
                    bearings: Some(model.bearings.len()),
                    drives: model.drives.iter().map(|d| d.tag.clone()).collect(),
                    rotor_coordinates: bladed.as_ref().map(|b| b.n_rotor()),
                    blades: bladed
                        .as_ref()
                        .map(|b| b.stages.iter().map(|s| s.blades.len()).sum()),
                    dofs: bladed.as_ref().map_or(sys.n(), |b| b.n()),
                    length_m: Some(model.node_positions().last().copied().unwrap_or(0.0)),
                    total_mass_kg: model.total_mass() + blade_mass,
                    nonlinear_elements: nonlinear,
                    warnings: model.plausibility_warnings(),
                }
            }
        })
    }
}
