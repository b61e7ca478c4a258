//! Campbell diagram of a rotor with blade stages: [`bladed_modal`] at each speed (in parallel),
//! modes tracked by MAC of their dominant components, with kinds and nodal diameters.

use rayon::prelude::*;
use serde::Serialize;

use super::bladed_modal::{
    bladed_modal, BladedMethod, BladedModalOptions, BladedModalResult, BladedMode, Coupling, Frame,
};
use super::campbell::{greedy_assign, mac, majority};
use super::modal::{ModeKind, Whirl};
use crate::assembly::bladed::BladedSystem;
use crate::error::{Error, Result};

/// Options of [`bladed_campbell`].
#[derive(Debug, Clone)]
pub struct BladedCampbellOptions {
    /// Number of mode tracks.
    pub n_modes: usize,
    /// Modal options at each speed (`n_modes` there is set from the track count).
    pub modal: BladedModalOptions,
}

impl Default for BladedCampbellOptions {
    fn default() -> Self {
        BladedCampbellOptions {
            n_modes: 8,
            modal: BladedModalOptions::default(),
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
    /// Most frequent frame of the frequency.
    pub frame: Frame,
    /// Damped frequency at each speed, rad/s.
    pub damped_frequency_rad_s: Vec<f64>,
    /// Natural frequency at each speed, rad/s.
    pub natural_frequency_rad_s: Vec<f64>,
    /// Logarithmic decrement at each speed.
    pub log_dec: Vec<f64>,
    /// Kind at each speed.
    pub kind_at: Vec<ModeKind>,
    /// Blade energy fraction at each speed.
    pub blade_energy_fraction: Vec<f64>,
    /// Lowest MAC between consecutive speeds.
    pub min_mac: f64,
}

/// Result of [`bladed_campbell`].
#[derive(Debug, Clone, Serialize)]
pub struct BladedCampbellResult {
    /// Speeds, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// Method at each speed.
    pub methods: Vec<BladedMethod>,
    /// Notes of the modal analyses (deduplicated).
    pub notes: Vec<String>,
    /// The tracks, ordered by frequency at the first speed.
    pub modes: Vec<BladedTrack>,
}

/// Campbell diagram of a system whose matrices do not depend on speed.
pub fn bladed_campbell(
    sys: &BladedSystem,
    speeds: &[f64],
    opts: &BladedCampbellOptions,
) -> Result<BladedCampbellResult> {
    bladed_campbell_with(&|_| Ok(sys.clone()), speeds, opts, &|| {})
}

/// Campbell diagram with the system rebuilt at each speed by `build` (speed-dependent
/// bearings), calling `tick` after each speed.
pub fn bladed_campbell_with(
    build: &(dyn Fn(f64) -> Result<BladedSystem> + Sync),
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
    let nt = opts.n_modes.max(1);
    let mut mo = opts.modal.clone();
    mo.n_modes = Some(nt + 6);
    let results: Vec<BladedModalResult> = speeds
        .par_iter()
        .map(|&s| {
            let r = build(s).and_then(|sys| bladed_modal(&sys, s, &mo));
            tick();
            r
        })
        .collect::<Result<_>>()?;
    let flex: Vec<Vec<&BladedMode>> = results.iter().map(|r| r.flexible().collect()).collect();
    let nt = nt.min(flex.iter().map(Vec::len).min().unwrap_or(0));
    let mut idx: Vec<Vec<usize>> = (0..nt).map(|t| vec![t]).collect();
    let mut min_mac = vec![1.0f64; nt];
    for s in 1..speeds.len() {
        let prev: Vec<&BladedMode> = (0..nt).map(|t| flex[s - 1][idx[t][s - 1]]).collect();
        let a = assign(&prev, &flex[s]);
        for t in 0..nt {
            let (c, m) = a[t];
            if c == usize::MAX {
                return Err(Error::Numerical(format!(
                    "bladed campbell: mode track {t} lost at {:.3} rad/s",
                    speeds[s]
                )));
            }
            idx[t].push(c);
            min_mac[t] = min_mac[t].min(m);
        }
    }
    let modes = (0..nt)
        .map(|t| {
            let ms: Vec<&BladedMode> = (0..speeds.len()).map(|s| flex[s][idx[t][s]]).collect();
            let moving = speeds
                .iter()
                .zip(&ms)
                .filter(|(s, _)| **s != 0.0)
                .map(|(_, m)| m.whirl);
            BladedTrack {
                kind: majority(ms.iter().map(|m| m.kind), ms[0].kind),
                nodal_diameter: majority(ms.iter().map(|m| m.nodal_diameter), None),
                couples_with: majority(ms.iter().map(|m| m.couples_with), None),
                whirl: majority(moving, ms[0].whirl),
                frame: majority(ms.iter().map(|m| m.frame), ms[0].frame),
                damped_frequency_rad_s: ms.iter().map(|m| m.damped_frequency_rad_s).collect(),
                natural_frequency_rad_s: ms.iter().map(|m| m.natural_frequency_rad_s).collect(),
                log_dec: ms.iter().map(|m| m.log_dec).collect(),
                kind_at: ms.iter().map(|m| m.kind).collect(),
                blade_energy_fraction: ms.iter().map(|m| m.blade_energy_fraction).collect(),
                min_mac: (min_mac[t] * 1e6).round() / 1e6,
            }
        })
        .collect();
    let mut notes: Vec<String> = Vec::new();
    for r in &results {
        for n in &r.notes {
            // Step counts differ per speed: keep the first of each kind of note.
            let head: String = n.chars().take(24).collect();
            if !notes.iter().any(|x| x.starts_with(&head)) {
                notes.push(n.clone());
            }
        }
    }
    Ok(BladedCampbellResult {
        speeds_rad_s: speeds.to_vec(),
        methods: results.iter().map(|r| r.method).collect(),
        notes,
        modes,
    })
}

/// Assigns candidates to tracks by descending MAC, ties broken by frequency closeness.
fn assign(prev: &[&BladedMode], cands: &[&BladedMode]) -> Vec<(usize, f64)> {
    let mut pairs: Vec<(f64, f64, usize, usize)> = Vec::with_capacity(prev.len() * cands.len());
    for (t, p) in prev.iter().enumerate() {
        for (c, q) in cands.iter().enumerate() {
            let m = if p.shape.len() == q.shape.len() {
                mac(&p.shape, &q.shape)
            } else {
                0.0
            };
            let df = (p.natural_frequency_rad_s - q.natural_frequency_rad_s).abs()
                / p.natural_frequency_rad_s.max(1e-12);
            // Same labels help when MAC is ambiguous (degenerate pairs).
            let same = (p.kind == q.kind && p.nodal_diameter == q.nodal_diameter) as u8 as f64;
            // Degenerate pairs at standstill leave MAC near 0.5: frequency closeness decides
            // between such candidates, and a jump to a far frequency is never preferred.
            pairs.push((m - 0.5 * df.min(1.0) + 0.02 * same, m, t, c));
        }
    }
    greedy_assign(pairs, prev.len(), cands.len())
}
