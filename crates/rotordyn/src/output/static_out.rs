//! Output of the static analysis: deflection and reaction tables, CSV files, deflection and
//! bending-moment SVG.

use super::svg::{palette, Chart, Marker, Series, Stroke, Style};
use super::table::{fixed, render};
use crate::analysis::static_load::{SectionForces, StaticResult};
use crate::model::BearingKind;
use crate::units::rad_s_to_rpm;

/// The files of a static analysis, by name: static.csv, reactions.csv, nonlinear_forces.csv
/// (when nonlinear elements were included), deflection.svg, bending_moment.svg.
pub fn static_files(r: &StaticResult) -> Vec<(&'static str, String)> {
    let mut files = vec![
        ("static.csv", static_csv(r)),
        ("reactions.csv", reactions_csv(r)),
    ];
    if !r.nonlinear_forces.is_empty() {
        files.push(("nonlinear_forces.csv", nonlinear_csv(r)));
    }
    files.push(("deflection.svg", deflection_svg(r)));
    files.push(("bending_moment.svg", moment_svg(r)));
    files
}

/// Name of a bearing kind in tables and CSV.
fn kind_name(k: BearingKind) -> &'static str {
    match k {
        BearingKind::Bearing => "bearing",
        BearingKind::Seal => "seal",
        BearingKind::Support => "support",
    }
}

/// Deflection table, reactions table and the largest bending moment.
pub fn static_table(r: &StaticResult) -> String {
    let mut s = format!(
        "Static analysis: gravity ({}, {}) m/s², bearings at {:.4} rad/s ({:.1} rpm)\n\n",
        r.gravity_m_s2[0],
        r.gravity_m_s2[1],
        r.speed_rad_s,
        rad_s_to_rpm(r.speed_rad_s)
    );
    let rows: Vec<Vec<String>> = r
        .nodes
        .iter()
        .map(|n| {
            vec![
                n.node.to_string(),
                fixed(n.z_m, 4),
                fixed(n.x_m * 1e6, 3),
                fixed(n.y_m * 1e6, 3),
                fixed(n.rx_rad * 1e6, 3),
                fixed(n.ry_rad * 1e6, 3),
            ]
        })
        .collect();
    s.push_str(&render(
        &[
            "node",
            "z [m]",
            "x [µm]",
            "y [µm]",
            "rx [µrad]",
            "ry [µrad]",
        ],
        &rows,
    ));
    if !r.support_nodes.is_empty() {
        let rows: Vec<Vec<String>> = r
            .support_nodes
            .iter()
            .map(|n| {
                vec![
                    n.node.to_string(),
                    fixed(n.x_m * 1e6, 3),
                    fixed(n.y_m * 1e6, 3),
                ]
            })
            .collect();
        s.push('\n');
        s.push_str(&render(&["support node", "x [µm]", "y [µm]"], &rows));
    }
    let rows: Vec<Vec<String>> = r
        .bearing_reactions
        .iter()
        .map(|b| {
            vec![
                b.tag.clone(),
                kind_name(b.kind).to_string(),
                b.node.to_string(),
                b.link.map_or("ground".into(), |l| l.to_string()),
                fixed(b.fx_n, 3),
                fixed(b.fy_n, 3),
            ]
        })
        .collect();
    s.push_str("\nReactions (force on the node)\n");
    s.push_str(&render(
        &["bearing", "kind", "node", "to", "Fx [N]", "Fy [N]"],
        &rows,
    ));
    if !r.nonlinear_forces.is_empty() {
        s.push_str(&nonlinear_table(r));
    }
    s.push_str(&format!(
        "\nTotal weight {:.3} N (Wx {:.3}, Wy {:.3}); applied loads Fx {:.3}, Fy {:.3} N\n",
        r.total_weight_n, r.weight_n[0], r.weight_n[1], r.applied_load_n[0], r.applied_load_n[1]
    ));
    if let Some(m) = &r.max_bending_moment {
        s.push_str(&format!(
            "Maximum bending moment {:.3} N·m at node {} (z = {:.4} m)\n",
            m.moment_nm, m.node, m.z_m
        ));
    }
    s
}

/// A CSV field, quoted when it holds a comma, quote or newline.
fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One row per shaft element end: deflection of its node and the section forces.
pub fn static_csv(r: &StaticResult) -> String {
    let mut s = String::from(
        "element,end,node,z_m,x_m,y_m,rx_rad,ry_rad,shear_x_n,shear_y_n,moment_x_nm,moment_y_nm,moment_nm\n",
    );
    for f in &r.shaft_forces {
        let n = &r.nodes[f.node];
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            f.element,
            f.end,
            f.node,
            f.z_m,
            n.x_m,
            n.y_m,
            n.rx_rad,
            n.ry_rad,
            f.shear_x_n,
            f.shear_y_n,
            f.moment_x_nm,
            f.moment_y_nm,
            f.moment_nm
        ));
    }
    s
}

/// One row per bearing, seal or support: its reaction force on the node.
pub fn reactions_csv(r: &StaticResult) -> String {
    let mut s = String::from("tag,kind,node,link,fx_n,fy_n\n");
    for b in &r.bearing_reactions {
        s.push_str(&format!(
            "{},{},{},{},{},{}\n",
            csv_text(&b.tag),
            kind_name(b.kind),
            b.node,
            b.link.map_or(String::new(), |l| l.to_string()),
            b.fx_n,
            b.fy_n
        ));
    }
    s
}

/// Forces of the nonlinear elements at the equilibrium (ball loads, contact forces).
fn nonlinear_table(r: &StaticResult) -> String {
    let rows: Vec<Vec<String>> = r
        .nonlinear_forces
        .iter()
        .flat_map(|f| {
            f.dofs.iter().zip(&f.force).map(|(d, v)| {
                let unit = if d.ends_with(" rx") || d.ends_with(" ry") || d.ends_with(" rz") {
                    "N·m"
                } else {
                    "N"
                };
                vec![f.element.clone(), d.clone(), fixed(*v, 3), unit.to_string()]
            })
        })
        .collect();
    let mut s = format!(
        "\nNonlinear elements included ({}), force on the rotor",
        r.nonlinear_elements.join(", ")
    );
    if let Some(n) = &r.newton {
        s.push_str(&format!(
            " — Newton: {} load step(s), {} iterations",
            n.load_steps, n.iterations
        ));
    }
    s.push('\n');
    s.push_str(&render(&["element", "dof", "force", "unit"], &rows));
    s
}

/// One row per nonlinear element DOF: its force on the rotor at the equilibrium.
pub fn nonlinear_csv(r: &StaticResult) -> String {
    let mut s = String::from("element,dof,force\n");
    for f in &r.nonlinear_forces {
        for (d, v) in f.dofs.iter().zip(&f.force) {
            s.push_str(&format!("{},{},{}\n", csv_text(&f.element), d, v));
        }
    }
    s
}

/// Static deflection x and y against axial position.
pub fn deflection_svg(r: &StaticResult) -> String {
    let mut chart = Chart::new(
        "Static deflection",
        "axial position z [m]",
        "deflection [µm]",
    );
    let x: Vec<(f64, f64)> = r.nodes.iter().map(|n| (n.z_m, n.x_m * 1e6)).collect();
    let y: Vec<(f64, f64)> = r.nodes.iter().map(|n| (n.z_m, n.y_m * 1e6)).collect();
    chart.push(Series::new(
        "x",
        x,
        Style::line(palette(0)).with_marker(Marker::Circle),
    ));
    chart.push(Series::new(
        "y",
        y,
        Style::line(palette(1)).with_marker(Marker::Square),
    ));
    chart.to_svg()
}

/// Bending moments of both planes and their resultant against axial position.
pub fn moment_svg(r: &StaticResult) -> String {
    let mut chart = Chart::new(
        "Bending moment (M = EI curvature, positive for d²w/dz² > 0)",
        "axial position z [m]",
        "bending moment [N·m]",
    );
    let pts = |f: &dyn Fn(&SectionForces) -> f64| {
        r.shaft_forces
            .iter()
            .map(|s| (s.z_m, f(s)))
            .collect::<Vec<_>>()
    };
    chart.push(Series::new(
        "x–z plane",
        pts(&|s| s.moment_x_nm),
        Style::line(palette(0)),
    ));
    chart.push(Series::new(
        "y–z plane",
        pts(&|s| s.moment_y_nm),
        Style::line(palette(1)),
    ));
    chart.push(Series::new(
        "resultant",
        pts(&|s| s.moment_nm),
        Style::line("#000000").with_stroke(Stroke::Dashed),
    ));
    chart.to_svg()
}
