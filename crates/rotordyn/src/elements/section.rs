//! Annular cross-sections of shaft elements, possibly tapered.

use super::shaft_spec::ShaftElement;
use std::f64::consts::PI;

/// Geometry of an annular section, linear in diameter along the element.
#[derive(Debug, Clone, Copy)]
pub struct Section {
    /// Inner and outer diameter at the left end, m.
    pub left: (f64, f64),
    /// Inner and outer diameter at the right end, m.
    pub right: (f64, f64),
}

/// Section properties at one point.
#[derive(Debug, Clone, Copy)]
pub struct SectionProps {
    /// Area, m².
    pub area: f64,
    /// Second moment of area about a diameter, m⁴.
    pub inertia: f64,
    /// Inner radius / outer radius.
    pub radius_ratio: f64,
}

impl Section {
    /// The section of a shaft element.
    pub fn of_element(e: &ShaftElement) -> Section {
        Section {
            left: (e.id_left, e.od_left),
            right: (e.id_right, e.od_right),
        }
    }

    /// Properties at ξ ∈ [0, 1] along the element.
    pub fn at(&self, xi: f64) -> SectionProps {
        let di = self.left.0 + (self.right.0 - self.left.0) * xi;
        let d = self.left.1 + (self.right.1 - self.left.1) * xi;
        SectionProps {
            area: PI / 4.0 * (d * d - di * di),
            inertia: PI / 64.0 * (d.powi(4) - di.powi(4)),
            radius_ratio: if d > 0.0 { di / d } else { 0.0 },
        }
    }

    /// Mean area over the element, m² (exact for linear taper).
    pub fn mean_area(&self) -> f64 {
        let m = |a: f64, b: f64| (a * a + a * b + b * b) / 3.0;
        PI / 4.0 * (m(self.left.1, self.right.1) - m(self.left.0, self.right.0))
    }

    /// Mean second moment of area over the element, m⁴ (6-point Gauss, exact for linear taper).
    pub fn mean_inertia(&self) -> f64 {
        super::quadrature::gauss6()
            .iter()
            .map(|(x, w)| w * self.at(*x).inertia)
            .sum()
    }

    /// True when the two ends differ.
    pub fn is_tapered(&self) -> bool {
        self.left != self.right
    }
}

/// Cowper's (1966) shear coefficient of a hollow circle with radius ratio m and Poisson's ratio ν.
pub fn cowper_shear_coefficient(nu: f64, m: f64) -> f64 {
    let a = (1.0 + m * m).powi(2);
    6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m * m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cowper_solid_section() {
        // REFERENCES §1: solid section, ν = 0.3 gives κ = 0.88636.
        assert!((cowper_shear_coefficient(0.3, 0.0) - 0.88636).abs() < 5e-6);
    }

    #[test]
    fn thin_tube_limit() {
        // Cowper: thin-walled tube (m → 1) gives κ = 2(1+ν)/(4+3ν).
        let nu = 0.3;
        let k = cowper_shear_coefficient(nu, 1.0);
        assert!((k - 2.0 * (1.0 + nu) / (4.0 + 3.0 * nu)).abs() < 1e-12);
    }

    #[test]
    fn mean_area_of_cone_matches_quadrature() {
        let s = Section {
            left: (0.01, 0.05),
            right: (0.02, 0.09),
        };
        let q: f64 = crate::elements::quadrature::gauss6()
            .iter()
            .map(|(x, w)| w * s.at(*x).area)
            .sum();
        assert!((q - s.mean_area()).abs() < 1e-15);
    }
}

/// Hutchinson's (2001) shear coefficient of a hollow circle with radius ratio m and Poisson's ratio ν.
pub fn hutchinson_shear_coefficient(nu: f64, m: f64) -> f64 {
    let m2 = m * m;
    let m4 = m2 * m2;
    let num = 6.0 * (1.0 + m2).powi(2) * (1.0 + nu).powi(2);
    let den = (7.0 + 34.0 * m2 + 7.0 * m4)
        + nu * (12.0 + 48.0 * m2 + 12.0 * m4)
        + nu * nu * (4.0 + 16.0 * m2 + 4.0 * m4);
    num / den
}
