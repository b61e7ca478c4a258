//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The native example model (Friswell 5.9.1).
pub fn model() -> String {
    repo()
        .join("examples/friswell_5_9_1.toml")
        .display()
        .to_string()
}

/// Runs the binary with `args`.
pub fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args(args)
        .output()
        .expect("cannot start rotordyn")
}

/// Runs the binary with `args`, asserts success and parses its JSON output.
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// The Friswell example's text with `c` N·s/m of damping on both bearings.
pub fn friswell_damped_text(c: f64) -> String {
    std::fs::read_to_string(repo().join("examples/friswell_5_9_1.toml"))
        .unwrap()
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("kxx") {
                format!("{l}\ncxx = {c:e}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Checks the 20 Hz line of node 4 in x and y of a transient summary `t` (a 100 N, 20 Hz
/// force on node 2 along y) against 100 N times `rotordyn frf` of `model` at `speed`, to
/// `bound` relative.
pub fn check_20hz_line_against_frf(t: &serde_json::Value, model: &str, speed: &str, bound: f64) {
    for out in ["x", "y"] {
        let h = json(&[
            "frf",
            model,
            "--speed",
            speed,
            "--input",
            "2:y",
            "--output",
            &format!("4:{out}"),
            "--frequencies",
            "20hz:20hz:1",
            "--json",
        ]);
        let want = 100.0 * h["amplitude"][0].as_f64().unwrap();
        let line = &t["channels"][0][out]["dominant"][0];
        let f = line["frequency_hz"].as_f64().unwrap();
        let got = line["amplitude_m_0pk"].as_f64().unwrap();
        eprintln!("{out}: {got:e} vs {want:e} m at {f} Hz");
        assert!((f / 20.0 - 1.0).abs() < 1e-6, "{out}: line at {f} Hz");
        assert!((got / want - 1.0).abs() < bound, "{out}: {got} vs {want} m");
    }
}
