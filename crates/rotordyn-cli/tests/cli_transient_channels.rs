//! `rotordyn transient --channel NODE:DOF --element-forces`: single-DOF channels and the
//! forces of nonlinear elements (the SFD's transmitted force) as time histories, spectra and a
//! peak/RMS table.

use std::path::PathBuf;

mod common;
use common::{json, repo, run};

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "rotordyn-cli-channels-{}-{tag}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (head, rows)
}

#[test]
fn transient_element_forces_give_the_sfd_transmitted_force_and_dof_channels() {
    let m = repo().join("examples/sfd_rotor.toml").display().to_string();
    let dir = temp_dir("sfd");
    let d = dir.display().to_string();
    let args = [
        "transient",
        &m,
        "--speed",
        "3000rpm",
        "--revs",
        "30",
        "--unbalance",
        "3:2e-4",
        "--nodes",
        "3,6",
        "--channel",
        "6:ry,3:rx",
        "--element-forces",
        "--json",
        "--out",
        &d,
    ];
    let v = json(&args);
    let sig = v["signals"]
        .as_array()
        .expect("signals in the JSON summary");
    let labels: Vec<&str> = sig.iter().map(|s| s["label"].as_str().unwrap()).collect();
    for l in [
        "node 6 ry",
        "node 3 rx",
        "SFD (node 6) film_F",
        "SFD (node 6) transmitted_F",
        "SFD (node 6) transmitted_Fx",
    ] {
        assert!(labels.contains(&l), "{l} not in {labels:?}");
    }
    let tf = sig
        .iter()
        .find(|s| s["label"] == "SFD (node 6) transmitted_F")
        .unwrap();
    for key in [
        "mean",
        "max",
        "peak_abs",
        "amplitude_0pk",
        "rms",
        "rms_ac",
        "dominant",
    ] {
        assert!(tf.get(key).is_some(), "missing {key}");
    }
    assert_eq!(tf["unit"], "N");
    let peak = tf["peak_abs"].as_f64().unwrap();
    assert!(peak > 0.0 && peak.is_finite());
    // Time histories: transmitted = −film + k x (centring spring 2e6 N/m, no centring
    // damping, no housing contact at this orbit), with x from the recorded node 6 column.
    let (sh, srows) = csv(&dir.join("signals.csv"));
    let (th, trows) = csv(&dir.join("time_histories.csv"));
    let col = |h: &[String], name: &str| {
        h.iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("{name} not in {h:?}"))
    };
    let (ctx, cfx) = (
        col(&sh, "SFD_node_6_transmitted_Fx_N"),
        col(&sh, "SFD_node_6_film_Fx_N"),
    );
    let cx = col(&th, "node_6_x_m");
    let mut worst = 0.0f64;
    for (s, t) in srows.iter().zip(&trows) {
        let expect = -s[cfx] + 2e6 * t[cx];
        worst = worst.max((s[ctx] - expect).abs());
    }
    assert!(
        worst <= 1e-9 * peak.max(1.0),
        "transmitted force off by {worst} N"
    );
    // The DOF channel is the recorded coordinate.
    let cry = col(&sh, "node_6_ry_rad");
    let tcry = col(&th, "node_6_ry_rad");
    for (s, t) in srows.iter().zip(&trows) {
        assert_eq!(s[cry], t[tcry]);
    }
    assert!(dir.join("signal_spectra.csv").exists());
    // Every channel also gets a time-history and a spectrum plot, named as its CSV column,
    // with the unit on the axis.
    for stem in ["SFD_node_6_transmitted_Fx_N", "node_6_ry_rad"] {
        for kind in ["signal", "signal_spectrum"] {
            let p = dir.join(format!("{kind}_{stem}.svg"));
            let svg =
                std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            assert!(
                svg.starts_with("<svg") || svg.contains("<svg"),
                "{}",
                p.display()
            );
        }
    }
    let svg = std::fs::read_to_string(dir.join("signal_spectrum_SFD_node_6_transmitted_Fx_N.svg"))
        .unwrap();
    assert!(svg.contains("[N, 0-peak]"), "force spectrum axis in N");
    // The text table labels the zero-to-peak column.
    let args_text: Vec<&str> = args.iter().copied().filter(|a| *a != "--json").collect();
    let o = run(&args_text);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("0-pk") && text.contains("SFD (node 6) transmitted_F"),
        "{text}"
    );
    eprintln!(
        "SFD transmitted force: peak {peak:.2} N, RMS {:.2} N",
        tf["rms"].as_f64().unwrap()
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn transient_channel_errors_name_the_node_and_dof() {
    let m = repo().join("examples/sfd_rotor.toml").display().to_string();
    // The model has no torsion DOFs.
    let o = run(&[
        "transient",
        &m,
        "--speed",
        "3000rpm",
        "--revs",
        "4",
        "--channel",
        "3:rz",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("3:rz") && e.contains("rz"), "{e}");
    let o = run(&[
        "transient",
        &m,
        "--speed",
        "3000rpm",
        "--revs",
        "4",
        "--channel",
        "3:q",
    ]);
    assert!(!o.status.success());
    let f = repo()
        .join("examples/friswell_5_9_1.toml")
        .display()
        .to_string();
    let o = run(&[
        "transient",
        &f,
        "--speed",
        "3000rpm",
        "--revs",
        "4",
        "--element-forces",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("no nonlinear elements"), "{e}");
}
