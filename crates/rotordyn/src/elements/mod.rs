//! Elements: each computes its own matrices in a local degree-of-freedom ordering.
//!
//! Local node ordering is `[x, y, z, rx, ry, rz]` (see [`crate::assembly::Dof`]); two-node
//! elements stack two such blocks.

pub mod ball_bearing;
pub mod bearing;
pub mod blade;
pub mod blade_rub;
pub mod contact;
pub mod cubic_spring;
pub mod disk;
pub mod drive;
pub mod flexible_disk;
pub mod nonlinear;
pub mod quadrature;
pub mod rub;
pub mod section;
pub mod sfd;
pub mod shaft;
pub mod shaft_spec;

/// A dense 12×12 element matrix in local ordering (two nodes × six DOFs).
pub type Mat12 = [[f64; 12]; 12];

/// A 12×12 zero matrix.
pub fn zero12() -> Mat12 {
    [[0.0; 12]; 12]
}
