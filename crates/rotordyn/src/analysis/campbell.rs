//! Campbell diagram: modes over a speed range, tracked by MAC, with critical speeds where a
//! mode's damped frequency crosses an excitation order line.

use faer::c64;
use rayon::prelude::*;
use serde::Serialize;

use super::modal::{modal_with, ModalOptions, ModalResult, Mode, ModeKind, Whirl};
use super::solver::EigenSolver;
use crate::assembly::RotorSystem;
use crate::error::{Error, Result};

/// Options of [`campbell`].
#[derive(Debug, Clone)]
pub struct CampbellOptions {
    /// Number of mode tracks.
    pub n_modes: usize,
    /// Excitation orders (multiples of running speed) whose crossings are critical speeds.
    pub orders: Vec<f64>,
    /// Refine each crossing with extra modal solves (else linear interpolation on the grid).
    pub refine: bool,
}

impl Default for CampbellOptions {
    fn default() -> Self {
        CampbellOptions {
            n_modes: 8,
            orders: vec![1.0],
            refine: true,
        }
    }
}

/// One tracked mode over the speed range.
#[derive(Debug, Clone, Serialize)]
pub struct ModeTrack {
    /// Dominant kind over the range.
    pub kind: ModeKind,
    /// Whirl over the range (the most frequent at speeds above zero).
    pub whirl: Whirl,
    /// Natural frequency |λ| at each speed, rad/s.
    pub natural_frequency_rad_s: Vec<f64>,
    /// Damped frequency Im λ at each speed, rad/s.
    pub damped_frequency_rad_s: Vec<f64>,
    /// Logarithmic decrement at each speed.
    pub log_dec: Vec<f64>,
    /// Whirl at each speed.
    pub whirl_at: Vec<Whirl>,
    /// Lowest MAC between consecutive speeds along the track (tracking confidence).
    pub min_mac: f64,
}

/// A crossing of a mode's damped frequency with an order line.
#[derive(Debug, Clone, Serialize)]
pub struct CriticalSpeed {
    /// Excitation order (1 = synchronous).
    pub order: f64,
    /// Rotor speed at the crossing, rad/s.
    pub speed_rad_s: f64,
    /// Rotor speed at the crossing, rpm.
    pub speed_rpm: f64,
    /// Index of the mode track.
    pub mode: usize,
    /// Whirl of the mode at the crossing.
    pub whirl: Whirl,
    /// Kind of the mode.
    pub kind: ModeKind,
    /// Logarithmic decrement at the crossing.
    pub log_dec: f64,
}

/// Result of [`campbell`].
#[derive(Debug, Clone, Serialize)]
pub struct CampbellResult {
    /// The speeds, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// The tracked modes.
    pub modes: Vec<ModeTrack>,
    /// Critical speeds for the requested orders, sorted by speed.
    pub critical_speeds: Vec<CriticalSpeed>,
    /// Flexible-disk critical speeds in the speed range (a backward wave of n ≥ 2 nodal
    /// diameters at zero frequency in the fixed frame), sorted by speed.
    pub disk_critical_speeds: Vec<super::disk_modal::DiskCriticalSpeed>,
}

/// Modal assurance criterion of two complex shapes.
pub fn mac(a: &[c64], b: &[c64]) -> f64 {
    let mut ab = c64::new(0.0, 0.0);
    let (mut aa, mut bb) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += x.conj() * y;
        aa += x.norm_sqr();
        bb += y.norm_sqr();
    }
    if aa == 0.0 || bb == 0.0 {
        return 0.0;
    }
    ab.norm_sqr() / (aa * bb)
}

/// Assigns candidates to tracks by descending MAC (ties broken by frequency closeness).
fn assign(prev: &[&Mode], cands: &[&Mode]) -> Vec<(usize, f64)> {
    let mut pairs: Vec<(f64, f64, usize, usize)> = Vec::with_capacity(prev.len() * cands.len());
    for (t, p) in prev.iter().enumerate() {
        for (c, q) in cands.iter().enumerate() {
            let m = mac(&p.shape, &q.shape);
            let df = (p.natural_frequency_rad_s - q.natural_frequency_rad_s).abs()
                / p.natural_frequency_rad_s.max(1e-12);
            pairs.push((m - 0.05 * df.min(1.0), m, t, c));
        }
    }
    greedy_assign(pairs, prev.len(), cands.len())
}

/// Best-first matching of tracks to candidates from scored pairs (score, MAC, track,
/// candidate): each track gets (candidate, MAC), or `usize::MAX` when none is left.
pub(crate) fn greedy_assign(
    mut pairs: Vec<(f64, f64, usize, usize)>,
    n_tracks: usize,
    n_cands: usize,
) -> Vec<(usize, f64)> {
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = vec![(usize::MAX, 0.0); n_tracks];
    let mut used = vec![false; n_cands];
    for (_, m, t, c) in pairs {
        if out[t].0 == usize::MAX && !used[c] {
            out[t] = (c, m);
            used[c] = true;
        }
    }
    out
}

/// The most frequent item (the first of a tie), or `fallback` for none.
pub(crate) fn majority<T: Copy + PartialEq>(items: impl Iterator<Item = T>, fallback: T) -> T {
    let v: Vec<T> = items.collect();
    let mut best = (fallback, 0);
    for &x in &v {
        let c = v.iter().filter(|&&y| y == x).count();
        if c > best.1 {
            best = (x, c);
        }
    }
    best.0
}

/// Campbell diagram over `speeds` (rad/s, increasing).
pub fn campbell(
    sys: &RotorSystem,
    speeds: &[f64],
    opts: &CampbellOptions,
) -> Result<CampbellResult> {
    campbell_with_progress(sys, speeds, opts, &|| {})
}

/// [`campbell`], calling `tick` after each speed is solved (for progress bars).
pub fn campbell_with_progress(
    sys: &RotorSystem,
    speeds: &[f64],
    opts: &CampbellOptions,
    tick: &(dyn Fn() + Sync),
) -> Result<CampbellResult> {
    if speeds.is_empty() {
        return Err(Error::Argument("campbell: no speeds given".into()));
    }
    if speeds.windows(2).any(|w| w[1] < w[0]) {
        return Err(Error::Argument("campbell: speeds must increase".into()));
    }
    let nt = opts.n_modes.max(1);
    let mo = ModalOptions {
        n_modes: Some(nt + 4),
        ..Default::default()
    };
    let solver = EigenSolver::new(sys, speeds, mo.n_modes)?;
    let results: Vec<ModalResult> = speeds
        .par_iter()
        .map(|&s| {
            let r = modal_with(&solver, sys, s, &mo);
            tick();
            r
        })
        .collect::<Result<_>>()?;
    let flex: Vec<Vec<&Mode>> = results.iter().map(|r| r.flexible().collect()).collect();
    let nt = nt.min(flex[0].len());
    let mut idx: Vec<Vec<usize>> = vec![vec![]; nt];
    let mut min_mac = vec![1.0f64; nt];
    for t in 0..nt {
        idx[t].push(t);
    }
    for s in 1..speeds.len() {
        let prev: Vec<&Mode> = (0..nt).map(|t| flex[s - 1][idx[t][s - 1]]).collect();
        let a = assign(&prev, &flex[s]);
        for t in 0..nt {
            let (c, m) = a[t];
            if c == usize::MAX {
                return Err(Error::Numerical(format!(
                    "campbell: mode track {t} lost at {:.3} rad/s",
                    speeds[s]
                )));
            }
            idx[t].push(c);
            min_mac[t] = min_mac[t].min(m);
        }
    }
    let mut tracks: Vec<ModeTrack> = (0..nt)
        .map(|t| {
            let ms: Vec<&Mode> = (0..speeds.len()).map(|s| flex[s][idx[t][s]]).collect();
            let moving = speeds
                .iter()
                .zip(&ms)
                .filter(|(s, _)| **s > 0.0)
                .map(|(_, m)| m.whirl);
            ModeTrack {
                kind: majority(ms.iter().map(|m| m.kind), ms[0].kind),
                whirl: majority(moving, ms[0].whirl),
                natural_frequency_rad_s: ms.iter().map(|m| m.natural_frequency_rad_s).collect(),
                damped_frequency_rad_s: ms.iter().map(|m| m.damped_frequency_rad_s).collect(),
                log_dec: ms.iter().map(|m| m.log_dec).collect(),
                whirl_at: ms.iter().map(|m| m.whirl).collect(),
                min_mac: min_mac[t],
            }
        })
        .collect();
    // Order tracks by their frequency at the first speed (already so) and find crossings.
    let mut crit = Vec::new();
    for (t, tr) in tracks.iter().enumerate() {
        for &order in &opts.orders {
            for s in 0..speeds.len().saturating_sub(1) {
                let g0 = tr.damped_frequency_rad_s[s] - order * speeds[s];
                let g1 = tr.damped_frequency_rad_s[s + 1] - order * speeds[s + 1];
                if g0 == 0.0 || (g0 > 0.0) != (g1 > 0.0) {
                    let shape = &flex[s][idx[t][s]].shape;
                    let (w, mode) = if opts.refine {
                        refine_crossing(
                            &solver,
                            sys,
                            order,
                            (speeds[s], g0),
                            (speeds[s + 1], g1),
                            shape,
                            &mo,
                        )?
                    } else {
                        let w = speeds[s] + (speeds[s + 1] - speeds[s]) * g0 / (g0 - g1);
                        (w, flex[s][idx[t][s]].clone())
                    };
                    crit.push(CriticalSpeed {
                        order,
                        speed_rad_s: w,
                        speed_rpm: crate::units::rad_s_to_rpm(w),
                        mode: t,
                        whirl: mode.whirl,
                        kind: mode.kind,
                        log_dec: mode.log_dec,
                    });
                }
            }
        }
    }
    crit.sort_by(|a, b| a.speed_rad_s.total_cmp(&b.speed_rad_s));
    for tr in &mut tracks {
        tr.min_mac = (tr.min_mac * 1e6).round() / 1e6;
    }
    let (lo, hi) = speeds
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &w| {
            (a.min(w), b.max(w))
        });
    let disk_critical_speeds = super::disk_modal::system_disk_critical_speeds(sys)?
        .into_iter()
        .filter(|c| c.speed_rad_s >= lo && c.speed_rad_s <= hi)
        .collect();
    Ok(CampbellResult {
        speeds_rad_s: speeds.to_vec(),
        modes: tracks,
        critical_speeds: crit,
        disk_critical_speeds,
    })
}

/// Finds where the tracked mode's damped frequency equals `order`·Ω between two bracketing
/// speeds by the Illinois variant of regula falsi, following the mode by MAC.
fn refine_crossing(
    solver: &EigenSolver,
    sys: &RotorSystem,
    order: f64,
    a: (f64, f64),
    b: (f64, f64),
    shape: &[c64],
    mo: &ModalOptions,
) -> Result<(f64, Mode)> {
    let pick = |r: &ModalResult| -> Mode {
        r.flexible()
            .max_by(|x, y| mac(&x.shape, shape).total_cmp(&mac(&y.shape, shape)))
            .cloned()
            .expect("at least one flexible mode")
    };
    let mut bracket = Illinois::new(a, b);
    let mut best = None;
    for _ in 0..30 {
        let w = bracket.next_point();
        let m = pick(&modal_with(solver, sys, w, mo)?);
        let g = m.damped_frequency_rad_s - order * w;
        let done = bracket.width() < 1e-10 * w.max(1.0) || g.abs() < 1e-11 * w.max(1.0);
        best = Some((w, m));
        if done {
            break;
        }
        bracket.update(w, g);
    }
    Ok(best.expect("at least one iteration"))
}

/// A sign-change bracket [(x_a, g_a), (x_b, g_b)] refined by the Illinois variant of
/// regula falsi (the retained end's value is halved when the same end is kept twice).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Illinois {
    a: (f64, f64),
    b: (f64, f64),
    side: i8,
}

impl Illinois {
    /// The bracket between `a` and `b`, each (x, g(x)) with g of opposite signs.
    pub(crate) fn new(a: (f64, f64), b: (f64, f64)) -> Illinois {
        Illinois { a, b, side: 0 }
    }

    /// The next point to evaluate: the secant root, or the midpoint for equal values.
    pub(crate) fn next_point(&self) -> f64 {
        let (a, b) = (self.a, self.b);
        if a.1 == b.1 {
            0.5 * (a.0 + b.0)
        } else {
            a.0 + (b.0 - a.0) * a.1 / (a.1 - b.1)
        }
    }

    /// Width |x_b − x_a| of the bracket.
    pub(crate) fn width(&self) -> f64 {
        (self.b.0 - self.a.0).abs()
    }

    /// Replaces the end with the same sign as g(x) = `g` by (x, g).
    pub(crate) fn update(&mut self, x: f64, g: f64) {
        if (g > 0.0) == (self.a.1 > 0.0) {
            self.a = (x, g);
            if self.side == -1 {
                self.b.1 *= 0.5;
            }
            self.side = -1;
        } else {
            self.b = (x, g);
            if self.side == 1 {
                self.a.1 *= 0.5;
            }
            self.side = 1;
        }
    }
}
