//! Files of a speed sweep: one JSON file per finished point (written at once, so a killed
//! run keeps what it finished and `--resume` continues), and the merged outputs: per-speed
//! table, CSV, bifurcation diagram (Poincaré samples against speed) as CSV and SVG.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::analysis::sweep::{Direction, ResponseClass, SweepPoint};
use crate::error::{Error, Result};
use crate::output::svg::{palette, Chart, Marker, Series, Style};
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
}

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

/// Writes the merged files of `points` into `out`: sweep.csv, bifurcation.csv and one
/// bifurcation SVG per recorded node (temporary names, renamed when complete).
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
    let n = points.first().map_or(0, |p| p.orbits.len());
    for c in 0..n {
        let node = points[0].orbits[c].node;
        put(
            &format!("bifurcation_node{node}.svg"),
            &bifurcation_svg(points, c),
        )?;
    }
    Ok(())
}
