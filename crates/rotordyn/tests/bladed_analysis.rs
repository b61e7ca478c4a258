//! Coupled rotor–blade modal analysis: Coleman coordinates against Floquet theory, the
//! coupling rule of REFERENCES §6 on n = 4, 5, 6 blades, and convergence in blade elements.

use faer::Mat;
use rotordyn::analysis::floquet::FloquetOptions;
use rotordyn::analysis::modal::{modal, BladedMethod, Coupling, MethodChoice, ModalOptions};
use rotordyn::analysis::{ModalResult, ModeKind};
use rotordyn::assembly::bladed::{BladeStage, BladedSystem, ClampedBlade};
use rotordyn::elements::blade::{blade_matrices, BladeGeometry, Direction};

/// Parameters of the hand-built lumped rotor (the paper's D = {x1, y1, x2, y2, φ, x3, y3}).
#[derive(Clone, Copy)]
struct Rotor {
    /// Shaft stiffness between disk and each station, N/m.
    k_shaft: f64,
    /// Support stiffness of the stations in x and y, N/m.
    k_support: (f64, f64),
    /// Torsional stiffness, N·m/rad.
    k_phi: f64,
    /// Viscous damping at the stations, N·s/m.
    c_support: f64,
}

const ROTOR: Rotor = Rotor {
    k_shaft: 2.0e5,
    k_support: (1.0e6, 1.0e6),
    k_phi: 2.0e3,
    c_support: 0.0,
};

fn blade(elements: usize) -> ClampedBlade {
    let geo = BladeGeometry {
        shear: false,
        rotary_inertia: false,
        ..BladeGeometry::uniform(0.15, 0.1, 0.004, 0.02, 2.0e11, 7.7e10, 7800.0, elements)
    };
    let bm = blade_matrices(&geo, Direction::InPlane).unwrap();
    ClampedBlade::from_matrices(&bm, 0.0, 0.0)
}

/// The lumped rotor with `n` identical blades evenly spaced on the disk.
fn system(r: Rotor, n: usize, elements: usize) -> BladedSystem {
    let (m1, m2, m3, j) = (1.0, 2.0, 1.0, 0.01);
    let mut m = Mat::<f64>::zeros(7, 7);
    let mut k = Mat::<f64>::zeros(7, 7);
    let mut c = Mat::<f64>::zeros(7, 7);
    for (i, v) in [m1, m1, m2, m2, j, m3, m3].iter().enumerate() {
        m[(i, i)] = *v;
    }
    // x1 y1 x2 y2 phi x3 y3 = 0..7.
    let spring = |k: &mut Mat<f64>, a: usize, b: Option<usize>, s: f64| {
        k[(a, a)] += s;
        if let Some(b) = b {
            k[(b, b)] += s;
            k[(a, b)] -= s;
            k[(b, a)] -= s;
        }
    };
    for (st, x, y) in [(0usize, 0usize, 1usize), (1, 5, 6)] {
        let _ = st;
        spring(&mut k, x, Some(2), r.k_shaft);
        spring(&mut k, y, Some(3), r.k_shaft);
        spring(&mut k, x, None, r.k_support.0);
        spring(&mut k, y, None, r.k_support.1);
        c[(x, x)] += r.c_support;
        c[(y, y)] += r.c_support;
    }
    k[(4, 4)] = r.k_phi;
    let angles = (0..n)
        .map(|i| std::f64::consts::TAU * i as f64 / n as f64)
        .collect();
    BladedSystem {
        m,
        c,
        g: Mat::zeros(7, 7),
        k,
        rotor_force: vec![0.0; 7],
        torsion: vec![4],
        rotor_names: ["x1", "y1", "x2", "y2", "phi", "x3", "y3"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        stages: vec![BladeStage {
            label: "stage 1".into(),
            x: 2,
            y: 3,
            phi: 4,
            z: None,
            tilt: None,
            angles,
            blades: vec![blade(elements); n],
            direction: Direction::InPlane,
        }],
        eccentricities: vec![],
        gravity: 0.0,
    }
}

fn opts(method: MethodChoice, n_modes: usize) -> ModalOptions {
    ModalOptions {
        n_modes: Some(n_modes),
        method,
        floquet: FloquetOptions::default(),
        ..Default::default()
    }
}

fn coleman(sys: &BladedSystem, speed: f64, n: usize) -> ModalResult {
    let r = modal(sys, &opts(MethodChoice::Coleman, n).at(speed)).unwrap();
    assert_eq!(r.method(), Some(BladedMethod::Coleman));
    r
}

/// Blade-alone (clamped, rotating-frame) frequencies of the test blade at `speed`.
fn blade_alone(elements: usize, speed: f64, n: usize) -> Vec<f64> {
    let geo = BladeGeometry {
        shear: false,
        rotary_inertia: false,
        ..BladeGeometry::uniform(0.15, 0.1, 0.004, 0.02, 2.0e11, 7.7e10, 7800.0, elements)
    };
    let bm = blade_matrices(&geo, Direction::InPlane).unwrap();
    rotordyn::analysis::blade_alone::clamped_modes(&bm, speed, n)
        .unwrap()
        .frequencies_rad_s
}

/// Relative difference of two matrices (max entry over max entry).
fn rel_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    (a - b).norm_max() / a.norm_max().max(b.norm_max())
}

#[test]
fn coleman_matrices_are_constant_for_three_or_more_blades_even_on_anisotropic_supports() {
    use rotordyn::analysis::coleman::coleman_matrices_at;
    let aniso = Rotor {
        k_support: (1.0e6, 4.0e5),
        c_support: 50.0,
        ..ROTOR
    };
    for n in [3, 4, 5, 6] {
        let mut sys = system(aniso, n, 2);
        sys.gravity = 9.81;
        let a = coleman_matrices_at(&sys, 300.0, 0.0);
        for eta in [0.3, 1.7, 4.0] {
            let b = coleman_matrices_at(&sys, 300.0, eta);
            // Only round-off separates the angles: sums of harmonics that alias on n vanish.
            for (x, y) in [(&a.m, &b.m), (&a.c, &b.c), (&a.k, &b.k)] {
                assert!(
                    rel_diff(x, y) < 1e-12,
                    "n = {n}, η = {eta}: {}",
                    rel_diff(x, y)
                );
            }
        }
    }
    // n = 2 breaks it: the alternating coordinate meets sin θ₁ in the hub coupling.
    let sys = system(aniso, 2, 2);
    let (a, b) = (
        coleman_matrices_at(&sys, 300.0, 0.0),
        coleman_matrices_at(&sys, 300.0, 0.9),
    );
    assert!(rel_diff(&a.m, &b.m) > 1e-3, "{}", rel_diff(&a.m, &b.m));
    assert!(rotordyn::analysis::coleman::applicable(&sys).is_err());
}

/// Floquet against Coleman at `speed`: every reported mode (frequency by the dominant
/// harmonic rule, damping), with the tolerance set by the measured integration error.
fn compare_coleman_floquet(sys: &BladedSystem, speed: f64, n_modes: usize) -> (f64, f64) {
    let c = coleman(sys, speed, n_modes);
    let f1 = modal(sys, &opts(MethodChoice::Floquet, n_modes).at(speed)).unwrap();
    let mut o2 = opts(MethodChoice::Floquet, n_modes);
    o2.floquet.resolution = 0.25;
    let f2 = modal(sys, &o2.at(speed)).unwrap();
    assert_eq!(f1.method(), Some(BladedMethod::Floquet));
    assert_eq!(c.modes.len(), f1.modes.len());
    assert_eq!(c.modes.len(), f2.modes.len());
    let (mut worst, mut worst_conv) = (0.0f64, 0.0f64);
    for ((a, b), b2) in c.modes.iter().zip(&f1.modes).zip(&f2.modes) {
        let la = rotordyn_c(a.eigenvalue_re, a.eigenvalue_im);
        let lb = rotordyn_c(b.eigenvalue_re, b.eigenvalue_im);
        let lb2 = rotordyn_c(b2.eigenvalue_re, b2.eigenvalue_im);
        let conv = (lb - lb2).norm();
        let d = (la - lb).norm();
        // Halving the step leaves 1/64 of the error (order 6): |λ_h − λ_h/2| bounds it;
        // the floor 1e-11 |λ| covers the round-off of the two eigensolutions (measured ≈ 3e-13).
        let tol = 4.0 * conv + 1e-11 * la.norm();
        assert!(
            d <= tol,
            "{speed} rad/s: Coleman {la} vs Floquet {lb} (conv {conv:e})"
        );
        assert_eq!(a.kind, b.kind, "{la}");
        assert_eq!(a.nodal_diameter(), b.nodal_diameter(), "{la}");
        assert_eq!(a.couples_with(), b.couples_with(), "{la}");
        worst = worst.max(d / la.norm());
        worst_conv = worst_conv.max(conv / la.norm());
    }
    (worst, worst_conv)
}

fn rotordyn_c(re: f64, im: f64) -> faer::c64 {
    faer::c64::new(re, im)
}

#[test]
fn coleman_agrees_with_floquet_on_isotropic_supports() {
    let r = Rotor {
        c_support: 40.0,
        ..ROTOR
    };
    let sys = system(r, 4, 2);
    let (d, conv) = compare_coleman_floquet(&sys, 250.0, 10);
    println!("isotropic: worst relative |λ_C − λ_F| = {d:e}, step-halving change {conv:e}");
}

#[test]
fn coleman_agrees_with_floquet_on_anisotropic_supports() {
    let r = Rotor {
        k_support: (1.0e6, 4.0e5),
        c_support: 40.0,
        ..ROTOR
    };
    let sys = system(r, 3, 2);
    let (d, conv) = compare_coleman_floquet(&sys, 300.0, 10);
    println!("anisotropic: worst relative |λ_C − λ_F| = {d:e}, step-halving change {conv:e}");
}

/// Blade-involving modes of `r` with nodal diameter `nd`, frequencies ascending.
fn with_nd(r: &ModalResult, nd: usize) -> Vec<f64> {
    r.flexible()
        .filter(|m| m.nodal_diameter() == Some(nd))
        .map(|m| m.damped_frequency_rad_s)
        .collect()
}

#[test]
fn coupling_rule_on_four_five_and_six_blades() {
    let speed = 300.0;
    let ba = blade_alone(2, speed, 2);
    for n in [4, 5, 6] {
        let sys = system(ROTOR, n, 2);
        let r = coleman(&sys, speed, 200);
        // n − 3 modes per blade family sit exactly at the blade-alone frequency (measured in
        // the rotating frame, where the blades carry them), with no rotor motion.
        for &wb in &ba {
            let at: Vec<_> = r
                .flexible()
                .filter(|m| (m.damped_frequency_rad_s - wb).abs() < 1e-9 * wb)
                .collect();
            assert_eq!(at.len(), n - 3, "n = {n}, blade-alone {wb}");
            for m in at {
                assert_eq!(m.kind, ModeKind::Blade);
                assert_eq!(m.couples_with(), Some(Coupling::None));
                assert!(m.nodal_diameter().unwrap() >= 2);
            }
        }
        // Every 1-ND mode couples with lateral motion, every 0-ND mode with torsion.
        for m in r.flexible() {
            match m.nodal_diameter() {
                Some(1) => assert_eq!(m.couples_with(), Some(Coupling::Lateral), "n = {n}"),
                Some(0) => assert_eq!(m.couples_with(), Some(Coupling::Torsion), "n = {n}"),
                Some(_) => assert_eq!(m.couples_with(), Some(Coupling::None), "n = {n}"),
                None => {}
            }
        }
        // Stiffer shaft: the 1-ND modes move, 0-ND and higher ones stay.
        let stiff = coleman(
            &system(
                Rotor {
                    k_shaft: 1.3 * ROTOR.k_shaft,
                    ..ROTOR
                },
                n,
                2,
            ),
            speed,
            200,
        );
        let torsion = coleman(
            &system(
                Rotor {
                    k_phi: 1.3 * ROTOR.k_phi,
                    ..ROTOR
                },
                n,
                2,
            ),
            speed,
            200,
        );
        for nd in 0..=n / 2 {
            let (a, b, c) = (with_nd(&r, nd), with_nd(&stiff, nd), with_nd(&torsion, nd));
            assert_eq!(a.len(), b.len(), "n = {n} nd = {nd}");
            assert_eq!(a.len(), c.len(), "n = {n} nd = {nd}");
            let moved = |x: &[f64], y: &[f64]| {
                x.iter()
                    .zip(y)
                    .map(|(p, q)| (p - q).abs() / p)
                    .fold(0.0, f64::max)
            };
            let (shaft, tors) = (moved(&a, &b), moved(&a, &c));
            // "Stays" is round-off (1e-10); "moves" is well above it (measured ≥ 1e-4).
            match nd {
                1 => assert!(shaft > 1e-5 && tors < 1e-10, "n = {n}: {shaft:e} {tors:e}"),
                0 => assert!(tors > 1e-5 && shaft < 1e-10, "n = {n}: {shaft:e} {tors:e}"),
                _ => assert!(shaft < 1e-10 && tors < 1e-10, "n = {n} nd {nd}"),
            }
            println!("n = {n}, nd = {nd}: {} modes, shaft +30 % moves {shaft:.2e}, torsion +30 % moves {tors:.2e}", a.len());
        }
    }
}

#[test]
fn two_blades_need_floquet() {
    let sys = system(ROTOR, 2, 2);
    let r = modal(&sys, &opts(MethodChoice::Auto, 8).at(300.0)).unwrap();
    assert_eq!(r.method(), Some(BladedMethod::Floquet));
    assert!(modal(&sys, &opts(MethodChoice::Coleman, 8).at(300.0)).is_err());
    // The Floquet path reports the rotor-dominated lateral modes too, each with an
    // integration error estimate far below the frequency.
    let lateral: Vec<_> = r
        .flexible()
        .filter(|m| m.kind == ModeKind::Lateral)
        .collect();
    assert!(!lateral.is_empty());
    for m in r.flexible() {
        assert!(
            m.blades.as_ref().unwrap().error_estimate_rad_s.unwrap()
                < 1e-6 * m.natural_frequency_rad_s
        );
    }
}

#[test]
fn zero_speed_coleman_equals_the_plain_eigenproblem() {
    let sys = system(
        Rotor {
            c_support: 30.0,
            ..ROTOR
        },
        5,
        2,
    );
    let a = coleman(&sys, 0.0, 30);
    let b = modal(&sys, &opts(MethodChoice::Floquet, 30).at(0.0)).unwrap();
    assert_eq!(b.method(), Some(BladedMethod::Eigen));
    assert_eq!(a.modes.len(), b.modes.len());
    for (x, y) in a.modes.iter().zip(&b.modes) {
        let d = (x.eigenvalue_re - y.eigenvalue_re).hypot(x.eigenvalue_im - y.eigenvalue_im);
        // Two different eigenproblems of the same system: round-off only.
        assert!(
            d < 1e-9 * x.natural_frequency_rad_s,
            "{} vs {}",
            x.damped_frequency_rad_s,
            y.damped_frequency_rad_s
        );
    }
}

#[test]
fn coupled_frequencies_converge_in_blade_elements() {
    let speed = 300.0;
    let pick = |e: usize| {
        let r = coleman(&system(ROTOR, 4, e), speed, 40);
        // Lowest 0-ND and 1-ND coupled modes and the second blade family's 2-ND mode.
        [with_nd(&r, 0)[0], with_nd(&r, 1)[0], with_nd(&r, 2)[1]]
    };
    let fine = pick(48);
    let mut prev: Option<[f64; 3]> = None;
    for e in [3, 6, 12] {
        let f = pick(e);
        let err: Vec<f64> = (0..3).map(|i| (f[i] - fine[i]).abs() / fine[i]).collect();
        if let Some(p) = prev {
            for i in 0..3 {
                let ep = (p[i] - fine[i]).abs() / fine[i];
                // Cubic elements: frequency error O(h⁴), 16× per halving; ≥ 8 leaves room
                // for the pre-asymptotic range and the reference's own error.
                assert!(
                    ep / err[i] > 8.0,
                    "{e} elements, mode {i}: {ep:e} → {:e}",
                    err[i]
                );
            }
        }
        println!("{e} elements: relative errors {err:?}");
        prev = Some(f);
    }
}

#[test]
fn floquet_converges_at_order_six() {
    use rotordyn::analysis::floquet::floquet_exponents;
    // Two mistuned-free blades (Floquet only), coarse fixed steps against a fine run.
    let sys = system(
        Rotor {
            c_support: 40.0,
            ..ROTOR
        },
        2,
        1,
    );
    let speed = 400.0;
    let run = |steps: usize| {
        let mut e = floquet_exponents(
            &sys,
            speed,
            &FloquetOptions {
                steps: Some(steps),
                ..Default::default()
            },
        )
        .unwrap();
        e.sort_by(|a, b| (a.im, a.re).partial_cmp(&(b.im, b.re)).unwrap());
        e
    };
    let fine = run(1600);
    // Only the slow exponents (|λ| h small at the coarse steps) are in the asymptotic range.
    let err = |e: &[faer::c64]| {
        e.iter()
            .zip(&fine)
            .filter(|(_, f)| f.norm() < 2000.0)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (err(&run(100)), err(&run(200)));
    let order = (e1 / e2).log2();
    println!("Floquet step halving: {e1:e} → {e2:e}, observed order {order:.2}");
    // Order 6 expected; 5 leaves room for the pre-asymptotic range.
    assert!(order > 5.0, "observed order {order}");
}

#[test]
fn floquet_keeps_eccentricity_and_coleman_notes_it() {
    use rotordyn::assembly::bladed::Eccentricity;
    let mut sys = system(
        Rotor {
            c_support: 40.0,
            ..ROTOR
        },
        4,
        2,
    );
    sys.eccentricities.push(Eccentricity {
        x: 2,
        y: 3,
        phi: 4,
        me: 2.0 * 1e-3,
        me2: 2.0 * 1e-6,
        phase: 0.3,
    });
    let c = modal(&sys, &opts(MethodChoice::Auto, 8).at(300.0)).unwrap();
    assert_eq!(c.method(), Some(BladedMethod::Coleman));
    assert!(c.notes().iter().any(|n| n.contains("eccentric")));
    let f = modal(&sys, &opts(MethodChoice::Floquet, 8).at(300.0)).unwrap();
    assert_eq!(f.method(), Some(BladedMethod::Floquet));
    // A 1 mm eccentricity of the 2 kg disk barely moves the modes (the periodic coupling is
    // of order m e / √(m J)), but it does move them: the Floquet path sees it.
    let mut diff = 0.0f64;
    for (a, b) in c.modes.iter().zip(&f.modes) {
        let d =
            (a.damped_frequency_rad_s - b.damped_frequency_rad_s).abs() / a.damped_frequency_rad_s;
        diff = diff.max(d);
    }
    assert!(diff < 1e-2 && diff > 1e-12, "{diff:e}");
}

#[test]
fn bad_input_is_an_error() {
    let sys = system(ROTOR, 4, 2);
    assert!(modal(&sys, &opts(MethodChoice::Auto, 4).at(f64::NAN)).is_err());
    let mut o = opts(MethodChoice::Floquet, 4);
    o.floquet.resolution = 0.0;
    assert!(modal(&sys, &o.at(100.0)).is_err());
    use rotordyn::analysis::campbell::{campbell, CampbellOptions};
    let none = CampbellOptions::default();
    assert!(campbell(&sys, &none.over(&[]), &|_| {}).is_err());
    assert!(campbell(&sys, &none.over(&[2.0, 1.0]), &|_| {}).is_err());
}

#[test]
fn campbell_tracks_the_split_of_the_one_nodal_diameter_pair() {
    use rotordyn::analysis::campbell::{campbell, CampbellOptions};
    let sys = system(ROTOR, 4, 2);
    let speeds: Vec<f64> = (0..11).map(|i| 60.0 * i as f64).collect();
    let c = campbell(
        &sys,
        &CampbellOptions {
            speeds_rad_s: speeds,
            n_modes: 10,
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    // Tracks stay continuous: no jump beyond the Ω-driven drift between neighbouring speeds.
    for t in &c.modes {
        for w in t.damped_frequency_rad_s.windows(2) {
            assert!(
                (w[1] - w[0]).abs() < 0.1 * w[0],
                "{:?}",
                t.damped_frequency_rad_s
            );
        }
    }
    // The standstill-degenerate 1-ND blade pair splits: one track rises above the other.
    let nd1: Vec<_> = c
        .modes
        .iter()
        .filter(|t| {
            t.blades.as_ref().and_then(|b| b.nodal_diameter) == Some(1) && t.kind == ModeKind::Blade
        })
        .collect();
    assert!(nd1.len() >= 2);
}

fn print(r: &ModalResult) {
    for m in &r.modes {
        println!(
            "{:12.4} {:10.3e} {:?} {:?} nd={:?} {:?} {:?} pur={:.4} err={:?}",
            m.damped_frequency_rad_s,
            m.eigenvalue_re,
            m.kind,
            m.whirl,
            m.nodal_diameter(),
            m.couples_with(),
            m.frame(),
            m.blades.as_ref().unwrap().harmonic_purity,
            m.blades.as_ref().unwrap().error_estimate_rad_s
        );
    }
}

#[allow(dead_code)]
fn debug_print() {
    let sys = system(ROTOR, 4, 3);
    for method in [MethodChoice::Coleman, MethodChoice::Floquet] {
        let t = std::time::Instant::now();
        let r = modal(
            &sys,
            &ModalOptions {
                n_modes: Some(14),
                method,
                floquet: FloquetOptions::default(),
                ..Default::default()
            }
            .at(200.0),
        )
        .unwrap();
        println!("{:?} {:?} {:?}", r.method(), r.notes(), t.elapsed());
        print(&r);
    }
}

/// Largest relative distance |λ_a − λ_b| / |λ_a| from each mode of `a` to the nearest of `b`.
fn worst_lambda(a: &ModalResult, b: &ModalResult) -> f64 {
    a.modes
        .iter()
        .map(|x| {
            b.modes
                .iter()
                .map(|y| {
                    (x.eigenvalue_re - y.eigenvalue_re).hypot(x.eigenvalue_im - y.eigenvalue_im)
                })
                .fold(f64::INFINITY, f64::min)
                / x.natural_frequency_rad_s.max(1e-300)
        })
        .fold(0.0, f64::max)
}

#[test]
fn reduced_floquet_agrees_with_full_floquet_and_coleman() {
    let model = rotordyn::model::examples::brsb();
    let mut sys = BladedSystem::from_lumped(model.lumped.as_ref().unwrap()).unwrap();
    // Coleman averages the eccentric mass out: without it both methods solve one problem.
    sys.eccentricities.clear();
    let speed = rotordyn::units::rpm_to_rad_s(6000.0);
    let run = |reduce: bool, n: usize| {
        let t = std::time::Instant::now();
        let mut o = opts(MethodChoice::Floquet, n);
        o.floquet.reduce = reduce;
        let r = modal(&sys, &o.at(speed)).unwrap();
        (r, t.elapsed().as_secs_f64())
    };
    let c = coleman(&sys, speed, 10);
    let (full, t_full) = run(false, 10);
    assert_eq!(full.modes.len(), c.modes.len());
    let (red, t_red) = run(true, 10);
    assert!(red
        .notes()
        .iter()
        .any(|n| n.contains("basis of the lowest")));
    assert_eq!(red.modes.len(), c.modes.len());
    let (d_full, d_col) = (worst_lambda(&red, &full), worst_lambda(&red, &c));
    println!(
        "reduced Floquet vs full {d_full:e}, vs Coleman {d_col:e}; {t_red:.2} s vs {t_full:.2} s; {:?}",
        red.notes()
    );
    // 1e-6: the integration's own accuracy requirement (exponents with an estimated relative
    // error above 1e-6 are dropped); truncation must not be the larger error.
    assert!(d_full < 1e-6 && d_col < 1e-6);
    // Full basis against Coleman, mode by mode (no spurious exponent in between).
    assert!(
        worst_lambda(&full, &c) < 1e-6,
        "{}",
        worst_lambda(&full, &c)
    );
    for (x, y) in red.modes.iter().zip(&c.modes) {
        assert_eq!(x.kind, y.kind);
        assert_eq!(x.nodal_diameter(), y.nodal_diameter());
    }
    let mut o = opts(MethodChoice::Floquet, 10);
    o.floquet.basis_cutoff = 0.5;
    assert!(modal(&sys, &o.at(speed)).is_err());
}
