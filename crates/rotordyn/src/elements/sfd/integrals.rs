//! Closed forms of the short-bearing integrals J(l, m) = ∫ sin^l θ cos^m θ / (1 − ε cos θ)³ dθ
//! over an arbitrary interval, and their derivatives in ε (docs/theory/nonlinear-elements.md).
//!
//! The substitution cos θ = (cos γ + ε)/(1 + ε cos γ) (γ continuous in θ, γ = θ at multiples
//! of π) turns the integrands of J(2,0) and J(0,2) into trigonometric polynomials in γ;
//! J(1,1) has the elementary antiderivative −cos²θ / (2 D²), D = 1 − ε cos θ.

use std::f64::consts::PI;

/// The three integrals [J(2,0), J(1,1), J(0,2)] and their ε-derivatives at fixed limits.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct JIntegrals {
    /// J(2,0), J(1,1), J(0,2).
    pub j: [f64; 3],
    /// ∂J/∂ε at fixed limits, same order.
    pub dj: [f64; 3],
}

/// Antiderivatives [A20, A11, A02] at θ and their partial ε-derivatives at fixed θ.
fn antiderivatives(theta: f64, eps: f64) -> ([f64; 3], [f64; 3]) {
    let (st, ct) = theta.sin_cos();
    antiderivatives_sc(theta, st, ct, eps)
}

/// [`antiderivatives`] with sin θ and cos θ given; γ(θ) = θ + 2 atan(ε sin θ / (1 + β − ε cos θ))
/// is continuous and increasing in θ.
fn antiderivatives_sc(theta: f64, st: f64, ct: f64, eps: f64) -> ([f64; 3], [f64; 3]) {
    let b2 = 1.0 - eps * eps;
    let beta = b2.sqrt();
    let d = 1.0 - eps * ct;
    let g = theta + 2.0 * (eps * st / (1.0 + beta - eps * ct)).atan();
    let (sg, cg) = (beta * st / d, (ct - eps) / d);
    let s2g = 2.0 * sg * cg;
    let g_eps = st / (beta * d);
    let (b3, b5) = (b2 * beta, b2 * b2 * beta);
    let n20 = 0.5 * g - 0.25 * s2g;
    let n02 = g * (0.5 + eps * eps) + 0.25 * s2g + 2.0 * eps * sg;
    let a = [n20 / b3, -ct * ct / (2.0 * d * d), n02 / b5];
    let da = [
        sg * sg * g_eps / b3 + 3.0 * eps * n20 / (b3 * b2),
        -ct * ct * ct / (d * d * d),
        (2.0 * eps * g + 2.0 * sg + g_eps * (cg + eps) * (cg + eps)) / b5
            + 5.0 * eps * n02 / (b5 * b2),
    ];
    (a, da)
}

/// J integrals over (a, b) at eccentricity ratio 0 ≤ ε < 1.
pub fn over_interval(eps: f64, a: f64, b: f64) -> JIntegrals {
    let (aa, da) = antiderivatives(a, eps);
    let (ab, db) = antiderivatives(b, eps);
    JIntegrals {
        j: [ab[0] - aa[0], ab[1] - aa[1], ab[2] - aa[2]],
        dj: [db[0] - da[0], db[1] - da[1], db[2] - da[2]],
    }
}

/// J integrals over the half film (θ0, θ0 + π), given sin θ0 and cos θ0 as well.
pub fn over_half(eps: f64, t0: f64, s0: f64, c0: f64) -> JIntegrals {
    let (aa, da) = antiderivatives_sc(t0, s0, c0, eps);
    let (ab, db) = antiderivatives_sc(t0 + PI, -s0, -c0, eps);
    JIntegrals {
        j: [ab[0] - aa[0], ab[1] - aa[1], ab[2] - aa[2]],
        dj: [db[0] - da[0], db[1] - da[1], db[2] - da[2]],
    }
}

/// J integrals over the full film (0, 2π) (closed forms).
pub fn full_film(eps: f64) -> JIntegrals {
    let b2 = 1.0 - eps * eps;
    let beta = b2.sqrt();
    let (b3, b5) = (b2 * beta, b2 * b2 * beta);
    let p = PI * (1.0 + 2.0 * eps * eps) / b5;
    JIntegrals {
        j: [PI / b3, 0.0, p],
        dj: [
            3.0 * PI * eps / (b3 * b2),
            0.0,
            PI * 4.0 * eps / b5 + 5.0 * eps * p / b2,
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Composite Gauss–Legendre (5 points, n panels) of the J integrands over (a, b).
    fn quad(eps: f64, a: f64, b: f64, l: i32, m: i32) -> f64 {
        let x = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        let w = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let n = 4000;
        let h = (b - a) / n as f64;
        let mut s = 0.0;
        for k in 0..n {
            let c = a + (k as f64 + 0.5) * h;
            for i in 0..5 {
                let t = c + 0.5 * h * x[i];
                s += w[i] * 0.5 * h * t.sin().powi(l) * t.cos().powi(m)
                    / (1.0 - eps * t.cos()).powi(3);
            }
        }
        s
    }

    #[test]
    fn intervals_match_quadrature() {
        // 4000 five-point Gauss panels: quadrature error far below 1e-10 for ε ≤ 0.9.
        for &(eps, a, b) in &[
            (0.0, 0.3, 2.0),
            (0.3, -1.0, 2.1416),
            (0.7, 2.5, 2.5 + PI),
            (0.9, -3.0, 0.1416),
            (0.5, 0.0, 2.0 * PI),
            (0.95, 1.0, 1.0 + 2.0 * PI),
        ] {
            let j = over_interval(eps, a, b);
            for (k, (l, m)) in [(2, 0), (1, 1), (0, 2)].into_iter().enumerate() {
                let q = quad(eps, a, b, l, m);
                assert!(
                    (j.j[k] - q).abs() < 1e-9 * (1.0 + q.abs()),
                    "eps {eps} ({a},{b}) J({l},{m}) = {} vs {q}",
                    j.j[k]
                );
                let h = 1e-6;
                let fd = (over_interval(eps + h, a, b).j[k] - over_interval(eps - h, a, b).j[k])
                    / (2.0 * h);
                assert!(
                    (j.dj[k] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "eps {eps} dJ({l},{m}) = {} vs {fd}",
                    j.dj[k]
                );
            }
        }
    }

    #[test]
    fn full_film_equals_interval_and_half_film_closed_forms() {
        for &eps in &[0.0, 0.2, 0.6, 0.9] {
            let f = full_film(eps);
            let i = over_interval(eps, -0.7, -0.7 + 2.0 * PI);
            let b2: f64 = 1.0 - eps * eps;
            let h = over_interval(eps, 0.0, PI);
            // REFERENCES §4 closed forms over (0, π).
            let want = [
                PI / (2.0 * b2.powf(1.5)),
                2.0 * eps / (b2 * b2),
                PI * (1.0 + 2.0 * eps * eps) / (2.0 * b2.powf(2.5)),
            ];
            let t0 = 2.3;
            let (h1, h2) = (
                over_interval(eps, t0, t0 + PI),
                over_half(eps, t0, t0.sin(), t0.cos()),
            );
            for k in 0..3 {
                assert!((h1.j[k] - h2.j[k]).abs() < 1e-12 * (1.0 + h1.j[k].abs()));
                assert!((h1.dj[k] - h2.dj[k]).abs() < 1e-11 * (1.0 + h1.dj[k].abs()));
                assert!((f.j[k] - i.j[k]).abs() < 1e-12 * (1.0 + f.j[k].abs()));
                assert!((f.dj[k] - i.dj[k]).abs() < 1e-11 * (1.0 + f.dj[k].abs()));
                assert!((h.j[k] - want[k]).abs() < 1e-12 * (1.0 + want[k]));
            }
        }
    }
}
