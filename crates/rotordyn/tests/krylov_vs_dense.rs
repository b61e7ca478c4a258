//! The Krylov eigensolver against the dense one over every example model and several speeds:
//! no mode missed, frequencies equal to 1e-8 relative.
//!
//! Tolerance: both solvers are backward stable; the dense one balances the 2n×2n state
//! matrix and errs by about ε·‖A‖/|λ| on the lowest modes (1e-12..1e-10 on these models),
//! the Krylov pairs are polished to a relative residual of 1e-12 on the quadratic problem.
//! 1e-8 leaves room for the near-double pairs (x/y planes split only slightly by
//! gyroscopics or bearing anisotropy), whose members the dense solver perturbs most.

mod models;

use rotordyn::analysis::modal::modal_with;
use rotordyn::analysis::solver::{EigenSolver, Strategy};
use rotordyn::analysis::ModalOptions;
use rotordyn::assembly::RotorSystem;
use rotordyn::model::{examples, Model};

const N_MODES: usize = 12;

fn all_models() -> Vec<(String, Model)> {
    let mut v: Vec<(String, Model)> = vec![
        ("friswell 6".into(), examples::friswell_5_9_1(6)),
        ("friswell 60".into(), examples::friswell_5_9_1(60)),
        ("pinned beam".into(), examples::pinned_beam(1.5, 0.05, 40)),
        ("jeffcott".into(), examples::jeffcott(10.0, 1e6, 50.0)),
        (
            "friswell damped".into(),
            Model::from_toml_str(&models::friswell_damped_text(400.0), "damped.toml").unwrap(),
        ),
    ];
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    for f in [
        "tests/data/ross/compressor.toml",
        "tests/data/ross/features.toml",
        "tests/data/ross/friswell_5_9_1.toml",
        "tests/data/ross/rotor_example.toml",
        "tests/data/ross/rotor_example_with_damping.toml",
        "examples/friswell_5_9_1.toml",
    ] {
        v.push((f.into(), Model::from_file(format!("{root}{f}")).unwrap()));
    }
    v
}

#[test]
fn krylov_finds_every_mode_the_dense_solver_finds() {
    let speeds = [0.0, 150.0, 600.0, 1200.0];
    let opts = ModalOptions {
        n_modes: Some(N_MODES),
        ..Default::default()
    };
    let mut compared = 0;
    for (name, model) in all_models() {
        let sys = RotorSystem::assemble(&model).unwrap();
        let dense =
            EigenSolver::with_strategy(&sys, &speeds, Some(N_MODES), Strategy::Dense).unwrap();
        let krylov =
            EigenSolver::with_strategy(&sys, &speeds, Some(N_MODES), Strategy::Krylov).unwrap();
        for &w in &speeds {
            let a = modal_with(&krylov, &sys, w, &opts).unwrap();
            let b = modal_with(&dense, &sys, w, &opts).unwrap();
            let rigid = |r: &rotordyn::analysis::ModalResult| {
                r.modes.iter().filter(|m| m.rigid_body).count()
            };
            assert_eq!(rigid(&a), rigid(&b), "{name} at {w}: rigid-body modes");
            let fa: Vec<_> = a.flexible().collect();
            let fb: Vec<_> = b.flexible().collect();
            assert_eq!(fa.len(), fb.len(), "{name} at {w}: mode count");
            for (i, (p, q)) in fa.iter().zip(&fb).enumerate() {
                let rel = (p.natural_frequency_rad_s - q.natural_frequency_rad_s).abs()
                    / q.natural_frequency_rad_s;
                let rel_d = (p.damped_frequency_rad_s - q.damped_frequency_rad_s).abs()
                    / q.natural_frequency_rad_s;
                assert!(
                    rel < 1e-8 && rel_d < 1e-8,
                    "{name} at {w} rad/s, mode {i}: {} vs dense {} ({rel:.1e})",
                    p.natural_frequency_rad_s,
                    q.natural_frequency_rad_s
                );
                compared += 1;
            }
        }
        eprintln!(
            "{name}: n = {}, fallbacks to dense {}",
            sys.n(),
            krylov.fallbacks()
        );
        // Every block large enough for the automatic choice must be solved by Krylov.
        if sys.n() > 200 {
            assert_eq!(krylov.fallbacks(), 0, "{name}: Krylov fell back to dense");
        }
    }
    assert!(compared > 300, "only {compared} modes compared");
}
