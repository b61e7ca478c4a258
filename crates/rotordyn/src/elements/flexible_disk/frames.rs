//! From one harmonic block to the equations of motion of the harmonic pair in the rotating
//! frame and in the fixed (inertial) frame, and the rigid motion of the bore.
//!
//! For n ≥ 1 the pair (block 1: w ∝ cos nθ; block 2: w ∝ sin nθ) is stacked `[q₁; q₂]`.
//! With S = B + Bᵀ the rotating-frame gyroscopic matrix is J⊗2S, J = [[0, 1], [−1, 0]].
//! The fixed-frame amplitudes are the rotating ones turned by nΩt, which adds J⊗2nM to the
//! gyroscopic matrix and −Ω²(n²M + 2nS) to the stiffness. For n = 0 both frames agree and the
//! block is single, with G = 2(B − Bᵀ).

use faer::Mat;

use super::{BlockMatrices, R, T, U, V, W};

/// M q̈ + Ω G q̇ + (K₀ + Ω² K₂) q = 0 for one harmonic (pair).
#[derive(Debug, Clone)]
pub struct FrameMatrices {
    /// Harmonic number n.
    pub n: usize,
    /// DOFs of one block (the pair has twice as many for n ≥ 1).
    pub block_len: usize,
    /// Mass.
    pub m: Mat<f64>,
    /// Gyroscopic matrix, per Ω.
    pub g: Mat<f64>,
    /// Elastic stiffness.
    pub k0: Mat<f64>,
    /// Speed-dependent stiffness, per Ω².
    pub k2: Mat<f64>,
}

impl FrameMatrices {
    /// Number of DOFs.
    pub fn len(&self) -> usize {
        self.m.nrows()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Stiffness at speed Ω (rad/s).
    pub fn k_at(&self, speed: f64) -> Mat<f64> {
        Mat::from_fn(self.len(), self.len(), |i, j| {
            self.k0[(i, j)] + speed * speed * self.k2[(i, j)]
        })
    }
}

/// I⊗diag + J⊗off for blocks of size l.
fn pair(l: usize, diag: &Mat<f64>, off: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(2 * l, 2 * l, |i, j| {
        let (bi, bj) = (i / l, j / l);
        let (a, b) = (i % l, j % l);
        match (bi, bj) {
            (0, 0) | (1, 1) => diag[(a, b)],
            (0, 1) => off[(a, b)],
            _ => -off[(a, b)],
        }
    })
}

fn build(blk: &BlockMatrices, fixed: bool) -> FrameMatrices {
    let n = blk.fields.n;
    let l = blk.len();
    let zero = Mat::<f64>::zeros(l, l);
    let shift = if fixed { n as f64 } else { 0.0 };
    if n == 0 {
        return FrameMatrices {
            n,
            block_len: l,
            m: blk.m.clone(),
            g: Mat::from_fn(l, l, |i, j| 2.0 * (blk.b[(i, j)] - blk.b[(j, i)])),
            k0: blk.ke.clone(),
            k2: Mat::from_fn(l, l, |i, j| blk.ksigma[(i, j)] + blk.ksoft[(i, j)]),
        };
    }
    let s = Mat::from_fn(l, l, |i, j| blk.b[(i, j)] + blk.b[(j, i)]);
    let goff = Mat::from_fn(l, l, |i, j| 2.0 * s[(i, j)] + 2.0 * shift * blk.m[(i, j)]);
    let k2 = Mat::from_fn(l, l, |i, j| {
        blk.ksigma[(i, j)] + blk.ksoft[(i, j)]
            - shift * shift * blk.m[(i, j)]
            - 2.0 * shift * s[(i, j)]
    });
    FrameMatrices {
        n,
        block_len: l,
        m: pair(l, &blk.m, &zero),
        g: pair(l, &zero, &goff),
        k0: pair(l, &blk.ke, &zero),
        k2: pair(l, &k2, &zero),
    }
}

/// The harmonic (pair) in the rotating frame of the disk.
pub fn rotating_frame(blk: &BlockMatrices) -> FrameMatrices {
    build(blk, false)
}

/// The harmonic (pair) in the fixed frame (for coupling with the shaft and for travelling
/// waves; a rotating-frame frequency ω appears at ω ± nΩ).
pub fn fixed_frame(blk: &BlockMatrices) -> FrameMatrices {
    build(blk, true)
}

/// The value of `field` of block `block` (0 or 1) at radius `r` in a rigid motion of the
/// shaft node, as coefficients of the node's `[x, y, z, rx, ry, rz]` (fixed frame).
///
/// n = 0: w = z, u_θ = r rz. n = 1, block 1: (W, R, T, U, V) = (−r ry, ry, −ry, x, −x);
/// block 2: (r rx, −rx, rx, y, −y). Higher harmonics do not move with the node.
pub fn rigid_field(n: usize, block: usize, field: usize, r: f64) -> [f64; 6] {
    let mut c = [0.0; 6];
    match (n, block, field) {
        (0, 0, W) => c[2] = 1.0,
        (0, 0, V) => c[5] = r,
        (1, 0, W) => c[4] = -r,
        (1, 0, R) => c[4] = 1.0,
        (1, 0, T) => c[4] = -1.0,
        (1, 0, U) => c[0] = 1.0,
        (1, 0, V) => c[0] = -1.0,
        (1, 1, W) => c[3] = r,
        (1, 1, R) => c[3] = -1.0,
        (1, 1, T) => c[3] = 1.0,
        (1, 1, U) => c[1] = 1.0,
        (1, 1, V) => c[1] = -1.0,
        _ => {}
    }
    c
}
