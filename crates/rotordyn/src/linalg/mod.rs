//! Linear-algebra kernels used by the analyses.

pub mod eig;
