//! Rotating tapered blade element and the blade-alone analysis against published and exact values.

use rotordyn::analysis::blade_alone::{blade_fan, blade_modes};
use rotordyn::elements::blade::{blade_matrices, BladeGeometry, Direction};

mod cantilever;
use cantilever::southwell_analytic;

const E: f64 = 2.0e11;
const G: f64 = 7.7e10;
const RHO: f64 = 7800.0;

/// A uniform 1 m blade, 0.05 × 0.01 m, shear and rotary inertia off (Euler–Bernoulli).
fn eb_blade(elements: usize) -> BladeGeometry {
    BladeGeometry {
        shear: false,
        rotary_inertia: false,
        ..BladeGeometry::uniform(1.0, 0.0, 0.05, 0.01, E, G, RHO, elements)
    }
}

/// √(ρA L⁴/EI) of the root section bending in `dir`: ω̄ = ω · this, T = Ω · this.
fn time_scale(g: &BladeGeometry, dir: Direction) -> f64 {
    let s = g.section(0.0, dir);
    (g.rho * s.area * g.length.powi(4) / (g.e * s.inertia)).sqrt()
}

/// Dimensionless frequencies ω̄ of the first `n` modes at dimensionless speed `t`.
fn dimensionless(g: &BladeGeometry, dir: Direction, t: f64, n: usize) -> Vec<f64> {
    let ts = time_scale(g, dir);
    let r = blade_modes(g, dir, t / ts, n).unwrap();
    r.frequencies_rad_s.iter().map(|w| w * ts).collect()
}

/// REFERENCES §6, δ = 0 (T, modes 1–3).
const ROTATING: [(f64, [f64; 3]); 5] = [
    (0.0, [3.5160, 22.0345, 61.6972]),
    (2.0, [4.1373, 22.6149, 62.2732]),
    (4.0, [5.5850, 24.2733, 63.9668]),
    (6.0, [7.3604, 26.8091, 66.6839]),
    (10.0, [11.2023, 33.6404, 74.6493]),
];

#[test]
fn rotating_uniform_cantilever_flapwise_matches_references() {
    let g = eb_blade(40);
    for (t, want) in ROTATING {
        let got = dimensionless(&g, Direction::OutOfPlane, t, 3);
        for m in 0..3 {
            let rel = (got[m] - want[m]).abs() / want[m];
            // The bar is 0.5 %.
            assert!(
                rel < 5e-3,
                "T = {t} mode {}: {} vs {}",
                m + 1,
                got[m],
                want[m]
            );
            // The table has 4 decimals (rounding ≤ 5e-5) and 40 cubic elements leave a
            // discretisation error below 1e-5 on ω̄ ≤ 75 (O(h⁴), see the convergence test):
            // 1e-4 absolute is the table's own precision, 50× tighter than the bar.
            assert!(
                (got[m] - want[m]).abs() < 1e-4,
                "T = {t} mode {}: {} vs {}",
                m + 1,
                got[m],
                want[m]
            );
        }
    }
}

#[test]
fn in_plane_spin_softening_at_t10() {
    let g = eb_blade(40);
    let got = dimensionless(&g, Direction::InPlane, 10.0, 2);
    // REFERENCES §6: ω_c² = ω_f² − T², 4-decimal values: 1e-4 absolute as above.
    for (m, want) in [5.0490, 32.1197].iter().enumerate() {
        assert!(
            (got[m] - want).abs() < 1e-4,
            "mode {}: {} vs {want}",
            m + 1,
            got[m]
        );
    }
    // And exactly the flapwise eigenvalues shifted by T² (same K_b + Ω²K_G, M_s = M_b).
    let flap = dimensionless(&g, Direction::OutOfPlane, 10.0, 2);
    for m in 0..2 {
        let shifted = (flap[m].powi(2) - 100.0).sqrt();
        // Round-off only: the two eigenproblems differ by a multiple of M exactly.
        assert!(
            (got[m] - shifted).abs() < 1e-9 * flap[m].powi(2),
            "mode {}",
            m + 1
        );
    }
}

#[test]
fn tapered_non_rotating_cantilever() {
    // Thickness taper h = h0(1 − cξ), constant width, flapwise; λ = ωL²√(ρA0/EI0).
    for (c, want) in [
        (0.5, [3.8238, 18.3173, 47.2648]),
        (0.8, [4.2925, 15.7427, 36.8846]),
    ] {
        let g = BladeGeometry {
            thickness_tip: 0.01 * (1.0 - c),
            ..eb_blade(80)
        };
        let got = dimensionless(&g, Direction::OutOfPlane, 0.0, 3);
        for m in 0..3 {
            // 4 decimals in the table; 80 elements converge far below that: 1e-4 absolute.
            assert!(
                (got[m] - want[m]).abs() < 1e-4,
                "c = {c} mode {}: {} vs {}",
                m + 1,
                got[m],
                want[m]
            );
        }
    }
}

#[test]
fn width_taper_is_the_in_plane_depth() {
    // A width taper bends in plane like a thickness taper bends out of plane (b ↔ h swap).
    let a = BladeGeometry {
        width_tip: 0.05 * 0.4,
        thickness_tip: 0.01 * 0.7,
        ..eb_blade(30)
    };
    let b = BladeGeometry {
        width_root: 0.01,
        width_tip: 0.01 * 0.7,
        thickness_root: 0.05,
        thickness_tip: 0.05 * 0.4,
        ..eb_blade(30)
    };
    let fa = blade_modes(&a, Direction::InPlane, 0.0, 3).unwrap();
    let fb = blade_modes(&b, Direction::OutOfPlane, 0.0, 3).unwrap();
    for m in 0..3 {
        // Identical matrices up to round-off.
        let (x, y) = (fa.frequencies_rad_s[m], fb.frequencies_rad_s[m]);
        assert!((x - y).abs() < 1e-9 * x, "mode {}: {x} vs {y}", m + 1);
    }
}

#[test]
fn timoshenko_tends_to_euler_bernoulli_as_slenderness_grows() {
    let mut last_ratio = 0.0;
    let mut last_scaled = 0.0;
    for slender in [5.0, 10.0, 20.0, 50.0, 100.0] {
        let h = 1.0 / slender;
        let timo = BladeGeometry::uniform(1.0, 0.0, 0.05, h, E, G, RHO, 60);
        let eb = BladeGeometry {
            shear: false,
            rotary_inertia: false,
            ..timo.clone()
        };
        let wt = blade_modes(&timo, Direction::OutOfPlane, 0.0, 1)
            .unwrap()
            .frequencies_rad_s[0];
        let we = blade_modes(&eb, Direction::OutOfPlane, 0.0, 1)
            .unwrap()
            .frequencies_rad_s[0];
        let ratio = wt / we;
        // Shear and rotary inertia only lower the frequency, less so for slender blades.
        assert!(
            ratio < 1.0 && ratio > last_ratio,
            "L/h = {slender}: ratio {ratio}"
        );
        last_ratio = ratio;
        // First-order theory: 1 − ratio ∝ (h/L)²; the scaled defect settles to a constant.
        let scaled = (1.0 - ratio) * slender * slender;
        if slender == 100.0 {
            // Between L/h = 50 and 100 the higher-order terms change it by well under 2 %.
            assert!(
                (scaled - last_scaled).abs() < 0.02 * scaled,
                "{scaled} vs {last_scaled}"
            );
        }
        last_scaled = scaled;
    }
    assert!(1.0 - last_ratio < 1e-3, "L/h = 100: ratio {last_ratio}");
}

#[test]
fn convergence_in_blade_elements_is_fourth_order() {
    for t in [0.0, 6.0] {
        let exact = dimensionless(&eb_blade(256), Direction::OutOfPlane, t, 2);
        let err = |n: usize| {
            let f = dimensionless(&eb_blade(n), Direction::OutOfPlane, t, 2);
            (f[1] - exact[1]).abs()
        };
        let (e4, e8) = (err(4), err(8));
        let order = (e4 / e8).log2();
        // Cubic Hermite elements: eigenvalue error O(h⁴); allow pre-asymptotic ±0.5.
        assert!(
            (3.5..4.5).contains(&order),
            "T = {t}: observed order {order}"
        );
    }
}

#[test]
fn hub_radius_raises_the_frequencies() {
    let base = eb_blade(40);
    let hub = BladeGeometry {
        root_radius: 1.0,
        ..base.clone()
    };
    let a = dimensionless(&base, Direction::OutOfPlane, 4.0, 3);
    let b = dimensionless(&hub, Direction::OutOfPlane, 4.0, 3);
    for m in 0..3 {
        assert!(
            b[m] > a[m],
            "mode {}: δ = 1 {} ≤ δ = 0 {}",
            m + 1,
            b[m],
            a[m]
        );
    }
    // At rest the hub radius has no effect at all.
    let a0 = dimensionless(&base, Direction::OutOfPlane, 0.0, 3);
    let b0 = dimensionless(&hub, Direction::OutOfPlane, 0.0, 3);
    for m in 0..3 {
        assert!((a0[m] - b0[m]).abs() < 1e-9 * a0[m]);
    }
}

#[test]
fn coupling_integrals_are_exact() {
    // Tapered in both directions, off-axis root, Timoshenko: closed forms for m_b, S1, S2.
    let g = BladeGeometry {
        width_tip: 0.03,
        thickness_tip: 0.004,
        root_radius: 0.3,
        elements: 7,
        ..BladeGeometry::uniform(0.8, 0.3, 0.05, 0.01, E, G, RHO, 7)
    };
    let mats = blade_matrices(&g, Direction::InPlane).unwrap();
    let (l, r) = (g.length, g.root_radius);
    let a0 = g.width_root * g.thickness_root;
    let (tb, th) = (g.tau_b(), g.tau_h());
    // ρA(x) = ρA0[1 − (τb+τh)x/L + τbτh x²/L²]; moments ∫x^k ρA dx in closed form.
    let mom = |k: i32| {
        let k = k as f64;
        RHO * a0
            * (l.powf(k + 1.0) / (k + 1.0) - (tb + th) * l.powf(k + 1.0) / (k + 2.0)
                + tb * th * l.powf(k + 1.0) / (k + 3.0))
    };
    let mass = mom(0);
    let s1 = r * mom(0) + mom(1);
    let s2 = r * r * mom(0) + 2.0 * r * mom(1) + mom(2);
    // Gauss quadrature of polynomials: exact up to round-off.
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * b.abs();
    assert!(close(mats.mass, mass), "{} vs {mass}", mats.mass);
    assert!(close(mats.s1, s1));
    assert!(close(mats.s2, s2));
    assert!(close(g.centrifugal_force(0.0), s1), "T̂(0) = S1");
    // Rigid translation (w = 1, θ = 0) and rigid rotation about the root (w = x, θ = 1).
    let n = mats.n();
    let trans: Vec<f64> = (0..n).map(|i| if i % 2 == 0 { 1.0 } else { 0.0 }).collect();
    let rot: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { mats.x[i / 2] } else { 1.0 })
        .collect();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    assert!(close(dot(&mats.p_n, &trans), mass));
    assert!(close(dot(&mats.p_rn, &trans), s1));
    assert!(close(dot(&mats.p_n, &rot), s1 - r * mass));
    // Quadratic forms: qᵀMq = m_b for the translation, qᵀK_Gq = ∫T̂ = S2 − R_d S1 for the
    // rotation, and K_b has both rigid motions in its null space.
    let quad = |a: &faer::Mat<f64>, q: &[f64]| {
        (0..n)
            .map(|i| (0..n).map(|j| q[i] * a[(i, j)] * q[j]).sum::<f64>())
            .sum::<f64>()
    };
    assert!(close(quad(&mats.ms, &trans), mass));
    assert!(close(quad(&mats.kg, &rot), s2 - r * s1));
    let kscale = mats.k[(n - 2, n - 2)];
    for q in [&trans, &rot] {
        for i in 0..n {
            let kq: f64 = (0..n).map(|j| mats.k[(i, j)] * q[j]).sum();
            assert!(
                kq.abs() < 1e-10 * kscale,
                "K_b · rigid ≠ 0 at row {i}: {kq}"
            );
        }
    }
}

#[test]
fn fan_is_monotone_for_flapwise_and_validates_input() {
    let g = eb_blade(20);
    let speeds: Vec<f64> = (0..6).map(|i| i as f64 * 50.0).collect();
    let fan = blade_fan(&g, Direction::OutOfPlane, &speeds, 3).unwrap();
    assert_eq!(fan.frequencies_rad_s.len(), 3);
    for track in &fan.frequencies_rad_s {
        // Centrifugal stiffening only raises flapwise frequencies (K_G is positive semidefinite).
        assert!(track.windows(2).all(|w| w[1] > w[0]), "{track:?}");
    }
    let bad = BladeGeometry {
        width_tip: -1.0,
        ..g.clone()
    };
    let e = blade_fan(&bad, Direction::OutOfPlane, &speeds, 3).unwrap_err();
    assert!(e.to_string().contains("width_tip"), "{e}");
    let none = BladeGeometry {
        elements: 0,
        ..g.clone()
    };
    assert!(blade_modes(&none, Direction::InPlane, 0.0, 1).is_err());
    assert!(blade_fan(&g, Direction::InPlane, &speeds, 0).is_err());
    assert!(blade_modes(&g, Direction::InPlane, f64::NAN, 1).is_err());
}

#[test]
fn hub_ratio_enters_as_the_analytic_southwell_coefficient() {
    // Roots of cos β cosh β = −1 for modes 1 and 2.
    let betas = [1.875_104_068_711_961, 4.694_091_132_974_175];
    for delta in [0.0, 0.5, 1.0] {
        let g = BladeGeometry {
            root_radius: delta,
            ..eb_blade(40)
        };
        let t = 0.02;
        let w0 = dimensionless(&g, Direction::OutOfPlane, 0.0, 2);
        let wt = dimensionless(&g, Direction::OutOfPlane, t, 2);
        for m in 0..2 {
            let fe = (wt[m].powi(2) - w0[m].powi(2)) / (t * t);
            let exact = southwell_analytic(betas[m], delta);
            // The finite difference carries the O(T²) curvature of ω̄²(T²) (observed ≤ 1.3e-5
            // relative at T = 0.02, mode 1) plus discretisation and round-off far below it:
            // 1e-4 leaves margin yet would catch a wrong hub (δ) term, which is O(1).
            assert!(
                (fe - exact).abs() < 1e-4 * exact,
                "δ = {delta} mode {}: FE {fe} vs analytic {exact}",
                m + 1
            );
        }
    }
}
