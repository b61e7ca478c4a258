//! The Campbell diagram as SVG: frequencies and order lines against speed, critical speeds
//! marked; a finite-element rotor's tracks styled by whirl, a bladed rotor's by track.

use crate::analysis::campbell::{CampbellResult, CriticalSpeed};
use crate::analysis::modal::{Frame, ModeKind, Whirl};
use crate::output::svg::{palette, Chart, Marker, Series, Stroke, Style};
use crate::units::{self, rad_s_to_rpm};

const HZ: f64 = 1.0 / (2.0 * std::f64::consts::PI);

/// The Campbell diagram: a finite-element rotor's in `speed_unit` (frequencies in the same
/// unit), a bladed rotor's in rpm and Hz.
pub fn campbell_svg(c: &CampbellResult, orders: &[f64], speed_unit: SpeedAxis) -> String {
    if c.is_bladed() {
        bladed_svg(c, orders)
    } else {
        fe_svg(c, orders, speed_unit)
    }
}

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

/// Damped frequencies and order lines against speed, by whirl, critical speeds marked
/// (headroom above the highest frequency keeps the legend off the data).
fn fe_svg(c: &CampbellResult, orders: &[f64], speed_unit: SpeedAxis) -> String {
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
        let label = format!("{}X", crate::output::svg::format_number(k));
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
    let at = |s: &CriticalSpeed| (u(s.speed_rad_s), s.order * u(s.speed_rad_s));
    let (listed, marked): (Vec<&CriticalSpeed>, Vec<&CriticalSpeed>) = c
        .critical_speeds
        .iter()
        .partition(|s| s.not_critical.is_none());
    chart.push(Series::new(
        "critical speed",
        listed.iter().map(|s| at(s)).collect(),
        Style::markers("#000000", Marker::Circle),
    ));
    // Crossings API 684 does not count (heavily damped, or not excited by unbalance).
    if !marked.is_empty() {
        chart.push(Series::new(
            "not critical (API 684)",
            marked.iter().map(|s| at(s)).collect(),
            Style::markers("#888888", Marker::Cross),
        ));
    }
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

/// Frequencies (Hz) against speed (rpm), one line per track, with the order lines.
fn bladed_svg(c: &CampbellResult, orders: &[f64]) -> String {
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
            format!("{t}: {}", super::track_label(c, t)),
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
            .filter(|cs| cs.frame() == frame)
            .map(|cs| (cs.speed_rpm, cs.order * cs.speed_rad_s * HZ))
            .collect();
        if !pts.is_empty() {
            chart.push(Series::new(name, pts, Style::markers("#000000", marker)));
        }
    }
    chart.with_y_range(0.0, top.max(1.0) * 1.1).to_svg()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::campbell::{campbell, CampbellOptions, Track};
    use crate::assembly::RotorSystem;
    use crate::model::examples;
    use crate::output::svg::tests::check_xml;

    fn track(whirl: Whirl, f: Vec<f64>) -> Track {
        Track {
            kind: ModeKind::Lateral,
            whirl,
            natural_frequency_rad_s: f.clone(),
            damped_frequency_rad_s: f.clone(),
            log_dec: vec![0.0; f.len()],
            whirl_at: vec![whirl; f.len()],
            min_mac: 1.0,
            blades: None,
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
            methods: None,
            notes: vec![],
            subdivision_speeds_rad_s: vec![],
            disk_critical_speeds: vec![],
            critical_speeds: vec![CriticalSpeed {
                order: 1.0,
                speed_rad_s: 90.0,
                speed_rpm: rad_s_to_rpm(90.0),
                mode: 1,
                whirl: Whirl::Forward,
                kind: ModeKind::Lateral,
                log_dec: 0.0,
                not_critical: None,
                blades: None,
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
            methods: None,
            notes: vec![],
            subdivision_speeds_rad_s: vec![],
            modes: vec![],
            critical_speeds: vec![],
            disk_critical_speeds: vec![],
        };
        check_xml(&campbell_svg(&c, &[1.0], SpeedAxis::Rpm)).unwrap();
    }

    #[test]
    fn friswell_campbell_svg() {
        let sys = RotorSystem::assemble(&examples::friswell_5_9_1(6)).unwrap();
        let opts = CampbellOptions {
            speeds_rad_s: units::linspace(0.0, units::rpm_to_rad_s(4000.0), 21),
            n_modes: 6,
            orders: vec![1.0, 2.0],
            refine: false,
            ..Default::default()
        };
        let c = campbell(&sys, &opts, &|_| {}).unwrap();
        let csvg = campbell_svg(&c, &opts.orders, SpeedAxis::Rpm);
        check_xml(&csvg).unwrap();
        assert!(csvg.contains(">forward</text>") && csvg.contains(">backward</text>"));
        assert!(csvg.contains(">critical speed</text>") && csvg.contains("<circle"));
    }
}
