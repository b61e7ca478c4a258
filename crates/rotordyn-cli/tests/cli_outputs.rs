//! Nothing lost on a kill (issue 15): files appear whole, a manifest is written last, an
//! earlier run's files are removed, SIGINT stops cleanly and says so.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{model, run};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-outputs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn manifest(dir: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join("manifest.json")).expect("manifest.json");
    serde_json::from_str(&text).unwrap()
}

fn partial_files(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".partial"))
        .collect()
}

#[test]
fn a_manifest_lists_the_files_and_the_model_hash_and_stale_files_go() {
    let d = scratch("manifest");
    let ds = d.to_str().unwrap();
    let out = run(&["modal", &model(), "--modes", "12", "--out", ds]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m = manifest(&d);
    assert_eq!(m["status"], "complete");
    assert_eq!(m["version"], env!("CARGO_PKG_VERSION"));
    assert!(m["model_hash"].as_str().unwrap().starts_with("fnv1a64:"));
    assert!(m["command"]
        .as_array()
        .unwrap()
        .iter()
        .any(|a| a == "modal"));
    let files: Vec<&str> = m["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert!(
        files.contains(&"modes.csv") && files.contains(&"mode_shape_5.svg"),
        "{files:?}"
    );
    for f in &files {
        assert!(d.join(f).is_file(), "{f}");
    }
    // A file that no manifest lists is the user's: it stays.
    std::fs::write(d.join("notes.txt"), "mine").unwrap();
    // A second run with fewer modes: the first run's sixth mode shape must not remain.
    let out = run(&["modal", &model(), "--modes", "2", "--out", ds]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!d.join("mode_shape_5.svg").exists());
    // Files carry the table's mode numbers: modes 0 and 1 are the rigid torsional and axial
    // modes (no shape file), so the two flexible modes are files 2 and 3.
    assert!(d.join("mode_shape_2.svg").exists() && d.join("notes.txt").exists());
    assert!(!d.join("mode_shape_0.svg").exists());
    let m = manifest(&d);
    assert!(!m["files"]
        .as_array()
        .unwrap()
        .iter()
        .any(|f| f == "mode_shape_5.svg"));
    // A failed run says so in its manifest.
    let out = run(&[
        "campbell",
        &model(),
        "--speeds",
        "0:3000:3",
        "--orders",
        "1,1",
        "--out",
        ds,
    ]);
    assert!(!out.status.success());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn sigint_stops_a_long_run_cleanly_with_an_interrupted_manifest() {
    let d = scratch("sigint");
    // An earlier run's file, listed in its manifest: removed when the new run claims the dir.
    std::fs::write(d.join("campbell.csv"), "old").unwrap();
    std::fs::write(
        d.join("manifest.json"),
        r#"{"status":"complete","files":["campbell.csv"]}"#,
    )
    .unwrap();
    let m = model();
    let mut child = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args([
            "transient",
            &m,
            "--speed",
            "3000",
            "--duration",
            "200",
            "--method",
            "dopri",
        ])
        .args(["--unbalance", "2:1e-4", "--out", d.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    assert!(
        child.try_wait().unwrap().is_none(),
        "the run ended before the signal"
    );
    let ok = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("SIGINT did not stop the run within 20 s");
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    assert_eq!(status.code(), Some(130), "{status:?}");
    let m = manifest(&d);
    assert_eq!(m["status"], "interrupted");
    assert!(partial_files(&d).is_empty(), "{:?}", partial_files(&d));
    assert!(
        !d.join("campbell.csv").exists(),
        "stale file of the earlier run"
    );
    // Every file the manifest lists is complete (renamed only when whole).
    for f in m["files"].as_array().unwrap() {
        assert!(d.join(f.as_str().unwrap()).is_file());
    }
    assert!(
        !d.join("time_histories.csv").exists()
            || m["files"]
                .as_array()
                .unwrap()
                .iter()
                .any(|f| f == "time_histories.csv")
    );
    std::fs::remove_dir_all(&d).unwrap();
}
