use super::*;
use crate::assembly::RotorSystem;
use crate::model::{examples, Model};

/// A deterministic pseudo-random sequence in [−1, 1).
fn noise(seed: u64, n: usize) -> Vec<f64> {
    let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    (0..n)
        .map(|_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

/// Friswell's rotor with `count` blades on disk 2, staggered by `stagger` degrees if given.
fn friswell(count: usize, stagger: Option<f64>) -> BladedSystem {
    let st = stagger.map_or(String::new(), |b| format!("stagger = {b}\n"));
    let text = examples::FRISWELL_TOML.to_string()
        + &format!(
            "\n[[blades]]\nnode = 4\ncount = {count}\nlength = 0.1\nroot_radius = 0.175\n\
             width_root = 0.01\nthickness_root = 0.03\nE = 211e9\nG = 81.2e9\nrho = 7810.0\n\
             elements = 3\n{st}"
        );
    let model = Model::from_toml_str(&text, "bladed.toml").unwrap();
    let rs = RotorSystem::assemble(&model).unwrap();
    BladedSystem::from_model(&model, &rs, 300.0).unwrap()
}

/// The lumped models (damped, gravity, eccentric; the rub benchmark) and FE rotors with a
/// blade row on a tilting hub, straight and staggered.
fn systems() -> Vec<(&'static str, BladedSystem)> {
    let lumped = |m: Model| BladedSystem::from_lumped(m.lumped.as_ref().unwrap()).unwrap();
    vec![
        ("brsb", lumped(examples::brsb())),
        ("benchmark", lumped(examples::brsb_rub_benchmark())),
        ("fe", friswell(5, None)),
        ("fe staggered", friswell(4, Some(30.0))),
    ]
}

#[test]
fn structured_products_equal_dense_products() {
    for (name, sys) in systems() {
        let n = sys.n();
        let layout = Layout::of(&sys);
        for speed in [250.0, 1000.0] {
            let mut op = ArrowProduct::fit(&sys, speed, &layout).expect(name);
            // Not vacuous: every blade couples through a basis much smaller than the blade.
            for s in op.sizes() {
                let m = sys.stages[0].blades[0].n();
                assert!(s[0] >= 1 && s[3] >= 1, "{name}: no coupling {s:?}");
                assert!(
                    s.iter().take(4).all(|&r| r <= 4 && r < m),
                    "{name}: ranks {s:?}"
                );
            }
            for (k, eta) in [0.0, 0.3, 1.9, 2.5133, 4.4, 123.4].into_iter().enumerate() {
                let seed = 10 * k as u64;
                let q = noise(seed, n);
                let v = noise(seed + 1, n);
                let a = noise(seed + 2, n);
                let pm = sys.periodic_matrices(eta, speed, 0.0);
                let f = sys.forcing(eta, speed, 0.0);
                op.set_angle(eta);
                let mut r = vec![0.0; n];
                op.apply(&q, &v, &a, &mut r);
                let fs = load_scale(&sys, speed, &f);
                for i in 0..n {
                    let (mut want, mut scale) = (-f[i], 0.0);
                    for j in 0..n {
                        for x in [
                            pm.m[(i, j)] * a[j],
                            pm.c[(i, j)] * v[j],
                            pm.k[(i, j)] * q[j],
                        ] {
                            want += x;
                            scale += x.abs();
                        }
                    }
                    // Products: other summation order and Fourier-fitted entries, a few
                    // ulps of the row's sum of |terms| (1e-12 leaves margin; a missing or
                    // wrong entry is of the order of its term). Forcing: hub loads are sums
                    // of blade loads that cancel, ~1e-16 of the largest load (1e-10 as the
                    // Fourier fit's own check).
                    let tol = 1e-12 * scale + 1e-10 * fs;
                    assert!(
                        (r[i] - want).abs() <= tol,
                        "{name} Ω {speed} η {eta} row {i}: {} vs {want} (tol {tol:e})",
                        r[i]
                    );
                }
            }
        }
    }
}

#[test]
fn tilting_hubs_and_banded_blades_take_their_paths() {
    // The FE hubs carry tilt coupling (the degree-2 harmonics of the rigid blade tilt
    // inertia enter the rotor block); the lumped blades are banded (two DOFs per node,
    // half bandwidth 3) and go through the diagonal form.
    let fe = friswell(5, None);
    assert!(fe.stages[0].tilt.is_some());
    let op = ArrowProduct::fit(&fe, 500.0, &Layout::of(&fe)).unwrap();
    assert!(op.rotor_varying_and_band().0 > 0);
    let lumped = BladedSystem::from_lumped(&examples::brsb().lumped.unwrap()).unwrap();
    let op = ArrowProduct::fit(&lumped, 500.0, &Layout::of(&lumped)).unwrap();
    assert_eq!(op.rotor_varying_and_band().1, Some(3));
}

#[test]
fn a_blade_block_that_varies_with_the_angle_is_refused() {
    // The structured form assumes constant blade blocks: with the hub coordinates moved
    // into the first blade block (which then holds angle-dependent coupling entries), the
    // fit must refuse and leave the system to the dense products.
    let sys = BladedSystem::from_lumped(&examples::brsb().lumped.unwrap()).unwrap();
    let mut layout = Layout::of(&sys);
    let (off, m) = layout.blocks[0];
    layout.blocks[0] = (2, m + off - 2);
    layout.nr = 2;
    assert!(ArrowProduct::fit(&sys, 500.0, &layout).is_none());
}
