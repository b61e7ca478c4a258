//! Presentation of the Campbell diagram of any rotor form: the table, the CSV files
//! (`campbell.csv`, `critical_speeds.csv`) and the SVG ([`svg`]); its JSON is the serde form
//! of [`CampbellResult`]. A rotor with blade stages shows its frames, nodal diameters and
//! engine-order matches; a finite-element rotor its whirl and disk critical speeds.

pub mod svg;

use std::fmt::Write as _;
use std::path::Path;

pub use svg::{campbell_svg, SpeedAxis};

use crate::analysis::campbell::{CampbellResult, CriticalSpeed, NotCritical};
use crate::analysis::modal::Frame;
use crate::error::Result;
use crate::output::bladed_out::{frame_name, kind_label};
use crate::output::table::{fixed, kind_name, render, whirl_name};
use crate::units::rad_s_to_rpm;

const HZ: f64 = 1.0 / (2.0 * std::f64::consts::PI);

/// Writes `campbell.csv`, `critical_speeds.csv` and `campbell.svg` (speeds in rpm) into `dir`.
pub fn write_campbell_files(dir: &Path, c: &CampbellResult, orders: &[f64]) -> Result<()> {
    let put = |name: &str, text: String| super::atomic::write(&dir.join(name), text.as_bytes());
    put("campbell.csv", campbell_csv(c))?;
    put("critical_speeds.csv", critical_csv(c))?;
    put("campbell.svg", campbell_svg(c, orders, SpeedAxis::Rpm))
}

/// The Campbell table: tracks and critical speeds (with blades: frequencies at every speed
/// in each track's frame; else each mode at the first and last speed).
pub fn campbell_table(c: &CampbellResult) -> String {
    if c.is_bladed() {
        bladed_table(c)
    } else {
        fe_table(c)
    }
}

fn fe_table(c: &CampbellResult) -> String {
    let (a, b) = (c.speeds_rad_s[0], *c.speeds_rad_s.last().unwrap_or(&0.0));
    let mut s = format!(
        "Campbell diagram, {} speeds from {:.1} to {:.1} rpm\n\n",
        c.speeds_rad_s.len(),
        rad_s_to_rpm(a),
        rad_s_to_rpm(b)
    );
    for n in &c.notes {
        let _ = writeln!(s, "note: {n}");
    }
    let rows: Vec<Vec<String>> = c
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let min_ld = m.log_dec.iter().copied().fold(f64::INFINITY, f64::min);
            let last = m.natural_frequency_rad_s.last().copied();
            vec![
                i.to_string(),
                kind_name(m.kind).into(),
                whirl_name(m.whirl).into(),
                format!("{:.3}", m.natural_frequency_rad_s[0]),
                format!("{:.3}", last.unwrap_or(f64::NAN)),
                fixed(min_ld, 4),
                format!("{:.3}", m.min_mac),
            ]
        })
        .collect();
    let header = [
        "mode",
        "kind",
        "whirl",
        "wn first rad/s",
        "wn last rad/s",
        "min log dec",
        "min MAC",
    ];
    s.push_str(&render(&header, &rows));
    s.push_str("\nCritical speeds (damped frequency = order × speed)\n\n");
    let row = |k: &CriticalSpeed| {
        vec![
            format!("{}X", k.order),
            format!("{:.1}", k.speed_rpm),
            format!("{:.4}", k.speed_rad_s),
            k.mode.to_string(),
            whirl_name(k.whirl).into(),
            kind_name(k.kind).into(),
            fixed(k.log_dec, 4),
        ]
    };
    let header = ["order", "rpm", "rad/s", "mode", "whirl", "kind", "log dec"];
    let (listed, marked): (Vec<&CriticalSpeed>, Vec<&CriticalSpeed>) = c
        .critical_speeds
        .iter()
        .partition(|k| k.not_critical.is_none());
    let rows: Vec<Vec<String>> = listed.iter().map(|k| row(k)).collect();
    s.push_str(&render(&header, &rows));
    if !marked.is_empty() {
        s.push_str(
            "\nCrossings that are not critical speeds (API 684: heavily damped, amplification factor below 2.5; or a mode unbalance does not excite)\n\n",
        );
        let rows: Vec<Vec<String>> = marked
            .iter()
            .map(|k| {
                let mut r = row(k);
                r.push(k.not_critical.map_or("", |n| n.text()).to_string());
                r
            })
            .collect();
        let mut h = header.to_vec();
        h.push("why");
        s.push_str(&render(&h, &rows));
    }
    if !c.disk_critical_speeds.is_empty() {
        s.push_str(
            "\nDisk critical speeds (a flexible disk's backward travelling wave at zero frequency in the fixed frame)\n\n",
        );
        let rows: Vec<Vec<String>> = c
            .disk_critical_speeds
            .iter()
            .map(|d| {
                vec![
                    d.disk.clone(),
                    d.nodal_diameters.to_string(),
                    format!("{:.1}", rad_s_to_rpm(d.speed_rad_s)),
                    format!("{:.4}", d.speed_rad_s),
                ]
            })
            .collect();
        s.push_str(&render(&["disk", "ND", "rpm", "rad/s"], &rows));
    }
    s
}

/// Label of track `t`: its kind, with blades its nodal diameter and coupling.
pub(crate) fn track_label(c: &CampbellResult, t: usize) -> String {
    let tr = &c.modes[t];
    match &tr.blades {
        Some(b) => kind_label(tr.kind, b.nodal_diameter, b.couples_with),
        None => kind_name(tr.kind).to_string(),
    }
}

fn bladed_table(c: &CampbellResult) -> String {
    let mut s =
        String::from("Bladed Campbell diagram: damped frequencies (Hz), each track in its frame\n");
    for n in &c.notes {
        let _ = writeln!(s, "note: {n}");
    }
    for (t, tr) in c.modes.iter().enumerate() {
        let frame = tr.blades.as_ref().map_or(Frame::Inertial, |b| b.frame);
        let _ = writeln!(
            s,
            "  track {t}: {} ({}, {} frame, min MAC {:.3})",
            track_label(c, t),
            whirl_name(tr.whirl),
            frame_name(frame),
            tr.min_mac
        );
    }
    let mut header = vec!["rpm".to_string()];
    header.extend((0..c.modes.len()).map(|t| format!("{t}")));
    let rows: Vec<Vec<String>> = c
        .speeds_rad_s
        .iter()
        .enumerate()
        .map(|(i, &w)| {
            let mut r = vec![fixed(rad_s_to_rpm(w), 0)];
            r.extend(
                c.modes
                    .iter()
                    .map(|t| fixed(t.damped_frequency_rad_s[i] * HZ, 2)),
            );
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    s.push_str(&render(&h, &rows));
    s.push_str(&bladed_critical_table(c));
    s
}

/// Whether engine order matches the nodal diameter, as table text.
fn eo_match(cs: &CriticalSpeed) -> &'static str {
    match cs.blades.as_ref().and_then(|b| b.engine_order_match) {
        Some(true) => "yes",
        Some(false) => "no",
        None => "",
    }
}

fn bladed_critical_table(c: &CampbellResult) -> String {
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
            let b = cs.blades.as_ref();
            let f = b.map_or(cs.order * cs.speed_rad_s, |b| b.frequency_rad_s);
            vec![
                order_name(cs.order),
                frame_name(cs.frame()).to_string(),
                fixed(cs.speed_rpm, 1),
                fixed(f * HZ, 3),
                cs.mode.to_string(),
                kind_label(cs.kind, b.and_then(|b| b.nodal_diameter), None),
                whirl_name(cs.whirl).to_string(),
                format!("{:.3e}", cs.log_dec),
                eo_match(cs).to_string(),
                if b.is_none_or(|b| b.converged) {
                    ""
                } else {
                    "not converged"
                }
                .to_string(),
            ]
        })
        .collect();
    s.push_str(&render(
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

/// Name of an API 684 mark in CSV (its JSON name).
fn not_critical_name(n: NotCritical) -> String {
    serde_json::to_value(n)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// CSV text from rows written with the csv crate (the finite-element files' format).
fn csv_text(rows: impl IntoIterator<Item = Vec<String>>) -> String {
    let mut w = super::atomic::csv_writer();
    for r in rows {
        // Writing into memory cannot fail.
        let _ = w.write_record(&r);
    }
    let bytes = w.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

/// `campbell.csv`: per speed, each track's frequencies and log dec (without blades also its
/// natural frequency and whirl).
pub fn campbell_csv(c: &CampbellResult) -> String {
    if !c.is_bladed() {
        let mut header = vec!["speed_rad_s".to_string(), "speed_rpm".into()];
        for i in 0..c.modes.len() {
            header.push(format!("mode{i}_wn_rad_s"));
            header.push(format!("mode{i}_wd_rad_s"));
            header.push(format!("mode{i}_log_dec"));
            header.push(format!("mode{i}_whirl"));
        }
        let rows = c.speeds_rad_s.iter().enumerate().map(|(s, speed)| {
            let mut cells = vec![speed.to_string(), rad_s_to_rpm(*speed).to_string()];
            for m in &c.modes {
                cells.push(m.natural_frequency_rad_s[s].to_string());
                cells.push(m.damped_frequency_rad_s[s].to_string());
                cells.push(m.log_dec[s].to_string());
                cells.push(whirl_name(m.whirl_at[s]).into());
            }
            cells
        });
        return csv_text(std::iter::once(header).chain(rows));
    }
    let mut s = String::from("speed_rad_s,speed_rpm");
    for t in 0..c.modes.len() {
        let _ = write!(s, ",track{t}_rad_s,track{t}_log_dec");
    }
    s.push('\n');
    for (i, &w) in c.speeds_rad_s.iter().enumerate() {
        let _ = write!(s, "{w},{}", rad_s_to_rpm(w));
        for t in &c.modes {
            let _ = write!(s, ",{},{}", t.damped_frequency_rad_s[i], t.log_dec[i]);
        }
        s.push('\n');
    }
    s
}

/// `critical_speeds.csv`: one row per crossing (with blades also frame, frequency, nodal
/// diameter, engine-order match, residual and convergence).
pub fn critical_csv(c: &CampbellResult) -> String {
    if !c.is_bladed() {
        let header = [
            "order",
            "speed_rad_s",
            "speed_rpm",
            "mode",
            "whirl",
            "kind",
            "log_dec",
            "not_critical",
        ]
        .map(String::from)
        .to_vec();
        let rows = c.critical_speeds.iter().map(|k| {
            vec![
                k.order.to_string(),
                k.speed_rad_s.to_string(),
                k.speed_rpm.to_string(),
                k.mode.to_string(),
                whirl_name(k.whirl).into(),
                kind_name(k.kind).into(),
                k.log_dec.to_string(),
                k.not_critical.map_or(String::new(), not_critical_name),
            ]
        });
        return csv_text(std::iter::once(header).chain(rows));
    }
    let mut s = String::from(
        "order,frame,speed_rad_s,speed_rpm,frequency_rad_s,frequency_hz,track,kind,nodal_diameter,whirl,log_dec,engine_order_match,residual_rad_s,converged\n",
    );
    for cs in &c.critical_speeds {
        let Some(b) = &cs.blades else { continue };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            cs.order,
            frame_name(b.frame),
            cs.speed_rad_s,
            cs.speed_rpm,
            b.frequency_rad_s,
            b.frequency_rad_s * HZ,
            cs.mode,
            kind_name(cs.kind),
            b.nodal_diameter.map(|d| d.to_string()).unwrap_or_default(),
            whirl_name(cs.whirl),
            cs.log_dec,
            b.engine_order_match
                .map(|b| b.to_string())
                .unwrap_or_default(),
            b.residual_rad_s,
            b.converged
        );
    }
    s
}
