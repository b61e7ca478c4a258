//! Campbell diagram of a rotor with blade stages: [`super::modal::modal`] at each speed (in parallel),
//! modes tracked by the MAC of their full eigenvectors (speed steps subdivided where the MAC
//! is ambiguous, as at veerings), each track reported in one frame, with kinds, nodal
//! diameters and critical speeds (crossings with engine-order lines, refined).
//!
//! A mode's frequency depends on the frame it is measured in: rotor coordinates (inertial)
//! and blade coordinates (rotating) see harmonics that differ by multiples of Ω. Each track
//! takes the frame its modes are mostly measured in ([`Mode::frame`]) and reports its
//! frequency in that frame at every speed ([`Mode::frequency_in`]), so a coupled mode
//! whose dominant coordinates change along the sweep does not jump by Ω.

mod critical;
mod tracking;

use rayon::prelude::*;
use serde::Serialize;

pub use critical::BladedCriticalSpeed;

use super::campbell::majority;
use super::modal::{
    modal, BladedMethod, Coupling, Frame, ModalOptions, ModalResult, Mode, ModeKind, Whirl,
};
use crate::assembly::bladed::BladedSystem;
use crate::error::{Error, Result};

/// Options of [`bladed_campbell`].
#[derive(Debug, Clone)]
pub struct BladedCampbellOptions {
    /// Number of mode tracks.
    pub n_modes: usize,
    /// Modal options at each speed (`n_modes` there is set from the track count).
    pub modal: ModalOptions,
    /// Excitation (engine) orders whose crossings are critical speeds.
    pub orders: Vec<f64>,
    /// Refine each crossing by a root solve on the modal solution (else linear
    /// interpolation on the speed grid).
    pub refine: bool,
    /// A track whose MAC between neighbouring speeds falls below this (degenerate pairs
    /// compared as subspaces) has its speed step halved, up to `max_subdivisions` times.
    pub mac_threshold: f64,
    /// Most halvings of one speed step (0: no subdivision).
    pub max_subdivisions: usize,
}

impl Default for BladedCampbellOptions {
    fn default() -> Self {
        BladedCampbellOptions {
            n_modes: 8,
            modal: ModalOptions::default(),
            orders: vec![1.0],
            refine: true,
            mac_threshold: 0.8,
            max_subdivisions: 5,
        }
    }
}

/// One tracked mode over the speed range.
#[derive(Debug, Clone, Serialize)]
pub struct BladedTrack {
    /// Most frequent kind along the track.
    pub kind: ModeKind,
    /// Most frequent nodal diameter along the track (blade and coupled modes).
    pub nodal_diameter: Option<usize>,
    /// Most frequent coupling along the track.
    pub couples_with: Option<Coupling>,
    /// Most frequent whirl at speeds above zero.
    pub whirl: Whirl,
    /// Frame of the track's frequencies: the most frequent dominant frame of its modes.
    pub frame: Frame,
    /// Damped frequency at each speed in `frame_at`, rad/s.
    pub damped_frequency_rad_s: Vec<f64>,
    /// Natural frequency |Re λ + j ω| at each speed (ω the damped frequency above), rad/s.
    pub natural_frequency_rad_s: Vec<f64>,
    /// Logarithmic decrement per cycle of the damped frequency above, at each speed.
    pub log_dec: Vec<f64>,
    /// Frame of the frequency at each speed: `frame`, unless the mode does not move there.
    pub frame_at: Vec<Frame>,
    /// Frequency in the inertial frame (rotor coordinates) at each speed, rad/s.
    pub inertial_frequency_rad_s: Vec<Option<f64>>,
    /// Frequency in the rotating frame (blade coordinates) at each speed, rad/s.
    pub rotating_frequency_rad_s: Vec<Option<f64>>,
    /// Kind at each speed.
    pub kind_at: Vec<ModeKind>,
    /// Nodal diameter at each speed.
    pub nodal_diameter_at: Vec<Option<usize>>,
    /// Blade energy fraction at each speed.
    pub blade_energy_fraction: Vec<f64>,
    /// Lowest MAC between consecutive (sub)speeds.
    pub min_mac: f64,
}

/// Result of [`bladed_campbell`].
#[derive(Debug, Clone, Serialize)]
pub struct BladedCampbellResult {
    /// Speeds, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// Method at each speed.
    pub methods: Vec<BladedMethod>,
    /// Notes of the modal analyses (deduplicated) and of the tracking.
    pub notes: Vec<String>,
    /// The tracks, ordered by frequency at the first speed.
    pub modes: Vec<BladedTrack>,
    /// Extra speeds solved to follow the modes through ambiguous steps (veerings), rad/s.
    pub subdivision_speeds_rad_s: Vec<f64>,
    /// Critical speeds for the requested orders, sorted by speed.
    pub critical_speeds: Vec<BladedCriticalSpeed>,
}

/// Campbell diagram of a system whose matrices do not depend on speed.
pub fn bladed_campbell(
    sys: &BladedSystem,
    speeds: &[f64],
    opts: &BladedCampbellOptions,
) -> Result<BladedCampbellResult> {
    bladed_campbell_with(&|_| Ok(sys.clone()), speeds, opts, &|| {})
}

/// Builds the system at a speed (speed-dependent bearings).
pub type Build<'a> = dyn Fn(f64) -> Result<BladedSystem> + Sync + 'a;

/// The solver shared by tracking, subdivision and refinement.
pub(crate) struct Solve<'a> {
    build: &'a Build<'a>,
    modal: ModalOptions,
}

impl Solve<'_> {
    /// The modal result at `speed`.
    fn result(&self, speed: f64) -> Result<ModalResult> {
        (self.build)(speed).and_then(|sys| modal(&sys, &self.modal.at(speed)))
    }

    /// The flexible modes at `speed`.
    fn flexible(&self, speed: f64) -> Result<Vec<Mode>> {
        Ok(self.result(speed)?.flexible().cloned().collect())
    }
}

/// Campbell diagram with the system rebuilt at each speed by `build` (speed-dependent
/// bearings), calling `tick` after each speed.
pub fn bladed_campbell_with(
    build: &Build<'_>,
    speeds: &[f64],
    opts: &BladedCampbellOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<BladedCampbellResult> {
    if speeds.is_empty() {
        return Err(Error::Argument("bladed campbell: no speeds given".into()));
    }
    if speeds.windows(2).any(|w| w[1] < w[0]) || speeds.iter().any(|s| !s.is_finite()) {
        return Err(Error::Argument(
            "bladed campbell: speeds must be finite and increasing".into(),
        ));
    }
    if let Some(o) = opts.orders.iter().find(|o| !(o.is_finite() && **o > 0.0)) {
        return Err(Error::Argument(format!(
            "bladed campbell: order {o}: orders must be positive finite numbers"
        )));
    }
    if !(opts.mac_threshold >= 0.0 && opts.mac_threshold < 1.0) {
        return Err(Error::Argument(format!(
            "bladed campbell: mac_threshold = {}: allowed 0 ≤ MAC < 1",
            opts.mac_threshold
        )));
    }
    let nt = opts.n_modes.max(1);
    let mut mo = opts.modal.clone();
    mo.n_modes = Some(nt + 6);
    let solve = Solve { build, modal: mo };
    let results: Vec<ModalResult> = speeds
        .par_iter()
        .map(|&s| {
            let r = solve.result(s);
            tick();
            r
        })
        .collect::<Result<_>>()?;
    let flex: Vec<Vec<Mode>> = results
        .iter()
        .map(|r| r.flexible().cloned().collect())
        .collect();
    let nt = nt.min(flex.iter().map(Vec::len).min().unwrap_or(0));
    let tracked = tracking::track(&solve, speeds, &flex, nt, opts)?;
    let modes: Vec<BladedTrack> = tracked
        .modes
        .iter()
        .zip(&tracked.min_mac)
        .map(|(ms, &mm)| summarize(speeds, ms, mm))
        .collect();
    let n_blades = common_blade_count(build, speeds[0]);
    let critical_speeds =
        critical::crossings(&solve, speeds, &tracked.modes, &modes, opts, n_blades)?;
    let mut notes: Vec<String> = Vec::new();
    for r in &results {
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
            "tracking: ambiguous step up to {:.1} rpm (MAC {m:.3}) after {} halvings",
            crate::units::rad_s_to_rpm(w),
            opts.max_subdivisions
        ));
    }
    let mut inserted = tracked.inserted;
    inserted.sort_by(f64::total_cmp);
    Ok(BladedCampbellResult {
        speeds_rad_s: speeds.to_vec(),
        methods: results
            .iter()
            .map(|r| r.method().unwrap_or(BladedMethod::Eigen))
            .collect(),
        notes,
        modes,
        subdivision_speeds_rad_s: inserted,
        critical_speeds,
    })
}

/// Blade count shared by every stage (for the engine-order rule), if any.
fn common_blade_count(build: &Build<'_>, speed: f64) -> Option<usize> {
    let sys = build(speed).ok()?;
    let n = sys.stages.first()?.blades.len();
    sys.stages.iter().all(|s| s.blades.len() == n).then_some(n)
}

/// The track of modes `ms` (one per speed) in the frame most of them are measured in.
fn summarize(speeds: &[f64], ms: &[Mode], min_mac: f64) -> BladedTrack {
    let frame = majority(ms.iter().map(|m| m.frame()), ms[0].frame());
    let moving = speeds
        .iter()
        .zip(ms)
        .filter(|(s, _)| **s != 0.0)
        .map(|(_, m)| m.whirl);
    let at: Vec<(f64, Frame)> = ms.iter().map(|m| m.frequency_or_own(frame)).collect();
    BladedTrack {
        kind: majority(ms.iter().map(|m| m.kind), ms[0].kind),
        nodal_diameter: majority(ms.iter().map(|m| m.nodal_diameter()), None),
        couples_with: majority(
            ms.iter()
                .map(|m| m.blades.as_ref().and_then(|b| b.couples_with)),
            None,
        ),
        whirl: majority(moving, ms[0].whirl),
        frame,
        damped_frequency_rad_s: at.iter().map(|a| a.0).collect(),
        natural_frequency_rad_s: ms
            .iter()
            .zip(&at)
            .map(|(m, a)| m.eigenvalue_re.hypot(a.0))
            .collect(),
        log_dec: ms
            .iter()
            .zip(&at)
            .map(|(m, a)| log_dec(m.eigenvalue_re, a.0))
            .collect(),
        frame_at: at.iter().map(|a| a.1).collect(),
        inertial_frequency_rad_s: ms.iter().map(|m| m.frequency_in(Frame::Inertial)).collect(),
        rotating_frequency_rad_s: ms.iter().map(|m| m.frequency_in(Frame::Rotating)).collect(),
        kind_at: ms.iter().map(|m| m.kind).collect(),
        nodal_diameter_at: ms.iter().map(|m| m.nodal_diameter()).collect(),
        blade_energy_fraction: ms.iter().map(|m| m.blade_energy_fraction()).collect(),
        min_mac: (min_mac * 1e6).round() / 1e6,
    }
}

/// Logarithmic decrement 2π(−Re λ)/ω per cycle of frequency `w` (0 for w ≤ 0).
fn log_dec(re: f64, w: f64) -> f64 {
    if w > 0.0 {
        -std::f64::consts::TAU * re / w
    } else {
        0.0
    }
}
