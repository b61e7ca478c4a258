//! Energy terms (for energy-balance checks) and static equilibrium of [`FeTransient`].

use super::dia::mul_add;
use super::FeTransient;
use crate::assembly::Dof;
use crate::elements::bearing::stamp;
use crate::error::{Error, Result};
use crate::integrate::static_newton::{length_scale, solve_static, NewtonSetup, StaticSystem};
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
    /// no unbalance or harmonic forces), by the damped Newton method with load ramp of
    /// [`crate::integrate::static_newton`] from `q_guess`.
    pub fn static_equilibrium(&mut self, t: f64, q_guess: &[f64]) -> Result<Vec<f64>> {
        let n = self.n;
        if q_guess.len() != n {
            return Err(Error::Argument(format!(
                "static equilibrium: guess has {} entries, the system has {n}",
                q_guess.len()
            )));
        }
        self.static_only = true;
        let setup = self.static_setup();
        let mut p = FeStatic {
            fe: self,
            t,
            z: vec![0.0; n],
        };
        let out = solve_static(
            &mut p,
            q_guess,
            &setup,
            "transient: static start under gravity",
        );
        self.static_only = false;
        out.map(|s| s.q)
    }

    /// Scales (smallest clearance for translations, that over the span for rotations) and
    /// the elements' coordinates for [`solve_static`].
    fn static_setup(&self) -> NewtonSetup {
        let l = length_scale(&self.nl);
        let z = &self.dofs.node_z;
        let span = z.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - z.iter().cloned().fold(f64::INFINITY, f64::min);
        let span = if span.is_finite() && span > 0.0 {
            span
        } else {
            1.0
        };
        let mut scale = vec![l; self.n];
        for node in &self.index {
            for d in [Dof::Rx, Dof::Ry, Dof::Rz] {
                if let Some(i) = node[d as usize] {
                    scale[i] = l / span;
                }
            }
        }
        let elements = (0..self.nl.len())
            .map(|e| {
                (
                    self.nl[e].label().to_string(),
                    self.nl_map[self.nl_off[e]..self.nl_off[e + 1]].to_vec(),
                )
            })
            .collect();
        NewtonSetup {
            scale,
            elements,
            nonlinear: !self.nl.is_empty(),
        }
    }
}

/// [`FeTransient`] in static mode as a [`StaticSystem`]: r = K q − f_nl − λ f_gravity.
struct FeStatic<'a> {
    fe: &'a mut FeTransient,
    t: f64,
    z: Vec<f64>,
}

impl StaticSystem for FeStatic<'_> {
    fn dim(&self) -> usize {
        self.fe.n
    }

    fn residual(&mut self, q: &[f64], lambda: f64, r: &mut [f64]) -> Result<()> {
        self.fe.residual(self.t, q, &self.z, &self.z, r)?;
        for (ri, g) in r.iter_mut().zip(&self.fe.gravity) {
            *ri += (1.0 - lambda) * g;
        }
        Ok(())
    }

    fn factor(&mut self, q: &[f64], mu: f64) -> Result<()> {
        self.fe
            .factor_newton(self.t, q, &self.z, &self.z, mu, 0.0, 1.0)
    }

    fn solve(&mut self, b: &mut [f64]) -> Result<()> {
        self.fe.solve_newton(b)
    }

    fn dof_name(&self, i: usize) -> String {
        self.fe.dof_name(i)
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
