//! Transient controls (issue 15): a unit on one end of a run-up applies to the other in both
//! directions; the default absolute tolerance follows the model's clearances and is reported.

mod common;

use common::{json, model, repo};

/// The Friswell model with a drive (torsion is on, so run-ups need one), in a scratch file.
fn driven_model() -> String {
    let d = std::env::temp_dir().join(format!("rotordyn-controls-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("driven.toml");
    let drive = "\n[[drive]]\nnode = 0\nstiffness = 1e5\ndamping = 200.0\n";
    std::fs::write(&p, std::fs::read_to_string(model()).unwrap() + drive).unwrap();
    p.display().to_string()
}

#[test]
fn a_unit_on_to_applies_to_from_on_a_coast_down() {
    let m = driven_model();
    for (range, from, to) in [
        ("600:300rad/s", 600.0, 300.0),
        (
            "100:50hz",
            100.0 * std::f64::consts::TAU,
            50.0 * std::f64::consts::TAU,
        ),
        ("300rad/s:600", 300.0, 600.0),
    ] {
        let v = json(&[
            "transient",
            &m,
            "--run-up",
            range,
            "--duration",
            "0.02",
            "--json",
        ]);
        let lin = &v["speed"]["Linear"];
        let (f, t) = (lin["from"].as_f64().unwrap(), lin["to"].as_f64().unwrap());
        // Both ends converted with one factor: exact to rounding.
        assert!(
            (f - from).abs() < 1e-9 * from && (t - to).abs() < 1e-9 * to,
            "{range}: {f} {t}"
        );
    }
}

#[test]
fn the_default_absolute_tolerance_follows_clearances_and_is_reported() {
    let v = json(&[
        "transient",
        &model(),
        "--speed",
        "3000",
        "--duration",
        "0.02",
        "--json",
    ]);
    assert_eq!(v["absolute_tolerance_m"].as_f64(), Some(1e-9));
    assert_eq!(v["absolute_tolerance_from"], "default");
    let v = json(&[
        "transient",
        &model(),
        "--speed",
        "3000",
        "--duration",
        "0.02",
        "--atol",
        "1e-8",
        "--json",
    ]);
    assert_eq!(v["absolute_tolerance_m"].as_f64(), Some(1e-8));
    assert_eq!(v["absolute_tolerance_from"], "--atol");
    // The BRSB model's smallest clearance (its SFDs have 2e-4 m, the casing less or equal)
    // sets a tolerance of 1e-6 of it, below the 1e-9 m default.
    let brsb = repo().join("examples/brsb.toml");
    let v = json(&[
        "transient",
        brsb.to_str().unwrap(),
        "--speed",
        "3000",
        "--revs",
        "4",
        "--json",
    ]);
    let atol = v["absolute_tolerance_m"].as_f64().unwrap();
    assert!(atol <= 2e-10 && atol > 0.0, "{atol}");
    assert!(
        v["absolute_tolerance_from"]
            .as_str()
            .unwrap()
            .contains("clearance"),
        "{v}"
    );
}
