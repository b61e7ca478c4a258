//! Linear-algebra kernels used by the analyses.

pub mod band;
pub mod eig;
pub mod krylov;
pub mod reduced;
