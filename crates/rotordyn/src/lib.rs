//! rotordyn: dynamics of rotating machinery.
//!
//! One model → one assembled system → many analyses:
//! [`model::Model`] (files, validation, units) → [`assembly::RotorSystem`] (global matrices and
//! DOF map) → [`analysis`] (modal, Campbell, undamped critical speed map), whose typed results
//! [`output`] turns into tables, JSON, CSV and SVG plots.
//!
//! ```
//! use rotordyn::{analysis, assembly::RotorSystem, model::examples};
//! let model = examples::friswell_5_9_1(6);
//! let sys = RotorSystem::assemble(&model).unwrap();
//! let modes = analysis::modal(&sys, &Default::default()).unwrap(); // at standstill
//! let first = modes.flexible().next().unwrap();
//! assert!((first.natural_frequency_rad_s - 86.66).abs() < 0.01);
//! ```

pub mod analysis;
pub mod assembly;
pub mod elements;
pub mod error;
pub mod integrate;
pub mod linalg;
pub mod model;
pub mod output;
pub mod units;

pub use error::{Error, Result};
