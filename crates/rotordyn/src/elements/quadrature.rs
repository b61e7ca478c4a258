//! Gauss–Legendre quadrature on [0, 1].

/// Six-point Gauss–Legendre abscissae and weights on [0, 1] (exact for degree ≤ 11).
pub fn gauss6() -> [(f64, f64); 6] {
    const X: [f64; 3] = [
        0.238_619_186_083_196_9,
        0.661_209_386_466_264_5,
        0.932_469_514_203_152_0,
    ];
    const W: [f64; 3] = [
        0.467_913_934_572_691_0,
        0.360_761_573_048_138_6,
        0.171_324_492_379_170_3,
    ];
    let mut out = [(0.0, 0.0); 6];
    for i in 0..3 {
        out[2 * i] = (0.5 * (1.0 - X[i]), 0.5 * W[i]);
        out[2 * i + 1] = (0.5 * (1.0 + X[i]), 0.5 * W[i]);
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn integrates_polynomials_exactly() {
        for p in 0..=11 {
            let s: f64 = super::gauss6().iter().map(|(x, w)| w * x.powi(p)).sum();
            assert!((s - 1.0 / (p as f64 + 1.0)).abs() < 1e-14, "degree {p}");
        }
    }
}
