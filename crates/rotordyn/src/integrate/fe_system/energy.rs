//! Energy terms (for energy-balance checks) and static equilibrium of [`FeTransient`].

use super::dia::mul_add;
use super::FeTransient;
use crate::elements::bearing::stamp;
use crate::error::{Error, Result};
use crate::integrate::SecondOrderSystem;

/// Energy content and power flows at one state (for energy-balance checks).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyTerms {
    /// Kinetic energy ½ q̇ᵀ M q̇, J.
    pub kinetic: f64,
    /// Strain energy of the linear part ½ qᵀ (K + K_b + Ω² K₂) q, J.
    pub potential: f64,
    /// Power of the external forces f_extᵀ q̇, W.
    pub power_external: f64,
    /// Power of the nonlinear forces f_nlᵀ q̇, W.
    pub power_nonlinear: f64,
    /// Power dissipated by the linear damping q̇ᵀ (C + C_b) q̇, W.
    pub power_dissipated: f64,
    /// Power of the angular-acceleration stiffness −Ω̇ q̇ᵀ K_acc q, W.
    pub power_acceleration: f64,
}

impl FeTransient {
    /// Energies and powers at (t, q, v) (see [`EnergyTerms`]).
    pub fn energy_terms(&mut self, t: f64, q: &[f64], v: &[f64]) -> EnergyTerms {
        let n = self.n;
        let (w, wd) = self.speeds(t);
        self.prepare(w, wd);
        let mut tmp = vec![0.0; n];
        mul_add(&self.m, v, &mut tmp);
        let kinetic = 0.5 * dot(v, &tmp);
        let (w, wd) = (self.speed.speed(t), self.speed.accel(t));
        self.update_bearings(w);
        let (mut kq, mut cv, mut aq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        mul_add(&self.k0, q, &mut kq);
        mul_add(&self.c0, v, &mut cv);
        mul_add(&self.kacc, q, &mut aq);
        if let Some(k2) = &self.k2 {
            let mut k2q = vec![0.0; n];
            mul_add(k2, q, &mut k2q);
            kq.iter_mut().zip(&k2q).for_each(|(a, b)| *a += w * w * b);
        }
        for s in &self.bearings {
            stamp(&s.k, s.node, s.link, &mut |i, j, val| kq[i] += val * q[j]);
            stamp(&s.c, s.node, s.link, &mut |i, j, val| cv[i] += val * v[j]);
        }
        tmp.fill(0.0);
        self.add_external(t, &mut tmp);
        let power_external = dot(&tmp, v);
        tmp.fill(0.0);
        self.eval_nonlinear(t, q, v, Some(&mut tmp));
        EnergyTerms {
            kinetic,
            potential: 0.5 * dot(q, &kq),
            power_external,
            power_nonlinear: dot(&tmp, v),
            power_dissipated: dot(v, &cv),
            power_acceleration: -wd * dot(v, &aq),
        }
    }

    /// Static equilibrium under gravity and the nonlinear forces at time `t` (speed Ω(t),
    /// no unbalance or harmonic forces), by Newton's method from `q_guess`.
    pub fn static_equilibrium(&mut self, t: f64, q_guess: &[f64]) -> Result<Vec<f64>> {
        let n = self.n;
        if q_guess.len() != n {
            return Err(Error::Argument(format!(
                "static equilibrium: guess has {} entries, the system has {n}",
                q_guess.len()
            )));
        }
        self.static_only = true;
        let out = self.static_newton(t, q_guess);
        self.static_only = false;
        out
    }

    fn static_newton(&mut self, t: f64, q_guess: &[f64]) -> Result<Vec<f64>> {
        let n = self.n;
        let mut q = q_guess.to_vec();
        let z = vec![0.0; n];
        let mut r = vec![0.0; n];
        for _ in 0..50 {
            self.residual(t, &q, &z, &z, &mut r)?;
            self.factor_newton(t, &q, &z, &z, 0.0, 0.0, 1.0).map_err(|e| {
                Error::Numerical(format!(
                    "static equilibrium: stiffness is singular ({e}); a DOF has no support (free torsion or axial motion?)"
                ))
            })?;
            self.solve_newton(&mut r)?;
            let mut dmax = 0.0f64;
            let mut qmax = 0.0f64;
            for (qi, di) in q.iter_mut().zip(&r) {
                *qi -= di;
                dmax = dmax.max(di.abs());
                qmax = qmax.max(qi.abs());
            }
            if !dmax.is_finite() {
                break;
            }
            if dmax <= 1e-12 * qmax.max(1e-9) {
                return Ok(q);
            }
        }
        Err(Error::Numerical(
            "static equilibrium: Newton's method did not converge in 50 iterations".into(),
        ))
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
