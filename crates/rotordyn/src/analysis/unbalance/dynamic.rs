//! The complex dynamic stiffness K − ω²M + iω(C + ΩG) in band form, built without dense work
//! per frequency.

use faer::{c64, Mat};

use crate::assembly::{Dof, RotorSystem};
use crate::elements::bearing::{stamp, BearingCoefficients};
use crate::error::{Error, Result};
use crate::linalg::band::{bandwidths, BandLu, BandMatrix};
use crate::linalg::eig::{submatrix, uncoupled_blocks};
use crate::model::Bearing;

/// A bearing with its global lateral DOF indices.
struct Stamped<'a> {
    node: [usize; 2],
    link: Option<[usize; 2]>,
    bearing: &'a Bearing,
}

/// Speed-independent matrices of a [`RotorSystem`] in one common band layout, plus its
/// bearings, ready to form the dynamic stiffness at any rotor speed and frequency.
pub struct DynamicStiffness<'a> {
    n: usize,
    kl: usize,
    ku: usize,
    m0: Vec<f64>,
    c0: Vec<f64>,
    k0: Vec<f64>,
    g: Vec<f64>,
    /// Stiffness per Ω² (flexible disks), if any.
    k2: Option<Vec<f64>>,
    bearings: Vec<Stamped<'a>>,
}

fn lateral(sys: &RotorSystem, node: usize, tag: &str) -> Result<[usize; 2]> {
    match (sys.dofs.get(node, Dof::X), sys.dofs.get(node, Dof::Y)) {
        (Some(x), Some(y)) => Ok([x, y]),
        _ => Err(Error::Argument(format!(
            "bearing '{tag}': node {node} has no lateral DOFs"
        ))),
    }
}

impl<'a> DynamicStiffness<'a> {
    /// Band layout of all of `sys`: the union of the bandwidths of M, C, G, K and every
    /// bearing stamp.
    pub fn new(sys: &'a RotorSystem) -> Result<DynamicStiffness<'a>> {
        let all: Vec<usize> = (0..sys.n()).collect();
        Self::restricted(sys, &all)
    }

    /// The sorted global DOFs coupled (through any nonzero of M, C, G, K or a bearing stamp)
    /// to any of `seeds`: the only ones a force at `seeds` moves.
    pub fn coupled_to(sys: &RotorSystem, seeds: &[usize]) -> Result<Vec<usize>> {
        let n = sys.n();
        let mut pattern = Mat::<f64>::zeros(n, n);
        for b in sys.bearing_models() {
            let mut d: Vec<usize> = lateral(sys, b.node, &b.tag)?.to_vec();
            if let Some(l) = b.link {
                d.extend(lateral(sys, l, &b.tag)?);
            }
            for &i in &d {
                for &j in &d {
                    pattern[(i, j)] = 1.0;
                }
            }
        }
        let blocks = uncoupled_blocks(&[&sys.m0, &sys.c0, &sys.k0, &sys.g, &pattern]);
        let mut keep: Vec<usize> = blocks
            .into_iter()
            .filter(|b| seeds.iter().any(|s| b.binary_search(s).is_ok()))
            .flatten()
            .collect();
        keep.sort_unstable();
        Ok(keep)
    }

    /// The dynamic stiffness restricted to the global DOFs `keep` (sorted, a union of
    /// uncoupled blocks as from [`DynamicStiffness::coupled_to`]), numbered in that order.
    pub fn restricted(sys: &'a RotorSystem, keep: &[usize]) -> Result<DynamicStiffness<'a>> {
        if keep.windows(2).any(|w| w[1] <= w[0]) || keep.last().is_some_and(|&k| k >= sys.n()) {
            return Err(Error::Argument(
                "dynamic stiffness: kept DOFs must be sorted, distinct and in range".into(),
            ));
        }
        let n = keep.len();
        let mut local = vec![usize::MAX; sys.n()];
        for (i, &g) in keep.iter().enumerate() {
            local[g] = i;
        }
        let sub = |a: &Mat<f64>| -> Mat<f64> {
            if n == sys.n() {
                a.clone()
            } else {
                submatrix(a, keep)
            }
        };
        let (m0, c0, k0, g) = (sub(&sys.m0), sub(&sys.c0), sub(&sys.k0), sub(&sys.g));
        let k2 = sys.has_spin_stiffness().then(|| sub(&sys.k2));
        let mut bearings = Vec::new();
        let (mut kl, mut ku) = (0usize, 0usize);
        for m in [&m0, &c0, &k0, &g].into_iter().chain(k2.as_ref()) {
            let (l, u) = bandwidths(m);
            kl = kl.max(l);
            ku = ku.max(u);
        }
        for b in sys.bearing_models() {
            let node = lateral(sys, b.node, &b.tag)?;
            let link = match b.link {
                Some(l) => Some(lateral(sys, l, &b.tag)?),
                None => None,
            };
            let all: Vec<usize> = node.iter().chain(link.iter().flatten()).copied().collect();
            let mapped: Vec<usize> = all.iter().map(|&d| local[d]).collect();
            if mapped.iter().all(|&d| d == usize::MAX) {
                continue;
            }
            if mapped.contains(&usize::MAX) {
                return Err(Error::Argument(format!(
                    "dynamic stiffness: bearing '{}' couples kept and dropped DOFs",
                    b.tag
                )));
            }
            let (lo, hi) = (
                *mapped.iter().min().expect("two DOFs"),
                *mapped.iter().max().expect("two DOFs"),
            );
            kl = kl.max(hi - lo);
            ku = ku.max(hi - lo);
            bearings.push(Stamped {
                node: [mapped[0], mapped[1]],
                link: link.map(|_| [mapped[2], mapped[3]]),
                bearing: b,
            });
        }
        let band =
            |a: &Mat<f64>| -> Result<Vec<f64>> { Ok(BandMatrix::from_dense_with(a, kl, ku)?.data) };
        Ok(DynamicStiffness {
            n,
            kl,
            ku,
            m0: band(&m0)?,
            c0: band(&c0)?,
            k0: band(&k0)?,
            g: band(&g)?,
            k2: k2.as_ref().map(band).transpose()?,
            bearings,
        })
    }

    /// Order of the system.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Lower and upper half-bandwidths.
    pub fn bandwidths(&self) -> (usize, usize) {
        (self.kl, self.ku)
    }

    /// A zero band matrix of the right layout (workspace for [`DynamicStiffness::fill`]).
    pub fn workspace(&self) -> BandMatrix<c64> {
        BandMatrix::zeros(self.n, self.kl, self.ku)
    }

    /// Writes K(Ω) + Ω²K₂ − ω² M(Ω) + iω (C(Ω) + Ω G) into `a` (bearings evaluated at rotor speed Ω).
    pub fn fill(&self, rotor_speed: f64, omega: f64, a: &mut BandMatrix<c64>) {
        if a.n != self.n || a.kl != self.kl || a.ku != self.ku {
            *a = self.workspace();
        }
        let w2 = omega * omega;
        let wo = omega * rotor_speed;
        for (i, v) in a.data.iter_mut().enumerate() {
            *v = c64::new(
                self.k0[i] - w2 * self.m0[i],
                omega * self.c0[i] + wo * self.g[i],
            );
        }
        if let Some(k2) = &self.k2 {
            let s2 = rotor_speed * rotor_speed;
            for (v, k) in a.data.iter_mut().zip(k2) {
                v.re += s2 * k;
            }
        }
        for s in &self.bearings {
            let bc = BearingCoefficients::of(s.bearing, rotor_speed);
            let mut z = [0.0f64; 4];
            for (i, zi) in z.iter_mut().enumerate() {
                *zi = bc.k[i] - w2 * bc.m[i];
            }
            stamp(&z, s.node, s.link, &mut |i, j, v| {
                a.add(i, j, c64::new(v, 0.0))
            });
            let cw = bc.c.map(|c| omega * c);
            stamp(&cw, s.node, s.link, &mut |i, j, v| {
                a.add(i, j, c64::new(0.0, v))
            });
        }
    }

    /// Solves (K − ω²M + iω(C + ΩG)) x = rhs in place, reusing the workspaces.
    pub fn solve(
        &self,
        rotor_speed: f64,
        omega: f64,
        rhs: &mut [c64],
        a: &mut BandMatrix<c64>,
        lu: &mut BandLu<c64>,
    ) -> Result<()> {
        if rhs.len() != self.n {
            return Err(Error::Argument(format!(
                "right-hand side has {} entries, the system {}",
                rhs.len(),
                self.n
            )));
        }
        self.fill(rotor_speed, omega, a);
        lu.factor(a).map_err(|e| match e {
            Error::Numerical(m) => Error::Numerical(format!(
                "dynamic stiffness at rotor speed {rotor_speed} rad/s, frequency {omega} rad/s: {m}"
            )),
            e => e,
        })?;
        lu.solve_in_place(rhs);
        Ok(())
    }
}
