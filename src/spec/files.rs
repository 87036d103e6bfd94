//! Reading the files a plant specification names (std): the text as the parsers want it, at a
//! path resolved against the caller's base directory.

use std::path::{Path, PathBuf};

/// The largest file [`read_text`] reads (1 GiB): a scenario, an RAO table, a motion record.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// Reads a text file (a scenario, an RAO table, a ship-motion record) as the parsers want it:
/// a UTF-8 byte-order mark dropped and CR-only or CRLF line ends turned into LF (line numbers
/// are kept). Only a regular file (after symlinks) of at most [`MAX_INPUT_BYTES`] is read: a
/// device such as `/dev/zero`, a FIFO or a huge file would otherwise read without end or
/// exhaust memory.
///
/// # Errors
/// The OS's error, or [`std::io::ErrorKind::InvalidInput`] for a file that is not regular or
/// too large.
///
/// # Example
/// ```
/// let dir = std::env::temp_dir().join(format!("ttas-read-text-{}", std::process::id()));
/// std::fs::create_dir_all(&dir)?;
/// let path = dir.join("a.csv");
/// std::fs::write(&path, "\u{feff}t,x\r\n0,1\r")?;
/// assert_eq!(ttas::spec::read_text(&path)?, "t,x\n0,1\n");
/// assert!(ttas::spec::read_text(&dir).is_err()); // a directory
/// # std::fs::remove_dir_all(&dir)?;
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn read_text(path: &Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind, Read};
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            "not a regular file (a device, FIFO or directory)",
        ));
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!(
                "{} bytes, more than the {MAX_INPUT_BYTES} bytes an input file may have",
                meta.len()
            ),
        ));
    }
    let mut text = String::new();
    // `take`: a file that grows while it is read stops at the limit too.
    file.take(MAX_INPUT_BYTES + 1).read_to_string(&mut text)?;
    if text.len() as u64 > MAX_INPUT_BYTES {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!("grew past the {MAX_INPUT_BYTES} bytes an input file may have"),
        ));
    }
    Ok(normalise(text))
}

/// The text as [`read_text`] returns it: a leading byte-order mark dropped, `\r\n` and lone
/// `\r` line ends turned into `\n`.
///
/// # Example
/// ```
/// assert_eq!(ttas::spec::normalise("\u{feff}a\r\nb\rc".into()), "a\nb\nc");
/// ```
#[must_use]
pub fn normalise(text: String) -> String {
    let text = match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    };
    if text.contains('\r') {
        text.replace("\r\n", "\n").replace('\r', "\n")
    } else {
        text
    }
}

/// `path` against the base directory `base` (an absolute path stays as it is).
pub(super) fn resolve(base: &Path, path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base.join(p)
    }
}
