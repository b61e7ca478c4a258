//! Pseudo-arclength continuation of harmonic-balance solutions and the location of the
//! bifurcations along a branch.
//!
//! Unknowns y = (X, λ) are scaled by σ_x (the largest ‖X‖₂ met so far) and σ_λ (the length
//! of the parameter range); the step ds is measured in those units. Predictor: the unit
//! tangent t; corrector: Newton on R(y) = 0, ⟨t, y − y_prev⟩ = ds with the Jacobian
//! [∂R/∂X, ∂R/∂λ] (∂R/∂X analytic, ∂R/∂λ by central differences). The tangent at a new
//! point solves [∂R/∂X ∂R/∂λ; t_prevᵀ] t = e, so its orientation carries over folds, and the
//! sign of that bordered determinant is the branch-point test function; the sign of dλ/ds
//! is the fold test function.

use std::rc::Rc;
use std::time::Instant;

use faer::{c64, Mat};
use serde::Serialize;

use super::dense::Lu;
use super::hill::{hill, Stability, StabilityBasis};
use super::post::{orbits, truncation, OrbitSummary};
use super::problem::{Prepared, Problem, Source};
use super::residual::{nonlinear_harmonics, Eval};
use super::system::HbSystem;
use super::HbOptions;
use crate::error::{Error, Result};

/// Options of a continuation.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationOptions {
    /// Start of the parameter range (speed in rad/s for a speed continuation).
    pub from: f64,
    /// End of the range.
    pub to: f64,
    /// At least about this many points over the branch: the step is at most 1/(points − 1)
    /// of the scaled branch length (≥ 2).
    pub points: usize,
    /// The continuation stops after this many points.
    pub max_points: usize,
    /// Locate the bifurcations between the points (re-solving on the branch); otherwise they
    /// are interpolated between the two points where a test function changes sign.
    pub locate: bool,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            from: 0.0,
            to: 0.0,
            points: 50,
            max_points: 5000,
            locate: true,
        }
    }
}

/// One periodic solution.
#[derive(Debug, Clone, Serialize)]
pub struct HbPoint {
    /// Value of the continuation parameter (the speed itself in a speed continuation).
    pub parameter: f64,
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Newton iterations of the corrector.
    pub iterations: usize,
    /// ‖R‖∞ over the force scale at the solution.
    pub residual: f64,
    /// √(energy in the top ν harmonics / total) on the nonlinear DOFs.
    pub truncation: f64,
    /// Largest change of the nonlinear force harmonics with 2N samples instead of N,
    /// relative to their largest value.
    pub aliasing: f64,
    /// Floquet stability (when computed).
    pub stability: Option<Stability>,
    /// Orbits of the reported points.
    pub orbits: Vec<OrbitSummary>,
    /// dλ/ds of the branch tangent (its sign change marks a fold).
    pub tangent_parameter: f64,
    /// Harmonics of the nonlinear coordinates, block layout: index b·n_c + j for block b
    /// (0 = mean, 2k−1 = cos k, 2k = sin k) and nonlinear coordinate j.
    #[serde(skip)]
    pub coefficients: Vec<f64>,
}

/// The kind of a bifurcation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BifurcationKind {
    /// Turning point (saddle-node): a multiplier through +1, dλ/ds changes sign.
    Fold,
    /// Branch point: the bordered Jacobian is singular (a multiplier through +1 without a
    /// turn of the branch).
    BranchPoint,
    /// A real multiplier through −1: a period-2ν orbit branches off.
    PeriodDoubling,
    /// A complex pair through the unit circle: a quasi-periodic (torus) motion branches off.
    NeimarkSacker,
}

impl BifurcationKind {
    /// The name in output (`fold`, `branch_point`, `period_doubling`, `neimark_sacker`).
    pub fn name(self) -> &'static str {
        match self {
            BifurcationKind::Fold => "fold",
            BifurcationKind::BranchPoint => "branch_point",
            BifurcationKind::PeriodDoubling => "period_doubling",
            BifurcationKind::NeimarkSacker => "neimark_sacker",
        }
    }
}

/// A bifurcation on the branch.
#[derive(Debug, Clone, Serialize)]
pub struct Bifurcation {
    /// Kind.
    pub kind: BifurcationKind,
    /// Parameter value.
    pub parameter: f64,
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// The critical Floquet multiplier (≈ +1, −1 or e^{±iθ}), real part.
    pub multiplier_re: f64,
    /// Imaginary part.
    pub multiplier_im: f64,
    /// It lies between points `after_point` and `after_point + 1`.
    pub after_point: usize,
    /// Located by re-solving on the branch (false: interpolated between the two points).
    pub located: bool,
    /// Orbits at the bifurcation.
    pub orbits: Vec<OrbitSummary>,
    /// Harmonics of the nonlinear coordinates at the located point (block layout, as
    /// [`HbPoint::coefficients`]; empty when interpolated).
    #[serde(skip)]
    pub coefficients: Vec<f64>,
}

/// A branch of periodic solutions.
#[derive(Debug, Clone, Serialize)]
pub struct Branch {
    /// The solutions in branch order.
    pub points: Vec<HbPoint>,
    /// Bifurcations in branch order.
    pub bifurcations: Vec<Bifurcation>,
    /// Harmonics H.
    pub harmonics: usize,
    /// ν (base frequency Ω/ν).
    pub subharmonic: usize,
    /// AFT samples per period.
    pub samples: usize,
    /// Number of nonlinear coordinates (the condensed unknowns are this × (2H+1)).
    pub nonlinear_coordinates: usize,
    /// Coordinates of the stability model (nonlinear ones plus fixed-interface modes).
    pub stability_coordinates: usize,
    /// Steps rejected by the step control (corrector failures, too sharp turns).
    pub rejected_steps: usize,
    /// Why the branch stopped early, or other remarks.
    pub warnings: Vec<String>,
    /// Wall-clock time, s.
    pub elapsed_s: f64,
    /// The nonlinear coordinates (system numbering), in the order of the coefficients.
    #[serde(skip)]
    pub coordinates: Vec<usize>,
}

/// Scaling of the unknowns.
#[derive(Debug, Clone, Copy)]
struct Scales {
    sx: f64,
    sl: f64,
}

impl Scales {
    fn d(&self, i: usize, n: usize) -> f64 {
        if i < n {
            self.sx
        } else {
            self.sl
        }
    }

    /// D⁻¹ t normalised to unit length.
    fn scaled_unit(&self, t: &[f64]) -> Vec<f64> {
        let n = t.len() - 1;
        let mut s: Vec<f64> = t
            .iter()
            .enumerate()
            .map(|(i, v)| v / self.d(i, n))
            .collect();
        let norm = s.iter().map(|v| v * v).sum::<f64>().sqrt();
        s.iter_mut().for_each(|v| *v /= norm);
        s
    }

    /// D s.
    fn unscale(&self, s: &[f64]) -> Vec<f64> {
        let n = s.len() - 1;
        s.iter()
            .enumerate()
            .map(|(i, v)| v * self.d(i, n))
            .collect()
    }

    /// ⟨t̃, D⁻¹ (y − anchor)⟩.
    fn along(&self, unit: &[f64], y: &[f64], anchor: &[f64]) -> f64 {
        let n = y.len() - 1;
        (0..=n)
            .map(|i| unit[i] * (y[i] - anchor[i]) / self.d(i, n))
            .sum()
    }
}

/// A point of the branch as the continuation keeps it.
#[derive(Debug, Clone)]
struct Node {
    y: Vec<f64>,
    /// Unscaled tangent.
    t: Vec<f64>,
    det_sign: f64,
}

/// The bordered matrix [∂R/∂X D_x, ∂R/∂λ σ_λ; lastᵀ] with the R rows over the force scale.
fn bordered(ev: &Eval, rl: &[f64], last: &[f64], sc: &Scales) -> Mat<f64> {
    let j = ev.jac.as_ref().expect("Jacobian requested");
    let n = j.nrows();
    let f = 1.0 / ev.scale;
    Mat::from_fn(n + 1, n + 1, |r, c| {
        if r == n {
            last[c]
        } else if c == n {
            rl[r] * sc.sl * f
        } else {
            j[(r, c)] * sc.sx * f
        }
    })
}

/// Unit tangent (unscaled, unit in the scaled metric) at the solution of `ev`, oriented by
/// `prev` (scaled unit), and the sign of the bordered determinant.
fn tangent(
    prob: &mut Problem,
    ev: &Eval,
    y: &[f64],
    prev: &[f64],
    sc: &Scales,
) -> Result<(Vec<f64>, f64)> {
    let n = y.len() - 1;
    let rl = prob.r_lambda(&y[..n], y[n], &ev.r)?;
    tangent_with(ev, &rl, prev, sc)
}

/// [`tangent`] with a given ∂R/∂λ.
fn tangent_with(ev: &Eval, rl: &[f64], prev: &[f64], sc: &Scales) -> Result<(Vec<f64>, f64)> {
    let n = rl.len();
    let lu = Lu::new(&bordered(ev, rl, prev, sc))?;
    let mut e = vec![0.0; n + 1];
    e[n] = 1.0;
    lu.solve(&mut e);
    let norm = e.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::Numerical(
            "harmonic balance: the branch tangent is not finite".into(),
        ));
    }
    e.iter_mut().for_each(|v| *v /= norm);
    Ok((sc.unscale(&e), lu.det_sign))
}

type Corrected<'a> = (Vec<f64>, usize, Eval, Rc<Prepared<'a>>, Option<Vec<f64>>);

/// Newton on R(y) = 0, ⟨t̃, D⁻¹(y − anchor)⟩ = s from `y0` (t̃ the scaled unit of `normal`).
fn correct<'a>(
    prob: &mut Problem<'a>,
    y0: &[f64],
    normal: &[f64],
    anchor: &[f64],
    s: f64,
    sc: &Scales,
) -> Result<Corrected<'a>> {
    let n = y0.len() - 1;
    let unit = sc.scaled_unit(normal);
    let mut y = y0.to_vec();
    let mut last_rel = f64::INFINITY;
    // ∂R/∂λ from the first iterate only (a chord for λ): it moves neither the solution nor
    // the constraint, and saves a condensation per iteration.
    let mut rl: Option<Vec<f64>> = None;
    for it in 0..=prob.max_it {
        let (ev, prep) = prob.eval(&y[..n], y[n], true)?;
        let g = sc.along(&unit, &y, anchor) - s;
        let rel = ev.relative();
        if rel <= prob.tol && g.abs() <= 1e-10 {
            return Ok((y, it, ev, prep, rl));
        }
        if it == prob.max_it || (it >= 3 && rel > 10.0 * last_rel) || !rel.is_finite() {
            break;
        }
        last_rel = rel;
        if rl.is_none() {
            rl = Some(prob.r_lambda(&y[..n], y[n], &ev.r)?);
        }
        let lu = Lu::new(&bordered(&ev, rl.as_ref().expect("set above"), &unit, sc))?;
        let mut d: Vec<f64> = ev.r.iter().map(|v| -v / ev.scale).collect();
        d.push(-g);
        lu.solve(&mut d);
        for i in 0..=n {
            y[i] += sc.d(i, n) * d[i];
        }
        if prob.is_speed() && y[n] <= 0.0 {
            break;
        }
    }
    Err(Error::Numerical(format!(
        "harmonic balance: the corrector did not converge near parameter {}",
        y[n]
    )))
}

/// Hill's method at a solution: with the solution's Galerkin matrices, or with the element
/// Jacobians sampled again for a Hill matrix of more harmonics.
fn stability_at(
    prob: &mut Problem,
    basis: &StabilityBasis,
    x: &[f64],
    ev: &Eval,
    prep: &Prepared,
) -> Result<Stability> {
    let cond = &prep.cond;
    match prob.aft_hill.as_mut() {
        None => hill(
            basis,
            &cond.linear,
            ev.dg.as_ref().expect("Jacobian requested"),
            ev.gv.as_ref().expect("Jacobian requested"),
            prob.h,
            cond.omega,
        ),
        Some(aft) => {
            let nc = prob.coords.len();
            let hs = aft.h;
            let mut xs = vec![0.0; nc * (2 * hs + 1)];
            xs[..x.len()].copy_from_slice(x);
            let (_, mats) = nonlinear_harmonics(
                prep.sys.get().nonlinear(),
                &prep.maps,
                nc,
                aft,
                cond.speed,
                cond.omega,
                &xs,
                true,
            );
            let (dg, gv) = mats.expect("Jacobian requested");
            hill(basis, &cond.linear, &dg, &gv, hs, cond.omega)
        }
    }
}

/// The reported data of a converged solution.
#[allow(clippy::too_many_arguments)]
fn finish(
    prob: &mut Problem,
    basis: Option<&StabilityBasis>,
    x: &[f64],
    lambda: f64,
    iterations: usize,
    ev: &Eval,
    prep: &Prepared,
    tangent_parameter: f64,
) -> Result<HbPoint> {
    let nc = prob.coords.len();
    let cond = &prep.cond;
    let q = cond.recover(x, &ev.g);
    let orb = orbits(&q, &prep.sys.get().orbit_points());
    let (g2, _) = nonlinear_harmonics(
        prep.sys.get().nonlinear(),
        &prep.maps,
        nc,
        &mut prob.aft2,
        cond.speed,
        cond.omega,
        x,
        false,
    );
    let gmax = ev.g.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let dmax = g2
        .iter()
        .zip(&ev.g)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let stability = match basis {
        Some(b) => Some(stability_at(prob, b, x, ev, prep)?),
        None => None,
    };
    Ok(HbPoint {
        parameter: lambda,
        speed_rad_s: cond.speed,
        iterations,
        residual: ev.relative(),
        truncation: truncation(x, nc, prob.h, prob.nu),
        aliasing: if gmax > 0.0 { dmax / gmax } else { 0.0 },
        stability,
        orbits: orb,
        tangent_parameter,
        coefficients: x.to_vec(),
    })
}

/// One solution at a fixed speed.
pub(crate) fn solve_point(
    sys: &dyn HbSystem,
    speed: f64,
    opts: &HbOptions,
    guess: Option<&[f64]>,
) -> Result<HbPoint> {
    let mut prob = Problem::new(Source::Speed(sys), opts, speed, speed)?;
    let n = prob.dim();
    let x0 = match guess {
        Some(g) if g.len() != n => {
            return Err(Error::Argument(format!(
                "harmonic balance: the initial guess has {} values, the problem {n}",
                g.len()
            )))
        }
        Some(g) => g.to_vec(),
        None => vec![0.0; n],
    };
    let s = prob.newton_homotopy(&x0, speed)?;
    let basis = if opts.stability {
        Some(StabilityBasis::new(
            &s.prep.cond.linear,
            &prob.coords,
            opts.stability_modes,
        )?)
    } else {
        None
    };
    finish(
        &mut prob,
        basis.as_ref(),
        &s.x,
        speed,
        s.iterations,
        &s.eval,
        &s.prep,
        f64::NAN,
    )
}

/// Largest ‖X‖₂ of the response linearised at rest (one Newton step from X = 0) at 17
/// parameter values over the range.
fn linear_peak(prob: &mut Problem, from: f64, to: f64) -> f64 {
    let n = prob.dim();
    let zero = vec![0.0; n];
    let mut best = 0.0f64;
    for i in 0..=16 {
        let l = from + (to - from) * i as f64 / 16.0;
        let Ok((ev, _)) = prob.eval(&zero, l, true) else {
            continue;
        };
        let Ok(lu) = Lu::new(ev.jac.as_ref().expect("Jacobian requested")) else {
            continue;
        };
        let mut d = ev.r.clone();
        lu.solve(&mut d);
        let v = d.iter().map(|a| a * a).sum::<f64>().sqrt();
        if v.is_finite() {
            best = best.max(v);
        }
    }
    best
}

/// A given first point of a branch: a solution `x` at parameter `lambda` (not re-solved: it
/// may sit at a bifurcation, where the Jacobian is singular) and the direction `direction`
/// (n + 1 values, unscaled) the branch leaves it in; the branch stops after a point whose
/// unknowns at `odd` point against the previous point's (it crossed back through zero there:
/// a branch switched at a bifurcation rejoins the branch it left).
pub(crate) struct Start {
    pub x: Vec<f64>,
    pub lambda: f64,
    pub direction: Vec<f64>,
    pub odd: Vec<usize>,
}

/// The continuation, from a solve at `cont.from` or from `start`; the branch ends where it
/// leaves the range [from, to] at either end.
pub(crate) fn run(
    source: Source,
    opts: &HbOptions,
    cont: &ContinuationOptions,
    given: Option<Start>,
) -> Result<Branch> {
    let start = Instant::now();
    let (from, to) = (cont.from, cont.to);
    if !(from.is_finite() && to.is_finite() && from != to) {
        return Err(Error::Argument(format!(
            "harmonic balance: parameter range {from} → {to}: need two different finite values"
        )));
    }
    if matches!(source, Source::Speed(_)) && (from <= 0.0 || to <= 0.0) {
        return Err(Error::Argument(format!(
            "harmonic balance: speed range {from} → {to} rad/s: speeds must be > 0"
        )));
    }
    if cont.points < 2 || cont.max_points < 2 {
        return Err(Error::Argument(
            "harmonic balance: a branch needs at least 2 points".into(),
        ));
    }
    let span = (to - from).abs();
    let dir = (to - from).signum();
    let mut prob = Problem::new(source, opts, from, span)?;
    let n = prob.dim();
    let switched = given.is_some();
    let mut rejoined_at: Option<usize> = None;
    let first = match &given {
        None => prob.newton_homotopy(&vec![0.0; n], from).map_err(|e| {
            Error::Numerical(format!(
                "harmonic balance: no solution found at the start of the range ({e}); start where the response is small"
            ))
        })?,
        Some(s) => {
            if s.x.len() != n || s.direction.len() != n + 1 {
                return Err(Error::Argument(format!(
                    "harmonic balance: a start point with {} values for {n} unknowns",
                    s.x.len()
                )));
            }
            let (eval, prep) = prob.eval(&s.x, s.lambda, true)?;
            super::problem::Solved {
                x: s.x.clone(),
                iterations: 0,
                eval,
                prep,
            }
        }
    };
    let lam0 = given.as_ref().map_or(from, |s| s.lambda);
    let basis = if opts.stability {
        Some(StabilityBasis::new(
            &first.prep.cond.linear,
            &prob.coords,
            opts.stability_modes,
        )?)
    } else {
        None
    };
    let norm2 = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
    // Displacement scale: the largest response met so far, but from the start at least the
    // peak of the response linearised at rest over the range (at most 100 × the first one),
    // so that the steps before a resonance are not measured against a small amplitude.
    let x0 = norm2(&first.x);
    let mut sc = Scales {
        sx: x0.max(linear_peak(&mut prob, from, to).min(100.0 * x0)),
        sl: span,
    };
    if !(sc.sx > 0.0 && sc.sx.is_finite()) {
        sc.sx = 1.0;
    }
    let mut y0 = first.x.clone();
    y0.push(lam0);
    let (t0, det0) = match &given {
        None => {
            let mut e = vec![0.0; n + 1];
            e[n] = dir;
            tangent(&mut prob, &first.eval, &y0, &e, &sc)?
        }
        // At a bifurcation the bordered determinant is 0: its sign is taken from the next point.
        Some(s) => (s.direction.clone(), f64::NAN),
    };
    let mut points = vec![finish(
        &mut prob,
        basis.as_ref(),
        &first.x,
        lam0,
        first.iterations,
        &first.eval,
        &first.prep,
        t0[n],
    )?];
    let mut nodes = vec![Node {
        y: y0,
        t: t0,
        det_sign: det0,
    }];
    let mut warnings = Vec::new();
    let ds_max = 1.0 / (cont.points - 1) as f64;
    let ds_min = 1e-7 * ds_max;
    let mut ds = 0.5 * ds_max;
    let mut rejected = 0;
    let debug = std::env::var_os("ROTORDYN_HB_DEBUG").is_some();
    loop {
        if nodes.len() >= cont.max_points {
            warnings.push(format!(
                "stopped after {} points (max_points) at parameter {}",
                nodes.len(),
                nodes.last().expect("one node").y[n]
            ));
            break;
        }
        let prev = nodes.last().expect("one node").clone();
        sc.sx = sc.sx.max(norm2(&prev.y[..n]));
        let unit_prev = sc.scaled_unit(&prev.t);
        let t_unit = sc.unscale(&unit_prev);
        let pred: Vec<f64> = prev
            .y
            .iter()
            .zip(&t_unit)
            .map(|(a, t)| a + ds * t)
            .collect();
        // The new tangent with the corrector's ∂R/∂λ (from its first iterate, O(ds) away):
        // good enough for the predictor, and the folds do not depend on it.
        let attempt = correct(&mut prob, &pred, &t_unit, &prev.y, ds, &sc).and_then(
            |(y, it, ev, prep, rl)| {
                let (t, det) = match rl {
                    Some(rl) => tangent_with(&ev, &rl, &unit_prev, &sc)?,
                    None => tangent(&mut prob, &ev, &y, &unit_prev, &sc)?,
                };
                Ok((y, it, ev, prep, t, det))
            },
        );
        let (y, it, ev, prep, t, det) = match attempt {
            Ok(v) => v,
            Err(err) => {
                if debug {
                    eprintln!("hb: step {ds:.3e} from {} rejected: {err}", prev.y[n]);
                }
                rejected += 1;
                ds *= 0.5;
                if ds < ds_min {
                    warnings.push(format!(
                        "stopped at parameter {}: the step size fell below its minimum ({err})",
                        prev.y[n]
                    ));
                    break;
                }
                continue;
            }
        };
        let cos: f64 = sc
            .scaled_unit(&t)
            .iter()
            .zip(&unit_prev)
            .map(|(a, b)| a * b)
            .sum();
        if cos < 0.8 && ds > 16.0 * ds_min {
            if debug {
                eprintln!(
                    "hb: step {ds:.3e} from {} turns too sharply (cos {cos:.3})",
                    prev.y[n]
                );
            }
            rejected += 1;
            ds *= 0.5;
            continue;
        }
        if debug {
            eprintln!(
                "hb: λ {} ds {ds:.3e} iterations {it} σx {:.3e}",
                y[n], sc.sx
            );
        }
        let lam = y[n];
        let beyond_end = (lam - to) * dir > 0.0;
        let before_start = (lam - from) * dir < 0.0;
        if beyond_end || before_start {
            let target = if beyond_end { to } else { from };
            let frac = (target - prev.y[n]) / (lam - prev.y[n]);
            let xg: Vec<f64> = (0..n)
                .map(|i| prev.y[i] + frac * (y[i] - prev.y[i]))
                .collect();
            match prob.newton(&xg, target) {
                Ok(s) => {
                    let mut yf = s.x.clone();
                    yf.push(target);
                    let (tf, df) = tangent(&mut prob, &s.eval, &yf, &unit_prev, &sc)?;
                    points.push(finish(
                        &mut prob,
                        basis.as_ref(),
                        &s.x,
                        target,
                        s.iterations,
                        &s.eval,
                        &s.prep,
                        tf[n],
                    )?);
                    nodes.push(Node {
                        y: yf,
                        t: tf,
                        det_sign: df,
                    });
                }
                Err(err) => warnings.push(format!(
                    "the last point at parameter {target} did not converge ({err}); the branch ends at {}",
                    prev.y[n]
                )),
            }
            if before_start && !switched {
                warnings.push(format!(
                    "the branch turned back and left the range at its start ({from})"
                ));
            }
            break;
        }
        let rejoined = given.as_ref().is_some_and(|s| {
            !s.odd.is_empty() && s.odd.iter().map(|&i| y[i] * prev.y[i]).sum::<f64>() < 0.0
        });
        points.push(finish(
            &mut prob,
            basis.as_ref(),
            &y[..n],
            lam,
            it,
            &ev,
            &prep,
            t[n],
        )?);
        nodes.push(Node {
            y,
            t,
            det_sign: det,
        });
        if rejoined {
            rejoined_at = Some(nodes.len() - 2);
            warnings.push(format!(
                "the switched branch crossed back through the branch it left near parameter {lam} (another bifurcation of that branch); stopped there"
            ));
            break;
        }
        if it <= 3 {
            ds = (1.5 * ds).min(ds_max);
        } else if it >= 7 {
            ds *= 0.6;
        }
    }
    sc.sx = sc.sx.max(norm2(&nodes.last().expect("one node").y[..n]));
    if switched && nodes.len() > 1 {
        nodes[0].det_sign = nodes[1].det_sign;
    }
    let mut bifurcations =
        bifurcations(&mut prob, basis.as_ref(), &nodes, &points, &sc, cont.locate);
    if switched {
        // The first segment starts at the bifurcation itself (a multiplier at +1 there).
        bifurcations.retain(|b| b.after_point > 0);
        // Where it crosses back through the branch it left, the pitchfork shows as a branch
        // point; its turn there is no fold.
        bifurcations
            .retain(|b| !(Some(b.after_point) == rejoined_at && b.kind == BifurcationKind::Fold));
    }
    Ok(Branch {
        harmonics: prob.h,
        subharmonic: prob.nu,
        samples: prob.aft.n,
        nonlinear_coordinates: prob.coords.len(),
        stability_coordinates: basis.as_ref().map_or(0, |b| b.dim()),
        coordinates: prob.coords.clone(),
        rejected_steps: rejected,
        points,
        bifurcations,
        warnings,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}

/// Which multipliers count as real: |arg μ| below this or above π minus this.
const REAL_ARG: f64 = 1e-2;

fn nearest(st: &Stability, target: c64) -> c64 {
    st.multipliers_c()
        .into_iter()
        .min_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()))
        .unwrap_or(target)
}

/// Detects the bifurcations between consecutive nodes and locates them.
fn bifurcations(
    prob: &mut Problem,
    basis: Option<&StabilityBasis>,
    nodes: &[Node],
    points: &[HbPoint],
    sc: &Scales,
    locate: bool,
) -> Vec<Bifurcation> {
    let n = prob.dim();
    let mut out = Vec::new();
    for i in 0..nodes.len().saturating_sub(1) {
        let (a, b) = (&nodes[i], &nodes[i + 1]);
        let mut found: Vec<(BifurcationKind, c64)> = Vec::new();
        let fold = a.t[n] * b.t[n] < 0.0;
        let bp = a.det_sign != b.det_sign;
        if fold {
            found.push((BifurcationKind::Fold, c64::new(1.0, 0.0)));
        }
        if bp {
            found.push((BifurcationKind::BranchPoint, c64::new(1.0, 0.0)));
        }
        if let (Some(sa), Some(sb)) = (&points[i].stability, &points[i + 1].stability) {
            if sa.unstable != sb.unstable && !fold && !bp {
                // The multiplier that crossed: the smallest one outside at the more unstable end.
                let out_side = if sb.unstable > sa.unstable { sb } else { sa };
                let mu = out_side
                    .multipliers_c()
                    .into_iter()
                    .filter(|m| m.norm() > 1.0)
                    .min_by(|x, y| x.norm().total_cmp(&y.norm()));
                if let Some(mu) = mu {
                    let arg = mu.arg().abs();
                    let kind = if arg > std::f64::consts::PI - REAL_ARG {
                        Some(BifurcationKind::PeriodDoubling)
                    } else if arg < REAL_ARG {
                        Some(BifurcationKind::BranchPoint)
                    } else {
                        Some(BifurcationKind::NeimarkSacker)
                    };
                    if let Some(k) = kind {
                        found.push((k, mu));
                    }
                }
            }
        }
        for (kind, mu) in found {
            let located = if locate {
                locate_one(prob, basis, a, b, &points[i], &points[i + 1], sc, kind, mu).ok()
            } else {
                None
            };
            out.push(match located {
                Some(bf) => Bifurcation {
                    after_point: i,
                    ..bf
                },
                None => interpolated(a, b, &points[i], &points[i + 1], kind, mu, i, n),
            });
        }
    }
    out
}

/// A bifurcation placed by linear interpolation of its test function between two points.
#[allow(clippy::too_many_arguments)]
fn interpolated(
    a: &Node,
    b: &Node,
    pa: &HbPoint,
    pb: &HbPoint,
    kind: BifurcationKind,
    mu: c64,
    i: usize,
    n: usize,
) -> Bifurcation {
    let f = match kind {
        BifurcationKind::Fold => a.t[n] / (a.t[n] - b.t[n]),
        _ => 0.5,
    };
    let lam = a.y[n] + f * (b.y[n] - a.y[n]);
    Bifurcation {
        kind,
        parameter: lam,
        speed_rad_s: pa.speed_rad_s + f * (pb.speed_rad_s - pa.speed_rad_s),
        multiplier_re: mu.re,
        multiplier_im: mu.im,
        after_point: i,
        located: false,
        orbits: pa.orbits.clone(),
        coefficients: Vec::new(),
    }
}

/// Locates one bifurcation between nodes `a` and `b` by re-solving on the branch (regula
/// falsi, Illinois variant; bisection for the sign-only branch-point test).
#[allow(clippy::too_many_arguments)]
fn locate_one(
    prob: &mut Problem,
    basis: Option<&StabilityBasis>,
    a: &Node,
    b: &Node,
    pa: &HbPoint,
    pb: &HbPoint,
    sc: &Scales,
    kind: BifurcationKind,
    mu0: c64,
) -> Result<Bifurcation> {
    let n = prob.dim();
    let unit = sc.scaled_unit(&a.t);
    let sb = sc.along(&unit, &b.y, &a.y);
    if sb.is_nan() || sb <= 0.0 {
        return Err(Error::Numerical("bifurcation: degenerate segment".into()));
    }
    let mut mu_track = mu0;
    // Period doubling: the largest multiplier near the negative real axis (a tracked one
    // could jump to its real partner, which moves inwards); Neimark–Sacker: the multiplier
    // nearest the last estimate.
    let modulus_test = |st: &Stability, track: c64| {
        let m = if kind == BifurcationKind::PeriodDoubling {
            st.multipliers_c()
                .into_iter()
                .filter(|m| m.re < 0.0 && m.im.abs() <= 0.2 * m.norm())
                .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                .unwrap_or_else(|| nearest(st, track))
        } else {
            nearest(st, track)
        };
        (m, m.norm() - 1.0)
    };
    let (mut s_lo, mut s_hi) = (0.0, sb);
    let (mut g_lo, mut g_hi) = match kind {
        BifurcationKind::Fold => (a.t[n], b.t[n]),
        BifurcationKind::BranchPoint => (a.det_sign, b.det_sign),
        _ => {
            let (Some(sa), Some(sb_)) = (&pa.stability, &pb.stability) else {
                return Err(Error::Numerical("bifurcation: no stability data".into()));
            };
            (modulus_test(sa, mu0).1, modulus_test(sb_, mu0).1)
        }
    };
    if g_lo * g_hi > 0.0 {
        return Err(Error::Numerical("bifurcation: no sign change".into()));
    }
    let mut best: Option<(Vec<f64>, usize, Eval, Rc<Prepared>)> = None;
    let mut side = 0i32;
    for _ in 0..16 {
        let s = if kind == BifurcationKind::BranchPoint {
            0.5 * (s_lo + s_hi)
        } else {
            let s = (s_lo * g_hi - s_hi * g_lo) / (g_hi - g_lo);
            let w = s_hi - s_lo;
            s.clamp(s_lo + 0.01 * w, s_hi - 0.01 * w)
        };
        let y0: Vec<f64> = (0..=n)
            .map(|i| a.y[i] + (s / sb) * (b.y[i] - a.y[i]))
            .collect();
        let (y, it, ev, prep, _) = correct(prob, &y0, &a.t, &a.y, s, sc)?;
        let g = match kind {
            BifurcationKind::Fold | BifurcationKind::BranchPoint => {
                let (t, det) = tangent(prob, &ev, &y, &unit, sc)?;
                if kind == BifurcationKind::Fold {
                    t[n]
                } else {
                    det
                }
            }
            _ => {
                let bs = basis.ok_or_else(|| Error::Numerical("no stability basis".into()))?;
                let st = stability_at(prob, bs, &y[..n], &ev, &prep)?;
                let (m, g) = modulus_test(&st, mu_track);
                mu_track = m;
                g
            }
        };
        best = Some((y, it, ev, prep));
        if g * g_lo > 0.0 {
            s_lo = s;
            g_lo = g;
            if side == -1 && kind != BifurcationKind::BranchPoint {
                g_hi *= 0.5;
            }
            side = -1;
        } else {
            s_hi = s;
            g_hi = g;
            if side == 1 && kind != BifurcationKind::BranchPoint {
                g_lo *= 0.5;
            }
            side = 1;
        }
        if (s_hi - s_lo) <= 1e-9 * sb || (kind != BifurcationKind::BranchPoint && g.abs() < 1e-12) {
            break;
        }
    }
    let (y, it, ev, prep) = best.expect("at least one trial");
    let pt = finish(prob, basis, &y[..n], y[n], it, &ev, &prep, f64::NAN)?;
    let mu = match (kind, &pt.stability) {
        (BifurcationKind::Fold | BifurcationKind::BranchPoint, Some(st)) => {
            nearest(st, c64::new(1.0, 0.0))
        }
        (BifurcationKind::Fold | BifurcationKind::BranchPoint, None) => c64::new(1.0, 0.0),
        _ => mu_track,
    };
    Ok(Bifurcation {
        kind,
        parameter: pt.parameter,
        speed_rad_s: pt.speed_rad_s,
        multiplier_re: mu.re,
        multiplier_im: mu.im,
        after_point: 0,
        located: true,
        orbits: pt.orbits,
        coefficients: pt.coefficients,
    })
}
