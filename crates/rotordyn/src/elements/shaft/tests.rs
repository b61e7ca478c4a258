//! Shaft element matrices against the closed forms of REFERENCES §1.

use super::*;
use crate::model::examples::{steel, uniform_shaft};

fn element() -> ShaftElement {
    uniform_shaft(0.25, 0.05, 1, &steel()).remove(0)
}

/// Closed-form per-plane matrices (Friswell et al. 2010, eq. 5.111–5.113).
fn closed_form(e: &ShaftElement) -> (Mat4, Mat4, Mat4) {
    let l = e.length;
    let d = e.od_left;
    let a = std::f64::consts::PI * d * d / 4.0;
    let i = std::f64::consts::PI * d.powi(4) / 64.0;
    let (ee, rho) = (e.material.e, e.material.rho);
    let p = shear_parameter(e);
    let kf = ee * i / ((1.0 + p) * l.powi(3));
    let k = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, (4.0 + p) * l * l, -6.0 * l, (2.0 - p) * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, (2.0 - p) * l * l, -6.0 * l, (4.0 + p) * l * l],
    ]
    .map(|r| r.map(|v| v * kf));
    let (m1, m2, m3) = (
        312.0 + 588.0 * p + 280.0 * p * p,
        44.0 + 77.0 * p + 35.0 * p * p,
        108.0 + 252.0 * p + 140.0 * p * p,
    );
    let (m4, m5, m6) = (
        26.0 + 63.0 * p + 35.0 * p * p,
        8.0 + 14.0 * p + 7.0 * p * p,
        6.0 + 14.0 * p + 7.0 * p * p,
    );
    let mf = rho * a * l / (840.0 * (1.0 + p).powi(2));
    let mt = [
        [m1, m2 * l, m3, -m4 * l],
        [m2 * l, m5 * l * l, m4 * l, -m6 * l * l],
        [m3, m4 * l, m1, -m2 * l],
        [-m4 * l, -m6 * l * l, -m2 * l, m5 * l * l],
    ]
    .map(|r| r.map(|v| v * mf));
    let (aa, bb, dd) = (
        3.0 - 15.0 * p,
        4.0 + 5.0 * p + 10.0 * p * p,
        -1.0 - 5.0 * p + 5.0 * p * p,
    );
    let rf = rho * i / (30.0 * (1.0 + p).powi(2) * l);
    let mr = [
        [36.0, aa * l, -36.0, aa * l],
        [aa * l, bb * l * l, -aa * l, dd * l * l],
        [-36.0, -aa * l, 36.0, -aa * l],
        [aa * l, dd * l * l, -aa * l, bb * l * l],
    ]
    .map(|r| r.map(|v| v * rf));
    (k, mt, mr)
}

fn assert_close(a: &Mat4, b: &Mat4, what: &str) {
    let scale = b.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    for r in 0..4 {
        for c in 0..4 {
            // Quadrature of polynomials is exact; 1e-12 of the largest entry is round-off.
            assert!(
                (a[r][c] - b[r][c]).abs() <= 1e-12 * scale,
                "{what}[{r}][{c}]: {} vs {}",
                a[r][c],
                b[r][c]
            );
        }
    }
}

#[test]
fn shear_parameter_of_check_element() {
    // REFERENCES §1: L = 0.25, D = 0.05, E = 211e9, G = 81.2e9 gives φ = 0.08795566.
    // One unit in the last printed digit: the reference may be truncated, not rounded.
    let phi = shear_parameter(&element());
    assert!((phi - 0.08795566).abs() < 1e-8, "{phi}");
}

#[test]
fn quadrature_matrices_equal_closed_form() {
    let e = element();
    let (k, mt, mr) = closed_form(&e);
    let p = plane_matrices(&e);
    assert_close(&p.k, &k, "K");
    assert_close(&p.mt, &mt, "M_T");
    assert_close(&p.mr, &mr, "M_R");
}

#[test]
fn euler_bernoulli_limit_without_shear() {
    let mut e = element();
    e.shear = false;
    assert_eq!(shear_parameter(&e), 0.0);
    let (k, _, _) = closed_form(&e);
    assert_close(&plane_matrices(&e).k, &k, "K(φ=0)");
    // Classic EB entry 12EI/L³.
    let i = std::f64::consts::PI * 0.05f64.powi(4) / 64.0;
    assert!((k[0][0] - 12.0 * 211e9 * i / 0.25f64.powi(3)).abs() < 1e-6 * k[0][0]);
}

fn is_symmetric(m: &Mat12) -> bool {
    (0..12).all(|i| (0..12).all(|j| (m[i][j] - m[j][i]).abs() <= 1e-12 * (m[i][j].abs() + 1.0)))
}

#[test]
fn symmetry_and_skew_symmetry() {
    let mut e = element();
    e.od_right = 0.08;
    e.id_right = 0.02;
    let s = shaft_matrices(&e);
    assert!(is_symmetric(&s.m));
    assert!(is_symmetric(&s.k));
    for i in 0..12 {
        for j in 0..12 {
            assert!(
                (s.g[i][j] + s.g[j][i]).abs() <= 1e-15,
                "G not skew at {i},{j}"
            );
        }
    }
    assert!(s.g.iter().flatten().any(|v| *v != 0.0));
}

#[test]
fn rigid_body_motions_are_stress_free() {
    // Translation in x and y, axial translation, torsional rotation, and small tilt about x
    // and y (with the matching translations) cause no strain.
    let mut e = element();
    e.od_right = 0.07;
    let k = shaft_matrices(&e).k;
    let l = e.length;
    let mut modes: Vec<[f64; 12]> = Vec::new();
    for d in [0usize, 1, 2, 5] {
        let mut v = [0.0; 12];
        v[d] = 1.0;
        v[d + 6] = 1.0;
        modes.push(v);
    }
    // Tilt about y by β: u = β z, ry = β.
    let mut v = [0.0; 12];
    v[4] = 1.0;
    v[10] = 1.0;
    v[6] = l;
    modes.push(v);
    // Tilt about x by α: v = −α z, rx = α.
    let mut v = [0.0; 12];
    v[3] = 1.0;
    v[9] = 1.0;
    v[7] = -l;
    modes.push(v);
    let scale = k.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    for (n, v) in modes.iter().enumerate() {
        for r in 0..12 {
            let f: f64 = (0..12).map(|c| k[r][c] * v[c]).sum();
            assert!(f.abs() < 1e-9 * scale, "rigid mode {n} row {r}: {f}");
        }
    }
}

#[test]
fn mass_matrix_carries_the_element_mass() {
    // uᵀ M u for a unit x translation equals the element mass (exactly, for any taper).
    let mut e = element();
    e.od_right = 0.09;
    e.id_right = 0.03;
    let m = shaft_matrices(&e).m;
    let mass =
        e.material.rho * crate::elements::section::Section::of_element(&e).mean_area() * e.length;
    for d in [0usize, 1, 2] {
        let s = m[d][d] + m[d][d + 6] + m[d + 6][d] + m[d + 6][d + 6];
        assert!((s - mass).abs() < 1e-12 * mass, "dof {d}: {s} vs {mass}");
    }
}

#[test]
fn tapered_element_with_equal_ends_is_uniform() {
    let e = element();
    let mut t = e.clone();
    t.od_right = t.od_left * (1.0 + 1e-12);
    let (a, b) = (shaft_matrices(&e), shaft_matrices(&t));
    for i in 0..12 {
        for j in 0..12 {
            assert!((a.k[i][j] - b.k[i][j]).abs() <= 1e-9 * (a.k[i][j].abs() + 1.0));
        }
    }
}
