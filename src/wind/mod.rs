//! Wind on the load: the mean wind (speed at 10 m, direction, vertical profile), along-wind
//! turbulence from a named spectrum (Frøya, Kaimal) synthesised as a seeded harmonic series,
//! and the quadratic drag of the load in the relative wind (`docs/model.md` §7.1); the wind
//! on a rigid load ([`WindLoad`], a wind and a drag, what
//! [`RigidBody::with_wind`](crate::swing::RigidBody::with_wind) couples into the load's
//! Newton–Euler equations).
//!
//! ```text
//! mean profile (DNV-RP-C205 §2.3.2, H = 10 m):
//!   logarithmic  U(z) = U10 (1 + ln(z/H) / ln(H/z0))        (0 for z ≤ z0)
//!   power law    U(z) = U10 (z/H)^α                         (0 for z ≤ 0)
//! turbulence spectra (one-sided, f in Hz, S in m²/s² per Hz):
//!   Frøya   S(f) = 320 (U0/10)² (z/10)^0.45 / (1 + f̃ⁿ)^(5/(3n)),
//!           f̃ = 172 f (z/10)^(2/3) (U0/10)^(−0.75),  n = 0.468   (DNV-RP-C205 §2.3.4)
//!   Kaimal  S(f) = σ_u² (4 L_k/U) / (1 + 6 f L_k/U)^(5/3)       (IEC 61400-1 Annex B,
//!                                                                 DNV-RP-C205 §2.3.4)
//! series    u'(t) = Σᵢ aᵢ cos(2π fᵢ t + φᵢ),  fᵢ = (i + ½) Δf,  aᵢ²/2 = ∫ S df over bin i
//! wind      w(t, z) = (U(z) + u'(t)) (cos β, sin β, 0)   for z > 0, 0 at and below the sea
//! drag      F_b = ½ ρ Σₖ C_dAₖ |uₖ| uₖ eₖ,  u_b = Rᵀ (w − v_cp),  M_b = r_cp × F_b
//! ```
//!
//! # Conventions (see also `docs/conventions.md`)
//! - **Direction** `β`: the direction the wind blows **towards**, measured in the inertial
//!   horizontal plane from `x0` towards `y0` (counter-clockwise seen from above), the same
//!   convention as the sea's heading ([`SeaOptions::heading`](crate::waves::SeaOptions)). A
//!   meteorological "coming from" direction `β_from` is `β = β_from + π`.
//! - **Height**: the height above the still-water level, `h = z − z_sea`, with `z` the
//!   inertial `z0` coordinate and `z_sea` the still-water level's ([`Wind::with_sea_level`],
//!   0 by default: the inertial origin on the waterline, as the RAO tables place the ship
//!   origin). The reference height of the mean speed is [`REFERENCE_HEIGHT`] = 10 m.
//! - **Spectra** are one-sided densities over the frequency `f` in **Hz**, in m²/s² per Hz
//!   (m²/s): `∫₀^∞ S(f) df = σ_u²`. (The sea's spectra are over `ω` in rad/s; the series is
//!   built through the sea's discretisation with `S_ω(ω) = S(ω/2π)/2π`.)
//! - **Phases**: `u'(t) = Σ aᵢ cos(ωᵢ t + φᵢ)`, `φᵢ = 2π u`, `u` uniform from the seeded
//!   ChaCha20 stream, drawn exactly as the sea draws them
//!   ([`discretise`](crate::waves::discretise), long-crested, no jitter): per component in
//!   ascending frequency, the phase then (with [`Amplitudes::Rayleigh`]) the amplitude factor.
//! - **Components**: only the along-wind turbulence is synthesised; the lateral and vertical
//!   components are zero (no IEC coherence model). The same `u'(t)` applies at every height
//!   (full vertical coherence over the few metres a load moves): the spectrum is the one at
//!   the height its parameters name.
//!
//! # Sources
//! DNV-RP-C205 *Environmental conditions and environmental loads* (2010), §2.3.2 (wind speed
//! profiles: logarithmic with roughness `z0`, power law with exponent `α`), §2.3.4 (wind
//! spectra: Frøya with the 1-hour mean `U0` at 10 m, Kaimal), §5.1 (wind pressure, the air
//! density 1.226 kg/m³); IEC 61400-1 ed. 3 (2005), §6.3 and Annex B (the Kaimal form above,
//! the integral scale `L_k = 8.1 Λ₁`, `Λ₁ = 0.7 min(z, 60 m)`).
//!
//! # What is core and what needs `std`
//! The profile, the spectra and the drag are `no_std` and allocate nothing. [`Wind`] holds its
//! components in a [`Sea`](crate::waves::Sea) (`std`); evaluating it allocates nothing.

pub mod drag;
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub mod load;
pub mod profile;
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub mod series;
pub mod spectrum;

/// Reference height of the mean wind speed \[m\]: 10 m above the still-water level
/// (DNV-RP-C205 §2.3.2, the height `H` of the profiles and of Frøya's `U0`).
pub const REFERENCE_HEIGHT: f64 = 10.0;

/// Largest accepted mean wind speed \[m/s\]: 100 m/s (above any measured 10-minute mean; the
/// bound keeps every drag force finite in `f32`).
pub const MAX_WIND_SPEED: f64 = 100.0;

/// Largest accepted height of a spectrum \[m\]: 1000 m (the spectra are fitted below ~100 m).
pub const MAX_SPECTRUM_HEIGHT: f64 = 1.0e3;

pub use drag::{DragLoad, DragWrench, AIR_DENSITY, MAX_DRAG_AREA, MAX_RELATIVE_SPEED};
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use load::WindLoad;
pub use profile::{MeanWind, WindProfile};
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use series::{Amplitudes, FrequencyGrid, Wind};
pub use spectrum::WindSpectrum;

/// `true` for NaN (`RealField` has no `is_nan`).
#[inline]
pub(crate) fn is_nan<T: crate::scalar::Scalar>(x: T) -> bool {
    x.partial_cmp(&x).is_none()
}
