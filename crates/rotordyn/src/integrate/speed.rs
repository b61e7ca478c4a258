//! Imposed rotor speed Ω(t): constant, a linear run-up / coast-down, or a piecewise-linear
//! profile of ramps and holds (run up, hold, coast down).

use serde::Serialize;

use crate::error::{Error, Result};

/// Rotor speed as a function of time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum SpeedProfile {
    /// Ω constant, rad/s.
    Constant(f64),
    /// Ω from `from` to `to` (rad/s) linearly over `duration` s, then held at `to`.
    Linear {
        /// Start speed, rad/s.
        from: f64,
        /// End speed, rad/s.
        to: f64,
        /// Time of the ramp, s.
        duration: f64,
    },
    /// Consecutive linear segments (ramps and holds), then held at the last speed.
    Piecewise(Piecewise),
}

/// Most segments of a [`Piecewise`] profile.
pub const MAX_SEGMENTS: usize = 32;

/// One segment of a [`Piecewise`] profile: Ω from `from` to `to` linearly over `duration`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Segment {
    /// Speed at the start, rad/s.
    pub from: f64,
    /// Speed at the end, rad/s (equal to `from`: a hold).
    pub to: f64,
    /// Length, s.
    pub duration: f64,
}

/// A continuous piecewise-linear speed profile (fixed capacity, so [`SpeedProfile`] stays
/// `Copy`): segment k starts at the end of segment k − 1 with its end speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piecewise {
    seg: [Segment; MAX_SEGMENTS],
    /// Start time of each segment, s.
    start: [f64; MAX_SEGMENTS],
    /// Rotor angle at the start of each segment, rad.
    angle0: [f64; MAX_SEGMENTS],
    len: usize,
}

impl Serialize for Piecewise {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.segments().serialize(s)
    }
}

impl Piecewise {
    /// The profile of `segments`, checked: 1 to [`MAX_SEGMENTS`] segments, speeds finite and
    /// ≥ 0, durations finite and > 0, each segment starting at the speed the previous ends.
    pub fn new(segments: &[Segment]) -> Result<Piecewise> {
        if segments.is_empty() || segments.len() > MAX_SEGMENTS {
            return Err(Error::Argument(format!(
                "speed profile: {} segments: need 1 to {MAX_SEGMENTS}",
                segments.len()
            )));
        }
        let mut p = Piecewise {
            seg: [Segment::default(); MAX_SEGMENTS],
            start: [0.0; MAX_SEGMENTS],
            angle0: [0.0; MAX_SEGMENTS],
            len: segments.len(),
        };
        let (mut t, mut eta) = (0.0, 0.0);
        for (k, s) in segments.iter().enumerate() {
            let n = k + 1;
            if !(s.from.is_finite() && s.to.is_finite() && s.from >= 0.0 && s.to >= 0.0) {
                return Err(Error::Argument(format!(
                    "speed profile: segment {n}: speeds {} → {} rad/s: need finite speeds ≥ 0",
                    s.from, s.to
                )));
            }
            if !(s.duration.is_finite() && s.duration > 0.0) {
                return Err(Error::Argument(format!(
                    "speed profile: segment {n}: duration {} s: need a finite time > 0",
                    s.duration
                )));
            }
            if k > 0 {
                let prev = segments[k - 1].to;
                if (s.from - prev).abs() > 1e-12 * prev.abs().max(s.from.abs()) {
                    return Err(Error::Argument(format!(
                        "speed profile: segment {n} starts at {} rad/s but segment {k} ends at \
                         {prev} rad/s: the speed must be continuous (a jump would need an \
                         infinite angular acceleration)",
                        s.from
                    )));
                }
            }
            p.seg[k] = *s;
            p.start[k] = t;
            p.angle0[k] = eta;
            eta += 0.5 * (s.from + s.to) * s.duration;
            t += s.duration;
        }
        Ok(p)
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.seg[..self.len]
    }

    /// Total length of the segments, s.
    pub fn duration(&self) -> f64 {
        self.start[self.len - 1] + self.seg[self.len - 1].duration
    }

    /// Index of the segment holding `t` (the first for t < 0, the last for t past the end;
    /// each segment holds [start, end)).
    fn find(&self, t: f64) -> usize {
        (1..self.len)
            .rev()
            .find(|&k| t >= self.start[k])
            .unwrap_or(0)
    }

    fn speed(&self, t: f64) -> f64 {
        let k = self.find(t);
        let s = &self.seg[k];
        s.from + (s.to - s.from) * ((t - self.start[k]) / s.duration).clamp(0.0, 1.0)
    }

    fn accel(&self, t: f64) -> f64 {
        let k = self.find(t);
        let s = &self.seg[k];
        if (0.0..s.duration).contains(&(t - self.start[k])) {
            (s.to - s.from) / s.duration
        } else {
            0.0
        }
    }

    fn angle(&self, t: f64) -> f64 {
        let k = self.find(t);
        let s = &self.seg[k];
        let a = (s.to - s.from) / s.duration;
        let tau = t - self.start[k];
        if tau <= s.duration {
            self.angle0[k] + s.from * tau + 0.5 * a * tau * tau
        } else {
            self.angle0[k]
                + s.from * s.duration
                + 0.5 * a * s.duration * s.duration
                + s.to * (tau - s.duration)
        }
    }
}

impl SpeedProfile {
    /// Ω(t), rad/s.
    pub fn speed(&self, t: f64) -> f64 {
        match *self {
            SpeedProfile::Constant(w) => w,
            SpeedProfile::Linear { from, to, duration } => {
                from + (to - from) * (t / duration).clamp(0.0, 1.0)
            }
            SpeedProfile::Piecewise(ref p) => p.speed(t),
        }
    }

    /// Ω̇(t), rad/s².
    pub fn accel(&self, t: f64) -> f64 {
        match *self {
            SpeedProfile::Constant(_) => 0.0,
            SpeedProfile::Linear { from, to, duration } => {
                if (0.0..duration).contains(&t) {
                    (to - from) / duration
                } else {
                    0.0
                }
            }
            SpeedProfile::Piecewise(ref p) => p.accel(t),
        }
    }

    /// Rotor angle η(t) = ∫₀ᵗ Ω dt, rad.
    pub fn angle(&self, t: f64) -> f64 {
        match *self {
            SpeedProfile::Constant(w) => w * t,
            SpeedProfile::Linear { from, to, duration } => {
                let a = (to - from) / duration;
                if t <= duration {
                    from * t + 0.5 * a * t * t
                } else {
                    from * duration + 0.5 * a * duration * duration + to * (t - duration)
                }
            }
            SpeedProfile::Piecewise(ref p) => p.angle(t),
        }
    }

    /// The speed when it never changes, rad/s.
    pub fn constant_speed(&self) -> Option<f64> {
        match *self {
            SpeedProfile::Constant(w) => Some(w),
            _ => None,
        }
    }

    /// Whether the speed changes at some time (a run-up, coast-down or profile with a ramp).
    pub fn varies(&self) -> bool {
        self.first_ramp().is_some()
    }

    /// Start and end speed of the first segment where the speed changes, rad/s.
    pub fn first_ramp(&self) -> Option<(f64, f64)> {
        match *self {
            SpeedProfile::Constant(_) => None,
            SpeedProfile::Linear { from, to, .. } => (from != to).then_some((from, to)),
            SpeedProfile::Piecewise(ref p) => p
                .segments()
                .iter()
                .find(|s| s.from != s.to)
                .map(|s| (s.from, s.to)),
        }
    }

    /// Highest speed over [0, `duration`], rad/s.
    pub fn max_speed(&self, duration: f64) -> f64 {
        let ends = self.speed(0.0).max(self.speed(duration));
        match *self {
            SpeedProfile::Piecewise(ref p) => (0..p.len)
                .filter(|&k| p.start[k] <= duration)
                .fold(ends, |m, k| m.max(p.seg[k].from)),
            _ => ends,
        }
    }

    /// Largest |Ω̇| over the run, rad/s².
    pub fn max_accel(&self) -> f64 {
        match *self {
            SpeedProfile::Constant(_) => 0.0,
            SpeedProfile::Linear { from, to, duration } => ((to - from) / duration).abs(),
            SpeedProfile::Piecewise(ref p) => p
                .segments()
                .iter()
                .fold(0.0, |m, s| m.max(((s.to - s.from) / s.duration).abs())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_is_the_integral_of_speed() {
        let p = SpeedProfile::Linear {
            from: 10.0,
            to: 50.0,
            duration: 2.0,
        };
        // Trapezoid rule on a piecewise-linear Ω is exact when the kink is a grid point.
        let n = 3000; // h = 1 ms: the kink at t = 2 s is a grid point
        let h = 3.0 / n as f64;
        let mut int = 0.0;
        for i in 0..n {
            int += 0.5 * h * (p.speed(i as f64 * h) + p.speed((i + 1) as f64 * h));
        }
        assert!((int - p.angle(3.0)).abs() < 1e-9);
        assert_eq!(p.accel(1.0), 20.0);
        assert_eq!(p.accel(2.5), 0.0);
    }
}
