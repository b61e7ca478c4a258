//! The bladed rotor's model side: lumped BRSB model and blade rows in files, the BladedSystem
//! builders, and physics checks of the assembled equations (docs/theory/brsb-lumped-model.md).

use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use rotordyn::assembly::bladed::BladedSystem;
use rotordyn::assembly::RotorSystem;
use rotordyn::integrate::bladed::{jacobi_integral, BladedTransient, LUMPED_PAIRS};
use rotordyn::integrate::StepControl;
use rotordyn::integrate::{dopri5, DopriOptions, OutputSpec, SpeedProfile};
use rotordyn::linalg::eig::dense_quadratic_eigen;
use rotordyn::model::examples;
use rotordyn::model::lumped::LumpedModel;
use rotordyn::model::Model;

fn brsb_lumped() -> LumpedModel {
    examples::brsb().lumped.unwrap()
}

/// The example without damping, gravity and eccentricity, with `elements` per blade.
fn conservative(elements: usize) -> LumpedModel {
    let mut l = brsb_lumped();
    (l.c1, l.c2, l.c3, l.c_t, l.gravity, l.e) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let b = l.blades.as_mut().unwrap();
    b.beta = 0.0;
    b.geometry.elements = elements;
    l
}

/// Undamped natural frequencies (rad/s, ascending) of M z̈ + K z = 0.
fn frequencies(m: &Mat<f64>, k: &Mat<f64>) -> Vec<f64> {
    let n = m.nrows();
    let e = dense_quadratic_eigen(m, &Mat::zeros(n, n), k).unwrap();
    let mut w: Vec<f64> = e.values.iter().map(|l| l.im).filter(|w| *w > 0.0).collect();
    w.sort_by(f64::total_cmp);
    w
}

#[test]
fn brsb_toml_parses_to_the_built_in_model() {
    let m = Model::from_toml_str(examples::BRSB_TOML, "brsb.toml").unwrap();
    assert_eq!(m, examples::brsb());
    examples::brsb().validate("brsb").unwrap();
}

#[test]
fn brsb_builds_a_bladed_system() {
    let s = BladedSystem::from_lumped(&brsb_lumped()).unwrap();
    // 7 rotor coordinates plus 4 blades × 8 elements × 2 DOFs.
    assert_eq!(s.n(), 7 + 4 * 16);
    assert_eq!(s.dof_name(4), "phi");
    assert_eq!(s.stages[0].angles.len(), 4);
}

#[test]
fn jacobi_integral_is_conserved_at_constant_speed() {
    // Free response of the undamped, unforced lumped model with n = 4 flexible blades at
    // Ω = 1200 rad/s from an arbitrary initial state that excites every coordinate. DOPRI5 at
    // rtol 1e-11: the Jacobi integral may drift only at the integrator's error level. The
    // naive energy ½żᵀMż + ½zᵀKz is not conserved (the drive exchanges energy with the
    // system), so a conserved J is not an accident of weak coupling.
    // Euler–Bernoulli blades of 2 elements keep the highest frequency (hence the explicit
    // step count) low; the coupling terms are the same.
    let mut l = conservative(2);
    l.blades.as_mut().unwrap().geometry.shear = false;
    l.blades.as_mut().unwrap().geometry.rotary_inertia = false;
    let sys = BladedSystem::from_lumped(&l).unwrap();
    let n = sys.n();
    let w = 1200.0;
    let q0: Vec<f64> = (0..n)
        .map(|i| if i < 7 { 2e-5 } else { 1e-4 } * (1.0 + (i as f64 * 1.7).sin()))
        .collect();
    let v0: Vec<f64> = (0..n).map(|i| 5e-3 * (i as f64 * 0.9).cos()).collect();
    let mut tr = BladedTransient::new(sys.clone(), SpeedProfile::Constant(w), vec![]).unwrap();
    let t1 = 0.01; // about two revolutions
    let out = OutputSpec::uniform(0.0, t1, 40);
    let opts = DopriOptions {
        step: StepControl {
            rtol: 1e-11,
            atol: 1e-16,
            atol_v: 1e-13,
            ..Default::default()
        },
    };
    let res = dopri5(&mut tr, 0.0, &q0, &v0, &out, &opts).unwrap();
    let j0 = jacobi_integral(&sys, &LUMPED_PAIRS, w, 0.0, &q0, &v0);
    assert!(j0 > 0.0);
    let (mut drift, mut naive_var) = (0.0f64, 0.0f64);
    let naive = |t: f64, q: &[f64], v: &[f64]| {
        let pm = sys.periodic_matrices(w * t, w, 0.0);
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                e += 0.5 * (v[i] * pm.m[(i, j)] * v[j] + q[i] * pm.k[(i, j)] * q[j]);
            }
        }
        e
    };
    let e0 = naive(0.0, &q0, &v0);
    for (k, &t) in res.times.iter().enumerate() {
        let (q, v) = (res.q_row(k), res.v_row(k));
        let j = jacobi_integral(&sys, &LUMPED_PAIRS, w, w * t, q, v);
        drift = drift.max((j - j0).abs() / j0);
        naive_var = naive_var.max((naive(t, q, v) - e0).abs() / e0);
    }
    eprintln!(
        "Jacobi integral drift {drift:.3e}, naive energy variation {naive_var:.3e}, {} steps",
        res.stats.steps
    );
    // 1e-7: a few hundred steps at a local error of 1e-11 relative, with dense output.
    assert!(drift < 1e-7, "Jacobi integral drifts by {drift:e}");
    assert!(naive_var > 1e-4, "naive energy should vary: {naive_var:e}");
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_at_all_angles() {
    // Also for a single mistuned blade (no cancellation of the S1 terms).
    let mut one = brsb_lumped();
    {
        let b = one.blades.as_mut().unwrap();
        b.angles = vec![0.3];
        b.e_factors = vec![1.05];
        b.mass_factors = vec![0.97];
    }
    for l in [brsb_lumped(), one] {
        let sys = BladedSystem::from_lumped(&l).unwrap();
        let n = sys.n();
        for k in 0..12 {
            let eta = k as f64 * 0.55;
            let m = sys.periodic_matrices(eta, 800.0, 30.0).m;
            // The blade element matrices are symmetric to round-off (quadrature sums).
            let big = (0..n).map(|i| m[(i, i)].abs()).fold(0.0, f64::max);
            for i in 0..n {
                for j in 0..n {
                    let d = (m[(i, j)] - m[(j, i)]).abs();
                    assert!(d <= 1e-14 * big, "M not symmetric at ({i}, {j}): {d:e}");
                }
            }
            assert!(
                m.llt(Side::Lower).is_ok(),
                "M not positive definite at η = {eta}"
            );
        }
    }
}

#[test]
fn gravity_sag_matches_the_spring_network() {
    // At rest, K z = f. Closed form of the three-mass spring chain in y, with the disk
    // carrying its blades' weight: y2 (k13 kb1/(k13 + kb1) + k23 kb3/(k23 + kb3))
    // = −(m2 + n m_b) g − k13 m1 g/(k13 + kb1) − k23 m3 g/(k23 + kb3). Blades uniform and
    // Euler–Bernoulli, so the blade along +x droops exactly as a cantilever under its weight,
    // w_tip = −ρ A g L⁴/(8 E I) (Hermite elements with consistent loads are nodally exact).
    let mut l = brsb_lumped();
    l.kb1 = [1.3e7, 0.8e7];
    {
        let b = l.blades.as_mut().unwrap();
        b.geometry.width_tip = b.geometry.width_root;
        b.geometry.thickness_tip = b.geometry.thickness_root;
        b.geometry.shear = false;
    }
    let sys = BladedSystem::from_lumped(&l).unwrap();
    let n = sys.n();
    let pm = sys.periodic_matrices(0.0, 0.0, 0.0);
    let f = sys.forcing(0.0, 0.0, 0.0);
    let z = pm.k.partial_piv_lu().solve(Mat::from_fn(n, 1, |i, _| f[i]));
    let g = l.gravity;
    let b = l.blades.as_ref().unwrap();
    let geo = &b.geometry;
    let area = geo.width_root * geo.thickness_root;
    let mb = geo.rho * area * geo.length;
    let (k1, k3) = (
        l.k13 * l.kb1[1] / (l.k13 + l.kb1[1]),
        l.k23 * l.kb3[1] / (l.k23 + l.kb3[1]),
    );
    let load = -(l.m2 + 4.0 * mb) * g
        - l.k13 * l.m1 * g / (l.k13 + l.kb1[1])
        - l.k23 * l.m3 * g / (l.k23 + l.kb3[1]);
    let y2 = load / (k1 + k3);
    let y1 = (l.k13 * y2 - l.m1 * g) / (l.k13 + l.kb1[1]);
    let y3 = (l.k23 * y2 - l.m3 * g) / (l.k23 + l.kb3[1]);
    // 1e-10: a dense LU of a well-scaled system, relative.
    for (i, want) in [(1, y1), (3, y2), (6, y3)] {
        assert!(
            (z[(i, 0)] - want).abs() < 1e-10 * want.abs(),
            "{}: {} vs {want}",
            sys.dof_name(i),
            z[(i, 0)]
        );
    }
    for i in [0, 2, 5] {
        assert!(
            z[(i, 0)].abs() < 1e-12,
            "{} = {}",
            sys.dof_name(i),
            z[(i, 0)]
        );
    }
    // The eccentric disk mass twists the shaft by its weight's moment: φ = −g m2 e / kφ
    // (e at 0°; the blades' own weight moments cancel for four evenly spaced blades, and
    // their deflection feeds back ~1e-11 of kφ, below the tolerance).
    let phi = -g * l.m2 * l.e / l.k_phi;
    assert!(
        (z[(4, 0)] - phi).abs() < 1e-9 * phi.abs(),
        "phi {} vs {phi}",
        z[(4, 0)]
    );
    // Blade 1 points along +x (ϑ = 0): its in-plane deflection is along +y.
    let ei = geo.e * geo.thickness_root * geo.width_root.powi(3) / 12.0;
    let tip = -geo.rho * area * g * geo.length.powi(4) / (8.0 * ei);
    let off = sys.blade_offset(0, 0) + 2 * (geo.elements - 1);
    assert!(
        (z[(off, 0)] - tip).abs() < 1e-9 * tip.abs(),
        "tip {} vs {tip}",
        z[(off, 0)]
    );
    // The blade along +y (ϑ = 90°) is loaded along its axis, but the twist φ turns it and
    // gives it the tangential weight component g φ: tip deflection −φ × (the full-g droop).
    let off2 = sys.blade_offset(0, 1) + 2 * (geo.elements - 1);
    let want = -z[(4, 0)] * tip;
    // 1e-6: the value is ~5e-9 of the droop, so round-off of droop-sized terms is ~1e-8 of it.
    assert!(
        (z[(off2, 0)] - want).abs() < 1e-6 * want.abs(),
        "{} vs {want}",
        z[(off2, 0)]
    );
}

#[test]
fn rigid_blades_add_their_mass_and_inertia_to_the_disk() {
    // Very stiff blades (E × 1e6): the first lateral frequency at rest is that of the
    // three-mass chain with m2 + n m_b, and the torsional one √(kφ/(J + n S2)). The residual
    // blade flexibility shifts them by about ½(ω/ω_blade)² × n S2/(J + n S2) ~ 1e-8 (E × 1e4
    // gave the predicted 1e-6); 1e-6 allows it.
    let mut l = conservative(6);
    l.blades.as_mut().unwrap().geometry.e *= 1e6;
    l.blades.as_mut().unwrap().geometry.g *= 1e6;
    let sys = BladedSystem::from_lumped(&l).unwrap();
    let blade = &sys.stages[0].blades[0];
    let (mb, s2) = (blade.mass, blade.s2);
    let pm = sys.periodic_matrices(0.0, 0.0, 0.0);
    let w = frequencies(&pm.m, &pm.k);
    // Chain in x: masses m1, m2 + 4 m_b, m3.
    let m = Mat::from_fn(3, 3, |i, j| {
        if i == j {
            [l.m1, l.m2 + 4.0 * mb, l.m3][i]
        } else {
            0.0
        }
    });
    let k = Mat::from_fn(3, 3, |i, j| match (i, j) {
        (0, 0) => l.kb1[0] + l.k13,
        (1, 1) => l.k13 + l.k23,
        (2, 2) => l.kb3[0] + l.k23,
        (0, 1) | (1, 0) => -l.k13,
        (1, 2) | (2, 1) => -l.k23,
        _ => 0.0,
    });
    let lat = frequencies(&m, &k)[0];
    let tor = (l.k_phi / (l.j + 4.0 * s2)).sqrt();
    let near = |x: f64| w.iter().map(|v| (v - x).abs() / x).fold(f64::MAX, f64::min);
    eprintln!(
        "rigid-blade limit: lateral {:.3e}, torsion {:.3e}",
        near(lat),
        near(tor)
    );
    assert!(near(lat) < 1e-6, "lateral {lat} not found in {:?}", &w[..6]);
    assert!(near(tor) < 1e-6, "torsion {tor} not found in {:?}", &w[..6]);
    // With the nominal (flexible) blades the torsional frequency moves measurably.
    let flex = BladedSystem::from_lumped(&conservative(6)).unwrap();
    let pf = flex.periodic_matrices(0.0, 0.0, 0.0);
    let wf = frequencies(&pf.m, &pf.k);
    let nearf = wf
        .iter()
        .map(|v| (v - tor).abs() / tor)
        .fold(f64::MAX, f64::min);
    eprintln!("flexible blades: torsion shift {nearf:.3e}");
    eprintln!(
        "example at rest, Hz: {:?}",
        wf.iter()
            .take(12)
            .map(|w| (w / std::f64::consts::TAU * 10.0).round() / 10.0)
            .collect::<Vec<_>>()
    );
    // The in-plane zero-nodal-diameter blade motion couples with torsion (0.5 % < shift).
    assert!(
        nearf > 5e-3,
        "flexible blades should move the torsional mode: {nearf:e}"
    );
}

#[test]
fn blades_on_a_finite_element_disk_act_as_mass_and_polar_inertia_when_rigid() {
    // Friswell's rotor with four very stiff blades on disk 2: the lowest modes at rest equal
    // those of the plain rotor with that disk's mass + 4 m_b, polar inertia + 4 S2 and
    // diametral inertia + 4 S2/2 (rigid tilt of the blades). 1e-6 as above.
    let text = examples::FRISWELL_TOML.to_string()
        + r#"
[[blades]]
node = 4
count = 4
length = 0.1
root_radius = 0.175
width_root = 0.01
thickness_root = 0.03
E = 211e13
G = 81.2e13
rho = 7810.0
elements = 4
"#;
    let model = Model::from_toml_str(&text, "bladed.toml").unwrap();
    let rs = RotorSystem::assemble(&model).unwrap();
    let sys = BladedSystem::from_model(&model, &rs, 0.0).unwrap();
    let pm = sys.periodic_matrices(0.0, 0.0, 0.0);
    let w = frequencies(&pm.m, &pm.k);
    let b = &sys.stages[0].blades[0];
    let mut plain = Model::from_toml_str(examples::FRISWELL_TOML, "f.toml").unwrap();
    let d = plain.disks.iter_mut().find(|d| d.node == 4).unwrap();
    d.mass += 4.0 * b.mass;
    d.ip += 4.0 * b.s2;
    d.id += 2.0 * b.s2;
    let rp = RotorSystem::assemble(&plain).unwrap();
    let mp = rp.matrices_at(0.0);
    let wp = frequencies(&mp.m, &mp.k);
    // The free rotor's rigid axial and torsional modes (round-off frequencies) are skipped.
    for (i, want) in wp.iter().filter(|&&w| w > 1.0).take(6).enumerate() {
        let err = w
            .iter()
            .map(|v| (v - want).abs() / want)
            .fold(f64::MAX, f64::min);
        assert!(err < 1e-6, "mode {i}: {want} not matched ({err:e})");
    }
}

#[test]
fn blade_rows_in_files_are_checked() {
    let base = examples::FRISWELL_TOML.to_string();
    let row = |extra: &str| {
        format!(
            "{base}\n[[blades]]\nlength = 0.1\nroot_radius = 0.175\nwidth_root = 0.01\n\
             thickness_root = 0.03\nE = 2e11\nnu = 0.3\nrho = 7800.0\n{extra}\n"
        )
    };
    let err = |text: String| {
        Model::from_toml_str(&text, "b.toml")
            .unwrap_err()
            .to_string()
    };
    let e = err(row("node = 3\ncount = 4"));
    assert!(
        e.contains("blades 0") && e.contains("node") && e.contains("disk"),
        "{e}"
    );
    let e = err(row("node = 4"));
    assert!(e.contains("count"), "{e}");
    let e = err(row("node = 4\ncount = 3\ne_factors = [1.0, 1.1]"));
    assert!(e.contains("e_factors") && e.contains("3 blades"), "{e}");
    let e = err(row("node = 4\nangles = [0.0, 360.0]"));
    assert!(e.contains("same angle"), "{e}");
    let e = err(row("node = 4\ncount = 2\nelements = 0"));
    assert!(e.contains("elements"), "{e}");
    // Torsion switched off: the builder names the missing DOF.
    let text = row("node = 4\ncount = 4") + "\n[dofs]\ntorsion = false\n";
    let model = Model::from_toml_str(&text, "b.toml").unwrap();
    let rs = RotorSystem::assemble(&model).unwrap();
    let e = BladedSystem::from_model(&model, &rs, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("torsion"), "{e}");
    // Out-of-plane and staggered blades build (they couple to z, rx, ry as well).
    for extra in ["direction = \"out-of-plane\"", "stagger = 25.0"] {
        let model =
            Model::from_toml_str(&row(&format!("node = 4\ncount = 4\n{extra}")), "b").unwrap();
        let rs = RotorSystem::assemble(&model).unwrap();
        let sys = BladedSystem::from_model(&model, &rs, 0.0).unwrap();
        assert!(sys.stages[0].tilt.is_some() && sys.stages[0].z.is_some());
    }
    // Stagger and direction together, or a stagger out of range, are refused.
    let e = err(row(
        "node = 4\ncount = 4\nstagger = 10.0\ndirection = \"in-plane\"",
    ));
    assert!(e.contains("stagger") && e.contains("direction"), "{e}");
    let e = err(row("node = 4\ncount = 4\nstagger = 200.0"));
    assert!(e.contains("stagger") && e.contains("180"), "{e}");
}

#[test]
fn lumped_files_are_checked() {
    let err = |from: &str, to: &str| {
        let text = examples::BRSB_TOML.replacen(from, to, 1);
        assert_ne!(text, examples::BRSB_TOML, "{from} not found");
        Model::from_toml_str(&text, "brsb.toml")
            .unwrap_err()
            .to_string()
    };
    let e = err("m1 = 3.0", "m1 = -3.0");
    assert!(
        e.contains("brsb.toml: lumped") && e.contains("m1") && e.contains("-3"),
        "{e}"
    );
    let e = err("kb1 = 1e7", "kb1 = [1e7, 2e7, 3e7]");
    assert!(e.contains("kb1") && e.contains("[x, y]"), "{e}");
    let e = err("count = 4", "count = 0");
    assert!(e.contains("lumped.blades") && e.contains("count"), "{e}");
    let e = err("direction = \"in-plane\"", "direction = \"out-of-plane\"");
    assert!(e.contains("in-plane"), "{e}");
    let e = err("count = 4", "count = 4\nnode = 2");
    assert!(e.contains("node"), "{e}");
    let e = err("k_phi = 2.0e5", "k_phi = 2.0e5\nk_psi = 1.0");
    assert!(e.contains("k_psi"), "{e}");
    let e = err("nu = 0.34", "nu = 0.6");
    assert!(e.contains("nu"), "{e}");
    // Anisotropic supports and explicit angles parse.
    let text = examples::BRSB_TOML
        .replacen("kb1 = 1e7", "kb1 = [1e7, 2e7]", 1)
        .replacen("count = 4", "angles = [0, 90, 185, 270]", 1)
        .replacen("gravity = true", "gravity = 9.81", 1);
    let m = Model::from_toml_str(&text, "b").unwrap();
    let l = m.lumped.unwrap();
    assert_eq!(l.kb1, [1e7, 2e7]);
    assert_eq!(l.gravity, 9.81);
    assert!((l.blades.unwrap().angles[2] - 185f64.to_radians()).abs() < 1e-15);
}

#[test]
fn staggered_blades_on_the_lumped_rotor_couple_only_through_u() {
    use rotordyn::analysis::blade_alone::blade_modes;
    use rotordyn::elements::blade::Direction;
    use rotordyn::integrate::bladed::rotor_fixed_matrices;
    // Stagger 0: w is uncoupled (no axial or tilt coordinates), so the frequencies are those
    // of the in-plane system plus n copies of the clamped out-of-plane blade's.
    let plain = conservative(3);
    let mut st = plain.clone();
    st.blades.as_mut().unwrap().stagger = Some(0.0);
    let at_rest = |l: &LumpedModel| {
        let sys = BladedSystem::from_lumped(l).unwrap();
        let pm = sys.periodic_matrices(0.0, 0.0, 0.0);
        frequencies(&pm.m, &pm.k)
    };
    let row = plain.blades.as_ref().unwrap();
    let oop = blade_modes(&row.geometry, Direction::OutOfPlane, 0.0, 100).unwrap();
    let mut want = at_rest(&plain);
    for _ in 0..row.count() {
        want.extend(&oop.frequencies_rad_s);
    }
    want.sort_by(f64::total_cmp);
    let got = at_rest(&st);
    assert_eq!(got.len(), want.len());
    for (a, b) in got.iter().zip(&want) {
        // Two eigen-solutions of the same uncoupled problem: round-off.
        assert!((a - b).abs() < 1e-9 * b, "{a} vs {b}");
    }
    // Stagger 20°: u and w couple; the equations still come from a time-invariant Lagrangian
    // in rotor-fixed coordinates (symmetric M_w, K_w, skew C_w, angle-independent).
    st.blades.as_mut().unwrap().stagger = Some(20f64.to_radians());
    let sys = BladedSystem::from_lumped(&st).unwrap();
    let (m0, c0, k0) = rotor_fixed_matrices(&sys, &LUMPED_PAIRS, 1200.0, 0.0);
    let asym = |a: &Mat<f64>, s: f64| (a - a.transpose() * s).norm_max() / a.norm_max();
    assert!(asym(&m0, 1.0) < 1e-12 && asym(&k0, 1.0) < 1e-12 && asym(&c0, -1.0) < 1e-12);
    let (m1, c1, k1) = rotor_fixed_matrices(&sys, &LUMPED_PAIRS, 1200.0, 1.1);
    for (a, b) in [(&m1, &m0), (&c1, &c0), (&k1, &k0)] {
        assert!((a - b).norm_max() < 1e-12 * b.norm_max());
    }
    // And the w DOFs do reach the hub: the rotor rows of M couple to them through u.
    let off = sys.blade_offset(0, 0);
    let b = &sys.stages[0].blades[0];
    let w_tip = b.tip_translation().0 + 2;
    assert!(sys.periodic_matrices(0.3, 0.0, 0.0).m[(2, off + w_tip)].abs() > 0.0);
}
