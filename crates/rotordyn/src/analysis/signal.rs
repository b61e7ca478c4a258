//! Signal processing of uniformly sampled time histories: windowed amplitude spectra
//! (0-peak), dominant frequencies, steady-state amplitudes, harmonic (order) fits,
//! once-per-revolution (Poincaré) sampling, short-time spectra over a run-up (waterfall) and
//! order tracking (the k× component per window of revolutions).
//!
//! Amplitude convention: a tone `A cos(2π f t + φ)` shows as `A` (zero-to-peak) at `f`. The
//! window's coherent gain is divided out; the peak of an off-bin tone is low by the window's
//! scalloping loss (at most 15.1 % for Hann, 36.3 % for rectangular) unless it is refined by
//! [`peaks`], which interpolates between bins with the window's exact main-lobe shape.

mod harmonic;
mod order_track;
mod poincare;
mod waterfall;

pub use harmonic::{amplitude, harmonic_fit, steady_start, Amplitude, Harmonic};
pub use order_track::{order_track, OrderTrack};
pub use poincare::{interpolate, once_per_rev, poincare_period, PoincareSamples};
pub use waterfall::{waterfall, Waterfall};

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use serde::Serialize;

use crate::error::{Error, Result};

/// Window applied to a record before its FFT (periodic, "DFT-even" form).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Window {
    /// No window (w = 1).
    Rectangular,
    /// Hann, w[n] = ½(1 − cos 2πn/N).
    Hann,
}

impl Window {
    /// Coefficient `n` of the window of length `len`.
    pub fn coefficient(self, n: usize, len: usize) -> f64 {
        match self {
            Window::Rectangular => 1.0,
            Window::Hann => {
                0.5 * (1.0 - (2.0 * std::f64::consts::PI * n as f64 / len as f64).cos())
            }
        }
    }

    /// Amplitude read at a bin `delta` bins away from a tone, relative to a bin-centred tone
    /// (main-lobe shape of a long record; 1 at 0).
    pub fn scalloping(self, delta: f64) -> f64 {
        let d = delta.abs();
        if d < 1e-12 {
            return 1.0;
        }
        let sinc = (std::f64::consts::PI * d).sin() / (std::f64::consts::PI * d);
        match self {
            Window::Rectangular => sinc,
            Window::Hann => {
                if (d - 1.0).abs() < 1e-9 {
                    0.5
                } else {
                    sinc / (1.0 - d * d)
                }
            }
        }
    }

    /// Offset in bins (0 … ½) of a tone from the larger bin, given the ratio `r` ≤ 1 of its
    /// larger neighbour to it (inverse of the main-lobe ratio).
    fn offset_from_ratio(self, r: f64) -> f64 {
        let d = match self {
            // Rectangular: r = δ/(1 − δ).
            Window::Rectangular => r / (1.0 + r),
            // Hann: r = (1 + δ)/(2 − δ).
            Window::Hann => (2.0 * r - 1.0) / (1.0 + r),
        };
        d.clamp(0.0, 0.5)
    }
}

/// One-sided amplitude spectrum of a record.
#[derive(Debug, Clone, Serialize)]
pub struct Spectrum {
    /// Bin frequencies k/(N Δt), Hz.
    pub frequencies_hz: Vec<f64>,
    /// Zero-to-peak amplitude at each bin (bin 0: |mean|), units of the signal.
    pub amplitude_0pk: Vec<f64>,
    /// Mean of the record (its window-weighted mean is removed before the FFT).
    pub mean: f64,
    /// Bin spacing 1/(N Δt), Hz.
    pub resolution_hz: f64,
    /// Window used.
    pub window: Window,
}

/// A reusable FFT plan with its window and buffers, for spectra of records of one length.
pub struct SpectrumPlan {
    len: usize,
    window: Window,
    coeffs: Vec<f64>,
    gain: f64,
    fft: Arc<dyn RealToComplex<f64>>,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl SpectrumPlan {
    /// A plan for records of `len` ≥ 4 samples.
    pub fn new(len: usize, window: Window) -> Result<SpectrumPlan> {
        if len < 4 {
            return Err(Error::Argument(format!(
                "spectrum: a record needs at least 4 samples, got {len}"
            )));
        }
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(len);
        let coeffs: Vec<f64> = (0..len).map(|n| window.coefficient(n, len)).collect();
        let gain = coeffs.iter().sum();
        Ok(SpectrumPlan {
            len,
            window,
            coeffs,
            gain,
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            fft,
        })
    }

    /// Record length, samples.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Always false (a plan has at least 4 samples).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of one-sided bins, N/2 + 1.
    pub fn bins(&self) -> usize {
        self.len / 2 + 1
    }

    /// Window of the plan.
    pub fn window(&self) -> Window {
        self.window
    }

    /// Writes the 0-peak amplitudes of `record` (length [`Self::len`]) into `out`
    /// (length [`Self::bins`]) and returns the record's mean.
    pub fn amplitudes(&mut self, record: &[f64], out: &mut [f64]) -> Result<f64> {
        if record.len() != self.len || out.len() != self.bins() {
            return Err(Error::Argument(format!(
                "spectrum: record of {} samples and {} bins given, plan is for {} and {}",
                record.len(),
                out.len(),
                self.len,
                self.bins()
            )));
        }
        let mean = record.iter().sum::<f64>() / self.len as f64;
        if !mean.is_finite() {
            return Err(Error::Argument(
                "spectrum: the record holds a non-finite value".into(),
            ));
        }
        // Removing the window-weighted mean zeroes the windowed DC bin without subtracting a
        // constant that the plain mean of an off-bin tone would leak into the low bins.
        let weighted = record
            .iter()
            .zip(&self.coeffs)
            .map(|(r, w)| r * w)
            .sum::<f64>()
            / self.gain;
        for ((x, r), w) in self.input.iter_mut().zip(record).zip(&self.coeffs) {
            *x = (r - weighted) * w;
        }
        self.fft
            .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
            .map_err(|e| Error::Numerical(format!("FFT: {e}")))?;
        let nyquist = if self.len.is_multiple_of(2) {
            self.len / 2
        } else {
            usize::MAX
        };
        for (k, (o, x)) in out.iter_mut().zip(&self.output).enumerate() {
            // One-sided: the negative-frequency half doubles every bin but DC and Nyquist.
            let two = if k == 0 || k == nyquist { 1.0 } else { 2.0 };
            *o = two * x.norm() / self.gain;
        }
        out[0] = mean.abs();
        Ok(mean)
    }
}

/// Amplitude spectrum of a record sampled every `dt` seconds.
pub fn spectrum(record: &[f64], dt: f64, window: Window) -> Result<Spectrum> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::Argument(format!(
            "spectrum: sample interval {dt} s must be positive"
        )));
    }
    let mut plan = SpectrumPlan::new(record.len(), window)?;
    let mut amplitude_0pk = vec![0.0; plan.bins()];
    let mean = plan.amplitudes(record, &mut amplitude_0pk)?;
    let df = 1.0 / (record.len() as f64 * dt);
    Ok(Spectrum {
        frequencies_hz: (0..plan.bins()).map(|k| k as f64 * df).collect(),
        amplitude_0pk,
        mean,
        resolution_hz: df,
        window,
    })
}

/// A spectral peak, refined between bins.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Frequency, Hz (interpolated between bins).
    pub frequency_hz: f64,
    /// Zero-to-peak amplitude, corrected for the scalloping loss.
    pub amplitude_0pk: f64,
    /// Amplitude at the bin itself (uncorrected).
    pub bin_amplitude_0pk: f64,
    /// Index of the bin.
    pub bin: usize,
}

/// The `max` largest peaks of `s` above `rel_threshold` × the largest, by decreasing
/// amplitude; DC is excluded and a peak within 2 bins of a larger one is not counted.
pub fn peaks(s: &Spectrum, max: usize, rel_threshold: f64) -> Vec<Peak> {
    let a = &s.amplitude_0pk;
    let n = a.len();
    let mut found: Vec<Peak> = vec![];
    for k in 1..n {
        // The DC bin holds |mean|, not a spectral line: it is no neighbour.
        let left = if k == 1 { 0.0 } else { a[k - 1] };
        let right = if k + 1 < n { a[k + 1] } else { 0.0 };
        if !(a[k] > left && a[k] >= right && a[k] > 0.0) {
            continue;
        }
        // The larger neighbour decides the side of the tone.
        let (r, side) = if right > left {
            (right / a[k], 1.0)
        } else {
            (left / a[k], -1.0)
        };
        let delta = if k + 1 < n {
            s.window.offset_from_ratio(r)
        } else {
            0.0
        };
        found.push(Peak {
            frequency_hz: (k as f64 + side * delta) * s.resolution_hz,
            amplitude_0pk: a[k] / s.window.scalloping(delta),
            bin_amplitude_0pk: a[k],
            bin: k,
        });
    }
    found.sort_by(|p, q| q.amplitude_0pk.total_cmp(&p.amplitude_0pk));
    let top = found.first().map_or(0.0, |p| p.amplitude_0pk);
    let mut kept: Vec<Peak> = vec![];
    for p in found {
        if kept.len() >= max || p.amplitude_0pk < rel_threshold * top {
            break;
        }
        if kept.iter().all(|q| q.bin.abs_diff(p.bin) > 2) {
            kept.push(p);
        }
    }
    kept
}

/// Checks that `times` are (nearly) uniformly spaced and returns the spacing.
pub fn uniform_step(times: &[f64]) -> Result<f64> {
    if times.len() < 2 {
        return Err(Error::Argument(format!(
            "signal: need at least 2 samples, got {}",
            times.len()
        )));
    }
    let dt = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::Argument(
            "signal: times must increase and be finite".into(),
        ));
    }
    for (i, w) in times.windows(2).enumerate() {
        // Output times are computed as t0 + k h: a relative jitter of 1e-6 allows round-off only.
        if ((w[1] - w[0]) - dt).abs() > 1e-6 * dt {
            return Err(Error::Argument(format!(
                "signal: samples are not uniformly spaced (step {} at sample {i}, mean {dt})",
                w[1] - w[0]
            )));
        }
    }
    Ok(dt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn scalloping_matches_the_dft_of_the_window() {
        // DFT of a windowed off-bin tone at bin 100 vs the long-record main-lobe formula. The
        // formula neglects the negative-frequency image 2k = 200 bins away, whose leakage
        // decays as 1/(πd) for the rectangular window (1.6e-3) and as 1/(πd³) for Hann
        // (4e-8), and the Dirichlet-vs-sinc difference (πδ/N)²/6 < 1e-6.
        let n = 1024;
        for (w, tol) in [(Window::Hann, 1e-5), (Window::Rectangular, 3e-3)] {
            for delta in [0.0, 0.25, 0.5] {
                let k0 = 100.0 + delta;
                let x: Vec<f64> = (0..n)
                    .map(|i| (2.0 * PI * k0 * i as f64 / n as f64).cos())
                    .collect();
                let s = spectrum(&x, 1.0 / n as f64, w).unwrap();
                let got = s.amplitude_0pk[100];
                assert!(
                    (got - w.scalloping(delta)).abs() < tol,
                    "{w:?} δ={delta}: {got}"
                );
            }
        }
    }

    #[test]
    fn uniform_step_rejects_jitter() {
        assert!((uniform_step(&[0.0, 0.1, 0.2, 0.3]).unwrap() - 0.1).abs() < 1e-15);
        assert!(uniform_step(&[0.0, 0.1, 0.25]).is_err());
        assert!(uniform_step(&[0.0]).is_err());
    }
}
