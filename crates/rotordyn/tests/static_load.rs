//! Static analysis against equilibrium and beam theory.

use std::f64::consts::PI;

use rotordyn::analysis::static_load::{
    static_analysis, StaticLoad, StaticOptions, StaticResult, STANDARD_GRAVITY,
};
use rotordyn::assembly::RotorSystem;
use rotordyn::elements::shaft::shear_coefficient;
use rotordyn::model::{examples, Bearing, BearingKind, Coefficient, Model, PointMass};

fn run(model: &Model, opts: &StaticOptions) -> StaticResult {
    let sys = RotorSystem::assemble(model).unwrap();
    static_analysis(model, &sys, opts).unwrap()
}

fn shaft_mass(model: &Model) -> f64 {
    model
        .shaft
        .iter()
        .map(|e| e.material.rho * PI / 4.0 * (e.od_left.powi(2) - e.id_left.powi(2)) * e.length)
        .sum()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn friswell_reactions_from_moment_balance() {
    let model = examples::friswell_5_9_1(6);
    let r = run(&model, &StaticOptions::default());
    let g = STANDARD_GRAVITY;
    let (m1, m2) = (model.disks[0].mass, model.disks[1].mass);
    let ms = shaft_mass(&model);
    let w = (m1 + m2 + ms) * g;
    // Two supports: statically determinate. Moments about bearing 1 (z = 0), bearing 2 at 1.5 m.
    let r2 = (m1 * g * 0.5 + m2 * g * 1.0 + ms * g * 0.75) / 1.5;
    let r1 = w - r2;
    // Round-off only: equilibrium is exact in the discrete model.
    assert!(
        rel(r.total_weight_n, w) < 1e-12,
        "{} vs {w}",
        r.total_weight_n
    );
    let b = &r.bearing_reactions;
    assert!(rel(b[0].fy_n, r1) < 1e-9, "{} vs {r1}", b[0].fy_n);
    assert!(rel(b[1].fy_n, r2) < 1e-9, "{} vs {r2}", b[1].fy_n);
    assert!(b[0].fx_n.abs() < 1e-9 * w && b[1].fx_n.abs() < 1e-9 * w);
    // The rotor sags (gravity −y) and bearing displacement is R/k.
    assert!(rel(r.nodes[0].y_m, -r1 / 1e6) < 1e-9);
    assert!(r.nodes.iter().all(|n| n.y_m < 0.0));
}

/// Friswell rotor on bearings linked to pedestals (point masses) on support springs.
fn on_pedestals(mass: f64) -> Model {
    let mut model = examples::friswell_5_9_1(6);
    let ns = model.n_shaft_nodes();
    for (i, b) in model.bearings.iter_mut().enumerate() {
        b.link = Some(ns + i);
    }
    for i in 0..2 {
        let mut s = Bearing::isotropic(ns + i, 5e7, 0.0, &format!("pedestal {i}"));
        s.kind = BearingKind::Support;
        model.bearings.push(s);
        model.point_masses.push(PointMass {
            node: ns + i,
            mx: mass,
            my: mass,
            tag: format!("pedestal mass {i}"),
        });
    }
    model.validate("test").unwrap();
    model
}

#[test]
fn pedestal_springs_carry_pedestal_mass() {
    let mp = 20.0;
    let model = on_pedestals(mp);
    let r = run(&model, &StaticOptions::default());
    let g = STANDARD_GRAVITY;
    let rotor = (model.disks.iter().map(|d| d.mass).sum::<f64>() + shaft_mass(&model)) * g;
    let sum = |kind: BearingKind| -> f64 {
        r.bearing_reactions
            .iter()
            .filter(|b| b.kind == kind)
            .map(|b| b.fy_n)
            .sum()
    };
    // Bearings carry the rotor; the pedestal springs carry rotor and pedestals (round-off).
    assert!(rel(sum(BearingKind::Bearing), rotor) < 1e-9);
    assert!(rel(sum(BearingKind::Support), rotor + 2.0 * mp * g) < 1e-9);
    assert!(rel(r.total_weight_n, rotor + 2.0 * mp * g) < 1e-12);
    assert_eq!(r.support_nodes.len(), 2);
    assert!(r.support_nodes.iter().all(|s| s.y_m < 0.0));
}

#[test]
fn cross_coupled_bearing_stiffness_at_speed_is_used_as_is() {
    // kxy = −kyx, linear in speed; at 50 rad/s it is 3e5 N/m. The reactions are statically
    // determinate, so each bearing's displacement must be K_b⁻¹(−R) with the full K_b (its
    // symmetric part alone would give no x displacement).
    let mut model = examples::friswell_5_9_1(6);
    for b in &mut model.bearings {
        b.speeds = vec![0.0, 100.0];
        b.k[1] = Coefficient::Table(vec![0.0, 6e5]);
        b.k[2] = Coefficient::Table(vec![0.0, -6e5]);
    }
    let opts = StaticOptions {
        speed: 50.0,
        ..Default::default()
    };
    let r = run(&model, &opts);
    let (k, kc) = (1e6, 3e5);
    let det = k * k + kc * kc;
    for (b, node) in r.bearing_reactions.iter().zip([0, 6]) {
        let (fx, fy) = (-b.fx_n, -b.fy_n);
        let x = (k * fx - kc * fy) / det;
        let y = (kc * fx + k * fy) / det;
        let n = &r.nodes[node];
        // Round-off of a well-conditioned solve.
        assert!((n.x_m - x).abs() < 1e-9 * y.abs(), "{} vs {x}", n.x_m);
        assert!(rel(n.y_m, y) < 1e-9);
        assert!(x.abs() > 0.2 * y.abs());
    }
    let sy: f64 = r.bearing_reactions.iter().map(|b| b.fy_n).sum();
    let sx: f64 = r.bearing_reactions.iter().map(|b| b.fx_n).sum();
    assert!(rel(sy, r.total_weight_n) < 1e-9 && sx.abs() < 1e-9 * sy);
}

const L: f64 = 1.2;
const D: f64 = 0.04;
const N: usize = 8;

/// The pinned beam of `examples::pinned_beam`: pins 1e7 times the beam's own stiffness
/// 48EI/L³, whose compliance is removed below by measuring deflection relative to the chord
/// through the pins.
fn pinned_beam(shear: bool) -> Model {
    let mut m = examples::pinned_beam(L, D, N);
    for e in &mut m.shaft {
        e.shear = shear;
    }
    m
}

/// Midspan deflection relative to the chord through the pins, in y and x.
fn midspan_sag(r: &StaticResult) -> (f64, f64) {
    let (a, m, b) = (&r.nodes[0], &r.nodes[N / 2], &r.nodes[N]);
    (m.y_m - 0.5 * (a.y_m + b.y_m), m.x_m - 0.5 * (a.x_m + b.x_m))
}

fn midspan_moment(r: &StaticResult) -> (f64, f64) {
    let s: Vec<_> = r.shaft_forces.iter().filter(|s| s.node == N / 2).collect();
    assert_eq!(s.len(), 2);
    // Both sides of an unloaded node carry the same moment (round-off).
    assert!((s[0].moment_y_nm - s[1].moment_y_nm).abs() < 1e-9 * s[0].moment_nm.max(1.0));
    (s[0].moment_y_nm, s[0].moment_x_nm)
}

#[test]
fn simply_supported_shaft_under_its_own_weight() {
    let steel = examples::steel();
    let a = PI * D * D / 4.0;
    let ei = steel.e * PI * D.powi(4) / 64.0;
    let w = steel.rho * a * STANDARD_GRAVITY;
    for shear in [false, true] {
        let model = pinned_beam(shear);
        let r = run(&model, &StaticOptions::default());
        let kappa = shear_coefficient(&model.shaft[0]);
        let mut expect = 5.0 * w * L.powi(4) / (384.0 * ei);
        if shear {
            expect += w * L * L / (8.0 * kappa * steel.g * a);
        }
        let (sag, sx) = midspan_sag(&r);
        // The Timoshenko element with consistent loads is nodally exact: round-off only
        // (1e-8 allows for the 1e7 stiffness ratio of the pins).
        assert!(rel(-sag, expect) < 1e-8, "shear {shear}: {sag} vs {expect}");
        assert_eq!(sx, 0.0);
        let (my, mx) = midspan_moment(&r);
        assert!(
            rel(my, w * L * L / 8.0) < 1e-8,
            "{my} vs {}",
            w * L * L / 8.0
        );
        assert!(mx.abs() < 1e-12);
        // End shear wL/2 (V = dM/dz, positive at the left end), zero moment at the pins.
        let first = &r.shaft_forces[0];
        let last = r.shaft_forces.last().unwrap();
        assert!(rel(first.shear_y_n, w * L / 2.0) < 1e-8);
        assert!(rel(-last.shear_y_n, w * L / 2.0) < 1e-8);
        assert!(first.moment_nm < 1e-7 * w * L * L);
        assert!(last.moment_nm < 1e-7 * w * L * L);
        let max = r.max_bending_moment.as_ref().unwrap();
        assert!((max.z_m - L / 2.0).abs() < 1e-12 && max.node == N / 2);
        assert!(rel(r.bearing_reactions[0].fy_n, w * L / 2.0) < 1e-9);
    }
}

#[test]
fn point_load_at_midspan() {
    let steel = examples::steel();
    let ei = steel.e * PI * D.powi(4) / 64.0;
    let p = -1000.0;
    let model = pinned_beam(false);
    let opts = StaticOptions {
        gravity: [0.0, 0.0],
        loads: vec![StaticLoad {
            node: N / 2,
            fy: p,
            ..Default::default()
        }],
        speed: 0.0,
        nonlinear: true,
    };
    let r = run(&model, &opts);
    let (sag, _) = midspan_sag(&r);
    // Nodally exact Euler–Bernoulli beam: round-off only.
    assert!(rel(sag, p * L.powi(3) / (48.0 * ei)) < 1e-8);
    let (my, _) = midspan_moment(&r);
    assert!(rel(my, -p * L / 4.0) < 1e-8);
    // Shear jumps by the load across the loaded node.
    let s: Vec<_> = r.shaft_forces.iter().filter(|s| s.node == N / 2).collect();
    assert!(rel(s[1].shear_y_n - s[0].shear_y_n, p) < 1e-8);
    assert_eq!(r.total_weight_n, 0.0);
    assert!(rel(r.applied_load_n[1], p) < 1e-15);
}

#[test]
fn gravity_along_x_deflects_in_x() {
    let model = pinned_beam(true);
    let ry = run(&model, &StaticOptions::default());
    let rx = run(
        &model,
        &StaticOptions {
            gravity: [-STANDARD_GRAVITY, 0.0],
            ..Default::default()
        },
    );
    let (sy, _) = midspan_sag(&ry);
    let (syx, sxx) = midspan_sag(&rx);
    assert_eq!(syx, 0.0);
    // The two bending planes are the same beam: identical up to round-off.
    assert!(rel(sxx, sy) < 1e-10);
    let (_, mx) = midspan_moment(&rx);
    let (my, _) = midspan_moment(&ry);
    assert!(rel(mx, my) < 1e-10);
    assert!(rel(rx.bearing_reactions[0].fx_n, ry.bearing_reactions[0].fy_n) < 1e-10);
}

#[test]
fn unsupported_rotor_is_rejected() {
    let mut model = examples::friswell_5_9_1(6);
    model.bearings.clear();
    let sys = RotorSystem::assemble(&model).unwrap();
    let e = static_analysis(&model, &sys, &StaticOptions::default()).unwrap_err();
    assert!(e.to_string().contains("singular"), "{e}");
    // One bearing only: free to tilt.
    let mut model = examples::friswell_5_9_1(6);
    model.bearings.truncate(1);
    let sys = RotorSystem::assemble(&model).unwrap();
    let e = static_analysis(&model, &sys, &StaticOptions::default()).unwrap_err();
    assert!(e.to_string().contains("singular"), "{e}");
}

#[test]
fn bad_options_are_rejected() {
    let model = examples::friswell_5_9_1(6);
    let sys = RotorSystem::assemble(&model).unwrap();
    let bad = [
        StaticOptions {
            gravity: [f64::NAN, 0.0],
            ..Default::default()
        },
        StaticOptions {
            loads: vec![StaticLoad {
                node: 99,
                fx: 1.0,
                ..Default::default()
            }],
            ..Default::default()
        },
        StaticOptions {
            speed: f64::INFINITY,
            ..Default::default()
        },
    ];
    for o in &bad {
        assert!(static_analysis(&model, &sys, o).is_err());
    }
}
