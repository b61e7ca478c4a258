//! The inertial torque of a run-up on the torsion DOFs. They are twists relative to the
//! imposed rotation Ωt, so the rigid spin's acceleration Ω̇ e_rz (1 on every rz) loads the
//! system with −(M e_rz) Ω̇: the shaft's consistent polar inertia and the disks' Ip. A rotor
//! free in torsion would drift under it (φ̈ = −Ω̇); a `[[drive]]` carries it to the motor.

use crate::assembly::RotorSystem;
use crate::error::{Error, Result};
use crate::integrate::SpeedProfile;

/// The rigid spin's mass column M e_rz in a system's coordinates, and whether a drive
/// restrains torsion.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpinLoad {
    /// M₀ e_rz (empty when the system has no torsion DOFs).
    pub(crate) m_erz: Vec<f64>,
    /// True when a drive ties the torsion DOFs to the motor.
    pub(crate) restrained: bool,
}

impl SpinLoad {
    /// The full finite-element rotor's column.
    pub(crate) fn of(sys: &RotorSystem) -> SpinLoad {
        let rz = sys.torsion_dofs();
        let m_erz = if rz.is_empty() {
            vec![]
        } else {
            (0..sys.n())
                .map(|i| rz.iter().map(|&j| sys.m0[(i, j)]).sum())
                .collect()
        };
        SpinLoad {
            m_erz,
            restrained: !sys.drives().is_empty(),
        }
    }

    /// The same load in reduced coordinates, `project` mapping a full force vector f to Tᵀ f.
    pub(crate) fn projected(&self, project: impl Fn(&Vec<f64>) -> Vec<f64>) -> SpinLoad {
        SpinLoad {
            m_erz: if self.m_erz.is_empty() {
                vec![]
            } else {
                project(&self.m_erz)
            },
            restrained: self.restrained,
        }
    }

    /// Errors on a varying speed with torsion DOFs that nothing restrains.
    pub(crate) fn check(&self, speed: &SpeedProfile) -> Result<()> {
        check(!self.m_erz.is_empty(), self.restrained, speed)
    }
}

/// `x` with at most six decimals and no trailing zeros, for messages.
fn short(x: f64) -> String {
    let s = format!("{x:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn check(torsion: bool, restrained: bool, speed: &SpeedProfile) -> Result<()> {
    match speed.first_ramp() {
        Some((from, to)) if torsion && !restrained => Err(Error::invalid(
            "transient",
            "speed",
            format!(
                "{} → {} rad/s ({:.1} → {:.1} rpm)",
                short(from),
                short(to),
                crate::units::rad_s_to_rpm(from),
                crate::units::rad_s_to_rpm(to)
            ),
            "a varying speed applies the inertial torque −J Ω̇ to the torsion DOFs, and \
                 this rotor is free in torsion (its twist would drift, φ̈ = −Ω̇); add a \
                 [[drive]] (the motor coupling) on a shaft node, or switch torsion off \
                 ([dofs] torsion = false); from the command line (e.g. for a ROSS file): \
                 --drive NODE:K:C or --no-torsion",
        )),
        _ => Ok(()),
    }
}

/// Errors when `speed` varies while `sys` has torsion DOFs and no `[[drive]]` restrains them.
pub fn check_run_up(sys: &RotorSystem, speed: &SpeedProfile) -> Result<()> {
    check(
        !sys.torsion_dofs().is_empty(),
        !sys.drives().is_empty(),
        speed,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_varying_speed_of_a_free_torsion_rotor_is_refused() {
        let ramp = |from, to| SpeedProfile::Linear {
            from,
            to,
            duration: 1.0,
        };
        let constant = SpeedProfile::Constant(100.0);
        // (torsion DOFs, restrained, profile) → refused?
        for (torsion, restrained, speed, refused) in [
            (true, false, ramp(10.0, 100.0), true),
            (true, false, ramp(100.0, 10.0), true),
            (true, false, ramp(50.0, 50.0), false),
            (true, false, constant, false),
            (true, true, ramp(10.0, 100.0), false),
            (false, false, ramp(10.0, 100.0), false),
        ] {
            let r = check(torsion, restrained, &speed);
            assert_eq!(r.is_err(), refused, "{torsion} {restrained} {speed:?}");
        }
        let e = check(true, false, &ramp(10.0, 104.719755)).unwrap_err();
        assert!(
            e.to_string().contains("speed = 10 → 104.719755 rad/s"),
            "{e}"
        );
    }
}
