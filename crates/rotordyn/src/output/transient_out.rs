//! Output of transient runs: a table for people, orbit, spectrum, Poincaré and waterfall
//! plots, and every file of a run (`write_transient`; time histories in `time_history`).

use std::path::Path;

use super::svg::{format_number, palette, Chart, Marker, Series, Stroke, Style};
use super::table::render;
pub use super::time_history::{
    read_time_histories_binary, write_time_histories_binary, write_time_histories_csv, BINARY_MAGIC,
};
use crate::analysis::signal::{Spectrum, Waterfall};
use crate::analysis::transient::{ChannelSignals, TransientPost, TransientRun, TransientSummary};
use crate::error::{Error, Result};
use crate::integrate::SpeedProfile;
use crate::units::rad_s_to_rpm;

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Argument(format!("{}: cannot write: {e}", path.display()))
}

fn sci(v: f64) -> String {
    format!("{v:.4e}")
}

fn speed_text(p: &SpeedProfile) -> String {
    match *p {
        SpeedProfile::Constant(w) => format!("{:.1} rpm ({w:.3} rad/s)", rad_s_to_rpm(w)),
        SpeedProfile::Linear { from, to, duration } => format!(
            "run-up {:.1} → {:.1} rpm over {duration} s",
            rad_s_to_rpm(from),
            rad_s_to_rpm(to)
        ),
        SpeedProfile::Piecewise(ref p) => {
            let segs: Vec<String> = p
                .segments()
                .iter()
                .map(|s| {
                    if s.from == s.to {
                        format!("hold {:.1} rpm {} s", rad_s_to_rpm(s.from), s.duration)
                    } else {
                        format!(
                            "{:.1} → {:.1} rpm {} s",
                            rad_s_to_rpm(s.from),
                            rad_s_to_rpm(s.to),
                            s.duration
                        )
                    }
                })
                .collect();
            format!("profile {}", segs.join(", "))
        }
    }
}

/// Per-orbit steady amplitudes (x and y, 0-peak and peak-to-peak) and dominant frequencies.
pub fn transient_table(s: &TransientSummary) -> String {
    let mut out = format!(
        "Transient response, {}, {} ({} DOFs{}), {} samples to {:.4} s\n\
         Steady window from {:.4} s ({:.1} revolutions at {:.1} rpm mean); amplitudes in m\n\
         {} steps, {} rejected, {} evaluations, {:.3} s\n\n",
        s.method,
        speed_text(&s.speed),
        s.dofs,
        if s.nonlinear_elements.is_empty() {
            String::new()
        } else {
            format!(", {} nonlinear elements", s.nonlinear_elements.len())
        },
        s.samples,
        s.duration_s,
        s.steady_from_s,
        s.steady_revolutions,
        rad_s_to_rpm(s.steady_speed_rad_s),
        s.stats.steps,
        s.stats.rejected,
        s.stats.evaluations,
        s.elapsed_s
    );

    let rows: Vec<Vec<String>> = s
        .channels
        .iter()
        .map(|c| {
            vec![
                c.label.clone(),
                sci(c.x.amplitude_m_0pk),
                sci(c.x.amplitude_m_pkpk),
                sci(c.y.amplitude_m_0pk),
                sci(c.y.amplitude_m_pkpk),
                sci(c.x.synchronous_m_0pk),
                sci(c.y.synchronous_m_0pk),
                match c.poincare_period {
                    Some(p) => p.to_string(),
                    None => "none ≤ 8".into(),
                },
            ]
        })
        .collect();
    out.push_str(&render(
        &[
            "orbit",
            "x 0-pk",
            "x pk-pk",
            "y 0-pk",
            "y pk-pk",
            "x 1× 0-pk",
            "y 1× 0-pk",
            "period (revs)",
        ],
        &rows,
    ));
    out.push_str("\nDominant frequencies (Hann window, 0-peak amplitudes)\n\n");
    let mut rows = vec![];
    for c in &s.channels {
        for (dir, a) in [("x", &c.x), ("y", &c.y)] {
            for d in &a.dominant {
                rows.push(vec![
                    c.label.clone(),
                    dir.into(),
                    format!("{:.3}", d.frequency_hz),
                    format!("{:.1}", 60.0 * d.frequency_hz),
                    format!("{:.3}×", d.order),
                    sci(d.amplitude_m_0pk),
                ]);
            }
        }
    }
    out.push_str(&render(
        &["orbit", "dir", "freq Hz", "freq cpm", "order", "0-pk m"],
        &rows,
    ));
    out.push_str(&super::run_up_out::tracked_table(s));
    out.push_str(&super::signals_out::signals_table(s));
    out
}

/// Writes `poincare.csv`: once-per-revolution samples of every orbit.
pub fn write_poincare_csv(path: &Path, post: &TransientPost) -> Result<()> {
    let mut w = super::atomic::csv_writer();
    w.write_record(["orbit", "revolution", "time_s", "x_m", "y_m"])
        .map_err(|e| io_err(path, e))?;
    for (c, s) in post.summary.channels.iter().zip(&post.signals) {
        let p = &s.poincare;
        for k in 0..p.len() {
            w.write_record([
                c.label.clone(),
                k.to_string(),
                p.times_s[k].to_string(),
                p.values[0][k].to_string(),
                p.values[1][k].to_string(),
            ])
            .map_err(|e| io_err(path, e))?;
        }
    }
    super::atomic::finish_csv(w, path)
}

/// Writes `spectra.csv`: the steady-window spectra (0-peak amplitudes) of every orbit.
pub fn write_spectra_csv(path: &Path, post: &TransientPost) -> Result<()> {
    let mut w = super::atomic::csv_writer();
    let mut head = vec!["frequency_hz".to_string()];
    for c in &post.summary.channels {
        let l = c.label.replace(' ', "_");
        head.push(format!("{l}_x_m_0pk"));
        head.push(format!("{l}_y_m_0pk"));
    }
    w.write_record(&head).map_err(|e| io_err(path, e))?;
    let Some(first) = post.signals.first() else {
        return super::atomic::finish_csv(w, path);
    };
    for (k, f) in first.x_spectrum.frequencies_hz.iter().enumerate() {
        let mut row = vec![f.to_string()];
        for s in &post.signals {
            row.push(s.x_spectrum.amplitude_0pk[k].to_string());
            row.push(s.y_spectrum.amplitude_0pk[k].to_string());
        }
        w.write_record(&row).map_err(|e| io_err(path, e))?;
    }
    super::atomic::finish_csv(w, path)
}

/// Orbit (y against x) of one recorded orbit: the whole run faint, the steady window solid,
/// once-per-revolution samples as markers. Axes share one scale.
pub fn orbit_svg(run: &TransientRun, post: &TransientPost, channel: usize) -> String {
    let ch = &run.channels[channel];
    let r = &run.result;
    let (xs, ys) = (r.q_column(ch.x), r.q_column(ch.y));
    let pts: Vec<(f64, f64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
    let (s0, s1) = (post.steady_start, post.steady_end);
    let (mut cx, mut cy) = (0.0, 0.0);
    let (mut xl, mut xh, mut yl, mut yh) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in &pts {
        xl = xl.min(x);
        xh = xh.max(x);
        yl = yl.min(y);
        yh = yh.max(y);
    }
    if xl <= xh {
        cx = 0.5 * (xl + xh);
        cy = 0.5 * (yl + yh);
    }
    let half = (0.5 * (xh - xl).max(yh - yl)).max(1e-12) * 1.1;
    let mut c = Chart::new(
        format!("Orbit at {} ({})", ch.label, speed_text(&run.profile)),
        "x [m]",
        "y [m]",
    )
    .with_x_range(cx - half * 1.6, cx + half * 1.6)
    .with_y_range(cy - half, cy + half)
    .with_size(800, 500);
    c.push(Series::new(
        "start-up transient",
        pts[..=s0.min(pts.len() - 1)].to_vec(),
        Style::line("#bbbbbb").with_width(0.8),
    ));
    c.push(Series::new(
        "steady window",
        pts[s0..s1].to_vec(),
        Style::line(palette(0)).with_width(1.2),
    ));
    let p = &post.signals[channel].poincare;
    c.push(Series::new(
        "once per revolution",
        p.values[0]
            .iter()
            .copied()
            .zip(p.values[1].iter().copied())
            .collect(),
        Style::markers(palette(3), Marker::Circle),
    ));
    c.to_svg()
}

/// Poincaré map (once-per-revolution samples, y against x) of one orbit.
pub fn poincare_svg(label: &str, sig: &ChannelSignals) -> String {
    let p = &sig.poincare;
    let mut c = Chart::new(
        format!("Once-per-revolution samples at {label}"),
        "x [m]",
        "y [m]",
    );
    c.push(Series::new(
        format!("{} revolutions", p.len()),
        p.values[0]
            .iter()
            .copied()
            .zip(p.values[1].iter().copied())
            .collect(),
        Style::markers(palette(3), Marker::Circle),
    ));
    c.to_svg()
}

/// Steady-window spectra of x and y (Hann, 0-peak) with the running-speed orders marked.
pub fn spectrum_svg(label: &str, sig: &ChannelSignals, speed_rad_s: f64) -> String {
    let f_run = speed_rad_s / (2.0 * std::f64::consts::PI);
    let line = |s: &Spectrum| -> Vec<(f64, f64)> {
        s.frequencies_hz
            .iter()
            .copied()
            .zip(s.amplitude_0pk.iter().copied())
            .skip(1)
            .collect()
    };
    let top = sig
        .x_spectrum
        .amplitude_0pk
        .iter()
        .chain(&sig.y_spectrum.amplitude_0pk)
        .skip(1)
        .fold(0.0f64, |a, &b| a.max(b));
    let fmax = (8.0 * f_run).min(*sig.x_spectrum.frequencies_hz.last().unwrap_or(&1.0));
    let mut c = Chart::new(
        format!("Spectrum at {label} (Hann window, amplitude 0-peak)"),
        "frequency [Hz]",
        "amplitude [m, 0-peak]",
    )
    .with_x_range(0.0, if fmax > 0.0 { fmax } else { 1.0 })
    .with_y_range(0.0, if top > 0.0 { 1.25 * top } else { 1.0 });
    for k in 1..=8 {
        let f = k as f64 * f_run;
        if f > fmax {
            break;
        }
        c.push(Series::new(
            "",
            vec![(f, 0.0), (f, 1.25 * top)],
            Style::line("#999999")
                .with_stroke(Stroke::Dotted)
                .with_width(0.8)
                .in_legend(false),
        ));
        c.annotate(f + 0.01 * fmax, 1.2 * top, format!("{k}×"), "#555555");
    }
    c.push(Series::new(
        "x",
        line(&sig.x_spectrum),
        Style::line(palette(0)),
    ));
    c.push(Series::new(
        "y",
        line(&sig.y_spectrum),
        Style::line(palette(1)).with_stroke(Stroke::Dashed),
    ));
    c.to_svg()
}

/// Waterfall (cascade) of the x spectra over a run-up: one trace per segment at its mean
/// speed, height proportional to the 0-peak amplitude, with the 1× and 2× order lines.
pub fn waterfall_svg(label: &str, w: &Waterfall) -> String {
    let rpm: Vec<f64> = w.speeds_rad_s.iter().map(|&s| rad_s_to_rpm(s)).collect();
    let (r0, r1) = (
        rpm.first().copied().unwrap_or(0.0),
        rpm.last().copied().unwrap_or(1.0),
    );
    let spacing = if rpm.len() > 1 {
        ((r1 - r0) / (rpm.len() - 1) as f64).abs()
    } else {
        1.0
    };
    let top = w
        .amplitude_0pk
        .iter()
        .flat_map(|r| r.iter().skip(1))
        .fold(0.0f64, |a, &b| a.max(b));
    // The tallest peak spans four trace spacings.
    let scale = if top > 0.0 {
        4.0 * spacing.max(1e-9) / top
    } else {
        0.0
    };
    let fmax_run =
        w.speeds_rad_s.iter().fold(0.0f64, |a, &b| a.max(b)) / (2.0 * std::f64::consts::PI);
    let fmax = (3.0 * fmax_run)
        .min(*w.frequencies_hz.last().unwrap_or(&1.0))
        .max(1e-9);
    let ylo = r0.min(r1) - spacing;
    let yhi = r0.max(r1) + 5.0 * spacing;
    let mut c = Chart::new(
        format!(
            "Waterfall at {label}, x (Hann, 0-peak; tallest trace = {} m)",
            format_number(top)
        ),
        "frequency [Hz]",
        "rotor speed [rpm] (trace height ∝ amplitude)",
    )
    .with_x_range(0.0, fmax)
    .with_y_range(ylo, yhi)
    .with_size(800, 600);
    for (k, color) in [(1.0, "#d62728"), (2.0, "#2ca02c")] {
        let (f0, f1) = (k * r0 / 60.0, k * r1 / 60.0);
        c.push(Series::new(
            format!("{}×", format_number(k)),
            vec![(f0, r0), (f1, r1)],
            Style::line(color)
                .with_stroke(Stroke::Dashed)
                .with_width(1.0),
        ));
    }
    for (i, row) in w.amplitude_0pk.iter().enumerate() {
        let pts = w
            .frequencies_hz
            .iter()
            .zip(row)
            .skip(1)
            .take_while(|(f, _)| **f <= fmax * 1.01)
            .map(|(&f, &a)| (f, rpm[i] + scale * a))
            .collect();
        c.push(Series::new(
            "",
            pts,
            Style::line("#1f3f7f").with_width(0.7).in_legend(false),
        ));
    }
    c.to_svg()
}

/// Writes every file of a run into `dir`: time histories (CSV, and binary when `binary`),
/// spectra and Poincaré CSVs, orbit, spectrum and Poincaré SVGs per orbit, waterfall SVGs
/// and the tracked 1× Bode plot and CSV for run-ups. Returns the file names written.
pub fn write_transient(
    dir: &Path,
    run: &TransientRun,
    post: &TransientPost,
    binary: bool,
) -> Result<Vec<String>> {
    let mut names = vec![];
    let mut put = |name: String, text: String| -> Result<()> {
        let p = dir.join(&name);
        super::atomic::write(&p, text.as_bytes())?;
        names.push(name);
        Ok(())
    };
    let speed = post.summary.steady_speed_rad_s;
    let mut tracks = vec![];
    for (i, (ch, sig)) in run.channels.iter().zip(&post.signals).enumerate() {
        let tag = ch.label.replace(' ', "_").replace(['(', ')'], "");
        put(format!("orbit_{tag}.svg"), orbit_svg(run, post, i))?;
        put(
            format!("spectrum_{tag}.svg"),
            spectrum_svg(&ch.label, sig, speed),
        )?;
        put(format!("poincare_{tag}.svg"), poincare_svg(&ch.label, sig))?;
        if let Some(w) = &sig.waterfall {
            put(format!("waterfall_{tag}.svg"), waterfall_svg(&ch.label, w))?;
        }
        if let Some((tx, ty)) = &sig.order_track {
            put(
                format!("tracked_bode_{tag}.svg"),
                super::run_up_out::tracked_bode_svg(&ch.label, tx, ty),
            )?;
            let name = format!("order_track_{tag}.csv");
            super::run_up_out::write_order_track_csv(&dir.join(&name), tx, ty)?;
            tracks.push(name);
        }
    }
    names.append(&mut tracks);
    let state = serde_json::to_string_pretty(&run.final_state)
        .map_err(|e| crate::error::Error::Argument(format!("final_state.json: {e}")))?;
    super::atomic::write(&dir.join("final_state.json"), (state + "\n").as_bytes())?;
    names.push("final_state.json".into());
    write_time_histories_csv(&dir.join("time_histories.csv"), run)?;
    names.push("time_histories.csv".into());
    if binary {
        write_time_histories_binary(&dir.join("time_histories.bin"), run)?;
        names.push("time_histories.bin".into());
    }
    write_spectra_csv(&dir.join("spectra.csv"), post)?;
    names.push("spectra.csv".into());
    write_poincare_csv(&dir.join("poincare.csv"), post)?;
    names.push("poincare.csv".into());
    let steady_from = post.summary.steady_from_s;
    for (k, (sig, spec)) in run.signals.iter().zip(&post.signal_spectra).enumerate() {
        let stem = super::signals_out::column(&sig.label, &sig.unit);
        let text = super::signals_out::signal_svg(run, k, steady_from);
        super::atomic::write(&dir.join(format!("signal_{stem}.svg")), text.as_bytes())?;
        names.push(format!("signal_{stem}.svg"));
        let text = super::signals_out::signal_spectrum_svg(&sig.label, &sig.unit, spec, speed);
        let name = format!("signal_spectrum_{stem}.svg");
        super::atomic::write(&dir.join(&name), text.as_bytes())?;
        names.push(name);
    }
    if !run.signals.is_empty() {
        super::signals_out::write_signals_csv(&dir.join("signals.csv"), run)?;
        names.push("signals.csv".into());
        super::signals_out::write_signal_spectra_csv(&dir.join("signal_spectra.csv"), post)?;
        names.push("signal_spectra.csv".into());
    }
    Ok(names)
}
