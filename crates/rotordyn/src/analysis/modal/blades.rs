//! What a mode of a rotor with blade stages adds to [`super::Mode`]: the [`BladeMotion`]
//! view, the frames a frequency is measured in, and how the modes were computed.

use faer::c64;
use serde::Serialize;

/// How the modes of a rotor with blade stages were computed.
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

/// Choice of method for the modes of a rotor with blade stages.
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

/// The blade view of a mode of a rotor with blade stages.
#[derive(Debug, Clone, Serialize)]
pub struct BladeMotion {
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
    /// The mode's shape scaled by √(diagonal of the time-averaged mass) per coordinate, so
    /// that its MAC weighs rotor and blade motion by their kinetic energy (for tracking).
    #[serde(skip)]
    pub weighted_shape: Vec<c64>,
}

/// How the modes of a rotor with blade stages were computed.
#[derive(Debug, Clone, Serialize)]
pub struct BladedSolution {
    /// Method used.
    pub method: BladedMethod,
    /// Approximations made (e.g. eccentricity ignored by Coleman).
    pub notes: Vec<String>,
}

/// Settings of the Floquet integration.
#[derive(Debug, Clone)]
pub struct FloquetOptions {
    /// Number of basis modes (lowest of the time-averaged system); `None`: chosen by
    /// `reduce` and `basis_cutoff`.
    pub basis_modes: Option<usize>,
    /// Truncate the basis when `basis_modes` is `None` and only the lowest modes are wanted
    /// (`false`: all coordinates).
    pub reduce: bool,
    /// Truncated basis: keep the averaged modes up to this factor times (the highest wanted
    /// frequency plus (n/2 + 1) Ω), and at least 6 more than wanted.
    pub basis_cutoff: f64,
    /// Steps per revolution; `None`: chosen from `resolution`.
    pub steps: Option<usize>,
    /// Largest ω h of the fastest basis mode (ω h = 0.5 gives a relative frequency error of
    /// about 1.6e-7 on that mode and less on slower ones).
    pub resolution: f64,
}

impl Default for FloquetOptions {
    fn default() -> Self {
        FloquetOptions {
            basis_modes: None,
            reduce: true,
            basis_cutoff: 3.0,
            steps: None,
            resolution: 0.5,
        }
    }
}
