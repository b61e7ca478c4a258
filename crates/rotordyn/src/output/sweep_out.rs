//! Files of a speed sweep: one JSON file per finished point (written at once, so a killed
//! run keeps what it finished and `--resume` continues), and the merged outputs: per-speed
//! table, CSV, bifurcation diagram (Poincaré samples against speed) as CSV and SVG.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::analysis::sweep::{Direction, ResponseClass, SweepPoint};
use crate::error::{Error, Result};
use crate::output::svg::{palette, Chart, Marker, Series, Stroke, Style};
use crate::output::table;

/// Folder of the per-point files inside an output directory.
pub const POINTS_DIR: &str = "points";

/// Path of the file of point (`dir`, `position`) in `out`.
pub fn point_path(out: &Path, dir: Direction, position: usize) -> PathBuf {
    out.join(POINTS_DIR)
        .join(format!("{}_{position:05}.json", dir.name()))
}

/// Writes one point (to a temporary name, then renamed: never a half file).
pub fn write_point(out: &Path, p: &SweepPoint) -> Result<()> {
    let path = point_path(out, p.direction, p.position);
    let io = |source| Error::Io {
        path: path.clone(),
        source,
    };
    std::fs::create_dir_all(out.join(POINTS_DIR)).map_err(io)?;
    let text = serde_json::to_string(p)
        .map_err(|e| Error::Numerical(format!("sweep point: cannot serialise: {e}")))?;
    let tmp = path.with_extension("json.part");
    std::fs::write(&tmp, text).map_err(io)?;
    std::fs::rename(&tmp, &path).map_err(io)
}

/// Reads the point (`dir`, `position`) of `out` if it was finished.
pub fn read_point(out: &Path, dir: Direction, position: usize) -> Option<SweepPoint> {
    let text = std::fs::read_to_string(point_path(out, dir, position)).ok()?;
    serde_json::from_str(&text).ok()
}

/// Every finished point in `out`, in (direction, position) order.
pub fn read_points(out: &Path) -> Result<Vec<SweepPoint>> {
    let dir = out.join(POINTS_DIR);
    let entries = std::fs::read_dir(&dir).map_err(|source| Error::Io {
        path: dir.clone(),
        source,
    })?;
    let mut points = vec![];
    for e in entries.flatten() {
        let p = e.path();
        if p.extension().and_then(|x| x.to_str()) != Some("json") {
            continue;
        }
        let text = std::fs::read_to_string(&p).map_err(|source| Error::Io {
            path: p.clone(),
            source,
        })?;
        let point: SweepPoint = serde_json::from_str(&text).map_err(|e| {
            Error::Numerical(format!("{}: not a sweep point file: {e}", p.display()))
        })?;
        points.push(point);
    }
    points.sort_by(|a, b| (a.direction, a.position).cmp(&(b.direction, b.position)));
    Ok(points)
}

/// Name of a class with its period, e.g. `period-2`.
pub fn class_name(p: &SweepPoint) -> String {
    match (p.class, p.period) {
        (ResponseClass::Periodic, Some(n)) => format!("period-{n}"),
        (ResponseClass::Periodic, None) => "periodic".into(),
        (ResponseClass::QuasiPeriodic, _) => "quasi-periodic".into(),
        (ResponseClass::Chaotic, _) => "chaotic".into(),
        (ResponseClass::Unsettled, _) => "unsettled".into(),
    }
}

/// What `sweep --json` prints per point (no Poincaré samples or states).
#[derive(Debug, Clone, Serialize)]
pub struct PointSummary {
    /// Sweep direction.
    pub direction: Direction,
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Rotor speed, rpm.
    pub speed_rpm: f64,
    /// `period-n`, `quasi-periodic` or `chaotic`.
    pub classification: String,
    /// Period, revolutions.
    pub period: Option<usize>,
    /// Largest Lyapunov exponent, 1/s.
    pub lyapunov_per_s: Option<f64>,
    /// Largest distance of each recorded node from its undeflected position, m.
    pub radius_max_m: Vec<f64>,
    /// 0-peak amplitudes at ½×, 1× and 2× the speed per recorded node, from the spectrum
    /// of the sampled window (the waterfall).
    pub orders: Vec<OrderAmplitudes>,
}

/// The amplitudes of one node at a few orders of the speed.
#[derive(Debug, Clone, Serialize)]
pub struct OrderAmplitudes {
    /// Node.
    pub node: usize,
    /// Orders of the speed.
    pub order: Vec<f64>,
    /// 0-peak amplitude of x at each order, m.
    pub x_0pk_m: Vec<f64>,
    /// 0-peak amplitude of y at each order, m.
    pub y_0pk_m: Vec<f64>,
}

/// The orders of the JSON summary.
const SUMMARY_ORDERS: [f64; 3] = [0.5, 1.0, 2.0];

/// The per-point summaries.
pub fn summaries(points: &[SweepPoint]) -> Vec<PointSummary> {
    points
        .iter()
        .map(|p| PointSummary {
            direction: p.direction,
            speed_rad_s: p.speed_rad_s,
            speed_rpm: p.speed_rpm,
            classification: class_name(p),
            period: p.period,
            lyapunov_per_s: p.lyapunov_per_s,
            radius_max_m: p.orbits.iter().map(|o| o.radius_max_m).collect(),
            orders: p
                .orbits
                .iter()
                .map(|o| {
                    let a: Vec<(f64, f64)> = SUMMARY_ORDERS
                        .iter()
                        .map(|&k| o.order_amplitude(k, p.revs).unwrap_or((f64::NAN, f64::NAN)))
                        .collect();
                    OrderAmplitudes {
                        node: o.node,
                        order: SUMMARY_ORDERS.to_vec(),
                        x_0pk_m: a.iter().map(|v| v.0).collect(),
                        y_0pk_m: a.iter().map(|v| v.1).collect(),
                    }
                })
                .collect(),
        })
        .collect()
}

/// Table of the sweep for people.
pub fn sweep_table(points: &[SweepPoint]) -> String {
    let labels: Vec<String> = points
        .first()
        .map(|p| {
            p.orbits
                .iter()
                .map(|o| format!("{} r max µm", o.label))
                .collect()
        })
        .unwrap_or_default();
    let mut header = vec!["dir", "rpm", "class", "λ₁ 1/s"];
    header.extend(labels.iter().map(String::as_str));
    let rows: Vec<Vec<String>> = points
        .iter()
        .map(|p| {
            let mut r = vec![
                p.direction.name().to_string(),
                table::fixed(p.speed_rpm, 1),
                class_name(p),
                p.lyapunov_per_s
                    .map(|l| format!("{l:.3e}"))
                    .unwrap_or_else(|| "-".into()),
            ];
            r.extend(
                p.orbits
                    .iter()
                    .map(|o| table::fixed(o.radius_max_m * 1e6, 3)),
            );
            r
        })
        .collect();
    table::render(&header, &rows)
}

/// `sweep.csv`: one row per point.
pub fn sweep_csv(points: &[SweepPoint]) -> String {
    let mut s = String::from("direction,speed_rad_s,speed_rpm,class,period,lyapunov_per_s");
    if let Some(p) = points.first() {
        for o in &p.orbits {
            let n = o.node;
            let _ = write!(s, ",node{n}_radius_max_m,node{n}_x_0pk_m,node{n}_y_0pk_m");
        }
    }
    s.push('\n');
    for p in points {
        let _ = write!(
            s,
            "{},{},{},{},{},{}",
            p.direction.name(),
            p.speed_rad_s,
            p.speed_rpm,
            class_name(p),
            p.period.map(|n| n.to_string()).unwrap_or_default(),
            p.lyapunov_per_s.map(|l| l.to_string()).unwrap_or_default()
        );
        for o in &p.orbits {
            let _ = write!(s, ",{},{},{}", o.radius_max_m, o.x_0pk_m, o.y_0pk_m);
        }
        s.push('\n');
    }
    s
}

/// `bifurcation.csv`: every Poincaré sample (direction, speed, node, x, y).
pub fn bifurcation_csv(points: &[SweepPoint]) -> String {
    let mut s = String::from("direction,speed_rpm,node,revolution,x_m,y_m\n");
    for p in points {
        for o in &p.orbits {
            for (k, (x, y)) in o.poincare_x_m.iter().zip(&o.poincare_y_m).enumerate() {
                let _ = writeln!(
                    s,
                    "{},{},{},{k},{x},{y}",
                    p.direction.name(),
                    p.speed_rpm,
                    o.node
                );
            }
        }
    }
    s
}

/// Bifurcation diagram of orbit `channel` (index into each point's orbits): the Poincaré
/// samples of x (µm) against speed (rpm), one marker series per direction.
pub fn bifurcation_svg(points: &[SweepPoint], channel: usize) -> String {
    let label = points
        .iter()
        .find_map(|p| p.orbits.get(channel).map(|o| o.label.clone()))
        .unwrap_or_default();
    let mut chart = Chart::new(
        &format!("Bifurcation diagram: {label}, x once per revolution"),
        "Speed (rpm)",
        "x (µm)",
    );
    for (i, dir) in [Direction::Up, Direction::Down].into_iter().enumerate() {
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.direction == dir)
            .filter_map(|p| p.orbits.get(channel).map(|o| (p.speed_rpm, o)))
            .flat_map(|(w, o)| o.poincare_x_m.iter().map(move |x| (w, x * 1e6)))
            .collect();
        if !pts.is_empty() {
            let marker = if dir == Direction::Up {
                Marker::Circle
            } else {
                Marker::Cross
            };
            chart.push(Series::new(
                format!("sweep {}", dir.name()),
                pts,
                Style::markers(palette(i), marker),
            ));
        }
    }
    chart.to_svg()
}

/// `waterfall.csv`: the spectrum of the sampled window of every point, node and direction
/// (x, y), one row per bin: order of the speed, frequency, 0-peak amplitude.
pub fn waterfall_csv(points: &[SweepPoint]) -> String {
    let mut s = String::from(
        "direction,speed_rad_s,speed_rpm,node,dof,order,frequency_hz,amplitude_0pk_m\n",
    );
    for p in points {
        let step = 1.0 / p.revs.max(1) as f64;
        let f1 = p.speed_rad_s / std::f64::consts::TAU;
        for o in &p.orbits {
            for (dof, spec) in [("x", &o.spectrum_x_0pk_m), ("y", &o.spectrum_y_0pk_m)] {
                for (k, a) in spec.iter().enumerate() {
                    let order = k as f64 * step;
                    let _ = writeln!(
                        s,
                        "{},{},{},{},{dof},{order},{},{a}",
                        p.direction.name(),
                        p.speed_rad_s,
                        p.speed_rpm,
                        o.node,
                        order * f1
                    );
                }
            }
        }
    }
    s
}

/// Waterfall of orbit `channel`, DOF x (`y` false) or y: the spectrum of each point's sampled
/// window as a trace at its speed (frequency across, height ∝ 0-peak amplitude), with the
/// ½×, 1× and 2× order lines; the up sweep (the down one when there is no up).
pub fn waterfall_svg(points: &[SweepPoint], channel: usize, y: bool) -> String {
    let dir = if points.iter().any(|p| p.direction == Direction::Up) {
        Direction::Up
    } else {
        Direction::Down
    };
    let pts: Vec<&SweepPoint> = points
        .iter()
        .filter(|p| p.direction == dir && p.orbits.len() > channel)
        .collect();
    let label = pts
        .first()
        .map(|p| p.orbits[channel].label.clone())
        .unwrap_or_default();
    let spec = |p: &SweepPoint| {
        let o = &p.orbits[channel];
        if y {
            o.spectrum_y_0pk_m.clone()
        } else {
            o.spectrum_x_0pk_m.clone()
        }
    };
    let rpm: Vec<f64> = pts.iter().map(|p| p.speed_rpm).collect();
    let (r0, r1) = (
        rpm.iter().copied().fold(f64::INFINITY, f64::min),
        rpm.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let (r0, r1) = if r0.is_finite() { (r0, r1) } else { (0.0, 1.0) };
    let spacing = if rpm.len() > 1 {
        ((r1 - r0) / (rpm.len() - 1) as f64).max(1e-9)
    } else {
        1.0
    };
    let top = pts
        .iter()
        .flat_map(|p| spec(p).into_iter().skip(1))
        .fold(0.0f64, f64::max);
    // The tallest peak spans four trace spacings.
    let scale = if top > 0.0 { 4.0 * spacing / top } else { 0.0 };
    let fmax = 3.0 * r1 / 60.0;
    let mut c = Chart::new(
        format!(
            "Waterfall at {label}, {} (sweep {}, rectangular window over the sampled revolutions, 0-peak; tallest trace = {:.4e} m)",
            if y { "y" } else { "x" },
            dir.name(),
            top
        ),
        "frequency [Hz]",
        "rotor speed [rpm] (trace height ∝ amplitude)",
    )
    .with_x_range(0.0, fmax.max(1e-9))
    .with_y_range(r0 - spacing, r1 + 5.0 * spacing)
    .with_size(800, 600);
    for (i, k) in [0.5, 1.0, 2.0].into_iter().enumerate() {
        c.push(Series::new(
            format!("{k}×"),
            vec![(k * r0 / 60.0, r0), (k * r1 / 60.0, r1)],
            Style::line(palette(i + 1))
                .with_stroke(Stroke::Dashed)
                .with_width(1.0),
        ));
    }
    for (p, &w) in pts.iter().zip(&rpm) {
        let f1 = p.speed_rad_s / std::f64::consts::TAU;
        let step = 1.0 / p.revs.max(1) as f64;
        let trace: Vec<(f64, f64)> = spec(p)
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, a)| (k as f64 * step * f1, w + scale * a))
            .take_while(|(f, _)| *f <= fmax * 1.01)
            .collect();
        c.push(Series::new(
            "",
            trace,
            Style::line(palette(0)).with_width(0.7).in_legend(false),
        ));
    }
    c.to_svg()
}

/// Writes the merged files of `points` into `out`: sweep.csv, bifurcation.csv, waterfall.csv,
/// and per recorded node a bifurcation SVG and x and y waterfall SVGs (temporary names,
/// renamed when complete).
pub fn write_merged(out: &Path, points: &[SweepPoint]) -> Result<()> {
    let put = |name: &str, text: &str| -> Result<()> {
        let path = out.join(name);
        let io = |source| Error::Io {
            path: path.clone(),
            source,
        };
        let tmp = out.join(format!("{name}.part"));
        std::fs::write(&tmp, text).map_err(io)?;
        std::fs::rename(&tmp, &path).map_err(io)
    };
    put("sweep.csv", &sweep_csv(points))?;
    put("bifurcation.csv", &bifurcation_csv(points))?;
    put("waterfall.csv", &waterfall_csv(points))?;
    let n = points.first().map_or(0, |p| p.orbits.len());
    for c in 0..n {
        let node = points[0].orbits[c].node;
        put(
            &format!("bifurcation_node{node}.svg"),
            &bifurcation_svg(points, c),
        )?;
        for (dof, y) in [("x", false), ("y", true)] {
            put(
                &format!("waterfall_node{node}_{dof}.svg"),
                &waterfall_svg(points, c, y),
            )?;
        }
    }
    Ok(())
}
