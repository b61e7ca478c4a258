//! End-to-end tests of the `rotordyn` binary: JSON output, speed units, output files, ROSS
//! detection and error exits.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde_json::Value;

mod common;
use common::{repo, run};

fn native() -> String {
    repo()
        .join("examples/friswell_5_9_1.toml")
        .display()
        .to_string()
}

fn ross(name: &str) -> String {
    repo()
        .join("tests/data/ross")
        .join(name)
        .display()
        .to_string()
}

/// Runs and requires success; returns stdout.
#[track_caller]
fn ok(args: &[&str]) -> String {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "rotordyn {args:?} failed ({}): {stderr}",
        o.status
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    String::from_utf8(o.stdout).expect("stdout is UTF-8")
}

/// Runs and requires a clean failure; returns stderr.
#[track_caller]
fn fails(args: &[&str]) -> String {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!o.status.success(), "rotordyn {args:?} succeeded");
    assert!(
        o.status.code().is_some(),
        "rotordyn {args:?} was killed by a signal: {stderr}"
    );
    assert!(!stderr.trim().is_empty(), "rotordyn {args:?}: empty stderr");
    assert!(
        !stderr.contains("panicked"),
        "rotordyn {args:?} panicked: {stderr}"
    );
    stderr
}

#[track_caller]
fn json(args: &[&str]) -> Value {
    let out = ok(args);
    serde_json::from_str(&out)
        .unwrap_or_else(|e| panic!("rotordyn {args:?}: not JSON ({e}):\n{out}"))
}

/// A fresh, empty directory under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "rotordyn-cli-test-{}-{tag}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("{v} is not an array"))
        .iter()
        .map(num)
        .collect()
}

fn assert_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let t = text.trim_start();
    assert!(
        t.starts_with("<svg") || t.starts_with("<?xml"),
        "{} is not SVG",
        path.display()
    );
    assert!(
        t.trim_end().ends_with("</svg>"),
        "{} is truncated",
        path.display()
    );
}

fn assert_csv(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(
        text.lines().count() >= 2,
        "{} has no data rows",
        path.display()
    );
}

const WHIRLS: &[&str] = &["forward", "backward", "mixed", "none"];
const KINDS: &[&str] = &["lateral", "torsional", "axial", "blade", "coupled"];

#[test]
fn modal_json() {
    let v = json(&["modal", &native(), "--speed", "4000rpm", "--json"]);
    assert!(
        (num(&v["speed_rad_s"]) - 418.879).abs() < 1e-3,
        "{}",
        v["speed_rad_s"]
    );
    let modes = v["modes"].as_array().unwrap();
    assert!(!modes.is_empty());
    for m in modes {
        for key in [
            "natural_frequency_rad_s",
            "damped_frequency_rad_s",
            "damping_ratio",
            "log_dec",
        ] {
            assert!(m[key].is_number(), "mode lacks {key}: {m}");
        }
        assert!(
            WHIRLS.contains(&m["whirl"].as_str().unwrap()),
            "{}",
            m["whirl"]
        );
        assert!(
            KINDS.contains(&m["kind"].as_str().unwrap()),
            "{}",
            m["kind"]
        );
    }
    let first = modes
        .iter()
        .find(|m| m["kind"] == "lateral" && m["whirl"] == "forward")
        .expect("a forward lateral mode");
    let w = num(&first["natural_frequency_rad_s"]);
    assert!(
        (w / 87.80 - 1.0).abs() < 1e-3,
        "first forward lateral mode {w}"
    );
}

#[test]
fn speed_units() {
    let speed = |s: &str| {
        num(&json(&["modal", &native(), "--speed", s, "--json", "--modes", "2"])["speed_rad_s"])
    };
    let rpm = speed("4000rpm");
    let bare = speed("4000");
    let rad = speed("418.879rad/s");
    let hz = speed("66.667hz");
    assert_eq!(rpm, bare, "a bare number is rpm");
    assert!((rad - rpm).abs() < 1e-3, "{rad} vs {rpm}");
    assert!((hz / rpm - 1.0).abs() < 1e-5, "{hz} vs {rpm}");
    assert!((speed("4000RPM") - rpm).abs() < 1e-12);
}

#[test]
fn campbell_json() {
    let v = json(&["campbell", &native(), "--speeds", "0:4000rpm:11", "--json"]);
    let speeds = nums(&v["speeds_rad_s"]);
    assert_eq!(speeds.len(), 11);
    assert_eq!(speeds[0], 0.0);
    assert!((speeds[10] - 418.879).abs() < 1e-3);
    let modes = v["modes"].as_array().unwrap();
    assert!(!modes.is_empty());
    for m in modes {
        assert!(
            KINDS.contains(&m["kind"].as_str().unwrap()),
            "{}",
            m["kind"]
        );
        assert!(
            WHIRLS.contains(&m["whirl"].as_str().unwrap()),
            "{}",
            m["whirl"]
        );
        assert_eq!(nums(&m["natural_frequency_rad_s"]).len(), 11);
        assert_eq!(nums(&m["log_dec"]).len(), 11);
    }
    let crit = v["critical_speeds"].as_array().unwrap();
    assert!(
        !crit.is_empty(),
        "the first lateral pair crosses 1× below 4000 rpm"
    );
    for c in crit {
        assert!(
            c["order"].is_number() && c["speed_rad_s"].is_number(),
            "{c}"
        );
        let mode = c["mode"].as_u64().expect("mode is an index") as usize;
        assert!(mode < modes.len());
    }
    // The first critical speed (1×) is near the first lateral pair, ~86-88 rad/s.
    let first = crit
        .iter()
        .map(|c| num(&c["speed_rad_s"]))
        .fold(f64::INFINITY, f64::min);
    assert!(
        (80.0..95.0).contains(&first),
        "first critical speed {first}"
    );

    let v = json(&[
        "campbell",
        &native(),
        "--speeds",
        "0rad/s:300rad/s:3",
        "--json",
    ]);
    assert_eq!(nums(&v["speeds_rad_s"]), vec![0.0, 150.0, 300.0]);
}

#[test]
fn output_files() {
    let d = temp_dir("out");
    let ds = d.display().to_string();
    ok(&[
        "campbell",
        &native(),
        "--speeds",
        "0:4000rpm:11",
        "--out",
        &ds,
    ]);
    assert_svg(&d.join("campbell.svg"));
    assert_csv(&d.join("campbell.csv"));
    assert!(d.join("critical_speeds.csv").is_file());

    ok(&["modal", &native(), "--speed", "4000", "--out", &ds]);
    assert_csv(&d.join("modes.csv"));
    assert_csv(&d.join("mode_shapes.csv"));
    // The file of the first flexible mode carries its number in the table (modes 0 and 1 are
    // the rigid torsional and axial modes).
    assert_svg(&d.join("mode_shape_2.svg"));

    ok(&["ucs", &native(), "--stiffness", "1e5:1e9:9", "--out", &ds]);
    assert_svg(&d.join("ucs.svg"));
    assert_csv(&d.join("ucs.csv"));

    // A directory that does not exist yet is created.
    let nested = d.join("a/b");
    ok(&["modal", &native(), "--out", &nested.display().to_string()]);
    assert!(nested.join("modes.csv").is_file());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn check_and_ross_detection() {
    let out = ok(&["check", &native()]);
    assert!(out.contains("valid"), "{out}");
    let out = ok(&["check", &ross("compressor.toml")]);
    assert!(out.contains("valid"), "{out}");
    let v = json(&["check", &native(), "--json"]);
    assert_eq!(v["shaft_elements"], 6);
    assert_eq!(v["disks"], 2);

    let v = json(&[
        "modal",
        &ross("friswell_5_9_1.toml"),
        "--speed",
        "0",
        "--json",
    ]);
    assert_eq!(num(&v["speed_rad_s"]), 0.0);
    let first = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["kind"] == "lateral")
        .expect("a lateral mode");
    // Friswell's standstill frequency, 86.66 rad/s, from the ROSS file of the same rotor.
    let w = num(&first["natural_frequency_rad_s"]);
    assert!((w / 86.66 - 1.0).abs() < 1e-3, "{w}");
}

#[test]
fn a_shaft_diameter_typed_in_millimetres_is_warned_about() {
    let d = temp_dir("plausible");
    let f = d.join("mm.toml");
    let text = std::fs::read_to_string(native())
        .unwrap()
        .replacen("od = 0.05", "od = 50", 1);
    std::fs::write(&f, text).unwrap();
    let fs = f.display().to_string();
    let o = run(&["check", &fs, "--json"]);
    assert!(o.status.success(), "a warning does not fail the run");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("mm.toml") && stderr.contains("outer diameter 50 m"),
        "{stderr}"
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let w = v["warnings"].as_array().expect("warnings in check --json");
    // 50 m of steel over 1.5 m: 2.3e7 kg, beyond the 1e6 kg bound.
    assert!(
        w.iter().any(|s| s.as_str().unwrap().contains("rotor mass")),
        "{w:?}"
    );
    // The unmodified file has no warnings field at all.
    let v = json(&["check", &native(), "--json"]);
    assert!(v.get("warnings").is_none(), "{v}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_built_in_compressor_is_the_ross_file_and_reads_as_one() {
    let d = temp_dir("example-compressor");
    let f = d.join("compressor.toml");
    let fs = f.display().to_string();
    ok(&["example", "compressor", "-o", &fs]);
    // Byte for byte the file ROSS saved (tests/data/ross), so every ROSS agreement test
    // applies to what a user gets outside the checkout.
    assert_eq!(
        std::fs::read(&f).unwrap(),
        std::fs::read(ross("compressor.toml")).unwrap()
    );
    let v = json(&["check", &fs, "--json"]);
    // ROSS's compressor_example(): 56 nodes × 6 DOFs.
    assert_eq!(v["dofs"], 336, "{v}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn error_exits() {
    let d = temp_dir("err");
    let missing = d.join("no-such-model.toml").display().to_string();
    let e = fails(&["check", &missing]);
    assert!(e.contains(&missing) && e.contains("cannot read"), "{e}");
    let e = fails(&["modal", &missing]);
    assert!(e.contains(&missing), "{e}");
    // The OS message appears once, not repeated by the cause chain.
    assert_eq!(e.matches("os error").count(), 1, "{e}");

    let bad = d.join("bad.toml");
    let text = std::fs::read_to_string(native())
        .unwrap()
        .replace("length = 1.5", "length = -1.5");
    std::fs::write(&bad, text).unwrap();
    let bads = bad.display().to_string();
    for args in [
        vec!["check", bads.as_str()],
        vec!["modal", bads.as_str()],
        vec!["campbell", bads.as_str(), "--speeds", "0:1000:3"],
        vec!["ucs", bads.as_str()],
    ] {
        let e = fails(&args);
        assert!(e.contains("bad.toml") && e.contains("length = -1.5"), "{e}");
    }
    std::fs::write(&bad, "this is = = not toml").unwrap();
    let e = fails(&["check", &bads]);
    assert!(e.contains("bad.toml") && e.contains("line"), "{e}");

    let e = fails(&["modal", &native(), "--speed", "fast"]);
    assert!(e.contains("fast"), "{e}");
    let e = fails(&["modal", &native(), "--speed=-100rpm"]);
    assert!(e.contains("-100rpm"), "{e}");
    let e = fails(&["campbell", &native(), "--speeds", "0:10"]);
    assert!(e.contains("0:10"), "{e}");
    fails(&["campbell", &native(), "--speeds", "0:10:0"]);
    fails(&["campbell", &native(), "--speeds", "100:10:5"]);
    fails(&[
        "campbell",
        &native(),
        "--speeds",
        "0:1000:3",
        "--orders",
        "0",
    ]);
    let e = fails(&["ucs", &native(), "--stiffness", "0:1:1"]);
    assert!(e.contains("0:1:1"), "{e}");
    fails(&["ucs", &native(), "--stiffness", "1e6:1e5:4"]);
    fails(&["ucs", &native(), "--stiffness", "a:b:c"]);
    let e = fails(&["example", "nosuch"]);
    assert!(e.contains("nosuch") && e.contains("friswell"), "{e}");
    // Usage errors from the argument parser.
    fails(&["modal"]);
    fails(&["frobnicate"]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn demo_and_example() {
    let d = temp_dir("demo");
    let out = d.join("demo");
    let text = ok(&["demo", "--out", &out.display().to_string()]);
    assert_svg(&out.join("campbell.svg"));
    assert_csv(&out.join("campbell.csv"));
    // The seed's system: blade and coupled modes, and a transient orbit at an SFD station.
    assert!(text.contains("blade") && text.contains("coupled"), "{text}");
    assert_svg(&out.join("orbit_station_1_bearing.svg"));
    assert_csv(&out.join("time_histories.csv"));
    // The model it ran is left beside the results, and the manifest lists every file.
    let model = out.join("brsb.toml").display().to_string();
    assert!(ok(&["check", &model]).contains("valid"));
    let manifest: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    let files = manifest["files"].as_array().unwrap();
    for f in [
        "brsb.toml",
        "campbell.svg",
        "modes.csv",
        "orbit_station_2_disk.svg",
    ] {
        assert!(files.iter().any(|v| v == f), "{f} not in {files:?}");
    }

    let text = ok(&["example", "friswell"]);
    let f = d.join("friswell.toml");
    std::fs::write(&f, &text).unwrap();
    let out = ok(&["check", &f.display().to_string()]);
    assert!(out.contains("valid"), "{out}");

    // -o writes the same text.
    let g = d.join("friswell2.toml");
    ok(&["example", "friswell", "-o", &g.display().to_string()]);
    assert_eq!(std::fs::read_to_string(&g).unwrap(), text);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn output_into_a_closed_pipe_ends_quietly() {
    // `rotordyn … | head -1`: once the reader has gone, writing must not panic (the default
    // of print!). A 3001-speed unbalance sweep prints megabytes of JSON, far more than a
    // pipe buffer, so the write meets the closed pipe.
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args([
            "unbalance",
            &common::model(),
            "--unbalance",
            "2:1e-4:0",
            "--speeds",
            "0:6000:3001",
            "--probe",
            "2",
            "--json",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot start rotordyn");
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.status.success(), "{:?}: {err}", out.status);
}
