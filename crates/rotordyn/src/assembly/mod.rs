//! Assembly: degree-of-freedom map and global matrices of a model.

mod dofs;
mod system;

pub use dofs::{Dof, DofGroup, DofMap};
pub use system::{RotorSystem, SystemMatrices};
