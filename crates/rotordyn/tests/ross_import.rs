//! ROSS files saved by ROSS 2.3.0 (`bench/ross/export_models.py`) against ROSS's own modal
//! results on the same rotors (`bench/ross/reference.py`), stored in tests/data/ross.

use rotordyn::analysis::{modal, ModalOptions, ModeKind};
use rotordyn::assembly::RotorSystem;
use rotordyn::model::{BearingKind, Coefficient, Model};
use serde_json::Value;

mod common;
use common::{floats, ross_data as data};

fn reference(name: &str) -> Value {
    let text = std::fs::read_to_string(data(&format!("{name}_modal.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Replaces every bearing's tables by the constants ROSS evaluated at this speed, so that the
/// comparison does not depend on ROSS's spline interpolation of the tables.
fn with_ross_coefficients(model: &Model, result: &Value) -> Model {
    let mut m = model.clone();
    for b in result["bearings"].as_array().unwrap() {
        let tag = b["tag"].as_str().unwrap();
        let target = m
            .bearings
            .iter_mut()
            .find(|x| x.tag == tag)
            .unwrap_or_else(|| panic!("bearing {tag}"));
        let get = |k: &str| Coefficient::Constant(b[k].as_f64().unwrap());
        target.k = [get("kxx"), get("kxy"), get("kyx"), get("kyy")];
        target.c = [get("cxx"), get("cxy"), get("cyx"), get("cyy")];
        target.m = [get("mxx"), get("mxy"), get("myx"), get("myy")];
        target.speeds.clear();
    }
    m
}

/// Compares the lowest `n` lateral natural frequencies with ROSS at every reference speed,
/// with all modes (dense eigensolver) and with a few modes (reduced-basis path on large blocks).
fn compare(name: &str, n: usize, rel_tol: f64) {
    compare_with(name, n, rel_tol, None);
    compare_with(name, n, rel_tol, Some(n + 4));
}

fn compare_with(name: &str, n: usize, rel_tol: f64, n_modes: Option<usize>) {
    let model = Model::from_file(data(&format!("{name}.toml"))).unwrap();
    let reference = reference(name);
    for r in reference["results"].as_array().unwrap() {
        let speed = r["speed_rad_s"].as_f64().unwrap();
        let m = with_ross_coefficients(&model, r);
        let sys = RotorSystem::assemble(&m).unwrap();
        let ours: Vec<f64> = modal(
            &sys,
            &ModalOptions {
                n_modes,
                ..Default::default()
            }
            .at(speed),
        )
        .unwrap()
        .flexible()
        .filter(|m| m.kind == ModeKind::Lateral)
        .map(|m| m.natural_frequency_rad_s)
        .collect();
        let mut theirs = floats(&r["lateral"]["wn"]);
        theirs.sort_by(f64::total_cmp);
        for i in 0..n {
            let rel = (ours[i] / theirs[i] - 1.0).abs();
            assert!(
                rel < rel_tol,
                "{name} at {speed} rad/s, mode {i}: {} vs ROSS {} (rel {rel:.2e})",
                ours[i],
                theirs[i]
            );
        }
    }
}

// 1e-4 is the bar for lateral modes; ROSS's eigenvalues carry ~1e-8 of solver noise.
#[test]
fn friswell_matches_ross() {
    compare("friswell_5_9_1", 10, 1e-4);
}

#[test]
fn rotor_example_matches_ross() {
    compare("rotor_example", 10, 1e-4);
}

#[test]
fn rotor_example_with_damping_matches_ross() {
    compare("rotor_example_with_damping", 8, 1e-4);
}

#[test]
fn compressor_matches_ross() {
    compare("compressor", 8, 1e-4);
}

#[test]
fn compressor_structure() {
    let m = Model::from_file(data("compressor.toml")).unwrap();
    assert_eq!(m.shaft.len(), 91);
    assert_eq!(m.disks.len(), 7);
    assert_eq!(
        m.bearings
            .iter()
            .filter(|b| b.kind == BearingKind::Bearing)
            .count(),
        2
    );
    assert_eq!(
        m.bearings
            .iter()
            .filter(|b| b.kind == BearingKind::Seal)
            .count(),
        12
    );
    // Layered elements (core + sleeve on the same nodes) are kept side by side.
    let mut nodes: Vec<usize> = m.shaft.iter().map(|e| e.node).collect();
    nodes.dedup();
    assert_eq!(m.shaft.len() - nodes.len(), 36);
    let sys = RotorSystem::assemble(&m).unwrap();
    assert_eq!(sys.n(), 336);
}

#[test]
fn features_file_imports_every_element_kind() {
    let m = Model::from_file(data("features.toml")).unwrap();
    assert_eq!(m.shaft.len(), 5);
    assert!(
        m.shaft.iter().any(|e| e.od_left != e.od_right),
        "conical element"
    );
    assert!(m.shaft.iter().any(|e| e.id_left > 0.0), "hollow element");
    assert!(m.shaft.iter().any(|e| !e.shear && !e.rotary_inertia));
    assert!(m.shaft.iter().any(|e| e.alpha == 1.5 && e.beta == 2e-5));
    let b0 = m.bearings.iter().find(|b| b.tag == "Bearing0").unwrap();
    assert_eq!(b0.speeds, vec![0.0, 500.0, 1000.0]);
    assert_eq!(b0.k[2], Coefficient::Table(vec![0.0, -3e6, -7e6]));
    let b1 = m.bearings.iter().find(|b| b.tag == "Bearing1").unwrap();
    assert_eq!(b1.link, Some(6));
    assert!(m.bearings.iter().any(|b| b.kind == BearingKind::Seal));
    assert_eq!(m.point_masses.len(), 1);
    assert_eq!(m.support_nodes(), vec![6]);
    // 6 shaft nodes × 6 DOFs + a support node with x and y.
    assert_eq!(RotorSystem::assemble(&m).unwrap().n(), 38);
}
