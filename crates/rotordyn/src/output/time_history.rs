//! Time histories of a transient run: CSV and a compact binary file.
//!
//! Binary layout (`time_histories.bin`, docs/transient.md): little-endian throughout,
//! `b"RDYNTH01"` (8 bytes), u32 number of columns C, u64 number of rows R, then C column names
//! (u32 byte length + UTF-8 each), then R rows of C f64 values.

use std::io::{BufWriter, Read, Write};
use std::path::Path;

use crate::analysis::transient::TransientRun;
use crate::error::{Error, Result};

/// Magic bytes opening a binary time-history file.
pub const BINARY_MAGIC: &[u8; 8] = b"RDYNTH01";

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Argument(format!("{}: cannot write: {e}", path.display()))
}

/// Column names of the time-history files: time, angle, speed, then q and v per coordinate.
fn columns(run: &TransientRun) -> Vec<String> {
    let clean = |s: &str| s.replace(' ', "_");
    let mut c = vec!["time_s".into(), "angle_rad".into(), "speed_rad_s".into()];
    c.extend(
        run.result
            .dof_names
            .iter()
            .map(|n| format!("{}_m", clean(n))),
    );
    c.extend(
        run.result
            .dof_names
            .iter()
            .map(|n| format!("{}_vel_m_s", clean(n))),
    );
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
    let f = std::fs::File::create(path).map_err(|e| io_err(path, e))?;
    let mut w = BufWriter::new(f);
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
    w.flush().map_err(|e| io_err(path, e))
}

/// Writes the binary time-history file (layout in the module documentation).
pub fn write_time_histories_binary(path: &Path, run: &TransientRun) -> Result<()> {
    let f = std::fs::File::create(path).map_err(|e| io_err(path, e))?;
    let mut w = BufWriter::new(f);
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
    w.flush().map_err(|e| io_err(path, e))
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
