//! Mode tracking of the bladed Campbell diagram: best-first MAC matching of the full
//! eigenvectors between neighbouring speeds, with the step halved where a track's MAC is
//! ambiguous (a veering: two modes exchange their shapes over a short speed interval).

use faer::c64;

use super::{BladedCampbellOptions, Solve};
use crate::analysis::campbell::{greedy_assign, mac};
use crate::analysis::modal::Mode;
use crate::error::{Error, Result};

/// Modes closer than this relative frequency are one (near-)degenerate group: their
/// eigenvectors are any basis of a common subspace (the standstill pairs, the
/// uncoupled x/y pairs of a rotor without gyroscopics), so they are compared as a subspace.
const DEGENERATE: f64 = 1e-5;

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
    solve: &Solve<'_>,
    speeds: &[f64],
    flex: &[Vec<Mode>],
    nt: usize,
    opts: &BladedCampbellOptions,
) -> Result<Tracked> {
    let mut out = Tracked {
        modes: (0..nt).map(|t| vec![flex[0][t].clone()]).collect(),
        min_mac: vec![1.0; nt],
        inserted: vec![],
        unresolved: vec![],
    };
    let mut cur: Vec<Mode> = flex[0][..nt].to_vec();
    for s in 1..speeds.len() {
        let a = follow(
            solve,
            opts,
            &cur,
            (speeds[s - 1], speeds[s]),
            &flex[s],
            0,
            &mut out,
        )?;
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
    solve: &Solve<'_>,
    opts: &BladedCampbellOptions,
    prev: &[Mode],
    (lo, hi): (f64, f64),
    cands: &[Mode],
    depth: usize,
    out: &mut Tracked,
) -> Result<Vec<(usize, f64)>> {
    let a = assign(prev, cands);
    if let Some(t) = a.iter().position(|x| x.0 == usize::MAX) {
        return Err(Error::Numerical(format!(
            "bladed campbell: mode track {t} lost at {hi:.3} rad/s"
        )));
    }
    let conf: Vec<f64> = a
        .iter()
        .enumerate()
        .map(|(t, &(c, m))| confidence(prev, cands, t, c, m))
        .collect();
    let worst = conf.iter().cloned().fold(1.0f64, f64::min);
    let mid = 0.5 * (lo + hi);
    if worst >= opts.mac_threshold || mid <= lo || mid >= hi {
        return Ok(a.iter().zip(&conf).map(|(x, &c)| (x.0, c)).collect());
    }
    if depth >= opts.max_subdivisions {
        out.unresolved.push((hi, worst));
        return Ok(a.iter().zip(&conf).map(|(x, &c)| (x.0, c)).collect());
    }
    let mid_modes = solve.flexible(mid)?;
    if mid_modes.len() < prev.len() {
        return Ok(a.iter().zip(&conf).map(|(x, &c)| (x.0, c)).collect());
    }
    out.inserted.push(mid);
    let am = follow(solve, opts, prev, (lo, mid), &mid_modes, depth + 1, out)?;
    let at_mid: Vec<Mode> = am.iter().map(|&(c, _)| mid_modes[c].clone()).collect();
    let ah = follow(solve, opts, &at_mid, (mid, hi), cands, depth + 1, out)?;
    Ok(am
        .iter()
        .zip(&ah)
        .map(|(&(_, m1), &(c, m2))| (c, m1.min(m2)))
        .collect())
}

/// Assigns candidates to tracks by descending MAC, ties broken by frequency closeness in the
/// frame of the previous mode.
fn assign(prev: &[Mode], cands: &[Mode]) -> Vec<(usize, f64)> {
    let mut pairs: Vec<(f64, f64, usize, usize)> = Vec::with_capacity(prev.len() * cands.len());
    for (t, p) in prev.iter().enumerate() {
        let fp = p.damped_frequency_rad_s;
        for (c, q) in cands.iter().enumerate() {
            let m = if p.tracking_shape().len() == q.tracking_shape().len() {
                mac(p.tracking_shape(), q.tracking_shape())
            } else {
                0.0
            };
            // Compared in the same frame: a coupled mode whose dominant coordinates change
            // is not penalised by the Ω between its frames.
            let fq = q.frequency_or_own(p.frame()).0;
            let df = (fp - fq).abs() / fp.max(1e-12);
            // Same labels help when MAC is ambiguous (degenerate pairs).
            let same = (p.kind == q.kind && p.nodal_diameter() == q.nodal_diameter()) as u8 as f64;
            // Degenerate pairs at standstill leave MAC near 0.5: frequency closeness decides
            // between such candidates, and a jump to a far frequency is never preferred.
            pairs.push((m - 0.5 * df.min(1.0) + 0.02 * same, m, t, c));
        }
    }
    greedy_assign(pairs, prev.len(), cands.len())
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
