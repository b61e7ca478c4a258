//! One blade's angle-dependent rotor–blade coupling Σ_k φ_k(η) B_k in factored form
//! E(η) U, with U an orthonormal basis of the blade-side coefficient vectors.

pub(super) use super::super::schur::dot;
use super::SAMPLES;

/// Size, relative to the largest coefficient vector of its term, below which the part of a
/// vector outside the basis counts as round-off (parallel vectors leave ~1e-15 after the
/// Fourier fit and the projection).
const RANK_TOL: f64 = 1e-12;

/// One term of a coupling (rotor coordinate, matrix) with its five Fourier coefficient
/// vectors over the blade's coordinates.
pub(super) type Term = ((usize, u8), [Vec<f64>; SAMPLES]);

/// Σ_k φ_k(η) B_k of one blade in the factored form E(η) U.
#[derive(Debug, Clone, Default)]
pub(super) struct LowRank {
    /// Blade length m.
    pub m: usize,
    /// Orthonormal basis of the blade-side vectors: r vectors of length m, flat.
    pub basis: Vec<f64>,
    /// Per term: rotor coordinate and matrix (0, 1, 2 = M, C, K; 3 = f).
    pub terms: Vec<(usize, u8)>,
    /// Fourier coefficients of E, term-major (terms × r).
    coef: Vec<[f64; SAMPLES]>,
    /// E at the current angle, same layout.
    pub cur: Vec<f64>,
}

impl LowRank {
    /// From the terms and their five Fourier coefficient vectors (length m each).
    pub fn build(m: usize, items: Vec<Term>) -> LowRank {
        let mut basis: Vec<f64> = Vec::new();
        // Relative to the largest vector of the term: a coefficient at round-off level
        // (e.g. the mean of sin θ over the samples) is noise, not a direction.
        let norm = |v: &[f64]| dot(v, v).sqrt();
        let scaled = items.iter().flat_map(|(_, vs)| {
            let big = vs.iter().map(|v| norm(v)).fold(0.0, f64::max);
            vs.iter().map(move |v| (v, big))
        });
        for (v, big) in scaled {
            if norm(v) == 0.0 || m == 0 {
                continue;
            }
            // Gram–Schmidt, twice (one pass loses orthogonality for nearly parallel vectors).
            let mut w = v.clone();
            for _ in 0..2 {
                for u in basis.chunks_exact(m) {
                    let c = dot(u, &w);
                    axpy(-c, u, &mut w);
                }
            }
            let nw = norm(&w);
            if nw > RANK_TOL * big {
                basis.extend(w.iter().map(|x| x / nw));
            }
        }
        let (mut terms, mut coef) = (Vec::new(), Vec::new());
        for (t, vs) in items {
            terms.push(t);
            for u in basis.chunks_exact(m.max(1)) {
                let mut c = [0.0; SAMPLES];
                for (ck, v) in c.iter_mut().zip(&vs) {
                    *ck = dot(u, v);
                }
                coef.push(c);
            }
        }
        LowRank {
            m,
            basis,
            terms,
            cur: vec![0.0; coef.len()],
            coef,
        }
    }

    /// Rank r (number of basis vectors).
    pub fn rank(&self) -> usize {
        self.basis.len().checked_div(self.m).unwrap_or(0)
    }

    /// E at the angle with trigonometric basis `phi`.
    pub fn set(&mut self, phi: &[f64; SAMPLES]) {
        for (e, c) in self.cur.iter_mut().zip(&self.coef) {
            *e = eval(c, phi);
        }
    }
}

/// a0 + a1 cos η + b1 sin η + a2 cos 2η + b2 sin 2η from φ = (1, cos η, sin η, cos 2η, sin 2η).
pub(super) fn eval(c: &[f64; SAMPLES], phi: &[f64; SAMPLES]) -> f64 {
    c[0] + c[1] * phi[1] + c[2] * phi[2] + c[3] * phi[3] + c[4] * phi[4]
}

/// y += s x.
pub(super) fn axpy(s: f64, x: &[f64], y: &mut [f64]) {
    for (yi, &xi) in y.iter_mut().zip(x) {
        *yi += s * xi;
    }
}
