//! [`FeTransient`] as a [`SecondOrderSystem`]: acceleration, residual, Newton factorisation
//! and solve (with the low-rank tangent update), and the lagged nonlinear forces.

use super::blocks::BlockLu;
use super::dia::Dia;
use super::lowrank::NlBlocks;
use super::FeTransient;
use crate::error::{Error, Result};
use crate::integrate::SecondOrderSystem;
use crate::linalg::band::BandMatrix;

impl FeTransient {
    /// Factors the mass and Newton matrices over the uncoupled coordinate groups (`true`, the
    /// default when there are several) or as one band in the public ordering (`false`).
    pub fn set_dof_split(&mut self, on: bool) -> Result<()> {
        let split = if on { self.split.as_ref() } else { None };
        self.s_lu = BlockLu::new(split);
        self.lowrank.clear();
        let mut mb = BandMatrix::zeros(self.n, self.kl, self.ku);
        Dia::write_band(&[(1.0, &self.m)], &mut mb);
        self.m_lu = BlockLu::new(split);
        self.m_lu.factor(&mb)?;
        self.m_lu_speed = self.mass_speed;
        Ok(())
    }

    /// Number of uncoupled coordinate groups the matrices are factored over (1: not split).
    pub fn dof_groups(&self) -> usize {
        if self.s_lu.is_split() {
            self.split.as_ref().map_or(1, |s| s.len())
        } else {
            1
        }
    }

    /// Largest lower and upper half-bandwidths of the factored matrices (of the groups'
    /// bands when split, else of [`Self::bandwidths`]).
    pub fn factor_bandwidths(&self) -> (usize, usize) {
        match (&self.split, self.s_lu.is_split()) {
            (Some(s), true) => s.bandwidths(),
            _ => (self.kl, self.ku),
        }
    }

    /// With lagged forces: refactors the (linear) Newton matrix with the last coefficients
    /// when the speed, angular acceleration or bearing mass of the last residual differ from
    /// those of the factorisation, so that one solve solves the step's linear equations.
    fn refactor_linear(&mut self) -> Result<()> {
        let [ca, cv, cq, w, wd, ms] = self.s_at;
        if (w, wd) == self.comb_at && ms == self.mass_speed {
            return Ok(());
        }
        Dia::write_band(
            &[(ca, &self.m), (cv, &self.d_eff), (cq, &self.k_eff)],
            &mut self.s,
        );
        self.lowrank.clear();
        self.s_lu.factor(&self.s)?;
        self.s_at = [ca, cv, cq, self.comb_at.0, self.comb_at.1, self.mass_speed];
        Ok(())
    }
}

impl SecondOrderSystem for FeTransient {
    fn dim(&self) -> usize {
        self.n
    }

    fn acceleration(&mut self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) -> Result<()> {
        self.eval(t, q, v, None, a);
        for ai in a.iter_mut() {
            *ai = -*ai;
        }
        if self.mass_varies && self.m_lu_speed != self.mass_speed {
            Dia::write_band(&[(1.0, &self.m)], &mut self.m_band);
            self.m_lu.factor(&self.m_band).map_err(|e| {
                Error::Numerical(format!(
                    "transient: the mass matrix with the bearing added mass at {:.6e} rad/s is singular ({e})",
                    self.mass_speed
                ))
            })?;
            self.m_lu_speed = self.mass_speed;
        }
        self.m_lu.solve_in_place(a);
        Ok(())
    }

    fn residual(&mut self, t: f64, q: &[f64], v: &[f64], a: &[f64], r: &mut [f64]) -> Result<()> {
        self.eval(t, q, v, Some(a), r);
        Ok(())
    }

    /// Factorises the Newton matrix; with lagged nonlinear forces (see
    /// [`SecondOrderSystem::lag_nonlinear`]) without the nonlinear elements' Jacobians.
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
        let (w, wd) = self.speeds(t);
        self.prepare(w, wd);
        let lagged = self.lag.is_some();
        if !lagged {
            self.eval_nonlinear(t, q, v, None);
        }
        Dia::write_band(
            &[(ca, &self.m), (cv, &self.d_eff), (cq, &self.k_eff)],
            &mut self.s,
        );
        let sm = &mut self.s;
        for e in 0..if lagged { 0 } else { self.nl.len() } {
            let d = &self.nl_map[self.nl_off[e]..self.nl_off[e + 1]];
            let nd = d.len();
            let ja = self.nl_joff[e];
            for (r, &i) in d.iter().enumerate() {
                for (c, &j) in d.iter().enumerate() {
                    let p = ja + r * nd + c;
                    let val = cq * self.nl_dq[p] + cv * self.nl_dv[p];
                    if val != 0.0 {
                        sm.add(i, j, -val);
                    }
                }
            }
        }
        self.lowrank.clear();
        self.s_lu.factor(&self.s)?;
        self.s_at = [ca, cv, cq, self.comb_at.0, self.comb_at.1, self.mass_speed];
        if self.tangent_update && !lagged {
            let nl = NlBlocks {
                map: &self.nl_map,
                off: &self.nl_off,
                joff: &self.nl_joff,
                dq: &self.nl_dq,
                dv: &self.nl_dv,
            };
            self.lowrank.prepare(&mut self.s_lu, &nl, cq, cv);
        }
        Ok(())
    }

    /// Solves S x = b with the last factorisation, updated (when [`FeTransient::set_tangent_update`]
    /// is on, the default, and the forces are not lagged) to the nonlinear elements' Jacobians
    /// at their latest evaluation (the last residual), so that Newton's method on this system
    /// is exact in the nonlinear elements without refactoring.
    fn solve_newton(&mut self, b: &mut [f64]) -> Result<()> {
        if self.s_lu.n() != self.n {
            return Err(Error::Numerical(
                "transient: solve_newton called before factor_newton".into(),
            ));
        }
        if self.lag.is_some() {
            self.refactor_linear()?;
        }
        self.s_lu.solve_in_place(b);
        if self.tangent_update && self.lag.is_none() {
            let nl = NlBlocks {
                map: &self.nl_map,
                off: &self.nl_off,
                joff: &self.nl_joff,
                dq: &self.nl_dq,
                dv: &self.nl_dv,
            };
            self.lowrank.correct(&nl, b);
        }
        Ok(())
    }

    fn dof_name(&self, i: usize) -> String {
        self.names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("dof {i}"))
    }

    /// Evaluates the nonlinear elements at (t, q, v) and holds their forces fixed (lagged
    /// forces) until called with `None`.
    fn lag_nonlinear(&mut self, at: Option<(f64, &[f64], &[f64])>) -> Result<bool> {
        match at {
            None => self.lag = None,
            Some((t, q, v)) => {
                let mut f = self.lag.take().unwrap_or_default();
                f.clear();
                f.resize(self.n, 0.0);
                self.eval_nonlinear(t, q, v, Some(&mut f));
                self.lag = Some(f);
            }
        }
        Ok(true)
    }
}
