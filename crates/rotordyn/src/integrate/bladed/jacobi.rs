//! The Jacobi integral of a bladed system at constant speed and the rotor-fixed equations
//! it comes from (used to check the integration; docs/theory/brsb-lumped-model.md).

use faer::Mat;

use crate::assembly::bladed::BladedSystem;

/// Rotation of the lateral pairs by η: z = T(η) w (inertial from rotor-fixed).
fn rotate(pairs: &[(usize, usize)], eta: f64, w: &mut [f64], inverse: bool) {
    let (s, c) = eta.sin_cos();
    let s = if inverse { -s } else { s };
    for &(i, j) in pairs {
        let (a, b) = (w[i], w[j]);
        w[i] = c * a - s * b;
        w[j] = s * a + c * b;
    }
}

/// The equations at constant speed `speed` in rotor-fixed lateral coordinates w = T(η)ᵀz
/// (each pair in `pairs` rotated back by the rotor angle `angle`): (M_w, C_w, K_w) with
/// M_w = TᵀMT, C_w = Tᵀ(C + 2ΩME)T, K_w = Tᵀ(K + ΩCE − Ω²MP)T (E: +90° rotation of the
/// pairs, P: projector on them). For isotropic supports they do not depend on the angle.
pub fn rotor_fixed_matrices(
    sys: &BladedSystem,
    pairs: &[(usize, usize)],
    speed: f64,
    angle: f64,
) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    let pm = sys.periodic_matrices(angle, speed, 0.0);
    let n = sys.n();
    // A E: column i of A E is A[:, j] (E e_i = e_j), column j is −A[:, i].
    let times_e = |a: &Mat<f64>| {
        let mut out = Mat::<f64>::zeros(n, n);
        for &(i, j) in pairs {
            for r in 0..n {
                out[(r, i)] = a[(r, j)];
                out[(r, j)] = -a[(r, i)];
            }
        }
        out
    };
    let times_p = |a: &Mat<f64>| {
        let mut out = Mat::<f64>::zeros(n, n);
        for &(i, j) in pairs {
            for r in 0..n {
                out[(r, i)] = a[(r, i)];
                out[(r, j)] = a[(r, j)];
            }
        }
        out
    };
    let (me, ce, mp) = (times_e(&pm.m), times_e(&pm.c), times_p(&pm.m));
    let cw = Mat::from_fn(n, n, |r, c| pm.c[(r, c)] + 2.0 * speed * me[(r, c)]);
    let kw = Mat::from_fn(n, n, |r, c| {
        pm.k[(r, c)] + speed * ce[(r, c)] - speed * speed * mp[(r, c)]
    });
    // Tᵀ A T: rotate rows and columns back by the angle.
    let congruence = |a: Mat<f64>| {
        let mut a = a;
        let mut col = vec![0.0; n];
        for c in 0..n {
            for r in 0..n {
                col[r] = a[(r, c)];
            }
            rotate(pairs, angle, &mut col, true);
            for r in 0..n {
                a[(r, c)] = col[r];
            }
        }
        for r in 0..n {
            for c in 0..n {
                col[c] = a[(r, c)];
            }
            rotate(pairs, angle, &mut col, true);
            for c in 0..n {
                a[(r, c)] = col[c];
            }
        }
        a
    };
    (congruence(pm.m), congruence(cw), congruence(kw))
}

/// Jacobi integral J = H − Ω L_z of the linearised system at constant speed `speed` (rad/s)
/// at rotor angle `angle`, state (`q`, `v`) in the bladed coordinates: the energy function of
/// the time-invariant equations in rotor-fixed lateral coordinates,
/// J = ½ uᵀM u + ½ zᵀ(K + ΩCE − Ω²MP) z − fᵀz with u = ż − ΩEz. Conserved without damping,
/// nonlinear forces, gravity and run-up, for isotropic supports (docs/theory/brsb-lumped-model.md).
pub fn jacobi_integral(
    sys: &BladedSystem,
    pairs: &[(usize, usize)],
    speed: f64,
    angle: f64,
    q: &[f64],
    v: &[f64],
) -> f64 {
    let n = sys.n();
    let pm = sys.periodic_matrices(angle, speed, 0.0);
    let f = sys.forcing(angle, speed, 0.0);
    // u = ż − Ω E z and E z.
    let mut ez = vec![0.0; n];
    for &(i, j) in pairs {
        ez[i] = -q[j];
        ez[j] = q[i];
    }
    let u: Vec<f64> = (0..n).map(|i| v[i] - speed * ez[i]).collect();
    let mut jac = 0.0;
    for r in 0..n {
        let (mut mu, mut kz) = (0.0, 0.0);
        for c in 0..n {
            mu += pm.m[(r, c)] * u[c];
            // (K + ΩCE − Ω²MP) z: (CE z)_r = Σ_c C[r, c] (Ez)_c, (MP z)_r = Σ_pairs M[r, ·] z.
            kz += pm.k[(r, c)] * q[c] + speed * pm.c[(r, c)] * ez[c];
        }
        for &(i, j) in pairs {
            kz -= speed * speed * (pm.m[(r, i)] * q[i] + pm.m[(r, j)] * q[j]);
        }
        jac += 0.5 * u[r] * mu + 0.5 * q[r] * kz - f[r] * q[r];
    }
    jac
}
