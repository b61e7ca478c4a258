//! Output of the scalar channels of a transient run (single DOFs, nonlinear element forces):
//! the peak/RMS table, their time histories and steady-window spectra as CSV.

use std::path::Path;

use super::table::render;
use crate::analysis::transient::{TransientPost, TransientRun, TransientSummary};
use crate::error::{Error, Result};

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Argument(format!("{}: cannot write: {e}", path.display()))
}

fn sci(v: f64) -> String {
    format!("{v:.4e}")
}

/// Column name of a channel: its label with spaces as `_`, then its unit.
fn column(label: &str, unit: &str) -> String {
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
