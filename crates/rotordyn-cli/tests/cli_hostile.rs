//! Hostile input (issue 15): each case refused with an error that names the option or
//! field, the value and what is allowed; no panic, no abort, no hang, no NaN in an output.

mod common;

use std::path::PathBuf;
use std::process::Output;

use common::{model, repo, run};

/// A scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The Friswell example with `from` replaced by `to`, written into `dir`.
fn friswell_with(dir: &std::path::Path, from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(model()).unwrap();
    assert!(text.contains(from), "{from}");
    let p = dir.join("m.toml");
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
    p.display().to_string()
}

/// Asserts a clean failure (exit code 1, no panic) whose message holds every needle.
fn refused(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "succeeded: {err}");
    assert!(!err.contains("panicked"), "{err}");
    // 1: our error; 2: clap's usage error. Never a signal (abort) or another code.
    assert!(
        matches!(out.status.code(), Some(1 | 2)),
        "{:?}: {err}",
        out.status
    );
    for n in needles {
        assert!(err.contains(n), "'{n}' not in: {err}");
    }
}

#[test]
fn huge_and_tiny_speeds_are_refused_naming_the_limit() {
    let m = model();
    refused(
        &run(&["modal", &m, "--speed", "1e308"]),
        &["--speed", "1e308", "above the highest accepted speed"],
    );
    refused(
        &run(&["campbell", &m, "--speeds", "1e308:1e308:2"]),
        &["--speeds", "above the highest accepted speed"],
    );
    refused(
        &run(&["campbell", &m, "--speeds", "0:6000rpm:4294967296"]),
        &["COUNT 4294967296 is above the limit 100000"],
    );
    refused(
        &run(&["transient", &m, "--speed", "1e-300", "--duration", "1"]),
        &["--speed", "1e-300", "at least 1e-6 rad/s"],
    );
    refused(
        &run(&[
            "unbalance",
            &m,
            "--speeds",
            "0:1e308:3",
            "--unbalance",
            "2:1e-4",
        ]),
        &["above the highest accepted speed"],
    );
}

#[test]
fn counts_and_magnitudes_are_bounded_where_they_are_read() {
    let m = model();
    refused(
        &run(&[
            "stability",
            &m,
            "--speed",
            "3000",
            "--node",
            "2",
            "--q-max",
            "1e6",
            "--count",
            "18446744073709551615",
        ]),
        &["--count", "18446744073709551615", "from 2 to 10000"],
    );
    refused(
        &run(&[
            "unbalance",
            &m,
            "--speeds",
            "0:3000:3",
            "--unbalance",
            "4:1e308:0",
        ]),
        &["--unbalance", "1e308", "from 0 to 1000 kg·m"],
    );
    let orders = vec!["1"; 100].join(",");
    refused(
        &run(&["campbell", &m, "--speeds", "0:3000:3", "--orders", &orders]),
        &["--orders", "100 orders given; at most 32"],
    );
    refused(
        &run(&["campbell", &m, "--speeds", "0:3000:3", "--orders", "1,2,1"]),
        &["--orders", "1 is given more than once"],
    );
    refused(
        &run(&["modal", &m, "--modes", "100000000"]),
        &["--modes", "100000000", "from 1 to 500"],
    );
    refused(
        &run(&[
            "blade",
            "--length",
            "1e308",
            "--width",
            "0.02",
            "--thickness",
            "0.003",
            "--E",
            "2e11",
            "--rho",
            "7800",
            "--speeds",
            "0:1000:2",
        ]),
        &["--length", "1e308", "at most 1000"],
    );
    refused(
        &run(&[
            "transient",
            &m,
            "--speed",
            "3000",
            "--duration",
            "1",
            "--samples-per-rev",
            "0",
        ]),
        &["--samples-per-rev", "from 4 to 4096"],
    );
}

#[test]
fn runs_too_long_to_finish_are_refused_unless_forced() {
    let m = model();
    refused(
        &run(&["transient", &m, "--speed", "1e-6rad/s", "--revs", "10"]),
        &["s long, above 3600 s", "--force"],
    );
    refused(
        &run(&["transient", &m, "--speed", "60000", "--duration", "3000"]),
        &["output samples", "above 2e7", "--force"],
    );
}

#[test]
fn model_values_are_bounded_with_the_field_named() {
    let d = scratch("model");
    let p = friswell_with(&d, "elements = 6 ", "elements = 100000 ");
    refused(
        &run(&["check", &p]),
        &["elements", "100000", "from 1 to 1000"],
    );
    let p = friswell_with(&d, "rho = 7810.0", "rho = 1e-300");
    refused(&run(&["modal", &p]), &["rho = 1e-300", "1e-30 to 1e30"]);
    let brsb = std::fs::read_to_string(repo().join("examples/brsb.toml")).unwrap();
    let p = d.join("sfd.toml");
    std::fs::write(&p, brsb.replacen("mu = 0.01 ", "mu = 4294967296 ", 1)).unwrap();
    refused(
        &run(&["check", p.to_str().unwrap()]),
        &["viscosity = 4.294967296e9", "at most 100 Pa·s"],
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn mode_shapes_of_a_model_with_a_pedestal_hold_no_nan() {
    let d = scratch("pedestal");
    let m = repo().join("tests/data/ross/features.toml");
    let out = run(&["modal", m.to_str().unwrap(), "--out", d.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let shapes = std::fs::read_to_string(d.join("mode_shapes.csv")).unwrap();
    assert!(shapes.lines().count() > 2);
    for line in shapes.lines() {
        for cell in line.split(',') {
            assert!(!["NaN", "inf", "-inf"].contains(&cell), "{line}");
        }
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn the_highest_accepted_speed_gives_finite_results() {
    // At the limit the eigen-solution still works (the 1e308 case hit an index out of
    // bounds in the band cache) and every frequency is a finite number.
    let v = common::json(&["modal", &model(), "--speed", "1e6rad/s", "--json"]);
    let modes = v["modes"].as_array().unwrap();
    assert!(modes.len() > 4);
    for m in modes {
        assert!(m["natural_frequency_rad_s"].as_f64().is_some(), "{m}");
    }
}
