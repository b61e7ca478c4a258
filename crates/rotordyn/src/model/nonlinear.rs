//! Nonlinear elements of a model: squeeze-film dampers, rub, ball bearings (model layer).

use serde::{Deserialize, Serialize};

use crate::error::Result;

/// A `[[sfd]]` table as written in a native model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SfdIn {}

/// A `[[rub]]` table (rotor–stator rub at a node).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RubIn {}

/// A `[[ball_bearing]]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallBearingIn {}

/// A `[[blade_rub]]` table (blade-tip/casing rub on a blade stage).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeRubIn {}

/// The nonlinear tables of a native model file, gathered.
#[derive(Debug, Clone, Default)]
pub struct NonlinearIn {
    /// `[[sfd]]` tables.
    pub sfd: Vec<SfdIn>,
    /// `[[rub]]` tables.
    pub rub: Vec<RubIn>,
    /// `[[ball_bearing]]` tables.
    pub ball_bearing: Vec<BallBearingIn>,
    /// `[[blade_rub]]` tables.
    pub blade_rub: Vec<BladeRubIn>,
}

/// The validated nonlinear elements of a model.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct NonlinearSpecs {}

impl NonlinearSpecs {
    /// True when the model has no nonlinear element.
    pub fn is_empty(&self) -> bool {
        true
    }
}

/// Converts the nonlinear tables of `origin`.
pub fn parse(_n: &NonlinearIn, _origin: &str) -> Result<NonlinearSpecs> {
    Ok(NonlinearSpecs {})
}
