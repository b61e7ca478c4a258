//! Torsional drive element: a spring–damper between a shaft node's torsion rz (the twist
//! relative to the prescribed rotation Ωt) and the motor, which turns at exactly Ωt.

use super::disk::Mat6;
use serde::Serialize;

/// Local index of rz in a node's `[x, y, z, rx, ry, rz]` block.
const RZ: usize = 5;

/// Stiffness and damping matrices of a drive on its node (local ordering).
pub fn drive_matrices(d: &Drive) -> (Mat6, Mat6) {
    let mut k = [[0.0; 6]; 6];
    let mut c = [[0.0; 6]; 6];
    k[RZ][RZ] = d.stiffness;
    c[RZ][RZ] = d.damping;
    (k, c)
}

/// Torque the drive exerts on the rotor at twist `phi` (rad) and twist rate `rate` (rad/s), N·m.
pub fn coupling_torque(d: &Drive, phi: f64, rate: f64) -> f64 {
    -d.stiffness * phi - d.damping * rate
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive() -> Drive {
        Drive {
            node: 3,
            stiffness: 2.5e4,
            damping: 12.0,
            tag: "motor".into(),
        }
    }

    #[test]
    fn matrices_act_on_torsion_only_and_give_the_coupling_torque() {
        let d = drive();
        let (k, c) = drive_matrices(&d);
        // A node state with every DOF set: only rz may feel the drive, and −K q − C v must be
        // the coupling torque of the twist and twist rate (exact: one product each).
        let q = [1e-3, -2e-3, 3e-4, 4e-3, -5e-3, 0.02];
        let v = [0.3, -0.1, 0.2, 0.5, 0.7, -1.5];
        for a in 0..6 {
            let f: f64 = (0..6).map(|b| -k[a][b] * q[b] - c[a][b] * v[b]).sum();
            let want = if a == RZ {
                coupling_torque(&d, q[RZ], v[RZ])
            } else {
                0.0
            };
            assert_eq!(f, want, "row {a}");
        }
    }

    #[test]
    fn coupling_torque_is_minus_the_gradient_of_the_spring_energy() {
        // V = ½ k φ²: central difference of V is exact for a quadratic up to round-off.
        let d = drive();
        let v = |phi: f64| 0.5 * d.stiffness * phi * phi;
        let (phi, h) = (0.013, 1e-5);
        let fd = -(v(phi + h) - v(phi - h)) / (2.0 * h);
        let t = coupling_torque(&d, phi, 0.0);
        assert!((fd - t).abs() < 1e-9 * t.abs(), "{fd} vs {t}");
        // Damping opposes the twist rate: the power −c φ̇² is negative.
        assert!(coupling_torque(&d, 0.0, 2.0) * 2.0 < 0.0);
    }
}

/// A torsional spring–damper between a shaft node's rz and the prescribed rotation Ωt.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drive {
    /// Shaft node the coupling acts on.
    pub node: usize,
    /// Torsional stiffness k_d, N·m/rad.
    pub stiffness: f64,
    /// Torsional damping c_d, N·m·s/rad.
    pub damping: f64,
    /// Label shown in messages.
    pub tag: String,
}
