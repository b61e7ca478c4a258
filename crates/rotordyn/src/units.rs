//! Speeds and speed ranges with units, as users type them (`4000rpm`, `418.9rad/s`, `66.7hz`).

use crate::error::{Error, Result};

/// Unit of a rotational speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpeedUnit {
    /// Revolutions per minute (the default for bare numbers).
    Rpm,
    /// Radians per second (SI).
    RadPerSec,
    /// Hertz (revolutions per second).
    Hz,
}

impl SpeedUnit {
    /// Factor that converts a value in this unit to rad/s.
    pub fn to_rad_s(self) -> f64 {
        match self {
            SpeedUnit::Rpm => std::f64::consts::PI / 30.0,
            SpeedUnit::RadPerSec => 1.0,
            SpeedUnit::Hz => 2.0 * std::f64::consts::PI,
        }
    }
}

/// rad/s → rpm.
pub fn rad_s_to_rpm(w: f64) -> f64 {
    w * 30.0 / std::f64::consts::PI
}

/// rpm → rad/s.
pub fn rpm_to_rad_s(n: f64) -> f64 {
    n * std::f64::consts::PI / 30.0
}

/// Splits `"4000rpm"` into the number and its unit, if any.
fn split_unit(text: &str) -> Result<(f64, Option<SpeedUnit>)> {
    let t = text.trim();
    let lower = t.to_ascii_lowercase();
    let (num, unit) = if let Some(n) = lower.strip_suffix("rpm") {
        (n, Some(SpeedUnit::Rpm))
    } else if let Some(n) = lower.strip_suffix("rad/s") {
        (n, Some(SpeedUnit::RadPerSec))
    } else if let Some(n) = lower.strip_suffix("hz") {
        (n, Some(SpeedUnit::Hz))
    } else {
        (lower.as_str(), None)
    };
    let value: f64 = num.trim().parse().map_err(|_| {
        Error::Argument(format!(
            "speed '{text}': expected a number with an optional unit rpm, rad/s or hz (e.g. 4000rpm, 418.9rad/s, 66.7hz)"
        ))
    })?;
    if !value.is_finite() || value < 0.0 {
        return Err(Error::Argument(format!(
            "speed '{text}': must be finite and not negative"
        )));
    }
    Ok((value, unit))
}

/// Highest speed accepted anywhere, rad/s (≈ 9.5 million rpm: ten times the fastest
/// turbomachines; beyond it the speed-squared terms leave the range of the solvers).
pub const MAX_SPEED_RAD_S: f64 = 1e6;
/// Lowest non-zero speed accepted, rad/s (one revolution in about 72 days): smaller
/// speeds make run lengths in revolutions and sample spacings overflow.
pub const MIN_SPEED_RAD_S: f64 = 1e-6;
/// Most points of a speed range (a range is one eigen-solution or solve per point).
pub const MAX_RANGE_COUNT: usize = 100_000;

/// Checks a speed in rad/s read from `text` against the accepted bounds.
fn bounded(text: &str, w: f64) -> Result<f64> {
    if w > MAX_SPEED_RAD_S {
        return Err(Error::Argument(format!(
            "speed '{text}' = {w:.4e} rad/s: above the highest accepted speed {MAX_SPEED_RAD_S:e} rad/s ({:.3e} rpm)",
            rad_s_to_rpm(MAX_SPEED_RAD_S)
        )));
    }
    if w > 0.0 && w < MIN_SPEED_RAD_S {
        return Err(Error::Argument(format!(
            "speed '{text}' = {w:.4e} rad/s: give 0 or at least {MIN_SPEED_RAD_S:e} rad/s"
        )));
    }
    Ok(w)
}

/// Parses one speed; a bare number is rpm. Returns rad/s, 0 or within
/// [`MIN_SPEED_RAD_S`, `MAX_SPEED_RAD_S`].
pub fn parse_speed(text: &str) -> Result<f64> {
    let (v, u) = split_unit(text)?;
    bounded(text, v * u.unwrap_or(SpeedUnit::Rpm).to_rad_s())
}

/// Parses the two ends `FROM`, `TO` of a range or run-up: a unit on either end alone
/// applies to the other; bare ends are rpm. Returns (from, to) in rad/s, in any order.
pub fn parse_speed_ends(from: &str, to: &str) -> Result<(f64, f64)> {
    let (a, ua) = split_unit(from)?;
    let (b, ub) = split_unit(to)?;
    let unit_from = ua.or(ub).unwrap_or(SpeedUnit::Rpm);
    let unit_to = ub.or(ua).unwrap_or(SpeedUnit::Rpm);
    Ok((
        bounded(from, a * unit_from.to_rad_s())?,
        bounded(to, b * unit_to.to_rad_s())?,
    ))
}

/// Parses `FROM:TO:COUNT` (a unit on one end alone applies to the other too; COUNT at most
/// [`MAX_RANGE_COUNT`]). Returns rad/s values.
pub fn parse_speed_range(text: &str) -> Result<Vec<f64>> {
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(Error::Argument(format!(
            "speed range '{text}': expected FROM:TO:COUNT, e.g. 0:6000rpm:61"
        )));
    }
    let count: usize = parts[2].trim().parse().map_err(|_| {
        Error::Argument(format!(
            "speed range '{text}': COUNT '{}' must be a whole number ≥ 1",
            parts[2]
        ))
    })?;
    if count == 0 {
        return Err(Error::Argument(format!(
            "speed range '{text}': COUNT must be ≥ 1"
        )));
    }
    if count > MAX_RANGE_COUNT {
        return Err(Error::Argument(format!(
            "speed range '{text}': COUNT {count} is above the limit {MAX_RANGE_COUNT}"
        )));
    }
    let (a, b) = parse_speed_ends(parts[0], parts[1])?;
    if b < a {
        return Err(Error::Argument(format!(
            "speed range '{text}': TO must not be below FROM"
        )));
    }
    Ok(linspace(a, b, count))
}

/// `count` evenly spaced values from `a` to `b` inclusive.
pub fn linspace(a: f64, b: f64, count: usize) -> Vec<f64> {
    if count == 1 {
        return vec![a];
    }
    (0..count)
        .map(|i| a + (b - a) * i as f64 / (count - 1) as f64)
        .collect()
}

/// `count` logarithmically spaced values from `a` to `b` inclusive (both > 0).
pub fn logspace(a: f64, b: f64, count: usize) -> Vec<f64> {
    linspace(a.ln(), b.ln(), count)
        .into_iter()
        .map(f64::exp)
        .collect()
}

/// Units accepted for an unbalance (mass × eccentricity) and their value in kg·m.
pub const UNBALANCE_UNITS: [(&str, f64); 4] = [
    ("kgm", 1.0),
    ("gmm", 1e-6),
    ("gcm", 1e-5),
    // 1 oz = 28.349523125 g, 1 in = 25.4 mm (exact).
    ("ozin", 28.349523125e-3 * 25.4e-3),
];

/// Parses an unbalance magnitude: a number with an optional unit `kg·m` (the default),
/// `g·mm`, `g·cm` or `oz·in` (the dot may be `·`, `.`, `*` or absent). Returns kg·m.
pub fn parse_unbalance(text: &str) -> Result<f64> {
    let t = text.trim();
    let split = t
        .char_indices()
        .find(|&(i, c)| {
            c.is_ascii_alphabetic()
                && !((c == 'e' || c == 'E')
                    && t[i + 1..].starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+'))
        })
        .map_or(t.len(), |(i, _)| i);
    let (num, unit) = t.split_at(split);
    let v: f64 = num
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| {
            Error::Argument(format!(
            "'{}' is not a finite number (an unbalance in kg·m, or with a unit: g·mm, g·cm, oz·in)",
            if num.trim().is_empty() { t } else { num.trim() }
        ))
        })?;
    let key: String = unit
        .chars()
        .filter(|c| !matches!(c, '·' | '.' | '*' | ' ' | '⋅'))
        .collect::<String>()
        .to_ascii_lowercase();
    if key.is_empty() {
        return Ok(v);
    }
    UNBALANCE_UNITS
        .iter()
        .find(|(k, _)| *k == key)
        .map(|(_, f)| v * f)
        .ok_or_else(|| {
            Error::Argument(format!(
                "'{text}': unit '{unit}' is not one of kg·m, g·mm, g·cm, oz·in"
            ))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units() {
        assert!((parse_speed("4000rpm").unwrap() - 418.879_020_478_639).abs() < 1e-9);
        assert!((parse_speed("4000").unwrap() - 418.879_020_478_639).abs() < 1e-9);
        assert_eq!(parse_speed("418.9rad/s").unwrap(), 418.9);
        assert!((parse_speed("1Hz").unwrap() - 2.0 * std::f64::consts::PI).abs() < 1e-12);
        assert!(parse_speed("fast").is_err());
        assert!(parse_speed("-3rpm").is_err());
    }

    #[test]
    fn ranges() {
        let r = parse_speed_range("0rad/s:300rad/s:3").unwrap();
        assert_eq!(r, vec![0.0, 150.0, 300.0]);
        // A unit on TO alone applies to FROM.
        let r = parse_speed_range("10:20rad/s:2").unwrap();
        assert_eq!(r, vec![10.0, 20.0]);
        let r = parse_speed_range("0:6000rpm:61").unwrap();
        assert_eq!(r.len(), 61);
        assert!((r[60] - rpm_to_rad_s(6000.0)).abs() < 1e-9);
        assert!(parse_speed_range("0:10").is_err());
        assert!(parse_speed_range("0:10:0").is_err());
        assert!(parse_speed_range("10:0:5").is_err());
        // A unit on FROM alone applies to TO; units on both ends stay as written.
        assert_eq!(parse_speed_range("10rad/s:20:2").unwrap(), vec![10.0, 20.0]);
        let (f, t) = parse_speed_ends("600", "300rad/s").unwrap();
        assert!(
            (f - 600.0).abs() < 1e-12 && (t - 300.0).abs() < 1e-12,
            "{f} {t}"
        );
        let (f, t) = parse_speed_ends("100", "50hz").unwrap();
        assert!((f - 200.0 * std::f64::consts::PI).abs() < 1e-9, "{f} {t}");
        let (f, _) = parse_speed_ends("60rpm", "50hz").unwrap();
        assert!((f - 2.0 * std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn bounds_name_the_value_and_the_limit() {
        for (bad, needle) in [
            (
                "0:6000rpm:4294967296",
                "COUNT 4294967296 is above the limit",
            ),
            ("1e308:1e308:2", "above the highest accepted speed"),
            ("0:1e308:3", "above the highest accepted speed"),
            ("0:6000rpm:18446744073709551616", "whole number"),
        ] {
            let e = parse_speed_range(bad).unwrap_err().to_string();
            assert!(e.contains(needle), "{bad}: {e}");
        }
        let e = parse_speed("1e-300").unwrap_err().to_string();
        assert!(e.contains("at least 1e-6 rad/s"), "{e}");
        assert_eq!(parse_speed("0").unwrap(), 0.0);
        assert!(parse_speed("1e308").is_err());
        assert!(parse_speed_range(&format!("0:100:{MAX_RANGE_COUNT}")).is_ok());
    }

    #[test]
    fn unbalance_units() {
        assert_eq!(parse_unbalance("1e-4").unwrap(), 1e-4);
        assert_eq!(parse_unbalance("1e-4kg·m").unwrap(), 1e-4);
        assert!((parse_unbalance("100g·mm").unwrap() - 1e-4).abs() < 1e-18);
        assert!((parse_unbalance("10 g.cm").unwrap() - 1e-4).abs() < 1e-18);
        // 1 oz·in = 28.349523125 g × 25.4 mm = 720.077887375 g·mm.
        // Tolerance: a few ulps of the two exact factors multiplied in f64.
        assert!((parse_unbalance("1ozin").unwrap() / 720.077887375e-6 - 1.0).abs() < 1e-14);
        assert!((parse_unbalance("2.5E-1oz*in").unwrap() / 180.01947184375e-6 - 1.0).abs() < 1e-14);
        assert!(parse_unbalance("1 lb·ft")
            .unwrap_err()
            .to_string()
            .contains("oz·in"));
        assert!(parse_unbalance("abc").is_err());
    }
}
