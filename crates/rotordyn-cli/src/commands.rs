//! The subcommands: read a model, run an analysis, print or write its results.

use std::path::Path;

use anyhow::{bail, Context, Result};
use rotordyn::analysis::{self, CampbellOptions, ModalOptions, UcsOptions};
use rotordyn::model::examples;
use rotordyn::output::campbell_out::{campbell_table, write_campbell_files};
use rotordyn::output::{csv_out, modal_out, plots, table};
use rotordyn::units;

use crate::io::{load, out_dir, print_json, progress, speeds_done, write};
use crate::OutputArgs;

/// Writes a built-in example model.
pub fn example(name: &str, output: Option<&Path>) -> Result<()> {
    let text = match name {
        "friswell" | "friswell_5_9_1" => examples::FRISWELL_TOML,
        "brsb" => examples::BRSB_TOML,
        "fan" | "fan_disk" => examples::FAN_DISK_TOML,
        "compressor" => examples::ROSS_COMPRESSOR_TOML,
        "sfd" | "sfd_rotor" => examples::SFD_ROTOR_TOML,
        "duffing" => examples::DUFFING_TOML,
        "period-doubling" | "period_doubling" => examples::PERIOD_DOUBLING_TOML,
        other => bail!(
            "unknown example '{other}'; available: friswell, brsb, fan, compressor, sfd, \
             duffing, period-doubling"
        ),
    };
    match output {
        Some(p) => rotordyn::output::atomic::write(p, text.as_bytes())?,
        None => out!("{text}"),
    }
    Ok(())
}

/// Validates a model and prints its summary.
pub fn check(path: &Path, json: bool) -> Result<()> {
    let rotor = load(path)?;
    let summary = serde_json::to_value(rotor.summary()?)?;
    if json {
        return print_json(&summary);
    }
    outln!("{}: valid", path.display());
    for (k, v) in summary.as_object().into_iter().flatten() {
        outln!("  {k:20} {v}");
    }
    Ok(())
}

/// Modal analysis at one speed.
pub fn modal(path: &Path, speed: &str, modes: usize, out: &OutputArgs) -> Result<()> {
    let rotor = load(path)?;
    let w = units::parse_speed(speed).context("--speed")?;
    if let Some(sys) = rotor.fe() {
        crate::io::warn_tables(sys, w, w);
    }
    let opts = ModalOptions {
        speed_rad_s: w,
        n_modes: Some(modes),
        ..Default::default()
    };
    let r = analysis::modal(&rotor, &opts)?;
    if out.json {
        print_json(&r)?;
    } else {
        out!("{}", modal_out::modal_table(&r));
    }
    if let Some(dir) = &out.out {
        out_dir(dir)?;
        modal_out::write_modal_files(dir, &r, &rotor)?;
    }
    Ok(())
}

/// Campbell diagram over a speed range.
pub fn campbell(
    path: &Path,
    speeds: &str,
    modes: usize,
    orders: &[f64],
    out: &OutputArgs,
) -> Result<()> {
    if let Some(dir) = &out.out {
        // Claimed before the sweep: an interrupted run's manifest lands here.
        out_dir(dir)?;
    }
    let rotor = load(path)?;
    let speeds = units::parse_speed_range(speeds).context("--speeds")?;
    let orders = crate::parse::orders(orders)?;
    if let (Some(sys), Some(lo), Some(hi)) = (rotor.fe(), speeds.first(), speeds.last()) {
        crate::io::warn_tables(sys, lo.min(*hi), lo.max(*hi));
    }
    let opts = CampbellOptions {
        speeds_rad_s: speeds,
        n_modes: modes,
        orders,
        ..Default::default()
    };
    let n = opts.speeds_rad_s.len() as u64;
    let bar = progress(n);
    let c = analysis::campbell(&rotor, &opts, &speeds_done(&bar, n))?;
    bar.finish_and_clear();
    if out.json {
        print_json(&c)?;
    } else {
        out!("{}", campbell_table(&c));
    }
    if let Some(dir) = &out.out {
        out_dir(dir)?;
        write_campbell_files(dir, &c, &opts.orders)?;
    }
    Ok(())
}

/// Undamped critical speed map.
pub fn ucs(path: &Path, stiffness: &str, modes: usize, map: &str, out: &OutputArgs) -> Result<()> {
    let map = match map {
        "synchronous" => analysis::UcsMap::Synchronous,
        "standstill" => analysis::UcsMap::Standstill,
        other => bail!("--map '{other}': expected synchronous or standstill"),
    };
    let rotor = load(path)?;
    let sys = crate::io::fe_system(&rotor, "ucs")?;
    let parts: Vec<&str> = stiffness.split(':').collect();
    let parsed: Option<(f64, f64, usize)> = match parts.as_slice() {
        [a, b, n] => a
            .parse()
            .ok()
            .zip(b.parse().ok())
            .zip(n.parse().ok())
            .map(|((a, b), n)| (a, b, n)),
        _ => None,
    };
    let Some((a, b, n)) =
        parsed.filter(|(a, b, n)| *a > 0.0 && b > a && *b <= 1e30 && (2..=10_000).contains(n))
    else {
        bail!("--stiffness '{stiffness}': expected FROM:TO:COUNT in N/m with 0 < FROM < TO ≤ 1e30 and COUNT from 2 to 10000");
    };
    let u = analysis::ucs(
        sys,
        &UcsOptions {
            stiffness: units::logspace(a, b, n),
            n_modes: modes,
            map,
        },
    )?;
    if out.json {
        print_json(&u)?;
    } else {
        out!("{}", table::ucs_table(&u));
    }
    if let Some(dir) = &out.out {
        out_dir(dir)?;
        csv_out::write_ucs(dir, &u)?;
        write(dir, "ucs.svg", &plots::ucs_svg(&u))?;
    }
    Ok(())
}
