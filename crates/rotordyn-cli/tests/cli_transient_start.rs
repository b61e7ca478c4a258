//! Start states of `rotordyn transient` (issues 12 and 15): a run continued from its
//! `final_state.json` equals one uninterrupted run; a run started on the harmonic-balance
//! orbit stays on it; bad state files and misplaced `--from-hb` are refused clearly.

mod common;

use std::path::{Path, PathBuf};

use common::{json, repo, run};

fn sfd() -> String {
    repo().join("examples/sfd_rotor.toml").display().to_string()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rotordyn-start-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Header and rows of a time-history CSV.
fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

/// The SFD rotor under its unbalance and gravity at 420 rad/s with a harmonic force at a
/// frequency that is no multiple of the speed, so a continued run is right only if it picks
/// up both the rotor angle and the clock of the first.
fn sfd_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "transient",
        "--speed",
        "420rad/s",
        "--unbalance",
        "3:2e-4:30",
        "--gravity",
        "--force",
        "3:x:20:37hz",
        "--rtol",
        "1e-9",
        "--atol",
        "1e-13",
        "--json",
    ];
    v.extend_from_slice(extra);
    v
}

#[test]
fn a_run_continued_from_its_final_state_equals_one_uninterrupted_run() {
    let m = sfd();
    let (whole, first, second) = (scratch("whole"), scratch("first"), scratch("second"));
    let w = whole.display().to_string();
    let f = first.display().to_string();
    let s = second.display().to_string();
    // 0.2 s is not a whole number of revolutions: the second run starts at a rotor angle
    // that is not a multiple of 2π and at t = 0.1 s of the force's clock.
    let mut a = sfd_args(&["--duration", "0.2", "--out", &w]);
    a.insert(1, &m);
    json(&a);
    let mut b = sfd_args(&["--duration", "0.1", "--out", &f]);
    b.insert(1, &m);
    json(&b);
    let state = first.join("final_state.json").display().to_string();
    let mut c = sfd_args(&["--duration", "0.1", "--out", &s, "--initial", &state]);
    c.insert(1, &m);
    let cont = json(&c);
    assert_eq!(cont["start"]["kind"], "state_file");

    let (head, rows_a) = csv(&whole.join("time_histories.csv"));
    let (head_c, rows_c) = csv(&second.join("time_histories.csv"));
    assert_eq!(head, head_c);
    let (_, rows_b) = csv(&first.join("time_histories.csv"));
    let t1 = rows_b.last().unwrap()[0];
    // Output times of both runs lie on one grid: the continued run's row k is the whole
    // run's row k + (rows of the first run − 1).
    let off = rows_b.len() - 1;
    let is_vel = |j: usize| head[j].contains("_vel_");
    let size = |vel: bool| {
        rows_a
            .iter()
            .flat_map(|r| {
                (3..r.len())
                    .filter(move |&j| is_vel(j) == vel)
                    .map(move |j| r[j].abs())
            })
            .fold(0.0f64, f64::max)
    };
    let (sq, sv) = (size(false), size(true));
    let mut worst = 0.0f64;
    for (k, rc) in rows_c.iter().enumerate() {
        let ra = &rows_a[k + off];
        assert!(
            (rc[0] + t1 - ra[0]).abs() < 1e-12,
            "time {} + {t1} vs {}",
            rc[0],
            ra[0]
        );
        // The rotor angle continues (the same closed form, offset by the first run's end).
        assert!((rc[1] - ra[1]).abs() < 1e-9, "angle {} vs {}", rc[1], ra[1]);
        for j in 3..ra.len() {
            let scale = if is_vel(j) { sv } else { sq };
            worst = worst.max((rc[j] - ra[j]).abs() / scale);
        }
    }
    // Both runs control the local error to rtol 1e-9 (atol 1e-13 m against an 8e-5 m
    // motion); the restart begins a new step sequence, so the runs differ by the global
    // error of such a run (measured 1.1e-13 of the displacements, 1.4e-11 of the
    // velocities). 1e-7 leaves margin across platforms, while a lost rotor angle or clock
    // (the unbalance and the 37 Hz force out of phase) shows as an O(1) difference.
    assert!(
        worst < 1e-7,
        "continued run differs from the whole run by {worst:e} of the motion"
    );
    // And the continued run's end state is the whole run's.
    let st = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("final_state.json")).unwrap()).unwrap()
    };
    let (sa, sc) = (st(&whole), st(&second));
    // Its clock continues the first run's: it ends at t1 + its own last output time.
    let t_end = t1 + rows_c.last().unwrap()[0];
    assert!(
        (sc["time_s"].as_f64().unwrap() - t_end).abs() < 1e-12,
        "{}",
        sc["time_s"]
    );
    assert_eq!(
        sa["dofs"].as_array().unwrap().len(),
        sc["dofs"].as_array().unwrap().len()
    );
}

#[test]
fn a_run_started_on_the_harmonic_balance_orbit_stays_on_it() {
    let m = sfd();
    let base = [
        "transient",
        m.as_str(),
        "--speed",
        "420rad/s",
        "--unbalance",
        "3:2e-4:30",
        "--gravity",
        "--revs",
        "8",
        "--discard-revs",
        "0",
        "--nodes",
        "3,6",
        "--rtol",
        "1e-9",
        "--atol",
        "1e-13",
        "--json",
    ];
    let mut a = base.to_vec();
    a.push("--from-hb");
    let hb = json(&a);
    let rest = json(&base);
    assert_eq!(hb["start"]["kind"], "harmonic_balance");
    let orbits = hb["start"]["hb"]["orbits"].as_array().unwrap();
    for (i, o) in orbits.iter().enumerate() {
        let ch = &hb["channels"][i];
        let r0 = &rest["channels"][i];
        for ax in ["x", "y"] {
            let want = o[format!("{ax}_0pk_m")].as_f64().unwrap();
            let got = ch[ax]["amplitude_m_0pk"].as_f64().unwrap();
            let from_rest = r0[ax]["amplitude_m_0pk"].as_f64().unwrap();
            // Over all 8 revolutions, from the first on: the run never leaves the orbit. HB
            // with 8 harmonics and the integration at rtol 1e-9 agree to ~1e-5 relative on
            // this rotor (tests/harmonic_balance.rs: 400 revolutions to the limit cycle);
            // 1e-3 leaves margin, while a start from the static sag carries the transient
            // of the unbalance onset, tens of percent in these 8 revolutions.
            assert!(
                (got - want).abs() < 1e-3 * want,
                "node {} {ax}: from the HB orbit {got:e}, HB {want:e}",
                o["node"]
            );
            assert!(
                (from_rest - want).abs() > 0.05 * want,
                "node {} {ax}: from rest {from_rest:e} is already on the orbit {want:e}",
                o["node"]
            );
        }
    }
}

/// Runs the SFD rotor with `args` after the model and asserts failure; returns stderr.
fn fails(args: &[&str]) -> String {
    let m = sfd();
    let mut v = vec![
        "transient",
        m.as_str(),
        "--speed",
        "420rad/s",
        "--revs",
        "2",
    ];
    v.extend_from_slice(args);
    let out = run(&v);
    assert!(!out.status.success(), "{args:?} succeeded");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn bad_state_files_are_refused_naming_the_file_and_field() {
    let d = scratch("bad");
    // A state of the right model to edit.
    let m = sfd();
    let out = d.join("ok").display().to_string();
    json(&[
        "transient",
        &m,
        "--speed",
        "420rad/s",
        "--revs",
        "2",
        "--json",
        "--out",
        &out,
    ]);
    let good: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("ok/final_state.json")).unwrap())
            .unwrap();
    let write = |name: &str, v: &serde_json::Value| -> String {
        let p = d.join(name);
        std::fs::write(&p, serde_json::to_string(v).unwrap()).unwrap();
        p.display().to_string()
    };

    let e = fails(&["--initial", &d.join("missing.json").display().to_string()]);
    assert!(
        e.contains("missing.json") && e.contains("cannot read"),
        "{e}"
    );

    let p = d.join("garbage.json");
    std::fs::write(&p, "time_s = 1").unwrap();
    let e = fails(&["--initial", &p.display().to_string()]);
    assert!(
        e.contains("garbage.json") && e.contains("final_state.json"),
        "{e}"
    );

    let mut short = good.clone();
    short["dofs"].as_array_mut().unwrap().pop();
    let f = write("short.json", &short);
    let e = fails(&["--initial", &f]);
    assert!(
        e.contains("short.json") && e.contains("dofs") && e.contains("one per coordinate"),
        "{e}"
    );

    let mut renamed = good.clone();
    renamed["dofs"][1]["dof"] = "node 9 q".into();
    let f = write("renamed.json", &renamed);
    let e = fails(&["--initial", &f]);
    assert!(e.contains("dofs[1].dof") && e.contains("node 9 q"), "{e}");

    let mut big = good.clone();
    big["dofs"][2]["q"] = 5.0.into();
    let f = write("big.json", &big);
    let e = fails(&["--initial", &f]);
    assert!(
        e.contains("big.json") && e.contains("dofs[2].q") && e.contains("±1 m"),
        "{e}"
    );

    let mut fmt = good.clone();
    fmt["format"] = "other".into();
    let f = write("format.json", &fmt);
    let e = fails(&["--initial", &f]);
    assert!(
        e.contains("format") && e.contains("rotordyn-transient-state-1"),
        "{e}"
    );

    // A state of another model (the Friswell rotor has torsion and axial DOFs too).
    let fr = d.join("fr").display().to_string();
    json(&[
        "transient",
        &common::model(),
        "--speed",
        "3000",
        "--revs",
        "2",
        "--json",
        "--out",
        &fr,
    ]);
    let e = fails(&[
        "--initial",
        &d.join("fr/final_state.json").display().to_string(),
    ]);
    assert!(e.contains("another model"), "{e}");
}

#[test]
fn from_hb_is_refused_where_harmonic_balance_does_not_apply() {
    let brsb = repo().join("examples/brsb.toml").display().to_string();
    let out = run(&[
        "transient",
        &brsb,
        "--speed",
        "3000",
        "--revs",
        "2",
        "--from-hb",
    ]);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("--from-hb")
            && e.contains("lumped")
            && e.contains("periodic in the rotor angle"),
        "{e}"
    );
    let m = sfd();
    let out = run(&[
        "transient",
        &m,
        "--run-up",
        "300:400rad/s",
        "--duration",
        "0.1",
        "--from-hb",
    ]);
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("--from-hb") && e.contains("constant --speed"),
        "{e}"
    );
}

#[test]
fn a_lumped_model_under_gravity_starts_from_its_static_sag() {
    // The brsb example without its disk eccentricity: gravity is the only load, so a run
    // started in static equilibrium stays there but for the small periodic change of the
    // turning blades' weight on their bending.
    let d = scratch("lumped");
    let text = std::fs::read_to_string(repo().join("examples/brsb.toml")).unwrap();
    let text = text.replace("e = 5e-6 ", "e = 0.0 ");
    assert!(text.contains("e = 0.0 "));
    let m = d.join("brsb_e0.toml");
    std::fs::write(&m, text).unwrap();
    let m = m.display().to_string();
    let args = |out: &str| -> Vec<String> {
        [
            "transient",
            &m,
            "--speed",
            "600rpm",
            "--duration",
            "0.1",
            "--nodes",
            "1,2",
            "--discard-revs",
            "0",
            "--json",
            "--out",
            out,
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let sag_dir = d.join("sag").display().to_string();
    let a = args(&sag_dir);
    let v = json(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(v["start"]["kind"], "static_sag");
    // The same run from rest: a state file of zeros.
    let st: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("sag/final_state.json")).unwrap())
            .unwrap();
    let mut zero = st.clone();
    zero["time_s"] = 0.0.into();
    zero["angle_rad"] = 0.0.into();
    for e in zero["dofs"].as_array_mut().unwrap() {
        e["q"] = 0.0.into();
        e["v"] = 0.0.into();
    }
    let zf = d.join("zero.json");
    std::fs::write(&zf, serde_json::to_string(&zero).unwrap()).unwrap();
    let rest_dir = d.join("rest").display().to_string();
    let mut b = args(&rest_dir);
    b.extend(["--initial".to_string(), zf.display().to_string()]);
    let r = json(&b.iter().map(String::as_str).collect::<Vec<_>>());
    for (i, node) in [1, 2].iter().enumerate() {
        let (cs, cr) = (&v["channels"][i]["y"], &r["channels"][i]["y"]);
        let (ms, mr) = (
            cs["amplitude_m_0pk"].as_f64().unwrap(),
            cr["amplitude_m_0pk"].as_f64().unwrap(),
        );
        // From rest the stations drop onto the sag and ring about it (0-peak of the order
        // of the sag); from the sag they move only by what the turning blades' weight
        // changes: measured 6e-5 (station 1) and 2e-5 (disk) of the ring from rest.
        assert!(
            ms < 1e-3 * mr,
            "station {node}: from the sag {ms:e} m, from rest {mr:e} m"
        );
    }
    // The sag itself: the two equal supports kb = 1e7 N/m carry the whole weight, stations
    // (3 + 3 kg), disk (12 kg) and four tapered blades (ρ L ∫ b h, b and h linear in the
    // span), so y1 = −W g / (2 kb) by global equilibrium.
    let (b0, b1, h0, h1) = (0.012, 0.006, 0.05, 0.04);
    let area = b0 * h0 + (b0 * (h1 - h0) + h0 * (b1 - b0)) / 2.0 + (b1 - b0) * (h1 - h0) / 3.0;
    let w = 18.0 + 4.0 * 4430.0 * 0.15 * area;
    let want = -w * 9.80665 / 2e7;
    let (head, rows) = csv(&d.join("sag/time_histories.csv"));
    let col = head.iter().position(|h| h == "node_1_y_m").unwrap();
    let y1 = rows[0][col];
    // The blades' gravity bending, spin-softened at 600 rpm, shifts the supports' share of
    // the weight slightly (measured 5.9e-6 relative); 1e-4 bounds it, while a start from
    // rest (y1 = 0) or a missing blade weight (5.7 %) fails.
    assert!(
        (y1 - want).abs() < 1e-4 * want.abs(),
        "sag y1 = {y1:e} m, −W g/(2 kb) = {want:e} m"
    );
}
