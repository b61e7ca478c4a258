//! `rotordyn sweep` (nonlinear response against speed: Poincaré samples, bifurcation diagram,
//! classification, Lyapunov exponent; resumable and shardable) and `rotordyn merge`.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use rotordyn::analysis::sweep::{sweep, Direction, SweepOptions};
use rotordyn::analysis::transient::Method;
use rotordyn::integrate::{DopriOptions, HhtOptions, StepControl};
use rotordyn::output::sweep_out;
use rotordyn::units;

use crate::io::{out_dir, print_json};

/// Arguments of `rotordyn sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Model file (native or ROSS; finite-element, bladed or lumped).
    model: PathBuf,
    /// Speeds FROM:TO:COUNT (rpm unless suffixed; a unit on TO alone applies to FROM).
    #[arg(long)]
    speeds: String,
    /// Sweep direction: up, down or both (both shows hysteresis).
    #[arg(long, default_value = "up")]
    direction: String,
    /// Revolutions discarded at each speed (the transient after the speed step).
    #[arg(long, default_value_t = 200)]
    discard_revs: usize,
    /// Revolutions sampled at each speed (Poincaré samples).
    #[arg(long, default_value_t = 64)]
    revs: usize,
    /// Output samples per revolution (amplitudes).
    #[arg(long, default_value_t = 32)]
    samples_per_rev: usize,
    /// Nodes to record, comma separated (default: every shaft node; lumped: stations 1-3).
    #[arg(long, value_delimiter = ',')]
    nodes: Vec<usize>,
    /// Unbalance NODE:MAGNITUDE[:PHASE_DEG], magnitude in kg·m or with a unit (100g·mm, 0.5oz·in) (repeatable; finite-element rotors).
    #[arg(long = "unbalance", value_name = "NODE:KGM:DEG")]
    unbalances: Vec<String>,
    /// Gravity along −y.
    #[arg(long)]
    gravity: bool,
    /// Harmonic force NODE:DOF:AMPLITUDE[:ORDER[:PHASE_DEG]]: A cos(r Ω t + φ) at order r of the
    /// speed (default r = 1), as for `hb` (repeatable).
    #[arg(long = "force", value_name = "NODE:DOF:A:ORDER:DEG")]
    forces: Vec<String>,
    /// Skip the largest Lyapunov exponent (halves the work; non-periodic points are then
    /// reported quasi-periodic).
    #[arg(long)]
    no_lyapunov: bool,
    /// Speeds per chunk: warm start within a chunk, chunks in parallel (0: one chunk).
    #[arg(long, default_value_t = 8)]
    chunk: usize,
    /// Integrator: auto (hht for bladed models and flexible disks, dopri otherwise), dopri or hht.
    #[arg(long, default_value = "auto")]
    method: String,
    /// Relative tolerance of the step control.
    #[arg(long, default_value_t = 1e-6)]
    rtol: f64,
    /// Absolute tolerance on displacements, m.
    #[arg(long, default_value_t = 1e-9)]
    atol: f64,
    /// Write each finished point and the merged CSV/SVG files into this directory.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Continue an interrupted run in --out: finished points are read, not recomputed.
    #[arg(long, requires = "out")]
    resume: bool,
    /// Run only shard I of N (1-based) of the fixed-size chunks; merge with `rotordyn merge`.
    #[arg(long, value_name = "I/N", requires = "out")]
    shard: Option<String>,
    /// Print the per-speed classification as JSON.
    #[arg(long)]
    json: bool,
}

fn directions(text: &str) -> Result<Vec<Direction>> {
    Ok(match text.to_ascii_lowercase().as_str() {
        "up" => vec![Direction::Up],
        "down" => vec![Direction::Down],
        "both" => vec![Direction::Up, Direction::Down],
        other => bail!("--direction '{other}': expected up, down or both"),
    })
}

fn shard(text: &str) -> Result<(usize, usize)> {
    let parsed = text
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((i, n)) if n >= 1 && (1..=n).contains(&i) && n <= 100_000 => Ok((i, n)),
        _ => bail!("--shard '{text}': expected I/N with 1 ≤ I ≤ N ≤ 100000, e.g. 3/16"),
    }
}

fn method(name: &str, rtol: f64, atol: f64, stiff: bool) -> Result<Method> {
    for (n, v) in [("--rtol", rtol), ("--atol", atol)] {
        if !(v.is_finite() && v > 0.0 && v < 1.0) {
            bail!("{n} {v}: must be a number in (0, 1)");
        }
    }
    let name = match name.to_ascii_lowercase().as_str() {
        "auto" if stiff => "hht".to_string(),
        "auto" => "dopri".to_string(),
        other => other.to_string(),
    };
    let step = StepControl {
        rtol,
        atol,
        atol_v: 1e3 * atol,
        ..Default::default()
    };
    Ok(match name.as_str() {
        "dopri" | "dopri5" => Method::Dopri(DopriOptions { step }),
        "hht" | "hht-alpha" => Method::Hht(HhtOptions {
            step,
            ..Default::default()
        }),
        other => bail!("--method '{other}': expected auto, dopri or hht"),
    })
}

/// Runs `rotordyn sweep`.
pub fn run(a: &SweepArgs) -> Result<()> {
    let rotor = crate::io::load(&a.model)?;
    let speeds = units::parse_speed_range(&a.speeds).context("--speeds")?;
    if speeds.len() > 100_000 {
        bail!(
            "--speeds '{}': {} speeds; at most 100000",
            a.speeds,
            speeds.len()
        );
    }
    if a.discard_revs > 1_000_000 || a.revs > 100_000 {
        bail!(
            "--discard-revs {} / --revs {}: allowed at most 1000000 / 100000 revolutions",
            a.discard_revs,
            a.revs
        );
    }
    let opts = SweepOptions {
        speeds,
        directions: directions(&a.direction)?,
        method: method(&a.method, a.rtol, a.atol, rotor.has_stiff_modes())?,
        discard_revs: a.discard_revs,
        revs: a.revs,
        samples_per_rev: a.samples_per_rev,
        nodes: a.nodes.clone(),
        unbalances: a
            .unbalances
            .iter()
            .map(|u| crate::parse::parse_unbalance(u))
            .collect::<Result<_>>()?,
        gravity: a.gravity,
        forces: a
            .forces
            .iter()
            .map(|f| crate::parse::parse_order_force(f))
            .collect::<Result<_>>()?,
        lyapunov: !a.no_lyapunov,
        chunk: a.chunk,
        ..Default::default()
    };
    let shard = a.shard.as_deref().map(shard).transpose()?;
    if let Some(dir) = &a.out {
        out_dir(dir)?;
        if !a.resume && dir.join(sweep_out::POINTS_DIR).exists() {
            bail!(
                "{}: holds the points of an earlier sweep; give --resume to continue it or \
                 choose an empty directory",
                dir.display()
            );
        }
    }
    let total = (opts.speeds.len() * opts.directions.len()) as u64;
    let bar = crate::io::bar(total, "{bar:40} {pos}/{len} speeds {eta}");
    let out = a.out.clone();
    let resume = a.resume;
    let done = |d: Direction, pos: usize| {
        let dir = out.as_deref().filter(|_| resume)?;
        let p = sweep_out::read_point(dir, d, pos);
        if p.is_some() {
            bar.inc(1);
        }
        p
    };
    let on_point = |p: &rotordyn::analysis::sweep::SweepPoint| {
        bar.inc(1);
        match &out {
            Some(dir) => sweep_out::write_point(dir, p),
            None => Ok(()),
        }
    };
    let points = sweep(&rotor, &opts, shard, &done, &on_point)?;
    bar.finish_and_clear();
    if a.json {
        print_json(&serde_json::json!({ "points": sweep_out::summaries(&points) }))?;
    } else {
        out!("{}", sweep_out::sweep_table(&points));
    }
    if let (Some(dir), None) = (&a.out, shard) {
        sweep_out::write_merged(dir, &points)?;
    }
    Ok(())
}

/// Runs `rotordyn merge DIR`: the merged files of every point in DIR (after sharded runs).
pub fn merge(dir: &Path, json: bool) -> Result<()> {
    let points = sweep_out::read_points(dir)?;
    if points.is_empty() {
        bail!(
            "{}: no sweep points in {}/",
            dir.display(),
            sweep_out::POINTS_DIR
        );
    }
    sweep_out::write_merged(dir, &points)?;
    if json {
        print_json(&serde_json::json!({ "points": sweep_out::summaries(&points) }))?;
    } else {
        out!("{}", sweep_out::sweep_table(&points));
    }
    Ok(())
}
