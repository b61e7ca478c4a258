//! Helpers shared by the subcommands: loading a model, writing output files, progress bars.

use std::io::IsTerminal;
use std::path::Path;

use anyhow::{Context, Result};
use rotordyn::assembly::{Rotor, RotorSystem};

/// Reads, validates and assembles a model file in the form it describes.
pub fn load(path: &Path) -> Result<Rotor> {
    Ok(Rotor::from_file(path)?)
}

/// The finite-element system of `rotor` for an analysis only finite-element rotors have;
/// what the analysis leaves out of the rotor is said on stderr.
pub fn fe_system<'a>(rotor: &'a Rotor, analysis: &str) -> Result<&'a RotorSystem> {
    let sys = rotor.fe_for(analysis)?;
    for w in rotor.fe_only_warnings(analysis) {
        eprintln!("warning: {w}");
    }
    Ok(sys)
}

/// Says on stderr which bearing tables do not cover the speeds `lo..=hi` (rad/s).
pub fn warn_tables(sys: &RotorSystem, lo: f64, hi: f64) {
    for w in sys.table_warnings(lo, hi) {
        eprintln!("warning: {w}");
    }
}

/// Creates an output directory (and its parents).
pub fn out_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create directory", dir.display()))
}

/// Writes one output file into `dir`.
pub fn write(dir: &Path, name: &str, text: &str) -> Result<()> {
    let p = dir.join(name);
    std::fs::write(&p, text).with_context(|| format!("{}: cannot write", p.display()))
}

/// Writes `text` to standard output; a closed pipe (output piped into `head`) ends the
/// program quietly with success, any other write error with a message and failure.
pub fn emit(text: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_all(text.as_bytes()).and_then(|_| o.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(1);
    }
}

/// Prints pretty JSON on stdout.
pub fn print_json(v: &impl serde::Serialize) -> Result<()> {
    outln!("{}", serde_json::to_string_pretty(v)?);
    Ok(())
}

/// A progress bar of `len` steps drawn with `template` on a terminal, hidden otherwise.
pub fn bar(len: u64, template: &str) -> indicatif::ProgressBar {
    if std::io::stderr().is_terminal() {
        let bar = indicatif::ProgressBar::new(len);
        bar.set_style(
            indicatif::ProgressStyle::with_template(template)
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    } else {
        indicatif::ProgressBar::hidden()
    }
}

/// A progress bar over `len` speeds on a terminal, hidden otherwise or for short runs.
pub fn progress(len: u64) -> indicatif::ProgressBar {
    if len >= 20 {
        bar(len, "{bar:40} {pos}/{len} speeds {eta}")
    } else {
        indicatif::ProgressBar::hidden()
    }
}
