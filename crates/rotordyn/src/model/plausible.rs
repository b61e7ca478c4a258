//! Plausibility of a valid model: values that are allowed but that a unit slip usually
//! produces (a diameter typed in millimetres, a modulus in GPa), reported as warnings.
//!
//! The bounds are wide on purpose, so a real machine never trips them: the heaviest
//! turbine-generator trains weigh a few hundred tonnes and are some 60 m long, solid steel
//! shafts stay below 3 m in diameter, engineering solids have densities from about 900 kg/m³
//! (polymers) to 19 300 kg/m³ (tungsten) and Young's moduli from about 1 GPa (polymers) to
//! 1.2 TPa (diamond). A unit slip moves a value by a factor of 1000 or more, far outside them.

use super::Model;

/// Total mass above which a rotor is taken for a unit slip, kg (1000 t).
pub const MAX_PLAUSIBLE_MASS_KG: f64 = 1.0e6;
/// Rotor length above which a rotor is taken for a unit slip, m.
pub const MAX_PLAUSIBLE_LENGTH_M: f64 = 200.0;
/// Shaft outer diameter above which an element is taken for a unit slip, m.
pub const MAX_PLAUSIBLE_DIAMETER_M: f64 = 10.0;
/// Range of plausible densities, kg/m³.
pub const PLAUSIBLE_DENSITY: (f64, f64) = (500.0, 25_000.0);
/// Range of plausible Young's moduli, Pa.
pub const PLAUSIBLE_MODULUS: (f64, f64) = (1.0e8, 1.5e12);

impl Model {
    /// Warnings about values a unit slip usually produces; empty for a plausible model.
    pub fn plausibility_warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let mass = self.total_mass();
        if mass > MAX_PLAUSIBLE_MASS_KG {
            w.push(format!(
                "rotor mass {mass:.4e} kg ({:.0} t) is implausible for a machine (limit \
                 {MAX_PLAUSIBLE_MASS_KG:.0e} kg): are lengths and diameters in metres?",
                mass / 1000.0
            ));
        }
        let length = self.node_positions().last().copied().unwrap_or(0.0);
        if length > MAX_PLAUSIBLE_LENGTH_M {
            w.push(format!(
                "rotor length {length:.4e} m is implausible (limit {MAX_PLAUSIBLE_LENGTH_M} m): \
                 are lengths in metres?"
            ));
        }
        // One warning per field and kind, naming the first element that shows it.
        let mut seen = [false; 3];
        for (i, e) in self.shaft.iter().enumerate() {
            let od = e.od_left.max(e.od_right);
            let loc = format!("shaft element {i} (node {})", e.node);
            if !seen[0] && od > MAX_PLAUSIBLE_DIAMETER_M {
                seen[0] = true;
                w.push(format!(
                    "{loc}: outer diameter {od} m is implausible (limit \
                     {MAX_PLAUSIBLE_DIAMETER_M} m): diameters are in metres"
                ));
            }
            let (lo, hi) = PLAUSIBLE_DENSITY;
            let rho = e.material.rho;
            if !seen[1] && !(lo..=hi).contains(&rho) {
                seen[1] = true;
                w.push(format!(
                    "{loc}: material '{}' density {rho} kg/m³ is outside the range of \
                     engineering solids ({lo}..{hi} kg/m³): density is in kg/m³",
                    e.material.name
                ));
            }
            let (lo, hi) = PLAUSIBLE_MODULUS;
            let ym = e.material.e;
            // A soft layer beside a stiff element on the same node is a mass-only layer (ROSS
            // models impeller hubs so, with E = 1 psi), not a unit slip.
            let layer = ym < lo
                && self
                    .shaft
                    .iter()
                    .any(|o| o.node == e.node && (lo..=hi).contains(&o.material.e));
            if !seen[2] && !layer && !(lo..=hi).contains(&ym) {
                seen[2] = true;
                w.push(format!(
                    "{loc}: material '{}' Young's modulus {ym:e} Pa is outside the range of \
                     engineering solids ({lo:e}..{hi:e} Pa): the modulus is in Pa, not GPa or MPa",
                    e.material.name
                ));
            }
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use crate::model::examples;

    #[test]
    fn the_built_in_rotors_are_plausible() {
        assert!(examples::friswell_5_9_1(6)
            .plausibility_warnings()
            .is_empty());
        assert!(examples::brsb().plausibility_warnings().is_empty());
    }

    #[test]
    fn a_diameter_in_millimetres_is_flagged() {
        let mut m = examples::friswell_5_9_1(6);
        for e in &mut m.shaft {
            e.od_left *= 1000.0;
            e.od_right *= 1000.0;
        }
        let w = m.plausibility_warnings();
        assert!(w.iter().any(|s| s.contains("rotor mass")), "{w:?}");
        assert!(w.iter().any(|s| s.contains("outer diameter 50 m")), "{w:?}");
    }

    #[test]
    fn a_modulus_in_gpa_and_a_density_in_g_per_cm3_are_flagged() {
        let mut m = examples::friswell_5_9_1(6);
        m.shaft[2].material.e = 211.0;
        m.shaft[3].material.rho = 7.81;
        let w = m.plausibility_warnings();
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[0].contains("shaft element 2") && !w[0].contains("density"),
            "{w:?}"
        );
        assert!(w
            .iter()
            .any(|s| s.contains("shaft element 3") && s.contains("density 7.81")));
        assert!(
            w.iter().any(|s| s.contains("Young's modulus 2.11e2 Pa")),
            "{w:?}"
        );
    }

    #[test]
    fn a_soft_mass_layer_beside_a_stiff_element_is_not_flagged() {
        let mut m = examples::friswell_5_9_1(6);
        let mut layer = m.shaft[2].clone();
        layer.material.e = 6894.75;
        m.shaft.push(layer.clone());
        assert!(m.plausibility_warnings().is_empty());
        // The same soft element alone on its node is flagged.
        m.shaft[2].material.e = 6894.75;
        assert_eq!(m.plausibility_warnings().len(), 1);
    }
}
