//! Output of forced-response results: tables, CSV files, Bode, polar and deflected-shape plots.

use std::path::Path;

use super::svg::{palette, Chart, Series, Stroke, Style};
use super::table::render;
use crate::analysis::unbalance::{FrfResult, OrbitWhirl, UnbalanceResult};
use crate::error::{Error, Result};
use crate::units::rad_s_to_rpm;

fn csv_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Argument(format!("{}: cannot write: {e}", path.display()))
}

pub(crate) fn write_csv(path: &Path, header: &[String], rows: &[Vec<String>]) -> Result<()> {
    let mut w = super::atomic::csv_writer();
    w.write_record(header).map_err(|e| csv_err(path, e))?;
    for r in rows {
        w.write_record(r).map_err(|e| csv_err(path, e))?;
    }
    super::atomic::finish_csv(w, path)
}

fn sci(v: f64) -> String {
    format!("{v:.4e}")
}

/// Short label of a probe, e.g. `node 29 @ 45°`.
fn probe_label(node: usize, angle: f64) -> String {
    format!("node {node} @ {}°", super::svg::format_number(angle))
}

/// Name of an orbit whirl.
pub fn orbit_whirl_name(w: OrbitWhirl) -> &'static str {
    match w {
        OrbitWhirl::Forward => "forward",
        OrbitWhirl::Backward => "backward",
        OrbitWhirl::Planar => "planar",
    }
}

/// Probe amplitudes (0-peak and peak-to-peak) and phase at each speed, then each probe's peak.
pub fn unbalance_table(r: &UnbalanceResult) -> String {
    let mut s = String::from("Unbalance response (amplitudes in m; phase = lag behind the unbalance reference, degrees)\n");
    for u in &r.unbalances {
        s.push_str(&format!(
            "  unbalance: node {}, {} kg·m at {}°\n",
            u.node, u.magnitude_kg_m, u.phase_deg
        ));
    }
    s.push('\n');
    let mut header = vec!["speed rad/s".to_string(), "speed rpm".to_string()];
    for p in &r.probes {
        let l = probe_label(p.node, p.angle_deg);
        header.push(format!("{l} 0-pk"));
        header.push(format!("{l} pk-pk"));
        header.push(format!("{l} lag°"));
    }
    let rows: Vec<Vec<String>> = r
        .speeds_rad_s
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let mut row = vec![format!("{w:.3}"), format!("{:.1}", rad_s_to_rpm(w))];
            for p in &r.probes {
                row.push(sci(p.amplitude_m_0pk[i]));
                row.push(sci(p.amplitude_m_pkpk[i]));
                row.push(format!("{:.2}", p.phase_lag_deg[i]));
            }
            row
        })
        .collect();
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    s.push_str(&render(&h, &rows));
    if !r.probes.is_empty() {
        s.push_str("\nPeaks over the speed range\n\n");
        let rows: Vec<Vec<String>> = r
            .probes
            .iter()
            .map(|p| {
                let i = (0..p.amplitude_m_0pk.len())
                    .max_by(|&a, &b| p.amplitude_m_0pk[a].total_cmp(&p.amplitude_m_0pk[b]))
                    .unwrap_or(0);
                vec![
                    probe_label(p.node, p.angle_deg),
                    format!("{:.3}", r.speeds_rad_s[i]),
                    format!("{:.1}", rad_s_to_rpm(r.speeds_rad_s[i])),
                    sci(p.amplitude_m_0pk[i]),
                    sci(p.amplitude_m_pkpk[i]),
                    format!("{:.2}", p.phase_lag_deg[i]),
                ]
            })
            .collect();
        s.push_str(&render(
            &[
                "probe",
                "speed rad/s",
                "speed rpm",
                "0-pk m",
                "pk-pk m",
                "lag°",
            ],
            &rows,
        ));
    }
    s
}

/// The FRF at each frequency.
pub fn frf_table(h: &FrfResult) -> String {
    let mut s = format!(
        "{} H = {}{} / F {}{} at rotor speed {:.3} rad/s ({:.1} rpm), |H| in {}\n\n",
        h.kind.name(),
        h.output.1.name(),
        h.output.0,
        h.input.1.name(),
        h.input.0,
        h.speed_rad_s,
        rad_s_to_rpm(h.speed_rad_s),
        h.kind.unit()
    );
    let rows: Vec<Vec<String>> = (0..h.frequencies_rad_s.len())
        .map(|i| {
            vec![
                format!("{:.3}", h.frequencies_rad_s[i]),
                format!(
                    "{:.4}",
                    h.frequencies_rad_s[i] / (2.0 * std::f64::consts::PI)
                ),
                sci(h.amplitude[i]),
                format!("{:.2}", h.phase_deg[i]),
                sci(h.re[i]),
                sci(h.im[i]),
            ]
        })
        .collect();
    s.push_str(&render(
        &["freq rad/s", "freq Hz", "|H|", "phase°", "Re H", "Im H"],
        &rows,
    ));
    s
}

/// Writes `unbalance.csv` (probes per speed), `orbits.csv` (node orbits per speed) and, when
/// present, `deflected_shape.csv`.
pub fn write_unbalance(dir: &Path, r: &UnbalanceResult) -> Result<()> {
    let mut header = vec!["speed_rad_s".to_string(), "speed_rpm".to_string()];
    for p in &r.probes {
        let t = format!("node{}_{}deg", p.node, p.angle_deg);
        for q in [
            "amplitude_m_0pk",
            "amplitude_m_pkpk",
            "phase_deg",
            "phase_lag_deg",
        ] {
            header.push(format!("{t}_{q}"));
        }
    }
    let rows: Vec<Vec<String>> = r
        .speeds_rad_s
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let mut row = vec![w.to_string(), rad_s_to_rpm(w).to_string()];
            for p in &r.probes {
                row.push(p.amplitude_m_0pk[i].to_string());
                row.push(p.amplitude_m_pkpk[i].to_string());
                row.push(p.phase_deg[i].to_string());
                row.push(p.phase_lag_deg[i].to_string());
            }
            row
        })
        .collect();
    write_csv(&dir.join("unbalance.csv"), &header, &rows)?;
    let header: Vec<String> = [
        "speed_rad_s",
        "node",
        "major_m_0pk",
        "minor_m_0pk",
        "major_angle_deg",
        "whirl",
    ]
    .map(String::from)
    .to_vec();
    let mut rows = vec![];
    for (i, &w) in r.speeds_rad_s.iter().enumerate() {
        for n in &r.nodes {
            let o = n.orbits[i];
            rows.push(vec![
                w.to_string(),
                n.node.to_string(),
                o.major_m_0pk.to_string(),
                o.minor_m_0pk.to_string(),
                o.major_angle_deg.to_string(),
                orbit_whirl_name(o.whirl).into(),
            ]);
        }
    }
    write_csv(&dir.join("orbits.csv"), &header, &rows)?;
    if let Some(s) = &r.deflected_shape {
        let header: Vec<String> = [
            "node",
            "z_m",
            "x_re_m",
            "x_im_m",
            "y_re_m",
            "y_im_m",
            "major_m_0pk",
            "minor_m_0pk",
            "whirl",
        ]
        .map(String::from)
        .to_vec();
        let rows: Vec<Vec<String>> = (0..s.nodes.len())
            .map(|i| {
                vec![
                    s.nodes[i].to_string(),
                    s.z_m[i].to_string(),
                    s.x_re_m[i].to_string(),
                    s.x_im_m[i].to_string(),
                    s.y_re_m[i].to_string(),
                    s.y_im_m[i].to_string(),
                    s.orbits[i].major_m_0pk.to_string(),
                    s.orbits[i].minor_m_0pk.to_string(),
                    orbit_whirl_name(s.orbits[i].whirl).into(),
                ]
            })
            .collect();
        write_csv(&dir.join("deflected_shape.csv"), &header, &rows)?;
    }
    Ok(())
}

/// Writes `frf.csv`.
pub fn write_frf(dir: &Path, h: &FrfResult) -> Result<()> {
    let header: Vec<String> = [
        "frequency_rad_s",
        "frequency_hz",
        "amplitude",
        "phase_deg",
        "re",
        "im",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<String>> = (0..h.frequencies_rad_s.len())
        .map(|i| {
            vec![
                h.frequencies_rad_s[i].to_string(),
                (h.frequencies_rad_s[i] / (2.0 * std::f64::consts::PI)).to_string(),
                h.amplitude[i].to_string(),
                h.phase_deg[i].to_string(),
                h.re[i].to_string(),
                h.im[i].to_string(),
            ]
        })
        .collect();
    write_csv(&dir.join("frf.csv"), &header, &rows)
}

/// Two charts stacked into one SVG document (amplitude above, phase below).
pub(crate) fn stack(top: &Chart, bottom: &Chart) -> String {
    let (a, b) = (top.to_svg(), bottom.to_svg());
    let w = top.width.max(bottom.width);
    let h = top.height + bottom.height;
    let b = b.replacen("<svg ", &format!("<svg x=\"0\" y=\"{}\" ", top.height), 1);
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n{a}{b}</svg>\n"
    )
}

/// Unwraps a phase sequence in degrees (removes 360° jumps) for plotting.
pub(crate) fn unwrap_deg(p: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(p.len());
    let mut shift = 0.0;
    for (i, &v) in p.iter().enumerate() {
        if i > 0 {
            let d = v + shift - out[i - 1];
            if d > 180.0 {
                shift -= 360.0;
            } else if d < -180.0 {
                shift += 360.0;
            }
        }
        out.push(v + shift);
    }
    out
}

/// Bode plot: probe amplitude (0-peak) and phase lag against speed, one line per probe.
pub fn bode_svg(r: &UnbalanceResult) -> String {
    let x: Vec<f64> = r.speeds_rad_s.iter().map(|&w| rad_s_to_rpm(w)).collect();
    let mut amp = Chart::new(
        "Unbalance response: amplitude",
        "rotor speed [rpm]",
        "amplitude, 0-peak [m]",
    )
    .with_size(800, 450);
    let mut ph = Chart::new(
        "Unbalance response: phase lag",
        "rotor speed [rpm]",
        "phase lag [deg]",
    )
    .with_size(800, 450);
    let (mut amax, mut pmin, mut pmax) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for (i, p) in r.probes.iter().enumerate() {
        let l = probe_label(p.node, p.angle_deg);
        let st = Style::line(palette(i));
        amax = p.amplitude_m_0pk.iter().fold(amax, |a, &v| a.max(v));
        amp.push(Series::new(
            l.clone(),
            x.iter()
                .copied()
                .zip(p.amplitude_m_0pk.iter().copied())
                .collect(),
            st.clone(),
        ));
        // The phase of a zero response (standstill) is undefined: leave those points out.
        let kept: Vec<usize> = (0..x.len())
            .filter(|&k| p.amplitude_m_0pk[k] > 0.0)
            .collect();
        let lag = unwrap_deg(&kept.iter().map(|&k| p.phase_lag_deg[k]).collect::<Vec<_>>());
        for v in &lag {
            pmin = pmin.min(*v);
            pmax = pmax.max(*v);
        }
        ph.push(Series::new(
            l,
            kept.iter().map(|&k| x[k]).zip(lag).collect(),
            st,
        ));
    }
    // Headroom above the data keeps the legend clear of it.
    if amax > 0.0 {
        amp = amp.with_y_range(0.0, 1.3 * amax);
    }
    if pmax > pmin {
        ph = ph.with_y_range(pmin - 10.0, pmax + 0.35 * (pmax - pmin) + 10.0);
    }
    stack(&amp, &ph)
}

/// Polar (Nyquist) plot of each probe's complex response, Re against Im, m (0-peak).
pub fn polar_svg(r: &UnbalanceResult) -> String {
    let lim = r
        .probes
        .iter()
        .flat_map(|p| p.amplitude_m_0pk.iter())
        .fold(0.0f64, |a, &v| a.max(v));
    let lim = if lim > 0.0 { 1.1 * lim } else { 1.0 };
    let mut c = Chart::new(
        "Unbalance response: polar plot",
        "Re r, 0-peak [m]",
        "Im r, 0-peak [m]",
    )
    .with_size(700, 700)
    .with_x_range(-lim, lim)
    .with_y_range(-lim, lim);
    for (i, p) in r.probes.iter().enumerate() {
        c.push(Series::new(
            probe_label(p.node, p.angle_deg),
            p.re_m.iter().copied().zip(p.im_m.iter().copied()).collect(),
            Style::line(palette(i)),
        ));
    }
    c.to_svg()
}

/// Deflected shape: Re x, Re y (at t = 0) and the orbit's major semi-axis along the shaft.
pub fn deflected_shape_svg(r: &UnbalanceResult) -> Option<String> {
    let s = r.deflected_shape.as_ref()?;
    let mut c = Chart::new(
        format!(
            "Deflected shape at {:.1} rpm ({:.3} rad/s)",
            rad_s_to_rpm(s.speed_rad_s),
            s.speed_rad_s
        ),
        "axial position z [m]",
        "displacement, 0-peak [m]",
    );
    let pts = |v: &[f64]| s.z_m.iter().copied().zip(v.iter().copied()).collect();
    let major: Vec<f64> = s.orbits.iter().map(|o| o.major_m_0pk).collect();
    let neg: Vec<f64> = major.iter().map(|v| -v).collect();
    c.push(Series::new(
        "x at t = 0",
        pts(&s.x_re_m),
        Style::line(palette(0)),
    ));
    c.push(Series::new(
        "y at t = 0",
        pts(&s.y_re_m),
        Style::line(palette(1)).with_stroke(Stroke::Dashed),
    ));
    c.push(Series::new(
        "orbit major semi-axis",
        pts(&major),
        Style::line("#555555").with_stroke(Stroke::Dotted),
    ));
    c.push(Series::new(
        "−major",
        pts(&neg),
        Style::line("#555555")
            .with_stroke(Stroke::Dotted)
            .in_legend(false),
    ));
    Some(c.to_svg())
}

/// Bode plot of an FRF: |H| (log scale) and phase against excitation frequency.
pub fn frf_svg(h: &FrfResult) -> String {
    let x: Vec<f64> = h.frequencies_rad_s.clone();
    let title = format!(
        "{} {}{} / {}{} at {:.1} rpm",
        h.kind.name(),
        h.output.1.name(),
        h.output.0,
        h.input.1.name(),
        h.input.0,
        rad_s_to_rpm(h.speed_rad_s)
    );
    let pos: Vec<(f64, f64)> = x
        .iter()
        .copied()
        .zip(h.amplitude.iter().copied())
        .filter(|p| p.1 > 0.0)
        .collect();
    let mut amp = Chart::new(
        format!("{title}: amplitude"),
        "frequency [rad/s]",
        format!("|H| [{}]", h.kind.unit()),
    )
    .log_axes(false, !pos.is_empty())
    .with_size(800, 450);
    amp.push(Series::new("|H|", pos, Style::line(palette(0))));
    let mut ph = Chart::new(
        format!("{title}: phase"),
        "frequency [rad/s]",
        "phase [deg]",
    )
    .with_size(800, 450);
    ph.push(Series::new(
        "arg H",
        x.into_iter().zip(unwrap_deg(&h.phase_deg)).collect(),
        Style::line(palette(0)),
    ));
    stack(&amp, &ph)
}
