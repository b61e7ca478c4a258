//! What a run leaves in its `--out` directory: `manifest.json` (command line, model file
//! hash, version, files, status) written last; the files an earlier run's manifest lists are
//! removed first; SIGINT ends the run cleanly, with a manifest that says so.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use anyhow::{Context, Result};
use rotordyn::output::atomic;

/// Name of the manifest file.
pub const MANIFEST: &str = "manifest.json";

/// Set by the SIGINT handler.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// The output directory and model file of this run, once known.
static RUN: Mutex<Run> = Mutex::new(Run {
    dir: None,
    model: None,
});

struct Run {
    dir: Option<PathBuf>,
    model: Option<(PathBuf, String)>,
}

fn run_state() -> std::sync::MutexGuard<'static, Run> {
    RUN.lock().unwrap_or_else(|e| e.into_inner())
}

/// FNV-1a 64-bit hash of `bytes` (identifies the model file; not cryptographic).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Records the model file of the run (for the manifest).
pub fn model_file(path: &Path) {
    let hash = std::fs::read(path)
        .map(|b| format!("fnv1a64:{:016x}", fnv1a64(&b)))
        .unwrap_or_default();
    run_state().model = Some((path.to_path_buf(), hash));
}

/// Prepares `dir` for this run's files: removes what an earlier run's manifest lists (and
/// the manifest), and leftover temporary files; refuses a manifest it cannot read.
pub fn claim_dir(dir: &Path) -> Result<()> {
    let manifest = dir.join(MANIFEST);
    if manifest.exists() {
        let text = std::fs::read_to_string(&manifest)
            .with_context(|| format!("{}: cannot read", manifest.display()))?;
        let v: serde_json::Value = serde_json::from_str(&text).with_context(|| {
            format!(
                "{}: not a rotordyn manifest; remove it or choose another --out directory",
                manifest.display()
            )
        })?;
        for name in v["files"].as_array().into_iter().flatten() {
            // Only plain names inside the directory: a manifest cannot remove files elsewhere.
            let Some(n) = name
                .as_str()
                .filter(|n| !n.contains(['/', '\\']) && !n.starts_with('.'))
            else {
                continue;
            };
            let p = dir.join(n);
            if p.is_file() {
                std::fs::remove_file(&p).with_context(|| {
                    format!("{}: cannot remove (an earlier run's file)", p.display())
                })?;
            }
        }
        std::fs::remove_file(&manifest)
            .with_context(|| format!("{}: cannot remove", manifest.display()))?;
    }
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let n = e.file_name().to_string_lossy().to_string();
        if n.starts_with('.') && n.ends_with(".partial") {
            let _ = std::fs::remove_file(e.path());
        }
    }
    run_state().dir = Some(dir.to_path_buf());
    Ok(())
}

/// Writes the manifest with `status` (complete, failed, interrupted) if the run has an output
/// directory. Callers hold [`atomic::hold`] so that no file is half written.
fn write_manifest(status: &str, error: Option<&str>) {
    let run = run_state();
    let Some(dir) = &run.dir else { return };
    let files: Vec<String> = atomic::written()
        .iter()
        .filter(|p| p.parent() == Some(dir.as_path()))
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().to_string()))
        .collect();
    let (model, hash) = run
        .model
        .as_ref()
        .map(|(p, h)| (p.display().to_string(), h.clone()))
        .unwrap_or_default();
    let v = serde_json::json!({
        "program": "rotordyn",
        "version": env!("CARGO_PKG_VERSION"),
        "command": std::env::args().collect::<Vec<_>>(),
        "model": model,
        "model_hash": hash,
        "status": status,
        "error": error,
        "files": files,
    });
    let path = dir.join(MANIFEST);
    let tmp = atomic::partial_name(&path);
    let text = serde_json::to_string_pretty(&v).unwrap_or_default();
    let ok = std::fs::write(&tmp, text).and_then(|_| std::fs::rename(&tmp, &path));
    if let Err(e) = ok {
        eprintln!("error: {}: cannot write: {e}", path.display());
    }
}

/// Writes the manifest at the end of a run (`error` for a failed one).
pub fn finish(error: Option<&str>) {
    let _quiet = atomic::hold();
    let status = if error.is_some() {
        "failed"
    } else {
        "complete"
    };
    write_manifest(status, error);
}

extern "C" fn on_sigint(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Installs the SIGINT handler and a watcher that, on SIGINT, waits for the file being
/// written, writes the manifest as interrupted and ends the program with status 130.
pub fn handle_interrupt() {
    // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
    unsafe {
        libc::signal(
            libc::SIGINT,
            on_sigint as extern "C" fn(libc::c_int) as libc::sighandler_t,
        );
    }
    std::thread::spawn(|| loop {
        std::thread::sleep(std::time::Duration::from_millis(20));
        if INTERRUPTED.load(Ordering::SeqCst) {
            let _quiet = atomic::hold();
            write_manifest(
                "interrupted",
                Some("stopped by SIGINT; the files listed are complete"),
            );
            eprintln!("interrupted: the files written so far are complete (see {MANIFEST})");
            std::process::exit(130);
        }
    });
}
