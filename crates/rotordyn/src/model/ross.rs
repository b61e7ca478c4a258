//! Reader for the TOML files ROSS writes with `Rotor.save`.

use super::Model;
use crate::error::{Error, Result};

/// True when the text has the section names ROSS writes.
pub fn looks_like_ross(text: &str) -> bool {
    text.lines().any(|l| l.trim_start().starts_with("[ShaftElement"))
}

/// Parses a ROSS rotor file (not yet validated).
pub fn parse(_text: &str, origin: &str) -> Result<Model> {
    Err(Error::Parse {
        path: origin.to_string(),
        message: "ROSS files are not supported yet".into(),
    })
}
