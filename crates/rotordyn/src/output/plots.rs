//! Rotordynamics plots (Campbell diagram, mode shape, critical speed map) as SVG text.

use faer::c64;

use super::svg::{palette, Chart, Marker, Series, Stroke, Style};
use crate::analysis::ucs::UcsResult;
use crate::assembly::{Dof, DofMap};
use crate::units::rad_s_to_rpm;

/// Forward and backward orbit radii of complex amplitudes (x, y): |x + iy|/2, |x − iy|/2.
fn orbit_radii(x: c64, y: c64) -> (f64, f64) {
    let iy = c64::new(-y.im, y.re);
    ((x + iy).norm() / 2.0, (x - iy).norm() / 2.0)
}

/// Lateral mode shape (Re x, Re y, orbit major semi-axis) or torsion (Re rz) along the shaft.
pub fn mode_shape_svg(title: &str, z: &[f64], shape: &[c64], dofs: &DofMap) -> String {
    let big =
        shape.iter().copied().fold(
            c64::new(0.0, 0.0),
            |a, v| if v.norm() > a.norm() { v } else { a },
        );
    let rot = if big.norm() > 0.0 {
        big.conj() / big.norm()
    } else {
        c64::new(1.0, 0.0)
    };
    let at = |i: Option<usize>| i.and_then(|i| shape.get(i)).map(|&v| v * rot);
    let (mut sx, mut sy, mut major, mut tors) = (vec![], vec![], vec![], vec![]);
    for (i, &zi) in z.iter().enumerate().take(dofs.n_shaft_nodes()) {
        match (at(dofs.get(i, Dof::X)), at(dofs.get(i, Dof::Y))) {
            (Some(x), Some(y)) => {
                sx.push((zi, x.re));
                sy.push((zi, y.re));
                let (f, b) = orbit_radii(x, y);
                major.push((zi, f + b));
            }
            (x, y) => {
                if let Some(x) = x.or(y) {
                    sx.push((zi, x.re));
                }
                if let Some(r) = at(dofs.get(i, Dof::Rz)) {
                    tors.push((zi, r.re));
                }
            }
        }
    }
    let scale = [&sx, &sy, &major, &tors]
        .iter()
        .flat_map(|s| s.iter().map(|p| p.1.abs()))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let norm = |v: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        v.into_iter()
            .map(|(z, a)| (z, if scale > 0.0 { a / scale } else { a }))
            .collect()
    };
    let mut chart = Chart::new(title, "axial position z [m]", "normalised amplitude");
    let parts = [
        (
            "x (real part)",
            sx,
            Style::line(palette(0)).with_marker(Marker::Circle),
        ),
        (
            "y (real part)",
            sy,
            Style::line(palette(1)).with_marker(Marker::Square),
        ),
        (
            "orbit major semi-axis",
            major,
            Style::line("#000000").with_stroke(Stroke::Dashed),
        ),
        (
            "torsion rz (real part)",
            tors,
            Style::line(palette(4)).with_marker(Marker::Triangle),
        ),
    ];
    for (name, pts, style) in parts {
        if !pts.is_empty() {
            chart.push(Series::new(name, norm(pts), style));
        }
    }
    chart.to_svg()
}

/// Undamped critical speed map (log-log) with the bearings' kxx curves overlaid.
pub fn ucs_svg(u: &UcsResult) -> String {
    let mut chart = Chart::new(
        "Undamped critical speed map",
        "bearing stiffness [N/m]",
        "critical speed [rpm]",
    )
    .log_axes(true, true);
    for (m, speeds) in u.critical_speeds_rad_s.iter().enumerate() {
        let pts = u
            .stiffness_n_m
            .iter()
            .zip(speeds)
            .map(|(&k, &w)| (k, rad_s_to_rpm(w)))
            .collect();
        chart.push(Series::new(
            format!("mode {}", m + 1),
            pts,
            Style::line(palette(m)),
        ));
    }
    for (i, b) in u.bearings.iter().enumerate() {
        let pts = b
            .kxx
            .iter()
            .zip(&b.speeds_rad_s)
            .map(|(&k, &w)| (k, rad_s_to_rpm(w)))
            .collect();
        let style = Style::line("#444444")
            .with_stroke(Stroke::Dashed)
            .with_marker(marker_of(i));
        chart.push(Series::new(format!("{} kxx", b.tag), pts, style));
    }
    chart.to_svg()
}

/// A marker telling bearing curves apart (they may coincide).
fn marker_of(i: usize) -> Marker {
    [
        Marker::None,
        Marker::Cross,
        Marker::Square,
        Marker::Triangle,
    ][i % 4]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::ucs::BearingCurve;
    use crate::analysis::{ucs, UcsOptions};
    use crate::assembly::RotorSystem;
    use crate::model::examples;
    use crate::output::svg::tests::check_xml;

    #[test]
    fn orbit_radii_of_circles_and_lines() {
        let (f, b) = orbit_radii(c64::new(1.0, 0.0), c64::new(0.0, -1.0));
        assert!((f - 1.0).abs() < 1e-12 && b.abs() < 1e-12, "forward circle");
        let (f, b) = orbit_radii(c64::new(1.0, 0.0), c64::new(0.0, 0.0));
        assert!(
            (f + b - 1.0).abs() < 1e-12 && (f - b).abs() < 1e-12,
            "line along x"
        );
    }

    #[test]
    fn friswell_plots() {
        let model = examples::friswell_5_9_1(6);
        let sys = RotorSystem::assemble(&model).unwrap();
        let modes = crate::analysis::modal(&sys, &Default::default()).unwrap();
        let first = modes.flexible().next().unwrap();
        let msvg = mode_shape_svg("mode 1", &sys.dofs.node_z, &first.shape, &sys.dofs);
        check_xml(&msvg).unwrap();
        assert!(
            msvg.contains(">x (real part)</text>")
                && msvg.contains(">orbit major semi-axis</text>")
        );
        assert!(!msvg.contains("torsion"));

        let u = ucs(&sys, &UcsOptions::default()).unwrap();
        let usvg = ucs_svg(&u);
        check_xml(&usvg).unwrap();
        assert!(usvg.contains(">mode 1</text>") && usvg.contains(">bearing 1 kxx</text>"));

        if let Ok(dir) = std::env::var("ROTORDYN_SVG_OUT") {
            for (name, svg) in [("mode_shape", &msvg), ("ucs", &usvg)] {
                std::fs::write(std::path::Path::new(&dir).join(format!("{name}.svg")), svg)
                    .unwrap();
            }
        }
    }

    #[test]
    fn synthetic_ucs_and_torsion_shape() {
        let u = UcsResult {
            map: crate::analysis::UcsMap::Synchronous,
            stiffness_n_m: vec![1e6, 1e7, 1e8],
            critical_speeds_rad_s: vec![vec![50.0, 120.0, 150.0], vec![200.0, 400.0, 900.0]],
            bearings: vec![BearingCurve {
                tag: "brg <A>".into(),
                speeds_rad_s: vec![0.0, 500.0, 1000.0],
                kxx: vec![2e7, 2e7, 2e7],
                kyy: vec![2e7, 2e7, 2e7],
            }],
        };
        let svg = ucs_svg(&u);
        check_xml(&svg).unwrap();
        assert!(svg.contains(">mode 2</text>") && svg.contains(">brg &lt;A&gt; kxx</text>"));

        let mut model = examples::friswell_5_9_1(6);
        model.dofs.lateral = false;
        model.dofs.torsion = true;
        let dofs = DofMap::new(&model);
        let shape: Vec<c64> = (0..dofs.len()).map(|i| c64::new(0.0, i as f64)).collect();
        let svg = mode_shape_svg("torsion", &dofs.node_z, &shape, &dofs);
        check_xml(&svg).unwrap();
        assert!(svg.contains(">torsion rz (real part)</text>") && !svg.contains(">x (real part)"));
    }
}
