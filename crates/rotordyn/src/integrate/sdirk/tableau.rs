//! Butcher tableaus of the L-stable, stiffly accurate 4(3) (E)SDIRK pairs of [`super::sdirk`].

/// Most stages of a tableau.
pub(super) const MAX_STAGES: usize = 6;

/// Which (E)SDIRK pair [`super::sdirk`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SdirkScheme {
    /// Kennedy & Carpenter's ESDIRK4(3)6L[2]SA (NASA/TM-2016-219173, Table 16): explicit
    /// first stage, five implicit stages, γ = 1/4, stage order 2, L-stable main and
    /// embedded methods.
    #[default]
    Esdirk436,
    /// Hairer & Wanner's SDIRK4 (Solving ODEs II, Table IV.6.5, γ = 1/4): five implicit
    /// stages, stage order 1.
    HairerWanner,
}

/// A diagonally implicit Runge–Kutta tableau with an embedded solution.
#[derive(Debug, Clone)]
pub(super) struct Tableau {
    /// Number of stages.
    pub s: usize,
    /// a_ij, row-major, lower triangular with a_ii = γ (a_11 = 0 if `explicit_first`).
    pub a: [[f64; MAX_STAGES]; MAX_STAGES],
    /// Weights of the order-4 solution (the last row of `a`: stiffly accurate).
    pub b: [f64; MAX_STAGES],
    /// Weights of the embedded order-3 solution.
    pub bhat: [f64; MAX_STAGES],
    /// Nodes c_i = Σ_j a_ij.
    pub c: [f64; MAX_STAGES],
    /// Diagonal coefficient γ.
    pub gamma: f64,
    /// The first stage is explicit (c_1 = 0: the acceleration at the step start).
    pub explicit_first: bool,
}

impl Tableau {
    /// The tableau of `scheme`.
    pub fn of(scheme: SdirkScheme) -> Tableau {
        match scheme {
            SdirkScheme::Esdirk436 => esdirk436(),
            SdirkScheme::HairerWanner => hairer_wanner(),
        }
    }
}

/// Completes a tableau from its strictly lower part, γ and the weights: diagonal, nodes as
/// row sums.
fn complete(s: usize, lower: &[&[f64]], gamma: f64, bhat: &[f64], explicit_first: bool) -> Tableau {
    let mut a = [[0.0; MAX_STAGES]; MAX_STAGES];
    let mut c = [0.0; MAX_STAGES];
    for i in 0..s {
        for (j, &x) in lower[i].iter().enumerate() {
            a[i][j] = x;
        }
        a[i][i] = if i == 0 && explicit_first { 0.0 } else { gamma };
        c[i] = a[i][..=i].iter().sum();
    }
    let mut b = [0.0; MAX_STAGES];
    b[..s].copy_from_slice(&a[s - 1][..s]);
    let mut bh = [0.0; MAX_STAGES];
    bh[..s].copy_from_slice(bhat);
    Tableau {
        s,
        a,
        b,
        bhat: bh,
        c,
        gamma,
        explicit_first,
    }
}

/// ESDIRK4(3)6L[2]SA: coefficients as closed forms in √2 and rationals from Kennedy &
/// Carpenter (2016), Table 16; a_i1 and b_1 from the row sums c_i and Σ b = 1.
fn esdirk436() -> Tableau {
    let r2 = std::f64::consts::SQRT_2;
    let g = 0.25;
    let c = [0.0, 0.5, (2.0 - r2) / 4.0, 5.0 / 8.0, 26.0 / 25.0, 1.0];
    let a32 = (1.0 - r2) / 8.0;
    let a31 = c[2] - a32 - g;
    let a43 = 7.0 * (1.0 + r2) / 32.0;
    let a42 = (5.0 - 7.0 * r2) / 64.0;
    let a41 = c[3] - a42 - a43 - g;
    let a54 = 166.0 * (-97.0 + 376.0 * r2) / 109_375.0;
    let a53 = (506_605.0 + 132_109.0 * r2) / 437_500.0;
    let a52 = (-13_796.0 - 54_539.0 * r2) / 125_000.0;
    let a51 = c[4] - a52 - a53 - a54 - g;
    let b5 = -15_625.0 * (97.0 + 376.0 * r2) / 90_749_876.0;
    let b4 = -16.0 * (-22_922.0 + 3_525.0 * r2) / 571_953.0;
    let b3 = 47.0 * (-267.0 + 1_783.0 * r2) / 273_343.0;
    let b2 = (1_181.0 - 987.0 * r2) / 13_782.0;
    let b1 = 1.0 - b2 - b3 - b4 - b5 - g;
    let bh2 = -480_923_228_411.0 / 4_982_971_448_372.0;
    let bh3 = 6_709_447_293_961.0 / 12_833_189_095_359.0;
    let bh4 = 3_513_175_791_894.0 / 6_748_737_351_361.0;
    let bh5 = -498_863_281_070.0 / 6_042_575_550_617.0;
    let bh6 = 2_077_005_547_802.0 / 8_945_017_530_137.0;
    let bh1 = 1.0 - bh2 - bh3 - bh4 - bh5 - bh6;
    complete(
        6,
        &[
            &[],
            &[g],
            &[a31, a32],
            &[a41, a42, a43],
            &[a51, a52, a53, a54],
            &[b1, b2, b3, b4, b5],
        ],
        g,
        &[bh1, bh2, bh3, bh4, bh5, bh6],
        true,
    )
}

/// SDIRK4 of Hairer & Wanner, Solving ODEs II, Table IV.6.5 (γ = 1/4).
fn hairer_wanner() -> Tableau {
    complete(
        5,
        &[
            &[],
            &[1.0 / 2.0],
            &[17.0 / 50.0, -1.0 / 25.0],
            &[371.0 / 1360.0, -137.0 / 2720.0, 15.0 / 544.0],
            &[25.0 / 24.0, -49.0 / 48.0, 125.0 / 16.0, -85.0 / 12.0],
        ],
        0.25,
        &[59.0 / 48.0, -17.0 / 96.0, 225.0 / 32.0, -85.0 / 12.0, 0.0],
        false,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Residuals of the order conditions up to order `p` for weights `w` (the 1, 1, 2, 4
    /// trees of orders 1–4): Σw = 1, Σw c = 1/2, Σw c² = 1/3, Σw (Ac) = 1/6, Σw c³ = 1/4,
    /// Σw c (Ac) = 1/8, Σw (Ac²) = 1/12, Σw (A A c) = 1/24.
    fn order_residuals(t: &Tableau, w: &[f64], p: usize) -> Vec<f64> {
        let s = t.s;
        let dot = |x: &[f64]| (0..s).map(|i| w[i] * x[i]).sum::<f64>();
        let amul = |x: &[f64]| -> Vec<f64> {
            (0..s)
                .map(|i| (0..s).map(|j| t.a[i][j] * x[j]).sum())
                .collect()
        };
        let c: Vec<f64> = t.c[..s].to_vec();
        let c2: Vec<f64> = c.iter().map(|x| x * x).collect();
        let c3: Vec<f64> = c.iter().map(|x| x * x * x).collect();
        let ac = amul(&c);
        let cac: Vec<f64> = c.iter().zip(&ac).map(|(x, y)| x * y).collect();
        let ac2 = amul(&c2);
        let aac = amul(&ac);
        let all = [
            (1, dot(&vec![1.0; s]) - 1.0),
            (2, dot(&c) - 0.5),
            (3, dot(&c2) - 1.0 / 3.0),
            (3, dot(&ac) - 1.0 / 6.0),
            (4, dot(&c3) - 0.25),
            (4, dot(&cac) - 0.125),
            (4, dot(&ac2) - 1.0 / 12.0),
            (4, dot(&aac) - 1.0 / 24.0),
        ];
        all.iter().filter(|(o, _)| *o <= p).map(|x| x.1).collect()
    }

    /// R(z) = 1 + z bᵀ(I − zA)⁻¹𝟙 by forward substitution (A lower triangular).
    fn stability(t: &Tableau, w: &[f64], z: f64) -> f64 {
        let mut k = [0.0; MAX_STAGES];
        for i in 0..t.s {
            let acc: f64 = 1.0 + (0..i).map(|j| z * t.a[i][j] * k[j]).sum::<f64>();
            k[i] = acc / (1.0 - z * t.a[i][i]);
        }
        1.0 + z * (0..t.s).map(|i| w[i] * k[i]).sum::<f64>()
    }

    #[test]
    fn tableaus_satisfy_the_order_conditions() {
        // Order 4 for b, order 3 for b̂ (and b̂ is not order 4, so the estimate is real).
        // The coefficients are double-precision closed forms or 13-digit rationals, so
        // the residuals are round-off: 1e-12 leaves margin for the 13-digit ones.
        for scheme in [SdirkScheme::Esdirk436, SdirkScheme::HairerWanner] {
            let t = Tableau::of(scheme);
            for (k, r) in order_residuals(&t, &t.b, 4).iter().enumerate() {
                assert!(r.abs() < 1e-12, "{scheme:?}: b condition {k}: {r:e}");
            }
            for (k, r) in order_residuals(&t, &t.bhat, 3).iter().enumerate() {
                assert!(r.abs() < 1e-12, "{scheme:?}: b̂ condition {k}: {r:e}");
            }
            let worst4 = order_residuals(&t, &t.bhat, 4)
                .iter()
                .fold(0.0f64, |m, r| m.max(r.abs()));
            assert!(worst4 > 1e-4, "{scheme:?}: embedded method is order 4");
            // Stiffly accurate: b is the last row, c_s = 1.
            assert_eq!(&t.b[..t.s], &t.a[t.s - 1][..t.s]);
            assert!((t.c[t.s - 1] - 1.0).abs() < 1e-15);
        }
    }

    #[test]
    fn main_method_is_l_stable() {
        // |R(z)| ≤ 1 on the negative real axis and R(z) → 0 as z → −∞ (like C/z): checked
        // at z = −1e6 and −1e8, where round-off in R (cancellation in 1 + z bᵀk) is
        // ~|z|·1e-16, far below the bounds C/|z| with C ≤ 100.
        for scheme in [SdirkScheme::Esdirk436, SdirkScheme::HairerWanner] {
            let t = Tableau::of(scheme);
            for k in 0..200 {
                let z = -(10f64).powf(-3.0 + k as f64 * 0.05);
                let r = stability(&t, &t.b, z);
                assert!(r.abs() <= 1.0 + 1e-14, "{scheme:?}: |R({z})| = {r}");
            }
            for z in [-1e6, -1e8] {
                let r = stability(&t, &t.b, z);
                assert!(r.abs() < 100.0 / -z, "{scheme:?}: R({z}) = {r:e}");
            }
        }
    }
}
