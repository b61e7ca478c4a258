//! The finite-element rotor ([`RotorSystem`] and its nonlinear elements) as an [`HbSystem`].
//!
//! Only the DOFs coupled to the forced DOFs and to the nonlinear elements' DOFs are kept
//! (lateral ones on a rotor without torsional elements), numbered in global order, so free
//! torsion or axial rigid-body motions that nothing excites do not make the dynamic
//! stiffness singular at harmonic 0. M, C, G and K are banded once; the bearings are stamped
//! at each speed.

use faer::{c64, Mat};

use super::system::{Excitation, HbSystem, LinearMatrices, OrbitPoint};
use crate::analysis::unbalance::{DynamicStiffness, Unbalance};
use crate::assembly::{Dof, RotorSystem};
use crate::elements::bearing::{stamp, BearingCoefficients};
use crate::elements::nonlinear::NonlinearElement;
use crate::error::{Error, Result};
use crate::linalg::band::{bandwidths, BandMatrix};
use crate::linalg::eig::submatrix;
use crate::model::Bearing;

/// A harmonic force A cos(r Ω t + φ) at order r of the speed on one DOF of a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HbForce {
    /// Node.
    pub node: usize,
    /// DOF of the node (force for x, y, z; moment for rx, ry, rz).
    pub dof: Dof,
    /// Amplitude A (0-peak), N or N·m.
    pub amplitude: f64,
    /// Order r: the force turns at r times the rotor speed (r·ν must be a whole number ≤ H).
    pub order: f64,
    /// Phase φ, degrees.
    pub phase_deg: f64,
}

/// External forces on a finite-element rotor for the harmonic balance.
#[derive(Debug, Clone, Default)]
pub struct FeExcitation {
    /// Unbalances (same convention as [`crate::analysis::unbalance`]).
    pub unbalances: Vec<Unbalance>,
    /// Gravity along −y ([`crate::analysis::static_load::STANDARD_GRAVITY`]), harmonic 0.
    pub gravity: bool,
    /// Harmonic forces at orders of the speed.
    pub forces: Vec<HbForce>,
}

/// A bearing on the kept coordinates.
#[derive(Debug, Clone)]
struct Stamped {
    node: [usize; 2],
    link: Option<[usize; 2]>,
    bearing: Bearing,
}

/// The finite-element rotor with its nonlinear elements and forces.
#[derive(Debug)]
pub struct FeHb {
    /// Kept global DOFs (sorted); coordinate i is global DOF `keep[i]`.
    keep: Vec<usize>,
    /// Global DOF → coordinate (usize::MAX when dropped).
    local: Vec<usize>,
    m0: BandMatrix<f64>,
    c0: BandMatrix<f64>,
    k0: BandMatrix<f64>,
    g: BandMatrix<f64>,
    /// Stiffness per Ω² (flexible disks), if any.
    k2: Option<BandMatrix<f64>>,
    bearings: Vec<Stamped>,
    nl: Vec<Box<dyn NonlinearElement>>,
    unbalances: Vec<([usize; 2], f64, f64, usize)>,
    gravity: Vec<(usize, f64)>,
    forces: Vec<(usize, HbForce)>,
    orbits: Vec<OrbitPoint>,
}

fn lateral(sys: &RotorSystem, node: usize, what: &str) -> Result<[usize; 2]> {
    match (sys.dofs.get(node, Dof::X), sys.dofs.get(node, Dof::Y)) {
        (Some(x), Some(y)) => Ok([x, y]),
        _ => Err(Error::Argument(format!(
            "harmonic balance: {what} at node {node}: the node has no lateral DOFs (nodes 0..{} of the model; support nodes follow)",
            sys.dofs.n_nodes().saturating_sub(1)
        ))),
    }
}

impl FeHb {
    /// The rotor `sys` with nonlinear elements `nl` (built on `sys`, e.g. by
    /// [`crate::assembly::nonlinear_build::build_nonlinear`]) and forces `exc`; orbits are
    /// reported at `nodes` (empty: the nodes of the nonlinear elements and unbalances).
    pub fn new(
        sys: &RotorSystem,
        nl: Vec<Box<dyn NonlinearElement>>,
        exc: &FeExcitation,
        nodes: &[usize],
    ) -> Result<FeHb> {
        let n = sys.n();
        let mut seeds: Vec<usize> = Vec::new();
        for e in &nl {
            if let Some(&bad) = e.dofs().iter().find(|&&d| d >= n) {
                return Err(Error::Argument(format!(
                    "harmonic balance: nonlinear element '{}' acts on DOF {bad}; the rotor has {n}",
                    e.label()
                )));
            }
            seeds.extend_from_slice(e.dofs());
        }
        let mut unbalances = Vec::new();
        for u in &exc.unbalances {
            let d = lateral(sys, u.node, "unbalance")?;
            if !(u.magnitude_kg_m.is_finite() && u.magnitude_kg_m >= 0.0 && u.phase_deg.is_finite())
            {
                return Err(Error::Argument(format!(
                    "harmonic balance: unbalance at node {}: magnitude {} kg·m must be finite and ≥ 0, phase {}° finite",
                    u.node, u.magnitude_kg_m, u.phase_deg
                )));
            }
            seeds.extend(d);
            unbalances.push((d, u.magnitude_kg_m, u.phase_deg.to_radians(), u.node));
        }
        let mut forces = Vec::new();
        for f in &exc.forces {
            let i = sys.dofs.get(f.node, f.dof).ok_or_else(|| {
                Error::Argument(format!(
                    "harmonic balance: force at node {} {}: the node has no such DOF",
                    f.node,
                    f.dof.name()
                ))
            })?;
            if !(f.amplitude.is_finite()
                && f.order.is_finite()
                && f.order >= 0.0
                && f.phase_deg.is_finite())
            {
                return Err(Error::Argument(format!(
                    "harmonic balance: force at node {} {}: amplitude {}, order {} (≥ 0) and phase {} must be finite",
                    f.node,
                    f.dof.name(),
                    f.amplitude,
                    f.order,
                    f.phase_deg
                )));
            }
            seeds.push(i);
            forces.push((i, *f));
        }
        let mut weight = Vec::new();
        if exc.gravity {
            let g = crate::analysis::static_load::STANDARD_GRAVITY;
            let ys: Vec<usize> = (0..sys.dofs.n_nodes())
                .filter_map(|node| sys.dofs.get(node, Dof::Y))
                .collect();
            for i in 0..n {
                let w: f64 = ys.iter().map(|&j| sys.m0[(i, j)]).sum();
                if w != 0.0 {
                    weight.push((i, -g * w));
                    seeds.push(i);
                }
            }
        }
        let mut report: Vec<usize> = nodes.to_vec();
        if report.is_empty() {
            for e in &nl {
                for &d in e.dofs() {
                    if let Some((node, Dof::X | Dof::Y)) = sys.dofs.describe(d) {
                        report.push(node);
                    }
                }
            }
            report.extend(exc.unbalances.iter().map(|u| u.node));
            report.sort_unstable();
            report.dedup();
        }
        let mut orbit_dofs = Vec::new();
        for &node in &report {
            let d = lateral(sys, node, "orbit")?;
            seeds.extend(d);
            orbit_dofs.push((node, d));
        }
        if seeds.is_empty() {
            return Err(Error::Argument(
                "harmonic balance: nothing acts on the rotor (no nonlinear element, unbalance, force or gravity)".into(),
            ));
        }
        seeds.sort_unstable();
        seeds.dedup();
        let keep = DynamicStiffness::coupled_to(sys, &seeds)?;
        let mut local = vec![usize::MAX; n];
        for (i, &g) in keep.iter().enumerate() {
            local[g] = i;
        }
        let sub = |a: &Mat<f64>| submatrix(a, &keep);
        let (m0, c0, k0, g) = (sub(&sys.m0), sub(&sys.c0), sub(&sys.k0), sub(&sys.g));
        let k2 = sys.has_spin_stiffness().then(|| sub(&sys.k2));
        let (mut kl, mut ku) = (0usize, 0usize);
        for a in [&m0, &c0, &k0, &g].into_iter().chain(k2.as_ref()) {
            let (l, u) = bandwidths(a);
            kl = kl.max(l);
            ku = ku.max(u);
        }
        let mut bearings = Vec::new();
        for b in sys.bearing_models() {
            let node = lateral(sys, b.node, &format!("bearing '{}'", b.tag))?;
            let link = match b.link {
                Some(l) => Some(lateral(sys, l, &format!("bearing '{}' link", b.tag))?),
                None => None,
            };
            let all: Vec<usize> = node.iter().chain(link.iter().flatten()).copied().collect();
            let mapped: Vec<usize> = all.iter().map(|&d| local[d]).collect();
            if mapped.iter().all(|&d| d == usize::MAX) {
                continue;
            }
            let lo = *mapped.iter().min().expect("two DOFs");
            let hi = *mapped.iter().max().expect("two DOFs");
            kl = kl.max(hi - lo);
            ku = ku.max(hi - lo);
            bearings.push(Stamped {
                node: [mapped[0], mapped[1]],
                link: link.map(|_| [mapped[2], mapped[3]]),
                bearing: b.clone(),
            });
        }
        let band = |a: &Mat<f64>| BandMatrix::from_dense_with(a, kl, ku);
        // An orbit is named after the element whose first DOF is the node's x, if any.
        let label_of = |node: usize| -> String {
            nl.iter()
                .find(|e| {
                    e.dofs().first().is_some_and(
                        |&d| matches!(sys.dofs.describe(d), Some((nd, Dof::X)) if nd == node),
                    )
                })
                .map_or(format!("node {node}"), |e| e.label().to_string())
        };
        let orbits = orbit_dofs
            .iter()
            .map(|&(node, [x, y])| OrbitPoint {
                node,
                label: label_of(node),
                x: local[x],
                y: local[y],
            })
            .collect();
        Ok(FeHb {
            m0: band(&m0)?,
            c0: band(&c0)?,
            k0: band(&k0)?,
            g: band(&g)?,
            k2: k2.as_ref().map(band).transpose()?,
            keep,
            bearings,
            unbalances: unbalances
                .into_iter()
                .map(|([x, y], u, p, node)| ([local[x], local[y]], u, p, node))
                .collect(),
            gravity: weight.into_iter().map(|(i, w)| (local[i], w)).collect(),
            forces: forces.into_iter().map(|(i, f)| (local[i], f)).collect(),
            local,
            nl,
            orbits,
        })
    }

    /// The kept global DOFs: coordinate i of this system is global DOF `kept()[i]`.
    pub fn kept(&self) -> &[usize] {
        &self.keep
    }
}

impl HbSystem for FeHb {
    fn dim(&self) -> usize {
        self.keep.len()
    }

    fn linear(&self, speed: f64) -> Result<LinearMatrices> {
        if !speed.is_finite() {
            return Err(Error::Argument(format!(
                "harmonic balance: speed {speed} rad/s must be finite"
            )));
        }
        let (mut m, mut c, mut k) = (self.m0.clone(), self.c0.clone(), self.k0.clone());
        c.add_scaled(speed, &self.g);
        if let Some(k2) = &self.k2 {
            k.add_scaled(speed * speed, k2);
        }
        for s in &self.bearings {
            let bc = BearingCoefficients::of(&s.bearing, speed);
            stamp(&bc.k, s.node, s.link, &mut |i, j, v| k.add(i, j, v));
            stamp(&bc.c, s.node, s.link, &mut |i, j, v| c.add(i, j, v));
            stamp(&bc.m, s.node, s.link, &mut |i, j, v| m.add(i, j, v));
        }
        Ok(LinearMatrices { m, d: c, k })
    }

    fn nonlinear(&self) -> &[Box<dyn NonlinearElement>] {
        &self.nl
    }

    fn coordinate(&self, dof: usize) -> Option<usize> {
        self.local.get(dof).copied().filter(|&i| i != usize::MAX)
    }

    fn excitations(&self, speed: f64) -> Result<Vec<Excitation>> {
        let mut out = Vec::new();
        for &([x, y], u, phase, node) in &self.unbalances {
            let a = c64::from_polar(u * speed * speed, phase);
            out.push(Excitation {
                order: 1.0,
                values: vec![(x, a), (y, c64::new(0.0, -1.0) * a)],
                label: format!("unbalance at node {node}"),
            });
        }
        if !self.gravity.is_empty() {
            out.push(Excitation {
                order: 0.0,
                values: self
                    .gravity
                    .iter()
                    .map(|&(i, w)| (i, c64::new(w, 0.0)))
                    .collect(),
                label: "gravity".into(),
            });
        }
        for &(i, f) in &self.forces {
            out.push(Excitation {
                order: f.order,
                values: vec![(i, c64::from_polar(f.amplitude, f.phase_deg.to_radians()))],
                label: format!("force at node {} {}", f.node, f.dof.name()),
            });
        }
        Ok(out)
    }

    fn orbit_points(&self) -> Vec<OrbitPoint> {
        self.orbits.clone()
    }
}
