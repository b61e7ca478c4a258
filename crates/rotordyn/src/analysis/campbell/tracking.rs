//! Mode tracking of the Campbell diagram: best-first MAC matching between neighbouring
//! speeds, with the step halved where a track's MAC is ambiguous (a veering: two modes
//! exchange their shapes over a short speed interval), and the summary of each track.

use faer::c64;

use super::sweep::{Sweep, Tuning};
use super::types::{BladeTrack, Track};
use crate::analysis::modal::{Frame, Mode};
use crate::error::{Error, Result};

/// Modes closer than this relative frequency are one (near-)degenerate group: their
/// eigenvectors are any basis of a common subspace (the standstill pairs, the
/// uncoupled x/y pairs of a rotor without gyroscopics), so they are compared as a subspace.
const DEGENERATE: f64 = 1e-5;

/// How ambiguous steps are handled.
pub(super) struct Subdivide {
    /// Compare degenerate groups as subspaces and check the confidence against `threshold`.
    pub subspace: bool,
    /// MAC below which a step is ambiguous.
    pub threshold: f64,
    /// Most halvings of one step.
    pub max: usize,
}

/// Tracked modes: per track, the mode at each speed of the grid.
pub(super) struct Tracked {
    /// Per track, one mode per speed.
    pub modes: Vec<Vec<Mode>>,
    /// Per track, the lowest MAC between consecutive (sub)speeds.
    pub min_mac: Vec<f64>,
    /// Extra speeds solved.
    pub inserted: Vec<f64>,
    /// Steps left ambiguous after the last halving: (speed, MAC).
    pub unresolved: Vec<(f64, f64)>,
}

/// Follows the lowest `nt` modes of `flex[0]` along the grid.
pub(super) fn track(
    sweep: &dyn Sweep,
    speeds: &[f64],
    flex: &[Vec<Mode>],
    nt: usize,
    sub: &Subdivide,
) -> Result<Tracked> {
    let mut out = Tracked {
        modes: (0..nt).map(|t| vec![flex[0][t].clone()]).collect(),
        min_mac: vec![1.0; nt],
        inserted: vec![],
        unresolved: vec![],
    };
    let mut cur: Vec<Mode> = flex[0][..nt].to_vec();
    for s in 1..speeds.len() {
        let step = (speeds[s - 1], speeds[s]);
        let a = follow(sweep, sub, &cur, step, &flex[s], 0, &mut out)?;
        for (t, &(c, m)) in a.iter().enumerate() {
            out.min_mac[t] = out.min_mac[t].min(m);
            cur[t] = flex[s][c].clone();
            out.modes[t].push(cur[t].clone());
        }
    }
    Ok(out)
}

/// Matches the track modes `prev` at speed `lo` to the candidates `cands` at `hi`, halving the
/// step while a track is ambiguous. Returns (candidate, lowest MAC on the way) per track.
fn follow(
    sweep: &dyn Sweep,
    sub: &Subdivide,
    prev: &[Mode],
    (lo, hi): (f64, f64),
    cands: &[Mode],
    depth: usize,
    out: &mut Tracked,
) -> Result<Vec<(usize, f64)>> {
    let a = assign(sweep.tuning(), prev, cands);
    if let Some(t) = a.iter().position(|x| x.0 == usize::MAX) {
        return Err(Error::Numerical(format!(
            "campbell: mode track {t} lost at {hi:.3} rad/s"
        )));
    }
    if !sub.subspace {
        return Ok(a);
    }
    let conf: Vec<f64> = a
        .iter()
        .enumerate()
        .map(|(t, &(c, m))| confidence(prev, cands, t, c, m))
        .collect();
    let plain = || a.iter().zip(&conf).map(|(x, &c)| (x.0, c)).collect();
    let worst = conf.iter().cloned().fold(1.0f64, f64::min);
    let mid = 0.5 * (lo + hi);
    if worst >= sub.threshold || mid <= lo || mid >= hi {
        return Ok(plain());
    }
    if depth >= sub.max {
        out.unresolved.push((hi, worst));
        return Ok(plain());
    }
    let mid_modes = sweep.flexible(mid)?;
    if mid_modes.len() < prev.len() {
        return Ok(plain());
    }
    out.inserted.push(mid);
    let am = follow(sweep, sub, prev, (lo, mid), &mid_modes, depth + 1, out)?;
    let at_mid: Vec<Mode> = am.iter().map(|&(c, _)| mid_modes[c].clone()).collect();
    let ah = follow(sweep, sub, &at_mid, (mid, hi), cands, depth + 1, out)?;
    Ok(am
        .iter()
        .zip(&ah)
        .map(|(&(_, m1), &(c, m2))| (c, m1.min(m2)))
        .collect())
}

/// Assigns candidates to tracks by descending MAC, ties broken by frequency closeness (with
/// frames: in the frame of the previous mode) and, where the form asks, by equal labels.
fn assign(tune: &Tuning, prev: &[Mode], cands: &[Mode]) -> Vec<(usize, f64)> {
    let mut pairs: Vec<(f64, f64, usize, usize)> = Vec::with_capacity(prev.len() * cands.len());
    for (t, p) in prev.iter().enumerate() {
        let fp = if tune.frames {
            p.damped_frequency_rad_s
        } else {
            p.natural_frequency_rad_s
        };
        for (c, q) in cands.iter().enumerate() {
            let m = if p.tracking_shape().len() == q.tracking_shape().len() {
                mac(p.tracking_shape(), q.tracking_shape())
            } else {
                0.0
            };
            // Compared in the same frame: a coupled mode whose dominant coordinates change
            // is not penalised by the Ω between its frames.
            let fq = if tune.frames {
                q.frequency_or_own(p.frame()).0
            } else {
                q.natural_frequency_rad_s
            };
            let df = (fp - fq).abs() / fp.max(1e-12);
            let mut score = m - tune.frequency_weight * df.min(1.0);
            if tune.label_weight != 0.0 {
                // Same labels help when MAC is ambiguous (degenerate pairs).
                let same = p.kind == q.kind && p.nodal_diameter() == q.nodal_diameter();
                score += tune.label_weight * (same as u8 as f64);
            }
            pairs.push((score, m, t, c));
        }
    }
    greedy_assign(pairs, prev.len(), cands.len())
}

/// Modal assurance criterion of two complex shapes.
pub fn mac(a: &[c64], b: &[c64]) -> f64 {
    let mut ab = c64::new(0.0, 0.0);
    let (mut aa, mut bb) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += x.conj() * y;
        aa += x.norm_sqr();
        bb += y.norm_sqr();
    }
    if aa == 0.0 || bb == 0.0 {
        return 0.0;
    }
    ab.norm_sqr() / (aa * bb)
}

/// Best-first matching of tracks to candidates from scored pairs (score, MAC, track,
/// candidate): each track gets (candidate, MAC), or `usize::MAX` when none is left.
pub(crate) fn greedy_assign(
    mut pairs: Vec<(f64, f64, usize, usize)>,
    n_tracks: usize,
    n_cands: usize,
) -> Vec<(usize, f64)> {
    pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out = vec![(usize::MAX, 0.0); n_tracks];
    let mut used = vec![false; n_cands];
    for (_, m, t, c) in pairs {
        if out[t].0 == usize::MAX && !used[c] {
            out[t] = (c, m);
            used[c] = true;
        }
    }
    out
}

/// MAC of track `t` with its candidate `c`, the (near-)degenerate groups on either side
/// compared as subspaces.
fn confidence(prev: &[Mode], cands: &[Mode], t: usize, c: usize, m: f64) -> f64 {
    if m >= 0.999 {
        return m;
    }
    let (p, q) = (prev[t].tracking_shape(), cands[c].tracking_shape());
    m.max(subspace_mac(q, &group(prev, t)))
        .max(subspace_mac(p, &group(cands, c)))
}

/// Shapes of the modes of `set` within [`DEGENERATE`] of the frequency of mode `i`.
fn group(set: &[Mode], i: usize) -> Vec<&[c64]> {
    let f = set[i].natural_frequency_rad_s;
    set.iter()
        .filter(|x| (x.natural_frequency_rad_s - f).abs() <= DEGENERATE * f)
        .map(|x| x.tracking_shape())
        .collect()
}

/// ‖P x‖² / ‖x‖² for the orthogonal projector P onto the span of `basis`.
pub(crate) fn subspace_mac(x: &[c64], basis: &[&[c64]]) -> f64 {
    let xx: f64 = x.iter().map(|v| v.norm_sqr()).sum();
    if xx == 0.0 {
        return 0.0;
    }
    let mut q: Vec<Vec<c64>> = Vec::with_capacity(basis.len());
    for b in basis {
        if b.len() != x.len() {
            continue;
        }
        let mut v = b.to_vec();
        let n0: f64 = v.iter().map(|a| a.norm_sqr()).sum::<f64>().sqrt();
        // Modified Gram–Schmidt, twice for orthogonality to round-off.
        for _ in 0..2 {
            for u in &q {
                let d: c64 = u.iter().zip(&v).map(|(a, b)| a.conj() * b).sum();
                v.iter_mut().zip(u).for_each(|(a, b)| *a -= d * b);
            }
        }
        let n: f64 = v.iter().map(|a| a.norm_sqr()).sum::<f64>().sqrt();
        if n > 1e-8 * n0 {
            v.iter_mut().for_each(|a| *a /= n);
            q.push(v);
        }
    }
    let p: f64 = q
        .iter()
        .map(|u| {
            u.iter()
                .zip(x)
                .map(|(a, b)| a.conj() * b)
                .sum::<c64>()
                .norm_sqr()
        })
        .sum();
    (p / xx).min(1.0)
}

/// The most frequent item (the first of a tie), or `fallback` for none.
pub(crate) fn majority<T: Copy + PartialEq>(items: impl Iterator<Item = T>, fallback: T) -> T {
    let v: Vec<T> = items.collect();
    let mut best = (fallback, 0);
    for &x in &v {
        let c = v.iter().filter(|&&y| y == x).count();
        if c > best.1 {
            best = (x, c);
        }
    }
    best.0
}

/// The track of modes `ms` (one per speed); with frames, in the frame most of them are
/// measured in, with the blade view.
pub(super) fn summarize(tune: &Tuning, speeds: &[f64], ms: &[Mode], min_mac: f64) -> Track {
    let moving = speeds
        .iter()
        .zip(ms)
        .filter(|(s, _)| **s != 0.0)
        .map(|(_, m)| m.whirl);
    let mut track = Track {
        kind: majority(ms.iter().map(|m| m.kind), ms[0].kind),
        whirl: majority(moving, ms[0].whirl),
        natural_frequency_rad_s: ms.iter().map(|m| m.natural_frequency_rad_s).collect(),
        damped_frequency_rad_s: ms.iter().map(|m| m.damped_frequency_rad_s).collect(),
        log_dec: ms.iter().map(|m| m.log_dec).collect(),
        whirl_at: ms.iter().map(|m| m.whirl).collect(),
        min_mac: (min_mac * 1e6).round() / 1e6,
        blades: None,
    };
    if !tune.frames {
        return track;
    }
    let frame = majority(ms.iter().map(|m| m.frame()), ms[0].frame());
    let at: Vec<(f64, Frame)> = ms.iter().map(|m| m.frequency_or_own(frame)).collect();
    track.damped_frequency_rad_s = at.iter().map(|a| a.0).collect();
    track.natural_frequency_rad_s = ms
        .iter()
        .zip(&at)
        .map(|(m, a)| m.eigenvalue_re.hypot(a.0))
        .collect();
    track.log_dec = ms
        .iter()
        .zip(&at)
        .map(|(m, a)| log_dec(m.eigenvalue_re, a.0))
        .collect();
    track.blades = Some(BladeTrack {
        nodal_diameter: majority(ms.iter().map(|m| m.nodal_diameter()), None),
        couples_with: majority(ms.iter().map(|m| m.couples_with()), None),
        frame,
        frame_at: at.iter().map(|a| a.1).collect(),
        inertial_frequency_rad_s: ms.iter().map(|m| m.frequency_in(Frame::Inertial)).collect(),
        rotating_frequency_rad_s: ms.iter().map(|m| m.frequency_in(Frame::Rotating)).collect(),
        kind_at: ms.iter().map(|m| m.kind).collect(),
        nodal_diameter_at: ms.iter().map(|m| m.nodal_diameter()).collect(),
        blade_energy_fraction: ms.iter().map(|m| m.blade_energy_fraction()).collect(),
    });
    track
}

/// Logarithmic decrement 2π(−Re λ)/ω per cycle of frequency `w` (0 for w ≤ 0).
pub(super) fn log_dec(re: f64, w: f64) -> f64 {
    if w > 0.0 {
        -std::f64::consts::TAU * re / w
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subspace_mac_of_a_combination_is_one_and_of_an_orthogonal_vector_zero() {
        let a = [c64::new(1.0, 0.0), c64::new(0.0, 0.0), c64::new(0.0, 1.0)];
        let b = [c64::new(0.0, 0.0), c64::new(2.0, -1.0), c64::new(0.0, 0.0)];
        let x: Vec<c64> = a
            .iter()
            .zip(&b)
            .map(|(p, q)| p * c64::new(0.3, 0.7) + q * c64::new(-1.1, 0.2))
            .collect();
        let s = subspace_mac(&x, &[&a, &b]);
        // Exact in exact arithmetic: round-off only.
        assert!((s - 1.0).abs() < 1e-14, "{s}");
        // Orthogonal to both.
        let y = [c64::new(0.0, 1.0), c64::new(0.0, 0.0), c64::new(1.0, 0.0)];
        assert!(subspace_mac(&y, &[&a, &b]) < 1e-28 + 1e-15);
        // One vector: the plain MAC.
        assert!((subspace_mac(&x, &[&a]) - mac(&a, &x)).abs() < 1e-14);
    }
}
