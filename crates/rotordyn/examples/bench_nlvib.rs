//! rotordyn's harmonic balance beside NLvib's (bench/nlvib/run.sh).
//!
//! `bench_nlvib MODEL.toml NLVIB.csv FROM TO H FORCE [POINTS]`: MODEL is the rotordyn model of
//! the NLvib example (a Jeffcott rotor with cubic springs, forced by FORCE cos Ωt along x at
//! node 0), NLVIB.csv NLvib's branch (one row per point: its harmonics of the nonlinear DOFs in
//! NLvib's order, which is rotordyn's block layout, then Ω). For every NLvib point rotordyn
//! solves its own harmonic balance at that Ω from that point; the largest difference of the
//! harmonics, relative to their largest value, says whether both codes have the same branch.
//! Then rotordyn's own continuation of FROM → TO is timed (best wall time of the runs and CPU
//! time per run, with and without Hill stability) and its folds and peak are printed beside NLvib's largest sample.

use std::time::Instant;

use rotordyn::analysis::hb::{self, ContinuationOptions, FeExcitation, FeHb, HbForce, HbOptions};
use rotordyn::assembly::nonlinear_build::build_nonlinear;
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::model::Model;

/// CPU time of this process (user + system), s, from /proc/self/stat (clock ticks of 10 ms).
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name in parentheses; utime and stime are fields 14 and 15.
    let rest = s.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    if a.len() < 7 {
        return Err("usage: bench_nlvib MODEL.toml NLVIB.csv FROM TO H FORCE [POINTS]".into());
    }
    let model = Model::from_file(&a[1])?;
    let rows: Vec<Vec<f64>> = std::fs::read_to_string(&a[2])?
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').map(|v| v.trim().parse::<f64>()).collect())
        .collect::<Result<_, _>>()?;
    let (from, to): (f64, f64) = (a[3].parse()?, a[4].parse()?);
    let h: usize = a[5].parse()?;
    let force: f64 = a[6].parse()?;
    let points: usize = a.get(7).map_or(Ok(50), |p| p.parse())?;
    let sys = RotorSystem::assemble(&model)?;
    let exc = FeExcitation {
        forces: vec![HbForce {
            node: 0,
            dof: Dof::X,
            amplitude: force,
            order: 1.0,
            phase_deg: 0.0,
        }],
        ..Default::default()
    };
    let fe = FeHb::new(&sys, build_nonlinear(&model, &sys)?, &exc, &[])?;
    let opts = HbOptions {
        harmonics: h,
        tolerance: 1e-12,
        ..Default::default()
    };
    let plain = HbOptions {
        stability: false,
        ..opts.clone()
    };
    let mut worst = 0.0f64;
    let mut worst_at = 0.0;
    let mut nl_peak = (0.0f64, 0.0);
    for r in &rows {
        let (x, w) = (&r[..r.len() - 1], r[r.len() - 1]);
        let p = hb::solve(&fe, w, &plain, Some(x))?;
        let big = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let d = p
            .coefficients
            .iter()
            .zip(x)
            .fold(0.0f64, |m, (u, v)| m.max((u - v).abs()))
            / big;
        if d > worst {
            worst = d;
            worst_at = w;
        }
        // First harmonic of the first coordinate (NLvib's amplitude a of example 01).
        let nc = x.len() / (2 * h + 1);
        let a1 = x[nc].hypot(x[2 * nc]);
        if a1 > nl_peak.0 {
            nl_peak = (a1, w);
        }
    }
    println!(
        "agreement: {} NLvib points, largest difference of the harmonics {worst:.2e} (relative, at Ω = {worst_at:.6})",
        rows.len()
    );
    let cont = ContinuationOptions {
        from,
        to,
        points,
        ..Default::default()
    };
    for (name, o) in [
        ("without stability", &plain),
        ("with Hill stability", &opts),
    ] {
        let mut best = f64::INFINITY;
        let mut branch = None;
        // Best wall time of 5 runs, and the CPU time per run over at least 2 s of CPU (the
        // machine may be shared: CPU time is what the work costs).
        let (c0, mut runs) = (cpu_seconds(), 0usize);
        while runs < 5 || cpu_seconds() - c0 < 2.0 {
            let t = Instant::now();
            let b = hb::continue_speed(&fe, o, &cont)?;
            best = best.min(t.elapsed().as_secs_f64());
            branch = Some(b);
            runs += 1;
        }
        let cpu = (cpu_seconds() - c0) / runs as f64;
        let b = branch.expect("five runs");
        let nc = b.nonlinear_coordinates;
        let peak = b
            .points
            .iter()
            .map(|p| {
                let c = &p.coefficients;
                (c[nc].hypot(c[2 * nc]), p.parameter)
            })
            .fold((0.0f64, 0.0), |m, v| if v.0 > m.0 { v } else { m });
        println!(
            "rotordyn {name}: {} points in {:.6} s (best of {runs}), CPU {:.6} s per run; largest sample a = {:.6} at Ω = {:.6}",
            b.points.len(),
            best,
            cpu,
            peak.0,
            peak.1
        );
        for f in &b.bifurcations {
            println!(
                "  {} at Ω = {:.10}, multiplier {:.6} {:+.6}i",
                f.kind.name(),
                f.parameter,
                f.multiplier_re,
                f.multiplier_im
            );
        }
    }
    println!(
        "NLvib: largest sample a = {:.6} at Ω = {:.6}",
        nl_peak.0, nl_peak.1
    );
    Ok(())
}
