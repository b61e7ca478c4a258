//! Steady-state amplitudes of a record and least-squares harmonic (order) fits.

use serde::Serialize;

use crate::error::{Error, Result};

/// Peak statistics of a record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Amplitude {
    /// Mean value.
    pub mean: f64,
    /// Half the peak-to-peak excursion, (max − min)/2 (extremes refined between samples).
    pub amplitude_0pk: f64,
    /// Peak-to-peak excursion, max − min.
    pub peak_to_peak: f64,
    /// Root mean square about the mean.
    pub rms: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

/// Peak statistics of `record` (empty: all zero).
pub fn amplitude(record: &[f64]) -> Amplitude {
    if record.is_empty() {
        return Amplitude {
            mean: 0.0,
            amplitude_0pk: 0.0,
            peak_to_peak: 0.0,
            rms: 0.0,
            min: 0.0,
            max: 0.0,
        };
    }
    let n = record.len() as f64;
    let mean = record.iter().sum::<f64>() / n;
    let (mut imin, mut imax, mut ss) = (0, 0, 0.0);
    for (i, &x) in record.iter().enumerate() {
        if x < record[imin] {
            imin = i;
        }
        if x > record[imax] {
            imax = i;
        }
        ss += (x - mean) * (x - mean);
    }
    let (min, max) = (vertex(record, imin), vertex(record, imax));
    Amplitude {
        mean,
        amplitude_0pk: 0.5 * (max - min),
        peak_to_peak: max - min,
        rms: (ss / n).sqrt(),
        min,
        max,
    }
}

/// Extreme value near sample `i`: the vertex of the parabola through samples i − 1, i, i + 1
/// (the sample itself at the ends). A sampled sinusoid's largest sample is low by up to
/// 1 − cos(π/n) of its amplitude at n samples per period (1.2e-3 at 64); the vertex is
/// within (2π/n)⁴/24 (4e-6 at 64).
fn vertex(r: &[f64], i: usize) -> f64 {
    if i == 0 || i + 1 >= r.len() {
        return r[i];
    }
    let (a, b, c) = (r[i - 1], r[i], r[i + 1]);
    let curv = a - 2.0 * b + c;
    if curv == 0.0 {
        return b;
    }
    let p = (0.5 * (a - c) / curv).clamp(-0.5, 0.5);
    b - 0.25 * (a - c) * p
}

/// A harmonic x ≈ mean + A cos(θ + φ) fitted over a record.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Harmonic {
    /// Constant part.
    pub mean: f64,
    /// Zero-to-peak amplitude A.
    pub amplitude_0pk: f64,
    /// Phase φ, rad (lead relative to θ).
    pub phase_rad: f64,
    /// A cos φ (real part of the complex amplitude A e^{iφ}).
    pub re: f64,
    /// A sin φ (imaginary part).
    pub im: f64,
}

/// Least-squares fit of c + a cos θ + b sin θ to `record` at phases `theta` (e.g. order × rotor
/// angle): exact for a pure harmonic plus a constant over any span.
pub fn harmonic_fit(theta: &[f64], record: &[f64]) -> Result<Harmonic> {
    if theta.len() != record.len() || record.len() < 3 {
        return Err(Error::Argument(format!(
            "harmonic fit: {} phases for {} samples (need equal counts, at least 3)",
            theta.len(),
            record.len()
        )));
    }
    // Normal equations of the 3-parameter fit, basis [1, cos θ, sin θ].
    let mut n = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for (&t, &x) in theta.iter().zip(record) {
        let b = [1.0, t.cos(), t.sin()];
        for i in 0..3 {
            r[i] += b[i] * x;
            for j in 0..3 {
                n[i][j] += b[i] * b[j];
            }
        }
    }
    let p = solve3(n, r).ok_or_else(|| {
        Error::Numerical("harmonic fit: the phases do not span a cycle (singular fit)".into())
    })?;
    // a cos θ + b sin θ = A cos(θ + φ) with A cos φ = a, A sin φ = −b.
    let (re, im) = (p[1], -p[2]);
    Ok(Harmonic {
        mean: p[0],
        amplitude_0pk: re.hypot(im),
        phase_rad: im.atan2(re),
        re,
        im,
    })
}

/// Solves a 3×3 symmetric system by Gaussian elimination with partial pivoting.
fn solve3(mut a: [[f64; 3]; 3], mut b: [f64; 3]) -> Option<[f64; 3]> {
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for c in 0..3 {
        let p = (c..3).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        // A pivot below 1e-12 of the largest entry: the basis is numerically dependent.
        if a[p][c].abs() <= 1e-12 * scale {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c];
        for r in c + 1..3 {
            let f = a[r][c] / pivot[c];
            for (ark, pk) in a[r][c..].iter_mut().zip(&pivot[c..]) {
                *ark -= f * pk;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; 3];
    for c in (0..3).rev() {
        let s: f64 = (c + 1..3).map(|k| a[c][k] * x[k]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    Some(x)
}

/// First sample index after `revs` revolutions of the rotor angle (len if never reached).
pub fn steady_start(angle: &[f64], revs: f64) -> usize {
    let Some(&a0) = angle.first() else { return 0 };
    let target = a0 + 2.0 * std::f64::consts::PI * revs.max(0.0);
    angle
        .iter()
        .position(|&a| a >= target - 1e-12 * target.abs().max(1.0))
        .unwrap_or(angle.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_a_harmonic_over_a_fraction_of_a_cycle() {
        // Least squares with the exact basis is exact: round-off only (1e-10 on unit data).
        let theta: Vec<f64> = (0..50).map(|i| 0.1 + 0.07 * i as f64).collect();
        let x: Vec<f64> = theta.iter().map(|t| 0.3 + 2.0 * (t + 0.4).cos()).collect();
        let h = harmonic_fit(&theta, &x).unwrap();
        assert!((h.mean - 0.3).abs() < 1e-10);
        assert!((h.amplitude_0pk - 2.0).abs() < 1e-10);
        assert!((h.phase_rad - 0.4).abs() < 1e-10);
        assert!(harmonic_fit(&[0.0; 5], &[1.0; 5]).is_err());
    }

    #[test]
    fn peak_statistics_and_steady_start() {
        // Extremes at the ends are the samples themselves; interior ones the parabola vertex
        // (exact on a parabola: 4 − (t − 2.3)² has its top 4 at t = 2.3).
        let a = amplitude(&[1.0, 0.0, 2.0, -3.0]);
        assert!(
            (a.max - (2.0 + 2.25 / 14.0)).abs() < 1e-12,
            "vertex of 0, 2, −3: {}",
            a.max
        );
        assert_eq!((a.min, a.mean), (-3.0, 0.0));
        let p: Vec<f64> = (0..6).map(|t| 4.0 - (t as f64 - 2.3).powi(2)).collect();
        assert!((amplitude(&p).max - 4.0).abs() < 1e-12);
        // A sinusoid at 64 samples per period, off-phase: within (2π/64)⁴/24 = 4e-6.
        let s: Vec<f64> = (0..640)
            .map(|i| (2.0 * std::f64::consts::PI * (i as f64 + 0.5) / 64.0).cos())
            .collect();
        let a = amplitude(&s);
        assert!((a.amplitude_0pk - 1.0).abs() < 4e-6, "{}", a.amplitude_0pk);
        let angle: Vec<f64> = (0..100).map(|i| i as f64 * 0.5).collect();
        // 2 revolutions = 12.566 rad: first sample at or beyond is 26 (13.0 rad).
        assert_eq!(steady_start(&angle, 2.0), 26);
        assert_eq!(steady_start(&angle, 0.0), 0);
        assert_eq!(steady_start(&angle, 100.0), 100);
    }
}
