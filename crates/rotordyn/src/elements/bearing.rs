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
    /// Axial stiffness kzz (N/m) and damping czz (N·s/m) on the z DOF.
    pub axial: [f64; 2],
}

impl BearingCoefficients {
    /// Evaluates a bearing's tables at `speed` (rad/s).
    pub fn of(b: &Bearing, speed: f64) -> Self {
        let (k, c, m) = b.coefficients_at(speed);
        let axial = [
            b.axial[0].at(&b.speeds, speed),
            b.axial[1].at(&b.speeds, speed),
        ];
        BearingCoefficients { k, c, m, axial }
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
    fn tables_interpolate_linearly_and_clamp_outside() {
        let mut b = Bearing::isotropic(0, 1.0, 0.0, "b");
        b.speeds = vec![100.0, 200.0];
        b.k[0] = Coefficient::Table(vec![1e6, 2e6]);
        assert_eq!(BearingCoefficients::of(&b, 150.0).k[0], 1.5e6);
        assert_eq!(BearingCoefficients::of(&b, 300.0).k[0], 2e6);
        assert_eq!(BearingCoefficients::of(&b, 0.0).k[0], 1e6);
        assert_eq!(BearingCoefficients::of(&b, 300.0).k[3], 1.0);
        assert!(b.out_of_table(150.0).is_none());
        assert!(b.out_of_table(300.0).unwrap().contains("200"));
    }

    #[test]
    fn table_from_314_never_changes_sign_at_200() {
        // The case: a falling table from 314 rad/s, linearly extrapolated to 200
        // rad/s, went negative; clamped it keeps the first value.
        let mut b = Bearing::isotropic(0, 1.0, 0.0, "b");
        b.speeds = vec![314.0, 400.0, 500.0];
        b.k[0] = Coefficient::Table(vec![2.0e6, 1.0e6, 0.5e6]);
        let k = BearingCoefficients::of(&b, 200.0).k[0];
        assert_eq!(k, 2.0e6);
        let w = b.out_of_table(200.0).expect("a warning below the table");
        assert!(w.contains("314") && w.contains("200"), "{w}");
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
    /// Value at `speed`, interpolated linearly in the table and held at the end values outside
    /// it (never extrapolated: a falling table would change sign).
    pub fn at(&self, speeds: &[f64], speed: f64) -> f64 {
        match self {
            Coefficient::Constant(v) => *v,
            Coefficient::Table(values) => interp_linear(speeds, values, speed),
        }
    }

    /// The value when it is the same at every speed (a constant or a flat table).
    pub fn constant(&self) -> Option<f64> {
        match self {
            Coefficient::Constant(v) => Some(*v),
            Coefficient::Table(v) => match v.first() {
                None => Some(0.0),
                Some(&f) if v.iter().all(|x| *x == f) => Some(f),
                Some(_) => None,
            },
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

/// Piecewise-linear interpolation, held at the end values beyond the ends.
pub fn interp_linear(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    // Validation makes the lengths equal for models read from files; a model built in Rust
    // with a shorter table is read over the common length rather than out of bounds.
    let n = xs.len().min(ys.len());
    let (xs, ys) = (&xs[..n], &ys[..n]);
    match xs.len() {
        0 => 0.0,
        1 => ys[0],
        _ if x <= xs[0] => ys[0],
        n if x >= xs[n - 1] => ys[n - 1],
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
    /// Axial stiffness kzz (N/m) and damping czz (N·s/m) on the node's z DOF (to the link's
    /// z when it has one, else to ground).
    pub axial: [Coefficient; 2],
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
            axial: [C(0.0), C(0.0)],
            tag: tag.to_string(),
        }
    }

    /// A warning when `speed` (rad/s) lies outside this element's coefficient table, where
    /// the end values are held; `None` inside the table or without one.
    pub fn out_of_table(&self, speed: f64) -> Option<String> {
        let (lo, hi) = (*self.speeds.first()?, *self.speeds.last()?);
        if self.speeds.len() < 2 || (lo..=hi).contains(&speed) {
            return None;
        }
        let end = if speed < lo { lo } else { hi };
        Some(format!(
            "{} '{}' at node {}: speed {speed:.6} rad/s is outside its coefficient table \
             ({lo:.6} to {hi:.6} rad/s); the coefficients at {end:.6} rad/s are used",
            match self.kind {
                BearingKind::Bearing => "bearing",
                BearingKind::Seal => "seal",
                BearingKind::Support => "support",
            },
            self.tag,
            self.node
        ))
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
