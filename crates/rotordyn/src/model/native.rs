//! The native TOML model format (docs/model-format.md).

use serde::Deserialize;
use std::collections::BTreeMap;

use super::checks::{non_negative, positive};

/// Most elements one `[[shaft]]` section may be divided into.
pub const MAX_SECTION_ELEMENTS: i64 = 1000;
use super::{
    Bearing, BearingKind, Coefficient, Disk, DofSelection, Material, Model, PointMass, ShaftElement,
};
use crate::error::{Error, Result};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    dofs: Option<Dofs>,
    damping: Option<Damping>,
    #[serde(default)]
    materials: BTreeMap<String, MaterialIn>,
    #[serde(default)]
    shaft: Vec<SectionIn>,
    #[serde(default)]
    disk: Vec<DiskIn>,
    #[serde(default)]
    point_mass: Vec<PointMassIn>,
    #[serde(default)]
    bearing: Vec<BearingIn>,
    #[serde(default)]
    seal: Vec<BearingIn>,
    #[serde(default)]
    pedestal: Vec<PedestalIn>,
    #[serde(default)]
    drive: Vec<super::drive::DriveIn>,
    #[serde(default)]
    blades: Vec<super::blades::BladeSetIn>,
    #[serde(default)]
    flexible_disk: Vec<super::flexible_disk::FlexibleDiskIn>,
    lumped: Option<super::lumped::LumpedIn>,
    #[serde(default)]
    cubic_spring: Vec<super::nonlinear::CubicSpringIn>,
    #[serde(default)]
    sfd: Vec<super::nonlinear::SfdIn>,
    #[serde(default)]
    rub: Vec<super::nonlinear::RubIn>,
    #[serde(default)]
    ball_bearing: Vec<super::nonlinear::BallBearingIn>,
    #[serde(default)]
    blade_rub: Vec<super::nonlinear::BladeRubIn>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Dofs {
    lateral: Option<bool>,
    torsion: Option<bool>,
    axial: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Damping {
    alpha: Option<f64>,
    beta: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialIn {
    #[serde(rename = "E")]
    e: f64,
    #[serde(rename = "G")]
    g: Option<f64>,
    nu: Option<f64>,
    rho: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SectionIn {
    length: f64,
    od: f64,
    #[serde(default)]
    id: f64,
    od_right: Option<f64>,
    id_right: Option<f64>,
    material: String,
    #[serde(default = "one")]
    elements: i64,
    #[serde(default = "yes")]
    shear: bool,
    #[serde(default = "yes")]
    rotary_inertia: bool,
    #[serde(default = "yes")]
    gyroscopic: bool,
    shear_coefficient: Option<f64>,
    alpha: Option<f64>,
    beta: Option<f64>,
    #[serde(default)]
    axial_force: f64,
    tag: Option<String>,
}

fn one() -> i64 {
    1
}
fn yes() -> bool {
    true
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DiskIn {
    node: i64,
    mass: Option<f64>,
    #[serde(rename = "Id")]
    id: Option<f64>,
    #[serde(rename = "Ip")]
    ip: Option<f64>,
    width: Option<f64>,
    od: Option<f64>,
    bore: Option<f64>,
    material: Option<String>,
    tag: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointMassIn {
    node: i64,
    mass: Option<f64>,
    mx: Option<f64>,
    my: Option<f64>,
    tag: Option<String>,
}

#[derive(Deserialize, Clone)]
#[serde(untagged)]
enum CoefIn {
    Value(f64),
    Table(Vec<f64>),
}

#[derive(Deserialize)]
#[serde(untagged)]
enum LinkIn {
    Node(i64),
    Pedestal(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BearingIn {
    node: i64,
    link: Option<LinkIn>,
    speeds: Option<Vec<f64>>,
    speeds_rpm: Option<Vec<f64>>,
    kxx: Option<CoefIn>,
    kxy: Option<CoefIn>,
    kyx: Option<CoefIn>,
    kyy: Option<CoefIn>,
    cxx: Option<CoefIn>,
    cxy: Option<CoefIn>,
    cyx: Option<CoefIn>,
    cyy: Option<CoefIn>,
    mxx: Option<CoefIn>,
    mxy: Option<CoefIn>,
    myx: Option<CoefIn>,
    myy: Option<CoefIn>,
    kzz: Option<CoefIn>,
    czz: Option<CoefIn>,
    tag: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PedestalIn {
    name: String,
    mass: f64,
    kxx: f64,
    kyy: Option<f64>,
    #[serde(default)]
    cxx: f64,
    cyy: Option<f64>,
}

fn coef(c: Option<CoefIn>, default: Option<f64>) -> Coefficient {
    match c {
        Some(CoefIn::Value(v)) => Coefficient::Constant(v),
        Some(CoefIn::Table(v)) => Coefficient::Table(v),
        None => Coefficient::Constant(default.unwrap_or(0.0)),
    }
}

fn node(loc: &str, field: &str, v: i64) -> Result<usize> {
    usize::try_from(v).map_err(|_| Error::invalid(loc, field, v, "must be a node number ≥ 0"))
}

/// Parses native model text (not yet validated).
pub fn parse(text: &str, origin: &str) -> Result<Model> {
    let f: File = toml::from_str(text).map_err(|e| Error::Parse {
        path: origin.to_string(),
        message: e.to_string().trim_end().to_string(),
    })?;
    let mut materials = BTreeMap::new();
    for (name, m) in &f.materials {
        let loc = format!("{origin}: material '{name}'");
        positive(&loc, "E", m.e)?;
        positive(&loc, "rho", m.rho)?;
        if let Some(g) = m.g {
            positive(&loc, "G", g)?;
        }
        if let Some(nu) = m.nu {
            if !(nu > -1.0 && nu < 0.5) {
                return Err(Error::invalid(
                    &loc,
                    "nu",
                    nu,
                    "must be a Poisson's ratio in (−1, 0.5)",
                ));
            }
        }
        let g = match (m.g, m.nu) {
            (Some(g), None) => g,
            (None, Some(nu)) => m.e / (2.0 * (1.0 + nu)),
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    &loc,
                    "G, nu",
                    "both given",
                    "give either G or nu",
                ))
            }
            (None, None) => {
                return Err(Error::invalid(
                    &loc,
                    "G",
                    "missing",
                    "give the shear modulus G or Poisson's ratio nu",
                ))
            }
        };
        let nu = m.e / (2.0 * g) - 1.0;
        if m.g.is_some() && !(nu > -1.0 && nu < 0.5) {
            return Err(Error::invalid(
                &loc,
                "G",
                g,
                format!("E/(2G) − 1 = {nu:.4} must be a Poisson's ratio in (−1, 0.5)"),
            ));
        }
        materials.insert(
            name.clone(),
            Material {
                name: name.clone(),
                e: m.e,
                g,
                rho: m.rho,
            },
        );
    }
    let material = |loc: &str, name: &str| -> Result<Material> {
        materials.get(name).cloned().ok_or_else(|| {
            let known: Vec<&str> = materials.keys().map(String::as_str).collect();
            Error::invalid(
                loc,
                "material",
                format!("'{name}'"),
                format!("must be one of the [materials]: {}", known.join(", ")),
            )
        })
    };
    let damping = f.damping.unwrap_or(Damping {
        alpha: None,
        beta: None,
    });
    let mut shaft = Vec::new();
    for (i, s) in f.shaft.iter().enumerate() {
        let loc = format!("{origin}: shaft section {i}");
        if !(1..=MAX_SECTION_ELEMENTS).contains(&s.elements) {
            return Err(Error::invalid(
                &loc,
                "elements",
                s.elements,
                format!("must be from 1 to {MAX_SECTION_ELEMENTS}"),
            ));
        }
        let (odr, idr) = (s.od_right.unwrap_or(s.od), s.id_right.unwrap_or(s.id));
        positive(&loc, "length", s.length)?;
        positive(&loc, "od", s.od)?;
        non_negative(&loc, "id", s.id)?;
        if s.id >= s.od {
            return Err(Error::invalid(
                &loc,
                "id",
                s.id,
                format!(
                    "inner diameter must be below the outer diameter od = {}",
                    s.od
                ),
            ));
        }
        if s.od_right.is_some() {
            positive(&loc, "od_right", odr)?;
        }
        if s.id_right.is_some() {
            non_negative(&loc, "id_right", idr)?;
        }
        if idr >= odr {
            let (field, v) = if s.id_right.is_some() {
                ("id_right", idr)
            } else {
                ("od_right", odr)
            };
            return Err(Error::invalid(
                &loc,
                field,
                v,
                format!(
                    "at the right end the inner diameter ({idr}) must be below the outer diameter ({odr})"
                ),
            ));
        }
        let mat = material(&loc, &s.material)?;
        let n = s.elements as usize;
        for j in 0..n {
            let (a, b) = (j as f64 / n as f64, (j + 1) as f64 / n as f64);
            let lerp = |l: f64, r: f64, t: f64| l + (r - l) * t;
            shaft.push(ShaftElement {
                node: shaft.len(),
                length: s.length / n as f64,
                od_left: lerp(s.od, odr, a),
                id_left: lerp(s.id, idr, a),
                od_right: lerp(s.od, odr, b),
                id_right: lerp(s.id, idr, b),
                material: mat.clone(),
                shear: s.shear,
                rotary_inertia: s.rotary_inertia,
                gyroscopic: s.gyroscopic,
                shear_coefficient: s.shear_coefficient,
                alpha: s.alpha.or(damping.alpha).unwrap_or(0.0),
                beta: s.beta.or(damping.beta).unwrap_or(0.0),
                axial_force: s.axial_force,
                tag: match &s.tag {
                    Some(t) => format!("{t}.{j}"),
                    None => format!("section {i}.{j}"),
                },
            });
        }
    }
    let ns = shaft.len() + 1;
    let mut disks = Vec::new();
    for (i, d) in f.disk.iter().enumerate() {
        let loc = format!("{origin}: disk {i}");
        let nd = node(&loc, "node", d.node)?;
        if nd >= ns && !shaft.is_empty() {
            return Err(Error::invalid(
                &loc,
                "node",
                nd,
                format!("must be a shaft node (0..{})", ns - 1),
            ));
        }
        let tag = d.tag.clone().unwrap_or_else(|| format!("disk {i}"));
        let disk = match (d.mass, d.width, d.od) {
            (Some(m), None, None) => Disk {
                node: nd,
                mass: {
                    positive(&loc, "mass", m)?;
                    m
                },
                id: d.id.ok_or_else(|| {
                    Error::invalid(
                        &loc,
                        "Id",
                        "missing",
                        "give Id with mass (or width, od, bore, material)",
                    )
                })?,
                ip: d.ip.ok_or_else(|| {
                    Error::invalid(
                        &loc,
                        "Ip",
                        "missing",
                        "give Ip with mass (or width, od, bore, material)",
                    )
                })?,
                tag,
            },
            (None, Some(w), Some(od)) => {
                let mname = d.material.as_deref().ok_or_else(|| {
                    Error::invalid(
                        &loc,
                        "material",
                        "missing",
                        "a disk from geometry needs a material",
                    )
                })?;
                let mat = material(&loc, mname)?;
                let bore = d.bore.unwrap_or(0.0);
                for (field, v) in [("width", w), ("od", od)] {
                    if !(v > 0.0) {
                        return Err(Error::invalid(&loc, field, v, "must be positive"));
                    }
                }
                if !(0.0..od).contains(&bore) {
                    return Err(Error::invalid(
                        &loc,
                        "bore",
                        bore,
                        format!("must be ≥ 0 and below od = {od}"),
                    ));
                }
                Disk::from_geometry(nd, w, od, bore, mat.rho, &tag)
            }
            _ => {
                return Err(Error::invalid(
                    &loc,
                    "mass / width, od",
                    "inconsistent",
                    "give either mass, Id, Ip or width, od, bore, material",
                ));
            }
        };
        disks.push(disk);
    }
    let mut point_masses = Vec::new();
    for (i, p) in f.point_mass.iter().enumerate() {
        let loc = format!("{origin}: point mass {i}");
        let (mx, my) = match (p.mass, p.mx, p.my) {
            (Some(m), None, None) => {
                positive(&loc, "mass", m)?;
                (m, m)
            }
            (None, Some(mx), Some(my)) => {
                positive(&loc, "mx", mx)?;
                positive(&loc, "my", my)?;
                (mx, my)
            }
            _ => {
                return Err(Error::invalid(
                    &loc,
                    "mass",
                    "inconsistent",
                    "give either mass or both mx and my",
                ))
            }
        };
        point_masses.push(PointMass {
            node: node(&loc, "node", p.node)?,
            mx,
            my,
            tag: p.tag.clone().unwrap_or_else(|| format!("point mass {i}")),
        });
    }
    let mut bearings = Vec::new();
    let mut pedestal_nodes = BTreeMap::new();
    for (i, p) in f.pedestal.iter().enumerate() {
        let loc = format!("{origin}: pedestal {i} '{}'", p.name);
        positive(&loc, "mass", p.mass)?;
        let nd = ns + i;
        if pedestal_nodes.insert(p.name.clone(), nd).is_some() {
            return Err(Error::invalid(
                &loc,
                "name",
                &p.name,
                "pedestal names must be unique",
            ));
        }
        point_masses.push(PointMass {
            node: nd,
            mx: p.mass,
            my: p.mass,
            tag: p.name.clone(),
        });
        let mut b = Bearing::isotropic(nd, p.kxx, p.cxx, &p.name);
        b.kind = BearingKind::Support;
        b.k[3] = Coefficient::Constant(p.kyy.unwrap_or(p.kxx));
        b.c[3] = Coefficient::Constant(p.cyy.unwrap_or(p.cxx));
        bearings.push(b);
    }
    for (kind, list) in [
        (BearingKind::Bearing, f.bearing),
        (BearingKind::Seal, f.seal),
    ] {
        let word = if kind == BearingKind::Seal {
            "seal"
        } else {
            "bearing"
        };
        for (i, b) in list.into_iter().enumerate() {
            let loc = format!("{origin}: {word} {i}");
            let link = match b.link {
                None => None,
                Some(LinkIn::Node(n)) => Some(node(&loc, "link", n)?),
                Some(LinkIn::Pedestal(name)) => {
                    Some(*pedestal_nodes.get(&name).ok_or_else(|| {
                        Error::invalid(
                            &loc,
                            "link",
                            format!("'{name}'"),
                            "must name a [[pedestal]]",
                        )
                    })?)
                }
            };
            let increasing = |field: &str, s: &[f64]| -> Result<()> {
                if s.windows(2).any(|w| w[1] <= w[0]) || s.iter().any(|v| !v.is_finite()) {
                    return Err(Error::invalid(
                        &loc,
                        field,
                        format!("{s:?}"),
                        "speeds must be finite and strictly increasing",
                    ));
                }
                Ok(())
            };
            let speeds = match (b.speeds, b.speeds_rpm) {
                (Some(s), None) => {
                    increasing("speeds", &s)?;
                    s
                }
                (None, Some(s)) => {
                    increasing("speeds_rpm", &s)?;
                    s.into_iter().map(crate::units::rpm_to_rad_s).collect()
                }
                (None, None) => vec![],
                (Some(_), Some(_)) => {
                    return Err(Error::invalid(
                        &loc,
                        "speeds, speeds_rpm",
                        "both given",
                        "give one of them",
                    ))
                }
            };
            let kxx = b.kxx.ok_or_else(|| {
                Error::invalid(&loc, "kxx", "missing", "a bearing needs at least kxx")
            })?;
            // kyy and cyy default to kxx and cxx (an isotropic bearing).
            let kyy = coef(Some(b.kyy.unwrap_or_else(|| kxx.clone())), None);
            let cxx = coef(b.cxx, None);
            let cyy = b.cyy.map_or_else(|| cxx.clone(), |c| coef(Some(c), None));
            bearings.push(Bearing {
                node: node(&loc, "node", b.node)?,
                link,
                kind,
                speeds,
                k: [
                    coef(Some(kxx), None),
                    coef(b.kxy, None),
                    coef(b.kyx, None),
                    kyy,
                ],
                c: [cxx, coef(b.cxy, None), coef(b.cyx, None), cyy],
                m: [
                    coef(b.mxx, None),
                    coef(b.mxy, None),
                    coef(b.myx, None),
                    coef(b.myy, None),
                ],
                axial: [coef(b.kzz, None), coef(b.czz, None)],
                tag: b.tag.unwrap_or_else(|| format!("{word} {i}")),
            });
        }
    }
    let dofs = f.dofs.map_or_else(DofSelection::default, |d| DofSelection {
        lateral: d.lateral.unwrap_or(true),
        torsion: d.torsion.unwrap_or(true),
        axial: d.axial.unwrap_or(true),
    });
    Ok(Model {
        name: f.name.unwrap_or_else(|| origin.to_string()),
        shaft,
        disks,
        point_masses,
        bearings,
        drives: super::drive::parse(&f.drive, origin)?,
        dofs,
        blades: super::blades::parse_sets(&f.blades, origin)?,
        flexible_disks: super::flexible_disk::parse(&f.flexible_disk, &material, origin)?,
        nonlinear: super::nonlinear::parse(
            &super::nonlinear::NonlinearIn {
                cubic_spring: f.cubic_spring,
                sfd: f.sfd,
                rub: f.rub,
                ball_bearing: f.ball_bearing,
                blade_rub: f.blade_rub,
            },
            origin,
        )?,
        lumped: f
            .lumped
            .as_ref()
            .map(|l| super::lumped::parse(l, origin))
            .transpose()?,
    })
}
