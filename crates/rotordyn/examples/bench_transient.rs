//! Timings of the rub transient `bench/ross/bench_rubbing.py` runs in ROSS, on the same model
//! file: rotor_example_with_damping (ROSS `Rotor.save`), rub at node 12 (clearance 7.95e-5 m,
//! k 1.1e6 N/m, c 40 N·s/m, friction 0.3), unbalance 5e-4 kg·m at node 12 phase −90°,
//! 1200 rpm, 10 000 fixed steps of 1e-4 s (HHT-α with α = 0: Newmark average acceleration),
//! plus adaptive HHT-α and DOPRI5 at `--rtol`. Prints JSON (best of `--repeat`), with each
//! run's error: the largest distance over the run between its node-12 (x, y) and that of a
//! reference, adaptive HHT-α (α = 0) at `--ref-rtol` (checked against 10× tighter), and, for
//! the fixed-step run, the part of it due to the Newton stopping test (against the same
//! fixed steps with `newton_tol` = 1e-10). The same fixed steps with lagged forces
//! (ROSS's scheme: rub force at the previous step's state, one linear solve per step) are
//! the case `newmark_lagged_10000`, with their error against the reference and their
//! difference from the full-Newton fixed-step run.
//!
//! `cargo run --release -p rotordyn --example bench_transient -- [--repeat N] [--rtol 1e-6]
//! [--ref-rtol 1e-9] [--dopri] (DOPRI5 is slow on this stiff FE model: minutes)
//! [--series FILE] [--fixed-only]` (`--fixed-only`: only the fixed-step run, no reference,
//! e.g. to count its instructions with callgrind; with `--lagged`, the lagged-force run)
//! [--no-split] (factor the Newton matrix as one band in the public DOF ordering instead
//! of over the uncoupled lateral, torsion and axial groups)

use rotordyn::analysis::unbalance::Unbalance;
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::elements::contact::{Penalty, DEFAULT_DAMPING_DEPTH};
use rotordyn::elements::nonlinear::NonlinearElement;
use rotordyn::elements::rub::{Friction, Rub, RubParams, DEFAULT_V_EPS};
use rotordyn::integrate::{
    dopri5, hht, required_dofs, CraigBampton, DopriOptions, FeOptions, FeTransient, HhtOptions,
    OutputSpec, SecondOrderSystem, SpeedProfile, TransientResult,
};
use rotordyn::integrate::{NewtonControl, StepControl};
use rotordyn::model::Model;
use std::time::Instant;

const NODE: usize = 12;
const DT: f64 = 1e-4;
const STEPS: usize = 10_000;

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn system(sys: &RotorSystem) -> FeTransient {
    let (opts, nl) = parts(sys);
    let mut s = FeTransient::new(sys, &opts, nl).expect("transient system");
    if std::env::args().any(|a| a == "--no-split") {
        s.set_dof_split(false).expect("unsplit factors");
    }
    s
}

/// Craig–Bampton reduced system: node 12 x, y, unbalance and bearing DOFs kept, `modes` modes.
fn reduced(sys: &RotorSystem, modes: usize) -> FeTransient {
    let (opts, nl) = parts(sys);
    let keep = required_dofs(sys, &opts, &nl).expect("retained DOFs");
    let cb = CraigBampton::new(sys, &keep, modes).expect("craig-bampton");
    cb.transient(sys, &opts, nl).expect("reduced system")
}

fn parts(sys: &RotorSystem) -> (FeOptions, Vec<Box<dyn NonlinearElement>>) {
    let x = sys.dofs.get(NODE, Dof::X).expect("node 12 x");
    let y = sys.dofs.get(NODE, Dof::Y).expect("node 12 y");
    let rub = Rub::new(
        "rub (node 12)",
        [x, y],
        None,
        RubParams {
            clearance: 7.95e-5,
            contact: Penalty {
                stiffness: 1.1e6,
                damping: 40.0,
                depth: DEFAULT_DAMPING_DEPTH,
            },
            friction: 0.3,
            stator: [0.0, 0.0],
            // Shaft element 12: outer diameter 0.019 m.
            radius: 0.0095,
            model: Friction::Smooth,
            v_eps: DEFAULT_V_EPS,
        },
    );
    let opts = FeOptions {
        speed: SpeedProfile::Constant(1200.0 * std::f64::consts::PI / 30.0),
        unbalances: vec![Unbalance {
            node: NODE,
            magnitude_kg_m: 5e-4,
            phase_deg: -90.0,
        }],
        ..Default::default()
    };
    let nl: Vec<Box<dyn NonlinearElement>> = vec![Box::new(rub)];
    (opts, nl)
}

/// Times `run` best of `repeat` (system rebuilt, not timed) and returns the last result.
fn best<F: FnMut(&mut FeTransient) -> TransientResult>(
    system: &dyn Fn() -> FeTransient,
    repeat: usize,
    mut run: F,
) -> (f64, TransientResult) {
    let mut bestt = f64::INFINITY;
    let mut last = None;
    for _ in 0..repeat {
        let mut s = system();
        let t = Instant::now();
        let r = run(&mut s);
        bestt = bestt.min(t.elapsed().as_secs_f64());
        last = Some(r);
    }
    (bestt, last.unwrap())
}

/// Largest distance between the node-12 (x, y) of two runs on the same output times.
fn distance(a: &TransientResult, b: &TransientResult) -> f64 {
    let (ax, ay, bx, by) = (a.q_column(0), a.q_column(1), b.q_column(0), b.q_column(1));
    assert_eq!(ax.len(), bx.len(), "different output times");
    (0..ax.len())
        .map(|k| (ax[k] - bx[k]).hypot(ay[k] - by[k]))
        .fold(0.0, f64::max)
}

fn summary(name: &str, time: f64, r: &TransientResult) -> serde_json::Value {
    let (x, y) = (r.q_column(0), r.q_column(1));
    let rad: Vec<f64> = x.iter().zip(&y).map(|(a, b)| a.hypot(*b)).collect();
    let n = rad.len();
    let last = n - (0.25 / DT) as usize - 1; // last 0.25 s = 5 revolutions
    let mx = |s: &[f64]| s.iter().cloned().fold(0.0, f64::max);
    let mn = |s: &[f64]| s.iter().cloned().fold(f64::INFINITY, f64::min);
    serde_json::json!({
        "case": name, "best_s": time, "method": r.method,
        "steps": r.stats.steps, "rejected": r.stats.rejected,
        "evaluations": r.stats.evaluations, "factorizations": r.stats.factorizations,
        "newton_iterations": r.stats.newton_iterations,
        "peak_radius_m": mx(&rad), "peak_radius_last_5rev_m": mx(&rad[last..]),
        "min_radius_last_5rev_m": mn(&rad[last..]),
        "final_xy_m": [x[n - 1], y[n - 1]],
    })
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let repeat: usize = arg(&args, "--repeat", 3);
    let rtol: f64 = arg(&args, "--rtol", 1e-6);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/ross");
    let model = Model::from_file(root.join("rotor_example_with_damping.toml")).expect("model");
    let sys = RotorSystem::assemble(&model).expect("assemble");
    let probe = {
        let s = system(&sys);
        vec![
            s.index_of(NODE, Dof::X).unwrap(),
            s.index_of(NODE, Dof::Y).unwrap(),
        ]
    };
    let n = system(&sys).dim();
    let bandwidths = system(&sys).bandwidths();
    let (groups, factor_bw) = {
        let s = system(&sys);
        (s.dof_groups(), s.factor_bandwidths())
    };
    let t1 = DT * STEPS as f64;
    // Output on the step grid, node 12 x and y only.
    let out = OutputSpec::uniform(0.0, t1, STEPS).with_dofs(probe);
    let zero = vec![0.0; n];
    let mut cases = Vec::new();

    let fixed = HhtOptions {
        alpha: 0.0,
        step: StepControl {
            fixed_step: Some(DT),
            ..Default::default()
        },
        ..Default::default()
    };
    // Reference: adaptive trapezoidal rule (α = 0) at ref_rtol, and 10× tighter to check it.
    let ref_rtol: f64 = arg(&args, "--ref-rtol", 1e-9);
    let lagged = HhtOptions {
        lagged_force: true,
        ..fixed
    };
    if args.iter().any(|a| a == "--fixed-only") {
        let (name, o) = if args.iter().any(|a| a == "--lagged") {
            ("newmark_lagged_10000", &lagged)
        } else {
            ("newmark_fixed_10000", &fixed)
        };
        let (t, r) = best(&|| system(&sys), repeat, |s| {
            hht(s, 0.0, &zero, &zero, &out, o).expect("hht fixed")
        });
        let c = summary(name, t, &r);
        println!("{}", serde_json::to_string_pretty(&c).unwrap());
        return;
    }
    let reference = |rtol: f64| {
        let o = HhtOptions {
            alpha: 0.0,
            step: StepControl {
                rtol,
                atol: 1e-4 * rtol,
                atol_v: 1e-2 * rtol,
                h_max: 1e-4,
                ..Default::default()
            },
            ..Default::default()
        };
        hht(&mut system(&sys), 0.0, &zero, &zero, &out, &o).expect("reference")
    };
    let t_ref = Instant::now();
    let rref = reference(ref_rtol);
    let t_ref = t_ref.elapsed().as_secs_f64();
    let rref2 = reference(0.1 * ref_rtol);
    let ref_error = distance(&rref, &rref2);
    let error = |c: &mut serde_json::Value, r: &TransientResult| {
        c["error_m"] = distance(r, &rref).into();
    };

    let (t, r) = best(&|| system(&sys), repeat, |s| {
        hht(s, 0.0, &zero, &zero, &out, &fixed).expect("hht fixed")
    });
    let mut c = summary("newmark_fixed_10000", t, &r);
    error(&mut c, &r);
    // The same fixed steps with the Newton iterations converged much further.
    let tight = HhtOptions {
        newton: NewtonControl {
            tol: 1e-10,
            ..fixed.newton
        },
        ..fixed
    };
    let rt = hht(&mut system(&sys), 0.0, &zero, &zero, &out, &tight).expect("hht tight");
    c["newton_error_m"] = distance(&r, &rt).into();
    c["newton_tight_iterations"] = rt.stats.newton_iterations.into();
    cases.push(c);
    let (tl, rl) = best(&|| system(&sys), repeat, |s| {
        hht(s, 0.0, &zero, &zero, &out, &lagged).expect("hht lagged")
    });
    let mut c = summary("newmark_lagged_10000", tl, &rl);
    error(&mut c, &rl);
    c["vs_full_newton_m"] = distance(&rl, &r).into();
    cases.push(c);
    if let Some(path) = args
        .iter()
        .position(|a| a == "--series")
        .and_then(|i| args.get(i + 1))
    {
        let (x, y) = (r.q_column(0), r.q_column(1));
        let dec = |v: &[f64]| v.iter().step_by(10).cloned().collect::<Vec<_>>();
        let js = serde_json::json!({"t_s": dec(&r.times), "x_m": dec(&x), "y_m": dec(&y)});
        std::fs::write(path, js.to_string()).expect("write series");
    }

    // Craig–Bampton reduced model (as ROSS's model_reduction={"num_modes": 12}), same fixed steps.
    let modes: usize = arg(&args, "--modes", 12);
    let red = reduced(&sys, modes);
    let rdim = red.dim();
    let rprobe = vec![
        red.index_of(NODE, Dof::X).unwrap(),
        red.index_of(NODE, Dof::Y).unwrap(),
    ];
    let rout = OutputSpec::uniform(0.0, t1, STEPS).with_dofs(rprobe);
    let rzero = vec![0.0; rdim];
    let (t, r) = best(&|| reduced(&sys, modes), repeat, |s| {
        hht(s, 0.0, &rzero, &rzero, &rout, &fixed).expect("hht reduced")
    });
    let mut c = summary(&format!("newmark_fixed_10000_cb{modes}"), t, &r);
    c["dofs"] = rdim.into();
    error(&mut c, &r);
    cases.push(c);

    let adapt = HhtOptions {
        alpha: -0.05,
        step: StepControl {
            rtol,
            atol: 1e-9,
            h_max: 1e-3,
            ..Default::default()
        },
        ..Default::default()
    };
    let (t, r) = best(&|| system(&sys), repeat, |s| {
        hht(s, 0.0, &zero, &zero, &out, &adapt).expect("hht")
    });
    let mut c = summary(&format!("hht_adaptive_rtol{rtol:e}"), t, &r);
    error(&mut c, &r);
    cases.push(c);

    if args.iter().any(|a| a == "--dopri") {
        let dop = DopriOptions {
            step: StepControl {
                rtol,
                atol: 1e-9,
                ..Default::default()
            },
        };
        let (t, r) = best(&|| system(&sys), repeat.min(2), |s| {
            dopri5(s, 0.0, &zero, &zero, &out, &dop).expect("dopri5")
        });
        let mut c = summary(&format!("dopri5_rtol{rtol:e}"), t, &r);
        error(&mut c, &r);
        cases.push(c);
    }
    let js = serde_json::json!({
        "model": "rotor_example_with_damping", "dofs": n, "steps": STEPS, "dt_s": DT,
        "threads": rayon_threads(), "bandwidths": [bandwidths.0, bandwidths.1],
        "dof_groups": groups, "factor_bandwidths": [factor_bw.0, factor_bw.1],
        "reference": {"method": "hht-alpha, alpha 0, adaptive", "rtol": ref_rtol,
            "steps": rref.stats.steps, "time_s": t_ref,
            "error_vs_rtol_over_10_m": ref_error},
        "results": cases,
    });
    println!("{}", serde_json::to_string_pretty(&js).unwrap());
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}
