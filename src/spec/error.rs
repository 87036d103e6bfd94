//! What building a plant specification refuses, and where: [`SpecError`] names the key path
//! (`actuator.tau`) and holds the [`Problem`], which wraps the library's own error
//! ([`ParamError`], [`WaveError`], a record or I/O error) where there is one.

use core::fmt;

use crate::validate::{ParamError, Readable};
use crate::waves::WaveError;

#[cfg(feature = "std")]
use crate::ship::RecordError;
#[cfg(feature = "std")]
use std::path::{Path, PathBuf};

/// A key of a plant specification: a table (`ship`) or a key in it (`ship.omega_max`), as
/// the scenario file writes it.
///
/// # Example
/// ```
/// use ttas::spec::KeyPath;
/// assert_eq!(KeyPath::new("actuator", "tau").to_string(), "actuator.tau");
/// assert_eq!(KeyPath::table("ship").to_string(), "ship");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct KeyPath {
    table: &'static str,
    key: Option<&'static str>,
}

impl KeyPath {
    /// The key `key` of table `table`.
    #[must_use]
    pub const fn new(table: &'static str, key: &'static str) -> Self {
        Self {
            table,
            key: Some(key),
        }
    }
    /// A whole table.
    #[must_use]
    pub const fn table(table: &'static str) -> Self {
        Self { table, key: None }
    }
    /// The table's name.
    #[must_use]
    pub fn table_name(&self) -> &'static str {
        self.table
    }
    /// The key's name within its table (`None` for a whole table).
    #[must_use]
    pub fn key_name(&self) -> Option<&'static str> {
        self.key
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.key {
            Some(k) => write!(f, "{}.{k}", self.table),
            None => f.write_str(self.table),
        }
    }
}

/// A plant specification refused by [`PlantSpec::build`](super::PlantSpec::build): the key at
/// fault and what is wrong with it.
///
/// Its `Display` is ``key `K`: what was expected``; [`SpecError::problem`]'s alone is the
/// message without the key, and, for a file the spec names (an RAO table, a motion record),
/// [`SpecError::file`] and [`SpecError::line`] locate the fault in that file.
///
/// # Example
/// ```
/// use ttas::spec::{KeyPath, PlantSpec};
/// let text = r#"
///     [simulation]
///     duration = 1.0
///     [hoist]
///     kind = "constant"
///     length = 1.2
///     [ship]
///     kind = "still"
///     [controller]
///     kind = "none"
///     [actuator]
///     tau = -0.1
/// "#;
/// let spec: PlantSpec = toml::from_str(text)?;
/// let e = spec.build(std::path::Path::new(".")).unwrap_err();
/// assert_eq!(e.key(), KeyPath::new("actuator", "tau"));
/// assert_eq!(e.to_string(), "key `actuator.tau`: expected a number > 0, got -0.1");
/// assert!(matches!(e.param_error(), Some(ttas::ParamError::NotPositive { field: "tau", .. })));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, thiserror::Error)]
#[error("key `{key}`: {problem}")]
pub struct SpecError {
    key: KeyPath,
    #[source]
    problem: Problem,
}

impl SpecError {
    /// The error at `key`.
    #[must_use]
    pub fn new(key: KeyPath, problem: Problem) -> Self {
        Self { key, problem }
    }
    /// The key at fault.
    #[must_use]
    pub fn key(&self) -> KeyPath {
        self.key
    }
    /// What is wrong (its `Display` is the message without the key).
    #[must_use]
    pub fn problem(&self) -> &Problem {
        &self.problem
    }
    /// The library's parameter error, when a constructor refused the value.
    #[must_use]
    pub fn param_error(&self) -> Option<ParamError> {
        match self.problem {
            Problem::Param { error, .. } => Some(error),
            _ => None,
        }
    }
    /// The file at fault when it is one the spec names (an RAO table, a motion record).
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[must_use]
    pub fn file(&self) -> Option<&Path> {
        match &self.problem {
            Problem::Read { path, .. }
            | Problem::RaoFile { path, .. }
            | Problem::Record { path, .. }
            | Problem::RecordTooShort { path, .. } => Some(path),
            _ => None,
        }
    }
    /// The 1-based line of [`SpecError::file`] at fault, when known.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[must_use]
    pub fn line(&self) -> Option<usize> {
        match &self.problem {
            Problem::RaoFile { error, .. } => wave_line(error),
            Problem::Record { error, .. } => record_line(error),
            _ => None,
        }
    }
}

/// What is wrong with a key's value. The `Display` of each is the message, in the file's
/// terms (a `_deg` key's value and range in degrees).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Problem {
    /// A library constructor refused the value.
    #[error("{}", param_message(.error, .key, .other))]
    Param {
        /// The constructor's error.
        #[source]
        error: ParamError,
        /// The key the library field is read from.
        key: KeyPath,
        /// For [`ParamError::Inconsistent`]: the key of the other field, in the same table.
        other: &'static str,
    },
    /// `simulation.duration` outside `(0, 86400]` s.
    #[error("expected a number in (0, 86400] s, got {}", Readable(*.value))]
    Duration {
        /// The value given.
        value: f64,
    },
    /// The duration is not a whole number of controller periods.
    #[error(
        "expected a whole number of controller periods ({} s), got {} s",
        Readable(*.period), Readable(*.duration)
    )]
    NotWholePeriods {
        /// The duration \[s\].
        duration: f64,
        /// The controller period \[s\].
        period: f64,
    },
    /// Not a finite number.
    #[error("expected a finite number, got {}", Readable(*.value))]
    NotFinite {
        /// The value given.
        value: f64,
    },
    /// Not a number > 0.
    #[error("expected a number > 0, got {}", Readable(*.value))]
    NotPositive {
        /// The value given.
        value: f64,
    },
    /// Outside `[min, max]`.
    #[error(
        "expected a number in [{}, {}], got {}",
        Readable(*.min), Readable(*.max), Readable(*.value)
    )]
    OutOfRange {
        /// The value given.
        value: f64,
        /// Lowest accepted.
        min: f64,
        /// Highest accepted.
        max: f64,
    },
    /// A count above its limit.
    #[error("expected at most {max}, got {value}")]
    TooMany {
        /// The count given.
        value: usize,
        /// The limit.
        max: usize,
    },
    /// Keys that exclude each other, or a key of another variant (the message says which).
    #[error("{0}")]
    Conflict(&'static str),
    /// A linear hoist profile shorter than 0.05 m before the run ends.
    #[error(
        "the rope length reaches {} m at the end of the run; expected it to stay above \
         0.05 m",
        Readable(*.end)
    )]
    HoistTooShort {
        /// The length at the end of the run \[m\].
        end: f64,
    },
    /// A key of the other integrator kind.
    #[error("`{key}` applies to kind = \"{owner}\", but the integrator is {this}")]
    OtherIntegrator {
        /// The key given.
        key: &'static str,
        /// The kind it belongs to.
        owner: &'static str,
        /// The integrator chosen, in words.
        this: &'static str,
    },
    /// An RK4 step that does not divide the controller period.
    #[error(
        "expected the controller period {} s divided by a whole number, got {} s",
        Readable(*.period), Readable(*.step)
    )]
    StepNotDividing {
        /// The controller period \[s\].
        period: f64,
        /// The step \[s\].
        step: f64,
    },
    /// A key of the typical sensor suite with perfect sensing.
    #[error(
        "`{key}` applies to suite = \"typical\", but the sensing is perfect (the default suite)"
    )]
    TypicalOnly {
        /// The key given.
        key: &'static str,
    },
    /// An output rate that is not the controller rate divided by a whole number.
    #[error(
        "expected the controller rate {} Hz divided by a whole number, got {}",
        Readable(*.controller_rate), Readable(*.rate)
    )]
    OutputRate {
        /// The controller rate \[Hz\].
        controller_rate: f64,
        /// The rate given \[Hz\].
        rate: f64,
    },
    /// A winch key with ideal actuators.
    #[error(
        "`{key}` is a winch parameter, but simulation.actuators = \"ideal\" (no winch \
         dynamics); remove it or use actuators = \"winch\""
    )]
    WinchKey {
        /// The key given.
        key: &'static str,
    },
    /// A law with memory evaluated continuously.
    #[error(
        "controller \"{law}\" keeps state between samples and cannot be evaluated \
         continuously; law = \"continuous\" takes none, pretension, line_damper or air_damping"
    )]
    NotMemoryless {
        /// The law's name.
        law: &'static str,
    },
    /// A sea component outside the RAO table's band.
    #[error(
        "expected a band within the RAO table's [{}, {}] rad/s, got a component at \
         {} rad/s",
        Readable(*.min), Readable(*.max), Readable(*.value)
    )]
    OutsideRaoBand {
        /// The component's frequency \[rad/s\].
        value: f64,
        /// The table's lowest frequency.
        min: f64,
        /// The table's highest frequency.
        max: f64,
    },
    /// The sea state or the vessel motion could not be formed.
    #[error("{0}")]
    Wave(#[source] WaveError),
    /// A key only the rigid payload reads, given with `payload.model = "point_mass"`.
    #[error("`{key}` applies to the rigid payload (`payload.model = \"rigid\"`), but the payload is the point mass")]
    RigidOnly {
        /// The key.
        key: &'static str,
    },
    /// A required key left out.
    #[error("`{key}` is required here")]
    Missing {
        /// The key.
        key: &'static str,
    },
    /// The spec names a file, but it is built without a base directory
    /// ([`PlantSpec::build_in_memory`](super::PlantSpec::build_in_memory)).
    #[error("names a file, but the spec is built without a directory to read it from")]
    NeedsFiles,
    /// An unknown damping case of the sample barge.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[error("expected `potential_only` or `roll_5pct_critical`, got `{case}`")]
    UnknownDampingCase {
        /// The case given.
        case: String,
    },
    /// A file the spec names cannot be read.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[error("cannot read: {error}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS's error.
        #[source]
        error: std::io::Error,
    },
    /// A malformed RAO table.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[error("{error}")]
    RaoFile {
        /// The file.
        path: PathBuf,
        /// The loader's error.
        #[source]
        error: WaveError,
    },
    /// A malformed motion record.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[error("{error}")]
    Record {
        /// The file.
        path: PathBuf,
        /// The loader's error.
        #[source]
        error: RecordError,
    },
    /// A motion record that does not cover the run.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[error(
        "expected a record covering the run [0, {}] s, got [{}, {}] s",
        Readable(*.duration), Readable(*.start), Readable(*.end)
    )]
    RecordTooShort {
        /// The file.
        path: PathBuf,
        /// The run's duration \[s\].
        duration: f64,
        /// The record's first time \[s\].
        start: f64,
        /// The record's last time \[s\].
        end: f64,
    },
}

/// A [`ParamError`] in the file's terms: the value (and range) in degrees for a `_deg` key,
/// the other key of an inconsistent pair named as the file writes it.
struct ParamMessage<'a> {
    error: &'a ParamError,
    key: &'a KeyPath,
    other: &'a &'static str,
}

fn param_message<'a>(
    error: &'a ParamError,
    key: &'a KeyPath,
    other: &'a &'static str,
) -> ParamMessage<'a> {
    ParamMessage { error, key, other }
}

impl fmt::Display for ParamMessage<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.key.key.unwrap_or("?");
        let deg = name.ends_with("_deg");
        let v = |x: f64| {
            Readable(if deg {
                // Round away the radian round trip (119.99999999999999 → 120).
                num_traits::Float::round(x.to_degrees() * 1e9) / 1e9
            } else {
                x
            })
        };
        match *self.error {
            ParamError::NotFinite { value, .. } => {
                write!(f, "expected a finite number, got {}", v(value))
            }
            ParamError::NotPositive { value, .. } => {
                write!(f, "expected a number > 0, got {}", v(value))
            }
            ParamError::Negative { value, .. } => {
                write!(f, "expected a number >= 0, got {}", v(value))
            }
            ParamError::NotAbove { value, min, .. } => {
                write!(f, "expected a number > {}, got {}", v(min), v(value))
            }
            ParamError::OutOfRange {
                value, min, max, ..
            } => write!(
                f,
                "expected a number in [{}, {}], got {}",
                v(min),
                v(max),
                v(value)
            ),
            ParamError::Inconsistent {
                value, other_value, ..
            } => write!(
                f,
                "{} is inconsistent with `{}.{}` = {} (expected {name} <= {})",
                v(value),
                self.key.table,
                self.other,
                Readable(other_value),
                self.other
            ),
        }
    }
}

/// A [`ParamError`] raised while building `table`: the library field is mapped to the file's
/// key through `keys` (`(library field, key)`; a field not listed is its own key).
pub(super) fn param(
    table: &'static str,
    keys: &'static [(&'static str, &'static str)],
    error: ParamError,
) -> SpecError {
    let field = match error {
        ParamError::NotFinite { field, .. }
        | ParamError::NotPositive { field, .. }
        | ParamError::Negative { field, .. }
        | ParamError::OutOfRange { field, .. }
        | ParamError::NotAbove { field, .. }
        | ParamError::Inconsistent { field, .. } => field,
    };
    let mapped = |f: &'static str| keys.iter().find(|(l, _)| *l == f).map_or(f, |(_, k)| *k);
    let other = match error {
        ParamError::Inconsistent { other, .. } => mapped(other),
        _ => "",
    };
    let key = KeyPath::new(table, mapped(field));
    SpecError::new(key, Problem::Param { error, key, other })
}

#[cfg(feature = "std")]
fn record_line(e: &RecordError) -> Option<usize> {
    use RecordError as R;
    match *e {
        R::BadColumn { line, .. }
        | R::MissingField { line, .. }
        | R::ExtraField { line }
        | R::BadNumber { line, .. }
        | R::NotFinite { line, .. }
        | R::NonMonotone { line, .. }
        | R::AngleOutOfRange { line, .. } => Some(line),
        _ => None,
    }
}

#[cfg(feature = "std")]
fn wave_line(e: &WaveError) -> Option<usize> {
    match *e {
        WaveError::MissingField { line, .. }
        | WaveError::BadNumber { line, .. }
        | WaveError::NotFinite { line, .. }
        | WaveError::Negative { line, .. }
        | WaveError::UnknownDof { line }
        | WaveError::UnknownUnit { line }
        | WaveError::BadColumn { line, .. }
        | WaveError::SameHeading { line, .. }
        | WaveError::NonMonotone { line, .. }
        | WaveError::Duplicate { line } => Some(line),
        _ => None,
    }
}
