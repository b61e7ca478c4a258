//! Residual products r = M(η) a + C(η) v + K(η) q − f(η) of a bladed system at constant
//! speed from the arrow structure of its matrices, instead of dense n × n matrices: a dense
//! rotor block whose angle-varying entries come from Fourier coefficients, the constant
//! blade blocks (over their nonzero column runs, or by diagonals when banded), and the
//! rotor–blade couplings in low-rank form. Fitted at construction and checked against
//! direct assembly (else the caller keeps the dense products).
//!
//! A coupling block of one blade (rotor rows × blade columns, or blade rows × rotor
//! columns, with the blade part of f as one more column) is Σ_k φ_k(η) B_k with
//! φ = (1, cos η, sin η, cos 2η, sin 2η). The blade-side vectors of all B_k span few
//! directions (the blade's inertia vectors P(N), P(rN), …), so with an orthonormal basis U
//! of that span B(η) x = E(η) (U x): a few dot products of blade length per product and a
//! few Fourier sums per angle, instead of re-evaluating and multiplying every entry.

use std::f64::consts::TAU;

use super::harmonic::{fourier, load_scale, SAMPLES};
use super::schur::Layout;
use crate::assembly::bladed::{BladedSystem, PeriodicMatrices};

mod band;
mod lowrank;
pub(super) use band::push_runs;
use band::{runs_of, Band};
use lowrank::{axpy, dot, eval, LowRank};

/// One blade's constant blocks and couplings.
#[derive(Debug, Clone)]
struct Blade {
    /// First coordinate and size.
    off: usize,
    m: usize,
    /// Blade blocks of M, C, K, m × m column-major.
    mck: [Vec<f64>; 3],
    /// (column, first row, end row) runs holding every nonzero of the blade blocks.
    runs: Vec<(usize, usize, usize)>,
    /// Rotor rows from this blade's columns, for M, C, K.
    up: [LowRank; 3],
    /// This blade's rows from the rotor columns of M, C, K and its forcing.
    down: LowRank,
}

/// The structured residual operator of a bladed system at one constant speed.
#[derive(Debug, Clone)]
pub(super) struct ArrowProduct {
    nr: usize,
    /// Rotor blocks of M, C, K at the current angle, n_r × n_r column-major.
    rot: [Vec<f64>; 3],
    /// Nonzero runs of the rotor blocks (any matrix, any angle).
    rot_runs: Vec<(usize, usize, usize)>,
    /// Angle-varying rotor-block entries: (matrix, index in its block, coefficients).
    rot_var: Vec<(u8, usize, [f64; SAMPLES])>,
    /// Rotor part of f at the current angle.
    fr: Vec<f64>,
    /// Angle-varying entries of `fr`.
    fr_var: Vec<(usize, [f64; SAMPLES])>,
    blades: Vec<Blade>,
    /// The blade blocks in band form, if that is cheaper than their runs.
    band: Option<Band>,
    /// Angle of the current values (NaN: none).
    angle: f64,
}

/// The five samples (matrices at η_k = 2πk/5, forcing) of `sys` at `speed`.
type Samples = Vec<(PeriodicMatrices, Vec<f64>)>;

/// Fourier coefficients of entry (i, j) of matrix `mat` (3: forcing, j unused); exactly
/// (x, 0, 0, 0, 0) when the samples are bitwise equal.
fn coefs(s: &Samples, mat: u8, i: usize, j: usize) -> [f64; SAMPLES] {
    let mut e = [0.0; SAMPLES];
    for (x, (pm, f)) in e.iter_mut().zip(s) {
        *x = match mat {
            0 => pm.m[(i, j)],
            1 => pm.c[(i, j)],
            2 => pm.k[(i, j)],
            _ => f[i],
        };
    }
    if e.iter().all(|x| x.to_bits() == e[0].to_bits()) {
        let mut c = [0.0; SAMPLES];
        c[0] = e[0];
        return c;
    }
    fourier(&e)
}

impl ArrowProduct {
    /// Fits `sys` at constant `speed` on the arrow `layout`; `None` if the blade blocks vary
    /// with the angle or the structured products do not reproduce direct assembly (then the
    /// caller multiplies the full matrices).
    pub fn fit(sys: &BladedSystem, speed: f64, layout: &Layout) -> Option<ArrowProduct> {
        let n = sys.n();
        let nr = layout.nr;
        if layout.n() != n {
            return None;
        }
        let samples: Samples = (0..SAMPLES)
            .map(|k| {
                let eta = TAU * k as f64 / SAMPLES as f64;
                (
                    sys.periodic_matrices(eta, speed, 0.0),
                    sys.forcing(eta, speed, 0.0),
                )
            })
            .collect();
        let (mut rot, mut rot_var) = ([vec![], vec![], vec![]], Vec::new());
        for (x, blk) in rot.iter_mut().enumerate() {
            for j in 0..nr {
                for i in 0..nr {
                    let c = coefs(&samples, x as u8, i, j);
                    blk.push(c[0]);
                    if c[1..].iter().any(|&v| v != 0.0) {
                        rot_var.push((x as u8, i + j * nr, c));
                    }
                }
            }
        }
        let rot_runs = runs_of(nr, |i, j| {
            let idx = i + j * nr;
            rot.iter().any(|b| b[idx] != 0.0) || rot_var.iter().any(|v| v.1 == idx)
        });
        let (mut fr, mut fr_var) = (vec![0.0; nr], Vec::new());
        for (i, x) in fr.iter_mut().enumerate() {
            let c = coefs(&samples, 3, i, 0);
            *x = c[0];
            if c[1..].iter().any(|&v| v != 0.0) {
                fr_var.push((i, c));
            }
        }
        let mut blades = Vec::new();
        for &(off, m) in &layout.blocks {
            blades.push(Self::blade(&samples, nr, off, m)?);
        }
        let mut op = ArrowProduct {
            nr,
            rot,
            rot_runs,
            rot_var,
            fr,
            fr_var,
            band: Band::of(&blades, nr),
            blades,
            angle: f64::NAN,
        };
        op.check(sys, speed).then_some(op)
    }

    /// The constant blocks and the couplings of the blade at `off` (size m).
    fn blade(s: &Samples, nr: usize, off: usize, m: usize) -> Option<Blade> {
        let mut mck = [vec![0.0; m * m], vec![0.0; m * m], vec![0.0; m * m]];
        for j in 0..m {
            for i in 0..m {
                for (x, blk) in mck.iter_mut().enumerate() {
                    let c = coefs(s, x as u8, off + i, off + j);
                    if c[1..].iter().any(|&v| v != 0.0) {
                        return None;
                    }
                    blk[i + j * m] = c[0];
                }
            }
        }
        let runs = runs_of(m, |i, j| mck.iter().any(|b| b[i + j * m] != 0.0));
        // Coefficient vectors of one term: entry a of vector k from `get(a)[k]`.
        let vectors = |get: &dyn Fn(usize) -> [f64; SAMPLES]| {
            let mut vs: [Vec<f64>; SAMPLES] = Default::default();
            for v in &mut vs {
                v.resize(m, 0.0);
            }
            for a in 0..m {
                for (v, c) in vs.iter_mut().zip(get(a)) {
                    v[a] = c;
                }
            }
            let nonzero = vs.iter().any(|v| v.iter().any(|&x| x != 0.0));
            nonzero.then_some(vs)
        };
        let up = [0u8, 1, 2].map(|x| {
            let items = (0..nr)
                .filter_map(|i| Some(((i, x), vectors(&|a| coefs(s, x, i, off + a))?)))
                .collect();
            LowRank::build(m, items)
        });
        let mut items = Vec::new();
        for x in 0..3u8 {
            for j in 0..nr {
                if let Some(vs) = vectors(&|a| coefs(s, x, off + a, j)) {
                    items.push(((j, x), vs));
                }
            }
        }
        if let Some(vs) = vectors(&|a| coefs(s, 3, off + a, 0)) {
            items.push(((0, 3), vs));
        }
        Some(Blade {
            off,
            m,
            mck,
            runs,
            up,
            down: LowRank::build(m, items),
        })
    }

    /// Whether the structured products equal direct assembly at two other angles: the
    /// forcing to 1e-10 of the largest load (as the Fourier fit of the dense path: hub
    /// loads are sums of cancelling blade loads), the products row by row to 1e-12 of the
    /// row's sum of |terms| (different summation order and Fourier-fitted entries carry a
    /// few ulps; a missed or wrong term would be of the order of the row).
    fn check(&mut self, sys: &BladedSystem, speed: f64) -> bool {
        let n = sys.n();
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut noise = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        };
        for eta in [0.7137, 2.9081] {
            let pm = sys.periodic_matrices(eta, speed, 0.0);
            let fw = sys.forcing(eta, speed, 0.0);
            let (q, v, a): (Vec<f64>, Vec<f64>, Vec<f64>) =
                (0..n).map(|_| (noise(), noise(), noise())).fold(
                    (vec![], vec![], vec![]),
                    |(mut q, mut v, mut a), (x, y, z)| {
                        q.push(x);
                        v.push(y);
                        a.push(z);
                        (q, v, a)
                    },
                );
            self.set_angle(eta);
            let (mut r0, mut r) = (vec![0.0; n], vec![0.0; n]);
            let z = vec![0.0; n];
            self.apply(&z, &z, &z, &mut r0);
            let fs = load_scale(sys, speed, &fw);
            if r0.iter().zip(&fw).any(|(x, f)| (x + f).abs() > 1e-10 * fs) {
                return false;
            }
            self.apply(&q, &v, &a, &mut r);
            for i in 0..n {
                let (mut want, mut scale) = (0.0, 0.0);
                for j in 0..n {
                    let t = [
                        pm.m[(i, j)] * a[j],
                        pm.c[(i, j)] * v[j],
                        pm.k[(i, j)] * q[j],
                    ];
                    for x in t {
                        want += x;
                        scale += x.abs();
                    }
                }
                let d = (r[i] - r0[i] - want).abs();
                if d.is_nan() || d > 1e-12 * scale {
                    return false;
                }
            }
        }
        self.angle = f64::NAN;
        true
    }

    /// Sets the angle-dependent values at rotor angle `eta` (no work if unchanged).
    pub fn set_angle(&mut self, eta: f64) {
        if eta.to_bits() == self.angle.to_bits() {
            return;
        }
        let (s1, c1) = eta.sin_cos();
        let phi = [1.0, c1, s1, c1 * c1 - s1 * s1, 2.0 * s1 * c1];
        for &(x, idx, ref c) in &self.rot_var {
            self.rot[x as usize][idx] = eval(c, &phi);
        }
        for &(i, ref c) in &self.fr_var {
            self.fr[i] = eval(c, &phi);
        }
        for b in &mut self.blades {
            for lr in &mut b.up {
                lr.set(&phi);
            }
            b.down.set(&phi);
        }
        self.angle = eta;
    }

    /// r = M a + C v + K q − f at the angle of the last [`Self::set_angle`].
    pub fn apply(&self, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) {
        let nr = self.nr;
        let (rr, rest) = r.split_at_mut(nr);
        for (x, &f) in rr.iter_mut().zip(&self.fr) {
            *x = -f;
        }
        let [m, c, k] = &self.rot;
        for &(j, lo, hi) in &self.rot_runs {
            let (aj, vj, qj) = (a[j], v[j], q[j]);
            let col = j * nr + lo..j * nr + hi;
            let cols = m[col.clone()].iter().zip(&c[col.clone()]).zip(&k[col]);
            for (x, ((&mm, &cc), &kk)) in rr[lo..hi].iter_mut().zip(cols) {
                *x += mm * aj + cc * vj + kk * qj;
            }
        }
        rest.fill(0.0);
        if let Some(band) = &self.band {
            band.apply(&q[nr..], &v[nr..], &a[nr..], rest);
        }
        for b in &self.blades {
            let (o, mb) = (b.off, b.m);
            let rb = &mut rest[o - nr..o - nr + mb];
            let (ab, vb, qb) = (&a[o..o + mb], &v[o..o + mb], &q[o..o + mb]);
            if self.band.is_none() {
                let [bm, bc, bk] = &b.mck;
                for &(j, lo, hi) in &b.runs {
                    let (aj, vj, qj) = (ab[j], vb[j], qb[j]);
                    let col = j * mb + lo..j * mb + hi;
                    let cols = bm[col.clone()].iter().zip(&bc[col.clone()]).zip(&bk[col]);
                    for (x, ((&mm, &cc), &kk)) in rb[lo..hi].iter_mut().zip(cols) {
                        *x += mm * aj + cc * vj + kk * qj;
                    }
                }
            }
            for (lr, x) in b.up.iter().zip([ab, vb, qb]) {
                let r = lr.rank();
                for (l, u) in lr.basis.chunks_exact(mb).enumerate() {
                    let d = dot(u, x);
                    for (t, &(row, _)) in lr.terms.iter().enumerate() {
                        rr[row] += lr.cur[t * r + l] * d;
                    }
                }
            }
            let dn = &b.down;
            let r = dn.rank();
            for (l, u) in dn.basis.chunks_exact(mb).enumerate() {
                let mut e = 0.0;
                for (t, &(col, x)) in dn.terms.iter().enumerate() {
                    let input = match x {
                        0 => a[col],
                        1 => v[col],
                        2 => q[col],
                        _ => -1.0,
                    };
                    e += dn.cur[t * r + l] * input;
                }
                axpy(e, u, rb);
            }
        }
    }

    /// Per blade: basis sizes (rotor rows from M, C, K; blade rows), coupling terms (up,
    /// down) and blade-block run lengths, for tests.
    #[cfg(test)]
    pub fn sizes(&self) -> Vec<[usize; 7]> {
        let r = |l: &LowRank| l.rank();
        self.blades
            .iter()
            .map(|b| {
                let up: usize = b.up.iter().map(|l| l.terms.len()).sum();
                let runs = b.runs.iter().map(|&(_, lo, hi)| hi - lo).sum();
                let (d, u) = (&b.down, &b.up);
                [r(&u[0]), r(&u[1]), r(&u[2]), r(d), up, d.terms.len(), runs]
            })
            .collect()
    }

    /// Number of angle-varying rotor-block and rotor-forcing entries and the blade band's
    /// half bandwidth (if used), for tests.
    #[cfg(test)]
    pub fn rotor_varying_and_band(&self) -> (usize, Option<usize>) {
        (
            self.rot_var.len() + self.fr_var.len(),
            self.band.as_ref().map(|b| b.b),
        )
    }
}

#[cfg(test)]
mod tests;
