//! Speed sweep of the nonlinear response: at each speed the rotor is integrated past its
//! transient (warm-started from the neighbouring speed), sampled once per revolution
//! (Poincaré section) and classified (period-n, quasi-periodic, chaotic) with its largest
//! Lyapunov exponent. Speeds are grouped in fixed-size chunks, warm-started within a chunk and
//! run in parallel across chunks, so a shard of the chunks gives the same points as a whole
//! run. See docs/theory/sweep.md.

mod classify;
pub mod lyapunov;

pub use classify::{classify, period_of, ClassifyOptions, ResponseClass};
pub use lyapunov::{largest_lyapunov, LyapunovEstimate, LyapunovOptions};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::transient::{prepare, Method, TransientOptions};
use crate::assembly::Rotor;
use crate::error::{Error, Result};
use crate::integrate::{DopriOptions, OutputSpec, SpeedProfile};
use crate::model::loads::Unbalance;

/// Direction of a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// From the lowest speed up.
    Up,
    /// From the highest speed down.
    Down,
}

impl Direction {
    /// `up` or `down`.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
}

/// Options of [`sweep`].
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// Speeds, rad/s, ascending.
    pub speeds: Vec<f64>,
    /// Sweep directions (both: up and down, to show hysteresis).
    pub directions: Vec<Direction>,
    /// Integrator.
    pub method: Method,
    /// Revolutions discarded at each speed before sampling.
    pub discard_revs: usize,
    /// Revolutions sampled (Poincaré samples) at each speed.
    pub revs: usize,
    /// Samples per revolution of the recorded orbits (amplitudes).
    pub samples_per_rev: usize,
    /// Nodes (lumped stations) recorded; empty: the rotor's default nodes.
    pub nodes: Vec<usize>,
    /// Unbalances (finite-element rotors).
    pub unbalances: Vec<Unbalance>,
    /// Gravity along −y.
    pub gravity: bool,
    /// Harmonic forces A cos(rΩt + φ) at an order r of the speed (as `hb --force`).
    pub forces: Vec<crate::analysis::hb::HbForce>,
    /// Estimate the largest Lyapunov exponent at each speed (twice the integration).
    pub lyapunov: bool,
    /// Speeds per chunk (warm start within a chunk; 0: one chunk per direction).
    pub chunk: usize,
    /// Classification thresholds.
    pub classify: ClassifyOptions,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions {
            speeds: vec![],
            directions: vec![Direction::Up],
            method: Method::Dopri(DopriOptions::default()),
            discard_revs: 200,
            revs: 64,
            samples_per_rev: 32,
            nodes: vec![],
            unbalances: vec![],
            gravity: false,
            forces: vec![],
            lyapunov: true,
            chunk: 8,
            classify: ClassifyOptions::default(),
        }
    }
}

/// One recorded orbit at one speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitPoint {
    /// Name, e.g. `node 2`.
    pub label: String,
    /// Node (lumped: station).
    pub node: usize,
    /// Largest distance from the undeflected position over the sampled revolutions, m.
    pub radius_max_m: f64,
    /// Half the peak-to-peak x motion (0-peak), m.
    pub x_0pk_m: f64,
    /// Half the peak-to-peak y motion (0-peak), m.
    pub y_0pk_m: f64,
    /// x at each revolution (Poincaré samples), m.
    pub poincare_x_m: Vec<f64>,
    /// y at each revolution, m.
    pub poincare_y_m: Vec<f64>,
    /// Spectrum of x over the sampled revolutions, 0-peak, m: bin k at order k/revs of the
    /// speed (rectangular window over a whole number of revolutions, so the orders k/revs
    /// fall on bins), up to order [`WATERFALL_MAX_ORDER`] (bin 0: |mean|).
    #[serde(default)]
    pub spectrum_x_0pk_m: Vec<f64>,
    /// Spectrum of y, as `spectrum_x_0pk_m`.
    #[serde(default)]
    pub spectrum_y_0pk_m: Vec<f64>,
}

/// Highest order of the speed kept in the per-point spectra (the waterfall).
pub const WATERFALL_MAX_ORDER: f64 = 8.0;

impl OrbitPoint {
    /// 0-peak amplitude of x and y at `order` of the speed (the nearest spectrum bin), m;
    /// `revs` the sampled revolutions.
    pub fn order_amplitude(&self, order: f64, revs: usize) -> Option<(f64, f64)> {
        let k = (order * revs as f64).round();
        if k < 0.0 {
            return None;
        }
        let k = k as usize;
        Some((
            *self.spectrum_x_0pk_m.get(k)?,
            *self.spectrum_y_0pk_m.get(k)?,
        ))
    }
}

/// The steady response at one speed of one sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Sweep direction.
    pub direction: Direction,
    /// Position in the sweep (0 = first speed of the direction).
    pub position: usize,
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Rotor speed, rpm.
    pub speed_rpm: f64,
    /// Response class.
    pub class: ResponseClass,
    /// Period in revolutions (periodic responses).
    pub period: Option<usize>,
    /// Largest Lyapunov exponent, 1/s.
    pub lyapunov_per_s: Option<f64>,
    /// Largest Lyapunov exponent per revolution.
    pub lyapunov_per_rev: Option<f64>,
    /// Recorded orbits.
    pub orbits: Vec<OrbitPoint>,
    /// Revolutions of the sampled window (the spectra's bin k is at order k/revs).
    #[serde(default)]
    pub revs: usize,
    /// Whether the point started from its chunk neighbour's final state.
    pub warm_start: bool,
    /// Final displacements (the next speed's start).
    pub final_q: Vec<f64>,
    /// Final velocities.
    pub final_v: Vec<f64>,
}

/// Speeds of `direction` in sweep order.
pub fn ordered_speeds(speeds: &[f64], direction: Direction) -> Vec<f64> {
    let mut s = speeds.to_vec();
    if direction == Direction::Down {
        s.reverse();
    }
    s
}

/// The chunks of a sweep in a fixed global order: (direction, first position, end).
pub fn chunks(opts: &SweepOptions) -> Vec<(Direction, usize, usize)> {
    let n = opts.speeds.len();
    let k = if opts.chunk == 0 {
        n.max(1)
    } else {
        opts.chunk
    };
    let mut out = vec![];
    for &d in &opts.directions {
        let mut a = 0;
        while a < n {
            out.push((d, a, (a + k).min(n)));
            a += k;
        }
    }
    out
}

fn check(opts: &SweepOptions) -> Result<()> {
    if opts.speeds.is_empty() {
        return Err(Error::Argument("sweep: no speeds".into()));
    }
    if let Some(w) = opts.speeds.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
        return Err(Error::Argument(format!(
            "sweep: speed {w} rad/s: every speed must be a finite number > 0"
        )));
    }
    if opts.speeds.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::Argument(
            "sweep: speeds must be strictly ascending".into(),
        ));
    }
    if opts.revs < 3 * opts.classify.max_period.max(1) {
        return Err(Error::Argument(format!(
            "sweep: {} sampled revolutions: need at least {} (three repeats of the longest \
             period looked for, {})",
            opts.revs,
            3 * opts.classify.max_period,
            opts.classify.max_period
        )));
    }
    if !(4..=4096).contains(&opts.samples_per_rev) {
        return Err(Error::Argument(format!(
            "sweep: {} samples per revolution: allowed 4..4096",
            opts.samples_per_rev
        )));
    }
    if opts.directions.is_empty() {
        return Err(Error::Argument("sweep: no direction".into()));
    }
    Ok(())
}

/// Runs the sweep: the chunks selected by `shard` (`Some((i, n))`, 1-based: chunks whose
/// global index ≡ i − 1 mod n), in parallel. `done` returns an already computed point (resume;
/// it also warm-starts the next); `on_point` receives each new point as soon as it is done.
pub fn sweep(
    rotor: &Rotor,
    opts: &SweepOptions,
    shard: Option<(usize, usize)>,
    done: &(dyn Fn(Direction, usize) -> Option<SweepPoint> + Sync),
    on_point: &(dyn Fn(&SweepPoint) -> Result<()> + Sync),
) -> Result<Vec<SweepPoint>> {
    check(opts)?;
    if let Some((i, n)) = shard {
        if n == 0 || i == 0 || i > n {
            return Err(Error::Argument(format!(
                "sweep: shard {i}/{n}: expected I/N with 1 ≤ I ≤ N"
            )));
        }
    }
    let selected: Vec<(Direction, usize, usize)> = chunks(opts)
        .into_iter()
        .enumerate()
        .filter(|(g, _)| shard.is_none_or(|(i, n)| g % n == i - 1))
        .map(|(_, c)| c)
        .collect();
    let results: Vec<Result<Vec<SweepPoint>>> = selected
        .par_iter()
        .map(|&(dir, a, b)| {
            let speeds = ordered_speeds(&opts.speeds, dir);
            let mut out = vec![];
            let mut warm: Option<(Vec<f64>, Vec<f64>)> = None;
            for (pos, &w) in speeds.iter().enumerate().take(b).skip(a) {
                let p = match done(dir, pos) {
                    Some(p) => p,
                    None => {
                        let p = sweep_point(rotor, opts, dir, pos, w, warm.as_ref())?;
                        on_point(&p)?;
                        p
                    }
                };
                warm = Some((p.final_q.clone(), p.final_v.clone()));
                out.push(p);
            }
            Ok(out)
        })
        .collect();
    let mut all = vec![];
    for r in results {
        all.extend(r?);
    }
    all.sort_by(|a, b| (a.direction, a.position).cmp(&(b.direction, b.position)));
    Ok(all)
}

/// The steady response at speed `w` (position `pos` of sweep `dir`), from `warm` when given.
pub fn sweep_point(
    rotor: &Rotor,
    opts: &SweepOptions,
    dir: Direction,
    pos: usize,
    w: f64,
    warm: Option<&(Vec<f64>, Vec<f64>)>,
) -> Result<SweepPoint> {
    let t_opts = TransientOptions {
        speed: SpeedProfile::Constant(w),
        duration: 1.0,
        method: opts.method,
        samples_per_rev: opts.samples_per_rev.max(8),
        unbalances: opts.unbalances.clone(),
        harmonics: opts
            .forces
            .iter()
            .map(|f| crate::model::loads::HarmonicForce {
                node: f.node,
                dof: f.dof,
                amplitude: f.amplitude,
                frequency_rad_s: f.order * w,
                phase_deg: f.phase_deg,
            })
            .collect(),
        gravity: opts.gravity,
        nodes: opts.nodes.clone(),
        signals: vec![],
        start: Default::default(),
    };
    let mut p = prepare(rotor, None, &t_opts)?;
    let n = p.sys.dim();
    let (mut q, mut v, warm_start) = match warm {
        Some((q, v)) if q.len() == n && v.len() == n => (q.clone(), v.clone(), true),
        _ => (p.q0.clone(), p.v0.clone(), false),
    };
    let period = std::f64::consts::TAU / w;
    let at = |label: &str, e: Error| -> Error {
        Error::Numerical(format!(
            "sweep at {:.1} rpm ({label}): {e}",
            crate::units::rad_s_to_rpm(w)
        ))
    };
    // Past the transient: one output at the end.
    let mut t = 0.0;
    if opts.discard_revs > 0 {
        let t1 = opts.discard_revs as f64 * period;
        let r = opts
            .method
            .integrate(
                p.sys.as_mut(),
                t,
                &q,
                &v,
                &OutputSpec {
                    times: vec![t1],
                    dofs: None,
                },
            )
            .map_err(|e| at("transient", e))?;
        q.copy_from_slice(r.q_row(r.len() - 1));
        v.copy_from_slice(r.v_row(r.len() - 1));
        t = t1;
    }
    // The sampled revolutions, every coordinate at every sample.
    let spr = opts.samples_per_rev;
    let times: Vec<f64> = (1..=opts.revs * spr)
        .map(|k| t + k as f64 * period / spr as f64)
        .collect();
    let r = opts
        .method
        .integrate(p.sys.as_mut(), t, &q, &v, &OutputSpec { times, dofs: None })
        .map_err(|e| at("sampling", e))?;
    let last = r.len() - 1;
    let (fq, fv) = (r.q_row(last).to_vec(), r.v_row(last).to_vec());
    let mut orbits = vec![];
    let mut poincare_rows: Vec<Vec<f64>> = vec![vec![]; opts.revs];
    for c in &p.channels {
        let (ix, iy) = (p.record[c.x], p.record[c.y]);
        let xs: Vec<f64> = (0..r.len()).map(|k| r.q_row(k)[ix]).collect();
        let ys: Vec<f64> = (0..r.len()).map(|k| r.q_row(k)[iy]).collect();
        let half = |s: &[f64]| {
            let (lo, hi) = s
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            0.5 * (hi - lo)
        };
        let radius = xs
            .iter()
            .zip(&ys)
            .map(|(x, y)| x.hypot(*y))
            .fold(0.0, f64::max);
        let (spectrum_x_0pk_m, spectrum_y_0pk_m) = (
            window_spectrum(&xs, period / spr as f64, opts.revs)?,
            window_spectrum(&ys, period / spr as f64, opts.revs)?,
        );
        let px: Vec<f64> = (1..=opts.revs).map(|k| xs[k * spr - 1]).collect();
        let py: Vec<f64> = (1..=opts.revs).map(|k| ys[k * spr - 1]).collect();
        for (k, row) in poincare_rows.iter_mut().enumerate() {
            row.extend([px[k], py[k]]);
        }
        orbits.push(OrbitPoint {
            label: c.label.clone(),
            node: c.node,
            radius_max_m: radius,
            x_0pk_m: half(&xs),
            y_0pk_m: half(&ys),
            poincare_x_m: px,
            poincare_y_m: py,
            spectrum_x_0pk_m,
            spectrum_y_0pk_m,
        });
    }
    if let Some(bad) = orbits.iter().find(|o| !o.radius_max_m.is_finite()) {
        return Err(at(
            "sampling",
            Error::Numerical(format!("the orbit of {} is not finite", bad.label)),
        ));
    }
    let lyap = if opts.lyapunov {
        let scale = state_scale(&r, n, w);
        let mut x0 = fq.clone();
        x0.extend_from_slice(&fv);
        let lo = LyapunovOptions {
            interval: period,
            transient_intervals: 8,
            intervals: opts.revs,
            d0: 1e-6,
            scale,
        };
        let method = opts.method;
        let sys = p.sys.as_mut();
        let est = largest_lyapunov(
            |x, t0, dt| {
                let (qa, va) = x.split_at(n);
                let r = method.integrate(
                    &mut *sys,
                    t0,
                    qa,
                    va,
                    &OutputSpec {
                        times: vec![t0 + dt],
                        dofs: None,
                    },
                )?;
                let k = r.len() - 1;
                x[..n].copy_from_slice(r.q_row(k));
                x[n..].copy_from_slice(r.v_row(k));
                Ok(())
            },
            &x0,
            t + opts.revs as f64 * period,
            &lo,
        )
        .map_err(|e| at("Lyapunov exponent", e))?;
        Some(est.exponent)
    } else {
        None
    };
    // The orbit's size: its largest 0-peak amplitude (a still rotor: its largest offset).
    let size = orbits
        .iter()
        .map(|o| o.x_0pk_m.max(o.y_0pk_m).max(1e-3 * o.radius_max_m))
        .fold(0.0, f64::max);
    // Samples repeat only to what the integrator resolves: with a displacement tolerance
    // atol, a revolution's end state is good to a few atol, so repeats are judged on
    // max(repeat_tol × size, 10 atol) (10: the local errors of a revolution's steps add).
    let mut copts = opts.classify;
    if size > 0.0 {
        copts.repeat_tol = copts.repeat_tol.max(10.0 * opts.method.atol() / size);
    }
    let (class, per) = classify(&poincare_rows, size, lyap.map(|l| l * period), &copts);
    Ok(SweepPoint {
        direction: dir,
        position: pos,
        speed_rad_s: w,
        speed_rpm: crate::units::rad_s_to_rpm(w),
        class,
        period: per,
        lyapunov_per_s: lyap,
        lyapunov_per_rev: lyap.map(|l| l * period),
        orbits,
        revs: opts.revs,
        warm_start,
        final_q: fq,
        final_v: fv,
    })
}

/// The 0-peak spectrum of a window of `revs` revolutions sampled every `dt`, up to order
/// [`WATERFALL_MAX_ORDER`] (rectangular window: exact for every order k/revs of a periodic
/// response; other content leaks).
fn window_spectrum(record: &[f64], dt: f64, revs: usize) -> Result<Vec<f64>> {
    let s = super::signal::spectrum(record, dt, super::signal::Window::Rectangular)?;
    let keep = ((WATERFALL_MAX_ORDER * revs as f64) as usize + 1).min(s.amplitude_0pk.len());
    Ok(s.amplitude_0pk[..keep].to_vec())
}

/// Per-component scale of the state [q, v] for the Lyapunov norm: each coordinate's motion
/// over the sampled window, floored at 1e-3 of the largest; velocities scaled by the speed.
/// Coordinates that do not move (below 1e-9 of the largest: free rigid-body twist or axial
/// motion of a rotor excited laterally) are left out, with an infinite scale: a perturbed
/// rigid-body velocity drifts linearly and would read as a positive exponent.
fn state_scale(r: &crate::integrate::TransientResult, n: usize, w: f64) -> Vec<f64> {
    let mut range = vec![0.0f64; n];
    let q0 = r.q_row(0);
    for k in 0..r.len() {
        for (i, x) in r.q_row(k).iter().enumerate() {
            range[i] = range[i].max((x - q0[i]).abs());
        }
    }
    let top = range.iter().copied().fold(0.0, f64::max).max(1e-300);
    let mut s: Vec<f64> = range
        .iter()
        .map(|&r| {
            if r < 1e-9 * top {
                f64::INFINITY
            } else {
                r.max(1e-3 * top)
            }
        })
        .collect();
    let sv: Vec<f64> = s.iter().map(|x| x * w).collect();
    s.extend(sv);
    s
}
