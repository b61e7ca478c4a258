//! The seed paper's lumped blade–rotor–bearing model (`examples::brsb_rub_benchmark()`) with two
//! squeeze-film dampers (stations 1 and 3) and blade-tip/casing rub on every blade, for the
//! scipy comparison `bench/scipy/bench_brsb.py`:
//! writes the constant pieces (rotor m, c, g, k, blade matrices, coupling vectors,
//! eccentricities, SFD and rub parameters), check values (M, C, K, f at one instant, element
//! forces at a few states), and rotordyn's own timings and end states (DOPRI5 and HHT-α at
//! each tolerance, and a DOPRI5 reference at rtol 1e-11) to a JSON file.
//!
//! `cargo run --release -p rotordyn --example export_brsb -- --out /tmp/brsb.json
//!  [--revs 50] [--speed 1000] [--repeat 3] [--rtols 1e-6,1e-8] [--hht-rtols 1e-9,1e-10]
//!  [--sdirk-rtols 1e-6,1e-8] [--hairer-wanner] [--newton-tol 0.1] [--jacobian-reuse 0]
//!  [--eval-rate] [--reference FILE]`
//! (`--eval-rate`: only print system evaluations per second and exit; `--reference FILE`:
//! take the reference from an earlier export of the same run)

use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::nonlinear_build::build_lumped_nonlinear;
use rotordyn::elements::blade_rub::BladeRubParams;
use rotordyn::elements::nonlinear::{evaluate_owned, NlInput, NonlinearElement};
use rotordyn::elements::sfd::SfdParams;
use rotordyn::integrate::bladed::BladedTransient;
use rotordyn::integrate::{dopri5, hht, DopriOptions, HhtOptions, OutputSpec, SpeedProfile};
use rotordyn::integrate::{sdirk, SdirkOptions};
use rotordyn::integrate::{NewtonControl, StepControl};
use rotordyn::integrate::{SecondOrderSystem, TransientResult};
use rotordyn::model::nonlinear::CasingGap;
use rotordyn::model::Model;
use serde_json::{json, Value};
use std::time::Instant;

fn arg<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> T {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn mat(m: &faer::Mat<f64>) -> Value {
    json!((0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<_>>())
        .collect::<Vec<_>>())
}

/// The SFD parameters of the benchmark model (both dampers alike).
fn sfd_params(model: &Model) -> SfdParams {
    model.nonlinear.sfd[0].params.clone()
}

/// The casing parameters of the benchmark model, with the clearance set from its gap.
fn rub_params(model: &Model) -> BladeRubParams {
    let spec = &model.nonlinear.blade_rub[0];
    let mut p = spec.params.clone();
    if let CasingGap::Clearance(c) = spec.gap {
        p.clearance = c;
    }
    p
}

/// SFDs at stations 1 and 3 and tip rub on every blade, built from the model's tables.
fn elements(model: &Model, sys: &BladedSystem) -> Vec<Box<dyn NonlinearElement>> {
    build_lumped_nonlinear(model, sys).expect("nonlinear elements")
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out_path: String = arg(&args, "--out", "/tmp/brsb.json".to_string());
    let revs: f64 = arg(&args, "--revs", 50.0);
    let speed: f64 = arg(&args, "--speed", 1000.0);
    let repeat: usize = arg(&args, "--repeat", 3);
    let rtols: Vec<f64> = arg(&args, "--rtols", "1e-6,1e-8".to_string())
        .split(',')
        .filter_map(|s| s.parse().ok())
        .collect();
    let model = rotordyn::model::examples::brsb_rub_benchmark();
    let lumped = model.lumped.as_ref().expect("lumped");
    let row = lumped.blades.as_ref().expect("blades");
    let tip_radius = row.geometry.root_radius + row.geometry.length;
    let sys = BladedSystem::from_lumped(lumped).expect("bladed system");
    let n = sys.n();
    let nr = sys.n_rotor();
    let duration = revs * std::f64::consts::TAU / speed;

    // Constant pieces.
    let stages: Vec<Value> = sys
        .stages
        .iter()
        .enumerate()
        .map(|(si, st)| {
            json!({
                "x": st.x, "y": st.y, "phi": st.phi, "angles": st.angles,
                "in_plane": st.direction == rotordyn::elements::blade::Direction::InPlane,
                "blades": st.blades.iter().enumerate().map(|(bi, bl)| json!({
                    "offset": sys.blade_offset(si, bi),
                    "m": mat(&bl.m), "k": mat(&bl.k), "kg": mat(&bl.kg), "ms": mat(&bl.ms),
                    "c": mat(&bl.c), "p_n": bl.p_n, "p_rn": bl.p_rn, "mass": bl.mass,
                    "s1": bl.s1, "s2": bl.s2,
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let ecc: Vec<Value> = sys
        .eccentricities
        .iter()
        .map(|e| json!({"x": e.x, "y": e.y, "phi": e.phi, "me": e.me, "me2": e.me2, "phase": e.phase}))
        .collect();
    let sp = sfd_params(&model);
    let rp = rub_params(&model);
    let nl = elements(&model, &sys);

    // Check values: matrices and forcing at one instant; element forces at a few states.
    let (a0, w0, al0) = (0.7, speed, 30.0);
    let pm = sys.periodic_matrices(a0, w0, al0);
    let f0 = sys.forcing(a0, w0, al0);
    let states: Vec<(Vec<f64>, Vec<f64>)> = (0..4)
        .map(|k| {
            let s = k as f64;
            let q: Vec<f64> = (0..n)
                .map(|i| 4e-5 * ((1.3 * i as f64 + 0.7 * s).sin() + 0.4 * s.cos()))
                .collect();
            let v: Vec<f64> = (0..n)
                .map(|i| 2e-2 * (0.9 * i as f64 - 0.3 * s).cos())
                .collect();
            (q, v)
        })
        .collect();
    let mut checks = Vec::new();
    for (k, (q, v)) in states.iter().enumerate() {
        let mut forces = Vec::new();
        let n_sfd = model.nonlinear.sfd.len();
        for (e, el) in nl.iter().enumerate() {
            let d = el.dofs();
            let lq: Vec<f64> = d.iter().map(|&i| q[i]).collect();
            let lv: Vec<f64> = d.iter().map(|&i| v[i]).collect();
            let inp = NlInput {
                t: 0.0,
                angle: 0.3 + k as f64,
                speed,
                q: &lq,
                v: &lv,
            };
            let (f, _, _) = evaluate_owned(el.as_ref(), &inp);
            // build_lumped_nonlinear's order: the SFDs, then one rub per blade.
            let (kind, blade) = if e < n_sfd {
                ("sfd", None)
            } else {
                ("blade_rub", Some(e - n_sfd))
            };
            forces.push(
                json!({"label": el.label(), "kind": kind, "blade": blade, "dofs": d, "f": f}),
            );
        }
        checks.push(
            json!({"angle": 0.3 + k as f64, "speed": speed, "q": q, "v": v, "forces": forces}),
        );
    }

    // rotordyn runs: start at rest at the origin (gravity and unbalance switch on at t = 0).
    let out = OutputSpec::uniform(0.0, duration, 1);
    let zero = vec![0.0; n];
    if args.iter().any(|a| a == "--eval-rate") {
        eval_rate(&model, &sys, lumped, speed, &states[1]);
        return;
    }
    let make = || {
        BladedTransient::new(
            BladedSystem::from_lumped(lumped).unwrap(),
            SpeedProfile::Constant(speed),
            elements(&model, &sys),
        )
        .expect("transient")
    };
    let timed = |reps: usize, f: &dyn Fn(&mut BladedTransient) -> TransientResult| {
        let mut best = f64::INFINITY;
        let mut last = None;
        for _ in 0..reps {
            let mut s = make();
            let t = Instant::now();
            let r = f(&mut s);
            best = best.min(t.elapsed().as_secs_f64());
            last = Some(r);
            if best > 5.0 {
                break; // long runs: one repetition (run-to-run noise is small against 5 s)
            }
        }
        let r = last.unwrap();
        let k = r.len() - 1;
        json!({"best_s": best, "steps": r.stats.steps, "rejected": r.stats.rejected,
               "evaluations": r.stats.evaluations, "factorizations": r.stats.factorizations,
               "newton_iterations": r.stats.newton_iterations, "q_end": r.q_row(k), "v_end": r.v_row(k)})
    };
    let dop = |rtol: f64| DopriOptions {
        step: StepControl {
            rtol,
            atol: rtol * 1e-3,
            atol_v: rtol,
            ..Default::default()
        },
    };
    // `--reference FILE`: reuse the reference of an earlier export of the same run.
    let reference = match args.iter().position(|a| a == "--reference") {
        Some(i) => {
            let old: Value =
                serde_json::from_str(&std::fs::read_to_string(&args[i + 1]).expect("reference"))
                    .expect("reference json");
            assert_eq!(
                old["duration_s"].as_f64(),
                Some(duration),
                "other run length"
            );
            old["rotordyn"]["reference"].clone()
        }
        None => timed(1, &|s| {
            dopri5(s, 0.0, &zero, &zero, &out, &dop(1e-11)).expect("reference")
        }),
    };
    let mut runs = Vec::new();
    for &rtol in &rtols {
        let mut r = timed(repeat, &|s| {
            dopri5(s, 0.0, &zero, &zero, &out, &dop(rtol)).expect("dopri5")
        });
        r["method"] = "DOPRI5".into();
        r["rtol"] = rtol.into();
        runs.push(r);
        let ho = HhtOptions {
            alpha: -0.05,
            step: StepControl {
                rtol,
                atol: rtol * 1e-3,
                atol_v: rtol,
                ..Default::default()
            },
            ..Default::default()
        };
        let mut r = timed(repeat, &|s| {
            hht(s, 0.0, &zero, &zero, &out, &ho).expect("hht")
        });
        r["method"] = "HHT-α (α = −0.05)".into();
        r["rtol"] = rtol.into();
        runs.push(r);
    }
    // Extra HHT-α-only tolerances (tighter, to match the accuracy of the explicit runs).
    let hht_rtols: Vec<f64> = arg(&args, "--hht-rtols", String::new())
        .split(',')
        .filter_map(|s| s.parse().ok())
        .collect();
    for &rtol in &hht_rtols {
        let ho = HhtOptions {
            alpha: -0.05,
            step: StepControl {
                rtol,
                atol: rtol * 1e-3,
                atol_v: rtol,
                ..Default::default()
            },
            ..Default::default()
        };
        let mut r = timed(repeat, &|s| {
            hht(s, 0.0, &zero, &zero, &out, &ho).expect("hht")
        });
        r["method"] = "HHT-α (α = −0.05)".into();
        r["rtol"] = rtol.into();
        runs.push(r);
    }
    // SDIRK (L-stable, order 4) tolerances.
    let sdirk_rtols: Vec<f64> = arg(&args, "--sdirk-rtols", String::new())
        .split(',')
        .filter_map(|s| s.parse().ok())
        .collect();
    for &rtol in &sdirk_rtols {
        let so = SdirkOptions {
            scheme: if args.iter().any(|a| a == "--hairer-wanner") {
                rotordyn::integrate::SdirkScheme::HairerWanner
            } else {
                Default::default()
            },
            step: StepControl {
                rtol,
                atol: rtol * 1e-3,
                atol_v: rtol,
                ..Default::default()
            },
            jacobian_reuse: arg(&args, "--jacobian-reuse", 0.0),
            newton: NewtonControl {
                tol: arg(&args, "--newton-tol", 0.1),
                ..NewtonControl::SDIRK
            },
            ..Default::default()
        };
        let mut r = timed(repeat, &|s| {
            sdirk(s, 0.0, &zero, &zero, &out, &so).expect("sdirk")
        });
        r["method"] = "SDIRK4 (ESDIRK4(3)6L)".into();
        r["rtol"] = rtol.into();
        let err = r["q_end"]
            .as_array()
            .unwrap()
            .iter()
            .zip(reference["q_end"].as_array().unwrap())
            .map(|(a, b)| (a.as_f64().unwrap() - b.as_f64().unwrap()).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "sdirk rtol {rtol:e}: {:.3} s, error {err:.2e} m, {} steps, {} rejected, {} evaluations, {} factorizations",
            r["best_s"], r["steps"], r["rejected"], r["evaluations"], r["factorizations"]
        );
        runs.push(r);
    }
    let js = json!({
        "n": n, "n_rotor": nr, "speed_rad_s": speed, "revs": revs, "duration_s": duration,
        "rotor": {"m": mat(&sys.m), "c": mat(&sys.c), "g": mat(&sys.g), "k": mat(&sys.k),
                  "rotor_force": sys.rotor_force, "torsion": sys.torsion, "gravity": sys.gravity},
        "stages": stages, "eccentricities": ecc,
        "sfd": {"dofs": [[0, 1], [5, 6]], "radius": sp.radius, "length": sp.length,
                "clearance": sp.clearance, "viscosity": sp.viscosity, "film": "pi",
                "eps_max": sp.eps_max, "k_contact": sp.contact.stiffness,
                "c_contact": sp.contact.damping, "depth": sp.contact.depth},
        "blade_rub": {"clearance": rp.clearance, "k": rp.contact.stiffness, "c": rp.contact.damping,
                      "depth": rp.contact.depth, "friction": rp.friction, "v_eps": rp.v_eps,
                      "offset": rp.offset, "tip_radius": tip_radius,
                      "dofs": nl[2..].iter().map(|e| e.dofs().to_vec()).collect::<Vec<_>>(),
                      "hub_angles": sys.stages[0].angles},
        "check_instant": {"angle": a0, "speed": w0, "accel": al0, "M": mat(&pm.m), "C": mat(&pm.c),
                          "K": mat(&pm.k), "f": f0},
        "check_states": checks,
        "rotordyn": {"reference": reference, "runs": runs, "dim": make().dim()},
    });
    std::fs::write(&out_path, js.to_string()).expect("write");
    eprintln!("wrote {out_path}");
}

/// Prints evaluations per second of `acceleration`, `residual` and `factor_newton` +
/// `solve_newton` on the benchmark system at one state (`--eval-rate`).
fn eval_rate(
    model: &Model,
    sys: &BladedSystem,
    lumped: &rotordyn::model::lumped::LumpedModel,
    speed: f64,
    (q, v): &(Vec<f64>, Vec<f64>),
) {
    let mut s = BladedTransient::new(
        BladedSystem::from_lumped(lumped).unwrap(),
        SpeedProfile::Constant(speed),
        elements(model, sys),
    )
    .expect("transient");
    let n = sys.n();
    let mut a = vec![0.0; n];
    let mut r = vec![0.0; n];
    let reps = 20_000;
    let rate = |f: &mut dyn FnMut(usize)| {
        let t = Instant::now();
        for k in 0..reps {
            f(k);
        }
        reps as f64 / t.elapsed().as_secs_f64()
    };
    let acc = rate(&mut |k| s.acceleration(1e-6 * k as f64, q, v, &mut a).unwrap());
    let res = rate(&mut |k| s.residual(1e-6 * k as f64, q, v, &a, &mut r).unwrap());
    // Newton iterations of one stage: residuals at one time (matrices reused).
    let res_same_t = rate(&mut |_| s.residual(1e-3, q, v, &a, &mut r).unwrap());
    s.factor_newton(1e-3, q, v, &a, 1.0, 1e-6, 1e-12).unwrap();
    let solve = rate(&mut |_| {
        r.copy_from_slice(&a);
        s.solve_newton(&mut r).unwrap();
    });
    let newton = rate(&mut |k| {
        s.factor_newton(1e-6 * k as f64, q, v, &a, 1.0, 1e-6, 1e-12)
            .unwrap();
        r.copy_from_slice(&a);
        s.solve_newton(&mut r).unwrap();
    });
    let mut pm = sys.periodic_matrices(0.0, speed, 0.0);
    let mut f = vec![0.0; n];
    let assembly = rate(&mut |k| {
        let eta = 1e-3 * k as f64;
        sys.periodic_matrices_into(eta, speed, 0.0, &mut pm);
        sys.forcing_into(eta, speed, 0.0, &mut f);
    });
    println!(
        "{}",
        json!({"n": n, "assembly_per_s": assembly, "acceleration_per_s": acc, "residual_per_s": res,
               "factor_and_solve_newton_per_s": newton,
               "residual_same_t_per_s": res_same_t, "solve_newton_per_s": solve})
    );
}
