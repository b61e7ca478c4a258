//! Checks of a model's values and references, with errors that name file, element and field.

use super::checks::{finite, non_negative, positive};
use super::{Bearing, BearingKind, Coefficient, Model};
use crate::error::{Error, Result};

fn check_bearing(origin: &str, i: usize, b: &Bearing, model: &Model) -> Result<()> {
    // `i` counts elements of the same kind, so it matches `[[bearing]]`/`[[seal]]`/`[[pedestal]]`.
    let word = match b.kind {
        BearingKind::Bearing => "bearing",
        BearingKind::Seal => "seal",
        BearingKind::Support => "support",
    };
    let loc = format!("{origin}: {word} {i} '{}'", b.tag);
    let ns = model.n_shaft_nodes();
    if b.node >= ns
        && !model
            .point_masses
            .iter()
            .any(|p| p.node == b.node && p.mx > 0.0 && p.my > 0.0)
    {
        return Err(Error::invalid(
            &loc,
            "node",
            b.node,
            format!(
                "must be a shaft node (0..{}) or a support node with a point mass",
                ns - 1
            ),
        ));
    }
    if let Some(l) = b.link {
        if l == b.node {
            return Err(Error::invalid(
                &loc,
                "link",
                l,
                "must differ from the bearing's own node",
            ));
        }
        if l < ns {
            // A bearing between two shaft nodes is allowed (e.g. an intershaft bearing).
        } else if !model
            .point_masses
            .iter()
            .any(|p| p.node == l && p.mx > 0.0 && p.my > 0.0)
        {
            return Err(Error::invalid(
                &loc,
                "link",
                l,
                "a support node needs a point mass with mx > 0 and my > 0",
            ));
        }
    }
    if b.speeds.windows(2).any(|w| w[1] <= w[0]) || b.speeds.iter().any(|s| !s.is_finite()) {
        return Err(Error::invalid(
            &loc,
            "frequency",
            format!("{:?}", b.speeds),
            "speeds must be finite and strictly increasing",
        ));
    }
    let names = [
        ["kxx", "kxy", "kyx", "kyy"],
        ["cxx", "cxy", "cyx", "cyy"],
        ["mxx", "mxy", "myx", "myy"],
    ];
    for (set, names) in [&b.k, &b.c, &b.m].iter().zip(names) {
        for (c, name) in set.iter().zip(names) {
            match c {
                Coefficient::Constant(v) => finite(&loc, name, *v)?,
                Coefficient::Table(v) => {
                    if v.len() != b.speeds.len() {
                        return Err(Error::invalid(
                            &loc,
                            name,
                            format!("{} values", v.len()),
                            format!(
                                "a table needs one value per speed ({} speeds)",
                                b.speeds.len()
                            ),
                        ));
                    }
                    for x in v {
                        finite(&loc, name, *x)?;
                    }
                }
            }
        }
    }
    for (c, name) in b.axial.iter().zip(["kzz", "czz"]) {
        let Some(v) = c.constant() else {
            return Err(Error::invalid(
                &loc,
                name,
                "a table that varies with speed",
                "axial coefficients must be the same at every speed (one value)",
            ));
        };
        finite(&loc, name, v)?;
    }
    Ok(())
}

/// Most shaft elements of a model (30 000 DOFs: banded solves stay fast, dense
/// eigen-solutions of larger blocks would not finish).
pub const MAX_SHAFT_ELEMENTS: usize = 5000;

impl Model {
    /// Checks every value and reference; `origin` names the source in messages.
    pub fn validate(&self, origin: &str) -> Result<()> {
        super::drive::check(self, origin)?;
        if let Some(l) = &self.lumped {
            l.validate(&format!("{origin}: lumped"))?;
            check_single_form(self, origin)?;
            return Ok(());
        }
        if self.shaft.is_empty() {
            // A Jeffcott rotor: node 0 alone, moving in x and y.
            if !self
                .disks
                .iter()
                .map(|d| d.node)
                .chain(self.point_masses.iter().map(|p| p.node))
                .any(|n| n == 0)
            {
                return Err(Error::invalid(
                    origin,
                    "shaft",
                    "[]",
                    "a model needs shaft elements, or a disk or point mass at node 0 (a Jeffcott rotor)",
                ));
            }
            if !self.dofs.lateral {
                return Err(Error::invalid(
                    format!("{origin}: dofs"),
                    "lateral",
                    false,
                    "a Jeffcott rotor (no shaft elements) moves in x and y: keep lateral = true",
                ));
            }
            if !self.blades.is_empty() {
                return Err(Error::invalid(
                    origin,
                    "blades",
                    format!("{} rows", self.blades.len()),
                    "blade rows need a shaft (a Jeffcott rotor has none)",
                ));
            }
        }
        if !(self.dofs.lateral || self.dofs.torsion || self.dofs.axial) {
            return Err(Error::invalid(
                format!("{origin}: dofs"),
                "lateral/torsion/axial",
                "all false",
                "keep at least one group",
            ));
        }
        if self.shaft.len() > MAX_SHAFT_ELEMENTS {
            return Err(Error::invalid(
                origin,
                "shaft",
                format!("{} elements", self.shaft.len()),
                format!("a model may have at most {MAX_SHAFT_ELEMENTS} shaft elements"),
            ));
        }
        let ns = self.n_shaft_nodes();
        if ns - 1 > self.shaft.len() {
            // More nodes than elements: there is a gap. Find it without a table of `ns` entries
            // (a node number can be absurdly large).
            let mut nodes: Vec<usize> = self.shaft.iter().map(|e| e.node).collect();
            nodes.sort_unstable();
            nodes.dedup();
            let gap = nodes
                .iter()
                .enumerate()
                .find(|(i, n)| *i != **n)
                .map_or(nodes.len(), |(i, _)| i);
            return Err(Error::invalid(
                origin,
                "shaft",
                format!("no element starts at node {gap}"),
                "shaft elements must connect nodes 0, 1, 2, … without gaps",
            ));
        }
        let mut covered = vec![None::<f64>; ns.saturating_sub(1)];
        for (i, e) in self.shaft.iter().enumerate() {
            let loc = format!("{origin}: shaft element {i} '{}'", e.tag);
            positive(&loc, "length", e.length)?;
            positive(&loc, "odl", e.od_left)?;
            positive(&loc, "odr", e.od_right)?;
            non_negative(&loc, "idl", e.id_left)?;
            non_negative(&loc, "idr", e.id_right)?;
            if e.id_left >= e.od_left {
                return Err(Error::invalid(
                    &loc,
                    "idl",
                    e.id_left,
                    format!(
                        "inner diameter must be below the outer diameter {}",
                        e.od_left
                    ),
                ));
            }
            if e.id_right >= e.od_right {
                return Err(Error::invalid(
                    &loc,
                    "idr",
                    e.id_right,
                    format!(
                        "inner diameter must be below the outer diameter {}",
                        e.od_right
                    ),
                ));
            }
            let mloc = format!("{loc} material '{}'", e.material.name);
            positive(&mloc, "E", e.material.e)?;
            positive(&mloc, "G", e.material.g)?;
            positive(&mloc, "rho", e.material.rho)?;
            let nu = e.material.poisson();
            if !(-1.0..0.5).contains(&nu) {
                return Err(Error::invalid(
                    &mloc,
                    "G",
                    e.material.g,
                    format!("E/(2G) − 1 = {nu:.4} must be a Poisson's ratio in (−1, 0.5)"),
                ));
            }
            finite(&loc, "alpha", e.alpha)?;
            finite(&loc, "beta", e.beta)?;
            if let Some(k) = e.shear_coefficient {
                positive(&loc, "shear_coefficient", k)?;
            }
            match covered[e.node] {
                Some(l) if (l - e.length).abs() > 1e-9 * l => {
                    return Err(Error::invalid(
                        &loc,
                        "length",
                        e.length,
                        format!(
                            "elements in parallel on node {} must have the same length ({l})",
                            e.node
                        ),
                    ));
                }
                _ => covered[e.node] = Some(e.length),
            }
        }
        if let Some(gap) = covered.iter().position(Option::is_none) {
            return Err(Error::invalid(
                origin,
                "shaft",
                format!("no element starts at node {gap}"),
                "shaft elements must connect nodes 0, 1, 2, … without gaps",
            ));
        }
        let supports = self.support_nodes();
        for (i, d) in self.disks.iter().enumerate() {
            let loc = format!("{origin}: disk {i} '{}'", d.tag);
            if d.node >= ns {
                return Err(Error::invalid(
                    &loc,
                    "n",
                    d.node,
                    format!("must be a shaft node (0..{})", ns - 1),
                ));
            }
            positive(&loc, "m", d.mass)?;
            non_negative(&loc, "Id", d.id)?;
            non_negative(&loc, "Ip", d.ip)?;
        }
        super::flexible_disk::validate_nodes(&self.flexible_disks, ns, origin)?;
        for (i, p) in self.point_masses.iter().enumerate() {
            let loc = format!("{origin}: point mass {i} '{}'", p.tag);
            positive(&loc, "mx", p.mx)?;
            positive(&loc, "my", p.my)?;
            if p.node >= ns
                && !self
                    .bearings
                    .iter()
                    .any(|b| b.node == p.node || b.link == Some(p.node))
            {
                return Err(Error::invalid(
                    &loc,
                    "n",
                    p.node,
                    format!(
                        "must be a shaft node (0..{}) or a support node that a bearing connects",
                        ns - 1
                    ),
                ));
            }
        }
        let mut count = [0usize; 3];
        for b in &self.bearings {
            let k = &mut count[b.kind as usize];
            check_bearing(origin, *k, b, self)?;
            *k += 1;
        }
        for &s in &supports {
            if !self.point_masses.iter().any(|p| p.node == s) {
                return Err(Error::invalid(
                    origin,
                    "support node",
                    s,
                    "a node beyond the shaft needs a point mass",
                ));
            }
        }
        super::blades::check_sets(self, origin)?;
        Ok(())
    }
}

/// A `[lumped]` model is a whole rotor of its own: a file that also has finite-element parts
/// describes two rotors and is refused, naming both tables.
fn check_single_form(model: &Model, origin: &str) -> Result<()> {
    let fe_tables: Vec<&str> = [
        ("[[shaft]]", !model.shaft.is_empty()),
        ("[[disk]]", !model.disks.is_empty()),
        ("[[flexible_disk]]", !model.flexible_disks.is_empty()),
        ("[[point_mass]]", !model.point_masses.is_empty()),
        ("[[bearing]]", !model.bearings.is_empty()),
        ("[[drive]]", !model.drives.is_empty()),
        ("[[blades]]", !model.blades.is_empty()),
    ]
    .into_iter()
    .filter_map(|(name, present)| present.then_some(name))
    .collect();
    if fe_tables.is_empty() {
        return Ok(());
    }
    Err(Error::invalid(
        origin,
        "lumped",
        format!("[lumped] with {}", fe_tables.join(", ")),
        "one rotor per file: either the lumped blade-rotor-bearing model ([lumped], with its \
         blades in [lumped.blades] and nonlinear elements on stations 1-3) or a finite-element \
         rotor ([[shaft]], [[disk]], [[bearing]], [[blades]], ...); remove one of the two",
    ))
}
