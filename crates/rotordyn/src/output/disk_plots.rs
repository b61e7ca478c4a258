//! Radial mode shapes of flexible disks: the out-of-plane deflection along the radius of the
//! disk harmonic a mode lives in.

use faer::c64;

use super::svg::{palette, Chart, Marker, Series, Stroke, Style};
use crate::assembly::{Dof, DofMap, FlexibleRange};
use crate::elements::flexible_disk::rigid_field;
use crate::model::flexible_disk::FlexibleDisk;
use crate::model::Model;

/// Field index of the out-of-plane deflection W in a disk harmonic block.
const W: usize = 0;

/// Out-of-plane deflection W(r) of one disk harmonic in `shape`: per block (cos, and sin for
/// n ≥ 1), the values at the radial nodes from the bore (moved by the shaft node's rigid
/// motion) to the rim.
pub fn radial_deflection(
    shape: &[c64],
    dofs: &DofMap,
    model: &Model,
    range: &FlexibleRange,
) -> Option<(Vec<f64>, Vec<Vec<c64>>)> {
    let disk = model.flexible_disks.get(range.disk)?;
    let fields = FlexibleDisk::fields(range.n);
    let per = fields.per_node();
    let blocks = if range.n == 0 { 1 } else { 2 };
    let nodes = disk.geometry.mesh().nodes();
    let inner = range.len / (blocks * per);
    if inner + 1 != nodes.len() {
        return None;
    }
    let node_dofs = dofs.node(disk.node);
    let mut out = Vec::with_capacity(blocks);
    for b in 0..blocks {
        let c = rigid_field(range.n, b, W, nodes[0]);
        let bore: c64 = Dof::ALL
            .iter()
            .filter_map(|&d| node_dofs[d as usize].map(|i| (d, i)))
            .map(|(d, i)| shape.get(i).copied().unwrap_or_default() * c[d as usize])
            .sum();
        let mut w = vec![bore];
        let base = range.start + b * inner * per;
        w.extend((0..inner).map(|k| shape.get(base + k * per + W).copied().unwrap_or_default()));
        out.push(w);
    }
    Some((nodes, out))
}

/// SVG of the radial mode shape of the disk harmonic that dominates `shape` (None when the
/// mode has no disk motion): real parts of the cos and sin blocks after turning the largest
/// deflection real, and the travelling-wave envelope √(|W_c|² + |W_s|²), normalised to the
/// largest envelope value.
pub fn disk_mode_svg(title: &str, shape: &[c64], dofs: &DofMap, model: &Model) -> Option<String> {
    let range = dofs.dominant_flexible(|i| shape.get(i).map_or(0.0, |v| v.norm_sqr()))?;
    let (r, blocks) = radial_deflection(shape, dofs, model, range)?;
    let big = blocks
        .iter()
        .flatten()
        .copied()
        .fold(
            c64::new(0.0, 0.0),
            |a, v| if v.norm() > a.norm() { v } else { a },
        );
    if big.norm() == 0.0 {
        return None;
    }
    let rot = big.conj() / big.norm();
    // Normalised by the largest envelope value (the largest |w| for n = 0).
    let scale = (0..r.len())
        .map(|i| blocks.iter().map(|b| b[i].norm_sqr()).sum::<f64>().sqrt())
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let tag = &model.flexible_disks[range.disk].tag;
    let mut chart = Chart::new(
        &format!("{title} — {tag}, {} nodal diameter(s)", range.n),
        "radius r [m]",
        "normalised out-of-plane deflection w",
    );
    let names = ["w, cos nθ block (real part)", "w, sin nθ block (real part)"];
    for (k, w) in blocks.iter().enumerate() {
        let pts = r
            .iter()
            .zip(w)
            .map(|(&ri, &v)| (ri, (v * rot).re / scale))
            .collect();
        let marker = if k == 0 {
            Marker::Circle
        } else {
            Marker::Square
        };
        chart.push(Series::new(
            names[k],
            pts,
            Style::line(palette(k)).with_marker(marker),
        ));
    }
    if blocks.len() == 2 {
        let env = r
            .iter()
            .enumerate()
            .map(|(i, &ri)| {
                let e = (blocks[0][i].norm_sqr() + blocks[1][i].norm_sqr()).sqrt();
                (ri, e / scale)
            })
            .collect();
        chart.push(Series::new(
            "travelling-wave envelope",
            env,
            Style::line("#000000").with_stroke(Stroke::Dashed),
        ));
    }
    Some(chart.to_svg())
}
