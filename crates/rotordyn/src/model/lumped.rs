//! The seed paper's lumped blade–rotor–bearing model (model layer, no solver code).

use serde::{Deserialize, Serialize};

use crate::error::Result;

/// The `[lumped]` table as written in a native model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LumpedIn {}

/// A validated lumped model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LumpedModel {}

/// Converts the `[lumped]` table of `origin`.
pub fn parse(_l: &LumpedIn, _origin: &str) -> Result<LumpedModel> {
    Ok(LumpedModel {})
}
