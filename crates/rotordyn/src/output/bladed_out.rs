//! Tables, CSV and the Campbell SVG of the bladed analyses (lumped model or blade rows on
//! finite-element disks): coupled rotor-blade modes with kind, nodal diameter and frame.

use std::fmt::Write as _;

use crate::analysis::bladed_campbell::{BladedCampbellResult, BladedCriticalSpeed};
use crate::analysis::modal::{Coupling, Frame, ModalResult, Mode};
use crate::analysis::ModeKind;
use crate::output::svg::{palette, Chart, Marker, Series, Stroke, Style};
use crate::output::table;
use crate::units;

const HZ: f64 = 1.0 / (2.0 * std::f64::consts::PI);

/// Kind of a bladed mode with its nodal diameter and coupling, e.g. `coupled 1ND+lat`.
pub fn kind_label(kind: ModeKind, nd: Option<usize>, cw: Option<Coupling>) -> String {
    let k = table::kind_name(kind);
    match (nd, cw) {
        (Some(d), Some(c)) => format!("{k} {d}ND{}", coupling_name(c)),
        (Some(d), None) => format!("{k} {d}ND"),
        _ => k.to_string(),
    }
}

fn coupling_name(c: Coupling) -> &'static str {
    match c {
        Coupling::None => "",
        Coupling::Lateral => "+lat",
        Coupling::Torsion => "+tors",
    }
}

/// Name of a frame: `inertial` or `rotating`.
pub fn frame_name(f: Frame) -> &'static str {
    match f {
        Frame::Inertial => "inertial",
        Frame::Rotating => "rotating",
    }
}

fn method_name(r: &ModalResult) -> String {
    serde_json::to_value(r.method())
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// Table of the bladed modes at one speed.
pub fn modal_table(r: &ModalResult) -> String {
    let rows: Vec<Vec<String>> = r
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| mode_row(i, m))
        .collect();
    let mut s = format!(
        "Bladed system at {:.1} rpm ({:.2} rad/s), method: {}\n",
        units::rad_s_to_rpm(r.speed_rad_s),
        r.speed_rad_s,
        method_name(r)
    );
    for n in r.notes() {
        let _ = writeln!(s, "note: {n}");
    }
    s.push_str(&table::render(
        &[
            "#", "f Hz", "ω rad/s", "ζ", "log dec", "kind", "whirl", "frame", "blade %",
        ],
        &rows,
    ));
    s
}

fn mode_row(i: usize, m: &Mode) -> Vec<String> {
    vec![
        i.to_string(),
        table::fixed(m.damped_frequency_rad_s * HZ, 3),
        table::fixed(m.damped_frequency_rad_s, 2),
        format!("{:.2e}", m.damping_ratio),
        format!("{:.3e}", m.log_dec),
        if m.rigid_body {
            "rigid".to_string()
        } else {
            kind_label(
                m.kind,
                m.nodal_diameter(),
                m.blades.as_ref().and_then(|b| b.couples_with),
            )
        },
        table::whirl_name(m.whirl).to_string(),
        frame_name(m.frame()).to_string(),
        table::fixed(100.0 * m.blade_energy_fraction(), 1),
    ]
}

/// CSV of the bladed modes at one speed.
pub fn modal_csv(r: &ModalResult) -> String {
    let mut s = String::from(
        "mode,frequency_rad_s,frequency_hz,natural_frequency_rad_s,damping_ratio,log_dec,kind,nodal_diameter,couples_with,whirl,frame,blade_energy_fraction,rigid,inertial_frequency_rad_s,rotating_frequency_rad_s\n",
    );
    for (i, m) in r.modes.iter().enumerate() {
        let _ = writeln!(
            s,
            "{i},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            m.damped_frequency_rad_s,
            m.damped_frequency_rad_s * HZ,
            m.natural_frequency_rad_s,
            m.damping_ratio,
            m.log_dec,
            table::kind_name(m.kind),
            m.nodal_diameter()
                .map(|d| d.to_string())
                .unwrap_or_default(),
            m.blades
                .as_ref()
                .and_then(|b| b.couples_with)
                .map(|c| coupling_name(c).trim_start_matches('+').to_string())
                .unwrap_or_default(),
            table::whirl_name(m.whirl),
            frame_name(m.frame()),
            m.blade_energy_fraction(),
            m.rigid_body,
            m.frequency_in(Frame::Inertial)
                .map(|f| f.to_string())
                .unwrap_or_default(),
            m.frequency_in(Frame::Rotating)
                .map(|f| f.to_string())
                .unwrap_or_default()
        );
    }
    s
}

fn track_label(c: &BladedCampbellResult, t: usize) -> String {
    let tr = &c.modes[t];
    kind_label(tr.kind, tr.nodal_diameter, tr.couples_with)
}

/// Table of the bladed Campbell diagram and its critical speeds.
pub fn campbell_table(c: &BladedCampbellResult) -> String {
    let mut s =
        String::from("Bladed Campbell diagram: damped frequencies (Hz), each track in its frame\n");
    for n in &c.notes {
        let _ = writeln!(s, "note: {n}");
    }
    for t in 0..c.modes.len() {
        let _ = writeln!(
            s,
            "  track {t}: {} ({}, {} frame, min MAC {:.3})",
            track_label(c, t),
            table::whirl_name(c.modes[t].whirl),
            frame_name(c.modes[t].frame),
            c.modes[t].min_mac
        );
    }
    let mut header = vec!["rpm".to_string()];
    header.extend((0..c.modes.len()).map(|t| format!("{t}")));
    let rows: Vec<Vec<String>> = c
        .speeds_rad_s
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let mut r = vec![table::fixed(units::rad_s_to_rpm(w), 0)];
            r.extend(
                c.modes
                    .iter()
                    .map(|t| table::fixed(t.damped_frequency_rad_s[i] * HZ, 2)),
            );
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    s.push_str(&table::render(&h, &rows));
    s.push_str(&critical_table(c));
    s
}

/// Whether engine order matches the nodal diameter, as table text.
fn eo_match(cs: &BladedCriticalSpeed) -> &'static str {
    match cs.engine_order_match {
        Some(true) => "yes",
        Some(false) => "no",
        None => "",
    }
}

fn critical_table(c: &BladedCampbellResult) -> String {
    let mut s = String::from(
        "\nCritical speeds (track frequency = order × speed; inertial: rotor coordinates, \
         rotating: blade coordinates; EO match: the engine order drives the nodal diameter)\n",
    );
    if c.critical_speeds.is_empty() {
        s.push_str("  none in the speed range\n");
        return s;
    }
    let rows: Vec<Vec<String>> = c
        .critical_speeds
        .iter()
        .map(|cs| {
            vec![
                order_name(cs.order),
                frame_name(cs.frame).to_string(),
                table::fixed(cs.speed_rpm, 1),
                table::fixed(cs.frequency_rad_s * HZ, 3),
                cs.mode.to_string(),
                kind_label(cs.kind, cs.nodal_diameter, None),
                table::whirl_name(cs.whirl).to_string(),
                format!("{:.3e}", cs.log_dec),
                eo_match(cs).to_string(),
                if cs.converged { "" } else { "not converged" }.to_string(),
            ]
        })
        .collect();
    s.push_str(&table::render(
        &[
            "order", "frame", "rpm", "f Hz", "track", "kind", "whirl", "log dec", "EO match", "",
        ],
        &rows,
    ));
    s
}

fn order_name(k: f64) -> String {
    format!("{}×", crate::output::svg::format_number(k))
}

/// CSV of the bladed critical speeds.
pub fn critical_csv(c: &BladedCampbellResult) -> String {
    let mut s = String::from(
        "order,frame,speed_rad_s,speed_rpm,frequency_rad_s,frequency_hz,track,kind,nodal_diameter,whirl,log_dec,engine_order_match,residual_rad_s,converged\n",
    );
    for cs in &c.critical_speeds {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            cs.order,
            frame_name(cs.frame),
            cs.speed_rad_s,
            cs.speed_rpm,
            cs.frequency_rad_s,
            cs.frequency_rad_s * HZ,
            cs.mode,
            table::kind_name(cs.kind),
            cs.nodal_diameter.map(|d| d.to_string()).unwrap_or_default(),
            table::whirl_name(cs.whirl),
            cs.log_dec,
            cs.engine_order_match
                .map(|b| b.to_string())
                .unwrap_or_default(),
            cs.residual_rad_s,
            cs.converged
        );
    }
    s
}

/// CSV of the bladed Campbell tracks.
pub fn campbell_csv(c: &BladedCampbellResult) -> String {
    let mut s = String::from("speed_rad_s,speed_rpm");
    for t in 0..c.modes.len() {
        let _ = write!(s, ",track{t}_rad_s,track{t}_log_dec");
    }
    s.push('\n');
    for (i, &w) in c.speeds_rad_s.iter().enumerate() {
        let _ = write!(s, "{w},{}", units::rad_s_to_rpm(w));
        for t in &c.modes {
            let _ = write!(s, ",{},{}", t.damped_frequency_rad_s[i], t.log_dec[i]);
        }
        s.push('\n');
    }
    s
}

/// Frequencies (Hz) against speed (rpm), one line per track, with the order lines.
pub fn campbell_svg(c: &BladedCampbellResult, orders: &[f64]) -> String {
    let rpm: Vec<f64> = c
        .speeds_rad_s
        .iter()
        .map(|&w| units::rad_s_to_rpm(w))
        .collect();
    let top = c
        .modes
        .iter()
        .flat_map(|t| t.damped_frequency_rad_s.iter())
        .fold(0.0_f64, |a, &v| a.max(v * HZ));
    let mut chart = Chart::new(
        "Campbell diagram (bladed rotor)",
        "Speed (rpm)",
        "Frequency (Hz)",
    );
    for (t, tr) in c.modes.iter().enumerate() {
        let pts = rpm
            .iter()
            .zip(&tr.damped_frequency_rad_s)
            .map(|(&x, &y)| (x, y * HZ))
            .collect();
        let mut style = Style::line(palette(t));
        if tr.kind == ModeKind::Blade {
            style = style.with_stroke(Stroke::Dashed);
        }
        chart.push(Series::new(
            format!("{t}: {}", track_label(c, t)),
            pts,
            style,
        ));
    }
    let (lo, hi) = (
        rpm.first().copied().unwrap_or(0.0),
        rpm.last().copied().unwrap_or(0.0),
    );
    chart.order_lines((lo, hi), top, orders, Stroke::Dotted);
    // Critical speeds on the order lines: circles where the rotor's (inertial) frequency
    // crosses, triangles where the blades' (rotating-frame) frequency does.
    for (frame, marker, name) in [
        (
            Frame::Inertial,
            Marker::Circle,
            "critical speed (inertial frame)",
        ),
        (
            Frame::Rotating,
            Marker::Triangle,
            "resonance (rotating frame)",
        ),
    ] {
        let pts: Vec<(f64, f64)> = c
            .critical_speeds
            .iter()
            .filter(|cs| cs.frame == frame)
            .map(|cs| (cs.speed_rpm, cs.order * cs.speed_rad_s * HZ))
            .collect();
        if !pts.is_empty() {
            chart.push(Series::new(name, pts, Style::markers("#000000", marker)));
        }
    }
    chart.with_y_range(0.0, top.max(1.0) * 1.1).to_svg()
}

/// Title of a bladed mode-shape plot.
pub fn mode_title(i: usize, m: &Mode, speed_rad_s: f64) -> String {
    format!(
        "Mode {i}: {:.2} Hz ({} frame), {}, {}, at {:.0} rpm",
        m.damped_frequency_rad_s * HZ,
        frame_name(m.frame()),
        kind_label(
            m.kind,
            m.nodal_diameter(),
            m.blades.as_ref().and_then(|b| b.couples_with)
        ),
        table::whirl_name(m.whirl),
        units::rad_s_to_rpm(speed_rad_s)
    )
}
