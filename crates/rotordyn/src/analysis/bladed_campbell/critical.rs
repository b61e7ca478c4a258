//! Critical speeds of the bladed Campbell diagram: crossings of a track's frequency with the
//! order line k·Ω, in each frame whose coordinates carry a real share of the mode's energy.
//!
//! - Inertial frame (rotor coordinates): the frequency a stationary observer sees on the rotor
//!   equals k·Ω, the critical speeds of the plain Campbell (k = 1: unbalance).
//! - Rotating frame (blade coordinates): the frequency the blades vibrate at equals k·Ω, the
//!   frequency at which a stationary k-lobed disturbance (engine order k) passes each blade.
//!   Such an excitation drives the nodal diameters d with k ≡ ±d (mod n) only
//!   ([`BladedCriticalSpeed::engine_order_match`]).

use rayon::prelude::*;
use serde::Serialize;

use super::{log_dec, BladedCampbellOptions, BladedTrack, Solve};
use crate::analysis::campbell::{mac, Illinois};
use crate::analysis::modal::{Frame, Mode, ModeKind, Whirl};
use crate::error::Result;

/// A frequency within this share of the mode's energy is not reported in a frame (unless it
/// is the track's own frame): a lateral mode's blades barely move, and their tiny motion
/// resonating with an engine order is no critical speed of that mode.
const MIN_SHARE: f64 = 0.1;

/// Relative residual |f − kΩ| / (kΩ) at which a crossing counts as converged.
pub const REFINE_TOL: f64 = 1e-9;

/// A crossing of a track's frequency with an order line.
#[derive(Debug, Clone, Serialize)]
pub struct BladedCriticalSpeed {
    /// Excitation order k.
    pub order: f64,
    /// Frame of the frequency that equals k·Ω (rotor coordinates: inertial; blades: rotating).
    pub frame: Frame,
    /// Rotor speed at the crossing, rad/s.
    pub speed_rad_s: f64,
    /// Rotor speed at the crossing, rpm.
    pub speed_rpm: f64,
    /// The mode's frequency in `frame` at the crossing (k·Ω up to `residual_rad_s`), rad/s.
    pub frequency_rad_s: f64,
    /// Index of the mode track.
    pub mode: usize,
    /// Kind of the mode at the crossing.
    pub kind: ModeKind,
    /// Nodal diameter of the mode at the crossing.
    pub nodal_diameter: Option<usize>,
    /// Whirl of the rotor motion at the crossing.
    pub whirl: Whirl,
    /// Logarithmic decrement per cycle in `frame`.
    pub log_dec: f64,
    /// Rotating frame, integer order k, one blade count n: whether k ≡ ±d (mod n), i.e. a
    /// stationary engine-order-k disturbance drives this nodal diameter d.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine_order_match: Option<bool>,
    /// |frequency − k·Ω| of the modal solution at the reported speed, rad/s.
    pub residual_rad_s: f64,
    /// The root solve met its tolerance (relative residual 1e-9, or the bracket shrank to
    /// round-off); false also for unrefined (interpolated) crossings.
    pub converged: bool,
}

/// Share of the mode's energy in the coordinates of `frame`.
fn share(m: &Mode, frame: Frame) -> f64 {
    match frame {
        Frame::Inertial => 1.0 - m.blade_energy_fraction(),
        Frame::Rotating => m.blade_energy_fraction(),
    }
}

/// One bracketed crossing to refine.
struct Job {
    track: usize,
    frame: Frame,
    order: f64,
    a: (f64, f64),
    b: (f64, f64),
    seg: usize,
}

/// All crossings of the tracks `modes` (per track, one mode per speed) with the orders.
pub(super) fn crossings(
    solve: &Solve<'_>,
    speeds: &[f64],
    modes: &[Vec<Mode>],
    tracks: &[BladedTrack],
    opts: &BladedCampbellOptions,
    n_blades: Option<usize>,
) -> Result<Vec<BladedCriticalSpeed>> {
    let mut jobs = Vec::new();
    for (t, ms) in modes.iter().enumerate() {
        for frame in [Frame::Inertial, Frame::Rotating] {
            for &order in &opts.orders {
                for s in 0..speeds.len().saturating_sub(1) {
                    let (m0, m1) = (&ms[s], &ms[s + 1]);
                    let own = tracks[t].frame == frame;
                    if !own && share(m0, frame).max(share(m1, frame)) < MIN_SHARE {
                        continue;
                    }
                    // Collective (0-ND) and torsional motion has the same frequency in both
                    // frames: reported once, in the track's frame.
                    let same = |m: &Mode| match (
                        m.frequency_in(Frame::Inertial),
                        m.frequency_in(Frame::Rotating),
                    ) {
                        (Some(a), Some(b)) => (a - b).abs() <= 1e-12 * a.abs().max(b.abs()),
                        _ => false,
                    };
                    if !own && same(m0) && same(m1) {
                        continue;
                    }
                    let (Some(f0), Some(f1)) = (m0.frequency_in(frame), m1.frequency_in(frame))
                    else {
                        continue;
                    };
                    let g0 = f0 - order * speeds[s];
                    let g1 = f1 - order * speeds[s + 1];
                    // A crossing at the last speed is found from the segment that ends there.
                    if (g0 == 0.0 && s == 0) || (g0 != 0.0 && (g0 > 0.0) != (g1 > 0.0)) {
                        jobs.push(Job {
                            track: t,
                            frame,
                            order,
                            a: (speeds[s], g0),
                            b: (speeds[s + 1], g1),
                            seg: s,
                        });
                    }
                }
            }
        }
    }
    let mut out: Vec<BladedCriticalSpeed> = jobs
        .par_iter()
        .map(|j| {
            let reference = &modes[j.track][j.seg];
            let (w, m, g, converged) = if opts.refine {
                refine(solve, j, reference)?
            } else {
                let w = j.a.0 + (j.b.0 - j.a.0) * j.a.1 / (j.a.1 - j.b.1);
                let g = j.a.1 + (j.b.1 - j.a.1) * (w - j.a.0) / (j.b.0 - j.a.0);
                (w, reference.clone(), g, false)
            };
            let f = m.frequency_in(j.frame).unwrap_or(j.order * w);
            Ok(BladedCriticalSpeed {
                order: j.order,
                frame: j.frame,
                speed_rad_s: w,
                speed_rpm: crate::units::rad_s_to_rpm(w),
                frequency_rad_s: f,
                mode: j.track,
                kind: m.kind,
                nodal_diameter: m.nodal_diameter(),
                whirl: m.whirl,
                log_dec: log_dec(m.eigenvalue_re, f),
                engine_order_match: engine_order_match(
                    j.frame,
                    j.order,
                    n_blades,
                    m.nodal_diameter(),
                ),
                residual_rad_s: g.abs(),
                converged,
            })
        })
        .collect::<Result<_>>()?;
    out.sort_by(|a, b| a.speed_rad_s.total_cmp(&b.speed_rad_s));
    Ok(out)
}

/// Whether engine order `k` drives nodal diameter `d` of an `n`-blade stage: k ≡ ±d (mod n).
pub fn engine_order_match(
    frame: Frame,
    k: f64,
    n: Option<usize>,
    d: Option<usize>,
) -> Option<bool> {
    let (n, d) = (n?, d?);
    if frame != Frame::Rotating || (k - k.round()).abs() > 1e-9 || n == 0 {
        return None;
    }
    let r = (k.round() as i64).rem_euclid(n as i64) as usize;
    Some(r == d || (n - r) % n == d)
}

/// Root of g(Ω) = f_frame(Ω) − kΩ between the bracket ends, by the Illinois variant of regula
/// falsi on the modal solution, following the mode by MAC to `reference`.
/// Returns (speed, mode, residual, converged).
fn refine(solve: &Solve<'_>, j: &Job, reference: &Mode) -> Result<(f64, Mode, f64, bool)> {
    let pick = |w: f64| -> Result<Option<(Mode, f64)>> {
        let modes = solve.flexible(w)?;
        Ok(modes
            .into_iter()
            .filter_map(|m| m.frequency_in(j.frame).map(|f| (m, f)))
            .max_by(|x, y| {
                mac(x.0.tracking_shape(), reference.tracking_shape())
                    .total_cmp(&mac(y.0.tracking_shape(), reference.tracking_shape()))
            }))
    };
    let mut bracket = Illinois::new(j.a, j.b);
    let mut best: Option<(f64, Mode, f64)> = None;
    for _ in 0..40 {
        let w = bracket.next_point();
        let Some((m, f)) = pick(w)? else { break };
        let g = f - j.order * w;
        let tol = REFINE_TOL * (j.order * w).max(1.0);
        if best.as_ref().is_none_or(|x| g.abs() < x.2.abs()) {
            best = Some((w, m, g));
        }
        if g.abs() <= tol {
            let (w, m, g) = best.expect("set above");
            return Ok((w, m, g, true));
        }
        if bracket.width() < 1e-12 * w.abs().max(1.0) {
            // The bracket is at round-off: g jumps here (e.g. Floquet step counts change
            // with speed); report the best point, flagged by its residual.
            break;
        }
        bracket.update(w, g);
    }
    match best {
        Some((w, m, g)) => {
            let ok = g.abs() <= REFINE_TOL * (j.order * w).max(1.0);
            Ok((w, m, g, ok))
        }
        None => Ok((j.a.0, reference.clone(), j.a.1, false)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engine_order_rule_on_four_blades() {
        let r = |k: f64, d: usize| engine_order_match(Frame::Rotating, k, Some(4), Some(d));
        // EO 1 → ND 1; EO 2 → ND 2; EO 3 ≡ −1 → ND 1; EO 4 ≡ 0 → ND 0; EO 5 ≡ 1 → ND 1.
        assert_eq!(r(1.0, 1), Some(true));
        assert_eq!(r(2.0, 2), Some(true));
        assert_eq!(r(3.0, 1), Some(true));
        assert_eq!(r(4.0, 0), Some(true));
        assert_eq!(r(5.0, 1), Some(true));
        assert_eq!(r(4.0, 2), Some(false));
        assert_eq!(r(1.0, 0), Some(false));
        assert_eq!(r(1.5, 1), None);
        assert_eq!(
            engine_order_match(Frame::Inertial, 1.0, Some(4), Some(1)),
            None
        );
    }
}
