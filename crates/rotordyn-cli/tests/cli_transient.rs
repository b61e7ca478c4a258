//! End-to-end tests of `rotordyn transient`: the steady response of the damped Friswell rotor
//! against the linear unbalance response, output files, run-up waterfall and error exits.

use std::path::PathBuf;

use serde_json::Value;

mod common;
use common::run;

#[track_caller]
fn ok(args: &[&str]) -> String {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "rotordyn {args:?} failed: {stderr}");
    String::from_utf8(o.stdout).unwrap()
}

#[track_caller]
fn json(args: &[&str]) -> Value {
    serde_json::from_str(&ok(args)).expect("JSON on stdout")
}

#[track_caller]
fn fails(args: &[&str], needle: &str) {
    let o = run(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "rotordyn {args:?} succeeded");
    assert!(
        o.status.code().is_some() && !stderr.contains("panicked"),
        "{stderr}"
    );
    assert!(
        stderr.contains(needle),
        "{args:?}: '{needle}' not in: {stderr}"
    );
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "rotordyn-cli-transient-{}-{tag}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `rotordyn example friswell` with 2e4 N·s/m of damping added to both bearings, so that the
/// start-up transient dies out within the run (the example itself is undamped).
fn damped_model(dir: &std::path::Path) -> String {
    let path = dir.join("friswell_damped.toml");
    let p = path.display().to_string();
    ok(&["example", "friswell", "-o", &p]);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut n = 0;
    let damped: String = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("kxx") {
                n += 1;
                format!("{l}\ncxx = 2e4")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    assert_eq!(n, 2, "the example has two bearings");
    std::fs::write(&path, damped).unwrap();
    p
}

#[test]
fn steady_response_equals_the_linear_unbalance_response() {
    let dir = temp_dir("steady");
    let m = damped_model(&dir);
    let out = dir.join("out");
    let o = out.display().to_string();
    let t = json(&[
        "transient",
        &m,
        "--speed",
        "4000rpm",
        "--revs",
        "100",
        "--unbalance",
        "2:1e-4:30",
        "--nodes",
        "2,4",
        "--json",
        "--out",
        &o,
        "--binary",
    ]);
    let u = json(&[
        "unbalance",
        &m,
        "--speeds",
        "4000:4000:1",
        "--unbalance",
        "2:1e-4:30",
        "--probe",
        "2",
        "--probe",
        "4",
        "--json",
    ]);
    for key in [
        "method",
        "speed",
        "stats",
        "steady_from_s",
        "channels",
        "elapsed_s",
    ] {
        assert!(t.get(key).is_some(), "JSON key {key} missing");
    }
    assert_eq!(t["method"], "dopri5");
    assert!(t["stats"]["steps"].as_u64().unwrap() > 1000);
    // Default window: the second half of the 100 revolutions.
    assert!((t["steady_revolutions"].as_f64().unwrap() - 50.0).abs() < 1e-9);
    let f_run = 4000.0 / 60.0;
    for (c, p) in t["channels"]
        .as_array()
        .unwrap()
        .iter()
        .zip(u["probes"].as_array().unwrap())
    {
        let lin = p["amplitude_m_0pk"][0].as_f64().unwrap();
        let phase = p["phase_deg"][0].as_f64().unwrap();
        for dir in ["x", "y"] {
            let a = &c[dir];
            let rel = |v: &Value| v.as_f64().unwrap() / lin - 1.0;
            // The 1× line is bin-centred (50 whole revolutions), so the Hann spectrum reads it
            // exactly; what is left is the integration error (rtol 1e-6; measured 2e-10) and
            // the leakage of the decayed start-up transient (< 1e-8): 1e-5.
            let d = &a["dominant"][0];
            assert!((d["frequency_hz"].as_f64().unwrap() / f_run - 1.0).abs() < 1e-9);
            assert!((d["order"].as_f64().unwrap() - 1.0).abs() < 1e-9);
            assert!(rel(&d["amplitude_m_0pk"]).abs() < 1e-5, "{dir} {d}");
            // The least-squares 1× fit also sees the residual transient (measured 3e-7): 1e-5.
            assert!(rel(&a["synchronous_m_0pk"]).abs() < 1e-5, "{dir} {a}");
            // Peak statistics ((max − min)/2 with the extremes refined between samples, 4e-6)
            // also see what is left of the start-up free vibration after 50 revolutions: the
            // slowest mode (~87 rad/s) has decayed to a few 1e-5 of the steady orbit with this
            // damping (measured 6e-5): 5e-4.
            assert!(rel(&a["amplitude_m_0pk"]).abs() < 5e-4, "{dir} {a}");
            assert!(
                (a["amplitude_m_pkpk"].as_f64().unwrap()
                    / (2.0 * a["amplitude_m_0pk"].as_f64().unwrap())
                    - 1.0)
                    .abs()
                    < 1e-12
            );
        }
        // x ∝ cos(η + phase), the linear response's phase convention; y lags x by 90°
        // (forward circular orbit on isotropic bearings).
        let px = c["x"]["synchronous_phase_deg"].as_f64().unwrap();
        let py = c["y"]["synchronous_phase_deg"].as_f64().unwrap();
        let wrap = |d: f64| (d + 540.0).rem_euclid(360.0) - 180.0;
        assert!(wrap(px - phase).abs() < 1e-3, "{px} vs {phase}");
        assert!(wrap(py - px + 90.0).abs() < 1e-3, "{py} vs {px}");
        // Synchronous orbit: the once-per-revolution samples collapse to one point.
        assert_eq!(c["poincare_period"], 1);
    }
    for f in [
        "time_histories.csv",
        "time_histories.bin",
        "spectra.csv",
        "poincare.csv",
        "orbit_node_2.svg",
        "orbit_node_4.svg",
        "spectrum_node_2.svg",
        "poincare_node_4.svg",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let samples = t["samples"].as_u64().unwrap() as usize;
    assert_eq!(
        samples,
        100 * 64 + 1,
        "64 samples per revolution, both ends"
    );
    let csv = std::fs::read_to_string(out.join("time_histories.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("time_s,angle_rad,speed_rad_s,node_2_x_m,node_2_y_m"),
        "{header}"
    );
    assert_eq!(csv.lines().count(), samples + 1);
    // The binary file: magic, column count, row count, then names and little-endian f64 rows.
    let bin = std::fs::read(out.join("time_histories.bin")).unwrap();
    assert_eq!(&bin[..8], b"RDYNTH01");
    let nc = u32::from_le_bytes(bin[8..12].try_into().unwrap()) as usize;
    let nr = u64::from_le_bytes(bin[12..20].try_into().unwrap()) as usize;
    assert_eq!((nc, nr), (header.split(',').count(), samples));
    let names_len: usize = header.split(',').map(|h| 4 + h.len()).sum();
    assert_eq!(bin.len(), 20 + names_len + 8 * nc * nr);
    let last = 20 + names_len + 8 * nc * (nr - 1);
    let t_end = f64::from_le_bytes(bin[last..last + 8].try_into().unwrap());
    assert!((t_end - 100.0 * 60.0 / 4000.0).abs() < 1e-12);
    // The library's reader returns the CSV's columns and values (CSV prints shortest
    // round-trip decimals, so the values agree exactly).
    let (names, rows) = rotordyn::output::transient_out::read_time_histories_binary(
        &out.join("time_histories.bin"),
    )
    .unwrap();
    assert_eq!(names.join(","), header);
    let last_csv: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(rows.last().unwrap(), &last_csv);
    let spec = std::fs::read_to_string(out.join("spectrum_node_2.svg")).unwrap();
    assert!(spec.starts_with("<svg") && spec.contains("0-peak") && spec.contains("1×"));
    let orbit = std::fs::read_to_string(out.join("orbit_node_2.svg")).unwrap();
    assert!(orbit.contains("steady window") && orbit.contains("once per revolution"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_up_writes_a_waterfall_and_a_table() {
    let dir = temp_dir("runup");
    let m = damped_model(&dir);
    // Torsion is on, so the run-up needs the motor coupling to the shaft.
    let drive = "\n[[drive]]\nnode = 0\nstiffness = 1e5\ndamping = 200.0\n";
    std::fs::write(&m, std::fs::read_to_string(&m).unwrap() + drive).unwrap();
    let out = dir.join("out");
    let o = out.display().to_string();
    let text = ok(&[
        "transient",
        &m,
        "--run-up",
        "500:4000rpm",
        "--duration",
        "1.5s",
        "--unbalance",
        "2:1e-4:0",
        "--nodes",
        "2",
        "--out",
        &o,
    ]);
    assert!(text.contains("x 0-pk") && text.contains("y pk-pk") && text.contains("order"));
    assert!(text.contains("run-up 500.0 → 4000.0 rpm"));
    let w = std::fs::read_to_string(out.join("waterfall_node_2.svg")).expect("waterfall");
    assert!(w.starts_with("<svg") && w.contains(">1×</text>") && w.contains(">2×</text>"));
    assert!(w.contains("0-peak") && w.matches("<polyline").count() > 30);
    // The tracked 1× response: peaks in the table, a Bode plot and one CSV row per window.
    assert!(text.contains("Tracked 1× response") && text.contains("1× pk-pk m"));
    let b = std::fs::read_to_string(out.join("tracked_bode_node_2.svg")).expect("bode");
    assert!(b.starts_with("<svg") && b.contains("phase lag") && b.contains("0-peak"));
    let csv = std::fs::read_to_string(out.join("order_track_node_2.csv")).expect("track");
    assert!(csv.starts_with("speed_rpm,speed_rad_s,x_1x_m_0pk"));
    assert!(
        csv.lines().count() > 20,
        "{} windows",
        csv.lines().count() - 1
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_fail_cleanly() {
    let dir = temp_dir("bad");
    let m = damped_model(&dir);
    let base = ["transient", m.as_str()];
    let with = |extra: &[&'static str]| -> Vec<String> {
        base.iter()
            .map(|s| s.to_string())
            .chain(extra.iter().map(|s| s.to_string()))
            .collect()
    };
    let cases: Vec<(Vec<String>, &str)> = vec![
        (with(&["--revs", "10"]), "--speed SPEED or --run-up"),
        (with(&["--speed", "4000"]), "--duration SECONDS or --revs N"),
        (with(&["--speed", "fast", "--revs", "10"]), "speed 'fast'"),
        (with(&["--speed", "0", "--revs", "10"]), "speed > 0"),
        (
            with(&["--speed", "4000", "--duration", "0s"]),
            "positive time",
        ),
        (
            with(&["--run-up", "100:4000", "--revs", "10"]),
            "--revs needs a constant --speed",
        ),
        (with(&["--run-up", "4000", "--duration", "1"]), "FROM:TO"),
        (
            with(&["--run-up", "500:4000", "--duration", "0.1"]),
            "add a [[drive]]",
        ),
        (
            with(&["--speed", "4000", "--revs", "10", "--method", "euler"]),
            "expected auto, dopri, hht or sdirk",
        ),
        (
            with(&["--speed", "4000", "--revs", "10", "--rtol", "0"]),
            "--rtol",
        ),
        (
            with(&["--speed", "4000", "--revs", "10", "--unbalance", "2:x"]),
            "MAGNITUDE 'x' is not a finite number",
        ),
        (
            with(&[
                "--speed",
                "4000",
                "--revs",
                "10",
                "--unbalance",
                "99:1e-4:0",
            ]),
            "node 99",
        ),
        (
            with(&["--speed", "4000", "--revs", "10", "--nodes", "42"]),
            "node 42",
        ),
        (
            with(&["--speed", "4000", "--revs", "10", "--discard-revs", "50"]),
            "--discard-revs",
        ),
        (
            with(&[
                "--speed", "4000", "--revs", "10", "--method", "hht", "--alpha", "-0.5",
            ]),
            "[−1/3, 0]",
        ),
    ];
    for (args, needle) in cases {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        fails(&a, needle);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_friction_torque_on_a_free_twist_is_warned_about() {
    // A rub with Coulomb friction on node 2 (its torque acts on rz by default) of a rotor with
    // torsion and no drive: the run goes on but says, on stderr and in the JSON, that the
    // rotor's twist is free; with a [[drive]] there is no warning.
    let dir = temp_dir("free-twist");
    let m = damped_model(&dir);
    let rub = "\n[[rub]]\nnode = 2\nclearance = 1e-6\nstiffness = 1e7\nfriction = 0.2\n\
               radius = 0.025\n";
    std::fs::write(&m, std::fs::read_to_string(&m).unwrap() + rub).unwrap();
    let args = [
        "transient",
        &m,
        "--speed",
        "3000",
        "--revs",
        "5",
        "--unbalance",
        "2:1e-4:0",
        "--json",
    ];
    let out = run(&args);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning:") && err.contains("[[drive]]"),
        "{err}"
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let w = v["warnings"].as_array().unwrap();
    assert!(
        w.len() == 1 && w[0].as_str().unwrap().contains("rub 0"),
        "{w:?}"
    );
    let drive = "\n[[drive]]\nnode = 0\nstiffness = 1e5\n";
    std::fs::write(&m, std::fs::read_to_string(&m).unwrap() + drive).unwrap();
    let out = run(&args);
    assert!(out.status.success());
    assert!(!String::from_utf8_lossy(&out.stderr).contains("warning"));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["warnings"].as_array().unwrap().is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}
