//! `rotordyn modal` and `rotordyn campbell` on bladed models (a `[lumped]` model or blade
//! rows on disks): coupled rotor–blade modes by Coleman coordinates or Floquet theory.

use std::fmt::Write as _;

use anyhow::Result;
use rotordyn::analysis::bladed_campbell::{
    bladed_campbell_with, BladedCampbellOptions, BladedCampbellResult, BladedCriticalSpeed,
};
use rotordyn::analysis::bladed_modal::{
    bladed_modal, BladedModalOptions, BladedModalResult, BladedMode, Coupling, Frame,
};
use rotordyn::analysis::ModeKind;
use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::Rotor;
use rotordyn::output::bladed_plots::{bladed_mode_svg, RotorView};
use rotordyn::output::svg::{palette, Chart, Marker, Series, Stroke, Style};
use rotordyn::output::table;
use rotordyn::units;

use crate::io::{out_dir, print_json, progress, write};
use crate::OutputArgs;

/// The bladed system of `rotor` at `speed` (callers check that the rotor is bladed).
fn bladed_at(rotor: &Rotor, speed: f64) -> rotordyn::error::Result<BladedSystem> {
    rotor
        .bladed_at(speed)?
        .ok_or_else(|| rotordyn::error::Error::Argument("the rotor has no blades".into()))
}

const HZ: f64 = 1.0 / (2.0 * std::f64::consts::PI);

/// `rotordyn modal` on a bladed model.
pub fn modal(rotor: &Rotor, speed: &str, modes: usize, out: &OutputArgs) -> Result<()> {
    let w = units::parse_speed(speed)?;
    let sys = bladed_at(rotor, w)?;
    let r = bladed_modal(
        &sys,
        w,
        &BladedModalOptions {
            n_modes: Some(modes),
            ..Default::default()
        },
    )?;
    if out.json {
        print_json(&r)?;
    } else {
        out!("{}", modal_table(&r));
    }
    if let Some(dir) = &out.out {
        out_dir(dir)?;
        write(dir, "modes.csv", &modal_csv(&r))?;
        let view = match rotor.fe() {
            Some(fe) => RotorView::Fe(&fe.dofs),
            None => RotorView::Named,
        };
        for (i, m) in r
            .modes
            .iter()
            .enumerate()
            .filter(|(_, m)| !m.rigid_body)
            .take(12)
        {
            let title = format!(
                "Mode {i}: {:.2} Hz ({} frame), {}, {}, at {:.0} rpm",
                m.damped_frequency_rad_s * HZ,
                frame_name(m.frame),
                kind_label(m.kind, m.nodal_diameter, m.couples_with),
                table::whirl_name(m.whirl),
                units::rad_s_to_rpm(r.speed_rad_s)
            );
            let svg = bladed_mode_svg(&title, &sys, m, view);
            write(dir, &format!("mode_shape_{i}.svg"), &svg)?;
        }
    }
    Ok(())
}

/// `rotordyn campbell` on a bladed model.
pub fn campbell(
    rotor: &Rotor,
    speeds: &str,
    modes: usize,
    orders: &[f64],
    out: &OutputArgs,
) -> Result<()> {
    let speeds = units::parse_speed_range(speeds)?;
    let orders = &crate::parse::orders(orders)?;
    let opts = BladedCampbellOptions {
        n_modes: modes,
        orders: orders.to_vec(),
        ..Default::default()
    };
    let bar = progress(speeds.len() as u64);
    let c = bladed_campbell_with(&|s| bladed_at(rotor, s), &speeds, &opts, &|| bar.inc(1))?;
    bar.finish_and_clear();
    if out.json {
        print_json(&c)?;
    } else {
        out!("{}", campbell_table(&c));
    }
    if let Some(dir) = &out.out {
        out_dir(dir)?;
        write(dir, "campbell.csv", &campbell_csv(&c))?;
        write(dir, "critical_speeds.csv", &critical_csv(&c))?;
        write(dir, "campbell.svg", &campbell_svg(&c, orders))?;
    }
    Ok(())
}

fn kind_label(kind: ModeKind, nd: Option<usize>, cw: Option<Coupling>) -> String {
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

fn frame_name(f: Frame) -> &'static str {
    match f {
        Frame::Inertial => "inertial",
        Frame::Rotating => "rotating",
    }
}

fn method_name(r: &BladedModalResult) -> String {
    serde_json::to_value(r.method)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

fn modal_table(r: &BladedModalResult) -> String {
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
    for n in &r.notes {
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

fn mode_row(i: usize, m: &BladedMode) -> Vec<String> {
    vec![
        i.to_string(),
        table::fixed(m.damped_frequency_rad_s * HZ, 3),
        table::fixed(m.damped_frequency_rad_s, 2),
        format!("{:.2e}", m.damping_ratio),
        format!("{:.3e}", m.log_dec),
        if m.rigid_body {
            "rigid".to_string()
        } else {
            kind_label(m.kind, m.nodal_diameter, m.couples_with)
        },
        table::whirl_name(m.whirl).to_string(),
        frame_name(m.frame).to_string(),
        table::fixed(100.0 * m.blade_energy_fraction, 1),
    ]
}

fn modal_csv(r: &BladedModalResult) -> String {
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
            m.nodal_diameter.map(|d| d.to_string()).unwrap_or_default(),
            m.couples_with
                .map(|c| coupling_name(c).trim_start_matches('+').to_string())
                .unwrap_or_default(),
            table::whirl_name(m.whirl),
            frame_name(m.frame),
            m.blade_energy_fraction,
            m.rigid_body,
            m.inertial_frequency_rad_s
                .map(|f| f.to_string())
                .unwrap_or_default(),
            m.rotating_frequency_rad_s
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

fn campbell_table(c: &BladedCampbellResult) -> String {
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
    format!("{}×", rotordyn::output::svg::format_number(k))
}

fn critical_csv(c: &BladedCampbellResult) -> String {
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

fn campbell_csv(c: &BladedCampbellResult) -> String {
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
fn campbell_svg(c: &BladedCampbellResult, orders: &[f64]) -> String {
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
