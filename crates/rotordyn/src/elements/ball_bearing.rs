//! Nonlinear ball bearing: Hertzian ball contacts with radial clearance and the varying
//! compliance of ball passage (derivation in docs/theory/nonlinear-elements.md).

use std::f64::consts::PI;

use serde::Serialize;

use super::nonlinear::{NlInput, NlOutput, NonlinearElement};

/// Parameters of a ball bearing (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BallBearingParams {
    /// Number of balls N_b.
    pub n_balls: usize,
    /// Hertz contact constant k_h (force = k_h δ^{3/2}), N/m^{3/2}.
    pub k_hertz: f64,
    /// Radial clearance δ_0, m.
    pub clearance: f64,
    /// Inner race radius r_i, m.
    pub r_inner: f64,
    /// Outer race radius r_o, m.
    pub r_outer: f64,
    /// Linear viscous damping on x, y, N·s/m.
    pub damping: f64,
}

impl BallBearingParams {
    /// Cage angle at rotor angle η: η r_i / (r_i + r_o), rad.
    pub fn cage_angle(&self, rotor_angle: f64) -> f64 {
        rotor_angle * self.r_inner / (self.r_inner + self.r_outer)
    }

    /// Varying-compliance frequency N_b ω_c at rotor speed Ω, rad/s.
    pub fn vc_frequency(&self, speed: f64) -> f64 {
        self.n_balls as f64 * self.cage_angle(speed)
    }
}

/// A ball bearing between a node (DOFs [x, y]) and ground.
#[derive(Debug, Clone)]
pub struct BallBearing {
    label: String,
    dofs: [usize; 2],
    /// The bearing's parameters.
    pub params: BallBearingParams,
}

impl BallBearing {
    /// A bearing on global DOFs `xy`.
    pub fn new(label: &str, xy: [usize; 2], params: BallBearingParams) -> BallBearing {
        BallBearing {
            label: label.to_string(),
            dofs: xy,
            params,
        }
    }
}

impl NonlinearElement for BallBearing {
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
        let (x, y) = (input.q[0], input.q[1]);
        let cage = p.cage_angle(input.angle);
        let step = 2.0 * PI / p.n_balls as f64;
        let mut f = [0.0; 2];
        let mut k = [0.0; 4];
        for j in 0..p.n_balls {
            let (s, c) = (cage + step * j as f64).sin_cos();
            let d = x * c + y * s - p.clearance;
            if d > 0.0 {
                let sq = d.sqrt();
                let fb = p.k_hertz * d * sq;
                let kb = 1.5 * p.k_hertz * sq;
                f[0] -= fb * c;
                f[1] -= fb * s;
                k[0] -= kb * c * c;
                k[1] -= kb * c * s;
                k[3] -= kb * s * s;
            }
        }
        k[2] = k[1];
        out.f[0] = f[0] - p.damping * input.v[0];
        out.f[1] = f[1] - p.damping * input.v[1];
        out.dfdq.copy_from_slice(&k);
        out.dfdv
            .copy_from_slice(&[-p.damping, 0.0, 0.0, -p.damping]);
    }

    fn force_channels(&self, input: &NlInput) -> Vec<(String, &'static str, f64)> {
        let p = &self.params;
        let cage = p.cage_angle(input.angle);
        let step = 2.0 * PI / p.n_balls as f64;
        let (mut fx, mut fy, mut fmax) = (0.0, 0.0, 0.0f64);
        for j in 0..p.n_balls {
            let (s, c) = (cage + step * j as f64).sin_cos();
            let d = input.q[0] * c + input.q[1] * s - p.clearance;
            if d > 0.0 {
                let fb = p.k_hertz * d * d.sqrt();
                fx -= fb * c;
                fy -= fb * s;
                fmax = fmax.max(fb);
            }
        }
        // Force on the housing (the reaction of the balls' force on the journal) and the
        // load of the most loaded ball.
        vec![
            ("Fx".into(), "N", -fx),
            ("Fy".into(), "N", -fy),
            ("F".into(), "N", fx.hypot(fy)),
            ("max_ball_load".into(), "N", fmax),
        ]
    }

    fn potential(&self, input: &NlInput) -> f64 {
        let p = &self.params;
        let cage = p.cage_angle(input.angle);
        let step = 2.0 * PI / p.n_balls as f64;
        (0..p.n_balls)
            .map(|j| {
                let (s, c) = (cage + step * j as f64).sin_cos();
                let d = input.q[0] * c + input.q[1] * s - p.clearance;
                if d > 0.0 {
                    0.4 * p.k_hertz * d * d * d.sqrt()
                } else {
                    0.0
                }
            })
            .sum()
    }
}
