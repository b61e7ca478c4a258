//! Short-time spectra over a run (waterfall or cascade): one windowed spectrum per overlapping
//! segment, tagged with the segment's centre time and mean rotor speed.

use serde::Serialize;

use super::{uniform_step, SpectrumPlan, Window};
use crate::error::{Error, Result};

/// Spectra of successive segments of a record.
#[derive(Debug, Clone, Serialize)]
pub struct Waterfall {
    /// Centre time of each segment, s.
    pub times_s: Vec<f64>,
    /// Mean rotor speed over each segment, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// Bin frequencies, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Zero-to-peak amplitudes, one row per segment, one value per bin.
    pub amplitude_0pk: Vec<Vec<f64>>,
    /// Samples per segment.
    pub segment_samples: usize,
    /// Bin spacing, Hz.
    pub resolution_hz: f64,
    /// Window used.
    pub window: Window,
}

/// Spectra of `record` (uniform `times`) over segments of `segment` samples overlapping by the
/// fraction `overlap` ∈ [0, 1), with the rotor `speed` (rad/s at each sample) averaged per segment.
pub fn waterfall(
    times: &[f64],
    record: &[f64],
    speed: &[f64],
    segment: usize,
    overlap: f64,
    window: Window,
) -> Result<Waterfall> {
    if record.len() != times.len() || speed.len() != times.len() {
        return Err(Error::Argument(format!(
            "waterfall: {} times, {} samples and {} speeds must agree",
            times.len(),
            record.len(),
            speed.len()
        )));
    }
    if !(0.0..1.0).contains(&overlap) {
        return Err(Error::Argument(format!(
            "waterfall: overlap {overlap} must be in [0, 1)"
        )));
    }
    if segment > record.len() {
        return Err(Error::Argument(format!(
            "waterfall: segment of {segment} samples is longer than the record ({})",
            record.len()
        )));
    }
    let dt = uniform_step(times)?;
    let mut plan = SpectrumPlan::new(segment, window)?;
    let step = ((segment as f64 * (1.0 - overlap)).round() as usize).max(1);
    let df = 1.0 / (segment as f64 * dt);
    let mut w = Waterfall {
        times_s: vec![],
        speeds_rad_s: vec![],
        frequencies_hz: (0..plan.bins()).map(|k| k as f64 * df).collect(),
        amplitude_0pk: vec![],
        segment_samples: segment,
        resolution_hz: df,
        window,
    };
    let mut start = 0;
    while start + segment <= record.len() {
        let mut row = vec![0.0; plan.bins()];
        plan.amplitudes(&record[start..start + segment], &mut row)?;
        w.amplitude_0pk.push(row);
        w.times_s
            .push(0.5 * (times[start] + times[start + segment - 1]));
        w.speeds_rad_s
            .push(speed[start..start + segment].iter().sum::<f64>() / segment as f64);
        start += step;
    }
    Ok(w)
}
