//! Value checks shared by the model readers: errors name the location, field and value.

use crate::error::{Error, Result};

/// Largest magnitude of any number in a model file: far above any physical value (ROSS's
/// "rigid" supports are 1e20 N/m) and far enough below f64's 1.8e308 that products of a few
/// model values (K/M, ω² M, row sums of the balanced state matrix) stay finite.
pub const MAX_MAGNITUDE: f64 = 1e30;
/// Smallest positive value of a positive field (the reciprocal bound of [`MAX_MAGNITUDE`]).
pub const MIN_POSITIVE: f64 = 1e-30;

pub(super) fn positive(loc: &str, field: &str, v: f64) -> Result<()> {
    if v.is_finite() && (MIN_POSITIVE..=MAX_MAGNITUDE).contains(&v) {
        Ok(())
    } else {
        Err(Error::invalid(
            loc,
            field,
            crate::error::show_number(v),
            "must be a positive finite number from 1e-30 to 1e30",
        ))
    }
}

pub(super) fn non_negative(loc: &str, field: &str, v: f64) -> Result<()> {
    if v == 0.0 || (v.is_finite() && (MIN_POSITIVE..=MAX_MAGNITUDE).contains(&v)) {
        Ok(())
    } else {
        Err(Error::invalid(
            loc,
            field,
            crate::error::show_number(v),
            "must be zero or a positive finite number from 1e-30 to 1e30",
        ))
    }
}

pub(super) fn finite(loc: &str, field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v.abs() <= MAX_MAGNITUDE {
        Ok(())
    } else {
        Err(Error::invalid(
            loc,
            field,
            crate::error::show_number(v),
            "must be a finite number of size at most 1e30",
        ))
    }
}
