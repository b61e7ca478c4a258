use super::*;
use crate::elements::nonlinear::{evaluate_owned, jacobian_error};

fn damper(film: Film) -> SfdParams {
    let mut p = SfdParams::new(0.05, 0.02, 2e-4, 0.01, 1e9);
    p.film = film;
    p
}

/// Forces of a centred circular orbit at ε, whirl ω, at whirl angle ψ: (F_r, F_t).
fn circular(p: &SfdParams, eps: f64, omega: f64, psi: f64) -> (f64, f64) {
    let e = eps * p.clearance;
    let (s, c) = psi.sin_cos();
    let (f, _, _) = film_force(p, [e * c, e * s], [-e * omega * s, e * omega * c]);
    (f[0] * c + f[1] * s, -f[0] * s + f[1] * c)
}

#[test]
fn circular_orbit_matches_references_table() {
    // REFERENCES §4 table, printed to 6 decimals: tolerance is half a unit of the last digit.
    let table = [
        (0.1, -0.020406, -0.159466),
        (0.3, -0.217365, -0.542849),
        (0.5, -0.888889, -1.209200),
        (0.7, -3.767782, -3.018997),
        (0.9, -44.875346, -17.069940),
    ];
    let p = damper(Film::Pi);
    let omega = 300.0;
    let scale = p.force_scale() * omega;
    for (eps, fr, ft) in table {
        for psi in [0.0, 1.3, -2.9] {
            let (r, t) = circular(&p, eps, omega, psi);
            assert!(
                (r / scale - fr).abs() <= 5e-7,
                "eps {eps}: f_r {}",
                r / scale
            );
            assert!(
                (t / scale - ft).abs() <= 5e-7,
                "eps {eps}: f_t {}",
                t / scale
            );
            // Closed forms; 1e-12 relative is rounding.
            let b2: f64 = 1.0 - eps * eps;
            let r_cf = -2.0 * eps * eps / (b2 * b2);
            let t_cf = -PI * eps / (2.0 * b2.powf(1.5));
            assert!((r / scale - r_cf).abs() < 1e-12 * r_cf.abs());
            assert!((t / scale - t_cf).abs() < 1e-12 * t_cf.abs());
        }
    }
}

#[test]
fn full_film_has_no_radial_force_and_twice_the_tangential() {
    let (pi, full) = (damper(Film::Pi), damper(Film::TwoPi));
    for eps in [0.05, 0.4, 0.85] {
        let (_, t1) = circular(&pi, eps, 200.0, 0.4);
        let (r2, t2) = circular(&full, eps, 200.0, 0.4);
        let s = pi.force_scale() * 200.0;
        assert!(r2.abs() < 1e-12 * s, "2π-film radial force {r2}");
        assert!((t2 - 2.0 * t1).abs() < 1e-12 * t2.abs());
    }
}

/// Deterministic pseudo-random numbers in (−1, 1).
pub(crate) fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn jacobians_match_finite_differences() {
    let mut st = 7u64;
    for film in [Film::Pi, Film::TwoPi] {
        let mut p = damper(film);
        p.spring_stiffness = 2e5;
        p.spring_damping = 30.0;
        p.x0 = 2e-5;
        p.y0 = -3e-5;
        p.l1 = 0.03;
        p.contact.damping = 500.0;
        let el = Sfd::new("sfd", [0, 1], Some([2, 3]), p.clone());
        let c = p.clearance;
        let mut worst = (0.0f64, 0.0f64);
        for i in 0..400 {
            // Eccentricity ratios 0.02 … 0.97 and 1.002 … 1.3 (contact), random directions.
            let eps = if i % 5 == 4 {
                1.002 + 0.3 * lcg(&mut st).abs()
            } else {
                0.02 + 0.95 * lcg(&mut st).abs()
            };
            let psi = PI * lcg(&mut st);
            let tilt = [1e-3 * lcg(&mut st), 1e-3 * lcg(&mut st)];
            // Journal at (eps, psi): undo offsets and tilt.
            let px = eps * c * psi.cos() - p.x0 - p.l1 * tilt[1];
            let py = eps * c * psi.sin() - p.y0 + p.l1 * tilt[0];
            let q = [px, py, tilt[0], tilt[1]];
            let vs = c * 300.0;
            let mut v = [
                vs * lcg(&mut st),
                vs * lcg(&mut st),
                0.1 * lcg(&mut st),
                0.1 * lcg(&mut st),
            ];
            if i % 7 == 0 {
                // Near the atan2 branch of θ0 (ε̇ ≈ 0, ψ̇ < 0) and the sign change of ε̇.
                let (s, co) = psi.sin_cos();
                let (ur, ut) = (1e-6 * vs * lcg(&mut st), -vs);
                v = [ur * co - ut * s, ur * s + ut * co, 0.0, 0.0];
            }
            let inp = NlInput {
                t: 0.0,
                angle: 0.0,
                speed: 300.0,
                q: &q,
                v: &v,
            };
            let (f, _, _) = evaluate_owned(&el, &inp);
            assert!(f.iter().all(|x| x.is_finite()));
            // Steps: 1e-6 of the clearance, 1e-5 of the journal speed (the film force is
            // homogeneous of degree 1 in V, curving on the scale |V|); the Jacobian jumps only
            // at ε = ε_max, ε = 1 and V = 0 (docs), which the states avoid by > 2e-3.
            let speed = (v[0] + p.l1 * v[3]).hypot(v[1] - p.l1 * v[2]);
            let (eq, ev) = jacobian_error(&el, &inp, 1e-6 * c, 1e-5 * speed, 0.0);
            worst = (worst.0.max(eq), worst.1.max(ev));
        }
        // Central differences: truncation ~(h/scale)² ≈ 1e-10 … 1e-8 near ε_max; rounding of
        // the force (~1e-14 of |f|, large in contact) over the step gives up to ~2e-7 where
        // ∂f/∂q̇ is small beside a stiff contact force (measured: it grows as 1/h there).
        assert!(
            worst.0 < 1e-6 && worst.1 < 1e-6,
            "{film:?}: worst {worst:?}"
        );
        eprintln!(
            "SFD {film:?} Jacobian errors: {:.1e} (q), {:.1e} (v)",
            worst.0, worst.1
        );
    }
}

#[test]
fn finite_everywhere_including_centre_wall_and_rest() {
    let mut st = 3u64;
    for film in [Film::Pi, Film::TwoPi] {
        let el = Sfd::new("sfd", [0, 1], None, damper(film));
        let c = el.params.clearance;
        for eps in [
            0.0,
            1e-12,
            0.5,
            0.98,
            0.98 + 1e-12,
            1.0,
            1.0 + 1e-13,
            1.5,
            10.0,
        ] {
            for vel in [
                [0.0, 0.0],
                [1e-3, 0.0],
                [0.0, -0.05],
                [lcg(&mut st), lcg(&mut st)],
            ] {
                let q = [eps * c * 0.6, -eps * c * 0.8];
                let inp = NlInput {
                    t: 0.0,
                    angle: 0.0,
                    speed: 0.0,
                    q: &q,
                    v: &vel,
                };
                let (f, dq, dv) = evaluate_owned(&el, &inp);
                assert!(
                    f.iter().chain(&dq).chain(&dv).all(|x| x.is_finite()),
                    "eps {eps} v {vel:?}: {f:?} {dq:?} {dv:?}"
                );
            }
        }
    }
}

#[test]
fn centred_limit_is_linear_damping_and_force_is_continuous_at_the_cap() {
    for film in [Film::Pi, Film::TwoPi] {
        let p = damper(film);
        let d = p.centred_damping();
        let v = [0.01, -0.02];
        let (f0, _, _) = film_force(&p, [0.0, 0.0], v);
        let (f1, _, _) = film_force(&p, [1e-7 * p.clearance, 0.0], v);
        for k in 0..2 {
            assert!((f0[k] + d * v[k]).abs() < 1e-12 * d);
            // O(ε) = 1e-7 departure from the centred limit.
            assert!((f1[k] - f0[k]).abs() < 1e-6 * d * 0.03);
        }
        let c = p.clearance;
        let (a, _, _) = film_force(&p, [(p.eps_max - 1e-12) * c, 0.0], v);
        let (b, _, _) = film_force(&p, [(p.eps_max + 1e-12) * c, 0.0], v);
        assert!((a[0] - b[0]).abs() < 1e-8 * a[0].abs() && (a[1] - b[1]).abs() < 1e-8 * a[1].abs());
    }
}

#[test]
fn tilt_maps_the_journal_force_to_moments() {
    let mut p = damper(Film::Pi);
    p.l1 = 0.04;
    let tilted = Sfd::new("t", [0, 1], Some([2, 3]), p.clone());
    let plain = Sfd::new("p", [0, 1], None, p.clone());
    let (q, v) = ([2e-5, -1e-5, 1e-3, -2e-3], [0.01, 0.02, 0.1, -0.3]);
    let (ft, _, _) = evaluate_owned(
        &tilted,
        &NlInput {
            t: 0.0,
            angle: 0.0,
            speed: 0.0,
            q: &q,
            v: &v,
        },
    );
    // The same journal state without tilt DOFs: X = x + l1 ry, Y = y − l1 rx.
    let qj = [q[0] + p.l1 * q[3], q[1] - p.l1 * q[2]];
    let vj = [v[0] + p.l1 * v[3], v[1] - p.l1 * v[2]];
    let (fp, _, _) = evaluate_owned(
        &plain,
        &NlInput {
            t: 0.0,
            angle: 0.0,
            speed: 0.0,
            q: &qj,
            v: &vj,
        },
    );
    assert!(
        (ft[0] - fp[0]).abs() < 1e-12 * fp[0].abs() && (ft[1] - fp[1]).abs() < 1e-12 * fp[1].abs()
    );
    assert!((ft[2] + p.l1 * fp[1]).abs() < 1e-12 * fp[1].abs());
    assert!((ft[3] - p.l1 * fp[0]).abs() < 1e-12 * fp[0].abs());
}

#[test]
fn film_only_dissipates() {
    // Power of the film force F·V = −∫ p ∂h/∂t dA ≤ 0 (p ≥ 0 in the π-film; the 2π-film
    // matrix A is positive definite).
    let mut st = 17u64;
    for film in [Film::Pi, Film::TwoPi] {
        let p = damper(film);
        for _ in 0..500 {
            let e = 0.99 * p.clearance * lcg(&mut st).abs();
            let a = PI * lcg(&mut st);
            let v = [lcg(&mut st), lcg(&mut st)];
            let (f, _, _) = film_force(&p, [e * a.cos(), e * a.sin()], v);
            assert!(f[0] * v[0] + f[1] * v[1] <= 0.0);
        }
    }
}

#[test]
fn evaluation_cost() {
    let el = Sfd::new("sfd", [0, 1], Some([2, 3]), damper(Film::Pi));
    let (mut f, mut dq, mut dv) = ([0.0; 4], [0.0; 16], [0.0; 16]);
    let n = 200_000;
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for k in 0..n {
        let a = k as f64 * 1e-3;
        let q = [1e-4 * a.cos(), 1e-4 * a.sin(), 0.0, 0.0];
        let v = [-0.03 * a.sin(), 0.03 * a.cos(), 0.0, 0.0];
        let inp = NlInput {
            t: 0.0,
            angle: 0.0,
            speed: 0.0,
            q: &q,
            v: &v,
        };
        el.evaluate(
            &inp,
            &mut NlOutput {
                f: &mut f,
                dfdq: &mut dq,
                dfdv: &mut dv,
            },
        );
        acc += f[0];
    }
    let ns = t0.elapsed().as_secs_f64() * 1e9 / n as f64;
    assert!(acc.is_finite());
    eprintln!("SFD (π-film, 4 DOFs) force + Jacobians: {ns:.0} ns per evaluation");
}
