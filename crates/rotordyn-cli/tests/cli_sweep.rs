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

#[test]
fn waterfall_of_a_linear_rotor_peaks_at_1x_with_the_unbalance_response() {
    // The damped Friswell rotor without the SFD: linear, so its steady response is the
    // synchronous one of `rotordyn unbalance`.
    let d = temp_dir("waterfall");
    let p = d.join("linear.toml");
    std::fs::write(
        &p,
        friswell_damped_text(1e3).replace("cxx = 1e3", "cxx = 1e3\ncyy = 1e3"),
    )
    .unwrap();
    let m = p.display().to_string();
    let out = d.join("out");
    let o = out.display().to_string();
    let speeds = "1000:2500:4";
    let j = json(&[
        "sweep",
        &m,
        "--speeds",
        speeds,
        "--unbalance",
        "3:1e-4:0",
        "--nodes",
        "3",
        "--discard-revs",
        "400",
        "--revs",
        "24",
        "--no-lyapunov",
        "--rtol",
        "1e-9",
        "--atol",
        "1e-14",
        "--out",
        &o,
        "--json",
    ]);
    let u = json(&[
        "unbalance",
        &m,
        "--speeds",
        speeds,
        "--unbalance",
        "3:1e-4:0",
        "--probe",
        "3",
        "--probe",
        "3:90",
        "--json",
    ]);
    let amp = |i: usize| -> Vec<f64> {
        u["probes"][i]["amplitude_m_0pk"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let (ux, uy) = (amp(0), amp(1));
    // waterfall.csv: per speed and DOF the largest bin above DC is the 1× bin (order 1:
    // 24 revolutions, so bin 24), with the synchronous amplitude. The window is a whole
    // number of revolutions and the response is periodic, so the rectangular window does
    // not leak: the difference is what is left of the transient after 400 revolutions and
    // the integrator's error (rtol 1e-9, global error a few 1e-9), bounded by 1e-6 of the
    // amplitude.
    let csv = std::fs::read_to_string(out.join("waterfall.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "direction,speed_rad_s,speed_rpm,node,dof,order,frequency_hz,amplitude_0pk_m"
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    let points = j["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    for (i, pt) in points.iter().enumerate() {
        let rpm = pt["speed_rpm"].as_f64().unwrap();
        for (dof, want) in [("x", ux[i]), ("y", uy[i])] {
            let bins: Vec<(f64, f64, f64)> = rows
                .iter()
                .filter(|r| {
                    (r[2].parse::<f64>().unwrap() - rpm).abs() < 1e-9 && r[3] == "3" && r[4] == dof
                })
                .map(|r| {
                    (
                        r[5].parse().unwrap(),
                        r[6].parse().unwrap(),
                        r[7].parse().unwrap(),
                    )
                })
                .collect();
            assert_eq!(bins.len(), 8 * 24 + 1, "bins up to order 8");
            let (order, f, a) = bins
                .iter()
                .skip(1)
                .copied()
                .max_by(|x, y| x.2.total_cmp(&y.2))
                .unwrap();
            let err = (a - want).abs() / want;
            eprintln!("{rpm} rpm {dof}: peak at order {order} ({f:.3} Hz) {a:.6e} m, unbalance {want:.6e} m: {err:.1e}");
            assert!((order - 1.0).abs() < 1e-12 && (f - rpm / 60.0).abs() < 1e-9 * f);
            assert!(err < 1e-6, "{rpm} rpm {dof}: {a} vs {want}");
            // No 2×: a linear rotor under unbalance answers at 1× only.
            let two = bins.iter().find(|b| (b.0 - 2.0).abs() < 1e-12).unwrap().2;
            assert!(two < 1e-5 * a, "{two}");
        }
        // The JSON summary carries the same 1× amplitudes.
        let ord = &pt["orders"][0];
        assert_eq!(ord["order"][1], 1.0);
        let jx = ord["x_0pk_m"][1].as_f64().unwrap();
        assert!((jx - ux[i]).abs() < 1e-6 * ux[i]);
    }
    for f in ["waterfall_node3_x.svg", "waterfall_node3_y.svg"] {
        let svg = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(svg.starts_with("<svg") || svg.contains("<svg"), "{f}");
        assert!(svg.contains("1×") && svg.contains("2×"), "{f}: order lines");
    }
    // A harmonic force at an order of the speed, as for `hb`; bad values name the option.
    let bad = run(&["sweep", &m, "--speeds", speeds, "--force", "3:q:1"]);
    assert!(!bad.status.success());
    let e = String::from_utf8_lossy(&bad.stderr);
    assert!(e.contains("--force '3:q:1'") && e.contains("DOF"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}
