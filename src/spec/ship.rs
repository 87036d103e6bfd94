//! `[ship]`: where the ship motion comes from — level and at rest, a regular sine (the paper's
//! conditions, or amplitude, frequency and phase per axis), an irregular sea through a
//! vessel's RAO table (std), or a recorded time series (std) — and its translation into
//! [`AnyShip`], with a one-line summary of what was built ([`ShipSummary`]).

use core::fmt;

#[cfg(feature = "std")]
use serde::Deserialize;
use serde::Serialize;

#[cfg(feature = "std")]
use std::path::{Path, PathBuf};

use super::error::{param, Problem, SpecError};
use super::key;
use super::sections::NoKeys;
use crate::ship::{AnyShip, SineAxis, SineExcitation};

#[cfg(feature = "std")]
use crate::ship::{RecordedMotion, VesselMotion};
#[cfg(feature = "std")]
use crate::waves::{
    discretise, Discretisation, Jonswap, Normalisation, PiersonMoskowitz, RaoFormat,
    RaoInterpolation, RaoTable, ResponseModel, SeaOptions, Torsethaugen, WaveError,
};

/// `[ship]`, tagged by `kind`.
///
/// # Example
/// ```
/// use ttas::spec::{ShipSpec, SineSpec};
/// let s: ShipSpec = toml::from_str("kind = \"sine\"\namp_x_deg = 3.0\nperiod = 6.0")?;
/// assert_eq!(s, ShipSpec::Sine(SineSpec {
///     amp_x_deg: Some(3.0),
///     period: Some(6.0),
///     ..Default::default()
/// }));
/// assert_eq!(toml::to_string(&s)?, "kind = \"sine\"\namp_x_deg = 3.0\nperiod = 6.0\n");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShipSpec {
    /// `kind = "still"`: level and at rest.
    Still(NoKeys),
    /// `kind = "sine"`: regular roll and pitch ([`SineExcitation`]).
    Sine(SineSpec),
    /// `kind = "spectrum"`: a long-crested irregular sea times the vessel's RAOs
    /// ([`VesselMotion`]).
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    Spectrum(SpectrumSpec),
    /// `kind = "timeseries"`: a recorded motion ([`RecordedMotion`]).
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    Timeseries(TimeseriesSpec),
}

optional_keys! {
    /// `ship.kind = "sine"`: `θ1x = a_x sin(ω_x t + φ_x)`, `θ1y = a_y sin(ω_y t + φ_y)`. Either
    /// `condition` (the paper's Condition 1–3) or amplitudes with `omega` or `period` (or both
    /// per-axis frequencies); without per-axis keys the motion is the paper's one-frequency form.
    pub struct SineSpec {
        /// The paper's Condition 1, 2 or 3 (excludes every other key).
        pub condition: Option<u8>,
        /// Roll amplitude \[deg\], signed (default 0).
        pub amp_x_deg: Option<f64>,
        /// Pitch amplitude \[deg\], signed (default 0).
        pub amp_y_deg: Option<f64>,
        /// Frequency of both axes \[rad/s\].
        pub omega: Option<f64>,
        /// Period of both axes \[s\] (`omega = 2π/period`; not with `omega`).
        pub period: Option<f64>,
        /// Roll's own frequency \[rad/s\] (default `omega`).
        pub omega_x: Option<f64>,
        /// Pitch's own frequency \[rad/s\] (default `omega`).
        pub omega_y: Option<f64>,
        /// Roll phase \[deg\] (default 0).
        pub phase_x_deg: Option<f64>,
        /// Pitch phase \[deg\] (default 0).
        pub phase_y_deg: Option<f64>,
    }
}

/// `ship.kind = "spectrum"`: every key left out gives `VesselMotion::paper_irregular`'s sea
/// (JONSWAP Hs 2.5 m, Tp 8 s, γ 3.3, 135°, 200 components, seed 1146, the sample barge).
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpectrumSpec {
    /// The spectrum (default JONSWAP).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<SpectrumKind>,
    /// Significant wave height \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hs: Option<f64>,
    /// Peak period \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tp: Option<f64>,
    /// JONSWAP peak enhancement (JONSWAP only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// `exact` (default) or `dnv`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub normalisation: Option<NormKind>,
    /// Direction the waves travel towards, from the bow towards port \[deg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub heading_deg: Option<f64>,
    /// Seed of the random phases.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Harmonic components, at most [`SpectrumSpec::MAX_COMPONENTS`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub components: Option<usize>,
    /// Lowest frequency \[rad/s\] (default: the RAO table's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_min: Option<f64>,
    /// Highest frequency \[rad/s\] (default: the RAO table's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega_max: Option<f64>,
    /// Jitter the frequencies within their bins (default true).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<bool>,
    /// `"sample_barge"` (default) or a path, relative to the base directory, to an RAO CSV in
    /// the sample table's format.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rao: Option<String>,
    /// The table's `damping_case` (default: the sample format's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_case: Option<String>,
    /// RAO interpolation (default: the library's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rao_interpolation: Option<InterpolationKind>,
    /// Ship origin O1 in table coordinates \[m\] (default: the table's reference point).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub origin: Option<[f64; 3]>,
}

#[cfg(feature = "std")]
impl SpectrumSpec {
    /// Most harmonic components a spec may ask for.
    pub const MAX_COMPONENTS: usize = 5000;
}

/// `ship.spectrum`.
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumKind {
    /// [`Jonswap`].
    Jonswap,
    /// [`PiersonMoskowitz`].
    PiersonMoskowitz,
    /// [`Torsethaugen`].
    Torsethaugen,
}

#[cfg(feature = "std")]
impl SpectrumKind {
    fn name(self) -> &'static str {
        match self {
            SpectrumKind::Jonswap => "Jonswap",
            SpectrumKind::PiersonMoskowitz => "PiersonMoskowitz",
            SpectrumKind::Torsethaugen => "Torsethaugen",
        }
    }
}

/// `ship.normalisation` ([`Normalisation`]).
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NormKind {
    /// `m0 = Hs²/16`.
    Exact,
    /// The closed form.
    Dnv,
}

/// `ship.rao_interpolation` ([`RaoInterpolation`]).
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterpolationKind {
    /// Modulus and unwrapped phase, bilinear.
    ModulusPhase,
    /// Real and imaginary parts.
    Complex,
}

/// `ship.kind = "timeseries"`.
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeseriesSpec {
    /// The record's CSV file, relative to the base directory (required).
    pub path: String,
}

/// What a `[ship]` table built, in one line (its `Display`), every default resolved.
///
/// # Example
/// ```
/// use ttas::spec::ShipSummary;
/// assert_eq!(ShipSummary::Condition(1).to_string(), "sine, the paper's Condition 1");
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ShipSummary {
    /// Level, at rest.
    Still,
    /// The paper's Condition 1–3.
    Condition(u8),
    /// The paper's form: one frequency, no phase.
    Sine {
        /// Roll amplitude \[deg\].
        amp_x_deg: f64,
        /// Pitch amplitude \[deg\].
        amp_y_deg: f64,
        /// Frequency \[rad/s\].
        omega: f64,
    },
    /// A frequency and a phase per axis.
    PerAxis {
        /// Roll amplitude \[deg\].
        amp_x_deg: f64,
        /// Roll frequency \[rad/s\].
        omega_x: f64,
        /// Roll phase \[deg\].
        phase_x_deg: f64,
        /// Pitch amplitude \[deg\].
        amp_y_deg: f64,
        /// Pitch frequency \[rad/s\].
        omega_y: f64,
        /// Pitch phase \[deg\].
        phase_y_deg: f64,
    },
    /// An irregular sea through RAOs.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    Spectrum {
        /// The spectrum.
        spectrum: SpectrumKind,
        /// Significant wave height \[m\].
        hs: f64,
        /// Peak period \[s\].
        tp: f64,
        /// Heading \[deg\].
        heading_deg: f64,
        /// Harmonic components.
        components: usize,
        /// Phase seed.
        seed: u64,
        /// `sample_barge` or the table's path as written.
        rao: String,
        /// The table's damping case.
        damping_case: String,
    },
    /// A recorded series.
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    Timeseries {
        /// The file read (the base directory joined with the path).
        path: PathBuf,
        /// Samples in the record.
        samples: usize,
        /// First time \[s\].
        start: f64,
        /// Last time \[s\].
        end: f64,
    },
}

impl fmt::Display for ShipSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ShipSummary::Still => f.write_str("still (level, at rest)"),
            ShipSummary::Condition(c) => write!(f, "sine, the paper's Condition {c}"),
            ShipSummary::Sine {
                amp_x_deg,
                amp_y_deg,
                omega,
            } => write!(
                f,
                "sine, {amp_x_deg}° about x, {amp_y_deg}° about y, ω = {omega} rad/s"
            ),
            ShipSummary::PerAxis {
                amp_x_deg,
                omega_x,
                phase_x_deg,
                amp_y_deg,
                omega_y,
                phase_y_deg,
            } => write!(
                f,
                "sine, {amp_x_deg}° about x at ω = {omega_x} rad/s, phase {phase_x_deg}°; \
                 {amp_y_deg}° about y at ω = {omega_y} rad/s, phase {phase_y_deg}°"
            ),
            #[cfg(feature = "std")]
            ShipSummary::Spectrum {
                spectrum,
                hs,
                tp,
                heading_deg,
                components,
                seed,
                rao,
                damping_case,
            } => write!(
                f,
                "{} Hs = {hs} m, Tp = {tp} s, heading {heading_deg}°, {components} components, \
                 seed {seed}, RAOs {rao} ({damping_case})",
                spectrum.name()
            ),
            #[cfg(feature = "std")]
            ShipSummary::Timeseries {
                path,
                samples,
                start,
                end,
            } => write!(
                f,
                "time series {} ({samples} samples, {start}–{end} s)",
                path.display()
            ),
        }
    }
}

/// Where the files a `[ship]` table names are read from: a base directory (std), or nowhere.
#[derive(Debug, Clone, Copy)]
pub(super) enum Files<'a> {
    /// Paths are resolved against this directory.
    #[cfg(feature = "std")]
    In(&'a Path),
    /// The files' texts by name (`PlantSpec::build_with_texts`).
    #[cfg(feature = "std")]
    Texts(&'a [(&'a str, &'a str)]),
    /// Nowhere: a spec that names a file is refused.
    Nowhere(core::marker::PhantomData<&'a ()>),
}

/// Builds `[ship]` for a run of `duration` \[s\].
pub(super) fn build(
    ship: &ShipSpec,
    files: Files<'_>,
    duration: f64,
) -> Result<(AnyShip<f64>, ShipSummary), SpecError> {
    let _ = (files, duration);
    match ship {
        ShipSpec::Still(_) => Ok((AnyShip::Still, ShipSummary::Still)),
        ShipSpec::Sine(s) => sine(s),
        #[cfg(feature = "std")]
        ShipSpec::Spectrum(s) => spectrum(s, files),
        #[cfg(feature = "std")]
        ShipSpec::Timeseries(s) => timeseries(s, files, duration),
    }
}

fn sine(s: &SineSpec) -> Result<(AnyShip<f64>, ShipSummary), SpecError> {
    const KEYS: &[(&str, &str)] = &[
        ("amp_x", "amp_x_deg"),
        ("amp_y", "amp_y_deg"),
        ("phase_x", "phase_x_deg"),
        ("phase_y", "phase_y_deg"),
    ];
    let sk = |e| param("ship", KEYS, e);
    let &SineSpec {
        condition,
        amp_x_deg,
        amp_y_deg,
        omega,
        period,
        omega_x,
        omega_y,
        phase_x_deg,
        phase_y_deg,
    } = s;
    if let Some(c) = condition {
        for (k, given) in [
            ("amp_x_deg", amp_x_deg.is_some()),
            ("amp_y_deg", amp_y_deg.is_some()),
            ("omega", omega.is_some()),
            ("period", period.is_some()),
            ("omega_x", omega_x.is_some()),
            ("omega_y", omega_y.is_some()),
            ("phase_x_deg", phase_x_deg.is_some()),
            ("phase_y_deg", phase_y_deg.is_some()),
        ] {
            if given {
                return Err(SpecError::new(
                    key("ship", k),
                    Problem::Conflict(
                        "expected either `condition` or amplitudes and frequency, not both",
                    ),
                ));
            }
        }
        let e = SineExcitation::paper_condition(c).map_err(sk)?;
        return Ok((AnyShip::Sine(e), ShipSummary::Condition(c)));
    }
    let both_axes = omega_x.is_some() && omega_y.is_some();
    let omega = match (omega, period) {
        (Some(_), Some(_)) => {
            return Err(SpecError::new(
                key("ship", "period"),
                Problem::Conflict("expected `omega` or `period`, not both"),
            ));
        }
        (Some(w), None) => Some(w),
        (None, Some(t)) => {
            if !(t.is_finite() && t > 0.0) {
                return Err(SpecError::new(
                    key("ship", "period"),
                    Problem::NotPositive { value: t },
                ));
            }
            Some(2.0 * core::f64::consts::PI / t)
        }
        (None, None) if both_axes => None,
        (None, None) => {
            return Err(SpecError::new(
                super::KeyPath::table("ship"),
                Problem::Conflict(
                    "missing field `condition` (or `omega`/`period`, or `omega_x` and \
                     `omega_y`, with `amp_x_deg`, `amp_y_deg`)",
                ),
            ));
        }
    };
    let (ax, ay) = (amp_x_deg.unwrap_or(0.0), amp_y_deg.unwrap_or(0.0));
    let per_axis =
        omega_x.is_some() || omega_y.is_some() || phase_x_deg.is_some() || phase_y_deg.is_some();
    if !per_axis {
        // The paper's form: one frequency, no phase (the library's two-parameter constructor;
        // `omega` is always set here).
        let w = omega.unwrap_or_default();
        let e = SineExcitation::new(ax.to_radians(), ay.to_radians(), w).map_err(sk)?;
        return Ok((
            AnyShip::Sine(e),
            ShipSummary::Sine {
                amp_x_deg: ax,
                amp_y_deg: ay,
                omega: w,
            },
        ));
    }
    // `omega`/`period` is set unless both per-axis frequencies are (checked above).
    let axis = |amp: f64, w: Option<f64>, phase: Option<f64>| SineAxis {
        amplitude: amp.to_radians(),
        omega: w.or(omega).unwrap_or_default(),
        phase: phase.unwrap_or(0.0).to_radians(),
    };
    let x = axis(ax, omega_x, phase_x_deg);
    let y = axis(ay, omega_y, phase_y_deg);
    let e = SineExcitation::per_axis(x, y).map_err(sk)?;
    Ok((
        AnyShip::Sine(e),
        ShipSummary::PerAxis {
            amp_x_deg: ax,
            omega_x: x.omega,
            phase_x_deg: phase_x_deg.unwrap_or(0.0),
            amp_y_deg: ay,
            omega_y: y.omega,
            phase_y_deg: phase_y_deg.unwrap_or(0.0),
        },
    ))
}

/// The directory files are read from, or the refusal of a spec that names one.
/// The text of the file `name` the spec names at `at`, and the path its messages name: read
/// from the base directory, or taken from the texts given in memory.
#[cfg(feature = "std")]
fn read_named(
    files: Files<'_>,
    at: super::KeyPath,
    name: &str,
) -> Result<(String, PathBuf), SpecError> {
    match files {
        Files::In(dir) => {
            let path = super::files::resolve(dir, name);
            let text = super::files::read_text(&path).map_err(|error| {
                SpecError::new(
                    at,
                    Problem::Read {
                        path: path.clone(),
                        error,
                    },
                )
            })?;
            Ok((text, path))
        }
        Files::Texts(texts) => texts
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| {
                (
                    super::files::normalise((*text).to_owned()),
                    PathBuf::from(name),
                )
            })
            .ok_or_else(|| SpecError::new(at, Problem::NeedsFiles)),
        Files::Nowhere(_) => Err(SpecError::new(at, Problem::NeedsFiles)),
    }
}

#[cfg(feature = "std")]
fn spectrum(s: &SpectrumSpec, files: Files<'_>) -> Result<(AnyShip<f64>, ShipSummary), SpecError> {
    // Defaults: the library's documented irregular case (`VesselMotion::paper_irregular`).
    type Paper = VesselMotion<f64>;
    let sk = |e| {
        param(
            "ship",
            &[("n", "components"), ("heading", "heading_deg")],
            e,
        )
    };
    // Default: the shipped table's documented damping case.
    let case = s
        .damping_case
        .as_deref()
        .or(RaoFormat::sample().damping_case)
        .unwrap_or_default();
    let rao_name = s.rao.as_deref().unwrap_or(SAMPLE_BARGE);
    let table = if rao_name == SAMPLE_BARGE {
        RaoTable::<f64>::sample_barge_case(case).map_err(|e| match e {
            WaveError::Empty => SpecError::new(
                key("ship", "damping_case"),
                Problem::UnknownDampingCase {
                    case: case.to_string(),
                },
            ),
            other => SpecError::new(key("ship", "rao"), Problem::Wave(other)),
        })?
    } else {
        let at = key("ship", "rao");
        let (text, path) = read_named(files, at, rao_name)?;
        let mut fmt = RaoFormat::sample();
        fmt.damping_case = Some(case);
        RaoTable::from_csv_str(&text, &fmt).map_err(|error| {
            SpecError::new(
                at,
                Problem::RaoFile {
                    path: path.clone(),
                    error,
                },
            )
        })?
    };
    // Left out: the library's default interpolation.
    let table = match s.rao_interpolation {
        Some(InterpolationKind::Complex) => table.with_interpolation(RaoInterpolation::Complex),
        Some(InterpolationKind::ModulusPhase) => {
            table.with_interpolation(RaoInterpolation::ModulusPhase)
        }
        None => table,
    };
    let (lo, hi) = table.frequency_range();
    let kind = s.spectrum.unwrap_or(SpectrumKind::Jonswap);
    let norm = match s.normalisation {
        Some(NormKind::Dnv) => Normalisation::Dnv,
        _ => Normalisation::Exact,
    };
    let hs = s.hs.unwrap_or(Paper::PAPER_IRREGULAR_HS);
    let tp = s.tp.unwrap_or(Paper::PAPER_IRREGULAR_TP);
    let components = s.components.unwrap_or(Paper::PAPER_IRREGULAR_COMPONENTS);
    let seed = s.seed.unwrap_or(Paper::PAPER_IRREGULAR_SEED);
    if s.gamma.is_some() && !matches!(kind, SpectrumKind::Jonswap) {
        return Err(SpecError::new(
            key("ship", "gamma"),
            Problem::Conflict("`gamma` applies to `spectrum = \"jonswap\"` only"),
        ));
    }
    let heading = s.heading_deg.unwrap_or(Paper::PAPER_IRREGULAR_HEADING_DEG);
    let options = SeaOptions::long_crested(heading.to_radians(), seed);
    let method = Discretisation::EqualDeltaOmega {
        n: components,
        omega_min: s.omega_min.unwrap_or(lo),
        omega_max: s.omega_max.unwrap_or(hi),
        jitter: s.jitter.unwrap_or(true),
    };
    if components > SpectrumSpec::MAX_COMPONENTS {
        return Err(SpecError::new(
            key("ship", "components"),
            Problem::TooMany {
                value: components,
                max: SpectrumSpec::MAX_COMPONENTS,
            },
        ));
    }
    let sea = match kind {
        SpectrumKind::Jonswap => {
            let j = Jonswap::new(
                hs,
                tp,
                s.gamma.unwrap_or(Paper::PAPER_IRREGULAR_GAMMA),
                norm,
            )
            .map_err(sk)?;
            discretise(&j, method, &options)
        }
        SpectrumKind::PiersonMoskowitz => {
            let p = PiersonMoskowitz::new(hs, tp).map_err(sk)?;
            discretise(&p, method, &options)
        }
        SpectrumKind::Torsethaugen => {
            let t = Torsethaugen::new(hs, tp, norm).map_err(sk)?;
            discretise(&t, method, &options)
        }
    }
    .map_err(sk)?;
    let origin = s
        .origin
        .map_or_else(|| table.reference_point(), nalgebra::Vector3::from);
    let motion = VesselMotion::new(&sea, &table, origin).map_err(|e| match e {
        WaveError::OutOfTable {
            value, min, max, ..
        } => SpecError::new(
            key(
                "ship",
                if value < min {
                    "omega_min"
                } else {
                    "omega_max"
                },
            ),
            Problem::OutsideRaoBand { value, min, max },
        ),
        WaveError::Param(pe) => param("ship", &[], pe),
        other => SpecError::new(super::KeyPath::table("ship"), Problem::Wave(other)),
    })?;
    Ok((
        AnyShip::Vessel(motion),
        ShipSummary::Spectrum {
            spectrum: kind,
            hs,
            tp,
            heading_deg: heading,
            components,
            seed,
            rao: rao_name.to_string(),
            damping_case: case.to_string(),
        },
    ))
}

/// `ship.rao`'s name of the shipped table (the default).
#[cfg(feature = "std")]
const SAMPLE_BARGE: &str = "sample_barge";

#[cfg(feature = "std")]
fn timeseries(
    s: &TimeseriesSpec,
    files: Files<'_>,
    duration: f64,
) -> Result<(AnyShip<f64>, ShipSummary), SpecError> {
    let at = key("ship", "path");
    let (text, full) = read_named(files, at, &s.path)?;
    let rec = RecordedMotion::<f64>::from_csv_str(&text).map_err(|error| {
        SpecError::new(
            at,
            Problem::Record {
                path: full.clone(),
                error,
            },
        )
    })?;
    let (t0, t1) = rec.time_range();
    if t0 > 0.0 || t1 < duration {
        return Err(SpecError::new(
            at,
            Problem::RecordTooShort {
                path: full,
                duration,
                start: t0,
                end: t1,
            },
        ));
    }
    let summary = ShipSummary::Timeseries {
        path: full,
        samples: rec.len(),
        start: t0,
        end: t1,
    };
    Ok((AnyShip::Recorded(rec), summary))
}
