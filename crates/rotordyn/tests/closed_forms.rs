//! Modal results against closed forms: Jeffcott rotor (REFERENCES §3), simply supported
//! Timoshenko beam, mesh convergence, and the critical speed map against the Campbell diagram.

use rotordyn::analysis::{
    campbell, modal, ucs, CampbellOptions, ModalOptions, ModeKind, UcsOptions, Whirl,
};
use rotordyn::assembly::RotorSystem;
use rotordyn::model::{examples, Bearing, DofSelection, Material, Model};
use std::f64::consts::PI;

fn jeffcott(k: f64, c: f64) -> Model {
    examples::jeffcott(10.0, k, c)
}

#[test]
fn jeffcott_frequency_and_damping() {
    // REFERENCES §3: m = 10 kg, k = 1e6 N/m, ζ = 0.05 gives ω_n = 316.228 rad/s.
    let (m, k, zeta) = (10.0, 1e6, 0.05);
    let c = 2.0 * zeta * (k * m as f64).sqrt();
    let sys = RotorSystem::assemble(&jeffcott(k, c)).unwrap();
    for speed in [0.0, 300.0] {
        let r = modal(&sys, &ModalOptions::default().at(speed)).unwrap();
        let lowest: Vec<_> = r.flexible().take(2).collect();
        for mode in lowest {
            // The stub adds 3e-8 kg: 1e-8 relative covers it with round-off to spare.
            assert!((mode.natural_frequency_rad_s / (k / m).sqrt() - 1.0).abs() < 1e-8);
            assert!((mode.natural_frequency_rad_s - 316.228).abs() < 5e-4);
            assert!((mode.damping_ratio - zeta).abs() < 1e-8);
            let logdec = 2.0 * PI * zeta / (1.0 - zeta * zeta).sqrt();
            assert!((mode.log_dec - logdec).abs() < 1e-7);
            assert!(
                (mode.damped_frequency_rad_s - (k / m).sqrt() * (1.0 - zeta * zeta).sqrt()).abs()
                    < 1e-5
            );
        }
    }
}

/// Lowest root ω of the simply supported Timoshenko beam, mode n (shear and rotary inertia):
/// EI k⁴ − ρA ω² − (ρI + ρEI/(κG)) k² ω² + ρ²I/(κG) ω⁴ = 0, k = nπ/L.
fn timoshenko_ss(n: usize, l: f64, d: f64, mat: &Material, kappa: f64) -> f64 {
    let a = PI * d * d / 4.0;
    let i = PI * d.powi(4) / 64.0;
    let kn = n as f64 * PI / l;
    let (e, g, rho) = (mat.e, mat.g, mat.rho);
    let qa = rho * rho * i / (kappa * g);
    let qb = -(rho * a + (rho * i + rho * e * i / (kappa * g)) * kn * kn);
    let qc = e * i * kn.powi(4);
    let w2 = (-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    w2.sqrt()
}

/// The pinned steel beam without gyroscopics, lateral DOFs only. The pins are 1e7 times the
/// beam's own stiffness 48EI/L³ (stiffer pins only add round-off to the lowest eigenvalues).
fn pinned_beam(l: f64, d: f64, elements: usize) -> Model {
    let mut m = examples::pinned_beam(l, d, elements);
    for e in &mut m.shaft {
        e.gyroscopic = false;
    }
    m.dofs = DofSelection {
        lateral: true,
        torsion: false,
        axial: false,
    };
    m
}

fn pinned_frequencies(l: f64, d: f64, elements: usize, shear: bool) -> Vec<f64> {
    let mut model = pinned_beam(l, d, elements);
    for e in &mut model.shaft {
        e.shear = shear;
        e.rotary_inertia = shear;
    }
    let sys = RotorSystem::assemble(&model).unwrap();
    let r = modal(&sys, &ModalOptions::default().at(0.0)).unwrap();
    // Each frequency appears twice (x and y planes); keep one of each pair.
    r.flexible()
        .map(|m| m.natural_frequency_rad_s)
        .step_by(2)
        .take(3)
        .collect()
}

#[test]
fn simply_supported_timoshenko_beam() {
    // The interdependent Timoshenko element converges as h² once φ = 12EI/(κGAL²) ≫ 1 (its
    // shape functions tend to linear ones), so compare the Richardson extrapolation of the
    // 80- and 160-element results with the closed form, and check the order itself.
    let steel = examples::steel();
    let kappa = rotordyn::elements::section::cowper_shear_coefficient(steel.poisson(), 0.0);
    // Slender (L/D = 30) and stubby (L/D = 4) beams: shear and rotary inertia matter in the second.
    for (l, d) in [(1.5, 0.05), (0.4, 0.1)] {
        let f40 = pinned_frequencies(l, d, 40, true);
        let f80 = pinned_frequencies(l, d, 80, true);
        let f160 = pinned_frequencies(l, d, 160, true);
        for n in 0..3 {
            let want = timoshenko_ss(n + 1, l, d, &steel, kappa);
            let order = ((f40[n] - f80[n]) / (f80[n] - f160[n])).log2();
            assert!(
                (order - 2.0).abs() < 0.35,
                "L/D = {}: mode {n}: observed order {order}",
                l / d
            );
            let extrapolated = f160[n] + (f160[n] - f80[n]) / 3.0;
            // Remaining O(h⁴) terms and the pins' finite stiffness (1e-7 of the beam's) stay
            // below 1e-6 relative.
            assert!(
                (extrapolated / want - 1.0).abs() < 1e-6,
                "L/D = {}: mode {n}: {extrapolated} vs {want}",
                l / d
            );
        }
    }
}

#[test]
fn euler_bernoulli_limit_converges_as_h4() {
    // Shear and rotary inertia off: cubic Hermite elements, error ratio 16 per halving.
    let (l, d) = (1.5, 0.05);
    let steel = examples::steel();
    let (a, i) = (PI * d * d / 4.0, PI * d.powi(4) / 64.0);
    let exact: Vec<f64> = (1..=3)
        .map(|k| (k as f64 * PI / l).powi(2) * (steel.e * i / (steel.rho * a)).sqrt())
        .collect();
    // Coarse meshes keep the discretisation error (≥ 1e-6) far above the pins' effect (1e-7).
    let (f6, f12) = (
        pinned_frequencies(l, d, 6, false),
        pinned_frequencies(l, d, 12, false),
    );
    for n in 0..3 {
        let ratio = (f6[n] / exact[n] - 1.0) / (f12[n] / exact[n] - 1.0);
        assert!((ratio - 16.0).abs() < 1.0, "mode {n}: error ratio {ratio}");
    }
}

#[test]
fn rotor_mesh_convergence() {
    // Friswell rotor refined 6 → 12 → 24 → 48 elements against 192: errors fall by at least
    // the h² rate (factor 4) at every refinement and 48 elements are within 1e-5.
    let freqs = |n: usize| -> Vec<f64> {
        let sys = RotorSystem::assemble(&examples::friswell_5_9_1(n)).unwrap();
        modal(&sys, &ModalOptions::default().at(400.0))
            .unwrap()
            .flexible()
            .filter(|m| m.kind == ModeKind::Lateral)
            .take(6)
            .map(|m| m.natural_frequency_rad_s)
            .collect()
    };
    let fine = freqs(192);
    let errs: Vec<Vec<f64>> = [6, 12, 24, 48]
        .iter()
        .map(|&n| {
            freqs(n)
                .iter()
                .zip(&fine)
                .map(|(a, b)| (a / b - 1.0).abs())
                .collect()
        })
        .collect();
    for mode in 0..6 {
        for h in 0..2 {
            let ratio = errs[h][mode] / errs[h + 1][mode];
            assert!(
                ratio > 3.8,
                "mode {mode}: error ratio {ratio} between meshes {h} and {}",
                h + 1
            );
        }
        assert!(errs[3][mode] < 1e-5);
    }
}

#[test]
fn critical_speed_map_agrees_with_campbell_crossing() {
    let model = examples::friswell_5_9_1(6);
    let sys = RotorSystem::assemble(&model).unwrap();
    let u = ucs(
        &sys,
        &UcsOptions {
            stiffness: vec![1e6],
            n_modes: 2,
            ..Default::default()
        },
    )
    .unwrap();
    let speeds = rotordyn::units::linspace(0.0, 400.0, 41);
    let c = campbell(
        &sys,
        &CampbellOptions {
            speeds_rad_s: speeds.clone(),
            n_modes: 6,
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    let fwd: Vec<f64> = c
        .critical_speeds
        .iter()
        .filter(|k| k.whirl == Whirl::Forward && k.kind == ModeKind::Lateral)
        .map(|k| k.speed_rad_s)
        .collect();
    assert!(fwd.len() >= 2);
    for (i, w) in fwd.iter().take(2).enumerate() {
        let map = u.critical_speeds_rad_s[i][0];
        // Two independent methods (Hermitian synchronous problem vs. tracked crossing solved
        // by regula falsi to 1e-10); 1e-7 covers the crossing's stopping tolerance.
        assert!(
            (map / w - 1.0).abs() < 1e-7,
            "critical {i}: map {map} vs campbell {w}"
        );
    }
}

#[test]
fn critical_speeds_rise_with_bearing_stiffness() {
    let sys = RotorSystem::assemble(&examples::friswell_5_9_1(6)).unwrap();
    let u = ucs(&sys, &UcsOptions::default()).unwrap();
    for mode in &u.critical_speeds_rad_s {
        assert!(mode.windows(2).all(|w| w[1] >= w[0] * (1.0 - 1e-12)));
    }
    // Rigid-bearing limit of the first forward critical: a pinned-pinned shaft with disks is
    // stiffer than the 1e6 N/m case.
    assert!(u.critical_speeds_rad_s[0].last().unwrap() > &u.critical_speeds_rad_s[0][0]);
}

#[test]
fn rotor_on_a_pedestal_is_a_two_mass_chain() {
    // Disk m1 on bearing k1 to a pedestal m2 on its own spring k2 to ground:
    // m1 m2 ω⁴ − (m1 (k1 + k2) + m2 k1) ω² + k1 k2 = 0.
    let (m1, m2, k1, k2) = (10.0, 20.0, 1e6, 4e6);
    let mut model = jeffcott(k1, 0.0);
    let support = model.n_shaft_nodes();
    model.bearings[0].link = Some(support);
    model.point_masses.push(rotordyn::model::PointMass {
        node: support,
        mx: m2,
        my: m2,
        tag: "pedestal".into(),
    });
    let mut ground = Bearing::isotropic(support, k2, 0.0, "pedestal spring");
    ground.kind = rotordyn::model::BearingKind::Support;
    model.bearings.push(ground);
    model.validate("pedestal").unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let r = modal(&sys, &ModalOptions::default().at(0.0)).unwrap();
    let f: Vec<f64> = r.flexible().map(|m| m.natural_frequency_rad_s).collect();
    let (a, b, c) = (m1 * m2, -(m1 * (k1 + k2) + m2 * k1), k1 * k2);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let want = [
        ((-b - disc) / (2.0 * a)).sqrt(),
        ((-b + disc) / (2.0 * a)).sqrt(),
    ];
    // x and y planes give each frequency twice; the stub's 3e-8 kg allows 1e-8 relative.
    for (i, w) in want.iter().enumerate() {
        for got in [f[2 * i], f[2 * i + 1]] {
            assert!((got / w - 1.0).abs() < 1e-8, "mode {i}: {got} vs {w}");
        }
    }
}
