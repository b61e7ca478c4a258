//! The state of a run at one instant — positions and velocities of every coordinate, time
//! and rotor angle — as written at the end of every run (`final_state.json`) and read to
//! start a run from it (`rotordyn transient --initial FILE`). Format: docs/transient.md.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// The `format` tag of a state file.
pub const STATE_FORMAT: &str = "rotordyn-transient-state-1";

/// Largest |q| of a start state, m or rad: the integrators' blow-up limit.
pub const STATE_Q_LIMIT: f64 = 1.0;

/// Position and velocity of one coordinate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DofState {
    /// Name of the coordinate, e.g. `node 3 x` (as the time histories and messages name it).
    pub dof: String,
    /// Displacement, m (rotations: rad).
    pub q: f64,
    /// Velocity, m/s (rad/s).
    pub v: f64,
}

/// The state of every integrated coordinate at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunState {
    /// Always [`STATE_FORMAT`].
    pub format: String,
    /// Time of the state on the clock of the runs it continues, s (harmonic forces
    /// A cos(ωt + φ) continue in phase from it).
    pub time_s: f64,
    /// Rotor angle η, rad (unbalances and blade positions continue from it).
    pub angle_rad: f64,
    /// Rotor speed at that instant, rad/s (information: the new run's speed is its own).
    pub speed_rad_s: f64,
    /// Every coordinate of the integrated system, in its order.
    pub dofs: Vec<DofState>,
}

impl RunState {
    /// A state from the names, displacements and velocities of the coordinates.
    pub fn new(
        time_s: f64,
        angle_rad: f64,
        speed_rad_s: f64,
        names: &[String],
        q: &[f64],
        v: &[f64],
    ) -> RunState {
        RunState {
            format: STATE_FORMAT.into(),
            time_s,
            angle_rad,
            speed_rad_s,
            dofs: names
                .iter()
                .zip(q.iter().zip(v))
                .map(|(n, (&q, &v))| DofState {
                    dof: n.clone(),
                    q,
                    v,
                })
                .collect(),
        }
    }

    /// Reads a state file; `origin` names it in errors. The values are checked against a
    /// system by [`RunState::check`].
    pub fn read(path: &std::path::Path) -> Result<RunState> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        RunState::from_json(&text, &path.display().to_string())
    }

    /// Parses the JSON text of a state file named `origin` in errors.
    pub fn from_json(text: &str, origin: &str) -> Result<RunState> {
        let s: RunState = serde_json::from_str(text).map_err(|e| Error::Parse {
            path: origin.into(),
            message: format!(
                "not a transient state file ({e}); expected {{\"format\": \"{STATE_FORMAT}\", \
                 \"time_s\", \"angle_rad\", \"speed_rad_s\", \"dofs\": [{{\"dof\", \"q\", \"v\"}}, …]}} \
                 as a run writes it to final_state.json"
            ),
        })?;
        if s.format != STATE_FORMAT {
            return Err(Error::invalid(
                origin,
                "format",
                format!("'{}'", s.format),
                format!("'{STATE_FORMAT}'"),
            ));
        }
        for (field, v) in [
            ("time_s", s.time_s),
            ("angle_rad", s.angle_rad),
            ("speed_rad_s", s.speed_rad_s),
        ] {
            if !v.is_finite() {
                return Err(Error::invalid(origin, field, v, "a finite number"));
            }
        }
        Ok(s)
    }

    /// Checks the state against the coordinates `names` of the system it starts: the same
    /// number, the same names in the same order, finite values within the blow-up limit.
    pub fn check(&self, origin: &str, names: &[String]) -> Result<()> {
        if self.dofs.len() != names.len() {
            return Err(Error::invalid(
                origin,
                "dofs",
                format!("{} entries", self.dofs.len()),
                format!(
                    "{} entries, one per coordinate of this model ({} … {}): was the state \
                     written for another model or other [dofs] switches?",
                    names.len(),
                    names.first().map_or("", |s| s.as_str()),
                    names.last().map_or("", |s| s.as_str()),
                ),
            ));
        }
        for (i, (d, name)) in self.dofs.iter().zip(names).enumerate() {
            if &d.dof != name {
                return Err(Error::invalid(
                    origin,
                    format!("dofs[{i}].dof"),
                    format!("'{}'", d.dof),
                    format!(
                        "'{name}' (coordinate {i} of this model; the entries follow the \
                         model's coordinates in order)"
                    ),
                ));
            }
            if !(d.q.is_finite() && d.q.abs() <= STATE_Q_LIMIT) {
                return Err(Error::invalid(
                    origin,
                    format!("dofs[{i}].q ({name})"),
                    crate::error::show_number(d.q),
                    format!("a finite displacement within ±{STATE_Q_LIMIT} m (rad)"),
                ));
            }
            if !d.v.is_finite() {
                return Err(Error::invalid(
                    origin,
                    format!("dofs[{i}].v ({name})"),
                    crate::error::show_number(d.v),
                    "a finite velocity",
                ));
            }
        }
        Ok(())
    }

    /// Displacements in coordinate order.
    pub fn q(&self) -> Vec<f64> {
        self.dofs.iter().map(|d| d.q).collect()
    }

    /// Velocities in coordinate order.
    pub fn v(&self) -> Vec<f64> {
        self.dofs.iter().map(|d| d.v).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        vec!["node 0 x".into(), "node 0 y".into()]
    }

    #[test]
    fn round_trip_is_exact() {
        let s = RunState::new(
            0.1,
            2.5,
            300.0,
            &names(),
            &[1e-5 / 3.0, -2e-7],
            &[0.1, 7.0 / 3.0],
        );
        let back = RunState::from_json(&serde_json::to_string(&s).unwrap(), "s.json").unwrap();
        assert_eq!(back, s);
        back.check("s.json", &names()).unwrap();
    }

    #[test]
    fn errors_name_the_file_and_field() {
        let s = RunState::new(0.0, 0.0, 1.0, &names(), &[0.0, 2.0], &[0.0, 0.0]);
        let e = s.check("s.json", &names()).unwrap_err().to_string();
        assert!(
            e.contains("s.json") && e.contains("dofs[1].q (node 0 y)") && e.contains("±1"),
            "{e}"
        );
        let e = s.check("s.json", &names()[..1]).unwrap_err().to_string();
        assert!(
            e.contains("dofs = 2 entries") && e.contains("1 entries"),
            "{e}"
        );
        let e = RunState::from_json("{\"format\": 1}", "s.json")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("s.json") && e.contains("final_state.json"),
            "{e}"
        );
    }
}
