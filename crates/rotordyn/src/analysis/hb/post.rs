//! What is reported per solution: harmonic truncation, aliasing, orbits.

use faer::c64;
use serde::Serialize;

use super::aft::{cos_block, sin_block};
use super::system::OrbitPoint;

/// The orbit of one point over the period.
#[derive(Debug, Clone, Serialize)]
pub struct OrbitSummary {
    /// Node.
    pub node: usize,
    /// Name.
    pub label: String,
    /// Largest distance from the undeflected position over the period, m.
    pub radius_max_m: f64,
    /// (max − min)/2 of x over the period, m.
    pub x_0pk_m: f64,
    /// (max − min)/2 of y over the period, m.
    pub y_0pk_m: f64,
    /// Mean of x (harmonic 0), m.
    pub x_mean_m: f64,
    /// Mean of y, m.
    pub y_mean_m: f64,
    /// Harmonics of x in block layout [a₀, a₁, b₁, …, a_H, b_H] (x = a₀ + Σ a_k cos kωt +
    /// b_k sin kωt, ω = Ω/ν), m.
    #[serde(skip)]
    pub x: Vec<f64>,
    /// Harmonics of y, m.
    #[serde(skip)]
    pub y: Vec<f64>,
}

/// Block-layout harmonics of one coordinate from the complex response harmonics.
pub(crate) fn blocks_of(q: &[Vec<c64>], coord: usize) -> Vec<f64> {
    let h = q.len() - 1;
    let mut out = vec![0.0; 2 * h + 1];
    out[0] = q[0][coord].re;
    for k in 1..=h {
        out[cos_block(k)] = q[k][coord].re;
        out[sin_block(k)] = -q[k][coord].im;
    }
    out
}

/// Value at phase θ of block-layout harmonics.
pub(crate) fn value_at(c: &[f64], theta: f64) -> f64 {
    let h = (c.len() - 1) / 2;
    let (s1, c1) = theta.sin_cos();
    let (mut s, mut co) = (0.0, 1.0);
    let mut v = c[0];
    for k in 1..=h {
        // (cos kθ, sin kθ) by rotation.
        (co, s) = (co * c1 - s * s1, s * c1 + co * s1);
        v += c[cos_block(k)] * co + c[sin_block(k)] * s;
    }
    v
}

/// Orbit summaries of `points` from the response harmonics `q` (k = 0..=H).
pub(crate) fn orbits(q: &[Vec<c64>], points: &[OrbitPoint]) -> Vec<OrbitSummary> {
    let h = q.len() - 1;
    let ns = (16 * h).max(256);
    points
        .iter()
        .map(|p| {
            let (x, y) = (blocks_of(q, p.x), blocks_of(q, p.y));
            let (mut rmax, mut xl, mut xh, mut yl, mut yh) = (
                0.0f64,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            );
            for i in 0..ns {
                let th = 2.0 * std::f64::consts::PI * i as f64 / ns as f64;
                let (a, b) = (value_at(&x, th), value_at(&y, th));
                rmax = rmax.max(a.hypot(b));
                xl = xl.min(a);
                xh = xh.max(a);
                yl = yl.min(b);
                yh = yh.max(b);
            }
            OrbitSummary {
                node: p.node,
                label: p.label.clone(),
                radius_max_m: rmax,
                x_0pk_m: 0.5 * (xh - xl),
                y_0pk_m: 0.5 * (yh - yl),
                x_mean_m: x[0],
                y_mean_m: y[0],
                x,
                y,
            }
        })
        .collect()
}

/// √(energy in the top ν harmonics / total energy) of block-layout harmonics on `nc`
/// coordinates (energy: a₀² + Σ (a_k² + b_k²)/2, the mean square).
pub(crate) fn truncation(x: &[f64], nc: usize, h: usize, nu: usize) -> f64 {
    let (mut top, mut all) = (0.0, 0.0);
    for j in 0..nc {
        all += x[j] * x[j];
        for k in 1..=h {
            let e = 0.5 * (x[cos_block(k) * nc + j].powi(2) + x[sin_block(k) * nc + j].powi(2));
            all += e;
            if k + nu > h {
                top += e;
            }
        }
    }
    if all > 0.0 {
        (top / all).sqrt()
    } else {
        0.0
    }
}
