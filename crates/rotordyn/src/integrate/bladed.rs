//! Time integration of a [`BladedSystem`] under an imposed speed Ω(t), with optional
//! nonlinear elements on its coordinates, and the Jacobi integral used to check it.
//!
//! The equations are M(t) z̈ + C(t) ż + K(t) z = f(t) + f_nl(t, z, ż) with the time-periodic
//! matrices of [`BladedSystem::periodic_matrices_into`] evaluated at the rotor angle η(t),
//! speed Ω(t) and acceleration Ω̇(t). See docs/theory/brsb-lumped-model.md.
//!
//! The blade blocks of M(t) are constant and couple only to the rotor coordinates, so the
//! mass solves and Newton solves go through the Schur complement on the rotor block
//! ([`schur`]; blade mass blocks factorised once), and the products with C(t), K(t) and
//! M(t) skip the zero blade–blade blocks. A system without that pattern (checked at
//! construction) falls back to dense LU. At constant speed the entries that vary with the
//! rotor angle are evaluated from their Fourier coefficients ([`harmonic`]) instead of
//! re-assembling the matrices, and the residuals of the Newton iterations come from the
//! block structure with the rotor–blade couplings in low-rank form ([`operator`]).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Mat, Par};

use super::{SecondOrderSystem, SpeedProfile};
use crate::assembly::bladed::{BladedSystem, PeriodicMatrices};
use crate::elements::nonlinear::NonlinearElement;
use crate::error::{Error, Result};

mod harmonic;
mod jacobi;
mod nl;
mod operator;
mod schur;
mod torsion;
use harmonic::Harmonic;
pub use jacobi::{jacobi_integral, rotor_fixed_matrices};
use nl::{each_element, NlBufs};
use operator::ArrowProduct;
use schur::{ArrowLu, Layout};
use torsion::check_torsion_restrained;

pub use crate::assembly::bladed_build::LUMPED_PAIRS;

/// A bladed system driven at Ω(t), ready for the integrators of [`crate::integrate`].
pub struct BladedTransient {
    sys: BladedSystem,
    speed: SpeedProfile,
    /// Rotor angle at t = 0, rad (a run continued from a state).
    angle0: f64,
    nonlinear: Vec<Box<dyn NonlinearElement>>,
    pm: PeriodicMatrices,
    f: Vec<f64>,
    /// Fourier coefficients of the angle-dependent entries (constant speed only).
    harmonic: Option<Harmonic>,
    /// f(t) alone at `assembled_t` (the time of the matrices in `pm`).
    f0: Vec<f64>,
    assembled_t: f64,
    /// Time of the mass factorisation in `mass`.
    mass_t: f64,
    lu: Mat<f64>,
    rhs: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    stack: MemBuffer,
    factored: bool,
    /// Per column j, the rows beyond the rotor rows that may be nonzero in M, C, K.
    rows: Vec<(usize, usize)>,
    /// (column, first row, end row) runs that hold every entry of M, C, K that can be
    /// nonzero (the pattern of two arbitrary instants, gaps of ≤ 2 rows merged): the
    /// products loop over these.
    runs: Vec<(usize, usize, usize)>,
    /// Schur-complement mass solver (blade blocks factorised once), if M has the pattern.
    mass: Option<ArrowLu>,
    /// Schur-complement Newton solver, if the nonlinear elements keep the pattern.
    newton: Option<ArrowLu>,
    /// The last `factor_newton` went through `newton` (else through the dense LU).
    newton_arrow: bool,
    /// Structured residual products (constant speed, arrow pattern).
    op: Option<ArrowProduct>,
    /// Gather/scatter buffers of the nonlinear elements.
    nl: NlBufs,
    /// Harmonic forces A cos(ωt + φ) on coordinates: (coordinate, A, ω, φ in rad).
    harmonics: Vec<(usize, f64, f64, f64)>,
}

impl std::fmt::Debug for BladedTransient {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BladedTransient")
            .field("n", &self.f.len())
            .field("speed", &self.speed)
            .field("nonlinear", &self.nonlinear)
            .finish_non_exhaustive()
    }
}

impl BladedTransient {
    /// Wraps `sys` under the speed profile `speed`; the `nonlinear` elements' DOFs index the
    /// bladed coordinates (rotor first, then the blades).
    pub fn new(
        sys: BladedSystem,
        speed: SpeedProfile,
        nonlinear: Vec<Box<dyn NonlinearElement>>,
    ) -> Result<BladedTransient> {
        let n = sys.n();
        for el in &nonlinear {
            if let Some(&d) = el.dofs().iter().find(|&&d| d >= n) {
                return Err(Error::Argument(format!(
                    "nonlinear element '{}' acts on coordinate {d}, but the bladed system has {n}",
                    el.label()
                )));
            }
        }
        check_torsion_restrained(&sys, &speed)?;
        let big = nonlinear.iter().map(|e| e.dofs().len()).max().unwrap_or(0);
        // The arrow pattern, checked on two arbitrary instants (inter-blade entries zero,
        // blade mass blocks constant).
        let layout = Layout::of(&sys);
        let p1 = sys.periodic_matrices(0.7137, 123.4, 7.7);
        let p2 = sys.periodic_matrices(2.3, 456.0, -3.1);
        let arrow = layout.n() == n
            && layout.is_arrow(&p1)
            && layout.is_arrow(&p2)
            && layout.same_blade_blocks(&p1.m, &p2.m);
        let nr = sys.n_rotor();
        let rows = if arrow {
            layout.column_rows()
        } else {
            vec![(nr, n); n]
        };
        let runs = nonzero_runs(&p1, &p2, &rows, nr);
        let mass = if arrow {
            let mut lu = ArrowLu::new(&layout);
            lu.factor(&p1.m, true).map_err(|(i, p)| Error::Diverged {
                time: 0.0,
                dof: sys.dof_name(i),
                value: p,
                reason: "singular mass matrix".into(),
            })?;
            Some(lu)
        } else {
            None
        };
        // Newton matrices keep the pattern unless an element couples two blades.
        let within_one_blade = |d: &[usize]| {
            let mut b = d.iter().filter_map(|&i| layout.block_of(i));
            let first = b.next();
            b.all(|x| Some(x) == first)
        };
        let newton = (arrow && nonlinear.iter().all(|e| within_one_blade(e.dofs())))
            .then(|| ArrowLu::new(&layout));
        let req = factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq));
        let fit = match speed {
            SpeedProfile::Constant(w) => Harmonic::fit(&sys, w),
            SpeedProfile::Linear { .. } | SpeedProfile::Piecewise(_) => None,
        };
        let op = match speed {
            SpeedProfile::Constant(w) if arrow => ArrowProduct::fit(&sys, w, &layout),
            _ => None,
        };
        let (harmonic, pm, f0) = match fit {
            Some((h, pm, f)) => (Some(h), pm, f),
            None => (
                None,
                PeriodicMatrices {
                    m: Mat::zeros(n, n),
                    c: Mat::zeros(n, n),
                    k: Mat::zeros(n, n),
                },
                vec![0.0; n],
            ),
        };
        Ok(BladedTransient {
            pm,
            harmonic,
            f: vec![0.0; n],
            f0,
            assembled_t: f64::NAN,
            mass_t: f64::NAN,
            lu: Mat::zeros(n, n),
            rhs: Mat::zeros(n, 1),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            stack: MemBuffer::new(req),
            factored: false,
            rows,
            runs,
            mass,
            newton,
            newton_arrow: false,
            op,
            nl: NlBufs::new(big),
            harmonics: vec![],
            sys,
            speed,
            angle0: 0.0,
            nonlinear,
        })
    }

    /// Drops the Schur-complement solvers (dense LU and full products), for tests.
    #[cfg(test)]
    fn force_dense(&mut self) {
        let (nr, n) = (self.sys.n_rotor(), self.f.len());
        self.harmonic = None;
        self.assembled_t = f64::NAN;
        self.rows = vec![(nr, n); n];
        self.runs = (0..n).map(|j| (j, 0, n)).collect();
        self.mass = None;
        self.newton = None;
        self.op = None;
    }

    /// Whether the residuals come from the structured products of [`operator`].
    pub fn structured_residual(&self) -> bool {
        self.op.is_some()
    }

    /// Whether the mass and Newton solves use the Schur complement on the rotor block.
    pub fn uses_schur(&self) -> (bool, bool) {
        (self.mass.is_some(), self.newton.is_some())
    }

    /// Number of matrix and forcing entries evaluated per call from their Fourier
    /// coefficients in the rotor angle (`None`: the matrices are assembled directly).
    pub fn angle_dependent_entries(&self) -> Option<usize> {
        self.harmonic.as_ref().map(|h| h.len())
    }

    /// The wrapped system.
    pub fn system(&self) -> &BladedSystem {
        &self.sys
    }

    /// The speed profile.
    pub fn speed_profile(&self) -> SpeedProfile {
        self.speed
    }

    /// Rotor angle η(t) = η(0) + ∫₀ᵗ Ω dt, rad.
    pub fn angle(&self, t: f64) -> f64 {
        self.angle0 + self.speed.angle(t)
    }

    /// Sets the rotor angle η(0) at t = 0 (0 unless a run continues from a state), rad.
    pub fn set_start_angle(&mut self, angle: f64) {
        self.angle0 = angle;
        self.assembled_t = f64::NAN;
    }

    /// Matrices and forcing at time `t` into the work buffers (`self.f` = f(t)). They
    /// depend on t only, so repeated calls at the same t (Newton iterations of one stage)
    /// reuse the last assembly.
    fn assemble(&mut self, t: f64) {
        if t.to_bits() != self.assembled_t.to_bits() {
            let (eta, w, al) = (self.angle(t), self.speed.speed(t), self.speed.accel(t));
            match &mut self.harmonic {
                Some(h) => h.eval_into(eta, &mut self.pm, &mut self.f0),
                None => {
                    self.sys.periodic_matrices_into(eta, w, al, &mut self.pm);
                    self.sys.forcing_into(eta, w, al, &mut self.f0);
                }
            }
            self.assembled_t = t;
        }
        self.f.copy_from_slice(&self.f0);
        for &(i, amp, w, ph) in &self.harmonics {
            self.f[i] += amp * (w * t + ph).cos();
        }
    }

    /// Adds harmonic forces A cos(ωt + φ) on coordinates: `(coordinate, A, ω rad/s, φ rad)`
    /// (N or N·m; the rotor coordinates are the first [`BladedSystem::n_rotor`]).
    pub fn add_harmonic_forces(&mut self, forces: &[(usize, f64, f64, f64)]) -> Result<()> {
        let n = self.f.len();
        for &(i, amp, w, ph) in forces {
            if i >= n || !(amp.is_finite() && w.is_finite() && ph.is_finite()) {
                return Err(Error::Argument(format!(
                    "harmonic force on coordinate {i} (amplitude {amp}, frequency {w} rad/s, \
                     phase {ph} rad): the coordinate must be below {n} and the values finite"
                )));
            }
        }
        self.harmonics.extend_from_slice(forces);
        // Cached f(t) no longer includes everything.
        self.assembled_t = f64::NAN;
        Ok(())
    }

    /// Adds the nonlinear forces into `self.f` and, with `jac = Some((cv, cq))`, subtracts
    /// cv ∂f/∂v + cq ∂f/∂q from `self.lu`.
    fn add_nonlinear(&mut self, t: f64, q: &[f64], v: &[f64], jac: Option<(f64, f64)>) {
        let tw = (t, self.angle(t), self.speed.speed(t));
        let (f, lu) = (&mut self.f, &mut self.lu);
        each_element(&self.nonlinear, &mut self.nl, tw, q, v, |d, b| {
            let m = d.len();
            for (a, &g) in d.iter().enumerate() {
                f[g] += b.f[a];
            }
            if let Some((cv, cq)) = jac {
                for (a, &ga) in d.iter().enumerate() {
                    for (c, &gc) in d.iter().enumerate() {
                        lu[(ga, gc)] -= cv * b.dv[a * m + c] + cq * b.dq[a * m + c];
                    }
                }
            }
        });
    }

    /// F = f − C v − K q (+ f_nl, already in `self.f`) into `self.f`, column by column
    /// over the rows that may be nonzero.
    fn subtract_linear(&mut self, q: &[f64], v: &[f64]) {
        let (c, k, f) = (&self.pm.c, &self.pm.k, &mut self.f);
        for &(j, lo, hi) in &self.runs {
            let (vj, qj) = (v[j], q[j]);
            let (cj, kj) = (&c.col_as_slice(j)[lo..hi], &k.col_as_slice(j)[lo..hi]);
            for ((x, &cc), &kk) in f[lo..hi].iter_mut().zip(cj).zip(kj) {
                *x -= cc * vj + kk * qj;
            }
        }
    }

    /// r = M a + C v + K q − `self.f` in one pass over the columns.
    fn residual_products(&self, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) {
        for (x, &f) in r.iter_mut().zip(&self.f) {
            *x = -f;
        }
        let pm = &self.pm;
        for &(j, lo, hi) in &self.runs {
            let (aj, vj, qj) = (a[j], v[j], q[j]);
            let mj = &pm.m.col_as_slice(j)[lo..hi];
            let (cj, kj) = (&pm.c.col_as_slice(j)[lo..hi], &pm.k.col_as_slice(j)[lo..hi]);
            for (x, ((&mm, &cc), &kk)) in r[lo..hi].iter_mut().zip(mj.iter().zip(cj).zip(kj)) {
                *x += mm * aj + cc * vj + kk * qj;
            }
        }
    }

    /// Error for a zero or non-finite pivot `p` at coordinate `i` at time `t`.
    fn singular(&self, t: f64, (i, p): (usize, f64)) -> Error {
        Error::Diverged {
            time: t,
            dof: self.sys.dof_name(i),
            value: p,
            reason: "singular or non-finite system matrix".into(),
        }
    }

    /// LU of `self.lu` in place.
    fn factor(&mut self, t: f64) -> Result<()> {
        factor::lu_in_place(
            self.lu.as_mut(),
            &mut self.perm,
            &mut self.perm_inv,
            Par::Seq,
            MemStack::new(&mut self.stack),
            Default::default(),
        );
        let n = self.lu.nrows();
        for i in 0..n {
            let p = self.lu[(i, i)];
            if !(p.is_finite() && p != 0.0) {
                self.factored = false;
                return Err(Error::Diverged {
                    time: t,
                    dof: self.sys.dof_name(i),
                    value: p,
                    reason: "singular or non-finite system matrix".into(),
                });
            }
        }
        self.factored = true;
        Ok(())
    }

    /// Solves with the last factorisation, `b` in and out.
    fn solve(&mut self, b: &mut [f64]) -> Result<()> {
        if !self.factored {
            return Err(Error::Numerical(
                "bladed system: solve before a successful factorisation".into(),
            ));
        }
        let n = b.len();
        for (i, &x) in b.iter().enumerate() {
            self.rhs[(i, 0)] = x;
        }
        let lu = self.lu.as_ref();
        // SAFETY-free construction: perm and perm_inv come from lu_in_place.
        let perm = PermRef::new_checked(&self.perm, &self.perm_inv, n);
        solve::solve_in_place(
            lu,
            lu,
            perm,
            self.rhs.as_mut(),
            Par::Seq,
            MemStack::new(&mut self.stack),
        );
        for (i, x) in b.iter_mut().enumerate() {
            *x = self.rhs[(i, 0)];
        }
        Ok(())
    }
}

impl SecondOrderSystem for BladedTransient {
    fn dim(&self) -> usize {
        self.f.len()
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<()> {
        self.assemble(t);
        self.add_nonlinear(t, q, v, None);
        self.subtract_linear(q, v);
        a.copy_from_slice(&self.f);
        if let Some(lu) = &mut self.mass {
            if t.to_bits() != self.mass_t.to_bits() {
                self.mass_t = f64::NAN;
                if let Err(e) = lu.factor(&self.pm.m, false) {
                    return Err(self.singular(t, e));
                }
                self.mass_t = t;
            }
            lu.solve(a);
            return Ok(());
        }
        self.lu.copy_from(&self.pm.m);
        self.factor(t)?;
        self.solve(a)
    }

    fn residual(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()> {
        let eta = self.angle(t);
        if let Some(op) = &mut self.op {
            let tw = (t, eta, self.speed.speed(t));
            op.set_angle(tw.1);
            op.apply(q, v, a, r);
            for &(i, amp, w, ph) in &self.harmonics {
                r[i] -= amp * (w * t + ph).cos();
            }
            each_element(&self.nonlinear, &mut self.nl, tw, q, v, |d, b| {
                for (&g, &fg) in d.iter().zip(&b.f) {
                    r[g] -= fg;
                }
            });
            return Ok(());
        }
        self.assemble(t);
        self.add_nonlinear(t, q, v, None);
        self.residual_products(q, v, a, r);
        Ok(())
    }

    fn factor_newton(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        _a: &[f64],
        ca: f64,
        cv: f64,
        cq: f64,
    ) -> Result<()> {
        self.assemble(t);
        let (n, nr) = (self.f.len(), self.sys.n_rotor());
        // With the Schur solver only the rotor rows and own blocks are read (and written).
        let arrow = self.newton.is_some();
        for j in 0..n {
            let (lo, hi) = if arrow { self.rows[j] } else { (nr, n) };
            let (mj, cj, kj) = (
                self.pm.m.col_as_slice(j),
                self.pm.c.col_as_slice(j),
                self.pm.k.col_as_slice(j),
            );
            let dst = self.lu.col_as_slice_mut(j);
            for r in [0..nr, lo..hi] {
                for i in r {
                    dst[i] = ca * mj[i] + cv * cj[i] + cq * kj[i];
                }
            }
        }
        self.add_nonlinear(t, q, v, Some((cv, cq)));
        self.newton_arrow = arrow;
        match &mut self.newton {
            Some(lu) => {
                self.factored = false;
                let res = lu.factor(&self.lu, true);
                self.newton_arrow = res.is_ok();
                res.map_err(|e| self.singular(t, e))
            }
            None => self.factor(t),
        }
    }

    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()> {
        match (&mut self.newton, self.newton_arrow) {
            (Some(lu), true) => {
                lu.solve(b);
                Ok(())
            }
            _ => self.solve(b),
        }
    }

    fn dof_name(&self, i: usize) -> String {
        self.sys.dof_name(i)
    }
}

/// Row runs of each column holding every entry of M, C, K that is nonzero at either
/// instant `p1`, `p2`, within the rows the pattern allows (rotor rows and `rows[j]`).
fn nonzero_runs(
    p1: &PeriodicMatrices,
    p2: &PeriodicMatrices,
    rows: &[(usize, usize)],
    nr: usize,
) -> Vec<(usize, usize, usize)> {
    let mut runs = Vec::new();
    for (j, &(lo, hi)) in rows.iter().enumerate() {
        let nz = |i: usize| {
            [&p1.m, &p1.c, &p1.k, &p2.m, &p2.c, &p2.k]
                .iter()
                .any(|a| a[(i, j)] != 0.0)
        };
        operator::push_runs(j, (0..nr).chain(lo..hi).filter(|&i| nz(i)), &mut runs);
    }
    runs
}

#[cfg(test)]
mod tests;
