//! Unbalance response and frequency response functions against closed forms (REFERENCES §3),
//! the Campbell diagram's critical speeds, orbit geometry and a dense solve.

use faer::c64;
use faer::linalg::solvers::Solve;
use faer::Mat;
use rotordyn::analysis::campbell::{campbell, CampbellOptions};
use rotordyn::analysis::unbalance::{
    frf, unbalance_response, unbalance_vectors, FrfKind, OrbitWhirl, Probe, Unbalance,
    UnbalanceOptions,
};
use rotordyn::analysis::Whirl;
use rotordyn::assembly::{Dof, RotorSystem};
use rotordyn::error::Error;
use rotordyn::model::{examples, Coefficient, Model};
use rotordyn::units::linspace;

const M: f64 = 10.0;
const K: f64 = 1e6;
const ZETA: f64 = 0.05;
const E: f64 = 1e-4;

fn jeffcott(k: f64, c: f64) -> Model {
    examples::jeffcott(M, k, c)
}

fn jeffcott_sys() -> RotorSystem {
    RotorSystem::assemble(&jeffcott(K, 2.0 * ZETA * (K * M).sqrt())).unwrap()
}

fn wn() -> f64 {
    (K / M).sqrt()
}

fn jeffcott_opts(speeds: Vec<f64>) -> UnbalanceOptions {
    UnbalanceOptions {
        unbalances: vec![Unbalance {
            node: 0,
            magnitude_kg_m: M * E,
            phase_deg: 0.0,
        }],
        speeds,
        probes: vec![
            Probe {
                node: 0,
                angle_deg: 0.0,
            },
            Probe {
                node: 0,
                angle_deg: 90.0,
            },
        ],
        shape_speed: None,
    }
}

#[test]
fn jeffcott_amplitude_and_phase_match_the_closed_form() {
    let sys = jeffcott_sys();
    let ratios = [0.5, 1.0, 2.0, 0.9, 1.1, 3.0];
    let r = unbalance_response(
        &sys,
        &jeffcott_opts(ratios.iter().map(|r| r * wn()).collect()),
    )
    .unwrap();
    let x = &r.probes[0];
    let y = &r.probes[1];
    // REFERENCES §3 printed values (4–6 significant digits; tolerances are their rounding).
    let printed = [(1.000e-3, 90.0), (3.32595e-5, 3.814), (1.33038e-4, 176.186)];
    for (i, (amp, lag)) in [1usize, 0, 2].into_iter().zip(printed) {
        assert!((x.amplitude_m_0pk[i] / amp - 1.0).abs() < 1e-5, "{i}");
        assert!(
            (x.phase_lag_deg[i] - lag).abs() < 1e-3,
            "{i}: {}",
            x.phase_lag_deg[i]
        );
    }
    for (i, &rr) in ratios.iter().enumerate() {
        let amp = E * rr * rr / ((1.0 - rr * rr).powi(2) + (2.0 * ZETA * rr).powi(2)).sqrt();
        let lag = (2.0 * ZETA * rr).atan2(1.0 - rr * rr).to_degrees();
        // The stub adds 3e-8 kg to 10 kg: 1e-7 relative covers it, even at resonance (×1/ζ).
        assert!((x.amplitude_m_0pk[i] / amp - 1.0).abs() < 1e-7, "r = {rr}");
        assert!((x.amplitude_m_pkpk[i] / (2.0 * amp) - 1.0).abs() < 1e-7);
        assert!((x.phase_lag_deg[i] - lag).abs() < 1e-5, "r = {rr}");
        assert!(
            (x.phase_deg[i] + lag).abs() < 1e-5,
            "lead = −lag for lags < 180°"
        );
        // The probe at 90° sees the forward-rotating response a quarter turn later.
        assert!((y.amplitude_m_0pk[i] / amp - 1.0).abs() < 1e-7);
        assert!((y.phase_lag_deg[i] - (lag + 90.0)).abs() < 1e-5);
        // A disk on an isotropic support whirls in a forward circle.
        let o = r.nodes[0].orbits[i];
        assert!((o.major_m_0pk / amp - 1.0).abs() < 1e-7);
        assert!((o.minor_m_0pk / amp - 1.0).abs() < 1e-7);
        assert_eq!(o.whirl, OrbitWhirl::Forward);
    }
}

#[test]
fn jeffcott_peak_amplitude_and_speed() {
    let sys = jeffcott_sys();
    let r_peak = 1.0 / (1.0 - 2.0 * ZETA * ZETA).sqrt();
    let speeds = linspace(0.99 * wn(), 1.02 * wn(), 3001);
    let step = speeds[1] - speeds[0];
    let r = unbalance_response(&sys, &jeffcott_opts(speeds.clone())).unwrap();
    let a = &r.probes[0].amplitude_m_0pk;
    let (i, amax) = a
        .iter()
        .enumerate()
        .fold((0, 0.0), |b, (i, &v)| if v > b.1 { (i, v) } else { b });
    assert!(
        (speeds[i] - r_peak * wn()).abs() <= step,
        "{} vs {}",
        speeds[i],
        r_peak * wn()
    );
    let want = E / (2.0 * ZETA * (1.0 - ZETA * ZETA).sqrt());
    // The grid misses the peak by ≤ step/2, where the curve is flat to second order
    // (relative drop ≈ (step/ω_n)²/(2ζ²)·… ≈ 1e-7 here): 1e-6 relative.
    assert!((amax / want - 1.0).abs() < 1e-6, "{amax} vs {want}");
}

#[test]
fn standstill_response_is_zero() {
    let sys = jeffcott_sys();
    let r = unbalance_response(&sys, &jeffcott_opts(vec![0.0, 10.0])).unwrap();
    assert_eq!(r.probes[0].amplitude_m_0pk[0], 0.0);
    assert!(r.probes[0].amplitude_m_0pk[1] > 0.0);
}

#[test]
fn jeffcott_receptance_at_resonance() {
    let sys = jeffcott_sys();
    let c = 2.0 * ZETA * (K * M).sqrt();
    let w = wn();
    let freqs = [0.5 * w, w, 2.0 * w];
    let h = frf(
        &sys,
        100.0,
        (0, Dof::X),
        (0, Dof::X),
        &freqs,
        FrfKind::Receptance,
    )
    .unwrap();
    // |H(ω_n)| = 1/(c ω_n), phase −90°; stub mass → 1e-7 relative.
    assert!(
        (h.amplitude[1] * c * w - 1.0).abs() < 1e-7,
        "{}",
        h.amplitude[1]
    );
    assert!((h.phase_deg[1] + 90.0).abs() < 1e-5);
    for (j, &f) in freqs.iter().enumerate() {
        let want = c64::new(1.0, 0.0) / c64::new(K - M * f * f, c * f);
        let got = h.values()[j];
        assert!((got - want).norm() / want.norm() < 1e-7, "ω = {f}");
    }
    let mob = frf(
        &sys,
        100.0,
        (0, Dof::X),
        (0, Dof::X),
        &freqs,
        FrfKind::Mobility,
    )
    .unwrap();
    let acc = frf(
        &sys,
        100.0,
        (0, Dof::X),
        (0, Dof::X),
        &freqs,
        FrfKind::Accelerance,
    )
    .unwrap();
    // Round-off only: 1e-12 relative.
    for (j, &f) in freqs.iter().enumerate() {
        let r = h.values()[j];
        assert!((mob.values()[j] - c64::new(0.0, f) * r).norm() < 1e-12 * r.norm() * f);
        assert!((acc.values()[j] + r * f * f).norm() < 1e-12 * r.norm() * f * f);
    }
    // On an isotropic, axisymmetric rotor x and y do not couple at the disk (no tilt coupling).
    let xy = frf(
        &sys,
        100.0,
        (0, Dof::X),
        (0, Dof::Y),
        &freqs,
        FrfKind::Receptance,
    )
    .unwrap();
    assert!(xy.amplitude.iter().all(|a| *a < 1e-12 * h.amplitude[1]));
}

fn damped_friswell(c: f64) -> Model {
    let mut m = examples::friswell_5_9_1(6);
    for b in &mut m.bearings {
        b.c = [
            Coefficient::Constant(c),
            Coefficient::Constant(0.0),
            Coefficient::Constant(0.0),
            Coefficient::Constant(c),
        ];
    }
    m
}

#[test]
fn friswell_peak_is_at_the_damped_critical_speed() {
    let sys = RotorSystem::assemble(&damped_friswell(500.0)).unwrap();
    let speeds = linspace(60.0, 120.0, 241);
    let step = speeds[1] - speeds[0];
    let opts = UnbalanceOptions {
        unbalances: vec![Unbalance {
            node: 2,
            magnitude_kg_m: 1e-4,
            phase_deg: 30.0,
        }],
        speeds: speeds.clone(),
        probes: vec![Probe {
            node: 2,
            angle_deg: 45.0,
        }],
        shape_speed: Some(90.0),
    };
    let r = unbalance_response(&sys, &opts).unwrap();
    let a = &r.probes[0].amplitude_m_0pk;
    let i = (0..a.len()).max_by(|&i, &j| a[i].total_cmp(&a[j])).unwrap();
    assert!(i > 0 && i < a.len() - 1, "peak at the end of the grid");
    let c = campbell(
        &sys,
        &CampbellOptions {
            speeds_rad_s: linspace(0.0, 200.0, 41),
            n_modes: 6,
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    let crit = c
        .critical_speeds
        .iter()
        .find(|k| k.whirl == Whirl::Forward && k.speed_rad_s > 60.0)
        .expect("a forward critical speed above 60 rad/s");
    // Light damping moves the peak by O(ζ²) relative to the crossing: within one grid step.
    assert!(
        (speeds[i] - crit.speed_rad_s).abs() <= step,
        "peak {} vs critical {}",
        speeds[i],
        crit.speed_rad_s
    );
    // Isotropic bearings: every node whirls forward in a circle at every speed.
    for n in &r.nodes {
        for o in &n.orbits {
            assert_eq!(o.whirl, OrbitWhirl::Forward, "node {}", n.node);
            assert!((o.minor_m_0pk / o.major_m_0pk - 1.0).abs() < 1e-9);
        }
    }
    let s = r.deflected_shape.as_ref().unwrap();
    assert_eq!(s.z_m.len(), 7);
    assert!((s.z_m[6] - 1.5).abs() < 1e-12);
}

/// Dense reference: (K − Ω²M + iΩ(C + ΩG)) X = F from `matrices_at` with faer's LU.
fn dense_solve(sys: &RotorSystem, u: &[Unbalance], w: f64) -> Vec<c64> {
    let s = sys.matrices_at(w);
    let n = sys.n();
    let a = Mat::from_fn(n, n, |i, j| {
        c64::new(
            s.k[(i, j)] - w * w * s.m[(i, j)],
            w * s.c[(i, j)] + w * w * s.g[(i, j)],
        )
    });
    let mut f = Mat::<c64>::zeros(n, 1);
    for b in u {
        let v = c64::from_polar(b.magnitude_kg_m * w * w, b.phase_deg.to_radians());
        f[(sys.dofs.get(b.node, Dof::X).unwrap(), 0)] += v;
        f[(sys.dofs.get(b.node, Dof::Y).unwrap(), 0)] += c64::new(0.0, -1.0) * v;
    }
    let x = a.partial_piv_lu().solve(&f);
    (0..n).map(|i| x[(i, 0)]).collect()
}

fn assert_close(band: &[c64], dense: &[c64], what: &str) {
    let scale = dense.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let err = band
        .iter()
        .zip(dense)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    // Both are backward stable; the systems' condition numbers (≲ 1e8 here) bound the gap.
    assert!(err < 1e-8 * scale, "{what}: {err} vs scale {scale}");
}

#[test]
fn band_solve_equals_dense_solve() {
    // Friswell with anisotropic, cross-coupled bearings and added mass.
    let mut m = damped_friswell(300.0);
    m.bearings[0].k[1] = Coefficient::Constant(2e5);
    m.bearings[0].k[2] = Coefficient::Constant(-3e5);
    m.bearings[1].k[3] = Coefficient::Constant(2e6);
    m.bearings[1].m[0] = Coefficient::Constant(0.5);
    let sys = RotorSystem::assemble(&m).unwrap();
    let u = [
        Unbalance {
            node: 2,
            magnitude_kg_m: 1e-4,
            phase_deg: 0.0,
        },
        Unbalance {
            node: 4,
            magnitude_kg_m: 2e-4,
            phase_deg: 123.0,
        },
    ];
    let w = 237.3;
    let band = unbalance_vectors(&sys, &u, &[w], &|_| {})
        .unwrap()
        .remove(0);
    assert_close(&band, &dense_solve(&sys, &u, w), "friswell");
    // ROSS compressor: speed-dependent bearings and seals, support nodes.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/ross");
    let model = Model::from_file(root.join("compressor.toml")).unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let u = [Unbalance {
        node: 29,
        magnitude_kg_m: 1e-4,
        phase_deg: 10.0,
    }];
    let w = 731.9;
    let band = unbalance_vectors(&sys, &u, &[w], &|_| {})
        .unwrap()
        .remove(0);
    assert_close(&band, &dense_solve(&sys, &u, w), "compressor");
}

#[test]
fn superposition_and_phase_rotation() {
    let sys = RotorSystem::assemble(&damped_friswell(300.0)).unwrap();
    let u1 = Unbalance {
        node: 2,
        magnitude_kg_m: 1e-4,
        phase_deg: 0.0,
    };
    let u2 = Unbalance {
        node: 4,
        magnitude_kg_m: 3e-4,
        phase_deg: 0.0,
    };
    let w = [150.0];
    let a = unbalance_vectors(&sys, &[u1], &w, &|_| {})
        .unwrap()
        .remove(0);
    let b = unbalance_vectors(&sys, &[u2], &w, &|_| {})
        .unwrap()
        .remove(0);
    let u2r = Unbalance {
        phase_deg: 60.0,
        ..u2
    };
    let ab = unbalance_vectors(&sys, &[u1, u2r], &w, &|_| {})
        .unwrap()
        .remove(0);
    let rot = c64::from_polar(1.0, 60f64.to_radians());
    let want: Vec<c64> = a.iter().zip(&b).map(|(p, q)| p + q * rot).collect();
    assert_close(&ab, &want, "superposition");
}

#[test]
fn bad_input_is_an_argument_error() {
    let sys = jeffcott_sys();
    let mut o = jeffcott_opts(vec![100.0]);
    o.unbalances[0].node = 7;
    assert!(
        matches!(unbalance_response(&sys, &o), Err(Error::Argument(m)) if m.contains("node 7"))
    );
    let mut o = jeffcott_opts(vec![100.0]);
    o.unbalances[0].magnitude_kg_m = -1.0;
    assert!(matches!(
        unbalance_response(&sys, &o),
        Err(Error::Argument(_))
    ));
    let mut o = jeffcott_opts(vec![100.0]);
    o.unbalances.clear();
    assert!(matches!(
        unbalance_response(&sys, &o),
        Err(Error::Argument(_))
    ));
    let o = jeffcott_opts(vec![f64::NAN]);
    assert!(matches!(
        unbalance_response(&sys, &o),
        Err(Error::Argument(_))
    ));
    let mut o = jeffcott_opts(vec![100.0]);
    o.probes[0].node = 99;
    assert!(matches!(unbalance_response(&sys, &o), Err(Error::Argument(m)) if m.contains("probe")));
    assert!(matches!(
        frf(&sys, 0.0, (0, Dof::Z), (0, Dof::X), &[1.0], FrfKind::Receptance),
        Err(Error::Argument(m)) if m.contains("input")
    ));
    assert!(frf(
        &sys,
        0.0,
        (0, Dof::X),
        (0, Dof::X),
        &[-1.0],
        FrfKind::Receptance
    )
    .is_err());
}
