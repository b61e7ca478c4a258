//! Assembly: degree-of-freedom map and global matrices of a model.

pub mod bladed;
pub mod bladed_build;
mod dofs;
mod flexible;
pub mod nonlinear_build;
mod system;

pub use dofs::{Dof, DofGroup, DofMap, FlexibleRange};
pub use system::{RotorSystem, SystemMatrices};
