//! The fast paths of the FE transient (fused residual, low-rank tangent update, unpivoted
//! Newton factors, Newton iterations stopped on the contraction estimate) give the results of
//! fully converged Newton iterations to within the Newton tolerance.

use rotordyn::analysis::unbalance::Unbalance;
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::elements::contact::Penalty;
use rotordyn::elements::nonlinear::NonlinearElement;
use rotordyn::elements::rub::{Friction, Rub, RubParams, DEFAULT_V_EPS};
use rotordyn::integrate::{
    hht, FeOptions, FeTransient, HhtOptions, OutputSpec, SecondOrderSystem, SpeedProfile,
};
use rotordyn::integrate::{NewtonControl, StepControl};
use rotordyn::model::{examples, Bearing};

/// Friswell's rotor (lateral DOFs), damped bearings, unbalance on disk 1 and a rub ring there.
fn rub_rotor() -> (RotorSystem, FeOptions, [usize; 2]) {
    let mut m = examples::friswell_5_9_1(6);
    m.dofs.torsion = false;
    m.dofs.axial = false;
    for b in &mut m.bearings {
        *b = Bearing::isotropic(b.node, 1e6, 300.0, &b.tag);
    }
    let sys = RotorSystem::assemble(&m).unwrap();
    let xy = [
        sys.dofs.get(2, Dof::X).unwrap(),
        sys.dofs.get(2, Dof::Y).unwrap(),
    ];
    let opts = FeOptions {
        speed: SpeedProfile::Constant(300.0),
        unbalances: vec![Unbalance {
            node: 2,
            magnitude_kg_m: 2e-3,
            phase_deg: 0.0,
        }],
        ..Default::default()
    };
    (sys, opts, xy)
}

fn rub(xy: [usize; 2]) -> Box<dyn NonlinearElement> {
    Box::new(Rub::new(
        "rub",
        xy,
        None,
        RubParams {
            clearance: 2e-5,
            contact: Penalty {
                stiffness: 5e6,
                damping: 50.0,
                depth: 1e-6,
            },
            friction: 0.2,
            stator: [0.0, 0.0],
            radius: 0.025,
            model: Friction::Smooth,
            v_eps: DEFAULT_V_EPS,
        },
    ))
}

#[test]
fn one_iteration_steps_stay_within_the_newton_tolerance_of_converged_ones() {
    let (sys, opts, xy) = rub_rotor();
    let n = sys.n();
    let (h, steps) = (1e-4, 4000);
    let out = OutputSpec::uniform(0.0, h * steps as f64, steps).with_dofs(xy.to_vec());
    let z = vec![0.0; n];
    let run = |newton_tol: f64, update: bool| {
        let mut fe = FeTransient::new(&sys, &opts, vec![rub(xy)]).unwrap();
        fe.set_tangent_update(update);
        let o = HhtOptions {
            alpha: 0.0,
            step: StepControl {
                fixed_step: Some(h),
                ..Default::default()
            },
            newton: NewtonControl {
                tol: newton_tol,
                ..NewtonControl::HHT
            },
            ..Default::default()
        };
        hht(&mut fe, 0.0, &z, &z, &out, &o).unwrap()
    };
    let fast = run(1e-3, true);
    let tight = run(1e-11, true);
    let stale = run(1e-3, false);
    let rmax = (0..fast.len())
        .map(|k| fast.q_row(k)[0].hypot(fast.q_row(k)[1]))
        .fold(0.0, f64::max);
    assert!(rmax > 2.2e-5, "no contact: max radius {rmax}");
    let diff = |a: &rotordyn::integrate::TransientResult| {
        a.q.iter()
            .zip(&tight.q)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
    };
    let o = HhtOptions::default();
    // Each step's Newton error is at most newton_tol in the scaled RMS norm over 2n entries,
    // i.e. ≤ newton_tol·√(2n)·(atol + rtol|q|) per coordinate; on this damped, non-expansive
    // problem the run's difference is at most the sum over the steps.
    let per_step = 1e-3 * ((2 * n) as f64).sqrt() * (o.step.atol + o.step.rtol * rmax);
    let bound = steps as f64 * per_step;
    let (df, ds) = (diff(&fast), diff(&stale));
    eprintln!(
        "max radius {rmax:.3e} m; |fast − tight| {df:.2e} m, |stale tangent − tight| {ds:.2e} m, \
         bound {bound:.2e} m; iterations: fast {}, stale {}, tight {} over {steps} steps",
        fast.stats.newton_iterations, stale.stats.newton_iterations, tight.stats.newton_iterations
    );
    assert!(df < bound && ds < bound, "{df}, {ds} vs {bound}");
    // The contraction estimate lets most steps stop after one iteration; the fully converged
    // run needs at least two per step.
    assert!(
        fast.stats.newton_iterations < 3 * steps / 2,
        "{:?}",
        fast.stats
    );
    assert!(
        tight.stats.newton_iterations >= 2 * steps,
        "{:?}",
        tight.stats
    );
    // With the exact tangent (low-rank update) no more iterations than with the stale one.
    assert!(fast.stats.newton_iterations <= stale.stats.newton_iterations);
}

#[test]
fn explicit_acceleration_solves_the_residual() {
    // acceleration() (force pass + mass LU) and residual() (fused pass with M a) must agree:
    // r(t, q, v, a(t, q, v)) = 0.
    let (sys, opts, xy) = rub_rotor();
    let n = sys.n();
    let mut fe = FeTransient::new(&sys, &opts, vec![rub(xy)]).unwrap();
    let q: Vec<f64> = (0..n).map(|i| 3e-5 * (i as f64 * 0.9).sin()).collect();
    let v: Vec<f64> = (0..n).map(|i| 1e-2 * (i as f64 * 1.7).cos()).collect();
    let (mut a, mut r, mut f) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    fe.acceleration(0.01, &q, &v, &mut a).unwrap();
    fe.residual(0.01, &q, &v, &a, &mut r).unwrap();
    // Scale: the residual's terms at a = 0 (the force).
    fe.residual(0.01, &q, &v, &vec![0.0; n], &mut f).unwrap();
    let scale = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    // Round-off of a banded solve with cond(M) ~ 1e5: 1e-10 relative.
    assert!(worst < 1e-10 * scale, "{worst} vs {scale}");
}
