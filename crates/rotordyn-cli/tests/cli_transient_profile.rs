//! `rotordyn transient --profile` (issue 15): a profile of one ramp is `--run-up` exactly; the
//! recorded speed and angle of a run-up–hold–coast-down follow the closed form; the drive rule
//! of run-ups holds; bad profiles are refused naming the segment.

mod common;

use std::path::PathBuf;

use common::{json, model, run};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-profile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The Friswell model with a drive (torsion is on, so varying speeds need one).
fn driven_model() -> String {
    let d = scratch("model");
    let p = d.join("driven.toml");
    let drive = "\n[[drive]]\nnode = 0\nstiffness = 1e5\ndamping = 200.0\n";
    std::fs::write(&p, std::fs::read_to_string(model()).unwrap() + drive).unwrap();
    p.display().to_string()
}

#[test]
fn a_profile_of_one_ramp_is_the_run_up() {
    let m = driven_model();
    let (a, b) = (scratch("ramp"), scratch("runup"));
    let common = ["--unbalance", "2:1e-4", "--nodes", "2", "--json"];
    let mut pa = vec![
        "transient",
        m.as_str(),
        "--profile",
        "300:1500rpm@0.4s",
        "--out",
    ];
    let sa = a.display().to_string();
    pa.push(&sa);
    pa.extend_from_slice(&common);
    let mut pb = vec![
        "transient",
        m.as_str(),
        "--run-up",
        "300:1500rpm",
        "--duration",
        "0.4s",
        "--out",
    ];
    let sb = b.display().to_string();
    pb.push(&sb);
    pb.extend_from_slice(&common);
    let (mut ja, mut jb) = (json(&pa), json(&pb));
    // The same integration, sample by sample: identical files and numbers.
    for f in [
        "time_histories.csv",
        "spectra.csv",
        "order_track_node_2.csv",
    ] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs");
    }
    for j in [&mut ja, &mut jb] {
        let o = j.as_object_mut().unwrap();
        // The speed's description and the wall-clock time differ; nothing else may.
        for k in ["speed", "elapsed_s"] {
            o.remove(k);
        }
    }
    assert_eq!(ja, jb);
}

#[test]
fn run_up_hold_coast_down_follows_the_closed_form() {
    let m = driven_model();
    let d = scratch("uhd");
    let s = d.display().to_string();
    // 0 → 600 rad/s in 0.2 s, hold 0.1 s, 600 → 200 rad/s in 0.2 s (units on FROM apply to TO).
    json(&[
        "transient",
        &m,
        "--profile",
        "0rad/s:600@0.2s,hold@0.1s,200rad/s@0.2s",
        "--samples-per-rev",
        "16",
        "--json",
        "--out",
        &s,
    ]);
    let text = std::fs::read_to_string(d.join("time_histories.csv")).unwrap();
    let mut n = 0;
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .take(3)
            .map(|c| c.parse().unwrap())
            .collect();
        let (t, eta, w) = (v[0], v[1], v[2]);
        let (we, ee) = if t <= 0.2 {
            (3000.0 * t, 1500.0 * t * t)
        } else if t <= 0.3 {
            (600.0, 60.0 + 600.0 * (t - 0.2))
        } else {
            let s = t - 0.3;
            (600.0 - 2000.0 * s, 120.0 + 600.0 * s - 1000.0 * s * s)
        };
        // CSV cells carry 10 significant digits or more: 1e-8 relative.
        assert!(
            (w - we).abs() <= 1e-8 * we.max(1.0),
            "speed at {t}: {w} vs {we}"
        );
        assert!(
            (eta - ee).abs() <= 1e-8 * ee.max(1.0),
            "angle at {t}: {eta} vs {ee}"
        );
        n += 1;
    }
    assert!(n > 100, "{n} rows");
}

#[test]
fn a_profile_with_a_ramp_needs_a_drive_and_one_of_holds_does_not() {
    let out = run(&[
        "transient",
        &model(),
        "--profile",
        "0:3000rpm@0.1s,hold@0.1s",
    ]);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("[[drive]]") && e.contains("--no-torsion"), "{e}");
    // Holds only: a constant speed, no drive needed.
    let v = json(&[
        "transient",
        &model(),
        "--profile",
        "3000rpm@0.02s,hold@0.02s",
        "--json",
    ]);
    assert!(v["speed"]["Piecewise"].is_array(), "{}", v["speed"]);
}

#[test]
fn bad_profiles_are_refused_naming_the_segment() {
    for (p, want) in [
        ("hold@1s", "segment 1 'hold@1s'"),
        ("0:3000rpm@1s,2000:1000rpm@1s", "segment 2"),
        ("0:3000rpm", "FROM:TO@TIME"),
        ("0:3000rpm@-1s", "positive time"),
        ("0:3000rpm@1s,abc@1s", "segment 2 'abc@1s'"),
        ("0:1e300@1s", "segment 1"),
    ] {
        let out = run(&["transient", &model(), "--profile", p, "--no-torsion"]);
        assert!(!out.status.success(), "{p} accepted");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(e.contains("--profile") && e.contains(want), "{p}: {e}");
    }
}
