//! End-to-end tests of `rotordyn modal` and `rotordyn campbell` on the bladed example (brsb):
//! JSON mode kinds and nodal diameters, the coupling rule on the example, output files.

use serde_json::Value;

mod common;
use common::{repo, run};

fn brsb() -> String {
    repo().join("examples/brsb.toml").display().to_string()
}

fn json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

#[test]
fn modal_of_the_bladed_example_reports_blade_and_coupled_modes() {
    let v = json(&[
        "modal",
        &brsb(),
        "--speed",
        "3000",
        "--modes",
        "16",
        "--json",
    ]);
    assert_eq!(v["method"], "coleman");
    let modes = v["modes"].as_array().unwrap();
    let kinds: Vec<&str> = modes.iter().map(|m| m["kind"].as_str().unwrap()).collect();
    assert!(kinds.contains(&"blade"), "{kinds:?}");
    assert!(
        kinds.contains(&"coupled") || kinds.contains(&"lateral"),
        "{kinds:?}"
    );
    // The coupling rule on the example's four blades: 1 ND with lateral, 0 ND with torsion,
    // 2 ND with nothing.
    for m in modes {
        match m["nodal_diameter"].as_u64() {
            Some(0) => assert_eq!(m["couples_with"], "torsion"),
            Some(1) => assert_eq!(m["couples_with"], "lateral"),
            Some(2) => assert_eq!(m["couples_with"], "none"),
            Some(d) => panic!("nodal diameter {d} on four blades"),
            None => assert!(m["kind"] != "blade"),
        }
    }
    // Frequencies ascending.
    let f: Vec<f64> = modes
        .iter()
        .map(|m| m["natural_frequency_rad_s"].as_f64().unwrap())
        .collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn campbell_of_the_bladed_example_writes_table_csv_and_svg() {
    let dir = std::env::temp_dir().join(format!("rotordyn-cli-bladed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.display().to_string();
    let out = run(&[
        "campbell",
        &brsb(),
        "--speeds",
        "0:6000:7",
        "--modes",
        "6",
        "--out",
        &d,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Bladed Campbell"), "{text}");
    let svg = std::fs::read_to_string(dir.join("campbell.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
    let csv = std::fs::read_to_string(dir.join("campbell.csv")).unwrap();
    // Header plus one line per speed.
    assert_eq!(csv.lines().count(), 8);
    let v = json(&[
        "campbell",
        &brsb(),
        "--speeds",
        "0:6000:7",
        "--modes",
        "6",
        "--json",
    ]);
    assert_eq!(v["modes"].as_array().unwrap().len(), 6);
    assert_eq!(v["methods"][3], "coleman");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_speed_on_a_bladed_model_is_a_clear_error() {
    let out = run(&["modal", &brsb(), "--speed", "fast"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("error"));
}
