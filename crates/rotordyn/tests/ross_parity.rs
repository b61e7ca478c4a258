//! What ROSS users rely on (issue 15): axial bearing coefficients, stress stiffening, the
//! standstill critical speed map, tables held at their ends, rotors on "rigid" 1e20 N/m
//! supports and ROSS 3.x bearing-table keys. Closed forms, and ROSS 2.3.0's results on its own
//! test rotors (`bench/ross/export_parity.py`, stored in tests/data/ross).

use rotordyn::analysis::{modal, ucs, ModalOptions, ModeKind, UcsMap, UcsOptions};
use rotordyn::assembly::RotorSystem;
use rotordyn::model::{examples, BearingKind, DofSelection, Model};
use std::f64::consts::PI;

mod common;
use common::{floats, ross_data, ross_json};

fn lateral_frequencies(model: &Model, speed: f64) -> Vec<f64> {
    let sys = RotorSystem::assemble(model).unwrap();
    modal(&sys, &ModalOptions::default().at(speed))
        .unwrap()
        .flexible()
        .filter(|m| m.kind == ModeKind::Lateral)
        .map(|m| m.natural_frequency_rad_s)
        .collect()
}

/// A short, stiff steel shaft (0.2 m, 0.1 m diameter) with a 20 kg disk on two radial
/// bearings; the left one also carries the thrust stiffness `kzz`.
fn thrust_rotor(kzz: f64) -> String {
    format!(
        r#"
[materials.steel]
E = 211e9
G = 81.2e9
rho = 7810.0

[[shaft]]
length = 0.2
od = 0.1
material = "steel"
elements = 2

[[disk]]
node = 1
mass = 20.0
Id = 0.1
Ip = 0.2

[[bearing]]
node = 0
kxx = 1e7
kzz = {kzz}
czz = 0.0

[[bearing]]
node = 2
kxx = 1e7
"#
    )
}

#[test]
fn thrust_stiffness_gives_the_rigid_rotor_axial_mode() {
    let k = 1e5;
    let model = Model::from_toml_str(&thrust_rotor(k), "thrust.toml").unwrap();
    let sys = RotorSystem::assemble(&model).unwrap();
    let r = modal(&sys, &ModalOptions::default().at(0.0)).unwrap();
    let axial: Vec<_> = r
        .modes
        .iter()
        .filter(|m| m.kind == ModeKind::Axial)
        .collect();
    assert!(
        axial.iter().all(|m| !m.rigid_body),
        "axial mode reported rigid"
    );
    let m_total = 20.0 + 7810.0 * PI * 0.1f64.powi(2) / 4.0 * 0.2;
    let want = (k / m_total).sqrt();
    let got = axial[0].natural_frequency_rad_s;
    // The shaft's own axial compliance, k/(EA/L) = 1.2e-5, lowers the frequency by less than
    // that fraction; 2e-5 leaves round-off room and fails on any other mass or stiffness.
    assert!((got / want - 1.0).abs() < 2e-5, "{got} vs {want}");
    // A ROSS file with the same kzz reads it the same way.
    let ross = r#"
["ShaftElement_0"]
L = 0.1
idl = 0.0
odl = 0.1
idr = 0.0
odr = 0.1
n = 0
[ShaftElement_0.material]
name = "steel"
rho = 7810.0
E = 211e9
G_s = 81.2e9
["ShaftElement_1"]
L = 0.1
idl = 0.0
odl = 0.1
idr = 0.0
odr = 0.1
n = 1
[ShaftElement_1.material]
name = "steel"
rho = 7810.0
E = 211e9
G_s = 81.2e9
["DiskElement_0"]
n = 1
m = 20.0
Id = 0.1
Ip = 0.2
["BearingElement_0"]
n = 0
kxx = [1e7]
kyy = [1e7]
kzz = [1e5]
czz = [0]
["BearingElement_1"]
n = 2
kxx = [1e7]
kyy = [1e7]
"#;
    let rm = Model::from_toml_str(ross, "thrust_ross.toml").unwrap();
    assert_eq!(rm.bearings[0].axial, model.bearings[0].axial);
}

#[test]
fn pinned_beam_under_axial_load_and_buckling() {
    // Euler–Bernoulli pinned–pinned beam (shear and rotary inertia off), lateral DOFs only:
    // ω² = ω0² (1 + P L²/(π² EI)), and ω → 0 at the Euler load P = −π² EI/L².
    let (l, d, n): (f64, f64, usize) = (1.5, 0.05, 24);
    let steel = examples::steel();
    let ei = steel.e * PI * d.powi(4) / 64.0;
    let p_euler = PI * PI * ei / (l * l);
    let beam = |p: f64| {
        let mut m = examples::pinned_beam(l, d, n);
        for e in &mut m.shaft {
            e.gyroscopic = false;
            e.shear = false;
            e.rotary_inertia = false;
            e.axial_force = p;
        }
        m.dofs = DofSelection {
            lateral: true,
            torsion: false,
            axial: false,
        };
        m
    };
    let w0 = lateral_frequencies(&beam(0.0), 0.0)[0];
    for ratio in [0.5, 2.0, -0.5, -0.9] {
        let w = lateral_frequencies(&beam(ratio * p_euler), 0.0)[0];
        let want = 1.0 + ratio;
        // The consistent geometric stiffness of 24 cubic elements and the pins' finite
        // stiffness (1e-7 of the beam's) leave under 1e-6 in (ω/ω0)²; 1e-5 keeps margin.
        assert!(
            ((w / w0).powi(2) - want).abs() < 1e-5,
            "P = {ratio} P_E: (ω/ω0)² = {} vs {want}",
            (w / w0).powi(2)
        );
    }
    // Just below the buckling load the first pair is nearly static; just above it is gone
    // (a real, diverging root) and the lowest oscillating pair is the second mode:
    // (ω_n/ω0)² = n⁴ + n² P/P_E with n = 2.
    let w = lateral_frequencies(&beam(-0.999 * p_euler), 0.0)[0];
    assert!(
        ((w / w0).powi(2) - 0.001).abs() < 1e-5,
        "{}",
        (w / w0).powi(2)
    );
    let w = lateral_frequencies(&beam(-1.001 * p_euler), 0.0)[0];
    let second = 4.0 * (4.0 - 1.001); // (ω2/ω0)² = n⁴ − n² P/P_E for n = 2
    assert!(
        ((w / w0).powi(2) / second - 1.0).abs() < 1e-4,
        "{}",
        (w / w0).powi(2)
    );
}

/// ROSS 2.3.0's frequencies of its test rotor at 4000 rpm against ours, lateral modes.
fn ross_loaded(name: &str, key: &str, tol: f64) {
    let refs = ross_json("parity_reference.json");
    let r = &refs[name];
    let model = Model::from_file(ross_data(&format!("{name}.toml"))).unwrap();
    let ours = lateral_frequencies(&model, r["speed_rad_s"].as_f64().unwrap());
    // ROSS's sixth mode (650.41 rad/s, the same with and without the load) is torsional.
    let want = &floats(&r[key])[..5];
    for (i, (a, b)) in ours.iter().zip(want).enumerate() {
        assert!(
            (a / b - 1.0).abs() < tol,
            "{name} mode {i}: {a} vs ROSS {b}"
        );
    }
}

#[test]
fn axial_force_rotor_matches_ross() {
    // ROSS's test_axial_force: 100 kN tension on every element raises the first pair from
    // 85.39 to 93.42 rad/s. The unloaded rotor agrees with ROSS to ~1e-9 (ross_import); the
    // same geometric stiffness ∫N'ᵀN' leaves the loaded one within 1e-6.
    ross_loaded("axial_force", "wn", 1e-6);
}

#[test]
fn conical_rotor_on_rigid_supports_keeps_its_bending_pairs() {
    // ROSS's test_rotor_conical_frequencies: 1e20 N/m supports. The lowest pair is 1630.75
    // rad/s in ROSS (it was lost to the rigid-mode threshold here: 43 448 rad/s came first).
    // Four elements of a 10:1 cone are a coarse mesh in both codes: the same cone in 64
    // elements converges to 1558 rad/s; ours (exact taper) give 1646, ROSS's (Genta &
    // Gugliotta) 1631, so the two discretisation errors differ by 1 %: 1.2e-2 relative.
    let refs = ross_json("parity_reference.json");
    let model = Model::from_file(ross_data("conical_rigid.toml")).unwrap();
    let ours = lateral_frequencies(&model, 0.0);
    let want = floats(&refs["conical_rigid"]["wn"]);
    for (i, (a, b)) in ours.iter().zip(&want).enumerate() {
        assert!((a / b - 1.0).abs() < 1.2e-2, "mode {i}: {a} vs ROSS {b}");
    }
}

#[test]
fn ross_2x_and_3x_table_keys_read_alike_and_match_ross() {
    let m2 = Model::from_file(ross_data("table_2x.toml")).unwrap();
    let m3 = Model::from_file(ross_data("table_3x.toml")).unwrap();
    assert_eq!(m2.bearings, m3.bearings);
    assert_eq!(m2.bearings[0].speeds, vec![314.0, 400.0, 500.0, 600.0]);
    // At a table point ROSS's spline and our linear interpolation give the same coefficients,
    // and the unloaded rotors agree to ~1e-9 (ross_import): 1e-7 relative.
    let refs = ross_json("parity_reference.json");
    let want = floats(&refs["table_2x"]["wn"]);
    for m in [&m2, &m3] {
        let ours = lateral_frequencies(m, 400.0);
        for (i, (a, b)) in ours.iter().zip(&want).enumerate() {
            assert!((a / b - 1.0).abs() < 1e-7, "mode {i}: {a} vs ROSS {b}");
        }
    }
    // Below the table (starts at 314 rad/s) the end values hold: kxx stays 2e6 N/m at
    // 200 rad/s where linear extrapolation gave 2.66e6 and a falling table would go negative.
    let (k, _, _) = m2.bearings[0].coefficients_at(200.0);
    assert_eq!(k[0], 2.0e6);
    let sys = RotorSystem::assemble(&m2).unwrap();
    let w = sys.table_warnings(200.0, 200.0);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("314") && w[0].contains("200"), "{}", w[0]);
}

#[test]
fn ross_3x_whirl_frequency_tables_are_refused_clearly() {
    let text = std::fs::read_to_string(ross_data("table_3x.toml"))
        .unwrap()
        .replacen(
            "speed = [ 314.0, 400.0, 500.0, 600.0,]",
            "speed = [ 314.0, 400.0, 500.0, 600.0,]\nfrequency = [ 100.0, 200.0, 300.0, 400.0,]",
            1,
        );
    let e = Model::from_toml_str(&text, "t.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("frequency") && e.contains("whirl"), "{e}");
}

#[test]
fn standstill_map_is_the_modal_frequencies_and_ignores_seals() {
    // At each stiffness the standstill map is the undamped natural frequencies at speed 0
    // (an independent path: the modal analysis of the model with those bearings), seals
    // dropped from both.
    let mut model = examples::friswell_5_9_1(6);
    let mut seal = rotordyn::model::Bearing::isotropic(3, 0.0, 0.0, "seal");
    seal.kind = BearingKind::Seal;
    seal.speeds = vec![314.0, 600.0];
    seal.k[0] = rotordyn::model::Coefficient::Table(vec![2e6, -1e6]);
    seal.k[3] = rotordyn::model::Coefficient::Table(vec![2e6, -1e6]);
    model.bearings.push(seal);
    let sys = RotorSystem::assemble(&model).unwrap();
    let ks = [1e6, 1e8];
    let u = ucs(
        &sys,
        &UcsOptions {
            stiffness: ks.to_vec(),
            n_modes: 3,
            map: UcsMap::Standstill,
        },
    )
    .unwrap();
    for (i, &k) in ks.iter().enumerate() {
        let mut m = examples::friswell_5_9_1(6);
        for b in &mut m.bearings {
            *b = rotordyn::model::Bearing::isotropic(b.node, k, 0.0, &b.tag);
        }
        m.dofs.torsion = false;
        m.dofs.axial = false;
        let want: Vec<f64> = lateral_frequencies(&m, 0.0)
            .into_iter()
            .step_by(2)
            .collect();
        for mode in 0..3 {
            let got = u.critical_speeds_rad_s[mode][i];
            // Two eigensolvers (Hermitian Cholesky here, balanced QR in modal): 1e-8.
            assert!(
                (got / want[mode] - 1.0).abs() < 1e-8,
                "k = {k}: mode {mode}: {got} vs {}",
                want[mode]
            );
        }
    }
    // The synchronous map runs on the same model with the seal too.
    assert!(ucs(&sys, &UcsOptions::default()).is_ok());
}

#[test]
fn torque_is_refused_with_a_clear_error() {
    // A torque-stiffened element tried here missed Greenhill's closed form (T_cr = 2πEI/L for
    // pinned ends) by 20 % and ROSS's test_torque by a factor 2 in the shift, so torque stays
    // refused rather than wrong.
    let e = Model::from_file(ross_data("torque.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("torque") && e.contains("not supported"), "{e}");
}
