//! Assembly: degree-of-freedom map and global matrices of a model.

pub mod bladed;
mod dofs;
mod system;

pub use dofs::{Dof, DofGroup, DofMap};
pub use system::{RotorSystem, SystemMatrices};
