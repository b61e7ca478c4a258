//! Harmonic balance against shooting: on NLvib's Duffing oscillator
//! μ q̈ + c q̇ + κ q + γ q³ = P cos Ωt, each periodic solution of `hb` is a fixed point of the
//! one-period flow of the ODE, and its Hill multipliers are the eigenvalues of the monodromy
//! matrix found by integrating the variational equations with a fixed-step RK4 written here
//! (independent of rotordyn's integrators and of its harmonic balance).

use rotordyn::analysis::hb::{self, ContinuationOptions, HbOptions};

mod duffing;
use duffing::{duffing, C, GAMMA, KAPPA, MU, P};

/// State [q, v, Φ00, Φ01, Φ10, Φ11]: the ODE and its variational equation Φ' = A(t) Φ.
fn rhs(t: f64, w: f64, s: &[f64; 6]) -> [f64; 6] {
    let (q, v) = (s[0], s[1]);
    let a = (P * (w * t).cos() - C * v - KAPPA * q - GAMMA * q.powi(3)) / MU;
    let dq = -(KAPPA + 3.0 * GAMMA * q * q) / MU;
    let dv = -C / MU;
    // A = [[0, 1], [dq, dv]]; Φ' = A Φ, Φ row-major [Φ00, Φ01, Φ10, Φ11].
    [
        v,
        a,
        s[4],
        s[5],
        dq * s[2] + dv * s[4],
        dq * s[3] + dv * s[5],
    ]
}

/// One period T = 2π/Ω from (q0, v0) by RK4 with `steps` steps: final state and monodromy.
fn shoot(w: f64, q0: f64, v0: f64, steps: usize) -> [f64; 6] {
    let h = 2.0 * std::f64::consts::PI / w / steps as f64;
    let mut s = [q0, v0, 1.0, 0.0, 0.0, 1.0];
    let add = |a: &[f64; 6], b: &[f64; 6], f: f64| std::array::from_fn(|i| a[i] + f * b[i]);
    for k in 0..steps {
        let t = k as f64 * h;
        let k1 = rhs(t, w, &s);
        let k2 = rhs(t + h / 2.0, w, &add(&s, &k1, h / 2.0));
        let k3 = rhs(t + h / 2.0, w, &add(&s, &k2, h / 2.0));
        let k4 = rhs(t + h, w, &add(&s, &k3, h));
        s = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    s
}

/// Eigenvalues of the 2×2 monodromy [[a, b], [c, d]] as (re, im) pairs, largest modulus first.
fn eig2(a: f64, b: f64, c: f64, d: f64) -> [(f64, f64); 2] {
    let (tr, det) = (a + d, a * d - b * c);
    let disc = tr * tr / 4.0 - det;
    let mut e = if disc >= 0.0 {
        [(tr / 2.0 + disc.sqrt(), 0.0), (tr / 2.0 - disc.sqrt(), 0.0)]
    } else {
        [(tr / 2.0, (-disc).sqrt()), (tr / 2.0, -(-disc).sqrt())]
    };
    e.sort_by(|x, y| y.0.hypot(y.1).total_cmp(&x.0.hypot(x.1)));
    e
}

#[test]
fn harmonic_balance_orbits_are_shooting_fixed_points_with_the_monodromy_multipliers() {
    let sys = duffing();
    let opts = HbOptions {
        harmonics: 9,
        tolerance: 1e-12,
        ..Default::default()
    };
    let cont = ContinuationOptions {
        from: 0.5,
        to: 1.6,
        points: 60,
        ..Default::default()
    };
    let b = hb::continue_speed(&sys, &opts, &cont).unwrap();
    let nc = b.nonlinear_coordinates;
    assert_eq!(nc, 1);
    let (mut worst_fix, mut worst_mu, mut unstable_seen) = (0.0f64, 0.0f64, 0);
    for p in b.points.iter().step_by(3) {
        let w = p.speed_rad_s;
        let x = &p.coefficients;
        let h = (x.len() - 1) / 2;
        // q(0) = a0 + Σ a_k, q̇(0) = Σ k Ω b_k (q = a0 + Σ a_k cos kΩt + b_k sin kΩt).
        let q0 = x[0] + (1..=h).map(|k| x[2 * k - 1]).sum::<f64>();
        let v0 = (1..=h).map(|k| k as f64 * w * x[2 * k]).sum::<f64>();
        let s = shoot(w, q0, v0, 4000);
        let scale = q0.hypot(v0 / w);
        let fix = (s[0] - q0).hypot((s[1] - v0) / w) / scale;
        worst_fix = worst_fix.max(fix);
        let mono = eig2(s[2], s[3], s[4], s[5]);
        // Liouville: μ1 μ2 = det Φ(T) = exp(−cT/μ).
        let det = s[2] * s[5] - s[3] * s[4];
        let t = 2.0 * std::f64::consts::PI / w;
        assert!(
            (det / (-C * t / MU).exp() - 1.0).abs() < 1e-9,
            "det Φ = {det}"
        );
        let st = p.stability.as_ref().expect("stability computed by default");
        let hill = st.multipliers[0];
        let d = (hill[0] - mono[0].0).hypot(hill[1].abs() - mono[0].1.abs());
        worst_mu = worst_mu.max(d);
        assert_eq!(
            st.stable,
            mono[0].0.hypot(mono[0].1) < 1.0,
            "Ω = {w}: Hill says stable = {}, the monodromy's largest |μ| = {}",
            st.stable,
            mono[0].0.hypot(mono[0].1)
        );
        if !st.stable {
            unstable_seen += 1;
        }
    }
    eprintln!("worst fixed-point defect {worst_fix:e}, worst multiplier difference {worst_mu:e}");
    // Measured: defect 1.9e-8, multipliers 4.0e-7. The defect is the HB truncation at H = 9
    // (RK4 with 4000 steps per period contributes ~1e-12) and the multiplier difference that
    // of the truncated Hill matrix; the bounds leave a factor 5 and 25.
    assert!(
        worst_fix < 1e-7,
        "HB orbit is no shooting fixed point: {worst_fix:e}"
    );
    assert!(
        worst_mu < 1e-5,
        "Hill and monodromy multipliers differ by {worst_mu:e}"
    );
    assert!(
        unstable_seen > 0,
        "the middle (unstable) branch was not sampled"
    );
}
