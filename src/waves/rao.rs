//! RAO tables: loading a long-format CSV (one row per ω, heading, DOF), conventions made
//! explicit ([`RaoFormat`]), and bilinear interpolation in frequency and heading, of the
//! modulus and the unwrapped phase or of the complex value ([`RaoInterpolation`]).
//!
//! ```text
//! columns: omega_rad_s, heading_deg, dof, amplitude, [amplitude_unit], phase_rad | phase_deg,
//!          [damping_case]
//! stored:  H = s_basis · s_unit · |RAO| · e^{∓iε}     (− for a lag, + for a lead)
//!          s_basis = 1 (per amplitude) or 2 (per height);  s_unit = 1 (m/m, rad/m), π/180 (deg/m)
//! heading: β = heading_deg (towards)  or  heading_deg + 180° (coming from), in radians
//! H(ω, β) = bilinear in (ω, β) of |H| and of arg H unwrapped     (RaoInterpolation::ModulusPhase)
//!         = bilinear in (ω, β) of the complex values             (RaoInterpolation::Complex)
//! ```
//!
//! Between two nodes `H0 = m0 e^{iφ0}`, `H1 = m1 e^{iφ1}` at weight `f ∈ [0, 1]`:
//!
//! ```text
//! ModulusPhase:  m = (1 − f) m0 + f m1,   φ = φ0 + f · wrap(φ1 − φ0),   wrap(d) ∈ (−π, π]
//! Complex:       H = (1 − f) H0 + f H1
//! ```
//!
//! (the phase of a zero node is taken from the other node). Across a lightly damped resonance
//! the phase turns by up to π between two nodes; the complex chord then cuts inside the circle
//! and `|H|` dips between the nodes (on the sample barge's 0.05 rad/s table, roll between 0.7
//! and 1.1 rad/s: by up to 7.4 % in beam seas, where the phase turns by up to 0.78 rad per node,
//! and 28 % at 135°, up to 1.52 rad per node), while the modulus–phase form keeps `|H|` on the
//! line between the node moduli, as the panel-code post-processors (and the tools that read
//! their tables) do. Measurements against a table refined at the resonance: `docs/waves.md`,
//! "RAO interpolation".
//!
//! With [`Symmetry::PortStarboard`] a table given on 0°–180° is mirrored to 180°–360°
//! (`β → −β`; surge, heave, pitch kept, sway, roll, yaw negated) and the heading axis becomes
//! periodic. Look-ups outside the frequency range (or outside the heading range of a
//! non-periodic table) are errors, not extrapolations.

use std::collections::{BTreeSet, HashMap, HashSet};
use std::vec::Vec;

use nalgebra::{Complex, Vector3};

use crate::scalar::{lit, Scalar};
use crate::validate::check;

use super::response::{Dof, ResponseModel};
use super::WaveError;

/// Largest RAO magnitude accepted on load, after unit conversion and the per-height factor:
/// 1e3 (m/m or rad/m). Real RAOs stay below about 10 (roll at an undamped resonance); the
/// bound keeps every product with a wave amplitude finite in `f32`.
pub const MAX_RAO: f64 = 1.0e3;

/// Largest `|heading|` \[rad\] a [`RaoTable`] look-up accepts: 1e6 (beyond, the reduction to
/// the table's circle is dominated by rounding); larger ones are [`WaveError::OutOfTable`].
pub const MAX_HEADING: f64 = 1.0e6;

/// Largest coordinate of [`RaoFormat::reference_point`] accepted: 1e6 m.
pub const MAX_REFERENCE: f64 = 1.0e6;

/// The sample table shipped in `data/raos_barge80.csv` (see `data/README.md`).
const SAMPLE_CSV: &str = include_str!("../../data/raos_barge80.csv");

/// Unit of rotational RAOs when the table has no `amplitude_unit` column.
///
/// # Example
/// ```
/// assert_eq!(ttas::waves::AngleUnit::default(), ttas::waves::AngleUnit::DegPerMetre);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum AngleUnit {
    /// deg/m (the sample table's).
    #[default]
    DegPerMetre,
    /// rad/m.
    RadPerMetre,
}

/// Sign convention of the tabulated phase.
///
/// # Example
/// ```
/// assert_eq!(ttas::waves::PhaseConvention::default(), ttas::waves::PhaseConvention::Lag);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum PhaseConvention {
    /// `x = a|H| cos(ωt − ε)`: ε > 0 is a lag (Capytaine, the sample table).
    #[default]
    Lag,
    /// `x = a|H| cos(ωt + ε)`: ε > 0 is a lead (WAMIT style).
    Lead,
}

/// Meaning of the tabulated heading.
///
/// # Example
/// ```
/// assert_eq!(ttas::waves::HeadingConvention::default(), ttas::waves::HeadingConvention::Towards);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum HeadingConvention {
    /// Direction the waves travel towards, from +X towards +Y (the sample table's).
    #[default]
    Towards,
    /// Direction the waves come from, from +X towards +Y.
    ComingFrom,
}

/// How a [`RaoTable`] interpolates between its nodes (equations in the
/// [module docs](self)).
///
/// # Example
/// ```
/// use ttas::waves::RaoInterpolation;
/// assert_eq!(RaoInterpolation::default(), RaoInterpolation::ModulusPhase);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum RaoInterpolation {
    /// Bilinear in the modulus and in the unwrapped phase (the default).
    #[default]
    ModulusPhase,
    /// Bilinear in the complex value (real and imaginary parts).
    Complex,
}

/// `(1 − f) a + f b` on modulus–phase pairs, the phase along the shorter arc; a zero node takes
/// the other node's phase.
#[inline]
fn polar_lerp<T: Scalar>(a: (T, T), b: (T, T), f: T) -> (T, T) {
    let (ma, mut pa) = a;
    let (mb, mut pb) = b;
    if ma.is_zero() {
        pa = pb;
    }
    if mb.is_zero() {
        pb = pa;
    }
    let two_pi = T::two_pi();
    let mut d = pb - pa;
    d -= two_pi * (d / two_pi).round();
    (ma * (T::one() - f) + mb * f, pa + d * f)
}

/// Hull symmetry used to extend a half table.
///
/// # Example
/// ```
/// assert_eq!(ttas::waves::Symmetry::default(), ttas::waves::Symmetry::None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Symmetry {
    /// Use the tabulated headings only.
    #[default]
    None,
    /// Mirror about the XZ plane (port–starboard symmetric hull).
    PortStarboard,
}

/// How to read an RAO table. [`RaoFormat::sample`] gives the sample file's conventions.
///
/// # Example
/// ```
/// let f = ttas::waves::RaoFormat::sample();
/// assert_eq!(f.damping_case, Some("roll_5pct_critical"));
/// assert!(!f.per_wave_height);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaoFormat<'a> {
    /// `true` if the amplitudes are per metre of wave *height* (they are then doubled to per
    /// metre of amplitude); `false` (the sample's) for per metre of amplitude.
    pub per_wave_height: bool,
    /// Rotation unit when the file has no `amplitude_unit` column.
    pub rotation_unit: AngleUnit,
    /// Phase sign convention.
    pub phase: PhaseConvention,
    /// Heading convention.
    pub heading: HeadingConvention,
    /// Keep only rows with this `damping_case` (ignored if the column is absent). The rows of
    /// the other cases are checked all the same (numbers, units, DOF, ranges): a file is
    /// valid or not whichever case is read from it.
    pub damping_case: Option<&'a str>,
    /// The point the translation RAOs refer to, in table coordinates \[m\].
    pub reference_point: [f64; 3],
    /// Symmetry used to extend the heading range.
    pub symmetry: Symmetry,
}

impl RaoFormat<'static> {
    /// The sample table's conventions: per unit amplitude, deg/m, phase lag, heading towards,
    /// `roll_5pct_critical`, reference point = CoG `(0, 0, −2)` m, port–starboard symmetry.
    #[must_use]
    pub fn sample() -> Self {
        Self {
            per_wave_height: false,
            rotation_unit: AngleUnit::DegPerMetre,
            phase: PhaseConvention::Lag,
            heading: HeadingConvention::Towards,
            damping_case: Some("roll_5pct_critical"),
            reference_point: [0.0, 0.0, -2.0],
            symmetry: Symmetry::PortStarboard,
        }
    }
}

/// An RAO file that could not be loaded: its path and what was wrong
/// ([`RaoTable::from_csv_file`]).
///
/// # Example
/// See [`RaoTable::from_csv_file`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("RAO table `{}`: {error}", path.display())]
pub struct RaoFileError {
    /// The file named by the caller.
    pub path: std::path::PathBuf,
    /// What was wrong with it (the line and column for a content error).
    pub error: WaveError,
}

/// The columns an RAO table may have (any other header name is refused).
pub const RAO_COLUMNS: [&str; 8] = [
    "omega_rad_s",
    "heading_deg",
    "dof",
    "amplitude",
    "amplitude_unit",
    "phase_rad",
    "phase_deg",
    "damping_case",
];

/// The lines of `text` with their 1-based numbers, each line ended by `\n`, `\r\n` or a lone
/// `\r` (classic Mac OS), so a file with any of the three line endings (or a mix) reads alike.
fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut rest = Some(text);
    let mut n = 0;
    core::iter::from_fn(move || {
        let r = rest?;
        n += 1;
        match r.find(['\n', '\r']) {
            Some(i) => {
                let skip = if r[i..].starts_with("\r\n") { 2 } else { 1 };
                rest = Some(&r[i + skip..]);
                Some((n, &r[..i]))
            }
            None => {
                rest = None;
                (!r.is_empty()).then_some((n, r))
            }
        }
    })
}

/// A validated RAO table on a regular (ω, heading) grid; a [`ResponseModel`].
///
/// # Example
/// ```
/// use ttas::waves::{Dof, RaoTable, ResponseModel};
/// let t = RaoTable::<f64>::sample_barge()?;
/// let beam = t.response(0.9, 90f64.to_radians())?;
/// let head = t.response(0.9, 180f64.to_radians())?;
/// assert!(beam[Dof::Roll.index()].norm() > 0.3);         // ≈ 21 deg/m at resonance
/// assert!(head[Dof::Roll.index()].norm() < 1e-12);       // forbidden by symmetry
/// # Ok::<(), ttas::waves::WaveError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RaoTable<T: Scalar> {
    omegas: Vec<T>,
    /// Ascending, radians, within `[h0, h0 + 2π)`.
    headings: Vec<T>,
    periodic: bool,
    /// `values[ih * n_omega + iw]`.
    values: Vec<[Complex<T>; 6]>,
    reference: Vector3<T>,
    interpolation: RaoInterpolation,
}

struct Columns {
    omega: usize,
    heading: usize,
    dof: usize,
    amplitude: usize,
    unit: Option<usize>,
    phase: usize,
    phase_deg: bool,
    case: Option<usize>,
}

struct Row {
    line: usize,
    omega: f64,
    heading: f64,
    dof: Dof,
    h: Complex<f64>,
}

fn field<'s>(
    fields: &[&'s str],
    idx: usize,
    line: usize,
    column: &'static str,
) -> Result<&'s str, WaveError> {
    fields
        .get(idx)
        .copied()
        .ok_or(WaveError::MissingField { line, column })
}

fn number(
    fields: &[&str],
    idx: usize,
    line: usize,
    column: &'static str,
) -> Result<f64, WaveError> {
    let s = field(fields, idx, line, column)?;
    let v: f64 = s
        .parse()
        .map_err(|_| WaveError::BadNumber { line, column })?;
    if !v.is_finite() {
        return Err(WaveError::NotFinite {
            line,
            column,
            value: v,
        });
    }
    Ok(v)
}

impl<T: Scalar> RaoTable<T> {
    /// The sample barge (`data/raos_barge80.csv`, embedded) with [`RaoFormat::sample`].
    ///
    /// # Errors
    /// None in practice (the embedded file is valid); kept fallible for uniformity.
    pub fn sample_barge() -> Result<Self, WaveError> {
        Self::from_csv_str(SAMPLE_CSV, &RaoFormat::sample())
    }

    /// The sample barge with a chosen `damping_case` (`potential_only` or
    /// `roll_5pct_critical`).
    ///
    /// # Errors
    /// [`WaveError::Empty`] for an unknown case.
    pub fn sample_barge_case(damping_case: &str) -> Result<Self, WaveError> {
        let mut f = RaoFormat::sample();
        f.damping_case = Some(damping_case);
        Self::from_csv_str(SAMPLE_CSV, &f)
    }

    /// Reads a CSV file (see [`RaoTable::from_csv_str`]).
    ///
    /// # Errors
    /// [`RaoFileError`]: the file's path with the [`WaveError`] of [`RaoTable::from_csv_str`],
    /// or [`WaveError::Unreadable`] with the operating system's error kind when the file cannot
    /// be read.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{RaoFormat, RaoTable, WaveError};
    /// let path = std::path::Path::new("no/such/raos.csv");
    /// let e = RaoTable::<f64>::from_csv_file(path, &RaoFormat::sample()).unwrap_err();
    /// assert_eq!(e.path, path);
    /// assert!(matches!(e.error, WaveError::Unreadable { .. }));
    /// assert!(e.to_string().starts_with("RAO table `no/such/raos.csv`: "));
    /// ```
    pub fn from_csv_file(
        path: &std::path::Path,
        format: &RaoFormat<'_>,
    ) -> Result<Self, RaoFileError> {
        let named = |error| RaoFileError {
            path: path.to_path_buf(),
            error,
        };
        let text = std::fs::read_to_string(path)
            .map_err(|e| named(WaveError::Unreadable { kind: e.kind() }))?;
        Self::from_csv_str(&text, format).map_err(named)
    }

    /// Parses a long-format CSV table: a header (the first line that is neither blank nor a
    /// `#` comment) naming columns of [`RAO_COLUMNS`] in any order, each once; blank lines and
    /// lines starting with `#` skipped. A leading UTF-8 byte-order mark is skipped and lines
    /// may end in `\n`, `\r\n` or `\r` (line numbers count each ending once).
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{RaoFormat, RaoTable, WaveError};
    /// let csv = "omega_rad_s,heading_deg,dof,amplitude,amp_unit,phase_rad\n";
    /// let e = RaoTable::<f64>::from_csv_str(csv, &RaoFormat::sample()).unwrap_err();
    /// assert_eq!(e, WaveError::BadColumn { line: 1, position: 5 }); // not `amplitude_unit`
    /// ```
    ///
    /// # Errors
    /// A [`WaveError`] naming the 1-based line and the column: an unknown, repeated or
    /// conflicting header column ([`WaveError::BadColumn`]), two headings naming one direction
    /// modulo 360° ([`WaveError::SameHeading`]), missing column or field,
    /// unparsable or non-finite number, negative amplitude or frequency, a frequency above
    /// [`MAX_OMEGA`](super::MAX_OMEGA) or an RAO magnitude above [`MAX_RAO`]
    /// ([`WaveError::TooLarge`]), a reference point coordinate beyond [`MAX_REFERENCE`]
    /// ([`WaveError::Param`]), grid values that coincide in `T`, unknown DOF or unit,
    /// frequencies not strictly increasing within a (heading, DOF) block, duplicates, a grid
    /// point lacking a DOF ([`WaveError::MissingDof`]), or no usable rows.
    pub fn from_csv_str(text: &str, format: &RaoFormat<'_>) -> Result<Self, WaveError> {
        for (field, x) in [
            "reference_point.x",
            "reference_point.y",
            "reference_point.z",
        ]
        .into_iter()
        .zip(format.reference_point)
        {
            check::in_range(field, x, -MAX_REFERENCE, MAX_REFERENCE)?;
        }
        // A byte-order mark (UTF-8 editors on Windows write one) is not part of the first name.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = numbered_lines(text);
        let (header_line, header) = loop {
            match lines.next() {
                Some((_, l)) if l.trim().is_empty() || l.trim_start().starts_with('#') => {}
                Some(numbered) => break numbered,
                None => return Err(WaveError::Empty),
            }
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        // Every name known and given once (a misspelt `amplitude_unit` would otherwise be
        // ignored and the rotations read in the format's default unit); `phase_rad` and
        // `phase_deg` exclude each other.
        for (i, n) in names.iter().enumerate() {
            let known = RAO_COLUMNS.iter().any(|c| n.eq_ignore_ascii_case(c));
            let repeated = names[..i].iter().any(|m| m.eq_ignore_ascii_case(n));
            let both_phases = n.eq_ignore_ascii_case("phase_deg")
                && names.iter().any(|m| m.eq_ignore_ascii_case("phase_rad"));
            if !known || repeated || both_phases {
                return Err(WaveError::BadColumn {
                    line: header_line,
                    position: i + 1,
                });
            }
        }
        let find = |c: &'static str| names.iter().position(|n| n.eq_ignore_ascii_case(c));
        let need = |c: &'static str| find(c).ok_or(WaveError::MissingColumn { column: c });
        let omega = need("omega_rad_s")?;
        let heading = need("heading_deg")?;
        let dof = need("dof")?;
        let amplitude = need("amplitude")?;
        let (phase, phase_deg) = match (find("phase_rad"), find("phase_deg")) {
            (Some(i), _) => (i, false),
            (None, Some(i)) => (i, true),
            (None, None) => {
                return Err(WaveError::MissingColumn {
                    column: "phase_rad",
                })
            }
        };
        let cols = Columns {
            omega,
            heading,
            dof,
            amplitude,
            unit: find("amplitude_unit"),
            phase,
            phase_deg,
            case: find("damping_case"),
        };
        let basis = if format.per_wave_height { 2.0 } else { 1.0 };
        let mut rows: Vec<Row> = Vec::new();
        let mut fields: Vec<&str> = Vec::new();
        // Raw heading (before the convention and the reduction modulo 360°) and line of each
        // reduced heading: two raw headings naming one direction (0° and 360°) are refused.
        let mut directions: HashMap<u64, (f64, usize)> = HashMap::new();
        for (line, raw) in lines {
            let l = raw.trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            // One buffer for every row (no allocation per line).
            fields.clear();
            fields.extend(l.split(',').map(str::trim));
            // Every row is checked in full, whichever damping case it belongs to: a bad value
            // in a case not selected is still a bad file (it was accepted unread).
            let selected = match (cols.case, format.damping_case) {
                (Some(ci), Some(want)) => field(&fields, ci, line, "damping_case")? == want,
                _ => true,
            };
            let omega = number(&fields, cols.omega, line, "omega_rad_s")?;
            if omega < 0.0 {
                return Err(WaveError::Negative {
                    line,
                    column: "omega_rad_s",
                    value: omega,
                });
            }
            if omega > super::MAX_OMEGA {
                return Err(WaveError::TooLarge {
                    line,
                    column: "omega_rad_s",
                    value: omega,
                    max: super::MAX_OMEGA,
                });
            }
            let heading = number(&fields, cols.heading, line, "heading_deg")?;
            let dof = Dof::from_name(field(&fields, cols.dof, line, "dof")?)
                .ok_or(WaveError::UnknownDof { line })?;
            let amp = number(&fields, cols.amplitude, line, "amplitude")?;
            if amp < 0.0 {
                return Err(WaveError::Negative {
                    line,
                    column: "amplitude",
                    value: amp,
                });
            }
            let unit_scale = match cols.unit {
                Some(ui) => {
                    let u = field(&fields, ui, line, "amplitude_unit")?;
                    let is = |name: &str| u.eq_ignore_ascii_case(name);
                    match (dof.is_rotation(), is("m/m"), is("deg/m"), is("rad/m")) {
                        (false, true, _, _) | (true, _, _, true) => 1.0,
                        (true, _, true, _) => core::f64::consts::PI / 180.0,
                        _ => return Err(WaveError::UnknownUnit { line }),
                    }
                }
                None => match (dof.is_rotation(), format.rotation_unit) {
                    (false, _) | (true, AngleUnit::RadPerMetre) => 1.0,
                    (true, AngleUnit::DegPerMetre) => core::f64::consts::PI / 180.0,
                },
            };
            let mut eps = number(
                &fields,
                cols.phase,
                line,
                if cols.phase_deg {
                    "phase_deg"
                } else {
                    "phase_rad"
                },
            )?;
            if cols.phase_deg {
                eps = eps.to_radians();
            }
            let arg = match format.phase {
                PhaseConvention::Lag => -eps,
                PhaseConvention::Lead => eps,
            };
            let mag = amp * unit_scale * basis;
            if mag > MAX_RAO {
                return Err(WaveError::TooLarge {
                    line,
                    column: "amplitude",
                    value: mag,
                    max: MAX_RAO,
                });
            }
            if !selected {
                continue;
            }
            let mut hdg = heading;
            if format.heading == HeadingConvention::ComingFrom {
                hdg += 180.0;
            }
            hdg = hdg.rem_euclid(360.0);
            // −0° and 0° are one direction (rem_euclid keeps the sign of a zero); headings are
            // finite, so `first − heading = 0` is equality with −0 = 0.
            if hdg == 0.0 {
                hdg = 0.0;
            }
            match directions.get(&hdg.to_bits()) {
                Some(&(first, first_line)) if first - heading != 0.0 => {
                    return Err(WaveError::SameHeading {
                        line,
                        heading_deg: heading,
                        other_deg: first,
                        other_line: first_line,
                    });
                }
                Some(_) => {}
                None => {
                    directions.insert(hdg.to_bits(), (heading, line));
                }
            }
            rows.push(Row {
                line,
                omega,
                heading: hdg,
                dof,
                h: Complex::new(mag * arg.cos(), mag * arg.sin()),
            });
        }
        Self::from_rows(&rows, format)
    }

    fn from_rows(rows: &[Row], format: &RaoFormat<'_>) -> Result<Self, WaveError> {
        // Frequencies strictly increasing within each (heading, dof) block, in file order.
        // A hash map keyed by the block: linear in the number of rows (a list searched per
        // row was quadratic in the number of headings).
        let mut last: HashMap<(u64, usize), f64> = HashMap::new();
        for r in rows {
            let key = (r.heading.to_bits(), r.dof.index());
            match last.get_mut(&key) {
                Some(entry) => {
                    if r.omega.to_bits() == entry.to_bits() {
                        return Err(WaveError::Duplicate { line: r.line });
                    }
                    if r.omega <= *entry {
                        return Err(WaveError::NonMonotone {
                            line: r.line,
                            column: "omega_rad_s",
                            value: r.omega,
                            previous: *entry,
                        });
                    }
                    *entry = r.omega;
                }
                None => {
                    last.insert(key, r.omega);
                }
            }
        }
        let mut omegas: Vec<f64> = rows.iter().map(|r| r.omega).collect();
        omegas.sort_by(f64::total_cmp);
        omegas.dedup_by(|a, b| a.to_bits() == b.to_bits());
        let mut headings: Vec<f64> = rows.iter().map(|r| r.heading).collect();
        headings.sort_by(f64::total_cmp);
        headings.dedup_by(|a, b| a.to_bits() == b.to_bits());
        if omegas.len() < 2 || headings.is_empty() {
            return Err(WaveError::Empty);
        }
        // The grid values must stay distinct in `T` (an f32 table cannot tell 0.5 from
        // 0.5 + 1e-9 rad/s: equal neighbours would divide by zero in the interpolation).
        for (axis, column) in [(&omegas, "omega_rad_s"), (&headings, "heading_deg")] {
            for w in axis.windows(2) {
                let to_t = |x: f64| {
                    if column == "heading_deg" {
                        lit::<T>(x.to_radians())
                    } else {
                        lit::<T>(x)
                    }
                };
                if to_t(w[1]) <= to_t(w[0]) {
                    let pick = |r: &Row| {
                        if column == "heading_deg" {
                            r.heading
                        } else {
                            r.omega
                        }
                    };
                    let line = rows
                        .iter()
                        .find(|r| pick(r).to_bits() == w[1].to_bits())
                        .map_or(0, |r| r.line);
                    return Err(WaveError::NonMonotone {
                        line,
                        column,
                        value: w[1],
                        previous: w[0],
                    });
                }
            }
        }
        let nw = omegas.len();
        // Duplicates are refused above, so the rows fill distinct cells: a complete grid has
        // exactly nw · nh · 6 rows. Check before allocating (a diagonal table of n rows would
        // otherwise ask for n² cells).
        let full = nw
            .checked_mul(headings.len())
            .and_then(|c| c.checked_mul(6));
        if full != Some(rows.len()) {
            let present: HashSet<(usize, usize, usize)> = rows
                .iter()
                .map(|r| {
                    (
                        headings.partition_point(|h| *h < r.heading),
                        omegas.partition_point(|w| *w < r.omega),
                        r.dof.index(),
                    )
                })
                .collect();
            for (ih, h) in headings.iter().enumerate() {
                for (iw, w) in omegas.iter().enumerate() {
                    for d in Dof::ALL {
                        if !present.contains(&(ih, iw, d.index())) {
                            return Err(WaveError::MissingDof {
                                dof: d.name(),
                                omega: *w,
                                heading_deg: *h,
                            });
                        }
                    }
                }
            }
        }
        let nan = Complex::new(f64::NAN, f64::NAN);
        let mut grid = vec![[nan; 6]; nw * headings.len()];
        for r in rows {
            // Both searches succeed: the grids were built from these very rows.
            let iw = omegas.partition_point(|w| *w < r.omega);
            let ih = headings.partition_point(|h| *h < r.heading);
            if let Some(cell) = grid.get_mut(ih * nw + iw) {
                cell[r.dof.index()] = r.h;
            }
        }
        for (ih, h) in headings.iter().enumerate() {
            for (iw, w) in omegas.iter().enumerate() {
                for d in Dof::ALL {
                    if grid[ih * nw + iw][d.index()].re.is_nan() {
                        return Err(WaveError::MissingDof {
                            dof: d.name(),
                            omega: *w,
                            heading_deg: *h,
                        });
                    }
                }
            }
        }
        // Mirror a port–starboard symmetric hull: β → 360° − β. Existing headings are found
        // by binary search, added ones in an ordered set (headings are ≥ 0, so their bit
        // patterns order like the values): n log n.
        if format.symmetry == Symmetry::PortStarboard {
            const TOL: f64 = 1e-9;
            let near_sorted = |axis: &[f64], m: f64| {
                let i = axis.partition_point(|x| *x <= m - TOL);
                axis.get(i).is_some_and(|x| (x - m).abs() < TOL)
            };
            let mut added: BTreeSet<u64> = BTreeSet::new();
            let mut extra: Vec<(f64, Vec<[Complex<f64>; 6]>)> = Vec::new();
            for (ih, h) in headings.iter().enumerate() {
                let m = (360.0 - h).rem_euclid(360.0);
                let lo = (m - TOL).max(0.0).to_bits();
                let exists = near_sorted(&headings, m)
                    || added
                        .range(lo..)
                        .next()
                        .is_some_and(|x| (f64::from_bits(*x) - m).abs() < TOL);
                if !exists {
                    let block = grid[ih * nw..(ih + 1) * nw]
                        .iter()
                        .map(|c| {
                            let mut c = *c;
                            for d in [Dof::Sway, Dof::Roll, Dof::Yaw] {
                                c[d.index()] = -c[d.index()];
                            }
                            c
                        })
                        .collect();
                    added.insert(m.to_bits());
                    extra.push((m, block));
                }
            }
            let mut all: Vec<(f64, Vec<[Complex<f64>; 6]>)> = headings
                .iter()
                .enumerate()
                .map(|(ih, h)| (*h, grid[ih * nw..(ih + 1) * nw].to_vec()))
                .chain(extra)
                .collect();
            all.sort_by(|a, b| a.0.total_cmp(&b.0));
            headings = all.iter().map(|a| a.0).collect();
            grid = all.into_iter().flat_map(|a| a.1).collect();
            // Mirrored headings may fall within one `T` ulp of a tabulated one.
            for w in headings.windows(2) {
                if lit::<T>(w[1].to_radians()) <= lit::<T>(w[0].to_radians()) {
                    return Err(WaveError::NonMonotone {
                        line: 0,
                        column: "heading_deg",
                        value: w[1],
                        previous: w[0],
                    });
                }
            }
        }
        // Periodic if the wrap-around gap is no larger than the largest interior gap.
        let max_gap = headings
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0_f64, f64::max);
        let (h0, hn) = (headings[0], headings[headings.len() - 1]);
        let wrap_gap = h0 + 360.0 - hn;
        let periodic = headings.len() >= 2 && wrap_gap <= max_gap + 1e-9;
        let c = |z: Complex<f64>| Complex::new(lit::<T>(z.re), lit::<T>(z.im));
        Ok(Self {
            omegas: omegas.into_iter().map(lit).collect(),
            headings: headings.into_iter().map(|h| lit(h.to_radians())).collect(),
            periodic,
            values: grid
                .into_iter()
                .map(|cell| {
                    [
                        c(cell[0]),
                        c(cell[1]),
                        c(cell[2]),
                        c(cell[3]),
                        c(cell[4]),
                        c(cell[5]),
                    ]
                })
                .collect(),
            reference: Vector3::new(
                lit(format.reference_point[0]),
                lit(format.reference_point[1]),
                lit(format.reference_point[2]),
            ),
            interpolation: RaoInterpolation::default(),
        })
    }

    /// The same table interpolating by `interpolation` (the default:
    /// [`RaoInterpolation::ModulusPhase`]).
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{Dof, RaoInterpolation, RaoTable, ResponseModel};
    /// let polar = RaoTable::<f64>::sample_barge()?;
    /// let complex = polar.clone().with_interpolation(RaoInterpolation::Complex);
    /// assert_eq!(complex.interpolation(), RaoInterpolation::Complex);
    /// // Between the nodes 0.90 and 0.95 rad/s, past the roll resonance, the complex chord
    /// // dips below both node moduli; the modulus–phase form stays between them.
    /// let beam = 90f64.to_radians();
    /// let roll = |t: &RaoTable<f64>, w: f64| t.response(w, beam).map(|h| h[Dof::Roll.index()].norm());
    /// let (lo, hi) = (roll(&polar, 0.90)?, roll(&polar, 0.95)?);
    /// let mid = roll(&polar, 0.925)?;
    /// assert!(mid <= lo.max(hi) && mid >= lo.min(hi));
    /// assert!(roll(&complex, 0.925)? < mid);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[must_use]
    pub fn with_interpolation(mut self, interpolation: RaoInterpolation) -> Self {
        self.interpolation = interpolation;
        self
    }

    /// How the table interpolates (example: [`RaoTable::with_interpolation`]).
    #[must_use]
    pub fn interpolation(&self) -> RaoInterpolation {
        self.interpolation
    }

    /// Tabulated frequencies [rad/s], ascending.
    #[must_use]
    pub fn omegas(&self) -> &[T] {
        &self.omegas
    }
    /// Tabulated headings \[rad\], ascending (after any symmetry extension).
    #[must_use]
    pub fn headings(&self) -> &[T] {
        &self.headings
    }
    /// `true` if the heading axis wraps around (full circle covered).
    #[must_use]
    pub fn is_periodic(&self) -> bool {
        self.periodic
    }

    fn cell(&self, ih: usize, iw: usize) -> [Complex<T>; 6] {
        let z = Complex::new(T::zero(), T::zero());
        self.values
            .get(ih * self.omegas.len() + iw)
            .copied()
            .unwrap_or([z; 6])
    }

    /// Bracketing index and weight on a sorted axis; `None` outside.
    fn bracket(axis: &[T], x: T) -> Option<(usize, T)> {
        let n = axis.len();
        if n == 0 || x < axis[0] || x > axis[n - 1] {
            return None;
        }
        if n == 1 {
            return Some((0, T::zero()));
        }
        let i = axis.partition_point(|a| *a <= x).clamp(1, n - 1) - 1;
        let w = (x - axis[i]) / (axis[i + 1] - axis[i]);
        Some((i, w))
    }
}

impl<T: Scalar> ResponseModel<T> for RaoTable<T> {
    fn response(&self, omega: T, heading: T) -> Result<[Complex<T>; 6], WaveError> {
        check::finite("omega", omega)?;
        check::finite("heading", heading)?;
        // Beyond ±MAX_HEADING the reduction to [h0, h0 + 2π) is dominated by rounding.
        if heading.abs() > lit::<T>(MAX_HEADING) {
            return Err(WaveError::OutOfTable {
                field: "heading",
                value: crate::scalar::to_f64(heading),
                min: -MAX_HEADING,
                max: MAX_HEADING,
            });
        }
        let nw = self.omegas.len();
        let (w_lo, w_hi) = (self.omegas[0], self.omegas[nw - 1]);
        let (iw, fw) = Self::bracket(&self.omegas, omega).ok_or(WaveError::OutOfTable {
            field: "omega",
            value: crate::scalar::to_f64(omega),
            min: crate::scalar::to_f64(w_lo),
            max: crate::scalar::to_f64(w_hi),
        })?;
        let nh = self.headings.len();
        let h0 = self.headings[0];
        // bring the heading into [h0, h0 + 2π)
        let two_pi = T::two_pi();
        let mut b = heading - h0;
        b -= two_pi * (b / two_pi).floor();
        b += h0;
        // A huge |heading| loses the reduction to rounding: refuse what did not land in
        // [h0, h0 + 2π] (only possible for |heading| beyond ~1e15 rad in f64).
        if !(b >= h0 && b <= h0 + two_pi) {
            return Err(WaveError::OutOfTable {
                field: "heading",
                value: crate::scalar::to_f64(heading),
                min: crate::scalar::to_f64(h0),
                max: crate::scalar::to_f64(h0 + two_pi),
            });
        }
        let (ih0, ih1, fh) = if self.periodic && b > self.headings[nh - 1] {
            let span = h0 + two_pi - self.headings[nh - 1];
            let f = (b - self.headings[nh - 1]) / span;
            (nh - 1, 0, f.min(T::one()))
        } else {
            // allow a tiny tolerance at the upper end of a non-periodic table
            let (i, f) = Self::bracket(&self.headings, b)
                .or_else(|| {
                    let eps = lit::<T>(1e-9);
                    let alt = b - two_pi;
                    if (alt - h0).abs() < eps {
                        Some((0, T::zero()))
                    } else {
                        None
                    }
                })
                .ok_or(WaveError::OutOfTable {
                    field: "heading",
                    value: crate::scalar::to_f64(heading),
                    min: crate::scalar::to_f64(h0),
                    max: crate::scalar::to_f64(self.headings[nh - 1]),
                })?;
            (i, (i + 1).min(nh - 1), f)
        };
        let iw1 = (iw + 1).min(nw - 1);
        let (a, bq, c, d) = (
            self.cell(ih0, iw),
            self.cell(ih0, iw1),
            self.cell(ih1, iw),
            self.cell(ih1, iw1),
        );
        let one = T::one();
        let mut out = [Complex::new(T::zero(), T::zero()); 6];
        match self.interpolation {
            RaoInterpolation::Complex => {
                for k in 0..6 {
                    let lo = a[k] * (one - fw) + bq[k] * fw;
                    let hi = c[k] * (one - fw) + d[k] * fw;
                    out[k] = lo * (one - fh) + hi * fh;
                }
            }
            RaoInterpolation::ModulusPhase => {
                let polar = |z: Complex<T>| (z.re.hypot(z.im), z.im.atan2(z.re));
                for k in 0..6 {
                    let lo = polar_lerp(polar(a[k]), polar(bq[k]), fw);
                    let hi = polar_lerp(polar(c[k]), polar(d[k]), fw);
                    let (m, phi) = polar_lerp(lo, hi, fh);
                    let (s, co) = phi.sin_cos();
                    out[k] = Complex::new(m * co, m * s);
                }
            }
        }
        Ok(out)
    }

    fn reference_point(&self) -> Vector3<T> {
        self.reference
    }

    fn frequency_range(&self) -> (T, T) {
        (self.omegas[0], self.omegas[self.omegas.len() - 1])
    }
}
