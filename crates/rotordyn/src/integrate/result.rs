//! Typed results of a time integration: states at the requested output times.
//!
//! Layout: one `Vec<f64>` per quantity, one row per output time, one column per recorded
//! coordinate (`q[k * ncols + j]` is coordinate `dofs[j]` at `times[k]`).

use serde::Serialize;

use super::SecondOrderSystem;
use crate::error::{Error, Result};

/// Counters of an integration run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps (error too large or Newton failure).
    pub rejected: usize,
    /// Evaluations of the system (acceleration or residual calls).
    pub evaluations: usize,
    /// Newton iterations (implicit methods).
    pub newton_iterations: usize,
    /// Factorisations of the Newton matrix (implicit methods).
    pub factorizations: usize,
    /// Newton failures that led to a step reduction (implicit methods).
    pub newton_failures: usize,
    /// Smallest accepted step, s.
    pub h_min_used: f64,
    /// Largest accepted step, s.
    pub h_max_used: f64,
}

impl Stats {
    pub(crate) fn new() -> Stats {
        Stats {
            h_min_used: f64::INFINITY,
            ..Default::default()
        }
    }

    pub(crate) fn accept(&mut self, h: f64) {
        self.steps += 1;
        self.h_min_used = self.h_min_used.min(h);
        self.h_max_used = self.h_max_used.max(h);
    }
}

/// Which coordinates to record and when.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSpec {
    /// Output times, s: non-decreasing, the first ≥ the start time; the run ends at the last.
    pub times: Vec<f64>,
    /// Coordinates to record (indices into the system's state); `None` records all.
    pub dofs: Option<Vec<usize>>,
}

impl OutputSpec {
    /// `n + 1` equally spaced times from `t0` to `t1`, all coordinates.
    pub fn uniform(t0: f64, t1: f64, n: usize) -> OutputSpec {
        let n = n.max(1);
        OutputSpec {
            times: (0..=n)
                .map(|k| t0 + (t1 - t0) * k as f64 / n as f64)
                .collect(),
            dofs: None,
        }
    }

    /// Restricts the recording to the coordinates `dofs`.
    pub fn with_dofs(mut self, dofs: Vec<usize>) -> OutputSpec {
        self.dofs = Some(dofs);
        self
    }

    /// Checks the spec against a system of `dim` coordinates starting at `t0`.
    pub(crate) fn check(&self, t0: f64, dim: usize) -> Result<Vec<usize>> {
        if self.times.is_empty() {
            return Err(Error::Argument(
                "time integration: no output times given".into(),
            ));
        }
        if !self.times.iter().all(|t| t.is_finite()) || self.times[0] < t0 {
            return Err(Error::Argument(format!(
                "time integration: output times must be finite and ≥ the start time {t0} s (first is {})",
                self.times[0]
            )));
        }
        if self.times.windows(2).any(|w| w[1] < w[0]) {
            return Err(Error::Argument(
                "time integration: output times must be non-decreasing".into(),
            ));
        }
        let dofs: Vec<usize> = match &self.dofs {
            Some(d) => d.clone(),
            None => (0..dim).collect(),
        };
        if let Some(&bad) = dofs.iter().find(|&&d| d >= dim) {
            return Err(Error::Argument(format!(
                "time integration: recorded coordinate {bad} does not exist (system has {dim})"
            )));
        }
        Ok(dofs)
    }
}

/// States at the output times of one run.
#[derive(Debug, Clone, Serialize)]
pub struct TransientResult {
    /// Integrator name, e.g. `dopri5` or `hht-alpha`.
    pub method: String,
    /// Recorded coordinates (indices into the system state), one column each.
    pub dofs: Vec<usize>,
    /// Names of the recorded coordinates, e.g. `node 3 x`.
    pub dof_names: Vec<String>,
    /// Output times, s.
    pub times: Vec<f64>,
    /// Rotor angle η at each output time, rad (zero unless the system has a speed profile).
    pub angle_rad: Vec<f64>,
    /// Displacements, row per time (`times.len() × dofs.len()`).
    pub q: Vec<f64>,
    /// Velocities, same layout as `q`.
    pub v: Vec<f64>,
    /// Run statistics.
    pub stats: Stats,
}

impl TransientResult {
    /// An empty result recording `dofs` of `sys` at up to `n_times` times.
    pub(crate) fn new(
        method: &str,
        sys: &(impl SecondOrderSystem + ?Sized),
        dofs: Vec<usize>,
        n_times: usize,
    ) -> TransientResult {
        let nc = dofs.len();
        TransientResult {
            method: method.into(),
            dof_names: dofs.iter().map(|&d| sys.dof_name(d)).collect(),
            dofs,
            times: Vec::with_capacity(n_times),
            angle_rad: Vec::with_capacity(n_times),
            q: Vec::with_capacity(n_times * nc),
            v: Vec::with_capacity(n_times * nc),
            stats: Stats::new(),
        }
    }

    /// Appends one row taken from full state vectors `q`, `v`.
    pub(crate) fn push_full(&mut self, t: f64, q: &[f64], v: &[f64]) {
        self.times.push(t);
        self.angle_rad.push(0.0);
        for &d in &self.dofs {
            self.q.push(q[d]);
            self.v.push(v[d]);
        }
    }

    /// Fills the rotor angle from a function of time (e.g. a speed profile's angle).
    pub fn set_angles(&mut self, angle: impl Fn(f64) -> f64) {
        for (a, &t) in self.angle_rad.iter_mut().zip(&self.times) {
            *a = angle(t);
        }
    }

    /// Number of recorded coordinates (columns).
    pub fn ncols(&self) -> usize {
        self.dofs.len()
    }

    /// Number of output times (rows).
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Displacements of all recorded coordinates at output row `k`.
    pub fn q_row(&self, k: usize) -> &[f64] {
        let nc = self.ncols();
        &self.q[k * nc..(k + 1) * nc]
    }

    /// Velocities of all recorded coordinates at output row `k`.
    pub fn v_row(&self, k: usize) -> &[f64] {
        let nc = self.ncols();
        &self.v[k * nc..(k + 1) * nc]
    }

    /// Column of the system coordinate `dof`, if recorded.
    pub fn column_of(&self, dof: usize) -> Option<usize> {
        self.dofs.iter().position(|&d| d == dof)
    }

    /// Column whose name is `name` (e.g. `node 3 x`), if recorded.
    pub fn column_named(&self, name: &str) -> Option<usize> {
        self.dof_names.iter().position(|n| n == name)
    }

    /// Time history of the displacement in column `j`.
    pub fn q_column(&self, j: usize) -> Vec<f64> {
        let nc = self.ncols();
        (0..self.len()).map(|k| self.q[k * nc + j]).collect()
    }

    /// Time history of the velocity in column `j`.
    pub fn v_column(&self, j: usize) -> Vec<f64> {
        let nc = self.ncols();
        (0..self.len()).map(|k| self.v[k * nc + j]).collect()
    }
}

/// Checks a state after a step: every entry finite and |q| ≤ `q_limit`.
pub(crate) fn check_state(
    sys: &(impl SecondOrderSystem + ?Sized),
    t: f64,
    q: &[f64],
    v: &[f64],
    q_limit: f64,
) -> Result<()> {
    for (i, (&qi, &vi)) in q.iter().zip(v).enumerate() {
        if !qi.is_finite() || qi.abs() > q_limit {
            let reason = if qi.is_finite() {
                format!("|displacement| exceeded the limit {q_limit:e}")
            } else {
                "displacement is not finite".to_string()
            };
            return Err(Error::Diverged {
                time: t,
                dof: sys.dof_name(i),
                value: qi,
                reason,
            });
        }
        if !vi.is_finite() {
            return Err(Error::Diverged {
                time: t,
                dof: format!("{} (velocity)", sys.dof_name(i)),
                value: vi,
                reason: "velocity is not finite".into(),
            });
        }
    }
    Ok(())
}

/// Checks an initial state for `method`: `n` displacements and velocities, a finite start time.
pub(crate) fn check_initial(method: &str, n: usize, t0: f64, q0: &[f64], v0: &[f64]) -> Result<()> {
    if q0.len() != n || v0.len() != n {
        return Err(Error::Argument(format!(
            "{method}: initial state has {} displacements and {} velocities, the system has {n} coordinates",
            q0.len(),
            v0.len()
        )));
    }
    if !t0.is_finite() {
        return Err(Error::Argument(format!(
            "{method}: start time {t0} is not finite"
        )));
    }
    Ok(())
}
