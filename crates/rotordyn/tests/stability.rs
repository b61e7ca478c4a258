//! Level I stability against the closed form of a Jeffcott rotor with cross-coupling.
//!
//! Isotropic Jeffcott rotor with z = x + iy: m z̈ + c ż + (k − iq) z = 0 for kxy = +q, kyx = −q.
//! z = e^{λt}: mλ² + cλ + k − iq = 0. The root with Im λ > 0 whirls forward; it reaches
//! Re λ = 0 at ω² = k/m, q = cω, so the onset is q0 = c ω_n.

use num_complex::Complex64;
use rotordyn::analysis::stability::{
    anticipated_cross_coupling, stability, StabilityOptions, Stage,
};
use rotordyn::model::{examples, Model};
use rotordyn::units::linspace;
use std::f64::consts::PI;

fn jeffcott(k: f64, c: f64) -> Model {
    examples::jeffcott(10.0, k, c)
}

/// Closed-form log decrements (forward, backward) of the Jeffcott rotor with cross-coupling q.
fn closed_form(m: f64, k: f64, c: f64, q: f64) -> (f64, f64) {
    let disc = Complex64::new(c * c - 4.0 * m * k, 4.0 * m * q).sqrt();
    let roots = [(-c + disc) / (2.0 * m), (-c - disc) / (2.0 * m)];
    let logdec = |l: Complex64| -2.0 * PI * l.re / l.im.abs();
    let fwd = roots.iter().find(|l| l.im > 0.0).unwrap();
    let bwd = roots.iter().find(|l| l.im < 0.0).unwrap();
    (logdec(*fwd), logdec(*bwd))
}

const M: f64 = 10.0;
const K: f64 = 1e6;

fn damping() -> f64 {
    2.0 * 0.05 * (K * M).sqrt()
}

#[test]
fn jeffcott_onset_and_log_dec_against_closed_form() {
    let c = damping();
    let q0_exact = c * (K / M).sqrt(); // 1e5 N/m
                                       // 300 rad/s: the disk's gyroscopic nutation (2Ω = 600 rad/s) stays above ω_n = 316 rad/s.
                                       // 0 rad/s: forward and backward are degenerate at q = 0 and the mode is tracked by MAC.
    for speed in [300.0, 0.0] {
        let opts = StabilityOptions {
            speed_rad_s: speed,
            nodes: vec![0],
            q_values: linspace(0.0, 2e5, 21),
            q_anticipated: None,
        };
        let r = stability(&jeffcott(K, c), &opts).unwrap();
        let q0 = r.q0_n_m.unwrap();
        // The stub adds 3e-8 kg to 10 kg and the root is refined to 1e-12: 1e-6 relative.
        assert!(
            (q0 / q0_exact - 1.0).abs() < 1e-6,
            "speed {speed}: q0 {q0} vs {q0_exact}"
        );
        for p in &r.points {
            let (f, b) = closed_form(M, K, c, p.q_n_m);
            // Eigenvalue accuracy and the stub's mass: 1e-6 absolute on δ ≈ 0.3.
            assert!(
                (p.log_dec_forward - f).abs() < 1e-6,
                "q {}: fwd {} vs {f}",
                p.q_n_m,
                p.log_dec_forward
            );
            if p.q_n_m > 0.0 {
                let bd = p.log_dec_backward.unwrap();
                assert!((bd - b).abs() < 1e-6, "q {}: bwd {bd} vs {b}", p.q_n_m);
            }
        }
        // The sign: forward log dec falls with q, backward rises.
        for w in r.points.windows(2) {
            assert!(w[1].log_dec_forward < w[0].log_dec_forward);
        }
        let bwd: Vec<f64> = r.points[1..]
            .iter()
            .map(|p| p.log_dec_backward.unwrap())
            .collect();
        assert!(bwd.windows(2).all(|w| w[1] > w[0]));
        assert!(!r.unstable_at_zero);
    }
}

#[test]
fn split_over_nodes_adds_up() {
    // q is the total: split as q/2 + q/2 over the same node twice it must give the same onset
    // q0 = c ω_n (1e-6 as above).
    let c = damping();
    let opts = StabilityOptions {
        speed_rad_s: 300.0,
        nodes: vec![0, 0],
        q_values: linspace(0.0, 2e5, 11),
        q_anticipated: None,
    };
    let q0 = stability(&jeffcott(K, c), &opts).unwrap().q0_n_m.unwrap();
    assert!((q0 / (c * (K / M).sqrt()) - 1.0).abs() < 1e-6, "{q0}");
}

#[test]
fn level_one_verdict() {
    let c = damping();
    let base = StabilityOptions {
        speed_rad_s: 300.0,
        nodes: vec![0],
        q_values: linspace(0.0, 2e5, 11),
        q_anticipated: Some(4e4),
    };
    // q_A = 4e4: q0/q_A = 2.5 and δ_A (closed form ≈ 0.19) ≥ 0.1 → pass.
    let r = stability(&jeffcott(K, c), &base).unwrap();
    let l = r.level_one.unwrap();
    let (fa, _) = closed_form(M, K, c, 4e4);
    assert!((l.log_dec_at_q_anticipated - fa).abs() < 1e-6);
    assert!((l.ratio.unwrap() - 2.5).abs() < 1e-5);
    assert!(l.pass);
    // q_A = 6e4: ratio 1.67 < 2 → fail.
    let r = stability(
        &jeffcott(K, c),
        &StabilityOptions {
            q_anticipated: Some(6e4),
            ..base.clone()
        },
    )
    .unwrap();
    assert!(!r.level_one.unwrap().pass);
    // Bad input: an error naming the node, not a panic.
    let e = stability(
        &jeffcott(K, c),
        &StabilityOptions {
            nodes: vec![7],
            ..base
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("node = 7"));
}

#[test]
fn anticipated_cross_coupling_by_torque() {
    // Alford: q = B_c T (ρd/ρs)/(D H) with T = P/ω. 1 MW at 10000 rpm: T = 954.93 N·m,
    // q = 3 · 954.93 · 1.5 / (0.3 · 0.02) = 7.162e5 N/m.
    let s = Stage {
        power_w: 1e6,
        diameter_m: 0.3,
        height_m: 0.02,
        density_ratio: 1.5,
    };
    let q = anticipated_cross_coupling(&[s], 10000.0, 3.0).unwrap();
    let t = 1e6 / (10000.0 * PI / 30.0);
    assert!((q / (3.0 * t * 1.5 / (0.3 * 0.02)) - 1.0).abs() < 1e-12);
    assert!((q - 7.162e5).abs() < 100.0);
    // Stages add.
    let q2 = anticipated_cross_coupling(&[s, s], 10000.0, 3.0).unwrap();
    assert!((q2 / q - 2.0).abs() < 1e-12);
    assert!(anticipated_cross_coupling(&[], 10000.0, 3.0).is_err());
}

#[test]
fn damped_two_disk_rotor_root_and_tracking() {
    use rotordyn::analysis::stability::with_cross_coupling;
    use rotordyn::analysis::{modal, ModalOptions, ModeKind, Whirl};
    use rotordyn::assembly::RotorSystem;
    use rotordyn::model::Coefficient::Constant as C;
    // Friswell 5.9.1 with 2 kN·s/m bearing damping, cross-coupling at midspan, 4000 rpm.
    let mut model = examples::friswell_5_9_1(6);
    for b in &mut model.bearings {
        b.c = [C(2e3), C(0.0), C(0.0), C(2e3)];
    }
    let speed = 4000.0 * PI / 30.0;
    let opts = StabilityOptions {
        speed_rad_s: speed,
        nodes: vec![3],
        q_values: linspace(0.0, 4e5, 9),
        q_anticipated: None,
    };
    let r = stability(&model, &opts).unwrap();
    // Independent identification at each q > 0: the lowest-frequency forward lateral mode of a
    // separate modal solve must be the MAC-tracked one (same log dec to round-off).
    let first_forward = |q: f64| {
        let sys = RotorSystem::assemble(&with_cross_coupling(&model, &[3], q)).unwrap();
        let res = modal(&sys, &ModalOptions::default().at(speed)).unwrap();
        let m = res
            .flexible()
            .filter(|m| m.whirl == Whirl::Forward && m.kind == ModeKind::Lateral)
            .min_by(|a, b| {
                a.damped_frequency_rad_s
                    .total_cmp(&b.damped_frequency_rad_s)
            })
            .unwrap()
            .clone();
        m
    };
    for p in &r.points[1..] {
        let m = first_forward(p.q_n_m);
        assert!(
            (m.log_dec - p.log_dec_forward).abs() < 1e-9,
            "q {}",
            p.q_n_m
        );
        assert!((m.damped_frequency_rad_s - p.frequency_forward_rad_s).abs() < 1e-6);
    }
    // The root: the log dec at q0 from a separate solve is zero, and q0 lies in the first
    // bracket with a sign change.
    let q0 = r.q0_n_m.unwrap();
    let d0 = first_forward(q0).log_dec;
    // Regula falsi stops at 1e-12 of the bracket or |δ| < 1e-12; δ' ~ 5e-6 per N/m: 1e-8.
    assert!(d0.abs() < 1e-8, "log dec at q0 = {d0}");
    let i = r
        .points
        .iter()
        .position(|p| p.log_dec_forward <= 0.0)
        .unwrap();
    assert!(r.points[i - 1].q_n_m < q0 && q0 <= r.points[i].q_n_m);
}
