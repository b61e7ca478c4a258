//! Error type shared by the library.

use std::path::PathBuf;

/// Every failure the library reports: bad input, failed numerics or I/O.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A model file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A model file is not valid TOML or has the wrong shape.
    #[error("{path}: {message}")]
    Parse {
        /// The file (or `<string>` for in-memory text).
        path: String,
        /// What is wrong, with line information where available.
        message: String,
    },
    /// A value in the model is out of its allowed range or refers to something missing.
    #[error("{location}: {field} = {value}: {allowed}")]
    Invalid {
        /// File and element, e.g. `rotor.toml: shaft section 3`.
        location: String,
        /// The offending field.
        field: String,
        /// The value found.
        value: String,
        /// What is allowed instead.
        allowed: String,
    },
    /// An argument to an analysis is out of range.
    #[error("{0}")]
    Argument(String),
    /// A numerical method failed.
    #[error("numerical failure: {0}")]
    Numerical(String),
    /// A time integration blew up or produced NaN.
    #[error("simulation diverged at t = {time:.6e} s: {dof} = {value:e} ({reason})")]
    Diverged {
        /// Time of the failure, s.
        time: f64,
        /// The coordinate that blew up, e.g. `node 3 x`.
        dof: String,
        /// Its value (NaN, infinite, or beyond the limit).
        value: f64,
        /// Why the run stopped.
        reason: String,
    },
}

/// Result alias for the library.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Builds an [`Error::Invalid`].
    pub fn invalid(
        location: impl Into<String>,
        field: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Error::Invalid {
            location: location.into(),
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// A number as a message shows it: plain when moderate, in exponent form when very large or
/// small (`1e308`, not 309 digits).
pub fn show_number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() >= 1e7 || v.abs() < 1e-4) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}
