//! FE transient: factors split over the uncoupled DOF groups give the results of the
//! unsplit factors, and the lagged-force scheme (ROSS's) converges to the full-Newton
//! solution at first order in the step and equals it without nonlinear elements.

use rotordyn::analysis::unbalance::Unbalance;
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::elements::contact::Penalty;
use rotordyn::elements::nonlinear::NonlinearElement;
use rotordyn::elements::rub::{Friction, Rub, RubParams, DEFAULT_V_EPS};
use rotordyn::integrate::{
    hht, FeOptions, FeTransient, HhtOptions, OutputSpec, SpeedProfile, TransientResult,
};
use rotordyn::integrate::{NewtonControl, StepControl};
use rotordyn::model::{examples, Bearing, Model};

/// The ROSS rub benchmark (bench_transient.rs): rotor_example_with_damping, rub at node 12.
fn ross_rub() -> (RotorSystem, FeOptions, Vec<usize>) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/ross");
    let model = Model::from_file(root.join("rotor_example_with_damping.toml")).unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let xy = vec![
        sys.dofs.get(12, Dof::X).unwrap(),
        sys.dofs.get(12, Dof::Y).unwrap(),
    ];
    let opts = FeOptions {
        speed: SpeedProfile::Constant(1200.0 * std::f64::consts::PI / 30.0),
        unbalances: vec![Unbalance {
            node: 12,
            magnitude_kg_m: 5e-4,
            phase_deg: -90.0,
        }],
        ..Default::default()
    };
    (sys, opts, xy)
}

fn rub(xy: &[usize], rz: Option<usize>, clearance: f64, radius: f64) -> Box<dyn NonlinearElement> {
    Box::new(Rub::new(
        "rub",
        [xy[0], xy[1]],
        rz,
        RubParams {
            clearance,
            contact: Penalty {
                stiffness: 1.1e6,
                damping: 40.0,
                depth: 1e-6,
            },
            friction: 0.3,
            stator: [0.0, 0.0],
            radius,
            model: Friction::Smooth,
            v_eps: DEFAULT_V_EPS,
        },
    ))
}

fn max_diff(a: &TransientResult, b: &TransientResult) -> f64 {
    assert_eq!(a.q.len(), b.q.len());
    a.q.iter()
        .zip(&b.q)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
}

fn max_abs(a: &TransientResult) -> f64 {
    a.q.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn fixed(h: f64) -> HhtOptions {
    HhtOptions {
        alpha: 0.0,
        step: StepControl {
            fixed_step: Some(h),
            ..Default::default()
        },
        ..Default::default()
    }
}

#[test]
fn split_factors_give_the_unsplit_results_on_the_ross_rub() {
    let (sys, opts, xy) = ross_rub();
    let n = sys.n();
    let (h, steps) = (1e-4, 3000);
    let out = OutputSpec::uniform(0.0, h * steps as f64, steps);
    let z = vec![0.0; n];
    let run = |split: bool| {
        let mut fe = FeTransient::new(&sys, &opts, vec![rub(&xy, None, 7.95e-5, 0.0095)]).unwrap();
        fe.set_dof_split(split).unwrap();
        let groups = fe.dof_groups();
        (
            hht(&mut fe, 0.0, &z, &z, &out, &fixed(h)).unwrap(),
            groups,
            fe,
        )
    };
    let (a, ga, fe) = run(true);
    let (b, gb, _) = run(false);
    // Lateral, torsion and axial: nothing couples them (the rub acts on x, y only).
    assert_eq!((ga, gb), (3, 1));
    let (bw, lw) = (fe.factor_bandwidths(), fe.bandwidths());
    assert!(bw.0 < lw.0 && bw.1 < lw.1, "{bw:?} vs {lw:?}");
    let rmax = (0..a.len())
        .map(|k| a.q_row(k)[xy[0]].hypot(a.q_row(k)[xy[1]]))
        .fold(0.0, f64::max);
    assert!(rmax > 7.95e-5, "no contact: {rmax}");
    let d = max_diff(&a, &b);
    eprintln!(
        "split vs unsplit: max |Δq| {d:.3e} (max |q| {:.3e}); bandwidths {bw:?} vs {lw:?}",
        max_abs(&a)
    );
    // Same eliminations on the nonzero entries (the other groups' entries are zeros), so
    // round-off only: 1e-9 of the response over 3000 steps with contact.
    assert!(d <= 1e-9 * max_abs(&a), "{d}");
}

#[test]
fn torsion_friction_couples_the_groups_and_split_still_agrees() {
    // Friswell's rotor with lateral, torsion and axial DOFs; the rub's friction torque
    // couples lateral and torsion, axial stays apart.
    let mut m = examples::friswell_5_9_1(6);
    for b in &mut m.bearings {
        *b = Bearing::isotropic(b.node, 1e6, 300.0, &b.tag);
    }
    let sys = RotorSystem::assemble(&m).unwrap();
    let n = sys.n();
    let xy = vec![
        sys.dofs.get(2, Dof::X).unwrap(),
        sys.dofs.get(2, Dof::Y).unwrap(),
    ];
    let rz = sys.dofs.get(2, Dof::Rz).unwrap();
    let opts = FeOptions {
        speed: SpeedProfile::Constant(300.0),
        unbalances: vec![Unbalance {
            node: 2,
            magnitude_kg_m: 2e-3,
            phase_deg: 0.0,
        }],
        ..Default::default()
    };
    let (h, steps) = (1e-4, 2000);
    let out = OutputSpec::uniform(0.0, h * steps as f64, steps);
    let z = vec![0.0; n];
    let run = |split: bool, torque: bool| {
        let el = rub(&xy, torque.then_some(rz), 2e-5, 0.025);
        let mut fe = FeTransient::new(&sys, &opts, vec![el]).unwrap();
        fe.set_dof_split(split).unwrap();
        let g = fe.dof_groups();
        (hht(&mut fe, 0.0, &z, &z, &out, &fixed(h)).unwrap(), g)
    };
    let (a, ga) = run(true, true);
    let (b, gb) = run(false, true);
    let (_, g_free) = run(true, false);
    assert_eq!((ga, gb, g_free), (2, 1, 3));
    let twist = (0..a.len())
        .map(|k| a.q_row(k)[rz].abs())
        .fold(0.0, f64::max);
    assert!(twist > 0.0, "the friction torque does not act");
    let d = max_diff(&a, &b);
    eprintln!(
        "torsion-coupled rub, split vs unsplit: max |Δq| {d:.3e} (max |q| {:.3e}, twist {twist:.3e} rad)",
        max_abs(&a)
    );
    // Round-off only (as above).
    assert!(d <= 1e-9 * max_abs(&a), "{d}");
}

#[test]
fn lagged_forces_converge_to_full_newton_at_first_order() {
    let (sys, opts, xy) = ross_rub();
    let n = sys.n();
    let t1 = 0.2;
    let out = OutputSpec::uniform(0.0, t1, 400).with_dofs(xy.clone());
    let z = vec![0.0; n];
    let run = |h: f64, lagged: bool| {
        let mut fe = FeTransient::new(&sys, &opts, vec![rub(&xy, None, 7.95e-5, 0.0095)]).unwrap();
        let o = HhtOptions {
            lagged_force: lagged,
            newton: NewtonControl {
                tol: 1e-8,
                ..fixed(h).newton
            },
            ..fixed(h)
        };
        hht(&mut fe, 0.0, &z, &z, &out, &o).unwrap()
    };
    let mut errs = vec![];
    for h in [2e-5, 1e-5, 5e-6] {
        let (full, lag) = (run(h, false), run(h, true));
        let steps = (t1 / h).round() as usize;
        // One solve per step, the Newton matrix factored once (and again for the last step,
        // which the round-off of the accumulated time makes a little shorter).
        assert_eq!(lag.stats.newton_iterations, steps, "{:?}", lag.stats);
        assert!(lag.stats.factorizations <= 2, "{:?}", lag.stats);
        errs.push(max_diff(&lag, &full));
    }
    let r1 = errs[0] / errs[1];
    let r2 = errs[1] / errs[2];
    eprintln!("lagged − full Newton: {errs:?}, ratios {r1:.3} {r2:.3}");
    // First order: halving h halves the difference; the O(h²) remainder and the non-smooth
    // contact onsets leave the ratio within 15 % of 2.
    for r in [r1, r2] {
        assert!((1.7..2.3).contains(&r), "ratio {r}");
    }
}

#[test]
fn lagged_equals_full_newton_without_nonlinear_elements() {
    let mut m = examples::friswell_5_9_1(6);
    m.dofs.torsion = false;
    for b in &mut m.bearings {
        *b = Bearing::isotropic(b.node, 1e6, 300.0, &b.tag);
    }
    let sys = RotorSystem::assemble(&m).unwrap();
    let n = sys.n();
    let z = vec![0.0; n];
    for speed in [
        SpeedProfile::Constant(300.0),
        // A run-up: the linear Newton matrix changes every step and is refactored.
        SpeedProfile::Linear {
            from: 100.0,
            to: 600.0,
            duration: 0.1,
        },
    ] {
        let opts = FeOptions {
            speed,
            unbalances: vec![Unbalance {
                node: 2,
                magnitude_kg_m: 2e-3,
                phase_deg: 0.0,
            }],
            ..Default::default()
        };
        let out = OutputSpec::uniform(0.0, 0.1, 500);
        let run = |lagged: bool, newton_tol: f64| {
            let mut fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
            let o = HhtOptions {
                lagged_force: lagged,
                newton: NewtonControl {
                    tol: newton_tol,
                    ..fixed(1e-4).newton
                },
                ..fixed(1e-4)
            };
            hht(&mut fe, 0.0, &z, &z, &out, &o).unwrap()
        };
        let lag = run(true, 1e-3);
        assert_eq!(lag.stats.newton_iterations, 1000, "one solve per step");
        let (full, tight) = (run(false, 1e-3), run(false, 1e-8));
        let (d, dt, amp) = (
            max_diff(&full, &lag),
            max_diff(&tight, &lag),
            max_abs(&full),
        );
        eprintln!(
            "{speed:?}: lagged vs full Newton without nonlinear elements: max |Δq| {d:.3e} \
             (newton_tol 1e-8: {dt:.3e}; max |q| {amp:.3e}); solves {} vs {}",
            lag.stats.newton_iterations, full.stats.newton_iterations
        );
        assert_eq!(tight.stats.rejected, 0, "{:?}", tight.stats);
        if matches!(speed, SpeedProfile::Constant(_)) {
            // The same linear equations with the same matrix: the full-Newton run's further
            // iterations change only round-off (1e-12 of the response).
            assert!(d <= 1e-12 * amp, "{d}");
        } else {
            // On the run-up the full-Newton matrix is the first step's (modified Newton), so
            // that run carries its own Newton error, which shrinks with its tolerance: the
            // lagged run (matrix refactored each step) is the limit it approaches.
            assert!(dt <= d / 100.0 && dt <= 1e-8 * amp, "{d} {dt}");
        }
    }
}
