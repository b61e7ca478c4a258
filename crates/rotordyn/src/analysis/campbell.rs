//! Campbell diagram of a rotor in any form through one engine, [`campbell`]: modes at each
//! speed (in parallel), tracked by the MAC of their shapes (steps subdivided where the MAC is
//! ambiguous, as at veerings), with critical speeds where a track's frequency crosses an
//! excitation order line (refined by a root solve on the modal solution).
//!
//! The engine runs over a small per-speed trait (`sweep::Sweep`): a finite-element rotor
//! keeps one eigen-solver cache for the sweep; a rotor with blade stages is rebuilt at each
//! speed, and each of its tracks is reported in one frame: rotor coordinates (inertial) and
//! blade coordinates (rotating) see harmonics that differ by multiples of Ω, so each track
//! takes the frame its modes are mostly measured in ([`crate::analysis::Mode::frame`]), and a
//! coupled mode whose dominant coordinates change along the sweep does not jump by Ω. The
//! tracking parameters that differ between the forms come from the trait, so each form's
//! numbers are those of its former engine.

mod critical;
mod sweep;
mod tracking;
mod types;

use rayon::prelude::*;

pub use critical::engine_order_match;
pub use tracking::mac;
pub use types::{
    BladeCrossing, BladeTrack, CampbellOptions, CampbellResult, CriticalSpeed, NotCritical,
    Progress, Track, API684_MIN_AF, REFINE_TOL,
};

use self::sweep::{BladedSweep, FeSweep, Source, Sweep, Tuning};
use crate::analysis::modal::{BladedMethod, ModalResult, Mode};
use crate::assembly::bladed::BladedSystem;
use crate::assembly::{Rotor, RotorSystem};
use crate::error::{Error, Result};

/// A system whose Campbell diagram [`campbell`] draws: a [`Rotor`] in any form, or an
/// assembled finite-element or bladed system.
pub trait CampbellSystem {
    /// The Campbell diagram over `opts.speeds_rad_s`; `progress` receives the fraction of the grid solved.
    fn campbell_diagram(
        &self,
        opts: &CampbellOptions,
        progress: &Progress<'_>,
    ) -> Result<CampbellResult>;
}

impl CampbellSystem for RotorSystem {
    fn campbell_diagram(
        &self,
        opts: &CampbellOptions,
        progress: &Progress<'_>,
    ) -> Result<CampbellResult> {
        run(&sweep::FE, opts, progress, |mo| {
            FeSweep::new(self, &opts.speeds_rad_s, mo)
        })
    }
}

impl CampbellSystem for BladedSystem {
    fn campbell_diagram(
        &self,
        opts: &CampbellOptions,
        progress: &Progress<'_>,
    ) -> Result<CampbellResult> {
        run(&sweep::BLADED, opts, progress, |modal| {
            Ok(BladedSweep {
                source: Source::Fixed(self),
                modal,
            })
        })
    }
}

impl CampbellSystem for Rotor {
    fn campbell_diagram(
        &self,
        opts: &CampbellOptions,
        progress: &Progress<'_>,
    ) -> Result<CampbellResult> {
        match self {
            Rotor::Fe { sys, .. } => sys.campbell_diagram(opts, progress),
            Rotor::Lumped { sys, .. } => sys.campbell_diagram(opts, progress),
            Rotor::BladedFe { .. } => run(&sweep::BLADED, opts, progress, |modal| {
                Ok(BladedSweep {
                    source: Source::Rebuilt(self),
                    modal,
                })
            }),
        }
    }
}

/// Campbell diagram over `opts.speeds_rad_s` (rad/s, increasing) of a [`Rotor`] in any form
/// (or of an assembled system), calling `progress` after each grid speed is solved.
pub fn campbell<S: CampbellSystem + ?Sized>(
    sys: &S,
    opts: &CampbellOptions,
    progress: &Progress<'_>,
) -> Result<CampbellResult> {
    sys.campbell_diagram(opts, progress)
}

/// Refuses options the engine cannot use, naming the option, its value and what is allowed.
fn check(opts: &CampbellOptions) -> Result<()> {
    let speeds = &opts.speeds_rad_s;
    if speeds.is_empty() {
        return Err(Error::Argument(
            "campbell: no speeds given (speeds_rad_s is empty; at least one speed)".into(),
        ));
    }
    if let Some(s) = speeds.iter().find(|s| !s.is_finite()) {
        return Err(Error::Argument(format!(
            "campbell: speed {s} rad/s: speeds must be finite and increasing"
        )));
    }
    if let Some(w) = speeds.windows(2).find(|w| w[1] < w[0]) {
        return Err(Error::Argument(format!(
            "campbell: speed {} rad/s after {} rad/s: speeds must be finite and increasing",
            w[1], w[0]
        )));
    }
    if let Some(o) = opts.orders.iter().find(|o| !(o.is_finite() && **o > 0.0)) {
        return Err(Error::Argument(format!(
            "campbell: order {o}: orders must be positive finite numbers"
        )));
    }
    if !(opts.mac_threshold >= 0.0 && opts.mac_threshold < 1.0) {
        return Err(Error::Argument(format!(
            "campbell: mac_threshold = {}: allowed 0 ≤ MAC < 1",
            opts.mac_threshold
        )));
    }
    Ok(())
}

/// The engine: checks the options, sets up the form's sweep with `make`, solves the grid,
/// tracks the modes and finds the crossings.
fn run<W: Sweep>(
    tune: &Tuning,
    opts: &CampbellOptions,
    progress: &Progress<'_>,
    make: impl FnOnce(crate::analysis::ModalOptions) -> Result<W>,
) -> Result<CampbellResult> {
    check(opts)?;
    let speeds = &opts.speeds_rad_s;
    let nt = opts.n_modes.max(1);
    let mut mo = opts.modal.clone();
    mo.n_modes = Some(nt + tune.extra_modes);
    let sweep = make(mo)?;
    let done = crate::analysis::progress::Counter::new(speeds.len(), progress);
    let results: Vec<ModalResult> = speeds
        .par_iter()
        .map(|&s| {
            let r = sweep.result(s);
            done.tick();
            r
        })
        .collect::<Result<_>>()?;
    let flex: Vec<Vec<Mode>> = results
        .iter()
        .map(|r| r.flexible().cloned().collect())
        .collect();
    let nt = nt.min(flex.iter().map(Vec::len).min().unwrap_or(0));
    let max = opts.max_subdivisions.unwrap_or(tune.default_subdivisions);
    let sub = tracking::Subdivide {
        subspace: tune.subspace_mac || max > 0,
        threshold: opts.mac_threshold,
        max,
    };
    let tracked = tracking::track(&sweep, speeds, &flex, nt, &sub)?;
    let modes: Vec<Track> = tracked
        .modes
        .iter()
        .zip(&tracked.min_mac)
        .map(|(ms, &mm)| tracking::summarize(tune, speeds, ms, mm))
        .collect();
    let n_blades = sweep.blade_count(speeds[0]);
    let critical_speeds =
        critical::crossings(&sweep, speeds, &tracked.modes, &modes, opts, n_blades)?;
    let notes = notes(&results, &tracked, opts, max);
    let (lo, hi) = (speeds[0], speeds[speeds.len() - 1]);
    let disk_critical_speeds = sweep
        .disk_critical_speeds()?
        .into_iter()
        .filter(|c| c.speed_rad_s >= lo && c.speed_rad_s <= hi)
        .collect();
    let mut inserted = tracked.inserted;
    inserted.sort_by(f64::total_cmp);
    Ok(CampbellResult {
        speeds_rad_s: speeds.to_vec(),
        methods: tune.frames.then(|| {
            results
                .iter()
                .map(|r| r.method().unwrap_or(BladedMethod::Eigen))
                .collect()
        }),
        notes,
        modes,
        subdivision_speeds_rad_s: inserted,
        critical_speeds,
        disk_critical_speeds,
    })
}

/// Notes of the modal analyses (the first of each kind) and of the tracking.
fn notes(
    results: &[ModalResult],
    tracked: &tracking::Tracked,
    opts: &CampbellOptions,
    max_subdivisions: usize,
) -> Vec<String> {
    let mut notes: Vec<String> = Vec::new();
    for r in results {
        for n in r.notes() {
            // Step counts differ per speed: keep the first of each kind of note.
            let head: String = n.chars().take(24).collect();
            if !notes.iter().any(|x| x.starts_with(&head)) {
                notes.push(n.clone());
            }
        }
    }
    if !tracked.inserted.is_empty() {
        notes.push(format!(
            "tracking: {} extra speeds solved where the MAC between neighbouring speeds fell \
             below {} (veerings)",
            tracked.inserted.len(),
            opts.mac_threshold
        ));
    }
    for &(w, m) in &tracked.unresolved {
        notes.push(format!(
            "tracking: ambiguous step up to {:.1} rpm (MAC {m:.3}) after {max_subdivisions} halvings",
            crate::units::rad_s_to_rpm(w),
        ));
    }
    notes
}
