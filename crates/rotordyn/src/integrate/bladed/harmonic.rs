//! At constant speed the periodic matrices and forcing of a bladed system are trigonometric
//! polynomials of the rotor angle η (blade angles enter as sin, cos of η + ϑ_i). This fits
//! each entry that varies with η by a discrete Fourier transform of five samples (exact for
//! degree ≤ 2), checks the fit against direct assembly at two other angles, and then
//! evaluates only the varying entries per call, instead of re-assembling the n × n
//! matrices.

use std::f64::consts::TAU;

use crate::assembly::bladed::{BladedSystem, PeriodicMatrices};

/// Number of samples (degree 2: 2·2 + 1).
pub(super) const SAMPLES: usize = 5;

/// The largest single load entering the forcing `fw` of `sys` at `speed` (a blade's
/// centrifugal and weight loads, an eccentric mass's, or an entry of `fw`): the scale of
/// the round-off of hub loads that cancel between symmetric blades.
pub(super) fn load_scale(sys: &BladedSystem, speed: f64, fw: &[f64]) -> f64 {
    let w2 = speed * speed;
    let blade = sys.stages.iter().flat_map(|st| &st.blades);
    blade
        .map(|b| b.s1 * w2 + (b.mass + b.s1) * sys.gravity.abs())
        .chain(sys.eccentricities.iter().map(|e| e.me.abs() * w2))
        .chain(fw.iter().map(|x| x.abs()))
        .fold(0.0f64, f64::max)
}

/// The varying entries of M, C, K, f at one constant speed, grouped by column: entry k has
/// row `entries[k].0` and value a0 + a1 cos η + b1 sin η + a2 cos 2η + b2 sin 2η from
/// `coef[entries[k].1] = [a0, a1, b1, a2, b2]`.
#[derive(Debug, Clone)]
pub(super) struct Harmonic {
    /// (matrix 0/1/2 = M/C/K or 3 = f, column, first entry, end of entries).
    cols: Vec<(u8, usize, usize, usize)>,
    /// Per entry: its row and the index of its coefficients in `coef` (equal entries, e.g.
    /// the two halves of the symmetric mass coupling, share them), packed to halve the loads.
    entries: Vec<(u32, u32)>,
    /// Distinct coefficient sets [a0, a1, b1, a2, b2].
    coef: Vec<[f64; SAMPLES]>,
}

/// Fourier coefficients [a0, a1, b1, a2, b2] of five equally spaced samples over one turn.
pub(super) fn fourier(e: &[f64; SAMPLES]) -> [f64; SAMPLES] {
    let mut co = [0.0; SAMPLES];
    for (k, &x) in e.iter().enumerate() {
        let th = TAU * k as f64 / SAMPLES as f64;
        let (s1, c1) = th.sin_cos();
        let (s2, c2) = (2.0 * th).sin_cos();
        co[0] += x;
        co[1] += x * c1;
        co[2] += x * s1;
        co[3] += x * c2;
        co[4] += x * s2;
    }
    co[0] /= SAMPLES as f64;
    for c in &mut co[1..] {
        *c *= 2.0 / SAMPLES as f64;
    }
    co
}

impl Harmonic {
    /// Fits the system at constant `speed`; `None` if some entry is not a trigonometric
    /// polynomial of degree ≤ 2 in η (then the caller assembles directly). Also returns the
    /// matrices and forcing at η = 0 (the constant entries are never rewritten).
    pub fn fit(sys: &BladedSystem, speed: f64) -> Option<(Harmonic, PeriodicMatrices, Vec<f64>)> {
        let samples: Vec<(PeriodicMatrices, Vec<f64>)> = (0..SAMPLES)
            .map(|k| {
                let eta = TAU * k as f64 / SAMPLES as f64;
                (
                    sys.periodic_matrices(eta, speed, 0.0),
                    sys.forcing(eta, speed, 0.0),
                )
            })
            .collect();
        let n = sys.n();
        let (mut cols, mut rows, mut coef) = (Vec::new(), Vec::new(), Vec::new());
        let value = |s: &(PeriodicMatrices, Vec<f64>), m: u8, i: usize, j: usize| match m {
            0 => s.0.m[(i, j)],
            1 => s.0.c[(i, j)],
            2 => s.0.k[(i, j)],
            _ => s.1[i],
        };
        for m in 0..4u8 {
            let ncols = if m == 3 { 1 } else { n };
            for j in 0..ncols {
                let start = rows.len();
                for i in 0..n {
                    let mut e = [0.0; SAMPLES];
                    for (x, s) in e.iter_mut().zip(&samples) {
                        *x = value(s, m, i, j);
                    }
                    if e.iter().all(|x| x.to_bits() == e[0].to_bits()) {
                        continue;
                    }
                    rows.push(i);
                    coef.push(fourier(&e));
                }
                if rows.len() > start {
                    cols.push((m, j, start, rows.len()));
                }
            }
        }
        // Share equal coefficient sets (bitwise).
        let mut uniq: Vec<[f64; SAMPLES]> = Vec::new();
        let mut index = std::collections::HashMap::new();
        let which: Vec<usize> = coef
            .iter()
            .map(|c| {
                let key: [u64; SAMPLES] = c.map(f64::to_bits);
                *index.entry(key).or_insert_with(|| {
                    uniq.push(*c);
                    uniq.len() - 1
                })
            })
            .collect();
        // Rows and coefficient indices fit in u32 (n and the entry count are far smaller).
        let entries = rows
            .iter()
            .zip(&which)
            .map(|(&i, &k)| Some((u32::try_from(i).ok()?, u32::try_from(k).ok()?)))
            .collect::<Option<Vec<_>>>()?;
        let mut h = Harmonic {
            cols,
            entries,
            coef: uniq,
        };
        let (mut pm, mut f) = samples.into_iter().next().expect("five samples");
        // The fit must reproduce direct assembly at other angles to round-off. Some
        // entries are sums of large blade terms that cancel (the centrifugal loads of the
        // blades, ~1e5 N, sum to the eccentricity's ~1e2 N on the hub), so both ways of
        // computing them carry ~1e-16 of the terms: 1e-10 of the largest entry allows
        // that, while a missed dependence on η would be of the order of the entry.
        for eta in [0.7137, 2.9081] {
            h.eval_into(eta, &mut pm, &mut f);
            let want = sys.periodic_matrices(eta, speed, 0.0);
            let fw = sys.forcing(eta, speed, 0.0);
            let pairs = [(&pm.m, &want.m), (&pm.c, &want.c), (&pm.k, &want.k)];
            for (a, b) in pairs {
                let (mut d, mut s) = (0.0f64, 0.0f64);
                for j in 0..n {
                    for i in 0..n {
                        d = d.max((a[(i, j)] - b[(i, j)]).abs());
                        s = s.max(b[(i, j)].abs());
                    }
                }
                if d > 1e-10 * s {
                    return None;
                }
            }
            // Forcing: relative to the largest single load that enters the sums (a blade's
            // centrifugal and weight loads, an eccentric mass's), as the hub loads of
            // symmetric rows cancel to round-off.
            let s = load_scale(sys, speed, &fw);
            if f.iter().zip(&fw).any(|(a, b)| (a - b).abs() > 1e-10 * s) {
                return None;
            }
        }
        Some((h, pm, f))
    }

    /// Writes the varying entries at rotor angle `eta` into `pm` and `f`.
    pub fn eval_into(&mut self, eta: f64, pm: &mut PeriodicMatrices, f: &mut [f64]) {
        let (s1, c1) = eta.sin_cos();
        let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
        let coef = &self.coef;
        for &(m, j, lo, hi) in &self.cols {
            let col = match m {
                0 => pm.m.col_as_slice_mut(j),
                1 => pm.c.col_as_slice_mut(j),
                2 => pm.k.col_as_slice_mut(j),
                _ => &mut *f,
            };
            for &(i, k) in &self.entries[lo..hi] {
                let co = &coef[k as usize];
                col[i as usize] = co[0] + co[1] * c1 + co[2] * s1 + co[3] * c2 + co[4] * s2;
            }
        }
    }

    /// Number of entries that vary with the angle.
    pub fn len(&self) -> usize {
        self.entries.len()
    }
}
