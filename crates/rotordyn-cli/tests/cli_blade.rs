//! End-to-end tests of `rotordyn blade`: JSON against the rotating-cantilever oracle, output
//! files and error exits.

use std::process::Output;

use serde_json::Value;

mod common;
use common::run;

/// A uniform Euler–Bernoulli blade, 1 m × 0.05 m (unless --width is given) × 0.01 m.
fn blade(extra: &[&str]) -> Output {
    let mut a = vec![
        "blade",
        "--length",
        "1",
        "--thickness",
        "0.01",
        "--E",
        "2e11",
        "--rho",
        "7800",
        "--elements",
        "40",
        "--no-shear",
        "--no-rotary-inertia",
    ];
    if !extra.contains(&"--width") {
        a.extend_from_slice(&["--width", "0.05"]);
    }
    a.extend_from_slice(extra);
    run(&a)
}

#[test]
fn json_matches_the_rotating_cantilever_oracle() {
    // √(ρAL⁴/EI) for flapwise bending through the 0.01 m thickness.
    let (a, i) = (0.05 * 0.01, 0.05 * 0.01_f64.powi(3) / 12.0);
    let ts = (7800.0 * a / (2e11 * i)).sqrt();
    // T = 10: Ω = 10/ts rad/s.
    let speed = format!("0:{}rad/s:2", 10.0 / ts);
    let o = blade(&["--direction", "out-of-plane", "--speeds", &speed, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = &v["frequencies_rad_s"];
    // REFERENCES §6 (δ = 0): T = 0 and T = 10, mode 1; 4-decimal table: 1e-4 absolute.
    for (i, want) in [(0, 3.5160), (1, 11.2023)] {
        let got = f[0][i].as_f64().unwrap() * ts;
        assert!((got - want).abs() < 1e-4, "speed {i}: {got} vs {want}");
    }
}

#[test]
fn writes_csv_and_svg_and_prints_a_table() {
    let dir = std::env::temp_dir().join(format!("rotordyn-blade-{}", std::process::id()));
    let out = dir.display().to_string();
    let o = blade(&[
        "--width",
        "0.05:0.03",
        "--speeds",
        "0:3000:4",
        "--out",
        &out,
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("f3 Hz") && text.contains("in-plane"),
        "{text}"
    );
    let csv = std::fs::read_to_string(dir.join("blade_fan.csv")).unwrap();
    // Header plus one line per speed.
    assert_eq!(csv.lines().count(), 5);
    let svg = std::fs::read_to_string(dir.join("blade_fan.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_fail_with_a_message() {
    for (extra, needle) in [
        (
            vec!["--speeds", "0:100:2", "--direction", "up"],
            "--direction",
        ),
        (vec!["--speeds", "0:100:2", "--width", "0.05:-1"], "--width"),
        (vec!["--speeds", "0:100:2", "--elements", "0"], "elements"),
        (vec!["--speeds", "0:100"], "FROM:TO:COUNT"),
    ] {
        let o = blade(&extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(needle),
            "{extra:?}: {err}"
        );
    }
}

#[test]
fn staggered_blade_at_zero_stagger_keeps_the_flapwise_oracle() {
    // At β = 0 the staggered blade's lowest mode is the flapwise (out-of-plane) one, decoupled
    // from the in-plane bending: REFERENCES §6 again (4-decimal table: 1e-4 absolute).
    let (a, i) = (0.05 * 0.01, 0.05 * 0.01_f64.powi(3) / 12.0);
    let ts = (7800.0 * a / (2e11 * i)).sqrt();
    let speed = format!("0:{}rad/s:2", 10.0 / ts);
    let o = blade(&["--stagger", "0", "--speeds", &speed, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["stagger"].as_f64(), Some(0.0));
    for (i, want) in [(0, 3.5160), (1, 11.2023)] {
        let got = v["frequencies_rad_s"][0][i].as_f64().unwrap() * ts;
        assert!((got - want).abs() < 1e-4, "speed {i}: {got} vs {want}");
    }
    let o = blade(&["--stagger", "200", "--speeds", "0:100:2"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("--stagger"), "{err}");
}
