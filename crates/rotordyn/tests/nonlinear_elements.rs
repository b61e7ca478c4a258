//! Nonlinear elements against independent references: SFD pressure quadrature, Chu & Zhang
//! rub closed form, Hertz ball-bearing sums, finite-difference Jacobians, conservation of the
//! penalty forces, and the model/builder layer.

use std::f64::consts::PI;

use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::nonlinear_build::{build_model_blade_rubs, build_nonlinear};
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::elements::ball_bearing::{BallBearing, BallBearingParams};
use rotordyn::elements::blade_rub::{BladeRub, BladeRubParams, BladeTip};
use rotordyn::elements::contact::Penalty;
use rotordyn::elements::nonlinear::{evaluate_owned, jacobian_error, NlInput, NonlinearElement};
use rotordyn::elements::rub::{Friction, Rub, RubParams};
use rotordyn::elements::sfd::{Film, Sfd, SfdParams};
use rotordyn::model::{examples, Model};

/// Deterministic pseudo-random numbers in (−1, 1).
fn rnd(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

fn input<'a>(q: &'a [f64], v: &'a [f64], angle: f64, speed: f64) -> NlInput<'a> {
    NlInput {
        t: 0.0,
        angle,
        speed,
        q,
        v,
    }
}

/// Adaptive Simpson quadrature of f over (a, b) to absolute tolerance tol.
fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    fn rec(
        f: &dyn Fn(f64) -> f64,
        a: f64,
        b: f64,
        fa: f64,
        fm: f64,
        fb: f64,
        whole: f64,
        tol: f64,
        depth: u32,
    ) -> f64 {
        let m = 0.5 * (a + b);
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = (f(lm), f(rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        if depth == 0 || (left + right - whole).abs() <= 15.0 * tol {
            return left + right + (left + right - whole) / 15.0;
        }
        rec(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1)
            + rec(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1)
    }
    let (fa, fm, fb) = (f(a), f(0.5 * (a + b)), f(b));
    rec(
        f,
        a,
        b,
        fa,
        fm,
        fb,
        (b - a) / 6.0 * (fa + 4.0 * fm + fb),
        tol,
        50,
    )
}

/// Film force on the journal (F_r, F_t) from the Reynolds short-bearing pressure
/// p = 6μ/h³ (L²/4 − z²)(ė cos θ + e ψ̇ sin θ), integrated over θ (adaptive Simpson) and z.
fn quadrature_force(p: &SfdParams, e: f64, edot: f64, epsidot: f64, cavitated: bool) -> (f64, f64) {
    let c = p.clearance;
    let eps = e / c;
    // z: Simpson's rule with 3 points is exact for the parabola L²/4 − z².
    let zw: f64 = {
        let l = p.length;
        let g = |z: f64| l * l / 4.0 - z * z;
        l / 6.0 * (g(-l / 2.0) + 4.0 * g(0.0) + g(l / 2.0))
    };
    let pr = |th: f64| {
        let h = c * (1.0 - eps * th.cos());
        let s = edot * th.cos() + epsidot * th.sin();
        let s = if cavitated { s.max(0.0) } else { s };
        6.0 * p.viscosity / (h * h * h) * s * zw
    };
    let scale = p.force_scale() * (edot.abs() + epsidot.abs()) / c + 1e-300;
    let tol = 1e-12 * scale / p.radius;
    // 64 panels, each adaptive, also split where ė cos θ + e ψ̇ sin θ changes sign (the kink
    // of the cavitated pressure), so that every panel's integrand is smooth.
    let mut cuts: Vec<f64> = (0..=64).map(|k| 2.0 * PI * k as f64 / 64.0).collect();
    let z0 = (-edot).atan2(epsidot).rem_euclid(2.0 * PI);
    cuts.push(z0);
    cuts.push((z0 + PI).rem_euclid(2.0 * PI));
    cuts.sort_by(f64::total_cmp);
    let (mut fr, mut ft) = (0.0, 0.0);
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b > a {
            fr -= p.radius * simpson(&|th| pr(th) * th.cos(), a, b, tol / 64.0);
            ft -= p.radius * simpson(&|th| pr(th) * th.sin(), a, b, tol / 64.0);
        }
    }
    (fr, ft)
}

#[test]
fn sfd_general_motion_matches_pressure_quadrature() {
    let mut st = 11u64;
    let mut worst = 0.0f64;
    for film in [Film::Pi, Film::TwoPi] {
        let mut p = SfdParams::new(0.06, 0.025, 1.5e-4, 0.02, 1e9);
        p.film = film;
        let el = Sfd::new("sfd", [0, 1], None, p.clone());
        let c = p.clearance;
        for _ in 0..60 {
            let eps = 0.9 * rnd(&mut st).abs() + 0.01;
            let psi = PI * rnd(&mut st);
            let (edot, epsidot) = (c * 200.0 * rnd(&mut st), c * 200.0 * rnd(&mut st));
            let e = eps * c;
            let (s, co) = psi.sin_cos();
            let q = [e * co, e * s];
            let v = [edot * co - epsidot * s, edot * s + epsidot * co];
            let (f, _, _) = evaluate_owned(&el, &input(&q, &v, 0.0, 0.0));
            let (fr, ft) = (f[0] * co + f[1] * s, -f[0] * s + f[1] * co);
            let (qr, qt) = quadrature_force(&p, e, edot, epsidot, film == Film::Pi);
            let big = qr.abs().max(qt.abs());
            let err = (fr - qr).abs().max((ft - qt).abs()) / big;
            worst = worst.max(err);
            // Quadrature to 1e-12 of the force scale: 1e-8 leaves room for its kink at the
            // film boundary, far below any modelling error the closed forms could hide.
            assert!(
                err < 1e-8,
                "{film:?} eps {eps}: ({fr}, {ft}) vs ({qr}, {qt})"
            );
        }
    }
    eprintln!("SFD vs pressure quadrature: worst relative error {worst:.2e}");
}

fn rub_params(model: Friction) -> RubParams {
    RubParams {
        clearance: 1e-4,
        contact: Penalty {
            stiffness: 2e7,
            damping: 300.0,
            depth: 1e-6,
        },
        friction: 0.2,
        stator: [1e-5, -2e-5],
        radius: 0.04,
        model,
        v_eps: 1e-3,
    }
}

#[test]
fn rub_zero_inside_clearance_and_chu_zhang_outside() {
    let mut p = rub_params(Friction::ChuZhang);
    p.stator = [0.0, 0.0];
    p.contact.damping = 0.0;
    let el = Rub::new("rub", [0, 1], None, p.clone());
    let mut st = 5u64;
    for _ in 0..200 {
        let r = p.clearance * (1.0 + 0.5 * rnd(&mut st));
        let a = PI * rnd(&mut st);
        let q = [r * a.cos(), r * a.sin()];
        let v = [0.3 * rnd(&mut st), 0.3 * rnd(&mut st)];
        let (f, dq, dv) = evaluate_owned(&el, &input(&q, &v, 0.0, 500.0));
        if r <= p.clearance {
            assert!(f.iter().chain(&dq).chain(&dv).all(|x| *x == 0.0));
        } else {
            // REFERENCES §5, counter-clockwise spin.
            let g = -p.contact.stiffness * (1.0 - p.clearance / r);
            let want = [
                g * (q[0] - p.friction * q[1]),
                g * (p.friction * q[0] + q[1]),
            ];
            for k in 0..2 {
                assert!(
                    (f[k] - want[k]).abs() <= 1e-12 * want[k].abs().max(1e-300),
                    "{f:?} vs {want:?}"
                );
            }
        }
    }
}

#[test]
fn rub_friction_opposes_sliding_and_brakes_torsion() {
    let p = rub_params(Friction::Smooth);
    let el = Rub::new("rub", [0, 1], Some(2), p.clone());
    let mut st = 9u64;
    let mut checked = 0;
    for _ in 0..300 {
        let r = p.clearance * (1.0 + 0.3 * rnd(&mut st).abs()) + 1e-9;
        let a = PI * rnd(&mut st);
        let q = [p.stator[0] + r * a.cos(), p.stator[1] + r * a.sin(), 0.0];
        let v = [2.0 * rnd(&mut st), 2.0 * rnd(&mut st), 50.0 * rnd(&mut st)];
        let speed = 300.0 * rnd(&mut st);
        let (f, _, _) = evaluate_owned(&el, &input(&q, &v, 0.0, speed));
        let (n, t) = ([a.cos(), a.sin()], [-a.sin(), a.cos()]);
        let (fn_, ft) = (-(f[0] * n[0] + f[1] * n[1]), f[0] * t[0] + f[1] * t[1]);
        let slide = (speed + v[2]) * p.radius + v[0] * t[0] + v[1] * t[1];
        assert!(fn_ >= 0.0, "normal force pulls: {fn_}");
        assert!(ft * slide <= 0.0, "friction {ft} along sliding {slide}");
        assert!(f[2] * (speed + v[2]) <= 0.0 || slide * (speed + v[2]) < 0.0);
        if slide.abs() > 20.0 * p.v_eps && fn_ > 0.0 {
            // tanh(20) = 1 − 8e-18: Coulomb's law exactly.
            assert!((ft.abs() - p.friction * fn_).abs() < 1e-12 * fn_);
            assert!((f[2] - p.radius * ft).abs() < 1e-12 * fn_ * p.radius);
            checked += 1;
        }
    }
    assert!(checked > 100);
}

fn ball_params(clearance: f64) -> BallBearingParams {
    BallBearingParams {
        n_balls: 9,
        k_hertz: 1.3e10,
        clearance,
        r_inner: 0.02,
        r_outer: 0.03,
        damping: 150.0,
    }
}

#[test]
fn ball_bearing_varying_compliance_frequency() {
    // Journal held at a static deflection under a vertical load; the cage turns at
    // ω_c = Ω r_i / (r_i + r_o): the force must ripple at N_b ω_c and nothing lower.
    let p = ball_params(5e-6);
    let el = BallBearing::new("bb", [0, 1], p.clone());
    let (omega, y) = (400.0, -2e-5);
    let w_vc = p.n_balls as f64 * omega * p.r_inner / (p.r_inner + p.r_outer);
    let (periods, m) = (10usize, 64usize);
    let t_total = periods as f64 * 2.0 * PI / w_vc;
    let n = periods * m;
    let fy: Vec<f64> = (0..n)
        .map(|k| {
            let t = t_total * k as f64 / n as f64;
            evaluate_owned(&el, &input(&[0.0, y], &[0.0, 0.0], omega * t, omega)).0[1]
        })
        .collect();
    let amp = |bin: usize| {
        let (mut re, mut im) = (0.0, 0.0);
        for (k, f) in fy.iter().enumerate() {
            let a = 2.0 * PI * (bin * k) as f64 / n as f64;
            re += f * a.cos();
            im += f * a.sin();
        }
        2.0 * re.hypot(im) / n as f64
    };
    let mean: f64 = fy.iter().sum::<f64>() / n as f64;
    assert!(mean > 0.0, "bearing must push the journal back up: {mean}");
    let peak = amp(periods);
    assert!(peak > 1e-3 * mean, "ripple {peak} N on {mean} N");
    // Bins 1 … 9 are below N_b ω_c (frequencies k ω_vc / 10): no content there beyond
    // rounding (1e-9 of the mean force).
    for bin in 1..periods {
        assert!(amp(bin) < 1e-9 * mean, "bin {bin}: {}", amp(bin));
    }
    eprintln!("ball bearing: mean {mean:.3} N, ripple at N_b ω_c {peak:.4} N (0-peak)");
}

#[test]
fn ball_bearing_static_stiffness_matches_hertz_closed_form() {
    // Clearance-free: F_y = −k_h y^{3/2} Σ_{sin θ_j>0} sin^{5/2} θ_j. Averaged over the cage
    // angle the sum is exactly (N_b/2π) ∫_0^π sin^{5/2} = (N_b/2π) √π Γ(7/4)/Γ(9/4), so
    // ⟨F⟩ = k_h S y^{3/2} and the static stiffness ⟨k⟩ = (3/2) k_h S y^{1/2} = (3/2) W / y.
    let p = ball_params(0.0);
    let el = BallBearing::new("bb", [0, 1], p.clone());
    let (g74, g94) = (0.919_062_526_848_883_2, 1.133_003_096_319_347_1);
    let s = p.n_balls as f64 / (2.0 * PI) * PI.sqrt() * g74 / g94;
    let y = 1e-5;
    let m = 20000;
    let pass = 2.0 * PI / p.n_balls as f64 * (p.r_inner + p.r_outer) / p.r_inner;
    let (mut f_avg, mut k_avg) = (0.0, 0.0);
    for k in 0..m {
        let angle = pass * (k as f64 + 0.5) / m as f64;
        let (f, dq, _) = evaluate_owned(&el, &input(&[0.0, y], &[0.0, 0.0], angle, 0.0));
        f_avg += -f[1] / m as f64;
        k_avg += -dq[3] / m as f64;
    }
    let w = p.k_hertz * s * y.powf(1.5);
    let kw = 1.5 * w / y;
    // Midpoint rule over one ball pass: error ~ m^{-2.5} (force) and m^{-1.5} (stiffness,
    // √ onset of each contact): 1e-7 and 1e-5 relative.
    assert!((f_avg - w).abs() < 1e-7 * w, "{f_avg} vs {w}");
    assert!((k_avg - kw).abs() < 1e-5 * kw, "{k_avg} vs {kw}");
    eprintln!("ball bearing: W {w:.4} N, stiffness {k_avg:.6e} vs closed form {kw:.6e} N/m");
}

fn blade_rub(model: Friction) -> BladeRub {
    let params = BladeRubParams {
        clearance: 2e-5,
        contact: Penalty {
            stiffness: 5e6,
            damping: 50.0,
            depth: 1e-6,
        },
        friction: 0.15,
        model,
        v_eps: 1e-3,
        offset: [3e-5, -1e-5],
        ovality: 1e-5,
        ovality_angle: 0.4,
    };
    let tip = BladeTip {
        dofs: [0, 1, 2, 3],
        hub_angle: 0.7,
        tip_radius: 0.27,
        in_plane: true,
    };
    BladeRub::new("blade rub", tip, params)
}

#[test]
fn every_jacobian_matches_finite_differences() {
    let mut st = 21u64;
    // Central differences with steps 1e-6 of each state's scale: truncation ~1e-9 and
    // rounding ~1e-10 of the largest entry; states within 1e-3 of a contact onset (where the
    // Jacobian jumps) are skipped.
    let tol = 1e-6;
    let mut report = Vec::new();
    // Rub, both friction models, with and without torsion.
    for (model, tors) in [
        (Friction::Smooth, true),
        (Friction::ChuZhang, false),
        (Friction::Smooth, false),
    ] {
        let p = rub_params(model);
        let el = Rub::new("rub", [0, 1], tors.then_some(2), p.clone());
        let mut worst = (0.0f64, 0.0f64);
        for _ in 0..300 {
            let r = p.clearance * (1.0 + 0.5 * rnd(&mut st));
            if (r / p.clearance - 1.0).abs() < 1e-3 {
                continue;
            }
            let a = PI * rnd(&mut st);
            let q = [
                p.stator[0] + r * a.cos(),
                p.stator[1] + r * a.sin(),
                0.1 * rnd(&mut st),
            ];
            let v = [0.05 * rnd(&mut st), 0.05 * rnd(&mut st), 0.5 * rnd(&mut st)];
            let nd = el.dofs().len();
            let inp = input(&q[..nd], &v[..nd], 0.3, 0.05 * rnd(&mut st));
            let (eq, ev) = jacobian_error(&el, &inp, 1e-6 * p.clearance, 1e-7, 0.0);
            worst = (worst.0.max(eq), worst.1.max(ev));
        }
        assert!(worst.0 < tol && worst.1 < tol, "rub {model:?}: {worst:?}");
        report.push(format!(
            "rub {model:?} torsion {tors}: {:.1e}/{:.1e}",
            worst.0, worst.1
        ));
    }
    // Ball bearing.
    let p = ball_params(4e-6);
    let el = BallBearing::new("bb", [0, 1], p.clone());
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..300 {
        let q = [3e-5 * rnd(&mut st), 3e-5 * rnd(&mut st)];
        let v = [0.01 * rnd(&mut st), 0.01 * rnd(&mut st)];
        let angle = 10.0 * rnd(&mut st);
        let inp = input(&q, &v, angle, 100.0);
        // Skip states with a ball within 1e-3 of its contact onset (√ in the stiffness).
        let near = (0..p.n_balls).any(|j| {
            let th = p.cage_angle(angle) + 2.0 * PI * j as f64 / p.n_balls as f64;
            (q[0] * th.cos() + q[1] * th.sin() - p.clearance).abs() < 3e-8
        });
        if near {
            continue;
        }
        let (eq, ev) = jacobian_error(&el, &inp, 1e-12, 1e-6, 0.0);
        worst = (worst.0.max(eq), worst.1.max(ev));
    }
    assert!(worst.0 < tol && worst.1 < tol, "ball bearing: {worst:?}");
    report.push(format!("ball bearing: {:.1e}/{:.1e}", worst.0, worst.1));
    // Blade rub, both friction models.
    for model in [Friction::Smooth, Friction::ChuZhang] {
        let el = blade_rub(model);
        let mut worst = (0.0f64, 0.0f64);
        let mut n = 0;
        for _ in 0..400 {
            let q = [
                6e-5 * rnd(&mut st),
                6e-5 * rnd(&mut st),
                0.01 * rnd(&mut st),
                1e-4 * rnd(&mut st),
            ];
            let v = [
                0.01 * rnd(&mut st),
                0.01 * rnd(&mut st),
                0.1 * rnd(&mut st),
                0.01 * rnd(&mut st),
            ];
            let (angle, speed) = (PI * rnd(&mut st), 0.02 * rnd(&mut st));
            let inp = input(&q, &v, angle, speed);
            let pot = el.potential(&inp);
            if pot == 0.0 || pot < 0.5 * 5e6 * (2e-8f64).powi(2) {
                continue; // separated, or within 2e-8 m of the onset
            }
            let (eq, ev) = jacobian_error(&el, &inp, 1e-12, 1e-7, 0.0);
            worst = (worst.0.max(eq), worst.1.max(ev));
            n += 1;
        }
        assert!(n > 50, "only {n} contact states");
        assert!(
            worst.0 < tol && worst.1 < tol,
            "blade rub {model:?}: {worst:?}"
        );
        report.push(format!(
            "blade rub {model:?}: {:.1e}/{:.1e} ({n} states)",
            worst.0, worst.1
        ));
    }
    eprintln!("Jacobian errors (∂f/∂q, ∂f/∂q̇): {}", report.join("; "));
}

/// ∮ f·dq around a circle in the plane of DOFs (i, j) of `q0` (64-point trapezoid on a
/// piecewise-smooth periodic integrand: 16384 points), and ∮ |f||dq|.
fn loop_work(
    el: &dyn NonlinearElement,
    q0: &[f64],
    (i, j): (usize, usize),
    rho: (f64, f64),
    angle: f64,
) -> (f64, f64) {
    let n = q0.len();
    let m = 16384;
    let v = vec![0.0; n];
    let (mut w, mut wa) = (0.0, 0.0);
    for k in 0..m {
        let s = 2.0 * PI * k as f64 / m as f64;
        let mut q = q0.to_vec();
        q[i] += rho.0 * s.cos();
        q[j] += rho.1 * s.sin();
        let f = evaluate_owned(el, &input(&q, &v, angle, 0.0)).0;
        let (dqi, dqj) = (-rho.0 * s.sin(), rho.1 * s.cos());
        w += (f[i] * dqi + f[j] * dqj) * 2.0 * PI / m as f64;
        wa += (f[i] * dqi).abs() + (f[j] * dqj).abs();
    }
    (w, wa * 2.0 * PI / m as f64)
}

#[test]
fn penalty_forces_derive_from_their_potential() {
    // Conservative parts only (no damping, no friction, zero velocity): the force equals
    // −∇V (central differences) and the work around a closed path through contact is zero.
    let mut rp = rub_params(Friction::Smooth);
    rp.contact.damping = 0.0;
    rp.friction = 0.0;
    let rub = Rub::new("rub", [0, 1], None, rp.clone());
    let mut sp = SfdParams::new(0.05, 0.02, 2e-4, 0.01, 3e8);
    sp.spring_stiffness = 1e5;
    sp.x0 = 1e-5;
    let sfd = Sfd::new("sfd", [0, 1], None, sp.clone());
    let bb = BallBearing::new("bb", [0, 1], ball_params(2e-6));
    let mut br = blade_rub(Friction::Smooth);
    br.params.contact.damping = 0.0;
    br.params.friction = 0.0;
    let cases: Vec<(&dyn NonlinearElement, Vec<f64>, (usize, usize), (f64, f64))> = vec![
        (&rub, vec![2e-5, 0.0], (0, 1), (1.1e-4, 0.9e-4)),
        (&sfd, vec![0.0, 1e-5], (0, 1), (2.1e-4, 2.0e-4)),
        (&bb, vec![0.0, 0.0], (0, 1), (1e-5, 1.5e-5)),
        (&br, vec![1e-5, 0.0, 0.0, 0.0], (0, 1), (4e-5, 4e-5)),
        (&br, vec![4e-5, 0.0, 0.0, 0.0], (0, 2), (1e-5, 0.05)),
    ];
    for (el, q0, plane, rho) in cases {
        let (w, wa) = loop_work(el, &q0, plane, rho, 0.3);
        // Trapezoid on a periodic C¹ (rub, SFD, blade) or C^{1/2} (Hertz) integrand: 1e-7.
        assert!(
            wa > 0.0 && w.abs() < 1e-7 * wa,
            "{}: loop work {w} of {wa}",
            el.label()
        );
        let n = q0.len();
        let v = vec![0.0; n];
        let mut q = q0.clone();
        q[plane.0] += 0.7 * rho.0;
        q[plane.1] += 0.4 * rho.1;
        let f = evaluate_owned(el, &input(&q, &v, 0.3, 0.0)).0;
        for k in 0..n {
            let h = 1e-9 * if k == 2 && n == 4 { 1e2 } else { 1.0 };
            let (mut a, mut b) = (q.clone(), q.clone());
            a[k] += h;
            b[k] -= h;
            let g = (el.potential(&input(&a, &v, 0.3, 0.0))
                - el.potential(&input(&b, &v, 0.3, 0.0)))
                / (2.0 * h);
            let big = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(
                (f[k] + g).abs() < 1e-5 * big,
                "{}: f[{k}] = {} vs −∂V = {}",
                el.label(),
                f[k],
                -g
            );
        }
    }
}

#[test]
fn blade_rub_local_contact_pushes_hub_and_brakes_rotor() {
    let mut el = blade_rub(Friction::Smooth);
    el.params.contact.damping = 0.0;
    el.params.ovality = 0.0;
    el.params.offset = [0.0, 0.0];
    let speed = 500.0;
    // Hub displaced toward +x by 3× the clearance: only a blade pointing near +x rubs.
    let q = [6e-5, 0.0, 0.0, 0.0];
    let v = [0.0; 4];
    let mut touched = 0;
    for k in 0..360 {
        let angle = 2.0 * PI * k as f64 / 360.0 - 0.7;
        let (f, _, _) = evaluate_owned(&el, &input(&q, &v, angle, speed));
        let pen = -2e-5 + 6e-5 * angle.add_hub().cos();
        if pen <= 0.0 {
            assert!(f.iter().all(|x| *x == 0.0));
            continue;
        }
        touched += 1;
        let th = angle.add_hub();
        // Normal force along the blade pushes the hub back; friction on the tip against the
        // rotation: tip force and braking torque R_tip·F_T.
        let fnrm = 5e6 * pen;
        let ft = -0.15 * fnrm;
        assert!((f[0] - (-fnrm * th.cos() - ft * th.sin())).abs() < 1e-9 * fnrm);
        assert!((f[3] - ft).abs() < 1e-9 * fnrm);
        assert!(f[2] < 0.0, "torque {}", f[2]);
    }
    assert!(
        touched > 0 && touched < 180,
        "{touched} of 360 angles in contact"
    );
}

trait AddHub {
    fn add_hub(self) -> f64;
}
impl AddHub for f64 {
    fn add_hub(self) -> f64 {
        self + 0.7
    }
}

const ROTOR: &str = r#"
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810.0
[[shaft]]
length = 1.0
od = 0.05
material = "steel"
elements = 4
[[bearing]]
node = 0
kxx = 1e6
[[bearing]]
node = 4
kxx = 1e6
"#;

#[test]
fn model_tables_build_elements_on_the_right_dofs() {
    let text = format!(
        "{ROTOR}
[[sfd]]
node = 1
R = 0.05
L = 0.02
c = 2e-4
mu = 0.01
film = \"2pi\"
k = 2e5
l1 = 0.01
[[rub]]
node = 2
clearance = 1e-4
stiffness = 1e7
friction = 0.1
radius = 0.025
[[ball_bearing]]
node = 4
n_balls = 8
k_hertz = 1e10
r_inner = 0.02
r_outer = 0.03
"
    );
    let model = Model::from_toml_str(&text, "nl.toml").unwrap();
    assert_eq!(model.nonlinear.sfd[0].params.film, Film::TwoPi);
    let sys = RotorSystem::assemble(&model).unwrap();
    let els = build_nonlinear(&model, &sys).unwrap();
    assert_eq!(els.len(), 3);
    let g = |n, d| sys.dofs.get(n, d).unwrap();
    assert_eq!(
        els[0].dofs(),
        &[g(1, Dof::X), g(1, Dof::Y), g(1, Dof::Rx), g(1, Dof::Ry)]
    );
    assert_eq!(els[1].dofs(), &[g(2, Dof::X), g(2, Dof::Y), g(2, Dof::Rz)]);
    assert_eq!(els[2].dofs(), &[g(4, Dof::X), g(4, Dof::Y)]);
    assert!(els[0].label().contains("node 1"));
}

#[test]
fn blade_rubs_on_every_blade_of_the_lumped_model() {
    // The example's casing, moved off centre (a local rub).
    let text = examples::BRSB_TOML.replacen(
        "friction = 0.15\ntag = \"casing\"",
        "friction = 0.15\ncasing_x = 2e-4\ntag = \"casing\"",
        1,
    );
    assert_ne!(
        text,
        examples::BRSB_TOML,
        "the example's [[blade_rub]] table changed"
    );
    let model = Model::from_toml_str(&text, "brsb+rub.toml").unwrap();
    let l = model.lumped.as_ref().unwrap();
    let Ok(sys) = BladedSystem::from_lumped(l) else {
        panic!("bladed system")
    };
    let els = build_model_blade_rubs(&model, &sys).unwrap();
    let st = &sys.stages[0];
    assert_eq!(els.len(), st.blades.len());
    for (b, el) in els.iter().enumerate() {
        let n = st.blades[b].n();
        assert_eq!(
            el.dofs(),
            &[st.x, st.y, st.phi, sys.blade_offset(0, b) + n - 2]
        );
    }
}

#[test]
fn bad_tables_are_reported_with_file_table_and_field() {
    let cases = [
        ("[[sfd]]\nnode = 1\nR = 0.05\nL = 0.02\nc = 2e-4\nmu = 0.01\nfilm = \"half\"\n", "sfd 0", "film"),
        ("[[sfd]]\nnode = 1\nR = 0.05\nL = 0.02\nc = -2e-4\nmu = 0.01\n", "sfd 0", "clearance"),
        ("[[sfd]]\nnode = 1\nR = 0.05\nL = 0.02\nc = 2e-4\nmu = 0.01\neps_max = 1.0\n", "sfd 0", "eps_max"),
        ("[[rub]]\nnode = 1\nclearance = 1e-4\nstiffness = 0.0\n", "rub 0", "stiffness"),
        ("[[rub]]\nnode = 1\nclearance = 1e-4\nstiffness = 1e7\nfriction_model = \"x\"\n", "rub 0", "friction_model"),
        ("[[ball_bearing]]\nnode = 1\nn_balls = 0\nk_hertz = 1e10\nr_inner = 0.02\nr_outer = 0.03\n", "ball_bearing 0", "n_balls"),
        ("[[blade_rub]]\nstiffness = 1e6\n", "blade_rub 0", "clearance"),
        ("[[rub]]\nnode = 9\nclearance = 1e-4\nstiffness = 1e7\n", "rub 0", "node"),
    ];
    for (table, loc, field) in cases {
        let text = format!("{ROTOR}{table}");
        let err = Model::from_toml_str(&text, "bad.toml").and_then(|m| {
            let sys = RotorSystem::assemble(&m)?;
            build_nonlinear(&m, &sys).map(|_| ())
        });
        let msg = err.expect_err(table).to_string();
        assert!(
            msg.contains("bad.toml") && msg.contains(loc) && msg.contains(field),
            "{msg}"
        );
    }
    let unknown =
        format!("{ROTOR}[[sfd]]\nnode = 1\nR = 0.05\nL = 0.02\nc = 2e-4\nmu = 0.01\nradiuss = 1\n");
    let msg = Model::from_toml_str(&unknown, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("radiuss"), "{msg}");
}
