//! `rotordyn hb`: periodic responses of a finite-element rotor with nonlinear elements by
//! harmonic balance, continued over a speed range, with Floquet stability and bifurcations.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use rotordyn::analysis::hb::{
    continue_speed, switch_period_doubling, BifurcationKind, Branch, ContinuationOptions,
    FeExcitation, FeHb, HbOptions,
};
use rotordyn::output::hb_out;
use rotordyn::units;

use crate::io::{out_dir, print_json};
use crate::OutputArgs;

/// Arguments of `rotordyn hb`.
#[derive(clap::Args)]
pub struct HbArgs {
    /// Model file (native or ROSS; finite-element rotor with nonlinear elements).
    model: PathBuf,
    /// Speed range FROM:TO[:COUNT] (rpm by default; rpm, rad/s, hz; a unit on TO alone applies
    /// to FROM). The branch is continued from FROM to TO through folds with at least about
    /// COUNT points (default 50), more where it bends.
    #[arg(long)]
    speeds: String,
    /// Harmonics H of the base frequency Ω/ν.
    #[arg(long, default_value_t = 5)]
    harmonics: usize,
    /// ν: base frequency Ω/ν (1 synchronous, 2 period-2 orbits, …).
    #[arg(long, default_value_t = 1)]
    subharmonic: usize,
    /// Time samples per period of the alternating frequency–time evaluation (default: the
    /// power of two ≥ 4H+1, at least 16).
    #[arg(long)]
    samples: Option<usize>,
    /// Unbalance NODE:MAGNITUDE[:PHASE_DEG], magnitude in kg·m or with a unit (100g·mm, 0.5oz·in) (repeatable; phase from x toward y).
    #[arg(long = "unbalance", value_name = "NODE:KGM:DEG")]
    unbalances: Vec<String>,
    /// Harmonic force NODE:DOF:AMPLITUDE[:ORDER[:PHASE_DEG]]: A cos(r Ω t + φ) at order r of the
    /// speed (default 1), A 0-peak in N (N·m on rx, ry, rz); r·ν must be a whole number ≤ H
    /// (repeatable).
    #[arg(long = "force", value_name = "NODE:DOF:A:ORDER:DEG")]
    forces: Vec<String>,
    /// Gravity along −y (9.80665 m/s²), the constant harmonic.
    #[arg(long)]
    gravity: bool,
    /// Nodes whose orbits are reported, comma separated (default: the nodes of the nonlinear
    /// elements and unbalances).
    #[arg(long, value_delimiter = ',')]
    nodes: Vec<usize>,
    /// Skip the Floquet stability (Hill's method) and the bifurcations it finds.
    #[arg(long)]
    no_stability: bool,
    /// Fixed-interface modes of the stability model beside the nonlinear DOFs.
    #[arg(long, default_value_t = 8)]
    stability_modes: usize,
    /// Harmonics of the Hill matrix (default: H).
    #[arg(long)]
    stability_harmonics: Option<usize>,
    /// Newton tolerance on the residual relative to the force scale.
    #[arg(long, default_value_t = 1e-10)]
    tolerance: f64,
    /// Stop the continuation after this many points.
    #[arg(long, default_value_t = 5000)]
    max_points: usize,
    /// At each located period doubling, switch onto the period-2ν branch (ν and H doubled)
    /// and continue it over the speed range (JSON `period_doubling_branches`; with --out the
    /// files of each in DIR/period_doubling_N/).
    #[arg(long)]
    switch_pd: bool,
    #[command(flatten)]
    output: OutputArgs,
}

/// FROM, TO (rad/s) and COUNT of `--speeds`.
fn speeds(text: &str) -> Result<(f64, f64, usize)> {
    let p: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&p.len()) {
        bail!("--speeds '{text}': expected FROM:TO[:COUNT], e.g. 1000:12000rpm:60");
    }
    let count = match p.get(2) {
        Some(c) => c
            .trim()
            .parse::<usize>()
            .ok()
            .filter(|&c| c >= 2)
            .with_context(|| {
                format!("--speeds '{text}': COUNT '{c}' must be a whole number ≥ 2")
            })?,
        None => 50,
    };
    let (from, to) = match units::parse_speed_range(&format!("{}:{}:2", p[0], p[1])) {
        Ok(v) => (v[0], v[1]),
        // A decreasing range: parse the ends on their own.
        Err(_) => (
            units::parse_speed(p[0]).context("--speeds FROM")?,
            units::parse_speed(p[1]).context("--speeds TO")?,
        ),
    };
    if !(from > 0.0 && to > 0.0) || from == to {
        bail!("--speeds '{text}': FROM and TO must be different speeds > 0");
    }
    Ok((from, to, count))
}

use crate::parse::parse_order_force as force;

/// Runs the subcommand.
pub fn run(a: &HbArgs) -> Result<()> {
    let (from, to, count) = speeds(&a.speeds)?;
    let rotor = crate::io::load(&a.model)?;
    let sys = rotor.time_invariant_fe_for("harmonic balance")?;
    let nl = rotor.nonlinear_elements(None)?;
    if nl.is_empty() {
        bail!(
            "{}: the model has no nonlinear element ([[sfd]], [[rub]], [[ball_bearing]], [[cubic_spring]]); its periodic response is `rotordyn unbalance`",
            a.model.display()
        );
    }
    let exc = FeExcitation {
        unbalances: a
            .unbalances
            .iter()
            .map(|u| crate::parse::parse_unbalance(u))
            .collect::<Result<Vec<_>>>()?,
        gravity: a.gravity,
        forces: a
            .forces
            .iter()
            .map(|f| force(f))
            .collect::<Result<Vec<_>>>()?,
    };
    let hbs = FeHb::new(sys, nl, &exc, &a.nodes)?;
    let opts = HbOptions {
        harmonics: a.harmonics,
        subharmonic: a.subharmonic,
        samples: a.samples,
        tolerance: a.tolerance,
        stability: !a.no_stability,
        stability_modes: a.stability_modes,
        stability_harmonics: a.stability_harmonics,
        ..Default::default()
    };
    let cont = ContinuationOptions {
        from,
        to,
        points: count,
        max_points: a.max_points,
        locate: true,
    };
    if a.switch_pd && a.no_stability {
        bail!("--switch-pd needs the Floquet multipliers that find the period doublings: drop --no-stability");
    }
    let branch = continue_speed(&hbs, &opts, &cont)?;
    for w in &branch.warnings {
        eprintln!("warning: {w}");
    }
    let mut switched = vec![];
    if a.switch_pd {
        let pds: Vec<_> = branch
            .bifurcations
            .iter()
            .filter(|f| f.kind == BifurcationKind::PeriodDoubling && f.located)
            .collect();
        if pds.is_empty() {
            eprintln!("warning: --switch-pd: no located period doubling on the branch");
        }
        for pd in pds {
            // A period-2 bubble joins two doublings: the branch from the first already ends
            // (a branch point of its own) at the second.
            let w = pd.speed_rad_s;
            let seen = switched.iter().find(|(_, b): &&(f64, Branch)| {
                b.bifurcations.iter().any(|f| {
                    f.kind == BifurcationKind::BranchPoint && (f.speed_rad_s - w).abs() <= 1e-4 * w
                })
            });
            if let Some((from, _)) = seen {
                eprintln!(
                    "note: --switch-pd: the period-2 branch from {from:.6} rad/s ends at the period doubling at {w:.6} rad/s; not switched again"
                );
                continue;
            }
            match switch_period_doubling(&hbs, &opts, pd, &cont) {
                Ok(b) => switched.push((w, b)),
                // The period-ν branch stands; say why this switch gave nothing.
                Err(e) => eprintln!("warning: --switch-pd at {w:.6} rad/s: {e}"),
            }
        }
    }
    if a.output.json {
        let mut doc = serde_json::to_value(hb_out::hb_json(&branch))?;
        if a.switch_pd {
            doc["period_doubling_branches"] = switched
                .iter()
                .map(|(w, b)| {
                    let mut v = serde_json::to_value(hb_out::hb_json(b))?;
                    v["from_speed_rad_s"] = (*w).into();
                    v["subharmonic"] = b.subharmonic.into();
                    v["harmonics"] = b.harmonics.into();
                    Ok(v)
                })
                .collect::<Result<Vec<_>>>()?
                .into();
        }
        print_json(&doc)?;
    } else {
        out!("{}", hb_out::hb_table(&branch));
        for (w, b) in &switched {
            out!(
                "\nPeriod-{} branch from the period doubling at {w:.6} rad/s ({:.2} rpm):\n{}",
                b.subharmonic,
                units::rad_s_to_rpm(*w),
                hb_out::hb_table(b)
            );
        }
    }
    if let Some(dir) = &a.output.out {
        out_dir(dir)?;
        hb_out::write_hb(dir, &branch)?;
        for (i, (_, b)) in switched.iter().enumerate() {
            let sub = dir.join(format!("period_doubling_{}", i + 1));
            out_dir(&sub)?;
            hb_out::write_hb(&sub, b)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rotordyn::assembly::Dof;

    #[test]
    fn speeds_and_forces_parse() {
        let (f, t, n) = speeds("1000:3000rpm").unwrap();
        assert!((f - 1000.0 * std::f64::consts::PI / 30.0).abs() < 1e-9);
        assert!((t - 3000.0 * std::f64::consts::PI / 30.0).abs() < 1e-9);
        assert_eq!(n, 50);
        let (f, t, n) = speeds("2rad/s:0.5rad/s:20").unwrap();
        assert_eq!((f, t, n), (2.0, 0.5, 20));
        for bad in ["1000", "0:1000", "1000:1000", "1:2:1", "1:2:x"] {
            assert!(speeds(bad).is_err(), "{bad}");
        }
        let h = force("0:x:0.18").unwrap();
        assert_eq!(
            (h.node, h.dof, h.amplitude, h.order, h.phase_deg),
            (0, Dof::X, 0.18, 1.0, 0.0)
        );
        let h = force("3:RZ:2:2:45").unwrap();
        assert_eq!((h.dof, h.order, h.phase_deg), (Dof::Rz, 2.0, 45.0));
        for bad in ["0:q:1", "0:x", "0:x:1:-1", "a:x:1"] {
            assert!(force(bad).is_err(), "{bad}");
        }
    }
}
