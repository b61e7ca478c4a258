//! Refusal of a run-up on a bladed system whose twist nothing restrains.

use crate::assembly::bladed::BladedSystem;
use crate::error::{Error, Result};
use crate::integrate::SpeedProfile;

/// Errors on a varying speed when the rotor's torsion coordinates are free: the rigid twist
/// e (1 on every torsion coordinate) meets no stiffness (K e = 0), so the run-up torque
/// −M e Ω̇ would make it drift (φ̈ = −Ω̇) instead of loading a drive.
pub(super) fn check_torsion_restrained(sys: &BladedSystem, speed: &SpeedProfile) -> Result<()> {
    let Some((from, to)) = speed.first_ramp() else {
        return Ok(());
    };
    if sys.torsion.is_empty() {
        return Ok(());
    }
    let nr = sys.n_rotor();
    let scale = (0..nr).map(|i| sys.k[(i, i)].abs()).fold(0.0, f64::max);
    let ke = (0..nr)
        .map(|i| {
            sys.torsion
                .iter()
                .map(|&j| sys.k[(i, j)])
                .sum::<f64>()
                .abs()
        })
        .fold(0.0, f64::max);
    // Round-off of a sum of O(scale) entries that cancel is ~1e-16 scale: 1e-10 is free.
    if ke <= 1e-10 * scale {
        return Err(Error::invalid(
            "transient",
            "speed",
            format!(
                "{from} → {to} rad/s ({:.1} → {:.1} rpm)",
                crate::units::rad_s_to_rpm(from),
                crate::units::rad_s_to_rpm(to)
            ),
            "a varying speed loads the torsion coordinates with −J Ω̇, and nothing restrains \
             this rotor's twist (it would drift); add a [[drive]] (the motor coupling) or \
             switch torsion off",
        ));
    }
    Ok(())
}
