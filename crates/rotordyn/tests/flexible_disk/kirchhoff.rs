//! Kirchhoff annular plate clamped at the bore (r = b) and free at the rim (r = a): the
//! characteristic determinant of w = [A J_n + B Y_n + C I_n + D K_n](kr) cos nθ, with
//! w = w' = 0 at the bore and M_r = V_r = 0 at the rim (Leissa, NASA SP-160, §2.2).

use super::bessel;

/// det of the 4×4 boundary matrix at λ = k a, for bore ratio `beta` = b/a.
fn determinant(n: usize, lambda: f64, beta: f64, nu: f64) -> f64 {
    let (a, b, k) = (1.0, beta, lambda);
    let nf = (n * n) as f64;
    let eps = [-1.0, -1.0, 1.0, 1.0];
    let at_b = bessel::with_derivatives(n, k * b);
    let at_a = bessel::with_derivatives(n, k * a);
    let mut m = [[0.0; 4]; 4];
    for c in 0..4 {
        // Column scale: the value at the rim keeps I and K columns of order one.
        let s = at_a[c].0.abs().max(at_b[c].0.abs()).max(1e-300);
        let (fb, dfb) = (at_b[c].0, k * at_b[c].1);
        let (fa, dfa) = (at_a[c].0, k * at_a[c].1);
        let r = a;
        m[0][c] = fb / s;
        m[1][c] = dfb / s;
        m[2][c] = (eps[c] * k * k * fa + (nu - 1.0) * (dfa / r - nf * fa / (r * r))) / s;
        m[3][c] = (eps[c] * k * k * dfa - (1.0 - nu) * nf * (dfa / (r * r) - fa / (r * r * r))) / s;
    }
    det4(&m)
}

fn det4(m: &[[f64; 4]; 4]) -> f64 {
    let mut a = *m;
    let mut det = 1.0;
    for c in 0..4 {
        let p = (c..4)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        if a[p][c] == 0.0 {
            return 0.0;
        }
        if p != c {
            a.swap(p, c);
            det = -det;
        }
        det *= a[c][c];
        let pivot = a[c];
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot[c];
            for (x, p) in row.iter_mut().zip(pivot.iter()).skip(c) {
                *x -= f * p;
            }
        }
    }
    det
}

/// The lowest `count` roots λ² = ω a² √(ρh/D) for `n` nodal diameters.
pub fn frequency_parameters(n: usize, beta: f64, nu: f64, count: usize) -> Vec<f64> {
    let mut roots = Vec::new();
    let step = 0.005;
    let mut lo = 0.3;
    let mut flo = determinant(n, lo, beta, nu);
    while roots.len() < count && lo < 30.0 {
        let hi = lo + step;
        let fhi = determinant(n, hi, beta, nu);
        if flo.signum() != fhi.signum() {
            let (mut x0, mut x1, mut f0) = (lo, hi, flo);
            for _ in 0..100 {
                let xm = 0.5 * (x0 + x1);
                let fm = determinant(n, xm, beta, nu);
                if fm.signum() == f0.signum() {
                    x0 = xm;
                    f0 = fm;
                } else {
                    x1 = xm;
                }
            }
            let l = 0.5 * (x0 + x1);
            roots.push(l * l);
        }
        lo = hi;
        flo = fhi;
    }
    roots
}
