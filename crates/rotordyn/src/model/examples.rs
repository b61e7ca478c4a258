//! Built-in example models.

use super::{Bearing, Disk, DofSelection, Material, Model, ShaftElement};

/// Steel of Friswell et al. (2010): E = 211 GPa, G = 81.2 GPa, ρ = 7810 kg/m³.
pub fn steel() -> Material {
    Material {
        name: "steel".into(),
        e: 211e9,
        g: 81.2e9,
        rho: 7810.0,
    }
}

/// A uniform solid shaft of `n` equal Timoshenko elements.
pub fn uniform_shaft(
    length: f64,
    diameter: f64,
    n: usize,
    material: &Material,
) -> Vec<ShaftElement> {
    (0..n)
        .map(|i| ShaftElement {
            node: i,
            length: length / n as f64,
            id_left: 0.0,
            od_left: diameter,
            id_right: 0.0,
            od_right: diameter,
            material: material.clone(),
            shear: true,
            rotary_inertia: true,
            gyroscopic: true,
            shear_coefficient: None,
            alpha: 0.0,
            beta: 0.0,
            tag: format!("shaft {i}"),
        })
        .collect()
}

/// Friswell et al. (2010) example 5.9.1: 1.5 m shaft, two disks, two isotropic bearings.
///
/// `elements` must be a multiple of 6 so that the disks (z = 0.5, 1.0 m) fall on nodes.
pub fn friswell_5_9_1(elements: usize) -> Model {
    assert!(
        elements % 6 == 0 && elements > 0,
        "elements must be a multiple of 6"
    );
    let steel = steel();
    let per = elements / 6;
    Model {
        name: "Friswell et al. (2010) example 5.9.1".into(),
        shaft: uniform_shaft(1.5, 0.05, elements, &steel),
        disks: vec![
            Disk::from_geometry(2 * per, 0.07, 0.28, 0.05, steel.rho, "disk 1"),
            Disk::from_geometry(4 * per, 0.07, 0.35, 0.05, steel.rho, "disk 2"),
        ],
        point_masses: vec![],
        bearings: vec![
            Bearing::isotropic(0, 1e6, 0.0, "bearing 1"),
            Bearing::isotropic(elements, 1e6, 0.0, "bearing 2"),
        ],
        dofs: DofSelection::default(),
        blades: vec![],
        nonlinear: Default::default(),
        lumped: None,
    }
}

/// A uniform solid steel shaft of `elements` elements on two practically rigid pins at its
/// ends (isotropic springs 1e7 times the shaft's own stiffness 48EI/L³), for beam-theory checks.
pub fn pinned_beam(length: f64, diameter: f64, elements: usize) -> Model {
    let steel = steel();
    let ei = steel.e * std::f64::consts::PI * diameter.powi(4) / 64.0;
    let pin = 1e7 * 48.0 * ei / length.powi(3);
    Model {
        name: "pinned beam".into(),
        shaft: uniform_shaft(length, diameter, elements, &steel),
        disks: vec![],
        point_masses: vec![],
        bearings: vec![
            Bearing::isotropic(0, pin, 0.0, "a"),
            Bearing::isotropic(elements, pin, 0.0, "b"),
        ],
        dofs: DofSelection::default(),
        blades: vec![],
        nonlinear: Default::default(),
        lumped: None,
    }
}

/// A Jeffcott rotor: a disk of `mass` (Id = 0.1, Ip = 0.2 kg·m²) on a practically massless
/// stub (3e-8 kg) on an isotropic spring `k` and damper `c` to ground; lateral DOFs only.
pub fn jeffcott(mass: f64, k: f64, c: f64) -> Model {
    let light = Material {
        name: "light".into(),
        e: 2e11,
        g: 8e10,
        rho: 1e-3,
    };
    Model {
        name: "Jeffcott rotor".into(),
        shaft: uniform_shaft(0.1, 0.02, 1, &light),
        disks: vec![Disk {
            node: 0,
            mass,
            id: 0.1,
            ip: 0.2,
            tag: "disk".into(),
        }],
        point_masses: vec![],
        bearings: vec![Bearing::isotropic(0, k, c, "spring")],
        dofs: DofSelection {
            lateral: true,
            torsion: false,
            axial: false,
        },
        blades: vec![],
        nonlinear: Default::default(),
        lumped: None,
    }
}

/// Native TOML text of the Friswell rotor, as written by `rotordyn example friswell`.
pub const FRISWELL_TOML: &str = include_str!("../../../../examples/friswell_5_9_1.toml");
