//! Mode shapes of bladed systems as SVG: the rotor's deflection (along the shaft for a
//! finite-element rotor, at the stations for the lumped model), the blades drawn as radial
//! lines around the disk with their in-plane deflection (the nodal diameter shows as the
//! pattern around the disk), and each blade's tip deflection against its hub angle.
//!
//! Blade deflections come from [`BladedSystem::blade_deflection`] only (not the raw DOF
//! layout); the drawing is a snapshot of the real part of the shape at t = 0.

use faer::c64;

use super::plots::mode_shape_svg;
use super::svg::{escape_xml, palette, Chart, Marker, Series, Stroke, Style};
use crate::analysis::modal::Mode;
use crate::assembly::bladed::BladedSystem;
use crate::assembly::DofMap;

/// How to draw the rotor part of a bladed mode.
#[derive(Debug, Clone, Copy)]
pub enum RotorView<'a> {
    /// A finite-element rotor: its DOF map (the bladed system's rotor coordinates are the
    /// rotor system's DOFs, in order); node positions from the map.
    Fe(&'a DofMap),
    /// Rotor coordinates by name (the lumped model: x1, y1, x2, y2, phi, x3, y3).
    Named,
}

/// The mode `mode` of `sys` as one SVG: rotor panel, disk view, blade tips.
pub fn bladed_mode_svg(title: &str, sys: &BladedSystem, mode: &Mode, rotor: RotorView) -> String {
    let nr = sys.n_rotor();
    let shape = &mode.shape;
    let rotor_svg = match rotor {
        RotorView::Fe(dofs) => {
            mode_shape_svg("rotor", &dofs.node_z, &shape[..nr.min(shape.len())], dofs)
        }
        RotorView::Named => named_rotor_svg("rotor", sys, shape),
    };
    let mut panels = vec![(rotor_svg, 800.0, 500.0)];
    for st in 0..sys.stages.len() {
        panels.push((disk_svg(sys, st, shape), 500.0, 500.0));
        panels.push((tips_svg(sys, st, shape), 600.0, 500.0));
    }
    compose(title, &panels)
}

/// Side-by-side panels (standalone SVG documents) in one document.
fn compose(title: &str, panels: &[(String, f64, f64)]) -> String {
    let w: f64 = panels.iter().map(|p| p.1).sum();
    let h = panels.iter().map(|p| p.2).fold(0.0, f64::max) + 30.0;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\">\n<title>{}</title>\n<text x=\"10\" y=\"20\" font-size=\"15\">{}</text>\n",
        escape_xml(title),
        escape_xml(title)
    );
    let mut x = 0.0;
    for (svg, pw, _) in panels {
        let body = svg.replacen("<svg ", &format!("<svg x=\"{x}\" y=\"30\" "), 1);
        out.push_str(&body);
        out.push('\n');
        x += pw;
    }
    out.push_str("</svg>\n");
    out
}

/// Rotor coordinates by name: x and y at each station (x1/y1, …; `node N x`), torsion
/// angles listed in the legend.
fn named_rotor_svg(title: &str, sys: &BladedSystem, shape: &[c64]) -> String {
    let mut chart = Chart::new(title, "station", "normalised amplitude (real part)");
    let (mut xs, mut ys) = (vec![], vec![]);
    let mut tors = vec![];
    let names = &sys.rotor_names;
    for (i, n) in names.iter().enumerate() {
        let v = shape.get(i).map_or(0.0, |z| z.re);
        let n = n.trim();
        let station = |s: &str| s.parse::<f64>().ok();
        if let Some(k) = n.strip_prefix('x').and_then(station) {
            xs.push((k, v));
        } else if let Some(k) = n.strip_prefix('y').and_then(station) {
            ys.push((k, v));
        } else {
            tors.push((n.to_string(), v));
        }
    }
    xs.sort_by(|a, b| a.0.total_cmp(&b.0));
    ys.sort_by(|a, b| a.0.total_cmp(&b.0));
    let big = xs
        .iter()
        .chain(&ys)
        .map(|p| p.1.abs())
        .chain(tors.iter().map(|t| t.1.abs()))
        .fold(0.0, f64::max);
    let norm = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
        v.iter()
            .map(|&(k, a)| (k, if big > 0.0 { a / big } else { a }))
            .collect()
    };
    chart.push(Series::new(
        "x",
        norm(&xs),
        Style::line(palette(0)).with_marker(Marker::Circle),
    ));
    chart.push(Series::new(
        "y",
        norm(&ys),
        Style::line(palette(1)).with_marker(Marker::Square),
    ));
    for (k, (name, v)) in tors.iter().enumerate() {
        // A torsion angle has no station position: one marker at the disk, named.
        let at = xs.get(xs.len() / 2).map_or(0.0, |p| p.0);
        let v = if big > 0.0 { v / big } else { *v };
        chart.push(Series::new(
            format!("{name} (rad, same scale)"),
            vec![(at, v)],
            Style::markers(palette(4 + k), Marker::Triangle),
        ));
    }
    chart.with_y_range(-1.1, 1.1).to_svg()
}

/// Approximate hub (root) radius of a stage's blades, for drawing: S1/m − L/2.
fn hub_radius(sys: &BladedSystem, stage: usize) -> (f64, f64) {
    let b = &sys.stages[stage].blades[0];
    let len = b.x.last().copied().unwrap_or(1.0).max(1e-9);
    let r = if b.mass > 0.0 {
        b.s1 / b.mass - 0.5 * len
    } else {
        len
    };
    (r.max(0.3 * len), len)
}

/// Disk view: each blade a radial line, deflected tangentially by its in-plane deflection.
fn disk_svg(sys: &BladedSystem, stage: usize, shape: &[c64]) -> String {
    let st = &sys.stages[stage];
    let (r0, len) = hub_radius(sys, stage);
    let defl: Vec<Vec<(f64, c64, c64)>> = (0..st.blades.len())
        .map(|b| sys.blade_deflection(stage, b, shape))
        .collect();
    let big = defl
        .iter()
        .flatten()
        .map(|p| p.1.re.abs())
        .fold(0.0, f64::max);
    // Largest tangential offset drawn as a quarter blade length.
    let scale = if big > 0.0 { 0.25 * len / big } else { 0.0 };
    let mut chart = Chart::new(
        format!("{}: in-plane deflection (scaled)", st.label),
        "x [m]",
        "y [m]",
    )
    .with_size(500, 500);
    let rmax = (r0 + len) * 1.15;
    chart = chart.with_x_range(-rmax, rmax).with_y_range(-rmax, rmax);
    let circle: Vec<(f64, f64)> = (0..=72)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 72.0;
            (r0 * a.cos(), r0 * a.sin())
        })
        .collect();
    chart.push(Series::new(
        "disk",
        circle,
        Style::line("#555555").in_legend(false),
    ));
    for (b, d) in defl.iter().enumerate() {
        let th = st.angles[b];
        let (er, et) = ((th.cos(), th.sin()), (-th.sin(), th.cos()));
        let rest = vec![
            (r0 * er.0, r0 * er.1),
            ((r0 + len) * er.0, (r0 + len) * er.1),
        ];
        chart.push(Series::new(
            "undeformed",
            rest,
            Style::line("#aaaaaa")
                .with_stroke(Stroke::Dotted)
                .in_legend(b == 0),
        ));
        let mut pts = vec![(r0 * er.0, r0 * er.1)];
        for &(x, ip, _) in d {
            let r = r0 + x;
            let u = scale * ip.re;
            pts.push((r * er.0 + u * et.0, r * er.1 + u * et.1));
        }
        chart.push(Series::new(
            "deflected",
            pts,
            Style::line(palette(0)).with_width(2.0).in_legend(b == 0),
        ));
    }
    chart.to_svg()
}

/// Tip deflection of each blade (in-plane and out-of-plane, real part) against its hub angle.
fn tips_svg(sys: &BladedSystem, stage: usize, shape: &[c64]) -> String {
    let st = &sys.stages[stage];
    let mut ip = vec![];
    let mut op = vec![];
    for b in 0..st.blades.len() {
        let d = sys.blade_deflection(stage, b, shape);
        if let Some(&(_, i, o)) = d.last() {
            let deg = st.angles[b].to_degrees();
            ip.push((deg, i.re));
            op.push((deg, o.re));
        }
    }
    let mut chart = Chart::new(
        format!("{}: blade tips", st.label),
        "blade hub angle [deg]",
        "tip deflection (real part, normalised)",
    )
    .with_size(600, 500);
    let big = ip
        .iter()
        .chain(&op)
        .map(|p: &(f64, f64)| p.1.abs())
        .fold(0.0, f64::max);
    if big > 0.0 {
        ip.iter_mut().chain(op.iter_mut()).for_each(|p| p.1 /= big);
    }
    chart.push(Series::new(
        "in-plane",
        ip,
        Style::line(palette(0)).with_marker(Marker::Circle),
    ));
    if op.iter().any(|p| p.1 != 0.0) {
        chart.push(Series::new(
            "out-of-plane",
            op,
            Style::line(palette(1)).with_marker(Marker::Square),
        ));
    }
    chart.to_svg()
}
