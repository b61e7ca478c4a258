//! The Krylov solver against the dense first-order eigensolver.

use super::*;
use crate::assembly::RotorSystem;
use crate::linalg::eig::dense_quadratic_eigen;
use crate::linalg::reduced::residual;
use crate::model::{examples, Bearing, BearingKind, Coefficient, Model};

fn problem(sys: &RotorSystem, speed: f64) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    let mats = sys.matrices_at(speed);
    let d = Mat::from_fn(sys.n(), sys.n(), |i, j| {
        mats.c[(i, j)] + speed * mats.g[(i, j)]
    });
    (mats.m, d, mats.k)
}

/// Oscillating eigenvalues of the dense solver, by |λ| (λ scaled by s for accuracy).
fn dense_oscillating(m: &Mat<f64>, d: &Mat<f64>, k: &Mat<f64>) -> (Vec<c64>, usize) {
    let sys = BandSystem::from_dense(m, d, k).unwrap();
    let s = sys.frequency_scale();
    let ms = Mat::from_fn(m.nrows(), m.ncols(), |i, j| s * s * m[(i, j)]);
    let ds = Mat::from_fn(m.nrows(), m.ncols(), |i, j| s * d[(i, j)]);
    let e = dense_quadratic_eigen(&ms, &ds, k).unwrap();
    let vals: Vec<c64> = e.values.into_iter().map(|l| l * s).collect();
    let rigid = vals
        .iter()
        .filter(|l| l.norm() < RIGID_FRACTION * s)
        .count();
    let mut v: Vec<c64> = vals
        .into_iter()
        .filter(|l| l.norm() >= RIGID_FRACTION * s && l.im > OSCILLATING_FRACTION * s)
        .collect();
    v.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    (v, rigid)
}

/// Checks the Krylov solver against the dense one; returns the worst relative difference.
fn compare(model: &Model, speeds: &[f64], n_wanted: usize) -> f64 {
    let sys = RotorSystem::assemble(model).unwrap();
    let mut worst = 0.0f64;
    for &speed in speeds {
        let (m, d, k) = problem(&sys, speed);
        let band = BandSystem::from_dense(&m, &d, &k).unwrap();
        let out = lowest_quadratic_krylov(&band, &KrylovOptions::lowest(n_wanted)).unwrap();
        let (dense, rigid) = dense_oscillating(&m, &d, &k);
        assert_eq!(out.n_rigid, rigid, "rigid count at {speed}");
        let osc = &out.eigen.values[out.n_rigid..];
        assert!(
            osc.len() >= n_wanted.min(dense.len()),
            "{} found",
            osc.len()
        );
        for (i, (a, b)) in osc.iter().zip(&dense).enumerate() {
            let rel = (a - b).norm() / b.norm();
            worst = worst.max(rel);
            // Both solvers are backward stable on a problem whose lowest modes are
            // well conditioned: 1e-9 leaves room for the dense solver's eps·ω_max error.
            assert!(
                rel < 1e-9,
                "speed {speed}, mode {i}: {a} vs dense {b} ({rel:e})"
            );
        }
        for j in out.n_rigid..out.eigen.values.len() {
            let x: Vec<c64> = (0..sys.n()).map(|i| out.eigen.vectors[(i, j)]).collect();
            let r = residual(&m, &d, &k, out.eigen.values[j], &x);
            assert!(r < 1e-11, "residual {r:e}");
        }
        eprintln!(
            "n = {}, speed {speed}: {} applications, {} restarts, worst {worst:.1e}",
            sys.n(),
            out.applications,
            out.restarts
        );
    }
    worst
}

fn cross_coupled(mut model: Model) -> Model {
    use Coefficient::Constant as C;
    let nodes: Vec<usize> = model.bearings.iter().map(|b| b.node).collect();
    model.bearings = nodes
        .iter()
        .enumerate()
        .map(|(i, &node)| Bearing {
            node,
            link: None,
            kind: BearingKind::Bearing,
            speeds: vec![],
            k: [C(1.0e6 + 2e5 * i as f64), C(3.0e5), C(-4.0e5), C(1.4e6)],
            c: [C(800.0), C(50.0), C(70.0), C(1200.0)],
            m: [C(0.0), C(0.0), C(0.0), C(0.0)],
            axial: [C(0.0), C(0.0)],
            tag: format!("bearing {i}"),
        })
        .collect();
    model
}

#[test]
fn friswell_matches_dense_including_double_modes_at_rest() {
    // At 0 rad/s the isotropic rotor has every frequency twice (x and y planes).
    for elements in [6, 60] {
        compare(&examples::friswell_5_9_1(elements), &[0.0, 800.0], 12);
    }
}

#[test]
fn damped_cross_coupled_bearings_match_dense() {
    for elements in [6, 60] {
        compare(
            &cross_coupled(examples::friswell_5_9_1(elements)),
            &[0.0, 800.0],
            12,
        );
    }
}

#[test]
fn free_free_rotor_reports_rigid_pairs() {
    let mut model = examples::friswell_5_9_1(12);
    model.bearings.clear();
    compare(&model, &[0.0, 500.0], 8);
}

#[test]
fn a_widely_spread_spectrum_gives_the_modes_or_an_error() {
    // A nearly massless shaft node: |λ| spans 1e2..2e8 beside a rigid pivot, so θ = 1/λ spans
    // more than the working precision and the highest pairs cannot be resolved.
    let model = examples::jeffcott(10.0, 1e6, 50.0);
    let sys = RotorSystem::assemble(&model).unwrap();
    let (m, d, k) = problem(&sys, 100.0);
    let band = BandSystem::from_dense(&m, &d, &k).unwrap();
    let (dense, rigid) = dense_oscillating(&m, &d, &k);
    let out = lowest_quadratic_krylov(&band, &KrylovOptions::lowest(3)).unwrap();
    assert_eq!(out.n_rigid, rigid);
    for (a, b) in out.eigen.values[out.n_rigid..].iter().zip(&dense) {
        // The disk's x and y translations give a double eigenvalue, which the dense solver
        // splits by 5e-9 relative on this spread (ε·s_max/|λ| ≈ 1e-10 per entry, amplified by
        // the defect-free double root): that split bounds the comparison.
        assert!((a - b).norm() < 2e-8 * b.norm(), "{a} vs {b}");
    }
    // The two copies of the double eigenvalue are distinct vectors with small residuals.
    let col = |j: usize| -> Vec<c64> { (0..sys.n()).map(|i| out.eigen.vectors[(i, j)]).collect() };
    let (p, q) = (col(out.n_rigid + 1), col(out.n_rigid + 2));
    let overlap: c64 = p.iter().zip(&q).map(|(a, b)| a.conj() * b).sum();
    assert!(overlap.norm() < 0.9, "copies parallel: {overlap}");
    for j in out.n_rigid..out.eigen.values.len() {
        assert!(residual(&m, &d, &k, out.eigen.values[j], &col(j)) < 1e-11);
    }
    // Asking for all of them is refused (→ dense fallback), never answered wrongly.
    match lowest_quadratic_krylov(&band, &KrylovOptions::lowest(50)) {
        Err(_) => {}
        Ok(out) => {
            let osc = &out.eigen.values[out.n_rigid..];
            assert_eq!(osc.len(), dense.len());
            for (a, b) in osc.iter().zip(&dense) {
                assert!((a - b).norm() < 1e-6 * b.norm(), "{a} vs {b}");
            }
        }
    }
}

#[test]
fn free_torsion_and_axial_blocks_match_dense() {
    // Rigid spin and rigid axial motion (no drive, no axial bearing) beside stiff flexible
    // modes: the Ritz values are ill-conditioned in the state's Euclidean inner product,
    // the polished pairs are not.
    let sys = RotorSystem::assemble(&examples::friswell_5_9_1(60)).unwrap();
    for g in [
        crate::assembly::DofGroup::Torsion,
        crate::assembly::DofGroup::Axial,
    ] {
        let idx = sys.dofs.group_indices(g);
        let sub = |a: &Mat<f64>| crate::linalg::eig::submatrix(a, &idx);
        let (m, d, k) = problem(&sys, 0.0);
        let (m, d, k) = (sub(&m), sub(&d), sub(&k));
        let band = BandSystem::from_dense(&m, &d, &k).unwrap();
        let out = lowest_quadratic_krylov(&band, &KrylovOptions::lowest(12)).unwrap();
        let (dense, rigid) = dense_oscillating(&m, &d, &k);
        assert_eq!(out.n_rigid, rigid);
        let osc = &out.eigen.values[out.n_rigid..];
        assert!(osc.len() >= 12);
        for (a, b) in osc.iter().zip(&dense) {
            // As in `compare`.
            assert!((a - b).norm() < 1e-9 * b.norm(), "{g:?}: {a} vs {b}");
        }
    }
}
