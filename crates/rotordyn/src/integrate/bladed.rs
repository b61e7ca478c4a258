//! Time integration of a [`BladedSystem`] under an imposed speed Ω(t), with optional
//! nonlinear elements on its coordinates, and the Jacobi integral used to check it.
//!
//! The equations are M(t) z̈ + C(t) ż + K(t) z = f(t) + f_nl(t, z, ż) with the time-periodic
//! matrices of [`BladedSystem::periodic_matrices_into`] evaluated at the rotor angle η(t),
//! speed Ω(t) and acceleration Ω̇(t). See docs/theory/brsb-lumped-model.md.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Mat, Par};

use super::{SecondOrderSystem, SpeedProfile};
use crate::assembly::bladed::{BladedSystem, PeriodicMatrices};
use crate::elements::nonlinear::{NlInput, NlOutput, NonlinearElement};
use crate::error::{Error, Result};

/// The lateral (x, y) coordinate pairs of the lumped rotor D = {x1, y1, x2, y2, φ, x3, y3}.
pub const LUMPED_PAIRS: [(usize, usize); 3] = [(0, 1), (2, 3), (5, 6)];

/// A bladed system driven at Ω(t), ready for the integrators of [`crate::integrate`].
pub struct BladedTransient {
    sys: BladedSystem,
    speed: SpeedProfile,
    nonlinear: Vec<Box<dyn NonlinearElement>>,
    pm: PeriodicMatrices,
    f: Vec<f64>,
    lu: Mat<f64>,
    rhs: Mat<f64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    stack: MemBuffer,
    factored: bool,
    // Gather/scatter buffers of the nonlinear elements (largest element size).
    nl_q: Vec<f64>,
    nl_v: Vec<f64>,
    nl_f: Vec<f64>,
    nl_dq: Vec<f64>,
    nl_dv: Vec<f64>,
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
        let big = nonlinear.iter().map(|e| e.dofs().len()).max().unwrap_or(0);
        let req = factor::lu_in_place_scratch::<usize, f64>(n, n, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(n, 1, Par::Seq));
        Ok(BladedTransient {
            pm: PeriodicMatrices {
                m: Mat::zeros(n, n),
                c: Mat::zeros(n, n),
                k: Mat::zeros(n, n),
            },
            f: vec![0.0; n],
            lu: Mat::zeros(n, n),
            rhs: Mat::zeros(n, 1),
            perm: vec![0; n],
            perm_inv: vec![0; n],
            stack: MemBuffer::new(req),
            factored: false,
            nl_q: vec![0.0; big],
            nl_v: vec![0.0; big],
            nl_f: vec![0.0; big],
            nl_dq: vec![0.0; big * big],
            nl_dv: vec![0.0; big * big],
            sys,
            speed,
            nonlinear,
        })
    }

    /// The wrapped system.
    pub fn system(&self) -> &BladedSystem {
        &self.sys
    }

    /// The speed profile.
    pub fn speed_profile(&self) -> SpeedProfile {
        self.speed
    }

    /// Matrices and forcing at time `t` into the work buffers.
    fn assemble(&mut self, t: f64) {
        let (eta, w, al) = (
            self.speed.angle(t),
            self.speed.speed(t),
            self.speed.accel(t),
        );
        self.sys.periodic_matrices_into(eta, w, al, &mut self.pm);
        self.sys.forcing_into(eta, w, al, &mut self.f);
    }

    /// Adds the nonlinear forces into `self.f` and, with `jac = Some((cv, cq))`, subtracts
    /// cv ∂f/∂v + cq ∂f/∂q from `self.lu`.
    fn add_nonlinear(&mut self, t: f64, q: &[f64], v: &[f64], jac: Option<(f64, f64)>) {
        let (eta, w) = (self.speed.angle(t), self.speed.speed(t));
        for el in &self.nonlinear {
            let d = el.dofs();
            let m = d.len();
            for (a, &g) in d.iter().enumerate() {
                self.nl_q[a] = q[g];
                self.nl_v[a] = v[g];
            }
            el.evaluate(
                &NlInput {
                    t,
                    angle: eta,
                    speed: w,
                    q: &self.nl_q[..m],
                    v: &self.nl_v[..m],
                },
                &mut NlOutput {
                    f: &mut self.nl_f[..m],
                    dfdq: &mut self.nl_dq[..m * m],
                    dfdv: &mut self.nl_dv[..m * m],
                },
            );
            for (a, &g) in d.iter().enumerate() {
                self.f[g] += self.nl_f[a];
            }
            if let Some((cv, cq)) = jac {
                for (a, &ga) in d.iter().enumerate() {
                    for (b, &gb) in d.iter().enumerate() {
                        self.lu[(ga, gb)] -=
                            cv * self.nl_dv[a * m + b] + cq * self.nl_dq[a * m + b];
                    }
                }
            }
        }
    }

    /// F = f − C v − K q (+ f_nl, already in `self.f`) into `self.f`.
    fn subtract_linear(&mut self, q: &[f64], v: &[f64]) {
        let n = self.f.len();
        let (c, k) = (&self.pm.c, &self.pm.k);
        for i in 0..n {
            let mut s = 0.0;
            for j in 0..n {
                s += c[(i, j)] * v[j] + k[(i, j)] * q[j];
            }
            self.f[i] -= s;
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
        self.lu.copy_from(&self.pm.m);
        self.factor(t)?;
        a.copy_from_slice(&self.f);
        self.solve(a)
    }

    fn residual(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()> {
        self.assemble(t);
        self.add_nonlinear(t, q, v, None);
        self.subtract_linear(q, v);
        let n = r.len();
        for i in 0..n {
            let mut s = 0.0;
            for j in 0..n {
                s += self.pm.m[(i, j)] * a[j];
            }
            r[i] = s - self.f[i];
        }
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
        let n = self.f.len();
        for j in 0..n {
            for i in 0..n {
                self.lu[(i, j)] =
                    ca * self.pm.m[(i, j)] + cv * self.pm.c[(i, j)] + cq * self.pm.k[(i, j)];
            }
        }
        self.add_nonlinear(t, q, v, Some((cv, cq)));
        self.factor(t)
    }

    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()> {
        self.solve(b)
    }

    fn dof_name(&self, i: usize) -> String {
        self.sys.dof_name(i)
    }
}

/// Rotation of the lateral pairs by η: z = T(η) w (inertial from rotor-fixed).
fn rotate(pairs: &[(usize, usize)], eta: f64, w: &mut [f64], inverse: bool) {
    let (s, c) = eta.sin_cos();
    let s = if inverse { -s } else { s };
    for &(i, j) in pairs {
        let (a, b) = (w[i], w[j]);
        w[i] = c * a - s * b;
        w[j] = s * a + c * b;
    }
}

/// The equations at constant speed `speed` in rotor-fixed lateral coordinates w = T(η)ᵀz
/// (each pair in `pairs` rotated back by the rotor angle `angle`): (M_w, C_w, K_w) with
/// M_w = TᵀMT, C_w = Tᵀ(C + 2ΩME)T, K_w = Tᵀ(K + ΩCE − Ω²MP)T (E: +90° rotation of the
/// pairs, P: projector on them). For isotropic supports they do not depend on the angle.
pub fn rotor_fixed_matrices(
    sys: &BladedSystem,
    pairs: &[(usize, usize)],
    speed: f64,
    angle: f64,
) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    let pm = sys.periodic_matrices(angle, speed, 0.0);
    let n = sys.n();
    // A E: column i of A E is A[:, j] (E e_i = e_j), column j is −A[:, i].
    let times_e = |a: &Mat<f64>| {
        let mut out = Mat::<f64>::zeros(n, n);
        for &(i, j) in pairs {
            for r in 0..n {
                out[(r, i)] = a[(r, j)];
                out[(r, j)] = -a[(r, i)];
            }
        }
        out
    };
    let times_p = |a: &Mat<f64>| {
        let mut out = Mat::<f64>::zeros(n, n);
        for &(i, j) in pairs {
            for r in 0..n {
                out[(r, i)] = a[(r, i)];
                out[(r, j)] = a[(r, j)];
            }
        }
        out
    };
    let (me, ce, mp) = (times_e(&pm.m), times_e(&pm.c), times_p(&pm.m));
    let cw = Mat::from_fn(n, n, |r, c| pm.c[(r, c)] + 2.0 * speed * me[(r, c)]);
    let kw = Mat::from_fn(n, n, |r, c| {
        pm.k[(r, c)] + speed * ce[(r, c)] - speed * speed * mp[(r, c)]
    });
    // Tᵀ A T: rotate rows and columns back by the angle.
    let congruence = |a: Mat<f64>| {
        let mut a = a;
        let mut col = vec![0.0; n];
        for c in 0..n {
            for r in 0..n {
                col[r] = a[(r, c)];
            }
            rotate(pairs, angle, &mut col, true);
            for r in 0..n {
                a[(r, c)] = col[r];
            }
        }
        for r in 0..n {
            for c in 0..n {
                col[c] = a[(r, c)];
            }
            rotate(pairs, angle, &mut col, true);
            for c in 0..n {
                a[(r, c)] = col[c];
            }
        }
        a
    };
    (congruence(pm.m), congruence(cw), congruence(kw))
}

/// Jacobi integral J = H − Ω L_z of the linearised system at constant speed `speed` (rad/s)
/// at rotor angle `angle`, state (`q`, `v`) in the bladed coordinates: the energy function of
/// the time-invariant equations in rotor-fixed lateral coordinates,
/// J = ½ uᵀM u + ½ zᵀ(K + ΩCE − Ω²MP) z − fᵀz with u = ż − ΩEz. Conserved without damping,
/// nonlinear forces, gravity and run-up, for isotropic supports (docs/theory/brsb-lumped-model.md).
pub fn jacobi_integral(
    sys: &BladedSystem,
    pairs: &[(usize, usize)],
    speed: f64,
    angle: f64,
    q: &[f64],
    v: &[f64],
) -> f64 {
    let n = sys.n();
    let pm = sys.periodic_matrices(angle, speed, 0.0);
    let f = sys.forcing(angle, speed, 0.0);
    // u = ż − Ω E z and E z.
    let mut ez = vec![0.0; n];
    for &(i, j) in pairs {
        ez[i] = -q[j];
        ez[j] = q[i];
    }
    let u: Vec<f64> = (0..n).map(|i| v[i] - speed * ez[i]).collect();
    let mut jac = 0.0;
    for r in 0..n {
        let (mut mu, mut kz) = (0.0, 0.0);
        for c in 0..n {
            mu += pm.m[(r, c)] * u[c];
            // (K + ΩCE − Ω²MP) z: (CE z)_r = Σ_c C[r, c] (Ez)_c, (MP z)_r = Σ_pairs M[r, ·] z.
            kz += pm.k[(r, c)] * q[c] + speed * pm.c[(r, c)] * ez[c];
        }
        for &(i, j) in pairs {
            kz -= speed * speed * (pm.m[(r, i)] * q[i] + pm.m[(r, j)] * q[j]);
        }
        jac += 0.5 * u[r] * mu + 0.5 * q[r] * kz - f[r] * q[r];
    }
    jac
}

#[cfg(test)]
mod tests;
