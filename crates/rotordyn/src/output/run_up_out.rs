//! Output of the order tracking of a run-up or coast-down: the tracked 1× peaks as a table,
//! the track as CSV and a tracked Bode plot (amplitude 0-peak and phase lag against speed).

use std::path::Path;

use super::forced::{stack, unwrap_deg, write_csv};
use super::svg::{palette, Chart, Series, Stroke, Style};
use super::table::render;
use crate::analysis::signal::OrderTrack;
use crate::analysis::transient::TransientSummary;
use crate::error::Result;
use crate::units::rad_s_to_rpm;

/// Peaks of the tracked 1× response per orbit (empty for constant-speed runs).
pub fn tracked_table(s: &TransientSummary) -> String {
    let mut rows = vec![];
    for c in &s.channels {
        let Some(t) = &c.tracked_1x else { continue };
        for (dir, p) in [("x", &t.x), ("y", &t.y)] {
            rows.push(vec![
                c.label.clone(),
                dir.into(),
                format!("{:.4e}", p.amplitude_m_0pk),
                format!("{:.4e}", p.amplitude_m_pkpk),
                format!("{:.1}", p.speed_rpm),
                format!("{:.1}", p.phase_deg),
            ]);
        }
    }
    if rows.is_empty() {
        return String::new();
    }
    let revs = s
        .channels
        .iter()
        .find_map(|c| c.tracked_1x.map(|t| t.revs_per_window))
        .unwrap_or(1.0);
    let mut out = format!(
        "\nTracked 1× response over the run (fit per {revs} revolution(s)): peak amplitude\n\n"
    );
    out.push_str(&render(
        &[
            "orbit",
            "dir",
            "1× 0-pk m",
            "1× pk-pk m",
            "at rpm",
            "phase deg",
        ],
        &rows,
    ));
    out
}

/// Writes the track of (x, y) as CSV: speed, then the 1× amplitude (0-peak) and phase of each.
pub fn write_order_track_csv(path: &Path, x: &OrderTrack, y: &OrderTrack) -> Result<()> {
    let header: Vec<String> = [
        "speed_rpm",
        "speed_rad_s",
        "x_1x_m_0pk",
        "x_phase_deg",
        "y_1x_m_0pk",
        "y_phase_deg",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<String>> = (0..x.speeds_rad_s.len().min(y.speeds_rad_s.len()))
        .map(|k| {
            let w = x.speeds_rad_s[k];
            vec![
                format!("{}", rad_s_to_rpm(w)),
                format!("{w}"),
                format!("{:e}", x.amplitude_m_0pk[k]),
                format!("{}", x.phase_deg[k]),
                format!("{:e}", y.amplitude_m_0pk[k]),
                format!("{}", y.phase_deg[k]),
            ]
        })
        .collect();
    write_csv(path, &header, &rows)
}

/// Tracked Bode plot of one orbit: 1× amplitude (0-peak) and phase lag −φ against speed.
pub fn tracked_bode_svg(label: &str, x: &OrderTrack, y: &OrderTrack) -> String {
    let mut amp = Chart::new(
        format!("Tracked 1× response at {label}: amplitude"),
        "rotor speed [rpm]",
        "1× amplitude, 0-peak [m]",
    )
    .with_size(800, 450);
    let mut ph = Chart::new(
        format!("Tracked 1× response at {label}: phase lag"),
        "rotor speed [rpm]",
        "phase lag behind the rotor angle [deg]",
    )
    .with_size(800, 450);
    let mut amax = 0.0f64;
    for (i, (dir, t)) in [("x", x), ("y", y)].into_iter().enumerate() {
        let rpm: Vec<f64> = t.speeds_rad_s.iter().map(|&w| rad_s_to_rpm(w)).collect();
        amax = t.amplitude_m_0pk.iter().fold(amax, |a, &v| a.max(v));
        let st = if i == 0 {
            Style::line(palette(i))
        } else {
            Style::line(palette(i)).with_stroke(Stroke::Dashed)
        };
        amp.push(Series::new(
            dir,
            rpm.iter()
                .copied()
                .zip(t.amplitude_m_0pk.iter().copied())
                .collect(),
            st.clone(),
        ));
        let lag: Vec<f64> = t.phase_deg.iter().map(|p| -p).collect();
        ph.push(Series::new(
            dir,
            rpm.iter().copied().zip(unwrap_deg(&lag)).collect(),
            st,
        ));
    }
    if amax > 0.0 {
        amp = amp.with_y_range(0.0, 1.3 * amax);
    }
    stack(&amp, &ph)
}
