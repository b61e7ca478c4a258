//! Once-per-revolution (Poincaré) sampling: the response read each time the rotor angle
//! passes the same position, interpolated between output samples.

use serde::Serialize;

use crate::error::{Error, Result};

/// Value of `series` at fractional sample index `s`: cubic Lagrange interpolation on the four
/// nearest samples (linear for fewer than four samples; clamped to the record).
pub fn interpolate(series: &[f64], s: f64) -> f64 {
    let n = series.len();
    match n {
        0 => return f64::NAN,
        1 => return series[0],
        _ => {}
    }
    let s = s.clamp(0.0, (n - 1) as f64);
    if n < 4 {
        let i = (s.floor() as usize).min(n - 2);
        let u = s - i as f64;
        return series[i] + u * (series[i + 1] - series[i]);
    }
    let i0 = (s.floor() as usize).saturating_sub(1).min(n - 4);
    // Local coordinate with nodes at −1, 0, 1, 2.
    let u = s - (i0 + 1) as f64;
    let l = [
        -u * (u - 1.0) * (u - 2.0) / 6.0,
        (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0,
        -(u + 1.0) * u * (u - 2.0) / 2.0,
        (u + 1.0) * u * (u - 1.0) / 6.0,
    ];
    l.iter().zip(&series[i0..i0 + 4]).map(|(a, b)| a * b).sum()
}

/// Fractional sample indices at which the non-decreasing rotor `angle` (rad) passes
/// `phase` + 2πk, for every whole k in the record.
pub fn once_per_rev(angle: &[f64], phase: f64) -> Vec<f64> {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut out = vec![];
    if angle.len() < 2 || !angle.iter().all(|a| a.is_finite()) {
        return out;
    }
    // First crossing at or after the start.
    let mut k = ((angle[0] - phase) / two_pi).ceil();
    for i in 0..angle.len() - 1 {
        let (a0, a1) = (angle[i], angle[i + 1]);
        if a1 <= a0 {
            continue;
        }
        loop {
            let target = phase + k * two_pi;
            // Half-open [a0, a1): a crossing on a sample is counted once.
            let last = i + 2 == angle.len();
            if target < a0 || target > a1 || (target == a1 && !last) {
                break;
            }
            // Newton on the cubic interpolant of the angle, slope of the chord (the angle is
            // nearly linear between samples, so this converges in a few steps).
            let slope = a1 - a0;
            let mut u = (target - a0) / slope;
            for _ in 0..30 {
                let step = (interpolate(angle, i as f64 + u) - target) / slope;
                u = (u - step).clamp(0.0, 1.0);
                if step.abs() < 1e-14 {
                    break;
                }
            }
            out.push(i as f64 + u);
            k += 1.0;
        }
    }
    out
}

/// Once-per-revolution samples of several channels.
#[derive(Debug, Clone, Serialize)]
pub struct PoincareSamples {
    /// Sample times, s.
    pub times_s: Vec<f64>,
    /// Each channel's values at those times.
    pub values: Vec<Vec<f64>>,
}

impl PoincareSamples {
    /// Samples `channels` (each as long as `times`) each time `angle` passes `phase` + 2πk.
    pub fn sample(
        times: &[f64],
        angle: &[f64],
        channels: &[&[f64]],
        phase: f64,
    ) -> Result<PoincareSamples> {
        if angle.len() != times.len() || channels.iter().any(|c| c.len() != times.len()) {
            return Err(Error::Argument(format!(
                "Poincaré sampling: {} times, {} angles and channels of lengths {:?} must agree",
                times.len(),
                angle.len(),
                channels.iter().map(|c| c.len()).collect::<Vec<_>>()
            )));
        }
        let at = once_per_rev(angle, phase);
        Ok(PoincareSamples {
            times_s: at.iter().map(|&s| interpolate(times, s)).collect(),
            values: channels
                .iter()
                .map(|c| at.iter().map(|&s| interpolate(c, s)).collect())
                .collect(),
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.times_s.len()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.times_s.is_empty()
    }
}

/// Smallest period p ≤ `max_period` (in revolutions) with every channel's sample i + p within
/// `tol` of sample i, over at least two periods of samples; None if the samples repeat with none.
pub fn poincare_period(values: &[Vec<f64>], tol: f64, max_period: usize) -> Option<usize> {
    let n = values.iter().map(Vec::len).min()?;
    (1..=max_period).take_while(|p| n > 2 * p).find(|&p| {
        values
            .iter()
            .all(|c| (0..n - p).all(|i| (c[i + p] - c[i]).abs() <= tol))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cubic_interpolation_is_exact_on_cubics() {
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x - 0.1 * x * x * x;
        let s: Vec<f64> = (0..8).map(|i| f(i as f64)).collect();
        for x in [0.0, 0.3, 1.5, 4.25, 6.9, 7.0] {
            assert!((interpolate(&s, x) - f(x)).abs() < 1e-12, "{x}");
        }
        assert_eq!(interpolate(&[2.0, 4.0], 0.5), 3.0);
    }

    #[test]
    fn crossings_of_a_quadratic_angle() {
        // η = t² sampled at t = 0, 0.1, …: cubic interpolation is exact, so crossings are at
        // t = √(2πk) to round-off.
        let angle: Vec<f64> = (0..101).map(|i| (0.1 * i as f64).powi(2)).collect();
        let at = once_per_rev(&angle, 0.0);
        assert_eq!(
            at.len(),
            16,
            "η(10) = 100 rad holds 15 full turns plus k = 0"
        );
        for (k, s) in at.iter().enumerate() {
            let t = 0.1 * s;
            assert!((t - (2.0 * std::f64::consts::PI * k as f64).sqrt()).abs() < 1e-9);
        }
    }
}
