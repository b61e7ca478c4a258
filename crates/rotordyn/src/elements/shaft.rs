//! Timoshenko shaft element (Nelson 1980; Friswell et al. 2010, ch. 5), possibly tapered.
//!
//! Lateral bending uses the interdependent cubic/quadratic Timoshenko interpolation with the
//! shear parameter φ = 12EI/(κGAL²) of the element's mean section; section properties vary
//! along tapered elements and all matrices are integrated by 6-point Gauss quadrature, which
//! is exact for uniform and linearly tapered elements. Torsion and axial motion use linear
//! interpolation. See docs/theory/shaft-element.md.

use super::quadrature::gauss6;
use super::section::{cowper_shear_coefficient, Section};
pub use super::shaft_spec::{Material, ShaftElement};
use super::{zero12, Mat12};

/// Per-plane 4×4 matrix over `[w1, θ1, w2, θ2]` with θ = dw/dz.
pub type Mat4 = [[f64; 4]; 4];

/// The matrices of one shaft element in local 12-DOF ordering.
#[derive(Debug, Clone)]
pub struct ShaftMatrices {
    /// Mass (translational + rotary inertia, torsional and axial inertia).
    pub m: Mat12,
    /// Stiffness (bending + shear, torsion, axial).
    pub k: Mat12,
    /// Gyroscopic matrix, multiplied by the spin speed Ω in the equations.
    pub g: Mat12,
}

/// Local indices and signs of the x–z bending plane: (u, ry) with ry = du/dz.
const PLANE_X: ([usize; 4], [f64; 4]) = ([0, 4, 6, 10], [1.0, 1.0, 1.0, 1.0]);
/// Local indices and signs of the y–z bending plane: (v, rx) with rx = −dv/dz.
const PLANE_Y: ([usize; 4], [f64; 4]) = ([1, 3, 7, 9], [1.0, -1.0, 1.0, -1.0]);

/// Timoshenko shape functions of deflection and its ξ-derivative, and of rotation and its
/// ξ-derivative, at ξ for an element of length `l` and shear parameter `phi`.
pub fn shape_functions(xi: f64, l: f64, phi: f64) -> ([f64; 4], [f64; 4], [f64; 4], [f64; 4]) {
    let f = 1.0 / (1.0 + phi);
    let x2 = xi * xi;
    let x3 = x2 * xi;
    let nw = [
        f * (1.0 - 3.0 * x2 + 2.0 * x3 + phi * (1.0 - xi)),
        f * l * (xi - 2.0 * x2 + x3 + phi * (xi - x2) / 2.0),
        f * (3.0 * x2 - 2.0 * x3 + phi * xi),
        f * l * (-x2 + x3 + phi * (x2 - xi) / 2.0),
    ];
    let dnw = [
        f * (-6.0 * xi + 6.0 * x2 - phi),
        f * l * (1.0 - 4.0 * xi + 3.0 * x2 + phi * (1.0 - 2.0 * xi) / 2.0),
        f * (6.0 * xi - 6.0 * x2 + phi),
        f * l * (-2.0 * xi + 3.0 * x2 + phi * (2.0 * xi - 1.0) / 2.0),
    ];
    let nt = [
        f * 6.0 * (x2 - xi) / l,
        f * (1.0 - 4.0 * xi + 3.0 * x2 + phi * (1.0 - xi)),
        f * 6.0 * (xi - x2) / l,
        f * (-2.0 * xi + 3.0 * x2 + phi * xi),
    ];
    let dnt = [
        f * 6.0 * (2.0 * xi - 1.0) / l,
        f * (-4.0 + 6.0 * xi - phi),
        f * 6.0 * (1.0 - 2.0 * xi) / l,
        f * (-2.0 + 6.0 * xi + phi),
    ];
    (nw, dnw, nt, dnt)
}

/// Per-plane matrices of a bending element.
#[derive(Debug, Clone, Copy)]
pub struct PlaneMatrices {
    /// Stiffness (bending + shear).
    pub k: Mat4,
    /// Translational mass.
    pub mt: Mat4,
    /// Rotary inertia (zero when switched off).
    pub mr: Mat4,
    /// ∫ρI NθᵀNθ, used by the gyroscopic matrix whatever the rotary-inertia switch.
    pub polar: Mat4,
    /// The shear parameter φ used.
    pub phi: f64,
}

/// Shear coefficient of an element: its own or Cowper's at the mean radius ratio.
pub fn shear_coefficient(e: &ShaftElement) -> f64 {
    e.shear_coefficient.unwrap_or_else(|| {
        let s = Section::of_element(e);
        let m = 0.5 * (s.at(0.0).radius_ratio + s.at(1.0).radius_ratio);
        cowper_shear_coefficient(e.material.poisson(), m)
    })
}

/// The shear parameter φ = 12EI/(κGAL²) of the mean section (0 with shear switched off).
pub fn shear_parameter(e: &ShaftElement) -> f64 {
    if !e.shear {
        return 0.0;
    }
    let s = Section::of_element(e);
    let mat = &e.material;
    12.0 * mat.e * s.mean_inertia()
        / (shear_coefficient(e) * mat.g * s.mean_area() * e.length * e.length)
}

/// Bending matrices of one plane by Gauss quadrature.
pub fn plane_matrices(e: &ShaftElement) -> PlaneMatrices {
    let s = Section::of_element(e);
    let l = e.length;
    let mat = &e.material;
    let phi = shear_parameter(e);
    let kappa = shear_coefficient(e);
    let mut out = PlaneMatrices {
        k: [[0.0; 4]; 4],
        mt: [[0.0; 4]; 4],
        mr: [[0.0; 4]; 4],
        polar: [[0.0; 4]; 4],
        phi,
    };
    for (xi, w) in gauss6() {
        let p = s.at(xi);
        let (nw, dnw, nt, dnt) = shape_functions(xi, l, phi);
        let ei = mat.e * p.inertia;
        let gak = kappa * mat.g * p.area;
        let rho_a = mat.rho * p.area;
        let rho_i = mat.rho * p.inertia;
        for a in 0..4 {
            let ga = dnw[a] / l - nt[a];
            for b in 0..4 {
                let gb = dnw[b] / l - nt[b];
                let mut k = ei * (dnt[a] / l) * (dnt[b] / l);
                if e.shear {
                    k += gak * ga * gb;
                }
                out.k[a][b] += w * l * k;
                out.mt[a][b] += w * l * rho_a * nw[a] * nw[b];
                out.polar[a][b] += w * l * rho_i * nt[a] * nt[b];
            }
        }
    }
    if e.rotary_inertia {
        out.mr = out.polar;
    }
    out
}

/// Adds a per-plane matrix into both bending planes of a 12×12 matrix.
fn add_both_planes(target: &mut Mat12, p: &Mat4) {
    for (idx, sign) in [PLANE_X, PLANE_Y] {
        for a in 0..4 {
            for b in 0..4 {
                target[idx[a]][idx[b]] += sign[a] * sign[b] * p[a][b];
            }
        }
    }
}

/// All matrices of a shaft element in local 12-DOF ordering.
pub fn shaft_matrices(e: &ShaftElement) -> ShaftMatrices {
    let pm = plane_matrices(e);
    let mut m = zero12();
    let mut k = zero12();
    let mut g = zero12();
    add_both_planes(&mut k, &pm.k);
    add_both_planes(&mut m, &pm.mt);
    add_both_planes(&mut m, &pm.mr);
    if e.gyroscopic {
        // rx-field = −Σ sign_y·q_y·Nθ, ry-field = Σ q_x·Nθ; G = 2(P_yᵀ R P_x − P_xᵀ R P_y).
        let (ix, _) = PLANE_X;
        let (iy, sy) = PLANE_Y;
        for a in 0..4 {
            for b in 0..4 {
                let r = 2.0 * pm.polar[a][b];
                g[iy[a]][ix[b]] += -sy[a] * r;
                g[ix[a]][iy[b]] += sy[b] * r;
            }
        }
    }
    // Torsion (rz: 5, 11) and axial (z: 2, 8), linear interpolation.
    let s = Section::of_element(e);
    let l = e.length;
    let mat = &e.material;
    let (mut gj, mut ea, mut rj, mut ra) = (0.0, 0.0, [[0.0; 2]; 2], [[0.0; 2]; 2]);
    for (xi, w) in gauss6() {
        let p = s.at(xi);
        gj += w * mat.g * 2.0 * p.inertia;
        ea += w * mat.e * p.area;
        let n = [1.0 - xi, xi];
        for a in 0..2 {
            for b in 0..2 {
                rj[a][b] += w * l * mat.rho * 2.0 * p.inertia * n[a] * n[b];
                ra[a][b] += w * l * mat.rho * p.area * n[a] * n[b];
            }
        }
    }
    for (idx, stiff, mass) in [([5usize, 11usize], gj / l, rj), ([2, 8], ea / l, ra)] {
        for a in 0..2 {
            for b in 0..2 {
                let sgn = if a == b { 1.0 } else { -1.0 };
                k[idx[a]][idx[b]] += sgn * stiff;
                m[idx[a]][idx[b]] += mass[a][b];
            }
        }
    }
    if e.axial_force != 0.0 {
        let kg = geometric_stiffness(e);
        for a in 0..12 {
            for b in 0..12 {
                k[a][b] += kg[a][b];
            }
        }
    }
    ShaftMatrices { m, k, g }
}

/// Geometric (stress-stiffening) matrix of an element under axial force P (tension
/// positive), from the second-order strain energy V = ½P∫(u'² + v'²) dz with the element's
/// Timoshenko interpolation of the deflections u, v.
pub fn geometric_stiffness(e: &ShaftElement) -> Mat12 {
    let l = e.length;
    let phi = shear_parameter(e);
    // kp = ∫ N_w'ᵀ N_w' dz.
    let mut kp = [[0.0; 4]; 4];
    for (xi, w) in gauss6() {
        let (_, dnw, _, _) = shape_functions(xi, l, phi);
        for r in 0..4 {
            for c in 0..4 {
                kp[r][c] += w * l * (dnw[r] / l) * (dnw[c] / l);
            }
        }
    }
    let mut k = zero12();
    add_both_planes(&mut k, &kp.map(|r| r.map(|v| e.axial_force * v)));
    k
}

#[cfg(test)]
mod tests;
