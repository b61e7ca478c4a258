//! Analyses: each takes an assembled [`crate::assembly::RotorSystem`] and returns typed results.

pub mod api684;
mod band_cache;
pub mod blade_alone;
mod bladed_modal;
pub mod campbell;
pub mod coleman;
pub mod disk_modal;
pub mod floquet;
pub mod hb;
pub mod modal;
pub mod progress;
mod reduced_cache;
pub mod signal;
pub mod solver;
pub mod stability;
pub mod static_load;
/// The nonlinear static solver (it lives with the integrators, whose gravity start uses it).
pub use crate::integrate::static_newton;
pub mod sweep;
pub mod transient;
pub mod ucs;
pub mod unbalance;
pub mod whirl;

pub use progress::Progress;

pub use campbell::{
    campbell, CampbellOptions, CampbellResult, CampbellSystem, CriticalSpeed, Track,
};
pub use modal::{modal, ModalOptions, ModalResult, ModalSystem, Mode, ModeKind, Whirl};
pub use ucs::{ucs, UcsMap, UcsOptions, UcsResult};
