//! One modal entry point, `modal(&Rotor, &ModalOptions)`, for every rotor form, returning
//! one `Mode` type: finite-element modes without blade motion, bladed modes with it.

use rotordyn::analysis::modal::{modal, BladedMethod, ModalOptions};
use rotordyn::assembly::Rotor;
use rotordyn::model::examples;
use rotordyn::units::rpm_to_rad_s;

fn at(rpm: f64, n: usize) -> ModalOptions {
    ModalOptions {
        speed_rad_s: rpm_to_rad_s(rpm),
        n_modes: Some(n),
        ..Default::default()
    }
}

#[test]
fn modal_of_a_bladed_rotor_returns_the_same_mode_type_with_blades() {
    let rotor = Rotor::assemble(&examples::brsb()).unwrap();
    let r = modal(&rotor, &at(3000.0, 8)).unwrap();
    assert_eq!(r.method(), Some(BladedMethod::Coleman));
    assert!(r.modes.iter().all(|m| m.blades.is_some()));
    let v = serde_json::to_value(&r).unwrap();
    assert_eq!(v["method"], "coleman");
    assert!(v["notes"].is_array());
    let m = &v["modes"][0];
    for k in ["blade_energy_fraction", "frame", "inertial_frequency_rad_s"] {
        assert!(m.get(k).is_some(), "{k} missing in {m}");
    }
    // The flexible-disk field appears only where it has a value.
    assert!(m.get("nodal_diameters").is_none());
}

#[test]
fn modal_of_a_finite_element_rotor_has_no_blade_fields_and_equals_its_system() {
    let rotor = Rotor::assemble(&examples::friswell_5_9_1(6)).unwrap();
    let opts = at(4000.0, 8);
    let r = modal(&rotor, &opts).unwrap();
    let s = modal(rotor.fe().unwrap(), &opts).unwrap();
    assert!(r.bladed.is_none() && r.modes.iter().all(|m| m.blades.is_none()));
    for (a, b) in r.modes.iter().zip(&s.modes) {
        assert_eq!(a.natural_frequency_rad_s, b.natural_frequency_rad_s);
    }
    let v = serde_json::to_value(&r).unwrap();
    assert!(v.get("method").is_none() && v.get("notes").is_none());
    let m = v["modes"][0].as_object().unwrap();
    let keys: Vec<&str> = m.keys().map(String::as_str).collect();
    for k in [
        "eigenvalue_re",
        "eigenvalue_im",
        "natural_frequency_rad_s",
        "damped_frequency_rad_s",
        "damping_ratio",
        "log_dec",
        "whirl",
        "kind",
        "rigid_body",
        "nodal_diameters",
    ] {
        assert!(keys.contains(&k), "{k} missing");
    }
    assert_eq!(keys.len(), 10, "{keys:?}");
}
