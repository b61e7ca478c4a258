//! Flexible (shell) disk element: annular Mindlin plate ring elements with Fourier harmonics,
//! against published tables, the Kirchhoff Bessel-function solution, convergence, and the
//! Southwell form of the spinning disk.

#[path = "flexible_disk/bessel.rs"]
mod bessel;
#[path = "flexible_disk/kirchhoff.rs"]
mod kirchhoff;

use faer::Mat;
use rotordyn::elements::flexible_disk::{
    block_matrices, rotating_frame, BlockMatrices, DiskGeometry, Fields, Prestress,
};
use rotordyn::linalg::eig::{dense_quadratic_eigen, undamped_symmetric_eigen};

const E: f64 = 200e9;
const NU: f64 = 0.3;
const RHO: f64 = 7800.0;

/// A uniform annular disk, bore `b`, rim `a`, thickness `h`.
fn uniform(b: f64, a: f64, h: f64, elements: usize) -> DiskGeometry {
    DiskGeometry {
        profile: vec![(b, h), (a, h)],
        e: E,
        nu: NU,
        rho: RHO,
        shear_coefficient: 5.0 / 6.0,
        elements,
        rim_pull: 0.0,
    }
}

/// DOFs that stay when the bore node (node 0) is clamped.
fn free_dofs(blk: &BlockMatrices) -> Vec<usize> {
    (blk.fields.per_node()..blk.len()).collect()
}

fn sub(a: &Mat<f64>, idx: &[usize]) -> Mat<f64> {
    Mat::from_fn(idx.len(), idx.len(), |i, j| a[(idx[i], idx[j])])
}

/// Sorted natural frequencies (rad/s) of the bore-clamped block at rest.
fn clamped_frequencies(geo: &DiskGeometry, n: usize, inplane: bool) -> Vec<f64> {
    let blk = block_matrices(geo, Fields { n, inplane }, &Prestress::zero(geo));
    let idx = free_dofs(&blk);
    // Inverse form K⁻¹M (eigenvalues 1/ω²): the thin plate's fibre-rotation inertia ρh³/12
    // puts shear frequencies ~1e5 above the bending ones, and the lowest modes keep full
    // relative accuracy only as the dominant eigenvalues of the inverse problem.
    let e = undamped_symmetric_eigen(&sub(&blk.ke, &idx), &sub(&blk.m, &idx)).unwrap();
    let mut w: Vec<f64> = e
        .values
        .iter()
        .filter(|v| v.im > 0.0)
        .map(|v| 1.0 / v.im)
        .collect();
    w.sort_by(f64::total_cmp);
    w
}

/// λ² = ω a² √(ρh/D).
fn parameter(omega: f64, a: f64, h: f64) -> f64 {
    let d = E * h.powi(3) / (12.0 * (1.0 - NU * NU));
    omega * a * a * (RHO * h / d).sqrt()
}

#[test]
fn bessel_functions_match_tabulated_values_and_wronskians() {
    // Abramowitz & Stegun Tables 9.1 and 9.8 at x = 1 (10 digits): the series are checked
    // to 1e-9, the table's last digit.
    let cases = [
        (bessel::j(0, 1.0), 0.765_197_686_6),
        (bessel::j(1, 1.0), 0.440_050_585_7),
        (bessel::y(0, 1.0), 0.088_256_964_2),
        (bessel::y(1, 1.0), -0.781_212_821_3),
        (bessel::i(0, 1.0), 1.266_065_877_8),
        (bessel::i(1, 1.0), 0.565_159_103_9),
        (bessel::k(0, 1.0), 0.421_024_438_2),
        (bessel::k(1, 1.0), 0.601_907_230_2),
    ];
    for (i, (got, want)) in cases.iter().enumerate() {
        assert!((got - want).abs() < 1e-9, "case {i}: {got} vs {want}");
    }
    // Wronskians (A&S 9.1.16, 9.6.15) over the range the plate solution uses: exact
    // identities, so only rounding of the series (~1e-10 relative at x = 12) is left.
    for n in 0..5 {
        for &x in &[0.7, 2.3, 5.1, 9.4, 12.0] {
            let w = bessel::j(n + 1, x) * bessel::y(n, x) - bessel::j(n, x) * bessel::y(n + 1, x);
            assert!(
                (w - 2.0 / (std::f64::consts::PI * x)).abs() < 1e-9,
                "J/Y n={n} x={x}"
            );
            let w = bessel::i(n, x) * bessel::k(n + 1, x) + bessel::i(n + 1, x) * bessel::k(n, x);
            // K's series cancels I·ln against terms of size e^x to leave e^−x: relative error
            // ~ eps·e^{2x} (~6e-6 at x = 12, ~1e-9 at the plate's arguments ≤ 7).
            let tol = if x > 10.0 { 1e-5 } else { 1e-8 };
            assert!((w * x - 1.0).abs() < tol, "I/K n={n} x={x}: {w}");
        }
    }
}

#[test]
fn clamped_free_annular_plate_matches_leissa_and_bessel_solution() {
    // Leissa, Vibration of Plates, NASA SP-160 (1969), §2.2 annular plates, clamped at the
    // inner edge and free at the outer (values from Vogel & Skinner 1965, ν = 0.3), b/a = 0.5:
    // λ² = ωa²√(ρh/D) = 13.0, 13.3, 14.7, 18.5 for n = 0, 1, 2, 3 nodal diameters and no
    // nodal circle (as also reproduced in Blevins, Formulas for Natural Frequency and Mode
    // Shape, 1979, annular plates). The table has three digits and truncates (the Bessel
    // root for n = 3 is 18.56): tolerance 0.4 % relative.
    let leissa = [13.0, 13.3, 14.7, 18.5];
    let (b, a, h) = (0.1, 0.2, 0.2e-3);
    let geo = uniform(b, a, h, 24);
    for (n, &want) in leissa.iter().enumerate() {
        let bessel = kirchhoff::frequency_parameters(n, b / a, NU, 2);
        assert!(
            (bessel[0] - want).abs() < 4e-3 * want,
            "Bessel n={n}: {} vs {want}",
            bessel[0]
        );
        let fe = clamped_frequencies(&geo, n, false);
        // The out-of-plane block for n = 0 also holds the fibre twist T (very high
        // frequencies); the lowest modes are the bending ones.
        for s in 0..2 {
            let got = parameter(fe[s], a, h);
            // h/a = 1e-3: Mindlin shear and rotary inertia shift λ² by ~(h/a)² for n = 0 and,
            // through the free-edge boundary layer of the twisting moment, by O(h/a) ~ 1e-4
            // for n ≥ 1; 24 quadratic elements converge to ~1e-6: 3e-4 relative.
            let rel = (got - bessel[s]).abs() / bessel[s];
            assert!(rel < 3e-4, "n={n} s={s}: FE {got} vs Bessel {}", bessel[s]);
        }
    }
}

#[test]
fn mindlin_approaches_kirchhoff_in_the_thin_limit() {
    // Shear deformation and rotary inertia lower λ² below the Kirchhoff root. Axisymmetric
    // modes (n = 0) have no twisting moment at the free rim: the gap is O((h/a)²) (Mindlin
    // 1951), a log-slope of 2 within 0.1, and Richardson to h → 0 leaves < 2e-6. For n ≥ 1
    // the free edge carries the Reissner–Mindlin boundary layer of width ~h, whose energy is
    // O(h/a): the gap must still fall monotonically, with a log-slope of at least 1.
    let (b, a) = (0.1, 0.2);
    for n in [0usize, 2] {
        let kirch = kirchhoff::frequency_parameters(n, b / a, NU, 1)[0];
        let hs = [0.02 * a, 0.01 * a, 0.005 * a];
        let gaps: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let w = clamped_frequencies(&uniform(b, a, h, 48), n, false)[0];
                (kirch - parameter(w, a, h)) / kirch
            })
            .collect();
        println!("n={n}: Mindlin − Kirchhoff relative gaps {gaps:?}");
        for k in 0..2 {
            assert!(
                gaps[k] > gaps[k + 1] && gaps[k + 1] > 0.0,
                "n={n}: {gaps:?}"
            );
            let slope = (gaps[k] / gaps[k + 1]).ln() / 2f64.ln();
            if n == 0 {
                assert!(
                    (slope - 2.0).abs() < 0.1,
                    "n={n}: slope {slope}, gaps {gaps:?}"
                );
            } else {
                assert!(slope > 1.0, "n={n}: slope {slope}, gaps {gaps:?}");
            }
        }
        if n == 0 {
            let lim = (4.0 * gaps[2] - gaps[1]) / 3.0;
            assert!(lim.abs() < 2e-6, "n={n}: extrapolated gap {lim}");
        }
    }
}

#[test]
fn frequencies_converge_at_fourth_order_in_radial_elements() {
    // Quadratic elements: eigenvalue error O(L⁴) (Strang & Fix, 2p = 4). n = 0 on a thin
    // plate against the Bessel root (the Mindlin gap there is ~4e-7); n = 1, 3 on a thick
    // disk (h/a = 0.05, no Kirchhoff reference) against the same element with 128 elements,
    // on 4, 8, 16 elements (the rim's boundary layer, width ~h, needs L < 2h to be in the
    // asymptotic range). Measured: 4.5 (n = 0), 4.1 (n = 1), 3.3 (n = 3, still approaching
    // 4 at 16 elements). The order between the two finest must exceed 3, errors must fall.
    let (b, a) = (0.1, 0.2);
    for (n, h) in [(0usize, 0.2e-3), (1, 0.01), (3, 0.01)] {
        let exact = if n == 0 {
            kirchhoff::frequency_parameters(n, b / a, NU, 1)[0]
        } else {
            parameter(
                clamped_frequencies(&uniform(b, a, h, 128), n, false)[0],
                a,
                h,
            )
        };
        let meshes = if n == 0 { [2usize, 4, 8] } else { [4, 8, 16] };
        let err: Vec<f64> = meshes
            .iter()
            .map(|&ne| {
                let w = clamped_frequencies(&uniform(b, a, h, ne), n, false)[0];
                (parameter(w, a, h) - exact).abs() / exact
            })
            .collect();
        let order = (err[1] / err[2]).log2();
        println!("n={n}: relative errors at {meshes:?} elements {err:?}, order {order:.2}");
        assert!(err[0] > err[1] && err[1] > err[2], "{err:?}");
        assert!(order > 3.0, "n={n}: order {order}");
    }
}

/// Exact plane-stress prestress of a uniform annular disk with free bore (b) and rim (a),
/// per Ω² (Timoshenko & Goodier, rotating disks): σ_r, σ_θ in Pa·s².
fn exact_stress(b: f64, a: f64) -> impl Fn(f64) -> (f64, f64) {
    move |r: f64| {
        let c = (3.0 + NU) / 8.0 * RHO;
        let (b2, a2, r2) = (b * b, a * a, r * r);
        (
            c * (b2 + a2 - b2 * a2 / r2 - r2),
            c * (b2 + a2 + b2 * a2 / r2 - (1.0 + 3.0 * NU) / (3.0 + NU) * r2),
        )
    }
}

#[test]
fn centrifugal_prestress_matches_closed_form() {
    // Stresses recovered from the derivative of quadratic displacements converge as O(L²)
    // (L/(a − b) = 1/24: ~2e-4 of the peak at the bore's Gauss points): checked to 1e-3.
    let (b, a, h) = (0.1, 0.2, 2e-3);
    let geo = uniform(b, a, h, 24);
    let fe = Prestress::centrifugal(&geo);
    let ex = Prestress::from_stress(&geo, exact_stress(b, a));
    let peak = ex.at(0, 0).1.abs();
    for e in 0..24 {
        for gp in 0..6 {
            let (f, x) = (fe.at(e, gp), ex.at(e, gp));
            assert!(
                (f.0 - x.0).abs() < 1e-3 * peak,
                "N_r e={e} gp={gp}: {f:?} vs {x:?}"
            );
            assert!(
                (f.1 - x.1).abs() < 1e-3 * peak,
                "N_θ e={e} gp={gp}: {f:?} vs {x:?}"
            );
        }
    }
}

/// Rotating-frame ω² of the lowest mode pair at speed Ω (mean over the pair for n ≥ 1,
/// which cancels the first-order Coriolis split).
fn rotating_omega2(blk: &BlockMatrices, speed: f64) -> f64 {
    let f = rotating_frame(blk);
    let per = blk.fields.per_node();
    let idx: Vec<usize> = (0..f.len()).filter(|i| i % f.block_len >= per).collect();
    let k = sub(&f.k_at(speed), &idx);
    let d = Mat::from_fn(idx.len(), idx.len(), |i, j| speed * f.g[(idx[i], idx[j])]);
    let e = dense_quadratic_eigen(&sub(&f.m, &idx), &d, &k).unwrap();
    let mut w: Vec<f64> = e
        .values
        .iter()
        .filter(|v| v.im > 0.0)
        .map(|v| v.im)
        .collect();
    w.sort_by(f64::total_cmp);
    if blk.fields.n == 0 {
        w[0] * w[0]
    } else {
        0.5 * (w[0] * w[0] + w[1] * w[1])
    }
}

#[test]
fn spinning_disk_follows_southwell_with_exact_prestress() {
    // Southwell: ω² = ω₀² + λΩ², λ = φ₀ᵀ(K_σ + K_soft)φ₀ / φ₀ᵀMφ₀ from the mode at rest and
    // the exact (closed-form) prestress. The FE rotating-frame solution gives
    // f(Ω) = (ω² − ω₀²)/Ω² = λ + cΩ² + …; Richardson from Ω = 0.1 ω₀ and 0.2 ω₀ removes the
    // O(Ω²) term, leaving the FE prestress error and O(Ω⁴): within 2e-4 of λ.
    let (b, a, h) = (0.1, 0.2, 4e-3);
    let geo = uniform(b, a, h, 16);
    for n in 0..4usize {
        let fields = Fields { n, inplane: n <= 1 };
        let exact = block_matrices(
            &geo,
            fields,
            &Prestress::from_stress(&geo, exact_stress(b, a)),
        );
        let per = fields.per_node();
        let idx: Vec<usize> = (per..exact.len()).collect();
        let (m, ke) = (sub(&exact.m, &idx), sub(&exact.ke, &idx));
        // Inverse form (see `clamped_frequencies`): the lowest bending mode at rest is the
        // largest 1/ω².
        let e = undamped_symmetric_eigen(&ke, &m).unwrap();
        let j = (0..e.values.len())
            .filter(|&j| e.values[j].im > 0.0)
            .max_by(|&p, &q| e.values[p].im.total_cmp(&e.values[q].im))
            .unwrap();
        let w0 = 1.0 / e.values[j].im;
        let phi: Vec<f64> = (0..idx.len()).map(|i| e.vectors[(i, j)].re).collect();
        let quad = |a: &Mat<f64>| -> f64 {
            let a = sub(a, &idx);
            (0..phi.len())
                .map(|i| {
                    (0..phi.len())
                        .map(|k| phi[i] * a[(i, k)] * phi[k])
                        .sum::<f64>()
                })
                .sum()
        };
        let lambda = (quad(&exact.ksigma) + quad(&exact.ksoft)) / quad(&exact.m);
        let fe = block_matrices(&geo, fields, &Prestress::centrifugal(&geo));
        let f = |s: f64| (rotating_omega2(&fe, s) - w0 * w0) / (s * s);
        let fitted = (4.0 * f(0.1 * w0) - f(0.2 * w0)) / 3.0;
        println!("n={n}: ω0 = {w0:.2} rad/s, Southwell λ exact {lambda:.5}, FE {fitted:.5}");
        assert!(lambda > 0.0);
        assert!(
            (fitted - lambda).abs() < 2e-4 * lambda,
            "n={n}: {fitted} vs {lambda}"
        );
    }
}

#[test]
fn fixed_frame_waves_are_rotating_frequencies_shifted_by_n_omega() {
    // A rotating-frame mode e^{iωt} of harmonic n seen from the fixed frame is a wave at
    // ω ± nΩ (the amplitudes turn by nΩt): every fixed-frame frequency must be a rotating
    // one shifted by exactly nΩ (to eigensolver accuracy, 1e-8 of ω).
    use rotordyn::elements::flexible_disk::fixed_frame;
    let (b, a, h) = (0.1, 0.2, 4e-3);
    let geo = uniform(b, a, h, 8);
    for n in [2usize, 3] {
        let blk = block_matrices(
            &geo,
            Fields { n, inplane: false },
            &Prestress::centrifugal(&geo),
        );
        let speed = 300.0;
        let eig = |f: &rotordyn::elements::flexible_disk::FrameMatrices| {
            let idx: Vec<usize> = (0..f.len()).filter(|i| i % f.block_len >= 3).collect();
            let d = Mat::from_fn(idx.len(), idx.len(), |i, j| speed * f.g[(idx[i], idx[j])]);
            dense_quadratic_eigen(&sub(&f.m, &idx), &d, &sub(&f.k_at(speed), &idx)).unwrap()
        };
        let rot = eig(&rotating_frame(&blk));
        let fix = eig(&fixed_frame(&blk));
        let rot_w: Vec<f64> = rot.values.iter().map(|v| v.im).collect();
        let shift = n as f64 * speed;
        let lowest: Vec<f64> = {
            let mut w: Vec<f64> = fix
                .values
                .iter()
                .map(|v| v.im)
                .filter(|w| *w > 0.0)
                .collect();
            w.sort_by(f64::total_cmp);
            w.truncate(6);
            w
        };
        println!("n={n}: fixed-frame frequencies {lowest:?}");
        for &wf in &lowest {
            let best = rot_w
                .iter()
                .map(|&wr| ((wf - wr).abs() - shift).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                best < 1e-8 * wf.max(1.0),
                "n={n}: {wf} has no rotating partner at ±{shift}"
            );
        }
    }
}

#[test]
fn rigid_motion_of_the_disk_is_the_rigid_disk() {
    // Projecting the fixed-frame harmonic matrices on the rigid motions of the bore gives the
    // rigid-disk model: mass m, diametral Id and polar Ip inertia (closed-form integrals of
    // the profile), the gyroscopic couple Ip at (rx, ry), and no stiffness at any speed.
    // Quadrature is exact for these polynomials: 1e-10 relative.
    use rotordyn::elements::flexible_disk::{fixed_frame, rigid_field};
    let geo = DiskGeometry {
        profile: vec![(0.05, 0.04), (0.08, 0.01), (0.2, 0.006), (0.22, 0.02)],
        ..uniform(0.05, 0.22, 0.01, 10)
    };
    let (m, id, ip) = (geo.mass(), geo.diametral_inertia(), geo.polar_inertia());
    for (n, dofs) in [(0usize, vec![2usize, 5]), (1, vec![0, 1, 3, 4])] {
        let blk = block_matrices(
            &geo,
            Fields { n, inplane: true },
            &Prestress::centrifugal(&geo),
        );
        let f = fixed_frame(&blk);
        let per = 5;
        let phi = Mat::from_fn(f.len(), dofs.len(), |i, c| {
            let (block, local) = (i / f.block_len, i % f.block_len);
            let (node, field) = (local / per, local % per);
            rigid_field(n, block, field, blk.nodes[node])[dofs[c]]
        });
        let proj = |a: &Mat<f64>| phi.transpose() * a * &phi;
        let (pm, pg, pk0, pk2) = (proj(&f.m), proj(&f.g), proj(&f.k0), proj(&f.k2));
        let want = |d: usize| match d {
            0..=2 => m,
            3 | 4 => id,
            _ => ip,
        };
        for (a, &da) in dofs.iter().enumerate() {
            for (c, &dc) in dofs.iter().enumerate() {
                let wm = if a == c { want(da) } else { 0.0 };
                assert!(
                    (pm[(a, c)] - wm).abs() < 1e-10 * want(da),
                    "n={n} M[{da},{dc}] = {} vs {wm}",
                    pm[(a, c)]
                );
                let wg = match (da, dc) {
                    (3, 4) => ip,
                    (4, 3) => -ip,
                    _ => 0.0,
                };
                assert!(
                    (pg[(a, c)] - wg).abs() < 1e-10 * ip,
                    "n={n} G[{da},{dc}] = {} vs {wg}",
                    pg[(a, c)]
                );
                // Elastic entries reach E h ~ 1e9: rigid motion leaves rounding only.
                let kscale = (0..f.len()).map(|i| f.k0[(i, i)]).fold(0.0, f64::max);
                assert!(
                    pk0[(a, c)].abs() < 1e-12 * kscale,
                    "n={n} K0[{da},{dc}] = {}",
                    pk0[(a, c)]
                );
                // K₂ entries are of order Ip (kg·m²); exact cancellation leaves rounding.
                assert!(
                    pk2[(a, c)].abs() < 1e-10 * ip.max(m),
                    "n={n} K2[{da},{dc}] = {}",
                    pk2[(a, c)]
                );
            }
        }
    }
}

#[test]
fn disk_critical_speed_is_where_the_backward_wave_stands_still() {
    // At the disk critical speed Ω_c the backward wave ω_r − nΩ is zero: some rotating-frame
    // frequency must equal nΩ_c (a separate solve, the quadratic eigenproblem with Coriolis
    // terms in the rotating frame, to 1e-6). Southwell's first-order estimate
    // Ω_c ≈ ω₀/√(n² − λ) (λ from the exact prestress, no Coriolis) must agree to 2 %: the
    // neglected O(Ω⁴) and Coriolis terms are of order (λΩ²/ω₀²)² ~ 1e-2 there.
    use rotordyn::analysis::disk_modal::{critical_speed, rotating_frequencies, travelling_waves};
    let (b, a, h) = (0.1, 0.2, 4e-3);
    let geo = uniform(b, a, h, 12);
    assert_eq!(critical_speed(&geo, 1).unwrap(), None);
    for n in [2usize, 3, 4] {
        let wc = critical_speed(&geo, n)
            .unwrap()
            .expect("thin disks have one");
        let wr = rotating_frequencies(&geo, n, wc, 6).unwrap();
        let nearest = wr
            .iter()
            .map(|w| (w - n as f64 * wc).abs())
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-6 * wc, "n={n}: Ω_c = {wc}, rotating {wr:?}");
        // Southwell estimate from the at-rest mode and the exact prestress.
        let fields = Fields { n, inplane: false };
        let ex = block_matrices(
            &geo,
            fields,
            &Prestress::from_stress(&geo, exact_stress(b, a)),
        );
        let idx: Vec<usize> = (3..ex.len()).collect();
        let e = undamped_symmetric_eigen(&sub(&ex.ke, &idx), &sub(&ex.m, &idx)).unwrap();
        let j = (0..e.values.len())
            .filter(|&j| e.values[j].im > 0.0)
            .max_by(|&p, &q| e.values[p].im.total_cmp(&e.values[q].im))
            .unwrap();
        let w0 = 1.0 / e.values[j].im;
        let phi: Vec<f64> = (0..idx.len()).map(|i| e.vectors[(i, j)].re).collect();
        let quad = |m: &Mat<f64>| -> f64 {
            let m = sub(m, &idx);
            (0..phi.len())
                .map(|i| {
                    (0..phi.len())
                        .map(|k| phi[i] * m[(i, k)] * phi[k])
                        .sum::<f64>()
                })
                .sum()
        };
        let lambda = (quad(&ex.ksigma) + quad(&ex.ksoft)) / quad(&ex.m);
        let southwell = w0 / ((n * n) as f64 - lambda).sqrt();
        let waves = travelling_waves(&geo, n, 0.5 * wc, 1).unwrap();
        println!(
            "n={n}: Ω_c = {wc:.1} rad/s, Southwell {southwell:.1}; at Ω_c/2: {:?}",
            waves[0]
        );
        assert!(
            (wc - southwell).abs() < 0.02 * southwell,
            "n={n}: {wc} vs {southwell}"
        );
        // Below Ω_c the backward wave still runs backward (positive frequency).
        assert!(waves[0].backward_rad_s > 0.0);
    }
}
