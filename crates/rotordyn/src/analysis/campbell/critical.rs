//! Critical speeds of the Campbell diagram: crossings of a track's frequency with the order
//! line k·Ω, refined by the Illinois variant of regula falsi on the modal solution.
//!
//! Without blades a track has one frequency (the damped frequency; k = 1: unbalance). With
//! blade stages a crossing is sought in each frame whose coordinates carry a real share of
//! the mode's energy:
//! - inertial frame (rotor coordinates): the frequency a stationary observer sees on the
//!   rotor equals k·Ω, the critical speeds of the plain Campbell;
//! - rotating frame (blade coordinates): the frequency the blades vibrate at equals k·Ω, the
//!   frequency at which a stationary k-lobed disturbance (engine order k) passes each blade.
//!   Such an excitation drives the nodal diameters d with k ≡ ±d (mod n) only
//!   ([`super::BladeCrossing::engine_order_match`]).

use rayon::prelude::*;

use super::sweep::Sweep;
use super::tracking::{log_dec, mac};
use super::types::{BladeCrossing, CampbellOptions, CriticalSpeed, NotCritical, Track};
use crate::analysis::modal::{Frame, Mode};
use crate::error::Result;

/// A frequency within this share of the mode's energy is not reported in a frame (unless it
/// is the track's own frame): a lateral mode's blades barely move, and their tiny motion
/// resonating with an engine order is no critical speed of that mode.
const MIN_SHARE: f64 = 0.1;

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

/// Whether `m` has the same frequency in both frames (collective and torsional motion).
fn same_in_both(m: &Mode) -> bool {
    match (
        m.frequency_in(Frame::Inertial),
        m.frequency_in(Frame::Rotating),
    ) {
        (Some(a), Some(b)) => (a - b).abs() <= 1e-12 * a.abs().max(b.abs()),
        _ => false,
    }
}

/// The bracketed crossings of the tracks `modes` (per track, one mode per speed).
fn jobs(speeds: &[f64], modes: &[Vec<Mode>], tracks: &[Track], orders: &[f64]) -> Vec<Job> {
    let mut jobs = Vec::new();
    for (t, ms) in modes.iter().enumerate() {
        let own_frame = tracks[t]
            .blades
            .as_ref()
            .map_or(Frame::Inertial, |b| b.frame);
        for frame in [Frame::Inertial, Frame::Rotating] {
            for &order in orders {
                for s in 0..speeds.len().saturating_sub(1) {
                    let (m0, m1) = (&ms[s], &ms[s + 1]);
                    let own = own_frame == frame;
                    if !own && share(m0, frame).max(share(m1, frame)) < MIN_SHARE {
                        continue;
                    }
                    // Collective (0-ND) and torsional motion has the same frequency in both
                    // frames: reported once, in the track's frame.
                    if !own && same_in_both(m0) && same_in_both(m1) {
                        continue;
                    }
                    let (Some(f0), Some(f1)) = (m0.frequency_in(frame), m1.frequency_in(frame))
                    else {
                        continue;
                    };
                    let g0 = f0 - order * speeds[s];
                    let g1 = f1 - order * speeds[s + 1];
                    // A crossing at a grid speed is found once: from the segment that ends
                    // there (or, at the first speed, the one that starts there).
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
    jobs
}

/// All crossings of the tracks `modes` (per track, one mode per speed) with the orders.
pub(super) fn crossings(
    sweep: &dyn Sweep,
    speeds: &[f64],
    modes: &[Vec<Mode>],
    tracks: &[Track],
    opts: &CampbellOptions,
    n_blades: Option<usize>,
) -> Result<Vec<CriticalSpeed>> {
    let frames = sweep.tuning().frames;
    let mut out: Vec<CriticalSpeed> = jobs(speeds, modes, tracks, &opts.orders)
        .par_iter()
        .map(|j| {
            let reference = &modes[j.track][j.seg];
            let (w, m, g, converged) = if opts.refine {
                refine(sweep, j, reference)?
            } else {
                let w = j.a.0 + (j.b.0 - j.a.0) * j.a.1 / (j.a.1 - j.b.1);
                let g = j.a.1 + (j.b.1 - j.a.1) * (w - j.a.0) / (j.b.0 - j.a.0);
                (w, reference.clone(), g, false)
            };
            let f = m.frequency_in(j.frame).unwrap_or(j.order * w);
            let blades = frames.then(|| BladeCrossing {
                frame: j.frame,
                frequency_rad_s: f,
                nodal_diameter: m.nodal_diameter(),
                engine_order_match: engine_order_match(
                    j.frame,
                    j.order,
                    n_blades,
                    m.nodal_diameter(),
                ),
                residual_rad_s: g.abs(),
                converged,
            });
            Ok(CriticalSpeed {
                order: j.order,
                speed_rad_s: w,
                speed_rpm: crate::units::rad_s_to_rpm(w),
                mode: j.track,
                whirl: m.whirl,
                kind: m.kind,
                log_dec: if frames {
                    log_dec(m.eigenvalue_re, f)
                } else {
                    m.log_dec
                },
                // The API 684 marks are those of a lateral analysis of a finite-element rotor.
                not_critical: if frames {
                    None
                } else {
                    NotCritical::of(m.kind, m.log_dec)
                },
                blades,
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
/// falsi on the modal solution, following the mode by MAC to `reference`, stopped by the
/// form's [`super::sweep::RefineRule`]. Returns (speed, mode, residual, converged).
fn refine(sweep: &dyn Sweep, j: &Job, reference: &Mode) -> Result<(f64, Mode, f64, bool)> {
    let rule = sweep.tuning().refine;
    let pick = |w: f64| -> Result<Option<(Mode, f64)>> {
        let modes = sweep.flexible(w)?;
        Ok(modes
            .into_iter()
            .filter_map(|m| m.frequency_in(j.frame).map(|f| (m, f)))
            .max_by(|x, y| {
                mac(x.0.tracking_shape(), reference.tracking_shape())
                    .total_cmp(&mac(y.0.tracking_shape(), reference.tracking_shape()))
            }))
    };
    let tol = |w: f64| {
        let scale = if rule.per_order { j.order * w } else { w };
        rule.residual * scale.max(1.0)
    };
    let mut bracket = Illinois::new(j.a, j.b);
    let mut best: Option<(f64, Mode, f64)> = None;
    for _ in 0..rule.iterations {
        let w = bracket.next_point();
        let Some((m, f)) = pick(w)? else { break };
        let g = f - j.order * w;
        if !rule.keep_best || best.as_ref().is_none_or(|x| g.abs() < x.2.abs()) {
            best = Some((w, m, g));
        }
        if g.abs() <= tol(w) {
            let (w, m, g) = best.expect("set above");
            return Ok((w, m, g, true));
        }
        if bracket.width() < rule.width * w.abs().max(1.0) {
            // The bracket is at round-off: g jumps here (e.g. Floquet step counts change
            // with speed); report the best point, flagged by its residual.
            break;
        }
        bracket.update(w, g);
    }
    match best {
        Some((w, m, g)) => {
            let ok = g.abs() <= tol(w);
            Ok((w, m, g, ok))
        }
        None => Ok((j.a.0, reference.clone(), j.a.1, false)),
    }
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
