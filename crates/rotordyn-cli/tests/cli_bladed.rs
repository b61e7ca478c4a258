//! End-to-end tests of `rotordyn modal` and `rotordyn campbell` on the bladed example (brsb):
//! JSON mode kinds and nodal diameters, the coupling rule on the example, output files.

use serde_json::Value;

mod common;
use common::{repo, run};

fn brsb() -> String {
    repo().join("examples/brsb.toml").display().to_string()
}

fn json(args: &[&str]) -> Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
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
