//! Assembly: degree-of-freedom map, the linear-element interface and global matrices of a
//! model.

pub mod bladed;
pub mod bladed_build;
mod dofs;
mod element;
mod flexible;
mod lazy_dense;
mod linear;
pub mod nonlinear_build;
mod rotor;
mod system;

pub use dofs::{Dof, DofGroup, DofMap, FlexibleRange};
pub use element::{LinearElement, Part, Sink};
pub use flexible::FlexibleDiskElement;
pub use lazy_dense::LazyDense;
pub use linear::model_elements;
pub use rotor::{Channel, Rotor, RotorSummary};
pub use system::{RotorSystem, SystemMatrices};
