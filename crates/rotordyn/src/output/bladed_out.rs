//! Tables, CSV and the Campbell SVG of the bladed analyses (lumped model or blade rows on
//! finite-element disks): coupled rotor-blade modes with kind, nodal diameter and frame.

use std::fmt::Write as _;

use crate::analysis::modal::{Coupling, Frame, ModalResult, Mode};
use crate::analysis::ModeKind;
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
