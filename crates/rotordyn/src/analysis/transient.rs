//! Transient response: integrates a finite-element rotor (with its nonlinear elements) or a
//! bladed system at constant speed or over a run-up, records the lateral motion of chosen
//! nodes at uniform output times (a whole number of samples per revolution) and
//! post-processes it ([`summarize`]): steady amplitudes, dominant frequencies and orders,
//! once-per-revolution samples, spectra and, for run-ups, a waterfall.

mod hb_start;
mod post;
mod prepare;
mod signals;
mod start;
mod state;

pub use hb_start::HbStart;
pub use post::{
    summarize, AxisSummary, ChannelSignals, ChannelSummary, Dominant, PostOptions, Tracked1x,
    TrackedPeak, TransientPost, TransientSummary,
};
use prepare::{bladed_prepare, fe_prepare};
pub use signals::{Signal, SignalLine, SignalSpec, SignalSummary};
pub use start::{gravity_load, gravity_sag, lumped_sag, Start, StartInfo};
use start::{run_harmonics, start_clock};
pub use state::{DofState, RunState, STATE_FORMAT, STATE_Q_LIMIT};

use std::time::Instant;

use crate::analysis::unbalance::Unbalance;
use crate::assembly::bladed::{BladedSystem, Eccentricity};
use crate::assembly::{Dof, Rotor, RotorSystem};
use crate::elements::nonlinear::NonlinearElement;
use crate::error::{Error, Result};
use crate::integrate::bladed::BladedTransient;
use crate::integrate::{
    DopriOptions, FeOptions, FeTransient, HarmonicForce, HhtOptions, Integrator, OutputSpec,
    SdirkOptions, SecondOrderSystem, SpeedProfile, Stats, TransientResult,
};

/// Integrator of a transient run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Adaptive explicit Dormand–Prince 5(4).
    Dopri(DopriOptions),
    /// Implicit HHT-α with Newton iterations.
    Hht(HhtOptions),
    /// Implicit L-stable 4th-order (E)SDIRK with Newton iterations.
    Sdirk(SdirkOptions),
}

impl Method {
    /// The integrator behind this choice.
    pub fn integrator(&self) -> &dyn Integrator {
        match self {
            Method::Dopri(o) => o,
            Method::Hht(o) => o,
            Method::Sdirk(o) => o,
        }
    }

    /// Integrates `sys` from (t0, q0, v0) over the output times of `spec`.
    pub fn integrate(
        &self,
        sys: &mut dyn SecondOrderSystem,
        t0: f64,
        q0: &[f64],
        v0: &[f64],
        spec: &OutputSpec,
    ) -> Result<TransientResult> {
        self.integrator().integrate(sys, t0, q0, v0, spec)
    }

    /// Absolute displacement tolerance of the step control, m.
    pub fn atol(&self) -> f64 {
        self.integrator().step_control().atol
    }

    /// Short name, `dopri5`, `hht-alpha` or `sdirk`.
    pub fn name(&self) -> &'static str {
        self.integrator().name()
    }
}

/// Options of a transient run.
#[derive(Debug, Clone)]
pub struct TransientOptions {
    /// Rotor speed Ω(t).
    pub speed: SpeedProfile,
    /// Length of the run, s.
    pub duration: f64,
    /// Integrator and its tolerances.
    pub method: Method,
    /// Output samples per revolution at the highest speed of the run (≥ 8).
    pub samples_per_rev: usize,
    /// Unbalances (finite-element rotors; a lumped model carries its disk eccentricity).
    pub unbalances: Vec<Unbalance>,
    /// Harmonic forces on nodes (finite-element rotors, with or without blade rows).
    pub harmonics: Vec<HarmonicForce>,
    /// Gravity along −y (the run starts from the static equilibrium).
    pub gravity: bool,
    /// Nodes whose x, y motion is recorded (empty: the unbalance nodes, else every node).
    pub nodes: Vec<usize>,
    /// Scalar channels beside the orbits: single DOFs, nonlinear element forces.
    pub signals: Vec<SignalSpec>,
    /// The state the run starts from.
    pub start: Start,
}

impl Default for TransientOptions {
    fn default() -> Self {
        TransientOptions {
            speed: SpeedProfile::Constant(0.0),
            duration: 0.0,
            method: Method::Dopri(DopriOptions::default()),
            samples_per_rev: 64,
            unbalances: vec![],
            harmonics: vec![],
            gravity: false,
            nodes: vec![],
            signals: vec![],
            start: Start::Rest,
        }
    }
}

pub use crate::assembly::Channel;

/// Time histories of one run.
#[derive(Debug, Clone)]
pub struct TransientRun {
    /// States of the recorded coordinates at the output times.
    pub result: TransientResult,
    /// The recorded orbits.
    pub channels: Vec<Channel>,
    /// Rotor speed at each output time, rad/s.
    pub speed_rad_s: Vec<f64>,
    /// The speed profile.
    pub profile: SpeedProfile,
    /// Number of coordinates of the integrated system.
    pub n_dofs: usize,
    /// Labels of the nonlinear elements that acted.
    pub nonlinear: Vec<String>,
    /// Wall-clock time of the integration, s.
    pub elapsed_s: f64,
    /// Conditions of the model that make the results questionable (e.g. a free twist).
    pub warnings: Vec<String>,
    /// Scalar channels (single DOFs, element forces) at the output times.
    pub signals: Vec<Signal>,
    /// What the run started from.
    pub start: StartInfo,
    /// The state of every coordinate at the end (written as `final_state.json`; a run
    /// started from it continues this one).
    pub final_state: RunState,
}

/// Warnings for nonlinear elements `nl` that put a torque on the torsion DOFs of `sys` when
/// no `[[drive]]` holds them: the twist is then free, the torque brakes (or drives) the
/// rotor, and it no longer turns at the imposed speed.
pub fn free_twist_warnings(sys: &RotorSystem, nl: &[Box<dyn NonlinearElement>]) -> Vec<String> {
    if !sys.drives().is_empty() {
        return vec![];
    }
    let torsion = sys.torsion_dofs();
    nl.iter()
        .filter(|e| e.dofs().iter().any(|d| torsion.contains(d)))
        .map(|e| {
            format!(
                "nonlinear element '{}' puts a torque on the torsion DOFs of a rotor that no \
                 [[drive]] holds: its twist drifts and the rotor does not keep the imposed \
                 speed; add a [[drive]] (the motor coupling) or switch the element's torsion off",
                e.label()
            )
        })
        .collect()
}

/// Uniform output times: `samples_per_rev` per revolution at the highest speed, ending at or
/// just before `duration` (a whole number of revolutions at constant speed when it is one).
pub fn output_times(
    speed: &SpeedProfile,
    duration: f64,
    samples_per_rev: usize,
) -> Result<Vec<f64>> {
    if !(duration.is_finite() && duration > 0.0) {
        return Err(Error::Argument(format!(
            "transient: duration {duration} s must be a finite number > 0"
        )));
    }
    if samples_per_rev < 8 {
        return Err(Error::Argument(format!(
            "transient: {samples_per_rev} samples per revolution: need at least 8"
        )));
    }
    let top = speed.max_speed(duration);
    if !(top.is_finite() && top > 0.0) {
        return Err(Error::Argument(
            "transient: the rotor speed must be > 0 at some time of the run".into(),
        ));
    }
    let h = 2.0 * std::f64::consts::PI / (top * samples_per_rev as f64);
    // 1e-9 keeps a duration of exactly N revolutions at N × samples_per_rev intervals.
    let n = (duration / h * (1.0 + 1e-9)).floor() as usize;
    if n < 8 {
        return Err(Error::Argument(format!(
            "transient: duration {duration} s is shorter than 8 output samples ({h:.3e} s each)"
        )));
    }
    if n > 50_000_000 {
        return Err(Error::Argument(format!(
            "transient: {n} output samples are too many; shorten the run or lower the samples per revolution"
        )));
    }
    Ok((0..=n).map(|k| k as f64 * h).collect())
}

/// Runs `rotor` with the nonlinear elements of its model; `progress` receives the fraction
/// of the run done.
pub fn run(
    rotor: &Rotor,
    opts: &TransientOptions,
    progress: &crate::analysis::Progress<'_>,
) -> Result<TransientRun> {
    let p = prepare(rotor, None, opts)?;
    finish(p, opts, progress)
}

/// Runs `rotor` with the nonlinear elements `nl` instead of its model's (empty: the linear
/// rotor); the elements act on the coordinates of the integrated system (see
/// [`Rotor::nonlinear_elements`]).
pub fn run_with(
    rotor: &Rotor,
    nl: Vec<Box<dyn NonlinearElement>>,
    opts: &TransientOptions,
    progress: &crate::analysis::Progress<'_>,
) -> Result<TransientRun> {
    let p = prepare(rotor, Some(nl), opts)?;
    finish(p, opts, progress)
}

/// A rotor's system ready to integrate: the second-order system, its start state, the
/// recorded coordinates and what the run reports beside them.
pub struct Prepared<'a> {
    /// The system the integrators see.
    pub sys: Box<dyn SecondOrderSystem + 'a>,
    /// Start displacements (the static sag under gravity, else zero).
    pub q0: Vec<f64>,
    /// Start velocities.
    pub v0: Vec<f64>,
    /// Recorded coordinates (x, y of each channel).
    pub record: Vec<usize>,
    /// The recorded orbits.
    pub channels: Vec<Channel>,
    /// Labels of the nonlinear elements.
    pub nonlinear: Vec<String>,
    /// Warnings about the model (e.g. a free twist).
    pub warnings: Vec<String>,
    /// How the scalar channels come from the recorded columns.
    pub(crate) sources: Vec<signals::Source>,
    /// Copies of the nonlinear elements for the force channels.
    pub(crate) probes: Vec<Box<dyn NonlinearElement>>,
    /// What the run starts from.
    pub start: StartInfo,
}

/// Builds the system of `rotor` for a run with `opts`: its model's nonlinear elements, or
/// `nl` instead when given.
pub fn prepare<'a>(
    rotor: &'a Rotor,
    nl: Option<Vec<Box<dyn NonlinearElement>>>,
    opts: &TransientOptions,
) -> Result<Prepared<'a>> {
    if let Start::Hb(_) = opts.start {
        hb_start::check_applies(rotor, &opts.speed)?;
        if nl.is_some() {
            return Err(Error::Argument(
                "transient: a start from the harmonic-balance orbit needs the model's own \
                 nonlinear elements"
                    .into(),
            ));
        }
    }
    let bladed = rotor.bladed_at(opts.speed.speed(0.0))?;
    let forces = opts.signals.contains(&SignalSpec::Forces);
    let probes = match (&nl, forces) {
        (_, false) => vec![],
        (None, true) => rotor.nonlinear_elements(bladed.as_ref())?,
        (Some(_), true) => {
            return Err(Error::Argument(
                "transient: force channels need the model's own nonlinear elements".into(),
            ))
        }
    };
    let nl = match nl {
        Some(nl) => nl,
        None => rotor.nonlinear_elements(bladed.as_ref())?,
    };
    let mut p = match (rotor, bladed) {
        (Rotor::Fe { sys, .. }, _) => fe_prepare(rotor, sys, nl, opts)?,
        (_, Some(b)) => bladed_prepare(rotor, b, nl, opts)?,
        (_, None) => {
            return Err(Error::Argument(
                "transient: a bladed rotor without a bladed system".into(),
            ))
        }
    };
    let n = p.sys.dim();
    if let Start::State { state, origin } = &opts.start {
        let names: Vec<String> = (0..n).map(|i| p.sys.dof_name(i)).collect();
        state.check(origin, &names)?;
        p.q0 = state.q();
        p.v0 = state.v();
        p.start = StartInfo {
            kind: "state_file".into(),
            file: Some(origin.clone()),
            time_s: state.time_s,
            angle_rad: state.angle_rad,
            hb: None,
        };
    }
    let coord = |node: usize, dof: Dof| -> Result<usize> {
        let c = match rotor {
            Rotor::Fe { sys, .. } => sys.dofs.get(node, dof).ok_or_else(|| {
                Error::Argument(format!(
                    "node {node} has no {} DOF (shaft nodes 0..{}; [dofs] switches groups off)",
                    dof.name(),
                    sys.dofs.n_shaft_nodes().saturating_sub(1)
                ))
            })?,
            _ => rotor.coordinate(node, dof)?,
        };
        if c < n {
            Ok(c)
        } else {
            Err(Error::Argument(format!("coordinate {c} is not integrated")))
        }
    };
    let label = |node: usize| rotor.node_label(node);
    p.sources = signals::sources(&opts.signals, &coord, &label, &probes, &mut p.record)?;
    p.probes = probes;
    Ok(p)
}

/// Integrates a prepared system over the output times of `opts`.
fn finish(
    p: Prepared<'_>,
    opts: &TransientOptions,
    progress: &crate::analysis::Progress<'_>,
) -> Result<TransientRun> {
    let times = output_times(&opts.speed, opts.duration, opts.samples_per_rev)?;
    let Prepared {
        mut sys,
        q0,
        v0,
        record,
        channels,
        nonlinear,
        warnings,
        sources,
        probes,
        start: start_info,
    } = p;
    let start = Instant::now();
    let (mut result, q1, v1) = integrate_chunks(
        sys.as_mut(),
        &q0,
        &v0,
        &times,
        record,
        &opts.method,
        progress,
    )?;
    let profile = opts.speed;
    let (t0, angle0) = start_clock(opts);
    result.set_angles(|t| angle0 + profile.angle(t));
    let signals = signals::evaluate(&sources, &probes, &result, &profile, angle0);
    let t1 = *times.last().expect("output times are not empty");
    let names: Vec<String> = (0..sys.dim()).map(|i| sys.dof_name(i)).collect();
    let final_state = RunState::new(
        t0 + t1,
        angle0 + profile.angle(t1),
        profile.speed(t1),
        &names,
        &q1,
        &v1,
    );
    Ok(TransientRun {
        speed_rad_s: result.times.iter().map(|&t| profile.speed(t)).collect(),
        result,
        channels,
        profile,
        n_dofs: sys.dim(),
        nonlinear,
        elapsed_s: start.elapsed().as_secs_f64(),
        warnings,
        signals,
        start: start_info,
        final_state,
    })
}

/// Integrates in up to 50 chunks of output times (restarting the integrator from the last
/// full state), calling `progress` after each, and keeps the `record` columns.
pub fn integrate_chunked(
    sys: &mut dyn SecondOrderSystem,
    q0: &[f64],
    v0: &[f64],
    times: &[f64],
    record: Vec<usize>,
    method: &Method,
    progress: &crate::analysis::Progress<'_>,
) -> Result<TransientResult> {
    Ok(integrate_chunks(sys, q0, v0, times, record, method, progress)?.0)
}

/// [`integrate_chunked`], also returning the full state (q, v) at the last output time.
fn integrate_chunks(
    sys: &mut dyn SecondOrderSystem,
    q0: &[f64],
    v0: &[f64],
    times: &[f64],
    record: Vec<usize>,
    method: &Method,
    progress: &crate::analysis::Progress<'_>,
) -> Result<(TransientResult, Vec<f64>, Vec<f64>)> {
    let n = sys.dim();
    if let Some(&bad) = record.iter().find(|&&d| d >= n) {
        return Err(Error::Argument(format!(
            "transient: recorded coordinate {bad} does not exist (system has {n})"
        )));
    }
    let t_end = *times
        .last()
        .ok_or_else(|| Error::Argument("transient: no output times".into()))?;
    // Each chunk records every coordinate (its last row restarts the next chunk): at most
    // 2e6 values per chunk.
    let per = times.len().div_ceil(50).min((2_000_000 / n.max(1)).max(1));
    let mut out = TransientResult::new(method.name(), sys, record.clone(), times.len());
    let mut stats = Stats {
        h_min_used: f64::INFINITY,
        ..Default::default()
    };
    let (mut t, mut q, mut v) = (times[0], q0.to_vec(), v0.to_vec());
    for chunk in times.chunks(per) {
        let spec = OutputSpec {
            times: chunk.to_vec(),
            dofs: None,
        };
        let r = method.integrate(&mut *sys, t, &q, &v, &spec)?;
        for k in 0..r.len() {
            out.push_full(r.times[k], r.q_row(k), r.v_row(k));
        }
        let last = r.len() - 1;
        t = r.times[last];
        q.copy_from_slice(r.q_row(last));
        v.copy_from_slice(r.v_row(last));
        let s = r.stats;
        stats.steps += s.steps;
        stats.rejected += s.rejected;
        stats.evaluations += s.evaluations;
        stats.newton_iterations += s.newton_iterations;
        stats.factorizations += s.factorizations;
        stats.newton_failures += s.newton_failures;
        stats.h_min_used = stats.h_min_used.min(s.h_min_used);
        stats.h_max_used = stats.h_max_used.max(s.h_max_used);
        progress(if t_end > 0.0 { t / t_end } else { 1.0 });
    }
    if stats.steps == 0 {
        stats.h_min_used = 0.0;
    }
    out.stats = stats;
    Ok((out, q, v))
}
