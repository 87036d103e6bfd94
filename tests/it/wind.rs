//! Wind on the load: the synthesised turbulence has the spectrum it was built from (binned
//! periodogram within the chi-square sampling error, both spectra), its variance is the
//! spectrum's integral over the grid, the seed decides the series, evaluation allocates
//! nothing, and every valid input gives finite values (proptests), degenerate ones exact zeros
//! or typed errors.

use nalgebra::Vector3;
use proptest::prelude::*;
use ttas::frames::{rot_x, rot_y, rot_z};
use ttas::wind::{Amplitudes, DragLoad, FrequencyGrid, MeanWind, Wind, WindProfile, WindSpectrum};

use crate::common::counting_alloc;

/// In-place radix-2 FFT (test reference), `re`/`im` of length 2^m.
fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = -core::f64::consts::TAU / len as f64;
        for start in (0..n).step_by(len) {
            for k in 0..len / 2 {
                let (s, c) = (ang * k as f64).sin_cos();
                let (a, b) = (start + k, start + k + len / 2);
                let (xr, xi) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - xr;
                im[b] = im[a] - xi;
                re[a] += xr;
                im[a] += xi;
            }
        }
        len <<= 1;
    }
}

/// Regularised lower incomplete gamma `P(s, x)` by its series (test reference).
fn gamma_p(s: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let (mut term, mut sum) = (1.0 / s, 1.0 / s);
    for k in 1..10_000 {
        term *= x / (s + k as f64);
        sum += term;
        if term < sum * 1e-17 {
            break;
        }
    }
    (s * x.ln() - x - ttas::waves::ln_gamma(s)).exp() * sum
}

/// The `p` quantile of chi-square with `nu` degrees of freedom (bisection on `P(ν/2, x/2)`).
fn chi2_quantile(nu: f64, p: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, nu * 10.0 + 100.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if gamma_p(nu / 2.0, mid / 2.0) < p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn chi2_quantiles_match_tables() {
    // χ²₁₀: 0.05 → 3.940, 0.95 → 18.307 (standard tables)
    assert!((chi2_quantile(10.0, 0.05) - 3.940).abs() < 1e-3);
    assert!((chi2_quantile(10.0, 0.95) - 18.307).abs() < 1e-3);
}

/// `∫ S df` over `[a, b]` by composite Simpson with 2000 intervals in `s`, `f = a + (b − a)s⁴`
/// (test reference, independent of the crate's quadrature: the substitution smooths Frøya's
/// `f^0.468` cusp at `f = 0`; error below 1e-8 relative on the bins used).
fn integral(s: &WindSpectrum<f64>, a: f64, b: f64) -> f64 {
    let n = 2000;
    let h = 1.0 / n as f64;
    let g = |x: f64| s.density(a + (b - a) * x.powi(4)) * 4.0 * (b - a) * x.powi(3);
    let mut acc = g(0.0) + g(1.0);
    for i in 1..n {
        acc += g(h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    acc * h / 3.0
}

/// The grid of the periodogram tests: 512 components up to 1 Hz, `Δf` = 1/512 Hz, repeat
/// period 1024 s; the record is one period sampled 2^14 times (dt = 1/16 s, Nyquist 8 Hz), so
/// component i sits exactly on Fourier bin 2i + 1 and the periodogram has no leakage: a longer
/// record would add no information (the series repeats).
const N_COMPONENTS: usize = 512;
const N_SAMPLES: usize = 1 << 14;
const HEIGHT: f64 = 25.0;

/// One-sided periodogram `P_k = 2|X_k|²/N²` (power of the component at bin k: `a²/2`) of the
/// along-wind turbulence read through `Wind::velocity` (mean direction along x0).
fn periodogram(wind: &Wind<f64>) -> Vec<f64> {
    let period = wind.grid().unwrap().repeat_period();
    let dt = period / N_SAMPLES as f64;
    let mean = wind.mean().speed_at(HEIGHT);
    let mut re: Vec<f64> = (0..N_SAMPLES)
        .map(|j| wind.velocity(j as f64 * dt, HEIGHT).x - mean)
        .collect();
    let mut im = vec![0.0; N_SAMPLES];
    fft(&mut re, &mut im);
    let n2 = (N_SAMPLES * N_SAMPLES) as f64;
    (0..N_SAMPLES / 2)
        .map(|k| 2.0 * (re[k] * re[k] + im[k] * im[k]) / n2)
        .collect()
}

/// The binned periodogram of a Rayleigh-amplitude series against the spectrum integrated over
/// each bin. 32 bins of 16 components (1/32 Hz wide, 0 to 1 Hz). Each component's power is
/// `wᵢ = ∫ S df` over its grid bin times an exponential variable, so a bin's power over its
/// expectation is a weighted sum of χ²₂/2 variables, taken as χ²_ν/ν with Satterthwaite's
/// effective degrees of freedom `ν = 2 (Σwᵢ)²/Σwᵢ²` (ν = 32 for a flat bin, 10 in Frøya's
/// steep lowest bin, 22 in Kaimal's). Each bin must lie within the two-sided 99.9 % interval
/// (a family-wise false alarm ≤ 3.2 % over the 32 bins for a random seed; the seed is fixed).
/// The expectation `Σwᵢ` (the crate's band variances) is checked separately against this
/// file's quadrature of `∫ S` over the bin, to 1e-6. Power off the component bins is zero to
/// rounding (no component off the grid: a frequency in rad/s taken as Hz would show here).
fn check_spectrum(spectrum: WindSpectrum<f64>, seed: u64) {
    let grid = FrequencyGrid::new(N_COMPONENTS, 1.0).unwrap();
    let mean = MeanWind::new(10.0, 0.0, WindProfile::open_sea()).unwrap();
    let wind = Wind::new(mean, &spectrum, grid, seed, Amplitudes::Rayleigh).unwrap();
    let p = periodogram(&wind);
    let total: f64 = p.iter().sum();
    let off: f64 = p
        .iter()
        .enumerate()
        .filter(|(k, _)| k % 2 == 0 || *k > 2 * N_COMPONENTS)
        .map(|(_, x)| x)
        .sum();
    assert!(
        off < 1e-20 * total.max(1.0),
        "power off the grid: {off} of {total}"
    );
    // the periodogram holds exactly the components' a²/2
    for (i, c) in wind.components().iter().enumerate() {
        let pk = p[2 * i + 1];
        let want = 0.5 * c.amplitude * c.amplitude;
        assert!((pk - want).abs() <= 1e-9 * want + 1e-18, "{i}: {pk} {want}");
    }
    let df = grid.spacing();
    let per_bin = 16;
    let (mut pooled, mut nu_total) = (0.0, 0.0);
    for b in 0..N_COMPONENTS / per_bin {
        let (lo, hi) = ((b * per_bin) as f64 * df, ((b + 1) * per_bin) as f64 * df);
        let target = integral(&spectrum, lo, hi);
        let w: Vec<f64> = (b * per_bin..(b + 1) * per_bin)
            .map(|i| spectrum.band_variance(i as f64 * df, (i + 1) as f64 * df))
            .collect();
        let (sw, sw2) = (w.iter().sum::<f64>(), w.iter().map(|x| x * x).sum::<f64>());
        assert!(
            (sw / target - 1.0).abs() < 1e-6,
            "bin {b}: {sw} vs {target}"
        );
        let nu = 2.0 * sw * sw / sw2;
        let power: f64 = (b * per_bin..(b + 1) * per_bin).map(|i| p[2 * i + 1]).sum();
        let ratio = power / target;
        let (q_lo, q_hi) = (
            chi2_quantile(nu, 0.0005) / nu,
            chi2_quantile(nu, 0.9995) / nu,
        );
        assert!(
            ratio > q_lo && ratio < q_hi,
            "bin {b} [{lo}, {hi}] Hz: power/target {ratio} outside [{q_lo}, {q_hi}] (ν = {nu})"
        );
        pooled += nu * ratio;
        nu_total += nu;
    }
    // pooled over the bins (independent components): Σ ν_b r_b ~ χ² with Σ ν_b degrees of
    // freedom (≈ 1000 here: a 99.9 % interval of about ±15 %, where one bin's is ±50 %)
    let (q_lo, q_hi) = (
        chi2_quantile(nu_total, 0.0005),
        chi2_quantile(nu_total, 0.9995),
    );
    assert!(
        pooled > q_lo && pooled < q_hi,
        "pooled {pooled} outside [{q_lo}, {q_hi}] (ν = {nu_total})"
    );
}

#[test]
fn froya_series_has_its_spectrum() {
    check_spectrum(WindSpectrum::froya(10.0, HEIGHT).unwrap(), 11);
}

#[test]
fn kaimal_series_has_its_spectrum() {
    check_spectrum(WindSpectrum::kaimal_iec(10.0, 1.2, HEIGHT).unwrap(), 12);
}

/// With deterministic amplitudes the sample variance over one repeat period (2048 samples:
/// above Nyquist for 1 Hz, so the discrete sums are exact) is `Σ aᵢ²/2` to rounding, and that
/// is `∫₀^{f_max} S df` (this file's quadrature, 1e-6); the spectrum's total variance is
/// larger by the tail above `f_max` (an `f^(−5/3)` tail: several per cent at 1 Hz).
#[test]
fn series_variance_is_the_spectrum_integral() {
    for spectrum in [
        WindSpectrum::froya(15.0, HEIGHT).unwrap(),
        WindSpectrum::kaimal(15.0, 2.0, 300.0).unwrap(),
    ] {
        let grid = FrequencyGrid::new(N_COMPONENTS, 1.0).unwrap();
        let mean = MeanWind::new(15.0, 1.0, WindProfile::logarithmic(1e-3).unwrap()).unwrap();
        let wind = Wind::new(mean, &spectrum, grid, 3, Amplitudes::Deterministic).unwrap();
        let n = 2048;
        let dt = grid.repeat_period() / n as f64;
        let xs: Vec<f64> = (0..n)
            .map(|j| wind.turbulence(j as f64 * dt).value)
            .collect();
        let m = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / n as f64;
        assert!(m.abs() < 1e-12, "{m}");
        assert!((var / wind.series_variance() - 1.0).abs() < 1e-10);
        let band = integral(&spectrum, 0.0, 1.0);
        assert!((var / band - 1.0).abs() < 1e-6, "{var} {band}");
        assert!(var < spectrum.variance());
        // the velocity's along-wind projection is mean + u'
        let v = wind.velocity(7.0, 40.0);
        let along = v.dot(&mean.unit());
        assert!((along - mean.speed_at(40.0) - wind.turbulence(7.0).value).abs() < 1e-12);
    }
}

#[test]
fn seeds_make_series_reproducible() {
    let s = WindSpectrum::froya(12.0_f32, 10.0).unwrap();
    let mean = MeanWind::new(12.0_f32, 2.0, WindProfile::open_sea()).unwrap();
    let g = FrequencyGrid::standard();
    let a = Wind::new(mean, &s, g, 42, Amplitudes::Rayleigh).unwrap();
    let b = Wind::new(mean, &s, g, 42, Amplitudes::Rayleigh).unwrap();
    let c = Wind::new(mean, &s, g, 43, Amplitudes::Rayleigh).unwrap();
    for t in [0.0_f32, 1.5, 300.0] {
        assert_eq!(a.velocity(t, 10.0), b.velocity(t, 10.0));
    }
    assert_ne!(a.velocity(1.5, 10.0), c.velocity(1.5, 10.0));
}

// One allocation-counting test per file region: the counter is per thread.
#[test]
fn evaluating_the_wind_and_the_drag_allocates_nothing() {
    let s = WindSpectrum::kaimal_iec(10.0, 1.0, 20.0).unwrap();
    let mean = MeanWind::new(10.0, 0.5, WindProfile::open_sea()).unwrap();
    let wind = Wind::new(
        mean,
        &s,
        FrequencyGrid::standard(),
        1,
        Amplitudes::Deterministic,
    )
    .unwrap();
    let drag = DragLoad::new(Vector3::new(0.3, 2.0, 1.0), Vector3::new(0.4, 0.0, 0.1)).unwrap();
    let r = rot_z(0.3);
    let before = counting_alloc::count();
    let mut acc = 0.0;
    for k in 0..200 {
        let t = f64::from(k) * 0.05;
        let w = wind.velocity(t, 12.0);
        acc += drag
            .wrench(&r, &Vector3::zeros(), &w)
            .unwrap()
            .moment_body
            .z;
        acc += wind.turbulence(t).rate;
    }
    assert_eq!(counting_alloc::count() - before, 0);
    assert!(acc.is_finite());
}

#[test]
fn calm_and_degenerate_inputs() {
    // no wind at all: exact zeros, and zero drag
    let calm = Wind::steady(MeanWind::<f64>::calm());
    let drag = DragLoad::new(Vector3::new(1.0, 5.0, 2.0), Vector3::new(1.0, 0.0, 0.0)).unwrap();
    for t in [0.0, 1e12, -5.0] {
        let w = calm.velocity(t, 10.0);
        assert_eq!(w, Vector3::zeros());
        let f = drag.wrench(&rot_z(1.0), &Vector3::zeros(), &w).unwrap();
        assert_eq!((f.force, f.moment), (Vector3::zeros(), Vector3::zeros()));
    }
    // a steady wind is the profile
    let steady = Wind::steady(MeanWind::new(8.0, 0.0, WindProfile::uniform()).unwrap());
    assert_eq!(steady.velocity(3.0, 0.5), Vector3::new(8.0, 0.0, 0.0));
    // zero height: spectra refuse it; the wind is zero at and below the sea
    assert!(WindSpectrum::froya(10.0_f64, 0.0).is_err());
    assert!(WindSpectrum::kaimal_iec(10.0_f64, 1.0, 0.0).is_err());
    let s = WindSpectrum::froya(10.0, 10.0).unwrap();
    let gusty = Wind::new(
        MeanWind::new(10.0, 0.0, WindProfile::open_sea()).unwrap(),
        &s,
        FrequencyGrid::new(32, 1.0).unwrap(),
        0,
        Amplitudes::Deterministic,
    )
    .unwrap();
    assert_eq!(gusty.velocity(2.0, 0.0), Vector3::zeros());
    // a sigma of zero is a spectrum without turbulence
    let flat = WindSpectrum::kaimal(10.0, 0.0, 100.0).unwrap();
    let w = Wind::new(
        MeanWind::new(10.0, 0.0, WindProfile::uniform()).unwrap(),
        &flat,
        FrequencyGrid::new(8, 1.0).unwrap(),
        0,
        Amplitudes::Rayleigh,
    )
    .unwrap();
    assert_eq!(w.velocity(1.0, 3.0), Vector3::new(10.0, 0.0, 0.0));
}

fn profile_strategy() -> impl Strategy<Value = WindProfile<f64>> {
    prop_oneof![
        (1e-6..1.0_f64).prop_map(|z0| WindProfile::logarithmic(z0).unwrap()),
        (0.0..1.0_f64).prop_map(|a| WindProfile::power(a).unwrap()),
        Just(WindProfile::uniform()),
    ]
}

fn time_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e3..1e3_f64,
        -1e300..1e300_f64,
        Just(f64::MAX),
        Just(-f64::MAX)
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Finite, non-negative densities and variances for every valid spectrum, f64 and f32.
    #[test]
    fn spectra_are_finite(u in 0.1..100.0_f64, z in 1e-3..1e3_f64, sigma in 0.0..100.0_f64,
                          l in 1e-3..1e4_f64, f in prop_oneof![0.0..10.0_f64, 0.0..1e300_f64]) {
        for s in [WindSpectrum::froya(u, z).unwrap(), WindSpectrum::kaimal(u, sigma, l).unwrap()] {
            let d = s.density(f);
            prop_assert!(d.is_finite() && d >= 0.0);
            prop_assert!(s.variance().is_finite() && s.variance() >= 0.0);
        }
        for s in [WindSpectrum::froya(u as f32, z as f32).unwrap(),
                  WindSpectrum::kaimal(u as f32, sigma as f32, l as f32).unwrap()] {
            let d = s.density(f as f32);
            prop_assert!(d.is_finite() && d >= 0.0);
            prop_assert!(s.variance().is_finite());
        }
    }

    /// The wind is finite at every finite time and height, or the build is a typed error.
    #[test]
    fn wind_is_finite(speed in 0.0..100.0_f64, dir in -1e6..1e6_f64, profile in profile_strategy(),
                      u0 in 0.1..100.0_f64, n in 1usize..24, f_max in 0.01..150.0_f64,
                      seed in any::<u64>(), t in time_strategy(),
                      h in prop_oneof![-1e3..1e3_f64, -1e300..1e300_f64]) {
        let mean = MeanWind::new(speed, dir, profile).unwrap();
        let s = WindSpectrum::froya(u0, 10.0).unwrap();
        let grid = FrequencyGrid::new(n, f_max).unwrap();
        if let Ok(w) = Wind::new(mean, &s, grid, seed, Amplitudes::Rayleigh) {
            prop_assert!(w.velocity(t, h).iter().all(|x| x.is_finite()));
            prop_assert!(w.velocity_at_z(t, h).iter().all(|x| x.is_finite()));
            let v = w.turbulence(t);
            prop_assert!(v.value.is_finite() && v.rate.is_finite() && v.acc.is_finite());
        }
        let mean32 = MeanWind::new(speed as f32, dir as f32, WindProfile::open_sea()).unwrap();
        let s32 = WindSpectrum::froya(u0 as f32, 10.0).unwrap();
        if let Ok(w) = Wind::new(mean32, &s32, grid, seed, Amplitudes::Deterministic) {
            prop_assert!(w.velocity(t as f32, h as f32).iter().all(|x| x.is_finite()));
        }
    }

    /// The drag is finite for any valid load, attitude and relative wind within the bound.
    #[test]
    fn drag_is_finite(a in prop::array::uniform3(0.0..1e4_f64),
                      r in prop::array::uniform3(-1e3..1e3_f64),
                      ang in prop::array::uniform3(-10.0..10.0_f64),
                      v in prop::array::uniform3(-3e3..3e3_f64),
                      w in prop::array::uniform3(-3e3..3e3_f64)) {
        let (a, r, v, w) = (Vector3::from(a), Vector3::from(r), Vector3::from(v), Vector3::from(w));
        let d = DragLoad::new(a, r).unwrap();
        let rot = rot_z(ang[2]) * rot_y(ang[1]) * rot_x(ang[0]);
        let out = d.wrench(&rot, &v, &w).unwrap();
        prop_assert!(out.force.iter().chain(out.moment.iter()).all(|x| x.is_finite()));
        // the force never feeds energy in: F · (w − v) = Σ ½ρ C_dAₖ |uₖ|³ ≥ 0 (to rounding)
        let rel = w - v;
        prop_assert!(out.force.dot(&rel) >= -1e-12 * out.force.norm() * rel.norm());
        let d32 = DragLoad::new(a.cast::<f32>(), r.cast::<f32>()).unwrap();
        let out = d32.wrench(&rot.cast::<f32>(), &v.cast::<f32>(), &w.cast::<f32>()).unwrap();
        prop_assert!(out.force.iter().chain(out.moment.iter()).all(|x| x.is_finite()));
    }
}
