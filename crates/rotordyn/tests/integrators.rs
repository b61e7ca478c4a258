//! Time integrators (DOPRI5, HHT-α) on closed-form oscillators and on finite-element rotors:
//! convergence orders, agreement on a rub problem, the linear unbalance response, energy
//! balance and blow-up reporting.

use faer::c64;
use rotordyn::analysis::unbalance::{unbalance_vectors, Unbalance};
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::elements::contact::Penalty;
use rotordyn::elements::nonlinear::NonlinearElement;
use rotordyn::elements::rub::{Friction, Rub, RubParams, DEFAULT_V_EPS};
use rotordyn::integrate::{
    dopri5, hht, DopriOptions, FeOptions, FeTransient, HhtOptions, OutputSpec, SecondOrderSystem,
    SpeedProfile,
};
use rotordyn::integrate::{NewtonControl, StepControl};
use rotordyn::model::{examples, Bearing, Disk, DofSelection, Model};
use rotordyn::{Error, Result};

/// ẍ + 2σ ẋ + ω² x = 0, x(0) = 1, ẋ(0) = 0.
struct Damped {
    w: f64,
    sigma: f64,
    s: f64,
}

impl Damped {
    fn exact(&self, t: f64) -> f64 {
        let wd = (self.w * self.w - self.sigma * self.sigma).sqrt();
        (-self.sigma * t).exp() * ((wd * t).cos() + self.sigma / wd * (wd * t).sin())
    }
}

impl SecondOrderSystem for Damped {
    fn dim(&self) -> usize {
        1
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<()> {
        a[0] = -2.0 * self.sigma * v[0] - self.w * self.w * q[0];
        Ok(())
    }
    fn residual(&mut self, _t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()> {
        r[0] = a[0] + 2.0 * self.sigma * v[0] + self.w * self.w * q[0];
        Ok(())
    }
    fn factor_newton(
        &mut self,
        _t: f64,
        _q: &[f64],
        _v: &[f64],
        _a: &[f64],
        ca: f64,
        cv: f64,
        cq: f64,
    ) -> Result<()> {
        self.s = ca + 2.0 * self.sigma * cv + self.w * self.w * cq;
        Ok(())
    }
    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()> {
        b[0] /= self.s;
        Ok(())
    }
    fn dof_name(&self, _i: usize) -> String {
        "x".into()
    }
}

fn osc() -> Damped {
    Damped {
        w: 3.0,
        sigma: 0.2,
        s: 0.0,
    }
}

/// Error at t = 4 with `steps` fixed steps.
fn fixed_error(steps: usize, implicit: Option<f64>) -> f64 {
    let t1 = 4.0;
    let h = t1 / steps as f64;
    let out = OutputSpec {
        times: vec![t1],
        dofs: None,
    };
    let mut s = osc();
    let r = match implicit {
        None => dopri5(
            &mut s,
            0.0,
            &[1.0],
            &[0.0],
            &out,
            &DopriOptions {
                step: StepControl {
                    fixed_step: Some(h),
                    ..Default::default()
                },
            },
        ),
        Some(alpha) => hht(
            &mut s,
            0.0,
            &[1.0],
            &[0.0],
            &out,
            &HhtOptions {
                alpha,
                step: StepControl {
                    fixed_step: Some(h),
                    ..Default::default()
                },
                // Newton exact for a linear system; stop at round-off.
                newton: NewtonControl {
                    tol: 1e-9,
                    ..NewtonControl::HHT
                },
                ..Default::default()
            },
        ),
    }
    .unwrap();
    assert_eq!(r.stats.steps, steps);
    (r.q[0] - s.exact(t1)).abs()
}

#[test]
fn dopri5_fixed_step_is_fifth_order() {
    let e: Vec<f64> = [40, 80, 160]
        .iter()
        .map(|&n| fixed_error(n, None))
        .collect();
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        eprintln!("dopri5 errors {e:?}, order {order:.3}");
        // Asymptotic order 5; at h·ω ≤ 0.3 the next term shifts it by a few tenths at most.
        assert!((4.7..5.4).contains(&order), "order {order}");
    }
}

#[test]
fn dopri5_error_follows_the_tolerance() {
    let mut errs = vec![];
    for tol in [1e-5, 1e-7, 1e-9, 1e-11] {
        let mut s = osc();
        let out = OutputSpec::uniform(0.0, 10.0, 500);
        let o = DopriOptions {
            step: StepControl {
                rtol: tol,
                atol: tol,
                atol_v: tol,
                ..Default::default()
            },
        };
        let r = dopri5(&mut s, 0.0, &[1.0], &[0.0], &out, &o).unwrap();
        let err = r
            .times
            .iter()
            .zip(&r.q)
            .map(|(t, q)| (q - s.exact(*t)).abs())
            .fold(0.0, f64::max);
        errs.push(err);
    }
    eprintln!("dopri5 max error vs tol 1e-5..1e-11: {errs:?}");
    // Global error within a small multiple of the tolerance and falling with it by ≥ 30× per
    // 100× (per-step control gives error ∝ tol up to the accumulation over ~100 steps).
    for (k, e) in errs.iter().enumerate() {
        let tol = 1e-5 * 0.01f64.powi(k as i32);
        assert!(*e < 50.0 * tol, "tol {tol}: error {e}");
    }
    for w in errs.windows(2) {
        assert!(w[0] / w[1] > 30.0, "{errs:?}");
    }
}

#[test]
fn hht_fixed_step_is_second_order() {
    for alpha in [0.0, -0.1, -0.3] {
        let e: Vec<f64> = [100, 200, 400]
            .iter()
            .map(|&n| fixed_error(n, Some(alpha)))
            .collect();
        for w in e.windows(2) {
            let order = (w[0] / w[1]).log2();
            eprintln!("hht alpha {alpha}: errors {e:?}, order {order:.3}");
            assert!((1.9..2.15).contains(&order), "alpha {alpha}: order {order}");
        }
    }
}

#[test]
fn trapezoidal_rule_conserves_energy_and_alpha_dissipates() {
    let energy = |alpha: f64| -> (f64, f64) {
        let mut s = Damped {
            w: 5.0,
            sigma: 0.0,
            s: 0.0,
        };
        let h = 0.05; // 25 steps per period: energy conservation does not need accuracy
        let out = OutputSpec::uniform(0.0, 2000.0 * h, 2000);
        let r = hht(
            &mut s,
            0.0,
            &[1.0],
            &[0.0],
            &out,
            &HhtOptions {
                alpha,
                step: StepControl {
                    fixed_step: Some(h),
                    ..Default::default()
                },
                newton: NewtonControl {
                    tol: 1e-9,
                    ..NewtonControl::HHT
                },
                ..Default::default()
            },
        )
        .unwrap();
        let e = |k: usize| 0.5 * (r.v[k] * r.v[k] + 25.0 * r.q[k] * r.q[k]);
        let e0 = e(0);
        let drift = (0..r.len()).map(|k| (e(k) - e0).abs()).fold(0.0, f64::max) / e0;
        (drift, e(r.len() - 1) / e0)
    };
    let (drift, _) = energy(0.0);
    eprintln!("trapezoidal energy drift over 2000 steps: {drift:e}");
    // Exact conservation for linear undamped systems: only round-off (2000 steps · ~1e-16).
    assert!(drift < 1e-12, "drift {drift}");
    let (_, ratio) = energy(-0.1);
    eprintln!("hht alpha −0.1 energy ratio after 2000 steps: {ratio}");
    // Numerical damping at ωh = 0.25: energy decreases noticeably but is not wiped out.
    assert!(ratio < 0.999 && ratio > 0.1, "{ratio}");
}

/// A small FE rotor: a 10 kg disk at mid-span of a 0.6 m, 30 mm steel shaft (2 elements) on
/// stiff damped bearings; lateral DOFs only.
fn small_rotor(bearing_c: f64) -> Model {
    let steel = examples::steel();
    Model {
        name: "small rotor".into(),
        shaft: examples::uniform_shaft(0.6, 0.03, 2, &steel),
        disks: vec![Disk {
            node: 1,
            mass: 10.0,
            id: 0.05,
            ip: 0.1,
            tag: "disk".into(),
        }],
        point_masses: vec![],
        bearings: vec![
            Bearing::isotropic(0, 1e8, bearing_c, "b0"),
            Bearing::isotropic(2, 1e8, bearing_c, "b2"),
        ],
        drives: vec![],
        dofs: DofSelection {
            lateral: true,
            torsion: false,
            axial: false,
        },
        blades: vec![],
        flexible_disks: vec![],
        nonlinear: Default::default(),
        lumped: None,
    }
}

fn rub_at(sys: &RotorSystem, node: usize) -> Box<dyn NonlinearElement> {
    let xy = [
        sys.dofs.get(node, Dof::X).unwrap(),
        sys.dofs.get(node, Dof::Y).unwrap(),
    ];
    Box::new(Rub::new(
        "rub",
        xy,
        None,
        RubParams {
            clearance: 1.5e-4,
            contact: Penalty {
                stiffness: 1e7,
                damping: 0.0,
                depth: 0.0,
            },
            friction: 0.1,
            stator: [0.0, 0.0],
            radius: 0.05,
            model: Friction::Smooth,
            v_eps: DEFAULT_V_EPS,
        },
    ))
}

fn rub_problem() -> (RotorSystem, FeOptions) {
    let model = small_rotor(2e3);
    let sys = RotorSystem::assemble(&model).unwrap();
    let opts = FeOptions {
        speed: SpeedProfile::Constant(560.0),
        unbalances: vec![Unbalance {
            node: 1,
            magnitude_kg_m: 1e-3,
            phase_deg: 0.0,
        }],
        ..Default::default()
    };
    (sys, opts)
}

#[test]
fn explicit_and_implicit_agree_on_rub() {
    let (sys, opts) = rub_problem();
    let n = sys.n();
    let (dx, dy) = (
        sys.dofs.get(1, Dof::X).unwrap(),
        sys.dofs.get(1, Dof::Y).unwrap(),
    );
    let out = OutputSpec::uniform(0.0, 0.08, 800).with_dofs(vec![dx, dy]);
    let z = vec![0.0; n];
    let mut fe = FeTransient::new(&sys, &opts, vec![rub_at(&sys, 1)]).unwrap();
    let t = std::time::Instant::now();
    let rd = dopri5(
        &mut fe,
        0.0,
        &z,
        &z,
        &out,
        &DopriOptions {
            step: StepControl {
                rtol: 1e-9,
                atol: 1e-13,
                atol_v: 1e-10,
                ..Default::default()
            },
        },
    )
    .unwrap();
    let td = t.elapsed();
    let mut fe = FeTransient::new(&sys, &opts, vec![rub_at(&sys, 1)]).unwrap();
    let t = std::time::Instant::now();
    let rh = hht(
        &mut fe,
        0.0,
        &z,
        &z,
        &out,
        &HhtOptions {
            alpha: 0.0,
            step: StepControl {
                rtol: 1e-7,
                atol: 1e-12,
                atol_v: 1e-9,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .unwrap();
    let th = t.elapsed();
    let rmax = (0..rd.len())
        .map(|k| rd.q_row(k)[0].hypot(rd.q_row(k)[1]))
        .fold(0.0, f64::max);
    let diff =
        rd.q.iter()
            .zip(&rh.q)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
    eprintln!(
        "rub: max radius {rmax:.3e} m (clearance 1.5e-4), max |dopri − hht| {diff:.3e} m; dopri {:?} in {td:?}, hht {:?} in {th:?}",
        rd.stats, rh.stats
    );
    // The rotor does hit the ring.
    assert!(rmax > 1.6e-4, "no contact: {rmax}");
    // Each run's global error is at most the sum of its local errors, each bounded by the
    // step control at atol + rtol·|q| (non-expansive, damped problem).
    let bound = rd.stats.steps as f64 * (1e-13 + 1e-9 * rmax)
        + rh.stats.steps as f64 * (1e-12 + 1e-7 * rmax);
    eprintln!("rub: bound on the difference {bound:.3e} m");
    assert!(diff < bound, "difference {diff} vs bound {bound}");
}

/// The Friswell rotor with damped bearings, lateral DOFs only.
fn friswell_damped() -> RotorSystem {
    let mut m = examples::friswell_5_9_1(6);
    m.dofs.torsion = false;
    m.dofs.axial = false;
    for b in &mut m.bearings {
        *b = Bearing::isotropic(b.node, 1e6, 300.0, &b.tag);
    }
    RotorSystem::assemble(&m).unwrap()
}

#[test]
fn steady_state_equals_linear_unbalance_response() {
    let sys = friswell_damped();
    let n = sys.n();
    let w = 150.0;
    let unb = vec![
        Unbalance {
            node: 2,
            magnitude_kg_m: 1e-4,
            phase_deg: 30.0,
        },
        Unbalance {
            node: 4,
            magnitude_kg_m: 5e-5,
            phase_deg: -100.0,
        },
    ];
    let x = unbalance_vectors(&sys, &unb, &[w], &|_| {})
        .unwrap()
        .remove(0);
    // Start on the steady orbit: q = Re X, v = Re(iΩX); the response must stay on it.
    let q0: Vec<f64> = x.iter().map(|z| z.re).collect();
    let v0: Vec<f64> = x.iter().map(|z| (c64::new(0.0, w) * z).re).collect();
    let opts = FeOptions {
        speed: SpeedProfile::Constant(w),
        unbalances: unb.clone(),
        ..Default::default()
    };
    let period = 2.0 * std::f64::consts::PI / w;
    let out = OutputSpec::uniform(0.0, 3.0 * period, 300);
    let amp = x.iter().map(|z| z.norm()).fold(0.0, f64::max);
    for implicit in [false, true] {
        let mut fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
        let (atol, rtol) = if implicit {
            (1e-12, 1e-8)
        } else {
            (1e-13, 1e-9)
        };
        let r = if implicit {
            hht(
                &mut fe,
                0.0,
                &q0,
                &v0,
                &out,
                &HhtOptions {
                    alpha: -0.05,
                    step: StepControl {
                        rtol,
                        atol,
                        atol_v: 1e-10,
                        ..Default::default()
                    },
                    ..Default::default()
                },
            )
        } else {
            dopri5(
                &mut fe,
                0.0,
                &q0,
                &v0,
                &out,
                &DopriOptions {
                    step: StepControl {
                        rtol,
                        atol,
                        atol_v: 1e-10,
                        ..Default::default()
                    },
                },
            )
        }
        .unwrap();
        let mut worst = 0.0f64;
        for k in 0..r.len() {
            let t = r.times[k];
            let e = c64::from_polar(1.0, w * t);
            for i in 0..n {
                worst = worst.max((r.q_row(k)[i] - (x[i] * e).re).abs());
            }
        }
        let bound = r.stats.steps as f64 * (atol + rtol * amp);
        // Amplitude and phase at the disk nodes from the last revolution (Fourier coefficient).
        let last: Vec<usize> = (200..300).collect();
        for node in [2, 4] {
            let i = sys.dofs.get(node, Dof::X).unwrap();
            let mut c = c64::new(0.0, 0.0);
            for &k in &last {
                c += c64::from_polar(r.q_row(k)[i], -w * r.times[k]);
            }
            c *= 2.0 / last.len() as f64;
            let (da, dp) = (
                (c.norm() - x[i].norm()) / x[i].norm(),
                (c / x[i]).arg().to_degrees(),
            );
            eprintln!(
                "{} node {node}: amplitude {:.6e} vs linear {:.6e} (rel {da:.1e}), phase diff {dp:.2e}°",
                r.method,
                c.norm(),
                x[i].norm()
            );
            // Global error ≤ Σ local errors ≤ steps·(atol + rtol·|q|) (damped, non-expansive):
            // relative amplitude and phase (rad) errors below that over the node's amplitude.
            let rel = bound / x[i].norm();
            assert!(
                da.abs() < rel && dp.to_radians().abs() < rel,
                "{da} {dp} vs {rel}"
            );
        }
        eprintln!(
            "{}: max deviation {worst:.3e} m of amplitude {amp:.3e} m, {:?}",
            r.method, r.stats
        );
        assert!(worst < bound, "{}: {worst} vs bound {bound}", r.method);
    }
}

#[test]
fn energy_balance_with_rub_and_unbalance() {
    let (sys, opts) = rub_problem();
    let n = sys.n();
    let z = vec![0.0; n];
    let mut fe = FeTransient::new(&sys, &opts, vec![rub_at(&sys, 1)]).unwrap();
    let m = 40_000;
    let out = OutputSpec::uniform(0.0, 0.04, m);
    let r = dopri5(
        &mut fe,
        0.0,
        &z,
        &z,
        &out,
        &DopriOptions {
            step: StepControl {
                rtol: 1e-10,
                atol: 1e-14,
                atol_v: 1e-11,
                ..Default::default()
            },
        },
    )
    .unwrap();
    let terms: Vec<_> = (0..r.len())
        .map(|k| fe.energy_terms(r.times[k], r.q_row(k), r.v_row(k)))
        .collect();
    let (mut work, mut scale, mut w_nl) = (0.0, 0.0, 0.0);
    for k in 1..r.len() {
        let dt = r.times[k] - r.times[k - 1];
        let p = |e: &rotordyn::integrate::fe_system::EnergyTerms| {
            e.power_external + e.power_nonlinear - e.power_dissipated + e.power_acceleration
        };
        work += 0.5 * dt * (p(&terms[k]) + p(&terms[k - 1]));
        w_nl += 0.5 * dt * (terms[k].power_nonlinear + terms[k - 1].power_nonlinear);
        scale += 0.5
            * dt
            * (terms[k].power_external.abs()
                + terms[k].power_nonlinear.abs()
                + terms[k].power_dissipated.abs());
    }
    let (e0, e1) = (&terms[0], terms.last().unwrap());
    let de = (e1.kinetic + e1.potential) - (e0.kinetic + e0.potential);
    eprintln!(
        "energy: ΔE = {de:.6e} J, work = {work:.6e} J (rub {w_nl:.3e} J), gross {scale:.3e} J, mismatch {:.2e}",
        (de - work).abs() / scale
    );
    // Trapezoid on 40 000 points over ~3.6 revolutions: relative error ~ (Ω Δt)²/12 ≈ 3e-9
    // on smooth parts, larger where contact starts (kinks): well below 1e-5 of the gross work.
    assert!(w_nl < 0.0, "rub must dissipate");
    assert!((de - work).abs() < 1e-5 * scale, "{de} vs {work}");
}

#[test]
fn blow_up_names_time_and_dof() {
    // Negative bearing damping: the first forward mode grows exponentially.
    let mut m = examples::friswell_5_9_1(6);
    m.dofs.torsion = false;
    m.dofs.axial = false;
    for b in &mut m.bearings {
        *b = Bearing::isotropic(b.node, 1e6, -2000.0, &b.tag);
    }
    let sys = RotorSystem::assemble(&m).unwrap();
    let n = sys.n();
    let opts = FeOptions {
        speed: SpeedProfile::Constant(100.0),
        ..Default::default()
    };
    let mut q0 = vec![0.0; n];
    q0[sys.dofs.get(2, Dof::X).unwrap()] = 1e-5;
    let out = OutputSpec::uniform(0.0, 20.0, 100);
    for implicit in [false, true] {
        let mut fe = FeTransient::new(&sys, &opts, vec![]).unwrap();
        let r = if implicit {
            hht(
                &mut fe,
                0.0,
                &q0,
                &vec![0.0; n],
                &out,
                &HhtOptions {
                    step: StepControl {
                        q_limit: 1e-3,
                        rtol: 1e-4,
                        atol: 1e-8,
                        ..Default::default()
                    },
                    ..Default::default()
                },
            )
        } else {
            dopri5(
                &mut fe,
                0.0,
                &q0,
                &vec![0.0; n],
                &out,
                &DopriOptions {
                    step: StepControl {
                        q_limit: 1e-3,
                        rtol: 1e-4,
                        atol: 1e-8,
                        ..Default::default()
                    },
                },
            )
        };
        match r {
            Err(e @ Error::Diverged { .. }) => {
                let msg = e.to_string();
                eprintln!("{msg}");
                let Error::Diverged {
                    time, dof, value, ..
                } = e
                else {
                    unreachable!()
                };
                assert!(time > 0.0 && time < 20.0);
                assert!(dof.starts_with("node "), "{dof}");
                assert!(value.abs() > 1e-3);
                assert!(msg.contains("node ") && msg.contains("t = "), "{msg}");
            }
            other => panic!("expected Diverged, got {other:?}"),
        }
    }
}

/// A rigid rotor of mass m on a squeeze-film damper with a centring spring (the SFD element
/// carries the spring), unbalance U at speed Ω: m q̈ = f_sfd(q, q̇) + U Ω² (cos Ωt, sin Ωt).
struct RigidSfd {
    m: f64,
    u: f64,
    w: f64,
    sfd: rotordyn::elements::sfd::Sfd,
    f: [f64; 2],
    dq: [f64; 4],
    dv: [f64; 4],
    s: [f64; 4],
}

impl RigidSfd {
    fn eval(&mut self, t: f64, q: &[f64], v: &[f64]) {
        use rotordyn::elements::nonlinear::{NlInput, NlOutput};
        self.sfd.evaluate(
            &NlInput {
                t,
                angle: self.w * t,
                speed: self.w,
                q,
                v,
            },
            &mut NlOutput {
                f: &mut self.f,
                dfdq: &mut self.dq,
                dfdv: &mut self.dv,
            },
        );
        let (s, c) = (self.w * t).sin_cos();
        self.f[0] += self.u * self.w * self.w * c;
        self.f[1] += self.u * self.w * self.w * s;
    }
}

impl SecondOrderSystem for RigidSfd {
    fn dim(&self) -> usize {
        2
    }
    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<()> {
        self.eval(t, q, v);
        a[0] = self.f[0] / self.m;
        a[1] = self.f[1] / self.m;
        Ok(())
    }
    fn residual(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()> {
        self.eval(t, q, v);
        r[0] = self.m * a[0] - self.f[0];
        r[1] = self.m * a[1] - self.f[1];
        Ok(())
    }
    fn factor_newton(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        _a: &[f64],
        ca: f64,
        cv: f64,
        cq: f64,
    ) -> Result<()> {
        self.eval(t, q, v);
        for k in 0..4 {
            let diag = if k == 0 || k == 3 { ca * self.m } else { 0.0 };
            self.s[k] = diag - cv * self.dv[k] - cq * self.dq[k];
        }
        Ok(())
    }
    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()> {
        let [a, bb, c, d] = self.s;
        let det = a * d - bb * c;
        let (x, y) = ((d * b[0] - bb * b[1]) / det, (a * b[1] - c * b[0]) / det);
        b[0] = x;
        b[1] = y;
        Ok(())
    }
    fn dof_name(&self, i: usize) -> String {
        ["rotor x", "rotor y"][i].into()
    }
}

#[test]
fn rigid_rotor_on_sfd_has_two_stable_orbits() {
    use rotordyn::elements::sfd::{Sfd, SfdParams};
    // Non-dimensional groups of Zhao, Linnett & McLean (1994) style analyses of a centrally
    // preloaded π-film SFD: ω_n = √(k/m) = 100 rad/s, c = 100 µm,
    // B = μRL³/(m ω_n c³) = 0.05, U = e_u/c = 0.4, Ω/ω_n = 2. The circular-centred-orbit
    // balance [(1 − Ω̄²)ε + 2BΩ̄ε²/(1−ε²)²]² + [πBΩ̄ε/(2(1−ε²)^{3/2})]² = (UΩ̄²)² has three roots
    // there, ε = 0.58193, 0.78598 (unstable) and 0.88646 (Brent's method, scipy): two stable
    // orbits are expected.
    let (m, wn, c): (f64, f64, f64) = (10.0, 100.0, 1e-4);
    let (b, u, wr) = (0.05, 0.4, 2.0);
    let (radius, length): (f64, f64) = (0.05, 0.01);
    let mu = b * m * wn * c.powi(3) / (radius * length.powi(3));
    let mut p = SfdParams::new(radius, length, c, mu, 1e8);
    p.spring_stiffness = m * wn * wn;
    let w = wr * wn;
    let make = || RigidSfd {
        m,
        u: m * u * c,
        w,
        sfd: Sfd::new("sfd", [0, 1], None, p.clone()),
        f: [0.0; 2],
        dq: [0.0; 4],
        dv: [0.0; 4],
        s: [0.0; 4],
    };
    let period = 2.0 * std::f64::consts::PI / w;
    let revs = 80.0;
    // Once-per-revolution samples over the last 10 revolutions, 20 per revolution.
    let times: Vec<f64> = (0..=200)
        .map(|k| (revs - 10.0) * period + k as f64 * period / 20.0)
        .collect();
    let out = OutputSpec { times, dofs: None };
    let o = DopriOptions {
        step: StepControl {
            rtol: 1e-8,
            atol: 1e-12,
            atol_v: 1e-9,
            ..Default::default()
        },
    };
    let orbit = |q0: [f64; 2], v0: [f64; 2]| -> (f64, f64) {
        let r = dopri5(&mut make(), 0.0, &q0, &v0, &out, &o).unwrap();
        let radii: Vec<f64> = (0..r.len())
            .map(|k| r.q_row(k)[0].hypot(r.q_row(k)[1]) / c)
            .collect();
        let lo = radii.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = radii.iter().copied().fold(0.0, f64::max);
        (lo, hi)
    };
    // Initial conditions: on the circle ε0 c at the phase θ0 the circular-orbit balance gives,
    // U Ω² e^{−iθ0} ∝ A + i B_t with A, B_t the radial and tangential terms above.
    let start = |e: f64| -> ([f64; 2], [f64; 2]) {
        let d = (1.0 - e * e).max(1e-9);
        let a = (1.0 - wr * wr) * e + 2.0 * b * wr * e * e / (d * d);
        let bt = std::f64::consts::PI * b * wr * e / (2.0 * d.powf(1.5));
        let th = -bt.atan2(a);
        let r = e * c;
        (
            [r * th.cos(), r * th.sin()],
            [-w * r * th.sin(), w * r * th.cos()],
        )
    };
    let (q_s, v_s) = start(0.58);
    let small = orbit(q_s, v_s);
    let (q_l, v_l) = start(0.89);
    let large = orbit(q_l, v_l);
    // From rest at the centre the start-up transient ends on the large orbit.
    let centre = orbit([0.0, 0.0], [0.0, 0.0]);
    eprintln!("SFD orbits ε range: near the small root {small:?}, near the large root {large:?}, from the centre {centre:?}");
    // Each is a steady circular orbit (radius constant to 1e-4 of c) …
    assert!(
        small.1 - small.0 < 1e-4 && large.1 - large.0 < 1e-4,
        "{small:?} {large:?}"
    );
    // … and they differ: the two stable branches of the jump phenomenon.
    assert!((large.0 - small.1) > 0.1, "{small:?} {large:?}");
    // Steady circular orbits satisfy the same short-bearing π-film balance, so they sit at the
    // roots up to the integration error (rtol 1e-8) and the 5-digit rounding of the roots.
    assert!((small.0 - 0.58193).abs() < 1e-4 && (large.0 - 0.88646).abs() < 1e-4);
    assert!((centre.0 - 0.88646).abs() < 1e-4, "{centre:?}");
}

#[test]
fn reduced_transient_approaches_the_full_model() {
    use rotordyn::integrate::{required_dofs, CraigBampton};
    let sys = friswell_damped();
    let n = sys.n();
    let w = 300.0;
    let opts = FeOptions {
        speed: SpeedProfile::Constant(w),
        unbalances: vec![Unbalance {
            node: 2,
            magnitude_kg_m: 2e-4,
            phase_deg: 0.0,
        }],
        ..Default::default()
    };
    let rub = || -> Vec<Box<dyn NonlinearElement>> {
        let xy = [
            sys.dofs.get(4, Dof::X).unwrap(),
            sys.dofs.get(4, Dof::Y).unwrap(),
        ];
        vec![Box::new(Rub::new(
            "rub",
            xy,
            None,
            RubParams {
                clearance: 2e-6,
                contact: Penalty {
                    stiffness: 1e7,
                    damping: 0.0,
                    depth: 0.0,
                },
                friction: 0.1,
                stator: [0.0, 0.0],
                radius: 0.05,
                model: Friction::Smooth,
                v_eps: DEFAULT_V_EPS,
            },
        ))]
    };
    let probe = [
        sys.dofs.get(4, Dof::X).unwrap(),
        sys.dofs.get(4, Dof::Y).unwrap(),
    ];
    let out = OutputSpec::uniform(0.0, 0.1, 400).with_dofs(probe.to_vec());
    let o = HhtOptions {
        alpha: -0.05,
        step: StepControl {
            rtol: 1e-7,
            atol: 1e-13,
            atol_v: 1e-10,
            ..Default::default()
        },
        ..Default::default()
    };
    let z = vec![0.0; n];
    let mut full = FeTransient::new(&sys, &opts, rub()).unwrap();
    let t = std::time::Instant::now();
    let rf = hht(&mut full, 0.0, &z, &z, &out, &o).unwrap();
    let tf = t.elapsed();
    let amp = rf.q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let keep = required_dofs(&sys, &opts, &rub()).unwrap();
    let mut errs = vec![];
    for nm in [1, 3, 12] {
        let cb = CraigBampton::new(&sys, &keep, nm).unwrap();
        let mut red = cb.transient(&sys, &opts, rub()).unwrap();
        let zr = vec![0.0; cb.dim()];
        let cols: Vec<usize> = probe
            .iter()
            .map(|&g| {
                red.index_of(4, if g == probe[0] { Dof::X } else { Dof::Y })
                    .unwrap()
            })
            .collect();
        let out_r = OutputSpec {
            times: out.times.clone(),
            dofs: Some(cols),
        };
        let t = std::time::Instant::now();
        let rr = hht(&mut red, 0.0, &zr, &zr, &out_r, &o).unwrap();
        let tr = t.elapsed();
        let e =
            rr.q.iter()
                .zip(&rf.q)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / amp;
        eprintln!(
            "reduced ({} coords, {nm} modes): relative error {e:.3e}, {tr:?} vs full ({n}) {tf:?}",
            cb.dim()
        );
        errs.push(e);
    }
    // More fixed-interface modes, smaller error; with 12 the lateral band excited by the
    // unbalance and the contact is resolved to well under 1 %.
    assert!(errs[0] > errs[1] && errs[1] > errs[2], "{errs:?}");
    assert!(errs[2] < 1e-2, "{errs:?}");
}
