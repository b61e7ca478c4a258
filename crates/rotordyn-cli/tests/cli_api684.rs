//! `rotordyn unbalance` with the API 684 options.

use std::process::Command;

fn repo(p: &str) -> String {
    format!("{}/../../{p}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn api684_report_with_analysis_unbalance() {
    let out = Command::new(env!("CARGO_BIN_EXE_rotordyn"))
        .args([
            "unbalance",
            &repo("examples/friswell_5_9_1.toml"),
            "--api-unbalance",
            "4",
            "--journal-load",
            "60",
        ])
        .args([
            "--operating",
            "1000:3000",
            "--speeds",
            "0:4000rpm:201",
            "--probe",
            "4",
            "--json",
        ])
        .args(["--clearance", "4:1.0", "--clearance", "2:1e-6"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let api = &v["api684"];
    // Analysis unbalance 2 × 6350 W/N g·mm with W = 60 kg, N = 3000 rpm: 254 g·mm.
    let u = api["analysis_unbalance_kg_m"].as_f64().unwrap();
    assert!(
        (u - 2.0 * 6350.0 * 60.0 / 3000.0 * 1e-6).abs() < 1e-12,
        "{u}"
    );
    assert!(api["peaks"].as_array().is_some_and(|p| !p.is_empty()));
    assert!(v["probes"][0]["amplitude_m_pkpk"].is_array());
    // A 1 m clearance passes; 1 µm cannot: 75 % of the diametral clearance is the limit.
    let c = api["clearances"].as_array().unwrap();
    assert_eq!(c.len(), 2);
    assert_eq!(c[0]["pass"], true);
    assert_eq!(c[1]["pass"], false);
    assert!((c[0]["allowed_um_pkpk"].as_f64().unwrap() - 0.75e6).abs() < 1e-6);
}

#[test]
fn api684_options_are_checked() {
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_rotordyn"))
            .args([
                "unbalance",
                &repo("examples/friswell_5_9_1.toml"),
                "--speeds",
                "0:4000rpm:11",
            ])
            .args(args)
            .output()
            .unwrap()
    };
    for bad in [
        vec!["--unbalance", "2:1e-4", "--journal-load", "60"],
        vec!["--unbalance", "2:1e-4", "--operating", "3000:1000"],
        vec!["--operating", "1000:3000", "--api-unbalance", "2"],
        vec![
            "--unbalance",
            "2:1e-4",
            "--operating",
            "1000:3000",
            "--clearance",
            "4",
        ],
        vec!["--unbalance", "2:1e-4", "--clearance", "4:1e-3"],
        vec![],
    ] {
        let out = run(&bad);
        assert!(!out.status.success(), "{bad:?} should fail");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("error") && !err.contains("panicked"),
            "{bad:?}: {err}"
        );
    }
}
