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
            axial_force: 0.0,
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
        drives: vec![],
        dofs: DofSelection::default(),
        blades: vec![],
        flexible_disks: vec![],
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
        drives: vec![],
        dofs: DofSelection::default(),
        blades: vec![],
        flexible_disks: vec![],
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
        drives: vec![],
        dofs: DofSelection {
            lateral: true,
            torsion: false,
            axial: false,
        },
        blades: vec![],
        flexible_disks: vec![],
        nonlinear: Default::default(),
        lumped: None,
    }
}

/// Native TOML text of the Friswell rotor, as written by `rotordyn example friswell`.
pub const FRISWELL_TOML: &str = include_str!("../../../../examples/friswell_5_9_1.toml");

/// The seed paper's blade–rotor–bearing system in lumped form: two bearing stations, one
/// disk, four in-plane Ti-6Al-4V blades (values of a small aero-engine compressor stage on a
/// rig; the paper gives none). The same model as [`BRSB_TOML`] (sources in its comments).
pub fn brsb() -> Model {
    use super::blades::BladeRow;
    use super::lumped::{LumpedModel, STANDARD_GRAVITY};
    use crate::elements::blade::{BladeGeometry, Direction};
    let n = 4;
    let (e, nu) = (110e9, 0.34);
    let row = BladeRow {
        tag: "blades".into(),
        angles: (0..n)
            .map(|i| std::f64::consts::TAU * i as f64 / n as f64)
            .collect(),
        geometry: BladeGeometry {
            length: 0.15,
            root_radius: 0.12,
            width_root: 0.012,
            width_tip: 0.006,
            thickness_root: 0.05,
            thickness_tip: 0.04,
            e,
            g: e / (2.0 * (1.0 + nu)),
            rho: 4430.0,
            elements: 8,
            shear: true,
            rotary_inertia: true,
        },
        direction: Direction::InPlane,
        stagger: None,
        alpha: 0.0,
        beta: 2e-7,
        e_factors: vec![1.0; n],
        mass_factors: vec![1.0; n],
    };
    Model {
        name: "BRSB: four-blade lumped blade-rotor-bearing system".into(),
        shaft: vec![],
        disks: vec![],
        point_masses: vec![],
        bearings: vec![],
        drives: vec![],
        dofs: DofSelection::default(),
        blades: vec![],
        flexible_disks: vec![],
        nonlinear: brsb_nonlinear(),
        lumped: Some(LumpedModel {
            m1: 3.0,
            m2: 12.0,
            m3: 3.0,
            j: 0.0864,
            e: 5e-6,
            e_phase: 0.0,
            k13: 3e7,
            k23: 3e7,
            kb1: [1e7, 1e7],
            kb3: [1e7, 1e7],
            c1: 1000.0,
            c2: 20.0,
            c3: 1000.0,
            k_phi: 2.0e5,
            c_t: 2.0,
            gravity: STANDARD_GRAVITY,
            blades: Some(row),
        }),
    }
}

/// The SFDs at both stations and the casing of [`brsb`] (as in [`BRSB_TOML`]).
fn brsb_nonlinear() -> super::nonlinear::NonlinearSpecs {
    use super::nonlinear::{BladeRubSpec, CasingGap, NonlinearSpecs, SfdSpec};
    use crate::elements::blade_rub::BladeRubParams;
    use crate::elements::contact::{Penalty, DEFAULT_DAMPING_DEPTH};
    use crate::elements::rub::Friction;
    use crate::elements::sfd::SfdParams;
    let sfd = |i: usize, node: usize| SfdSpec {
        node,
        tag: format!("SFD {node}"),
        location: format!("brsb.toml: sfd {i}"),
        params: SfdParams::new(0.05, 0.02, 2e-4, 0.01, 1e9),
    };
    NonlinearSpecs {
        sfd: vec![sfd(0, 1), sfd(1, 3)],
        blade_rub: vec![BladeRubSpec {
            stage: None,
            tag: "casing".into(),
            location: "brsb.toml: blade_rub 0".into(),
            gap: CasingGap::Clearance(1e-4),
            params: BladeRubParams {
                clearance: 0.0,
                contact: Penalty {
                    stiffness: 2e6,
                    damping: 0.0,
                    depth: DEFAULT_DAMPING_DEPTH,
                },
                friction: 0.15,
                model: Friction::Smooth,
                v_eps: crate::elements::rub::DEFAULT_V_EPS,
                offset: [0.0, 0.0],
                ovality: 0.0,
                ovality_angle: 0.0,
            },
        }],
        ..Default::default()
    }
}

/// [`brsb`] as the transient benchmark of docs/benchmarks.md (scipy comparison): housing
/// contact 1e8 N/m in both SFDs, and a tighter casing (clearance 20 µm, centre 15 µm below
/// the axis, friction 0.1) so that the blades touch it within ten revolutions.
pub fn brsb_rub_benchmark() -> Model {
    use super::nonlinear::CasingGap;
    use crate::elements::sfd::SfdParams;
    let mut m = brsb();
    for s in &mut m.nonlinear.sfd {
        s.params = SfdParams::new(0.05, 0.02, 2e-4, 0.01, 1e8);
    }
    for r in &mut m.nonlinear.blade_rub {
        r.gap = CasingGap::Clearance(2e-5);
        r.params.friction = 0.1;
        r.params.offset = [0.0, -1.5e-5];
    }
    m
}

/// Native TOML text of [`brsb`], as written by `rotordyn example brsb`.
pub const BRSB_TOML: &str = include_str!("../../../../examples/brsb.toml");

/// A fan rotor with a flexible (hub-web-rim) disk: Friswell 5.9.1 with disk 2 flexible.
pub const FAN_DISK_TOML: &str = include_str!("../../../../examples/fan_disk.toml");

/// ROSS's 336-DOF centrifugal compressor (`compressor_example()` of ROSS 2.3.0), as ROSS saves
/// it: a file in ROSS's format with speed-dependent bearing tables and seals.
pub const ROSS_COMPRESSOR_TOML: &str = include_str!("../../../../tests/data/ross/compressor.toml");

/// A rotor on two squeeze-film dampers with centring springs, for harmonic balance and sweeps.
pub const SFD_ROTOR_TOML: &str = include_str!("../../../../examples/sfd_rotor.toml");

/// The Duffing oscillator μq̈ + cq̇ + κq + γq³ = P cos Ωt as a one-node (Jeffcott) model with a
/// cubic spring, the harmonic-balance benchmark problem.
pub const DUFFING_TOML: &str = include_str!("../../../../bench/nlvib/duffing.toml");

/// A Helmholtz–Duffing oscillator (lengths in mm) with two period doublings near Ω = 1.91 and
/// 2.08 rad/s, the period-doubling test problem of harmonic balance and sweeps.
pub const PERIOD_DOUBLING_TOML: &str = include_str!("../../../../tests/data/period_doubling.toml");
