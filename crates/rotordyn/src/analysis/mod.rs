//! Analyses: each takes an assembled [`crate::assembly::RotorSystem`] and returns typed results.

pub mod campbell;
pub mod modal;
pub mod solver;
pub mod ucs;

pub use campbell::{campbell, CampbellOptions, CampbellResult, CriticalSpeed};
pub use modal::{modal, ModalOptions, ModalResult, Mode, ModeKind, Whirl};
pub use ucs::{ucs, UcsOptions, UcsResult};
