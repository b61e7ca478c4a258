//! Post-processing of a transient run: steady amplitudes, synchronous (1×) component,
//! dominant frequencies with their orders, once-per-revolution samples, spectra, waterfall.

use serde::Serialize;

use super::signals::{summary as signal_summary, SignalSummary};
use super::{Channel, TransientRun};
use crate::analysis::signal::{
    self, amplitude, harmonic_fit, order_track, peaks, poincare_period, steady_start, OrderTrack,
    PoincareSamples, Spectrum, Waterfall, Window,
};
use crate::error::{Error, Result};
use crate::integrate::{SpeedProfile, Stats};

/// Options of [`summarize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PostOptions {
    /// Revolutions discarded at the start before the steady window (transient decay).
    pub discard_revs: f64,
    /// Most dominant frequencies reported per direction.
    pub max_peaks: usize,
    /// Peaks below this fraction of the largest are not reported.
    pub peak_threshold: f64,
}

impl Default for PostOptions {
    fn default() -> Self {
        PostOptions {
            discard_revs: 0.0,
            max_peaks: 5,
            peak_threshold: 0.01,
        }
    }
}

/// A dominant frequency of a response.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Dominant {
    /// Frequency, Hz (interpolated between FFT bins).
    pub frequency_hz: f64,
    /// Frequency, rad/s.
    pub frequency_rad_s: f64,
    /// Order: frequency over the mean running speed of the steady window.
    pub order: f64,
    /// Zero-to-peak amplitude (Hann window, scalloping-corrected), m.
    pub amplitude_m_0pk: f64,
}

/// Steady-window statistics of one direction (x or y) of an orbit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisSummary {
    /// Mean position, m.
    pub mean_m: f64,
    /// Half the peak-to-peak excursion, m.
    pub amplitude_m_0pk: f64,
    /// Peak-to-peak excursion, m.
    pub amplitude_m_pkpk: f64,
    /// RMS about the mean, m.
    pub rms_m: f64,
    /// Synchronous (1×) component, zero-to-peak (least-squares fit in the rotor angle), m.
    pub synchronous_m_0pk: f64,
    /// Phase of the synchronous component relative to the rotor angle, degrees (response
    /// ∝ cos(η + phase), the convention of the linear unbalance response).
    pub synchronous_phase_deg: f64,
    /// Dominant frequencies, by decreasing amplitude.
    pub dominant: Vec<Dominant>,
}

/// Peak of the tracked 1× response of one direction over a run-up or coast-down.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrackedPeak {
    /// Largest 1× amplitude, zero-to-peak, m.
    pub amplitude_m_0pk: f64,
    /// Peak-to-peak of that 1× amplitude, m.
    pub amplitude_m_pkpk: f64,
    /// Mean speed of the window where it occurs, rad/s.
    pub speed_rad_s: f64,
    /// The same speed, rpm.
    pub speed_rpm: f64,
    /// Phase there, degrees (response ∝ cos(η + φ)).
    pub phase_deg: f64,
}

/// Peaks of the tracked 1× response in x and y (run-ups and coast-downs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tracked1x {
    /// Revolutions per tracking window.
    pub revs_per_window: f64,
    /// Horizontal direction x.
    pub x: TrackedPeak,
    /// Vertical direction y.
    pub y: TrackedPeak,
}

/// Steady-window summary of one recorded orbit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelSummary {
    /// Name, e.g. `node 2`.
    pub label: String,
    /// Node (station of a lumped model).
    pub node: usize,
    /// Horizontal direction x.
    pub x: AxisSummary,
    /// Vertical direction y.
    pub y: AxisSummary,
    /// Largest distance from the mean position, m.
    pub orbit_max_radius_m: f64,
    /// Once-per-revolution samples in the steady window.
    pub poincare_samples: usize,
    /// Revolutions after which the once-per-revolution samples repeat (1: synchronous,
    /// 2: period doubling, …), None if they do not within 8 (quasi-periodic or chaotic).
    pub poincare_period: Option<usize>,
    /// Peaks of the tracked 1× response over the whole run (run-ups and coast-downs only).
    pub tracked_1x: Option<Tracked1x>,
}

/// Summary of a transient run (the `--json` output).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransientSummary {
    /// Integrator.
    pub method: String,
    /// Speed profile.
    pub speed: SpeedProfile,
    /// Number of coordinates integrated.
    pub dofs: usize,
    /// Nonlinear elements that acted.
    pub nonlinear_elements: Vec<String>,
    /// End time of the run, s.
    pub duration_s: f64,
    /// Output samples.
    pub samples: usize,
    /// Output interval, s.
    pub sample_interval_s: f64,
    /// Start of the steady window, s.
    pub steady_from_s: f64,
    /// Revolutions in the steady window.
    pub steady_revolutions: f64,
    /// Mean speed over the steady window, rad/s.
    pub steady_speed_rad_s: f64,
    /// Integration counters.
    pub stats: Stats,
    /// Wall-clock time of the integration, s.
    pub elapsed_s: f64,
    /// One entry per recorded orbit.
    pub channels: Vec<ChannelSummary>,
    /// One entry per scalar channel (single DOFs, nonlinear element forces).
    pub signals: Vec<SignalSummary>,
    /// Conditions of the model that make the results questionable.
    pub warnings: Vec<String>,
}

/// Spectra and once-per-revolution samples of one orbit (for plots and files).
#[derive(Debug, Clone)]
pub struct ChannelSignals {
    /// Spectrum of x over the steady window.
    pub x_spectrum: Spectrum,
    /// Spectrum of y over the steady window.
    pub y_spectrum: Spectrum,
    /// Once-per-revolution samples of (x, y) over the steady window.
    pub poincare: PoincareSamples,
    /// Short-time spectra of x over the whole run (run-ups only).
    pub waterfall: Option<Waterfall>,
    /// Tracked 1× component of (x, y) over the whole run (run-ups only).
    pub order_track: Option<(OrderTrack, OrderTrack)>,
}

/// Everything derived from a run.
#[derive(Debug, Clone)]
pub struct TransientPost {
    /// The summary.
    pub summary: TransientSummary,
    /// First sample of the steady window.
    pub steady_start: usize,
    /// One past the last sample of the steady window.
    pub steady_end: usize,
    /// Per-orbit spectra and samples, in the order of the channels.
    pub signals: Vec<ChannelSignals>,
    /// Steady-window spectra of the scalar channels, in the order of `summary.signals`.
    pub signal_spectra: Vec<Spectrum>,
}

/// Post-processes `run`.
pub fn summarize(run: &TransientRun, opts: &PostOptions) -> Result<TransientPost> {
    let r = &run.result;
    let dt = signal::uniform_step(&r.times)?;
    let angle = &r.angle_rad;
    let s0 = steady_start(angle, opts.discard_revs);
    let two_pi = 2.0 * std::f64::consts::PI;
    let total_revs = (angle[angle.len() - 1] - angle[0]) / two_pi;
    if s0 + 16 > r.len() {
        return Err(Error::Argument(format!(
            "transient: --discard-revs {} leaves too little of the run ({total_revs:.1} revolutions) for a steady window",
            opts.discard_revs
        )));
    }
    // At constant speed the window holds whole revolutions, so the 1× line is bin-centred.
    let mut s1 = r.len();
    if let SpeedProfile::Constant(_) = run.profile {
        let revs = ((angle[r.len() - 1] - angle[s0]) / two_pi * (1.0 + 1e-12)).floor();
        if revs >= 1.0 {
            let target = angle[s0] + revs * two_pi;
            s1 = (s0..r.len())
                .find(|&i| angle[i] >= target - 1e-9 * target.max(1.0))
                // The sample at the end angle starts the next revolution: excluded.
                .unwrap_or(r.len())
                .max(s0 + 16);
        }
    }
    let window = s0..s1;
    let steady_revs = (angle[s1 - 1] + (angle[s1 - 1] - angle[s1 - 2]) - angle[s0]) / two_pi;
    let speed = &run.speed_rad_s[window.clone()];
    let mean_speed = speed.iter().sum::<f64>() / speed.len() as f64;
    let mut channels = vec![];
    let mut signals = vec![];
    for ch in &run.channels {
        let (cs, sig) = channel(run, ch, window.clone(), dt, mean_speed, opts)?;
        channels.push(cs);
        signals.push(sig);
    }
    let mut scalar = vec![];
    let mut signal_spectra = vec![];
    for sig in &run.signals {
        let (s, sp) = signal_summary(
            sig,
            &sig.values[window.clone()],
            dt,
            mean_speed,
            opts.max_peaks,
            opts.peak_threshold,
        )?;
        scalar.push(s);
        signal_spectra.push(sp);
    }
    Ok(TransientPost {
        summary: TransientSummary {
            method: r.method.clone(),
            speed: run.profile,
            dofs: run.n_dofs,
            nonlinear_elements: run.nonlinear.clone(),
            duration_s: r.times[r.len() - 1],
            samples: r.len(),
            sample_interval_s: dt,
            steady_from_s: r.times[s0],
            steady_revolutions: steady_revs,
            steady_speed_rad_s: mean_speed,
            stats: r.stats,
            elapsed_s: run.elapsed_s,
            channels,
            signals: scalar,
            warnings: run.warnings.clone(),
        },
        steady_start: s0,
        steady_end: s1,
        signals,
        signal_spectra,
    })
}

fn axis(
    record: &[f64],
    angle: &[f64],
    dt: f64,
    mean_speed: f64,
    opts: &PostOptions,
) -> Result<(AxisSummary, Spectrum)> {
    let a = amplitude(record);
    let h = harmonic_fit(angle, record)?;
    let s = signal::spectrum(record, dt, Window::Hann)?;
    let f_run = mean_speed / (2.0 * std::f64::consts::PI);
    let dominant = peaks(&s, opts.max_peaks, opts.peak_threshold)
        .into_iter()
        .map(|p| Dominant {
            frequency_hz: p.frequency_hz,
            frequency_rad_s: 2.0 * std::f64::consts::PI * p.frequency_hz,
            order: if f_run > 0.0 {
                p.frequency_hz / f_run
            } else {
                f64::NAN
            },
            amplitude_m_0pk: p.amplitude_0pk,
        })
        .collect();
    Ok((
        AxisSummary {
            mean_m: a.mean,
            amplitude_m_0pk: a.amplitude_0pk,
            amplitude_m_pkpk: a.peak_to_peak,
            rms_m: a.rms,
            synchronous_m_0pk: h.amplitude_0pk,
            synchronous_phase_deg: h.phase_rad.to_degrees(),
            dominant,
        },
        s,
    ))
}

fn channel(
    run: &TransientRun,
    ch: &Channel,
    w: std::ops::Range<usize>,
    dt: f64,
    mean_speed: f64,
    opts: &PostOptions,
) -> Result<(ChannelSummary, ChannelSignals)> {
    let r = &run.result;
    let (xs, ys) = (r.q_column(ch.x), r.q_column(ch.y));
    let angle = &r.angle_rad[w.clone()];
    let (x, y) = (&xs[w.clone()], &ys[w.clone()]);
    let (xa, x_spectrum) = axis(x, angle, dt, mean_speed, opts)?;
    let (ya, y_spectrum) = axis(y, angle, dt, mean_speed, opts)?;
    let radius = x
        .iter()
        .zip(y)
        .map(|(a, b)| (a - xa.mean_m).hypot(b - ya.mean_m))
        .fold(0.0, f64::max);
    let poincare = PoincareSamples::sample(&r.times[w.clone()], angle, &[x, y], 0.0)?;
    // Samples repeat to the integration error: 1e-3 of the orbit size (tolerances are far
    // tighter) plus 1e-12 m for an orbit that is a point.
    let tol = 1e-3 * xa.amplitude_m_0pk.max(ya.amplitude_m_0pk) + 1e-12;
    let period = poincare_period(&poincare.values, tol, 8);
    let waterfall = match run.profile {
        SpeedProfile::Constant(_) => None,
        _ => {
            let duration = match run.profile {
                SpeedProfile::Linear { duration, .. } => duration,
                _ => r.times[r.len() - 1],
            };
            // Segment length T balancing the bin width 1/T against the sweep of the 1× line
            // over a segment, k T with k = Ω̇/2π (the fastest ramp of a profile): T = 1/√k.
            // About 80 overlapping segments.
            let k = run.profile.max_accel() / (2.0 * std::f64::consts::PI);
            let t_seg = if k > 0.0 {
                1.0 / k.sqrt()
            } else {
                0.25 * duration
            };
            let n = r.len();
            let seg = ((t_seg / dt).round() as usize).clamp(64.min(n), (n / 4).max(64.min(n)));
            let step = ((n - seg) / 80).max(1);
            let overlap = (1.0 - step as f64 / seg as f64).max(0.0);
            Some(signal::waterfall(
                &r.times,
                &xs,
                &run.speed_rad_s,
                seg,
                overlap,
                Window::Hann,
            )?)
        }
    };
    let order_track = match run.profile {
        SpeedProfile::Constant(_) => None,
        _ => {
            // Whole revolutions per window: 1 up to 600 revolutions, then ~300–600 windows.
            let total = (r.angle_rad[r.len() - 1] - r.angle_rad[0]) / (2.0 * std::f64::consts::PI);
            let revs = (total / 300.0).floor().max(1.0);
            let track = |rec: &[f64]| order_track(&r.angle_rad, &run.speed_rad_s, rec, 1.0, revs);
            Some((track(&xs)?, track(&ys)?))
        }
    };
    let tracked_1x = order_track.as_ref().and_then(|(tx, ty)| {
        Some(Tracked1x {
            revs_per_window: tx.revs_per_window,
            x: tracked_peak(tx)?,
            y: tracked_peak(ty)?,
        })
    });
    Ok((
        ChannelSummary {
            label: ch.label.clone(),
            node: ch.node,
            x: xa,
            y: ya,
            orbit_max_radius_m: radius,
            poincare_samples: poincare.len(),
            poincare_period: period,
            tracked_1x,
        },
        ChannelSignals {
            x_spectrum,
            y_spectrum,
            poincare,
            waterfall,
            order_track,
        },
    ))
}

fn tracked_peak(t: &OrderTrack) -> Option<TrackedPeak> {
    let i = t.peak()?;
    let a = t.amplitude_m_0pk[i];
    Some(TrackedPeak {
        amplitude_m_0pk: a,
        amplitude_m_pkpk: 2.0 * a,
        speed_rad_s: t.speeds_rad_s[i],
        speed_rpm: crate::units::rad_s_to_rpm(t.speeds_rad_s[i]),
        phase_deg: t.phase_deg[i],
    })
}
