//! Loads on a rotor: unbalances, harmonic forces, static loads and gravity (model layer; the
//! analyses and integrators apply them).

use serde::Serialize;

use super::dof::Dof;

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// A static force and moment at a node.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct StaticLoad {
    /// Node index (shaft node, or support node for forces only).
    pub node: usize,
    /// Force along x, N.
    pub fx: f64,
    /// Force along y, N.
    pub fy: f64,
    /// Moment about x (work-conjugate to rx), N·m.
    pub mx: f64,
    /// Moment about y (work-conjugate to ry), N·m.
    pub my: f64,
}

/// A point unbalance rotating with the shaft.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Unbalance {
    /// Node it sits at.
    pub node: usize,
    /// Mass times eccentricity, kg·m.
    pub magnitude_kg_m: f64,
    /// Angular position at t = 0 from x toward y, degrees.
    pub phase_deg: f64,
}

/// A harmonic force F = A cos(ω t + φ) on one DOF of a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicForce {
    /// Node it acts on.
    pub node: usize,
    /// Which DOF of the node (force for x, y, z; moment for rx, ry, rz).
    pub dof: Dof,
    /// Amplitude A, N or N·m (0-peak).
    pub amplitude: f64,
    /// Angular frequency ω, rad/s.
    pub frequency_rad_s: f64,
    /// Phase φ, degrees.
    pub phase_deg: f64,
}
