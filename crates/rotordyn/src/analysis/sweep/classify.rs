//! Classification of a steady response from its once-per-revolution (Poincaré) samples and
//! its largest Lyapunov exponent: period-n, quasi-periodic or chaotic.

use serde::{Deserialize, Serialize};

/// What a steady response is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResponseClass {
    /// The Poincaré samples repeat after `period` revolutions (1: synchronous).
    Periodic,
    /// Not periodic within the longest period looked for, and no exponential divergence.
    QuasiPeriodic,
    /// Not periodic, and nearby trajectories diverge (largest Lyapunov exponent > 0).
    Chaotic,
    /// Not periodic, and nearby trajectories still converge (exponent < 0): the transient
    /// has not died out in the discarded revolutions (discard more).
    Unsettled,
}

/// Thresholds of [`classify`].
#[derive(Debug, Clone, Copy)]
pub struct ClassifyOptions {
    /// Longest period looked for, revolutions.
    pub max_period: usize,
    /// Samples that repeat to this fraction of the orbit's size count as one point.
    pub repeat_tol: f64,
    /// Largest Lyapunov exponent per revolution above which a non-periodic response is
    /// chaotic (below: quasi-periodic, whose exponent is 0 up to the estimate's error).
    pub chaos_per_rev: f64,
}

impl Default for ClassifyOptions {
    fn default() -> Self {
        // 1e-4 of the orbit's size: a settled periodic orbit repeats to the integrator's
        // tolerance (rtol ~1e-6 of its size) while a quasi-periodic one drifts by a good fraction of it within a
        // few revolutions. 0.01 per revolution: a finite-time Benettin estimate of a
        // quasi-periodic orbit is within a few 1e-3 per revolution of zero over the default
        // 64 revolutions.
        ClassifyOptions {
            max_period: 8,
            repeat_tol: 1e-4,
            chaos_per_rev: 0.01,
        }
    }
}

/// The smallest period (in samples) after which every sample of `samples` (rows of equal
/// length) repeats to `tol` × `size` (the orbit's size), if any up to `max_period`; needs at
/// least three repeats of the period among the samples. A zero `size` (no motion) is
/// period 1.
pub fn period_of(samples: &[Vec<f64>], max_period: usize, tol: f64, size: f64) -> Option<usize> {
    if size == 0.0 {
        return Some(1);
    }
    (1..=max_period).find(|&p| {
        samples.len() >= 3 * p
            && (p..samples.len()).all(|k| distance(&samples[k], &samples[k - p]) <= tol * size)
    })
}

/// The revolution-to-revolution differences shrink over the window (the largest of its
/// second half below half the largest of its first): a transient still dying out, which can
/// look periodic with a longer period to the repeat tolerance.
fn decaying(samples: &[Vec<f64>]) -> bool {
    let d: Vec<f64> = samples.windows(2).map(|w| distance(&w[1], &w[0])).collect();
    if d.len() < 4 {
        return false;
    }
    let (a, b) = d.split_at(d.len() / 2);
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    max(b) < 0.5 * max(a)
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Class and period of a response from its Poincaré `samples`, the size of its orbit (m)
/// and its largest Lyapunov exponent per revolution (None when not estimated: a
/// non-periodic response is then called quasi-periodic, never chaotic).
pub fn classify(
    samples: &[Vec<f64>],
    size: f64,
    lyapunov_per_rev: Option<f64>,
    opts: &ClassifyOptions,
) -> (ResponseClass, Option<usize>) {
    if period_of(samples, 1, opts.repeat_tol, size) == Some(1) {
        return (ResponseClass::Periodic, Some(1));
    }
    if decaying(samples) {
        return (ResponseClass::Unsettled, None);
    }
    if let Some(p) = period_of(samples, opts.max_period, opts.repeat_tol, size) {
        return (ResponseClass::Periodic, Some(p));
    }
    match lyapunov_per_rev {
        Some(l) if l > opts.chaos_per_rev => (ResponseClass::Chaotic, None),
        Some(l) if l < -opts.chaos_per_rev => (ResponseClass::Unsettled, None),
        _ => (ResponseClass::QuasiPeriodic, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periods_are_found_and_irrational_rotations_are_not_periodic() {
        let opts = ClassifyOptions::default();
        let circle = |k: usize, rot: f64| {
            let a = rot * k as f64;
            vec![1e-4 * a.cos(), 1e-4 * a.sin()]
        };
        let tau = std::f64::consts::TAU;
        // Period 1, 2, 3: rotations by 0, 1/2, 1/3 of a turn per revolution.
        for p in [1usize, 2, 3] {
            let s: Vec<Vec<f64>> = (0..60).map(|k| circle(k, tau / p as f64)).collect();
            assert_eq!(
                classify(&s, 1e-4, None, &opts),
                (ResponseClass::Periodic, Some(p))
            );
        }
        // The golden-ratio rotation never repeats: quasi-periodic with a zero exponent,
        // chaotic with a clearly positive one.
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let s: Vec<Vec<f64>> = (0..60).map(|k| circle(k, tau * g)).collect();
        assert_eq!(
            classify(&s, 1e-4, Some(1e-3), &opts).0,
            ResponseClass::QuasiPeriodic
        );
        assert_eq!(
            classify(&s, 1e-4, Some(0.2), &opts).0,
            ResponseClass::Chaotic
        );
        assert_eq!(
            classify(&s, 1e-4, Some(-0.2), &opts).0,
            ResponseClass::Unsettled
        );
    }
}
