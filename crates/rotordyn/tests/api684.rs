//! API 684 helpers against closed forms and hand values (REFERENCES §7).

use rotordyn::analysis::api684::{
    actual_separation_margin, analysis_unbalance_kg_m, assess, peaks,
    permissible_residual_unbalance_g_mm, required_separation_margin, residual_unbalance_g_mm,
    vibration_limit_um_pkpk, Position,
};
use rotordyn::units::rpm_to_rad_s;

/// Single-DOF receptance |X| = 1/√((1−r²)²+(2ζr)²) on r ∈ [lo, hi] with `n` points.
fn sdof(zeta: f64, lo: f64, hi: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let r: Vec<f64> = (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect();
    let a = r
        .iter()
        .map(|r| 1.0 / ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt())
        .collect();
    (r, a)
}

#[test]
fn half_power_af_on_single_dof() {
    for zeta in [0.05, 0.1] {
        let h = 1e-4;
        let (r, a) = sdof(zeta, 0.5, 1.5, 10_001);
        let p = peaks(&r, &a).unwrap();
        assert_eq!(p.len(), 1, "one resonance");
        let af = p[0].amplification_factor.unwrap();
        // Exact half-power points of this curve: r² = 1 − 2ζ² ± 2ζ√(1−ζ²), peak at r² = 1 − 2ζ².
        let s = 2.0 * zeta * (1.0 - zeta * zeta).sqrt();
        let (r1, r2) = (
            (1.0 - 2.0 * zeta * zeta - s).sqrt(),
            (1.0 - 2.0 * zeta * zeta + s).sqrt(),
        );
        let exact = (1.0 - 2.0 * zeta * zeta).sqrt() / (r2 - r1);
        // Grid: the peak is taken at a grid point, up to h/2 = 5e-5 from the true peak, and the
        // crossings are interpolated linearly (error ~h² curvature, far smaller): 1e-4 relative.
        assert!(
            (af / exact - 1.0).abs() < 1e-4,
            "ζ={zeta}: AF {af} vs exact {exact}"
        );
        assert!((p[0].n1_rad_s.unwrap() - r1).abs() < h);
        assert!((p[0].n2_rad_s.unwrap() - r2).abs() < h);
        // Against 1/(2ζ): the small-ζ approximation is off by about 2ζ² (0.5 % at ζ = 0.05,
        // 2 % at ζ = 0.1); allow 2.5ζ² plus the grid's 1e-4.
        let approx = 1.0 / (2.0 * zeta);
        assert!(
            (af / approx - 1.0).abs() < 2.5 * zeta * zeta + 1e-4,
            "ζ={zeta}: AF {af} vs 1/(2ζ) = {approx}"
        );
        // And the approximation error is really there (the test can tell 1/(2ζ) from exact).
        assert!((af / approx - 1.0).abs() > 1.5 * zeta * zeta);
    }
}

#[test]
fn peak_at_sweep_end_has_no_af() {
    // The sweep stops before the resonance at r ≈ 1: the response rises to the last point.
    let (r, a) = sdof(0.05, 0.2, 0.98, 500);
    let p = peaks(&r, &a).unwrap();
    assert_eq!(p.len(), 1);
    assert!(p[0].at_sweep_end);
    assert_eq!(p[0].index, 499);
    assert!(p[0].amplification_factor.is_none());
    assert!(p[0].n2_rad_s.is_none());
    // A peak whose upper half-power point lies beyond the sweep: interior peak, AF None.
    let (r, a) = sdof(0.05, 0.5, 1.02, 2000);
    let p = peaks(&r, &a).unwrap();
    assert_eq!(p.len(), 1);
    assert!(!p[0].at_sweep_end);
    assert!(p[0].n1_rad_s.is_some() && p[0].n2_rad_s.is_none());
    assert!(p[0].amplification_factor.is_none());
}

#[test]
fn two_peaks_found_separately() {
    // Sum of two well separated resonances (r = 1 and r = 3): two peaks, each with an AF.
    let r: Vec<f64> = (0..8001).map(|i| 0.2 + 4e-4 * i as f64).collect();
    let f = |r: f64, wn: f64, z: f64| {
        let x = r / wn;
        1.0 / ((1.0 - x * x).powi(2) + (2.0 * z * x).powi(2)).sqrt()
    };
    let a: Vec<f64> = r
        .iter()
        .map(|&r| f(r, 1.0, 0.02) + f(r, 3.0, 0.02))
        .collect();
    let p = peaks(&r, &a).unwrap();
    assert_eq!(p.len(), 2);
    assert!((p[0].speed_rad_s - 1.0).abs() < 0.01 && (p[1].speed_rad_s - 3.0).abs() < 0.03);
    // Each AF near 1/(2ζ) = 25. The other mode adds a nearly constant b to the peak P = 25
    // (b = 1/(1 − 1/9) = 1.125 at r = 1, less at r = 3), which lowers the effective half-power
    // level to 0.707 − 0.293 b/P ≈ 0.694 and widens the band by √(1/0.694² − 1) ≈ 1.037: AF up
    // to 4 % low; allow 6 %.
    for q in &p {
        let af = q.amplification_factor.unwrap();
        assert!((af / 25.0 - 1.0).abs() < 0.06, "AF {af}");
    }
}

#[test]
fn required_separation_margins_by_hand() {
    assert!(required_separation_margin(2.4).is_none());
    let close = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9;
    // AF = 3: 17(1 − 1/1.5) = 17/3 = 5.6667; above 10 + 17/3 = 15.6667.
    assert!(close(
        required_separation_margin(3.0).unwrap(),
        (17.0 / 3.0, 10.0 + 17.0 / 3.0)
    ));
    // AF = 10: 17(1 − 1/8.5) = 15.0; above 25.0.
    assert!(close(
        required_separation_margin(10.0).unwrap(),
        (15.0, 25.0)
    ));
    // AF = 50: 17(1 − 1/48.5) = 16.65 → capped at 16; 26.65 → capped at 26.
    assert!(close(
        required_separation_margin(50.0).unwrap(),
        (16.0, 26.0)
    ));
    // Actual margins.
    let (pos, m) = actual_separation_margin(4000.0, 5000.0, 10000.0);
    assert_eq!(pos, Position::Below);
    assert!((m - 20.0).abs() < 1e-12);
    let (pos, m) = actual_separation_margin(12000.0, 5000.0, 10000.0);
    assert_eq!(pos, Position::Above);
    assert!((m - 20.0).abs() < 1e-12);
    let (pos, m) = actual_separation_margin(9000.0, 5000.0, 10000.0);
    assert_eq!(pos, Position::Within);
    assert!((m + 10.0).abs() < 1e-12);
}

#[test]
fn vibration_limit_and_unbalance() {
    assert!((vibration_limit_um_pkpk(12000.0).unwrap() - 25.4).abs() < 1e-12);
    // Below 12000 rpm the 25.4 µm cap applies (25.4·√4 = 50.8 would exceed it).
    assert!((vibration_limit_um_pkpk(3000.0).unwrap() - 25.4).abs() < 1e-12);
    assert!((vibration_limit_um_pkpk(48000.0).unwrap() - 12.7).abs() < 1e-12);
    assert!(vibration_limit_um_pkpk(0.0).is_err());
    // U_r = 6350 · 500 kg / 10000 rpm = 317.5 g·mm; analysis 2 U_r = 635 g·mm = 6.35e-4 kg·m.
    assert!((residual_unbalance_g_mm(500.0, 10000.0).unwrap() - 317.5).abs() < 1e-9);
    assert!((analysis_unbalance_kg_m(500.0, 10000.0).unwrap() - 6.35e-4).abs() < 1e-15);
}

#[test]
fn iso_21940_example() {
    // REFERENCES §7: G2.5 at 7500 rpm on 470 kg gives 1496 g·mm (9549·2.5·470/7500 = 1495.99).
    let u = permissible_residual_unbalance_g_mm(2.5, 470.0, 7500.0).unwrap();
    assert!((u - 1496.0).abs() < 0.5, "{u}");
    assert!(permissible_residual_unbalance_g_mm(-1.0, 470.0, 7500.0).is_err());
}

#[test]
fn assessment_of_a_single_dof_response() {
    // Resonance at 3000 rpm with ζ = 0.05 (AF ≈ 10, required SM 15 % below / 25 % above).
    let nc = 3000.0;
    let rpm: Vec<f64> = (0..2001).map(|i| 500.0 + 4.0 * i as f64).collect();
    let speeds: Vec<f64> = rpm.iter().map(|&n| rpm_to_rad_s(n)).collect();
    let amp: Vec<f64> = rpm
        .iter()
        .map(|&n| {
            let r = n / nc;
            1e-6 * r * r / ((1.0 - r * r).powi(2) + (0.1 * r).powi(2)).sqrt()
        })
        .collect();
    let probes = vec![("p".to_string(), amp.clone())];
    // Operating 4000–8000 rpm: peak 25 % below 4000 > 15 % required → pass.
    let rep = assess(&speeds, &probes, (4000.0, 8000.0), 1e-4, 2e-4).unwrap();
    assert_eq!(rep.peaks.len(), 1);
    let p = &rep.peaks[0];
    assert_eq!(p.position, Position::Below);
    assert!((p.required_margin_pct.unwrap() - 15.0).abs() < 0.2);
    assert!(p.pass);
    // Scaled ×2 and 0-pk → pk-pk ×2: peak ≈ 1e-6/(2ζ) m 0-pk = 10 µm → 40 µm pk-pk.
    assert!((p.scaled_amplitude_um_pkpk - 40.0).abs() < 0.5);
    // In the operating range the largest response is at 4000 rpm, r = 4/3: 1e-6·r²/|1−r²| ≈ 2.28 µm
    // 0-pk → 9.1 µm pk-pk scaled, below A_vl = 25.4 µm.
    let pr = &rep.probes[0];
    assert!((pr.at_speed_rpm - 4000.0).abs() < 1e-6);
    assert!(pr.pass && rep.pass);
    // Operating 3300–8000 rpm: 9.1 % margin < 15 % → fail.
    let rep = assess(&speeds, &probes, (3300.0, 8000.0), 1e-4, 2e-4).unwrap();
    assert!(!rep.peaks[0].pass && !rep.pass);
    // Close clearance: 40 µm pk-pk peak against 75 % of 50 µm fails, of 60 µm passes.
    let mut rep = assess(&speeds, &probes, (4000.0, 8000.0), 1e-4, 2e-4).unwrap();
    rep.add_close_clearance(&speeds, "seal", &amp, 50e-6)
        .unwrap();
    rep.add_close_clearance(&speeds, "seal2", &amp, 60e-6)
        .unwrap();
    assert!(!rep.clearances[0].pass && rep.clearances[1].pass && !rep.pass);
    let text = rotordyn::output::api684_out::report_table(&rep);
    assert!(text.contains("FAIL"));
    // No sweep point inside the operating range: an argument error, not a panic.
    assert!(assess(&speeds, &probes, (9000.0, 9500.0), 1e-4, 2e-4).is_err());
}
