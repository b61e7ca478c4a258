//! Modal analysis at one speed: complex eigenvalues, frequencies, damping, whirl and mode
//! kind, of a [`Rotor`] in any form through one entry point, [`modal`].

use crate::assembly::bladed::BladedSystem;
use crate::assembly::{Rotor, RotorSystem};
use crate::error::Result;

pub(crate) mod blades;
pub(crate) mod fe;
pub(crate) mod types;

pub use blades::{
    BladeMotion, BladedMethod, BladedSolution, Coupling, FloquetOptions, Frame, MethodChoice,
};
pub use fe::{
    diagonal_frequency_scale, frequency_scale, make_mode, modal_with, node_whirl, normalize_shape,
    whirl_of,
};
pub use types::{ModalOptions, ModalResult, Mode, ModeKind, Whirl};

/// A system whose modes [`modal`] finds: a [`Rotor`] in any form, or an assembled
/// finite-element or bladed system.
pub trait ModalSystem {
    /// The modes at `opts.speed_rad_s`.
    fn modes(&self, opts: &ModalOptions) -> Result<ModalResult>;
}

impl ModalSystem for RotorSystem {
    fn modes(&self, opts: &ModalOptions) -> Result<ModalResult> {
        let speed = opts.speed_rad_s;
        let solver = crate::analysis::solver::EigenSolver::new(self, &[speed], opts.n_modes)?;
        modal_with(&solver, self, speed, opts)
    }
}

impl ModalSystem for BladedSystem {
    fn modes(&self, opts: &ModalOptions) -> Result<ModalResult> {
        super::bladed_modal::bladed_modal(self, opts)
    }
}

impl ModalSystem for Rotor {
    fn modes(&self, opts: &ModalOptions) -> Result<ModalResult> {
        match self {
            Rotor::Fe { sys, .. } => sys.modes(opts),
            Rotor::Lumped { sys, .. } => sys.modes(opts),
            Rotor::BladedFe { .. } => match self.bladed_at(opts.speed_rad_s)? {
                Some(sys) => sys.modes(opts),
                None => Err(crate::error::Error::Argument(
                    "modal: the rotor has no blades".into(),
                )),
            },
        }
    }
}

/// Modes at `opts.speed_rad_s` of a [`Rotor`] in any form (finite-element modes, or
/// coupled rotor–blade modes with [`Mode::blades`]), or of an assembled system.
pub fn modal<S: ModalSystem + ?Sized>(sys: &S, opts: &ModalOptions) -> Result<ModalResult> {
    sys.modes(opts)
}
