//! Settings the integrators share: step-size control ([`StepControl`]) and the Newton
//! iterations of the implicit methods ([`NewtonControl`]).

use serde::Serialize;

use crate::error::{Error, Result};

/// Step-size control of every integrator: tolerances, step limits, blow-up limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepControl {
    /// Relative tolerance of the local error estimate.
    pub rtol: f64,
    /// Absolute tolerance on displacements (m or rad).
    pub atol: f64,
    /// Absolute tolerance on velocities (m/s or rad/s).
    pub atol_v: f64,
    /// First step, s (`None`: chosen by the integrator).
    pub h0: Option<f64>,
    /// Smallest step before the run is declared diverged, s.
    pub h_min: f64,
    /// Largest step, s.
    pub h_max: f64,
    /// Most steps (accepted + rejected) before giving up.
    pub max_steps: usize,
    /// Blow-up limit on |q_i| (m or rad).
    pub q_limit: f64,
    /// Fixed step, s: no error control (for convergence studies).
    pub fixed_step: Option<f64>,
}

impl Default for StepControl {
    fn default() -> Self {
        StepControl {
            rtol: 1e-6,
            atol: 1e-9,
            atol_v: 1e-6,
            h0: None,
            h_min: 1e-14,
            h_max: f64::INFINITY,
            max_steps: 10_000_000,
            q_limit: 1.0,
            fixed_step: None,
        }
    }
}

impl StepControl {
    /// Checks the settings for `method`: an argument error names the field and its value.
    pub fn check(&self, method: &str) -> Result<()> {
        for (name, v) in [
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("atol_v", self.atol_v),
            ("h_min", self.h_min),
            ("q_limit", self.q_limit),
        ] {
            positive(method, name, v)?;
        }
        if !(self.h_max > 0.0) {
            return Err(Error::Argument(format!(
                "{method}: h_max = {}: must be > 0",
                self.h_max
            )));
        }
        for (name, v) in [("h0", self.h0), ("fixed_step", self.fixed_step)] {
            if let Some(h) = v {
                positive(method, name, h)?;
            }
        }
        Ok(())
    }
}

/// Newton iterations of the implicit integrators (HHT-α, SDIRK).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NewtonControl {
    /// Iterations allowed per attempt (HHT-α: per step; SDIRK: per stage and matrix).
    pub max_iter: usize,
    /// Stopping test: the scaled correction (in units of the tolerances), or the error left
    /// after it as estimated from the contraction rate, below this.
    pub tol: f64,
}

impl NewtonControl {
    /// The HHT-α default: 8 iterations, tolerance 1e-3.
    pub const HHT: NewtonControl = NewtonControl {
        max_iter: 8,
        tol: 1e-3,
    };
    /// The SDIRK default: 7 iterations, tolerance 0.1 (the stage error is controlled by
    /// the embedded estimate, so the iteration may stop early).
    pub const SDIRK: NewtonControl = NewtonControl {
        max_iter: 7,
        tol: 0.1,
    };

    /// Checks the settings for `method`.
    pub fn check(&self, method: &str) -> Result<()> {
        positive(method, "newton tol", self.tol)?;
        if self.max_iter == 0 {
            return Err(Error::Argument(format!(
                "{method}: newton max_iter must be ≥ 1"
            )));
        }
        Ok(())
    }
}

/// `Ok` when `v` is finite and > 0, else an argument error naming `method` and `name`.
pub(crate) fn positive(method: &str, name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::Argument(format!(
            "{method}: {name} = {v}: must be a finite number > 0"
        )))
    }
}
