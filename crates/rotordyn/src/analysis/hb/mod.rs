//! Periodic responses by harmonic balance, their continuation in the speed or in a model
//! parameter, their stability by Hill's method and the bifurcations along a branch.
//!
//! The response is sought as q(t) = a₀ + Σ_{k=1..H} a_k cos kωt + b_k sin kωt with base
//! frequency ω = Ω/ν (ν = 1, 2, 3, …: period-ν orbits are solutions too). The linear part is
//! condensed exactly onto the DOFs of the nonlinear elements, harmonic by harmonic, through
//! the banded dynamic stiffness ([`condense`]); the nonlinear forces and their Jacobians are
//! evaluated by alternating frequency–time with a real FFT ([`aft`]); Newton's method solves
//! the condensed residual, pseudo-arclength continuation follows a branch through folds,
//! Hill's method gives the Floquet multipliers and test functions locate folds, branch
//! points, period doublings and Neimark–Sacker points. Theory:
//! docs/theory/harmonic-balance.md.
//!
//! Systems implement [`HbSystem`]: the finite-element rotor ([`FeHb`]) and small dense test
//! systems ([`DenseSystem`]).

mod aft;
mod condense;
mod continuation;
mod dense;
mod fe;
mod hill;
mod post;
mod problem;
mod residual;
mod switch;
mod system;

pub use continuation::{Bifurcation, BifurcationKind, Branch, ContinuationOptions, HbPoint};
pub use fe::{FeExcitation, FeHb, HbForce};
pub use hill::Stability;
pub use post::OrbitSummary;
pub use switch::{doubled_options, embed_doubled, switch_period_doubling};
pub use system::{DenseForce, DenseSystem, Excitation, HbSystem, LinearMatrices, OrbitPoint};

use crate::error::{Error, Result};

/// Options of the harmonic balance.
#[derive(Debug, Clone, PartialEq)]
pub struct HbOptions {
    /// Number of harmonics H of the base frequency (≥ 1).
    pub harmonics: usize,
    /// ν: the base frequency is Ω/ν (1 = synchronous, 2 = period-2 orbits, …).
    pub subharmonic: usize,
    /// Time samples N per period of the AFT (≥ 2H+1); `None`: the power of two ≥ 4H+1 and
    /// ≥ 16 (alias-free for cubic forces).
    pub samples: Option<usize>,
    /// Newton tolerance on ‖R‖∞ relative to the force scale.
    pub tolerance: f64,
    /// Newton iterations per solve.
    pub max_iterations: usize,
    /// Compute the Floquet multipliers (Hill's method) at every point.
    pub stability: bool,
    /// Fixed-interface modes of the stability model beside the nonlinear DOFs (all DOFs when
    /// the system has no more).
    pub stability_modes: usize,
    /// Harmonics of the Hill matrix (`None`: H). More than H represents the perturbations
    /// better (their Floquet exponents converge more slowly than the solution); the
    /// element Jacobians are sampled from the H-harmonic solution.
    pub stability_harmonics: Option<usize>,
}

impl Default for HbOptions {
    fn default() -> Self {
        HbOptions {
            harmonics: 5,
            subharmonic: 1,
            samples: None,
            tolerance: 1e-10,
            max_iterations: 25,
            stability: true,
            stability_modes: 8,
            stability_harmonics: None,
        }
    }
}

impl HbOptions {
    /// The number of AFT samples used.
    pub fn samples(&self) -> usize {
        self.samples
            .unwrap_or_else(|| (4 * self.harmonics + 1).max(16).next_power_of_two())
    }

    /// Harmonics of the Hill matrix.
    pub fn hill_harmonics(&self) -> usize {
        self.stability_harmonics
            .unwrap_or(self.harmonics)
            .max(self.harmonics)
    }

    /// Checks the values.
    pub fn check(&self) -> Result<()> {
        if self
            .stability_harmonics
            .is_some_and(|s| s < self.harmonics || s > 1000)
        {
            return Err(Error::Argument(format!(
                "harmonic balance: {:?} Hill harmonics: need H = {} to 1000",
                self.stability_harmonics, self.harmonics
            )));
        }
        if self.harmonics == 0 || self.harmonics > 1000 {
            return Err(Error::Argument(format!(
                "harmonic balance: {} harmonics: need 1 to 1000",
                self.harmonics
            )));
        }
        if self.subharmonic == 0 || self.subharmonic > 64 {
            return Err(Error::Argument(format!(
                "harmonic balance: subharmonic ν = {}: need 1 to 64 (base frequency Ω/ν)",
                self.subharmonic
            )));
        }
        let n = self.samples();
        if n < 2 * self.harmonics + 1 {
            return Err(Error::Argument(format!(
                "harmonic balance: {n} samples per period for {} harmonics: need at least 2H+1 = {}",
                self.harmonics,
                2 * self.harmonics + 1
            )));
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance < 1.0) {
            return Err(Error::Argument(format!(
                "harmonic balance: tolerance {}: need a number in (0, 1)",
                self.tolerance
            )));
        }
        if self.max_iterations == 0 {
            return Err(Error::Argument(
                "harmonic balance: need at least one Newton iteration".into(),
            ));
        }
        Ok(())
    }
}

/// The periodic solution at one speed by Newton's method from `guess` (harmonics of the
/// nonlinear coordinates in block layout, as [`HbPoint::coefficients`]; `None`: from rest,
/// whose first step is the response of the system linearised at rest).
pub fn solve(
    sys: &dyn HbSystem,
    speed: f64,
    opts: &HbOptions,
    guess: Option<&[f64]>,
) -> Result<HbPoint> {
    continuation::solve_point(sys, speed, opts, guess)
}

/// A branch of periodic solutions over the speed range of `cont` (speeds in rad/s).
pub fn continue_speed(
    sys: &dyn HbSystem,
    opts: &HbOptions,
    cont: &ContinuationOptions,
) -> Result<Branch> {
    continuation::run(problem::Source::Speed(sys), opts, cont, None)
}

/// A branch of periodic solutions at rotor speed `speed` over the parameter range of `cont`,
/// the system rebuilt by `build(λ)` at each parameter value λ (e.g. an SFD clearance or an
/// unbalance); every system must have the same nonlinear coordinates.
pub fn continue_parameter(
    build: &dyn Fn(f64) -> Result<Box<dyn HbSystem>>,
    speed: f64,
    opts: &HbOptions,
    cont: &ContinuationOptions,
) -> Result<Branch> {
    continuation::run(
        problem::Source::Parameter { speed, build },
        opts,
        cont,
        None,
    )
}
