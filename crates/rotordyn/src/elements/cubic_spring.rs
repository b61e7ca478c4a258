//! Polynomial (cubic) spring: a stiffness k1 u + k2 u² + k3 u³ between a node and ground
//! or between two nodes, the standard nonlinearity of Duffing-type test problems.
//!
//! Two laws (docs/theory/nonlinear-elements.md):
//! - **axis**: one direction, u = q_a − q_b (q_b = 0 to ground), force on q_a
//!   f = −(k1 u + k2 u² + k3 u³) and the opposite on q_b;
//! - **radial**: isotropic in the x–y plane, u = (x_a − x_b, y_a − y_b), r = |u|,
//!   f = −(k1 + k2 r + k3 r²) u (the force −(k1 r + k2 r² + k3 r³) along u/r).

use serde::Serialize;

use super::nonlinear::{NlInput, NlOutput, NonlinearElement};

/// Coefficients of a polynomial spring (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CubicSpringParams {
    /// Linear stiffness k1, N/m.
    pub k1: f64,
    /// Quadratic stiffness k2, N/m².
    pub k2: f64,
    /// Cubic stiffness k3, N/m³.
    pub k3: f64,
}

/// Which law the spring follows (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CubicLaw {
    /// One direction: DOFs `[q]` (to ground) or `[q_a, q_b]` (between two DOFs).
    Axis,
    /// Isotropic in x–y: DOFs `[x, y]` (to ground) or `[x_a, y_a, x_b, y_b]`.
    Radial,
}

/// A polynomial spring element.
#[derive(Debug, Clone)]
pub struct CubicSpring {
    label: String,
    dofs: Vec<usize>,
    law: CubicLaw,
    /// The coefficients.
    pub params: CubicSpringParams,
}

impl CubicSpring {
    /// A spring on the global DOFs `dofs` (1 or 2 for [`CubicLaw::Axis`], 2 or 4 for
    /// [`CubicLaw::Radial`]; panics otherwise).
    pub fn new(label: &str, law: CubicLaw, dofs: &[usize], params: CubicSpringParams) -> Self {
        let ok = match law {
            CubicLaw::Axis => matches!(dofs.len(), 1 | 2),
            CubicLaw::Radial => matches!(dofs.len(), 2 | 4),
        };
        assert!(ok, "cubic spring {label}: {} DOFs for {law:?}", dofs.len());
        CubicSpring {
            label: label.to_string(),
            dofs: dofs.to_vec(),
            law,
            params,
        }
    }

    /// The law.
    pub fn law(&self) -> CubicLaw {
        self.law
    }
}

impl NonlinearElement for CubicSpring {
    fn label(&self) -> &str {
        &self.label
    }

    fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    fn evaluate(&self, input: &NlInput, out: &mut NlOutput) {
        let CubicSpringParams { k1, k2, k3 } = self.params;
        let n = self.dofs.len();
        out.dfdv.fill(0.0);
        out.dfdq.fill(0.0);
        match self.law {
            CubicLaw::Axis => {
                let u = if n == 2 {
                    input.q[0] - input.q[1]
                } else {
                    input.q[0]
                };
                let f = -(k1 * u + k2 * u * u + k3 * u * u * u);
                let df = -(k1 + 2.0 * k2 * u + 3.0 * k3 * u * u);
                out.f[0] = f;
                out.dfdq[0] = df;
                if n == 2 {
                    out.f[1] = -f;
                    out.dfdq[1] = -df;
                    out.dfdq[2] = -df;
                    out.dfdq[3] = df;
                }
            }
            CubicLaw::Radial => {
                let (ux, uy) = if n == 4 {
                    (input.q[0] - input.q[2], input.q[1] - input.q[3])
                } else {
                    (input.q[0], input.q[1])
                };
                let r = ux.hypot(uy);
                // f = −s(r) u with s = k1 + k2 r + k3 r²; ∂f/∂u = −s I − s'(r) u uᵀ / r,
                // s'(r)/r = k2/r + 2 k3 (the k2 part → 0 as r → 0 since u uᵀ/r → 0).
                let s = k1 + k2 * r + k3 * r * r;
                let (fx, fy) = (-s * ux, -s * uy);
                let g = if r > 0.0 { k2 / r + 2.0 * k3 } else { 0.0 };
                let j = [
                    -s - g * ux * ux,
                    -g * ux * uy,
                    -g * uy * ux,
                    -s - g * uy * uy,
                ];
                out.f[0] = fx;
                out.f[1] = fy;
                if n == 2 {
                    out.dfdq.copy_from_slice(&j);
                } else {
                    out.f[2] = -fx;
                    out.f[3] = -fy;
                    // Rows/columns (a, b): [[J, −J], [−J, J]].
                    for a in 0..2 {
                        for b in 0..2 {
                            let v = j[2 * a + b];
                            out.dfdq[a * 4 + b] = v;
                            out.dfdq[a * 4 + b + 2] = -v;
                            out.dfdq[(a + 2) * 4 + b] = -v;
                            out.dfdq[(a + 2) * 4 + b + 2] = v;
                        }
                    }
                }
            }
        }
    }

    fn potential(&self, input: &NlInput) -> f64 {
        let CubicSpringParams { k1, k2, k3 } = self.params;
        let n = self.dofs.len();
        match self.law {
            CubicLaw::Axis => {
                let u = if n == 2 {
                    input.q[0] - input.q[1]
                } else {
                    input.q[0]
                };
                k1 * u * u / 2.0 + k2 * u * u * u / 3.0 + k3 * u.powi(4) / 4.0
            }
            CubicLaw::Radial => {
                let (ux, uy) = if n == 4 {
                    (input.q[0] - input.q[2], input.q[1] - input.q[3])
                } else {
                    (input.q[0], input.q[1])
                };
                let r = ux.hypot(uy);
                k1 * r * r / 2.0 + k2 * r.powi(3) / 3.0 + k3 * r.powi(4) / 4.0
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::elements::nonlinear::{evaluate_owned, jacobian_error};

    fn input<'a>(q: &'a [f64], v: &'a [f64]) -> NlInput<'a> {
        NlInput {
            t: 0.0,
            angle: 0.0,
            speed: 0.0,
            q,
            v,
        }
    }

    #[test]
    fn jacobians_match_finite_differences() {
        let p = CubicSpringParams {
            k1: 2e5,
            k2: -3e8,
            k3: 4e12,
        };
        let cases: Vec<(CubicLaw, Vec<f64>)> = vec![
            (CubicLaw::Axis, vec![3e-4]),
            (CubicLaw::Axis, vec![3e-4, -1e-4]),
            (CubicLaw::Radial, vec![2e-4, -1.5e-4]),
            (CubicLaw::Radial, vec![2e-4, -1.5e-4, 0.5e-4, 1e-4]),
        ];
        for (law, q) in cases {
            let dofs: Vec<usize> = (0..q.len()).collect();
            let el = CubicSpring::new("s", law, &dofs, p);
            let v = vec![0.0; q.len()];
            let (eq, ev) = jacobian_error(&el, &input(&q, &v), 1e-9, 1e-6, 1.0);
            assert!(eq < 1e-7 && ev == 0.0, "{law:?} {}: {eq} {ev}", q.len());
            // The force is minus the gradient of the potential.
            let f = evaluate_owned(&el, &input(&q, &v)).0;
            for k in 0..q.len() {
                let (mut a, mut b) = (q.clone(), q.clone());
                a[k] += 1e-9;
                b[k] -= 1e-9;
                let g = (el.potential(&input(&a, &v)) - el.potential(&input(&b, &v))) / 2e-9;
                assert!(
                    (f[k] + g).abs() < 1e-6 * f[k].abs().max(1.0),
                    "{law:?}: {k}"
                );
            }
        }
    }

    #[test]
    fn radial_law_is_smooth_at_the_centre_and_matches_the_axis_law_on_an_axis() {
        let p = CubicSpringParams {
            k1: 1.0,
            k2: 0.5,
            k3: 2.0,
        };
        let rad = CubicSpring::new("r", CubicLaw::Radial, &[0, 1], p);
        let (f, dq, _) = evaluate_owned(&rad, &input(&[0.0, 0.0], &[0.0, 0.0]));
        assert_eq!(f, vec![0.0, 0.0]);
        assert_eq!(dq, vec![-1.0, 0.0, 0.0, -1.0]);
        let ax = CubicSpring::new("a", CubicLaw::Axis, &[0], p);
        let u = 0.3;
        let fr = evaluate_owned(&rad, &input(&[u, 0.0], &[0.0, 0.0])).0;
        let fa = evaluate_owned(&ax, &input(&[u], &[0.0])).0;
        assert!((fr[0] - fa[0]).abs() < 1e-15 && fr[1] == 0.0);
    }
}
