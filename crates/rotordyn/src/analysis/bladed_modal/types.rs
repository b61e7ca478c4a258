//! Result and option types of the bladed modal analysis.

use faer::c64;
use serde::Serialize;

use crate::analysis::floquet::FloquetOptions;
use crate::analysis::modal::{ModeKind, PairedMode, Whirl};

/// How the modes were computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BladedMethod {
    /// Multi-blade (Coleman) coordinates: a constant-coefficient eigenproblem.
    Coleman,
    /// Floquet exponents of the monodromy matrix over one revolution.
    Floquet,
    /// The plain eigenproblem (the system is time-invariant at zero speed).
    Eigen,
}

/// Choice of method for [`bladed_modal`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MethodChoice {
    /// Coleman where it applies, else Floquet.
    #[default]
    Auto,
    /// Coleman (an error where it does not apply).
    Coleman,
    /// Floquet (at zero speed the plain eigenproblem).
    Floquet,
}

/// Which rotor motion a blade-involving mode couples with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Coupling {
    /// No rotor motion (relative rotor energy below 1e-8).
    None,
    /// Shaft bending (lateral hub motion).
    Lateral,
    /// Shaft torsion.
    Torsion,
}

/// Frame in which a mode's frequency is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Frame {
    /// Inertial (rotor coordinates).
    Inertial,
    /// Rotating with the rotor (blade coordinates).
    Rotating,
}

/// One mode of the bladed system.
#[derive(Debug, Clone, Serialize)]
pub struct BladedMode {
    /// Real part of the exponent λ, 1/s.
    pub eigenvalue_re: f64,
    /// Imaginary part of λ (the dominant component's frequency), rad/s.
    pub eigenvalue_im: f64,
    /// Natural frequency |λ|, rad/s.
    pub natural_frequency_rad_s: f64,
    /// Damped frequency Im λ, rad/s.
    pub damped_frequency_rad_s: f64,
    /// Damping ratio ζ = −Re λ / |λ|.
    pub damping_ratio: f64,
    /// Logarithmic decrement 2π(−Re λ)/Im λ.
    pub log_dec: f64,
    /// Whirl of the rotor motion (forward/backward for rotor-dominated modes).
    pub whirl: Whirl,
    /// `lateral`, `torsional` (rotor-dominated), `blade` or `coupled`.
    pub kind: ModeKind,
    /// A rigid-body (zero-frequency) mode.
    pub rigid_body: bool,
    /// Fraction of the modal (mass-weighted) energy in the blade coordinates.
    pub blade_energy_fraction: f64,
    /// Dominant nodal diameter of the blade motion (blade and coupled modes).
    pub nodal_diameter: Option<usize>,
    /// Rotor motion a blade-involving mode couples with.
    pub couples_with: Option<Coupling>,
    /// Frame of the coordinates that carry the dominant component (its frequency is
    /// measured there): `inertial` (rotor) or `rotating` (blades).
    pub frame: Frame,
    /// Fraction of the energy in the dominant harmonic component (1 = single frequency).
    pub harmonic_purity: f64,
    /// Frequency of the largest rotor component, as seen in the inertial frame, rad/s
    /// (`None` without rotor motion).
    pub inertial_frequency_rad_s: Option<f64>,
    /// Frequency of the largest blade component, as seen in the rotating frame, rad/s
    /// (`None` without blade motion).
    pub rotating_frequency_rad_s: Option<f64>,
    /// Estimated error of the frequency from the time integration (Floquet), rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_estimate_rad_s: Option<f64>,
    /// Displacement at t = 0 in the original coordinates, largest entry 1 (for tracking).
    #[serde(skip)]
    pub shape: Vec<c64>,
    /// `shape` scaled by √(diagonal of the time-averaged mass) per coordinate, so that its
    /// MAC weighs rotor and blade motion by their kinetic energy (for tracking).
    #[serde(skip)]
    pub weighted_shape: Vec<c64>,
}

/// All modes at one speed, sorted by natural frequency (rigid-body modes first).
#[derive(Debug, Clone, Serialize)]
pub struct BladedModalResult {
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Method used.
    pub method: BladedMethod,
    /// Approximations made (e.g. eccentricity ignored by Coleman).
    pub notes: Vec<String>,
    /// The modes.
    pub modes: Vec<BladedMode>,
}

impl BladedMode {
    /// The mode's frequency as seen in `frame` (rad/s), if its coordinates there move.
    pub fn frequency_in(&self, frame: Frame) -> Option<f64> {
        match frame {
            Frame::Inertial => self.inertial_frequency_rad_s,
            Frame::Rotating => self.rotating_frequency_rad_s,
        }
    }

    /// Frequency in `frame`, or the dominant frame's frequency when nothing moves there.
    pub fn frequency_or_own(&self, frame: Frame) -> (f64, Frame) {
        match self.frequency_in(frame) {
            Some(f) => (f, frame),
            None => (self.damped_frequency_rad_s, self.frame),
        }
    }
}

impl BladedModalResult {
    /// The modes that are not rigid-body modes.
    pub fn flexible(&self) -> impl Iterator<Item = &BladedMode> {
        self.modes.iter().filter(|m| !m.rigid_body)
    }
}

/// Options of [`bladed_modal`].
#[derive(Debug, Clone, Default)]
pub struct BladedModalOptions {
    /// Keep only the lowest `n` modes (after rigid-body modes); `None` keeps all.
    pub n_modes: Option<usize>,
    /// Method choice.
    pub method: MethodChoice,
    /// Floquet integration settings.
    pub floquet: FloquetOptions,
}

impl PairedMode for BladedMode {
    fn lambda(&self) -> c64 {
        c64::new(self.eigenvalue_re, self.eigenvalue_im)
    }
    fn rigid(&self) -> bool {
        self.rigid_body
    }
    fn kind(&self) -> ModeKind {
        self.kind
    }
    fn shape_mut(&mut self) -> &mut Vec<c64> {
        &mut self.shape
    }
    fn set_whirl(&mut self, w: Whirl) {
        self.whirl = w;
    }
}
