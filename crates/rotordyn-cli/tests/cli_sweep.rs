//! `rotordyn sweep` and `rotordyn merge`: per-speed classification, files written per point,
//! and resume and shard/merge giving the same files as one uninterrupted run.

mod common;
use common::{friswell_damped_text, json, run};

use std::path::{Path, PathBuf};

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The damped Friswell rotor (1 kN·s/m on both bearings, both directions) with an SFD at
/// node 1: a nonlinear rotor whose unbalance response settles within 400 revolutions (its
/// least-damped mode decays by far more than the 1e-4 repeat tolerance by then).
fn model(dir: &Path) -> String {
    let text = friswell_damped_text(1e3).replace("cxx = 1e3", "cxx = 1e3\ncyy = 1e3")
        + "\n[[sfd]]\nnode = 1\nR = 0.05\nL = 0.02\nc = 2e-4\nmu = 0.01\ntag = \"SFD\"\n";
    let p = dir.join("rotor.toml");
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

const ARGS: &[&str] = &[
    "--speeds",
    "1000:2500:4",
    "--unbalance",
    "3:1e-4:0",
    "--nodes",
    "3",
    "--discard-revs",
    "100",
    "--revs",
    "24",
    "--chunk",
    "2",
    "--no-lyapunov",
];

fn sweep(model: &str, extra: &[&str]) -> std::process::Output {
    let mut a = vec!["sweep", model];
    a.extend_from_slice(ARGS);
    a.extend_from_slice(extra);
    run(&a)
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = ["sweep.csv", "bifurcation.csv", "bifurcation_node3.svg"]
        .iter()
        .map(|n| (n.to_string(), std::fs::read(dir.join(n)).expect(n)))
        .collect();
    v.sort();
    v
}

#[test]
fn an_unbalanced_damped_rotor_settles_on_a_period_1_orbit_at_every_speed() {
    let d = temp_dir("period1");
    let m = model(&d);
    let mut a = vec!["sweep", m.as_str()];
    a.extend_from_slice(ARGS);
    a.push("--json");
    let j = json(&a);
    let points = j["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    for p in points {
        // Synchronous response of a well-damped rotor: the Poincaré samples repeat.
        assert_eq!(p["classification"], "period-1", "{p}");
        let r = p["radius_max_m"][0].as_f64().unwrap();
        assert!(r > 1e-7 && r < 1e-3, "{p}");
    }
}

#[test]
fn resume_and_shards_give_the_files_of_one_uninterrupted_run() {
    let d = temp_dir("whole");
    let m = model(&d);
    let whole = d.join("whole");
    let o = sweep(&m, &["--out", whole.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let reference = files(&whole);

    // An interrupted run: drop two finished points, resume.
    let resumed = d.join("resumed");
    std::fs::create_dir_all(resumed.join("points")).unwrap();
    for e in std::fs::read_dir(whole.join("points")).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        if name != "up_00001.json" && name != "up_00003.json" {
            std::fs::copy(e.path(), resumed.join("points").join(&name)).unwrap();
        }
    }
    let o = sweep(&m, &["--out", resumed.to_str().unwrap(), "--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(files(&resumed) == reference, "resume changed the results");

    // Two shards into one directory, then merge.
    let sharded = d.join("sharded");
    for s in ["1/2", "2/2"] {
        let o = sweep(
            &m,
            &["--out", sharded.to_str().unwrap(), "--shard", s, "--resume"],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let o = run(&["merge", sharded.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        files(&sharded),
        reference,
        "shard/merge changed the results"
    );

    // A second run into a used directory without --resume is refused.
    let o = sweep(&m, &["--out", whole.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--resume"));
}
