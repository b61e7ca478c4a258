//! Craig–Bampton reduction of the linear part of the FE rotor for time integration.
//!
//! The retained (boundary) DOFs B stay physical: the nonlinear elements' DOFs, the forced DOFs
//! (unbalance, harmonic forces), the bearings' x/y DOFs (so speed-dependent bearing
//! coefficients stay exact 2×2 stamps) and any extra DOFs asked for. The interior DOFs I are
//! q_I = Ψ q_B + Φ η with the static constraint modes Ψ = −K_II⁻¹ K_IB of the shaft stiffness
//! and the lowest fixed-interface modes Φ of (K_II, M_II), mass-normalised. All matrices
//! (M, C, G, K, K_acc) are projected: A_r = Tᵀ A T with T = [[I, 0], [Ψ, Φ]].

use faer::linalg::solvers::Solve;
use faer::{c64, Mat};

use super::fe_system::{FeOptions, FeTransient, LinearParts};
use crate::assembly::{Dof, RotorSystem};
use crate::elements::bearing::{stamp, BearingCoefficients};
use crate::elements::nonlinear::NonlinearElement;
use crate::error::{Error, Result};
use crate::linalg::eig::submatrix;
use crate::linalg::reduced::ReducedBasis;

/// A Craig–Bampton basis of a rotor.
#[derive(Debug, Clone)]
pub struct CraigBampton {
    /// Retained physical DOFs (global indices, sorted), the first reduced coordinates.
    pub retained: Vec<usize>,
    /// Interior DOFs (global indices).
    pub interior: Vec<usize>,
    /// Number of fixed-interface modes kept.
    pub n_modes: usize,
    /// T (n × (|B| + n_modes)), q = T p.
    t: Mat<f64>,
    /// Φᵀ M_II, for projecting a physical state onto the modal coordinates.
    phit_m: Mat<f64>,
    /// Ψ (|I| × |B|).
    psi: Mat<f64>,
    parts: LinearParts,
}

/// The DOFs a reduced model must keep physical for these excitations and elements: the
/// nonlinear elements' DOFs, unbalance and harmonic-force DOFs and the bearings' x/y DOFs.
pub fn required_dofs(
    sys: &RotorSystem,
    opts: &FeOptions,
    nl: &[Box<dyn NonlinearElement>],
) -> Result<Vec<usize>> {
    let mut keep: Vec<usize> = nl.iter().flat_map(|e| e.dofs().iter().copied()).collect();
    let lat = |node: usize, what: &str| -> Result<[usize; 2]> {
        match (sys.dofs.get(node, Dof::X), sys.dofs.get(node, Dof::Y)) {
            (Some(x), Some(y)) => Ok([x, y]),
            _ => Err(Error::Argument(format!(
                "reduction: {what} at node {node} has no lateral DOFs"
            ))),
        }
    };
    for u in &opts.unbalances {
        keep.extend(lat(u.node, "unbalance")?);
    }
    for h in &opts.harmonics {
        keep.push(sys.dofs.get(h.node, h.dof).ok_or_else(|| {
            Error::Argument(format!(
                "reduction: harmonic force at node {} {}: no such DOF",
                h.node,
                h.dof.name()
            ))
        })?);
    }
    for b in sys.bearing_models() {
        keep.extend(lat(b.node, &format!("bearing '{}'", b.tag))?);
        if let Some(l) = b.link {
            keep.extend(lat(l, &format!("bearing '{}' link", b.tag))?);
        }
    }
    keep.sort_unstable();
    keep.dedup();
    Ok(keep)
}

fn project(t: &Mat<f64>, a: &Mat<f64>) -> Mat<f64> {
    t.transpose() * (a * t)
}

impl CraigBampton {
    /// Builds the basis keeping `retained` (global DOFs, e.g. from [`required_dofs`] plus
    /// extras) physical and `n_modes` fixed-interface modes.
    ///
    /// Errors: DOFs out of range, or an interior that is not restrained by the retained DOFs
    /// (free rigid-body motion, e.g. torsion or axial DOFs with none of them retained).
    pub fn new(sys: &RotorSystem, retained: &[usize], n_modes: usize) -> Result<CraigBampton> {
        let n = sys.n();
        let mut b: Vec<usize> = retained.to_vec();
        b.sort_unstable();
        b.dedup();
        if let Some(&bad) = b.iter().find(|&&i| i >= n) {
            return Err(Error::Argument(format!(
                "reduction: retained DOF {bad} does not exist (the rotor has {n})"
            )));
        }
        if b.is_empty() {
            return Err(Error::Argument("reduction: no retained DOFs".into()));
        }
        let interior: Vec<usize> = (0..n).filter(|i| b.binary_search(i).is_err()).collect();
        let (nb, ni) = (b.len(), interior.len());
        let n_modes = n_modes.min(ni);
        let full = LinearParts::of(sys)?;
        let (psi, phi) = if ni == 0 {
            (Mat::zeros(0, nb), Mat::zeros(0, 0))
        } else {
            let kii = submatrix(&sys.k0, &interior);
            let kib = Mat::from_fn(ni, nb, |i, j| sys.k0[(interior[i], b[j])]);
            let psi = -kii.partial_piv_lu().solve(&kib);
            // A restrained interior gives a modest Ψ; a free rigid-body motion a huge or NaN one.
            let big = (0..ni)
                .flat_map(|i| (0..nb).map(move |j| (i, j)))
                .map(|(i, j)| psi[(i, j)].abs())
                .fold(0.0, f64::max);
            let resid = &kii * &psi + &kib;
            let rmax = (0..ni)
                .flat_map(|i| (0..nb).map(move |j| (i, j)))
                .map(|(i, j)| resid[(i, j)].abs())
                .fold(0.0, f64::max);
            let kmax = (0..ni).map(|i| kii[(i, i)].abs()).fold(0.0, f64::max);
            if !(big.is_finite() && big < 1e8 && rmax <= 1e-8 * kmax * big.max(1.0)) {
                return Err(Error::Argument(
                    "reduction: the interior DOFs are not restrained by the retained ones (free rigid-body motion); retain a DOF of every unsupported group (e.g. one rz for torsion, one z for axial)".into(),
                ));
            }
            let phi = if n_modes > 0 {
                let mii = submatrix(&sys.m0, &interior);
                let basis = ReducedBasis::new(&mii, &[kii.clone()], n_modes)?;
                basis.vectors().to_owned()
            } else {
                Mat::zeros(ni, 0)
            };
            (psi, phi)
        };
        let nm = phi.ncols();
        let nr = nb + nm;
        let mut t = Mat::<f64>::zeros(n, nr);
        for (j, &g) in b.iter().enumerate() {
            t[(g, j)] = 1.0;
        }
        for (i, &g) in interior.iter().enumerate() {
            for j in 0..nb {
                t[(g, j)] = psi[(i, j)];
            }
            for k in 0..nm {
                t[(g, nb + k)] = phi[(i, k)];
            }
        }
        let phit_m = if ni > 0 {
            phi.transpose() * submatrix(&sys.m0, &interior)
        } else {
            Mat::zeros(0, 0)
        };
        // Reduced linear parts.
        let mut from_global = vec![None; n];
        for (j, &g) in b.iter().enumerate() {
            from_global[g] = Some(j);
        }
        let map2 = |p: [usize; 2]| -> Option<[usize; 2]> {
            Some([from_global[p[0]]?, from_global[p[1]]?])
        };
        let mut bearings = Vec::new();
        for (br, node, link) in &full.bearings {
            let missing = || {
                Error::Argument(format!(
                    "reduction: the x/y DOFs of bearing '{}' must be retained (see required_dofs)",
                    br.tag
                ))
            };
            let node = map2(*node).ok_or_else(missing)?;
            let link = match link {
                Some(l) => Some(map2(*l).ok_or_else(missing)?),
                None => None,
            };
            bearings.push((br.clone(), node, link));
        }
        let wv = |w: &Vec<f64>| -> Vec<f64> {
            (0..nr)
                .map(|j| (0..n).map(|i| t[(i, j)] * w[i]).sum())
                .collect()
        };
        let mut names: Vec<String> = b.iter().map(|&g| full.names[g].clone()).collect();
        names.extend((0..nm).map(|k| format!("cb mode {}", k + 1)));
        let parts = LinearParts {
            m0: project(&t, &full.m0),
            c0: project(&t, &full.c0),
            k0: project(&t, &full.k0),
            g: project(&t, &full.g),
            kacc: project(&t, &full.kacc),
            k2: full.k2.as_ref().map(|k2| project(&t, k2)),
            weight: [wv(&full.weight[0]), wv(&full.weight[1])],
            bearings,
            index: full
                .index
                .iter()
                .map(|row| row.map(|o| o.and_then(|g| from_global[g])))
                .collect(),
            from_global,
            names,
            spin: full.spin.projected(wv),
        };
        Ok(CraigBampton {
            retained: b,
            interior,
            n_modes: nm,
            t,
            phit_m,
            psi,
            parts,
        })
    }

    /// Number of reduced coordinates (retained DOFs + modes).
    pub fn dim(&self) -> usize {
        self.t.ncols()
    }

    /// The reduced system with excitations `opts` and nonlinear elements `nl` (which must act
    /// on retained DOFs only).
    pub fn transient(
        &self,
        sys: &RotorSystem,
        opts: &FeOptions,
        nl: Vec<Box<dyn NonlinearElement>>,
    ) -> Result<FeTransient> {
        FeTransient::from_parts(self.parts.clone(), sys.dofs.clone(), opts, nl)
    }

    /// Physical displacements (or velocities) q = T p of reduced coordinates `p`.
    pub fn expand(&self, p: &[f64]) -> Vec<f64> {
        let n = self.t.nrows();
        (0..n)
            .map(|i| (0..self.dim()).map(|j| self.t[(i, j)] * p[j]).sum())
            .collect()
    }

    /// Reduced coordinates of a physical state: p_B = q_B, η = Φᵀ M_II (q_I − Ψ q_B).
    pub fn reduce(&self, q: &[f64]) -> Vec<f64> {
        let nb = self.retained.len();
        let ni = self.interior.len();
        let mut p: Vec<f64> = self.retained.iter().map(|&g| q[g]).collect();
        let rel: Vec<f64> = (0..ni)
            .map(|i| q[self.interior[i]] - (0..nb).map(|j| self.psi[(i, j)] * p[j]).sum::<f64>())
            .collect();
        for k in 0..self.n_modes {
            p.push((0..ni).map(|i| self.phit_m[(k, i)] * rel[i]).sum());
        }
        p
    }

    /// Largest relative error of the receptance matrix at the retained DOFs (force on every
    /// retained DOF, response on every retained DOF) over `freqs` (rad/s) at rotor speed
    /// `speed`: max_ω ‖H_r(ω) − H(ω)‖_max / max_ω ‖H(ω)‖_max, H the full model's.
    pub fn frf_error(&self, sys: &RotorSystem, speed: f64, freqs: &[f64]) -> Result<f64> {
        let full = LinearParts::of(sys)?;
        let nb = self.retained.len();
        let (mut err, mut scale) = (0.0f64, 0.0f64);
        for &w in freqs {
            if !w.is_finite() {
                return Err(Error::Argument(format!(
                    "reduction: frequency {w} is not finite"
                )));
            }
            let hf = receptance(&full, speed, w, &self.retained);
            let sel: Vec<usize> = (0..nb).collect();
            let hr = receptance(&self.parts, speed, w, &sel);
            for i in 0..nb {
                for j in 0..nb {
                    err = err.max((hr[(i, j)] - hf[(i, j)]).norm());
                    scale = scale.max(hf[(i, j)].norm());
                }
            }
        }
        Ok(err / scale)
    }
}

/// Receptance H(ω) = Z(ω)⁻¹ restricted to rows and columns `sel`, dense.
fn receptance(p: &LinearParts, speed: f64, w: f64, sel: &[usize]) -> Mat<c64> {
    let n = p.m0.nrows();
    let mut z = Mat::from_fn(n, n, |i, j| {
        c64::new(
            p.k0[(i, j)] - w * w * p.m0[(i, j)],
            w * (p.c0[(i, j)] + speed * p.g[(i, j)]),
        )
    });
    for (b, node, link) in &p.bearings {
        let bc = BearingCoefficients::of(b, speed);
        stamp(&bc.k, *node, *link, &mut |i, j, v| {
            z[(i, j)] += c64::new(v, 0.0)
        });
        stamp(&bc.m, *node, *link, &mut |i, j, v| {
            z[(i, j)] += c64::new(-w * w * v, 0.0)
        });
        stamp(&bc.c, *node, *link, &mut |i, j, v| {
            z[(i, j)] += c64::new(0.0, w * v)
        });
    }
    let rhs = Mat::from_fn(n, sel.len(), |i, j| {
        if i == sel[j] {
            c64::new(1.0, 0.0)
        } else {
            c64::new(0.0, 0.0)
        }
    });
    let x = z.partial_piv_lu().solve(&rhs);
    Mat::from_fn(sel.len(), sel.len(), |i, j| x[(sel[i], j)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{examples, Bearing};

    fn rotor() -> RotorSystem {
        let mut m = examples::friswell_5_9_1(12);
        m.dofs.torsion = false;
        m.dofs.axial = false;
        for b in &mut m.bearings {
            *b = Bearing::isotropic(b.node, 1e6, 200.0, &b.tag);
        }
        RotorSystem::assemble(&m).unwrap()
    }

    #[test]
    fn frf_error_falls_as_modes_are_added() {
        let sys = rotor();
        let keep = {
            let mut k = vec![];
            for node in [0, 4, 8, 12] {
                k.push(sys.dofs.get(node, Dof::X).unwrap());
                k.push(sys.dofs.get(node, Dof::Y).unwrap());
            }
            k
        };
        // Frequencies up to ~2× the 4th natural frequency (Friswell 5.9.1: ~86..~700 rad/s).
        let freqs: Vec<f64> = (1..=60).map(|k| 25.0 * k as f64).collect();
        let mut errs = vec![];
        for nm in [0, 2, 4, 8, 16] {
            let cb = CraigBampton::new(&sys, &keep, nm).unwrap();
            errs.push(cb.frf_error(&sys, 300.0, &freqs).unwrap());
        }
        eprintln!("Craig–Bampton FRF error with 0, 2, 4, 8, 16 modes: {errs:?}");
        for w in errs.windows(2) {
            assert!(w[1] < w[0], "{errs:?}");
        }
        // With 16 fixed-interface modes the band up to 1500 rad/s is well resolved.
        assert!(errs[4] < 1e-3, "{errs:?}");
        // Keeping everything reproduces the full model to round-off.
        let all: Vec<usize> = (0..sys.n()).collect();
        let cb = CraigBampton::new(&sys, &all, 0).unwrap();
        assert!(cb.frf_error(&sys, 300.0, &freqs).unwrap() < 1e-10);
    }

    #[test]
    fn expand_inverts_reduce_on_the_basis() {
        let sys = rotor();
        let keep: Vec<usize> = vec![0, 1, sys.n() - 4, sys.n() - 3];
        let cb = CraigBampton::new(&sys, &keep, 6).unwrap();
        let p: Vec<f64> = (0..cb.dim()).map(|i| (i as f64 * 0.7).sin()).collect();
        let q = cb.expand(&p);
        let back = cb.reduce(&q);
        for (a, b) in p.iter().zip(&back) {
            assert!((a - b).abs() < 1e-10, "{a} vs {b}");
        }
    }

    #[test]
    fn bad_retained_sets_are_errors() {
        let sys = rotor();
        assert!(CraigBampton::new(&sys, &[sys.n()], 2).is_err());
        assert!(CraigBampton::new(&sys, &[], 2).is_err());
        // The bearings' DOFs must stay physical.
        let disk = [
            sys.dofs.get(4, Dof::X).unwrap(),
            sys.dofs.get(4, Dof::Y).unwrap(),
        ];
        assert!(CraigBampton::new(&sys, &disk, 2).is_err());
    }
}
