//! The one interface of linear elements: what an element touches and what it adds to the
//! global M, C, G, K (and the Ω²-stiffness K₂), speed-independent or evaluated at a speed.
//!
//! [`super::RotorSystem::assemble`] is one loop over [`LinearElement`]s; the model's own
//! elements implement it in [`super::linear`], and an element of any other crate plugs in
//! through [`super::RotorSystem::assemble_with`].

use std::fmt::Debug;

use super::dofs::DofMap;
use crate::error::Result;
use crate::model::Bearing;

/// The global matrix an element entry belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// Mass.
    M,
    /// Damping (without the gyroscopic part).
    C,
    /// Gyroscopic matrix, to be multiplied by Ω.
    G,
    /// Stiffness.
    K,
    /// Stiffness per Ω² (centrifugal prestress, spin softening).
    K2,
}

/// Receives `(part, i, j, value)` entries in global indices; entries add up.
pub type Sink<'a> = dyn FnMut(Part, usize, usize, f64) + 'a;

/// A linear element of a rotor: its speed-independent parts (Ω G and Ω² K₂ included) and,
/// when it has any, the parts that must be evaluated at each speed.
pub trait LinearElement: Debug + Send + Sync {
    /// Checks that the DOFs the element needs are kept (the error names the element).
    fn check(&self, _dofs: &DofMap) -> Result<()> {
        Ok(())
    }

    /// Half-bandwidth its speed-independent parts need: by default the spread of the
    /// indices [`LinearElement::add_constant`] touches.
    fn bandwidth(&self, dofs: &DofMap) -> usize {
        let mut touched = Vec::new();
        self.add_constant(dofs, &mut |_, i, j, _| touched.extend([i, j]));
        spread(touched)
    }

    /// Adds the speed-independent parts (M, C, G, K, K₂) to `out`.
    fn add_constant(&self, dofs: &DofMap, out: &mut Sink);

    /// True when [`LinearElement::add_at_speed`] adds anything.
    fn depends_on_speed(&self) -> bool {
        false
    }

    /// Adds the parts evaluated at rotor speed `speed` (rad/s): M, C and K only.
    fn add_at_speed(&self, _speed: f64, _dofs: &DofMap, _out: &mut Sink) {}

    /// The bearing, seal or support this element is, if it is one (the undamped critical
    /// speed map replaces bearings; table warnings read their speed ranges).
    fn bearing(&self) -> Option<&Bearing> {
        None
    }
}

/// Spread `max − min` of a set of indices (0 when empty).
pub(super) fn spread(idx: impl IntoIterator<Item = usize>) -> usize {
    let (lo, hi) = idx
        .into_iter()
        .fold((usize::MAX, 0), |(lo, hi), i| (lo.min(i), hi.max(i)));
    if lo == usize::MAX {
        0
    } else {
        hi - lo
    }
}
