//! Undamped critical speed map against bearing stiffness: the synchronous critical speeds, or
//! (ROSS's default map) the natural frequencies at standstill. Both maps replace every bearing
//! by the isotropic stiffness and drop the seals (their speed-dependent, cross-coupled
//! coefficients are not part of a rotor–bearing map, as in ROSS); pedestal supports are kept.
//!
//! For synchronous whirl q = Re(X e^{iΩt}) of the undamped system,
//! (K − Ω²(M − iG)) X = 0: a Hermitian generalized eigenproblem K X = Ω² (M − iG) X, solved
//! as L⁻¹(M − iG)L⁻ᴴ y = Ω⁻² y with K = L Lᵀ on the lateral DOFs.

use faer::{c64, Mat, Side};
use serde::Serialize;

use super::modal::{whirl_of, Whirl};
use crate::assembly::{DofGroup, RotorSystem};
use crate::error::{Error, Result};

/// Options of [`ucs`].
#[derive(Debug, Clone)]
pub struct UcsOptions {
    /// Bearing stiffnesses of the map, N/m.
    pub stiffness: Vec<f64>,
    /// Number of forward critical speeds per stiffness.
    pub n_modes: usize,
    /// Which map.
    pub map: UcsMap,
}

/// The kind of undamped critical speed map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum UcsMap {
    /// Forward synchronous critical speeds, gyroscopic terms at Ω = ω.
    #[default]
    Synchronous,
    /// Natural frequencies at speed 0 (no gyroscopic terms), each plane pair once: ROSS's
    /// default `run_ucs` map.
    Standstill,
}

impl Default for UcsOptions {
    fn default() -> Self {
        UcsOptions {
            stiffness: crate::units::logspace(1e6, 1e10, 41),
            n_modes: 4,
            map: UcsMap::Synchronous,
        }
    }
}

/// A bearing's direct stiffness against speed, to overlay on the map.
#[derive(Debug, Clone, Serialize)]
pub struct BearingCurve {
    /// Bearing tag.
    pub tag: String,
    /// Speeds, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// kxx at those speeds, N/m.
    pub kxx: Vec<f64>,
    /// kyy at those speeds, N/m.
    pub kyy: Vec<f64>,
}

/// Result of [`ucs`].
#[derive(Debug, Clone, Serialize)]
pub struct UcsResult {
    /// Which map.
    pub map: UcsMap,
    /// Bearing stiffness values, N/m.
    pub stiffness_n_m: Vec<f64>,
    /// Forward synchronous critical speeds: `critical_speeds_rad_s[mode][i]` at stiffness i.
    pub critical_speeds_rad_s: Vec<Vec<f64>>,
    /// The model's own bearings, for reading off the intersections.
    pub bearings: Vec<BearingCurve>,
}

/// Synchronous critical speeds (rad/s) and whirl of the undamped lateral system.
pub fn synchronous_critical_speeds(sys: &RotorSystem) -> Result<Vec<(f64, Whirl)>> {
    lateral_undamped(sys, true)
}

/// Natural frequencies (rad/s) of the undamped lateral system at standstill, each repeated
/// pair (x and y planes) once.
pub fn standstill_frequencies(sys: &RotorSystem) -> Result<Vec<f64>> {
    let all = lateral_undamped(sys, false)?;
    let mut out: Vec<f64> = Vec::new();
    for (w, _) in all {
        // Round-off splits a repeated pair by ~1e-12 relative; distinct modes differ far more.
        if out.last().is_some_and(|p| (w - p).abs() <= 1e-8 * w) {
            continue;
        }
        out.push(w);
    }
    Ok(out)
}

/// Undamped lateral frequencies (Ω = ω when `gyroscopic`, else standstill) and whirl.
fn lateral_undamped(sys: &RotorSystem, gyroscopic: bool) -> Result<Vec<(f64, Whirl)>> {
    let mats = sys.matrices_at(0.0);
    let gs = if gyroscopic { 1.0 } else { 0.0 };
    let lat: Vec<usize> = sys.dofs.group_indices(DofGroup::Lateral);
    let n = lat.len();
    let mut k = Mat::<f64>::zeros(n, n);
    let mut h = Mat::<c64>::zeros(n, n);
    for (a, &i) in lat.iter().enumerate() {
        for (b, &j) in lat.iter().enumerate() {
            k[(a, b)] = 0.5 * (mats.k[(i, j)] + mats.k[(j, i)]);
            h[(a, b)] = c64::new(mats.m[(i, j)], -gs * mats.g[(i, j)]);
        }
    }
    let llt = k.llt(Side::Lower).map_err(|_| {
        Error::Numerical("undamped critical speeds: lateral stiffness is not positive definite (is the rotor supported?)".into())
    })?;
    let l = llt.L();
    let mut lc = Mat::<c64>::zeros(n, n);
    for i in 0..n {
        for j in 0..=i {
            lc[(i, j)] = c64::new(l[(i, j)], 0.0);
        }
    }
    // W = L⁻¹ H L⁻ᴴ: solve L Z = H, then L Wᴴ = Zᴴ.
    let mut z = h;
    lc.as_ref().solve_lower_triangular_in_place(z.as_mut());
    let mut w = z.adjoint().to_owned();
    lc.as_ref().solve_lower_triangular_in_place(w.as_mut());
    let w = w.adjoint().to_owned();
    let evd = w
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| Error::Numerical(format!("undamped critical speeds: {e:?}")))?;
    let s = evd.S().column_vector();
    let u = evd.U();
    let lt = lc.adjoint().to_owned();
    let mut out = Vec::new();
    for j in 0..n {
        let nu = s[j].re;
        if nu <= 0.0 {
            continue;
        }
        let mut y = Mat::<c64>::zeros(n, 1);
        for i in 0..n {
            y[(i, 0)] = u[(i, j)];
        }
        lt.as_ref().solve_upper_triangular_in_place(y.as_mut());
        let mut full = vec![c64::new(0.0, 0.0); sys.n()];
        for (a, &i) in lat.iter().enumerate() {
            full[i] = y[(a, 0)];
        }
        out.push((1.0 / nu.sqrt(), whirl_of(&full, &sys.dofs)));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out)
}

/// Undamped critical speed map over the bearing stiffness values of `opts`.
pub fn ucs(sys: &RotorSystem, opts: &UcsOptions) -> Result<UcsResult> {
    use rayon::prelude::*;
    if opts.stiffness.iter().any(|k| !(k.is_finite() && *k > 0.0)) {
        return Err(Error::Argument(
            "ucs: stiffness values must be positive".into(),
        ));
    }
    let per_k: Vec<Vec<f64>> =
        opts.stiffness
            .par_iter()
            .map(|&k| {
                let s = sys.with_bearing_stiffness(k);
                match opts.map {
                    UcsMap::Synchronous => synchronous_critical_speeds(&s).map(|v| {
                        v.into_iter()
                            .filter(|(_, w)| *w != Whirl::Backward)
                            .map(|(w, _)| w)
                            .take(opts.n_modes)
                            .collect()
                    }),
                    UcsMap::Standstill => standstill_frequencies(&s)
                        .map(|v| v.into_iter().take(opts.n_modes).collect()),
                }
            })
            .collect::<Result<_>>()?;
    let n_modes = per_k.iter().map(Vec::len).min().unwrap_or(0);
    let critical_speeds_rad_s = (0..n_modes)
        .map(|m| per_k.iter().map(|v| v[m]).collect())
        .collect();
    let top = per_k
        .iter()
        .filter_map(|v| v.last().copied())
        .fold(0.0, f64::max);
    let speeds = crate::units::linspace(0.0, top.max(1.0), 50);
    let bearings = sys
        .bearing_models()
        .filter(|b| b.kind == crate::model::BearingKind::Bearing)
        .map(|b| BearingCurve {
            tag: b.tag.clone(),
            speeds_rad_s: speeds.clone(),
            kxx: speeds.iter().map(|&s| b.coefficients_at(s).0[0]).collect(),
            kyy: speeds.iter().map(|&s| b.coefficients_at(s).0[3]).collect(),
        })
        .collect();
    Ok(UcsResult {
        map: opts.map,
        stiffness_n_m: opts.stiffness.clone(),
        critical_speeds_rad_s,
        bearings,
    })
}
