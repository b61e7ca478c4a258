//! How a run starts ([`Start`]: rest or the static sag, a saved state, a harmonic-balance
//! orbit) and the linear static sags at t = 0 of bladed runs under gravity.

use faer::linalg::solvers::Solve;
use faer::Mat;

use serde::Serialize;

use super::{HbStart, RunState, TransientOptions};
use crate::analysis::hb::HbOptions;
use crate::assembly::bladed::BladedSystem;
use crate::assembly::{Dof, RotorSystem};
use crate::integrate::HarmonicForce;

/// How a run starts.
#[derive(Debug, Clone, Default)]
pub enum Start {
    /// From rest, or under gravity from the static sag (finite-element rotors).
    #[default]
    Rest,
    /// From a given state (e.g. the `final_state.json` of an earlier run): its coordinates
    /// must be this system's; the rotor angle and the phase of harmonic forces continue
    /// from the state's angle and time.
    State {
        /// The state.
        state: RunState,
        /// Where it came from (a file name), for errors and the report.
        origin: String,
    },
    /// From the harmonic-balance periodic orbit at the run's constant speed, at t = 0 of the
    /// orbit (finite-element rotors without blade rows).
    Hb(HbOptions),
}

/// What a run started from, as reported.
#[derive(Debug, Clone, Serialize)]
pub struct StartInfo {
    /// `rest`, `static_sag`, `state_file` or `harmonic_balance`.
    pub kind: String,
    /// The state file (kind `state_file`).
    pub file: Option<String>,
    /// Time of the start on the clock of the runs it continues, s (0 unless continued).
    pub time_s: f64,
    /// Rotor angle at the start, rad.
    pub angle_rad: f64,
    /// The harmonic-balance solution started from (kind `harmonic_balance`).
    pub hb: Option<HbStart>,
}

impl StartInfo {
    pub(crate) fn of(kind: &str) -> StartInfo {
        StartInfo {
            kind: kind.into(),
            file: None,
            time_s: 0.0,
            angle_rad: 0.0,
            hb: None,
        }
    }
}

/// Time and rotor angle a run starts at: a state's, else 0.
pub(crate) fn start_clock(opts: &TransientOptions) -> (f64, f64) {
    match &opts.start {
        Start::State { state, .. } => (state.time_s, state.angle_rad),
        _ => (0.0, 0.0),
    }
}

/// The harmonic forces of a run, their phases advanced to the start time (a continued run's
/// forces keep their phase on the clock of the runs before it).
pub(crate) fn run_harmonics(opts: &TransientOptions) -> Vec<HarmonicForce> {
    let (t0, _) = start_clock(opts);
    opts.harmonics
        .iter()
        .map(|h| HarmonicForce {
            phase_deg: h.phase_deg + (h.frequency_rad_s * t0).to_degrees(),
            ..*h
        })
        .collect()
}

/// Gravity load −g M(0) e_y of `bsys` (built on `sys`, gravity `bsys.gravity`) at rotor angle
/// `angle`: e_y is the rigid translation along y (1 on every rotor y DOF, 0 on the blades'
/// relative deflections); the rotor–rotor block uses the shaft mass M0 without the bearings'
/// added (fluid) mass, as the static analysis does.
pub fn gravity_load(bsys: &BladedSystem, sys: &RotorSystem, angle: f64) -> Vec<f64> {
    let (n, nr, g) = (bsys.n(), bsys.n_rotor(), bsys.gravity);
    let pm = bsys.periodic_matrices(angle, 0.0, 0.0);
    let dofs = &sys.dofs;
    let ys: Vec<usize> = (0..dofs.n_nodes())
        .filter_map(|node| dofs.get(node, Dof::Y))
        .collect();
    (0..n)
        .map(|i| {
            let row: f64 = ys
                .iter()
                .map(|&j| {
                    let fluid = if i < nr {
                        bsys.m[(i, j)] - sys.m0[(i, j)]
                    } else {
                        0.0
                    };
                    pm.m[(i, j)] - fluid
                })
                .sum();
            -g * row
        })
        .collect()
}

/// Static sag K(0) q = −g M(0) e_y at speed `speed` and acceleration `accel` with the rotor's
/// torsion and axial coordinates held at 0 (rigid-body motions when nothing restrains them);
/// `None` when the rest is not supported (e.g. a rotor on SFDs without centring springs).
pub fn gravity_sag(
    bsys: &BladedSystem,
    sys: &RotorSystem,
    speed: f64,
    accel: f64,
) -> Option<Vec<f64>> {
    let n = bsys.n();
    let held =
        |i: usize| bsys.torsion.contains(&i) || matches!(sys.dofs.describe(i), Some((_, Dof::Z)));
    let free: Vec<usize> = (0..n)
        .filter(|&i| i >= bsys.n_rotor() || !held(i))
        .collect();
    let k = bsys.periodic_matrices(0.0, speed, accel).k;
    let f = gravity_load(bsys, sys, 0.0);
    solve_free(&k, &f, &free, n)
}

/// Static sag of the lumped blade–rotor–bearing model under its own gravity at rotor angle
/// `angle`, speed `speed` and acceleration `accel`: K q = f_g with f_g the model's constant
/// forces and the weights of rotor and blades (the forcing at rest, so no unbalance or
/// run-up load), the disk twist held at 0; `None` when the model has no gravity or the rest
/// is not supported linearly. The squeeze-film forces vanish at rest (they follow the
/// journal's velocity), so on a centred damper this is the static equilibrium.
pub fn lumped_sag(bsys: &BladedSystem, angle: f64, speed: f64, accel: f64) -> Option<Vec<f64>> {
    if bsys.gravity == 0.0 {
        return None;
    }
    let n = bsys.n();
    let free: Vec<usize> = (0..n).filter(|i| !bsys.torsion.contains(i)).collect();
    let k = bsys.periodic_matrices(angle, speed, accel).k;
    let f = bsys.forcing(angle, 0.0, 0.0);
    solve_free(&k, &f, &free, n)
}

/// Solves K_ff q_f = f_f on the coordinates `free` (the others 0); `None` when K_ff is
/// singular.
fn solve_free(k: &Mat<f64>, f: &[f64], free: &[usize], n: usize) -> Option<Vec<f64>> {
    let kf = Mat::from_fn(free.len(), free.len(), |a, b| k[(free[a], free[b])]);
    let ff = Mat::from_fn(free.len(), 1, |a, _| f[free[a]]);
    let qf = kf.partial_piv_lu().solve(&ff);
    // A singular K_ff shows as a non-finite solution or a residual of the order of the load
    // (a backward-stable solve leaves ≈ 1e-16·cond(K)·|f|: 1e-6 passes cond up to ~1e10).
    let res = &kf * &qf - &ff;
    let scale = ff.norm_max().max(f64::MIN_POSITIVE);
    if !(qf.norm_max().is_finite() && res.norm_max() <= 1e-6 * scale) {
        return None;
    }
    let mut q = vec![0.0; n];
    for (a, &i) in free.iter().enumerate() {
        q[i] = qf[(a, 0)];
    }
    Some(q)
}
