//! Rotordynamics plots (Campbell diagram, mode shape, critical speed map) as SVG text.

use faer::c64;

use super::svg::{palette, Chart, Marker, Series, Stroke, Style};
use crate::analysis::campbell::CampbellResult;
use crate::analysis::modal::Whirl;
use crate::analysis::ucs::UcsResult;
use crate::assembly::{Dof, DofMap};
use crate::units::rad_s_to_rpm;

/// Unit of the speed (and frequency) axes of a Campbell diagram.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedAxis {
    /// Revolutions (cycles) per minute.
    Rpm,
    /// Radians per second.
    RadPerSec,
}

impl SpeedAxis {
    /// A value in rad/s converted to this unit.
    pub fn from_rad_s(self, w: f64) -> f64 {
        match self {
            SpeedAxis::Rpm => rad_s_to_rpm(w),
            SpeedAxis::RadPerSec => w,
        }
    }

    /// Short unit name.
    pub fn unit(self) -> &'static str {
        match self {
            SpeedAxis::Rpm => "rpm",
            SpeedAxis::RadPerSec => "rad/s",
        }
    }
}

/// Legend name, colour and line pattern of a whirl direction.
fn whirl_style(w: Whirl) -> (&'static str, Style) {
    match w {
        Whirl::Forward => ("forward", Style::line(palette(0))),
        Whirl::Backward => (
            "backward",
            Style::line(palette(3)).with_stroke(Stroke::Dashed),
        ),
        Whirl::Mixed => (
            "mixed",
            Style::line(palette(2))
                .with_stroke(Stroke::Dotted)
                .with_width(2.0),
        ),
        Whirl::None => ("no whirl", Style::line(palette(4))),
    }
}

/// Campbell diagram: damped frequencies and order lines against speed, critical speeds marked
/// (headroom above the highest frequency keeps the legend off the data).
pub fn campbell_svg(c: &CampbellResult, orders: &[f64], speed_unit: SpeedAxis) -> String {
    let u = |w: f64| speed_unit.from_rad_s(w);
    let xs: Vec<f64> = c.speeds_rad_s.iter().map(|&w| u(w)).collect();
    let (x0, x1) = (
        xs.first().copied().unwrap_or(0.0),
        xs.last().copied().unwrap_or(1.0),
    );
    let fmax = c
        .modes
        .iter()
        .flat_map(|m| m.damped_frequency_rad_s.iter())
        .filter(|v| v.is_finite())
        .fold(0.0f64, |a, &v| a.max(u(v)));
    let unit = speed_unit.unit();
    let mut chart = Chart::new(
        "Campbell diagram",
        format!("rotor speed [{unit}]"),
        format!("damped frequency [{unit}]"),
    )
    .with_y_range(0.0, if fmax > 0.0 { 1.3 * fmax } else { 1.0 });
    if x1 > x0 {
        chart = chart.with_x_range(x0, x1);
    }
    for &k in orders {
        let label = format!("{}X", super::svg::format_number(k));
        let grey = Style::line("#888888").with_width(0.8).in_legend(false);
        chart.push(Series::new(
            label.clone(),
            vec![(x0, k * x0), (x1, k * x1)],
            grey,
        ));
        let y_top = chart.y_range.map_or(1.0, |r| r.1);
        let (xl, yl) = if k * x1 > y_top && k > 0.0 {
            (y_top / k, y_top)
        } else {
            (x1, k * x1)
        };
        chart.label_line((x0, k * x0), (xl, yl), label, "#555555");
    }
    let mut shown = vec![];
    for m in &c.modes {
        let (name, style) = whirl_style(m.whirl);
        let first = !shown.contains(&m.whirl);
        shown.push(m.whirl);
        let pts = xs
            .iter()
            .zip(&m.damped_frequency_rad_s)
            .map(|(&x, &f)| (x, u(f)))
            .collect();
        chart.push(Series::new(name, pts, style.in_legend(first)));
    }
    let crit = c
        .critical_speeds
        .iter()
        .map(|s| (u(s.speed_rad_s), s.order * u(s.speed_rad_s)))
        .collect();
    chart.push(Series::new(
        "critical speed",
        crit,
        Style::markers("#000000", Marker::Circle),
    ));
    // Disk critical speeds: a backward wave at zero frequency, marked on the speed axis.
    let disk: Vec<(f64, f64)> = c
        .disk_critical_speeds
        .iter()
        .map(|d| (u(d.speed_rad_s), 0.0))
        .filter(|p| p.0 >= x0 && p.0 <= x1)
        .collect();
    if !disk.is_empty() {
        chart.push(Series::new(
            "disk critical speed (backward wave at 0)",
            disk,
            Style::markers("#c00000", Marker::Triangle),
        ));
    }
    chart.to_svg()
}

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
    use crate::analysis::campbell::{CriticalSpeed, ModeTrack};
    use crate::analysis::modal::ModeKind;
    use crate::analysis::ucs::BearingCurve;
    use crate::analysis::{campbell, ucs, CampbellOptions, UcsOptions};
    use crate::assembly::RotorSystem;
    use crate::model::examples;
    use crate::output::svg::tests::check_xml;

    fn track(whirl: Whirl, f: Vec<f64>) -> ModeTrack {
        ModeTrack {
            kind: ModeKind::Lateral,
            whirl,
            natural_frequency_rad_s: f.clone(),
            damped_frequency_rad_s: f.clone(),
            log_dec: vec![0.0; f.len()],
            whirl_at: vec![whirl; f.len()],
            min_mac: 1.0,
        }
    }

    fn synthetic_campbell() -> CampbellResult {
        CampbellResult {
            speeds_rad_s: vec![0.0, 100.0, 200.0],
            modes: vec![
                track(Whirl::Backward, vec![80.0, 70.0, 60.0]),
                track(Whirl::Forward, vec![80.0, 90.0, 100.0]),
                track(Whirl::Forward, vec![300.0, 320.0, f64::NAN]),
                track(Whirl::Mixed, vec![250.0, 250.0, 250.0]),
            ],
            disk_critical_speeds: vec![],
            critical_speeds: vec![CriticalSpeed {
                order: 1.0,
                speed_rad_s: 90.0,
                speed_rpm: rad_s_to_rpm(90.0),
                mode: 1,
                whirl: Whirl::Forward,
                kind: ModeKind::Lateral,
                log_dec: 0.0,
            }],
        }
    }

    #[test]
    fn campbell_has_whirl_legend_once_and_order_labels() {
        for unit in [SpeedAxis::Rpm, SpeedAxis::RadPerSec] {
            let svg = campbell_svg(&synthetic_campbell(), &[1.0, 2.0], unit);
            check_xml(&svg).unwrap();
            for text in [
                ">forward</text>",
                ">backward</text>",
                ">mixed</text>",
                ">1X</text>",
                ">2X</text>",
            ] {
                assert_eq!(svg.matches(text).count(), 1, "{text}");
            }
            assert!(svg.contains(&format!("rotor speed [{}]", unit.unit())));
            assert!(!svg.contains("NaN"));
        }
    }

    #[test]
    fn empty_campbell_does_not_panic() {
        let c = CampbellResult {
            speeds_rad_s: vec![],
            modes: vec![],
            critical_speeds: vec![],
            disk_critical_speeds: vec![],
        };
        check_xml(&campbell_svg(&c, &[1.0], SpeedAxis::Rpm)).unwrap();
    }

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
        let speeds = crate::units::linspace(0.0, crate::units::rpm_to_rad_s(4000.0), 21);
        let opts = CampbellOptions {
            n_modes: 6,
            orders: vec![1.0, 2.0],
            refine: false,
        };
        let c = campbell(&sys, &speeds, &opts).unwrap();
        let csvg = campbell_svg(&c, &opts.orders, SpeedAxis::Rpm);
        check_xml(&csvg).unwrap();
        assert!(csvg.contains(">forward</text>") && csvg.contains(">backward</text>"));
        assert!(csvg.contains(">critical speed</text>") && csvg.contains("<circle"));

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
            for (name, svg) in [("campbell", &csvg), ("mode_shape", &msvg), ("ucs", &usvg)] {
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
