//! Whirl of exactly repeated pairs: at speed, a degenerate pair spans one forward and one
//! backward circular mode, which the eigensolver returns in arbitrary combinations; at
//! standstill the pair has no whirl direction at all.
//!
//! A mode's orbit at a node with complex amplitudes (X, Y) is circular forward when
//! Y = −iX and circular backward when Y = +iX (x = Re X e^{iωt}, forward turns x → y). For
//! shapes a, b of the pair, the forward combination α a + β b minimises
//! Σ_nodes |Y + iX|², the smallest eigenvector of a 2×2 Hermitian Gram matrix; likewise the
//! backward one with Y − iX.

use faer::c64;

/// Relative eigenvalue gap |λa − λb| / |λa| below which two modes are one repeated pair.
///
/// A semisimple double eigenvalue of the (balanced) first-order matrix is computed to a few
/// hundred ε relative; gyroscopic splitting of a real pair is many orders larger at any
/// speed where it matters (it grows as Ip Ω / (2 Id ω)), so 1e-8 separates the two.
pub const REPEATED_PAIR_GAP: f64 = 1e-8;

/// Whether eigenvalues `a` and `b` are one repeated pair.
pub fn is_repeated(a: c64, b: c64) -> bool {
    let scale = a.norm().max(b.norm());
    scale > 0.0 && (a - b).norm() <= REPEATED_PAIR_GAP * scale
}

/// Coefficients (α, β) of the forward and backward circular combinations of the shapes `a`
/// and `b` over the lateral (x, y) coordinate pairs `xy`; None when the pair does not span
/// both circular motions (e.g. a planar pair on anisotropic supports).
pub fn circular_combinations(
    a: &[c64],
    b: &[c64],
    xy: &[(usize, usize)],
) -> Option<([c64; 2], [c64; 2])> {
    let i = c64::new(0.0, 1.0);
    let least = |sign: f64| -> Option<([c64; 2], f64)> {
        // Gram matrix of d = [a_y + s i a_x, b_y + s i b_x] over the nodes.
        let (mut g11, mut g22, mut g12) = (0.0, 0.0, c64::new(0.0, 0.0));
        let mut total = 0.0;
        for &(x, y) in xy {
            let da = a[y] + i * a[x] * sign;
            let db = b[y] + i * b[x] * sign;
            g11 += da.norm_sqr();
            g22 += db.norm_sqr();
            g12 += da.conj() * db;
            total += a[x].norm_sqr() + a[y].norm_sqr() + b[x].norm_sqr() + b[y].norm_sqr();
        }
        if total == 0.0 {
            return None;
        }
        // Smallest eigenpair of [[g11, g12], [conj g12, g22]].
        let tr = 0.5 * (g11 + g22);
        let disc = (0.25 * (g11 - g22).powi(2) + g12.norm_sqr()).sqrt();
        let lmin = tr - disc;
        let v = if g12.norm() > 1e-300 {
            [g12, c64::new(lmin - g11, 0.0)]
        } else if g11 <= g22 {
            [c64::new(1.0, 0.0), c64::new(0.0, 0.0)]
        } else {
            [c64::new(0.0, 0.0), c64::new(1.0, 0.0)]
        };
        let n = (v[0].norm_sqr() + v[1].norm_sqr()).sqrt();
        Some(([v[0] / n, v[1] / n], lmin.max(0.0) / total))
    };
    let (f, rf) = least(1.0)?;
    let (b_, rb) = least(-1.0)?;
    // Both circular motions must lie in the pair's span (residual ≪ the shapes' energy).
    (rf < 1e-6 && rb < 1e-6).then_some((f, b_))
}

/// α a + β b.
pub fn combine(a: &[c64], b: &[c64], c: [c64; 2]) -> Vec<c64> {
    a.iter().zip(b).map(|(x, y)| c[0] * x + c[1] * y).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_planar_modes_recombine_into_circular_ones() {
        // Two nodes; mode a moves in x, mode b in y (a repeated pair of an isotropic rotor).
        let z = c64::new(0.0, 0.0);
        let one = c64::new(1.0, 0.0);
        let a = vec![one, z, one * 0.5, z];
        let b = vec![z, one, z, one * 0.5];
        let xy = [(0, 1), (2, 3)];
        let (f, bw) = circular_combinations(&a, &b, &xy).expect("both circular modes");
        let fwd = combine(&a, &b, f);
        let bwd = combine(&a, &b, bw);
        for &(x, y) in &xy {
            // Y = −iX forward, Y = +iX backward, to rounding.
            assert!((fwd[y] + c64::new(0.0, 1.0) * fwd[x]).norm() < 1e-12);
            assert!((bwd[y] - c64::new(0.0, 1.0) * bwd[x]).norm() < 1e-12);
        }
        // A pair that moves only in x cannot make a circular orbit.
        let c = vec![z, z, one, z];
        assert!(circular_combinations(&a, &c, &xy).is_none());
    }
}
