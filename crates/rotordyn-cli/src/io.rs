//! Helpers shared by the subcommands: loading a model, writing output files, progress bars.

use std::io::IsTerminal;
use std::path::Path;

use anyhow::{Context, Result};
use rotordyn::assembly::{Rotor, RotorSystem};

/// Reads, validates and assembles a model file in the form it describes.
pub fn load(path: &Path) -> Result<Rotor> {
    crate::run_record::model_file(path);
    let rotor = Rotor::from_file(path)?;
    for w in rotor.model().plausibility_warnings() {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(rotor)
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

/// Creates an output directory (and its parents) and removes an earlier run's files from it.
pub fn out_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("{}: cannot create directory", dir.display()))?;
    crate::run_record::claim_dir(dir)
}

/// Writes one output file into `dir`, whole or not at all (NaN in a CSV is refused).
pub fn write(dir: &Path, name: &str, text: &str) -> Result<()> {
    Ok(rotordyn::output::atomic::write(
        &dir.join(name),
        text.as_bytes(),
    )?)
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

/// Prints pretty JSON on stdout; a result with a NaN or infinite number is refused (JSON
/// would show it as null), naming the field.
pub fn print_json(v: &impl serde::Serialize) -> Result<()> {
    if let Some(at) = rotordyn::output::finite::first_non_finite(v) {
        anyhow::bail!("the result is not finite at {at}; nothing printed");
    }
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

/// The library's progress (fraction done) of `len` speeds shown on `bar` as a speed count.
pub fn speeds_done(bar: &indicatif::ProgressBar, len: u64) -> impl Fn(f64) + Sync + '_ {
    move |f| bar.set_position((f * len as f64).round() as u64)
}

/// A progress bar over `len` speeds on a terminal, hidden otherwise or for short runs.
pub fn progress(len: u64) -> indicatif::ProgressBar {
    if len >= 20 {
        bar(len, "{bar:40} {pos}/{len} speeds {eta}")
    } else {
        indicatif::ProgressBar::hidden()
    }
}
