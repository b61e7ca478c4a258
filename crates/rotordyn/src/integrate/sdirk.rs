//! L-stable, stiffly accurate (E)SDIRK integration of order 4 with an embedded order-3
//! error estimate, on the second-order form, with PI step control, modified Newton on the
//! system's analytic tangent and quintic Hermite dense output.
//!
//! With y = (q, v) and y' = (v, a), a stage i of the tableau (a_ij, γ) has
//! V_i = v̂_i + hγ A_i, Q_i = q̂_i + hγ V_i, where q̂_i = q + h Σ_{j<i} a_ij V_j and
//! v̂_i = v + h Σ_{j<i} a_ij A_j, and the stage acceleration solves
//! r(t + c_i h, Q_i, V_i, A_i) = 0. Its Newton matrix ∂r/∂a + hγ ∂r/∂v + h²γ² ∂r/∂q is the
//! same for every stage, so one factorisation serves all stages and all steps of one size.
//! The methods are stiffly accurate: the step's solution is the last stage.
//! Details: docs/theory/time-integration.md.

use super::result::{check_initial, check_state, OutputSpec, Stats, TransientResult};
use super::{NewtonControl, SecondOrderSystem, StepControl};
use crate::error::{Error, Result};

mod dense;
mod tableau;
use dense::{axpy, hermite5};
pub use tableau::SdirkScheme;
use tableau::Tableau;

/// Lower end of the band of step-size factors that keep the step (and its factorisation).
const HOLD_LO: f64 = 0.9;

/// Options of [`sdirk`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SdirkOptions {
    /// The 4(3) pair.
    pub scheme: SdirkScheme,
    /// Step-size control (`h0` `None`: 1/1000 of the run, at most `h_max`; a fixed step
    /// still shrinks on a Newton failure).
    pub step: StepControl,
    /// Newton iterations per stage and matrix.
    pub newton: NewtonControl,
    /// Keep the Newton matrix of a step size h₀ for steps h with |h/h₀ − 1| ≤ this (the
    /// iteration still converges to the exact stage, only slower; 0, the default:
    /// refactorise whenever h changes, fastest on the stiff bladed benchmark).
    pub jacobian_reuse: f64,
}

impl Default for SdirkOptions {
    fn default() -> Self {
        SdirkOptions {
            scheme: SdirkScheme::default(),
            step: StepControl::default(),
            newton: NewtonControl::SDIRK,
            jacobian_reuse: 0.0,
        }
    }
}

fn check_options(o: &SdirkOptions) -> Result<()> {
    o.step.check("sdirk")?;
    o.newton.check("sdirk")?;
    if !(0.0..1.0).contains(&o.jacobian_reuse) {
        return Err(Error::Argument(format!(
            "sdirk: jacobian_reuse = {}: must lie in [0, 1)",
            o.jacobian_reuse
        )));
    }
    Ok(())
}

/// Stage values and work vectors of one run.
struct Work {
    qs: Vec<Vec<f64>>,
    vs: Vec<Vec<f64>>,
    acc: Vec<Vec<f64>>,
    qhat: Vec<f64>,
    vhat: Vec<f64>,
    r: Vec<f64>,
    /// Newton weights h²γ²/(atol + rtol|q|) at the step start (to name the worst
    /// coordinate of a failed iteration).
    wq: Vec<f64>,
}

/// Newton state carried between stages and steps.
struct NewtonState {
    /// Step size of the current factorisation (NaN: none).
    factored_h: f64,
    /// The matrix was factorised during the current step.
    fresh: bool,
    /// Contraction estimate θ/(1 − θ) (Hairer & Wanner, Solving ODEs II, §IV.8); 1: unknown.
    eta: f64,
}

/// Solves stage `i` for `w.acc[i]` (initial guess in place) and sets `w.qs[i]`, `w.vs[i]`;
/// `Err(Some(k))`: no convergence (k: coordinate with the largest last correction).
#[allow(clippy::too_many_arguments)]
fn solve_stage<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    w: &mut Work,
    i: usize,
    ti: f64,
    h: f64,
    hg: f64,
    ns: &mut NewtonState,
    stats: &mut Stats,
    o: &SdirkOptions,
) -> Result<std::result::Result<(), usize>> {
    let n = w.r.len();
    let set = |w: &mut Work| {
        let it = w.vs[i].iter_mut().zip(w.qs[i].iter_mut());
        for ((vk, qk), ((&vh, &qh), &ak)) in it.zip(w.vhat.iter().zip(&w.qhat).zip(&w.acc[i])) {
            *vk = vh + hg * ak;
            *qk = qh + hg * *vk;
        }
    };
    set(w);
    // NaN (no matrix yet) fails the comparison.
    let keep = (h / ns.factored_h - 1.0).abs() <= o.jacobian_reuse;
    if !keep {
        sys.factor_newton(ti, &w.qs[i], &w.vs[i], &w.acc[i], 1.0, hg, hg * hg)?;
        stats.factorizations += 1;
        (ns.factored_h, ns.fresh, ns.eta) = (h, true, 1.0);
    }
    // The coordinate with the largest last correction, for a failure message.
    let worst = |w: &Work| {
        let mut worst = (0usize, -1.0f64);
        for (k, (&d, &wq)) in w.r.iter().zip(&w.wq).enumerate() {
            let e = (wq * d).abs();
            if e.is_nan() || e > worst.1 {
                worst = (k, e);
            }
        }
        worst.0
    };
    for _attempt in 0..2 {
        let mut prev = f64::INFINITY;
        for it in 0..o.newton.max_iter {
            sys.residual(ti, &w.qs[i], &w.vs[i], &w.acc[i], &mut w.r)?;
            stats.evaluations += 1;
            // The solve is linear and rounding is sign-symmetric: solving with r and
            // subtracting gives bitwise the correction −J⁻¹r.
            sys.solve_newton(&mut w.r)?;
            stats.newton_iterations += 1;
            // Weights at the current stage iterate (as the error norm); the stage values
            // are then updated in the same pass (as `set`).
            let stage = w.qs[i].iter_mut().zip(w.vs[i].iter_mut());
            let hat = w.qhat.iter().zip(&w.vhat);
            let mut s = 0.0;
            for (((ak, &dn), (qk, vk)), (&qh, &vh)) in
                w.acc[i].iter_mut().zip(&w.r).zip(stage).zip(hat)
            {
                let d = -dn;
                *ak += d;
                let eq = hg * hg * d / (o.step.atol + o.step.rtol * qk.abs());
                let ev = hg * d / (o.step.atol_v + o.step.rtol * vk.abs());
                s += eq * eq + ev * ev;
                *vk = vh + hg * *ak;
                *qk = qh + hg * *vk;
            }
            let corr = (s / (2 * n).max(1) as f64).sqrt();
            if !corr.is_finite() {
                return Ok(Err(worst(w)));
            }
            let theta = corr / prev;
            if it > 0 && theta < 1.0 {
                ns.eta = theta / (1.0 - theta);
            }
            if corr <= o.newton.tol || ns.eta * corr <= o.newton.tol {
                // Relax the carried estimate for the next stage (it may be optimistic).
                ns.eta = ns.eta.max(f64::EPSILON).powf(0.8);
                return Ok(Ok(()));
            }
            prev = corr;
            // Slow convergence with an old matrix: refactorise at the current iterate.
            if (theta > 0.5 && !ns.fresh) || theta >= 1.0 {
                break;
            }
        }
        if ns.fresh {
            break;
        }
        sys.factor_newton(ti, &w.qs[i], &w.vs[i], &w.acc[i], 1.0, hg, hg * hg)?;
        stats.factorizations += 1;
        (ns.factored_h, ns.fresh, ns.eta) = (h, true, 1.0);
    }
    Ok(Err(worst(w)))
}

/// Integrates `sys` from `t0`, state (`q0`, `v0`), to the last output time with an L-stable
/// 4(3) (E)SDIRK pair, sampling a quintic Hermite interpolant at `out.times`.
///
/// Errors: bad options or initial state ([`Error::Argument`]), blow-up, NaN or step-size
/// collapse ([`Error::Diverged`] naming time and coordinate), too many steps
/// ([`Error::Numerical`]), and any error of the system.
pub fn sdirk<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    q0: &[f64],
    v0: &[f64],
    out: &OutputSpec,
    opts: &SdirkOptions,
) -> Result<TransientResult> {
    check_options(opts)?;
    let n = sys.dim();
    check_initial("sdirk", n, t0, q0, v0)?;
    let dofs = out.check(t0, n)?;
    let mut res = TransientResult::new("sdirk", sys, dofs, out.times.len());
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

    let tab = Tableau::of(opts.scheme);
    let s = tab.s;
    let (mut q, mut v) = (q0.to_vec(), v0.to_vec());
    let mut a = vec![0.0; n];
    sys.acceleration(t0, &q, &v, &mut a)?;
    stats.evaluations += 1;
    let z = || vec![0.0; n];
    let mut w = Work {
        qs: (0..s).map(|_| z()).collect(),
        vs: (0..s).map(|_| z()).collect(),
        acc: (0..s).map(|_| z()).collect(),
        qhat: z(),
        vhat: z(),
        r: z(),
        wq: z(),
    };
    let (mut qo, mut vo) = (z(), z());
    // Acceleration slope from the last step, for the stage predictors.
    let mut slope = z();
    let mut h = match (opts.step.fixed_step, opts.step.h0) {
        (Some(h), _) | (None, Some(h)) => h,
        (None, None) => (t_end - t0) / 1000.0,
    }
    .min(opts.step.h_max);
    let h_nominal = h;
    let mut ns = NewtonState {
        factored_h: f64::NAN,
        fresh: false,
        eta: 1.0,
    };
    let mut t = t0;
    let mut last_rejected = false;
    let mut err_old = 1e-4f64;
    // Embedded-error weights b − b̂.
    let d: Vec<f64> = (0..s).map(|j| tab.b[j] - tab.bhat[j]).collect();

    while t < t_end {
        if stats.steps + stats.rejected >= opts.step.max_steps {
            return Err(Error::Numerical(format!(
                "sdirk: {} steps reached at t = {t:.6e} s before the end time {t_end} s",
                opts.step.max_steps
            )));
        }
        let last = t_end - t <= h * (1.0 + 1e-6);
        if last {
            h = t_end - t;
        }
        let hg = h * tab.gamma;
        for k in 0..n {
            w.wq[k] = hg * hg / (opts.step.atol + opts.step.rtol * q[k].abs());
        }
        ns.fresh = false;
        if last_rejected {
            ns.eta = 1.0;
        }
        let mut failed = None;
        for i in 0..s {
            if i == 0 && tab.explicit_first {
                w.qs[0].copy_from_slice(&q);
                w.vs[0].copy_from_slice(&v);
                w.acc[0].copy_from_slice(&a);
                continue;
            }
            w.qhat.copy_from_slice(&q);
            w.vhat.copy_from_slice(&v);
            for j in 0..i {
                axpy(h * tab.a[i][j], &w.vs[j], &mut w.qhat);
                axpy(h * tab.a[i][j], &w.acc[j], &mut w.vhat);
            }
            // Predictor: the Lagrange polynomial through the (up to three) previous stages
            // with distinct nodes, else from the start acceleration along the last step's
            // slope.
            let (acc, rest) = w.acc.split_at_mut(i);
            let ai = &mut rest[0];
            let c = &tab.c;
            let distinct = |a: usize, b: usize| (c[a] - c[b]).abs() > 1e-3;
            let nodes: &[usize] = if i >= 3
                && distinct(i - 1, i - 2)
                && distinct(i - 1, i - 3)
                && distinct(i - 2, i - 3)
            {
                &[i - 1, i - 2, i - 3]
            } else if i >= 2 && distinct(i - 1, i - 2) {
                &[i - 1, i - 2]
            } else {
                &[]
            };
            if nodes.is_empty() {
                for k in 0..n {
                    ai[k] = a[k] + c[i] * h * slope[k];
                }
            } else {
                ai.fill(0.0);
                for &j in nodes {
                    let l: f64 = nodes
                        .iter()
                        .filter(|&&m| m != j)
                        .map(|&m| (c[i] - c[m]) / (c[j] - c[m]))
                        .product();
                    axpy(l, &acc[j], ai);
                }
            }
            let ti = t + tab.c[i] * h;
            if let Err(k) = solve_stage(sys, &mut w, i, ti, h, hg, &mut ns, &mut stats, opts)? {
                failed = Some(k);
                break;
            }
        }
        if let Some(k) = failed {
            stats.rejected += 1;
            stats.newton_failures += 1;
            h *= 0.25;
            last_rejected = true;
            if h < opts.step.h_min {
                return Err(Error::Diverged {
                    time: t,
                    dof: sys.dof_name(k),
                    value: q[k],
                    reason: format!(
                        "Newton iterations fail even with step {h:.3e} s < h_min = {:.3e} s",
                        opts.step.h_min
                    ),
                });
            }
            continue;
        }
        // Stiffly accurate: the solution is the last stage. Error h Σ (b − b̂) (V, A).
        let (err, worst) = if opts.step.fixed_step.is_some() {
            (0.0, 0)
        } else {
            // q̂, v̂ are free here: the error vectors go there.
            w.qhat.fill(0.0);
            w.vhat.fill(0.0);
            for ((&dj, vj), aj) in d.iter().zip(&w.vs).zip(&w.acc) {
                axpy(h * dj, vj, &mut w.qhat);
                axpy(h * dj, aj, &mut w.vhat);
            }
            let (q1, v1) = (&w.qs[s - 1], &w.vs[s - 1]);
            let (mut sum, mut worst) = (0.0, (0usize, -1.0f64));
            for k in 0..n {
                let eq =
                    w.qhat[k] / (opts.step.atol + opts.step.rtol * q[k].abs().max(q1[k].abs()));
                let ev =
                    w.vhat[k] / (opts.step.atol_v + opts.step.rtol * v[k].abs().max(v1[k].abs()));
                let e = eq * eq + ev * ev;
                sum += e;
                if e.is_nan() || e > worst.1 {
                    worst = (k, e);
                }
            }
            ((sum / (2 * n).max(1) as f64).sqrt(), worst.0)
        };
        if !err.is_finite() || err > 1.0 {
            stats.rejected += 1;
            h *= if err.is_finite() {
                (0.9 * err.powf(-0.25)).clamp(0.2, 0.9)
            } else {
                0.2
            };
            last_rejected = true;
            if h < opts.step.h_min {
                return Err(Error::Diverged {
                    time: t,
                    dof: sys.dof_name(worst),
                    value: q[worst],
                    reason: format!(
                        "step size {h:.3e} s fell below h_min = {:.3e} s",
                        opts.step.h_min
                    ),
                });
            }
            continue;
        }
        let t_new = if last { t_end } else { t + h };
        let (q1, v1, a1) = (&w.qs[s - 1], &w.vs[s - 1], &w.acc[s - 1]);
        check_state(sys, t_new, q1, v1, opts.step.q_limit)?;
        while next_out < out.times.len() && out.times[next_out] <= t_new {
            let to = out.times[next_out];
            let th = ((to - t) / h).clamp(0.0, 1.0);
            hermite5(th, h, (&q, &v, &a), (q1, v1, a1), &mut qo, &mut vo);
            res.push_full(to, &qo, &vo);
            next_out += 1;
        }
        stats.accept(h);
        for k in 0..n {
            slope[k] = (a1[k] - a[k]) / h;
        }
        q.copy_from_slice(q1);
        v.copy_from_slice(v1);
        a.copy_from_slice(a1);
        t = t_new;
        h = if opts.step.fixed_step.is_some() {
            h_nominal
        } else {
            // PI controller (exponents 0.7/4 and 0.4/4 for the order-3 estimate).
            let fac = if err > 0.0 {
                0.9 * err.powf(-0.7 / 4.0) * err_old.powf(0.4 / 4.0)
            } else {
                5.0
            };
            let fac = fac.clamp(0.2, 5.0);
            // Keep the step (and the factorisation) when the change would be small.
            let fac = if (HOLD_LO..=1.2).contains(&fac) {
                1.0
            } else {
                fac
            };
            let fac = if last_rejected { fac.min(1.0) } else { fac };
            err_old = err.max(1e-4);
            (h * fac).min(opts.step.h_max)
        };
        last_rejected = false;
    }
    res.stats = stats;
    Ok(res)
}
