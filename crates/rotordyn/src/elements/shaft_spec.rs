//! What a shaft element is made of: its material and geometry (the model layer composes these).

use serde::Serialize;

/// An isotropic elastic material.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Material {
    /// Name used in the model file.
    pub name: String,
    /// Young's modulus, Pa.
    pub e: f64,
    /// Shear modulus, Pa.
    pub g: f64,
    /// Density, kg/m³.
    pub rho: f64,
}

impl Material {
    /// Poisson's ratio ν = E/(2G) − 1.
    pub fn poisson(&self) -> f64 {
        self.e / (2.0 * self.g) - 1.0
    }
}

/// One Timoshenko shaft element between node `node` and `node + 1`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ShaftElement {
    /// Left node index.
    pub node: usize,
    /// Length, m.
    pub length: f64,
    /// Inner diameter at the left end, m.
    pub id_left: f64,
    /// Outer diameter at the left end, m.
    pub od_left: f64,
    /// Inner diameter at the right end, m.
    pub id_right: f64,
    /// Outer diameter at the right end, m.
    pub od_right: f64,
    /// Material.
    pub material: Material,
    /// Include shear deformation.
    pub shear: bool,
    /// Include rotary inertia.
    pub rotary_inertia: bool,
    /// Include gyroscopic terms.
    pub gyroscopic: bool,
    /// Shear coefficient; `None` means Cowper's formula.
    pub shear_coefficient: Option<f64>,
    /// Mass-proportional damping factor α (C_e = α M_e + β K_e), 1/s.
    pub alpha: f64,
    /// Stiffness-proportional damping factor β, s.
    pub beta: f64,
    /// Axial force P, N (tension positive): adds the geometric stiffness P∫N_w'ᵀN_w' dz
    /// (see docs/theory/shaft-element.md).
    pub axial_force: f64,
    /// Label shown in messages.
    pub tag: String,
}
