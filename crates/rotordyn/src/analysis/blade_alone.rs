//! Natural frequencies of a clamped rotating blade on its own, and their fan (Campbell) plot.
//!
//! At spin speed Ω the undamped clamped blade obeys [K_b + Ω²(K_G − M_s)] q = ω² M_b q: a
//! symmetric generalized eigenproblem, solved in the inverted, shifted form
//! L⁻¹ M_b L⁻ᵀ y = y/(ω² + Ω²) with K_b + Ω²(K_G − M_s) + Ω²M_b = L Lᵀ.

use faer::{Mat, Side};
use serde::Serialize;

use crate::elements::blade::{
    blade_matrices, staggered_blade_matrices, BladeDof, BladeGeometry, BladeMatrices, Direction,
};
use crate::error::{Error, Result};

/// Modes of the clamped blade at one speed.
#[derive(Debug, Clone, Serialize)]
pub struct BladeModes {
    /// Spin speed Ω, rad/s.
    pub speed_rad_s: f64,
    /// Bending direction (`InPlane` for a staggered blade).
    pub direction: Direction,
    /// Stagger angle β of a blade bending in both directions, rad (`None`: one direction).
    pub stagger: Option<f64>,
    /// Eigenvalues ω², rad²/s², ascending; a negative one is a static divergence.
    pub omega_squared: Vec<f64>,
    /// Natural frequencies in the rotating frame, rad/s: √ω², or −√−ω² for a divergent mode.
    pub frequencies_rad_s: Vec<f64>,
    /// Deflection at the nodes (root first, 0 there) in the bending direction (in-plane u
    /// for a staggered blade), scaled to a largest deflection of 1 and a positive tip value.
    pub shapes: Vec<Vec<f64>>,
    /// Out-of-plane deflection w of a staggered blade, same scale (empty for one direction).
    pub shapes_out_of_plane: Vec<Vec<f64>>,
    /// Radial positions of the nodes from the root, m.
    pub x_m: Vec<f64>,
}

/// Fan (Campbell) diagram of the clamped blade.
#[derive(Debug, Clone, Serialize)]
pub struct BladeFanResult {
    /// Bending direction (`InPlane` for a staggered blade).
    pub direction: Direction,
    /// Stagger angle β of a blade bending in both directions, rad (`None`: one direction).
    pub stagger: Option<f64>,
    /// Spin speeds, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// `frequencies_rad_s[mode][i]` at speed i, rotating frame, rad/s (negative: divergent).
    pub frequencies_rad_s: Vec<Vec<f64>>,
}

/// The lowest `n_modes` modes of the clamped blade described by matrices `mats` at `speed` rad/s.
pub fn clamped_modes(mats: &BladeMatrices, speed: f64, n_modes: usize) -> Result<BladeModes> {
    if !speed.is_finite() {
        return Err(Error::Argument(format!(
            "blade modes: speed = {speed}: must be a finite number (rad/s)"
        )));
    }
    let m = mats.clamp_root(&mats.m);
    // A = K_b + Ω²(K_G − M_s) + Ω²M = K_b + Ω²K_G + Ω²(M − M_s) is positive definite for the
    // clamped blade (M_s is part of M), so M q = μ A q with μ = 1/(ω² + Ω²) puts the lowest
    // modes at the largest, most accurate μ even when softening makes ω² negative.
    let shift = speed * speed;
    let ke = mats.stiffness_at(speed);
    let a = mats.clamp_root(&Mat::from_fn(ke.nrows(), ke.ncols(), |i, j| {
        0.5 * (ke[(i, j)] + ke[(j, i)]) + shift * mats.m[(i, j)]
    }));
    let n = m.nrows();
    let llt = a.llt(Side::Lower).map_err(|_| {
        Error::Numerical("blade modes: shifted stiffness is not positive definite".into())
    })?;
    let l = llt.L().to_owned();
    // W = L⁻¹ M L⁻ᵀ: solve L Z = M, then L Wᵀ = Zᵀ (M symmetric).
    let mut z = m.clone();
    l.as_ref().solve_lower_triangular_in_place(z.as_mut());
    let mut w = z.transpose().to_owned();
    l.as_ref().solve_lower_triangular_in_place(w.as_mut());
    let w = Mat::from_fn(n, n, |i, j| 0.5 * (w[(i, j)] + w[(j, i)]));
    let evd = w
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| Error::Numerical(format!("blade modes: {e:?}")))?;
    let s = evd.S().column_vector();
    let u = evd.U();
    // Largest μ first; μ ≤ 0 only from round-off on the stiffest modes: dropped.
    let mut order: Vec<usize> = (0..n).filter(|&j| s[j] > 0.0).collect();
    order.sort_by(|&a, &b| s[b].total_cmp(&s[a]));
    let lt = l.transpose().to_owned();
    let (mut omega_squared, mut freqs, mut shapes, mut shapes_w) = (vec![], vec![], vec![], vec![]);
    let nd = mats.node_dofs.len();
    let slot = |d: BladeDof| mats.node_dofs.iter().position(|&x| x == d);
    // Slot 0 of a node is the bending direction's translation (u for staggered blades).
    let second = if mats.stagger.is_some() {
        slot(BladeDof::W)
    } else {
        None
    };
    for &j in order.iter().take(n_modes) {
        let lam = 1.0 / s[j] - shift;
        omega_squared.push(lam);
        freqs.push(lam.signum() * lam.abs().sqrt());
        let mut y = Mat::<f64>::from_fn(n, 1, |i, _| u[(i, j)]);
        lt.as_ref().solve_upper_triangular_in_place(y.as_mut());
        let pick = |s: usize| -> Vec<f64> {
            std::iter::once(0.0)
                .chain((s..n).step_by(nd).map(|i| y[(i, 0)]))
                .collect()
        };
        let mut wv = pick(0);
        let mut ww = second.map(pick).unwrap_or_default();
        let big = wv.iter().chain(&ww).fold(0.0_f64, |a, v| a.max(v.abs()));
        // Sign: the larger tip deflection positive.
        let tu = *wv.last().unwrap_or(&1.0);
        let tw = ww.last().copied().unwrap_or(0.0);
        let tip = if tw.abs() > tu.abs() { tw } else { tu };
        let sign = if tip < 0.0 { -1.0 } else { 1.0 };
        let scale = if big > 0.0 { sign / big } else { 1.0 };
        wv.iter_mut().chain(ww.iter_mut()).for_each(|v| *v *= scale);
        shapes.push(wv);
        if second.is_some() {
            shapes_w.push(ww);
        }
    }
    Ok(BladeModes {
        speed_rad_s: speed,
        direction: mats.direction,
        stagger: mats.stagger,
        omega_squared,
        frequencies_rad_s: freqs,
        shapes,
        shapes_out_of_plane: shapes_w,
        x_m: mats.x.clone(),
    })
}

/// The lowest `n_modes` modes of the clamped blade `geo` bending in `dir` at `speed` rad/s.
pub fn blade_modes(
    geo: &BladeGeometry,
    dir: Direction,
    speed: f64,
    n_modes: usize,
) -> Result<BladeModes> {
    clamped_modes(&blade_matrices(geo, dir)?, speed, n_modes)
}

/// The lowest `n_modes` modes of the clamped staggered blade `geo` (stagger `stagger` rad,
/// bending in and out of the plane of rotation) at `speed` rad/s.
pub fn staggered_modes(
    geo: &BladeGeometry,
    stagger: f64,
    speed: f64,
    n_modes: usize,
) -> Result<BladeModes> {
    clamped_modes(&staggered_blade_matrices(geo, stagger)?, speed, n_modes)
}

/// Fan diagram: the lowest `n_modes` frequencies of the clamped blade at each of `speeds` (rad/s).
pub fn blade_fan(
    geo: &BladeGeometry,
    dir: Direction,
    speeds: &[f64],
    n_modes: usize,
) -> Result<BladeFanResult> {
    check_fan_request(speeds, n_modes)?;
    fan_of(&blade_matrices(geo, dir)?, speeds, n_modes)
}

/// Fan diagram of the clamped staggered blade `geo` (stagger `stagger` rad, bending in and
/// out of the plane of rotation) at each of `speeds` (rad/s).
pub fn blade_fan_staggered(
    geo: &BladeGeometry,
    stagger: f64,
    speeds: &[f64],
    n_modes: usize,
) -> Result<BladeFanResult> {
    check_fan_request(speeds, n_modes)?;
    fan_of(&staggered_blade_matrices(geo, stagger)?, speeds, n_modes)
}

fn check_fan_request(speeds: &[f64], n_modes: usize) -> Result<()> {
    if n_modes == 0 {
        return Err(Error::Argument(
            "blade fan: modes = 0: ask for at least one mode".into(),
        ));
    }
    if speeds.is_empty() {
        return Err(Error::Argument(
            "blade fan: no speeds given: give at least one".into(),
        ));
    }
    Ok(())
}

fn fan_of(mats: &BladeMatrices, speeds: &[f64], n_modes: usize) -> Result<BladeFanResult> {
    use rayon::prelude::*;
    let per: Vec<Vec<f64>> = speeds
        .par_iter()
        .map(|&s| clamped_modes(mats, s, n_modes).map(|r| r.frequencies_rad_s))
        .collect::<Result<_>>()?;
    let nm = per.iter().map(Vec::len).min().unwrap_or(0);
    Ok(BladeFanResult {
        direction: mats.direction,
        stagger: mats.stagger,
        speeds_rad_s: speeds.to_vec(),
        frequencies_rad_s: (0..nm)
            .map(|m| per.iter().map(|v| v[m]).collect())
            .collect(),
    })
}
