//! Parsers of the compound command-line values shared by the subcommands (unbalances,
//! node DOFs, harmonic forces), each error naming the option, the value and what is allowed.

use anyhow::{bail, Context, Result};
use rotordyn::analysis::unbalance::Unbalance;
use rotordyn::assembly::Dof;
use rotordyn::integrate::HarmonicForce;

/// A finite number `text`, part `what` of option `arg` given as `whole`.
pub fn number(text: &str, arg: &str, whole: &str, what: &str) -> Result<f64> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => bail!("{arg} '{whole}': {what} '{text}' is not a finite number"),
    }
}

/// A node number `text` of option `arg` given as `whole`.
pub fn node(text: &str, arg: &str, whole: &str) -> Result<usize> {
    text.trim().parse().ok().with_context(|| {
        format!("{arg} '{whole}': NODE '{text}' is not a node number (0, 1, 2, …)")
    })
}

/// Parses `--unbalance NODE:MAGNITUDE_KGM[:PHASE_DEG]`.
pub fn parse_unbalance(text: &str) -> Result<Unbalance> {
    let p: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&p.len()) {
        bail!("--unbalance '{text}': expected NODE:MAGNITUDE_KGM[:PHASE_DEG], e.g. 2:1e-4:0");
    }
    let magnitude_kg_m = number(p[1], "--unbalance", text, "MAGNITUDE_KGM")?;
    if magnitude_kg_m < 0.0 {
        bail!("--unbalance '{text}': MAGNITUDE_KGM must be ≥ 0 (kg·m)");
    }
    Ok(Unbalance {
        node: node(p[0], "--unbalance", text)?,
        magnitude_kg_m,
        phase_deg: match p.get(2) {
            Some(s) => number(s, "--unbalance", text, "PHASE_DEG")?,
            None => 0.0,
        },
    })
}

/// A DOF name x, y, z, rx, ry or rz of option `arg` given as `whole`.
fn dof(text: &str, arg: &str, whole: &str) -> Result<Dof> {
    let d = text.trim().to_ascii_lowercase();
    Dof::ALL
        .into_iter()
        .find(|x| x.name() == d)
        .with_context(|| format!("{arg} '{whole}': DOF '{d}' is not one of x, y, z, rx, ry, rz"))
}

/// Parses `NODE:DOF` of option `arg`.
pub fn parse_node_dof(text: &str, arg: &str) -> Result<(usize, Dof)> {
    let Some((n, d)) = text.split_once(':') else {
        bail!("{arg} '{text}': expected NODE:DOF with DOF one of x, y, z, rx, ry, rz, e.g. 2:x");
    };
    Ok((node(n, arg, text)?, dof(d, arg, text)?))
}

/// Parses `--force NODE:DOF:AMPLITUDE:FREQUENCY[:PHASE_DEG]`: F = A cos(ω t + φ), A in N
/// (N·m on rx, ry, rz) 0-peak, ω with a unit (`25hz`, `157rad/s`, `1500rpm`).
pub fn parse_harmonic(text: &str) -> Result<HarmonicForce> {
    const ARG: &str = "--force";
    let p: Vec<&str> = text.split(':').collect();
    if !(4..=5).contains(&p.len()) {
        bail!(
            "{ARG} '{text}': expected NODE:DOF:AMPLITUDE:FREQUENCY[:PHASE_DEG], e.g. 3:y:100:25hz:0"
        );
    }
    let f = p[3].trim().to_ascii_lowercase();
    if !["hz", "rad/s", "rpm"].iter().any(|u| f.ends_with(u)) {
        bail!(
            "{ARG} '{text}': FREQUENCY '{}' needs a unit: hz, rad/s or rpm (e.g. 25hz)",
            p[3]
        );
    }
    let frequency_rad_s = rotordyn::units::parse_speed(&f)
        .with_context(|| format!("{ARG} '{text}': FREQUENCY '{}'", p[3]))?;
    Ok(HarmonicForce {
        node: node(p[0], ARG, text)?,
        dof: dof(p[1], ARG, text)?,
        amplitude: number(p[2], ARG, text, "AMPLITUDE")?,
        frequency_rad_s,
        phase_deg: match p.get(4) {
            Some(s) => number(s, ARG, text, "PHASE_DEG")?,
            None => 0.0,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_forces_parse_with_units_and_reject_bare_frequencies() {
        let h = parse_harmonic("3:Y:100:25hz:30").unwrap();
        assert_eq!(
            (h.node, h.dof, h.amplitude, h.phase_deg),
            (3, Dof::Y, 100.0, 30.0)
        );
        assert!((h.frequency_rad_s - 50.0 * std::f64::consts::PI).abs() < 1e-12);
        let h = parse_harmonic("0:rz:2.5:1500rpm").unwrap();
        assert!((h.frequency_rad_s - 50.0 * std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(h.phase_deg, 0.0);
        for (bad, needle) in [
            ("3:y:100:25", "needs a unit"),
            ("3:q:100:25hz", "DOF 'q'"),
            ("a:y:100:25hz", "NODE 'a'"),
            ("3:y:nan:25hz", "AMPLITUDE"),
            ("3:y:100", "expected NODE:DOF"),
            ("3:y:100:-5hz", "FREQUENCY"),
        ] {
            let e = format!("{:#}", parse_harmonic(bad).unwrap_err());
            assert!(e.contains(needle), "{bad}: {e}");
        }
    }
}
