//! Bessel functions J_n, Y_n, I_n, K_n of integer order and real argument from their power
//! series (Abramowitz & Stegun 9.1.10, 9.1.11, 9.6.10, 9.6.11), for the Kirchhoff reference
//! solution of annular plates (arguments below ~15, where the series keep ~1e-10).

const EULER: f64 = 0.577_215_664_901_532_9;

fn factorial(k: usize) -> f64 {
    (1..=k).map(|i| i as f64).product()
}

/// Harmonic number H_k = 1 + 1/2 + … + 1/k (ψ(k + 1) = H_k − γ).
fn harmonic(k: usize) -> f64 {
    (1..=k).map(|i| 1.0 / i as f64).sum()
}

/// Σ_k s^k (x/2)^{2k+n} / (k! (n+k)!) with s = −1 (J) or +1 (I).
fn regular(n: usize, x: f64, s: f64) -> f64 {
    let q = 0.25 * x * x;
    let mut term = (0.5 * x).powi(n as i32) / factorial(n);
    let mut sum = term;
    for k in 1..200 {
        term *= s * q / (k as f64 * (n + k) as f64);
        sum += term;
        if term.abs() < 1e-18 * sum.abs() {
            break;
        }
    }
    sum
}

/// The ψ-series of Y_n and K_n: Σ_k s^k (H_k + H_{n+k} − 2γ) (x/2)^{2k+n} / (k! (n+k)!).
fn digamma_series(n: usize, x: f64, s: f64) -> f64 {
    let q = 0.25 * x * x;
    let mut term = (0.5 * x).powi(n as i32) / factorial(n);
    let mut sum = term * (harmonic(0) + harmonic(n) - 2.0 * EULER);
    for k in 1..200 {
        term *= s * q / (k as f64 * (n + k) as f64);
        let add = term * (harmonic(k) + harmonic(n + k) - 2.0 * EULER);
        sum += add;
        if add.abs() < 1e-18 * sum.abs() && k > 5 {
            break;
        }
    }
    sum
}

/// The finite sum Σ_{k<n} (n−k−1)!/k! (x/2)^{2k−n} (times s^k).
fn finite(n: usize, x: f64, s: f64) -> f64 {
    (0..n)
        .map(|k| {
            s.powi(k as i32) * factorial(n - k - 1) / factorial(k)
                * (0.5 * x).powi(2 * k as i32 - n as i32)
        })
        .sum()
}

/// Bessel function of the first kind J_n(x).
pub fn j(n: usize, x: f64) -> f64 {
    regular(n, x, -1.0)
}

/// Bessel function of the second kind Y_n(x), x > 0.
pub fn y(n: usize, x: f64) -> f64 {
    let pi = std::f64::consts::PI;
    2.0 / pi * j(n, x) * (0.5 * x).ln() - finite(n, x, 1.0) / pi - digamma_series(n, x, -1.0) / pi
}

/// Modified Bessel function of the first kind I_n(x).
pub fn i(n: usize, x: f64) -> f64 {
    regular(n, x, 1.0)
}

/// Modified Bessel function of the second kind K_n(x), x > 0.
pub fn k(n: usize, x: f64) -> f64 {
    let sign = if n.is_multiple_of(2) { 1.0 } else { -1.0 };
    -sign * (0.5 * x).ln() * i(n, x)
        + 0.5 * finite(n, x, -1.0)
        + sign * 0.5 * digamma_series(n, x, 1.0)
}

/// d/dx of the four kinds: (J, Y, I, K) → values and derivatives at x for order n.
pub fn with_derivatives(n: usize, x: f64) -> [(f64, f64); 4] {
    let nf = n as f64;
    let lower = |f: &dyn Fn(usize, f64) -> f64, sign_neg1: f64| {
        if n == 0 {
            sign_neg1 * f(1, x)
        } else {
            f(n - 1, x)
        }
    };
    let (jn, yn, in_, kn) = (j(n, x), y(n, x), i(n, x), k(n, x));
    [
        (jn, lower(&j, -1.0) - nf / x * jn),
        (yn, lower(&y, -1.0) - nf / x * yn),
        (in_, lower(&i, 1.0) - nf / x * in_),
        (kn, -lower(&k, 1.0) - nf / x * kn),
    ]
}
