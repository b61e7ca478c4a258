use super::*;
use crate::analysis::static_load::{static_analysis, StaticOptions};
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
