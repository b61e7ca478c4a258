//! The seed paper's lumped blade–rotor–bearing (BRSB) model (model layer, no solver code).
//!
//! Two bearing stations (masses m1, m3) and a disk (m2, polar inertia J about its mass
//! centre, eccentricity e) joined by shaft springs k13, k23; supports kb1, kb3 to ground;
//! torsion spring kφ; one row of blades on the disk. Coordinates D = {x1, y1, x2, y2, φ, x3,
//! y3}; equations in docs/theory/brsb-lumped-model.md.

use serde::{Deserialize, Serialize};

use super::blades::{parse_row, BladeRow, BladeSetIn};
use super::checks::{finite, non_negative, positive};
use crate::elements::blade::Direction;
use crate::error::{Error, Result};

/// Gravity as written in a file: `true` (9.80665 m/s²), `false`, or a value in m/s².
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(untagged)]
pub enum GravityIn {
    /// On (standard gravity) or off.
    Switch(bool),
    /// Acceleration along −y, m/s².
    Value(f64),
}

/// A stiffness given as one value (isotropic) or `[x, y]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum PairIn {
    /// The same in x and y.
    Same(f64),
    /// `[x, y]`.
    Pair(Vec<f64>),
}

/// The `[lumped]` table as written in a native model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LumpedIn {
    /// Bearing station 1 mass, kg.
    pub m1: f64,
    /// Disk mass, kg.
    pub m2: f64,
    /// Bearing station 3 mass, kg.
    pub m3: f64,
    /// Polar moment of inertia of the disk about its mass centre, kg·m².
    #[serde(rename = "J")]
    pub j: f64,
    /// Disk eccentricity e, m (default 0).
    pub e: Option<f64>,
    /// Angle of the eccentricity from the rotor reference, degrees (default 0).
    pub e_phase: Option<f64>,
    /// Shaft stiffness disk–station 1, N/m.
    pub k13: f64,
    /// Shaft stiffness disk–station 3, N/m.
    pub k23: f64,
    /// Support stiffness of station 1, N/m: a value or `[x, y]`.
    pub kb1: PairIn,
    /// Support stiffness of station 3, N/m: a value or `[x, y]`.
    pub kb3: PairIn,
    /// Damping at station 1, N·s/m.
    pub c1: Option<f64>,
    /// Damping at the disk, N·s/m.
    pub c2: Option<f64>,
    /// Damping at station 3, N·s/m.
    pub c3: Option<f64>,
    /// Torsional stiffness kφ, N·m/rad.
    pub k_phi: f64,
    /// Torsional damping c_t, N·m·s/rad.
    pub c_t: Option<f64>,
    /// Gravity (default off).
    pub gravity: Option<GravityIn>,
    /// The blade row on the disk (optional: without it the rotor alone).
    pub blades: Option<BladeSetIn>,
}

/// A validated lumped model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LumpedModel {
    /// Bearing station 1 mass m1, kg.
    pub m1: f64,
    /// Disk mass m2, kg.
    pub m2: f64,
    /// Bearing station 3 mass m3, kg.
    pub m3: f64,
    /// Disk polar inertia about its mass centre J, kg·m².
    pub j: f64,
    /// Eccentricity e, m.
    pub e: f64,
    /// Angle of the eccentricity, rad.
    pub e_phase: f64,
    /// Shaft spring disk–station 1, N/m.
    pub k13: f64,
    /// Shaft spring disk–station 3, N/m.
    pub k23: f64,
    /// Support of station 1 [x, y], N/m.
    pub kb1: [f64; 2],
    /// Support of station 3 [x, y], N/m.
    pub kb3: [f64; 2],
    /// Damping at station 1, N·s/m.
    pub c1: f64,
    /// Damping at the disk centre, N·s/m.
    pub c2: f64,
    /// Damping at station 3, N·s/m.
    pub c3: f64,
    /// Torsional stiffness kφ, N·m/rad.
    pub k_phi: f64,
    /// Torsional damping c_t, N·m·s/rad.
    pub c_t: f64,
    /// Gravity along −y, m/s² (0 = off).
    pub gravity: f64,
    /// Blades on the disk (in-plane bending).
    pub blades: Option<BladeRow>,
}

pub use super::loads::STANDARD_GRAVITY;

impl LumpedModel {
    /// Checks every value; `loc` names the table in messages (e.g. `brsb.toml: lumped`).
    pub fn validate(&self, loc: &str) -> Result<()> {
        for (f, v) in [
            ("m1", self.m1),
            ("m2", self.m2),
            ("m3", self.m3),
            ("J", self.j),
        ] {
            positive(loc, f, v)?;
        }
        non_negative(loc, "e", self.e)?;
        finite(loc, "e_phase", self.e_phase)?;
        for (f, v) in [("k13", self.k13), ("k23", self.k23)] {
            positive(loc, f, v)?;
        }
        for (f, v) in [
            ("kb1", self.kb1[0]),
            ("kb1", self.kb1[1]),
            ("kb3", self.kb3[0]),
            ("kb3", self.kb3[1]),
            ("c1", self.c1),
            ("c2", self.c2),
            ("c3", self.c3),
            ("k_phi", self.k_phi),
            ("c_t", self.c_t),
            ("gravity", self.gravity),
        ] {
            non_negative(loc, f, v)?;
        }
        if let Some(b) = &self.blades {
            let bloc = format!("{loc}.blades");
            b.validate(&bloc)?;
            if b.direction != Direction::InPlane {
                return Err(Error::invalid(
                    &bloc,
                    "direction",
                    "out-of-plane",
                    "the lumped model has no axial or tilt coordinates: only in-plane blades \
                     couple to D = {x1, y1, x2, y2, φ, x3, y3}",
                ));
            }
        }
        Ok(())
    }

    /// Total blade mass n·m_b, kg (0 without blades).
    pub fn blade_mass(&self) -> f64 {
        self.blades.as_ref().map_or(0.0, |b| {
            let g = &b.geometry;
            let l = g.length;
            // ∫ b h dx for linear b and h: l (b0h0 + (b0h1 + b1h0)/2 + b1h1)/3.
            let a = l
                * (g.width_root * g.thickness_root
                    + 0.5 * (g.width_root * g.thickness_tip + g.width_tip * g.thickness_root)
                    + g.width_tip * g.thickness_tip)
                / 3.0;
            b.mass_factors.iter().map(|f| f * g.rho * a).sum()
        })
    }
}

fn pair(loc: &str, field: &str, p: &PairIn) -> Result<[f64; 2]> {
    match p {
        PairIn::Same(v) => Ok([*v, *v]),
        PairIn::Pair(v) if v.len() == 2 => Ok([v[0], v[1]]),
        PairIn::Pair(v) => Err(Error::invalid(
            loc,
            field,
            format!("{v:?}"),
            "give one value or [x, y]",
        )),
    }
}

/// Converts the `[lumped]` table of `origin`.
pub fn parse(l: &LumpedIn, origin: &str) -> Result<LumpedModel> {
    let loc = format!("{origin}: lumped");
    let gravity = match l.gravity {
        None | Some(GravityIn::Switch(false)) => 0.0,
        Some(GravityIn::Switch(true)) => STANDARD_GRAVITY,
        Some(GravityIn::Value(g)) => g,
    };
    let model = LumpedModel {
        m1: l.m1,
        m2: l.m2,
        m3: l.m3,
        j: l.j,
        e: l.e.unwrap_or(0.0),
        e_phase: l.e_phase.unwrap_or(0.0).to_radians(),
        k13: l.k13,
        k23: l.k23,
        kb1: pair(&loc, "kb1", &l.kb1)?,
        kb3: pair(&loc, "kb3", &l.kb3)?,
        c1: l.c1.unwrap_or(0.0),
        c2: l.c2.unwrap_or(0.0),
        c3: l.c3.unwrap_or(0.0),
        k_phi: l.k_phi,
        c_t: l.c_t.unwrap_or(0.0),
        gravity,
        blades: match &l.blades {
            None => None,
            Some(b) => {
                let bloc = format!("{loc}.blades");
                if let Some(n) = b.node {
                    return Err(Error::invalid(
                        &bloc,
                        "node",
                        n,
                        "the lumped model's blades sit on its disk: remove `node`",
                    ));
                }
                Some(parse_row(b, &bloc, "blades")?)
            }
        },
    };
    model.validate(&loc)?;
    Ok(model)
}
