//! `rotordyn static`: deflection, bearing reactions and bending moment under gravity and loads.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use rotordyn::analysis::static_load::{static_analysis, StaticOptions};
use rotordyn::model::loads::{StaticLoad, STANDARD_GRAVITY};
use rotordyn::output::static_out::{static_files, static_table};
use rotordyn::units;

use crate::io::write;
use crate::OutputArgs;

/// Arguments of `rotordyn static`.
#[derive(clap::Args)]
pub struct StaticArgs {
    /// Model file (native or ROSS).
    model: PathBuf,
    /// Gravity magnitude in m/s², acting along −y.
    #[arg(long, value_name = "G", conflicts_with_all = ["gravity_x", "gravity_y"])]
    gravity: Option<f64>,
    /// x component of gravity, m/s² (with --gravity-y; the other component defaults to 0).
    #[arg(long, value_name = "GX", allow_negative_numbers = true)]
    gravity_x: Option<f64>,
    /// y component of gravity, m/s² (default −9.80665 when no gravity option is given).
    #[arg(long, value_name = "GY", allow_negative_numbers = true)]
    gravity_y: Option<f64>,
    /// Static load NODE:FX:FY[:MX:MY] in N and N·m (repeatable).
    #[arg(long = "load", value_name = "NODE:FX:FY", allow_hyphen_values = true)]
    loads: Vec<String>,
    /// Speed at which bearing coefficients are evaluated (rpm by default; rpm, rad/s, hz).
    #[arg(long, default_value = "0")]
    speed: String,
    /// Leave the nonlinear elements (ball bearings, SFDs, rubs, cubic springs) out: linear
    /// supports only.
    #[arg(long)]
    no_nonlinear: bool,
    #[command(flatten)]
    output: OutputArgs,
}

fn parse_load(text: &str) -> Result<StaticLoad> {
    let parts: Vec<&str> = text.split(':').collect();
    let bad = || {
        anyhow::anyhow!(
            "--load '{text}': expected NODE:FX:FY or NODE:FX:FY:MX:MY \
             (node index, forces in N, moments in N·m)"
        )
    };
    if parts.len() != 3 && parts.len() != 5 {
        return Err(bad());
    }
    let node: usize = parts[0].trim().parse().map_err(|_| bad())?;
    let v: Vec<f64> = parts[1..]
        .iter()
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| bad())?;
    if !v.iter().all(|x| x.is_finite()) {
        return Err(bad());
    }
    Ok(StaticLoad {
        node,
        fx: v[0],
        fy: v[1],
        mx: v.get(2).copied().unwrap_or(0.0),
        my: v.get(3).copied().unwrap_or(0.0),
    })
}

fn gravity(a: &StaticArgs) -> Result<[f64; 2]> {
    let g = match (a.gravity, a.gravity_x, a.gravity_y) {
        (Some(g), _, _) => [0.0, -g],
        (None, None, None) => [0.0, -STANDARD_GRAVITY],
        (None, x, y) => [x.unwrap_or(0.0), y.unwrap_or(0.0)],
    };
    if !g.iter().all(|v| v.is_finite()) {
        bail!("--gravity: {g:?} is not a finite acceleration in m/s²");
    }
    Ok(g)
}

/// Runs the static analysis and prints or writes its results.
pub fn run(a: &StaticArgs) -> Result<()> {
    let rotor = crate::io::load(&a.model)?;
    let sys = crate::io::fe_system(&rotor, "static")?;
    let model = rotor.model();
    let opts = StaticOptions {
        gravity: gravity(a)?,
        loads: a
            .loads
            .iter()
            .map(|s| parse_load(s))
            .collect::<Result<_>>()?,
        speed: units::parse_speed(&a.speed)?,
        nonlinear: !a.no_nonlinear,
    };
    let r = static_analysis(model, sys, &opts)?;
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }
    if a.output.json {
        outln!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        out!("{}", static_table(&r));
    }
    if let Some(dir) = &a.output.out {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create directory", dir.display()))?;
        for (name, text) in static_files(&r) {
            write(dir, name, &text)?;
        }
    }
    Ok(())
}
