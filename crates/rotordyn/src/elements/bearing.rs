//! Linear bearing, seal and support elements: 2×2 stiffness, damping and mass between a node
//! and ground or a support node.

use crate::model::Bearing;

/// The 2×2 coefficient blocks of a bearing at one speed, row-major `[xx, xy, yx, yy]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingCoefficients {
    /// Stiffness, N/m.
    pub k: [f64; 4],
    /// Damping, N·s/m.
    pub c: [f64; 4],
    /// Added mass, kg.
    pub m: [f64; 4],
}

impl BearingCoefficients {
    /// Evaluates a bearing's tables at `speed` (rad/s).
    pub fn of(b: &Bearing, speed: f64) -> Self {
        let (k, c, m) = b.coefficients_at(speed);
        BearingCoefficients { k, c, m }
    }
}

/// Stamps a 2×2 block `a` between DOF pairs `p` (the node) and optional `q` (the link) into
/// `add(i, j, value)`: `[a, −a; −a, a]` with a link, `a` alone to ground.
pub fn stamp(
    a: &[f64; 4],
    p: [usize; 2],
    q: Option<[usize; 2]>,
    add: &mut impl FnMut(usize, usize, f64),
) {
    for r in 0..2 {
        for c in 0..2 {
            let v = a[2 * r + c];
            if v == 0.0 {
                continue;
            }
            add(p[r], p[c], v);
            if let Some(q) = q {
                add(q[r], q[c], v);
                add(p[r], q[c], -v);
                add(q[r], p[c], -v);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Coefficient;

    #[test]
    fn tables_interpolate_and_extrapolate_linearly() {
        let mut b = Bearing::isotropic(0, 1.0, 0.0, "b");
        b.speeds = vec![100.0, 200.0];
        b.k[0] = Coefficient::Table(vec![1e6, 2e6]);
        assert_eq!(BearingCoefficients::of(&b, 150.0).k[0], 1.5e6);
        assert_eq!(BearingCoefficients::of(&b, 300.0).k[0], 3e6);
        assert_eq!(BearingCoefficients::of(&b, 0.0).k[0], 0.0);
        assert_eq!(BearingCoefficients::of(&b, 300.0).k[3], 1.0);
    }

    #[test]
    fn linked_stamp_conserves_force() {
        // A spring between two nodes: every column of the stamped matrix sums to zero.
        let mut m = [[0.0; 4]; 4];
        stamp(
            &[1.0, 2.0, 3.0, 4.0],
            [0, 1],
            Some([2, 3]),
            &mut |i, j, v| m[i][j] += v,
        );
        for c in 0..4 {
            let s: f64 = (0..4).map(|r| m[r][c]).sum();
            assert_eq!(s, 0.0);
        }
    }
}
