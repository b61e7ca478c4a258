//! `--profile`: a piecewise speed profile of ramps and holds, e.g.
//! `0:3000rpm@10s,hold@5s,3000:1000rpm@8s` (docs/transient.md).

use anyhow::{bail, Context, Result};
use rotordyn::integrate::{Piecewise, Segment, MAX_SEGMENTS};
use rotordyn::units;

use crate::parse::parse_seconds;

/// Parses `--profile SEG,SEG,…` with SEG one of `FROM:TO@TIME` (a ramp; a unit on one end
/// alone applies to the other, bare speeds are rpm), `TO@TIME` (a ramp from where the
/// previous segment ends; as the first segment, a hold at TO) or `hold@TIME` (the previous
/// end speed held). TIME as `--duration`: `10s`, `500ms` or bare seconds.
pub fn parse_profile(text: &str) -> Result<Piecewise> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() > MAX_SEGMENTS {
        bail!(
            "--profile '{text}': {} segments: at most {MAX_SEGMENTS}",
            parts.len()
        );
    }
    let mut segs: Vec<Segment> = Vec::with_capacity(parts.len());
    for (k, part) in parts.iter().enumerate() {
        let n = k + 1;
        let what = || format!("--profile segment {n} '{part}'");
        let Some((speeds, time)) = part.split_once('@') else {
            bail!(
                "{}: expected FROM:TO@TIME, TO@TIME or hold@TIME, e.g. 0:3000rpm@10s,hold@5s,3000:1000rpm@8s",
                what()
            );
        };
        let duration = parse_seconds(time, &what())?;
        let prev = segs.last().map(|s| s.to);
        let (from, to) = if speeds.trim().eq_ignore_ascii_case("hold") {
            let Some(p) = prev else {
                bail!("{}: 'hold' needs a segment before it to hold the speed of; start with FROM:TO@TIME or SPEED@TIME", what());
            };
            (p, p)
        } else if let Some((f, t)) = speeds.split_once(':') {
            units::parse_speed_ends(f, t).with_context(what)?
        } else {
            let to = units::parse_speed(speeds).with_context(what)?;
            (prev.unwrap_or(to), to)
        };
        if let Some(p) = prev {
            if (from - p).abs() > 1e-9 * p.abs().max(from.abs()) {
                bail!(
                    "{}: starts at {from:.6} rad/s ({:.3} rpm) but segment {k} ends at {p:.6} rad/s ({:.3} rpm): the speed must be continuous; start the segment at the previous end, or write TO@TIME",
                    what(),
                    units::rad_s_to_rpm(from),
                    units::rad_s_to_rpm(p)
                );
            }
        }
        // A segment that starts where the previous ended starts at exactly its speed.
        segs.push(Segment {
            from: prev.unwrap_or(from),
            to,
            duration,
        });
    }
    Ok(Piecewise::new(&segs).with_context(|| format!("--profile '{text}'"))?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramps_holds_and_units() {
        let p = parse_profile("0:3000rpm@10s,hold@5s,3000:1000rpm@8s").unwrap();
        let w = units::rpm_to_rad_s(3000.0);
        let s = p.segments();
        assert_eq!(s.len(), 3);
        assert_eq!((s[0].from, s[0].to, s[0].duration), (0.0, w, 10.0));
        assert_eq!((s[1].from, s[1].to, s[1].duration), (w, w, 5.0));
        assert_eq!(s[2].to, units::rpm_to_rad_s(1000.0));
        // A unit on FROM alone applies to TO, as on --run-up.
        let p = parse_profile("100rad/s:50@2s,20@1s").unwrap();
        assert_eq!((p.segments()[0].from, p.segments()[0].to), (100.0, 50.0));
        assert_eq!(p.segments()[1].to, units::rpm_to_rad_s(20.0));
        for bad in [
            "hold@1s",
            "0:100@0s",
            "0:100",
            "0:100@1s,200:300@1s",
            "0:x@1s",
        ] {
            assert!(parse_profile(bad).is_err(), "{bad}");
        }
    }
}
