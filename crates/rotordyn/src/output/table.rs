//! Plain-text tables for people.

use crate::analysis::modal::{ModalResult, ModeKind, Whirl};
use crate::analysis::ucs::UcsResult;
use crate::units::rad_s_to_rpm;

/// Lower-case name of a whirl direction.
pub fn whirl_name(w: Whirl) -> &'static str {
    match w {
        Whirl::Forward => "forward",
        Whirl::Backward => "backward",
        Whirl::Mixed => "mixed",
        Whirl::None => "none",
    }
}

/// Lower-case name of a mode kind.
pub fn kind_name(k: ModeKind) -> &'static str {
    match k {
        ModeKind::Lateral => "lateral",
        ModeKind::Torsional => "torsional",
        ModeKind::Axial => "axial",
        ModeKind::Blade => "blade",
        ModeKind::Disk => "disk",
        ModeKind::Coupled => "coupled",
    }
}

/// Formats `x` with `prec` decimals, without a minus sign on values that round to zero.
pub fn fixed(x: f64, prec: usize) -> String {
    let t = format!("{x:.prec$}");
    if t.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        t.trim_start_matches('-').to_string()
    } else {
        t
    }
}

/// Renders rows with a header, right-aligned columns separated by two spaces.
pub fn render(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut w: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (i, c) in r.iter().enumerate() {
            w[i] = w[i].max(c.chars().count());
        }
    }
    let line = |cells: Vec<String>| -> String {
        cells
            .iter()
            .enumerate()
            .map(|(i, c)| format!("{:>width$}", c, width = w[i]))
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    let mut out = line(header.iter().map(|s| s.to_string()).collect());
    out.push('\n');
    out.push_str(&line(w.iter().map(|n| "-".repeat(*n)).collect()));
    out.push('\n');
    for r in rows {
        out.push_str(&line(r.clone()));
        out.push('\n');
    }
    out
}

/// The modal table: one row per mode.
pub fn modal_table(r: &ModalResult) -> String {
    let mut s = format!(
        "Modes at {:.4} rad/s ({:.1} rpm)\n\n",
        r.speed_rad_s,
        rad_s_to_rpm(r.speed_rad_s)
    );
    // A nodal-diameter column only when the rotor has flexible disks.
    let nd = r.modes.iter().any(|m| m.nodal_diameters.is_some());
    let rows: Vec<Vec<String>> = r
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let mut row = if m.rigid_body {
                vec![
                    i.to_string(),
                    "0".into(),
                    "0".into(),
                    "0".into(),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                    format!("rigid body ({})", kind_name(m.kind)),
                ]
            } else {
                vec![
                    i.to_string(),
                    format!("{:.4}", m.natural_frequency_rad_s),
                    format!(
                        "{:.4}",
                        m.natural_frequency_rad_s / (2.0 * std::f64::consts::PI)
                    ),
                    format!("{:.4}", m.damped_frequency_rad_s),
                    fixed(m.damping_ratio, 5),
                    fixed(m.log_dec, 5),
                    whirl_name(m.whirl).into(),
                    kind_name(m.kind).into(),
                ]
            };
            if nd {
                row.push(m.nodal_diameters.map_or("-".into(), |n| n.to_string()));
            }
            row
        })
        .collect();
    let mut header = vec![
        "mode", "wn rad/s", "wn Hz", "wd rad/s", "zeta", "log dec", "whirl", "kind",
    ];
    if nd {
        header.push("ND");
    }
    s.push_str(&render(&header, &rows));
    if nd {
        s.push_str("\nND: nodal diameters of a flexible-disk mode (whirl: its travelling-wave direction in the fixed frame)\n");
    }
    s
}

/// The undamped critical speed map as a table (rpm).
pub fn ucs_table(u: &UcsResult) -> String {
    let mut header = vec!["k N/m".to_string()];
    header.extend((0..u.critical_speeds_rad_s.len()).map(|i| format!("crit {} rpm", i + 1)));
    let rows: Vec<Vec<String>> = u
        .stiffness_n_m
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let mut r = vec![format!("{k:.4e}")];
            r.extend(
                u.critical_speeds_rad_s
                    .iter()
                    .map(|m| format!("{:.1}", rad_s_to_rpm(m[i]))),
            );
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    format!(
        "Undamped critical speed map ({})\n\n{}",
        match u.map {
            crate::analysis::UcsMap::Synchronous => "forward synchronous",
            crate::analysis::UcsMap::Standstill => "natural frequencies at standstill",
        },
        render(&h, &rows)
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn no_negative_zero() {
        assert_eq!(super::fixed(-1e-17, 5), "0.00000");
        assert_eq!(super::fixed(-0.25, 2), "-0.25");
        assert_eq!(super::fixed(3.14159, 2), "3.14");
    }
}
