//! `rotordyn stability`: level I stability sweep of destabilizing cross-coupling.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use rotordyn::analysis::stability::{
    anticipated_cross_coupling, stability, StabilityOptions, StabilityResult, Stage,
};
use rotordyn::output::stability_out::{stability_csv, stability_svg, stability_table};
use rotordyn::units;

use crate::OutputArgs;

/// Arguments of `rotordyn stability`.
#[derive(clap::Args)]
pub struct StabilityArgs {
    /// Model file (native or ROSS).
    pub model: PathBuf,
    /// Rotor speed of the assessment, normally the maximum continuous speed (rpm by default;
    /// suffixes rpm, rad/s, hz).
    #[arg(long)]
    pub speed: String,
    /// Shaft node carrying the cross-coupling (repeat to split it evenly, e.g. over the disks).
    #[arg(long = "node", required = true)]
    pub nodes: Vec<usize>,
    /// Largest total cross-coupling of the sweep, N/m.
    #[arg(long)]
    pub q_max: f64,
    /// Number of cross-coupling values from 0 to --q-max, 2 to 10000.
    #[arg(long, default_value_t = 21, value_parser = crate::parse::count_in::<2, 10000>)]
    pub count: usize,
    /// Stage for the anticipated cross-coupling: POWER_W:DIAMETER_M:HEIGHT_M[:DENSITY_RATIO]
    /// (repeat per impeller; density ratio = discharge/suction, default 1).
    #[arg(long = "stage", value_name = "P:D:H[:RHO]")]
    pub stages: Vec<String>,
    /// Alford/Wachel factor B_c: 3 for centrifugal impellers, 1.5 for axial stages and turbines.
    #[arg(long, default_value_t = 3.0)]
    pub bc: f64,
    /// Anticipated cross-coupling q_A in N/m, instead of computing it from --stage.
    #[arg(long, conflicts_with = "stages")]
    pub q_anticipated: Option<f64>,
    #[command(flatten)]
    pub output: OutputArgs,
}

fn parse_stage(text: &str) -> Result<Stage> {
    let v: Vec<f64> = text
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .ok()
        .unwrap_or_default();
    match v.as_slice() {
        [p, d, h] => Ok(Stage {
            power_w: *p,
            diameter_m: *d,
            height_m: *h,
            density_ratio: 1.0,
        }),
        [p, d, h, r] => Ok(Stage {
            power_w: *p,
            diameter_m: *d,
            height_m: *h,
            density_ratio: *r,
        }),
        _ => bail!(
            "--stage '{text}': expected POWER_W:DIAMETER_M:HEIGHT_M[:DENSITY_RATIO], e.g. 2e6:0.35:0.02:1.4"
        ),
    }
}

/// Runs the stability sweep and prints or writes its results.
pub fn run(a: &StabilityArgs) -> Result<()> {
    let rotor = crate::io::load(&a.model)?;
    crate::io::fe_system(&rotor, "stability")?;
    let model = rotor.model();
    let speed = units::parse_speed(&a.speed)?;
    if !(a.q_max.is_finite() && a.q_max > 0.0 && a.q_max <= 1e30) {
        bail!(
            "--q-max {}: must be a positive cross-coupling in N/m, at most 1e30",
            a.q_max
        );
    }
    if a.count < 2 {
        bail!(
            "--count {}: at least 2 cross-coupling values are needed",
            a.count
        );
    }
    let q_anticipated = if let Some(q) = a.q_anticipated {
        Some(q)
    } else if a.stages.is_empty() {
        None
    } else {
        let stages: Vec<Stage> = a
            .stages
            .iter()
            .map(|s| parse_stage(s))
            .collect::<Result<_>>()?;
        Some(anticipated_cross_coupling(
            &stages,
            units::rad_s_to_rpm(speed),
            a.bc,
        )?)
    };
    let opts = StabilityOptions {
        speed_rad_s: speed,
        nodes: a.nodes.clone(),
        q_values: units::linspace(0.0, a.q_max, a.count),
        q_anticipated,
    };
    let r = stability(model, &opts)?;
    if a.output.json {
        outln!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        out!("{}", stability_table(&r));
    }
    if let Some(dir) = &a.output.out {
        write_files(dir, &r)?;
    }
    Ok(())
}

fn write_files(dir: &Path, r: &StabilityResult) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create directory", dir.display()))?;
    crate::io::write(dir, "stability.csv", &stability_csv(r))?;
    crate::io::write(dir, "stability.svg", &stability_svg(r))
}
