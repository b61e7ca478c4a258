//! Rotor–stator rub at a node: penalty normal contact with Coulomb friction
//! (REFERENCES §5, Chu & Zhang 1998; derivation in docs/theory/nonlinear-elements.md).

use serde::Serialize;

use super::contact::{smooth_sign, Penalty};
use super::nonlinear::{NlInput, NlOutput, NonlinearElement};

/// Default sliding speed of the friction regularisation tanh(v / v_eps), m/s.
pub const DEFAULT_V_EPS: f64 = 1e-3;

/// How the friction direction is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Friction {
    /// Opposes the relative sliding velocity (spin plus whirl), sign regularised by
    /// tanh(v / v_eps).
    Smooth,
    /// Chu & Zhang: fixed by the spin direction alone (sign of the rotor speed).
    ChuZhang,
}

/// Parameters of a rub element (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RubParams {
    /// Radial clearance δ, m.
    pub clearance: f64,
    /// Normal contact law (stiffness k_r, damping c_r).
    pub contact: Penalty,
    /// Coulomb friction coefficient f.
    pub friction: f64,
    /// Stator centre (x_s, y_s), m.
    pub stator: [f64; 2],
    /// Rotor radius at the contact (surface speed Ω R, torque lever), m.
    pub radius: f64,
    /// Friction direction model.
    pub model: Friction,
    /// Regularisation speed v_eps of the smooth model, m/s.
    pub v_eps: f64,
}

/// A rub element on DOFs [x, y] or [x, y, rz] (friction torque on the torsion).
#[derive(Debug, Clone)]
pub struct Rub {
    label: String,
    dofs: Vec<usize>,
    /// The element's parameters.
    pub params: RubParams,
}

impl Rub {
    /// A rub on global DOFs `xy`, and the node's torsion `rz` if the friction torque is to act.
    pub fn new(label: &str, xy: [usize; 2], rz: Option<usize>, params: RubParams) -> Rub {
        let mut dofs = xy.to_vec();
        dofs.extend(rz);
        Rub {
            label: label.to_string(),
            dofs,
            params,
        }
    }
}

impl NonlinearElement for Rub {
    fn label(&self) -> &str {
        &self.label
    }

    fn length_scale(&self) -> Option<f64> {
        (self.params.clearance > 0.0).then_some(self.params.clearance)
    }

    fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    fn evaluate(&self, input: &NlInput, out: &mut NlOutput) {
        let p = &self.params;
        let n = self.dofs.len();
        out.f.fill(0.0);
        out.dfdq.fill(0.0);
        out.dfdv.fill(0.0);
        let pos = [input.q[0] - p.stator[0], input.q[1] - p.stator[1]];
        let r = pos[0].hypot(pos[1]);
        let pen = r - p.clearance;
        if !(pen > 0.0) || !(r > 0.0) {
            return;
        }
        let vel = [input.v[0], input.v[1]];
        let nv = [pos[0] / r, pos[1] / r];
        let tv = [-nv[1], nv[0]];
        let vn = vel[0] * nv[0] + vel[1] * nv[1];
        let vt = vel[0] * tv[0] + vel[1] * tv[1];
        let (fnrm, np, nd) = p.contact.normal(pen, vn);
        if fnrm == 0.0 {
            return;
        }
        let spin = input.speed + if n == 3 { input.v[2] } else { 0.0 };
        // Sliding speed of the rotor surface over the stator along t, and its sign.
        let (s, ds) = match p.model {
            Friction::Smooth => smooth_sign(spin * p.radius + vt, p.v_eps),
            Friction::ChuZhang => smooth_sign(input.speed, 0.0),
        };
        let f = p.friction;
        // Gradients (length n) of F_N and s in q and v.
        let mut gq_n = [0.0; 3];
        let mut gv_n = [0.0; 3];
        let mut gq_s = [0.0; 3];
        let mut gv_s = [0.0; 3];
        for k in 0..2 {
            gq_n[k] = np * nv[k] + nd * vt * tv[k] / r;
            gv_n[k] = nd * nv[k];
            gq_s[k] = -ds * vn * tv[k] / r;
            gv_s[k] = ds * tv[k];
        }
        if n == 3 {
            gv_s[2] = ds * p.radius;
        }
        // F = −F_N (n + f s t);  ∂n/∂P = t tᵀ/r, ∂t/∂P = −n tᵀ/r.
        let dir = [nv[0] + f * s * tv[0], nv[1] + f * s * tv[1]];
        for i in 0..2 {
            out.f[i] = -fnrm * dir[i];
            for k in 0..n {
                let geo = if k < 2 {
                    (tv[i] * tv[k] - f * s * nv[i] * tv[k]) / r
                } else {
                    0.0
                };
                out.dfdq[i * n + k] = -dir[i] * gq_n[k] - fnrm * geo - fnrm * f * tv[i] * gq_s[k];
                out.dfdv[i * n + k] = -dir[i] * gv_n[k] - fnrm * f * tv[i] * gv_s[k];
            }
        }
        if n == 3 {
            // Friction torque −R f F_N s on the torsion.
            let rf = p.radius * f;
            out.f[2] = -rf * fnrm * s;
            for k in 0..3 {
                out.dfdq[6 + k] = -rf * (s * gq_n[k] + fnrm * gq_s[k]);
                out.dfdv[6 + k] = -rf * (s * gv_n[k] + fnrm * gv_s[k]);
            }
        }
    }

    fn force_channels(&self, input: &NlInput) -> Vec<(String, &'static str, f64)> {
        let p = &self.params;
        let n = self.dofs.len();
        let mut f = vec![0.0; n];
        let (mut dq, mut dv) = (vec![0.0; n * n], vec![0.0; n * n]);
        self.evaluate(
            input,
            &mut NlOutput {
                f: &mut f,
                dfdq: &mut dq,
                dfdv: &mut dv,
            },
        );
        let pos = [input.q[0] - p.stator[0], input.q[1] - p.stator[1]];
        let r = pos[0].hypot(pos[1]);
        // Normal (outward, compressive positive) and tangential parts of −F (on the stator).
        let (normal, friction) = if r > 0.0 {
            let (nx, ny) = (pos[0] / r, pos[1] / r);
            (-(f[0] * nx + f[1] * ny), -(-f[0] * ny + f[1] * nx))
        } else {
            (0.0, 0.0)
        };
        vec![
            ("normal".into(), "N", normal),
            ("friction".into(), "N", friction),
            ("Fx".into(), "N", -f[0]),
            ("Fy".into(), "N", -f[1]),
        ]
    }

    fn potential(&self, input: &NlInput) -> f64 {
        let p = &self.params;
        let r = (input.q[0] - p.stator[0]).hypot(input.q[1] - p.stator[1]);
        p.contact.energy(r - p.clearance)
    }
}
