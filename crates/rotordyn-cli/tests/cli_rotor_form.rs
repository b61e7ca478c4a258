//! One rotor per file: every command reads the model's form the same way (`Rotor::assemble`),
//! a file that mixes the lumped model with finite-element parts is refused by all of them,
//! and analyses that only finite-element rotors have say so on a lumped model.

mod common;
use common::{json, repo, run};

fn example(name: &str) -> String {
    repo().join("examples").join(name).display().to_string()
}

/// Writes `text` to a fresh file named `name` in a per-test temporary directory.
fn temp_model(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("rotordyn-form-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// The Friswell rotor plus the `[lumped]` and `[[sfd]]` tables of the brsb example: the
/// file the redesign issue found analysed as two different rotors.
fn mixed_file() -> String {
    let fe = std::fs::read_to_string(example("friswell_5_9_1.toml")).unwrap();
    let brsb = std::fs::read_to_string(example("brsb.toml")).unwrap();
    // From [lumped] to the end: the lumped model, its blades, SFDs and casing.
    let lumped = &brsb[brsb.find("[lumped]").expect("brsb has [lumped]")..];
    temp_model("mixed.toml", &format!("{fe}\n{lumped}"))
}

#[track_caller]
fn refused(args: &[&str]) -> String {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr).to_string();
    assert!(!o.status.success(), "rotordyn {args:?} succeeded");
    assert!(o.status.code().is_some(), "killed by a signal: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

#[test]
fn a_file_with_lumped_and_finite_element_tables_is_refused_by_every_command() {
    let f = mixed_file();
    let commands: [&[&str]; 4] = [
        &["check", &f],
        &["modal", &f, "--speed", "3000"],
        &["campbell", &f, "--speeds", "0:3000:3"],
        &["transient", &f, "--speed", "3000", "--revs", "2"],
    ];
    for args in commands {
        let e = refused(args);
        // The message names both forms' tables and what to do.
        assert!(
            e.contains("[lumped]") && e.contains("[[shaft]]") && e.contains("one rotor per file"),
            "{args:?}: {e}"
        );
    }
}

#[test]
fn finite_element_only_analyses_refuse_the_lumped_model_by_name() {
    let f = example("brsb.toml");
    let commands: [(&str, &[&str]); 5] = [
        ("static", &["static", &f]),
        (
            "unbalance",
            &[
                "unbalance",
                &f,
                "--unbalance",
                "2:1e-4:0",
                "--speeds",
                "0:3000:3",
            ],
        ),
        ("ucs", &["ucs", &f]),
        (
            "frf",
            &[
                "frf",
                &f,
                "--speed",
                "3000",
                "--input",
                "2:x",
                "--output",
                "2:x",
                "--frequencies",
                "0:3000:3",
            ],
        ),
        (
            "stability",
            &[
                "stability",
                &f,
                "--speed",
                "3000",
                "--node",
                "2",
                "--q-max",
                "1e6",
            ],
        ),
    ];
    for (name, args) in commands {
        let e = refused(args);
        assert!(
            e.contains(&format!("{name}: needs a finite-element rotor"))
                && e.contains("lumped blade-rotor-bearing model"),
            "{name}: {e}"
        );
    }
}

#[test]
fn check_reports_the_form_and_the_nonlinear_elements() {
    let lumped = json(&["check", &example("brsb.toml"), "--json"]);
    assert_eq!(lumped["form"], "lumped blade-rotor-bearing model");
    let nl: Vec<&str> = lumped["nonlinear_elements"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    // Two SFDs on stations 1 and 3 and one casing rub per blade (4 blades in the example).
    assert_eq!(
        nl.iter().filter(|l| l.starts_with("SFD")).count(),
        2,
        "{nl:?}"
    );
    assert!(nl.iter().any(|l| l.contains("casing")), "{nl:?}");
    // The FE summary keeps every field it had, and names its form.
    let fe = json(&["check", &example("friswell_5_9_1.toml"), "--json"]);
    for key in [
        "name",
        "shaft_elements",
        "shaft_nodes",
        "support_nodes",
        "disks",
        "point_masses",
        "bearings",
        "dofs",
        "length_m",
        "total_mass_kg",
    ] {
        assert!(fe.get(key).is_some(), "check --json lost '{key}': {fe}");
    }
    assert_eq!(fe["form"], "finite-element rotor");
    // An FE rotor with an SFD and a drive lists both.
    let text = std::fs::read_to_string(example("friswell_5_9_1.toml")).unwrap()
        + "\n[[sfd]]\nnode = 1\nR = 0.05\nL = 0.02\nc = 2e-4\nmu = 0.01\ntag = \"damper\"\n\
           \n[[drive]]\nnode = 0\nstiffness = 1e5\ndamping = 200\ntag = \"motor\"\n";
    let s = json(&["check", &temp_model("fe_sfd.toml", &text), "--json"]);
    assert_eq!(s["drives"][0], "motor", "{s}");
    assert!(
        s["nonlinear_elements"][0]
            .as_str()
            .unwrap()
            .contains("damper"),
        "{s}"
    );
}
