//! Modes by Floquet theory: the monodromy's eigenvectors lifted to harmonic components
//! (an FFT of the periodic part over the revolution) and classified.

use faer::{c64, Mat};
use rustfft::num_complex::Complex;

use super::{eigen_balanced, log_c, monodromy_for, FloquetOptions};
use crate::analysis::bladed_modal::classify::{classify, finish, Weights};
use crate::analysis::modal::blades::{BladedMethod, BladedSolution};
use crate::analysis::modal::fe::diagonal_frequency_scale;
use crate::analysis::modal::types::ModalResult;
use crate::assembly::bladed::BladedSystem;
use crate::error::Result;
use crate::linalg::eig::block_quadratic_eigen;

/// Modes by Floquet theory (at zero speed: the plain eigenproblem).
pub(crate) fn floquet_modal(
    sys: &BladedSystem,
    speed: f64,
    n_modes: Option<usize>,
    opts: &FloquetOptions,
) -> Result<ModalResult> {
    let n = sys.n();
    let w = Weights::new(sys, speed);
    let pm0 = sys.periodic_matrices(0.0, speed, 0.0);
    let md: Vec<f64> = (0..n).map(|i| pm0.m[(i, i)]).collect();
    let kd: Vec<f64> = (0..n).map(|i| pm0.k[(i, i)]).collect();
    let rigid_tol = 1e-6 * diagonal_frequency_scale(&md, &kd);
    if speed == 0.0 {
        let eig = block_quadratic_eigen(&pm0.m, &pm0.c, &pm0.k)?;
        let mut modes = Vec::new();
        for (j, &lam) in eig.values.iter().enumerate() {
            let v: Vec<c64> = (0..n).map(|i| eig.vectors[(i, j)]).collect();
            let real = lam.norm() < rigid_tol || lam.im.abs() <= 1e-12 * lam.norm();
            if let Some((mode, _)) = classify(sys, &w, lam, 0.0, &[(0, v)], real) {
                modes.push(mode);
            }
        }
        return Ok(ModalResult {
            speed_rad_s: speed,
            bladed: Some(BladedSolution {
                method: BladedMethod::Eigen,
                notes: vec![],
            }),
            modes: finish(modes, rigid_tol, n_modes),
        });
    }
    let mono = monodromy_for(sys, speed, opts, n_modes)?;
    let (mu, vecs) = eigen_balanced(&mono.phi)?;
    let m = mono.basis.ncols();
    let q = &mono.basis;
    let ns = mono.samples.len();
    let dt = mono.period / ns as f64;
    let wabs = speed.abs();
    // Energy weights in the reduced coordinates: W = Qᵀ M_blockdiag Q.
    let mut mb = Mat::<f64>::zeros(n, n);
    for i in 0..sys.n_rotor() {
        mb[(i, i)] = w.rotor_diag[i];
    }
    for (si, st) in sys.stages.iter().enumerate() {
        for (bi, bl) in st.blades.iter().enumerate() {
            let off = sys.blade_offset(si, bi);
            mb.as_mut()
                .submatrix_mut(off, off, bl.n(), bl.n())
                .copy_from(&bl.m);
        }
    }
    let wr = q.transpose() * &mb * q;
    let mut fft_planner = rustfft::FftPlanner::<f64>::new();
    let fft = fft_planner.plan_fft_forward(ns);
    let mut buf = vec![Complex::new(0.0, 0.0); ns];
    let mut modes = Vec::new();
    let mut unresolved = 0usize;
    let mut decayed = 0usize;
    // A multiplier this far below the monodromy's scale is round-off: its mode decays by more
    // than 1e-11 per revolution, and ln μ carries no information (e.g. |μ| ≈ 4e-17 gave a
    // spurious mode at Im λ = Ω/2 with harmonic purity 0.05 on the brsb example).
    let mu_floor = 1e-11 * mono.phi.norm_max();
    let mut p_hat = vec![vec![c64::new(0.0, 0.0); m]; ns];
    for (j, &u) in mu.iter().enumerate() {
        if u.norm() < mu_floor {
            decayed += 1;
            continue;
        }
        let lam = log_c(u) / mono.period;
        let v: Vec<c64> = (0..2 * m).map(|i| vecs[(i, j)]).collect();
        // Periodic part p(t_s) = Φ_d(t_s) v e^{−λ t_s}, transformed over s per coordinate.
        for (s, smp) in mono.samples.iter().enumerate() {
            let e = (-lam * (s as f64 * dt)).exp();
            for r in 0..m {
                let mut acc = c64::new(0.0, 0.0);
                for cc in 0..2 * m {
                    acc += v[cc] * smp[(r, cc)];
                }
                p_hat[s][r] = acc * e;
            }
        }
        for r in 0..m {
            for s in 0..ns {
                buf[s] = Complex::new(p_hat[s][r].re, p_hat[s][r].im);
            }
            fft.process(&mut buf);
            for s in 0..ns {
                p_hat[s][r] = c64::new(buf[s].re, buf[s].im) / ns as f64;
            }
        }
        // Lift the harmonics that carry energy; order m = 0, +1, −1, +2, …
        let energy: Vec<f64> = p_hat
            .iter()
            .map(|p| {
                let mut e = 0.0;
                for jj in 0..m {
                    let mut a = c64::new(0.0, 0.0);
                    for ii in 0..m {
                        a += p[ii] * wr[(ii, jj)];
                    }
                    e += (p[jj].conj() * a).re;
                }
                e
            })
            .collect();
        let emax = energy.iter().cloned().fold(0.0, f64::max);
        let mut idx: Vec<usize> = (0..ns).filter(|&s| energy[s] > 1e-12 * emax).collect();
        let harm = |s: usize| -> i32 {
            if s <= ns / 2 {
                s as i32
            } else {
                s as i32 - ns as i32
            }
        };
        idx.sort_by_key(|&s| (harm(s).abs(), harm(s) < 0));
        let comps: Vec<(i32, Vec<c64>)> = idx
            .iter()
            .map(|&s| {
                let p: Vec<c64> = (0..n)
                    .map(|i| (0..m).map(|r| p_hat[s][r] * q[(i, r)]).sum())
                    .collect();
                (harm(s), p)
            })
            .collect();
        // Frequency of the mode in the basis (energy-weighted ω² of the basis modes): an
        // under-resolved mode is recognised by it, whatever frequency it appears at.
        let (mut num, mut den) = (0.0, 0.0);
        for p in &p_hat {
            for r in 0..m {
                let e = p[r].norm_sqr();
                num += e * mono.basis_w2[r].abs();
                den += e;
            }
        }
        let wb = if den > 0.0 { (num / den).sqrt() } else { 0.0 };
        if mono.relative_error(wb) > 1e-6 {
            unresolved += 1;
            continue;
        }
        let real = u.im.abs() <= 1e-13 * u.norm();
        if let Some((mut mode, _)) = classify(sys, &w, lam, wabs, &comps, real) {
            let wm = mode.natural_frequency_rad_s.max(wb);
            if let Some(b) = &mut mode.blades {
                b.error_estimate_rad_s = Some(mono.relative_error(wm) * wm);
            }
            modes.push(mode);
        }
    }
    let mut notes = vec![format!(
        "Floquet: {} Gauss–Legendre steps per revolution (ω h ≤ {:.2} on the fastest of {} basis modes)",
        mono.steps, mono.resolution, m
    )];
    if decayed > 0 {
        notes.push(format!(
            "Floquet: {decayed} multipliers below round-off (modes decaying by more than 1e-11 \
             per revolution) dropped"
        ));
    }
    if unresolved > 0 {
        notes.push(format!(
            "Floquet: {unresolved} exponents of modes too fast for the step (relative error \
             above 1e-6) dropped"
        ));
    }
    if m < n {
        notes.push(format!(
            "Floquet: basis of the lowest {m} of {n} modes of the time-averaged system"
        ));
    }
    Ok(ModalResult {
        speed_rad_s: speed,
        bladed: Some(BladedSolution {
            method: BladedMethod::Floquet,
            notes,
        }),
        modes: finish(modes, rigid_tol, n_modes),
    })
}
