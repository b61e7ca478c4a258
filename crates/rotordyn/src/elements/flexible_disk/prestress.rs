//! Centrifugal membrane prestress of the spinning disk: the axisymmetric plane-stress
//! problem for u_r(r) with variable thickness, solved by quadratic finite elements on the
//! disk's radial mesh, with the bore free of radial traction and the blades' pull at the rim.

use faer::linalg::solvers::Solve;
use faer::Mat;

use super::ring::shape;
use super::DiskGeometry;
use crate::elements::quadrature::gauss6;

/// Membrane forces N_r = hσ_r and N_θ = hσ_θ (N/m) per Ω² at the six Gauss points of each
/// ring element.
#[derive(Debug, Clone)]
pub struct Prestress {
    values: Vec<[[f64; 2]; 6]>,
}

impl Prestress {
    /// No prestress (a disk at rest, or the geometric stiffness switched off).
    pub fn zero(geo: &DiskGeometry) -> Prestress {
        let ne = geo.mesh().r.len() - 1;
        Prestress {
            values: vec![[[0.0; 2]; 6]; ne],
        }
    }

    /// A prestress given as stresses `f(r) = (σ_r, σ_θ)` per Ω² (Pa·s²), e.g. a closed form.
    pub fn from_stress(geo: &DiskGeometry, f: impl Fn(f64) -> (f64, f64)) -> Prestress {
        let mesh = geo.mesh();
        let values = mesh
            .r
            .windows(2)
            .zip(mesh.h.windows(2))
            .map(|(r, h)| {
                gauss6().map(|(x, _)| {
                    let (sr, st) = f(r[0] + x * (r[1] - r[0]));
                    let hh = h[0] + x * (h[1] - h[0]);
                    [sr * hh, st * hh]
                })
            })
            .collect();
        Prestress { values }
    }

    /// The finite-element plane-stress solution for the centrifugal load ρΩ²r and the rim
    /// pull `geo.rim_pull` Ω² (bore free of radial traction).
    pub fn centrifugal(geo: &DiskGeometry) -> Prestress {
        let mesh = geo.mesh();
        let ne = mesh.r.len() - 1;
        let nn = 2 * ne + 1;
        let nu = geo.nu;
        let tau = 2.0 * std::f64::consts::PI;
        let mut k = Mat::<f64>::zeros(nn, nn);
        let mut f = Mat::<f64>::zeros(nn, 1);
        for e in 0..ne {
            let (r0, r1) = (mesh.r[e], mesh.r[e + 1]);
            let len = r1 - r0;
            for &(x, wt) in gauss6().iter() {
                let r = r0 + x * len;
                let h = mesh.h[e] + x * (mesh.h[e + 1] - mesh.h[e]);
                let a = geo.e * h / (1.0 - nu * nu);
                let da = tau * wt * len * r;
                let (n, dn) = shape(x, len);
                for i in 0..3 {
                    let (eri, eti) = (dn[i], n[i] / r);
                    f[(2 * e + i, 0)] += da * geo.rho * h * r * n[i];
                    for j in 0..3 {
                        let (erj, etj) = (dn[j], n[j] / r);
                        k[(2 * e + i, 2 * e + j)] +=
                            da * a * (eri * erj + eti * etj + nu * (eri * etj + eti * erj));
                    }
                }
            }
        }
        f[(nn - 1, 0)] += geo.rim_pull;
        let u = k.partial_piv_lu().solve(&f);
        let values = (0..ne)
            .map(|e| {
                let (r0, r1) = (mesh.r[e], mesh.r[e + 1]);
                let len = r1 - r0;
                gauss6().map(|(x, _)| {
                    let r = r0 + x * len;
                    let h = mesh.h[e] + x * (mesh.h[e + 1] - mesh.h[e]);
                    let a = geo.e * h / (1.0 - nu * nu);
                    let (n, dn) = shape(x, len);
                    let (mut ur, mut dur) = (0.0, 0.0);
                    for i in 0..3 {
                        ur += n[i] * u[(2 * e + i, 0)];
                        dur += dn[i] * u[(2 * e + i, 0)];
                    }
                    [a * (dur + nu * ur / r), a * (ur / r + nu * dur)]
                })
            })
            .collect();
        Prestress { values }
    }

    /// (N_r, N_θ) per Ω² at Gauss point `gp` of element `e`.
    pub fn at(&self, e: usize, gp: usize) -> (f64, f64) {
        let v = self.values[e][gp];
        (v[0], v[1])
    }
}
