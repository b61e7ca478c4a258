//! The system of a rotor for a run: the finite-element transient or the bladed one, with
//! its recorded coordinates, start state and warnings.

#[allow(clippy::wildcard_imports)]
use super::*;

/// The recorded nodes: asked for, else the unbalance nodes (finite-element rotors), else the
/// rotor's default nodes.
fn recorded_nodes(rotor: &Rotor, opts: &TransientOptions, unbalance_default: bool) -> Vec<usize> {
    if !opts.nodes.is_empty() {
        return opts.nodes.clone();
    }
    if unbalance_default {
        let mut nodes: Vec<usize> = opts.unbalances.iter().map(|u| u.node).collect();
        nodes.dedup();
        if !nodes.is_empty() {
            return nodes;
        }
    }
    rotor.default_nodes()
}

pub(super) fn fe_prepare<'a>(
    rotor: &Rotor,
    sys: &'a RotorSystem,
    nl: Vec<Box<dyn NonlinearElement>>,
    opts: &TransientOptions,
) -> Result<Prepared<'a>> {
    let labels: Vec<String> = nl.iter().map(|e| e.label().to_string()).collect();
    let mut warnings = free_twist_warnings(sys, &nl);
    let (w0, w1) = (opts.speed.speed(0.0), opts.speed.speed(opts.duration));
    warnings.extend(sys.table_warnings(w0.min(w1), w0.max(w1)));
    let fo = FeOptions {
        speed: opts.speed,
        unbalances: opts.unbalances.clone(),
        gravity: opts
            .gravity
            .then_some([0.0, -crate::analysis::static_load::STANDARD_GRAVITY]),
        harmonics: run_harmonics(opts),
    };
    let mut fe = FeTransient::new(sys, &fo, nl)?;
    fe.set_start_angle(start_clock(opts).1);
    let mut record = vec![];
    let mut channels = vec![];
    for node in recorded_nodes(rotor, opts, true) {
        let channel = rotor
            .channel(node, record.len())
            .map_err(|e| Error::Argument(format!("transient: {e}")))?;
        match (fe.index_of(node, Dof::X), fe.index_of(node, Dof::Y)) {
            (Some(x), Some(y)) => {
                channels.push(channel);
                record.extend([x, y]);
            }
            _ => {
                return Err(Error::Argument(format!(
                    "transient: node {node} has no lateral (x, y) DOFs in the integrated system"
                )))
            }
        }
    }
    let n = fe.dim();
    let mut v0 = vec![0.0; n];
    let mut start = StartInfo::of("rest");
    let mut q0 = match opts.start {
        Start::Rest if opts.gravity => {
            start = StartInfo::of("static_sag");
            fe.static_equilibrium(0.0, &v0)?
        }
        _ => v0.clone(),
    };
    if let Start::Hb(hbo) = &opts.start {
        let w = hb_start::check_applies(rotor, &opts.speed)?;
        let nodes = recorded_nodes(rotor, opts, true);
        let (st, info) = hb_start::hb_state(
            sys,
            rotor.nonlinear_elements(None)?,
            w,
            &opts.unbalances,
            opts.gravity,
            &opts.harmonics,
            &nodes,
            hbo,
        )?;
        for (g, q, v) in st {
            if let Some(i) = sys.dofs.describe(g).and_then(|(nd, d)| fe.index_of(nd, d)) {
                q0[i] = q;
                v0[i] = v;
            }
        }
        start = StartInfo {
            hb: Some(info),
            ..StartInfo::of("harmonic_balance")
        };
    }
    Ok(Prepared {
        sys: Box::new(fe),
        q0,
        v0,
        record,
        channels,
        nonlinear: labels,
        warnings,
        sources: vec![],
        probes: vec![],
        start,
    })
}

/// Runs a bladed system `bsys` of `rotor` (the paper's lumped model or blade rows on a
/// finite-element rotor); recorded nodes are lumped stations 1–3 or shaft nodes.
pub(super) fn bladed_prepare<'a>(
    rotor: &Rotor,
    bsys: BladedSystem,
    nl: Vec<Box<dyn NonlinearElement>>,
    opts: &TransientOptions,
) -> Result<Prepared<'a>> {
    let mut bsys = bsys;
    let fe = rotor.fe();
    match fe {
        None if !opts.unbalances.is_empty() => {
            return Err(Error::Argument(
                "transient: unbalances of the lumped model come from its disk eccentricity `e`; \
                 --unbalance applies to finite-element rotors"
                    .into(),
            ))
        }
        None => {}
        Some(sys) => add_unbalances(&mut bsys, sys, &opts.unbalances)?,
    }
    if let Some(sys) = fe {
        crate::integrate::fe_system::check_run_up(sys, &opts.speed)?;
    }
    let labels: Vec<String> = nl.iter().map(|e| e.label().to_string()).collect();
    let warnings = fe
        .map(|sys| free_twist_warnings(sys, &nl))
        .unwrap_or_default();
    let mut record = vec![];
    let mut channels = vec![];
    for node in recorded_nodes(rotor, opts, false) {
        let channel = rotor
            .channel(node, record.len())
            .map_err(|e| Error::Argument(format!("transient: {e}")))?;
        record.extend([
            rotor.coordinate(node, Dof::X)?,
            rotor.coordinate(node, Dof::Y)?,
        ]);
        channels.push(channel);
    }
    let mut q0 = vec![0.0; bsys.n()];
    let mut start = StartInfo::of("rest");
    match (fe, opts.gravity) {
        (Some(sys), true) => {
            bsys.add_gravity(sys, crate::analysis::static_load::STANDARD_GRAVITY)?;
            let (w, al) = (opts.speed.speed(0.0), opts.speed.accel(0.0));
            // From the static sag when the rotor is supported linearly, else from rest.
            if let Some(q) = gravity_sag(&bsys, sys, w, al) {
                q0 = q;
                start = StartInfo::of("static_sag");
            }
        }
        (None, true) => {
            return Err(Error::Argument(
                "transient: the lumped model's gravity is its own `gravity` field in [lumped]; \
                 --gravity applies to finite-element rotors"
                    .into(),
            ))
        }
        (None, false) if matches!(opts.start, Start::Rest) => {
            // The lumped model's own gravity: from its linear static sag, as a bladed
            // finite-element rotor starts (the dampers carry no load at rest).
            let (w, al) = (opts.speed.speed(0.0), opts.speed.accel(0.0));
            if let Some(q) = lumped_sag(&bsys, 0.0, w, al) {
                q0 = q;
                start = StartInfo::of("static_sag");
            }
        }
        _ => {}
    }
    let forces = bladed_harmonics(rotor, &run_harmonics(opts))?;
    let mut bt = BladedTransient::new(bsys, opts.speed, nl)?;
    bt.add_harmonic_forces(&forces)?;
    bt.set_start_angle(start_clock(opts).1);
    let v0 = vec![0.0; bt.dim()];
    Ok(Prepared {
        sys: Box::new(bt),
        q0,
        v0,
        record,
        channels,
        nonlinear: labels,
        warnings,
        sources: vec![],
        probes: vec![],
        start,
    })
}

/// Harmonic forces on the rotor coordinates of a bladed system (shaft nodes, or lumped
/// stations 1–3: x, y; rz at station 2, the disk).
fn bladed_harmonics(
    rotor: &Rotor,
    forces: &[HarmonicForce],
) -> Result<Vec<(usize, f64, f64, f64)>> {
    forces
        .iter()
        .map(|h| {
            let i = rotor.coordinate(h.node, h.dof).map_err(|e| {
                Error::Argument(format!(
                    "transient: harmonic force on node {} {}: {e}",
                    h.node,
                    h.dof.name()
                ))
            })?;
            Ok((i, h.amplitude, h.frequency_rad_s, h.phase_deg.to_radians()))
        })
        .collect()
}

/// Unbalances on a bladed finite-element rotor as eccentric masses on their nodes (x, y and
/// torsion rz: the rotating mass couples to the twist as the paper's disk eccentricity does).
fn add_unbalances(bsys: &mut BladedSystem, sys: &RotorSystem, unb: &[Unbalance]) -> Result<()> {
    for u in unb {
        let get = |d: Dof| {
            sys.dofs.get(u.node, d).ok_or_else(|| {
                Error::Argument(format!(
                    "transient: unbalance at node {}: the node has no {} DOF (a bladed rotor's \
                     unbalance needs its x, y and torsion rz; shaft nodes 0..{})",
                    u.node,
                    d.name(),
                    sys.dofs.n_shaft_nodes().saturating_sub(1)
                ))
            })
        };
        if !(u.magnitude_kg_m.is_finite() && u.phase_deg.is_finite()) {
            return Err(Error::Argument(format!(
                "transient: unbalance at node {}: magnitude {} kg·m and phase {}° must be finite",
                u.node, u.magnitude_kg_m, u.phase_deg
            )));
        }
        bsys.eccentricities.push(Eccentricity {
            x: get(Dof::X)?,
            y: get(Dof::Y)?,
            phi: get(Dof::Rz)?,
            me: u.magnitude_kg_m,
            // m·e² is unknown from m·e alone and negligible beside the disk's inertia.
            me2: 0.0,
            phase: u.phase_deg.to_radians(),
        });
    }
    Ok(())
}
