//! HHT-α (Hilber–Hughes–Taylor) implicit integration with modified Newton iterations on the
//! system's analytic tangent, local-error step control and cubic Hermite dense output.
//!
//! Per step (t → t + h) the unknown is the new acceleration a₁; Newmark's relations give
//! q₁ = q + h v + h²((½ − β) a + β a₁), v₁ = v + h((1 − γ) a + γ a₁), and a₁ solves the
//! equilibrium at the α-point: r(t + (1+α)h, (1+α) q₁ − α q, (1+α) v₁ − α v, a₁) = 0, with
//! α ∈ [−1/3, 0], β = (1 − α)²/4, γ = ½ − α. For a linear system this is exactly the
//! original HHT-α scheme. Details and the error estimate: docs/theory/time-integration.md.

use super::result::{check_initial, check_state, OutputSpec, Stats, TransientResult};
use super::{NewtonControl, SecondOrderSystem, StepControl};
use crate::error::{Error, Result};

/// Options of [`hht`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HhtOptions {
    /// Numerical dissipation parameter α ∈ [−1/3, 0] (0: trapezoidal rule, no dissipation).
    pub alpha: f64,
    /// Step-size control (`atol_v` enters the Newton stopping test; `h0` `None`: 1/1000 of
    /// the run, at most `h_max`; a fixed step still halves on a Newton failure).
    pub step: StepControl,
    /// Newton iterations per step.
    pub newton: NewtonControl,
    /// Lagged forces (the scheme of ROSS's Newmark integration): the nonlinear forces of each
    /// step are those of the state at its start, so a step is one linear solve with a
    /// Newton matrix that leaves the nonlinear Jacobians out (factored once at a fixed step
    /// and speed). First-order accurate in h in the nonlinear forces (docs/transient.md).
    pub lagged_force: bool,
}

impl Default for HhtOptions {
    fn default() -> Self {
        HhtOptions {
            alpha: -0.05,
            step: StepControl::default(),
            newton: NewtonControl::HHT,
            lagged_force: false,
        }
    }
}

fn check_options(o: &HhtOptions) -> Result<()> {
    if !(-1.0 / 3.0 - 1e-12..=0.0).contains(&o.alpha) {
        return Err(Error::Argument(format!(
            "hht: alpha = {}: must lie in [−1/3, 0]",
            o.alpha
        )));
    }
    o.step.check("hht")?;
    o.newton.check("hht")
}

/// Work buffers of one run.
struct Work {
    q1: Vec<f64>,
    v1: Vec<f64>,
    a1: Vec<f64>,
    qa: Vec<f64>,
    va: Vec<f64>,
    qp: Vec<f64>,
    vp: Vec<f64>,
    r: Vec<f64>,
}

/// Outcome of the Newton iterations of one step.
enum Newton {
    Converged,
    /// Failed; index of the coordinate with the largest last correction.
    Failed(usize),
}

/// Integrates `sys` from `t0`, state (`q0`, `v0`), to the last output time with HHT-α,
/// sampling a cubic Hermite interpolant at `out.times`.
///
/// Errors: bad options or initial state ([`Error::Argument`]), blow-up, NaN or step-size
/// collapse ([`Error::Diverged`] naming time and coordinate), too many steps
/// ([`Error::Numerical`]), lagged forces asked of a system without separate nonlinear
/// forces ([`Error::Argument`]), and any error of the system.
pub fn hht<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    q0: &[f64],
    v0: &[f64],
    out: &OutputSpec,
    opts: &HhtOptions,
) -> Result<TransientResult> {
    check_options(opts)?;
    if !opts.lagged_force {
        return run(sys, t0, q0, v0, out, opts);
    }
    if !sys.lag_nonlinear(None)? {
        return Err(Error::Argument(
            "hht: lagged_force: this system has no separate nonlinear forces to lag".into(),
        ));
    }
    let res = run(sys, t0, q0, v0, out, opts);
    // Forces follow the state again after the run, whatever its outcome.
    let back = sys.lag_nonlinear(None);
    res.and_then(|r| back.map(|_| r))
}

/// [`hht`] after the option checks.
fn run<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    q0: &[f64],
    v0: &[f64],
    out: &OutputSpec,
    opts: &HhtOptions,
) -> Result<TransientResult> {
    let n = sys.dim();
    check_initial("hht", n, t0, q0, v0)?;
    let dofs = out.check(t0, n)?;
    let mut res = TransientResult::new("hht-alpha", sys, dofs, out.times.len());
    let mut stats = Stats::new();
    check_state(sys, t0, q0, v0, opts.step.q_limit)?;
    let t_end = *out.times.last().expect("checked non-empty");
    let mut next_out = 0;
    while next_out < out.times.len() && out.times[next_out] <= t0 {
        res.push_full(t0, q0, v0);
        next_out += 1;
    }
    if next_out == out.times.len() {
        res.stats = stats;
        return Ok(res);
    }

    let al = opts.alpha;
    let beta = 0.25 * (1.0 - al) * (1.0 - al);
    let gamma = 0.5 - al;
    let (mut q, mut v) = (q0.to_vec(), v0.to_vec());
    let mut a = vec![0.0; n];
    sys.acceleration(t0, &q, &v, &mut a)?;
    stats.evaluations += 1;
    let z = || vec![0.0; n];
    let mut w = Work {
        q1: z(),
        v1: z(),
        a1: z(),
        qa: z(),
        va: z(),
        qp: z(),
        vp: z(),
        r: z(),
    };
    let (mut qo, mut vo) = (z(), z());
    let recorded = res.dofs.clone();
    let mut h = match (opts.step.fixed_step, opts.step.h0) {
        (Some(h), _) | (None, Some(h)) => h,
        (None, None) => (t_end - t0) / 1000.0,
    }
    .min(opts.step.h_max);
    let h_nominal = h;
    let mut factored_h = f64::NAN;
    let mut t = t0;
    let mut last_rejected = false;
    // Contraction estimate η = θ/(1 − θ) of the Newton iterations (Hairer & Wanner, Solving
    // ODEs II, §IV.8), carried between steps of the same size: the error left after a
    // correction Δ is at most η‖Δ‖, so a step may stop after one iteration. 1: unknown.
    let mut eta = 1.0f64;
    let mut eta_h = f64::NAN;
    // Start time of the state the lagged forces were last evaluated at.
    let mut lagged_at = f64::NAN;

    while t < t_end {
        if stats.steps + stats.rejected >= opts.step.max_steps {
            return Err(Error::Numerical(format!(
                "hht: {} steps reached at t = {t:.6e} s before the end time {t_end} s",
                opts.step.max_steps
            )));
        }
        // Last step when at most h (plus round-off of the accumulated time) remains.
        let last = t_end - t <= h * (1.0 + 1e-6);
        if last {
            h = t_end - t;
        }
        let ta = t + (1.0 + al) * h;
        if opts.lagged_force && lagged_at != t {
            sys.lag_nonlinear(Some((t, &q, &v)))?;
            stats.evaluations += 1;
            lagged_at = t;
        }
        // Newmark predictor with a₁ = a.
        for i in 0..n {
            w.qp[i] = q[i] + h * v[i] + h * h * (0.5 - beta) * a[i];
            w.vp[i] = v[i] + h * (1.0 - gamma) * a[i];
            w.a1[i] = a[i];
        }
        let set = |w: &mut Work, q: &[f64], v: &[f64]| {
            for i in 0..n {
                w.q1[i] = w.qp[i] + beta * h * h * w.a1[i];
                w.v1[i] = w.vp[i] + gamma * h * w.a1[i];
                w.qa[i] = (1.0 + al) * w.q1[i] - al * q[i];
                w.va[i] = (1.0 + al) * w.v1[i] - al * v[i];
            }
        };
        set(&mut w, &q, &v);
        let (cv, cq) = ((1.0 + al) * gamma * h, (1.0 + al) * beta * h * h);
        let mut fresh = false;
        if factored_h != h {
            sys.factor_newton(ta, &w.qa, &w.va, &w.a1, 1.0, cv, cq)?;
            stats.factorizations += 1;
            factored_h = h;
            fresh = true;
        }
        // The carried estimate is relaxed towards 1 every step (it may have become
        // optimistic), and forgotten when the step size changed or the last step failed.
        eta = if last_rejected || h != eta_h {
            1.0
        } else {
            eta.max(f64::EPSILON).powf(0.8)
        };
        eta_h = h;
        let mut outcome = Newton::Failed(0);
        'attempts: for _attempt in 0..2 {
            let mut prev = f64::INFINITY;
            for it in 0..opts.newton.max_iter {
                sys.residual(ta, &w.qa, &w.va, &w.a1, &mut w.r)?;
                stats.evaluations += 1;
                for ri in w.r.iter_mut() {
                    *ri = -*ri;
                }
                sys.solve_newton(&mut w.r)?;
                stats.newton_iterations += 1;
                if opts.lagged_force {
                    // The step's equations are linear and the system keeps their matrix
                    // current: one solve is the solution (to round-off).
                    for (ai, d) in w.a1.iter_mut().zip(&w.r) {
                        *ai += d;
                    }
                    set(&mut w, &q, &v);
                    outcome = if w.r.iter().sum::<f64>().is_finite() {
                        Newton::Converged
                    } else {
                        Newton::Failed(worst_share(&w, opts, beta * h * h, gamma * h))
                    };
                    break 'attempts;
                }
                // Scaled size of the correction; the coordinate with the largest share is only
                // looked for when the iterations fail (w.r keeps the last correction).
                let s = newton_sum(&w, opts, beta * h * h, gamma * h);
                for (ai, d) in w.a1.iter_mut().zip(&w.r) {
                    *ai += d;
                }
                set(&mut w, &q, &v);
                let corr = (s / (2 * n).max(1) as f64).sqrt();
                if !corr.is_finite() {
                    outcome = Newton::Failed(worst_share(&w, opts, beta * h * h, gamma * h));
                    break 'attempts;
                }
                let theta = corr / prev;
                if it > 0 && theta < 1.0 {
                    eta = theta / (1.0 - theta);
                }
                if corr <= opts.newton.tol || eta * corr <= opts.newton.tol {
                    outcome = Newton::Converged;
                    break 'attempts;
                }
                prev = corr;
                outcome = Newton::Failed(usize::MAX);
                // Slow convergence with an old matrix: refactor at the current iterate.
                if theta > 0.5 && !fresh {
                    break;
                }
                if theta >= 1.0 {
                    break 'attempts;
                }
            }
            if fresh {
                break;
            }
            sys.factor_newton(ta, &w.qa, &w.va, &w.a1, 1.0, cv, cq)?;
            stats.factorizations += 1;
            factored_h = h;
            fresh = true;
        }
        if let Newton::Failed(i) = outcome {
            let i = if i == usize::MAX {
                worst_share(&w, opts, beta * h * h, gamma * h)
            } else {
                i
            };
            stats.rejected += 1;
            stats.newton_failures += 1;
            h *= 0.5;
            last_rejected = true;
            if h < opts.step.h_min {
                return Err(Error::Diverged {
                    time: t,
                    dof: sys.dof_name(i),
                    value: q[i],
                    reason: format!(
                        "Newton iterations fail even with step {h:.3e} s < h_min = {:.3e} s",
                        opts.step.h_min
                    ),
                });
            }
            continue;
        }
        // Local error estimate (β − 1/6) h² (a₁ − a) on the displacements.
        let err = if opts.step.fixed_step.is_some() {
            0.0
        } else {
            let c = (beta - 1.0 / 6.0).abs().max(1.0 / 12.0) * h * h;
            let mut s = 0.0;
            for i in 0..n {
                let sc = opts.step.atol + opts.step.rtol * q[i].abs().max(w.q1[i].abs());
                let e = c * (w.a1[i] - a[i]) / sc;
                s += e * e;
            }
            (s / n.max(1) as f64).sqrt()
        };
        if !err.is_finite() || err > 1.0 {
            stats.rejected += 1;
            let fac = if err.is_finite() {
                (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 0.9)
            } else {
                0.2
            };
            h *= fac;
            last_rejected = true;
            if h < opts.step.h_min {
                return Err(Error::Diverged {
                    time: t,
                    dof: sys.dof_name(0),
                    value: q[0],
                    reason: format!(
                        "step size {h:.3e} s fell below h_min = {:.3e} s",
                        opts.step.h_min
                    ),
                });
            }
            continue;
        }
        let t_new = if last { t_end } else { t + h };
        check_state(sys, t_new, &w.q1, &w.v1, opts.step.q_limit)?;
        // Cubic Hermite dense output: q from (q, v), v from (v, a) at both ends.
        while next_out < out.times.len() && out.times[next_out] <= t_new {
            let to = out.times[next_out];
            let th = ((to - t) / h).clamp(0.0, 1.0);
            let (h00, h10) = (
                1.0 + th * th * (2.0 * th - 3.0),
                th * (1.0 - th) * (1.0 - th),
            );
            let (h01, h11) = (th * th * (3.0 - 2.0 * th), th * th * (th - 1.0));
            for &i in &recorded {
                qo[i] = h00 * q[i] + h10 * h * v[i] + h01 * w.q1[i] + h11 * h * w.v1[i];
                vo[i] = h00 * v[i] + h10 * h * a[i] + h01 * w.v1[i] + h11 * h * w.a1[i];
            }
            res.push_full(to, &qo, &vo);
            next_out += 1;
        }
        stats.accept(h);
        std::mem::swap(&mut q, &mut w.q1);
        std::mem::swap(&mut v, &mut w.v1);
        std::mem::swap(&mut a, &mut w.a1);
        t = t_new;
        h = if opts.step.fixed_step.is_some() {
            h_nominal
        } else {
            let fac = if err > 0.0 {
                (0.9 * err.powf(-1.0 / 3.0)).clamp(0.2, 2.0)
            } else {
                2.0
            };
            // Keep the factorisation when the change would be small (modified Newton).
            let fac = if (0.9..=1.2).contains(&fac) { 1.0 } else { fac };
            let fac = if last_rejected { fac.min(1.0) } else { fac };
            (h * fac).min(opts.step.h_max)
        };
        last_rejected = false;
    }
    res.stats = stats;
    Ok(res)
}

/// Each coordinate's share ((βh² d / w_q)² + (γh d / w_v)²) of the squared scaled norm of the
/// correction d = `w.r` at the iterate (`w.q1`, `w.v1`).
fn newton_share<'a>(
    w: &'a Work,
    o: &'a HhtOptions,
    cq: f64,
    cv: f64,
) -> impl Iterator<Item = (usize, f64)> + 'a {
    w.r.iter()
        .zip(w.q1.iter().zip(&w.v1))
        .enumerate()
        .map(move |(i, (d, (q1, v1)))| {
            let eq = cq * d / (o.step.atol + o.step.rtol * q1.abs());
            let ev = cv * d / (o.step.atol_v + o.step.rtol * v1.abs());
            (i, eq * eq + ev * ev)
        })
}

/// Σ of [`newton_share`] over the coordinates, in four interleaved partial sums (so the
/// divisions vectorise and the additions do not form one dependency chain).
fn newton_sum(w: &Work, o: &HhtOptions, cq: f64, cv: f64) -> f64 {
    let share = |d: f64, q1: f64, v1: f64| {
        let eq = cq * d / (o.step.atol + o.step.rtol * q1.abs());
        let ev = cv * d / (o.step.atol_v + o.step.rtol * v1.abs());
        eq * eq + ev * ev
    };
    let (r, q1, v1) = (
        w.r.chunks_exact(4),
        w.q1.chunks_exact(4),
        w.v1.chunks_exact(4),
    );
    let (rr, rq, rv) = (r.remainder(), q1.remainder(), v1.remainder());
    let mut acc = [0.0f64; 4];
    for ((d, q), v) in r.zip(q1).zip(v1) {
        for k in 0..4 {
            acc[k] += share(d[k], q[k], v[k]);
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for ((d, q), v) in rr.iter().zip(rq).zip(rv) {
        s += share(*d, *q, *v);
    }
    s
}

/// The coordinate with the largest (or a non-finite) share of the last correction.
fn worst_share(w: &Work, o: &HhtOptions, cq: f64, cv: f64) -> usize {
    let mut worst = (0usize, 0.0f64);
    for (i, e) in newton_share(w, o, cq, cv) {
        if !(e <= worst.1) {
            worst = (i, e);
        }
    }
    worst.0
}

#[cfg(test)]
mod tests;
