//! The types of the modal analysis: [`Mode`] (with the bladed extras as the optional
//! [`BladeMotion`] view), [`ModalResult`] and [`ModalOptions`].

use faer::c64;
use serde::{Serialize, Serializer};

use super::blades::{BladeMotion, BladedSolution, Frame};

/// Direction of whirl of a lateral mode relative to the spin (+z, x toward y).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Whirl {
    /// Every node whirls with the spin.
    Forward,
    /// Every node whirls against the spin.
    Backward,
    /// Nodes disagree (some whirl forward, others backward, or the orbits are lines).
    Mixed,
    /// No whirl: a torsional or axial mode, or a repeated pair at standstill.
    None,
}

/// What kind of motion dominates a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeKind {
    /// Bending of the shaft.
    Lateral,
    /// Twist about the spin axis.
    Torsional,
    /// Motion along the spin axis.
    Axial,
    /// Blade-dominated.
    Blade,
    /// A flexible disk's own mode (90 % of the kinetic energy in the disk's ring DOFs).
    Disk,
    /// No group holds 90 % of the kinetic energy.
    Coupled,
}

/// One mode at one speed, of a finite-element rotor or (with [`Mode::blades`]) a bladed one.
#[derive(Debug, Clone)]
pub struct Mode {
    /// Real part of the eigenvalue λ, 1/s.
    pub eigenvalue_re: f64,
    /// Imaginary part of the eigenvalue λ, rad/s.
    pub eigenvalue_im: f64,
    /// Natural frequency |λ|, rad/s.
    pub natural_frequency_rad_s: f64,
    /// Damped frequency Im λ, rad/s.
    pub damped_frequency_rad_s: f64,
    /// Damping ratio ζ = −Re λ / |λ|.
    pub damping_ratio: f64,
    /// Logarithmic decrement δ = 2πζ/√(1−ζ²).
    pub log_dec: f64,
    /// Whirl direction.
    pub whirl: Whirl,
    /// Dominant motion.
    pub kind: ModeKind,
    /// A rigid-body (zero-frequency) mode.
    pub rigid_body: bool,
    /// Nodal diameters of the flexible-disk harmonic holding most of the disk's energy, when
    /// the disks hold at least 10 % of the mode's kinetic energy.
    pub nodal_diameters: Option<usize>,
    /// What a mode of a rotor with blade stages adds (blade share, nodal diameter, frames).
    pub blades: Option<BladeMotion>,
    /// Displacement shape (global DOF order), largest component scaled to 1.
    pub shape: Vec<c64>,
}

impl Serialize for Mode {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        /// The JSON of a mode: the finite-element fields, then the blade fields flattened.
        #[derive(Serialize)]
        struct View<'a> {
            eigenvalue_re: f64,
            eigenvalue_im: f64,
            natural_frequency_rad_s: f64,
            damped_frequency_rad_s: f64,
            damping_ratio: f64,
            log_dec: f64,
            whirl: Whirl,
            kind: ModeKind,
            rigid_body: bool,
            #[serde(skip_serializing_if = "Option::is_none")]
            nodal_diameters: Option<Option<usize>>,
            #[serde(flatten)]
            blades: Option<&'a BladeMotion>,
        }
        // A bladed mode shows the disk harmonic only where it has one.
        let nodal_diameters = match (&self.blades, self.nodal_diameters) {
            (Some(_), None) => None,
            (_, n) => Some(n),
        };
        View {
            eigenvalue_re: self.eigenvalue_re,
            eigenvalue_im: self.eigenvalue_im,
            natural_frequency_rad_s: self.natural_frequency_rad_s,
            damped_frequency_rad_s: self.damped_frequency_rad_s,
            damping_ratio: self.damping_ratio,
            log_dec: self.log_dec,
            whirl: self.whirl,
            kind: self.kind,
            rigid_body: self.rigid_body,
            nodal_diameters,
            blades: self.blades.as_ref(),
        }
        .serialize(s)
    }
}

impl Mode {
    /// Frame of the coordinates that carry the mode's dominant motion (inertial without blades).
    pub fn frame(&self) -> Frame {
        self.blades.as_ref().map_or(Frame::Inertial, |b| b.frame)
    }

    /// The mode's frequency as seen in `frame` (rad/s), if its coordinates there move.
    pub fn frequency_in(&self, frame: Frame) -> Option<f64> {
        match (&self.blades, frame) {
            (Some(b), Frame::Inertial) => b.inertial_frequency_rad_s,
            (Some(b), Frame::Rotating) => b.rotating_frequency_rad_s,
            (None, Frame::Inertial) => Some(self.damped_frequency_rad_s),
            (None, Frame::Rotating) => None,
        }
    }

    /// Frequency in `frame`, or the dominant frame's frequency when nothing moves there.
    pub fn frequency_or_own(&self, frame: Frame) -> (f64, Frame) {
        match self.frequency_in(frame) {
            Some(f) => (f, frame),
            None => (self.damped_frequency_rad_s, self.frame()),
        }
    }

    /// Fraction of the modal energy in blade coordinates (0 without blades).
    pub fn blade_energy_fraction(&self) -> f64 {
        self.blades
            .as_ref()
            .map_or(0.0, |b| b.blade_energy_fraction)
    }

    /// Dominant nodal diameter of the blade motion (blade and coupled modes).
    pub fn nodal_diameter(&self) -> Option<usize> {
        self.blades.as_ref().and_then(|b| b.nodal_diameter)
    }

    /// Rotor motion a blade-involving mode couples with.
    pub fn couples_with(&self) -> Option<super::blades::Coupling> {
        self.blades.as_ref().and_then(|b| b.couples_with)
    }

    /// The shape compared by MAC when tracking: mass-weighted for a bladed mode.
    pub fn tracking_shape(&self) -> &[c64] {
        self.blades
            .as_ref()
            .map_or(self.shape.as_slice(), |b| b.weighted_shape.as_slice())
    }
}

/// All modes at one speed, sorted by natural frequency (rigid-body modes first).
#[derive(Debug, Clone, Serialize)]
pub struct ModalResult {
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// How the modes of a rotor with blade stages were computed, with notes.
    #[serde(flatten)]
    pub bladed: Option<BladedSolution>,
    /// The modes.
    pub modes: Vec<Mode>,
}

impl ModalResult {
    /// The modes that are not rigid-body modes.
    pub fn flexible(&self) -> impl Iterator<Item = &Mode> {
        self.modes.iter().filter(|m| !m.rigid_body)
    }

    /// Method of a bladed solution (`None` for a finite-element rotor).
    pub fn method(&self) -> Option<super::blades::BladedMethod> {
        self.bladed.as_ref().map(|b| b.method)
    }

    /// Notes of a bladed solution (approximations made); empty for a finite-element rotor.
    pub fn notes(&self) -> &[String] {
        self.bladed.as_ref().map_or(&[], |b| b.notes.as_slice())
    }
}

/// Options of [`super::modal`].
#[derive(Debug, Clone, Default)]
pub struct ModalOptions {
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Keep only the lowest `n` modes (after rigid-body modes); `None` keeps all.
    pub n_modes: Option<usize>,
    /// Method for a rotor with blade stages (unused by a finite-element rotor).
    pub method: super::blades::MethodChoice,
    /// Floquet integration settings for a rotor with blade stages.
    pub floquet: super::blades::FloquetOptions,
}

impl ModalOptions {
    /// These options at rotor speed `speed` (rad/s).
    pub fn at(&self, speed: f64) -> ModalOptions {
        ModalOptions {
            speed_rad_s: speed,
            ..self.clone()
        }
    }
}
