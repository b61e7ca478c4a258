//! Linear bearing, seal and support elements: 2×2 stiffness, damping and mass between a node
//! and ground or a support node.

use serde::Serialize;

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
    use super::Coefficient;
    use super::*;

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

/// What a linear bearing element represents.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BearingKind {
    /// A bearing.
    Bearing,
    /// An annular seal.
    Seal,
    /// A support (pedestal) spring to ground.
    Support,
}

/// A bearing coefficient: constant, or one value per entry of the bearing's speed table.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Coefficient {
    /// The same at all speeds.
    Constant(f64),
    /// One value per speed of [`Bearing::speeds`].
    Table(Vec<f64>),
}

impl Coefficient {
    /// Value at `speed`, interpolated (and extrapolated) linearly in the table.
    pub fn at(&self, speeds: &[f64], speed: f64) -> f64 {
        match self {
            Coefficient::Constant(v) => *v,
            Coefficient::Table(values) => interp_linear(speeds, values, speed),
        }
    }

    /// True when the coefficient is zero at every speed.
    pub fn is_zero(&self) -> bool {
        match self {
            Coefficient::Constant(v) => *v == 0.0,
            Coefficient::Table(v) => v.iter().all(|x| *x == 0.0),
        }
    }
}

/// Piecewise-linear interpolation with linear extrapolation beyond the ends.
pub fn interp_linear(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    match xs.len() {
        0 => 0.0,
        1 => ys[0],
        n => {
            let i = match xs.iter().position(|&xi| xi > x) {
                Some(0) => 0,
                Some(i) => i - 1,
                None => n - 2,
            }
            .min(n - 2);
            let t = (x - xs[i]) / (xs[i + 1] - xs[i]);
            ys[i] + t * (ys[i + 1] - ys[i])
        }
    }
}

/// Linear 2×2 bearing, seal or support between a node and ground or a support node.
///
/// Coefficients are ordered `[xx, xy, yx, yy]`; the force on the node is
/// `−K (q − q_link) − C (q̇ − q̇_link) − M q̈`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bearing {
    /// Node index the bearing acts on.
    pub node: usize,
    /// Node on the other side (a support node), or `None` for ground.
    pub link: Option<usize>,
    /// Bearing, seal or support.
    pub kind: BearingKind,
    /// Rotor speeds of the coefficient tables, rad/s (empty when all are constant).
    pub speeds: Vec<f64>,
    /// Stiffness `[kxx, kxy, kyx, kyy]`, N/m.
    pub k: [Coefficient; 4],
    /// Damping `[cxx, cxy, cyx, cyy]`, N·s/m.
    pub c: [Coefficient; 4],
    /// Added mass `[mxx, mxy, myx, myy]`, kg.
    pub m: [Coefficient; 4],
    /// Label shown in messages.
    pub tag: String,
}

impl Bearing {
    /// A bearing to ground with constant, uncoupled stiffness and damping.
    pub fn isotropic(node: usize, k: f64, c: f64, tag: &str) -> Bearing {
        use Coefficient::Constant as C;
        Bearing {
            node,
            link: None,
            kind: BearingKind::Bearing,
            speeds: vec![],
            k: [C(k), C(0.0), C(0.0), C(k)],
            c: [C(c), C(0.0), C(0.0), C(c)],
            m: [C(0.0), C(0.0), C(0.0), C(0.0)],
            tag: tag.to_string(),
        }
    }

    /// Stiffness, damping and mass 2×2 matrices (row-major) at `speed`.
    pub fn coefficients_at(&self, speed: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
        let eval = |a: &[Coefficient; 4]| {
            [
                a[0].at(&self.speeds, speed),
                a[1].at(&self.speeds, speed),
                a[2].at(&self.speeds, speed),
                a[3].at(&self.speeds, speed),
            ]
        };
        (eval(&self.k), eval(&self.c), eval(&self.m))
    }
}
