//! Rotating, linearly tapered, cantilevered blade discretised with Timoshenko beam elements.
//!
//! The blade runs radially from its root at radius R_d (x = 0) to its tip (x = L). Each node
//! carries the bending deflection w and the section rotation θ (θ = dw/dx without shear) in
//! one bending direction. The equation of motion at spin speed Ω is
//! M q̈ + [K + Ω²(K_G − M_s)] q = Q, with M the consistent mass, K the bending and shear
//! stiffness, K_G = ∫T̂ N_w'ᵀN_w' the centrifugal stiffening and M_s the spin softening
//! (translational mass in the plane of rotation, rotary inertia out of it).
//! See docs/theory/blade.md; the staggered blade bending in both directions is in
//! [`staggered`] (docs/theory/blade-stagger.md).

mod staggered;
pub use staggered::staggered_blade_matrices;

use faer::Mat;
use serde::{Deserialize, Serialize};

use super::quadrature::gauss6;
use super::shaft::shape_functions;
use crate::error::{Error, Result};

/// Bending direction of the blade model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// In the plane of rotation (the paper's u(x, t)): the width b is the bending depth.
    InPlane,
    /// Along the spin axis (flapwise): the thickness h is the bending depth.
    OutOfPlane,
}

/// What one blade DOF of a node is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BladeDof {
    /// In-plane (tangential) deflection u.
    U,
    /// Section rotation of the in-plane bending, θu (= u' without shear).
    ThetaU,
    /// Out-of-plane (axial) deflection w.
    W,
    /// Section rotation of the out-of-plane bending, θw (= w' without shear).
    ThetaW,
}

impl BladeDof {
    /// Short name used in DOF names (`u`, `theta_u`, `w`, `theta_w`).
    pub fn name(self) -> &'static str {
        match self {
            BladeDof::U => "u",
            BladeDof::ThetaU => "theta_u",
            BladeDof::W => "w",
            BladeDof::ThetaW => "theta_w",
        }
    }
}

/// Geometry and material of one blade.
///
/// The rectangular section has the width b in the plane of rotation (tangential) and the
/// thickness h along the spin axis, both varying linearly from root to tip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BladeGeometry {
    /// Blade length l_b, m.
    pub length: f64,
    /// Radius of the blade root (disk radius R_d), m.
    pub root_radius: f64,
    /// Width at the root b0, m.
    pub width_root: f64,
    /// Width at the tip b1, m.
    pub width_tip: f64,
    /// Thickness at the root h0, m.
    pub thickness_root: f64,
    /// Thickness at the tip h1, m.
    pub thickness_tip: f64,
    /// Young's modulus, Pa.
    pub e: f64,
    /// Shear modulus, Pa.
    pub g: f64,
    /// Density, kg/m³.
    pub rho: f64,
    /// Number of beam elements.
    pub elements: usize,
    /// Include shear deformation (Timoshenko); off gives Euler–Bernoulli/Rayleigh.
    pub shear: bool,
    /// Include rotary inertia of the sections.
    pub rotary_inertia: bool,
}

/// Section properties at one radial position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeSection {
    /// Area b·h, m².
    pub area: f64,
    /// Second moment of area about the bending axis, m⁴.
    pub inertia: f64,
}

impl BladeGeometry {
    /// A uniform blade (b1 = b0, h1 = h0) with shear and rotary inertia switched on.
    #[allow(clippy::too_many_arguments)]
    pub fn uniform(
        length: f64,
        root_radius: f64,
        width: f64,
        thickness: f64,
        e: f64,
        g: f64,
        rho: f64,
        elements: usize,
    ) -> BladeGeometry {
        BladeGeometry {
            length,
            root_radius,
            width_root: width,
            width_tip: width,
            thickness_root: thickness,
            thickness_tip: thickness,
            e,
            g,
            rho,
            elements,
            shear: true,
            rotary_inertia: true,
        }
    }

    /// Checks every field; the error names the field, its value and what is allowed.
    pub fn validate(&self) -> Result<()> {
        let positive = [
            ("length", self.length),
            ("width_root", self.width_root),
            ("width_tip", self.width_tip),
            ("thickness_root", self.thickness_root),
            ("thickness_tip", self.thickness_tip),
            ("e", self.e),
            ("g", self.g),
            ("rho", self.rho),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid("blade", name, v, "a finite number > 0"));
            }
        }
        if !(self.root_radius.is_finite() && self.root_radius >= 0.0) {
            return Err(Error::invalid(
                "blade",
                "root_radius",
                self.root_radius,
                "a finite number ≥ 0",
            ));
        }
        if !(1..=5000).contains(&self.elements) {
            return Err(Error::invalid(
                "blade",
                "elements",
                self.elements,
                "a whole number from 1 to 5000",
            ));
        }
        Ok(())
    }

    /// Width taper ratio τ_b = 1 − b1/b0.
    pub fn tau_b(&self) -> f64 {
        1.0 - self.width_tip / self.width_root
    }

    /// Thickness taper ratio τ_h = 1 − h1/h0.
    pub fn tau_h(&self) -> f64 {
        1.0 - self.thickness_tip / self.thickness_root
    }

    /// Section at radial distance `x` from the root, bending in `dir`.
    pub fn section(&self, x: f64, dir: Direction) -> BladeSection {
        let s = x / self.length;
        let b = self.width_root * (1.0 - self.tau_b() * s);
        let h = self.thickness_root * (1.0 - self.tau_h() * s);
        let inertia = match dir {
            Direction::InPlane => h * b.powi(3) / 12.0,
            Direction::OutOfPlane => b * h.powi(3) / 12.0,
        };
        BladeSection {
            area: b * h,
            inertia,
        }
    }

    /// Coefficients c_k of ρA(s)(R_d + s) = Σ c_k s^k (k = 0…3).
    fn centrifugal_poly(&self) -> [f64; 4] {
        let l = self.length;
        let a0 = self.width_root * self.thickness_root;
        let (tb, th) = (self.tau_b(), self.tau_h());
        let a = [a0, -a0 * (tb + th) / l, a0 * tb * th / (l * l)];
        let r = self.root_radius;
        [
            self.rho * a[0] * r,
            self.rho * (a[0] + a[1] * r),
            self.rho * (a[1] + a[2] * r),
            self.rho * a[2],
        ]
    }

    /// Centrifugal force per unit Ω², T̂(x) = ∫ₓ^L ρA(s)(R_d + s) ds, kg·m (exact).
    pub fn centrifugal_force(&self, x: f64) -> f64 {
        let c = self.centrifugal_poly();
        let f = |s: f64| {
            (0..4)
                .map(|k| c[k] * s.powi(k as i32 + 1) / (k as f64 + 1.0))
                .sum::<f64>()
        };
        f(self.length) - f(x)
    }

    /// Shear coefficient of a rectangle (Cowper), from ν = E/(2G) − 1.
    pub fn shear_coefficient(&self) -> f64 {
        let nu = self.e / (2.0 * self.g) - 1.0;
        10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)
    }
}

/// Matrices of the whole blade over the DOFs of its nodes, root node 0 included: per node
/// [u, θu] (in-plane), [w, θw] (out-of-plane) or [u, θu, w, θw] (staggered), see `node_dofs`.
#[derive(Debug, Clone)]
pub struct BladeMatrices {
    /// Bending direction (`InPlane` for a staggered blade, which bends in both).
    pub direction: Direction,
    /// Stagger angle β, rad, of a blade bending in both directions (`None`: one direction).
    pub stagger: Option<f64>,
    /// The DOFs of each node, in order.
    pub node_dofs: Vec<BladeDof>,
    /// Consistent mass M_b (translational plus rotary inertia).
    pub m: Mat<f64>,
    /// Bending (and shear) stiffness K_b.
    pub k: Mat<f64>,
    /// Centrifugal stiffening K_G per unit Ω².
    pub kg: Mat<f64>,
    /// Spin softening M_s per unit Ω² (enters as −Ω²M_s).
    pub ms: Mat<f64>,
    /// P(N) = ∫ρA N_u dx of the in-plane deflection u, kg (zero for out-of-plane blades).
    pub p_n: Vec<f64>,
    /// P(rN) = ∫ρA (R_d + x) N_u dx, kg·m.
    pub p_rn: Vec<f64>,
    /// ∫ρA N_w dx of the out-of-plane deflection w, kg (zero for in-plane blades).
    pub p_w: Vec<f64>,
    /// ∫ρA (R_d + x) N_w dx, kg·m.
    pub p_rw: Vec<f64>,
    /// Blade mass m_b = ∫ρA dx, kg.
    pub mass: f64,
    /// First moment S1 = ∫ρA (R_d + x) dx about the spin axis, kg·m.
    pub s1: f64,
    /// Second moment S2 = ∫ρA (R_d + x)² dx about the spin axis, kg·m².
    pub s2: f64,
    /// Radial positions of the nodes from the root, m.
    pub x: Vec<f64>,
}

impl BladeMatrices {
    /// Number of DOFs including the root node.
    pub fn n(&self) -> usize {
        self.m.nrows()
    }

    /// Effective stiffness K_b + Ω²(K_G − M_s) at spin speed `omega` (rad/s).
    pub fn stiffness_at(&self, omega: f64) -> Mat<f64> {
        let n = self.n();
        let w2 = omega * omega;
        Mat::from_fn(n, n, |i, j| {
            self.k[(i, j)] + w2 * (self.kg[(i, j)] - self.ms[(i, j)])
        })
    }

    /// A matrix of a one-direction blade with its root DOFs (w0, θ0) removed.
    pub fn clamp(a: &Mat<f64>) -> Mat<f64> {
        Self::clamp_first(a, 2)
    }

    /// A matrix of this blade with the root node's DOFs removed: the clamped blade.
    pub fn clamp_root(&self, a: &Mat<f64>) -> Mat<f64> {
        Self::clamp_first(a, self.node_dofs.len())
    }

    /// `a` without its first `k` rows and columns.
    fn clamp_first(a: &Mat<f64>, k: usize) -> Mat<f64> {
        let n = a.nrows() - k;
        Mat::from_fn(n, n, |i, j| a[(i + k, j + k)])
    }
}

/// Shear parameter φ = 12EI/(κGAl²) of the element [x0, x0 + le] bending in `dir`, from its
/// mean section (0 without shear), as for the shaft.
fn shear_parameter(geo: &BladeGeometry, x0: f64, le: f64, dir: Direction) -> f64 {
    if !geo.shear {
        return 0.0;
    }
    let (a, b) = (geo.section(x0, dir), geo.section(x0 + le, dir));
    12.0 * geo.e * 0.5 * (a.inertia + b.inertia)
        / (geo.shear_coefficient() * geo.g * 0.5 * (a.area + b.area) * le * le)
}

/// Assembles the blade's matrices for bending in `dir` (root DOFs kept).
pub fn blade_matrices(geo: &BladeGeometry, dir: Direction) -> Result<BladeMatrices> {
    geo.validate()?;
    let ne = geo.elements;
    let n = 2 * (ne + 1);
    let le = geo.length / ne as f64;
    let kappa = geo.shear_coefficient();
    let mut m = Mat::<f64>::zeros(n, n);
    let mut k = Mat::<f64>::zeros(n, n);
    let mut kg = Mat::<f64>::zeros(n, n);
    let mut ms = Mat::<f64>::zeros(n, n);
    let mut p_n = vec![0.0; n];
    let mut p_rn = vec![0.0; n];
    let (mut mass, mut s1, mut s2) = (0.0, 0.0, 0.0);
    for e in 0..ne {
        let x0 = e as f64 * le;
        let phi = shear_parameter(geo, x0, le, dir);
        let off = 2 * e;
        // Six-point Gauss is exact here: the integrands are polynomials of degree ≤ 8.
        for (xi, wq) in gauss6() {
            let x = x0 + xi * le;
            let sec = geo.section(x, dir);
            let r = geo.root_radius + x;
            let (nw, dnw, nt, dnt) = shape_functions(xi, le, phi);
            let rho_a = geo.rho * sec.area;
            let rho_i = geo.rho * sec.inertia;
            let ei = geo.e * sec.inertia;
            let gak = kappa * geo.g * sec.area;
            let t = geo.centrifugal_force(x);
            let dl = wq * le;
            mass += dl * rho_a;
            s1 += dl * rho_a * r;
            s2 += dl * rho_a * r * r;
            for a in 0..4 {
                p_n[off + a] += dl * rho_a * nw[a];
                p_rn[off + a] += dl * rho_a * r * nw[a];
                let ga = dnw[a] / le - nt[a];
                for b in 0..4 {
                    let gb = dnw[b] / le - nt[b];
                    let mut kab = ei * (dnt[a] / le) * (dnt[b] / le);
                    if geo.shear {
                        kab += gak * ga * gb;
                    }
                    let mt = rho_a * nw[a] * nw[b];
                    let mr = if geo.rotary_inertia {
                        rho_i * nt[a] * nt[b]
                    } else {
                        0.0
                    };
                    k[(off + a, off + b)] += dl * kab;
                    m[(off + a, off + b)] += dl * (mt + mr);
                    kg[(off + a, off + b)] += dl * t * (dnw[a] / le) * (dnw[b] / le);
                    // In the plane of rotation the softening is the translational mass; out
                    // of it, the sections' rotary inertia (the section turns about an axis
                    // normal to the spin, see docs/theory/blade.md).
                    ms[(off + a, off + b)] += dl
                        * match dir {
                            Direction::InPlane => mt,
                            Direction::OutOfPlane => mr,
                        };
                }
            }
        }
    }
    // The coupling integrals belong to the deflection's direction.
    let zero = vec![0.0; n];
    let (p_n, p_rn, p_w, p_rw, node_dofs) = match dir {
        Direction::InPlane => (
            p_n,
            p_rn,
            zero.clone(),
            zero,
            vec![BladeDof::U, BladeDof::ThetaU],
        ),
        Direction::OutOfPlane => (
            zero.clone(),
            zero,
            p_n,
            p_rn,
            vec![BladeDof::W, BladeDof::ThetaW],
        ),
    };
    Ok(BladeMatrices {
        direction: dir,
        stagger: None,
        node_dofs,
        m,
        k,
        kg,
        ms,
        p_n,
        p_rn,
        p_w,
        p_rw,
        mass,
        s1,
        s2,
        x: (0..=ne).map(|i| i as f64 * le).collect(),
    })
}
