//! `rotordyn unbalance` and `rotordyn frf`: steady-state forced response.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use rotordyn::analysis::unbalance::{self, FrfKind, Probe, UnbalanceOptions};
use rotordyn::model::loads::Unbalance;
use rotordyn::output::{api684_out, forced};
use rotordyn::units;

use crate::io::{out_dir, progress, speeds_done, write};
use crate::parse::{node, number, parse_node_dof, parse_unbalance};
use crate::OutputArgs;

/// Forced-response subcommands.
#[derive(clap::Subcommand)]
pub enum Forced {
    /// Steady-state synchronous unbalance response over a speed range.
    Unbalance {
        /// Model file (native or ROSS).
        model: PathBuf,
        /// Unbalance NODE:MAGNITUDE[:PHASE_DEG], magnitude in kg·m or with a unit (100g·mm, 0.5oz·in) (repeatable; phase from x toward y).
        #[arg(long = "unbalance", value_name = "NODE:KGM:DEG")]
        unbalances: Vec<String>,
        /// Operating speed range NMIN:NMC (rpm by default) for the API 684 report.
        #[arg(long, value_name = "NMIN:NMC")]
        operating: Option<String>,
        /// Static journal load W in kg: scales the response to the API analysis unbalance
        /// 2 × 6350 W/N_mc g·mm (needs --operating).
        #[arg(long, value_name = "KG")]
        journal_load: Option<f64>,
        /// Place the API analysis unbalance (2 × U_r from --journal-load) at this node
        /// instead of giving --unbalance.
        #[arg(long, value_name = "NODE")]
        api_unbalance: Option<usize>,
        /// Close clearance NODE:DIAMETRAL_CLEARANCE_M for the API 684 check (repeatable).
        #[arg(long = "clearance", value_name = "NODE:M")]
        clearances: Vec<String>,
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
                operating,
                journal_load,
                api_unbalance,
                clearances,
                speeds,
                probes,
                shape_speed,
                output,
            } => {
                let api = ApiArgs {
                    operating,
                    journal_load,
                    api_unbalance,
                    clearances,
                };
                run_unbalance(
                    &model,
                    &unbalances,
                    &api,
                    &speeds,
                    &probes,
                    shape_speed.as_deref(),
                    &output,
                )
            }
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

/// The API 684 options of `rotordyn unbalance`.
struct ApiArgs {
    operating: Option<String>,
    journal_load: Option<f64>,
    api_unbalance: Option<usize>,
    clearances: Vec<String>,
}

/// Operating range in rpm and the analysis unbalance (kg·m, if a journal load is given).
fn api_settings(api: &ApiArgs) -> Result<Option<((f64, f64), Option<f64>)>> {
    let Some(text) = &api.operating else {
        if api.journal_load.is_some() || api.api_unbalance.is_some() {
            bail!("--journal-load and --api-unbalance need --operating NMIN:NMC");
        }
        return Ok(None);
    };
    let parts: Vec<&str> = text.split(':').collect();
    let [a, b] = parts.as_slice() else {
        bail!("--operating '{text}': expected NMIN:NMC, e.g. 9000:11000rpm");
    };
    let n_min = units::rad_s_to_rpm(units::parse_speed(a).context("--operating")?);
    let n_mc = units::rad_s_to_rpm(units::parse_speed(b).context("--operating")?);
    if !(n_min > 0.0 && n_mc >= n_min) {
        bail!("--operating '{text}': need 0 < NMIN ≤ NMC");
    }
    let analysis = match api.journal_load {
        Some(w) => Some(
            rotordyn::analysis::api684::analysis_unbalance_kg_m(w, n_mc)
                .context("--journal-load")?,
        ),
        None => None,
    };
    if api.api_unbalance.is_some() && analysis.is_none() {
        bail!("--api-unbalance needs --journal-load KG");
    }
    Ok(Some(((n_min, n_mc), analysis)))
}

fn run_unbalance(
    path: &Path,
    unbalances: &[String],
    api: &ApiArgs,
    speeds: &str,
    probes: &[String],
    shape_speed: Option<&str>,
    out: &OutputArgs,
) -> Result<()> {
    let mut unbalances = unbalances
        .iter()
        .map(|u| parse_unbalance(u))
        .collect::<Result<Vec<_>>>()?;
    let api_settings = api_settings(api)?;
    if api_settings.is_none() && !api.clearances.is_empty() {
        bail!("--clearance needs --operating NMIN:NMC");
    }
    if let (Some(node), Some((_, Some(u)))) = (api.api_unbalance, api_settings) {
        unbalances.push(Unbalance {
            node,
            magnitude_kg_m: u,
            phase_deg: 0.0,
        });
    }
    if unbalances.is_empty() {
        bail!("give at least one --unbalance NODE:KGM[:DEG] (or --api-unbalance NODE with --journal-load)");
    }
    let applied: f64 = unbalances.iter().map(|u| u.magnitude_kg_m.abs()).sum();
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
    let rotor = crate::io::load(path)?;
    let sys = crate::io::fe_system(&rotor, "unbalance")?;
    let opts = UnbalanceOptions {
        unbalances,
        speeds,
        probes,
        shape_speed,
    };
    let n = opts.speeds.len() as u64;
    let bar = progress(n);
    let r = unbalance::unbalance_response_with_progress(&sys, &opts, &speeds_done(&bar, n))?;
    bar.finish_and_clear();
    // API 684: scale the response from the applied to the analysis unbalance (linear response;
    // the applied total is the sum of the magnitudes given).
    let report = match api_settings {
        Some((operating, analysis)) => {
            let probes: Vec<(String, Vec<f64>)> = r
                .probes
                .iter()
                .map(|p| {
                    (
                        format!("node {} at {}°", p.node, p.angle_deg),
                        p.amplitude_m_0pk.clone(),
                    )
                })
                .collect();
            let target = analysis.unwrap_or(applied);
            let mut rep = rotordyn::analysis::api684::assess(
                &r.speeds_rad_s,
                &probes,
                operating,
                applied,
                target,
            )?;
            for c in &api.clearances {
                let (n, gap) = c.split_once(':').ok_or_else(|| {
                    anyhow::anyhow!("--clearance '{c}': expected NODE:DIAMETRAL_CLEARANCE_M")
                })?;
                let node = node(n, "--clearance", c)?;
                let gap = number(gap, "--clearance", c, "diametral clearance in m")?;
                let orbits = r.nodes.iter().find(|o| o.node == node).ok_or_else(|| {
                    anyhow::anyhow!("--clearance '{c}': node {node} has no lateral response")
                })?;
                let major: Vec<f64> = orbits.orbits.iter().map(|o| o.major_m_0pk).collect();
                rep.add_close_clearance(&r.speeds_rad_s, &format!("node {node}"), &major, gap)?;
            }
            Some(rep)
        }
        None => None,
    };
    if out.json {
        outln!("{}", api684_out::unbalance_json(&r, report.as_ref())?);
    } else {
        out!("{}", forced::unbalance_table(&r));
        if let Some(rep) = &report {
            out!("\n{}", api684_out::report_table(rep));
        }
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
    let rotor = crate::io::load(path)?;
    let sys = crate::io::fe_system(&rotor, "frf")?;
    let h = unbalance::frf(&sys, speed, input, output, &freqs, kind)?;
    if out.json {
        outln!("{}", serde_json::to_string_pretty(&h)?);
    } else {
        out!("{}", forced::frf_table(&h));
    }
    if let Some(dir) = &out.out {
        out_dir(dir)?;
        forced::write_frf(dir, &h)?;
        write(dir, "frf.svg", &forced::frf_svg(&h))?;
    }
    Ok(())
}
