use super::*;
use crate::assembly::bladed::BladedSystem;
use crate::model::examples;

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
