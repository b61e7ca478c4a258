//! Scalar channels of a transient run beside the orbits: any DOF of a node (axial z, twist
//! rz, tilts rx, ry as well as x, y) and the forces of the nonlinear elements (SFD film and
//! transmitted force, rub normal and friction force, ball loads), evaluated after the run
//! from the recorded states of the elements' DOFs.

use serde::Serialize;

use crate::assembly::Dof;
use crate::elements::nonlinear::{NlInput, NonlinearElement};
use crate::error::{Error, Result};
use crate::integrate::{SpeedProfile, TransientResult};

/// A scalar channel asked for beside the orbits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SignalSpec {
    /// Displacement of one DOF of a node.
    Dof {
        /// Node (lumped station).
        node: usize,
        /// The DOF.
        dof: Dof,
    },
    /// The force channels of every nonlinear element.
    Forces,
}

/// A recorded scalar time history.
#[derive(Debug, Clone, Serialize)]
pub struct Signal {
    /// Name, e.g. `node 3 rz` or `sfd 1 (node 3) transmitted`.
    pub label: String,
    /// Unit: m, rad, N or N·m.
    pub unit: String,
    /// Value at each output time.
    #[serde(skip)]
    pub values: Vec<f64>,
}

/// How a signal is obtained from the recorded columns.
pub(crate) enum Source {
    /// Displacement column of the result.
    Column {
        col: usize,
        label: String,
        unit: &'static str,
    },
    /// Force channels of probe element `el`, whose DOFs are the columns `cols`.
    Element { el: usize, cols: Vec<usize> },
}

/// Column of coordinate `c` in `record`, appended if not recorded yet.
fn column_of(record: &mut Vec<usize>, c: usize) -> usize {
    match record.iter().position(|&r| r == c) {
        Some(i) => i,
        None => {
            record.push(c);
            record.len() - 1
        }
    }
}

/// The sources of `specs`; `coord(node, dof)` is the system coordinate of a node's DOF and
/// `probes` the nonlinear elements (on system coordinates). Extends `record`.
pub(crate) fn sources(
    specs: &[SignalSpec],
    coord: &dyn Fn(usize, Dof) -> Result<usize>,
    node_label: &dyn Fn(usize) -> String,
    probes: &[Box<dyn NonlinearElement>],
    record: &mut Vec<usize>,
) -> Result<Vec<Source>> {
    let mut out = vec![];
    for s in specs {
        match *s {
            SignalSpec::Dof { node, dof } => {
                let c = coord(node, dof).map_err(|e| {
                    Error::Argument(format!("transient: channel {node}:{}: {e}", dof.name()))
                })?;
                let unit = match dof {
                    Dof::X | Dof::Y | Dof::Z => "m",
                    _ => "rad",
                };
                out.push(Source::Column {
                    col: column_of(record, c),
                    label: format!("{} {}", node_label(node), dof.name()),
                    unit,
                });
            }
            SignalSpec::Forces => {
                if probes.is_empty() {
                    return Err(Error::Argument(
                        "transient: --forces: the model has no nonlinear elements ([[sfd]], \
                         [[rub]], [[ball_bearing]], [[cubic_spring]], [[blade_rub]])"
                            .into(),
                    ));
                }
                for (el, e) in probes.iter().enumerate() {
                    let cols = e.dofs().iter().map(|&c| column_of(record, c)).collect();
                    out.push(Source::Element { el, cols });
                }
            }
        }
    }
    Ok(out)
}

/// Evaluates the sources over the recorded result `r` of a run with speed profile `speed`
/// and rotor angle `angle0` at its start.
pub(crate) fn evaluate(
    sources: &[Source],
    probes: &[Box<dyn NonlinearElement>],
    r: &TransientResult,
    speed: &SpeedProfile,
    angle0: f64,
) -> Vec<Signal> {
    let mut out = vec![];
    for s in sources {
        match s {
            Source::Column { col, label, unit } => out.push(Signal {
                label: label.clone(),
                unit: unit.to_string(),
                values: r.q_column(*col),
            }),
            Source::Element { el, cols } => {
                let e = &probes[*el];
                let first = out.len();
                let (mut q, mut v) = (vec![0.0; cols.len()], vec![0.0; cols.len()]);
                for k in 0..r.len() {
                    let (qr, vr) = (r.q_row(k), r.v_row(k));
                    for (i, &c) in cols.iter().enumerate() {
                        q[i] = qr[c];
                        v[i] = vr[c];
                    }
                    let t = r.times[k];
                    let ch = e.force_channels(&NlInput {
                        t,
                        angle: angle0 + speed.angle(t),
                        speed: speed.speed(t),
                        q: &q,
                        v: &v,
                    });
                    if k == 0 {
                        for (name, unit, _) in &ch {
                            out.push(Signal {
                                label: format!("{} {name}", e.label()),
                                unit: unit.to_string(),
                                values: Vec::with_capacity(r.len()),
                            });
                        }
                    }
                    for (j, (_, _, val)) in ch.into_iter().enumerate() {
                        if let Some(sig) = out.get_mut(first + j) {
                            sig.values.push(val);
                        }
                    }
                }
            }
        }
    }
    out
}

/// Steady-window statistics of a scalar channel.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SignalSummary {
    /// Name.
    pub label: String,
    /// Unit of the values.
    pub unit: String,
    /// Mean.
    pub mean: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Largest magnitude |value| (the peak force a support must carry).
    pub peak_abs: f64,
    /// Half the peak-to-peak excursion about the mean (zero-to-peak).
    pub amplitude_0pk: f64,
    /// RMS of the values.
    pub rms: f64,
    /// RMS about the mean.
    pub rms_ac: f64,
    /// Largest spectral lines (frequency Hz, order, zero-to-peak amplitude), mean removed.
    pub dominant: Vec<SignalLine>,
}

/// A spectral line of a scalar channel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SignalLine {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Frequency over the mean running speed.
    pub order: f64,
    /// Zero-to-peak amplitude, units of the channel.
    pub amplitude_0pk: f64,
}

/// Statistics and spectrum of `values` (the steady window) sampled every `dt`.
pub(crate) fn summary(
    sig: &Signal,
    values: &[f64],
    dt: f64,
    mean_speed: f64,
    max_peaks: usize,
    threshold: f64,
) -> Result<(SignalSummary, crate::analysis::signal::Spectrum)> {
    use crate::analysis::signal::{peaks, spectrum, Window};
    let n = values.len().max(1) as f64;
    let mean = values.iter().sum::<f64>() / n;
    let min = values.iter().cloned().fold(f64::INFINITY, f64::min);
    let max = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let rms = (values.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    let rms_ac = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
    let s = spectrum(values, dt, Window::Hann)?;
    let f_run = mean_speed / (2.0 * std::f64::consts::PI);
    let dominant = peaks(&s, max_peaks, threshold)
        .into_iter()
        .map(|p| SignalLine {
            frequency_hz: p.frequency_hz,
            order: if f_run > 0.0 {
                p.frequency_hz / f_run
            } else {
                f64::NAN
            },
            amplitude_0pk: p.amplitude_0pk,
        })
        .collect();
    Ok((
        SignalSummary {
            label: sig.label.clone(),
            unit: sig.unit.clone(),
            mean,
            min,
            max,
            peak_abs: min.abs().max(max.abs()),
            amplitude_0pk: 0.5 * (max - min),
            rms,
            rms_ac,
            dominant,
        },
        s,
    ))
}
