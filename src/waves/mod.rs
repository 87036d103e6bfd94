//! Sea state and vessel motion: wave spectra, directional spreading, linear dispersion,
//! irregular-sea synthesis, response amplitude operators (RAOs) and the ship's 6-DOF motion that
//! drives the crane (paper §4.1 and §5, "irregular sea"; `docs/model.md` §7).
//!
//! The paper drives the crane by a ship rolling and pitching in an irregular sea: a wave spectrum
//! times the vessel's RAOs, synthesised as a sum of harmonics with random phases. The paper gives
//! no equation numbers for this part; the forms below are those of DNV-RP-C205 (2010/2014, §3.5)
//! and are written out in every item's docs.
//!
//! # Conventions (see also `docs/waves.md`)
//! - **Frequency**: every spectrum is a one-sided density `S(ω)` in m²·s/rad over the angular
//!   frequency `ω` [rad/s]. The Hz view is named: `S_f(f) = 2π S(2π f)` in m²/Hz
//!   ([`WaveSpectrum::density_hz`]).
//! - **Periods**: `Tp = 2π/ωp` (peak), `Tm01 = 2π m0/m1`, `Tz = Tm02 = 2π √(m0/m2)`,
//!   `Te = Tm−10 = 2π m−1/m0`, with `mn = ∫ ωⁿ S(ω) dω` ([`SpectralMoments`]).
//! - **Amplitude vs height**: `Hs = Hm0 = 4√m0` is a *height*; a harmonic component
//!   `a cos(ωt + φ)` has *amplitude* `a`, with `a² / 2 = S(ω) Δω`. RAOs are per metre of wave
//!   *amplitude*.
//! - **Heading** (the sample table's, this crate's internal one): the direction the waves travel
//!   *towards*, measured from the ship's +X (bow) towards +Y (port); 180° = head seas,
//!   90° = beam seas travelling to port. "Coming from" tables are converted on load
//!   ([`HeadingConvention`]).
//! - **Phase**: the incident elevation at the RAO origin is `η(t) = Σ aᵢ cos(ωᵢ t + φᵢ)`; a
//!   response is `x(t) = Σ aᵢ |H| cos(ωᵢ t + φᵢ − ε)` with `ε` the phase *lag* (the sample
//!   table's `phase_rad`). Internally a response is the complex `H = |H| e^{−iε}` and
//!   `x(t) = Re(H a e^{i(ωt + φ)})`.
//! - **Axes**: the RAO table's frame is X forward, Y port, Z up (origin on the waterline),
//!   roll about X, pitch about Y, yaw about Z (right-handed: roll > 0 = starboard down, pitch > 0
//!   = bow down). The crane's (paper's) ship frame is x1 = starboard, y1 = forward, z1 = up, so
//!
//!   ```text
//!   x1 = −Y,  y1 = X,  z1 = Z                      (a +90° rotation about Z)
//!   θ1x = −pitch,  θ1y = +roll,  θ1z = yaw         (small-angle rotation vector, same map)
//!   translation: x1 = −sway, y1 = surge, z1 = heave (of the chosen ship origin O1)
//!   ```
//!
//!   The paper calls `θ1x` "pitch" and `θ1y` "roll" (rotation about its athwartships and
//!   longitudinal axes respectively), so the names agree; only the axes are relabelled.
//! - **Point transfer**: table translations are motions of the RAO reference point (the sample
//!   table's CoG at Z = −2 m); the ship origin O1 moves as `x_O1 = x_ref + θ × (r_O1 − r_ref)`
//!   (linear, small angle), applied to the complex amplitudes so derivatives stay exact.
//!
//! # What is core and what needs `std`
//! Spectra, moments (fixed Gauss–Legendre quadrature), spreading, dispersion, the direct
//! harmonic-sum evaluator over slices and the fixed-capacity phasor evaluator are `no_std` and
//! allocation-free. Discretisation into `Vec`s, the seeded generator (ChaCha20), RAO-table
//! loading and [`VesselMotion`](crate::ship::VesselMotion) need `std`.

pub mod dispersion;
pub mod parametric;
pub(crate) mod quad;
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub mod rao;
pub mod response;
mod special;
pub mod spectrum;
pub mod spreading;
pub mod synthesis;

/// Largest angular frequency [rad/s] the sea-state API accepts (wave numbers, band edges, RAO
/// grids, response look-ups): `1e3` rad/s, far above any gravity wave (capillary waves start
/// near 100 rad/s) and the same bound as [`SineExcitation::MAX_OMEGA`](crate::ship::SineExcitation::MAX_OMEGA).
/// It keeps `ω²` and `ω² · amplitude` finite in `f32`.
pub const MAX_OMEGA: f64 = 1.0e3;

/// Range of significant wave heights `Hs` \[m\] the spectra accept: `[1e-3, 100]` m (the
/// largest measured Hs is below 20 m). Bounding Hs keeps `Hs²` and the normalisations finite
/// in `f32`.
pub const HS_RANGE: (f64, f64) = (1.0e-3, 100.0);

/// Range of peak periods `Tp` \[s\] the spectra accept: `[0.1, 100]` s (gravity waves of
/// interest lie between 1 s and 30 s). Peak frequencies `ωp` [rad/s] are accepted on the
/// matching range `[2π/100, 2π/0.1]`.
pub const TP_RANGE: (f64, f64) = (0.1, 100.0);

use crate::validate::Readable;

pub use dispersion::{wavenumber, wavenumber_deep, wavenumber_shallow, G_STANDARD};
pub use parametric::ParametricVessel;
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use rao::{
    AngleUnit, HeadingConvention, PhaseConvention, RaoFileError, RaoFormat, RaoInterpolation,
    RaoTable, Symmetry, RAO_COLUMNS,
};
pub use response::{Dof, ResponseModel};
pub use special::{gamma, ln_gamma};
pub use spectrum::{
    peak_frequency, Bretschneider, DepthFunction, Jonswap, Normalisation, OchiHubble,
    OchiHubbleSpec, PiersonMoskowitz, SpectralMoments, Tma, Torsethaugen, WaveSpectrum,
};
pub use spreading::{CosN, CosTwoS, Spreading};
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use synthesis::{discretise, discretise_spread, Discretisation, Sea, SeaComponent, SeaOptions};
pub use synthesis::{harmonic_sum, HarmonicValue, MAX_COMPONENTS};

/// Errors of the sea-state module: bad RAO tables (naming the 1-based line and the column),
/// look-ups outside a table, and invalid parameters.
///
/// # Example
/// ```
/// use ttas::waves::{RaoFormat, RaoTable, WaveError};
/// let csv = "omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad,damping_case\n\
///            0.5,90,roll,abc,deg/m,0,roll_5pct_critical\n";
/// let err = RaoTable::<f64>::from_csv_str(csv, &RaoFormat::sample()).unwrap_err();
/// assert_eq!(err, WaveError::BadNumber { line: 2, column: "amplitude" });
/// ```
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum WaveError {
    /// An invalid parameter.
    #[error(transparent)]
    Param(#[from] crate::validate::ParamError),
    /// A required column is missing from the header line (the first line that is neither
    /// blank nor a `#` comment).
    #[error("RAO table: missing column `{column}` in the header")]
    MissingColumn {
        /// The column name looked for.
        column: &'static str,
    },
    /// A header name that is not one of [`rao::RAO_COLUMNS`], a repeated one, or `phase_deg`
    /// beside `phase_rad`.
    #[error(
        "RAO table line {line}: header column {position} is unknown, repeated or conflicting \
         (expected omega_rad_s, heading_deg, dof, amplitude, [amplitude_unit], phase_rad or \
         phase_deg, [damping_case], each once)"
    )]
    BadColumn {
        /// 1-based line of the header.
        line: usize,
        /// 1-based position of the column in the header.
        position: usize,
    },
    /// Two tabulated headings name the same direction once taken modulo 360° (e.g. 0° and
    /// 360°, or −90° and 270°): each direction must be given once.
    #[error(
        "RAO table line {line}: heading {} deg is the same direction as heading \
         {} deg (line {other_line}); give each direction once",
        Readable(*.heading_deg), Readable(*.other_deg)
    )]
    SameHeading {
        /// 1-based line of the second heading.
        line: usize,
        /// The heading read on that line \[deg\].
        heading_deg: f64,
        /// The heading first read for that direction \[deg\].
        other_deg: f64,
        /// 1-based line where it was first read.
        other_line: usize,
    },
    /// A row has fewer fields than the header.
    #[error("RAO table line {line}: missing field `{column}`")]
    MissingField {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: &'static str,
    },
    /// A field that should be a number does not parse.
    #[error("RAO table line {line}: column `{column}` is not a number")]
    BadNumber {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: &'static str,
    },
    /// A number is NaN or infinite.
    #[error(
        "RAO table line {line}: column `{column}` is not finite ({})",
        Readable(*.value)
    )]
    NotFinite {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The value read.
        value: f64,
    },
    /// A negative amplitude or frequency.
    #[error(
        "RAO table line {line}: column `{column}` must be >= 0, got {}",
        Readable(*.value)
    )]
    Negative {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The value read.
        value: f64,
    },
    /// The `dof` field is not one of surge, sway, heave, roll, pitch, yaw.
    #[error("RAO table line {line}: unknown degree of freedom in column `dof`")]
    UnknownDof {
        /// 1-based line number.
        line: usize,
    },
    /// The amplitude unit is not one this crate knows, or does not fit the DOF.
    #[error("RAO table line {line}: unknown or mismatched unit in column `amplitude_unit`")]
    UnknownUnit {
        /// 1-based line number.
        line: usize,
    },
    /// The frequencies of one (heading, DOF) block are not strictly increasing, or the grid
    /// differs between blocks, or two grid values are equal once rounded to the float type
    /// (`line` 0 when the clash is between a tabulated and a mirrored heading).
    #[error(
        "RAO table line {line}: column `{column}` value {} breaks the strictly increasing \
         grid (previous {})",
        Readable(*.value), Readable(*.previous)
    )]
    NonMonotone {
        /// 1-based line number.
        line: usize,
        /// Column name (`omega_rad_s` or `heading_deg`).
        column: &'static str,
        /// The value read.
        value: f64,
        /// The previous grid value.
        previous: f64,
    },
    /// A finite number above the documented limit of its column (`omega_rad_s` ≤
    /// [`MAX_OMEGA`], an RAO magnitude ≤ [`rao::MAX_RAO`] after unit conversion).
    #[error(
        "RAO table line {line}: column `{column}` = {} exceeds the limit {}",
        Readable(*.value), Readable(*.max)
    )]
    TooLarge {
        /// 1-based line number.
        line: usize,
        /// Column name.
        column: &'static str,
        /// The value read (after unit conversion for `amplitude`).
        value: f64,
        /// The largest accepted value.
        max: f64,
    },
    /// The same (ω, heading, DOF) appears twice.
    #[error("RAO table line {line}: duplicate entry (same omega, heading and dof)")]
    Duplicate {
        /// 1-based line number.
        line: usize,
    },
    /// A (ω, heading) grid point lacks a degree of freedom.
    #[error(
        "RAO table: no `{dof}` entry at omega = {} rad/s, heading = {} deg",
        Readable(*.omega), Readable(*.heading_deg)
    )]
    MissingDof {
        /// The missing DOF's name.
        dof: &'static str,
        /// Frequency of the grid point [rad/s].
        omega: f64,
        /// Heading of the grid point \[deg\].
        heading_deg: f64,
    },
    /// The table holds fewer than two frequencies (nothing to interpolate) or no row of the
    /// selected damping case.
    #[error("RAO table: no usable data (at least two frequencies of the selected case needed)")]
    Empty,
    /// The table file could not be read (missing, unreadable, not UTF-8).
    #[cfg(feature = "std")]
    #[cfg_attr(docsrs, doc(cfg(feature = "std")))]
    #[error("RAO table file could not be read ({kind:?})")]
    Unreadable {
        /// What the operating system reported.
        kind: std::io::ErrorKind,
    },
    /// A look-up outside the table's frequency or heading range.
    #[error(
        "RAO look-up: `{field}` = {} is outside the table range [{}, {}]",
        Readable(*.value), Readable(*.min), Readable(*.max)
    )]
    OutOfTable {
        /// `omega` [rad/s] or `heading` \[rad\].
        field: &'static str,
        /// The requested value.
        value: f64,
        /// Lowest tabulated value.
        min: f64,
        /// Highest tabulated value.
        max: f64,
    },
    /// A finite input gave a non-finite result (`quantity` names it): e.g. RAOs times wave
    /// amplitudes or a lever too large to represent in the float type.
    #[error("`{quantity}` overflowed although every input was finite")]
    Overflow {
        /// Which result.
        quantity: &'static str,
    },
    /// More harmonic components than a fixed-capacity evaluator holds.
    #[error("{count} harmonic components exceed the evaluator capacity {capacity}")]
    Capacity {
        /// Components offered.
        count: usize,
        /// Capacity of the evaluator.
        capacity: usize,
    },
}
