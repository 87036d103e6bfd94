//! No output overwrites an input: the one check every write of the `ttas` binary goes through.
//!
//! Every file a run reads is noted here when it is read ([`note_input`]; the readers do it:
//! [`crate::simulate::input_error::read_text`] for the scenario, its RAO table and motion record
//! and the operability shards). Every output path is checked against all of them
//! ([`check`]) before anything is written, and again where each file is created (the CSV
//! writer, the figures, the JSON and shard writers), so no subcommand can write over a file it
//! read. A refusal is bad input: exit 2, nothing written, a message naming both paths.
//!
//! The output is resolved the way the write will resolve it:
//! * relative to the working directory; `.` dropped;
//! * every existing prefix canonicalised (symbolic links followed, also a link named as the
//!   output itself: writes go through links), `..` after a folder that does not exist yet
//!   removing it (the write creates the folder first, so `x/../s.toml` is `./s.toml`);
//! * a dangling symbolic link resolved to the file it would create.
//!
//! Then an existing output is compared by device and inode (so a hard link to an input is
//! caught), a missing one by its resolved path against each input's canonical path.

use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;

use crate::error::CliError;

/// One input: how it was named, what it is, and its identity.
#[derive(Debug, Clone)]
struct Input {
    shown: String,
    role: &'static str,
    canonical: Option<PathBuf>,
    id: Option<(u64, u64)>,
}

/// The inputs read so far by this process.
static INPUTS: Mutex<Vec<Input>> = Mutex::new(Vec::new());

/// Device and inode of an existing file (following symbolic links).
fn identity(path: &Path) -> Option<(u64, u64)> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        None
    }
}

/// Notes that the run reads `path` (`role`: "scenario", "input file", "shard", …). An input
/// noted twice (the same file) is kept once, so a long-lived caller (the scenario fuzz
/// target) does not grow the list.
pub fn note_input(path: &Path, role: &'static str) {
    let canonical = std::fs::canonicalize(path).ok();
    let id = identity(path);
    let mut inputs = INPUTS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let same = |i: &Input| match (id, i.id) {
        (Some(a), Some(b)) => a == b,
        _ => canonical.is_some() && canonical == i.canonical,
    };
    if let Some(known) = inputs.iter_mut().find(|i| same(i)) {
        // The more specific role wins (the scenario is also read as an "input file").
        if known.role == GENERIC_ROLE {
            known.role = role;
        }
        return;
    }
    inputs.push(Input {
        shown: path.display().to_string(),
        role,
        canonical,
        id,
    });
}

/// The role of a file read without a more specific one.
pub const GENERIC_ROLE: &str = "input file";

/// Where a write to `path` lands, resolved as the write resolves it (see the module docs).
///
/// # Errors
/// The working directory cannot be read, or symbolic links loop.
pub fn resolve(path: &Path) -> Result<PathBuf, CliError> {
    let start = if path.is_absolute() {
        PathBuf::new()
    } else {
        std::env::current_dir()
            .map_err(|e| CliError::Failed(format!("cannot read the working directory: {e}")))?
    };
    resolve_from(start, path, 0)
}

fn resolve_from(mut cur: PathBuf, path: &Path, depth: usize) -> Result<PathBuf, CliError> {
    if depth > 40 {
        return Err(CliError::Usage(format!(
            "{}: too many levels of symbolic links",
            path.display()
        )));
    }
    // Invariant: `cur` is canonical, followed by names that do not exist (yet).
    let mut missing = 0_usize;
    for c in path.components() {
        match c {
            Component::Prefix(_) | Component::RootDir => {
                cur.push(c.as_os_str());
                missing = 0;
            }
            Component::CurDir => {}
            Component::ParentDir => {
                if missing > 0 {
                    // A folder the write will create: `..` leaves it again.
                    cur.pop();
                    missing -= 1;
                } else {
                    // `cur` is canonical: its parent is the real `..` (the root's is the root).
                    cur.pop();
                }
            }
            Component::Normal(name) => {
                let next = cur.join(name);
                if missing == 0 {
                    match std::fs::symlink_metadata(&next) {
                        Ok(m) if m.file_type().is_symlink() => {
                            cur = match std::fs::canonicalize(&next) {
                                Ok(real) => real,
                                // Dangling: the write creates the link's target.
                                Err(_) => {
                                    let to = std::fs::read_link(&next).map_err(|e| {
                                        CliError::Usage(format!("{}: {e}", path.display()))
                                    })?;
                                    let base = if to.is_absolute() {
                                        PathBuf::new()
                                    } else {
                                        cur
                                    };
                                    resolve_from(base, &to, depth + 1)?
                                }
                            };
                            continue;
                        }
                        Ok(_) => {
                            cur = std::fs::canonicalize(&next).unwrap_or(next);
                            continue;
                        }
                        Err(_) => {}
                    }
                }
                cur = next;
                missing += 1;
            }
        }
    }
    Ok(cur)
}

/// Refuses (exit 2) an output `path` that is, or would write through to, a file this run
/// read. `what` names the output in the message (`--out`, `--json`, …).
///
/// # Errors
/// [`CliError::Usage`] naming the output and the input; [`CliError::Failed`] if the path
/// cannot be resolved.
pub fn check(path: &Path, what: &str) -> Result<(), CliError> {
    let inputs = INPUTS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .clone();
    if inputs.is_empty() {
        return Ok(());
    }
    let target = resolve(path)?;
    let id = identity(&target);
    let hit = inputs.iter().find(|i| match (id, i.id) {
        (Some(a), Some(b)) => a == b,
        _ => i.canonical.as_deref() == Some(target.as_path()),
    });
    match hit {
        Some(i) => Err(CliError::Usage(format!(
            "{what} {} is the {} {} (the same file: {}); refusing to overwrite an input, \
             choose another output path",
            path.display(),
            i.role,
            i.shown,
            target.display()
        ))),
        None => Ok(()),
    }
}

/// [`check`] for each of `paths`.
///
/// # Errors
/// As [`check`], for the first output that names an input.
pub fn check_all<'a>(
    paths: impl IntoIterator<Item = &'a Path>,
    what: &str,
) -> Result<(), CliError> {
    for p in paths {
        check(p, what)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parent_of_a_missing_folder_is_where_the_write_lands() {
        let cwd = std::env::current_dir().unwrap();
        let cwd = std::fs::canonicalize(cwd).unwrap();
        let r = resolve(Path::new("./no-such-folder-ttas/../x.csv")).unwrap();
        assert_eq!(r, cwd.join("x.csv"));
        let r = resolve(Path::new("a-missing/b-missing/../../y.csv")).unwrap();
        assert_eq!(r, cwd.join("y.csv"));
        let r = resolve(Path::new("/")).unwrap();
        assert_eq!(r, PathBuf::from("/"));
        let r = resolve(Path::new("/..")).unwrap();
        assert_eq!(r, PathBuf::from("/"));
    }
}
