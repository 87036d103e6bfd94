//! Wave spectra `S(ω)` [m²·s/rad] of DNV-RP-C205 §3.5 and their moments.
//!
//! ```text
//! Pierson–Moskowitz / Bretschneider (Hs, Tp), ωp = 2π/Tp:
//!     S_PM(ω) = 5/16 Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ω/ωp)⁻⁴)                       (§3.5.1, Eq. 3.5.1)
//! JONSWAP (Hs, Tp, γ, σa, σb):
//!     S_J(ω) = A · S_PM(ω) · γ^exp(−(ω − ωp)² / (2 σ² ωp²)),  σ = σa (ω ≤ ωp), σb (ω > ωp)
//!     A = 1 − 0.287 ln γ                     (DNV approximation, Normalisation::Dnv)
//!     A such that ∫S_J = Hs²/16               (exact, Normalisation::Exact)
//! TMA (finite depth h):  S_TMA(ω) = S_J(ω) φ(ω, h)
//!     φ exact (Kitaigorodskii): tanh²(kh) / (1 + 2kh / sinh(2kh)),  ω² = g k tanh(kh)
//!     φ Thompson–Vincent: ωh = ω√(h/g); ½ωh² (ωh ≤ 1), 1 − ½(2 − ωh)² (1 < ωh ≤ 2), 1
//! Ochi–Hubble (Hs1, ωp1, λ1, Hs2, ωp2, λ2):
//!     S(ω) = ¼ Σⱼ ((4λⱼ+1)/4 ωpⱼ⁴)^λⱼ / Γ(λⱼ) · Hsⱼ² / ω^(4λⱼ+1) · exp(−(4λⱼ+1)/4 (ωpⱼ/ω)⁴)
//! Torsethaugen (Hs, Tp), DNV-RP-C205 §3.5.7 (Torsethaugen & Haver 2004, simplified):
//!     S(ω) = Σⱼ Eⱼ Sⱼ(ω),   Eⱼ = Hⱼ² Tpⱼ / (16 · 2π),   u = ωpⱼ/ω
//!     Sⱼ = G0 Aγ u⁴ exp(−u⁴) γ^exp(−(ω/ωpⱼ − 1)²/(2σ²)),  G0 = 3.26,
//!     Aγ = (1 + 1.1 (ln γ)^1.19) / γ
//!     Tpf = 6.6 Hs^(1/3), Tl = 2 √Hs, Tu = 25 s
//!     wind dominated Tp ≤ Tpf:  εl = min(1, (Tpf − Tp)/(Tpf − Tl)), rw = 0.7 + 0.3 exp(−(2 εl)²)
//!         primary   H1 = rw Hs, Tp1 = Tp, γ = 35 (2π H1 / (g Tp²))^0.857
//!         secondary H2 = √(1 − rw²) Hs, Tp2 = Tpf + 2.0 s, γ = 1
//!     swell dominated Tp > Tpf: εu = min(1, (Tp − Tpf)/(Tu − Tpf)), rs = 0.6 + 0.4 exp(−(εu/0.3)²)
//!         primary   H1 = rs Hs, Tp1 = Tp, γ = 35 (2π Hs / (g Tpf²))^0.857 (1 + 6 εu)
//!         secondary H2 = √(1 − rs²) Hs, Tp2 = 6.6 H2^(1/3), γ = 1
//! ```
//!
//! The Torsethaugen γ is clamped to ≥ 1 (the fitted formula falls below 1 for steepness under
//! ≈ 0.016, where `Aγ` is undefined); `Normalisation::Exact` rescales each peak to `Hⱼ²/16`
//! instead of `G0 Aγ` (the DNV constants give m0 within about 1 % of `Hs²/16`).
//!
//! Moments `mₙ = ∫₀^∞ ωⁿ S(ω) dω` use composite 8-point Gauss–Legendre quadrature split at the
//! spectral peaks, with the map `ω = ωp/t` on the tail.

use crate::scalar::{lit, Scalar};
use crate::validate::{check, ParamError};

use super::dispersion::{wavenumber, G_STANDARD};
use super::quad::{integrate, integrate_tail};
use super::special::{is_nan, ln_gamma, not_positive};

/// Panels per quadrature segment (8 Gauss points each).
const PANELS: usize = 64;
/// DNV-RP-C205 Torsethaugen normalisation constant `G0`.
const TORSETHAUGEN_G0: f64 = 3.26;

/// A one-sided wave spectrum over angular frequency.
///
/// Object safe: `&dyn WaveSpectrum<f64>` works for tables over several spectra.
///
/// # Example
/// ```
/// use ttas::waves::{Jonswap, Normalisation, WaveSpectrum};
/// let s = Jonswap::new(2.5_f64, 8.0, 3.3, Normalisation::Exact)?;
/// let w = 2.0 * core::f64::consts::PI / 8.0;
/// // the Hz view carries the Jacobian 2π
/// let f = 1.0 / 8.0;
/// assert!((s.density_hz(f) - 2.0 * core::f64::consts::PI * s.density(w)).abs() < 1e-12);
/// # Ok::<(), ttas::ParamError>(())
/// ```
pub trait WaveSpectrum<T: Scalar> {
    /// Spectral density `S(ω)` [m²·s/rad] at angular frequency `omega` [rad/s]; 0 for
    /// `ω ≤ 0` or `ω = ∞`, NaN for NaN.
    fn density(&self, omega: T) -> T;

    /// The same spectrum over frequency in Hz: `S_f(f) = 2π S(2πf)` [m²/Hz].
    fn density_hz(&self, f: T) -> T {
        T::two_pi() * self.density(T::two_pi() * f)
    }

    /// Characteristic frequencies (the peak or peaks), ascending, used to split quadratures
    /// [rad/s]. Single-peaked spectra return the peak twice.
    fn breakpoints(&self) -> [T; 2];

    /// Exponent `p` of the high-frequency tail `S ∝ ω^p` (−5 for PM/JONSWAP, −4 for
    /// Torsethaugen); decides which moments converge.
    fn tail_exponent(&self) -> T;
}

/// How JONSWAP-type peak enhancement is normalised.
///
/// # Example
/// ```
/// use ttas::waves::{Jonswap, Normalisation};
/// let a = Jonswap::new(2.0_f64, 9.0, 3.3, Normalisation::Dnv)?.normalisation_factor();
/// assert!((a - (1.0 - 0.287 * 3.3_f64.ln())).abs() < 1e-15);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Normalisation {
    /// The factor is computed by quadrature so that `m0 = Hs²/16` (to ≈ 1e-12).
    #[default]
    Exact,
    /// DNV-RP-C205's closed-form approximation (`1 − 0.287 ln γ` for JONSWAP,
    /// `G0 (1 + 1.1 (ln γ)^1.19)/γ` for Torsethaugen).
    Dnv,
}

/// The PM kernel `5/16 Hs²/ωp · u⁵ exp(−5/4 u⁴)`, `u = ωp/ω`, written to avoid `0 · ∞`.
#[inline]
fn pm_kernel<T: Scalar>(hs: T, wp: T, omega: T) -> Option<T> {
    if is_nan(omega) {
        return Some(omega);
    }
    if not_positive(omega) || !omega.is_finite() {
        return None;
    }
    let u = wp / omega;
    if !u.is_finite() {
        return None;
    }
    let u2 = u * u;
    let e = (lit::<T>(5.0) * u.ln() - lit::<T>(1.25) * u2 * u2).exp();
    Some(lit::<T>(5.0 / 16.0) * hs * hs / wp * e)
}

/// Peak enhancement `γ^exp(−(ω − ωp)²/(2σ²ωp²))`.
#[inline]
fn peak_enhancement<T: Scalar>(omega: T, wp: T, ln_gamma_peak: T, sa: T, sb: T) -> T {
    let sigma = if omega <= wp { sa } else { sb };
    let d = (omega - wp) / (sigma * wp);
    ((-lit::<T>(0.5) * d * d).exp() * ln_gamma_peak).exp()
}

/// Pierson–Moskowitz spectrum in DNV's two-parameter form (Hs, Tp), identical to the
/// Bretschneider / modified-PM spectrum.
///
/// ```text
/// S(ω) = 5/16 Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ω/ωp)⁻⁴)
/// ```
/// It integrates exactly to `m0 = Hs²/16`.
///
/// # Example
/// ```
/// use ttas::waves::{PiersonMoskowitz, SpectralMoments, WaveSpectrum};
/// let s = PiersonMoskowitz::new(3.0_f64, 10.0)?;
/// let m = SpectralMoments::of(&s, f64::INFINITY);
/// assert!((m.hs() - 3.0).abs() < 1e-9);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiersonMoskowitz<T: Scalar> {
    hs: T,
    tp: T,
    wp: T,
}

/// The Bretschneider spectrum: the same two-parameter (Hs, Tp) form as [`PiersonMoskowitz`].
pub type Bretschneider<T> = PiersonMoskowitz<T>;

impl<T: Scalar> PiersonMoskowitz<T> {
    /// Significant wave height `hs` \[m\] and peak period `tp` \[s\].
    ///
    /// # Errors
    /// [`ParamError`] naming `hs` or `tp`: `hs` must lie in [`HS_RANGE`](super::HS_RANGE)
    /// (`[1e-3, 100]` m), `tp` in [`TP_RANGE`](super::TP_RANGE) (`[0.1, 100]` s).
    ///
    /// # Example
    /// ```
    /// assert!(ttas::waves::PiersonMoskowitz::new(2.0_f64, 0.0).is_err());
    /// ```
    pub fn new(hs: T, tp: T) -> Result<Self, ParamError> {
        check::positive("hs", hs)?;
        check::positive("tp", tp)?;
        check::in_range("hs", hs, super::HS_RANGE.0, super::HS_RANGE.1)?;
        check::in_range("tp", tp, super::TP_RANGE.0, super::TP_RANGE.1)?;
        Ok(Self {
            hs,
            tp,
            wp: T::two_pi() / tp,
        })
    }

    /// The fully developed sea of the original PM spectrum (Phillips constant α = 0.0081):
    /// `S = α g² ω⁻⁵ exp(−5/4 (ω/ωp)⁻⁴)`, i.e. `ωp⁴ = 16 α g² / (5 Hs²)`
    /// (`ωp ≈ 0.401 √(g/Hs)`).
    ///
    /// # Errors
    /// [`ParamError`] naming `hs` (in [`HS_RANGE`](super::HS_RANGE)), `g` (in `[1e-3, 1e3]`
    /// m/s²) or `tp` (the resulting peak period outside [`TP_RANGE`](super::TP_RANGE)).
    ///
    /// # Example
    /// ```
    /// let s = ttas::waves::PiersonMoskowitz::fully_developed(4.0_f64, 9.81)?;
    /// assert!((s.tp() - 10.0).abs() < 0.1);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn fully_developed(hs: T, g: T) -> Result<Self, ParamError> {
        check::positive("hs", hs)?;
        check::positive("g", g)?;
        check::in_range("hs", hs, super::HS_RANGE.0, super::HS_RANGE.1)?;
        check::in_range("g", g, 1.0e-3, 1.0e3)?;
        let wp4 = lit::<T>(16.0 * 0.0081 / 5.0) * g * g / (hs * hs);
        Self::new(hs, T::two_pi() / wp4.sqrt().sqrt())
    }

    /// Significant wave height \[m\].
    #[must_use]
    pub fn hs(&self) -> T {
        self.hs
    }
    /// Peak period \[s\].
    #[must_use]
    pub fn tp(&self) -> T {
        self.tp
    }
}

impl<T: Scalar> WaveSpectrum<T> for PiersonMoskowitz<T> {
    fn density(&self, omega: T) -> T {
        pm_kernel(self.hs, self.wp, omega).unwrap_or_else(T::zero)
    }
    fn breakpoints(&self) -> [T; 2] {
        [self.wp, self.wp]
    }
    fn tail_exponent(&self) -> T {
        lit(-5.0)
    }
}

/// The JONSWAP spectrum (DNV-RP-C205 §3.5.5).
///
/// ```text
/// S(ω) = A · 5/16 Hs² ωp⁴ ω⁻⁵ exp(−5/4 (ω/ωp)⁻⁴) · γ^exp(−(ω−ωp)²/(2σ²ωp²))
/// σ = σa = 0.07 for ω ≤ ωp, σb = 0.09 for ω > ωp (defaults)
/// ```
/// `A` is `1 − 0.287 ln γ` ([`Normalisation::Dnv`]) or exact ([`Normalisation::Exact`]).
///
/// # Example
/// ```
/// use ttas::waves::{Jonswap, Normalisation, SpectralMoments};
/// let s = Jonswap::new(2.5_f64, 8.0, 3.3, Normalisation::Exact)?;
/// let hs = SpectralMoments::of(&s, f64::INFINITY).hs();
/// assert!((hs - 2.5).abs() < 1e-9);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jonswap<T: Scalar> {
    hs: T,
    tp: T,
    wp: T,
    gamma: T,
    ln_gamma: T,
    sigma_a: T,
    sigma_b: T,
    normalisation: Normalisation,
    a: T,
}

impl<T: Scalar> Jonswap<T> {
    /// JONSWAP with `hs` \[m\] ∈ [`HS_RANGE`](super::HS_RANGE) (`[1e-3, 100]`), `tp` \[s\] ∈
    /// [`TP_RANGE`](super::TP_RANGE) (`[0.1, 100]`), peak enhancement `gamma` ∈ [1, 20] and
    /// the standard widths σa = 0.07, σb = 0.09.
    ///
    /// # Errors
    /// [`ParamError`] naming `hs`, `tp` or `gamma` (out of range or not finite).
    ///
    /// # Example
    /// ```
    /// use ttas::{waves::{Jonswap, Normalisation}, ParamError};
    /// let e = Jonswap::new(2.0_f64, 8.0, 0.5, Normalisation::Exact).unwrap_err();
    /// assert!(matches!(e, ParamError::OutOfRange { field: "gamma", .. }));
    /// ```
    pub fn new(hs: T, tp: T, gamma: T, normalisation: Normalisation) -> Result<Self, ParamError> {
        Self::with_widths(hs, tp, gamma, lit(0.07), lit(0.09), normalisation)
    }

    /// JONSWAP with explicit peak widths `sigma_a` (ω ≤ ωp) and `sigma_b` (ω > ωp), each in
    /// (0, 1].
    ///
    /// # Errors
    /// [`ParamError`] naming `hs`, `tp`, `gamma`, `sigma_a` or `sigma_b`.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{Jonswap, Normalisation};
    /// assert!(Jonswap::with_widths(2.0_f64, 8.0, 3.3, 0.0, 0.09, Normalisation::Dnv).is_err());
    /// ```
    pub fn with_widths(
        hs: T,
        tp: T,
        gamma: T,
        sigma_a: T,
        sigma_b: T,
        normalisation: Normalisation,
    ) -> Result<Self, ParamError> {
        check::positive("hs", hs)?;
        check::positive("tp", tp)?;
        check::in_range("hs", hs, super::HS_RANGE.0, super::HS_RANGE.1)?;
        check::in_range("tp", tp, super::TP_RANGE.0, super::TP_RANGE.1)?;
        check::in_range("gamma", gamma, 1.0, 20.0)?;
        check::positive("sigma_a", sigma_a)?;
        check::in_range("sigma_a", sigma_a, 0.0, 1.0)?;
        check::positive("sigma_b", sigma_b)?;
        check::in_range("sigma_b", sigma_b, 0.0, 1.0)?;
        let mut s = Self {
            hs,
            tp,
            wp: T::two_pi() / tp,
            gamma,
            ln_gamma: gamma.ln(),
            sigma_a,
            sigma_b,
            normalisation,
            a: T::one(),
        };
        s.a = match normalisation {
            Normalisation::Dnv => T::one() - lit::<T>(0.287) * s.ln_gamma,
            Normalisation::Exact => {
                let shape = |w: T| s.shape(w);
                let m0 = integrate_peaks(&shape, s.wp, s.wp, T::zero(), None);
                hs * hs / lit::<T>(16.0) / m0
            }
        };
        Ok(s)
    }

    /// `S_PM(ω) · γ^exp(...)` without the normalisation factor.
    #[inline]
    fn shape(&self, omega: T) -> T {
        match pm_kernel(self.hs, self.wp, omega) {
            Some(pm) => {
                pm * peak_enhancement(omega, self.wp, self.ln_gamma, self.sigma_a, self.sigma_b)
            }
            None => T::zero(),
        }
    }

    /// The normalisation factor `A` in use.
    #[must_use]
    pub fn normalisation_factor(&self) -> T {
        self.a
    }
    /// Which normalisation was chosen.
    #[must_use]
    pub fn normalisation(&self) -> Normalisation {
        self.normalisation
    }
    /// Significant wave height parameter \[m\].
    #[must_use]
    pub fn hs(&self) -> T {
        self.hs
    }
    /// Peak period \[s\].
    #[must_use]
    pub fn tp(&self) -> T {
        self.tp
    }
    /// Peak enhancement factor γ.
    #[must_use]
    pub fn gamma(&self) -> T {
        self.gamma
    }
    /// Peak widths `(σa, σb)`.
    #[must_use]
    pub fn widths(&self) -> (T, T) {
        (self.sigma_a, self.sigma_b)
    }
}

impl<T: Scalar> WaveSpectrum<T> for Jonswap<T> {
    fn density(&self, omega: T) -> T {
        self.a * self.shape(omega)
    }
    fn breakpoints(&self) -> [T; 2] {
        [self.wp, self.wp]
    }
    fn tail_exponent(&self) -> T {
        lit(-5.0)
    }
}

/// The finite-depth transformation of a deep-water spectrum (TMA).
///
/// # Example
/// ```
/// use ttas::waves::DepthFunction;
/// assert_eq!(DepthFunction::default(), DepthFunction::Exact);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum DepthFunction {
    /// Kitaigorodskii's exact factor `tanh²(kh) / (1 + 2kh/sinh 2kh)` with `k` from the
    /// dispersion relation.
    #[default]
    Exact,
    /// The piecewise approximation of Thompson & Vincent (1983) in `ωh = ω√(h/g)`.
    ThompsonVincent,
}

/// The TMA spectrum: JONSWAP times the depth function `φ(ω, h)` (Bouws et al. 1985).
///
/// With [`Normalisation::Exact`] the product is scaled so that its `m0 = Hs²/16` (Hs is then
/// the local sea state's); with [`Normalisation::Dnv`] it is `A_γ S_PM γ^… φ` with `Hs` the
/// deep-water parameter, so its own `m0` is smaller.
///
/// # Example
/// ```
/// use ttas::waves::{DepthFunction, Normalisation, SpectralMoments, Tma};
/// let s = Tma::new(2.0_f64, 9.0, 3.3, 10.0, DepthFunction::Exact, Normalisation::Exact)?;
/// assert!((SpectralMoments::of(&s, f64::INFINITY).hs() - 2.0).abs() < 1e-8);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tma<T: Scalar> {
    jonswap: Jonswap<T>,
    depth: T,
    g: T,
    depth_function: DepthFunction,
    normalisation: Normalisation,
    a: T,
}

impl<T: Scalar> Tma<T> {
    /// TMA at depth `depth` \[m\] ∈ `[0.01, 1e5]` with `g` = [`G_STANDARD`]
    /// (9.81 m/s², DNV-RP-C205; another value: [`Tma::with_gravity`]); the other parameters as
    /// for [`Jonswap::new`] (same ranges).
    ///
    /// # Errors
    /// [`ParamError`] naming `hs`, `tp`, `gamma` or `depth`.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{DepthFunction, Normalisation, Tma};
    /// assert!(Tma::new(2.0_f64, 9.0, 3.3, -1.0, DepthFunction::Exact, Normalisation::Dnv).is_err());
    /// ```
    pub fn new(
        hs: T,
        tp: T,
        gamma: T,
        depth: T,
        depth_function: DepthFunction,
        normalisation: Normalisation,
    ) -> Result<Self, ParamError> {
        Self::build(
            hs,
            tp,
            gamma,
            depth,
            depth_function,
            normalisation,
            lit(G_STANDARD),
        )
    }

    /// The same spectrum with gravity `g` [m/s²] ∈ `[1e-3, 1e3]` in the dispersion relation
    /// and the depth function (the range of [`wavenumber`]); the
    /// normalisation is recomputed.
    ///
    /// # Errors
    /// [`ParamError`] naming `g`.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{DepthFunction, Normalisation, Tma, WaveSpectrum};
    /// let s = Tma::new(2.0_f64, 9.0, 3.3, 10.0, DepthFunction::Exact, Normalisation::Dnv)?;
    /// let paper = s.with_gravity(9.8)?;
    /// assert_eq!(paper.g(), 9.8);
    /// assert!(paper.phi(0.5) != s.phi(0.5)); // k = k(ω, h, g) changes with g
    /// assert!(s.with_gravity(0.0).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_gravity(&self, g: T) -> Result<Self, ParamError> {
        check::in_range("g", g, 1.0e-3, 1.0e3)?;
        Self::build(
            self.jonswap.hs,
            self.jonswap.tp,
            self.jonswap.gamma,
            self.depth,
            self.depth_function,
            self.normalisation,
            g,
        )
    }

    fn build(
        hs: T,
        tp: T,
        gamma: T,
        depth: T,
        depth_function: DepthFunction,
        normalisation: Normalisation,
        g: T,
    ) -> Result<Self, ParamError> {
        let jonswap = Jonswap::new(hs, tp, gamma, Normalisation::Dnv)?;
        check::positive("depth", depth)?;
        check::in_range("depth", depth, 1.0e-2, 1.0e5)?;
        let mut s = Self {
            jonswap,
            depth,
            g,
            depth_function,
            normalisation,
            a: jonswap.a,
        };
        if normalisation == Normalisation::Exact {
            let shape = |w: T| s.jonswap.shape(w) * s.phi(w);
            let m0 = integrate_peaks(&shape, s.jonswap.wp, s.jonswap.wp, T::zero(), None);
            s.a = hs * hs / lit::<T>(16.0) / m0;
        }
        Ok(s)
    }

    /// The depth function `φ(ω, h)` in use (→ 1 in deep water, ∝ ω² in shallow water).
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{DepthFunction, Normalisation, Tma};
    /// let s = Tma::new(2.0_f64, 9.0, 3.3, 1000.0, DepthFunction::Exact, Normalisation::Dnv)?;
    /// assert!((s.phi(1.0) - 1.0).abs() < 1e-12);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn phi(&self, omega: T) -> T {
        match self.depth_function {
            DepthFunction::Exact => {
                // Above MAX_OMEGA (1e3 rad/s) k h ≥ 1e6 · 0.01 / 1e3 = 10 for every accepted
                // depth and g: deep water, φ = 1 within 1e-8 (wavenumber refuses such
                // frequencies).
                if omega.is_finite() && omega.abs() > lit::<T>(super::MAX_OMEGA) {
                    return T::one();
                }
                let Ok(k) = wavenumber(omega.abs(), self.depth, self.g) else {
                    return T::zero() / T::zero();
                };
                let kh = k * self.depth;
                let th = kh.tanh();
                let two_kh = kh + kh;
                let ratio = if two_kh > lit::<T>(700.0) || !two_kh.sinh().is_finite() {
                    T::zero()
                } else if two_kh == T::zero() {
                    T::one()
                } else {
                    two_kh / two_kh.sinh()
                };
                if kh == T::zero() {
                    return T::zero();
                }
                th * th / (T::one() + ratio)
            }
            DepthFunction::ThompsonVincent => {
                // φ is even in ω (as the exact form): |ω|, so a large negative ω is deep water.
                let wh = omega.abs() * (self.depth / self.g).sqrt();
                let half = lit::<T>(0.5);
                if wh <= T::one() {
                    half * wh * wh
                } else if wh <= lit::<T>(2.0) {
                    let d = lit::<T>(2.0) - wh;
                    T::one() - half * d * d
                } else {
                    T::one()
                }
            }
        }
    }

    /// The normalisation factor `A` in use.
    #[must_use]
    pub fn normalisation_factor(&self) -> T {
        self.a
    }
    /// Water depth \[m\].
    #[must_use]
    pub fn depth(&self) -> T {
        self.depth
    }
    /// Gravity in the dispersion relation [m/s²] (example: [`Tma::with_gravity`]).
    #[must_use]
    pub fn g(&self) -> T {
        self.g
    }
    /// The normalisation asked for at construction.
    #[must_use]
    pub fn normalisation(&self) -> Normalisation {
        self.normalisation
    }
}

impl<T: Scalar> WaveSpectrum<T> for Tma<T> {
    fn density(&self, omega: T) -> T {
        let j = self.jonswap.shape(omega);
        if j == T::zero() || is_nan(j) {
            return j;
        }
        self.a * j * self.phi(omega)
    }
    fn breakpoints(&self) -> [T; 2] {
        [self.jonswap.wp, self.jonswap.wp]
    }
    fn tail_exponent(&self) -> T {
        lit(-5.0)
    }
}

/// The six named parameters of an [`OchiHubble`] spectrum before validation: what
/// [`OchiHubble::new`] takes (plain data; the ranges are checked there).
///
/// # Example
/// ```
/// use ttas::waves::{OchiHubble, OchiHubbleSpec};
/// let spec = OchiHubbleSpec { hs1: 2.0_f64, wp1: 0.6, lambda1: 3.0, hs2: 1.0, wp2: 1.2, lambda2: 2.0 };
/// assert_eq!(OchiHubble::new(spec)?.spec(), spec);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OchiHubbleSpec<T: Scalar> {
    /// Significant height of peak 1 \[m\].
    pub hs1: T,
    /// Peak frequency of peak 1 [rad/s].
    pub wp1: T,
    /// Shape parameter λ of peak 1.
    pub lambda1: T,
    /// Significant height of peak 2 \[m\] (0: no second peak).
    pub hs2: T,
    /// Peak frequency of peak 2 [rad/s].
    pub wp2: T,
    /// Shape parameter λ of peak 2.
    pub lambda2: T,
}

/// The six-parameter Ochi–Hubble spectrum: two generalised-gamma peaks (Ochi & Hubble 1976).
///
/// ```text
/// S(ω) = ¼ Σⱼ ((4λⱼ+1)/4 ωpⱼ⁴)^λⱼ / Γ(λⱼ) · Hsⱼ² / ω^(4λⱼ+1) · exp(−(4λⱼ+1)/4 (ωpⱼ/ω)⁴)
/// ```
/// Each peak integrates to `Hsⱼ²/16`, so `Hs = √(Hs1² + Hs2²)`.
///
/// # Example
/// ```
/// use ttas::waves::{OchiHubble, OchiHubbleSpec, SpectralMoments};
/// let s = OchiHubble::new(OchiHubbleSpec {
///     hs1: 3.0_f64, wp1: 0.5, lambda1: 3.0,
///     hs2: 2.0, wp2: 1.2, lambda2: 1.5,
/// })?;
/// let hs = SpectralMoments::of(&s, f64::INFINITY).hs();
/// assert!((hs - 13f64.sqrt()).abs() < 1e-8);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OchiHubble<T: Scalar> {
    hs: [T; 2],
    wp: [T; 2],
    lambda: [T; 2],
    /// `ln((4λ+1)/4)` and `ln Γ(λ)` per peak.
    ln_c: [T; 2],
    ln_g: [T; 2],
}

impl<T: Scalar> OchiHubble<T> {
    /// Peak 1 (`hs1` \[m\] ∈ [`HS_RANGE`](super::HS_RANGE), `wp1` [rad/s] ∈
    /// `[2π/100, 2π/0.1]` (the peak periods of [`TP_RANGE`](super::TP_RANGE)), shape `lambda1`
    /// ∈ (0, 30]) and peak 2 (`hs2` ∈ `[0, 100]`; a `hs2` below 1e-3 m (below
    /// [`HS_RANGE`](super::HS_RANGE)) contributes nothing measurable, `wp2` as `wp1`,
    /// `lambda2` ∈ (0, 30]).
    ///
    /// # Errors
    /// [`ParamError`] naming the offending field (`hs1`, `wp1`, `lambda1`, `hs2`, …).
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{OchiHubble, OchiHubbleSpec};
    /// let spec = OchiHubbleSpec { hs1: 1.0_f64, wp1: 0.5, lambda1: -1.0, hs2: 1.0, wp2: 1.0, lambda2: 1.0 };
    /// assert!(OchiHubble::new(spec).is_err());
    /// ```
    pub fn new(spec: OchiHubbleSpec<T>) -> Result<Self, ParamError> {
        let OchiHubbleSpec {
            hs1,
            wp1,
            lambda1,
            hs2,
            wp2,
            lambda2,
        } = spec;
        let (wp_min, wp_max) = (
            core::f64::consts::TAU / super::TP_RANGE.1,
            core::f64::consts::TAU / super::TP_RANGE.0,
        );
        check::positive("hs1", hs1)?;
        check::in_range("hs1", hs1, super::HS_RANGE.0, super::HS_RANGE.1)?;
        check::in_range("wp1", wp1, wp_min, wp_max)?;
        check::in_range("hs2", hs2, 0.0, super::HS_RANGE.1)?;
        check::in_range("wp2", wp2, wp_min, wp_max)?;
        check::positive("wp1", wp1)?;
        check::positive("lambda1", lambda1)?;
        check::in_range("lambda1", lambda1, 0.0, 30.0)?;
        check::non_negative("hs2", hs2)?;
        check::positive("wp2", wp2)?;
        check::positive("lambda2", lambda2)?;
        check::in_range("lambda2", lambda2, 0.0, 30.0)?;
        let lam = [lambda1, lambda2];
        let c = |l: T| ((lit::<T>(4.0) * l + T::one()) / lit::<T>(4.0)).ln();
        Ok(Self {
            hs: [hs1, hs2],
            wp: [wp1, wp2],
            lambda: lam,
            ln_c: [c(lambda1), c(lambda2)],
            ln_g: [ln_gamma(lambda1), ln_gamma(lambda2)],
        })
    }

    /// Its named parameters: `OchiHubble::new(s.spec())` rebuilds `s`.
    ///
    /// # Example
    /// See [`OchiHubbleSpec`].
    #[must_use]
    pub fn spec(&self) -> OchiHubbleSpec<T> {
        OchiHubbleSpec {
            hs1: self.hs[0],
            wp1: self.wp[0],
            lambda1: self.lambda[0],
            hs2: self.hs[1],
            wp2: self.wp[1],
            lambda2: self.lambda[1],
        }
    }

    /// Significant heights of the two peaks \[m\].
    #[must_use]
    pub fn hs_peaks(&self) -> [T; 2] {
        self.hs
    }
    /// Peak frequencies [rad/s].
    #[must_use]
    pub fn wp_peaks(&self) -> [T; 2] {
        self.wp
    }
    /// Shape parameters λ.
    #[must_use]
    pub fn lambdas(&self) -> [T; 2] {
        self.lambda
    }
}

impl<T: Scalar> WaveSpectrum<T> for OchiHubble<T> {
    fn density(&self, omega: T) -> T {
        if is_nan(omega) {
            return omega;
        }
        if not_positive(omega) || !omega.is_finite() {
            return T::zero();
        }
        let mut s = T::zero();
        for j in 0..2 {
            if self.hs[j] == T::zero() {
                continue;
            }
            let u = self.wp[j] / omega;
            if !u.is_finite() {
                continue;
            }
            let l = self.lambda[j];
            let p = lit::<T>(4.0) * l + T::one();
            let c = p / lit::<T>(4.0);
            let u2 = u * u;
            let e = (l * self.ln_c[j] + p * u.ln() - c * u2 * u2 - self.ln_g[j]).exp();
            s += self.hs[j] * self.hs[j] / (lit::<T>(4.0) * self.wp[j]) * e;
        }
        s
    }
    fn breakpoints(&self) -> [T; 2] {
        let (a, b) = (self.wp[0], self.wp[1]);
        if a <= b {
            [a, b]
        } else {
            [b, a]
        }
    }
    fn tail_exponent(&self) -> T {
        let l = if self.hs[1] == T::zero() {
            self.lambda[0]
        } else {
            self.lambda[0].min(self.lambda[1])
        };
        -(lit::<T>(4.0) * l + T::one())
    }
}

/// One peak of a Torsethaugen spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TorsethaugenPeak<T: Scalar> {
    hs: T,
    tp: T,
    wp: T,
    gamma: T,
    ln_gamma: T,
    /// The factor multiplying `Hⱼ²/(16 ωpⱼ) u⁴ e^{−u⁴} γ^b`: `G0 Aγ` or exact.
    a: T,
}

impl<T: Scalar> TorsethaugenPeak<T> {
    fn new(hs: T, tp: T, gamma: T, normalisation: Normalisation) -> Self {
        let gamma = gamma.max(T::one());
        let ln_g = gamma.ln();
        let mut p = Self {
            hs,
            tp,
            wp: T::two_pi() / tp,
            gamma,
            ln_gamma: ln_g,
            a: T::one(),
        };
        p.a = match normalisation {
            Normalisation::Dnv => {
                lit::<T>(TORSETHAUGEN_G0) * (T::one() + lit::<T>(1.1) * ln_g.powf(lit(1.19)))
                    / gamma
            }
            Normalisation::Exact => {
                if hs == T::zero() {
                    T::zero()
                } else {
                    let shape = |w: T| p.shape(w);
                    let m0 = integrate_peaks(&shape, p.wp, p.wp, T::zero(), None);
                    hs * hs / lit::<T>(16.0) / m0
                }
            }
        };
        p
    }

    #[inline]
    fn shape(&self, omega: T) -> T {
        if self.hs == T::zero() || not_positive(omega) || !omega.is_finite() {
            return T::zero();
        }
        let u = self.wp / omega;
        if !u.is_finite() {
            return T::zero();
        }
        let u2 = u * u;
        let e = (lit::<T>(4.0) * u.ln() - u2 * u2).exp();
        let sigma = if omega <= self.wp {
            lit::<T>(0.07)
        } else {
            lit::<T>(0.09)
        };
        let d = (omega / self.wp - T::one()) / sigma;
        let b = (-lit::<T>(0.5) * d * d).exp();
        self.hs * self.hs / (lit::<T>(16.0) * self.wp) * e * (b * self.ln_gamma).exp()
    }
}

/// The Torsethaugen two-peak (wind sea + swell) spectrum in the simplified form of
/// DNV-RP-C205 §3.5.7 (Torsethaugen & Haver 2004); equations in the [module docs](self).
///
/// # Example
/// ```
/// use ttas::waves::{Normalisation, SpectralMoments, Torsethaugen};
/// let s = Torsethaugen::new(4.0_f64, 12.0, Normalisation::Exact)?;
/// assert!((SpectralMoments::of(&s, f64::INFINITY).hs() - 4.0).abs() < 1e-8);
/// // 12 s > Tpf = 6.6·4^(1/3) = 10.5 s: swell dominated, the primary peak is at Tp
/// assert_eq!(s.primary().1, 12.0);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Torsethaugen<T: Scalar> {
    hs: T,
    tp: T,
    g: T,
    peaks: [TorsethaugenPeak<T>; 2],
    normalisation: Normalisation,
}

impl<T: Scalar> Torsethaugen<T> {
    /// Torsethaugen spectrum for `hs` \[m\] ∈ [`HS_RANGE`](super::HS_RANGE) (`[1e-3, 100]`)
    /// and `tp` \[s\] ∈ [`TP_RANGE`](super::TP_RANGE) (`[0.1, 100]`), `g` =
    /// [`G_STANDARD`] (9.81 m/s², DNV-RP-C205; another value:
    /// [`Torsethaugen::with_gravity`]) in the steepness of the peak-enhancement factor. A
    /// secondary peak below 1e-6 `hs` is dropped (its energy is below 1e-12 of the total and
    /// its exact normalisation would underflow).
    ///
    /// # Errors
    /// [`ParamError`] naming `hs` or `tp`.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{Normalisation, Torsethaugen};
    /// assert!(Torsethaugen::new(f64::NAN, 10.0, Normalisation::Dnv).is_err());
    /// ```
    pub fn new(hs: T, tp: T, normalisation: Normalisation) -> Result<Self, ParamError> {
        Self::build(hs, tp, normalisation, lit(G_STANDARD))
    }

    /// The same sea state with gravity `g` [m/s²] ∈ `[1e-3, 1e3]` in the steepness
    /// `2π H/(g Tp²)` that sets the peaks' γ (and so their normalisation).
    ///
    /// # Errors
    /// [`ParamError`] naming `g`.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{Normalisation, Torsethaugen};
    /// let s = Torsethaugen::new(4.0_f64, 8.0, Normalisation::Dnv)?;
    /// let paper = s.with_gravity(9.8)?;
    /// assert_eq!(paper.g(), 9.8);
    /// assert!(paper.primary().2 > s.primary().2); // γ grows with the steepness 2πH/(gTp²)
    /// assert!(s.with_gravity(f64::NAN).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_gravity(&self, g: T) -> Result<Self, ParamError> {
        check::in_range("g", g, 1.0e-3, 1.0e3)?;
        Self::build(self.hs, self.tp, self.normalisation, g)
    }

    fn build(hs: T, tp: T, normalisation: Normalisation, g: T) -> Result<Self, ParamError> {
        check::positive("hs", hs)?;
        check::positive("tp", tp)?;
        check::in_range("hs", hs, super::HS_RANGE.0, super::HS_RANGE.1)?;
        check::in_range("tp", tp, super::TP_RANGE.0, super::TP_RANGE.1)?;
        let third = lit::<T>(1.0 / 3.0);
        let tpf = lit::<T>(6.6) * hs.powf(third);
        let steep_exp = lit::<T>(0.857);
        let (p1, p2) = if tp <= tpf {
            let tl = lit::<T>(2.0) * hs.sqrt();
            let el = if tpf > tl {
                ((tpf - tp) / (tpf - tl)).min(T::one())
            } else {
                T::one()
            };
            let e2 = lit::<T>(2.0) * el;
            let rw = lit::<T>(0.7) + lit::<T>(0.3) * (-(e2 * e2)).exp();
            let h1 = rw * hs;
            let gamma = lit::<T>(35.0) * (T::two_pi() * h1 / (g * tp * tp)).powf(steep_exp);
            let mut h2 = (T::one() - rw * rw).max(T::zero()).sqrt() * hs;
            if h2 < lit::<T>(1e-6) * hs {
                h2 = T::zero();
            }
            (
                TorsethaugenPeak::new(h1, tp, gamma, normalisation),
                TorsethaugenPeak::new(h2, tpf + lit(2.0), T::one(), normalisation),
            )
        } else {
            let tu = lit::<T>(25.0);
            let eu = if tu > tpf {
                ((tp - tpf) / (tu - tpf)).min(T::one())
            } else {
                T::one()
            };
            let q = eu / lit::<T>(0.3);
            let rs = lit::<T>(0.6) + lit::<T>(0.4) * (-(q * q)).exp();
            let h1 = rs * hs;
            let gamma = lit::<T>(35.0)
                * (T::two_pi() * hs / (g * tpf * tpf)).powf(steep_exp)
                * (T::one() + lit::<T>(6.0) * eu);
            let h2 = (T::one() - rs * rs).max(T::zero()).sqrt() * hs;
            let tp2 = lit::<T>(6.6) * h2.powf(third);
            let p2 = if h2 >= lit::<T>(1e-6) * hs {
                TorsethaugenPeak::new(h2, tp2, T::one(), normalisation)
            } else {
                // Degenerate (no secondary energy): a zero peak at the primary period.
                TorsethaugenPeak::new(T::zero(), tp, T::one(), normalisation)
            };
            (TorsethaugenPeak::new(h1, tp, gamma, normalisation), p2)
        };
        Ok(Self {
            hs,
            tp,
            g,
            peaks: [p1, p2],
            normalisation,
        })
    }

    /// The primary peak `(Hs1 \[m\], Tp1 \[s\], γ)`.
    #[must_use]
    pub fn primary(&self) -> (T, T, T) {
        let p = &self.peaks[0];
        (p.hs, p.tp, p.gamma)
    }
    /// The secondary peak `(Hs2 \[m\], Tp2 \[s\], γ = 1)`.
    #[must_use]
    pub fn secondary(&self) -> (T, T, T) {
        let p = &self.peaks[1];
        (p.hs, p.tp, p.gamma)
    }
    /// The normalisation factors of the two peaks (`G0 Aγ` for [`Normalisation::Dnv`]).
    #[must_use]
    pub fn normalisation_factors(&self) -> [T; 2] {
        [self.peaks[0].a, self.peaks[1].a]
    }
    /// Significant wave height parameter \[m\].
    #[must_use]
    pub fn hs(&self) -> T {
        self.hs
    }
    /// Peak period parameter \[s\].
    #[must_use]
    pub fn tp(&self) -> T {
        self.tp
    }
    /// Gravity in the steepness [m/s²] (example: [`Torsethaugen::with_gravity`]).
    #[must_use]
    pub fn g(&self) -> T {
        self.g
    }
    /// The normalisation asked for at construction.
    #[must_use]
    pub fn normalisation(&self) -> Normalisation {
        self.normalisation
    }
}

impl<T: Scalar> WaveSpectrum<T> for Torsethaugen<T> {
    fn density(&self, omega: T) -> T {
        if is_nan(omega) {
            return omega;
        }
        self.peaks[0].a * self.peaks[0].shape(omega) + self.peaks[1].a * self.peaks[1].shape(omega)
    }
    fn breakpoints(&self) -> [T; 2] {
        let (a, b) = (self.peaks[0].wp, self.peaks[1].wp);
        if a <= b {
            [a, b]
        } else {
            [b, a]
        }
    }
    fn tail_exponent(&self) -> T {
        lit(-4.0)
    }
}

impl<T: Scalar, S: WaveSpectrum<T> + ?Sized> WaveSpectrum<T> for &S {
    fn density(&self, omega: T) -> T {
        (**self).density(omega)
    }
    fn breakpoints(&self) -> [T; 2] {
        (**self).breakpoints()
    }
    fn tail_exponent(&self) -> T {
        (**self).tail_exponent()
    }
}

/// `∫ f` over `[lo, cutoff]` (or `[lo, ∞)` when `cutoff` is `None`), split at `b1 ≤ b2`.
pub(crate) fn integrate_peaks<T: Scalar>(
    f: &impl Fn(T) -> T,
    b1: T,
    b2: T,
    lo: T,
    cutoff: Option<T>,
) -> T {
    let mut edges = [lo, b1.max(lo), b2.max(lo)];
    if let Some(c) = cutoff {
        for e in &mut edges {
            *e = e.min(c);
        }
    }
    let mut sum = integrate(f, edges[0], edges[1], PANELS);
    if edges[2] > edges[1] * lit::<T>(1.0 + 1e-9) {
        sum += integrate(f, edges[1], edges[2], PANELS);
    }
    match cutoff {
        Some(c) => {
            if c > edges[2] {
                sum += integrate(f, edges[2], c, PANELS * 2);
            }
        }
        None => {
            if edges[2] > T::zero() {
                sum += integrate_tail(f, edges[2], PANELS * 2);
            }
        }
    }
    sum
}

/// Spectral moments `mₙ = ∫₀^ωc ωⁿ S(ω) dω` and the periods derived from them.
///
/// ```text
/// Hs = Hm0 = 4 √m0,  Tm01 = 2π m0/m1,  Tz = Tm02 = 2π √(m0/m2),  Te = Tm−10 = 2π m−1/m0
/// ```
/// With an infinite cut-off, a moment whose integral diverges (`n + p ≥ −1` for a tail
/// `ω^p`, e.g. `m4` of every ω⁻⁵ spectrum) is `+∞`.
///
/// # Example
/// ```
/// use ttas::waves::{PiersonMoskowitz, SpectralMoments};
/// let m = SpectralMoments::of(&PiersonMoskowitz::new(2.0_f64, 10.0)?, f64::INFINITY);
/// // PM closed form: Tz = Tp / (5π²/4)^(1/4) = 0.71037 Tp
/// assert!((m.tz() / 10.0 - 0.710_37).abs() < 1e-5);
/// assert!(m.m4.is_infinite());
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralMoments<T: Scalar> {
    /// `m−1` [m²·s].
    pub m_minus1: T,
    /// `m0` \[m²\].
    pub m0: T,
    /// `m1` [m²/s].
    pub m1: T,
    /// `m2` [m²/s²].
    pub m2: T,
    /// `m4` [m²/s⁴].
    pub m4: T,
}

impl<T: Scalar> SpectralMoments<T> {
    /// The moments of `spectrum` over `[0, cutoff]` [rad/s]; `cutoff = ∞` integrates the
    /// whole spectrum.
    ///
    /// # Example
    /// ```
    /// use ttas::waves::{Jonswap, Normalisation, SpectralMoments};
    /// let s = Jonswap::new(2.5_f64, 8.0, 3.3, Normalisation::Exact)?;
    /// let m = SpectralMoments::of(&s, 3.0);
    /// assert!(m.m4.is_finite() && m.m0 < 2.5 * 2.5 / 16.0);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn of<S: WaveSpectrum<T> + ?Sized>(spectrum: &S, cutoff: T) -> Self {
        let [b1, b2] = spectrum.breakpoints();
        let finite_cut = if cutoff.is_finite() {
            Some(cutoff.max(T::zero()))
        } else {
            None
        };
        let p = spectrum.tail_exponent();
        let moment = |n: i32| -> T {
            if finite_cut.is_none() && lit::<T>(f64::from(n)) + p >= -T::one() {
                return T::one() / T::zero();
            }
            let f = |w: T| spectrum.density(w) * w.powi(n);
            integrate_peaks(&f, b1, b2, T::zero(), finite_cut)
        };
        Self {
            m_minus1: moment(-1),
            m0: moment(0),
            m1: moment(1),
            m2: moment(2),
            m4: moment(4),
        }
    }

    /// `Hm0 = 4 √m0` \[m\].
    #[must_use]
    pub fn hs(&self) -> T {
        lit::<T>(4.0) * self.m0.sqrt()
    }
    /// Mean period `Tm01 = 2π m0/m1` \[s\].
    #[must_use]
    pub fn tm01(&self) -> T {
        T::two_pi() * self.m0 / self.m1
    }
    /// Zero-crossing period `Tz = Tm02 = 2π √(m0/m2)` \[s\].
    #[must_use]
    pub fn tz(&self) -> T {
        T::two_pi() * (self.m0 / self.m2).sqrt()
    }
    /// Energy period `Te = Tm−10 = 2π m−1/m0` \[s\].
    #[must_use]
    pub fn te(&self) -> T {
        T::two_pi() * self.m_minus1 / self.m0
    }
    /// Spectral bandwidth `ε = √(1 − m2²/(m0 m4))` (0 for an infinite `m4`'s limit is 1).
    #[must_use]
    pub fn bandwidth(&self) -> T {
        (T::one() - self.m2 * self.m2 / (self.m0 * self.m4))
            .max(T::zero())
            .sqrt()
    }
}

/// The frequency of the spectrum's global maximum [rad/s] (`Tp = 2π/ωp`), found by a
/// logarithmic scan and golden-section refinement (relative accuracy ≈ 1e-10 in f64).
///
/// # Example
/// ```
/// use ttas::waves::{peak_frequency, Jonswap, Normalisation};
/// let s = Jonswap::new(2.5_f64, 8.0, 3.3, Normalisation::Exact)?;
/// let wp = peak_frequency(&s);
/// assert!((2.0 * core::f64::consts::PI / wp - 8.0).abs() < 1e-6);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[must_use]
pub fn peak_frequency<T: Scalar, S: WaveSpectrum<T> + ?Sized>(spectrum: &S) -> T {
    let [b1, b2] = spectrum.breakpoints();
    let lo = b1 * lit::<T>(0.25);
    let hi = b2 * lit::<T>(4.0);
    let n = 800;
    let ratio = (hi / lo).ln() / lit::<T>(n as f64);
    let at = |i: usize| lo * (ratio * lit::<T>(i as f64)).exp();
    let mut best = 1;
    let mut best_v = spectrum.density(at(1));
    for i in 2..n {
        let v = spectrum.density(at(i));
        if v > best_v {
            best_v = v;
            best = i;
        }
    }
    let (mut a, mut b) = (at(best - 1), at(best + 1));
    let inv_phi = lit::<T>(0.618_033_988_749_894_9);
    let mut c = b - (b - a) * inv_phi;
    let mut d = a + (b - a) * inv_phi;
    let (mut fc, mut fd) = (spectrum.density(c), spectrum.density(d));
    for _ in 0..120 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - (b - a) * inv_phi;
            fc = spectrum.density(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + (b - a) * inv_phi;
            fd = spectrum.density(d);
        }
        if (b - a) <= T::default_epsilon() * lit::<T>(4.0) * b {
            break;
        }
    }
    (a + b) * lit::<T>(0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pm_moments_closed_form() {
        // PM: m0 = Hs²/16, m−1, m1, m2 in closed form via Γ: mₙ = Hs²/16 ωpⁿ (5/4)^(n/4) Γ(1 − n/4)
        let s = PiersonMoskowitz::new(2.0_f64, 9.0).unwrap();
        let m = SpectralMoments::of(&s, f64::INFINITY);
        let wp = 2.0 * core::f64::consts::PI / 9.0;
        let m0 = 0.25;
        let want =
            |n: f64| m0 * wp.powf(n) * 1.25_f64.powf(n / 4.0) * super::super::gamma(1.0 - n / 4.0);
        assert!((m.m0 / m0 - 1.0).abs() < 1e-12);
        assert!((m.m1 / want(1.0) - 1.0).abs() < 1e-11);
        assert!((m.m2 / want(2.0) - 1.0).abs() < 1e-11);
        assert!((m.m_minus1 / want(-1.0) - 1.0).abs() < 1e-11);
    }

    #[test]
    fn density_edges() {
        let s = Jonswap::new(2.0_f64, 8.0, 3.3, Normalisation::Dnv).unwrap();
        assert_eq!(s.density(0.0).to_bits(), 0);
        assert_eq!(s.density(-1.0).to_bits(), 0);
        assert_eq!(s.density(f64::INFINITY).to_bits(), 0);
        assert_eq!(s.density(1e-300).to_bits(), 0);
        assert!(s.density(f64::NAN).is_nan());
    }
}

/// `serde` (feature `serde`): each spectrum as the arguments of its constructor, validated by
/// it (the cached `ωp`, `ln γ` and normalisation factors are rebuilt, not serialised):
///
/// - [`PiersonMoskowitz`] (and [`Bretschneider`]): `{hs, tp}` \[m, s\] ([`PiersonMoskowitz::new`];
///   one built by [`PiersonMoskowitz::fully_developed`] reads back as `new(hs, tp)`);
/// - [`Jonswap`]: `{hs, tp, gamma, sigma_a, sigma_b, normalisation}`
///   ([`Jonswap::with_widths`]; `sigma_a`, `sigma_b` default to 0.07, 0.09 and
///   `normalisation` to [`Normalisation::Exact`]);
/// - [`Tma`]: `{hs, tp, gamma, depth, depth_function, normalisation, g}` ([`Tma::new`],
///   [`Tma::with_gravity`]; `depth_function`, `normalisation` default to `Exact`, `g` to
///   [`G_STANDARD`](super::G_STANDARD));
/// - [`OchiHubble`]: `{hs1, wp1, lambda1, hs2, wp2, lambda2}` ([`OchiHubble::new`] of an
///   [`OchiHubbleSpec`](super::OchiHubbleSpec));
/// - [`Torsethaugen`]: `{hs, tp, normalisation, g}` ([`Torsethaugen::new`],
///   [`Torsethaugen::with_gravity`]; `normalisation` defaults to `Exact`, `g` to
///   [`G_STANDARD`](super::G_STANDARD)).
///
/// The other fields are required. [`Normalisation`] and [`DepthFunction`] are their variant
/// names (`"Exact"`, `"Dnv"`, `"ThompsonVincent"`).
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::Torsethaugen;
    use super::{DepthFunction, Jonswap, Normalisation, OchiHubble, PiersonMoskowitz, Tma};
    use crate::scalar::lit;
    use crate::scalar::Scalar;
    use crate::validate::{check, ParamError};

    fn sigma_a<T: Scalar>() -> T {
        lit(0.07)
    }
    fn sigma_b<T: Scalar>() -> T {
        lit(0.09)
    }
    fn g_standard<T: Scalar>() -> T {
        lit(super::G_STANDARD)
    }

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "PiersonMoskowitz",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct PmRepr<T: Scalar> {
        hs: T,
        tp: T,
    }

    impl<T: Scalar> From<&PiersonMoskowitz<T>> for PmRepr<T> {
        fn from(s: &PiersonMoskowitz<T>) -> Self {
            Self { hs: s.hs, tp: s.tp }
        }
    }

    impl<T: Scalar> PmRepr<T> {
        fn build(self) -> Result<PiersonMoskowitz<T>, ParamError> {
            PiersonMoskowitz::new(self.hs, self.tp)
        }
    }

    crate::serde_impls::via_repr!(PiersonMoskowitz, PmRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Jonswap",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct JonswapRepr<T: Scalar> {
        hs: T,
        tp: T,
        gamma: T,
        #[serde(default = "sigma_a")]
        sigma_a: T,
        #[serde(default = "sigma_b")]
        sigma_b: T,
        #[serde(default)]
        normalisation: Normalisation,
    }

    impl<T: Scalar> From<&Jonswap<T>> for JonswapRepr<T> {
        fn from(s: &Jonswap<T>) -> Self {
            Self {
                hs: s.hs,
                tp: s.tp,
                gamma: s.gamma,
                sigma_a: s.sigma_a,
                sigma_b: s.sigma_b,
                normalisation: s.normalisation,
            }
        }
    }

    impl<T: Scalar> JonswapRepr<T> {
        fn build(self) -> Result<Jonswap<T>, ParamError> {
            Jonswap::with_widths(
                self.hs,
                self.tp,
                self.gamma,
                self.sigma_a,
                self.sigma_b,
                self.normalisation,
            )
        }
    }

    crate::serde_impls::via_repr!(Jonswap, JonswapRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Tma",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct TmaRepr<T: Scalar> {
        hs: T,
        tp: T,
        gamma: T,
        depth: T,
        #[serde(default)]
        depth_function: DepthFunction,
        #[serde(default)]
        normalisation: Normalisation,
        #[serde(default = "g_standard")]
        g: T,
    }

    impl<T: Scalar> From<&Tma<T>> for TmaRepr<T> {
        fn from(s: &Tma<T>) -> Self {
            Self {
                hs: s.jonswap.hs,
                tp: s.jonswap.tp,
                gamma: s.jonswap.gamma,
                depth: s.depth,
                depth_function: s.depth_function,
                normalisation: s.normalisation,
                g: s.g,
            }
        }
    }

    impl<T: Scalar> TmaRepr<T> {
        fn build(self) -> Result<Tma<T>, ParamError> {
            check::in_range("g", self.g, 1.0e-3, 1.0e3)?;
            Tma::build(
                self.hs,
                self.tp,
                self.gamma,
                self.depth,
                self.depth_function,
                self.normalisation,
                self.g,
            )
        }
    }

    crate::serde_impls::via_repr!(Tma, TmaRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "OchiHubble",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct OchiRepr<T: Scalar> {
        hs1: T,
        wp1: T,
        lambda1: T,
        hs2: T,
        wp2: T,
        lambda2: T,
    }

    impl<T: Scalar> From<&OchiHubble<T>> for OchiRepr<T> {
        fn from(s: &OchiHubble<T>) -> Self {
            Self {
                hs1: s.hs[0],
                wp1: s.wp[0],
                lambda1: s.lambda[0],
                hs2: s.hs[1],
                wp2: s.wp[1],
                lambda2: s.lambda[1],
            }
        }
    }

    impl<T: Scalar> OchiRepr<T> {
        fn build(self) -> Result<OchiHubble<T>, ParamError> {
            OchiHubble::new(super::OchiHubbleSpec {
                hs1: self.hs1,
                wp1: self.wp1,
                lambda1: self.lambda1,
                hs2: self.hs2,
                wp2: self.wp2,
                lambda2: self.lambda2,
            })
        }
    }

    crate::serde_impls::via_repr!(OchiHubble, OchiRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Torsethaugen",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct TorsethaugenRepr<T: Scalar> {
        hs: T,
        tp: T,
        #[serde(default)]
        normalisation: Normalisation,
        #[serde(default = "g_standard")]
        g: T,
    }

    impl<T: Scalar> From<&Torsethaugen<T>> for TorsethaugenRepr<T> {
        fn from(s: &Torsethaugen<T>) -> Self {
            Self {
                hs: s.hs,
                tp: s.tp,
                normalisation: s.normalisation,
                g: s.g,
            }
        }
    }

    impl<T: Scalar> TorsethaugenRepr<T> {
        fn build(self) -> Result<Torsethaugen<T>, ParamError> {
            check::in_range("g", self.g, 1.0e-3, 1.0e3)?;
            Torsethaugen::build(self.hs, self.tp, self.normalisation, self.g)
        }
    }

    crate::serde_impls::via_repr!(Torsethaugen, TorsethaugenRepr);
}
