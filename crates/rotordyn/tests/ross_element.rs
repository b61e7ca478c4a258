//! The 12×12 shaft-element matrices against ROSS 2.3.0's for the same elements
//! (tests/data/ross/{uniform,conical}_element.json, from bench/ross/shaft_reference.py).
//! Both use the DOF order [x, y, z, rx, ry, rz] per node.

use rotordyn::elements::shaft::{shaft_matrices, shear_parameter};
use rotordyn::model::{Material, ShaftElement};
use serde_json::Value;

mod common;
use common::ross_json as load;

fn element(d: &Value) -> ShaftElement {
    let f = |k: &str| d[k].as_f64().unwrap();
    let m = &d["material"];
    ShaftElement {
        node: 0,
        length: f("L"),
        id_left: f("idl"),
        od_left: f("odl"),
        id_right: f("idr"),
        od_right: f("odr"),
        material: Material {
            name: "m".into(),
            e: m["E"].as_f64().unwrap(),
            g: m["G_s"].as_f64().unwrap(),
            rho: m["rho"].as_f64().unwrap(),
        },
        shear: true,
        rotary_inertia: true,
        gyroscopic: true,
        shear_coefficient: None,
        alpha: 0.0,
        beta: 0.0,
        axial_force: 0.0,
        tag: "e".into(),
    }
}

/// Largest entry difference relative to the largest entry of the ROSS matrix.
fn rel_diff(ours: &[[f64; 12]; 12], theirs: &Value) -> f64 {
    let mut max = 0.0f64;
    let mut diff = 0.0f64;
    for i in 0..12 {
        for j in 0..12 {
            let t = theirs[i][j].as_f64().unwrap();
            max = max.max(t.abs());
            diff = diff.max((ours[i][j] - t).abs());
        }
    }
    diff / max
}

#[test]
fn uniform_element_equals_ross() {
    let d = load("uniform_element.json");
    let e = element(&d);
    assert!((shear_parameter(&e) / d["phi"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let s = shaft_matrices(&e);
    // Same closed-form element: agreement to round-off (1e-12 of the largest entry).
    assert!(
        rel_diff(&s.k, &d["K"]) < 1e-12,
        "K {:e}",
        rel_diff(&s.k, &d["K"])
    );
    assert!(
        rel_diff(&s.m, &d["M"]) < 1e-12,
        "M {:e}",
        rel_diff(&s.m, &d["M"])
    );
    assert!(
        rel_diff(&s.g, &d["G"]) < 1e-12,
        "G {:e}",
        rel_diff(&s.g, &d["G"])
    );
}

#[test]
fn conical_element_bending_is_close_to_ross() {
    // Different conical formulations (exact taper by quadrature with the mean-section φ here,
    // Genta & Gugliotta with mid-section properties in ROSS): the bending stiffness and mass
    // agree to 1 % of the largest entry. Not compared: ROSS's axial and torsional matrices
    // use the mid-section for both ends (its axial mass sums to 5.827 kg for a 5.623 kg
    // element; ours is exact, see elements::shaft tests), and its conical G is not twice its
    // own rotary-inertia matrix (entries differ by up to 12 %), whereas ours is by construction.
    let d = load("conical_element.json");
    let s = shaft_matrices(&element(&d));
    let lat = [0usize, 1, 3, 4, 6, 7, 9, 10];
    for (name, ours) in [("K", &s.k), ("M", &s.m)] {
        let (mut max, mut diff) = (0.0f64, 0.0f64);
        for &i in &lat {
            for &j in &lat {
                let t = d[name][i][j].as_f64().unwrap();
                max = max.max(t.abs());
                diff = diff.max((ours[i][j] - t).abs());
            }
        }
        assert!(diff / max < 1e-2, "{name}: {:e}", diff / max);
    }
}

#[test]
fn cowper_coefficients_equal_ross() {
    // ROSS's Cowper values for solid and hollow sections and three Poisson's ratios. (Its
    // "hutchinson" values use (1+ν) instead of Hutchinson's (1+ν)², see docs/model-format.md.)
    let d = load("shear_coefficients.json");
    let mut n = 0;
    for e in d["entries"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["method"] == "cowper")
    {
        let ratio = e["idl"].as_f64().unwrap() / e["odl"].as_f64().unwrap();
        let k = rotordyn::elements::section::cowper_shear_coefficient(
            e["poisson"].as_f64().unwrap(),
            ratio,
        );
        assert!(
            (k / e["kappa"].as_f64().unwrap() - 1.0).abs() < 1e-12,
            "{e}"
        );
        n += 1;
    }
    assert_eq!(n, 12);
}
