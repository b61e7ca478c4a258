//! Modal analysis of a rotor with blade stages: Coleman (multi-blade) coordinates when every
//! stage has n ≥ 3 identical, evenly spaced blades, Floquet theory otherwise.
//!
//! Both methods describe a mode by its exponent λ and the harmonic components of its shape,
//! z(t) = Σ_m P_m e^{(λ + jmΩ)t} in the original coordinates (rotor inertial, blades rotating).
//! The reported frequency is that of the dominant component (largest mass-weighted energy),
//! so every mode is reported in the frame of the coordinates that carry it: rotor-dominated
//! modes in the inertial frame, blade-dominated modes in the rotating (blade) frame. One
//! classifier ([`classify`]) serves both methods. See docs/theory/coleman-floquet.md.

pub(crate) mod classify;

use super::coleman;
use super::floquet;
use super::modal::blades::MethodChoice;
use super::modal::types::{ModalOptions, ModalResult};
use crate::assembly::bladed::BladedSystem;
use crate::error::{Error, Result};

/// Modes of the bladed system at constant rotor speed `opts.speed_rad_s`.
pub(crate) fn bladed_modal(sys: &BladedSystem, opts: &ModalOptions) -> Result<ModalResult> {
    let speed = opts.speed_rad_s;
    if !speed.is_finite() {
        return Err(Error::Argument(format!(
            "bladed modal: speed = {speed}: must be a finite number (rad/s)"
        )));
    }
    if sys.n() == 0 {
        return Err(Error::Argument(
            "bladed modal: the system has no coordinates".into(),
        ));
    }
    let use_coleman = match opts.method {
        MethodChoice::Auto => coleman::applicable(sys).is_ok(),
        MethodChoice::Coleman => {
            coleman::applicable(sys).map_err(Error::Argument)?;
            true
        }
        MethodChoice::Floquet => false,
    };
    let mut r = if use_coleman {
        coleman::coleman_modal(sys, speed, opts.n_modes)?
    } else {
        floquet::floquet_modal(sys, speed, opts.n_modes, &opts.floquet)?
    };
    let xy = classify::xy_pairs(sys);
    super::modal::fe::resolve_repeated_pairs(&mut r.modes, speed, &xy);
    classify::reweight(sys, speed, &mut r.modes);
    Ok(r)
}
