//! Alternating frequency–time evaluation of the nonlinear forces and of their Jacobians.
//!
//! A coordinate's harmonics are stored as 2H+1 real numbers in *blocks*: block 0 the mean
//! a₀, block 2k−1 the cosine a_k and block 2k the sine b_k of harmonic k, so
//! q(θ) = a₀ + Σ_k a_k cos kθ + b_k sin kθ with θ = ω t. The inverse real FFT gives q and
//! q̇ = ω dq/dθ at N equally spaced θ_n; the elements are evaluated there; the forward real
//! FFT gives the force harmonics. The Jacobian of the force harmonics with respect to the
//! displacement harmonics is the Galerkin matrix of the sampled ∂f/∂q (and of ∂f/∂q̇ times
//! the derivative operator), built from the first 2H discrete Fourier coefficients
//! C_m − i S_m of each sampled Jacobian entry (docs/theory/harmonic-balance.md): exact for
//! the discrete residual, whatever N.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};

/// Block of the cosine of harmonic k ≥ 1.
#[inline]
pub(crate) fn cos_block(k: usize) -> usize {
    2 * k - 1
}

/// Block of the sine of harmonic k ≥ 1.
#[inline]
pub(crate) fn sin_block(k: usize) -> usize {
    2 * k
}

/// Harmonic of a block.
#[inline]
pub(crate) fn harmonic_of(block: usize) -> usize {
    block.div_ceil(2)
}

/// FFT plans and buffers for N samples and H harmonics.
pub(crate) struct Aft {
    /// Samples per period.
    pub n: usize,
    /// Harmonics.
    pub h: usize,
    fwd: Arc<dyn RealToComplex<f64>>,
    inv: Arc<dyn ComplexToReal<f64>>,
    time: Vec<f64>,
    spec: Vec<Complex<f64>>,
    scratch_f: Vec<Complex<f64>>,
    scratch_i: Vec<Complex<f64>>,
}

impl std::fmt::Debug for Aft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Aft {{ n: {}, h: {} }}", self.n, self.h)
    }
}

impl Aft {
    /// Plans for `n` ≥ 2H+1 samples.
    pub fn new(n: usize, h: usize) -> Aft {
        assert!(n > 2 * h, "AFT: {n} samples for {h} harmonics");
        let mut planner = RealFftPlanner::<f64>::new();
        let fwd = planner.plan_fft_forward(n);
        let inv = planner.plan_fft_inverse(n);
        Aft {
            n,
            h,
            time: vec![0.0; n],
            spec: vec![Complex::new(0.0, 0.0); n / 2 + 1],
            scratch_f: fwd.make_scratch_vec(),
            scratch_i: inv.make_scratch_vec(),
            fwd,
            inv,
        }
    }

    /// Samples of q (`deriv` = None) or of ω dq/dθ (`deriv` = Some(ω)) from a coordinate's
    /// 2H+1 harmonic values `coef(block)`, written into `out` (N values).
    pub fn synthesize(&mut self, coef: impl Fn(usize) -> f64, deriv: Option<f64>, out: &mut [f64]) {
        self.spec.fill(Complex::new(0.0, 0.0));
        match deriv {
            None => self.spec[0] = Complex::new(coef(0), 0.0),
            Some(w) => {
                for k in 1..=self.h {
                    // d/dθ of (a − i b)/2 e^{ikθ}: i k (a − i b)/2.
                    let (a, b) = (coef(cos_block(k)), coef(sin_block(k)));
                    let kw = k as f64 * w;
                    self.spec[k] = Complex::new(0.5 * kw * b, 0.5 * kw * a);
                }
            }
        }
        if deriv.is_none() {
            for k in 1..=self.h {
                self.spec[k] = Complex::new(0.5 * coef(cos_block(k)), -0.5 * coef(sin_block(k)));
            }
        }
        self.inv
            .process_with_scratch(&mut self.spec, out, &mut self.scratch_i)
            .expect("inverse real FFT of matching lengths");
    }

    /// The 2H+1 harmonic values of N samples (`samples` is left unchanged), added into
    /// `add(block, value)`.
    pub fn analyze(&mut self, samples: &[f64], mut add: impl FnMut(usize, f64)) {
        self.time.copy_from_slice(samples);
        self.fwd
            .process_with_scratch(&mut self.time, &mut self.spec, &mut self.scratch_f)
            .expect("forward real FFT of matching lengths");
        let n = self.n as f64;
        add(0, self.spec[0].re / n);
        for k in 1..=self.h {
            add(cos_block(k), 2.0 * self.spec[k].re / n);
            add(sin_block(k), -2.0 * self.spec[k].im / n);
        }
    }

    /// Discrete Fourier coefficients (C_m, S_m) = (1/N) Σ_n x_n (cos mθ_n, sin mθ_n) for
    /// m = 0..=2H (aliased through the DFT's periodicity when 2H ≥ N/2), into `cs`.
    pub fn galerkin_coefficients(&mut self, samples: &[f64], cs: &mut Vec<(f64, f64)>) {
        self.time.copy_from_slice(samples);
        self.fwd
            .process_with_scratch(&mut self.time, &mut self.spec, &mut self.scratch_f)
            .expect("forward real FFT of matching lengths");
        let n = self.n;
        let nf = n as f64;
        cs.clear();
        for m in 0..=2 * self.h {
            let r = m % n;
            let x = if r <= n / 2 {
                self.spec[r]
            } else {
                self.spec[n - r].conj()
            };
            cs.push((x.re / nf, -x.im / nf));
        }
    }
}

/// The (2H+1)² Galerkin matrix G[a][b] = ∂(harmonic a of J·q)/∂(harmonic b of q) of a sampled
/// scalar J(θ) with coefficients `cs` from [`Aft::galerkin_coefficients`]; calls
/// `put(a, b, value)` for every entry.
pub(crate) fn galerkin_block(h: usize, cs: &[(f64, f64)], mut put: impl FnMut(usize, usize, f64)) {
    let c = |m: usize| cs[m].0;
    // S_{−m} = −S_m.
    let s = |m: isize| {
        if m >= 0 {
            cs[m as usize].1
        } else {
            -cs[(-m) as usize].1
        }
    };
    put(0, 0, c(0));
    for l in 1..=h {
        put(0, cos_block(l), c(l));
        put(0, sin_block(l), s(l as isize));
    }
    for k in 1..=h {
        put(cos_block(k), 0, 2.0 * c(k));
        put(sin_block(k), 0, 2.0 * s(k as isize));
        for l in 1..=h {
            let d = k.abs_diff(l);
            let (ki, li) = (k as isize, l as isize);
            put(cos_block(k), cos_block(l), c(d) + c(k + l));
            put(cos_block(k), sin_block(l), s(ki + li) + s(li - ki));
            put(sin_block(k), cos_block(l), s(ki + li) + s(ki - li));
            put(sin_block(k), sin_block(l), c(d) - c(k + l));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_derivative() {
        let (n, h) = (16, 5);
        let mut aft = Aft::new(n, h);
        let coef: Vec<f64> = (0..2 * h + 1).map(|i| 0.3 * i as f64 - 1.0).collect();
        let mut q = vec![0.0; n];
        aft.synthesize(|b| coef[b], None, &mut q);
        for (i, &qi) in q.iter().enumerate() {
            let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            let mut e = coef[0];
            for k in 1..=h {
                e += coef[cos_block(k)] * (k as f64 * th).cos()
                    + coef[sin_block(k)] * (k as f64 * th).sin();
            }
            assert!((e - qi).abs() < 1e-13);
        }
        let mut back = vec![0.0; 2 * h + 1];
        aft.analyze(&q, |b, v| back[b] += v);
        for (a, b) in coef.iter().zip(&back) {
            assert!((a - b).abs() < 1e-13);
        }
        let w = 3.0;
        let mut v = vec![0.0; n];
        aft.synthesize(|b| coef[b], Some(w), &mut v);
        for (i, &vi) in v.iter().enumerate() {
            let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
            let mut e = 0.0;
            for k in 1..=h {
                let kf = k as f64;
                e += w
                    * kf
                    * (-coef[cos_block(k)] * (kf * th).sin()
                        + coef[sin_block(k)] * (kf * th).cos());
            }
            assert!((e - vi).abs() < 1e-12);
        }
    }

    #[test]
    fn galerkin_block_is_the_derivative_of_the_discrete_product() {
        // f(θ) = J(θ) q(θ): the harmonics of f are linear in those of q; compare column by
        // column with the AFT of J·φ_b, including aliasing (N = 2H+1 < 4H+1).
        for (n, h) in [(7, 3), (32, 5)] {
            let mut aft = Aft::new(n, h);
            let jt: Vec<f64> = (0..n)
                .map(|i| {
                    let th = 2.0 * std::f64::consts::PI * i as f64 / n as f64;
                    1.0 + 0.5 * th.cos() - 0.7 * (2.0 * th).sin() + 0.2 * (5.0 * th).cos()
                })
                .collect();
            let mut cs = Vec::new();
            aft.galerkin_coefficients(&jt, &mut cs);
            let nb = 2 * h + 1;
            let mut g = vec![0.0; nb * nb];
            galerkin_block(h, &cs, |a, b, v| g[a * nb + b] = v);
            for b in 0..nb {
                let mut phi = vec![0.0; n];
                aft.synthesize(|x| if x == b { 1.0 } else { 0.0 }, None, &mut phi);
                let prod: Vec<f64> = phi.iter().zip(&jt).map(|(p, j)| p * j).collect();
                let mut col = vec![0.0; nb];
                aft.analyze(&prod, |a, v| col[a] += v);
                for a in 0..nb {
                    assert!(
                        (col[a] - g[a * nb + b]).abs() < 1e-13,
                        "N {n}: ({a}, {b}) {} vs {}",
                        col[a],
                        g[a * nb + b]
                    );
                }
            }
        }
    }
}
