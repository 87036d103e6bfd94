//! Reading a plant specification from text (feature `spec-text`): the scenario file's TOML, or
//! the same tables as JSON, by the library's parsers, for every program that takes a
//! specification as text (the C ABI's `ttas_plant_new_from_spec`, the CLI).
//!
//! The text is bounded ([`MAX_INPUT_BYTES`], as a file [`read_text`](super::read_text) reads),
//! normalised as [`normalise`] does (a byte-order mark dropped, CRLF and CR line ends as LF:
//! line numbers are kept) and parsed into [`PlantSpec`], every table refusing unknown keys. A
//! refusal of the text is a [`SpecTextError`] with the line and column when the parser knows
//! them; the values are checked when the spec is built ([`PlantSpec::build`]: a
//! [`SpecError`](super::SpecError) naming the key path).

use core::fmt;

use super::files::{normalise, MAX_INPUT_BYTES};
use super::PlantSpec;

/// The text format of a specification.
///
/// # Example
/// ```
/// use ttas::spec::SpecFormat;
/// assert_eq!(SpecFormat::Toml.to_string(), "TOML");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpecFormat {
    /// TOML: the scenario file (`docs/scenarios.md`).
    Toml,
    /// JSON: the same tables and keys as objects.
    Json,
}

impl fmt::Display for SpecFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SpecFormat::Toml => "TOML",
            SpecFormat::Json => "JSON",
        })
    }
}

/// A specification text the parser refused.
///
/// # Example
/// ```
/// use ttas::spec::{PlantSpec, SpecTextError};
/// let e = PlantSpec::from_toml_str("[simulation]\nduration = 1.0\n[crane]\nl_mm = 0.6\n").unwrap_err();
/// assert!(matches!(e, SpecTextError::Syntax { line: Some(4), .. }));
/// assert!(e.to_string().starts_with("TOML, line 4, column 1: unknown field `l_mm`"), "{e}");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SpecTextError {
    /// Longer than [`MAX_INPUT_BYTES`].
    #[error("the text has {len} bytes, more than the {max} bytes a specification may have")]
    TooLarge {
        /// Its length \[bytes\].
        len: usize,
        /// The limit \[bytes\].
        max: u64,
    },
    /// Not a specification in that format: a syntax error, an unknown key, a missing table or
    /// key, a value of the wrong type.
    #[error("{format}{}: {message}", Place(*.line, *.column))]
    Syntax {
        /// The format it was read as.
        format: SpecFormat,
        /// 1-based line, when known.
        line: Option<usize>,
        /// 1-based column, when known.
        column: Option<usize>,
        /// The parser's message.
        message: String,
    },
}

struct Place(Option<usize>, Option<usize>);

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Place(Some(l), Some(c)) => write!(f, ", line {l}, column {c}"),
            Place(Some(l), None) => write!(f, ", line {l}"),
            _ => Ok(()),
        }
    }
}

/// 1-based line and column of byte `at` of `text`.
fn line_col(text: &str, at: usize) -> (usize, usize) {
    let at = at.min(text.len());
    let before = text.get(..at).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before, |i| &before[i + 1..])
        .chars()
        .count()
        + 1;
    (line, col)
}

impl PlantSpec {
    /// The specification of a TOML text (the scenario file's format, `docs/scenarios.md`).
    ///
    /// # Errors
    /// [`SpecTextError`]: too long, or not a specification (the parser's message, line and
    /// column). The values are checked by [`PlantSpec::build`].
    ///
    /// # Example
    /// ```
    /// use ttas::spec::PlantSpec;
    /// let spec = PlantSpec::from_toml_str(
    ///     "[simulation]\nduration = 2.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
    ///      [ship]\nkind = \"still\"\n[controller]\nkind = \"none\"\n")?;
    /// assert_eq!(spec.simulation.duration, 2.0);
    /// assert_eq!(spec.build_in_memory()?.config.duration(), 2.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Self, SpecTextError> {
        Self::from_text(text, SpecFormat::Toml)
    }

    /// The specification of a JSON text: the TOML file's tables and keys as objects.
    ///
    /// # Errors
    /// As [`PlantSpec::from_toml_str`].
    ///
    /// # Example
    /// ```
    /// use ttas::spec::PlantSpec;
    /// let spec = PlantSpec::from_json_str(r#"{"simulation": {"duration": 2.0},
    ///     "hoist": {"kind": "linear", "l0": 1.2, "rate": -0.1},
    ///     "ship": {"kind": "sine", "condition": 2}, "controller": {"kind": "none"}}"#)?;
    /// assert_eq!(spec.build_in_memory()?.ship.to_string(), "sine, the paper's Condition 2");
    /// assert!(PlantSpec::from_json_str("{\"simulation\": {}}").is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn from_json_str(text: &str) -> Result<Self, SpecTextError> {
        Self::from_text(text, SpecFormat::Json)
    }

    /// The specification of `text` in `format`: bounded by [`MAX_INPUT_BYTES`], normalised as
    /// [`normalise`] does, parsed with every table refusing unknown keys.
    ///
    /// # Errors
    /// As [`PlantSpec::from_toml_str`].
    ///
    /// # Example
    /// ```
    /// use ttas::spec::{PlantSpec, SpecFormat};
    /// let toml = "\u{feff}[simulation]\r\nduration = 1.0\r\n[hoist]\r\nkind = \"constant\"\r\n\
    ///             length = 1.0\r\n[ship]\r\nkind = \"still\"\r\n[controller]\r\nkind = \"none\"\r\n";
    /// let a = PlantSpec::from_text(toml, SpecFormat::Toml)?;
    /// let json = r#"{"simulation": {"duration": 1.0}, "hoist": {"kind": "constant", "length": 1.0},
    ///               "ship": {"kind": "still"}, "controller": {"kind": "none"}}"#;
    /// assert_eq!(a, PlantSpec::from_text(json, SpecFormat::Json)?);
    /// # Ok::<(), ttas::spec::SpecTextError>(())
    /// ```
    pub fn from_text(text: &str, format: SpecFormat) -> Result<Self, SpecTextError> {
        if text.len() as u64 > MAX_INPUT_BYTES {
            return Err(SpecTextError::TooLarge {
                len: text.len(),
                max: MAX_INPUT_BYTES,
            });
        }
        let text = normalise(text.to_owned());
        match format {
            SpecFormat::Toml => toml::from_str(&text).map_err(|e| {
                let (line, column) = match e.span() {
                    Some(span) => {
                        let (l, c) = line_col(&text, span.start);
                        (Some(l), Some(c))
                    }
                    None => (None, None),
                };
                SpecTextError::Syntax {
                    format,
                    line,
                    column,
                    message: e.message().trim().replace('\n', " "),
                }
            }),
            SpecFormat::Json => serde_json::from_str(&text).map_err(|e| {
                // serde_json's message carries " at line L column C": kept in the fields.
                let message = e.to_string();
                let message = match message.rfind(" at line ") {
                    Some(i) if e.line() > 0 => message[..i].to_owned(),
                    _ => message,
                };
                SpecTextError::Syntax {
                    format,
                    line: (e.line() > 0).then_some(e.line()),
                    column: (e.line() > 0).then_some(e.column()),
                    message,
                }
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns_are_one_based() {
        assert_eq!(line_col("ab\ncd", 0), (1, 1));
        assert_eq!(line_col("ab\ncd", 4), (2, 2));
        assert_eq!(line_col("ab\ncd", 99), (2, 3));
    }

    #[test]
    fn json_errors_name_the_line() {
        let e = PlantSpec::from_json_str("{\n  \"simulation\": {\"duration\": 1.0, \"x\": 1}\n}")
            .unwrap_err();
        match e {
            SpecTextError::Syntax {
                format: SpecFormat::Json,
                line: Some(2),
                message,
                ..
            } => assert!(message.starts_with("unknown field `x`"), "{message}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_missing_table_is_named() {
        let e = PlantSpec::from_toml_str("[simulation]\nduration = 1.0\n").unwrap_err();
        assert!(e.to_string().contains("missing field `hoist`"), "{e}");
    }
}
