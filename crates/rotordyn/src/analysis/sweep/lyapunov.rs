//! Largest Lyapunov exponent by Benettin's two-trajectory method: a reference and a nearby
//! trajectory are advanced over fixed intervals, their scaled separation measured and the
//! neighbour put back at the initial distance along the separation after each interval; the
//! exponent is the mean logarithmic growth per unit time.

use crate::error::{Error, Result};

/// Options of [`largest_lyapunov`].
#[derive(Debug, Clone)]
pub struct LyapunovOptions {
    /// Length of one renormalisation interval, s.
    pub interval: f64,
    /// Intervals discarded before averaging (the separation aligns with the most unstable
    /// direction meanwhile).
    pub transient_intervals: usize,
    /// Intervals averaged.
    pub intervals: usize,
    /// Initial separation, in the scaled norm (see `scale`).
    pub d0: f64,
    /// Per-component scale of the state (the norm is √Σ (δ_i / scale_i)²); an infinite
    /// scale leaves a component out of the norm and unperturbed.
    pub scale: Vec<f64>,
}

/// Estimate of the largest Lyapunov exponent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovEstimate {
    /// Exponent, 1/s.
    pub exponent: f64,
    /// Standard error of the mean of the per-interval growth rates, 1/s (a spread, not a
    /// bound: the rates are correlated).
    pub spread: f64,
}

/// Largest Lyapunov exponent of the flow `advance(x, t0, dt)` (which moves the state `x`
/// from t0 to t0 + dt in place) from the start state `x0` at time `t0`.
///
/// The first perturbation direction is fixed (alternating signs over the scaled components),
/// so the result is reproducible.
pub fn largest_lyapunov(
    mut advance: impl FnMut(&mut [f64], f64, f64) -> Result<()>,
    x0: &[f64],
    t0: f64,
    opts: &LyapunovOptions,
) -> Result<LyapunovEstimate> {
    let n = x0.len();
    if opts.scale.len() != n
        || opts.scale.iter().any(|s| !(*s > 0.0))
        || opts.scale.iter().all(|s| s.is_infinite())
    {
        return Err(Error::Argument(format!(
            "lyapunov: {} scales for {n} state components, each must be > 0 and one finite",
            opts.scale.len()
        )));
    }
    if !(opts.interval.is_finite() && opts.interval > 0.0 && opts.d0 > 0.0) || opts.intervals == 0 {
        return Err(Error::Argument(
            "lyapunov: interval and d0 must be > 0 and at least one interval averaged".into(),
        ));
    }
    let mut x = x0.to_vec();
    let mut y = x0.to_vec();
    let active: Vec<usize> = (0..n).filter(|&i| opts.scale[i].is_finite()).collect();
    let norm0 = (active.len() as f64).sqrt();
    for (k, &i) in active.iter().enumerate() {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        y[i] += sign * opts.d0 * opts.scale[i] / norm0;
    }
    let mut t = t0;
    let mut rates = Vec::with_capacity(opts.intervals);
    for k in 0..opts.transient_intervals + opts.intervals {
        advance(&mut x, t, opts.interval)?;
        advance(&mut y, t, opts.interval)?;
        t += opts.interval;
        let d: f64 = active
            .iter()
            .map(|&i| ((y[i] - x[i]) / opts.scale[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        if !d.is_finite() {
            return Err(Error::Numerical(format!(
                "lyapunov: the separation of the trajectories is {d} at t = {t:.6e} s"
            )));
        }
        if d == 0.0 {
            // The neighbour fell onto the reference: both contract to one point.
            rates.push(f64::NEG_INFINITY);
            y.copy_from_slice(&x);
            for &i in &active {
                y[i] += opts.d0 * opts.scale[i] / norm0;
            }
            continue;
        }
        if k >= opts.transient_intervals {
            rates.push((d / opts.d0).ln() / opts.interval);
        }
        let y_old = y.clone();
        y.copy_from_slice(&x);
        for &i in &active {
            y[i] = x[i] + (y_old[i] - x[i]) * opts.d0 / d;
        }
    }
    let finite: Vec<f64> = rates.iter().copied().filter(|r| r.is_finite()).collect();
    if finite.is_empty() {
        return Ok(LyapunovEstimate {
            exponent: f64::NEG_INFINITY,
            spread: 0.0,
        });
    }
    let m = finite.len() as f64;
    let mean = finite.iter().sum::<f64>() / m;
    let var = finite.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (m - 1.0).max(1.0);
    Ok(LyapunovEstimate {
        exponent: mean,
        spread: (var / m).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Classical RK4 on the Lorenz system (σ, ρ, β) = (10, 28, 8/3), steps of `h`.
    fn lorenz(x: &mut [f64], dt: f64, h: f64) {
        let f = |s: &[f64; 3]| {
            [
                10.0 * (s[1] - s[0]),
                s[0] * (28.0 - s[2]) - s[1],
                s[0] * s[1] - 8.0 / 3.0 * s[2],
            ]
        };
        let steps = (dt / h).round() as usize;
        let mut s = [x[0], x[1], x[2]];
        for _ in 0..steps {
            let k1 = f(&s);
            let a = |k: &[f64; 3], c: f64| [s[0] + c * k[0], s[1] + c * k[1], s[2] + c * k[2]];
            let k2 = f(&a(&k1, 0.5 * h));
            let k3 = f(&a(&k2, 0.5 * h));
            let k4 = f(&a(&k3, h));
            for i in 0..3 {
                s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        x.copy_from_slice(&s);
    }

    #[test]
    fn lorenz_exponent_is_0_906() {
        // Commonly quoted value ≈ 0.9056 (e.g. Sprott, Chaos and Time-Series Analysis, 2003;
        // the issue asks for "about 0.906"). 4000 time units averaged: the statistical error of
        // such a finite-time estimate is a few 1e-3 (the spread printed below), so ±0.02.
        let mut x0 = [1.0, 1.0, 1.0];
        lorenz(&mut x0, 20.0, 1e-3); // onto the attractor
        let opts = LyapunovOptions {
            interval: 0.5,
            transient_intervals: 20,
            intervals: 8000,
            d0: 1e-8,
            scale: vec![1.0; 3],
        };
        let est = largest_lyapunov(
            |x, _, dt| {
                lorenz(x, dt, 5e-3);
                Ok(())
            },
            &x0,
            0.0,
            &opts,
        )
        .unwrap();
        println!("λ = {} ± {}", est.exponent, est.spread);
        assert!((est.exponent - 0.906).abs() < 0.02, "{est:?}");
    }

    #[test]
    fn a_damped_oscillator_has_a_negative_exponent() {
        // ẍ + 2ζω ẋ + ω² x = 0: every perturbation decays as e^{−ζω t}; λ = −ζω = −0.1.
        let (z, w) = (0.05, 2.0);
        let exact = |x: &mut [f64], dt: f64| {
            // Exact flow of the underdamped oscillator.
            let wd = w * (1.0 - z * z as f64).sqrt();
            let (q, v) = (x[0], x[1]);
            let a = q;
            let b = (v + z * w * q) / wd;
            let e = (-z * w * dt).exp();
            let (s, c) = (wd * dt).sin_cos();
            x[0] = e * (a * c + b * s);
            x[1] = e * ((-z * w) * (a * c + b * s) + (-a * wd * s + b * wd * c));
        };
        let opts = LyapunovOptions {
            interval: 1.0,
            transient_intervals: 5,
            intervals: 200,
            d0: 1e-6,
            scale: vec![1.0, 1.0],
        };
        let est = largest_lyapunov(
            |x, _, dt| {
                exact(x, dt);
                Ok(())
            },
            &[1.0, 0.0],
            0.0,
            &opts,
        )
        .unwrap();
        // The separation of a linear system stays in its (complex) least-damped pair: the
        // per-interval rate oscillates about −ζω, so the mean matches to 1e-2.
        assert!((est.exponent + z * w).abs() < 1e-2, "{est:?}");
    }
}
