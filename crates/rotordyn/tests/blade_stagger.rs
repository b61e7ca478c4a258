//! The staggered blade (bending in and out of the plane of rotation, coupled by the stagger
//! angle β) against the one-direction blade, invariance and closed forms
//! (docs/theory/blade-stagger.md).

use faer::Mat;
use rotordyn::analysis::blade_alone::{blade_modes, staggered_modes};
use rotordyn::elements::blade::{
    blade_matrices, staggered_blade_matrices, BladeDof, BladeGeometry, BladeMatrices, Direction,
};

mod cantilever;
use cantilever::southwell_analytic;

const E: f64 = 2.0e11;
const G: f64 = 7.7e10;
const RHO: f64 = 7800.0;

/// A tapered Timoshenko blade with rotary inertia, different width and thickness tapers.
fn tapered() -> BladeGeometry {
    BladeGeometry {
        width_tip: 0.03,
        thickness_tip: 0.006,
        ..BladeGeometry::uniform(0.3, 0.2, 0.05, 0.01, E, G, RHO, 6)
    }
}

/// The same blade with width and thickness swapped.
fn swapped(g: &BladeGeometry) -> BladeGeometry {
    BladeGeometry {
        width_root: g.thickness_root,
        width_tip: g.thickness_tip,
        thickness_root: g.width_root,
        thickness_tip: g.width_tip,
        ..g.clone()
    }
}

/// Indices of the DOFs of kind `a` or `b` in a staggered blade's layout (all nodes).
fn slots(m: &BladeMatrices, a: BladeDof, b: BladeDof) -> Vec<usize> {
    (0..m.n())
        .filter(|&i| {
            let d = m.node_dofs[i % m.node_dofs.len()];
            d == a || d == b
        })
        .collect()
}

fn sub(a: &Mat<f64>, r: &[usize], c: &[usize]) -> Mat<f64> {
    Mat::from_fn(r.len(), c.len(), |i, j| a[(r[i], c[j])])
}

fn rel(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    (a - b).norm_max() / b.norm_max().max(f64::MIN_POSITIVE)
}

/// Largest relative difference between `s` restricted to (`u`, `w`) slots and the one-direction
/// matrices `iu` (on u) and `iw` (on w), and the largest u–w cross entry relative to the matrix.
fn compare(s: &BladeMatrices, iu: &BladeMatrices, iw: &BladeMatrices) -> (f64, f64) {
    let u = slots(s, BladeDof::U, BladeDof::ThetaU);
    let w = slots(s, BladeDof::W, BladeDof::ThetaW);
    let mut worst = 0.0f64;
    let mut cross = 0.0f64;
    for (a, bu, bw) in [
        (&s.m, &iu.m, &iw.m),
        (&s.k, &iu.k, &iw.k),
        (&s.kg, &iu.kg, &iw.kg),
        (&s.ms, &iu.ms, &iw.ms),
    ] {
        worst = worst.max(rel(&sub(a, &u, &u), bu));
        worst = worst.max(rel(&sub(a, &w, &w), bw));
        cross = cross.max(sub(a, &u, &w).norm_max() / a.norm_max());
    }
    let vrel = |a: Vec<f64>, b: &[f64]| {
        let s = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs() / s)
            .fold(0.0, f64::max)
    };
    let pick = |v: &[f64], idx: &[usize]| idx.iter().map(|&i| v[i]).collect::<Vec<_>>();
    worst = worst
        .max(vrel(pick(&s.p_n, &u), &iu.p_n))
        .max(vrel(pick(&s.p_rn, &u), &iu.p_rn))
        .max(vrel(pick(&s.p_w, &w), &iw.p_w))
        .max(vrel(pick(&s.p_rw, &w), &iw.p_rw));
    (worst, cross)
}

#[test]
fn zero_stagger_is_the_in_plane_blade_plus_the_out_of_plane_blade() {
    let g = tapered();
    let s = staggered_blade_matrices(&g, 0.0).unwrap();
    let iu = blade_matrices(&g, Direction::InPlane).unwrap();
    let iw = blade_matrices(&g, Direction::OutOfPlane).unwrap();
    let (worst, cross) = compare(&s, &iu, &iw);
    // Same integrands, products associated differently: round-off only.
    assert!(
        worst < 1e-13,
        "β = 0 differs from the one-direction blades: {worst:e}"
    );
    assert_eq!(cross, 0.0, "β = 0 must not couple u and w");
    // The in-plane coupling integrals vanish on w and vice versa.
    let w = slots(&s, BladeDof::W, BladeDof::ThetaW);
    assert!(w.iter().all(|&i| s.p_n[i] == 0.0 && s.p_rn[i] == 0.0));
}

#[test]
fn quarter_turn_stagger_swaps_width_and_thickness() {
    // At β = 90° the chord lies along the spin axis: in-plane bending has the depth h, and the
    // blade is the one-direction pair of the blade with b and h swapped, spin softening included.
    let g = tapered();
    let s = staggered_blade_matrices(&g, 90f64.to_radians()).unwrap();
    let gs = swapped(&g);
    let iu = blade_matrices(&gs, Direction::InPlane).unwrap();
    let iw = blade_matrices(&gs, Direction::OutOfPlane).unwrap();
    let (worst, cross) = compare(&s, &iu, &iw);
    // cos(π/2) = 6e-17 instead of 0 leaks into the cross blocks; the rest is round-off.
    assert!(
        worst < 1e-13,
        "β = 90° differs from the swapped blades: {worst:e}"
    );
    assert!(cross < 1e-15, "β = 90°: u–w coupling {cross:e}");
    for speed in [0.0, 300.0, 900.0] {
        let st = staggered_modes(&g, 90f64.to_radians(), speed, 6).unwrap();
        let mut want: Vec<f64> = blade_modes(&gs, Direction::InPlane, speed, 6)
            .unwrap()
            .frequencies_rad_s
            .into_iter()
            .chain(
                blade_modes(&gs, Direction::OutOfPlane, speed, 6)
                    .unwrap()
                    .frequencies_rad_s,
            )
            .collect();
        want.sort_by(f64::total_cmp);
        for (a, b) in st.frequencies_rad_s.iter().zip(&want) {
            assert!((a - b).abs() < 1e-10 * b, "{speed} rad/s: {a} vs {b}");
        }
    }
}

#[test]
fn non_rotating_frequencies_do_not_depend_on_the_stagger() {
    // At rest nothing distinguishes the plane of rotation: the staggered blade's matrices are
    // the principal-axes pair turned by β, so the frequencies are the union of the in-plane and
    // out-of-plane ones for every β (tapered Timoshenko blade with rotary inertia).
    let g = tapered();
    let mut want: Vec<f64> = [Direction::InPlane, Direction::OutOfPlane]
        .iter()
        .flat_map(|&d| blade_modes(&g, d, 0.0, 8).unwrap().frequencies_rad_s)
        .collect();
    want.sort_by(f64::total_cmp);
    for deg in [0.0, 20.0, 45.0, 70.0, 135.0, -30.0] {
        let r = staggered_modes(&g, f64::to_radians(deg), 0.0, 8).unwrap();
        for (a, b) in r.frequencies_rad_s.iter().zip(&want) {
            // Eigenvalues of an orthogonally transformed pencil: round-off of the solver.
            assert!((a - b).abs() < 1e-10 * b, "β = {deg}°: {a} vs {b}");
        }
    }
}

#[test]
fn a_square_section_ignores_the_stagger_even_when_rotating() {
    // b = h along the whole span: the section is isotropic, so β changes nothing (the spin
    // softening acts on u whatever the chord's direction).
    let g = BladeGeometry {
        width_tip: 0.012,
        thickness_tip: 0.012,
        ..BladeGeometry::uniform(0.3, 0.2, 0.02, 0.02, E, G, RHO, 6)
    };
    let base = staggered_modes(&g, 0.0, 700.0, 8).unwrap();
    for deg in [15.0, 45.0, 80.0] {
        let r = staggered_modes(&g, f64::to_radians(deg), 700.0, 8).unwrap();
        for (a, b) in r.frequencies_rad_s.iter().zip(&base.frequencies_rad_s) {
            assert!((a - b).abs() < 1e-10 * b, "β = {deg}°: {a} vs {b}");
        }
    }
}

#[test]
fn southwell_coefficients_of_staggered_modes() {
    // Uniform Euler–Bernoulli blade, L = 1, δ = R_d/L = 0.5, b/h = 5, β = 30°. At rest the
    // modes bend along the chord (depth b) or its normal (depth h); first-order perturbation
    // in Ω² gives dω²/dΩ² = κ_k − (share of the mode's translation in the plane of rotation):
    // κ_k − cos²β along the chord, κ_k − sin²β along the normal, with κ_k the analytic
    // Southwell coefficient (spin softening acts on u = cos β d_c − sin β d_n only).
    let g = BladeGeometry {
        shear: false,
        rotary_inertia: false,
        ..BladeGeometry::uniform(1.0, 0.5, 0.05, 0.01, E, G, RHO, 40)
    };
    let beta = 30f64.to_radians();
    let roots: [f64; 2] = [1.875_104_068_711_961, 4.694_091_132_974_175];
    let a = g.width_root * g.thickness_root;
    let ei = |i: f64| (E * i / (RHO * a)).sqrt();
    let (i_c, i_n) = (
        g.section(0.0, Direction::InPlane).inertia,
        g.section(0.0, Direction::OutOfPlane).inertia,
    );
    // (frequency at rest, expected coefficient): normal modes 1, 2 and chord mode 1.
    let expect = [
        (
            roots[0].powi(2) * ei(i_n),
            southwell_analytic(roots[0], 0.5) - beta.sin().powi(2),
        ),
        (
            roots[0].powi(2) * ei(i_c),
            southwell_analytic(roots[0], 0.5) - beta.cos().powi(2),
        ),
        (
            roots[1].powi(2) * ei(i_n),
            southwell_analytic(roots[1], 0.5) - beta.sin().powi(2),
        ),
    ];
    // T = Ω√(ρAL⁴/EI_n) = 0.1: the O(T²) curvature of ω²(Ω²) is then 1.3e-5 relative
    // (mode 1; 6.6e-5 at T = 0.2, the expected 4×), while at T ≤ 0.05 the round-off of the
    // eigenvalues (~1e-13 of ω²) divided by the small change Ω²κ dominates (measured
    // scatter 4e-4 at T = 0.01, 5e-5 at T = 0.05).
    let w0 = staggered_modes(&g, beta, 0.0, 3).unwrap().frequencies_rad_s;
    let speed = 0.1 * ei(i_n);
    let wt = staggered_modes(&g, beta, speed, 3)
        .unwrap()
        .frequencies_rad_s;
    for (m, &(f0, coef)) in expect.iter().enumerate() {
        // 40 elements: the rest frequencies agree with the analytic ones to ~1e-7.
        assert!(
            (w0[m] - f0).abs() < 1e-6 * f0,
            "mode {m}: {} vs {f0}",
            w0[m]
        );
        let fe = (wt[m].powi(2) - w0[m].powi(2)) / (speed * speed);
        // Curvature (≤ 1.3e-5) plus round-off (≤ 1e-5): 1e-4 would still catch a softening
        // share off by 1e-4 (sin²β and cos²β differ by 0.5).
        assert!(
            (fe - coef).abs() < 1e-4 * coef.abs(),
            "mode {m}: FE {fe} vs first-order {coef}"
        );
    }
}

#[test]
fn stagger_moves_each_family_between_its_in_plane_and_out_of_plane_values() {
    // Rotating at T = 3 (normal direction): the chordwise mode is softest at β = 0 (in plane)
    // and stiffest at β = 90° (out of plane); the normal-direction mode the other way round,
    // monotonically in between.
    let g = BladeGeometry {
        shear: false,
        rotary_inertia: false,
        ..BladeGeometry::uniform(1.0, 0.5, 0.05, 0.01, E, G, RHO, 20)
    };
    let i_n = g.section(0.0, Direction::OutOfPlane).inertia;
    let speed = 3.0 * (E * i_n / (RHO * g.width_root * g.thickness_root)).sqrt();
    let (mut normal, mut chord) = (vec![], vec![]);
    for k in 0..=6 {
        let b = f64::to_radians(15.0 * k as f64);
        let f = staggered_modes(&g, b, speed, 2).unwrap().frequencies_rad_s;
        normal.push(f[0]);
        chord.push(f[1]);
    }
    assert!(normal.windows(2).all(|w| w[1] < w[0]), "{normal:?}");
    assert!(chord.windows(2).all(|w| w[1] > w[0]), "{chord:?}");
    // Endpoints: the one-direction blades (chordwise bending is the in-plane blade at β = 0).
    let ip = blade_modes(&g, Direction::InPlane, speed, 1)
        .unwrap()
        .frequencies_rad_s[0];
    let op = blade_modes(&g, Direction::OutOfPlane, speed, 1)
        .unwrap()
        .frequencies_rad_s[0];
    assert!((chord[0] - ip).abs() < 1e-10 * ip && (normal[0] - op).abs() < 1e-10 * op);
}

#[test]
fn staggered_coupling_integrals_and_rigid_motions() {
    // Rigid translation along u and along w, rigid rotation about the root in each plane: the
    // coupling integrals give m_b and S1 − R_d m_b in the moving direction only, spin softening
    // sees the u translation only, and K_b has all four in its null space.
    let g = tapered();
    let s = staggered_blade_matrices(&g, 35f64.to_radians()).unwrap();
    let n = s.n();
    let r = g.root_radius;
    let mode = |d: BladeDof, t: BladeDof, rot: bool| -> Vec<f64> {
        (0..n)
            .map(|i| {
                let k = s.node_dofs[i % 4];
                let x = s.x[i / 4];
                if k == d {
                    if rot {
                        x
                    } else {
                        1.0
                    }
                } else if k == t && rot {
                    1.0
                } else {
                    0.0
                }
            })
            .collect()
    };
    let tu = mode(BladeDof::U, BladeDof::ThetaU, false);
    let tw = mode(BladeDof::W, BladeDof::ThetaW, false);
    let ru = mode(BladeDof::U, BladeDof::ThetaU, true);
    let rw = mode(BladeDof::W, BladeDof::ThetaW, true);
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let quad = |a: &Mat<f64>, p: &[f64], q: &[f64]| {
        (0..n)
            .map(|i| (0..n).map(|j| p[i] * a[(i, j)] * q[j]).sum::<f64>())
            .sum::<f64>()
    };
    let m = s.mass;
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12 * m.max(s.s2);
    assert!(close(dot(&s.p_n, &tu), m) && close(dot(&s.p_w, &tw), m));
    assert!(close(dot(&s.p_n, &tw), 0.0) && close(dot(&s.p_w, &tu), 0.0));
    assert!(close(dot(&s.p_rn, &tu), s.s1) && close(dot(&s.p_rw, &tw), s.s1));
    assert!(close(dot(&s.p_n, &ru), s.s1 - r * m) && close(dot(&s.p_w, &rw), s.s1 - r * m));
    assert!(close(quad(&s.m, &tu, &tu), m) && close(quad(&s.m, &tu, &tw), 0.0));
    assert!(close(quad(&s.ms, &tu, &tu), m) && close(quad(&s.ms, &tw, &tw), 0.0));
    assert!(close(quad(&s.kg, &ru, &ru), s.s2 - r * s.s1));
    assert!(close(quad(&s.kg, &rw, &rw), s.s2 - r * s.s1));
    let kscale = s.k.norm_max();
    for q in [&tu, &tw, &ru, &rw] {
        for i in 0..n {
            let kq: f64 = (0..n).map(|j| s.k[(i, j)] * q[j]).sum();
            assert!(
                kq.abs() < 1e-10 * kscale,
                "K_b · rigid ≠ 0 at row {i}: {kq}"
            );
        }
    }
}
