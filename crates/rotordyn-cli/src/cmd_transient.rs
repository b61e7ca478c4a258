//! `rotordyn transient`: time integration at constant speed or over a run-up, with the
//! model's nonlinear elements; steady amplitudes, spectra, orbits, Poincaré samples, waterfall.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use rotordyn::analysis::transient::{
    self, summarize, Method, PostOptions, SignalSpec, TransientOptions, TransientRun,
};
use rotordyn::assembly::Rotor;
use rotordyn::integrate::{DopriOptions, HhtOptions, SdirkOptions, SpeedProfile, StepControl};
use rotordyn::output::transient_out;
use rotordyn::units;

use crate::io::{out_dir, print_json};
use crate::parse::parse_seconds;
use crate::OutputArgs;

/// Arguments of `rotordyn transient`.
#[derive(clap::Args)]
pub struct TransientArgs {
    /// Model file (native or ROSS; finite-element, bladed or lumped).
    model: PathBuf,
    /// Constant rotor speed (rpm by default; suffixes rpm, rad/s, hz).
    #[arg(long, conflicts_with_all = ["run_up", "profile"])]
    speed: Option<String>,
    /// Linear run-up (or coast-down) FROM:TO over --duration (a unit on either end alone applies to the other).
    #[arg(long, value_name = "FROM:TO", conflicts_with = "profile")]
    run_up: Option<String>,
    /// Piecewise speed profile of ramps and holds, e.g. 0:3000rpm@10s,hold@5s,3000:1000rpm@8s
    /// (FROM:TO@TIME, TO@TIME from the previous end, hold@TIME); the run lasts the profile
    /// unless --duration says otherwise (the last speed is then held).
    #[arg(long, value_name = "SEGMENTS")]
    profile: Option<String>,
    /// Start from a state file (the final_state.json a run writes with --out): positions and
    /// velocities of every coordinate, time and rotor angle, so the run continues that one.
    #[arg(long, value_name = "FILE", conflicts_with = "from_hb")]
    initial: Option<PathBuf>,
    /// Start on the harmonic-balance periodic orbit at the run's constant --speed, at t = 0
    /// of the orbit (finite-element rotors without blade rows).
    #[arg(long)]
    from_hb: bool,
    /// Harmonics of the --from-hb orbit, 1 to 64.
    #[arg(long, default_value_t = 8, value_parser = crate::parse::count_in::<1, 64>, requires = "from_hb")]
    hb_harmonics: usize,
    /// Length of the run in seconds, e.g. 2s, 500ms or 2.
    #[arg(long, conflicts_with = "revs")]
    duration: Option<String>,
    /// Length of the run in revolutions (constant speed only).
    #[arg(long)]
    revs: Option<f64>,
    /// Integrator: dopri (adaptive explicit Dormand–Prince 5(4)), hht (implicit HHT-α),
    /// sdirk (implicit L-stable 4th-order ESDIRK), or auto: hht for bladed and lumped models
    /// and rotors with flexible disks (stiff blade and disk ring modes), dopri otherwise.
    #[arg(long, default_value = "auto")]
    method: String,
    /// Relative tolerance of the step-size control.
    #[arg(long, default_value_t = 1e-6)]
    rtol: f64,
    /// Absolute tolerance on displacements, m (velocities get 1000 × this per second).
    /// Default: 1e-9 m, or 1e-6 × the smallest clearance of the model's nonlinear elements
    /// when that is smaller; the value used is reported with the results.
    #[arg(long)]
    atol: Option<f64>,
    /// Fixed integration step (seconds, e.g. 1e-5 or 10us): no error control.
    #[arg(long, conflicts_with = "steps")]
    dt: Option<String>,
    /// Fixed number of integration steps over the run (step = duration / N), 1 to 1e9.
    #[arg(long, value_parser = crate::parse::count_in::<1, 1_000_000_000>)]
    steps: Option<usize>,
    /// HHT-α numerical dissipation α ∈ [−1/3, 0].
    #[arg(long, default_value_t = -0.05, allow_negative_numbers = true)]
    alpha: f64,
    /// HHT-α with lagged nonlinear forces (ROSS's scheme): each step's nonlinear forces from
    /// the state at its start, one linear solve per step; first order in the step (FE models).
    #[arg(long)]
    lagged_force: bool,
    /// Unbalance NODE:MAGNITUDE[:PHASE_DEG], magnitude in kg·m or with a unit (100g·mm, 0.5oz·in) (repeatable; phase from x toward y).
    #[arg(long = "unbalance", value_name = "NODE:KGM:DEG")]
    unbalances: Vec<String>,
    /// Harmonic force NODE:DOF:AMPLITUDE:FREQUENCY[:PHASE_DEG], F = A cos(ωt + φ), A 0-peak in
    /// N (N·m on rx, ry, rz), frequency with a unit: 25hz, 157rad/s, 1500rpm (repeatable).
    #[arg(long = "force", value_name = "NODE:DOF:A:FREQ:DEG")]
    forces: Vec<String>,
    /// Gravity along −y (9.80665 m/s²); the run starts from the static equilibrium.
    #[arg(long)]
    gravity: bool,
    /// Nodes to record, comma separated (default: the unbalance nodes, else all; lumped
    /// models: stations 1, 2, 3).
    #[arg(long, value_delimiter = ',')]
    nodes: Vec<usize>,
    /// Scalar channel NODE:DOF, DOF one of x, y, z, rx, ry, rz (repeatable or comma
    /// separated): time history, spectrum and peak/RMS beside the orbits.
    #[arg(long = "channel", value_name = "NODE:DOF", value_delimiter = ',')]
    channels: Vec<String>,
    /// Record the forces of every nonlinear element as channels (SFD film and transmitted
    /// force, rub normal and friction force, ball-bearing load).
    #[arg(long)]
    element_forces: bool,
    /// Revolutions discarded before the steady window (default: half the run at constant
    /// speed, none for a run-up).
    #[arg(long)]
    discard_revs: Option<f64>,
    /// Output samples per revolution at the top speed, 4 to 4096.
    #[arg(long, default_value_t = 64, value_parser = crate::parse::count_in::<4, 4096>)]
    samples_per_rev: usize,
    /// Also write the time histories as a compact binary file (time_histories.bin).
    #[arg(long)]
    binary: bool,
    /// Run even when the estimate of the work (output samples, fixed steps, length of the
    /// run) is above the limits that normally refuse it.
    #[arg(long)]
    force: bool,
    /// Add a drive (motor coupling) NODE:K[:C]: torsional stiffness K in N·m/rad (> 0) and
    /// damping C in N·m·s/rad (≥ 0) from the node's rz to Ωt, for models (ROSS files) that
    /// cannot name one (repeatable).
    #[arg(long = "drive", value_name = "NODE:K:C")]
    drives: Vec<String>,
    /// Switch the torsion DOFs off: the rotor spins at the prescribed speed without twist.
    #[arg(long, conflicts_with = "drives")]
    no_torsion: bool,
    #[command(flatten)]
    output: OutputArgs,
}

/// Most output samples of a run without `--force` (8 bytes × channels × samples in memory).
const MAX_SAMPLES: f64 = 2e7;
/// Most fixed integration steps of a run without `--force`.
const MAX_FIXED_STEPS: f64 = 1e8;
/// Longest run without `--force`, s.
const MAX_DURATION_S: f64 = 3600.0;

/// Refuses a run whose estimated work cannot finish in reasonable time (unless `--force`).
fn check_work(a: &TransientArgs, speed: &SpeedProfile, duration: f64) -> Result<()> {
    if a.force {
        return Ok(());
    }
    let top = speed.max_speed(duration);
    let samples = duration * top / (2.0 * std::f64::consts::PI) * a.samples_per_rev as f64;
    if duration > MAX_DURATION_S {
        bail!(
            "the run is {duration:.4e} s long, above {MAX_DURATION_S} s: shorten --duration/--revs or add --force"
        );
    }
    if samples > MAX_SAMPLES {
        bail!(
            "the run would record {samples:.3e} output samples (duration × revolutions per second × --samples-per-rev {}), above {MAX_SAMPLES:e}: shorten the run, lower --samples-per-rev or add --force",
            a.samples_per_rev
        );
    }
    let fixed = match (&a.dt, a.steps) {
        (Some(d), _) => duration / parse_seconds(d, "--dt")?,
        (None, Some(n)) => n as f64,
        _ => 0.0,
    };
    if fixed > MAX_FIXED_STEPS {
        bail!("the run would take {fixed:.3e} fixed steps, above {MAX_FIXED_STEPS:e}: give a longer --dt, fewer --steps or add --force");
    }
    Ok(())
}

/// Speed profile and duration from the arguments.
fn profile(a: &TransientArgs) -> Result<(SpeedProfile, f64)> {
    match (&a.speed, &a.run_up) {
        (Some(s), None) => {
            let w = units::parse_speed(s).context("--speed")?;
            if w <= 0.0 {
                bail!("--speed '{s}': the rotor must turn (speed > 0)");
            }
            let duration = match (&a.duration, a.revs) {
                (Some(d), None) => parse_seconds(d, "--duration")?,
                (None, Some(n)) if n.is_finite() && n > 0.0 => n * 2.0 * std::f64::consts::PI / w,
                (None, Some(n)) => bail!("--revs {n}: must be a positive number of revolutions"),
                _ => bail!("give the length of the run: --duration SECONDS or --revs N"),
            };
            Ok((SpeedProfile::Constant(w), duration))
        }
        (None, Some(r)) => {
            let Some((f, t)) = r.split_once(':') else {
                bail!("--run-up '{r}': expected FROM:TO, e.g. 1000:6000rpm");
            };
            // A unit on one end alone applies to the other, run-up or coast-down.
            let (from, to) = units::parse_speed_ends(f, t).context("--run-up")?;
            if a.revs.is_some() {
                bail!("--revs needs a constant --speed; give --duration for a run-up");
            }
            let Some(d) = &a.duration else {
                bail!("--run-up needs --duration SECONDS");
            };
            let duration = parse_seconds(d, "--duration")?;
            if from == to {
                bail!("--run-up '{r}': FROM and TO are equal; use --speed for a constant speed");
            }
            Ok((SpeedProfile::Linear { from, to, duration }, duration))
        }
        (None, None) => {
            let Some(text) = &a.profile else {
                bail!("give --speed SPEED or --run-up FROM:TO, or --profile SEGMENTS");
            };
            if a.revs.is_some() {
                bail!("--revs needs a constant --speed; a --profile lasts its segments (or --duration)");
            }
            let p = crate::profile::parse_profile(text)?;
            let duration = match &a.duration {
                Some(d) => parse_seconds(d, "--duration")?,
                None => p.duration(),
            };
            let sp = SpeedProfile::Piecewise(p);
            if !(sp.max_speed(duration) > 0.0) {
                bail!(
                    "--profile '{text}': the rotor must turn (a speed > 0) at some time of the run"
                );
            }
            Ok((sp, duration))
        }
        (Some(_), Some(_)) => bail!("--speed and --run-up exclude each other"),
    }
}

/// Default absolute tolerance when none is given, m.
const DEFAULT_ATOL_M: f64 = 1e-9;

/// The smallest positive `clearance` (any key containing it) in a serialized value.
fn smallest_clearance(v: &serde_json::Value) -> Option<f64> {
    match v {
        serde_json::Value::Object(m) => m
            .iter()
            .filter_map(|(k, x)| match x.as_f64() {
                Some(c) if k.contains("clearance") && c > 0.0 => Some(c),
                _ => smallest_clearance(x),
            })
            .reduce(f64::min),
        serde_json::Value::Array(a) => a.iter().filter_map(smallest_clearance).reduce(f64::min),
        _ => None,
    }
}

/// The absolute tolerance of the run and where it comes from: `--atol`, else 1e-9 m, or
/// 1e-6 × the smallest clearance of a nonlinear element if smaller (film and contact forces
/// change on the scale of the clearance; 1e-6 of it keeps eccentricity ratios to ~1e-6).
fn absolute_tolerance(a: &TransientArgs, rotor: &Rotor) -> Result<(f64, String)> {
    if let Some(v) = a.atol {
        return Ok((v, "--atol".into()));
    }
    let specs = serde_json::to_value(&rotor.model().nonlinear)?;
    Ok(match smallest_clearance(&specs) {
        Some(c) if 1e-6 * c < DEFAULT_ATOL_M => {
            (1e-6 * c, format!("1e-6 × the smallest clearance {c:e} m"))
        }
        _ => (DEFAULT_ATOL_M, "default".into()),
    })
}

/// Velocity tolerance per unit displacement tolerance, 1/s, of the implicit ESDIRK: the
/// output's Nyquist frequency π/Δt (Δt = one revolution at the top speed / --samples-per-rev),
/// at least 1000 rad/s. A displacement error atol at any frequency the output resolves has
/// a velocity error of at most this × atol; a tighter velocity tolerance makes the error
/// estimate follow the undamped stiff modes far above it (the compressor at atol 1e-12:
/// 343 223 steps with 1000 rad/s, 20 436 with its 23 456 rad/s Nyquist, same 1× to 5 digits).
fn velocity_scale(top_speed: f64, samples_per_rev: usize) -> f64 {
    (0.5 * top_speed * samples_per_rev as f64).max(1e3)
}

fn method(
    a: &TransientArgs,
    duration: f64,
    stiff: bool,
    atol: f64,
    top_speed: f64,
) -> Result<Method> {
    for (name, v) in [("--rtol", a.rtol), ("--atol", atol)] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{name} {v}: must be a finite number > 0");
        }
    }
    let fixed = match (&a.dt, a.steps) {
        (Some(d), _) => Some(parse_seconds(d, "--dt")?),
        (None, Some(0)) => bail!("--steps 0: need at least one step"),
        (None, Some(n)) => Some(duration / n as f64),
        (None, None) => None,
    };
    let name = match a.method.to_ascii_lowercase().as_str() {
        "auto" if stiff => "hht".to_string(),
        "auto" => "dopri".to_string(),
        other => other.to_string(),
    };
    if a.lagged_force && !matches!(name.as_str(), "hht" | "hht-alpha") {
        bail!("--lagged-force: needs --method hht (got '{name}')");
    }
    let step = StepControl {
        rtol: a.rtol,
        atol,
        atol_v: 1e3 * atol,
        fixed_step: fixed,
        ..Default::default()
    };
    match name.as_str() {
        "dopri" | "dopri5" | "rk45" => Ok(Method::Dopri(DopriOptions { step })),
        "hht" | "hht-alpha" => {
            if !(-1.0 / 3.0..=0.0).contains(&a.alpha) {
                bail!("--alpha {}: HHT-α needs α in [−1/3, 0]", a.alpha);
            }
            Ok(Method::Hht(HhtOptions {
                alpha: a.alpha,
                step,
                lagged_force: a.lagged_force,
                ..Default::default()
            }))
        }
        "sdirk" | "esdirk" => Ok(Method::Sdirk(SdirkOptions {
            step: StepControl {
                atol_v: velocity_scale(top_speed, a.samples_per_rev) * atol,
                ..step
            },
            ..Default::default()
        })),
        other => bail!("--method '{other}': expected auto, dopri, hht or sdirk"),
    }
}

/// Runs `rotor` with a progress bar over the simulated time on a terminal (hidden otherwise).
fn simulate(rotor: &Rotor, opts: &TransientOptions) -> Result<TransientRun> {
    // Progress in thousandths of the run.
    let bar = crate::io::bar(1000, "{bar:40} {percent}% of the run {eta}");
    let tick = |f: f64| bar.set_position((1000.0 * f).round() as u64);
    let run = transient::run(rotor, opts, &tick)?;
    bar.finish_and_clear();
    Ok(run)
}

/// Parses `--drive NODE:K[:C]`.
fn parse_drive(text: &str, i: usize) -> Result<rotordyn::model::Drive> {
    let parts: Vec<&str> = text.split(':').collect();
    let bad = || {
        anyhow::anyhow!(
            "--drive '{text}': expected NODE:K[:C] with a node number, K > 0 N·m/rad and \
             C ≥ 0 N·m·s/rad, e.g. 0:1e5:200"
        )
    };
    if !(2..=3).contains(&parts.len()) {
        return Err(bad());
    }
    let node: usize = parts[0].trim().parse().map_err(|_| bad())?;
    let num = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite());
    let stiffness = num(parts[1]).filter(|k| *k > 0.0).ok_or_else(bad)?;
    let damping = match parts.get(2) {
        Some(c) => num(c).filter(|c| *c >= 0.0).ok_or_else(bad)?,
        None => 0.0,
    };
    Ok(rotordyn::model::Drive {
        node,
        stiffness,
        damping,
        tag: format!("--drive {i}"),
    })
}

/// The rotor of the model file, with the command line's drives or torsion switched off.
fn load_rotor(a: &TransientArgs) -> Result<Rotor> {
    if a.drives.is_empty() && !a.no_torsion {
        return crate::io::load(&a.model);
    }
    let mut model = rotordyn::model::Model::from_file(&a.model)?;
    for (i, d) in a.drives.iter().enumerate() {
        model.drives.push(parse_drive(d, i)?);
    }
    if a.no_torsion {
        model.dofs.torsion = false;
    }
    let origin = a.model.display().to_string();
    model.validate(&origin)?;
    Ok(Rotor::assemble(&model)?)
}

/// Runs the subcommand.
pub fn run(a: &TransientArgs) -> Result<()> {
    let (speed, duration) = profile(a)?;
    check_work(a, &speed, duration)?;
    if let Some(dir) = &a.output.out {
        // Claimed before the run: an interrupted run's manifest lands here.
        out_dir(dir)?;
    }
    let rotor = load_rotor(a)?;
    let (atol, atol_from) = absolute_tolerance(a, &rotor)?;
    let method = method(
        a,
        duration,
        rotor.has_stiff_modes(),
        atol,
        speed.max_speed(duration),
    )?;
    let unbalances = a
        .unbalances
        .iter()
        .map(|u| crate::parse::parse_unbalance(u))
        .collect::<Result<Vec<_>>>()?;
    let discard = match (a.discard_revs, speed) {
        (Some(d), _) if !(d.is_finite() && d >= 0.0) => {
            bail!("--discard-revs {d}: must be a number ≥ 0")
        }
        (Some(d), _) => d,
        (None, SpeedProfile::Constant(w)) => 0.5 * duration * w / (2.0 * std::f64::consts::PI),
        (None, _) => 0.0,
    };
    let opts = TransientOptions {
        speed,
        duration,
        method,
        samples_per_rev: a.samples_per_rev,
        unbalances,
        harmonics: a
            .forces
            .iter()
            .map(|f| crate::parse::parse_harmonic(f))
            .collect::<Result<Vec<_>>>()?,
        gravity: a.gravity,
        nodes: a.nodes.clone(),
        signals: signal_specs(a)?,
        start: start(a)?,
    };
    let run = simulate(&rotor, &opts)?;
    for w in &run.warnings {
        eprintln!("warning: {w}");
    }
    let post = summarize(
        &run,
        &PostOptions {
            discard_revs: discard,
            ..Default::default()
        },
    )?;
    if a.output.json {
        let mut v = serde_json::to_value(&post.summary)?;
        if let Some(o) = v.as_object_mut() {
            o.insert("absolute_tolerance_m".into(), atol.into());
            o.insert("absolute_tolerance_from".into(), atol_from.into());
            o.insert("start".into(), serde_json::to_value(&run.start)?);
        }
        print_json(&v)?;
    } else {
        out!("{}", transient_out::transient_table(&post.summary));
        outln!("absolute tolerance {atol:e} m ({atol_from})");
        outln!("{}", start_text(&run.start));
    }
    if let Some(dir) = &a.output.out {
        out_dir(dir)?;
        transient_out::write_transient(dir, &run, &post, a.binary)?;
    }
    Ok(())
}

/// The start state asked for by `--initial` or `--from-hb`.
fn start(a: &TransientArgs) -> Result<transient::Start> {
    if let Some(path) = &a.initial {
        let state = transient::RunState::read(path).context("--initial")?;
        return Ok(transient::Start::State {
            state,
            origin: path.display().to_string(),
        });
    }
    if a.from_hb {
        return Ok(transient::Start::Hb(rotordyn::analysis::hb::HbOptions {
            harmonics: a.hb_harmonics,
            stability: false,
            ..Default::default()
        }));
    }
    Ok(transient::Start::Rest)
}

/// One line on what the run started from.
fn start_text(s: &transient::StartInfo) -> String {
    match (s.kind.as_str(), &s.file, &s.hb) {
        ("state_file", Some(f), _) => format!(
            "start: state of {f} (t = {:e} s, rotor angle {:.6} rad)",
            s.time_s, s.angle_rad
        ),
        ("harmonic_balance", _, Some(h)) => format!(
            "start: harmonic-balance orbit at t = 0 ({} harmonics, residual {:.2e}, truncation {:.2e})",
            h.harmonics, h.residual, h.truncation
        ),
        ("static_sag", _, _) => "start: static sag under gravity".into(),
        _ => "start: rest".into(),
    }
}

/// The scalar channels asked for by `--channel` and `--element-forces`.
fn signal_specs(a: &TransientArgs) -> Result<Vec<SignalSpec>> {
    let mut v = a
        .channels
        .iter()
        .map(|c| {
            let (node, dof) = crate::parse::parse_node_dof(c, "--channel")?;
            Ok(SignalSpec::Dof { node, dof })
        })
        .collect::<Result<Vec<_>>>()?;
    if a.element_forces {
        v.push(SignalSpec::Forces);
    }
    Ok(v)
}
