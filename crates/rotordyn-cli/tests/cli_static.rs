//! End-to-end tests of `rotordyn static`: JSON keys, equilibrium, gravity options, output files
//! and error exits.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::{model, run};

#[track_caller]
fn json(args: &[&str]) -> Value {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "rotordyn {args:?} failed: {stderr}");
    serde_json::from_slice(&o.stdout).expect("stdout is JSON")
}

fn sum(v: &Value, key: &str) -> f64 {
    v["bearing_reactions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b[key].as_f64().unwrap())
        .sum()
}

#[test]
fn json_has_the_documented_keys_and_reactions_carry_the_weight() {
    let m = model();
    let v = json(&["static", &m, "--json"]);
    for key in [
        "nodes",
        "bearing_reactions",
        "shaft_forces",
        "max_bending_moment",
        "total_weight_n",
        "weight_n",
        "gravity_m_s2",
        "speed_rad_s",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    let n0 = &v["nodes"][0];
    for key in ["node", "z_m", "x_m", "y_m", "rx_rad", "ry_rad"] {
        assert!(n0.get(key).is_some(), "missing node key {key}");
    }
    let s0 = &v["shaft_forces"][0];
    for key in [
        "shear_x_n",
        "shear_y_n",
        "moment_x_nm",
        "moment_y_nm",
        "moment_nm",
    ] {
        assert!(s0.get(key).is_some(), "missing section key {key}");
    }
    let w = v["total_weight_n"].as_f64().unwrap();
    // The Friswell rotor weighs about 107 kg; equilibrium holds to round-off.
    assert!(w > 1000.0 && w < 1100.0, "{w}");
    assert!((sum(&v, "fy_n") - w).abs() < 1e-9 * w);
    assert!(sum(&v, "fx_n").abs() < 1e-9 * w);
}

#[test]
fn loads_and_gravity_direction() {
    let m = model();
    // Gravity along −x and a 100 N upward load: reactions carry weight minus the load.
    let v = json(&[
        "static",
        &m,
        "--gravity-x",
        "-9.81",
        "--load",
        "3:100:0",
        "--json",
    ]);
    let w = v["total_weight_n"].as_f64().unwrap();
    assert!((sum(&v, "fx_n") - (w - 100.0)).abs() < 1e-9 * w);
    assert!(v["nodes"][3]["y_m"].as_f64().unwrap() == 0.0);
    assert!(v["nodes"][3]["x_m"].as_f64().unwrap() < 0.0);
    // --gravity G is G along −y.
    let v = json(&["static", &m, "--gravity", "9.81", "--json"]);
    assert_eq!(v["gravity_m_s2"][1].as_f64().unwrap(), -9.81);
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-cli-static-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn out_writes_csv_and_plots() {
    let m = model();
    let dir = temp_dir("out");
    let o = run(&["static", &m, "--out", dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("Maximum bending moment"), "{table}");
    for f in [
        "static.csv",
        "reactions.csv",
        "deflection.svg",
        "bending_moment.svg",
    ] {
        let p = dir.join(f);
        let text = std::fs::read_to_string(&p).unwrap_or_else(|_| panic!("{f} missing"));
        assert!(!text.is_empty(), "{f} empty");
        if f.ends_with(".svg") {
            assert!(text.contains("<svg"), "{f} is not SVG");
        }
    }
    let csv = std::fs::read_to_string(dir.join("static.csv")).unwrap();
    // Header plus two rows (element ends) per shaft element of the 6-element model.
    assert_eq!(csv.lines().count(), 1 + 2 * 6);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_fail_cleanly() {
    let m = model();
    for args in [
        vec!["static", &m, "--load", "99:1:2"],
        vec!["static", &m, "--load", "1:a:2"],
        vec!["static", &m, "--gravity", "9.81", "--gravity-y", "3"],
        vec!["static", &m, "--speed", "fast"],
    ] {
        let o = run(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(
            !stderr.contains("panicked") && !stderr.trim().is_empty(),
            "{stderr}"
        );
    }
}

const BALL_ROTOR: &str = r#"
[dofs]
torsion = false
axial = false
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810.0
[[shaft]]
length = 0.4
od = 0.04
material = "steel"
elements = 4
[[disk]]
node = 2
mass = 10.0
Id = 0.02
Ip = 0.04
[[ball_bearing]]
node = 0
n_balls = 8
k_hertz = 1e10
clearance = 5e-6
r_inner = 0.02
r_outer = 0.03
tag = "bb left"
[[ball_bearing]]
node = 4
n_balls = 8
k_hertz = 1e10
clearance = 5e-6
r_inner = 0.02
r_outer = 0.03
tag = "bb right"
"#;

#[test]
fn static_with_ball_bearings_reports_ball_loads_and_included_elements() {
    let dir = std::env::temp_dir().join(format!("rotordyn-static-ball-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ball.toml");
    std::fs::write(&path, BALL_ROTOR).unwrap();
    let p = path.to_str().unwrap();
    let v = json(&["static", p, "--json"]);
    let w = v["total_weight_n"].as_f64().unwrap();
    let forces = v["nonlinear_forces"].as_array().unwrap();
    assert_eq!(forces.len(), 2);
    let balls: f64 = forces.iter().map(|f| f["force"][1].as_f64().unwrap()).sum();
    assert!((balls - w).abs() < 1e-9 * w, "{balls} vs {w}");
    assert_eq!(v["nonlinear_elements"].as_array().unwrap().len(), 2);
    let sag = -v["nodes"][0]["y_m"].as_f64().unwrap();
    assert!(sag > 5e-6 && sag < 2e-5, "{sag}");
    // Text output names the elements and their loads; --no-nonlinear warns and fails
    // (nothing else supports the rotor).
    let o = run(&["static", p]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("Nonlinear elements included (bb left (node 0), bb right (node 4))"));
    let o = run(&["static", p, "--no-nonlinear"]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("left out"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_gravity_transient_of_the_readme_rotor_starts_at_the_static_sag() {
    // The README's rotor keeps its axial DOFs free (no axial support): the static start must
    // still converge (it used to stop at a round-off residual of 9e-12 N) and equal `static`.
    let m = model();
    let s = json(&["static", &m, "--json"]);
    let sag = s["nodes"][3]["y_m"].as_f64().unwrap();
    let t = json(&[
        "transient",
        &m,
        "--gravity",
        "--speed",
        "3000",
        "--revs",
        "10",
        "--nodes",
        "3",
        "--json",
    ]);
    let y = &t["channels"][0]["y"];
    let mean = y["mean_m"].as_f64().unwrap();
    // Same linear equations, two solvers: agreement to round-off of the sag (1.4 mm).
    assert!(
        (mean / sag - 1.0).abs() < 1e-9,
        "transient mean {mean} vs static {sag}"
    );
    // Started at equilibrium, the rotor stays there: motion below 1e-6 of the sag (the
    // integrator's tolerance scale; measured 1.2e-12 m), where a drop from rest swings ±sag.
    let amp = y["amplitude_m_0pk"].as_f64().unwrap();
    assert!(amp < 1e-6 * sag.abs(), "motion about the sag {amp} m");
}
