//! The staggered blade: bending in the plane of rotation (u) and along the spin axis (w),
//! coupled by the stagger angle β between the chord (width b) and the plane of rotation.
//!
//! Node DOFs [u, θu, w, θw]. The section's principal axes are the chord c = cos β e_t +
//! sin β e_z and its normal n = −sin β e_t + cos β e_z; bending along c has the depth b
//! (I_c = h b³/12, the one-direction `InPlane` section), along n the depth h (I_n = b h³/12,
//! `OutOfPlane`). Each principal direction is interpolated with its own Timoshenko shape
//! functions (its own shear parameter), and the fields are rotated: u = cos β d_c − sin β d_n,
//! w = sin β d_c + cos β d_n (the same for the section rotations). Mass, bending, shear and
//! centrifugal stiffening are those of the two principal beams; the spin softening is
//! ∫ρA u² (only u changes the distance to the spin axis) plus ∫ρI_ww θw² (the section's
//! rotation about the tangential axis). Derivation: docs/theory/blade-stagger.md.

use faer::Mat;

use super::super::quadrature::gauss6;
use super::super::shaft::shape_functions;
use super::{shear_parameter, BladeDof, BladeGeometry, BladeMatrices, Direction};
use crate::error::{Error, Result};

/// Element field vectors over the element DOFs [u0, θu0, w0, θw0, u1, θu1, w1, θw1].
#[derive(Default)]
struct Fields {
    /// Principal deflections d_c, d_n and rotations θ_c, θ_n.
    dc: [f64; 8],
    dn: [f64; 8],
    tc: [f64; 8],
    tn: [f64; 8],
    /// Their x-derivatives.
    ddc: [f64; 8],
    ddn: [f64; 8],
    dtc: [f64; 8],
    dtn: [f64; 8],
}

/// Matrices of the staggered blade (stagger `stagger` rad) over the node DOFs [u, θu, w, θw],
/// root node included.
pub fn staggered_blade_matrices(geo: &BladeGeometry, stagger: f64) -> Result<BladeMatrices> {
    geo.validate()?;
    if !stagger.is_finite() {
        return Err(Error::invalid(
            "blade",
            "stagger",
            stagger,
            "a finite angle (radians here; degrees in model files)",
        ));
    }
    let (sb, cb) = stagger.sin_cos();
    let ne = geo.elements;
    let n = 4 * (ne + 1);
    let le = geo.length / ne as f64;
    let kappa = geo.shear_coefficient();
    let mut m = Mat::<f64>::zeros(n, n);
    let mut k = Mat::<f64>::zeros(n, n);
    let mut kg = Mat::<f64>::zeros(n, n);
    let mut ms = Mat::<f64>::zeros(n, n);
    let (mut p_n, mut p_rn) = (vec![0.0; n], vec![0.0; n]);
    let (mut p_w, mut p_rw) = (vec![0.0; n], vec![0.0; n]);
    let (mut mass, mut s1, mut s2) = (0.0, 0.0, 0.0);
    for e in 0..ne {
        let x0 = e as f64 * le;
        let phi_c = shear_parameter(geo, x0, le, Direction::InPlane);
        let phi_n = shear_parameter(geo, x0, le, Direction::OutOfPlane);
        let off = 4 * e;
        // Six-point Gauss is exact: polynomial integrands of degree ≤ 8 (linear taper).
        for (xi, wq) in gauss6() {
            let x = x0 + xi * le;
            let (sc, sn) = (
                geo.section(x, Direction::InPlane),
                geo.section(x, Direction::OutOfPlane),
            );
            let r = geo.root_radius + x;
            let fc = shape_functions(xi, le, phi_c);
            let fnn = shape_functions(xi, le, phi_n);
            // Principal nodal values: d_c = cos β u + sin β w, d_n = −sin β u + cos β w.
            let mut f = Fields::default();
            for a in 0..4 {
                let (node, slot) = (a / 2, a % 2);
                let (iu, iw) = (4 * node + slot, 4 * node + 2 + slot);
                let put = |v: &mut [f64; 8], val: f64, (gu, gw): (f64, f64)| {
                    v[iu] += gu * val;
                    v[iw] += gw * val;
                };
                let (c, nn) = ((cb, sb), (-sb, cb));
                put(&mut f.dc, fc.0[a], c);
                put(&mut f.ddc, fc.1[a] / le, c);
                put(&mut f.tc, fc.2[a], c);
                put(&mut f.dtc, fc.3[a] / le, c);
                put(&mut f.dn, fnn.0[a], nn);
                put(&mut f.ddn, fnn.1[a] / le, nn);
                put(&mut f.tn, fnn.2[a], nn);
                put(&mut f.dtn, fnn.3[a] / le, nn);
            }
            let comb = |a: &[f64; 8], ga: f64, b: &[f64; 8], gb: f64| -> [f64; 8] {
                std::array::from_fn(|i| ga * a[i] + gb * b[i])
            };
            let u = comb(&f.dc, cb, &f.dn, -sb);
            let w = comb(&f.dc, sb, &f.dn, cb);
            let du = comb(&f.ddc, cb, &f.ddn, -sb);
            let dw = comb(&f.ddc, sb, &f.ddn, cb);
            let tw = comb(&f.tc, sb, &f.tn, cb);
            let gc = comb(&f.ddc, 1.0, &f.tc, -1.0);
            let gn = comb(&f.ddn, 1.0, &f.tn, -1.0);
            let rho_a = geo.rho * sc.area;
            let (ic, i_n) = (sc.inertia, sn.inertia);
            // ∫z² dA about the tangential axis: the out-of-plane section rotation's inertia.
            let i_ww = ic * sb * sb + i_n * cb * cb;
            let gak = kappa * geo.g * sc.area;
            let t = geo.centrifugal_force(x);
            let dl = wq * le;
            mass += dl * rho_a;
            s1 += dl * rho_a * r;
            s2 += dl * rho_a * r * r;
            for a in 0..8 {
                p_n[off + a] += dl * rho_a * u[a];
                p_rn[off + a] += dl * rho_a * r * u[a];
                p_w[off + a] += dl * rho_a * w[a];
                p_rw[off + a] += dl * rho_a * r * w[a];
                for b in 0..8 {
                    let mut kab = geo.e * (ic * f.dtc[a] * f.dtc[b] + i_n * f.dtn[a] * f.dtn[b]);
                    if geo.shear {
                        kab += gak * (gc[a] * gc[b] + gn[a] * gn[b]);
                    }
                    let mt = rho_a * (u[a] * u[b] + w[a] * w[b]);
                    let (mr, msr) = if geo.rotary_inertia {
                        (
                            geo.rho * (ic * f.tc[a] * f.tc[b] + i_n * f.tn[a] * f.tn[b]),
                            geo.rho * i_ww * tw[a] * tw[b],
                        )
                    } else {
                        (0.0, 0.0)
                    };
                    let (i, j) = (off + a, off + b);
                    k[(i, j)] += dl * kab;
                    m[(i, j)] += dl * (mt + mr);
                    kg[(i, j)] += dl * t * (du[a] * du[b] + dw[a] * dw[b]);
                    ms[(i, j)] += dl * (rho_a * u[a] * u[b] + msr);
                }
            }
        }
    }
    Ok(BladeMatrices {
        direction: Direction::InPlane,
        stagger: Some(stagger),
        node_dofs: vec![BladeDof::U, BladeDof::ThetaU, BladeDof::W, BladeDof::ThetaW],
        m,
        k,
        kg,
        ms,
        p_n,
        p_rn,
        p_w,
        p_rw,
        mass,
        s1,
        s2,
        x: (0..=ne).map(|i| i as f64 * le).collect(),
    })
}
