//! Bad-input messages: one line naming the file, the key (and line when known) and what was
//! expected. Every failure of the scenario (TOML syntax, unknown key, missing field, wrong type,
//! out-of-range value, unreadable or malformed referenced file) becomes an [`InputError`];
//! the binary prints it and exits with code 2.

use std::fmt;
use std::path::Path;

/// One bad-input failure.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// The file at fault (scenario, or a CSV it references).
    pub file: String,
    /// 1-based line (and column) in `file`, when known.
    pub line: Option<(usize, Option<usize>)>,
    /// The dotted TOML key (`hoist.l0`), or a command-line option, when known.
    pub key: Option<String>,
    /// What was expected / what is wrong.
    pub message: String,
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "error: {}", self.file)?;
        match self.line {
            Some((l, Some(c))) => write!(f, ":{l}:{c}")?,
            Some((l, None)) => write!(f, ":{l}")?,
            None => {}
        }
        if let Some(k) = &self.key {
            write!(f, ": key `{k}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for InputError {}

/// Where the scenario text is, to locate keys by line.
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    /// Display name of the file.
    pub file: &'a str,
    /// Its text.
    pub text: &'a str,
}

impl<'a> Source<'a> {
    /// An error at the dotted `key` with `message`, the line looked up in the text.
    pub fn at(&self, key: &str, message: impl Into<String>) -> InputError {
        InputError {
            file: self.file.to_string(),
            line: locate(self.text, key).map(|l| (l, None)),
            key: Some(key.to_string()),
            message: message.into(),
        }
    }

    /// A TOML parse/deserialise error: line and column from its span, the key read from the
    /// text at the span (with its table as prefix).
    pub fn toml(&self, e: &toml::de::Error) -> InputError {
        let message = e.message().trim().replace('\n', " ");
        // A required table absent from the file: the span covers the whole document, so name
        // the table rather than whatever key the first line holds.
        if let Some(field) = message
            .strip_prefix("missing field `")
            .and_then(|m| m.strip_suffix('`'))
        {
            let has_header = self
                .text
                .lines()
                .any(|l| header(strip_comment(l).trim()) == Some(field));
            if ttas::spec::PlantSpec::REQUIRED_TABLES.contains(&field) && !has_header {
                return InputError {
                    file: self.file.to_string(),
                    line: None,
                    key: Some(field.to_string()),
                    message: format!("missing field `{field}` (the table `[{field}]` is required)"),
                };
            }
        }
        let (line, key) = match e.span() {
            Some(span) => {
                let (l, c) = line_col(self.text, span.start);
                (Some((l, Some(c))), key_at(self.text, l))
            }
            None => (None, None),
        };
        if let Some(table) = key.as_deref().filter(|k| !k.contains('.')) {
            // A library type refused a value through its constructor while the table was read
            // ("parameter `mass` must be > 0, got -1"): name the key and its line.
            if let Some(field) = message
                .strip_prefix("parameter `")
                .and_then(|m| m.split('`').next())
                .map(|f| f.split(['.', '[']).next().unwrap_or(f))
            {
                let dotted = format!("{table}.{field}");
                if locate(self.text, &dotted).is_some() {
                    return self.at(&dotted, message);
                }
            }
            if let Some(better) = self.refine(table) {
                return better;
            }
        }
        InputError {
            file: self.file.to_string(),
            line,
            key,
            message,
        }
    }
}

impl Source<'_> {
    /// A tagged table's error reported at the table's header: re-read the table as its
    /// variant's struct ([`super::scenario::refine`]) on a copy of the text that keeps only the
    /// table's body (same lines and columns), so the error points at the key itself.
    fn refine(&self, table: &str) -> Option<InputError> {
        let mut inside = false;
        let mut kind: Option<String> = None;
        let mut snippet = String::with_capacity(self.text.len());
        for l in self.text.lines() {
            let bare = strip_comment(l).trim();
            if let Some(h) = header(bare) {
                inside = h == table;
            } else if inside {
                if let Some((k, v)) = bare.split_once('=') {
                    if k.trim() == "kind" {
                        kind = Some(v.trim().trim_matches('"').to_string());
                        snippet.push('\n');
                        continue;
                    }
                }
                snippet.push_str(l);
            }
            snippet.push('\n');
        }
        let e = super::scenario::refine(table, kind.as_deref()?, &snippet)?;
        let message = e.message().trim().replace('\n', " ");
        if message.starts_with("missing field") {
            return None;
        }
        let span = e.span()?;
        let (l, c) = line_col(&snippet, span.start);
        let key = key_at(&snippet, l).map_or_else(|| table.to_string(), |k| format!("{table}.{k}"));
        Some(InputError {
            file: self.file.to_string(),
            line: Some((l, Some(c))),
            key: Some(key),
            message,
        })
    }
}

/// An error about a whole file (unreadable, bad CSV) referenced by `key`.
pub fn file_error(
    path: &Path,
    line: Option<usize>,
    key: Option<&str>,
    message: String,
) -> InputError {
    InputError {
        file: path.display().to_string(),
        line: line.map(|l| (l, None)),
        key: key.map(str::to_string),
        message,
    }
}

/// Reads a text file (scenario, RAO table, ship-motion record, operability shard) as the
/// parsers want it: the library's reader ([`ttas::spec::read_text`]: a regular file of at most
/// 1 GiB, a UTF-8 byte-order mark dropped, CR-only or CRLF line ends turned into LF). The error
/// is the OS's message. The file is noted as an input of the run first: no output may overwrite
/// it (`output_guard`).
pub fn read_text(path: &Path) -> std::io::Result<String> {
    crate::output_guard::note_input(path, crate::output_guard::GENERIC_ROLE);
    ttas::spec::read_text(path)
}

/// A number in a message of the `ttas` binary: the library's notation
/// ([`ttas::validate::Readable`]: the shortest round-trip decimal for magnitudes in
/// `[1e-4, 1e6)`, scientific notation beyond, so no message carries a 300-digit number). The
/// one formatting helper of the binary's messages.
pub fn fmt_num(x: f64) -> String {
    ttas::validate::Readable(x).to_string()
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
    (line, col)
}

/// The dotted key defined on 1-based `line` (`table.key`), or the table of a header line.
fn key_at(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let this = strip_comment(lines.get(line.checked_sub(1)?)?).trim();
    if let Some(h) = header(this) {
        return Some(h.to_string());
    }
    let table = lines[..line - 1]
        .iter()
        .rev()
        .find_map(|l| header(strip_comment(l).trim()));
    let key = this.split('=').next()?.trim();
    if key.is_empty() || !this.contains('=') {
        return table.map(str::to_string);
    }
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

/// 1-based line where the dotted `key` (`table.key` or top-level `key`) is set.
fn locate(text: &str, key: &str) -> Option<usize> {
    let (table, name) = match key.rsplit_once('.') {
        Some((t, n)) => (Some(t), n),
        None => (None, key),
    };
    let mut current: Option<&str> = None;
    for (i, l) in text.lines().enumerate() {
        let l = strip_comment(l).trim();
        if let Some(h) = header(l) {
            current = Some(h);
            continue;
        }
        if current == table {
            if let Some((k, _)) = l.split_once('=') {
                if k.trim() == name {
                    return Some(i + 1);
                }
            }
        }
    }
    // Not set explicitly: point at the table's header if there is one.
    let table = table?;
    text.lines()
        .position(|l| header(strip_comment(l).trim()) == Some(table))
        .map(|i| i + 1)
}

fn header(l: &str) -> Option<&str> {
    l.strip_prefix('[')?.strip_suffix(']').map(str::trim)
}

fn strip_comment(l: &str) -> &str {
    // Good enough for scenario files: `#` inside strings is not expected in keys we locate.
    l.split('#').next().unwrap_or(l)
}
