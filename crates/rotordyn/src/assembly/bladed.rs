//! A rotor with blade stages: rotor coordinates in the inertial frame, blade coordinates in
//! the rotating (blade) frame, linearised about steady rotation.
//!
//! Coordinates z = [rotor (n_r); stage 0 blade 0; stage 0 blade 1; …; stage 1 blade 0; …],
//! each blade with its clamped DOFs (per node [u, θu], [w, θw] or, staggered, [u, θu, w, θw];
//! see `ClampedBlade::node_dofs`). Blade i of a stage sits at the hub angle
//! ϑ_i, so at rotor angle η(t) it points along θ_i = η + ϑ_i. The equations (derived in
//! docs/theory/brsb-lumped-model.md, linear in all perturbations) are
//! M(t) z̈ + C(t) ż + K(t) z = f(t), time-periodic unless transformed (Coleman).
//! The rotor part (lumped or finite-element) comes in as constant matrices; the blades
//! couple to the hub's lateral (x, y) and torsional (φ) coordinates through u, and, when the
//! hub has them (finite-element disks), to its axial z and tilts (rx, ry) through w and as
//! rigid bodies (docs/theory/blade-stagger.md).

use faer::Mat;

use crate::elements::blade::{BladeDof, BladeMatrices, Direction};

/// One blade clamped at its root: matrices over the DOFs of its free nodes 1…N.
#[derive(Debug, Clone)]
pub struct ClampedBlade {
    /// Consistent mass M_b.
    pub m: Mat<f64>,
    /// Bending and shear stiffness K_b.
    pub k: Mat<f64>,
    /// Centrifugal stiffening per unit Ω².
    pub kg: Mat<f64>,
    /// Spin softening per unit Ω² (enters as −Ω²M_s).
    pub ms: Mat<f64>,
    /// Structural damping matrix of the blade (rotating frame), N·s/m.
    pub c: Mat<f64>,
    /// P(N) = ∫ρA N_u dx of the in-plane deflection over the free DOFs, kg.
    pub p_n: Vec<f64>,
    /// P(rN) = ∫ρA (R_d + x) N_u dx over the free DOFs, kg·m.
    pub p_rn: Vec<f64>,
    /// ∫ρA N_w dx of the out-of-plane deflection over the free DOFs, kg.
    pub p_w: Vec<f64>,
    /// ∫ρA (R_d + x) N_w dx over the free DOFs, kg·m.
    pub p_rw: Vec<f64>,
    /// The DOFs of each node, in order ([u, θu], [w, θw] or [u, θu, w, θw]).
    pub node_dofs: Vec<BladeDof>,
    /// Stagger angle β, rad, of a blade bending in both directions (`None`: one direction).
    pub stagger: Option<f64>,
    /// Blade mass m_b, kg.
    pub mass: f64,
    /// S1 = ∫ρA r dx, kg·m.
    pub s1: f64,
    /// S2 = ∫ρA r² dx, kg·m².
    pub s2: f64,
    /// Radial position of each free node from the root, m.
    pub x: Vec<f64>,
}

impl ClampedBlade {
    /// Clamps `b` at its root, with stiffness-proportional and mass-proportional damping
    /// C = alpha M + beta K (rotating frame).
    pub fn from_matrices(b: &BladeMatrices, alpha: f64, beta: f64) -> ClampedBlade {
        let m = b.clamp_root(&b.m);
        let k = b.clamp_root(&b.k);
        let n = m.nrows();
        let c = Mat::from_fn(n, n, |i, j| alpha * m[(i, j)] + beta * k[(i, j)]);
        let r = b.node_dofs.len();
        ClampedBlade {
            kg: b.clamp_root(&b.kg),
            ms: b.clamp_root(&b.ms),
            c,
            p_n: b.p_n[r..].to_vec(),
            p_rn: b.p_rn[r..].to_vec(),
            p_w: b.p_w[r..].to_vec(),
            p_rw: b.p_rw[r..].to_vec(),
            node_dofs: b.node_dofs.clone(),
            stagger: b.stagger,
            mass: b.mass,
            s1: b.s1,
            s2: b.s2,
            x: b.x[1..].to_vec(),
            m,
            k,
        }
    }

    /// Number of free DOFs.
    pub fn n(&self) -> usize {
        self.m.nrows()
    }

    /// Local index of DOF `d` of free node `node` (0 = first free node), if the blade has it.
    pub fn dof(&self, node: usize, d: BladeDof) -> Option<usize> {
        let nd = self.node_dofs.len();
        self.node_dofs
            .iter()
            .position(|&x| x == d)
            .map(|s| node * nd + s)
            .filter(|&i| i < self.n())
    }

    /// Local index of the tip's translation and whether it is in the plane of rotation: u
    /// for in-plane and staggered blades, w for out-of-plane ones.
    pub fn tip_translation(&self) -> (usize, bool) {
        let last = self.x.len().saturating_sub(1);
        match self.dof(last, BladeDof::U) {
            Some(i) => (i, true),
            None => (self.dof(last, BladeDof::W).unwrap_or(0), false),
        }
    }
}

/// A row of blades on one hub (disk) of the rotor.
#[derive(Debug, Clone)]
pub struct BladeStage {
    /// Name for messages and output, e.g. `stage 1 (node 3)`.
    pub label: String,
    /// Rotor coordinate of the hub's lateral displacement x.
    pub x: usize,
    /// Rotor coordinate of the hub's lateral displacement y.
    pub y: usize,
    /// Rotor coordinate of the hub's torsion φ.
    pub phi: usize,
    /// Rotor coordinate of the hub's axial displacement z (finite-element disk with the
    /// axial DOFs on), coupled to w and to the blades' mass.
    pub z: Option<usize>,
    /// Rotor coordinates (rx, ry) of the hub's tilts (finite-element disk), coupled to w and
    /// to the blades' rigid tilt inertia.
    pub tilt: Option<(usize, usize)>,
    /// Hub angle ϑ_i of each blade, rad.
    pub angles: Vec<f64>,
    /// Each blade (identical, or mistuned), same DOF count.
    pub blades: Vec<ClampedBlade>,
    /// Bending direction of one-direction blades (`InPlane` for staggered blades, which bend
    /// in both; see `ClampedBlade::node_dofs`).
    pub direction: Direction,
}

/// A point mass at radius `me / m` on a hub: the disk eccentricity e of the lumped model.
#[derive(Debug, Clone, Copy)]
pub struct Eccentricity {
    /// Rotor coordinates (x, y, φ) of the hub.
    pub x: usize,
    /// See `x`.
    pub y: usize,
    /// See `x`.
    pub phi: usize,
    /// Mass times eccentricity m·e, kg·m.
    pub me: f64,
    /// m·e², kg·m²: added to the hub's polar inertia here (the rotor's own polar inertia
    /// must be about the mass centre, without m·e²).
    pub me2: f64,
    /// Angle of the mass from the rotor's reference, rad.
    pub phase: f64,
}

/// The coupled rotor–blade system (see the module doc for coordinates and equations).
#[derive(Debug, Clone)]
pub struct BladedSystem {
    /// Rotor mass matrix (inertial frame), n_r × n_r.
    pub m: Mat<f64>,
    /// Rotor damping matrix.
    pub c: Mat<f64>,
    /// Rotor gyroscopic matrix per unit speed (C_total = C + Ω G).
    pub g: Mat<f64>,
    /// Rotor stiffness matrix.
    pub k: Mat<f64>,
    /// Constant force on the rotor coordinates (gravity on rotor masses, static loads), N.
    pub rotor_force: Vec<f64>,
    /// Rotor coordinates that are torsion angles (they see −J Ω̇ on run-up).
    pub torsion: Vec<usize>,
    /// Name of each rotor coordinate, e.g. `x1` or `node 3 x`.
    pub rotor_names: Vec<String>,
    /// The blade stages.
    pub stages: Vec<BladeStage>,
    /// Eccentric masses on hubs (time-periodic inertia coupling with torsion).
    pub eccentricities: Vec<Eccentricity>,
    /// Gravity acceleration along −y, m/s² (0 for none).
    pub gravity: f64,
}

/// Time-periodic matrices M(t), C(t), K(t) of a [`BladedSystem`] at one instant.
#[derive(Debug, Clone)]
pub struct PeriodicMatrices {
    /// Mass.
    pub m: Mat<f64>,
    /// Damping, gyroscopic and Coriolis.
    pub c: Mat<f64>,
    /// Stiffness, including spin softening, centrifugal stiffening and Ω̇ terms.
    pub k: Mat<f64>,
}

impl BladedSystem {
    /// Number of rotor coordinates.
    pub fn n_rotor(&self) -> usize {
        self.m.nrows()
    }

    /// Total number of coordinates.
    pub fn n(&self) -> usize {
        self.n_rotor()
            + self
                .stages
                .iter()
                .map(|s| s.blades.iter().map(|b| b.n()).sum::<usize>())
                .sum::<usize>()
    }

    /// Index of the first coordinate of blade `blade` of stage `stage`.
    pub fn blade_offset(&self, stage: usize, blade: usize) -> usize {
        let mut off = self.n_rotor();
        for (s, st) in self.stages.iter().enumerate() {
            for (b, bl) in st.blades.iter().enumerate() {
                if s == stage && b == blade {
                    return off;
                }
                off += bl.n();
            }
        }
        off
    }

    /// Deflection of blade `blade` of stage `stage` in a state `z` (length n): for each free
    /// node, (distance from the root, in-plane, out-of-plane displacement), blade frame.
    pub fn blade_deflection<T: Copy + Default>(
        &self,
        stage: usize,
        blade: usize,
        z: &[T],
    ) -> Vec<(f64, T, T)> {
        let bl = &self.stages[stage].blades[blade];
        let off = self.blade_offset(stage, blade);
        let get = |k: usize, d: BladeDof| bl.dof(k, d).map(|i| z[off + i]).unwrap_or_default();
        (0..bl.x.len())
            .map(|k| (bl.x[k], get(k, BladeDof::U), get(k, BladeDof::W)))
            .collect()
    }

    /// Name of coordinate `i`.
    pub fn dof_name(&self, i: usize) -> String {
        if i < self.n_rotor() {
            return self.rotor_names[i].clone();
        }
        for (s, st) in self.stages.iter().enumerate() {
            for b in 0..st.blades.len() {
                let off = self.blade_offset(s, b);
                let nb = st.blades[b].n();
                if i >= off && i < off + nb {
                    let local = i - off;
                    let nd = st.blades[b].node_dofs.len();
                    let what = st.blades[b].node_dofs[local % nd].name();
                    return format!("{} blade {} {}{}", st.label, b + 1, what, local / nd + 1);
                }
            }
        }
        format!("coordinate {i}")
    }

    /// M(t), C(t), K(t) at rotor angle `angle` (rad), speed `speed` (rad/s) and angular
    /// acceleration `accel` (rad/s²).
    pub fn periodic_matrices(&self, angle: f64, speed: f64, accel: f64) -> PeriodicMatrices {
        let n = self.n();
        let mut out = PeriodicMatrices {
            m: Mat::zeros(n, n),
            c: Mat::zeros(n, n),
            k: Mat::zeros(n, n),
        };
        self.periodic_matrices_into(angle, speed, accel, &mut out);
        out
    }

    /// [`Self::periodic_matrices`] into preallocated n × n matrices (overwritten), for
    /// time integration without allocation.
    pub fn periodic_matrices_into(
        &self,
        angle: f64,
        speed: f64,
        accel: f64,
        out: &mut PeriodicMatrices,
    ) {
        let nr = self.n_rotor();
        let PeriodicMatrices { m, c, k } = out;
        m.as_mut().fill(0.0);
        c.as_mut().fill(0.0);
        k.as_mut().fill(0.0);
        for i in 0..nr {
            for j in 0..nr {
                m[(i, j)] = self.m[(i, j)];
                c[(i, j)] = self.c[(i, j)] + speed * self.g[(i, j)];
                k[(i, j)] = self.k[(i, j)];
            }
        }
        let (w, w2, al, g) = (speed, speed * speed, accel, self.gravity);
        // A mass (moment s1 = m r) rigidly on the hub at angle th: the S1 terms.
        let rigid = |m: &mut Mat<f64>,
                     c: &mut Mat<f64>,
                     k: &mut Mat<f64>,
                     (x, y, p): (usize, usize, usize),
                     s1: f64,
                     s2: f64,
                     th: f64| {
            let (s, co) = th.sin_cos();
            m[(p, p)] += s2;
            m[(x, p)] -= s1 * s;
            m[(p, x)] -= s1 * s;
            m[(y, p)] += s1 * co;
            m[(p, y)] += s1 * co;
            c[(x, p)] -= 2.0 * w * s1 * co;
            c[(y, p)] -= 2.0 * w * s1 * s;
            k[(x, p)] -= s1 * (al * co - w2 * s);
            k[(y, p)] -= s1 * (w2 * co + al * s);
            k[(p, p)] -= g * s1 * s;
        };
        for e in &self.eccentricities {
            rigid(m, c, k, (e.x, e.y, e.phi), e.me, e.me2, angle + e.phase);
        }
        for (si, st) in self.stages.iter().enumerate() {
            for (bi, bl) in st.blades.iter().enumerate() {
                let off = self.blade_offset(si, bi);
                let nb = bl.n();
                let th = angle + st.angles[bi];
                let (s, co) = th.sin_cos();
                let (x, y, p) = (st.x, st.y, st.phi);
                // Blade mass translates with the hub.
                m[(x, x)] += bl.mass;
                m[(y, y)] += bl.mass;
                rigid(m, c, k, (x, y, p), bl.s1, bl.s2, th);
                for a in 0..nb {
                    for b in 0..nb {
                        m[(off + a, off + b)] = bl.m[(a, b)];
                        c[(off + a, off + b)] = bl.c[(a, b)];
                        k[(off + a, off + b)] = bl.k[(a, b)] + w2 * (bl.kg[(a, b)] - bl.ms[(a, b)]);
                    }
                }
                // In-plane deflection u (zero vectors for out-of-plane blades).
                for a in 0..nb {
                    let (pn, prn) = (bl.p_n[a], bl.p_rn[a]);
                    let q = off + a;
                    m[(x, q)] -= s * pn;
                    m[(q, x)] -= s * pn;
                    m[(y, q)] += co * pn;
                    m[(q, y)] += co * pn;
                    m[(p, q)] += prn;
                    m[(q, p)] += prn;
                    c[(x, q)] -= 2.0 * w * co * pn;
                    c[(y, q)] -= 2.0 * w * s * pn;
                    k[(x, q)] -= (al * co - w2 * s) * pn;
                    k[(y, q)] -= (al * s + w2 * co) * pn;
                    k[(q, p)] -= g * s * pn;
                    k[(p, q)] -= g * s * pn;
                }
                // Axial hub motion: the blade mass and the out-of-plane deflection w.
                if let Some(zi) = st.z {
                    m[(zi, zi)] += bl.mass;
                    for a in 0..nb {
                        m[(zi, off + a)] += bl.p_w[a];
                        m[(off + a, zi)] += bl.p_w[a];
                    }
                }
                if let Some((rx, ry)) = st.tilt {
                    tilt_rigid(m, c, k, (rx, ry, st.z), bl, th, (w, al));
                    // Root line tilt τ = rx sin θ − ry cos θ drives w by r τ̈ (no Ω² term
                    // in the blade's equation: it spins about the tilted hub axis).
                    for a in 0..nb {
                        let (prw, q) = (bl.p_rw[a], off + a);
                        m[(rx, q)] += s * prw;
                        m[(q, rx)] += s * prw;
                        m[(ry, q)] -= co * prw;
                        m[(q, ry)] -= co * prw;
                        c[(q, rx)] += 2.0 * w * co * prw;
                        c[(q, ry)] += 2.0 * w * s * prw;
                        k[(rx, q)] += (w2 * s - al * co) * prw;
                        k[(ry, q)] -= (w2 * co + al * s) * prw;
                    }
                }
            }
        }
    }

    /// Right-hand side f(t) at rotor angle `angle`, speed `speed`, acceleration `accel`:
    /// rotor force, gravity and centrifugal loads of blades and eccentric masses, and the
    /// inertia loads of an angular acceleration.
    pub fn forcing(&self, angle: f64, speed: f64, accel: f64) -> Vec<f64> {
        let mut f = vec![0.0; self.n()];
        self.forcing_into(angle, speed, accel, &mut f);
        f
    }

    /// [`Self::forcing`] into a preallocated vector of length n (overwritten).
    pub fn forcing_into(&self, angle: f64, speed: f64, accel: f64, f: &mut [f64]) {
        f.fill(0.0);
        f[..self.n_rotor()].copy_from_slice(&self.rotor_force);
        let (w2, al, g) = (speed * speed, accel, self.gravity);
        for &t in &self.torsion {
            for i in 0..self.n_rotor() {
                f[i] -= self.m[(i, t)] * al;
            }
        }
        let rigid = |f: &mut [f64], (x, y, p): (usize, usize, usize), s1: f64, s2: f64, th: f64| {
            let (s, co) = th.sin_cos();
            f[x] += s1 * (al * s + w2 * co);
            f[y] += s1 * (w2 * s - al * co);
            f[p] -= s2 * al + g * s1 * co;
        };
        for e in &self.eccentricities {
            rigid(f, (e.x, e.y, e.phi), e.me, e.me2, angle + e.phase);
        }
        for (si, st) in self.stages.iter().enumerate() {
            for (bi, bl) in st.blades.iter().enumerate() {
                let off = self.blade_offset(si, bi);
                let th = angle + st.angles[bi];
                f[st.y] -= g * bl.mass;
                rigid(f, (st.x, st.y, st.phi), bl.s1, bl.s2, th);
                let co = th.cos();
                for a in 0..bl.n() {
                    f[off + a] -= al * bl.p_rn[a] + g * co * bl.p_n[a];
                }
            }
        }
    }
}

/// The blade `bl` at blade angle `th` as a rigid body on a tilting hub (tilts rx, ry, axial z
/// if present), at speed and acceleration `(w, al)`: its diametral inertia S2 e eᵀ with
/// e = (sin θ, −cos θ), the gyroscopic couple of its polar inertia S2 (the disk's convention,
/// G(rx, ry) = +S2, Ω̇ term in K(rx, ry)) and the S1 coupling of z with the tilt τ = eᵀ(rx, ry).
fn tilt_rigid(
    m: &mut Mat<f64>,
    c: &mut Mat<f64>,
    k: &mut Mat<f64>,
    (rx, ry, z): (usize, usize, Option<usize>),
    bl: &ClampedBlade,
    th: f64,
    (w, al): (f64, f64),
) {
    let (s, co) = th.sin_cos();
    let (s1, s2) = (bl.s1, bl.s2);
    m[(rx, rx)] += s2 * s * s;
    m[(rx, ry)] -= s2 * s * co;
    m[(ry, rx)] -= s2 * s * co;
    m[(ry, ry)] += s2 * co * co;
    // Ṁ + B − Bᵀ: the periodic part Ω dM/dθ and the gyroscopic couple.
    c[(rx, rx)] += 2.0 * w * s2 * s * co;
    c[(rx, ry)] += w * s2 * (s * s - co * co) + w * s2;
    c[(ry, rx)] += w * s2 * (s * s - co * co) - w * s2;
    c[(ry, ry)] -= 2.0 * w * s2 * s * co;
    k[(rx, ry)] += al * s2;
    if let Some(z) = z {
        m[(z, rx)] += s1 * s;
        m[(rx, z)] += s1 * s;
        m[(z, ry)] -= s1 * co;
        m[(ry, z)] -= s1 * co;
        c[(z, rx)] += 2.0 * w * s1 * co;
        c[(z, ry)] += 2.0 * w * s1 * s;
        k[(z, rx)] += s1 * (al * co - w * w * s);
        k[(z, ry)] += s1 * (al * s + w * w * co);
    }
}
