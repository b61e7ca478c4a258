//! Time histories of a transient run: CSV and a compact binary file.
//!
//! Binary layout (`time_histories.bin`, docs/transient.md): little-endian throughout,
//! `b"RDYNTH01"` (8 bytes), u32 number of columns C, u64 number of rows R, then C column names
//! (u32 byte length + UTF-8 each), then R rows of C f64 values.

use std::io::{Read, Write};
use std::path::Path;

use crate::analysis::transient::TransientRun;
use crate::error::{Error, Result};

/// Magic bytes opening a binary time-history file.
pub const BINARY_MAGIC: &[u8; 8] = b"RDYNTH01";

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Argument(format!("{}: cannot write: {e}", path.display()))
}

/// The column stem and displacement unit of a coordinate: FE names (`node 2 x`) and the
/// lumped model's (`x2`) both become `node_2_x` in m; angles (`rz`, `rx`, `ry`, lumped `phi`)
/// are in rad.
fn column_stem(name: &str) -> (String, &'static str) {
    let b = name.as_bytes();
    if b.len() == 2 && matches!(b[0], b'x' | b'y') && b[1].is_ascii_digit() {
        return (format!("node_{}_{}", b[1] as char, b[0] as char), "m");
    }
    if name == "phi" {
        return ("phi".into(), "rad");
    }
    let stem = name.replace(' ', "_");
    let angle = ["_rx", "_ry", "_rz"].iter().any(|s| stem.ends_with(s));
    (stem, if angle { "rad" } else { "m" })
}

/// Column names of the time-history files: time, angle, speed, then q and v per coordinate.
fn columns(run: &TransientRun) -> Vec<String> {
    let mut c = vec!["time_s".into(), "angle_rad".into(), "speed_rad_s".into()];
    let stems: Vec<(String, &str)> = run
        .result
        .dof_names
        .iter()
        .map(|n| column_stem(n))
        .collect();
    c.extend(stems.iter().map(|(s, u)| format!("{s}_{u}")));
    c.extend(stems.iter().map(|(s, u)| format!("{s}_vel_{u}_s")));
    c
}

fn row_values(run: &TransientRun, k: usize, row: &mut Vec<f64>) {
    let r = &run.result;
    row.clear();
    row.extend([r.times[k], r.angle_rad[k], run.speed_rad_s[k]]);
    row.extend_from_slice(r.q_row(k));
    row.extend_from_slice(r.v_row(k));
}

/// Writes `time_histories.csv`: time, rotor angle, speed, displacements and velocities.
pub fn write_time_histories_csv(path: &Path, run: &TransientRun) -> Result<()> {
    let mut file = super::atomic::AtomicFile::create(path)?;
    let w = file.writer();
    writeln!(w, "{}", columns(run).join(",")).map_err(|e| io_err(path, e))?;
    let mut row = vec![];
    let mut line = String::new();
    for k in 0..run.result.len() {
        row_values(run, k, &mut row);
        line.clear();
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            line.push_str(&format!("{v:e}"));
        }
        writeln!(w, "{line}").map_err(|e| io_err(path, e))?;
    }
    file.commit()
}

/// Writes the binary time-history file (layout in the module documentation).
pub fn write_time_histories_binary(path: &Path, run: &TransientRun) -> Result<()> {
    let mut file = super::atomic::AtomicFile::create(path)?;
    let w = file.writer();
    let cols = columns(run);
    let mut head = BINARY_MAGIC.to_vec();
    head.extend((cols.len() as u32).to_le_bytes());
    head.extend((run.result.len() as u64).to_le_bytes());
    for c in &cols {
        head.extend((c.len() as u32).to_le_bytes());
        head.extend(c.as_bytes());
    }
    w.write_all(&head).map_err(|e| io_err(path, e))?;
    let mut row = vec![];
    let mut bytes = Vec::with_capacity(8 * cols.len());
    for k in 0..run.result.len() {
        row_values(run, k, &mut row);
        bytes.clear();
        for v in &row {
            bytes.extend(v.to_le_bytes());
        }
        w.write_all(&bytes).map_err(|e| io_err(path, e))?;
    }
    file.commit()
}

/// Reads a binary time-history file: column names and rows.
pub fn read_time_histories_binary(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>)> {
    let bad = |what: &str| {
        Error::Argument(format!(
            "{}: not a rotordyn time-history file: {what}",
            path.display()
        ))
    };
    let mut data = vec![];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut data))
        .map_err(|e| Error::Argument(format!("{}: cannot read: {e}", path.display())))?;
    let mut pos = 0usize;
    let mut take = |n: usize| -> Result<&[u8]> {
        let s = data.get(pos..pos + n).ok_or_else(|| bad("truncated"))?;
        pos += n;
        Ok(s)
    };
    if take(8)? != BINARY_MAGIC {
        return Err(bad("wrong magic bytes"));
    }
    let nc = u32::from_le_bytes(take(4)?.try_into().expect("4 bytes")) as usize;
    let nr = u64::from_le_bytes(take(8)?.try_into().expect("8 bytes")) as usize;
    let mut names = Vec::with_capacity(nc);
    for _ in 0..nc {
        let len = u32::from_le_bytes(take(4)?.try_into().expect("4 bytes")) as usize;
        names.push(
            String::from_utf8(take(len)?.to_vec()).map_err(|_| bad("column name is not UTF-8"))?,
        );
    }
    let mut rows = Vec::with_capacity(nr);
    for _ in 0..nr {
        let b = take(8 * nc)?;
        rows.push(
            b.chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
                .collect(),
        );
    }
    Ok((names, rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lumped_and_fe_coordinates_share_one_column_naming() {
        assert_eq!(column_stem("x2"), ("node_2_x".to_string(), "m"));
        assert_eq!(column_stem("node 2 x"), ("node_2_x".to_string(), "m"));
        assert_eq!(column_stem("node 3 rz"), ("node_3_rz".to_string(), "rad"));
        assert_eq!(column_stem("phi"), ("phi".to_string(), "rad"));
    }
}
