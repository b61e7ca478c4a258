//! Nonlinear static equilibrium K q − f_nl(q) = λ F by a damped Newton method with a load
//! ramp, a contact-aware start and a backtracking line search (docs/theory/static.md).
//!
//! The same solver serves `rotordyn static` (lateral DOFs, [`crate::analysis::static_load`])
//! and the start of a finite-element transient under gravity
//! ([`crate::integrate::FeTransient::static_equilibrium`]); each supplies a [`StaticSystem`].

use crate::elements::nonlinear::NonlinearElement;
use crate::error::{Error, Result};

/// A static problem r(q, λ) = K q − f_nl(q) − λ F with its Jacobian.
pub trait StaticSystem {
    /// Number of unknowns.
    fn dim(&self) -> usize;
    /// Writes r = K q − f_nl(q) − λ F into `r`.
    fn residual(&mut self, q: &[f64], lambda: f64, r: &mut [f64]) -> Result<()>;
    /// Factors ∂r/∂q + μ M at `q` (μ ≥ 0 regularises a direction without stiffness).
    fn factor(&mut self, q: &[f64], mu: f64) -> Result<()>;
    /// Solves with the last factorisation in place.
    fn solve(&mut self, b: &mut [f64]) -> Result<()>;
    /// Name of unknown `i` for messages, e.g. `node 3 y`.
    fn dof_name(&self, i: usize) -> String;
}

/// Scales and element layout the solver needs beside the [`StaticSystem`].
#[derive(Debug, Clone)]
pub struct NewtonSetup {
    /// Displacement scale of each unknown (the length scale for translations, length scale /
    /// rotor span for rotations): step limits and the convergence test are relative to it.
    pub scale: Vec<f64>,
    /// Label and unknowns of each nonlinear element (for messages).
    pub elements: Vec<(String, Vec<usize>)>,
    /// True when there are nonlinear elements (else one Newton step solves the problem).
    pub nonlinear: bool,
}

/// Largest scaled step |Δq_i| / s_i at convergence.
pub const STEP_TOL: f64 = 1e-9;
/// Length scale when no element has a clearance, m.
pub const DEFAULT_LENGTH: f64 = 1e-5;
/// Regularisation μ of the first shifted Jacobian K + μ M, 1/s² (a 1 rad/s spring).
const MU0: f64 = 1.0;
const MAX_ITER: usize = 60;
/// Merit (squared scaled residual) relative to the start's below which a failed line search
/// means round-off, not a bad step: the residual is then 1e-10 of the load or less, while its
/// terms k·q are far larger than the load (a stiff shaft: k q ≈ 1e4 N against a 1e2 N weight),
/// so their rounding (≈ 1e-12 N) is what is left.
const ROUNDOFF_MERIT: f64 = 1e-20;
const MIN_LOAD_STEP: f64 = 1.0 / 1024.0;

/// The model's length scale: the smallest clearance of the elements, else [`DEFAULT_LENGTH`].
pub fn length_scale(nl: &[Box<dyn NonlinearElement>]) -> f64 {
    let l = nl
        .iter()
        .filter_map(|e| e.length_scale())
        .filter(|l| l.is_finite() && *l > 0.0)
        .fold(f64::INFINITY, f64::min);
    if l.is_finite() {
        l
    } else {
        DEFAULT_LENGTH
    }
}

/// Result of [`solve_static`].
#[derive(Debug, Clone)]
pub struct StaticSolution {
    /// The equilibrium.
    pub q: Vec<f64>,
    /// Load steps of the ramp that converged (1 when the full load converged at once).
    pub load_steps: usize,
    /// Newton iterations over all steps.
    pub iterations: usize,
}

struct Failure {
    lambda: f64,
    r: Vec<f64>,
    why: &'static str,
}

/// Solves r(q, 1) = 0 from `q0` (see the module docs); `what` prefixes error messages.
pub fn solve_static(
    sys: &mut dyn StaticSystem,
    q0: &[f64],
    setup: &NewtonSetup,
    what: &str,
) -> Result<StaticSolution> {
    let n = sys.dim();
    if q0.len() != n || setup.scale.len() != n {
        return Err(Error::Argument(format!(
            "{what}: start has {} entries and scales {}, the system has {n}",
            q0.len(),
            setup.scale.len()
        )));
    }
    let mut q = q0.to_vec();
    let (mut done, mut dl) = (0.0f64, 1.0f64);
    let (mut steps, mut iterations) = (0usize, 0usize);
    let mut step_no = 0usize;
    loop {
        let target = (done + dl).min(1.0);
        step_no += 1;
        match newton(sys, &q, target, setup, &mut iterations) {
            Ok(qn) => {
                q = qn;
                done = target;
                steps += 1;
                if done >= 1.0 {
                    return Ok(StaticSolution {
                        q,
                        load_steps: steps,
                        iterations,
                    });
                }
                dl *= 2.0;
            }
            Err(f) => {
                dl /= 4.0;
                if dl < MIN_LOAD_STEP || !setup.nonlinear {
                    return Err(describe(sys, setup, what, &f, step_no));
                }
            }
        }
    }
}

fn merit(r: &[f64], s: &[f64]) -> f64 {
    r.iter().zip(s).map(|(r, s)| (r * s) * (r * s)).sum()
}

/// Damped Newton at fixed load factor `lambda` from `q0`.
fn newton(
    sys: &mut dyn StaticSystem,
    q0: &[f64],
    lambda: f64,
    setup: &NewtonSetup,
    iterations: &mut usize,
) -> std::result::Result<Vec<f64>, Failure> {
    let n = q0.len();
    let s = &setup.scale;
    let mut q = q0.to_vec();
    let mut r = vec![0.0; n];
    let mut trial = vec![0.0; n];
    let mut rt = vec![0.0; n];
    let fail = |_q: &[f64], r: &[f64], why| Failure {
        lambda,
        r: r.to_vec(),
        why,
    };
    if sys.residual(&q, lambda, &mut r).is_err() {
        return Err(fail(&q, &r, "the residual could not be evaluated"));
    }
    let mut phi = merit(&r, s);
    let phi_start = phi;
    // Trust radius on max |Δq_i| / s_i; only nonlinear problems need it.
    let mut radius = if setup.nonlinear { 1.0 } else { f64::INFINITY };
    let mut mu = 0.0f64;
    for _ in 0..MAX_ITER {
        *iterations += 1;
        // Newton direction, regularised by μ M when the Jacobian is singular.
        let mut dq = r.clone();
        let mut ok = false;
        for _ in 0..12 {
            if sys.factor(&q, mu).is_ok()
                && sys.solve(&mut dq).is_ok()
                && dq.iter().all(|v| v.is_finite())
            {
                ok = true;
                break;
            }
            mu = if mu == 0.0 { MU0 } else { mu * 10.0 };
            dq.copy_from_slice(&r);
        }
        if !ok {
            return Err(fail(&q, &r, "the stiffness is singular"));
        }
        let len = dq
            .iter()
            .zip(s)
            .map(|(d, s)| (d / s).abs())
            .fold(0.0f64, f64::max);
        if len == 0.0 || (len <= STEP_TOL && mu == 0.0) {
            for (qi, di) in q.iter_mut().zip(&dq) {
                *qi -= di;
            }
            return Ok(q);
        }
        let cap = (radius / len).min(1.0);
        // Backtracking line search on Σ (r_i s_i)² (work-like units for forces and moments).
        let mut alpha = cap;
        let mut accepted = false;
        for _ in 0..40 {
            for i in 0..n {
                trial[i] = q[i] - alpha * dq[i];
            }
            if sys.residual(&trial, lambda, &mut rt).is_ok() {
                let pt = merit(&rt, s);
                if pt.is_finite() && pt <= (1.0 - 1e-4 * alpha) * phi {
                    accepted = true;
                    break;
                }
            }
            alpha *= 0.5;
        }
        if !accepted {
            if (!setup.nonlinear && mu == 0.0 && phi == 0.0) || phi <= ROUNDOFF_MERIT * phi_start {
                return Ok(q);
            }
            if mu >= 1e12 {
                return Err(fail(&q, &r, "no step reduces the residual"));
            }
            mu = if mu == 0.0 { MU0 } else { mu * 100.0 };
            continue;
        }
        q.copy_from_slice(&trial);
        r.copy_from_slice(&rt);
        phi = merit(&r, s);
        if alpha == cap && cap < 1.0 {
            radius *= 4.0;
        } else if alpha < cap {
            radius = (alpha * len).max(1e-3);
        }
        if phi == 0.0 {
            return Ok(q);
        }
        mu = if mu < 1e-6 * MU0 { 0.0 } else { mu / 10.0 };
    }
    Err(fail(&q, &r, "Newton's method did not converge"))
}

/// The error of a failed solve: load step, the unknown with the largest residual and the
/// elements acting on it.
fn describe(
    sys: &mut dyn StaticSystem,
    setup: &NewtonSetup,
    what: &str,
    f: &Failure,
    step_no: usize,
) -> Error {
    let (i, _) =
        f.r.iter()
            .zip(&setup.scale)
            .enumerate()
            .map(|(i, (r, s))| (i, (r * s).abs()))
            .fold((0, -1.0), |b, c| if c.1 > b.1 { c } else { b });
    let on: Vec<&str> = setup
        .elements
        .iter()
        .filter(|(_, d)| d.contains(&i))
        .map(|(l, _)| l.as_str())
        .collect();
    let elements = if on.is_empty() {
        "no nonlinear element acts there: the rotor may not be supported in that direction \
         (add bearings, or check that the nonlinear supports can carry the load)"
            .to_string()
    } else {
        format!("nonlinear element(s) acting there: {}", on.join(", "))
    };
    Error::Numerical(format!(
        "{what}: {} at load step {step_no} (load factor {:.4} of the full load); the largest \
         residual is {:.3e} at {}; {elements}",
        f.why,
        f.lambda,
        f.r.get(i).copied().unwrap_or(0.0),
        sys.dof_name(i)
    ))
}
