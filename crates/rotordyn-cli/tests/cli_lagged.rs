//! `rotordyn transient --lagged-force`: without nonlinear elements it gives the full-Newton
//! HHT-α response, with one solve per step; it is refused for the explicit integrator.

use serde_json::Value;

mod common;
use common::run;

#[track_caller]
fn json(args: &[&str]) -> Value {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "rotordyn {args:?} failed: {stderr}");
    serde_json::from_str(&String::from_utf8(o.stdout).unwrap()).expect("JSON on stdout")
}

#[test]
fn lagged_force_equals_full_newton_without_nonlinear_elements() {
    let dir = std::env::temp_dir().join(format!("rotordyn-cli-lagged-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let m = dir.join("friswell.toml").display().to_string();
    let o = run(&["example", "friswell", "-o", &m]);
    assert!(o.status.success());
    let args = |lagged: bool| {
        let mut a = vec![
            "transient",
            m.as_str(),
            "--speed",
            "4000rpm",
            "--revs",
            "20",
            "--method",
            "hht",
            "--dt",
            "1e-4",
            "--unbalance",
            "2:1e-4:30",
            "--nodes",
            "2",
            "--json",
        ];
        if lagged {
            a.push("--lagged-force");
        }
        json(&a)
    };
    let (full, lag) = (args(false), args(true));
    let steps = lag["stats"]["steps"].as_u64().unwrap();
    assert_eq!(lag["stats"]["newton_iterations"].as_u64().unwrap(), steps);
    for dir in ["x", "y"] {
        let amp = |v: &Value| {
            v["channels"][0][dir]["dominant"][0]["amplitude_m_0pk"]
                .as_f64()
                .unwrap()
        };
        let (a, b) = (amp(&full), amp(&lag));
        // The same linear equations per step: round-off only.
        assert!((a - b).abs() <= 1e-12 * a.abs(), "{dir}: {a} vs {b}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn lagged_force_needs_hht() {
    let dir = std::env::temp_dir().join(format!("rotordyn-cli-lagged2-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let m = dir.join("friswell.toml").display().to_string();
    assert!(run(&["example", "friswell", "-o", &m]).status.success());
    let o = run(&[
        "transient",
        &m,
        "--speed",
        "4000rpm",
        "--revs",
        "2",
        "--method",
        "dopri",
        "--lagged-force",
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(stderr.contains("--lagged-force"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
