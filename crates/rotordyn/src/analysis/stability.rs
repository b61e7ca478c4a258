//! API 617 level I stability: log decrement of the first forward lateral mode against a
//! destabilizing cross-coupled stiffness q, the q0 at which it reaches zero, the anticipated
//! cross-coupling q_A (modified Alford/Wachel) and the level I verdict.
//!
//! The cross-coupling is an extra linear element to ground with kxy = +q, kyx = −q (split evenly
//! over the chosen nodes). With the force f = −K u it does positive work on forward whirl.

use faer::c64;
use rayon::prelude::*;
use serde::Serialize;

use super::campbell::mac;
use super::modal::{modal, ModalOptions, Mode, ModeKind, Whirl};
use crate::assembly::RotorSystem;
use crate::error::{Error, Result};
use crate::model::{Bearing, BearingKind, Coefficient, Model};
use crate::units::rad_s_to_rpm;

/// Minimum log decrement at q_A for level I (API 617: δ_A < 0.1 calls for level II).
pub const MIN_LOG_DEC: f64 = 0.1;
/// Minimum q0/q_A for level I (API 617: q0/q_A < 2 calls for level II).
pub const MIN_RATIO: f64 = 2.0;

/// One stage (impeller, or blade row) for the anticipated cross-coupling.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Stage {
    /// Rated power of the stage, W.
    pub power_w: f64,
    /// Impeller (or blade pitch) diameter D_c, m.
    pub diameter_m: f64,
    /// Effective height H_c (the smaller of impeller discharge and diffuser width), m.
    pub height_m: f64,
    /// Discharge/suction gas density ratio ρ_d/ρ_s (1 for axial stages and turbines).
    pub density_ratio: f64,
}

/// Anticipated cross-coupling q_A = Σ B_c C P (ρ_d/ρ_s)/(D_c H_c N) in N/m, C = 60/(2π)
/// (SI: P in W, D_c and H_c in m, N in rpm); API 617 uses B_c = 3 for centrifugal impellers,
/// 1.5 for axial stages and turbines.
pub fn anticipated_cross_coupling(stages: &[Stage], speed_rpm: f64, b_c: f64) -> Result<f64> {
    let pos = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(Error::Argument(format!(
                "{name} = {v}: must be a finite positive number"
            )))
        }
    };
    pos("speed_rpm", speed_rpm)?;
    pos("b_c", b_c)?;
    if stages.is_empty() {
        return Err(Error::Argument(
            "anticipated cross-coupling: no stages given".into(),
        ));
    }
    let c = 60.0 / (2.0 * std::f64::consts::PI);
    let mut q = 0.0;
    for s in stages {
        pos("stage power_w", s.power_w)?;
        pos("stage diameter_m", s.diameter_m)?;
        pos("stage height_m", s.height_m)?;
        pos("stage density_ratio", s.density_ratio)?;
        q += b_c * c * s.power_w * s.density_ratio / (s.diameter_m * s.height_m * speed_rpm);
    }
    Ok(q)
}

/// Options of [`stability`].
#[derive(Debug, Clone)]
pub struct StabilityOptions {
    /// Rotor speed of the assessment (the maximum continuous speed), rad/s.
    pub speed_rad_s: f64,
    /// Shaft nodes that share the cross-coupling equally.
    pub nodes: Vec<usize>,
    /// Total cross-coupling values of the sweep, N/m (non-negative, increasing).
    pub q_values: Vec<f64>,
    /// Anticipated cross-coupling q_A, N/m, for the verdict.
    pub q_anticipated: Option<f64>,
}

/// One point of the sweep.
#[derive(Debug, Clone, Serialize)]
pub struct StabilityPoint {
    /// Total cross-coupling, N/m.
    pub q_n_m: f64,
    /// Log decrement of the first forward mode.
    pub log_dec_forward: f64,
    /// Damped frequency of the first forward mode, rad/s.
    pub frequency_forward_rad_s: f64,
    /// Log decrement of the first backward mode (`None` if not found).
    pub log_dec_backward: Option<f64>,
    /// MAC of the forward mode with the previous point (tracking confidence).
    pub mac: f64,
}

/// Level I verdict.
#[derive(Debug, Clone, Serialize)]
pub struct LevelOne {
    /// Anticipated cross-coupling q_A, N/m.
    pub q_anticipated_n_m: f64,
    /// Log decrement of the first forward mode at q_A.
    pub log_dec_at_q_anticipated: f64,
    /// q0/q_A (`None` when q0 lies beyond the sweep: at least q_max/q_A).
    pub ratio: Option<f64>,
    /// δ_A ≥ 0.1 and q0/q_A ≥ 2.
    pub pass: bool,
}

/// Result of [`stability`].
#[derive(Debug, Clone, Serialize)]
pub struct StabilityResult {
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Nodes carrying the cross-coupling.
    pub nodes: Vec<usize>,
    /// The sweep.
    pub points: Vec<StabilityPoint>,
    /// Cross-coupling at which the forward log decrement reaches zero, N/m (`None` if not
    /// within the sweep).
    pub q0_n_m: Option<f64>,
    /// The forward mode is unstable, or undamped (log dec ≤ 1e-9), at the first q of the sweep.
    pub unstable_at_zero: bool,
    /// Level I verdict when q_A was given.
    pub level_one: Option<LevelOne>,
}

/// A copy of `model` with cross-coupling `q` (N/m, total) split over `nodes`.
pub fn with_cross_coupling(model: &Model, nodes: &[usize], q: f64) -> Model {
    let mut m = model.clone();
    let qn = q / nodes.len().max(1) as f64;
    for &node in nodes {
        use Coefficient::Constant as C;
        m.bearings.push(Bearing {
            node,
            link: None,
            kind: BearingKind::Seal,
            speeds: vec![],
            k: [C(0.0), C(qn), C(-qn), C(0.0)],
            c: [C(0.0), C(0.0), C(0.0), C(0.0)],
            m: [C(0.0), C(0.0), C(0.0), C(0.0)],
            axial: [C(0.0), C(0.0)],
            tag: "cross-coupling".into(),
        });
    }
    m
}

fn modes_at(model: &Model, nodes: &[usize], q: f64, speed: f64) -> Result<Vec<Mode>> {
    let sys = RotorSystem::assemble(&with_cross_coupling(model, nodes, q))?;
    Ok(modal(&sys, &ModalOptions::default().at(speed))?
        .flexible()
        .cloned()
        .collect())
}

fn lateral(m: &Mode) -> bool {
    matches!(m.kind, ModeKind::Lateral | ModeKind::Coupled)
}

/// Lowest-frequency lateral mode of the given whirl.
fn first_of(modes: &[Mode], whirl: Whirl) -> Option<&Mode> {
    modes
        .iter()
        .filter(|m| lateral(m) && m.whirl == whirl)
        .min_by(|a, b| {
            a.damped_frequency_rad_s
                .total_cmp(&b.damped_frequency_rad_s)
        })
}

/// The mode best matching `shape` by MAC, with its MAC.
fn best_match<'a>(modes: &'a [Mode], shape: &[c64]) -> Option<(&'a Mode, f64)> {
    modes
        .iter()
        .map(|m| (m, mac(shape, &m.shape)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// Tracks a mode through `all` (one entry per q of `qs`) by MAC from a reference index where
/// `whirl` identifies it; returns the track and the reference index.
///
/// The reference is the first q > 0 with such a mode: at q = 0 an isotropic rotor has degenerate
/// forward/backward pairs whose computed shapes (and so whirl) are arbitrary mixtures, while
/// q > 0 splits them.
fn track(all: &[Vec<Mode>], qs: &[f64], whirl: Whirl) -> Option<(Vec<(Mode, f64)>, usize)> {
    let found = |i: &usize| first_of(&all[*i], whirl).is_some();
    let start = (0..all.len())
        .filter(|&i| qs[i] > 0.0)
        .find(found)
        .or_else(|| (0..all.len()).find(found))?;
    let mut out: Vec<Option<(Mode, f64)>> = vec![None; all.len()];
    out[start] = Some((first_of(&all[start], whirl)?.clone(), 1.0));
    for i in (start + 1)..all.len() {
        let prev = out[i - 1].as_ref()?.0.shape.clone();
        let (m, v) = best_match(&all[i], &prev)?;
        out[i] = Some((m.clone(), v));
    }
    for i in (0..start).rev() {
        let prev = out[i + 1].as_ref()?.0.shape.clone();
        let (m, v) = best_match(&all[i], &prev)?;
        out[i] = Some((m.clone(), v));
    }
    Some((out.into_iter().collect::<Option<Vec<_>>>()?, start))
}

/// Log decrement sweep of the first forward mode against cross-coupling, q0 and level I verdict.
pub fn stability(model: &Model, opts: &StabilityOptions) -> Result<StabilityResult> {
    let speed = opts.speed_rad_s;
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(Error::Argument(format!(
            "stability speed = {speed} rad/s: must be finite and non-negative"
        )));
    }
    if opts.nodes.is_empty() {
        return Err(Error::Argument(
            "stability: no node given for the cross-coupling".into(),
        ));
    }
    let n_nodes = model.n_shaft_nodes();
    if let Some(n) = opts.nodes.iter().find(|n| **n >= n_nodes) {
        return Err(Error::Argument(format!(
            "stability node = {n}: must be a shaft node 0..{}",
            n_nodes.saturating_sub(1)
        )));
    }
    let qs = &opts.q_values;
    if qs.len() < 2 {
        return Err(Error::Argument(format!(
            "stability: {} cross-coupling values; at least 2 are needed",
            qs.len()
        )));
    }
    if qs[0] < 0.0
        || qs
            .windows(2)
            .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
        || !qs[qs.len() - 1].is_finite()
    {
        return Err(Error::Argument(
            "stability q values: must be finite, non-negative and strictly increasing".into(),
        ));
    }
    if let Some(qa) = opts.q_anticipated {
        if !(qa.is_finite() && qa > 0.0) {
            return Err(Error::Argument(format!(
                "anticipated cross-coupling q_A = {qa} N/m: must be a finite positive number"
            )));
        }
    }
    let all: Vec<Vec<Mode>> = qs
        .par_iter()
        .map(|&q| modes_at(model, &opts.nodes, q, speed))
        .collect::<Result<_>>()?;
    let (fwd, start) = track(&all, qs, Whirl::Forward).ok_or_else(|| {
        Error::Numerical(format!(
            "no forward lateral mode found at {:.1} rpm for any q of the sweep",
            rad_s_to_rpm(speed)
        ))
    })?;
    let bwd = track(&all, qs, Whirl::Backward).map(|t| t.0);
    let points: Vec<StabilityPoint> = qs
        .iter()
        .enumerate()
        .map(|(i, &q)| StabilityPoint {
            q_n_m: q,
            log_dec_forward: fwd[i].0.log_dec,
            frequency_forward_rad_s: fwd[i].0.damped_frequency_rad_s,
            log_dec_backward: bwd.as_ref().map(|b| b[i].0.log_dec),
            mac: fwd[i].1,
        })
        .collect();
    // Log decrement at any q, tracked by MAC from the nearest sweep point below (not below the
    // reference, whose shape is unambiguous).
    let log_dec_at = |q: f64| -> Result<f64> {
        let i = qs.iter().rposition(|&x| x <= q).unwrap_or(0).max(start);
        let modes = modes_at(model, &opts.nodes, q, speed)?;
        let (m, _) = best_match(&modes, &fwd[i].0.shape)
            .ok_or_else(|| Error::Numerical(format!("no flexible mode at q = {q} N/m")))?;
        Ok(m.log_dec)
    };
    // Log decs within 1e-9 of zero are round-off of an undamped (marginal) mode.
    let unstable_at_zero = points[0].log_dec_forward <= 1e-9;
    let mut q0 = None;
    if !unstable_at_zero {
        if let Some(i) = points.windows(2).position(|w| w[1].log_dec_forward <= 0.0) {
            q0 = Some(regula_falsi(
                (qs[i], points[i].log_dec_forward),
                (qs[i + 1], points[i + 1].log_dec_forward),
                &log_dec_at,
            )?);
        }
    } else {
        q0 = Some(qs[0]);
    }
    let level_one = match opts.q_anticipated {
        None => None,
        Some(qa) => {
            let d = log_dec_at(qa)?;
            let ratio = q0.map(|q| q / qa);
            // q0 beyond the sweep: the ratio is at least q_max/q_A.
            let ratio_ok = ratio.unwrap_or(qs[qs.len() - 1] / qa) >= MIN_RATIO;
            Some(LevelOne {
                q_anticipated_n_m: qa,
                log_dec_at_q_anticipated: d,
                ratio,
                pass: d >= MIN_LOG_DEC && ratio_ok && !unstable_at_zero,
            })
        }
    };
    Ok(StabilityResult {
        speed_rad_s: speed,
        nodes: opts.nodes.clone(),
        points,
        q0_n_m: q0,
        unstable_at_zero,
        level_one,
    })
}

/// Root of f in [a, b] with f(a) > 0 ≥ f(b), by the Illinois variant of regula falsi.
fn regula_falsi(a: (f64, f64), b: (f64, f64), f: &dyn Fn(f64) -> Result<f64>) -> Result<f64> {
    let ((mut xa, mut fa), (mut xb, mut fb)) = (a, b);
    if fb == 0.0 {
        return Ok(xb);
    }
    let mut side = 0;
    for _ in 0..100 {
        let x = xb - fb * (xb - xa) / (fb - fa);
        let fx = f(x)?;
        // Stop at 1e-12 of the bracket scale or an exact zero: log dec is smooth in q.
        if fx == 0.0 || (xb - xa).abs() < 1e-12 * xb.abs().max(1.0) {
            return Ok(x);
        }
        if fx > 0.0 {
            xa = x;
            fa = fx;
            if side == 1 {
                fb /= 2.0;
            }
            side = 1;
        } else {
            xb = x;
            fb = fx;
            if side == -1 {
                fa /= 2.0;
            }
            side = -1;
        }
        if fx.abs() < 1e-12 {
            return Ok(x);
        }
    }
    Ok(xb - fb * (xb - xa) / (fb - fa))
}
