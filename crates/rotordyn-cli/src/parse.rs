//! Parsers of the compound command-line values shared by the subcommands (unbalances,
//! node DOFs, harmonic forces), each error naming the option, the value and what is allowed.

use anyhow::{bail, Context, Result};
use rotordyn::analysis::hb::HbForce;
use rotordyn::assembly::Dof;
use rotordyn::error::show_number;
use rotordyn::model::loads::{HarmonicForce, Unbalance};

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

/// A whole number from `LO` to `HI` (a clap value parser: clap names the option and value).
pub fn count_in<const LO: usize, const HI: usize>(
    text: &str,
) -> std::result::Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (LO..=HI).contains(&n) => Ok(n),
        _ => Err(format!("must be a whole number from {LO} to {HI}")),
    }
}

/// Largest length accepted for a geometry option, m.
pub const MAX_LENGTH_M: f64 = 1e3;

/// A length in m, `0 < L ≤ MAX_LENGTH_M` (a clap value parser).
pub fn length_m(text: &str) -> std::result::Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v <= MAX_LENGTH_M => Ok(v),
        _ => Err(format!(
            "must be a length in m above 0 and at most {MAX_LENGTH_M}"
        )),
    }
}

/// A length in m, `0 ≤ L ≤ MAX_LENGTH_M` (a clap value parser).
pub fn length_or_zero_m(text: &str) -> std::result::Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v == 0.0 => Ok(0.0),
        _ => length_m(text).map_err(|_| format!("must be 0 or a length in m up to {MAX_LENGTH_M}")),
    }
}

/// A material property (modulus in Pa, density in kg/m³) from 1e-30 to 1e30 (a clap value
/// parser): the bounds of the model files, far outside any material, inside f64 products.
pub fn material(text: &str) -> std::result::Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && (1e-30..=1e30).contains(&v) => Ok(v),
        _ => Err("must be a number from 1e-30 to 1e30".into()),
    }
}

/// Most excitation orders of a Campbell diagram.
pub const MAX_ORDERS: usize = 32;
/// Highest excitation order.
pub const MAX_ORDER: f64 = 1000.0;

/// Checks `--orders`: each finite in (0, MAX_ORDER], no value repeated, at most MAX_ORDERS.
pub fn orders(orders: &[f64]) -> Result<Vec<f64>> {
    if orders.len() > MAX_ORDERS {
        bail!(
            "--orders: {} orders given; at most {MAX_ORDERS} are allowed",
            orders.len()
        );
    }
    for (i, o) in orders.iter().enumerate() {
        if !(o.is_finite() && *o > 0.0 && *o <= MAX_ORDER) {
            bail!(
                "--orders: {} is not an order in (0, {MAX_ORDER}]",
                show_number(*o)
            );
        }
        if orders[..i].contains(o) {
            bail!(
                "--orders: {} is given more than once; give each order once",
                show_number(*o)
            );
        }
    }
    Ok(orders.to_vec())
}

/// Largest unbalance magnitude accepted, kg·m (a 1000 kg rotor 1 m off its axis).
pub const MAX_UNBALANCE_KGM: f64 = 1e3;

/// Parses `--unbalance NODE:MAGNITUDE[:PHASE_DEG]` (magnitude in kg·m or with a unit).
pub fn parse_unbalance(text: &str) -> Result<Unbalance> {
    let p: Vec<&str> = text.split(':').collect();
    if !(2..=3).contains(&p.len()) {
        bail!(
            "--unbalance '{text}': expected NODE:MAGNITUDE[:PHASE_DEG], MAGNITUDE in kg·m or with \
             a unit (g·mm, g·cm, oz·in), e.g. 2:1e-4:0 or 2:100g·mm:0"
        );
    }
    let magnitude_kg_m = rotordyn::units::parse_unbalance(p[1])
        .map_err(|e| anyhow::anyhow!("--unbalance '{text}': MAGNITUDE {e}"))?;
    if !(0.0..=MAX_UNBALANCE_KGM).contains(&magnitude_kg_m) {
        bail!(
            "--unbalance '{text}': MAGNITUDE {} kg·m must be from 0 to {MAX_UNBALANCE_KGM} kg·m",
            show_number(magnitude_kg_m)
        );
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

/// Largest harmonic force amplitude, N (N·m).
pub const MAX_FORCE: f64 = 1e12;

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
    let amplitude = number(p[2], ARG, text, "AMPLITUDE")?;
    if amplitude.abs() > MAX_FORCE {
        bail!(
            "{ARG} '{text}': AMPLITUDE {} must be at most {MAX_FORCE:e} N in size",
            show_number(amplitude)
        );
    }
    Ok(HarmonicForce {
        node: node(p[0], ARG, text)?,
        dof: dof(p[1], ARG, text)?,
        amplitude,
        frequency_rad_s,
        phase_deg: match p.get(4) {
            Some(s) => number(s, ARG, text, "PHASE_DEG")?,
            None => 0.0,
        },
    })
}

/// Parses `--force NODE:DOF:AMPLITUDE[:ORDER[:PHASE_DEG]]` of `hb` and `sweep`: A cos(rΩt + φ)
/// at order r of the speed.
pub fn parse_order_force(text: &str) -> Result<HbForce> {
    const ARG: &str = "--force";
    let p: Vec<&str> = text.split(':').collect();
    if !(3..=5).contains(&p.len()) {
        bail!("{ARG} '{text}': expected NODE:DOF:AMPLITUDE[:ORDER[:PHASE_DEG]], e.g. 3:y:100:1:0");
    }
    let d = p[1].trim().to_ascii_lowercase();
    let dof = Dof::ALL
        .into_iter()
        .find(|x| x.name() == d)
        .with_context(|| format!("{ARG} '{text}': DOF '{d}' is not one of x, y, z, rx, ry, rz"))?;
    let order = match p.get(3) {
        Some(s) => number(s, ARG, text, "ORDER")?,
        None => 1.0,
    };
    if !(0.0..=1000.0).contains(&order) {
        bail!("{ARG} '{text}': ORDER must be 0 to 1000 (a multiple of the speed)");
    }
    let amplitude = number(p[2], ARG, text, "AMPLITUDE")?;
    if amplitude.abs() > MAX_FORCE {
        bail!(
            "{ARG} '{text}': AMPLITUDE {} must be at most {MAX_FORCE:e} N in size",
            show_number(amplitude)
        );
    }
    Ok(HbForce {
        node: node(p[0], ARG, text)?,
        dof,
        amplitude,
        order,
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
    fn counts_orders_and_magnitudes_are_bounded_with_the_limit_named() {
        assert_eq!(count_in::<2, 10>("5"), Ok(5));
        let e = count_in::<2, 10000>("18446744073709551615").unwrap_err();
        assert!(e.contains("from 2 to 10000"), "{e}");
        assert!(count_in::<1, 10>("0").is_err());
        assert!(length_m("1e308").unwrap_err().contains("at most 1000"));
        assert!(length_m("0").is_err() && length_or_zero_m("0").is_ok());
        assert!(material("1e-300").is_err() && material("7800").is_ok());
        let e = format!("{:#}", orders(&[1.0; 100]).unwrap_err());
        assert!(e.contains("100 orders given; at most 32"), "{e}");
        let e = format!("{:#}", orders(&[1.0, 2.0, 1.0]).unwrap_err());
        assert!(e.contains("1 is given more than once"), "{e}");
        assert_eq!(orders(&[1.0, 0.5]).unwrap(), vec![1.0, 0.5]);
        let e = format!("{:#}", parse_unbalance("4:1e308:0").unwrap_err());
        assert!(
            e.contains("MAGNITUDE 1e308 kg·m must be from 0 to 1000"),
            "{e}"
        );
        let u = parse_unbalance("4:100g·mm:30").unwrap();
        assert!((u.magnitude_kg_m - 1e-4).abs() < 1e-18 && u.phase_deg == 30.0);
        let e = format!("{:#}", parse_unbalance("4:1lb·ft").unwrap_err());
        assert!(e.contains("unit 'lb·ft' is not one of"), "{e}");
        let e = format!("{:#}", parse_harmonic("3:y:1e300:25hz").unwrap_err());
        assert!(e.contains("AMPLITUDE"), "{e}");
    }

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

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig { cases: 300, failure_persistence: None, ..Default::default() })]

        /// Arbitrary option values: Ok or a clean Err, never a panic.
        #[test]
        fn option_parsers_never_panic(s in "\\PC{0,40}") {
            let _ = parse_unbalance(&s);
            let _ = parse_harmonic(&s);
            let _ = parse_node_dof(&s, "--probe");
            let _ = count_in::<1, 100>(&s);
            let _ = length_m(&s);
            let _ = material(&s);
        }

        /// Colon-separated numbers in hostile ranges: the parsed values stay bounded.
        #[test]
        fn unbalances_stay_bounded(n in 0usize..5, m in proptest::prelude::any::<f64>(), p in proptest::prelude::any::<f64>()) {
            if let Ok(u) = parse_unbalance(&format!("{n}:{m}:{p}")) {
                proptest::prop_assert!((0.0..=MAX_UNBALANCE_KGM).contains(&u.magnitude_kg_m));
                proptest::prop_assert!(u.phase_deg.is_finite());
            }
        }
    }
}

/// Parses a duration in seconds: `2`, `2s`, `500ms`, `10us`.
pub fn parse_seconds(text: &str, arg: &str) -> Result<f64> {
    let t = text.trim().to_ascii_lowercase();
    let (num, scale) = if let Some(n) = t.strip_suffix("ms") {
        (n, 1e-3)
    } else if let Some(n) = t.strip_suffix("us") {
        (n, 1e-6)
    } else if let Some(n) = t.strip_suffix('s') {
        (n, 1.0)
    } else {
        (t.as_str(), 1.0)
    };
    match num.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v * scale),
        _ => bail!("{arg} '{text}': expected a positive time in seconds, e.g. 2s, 500ms or 1e-5"),
    }
}
