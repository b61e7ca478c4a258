//! CSV files of analysis results.

use std::path::Path;

use crate::analysis::modal::ModalResult;
use crate::analysis::ucs::UcsResult;
use crate::assembly::{Dof, DofMap};
use crate::error::{Error, Result};
use crate::output::table::{kind_name, whirl_name};

fn writer(_path: &Path) -> Result<csv::Writer<Vec<u8>>> {
    Ok(super::atomic::csv_writer())
}

fn done(w: csv::Writer<Vec<u8>>, path: &Path) -> Result<()> {
    super::atomic::finish_csv(w, path)
}

fn row(w: &mut csv::Writer<Vec<u8>>, path: &Path, cells: &[String]) -> Result<()> {
    w.write_record(cells)
        .map_err(|e| Error::Argument(format!("{}: cannot write: {e}", path.display())))
}

/// Writes `modes.csv` (one row per mode) and `mode_shapes.csv` (one row per node and mode).
pub fn write_modal(dir: &Path, r: &ModalResult, dofs: &DofMap) -> Result<()> {
    let p = dir.join("modes.csv");
    let mut w = writer(&p)?;
    row(
        &mut w,
        &p,
        &[
            "mode",
            "natural_frequency_rad_s",
            "damped_frequency_rad_s",
            "damping_ratio",
            "log_dec",
            "whirl",
            "kind",
            "rigid_body",
        ]
        .map(String::from),
    )?;
    for (i, m) in r.modes.iter().enumerate() {
        row(
            &mut w,
            &p,
            &[
                i.to_string(),
                m.natural_frequency_rad_s.to_string(),
                m.damped_frequency_rad_s.to_string(),
                m.damping_ratio.to_string(),
                m.log_dec.to_string(),
                whirl_name(m.whirl).into(),
                kind_name(m.kind).into(),
                m.rigid_body.to_string(),
            ],
        )?;
    }
    done(w, &p)?;
    let p = dir.join("mode_shapes.csv");
    let mut w = writer(&p)?;
    let mut header = vec!["mode".to_string(), "node".into(), "z_m".into()];
    for d in Dof::ALL {
        header.push(format!("{}_re", d.name()));
        header.push(format!("{}_im", d.name()));
    }
    row(&mut w, &p, &header)?;
    for (i, m) in r.modes.iter().enumerate() {
        for node in 0..dofs.n_nodes() {
            // Support (pedestal) nodes have no position on the shaft: their z is left empty.
            let z = dofs.node_z.get(node).map_or(String::new(), f64::to_string);
            let mut cells = vec![i.to_string(), node.to_string(), z];
            for d in Dof::ALL {
                match dofs.get(node, d) {
                    Some(g) => {
                        cells.push(m.shape[g].re.to_string());
                        cells.push(m.shape[g].im.to_string());
                    }
                    None => {
                        cells.push(String::new());
                        cells.push(String::new());
                    }
                }
            }
            row(&mut w, &p, &cells)?;
        }
    }
    done(w, &p)
}

/// Writes `ucs.csv` (stiffness × critical speeds).
pub fn write_ucs(dir: &Path, u: &UcsResult) -> Result<()> {
    let p = dir.join("ucs.csv");
    let mut w = writer(&p)?;
    let mut header = vec!["stiffness_n_m".to_string()];
    header.extend((0..u.critical_speeds_rad_s.len()).map(|i| format!("critical{i}_rad_s")));
    row(&mut w, &p, &header)?;
    for (i, k) in u.stiffness_n_m.iter().enumerate() {
        let mut cells = vec![k.to_string()];
        cells.extend(u.critical_speeds_rad_s.iter().map(|m| m[i].to_string()));
        row(&mut w, &p, &cells)?;
    }
    done(w, &p)
}
