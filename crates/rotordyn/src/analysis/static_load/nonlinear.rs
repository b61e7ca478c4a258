//! The lateral static problem with nonlinear elements (ball bearings, SFDs, rubs, cubic
//! springs) for [`crate::analysis::static_newton::solve_static`].

use faer::Mat;
use serde::Serialize;

use crate::analysis::static_newton::{length_scale, NewtonSetup, StaticSystem};
use crate::assembly::{Dof, DofGroup, RotorSystem};
use crate::elements::nonlinear::{evaluate_owned, NlInput, NonlinearElement};
use crate::error::{Error, Result};
use crate::linalg::band::{BandLu, BandMatrix};

/// Force a nonlinear element exerts on the rotor at the static equilibrium.
#[derive(Debug, Clone, Serialize)]
pub struct NonlinearForce {
    /// Element label, e.g. `bb1 (node 3)`.
    pub element: String,
    /// The DOFs it acts on, e.g. `node 3 x`.
    pub dofs: Vec<String>,
    /// Generalised force on each of those DOFs, N or N·m.
    pub force: Vec<f64>,
}

/// K q − f_nl(q) − λ F on the lateral DOFs (other DOFs held at zero).
pub(super) struct LateralStatic<'a> {
    lat: Vec<usize>,
    /// Lateral position of each global DOF.
    pos: Vec<Option<usize>>,
    k: Mat<f64>,
    m: Mat<f64>,
    f: Vec<f64>,
    nl: &'a [Box<dyn NonlinearElement>],
    speed: f64,
    sys: &'a RotorSystem,
    lu: Option<(BandLu<f64>, Vec<f64>)>,
    full: Vec<f64>,
}

impl<'a> LateralStatic<'a> {
    /// The problem of `sys` at `speed` with the global load `f` and the elements `nl`.
    pub(super) fn new(
        sys: &'a RotorSystem,
        speed: f64,
        f: &[f64],
        nl: &'a [Box<dyn NonlinearElement>],
    ) -> LateralStatic<'a> {
        let lat = sys.dofs.group_indices(DofGroup::Lateral);
        let mut pos = vec![None; f.len()];
        for (a, &i) in lat.iter().enumerate() {
            pos[i] = Some(a);
        }
        let kk = sys.matrices_at(speed).k;
        let n = lat.len();
        let k = Mat::<f64>::from_fn(n, n, |a, b| kk[(lat[a], lat[b])]);
        let m = Mat::<f64>::from_fn(n, n, |a, b| sys.m0[(lat[a], lat[b])]);
        let fl = lat.iter().map(|&i| f[i]).collect();
        LateralStatic {
            lat,
            pos,
            k,
            m,
            f: fl,
            nl,
            speed,
            sys,
            lu: None,
            full: vec![0.0; f.len()],
        }
    }

    /// Scales and element layout (translations: the smallest clearance; rotations: that over
    /// the rotor span).
    pub(super) fn setup(&self) -> NewtonSetup {
        let l = length_scale(self.nl);
        let z = &self.sys.dofs.node_z;
        let span = z.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - z.iter().cloned().fold(f64::INFINITY, f64::min);
        let span = if span.is_finite() && span > 0.0 {
            span
        } else {
            1.0
        };
        let scale = self
            .lat
            .iter()
            .map(|&i| match self.sys.dofs.describe(i) {
                Some((_, Dof::Rx | Dof::Ry)) => l / span,
                _ => l,
            })
            .collect();
        let elements = self
            .nl
            .iter()
            .map(|e| {
                let d = e.dofs().iter().filter_map(|&g| self.pos[g]).collect();
                (e.label().to_string(), d)
            })
            .collect();
        NewtonSetup {
            scale,
            elements,
            nonlinear: !self.nl.is_empty(),
        }
    }

    /// Number of lateral unknowns.
    pub(super) fn dim_lateral(&self) -> usize {
        self.lat.len()
    }

    /// The global displacement vector of lateral unknowns `q`.
    pub(super) fn global(&self, q: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; self.pos.len()];
        for (a, &i) in self.lat.iter().enumerate() {
            g[i] = q[a];
        }
        g
    }

    /// Each element's force at the lateral displacements `q`.
    pub(super) fn forces(&self, q: &[f64]) -> Vec<NonlinearForce> {
        let g = self.global(q);
        self.nl
            .iter()
            .map(|e| {
                let (f, ..) = self.eval(e.as_ref(), &g);
                NonlinearForce {
                    element: e.label().to_string(),
                    dofs: e.dofs().iter().map(|&i| self.global_name(i)).collect(),
                    force: f.iter().map(|v| v + 0.0).collect(),
                }
            })
            .collect()
    }

    fn eval(&self, e: &dyn NonlinearElement, g: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let qe: Vec<f64> = e.dofs().iter().map(|&i| g[i]).collect();
        let v = vec![0.0; qe.len()];
        evaluate_owned(
            e,
            &NlInput {
                t: 0.0,
                angle: 0.0,
                speed: self.speed,
                q: &qe,
                v: &v,
            },
        )
    }

    fn global_name(&self, i: usize) -> String {
        match self.sys.dofs.describe(i) {
            Some((node, d)) => format!("node {node} {}", d.name()),
            None => format!("dof {i}"),
        }
    }

    fn set_full(&mut self, q: &[f64]) {
        for (a, &i) in self.lat.iter().enumerate() {
            self.full[i] = q[a];
        }
    }
}

impl StaticSystem for LateralStatic<'_> {
    fn dim(&self) -> usize {
        self.lat.len()
    }

    fn residual(&mut self, q: &[f64], lambda: f64, r: &mut [f64]) -> Result<()> {
        let n = self.lat.len();
        for (a, ra) in r.iter_mut().enumerate() {
            *ra = (0..n).map(|b| self.k[(a, b)] * q[b]).sum::<f64>() - lambda * self.f[a];
        }
        self.set_full(q);
        for e in self.nl {
            let (f, ..) = self.eval(e.as_ref(), &self.full);
            for (&g, fi) in e.dofs().iter().zip(&f) {
                if let Some(a) = self.pos[g] {
                    r[a] -= fi;
                }
            }
        }
        Ok(())
    }

    fn factor(&mut self, q: &[f64], mu: f64) -> Result<()> {
        let n = self.lat.len();
        let mut j = Mat::<f64>::from_fn(n, n, |a, b| self.k[(a, b)] + mu * self.m[(a, b)]);
        self.set_full(q);
        for e in self.nl {
            let (_, dq, _) = self.eval(e.as_ref(), &self.full);
            let d = e.dofs();
            for (r, &gi) in d.iter().enumerate() {
                for (c, &gj) in d.iter().enumerate() {
                    if let (Some(a), Some(b)) = (self.pos[gi], self.pos[gj]) {
                        j[(a, b)] -= dq[r * d.len() + c];
                    }
                }
            }
        }
        // Diagonal scaling so that pivots of translations and rotations compare.
        let scale: Vec<f64> = (0..n)
            .map(|a| {
                let d = j[(a, a)].abs();
                if d.is_finite() && d > 0.0 {
                    1.0 / d.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        let js = Mat::<f64>::from_fn(n, n, |a, b| j[(a, b)] * scale[a] * scale[b]);
        let lu = BandMatrix::from_dense(&js)?.lu()?;
        self.lu = Some((lu, scale));
        Ok(())
    }

    fn solve(&mut self, b: &mut [f64]) -> Result<()> {
        let (lu, scale) = self
            .lu
            .as_ref()
            .ok_or_else(|| Error::Numerical("static: solve before factor".into()))?;
        for (x, s) in b.iter_mut().zip(scale) {
            *x *= s;
        }
        lu.solve_in_place(b);
        for (x, s) in b.iter_mut().zip(scale) {
            *x *= s;
        }
        Ok(())
    }

    fn dof_name(&self, i: usize) -> String {
        self.global_name(self.lat[i])
    }
}
