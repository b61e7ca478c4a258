//! The Krylov solver against the dense first-order eigensolver.

use super::*;
use crate::assembly::RotorSystem;
use crate::linalg::band::BandMatrix;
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
    // Any two independent vectors of the (damped, so not Euclidean-orthogonal) eigenspace
    // are right; the real and the complex arithmetic pick different ones (overlap 0.92 and
    // 0.88), so the bound only asks for clearly independent vectors.
    let col = |j: usize| -> Vec<c64> { (0..sys.n()).map(|i| out.eigen.vectors[(i, j)]).collect() };
    let (p, q) = (col(out.n_rigid + 1), col(out.n_rigid + 2));
    let overlap: c64 = p.iter().zip(&q).map(|(a, b)| a.conj() * b).sum();
    assert!(overlap.norm() < 0.95, "copies parallel: {overlap}");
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

/// `count` uncoupled damped gyroscopic 2-DOF rotors (x, y of a disk, stiffness k_j, damping
/// c, gyroscopic coupling ±g): M = I, D = [[c, g], [−g, c]], K = k_j I, banded.
fn gyroscopic_stack(count: usize, c: f64, g: f64) -> (BandSystem, Vec<c64>) {
    let n = 2 * count;
    let (mut m, mut d, mut k) = (
        BandMatrix::zeros(n, 1, 1),
        BandMatrix::zeros(n, 1, 1),
        BandMatrix::zeros(n, 1, 1),
    );
    let mut exact = Vec::new();
    for j in 0..count {
        let kj = 1e4 * (1.0 + j as f64).powi(2);
        let (x, y) = (2 * j, 2 * j + 1);
        for i in [x, y] {
            m.add(i, i, 1.0);
            d.add(i, i, c);
            k.add(i, i, kj);
        }
        d.add(x, y, g);
        d.add(y, x, -g);
        // On r = x ∓ i y the pencil is λ² + λ(c ± i g) + k_j: its roots with Im λ > 0.
        for b in [c64::new(c, g), c64::new(c, -g)] {
            let root = (b * b - 4.0 * kj).sqrt();
            for l in [(-b + root) / 2.0, (-b - root) / 2.0] {
                if l.im > 0.0 {
                    exact.push(l);
                }
            }
        }
    }
    exact.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    (BandSystem::new(m, d, k), exact)
}

#[test]
fn real_arnoldi_finds_the_complex_pairs_of_a_damped_gyroscopic_pencil() {
    // Twenty disks: 80 states, basis 36, so the real path restarts and locks.
    let (sys, exact) = gyroscopic_stack(20, 3.0, 40.0);
    let wanted = 8;
    let mut runs = Vec::new();
    for complex in [false, true] {
        let opts = KrylovOptions {
            complex,
            ..KrylovOptions::lowest(wanted)
        };
        let out = lowest_quadratic_krylov(&sys, &opts).unwrap();
        assert_eq!(out.n_rigid, 0);
        assert!(out.eigen.values.len() >= wanted);
        for (i, (a, b)) in out.eigen.values.iter().zip(&exact).enumerate() {
            assert!(
                (a - b).norm() < 1e-10 * b.norm(),
                "complex {complex}, pair {i}: {a} vs exact {b}"
            );
        }
        for &r in &out.residuals {
            assert!(r < REFINE_TOLERANCE, "residual {r:.1e}");
        }
        runs.push(out.eigen.values);
    }
    assert_eq!(runs[0].len(), runs[1].len(), "real and complex paths agree");
}

#[test]
fn a_complex_shift_finds_the_pairs_nearest_it() {
    let (sys, exact) = gyroscopic_stack(12, 3.0, 40.0);
    let sigma = c64::new(0.0, exact[6].im);
    let opts = KrylovOptions {
        shift: Some(sigma),
        ..KrylovOptions::lowest(3)
    };
    let out = lowest_quadratic_krylov(&sys, &opts).unwrap();
    // The three pairs nearest σ are among those reported, to 1e-10.
    let mut near = exact.clone();
    near.sort_by(|a, b| (a - sigma).norm().total_cmp(&(b - sigma).norm()));
    for b in &near[..3] {
        assert!(
            out.eigen
                .values
                .iter()
                .any(|a| (a - b).norm() < 1e-10 * b.norm()),
            "{b} missing from {:?}",
            out.eigen.values
        );
    }
}
