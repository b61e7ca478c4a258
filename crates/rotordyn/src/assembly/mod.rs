//! Assembly: degree-of-freedom map and global matrices of a model.

pub mod bladed;
pub mod bladed_build;
mod dofs;
mod flexible;
mod lazy_dense;
pub mod nonlinear_build;
mod rotor;
mod system;

pub use dofs::{Dof, DofGroup, DofMap, FlexibleRange};
pub use lazy_dense::LazyDense;
pub use rotor::{Channel, Rotor, RotorSummary};
pub use system::{RotorSystem, SystemMatrices};
