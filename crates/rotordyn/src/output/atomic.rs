//! Output files written whole or not at all: each file goes to a temporary name in its
//! directory and is renamed when complete; CSV text is refused if a cell is NaN or inf.
//!
//! The files completed by this process are recorded (for a run's manifest), and
//! [`hold`] gives an interrupt handler a moment when no file is half written.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

use crate::error::{Error, Result};

/// Files completed by this process, in order.
static WRITTEN: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Held while a file is written and renamed.
static WRITING: Mutex<()> = Mutex::new(());

fn io_err(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Argument(format!("{}: cannot write: {e}", path.display()))
}

/// The temporary name `path` is written under until it is complete.
pub fn partial_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into());
    path.with_file_name(format!(".{name}.partial"))
}

/// Waits until no file is being written and keeps it so while the guard lives.
pub fn hold() -> MutexGuard<'static, ()> {
    WRITING.lock().unwrap_or_else(|e| e.into_inner())
}

/// The files completed so far by this process.
pub fn written() -> Vec<PathBuf> {
    WRITTEN.lock().unwrap_or_else(|e| e.into_inner()).clone()
}

/// A file being written under its temporary name; [`AtomicFile::commit`] renames it.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<std::fs::File>>,
    _guard: MutexGuard<'static, ()>,
}

impl AtomicFile {
    /// Starts writing `path` (under its temporary name).
    pub fn create(path: &Path) -> Result<AtomicFile> {
        let guard = hold();
        let tmp = partial_name(path);
        let f = std::fs::File::create(&tmp).map_err(|e| io_err(path, e))?;
        Ok(AtomicFile {
            path: path.to_path_buf(),
            tmp,
            writer: Some(BufWriter::new(f)),
            _guard: guard,
        })
    }

    /// The writer of the temporary file.
    pub fn writer(&mut self) -> &mut BufWriter<std::fs::File> {
        self.writer.as_mut().expect("writer lives until commit")
    }

    /// Flushes, renames the file to its name and records it.
    pub fn commit(mut self) -> Result<()> {
        let w = self.writer.take().expect("committed once");
        let f = w.into_inner().map_err(|e| io_err(&self.path, e.error()))?;
        f.sync_all().map_err(|e| io_err(&self.path, e))?;
        drop(f);
        std::fs::rename(&self.tmp, &self.path).map_err(|e| io_err(&self.path, e))?;
        WRITTEN
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(self.path.clone());
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Not committed (an error on the way): leave nothing behind.
        if self.writer.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `bytes` to `path` whole or not at all; a `.csv` file with a NaN or infinite cell is
/// refused, naming the file, row and column.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    if path.extension().is_some_and(|e| e == "csv") {
        check_csv(path, bytes)?;
    }
    let mut f = AtomicFile::create(path)?;
    f.writer().write_all(bytes).map_err(|e| io_err(path, e))?;
    f.commit()
}

/// A CSV writer into memory, written out by [`finish_csv`].
pub fn csv_writer() -> csv::Writer<Vec<u8>> {
    csv::Writer::from_writer(Vec::new())
}

/// Writes the CSV text of `w` to `path` through [`write`].
pub fn finish_csv(w: csv::Writer<Vec<u8>>, path: &Path) -> Result<()> {
    let bytes = w.into_inner().map_err(|e| io_err(path, e.error()))?;
    write(path, &bytes)
}

/// Refuses CSV text with a cell that reads as NaN or infinite.
pub fn check_csv(path: &Path, bytes: &[u8]) -> Result<()> {
    let text = String::from_utf8_lossy(bytes);
    let mut header: Vec<&str> = vec![];
    for (r, line) in text.lines().enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        if r == 0 {
            header = cells;
            continue;
        }
        for (c, cell) in cells.iter().enumerate() {
            if is_non_finite(cell) {
                return Err(Error::Numerical(format!(
                    "{}: row {r} column '{}' is {cell}: the result is not finite, nothing written",
                    path.display(),
                    header.get(c).copied().unwrap_or("?")
                )));
            }
        }
    }
    Ok(())
}

fn is_non_finite(cell: &str) -> bool {
    let c = cell.trim().trim_matches('"').to_ascii_lowercase();
    matches!(
        c.as_str(),
        "nan" | "-nan" | "inf" | "-inf" | "+inf" | "infinity" | "-infinity"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_appear_whole_and_non_finite_csv_is_refused() {
        let dir = std::env::temp_dir().join(format!("rotordyn-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.csv");
        write(&p, b"x,y\n1,2\n").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "x,y\n1,2\n");
        assert!(written().contains(&p));
        assert!(!partial_name(&p).exists());
        let q = dir.join("b.csv");
        let e = write(&q, b"x,y\n1,NaN\n").unwrap_err().to_string();
        assert!(e.contains("row 1 column 'y' is NaN"), "{e}");
        assert!(!q.exists() && !partial_name(&q).exists());
        // A dropped, uncommitted file leaves nothing.
        let r = dir.join("c.txt");
        drop(AtomicFile::create(&r).unwrap());
        assert!(!r.exists() && !partial_name(&r).exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
