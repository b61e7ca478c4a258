//! Blades on a tilting, axially moving hub (finite-element disk nodes): the out-of-plane
//! coupling of docs/theory/blade-stagger.md against a rigid disk, the rotor-fixed structure
//! of the equations and Coleman against Floquet.

use faer::Mat;
use rotordyn::analysis::coleman::coleman_matrices;
use rotordyn::analysis::floquet::{floquet_exponents, FloquetOptions};
use rotordyn::assembly::bladed::{BladeStage, BladedSystem, ClampedBlade};
use rotordyn::assembly::RotorSystem;
use rotordyn::elements::blade::{staggered_blade_matrices, BladeGeometry, Direction};
use rotordyn::integrate::bladed::rotor_fixed_matrices;
use rotordyn::linalg::eig::block_quadratic_eigen;
use rotordyn::model::examples;
use rotordyn::model::Model;

mod models;
use models::friswell_bladed;

/// Positive damped frequencies (Im λ > 1 rad/s) of M q̈ + C q̇ + K q = 0, ascending.
fn frequencies(m: &Mat<f64>, c: &Mat<f64>, k: &Mat<f64>) -> Vec<f64> {
    let e = block_quadratic_eigen(m, c, k).unwrap();
    let mut f: Vec<f64> = e.values.iter().map(|l| l.im).filter(|&w| w > 1.0).collect();
    f.sort_by(f64::total_cmp);
    f
}

/// Worst relative gap between the lowest `count` frequencies of the plain rotor with a rigid
/// disk carrying the blades' mass and inertias and the bladed system at `speed` (Coleman).
fn rigid_gap(n: usize, e: f64, speed: f64, count: usize) -> f64 {
    let model = friswell_bladed(n, e);
    let rs = RotorSystem::assemble(&model).unwrap();
    let sys = BladedSystem::from_model(&model, &rs, speed).unwrap();
    let cm = coleman_matrices(&sys, speed);
    let w = frequencies(&cm.m, &cm.c, &cm.k);
    let b = &sys.stages[0].blades[0];
    let mut plain = Model::from_toml_str(examples::FRISWELL_TOML, "f.toml").unwrap();
    let d = plain.disks.iter_mut().find(|d| d.node == 4).unwrap();
    let nf = n as f64;
    d.mass += nf * b.mass;
    d.ip += nf * b.s2;
    // n ≥ 3 evenly spaced point masses at radius r: Σ m r² sin²θ_i = n m r²/2.
    d.id += nf * b.s2 / 2.0;
    let rp = RotorSystem::assemble(&plain).unwrap();
    let mp = rp.matrices_at(speed);
    let cp = Mat::from_fn(mp.m.nrows(), mp.m.ncols(), |i, j| {
        mp.c[(i, j)] + speed * mp.g[(i, j)]
    });
    let wp = frequencies(&mp.m, &cp, &mp.k);
    wp.iter()
        .take(count)
        .map(|want| {
            w.iter()
                .map(|v| (v - want).abs() / want)
                .fold(f64::MAX, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn stiff_staggered_blades_are_a_rigid_disk_with_their_mass_polar_and_diametral_inertia() {
    // Three blades (time-invariant for n ≥ 3), staggered so that w is excited by the tilts, on
    // the axially free Friswell rotor: forward and backward whirl (gyroscopic split from
    // Ip + n S2, tilt inertia Id + n S2/2), the axial and the torsional modes.
    for speed in [0.0, 300.0, 1000.0] {
        let g4 = rigid_gap(3, 2.11e15, speed, 10);
        let g5 = rigid_gap(3, 2.11e16, speed, 10);
        println!("{speed} rad/s: rigid-disk gap {g4:e} (E × 1e4), {g5:e} (E × 1e5)");
        // What remains is the blades' flexibility, O(ω²/ω_blade²): ten times stiffer blades
        // leave a tenth of it (a missing or wrong inertia term would not shrink).
        assert!(g4 < 1e-5, "{speed} rad/s: gap {g4:e}");
        assert!(
            g5 < 0.2 * g4 || g5 < 1e-10,
            "{speed} rad/s: {g5:e} vs {g4:e}"
        );
    }
}

/// A rigid disk on springs, coordinates [x, y, z, rx, ry, φ], with `n` staggered flexible
/// undamped blades (β = 35°, two elements); `damped` puts viscous damping on the hub.
fn disk_rotor(n: usize, damped: bool) -> BladedSystem {
    let (m, id, ip) = (5.0, 0.02, 0.04);
    let mut mm = Mat::<f64>::zeros(6, 6);
    let mut k = Mat::<f64>::zeros(6, 6);
    let mut c = Mat::<f64>::zeros(6, 6);
    let mut g = Mat::<f64>::zeros(6, 6);
    for (i, (mv, kv, cv)) in [
        (m, 1.0e6, 20.0),
        (m, 1.0e6, 20.0),
        (m, 5.0e5, 20.0),
        (id, 2.0e4, 0.05),
        (id, 2.0e4, 0.05),
        (ip, 5.0e3, 0.01),
    ]
    .into_iter()
    .enumerate()
    {
        mm[(i, i)] = mv;
        k[(i, i)] = kv;
        c[(i, i)] = if damped { cv } else { 0.0 };
    }
    g[(3, 4)] = ip;
    g[(4, 3)] = -ip;
    let geo = BladeGeometry::uniform(0.1, 0.08, 0.02, 0.004, 2.0e11, 7.7e10, 7800.0, 2);
    let bm = staggered_blade_matrices(&geo, 35f64.to_radians()).unwrap();
    let blade = ClampedBlade::from_matrices(&bm, 0.0, 0.0);
    BladedSystem {
        m: mm,
        c,
        g,
        k,
        rotor_force: vec![0.0; 6],
        torsion: vec![5],
        rotor_names: ["x", "y", "z", "rx", "ry", "phi"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        stages: vec![BladeStage {
            label: "stage".into(),
            x: 0,
            y: 1,
            phi: 5,
            z: Some(2),
            tilt: Some((3, 4)),
            angles: (0..n)
                .map(|i| std::f64::consts::TAU * i as f64 / n as f64 + 0.2)
                .collect(),
            blades: vec![blade; n],
            direction: Direction::InPlane,
        }],
        eccentricities: vec![],
        gravity: 0.0,
    }
}

#[test]
fn rotor_fixed_equations_are_time_invariant_and_gyroscopic() {
    // Written with the hub's (x, y) and (rx, ry) pairs in rotor-fixed axes, the undamped
    // equations come from a time-invariant quadratic Lagrangian (isotropic hub): M_w, K_w
    // symmetric, C_w skew and all independent of the angle, for one blade as for three. A sign
    // error in one of the tilt or axial couplings breaks one of these.
    let pairs = [(0, 1), (3, 4)];
    let speed = 900.0;
    for n in [1, 3] {
        let sys = disk_rotor(n, false);
        let (m0, c0, k0) = rotor_fixed_matrices(&sys, &pairs, speed, 0.0);
        let sym = |a: &Mat<f64>, sign: f64| (a - a.transpose() * sign).norm_max() / a.norm_max();
        // Round-off of products of O(1) trigonometric factors: 1e-12.
        assert!(sym(&m0, 1.0) < 1e-12, "n = {n}: M_w not symmetric");
        assert!(
            sym(&k0, 1.0) < 1e-12,
            "n = {n}: K_w not symmetric {:e}",
            sym(&k0, 1.0)
        );
        assert!(
            sym(&c0, -1.0) < 1e-12,
            "n = {n}: C_w not skew {:e}",
            sym(&c0, -1.0)
        );
        for angle in [0.4, 1.3, 2.9, 5.0] {
            let (m, c, k) = rotor_fixed_matrices(&sys, &pairs, speed, angle);
            for (a, b, what) in [(&m, &m0, "M"), (&c, &c0, "C"), (&k, &k0, "K")] {
                let d = (a - b).norm_max() / b.norm_max();
                assert!(d < 1e-12, "n = {n}: {what}_w depends on the angle ({d:e})");
            }
        }
    }
}

#[test]
fn a_mirrored_tilt_convention_breaks_the_rotor_fixed_structure() {
    // The same check is sensitive: with rx and ry swapped (a mirrored tilt convention, so the
    // blades' tilt terms turn the wrong way round the spin axis) the rotor-fixed matrices of
    // a single blade depend on the angle: 6.2e-3 of the largest entry (which is the blade's
    // stiffness, far above the hub terms), against ≤ 1e-12 for the derived couplings.
    let pairs = [(0, 1), (3, 4)];
    let mut bad = disk_rotor(1, false);
    bad.stages[0].tilt = Some((4, 3));
    let (_, c0, k0) = rotor_fixed_matrices(&bad, &pairs, 900.0, 0.0);
    let (_, c1, k1) = rotor_fixed_matrices(&bad, &pairs, 900.0, 1.3);
    let d = ((&c1 - &c0).norm_max() / c0.norm_max()).max((&k1 - &k0).norm_max() / k0.norm_max());
    println!("mirrored tilt convention: angle dependence {d:e}");
    assert!(
        d > 1e-4,
        "the structure check would not see a mirrored tilt: {d:e}"
    );
}

#[test]
fn coleman_agrees_with_floquet_with_tilt_and_axial_coupling() {
    // Three damped staggered blades on the tilting disk at 300 rad/s: every Coleman exponent
    // is a Floquet exponent modulo jΩ and vice versa.
    let sys = disk_rotor(3, true);
    let speed = 300.0;
    let cm = coleman_matrices(&sys, speed);
    let col = block_quadratic_eigen(&cm.m, &cm.c, &cm.k).unwrap().values;
    let f = floquet_exponents(
        &sys,
        speed,
        &FloquetOptions {
            resolution: 0.25,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(col.len(), f.len());
    // Distance modulo jΩ.
    let dist = |a: faer::c64, b: faer::c64| {
        let d = (a.im - b.im) / speed;
        let wrapped = (d - d.round()) * speed;
        ((a.re - b.re).powi(2) + wrapped.powi(2)).sqrt()
    };
    let nearest =
        |x: faer::c64, set: &[faer::c64]| set.iter().map(|&y| dist(x, y)).fold(f64::MAX, f64::min);
    // Resolution ω h = 0.25 on the fastest mode: relative error ≈ 1.6e-7/2⁶ = 2.5e-9 there
    // (floquet.rs, sixth order), less on the slower ones; 1e-7 of max(|λ|, Ω) leaves a 40×
    // margin, while a wrong coupling moves exponents by orders of magnitude more.
    let tol = |l: faer::c64| 1e-7 * l.norm().max(speed);
    // Exponents whose multiplier |e^{λT}| is below 1e-6 are lost in the monodromy's round-off
    // (strongly damped hub modes): compared only above that.
    let period = std::f64::consts::TAU / speed;
    let kept = |l: &&faer::c64| l.re * period > -6.0 * std::f64::consts::LN_10;
    let col: Vec<_> = col.iter().filter(kept).copied().collect();
    let f: Vec<_> = f.iter().filter(kept).copied().collect();
    assert!(col.len() > 40, "only {} exponents kept", col.len());
    let mut worst = 0.0f64;
    for &l in &col {
        let d = nearest(l, &f);
        assert!(
            d < tol(l),
            "Coleman {l}: nearest Floquet exponent {d:e} away"
        );
        worst = worst.max(d / l.norm().max(speed));
    }
    for &l in &f {
        // The partner's |λ| sets the scale: a fast mode folds to a small Floquet exponent.
        let c = col
            .iter()
            .copied()
            .min_by(|a, b| dist(l, *a).total_cmp(&dist(l, *b)))
            .unwrap();
        let d = dist(l, c);
        assert!(d < tol(c), "Floquet {l} has no Coleman partner ({d:e})");
    }
    println!("Coleman vs Floquet with tilt coupling: worst relative distance {worst:e}");
}
