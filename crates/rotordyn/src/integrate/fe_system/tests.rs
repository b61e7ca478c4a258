use super::*;
use crate::analysis::static_load::{static_analysis, StaticOptions};
use crate::integrate::SecondOrderSystem;
use crate::model::examples;

/// A cubic spring to ground on two DOFs with velocity coupling, for Jacobian checks.
#[derive(Debug)]
struct Cubic {
    dofs: Vec<usize>,
}
impl NonlinearElement for Cubic {
    fn label(&self) -> &str {
        "cubic"
    }
    fn dofs(&self) -> &[usize] {
        &self.dofs
    }
    fn evaluate(&self, i: &NlInput, o: &mut NlOutput) {
        let (x, y, vx, vy) = (i.q[0], i.q[1], i.v[0], i.v[1]);
        let k3 = 1e12;
        o.f[0] = -k3 * x * x * x - 30.0 * vx * y;
        o.f[1] = -k3 * y * y * y - 10.0 * vy * x;
        o.dfdq
            .copy_from_slice(&[-3.0 * k3 * x * x, -30.0 * vx, -10.0 * vy, -3.0 * k3 * y * y]);
        o.dfdv.copy_from_slice(&[-30.0 * y, 0.0, 0.0, -10.0 * x]);
    }
}

fn friswell_damped() -> RotorSystem {
    let mut m = examples::friswell_5_9_1(6);
    // Free in torsion (no [[drive]]): run-ups need torsion off.
    m.dofs.torsion = false;
    for b in &mut m.bearings {
        *b = Bearing::isotropic(b.node, 1e6, 200.0, &b.tag);
    }
    RotorSystem::assemble(&m).unwrap()
}

fn pseudo(n: usize, seed: f64, scale: f64) -> Vec<f64> {
    (0..n)
        .map(|i| scale * ((i as f64 + 1.0) * seed).sin())
        .collect()
}

#[test]
fn force_matches_dense_matrices() {
    let sys = friswell_damped();
    let n = sys.n();
    let prof = SpeedProfile::Linear {
        from: 50.0,
        to: 250.0,
        duration: 2.0,
    };
    let opts = FeOptions {
        speed: prof,
        ..Default::default()
    };
    let mut fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
    let (q, v) = (pseudo(n, 0.7, 1e-4), pseudo(n, 1.3, 1e-2));
    let t = 0.6;
    let (w, wd) = (prof.speed(t), prof.accel(t));
    let mut a = vec![0.0; n];
    fe.acceleration(t, &q, &v, &mut a).unwrap();
    let dm = sys.matrices_at(w);
    let kacc = acceleration_stiffness(&sys);
    // M a must equal −(C + ΩG) v − (K + Ω̇ K_acc) q, from the dense matrices.
    let mut worst = 0.0f64;
    let mut scale = 0.0f64;
    for i in 0..n {
        let mut ma = 0.0;
        let mut f = 0.0;
        for j in 0..n {
            ma += dm.m[(i, j)] * a[j];
            f -= (dm.c[(i, j)] + w * dm.g[(i, j)]) * v[j]
                + (dm.k[(i, j)] + wd * kacc[(i, j)]) * q[j];
        }
        worst = worst.max((ma - f).abs());
        scale = scale.max(f.abs());
    }
    // Round-off of sums of entries up to ~1e9 · 1e-4: relative 1e-12.
    assert!(worst < 1e-11 * scale, "{worst} vs {scale}");
}

#[test]
fn acceleration_stiffness_splits_the_gyroscopic_matrix() {
    // G = K_acc − K_accᵀ with K_acc and K_accᵀ on disjoint entries (theory notes).
    let sys = friswell_damped();
    let ka = acceleration_stiffness(&sys);
    let n = sys.n();
    let gmax = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| sys.g[(i, j)].abs())
        .fold(0.0, f64::max);
    let mut nz = 0;
    for i in 0..n {
        for j in 0..n {
            // G is assembled skew-symmetric up to round-off of its separately computed halves.
            let d = (sys.g[(i, j)] - (ka[(i, j)] - ka[(j, i)])).abs();
            assert!(d <= 1e-14 * gmax, "({i}, {j}): {d}");
            assert!(ka[(i, j)] == 0.0 || ka[(j, i)] == 0.0);
            nz += (ka[(i, j)] != 0.0) as usize;
        }
    }
    assert!(nz > 0);
    // Disk 2 at node 4: K_acc(rx, ry) = Ip plus the shaft's share.
    let (rx, ry) = (
        sys.dofs.get(4, Dof::Rx).unwrap(),
        sys.dofs.get(4, Dof::Ry).unwrap(),
    );
    assert!(ka[(rx, ry)] > 0.80508 && ka[(ry, rx)] == 0.0);
}

#[test]
fn unbalance_force_is_the_inertia_of_the_rotating_mass() {
    // Independent check: −U d²/dt² (cos θ, sin θ) by central differences of θ = η(t) + φ.
    let sys = friswell_damped();
    let prof = SpeedProfile::Linear {
        from: 30.0,
        to: 300.0,
        duration: 1.5,
    };
    let u = Unbalance {
        node: 2,
        magnitude_kg_m: 2e-4,
        phase_deg: 40.0,
    };
    let opts = FeOptions {
        speed: prof,
        unbalances: vec![u],
        ..Default::default()
    };
    let fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
    let n = sys.n();
    let (dx, dy) = (
        sys.dofs.get(2, Dof::X).unwrap(),
        sys.dofs.get(2, Dof::Y).unwrap(),
    );
    for t in [0.1, 0.7, 1.3] {
        let mut f = vec![0.0; n];
        fe.add_external(t, &mut f);
        let h = 1e-4;
        let pos = |t: f64| {
            let th = prof.angle(t) + 40f64.to_radians();
            (th.cos(), th.sin())
        };
        let (p0, pp, pm) = (pos(t), pos(t + h), pos(t - h));
        let ax = (pp.0 - 2.0 * p0.0 + pm.0) / (h * h);
        let ay = (pp.1 - 2.0 * p0.1 + pm.1) / (h * h);
        let (fx, fy) = (-2e-4 * ax, -2e-4 * ay);
        // Central difference error ~ h² θ̇⁴/12 relative: ~1e-8 · 300² / 12 … use 1e-4 relative.
        let big = fx.abs().max(fy.abs());
        assert!((f[dx] - fx).abs() < 1e-4 * big, "t={t}: {} vs {fx}", f[dx]);
        assert!((f[dy] - fy).abs() < 1e-4 * big, "t={t}: {} vs {fy}", f[dy]);
    }
}

#[test]
fn newton_matrix_matches_finite_differences() {
    let sys = friswell_damped();
    let n = sys.n();
    let (x, y) = (
        sys.dofs.get(2, Dof::X).unwrap(),
        sys.dofs.get(2, Dof::Y).unwrap(),
    );
    let opts = FeOptions {
        speed: SpeedProfile::Linear {
            from: 50.0,
            to: 150.0,
            duration: 1.0,
        },
        ..Default::default()
    };
    let mut fe = FeTransient::new(&sys, &opts, vec![Box::new(Cubic { dofs: vec![x, y] })]).unwrap();
    let t = 0.3;
    let (q, v, a) = (
        pseudo(n, 0.3, 1e-4),
        pseudo(n, 0.9, 1e-2),
        pseudo(n, 1.7, 1.0),
    );
    let (ca, cv, cq) = (1.0, 2e-4, 3e-8);
    fe.factor_newton(t, &q, &v, &a, ca, cv, cq).unwrap();
    // Directional derivative of r along (cq d, cv d, ca d) must equal S d.
    let d = pseudo(n, 2.3, 1.0);
    let eps = 1e-3;
    let shifted = |s: f64| {
        let qs: Vec<f64> = q.iter().zip(&d).map(|(a, b)| a + s * cq * b).collect();
        let vs: Vec<f64> = v.iter().zip(&d).map(|(a, b)| a + s * cv * b).collect();
        let as_: Vec<f64> = a.iter().zip(&d).map(|(a, b)| a + s * ca * b).collect();
        (qs, vs, as_)
    };
    let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
    let (qp, vp, ap) = shifted(eps);
    fe.residual(t, &qp, &vp, &ap, &mut rp).unwrap();
    let (qm, vm, am) = shifted(-eps);
    fe.residual(t, &qm, &vm, &am, &mut rm).unwrap();
    let fd: Vec<f64> = rp
        .iter()
        .zip(&rm)
        .map(|(p, m)| (p - m) / (2.0 * eps))
        .collect();
    // S d via the factorisation: solve S x = fd, compare x with d.
    let mut x = fd.clone();
    fe.solve_newton(&mut x).unwrap();
    let err = x
        .iter()
        .zip(&d)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // The residual is quadratic at most in the cubic spring over ±eps·cq (tiny): FD exact to
    // round-off amplified by cond(S) ~ 1e6.
    assert!(err < 1e-6, "error {err}");
}

#[test]
fn static_equilibrium_matches_static_analysis() {
    let mut model = examples::friswell_5_9_1(6);
    model.dofs.torsion = false;
    model.dofs.axial = false;
    let sys = RotorSystem::assemble(&model).unwrap();
    let opts = FeOptions {
        gravity: Some([0.0, -9.80665]),
        ..Default::default()
    };
    let mut fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
    let q = fe.static_equilibrium(0.0, &vec![0.0; sys.n()]).unwrap();
    let st = static_analysis(&model, &sys, &StaticOptions::default()).unwrap();
    for nd in &st.nodes {
        let y = q[sys.dofs.get(nd.node, Dof::Y).unwrap()];
        assert!(
            (y - nd.y_m).abs() < 1e-12 * nd.y_m.abs().max(1e-6),
            "{y} vs {}",
            nd.y_m
        );
    }
    // The residual at rest in equilibrium vanishes: zero acceleration.
    let mut a = vec![0.0; sys.n()];
    fe.acceleration(0.0, &q, &vec![0.0; sys.n()], &mut a)
        .unwrap();
    assert!(a.iter().all(|v| v.abs() < 1e-6), "{a:?}");
}

#[test]
fn bad_input_is_an_error() {
    let sys = friswell_damped();
    let opts = FeOptions {
        unbalances: vec![Unbalance {
            node: 99,
            magnitude_kg_m: 1e-3,
            phase_deg: 0.0,
        }],
        ..Default::default()
    };
    assert!(FeTransient::new(&sys, &opts, vec![]).is_err());
    let opts = FeOptions {
        speed: SpeedProfile::Constant(f64::NAN),
        ..Default::default()
    };
    assert!(FeTransient::new(&sys, &opts, vec![]).is_err());
    let big = Box::new(Cubic {
        dofs: vec![0, 10_000],
    });
    assert!(FeTransient::new(&sys, &FeOptions::default(), vec![big]).is_err());
}

/// r = M a + (C + C_b + ΩG) v + (K + K_b + Ω̇ K_acc) q − f_ext − f_nl from the dense matrices.
fn dense_residual(
    sys: &RotorSystem,
    fe: &mut FeTransient,
    prof: SpeedProfile,
    t: f64,
    (q, v, a): (&[f64], &[f64], &[f64]),
) -> Vec<f64> {
    let n = sys.n();
    let (w, wd) = (prof.speed(t), prof.accel(t));
    let dm = sys.matrices_at(w);
    let kacc = acceleration_stiffness(sys);
    let mut f = vec![0.0; n];
    fe.add_external(t, &mut f);
    fe.eval_nonlinear(t, q, v, Some(&mut f));
    (0..n)
        .map(|i| {
            let mut r = -f[i];
            for j in 0..n {
                r += dm.m[(i, j)] * a[j]
                    + (dm.c[(i, j)] + w * dm.g[(i, j)]) * v[j]
                    + (dm.k[(i, j)] + wd * kacc[(i, j)]) * q[j];
            }
            r
        })
        .collect()
}

#[test]
fn fused_residual_equals_the_dense_formula_as_the_speed_changes() {
    // Speed-dependent bearing (two table points) so that C_b, K_b change with Ω as well.
    let mut model = examples::friswell_5_9_1(6);
    model.dofs.torsion = false; // free in torsion: a run-up needs a drive
    {
        use crate::model::Coefficient::{Constant, Table};
        let b = &mut model.bearings[0];
        b.speeds = vec![50.0, 300.0];
        b.k = [
            Table(vec![2e6, 6e6]),
            Table(vec![1e5, 3e5]),
            Table(vec![-2e5, -1e5]),
            Table(vec![3e6, 5e6]),
        ];
        b.c = [
            Table(vec![400.0, 800.0]),
            Constant(10.0),
            Constant(20.0),
            Table(vec![500.0, 600.0]),
        ];
    }
    let sys = RotorSystem::assemble(&model).unwrap();
    let n = sys.n();
    let (x, y) = (
        sys.dofs.get(2, Dof::X).unwrap(),
        sys.dofs.get(2, Dof::Y).unwrap(),
    );
    let prof = SpeedProfile::Linear {
        from: 50.0,
        to: 250.0,
        duration: 2.0,
    };
    let opts = FeOptions {
        speed: prof,
        unbalances: vec![Unbalance {
            node: 4,
            magnitude_kg_m: 1e-3,
            phase_deg: 30.0,
        }],
        gravity: Some([0.0, -9.81]),
        ..Default::default()
    };
    let cubic = Box::new(Cubic { dofs: vec![x, y] });
    let mut fe = FeTransient::new(&sys, &opts, vec![cubic]).unwrap();
    let mut r = vec![0.0; n];
    // Several times, revisiting an earlier one: the combined D, K must follow Ω(t), Ω̇(t).
    for (k, t) in [0.3, 1.1, 0.3, 1.7].into_iter().enumerate() {
        let s = k as f64;
        let (q, v, a) = (
            pseudo(n, 0.7 + s, 1e-4),
            pseudo(n, 1.3 + s, 1e-2),
            pseudo(n, 2.1 + s, 10.0),
        );
        fe.residual(t, &q, &v, &a, &mut r).unwrap();
        let rd = dense_residual(&sys, &mut fe, prof, t, (&q, &v, &a));
        let scale = rd.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = r
            .iter()
            .zip(&rd)
            .fold(0.0f64, |m, (p, d)| m.max((p - d).abs()));
        // Sums of ~20 products of entries up to ~1e9·1e-4 in another order: round-off 1e-13
        // relative to the largest term.
        assert!(worst < 1e-12 * scale, "t = {t}: {worst} vs {scale}");
    }
}

#[test]
fn low_rank_update_makes_the_newton_solve_exact_in_the_nonlinear_elements() {
    let sys = friswell_damped();
    let n = sys.n();
    let (x, y) = (
        sys.dofs.get(2, Dof::X).unwrap(),
        sys.dofs.get(2, Dof::Y).unwrap(),
    );
    let opts = FeOptions {
        speed: SpeedProfile::Constant(150.0),
        ..Default::default()
    };
    let cubic = || Box::new(Cubic { dofs: vec![x, y] });
    let mut fe = FeTransient::new(&sys, &opts, vec![cubic()]).unwrap();
    let mut fresh = FeTransient::new(&sys, &opts, vec![cubic()]).unwrap();
    let t = 0.2;
    // h = 1e-3: cq·3k₃x² = 2.5e-7 · 3e6 ≈ 0.75, comparable with the mass entries.
    let (ca, cv, cq) = (1.0, 5e-4, 2.5e-7);
    let (q0, v0, a0) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    // Factored where the cubic spring has no stiffness; evaluated where it is stiff
    // (3 k₃ x² = 3e12 · (1e-3)² = 3e6 N/m, comparable with the shaft).
    fe.factor_newton(t, &q0, &v0, &a0, ca, cv, cq).unwrap();
    let (mut q1, v1, a1) = (
        pseudo(n, 0.9, 1e-4),
        pseudo(n, 1.4, 1e-1),
        pseudo(n, 0.4, 1.0),
    );
    q1[x] = 1e-3;
    q1[y] = -8e-4;
    let mut r = vec![0.0; n];
    fe.residual(t, &q1, &v1, &a1, &mut r).unwrap();
    let mut xu = r.clone();
    fe.solve_newton(&mut xu).unwrap();
    fresh.factor_newton(t, &q1, &v1, &a1, ca, cv, cq).unwrap();
    let mut xf = r.clone();
    fresh.solve_newton(&mut xf).unwrap();
    let big = xf.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = |a: &[f64]| {
        a.iter()
            .zip(&xf)
            .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()))
    };
    // Woodbury identity vs refactorisation: round-off amplified by cond(S) ≈ 1e6.
    assert!(diff(&xu) < 1e-8 * big, "{} vs {big}", diff(&xu));
    // Without the update the solve is the stale one and differs at first order on the
    // spring's DOFs.
    fe.set_tangent_update(false);
    fe.factor_newton(t, &q0, &v0, &a0, ca, cv, cq).unwrap();
    fe.residual(t, &q1, &v1, &a1, &mut r).unwrap();
    let mut xs = r.clone();
    fe.solve_newton(&mut xs).unwrap();
    let d = (xs[x] - xf[x]).abs().max((xs[y] - xf[y]).abs());
    // (The spring adds ≈ 0.75 to a diagonal of ≈ 36 kg, disk included: a 2 % change.)
    assert!(d > 1e-3 * xf[x].abs().max(xf[y].abs()), "{d} vs {}", xf[x]);
}

#[test]
fn newton_matrix_of_a_rotor_is_factored_without_interchanges_accurately() {
    // ROSS's rotor_example_with_damping (204 DOF), Newmark coefficients for h = 1e-4 s and
    // 1e-3 s: the unpivoted factors pass the backward-error check and solve as the pivoted
    // LU does.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/ross");
    let model =
        crate::model::Model::from_file(root.join("rotor_example_with_damping.toml")).unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let n = sys.n();
    let opts = FeOptions {
        speed: SpeedProfile::Constant(125.0),
        ..Default::default()
    };
    let mut fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
    let z = vec![0.0; n];
    for h in [1e-4, 1e-3] {
        fe.factor_newton(0.0, &z, &z, &z, 1.0, 0.5 * h, 0.25 * h * h)
            .unwrap();
        assert!(fe.s_lu.is_plain(), "h = {h}");
        let b = pseudo(n, 0.77, 1.0);
        let mut x = b.clone();
        fe.solve_newton(&mut x).unwrap();
        let mut xp = b.clone();
        fe.s.lu().unwrap().solve_in_place(&mut xp);
        let big = xp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let d = x
            .iter()
            .zip(&xp)
            .fold(0.0f64, |m, (a, c)| m.max((a - c).abs()));
        // Both backward stable: they differ by round-off times cond(S) (≲ 1e8 here).
        assert!(d < 1e-8 * big, "h = {h}: {d} vs {big}");
    }
}

#[test]
fn bearing_added_mass_follows_the_speed_on_a_run_up() {
    // Bearing added mass from a speed table (1 kg at 50 rad/s, 21 kg at 250 rad/s, coupled
    // xy terms too): on a run-up, M a must use the mass at Ω(t), as the assembled M(Ω) does,
    // and acceleration() must solve with it.
    use crate::model::Coefficient::Table;
    let mut model = examples::friswell_5_9_1(6);
    model.dofs.torsion = false; // free in torsion: a run-up needs a drive
    let node = model.bearings[1].node;
    let mut b = Bearing::isotropic(node, 1e6, 200.0, "fluid");
    b.speeds = vec![50.0, 250.0];
    b.m = [
        Table(vec![1.0, 21.0]),
        Table(vec![0.0, 2.0]),
        Table(vec![0.0, -1.0]),
        Table(vec![1.5, 16.0]),
    ];
    model.bearings[1] = b;
    let sys = RotorSystem::assemble(&model).unwrap();
    let n = sys.n();
    let prof = SpeedProfile::Linear {
        from: 50.0,
        to: 250.0,
        duration: 1.0,
    };
    let opts = FeOptions {
        speed: prof,
        ..Default::default()
    };
    let mut fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
    let z = vec![0.0; n];
    let mut r = vec![0.0; n];
    for t in [0.8, 0.1, 0.5] {
        let a = pseudo(n, 0.37 + t, 3.0);
        fe.residual(t, &z, &z, &a, &mut r).unwrap();
        let dm = sys.matrices_at(prof.speed(t)).m;
        let (mut worst, mut scale) = (0.0f64, 0.0f64);
        for i in 0..n {
            let ma: f64 = (0..n).map(|j| dm[(i, j)] * a[j]).sum();
            worst = worst.max((r[i] - ma).abs());
            scale = scale.max(ma.abs());
        }
        // Same products in another order: round-off.
        assert!(worst < 1e-12 * scale, "t = {t}: {worst} vs {scale}");
        // acceleration() solves the residual with the same mass.
        let (q, v) = (pseudo(n, 0.9, 1e-5), pseudo(n, 1.9, 1e-3));
        let mut acc = vec![0.0; n];
        fe.acceleration(t, &q, &v, &mut acc).unwrap();
        fe.residual(t, &q, &v, &acc, &mut r).unwrap();
        let mut f = vec![0.0; n];
        fe.residual(t, &q, &v, &z, &mut f).unwrap();
        let fs = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let rs = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        // Banded solve with cond(M) ~ 1e5: 1e-10 relative.
        assert!(rs < 1e-10 * fs, "t = {t}: {rs} vs {fs}");
    }
}
