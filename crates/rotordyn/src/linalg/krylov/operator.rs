//! The shift-invert operator (A − σI)⁻¹ of the first-order form of λ²M + λD + K, applied
//! through one banded complex LU of T(σ) = σ²M + σD + K.

use super::scalar::KrylovScalar;
use crate::error::Result;
use crate::linalg::band::{BandLu, BandMatrix};
use crate::linalg::reduced::BandSystem;

/// S = (A − σI)⁻¹ for A = [[0, I], [−M⁻¹K, −M⁻¹D]] on the scaled state z = [x; v/s].
///
/// (A − σI)[x; v] = [a; b] ⇔ T(σ) x = −M(b + σa) − D a, v = a + σx, so one application is
/// one banded solve and two banded products; M is never inverted. The velocity part is
/// divided by `s` (an estimate of the wanted |λ|) so that both halves of z have comparable
/// size and the Euclidean inner product of the Arnoldi basis weighs them alike. For a real
/// σ the operator is real and `T = f64` applies it in real arithmetic.
pub(crate) struct ShiftInvert<'a, T: KrylovScalar> {
    sys: &'a BandSystem,
    sigma: T,
    scale: f64,
    lu: BandLu<T>,
    t: BandMatrix<T>,
    tmp: Vec<T>,
    tmp2: Vec<T>,
    /// Number of applications so far.
    pub(crate) applications: usize,
}

impl<'a, T: KrylovScalar> ShiftInvert<'a, T> {
    /// Factors T(σ); `Err` when it is singular to working precision.
    pub(crate) fn new(sys: &'a BandSystem, sigma: T, scale: f64) -> Result<ShiftInvert<'a, T>> {
        let n = sys.m.n;
        let mut t = BandMatrix::zeros(n, sys.m.kl, sys.m.ku);
        let s2 = sigma * sigma;
        for (i, ti) in t.data.iter_mut().enumerate() {
            *ti = s2 * sys.m.data[i] + sigma * sys.d.data[i] + T::from_f64(sys.k.data[i]);
        }
        let lu = t.lu()?;
        Ok(ShiftInvert {
            sys,
            sigma,
            scale,
            lu,
            t,
            tmp: vec![T::ZERO; n],
            tmp2: vec![T::ZERO; n],
            applications: 0,
        })
    }

    /// The shift σ.
    pub(crate) fn sigma(&self) -> T {
        self.sigma
    }

    /// The velocity scale s of the state z = [x; v/s].
    pub(crate) fn scale(&self) -> f64 {
        self.scale
    }

    /// Changes the velocity scale (before a basis is built with it).
    pub(crate) fn set_scale(&mut self, scale: f64) {
        self.scale = scale;
    }

    /// Order 2n of the first-order problem.
    pub(crate) fn dim(&self) -> usize {
        2 * self.sys.m.n
    }

    /// out = S z; `z` and `out` have length 2n and must not overlap.
    pub(crate) fn apply(&mut self, z: &[T], out: &mut [T]) {
        let n = self.sys.m.n;
        let (a, bs) = z.split_at(n);
        let (s, sigma) = (self.scale, self.sigma);
        // tmp = b + σa with b = s·bs.
        for ((t, &ai), &bi) in self.tmp.iter_mut().zip(a).zip(bs) {
            *t = bi * s + sigma * ai;
        }
        let (x, v) = out.split_at_mut(n);
        self.sys.m.mul_vec(&self.tmp, x);
        self.sys.d.mul_vec(a, &mut self.tmp2);
        for (xi, &di) in x.iter_mut().zip(&self.tmp2) {
            *xi = -(*xi + di);
        }
        self.lu.solve_in_place(x);
        let inv = 1.0 / s;
        for ((vi, &ai), &xi) in v.iter_mut().zip(a).zip(x.iter()) {
            *vi = (ai + sigma * xi) * inv;
        }
        self.applications += 1;
    }

    /// Keeps the factor storage alive for reuse by a later shift of the same band.
    pub(crate) fn refactor(&mut self, sigma: T) -> Result<()> {
        let s2 = sigma * sigma;
        let sys = self.sys;
        for (i, ti) in self.t.data.iter_mut().enumerate() {
            *ti = s2 * sys.m.data[i] + sigma * sys.d.data[i] + T::from_f64(sys.k.data[i]);
        }
        self.lu.factor(&self.t)?;
        self.sigma = sigma;
        Ok(())
    }
}
