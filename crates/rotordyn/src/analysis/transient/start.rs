//! Initial state of a bladed finite-element run under gravity: the linear static sag at t = 0.

use faer::linalg::solvers::Solve;
use faer::Mat;

use crate::assembly::bladed::BladedSystem;
use crate::assembly::{Dof, RotorSystem};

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
