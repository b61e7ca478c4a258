//! A flexible disk in every analysis: the built-in fan example (Friswell 5.9.1 with a thin
//! hub-web-rim disk) gives the same synchronous response from `unbalance` (banded complex
//! solve with K₀ + Ω²K₂), `transient` (time integration to the steady state) and `hb`
//! (harmonic balance with a negligible cubic spring), near the forward critical speed where
//! the disk's speed-dependent stiffness moves the response (see the library test
//! `flexible_disk_rotor::spin_stiffness_moves_the_unbalance_response`).

mod common;
use common::{json, run};

fn fan(dir: &str) -> String {
    let d = std::env::temp_dir().join(format!("rotordyn-fan-{dir}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("fan.toml");
    let out = run(&["example", "fan", "-o", p.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    p.display().to_string()
}

fn unbalance_x(model: &str, rpm: &str) -> f64 {
    let u = json(&[
        "unbalance",
        model,
        "--speeds",
        &format!("{rpm}:{rpm}:1"),
        "--unbalance",
        "4:1e-4:0",
        "--probe",
        "4",
        "--json",
    ]);
    u["probes"][0]["amplitude_m_0pk"][0].as_f64().unwrap()
}

#[test]
fn transient_steady_state_of_a_flexible_disk_rotor_equals_its_unbalance_response() {
    let m = fan("transient");
    let lin = unbalance_x(&m, "3000");
    // 400 revolutions: the lightly damped free vibration (bearing damping 300 N·s/m) has
    // decayed below 1e-3 of the 1× line in the steady half; SDIRK because the disk's in-plane
    // ring modes make the explicit integrator's stable step tiny.
    let t = json(&[
        "transient",
        &m,
        "--speed",
        "3000",
        "--revs",
        "400",
        "--unbalance",
        "4:1e-4:0",
        "--nodes",
        "4",
        "--method",
        "sdirk",
        "--json",
    ]);
    let x = t["channels"][0]["x"]["synchronous_m_0pk"].as_f64().unwrap();
    // Measured: 2.6e-4 (residual free vibration and the rtol 1e-6 step control).
    assert!(
        (x / lin - 1.0).abs() < 1e-3,
        "transient {x:e} against unbalance {lin:e}"
    );
}

#[test]
fn harmonic_balance_of_a_flexible_disk_rotor_equals_its_unbalance_response() {
    let m = fan("hb");
    // A cubic spring of 1 N/m³ at the disk node: at 8 µm its force is ~5e-16 N, so the
    // periodic response is the linear one.
    let mut text = std::fs::read_to_string(&m).unwrap();
    text.push_str("\n[[cubic_spring]]\nnode = 4\ndirection = \"x\"\nk3 = 1.0\n");
    std::fs::write(&m, text).unwrap();
    let h = json(&[
        "hb",
        &m,
        "--speeds",
        "2999:3001rpm:3",
        "--unbalance",
        "4:1e-4:0",
        "--no-stability",
        "--json",
    ]);
    let pts = h["points"].as_array().unwrap();
    for p in [&pts[0], pts.last().unwrap()] {
        let rpm = p["speed_rad_s"].as_f64().unwrap() * 30.0 / std::f64::consts::PI;
        let lin = unbalance_x(&m, &format!("{rpm:.6}"));
        let x = p["orbits"][0]["x_0pk_m"].as_f64().unwrap();
        // Same equations: agreement to the rpm rounding of the speed (1e-6 rpm) and the
        // harmonic-balance residual; measured 1e-5 against the probe's major-axis reading.
        assert!(
            (x / lin - 1.0).abs() < 1e-4,
            "{rpm} rpm: hb {x:e} against unbalance {lin:e}"
        );
    }
}

#[test]
fn modal_and_campbell_label_disk_modes_with_their_nodal_diameters() {
    let m = fan("labels");
    let r = json(&["modal", &m, "--speed", "3000", "--modes", "16", "--json"]);
    let modes = r["modes"].as_array().unwrap();
    let disk: Vec<_> = modes.iter().filter(|m| m["kind"] == "disk").collect();
    assert!(!disk.is_empty(), "no disk mode among the lowest 16");
    for d in &disk {
        assert!(
            d["nodal_diameters"].as_u64().is_some(),
            "disk mode without nodal diameters: {d}"
        );
    }
    let text =
        String::from_utf8(run(&["modal", &m, "--speed", "3000", "--modes", "16"]).stdout).unwrap();
    assert!(
        text.contains("ND"),
        "the modal table has no nodal-diameter column:\n{text}"
    );
    let c = String::from_utf8(run(&["campbell", &m, "--speeds", "0:30000rpm:31"]).stdout).unwrap();
    assert!(
        c.contains("Disk critical speeds") && c.contains("fan disk"),
        "the Campbell table does not list the disk critical speeds by disk name:\n{c}"
    );
}

#[test]
fn transient_of_a_flexible_disk_rotor_takes_an_implicit_integrator_by_default() {
    // The disk's in-plane ring modes (tens of kHz) would hold DOPRI5 to tiny steps: 200
    // revolutions of this rotor did not finish in 10 minutes with it.
    let m = fan("auto");
    let t = json(&[
        "transient",
        &m,
        "--speed",
        "3000",
        "--revs",
        "5",
        "--unbalance",
        "4:1e-4:0",
        "--json",
    ]);
    assert_eq!(t["method"], "hht-alpha", "{}", t["method"]);
}
