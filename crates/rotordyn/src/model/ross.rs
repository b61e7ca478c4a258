//! Reader for the TOML files ROSS writes with `Rotor.save` (tables `ShaftElement_*`,
//! `DiskElement_*`, `BearingElement_*`, `SealElement_*`, `PointMass_*`).
//!
//! ROSS interpolates coefficient tables of four or more points with a smoothing spline; this
//! reader keeps the tables and rotordyn interpolates them linearly, holding the end values
//! outside the table (see docs/model-format.md). Bearing tables are read with ROSS 2.x keys
//! (`frequency` = rotor speed) and ROSS 3.x keys (`speed` = rotor speed, `frequency` = whirl
//! frequency).

use toml::{Table, Value};

use super::{
    Bearing, BearingKind, Coefficient, Disk, DofSelection, Material, Model, PointMass, ShaftElement,
};
use crate::elements::section::hutchinson_shear_coefficient;
use crate::error::{Error, Result};

/// True when the text has the table names ROSS writes.
pub fn looks_like_ross(text: &str) -> bool {
    text.lines().any(|l| {
        let t = l
            .trim_start()
            .trim_start_matches('[')
            .trim_start_matches('"');
        l.trim_start().starts_with('[') && t.starts_with("ShaftElement")
    }) || text
        .lines()
        .any(|l| l.trim_start().starts_with("ross_version"))
}

struct Ctx<'a> {
    origin: &'a str,
    table: &'a Table,
    loc: String,
}

impl Ctx<'_> {
    fn check_keys(&self, allowed: &[&str]) -> Result<()> {
        for k in self.table.keys() {
            if !allowed.contains(&k.as_str()) {
                return Err(Error::invalid(
                    &self.loc,
                    k,
                    "(present)",
                    format!("unknown key; known keys: {}", allowed.join(", ")),
                ));
            }
        }
        Ok(())
    }

    fn num(&self, key: &str) -> Result<f64> {
        match self.table.get(key) {
            Some(v) => {
                as_f64(v).ok_or_else(|| Error::invalid(&self.loc, key, v, "must be a number"))
            }
            None => Err(Error::invalid(&self.loc, key, "missing", "required")),
        }
    }

    fn num_or(&self, key: &str, default: f64) -> Result<f64> {
        if self.table.contains_key(key) {
            self.num(key)
        } else {
            Ok(default)
        }
    }

    fn node(&self, key: &str) -> Result<usize> {
        match self.table.get(key) {
            Some(Value::Integer(i)) if *i >= 0 => Ok(*i as usize),
            Some(v) => Err(Error::invalid(
                &self.loc,
                key,
                v,
                "must be a node number ≥ 0",
            )),
            None => Err(Error::invalid(&self.loc, key, "missing", "required")),
        }
    }

    fn flag(&self, key: &str) -> Result<bool> {
        match self.table.get(key) {
            Some(Value::Boolean(b)) => Ok(*b),
            Some(v) => Err(Error::invalid(&self.loc, key, v, "must be true or false")),
            None => Ok(true),
        }
    }

    fn text(&self, key: &str) -> Option<String> {
        self.table
            .get(key)
            .and_then(Value::as_str)
            .map(str::to_string)
    }

    fn array(&self, key: &str) -> Result<Option<Vec<f64>>> {
        match self.table.get(key) {
            None => Ok(None),
            Some(Value::Array(a)) => a
                .iter()
                .map(|v| {
                    as_f64(v).ok_or_else(|| {
                        Error::invalid(&self.loc, key, v, "must be an array of numbers")
                    })
                })
                .collect::<Result<Vec<_>>>()
                .map(Some),
            Some(v) => as_f64(v).map(|x| Some(vec![x])).ok_or_else(|| {
                Error::invalid(&self.loc, key, v, "must be a number or an array of numbers")
            }),
        }
    }

    fn sub(&self, key: &str) -> Result<Ctx<'_>> {
        match self.table.get(key) {
            Some(Value::Table(t)) => Ok(Ctx {
                origin: self.origin,
                table: t,
                loc: format!("{} {key}", self.loc),
            }),
            _ => Err(Error::invalid(
                &self.loc,
                key,
                "missing",
                "a table is required",
            )),
        }
    }
}

fn as_f64(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f),
        Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

const SHAFT_KEYS: &[&str] = &[
    "L",
    "idl",
    "odl",
    "idr",
    "odr",
    "n",
    "axial_force",
    "torque",
    "shear_effects",
    "rotary_inertia",
    "gyroscopic",
    "shear_method_calc",
    "tag",
    "alpha",
    "beta",
    "material",
];
const BEARING_KEYS: &[&str] = &[
    "n",
    "n_link",
    "tag",
    "color",
    "scale_factor",
    "frequency",
    "speed",
    "kxx",
    "kxy",
    "kyx",
    "kyy",
    "kzz",
    "cxx",
    "cxy",
    "cyx",
    "cyy",
    "czz",
    "mxx",
    "mxy",
    "myx",
    "myy",
    "mzz",
];

fn shaft(c: &Ctx) -> Result<ShaftElement> {
    c.check_keys(SHAFT_KEYS)?;
    let m = c.sub("material")?;
    m.check_keys(&["name", "rho", "E", "G_s", "color", "Poisson"])?;
    let material = Material {
        name: m.text("name").unwrap_or_default(),
        e: m.num("E")?,
        g: m.num("G_s")?,
        rho: m.num("rho")?,
    };
    let torque = c.num_or("torque", 0.0)?;
    if torque != 0.0 {
        return Err(Error::invalid(
            &c.loc,
            "torque",
            torque,
            "torque stiffening is not supported (axial_force is); only 0",
        ));
    }
    let shear_coefficient = match c.text("shear_method_calc").as_deref() {
        None | Some("cowper") => None,
        Some("hutchinson") => {
            let ratio = 0.5 * (c.num("idl")? / c.num("odl")? + c.num("idr")? / c.num("odr")?);
            Some(hutchinson_shear_coefficient(material.poisson(), ratio))
        }
        Some(other) => {
            return Err(Error::invalid(
                &c.loc,
                "shear_method_calc",
                other,
                "must be \"cowper\" or \"hutchinson\"",
            ))
        }
    };
    Ok(ShaftElement {
        node: c.node("n")?,
        length: {
            let l = c.num("L")?;
            super::checks::positive(&c.loc, "L", l)?;
            l
        },
        id_left: c.num_or("idl", 0.0)?,
        od_left: c.num("odl")?,
        id_right: c.num_or("idr", 0.0)?,
        od_right: c.num("odr")?,
        material,
        shear: c.flag("shear_effects")?,
        rotary_inertia: c.flag("rotary_inertia")?,
        gyroscopic: c.flag("gyroscopic")?,
        shear_coefficient,
        alpha: c.num_or("alpha", 0.0)?,
        beta: c.num_or("beta", 0.0)?,
        axial_force: c.num_or("axial_force", 0.0)?,
        tag: c.text("tag").unwrap_or_default(),
    })
}

/// The rotor speeds of a bearing's tables: ROSS 2.x writes them as `frequency`; ROSS 3.x
/// writes the rotor speed as `speed` and the whirl frequency as `frequency`. Coefficients
/// that vary with the whirl frequency apart from the rotor speed are refused.
fn table_speeds(c: &Ctx) -> Result<Vec<f64>> {
    let frequency = c.array("frequency")?;
    let Some(speed) = c.array("speed")? else {
        return Ok(frequency.unwrap_or_default());
    };
    match frequency {
        Some(f) if f.len() > 1 && f != speed => Err(Error::invalid(
            &c.loc,
            "frequency",
            format!("{f:?}"),
            "whirl-frequency tables apart from the rotor speed table `speed` are not \
             supported; give the coefficients per rotor speed (synchronous whirl)",
        )),
        _ => Ok(speed),
    }
}

fn bearing(c: &Ctx, kind: BearingKind) -> Result<Bearing> {
    c.check_keys(BEARING_KEYS)?;
    let speeds = table_speeds(c)?;
    let coef = |key: &str| -> Result<Coefficient> {
        match c.array(key)? {
            None => Ok(Coefficient::Constant(0.0)),
            Some(v) if v.len() == 1 => Ok(Coefficient::Constant(v[0])),
            Some(v) if v.len() == speeds.len() => Ok(Coefficient::Table(v)),
            Some(v) => Err(Error::invalid(
                &c.loc,
                key,
                format!("{} values", v.len()),
                format!(
                    "must have 1 value or one per frequency ({} frequencies)",
                    speeds.len()
                ),
            )),
        }
    };
    let link = match c.table.get("n_link") {
        None => None,
        Some(_) => Some(c.node("n_link")?),
    };
    let k = [coef("kxx")?, coef("kxy")?, coef("kyx")?, coef("kyy")?];
    let cc = [coef("cxx")?, coef("cxy")?, coef("cyx")?, coef("cyy")?];
    let m = [coef("mxx")?, coef("mxy")?, coef("myx")?, coef("myy")?];
    let axial = [coef("kzz")?, coef("czz")?];
    // Keep the speed table only when some coefficient varies with it.
    let speeds = if [
        "kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy", "mxx", "mxy", "myx", "myy", "kzz",
        "czz",
    ]
    .iter()
    .any(|k| matches!(c.table.get(*k), Some(Value::Array(a)) if a.len() > 1))
    {
        speeds
    } else {
        vec![]
    };
    Ok(Bearing {
        node: c.node("n")?,
        link,
        kind,
        k,
        c: cc,
        m,
        axial,
        speeds,
        tag: c.text("tag").unwrap_or_default(),
    })
}

/// Parses a ROSS rotor file (not yet validated).
pub fn parse(text: &str, origin: &str) -> Result<Model> {
    let doc: Table = text.parse().map_err(|e: toml::de::Error| Error::Parse {
        path: origin.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let mut model = Model {
        name: origin.to_string(),
        shaft: vec![],
        disks: vec![],
        point_masses: vec![],
        bearings: vec![],
        drives: vec![],
        dofs: DofSelection::default(),
        blades: vec![],
        flexible_disks: vec![],
        nonlinear: Default::default(),
        lumped: None,
    };
    for (key, value) in &doc {
        let Value::Table(t) = value else {
            if key == "ross_version" {
                continue;
            }
            return Err(Error::invalid(
                origin,
                key,
                value,
                "unknown top-level key in a ROSS file",
            ));
        };
        if key == "parameters" {
            continue;
        }
        let (class, _) = key.split_once('_').unwrap_or((key.as_str(), ""));
        let c = Ctx {
            origin,
            table: t,
            loc: format!("{origin}: [{key}]"),
        };
        match class {
            "ShaftElement" => model.shaft.push(shaft(&c)?),
            "DiskElement" => {
                c.check_keys(&["n", "m", "Id", "Ip", "tag", "color", "scale_factor"])?;
                model.disks.push(Disk {
                    node: c.node("n")?,
                    mass: c.num("m")?,
                    id: c.num("Id")?,
                    ip: c.num("Ip")?,
                    tag: c.text("tag").unwrap_or_default(),
                });
            }
            "BearingElement" => model.bearings.push(bearing(&c, BearingKind::Bearing)?),
            "SealElement" => model.bearings.push(bearing(&c, BearingKind::Seal)?),
            "PointMass" => {
                c.check_keys(&["n", "m", "mx", "my", "mz", "tag", "color", "scale_factor"])?;
                let m = c.num_or("m", 0.0)?;
                model.point_masses.push(PointMass {
                    node: c.node("n")?,
                    mx: c.num_or("mx", m)?,
                    my: c.num_or("my", m)?,
                    tag: c.text("tag").unwrap_or_default(),
                });
            }
            other => {
                return Err(Error::invalid(
                    origin,
                    key,
                    other,
                    "unsupported ROSS element class; supported: ShaftElement, DiskElement, BearingElement, SealElement, PointMass",
                ))
            }
        }
    }
    model.shaft.sort_by_key(|e| e.node);
    Ok(model)
}
