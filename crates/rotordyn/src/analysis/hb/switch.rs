//! Branch switching at a period doubling onto the period-2ν branch.
//!
//! A period-ν orbit with harmonics k of Ω/ν is the period-2ν orbit with harmonics 2k of
//! Ω/2ν. On it the period-2ν Jacobian does not couple the odd harmonics of Ω/2ν with the even
//! ones (the element Jacobians are T-periodic), and at a period doubling its odd part is
//! singular: its null vector is the Floquet mode of the multiplier −1, e^{iΩt/2ν} p(t) with p
//! T-periodic, whose harmonics are the odd ones of Ω/2ν. In the period-2ν formulation the
//! doubling is a pitchfork: the period-ν branch (even harmonics) and the period-2ν branch
//! (odd harmonics growing like √|Ω − Ω_pd|) cross. The new branch starts at the located point
//! with the tangent (φ, 0), φ that null vector, and is continued by pseudo-arclength until it
//! leaves the speed range or rejoins a period-ν branch (its odd part passes through zero,
//! e.g. at the second doubling that closes a period-2 bubble). Theory:
//! docs/theory/harmonic-balance.md, section 7.

use super::aft::{cos_block, sin_block};
use super::continuation::{run, Bifurcation, BifurcationKind, Branch, ContinuationOptions, Start};
use super::dense::Lu;
use super::problem::{Problem, Source};
use super::system::HbSystem;
use super::HbOptions;
use crate::error::{Error, Result};
use faer::Mat;

/// The options of the period-2ν problem: ν, H, the AFT samples and the Hill harmonics doubled
/// (the same resolution per period of Ω/ν).
pub fn doubled_options(opts: &HbOptions) -> HbOptions {
    HbOptions {
        harmonics: 2 * opts.harmonics,
        subharmonic: 2 * opts.subharmonic,
        samples: opts.samples.map(|n| 2 * n),
        stability_harmonics: opts.stability_harmonics.map(|h| 2 * h),
        ..opts.clone()
    }
}

/// The harmonics `x` of a period-ν solution (H harmonics of Ω/ν on `nc` coordinates, block
/// layout) as those of the same orbit with base Ω/2ν (2H harmonics: harmonic k becomes 2k).
pub fn embed_doubled(x: &[f64], nc: usize) -> Vec<f64> {
    let h = (x.len() / nc.max(1)).saturating_sub(1) / 2;
    let mut y = vec![0.0; nc * (4 * h + 1)];
    y[..nc].copy_from_slice(&x[..nc]);
    for k in 1..=h {
        for j in 0..nc {
            y[cos_block(2 * k) * nc + j] = x[cos_block(k) * nc + j];
            y[sin_block(2 * k) * nc + j] = x[sin_block(k) * nc + j];
        }
    }
    y
}

/// Indices of the unknowns on the odd harmonics of a 2H-harmonic, `nc`-coordinate layout.
fn odd_indices(h2: usize, nc: usize) -> Vec<usize> {
    (1..=h2)
        .step_by(2)
        .flat_map(|k| [cos_block(k), sin_block(k)])
        .flat_map(|b| (0..nc).map(move |j| b * nc + j))
        .collect()
}

/// The critical mode at a period doubling: the null vector φ of the odd-harmonic part of the
/// period-2ν Jacobian at `x2` (zero on the even harmonics, unit 2-norm, largest entry
/// positive) by inverse iteration, and ‖J_odd φ‖∞ / ‖J_odd‖∞ (≈ 0 at an exact doubling).
pub(crate) fn critical_mode(
    prob: &mut Problem,
    x2: &[f64],
    speed: f64,
    odd: &[usize],
) -> Result<(Vec<f64>, f64)> {
    let (ev, _) = prob.eval(x2, speed, true)?;
    let j = ev.jac.as_ref().expect("Jacobian requested");
    let m = odd.len();
    let mut a = Mat::from_fn(m, m, |r, c| j[(odd[r], odd[c])]);
    let norm = (0..m)
        .map(|r| (0..m).map(|c| a[(r, c)].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let lu = match Lu::new(&a) {
        Ok(lu) => lu,
        Err(_) => {
            // Exactly singular: a shift far below the matrix's size.
            for i in 0..m {
                a[(i, i)] += 1e-13 * norm;
            }
            Lu::new(&a)?
        }
    };
    let mut v: Vec<f64> = (0..m).map(|i| 1.0 + 0.37 * (i as f64).sin()).collect();
    for _ in 0..4 {
        lu.solve(&mut v);
        let n2 = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(n2.is_finite() && n2 > 0.0) {
            return Err(Error::Numerical(
                "branch switching: the critical mode is not finite".into(),
            ));
        }
        v.iter_mut().for_each(|x| *x /= n2);
    }
    let big = v
        .iter()
        .copied()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))
        .unwrap_or(1.0);
    if big < 0.0 {
        v.iter_mut().for_each(|x| *x = -*x);
    }
    let res = (0..m)
        .map(|r| {
            (0..m)
                .map(|c| j[(odd[r], odd[c])] * v[c])
                .sum::<f64>()
                .abs()
        })
        .fold(0.0, f64::max);
    let vmax = v.iter().fold(0.0f64, |s, x| s.max(x.abs()));
    let mut phi = vec![0.0; x2.len()];
    for (i, &o) in odd.iter().enumerate() {
        phi[o] = v[i];
    }
    Ok((phi, res / (norm * vmax).max(f64::MIN_POSITIVE)))
}

/// The period-2ν branch that bifurcates at the located period doubling `pd` of a speed
/// continuation of `sys` with options `opts` (period ν), continued over the speed range of
/// `cont` (it must hold the doubling; the branch starts there and ends where it leaves the
/// range or rejoins a period-ν branch). The branch has ν and H doubled
/// ([`doubled_options`]); its first point is the doubling itself.
pub fn switch_period_doubling(
    sys: &dyn HbSystem,
    opts: &HbOptions,
    pd: &Bifurcation,
    cont: &ContinuationOptions,
) -> Result<Branch> {
    if pd.kind != BifurcationKind::PeriodDoubling {
        return Err(Error::Argument(format!(
            "branch switching: the bifurcation at {} rad/s is a {}, not a period doubling",
            pd.speed_rad_s,
            pd.kind.name()
        )));
    }
    if pd.coefficients.is_empty() {
        return Err(Error::Argument(format!(
            "branch switching: the period doubling at {} rad/s was interpolated, not located; \
             locate the bifurcations (ContinuationOptions::locate)",
            pd.speed_rad_s
        )));
    }
    let (lo, hi) = (cont.from.min(cont.to), cont.from.max(cont.to));
    if !(lo..=hi).contains(&pd.parameter) {
        return Err(Error::Argument(format!(
            "branch switching: the period doubling at {} rad/s lies outside the speed range {} → {} rad/s",
            pd.parameter, cont.from, cont.to
        )));
    }
    opts.check()?;
    let o2 = doubled_options(opts);
    let speed = pd.parameter;
    let mut prob = Problem::new(Source::Speed(sys), &o2, speed, hi - lo)?;
    let nc = prob.coords.len();
    let want = nc * (2 * opts.harmonics + 1);
    if pd.coefficients.len() != want {
        return Err(Error::Argument(format!(
            "branch switching: the period doubling has {} harmonic coefficients; {} harmonics on {nc} nonlinear coordinates need {want} (the options of its branch)",
            pd.coefficients.len(),
            opts.harmonics
        )));
    }
    let x2 = embed_doubled(&pd.coefficients, nc);
    let odd = odd_indices(o2.harmonics, nc);
    let (phi, defect) = critical_mode(&mut prob, &x2, speed, &odd)?;
    let mut direction = phi;
    direction.push(0.0);
    let mut branch = run(
        Source::Speed(sys),
        &o2,
        cont,
        Some(Start {
            x: x2,
            lambda: speed,
            direction,
            odd,
        }),
    )?;
    branch.warnings.insert(
        0,
        format!(
            "period-{} branch switched from the period doubling at {speed:.6} rad/s (critical mode defect {defect:.1e})",
            o2.subharmonic
        ),
    );
    Ok(branch)
}
