//! Dormand–Prince 5(4): adaptive explicit Runge–Kutta with FSAL and 4th-order dense output.
//!
//! The second-order system is integrated in first-order form y = [q, v], ẏ = [v, a(t, q, v)].
//! Step control, initial step and dense output follow Hairer, Nørsett & Wanner, *Solving
//! Ordinary Differential Equations I* (2nd ed., §II.4–II.6); see docs/theory/time-integration.md.

use super::result::{check_initial, check_state, OutputSpec, Stats, TransientResult};
use super::{SecondOrderSystem, StepControl};
use crate::error::{Error, Result};

/// Options of [`dopri5`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DopriOptions {
    /// Step-size control (`h0` `None`: estimated from the initial derivatives).
    pub step: StepControl,
}

// Butcher tableau of Dormand & Prince (1980).
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Error weights b − b̂ (5th minus embedded 4th order).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Dense-output weights of the 4th-order continuous extension (Hairer et al., §II.6).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Work buffers of one run (allocated once).
struct Work {
    n: usize,
    y: Vec<f64>,
    ynew: Vec<f64>,
    ytmp: Vec<f64>,
    k: [Vec<f64>; 7],
    /// Dense-output coefficients r1..r5.
    r: [Vec<f64>; 5],
}

fn check_options(o: &DopriOptions) -> Result<()> {
    o.step.check("dopri5")
}

/// ẏ = [v, a(t, q, v)] at `y` into `k`.
#[inline]
fn deriv<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    n: usize,
    t: f64,
    y: &[f64],
    k: &mut [f64],
) -> Result<()> {
    let (kq, ka) = k.split_at_mut(n);
    kq.copy_from_slice(&y[n..]);
    sys.acceleration(t, &y[..n], &y[n..], ka)
}

impl Work {
    /// Scaled RMS norm of `x` with weights from `a` and `b` (q and v tolerances).
    fn norm(&self, x: &[f64], a: &[f64], b: &[f64], o: &DopriOptions) -> f64 {
        let n = self.n;
        let mut s = 0.0;
        for i in 0..2 * n {
            let at = if i < n { o.step.atol } else { o.step.atol_v };
            let sc = at + o.step.rtol * a[i].abs().max(b[i].abs());
            let r = x[i] / sc;
            s += r * r;
        }
        (s / (2 * n).max(1) as f64).sqrt()
    }

    /// Interpolated state at fraction `theta` of the last step into `out`.
    fn dense(&self, theta: f64, out: &mut [f64]) {
        let t1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.r;
        for i in 0..out.len() {
            out[i] = r1[i] + theta * (r2[i] + t1 * (r3[i] + theta * (r4[i] + t1 * r5[i])));
        }
    }
}

/// Integrates `sys` from `t0`, state (`q0`, `v0`), to the last output time with DOPRI5,
/// sampling the dense output at `out.times`.
///
/// Errors: bad options or initial state ([`Error::Argument`]), blow-up, NaN or step-size
/// collapse ([`Error::Diverged`] naming time and coordinate), too many steps
/// ([`Error::Numerical`]), and any error of the system.
pub fn dopri5<S: SecondOrderSystem + ?Sized>(
    sys: &mut S,
    t0: f64,
    q0: &[f64],
    v0: &[f64],
    out: &OutputSpec,
    opts: &DopriOptions,
) -> Result<TransientResult> {
    check_options(opts)?;
    let n = sys.dim();
    check_initial("dopri5", n, t0, q0, v0)?;
    let dofs = out.check(t0, n)?;
    let mut res = TransientResult::new("dopri5", sys, dofs, out.times.len());
    let mut stats = Stats::new();
    check_state(sys, t0, q0, v0, opts.step.q_limit)?;

    let m = 2 * n;
    let z = || vec![0.0; m];
    let mut w = Work {
        n,
        y: z(),
        ynew: z(),
        ytmp: z(),
        k: [z(), z(), z(), z(), z(), z(), z()],
        r: [z(), z(), z(), z(), z()],
    };
    w.y[..n].copy_from_slice(q0);
    w.y[n..].copy_from_slice(v0);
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

    deriv(sys, n, t0, &w.y, &mut w.k[0])?;
    stats.evaluations += 1;

    // Initial step (Hairer et al., §II.4).
    let mut h = match (opts.step.fixed_step, opts.step.h0) {
        (Some(h), _) => h,
        (None, Some(h)) => h,
        (None, None) => {
            let d0 = w.norm(&w.y, &w.y, &w.y, opts);
            let d1 = w.norm(&w.k[0], &w.y, &w.y, opts);
            let mut h0 = if d0 < 1e-10 || d1 < 1e-10 {
                1e-6
            } else {
                0.01 * d0 / d1
            };
            h0 = h0.min(opts.step.h_max).min(t_end - t0);
            for i in 0..m {
                w.ytmp[i] = w.y[i] + h0 * w.k[0][i];
            }
            let (k0, rest) = w.k.split_at_mut(1);
            deriv(sys, n, t0 + h0, &w.ytmp, &mut rest[0])?;
            stats.evaluations += 1;
            for i in 0..m {
                w.ynew[i] = (rest[0][i] - k0[0][i]) / h0;
            }
            let d2 = w.norm(&w.ynew, &w.y, &w.y, opts);
            let dm = d1.max(d2);
            let h1 = if dm <= 1e-15 {
                (h0 * 1e-3).max(1e-6)
            } else {
                (0.01 / dm).powf(0.2)
            };
            (100.0 * h0).min(h1)
        }
    };
    h = h.min(opts.step.h_max);

    // PI step-size controller constants (Hairer et al., §IV.2 / dopri5).
    let (safe, fac_lo, fac_hi, beta): (f64, f64, f64, f64) = (0.9, 0.2, 10.0, 0.04);
    let expo = 0.2 - 0.75 * beta;
    let mut err_old: f64 = 1e-4;
    let mut last_rejected = false;
    let mut t = t0;
    let mut ybuf = vec![0.0; m];
    let total_steps = |s: &Stats| s.steps + s.rejected;

    while t < t_end {
        if total_steps(&stats) >= opts.step.max_steps {
            return Err(Error::Numerical(format!(
                "dopri5: {} steps reached at t = {t:.6e} s before the end time {t_end} s (raise max_steps or check stiffness)",
                opts.step.max_steps
            )));
        }
        // Last step when at most h (plus round-off of the accumulated time) remains.
        let last = t_end - t <= h * (1.0 + 1e-6);
        if last {
            h = t_end - t;
        }
        // Stages 2..7; stage 7 is evaluated at the 5th-order solution (FSAL).
        for s in 1..7 {
            let (done, rest) = w.k.split_at_mut(s);
            let a = &A[s];
            let dst = if s == 6 { &mut w.ynew } else { &mut w.ytmp };
            for i in 0..m {
                let mut acc = 0.0;
                for (j, kj) in done.iter().enumerate() {
                    acc += a[j] * kj[i];
                }
                dst[i] = w.y[i] + h * acc;
            }
            let ys = if s == 6 { &w.ynew } else { &w.ytmp };
            deriv(sys, n, t + C[s] * h, ys, &mut rest[0])?;
            stats.evaluations += 1;
        }
        // Local error estimate h Σ e_j k_j.
        for i in 0..m {
            let mut acc = 0.0;
            for (j, kj) in w.k.iter().enumerate() {
                acc += E[j] * kj[i];
            }
            w.ytmp[i] = h * acc;
        }
        let err = if opts.step.fixed_step.is_some() {
            0.0
        } else {
            w.norm(&w.ytmp, &w.y, &w.ynew, opts)
        };
        if !err.is_finite() && opts.step.fixed_step.is_none() {
            // A stage overflowed: shrink hard and retry (blow-up is caught below if real).
            stats.rejected += 1;
            h *= fac_lo;
            last_rejected = true;
            if h < opts.step.h_min {
                return Err(step_collapse(sys, t, h, &w, opts));
            }
            continue;
        }
        if err <= 1.0 {
            // Accept: build the dense output on [t, t + h].
            for i in 0..m {
                let ydiff = w.ynew[i] - w.y[i];
                let bspl = h * w.k[0][i] - ydiff;
                w.r[0][i] = w.y[i];
                w.r[1][i] = ydiff;
                w.r[2][i] = bspl;
                w.r[3][i] = ydiff - h * w.k[6][i] - bspl;
                let mut acc = 0.0;
                for (j, kj) in w.k.iter().enumerate() {
                    acc += D[j] * kj[i];
                }
                w.r[4][i] = h * acc;
            }
            let t_new = if last { t_end } else { t + h };
            check_state(sys, t_new, &w.ynew[..n], &w.ynew[n..], opts.step.q_limit)?;
            while next_out < out.times.len() && out.times[next_out] <= t_new {
                let to = out.times[next_out];
                let theta = ((to - t) / h).clamp(0.0, 1.0);
                w.dense(theta, &mut ybuf);
                res.push_full(to, &ybuf[..n], &ybuf[n..]);
                next_out += 1;
            }
            stats.accept(h);
            std::mem::swap(&mut w.y, &mut w.ynew);
            w.k.swap(0, 6);
            t = t_new;
            if opts.step.fixed_step.is_none() {
                let fac11 = err.max(1e-16).powf(expo);
                let mut fac = fac11 / err_old.powf(beta);
                fac = (1.0 / fac_hi).max((1.0 / fac_lo).min(fac / safe));
                let mut hn = h / fac;
                if last_rejected {
                    hn = hn.min(h);
                }
                err_old = err.max(1e-4);
                h = hn.min(opts.step.h_max);
            }
            last_rejected = false;
        } else {
            stats.rejected += 1;
            let fac11 = err.powf(expo);
            h /= (1.0 / fac_lo).min(fac11 / safe);
            last_rejected = true;
            if h < opts.step.h_min {
                return Err(step_collapse(sys, t, h, &w, opts));
            }
        }
    }
    res.stats = stats;
    Ok(res)
}

/// The error reported when the step size falls below `h_min`: names the coordinate with the
/// largest scaled local error.
fn step_collapse<S: SecondOrderSystem + ?Sized>(
    sys: &S,
    t: f64,
    h: f64,
    w: &Work,
    o: &DopriOptions,
) -> Error {
    let n = w.n;
    let mut worst = (0usize, -1.0f64);
    for i in 0..2 * n {
        let at = if i < n { o.step.atol } else { o.step.atol_v };
        let e = (w.ytmp[i] / (at + o.step.rtol * w.y[i].abs())).abs();
        let e = if e.is_finite() { e } else { f64::INFINITY };
        if e > worst.1 {
            worst = (i, e);
        }
    }
    let i = worst.0 % n;
    Error::Diverged {
        time: t,
        dof: if worst.0 < n {
            sys.dof_name(i)
        } else {
            format!("{} (velocity)", sys.dof_name(i))
        },
        value: w.y[worst.0],
        reason: format!(
            "step size {h:.3e} s fell below h_min = {:.3e} s (stiff or singular)",
            o.step.h_min
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẍ = −x (unit harmonic oscillator), x(0) = 1: x = cos t.
    struct Osc;
    impl SecondOrderSystem for Osc {
        fn dim(&self) -> usize {
            1
        }
        fn acceleration(&mut self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) -> Result<()> {
            a[0] = -q[0];
            Ok(())
        }
        fn residual(
            &mut self,
            _t: f64,
            q: &[f64],
            _v: &[f64],
            a: &[f64],
            r: &mut [f64],
        ) -> Result<()> {
            r[0] = a[0] + q[0];
            Ok(())
        }
        fn factor_newton(
            &mut self,
            _: f64,
            _: &[f64],
            _: &[f64],
            _: &[f64],
            _: f64,
            _: f64,
            _: f64,
        ) -> Result<()> {
            Ok(())
        }
        fn solve_newton(&mut self, _b: &mut [f64]) -> Result<()> {
            Ok(())
        }
        fn dof_name(&self, _i: usize) -> String {
            "x".into()
        }
    }

    #[test]
    fn dense_output_is_accurate_between_steps() {
        let out = OutputSpec::uniform(0.0, 10.0, 1000);
        let o = DopriOptions {
            step: StepControl {
                rtol: 1e-10,
                atol: 1e-12,
                atol_v: 1e-12,
                ..Default::default()
            },
        };
        let r = dopri5(&mut Osc, 0.0, &[1.0], &[0.0], &out, &o).unwrap();
        assert_eq!(r.len(), 1001);
        // Far fewer steps than output points: the output does not force the step.
        assert!(r.stats.steps < 500, "{:?}", r.stats);
        let err = r
            .times
            .iter()
            .zip(&r.q)
            .map(|(t, q)| (q - t.cos()).abs())
            .fold(0.0, f64::max);
        // Tolerance 1e-10 per step, ~100s of steps, dense output of 4th order: a few 1e-9.
        assert!(err < 1e-8, "error {err}");
    }

    #[test]
    fn bad_options_are_rejected() {
        let out = OutputSpec::uniform(0.0, 1.0, 10);
        let o = DopriOptions {
            step: StepControl {
                rtol: -1.0,
                ..Default::default()
            },
        };
        assert!(dopri5(&mut Osc, 0.0, &[1.0], &[0.0], &out, &o).is_err());
        let bad = OutputSpec {
            times: vec![0.5, 0.2],
            dofs: None,
        };
        assert!(dopri5(&mut Osc, 0.0, &[1.0], &[0.0], &bad, &Default::default()).is_err());
        assert!(dopri5(
            &mut Osc,
            0.0,
            &[1.0, 2.0],
            &[0.0],
            &out,
            &Default::default()
        )
        .is_err());
    }
}
