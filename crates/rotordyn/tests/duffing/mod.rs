//! NLvib's Duffing oscillator μ q̈ + c q̇ + κ q + γ q³ = P cos Ωt, shared by the harmonic-balance
//! tests.
#![allow(dead_code)]

use rotordyn::analysis::hb::DenseSystem;
use rotordyn::elements::cubic_spring::{CubicLaw, CubicSpring, CubicSpringParams};

pub const MU: f64 = 1.0;
pub const C: f64 = 0.05;
pub const KAPPA: f64 = 1.0;
pub const GAMMA: f64 = 0.1;
pub const P: f64 = 0.18;

/// The oscillator as a dense harmonic-balance system.
pub fn duffing() -> DenseSystem {
    DenseSystem::oscillator(MU, C, KAPPA)
        .with_element(Box::new(CubicSpring::new(
            "cubic",
            CubicLaw::Axis,
            &[0],
            CubicSpringParams {
                k1: 0.0,
                k2: 0.0,
                k3: GAMMA,
            },
        )))
        .with_force(0, P, 1.0, 0.0, 0)
}
