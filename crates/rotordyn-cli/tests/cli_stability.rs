//! End-to-end tests of `rotordyn stability`: JSON, output files, q_A from stages, bad input.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::{model, run};

#[test]
fn json_and_files() {
    let dir: PathBuf = std::env::temp_dir().join(format!("rotordyn-stab-{}", std::process::id()));
    let m = model();
    let o = run(&[
        "stability",
        &m,
        "--speed",
        "4000",
        "--node",
        "2",
        "--node",
        "4",
        "--q-max",
        "1e6",
        "--count",
        "5",
        "--stage",
        "1e6:0.3:0.02:1.5",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 5);
    assert_eq!(v["nodes"], serde_json::json!([2, 4]));
    // q_A of 1 MW at 4000 rpm, D = 0.3 m, H = 0.02 m, ρd/ρs = 1.5:
    // 3 · (1e6 / 418.879) · 1.5 / 0.006 = 1.7905e6 N/m.
    let qa = v["level_one"]["q_anticipated_n_m"].as_f64().unwrap();
    assert!((qa / 1.7905e6 - 1.0).abs() < 1e-4, "{qa}");
    // The example's bearings are undamped: not damped at q = 0, so level I fails.
    assert_eq!(v["unstable_at_zero"], Value::Bool(true));
    assert_eq!(v["level_one"]["pass"], Value::Bool(false));
    let csv = std::fs::read_to_string(dir.join("stability.csv")).unwrap();
    assert_eq!(csv.lines().count(), 6);
    assert!(std::fs::read_to_string(dir.join("stability.svg"))
        .unwrap()
        .starts_with("<svg"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_fail_cleanly() {
    let m = model();
    for args in [
        vec![
            "stability",
            &m,
            "--speed",
            "4000",
            "--node",
            "99",
            "--q-max",
            "1e6",
        ],
        vec![
            "stability",
            &m,
            "--speed",
            "4000",
            "--node",
            "3",
            "--q-max",
            "-1",
        ],
        vec![
            "stability",
            &m,
            "--speed",
            "4000",
            "--node",
            "3",
            "--q-max",
            "1e6",
            "--stage",
            "1:2",
        ],
    ] {
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?}");
        assert!(err.contains("error") && !err.contains("panicked"), "{err}");
    }
}
