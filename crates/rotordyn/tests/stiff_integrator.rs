//! The L-stable 4th-order (E)SDIRK integrator: convergence order and error against closed
//! forms, L-stability on a very stiff mode, agreement with DOPRI5 on a rub problem, and the
//! error on the blade–rotor–bearing benchmark (two SFDs, blade-tip rub).

use rotordyn::analysis::unbalance::Unbalance;
use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::nonlinear_build::build_lumped_nonlinear;
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::elements::contact::Penalty;
use rotordyn::elements::nonlinear::NonlinearElement;
use rotordyn::elements::rub::{Friction, Rub, RubParams, DEFAULT_V_EPS};
use rotordyn::integrate::bladed::BladedTransient;
use rotordyn::integrate::{
    dopri5, hht, sdirk, DopriOptions, FeOptions, FeTransient, HhtOptions, OutputSpec, SdirkOptions,
    SdirkScheme, SecondOrderSystem, SpeedProfile, TransientResult,
};
use rotordyn::integrate::{NewtonControl, StepControl};
use rotordyn::model::{examples, Bearing, Disk, DofSelection, Model};
use rotordyn::{Error, Result};

const SCHEMES: [SdirkScheme; 2] = [SdirkScheme::Esdirk436, SdirkScheme::HairerWanner];

/// Uncoupled oscillators m_i ẍ_i + c_i ẋ_i + k_i x_i = 0.
struct Diag {
    m: Vec<f64>,
    c: Vec<f64>,
    k: Vec<f64>,
    s: Vec<f64>,
}

impl Diag {
    fn new(m: &[f64], c: &[f64], k: &[f64]) -> Diag {
        Diag {
            m: m.to_vec(),
            c: c.to_vec(),
            k: k.to_vec(),
            s: vec![0.0; m.len()],
        }
    }

    /// x_i(t) from x_i(0) = x0, ẋ_i(0) = 0 (underdamped).
    fn exact(&self, i: usize, x0: f64, t: f64) -> f64 {
        let sigma = self.c[i] / (2.0 * self.m[i]);
        let w = (self.k[i] / self.m[i]).sqrt();
        let wd = (w * w - sigma * sigma).sqrt();
        x0 * (-sigma * t).exp() * ((wd * t).cos() + sigma / wd * (wd * t).sin())
    }
}

impl SecondOrderSystem for Diag {
    fn dim(&self) -> usize {
        self.m.len()
    }
    fn acceleration(&mut self, _t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<()> {
        for i in 0..q.len() {
            a[i] = -(self.c[i] * v[i] + self.k[i] * q[i]) / self.m[i];
        }
        Ok(())
    }
    fn residual(&mut self, _t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()> {
        for i in 0..q.len() {
            r[i] = self.m[i] * a[i] + self.c[i] * v[i] + self.k[i] * q[i];
        }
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
        for i in 0..self.m.len() {
            self.s[i] = ca * self.m[i] + cv * self.c[i] + cq * self.k[i];
        }
        Ok(())
    }
    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()> {
        for (x, s) in b.iter_mut().zip(&self.s) {
            *x /= s;
        }
        Ok(())
    }
    fn dof_name(&self, i: usize) -> String {
        format!("x{i}")
    }
}

/// ω = 3 rad/s, σ = 0.2 1/s.
fn osc() -> Diag {
    Diag::new(&[1.0], &[0.4], &[9.0])
}

#[test]
fn fixed_step_order_is_four() {
    // Error at t = 4 with N fixed steps; halving h must divide it by 2⁴. Newton is exact on
    // a linear system (stopped at round-off), so only the truncation error remains; at
    // ωh ≤ 0.3 it is far above round-off and in the asymptotic range (±0.3 on the order).
    for scheme in SCHEMES {
        let err = |steps: usize| {
            let t1 = 4.0;
            let out = OutputSpec {
                times: vec![t1],
                dofs: None,
            };
            let o = SdirkOptions {
                scheme,
                step: StepControl {
                    fixed_step: Some(t1 / steps as f64),
                    ..Default::default()
                },
                newton: NewtonControl {
                    tol: 1e-10,
                    ..NewtonControl::SDIRK
                },
                ..Default::default()
            };
            let mut s = osc();
            let r = sdirk(&mut s, 0.0, &[1.0], &[0.0], &out, &o).unwrap();
            assert_eq!(r.stats.steps, steps);
            (r.q[0] - s.exact(0, 1.0, t1)).abs()
        };
        let e: Vec<f64> = [40, 80, 160].iter().map(|&n| err(n)).collect();
        let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        eprintln!("{scheme:?}: errors {e:?}, observed orders {orders:?}");
        for p in orders {
            assert!((p - 4.0).abs() < 0.3, "{scheme:?}: order {p}");
        }
    }
}

#[test]
fn error_follows_the_tolerance() {
    // Global error at t = 10 for rtol 1e-5 … 1e-9 (atol = 1e-3 rtol): with an order-3
    // estimate controlling an order-4 solution the global error scales like rtol^(4/4);
    // the fitted exponent must lie within ±0.25 of 1, and the error within two decades
    // of rtol·|x|max (the control works per step, the error accumulates over ~10² steps).
    for scheme in SCHEMES {
        let tols = [1e-5, 1e-6, 1e-7, 1e-8, 1e-9];
        let out = OutputSpec::uniform(0.0, 10.0, 100);
        let errs: Vec<f64> = tols
            .iter()
            .map(|&rtol| {
                let o = SdirkOptions {
                    scheme,
                    step: StepControl {
                        rtol,
                        atol: 1e-3 * rtol,
                        atol_v: 1e-3 * rtol,
                        ..Default::default()
                    },
                    ..Default::default()
                };
                let mut s = osc();
                let r = sdirk(&mut s, 0.0, &[1.0], &[0.0], &out, &o).unwrap();
                r.times
                    .iter()
                    .zip(&r.q)
                    .map(|(&t, &q)| (q - s.exact(0, 1.0, t)).abs())
                    .fold(0.0, f64::max)
            })
            .collect();
        let (lx, ly): (Vec<f64>, Vec<f64>) = tols
            .iter()
            .zip(&errs)
            .map(|(t, e)| (t.log10(), e.log10()))
            .unzip();
        let (mx, my) = (lx.iter().sum::<f64>() / 5.0, ly.iter().sum::<f64>() / 5.0);
        let slope = lx
            .iter()
            .zip(&ly)
            .map(|(x, y)| (x - mx) * (y - my))
            .sum::<f64>()
            / lx.iter().map(|x| (x - mx) * (x - mx)).sum::<f64>();
        eprintln!("{scheme:?}: errors {errs:?}, slope {slope}");
        assert!((slope - 1.0).abs() < 0.25, "{scheme:?}: slope {slope}");
        for (t, e) in tols.iter().zip(&errs) {
            assert!(*e < 100.0 * t && *e > 0.01 * t, "{scheme:?}: rtol {t}: {e}");
        }
    }
}

#[test]
fn very_stiff_mode_is_damped_not_oscillating() {
    // A soft (ω = 1) and a very stiff, undamped (ω = 1e6) oscillator, fixed h = 0.01:
    // ωh = 1e4 for the stiff one. An L-stable method maps it by R(iωh) ~ C/(ωh) per step,
    // so it dies out in a few steps, while the soft one stays accurate. The trapezoidal
    // rule (HHT-α with α = 0, A- but not L-stable, |R| = 1) keeps it oscillating at full
    // amplitude: the test tells the two apart.
    let make = || Diag::new(&[1.0, 1.0], &[0.0, 0.0], &[1.0, 1e12]);
    let (x0, y0) = (1.0, 1e-3);
    let out = OutputSpec::uniform(0.0, 1.0, 100);
    let stiff = |r: &TransientResult| -> Vec<f64> { (0..r.len()).map(|k| r.q_row(k)[1]).collect() };
    for scheme in SCHEMES {
        let o = SdirkOptions {
            scheme,
            step: StepControl {
                fixed_step: Some(0.01),
                ..Default::default()
            },
            newton: NewtonControl {
                tol: 1e-10,
                ..NewtonControl::SDIRK
            },
            ..Default::default()
        };
        let mut s = make();
        let r = sdirk(&mut s, 0.0, &[x0, y0], &[0.0, 0.0], &out, &o).unwrap();
        let y = stiff(&r);
        eprintln!("{scheme:?}: stiff coordinate {:?}", &y[..6]);
        // Decays monotonically in magnitude, below 1e-6 of its start after three steps.
        for k in 1..4 {
            assert!(y[k].abs() < y[k - 1].abs(), "{scheme:?}: step {k}: {y:?}");
        }
        assert!(
            y[3..].iter().all(|v| v.abs() < 1e-6 * y0),
            "{scheme:?}: {y:?}"
        );
        // The soft mode: global error of order h⁴ = 1e-8 (observed ≪ 1e-6).
        let soft = (0..r.len())
            .map(|k| (r.q_row(k)[0] - s.exact(0, x0, r.times[k])).abs())
            .fold(0.0, f64::max);
        assert!(soft < 1e-6, "{scheme:?}: soft mode error {soft}");
    }
    let o = HhtOptions {
        alpha: 0.0,
        step: StepControl {
            fixed_step: Some(0.01),
            ..Default::default()
        },
        newton: NewtonControl {
            tol: 1e-10,
            ..NewtonControl::HHT
        },
        ..Default::default()
    };
    let r = hht(&mut make(), 0.0, &[x0, y0], &[0.0, 0.0], &out, &o).unwrap();
    let y = stiff(&r);
    assert!(
        y[50..].iter().any(|v| v.abs() > 0.5 * y0),
        "trapezoidal: {y:?}"
    );
}

#[test]
fn stiff_mode_does_not_limit_the_step() {
    // Same pair with the stiff one at rest: adaptive steps follow the soft mode only. An
    // explicit method would need h < 2.8/ω = 2.8e-6 s, i.e. millions of steps over 10 s.
    let mut s = Diag::new(&[1.0, 1.0], &[0.0, 1e3], &[1.0, 1e12]);
    let out = OutputSpec::uniform(0.0, 10.0, 50);
    let o = SdirkOptions {
        step: StepControl {
            rtol: 1e-6,
            atol: 1e-9,
            atol_v: 1e-9,
            ..Default::default()
        },
        ..Default::default()
    };
    let r = sdirk(&mut s, 0.0, &[1.0, 0.0], &[0.0, 0.0], &out, &o).unwrap();
    eprintln!("stiff pair: {:?}", r.stats);
    assert!(r.stats.steps < 1000, "{:?}", r.stats);
    let err = (0..r.len())
        .map(|k| (r.q_row(k)[0] - s.exact(0, 1.0, r.times[k])).abs())
        .fold(0.0, f64::max);
    // Error ~ rtol over ~10² steps.
    assert!(err < 1e-4, "{err}");
}

#[test]
fn blow_up_and_bad_options_are_errors() {
    // Negative damping: exponential growth past q_limit, reported with time and DOF.
    let mut s = Diag::new(&[1.0], &[-2.0], &[100.0]);
    let out = OutputSpec::uniform(0.0, 50.0, 10);
    let o = SdirkOptions {
        step: StepControl {
            q_limit: 1e3,
            ..Default::default()
        },
        ..Default::default()
    };
    match sdirk(&mut s, 0.0, &[1.0], &[0.0], &out, &o) {
        Err(Error::Diverged {
            time, dof, value, ..
        }) => {
            assert!(time > 0.0 && time < 50.0, "{time}");
            assert_eq!(dof, "x0");
            assert!(value.abs() > 1e3);
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
    for bad in [
        SdirkOptions {
            step: StepControl {
                rtol: -1.0,
                ..Default::default()
            },
            ..Default::default()
        },
        SdirkOptions {
            newton: NewtonControl {
                max_iter: 0,
                ..NewtonControl::SDIRK
            },
            ..Default::default()
        },
        SdirkOptions {
            newton: NewtonControl {
                tol: f64::NAN,
                ..NewtonControl::SDIRK
            },
            ..Default::default()
        },
    ] {
        let e = sdirk(&mut osc(), 0.0, &[1.0], &[0.0], &out, &bad).unwrap_err();
        assert!(matches!(e, Error::Argument(_)), "{e}");
    }
    let e = sdirk(
        &mut osc(),
        0.0,
        &[1.0, 2.0],
        &[0.0],
        &out,
        &Default::default(),
    );
    assert!(matches!(e, Err(Error::Argument(_))));
}

/// A 10 kg disk at mid-span of a 0.6 m, 30 mm steel shaft on stiff damped bearings, with a
/// rub ring at the disk (clearance 0.15 mm) and 1e-3 kg·m unbalance at 560 rad/s.
fn rub_problem() -> (
    RotorSystem,
    FeOptions,
    Box<dyn Fn(&RotorSystem) -> Box<dyn NonlinearElement>>,
) {
    let steel = examples::steel();
    let model = Model {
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
            Bearing::isotropic(0, 1e8, 2e3, "b0"),
            Bearing::isotropic(2, 1e8, 2e3, "b2"),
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
    };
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
    let rub = |sys: &RotorSystem| -> Box<dyn NonlinearElement> {
        let xy = [
            sys.dofs.get(1, Dof::X).unwrap(),
            sys.dofs.get(1, Dof::Y).unwrap(),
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
    };
    (sys, opts, Box::new(rub))
}

#[test]
fn agrees_with_dopri5_on_rub() {
    let (sys, opts, rub) = rub_problem();
    let n = sys.n();
    let (dx, dy) = (
        sys.dofs.get(1, Dof::X).unwrap(),
        sys.dofs.get(1, Dof::Y).unwrap(),
    );
    let out = OutputSpec::uniform(0.0, 0.08, 800).with_dofs(vec![dx, dy]);
    let z = vec![0.0; n];
    let mut fe = FeTransient::new(&sys, &opts, vec![rub(&sys)]).unwrap();
    let o = DopriOptions {
        step: StepControl {
            rtol: 1e-10,
            atol: 1e-14,
            atol_v: 1e-11,
            ..Default::default()
        },
    };
    let rd = dopri5(&mut fe, 0.0, &z, &z, &out, &o).unwrap();
    let mut fe = FeTransient::new(&sys, &opts, vec![rub(&sys)]).unwrap();
    let o = SdirkOptions {
        step: StepControl {
            rtol: 1e-9,
            atol: 1e-13,
            atol_v: 1e-10,
            ..Default::default()
        },
        ..Default::default()
    };
    let rs = sdirk(&mut fe, 0.0, &z, &z, &out, &o).unwrap();
    let rmax = (0..rd.len())
        .map(|k| rd.q_row(k)[0].hypot(rd.q_row(k)[1]))
        .fold(0.0, f64::max);
    let diff =
        rd.q.iter()
            .zip(&rs.q)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
    eprintln!(
        "rub: max radius {rmax:.3e} m, max |dopri − sdirk| {diff:.3e} m; dopri {:?}, sdirk {:?}",
        rd.stats, rs.stats
    );
    assert!(rmax > 1.6e-4, "no contact: {rmax}");
    // Each run's global error is at most the sum of its local errors, each bounded by the
    // step control at atol + rtol·|q| (damped, non-expansive problem).
    let bound = rd.stats.steps as f64 * (1e-14 + 1e-10 * rmax)
        + rs.stats.steps as f64 * (1e-13 + 1e-9 * rmax);
    assert!(diff < bound, "difference {diff} vs bound {bound}");
    // … and the agreement is much tighter than that bound suggests: 1e-4 of the orbit.
    assert!(diff < 1e-4 * rmax, "difference {diff}");
}

/// The scipy benchmark problem (examples/export_brsb.rs): the lumped BRSB model with
/// π-film SFDs at stations 1 and 3 and tip rub on every blade, 1000 rad/s, from rest.
fn brsb() -> BladedTransient {
    let model = examples::brsb_rub_benchmark();
    let sys = BladedSystem::from_lumped(model.lumped.as_ref().unwrap()).unwrap();
    let nl = build_lumped_nonlinear(&model, &sys).unwrap();
    BladedTransient::new(sys, SpeedProfile::Constant(1000.0), nl).unwrap()
}

#[test]
fn brsb_benchmark_error_follows_the_tolerance() {
    // Ten revolutions (the scipy benchmark run). Reference: DOPRI5 at rtol 1e-10.
    let n = brsb().dim();
    let t1 = 10.0 * std::f64::consts::TAU / 1000.0;
    let out = OutputSpec::uniform(0.0, t1, 1);
    let z = vec![0.0; n];
    let dop = DopriOptions {
        step: StepControl {
            rtol: 1e-10,
            atol: 1e-13,
            atol_v: 1e-10,
            ..Default::default()
        },
    };
    let rd = dopri5(&mut brsb(), 0.0, &z, &z, &out, &dop).unwrap();
    let qref = rd.q_row(1).to_vec();
    let qmax = qref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut errs = Vec::new();
    for rtol in [1e-6, 1e-8] {
        let o = SdirkOptions {
            step: StepControl {
                rtol,
                atol: 1e-3 * rtol,
                atol_v: rtol,
                ..Default::default()
            },
            ..Default::default()
        };
        let r = sdirk(&mut brsb(), 0.0, &z, &z, &out, &o).unwrap();
        let e = r
            .q_row(1)
            .iter()
            .zip(&qref)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "BRSB sdirk rtol {rtol:e}: error {e:.3e} m of max |q| {qmax:.3e}, {:?}",
            r.stats
        );
        // Sum of the local error bounds (atol dominates: 1e-3 rtol ≫ rtol·|q| ~ 4e-5 rtol).
        let bound = r.stats.steps as f64 * (1e-3 * rtol + rtol * qmax);
        assert!(e < bound, "rtol {rtol}: error {e} vs bound {bound}");
        errs.push(e);
    }
    // The reference's own error (~1e-12 m at rtol 1e-10) is far below both.
    assert!(qmax > 1e-5, "the rotor hardly moved: {qmax}");
    // Error ∝ tolerance: two decades of rtol give two decades of error (±0.5 decade).
    let decades = (errs[0] / errs[1]).log10();
    assert!((decades - 2.0).abs() < 0.5, "errors {errs:?}");
}

#[test]
fn transient_analysis_runs_sdirk_on_the_lumped_model() {
    use rotordyn::analysis::transient::{run_with, Method, TransientOptions};
    // The transient analysis with Method::Sdirk (`rotordyn transient --method sdirk`) on
    // the lumped BRSB example at 1000 rad/s, three revolutions, against DOPRI5: both at
    // tight tolerances, so the recorded orbits agree to far below their amplitude.
    // The lumped rotor without its nonlinear elements (run_with an empty list).
    let rotor = rotordyn::assembly::Rotor::assemble(&examples::brsb()).unwrap();
    let run = |method: Method| {
        let o = TransientOptions {
            speed: SpeedProfile::Constant(1000.0),
            duration: 3.0 * std::f64::consts::TAU / 1000.0,
            method,
            ..Default::default()
        };
        run_with(&rotor, vec![], &o, &|_| {}).unwrap()
    };
    let rs = run(Method::Sdirk(SdirkOptions {
        step: StepControl {
            rtol: 1e-9,
            atol: 1e-13,
            atol_v: 1e-9,
            ..Default::default()
        },
        ..Default::default()
    }));
    let rd = run(Method::Dopri(DopriOptions {
        step: StepControl {
            rtol: 1e-10,
            atol: 1e-14,
            atol_v: 1e-10,
            ..Default::default()
        },
    }));
    assert_eq!(rs.result.method, "sdirk");
    let amp = rd.result.q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = rs
        .result
        .q
        .iter()
        .zip(&rd.result.q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("lumped run: amplitude {amp:.3e} m, |sdirk − dopri| {diff:.3e} m");
    assert!(amp > 1e-7, "no motion: {amp}");
    // Sum of local error bounds over ~10³ steps at atol 1e-13 + rtol 1e-9·amp: ~1e-9 amp.
    assert!(diff < 1e-6 * amp, "{diff} of {amp}");
}
