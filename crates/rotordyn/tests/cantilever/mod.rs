//! Closed forms of the uniform Euler–Bernoulli cantilever shared by the blade tests.

/// Southwell coefficient dω̄²/dT² at T = 0 of the uniform Euler–Bernoulli cantilever's mode
/// with root `beta` of cos β cosh β = −1, hub ratio `delta`, from its analytic shape:
/// ∫[δ(1 − ξ) + (1 − ξ²)/2] φ'² dξ / ∫φ² dξ.
pub fn southwell_analytic(beta: f64, delta: f64) -> f64 {
    let sigma = (beta.cosh() + beta.cos()) / (beta.sinh() + beta.sin());
    let phi = |x: f64| {
        let b = beta * x;
        b.cosh() - b.cos() - sigma * (b.sinh() - b.sin())
    };
    let dphi = |x: f64| {
        let b = beta * x;
        beta * (b.sinh() + b.sin() - sigma * (b.cosh() - b.cos()))
    };
    // Composite Simpson, 4000 panels: error ~1e-14 for these smooth integrands.
    let n = 4000;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..=n {
        let x = i as f64 / n as f64;
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        num += w * (delta * (1.0 - x) + 0.5 * (1.0 - x * x)) * dphi(x).powi(2);
        den += w * phi(x).powi(2);
    }
    num / den
}
