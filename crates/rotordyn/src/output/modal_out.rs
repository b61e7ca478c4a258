//! Presentation of a modal result of any rotor form: the table and the files of a run
//! (modes CSV and mode-shape SVGs; bladed modes with their disk and blade-tip views).

use std::path::Path;

use crate::analysis::ModalResult;
use crate::assembly::Rotor;
use crate::error::Result;
use crate::output::bladed_plots::{bladed_mode_svg, RotorView};
use crate::output::{atomic, bladed_out, csv_out, disk_plots, plots, table};
use crate::units;

/// Text table of the modes (the bladed table where the modes carry blade motion).
pub fn modal_table(r: &ModalResult) -> String {
    match r.bladed {
        Some(_) => bladed_out::modal_table(r),
        None => table::modal_table(r),
    }
}

/// Writes `modes.csv` and the mode shapes of the first 12 flexible modes to `dir`.
pub fn write_modal_files(dir: &Path, r: &ModalResult, rotor: &Rotor) -> Result<()> {
    if let Some(sys) = rotor.bladed_at(r.speed_rad_s)? {
        atomic::write(&dir.join("modes.csv"), bladed_out::modal_csv(r).as_bytes())?;
        let view = match rotor.fe() {
            Some(fe) => RotorView::Fe(&fe.dofs),
            None => RotorView::Named,
        };
        for (i, m) in r
            .modes
            .iter()
            .enumerate()
            .filter(|(_, m)| !m.rigid_body)
            .take(12)
        {
            let title = bladed_out::mode_title(i, m, r.speed_rad_s);
            let svg = bladed_mode_svg(&title, &sys, m, view);
            atomic::write(&dir.join(format!("mode_shape_{i}.svg")), svg.as_bytes())?;
        }
        return Ok(());
    }
    let sys = rotor.fe_for("modal")?;
    csv_out::write_modal(dir, r, &sys.dofs)?;
    // Files carry the mode's number in the table (rigid-body modes have no shape file).
    for (i, m) in r
        .modes
        .iter()
        .enumerate()
        .filter(|(_, m)| !m.rigid_body)
        .take(12)
    {
        let title = format!(
            "Mode {i}: {:.2} rad/s, {} {}, at {:.0} rpm",
            m.natural_frequency_rad_s,
            table::whirl_name(m.whirl),
            table::kind_name(m.kind),
            units::rad_s_to_rpm(r.speed_rad_s)
        );
        let svg = plots::mode_shape_svg(&title, &sys.dofs.node_z, &m.shape, &sys.dofs);
        atomic::write(&dir.join(format!("mode_shape_{i}.svg")), svg.as_bytes())?;
        if m.nodal_diameters.is_some() {
            if let Some(svg) = disk_plots::disk_mode_svg(&title, &m.shape, &sys.dofs, rotor.model())
            {
                atomic::write(&dir.join(format!("disk_mode_{i}.svg")), svg.as_bytes())?;
            }
        }
    }
    Ok(())
}
