//! Option type of the bladed modal analysis.

use crate::analysis::floquet::FloquetOptions;
use crate::analysis::modal::MethodChoice;

/// Options of [`super::bladed_modal`].
#[derive(Debug, Clone, Default)]
pub struct BladedModalOptions {
    /// Keep only the lowest `n` modes (after rigid-body modes); `None` keeps all.
    pub n_modes: Option<usize>,
    /// Method choice.
    pub method: MethodChoice,
    /// Floquet integration settings.
    pub floquet: FloquetOptions,
}
