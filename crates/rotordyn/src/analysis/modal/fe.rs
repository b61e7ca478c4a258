//! Modes of a finite-element rotor: eigenpairs from the shared [`EigenSolver`], kinds,
//! whirl, rigid-body modes and repeated pairs (also used by the bladed modal analysis).

use faer::{c64, Mat};

use super::types::{ModalOptions, ModalResult, Mode, ModeKind, Whirl};
use crate::analysis::solver::EigenSolver;
use crate::assembly::{Dof, DofGroup, DofMap, RotorSystem};
use crate::error::Result;

/// Kinetic-energy fractions of a shape in the lateral, torsion, axial and disk groups.
fn group_fractions(shape: &[c64], groups: &[DofGroup], mdiag: &[f64]) -> [f64; 4] {
    let mut e = [0.0; 4];
    for ((x, g), m) in shape.iter().zip(groups).zip(mdiag) {
        let v = m * x.norm_sqr();
        match g {
            DofGroup::Lateral => e[0] += v,
            DofGroup::Torsion => e[1] += v,
            DofGroup::Axial => e[2] += v,
            DofGroup::Disk => e[3] += v,
        }
    }
    let s: f64 = e.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    e.map(|v| v / s)
}

/// The harmonic with the most disk kinetic energy, when the disks hold ≥ 10 % of the total.
fn disk_harmonic(shape: &[c64], dofs: &DofMap, mdiag: &[f64], disk_fraction: f64) -> Option<usize> {
    if disk_fraction < 0.1 {
        return None;
    }
    dofs.dominant_flexible(|i| mdiag[i] * shape[i].norm_sqr())
        .map(|r| r.n)
}

/// Travelling direction of a disk wave: the cos and sin blocks' deflections W of harmonic
/// n ≥ 1 play the part of x and y (forward = travelling with the spin).
fn disk_wave(shape: &[c64], dofs: &DofMap, n: usize) -> Whirl {
    let (mut fwd, mut bwd) = (0.0, 0.0);
    for r in dofs.flexible.iter().filter(|r| r.n == n && n > 0) {
        let per = crate::model::flexible_disk::FlexibleDisk::fields(n).per_node();
        let half = r.len / 2;
        for k in (0..half).step_by(per) {
            let (a, b) = (shape[r.start + k], shape[r.start + half + k]);
            let w = a.norm_sqr() + b.norm_sqr();
            match node_whirl(a, b) {
                s if s > 0.0 => fwd += w,
                s if s < 0.0 => bwd += w,
                _ => {}
            }
        }
    }
    if fwd > 0.99 * (fwd + bwd) && fwd > 0.0 {
        Whirl::Forward
    } else if bwd > 0.99 * (fwd + bwd) && bwd > 0.0 {
        Whirl::Backward
    } else {
        Whirl::Mixed
    }
}

/// Kind of a shape from its energy fractions.
fn kind_of(f: [f64; 4]) -> ModeKind {
    let (i, v) = f
        .iter()
        .enumerate()
        .fold((0, -1.0), |a, (i, &v)| if v > a.1 { (i, v) } else { a });
    if v < 0.9 {
        return ModeKind::Coupled;
    }
    [
        ModeKind::Lateral,
        ModeKind::Torsional,
        ModeKind::Axial,
        ModeKind::Disk,
    ][i]
}

/// Whirl of one node from its complex x and y amplitudes: +1 forward, −1 backward, 0 planar.
pub fn node_whirl(x: c64, y: c64) -> f64 {
    let a = x.norm_sqr() + y.norm_sqr();
    if a == 0.0 {
        return 0.0;
    }
    // Orbit x = Re(X e^{iωt}), y = Re(Y e^{iωt}) turns x→y (forward) when Im(X Ȳ) > 0.
    let s = 2.0 * (x * y.conj()).im / a;
    if s > 1e-6 {
        1.0
    } else if s < -1e-6 {
        -1.0
    } else {
        0.0
    }
}

/// Whirl of a mode from the nodes whose orbit exceeds 1 % of the largest.
pub fn whirl_of(shape: &[c64], dofs: &DofMap) -> Whirl {
    let pairs: Vec<(c64, c64)> = (0..dofs.n_nodes())
        .filter_map(|n| Some((shape[dofs.get(n, Dof::X)?], shape[dofs.get(n, Dof::Y)?])))
        .collect();
    let amax = pairs
        .iter()
        .map(|(x, y)| x.norm_sqr() + y.norm_sqr())
        .fold(0.0, f64::max);
    if amax == 0.0 {
        return Whirl::Mixed;
    }
    let (mut fwd, mut bwd) = (0, 0);
    for (x, y) in pairs {
        if x.norm_sqr() + y.norm_sqr() < 1e-4 * amax {
            continue;
        }
        let w = node_whirl(x, y);
        if w > 0.0 {
            fwd += 1;
        } else if w < 0.0 {
            bwd += 1;
        }
    }
    match (fwd, bwd) {
        (f, 0) if f > 0 => Whirl::Forward,
        (0, b) if b > 0 => Whirl::Backward,
        _ => Whirl::Mixed,
    }
}

/// Scales a shape so that its largest component is 1.
pub fn normalize_shape(shape: &mut [c64]) {
    let (mut imax, mut vmax) = (0, 0.0);
    for (i, x) in shape.iter().enumerate() {
        if x.norm() > vmax {
            vmax = x.norm();
            imax = i;
        }
    }
    if vmax > 0.0 {
        let s = shape[imax];
        for x in shape.iter_mut() {
            *x /= s;
        }
    }
}

/// Builds a [`Mode`] from an eigenpair.
pub fn make_mode(
    lambda: c64,
    mut shape: Vec<c64>,
    rigid: bool,
    dofs: &DofMap,
    groups: &[DofGroup],
    mdiag: &[f64],
) -> Mode {
    normalize_shape(&mut shape);
    let fractions = group_fractions(&shape, groups, mdiag);
    let kind = kind_of(fractions);
    let nodal_diameters = disk_harmonic(&shape, dofs, mdiag, fractions[3]);
    let whirl = match (kind, nodal_diameters) {
        (ModeKind::Disk, Some(n)) => disk_wave(&shape, dofs, n),
        (ModeKind::Lateral | ModeKind::Coupled | ModeKind::Blade, _) => whirl_of(&shape, dofs),
        _ => Whirl::None,
    };
    let (wn, wd, zeta, logdec) = if rigid {
        (0.0, 0.0, 0.0, 0.0)
    } else {
        let wn = lambda.norm();
        let zeta = -lambda.re / wn;
        (
            wn,
            lambda.im,
            zeta,
            -2.0 * std::f64::consts::PI * lambda.re / lambda.im,
        )
    };
    Mode {
        eigenvalue_re: if rigid { 0.0 } else { lambda.re },
        eigenvalue_im: if rigid { 0.0 } else { lambda.im },
        natural_frequency_rad_s: wn,
        damped_frequency_rad_s: wd,
        damping_ratio: zeta,
        log_dec: logdec,
        whirl,
        kind,
        rigid_body: rigid,
        nodal_diameters,
        blades: None,
        shape,
    }
}

/// A frequency scale of the system: √(max K_ii / M_ii).
pub fn frequency_scale(m: &Mat<f64>, k: &Mat<f64>) -> f64 {
    let n = m.nrows();
    let md: Vec<f64> = (0..n).map(|i| m[(i, i)]).collect();
    let kd: Vec<f64> = (0..n).map(|i| k[(i, i)]).collect();
    diagonal_frequency_scale(&md, &kd)
}

/// √(max K_ii / M_ii) from the diagonals, at least 1.
pub fn diagonal_frequency_scale(mdiag: &[f64], kdiag: &[f64]) -> f64 {
    mdiag
        .iter()
        .zip(kdiag)
        .filter(|(m, _)| **m > 0.0)
        .map(|(m, k)| (k.abs() / m).sqrt())
        .fold(0.0, f64::max)
        .max(1.0)
}

/// Modes at `speed` with a prepared [`EigenSolver`] (reused across a speed sweep).
pub fn modal_with(
    solver: &EigenSolver,
    sys: &RotorSystem,
    speed: f64,
    opts: &ModalOptions,
) -> Result<ModalResult> {
    let (mdiag, _) = sys.diagonals_at(speed);
    let n = sys.n();
    let eig = solver.solve(speed)?;
    // The rigid-mode threshold is relative to the rotor's own frequency scale (shaft, disks,
    // drives), not to the bearings': ROSS's "rigid" 1e20 N/m supports would raise it above
    // the lowest bending modes. Supported groups have no zero eigenvalue, and the groups
    // that do (free spin, free axial motion) hold no bearing stiffness to spoil them.
    let scale = {
        let md: Vec<f64> = (0..n).map(|i| sys.m0.at(i, i)).collect();
        let kd: Vec<f64> = (0..n).map(|i| sys.k0.at(i, i)).collect();
        diagonal_frequency_scale(&md, &kd)
    };
    let rigid_tol = 1e-6 * scale;
    let groups = sys.dofs.groups();
    let mut rigid = Vec::new();
    let mut osc = Vec::new();
    for (j, &lam) in eig.values.iter().enumerate() {
        if lam.norm() < rigid_tol {
            rigid.push(j);
        } else if lam.im > 1e-9 * scale {
            osc.push(j);
        }
    }
    let column = |j: usize| -> Vec<c64> { (0..n).map(|i| eig.vectors[(i, j)]).collect() };
    // A zero eigenvalue of the second-order system is double in the first-order form.
    rigid.sort_by(|&a, &b| eig.values[b].im.total_cmp(&eig.values[a].im));
    let n_rigid = rigid.len().div_ceil(2);
    let mut modes: Vec<Mode> = rigid[..n_rigid]
        .iter()
        .map(|&j| make_mode(eig.values[j], column(j), true, &sys.dofs, &groups, &mdiag))
        .collect();
    osc.sort_by(|&a, &b| eig.values[a].norm().total_cmp(&eig.values[b].norm()));
    if let Some(k) = opts.n_modes {
        osc.truncate(k);
    }
    modes.extend(
        osc.iter()
            .map(|&j| make_mode(eig.values[j], column(j), false, &sys.dofs, &groups, &mdiag)),
    );
    let xy: Vec<(usize, usize)> = (0..sys.dofs.n_nodes())
        .filter_map(|n| Some((sys.dofs.get(n, Dof::X)?, sys.dofs.get(n, Dof::Y)?)))
        .collect();
    resolve_repeated_pairs(&mut modes, speed, &xy);
    Ok(ModalResult {
        speed_rad_s: speed,
        bladed: None,
        modes,
    })
}

/// What [`resolve_repeated_pairs`] reads and sets of a mode (finite-element and bladed modes).
pub(crate) trait PairedMode {
    /// Eigenvalue λ.
    fn lambda(&self) -> c64;
    /// A rigid-body mode.
    fn rigid(&self) -> bool;
    /// Dominant motion.
    fn kind(&self) -> ModeKind;
    /// The shape, to recombine.
    fn shape_mut(&mut self) -> &mut Vec<c64>;
    /// Sets the whirl label.
    fn set_whirl(&mut self, w: Whirl);
}

impl PairedMode for Mode {
    fn lambda(&self) -> c64 {
        c64::new(self.eigenvalue_re, self.eigenvalue_im)
    }
    fn rigid(&self) -> bool {
        self.rigid_body
    }
    fn kind(&self) -> ModeKind {
        self.kind
    }
    fn shape_mut(&mut self) -> &mut Vec<c64> {
        &mut self.shape
    }
    fn set_whirl(&mut self, w: Whirl) {
        self.whirl = w;
    }
}

/// Relabels the exactly repeated pairs among consecutive `modes`: at standstill both carry
/// no whirl; at speed their shapes become the forward and the backward circular mode
/// (see [`super::whirl`]).
pub(crate) fn resolve_repeated_pairs<T: PairedMode>(
    modes: &mut [T],
    speed: f64,
    xy: &[(usize, usize)],
) {
    let mut i = 0;
    while i + 1 < modes.len() {
        let (la, ra, ka) = (modes[i].lambda(), modes[i].rigid(), modes[i].kind());
        let (lb, rb, kb) = (
            modes[i + 1].lambda(),
            modes[i + 1].rigid(),
            modes[i + 1].kind(),
        );
        let lateral = |k: ModeKind| !matches!(k, ModeKind::Torsional | ModeKind::Axial);
        if ra || rb || !lateral(ka) || !lateral(kb) || !crate::analysis::whirl::is_repeated(la, lb)
        {
            i += 1;
            continue;
        }
        if speed == 0.0 {
            modes[i].set_whirl(Whirl::None);
            modes[i + 1].set_whirl(Whirl::None);
        } else {
            let (head, tail) = modes.split_at_mut(i + 1);
            let (a, b) = (&mut head[i], &mut tail[0]);
            let (sa, sb) = (a.shape_mut().clone(), b.shape_mut().clone());
            if let Some((f, bw)) = crate::analysis::whirl::circular_combinations(&sa, &sb, xy) {
                let mut fwd = crate::analysis::whirl::combine(&sa, &sb, f);
                let mut bwd = crate::analysis::whirl::combine(&sa, &sb, bw);
                normalize_shape(&mut fwd);
                normalize_shape(&mut bwd);
                *a.shape_mut() = fwd;
                *b.shape_mut() = bwd;
                a.set_whirl(Whirl::Forward);
                b.set_whirl(Whirl::Backward);
            }
        }
        i += 2;
    }
}
