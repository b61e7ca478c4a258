//! Order tracking over a run-up or coast-down: the k× component of a response fitted in the
//! rotor angle over successive windows of whole revolutions (a tracked Bode plot).

use serde::Serialize;

use super::harmonic_fit;
use crate::error::{Error, Result};

/// The k× component of a response over a run, one point per window of revolutions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrderTrack {
    /// Order k (1 for synchronous).
    pub order: f64,
    /// Revolutions per window.
    pub revs_per_window: f64,
    /// Mean rotor speed over each window, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// Zero-to-peak amplitude of the k× component in each window, m.
    pub amplitude_m_0pk: Vec<f64>,
    /// Phase φ of the response ∝ cos(kη + φ) in the rotor angle η, degrees (the convention of
    /// the linear unbalance response and of the steady summary).
    pub phase_deg: Vec<f64>,
}

impl OrderTrack {
    /// Index of the window with the largest amplitude (None for an empty track).
    pub fn peak(&self) -> Option<usize> {
        (0..self.amplitude_m_0pk.len())
            .max_by(|&a, &b| self.amplitude_m_0pk[a].total_cmp(&self.amplitude_m_0pk[b]))
    }
}

/// Tracks order `order` of `record` sampled at rotor angles `angle` (rad, increasing) with
/// speeds `speed` (rad/s), over consecutive windows of `revs` revolutions: a least-squares
/// fit of c + A cos(kη + φ) in each (exact for a constant-amplitude tone at any sweep rate).
pub fn order_track(
    angle: &[f64],
    speed: &[f64],
    record: &[f64],
    order: f64,
    revs: f64,
) -> Result<OrderTrack> {
    let n = record.len();
    if angle.len() != n || speed.len() != n {
        return Err(Error::Argument(format!(
            "order tracking: {} angles and {} speeds for {n} samples (need equal counts)",
            angle.len(),
            speed.len()
        )));
    }
    if !(order.is_finite() && order > 0.0 && revs.is_finite() && revs > 0.0) {
        return Err(Error::Argument(format!(
            "order tracking: order {order} and window {revs} revolutions must be positive"
        )));
    }
    if n < 8 {
        return Err(Error::Argument(format!(
            "order tracking: {n} samples; need at least 8"
        )));
    }
    let width = 2.0 * std::f64::consts::PI * revs;
    let mut out = OrderTrack {
        order,
        revs_per_window: revs,
        speeds_rad_s: vec![],
        amplitude_m_0pk: vec![],
        phase_deg: vec![],
    };
    let mut theta = Vec::new();
    // Window k holds the samples with angle in [η0 + k w, η0 + (k + 1) w); it is complete
    // when the samples reach its end to within one sample interval.
    let last_step = if n > 1 {
        angle[n - 1] - angle[n - 2]
    } else {
        0.0
    };
    let covered = angle.last().map_or(f64::NEG_INFINITY, |a| a + last_step);
    let mut start = 0;
    for k in 1.. {
        let end_angle = angle[0] + k as f64 * width;
        if covered < end_angle - 1e-9 * width || start >= n {
            break; // the last, incomplete window is dropped
        }
        let end = (start..n).find(|&i| angle[i] >= end_angle).unwrap_or(n);
        if end - start < 8 {
            return Err(Error::Argument(format!(
                "order tracking: {} samples in a window of {revs} revolutions; sample at \
                 least 8 per window (more samples per revolution or longer windows)",
                end - start
            )));
        }
        theta.clear();
        theta.extend(angle[start..end].iter().map(|&a| order * a));
        let h = harmonic_fit(&theta, &record[start..end])?;
        let w = &speed[start..end];
        out.speeds_rad_s
            .push(w.iter().sum::<f64>() / w.len() as f64);
        out.amplitude_m_0pk.push(h.amplitude_0pk);
        out.phase_deg.push(h.phase_rad.to_degrees());
        start = end;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_tone_on_a_chirp_is_tracked_exactly() {
        // x = 0.3 + 2e-5 cos(2η + 0.7) on a linear sweep η = ω0 t + ½ a t²: each window's
        // fit is exact up to round-off (1e-12 relative).
        let (w0, a) = (50.0, 400.0);
        let dt = 1e-4;
        let t: Vec<f64> = (0..20_000).map(|i| i as f64 * dt).collect();
        let eta: Vec<f64> = t.iter().map(|&t| w0 * t + 0.5 * a * t * t).collect();
        let w: Vec<f64> = t.iter().map(|&t| w0 + a * t).collect();
        let x: Vec<f64> = eta
            .iter()
            .map(|e| 0.3 + 2e-5 * (2.0 * e + 0.7).cos())
            .collect();
        let tr = order_track(&eta, &w, &x, 2.0, 1.0).unwrap();
        let revs = (eta[eta.len() - 1] - eta[0]) / (2.0 * std::f64::consts::PI);
        assert_eq!(tr.speeds_rad_s.len(), revs.floor() as usize);
        for (amp, ph) in tr.amplitude_m_0pk.iter().zip(&tr.phase_deg) {
            assert!((amp / 2e-5 - 1.0).abs() < 1e-9, "{amp}");
            assert!((ph - 0.7f64.to_degrees()).abs() < 1e-7, "{ph}");
        }
        assert!(tr.speeds_rad_s.windows(2).all(|p| p[1] > p[0]));
        // Bad arguments are errors, not panics.
        assert!(order_track(&eta, &w, &x[1..], 1.0, 1.0).is_err());
        assert!(order_track(&eta, &w, &x, 0.0, 1.0).is_err());
        assert!(order_track(&[], &[], &[], 1.0, 1.0).is_err());
        assert!(order_track(&eta[..100], &w[..100], &x[..100], 1.0, 0.001).is_err());
    }
}
