//! API 684 assessment of an unbalance response: peaks and half-power amplification factors,
//! separation margins against the operating speed range, scaled response against the vibration
//! limit, close-clearance checks, and the ISO 21940-11 residual unbalance helper.
//!
//! Works on plain data (speeds in rad/s, 0-peak amplitudes in m per probe) so that any
//! synchronous response can be assessed. Formulas: REFERENCES §7, docs/theory/api684-stability.md.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::units::rad_s_to_rpm;

/// Half-power level relative to the peak: 1/√2 (the "0.707" of API 684).
pub const HALF_POWER: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// A local maximum of a response curve with its half-power points.
#[derive(Debug, Clone, Serialize)]
pub struct Peak {
    /// Index of the peak in the speed grid.
    pub index: usize,
    /// Peak speed N_c (the grid speed), rad/s.
    pub speed_rad_s: f64,
    /// Peak amplitude as given (0-peak when the input is 0-peak), m.
    pub amplitude: f64,
    /// Lower half-power speed N_1, rad/s; `None` when the response does not fall to 0.707 of
    /// the peak below it within the sweep (or rises above the peak first).
    pub n1_rad_s: Option<f64>,
    /// Upper half-power speed N_2, rad/s; `None` as for `n1_rad_s`.
    pub n2_rad_s: Option<f64>,
    /// Amplification factor N_c/(N_2 − N_1); `None` when a half-power point is missing.
    pub amplification_factor: Option<f64>,
    /// The peak is the first or last grid point (the true maximum may lie outside the sweep).
    pub at_sweep_end: bool,
}

fn check_curve(speeds: &[f64], amplitude: &[f64]) -> Result<()> {
    if speeds.len() != amplitude.len() {
        return Err(Error::Argument(format!(
            "api684: {} speeds but {} amplitudes; they must match",
            speeds.len(),
            amplitude.len()
        )));
    }
    if speeds.len() < 3 {
        return Err(Error::Argument(format!(
            "api684: {} speeds; at least 3 are needed to find peaks",
            speeds.len()
        )));
    }
    if let Some(w) = speeds
        .windows(2)
        .find(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(Error::Argument(format!(
            "api684: speeds must be finite and strictly increasing, found {} then {}",
            w[0], w[1]
        )));
    }
    if let Some(a) = amplitude.iter().find(|a| !(a.is_finite() && **a >= 0.0)) {
        return Err(Error::Argument(format!(
            "api684: amplitude {a} is not a finite non-negative number"
        )));
    }
    Ok(())
}

/// Speed where the response crosses `level` walking from `peak` by `step` (±1), linearly
/// interpolated; `None` if the sweep ends or the response exceeds the peak first.
fn half_power(speeds: &[f64], a: &[f64], peak: usize, step: isize, level: f64) -> Option<f64> {
    let mut j = peak;
    loop {
        let next = j as isize + step;
        if next < 0 || next as usize >= a.len() {
            return None;
        }
        let k = next as usize;
        if a[k] > a[peak] {
            return None;
        }
        if a[k] <= level {
            // a[j] > level ≥ a[k]: interpolate linearly in speed.
            let t = (a[j] - level) / (a[j] - a[k]);
            return Some(speeds[j] + t * (speeds[k] - speeds[j]));
        }
        j = k;
    }
}

/// Local maxima of a response curve, each with half-power speeds and amplification factor.
///
/// An interior point is a peak when it exceeds its left neighbour and is not below its right
/// one (the first point of a plateau). An end point is a peak when the response rises toward it;
/// it is flagged `at_sweep_end` and its amplification factor is `None`, since one half-power
/// point lies outside the sweep. Zero-amplitude points are never peaks.
pub fn peaks(speeds: &[f64], amplitude: &[f64]) -> Result<Vec<Peak>> {
    check_curve(speeds, amplitude)?;
    let a = amplitude;
    let n = a.len();
    let mut out = Vec::new();
    for i in 0..n {
        let left_ok = i == 0 || a[i] > a[i - 1];
        let right_ok = i == n - 1 || a[i] >= a[i + 1];
        // An end point needs a strict rise toward it.
        let end_ok = (i != 0 || a[0] > a[1]) && (i != n - 1 || a[n - 1] > a[n - 2]);
        if !(left_ok && right_ok && end_ok) || a[i] == 0.0 {
            continue;
        }
        let level = HALF_POWER * a[i];
        let n1 = half_power(speeds, a, i, -1, level);
        let n2 = half_power(speeds, a, i, 1, level);
        let af = match (n1, n2) {
            (Some(l), Some(h)) if h > l => Some(speeds[i] / (h - l)),
            _ => None,
        };
        out.push(Peak {
            index: i,
            speed_rad_s: speeds[i],
            amplitude: a[i],
            n1_rad_s: n1,
            n2_rad_s: n2,
            amplification_factor: af,
            at_sweep_end: i == 0 || i == n - 1,
        });
    }
    Ok(out)
}

/// Required separation margins (below N_min, above N_mc) in %, or `None` when AF < 2.5.
pub fn required_separation_margin(af: f64) -> Option<(f64, f64)> {
    if af < 2.5 {
        return None;
    }
    let s = 17.0 * (1.0 - 1.0 / (af - 1.5));
    Some((s.min(16.0), (10.0 + s).min(26.0)))
}

/// Where a peak lies relative to the operating speed range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Position {
    /// Below the minimum operating speed.
    Below,
    /// Inside [N_min, N_mc].
    Within,
    /// Above the maximum continuous speed.
    Above,
}

/// Actual separation margin in % of a peak at `nc` from the range [`n_min`, `n_mc`] (any one
/// speed unit): (N_min − N_c)/N_min below, (N_c − N_mc)/N_mc above, and minus the distance to the
/// nearer edge (in % of that edge) inside the range.
pub fn actual_separation_margin(nc: f64, n_min: f64, n_mc: f64) -> (Position, f64) {
    if nc < n_min {
        (Position::Below, 100.0 * (n_min - nc) / n_min)
    } else if nc > n_mc {
        (Position::Above, 100.0 * (nc - n_mc) / n_mc)
    } else {
        let d = ((nc - n_min) / n_min).min((n_mc - nc) / n_mc);
        (Position::Within, -100.0 * d)
    }
}

/// API vibration limit A_vl = min(25.4, 25.4 √(12000/N_mc)) in µm peak-to-peak (N_mc in rpm).
pub fn vibration_limit_um_pkpk(n_mc_rpm: f64) -> Result<f64> {
    positive("n_mc_rpm", n_mc_rpm)?;
    Ok((25.4 * (12000.0 / n_mc_rpm).sqrt()).min(25.4))
}

/// API residual unbalance U_r = 6350 W/N in g·mm (W static journal load in kg, N in rpm).
pub fn residual_unbalance_g_mm(journal_load_kg: f64, n_mc_rpm: f64) -> Result<f64> {
    positive("journal_load_kg", journal_load_kg)?;
    positive("n_mc_rpm", n_mc_rpm)?;
    Ok(6350.0 * journal_load_kg / n_mc_rpm)
}

/// API analysis unbalance 2 × U_r in kg·m (W static journal load in kg, N in rpm).
pub fn analysis_unbalance_kg_m(journal_load_kg: f64, n_mc_rpm: f64) -> Result<f64> {
    // 1 g·mm = 1e-3 kg × 1e-3 m.
    Ok(2.0 * residual_unbalance_g_mm(journal_load_kg, n_mc_rpm)? * 1e-6)
}

/// ISO 21940-11 permissible residual unbalance U = 9549 G m / n in g·mm (G in mm/s, m in kg, n in rpm).
pub fn permissible_residual_unbalance_g_mm(
    grade_mm_s: f64,
    mass_kg: f64,
    speed_rpm: f64,
) -> Result<f64> {
    positive("grade_mm_s", grade_mm_s)?;
    positive("mass_kg", mass_kg)?;
    positive("speed_rpm", speed_rpm)?;
    Ok(9549.0 * grade_mm_s * mass_kg / speed_rpm)
}

fn positive(name: &str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(Error::Argument(format!(
            "{name} = {v}: must be a finite positive number"
        )))
    }
}

/// One peak of one probe with its separation-margin verdict.
#[derive(Debug, Clone, Serialize)]
pub struct PeakRow {
    /// Probe label.
    pub probe: String,
    /// Peak speed, rpm.
    pub speed_rpm: f64,
    /// Peak amplitude scaled to the analysis unbalance, µm peak-to-peak.
    pub scaled_amplitude_um_pkpk: f64,
    /// Amplification factor (`None`: half-power points not both inside the sweep).
    pub amplification_factor: Option<f64>,
    /// The peak is at an end of the sweep.
    pub at_sweep_end: bool,
    /// Position relative to the operating range.
    pub position: Position,
    /// Required margin on the peak's side, % (`None`: AF < 2.5, no margin required).
    pub required_margin_pct: Option<f64>,
    /// Actual margin, % (negative inside the operating range).
    pub actual_margin_pct: f64,
    /// Margin met (or none required).
    pub pass: bool,
}

/// Scaled response of one probe within the operating range against the vibration limit.
#[derive(Debug, Clone, Serialize)]
pub struct ProbeRow {
    /// Probe label.
    pub probe: String,
    /// Largest scaled response in [N_min, N_mc], µm peak-to-peak.
    pub max_scaled_um_pkpk: f64,
    /// Speed of that largest response, rpm.
    pub at_speed_rpm: f64,
    /// Vibration limit A_vl, µm peak-to-peak.
    pub limit_um_pkpk: f64,
    /// Below the limit.
    pub pass: bool,
}

/// Scaled response at a close clearance against 75 % of the diametral clearance.
#[derive(Debug, Clone, Serialize)]
pub struct ClearanceRow {
    /// Location label.
    pub location: String,
    /// Largest scaled response over the whole sweep, µm peak-to-peak.
    pub max_scaled_um_pkpk: f64,
    /// Speed of that largest response, rpm.
    pub at_speed_rpm: f64,
    /// Minimum diametral running clearance, µm.
    pub diametral_clearance_um: f64,
    /// Allowed response: 75 % of the diametral clearance, µm peak-to-peak.
    pub allowed_um_pkpk: f64,
    /// Below the allowed response.
    pub pass: bool,
}

/// The API 684 report of one response.
#[derive(Debug, Clone, Serialize)]
pub struct Api684Report {
    /// Minimum operating speed N_min, rpm.
    pub n_min_rpm: f64,
    /// Maximum continuous speed N_mc, rpm.
    pub n_mc_rpm: f64,
    /// Unbalance of the computed response, kg·m.
    pub applied_unbalance_kg_m: f64,
    /// Analysis unbalance the response is scaled to, kg·m.
    pub analysis_unbalance_kg_m: f64,
    /// Scale factor analysis/applied.
    pub scale: f64,
    /// Vibration limit A_vl, µm peak-to-peak.
    pub vibration_limit_um_pkpk: f64,
    /// One row per probe and peak.
    pub peaks: Vec<PeakRow>,
    /// One row per probe.
    pub probes: Vec<ProbeRow>,
    /// One row per close-clearance location (empty unless added).
    pub clearances: Vec<ClearanceRow>,
    /// Every check passed.
    pub pass: bool,
}

/// Assesses a response (speeds rad/s; per probe a label and 0-peak amplitudes in m) against the
/// operating range (N_min, N_mc in rpm), scaled by analysis/applied unbalance (kg·m).
pub fn assess(
    speeds: &[f64],
    probes: &[(String, Vec<f64>)],
    operating: (f64, f64),
    applied_unbalance_kg_m: f64,
    analysis_unbalance_kg_m: f64,
) -> Result<Api684Report> {
    let (n_min, n_mc) = operating;
    positive("n_min_rpm", n_min)?;
    positive("n_mc_rpm", n_mc)?;
    if n_mc < n_min {
        return Err(Error::Argument(format!(
            "operating range {n_min}..{n_mc} rpm: the maximum continuous speed must not be below the minimum operating speed"
        )));
    }
    positive("applied_unbalance_kg_m", applied_unbalance_kg_m)?;
    positive("analysis_unbalance_kg_m", analysis_unbalance_kg_m)?;
    let scale = analysis_unbalance_kg_m / applied_unbalance_kg_m;
    let limit = vibration_limit_um_pkpk(n_mc)?;
    // 0-peak m → peak-to-peak µm at the analysis unbalance.
    let pkpk_um = |a0: f64| 2.0 * a0 * scale * 1e6;
    let mut report = Api684Report {
        n_min_rpm: n_min,
        n_mc_rpm: n_mc,
        applied_unbalance_kg_m,
        analysis_unbalance_kg_m,
        scale,
        vibration_limit_um_pkpk: limit,
        peaks: vec![],
        probes: vec![],
        clearances: vec![],
        pass: true,
    };
    for (label, amps) in probes {
        for p in peaks(speeds, amps)? {
            let nc = rad_s_to_rpm(p.speed_rad_s);
            let (position, actual) = actual_separation_margin(nc, n_min, n_mc);
            // Without a determinable AF, the conservative AF → ∞ margins (16 %, 26 %) apply.
            let req = match p.amplification_factor {
                Some(af) => required_separation_margin(af),
                None => Some((16.0, 26.0)),
            };
            let required = req.map(|(below, above)| match position {
                Position::Below => below,
                Position::Above => above,
                Position::Within if nc - n_min < n_mc - nc => below,
                Position::Within => above,
            });
            let pass = required.is_none_or(|r| actual >= r);
            report.pass &= pass;
            report.peaks.push(PeakRow {
                probe: label.clone(),
                speed_rpm: nc,
                scaled_amplitude_um_pkpk: pkpk_um(p.amplitude),
                amplification_factor: p.amplification_factor,
                at_sweep_end: p.at_sweep_end,
                position,
                required_margin_pct: required,
                actual_margin_pct: actual,
                pass,
            });
        }
        let inside = speeds
            .iter()
            .zip(amps)
            // 1e-9 relative slack: rpm → rad/s → rpm round trips must not drop the edges.
            .filter(|(w, _)| {
                (n_min * (1.0 - 1e-9)..=n_mc * (1.0 + 1e-9)).contains(&rad_s_to_rpm(**w))
            })
            .max_by(|a, b| a.1.total_cmp(b.1));
        let Some((w, a)) = inside else {
            return Err(Error::Argument(format!(
                "operating range {n_min}..{n_mc} rpm holds no speed of the sweep {:.0}..{:.0} rpm",
                rad_s_to_rpm(speeds[0]),
                rad_s_to_rpm(speeds[speeds.len() - 1])
            )));
        };
        let pass = pkpk_um(*a) < limit;
        report.pass &= pass;
        report.probes.push(ProbeRow {
            probe: label.clone(),
            max_scaled_um_pkpk: pkpk_um(*a),
            at_speed_rpm: rad_s_to_rpm(*w),
            limit_um_pkpk: limit,
            pass,
        });
    }
    Ok(report)
}

impl Api684Report {
    /// Adds a close-clearance check: 0-peak response (m) at a location over `speeds` (rad/s),
    /// scaled to the analysis unbalance, against 75 % of its diametral clearance (m), whole sweep.
    pub fn add_close_clearance(
        &mut self,
        speeds: &[f64],
        location: &str,
        amplitude_0pk: &[f64],
        diametral_clearance_m: f64,
    ) -> Result<()> {
        check_curve(speeds, amplitude_0pk)?;
        positive("diametral_clearance_m", diametral_clearance_m)?;
        let (i, a) = amplitude_0pk
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("checked non-empty");
        let scaled = 2.0 * a * self.scale * 1e6;
        let allowed = 0.75 * diametral_clearance_m * 1e6;
        let pass = scaled < allowed;
        self.pass &= pass;
        self.clearances.push(ClearanceRow {
            location: location.to_string(),
            max_scaled_um_pkpk: scaled,
            at_speed_rpm: rad_s_to_rpm(speeds[i]),
            diametral_clearance_um: diametral_clearance_m * 1e6,
            allowed_um_pkpk: allowed,
            pass,
        });
        Ok(())
    }
}
