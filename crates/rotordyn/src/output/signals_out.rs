//! Output of the scalar channels of a transient run (single DOFs, nonlinear element forces):
//! the peak/RMS table, their time histories and steady-window spectra as CSV and SVG.

use std::path::Path;

use super::svg::{palette, Chart, Series, Stroke, Style};
use super::table::render;
use crate::analysis::signal::Spectrum;
use crate::analysis::transient::{TransientPost, TransientRun, TransientSummary};
use crate::error::{Error, Result};

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Argument(format!("{}: cannot write: {e}", path.display()))
}

fn sci(v: f64) -> String {
    format!("{v:.4e}")
}

/// Column name of a channel (in `signals.csv`, and the stem of its SVG file names): its label
/// with spaces as `_`, then its unit.
pub fn column(label: &str, unit: &str) -> String {
    let stem: String = label
        .chars()
        .map(|c| match c {
            ' ' | '(' | ')' | ',' => '_',
            c => c,
        })
        .collect::<String>()
        .split('_')
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join("_");
    let unit = match unit {
        "N·m" => "Nm",
        "-" => "1",
        u => u,
    };
    format!("{stem}_{unit}")
}

/// Steady-window table of the scalar channels: mean, min, max, peak |value|, 0-peak, RMS and
/// the largest spectral line. Empty when there are none.
pub fn signals_table(summary: &TransientSummary) -> String {
    let s = &summary.signals;
    if s.is_empty() {
        return String::new();
    }
    let rows: Vec<Vec<String>> = s
        .iter()
        .map(|c| {
            let line = c.dominant.first();
            vec![
                c.label.clone(),
                c.unit.clone(),
                sci(c.mean),
                sci(c.min),
                sci(c.max),
                sci(c.peak_abs),
                sci(c.amplitude_0pk),
                sci(c.rms),
                sci(c.rms_ac),
                line.map_or("-".into(), |l| format!("{:.3}", l.frequency_hz)),
                line.map_or("-".into(), |l| format!("{:.3}×", l.order)),
                line.map_or("-".into(), |l| sci(l.amplitude_0pk)),
            ]
        })
        .collect();
    let mut out = String::from(
        "\nChannels over the steady window (0-pk = half the peak-to-peak; peak = largest |value|; \
         RMS ac = about the mean; line = largest spectral line, mean removed)\n",
    );
    out.push_str(&render(
        &[
            "channel",
            "unit",
            "mean",
            "min",
            "max",
            "peak",
            "0-pk",
            "RMS",
            "RMS ac",
            "line Hz",
            "order",
            "line 0-pk",
        ],
        &rows,
    ));
    out
}

/// Writes `signals.csv`: time, then every scalar channel.
pub fn write_signals_csv(path: &Path, run: &TransientRun) -> Result<()> {
    let mut w = super::atomic::csv_writer();
    let mut head = vec!["time_s".to_string()];
    head.extend(run.signals.iter().map(|s| column(&s.label, &s.unit)));
    w.write_record(&head).map_err(|e| io_err(path, e))?;
    for (k, t) in run.result.times.iter().enumerate() {
        let mut row = vec![format!("{t:e}")];
        row.extend(run.signals.iter().map(|s| format!("{:e}", s.values[k])));
        w.write_record(&row).map_err(|e| io_err(path, e))?;
    }
    super::atomic::finish_csv(w, path)
}

/// Writes `signal_spectra.csv`: steady-window spectra (0-peak, mean removed) of every channel.
pub fn write_signal_spectra_csv(path: &Path, post: &TransientPost) -> Result<()> {
    let mut w = super::atomic::csv_writer();
    let mut head = vec!["frequency_hz".to_string()];
    head.extend(
        post.summary
            .signals
            .iter()
            .map(|s| format!("{}_0pk", column(&s.label, &s.unit))),
    );
    w.write_record(&head).map_err(|e| io_err(path, e))?;
    if let Some(first) = post.signal_spectra.first() {
        for (k, f) in first.frequencies_hz.iter().enumerate() {
            let mut row = vec![f.to_string()];
            for s in &post.signal_spectra {
                // Bin 0 holds |mean|: the spectra are of the fluctuation.
                row.push(if k == 0 { 0.0 } else { s.amplitude_0pk[k] }.to_string());
            }
            w.write_record(&row).map_err(|e| io_err(path, e))?;
        }
    }
    super::atomic::finish_csv(w, path)
}

/// Axis range of `values` with a 5 % margin (a constant signal gets ±1 % of its size, or ±1).
fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else if lo != 0.0 {
        0.01 * lo.abs()
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

/// Time history of scalar channel `k` over the whole run, the steady window (from
/// `steady_from_s`) marked by a vertical line.
pub fn signal_svg(run: &TransientRun, k: usize, steady_from_s: f64) -> String {
    let s = &run.signals[k];
    let t = &run.result.times;
    let (lo, hi) = span(s.values.iter().copied());
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0),
    );
    let mut c = Chart::new(
        format!("{} against time", s.label),
        "time [s]",
        format!("{} [{}]", s.label, s.unit),
    )
    .with_x_range(t0, if t1 > t0 { t1 } else { t0 + 1.0 })
    .with_y_range(lo, hi);
    c.push(Series::new(
        "steady window from here",
        vec![(steady_from_s, lo), (steady_from_s, hi)],
        Style::line("#999999")
            .with_stroke(Stroke::Dotted)
            .with_width(0.8),
    ));
    c.push(Series::new(
        s.label.clone(),
        t.iter().copied().zip(s.values.iter().copied()).collect(),
        Style::line(palette(0)).with_width(0.8),
    ));
    c.to_svg()
}

/// Steady-window spectrum (0-peak, mean removed) of a scalar channel, with the first eight
/// orders of the running speed marked; the axis ends at 8× (or the Nyquist frequency).
pub fn signal_spectrum_svg(label: &str, unit: &str, spec: &Spectrum, speed_rad_s: f64) -> String {
    let f_run = speed_rad_s / (2.0 * std::f64::consts::PI);
    let nyq = spec.frequencies_hz.last().copied().unwrap_or(1.0);
    let fmax = if f_run > 0.0 {
        (8.0 * f_run).min(nyq)
    } else {
        nyq
    };
    let fmax = if fmax > 0.0 { fmax } else { 1.0 };
    // Bin 0 holds |mean|: the plot shows the fluctuation, scaled to what lies on the axis.
    let pts: Vec<(f64, f64)> = spec
        .frequencies_hz
        .iter()
        .copied()
        .zip(spec.amplitude_0pk.iter().copied())
        .skip(1)
        .filter(|(f, _)| *f <= fmax)
        .collect();
    let top = pts.iter().fold(0.0f64, |a, p| a.max(p.1));
    let top = if top > 0.0 { 1.25 * top } else { 1.0 };
    let mut c = Chart::new(
        format!("Spectrum of {label} (steady window, mean removed, 0-peak)"),
        "frequency [Hz]",
        format!("amplitude [{unit}, 0-peak]"),
    )
    .with_x_range(0.0, fmax)
    .with_y_range(0.0, top);
    for k in 1..=8 {
        let f = k as f64 * f_run;
        if f_run <= 0.0 || f > fmax {
            break;
        }
        c.push(Series::new(
            "",
            vec![(f, 0.0), (f, top)],
            Style::line("#999999")
                .with_stroke(Stroke::Dotted)
                .with_width(0.8)
                .in_legend(false),
        ));
        c.annotate(f + 0.01 * fmax, 0.96 * top, format!("{k}×"), "#555555");
    }
    // One series, named in the title: no legend over the order labels.
    c.push(Series::new(
        label.to_string(),
        pts,
        Style::line(palette(0)).in_legend(false),
    ));
    c.to_svg()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectrum_plot_scales_to_the_fluctuation_not_the_mean() {
        // A 16.2 N mean with a 0.3 N line at 1×: the axis must show the line, not the mean.
        let spec = Spectrum {
            frequencies_hz: (0..64).map(|k| k as f64).collect(),
            amplitude_0pk: (0..64)
                .map(|k| match k {
                    0 => 16.2,
                    50 => 0.3,
                    _ => 0.0,
                })
                .collect(),
            mean: 16.2,
            resolution_hz: 1.0,
            window: crate::analysis::signal::Window::Hann,
        };
        let svg = signal_spectrum_svg(
            "sfd transmitted",
            "N",
            &spec,
            2.0 * std::f64::consts::PI * 50.0,
        );
        assert!(svg.contains("<svg") && svg.contains("1×"), "{svg}");
        assert!(svg.contains("amplitude [N, 0-peak]"));
        assert_eq!(span([2.0, 2.0].into_iter()), (1.98, 2.02));
        assert_eq!(span([0.0, 10.0].into_iter()), (-0.5, 10.5));
    }
}
