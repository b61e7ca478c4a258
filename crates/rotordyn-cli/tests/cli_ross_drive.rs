//! Run-ups on a ROSS file (issue 15): a ROSS file cannot name a drive, so `rotordyn
//! transient` takes one on the command line (`--drive NODE:K:C`) or switches torsion off.

mod common;
use common::{repo, run};

fn ross_model() -> String {
    repo()
        .join("tests/data/ross/friswell_5_9_1.toml")
        .display()
        .to_string()
}

fn run_up(extra: &[&str]) -> std::process::Output {
    let m = ross_model();
    let mut args = vec![
        "transient",
        m.as_str(),
        "--run-up",
        "500:1000",
        "--duration",
        "0.02",
        "--json",
    ];
    args.extend_from_slice(extra);
    run(&args)
}

#[test]
fn ross_run_up_needs_a_drive_and_takes_it_from_the_command_line() {
    let o = run_up(&[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "a free-twist run-up ran");
    assert!(err.contains("--drive NODE:K:C"), "{err}");
    for extra in [&["--drive", "0:1e5:200"][..], &["--no-torsion"][..]] {
        let o = run_up(extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{extra:?}: {err}");
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
        assert!(v.is_object(), "{v}");
    }
}

#[test]
fn bad_drive_options_say_what_is_wrong() {
    for (extra, needle) in [
        (&["--drive", "0:-1"][..], "K > 0"),
        (&["--drive", "x:1e5"][..], "NODE:K[:C]"),
        (&["--drive", "0:1e5:-3"][..], "C ≥ 0"),
        (&["--drive", "99:1e5"][..], "drive"),
    ] {
        let o = run_up(extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{extra:?} ran");
        assert!(
            err.contains(needle) && !err.contains("panicked"),
            "{extra:?}: '{needle}' not in {err}"
        );
    }
}
