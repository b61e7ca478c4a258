//! Output of the level I stability sweep: the text table with q0 and the verdict, CSV and
//! the log decrement against cross-coupling SVG.

use std::fmt::Write as _;

use super::svg::{palette, Chart, Marker, Series, Stroke, Style};
use super::table::{fixed, render};
use crate::analysis::stability::{StabilityResult, MIN_LOG_DEC, MIN_RATIO};
use crate::units::rad_s_to_rpm;

/// Plain-text table of a stability sweep with q0 and the level I verdict.
pub fn stability_table(r: &StabilityResult) -> String {
    let rows: Vec<Vec<String>> = r
        .points
        .iter()
        .map(|p| {
            vec![
                format!("{:.4e}", p.q_n_m),
                fixed(p.log_dec_forward, 4),
                fixed(p.frequency_forward_rad_s, 2),
                p.log_dec_backward.map_or("-".into(), |d| fixed(d, 4)),
                fixed(p.mac, 3),
            ]
        })
        .collect();
    let mut out = format!(
        "Stability at {:.1} rpm, cross-coupling kxy = +q, kyx = −q at node(s) {:?}\n\n",
        rad_s_to_rpm(r.speed_rad_s),
        r.nodes
    );
    out.push_str(&render(
        &["q N/m", "log dec fwd", "fwd rad/s", "log dec bwd", "MAC"],
        &rows,
    ));
    out.push('\n');
    match (r.q0_n_m, r.unstable_at_zero) {
        (_, true) => {
            out.push_str("first forward mode unstable or undamped at the first q of the sweep\n")
        }
        (Some(q0), false) => out.push_str(&format!("q0 (log dec = 0): {q0:.4e} N/m\n")),
        (None, false) => out.push_str("q0: not reached within the sweep\n"),
    }
    if let Some(l) = &r.level_one {
        out.push_str(&format!(
            "q_A = {:.4e} N/m, log dec at q_A = {:.4} (≥ {MIN_LOG_DEC}), q0/q_A = {} (≥ {MIN_RATIO}): level I {}\n",
            l.q_anticipated_n_m,
            l.log_dec_at_q_anticipated,
            l.ratio.map_or("beyond sweep".into(), |x| fixed(x, 2)),
            if l.pass { "pass" } else { "FAIL (level II required)" }
        ));
    }
    out
}

/// One CSV row per cross-coupling value: forward and backward log decrements, MAC.
pub fn stability_csv(r: &StabilityResult) -> String {
    let mut csv =
        String::from("q_n_m,log_dec_forward,frequency_forward_rad_s,log_dec_backward,mac\n");
    for p in &r.points {
        let b = p.log_dec_backward.map_or(String::new(), |d| d.to_string());
        writeln!(
            csv,
            "{},{},{},{},{}",
            p.q_n_m, p.log_dec_forward, p.frequency_forward_rad_s, b, p.mac
        )
        .expect("writing to a String");
    }
    csv
}

/// Log decrement of the first forward (and backward) mode against the cross-coupling, with
/// the level I limit, q0 and q_A.
pub fn stability_svg(r: &StabilityResult) -> String {
    let mut chart = Chart::new(
        format!(
            "Level I stability at {:.0} rpm",
            rad_s_to_rpm(r.speed_rad_s)
        ),
        "cross-coupled stiffness q (N/m)",
        "log decrement",
    );
    let fwd: Vec<(f64, f64)> = r
        .points
        .iter()
        .map(|p| (p.q_n_m, p.log_dec_forward))
        .collect();
    chart.push(Series::new(
        "first forward mode",
        fwd,
        Style::line(palette(0)),
    ));
    let bwd: Vec<(f64, f64)> = r
        .points
        .iter()
        .filter_map(|p| Some((p.q_n_m, p.log_dec_backward?)))
        .collect();
    if !bwd.is_empty() {
        chart.push(Series::new(
            "first backward mode",
            bwd,
            Style::line(palette(1)),
        ));
    }
    let q_last = r.points.last().map_or(1.0, |p| p.q_n_m);
    chart.push(Series::new(
        "level I minimum log dec 0.1",
        vec![(0.0, 0.1), (q_last, 0.1)],
        Style::line("#888888").with_stroke(Stroke::Dashed),
    ));
    chart.push(Series::new(
        "zero",
        vec![(0.0, 0.0), (q_last, 0.0)],
        Style::line("#000000").with_width(0.8).in_legend(false),
    ));
    if let Some(q0) = r.q0_n_m {
        chart.push(Series::new(
            format!("q0 = {q0:.3e} N/m"),
            vec![(q0, 0.0)],
            Style::markers(palette(0), Marker::Square),
        ));
    }
    if let Some(l) = &r.level_one {
        chart.push(Series::new(
            format!("q_A = {:.3e} N/m", l.q_anticipated_n_m),
            vec![(l.q_anticipated_n_m, l.log_dec_at_q_anticipated)],
            Style::markers(palette(3), Marker::Circle),
        ));
    }
    chart.to_svg()
}
