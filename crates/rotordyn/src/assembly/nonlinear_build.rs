//! Builds the nonlinear elements of a model on the DOFs of an assembled system.

use super::bladed::BladedSystem;
use super::{Dof, RotorSystem};
use crate::elements::ball_bearing::BallBearing;
use crate::elements::blade::Direction;
use crate::elements::blade_rub::{BladeRub, BladeTip};
use crate::elements::cubic_spring::{CubicLaw, CubicSpring};
use crate::elements::nonlinear::NonlinearElement;
use crate::elements::rub::Rub;
use crate::elements::sfd::Sfd;
use crate::error::{Error, Result};
use crate::model::nonlinear::{BladeRubSpec, CasingGap, CubicSpringSpec, SpringDirection};
use crate::model::Model;

/// The elements of a cubic spring whose node and link have x, y coordinates `a`, `b`.
fn cubic_springs(
    c: &CubicSpringSpec,
    a: [usize; 2],
    b: Option<[usize; 2]>,
    out: &mut Vec<Box<dyn NonlinearElement>>,
) {
    let label = match c.link {
        Some(l) => format!("{} (node {}–{l})", c.tag, c.node),
        None => format!("{} (node {})", c.tag, c.node),
    };
    let axis = |i: usize| -> Vec<usize> { std::iter::once(a[i]).chain(b.map(|b| b[i])).collect() };
    match c.direction {
        SpringDirection::Radial => {
            let d: Vec<usize> = a.iter().chain(b.iter().flatten()).copied().collect();
            out.push(Box::new(CubicSpring::new(
                &label,
                CubicLaw::Radial,
                &d,
                c.params,
            )));
        }
        SpringDirection::X => out.push(Box::new(CubicSpring::new(
            &label,
            CubicLaw::Axis,
            &axis(0),
            c.params,
        ))),
        SpringDirection::Y => out.push(Box::new(CubicSpring::new(
            &label,
            CubicLaw::Axis,
            &axis(1),
            c.params,
        ))),
        SpringDirection::Xy => {
            for (i, name) in ["x", "y"].iter().enumerate() {
                out.push(Box::new(CubicSpring::new(
                    &format!("{label} {name}"),
                    CubicLaw::Axis,
                    &axis(i),
                    c.params,
                )));
            }
        }
    }
}

/// The cubic springs, SFDs, rubs and ball bearings of `model` on the finite-element system
/// `sys` (blade rubs need a bladed system: [`build_blade_rubs`]).
pub fn build_nonlinear(model: &Model, sys: &RotorSystem) -> Result<Vec<Box<dyn NonlinearElement>>> {
    let d = &sys.dofs;
    let ns = d.n_shaft_nodes();
    let lateral = |loc: &str, node: usize| -> Result<[usize; 2]> {
        if node >= ns {
            return Err(Error::invalid(
                loc,
                "node",
                node,
                format!("must be a shaft node (0..{})", ns.saturating_sub(1)),
            ));
        }
        match (d.get(node, Dof::X), d.get(node, Dof::Y)) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(Error::invalid(
                loc,
                "node",
                node,
                "the node has no lateral DOFs ([dofs] lateral = false)",
            )),
        }
    };
    let nl = &model.nonlinear;
    let mut out: Vec<Box<dyn NonlinearElement>> = Vec::new();
    // A cubic spring may also sit on a support node (any node with x, y).
    let planar = |loc: &str, field: &str, node: usize| -> Result<[usize; 2]> {
        match (d.get(node, Dof::X), d.get(node, Dof::Y)) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(Error::invalid(
                loc,
                field,
                node,
                "must be a node with lateral DOFs x, y (a shaft node, or a support node)",
            )),
        }
    };
    for c in &nl.cubic_spring {
        let a = planar(&c.location, "node", c.node)?;
        let b = c.link.map(|l| planar(&c.location, "link", l)).transpose()?;
        cubic_springs(c, a, b, &mut out);
    }
    for s in &nl.sfd {
        let xy = lateral(&s.location, s.node)?;
        let tilt = if s.params.l1 != 0.0 {
            match (d.get(s.node, Dof::Rx), d.get(s.node, Dof::Ry)) {
                (Some(rx), Some(ry)) => Some([rx, ry]),
                _ => {
                    return Err(Error::invalid(
                        &s.location,
                        "l1",
                        s.params.l1,
                        "tilt terms need the node's rotations rx, ry",
                    ))
                }
            }
        } else {
            None
        };
        let label = format!("{} (node {})", s.tag, s.node);
        out.push(Box::new(Sfd::new(&label, xy, tilt, s.params.clone())));
    }
    for r in &nl.rub {
        let xy = lateral(&r.location, r.node)?;
        let rz = d.get(r.node, Dof::Rz);
        let rz = match r.torsion {
            None => rz,
            Some(false) => None,
            Some(true) => Some(rz.ok_or_else(|| {
                Error::invalid(
                    &r.location,
                    "torsion",
                    true,
                    "the model has no torsion DOFs ([dofs] torsion = false)",
                )
            })?),
        };
        let label = format!("{} (node {})", r.tag, r.node);
        out.push(Box::new(Rub::new(&label, xy, rz, r.params.clone())));
    }
    for b in &nl.ball_bearing {
        let xy = lateral(&b.location, b.node)?;
        let label = format!("{} (node {})", b.tag, b.node);
        out.push(Box::new(BallBearing::new(&label, xy, b.params.clone())));
    }
    Ok(out)
}

/// One blade-tip rub element per blade of the stages each spec names, on the bladed
/// system `sys`; `tip_radius[s]` is the tip radius R_d + l_b of stage `s`, m.
pub fn build_blade_rubs(
    sys: &BladedSystem,
    tip_radius: &[f64],
    specs: &[BladeRubSpec],
) -> Result<Vec<Box<dyn NonlinearElement>>> {
    if tip_radius.len() != sys.stages.len() {
        return Err(Error::Argument(format!(
            "build_blade_rubs: {} tip radii for {} blade stages",
            tip_radius.len(),
            sys.stages.len()
        )));
    }
    let mut out: Vec<Box<dyn NonlinearElement>> = Vec::new();
    for spec in specs {
        let stages: Vec<usize> = match spec.stage {
            Some(s) if s >= sys.stages.len() => {
                return Err(Error::invalid(
                    &spec.location,
                    "stage",
                    s,
                    format!("the system has {} blade stages", sys.stages.len()),
                ))
            }
            Some(s) => vec![s],
            None => (0..sys.stages.len()).collect(),
        };
        for s in stages {
            let st = &sys.stages[s];
            let rt = tip_radius[s];
            if !(rt.is_finite() && rt > 0.0) {
                return Err(Error::Argument(format!(
                    "build_blade_rubs: tip radius of stage {s} = {rt} must be positive"
                )));
            }
            let mut params = spec.params.clone();
            params.clearance = match spec.gap {
                CasingGap::Clearance(c) => c,
                CasingGap::CasingRadius(r) => r - rt,
            };
            for (b, bl) in st.blades.iter().enumerate() {
                let n = bl.n();
                if n < 2 {
                    return Err(Error::Argument(format!(
                        "build_blade_rubs: {} blade {} has no tip DOF",
                        st.label,
                        b + 1
                    )));
                }
                let tip = BladeTip {
                    dofs: [
                        st.x,
                        st.y,
                        st.phi,
                        sys.blade_offset(s, b) + bl.tip_translation().0,
                    ],
                    hub_angle: st.angles[b],
                    tip_radius: rt,
                    in_plane: st.direction == Direction::InPlane,
                };
                let label = format!("{} ({} blade {})", spec.tag, st.label, b + 1);
                out.push(Box::new(BladeRub::new(&label, tip, params.clone())));
            }
        }
    }
    Ok(out)
}

/// Tip radius R_d + l_b of each blade stage of `model`, in the stage order of
/// `BladedSystem::from_lumped` (the lumped model's row) or `from_model` (`[[blades]]` order).
pub fn stage_tip_radii(model: &Model) -> Vec<f64> {
    match model.lumped.as_ref().and_then(|l| l.blades.as_ref()) {
        Some(row) => vec![row.geometry.root_radius + row.geometry.length],
        None => model
            .blades
            .iter()
            .map(|s| s.row.geometry.root_radius + s.row.geometry.length)
            .collect(),
    }
}

/// The blade rubs of `model` on its bladed system `sys` (see [`build_blade_rubs`]).
pub fn build_model_blade_rubs(
    model: &Model,
    sys: &BladedSystem,
) -> Result<Vec<Box<dyn NonlinearElement>>> {
    build_blade_rubs(sys, &stage_tip_radii(model), &model.nonlinear.blade_rub)
}

/// Lumped-model coordinates (x, y, torsion) of its stations: 1 = bearing station 1,
/// 2 = disk, 3 = bearing station 3 (D = {x1, y1, x2, y2, φ, x3, y3}).
fn lumped_station(loc: &str, node: usize) -> Result<([usize; 2], Option<usize>)> {
    match node {
        1 => Ok(([0, 1], None)),
        2 => Ok(([2, 3], Some(4))),
        3 => Ok(([5, 6], None)),
        _ => Err(Error::invalid(
            loc,
            "node",
            node,
            "in a lumped model: 1 (bearing station 1), 2 (disk) or 3 (bearing station 3)",
        )),
    }
}

/// Every nonlinear element of a lumped model (cubic springs, SFDs, rubs, ball bearings on its
/// stations, and the blade rubs) on its bladed system `sys` (built by `BladedSystem::from_lumped`).
pub fn build_lumped_nonlinear(
    model: &Model,
    sys: &BladedSystem,
) -> Result<Vec<Box<dyn NonlinearElement>>> {
    let nl = &model.nonlinear;
    let mut out: Vec<Box<dyn NonlinearElement>> = Vec::new();
    for c in &nl.cubic_spring {
        let (a, _) = lumped_station(&c.location, c.node)?;
        let b = match c.link {
            Some(l) => Some(lumped_station(&c.location, l)?.0),
            None => None,
        };
        cubic_springs(c, a, b, &mut out);
    }
    for s in &nl.sfd {
        let (xy, _) = lumped_station(&s.location, s.node)?;
        if s.params.l1 != 0.0 {
            return Err(Error::invalid(
                &s.location,
                "l1",
                s.params.l1,
                "0: the lumped model has no tilt coordinates",
            ));
        }
        let label = format!("{} (station {})", s.tag, s.node);
        out.push(Box::new(Sfd::new(&label, xy, None, s.params.clone())));
    }
    for r in &nl.rub {
        let (xy, phi) = lumped_station(&r.location, r.node)?;
        let rz = match r.torsion {
            Some(false) => None,
            Some(true) if phi.is_none() => {
                return Err(Error::invalid(
                    &r.location,
                    "torsion",
                    true,
                    "only the disk (node 2) of a lumped model has a torsion coordinate",
                ))
            }
            _ => phi,
        };
        let label = format!("{} (station {})", r.tag, r.node);
        out.push(Box::new(Rub::new(&label, xy, rz, r.params.clone())));
    }
    for b in &nl.ball_bearing {
        let (xy, _) = lumped_station(&b.location, b.node)?;
        let label = format!("{} (station {})", b.tag, b.node);
        out.push(Box::new(BallBearing::new(&label, xy, b.params.clone())));
    }
    out.extend(build_model_blade_rubs(model, sys)?);
    Ok(out)
}
