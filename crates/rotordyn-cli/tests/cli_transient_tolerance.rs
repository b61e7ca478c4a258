//! The implicit ESDIRK's velocity tolerance follows the output's band: a tight displacement
//! tolerance on a long stiff rotor (ROSS's compressor) costs what the motion needs.

mod common;
use common::{json, repo};

#[test]
fn a_tight_tolerance_on_the_compressor_follows_the_motion_not_its_stiff_modes() {
    let model = repo().join("tests/data/ross/compressor.toml");
    let m = model.display().to_string();
    let t = json(&[
        "transient",
        &m,
        "--unbalance",
        "10:1e-4:0",
        "--speed",
        "7000",
        "--revs",
        "100",
        "--nodes",
        "10",
        "--method",
        "sdirk",
        "--atol",
        "1e-12",
        "--json",
    ]);
    let steps = t["stats"]["steps"].as_u64().unwrap();
    // Measured 21 565 steps; with the velocity tolerance at 1000 rad/s × atol (the former
    // rule) the same run took 343 223, the error estimate following the undamped modes near
    // 7e5 rad/s that the 64-samples-per-revolution output cannot show.
    assert!(steps < 60_000, "{steps} steps");
    let u = json(&[
        "unbalance",
        &m,
        "--unbalance",
        "10:1e-4:0",
        "--speeds",
        "7000:7000:1",
        "--probe",
        "10",
        "--json",
    ]);
    let want = u["probes"][0]["amplitude_m_0pk"][0].as_f64().unwrap();
    let got = t["channels"][0]["x"]["synchronous_m_0pk"].as_f64().unwrap();
    // The damped rotor's steady 1× line is the unbalance response; measured 2.4e-7 apart
    // (atol 1e-12 on a 2.1e-7 m orbit, residual free vibration in the window).
    assert!((got / want - 1.0).abs() < 1e-5, "{got} vs {want} m");
}
