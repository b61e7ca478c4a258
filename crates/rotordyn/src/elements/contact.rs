//! Penalty normal force shared by the contact models (SFD housing, rub, blade tip).

use serde::Serialize;

/// Default depth over which contact damping ramps in, m (keeps the force continuous).
pub const DEFAULT_DAMPING_DEPTH: f64 = 1e-6;

/// Penalty contact law F_N = max(0, k·pen + c·ṗen·min(1, pen/depth)) for pen > 0, else 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Penalty {
    /// Contact stiffness k, N/m.
    pub stiffness: f64,
    /// Contact damping c, N·s/m.
    pub damping: f64,
    /// Penetration over which the damping ramps from 0 to c, m (0: no ramp).
    pub depth: f64,
}

impl Penalty {
    /// Normal force and its derivatives (F_N, ∂F_N/∂pen, ∂F_N/∂ṗen); zero when separated.
    #[inline]
    pub fn normal(&self, pen: f64, pen_dot: f64) -> (f64, f64, f64) {
        if !(pen > 0.0) {
            return (0.0, 0.0, 0.0);
        }
        let (ramp, dramp) = if self.depth > 0.0 && pen < self.depth {
            (pen / self.depth, 1.0 / self.depth)
        } else {
            (1.0, 0.0)
        };
        let f = self.stiffness * pen + self.damping * pen_dot * ramp;
        if !(f > 0.0) {
            return (0.0, 0.0, 0.0);
        }
        (
            f,
            self.stiffness + self.damping * pen_dot * dramp,
            self.damping * ramp,
        )
    }

    /// Stored elastic energy k·pen²/2 for pen > 0, J.
    #[inline]
    pub fn energy(&self, pen: f64) -> f64 {
        if pen > 0.0 {
            0.5 * self.stiffness * pen * pen
        } else {
            0.0
        }
    }
}

/// Regularised sign tanh(v / v_eps) and its derivative (v_eps ≤ 0: the exact sign, slope 0).
#[inline]
pub fn smooth_sign(v: f64, v_eps: f64) -> (f64, f64) {
    if v_eps > 0.0 {
        let s = (v / v_eps).tanh();
        (s, (1.0 - s * s) / v_eps)
    } else if v > 0.0 {
        (1.0, 0.0)
    } else if v < 0.0 {
        (-1.0, 0.0)
    } else {
        (0.0, 0.0)
    }
}
