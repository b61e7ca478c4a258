//! Blade rows: on disk nodes of the finite-element rotor (`[[blades]]`) or on the lumped
//! model's disk (`[lumped.blades]`). Model layer, no solver code.

use serde::{Deserialize, Serialize};

use super::checks::{non_negative, positive};
use crate::elements::blade::{BladeGeometry, Direction};
use crate::error::{Error, Result};

/// A blade row table as written in a native model file (`[[blades]]`, `[lumped.blades]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeSetIn {
    /// Disk node of the finite-element rotor (absent in `[lumped.blades]`).
    pub node: Option<i64>,
    /// Number of identical, evenly spaced blades (ϑ_i = 360°(i − 1)/n).
    pub count: Option<i64>,
    /// Explicit hub angle of each blade, degrees (instead of `count`).
    pub angles: Option<Vec<f64>>,
    /// Blade length l_b, m.
    pub length: f64,
    /// Root radius R_d (the disk radius), m.
    pub root_radius: f64,
    /// Width (tangential, in the plane of rotation) at the root b0, m.
    pub width_root: f64,
    /// Width at the tip b1, m (default: `width_root`).
    pub width_tip: Option<f64>,
    /// Thickness (along the spin axis) at the root h0, m.
    pub thickness_root: f64,
    /// Thickness at the tip h1, m (default: `thickness_root`).
    pub thickness_tip: Option<f64>,
    /// Young's modulus, Pa.
    #[serde(rename = "E")]
    pub e: f64,
    /// Shear modulus, Pa (or give `nu`).
    #[serde(rename = "G")]
    pub g: Option<f64>,
    /// Poisson's ratio (or give `G`).
    pub nu: Option<f64>,
    /// Density, kg/m³.
    pub rho: f64,
    /// Beam elements per blade (default 8).
    pub elements: Option<i64>,
    /// Shear deformation (default true).
    pub shear: Option<bool>,
    /// Rotary inertia (default true).
    pub rotary_inertia: Option<bool>,
    /// Bending direction, `in-plane` (default) or `out-of-plane` (one direction only).
    pub direction: Option<Direction>,
    /// Stagger angle β, degrees: the angle between the chord (width b) and the plane of
    /// rotation. Given (even 0), the blade bends in both directions (instead of `direction`).
    pub stagger: Option<f64>,
    /// Mass-proportional blade damping α (C_b = α M_b + β K_b), 1/s.
    pub alpha: Option<f64>,
    /// Stiffness-proportional blade damping β, s.
    pub beta: Option<f64>,
    /// Per-blade factor on E and G (stiffness mistuning), one per blade.
    pub e_factors: Option<Vec<f64>>,
    /// Per-blade factor on the density (mass mistuning), one per blade.
    pub mass_factors: Option<Vec<f64>>,
    /// Label shown in messages.
    pub tag: Option<String>,
}

/// A validated row of blades (without its position on the rotor).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BladeRow {
    /// Label shown in messages and output.
    pub tag: String,
    /// Hub angle ϑ_i of each blade, rad.
    pub angles: Vec<f64>,
    /// Geometry and material of the nominal blade.
    pub geometry: BladeGeometry,
    /// Bending direction of a one-direction row (`InPlane` for a staggered row).
    pub direction: Direction,
    /// Stagger angle β, rad: the row bends in both directions (`None`: only in `direction`).
    pub stagger: Option<f64>,
    /// Mass-proportional damping α, 1/s.
    pub alpha: f64,
    /// Stiffness-proportional damping β, s.
    pub beta: f64,
    /// Factor on E and G of each blade (1 = tuned).
    pub e_factors: Vec<f64>,
    /// Factor on the density of each blade (1 = tuned).
    pub mass_factors: Vec<f64>,
}

impl BladeRow {
    /// Number of blades.
    pub fn count(&self) -> usize {
        self.angles.len()
    }

    /// Geometry of blade `i` with its mistuning factors applied.
    pub fn blade_geometry(&self, i: usize) -> BladeGeometry {
        let mut g = self.geometry.clone();
        g.e *= self.e_factors[i];
        g.g *= self.e_factors[i];
        g.rho *= self.mass_factors[i];
        g
    }

    /// True when all blades are identical and evenly spaced (Coleman transformation applies).
    pub fn is_cyclic(&self) -> bool {
        let n = self.count() as f64;
        let tuned = self
            .e_factors
            .iter()
            .chain(&self.mass_factors)
            .all(|&f| f == 1.0);
        let even = self.angles.iter().enumerate().all(|(i, &a)| {
            let d = a - self.angles[0] - std::f64::consts::TAU * i as f64 / n;
            d.abs() < 1e-9
        });
        tuned && even
    }

    /// Checks every value (for rows built in Rust); `loc` names the row in messages.
    pub fn validate(&self, loc: &str) -> Result<()> {
        if self.angles.is_empty() || self.angles.len() > 1000 {
            return Err(Error::invalid(
                loc,
                "angles",
                self.angles.len(),
                "a blade row needs 1 to 1000 blades",
            ));
        }
        for a in &self.angles {
            super::checks::finite(loc, "angles", *a)?;
        }
        self.geometry.validate().map_err(|e| relocate(e, loc))?;
        let nu = self.geometry.e / (2.0 * self.geometry.g) - 1.0;
        if !(nu > -1.0 && nu < 0.5) {
            return Err(Error::invalid(
                loc,
                "G",
                self.geometry.g,
                format!("E/(2G) − 1 = {nu:.4} must be a Poisson's ratio in (−1, 0.5)"),
            ));
        }
        if self.geometry.root_radius <= 0.0 {
            return Err(Error::invalid(
                loc,
                "root_radius",
                self.geometry.root_radius,
                "must be a positive finite number (the disk radius)",
            ));
        }
        if let Some(b) = self.stagger {
            if !(b.is_finite() && b.abs() <= std::f64::consts::PI) {
                return Err(Error::invalid(
                    loc,
                    "stagger",
                    b.to_degrees(),
                    "an angle from −180 to 180 degrees",
                ));
            }
            if self.direction != Direction::InPlane {
                return Err(Error::invalid(
                    loc,
                    "direction",
                    "out-of-plane",
                    "a staggered row bends in both directions: give either stagger or direction",
                ));
            }
        }
        non_negative(loc, "alpha", self.alpha)?;
        non_negative(loc, "beta", self.beta)?;
        for (name, f) in [
            ("e_factors", &self.e_factors),
            ("mass_factors", &self.mass_factors),
        ] {
            if f.len() != self.count() {
                return Err(Error::invalid(
                    loc,
                    name,
                    format!("{} values", f.len()),
                    format!("give one factor per blade ({} blades)", self.count()),
                ));
            }
            for &v in f {
                positive(loc, name, v)?;
            }
        }
        Ok(())
    }
}

/// A validated row of blades on one disk node of the finite-element rotor.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BladeSet {
    /// Shaft node carrying the disk the blades are fixed to.
    pub node: usize,
    /// The blades.
    pub row: BladeRow,
}

/// Puts the location `loc` on an error from [`BladeGeometry::validate`] (which says `blade`).
fn relocate(e: Error, loc: &str) -> Error {
    match e {
        Error::Invalid {
            field,
            value,
            allowed,
            ..
        } => Error::Invalid {
            location: loc.to_string(),
            field,
            value,
            allowed,
        },
        other => other,
    }
}

/// Converts one blade row table; `loc` names it in messages (e.g. `rotor.toml: blades 0`).
pub fn parse_row(b: &BladeSetIn, loc: &str, default_tag: &str) -> Result<BladeRow> {
    let angles: Vec<f64> = match (b.count, &b.angles) {
        (Some(n), None) => {
            if !(1..=1000).contains(&n) {
                return Err(Error::invalid(
                    loc,
                    "count",
                    n,
                    "must be a whole number from 1 to 1000",
                ));
            }
            (0..n)
                .map(|i| std::f64::consts::TAU * i as f64 / n as f64)
                .collect()
        }
        (None, Some(a)) => {
            if a.is_empty() || a.len() > 1000 {
                return Err(Error::invalid(
                    loc,
                    "angles",
                    format!("{} values", a.len()),
                    "give 1 to 1000 blade angles in degrees",
                ));
            }
            for &v in a {
                super::checks::finite(loc, "angles", v)?;
            }
            let mut s: Vec<f64> = a.iter().map(|v| v.rem_euclid(360.0)).collect();
            s.sort_by(f64::total_cmp);
            if s.windows(2).any(|w| w[1] - w[0] < 1e-9)
                || (s.len() > 1 && s[0] + 360.0 - s[s.len() - 1] < 1e-9)
            {
                return Err(Error::invalid(
                    loc,
                    "angles",
                    format!("{a:?}"),
                    "two blades cannot sit at the same angle",
                ));
            }
            a.iter().map(|v| v.to_radians()).collect()
        }
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                loc,
                "count, angles",
                "both given",
                "give one of them",
            ))
        }
        (None, None) => {
            return Err(Error::invalid(
                loc,
                "count",
                "missing",
                "give the number of evenly spaced blades (count) or their angles in degrees",
            ))
        }
    };
    let n = angles.len();
    positive(loc, "E", b.e)?;
    positive(loc, "rho", b.rho)?;
    let g = match (b.g, b.nu) {
        (Some(g), None) => {
            positive(loc, "G", g)?;
            g
        }
        (None, Some(nu)) => {
            if !(nu > -1.0 && nu < 0.5) {
                return Err(Error::invalid(
                    loc,
                    "nu",
                    nu,
                    "must be a Poisson's ratio in (−1, 0.5)",
                ));
            }
            b.e / (2.0 * (1.0 + nu))
        }
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                loc,
                "G, nu",
                "both given",
                "give either G or nu",
            ))
        }
        (None, None) => {
            return Err(Error::invalid(
                loc,
                "G",
                "missing",
                "give the shear modulus G or Poisson's ratio nu",
            ))
        }
    };
    if let (Some(_), Some(d)) = (b.stagger, b.direction) {
        return Err(Error::invalid(
            loc,
            "stagger, direction",
            format!("both given (direction = {d:?})"),
            "a staggered row bends in both directions: give either stagger or direction",
        ));
    }
    if let Some(v) = b.stagger {
        if !(v.is_finite() && v.abs() <= 180.0) {
            return Err(Error::invalid(
                loc,
                "stagger",
                v,
                "an angle from −180 to 180 degrees",
            ));
        }
    }
    let elements = b.elements.unwrap_or(8);
    if !(1..=5000).contains(&elements) {
        return Err(Error::invalid(
            loc,
            "elements",
            elements,
            "must be a whole number from 1 to 5000",
        ));
    }
    let factors = |name: &str, f: &Option<Vec<f64>>| -> Result<Vec<f64>> {
        match f {
            None => Ok(vec![1.0; n]),
            Some(v) => {
                if v.len() != n {
                    return Err(Error::invalid(
                        loc,
                        name,
                        format!("{} values", v.len()),
                        format!("give one factor per blade ({n} blades)"),
                    ));
                }
                for &x in v {
                    positive(loc, name, x)?;
                }
                Ok(v.clone())
            }
        }
    };
    let row = BladeRow {
        tag: b.tag.clone().unwrap_or_else(|| default_tag.to_string()),
        angles,
        geometry: BladeGeometry {
            length: b.length,
            root_radius: b.root_radius,
            width_root: b.width_root,
            width_tip: b.width_tip.unwrap_or(b.width_root),
            thickness_root: b.thickness_root,
            thickness_tip: b.thickness_tip.unwrap_or(b.thickness_root),
            e: b.e,
            g,
            rho: b.rho,
            elements: elements as usize,
            shear: b.shear.unwrap_or(true),
            rotary_inertia: b.rotary_inertia.unwrap_or(true),
        },
        direction: b.direction.unwrap_or(Direction::InPlane),
        stagger: b.stagger.map(f64::to_radians),
        alpha: b.alpha.unwrap_or(0.0),
        beta: b.beta.unwrap_or(0.0),
        e_factors: factors("e_factors", &b.e_factors)?,
        mass_factors: factors("mass_factors", &b.mass_factors)?,
    };
    row.validate(loc)?;
    Ok(row)
}

/// Converts the `[[blades]]` tables of `origin`.
pub fn parse_sets(sets: &[BladeSetIn], origin: &str) -> Result<Vec<BladeSet>> {
    sets.iter()
        .enumerate()
        .map(|(i, b)| {
            let loc = format!("{origin}: blades {i}");
            let node = match b.node {
                Some(n) => usize::try_from(n)
                    .map_err(|_| Error::invalid(&loc, "node", n, "must be a node number ≥ 0"))?,
                None => {
                    return Err(Error::invalid(
                        &loc,
                        "node",
                        "missing",
                        "a [[blades]] row needs the shaft node of its disk",
                    ))
                }
            };
            Ok(BladeSet {
                node,
                row: parse_row(b, &loc, &format!("blades {i}"))?,
            })
        })
        .collect()
}

/// Checks the blade rows of `model` against its rotor: each sits on a node carrying a disk.
pub(super) fn check_sets(model: &super::Model, origin: &str) -> Result<()> {
    for (i, s) in model.blades.iter().enumerate() {
        let loc = format!("{origin}: blades {i} '{}'", s.row.tag);
        s.row.validate(&loc)?;
        if !model.disks.iter().any(|d| d.node == s.node) {
            let nodes: Vec<String> = model.disks.iter().map(|d| d.node.to_string()).collect();
            return Err(Error::invalid(
                &loc,
                "node",
                s.node,
                format!(
                    "must be a node that carries a disk (disk nodes: {})",
                    if nodes.is_empty() {
                        "none".to_string()
                    } else {
                        nodes.join(", ")
                    }
                ),
            ));
        }
    }
    Ok(())
}
