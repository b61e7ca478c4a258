//! A period doubling found by harmonic balance and by the speed sweep on the same model
//! (tests/data/period_doubling.toml, a Helmholtz–Duffing oscillator as a Jeffcott rotor), and
//! the period-2 branch switched onto at it, against long time integration.

use rotordyn::analysis::hb::{
    self, Bifurcation, BifurcationKind, Branch, ContinuationOptions, FeExcitation, FeHb, HbForce,
    HbOptions,
};
use rotordyn::analysis::sweep::{self, Direction, ResponseClass, SweepOptions};
use rotordyn::analysis::transient::{self, Method, TransientOptions};
use rotordyn::assembly::{Dof, Rotor};
use rotordyn::integrate::{DopriOptions, SpeedProfile, StepControl};
use rotordyn::model::loads::HarmonicForce;
use rotordyn::model::Model;

const MODEL: &str = include_str!("../../../tests/data/period_doubling.toml");
/// The force amplitude of the model's comment (`--force 0:x:1e-3`), N.
const P: f64 = 1e-3;
/// The model's length scale (its orbits are of the order of a millimetre), m.
const S: f64 = 1e-3;

fn rotor() -> Rotor {
    Rotor::assemble(&Model::from_toml_str(MODEL, "period_doubling.toml").unwrap()).unwrap()
}

fn force() -> HbForce {
    HbForce {
        node: 0,
        dof: Dof::X,
        amplitude: P,
        order: 1.0,
        phase_deg: 0.0,
    }
}

fn hb_system(rotor: &Rotor) -> FeHb {
    let exc = FeExcitation {
        forces: vec![force()],
        ..Default::default()
    };
    FeHb::new(
        rotor.fe_for("hb").unwrap(),
        rotor.nonlinear_elements(None).unwrap(),
        &exc,
        &[],
    )
    .unwrap()
}

fn opts() -> HbOptions {
    HbOptions {
        harmonics: 8,
        ..Default::default()
    }
}

fn cont() -> ContinuationOptions {
    ContinuationOptions {
        from: 1.4,
        to: 2.6,
        points: 60,
        ..Default::default()
    }
}

/// The two located period doublings of the period-1 branch.
fn doublings(b: &Branch) -> Vec<Bifurcation> {
    let pd: Vec<Bifurcation> = b
        .bifurcations
        .iter()
        .filter(|f| f.kind == BifurcationKind::PeriodDoubling)
        .cloned()
        .collect();
    assert_eq!(pd.len(), 2, "{:?}", b.bifurcations);
    for f in &pd {
        assert!(f.located);
        assert!(
            (f.multiplier_re + 1.0).abs() < 1e-6 && f.multiplier_im.abs() < 1e-3,
            "{} {}",
            f.multiplier_re,
            f.multiplier_im
        );
    }
    pd
}

/// The fold of the switched period-2 branch (where it turns back, unstable, to the second
/// doubling: that doubling is subcritical).
fn fold_of(b2: &Branch) -> f64 {
    let folds: Vec<f64> = b2
        .bifurcations
        .iter()
        .filter(|f| f.kind == BifurcationKind::Fold)
        .map(|f| f.speed_rad_s)
        .collect();
    eprintln!(
        "switched branch: {:?}",
        b2.bifurcations
            .iter()
            .map(|f| (f.kind, f.speed_rad_s, f.multiplier_re, f.multiplier_im))
            .collect::<Vec<_>>()
    );
    assert!(!folds.is_empty());
    folds.iter().copied().fold(0.0, f64::max)
}

#[test]
fn period_doubling_found_by_harmonic_balance_and_by_the_sweep() {
    let rotor = rotor();
    let fe = hb_system(&rotor);
    let b = hb::continue_speed(&fe, &opts(), &cont()).unwrap();
    let pd = doublings(&b);
    let b2 = hb::switch_period_doubling(&fe, &opts(), &pd[0], &cont()).unwrap();
    let fold = fold_of(&b2);
    eprintln!(
        "HB: period doublings at {:.6} and {:.6} rad/s, fold of the period-2 branch at {fold:.6}",
        pd[0].speed_rad_s, pd[1].speed_rad_s
    );
    // The sweep up and down across both, spacing 0.01 rad/s. Up: period-1 below the first
    // doubling, period-2 above it and on past the second (subcritical) one up to the fold of
    // the period-2 branch, period-1 beyond. Down: period-1 down to the second doubling,
    // period-2 below it down to the first. Every speed is checked, so each change of class
    // lies between the two sweep speeds around HB's bifurcation: the tolerance is the
    // spacing. 3000 discarded revolutions: near a doubling the critical multiplier is close
    // to −1 (|μ| ≈ 0.99 at 0.01 rad/s from it) and the transient decays like |μ|ⁿ.
    let dw = 0.01;
    let speeds: Vec<f64> = (0..=35).map(|i| 1.85 + dw * i as f64).collect();
    let so = SweepOptions {
        speeds,
        directions: vec![Direction::Up, Direction::Down],
        forces: vec![force()],
        discard_revs: 3000,
        revs: 64,
        lyapunov: false,
        chunk: 0,
        method: Method::Dopri(DopriOptions {
            step: StepControl {
                rtol: 1e-9,
                atol: 1e-15,
                atol_v: 1e-15,
                ..Default::default()
            },
        }),
        ..Default::default()
    };
    let pts = sweep::sweep(&rotor, &so, None, &|_, _| None, &|_| Ok(())).unwrap();
    for p in &pts {
        let o = &p.orbits[0];
        let split = (o.poincare_x_m[62] - o.poincare_x_m[63]).abs();
        eprintln!(
            "sweep {} {:.3} rad/s: {:?} period {:?}, Poincaré split {split:.3e} m",
            p.direction.name(),
            p.speed_rad_s,
            p.class,
            p.period
        );
    }
    let (p1, p2) = (pd[0].speed_rad_s, pd[1].speed_rad_s);
    for p in &pts {
        let w = p.speed_rad_s;
        let two = match p.direction {
            Direction::Up => w > p1 && w < fold,
            Direction::Down => w > p1 && w < p2,
        };
        assert_eq!(p.class, ResponseClass::Periodic, "{w}");
        assert_eq!(
            p.period,
            Some(if two { 2 } else { 1 }),
            "sweep {} at {w} rad/s (HB: doublings {p1}, {p2}, fold {fold})",
            p.direction.name()
        );
    }
}

/// Block-layout harmonic k of coefficient vector `c` of coordinate j of `nc`: (cos, sin).
fn harmonic(c: &[f64], nc: usize, j: usize, k: usize) -> (f64, f64) {
    (c[(2 * k - 1) * nc + j], c[2 * k * nc + j])
}

/// Amplitude of the odd harmonics of Ω/2 (the period-2 part) of a ν = 2 point.
fn odd_amplitude(c: &[f64], nc: usize, h2: usize) -> f64 {
    (1..=h2)
        .step_by(2)
        .map(|k| {
            let (a, b) = harmonic(c, nc, 0, k);
            0.5 * (a * a + b * b)
        })
        .sum::<f64>()
        .sqrt()
}

#[test]
fn branch_switching_at_the_period_doubling_follows_the_period_two_orbits() {
    let rotor = rotor();
    let fe = hb_system(&rotor);
    let b1 = hb::continue_speed(&fe, &opts(), &cont()).unwrap();
    let pd = doublings(&b1);
    let b2 = hb::switch_period_doubling(&fe, &opts(), &pd[0], &cont()).unwrap();
    eprintln!("{:?}", b2.warnings);
    assert_eq!((b2.subharmonic, b2.harmonics), (2, 16));
    let (nc, h2) = (b2.nonlinear_coordinates, b2.harmonics);
    let first = &b2.points[0];
    // It starts at the doubling, on the period-1 branch (no odd harmonic of Ω/2 there).
    assert_eq!(first.speed_rad_s, pd[0].speed_rad_s);
    assert!(odd_amplitude(&first.coefficients, nc, h2) < 1e-12 * S);
    for p in &b2.points {
        let a = odd_amplitude(&p.coefficients, nc, h2);
        eprintln!(
            "ν = 2: {:.6} rad/s odd amplitude {a:.4e} residual {:.1e} stable {:?}",
            p.speed_rad_s,
            p.residual,
            p.stability.as_ref().map(|s| s.max_multiplier_modulus)
        );
        assert!(p.residual < 1e-9, "{}", p.residual);
    }
    // Period-2 orbits: the odd harmonics grow like √(Ω − Ω_pd) from the doubling (a
    // pitchfork), so a² extrapolated linearly from the next two points meets the period-1
    // branch at Ω_pd, to the curvature of a²(Ω) over those points (below 1e-4 rad/s here).
    let (p1, p2) = (&b2.points[1], &b2.points[2]);
    let (a1, a2) = (
        odd_amplitude(&p1.coefficients, nc, h2).powi(2),
        odd_amplitude(&p2.coefficients, nc, h2).powi(2),
    );
    assert!(a1 > 0.0 && a2 > a1, "{a1} {a2}");
    let w0 = p1.speed_rad_s - a1 * (p2.speed_rad_s - p1.speed_rad_s) / (a2 - a1);
    eprintln!(
        "a² extrapolated to zero at {w0:.6} rad/s, doubling at {:.6}",
        pd[0].speed_rad_s
    );
    assert!((w0 - pd[0].speed_rad_s).abs() < 1e-4, "{w0}");
    // Stable from the first doubling up to the fold, unstable after it.
    let fold = fold_of(&b2);
    for p in &b2.points[1..] {
        let st = p.stability.as_ref().unwrap();
        if p.speed_rad_s < fold - 1e-3 && p.tangent_parameter > 0.0 {
            assert!(st.stable, "{} {}", p.speed_rad_s, st.max_multiplier_modulus);
        }
    }
    // The bubble closes at the second doubling: the branch crosses the period-1 branch there.
    let n = b2.points.len();
    let (wa, wb) = (b2.points[n - 2].speed_rad_s, b2.points[n - 1].speed_rad_s);
    assert!(
        (wa.min(wb) - 1e-3..=wa.max(wb) + 1e-3).contains(&pd[1].speed_rad_s),
        "ends between {wa} and {wb}, second doubling at {}",
        pd[1].speed_rad_s
    );

    // At 2.0 rad/s, past the doubling: the period-2 HB solution from the nearest branch point
    // against a long time integration (3000 revolutions of DOPRI5 at rtol 1e-10 from rest).
    let w = 2.0;
    let near = b2
        .points
        .iter()
        .min_by(|a, b| {
            (a.speed_rad_s - w)
                .abs()
                .total_cmp(&(b.speed_rad_s - w).abs())
        })
        .unwrap();
    let o2 = hb::doubled_options(&opts());
    let p = hb::solve(&fe, w, &o2, Some(&near.coefficients)).unwrap();
    assert!(p.residual < 1e-9);
    assert!(odd_amplitude(&p.coefficients, nc, h2) > 1e-2 * S);
    assert!(p.stability.as_ref().unwrap().stable);
    let revs = 3000.0;
    let spr = 64;
    let run = transient::run(
        &rotor,
        &TransientOptions {
            speed: SpeedProfile::Constant(w),
            duration: revs * std::f64::consts::TAU / w,
            method: Method::Dopri(DopriOptions {
                step: StepControl {
                    rtol: 1e-10,
                    atol: 1e-16,
                    atol_v: 1e-16,
                    ..Default::default()
                },
            }),
            samples_per_rev: spr,
            harmonics: vec![HarmonicForce {
                node: 0,
                dof: Dof::X,
                amplitude: P,
                frequency_rad_s: w,
                phase_deg: 0.0,
            }],
            nodes: vec![0],
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    let q = run.result.q_column(run.channels[0].x);
    let len = q.len();
    let hbx = &p.orbits[0].x;
    let value = |t: f64| {
        let th = 0.5 * w * t;
        let mut v = hbx[0];
        for k in 1..=h2 {
            let (s, c) = (k as f64 * th).sin_cos();
            v += hbx[2 * k - 1] * c + hbx[2 * k] * s;
        }
        v
    };
    let amp = p.orbits[0].x_0pk_m;
    // The last two revolutions, against the HB orbit and against it shifted by one
    // revolution (which of the two period-2 phases the integration settled on).
    let period = std::f64::consts::TAU / w;
    let err = [0.0, period]
        .iter()
        .map(|&shift| {
            (len - 2 * spr - 1..len)
                .map(|i| (q[i] - value(run.result.times[i] + shift)).abs())
                .fold(0.0, f64::max)
                / amp
        })
        .fold(f64::INFINITY, f64::min);
    eprintln!("HB period-2 orbit vs time integration at {w} rad/s: {err:.2e} of the amplitude {amp:.4}, truncation {:.1e}", p.truncation);
    // HB truncation (H = 16 of Ω/2) and the integrator's error over the window: 1e-6.
    assert!(err < 1e-6, "{err}");
}
