//! End-to-end tests of `rotordyn modal` and `rotordyn campbell` on the bladed example (brsb):
//! JSON mode kinds and nodal diameters, the coupling rule on the example, output files; and
//! transient runs of blade rows on a finite-element rotor (gravity, unbalance).

mod common;
use common::{check_20hz_line_against_frf, friswell_damped_text, json, repo, run};

fn brsb() -> String {
    repo().join("examples/brsb.toml").display().to_string()
}

#[test]
fn modal_of_the_bladed_example_reports_blade_and_coupled_modes() {
    let v = json(&[
        "modal",
        &brsb(),
        "--speed",
        "3000",
        "--modes",
        "16",
        "--json",
    ]);
    assert_eq!(v["method"], "coleman");
    let modes = v["modes"].as_array().unwrap();
    let kinds: Vec<&str> = modes.iter().map(|m| m["kind"].as_str().unwrap()).collect();
    assert!(kinds.contains(&"blade"), "{kinds:?}");
    assert!(
        kinds.contains(&"coupled") || kinds.contains(&"lateral"),
        "{kinds:?}"
    );
    // The coupling rule on the example's four blades: 1 ND with lateral, 0 ND with torsion,
    // 2 ND with nothing.
    for m in modes {
        match m["nodal_diameter"].as_u64() {
            Some(0) => assert_eq!(m["couples_with"], "torsion"),
            Some(1) => assert_eq!(m["couples_with"], "lateral"),
            Some(2) => assert_eq!(m["couples_with"], "none"),
            Some(d) => panic!("nodal diameter {d} on four blades"),
            None => assert!(m["kind"] != "blade"),
        }
    }
    // Frequencies ascending.
    let f: Vec<f64> = modes
        .iter()
        .map(|m| m["natural_frequency_rad_s"].as_f64().unwrap())
        .collect();
    assert!(f.windows(2).all(|w| w[0] <= w[1]));
}

#[test]
fn campbell_of_the_bladed_example_writes_table_csv_and_svg() {
    let dir = std::env::temp_dir().join(format!("rotordyn-cli-bladed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.display().to_string();
    let out = run(&[
        "campbell",
        &brsb(),
        "--speeds",
        "0:6000:7",
        "--modes",
        "6",
        "--out",
        &d,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Bladed Campbell"), "{text}");
    let svg = std::fs::read_to_string(dir.join("campbell.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
    let csv = std::fs::read_to_string(dir.join("campbell.csv")).unwrap();
    // Header plus one line per speed.
    assert_eq!(csv.lines().count(), 8);
    let v = json(&[
        "campbell",
        &brsb(),
        "--speeds",
        "0:6000:7",
        "--modes",
        "6",
        "--json",
    ]);
    assert_eq!(v["modes"].as_array().unwrap().len(), 6);
    assert_eq!(v["methods"][3], "coleman");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Element names of an XML text checked for balance (every start tag closed in order, no
/// stray end tag); returns the element count. A minimal well-formedness check.
fn check_xml(text: &str) -> usize {
    let mut stack: Vec<String> = Vec::new();
    let mut count = 0;
    let mut rest = text;
    while let Some(i) = rest.find('<') {
        let after = &rest[i + 1..];
        let j = after.find('>').expect("unterminated tag");
        let tag = &after[..j];
        rest = &after[j + 1..];
        if tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().expect("end tag without start tag");
            assert_eq!(open, name.trim(), "mismatched end tag");
        } else {
            count += 1;
            let name: String = tag
                .chars()
                .take_while(|c| !c.is_whitespace() && *c != '/')
                .collect();
            assert!(!name.is_empty(), "empty tag");
            // Attribute values are quoted: an odd number of quotes is malformed.
            assert_eq!(
                tag.matches('"').count() % 2,
                0,
                "unbalanced quotes in <{tag}>"
            );
            if !tag.ends_with('/') {
                stack.push(name);
            }
        }
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    count
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rotordyn-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The mode-shape SVGs of `rotordyn modal --out` in `dir`: well-formed, one document of the
/// rotor panel plus a disk view and a blade-tip plot per stage.
fn check_mode_shapes(dir: &std::path::Path, rotor_axis: &str) -> usize {
    let mut n = 0;
    for i in 0..12 {
        let p = dir.join(format!("mode_shape_{i}.svg"));
        let Ok(svg) = std::fs::read_to_string(&p) else {
            continue;
        };
        n += 1;
        assert!(check_xml(&svg) > 20, "{}", p.display());
        assert!(svg.starts_with("<svg"));
        // One outer document holding three panels (rotor, disk view, blade tips).
        assert_eq!(svg.matches("<svg").count(), 4, "{}", p.display());
        assert!(svg.contains(rotor_axis), "{}", p.display());
        assert!(svg.contains("blade tips") && svg.contains("in-plane"));
        assert!(svg.contains("deflected"));
    }
    n
}

#[test]
fn bladed_modal_writes_mode_shape_svgs_for_the_lumped_model() {
    let dir = temp("bladed-modes");
    let d = dir.display().to_string();
    let out = run(&[
        "modal",
        &brsb(),
        "--speed",
        "3000",
        "--modes",
        "8",
        "--out",
        &d,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Eight flexible modes asked (the lumped model has no rigid-body mode).
    assert_eq!(check_mode_shapes(&dir, "station"), 8);
    assert!(dir.join("modes.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bladed_modal_writes_mode_shape_svgs_for_blades_on_an_fe_rotor() {
    let dir = temp("bladed-fe-modes");
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("friswell_blades.toml");
    let text = std::fs::read_to_string(repo().join("examples/friswell_5_9_1.toml")).unwrap()
        + "\n[[blades]]\nnode = 4\ncount = 6\nlength = 0.1\nroot_radius = 0.175\n\
           width_root = 0.01\nthickness_root = 0.03\nE = 211e9\nG = 81.2e9\nrho = 7810\n\
           elements = 4\n";
    std::fs::write(&model, text).unwrap();
    let out_dir = dir.join("out");
    let out = run(&[
        "modal",
        &model.display().to_string(),
        "--speed",
        "2000",
        "--modes",
        "6",
        "--out",
        &out_dir.display().to_string(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(check_mode_shapes(&out_dir, "axial position") >= 6);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bladed_campbell_reports_critical_speeds_in_table_json_csv_and_svg() {
    let dir = temp("bladed-crit");
    let d = dir.display().to_string();
    let args = [
        "campbell",
        &brsb(),
        "--speeds",
        "0:12000:31",
        "--modes",
        "8",
        "--orders",
        "1,4",
    ];
    let out = run(&[&args[..], &["--out", &d]].concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("Critical speeds"), "{text}");
    let v = json(&[&args[..], &["--json"]].concat());
    let cs = v["critical_speeds"].as_array().unwrap();
    assert!(!cs.is_empty());
    for c in cs {
        let frame = c["frame"].as_str().unwrap();
        assert!(frame == "inertial" || frame == "rotating");
        // The frequency is k·Ω at the speed (refined to 1e-9 relative).
        let (k, w, f) = (
            c["order"].as_f64().unwrap(),
            c["speed_rad_s"].as_f64().unwrap(),
            c["frequency_rad_s"].as_f64().unwrap(),
        );
        assert!((f - k * w).abs() <= 1e-8 * k * w, "{c}");
    }
    let csv = std::fs::read_to_string(dir.join("critical_speeds.csv")).unwrap();
    assert!(csv.starts_with("order,frame,speed_rad_s"));
    assert_eq!(csv.lines().count(), cs.len() + 1);
    let svg = std::fs::read_to_string(dir.join("campbell.svg")).unwrap();
    check_xml(&svg);
    assert!(svg.contains("critical speed (inertial frame)"));
    assert!(svg.contains("resonance (rotating frame)"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_speed_on_a_bladed_model_is_a_clear_error() {
    let out = run(&["modal", &brsb(), "--speed", "fast"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("error"));
}

#[test]
fn transient_with_gravity_on_blades_of_an_fe_rotor_hangs_at_the_static_sag() {
    // Friswell's rotor with six rectangular blades on disk 2 at 500 rpm under gravity: the
    // run starts from the static sag, so the disk's mean y over the steady window equals the
    // static deflection of the plain rotor with the blades' mass 6·ρ·L·b·h = 1.4058 kg on the
    // disk node. What remains is the 1× response to the blades' gravity bending (~1e-9 m
    // here) averaged over whole revolutions: bound 1e-6 relative.
    let dir = temp("bladed-gravity");
    std::fs::create_dir_all(&dir).unwrap();
    let friswell = std::fs::read_to_string(repo().join("examples/friswell_5_9_1.toml")).unwrap();
    let bladed = dir.join("bladed.toml");
    std::fs::write(
        &bladed,
        friswell.clone()
            + "\n[[blades]]\nnode = 4\ncount = 6\nlength = 0.1\nroot_radius = 0.175\n\
               width_root = 0.01\nthickness_root = 0.03\nE = 211e9\nG = 81.2e9\nrho = 7810\n\
               elements = 4\n",
    )
    .unwrap();
    let plain = dir.join("plain.toml");
    std::fs::write(
        &plain,
        friswell + "\n[[point_mass]]\nnode = 4\nmass = 1.4058\n",
    )
    .unwrap();
    let (b, p) = (bladed.display().to_string(), plain.display().to_string());
    let run = json(&[
        "transient",
        &b,
        "--gravity",
        "--speed",
        "500",
        "--revs",
        "6",
        "--nodes",
        "4",
        "--json",
    ]);
    let mean = run["channels"][0]["y"]["mean_m"].as_f64().unwrap();
    let st = json(&["static", &p, "--json"]);
    let sag = st["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["node"] == 4)
        .unwrap()["y_m"]
        .as_f64()
        .unwrap();
    assert!(sag < -1e-4, "static sag {sag}");
    assert!(
        ((mean - sag) / sag).abs() < 1e-6,
        "transient mean {mean} vs static {sag}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Damped Friswell rotors in `dir`: with six very stiff blades (E × 1e4) on disk 2 and a
/// drive at node 0, and plain with the blades' mass m = 6ρAL, polar inertia 6S2 and diametral
/// inertia 3S2 on disk 2 (S2 = ρA((r0 + L)³ − r0³)/3).
fn rigid_blade_pair(dir: &std::path::Path) -> (String, String) {
    let damped = friswell_damped_text(2e4);
    let (rho, a, r0, len, n) = (7810.0f64, 0.01 * 0.03, 0.175f64, 0.1f64, 6.0);
    let mass = n * rho * a * len;
    let s2 = n * rho * a * ((r0 + len).powi(3) - r0.powi(3)) / 3.0;
    let bladed = dir.join("bladed.toml");
    std::fs::write(
        &bladed,
        damped.clone()
            + "\n[[blades]]\nnode = 4\ncount = 6\nlength = 0.1\nroot_radius = 0.175\n\
               width_root = 0.01\nthickness_root = 0.03\nE = 211e13\nG = 81.2e13\n\
               rho = 7810\nelements = 4\n\n[[drive]]\nnode = 0\nstiffness = 1e5\n\
               damping = 100\n",
    )
    .unwrap();
    let plain = dir.join("plain.toml");
    std::fs::write(
        &plain,
        damped
            + &format!(
                "\n[[disk]]\nnode = 4\nmass = {mass:e}\nIp = {s2:e}\nId = {:e}\n",
                s2 / 2.0
            ),
    )
    .unwrap();
    (bladed.display().to_string(), plain.display().to_string())
}

#[test]
fn unbalance_on_a_bladed_fe_rotor_gives_the_rigid_disk_unbalance_response() {
    // Damped Friswell rotor with six very stiff blades (E × 1e4) on disk 2 and a torsional
    // drive at node 0, unbalance 1e-4 kg·m at node 2, 1000 rpm, 60 revolutions from rest:
    // the steady 1× response equals `rotordyn unbalance` on the plain rotor whose disk 2
    // carries the blades' mass m = 6ρAL, polar inertia 6S2 and diametral inertia 3S2
    // (S2 = ρA((r0 + L)³ − r0³)/3). The blades' flexibility changes this by O(Ω²/ω_blade²)
    // ≈ 1e-9 and the drive's twist by less; what is left is the integration error (SDIRK at
    // rtol 1e-9, atol 1e-13: measured 1.9e-10 in amplitude, 5e-8° in phase; at atol 1e-12
    // it is 3e-8 and 4e-5°, so it is that error): bounds 2e-9 and 5e-7°.
    let dir = temp("bladed-unbalance");
    std::fs::create_dir_all(&dir).unwrap();
    let (b, p) = rigid_blade_pair(&dir);
    let t = json(&[
        "transient",
        &b,
        "--speed",
        "1000rpm",
        "--revs",
        "60",
        "--unbalance",
        "2:1e-4:30",
        "--nodes",
        "2,4",
        "--method",
        "sdirk",
        "--rtol",
        "1e-9",
        "--atol",
        "1e-13",
        "--json",
    ]);
    let u = json(&[
        "unbalance",
        &p,
        "--speeds",
        "1000:1000:1",
        "--unbalance",
        "2:1e-4:30",
        "--probe",
        "2",
        "--probe",
        "4",
        "--json",
    ]);
    for (c, pr) in t["channels"]
        .as_array()
        .unwrap()
        .iter()
        .zip(u["probes"].as_array().unwrap())
    {
        let lin = pr["amplitude_m_0pk"][0].as_f64().unwrap();
        let phase = pr["phase_deg"][0].as_f64().unwrap();
        let a = &c["x"];
        let amp = a["synchronous_m_0pk"].as_f64().unwrap();
        let ph = a["synchronous_phase_deg"].as_f64().unwrap();
        assert!(
            (amp / lin - 1.0).abs() < 2e-9,
            "{}: {amp} vs {lin}",
            c["label"]
        );
        assert!(
            (ph - phase).abs() < 5e-7,
            "{}: {ph}° vs {phase}°",
            c["label"]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn harmonic_force_on_a_bladed_fe_rotor_gives_the_rigid_disk_receptance() {
    // The rotor of the unbalance test above (stiff blades, drive at node 0) at 1000 rpm with
    // 100 N at 20 Hz along y on node 2: after 30 revolutions (1.8 s: the start-up transient
    // has decayed below 1e-10) the 20 Hz line of node 4 over the last 10 revolutions (12
    // periods, bin-centred) equals 100 N times `rotordyn frf` of the plain rotor with the
    // blades' mass and inertias on disk 2, in y and (gyroscopic coupling) in x. Measured
    // 6.5e-10 and 1.4e-9 (SDIRK rtol 1e-9, atol 1e-12); bound 1e-8.
    let dir = temp("bladed-force");
    std::fs::create_dir_all(&dir).unwrap();
    let (b, p) = rigid_blade_pair(&dir);
    let t = json(&[
        "transient",
        &b,
        "--speed",
        "1000rpm",
        "--revs",
        "40",
        "--discard-revs",
        "30",
        "--force",
        "2:y:100:20hz",
        "--nodes",
        "4",
        "--method",
        "sdirk",
        "--rtol",
        "1e-9",
        "--atol",
        "1e-12",
        "--json",
    ]);
    check_20hz_line_against_frf(&t, &p, "1000rpm", 1e-8);
    let _ = std::fs::remove_dir_all(&dir);
}
