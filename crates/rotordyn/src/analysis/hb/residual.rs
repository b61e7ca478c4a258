//! The condensed harmonic-balance residual R(X) = Λ X − p − G'(X) on the nonlinear
//! coordinates and its Jacobian from the elements' analytic ∂f/∂q, ∂f/∂q̇.

use faer::Mat;

use super::aft::{cos_block, galerkin_block, harmonic_of, sin_block, Aft};
use super::condense::Condensed;
use crate::elements::nonlinear::{NlInput, NlOutput, NonlinearElement};
use crate::error::{Error, Result};

/// Where each element's local DOFs sit among the nonlinear coordinates.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ElementMap {
    /// Index into the nonlinear coordinates of each local DOF.
    pub local: Vec<usize>,
}

/// The nonlinear coordinates of `elements` (sorted, distinct) and each element's map.
pub(crate) fn element_maps(
    elements: &[Box<dyn NonlinearElement>],
    coordinate: impl Fn(usize) -> Option<usize>,
) -> Result<(Vec<usize>, Vec<ElementMap>)> {
    let mut coords = Vec::new();
    let mut per = Vec::with_capacity(elements.len());
    for e in elements {
        let mut c = Vec::with_capacity(e.dofs().len());
        for &d in e.dofs() {
            c.push(coordinate(d).ok_or_else(|| {
                Error::Argument(format!(
                    "harmonic balance: nonlinear element '{}' acts on DOF {d}, which the system does not hold",
                    e.label()
                ))
            })?);
        }
        coords.extend_from_slice(&c);
        per.push(c);
    }
    coords.sort_unstable();
    coords.dedup();
    let maps = per
        .into_iter()
        .map(|c| ElementMap {
            local: c
                .iter()
                .map(|x| coords.binary_search(x).expect("collected above"))
                .collect(),
        })
        .collect();
    Ok((coords, maps))
}

/// A residual evaluation.
#[derive(Debug, Clone)]
pub(crate) struct Eval {
    /// R (real block layout, n_c (2H+1)).
    pub r: Vec<f64>,
    /// Nonlinear force harmonics G (without κ).
    pub g: Vec<f64>,
    /// ∂R/∂X.
    pub jac: Option<Mat<f64>>,
    /// ∂G/∂X = Galerkin(∂f/∂q) + Galerkin(∂f/∂q̇) ∇_ω.
    pub dg: Option<Mat<f64>>,
    /// Galerkin(∂f/∂q̇).
    pub gv: Option<Mat<f64>>,
    /// Force scale: the largest of |Λ X − κ X|, |p|, |G| (∞-norms).
    pub scale: f64,
}

impl Eval {
    /// ‖R‖∞ relative to the force scale.
    pub fn relative(&self) -> f64 {
        self.r.iter().fold(0.0f64, |m, v| m.max(v.abs())) / self.scale
    }
}

/// Samples of the nonlinear forces (and optionally their Jacobians) over one period.
struct Samples {
    f: Vec<Vec<f64>>,
    dq: Vec<Vec<f64>>,
    dv: Vec<Vec<f64>>,
}

/// ∂G/∂X and Galerkin(∂f/∂q̇).
pub(crate) type Galerkin = (Mat<f64>, Mat<f64>);

/// Evaluates the elements at the N samples of the motion `x` and returns G (n_c (2H+1)) and,
/// with `jac`, the Galerkin matrices (∂G/∂X, Galerkin(∂f/∂q̇)).
#[allow(clippy::too_many_arguments)]
pub(crate) fn nonlinear_harmonics(
    elements: &[Box<dyn NonlinearElement>],
    maps: &[ElementMap],
    nc: usize,
    aft: &mut Aft,
    speed: f64,
    omega: f64,
    x: &[f64],
    jac: bool,
) -> (Vec<f64>, Option<Galerkin>) {
    let (n, h) = (aft.n, aft.h);
    let nb = 2 * h + 1;
    let dim = nc * nb;
    let mut qt = vec![0.0; nc * n];
    let mut vt = vec![0.0; nc * n];
    for c in 0..nc {
        aft.synthesize(|b| x[b * nc + c], None, &mut qt[c * n..(c + 1) * n]);
        aft.synthesize(|b| x[b * nc + c], Some(omega), &mut vt[c * n..(c + 1) * n]);
    }
    let mut g = vec![0.0; dim];
    let mut mats = jac.then(|| (Mat::<f64>::zeros(dim, dim), Mat::<f64>::zeros(dim, dim)));
    let mut cs = Vec::with_capacity(2 * h + 1);
    for (el, map) in elements.iter().zip(maps) {
        let ne = map.local.len();
        let mut s = Samples {
            f: vec![vec![0.0; n]; ne],
            dq: vec![vec![0.0; n]; ne * ne],
            dv: vec![vec![0.0; n]; ne * ne],
        };
        let (mut q, mut v) = (vec![0.0; ne], vec![0.0; ne]);
        let (mut f, mut dq, mut dv) = (vec![0.0; ne], vec![0.0; ne * ne], vec![0.0; ne * ne]);
        for i in 0..n {
            for (a, &c) in map.local.iter().enumerate() {
                q[a] = qt[c * n + i];
                v[a] = vt[c * n + i];
            }
            let t = 2.0 * std::f64::consts::PI * i as f64 / (n as f64 * omega);
            el.evaluate(
                &NlInput {
                    t,
                    angle: speed * t,
                    speed,
                    q: &q,
                    v: &v,
                },
                &mut NlOutput {
                    f: &mut f,
                    dfdq: &mut dq,
                    dfdv: &mut dv,
                },
            );
            for a in 0..ne {
                s.f[a][i] = f[a];
            }
            if jac {
                for ab in 0..ne * ne {
                    s.dq[ab][i] = dq[ab];
                    s.dv[ab][i] = dv[ab];
                }
            }
        }
        for (a, &c) in map.local.iter().enumerate() {
            aft.analyze(&s.f[a], |b, val| g[b * nc + c] += val);
        }
        if let Some((dg, gv)) = mats.as_mut() {
            for a in 0..ne {
                let ca = map.local[a];
                for b in 0..ne {
                    let cb = map.local[b];
                    let sq = &s.dq[a * ne + b];
                    if sq.iter().any(|&v| v != 0.0) {
                        aft.galerkin_coefficients(sq, &mut cs);
                        galerkin_block(h, &cs, |ra, cb_, val| {
                            dg[(ra * nc + ca, cb_ * nc + cb)] += val;
                        });
                    }
                    let sv = &s.dv[a * ne + b];
                    if sv.iter().any(|&v| v != 0.0) {
                        aft.galerkin_coefficients(sv, &mut cs);
                        galerkin_block(h, &cs, |ra, col, val| {
                            gv[(ra * nc + ca, col * nc + cb)] += val;
                            // Through q̇ = ∇_ω X: cos k ← k ω sin k column, sin k ← −k ω cos k.
                            if col > 0 {
                                let k = harmonic_of(col);
                                let kw = k as f64 * omega;
                                if col == cos_block(k) {
                                    dg[(ra * nc + ca, sin_block(k) * nc + cb)] += kw * val;
                                } else {
                                    dg[(ra * nc + ca, cos_block(k) * nc + cb)] -= kw * val;
                                }
                            }
                        });
                    }
                }
            }
        }
    }
    (g, mats)
}

/// L X: the condensed linear operator (Λ_k in real 2×2 form per harmonic) applied to `x`.
fn linear_apply(cond: &Condensed, x: &[f64], out: &mut [f64]) {
    let nc = cond.coords.len();
    out.fill(0.0);
    let l0 = &cond.lambda[0];
    for i in 0..nc {
        out[i] = (0..nc).map(|j| l0[(i, j)].re * x[j]).sum();
    }
    for k in 1..=cond.h {
        let lk = &cond.lambda[k];
        let (cb, sb) = (cos_block(k) * nc, sin_block(k) * nc);
        for i in 0..nc {
            let (mut rc, mut rs) = (0.0, 0.0);
            for j in 0..nc {
                let (a, b) = (x[cb + j], x[sb + j]);
                let l = lk[(i, j)];
                rc += l.re * a + l.im * b;
                rs += -l.im * a + l.re * b;
            }
            out[cb + i] = rc;
            out[sb + i] = rs;
        }
    }
}

/// The real layout of the complex p_k.
fn p_real(cond: &Condensed) -> Vec<f64> {
    let nc = cond.coords.len();
    let mut p = vec![0.0; nc * (2 * cond.h + 1)];
    for i in 0..nc {
        p[i] = cond.p[0][i].re;
    }
    for k in 1..=cond.h {
        for i in 0..nc {
            p[cos_block(k) * nc + i] = cond.p[k][i].re;
            p[sin_block(k) * nc + i] = -cond.p[k][i].im;
        }
    }
    p
}

/// R(X) (and ∂R/∂X with `jac`) at the condensation `cond`, the external forces scaled by
/// `force_scale` (1 but in the start-up homotopy).
pub(crate) fn evaluate(
    cond: &Condensed,
    elements: &[Box<dyn NonlinearElement>],
    maps: &[ElementMap],
    aft: &mut Aft,
    x: &[f64],
    jac: bool,
    force_scale: f64,
) -> Eval {
    let nc = cond.coords.len();
    let dim = x.len();
    let (g, mats) = nonlinear_harmonics(elements, maps, nc, aft, cond.speed, cond.omega, x, jac);
    let mut lx = vec![0.0; dim];
    linear_apply(cond, x, &mut lx);
    let mut p = p_real(cond);
    if force_scale != 1.0 {
        p.iter_mut().for_each(|v| *v *= force_scale);
    }
    let mut r = vec![0.0; dim];
    let mut lin_norm = 0.0f64;
    for i in 0..dim {
        let kx = cond.kappa[i % nc] * x[i];
        lin_norm = lin_norm.max((lx[i] - kx).abs());
        r[i] = lx[i] - p[i] - g[i] - kx;
    }
    let inf = |v: &[f64]| v.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    let scale = lin_norm.max(inf(&p)).max(inf(&g)).max(f64::MIN_POSITIVE);
    let (jm, dg, gv) = match mats {
        Some((dg, gv)) => {
            let nb = 2 * cond.h + 1;
            let mut j = Mat::<f64>::zeros(dim, dim);
            let l0 = &cond.lambda[0];
            for a in 0..nc {
                for b in 0..nc {
                    j[(a, b)] = l0[(a, b)].re;
                }
            }
            for k in 1..=cond.h {
                let lk = &cond.lambda[k];
                let (cb, sb) = (cos_block(k) * nc, sin_block(k) * nc);
                for a in 0..nc {
                    for b in 0..nc {
                        let l = lk[(a, b)];
                        j[(cb + a, cb + b)] = l.re;
                        j[(cb + a, sb + b)] = l.im;
                        j[(sb + a, cb + b)] = -l.im;
                        j[(sb + a, sb + b)] = l.re;
                    }
                }
            }
            for c in 0..dim {
                for rr in 0..dim {
                    j[(rr, c)] -= dg[(rr, c)];
                }
                j[(c, c)] -= cond.kappa[c % nc];
            }
            debug_assert_eq!(dim, nc * nb);
            (Some(j), Some(dg), Some(gv))
        }
        None => (None, None, None),
    };
    Eval {
        r,
        g,
        jac: jm,
        dg,
        gv,
        scale,
    }
}
