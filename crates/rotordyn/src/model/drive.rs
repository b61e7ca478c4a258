//! Torsional drives (`[[drive]]`): the motor coupling that imposes the rotor speed (model
//! layer). The element's matrices are in `elements::drive`.

use serde::Deserialize;

use super::checks::{non_negative, positive};
use crate::error::{Error, Result};

pub use crate::elements::drive::Drive;

/// A `[[drive]]` table as written in a native model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveIn {
    node: i64,
    stiffness: f64,
    #[serde(default)]
    damping: f64,
    tag: Option<String>,
}

/// Location of drive `i` in messages.
fn location(origin: &str, i: usize, tag: &str) -> String {
    format!("{origin}: drive {i} '{tag}'")
}

/// Converts the `[[drive]]` tables of a file (values checked; nodes in [`check`]).
pub(super) fn parse(list: &[DriveIn], origin: &str) -> Result<Vec<Drive>> {
    let mut out = Vec::with_capacity(list.len());
    for (i, d) in list.iter().enumerate() {
        let tag = d.tag.clone().unwrap_or_else(|| format!("drive {i}"));
        let loc = location(origin, i, &tag);
        let node = usize::try_from(d.node)
            .map_err(|_| Error::invalid(&loc, "node", d.node, "must be a node number ≥ 0"))?;
        let drive = Drive {
            node,
            stiffness: d.stiffness,
            damping: d.damping,
            tag,
        };
        check_values(&loc, &drive)?;
        out.push(drive);
    }
    Ok(out)
}

fn check_values(loc: &str, d: &Drive) -> Result<()> {
    positive(loc, "stiffness", d.stiffness)?;
    non_negative(loc, "damping", d.damping)
}

/// Checks every drive of `model`: values, a shaft node, torsion DOFs switched on.
pub(super) fn check(model: &super::Model, origin: &str) -> Result<()> {
    let ns = model.n_shaft_nodes();
    for (i, d) in model.drives.iter().enumerate() {
        let loc = location(origin, i, &d.tag);
        check_values(&loc, d)?;
        if ns == 0 {
            return Err(Error::invalid(
                &loc,
                "node",
                d.node,
                "a drive needs a finite-element shaft (the lumped model has its own k_phi, c_t)",
            ));
        }
        if d.node >= ns {
            return Err(Error::invalid(
                &loc,
                "node",
                d.node,
                format!("must be a shaft node (0..{})", ns - 1),
            ));
        }
        if !model.dofs.torsion {
            return Err(Error::invalid(
                &loc,
                "[dofs] torsion",
                false,
                format!(
                    "a drive acts on the torsion DOF rz of node {}; switch torsion on or \
                     remove the drive",
                    d.node
                ),
            ));
        }
    }
    Ok(())
}
