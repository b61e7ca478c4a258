//! The types of the Campbell diagram: [`CampbellOptions`], one [`Track`] and one
//! [`CriticalSpeed`] for every rotor form (the bladed extras as the optional views
//! [`BladeTrack`] and [`BladeCrossing`]), and [`CampbellResult`].

use serde::{Serialize, Serializer};

use crate::analysis::disk_modal::DiskCriticalSpeed;
use crate::analysis::modal::{BladedMethod, Coupling, Frame, ModalOptions, ModeKind, Whirl};

pub use crate::analysis::progress::Progress;

/// Options of [`super::campbell`].
#[derive(Debug, Clone)]
pub struct CampbellOptions {
    /// The speeds, rad/s (finite, increasing, at least one).
    pub speeds_rad_s: Vec<f64>,
    /// Number of mode tracks.
    pub n_modes: usize,
    /// Modal options at each speed (`n_modes` and the speed there are set by the sweep;
    /// the method and Floquet settings apply to rotors with blade stages).
    pub modal: ModalOptions,
    /// Excitation (engine) orders whose crossings are critical speeds (positive, finite).
    pub orders: Vec<f64>,
    /// Refine each crossing by a root solve on the modal solution (else linear
    /// interpolation on the speed grid).
    pub refine: bool,
    /// A track whose MAC between neighbouring speeds falls below this (degenerate pairs
    /// compared as subspaces) has its speed step halved (0 ≤ MAC < 1).
    pub mac_threshold: f64,
    /// Most halvings of one speed step; `None`: the rotor form's default, 5 with blade
    /// stages and 0 (no subdivision, today's tracking) for a finite-element rotor.
    pub max_subdivisions: Option<usize>,
}

impl Default for CampbellOptions {
    fn default() -> Self {
        CampbellOptions {
            speeds_rad_s: Vec::new(),
            n_modes: 8,
            modal: ModalOptions::default(),
            orders: vec![1.0],
            refine: true,
            mac_threshold: 0.8,
            max_subdivisions: None,
        }
    }
}

impl CampbellOptions {
    /// These options over `speeds` (rad/s).
    pub fn over(&self, speeds: &[f64]) -> CampbellOptions {
        CampbellOptions {
            speeds_rad_s: speeds.to_vec(),
            ..self.clone()
        }
    }
}

/// One tracked mode over the speed range.
#[derive(Debug, Clone, Serialize)]
pub struct Track {
    /// Most frequent kind along the track.
    pub kind: ModeKind,
    /// Most frequent whirl at speeds other than zero.
    pub whirl: Whirl,
    /// Natural frequency at each speed, rad/s (with blades: |Re λ + jω|, ω the damped
    /// frequency below).
    pub natural_frequency_rad_s: Vec<f64>,
    /// Damped frequency at each speed, rad/s (with blades: in the track's frame).
    pub damped_frequency_rad_s: Vec<f64>,
    /// Logarithmic decrement at each speed (with blades: per cycle of the frequency above).
    pub log_dec: Vec<f64>,
    /// Whirl at each speed.
    pub whirl_at: Vec<Whirl>,
    /// Lowest MAC between consecutive (sub)speeds along the track (tracking confidence).
    pub min_mac: f64,
    /// What a track of a rotor with blade stages adds (frames, nodal diameters).
    #[serde(flatten)]
    pub blades: Option<BladeTrack>,
}

/// The blade view of a [`Track`]: frames, nodal diameters and blade energy along it.
#[derive(Debug, Clone, Serialize)]
pub struct BladeTrack {
    /// Most frequent nodal diameter along the track (blade and coupled modes).
    pub nodal_diameter: Option<usize>,
    /// Most frequent coupling along the track.
    pub couples_with: Option<Coupling>,
    /// Frame of the track's frequencies: the most frequent dominant frame of its modes.
    pub frame: Frame,
    /// Frame of the frequency at each speed: `frame`, unless the mode does not move there.
    pub frame_at: Vec<Frame>,
    /// Frequency in the inertial frame (rotor coordinates) at each speed, rad/s.
    pub inertial_frequency_rad_s: Vec<Option<f64>>,
    /// Frequency in the rotating frame (blade coordinates) at each speed, rad/s.
    pub rotating_frequency_rad_s: Vec<Option<f64>>,
    /// Kind at each speed.
    pub kind_at: Vec<ModeKind>,
    /// Nodal diameter at each speed.
    pub nodal_diameter_at: Vec<Option<usize>>,
    /// Blade energy fraction at each speed.
    pub blade_energy_fraction: Vec<f64>,
}

/// A crossing of a track's frequency with an order line.
#[derive(Debug, Clone, Serialize)]
pub struct CriticalSpeed {
    /// Excitation order k (1 = synchronous).
    pub order: f64,
    /// Rotor speed at the crossing, rad/s.
    pub speed_rad_s: f64,
    /// Rotor speed at the crossing, rpm.
    pub speed_rpm: f64,
    /// Index of the mode track.
    pub mode: usize,
    /// Whirl of the (rotor) motion at the crossing.
    pub whirl: Whirl,
    /// Kind of the mode at the crossing.
    pub kind: ModeKind,
    /// Logarithmic decrement at the crossing (with blades: per cycle in `frame`).
    pub log_dec: f64,
    /// Why a crossing of a finite-element rotor is no critical speed in the API 684 sense
    /// (heavily damped, or a mode unbalance does not excite); `None`: a critical speed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub not_critical: Option<NotCritical>,
    /// What a crossing of a rotor with blade stages adds (frame, engine-order match).
    #[serde(flatten)]
    pub blades: Option<BladeCrossing>,
}

/// Why a crossing is not a critical speed (API 684 convention).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NotCritical {
    /// Amplification factor 1/(2ζ) below 2.5 (log dec above π/√6 ≈ 1.28): API 684 treats
    /// the mode as critically damped, with no separation margin required.
    HeavilyDamped,
    /// A torsional or axial mode: the lateral force of an unbalance does not drive it.
    NotExcitedByUnbalance,
}

/// Amplification factor below which API 684 calls a mode critically damped.
pub const API684_MIN_AF: f64 = 2.5;

impl NotCritical {
    /// The API 684 verdict on a crossing of `kind` with logarithmic decrement `log_dec`.
    pub fn of(kind: ModeKind, log_dec: f64) -> Option<NotCritical> {
        if matches!(kind, ModeKind::Torsional | ModeKind::Axial) {
            return Some(NotCritical::NotExcitedByUnbalance);
        }
        // ζ from δ = 2πζ/√(1−ζ²); AF = 1/(2ζ) is the half-power estimate at light damping.
        let zeta = log_dec / (4.0 * std::f64::consts::PI.powi(2) + log_dec * log_dec).sqrt();
        (zeta > 0.0 && 1.0 / (2.0 * zeta) < API684_MIN_AF).then_some(NotCritical::HeavilyDamped)
    }

    /// Short text for tables.
    pub fn text(self) -> &'static str {
        match self {
            NotCritical::HeavilyDamped => "heavily damped (AF < 2.5)",
            NotCritical::NotExcitedByUnbalance => "not excited by unbalance (torsional/axial)",
        }
    }
}

/// The blade view of a [`CriticalSpeed`].
#[derive(Debug, Clone, Serialize)]
pub struct BladeCrossing {
    /// Frame of the frequency that equals k·Ω (rotor coordinates: inertial; blades: rotating).
    pub frame: Frame,
    /// The mode's frequency in `frame` at the crossing (k·Ω up to `residual_rad_s`), rad/s.
    pub frequency_rad_s: f64,
    /// Nodal diameter of the mode at the crossing.
    pub nodal_diameter: Option<usize>,
    /// Rotating frame, integer order k, one blade count n: whether k ≡ ±d (mod n), i.e. a
    /// stationary engine-order-k disturbance drives this nodal diameter d.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub engine_order_match: Option<bool>,
    /// |frequency − k·Ω| of the modal solution at the reported speed, rad/s.
    pub residual_rad_s: f64,
    /// The root solve met its tolerance (relative residual 1e-9, or the bracket shrank to
    /// round-off); false also for unrefined (interpolated) crossings.
    pub converged: bool,
}

impl CriticalSpeed {
    /// Frame of the crossing (inertial without blades).
    pub fn frame(&self) -> Frame {
        self.blades.as_ref().map_or(Frame::Inertial, |b| b.frame)
    }
}

/// Result of [`super::campbell`].
#[derive(Debug, Clone)]
pub struct CampbellResult {
    /// The speeds, rad/s.
    pub speeds_rad_s: Vec<f64>,
    /// Method at each speed, for a rotor with blade stages (`None` for a finite-element rotor).
    pub methods: Option<Vec<BladedMethod>>,
    /// Notes of the modal analyses (deduplicated) and of the tracking.
    pub notes: Vec<String>,
    /// The tracks, ordered by frequency at the first speed.
    pub modes: Vec<Track>,
    /// Extra speeds solved to follow the modes through ambiguous steps (veerings), rad/s.
    pub subdivision_speeds_rad_s: Vec<f64>,
    /// Critical speeds for the requested orders, sorted by speed.
    pub critical_speeds: Vec<CriticalSpeed>,
    /// Flexible-disk critical speeds in the speed range (a backward wave of n ≥ 2 nodal
    /// diameters at zero frequency in the fixed frame), sorted by speed.
    pub disk_critical_speeds: Vec<DiskCriticalSpeed>,
}

impl CampbellResult {
    /// Whether this is the Campbell diagram of a rotor with blade stages.
    pub fn is_bladed(&self) -> bool {
        self.methods.is_some()
    }
}

impl Serialize for CampbellResult {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        /// The JSON of a Campbell diagram: each form keeps its fields; the others appear
        /// only where they have a value.
        #[derive(Serialize)]
        struct View<'a> {
            speeds_rad_s: &'a [f64],
            #[serde(skip_serializing_if = "Option::is_none")]
            methods: Option<&'a [BladedMethod]>,
            #[serde(skip_serializing_if = "Option::is_none")]
            notes: Option<&'a [String]>,
            modes: &'a [Track],
            #[serde(skip_serializing_if = "Option::is_none")]
            subdivision_speeds_rad_s: Option<&'a [f64]>,
            critical_speeds: &'a [CriticalSpeed],
            #[serde(skip_serializing_if = "Option::is_none")]
            disk_critical_speeds: Option<&'a [DiskCriticalSpeed]>,
        }
        let bladed = self.is_bladed();
        let keep = |show: bool| show.then_some(());
        View {
            speeds_rad_s: &self.speeds_rad_s,
            methods: self.methods.as_deref(),
            notes: keep(bladed || !self.notes.is_empty()).map(|_| self.notes.as_slice()),
            modes: &self.modes,
            subdivision_speeds_rad_s: keep(bladed || !self.subdivision_speeds_rad_s.is_empty())
                .map(|_| self.subdivision_speeds_rad_s.as_slice()),
            critical_speeds: &self.critical_speeds,
            disk_critical_speeds: keep(!bladed || !self.disk_critical_speeds.is_empty())
                .map(|_| self.disk_critical_speeds.as_slice()),
        }
        .serialize(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn api684_damping_threshold_is_af_2_5() {
        // AF = 1/(2ζ) = 2.5 at ζ = 0.2, i.e. δ = 2π·0.2/√(1 − 0.04) = π/√6 ≈ 1.28255.
        let d = std::f64::consts::PI / 6f64.sqrt();
        assert_eq!(NotCritical::of(ModeKind::Lateral, 0.999 * d), None);
        assert_eq!(
            NotCritical::of(ModeKind::Lateral, 1.001 * d),
            Some(NotCritical::HeavilyDamped)
        );
        assert_eq!(NotCritical::of(ModeKind::Lateral, 0.0), None);
        for k in [ModeKind::Torsional, ModeKind::Axial] {
            assert_eq!(
                NotCritical::of(k, 0.1),
                Some(NotCritical::NotExcitedByUnbalance)
            );
        }
    }
}

/// Relative residual |f − kΩ| / (kΩ) at which a crossing of a bladed rotor counts as converged.
pub const REFINE_TOL: f64 = 1e-9;
