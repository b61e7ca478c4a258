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
