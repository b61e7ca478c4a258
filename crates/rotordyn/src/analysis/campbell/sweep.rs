//! What the Campbell engine asks of a rotor form at each speed ([`Sweep`]), with the
//! tracking parameters that differ between the forms ([`Tuning`]): the finite-element rotor
//! keeps one eigen-solver cache (per-block bands) for the whole sweep, a rotor with blade
//! stages is rebuilt at each speed (speed-dependent bearings).

use crate::analysis::disk_modal::DiskCriticalSpeed;
use crate::analysis::modal::{modal, modal_with, ModalOptions, ModalResult, Mode};
use crate::analysis::solver::EigenSolver;
use crate::assembly::bladed::BladedSystem;
use crate::assembly::{Rotor, RotorSystem};
use crate::error::{Error, Result};

/// How a crossing is refined: the stopping rule of the Illinois root solve.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RefineRule {
    /// Most modal solves per crossing.
    pub iterations: usize,
    /// Converged when |g| ≤ `residual` × max(scale, 1), scale = Ω or k·Ω (`per_order`).
    pub residual: f64,
    /// Whether the residual scale is k·Ω (else Ω).
    pub per_order: bool,
    /// Stop when the bracket is narrower than `width` × max(|Ω|, 1).
    pub width: f64,
    /// Report the point of least |g| (else the last point solved).
    pub keep_best: bool,
}

/// The tracking and crossing parameters of a rotor form.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tuning {
    /// Modes solved per speed beyond the tracks (room for tracks to cross).
    pub extra_modes: usize,
    /// Weight of the relative frequency distance in the matching score (MAC − w·Δf/f).
    pub frequency_weight: f64,
    /// Bonus of a candidate with the same kind and nodal diameter.
    pub label_weight: f64,
    /// Frequencies in frames (the track's dominant frame; inertial and rotating crossings)
    /// and the blade views of tracks and crossings; else the modes' own damped frequency.
    pub frames: bool,
    /// Tracking confidence compares near-degenerate groups as subspaces even without
    /// subdivision (else the plain MAC, unless subdivision is on).
    pub subspace_mac: bool,
    /// Halvings of an ambiguous step when the options leave it to the form.
    pub default_subdivisions: usize,
    /// The crossing refinement.
    pub refine: RefineRule,
}

/// A finite-element rotor: today's FE tracking (frequency weight 0.05 on the natural
/// frequency, plain MAC, no subdivision unless asked for).
pub(crate) const FE: Tuning = Tuning {
    extra_modes: 4,
    frequency_weight: 0.05,
    label_weight: 0.0,
    frames: false,
    subspace_mac: false,
    default_subdivisions: 0,
    refine: RefineRule {
        iterations: 30,
        residual: 1e-11,
        per_order: false,
        width: 1e-10,
        keep_best: false,
    },
};

/// A rotor with blade stages: frequency weight 0.5 in the previous mode's frame, label
/// bonus 0.02, subspace MAC of degenerate groups, five halvings at veerings.
pub(crate) const BLADED: Tuning = Tuning {
    extra_modes: 6,
    frequency_weight: 0.5,
    label_weight: 0.02,
    frames: true,
    subspace_mac: true,
    default_subdivisions: 5,
    refine: RefineRule {
        iterations: 40,
        residual: super::types::REFINE_TOL,
        per_order: true,
        width: 1e-12,
        keep_best: true,
    },
};

/// The modes of one rotor form at any speed of a sweep.
pub(crate) trait Sweep: Sync {
    /// The modal result at `speed`.
    fn result(&self, speed: f64) -> Result<ModalResult>;
    /// The form's tracking parameters.
    fn tuning(&self) -> &Tuning;
    /// Blade count shared by every stage (for the engine-order rule), if any.
    fn blade_count(&self, _speed: f64) -> Option<usize> {
        None
    }
    /// Flexible-disk critical speeds of the rotor (any speed).
    fn disk_critical_speeds(&self) -> Result<Vec<DiskCriticalSpeed>> {
        Ok(Vec::new())
    }
    /// The flexible modes at `speed`.
    fn flexible(&self, speed: f64) -> Result<Vec<Mode>> {
        Ok(self.result(speed)?.flexible().cloned().collect())
    }
}

/// A finite-element rotor with its eigen-solver cache, set up once for the sweep's speeds.
pub(crate) struct FeSweep<'a> {
    sys: &'a RotorSystem,
    solver: EigenSolver<'a>,
    modal: ModalOptions,
}

impl<'a> FeSweep<'a> {
    /// The sweep of `sys` over `speeds` with `modal` at each speed.
    pub(crate) fn new(sys: &'a RotorSystem, speeds: &[f64], modal: ModalOptions) -> Result<Self> {
        let solver = EigenSolver::new(sys, speeds, modal.n_modes)?;
        Ok(FeSweep { sys, solver, modal })
    }
}

impl Sweep for FeSweep<'_> {
    fn result(&self, speed: f64) -> Result<ModalResult> {
        modal_with(&self.solver, self.sys, speed, &self.modal)
    }
    fn tuning(&self) -> &Tuning {
        &FE
    }
    fn disk_critical_speeds(&self) -> Result<Vec<DiskCriticalSpeed>> {
        crate::analysis::disk_modal::system_disk_critical_speeds(self.sys)
    }
}

/// Where a bladed sweep gets its system: one fixed system, or a rotor rebuilt per speed.
pub(crate) enum Source<'a> {
    /// A system whose matrices do not depend on speed.
    Fixed(&'a BladedSystem),
    /// A finite-element rotor with blade rows, rebuilt at each speed (bearings).
    Rebuilt(&'a Rotor),
}

/// A rotor with blade stages.
pub(crate) struct BladedSweep<'a> {
    /// The system source.
    pub source: Source<'a>,
    /// Modal options at each speed.
    pub modal: ModalOptions,
}

impl BladedSweep<'_> {
    /// Calls `f` on the system at `speed`.
    fn with<T>(&self, speed: f64, f: impl FnOnce(&BladedSystem) -> Result<T>) -> Result<T> {
        match self.source {
            Source::Fixed(sys) => f(sys),
            Source::Rebuilt(rotor) => match rotor.bladed_at(speed)? {
                Some(sys) => f(&sys),
                None => Err(Error::Argument("campbell: the rotor has no blades".into())),
            },
        }
    }
}

impl Sweep for BladedSweep<'_> {
    fn result(&self, speed: f64) -> Result<ModalResult> {
        self.with(speed, |sys| modal(sys, &self.modal.at(speed)))
    }
    fn tuning(&self) -> &Tuning {
        &BLADED
    }
    fn blade_count(&self, speed: f64) -> Option<usize> {
        self.with(speed, |sys| {
            let n = sys.stages.first().map(|s| s.blades.len());
            Ok(n.filter(|&n| sys.stages.iter().all(|s| s.blades.len() == n)))
        })
        .ok()
        .flatten()
    }
}
