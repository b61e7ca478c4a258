//! Ring-element integration of one harmonic block (quadratic three-node elements; full
//! six-point Gauss for bending, membrane, mass and prestress, two-point reduced Gauss for
//! the transverse shear, which keeps the thin limit free of shear locking).

use faer::Mat;

use super::{BlockMatrices, DiskGeometry, Fields, Prestress, R, T, U, V, W};
use crate::elements::quadrature::gauss6;

/// Largest element DOF count (three nodes × five fields).
const MAX: usize = 15;

/// Quadratic shape functions on ξ ∈ [0, 1] (nodes at 0, ½, 1) and their r-derivatives.
pub(super) fn shape(x: f64, len: f64) -> ([f64; 3], [f64; 3]) {
    (
        [
            2.0 * (x - 0.5) * (x - 1.0),
            -4.0 * x * (x - 1.0),
            2.0 * x * (x - 0.5),
        ],
        [
            (4.0 * x - 3.0) / len,
            (4.0 - 8.0 * x) / len,
            (4.0 * x - 1.0) / len,
        ],
    )
}

/// Two-point Gauss–Legendre rule on [0, 1].
pub(super) fn gauss2() -> [(f64, f64); 2] {
    let d = 0.5 / 3f64.sqrt();
    [(0.5 - d, 0.5), (0.5 + d, 0.5)]
}

/// An element row vector: Σ over (field, c_N, c_dN) of c_N N_a + c_dN N_a' on that field.
struct Row {
    nf: usize,
    n: [f64; 3],
    dn: [f64; 3],
}

impl Row {
    fn of(&self, terms: &[(usize, f64, f64)]) -> [f64; MAX] {
        let mut v = [0.0; MAX];
        for &(f, cn, cd) in terms {
            for a in 0..3 {
                v[a * self.nf + f] += cn * self.n[a] + cd * self.dn[a];
            }
        }
        v
    }
}

/// Adds the outer product c a bᵀ into the element block `ke`.
fn outer(ke: &mut [[f64; MAX]; MAX], c: f64, a: &[f64; MAX], b: &[f64; MAX], ned: usize) {
    for i in 0..ned {
        if a[i] == 0.0 {
            continue;
        }
        for j in 0..ned {
            ke[i][j] += c * a[i] * b[j];
        }
    }
}

/// Adds the symmetric isotropic form c [a aᵀ + b bᵀ + ν(a bᵀ + b aᵀ) + (1 − ν)/2 s sᵀ].
#[allow(clippy::too_many_arguments)]
fn isotropic(
    ke: &mut [[f64; MAX]; MAX],
    c: f64,
    nu: f64,
    a: &[f64; MAX],
    b: &[f64; MAX],
    s: &[f64; MAX],
    ned: usize,
) {
    outer(ke, c, a, a, ned);
    outer(ke, c, b, b, ned);
    outer(ke, c * nu, a, b, ned);
    outer(ke, c * nu, b, a, ned);
    outer(ke, c * 0.5 * (1.0 - nu), s, s, ned);
}

/// The in-plane gradient form N_r(g1² + g2²) + N_θ(g3² + g4²) of a vector field with radial
/// component on field `fa` (cos-type) and tangential on `fb` (sin-type).
#[allow(clippy::too_many_arguments)]
fn gradient_form(
    ke: &mut [[f64; MAX]; MAX],
    row: &Row,
    fa: usize,
    fb: usize,
    n: f64,
    r: f64,
    nr: f64,
    nt: f64,
) {
    let ned = 3 * row.nf;
    let g1 = row.of(&[(fa, 0.0, 1.0)]);
    let g2 = row.of(&[(fb, 0.0, 1.0)]);
    let g3 = row.of(&[(fa, -n / r, 0.0), (fb, -1.0 / r, 0.0)]);
    let g4 = row.of(&[(fb, n / r, 0.0), (fa, 1.0 / r, 0.0)]);
    outer(ke, nr, &g1, &g1, ned);
    outer(ke, nr, &g2, &g2, ned);
    outer(ke, nt, &g3, &g3, ned);
    outer(ke, nt, &g4, &g4, ned);
}

/// Assembles a block (see [`super::block_matrices`]).
pub(super) fn assemble(geo: &DiskGeometry, fields: Fields, pre: &Prestress) -> BlockMatrices {
    let mesh = geo.mesh();
    let ne = mesh.r.len() - 1;
    let nn = 2 * ne + 1;
    let nf = fields.per_node();
    let ndof = nn * nf;
    let ned = 3 * nf;
    let mut out = [(); 5].map(|_| Mat::<f64>::zeros(ndof, ndof));
    let wn = fields.weight();
    let n = fields.n as f64;
    let nu = geo.nu;
    let gmod = geo.e / (2.0 * (1.0 + nu));
    let rho = geo.rho;
    for e in 0..ne {
        let (r0, r1) = (mesh.r[e], mesh.r[e + 1]);
        let (h0, h1) = (mesh.h[e], mesh.h[e + 1]);
        let len = r1 - r0;
        // Element blocks: mass, elastic, geometric, softening, Coriolis.
        let mut blk = [[[0.0; MAX]; MAX]; 5];
        for (gp, &(x, wt)) in gauss6().iter().enumerate() {
            let r = r0 + x * len;
            let h = h0 + x * (h1 - h0);
            let da = wn * wt * len * r;
            let (nsh, dsh) = shape(x, len);
            let row = Row {
                nf,
                n: nsh,
                dn: dsh,
            };
            let d = geo.e * h.powi(3) / (12.0 * (1.0 - nu * nu));
            let kr = row.of(&[(R, 0.0, 1.0)]);
            let kt = row.of(&[(R, 1.0 / r, 0.0), (T, n / r, 0.0)]);
            let krt = row.of(&[(T, -1.0 / r, 1.0), (R, -n / r, 0.0)]);
            isotropic(&mut blk[1], da * d, nu, &kr, &kt, &krt, ned);
            let w = row.of(&[(W, 1.0, 0.0)]);
            let fr = row.of(&[(R, 1.0, 0.0)]);
            let ft = row.of(&[(T, 1.0, 0.0)]);
            let rot = rho * h.powi(3) / 12.0;
            outer(&mut blk[0], da * rho * h, &w, &w, ned);
            for f in [&fr, &ft] {
                outer(&mut blk[0], da * rot, f, f, ned);
                outer(&mut blk[3], -da * rot, f, f, ned);
            }
            outer(&mut blk[4], da * rot, &ft, &fr, ned);
            let (nr, nt) = pre.at(e, gp);
            let wr = row.of(&[(W, 0.0, 1.0)]);
            let wt_ = row.of(&[(W, n / r, 0.0)]);
            outer(&mut blk[2], da * nr, &wr, &wr, ned);
            outer(&mut blk[2], da * nt, &wt_, &wt_, ned);
            let hh = h * h / 12.0;
            gradient_form(&mut blk[2], &row, R, T, n, r, da * nr * hh, da * nt * hh);
            if fields.inplane {
                let a = geo.e * h / (1.0 - nu * nu);
                let er = row.of(&[(U, 0.0, 1.0)]);
                let et = row.of(&[(U, 1.0 / r, 0.0), (V, n / r, 0.0)]);
                let grt = row.of(&[(V, -1.0 / r, 1.0), (U, -n / r, 0.0)]);
                isotropic(&mut blk[1], da * a, nu, &er, &et, &grt, ned);
                let fu = row.of(&[(U, 1.0, 0.0)]);
                let fv = row.of(&[(V, 1.0, 0.0)]);
                for f in [&fu, &fv] {
                    outer(&mut blk[0], da * rho * h, f, f, ned);
                    outer(&mut blk[3], -da * rho * h, f, f, ned);
                }
                outer(&mut blk[4], da * rho * h, &fv, &fu, ned);
                gradient_form(&mut blk[2], &row, U, V, n, r, da * nr, da * nt);
            }
        }
        for &(x, wt) in gauss2().iter() {
            let r = r0 + x * len;
            let h = h0 + x * (h1 - h0);
            let da = wn * wt * len * r;
            let (nsh, dsh) = shape(x, len);
            let row = Row {
                nf,
                n: nsh,
                dn: dsh,
            };
            let ks = geo.shear_coefficient * gmod * h * da;
            let grz = row.of(&[(R, 1.0, 0.0), (W, 0.0, 1.0)]);
            let gtz = row.of(&[(T, 1.0, 0.0), (W, -n / r, 0.0)]);
            outer(&mut blk[1], ks, &grz, &grz, ned);
            outer(&mut blk[1], ks, &gtz, &gtz, ned);
        }
        let base = 2 * e * nf;
        for (k, mat) in out.iter_mut().enumerate() {
            for i in 0..ned {
                for j in 0..ned {
                    mat[(base + i, base + j)] += blk[k][i][j];
                }
            }
        }
    }
    let nodes = mesh.nodes();
    debug_assert_eq!(nodes.len(), nn);
    let sym = |a: Mat<f64>| Mat::from_fn(ndof, ndof, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let [m, ke, ksigma, ksoft, b] = out;
    let (m, ke, ksigma, ksoft) = (sym(m), sym(ke), sym(ksigma), sym(ksoft));
    BlockMatrices {
        fields,
        nodes,
        m,
        ke,
        ksigma,
        ksoft,
        b,
    }
}
