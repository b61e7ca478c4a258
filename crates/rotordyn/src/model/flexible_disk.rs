//! Flexible (shell) disks on shaft nodes: the `[[flexible_disk]]` tables of the native format
//! (docs/model-format.md) and their checks.
// Negated comparisons are deliberate: `!(x > 0.0)` also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use serde::Deserialize;

use super::checks::positive;
use super::Material;
use crate::elements::flexible_disk::DiskGeometry;
pub use crate::elements::flexible_disk::FlexibleDisk;
use crate::error::{Error, Result};

/// Largest nodal-diameter count accepted.
pub const MAX_NODAL_DIAMETERS: usize = 64;

impl FlexibleDisk {
    /// Checks the geometry, material and harmonics (also for disks built in Rust).
    pub fn check(&self, loc: &str) -> Result<()> {
        let g = &self.geometry;
        let p = &g.profile;
        if p.len() < 2 {
            return Err(invalid(
                loc,
                "profile",
                p.len(),
                "needs at least two [r, h] points",
            ));
        }
        positive(loc, "bore_radius", p[0].0)?;
        for (k, &(r, h)) in p.iter().enumerate() {
            positive(loc, &format!("profile[{k}] thickness"), h)?;
            if k > 0 && !(r > p[k - 1].0 && r.is_finite()) {
                return Err(invalid(
                    loc,
                    &format!("profile[{k}] radius"),
                    r,
                    "radii must increase strictly",
                ));
            }
        }
        positive(loc, "E", g.e)?;
        positive(loc, "rho", g.rho)?;
        if !(g.nu > -1.0 && g.nu < 0.5) {
            return Err(invalid(
                loc,
                "nu",
                g.nu,
                "must be a Poisson's ratio in (−1, 0.5)",
            ));
        }
        if g.elements < p.len() - 1 || g.elements > 200 {
            return Err(invalid(
                loc,
                "elements",
                g.elements,
                &format!(
                    "must be between the number of profile segments ({}) and 200",
                    p.len() - 1
                ),
            ));
        }
        if !(g.shear_coefficient > 0.0 && g.shear_coefficient <= 1.0) {
            return Err(invalid(
                loc,
                "shear_coefficient",
                g.shear_coefficient,
                "must be in (0, 1]",
            ));
        }
        if !(g.rim_pull >= 0.0 && g.rim_pull.is_finite()) {
            return Err(invalid(
                loc,
                "blade_mass × blade_radius",
                g.rim_pull,
                "must be zero or positive",
            ));
        }
        let nd = &self.nodal_diameters;
        if nd.is_empty() {
            return Err(invalid(
                loc,
                "nodal_diameters",
                "[]",
                "keep at least one harmonic",
            ));
        }
        if let Some(&big) = nd.iter().find(|&&n| n > MAX_NODAL_DIAMETERS) {
            return Err(invalid(
                loc,
                "nodal_diameters",
                big,
                &format!("must be at most {MAX_NODAL_DIAMETERS}"),
            ));
        }
        if nd.windows(2).any(|w| w[1] <= w[0]) {
            return Err(invalid(
                loc,
                "nodal_diameters",
                format!("{nd:?}"),
                "must be sorted and distinct",
            ));
        }
        Ok(())
    }
}

/// One `[[flexible_disk]]` table.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FlexibleDiskIn {
    node: usize,
    material: String,
    bore_radius: f64,
    rim_radius: f64,
    thickness: Option<f64>,
    profile: Option<Vec<[f64; 2]>>,
    elements: Option<usize>,
    nodal_diameters: Option<Vec<usize>>,
    shear_coefficient: Option<f64>,
    #[serde(default)]
    blade_mass: f64,
    #[serde(default)]
    blade_radius: f64,
    tag: Option<String>,
}

fn invalid(loc: &str, field: &str, value: impl std::fmt::Display, allowed: &str) -> Error {
    Error::invalid(loc, field, value, allowed.to_string())
}

/// Reads the tables; `material` looks up a material by name.
pub(super) fn parse(
    tables: &[FlexibleDiskIn],
    material: &dyn Fn(&str, &str) -> Result<Material>,
    origin: &str,
) -> Result<Vec<FlexibleDisk>> {
    let mut out = Vec::new();
    for (i, t) in tables.iter().enumerate() {
        let tag = t
            .tag
            .clone()
            .unwrap_or_else(|| format!("flexible disk {i}"));
        let loc = format!("{origin}: flexible disk {i} '{tag}'");
        let mat = material(&loc, &t.material)?;
        positive(&loc, "bore_radius", t.bore_radius)?;
        if !(t.rim_radius > t.bore_radius) || !t.rim_radius.is_finite() {
            return Err(invalid(
                &loc,
                "rim_radius",
                t.rim_radius,
                "must be finite and greater than bore_radius",
            ));
        }
        let profile: Vec<(f64, f64)> = match (&t.thickness, &t.profile) {
            (Some(h), None) => vec![(t.bore_radius, *h), (t.rim_radius, *h)],
            (None, Some(p)) => p.iter().map(|q| (q[0], q[1])).collect(),
            (Some(_), Some(_)) => {
                return Err(invalid(
                    &loc,
                    "thickness",
                    "and profile",
                    "give one of thickness (uniform) or profile",
                ))
            }
            (None, None) => {
                return Err(invalid(
                    &loc,
                    "thickness",
                    "missing",
                    "give thickness (uniform, m) or profile = [[r, h], …]",
                ))
            }
        };
        if profile.len() < 2 {
            return Err(invalid(
                &loc,
                "profile",
                profile.len(),
                "needs at least two [r, h] points",
            ));
        }
        for (k, &(r, h)) in profile.iter().enumerate() {
            positive(&loc, &format!("profile[{k}] thickness"), h)?;
            if k > 0 && !(r > profile[k - 1].0) {
                return Err(invalid(
                    &loc,
                    &format!("profile[{k}] radius"),
                    r,
                    "radii must increase strictly",
                ));
            }
        }
        let tol = 1e-9 * t.rim_radius;
        if (profile[0].0 - t.bore_radius).abs() > tol {
            return Err(invalid(
                &loc,
                "profile[0] radius",
                profile[0].0,
                "must equal bore_radius",
            ));
        }
        if (profile[profile.len() - 1].0 - t.rim_radius).abs() > tol {
            return Err(invalid(
                &loc,
                "profile radius",
                profile[profile.len() - 1].0,
                "the last point must equal rim_radius",
            ));
        }
        let elements = t.elements.unwrap_or(8);
        if elements < profile.len() - 1 || elements > 200 {
            return Err(invalid(
                &loc,
                "elements",
                elements,
                &format!(
                    "must be between the number of profile segments ({}) and 200",
                    profile.len() - 1
                ),
            ));
        }
        let mut nd = t
            .nodal_diameters
            .clone()
            .unwrap_or_else(|| vec![0, 1, 2, 3]);
        nd.sort_unstable();
        nd.dedup();
        if nd.is_empty() {
            return Err(invalid(
                &loc,
                "nodal_diameters",
                "[]",
                "keep at least one harmonic",
            ));
        }
        if let Some(&big) = nd.iter().find(|&&n| n > MAX_NODAL_DIAMETERS) {
            return Err(invalid(
                &loc,
                "nodal_diameters",
                big,
                &format!("must be at most {MAX_NODAL_DIAMETERS}"),
            ));
        }
        let kappa = t.shear_coefficient.unwrap_or(5.0 / 6.0);
        if !(kappa > 0.0 && kappa <= 1.0) {
            return Err(invalid(
                &loc,
                "shear_coefficient",
                kappa,
                "must be in (0, 1]",
            ));
        }
        if !(t.blade_mass >= 0.0) || !(t.blade_radius >= 0.0) {
            return Err(invalid(
                &loc,
                "blade_mass / blade_radius",
                format!("{} / {}", t.blade_mass, t.blade_radius),
                "must be non-negative",
            ));
        }
        out.push(FlexibleDisk {
            node: t.node,
            geometry: DiskGeometry {
                profile,
                e: mat.e,
                nu: mat.poisson(),
                rho: mat.rho,
                shear_coefficient: kappa,
                elements,
                rim_pull: t.blade_mass * t.blade_radius,
            },
            nodal_diameters: nd,
            tag,
        });
    }
    Ok(out)
}

/// Checks every flexible disk and that it sits on one of the `ns` shaft nodes.
pub(super) fn validate_nodes(disks: &[FlexibleDisk], ns: usize, origin: &str) -> Result<()> {
    for (i, d) in disks.iter().enumerate() {
        let loc = format!("{origin}: flexible disk {i} '{}'", d.tag);
        d.check(&loc)?;
        if d.node >= ns {
            return Err(Error::invalid(
                &loc,
                "node",
                d.node,
                format!("must be a shaft node (0..{})", ns.saturating_sub(1)),
            ));
        }
    }
    Ok(())
}
