//! Dense output and vector helpers of [`super::sdirk`].

/// Quintic Hermite interpolation at θ ∈ [0, 1] of a step of size `h` from (q, v, a) at
/// both ends: q to O(h⁶), v (its derivative) to O(h⁵).
pub(super) fn hermite5(
    th: f64,
    h: f64,
    (q0, v0, a0): (&[f64], &[f64], &[f64]),
    (q1, v1, a1): (&[f64], &[f64], &[f64]),
    qo: &mut [f64],
    vo: &mut [f64],
) {
    let (t2, t3) = (th * th, th * th * th);
    let (t4, t5) = (t3 * th, t3 * t2);
    // Basis for q0, h v0, h² a0, q1, h v1, h² a1 and their θ-derivatives.
    let p = [
        1.0 - 10.0 * t3 + 15.0 * t4 - 6.0 * t5,
        th - 6.0 * t3 + 8.0 * t4 - 3.0 * t5,
        0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5,
        10.0 * t3 - 15.0 * t4 + 6.0 * t5,
        -4.0 * t3 + 7.0 * t4 - 3.0 * t5,
        0.5 * t3 - t4 + 0.5 * t5,
    ];
    let dp = [
        -30.0 * t2 + 60.0 * t3 - 30.0 * t4,
        1.0 - 18.0 * t2 + 32.0 * t3 - 15.0 * t4,
        th - 4.5 * t2 + 6.0 * t3 - 2.5 * t4,
        30.0 * t2 - 60.0 * t3 + 30.0 * t4,
        -12.0 * t2 + 28.0 * t3 - 15.0 * t4,
        1.5 * t2 - 4.0 * t3 + 2.5 * t4,
    ];
    let h2 = h * h;
    for k in 0..qo.len() {
        qo[k] = p[0] * q0[k]
            + p[1] * h * v0[k]
            + p[2] * h2 * a0[k]
            + p[3] * q1[k]
            + p[4] * h * v1[k]
            + p[5] * h2 * a1[k];
        vo[k] = (dp[0] * q0[k] + dp[3] * q1[k]) / h
            + dp[1] * v0[k]
            + dp[2] * h * a0[k]
            + dp[4] * v1[k]
            + dp[5] * h * a1[k];
    }
}

/// y += c x.
pub(super) fn axpy(c: f64, x: &[f64], y: &mut [f64]) {
    if c != 0.0 {
        for (yi, &xi) in y.iter_mut().zip(x) {
            *yi += c * xi;
        }
    }
}
