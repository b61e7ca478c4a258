//! Blade-tip/casing rub on one blade of a bladed rotor: penalty normal force along the
//! blade, Coulomb friction tangential at the tip acting on the blade's tip deflection, the
//! hub and the torsion (REFERENCES §5; derivation in docs/theory/nonlinear-elements.md).

use serde::Serialize;

use super::contact::{smooth_sign, Penalty};
use super::nonlinear::{NlInput, NlOutput, NonlinearElement};
use super::rub::Friction;

/// Casing and contact parameters of a blade-tip rub (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BladeRubParams {
    /// Nominal radial gap between the undeflected tip and the casing, m (negative: preload).
    pub clearance: f64,
    /// Casing contact law (stiffness k_c, damping).
    pub contact: Penalty,
    /// Coulomb friction coefficient f.
    pub friction: f64,
    /// Friction direction model.
    pub model: Friction,
    /// Regularisation speed of the smooth friction sign, m/s.
    pub v_eps: f64,
    /// Casing centre (x_c, y_c) relative to the rotor axis, m.
    pub offset: [f64; 2],
    /// Ovality a: casing radius R_c(θ) = R_c0 − a cos 2(θ − θ_a), m.
    pub ovality: f64,
    /// Angle θ_a of the casing's short axis, rad.
    pub ovality_angle: f64,
}

/// Where the blade sits: its global coordinates and geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeTip {
    /// Hub coordinates (x, y, φ) and the blade's tip deflection w_tip.
    pub dofs: [usize; 4],
    /// Hub angle ϑ_i of the blade, rad.
    pub hub_angle: f64,
    /// Tip radius R_d + l_b, m.
    pub tip_radius: f64,
    /// True when w is in the plane of rotation (friction bends the blade).
    pub in_plane: bool,
}

/// Rub of one blade tip on the casing: DOFs [x, y, φ, w_tip].
#[derive(Debug, Clone)]
pub struct BladeRub {
    label: String,
    tip: BladeTip,
    /// Casing and contact parameters.
    pub params: BladeRubParams,
}

impl BladeRub {
    /// A rub element for the blade described by `tip`.
    pub fn new(label: &str, tip: BladeTip, params: BladeRubParams) -> BladeRub {
        BladeRub {
            label: label.to_string(),
            tip,
            params,
        }
    }

    /// Blade angle θ = η + ϑ_i + φ.
    fn angle(&self, input: &NlInput) -> f64 {
        input.angle + self.tip.hub_angle + input.q[2]
    }

    /// Penetration and its first two θ-derivatives at blade angle θ, given (sin θ, cos θ).
    fn penetration(&self, q: &[f64], (s, c): (f64, f64)) -> (f64, f64, f64) {
        let p = &self.params;
        let (dx, dy) = (q[0] - p.offset[0], q[1] - p.offset[1]);
        // sin, cos of 2(θ − θ_a) by angle addition (no trigonometric call for a round casing).
        let (s2, c2) = if p.ovality != 0.0 {
            let (sa, ca) = (2.0 * p.ovality_angle).sin_cos();
            let (st, ct) = (2.0 * s * c, c * c - s * s);
            (st * ca - ct * sa, ct * ca + st * sa)
        } else {
            (0.0, 0.0)
        };
        (
            -p.clearance + dx * c + dy * s + p.ovality * c2,
            -dx * s + dy * c - 2.0 * p.ovality * s2,
            -dx * c - dy * s - 4.0 * p.ovality * c2,
        )
    }
}

impl NonlinearElement for BladeRub {
    fn label(&self) -> &str {
        &self.label
    }

    fn dofs(&self) -> &[usize] {
        &self.tip.dofs
    }

    fn evaluate(&self, input: &NlInput, out: &mut NlOutput) {
        out.f.fill(0.0);
        out.dfdq.fill(0.0);
        out.dfdv.fill(0.0);
        let p = &self.params;
        let (q, v) = (input.q, input.v);
        let (s, c) = self.angle(input).sin_cos();
        let (pen, pen_t, pen_tt) = self.penetration(q, (s, c));
        if !(pen > 0.0) {
            return;
        }
        let om = input.speed + v[2];
        let pen_dot = v[0] * c + v[1] * s + pen_t * om;
        let (fnrm, np, nd) = p.contact.normal(pen, pen_dot);
        if fnrm == 0.0 {
            return;
        }
        let rt = self.tip.tip_radius;
        let wt = if self.tip.in_plane { 1.0 } else { 0.0 };
        let vt = rt * om + wt * v[3] - v[0] * s + v[1] * c;
        let (sg, dsg) = match p.model {
            Friction::Smooth => smooth_sign(vt, p.v_eps),
            Friction::ChuZhang => smooth_sign(input.speed, 0.0),
        };
        let f = p.friction;
        let ft = -f * fnrm * sg;
        // Gradients of pen, ṗen and v_t in q and v.
        let gpen = [c, s, pen_t, 0.0];
        let gpd_q = [-s * om, c * om, -v[0] * s + v[1] * c + pen_tt * om, 0.0];
        let gvt_q = [0.0, 0.0, -v[0] * c - v[1] * s, 0.0];
        let gvt_v = [-s, c, rt, wt];
        let mut gn_q = [0.0; 4];
        let mut gn_v = [0.0; 4];
        let mut gt_q = [0.0; 4];
        let mut gt_v = [0.0; 4];
        for k in 0..4 {
            gn_q[k] = np * gpen[k] + nd * gpd_q[k];
            gn_v[k] = nd * gpen[k];
            gt_q[k] = -f * (sg * gn_q[k] + fnrm * dsg * gvt_q[k]);
            gt_v[k] = -f * (sg * gn_v[k] + fnrm * dsg * gvt_v[k]);
        }
        out.f[0] = -fnrm * c - ft * s;
        out.f[1] = -fnrm * s + ft * c;
        out.f[2] = -fnrm * pen_t + rt * ft;
        out.f[3] = wt * ft;
        let gpen_t = [-s, c, pen_tt, 0.0];
        for k in 0..4 {
            out.dfdq[k] = -c * gn_q[k] - s * gt_q[k];
            out.dfdq[4 + k] = -s * gn_q[k] + c * gt_q[k];
            out.dfdq[8 + k] = -pen_t * gn_q[k] - fnrm * gpen_t[k] + rt * gt_q[k];
            out.dfdq[12 + k] = wt * gt_q[k];
            out.dfdv[k] = -c * gn_v[k] - s * gt_v[k];
            out.dfdv[4 + k] = -s * gn_v[k] + c * gt_v[k];
            out.dfdv[8 + k] = -pen_t * gn_v[k] + rt * gt_v[k];
            out.dfdv[12 + k] = wt * gt_v[k];
        }
        // θ depends on φ: derivatives of the direction cosines.
        out.dfdq[2] += fnrm * s - ft * c;
        out.dfdq[6] += -fnrm * c - ft * s;
    }

    fn potential(&self, input: &NlInput) -> f64 {
        let (pen, _, _) = self.penetration(input.q, self.angle(input).sin_cos());
        self.params.contact.energy(pen)
    }
}
