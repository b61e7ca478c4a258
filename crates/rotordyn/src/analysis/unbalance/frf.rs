//! Frequency response functions between a force input and a response output at a fixed
//! rotor speed.

use faer::c64;
use rayon::prelude::*;
use serde::Serialize;

use super::DynamicStiffness;
use crate::assembly::{Dof, RotorSystem};
use crate::error::{Error, Result};
use crate::linalg::band::BandLu;

/// Which response quantity per unit force.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FrfKind {
    /// Displacement per force, m/N (rad/N, m/(N·m) for rotations and moments).
    Receptance,
    /// Velocity per force, iω × receptance.
    Mobility,
    /// Acceleration per force, −ω² × receptance.
    Accelerance,
}

impl FrfKind {
    /// Unit of the amplitude for a translational input and output.
    pub fn unit(self) -> &'static str {
        match self {
            FrfKind::Receptance => "m/N",
            FrfKind::Mobility => "m/(N·s)",
            FrfKind::Accelerance => "m/(N·s²)",
        }
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            FrfKind::Receptance => "receptance",
            FrfKind::Mobility => "mobility",
            FrfKind::Accelerance => "accelerance",
        }
    }
}

/// Result of [`frf`].
#[derive(Debug, Clone, Serialize)]
pub struct FrfResult {
    /// Rotor speed, rad/s.
    pub speed_rad_s: f64,
    /// Input (force) node and DOF.
    pub input: (usize, Dof),
    /// Output (response) node and DOF.
    pub output: (usize, Dof),
    /// Receptance, mobility or accelerance.
    pub kind: FrfKind,
    /// Excitation frequencies ω, rad/s.
    pub frequencies_rad_s: Vec<f64>,
    /// Real part of H(ω).
    pub re: Vec<f64>,
    /// Imaginary part of H(ω).
    pub im: Vec<f64>,
    /// |H(ω)| (ratio of zero-to-peak amplitudes).
    pub amplitude: Vec<f64>,
    /// arg H(ω) in (−180, 180], degrees (phase lead of the output over the force).
    pub phase_deg: Vec<f64>,
}

impl FrfResult {
    /// H(ω) as complex numbers.
    pub fn values(&self) -> Vec<c64> {
        self.re
            .iter()
            .zip(&self.im)
            .map(|(&r, &i)| c64::new(r, i))
            .collect()
    }
}

fn dof_index(sys: &RotorSystem, (node, dof): (usize, Dof), what: &str) -> Result<usize> {
    sys.dofs.get(node, dof).ok_or_else(|| {
        Error::Argument(format!(
            "frf {what}: node {node} has no DOF {} in this model (shaft nodes 0 to {}; DOFs x, y, z, rx, ry, rz as the model switches them on)",
            dof.name(),
            sys.dofs.n_shaft_nodes().saturating_sub(1)
        ))
    })
}

/// H(ω) = output / input of (K − ω²M + iω(C + ΩG)) q = f at rotor speed `speed` (rad/s),
/// bearings evaluated at `speed`, for each excitation frequency ω in `frequencies` (rad/s).
pub fn frf(
    sys: &RotorSystem,
    speed: f64,
    input: (usize, Dof),
    output: (usize, Dof),
    frequencies: &[f64],
    kind: FrfKind,
) -> Result<FrfResult> {
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(Error::Argument(format!(
            "frf speed = {speed}: must be finite and ≥ 0 rad/s"
        )));
    }
    if frequencies.is_empty() {
        return Err(Error::Argument("frf: no frequencies given".into()));
    }
    if let Some(w) = frequencies.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
        return Err(Error::Argument(format!(
            "frf frequency = {w}: frequencies must be finite and ≥ 0 rad/s"
        )));
    }
    let i = dof_index(sys, input, "input")?;
    let o = dof_index(sys, output, "output")?;
    // Only the block of DOFs coupled to the input responds; the output may lie outside it.
    let keep = DynamicStiffness::coupled_to(sys, &[i])?;
    let ds = DynamicStiffness::restricted(sys, &keep)?;
    let (li, lo) = (
        keep.binary_search(&i)
            .expect("the input is in its own block"),
        keep.binary_search(&o).ok(),
    );
    let n = keep.len();
    let h: Vec<c64> = frequencies
        .par_iter()
        .map_init(
            || (ds.workspace(), BandLu::empty()),
            |(a, lu), &w| {
                let mut x = vec![c64::new(0.0, 0.0); n];
                x[li] = c64::new(1.0, 0.0);
                ds.solve(speed, w, &mut x, a, lu)?;
                let r = lo.map_or(c64::new(0.0, 0.0), |lo| x[lo]);
                Ok(match kind {
                    FrfKind::Receptance => r,
                    FrfKind::Mobility => c64::new(0.0, w) * r,
                    FrfKind::Accelerance => r * (-w * w),
                })
            },
        )
        .collect::<Result<_>>()?;
    Ok(FrfResult {
        speed_rad_s: speed,
        input,
        output,
        kind,
        frequencies_rad_s: frequencies.to_vec(),
        re: h.iter().map(|v| v.re).collect(),
        im: h.iter().map(|v| v.im).collect(),
        amplitude: h.iter().map(|v| v.norm()).collect(),
        phase_deg: h.iter().map(|v| v.arg().to_degrees()).collect(),
    })
}
