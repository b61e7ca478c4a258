//! Nonlinear elements of a model: squeeze-film dampers, rub, ball bearings (model layer).
//!
//! The tables `[[sfd]]`, `[[rub]]`, `[[ball_bearing]]` and `[[blade_rub]]` of a native file
//! (docs/model-format.md) become validated specs; `assembly::nonlinear_build` turns them into
//! elements on the DOFs of an assembled system.

use serde::{Deserialize, Serialize};

use super::checks::{finite, non_negative, positive};
use crate::elements::ball_bearing::BallBearingParams;
use crate::elements::blade_rub::BladeRubParams;
use crate::elements::contact::{Penalty, DEFAULT_DAMPING_DEPTH};
use crate::elements::cubic_spring::CubicSpringParams;
use crate::elements::rub::{Friction, RubParams, DEFAULT_V_EPS};
use crate::elements::sfd::{Film, SfdParams, DEFAULT_EPS_MAX};
use crate::error::{Error, Result};

/// Default housing contact stiffness of a damper, N/m.
pub const DEFAULT_SFD_CONTACT_STIFFNESS: f64 = 1e9;

/// A `[[sfd]]` table as written in a native model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SfdIn {
    node: i64,
    #[serde(alias = "R")]
    radius: f64,
    #[serde(alias = "L")]
    length: f64,
    #[serde(alias = "c")]
    clearance: f64,
    #[serde(alias = "mu")]
    viscosity: f64,
    film: Option<String>,
    #[serde(alias = "k")]
    centring_stiffness: Option<f64>,
    centring_damping: Option<f64>,
    x0: Option<f64>,
    y0: Option<f64>,
    l1: Option<f64>,
    eps_max: Option<f64>,
    contact_stiffness: Option<f64>,
    contact_damping: Option<f64>,
    damping_depth: Option<f64>,
    tag: Option<String>,
}

/// A `[[rub]]` table (rotor–stator rub at a node).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RubIn {
    node: i64,
    clearance: f64,
    stiffness: f64,
    damping: Option<f64>,
    friction: Option<f64>,
    stator_x: Option<f64>,
    stator_y: Option<f64>,
    radius: Option<f64>,
    friction_model: Option<String>,
    v_eps: Option<f64>,
    damping_depth: Option<f64>,
    torsion: Option<bool>,
    tag: Option<String>,
}

/// A `[[ball_bearing]]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallBearingIn {
    node: i64,
    n_balls: i64,
    k_hertz: f64,
    clearance: Option<f64>,
    r_inner: f64,
    r_outer: f64,
    damping: Option<f64>,
    tag: Option<String>,
}

/// A `[[blade_rub]]` table (blade-tip/casing rub on a blade stage).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BladeRubIn {
    stage: Option<i64>,
    clearance: Option<f64>,
    casing_radius: Option<f64>,
    stiffness: f64,
    damping: Option<f64>,
    friction: Option<f64>,
    friction_model: Option<String>,
    v_eps: Option<f64>,
    casing_x: Option<f64>,
    casing_y: Option<f64>,
    ovality: Option<f64>,
    ovality_angle: Option<f64>,
    damping_depth: Option<f64>,
    tag: Option<String>,
}

/// A `[[cubic_spring]]` table (polynomial stiffness to ground or to another node).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CubicSpringIn {
    node: i64,
    link: Option<i64>,
    direction: Option<String>,
    k1: Option<f64>,
    k2: Option<f64>,
    k3: Option<f64>,
    tag: Option<String>,
}

/// The nonlinear tables of a native model file, gathered.
#[derive(Debug, Clone, Default)]
pub struct NonlinearIn {
    /// `[[cubic_spring]]` tables.
    pub cubic_spring: Vec<CubicSpringIn>,
    /// `[[sfd]]` tables.
    pub sfd: Vec<SfdIn>,
    /// `[[rub]]` tables.
    pub rub: Vec<RubIn>,
    /// `[[ball_bearing]]` tables.
    pub ball_bearing: Vec<BallBearingIn>,
    /// `[[blade_rub]]` tables.
    pub blade_rub: Vec<BladeRubIn>,
}

/// A validated squeeze-film damper at a shaft node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SfdSpec {
    /// Node index.
    pub node: usize,
    /// Label.
    pub tag: String,
    /// Where it was defined (for errors), e.g. `rotor.toml: sfd 0`.
    #[serde(skip)]
    pub location: String,
    /// Damper parameters.
    pub params: SfdParams,
}

/// A validated rub at a node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RubSpec {
    /// Node index.
    pub node: usize,
    /// Label.
    pub tag: String,
    /// Where it was defined.
    #[serde(skip)]
    pub location: String,
    /// Friction torque on the node's torsion: `None` = when the model has torsion.
    pub torsion: Option<bool>,
    /// Rub parameters.
    pub params: RubParams,
}

/// A validated ball bearing at a node.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BallBearingSpec {
    /// Node index.
    pub node: usize,
    /// Label.
    pub tag: String,
    /// Where it was defined.
    #[serde(skip)]
    pub location: String,
    /// Bearing parameters.
    pub params: BallBearingParams,
}

/// How the casing of a blade rub is placed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CasingGap {
    /// Radial gap over the undeflected blade tips, m.
    Clearance(f64),
    /// Casing radius R_c0 (gap = R_c0 − tip radius), m.
    CasingRadius(f64),
}

/// A validated blade-tip/casing rub on one stage (or all stages).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BladeRubSpec {
    /// Stage index, or `None` for every stage.
    pub stage: Option<usize>,
    /// Label.
    pub tag: String,
    /// Where it was defined.
    #[serde(skip)]
    pub location: String,
    /// Clearance or casing radius.
    pub gap: CasingGap,
    /// Casing and contact parameters (their `clearance` is set from `gap` when built).
    pub params: BladeRubParams,
}

/// Directions a cubic spring acts in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SpringDirection {
    /// Along x only.
    X,
    /// Along y only.
    Y,
    /// Along x and along y, each axis on its own (same coefficients).
    Xy,
    /// Isotropic in the x–y plane: the force along the radial displacement.
    Radial,
}

/// A validated polynomial spring between a node and ground (or a `link` node).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CubicSpringSpec {
    /// Node index.
    pub node: usize,
    /// Other node (`None`: ground).
    pub link: Option<usize>,
    /// Label.
    pub tag: String,
    /// Where it was defined.
    #[serde(skip)]
    pub location: String,
    /// Directions.
    pub direction: SpringDirection,
    /// Coefficients.
    pub params: CubicSpringParams,
}

/// The validated nonlinear elements of a model.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct NonlinearSpecs {
    /// Polynomial (cubic) springs.
    pub cubic_spring: Vec<CubicSpringSpec>,
    /// Squeeze-film dampers.
    pub sfd: Vec<SfdSpec>,
    /// Rotor–stator rubs.
    pub rub: Vec<RubSpec>,
    /// Ball bearings.
    pub ball_bearing: Vec<BallBearingSpec>,
    /// Blade-tip/casing rubs.
    pub blade_rub: Vec<BladeRubSpec>,
}

impl NonlinearSpecs {
    /// True when the model has no nonlinear element.
    pub fn is_empty(&self) -> bool {
        self.sfd.is_empty()
            && self.cubic_spring.is_empty()
            && self.rub.is_empty()
            && self.ball_bearing.is_empty()
            && self.blade_rub.is_empty()
    }
}

fn node(loc: &str, v: i64) -> Result<usize> {
    usize::try_from(v).map_err(|_| Error::invalid(loc, "node", v, "must be a node number ≥ 0"))
}

fn opt_non_negative(loc: &str, field: &str, v: Option<f64>, default: f64) -> Result<f64> {
    let v = v.unwrap_or(default);
    non_negative(loc, field, v)?;
    Ok(v)
}

fn opt_finite(loc: &str, field: &str, v: Option<f64>) -> Result<f64> {
    let v = v.unwrap_or(0.0);
    finite(loc, field, v)?;
    Ok(v)
}

fn friction_model(loc: &str, v: &Option<String>) -> Result<Friction> {
    match v.as_deref() {
        None | Some("smooth") => Ok(Friction::Smooth),
        Some("chu_zhang") => Ok(Friction::ChuZhang),
        Some(o) => Err(Error::invalid(
            loc,
            "friction_model",
            format!("'{o}'"),
            "must be \"smooth\" or \"chu_zhang\"",
        )),
    }
}

fn penalty(
    loc: &str,
    (kf, k): (&str, f64),
    (cf, c): (&str, Option<f64>),
    depth: Option<f64>,
) -> Result<Penalty> {
    positive(loc, kf, k)?;
    Ok(Penalty {
        stiffness: k,
        damping: opt_non_negative(loc, cf, c, 0.0)?,
        depth: opt_non_negative(loc, "damping_depth", depth, DEFAULT_DAMPING_DEPTH)?,
    })
}

/// Highest SFD oil viscosity accepted, Pa·s: a hundred times the thickest oils; above it the
/// film damping makes the transient so stiff that no integrator finishes.
pub const MAX_VISCOSITY_PA_S: f64 = 100.0;

fn sfd(s: &SfdIn, loc: &str) -> Result<SfdSpec> {
    for (f, v) in [
        ("radius", s.radius),
        ("length", s.length),
        ("clearance", s.clearance),
        ("viscosity", s.viscosity),
    ] {
        positive(loc, f, v)?;
    }
    if s.viscosity > MAX_VISCOSITY_PA_S {
        return Err(Error::invalid(
            loc,
            "viscosity",
            crate::error::show_number(s.viscosity),
            format!(
                "must be at most {MAX_VISCOSITY_PA_S} Pa·s (squeeze-film oils: 0.001 to 1 Pa·s)"
            ),
        ));
    }
    let film = match s.film.as_deref() {
        None | Some("pi") => Film::Pi,
        Some("2pi") => Film::TwoPi,
        Some(o) => {
            return Err(Error::invalid(
                loc,
                "film",
                format!("'{o}'"),
                "must be \"pi\" (cavitated) or \"2pi\" (full film)",
            ))
        }
    };
    let eps_max = s.eps_max.unwrap_or(DEFAULT_EPS_MAX);
    if !(eps_max > 0.0 && eps_max < 1.0) {
        return Err(Error::invalid(loc, "eps_max", eps_max, "must be in (0, 1)"));
    }
    let mut p = SfdParams::new(
        s.radius,
        s.length,
        s.clearance,
        s.viscosity,
        s.contact_stiffness.unwrap_or(DEFAULT_SFD_CONTACT_STIFFNESS),
    );
    p.film = film;
    p.eps_max = eps_max;
    p.contact = penalty(
        loc,
        ("contact_stiffness", p.contact.stiffness),
        ("contact_damping", s.contact_damping),
        s.damping_depth,
    )?;
    p.spring_stiffness = opt_non_negative(loc, "centring_stiffness", s.centring_stiffness, 0.0)?;
    p.spring_damping = opt_non_negative(loc, "centring_damping", s.centring_damping, 0.0)?;
    p.x0 = opt_finite(loc, "x0", s.x0)?;
    p.y0 = opt_finite(loc, "y0", s.y0)?;
    p.l1 = opt_finite(loc, "l1", s.l1)?;
    Ok(SfdSpec {
        node: node(loc, s.node)?,
        tag: s.tag.clone().unwrap_or_else(|| loc_tag(loc)),
        location: loc.to_string(),
        params: p,
    })
}

fn rub(r: &RubIn, loc: &str) -> Result<RubSpec> {
    non_negative(loc, "clearance", r.clearance)?;
    Ok(RubSpec {
        node: node(loc, r.node)?,
        tag: r.tag.clone().unwrap_or_else(|| loc_tag(loc)),
        location: loc.to_string(),
        torsion: r.torsion,
        params: RubParams {
            clearance: r.clearance,
            contact: penalty(
                loc,
                ("stiffness", r.stiffness),
                ("damping", r.damping),
                r.damping_depth,
            )?,
            friction: opt_non_negative(loc, "friction", r.friction, 0.0)?,
            stator: [
                opt_finite(loc, "stator_x", r.stator_x)?,
                opt_finite(loc, "stator_y", r.stator_y)?,
            ],
            radius: opt_non_negative(loc, "radius", r.radius, 0.0)?,
            model: friction_model(loc, &r.friction_model)?,
            v_eps: {
                let v = r.v_eps.unwrap_or(DEFAULT_V_EPS);
                positive(loc, "v_eps", v)?;
                v
            },
        },
    })
}

fn ball_bearing(b: &BallBearingIn, loc: &str) -> Result<BallBearingSpec> {
    if !(1..=1000).contains(&b.n_balls) {
        return Err(Error::invalid(
            loc,
            "n_balls",
            b.n_balls,
            "must be 1 … 1000",
        ));
    }
    positive(loc, "k_hertz", b.k_hertz)?;
    positive(loc, "r_inner", b.r_inner)?;
    positive(loc, "r_outer", b.r_outer)?;
    Ok(BallBearingSpec {
        node: node(loc, b.node)?,
        tag: b.tag.clone().unwrap_or_else(|| loc_tag(loc)),
        location: loc.to_string(),
        params: BallBearingParams {
            n_balls: b.n_balls as usize,
            k_hertz: b.k_hertz,
            clearance: opt_non_negative(loc, "clearance", b.clearance, 0.0)?,
            r_inner: b.r_inner,
            r_outer: b.r_outer,
            damping: opt_non_negative(loc, "damping", b.damping, 0.0)?,
        },
    })
}

fn blade_rub(b: &BladeRubIn, loc: &str) -> Result<BladeRubSpec> {
    let gap = match (b.clearance, b.casing_radius) {
        (Some(c), None) => {
            finite(loc, "clearance", c)?;
            CasingGap::Clearance(c)
        }
        (None, Some(r)) => {
            positive(loc, "casing_radius", r)?;
            CasingGap::CasingRadius(r)
        }
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                loc,
                "clearance, casing_radius",
                "both given",
                "give one of them",
            ))
        }
        (None, None) => {
            return Err(Error::invalid(
                loc,
                "clearance",
                "missing",
                "give the tip clearance or the casing_radius",
            ))
        }
    };
    let stage = match b.stage {
        None => None,
        Some(s) => Some(
            usize::try_from(s)
                .map_err(|_| Error::invalid(loc, "stage", s, "must be a stage index ≥ 0"))?,
        ),
    };
    let ovality = opt_non_negative(loc, "ovality", b.ovality, 0.0)?;
    Ok(BladeRubSpec {
        stage,
        tag: b.tag.clone().unwrap_or_else(|| loc_tag(loc)),
        location: loc.to_string(),
        gap,
        params: BladeRubParams {
            clearance: 0.0,
            contact: penalty(
                loc,
                ("stiffness", b.stiffness),
                ("damping", b.damping),
                b.damping_depth,
            )?,
            friction: opt_non_negative(loc, "friction", b.friction, 0.0)?,
            model: friction_model(loc, &b.friction_model)?,
            v_eps: {
                let v = b.v_eps.unwrap_or(DEFAULT_V_EPS);
                positive(loc, "v_eps", v)?;
                v
            },
            offset: [
                opt_finite(loc, "casing_x", b.casing_x)?,
                opt_finite(loc, "casing_y", b.casing_y)?,
            ],
            ovality,
            ovality_angle: opt_finite(loc, "ovality_angle", b.ovality_angle)?,
        },
    })
}

fn cubic_spring(c: &CubicSpringIn, loc: &str) -> Result<CubicSpringSpec> {
    let direction = match c.direction.as_deref() {
        None | Some("xy") => SpringDirection::Xy,
        Some("x") => SpringDirection::X,
        Some("y") => SpringDirection::Y,
        Some("radial") => SpringDirection::Radial,
        Some(o) => {
            return Err(Error::invalid(
                loc,
                "direction",
                format!("'{o}'"),
                "must be \"x\", \"y\", \"xy\" (each axis on its own) or \"radial\" (isotropic)",
            ))
        }
    };
    let params = CubicSpringParams {
        k1: opt_finite(loc, "k1", c.k1)?,
        k2: opt_finite(loc, "k2", c.k2)?,
        k3: opt_finite(loc, "k3", c.k3)?,
    };
    if params.k1 == 0.0 && params.k2 == 0.0 && params.k3 == 0.0 {
        return Err(Error::invalid(
            loc,
            "k1, k2, k3",
            "all 0",
            "give at least one coefficient",
        ));
    }
    let node = node(loc, c.node)?;
    let link = match c.link {
        None => None,
        Some(l) => {
            let l = usize::try_from(l)
                .map_err(|_| Error::invalid(loc, "link", l, "must be a node number ≥ 0"))?;
            if l == node {
                return Err(Error::invalid(loc, "link", l, "must differ from node"));
            }
            Some(l)
        }
    };
    Ok(CubicSpringSpec {
        node,
        link,
        tag: c.tag.clone().unwrap_or_else(|| loc_tag(loc)),
        location: loc.to_string(),
        direction,
        params,
    })
}

/// The element part of a location, e.g. `sfd 0` from `rotor.toml: sfd 0`.
fn loc_tag(loc: &str) -> String {
    loc.rsplit(": ").next().unwrap_or(loc).to_string()
}

/// Converts the nonlinear tables of `origin`.
pub fn parse(n: &NonlinearIn, origin: &str) -> Result<NonlinearSpecs> {
    let at = |what: &str, i: usize| format!("{origin}: {what} {i}");
    Ok(NonlinearSpecs {
        cubic_spring: n
            .cubic_spring
            .iter()
            .enumerate()
            .map(|(i, c)| cubic_spring(c, &at("cubic_spring", i)))
            .collect::<Result<_>>()?,
        sfd: n
            .sfd
            .iter()
            .enumerate()
            .map(|(i, s)| sfd(s, &at("sfd", i)))
            .collect::<Result<_>>()?,
        rub: n
            .rub
            .iter()
            .enumerate()
            .map(|(i, r)| rub(r, &at("rub", i)))
            .collect::<Result<_>>()?,
        ball_bearing: n
            .ball_bearing
            .iter()
            .enumerate()
            .map(|(i, b)| ball_bearing(b, &at("ball_bearing", i)))
            .collect::<Result<_>>()?,
        blade_rub: n
            .blade_rub
            .iter()
            .enumerate()
            .map(|(i, b)| blade_rub(b, &at("blade_rub", i)))
            .collect::<Result<_>>()?,
    })
}
