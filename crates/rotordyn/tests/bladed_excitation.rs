//! Excitations of bladed systems. Gravity on blade rows of a finite-element rotor: the load
//! equals −g M(θ) e_y (the equivalence principle, against the hand-written weight terms), the
//! static sag of the hub equals the static analysis of the plain rotor carrying the blades'
//! mass, and a run started from that sag starts in equilibrium. Harmonic forces on the
//! lumped model act on the right coordinates on both residual paths.

use rotordyn::analysis::static_load::{static_analysis, StaticOptions, STANDARD_GRAVITY};
use rotordyn::analysis::transient::{gravity_load, gravity_sag};
use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::integrate::bladed::BladedTransient;
use rotordyn::integrate::{SecondOrderSystem, SpeedProfile};
use rotordyn::model::examples;
use rotordyn::model::Model;

mod models;

/// Friswell's rotor with `n` steel blades (β = 30°) on disk node 4.
fn friswell_bladed(n: usize) -> Model {
    models::friswell_bladed(n, 2.0e11)
}

fn rel_gap(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn the_weight_terms_are_minus_g_times_the_mass_matrix_on_a_rigid_y_translation() {
    // Round-off only (sums of a few hundred products of O(1) numbers): 1e-12 relative.
    let model = friswell_bladed(4);
    let sys = RotorSystem::assemble(&model).unwrap();
    let plain = BladedSystem::from_model(&model, &sys, 0.0).unwrap();
    let mut heavy = plain.clone();
    heavy.add_gravity(&sys, STANDARD_GRAVITY).unwrap();
    for angle in [0.0, 0.3, 1.7, 4.0] {
        for (w, al) in [(0.0, 0.0), (300.0, 50.0)] {
            let with: Vec<f64> = heavy.forcing(angle, w, al);
            let without = plain.forcing(angle, w, al);
            let diff: Vec<f64> = with.iter().zip(&without).map(|(a, b)| a - b).collect();
            let want = gravity_load(&heavy, &sys, angle);
            let gap = rel_gap(&want, &diff);
            eprintln!("angle {angle}, speed {w}: load gap {gap:e}");
            assert!(gap < 1e-12, "angle {angle}, speed {w}: gap {gap:e}");
        }
    }
    // The resultant on the rotor's y DOFs is the weight of rotor and blades (the blades'
    // own coordinates are deflections relative to the hub).
    let b = &heavy.stages[0].blades[0];
    let static_plain = static_analysis(&model, &sys, &StaticOptions::default()).unwrap();
    let weight = -static_plain.weight_n[1] + 4.0 * b.mass * STANDARD_GRAVITY;
    let ys: Vec<usize> = (0..sys.dofs.n_nodes())
        .filter_map(|nd| sys.dofs.get(nd, Dof::Y))
        .collect();
    let load = gravity_load(&heavy, &sys, 0.9);
    let total: f64 = ys.iter().map(|&i| load[i]).sum();
    eprintln!("resultant {total} N, weight {weight} N");
    assert!(
        ((-total) - weight).abs() < 1e-12 * weight,
        "{total} vs {weight}"
    );
}

#[test]
fn hub_sag_equals_the_plain_rotor_carrying_the_blade_mass() {
    // At Ω = 0 the blades couple to the hub's translations through the mass only, so the
    // rotor's static equations are those of the plain rotor with n m_b more on the disk:
    // the same linear system assembled two ways, equal to round-off (1e-9 relative).
    let n = 5;
    let model = friswell_bladed(n);
    let sys = RotorSystem::assemble(&model).unwrap();
    let mut bsys = BladedSystem::from_model(&model, &sys, 0.0).unwrap();
    bsys.add_gravity(&sys, STANDARD_GRAVITY).unwrap();
    let q = gravity_sag(&bsys, &sys, 0.0, 0.0).expect("supported rotor");
    let mb = bsys.stages[0].blades[0].mass;
    let mut plain = Model::from_toml_str(examples::FRISWELL_TOML, "f.toml").unwrap();
    plain.disks.iter_mut().find(|d| d.node == 4).unwrap().mass += n as f64 * mb;
    let ps = RotorSystem::assemble(&plain).unwrap();
    let st = static_analysis(&plain, &ps, &StaticOptions::default()).unwrap();
    let ours: Vec<f64> = st
        .nodes
        .iter()
        .map(|nd| q[sys.dofs.get(nd.node, Dof::Y).unwrap()])
        .collect();
    let theirs: Vec<f64> = st.nodes.iter().map(|nd| nd.y_m).collect();
    let gap = rel_gap(&theirs, &ours);
    eprintln!("sag gap {gap:e}, disk sag {:e} m", st.nodes[4].y_m);
    assert!(gap < 1e-9, "sag gap {gap:e}: {ours:?} vs {theirs:?}");
    // The blades sag too (their own weight across the chord at angles away from vertical).
    let tip = bsys.blade_offset(0, 1);
    assert!(q[tip..].iter().any(|v| v.abs() > 0.0));
}

#[test]
fn a_run_from_the_sag_starts_in_equilibrium_at_speed() {
    // At speed the balanced row's centrifugal loads cancel on the hub, so with v = 0 the
    // acceleration at t = 0 vanishes on every lateral and blade coordinate (torsion is held
    // at 0 by the sag and feels the blades' sag torque). Bound: 1e-9 g, round-off of
    // K q − f over loads of the order of the weight.
    let model = friswell_bladed(4);
    let sys = RotorSystem::assemble(&model).unwrap();
    let w = 300.0;
    let mut bsys = BladedSystem::from_model(&model, &sys, w).unwrap();
    bsys.add_gravity(&sys, STANDARD_GRAVITY).unwrap();
    let q0 = gravity_sag(&bsys, &sys, w, 0.0).unwrap();
    let held: Vec<usize> = (0..sys.n())
        .filter(|&i| matches!(sys.dofs.describe(i), Some((_, Dof::Rz | Dof::Z))))
        .collect();
    let mut bt = BladedTransient::new(bsys, SpeedProfile::Constant(w), vec![]).unwrap();
    let n = bt.dim();
    let mut a = vec![0.0; n];
    bt.acceleration(0.0, &q0, &vec![0.0; n], &mut a).unwrap();
    let worst = (0..n)
        .filter(|i| !held.contains(i))
        .map(|i| a[i].abs())
        .fold(0.0, f64::max);
    eprintln!("worst lateral/blade acceleration at t = 0: {worst:e} m/s²");
    assert!(
        worst < 1e-9 * STANDARD_GRAVITY,
        "acceleration {worst:e} m/s²"
    );
    // Without gravity the same start is far from equilibrium.
    let max_sag = q0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(max_sag > 1e-7, "sag {max_sag:e}");
}

#[test]
fn a_zero_frequency_harmonic_force_is_the_same_static_load_on_every_path() {
    // A harmonic force of frequency 0 on a coordinate must act exactly like the same load
    // added to the constant rotor force: in the accelerations (dense evaluation) and in the
    // Newton residuals (structured products at constant speed, dense on a run-up), at
    // random states. Same terms summed in another order: 1e-12 of the largest term.
    let lumped = examples::brsb().lumped.unwrap();
    let n = BladedSystem::from_lumped(&lumped).unwrap().n();
    let state = |k: usize, s: f64| -> Vec<f64> {
        (0..n)
            .map(|i| s * ((i * 7 + k * 13) as f64).sin())
            .collect()
    };
    let (q, v, a) = (state(1, 1e-5), state(2, 1e-2), state(3, 10.0));
    for speed in [
        SpeedProfile::Constant(800.0),
        SpeedProfile::Linear {
            from: 700.0,
            to: 900.0,
            duration: 0.02,
        },
    ] {
        for coord in [0, 3, 4] {
            let sys = BladedSystem::from_lumped(&lumped).unwrap();
            let mut forced = BladedTransient::new(sys.clone(), speed, vec![]).unwrap();
            forced
                .add_harmonic_forces(&[(coord, 250.0, 0.0, 0.0)])
                .unwrap();
            let mut loaded = sys;
            loaded.rotor_force[coord] += 250.0;
            let mut plain = BladedTransient::new(loaded, speed, vec![]).unwrap();
            for t in [0.0013, 0.0171] {
                let (mut ra, mut rb) = (vec![0.0; n], vec![0.0; n]);
                forced.residual(t, &q, &v, &a, &mut ra).unwrap();
                plain.residual(t, &q, &v, &a, &mut rb).unwrap();
                let gap = rel_gap(&rb, &ra);
                assert!(
                    gap < 1e-12,
                    "{speed:?} coordinate {coord}: residual gap {gap:e}"
                );
                forced.acceleration(t, &q, &v, &mut ra).unwrap();
                plain.acceleration(t, &q, &v, &mut rb).unwrap();
                let gap = rel_gap(&rb, &ra);
                assert!(
                    gap < 1e-12,
                    "{speed:?} coordinate {coord}: acceleration gap {gap:e}"
                );
            }
        }
    }
    // A harmonic force of 20 Hz: the response is that of the linear system, so a run with
    // force 2F moves station 2 twice as far from the unforced run as one with F (to the
    // integrators' tolerance, 1e-6 relative).
    use rotordyn::analysis::transient::{run_with, Method, TransientOptions};
    use rotordyn::assembly::Rotor;
    use rotordyn::integrate::{HarmonicForce, SdirkOptions, StepControl};
    // The lumped rotor without its nonlinear elements (run_with an empty list).
    let lumped_rotor = Rotor::assemble(&examples::brsb()).unwrap();
    let run = |amp: f64| {
        let opts = TransientOptions {
            speed: SpeedProfile::Constant(800.0),
            duration: 0.05,
            method: Method::Sdirk(SdirkOptions {
                step: StepControl {
                    rtol: 1e-9,
                    atol: 1e-14,
                    ..Default::default()
                },
                ..Default::default()
            }),
            harmonics: vec![HarmonicForce {
                node: 2,
                dof: Dof::Y,
                amplitude: amp,
                frequency_rad_s: 125.0,
                phase_deg: 30.0,
            }],
            ..Default::default()
        };
        let r = run_with(&lumped_rotor, vec![], &opts, &|_| {}).unwrap();
        r.result.q_column(3)
    };
    let (y0, y1, y2) = (run(0.0), run(100.0), run(200.0));
    let d1: Vec<f64> = y1.iter().zip(&y0).map(|(a, b)| 2.0 * (a - b)).collect();
    let d2: Vec<f64> = y2.iter().zip(&y0).map(|(a, b)| a - b).collect();
    let gap = rel_gap(&d2, &d1);
    assert!(
        d2.iter().any(|v| v.abs() > 1e-8),
        "the force must move station 2"
    );
    assert!(gap < 1e-6, "superposition gap {gap:e}");
    // A DOF the lumped model does not have is an error naming it.
    let bad = TransientOptions {
        speed: SpeedProfile::Constant(800.0),
        duration: 0.01,
        harmonics: vec![HarmonicForce {
            node: 3,
            dof: Dof::Rz,
            amplitude: 1.0,
            frequency_rad_s: 10.0,
            phase_deg: 0.0,
        }],
        ..Default::default()
    };
    let e = run_with(&lumped_rotor, vec![], &bad, &|_| {}).unwrap_err();
    assert!(e.to_string().contains("node 3 rz"), "{e}");
}
