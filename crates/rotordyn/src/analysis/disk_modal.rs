//! A flexible disk on its own, clamped at the bore: rotating-frame frequencies per harmonic,
//! the fixed-frame travelling waves ω_r ± nΩ, and the disk critical speed where the backward
//! wave's fixed-frame frequency falls to zero (docs/theory/flexible-disk.md).

use faer::Mat;
use serde::Serialize;

use crate::elements::flexible_disk::{
    block_matrices, fixed_frame, rotating_frame, DiskGeometry, FrameMatrices, Prestress,
};
use crate::error::{Error, Result};
use crate::linalg::eig::{dense_quadratic_eigen, undamped_symmetric_eigen};
use crate::model::flexible_disk::FlexibleDisk;
use crate::model::Model;

/// A travelling wave of one disk mode seen from the fixed frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DiskWave {
    /// Nodal diameters.
    pub nodal_diameters: usize,
    /// Rotating-frame frequency ω_r, rad/s.
    pub rotating_rad_s: f64,
    /// Forward wave ω_r + nΩ, rad/s.
    pub forward_rad_s: f64,
    /// Backward wave ω_r − nΩ, rad/s (negative past the disk critical speed: the wave then
    /// travels forward in the fixed frame).
    pub backward_rad_s: f64,
}

/// A disk critical speed: the backward wave of harmonic n stands still in the fixed frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiskCriticalSpeed {
    /// The disk's tag.
    pub disk: String,
    /// Nodal diameters.
    pub nodal_diameters: usize,
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
}

/// The harmonic's frame matrices with the bore node's DOFs removed (clamped).
fn clamped(f: &FrameMatrices, per_node: usize) -> (Vec<usize>, impl Fn(&Mat<f64>) -> Mat<f64>) {
    let idx: Vec<usize> = (0..f.len())
        .filter(|i| i % f.block_len >= per_node)
        .collect();
    let keep = idx.clone();
    (idx, move |a: &Mat<f64>| {
        Mat::from_fn(keep.len(), keep.len(), |i, j| a[(keep[i], keep[j])])
    })
}

/// The lowest `count` rotating-frame frequencies (rad/s, ascending) of harmonic `n` of the
/// bore-clamped disk at speed `speed`, with prestress, spin softening and Coriolis terms.
pub fn rotating_frequencies(
    geo: &DiskGeometry,
    n: usize,
    speed: f64,
    count: usize,
) -> Result<Vec<f64>> {
    let fields = FlexibleDisk::fields(n);
    let blk = block_matrices(geo, fields, &Prestress::centrifugal(geo));
    let f = rotating_frame(&blk);
    let (idx, sub) = clamped(&f, fields.per_node());
    let d = Mat::from_fn(idx.len(), idx.len(), |i, j| speed * f.g[(idx[i], idx[j])]);
    let e = dense_quadratic_eigen(&sub(&f.m), &d, &sub(&f.k_at(speed)))?;
    let mut w: Vec<f64> = e
        .values
        .iter()
        .filter(|v| v.im > 0.0)
        .map(|v| v.im)
        .collect();
    w.sort_by(f64::total_cmp);
    w.truncate(count);
    Ok(w)
}

/// Fixed-frame travelling waves of the lowest `count` rotating-frame modes of harmonic `n`.
pub fn travelling_waves(
    geo: &DiskGeometry,
    n: usize,
    speed: f64,
    count: usize,
) -> Result<Vec<DiskWave>> {
    let shift = n as f64 * speed;
    Ok(rotating_frequencies(geo, n, speed, count)?
        .into_iter()
        .map(|w| DiskWave {
            nodal_diameters: n,
            rotating_rad_s: w,
            forward_rad_s: w + shift,
            backward_rad_s: w - shift,
        })
        .collect())
}

/// The lowest speed (rad/s) at which a fixed-frame wave of harmonic `n` has zero frequency,
/// i.e. the fixed-frame stiffness K_e + Ω²K₂ of the clamped disk turns singular: Ω² = 1/μ_max
/// of K_e⁻¹(−K₂). `None` when no speed does it, and for n < 2 (n = 0 has no wave; for n = 1
/// the bore is not clamped on a shaft, and both would only find the in-plane modes' spin
/// softening far beyond burst speeds).
pub fn critical_speed(geo: &DiskGeometry, n: usize) -> Result<Option<f64>> {
    if n < 2 {
        return Ok(None);
    }
    let fields = FlexibleDisk::fields(n);
    let blk = block_matrices(geo, fields, &Prestress::centrifugal(geo));
    let f = fixed_frame(&blk);
    // One block suffices: the fixed-frame stiffness is I⊗K of the pair.
    let single = FrameMatrices {
        n,
        block_len: f.block_len,
        m: Mat::from_fn(f.block_len, f.block_len, |i, j| f.m[(i, j)]),
        g: Mat::zeros(f.block_len, f.block_len),
        k0: Mat::from_fn(f.block_len, f.block_len, |i, j| f.k0[(i, j)]),
        k2: Mat::from_fn(f.block_len, f.block_len, |i, j| -f.k2[(i, j)]),
    };
    let (_, sub) = clamped(&single, fields.per_node());
    zero_frequency_speed(&sub(&single.k0), &sub(&single.k2))
}

/// The lowest speed Ω where K₀ − Ω² K₂⁻ (K₂⁻ = −K₂ of the fixed-frame block) turns singular:
/// 1/√μ_max of the pencil (K₀, K₂⁻), or None when no speed does.
fn zero_frequency_speed(k0: &Mat<f64>, k2_neg: &Mat<f64>) -> Result<Option<f64>> {
    let e = undamped_symmetric_eigen(k0, k2_neg).ok_or_else(|| {
        Error::Numerical("disk critical speed: elastic stiffness not positive definite".into())
    })?;
    // Values ±i√μ for μ > 0 (a speed exists), real for μ < 0.
    let mu_max = e
        .values
        .iter()
        .filter(|v| v.im > 0.0)
        .map(|v| v.im * v.im)
        .fold(0.0, f64::max);
    Ok((mu_max > 0.0).then(|| 1.0 / mu_max.sqrt()))
}

/// Disk critical speeds of every flexible disk of `model` in its kept harmonics n ≥ 2.
pub fn disk_critical_speeds(model: &Model) -> Result<Vec<DiskCriticalSpeed>> {
    let mut out = Vec::new();
    for d in &model.flexible_disks {
        for &n in d.nodal_diameters.iter().filter(|&&n| n >= 2) {
            if let Some(s) = critical_speed(&d.geometry, n)? {
                out.push(DiskCriticalSpeed {
                    disk: d.tag.clone(),
                    nodal_diameters: n,
                    speed_rad_s: s,
                });
            }
        }
    }
    out.sort_by(|a, b| a.speed_rad_s.total_cmp(&b.speed_rad_s));
    Ok(out)
}

/// Disk critical speeds of an assembled system: for every flexible-disk harmonic n ≥ 2 (which
/// no shaft DOF touches) the speed where its fixed-frame stiffness block turns singular.
pub fn system_disk_critical_speeds(
    sys: &crate::assembly::RotorSystem,
) -> Result<Vec<DiskCriticalSpeed>> {
    let mut out = Vec::new();
    for r in sys.dofs.flexible.iter().filter(|r| r.n >= 2) {
        // The pair's stiffness is I⊗K: block 1 (the first half) suffices.
        let half = r.len / 2;
        let idx: Vec<usize> = (r.start..r.start + half).collect();
        let k0 = Mat::from_fn(half, half, |i, j| sys.k0.at(idx[i], idx[j]));
        let k2 = Mat::from_fn(half, half, |i, j| -sys.k2.at(idx[i], idx[j]));
        if let Some(speed_rad_s) = zero_frequency_speed(&k0, &k2)? {
            out.push(DiskCriticalSpeed {
                disk: sys
                    .dofs
                    .flexible_tags
                    .get(r.disk)
                    .cloned()
                    .unwrap_or_else(|| format!("flexible disk {}", r.disk)),
                nodal_diameters: r.n,
                speed_rad_s,
            });
        }
    }
    out.sort_by(|a, b| a.speed_rad_s.total_cmp(&b.speed_rad_s));
    Ok(out)
}
