//! `rotordyn transient --force`: harmonic forces on a finite-element rotor against the
//! frequency response of `rotordyn frf`, and their argument errors.

mod common;
use common::{check_20hz_line_against_frf, friswell_damped_text, json, repo, run};

/// Friswell's rotor with 2e4 N·s/m on both bearings (the start-up transient dies out).
fn damped_model(dir: &std::path::Path) -> String {
    let damped = friswell_damped_text(2e4);
    let p = dir.join("friswell_damped.toml");
    std::fs::write(&p, damped).unwrap();
    p.display().to_string()
}

#[test]
fn steady_response_to_a_harmonic_force_equals_the_receptance() {
    // 100 N at 20 Hz along y on node 2 of the spinning rotor (3000 rpm): the steady response
    // of node 4 at 20 Hz is |H(ω)|·100 N in y and, through the gyroscopic coupling, in x —
    // both from `rotordyn frf` (one complex solve). The window (the last 30 revolutions =
    // 12 periods of 20 Hz) holds whole periods, so the Hann spectrum reads the line exactly;
    // left are DOPRI5's error at rtol 1e-8 and the start-up transient (measured 6e-11 in x,
    // 6e-13 in y; with only 30 revolutions discarded the transient's leakage is 6e-5 in x):
    // bound 1e-8.
    let dir = std::env::temp_dir().join(format!("rotordyn-forces-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let m = damped_model(&dir);
    let t = json(&[
        "transient",
        &m,
        "--speed",
        "3000rpm",
        "--revs",
        "120",
        "--discard-revs",
        "90",
        "--force",
        "2:y:100:20hz:0",
        "--nodes",
        "4",
        "--method",
        "dopri5",
        "--rtol",
        "1e-8",
        "--json",
    ]);
    check_20hz_line_against_frf(&t, &m, "3000rpm", 1e-8);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_harmonic_forces_fail_cleanly() {
    let m = repo()
        .join("examples/friswell_5_9_1.toml")
        .display()
        .to_string();
    for (force, needle) in [
        ("2:y:100:20", "needs a unit"),
        ("2:w:100:20hz", "DOF 'w'"),
        ("99:y:100:20hz", "99"),
    ] {
        let out = run(&[
            "transient",
            &m,
            "--speed",
            "3000",
            "--revs",
            "1",
            "--force",
            force,
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{force}: should fail");
        assert!(err.contains(needle), "{force}: {err}");
        assert!(!err.contains("panicked"), "{force}: {err}");
    }
}
