//! End-to-end tests of `rotordyn unbalance` and `rotordyn frf`: JSON shape, units, phase
//! convention, output files and error exits.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::{model, run};

#[track_caller]
fn ok(args: &[&str]) -> String {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "rotordyn {args:?} failed: {stderr}");
    String::from_utf8(o.stdout).unwrap()
}

#[track_caller]
fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).expect("JSON on stdout")
}

#[track_caller]
fn fails(args: &[&str], needle: &str) {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "rotordyn {args:?} succeeded");
    assert!(
        o.status.code().is_some() && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(
        stderr.contains(needle),
        "{args:?}: '{needle}' not in: {stderr}"
    );
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "rotordyn-cli-unbalance-{}-{tag}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn unbalance_json_has_labelled_amplitudes_and_phase_convention() {
    let m = model();
    let base = [
        "unbalance",
        &m,
        "--speeds",
        "100:1000rad/s:10",
        "--probe",
        "2",
        "--probe",
        "4:90",
        "--json",
    ];
    let a = json(&[&base[..], &["--unbalance", "2:1e-4:0"]].concat());
    let b = json(&[&base[..], &["--unbalance", "2:2e-4:90"]].concat());
    let speeds = floats(&a["speeds_rad_s"]);
    assert_eq!(speeds.len(), 10);
    // A unit on TO applies to FROM: 100 rad/s, not 100 rpm.
    assert!((speeds[0] - 100.0).abs() < 1e-12 && (speeds[9] - 1000.0).abs() < 1e-9);
    let pa = &a["probes"][1];
    assert_eq!(pa["node"], 4);
    assert_eq!(pa["angle_deg"], 90.0);
    let (a0, app) = (
        floats(&pa["amplitude_m_0pk"]),
        floats(&pa["amplitude_m_pkpk"]),
    );
    let pb = &b["probes"][1];
    let (b0, pha, phb) = (
        floats(&pb["amplitude_m_0pk"]),
        floats(&pa["phase_deg"]),
        floats(&pb["phase_deg"]),
    );
    for i in 0..10 {
        assert!(a0[i] > 0.0);
        // JSON float parsing may differ from the printed value in the last bit.
        assert!((app[i] / (2.0 * a0[i]) - 1.0).abs() < 1e-15);
        // Linear in the unbalance: twice the magnitude, twice the response (round-off only).
        assert!((b0[i] / a0[i] - 2.0).abs() < 1e-9);
        // Moving the unbalance 90° ahead in the spin direction advances the phase by 90°.
        let d = (phb[i] - pha[i] - 90.0).rem_euclid(360.0);
        assert!(
            d.min(360.0 - d) < 1e-6,
            "speed {i}: {} vs {}",
            phb[i],
            pha[i]
        );
    }
}

#[test]
fn unbalance_table_and_files() {
    let m = model();
    let dir = temp_dir("files");
    let d = dir.display().to_string();
    let out = ok(&[
        "unbalance",
        &m,
        "--unbalance",
        "2:1e-4:0",
        "--unbalance",
        "4:1e-4:180",
        "--speeds",
        "0:6000:61",
        "--probe",
        "2:45",
        "--shape-speed",
        "3000rpm",
        "--out",
        &d,
    ]);
    assert!(out.contains("0-pk") && out.contains("pk-pk") && out.contains("Peaks"));
    for f in [
        "unbalance.csv",
        "orbits.csv",
        "deflected_shape.csv",
        "bode.svg",
        "polar.svg",
        "deflected_shape.svg",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    let csv = std::fs::read_to_string(dir.join("unbalance.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains("amplitude_m_0pk"));
    assert_eq!(csv.lines().count(), 62);
    let bode = std::fs::read_to_string(dir.join("bode.svg")).unwrap();
    assert!(bode.contains("0-peak"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn frf_kinds_are_consistent() {
    let m = model();
    let run_kind = |k: &str| {
        json(&[
            "frf",
            &m,
            "--speed",
            "2000",
            "--input",
            "2:x",
            "--output",
            "4:y",
            "--frequencies",
            "10:500rad/s:8",
            "--kind",
            k,
            "--json",
        ])
    };
    let r = run_kind("receptance");
    let v = run_kind("mobility");
    let a = run_kind("accelerance");
    assert_eq!(r["kind"], "receptance");
    let w = floats(&r["frequencies_rad_s"]);
    let (hr, hv, ha) = (
        floats(&r["amplitude"]),
        floats(&v["amplitude"]),
        floats(&a["amplitude"]),
    );
    for i in 0..w.len() {
        // |iωH| = ω|H|, |−ω²H| = ω²|H| (round-off only).
        assert!((hv[i] / (w[i] * hr[i]) - 1.0).abs() < 1e-12);
        assert!((ha[i] / (w[i] * w[i] * hr[i]) - 1.0).abs() < 1e-12);
    }
    // Gyroscopic coupling at 2000 rpm makes the cross receptance x → y nonzero.
    assert!(hr.iter().all(|h| *h > 0.0));
    let dir = temp_dir("frf");
    let d = dir.display().to_string();
    ok(&[
        "frf",
        &m,
        "--input",
        "2:x",
        "--output",
        "2:x",
        "--frequencies",
        "10:500rad/s:8",
        "--out",
        &d,
    ]);
    assert!(dir.join("frf.csv").exists() && dir.join("frf.svg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_fail_cleanly() {
    let m = model();
    let s = ["--speeds", "0:1000:5"];
    fails(
        &[&["unbalance", &m, "--unbalance", "2:x:0"][..], &s].concat(),
        "MAGNITUDE 'x' is not a finite number",
    );
    fails(
        &[&["unbalance", &m, "--unbalance", "2"][..], &s].concat(),
        "NODE:MAGNITUDE[:PHASE_DEG]",
    );
    fails(
        &[&["unbalance", &m, "--unbalance", "2:-1:0"][..], &s].concat(),
        "MAGNITUDE -1 kg·m must be from 0 to 1000",
    );
    fails(
        &[&["unbalance", &m, "--unbalance", "99:1e-4:0"][..], &s].concat(),
        "node 99",
    );
    fails(
        &[
            &[
                "unbalance",
                &m,
                "--unbalance",
                "2:1e-4:0",
                "--probe",
                "3:abc",
            ][..],
            &s,
        ]
        .concat(),
        "ANGLE_DEG",
    );
    fails(
        &[
            "unbalance",
            &m,
            "--unbalance",
            "2:1e-4:0",
            "--speeds",
            "5:1",
        ],
        "FROM:TO:COUNT",
    );
    let f = ["--frequencies", "1:100rad/s:3"];
    fails(
        &[&["frf", &m, "--input", "2:q", "--output", "2:x"][..], &f].concat(),
        "DOF 'q'",
    );
    fails(
        &[&["frf", &m, "--input", "2:x", "--output", "50:x"][..], &f].concat(),
        "node 50",
    );
    fails(
        &[
            &[
                "frf", &m, "--input", "2:x", "--output", "2:x", "--kind", "velocity",
            ][..],
            &f,
        ]
        .concat(),
        "receptance, mobility or accelerance",
    );
}

#[test]
fn unbalance_in_gram_millimetres_and_ounce_inches_is_the_same_unbalance_in_kg_m() {
    let m = model();
    let amp = |u: &str| {
        json(&[
            "unbalance",
            &m,
            "--speeds",
            "3000:3000:1",
            "--unbalance",
            u,
            "--probe",
            "2",
            "--json",
        ])["probes"][0]["amplitude_m_0pk"][0]
            .as_f64()
            .unwrap()
    };
    let si = amp("2:1e-4:0");
    // 100 g·mm = 1e-4 kg·m; 1 oz·in = 7.20077887375e-4 kg·m (1 oz = 28.349523125 g,
    // 1 in = 25.4 mm); the response is linear in the unbalance.
    assert!((amp("2:100g·mm:0") / si - 1.0).abs() < 1e-12);
    assert!((amp("2:1oz·in:0") / si - 7.20077887375).abs() < 1e-9);
}
