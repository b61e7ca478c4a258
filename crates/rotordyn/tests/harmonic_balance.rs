//! Harmonic balance, continuation and Hill stability against closed forms (Duffing) and
//! against long time integration (an FE rotor on a squeeze-film damper).

use rotordyn::analysis::hb::{
    self, BifurcationKind, Branch, ContinuationOptions, DenseSystem, HbOptions,
};
use rotordyn::elements::cubic_spring::{CubicLaw, CubicSpring, CubicSpringParams};

/// NLvib's Duffing example: μ q̈ + c q̇ + κ q + γ q³ = P cos Ωt.
mod duffing;
use duffing::{duffing, C, GAMMA, KAPPA, MU, P};

/// Amplitude of harmonic k of coordinate j.
fn amp(b: &Branch, i: usize, j: usize, k: usize) -> f64 {
    let nc = b.nonlinear_coordinates;
    let x = &b.points[i].coefficients;
    x[(2 * k - 1) * nc + j].hypot(x[2 * k * nc + j])
}

/// Residual of the single-harmonic amplitude equation
/// [(κ − μΩ² + ¾γa²)² + (cΩ)²] a² = P², relative to P².
fn amplitude_equation(w: f64, a: f64) -> f64 {
    let s = KAPPA - MU * w * w + 0.75 * GAMMA * a * a;
    ((s * s + (C * w).powi(2)) * a * a - P * P) / (P * P)
}

/// The two fold frequencies of the amplitude equation: where its cubic in A = a² has a
/// double root, f(A) = f'(A) = 0 with f'(A*) = 0 at A* = (−2s ± √(s² − 3d²))/(3g).
fn fold_frequencies() -> (f64, f64) {
    let g = 0.75 * GAMMA;
    let f = |w: f64, sign: f64| -> Option<f64> {
        let (s, d) = (KAPPA - MU * w * w, C * w);
        let disc = s * s - 3.0 * d * d;
        if disc < 0.0 {
            return None;
        }
        let a = (-2.0 * s + sign * disc.sqrt()) / (3.0 * g);
        (a > 0.0).then(|| g * g * a.powi(3) + 2.0 * s * g * a * a + (s * s + d * d) * a - P * P)
    };
    let root = |sign: f64, lo: f64, hi: f64| {
        let (mut lo, mut hi) = (lo, hi);
        let flo = f(lo, sign).unwrap();
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            match f(mid, sign) {
                Some(v) if v * flo > 0.0 => lo = mid,
                _ => hi = mid,
            }
        }
        0.5 * (lo + hi)
    };
    // Upper fold (jump down) on the A* with + sign, lower fold (jump up) with − sign.
    (root(-1.0, 1.05, 1.2), root(1.0, 1.2, 1.6))
}

fn opts(h: usize) -> HbOptions {
    HbOptions {
        harmonics: h,
        tolerance: 1e-12,
        ..Default::default()
    }
}

#[test]
fn duffing_single_harmonic_matches_the_amplitude_equation_and_its_folds() {
    let sys = duffing();
    let cont = ContinuationOptions {
        from: 0.5,
        to: 1.6,
        points: 60,
        ..Default::default()
    };
    let b = hb::continue_speed(&sys, &opts(1), &cont).unwrap();
    assert!(b.warnings.is_empty(), "{:?}", b.warnings);
    assert_eq!(b.points.last().unwrap().parameter, 1.6);
    let mut worst = 0.0f64;
    for (i, p) in b.points.iter().enumerate() {
        let e = amplitude_equation(p.parameter, amp(&b, i, 0, 1)).abs();
        worst = worst.max(e);
        assert!(p.residual < 1e-11, "point {i}: residual {}", p.residual);
    }
    assert!(worst < 1e-10, "amplitude equation residual {worst:.2e}");
    let (w_jump_up, w_jump_down) = fold_frequencies();
    let folds: Vec<_> = b
        .bifurcations
        .iter()
        .filter(|f| f.kind == BifurcationKind::Fold)
        .collect();
    assert_eq!(folds.len(), 2, "{:?}", b.bifurcations);
    // Branch order: up to the upper fold (jump down), back to the lower one (jump up).
    let (f1, f2) = (folds[0].parameter, folds[1].parameter);
    eprintln!(
        "folds {f1:.12} {f2:.12}, closed form {w_jump_down:.12} {w_jump_up:.12}; {} points, {} bifurcations, worst {worst:.1e}",
        b.points.len(),
        b.bifurcations.len()
    );
    assert!(folds.iter().all(|f| f.located));
    assert!((f1 - w_jump_down).abs() < 1e-9, "{f1} vs {w_jump_down}");
    assert!((f2 - w_jump_up).abs() < 1e-9, "{f2} vs {w_jump_up}");
    // Hill with H = 1 misrepresents the perturbations (their harmonic-0 members need
    // harmonic 2): the fold multipliers are only checked from H = 5 on (next test).
    for f in &folds {
        eprintln!(
            "fold multiplier (H = 1) {} {}",
            f.multiplier_re, f.multiplier_im
        );
    }
}

#[test]
fn duffing_middle_branch_is_unstable_the_others_stable() {
    let sys = duffing();
    let cont = ContinuationOptions {
        from: 0.5,
        to: 1.6,
        points: 80,
        ..Default::default()
    };
    for h in [5, 7] {
        let b = hb::continue_speed(&sys, &opts(h), &cont).unwrap();
        let folds: Vec<usize> = b
            .bifurcations
            .iter()
            .filter(|f| f.kind == BifurcationKind::Fold)
            .map(|f| f.after_point)
            .collect();
        assert_eq!(folds.len(), 2, "H = {h}: {:?}", b.bifurcations);
        for (i, p) in b.points.iter().enumerate() {
            let st = p.stability.as_ref().unwrap();
            let middle = i > folds[0] && i <= folds[1];
            assert!(
                st.sorting_margin > 0.02,
                "H = {h}: margin {}",
                st.sorting_margin
            );
            // Beside a fold the critical multiplier is ≈ 1 either way.
            if folds.iter().any(|&f| i == f || i == f + 1) {
                continue;
            }
            assert_eq!(
                st.stable, !middle,
                "H = {h}, point {i} at Ω = {}: max |μ| = {}",
                p.parameter, st.max_multiplier_modulus
            );
            assert_eq!(st.unstable, middle as usize);
            // An unstable middle-branch solution has one real multiplier above 1 (its
            // harmonic-0 representative is λ ± iΩ, so truncation leaves a small angle).
            if middle {
                let m = st.multipliers[0];
                assert!(m[0] > 1.0 && m[1].abs() < 1e-3 * m[0], "{m:?}");
            }
        }
        for f in &b.bifurcations {
            eprintln!(
                "H = {h}: {:?} at {:.10}, multiplier {:.3e} {:.3e}",
                f.kind,
                f.parameter,
                f.multiplier_re - 1.0,
                f.multiplier_im
            );
            if h >= 5 {
                assert!((f.multiplier_re - 1.0).abs() < 1e-3 && f.multiplier_im.abs() < 1e-3);
            }
        }
        let its: Vec<usize> = b.points.iter().map(|p| p.iterations).collect();
        let margin = b
            .points
            .iter()
            .map(|p| p.stability.as_ref().unwrap().sorting_margin)
            .fold(1.0, f64::min);
        eprintln!("H = {h}: smallest sorting margin {margin:.3}");
        eprintln!("H = {h}: {} points, iterations {its:?}", b.points.len());
        // No other bifurcation on the Duffing branch.
        assert_eq!(b.bifurcations.len(), 2, "{:?}", b.bifurcations);
    }
}

#[test]
fn duffing_higher_harmonics_converge() {
    let sys = duffing();
    let cont = ContinuationOptions {
        from: 0.5,
        to: 1.2,
        points: 40,
        ..Default::default()
    };
    let end = |h: usize| {
        let b = hb::continue_speed(&sys, &opts(h), &cont).unwrap();
        let i = b.points.len() - 1;
        assert_eq!(b.points[i].parameter, 1.2);
        let p = &b.points[i];
        // The cubic force is alias-free with N ≥ 4H+1 samples.
        assert!(p.aliasing < 1e-12, "H = {h}: aliasing {}", p.aliasing);
        (amp(&b, i, 0, 1), p.truncation, p.coefficients.clone())
    };
    let (a_ref, _, _) = end(15);
    let mut last_err = f64::INFINITY;
    let mut last_tr = f64::INFINITY;
    for h in [1, 3, 5, 7] {
        let (a, tr, _) = end(h);
        let err = (a - a_ref).abs() / a_ref;
        eprintln!("H = {h}: a1 = {a:.12}, error {err:.2e}, truncation {tr:.2e}");
        assert!(err < 0.5 * last_err, "H = {h}: {err} vs {last_err}");
        assert!(tr < last_tr);
        last_err = err;
        last_tr = tr;
    }
    assert!(last_err < 1e-7, "H = 7: {last_err}");
}

/// A shaft on a rigid-ish bearing at one end and a squeeze-film damper with its centring
/// spring at the other, a disk in between (lateral DOFs only).
const SFD_ROTOR: &str = r#"
name = "SFD test rotor"
[dofs]
lateral = true
torsion = false
axial = false
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810.0
[[shaft]]
length = 0.6
od = 0.04
material = "steel"
elements = 6
[[disk]]
node = 3
mass = 8.0
Id = 0.04
Ip = 0.08
[[bearing]]
node = 0
kxx = 2e7
cxx = 200.0
[[sfd]]
node = 6
R = 0.03
L = 0.012
c = 1.5e-4
mu = 0.015
film = "pi"
k = 2e6
"#;

mod fe {
    use super::*;
    use rotordyn::analysis::hb::{FeExcitation, FeHb};
    use rotordyn::analysis::transient::{run_with, Method, TransientOptions};
    use rotordyn::analysis::unbalance::Unbalance;
    use rotordyn::assembly::nonlinear_build::build_nonlinear;
    use rotordyn::assembly::RotorSystem;
    use rotordyn::integrate::{SdirkOptions, SpeedProfile, StepControl};
    use rotordyn::model::Model;

    fn unbalance() -> Vec<Unbalance> {
        vec![Unbalance {
            node: 3,
            magnitude_kg_m: 2e-4,
            phase_deg: 30.0,
        }]
    }

    fn rotor() -> (Model, RotorSystem) {
        let model = Model::from_toml_str(SFD_ROTOR, "sfd.toml").unwrap();
        let sys = RotorSystem::assemble(&model).unwrap();
        (model, sys)
    }

    fn hb_system(model: &Model, sys: &RotorSystem) -> FeHb {
        let nl = build_nonlinear(model, sys).unwrap();
        let exc = FeExcitation {
            unbalances: unbalance(),
            gravity: true,
            ..Default::default()
        };
        FeHb::new(sys, nl, &exc, &[3, 6]).unwrap()
    }

    /// Harmonics 0..=h (block layout) of one revolution of samples.
    fn fourier(x: &[f64], h: usize) -> Vec<f64> {
        let n = x.len() as f64;
        let mut out = vec![0.0; 2 * h + 1];
        for (i, &v) in x.iter().enumerate() {
            let th = 2.0 * std::f64::consts::PI * i as f64 / n;
            out[0] += v / n;
            for k in 1..=h {
                out[2 * k - 1] += 2.0 * v * (k as f64 * th).cos() / n;
                out[2 * k] += 2.0 * v * (k as f64 * th).sin() / n;
            }
        }
        out
    }

    #[test]
    fn fe_rotor_on_a_squeeze_film_damper_matches_long_time_integration() {
        let (model, sys) = rotor();
        let hbs = hb_system(&model, &sys);
        let h = 8;
        let o = HbOptions {
            harmonics: h,
            ..Default::default()
        };
        for speed in [250.0, 420.0, 600.0] {
            let p = hb::solve(&hbs, speed, &o, None).unwrap();
            assert!(p.residual < 1e-10, "{}", p.residual);
            let revs = 400.0;
            let rotor = rotordyn::assembly::Rotor::Fe {
                model: Box::new(model.clone()),
                sys: sys.clone(),
            };
            let run = run_with(
                &rotor,
                build_nonlinear(&model, &sys).unwrap(),
                &TransientOptions {
                    speed: SpeedProfile::Constant(speed),
                    duration: revs * 2.0 * std::f64::consts::PI / speed,
                    method: Method::Sdirk(SdirkOptions {
                        step: StepControl {
                            rtol: 1e-9,
                            atol: 1e-13,
                            atol_v: 1e-10,
                            ..Default::default()
                        },
                        ..Default::default()
                    }),
                    samples_per_rev: 64,
                    unbalances: unbalance(),
                    gravity: true,
                    nodes: vec![3, 6],
                    ..Default::default()
                },
                &|_| {},
            )
            .unwrap();
            let len = run.result.len();
            for (c, orbit) in run.channels.iter().zip(&p.orbits) {
                assert_eq!(c.node, orbit.node);
                for (col, hbx) in [(c.x, &orbit.x), (c.y, &orbit.y)] {
                    let q = run.result.q_column(col);
                    // The last revolution: 64 intervals ending at the last sample.
                    let last: Vec<f64> = q[len - 65..len - 1].to_vec();
                    let t0 = run.result.times[len - 65];
                    // Shift the HB harmonics to the window's start: θ = ω (t − t0).
                    let shifted: Vec<f64> = (0..64)
                        .map(|i| {
                            let th = speed
                                * (t0 + i as f64 * 2.0 * std::f64::consts::PI / (64.0 * speed));
                            let mut v = hbx[0];
                            for k in 1..=h {
                                let (s, co) = (k as f64 * th).sin_cos();
                                v += hbx[2 * k - 1] * co + hbx[2 * k] * s;
                            }
                            v
                        })
                        .collect();
                    let ft = fourier(&last, h);
                    let fh = fourier(&shifted, h);
                    let big = fh.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    let err = ft
                        .iter()
                        .zip(&fh)
                        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
                        / big;
                    eprintln!(
                        "speed {speed}: {} col {col}: HB vs transient {err:.2e} (amplitude {big:.3e}), truncation {:.1e}, aliasing {:.1e}, stable {:?}",
                        orbit.label, p.truncation, p.aliasing, p.stability.as_ref().map(|s| s.max_multiplier_modulus)
                    );
                    assert!(err < 1e-5, "speed {speed}, {}: {err}", orbit.label);
                }
            }
            assert!(p.stability.as_ref().unwrap().stable);
            // Gravity pulls the journal off centre: the film force has higher harmonics.
            assert!(
                p.truncation > 0.0 && p.truncation < 1e-4,
                "{}",
                p.truncation
            );
        }
    }

    #[test]
    fn fe_rotor_continuation_in_speed_and_in_the_damper_clearance() {
        let (model, sys) = rotor();
        let hbs = hb_system(&model, &sys);
        let o = HbOptions {
            harmonics: 6,
            ..Default::default()
        };
        let b = hb::continue_speed(
            &hbs,
            &o,
            &ContinuationOptions {
                from: 100.0,
                to: 900.0,
                points: 40,
                ..Default::default()
            },
        )
        .unwrap();
        eprintln!(
            "speed branch: {} points ({} rejected steps) in {:.3} s, bifurcations {:?}, {} stability coordinates",
            b.points.len(),
            b.rejected_steps,
            b.elapsed_s,
            b.bifurcations.iter().map(|f| (f.kind, f.speed_rad_s)).collect::<Vec<_>>(),
            b.stability_coordinates
        );
        let its: Vec<usize> = b.points.iter().map(|p| p.iterations).collect();
        eprintln!("iterations {its:?}");
        assert!(b.warnings.is_empty(), "{:?}", b.warnings);
        // Every point agrees with a solve at its speed from the neighbouring guess.
        for p in b.points.iter().step_by(7) {
            let q = hb::solve(&hbs, p.speed_rad_s, &o, Some(&p.coefficients)).unwrap();
            let d = q
                .coefficients
                .iter()
                .zip(&p.coefficients)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            assert!(d < 1e-9 * p.orbits[1].radius_max_m, "{d}");
        }
        // Continuation in the damper clearance at 420 rad/s, the system rebuilt each time.
        let build = |c: f64| -> rotordyn::Result<Box<dyn hb::HbSystem>> {
            let mut m = model.clone();
            m.nonlinear.sfd[0].params.clearance = c;
            let s = RotorSystem::assemble(&m)?;
            Ok(Box::new(hb_system(&m, &s)))
        };
        let bc = hb::continue_parameter(
            &build,
            420.0,
            &o,
            &ContinuationOptions {
                from: 1.5e-4,
                to: 3e-4,
                points: 20,
                ..Default::default()
            },
        )
        .unwrap();
        let last = bc.points.last().unwrap();
        assert_eq!(last.parameter, 3e-4);
        let direct = hb::solve(&*build(3e-4).unwrap(), 420.0, &o, None).unwrap();
        let d = direct
            .coefficients
            .iter()
            .zip(&last.coefficients)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        eprintln!(
            "clearance branch: {} points; end vs direct {d:.2e}",
            bc.points.len()
        );
        assert!(d < 1e-9 * direct.orbits[1].radius_max_m);
    }
}

mod jeffcott {
    use super::*;
    use rotordyn::analysis::hb::{FeExcitation, FeHb, HbForce};
    use rotordyn::assembly::nonlinear_build::build_nonlinear;
    use rotordyn::assembly::{Dof, RotorSystem};
    use rotordyn::model::Model;

    const DUFFING: &str = r#"
[[point_mass]]
node = 0
mass = 1.0
[[bearing]]
node = 0
kxx = 1.0
cxx = 0.05
[[cubic_spring]]
node = 0
direction = "x"
k3 = 0.1
"#;

    #[test]
    fn jeffcott_rotor_with_a_cubic_spring_is_the_duffing_oscillator() {
        let model = Model::from_toml_str(DUFFING, "duffing.toml").unwrap();
        let sys = RotorSystem::assemble(&model).unwrap();
        // One node moving in x and y.
        assert_eq!(sys.n(), 2);
        assert!(sys.dofs.get(0, Dof::X).is_some() && sys.dofs.get(0, Dof::Rx).is_none());
        let modes = rotordyn::analysis::modal(&sys, &Default::default()).unwrap();
        for m in &modes.modes {
            assert!((m.natural_frequency_rad_s - 1.0).abs() < 1e-12);
        }
        let nl = build_nonlinear(&model, &sys).unwrap();
        assert_eq!(nl.len(), 1);
        let exc = FeExcitation {
            forces: vec![HbForce {
                node: 0,
                dof: Dof::X,
                amplitude: P,
                order: 1.0,
                phase_deg: 0.0,
            }],
            ..Default::default()
        };
        let fe = FeHb::new(&sys, nl, &exc, &[]).unwrap();
        let cont = ContinuationOptions {
            from: 0.5,
            to: 1.6,
            points: 30,
            ..Default::default()
        };
        let a = hb::continue_speed(&fe, &opts(5), &cont).unwrap();
        let b = hb::continue_speed(&duffing(), &opts(5), &cont).unwrap();
        assert_eq!(a.bifurcations.len(), 2);
        for (x, y) in a.bifurcations.iter().zip(&b.bifurcations) {
            assert_eq!(x.kind, y.kind);
            assert!((x.parameter - y.parameter).abs() < 1e-10);
        }
        let peak = |br: &Branch| {
            br.points
                .iter()
                .map(|p| p.orbits.first().map_or(0.0, |o| o.radius_max_m))
                .fold(0.0, f64::max)
        };
        assert!(peak(&a) > 2.8, "{}", peak(&a));
    }

    #[test]
    fn cubic_spring_tables_and_errors() {
        let text = format!(
            "{DUFFING}\n[[point_mass]]\nnode = 1\nmass = 0.05\n[[bearing]]\nnode = 0\nlink = 1\nkxx = 0.0453\n\
             [[cubic_spring]]\nnode = 0\nlink = 1\ndirection = \"radial\"\nk1 = 1.0\nk2 = 2.0\nk3 = 3.0\ntag = \"coupling\"\n\
             [[cubic_spring]]\nnode = 1\nk3 = 5.0\n"
        );
        let model = Model::from_toml_str(&text, "two.toml").unwrap();
        let sys = RotorSystem::assemble(&model).unwrap();
        let nl = build_nonlinear(&model, &sys).unwrap();
        // x only; radial between the nodes (4 DOFs); "xy" by default: one per axis.
        let n: Vec<usize> = nl.iter().map(|e| e.dofs().len()).collect();
        assert_eq!(n, [1, 4, 1, 1]);
        assert_eq!(nl[1].label(), "coupling (node 0–1)");
        for (bad, needle) in [
            (
                "[[cubic_spring]]\nnode = 0\n",
                "give at least one coefficient",
            ),
            (
                "[[cubic_spring]]\nnode = 0\nk3 = 1.0\ndirection = \"z\"\n",
                "direction",
            ),
            (
                "[[cubic_spring]]\nnode = 0\nlink = 0\nk3 = 1.0\n",
                "must differ",
            ),
        ] {
            let e = Model::from_toml_str(&format!("{DUFFING}\n{bad}"), "bad.toml")
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "{e}");
        }
        // A node without lateral DOFs.
        let m = Model::from_toml_str(
            &format!("{DUFFING}\n[[cubic_spring]]\nnode = 7\nk3 = 1.0\n"),
            "far.toml",
        )
        .unwrap();
        let s = RotorSystem::assemble(&m).unwrap();
        let e = build_nonlinear(&m, &s).unwrap_err().to_string();
        assert!(e.contains("lateral DOFs"), "{e}");
        // A model with neither shaft nor a mass at node 0.
        let e = Model::from_toml_str("[[point_mass]]\nnode = 1\nmass = 1.0\n", "e.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("Jeffcott"), "{e}");
    }
}

/// A Duffing oscillator pulled off centre by a constant force: its response modulates the
/// stiffness at Ω, so near Ω ≈ 2ω_eff the period-1 orbit loses stability by period doubling.
fn offset_duffing() -> DenseSystem {
    DenseSystem::oscillator(1.0, 0.05, 1.0)
        .with_element(Box::new(CubicSpring::new(
            "cubic",
            CubicLaw::Axis,
            &[0],
            CubicSpringParams {
                k1: 0.0,
                k2: 0.0,
                k3: 1.0,
            },
        )))
        .with_force(0, 0.5, 0.0, 0.0, 0)
        .with_force(0, 2.0, 1.0, 0.0, 0)
}

#[test]
fn period_doubling_is_a_branch_point_of_the_period_two_formulation() {
    let sys = offset_duffing();
    // From above, where the response is small and unique, down towards the resonance.
    let cont = ContinuationOptions {
        from: 3.5,
        to: 1.9,
        points: 40,
        ..Default::default()
    };
    let b1 = hb::continue_speed(&sys, &opts(6), &cont).unwrap();
    let pd: Vec<_> = b1
        .bifurcations
        .iter()
        .filter(|f| f.kind == BifurcationKind::PeriodDoubling)
        .collect();
    eprintln!(
        "ν = 1: {:?}",
        b1.bifurcations
            .iter()
            .map(|f| (f.kind, f.parameter, f.multiplier_re, f.multiplier_im))
            .collect::<Vec<_>>()
    );
    assert!(!pd.is_empty(), "{:?}", b1.bifurcations);
    for f in &pd {
        assert!(f.located);
        // |μ| = 1 at the located point; the real negative multiplier's Hill representative
        // (σ ± iω/2) leaves a small angle from truncation.
        let m = f.multiplier_re.hypot(f.multiplier_im);
        assert!(
            (m - 1.0).abs() < 1e-6 && f.multiplier_re < 0.0 && f.multiplier_im.abs() < 1e-3,
            "{} {}",
            f.multiplier_re,
            f.multiplier_im
        );
    }
    // The same orbits with base frequency Ω/2: harmonics 2, 4, …, 12 of Ω/2 are those of the
    // ν = 1 solution; at a period doubling the odd ones branch off (a pitchfork).
    let b2 = hb::continue_speed(
        &sys,
        &HbOptions {
            subharmonic: 2,
            stability: false,
            ..opts(12)
        },
        &cont,
    )
    .unwrap();
    let bp: Vec<f64> = b2
        .bifurcations
        .iter()
        .filter(|f| f.kind == BifurcationKind::BranchPoint)
        .map(|f| f.parameter)
        .collect();
    eprintln!("ν = 2: branch points {bp:?}");
    assert_eq!(bp.len(), pd.len());
    for (f, w) in pd.iter().zip(&bp) {
        assert!((f.parameter - w).abs() < 1e-5 * w, "{} vs {w}", f.parameter);
    }
    // The ν = 2 branch is the ν = 1 branch: no odd harmonic of Ω/2 on it.
    for p in &b2.points {
        let odd: f64 = (0..6)
            .map(|j| {
                let k = 2 * j + 1;
                p.coefficients[2 * k - 1].abs() + p.coefficients[2 * k].abs()
            })
            .sum();
        assert!(odd < 1e-10, "{odd}");
    }
}
