use super::*;
use crate::assembly::bladed::BladedSystem;
use crate::elements::nonlinear::{NlInput, NlOutput};
use crate::model::examples;
use schur::{ArrowLu, Layout};

/// The example system without damping, gravity and eccentricity (conservative).
fn conservative() -> BladedSystem {
    let mut l = examples::brsb().lumped.unwrap();
    l.c1 = 0.0;
    l.c2 = 0.0;
    l.c3 = 0.0;
    l.c_t = 0.0;
    l.gravity = 0.0;
    l.e = 0.0;
    let b = l.blades.as_mut().unwrap();
    b.beta = 0.0;
    b.geometry.elements = 3;
    BladedSystem::from_lumped(&l).unwrap()
}

fn max_abs(a: &Mat<f64>) -> f64 {
    let mut m = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].abs());
        }
    }
    m
}

#[test]
fn rotor_fixed_equations_are_time_invariant_and_gyroscopic() {
    // In rotor-fixed coordinates the isotropic system must be time-invariant, with M_w and
    // K_w symmetric and C_w skew (no damping): the conditions for the Jacobi integral. Any
    // sign error in a coupling term of the periodic matrices breaks one of them. 1e-12 of
    // the largest entry is round-off level for sums of a few terms.
    let sys = conservative();
    let w = 1200.0;
    let (m0, c0, k0) = rotor_fixed_matrices(&sys, &LUMPED_PAIRS, w, 0.0);
    let n = sys.n();
    for &eta in &[0.3, 1.7, 4.0] {
        let (m, c, k) = rotor_fixed_matrices(&sys, &LUMPED_PAIRS, w, eta);
        for (a, b) in [(&m, &m0), (&c, &c0), (&k, &k0)] {
            let d = Mat::from_fn(n, n, |i, j| a[(i, j)] - b[(i, j)]);
            assert!(
                max_abs(&d) <= 1e-12 * max_abs(b),
                "depends on the angle: {}",
                max_abs(&d)
            );
        }
    }
    let ms = Mat::from_fn(n, n, |i, j| m0[(i, j)] - m0[(j, i)]);
    let ks = Mat::from_fn(n, n, |i, j| k0[(i, j)] - k0[(j, i)]);
    let cs = Mat::from_fn(n, n, |i, j| c0[(i, j)] + c0[(j, i)]);
    assert!(max_abs(&ms) <= 1e-12 * max_abs(&m0));
    assert!(
        max_abs(&ks) <= 1e-12 * max_abs(&k0),
        "K_w not symmetric: {}",
        max_abs(&ks)
    );
    assert!(
        max_abs(&cs) <= 1e-12 * max_abs(&c0),
        "C_w not skew: {}",
        max_abs(&cs)
    );
    // The Coriolis coupling is really there (the test is not vacuous).
    assert!(max_abs(&c0) > 1.0);
}

#[test]
fn acceleration_solves_the_equations_and_newton_matrix_matches_differences() {
    let mut sys = conservative();
    sys.c[(0, 0)] = 300.0;
    sys.gravity = 9.81;
    let n = sys.n();
    let sp = SpeedProfile::Linear {
        from: 100.0,
        to: 900.0,
        duration: 1.0,
    };
    let mut tr = BladedTransient::new(sys.clone(), sp, vec![]).unwrap();
    let q: Vec<f64> = (0..n).map(|i| 1e-5 * ((i as f64) * 0.7).sin()).collect();
    let v: Vec<f64> = (0..n).map(|i| 1e-3 * ((i as f64) * 1.3).cos()).collect();
    let t = 0.37;
    let mut a = vec![0.0; n];
    tr.acceleration(t, &q, &v, &mut a).unwrap();
    let mut r = vec![0.0; n];
    tr.residual(t, &q, &v, &a, &mut r).unwrap();
    // Residual at the computed acceleration: zero to the LU's round-off relative to the
    // forces (M a ~ K q ~ 1e2 N here).
    let f = sys.forcing(sp.angle(t), sp.speed(t), sp.accel(t));
    let scale = f.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    assert!(r.iter().all(|x| x.abs() < 1e-9 * scale), "{r:?}");
    // S e_j against differences of the residual: r is linear in (q, v, a), so a unit step
    // h = 1 has no truncation error and the least round-off.
    let (ca, cv, cq) = (1.0, 2e-3, 3e-7);
    tr.factor_newton(t, &q, &v, &a, ca, cv, cq).unwrap();
    for j in [0, 3, 4, 9, n - 1] {
        let h = 1.0;
        let d = |s: f64, tr: &mut BladedTransient| {
            let mut qq = q.clone();
            let mut vv = v.clone();
            let mut aa = a.clone();
            qq[j] += s * cq * h;
            vv[j] += s * cv * h;
            aa[j] += s * ca * h;
            let mut r = vec![0.0; n];
            tr.residual(t, &qq, &vv, &aa, &mut r).unwrap();
            r
        };
        let (rp, rm) = (d(1.0, &mut tr), d(-1.0, &mut tr));
        let mut col: Vec<f64> = (0..n).map(|i| (rp[i] - rm[i]) / (2.0 * h)).collect();
        // Solving S x = S e_j must give e_j.
        tr.factor_newton(t, &q, &v, &a, ca, cv, cq).unwrap();
        tr.solve_newton(&mut col).unwrap();
        for (i, x) in col.iter().enumerate() {
            let want = if i == j { 1.0 } else { 0.0 };
            // Round-off of the residual (~1e-16 of the forces) amplified by cond(S) ~ 1e6.
            assert!((x - want).abs() < 1e-8, "column {j}, row {i}: {x}");
        }
    }
}

#[test]
fn bad_nonlinear_dof_is_an_error() {
    #[derive(Debug)]
    struct Spring(Vec<usize>);
    impl NonlinearElement for Spring {
        fn label(&self) -> &str {
            "spring"
        }
        fn dofs(&self) -> &[usize] {
            &self.0
        }
        fn evaluate(&self, i: &NlInput, o: &mut NlOutput) {
            o.f[0] = -1e6 * i.q[0];
            o.dfdq[0] = -1e6;
            o.dfdv[0] = 0.0;
        }
    }
    let sys = conservative();
    let n = sys.n();
    let e = BladedTransient::new(
        sys.clone(),
        SpeedProfile::Constant(0.0),
        vec![Box::new(Spring(vec![n]))],
    )
    .unwrap_err();
    assert!(e.to_string().contains("coordinate"), "{e}");
    // A nonlinear spring on x1 acts like a linear one: acceleration changes by −k q / m1.
    let mut with = BladedTransient::new(
        sys.clone(),
        SpeedProfile::Constant(0.0),
        vec![Box::new(Spring(vec![0]))],
    )
    .unwrap();
    let mut without = BladedTransient::new(sys, SpeedProfile::Constant(0.0), vec![]).unwrap();
    let mut q = vec![0.0; n];
    q[0] = 1e-4;
    let v = vec![0.0; n];
    let (mut a1, mut a0) = (vec![0.0; n], vec![0.0; n]);
    with.acceleration(0.0, &q, &v, &mut a1).unwrap();
    without.acceleration(0.0, &q, &v, &mut a0).unwrap();
    let m1 = 3.0;
    assert!((a1[0] - a0[0] + 1e6 * 1e-4 / m1).abs() < 1e-9 * 1e6 * 1e-4 / m1);
}

/// A deterministic pseudo-random sequence in [−1, 1).
fn noise(seed: u64, n: usize) -> Vec<f64> {
    let mut x = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

/// An SFD on the first stage's hub and a tip rub on its first blade (couples rotor x, y, φ
/// with one blade coordinate: the Newton matrix keeps the arrow pattern).
fn hub_elements(sys: &BladedSystem) -> Vec<Box<dyn NonlinearElement>> {
    use crate::elements::blade_rub::{BladeRub, BladeRubParams, BladeTip};
    use crate::elements::contact::{Penalty, DEFAULT_DAMPING_DEPTH};
    use crate::elements::rub::{Friction, DEFAULT_V_EPS};
    use crate::elements::sfd::{Sfd, SfdParams};
    let st = &sys.stages[0];
    let bl = &st.blades[0];
    let tip = BladeTip {
        dofs: [st.x, st.y, st.phi, sys.blade_offset(0, 0) + bl.n() - 2],
        hub_angle: st.angles[0],
        tip_radius: 0.3,
        in_plane: true,
    };
    let rub = BladeRubParams {
        clearance: 1e-6,
        contact: Penalty {
            stiffness: 2e6,
            damping: 10.0,
            depth: DEFAULT_DAMPING_DEPTH,
        },
        friction: 0.1,
        model: Friction::Smooth,
        v_eps: DEFAULT_V_EPS,
        offset: [0.0, -1e-6],
        ovality: 0.0,
        ovality_angle: 0.0,
    };
    vec![
        Box::new(Sfd::new(
            "sfd",
            [st.x, st.y],
            None,
            SfdParams::new(0.05, 0.02, 2e-4, 0.01, 1e8),
        )),
        Box::new(BladeRub::new("rub", tip, rub)),
    ]
}

/// The lumped example (damped, gravity, eccentric) and an FE rotor with a blade row and a
/// drive (a run-up needs its twist restrained).
fn arrow_systems() -> Vec<(&'static str, BladedSystem)> {
    use crate::assembly::RotorSystem;
    use crate::model::Model;
    let lumped = BladedSystem::from_lumped(&examples::brsb().lumped.unwrap()).unwrap();
    let text = examples::FRISWELL_TOML.to_string()
        + "\n[[blades]]\nnode = 4\ncount = 5\nlength = 0.1\nroot_radius = 0.175\n\
           width_root = 0.01\nthickness_root = 0.03\nE = 211e9\nG = 81.2e9\nrho = 7810.0\n\
           elements = 3\n\n[[drive]]\nnode = 0\nstiffness = 1e5\n";
    let model = Model::from_toml_str(&text, "bladed.toml").unwrap();
    let rs = RotorSystem::assemble(&model).unwrap();
    let fe = BladedSystem::from_model(&model, &rs, 300.0).unwrap();
    vec![("lumped", lumped), ("fe", fe)]
}

fn max_diff(a: &[f64], b: &[f64]) -> (f64, f64) {
    let d = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    (d, b.iter().fold(0.0f64, |m, x| m.max(x.abs())))
}

#[test]
fn schur_solves_equal_dense_lu_solves() {
    use faer::linalg::solvers::Solve;
    // Run-up (Ω̇ ≠ 0), so every term of M(t), C(t), K(t) is present; several angles and
    // random states large enough that the SFD and the rub are active.
    let sp = SpeedProfile::Linear {
        from: 200.0,
        to: 1200.0,
        duration: 0.5,
    };
    for (name, sys) in arrow_systems() {
        let n = sys.n();
        let nl = || hub_elements(&sys);
        let mut fast = BladedTransient::new(sys.clone(), sp, nl()).unwrap();
        assert_eq!(
            fast.uses_schur(),
            (true, true),
            "{name}: pattern not detected"
        );
        let mut dense = BladedTransient::new(sys.clone(), sp, nl()).unwrap();
        dense.force_dense();
        for (k, &t) in [0.0, 0.013, 0.1, 0.2371, 0.4].iter().enumerate() {
            let q: Vec<f64> = noise(3 * k as u64, n).iter().map(|x| 5e-5 * x).collect();
            let v: Vec<f64> = noise(3 * k as u64 + 1, n)
                .iter()
                .map(|x| 1e-2 * x)
                .collect();
            let an = noise(3 * k as u64 + 2, n);
            // Reference: dense LU of M(t) a = F, with F = −r(a = 0) from full products.
            let mut r0 = vec![0.0; n];
            dense.residual(t, &q, &v, &vec![0.0; n], &mut r0).unwrap();
            let pm = sys.periodic_matrices(sp.angle(t), sp.speed(t), sp.accel(t));
            let rhs = Mat::from_fn(n, 1, |i, _| -r0[i]);
            let x = pm.m.partial_piv_lu().solve(&rhs);
            let want: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
            let mut a = vec![0.0; n];
            fast.acceleration(t, &q, &v, &mut a).unwrap();
            let (d, s) = max_diff(&a, &want);
            // Two LU orderings of a matrix with cond ~1e3–1e5: differences at a few
            // hundred ulps of the largest acceleration.
            assert!(d <= 1e-12 * s, "{name} t {t}: acceleration {d:e} of {s:e}");
            // Residuals from the block products equal the full products (same sums, the
            // skipped terms are exact zeros).
            let (mut r1, mut r2) = (vec![0.0; n], vec![0.0; n]);
            fast.residual(t, &q, &v, &an, &mut r1).unwrap();
            dense.residual(t, &q, &v, &an, &mut r2).unwrap();
            let (d, s) = max_diff(&r1, &r2);
            assert!(d <= 1e-14 * s, "{name} t {t}: residual {d:e} of {s:e}");
            // Newton solve of an SDIRK-like iteration matrix (h = 1e-5, γ = 1/4).
            let hg = 0.25e-5;
            let (mut b1, mut b2) = (an.clone(), an.clone());
            fast.factor_newton(t, &q, &v, &a, 1.0, hg, hg * hg).unwrap();
            fast.solve_newton(&mut b1).unwrap();
            dense
                .factor_newton(t, &q, &v, &a, 1.0, hg, hg * hg)
                .unwrap();
            dense.solve_newton(&mut b2).unwrap();
            let (d, s) = max_diff(&b1, &b2);
            assert!(d <= 1e-12 * s, "{name} t {t}: Newton solve {d:e} of {s:e}");
            // And the Newton matrix itself: S x = b checked by residual differences
            // (r is affine in a, so a unit step in a along x gives S x exactly when cv = cq = 0).
            let mut b3 = an.clone();
            fast.factor_newton(t, &q, &v, &a, 1.0, 0.0, 0.0).unwrap();
            fast.solve_newton(&mut b3).unwrap();
            let ab: Vec<f64> = a.iter().zip(&b3).map(|(x, y)| x + y).collect();
            let mut r3 = vec![0.0; n];
            fast.residual(t, &q, &v, &ab, &mut r3).unwrap();
            fast.residual(t, &q, &v, &a, &mut r1).unwrap();
            let sx: Vec<f64> = r3.iter().zip(&r1).map(|(x, y)| x - y).collect();
            let (d, s) = max_diff(&sx, &an);
            // Difference of two residuals ~|F| apart: round-off of the forces.
            let scale = r0.iter().fold(s, |m, x| m.max(x.abs()));
            assert!(d <= 1e-12 * scale, "{name} t {t}: S x ≠ b: {d:e}");
        }
    }
}

#[test]
fn elements_across_blades_fall_back_to_dense_newton() {
    #[derive(Debug)]
    struct Link(Vec<usize>);
    impl NonlinearElement for Link {
        fn label(&self) -> &str {
            "link"
        }
        fn dofs(&self) -> &[usize] {
            &self.0
        }
        fn evaluate(&self, i: &NlInput, o: &mut NlOutput) {
            let d = i.q[0] - i.q[1];
            o.f[0] = -1e3 * d;
            o.f[1] = 1e3 * d;
            o.dfdq.copy_from_slice(&[-1e3, 1e3, 1e3, -1e3]);
            o.dfdv.fill(0.0);
        }
    }
    let sys = conservative();
    let (b0, b1) = (sys.blade_offset(0, 0), sys.blade_offset(0, 1));
    let tr = BladedTransient::new(
        sys.clone(),
        SpeedProfile::Constant(100.0),
        vec![Box::new(Link(vec![b0, b1]))],
    )
    .unwrap();
    assert_eq!(tr.uses_schur(), (true, false));
    let tr = BladedTransient::new(
        sys,
        SpeedProfile::Constant(100.0),
        vec![Box::new(Link(vec![0, b1]))],
    )
    .unwrap();
    assert_eq!(tr.uses_schur(), (true, true));
}

#[test]
fn constant_speed_fourier_entries_equal_direct_assembly() {
    // At constant speed the angle-dependent entries come from five-sample Fourier fits:
    // residuals and accelerations must equal those of direct assembly at any angle (the
    // fit is exact for the sin/cos dependence). Round-off: the hub forces are sums of
    // blade centrifugal loads ~1e5 N that cancel to ~1e2 N, so either way of computing
    // them carries ~1e-11 N, 1e-13 of the largest residual (~1e2): bound 1e-11.
    for (name, sys) in arrow_systems() {
        let n = sys.n();
        let sp = SpeedProfile::Constant(900.0);
        let mut fast = BladedTransient::new(sys.clone(), sp, hub_elements(&sys)).unwrap();
        let varying = fast
            .angle_dependent_entries()
            .expect("fit at constant speed");
        assert!(
            fast.structured_residual(),
            "{name}: structured residual not used"
        );
        // Not vacuous: the blade coupling terms do vary (several per blade coordinate).
        assert!(varying > n, "{name}: only {varying} varying entries");
        let mut direct = BladedTransient::new(sys.clone(), sp, hub_elements(&sys)).unwrap();
        direct.force_dense();
        for (k, &t) in [0.0, 1e-4, 0.0031, 0.0217, 3.3].iter().enumerate() {
            let q: Vec<f64> = noise(7 * k as u64, n).iter().map(|x| 5e-5 * x).collect();
            let v: Vec<f64> = noise(7 * k as u64 + 1, n)
                .iter()
                .map(|x| 1e-2 * x)
                .collect();
            let an = noise(7 * k as u64 + 2, n);
            let (mut r1, mut r2) = (vec![0.0; n], vec![0.0; n]);
            fast.residual(t, &q, &v, &an, &mut r1).unwrap();
            direct.residual(t, &q, &v, &an, &mut r2).unwrap();
            let (d, s) = max_diff(&r1, &r2);
            assert!(d <= 1e-11 * s, "{name} t {t}: residual {d:e} of {s:e}");
            let (mut a1, mut a2) = (vec![0.0; n], vec![0.0; n]);
            fast.acceleration(t, &q, &v, &mut a1).unwrap();
            direct.acceleration(t, &q, &v, &mut a2).unwrap();
            let (d, s) = max_diff(&a1, &a2);
            assert!(d <= 1e-12 * s, "{name} t {t}: acceleration {d:e} of {s:e}");
        }
    }
    // A run-up has Ω̇ and Ω² terms: assembled directly.
    let sys = conservative();
    let sp = SpeedProfile::Linear {
        from: 0.0,
        to: 100.0,
        duration: 1.0,
    };
    let tr = BladedTransient::new(sys, sp, vec![]).unwrap();
    assert!(tr.angle_dependent_entries().is_none());
    assert!(!tr.structured_residual());
}

#[test]
fn reused_and_shared_blade_inverses_equal_fresh_factorisations() {
    // The Schur solver keeps a blade block's inverse while the block is unchanged and
    // copies it to blades with an equal block; both must give bitwise the solution of a
    // fresh factorisation (the same operations on the same numbers).
    let sys = BladedSystem::from_lumped(&examples::brsb().lumped.unwrap()).unwrap();
    let n = sys.n();
    let layout = Layout::of(&sys);
    assert!(layout.blocks.len() > 1);
    let hg = 1e-5;
    let mut reused = ArrowLu::new(&layout);
    for (k, eta) in [0.3, 0.3, 2.1].into_iter().enumerate() {
        let pm = sys.periodic_matrices(eta, 700.0, 0.0);
        let mut a = Mat::from_fn(n, n, |i, j| {
            pm.m[(i, j)] + hg * pm.c[(i, j)] + hg * hg * pm.k[(i, j)]
        });
        // The second factorisation changes one blade entry (as a rub tangent does).
        if k == 1 {
            let o = layout.blocks[1].0;
            a[(o + 3, o + 3)] += 0.1;
        }
        reused.factor(&a, true).unwrap();
        let mut fresh = ArrowLu::new(&layout);
        fresh.factor(&a, true).unwrap();
        let (mut x1, mut x2) = (noise(k as u64, n), noise(k as u64, n));
        reused.solve(&mut x1);
        fresh.solve(&mut x2);
        assert_eq!(x1, x2, "factorisation {k}");
    }
}
