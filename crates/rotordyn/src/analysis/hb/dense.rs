//! A small dense real LU with partial pivoting that also gives the determinant's sign (the
//! branch-point test function of the continuation).

use faer::Mat;

use crate::error::{Error, Result};

/// P A = L U of a square matrix, row-major.
#[derive(Debug, Clone)]
pub(crate) struct Lu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
    /// Sign of det A (±1).
    pub det_sign: f64,
}

impl Lu {
    /// Factors `m`; error when a pivot is zero or the factors are not finite.
    pub fn new(m: &Mat<f64>) -> Result<Lu> {
        let n = m.nrows();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = m[(i, j)];
            }
        }
        let mut piv = vec![0; n];
        let mut sign = 1.0;
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            piv[k] = p;
            if !(best > 0.0 && best.is_finite()) {
                return Err(Error::Numerical(format!(
                    "harmonic balance: the Jacobian is singular (column {k} of {n})"
                )));
            }
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
                sign = -sign;
            }
            let d = a[k * n + k];
            if d < 0.0 {
                sign = -sign;
            }
            let inv = 1.0 / d;
            for i in k + 1..n {
                let l = a[i * n + k] * inv;
                a[i * n + k] = l;
                if l != 0.0 {
                    let (top, bottom) = a.split_at_mut(i * n);
                    let rk = &top[k * n + k + 1..k * n + n];
                    for (x, &u) in bottom[k + 1..n].iter_mut().zip(rk) {
                        *x -= l * u;
                    }
                }
            }
        }
        Ok(Lu {
            n,
            a,
            piv,
            det_sign: sign,
        })
    }

    /// Solves A x = b in place.
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 0..n {
            let s: f64 = (0..i).map(|j| self.a[i * n + j] * b[j]).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| self.a[i * n + j] * b[j]).sum();
            b[i] = (b[i] - s) / self.a[i * n + i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_signs() {
        let m = Mat::from_fn(3, 3, |i, j| {
            [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 1.0]][i][j]
        });
        // det = 0(1−0) − 2(1−0) + 1(0−3) = −5.
        let lu = Lu::new(&m).unwrap();
        assert_eq!(lu.det_sign, -1.0);
        let mut b = vec![3.0, 2.0, 4.0];
        lu.solve(&mut b);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| m[(i, j)] * b[j]).sum();
            assert!((r - [3.0, 2.0, 4.0][i]).abs() < 1e-14);
        }
    }
}
