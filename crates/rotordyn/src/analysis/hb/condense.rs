//! Exact condensation of the linear part onto the nonlinear coordinates, harmonic by
//! harmonic.
//!
//! At harmonic k (frequency kω) the linear system is Z_k Q_k = F_k + Pᵀ G_k with
//! Z_k = K − (kω)² M + ikω D, F_k the external and G_k the nonlinear force harmonics on the
//! nonlinear coordinates P. A diagonal stiffness κ on those coordinates is added to Z_k and
//! to G (G' = G + κ q: an identity), so that Z'_k = Z_k + Pᵀ κ P is regular even when the
//! rotor hangs on its nonlinear elements alone (an SFD with its centring spring, a rub).
//! Then Q = Z'⁻¹ F + Z'⁻¹ Pᵀ G' and on the nonlinear coordinates
//! X_k = H'_k⁻¹… : H'_k = P Z'_k⁻¹ Pᵀ, and the condensed residual in force units is
//! R_k = Λ_k X_k − p_k − G'_k with Λ_k = H'_k⁻¹ and p_k = Λ_k P Z'_k⁻¹ F_k.
//! One banded complex LU per harmonic and n_nl + 1 solves give Λ_k and p_k; the factors
//! are kept to recover the whole response.

use faer::{c64, Mat};

use super::system::{HbSystem, LinearMatrices};
use crate::error::{Error, Result};
use crate::linalg::band::{BandLu, BandMatrix};

/// The linear part condensed on the nonlinear coordinates at one speed.
#[derive(Debug)]
pub(crate) struct Condensed {
    /// Rotor speed Ω, rad/s.
    pub speed: f64,
    /// Base frequency ω = Ω/ν, rad/s.
    pub omega: f64,
    /// Harmonics H.
    pub h: usize,
    /// The nonlinear coordinates (sorted).
    pub coords: Vec<usize>,
    /// Regularising stiffness κ per nonlinear coordinate.
    pub kappa: Vec<f64>,
    /// Λ_k, k = 0..=H (n_c × n_c).
    pub lambda: Vec<Mat<c64>>,
    /// p_k, k = 0..=H (n_c).
    pub p: Vec<Vec<c64>>,
    /// Factors of Z'_k.
    lu: Vec<BandLu<c64>>,
    /// External force harmonics F_k (all coordinates), `None` when zero.
    force: Vec<Option<Vec<c64>>>,
    /// The linear matrices at this speed.
    pub linear: LinearMatrices,
}

/// Harmonic index k = r ν of an excitation order r; error unless a whole number ≤ H.
fn harmonic_of_order(order: f64, nu: usize, h: usize, label: &str) -> Result<usize> {
    let k = order * nu as f64;
    let kr = k.round();
    if !(order.is_finite() && order >= 0.0) || (k - kr).abs() > 1e-9 * kr.max(1.0) {
        return Err(Error::Argument(format!(
            "harmonic balance: {label} turns at {order} × the speed, which is not a harmonic of the base frequency Ω/{nu} (order × ν must be a whole number)"
        )));
    }
    let k = kr as usize;
    if k > h {
        return Err(Error::Argument(format!(
            "harmonic balance: {label} turns at {order} × the speed = harmonic {k} of Ω/{nu}; use at least {k} harmonics (--harmonics {k})"
        )));
    }
    Ok(k)
}

/// Fills `z` with K − w² M + i w D + κ on `coords` (all of `lin` in one band layout).
fn fill(lin: &LinearMatrices, w: f64, coords: &[usize], kappa: &[f64], z: &mut BandMatrix<c64>) {
    let w2 = w * w;
    for (i, v) in z.data.iter_mut().enumerate() {
        *v = c64::new(lin.k.data[i] - w2 * lin.m.data[i], w * lin.d.data[i]);
    }
    for (&c, &k) in coords.iter().zip(kappa) {
        z.add(c, c, c64::new(k, 0.0));
    }
}

/// The inverse of a small complex matrix by Gauss–Jordan elimination with partial pivoting;
/// `None` when it is singular or the result is not finite.
fn invert(a: &Mat<c64>) -> Option<Mat<c64>> {
    let n = a.nrows();
    let mut m: Vec<c64> = (0..n * n).map(|k| a[(k / n, k % n)]).collect();
    let mut inv: Vec<c64> = (0..n * n)
        .map(|k| c64::new(if k / n == k % n { 1.0 } else { 0.0 }, 0.0))
        .collect();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| m[i * n + c].norm().total_cmp(&m[j * n + c].norm()))?;
        if m[p * n + c].norm() == 0.0 {
            return None;
        }
        if p != c {
            for j in 0..n {
                m.swap(p * n + j, c * n + j);
                inv.swap(p * n + j, c * n + j);
            }
        }
        let d = c64::new(1.0, 0.0) / m[c * n + c];
        for j in 0..n {
            m[c * n + j] *= d;
            inv[c * n + j] *= d;
        }
        for i in 0..n {
            if i == c {
                continue;
            }
            let f = m[i * n + c];
            if f == c64::new(0.0, 0.0) {
                continue;
            }
            for j in 0..n {
                let (mc, ic) = (m[c * n + j], inv[c * n + j]);
                m[i * n + j] -= f * mc;
                inv[i * n + j] -= f * ic;
            }
        }
    }
    if inv.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
        Some(Mat::from_fn(n, n, |i, j| inv[i * n + j]))
    } else {
        None
    }
}

impl Condensed {
    /// Condenses `sys` at `speed` for base frequency speed/ν and `h` harmonics onto `coords`.
    pub fn new(
        sys: &dyn HbSystem,
        coords: &[usize],
        speed: f64,
        nu: usize,
        h: usize,
    ) -> Result<Condensed> {
        let n = sys.dim();
        if !(speed.is_finite() && speed > 0.0) {
            return Err(Error::Argument(format!(
                "harmonic balance: the rotor speed {speed} rad/s must be finite and > 0"
            )));
        }
        let omega = speed / nu as f64;
        let lin = sys.linear(speed)?;
        let (kl, ku) = (lin.k.kl, lin.k.ku);
        for (name, b) in [("M", &lin.m), ("D", &lin.d), ("K", &lin.k)] {
            if b.n != n || b.kl != kl || b.ku != ku {
                return Err(Error::Argument(format!(
                    "harmonic balance: {name} is banded {}×{} (kl {}, ku {}), expected {n}×{n} in the layout of K (kl {kl}, ku {ku})",
                    b.n, b.n, b.kl, b.ku
                )));
            }
        }
        let mut force: Vec<Option<Vec<c64>>> = vec![None; h + 1];
        for e in sys.excitations(speed)? {
            let k = harmonic_of_order(e.order, nu, h, &e.label)?;
            let f = force[k].get_or_insert_with(|| vec![c64::new(0.0, 0.0); n]);
            for &(i, v) in &e.values {
                if i >= n {
                    return Err(Error::Argument(format!(
                        "harmonic balance: {} acts on coordinate {i} of {n}",
                        e.label
                    )));
                }
                // A constant force is the real part of its amplitude.
                f[i] += if k == 0 { c64::new(v.re, 0.0) } else { v };
            }
        }
        let scale = (0..n)
            .map(|i| lin.k.get(i, i).abs() + omega * omega * lin.m.get(i, i).abs())
            .fold(0.0, f64::max);
        let kappa: Vec<f64> = coords
            .iter()
            .map(|&c| {
                let v = lin.k.get(c, c).abs() + omega * omega * lin.m.get(c, c).abs();
                v.max(1e-12 * scale).max(f64::MIN_POSITIVE.sqrt())
            })
            .collect();
        let nc = coords.len();
        let mut z = BandMatrix::<c64>::zeros(n, kl, ku);
        let mut lus = Vec::with_capacity(h + 1);
        let mut lambda = Vec::with_capacity(h + 1);
        let mut p = Vec::with_capacity(h + 1);
        let mut rhs = vec![c64::new(0.0, 0.0); n];
        for k in 0..=h {
            let w = k as f64 * omega;
            fill(&lin, w, coords, &kappa, &mut z);
            let mut lu = BandLu::empty();
            lu.factor(&z).map_err(|e| {
                Error::Numerical(format!(
                    "harmonic balance: dynamic stiffness at speed {speed} rad/s, harmonic {k} ({w} rad/s): {e}"
                ))
            })?;
            let mut hk = Mat::<c64>::zeros(nc, nc);
            for (j, &cj) in coords.iter().enumerate() {
                rhs.fill(c64::new(0.0, 0.0));
                rhs[cj] = c64::new(1.0, 0.0);
                lu.solve_in_place(&mut rhs);
                for (i, &ci) in coords.iter().enumerate() {
                    hk[(i, j)] = rhs[ci];
                }
            }
            let lk = invert(&hk).ok_or_else(|| {
                Error::Numerical(format!(
                    "harmonic balance: the receptance at the nonlinear DOFs is singular at speed {speed} rad/s, harmonic {k}"
                ))
            })?;
            let mut pk = vec![c64::new(0.0, 0.0); nc];
            if let Some(f) = &force[k] {
                rhs.copy_from_slice(f);
                lu.solve_in_place(&mut rhs);
                for (i, pi) in pk.iter_mut().enumerate() {
                    *pi = (0..nc).map(|j| lk[(i, j)] * rhs[coords[j]]).sum();
                }
            }
            lus.push(lu);
            lambda.push(lk);
            p.push(pk);
        }
        Ok(Condensed {
            speed,
            omega,
            h,
            coords: coords.to_vec(),
            kappa,
            lambda,
            p,
            lu: lus,
            force,
            linear: lin,
        })
    }

    /// The response harmonics Q_k (k = 0..=H, every coordinate, q = Re Σ Q_k e^{ikωt}) for the
    /// nonlinear force harmonics `g` (real block layout on the nonlinear coordinates, without
    /// κ) at the nonlinear-coordinate harmonics `x`.
    pub fn recover(&self, x: &[f64], g: &[f64]) -> Vec<Vec<c64>> {
        let nc = self.coords.len();
        let n = self.linear.k.n;
        let at = |block: usize, j: usize| g[block * nc + j] + self.kappa[j] * x[block * nc + j];
        (0..=self.h)
            .map(|k| {
                let mut rhs = match &self.force[k] {
                    Some(f) => f.clone(),
                    None => vec![c64::new(0.0, 0.0); n],
                };
                for (j, &c) in self.coords.iter().enumerate() {
                    rhs[c] += if k == 0 {
                        c64::new(at(0, j), 0.0)
                    } else {
                        c64::new(at(2 * k - 1, j), -at(2 * k, j))
                    };
                }
                self.lu[k].solve_in_place(&mut rhs);
                rhs
            })
            .collect()
    }
}
