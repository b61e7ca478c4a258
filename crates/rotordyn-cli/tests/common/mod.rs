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
