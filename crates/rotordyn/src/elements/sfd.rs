//! Squeeze-film damper: short-bearing (Ocvirk) open-end theory for general journal motion,
//! π-film (cavitated) or 2π-film, with housing contact beyond the clearance
//! (REFERENCES §4, seed paper eq. 23; derivation in docs/theory/nonlinear-elements.md).

mod integrals;

use std::f64::consts::PI;

use serde::Serialize;

pub use integrals::{full_film, over_interval, JIntegrals};

use super::contact::Penalty;
use super::nonlinear::{NlInput, NlOutput, NonlinearElement};

/// Default cap of the film model's eccentricity ratio (the film force is frozen in ε beyond).
pub const DEFAULT_EPS_MAX: f64 = 0.98;

/// Which part of the film carries pressure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Film {
    /// Cavitated film: pressure kept where positive, half the circumference.
    #[serde(rename = "pi")]
    Pi,
    /// Uncavitated full film.
    #[serde(rename = "2pi")]
    TwoPi,
}

/// Parameters of a squeeze-film damper (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SfdParams {
    /// Journal radius R, m.
    pub radius: f64,
    /// Land length L, m.
    pub length: f64,
    /// Radial clearance c, m.
    pub clearance: f64,
    /// Oil dynamic viscosity μ, Pa·s.
    pub viscosity: f64,
    /// π- or 2π-film.
    pub film: Film,
    /// Centring spring stiffness on the node's x, y (0: none), N/m.
    pub spring_stiffness: f64,
    /// Linear damping in parallel with the centring spring, N·s/m.
    pub spring_damping: f64,
    /// Static offset of the journal from the housing centre at q = 0, x, m.
    pub x0: f64,
    /// Static offset, y, m.
    pub y0: f64,
    /// Lever from the node to the damper plane (tilt terms l1·φ), m.
    pub l1: f64,
    /// Cap ε_max < 1 of the eccentricity ratio used by the film model.
    pub eps_max: f64,
    /// Housing contact for e > c.
    pub contact: Penalty,
}

impl SfdParams {
    /// Damper with the given geometry and oil, π-film, no spring, offset or tilt, default
    /// ε_max and housing contact stiffness `k_contact` (no contact damping).
    pub fn new(radius: f64, length: f64, clearance: f64, viscosity: f64, k_contact: f64) -> Self {
        SfdParams {
            radius,
            length,
            clearance,
            viscosity,
            film: Film::Pi,
            spring_stiffness: 0.0,
            spring_damping: 0.0,
            x0: 0.0,
            y0: 0.0,
            l1: 0.0,
            eps_max: DEFAULT_EPS_MAX,
            contact: Penalty {
                stiffness: k_contact,
                damping: 0.0,
                depth: super::contact::DEFAULT_DAMPING_DEPTH,
            },
        }
    }

    /// Force scale μ R L³ / c², N·s.
    pub fn force_scale(&self) -> f64 {
        self.viscosity * self.radius * self.length.powi(3) / (self.clearance * self.clearance)
    }

    /// Damping of the centred damper (ε → 0): π μ R L³ / c³ (2π-film), half that (π-film), N·s/m.
    pub fn centred_damping(&self) -> f64 {
        let full = PI * self.force_scale() / self.clearance;
        match self.film {
            Film::TwoPi => full,
            Film::Pi => 0.5 * full,
        }
    }
}

/// Film force (2), ∂F/∂P (2×2 row-major) and ∂F/∂V (2×2) at journal position P and velocity V
/// relative to the housing centre (no spring, no contact).
pub fn film_force(p: &SfdParams, pos: [f64; 2], vel: [f64; 2]) -> ([f64; 2], [f64; 4], [f64; 4]) {
    let c = p.clearance;
    let kc = p.force_scale() / c;
    let e = pos[0].hypot(pos[1]);
    if !(e > 1e-9 * c) {
        // Centred journal: the limit ε → 0 is isotropic linear damping.
        let d = p.centred_damping();
        return ([-d * vel[0], -d * vel[1]], [0.0; 4], [-d, 0.0, 0.0, -d]);
    }
    let (cp, sp) = (pos[0] / e, pos[1] / e);
    let eps = e / c;
    let capped = eps > p.eps_max;
    let epsf = if capped { p.eps_max } else { eps };
    // Radial and tangential velocity over c: ε̇ and ε ψ̇.
    let u = (vel[0] * cp + vel[1] * sp) / c;
    let w = (-vel[0] * sp + vel[1] * cp) / c;
    let ji = match p.film {
        Film::TwoPi => full_film(epsf),
        Film::Pi => {
            // θ0 = atan2(−u, w): sin θ0 = −u/|(u, w)|, cos θ0 = w/|(u, w)|.
            let t0 = (-u).atan2(w);
            let m = u.hypot(w);
            let (s0, c0) = if m > 0.0 {
                (-u / m, w / m)
            } else {
                t0.sin_cos()
            };
            integrals::over_half(epsf, t0, s0, c0)
        }
    };
    let [q, s, pp] = ji.j; // J20, J11, J02
    let [dq, ds, dpp] = if capped { [0.0; 3] } else { ji.dj };
    // A = R Jm Rᵀ with Jm = [[J02, J11], [J11, J20]] in (e_r, e_t).
    let (c2, s2) = (cp * cp - sp * sp, 2.0 * cp * sp);
    let cmat = [c2, s2, s2, -c2];
    let smat = [-s2, c2, c2, s2];
    let mut a = [0.0; 4];
    let mut a_eps = [0.0; 4];
    let mut a_psi = [0.0; 4];
    let id = [1.0, 0.0, 0.0, 1.0];
    for k in 0..4 {
        a[k] = 0.5 * (pp + q) * id[k] + 0.5 * (pp - q) * cmat[k] + s * smat[k];
        a_eps[k] = 0.5 * (dpp + dq) * id[k] + 0.5 * (dpp - dq) * cmat[k] + ds * smat[k];
        a_psi[k] = (pp - q) * smat[k] - 2.0 * s * cmat[k];
    }
    let mv = |m: &[f64; 4]| [m[0] * vel[0] + m[1] * vel[1], m[2] * vel[0] + m[3] * vel[1]];
    let f0 = mv(&a);
    let fe = mv(&a_eps);
    let fp = mv(&a_psi);
    let (er, et) = ([cp, sp], [-sp, cp]);
    let mut dfdp = [0.0; 4];
    for i in 0..2 {
        for k in 0..2 {
            dfdp[2 * i + k] = -kc * (fe[i] * er[k] / c + fp[i] * et[k] / e);
        }
    }
    (
        [-kc * f0[0], -kc * f0[1]],
        dfdp,
        [-kc * a[0], -kc * a[1], -kc * a[2], -kc * a[3]],
    )
}

/// Housing contact force for e > c: −F_N e_r, with its Jacobians (as [`film_force`]).
pub fn contact_force(
    p: &SfdParams,
    pos: [f64; 2],
    vel: [f64; 2],
) -> ([f64; 2], [f64; 4], [f64; 4]) {
    let e = pos[0].hypot(pos[1]);
    let pen = e - p.clearance;
    if !(pen > 0.0) {
        return ([0.0; 2], [0.0; 4], [0.0; 4]);
    }
    let (n, t) = ([pos[0] / e, pos[1] / e], [-pos[1] / e, pos[0] / e]);
    let vn = vel[0] * n[0] + vel[1] * n[1];
    let vt = vel[0] * t[0] + vel[1] * t[1];
    let (fnrm, np, nd) = p.contact.normal(pen, vn);
    let mut dq = [0.0; 4];
    let mut dv = [0.0; 4];
    for i in 0..2 {
        for k in 0..2 {
            // ∂F_N/∂P = N_p n + N_d (V·t) t / e; ∂n/∂P = t tᵀ / e.
            let dfn = np * n[k] + nd * vt * t[k] / e;
            dq[2 * i + k] = -n[i] * dfn - fnrm * t[i] * t[k] / e;
            dv[2 * i + k] = -n[i] * nd * n[k];
        }
    }
    ([-fnrm * n[0], -fnrm * n[1]], dq, dv)
}

/// A squeeze-film damper at a node: DOFs [x, y] or [x, y, rx, ry] (tilt terms).
#[derive(Debug, Clone)]
pub struct Sfd {
    label: String,
    dofs: Vec<usize>,
    /// The damper's parameters.
    pub params: SfdParams,
}

impl Sfd {
    /// A damper on global DOFs `xy` = (x, y), with `tilt` = (rx, ry) when the tilt lever l1
    /// is to act.
    pub fn new(label: &str, xy: [usize; 2], tilt: Option<[usize; 2]>, params: SfdParams) -> Sfd {
        let mut dofs = xy.to_vec();
        if let Some(t) = tilt {
            dofs.extend_from_slice(&t);
        }
        Sfd {
            label: label.to_string(),
            dofs,
            params,
        }
    }

    /// Journal position and velocity relative to the housing centre (eq. 23).
    fn journal(&self, q: &[f64], v: &[f64]) -> ([f64; 2], [f64; 2]) {
        let p = &self.params;
        let (mut pos, mut vel) = ([q[0] + p.x0, q[1] + p.y0], [v[0], v[1]]);
        if self.dofs.len() == 4 {
            pos[0] += p.l1 * q[3];
            pos[1] -= p.l1 * q[2];
            vel[0] += p.l1 * v[3];
            vel[1] -= p.l1 * v[2];
        }
        (pos, vel)
    }
}

impl NonlinearElement for Sfd {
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
        let n = self.dofs.len();
        let (pos, vel) = self.journal(input.q, input.v);
        let (mut f, mut dq, mut dv) = film_force(&self.params, pos, vel);
        let (fc, dqc, dvc) = contact_force(&self.params, pos, vel);
        for k in 0..4 {
            dq[k] += dqc[k];
            dv[k] += dvc[k];
        }
        f[0] += fc[0];
        f[1] += fc[1];
        // Map journal forces to DOFs: P = T q with T = [[1, 0, 0, l1], [0, 1, −l1, 0]].
        let l1 = self.params.l1;
        let t: [[f64; 4]; 2] = [[1.0, 0.0, 0.0, l1], [0.0, 1.0, -l1, 0.0]];
        out.f.fill(0.0);
        out.dfdq.fill(0.0);
        out.dfdv.fill(0.0);
        for a in 0..n {
            out.f[a] = t[0][a] * f[0] + t[1][a] * f[1];
            for b in 0..n {
                let mut sq = 0.0;
                let mut sv = 0.0;
                for i in 0..2 {
                    for k in 0..2 {
                        sq += t[i][a] * dq[2 * i + k] * t[k][b];
                        sv += t[i][a] * dv[2 * i + k] * t[k][b];
                    }
                }
                out.dfdq[a * n + b] = sq;
                out.dfdv[a * n + b] = sv;
            }
        }
        let (ks, cs) = (self.params.spring_stiffness, self.params.spring_damping);
        for a in 0..2 {
            out.f[a] -= ks * input.q[a] + cs * input.v[a];
            out.dfdq[a * n + a] -= ks;
            out.dfdv[a * n + a] -= cs;
        }
    }

    fn force_channels(&self, input: &NlInput) -> Vec<(String, &'static str, f64)> {
        let (pos, vel) = self.journal(input.q, input.v);
        let (film, ..) = film_force(&self.params, pos, vel);
        let (fc, ..) = contact_force(&self.params, pos, vel);
        let (ks, cs) = (self.params.spring_stiffness, self.params.spring_damping);
        // Force on the housing: film, housing contact and centring spring, reacted.
        let tx = -(film[0] + fc[0] - ks * input.q[0] - cs * input.v[0]);
        let ty = -(film[1] + fc[1] - ks * input.q[1] - cs * input.v[1]);
        vec![
            ("film_Fx".into(), "N", film[0]),
            ("film_Fy".into(), "N", film[1]),
            ("film_F".into(), "N", film[0].hypot(film[1])),
            ("transmitted_Fx".into(), "N", tx),
            ("transmitted_Fy".into(), "N", ty),
            ("transmitted_F".into(), "N", tx.hypot(ty)),
            (
                "eccentricity_ratio".into(),
                "-",
                pos[0].hypot(pos[1]) / self.params.clearance,
            ),
        ]
    }

    fn potential(&self, input: &NlInput) -> f64 {
        let (pos, _) = self.journal(input.q, input.v);
        let pen = pos[0].hypot(pos[1]) - self.params.clearance;
        let ks = self.params.spring_stiffness;
        self.params.contact.energy(pen)
            + 0.5 * ks * (input.q[0] * input.q[0] + input.q[1] * input.q[1])
    }
}

#[cfg(test)]
mod tests;
