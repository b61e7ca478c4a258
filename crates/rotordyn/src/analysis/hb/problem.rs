//! A harmonic-balance problem R(X, λ) = 0 in the harmonics X of the nonlinear coordinates
//! and a scalar parameter λ (the rotor speed, or a model parameter with the system rebuilt
//! at each λ), with Newton's method at fixed λ.

use std::rc::Rc;

use super::aft::Aft;
use super::condense::Condensed;
use super::dense::Lu;
use super::residual::{element_maps, evaluate, ElementMap, Eval};
use super::system::HbSystem;
use super::HbOptions;
use crate::error::{Error, Result};

/// A system borrowed (speed continuation) or built for one parameter value.
pub(crate) enum Holder<'a> {
    Borrowed(&'a dyn HbSystem),
    Owned(Box<dyn HbSystem>),
}

impl Holder<'_> {
    pub fn get(&self) -> &dyn HbSystem {
        match self {
            Holder::Borrowed(s) => *s,
            Holder::Owned(b) => b.as_ref(),
        }
    }
}

/// What λ is.
pub(crate) enum Source<'a> {
    /// λ is the rotor speed, rad/s.
    Speed(&'a dyn HbSystem),
    /// λ is a parameter of the system `build(λ)` at a fixed rotor speed.
    Parameter {
        speed: f64,
        build: &'a dyn Fn(f64) -> Result<Box<dyn HbSystem>>,
    },
}

/// The system at one λ, condensed.
pub(crate) struct Prepared<'a> {
    pub sys: Holder<'a>,
    pub cond: Condensed,
    pub maps: Vec<ElementMap>,
}

/// A converged Newton solve at fixed λ.
pub(crate) struct Solved<'a> {
    pub x: Vec<f64>,
    pub iterations: usize,
    pub eval: Eval,
    pub prep: Rc<Prepared<'a>>,
}

pub(crate) struct Problem<'a> {
    source: Source<'a>,
    pub h: usize,
    pub nu: usize,
    pub tol: f64,
    pub max_it: usize,
    pub coords: Vec<usize>,
    pub aft: Aft,
    pub aft2: Aft,
    /// AFT of the Hill matrix when it has more harmonics than the solution.
    pub aft_hill: Option<Aft>,
    /// Scale of λ for the finite-difference step of ∂R/∂λ.
    pub lambda_scale: f64,
    /// Factor on the external forces (the start-up homotopy; 1 otherwise).
    force_scale: f64,
    cache: Vec<(u64, Rc<Prepared<'a>>)>,
}

impl<'a> Problem<'a> {
    /// The problem with options `opts`; `lambda0` is a parameter value where the system is
    /// built to find its nonlinear coordinates.
    pub fn new(
        source: Source<'a>,
        opts: &HbOptions,
        lambda0: f64,
        lambda_scale: f64,
    ) -> Result<Problem<'a>> {
        opts.check()?;
        let n = opts.samples();
        let mut p = Problem {
            source,
            h: opts.harmonics,
            nu: opts.subharmonic,
            tol: opts.tolerance,
            max_it: opts.max_iterations,
            coords: Vec::new(),
            aft: Aft::new(n, opts.harmonics),
            aft2: Aft::new(2 * n, opts.harmonics),
            aft_hill: (opts.hill_harmonics() > opts.harmonics).then(|| {
                let hs = opts.hill_harmonics();
                Aft::new((4 * hs + 1).max(16).next_power_of_two().max(n), hs)
            }),
            lambda_scale: lambda_scale.abs().max(lambda0.abs() * 1e-3).max(1e-300),
            force_scale: 1.0,
            cache: Vec::new(),
        };
        let sys = p.system(lambda0)?;
        let (coords, _) = element_maps(sys.get().nonlinear(), |d| sys.get().coordinate(d))?;
        if coords.is_empty() {
            return Err(Error::Argument(
                "harmonic balance: the system has no nonlinear elements (a linear response is one solve per harmonic: rotordyn unbalance / frf)".into(),
            ));
        }
        p.coords = coords;
        Ok(p)
    }

    /// Rotor speed at λ.
    pub fn speed_at(&self, lambda: f64) -> f64 {
        match &self.source {
            Source::Speed(_) => lambda,
            Source::Parameter { speed, .. } => *speed,
        }
    }

    /// True when λ is the speed.
    pub fn is_speed(&self) -> bool {
        matches!(self.source, Source::Speed(_))
    }

    fn system(&self, lambda: f64) -> Result<Holder<'a>> {
        Ok(match &self.source {
            Source::Speed(s) => Holder::Borrowed(*s),
            Source::Parameter { build, .. } => Holder::Owned(build(lambda)?),
        })
    }

    /// The system at λ, condensed (cached for the last few λ).
    pub fn prepare(&mut self, lambda: f64) -> Result<Rc<Prepared<'a>>> {
        let key = lambda.to_bits();
        if let Some((_, p)) = self.cache.iter().find(|(k, _)| *k == key) {
            return Ok(p.clone());
        }
        if !lambda.is_finite() {
            return Err(Error::Numerical(format!(
                "harmonic balance: the parameter became {lambda}"
            )));
        }
        let sys = self.system(lambda)?;
        let (coords, maps) = element_maps(sys.get().nonlinear(), |d| sys.get().coordinate(d))?;
        if !self.coords.is_empty() && coords != self.coords {
            return Err(Error::Argument(format!(
                "harmonic balance: the system built at parameter {lambda} has other nonlinear coordinates than at the start"
            )));
        }
        let cond = Condensed::new(sys.get(), &coords, self.speed_at(lambda), self.nu, self.h)?;
        let p = Rc::new(Prepared { sys, cond, maps });
        if self.cache.len() >= 6 {
            self.cache.remove(0);
        }
        self.cache.push((key, p.clone()));
        Ok(p)
    }

    /// Number of unknowns n_c (2H+1).
    pub fn dim(&self) -> usize {
        self.coords.len() * (2 * self.h + 1)
    }

    /// R (and ∂R/∂X) at (x, λ).
    pub fn eval(&mut self, x: &[f64], lambda: f64, jac: bool) -> Result<(Eval, Rc<Prepared<'a>>)> {
        let prep = self.prepare(lambda)?;
        let e = evaluate(
            &prep.cond,
            prep.sys.get().nonlinear(),
            &prep.maps,
            &mut self.aft,
            x,
            jac,
            self.force_scale,
        );
        if e.r.iter().any(|v| !v.is_finite()) {
            return Err(Error::Numerical(format!(
                "harmonic balance: the residual is not finite at parameter {lambda}"
            )));
        }
        Ok((e, prep))
    }

    /// ∂R/∂λ by a forward difference from `r` = R(x, λ). Its O(h) error only slows the
    /// corrector: the solutions, and the folds (where ∂R/∂X is singular), do not depend on it.
    pub fn r_lambda(&mut self, x: &[f64], lambda: f64, r: &[f64]) -> Result<Vec<f64>> {
        let h = 1e-7 * lambda.abs().max(self.lambda_scale);
        let (b, _) = self.eval(x, lambda + h, false)?;
        Ok(b.r.iter().zip(r).map(|(p, m)| (p - m) / h).collect())
    }

    /// Newton from `x0` at λ; if it fails, a homotopy in the external forces from 0 to their
    /// full size (steps of a quarter, halved on failure and grown on success), each step a
    /// Newton solve from the last.
    pub fn newton_homotopy(&mut self, x0: &[f64], lambda: f64) -> Result<Solved<'a>> {
        let first = match self.newton(x0, lambda) {
            Ok(s) => return Ok(s),
            Err(e) => e,
        };
        let (mut s, mut step) = (0.0f64, 0.25f64);
        let mut x = vec![0.0; x0.len()];
        let out = loop {
            let t = (s + step).min(1.0);
            self.force_scale = t;
            match self.newton(&x, lambda) {
                Ok(sol) if t == 1.0 => break Ok(sol),
                Ok(sol) => {
                    s = t;
                    x = sol.x;
                    step *= 1.5;
                }
                Err(_) if step > 1e-3 => step *= 0.5,
                Err(_) => break Err(first),
            }
        };
        self.force_scale = 1.0;
        out
    }

    /// Newton's method at fixed λ from `x0` (with a backtracking line search).
    pub fn newton(&mut self, x0: &[f64], lambda: f64) -> Result<Solved<'a>> {
        let mut x = x0.to_vec();
        let (mut ev, mut prep) = self.eval(&x, lambda, true)?;
        let inf = |v: &[f64]| v.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        for it in 0..=self.max_it {
            let rel = ev.relative();
            if rel <= self.tol {
                return Ok(Solved {
                    x,
                    iterations: it,
                    eval: ev,
                    prep,
                });
            }
            if it == self.max_it {
                break;
            }
            let lu = Lu::new(ev.jac.as_ref().expect("Jacobian requested"))?;
            let mut dx: Vec<f64> = ev.r.iter().map(|v| -v).collect();
            lu.solve(&mut dx);
            let r0 = inf(&ev.r);
            let mut alpha = 1.0;
            loop {
                let xt: Vec<f64> = x.iter().zip(&dx).map(|(a, d)| a + alpha * d).collect();
                let trial = self.eval(&xt, lambda, true);
                match trial {
                    Ok((e, p)) if inf(&e.r) < r0 || alpha < 1.0 / 64.0 => {
                        let step = alpha * inf(&dx);
                        x = xt;
                        ev = e;
                        prep = p;
                        // Stagnation at rounding level counts as converged if close.
                        if step <= 1e-14 * inf(&x) && ev.relative() <= self.tol.sqrt() {
                            return Ok(Solved {
                                x,
                                iterations: it + 1,
                                eval: ev,
                                prep,
                            });
                        }
                        break;
                    }
                    Err(e) if alpha < 1.0 / 64.0 => return Err(e),
                    _ => alpha *= 0.5,
                }
            }
        }
        Err(Error::Numerical(format!(
            "harmonic balance: Newton did not converge in {} iterations at parameter {lambda} (relative residual {:.3e})",
            self.max_it,
            ev.relative()
        )))
    }
}
