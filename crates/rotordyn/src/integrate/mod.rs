//! Time integration of second-order mechanical systems M(t, q) q̈ = F(t, q, q̇).
//!
//! Systems implement [`SecondOrderSystem`]; the integrators (adaptive explicit Runge–Kutta,
//! implicit HHT-α and L-stable 4th-order SDIRK with Newton iterations) only see that trait,
//! so the finite-element rotor with nonlinear elements and the bladed (time-periodic)
//! systems share them.

use crate::error::Result;

mod control;
mod speed;
pub use control::{NewtonControl, StepControl};
pub use speed::{Piecewise, Segment, SpeedProfile, MAX_SEGMENTS};
pub mod bladed;
pub mod dopri;
pub mod fe_system;
pub mod hht;
pub mod reduction;
pub mod result;
pub mod sdirk;
pub mod static_newton;
pub use dopri::{dopri5, DopriOptions};
pub use fe_system::{FeOptions, FeTransient, HarmonicForce};
pub use hht::{hht, HhtOptions};
pub use reduction::{required_dofs, CraigBampton};
pub use result::{OutputSpec, Stats, TransientResult};
pub use sdirk::{sdirk, SdirkOptions, SdirkScheme};

/// An integration method with its settings ([`DopriOptions`], [`HhtOptions`],
/// [`SdirkOptions`]): integrates any [`SecondOrderSystem`] from a state over output times.
pub trait Integrator {
    /// Short name: `dopri5`, `hht-alpha`, `sdirk`.
    fn name(&self) -> &'static str;
    /// The step-size control (tolerances, step limits).
    fn step_control(&self) -> &StepControl;
    /// Integrates `sys` from `t0`, state (`q0`, `v0`), sampling the solution at `out.times`.
    fn integrate(
        &self,
        sys: &mut dyn SecondOrderSystem,
        t0: f64,
        q0: &[f64],
        v0: &[f64],
        out: &OutputSpec,
    ) -> Result<TransientResult>;
}

macro_rules! integrator {
    ($opts:ty, $name:literal, $f:ident) => {
        impl Integrator for $opts {
            fn name(&self) -> &'static str {
                $name
            }
            fn step_control(&self) -> &StepControl {
                &self.step
            }
            fn integrate(
                &self,
                sys: &mut dyn SecondOrderSystem,
                t0: f64,
                q0: &[f64],
                v0: &[f64],
                out: &OutputSpec,
            ) -> Result<TransientResult> {
                $f(sys, t0, q0, v0, out, self)
            }
        }
    };
}
integrator!(DopriOptions, "dopri5", dopri5);
integrator!(HhtOptions, "hht-alpha", hht);
integrator!(SdirkOptions, "sdirk", sdirk);

/// A second-order system to integrate: residual r(t, q, v, a) = M a − F(t, q, v).
///
/// Methods take `&mut self` so implementations can keep work buffers and factorisations.
pub trait SecondOrderSystem {
    /// Number of generalised coordinates.
    fn dim(&self) -> usize;
    /// Acceleration a = M⁻¹ F(t, q, v) (explicit integrators).
    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<()>;
    /// Residual r = M a − F(t, q, v) (implicit integrators; zero on the solution).
    fn residual(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()>;
    /// Factorises S = ca ∂r/∂a + cv ∂r/∂v + cq ∂r/∂q at (t, q, v, a) for [`Self::solve_newton`].
    #[allow(clippy::too_many_arguments)]
    fn factor_newton(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        ca: f64,
        cv: f64,
        cq: f64,
    ) -> Result<()>;
    /// Solves S x = b in place with the last factorisation.
    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()>;
    /// Human-readable name of coordinate `i` for messages, e.g. `node 3 x`.
    fn dof_name(&self, i: usize) -> String;
    /// Lagged forces: with `Some((t, q, v))`, evaluates the nonlinear forces at that state and
    /// holds them fixed in the following residuals, leaving their Jacobians out of the Newton
    /// matrix, which the system then keeps current (refactored when its linear part changed),
    /// so that one Newton solve solves a step; with `None`, forces follow the state again.
    /// Returns false (and changes nothing) when the system has no separate nonlinear forces,
    /// as by default.
    fn lag_nonlinear(&mut self, _at: Option<(f64, &[f64], &[f64])>) -> Result<bool> {
        Ok(false)
    }
}
