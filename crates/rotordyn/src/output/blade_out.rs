//! Output of the rotating-blade analysis: fan table, CSV and fan plot SVG.

use std::fmt::Write as _;

use super::svg::{palette, Chart, Series, Stroke, Style};
use super::table;
use crate::analysis::blade_alone::BladeFanResult;
use crate::elements::blade::Direction;
use crate::units::rad_s_to_rpm;

/// Name of a bending direction.
fn direction_name(d: Direction) -> &'static str {
    match d {
        Direction::InPlane => "in-plane",
        Direction::OutOfPlane => "out-of-plane",
    }
}

/// "in-plane", "out-of-plane" or "staggered 30°" for titles.
fn bending_name(f: &BladeFanResult) -> String {
    match f.stagger {
        Some(b) => format!(
            "staggered {:.1}°, coupled in- and out-of-plane",
            b.to_degrees()
        ),
        None => direction_name(f.direction).to_string(),
    }
}

/// Hz per rad/s.
const HZ: f64 = 1.0 / (2.0 * std::f64::consts::PI);

/// Rotating-frame frequencies (Hz) against speed; negative values are divergent modes.
pub fn fan_table(f: &BladeFanResult) -> String {
    let mut header = vec!["speed rpm".to_string(), "speed rad/s".to_string()];
    header.extend((1..=f.frequencies_rad_s.len()).map(|m| format!("f{m} Hz")));
    let rows: Vec<Vec<String>> = f
        .speeds_rad_s
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let mut r = vec![table::fixed(rad_s_to_rpm(w), 1), table::fixed(w, 2)];
            r.extend(
                f.frequencies_rad_s
                    .iter()
                    .map(|t| table::fixed(t[i] * HZ, 3)),
            );
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    format!(
        "Clamped blade, {} bending, natural frequencies in the rotating frame (negative: divergent)\n{}",
        bending_name(f),
        table::render(&h, &rows)
    )
}

/// One row per speed: every mode's frequency in rad/s and Hz.
pub fn fan_csv(f: &BladeFanResult) -> String {
    let mut s = String::from("speed_rad_s,speed_rpm");
    for m in 1..=f.frequencies_rad_s.len() {
        let _ = write!(s, ",f{m}_rad_s,f{m}_hz");
    }
    s.push('\n');
    for (i, &w) in f.speeds_rad_s.iter().enumerate() {
        let _ = write!(s, "{w},{}", rad_s_to_rpm(w));
        for t in &f.frequencies_rad_s {
            let _ = write!(s, ",{},{}", t[i], t[i] * HZ);
        }
        s.push('\n');
    }
    s
}

/// Fan plot: frequencies (Hz) against speed (rpm) with engine-order lines 1–4.
pub fn fan_svg(f: &BladeFanResult) -> String {
    let rpm: Vec<f64> = f.speeds_rad_s.iter().map(|&w| rad_s_to_rpm(w)).collect();
    let top = f
        .frequencies_rad_s
        .iter()
        .flatten()
        .fold(0.0_f64, |a, &v| a.max(v * HZ));
    let bottom = f
        .frequencies_rad_s
        .iter()
        .flatten()
        .fold(0.0_f64, |a, &v| a.min(v * HZ));
    let mut c = Chart::new(
        format!("Blade fan plot ({} bending)", bending_name(f)),
        "Speed (rpm)",
        "Frequency in the rotating frame (Hz)",
    );
    for (m, t) in f.frequencies_rad_s.iter().enumerate() {
        let pts = rpm.iter().zip(t).map(|(&x, &y)| (x, y * HZ)).collect();
        c.push(Series::new(
            format!("mode {}", m + 1),
            pts,
            Style::line(palette(m)),
        ));
    }
    let (lo, hi) = (
        rpm.first().copied().unwrap_or(0.0),
        rpm.last().copied().unwrap_or(0.0),
    );
    // Engine orders 1–4 (f = kΩ/2π), clipped to the frequency range shown.
    c.order_lines((lo, hi), top, &[1.0, 2.0, 3.0, 4.0], Stroke::Dashed);
    c.with_y_range(bottom * 1.1, top.max(1.0) * 1.1).to_svg()
}
