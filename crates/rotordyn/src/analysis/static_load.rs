//! Static analysis: deflection, bearing reactions, shear force and bending moment under gravity
//! and given static loads.
//!
//! Solves K q − f_nl(q) = f on the lateral DOFs with the bearing stiffness evaluated at a
//! chosen speed (cross-coupling included as it is) and the model's nonlinear elements (ball
//! bearings, SFDs, rubs, cubic springs) by Newton's method ([`crate::analysis::static_newton`]). Gravity loads are M·a with a = g on every x/y
//! translational DOF (consistent element loads; disks and point masses at their nodes). See
//! docs/theory/static.md for the equations and sign conventions.

use faer::Mat;
use serde::Serialize;

use crate::assembly::{Dof, DofGroup, RotorSystem};
use crate::elements::bearing::BearingCoefficients;
use crate::elements::shaft::shaft_matrices;
use crate::error::{Error, Result};
use crate::linalg::band::BandMatrix;
use crate::model::{BearingKind, Model};

pub use crate::model::loads::{StaticLoad, STANDARD_GRAVITY};
pub use nonlinear::NonlinearForce;

mod nonlinear;

/// Options of [`static_analysis`].
#[derive(Debug, Clone)]
pub struct StaticOptions {
    /// Gravitational acceleration `[gx, gy]`, m/s² (default `[0, −9.80665]`: y is up).
    pub gravity: [f64; 2],
    /// Additional static loads.
    pub loads: Vec<StaticLoad>,
    /// Rotor speed at which the bearing coefficients are evaluated, rad/s.
    pub speed: f64,
    /// Include the model's nonlinear elements (default true; false: linear supports only).
    pub nonlinear: bool,
}

impl Default for StaticOptions {
    fn default() -> Self {
        StaticOptions {
            gravity: [0.0, -STANDARD_GRAVITY],
            loads: vec![],
            speed: 0.0,
            nonlinear: true,
        }
    }
}

/// Displacement of a shaft node.
#[derive(Debug, Clone, Serialize)]
pub struct NodeDeflection {
    /// Node index.
    pub node: usize,
    /// Axial position, m.
    pub z_m: f64,
    /// Displacement along x, m.
    pub x_m: f64,
    /// Displacement along y, m.
    pub y_m: f64,
    /// Rotation about x (rx = −dy/dz), rad.
    pub rx_rad: f64,
    /// Rotation about y (ry = dx/dz), rad.
    pub ry_rad: f64,
}

/// Displacement of a support (pedestal) node.
#[derive(Debug, Clone, Serialize)]
pub struct SupportDeflection {
    /// Node index.
    pub node: usize,
    /// Displacement along x, m.
    pub x_m: f64,
    /// Displacement along y, m.
    pub y_m: f64,
}

/// Force a bearing, seal or support exerts on the node it acts on, −K_b (q − q_link).
#[derive(Debug, Clone, Serialize)]
pub struct BearingReaction {
    /// Bearing label.
    pub tag: String,
    /// Bearing, seal or support.
    pub kind: BearingKind,
    /// Node the bearing acts on.
    pub node: usize,
    /// Node on the other side, or `None` for ground.
    pub link: Option<usize>,
    /// Force along x on `node`, N.
    pub fx_n: f64,
    /// Force along y on `node`, N.
    pub fy_n: f64,
}

/// Shear force and bending moment at one end of a shaft element.
#[derive(Debug, Clone, Serialize)]
pub struct SectionForces {
    /// Shaft element index (model order).
    pub element: usize,
    /// Node at this end.
    pub node: usize,
    /// `"left"` or `"right"` end of the element.
    pub end: &'static str,
    /// Axial position, m.
    pub z_m: f64,
    /// Shear force of the x–z plane, V = dM/dz, N.
    pub shear_x_n: f64,
    /// Shear force of the y–z plane, V = dM/dz, N.
    pub shear_y_n: f64,
    /// Bending moment of the x–z plane, M = EI d(ry)/dz (positive when d²x/dz² > 0), N·m.
    pub moment_x_nm: f64,
    /// Bending moment of the y–z plane, M = −EI d(rx)/dz (positive when d²y/dz² > 0), N·m.
    pub moment_y_nm: f64,
    /// Resultant bending moment √(Mx² + My²), N·m.
    pub moment_nm: f64,
}

/// Where the resultant bending moment is largest.
#[derive(Debug, Clone, Serialize)]
pub struct MaxMoment {
    /// Resultant bending moment, N·m.
    pub moment_nm: f64,
    /// Axial position, m.
    pub z_m: f64,
    /// Node.
    pub node: usize,
}

/// Result of [`static_analysis`].
#[derive(Debug, Clone, Serialize)]
pub struct StaticResult {
    /// Speed at which the bearing coefficients were evaluated, rad/s.
    pub speed_rad_s: f64,
    /// Gravitational acceleration `[gx, gy]`, m/s².
    pub gravity_m_s2: [f64; 2],
    /// Deflection of every shaft node.
    pub nodes: Vec<NodeDeflection>,
    /// Deflection of every support node.
    pub support_nodes: Vec<SupportDeflection>,
    /// Reaction of every bearing, seal and support, in model order.
    pub bearing_reactions: Vec<BearingReaction>,
    /// Shear force and bending moment at both ends of every shaft element, in model order.
    pub shaft_forces: Vec<SectionForces>,
    /// Largest resultant bending moment along the shaft.
    pub max_bending_moment: Option<MaxMoment>,
    /// Weight of everything modelled (shaft, disks, point masses) `[Wx, Wy]`, N.
    pub weight_n: [f64; 2],
    /// Magnitude of the total weight, N.
    pub total_weight_n: f64,
    /// Sum of the given static loads `[Fx, Fy]`, N.
    pub applied_load_n: [f64; 2],
    /// Labels of the nonlinear elements included in the equilibrium.
    pub nonlinear_elements: Vec<String>,
    /// Force of each included nonlinear element on the rotor (ball loads, rub contact, …).
    pub nonlinear_forces: Vec<NonlinearForce>,
    /// Load steps and Newton iterations of the nonlinear solve (`None`: linear, one solve).
    pub newton: Option<NewtonStats>,
    /// Parts of the model left out, and why.
    pub warnings: Vec<String>,
}

/// Effort of the nonlinear static solve.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct NewtonStats {
    /// Load steps of the ramp (1: the full load at once).
    pub load_steps: usize,
    /// Newton iterations over all steps.
    pub iterations: usize,
}

fn arg(msg: String) -> Error {
    Error::Argument(msg)
}

fn check_options(sys: &RotorSystem, model: &Model, o: &StaticOptions) -> Result<()> {
    if !o.gravity.iter().all(|g| g.is_finite()) {
        return Err(arg(format!(
            "static analysis: gravity = {:?}: both components must be finite numbers (m/s²)",
            o.gravity
        )));
    }
    if !o.speed.is_finite() {
        return Err(arg(format!(
            "static analysis: speed = {}: must be a finite number (rad/s)",
            o.speed
        )));
    }
    if !model.dofs.lateral {
        return Err(arg(
            "static analysis needs the lateral DOFs, which the model switched off".into(),
        ));
    }
    for l in &o.loads {
        if ![l.fx, l.fy, l.mx, l.my].iter().all(|v| v.is_finite()) {
            return Err(arg(format!(
                "static load at node {}: force and moment components must be finite",
                l.node
            )));
        }
        if sys.dofs.get(l.node, Dof::X).is_none() {
            return Err(arg(format!(
                "static load: node = {}: must be a shaft node (0..{}) or a support node",
                l.node,
                sys.dofs.n_shaft_nodes().saturating_sub(1)
            )));
        }
        let has_rot = sys.dofs.get(l.node, Dof::Rx).is_some();
        if !has_rot && (l.mx != 0.0 || l.my != 0.0) {
            return Err(arg(format!(
                "static load at node {}: moments are allowed on shaft nodes only",
                l.node
            )));
        }
    }
    Ok(())
}

/// Static deflection, reactions and shaft internal forces of `model` (assembled as `sys`).
pub fn static_analysis(
    model: &Model,
    sys: &RotorSystem,
    opts: &StaticOptions,
) -> Result<StaticResult> {
    check_options(sys, model, opts)?;
    let dofs = &sys.dofs;
    let n = dofs.len();
    let [gx, gy] = opts.gravity;
    // Acceleration field a: g on every translational x/y DOF.
    let mut accel = vec![0.0; n];
    for node in 0..dofs.n_nodes() {
        if let Some(i) = dofs.get(node, Dof::X) {
            accel[i] = gx;
        }
        if let Some(i) = dofs.get(node, Dof::Y) {
            accel[i] = gy;
        }
    }
    // Gravity loads f = M0 a (bearing added mass is fluid inertia, not weight).
    let mut f = vec![0.0; n];
    for (i, fi) in f.iter_mut().enumerate() {
        *fi = (0..n).map(|j| sys.m0[(i, j)] * accel[j]).sum();
    }
    let mut weight = [0.0; 2];
    for node in 0..dofs.n_nodes() {
        for (c, d) in [Dof::X, Dof::Y].into_iter().enumerate() {
            if let Some(i) = dofs.get(node, d) {
                weight[c] += f[i];
            }
        }
    }
    let mut applied = [0.0; 2];
    for l in &opts.loads {
        let node = dofs.node(l.node);
        for (d, v) in [
            (Dof::X, l.fx),
            (Dof::Y, l.fy),
            (Dof::Rx, l.mx),
            (Dof::Ry, l.my),
        ] {
            if let Some(i) = node[d as usize] {
                f[i] += v;
            }
        }
        applied[0] += l.fx;
        applied[1] += l.fy;
    }

    let mut warnings = Vec::new();
    let nl = if opts.nonlinear {
        crate::assembly::nonlinear_build::build_nonlinear(model, sys)?
    } else {
        let n = model.nonlinear.sfd.len()
            + model.nonlinear.rub.len()
            + model.nonlinear.ball_bearing.len()
            + model.nonlinear.cubic_spring.len();
        if n > 0 {
            warnings.push(format!(
                "static analysis: {n} nonlinear element(s) left out as asked (linear supports only)"
            ));
        }
        vec![]
    };
    for b in &model.nonlinear.blade_rub {
        warnings.push(format!(
            "static analysis: blade rub '{}' left out: it acts on blade DOFs, which the static              analysis does not model",
            b.tag
        ));
    }
    let (q, nonlinear_forces, newton) = if nl.is_empty() {
        let q = solve_lateral(sys, opts.speed, &f).map_err(|e| match (e, warnings.first()) {
            (Error::Argument(m), Some(w)) if !opts.nonlinear => {
                Error::Argument(format!("{m}; note: {w}"))
            }
            (e, _) => e,
        })?;
        (q, vec![], None)
    } else {
        let mut p = nonlinear::LateralStatic::new(sys, opts.speed, &f, &nl);
        let setup = p.setup();
        let q0 = vec![0.0; p.dim_lateral()];
        let sol = crate::analysis::static_newton::solve_static(
            &mut p,
            &q0,
            &setup,
            "static analysis: nonlinear equilibrium",
        )?;
        let forces = p.forces(&sol.q);
        let stats = NewtonStats {
            load_steps: sol.load_steps,
            iterations: sol.iterations,
        };
        (p.global(&sol.q), forces, Some(stats))
    };

    let at = |node: usize, d: Dof| dofs.get(node, d).map_or(0.0, |i| q[i] + 0.0);
    let nodes = (0..dofs.n_shaft_nodes())
        .map(|node| NodeDeflection {
            node,
            z_m: dofs.node_z[node],
            x_m: at(node, Dof::X),
            y_m: at(node, Dof::Y),
            rx_rad: at(node, Dof::Rx),
            ry_rad: at(node, Dof::Ry),
        })
        .collect();
    let support_nodes = model
        .support_nodes()
        .into_iter()
        .map(|node| SupportDeflection {
            node,
            x_m: at(node, Dof::X),
            y_m: at(node, Dof::Y),
        })
        .collect();
    let bearing_reactions = model
        .bearings
        .iter()
        .map(|b| {
            let k = BearingCoefficients::of(b, opts.speed).k;
            let mut d = [at(b.node, Dof::X), at(b.node, Dof::Y)];
            if let Some(l) = b.link {
                d[0] -= at(l, Dof::X);
                d[1] -= at(l, Dof::Y);
            }
            BearingReaction {
                tag: b.tag.clone(),
                kind: b.kind,
                node: b.node,
                link: b.link,
                fx_n: 0.0 - (k[0] * d[0] + k[1] * d[1]),
                fy_n: 0.0 - (k[2] * d[0] + k[3] * d[1]),
            }
        })
        .collect();
    let shaft_forces = section_forces(model, sys, &q, opts.gravity);
    let max_bending_moment = shaft_forces
        .iter()
        .max_by(|a, b| a.moment_nm.total_cmp(&b.moment_nm))
        .map(|s| MaxMoment {
            moment_nm: s.moment_nm,
            z_m: s.z_m,
            node: s.node,
        });
    Ok(StaticResult {
        speed_rad_s: opts.speed,
        gravity_m_s2: opts.gravity,
        nodes,
        support_nodes,
        bearing_reactions,
        shaft_forces,
        max_bending_moment,
        weight_n: weight,
        total_weight_n: weight[0].hypot(weight[1]),
        applied_load_n: applied,
        nonlinear_elements: nl.iter().map(|e| e.label().to_string()).collect(),
        nonlinear_forces,
        newton,
        warnings,
    })
}

/// Solves K q = f restricted to the lateral DOFs (other entries of q are zero).
fn solve_lateral(sys: &RotorSystem, speed: f64, f: &[f64]) -> Result<Vec<f64>> {
    let lat: Vec<usize> = sys.dofs.group_indices(DofGroup::Lateral);
    let nl = lat.len();
    let k = sys.matrices_at(speed).k;
    let singular = || {
        arg(
            "static analysis: the lateral stiffness matrix is singular — the rotor is not \
             supported against rigid-body motion (add bearings or supports, with nonzero \
             stiffness at the analysis speed, in both directions and at two axial positions \
             or one with a moment restraint)"
                .into(),
        )
    };
    // Diagonal scaling D^{-1/2} K D^{-1/2} so that the singularity test is unit-free.
    let mut scale = vec![0.0; nl];
    for (a, &i) in lat.iter().enumerate() {
        let d = k[(i, i)];
        if !(d.is_finite() && d > 0.0) {
            return Err(singular());
        }
        scale[a] = 1.0 / d.sqrt();
    }
    let ks = Mat::<f64>::from_fn(nl, nl, |a, b| k[(lat[a], lat[b])] * scale[a] * scale[b]);
    let band = BandMatrix::from_dense(&ks)?;
    let lu = band.lu().map_err(|_| singular())?;
    // Inverse iteration on the scaled matrix: growth 1/|λ_min| beyond 1e12 means the stiffness
    // is singular up to round-off (a free rigid-body motion); a real support softer than 1e-12
    // of the shaft's own stiffness would be meaningless for a static analysis anyway.
    let mut x: Vec<f64> = (0..nl)
        .map(|i| 1.0 + 0.37 * ((i * 7919) % 13) as f64)
        .collect();
    let mut growth = 0.0;
    for _ in 0..3 {
        let nx = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        x.iter_mut().for_each(|v| *v /= nx);
        lu.solve_in_place(&mut x);
        growth = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if !growth.is_finite() {
            break;
        }
    }
    if !(growth.is_finite() && growth < 1e12) {
        return Err(singular());
    }
    let mut rhs: Vec<f64> = lat
        .iter()
        .enumerate()
        .map(|(a, &i)| f[i] * scale[a])
        .collect();
    lu.solve_in_place(&mut rhs);
    let mut q = vec![0.0; f.len()];
    for (a, &i) in lat.iter().enumerate() {
        q[i] = rhs[a] * scale[a];
    }
    Ok(q)
}

/// Element end forces f_e = K_e q_e − M_e a_e turned into shear and moment at both ends.
fn section_forces(model: &Model, sys: &RotorSystem, q: &[f64], g: [f64; 2]) -> Vec<SectionForces> {
    let dofs = &sys.dofs;
    let mut out = Vec::with_capacity(2 * model.shaft.len());
    for (ie, e) in model.shaft.iter().enumerate() {
        let em = shaft_matrices(e);
        let idx = dofs.element(e.node, e.node + 1);
        let qe: Vec<f64> = idx.iter().map(|i| i.map_or(0.0, |i| q[i])).collect();
        let mut ae = [0.0; 12];
        ae[0] = g[0];
        ae[6] = g[0];
        ae[1] = g[1];
        ae[7] = g[1];
        // Force/couple the nodes exert on the element, local order.
        let fe: Vec<f64> = (0..12)
            .map(|a| {
                (0..12)
                    .map(|b| em.k[a][b] * qe[b] - em.m[a][b] * ae[b])
                    .sum()
            })
            .collect();
        // Per plane (w1, θ1, w2, θ2): x–z is (u, ry); y–z is (v, −rx).
        let px = [fe[0], fe[4], fe[6], fe[10]];
        let py = [fe[1], -fe[3], fe[7], -fe[9]];
        for (end, node, z, s) in [
            ("left", e.node, dofs.node_z[e.node], 1.0),
            ("right", e.node + 1, dofs.node_z[e.node + 1], -1.0),
        ] {
            // Left end: V = F_w1, M = −F_θ1; right end: V = −F_w2, M = F_θ2.
            let (iw, it) = if end == "left" { (0, 1) } else { (2, 3) };
            // (+ 0.0 turns −0 into 0 for printing.)
            let (vx, mx) = (s * px[iw] + 0.0, -s * px[it] + 0.0);
            let (vy, my) = (s * py[iw] + 0.0, -s * py[it] + 0.0);
            out.push(SectionForces {
                element: ie,
                node,
                end,
                z_m: z,
                shear_x_n: vx,
                shear_y_n: vy,
                moment_x_nm: mx,
                moment_y_nm: my,
                moment_nm: mx.hypot(my),
            });
        }
    }
    out
}
