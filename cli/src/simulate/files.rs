//! The output files of `ttas simulate`: where `--out` really writes, the temporary files, their
//! removal on SIGINT / SIGTERM / SIGHUP, and the commit of both files together.
//!
//! Rules (documented in `docs/scenarios.md`):
//! * `--out` (or its `.events.csv` sibling) naming a file the run reads (the scenario, its RAO
//!   table or motion record) is refused (exit 2) before this module is reached
//!   (`crate::output_guard`, which every subcommand's writes go through).
//! * A symbolic link is written *through*: the link stays, its target gets the new contents
//!   (as `cp` and shell redirection do). A dangling link creates its target.
//! * Anything that is not a regular file (a device such as `/dev/null`, a FIFO, a directory) is
//!   refused (exit 2): the tool replaces files by renaming, which would put a plain file in
//!   place of the device.
//! * An existing file without write permission is refused (exit 2) unless `--force`; a
//!   replaced file keeps its permission bits.
//! * Both files are written to hidden temporaries `.<name>.<pid>.tmp` beside their targets and
//!   renamed only once both are complete; if the second rename fails, the first target is put
//!   back from a hard-linked backup `.<name>.<pid>.bak`.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::CliError;

/// Temporary files to remove if a termination signal arrives.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Registers `paths` for removal on SIGINT/SIGTERM/SIGHUP and starts the thread that does it
/// (then exits with 128 + the signal number: 130, 143, 129).
pub fn guard_temps(paths: &[&Path]) -> Result<(), CliError> {
    if let Ok(mut t) = TEMPS.lock() {
        t.extend(paths.iter().map(|p| p.to_path_buf()));
    }
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
            .map_err(|e| CliError::Failed(format!("cannot install signal handlers: {e}")))?;
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                // Taking the lock waits for a commit under way (see `commit`), so the outputs
                // are either both old or both new.
                let left = match TEMPS.lock() {
                    Ok(mut t) => std::mem::take(&mut *t),
                    Err(p) => std::mem::take(&mut *p.into_inner()),
                };
                for p in &left {
                    let _ = std::fs::remove_file(p);
                }
                eprintln!("ttas simulate: interrupted by signal {sig}; temporary files removed");
                std::process::exit(128 + sig);
            }
        });
    }
    Ok(())
}

/// The file `--out` (or the events file) really writes: a symbolic link's final target;
/// refuses non-regular files and (without `force`) read-only files.
pub fn resolve(path: &Path, force: bool) -> Result<PathBuf, CliError> {
    let shown = if path.to_string_lossy().ends_with(".events.csv") {
        format!("(event log) {}", path.display())
    } else {
        path.display().to_string()
    };
    let target = follow_links(path)?;
    let meta = match std::fs::metadata(&target) {
        Ok(m) => Some(m),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(CliError::Usage(format!("--out {shown}: {e}"))),
    };
    if let Some(m) = &meta {
        if !m.is_file() {
            let what = if m.is_dir() {
                "a directory"
            } else {
                "not a regular file (a device, FIFO or socket)"
            };
            return Err(CliError::Usage(format!(
                "--out {shown} is {what}; ttas simulate writes regular files only"
            )));
        }
        if m.permissions().readonly() && !force {
            return Err(CliError::Usage(format!(
                "--out {shown} is read-only; pass --force to replace it"
            )));
        }
    }
    Ok(target)
}

/// Follows symbolic links (at most 40) to the path that is not one.
fn follow_links(path: &Path) -> Result<PathBuf, CliError> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p)
                    .map_err(|e| CliError::Usage(format!("--out {}: {e}", path.display())))?;
                p = match p.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(CliError::Usage(format!(
        "--out {}: too many levels of symbolic links",
        path.display()
    )))
}

/// A hidden name beside `path` with this process's id and `ext` (`.run.csv.123.tmp`).
pub fn hidden(path: &Path, ext: &str) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(path.file_name().unwrap_or_default());
    name.push(format!(".{}.{ext}", std::process::id()));
    path.with_file_name(name)
}

/// Moves every `(temporary, target)` into place; both or neither. A replaced target keeps its
/// permission bits. On failure the temporaries are removed and replaced targets restored.
pub fn commit(pairs: &[(&Path, &Path)]) -> Result<(), CliError> {
    // Hold the lock: a signal arriving now waits until the outputs are consistent.
    let mut temps = TEMPS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut backups: Vec<(PathBuf, &Path)> = Vec::new();
    let mut done: Vec<&Path> = Vec::new();
    let mut result = Ok(());
    for &(tmp, target) in pairs {
        if let Ok(m) = std::fs::metadata(target) {
            let _ = std::fs::set_permissions(tmp, m.permissions());
            let bak = hidden(target, "bak");
            if std::fs::hard_link(target, &bak).is_ok() {
                backups.push((bak, target));
            }
        }
        if let Err(e) = std::fs::rename(tmp, target) {
            result = Err(CliError::Failed(format!(
                "cannot move {} to {}: {e}",
                tmp.display(),
                target.display()
            )));
            break;
        }
        done.push(target);
    }
    if result.is_err() {
        for &(tmp, _) in pairs {
            let _ = std::fs::remove_file(tmp);
        }
        for target in &done {
            match backups.iter().find(|(_, t)| t == target) {
                Some((bak, _)) => {
                    let _ = std::fs::rename(bak, target);
                }
                None => {
                    let _ = std::fs::remove_file(target);
                }
            }
        }
    }
    for (bak, _) in &backups {
        let _ = std::fs::remove_file(bak);
    }
    temps.clear();
    result
}

/// Removes the temporaries (best effort: they may not exist yet).
pub fn cleanup(paths: &[&Path]) {
    let mut temps = TEMPS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    for p in paths {
        let _ = std::fs::remove_file(p);
    }
    temps.clear();
}
