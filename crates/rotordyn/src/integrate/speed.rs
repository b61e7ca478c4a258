//! Imposed rotor speed Ω(t): constant, or a linear run-up / coast-down.

use serde::Serialize;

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
}

impl SpeedProfile {
    /// Ω(t), rad/s.
    pub fn speed(&self, t: f64) -> f64 {
        match *self {
            SpeedProfile::Constant(w) => w,
            SpeedProfile::Linear { from, to, duration } => {
                from + (to - from) * (t / duration).clamp(0.0, 1.0)
            }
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
