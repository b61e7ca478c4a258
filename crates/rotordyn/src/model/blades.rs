//! Blade stages on disk nodes of the finite-element rotor (model layer, no solver code).

use serde::{Deserialize, Serialize};

use crate::error::Result;

/// A `[[blades]]` table as written in a native model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeSetIn {}

/// A validated row of blades on one node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BladeSet {}

/// Converts the `[[blades]]` tables of `origin`.
pub fn parse_sets(_sets: &[BladeSetIn], _origin: &str) -> Result<Vec<BladeSet>> {
    Ok(vec![])
}
