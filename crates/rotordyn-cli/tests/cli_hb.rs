//! End-to-end tests of `rotordyn hb`: the JSON contract, output files, the Duffing folds, the
//! Neimark–Sacker points of NLvib's two-DOF example, an SFD rotor under gravity, error exits.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::{repo, run};

#[track_caller]
fn ok(args: &[&str]) -> String {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "rotordyn {args:?} failed: {stderr}");
    String::from_utf8(o.stdout).unwrap()
}

#[track_caller]
fn fails(args: &[&str], needle: &str) {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "rotordyn {args:?} succeeded");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: '{needle}' not in: {stderr}"
    );
}

fn bench(name: &str) -> String {
    repo().join("bench/nlvib").join(name).display().to_string()
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-hb-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
    k.sort();
    k
}

#[test]
fn duffing_json_contract_folds_and_files() {
    let dir = temp_dir("duffing");
    let d = dir.display().to_string();
    let text = ok(&[
        "hb",
        &bench("duffing.toml"),
        "--speeds",
        "0.5rad/s:1.6rad/s:20",
        "--harmonics",
        "7",
        "--force",
        "0:x:0.18",
        "--json",
        "--out",
        &d,
    ]);
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(keys(&v), ["bifurcations", "points"]);
    let points = v["points"].as_array().unwrap();
    assert!(points.len() > 20);
    for p in points {
        assert_eq!(
            keys(p),
            [
                "max_multiplier_modulus",
                "orbits",
                "parameter",
                "residual",
                "speed_rad_s",
                "stable"
            ]
        );
        assert_eq!(p["speed_rad_s"], p["parameter"]);
        assert!(p["residual"].as_f64().unwrap() < 1e-9);
        let o = &p["orbits"][0];
        assert_eq!(
            keys(o),
            ["label", "node", "radius_max_m", "x_0pk_m", "y_0pk_m"]
        );
        assert_eq!(o["node"], 0);
        assert_eq!(o["y_0pk_m"].as_f64().unwrap(), 0.0);
    }
    assert_eq!(points[0]["speed_rad_s"].as_f64().unwrap(), 0.5);
    assert_eq!(points.last().unwrap()["speed_rad_s"].as_f64().unwrap(), 1.6);
    let bif = v["bifurcations"].as_array().unwrap();
    assert_eq!(bif.len(), 2, "{bif:?}");
    for (b, w) in bif.iter().zip([1.2696019555, 1.1157002518]) {
        assert_eq!(
            keys(b),
            [
                "kind",
                "multiplier_im",
                "multiplier_re",
                "parameter",
                "speed_rad_s"
            ]
        );
        assert_eq!(b["kind"], "fold");
        assert!((b["speed_rad_s"].as_f64().unwrap() - w).abs() < 1e-8, "{b}");
        assert!((b["multiplier_re"].as_f64().unwrap() - 1.0).abs() < 1e-4);
    }
    // Between the folds the branch is unstable.
    let unstable = points.iter().filter(|p| p["stable"] == false).count();
    assert!(unstable > 3, "{unstable}");
    for f in ["hb_branch.csv", "hb_bifurcations.csv", "hb_node_0.svg"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let svg = std::fs::read_to_string(dir.join("hb_node_0.svg")).unwrap();
    assert!(svg.contains("stroke-dasharray") && svg.contains("fold"));
    let csv = std::fs::read_to_string(dir.join("hb_branch.csv")).unwrap();
    assert_eq!(csv.lines().count(), points.len() + 1);
    assert!(csv.starts_with("point,speed_rad_s,speed_rpm,parameter,stable,"));
    let table = ok(&[
        "hb",
        &bench("duffing.toml"),
        "--speeds",
        "0.5rad/s:1.6rad/s:20",
        "--force",
        "0:x:0.18",
    ]);
    assert!(table.contains("Bifurcations") && table.contains("fold"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn nlvib_two_dof_example_has_neimark_sacker_points() {
    let v: Value = serde_json::from_str(&ok(&[
        "hb",
        &bench("two_dof.toml"),
        "--speeds",
        "0.8rad/s:1.4rad/s:30",
        "--harmonics",
        "7",
        "--force",
        "0:x:0.11",
        "--json",
    ]))
    .unwrap();
    let bif = v["bifurcations"].as_array().unwrap();
    let ns: Vec<&Value> = bif
        .iter()
        .filter(|b| b["kind"] == "neimark_sacker")
        .collect();
    assert_eq!(ns.len(), 2, "{bif:?}");
    for b in ns {
        let (re, im) = (
            b["multiplier_re"].as_f64().unwrap(),
            b["multiplier_im"].as_f64().unwrap(),
        );
        assert!((re.hypot(im) - 1.0).abs() < 1e-6 && im.abs() > 0.1, "{b}");
    }
    assert_eq!(bif.iter().filter(|b| b["kind"] == "fold").count(), 2);
    // The orbits are those of both masses.
    let nodes: Vec<i64> = v["points"][0]["orbits"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| o["node"].as_i64().unwrap())
        .collect();
    assert_eq!(nodes, [0, 1]);
}

const SFD_ROTOR: &str = r#"
[dofs]
lateral = true
torsion = false
axial = false
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810.0
[[shaft]]
length = 0.6
od = 0.04
material = "steel"
elements = 6
[[disk]]
node = 3
mass = 8.0
Id = 0.04
Ip = 0.08
[[bearing]]
node = 0
kxx = 2e7
cxx = 200.0
[[sfd]]
node = 6
R = 0.03
L = 0.012
c = 1.5e-4
mu = 0.015
k = 2e6
tag = "SFD"
"#;

#[test]
fn sfd_rotor_under_gravity_and_errors() {
    let dir = temp_dir("sfd");
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("sfd.toml");
    std::fs::write(&model, SFD_ROTOR).unwrap();
    let m = model.display().to_string();
    let v: Value = serde_json::from_str(&ok(&[
        "hb",
        &m,
        "--speeds",
        "2000:4000rpm:10",
        "--unbalance",
        "3:2e-4:30",
        "--gravity",
        "--nodes",
        "3,6",
        "--json",
    ]))
    .unwrap();
    let points = v["points"].as_array().unwrap();
    for p in points {
        assert_eq!(p["stable"], true);
        let o = &p["orbits"][1];
        assert_eq!(o["label"], "SFD (node 6)");
        // Gravity pulls the journal down: the orbit's radius exceeds its half-width.
        let (r, y) = (
            o["radius_max_m"].as_f64().unwrap(),
            o["y_0pk_m"].as_f64().unwrap(),
        );
        assert!(r > 1.2 * y, "{r} {y}");
    }
    fails(&["hb", &m, "--speeds", "0:4000rpm"], "different speeds > 0");
    fails(
        &[
            "hb",
            &m,
            "--speeds",
            "1000:4000rpm",
            "--force",
            "3:y:10:0.5",
        ],
        "not a harmonic",
    );
    fails(
        &[
            "hb",
            &m,
            "--speeds",
            "1000:4000rpm",
            "--force",
            "3:y:10:3",
            "--harmonics",
            "2",
        ],
        "--harmonics 3",
    );
    fails(
        &["hb", &common::model(), "--speeds", "1000:4000rpm"],
        "no nonlinear element",
    );
    fails(
        &[
            "hb",
            &repo().join("examples/brsb.toml").display().to_string(),
            "--speeds",
            "1000:4000rpm",
        ],
        "finite-element rotors",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn switch_pd_follows_the_period_two_bubble() {
    let model = repo()
        .join("tests/data/period_doubling.toml")
        .display()
        .to_string();
    let args = [
        "hb",
        &model,
        "--speeds",
        "1.4:2.6rad/s:60",
        "--force",
        "0:x:1e-3",
        "--harmonics",
        "8",
        "--switch-pd",
    ];
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v: Value = serde_json::from_str(&ok(&with_json)).unwrap();
    let pd: Vec<f64> = v["bifurcations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|b| b["kind"] == "period_doubling")
        .map(|b| b["speed_rad_s"].as_f64().unwrap())
        .collect();
    assert_eq!(pd.len(), 2, "{pd:?}");
    // One branch: the bubble from the first doubling ends at the second (not switched twice).
    let br = v["period_doubling_branches"].as_array().unwrap();
    assert_eq!(br.len(), 1);
    assert_eq!(br[0]["subharmonic"], 2);
    assert_eq!(br[0]["harmonics"], 16);
    assert_eq!(br[0]["from_speed_rad_s"].as_f64().unwrap(), pd[0]);
    let pts = br[0]["points"].as_array().unwrap();
    assert_eq!(pts[0]["speed_rad_s"].as_f64().unwrap(), pd[0]);
    assert!(pts.iter().all(|p| p["residual"].as_f64().unwrap() < 1e-9));
    let ends: Vec<f64> = br[0]["bifurcations"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|b| b["kind"] == "branch_point")
        .map(|b| b["speed_rad_s"].as_f64().unwrap())
        .collect();
    assert_eq!(ends.len(), 1, "{ends:?}");
    assert!((ends[0] - pd[1]).abs() < 1e-5, "{ends:?} vs {}", pd[1]);
    // Files of the switched branch in their own directory.
    let dir = temp_dir("switch");
    let d = dir.display().to_string();
    let mut with_out = args.to_vec();
    with_out.extend(["--out", &d]);
    ok(&with_out);
    for f in [
        "hb_branch.csv",
        "period_doubling_1/hb_branch.csv",
        "period_doubling_1/hb_node_0.svg",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    assert!(!dir.join("period_doubling_2").exists());
    let _ = std::fs::remove_dir_all(&dir);
    let mut bad = args.to_vec();
    bad.push("--no-stability");
    fails(&bad, "--switch-pd needs the Floquet multipliers");
}

#[test]
fn bladed_rotors_are_refused_naming_their_form() {
    // The lumped BRSB model is time-periodic in the fixed frame: one harmonic-balance
    // solution per speed does not exist in this form, and the refusal says what to use.
    let brsb = repo().join("examples/brsb.toml").display().to_string();
    fails(
        &["hb", &brsb, "--speeds", "1000:2000rpm"],
        "lumped blade-rotor-bearing model, time-periodic in the fixed frame",
    );
}
