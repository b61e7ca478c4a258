//! Value checks shared by the model readers: errors name the location, field and value.

use crate::error::{Error, Result};

pub(super) fn positive(loc: &str, field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            loc,
            field,
            v,
            "must be a positive finite number",
        ))
    }
}

pub(super) fn non_negative(loc: &str, field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            loc,
            field,
            v,
            "must be zero or a positive finite number",
        ))
    }
}

pub(super) fn finite(loc: &str, field: &str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(loc, field, v, "must be a finite number"))
    }
}
