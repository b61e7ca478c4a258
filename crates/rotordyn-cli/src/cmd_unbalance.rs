//! `rotordyn unbalance` and `rotordyn frf`: steady-state forced response.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use rotordyn::analysis::unbalance::{self, FrfKind, Probe, Unbalance, UnbalanceOptions};
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::model::Model;
use rotordyn::output::forced;
use rotordyn::units;

use crate::OutputArgs;

/// Forced-response subcommands.
#[derive(clap::Subcommand)]
pub enum Forced {
    /// Steady-state synchronous unbalance response over a speed range.
    Unbalance {
        /// Model file (native or ROSS).
        model: PathBuf,
        /// Unbalance NODE:MAGNITUDE_KGM[:PHASE_DEG] (repeatable; phase from x toward y).
        #[arg(long = "unbalance", value_name = "NODE:KGM:DEG", required = true)]
        unbalances: Vec<String>,
        /// Speeds FROM:TO:COUNT (rpm by default; suffixes rpm, rad/s, hz), e.g. 0:1200rad/s:500.
        #[arg(long)]
        speeds: String,
        /// Probe NODE[:ANGLE_DEG] (repeatable; angle from x toward y, default 0). Default:
        /// one probe at 0° at each unbalance node.
        #[arg(long = "probe", value_name = "NODE[:DEG]")]
        probes: Vec<String>,
        /// Speed of the deflected shape (rpm by default; suffixes rpm, rad/s, hz).
        #[arg(long)]
        shape_speed: Option<String>,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Frequency response function between a force input and a response output at one speed.
    Frf {
        /// Model file (native or ROSS).
        model: PathBuf,
        /// Rotor speed (rpm by default; suffixes rpm, rad/s, hz).
        #[arg(long, default_value = "0")]
        speed: String,
        /// Force input NODE:DOF (DOF one of x, y, z, rx, ry, rz).
        #[arg(long)]
        input: String,
        /// Response output NODE:DOF.
        #[arg(long)]
        output: String,
        /// Excitation frequencies FROM:TO:COUNT (units as speeds: rpm by default, rad/s, hz).
        #[arg(long)]
        frequencies: String,
        /// receptance (m/N), mobility (m/(N·s)) or accelerance (m/(N·s²)).
        #[arg(long, default_value = "receptance")]
        kind: String,
        #[command(flatten)]
        out: OutputArgs,
    },
}

impl Forced {
    /// Runs the subcommand.
    pub fn run(self) -> Result<()> {
        match self {
            Forced::Unbalance {
                model,
                unbalances,
                speeds,
                probes,
                shape_speed,
                output,
            } => run_unbalance(
                &model,
                &unbalances,
                &speeds,
                &probes,
                shape_speed.as_deref(),
                &output,
            ),
            Forced::Frf {
                model,
                speed,
                input,
                output,
                frequencies,
                kind,
                out,
            } => run_frf(&model, &speed, &input, &output, &frequencies, &kind, &out),
        }
    }
}

fn load(path: &Path) -> Result<RotorSystem> {
    let model = Model::from_file(path)?;
    Ok(RotorSystem::assemble(&model)?)
}

fn write(dir: &Path, name: &str, text: &str) -> Result<()> {
    let p = dir.join(name);
    std::fs::write(&p, text).with_context(|| format!("{}: cannot write", p.display()))
}

fn out_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create directory", dir.display()))
}

fn number(text: &str, arg: &str, whole: &str, what: &str) -> Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => bail!("{arg} '{whole}': {what} '{text}' is not a finite number"),
    }
}

fn node(text: &str, arg: &str, whole: &str) -> Result<usize> {
    text.trim().parse().ok().with_context(|| {
        format!("{arg} '{whole}': NODE '{text}' is not a node number (0, 1, 2, …)")
    })
}

/// Parses NODE:MAGNITUDE_KGM[:PHASE_DEG].
fn parse_unbalance(text: &str) -> Result<Unbalance> {
    let p: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&p.len()) {
        bail!("--unbalance '{text}': expected NODE:MAGNITUDE_KGM:PHASE_DEG, e.g. 29:1e-4:0");
    }
    let magnitude_kg_m = number(p[1], "--unbalance", text, "MAGNITUDE_KGM")?;
    if magnitude_kg_m < 0.0 {
        bail!("--unbalance '{text}': MAGNITUDE_KGM must be ≥ 0 (kg·m)");
    }
    Ok(Unbalance {
        node: node(p[0], "--unbalance", text)?,
        magnitude_kg_m,
        phase_deg: match p.get(2) {
            Some(s) => number(s, "--unbalance", text, "PHASE_DEG")?,
            None => 0.0,
        },
    })
}

/// Parses NODE[:ANGLE_DEG].
fn parse_probe(text: &str) -> Result<Probe> {
    let p: Vec<&str> = text.split(':').collect();
    if p.is_empty() || p.len() > 2 {
        bail!("--probe '{text}': expected NODE or NODE:ANGLE_DEG, e.g. 29:45");
    }
    Ok(Probe {
        node: node(p[0], "--probe", text)?,
        angle_deg: match p.get(1) {
            Some(s) => number(s, "--probe", text, "ANGLE_DEG")?,
            None => 0.0,
        },
    })
}

/// Parses NODE:DOF.
fn parse_node_dof(text: &str, arg: &str) -> Result<(usize, Dof)> {
    let Some((n, d)) = text.split_once(':') else {
        bail!("{arg} '{text}': expected NODE:DOF with DOF one of x, y, z, rx, ry, rz, e.g. 2:x");
    };
    let d = d.trim().to_ascii_lowercase();
    let Some(dof) = Dof::ALL.into_iter().find(|x| x.name() == d) else {
        bail!("{arg} '{text}': DOF '{d}' is not one of x, y, z, rx, ry, rz");
    };
    Ok((node(n, arg, text)?, dof))
}

fn progress(len: u64) -> indicatif::ProgressBar {
    if len >= 50 && std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(len);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} speeds {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    }
}

fn run_unbalance(
    path: &Path,
    unbalances: &[String],
    speeds: &str,
    probes: &[String],
    shape_speed: Option<&str>,
    out: &OutputArgs,
) -> Result<()> {
    let unbalances = unbalances
        .iter()
        .map(|u| parse_unbalance(u))
        .collect::<Result<Vec<_>>>()?;
    let mut probes = probes
        .iter()
        .map(|p| parse_probe(p))
        .collect::<Result<Vec<_>>>()?;
    if probes.is_empty() {
        for u in &unbalances {
            if !probes.iter().any(|p| p.node == u.node) {
                probes.push(Probe {
                    node: u.node,
                    angle_deg: 0.0,
                });
            }
        }
    }
    let speeds = units::parse_speed_range(speeds).context("--speeds")?;
    let shape_speed = shape_speed
        .map(units::parse_speed)
        .transpose()
        .context("--shape-speed")?;
    let sys = load(path)?;
    let opts = UnbalanceOptions {
        unbalances,
        speeds,
        probes,
        shape_speed,
    };
    let bar = progress(opts.speeds.len() as u64);
    let r = unbalance::unbalance_response_with_progress(&sys, &opts, &|| bar.inc(1))?;
    bar.finish_and_clear();
    if out.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print!("{}", forced::unbalance_table(&r));
    }
    if let Some(dir) = &out.out {
        out_dir(dir)?;
        forced::write_unbalance(dir, &r)?;
        write(dir, "bode.svg", &forced::bode_svg(&r))?;
        write(dir, "polar.svg", &forced::polar_svg(&r))?;
        if let Some(svg) = forced::deflected_shape_svg(&r) {
            write(dir, "deflected_shape.svg", &svg)?;
        }
    }
    Ok(())
}

fn run_frf(
    path: &Path,
    speed: &str,
    input: &str,
    output: &str,
    frequencies: &str,
    kind: &str,
    out: &OutputArgs,
) -> Result<()> {
    let kind = match kind.to_ascii_lowercase().as_str() {
        "receptance" => FrfKind::Receptance,
        "mobility" => FrfKind::Mobility,
        "accelerance" => FrfKind::Accelerance,
        other => bail!("--kind '{other}': expected receptance, mobility or accelerance"),
    };
    let input = parse_node_dof(input, "--input")?;
    let output = parse_node_dof(output, "--output")?;
    let speed = units::parse_speed(speed).context("--speed")?;
    let freqs = units::parse_speed_range(frequencies).context("--frequencies")?;
    let sys = load(path)?;
    let h = unbalance::frf(&sys, speed, input, output, &freqs, kind)?;
    if out.json {
        println!("{}", serde_json::to_string_pretty(&h)?);
    } else {
        print!("{}", forced::frf_table(&h));
    }
    if let Some(dir) = &out.out {
        out_dir(dir)?;
        forced::write_frf(dir, &h)?;
        write(dir, "frf.svg", &forced::frf_svg(&h))?;
    }
    Ok(())
}
