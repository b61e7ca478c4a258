//! Output of a harmonic-balance branch: the JSON document of `rotordyn hb --json`, a table,
//! the branch and its bifurcations as CSV, and an amplitude–speed SVG per orbit point
//! (stable solid, unstable dashed, bifurcations marked).

use std::path::Path;

use serde::Serialize;

use super::forced::write_csv;
use super::svg::{palette, Chart, Marker, Series, Stroke, Style};
use super::table::render;
use crate::analysis::hb::{BifurcationKind, Branch, HbPoint};
use crate::error::{Error, Result};
use crate::units::rad_s_to_rpm;

/// An orbit in the JSON document.
#[derive(Debug, Clone, Serialize)]
pub struct JsonOrbit {
    /// Node.
    pub node: usize,
    /// Name.
    pub label: String,
    /// Largest distance from the undeflected position over the period, m.
    pub radius_max_m: f64,
    /// (max − min)/2 of x over the period, m.
    pub x_0pk_m: f64,
    /// (max − min)/2 of y, m.
    pub y_0pk_m: f64,
}

/// A point in the JSON document.
#[derive(Debug, Clone, Serialize)]
pub struct JsonPoint {
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Continuation parameter (the speed in a speed continuation).
    pub parameter: f64,
    /// All Floquet multipliers inside the unit circle (`null` without stability).
    pub stable: Option<bool>,
    /// Largest Floquet multiplier modulus (`null` without stability).
    pub max_multiplier_modulus: Option<f64>,
    /// Newton residual ‖R‖∞ over the force scale.
    pub residual: f64,
    /// Orbits.
    pub orbits: Vec<JsonOrbit>,
}

/// A bifurcation in the JSON document.
#[derive(Debug, Clone, Serialize)]
pub struct JsonBifurcation {
    /// `fold`, `branch_point`, `period_doubling` or `neimark_sacker`.
    pub kind: BifurcationKind,
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Continuation parameter.
    pub parameter: f64,
    /// Critical multiplier, real part.
    pub multiplier_re: f64,
    /// Critical multiplier, imaginary part.
    pub multiplier_im: f64,
}

/// The JSON document of `rotordyn hb`.
#[derive(Debug, Clone, Serialize)]
pub struct HbJson {
    /// The branch points.
    pub points: Vec<JsonPoint>,
    /// The bifurcations.
    pub bifurcations: Vec<JsonBifurcation>,
}

/// The JSON document of a branch.
pub fn hb_json(b: &Branch) -> HbJson {
    HbJson {
        points: b
            .points
            .iter()
            .map(|p| JsonPoint {
                speed_rad_s: p.speed_rad_s,
                parameter: p.parameter,
                stable: p.stability.as_ref().map(|s| s.stable),
                max_multiplier_modulus: p.stability.as_ref().map(|s| s.max_multiplier_modulus),
                residual: p.residual,
                orbits: p
                    .orbits
                    .iter()
                    .map(|o| JsonOrbit {
                        node: o.node,
                        label: o.label.clone(),
                        radius_max_m: o.radius_max_m,
                        x_0pk_m: o.x_0pk_m,
                        y_0pk_m: o.y_0pk_m,
                    })
                    .collect(),
            })
            .collect(),
        bifurcations: b
            .bifurcations
            .iter()
            .map(|f| JsonBifurcation {
                kind: f.kind,
                speed_rad_s: f.speed_rad_s,
                parameter: f.parameter,
                multiplier_re: f.multiplier_re,
                multiplier_im: f.multiplier_im,
            })
            .collect(),
    }
}

fn stable_text(p: &HbPoint) -> String {
    match &p.stability {
        Some(s) if s.stable => "yes".into(),
        Some(_) => "NO".into(),
        None => "-".into(),
    }
}

/// The branch as a table: one row per point, then the bifurcations.
pub fn hb_table(b: &Branch) -> String {
    let mut out = format!(
        "Harmonic balance: {} harmonics of Ω/{}, {} samples per period; {} nonlinear DOFs ({} unknowns), stability model {} coordinates; {} points in {:.3} s\n\n",
        b.harmonics,
        b.subharmonic,
        b.samples,
        b.nonlinear_coordinates,
        b.nonlinear_coordinates * (2 * b.harmonics + 1),
        b.stability_coordinates,
        b.points.len(),
        b.elapsed_s
    );
    let mut header: Vec<String> = [
        "rpm",
        "rad/s",
        "stable",
        "max |μ|",
        "residual",
        "truncation",
        "aliasing",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if let Some(p) = b.points.first() {
        for o in &p.orbits {
            header.push(format!("{} r_max m", o.label));
        }
    }
    let rows: Vec<Vec<String>> = b
        .points
        .iter()
        .map(|p| {
            let mut r = vec![
                format!("{:.1}", rad_s_to_rpm(p.speed_rad_s)),
                format!("{:.3}", p.speed_rad_s),
                stable_text(p),
                p.stability
                    .as_ref()
                    .map_or("-".into(), |s| format!("{:.6}", s.max_multiplier_modulus)),
                format!("{:.1e}", p.residual),
                format!("{:.1e}", p.truncation),
                format!("{:.1e}", p.aliasing),
            ];
            r.extend(p.orbits.iter().map(|o| format!("{:.4e}", o.radius_max_m)));
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    out.push_str(&render(&h, &rows));
    if b.bifurcations.is_empty() {
        out.push_str("\nNo bifurcations on the branch.\n");
    } else {
        out.push_str("\nBifurcations\n\n");
        let rows: Vec<Vec<String>> = b
            .bifurcations
            .iter()
            .map(|f| {
                vec![
                    f.kind.name().into(),
                    format!("{:.2}", rad_s_to_rpm(f.speed_rad_s)),
                    format!("{:.4}", f.speed_rad_s),
                    format!("{:.6}", f.multiplier_re),
                    format!("{:.6}", f.multiplier_im),
                    if f.located { "located" } else { "interpolated" }.into(),
                ]
            })
            .collect();
        out.push_str(&render(
            &["kind", "rpm", "rad/s", "μ re", "μ im", "how"],
            &rows,
        ));
    }
    for w in &b.warnings {
        out.push_str(&format!("\nwarning: {w}\n"));
    }
    out
}

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Argument(format!("{}: cannot write: {e}", path.display()))
}

/// Amplitude (largest orbit radius) of orbit `k` against speed.
pub fn branch_svg(b: &Branch, k: usize) -> String {
    let label = b
        .points
        .first()
        .map_or(String::new(), |p| p.orbits[k].label.clone());
    let mut c = Chart::new(
        format!("Harmonic balance: {label}"),
        "rotor speed [rpm]",
        "largest orbit radius [m]",
    )
    .with_size(800, 500);
    let pt = |p: &HbPoint| (rad_s_to_rpm(p.speed_rad_s), p.orbits[k].radius_max_m);
    let stab = |p: &HbPoint| p.stability.as_ref().map(|s| s.stable);
    let mut i = 0;
    let (mut shown_stable, mut shown_unstable) = (false, false);
    while i < b.points.len() {
        let s = stab(&b.points[i]);
        let mut j = i;
        while j + 1 < b.points.len() && stab(&b.points[j + 1]) == s {
            j += 1;
        }
        // Include the next point so that the segments join.
        let end = (j + 1).min(b.points.len() - 1);
        let pts: Vec<(f64, f64)> = b.points[i..=end].iter().map(pt).collect();
        let (name, style, shown) = match s {
            Some(false) => (
                "unstable",
                Style::line(palette(3)).with_stroke(Stroke::Dashed),
                &mut shown_unstable,
            ),
            Some(true) => ("stable", Style::line(palette(0)), &mut shown_stable),
            None => ("branch", Style::line(palette(0)), &mut shown_stable),
        };
        c.push(Series::new(name, pts, style.in_legend(!*shown)));
        *shown = true;
        i = j + 1;
    }
    for (n, (kind, marker)) in [
        (BifurcationKind::Fold, Marker::Circle),
        (BifurcationKind::BranchPoint, Marker::Square),
        (BifurcationKind::PeriodDoubling, Marker::Triangle),
        (BifurcationKind::NeimarkSacker, Marker::Cross),
    ]
    .into_iter()
    .enumerate()
    {
        let pts: Vec<(f64, f64)> = b
            .bifurcations
            .iter()
            .filter(|f| f.kind == kind)
            .filter_map(|f| {
                f.orbits
                    .get(k)
                    .map(|o| (rad_s_to_rpm(f.speed_rad_s), o.radius_max_m))
            })
            .collect();
        if !pts.is_empty() {
            c.push(Series::new(
                kind.name().replace('_', " "),
                pts,
                Style::markers(palette(4 + n), marker),
            ));
        }
    }
    c.to_svg()
}

/// Writes `hb_branch.csv`, `hb_bifurcations.csv` and `hb_<orbit>.svg` into `dir`; returns
/// the file names.
pub fn write_hb(dir: &Path, b: &Branch) -> Result<Vec<String>> {
    let mut names = vec![];
    let mut header: Vec<String> = [
        "point",
        "speed_rad_s",
        "speed_rpm",
        "parameter",
        "stable",
        "max_multiplier_modulus",
        "sorting_margin",
        "residual",
        "truncation",
        "aliasing",
        "iterations",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let tags: Vec<String> = b.points.first().map_or(vec![], |p| {
        p.orbits
            .iter()
            .map(|o| format!("node_{}", o.node))
            .collect()
    });
    for t in &tags {
        for q in ["radius_max_m", "x_0pk_m", "y_0pk_m", "x_mean_m", "y_mean_m"] {
            header.push(format!("{t}_{q}"));
        }
    }
    let rows: Vec<Vec<String>> = b
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let st = p.stability.as_ref();
            let mut r = vec![
                i.to_string(),
                format!("{:.10e}", p.speed_rad_s),
                format!("{:.10e}", rad_s_to_rpm(p.speed_rad_s)),
                format!("{:.10e}", p.parameter),
                st.map_or(String::new(), |s| s.stable.to_string()),
                st.map_or(String::new(), |s| {
                    format!("{:.10e}", s.max_multiplier_modulus)
                }),
                st.map_or(String::new(), |s| format!("{:.4e}", s.sorting_margin)),
                format!("{:.3e}", p.residual),
                format!("{:.3e}", p.truncation),
                format!("{:.3e}", p.aliasing),
                p.iterations.to_string(),
            ];
            for o in &p.orbits {
                for v in [o.radius_max_m, o.x_0pk_m, o.y_0pk_m, o.x_mean_m, o.y_mean_m] {
                    r.push(format!("{v:.10e}"));
                }
            }
            r
        })
        .collect();
    write_csv(&dir.join("hb_branch.csv"), &header, &rows)?;
    names.push("hb_branch.csv".to_string());
    let header: Vec<String> = [
        "kind",
        "speed_rad_s",
        "speed_rpm",
        "parameter",
        "multiplier_re",
        "multiplier_im",
        "located",
        "after_point",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows: Vec<Vec<String>> = b
        .bifurcations
        .iter()
        .map(|f| {
            vec![
                f.kind.name().to_string(),
                format!("{:.10e}", f.speed_rad_s),
                format!("{:.10e}", rad_s_to_rpm(f.speed_rad_s)),
                format!("{:.10e}", f.parameter),
                format!("{:.10e}", f.multiplier_re),
                format!("{:.10e}", f.multiplier_im),
                f.located.to_string(),
                f.after_point.to_string(),
            ]
        })
        .collect();
    write_csv(&dir.join("hb_bifurcations.csv"), &header, &rows)?;
    names.push("hb_bifurcations.csv".to_string());
    for (k, t) in tags.iter().enumerate() {
        let name = format!("hb_{t}.svg");
        let p = dir.join(&name);
        std::fs::write(&p, branch_svg(b, k)).map_err(|e| io_err(&p, e))?;
        names.push(name);
    }
    Ok(names)
}
