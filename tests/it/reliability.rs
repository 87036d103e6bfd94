//! Regression tests of the reliability issue (fuzz findings): every public call returns a finite
//! value or a typed error — never a panic, an abort on a huge size, an unbounded loop, or
//! NaN/inf as `Ok`. One test per finding (its example input), plus a proptest over the class
//! (sizes near and past the limit, magnitudes 1e-300 … 1e300, f32 and f64).

use nalgebra::SVector;
use proptest::prelude::*;
use ttas::ode::{integrate, Dopri5, OdeSystem, Options, Tolerances};
use ttas::ship::tabulated::node_count;
use ttas::ship::MAX_NODES;
use ttas::ship::{RecordError, RecordedMotion, TabulatedMotion, VesselMotion};
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::SimConfig;
use ttas::swing::HoistProfile;
use ttas::waves::{
    discretise, wavenumber, Discretisation, Jonswap, Normalisation, ParametricVessel, RaoFormat,
    RaoTable, ResponseModel, SeaOptions, Symmetry, Torsethaugen, WaveError, MAX_COMPONENTS,
};
use ttas::{lit, to_f64, ParamError, Scalar};

fn jonswap<T: Scalar>() -> Jonswap<T> {
    Jonswap::new(lit(2.5), lit(8.0), lit(3.3), Normalisation::Dnv).unwrap()
}

fn band(n: usize) -> Discretisation {
    Discretisation::EqualDeltaOmega {
        n,
        omega_min: 0.2,
        omega_max: 2.0,
        jitter: false,
    }
}

fn is_components_error(e: &ParamError) -> bool {
    matches!(
        e,
        ParamError::OutOfRange {
            field: "components",
            ..
        }
    )
}

// 1. Allocation sized by user input ------------------------------------------------------------

#[test]
fn discretise_refuses_huge_sizes_before_allocating() {
    let s = jonswap::<f64>();
    let o = SeaOptions::long_crested(0.0, 1);
    for n in [usize::MAX, 1_000_000_000_000, MAX_COMPONENTS + 1] {
        let e = discretise(&s, band(n), &o).unwrap_err();
        assert!(is_components_error(&e), "{n}: {e:?}");
        let e = discretise(
            &s,
            Discretisation::EqualEnergy {
                n,
                omega_min: 0.2,
                omega_max: 2.0,
            },
            &o,
        )
        .unwrap_err();
        assert!(is_components_error(&e), "{n}: {e:?}");
    }
    // n · directions overflowing usize (was a multiply overflow).
    let mut o = SeaOptions::long_crested(0.0, 1);
    o.directions = 1 << 62;
    let e = discretise(&s, band(4), &o).unwrap_err();
    assert!(is_components_error(&e), "{e:?}");
    // At the limit it works (both float types).
    assert_eq!(
        discretise(&s, band(MAX_COMPONENTS), &SeaOptions::long_crested(0.0, 1))
            .unwrap()
            .components()
            .len(),
        MAX_COMPONENTS
    );
    let s32 = jonswap::<f32>();
    assert!(discretise(
        &s32,
        band(MAX_COMPONENTS),
        &SeaOptions::long_crested(0.0, 1)
    )
    .is_ok());
    assert!(discretise(
        &s32,
        band(MAX_COMPONENTS + 1),
        &SeaOptions::long_crested(0.0, 1)
    )
    .is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Sizes past the limit, in any split between frequencies and directions, are refused
    /// for both float types (nothing is allocated: this runs in microseconds).
    #[test]
    fn discretise_sizes_past_the_limit(n in 1usize..usize::MAX, d in 1usize..usize::MAX) {
        prop_assume!(n.checked_mul(d).is_none_or(|p| p > MAX_COMPONENTS));
        let mut o = SeaOptions::long_crested(0.0, 1);
        o.directions = d;
        prop_assert!(is_components_error(&discretise(&jonswap::<f64>(), band(n), &o).unwrap_err()));
        let mut o = SeaOptions::<f32>::long_crested(0.0, 1);
        o.directions = d;
        prop_assert!(is_components_error(&discretise(&jonswap::<f32>(), band(n), &o).unwrap_err()));
    }

    /// Node counts: Ok exactly up to MAX_NODES, for spans and steps of any magnitude.
    #[test]
    fn node_count_is_limited(e_span in -300.0..300.0f64, e_dt in -300.0..300.0f64) {
        let (span, dt) = (10f64.powf(e_span), 10f64.powf(e_dt));
        match node_count(0.0, span, dt) {
            Ok(n) => prop_assert!((2..=MAX_NODES).contains(&n)),
            Err(e) => prop_assert!(matches!(e, WaveError::Param(_)), "{e:?}"),
        }
        if let Ok(n) = node_count(0.0_f32, span as f32, dt as f32) {
            prop_assert!((2..=MAX_NODES).contains(&n));
        }
    }
}

#[test]
fn sample_span_refuses_1e15_nodes() {
    let sine = SineExcitation::<f64>::paper_condition(1).unwrap();
    let e = TabulatedMotion::sample_span(&sine, 0.0, 1e9, 1e-6).unwrap_err();
    assert!(
        matches!(
            e,
            WaveError::Param(ParamError::OutOfRange { field: "nodes", max, .. }) if max == MAX_NODES as f64
        ),
        "{e:?}"
    );
    // Exactly at the limit (counted, not built) and one past it.
    let last = (MAX_NODES - 1) as f64;
    assert_eq!(node_count(0.0, last, 1.0).unwrap(), MAX_NODES);
    assert!(node_count(0.0, last + 1.0, 1.0).is_err());
}

// 2. Unbounded work ---------------------------------------------------------------------------

struct Oscillator;
impl OdeSystem<f64, 2> for Oscillator {
    type Error = core::convert::Infallible;
    fn rhs(
        &self,
        _t: f64,
        y: &SVector<f64, 2>,
        d: &mut SVector<f64, 2>,
    ) -> Result<(), Self::Error> {
        *d = SVector::<f64, 2>::new(y[1], -y[0]);
        Ok(())
    }
}

#[test]
fn integrate_refuses_an_unbounded_sample_grid() {
    let mut s = Dopri5::new(Tolerances::new(1e-8, 1e-10).unwrap());
    let opts = Options::new().with_sample_period(0.0, 1.0).unwrap();
    let mut y = SVector::<f64, 2>::new(1.0, 0.0);
    let mut count = 0_u64;
    let e = integrate(
        &mut s,
        &Oscillator,
        0.0,
        &mut y,
        5e12,
        &opts,
        &mut |_t: f64, _y: &SVector<f64, 2>| count += 1,
        &(),
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            ttas::ode::OdeError::InvalidParam(ParamError::OutOfRange { .. })
        ),
        "{e:?}"
    );
    assert_eq!(count, 0, "refused before any work");
    // The limit is the caller's to raise, and a grid within it runs.
    let opts = opts.with_max_samples(11).unwrap();
    let mut count = 0_u64;
    integrate(
        &mut s,
        &Oscillator,
        0.0,
        &mut y,
        10.0,
        &opts,
        &mut |_t: f64, _y: &SVector<f64, 2>| count += 1,
        &(),
    )
    .unwrap();
    assert_eq!(count, 11);
    assert!(Options::<f64>::new().with_max_samples(0).is_err());
}

/// Fuzz finding (`numeric` target): a state near the float range (8.8e304) has finite step
/// ends but an overflowing dense output: the sample at t = 0.5 was inf. Now an error.
#[test]
fn integrate_never_delivers_a_non_finite_sample() {
    let mut s = Dopri5::new(Tolerances::new(2.5, 1e-300).unwrap());
    let opts = Options::new()
        .with_max_steps(100)
        .unwrap()
        .with_sample_period(1.007_812_500_003_638_9, 0.5)
        .unwrap();
    let mut y = SVector::<f64, 2>::new(-1.949_064_661_051_024_6e289, -8.839_097_173_561_949e304);
    let mut bad = 0;
    let r = integrate(
        &mut s,
        &Oscillator,
        2.0613333e-317,
        &mut y,
        31.910_674_872_364_325,
        &opts,
        &mut |_t: f64, y: &SVector<f64, 2>| {
            if !y.iter().all(|x| x.is_finite()) {
                bad += 1;
            }
        },
        &(),
    );
    assert_eq!(bad, 0);
    if let Ok(out) = r {
        assert!(out.t.is_finite() && y.iter().all(|x| x.is_finite()));
    }
}

#[test]
fn hoist_lengths_have_a_range() {
    let e = HoistProfile::constant(1.2e-12_f64).unwrap_err();
    assert!(
        matches!(
            e,
            ParamError::OutOfRange {
                field: "hoist_length",
                ..
            }
        ),
        "{e:?}"
    );
    for l in [1e-3, 1.2, 1e3] {
        assert!(HoistProfile::constant(l).is_ok(), "{l}");
        assert!(HoistProfile::constant(l as f32).is_ok(), "{l}");
    }
    for l in [9.9e-4, 1000.1, 1e300, 1e-300] {
        assert!(HoistProfile::constant(l).is_err(), "{l}");
        assert!(HoistProfile::linear(l, 0.0).is_err(), "{l}");
        assert!(HoistProfile::smooth(1.0, l, 0.0, 1.0).is_err(), "{l}");
    }
    assert!(HoistProfile::linear(1.0_f64, 1e3).is_err());
    assert!(HoistProfile::smooth(1.0_f64, 2.0, 0.0, 1e-12).is_err());
}

#[test]
fn sim_config_duration_is_bounded() {
    assert!(SimConfig::<f64>::paper(1e300).is_err());
    assert!(SimConfig::<f64>::paper(1e5 * 1.000_001).is_err());
    assert!(SimConfig::<f64>::paper(1e5).is_ok());
    assert!(SimConfig::<f32>::paper(60.0).is_ok());
}

// 3. RAO loading linear in the number of headings ---------------------------------------------

use crate::common::rao_headings::many_headings_csv;

#[test]
fn rao_table_with_20000_headings_loads_fast_and_right() {
    let n = 20_000;
    let csv = many_headings_csv(n);
    let mut f = RaoFormat::sample();
    f.damping_case = None;
    f.symmetry = Symmetry::PortStarboard; // exercises the mirror search too
    let start = std::time::Instant::now();
    let t = RaoTable::<f64>::from_csv_str(&csv, &f).unwrap();
    let took = start.elapsed();
    // All headings are already on the circle: nothing is mirrored in.
    assert_eq!(t.headings().len(), n);
    assert!(t.is_periodic());
    // Heave at heading j·360/n is 1 + j/n (exact grid point; 1e-12 covers the bilinear weights'
    // rounding).
    let j = 12_345;
    let h = (360.0 * j as f64 / n as f64).to_radians();
    let r = t.response(0.5, h).unwrap();
    assert!((r[2].re - (1.0 + j as f64 / n as f64)).abs() < 1e-12);
    // Its speed is the benchmark's to measure (`waves/rao_load/20000_headings`: 0.45 s on a
    // shared 2-core machine at load 7, linear from 5 000 to 40 000 headings; the quadratic
    // loader took about 7 s for 20 000), not a test's: a wall-clock bound fails under load
    // (4.0 s here beside a CI run). Printed for the record.
    eprintln!("RaoTable::from_csv_str, {n} headings: {took:?}");
}

#[test]
fn rao_table_diagonal_grid_is_refused_without_allocating_n_squared() {
    // n rows with distinct (omega, heading): an n × n grid of 6-DOF cells (38 GB for 20 000)
    // was allocated before the missing DOFs were found.
    let mut s = String::from("omega_rad_s,heading_deg,dof,amplitude,phase_rad\n");
    for j in 0..20_000 {
        s.push_str(&format!(
            "{},{},heave,1,0\n",
            0.1 + j as f64 * 1e-4,
            j as f64 * 0.01
        ));
    }
    let mut f = RaoFormat::sample();
    f.damping_case = None;
    let e = RaoTable::<f64>::from_csv_str(&s, &f).unwrap_err();
    assert!(matches!(e, WaveError::MissingDof { .. }), "{e:?}");
}

#[test]
fn rao_table_values_must_fit_the_float_type() {
    let head = "omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad\n";
    let row = |w: f64, a: f64| {
        ["surge", "sway", "heave", "roll", "pitch", "yaw"]
            .iter()
            .map(|d| {
                let u = if ["roll", "pitch", "yaw"].contains(d) {
                    "rad/m"
                } else {
                    "m/m"
                };
                format!("{w},90,{d},{a},{u},0\n")
            })
            .collect::<String>()
    };
    let mut f = RaoFormat::sample();
    f.damping_case = None;
    f.symmetry = Symmetry::None;
    // 1e39 overflowed f32 and gave a NaN response.
    let csv = format!("{head}{}{}", row(0.5, 1.0), row(1.0, 1e39));
    assert!(matches!(
        RaoTable::<f32>::from_csv_str(&csv, &f).unwrap_err(),
        WaveError::TooLarge {
            column: "amplitude",
            ..
        }
    ));
    // Frequencies equal once rounded to f32.
    let csv = format!("{head}{}{}", row(0.5, 1.0), row(0.500_000_001, 1.0));
    assert!(RaoTable::<f64>::from_csv_str(&csv, &f).is_ok());
    assert!(matches!(
        RaoTable::<f32>::from_csv_str(&csv, &f).unwrap_err(),
        WaveError::NonMonotone {
            column: "omega_rad_s",
            ..
        }
    ));
    // Frequencies beyond MAX_OMEGA.
    let csv = format!("{head}{}{}", row(0.5, 1.0), row(1e300, 1.0));
    assert!(matches!(
        RaoTable::<f64>::from_csv_str(&csv, &f).unwrap_err(),
        WaveError::TooLarge {
            column: "omega_rad_s",
            ..
        }
    ));
    // A heading too large to reduce is an error, not an extrapolation.
    let t = RaoTable::<f64>::sample_barge().unwrap();
    for h in [1e300, -1e300, 1e17] {
        assert!(t.response(1.0, h).is_err(), "{h}");
    }
}

// 4. Recorded motion between near-duplicate time stamps ----------------------------------------

#[test]
fn recorded_motion_refuses_near_duplicate_times() {
    let values = vec![
        [0.0, 0.1, 0.0, 0.0, 0.0, 0.0],
        [0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0; 6],
        [0.1; 6],
    ];
    let e = RecordedMotion::<f64>::from_samples(vec![0.0, 1e-12, 1.0, 2.0], values.clone())
        .unwrap_err();
    assert!(
        matches!(e, RecordError::TooClose { line: 2, spacing, min } if spacing == 1e-12 && min > 6e-4),
        "{e:?}"
    );
    // The CSV path names the file line.
    let csv = "t,angle_x\n0,0\n1e-12,0.1\n1,0\n2,0.1\n";
    assert!(matches!(
        RecordedMotion::<f64>::from_csv_str(csv).unwrap_err(),
        RecordError::TooClose { line: 3, .. }
    ));
    // Regular spacing is fine and the spline stays near the data.
    let r = RecordedMotion::<f64>::from_samples(vec![0.0, 0.5, 1.0, 2.0], values).unwrap();
    assert!(r.channels(0.25)[0][0].abs() < 0.2);
}

#[test]
fn recorded_motion_limits_magnitudes_and_overshoot() {
    let e = RecordedMotion::<f64>::from_samples(vec![0.0, 1e300], vec![[0.0; 6]; 2]).unwrap_err();
    assert!(
        matches!(e, RecordError::OutOfRange { column: "t", .. }),
        "{e:?}"
    );
    let mut big = [0.0; 6];
    big[5] = 1e300;
    let e = RecordedMotion::<f64>::from_samples(vec![0.0, 1.0], vec![[0.0; 6], big]).unwrap_err();
    assert!(
        matches!(e, RecordError::OutOfRange { column: "z", .. }),
        "{e:?}"
    );
    // A spike next to a short interval: spacing ratio 2e-3 passes the spacing check, but the
    // natural spline would swing far beyond the data.
    let times = vec![0.0, 1.0, 1.002, 2.0, 3.0];
    let mut v = vec![[0.0; 6]; 5];
    v[2][5] = 1.0;
    let e = RecordedMotion::<f64>::from_samples(times, v).unwrap_err();
    assert!(
        matches!(e, RecordError::Overshoot { column: "z", .. }),
        "{e:?}"
    );
}

/// Fuzz finding (`recorded_motion` target): values of 1e-236 passed the overshoot check
/// (its discriminant underflowed) and the spline swung to 123 sample ranges. Now refused.
/// (The finding's times, 3.7e-6 s apart, are below `MIN_SPACING` now; stretched 1000-fold,
/// which leaves the spline's shape and the scale-free overshoot bound unchanged.)
#[test]
fn recorded_motion_overshoot_check_at_tiny_magnitudes() {
    let finding = [
        3.763_512_219_666_723e-270,
        4.730_708_458_844_353e-4,
        4.767_922_794_117_647e-4,
        2.860_250_411_664_738_3e-3,
    ];
    let e = RecordedMotion::<f64>::from_samples(finding.to_vec(), vec![[0.0; 6]; 4]).unwrap_err();
    assert!(matches!(e, RecordError::TooClose { line: 3, .. }), "{e:?}");
    let times: Vec<f64> = finding.iter().map(|t| t * 1e3).collect();
    let ch2 = [
        3.815_736_827_606_199_3e-236,
        3.815_736_827_118_017e-236,
        3.195_476_014_63e-313,
        3.526_631_051_477_295_6e-279,
    ];
    let values: Vec<[f64; 6]> = ch2.iter().map(|&z| [0.0, 0.0, z, 0.0, 0.0, 0.0]).collect();
    let e = RecordedMotion::from_samples(times.clone(), values.clone()).unwrap_err();
    assert!(
        matches!(
            e,
            RecordError::Overshoot {
                line: 4,
                column: "angle_z",
                ..
            }
        ),
        "{e:?}"
    );
    // The same shape at unit scale is refused alike (the check is scale-free).
    let unit: Vec<[f64; 6]> = values.iter().map(|r| r.map(|x| x * 1e236)).collect();
    assert!(matches!(
        RecordedMotion::from_samples(times, unit).unwrap_err(),
        RecordError::Overshoot { line: 4, .. }
    ));
}

/// Fuzz finding (`recorded_motion` target): an f32 record two samples 1.4e-42 s apart had an
/// infinite rate (then refused with `Overflow`; in f64 its rate was 4.4e39). Since the
/// absolute bound `MIN_SPACING` (1e-4 s) the spacing itself is refused, in both types.
#[test]
fn recorded_motion_rates_must_fit_the_float_type() {
    let mut y1 = [0.0; 6];
    y1[0] = 0.006_194_727;
    let e = RecordedMotion::<f32>::from_samples(
        vec![0.0, 1.4e-42],
        vec![[0.0; 6], y1.map(|v| v as f32)],
    )
    .unwrap_err();
    assert!(matches!(e, RecordError::TooClose { line: 2, .. }), "{e:?}");
    let e =
        RecordedMotion::<f64>::from_samples(vec![0.0, 1.4e-42], vec![[0.0; 6], y1]).unwrap_err();
    assert!(matches!(e, RecordError::TooClose { line: 2, .. }), "{e:?}");
}

/// Regression: samples uniformly 1e-9 s apart passed the spacing check (relative to the mean
/// spacing only) and gave accelerations near 2e17. `MIN_SPACING` = 1e-4 s refuses them; at
/// 2e-4 s apart the same values are accepted and every rate and acceleration stays finite in
/// f32.
#[test]
fn recorded_motion_has_an_absolute_minimum_spacing() {
    use ttas::ship::recorded::MIN_SPACING;
    let rows: Vec<[f64; 6]> = (0..50)
        .map(|k| {
            let v = if k % 2 == 0 { 0.5 } else { -0.5 };
            [v, -v, v, 1e3 * v, -1e3 * v, 1e3 * v]
        })
        .collect();
    let times = |dt: f64| (0..50).map(|k| f64::from(k) * dt).collect::<Vec<_>>();
    let e = RecordedMotion::<f64>::from_samples(times(1e-9), rows.clone()).unwrap_err();
    assert!(
        matches!(e, RecordError::TooClose { line: 2, min, .. } if min == MIN_SPACING),
        "{e:?}"
    );
    // In f32 at twice the bound (the spacing is checked as `T` computes it, and 1e-4 rounds
    // below itself in f32).
    let r = RecordedMotion::<f32>::from_samples(
        times(2.0 * MIN_SPACING).iter().map(|&t| t as f32).collect(),
        rows.iter().map(|r| r.map(|v| v as f32)).collect(),
    )
    .unwrap();
    for k in 0..200 {
        let c = r.channels(k as f32 * 5e-5);
        assert!(c.iter().flatten().all(|x| x.is_finite()));
    }
}

/// Regression: `RecordedMotion::from_csv_str` refused a UTF-8 byte-order mark ("header column
/// 1 is unknown") although the RAO loader and the CLI accept it.
#[test]
fn recorded_motion_accepts_a_byte_order_mark() {
    let csv = "\u{feff}t,angle_x\n0,0\n1,0.01\n";
    let r = RecordedMotion::<f64>::from_csv_str(csv).unwrap();
    assert_eq!(r.time_range(), (0.0, 1.0));
    // Only at the very start: one inside the header is still an unknown name.
    let e = RecordedMotion::<f64>::from_csv_str("t,\u{feff}angle_x\n0,0\n1,0\n").unwrap_err();
    assert_eq!(
        e,
        RecordError::BadColumn {
            line: 1,
            position: 2
        }
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Any accepted record: interpolated values stay within `MAX_OVERSHOOT` sample ranges of
    /// the samples (the documented bound) and are finite, in f32 and f64, at scales of
    /// time from 1 s to 1e9 s (spacings from 1e-4 s, `MIN_SPACING`).
    #[test]
    fn recorded_motion_interpolant_is_bounded(
        gaps in prop::collection::vec(1e-4..1.0f64, 2..12),
        ys in prop::collection::vec(-1.0..1.0f64, 13),
        scale_e in 0.0..9.0f64,
        u in 0.0..1.0f64,
    ) {
        let scale = 10f64.powf(scale_e);
        let mut times = vec![0.0];
        for g in &gaps {
            times.push(times.last().unwrap() + g * scale);
        }
        let rows: Vec<[f64; 6]> = (0..times.len()).map(|k| [ys[k], 0.0, 0.0, 0.0, 0.0, ys[k] * 1e6]).collect();
        let (lo, hi) = rows.iter().fold((f64::MAX, f64::MIN), |(a, b), r| (a.min(r[0]), b.max(r[0])));
        let t = times.last().unwrap() * u;
        fn check<T: Scalar>(times: &[f64], rows: &[[f64; 6]], t: f64, lo: f64, hi: f64) -> Result<(), TestCaseError> {
            let tt: Vec<T> = times.iter().map(|x| lit(*x)).collect();
            let vv: Vec<[T; 6]> = rows.iter().map(|r| r.map(lit)).collect();
            if let Ok(rec) = RecordedMotion::<T>::from_samples(tt, vv) {
                let c = rec.channels(lit(t));
                prop_assert!(c.iter().flatten().all(|x| to_f64(*x).is_finite()));
                let r = (hi - lo) * ttas::ship::recorded::MAX_OVERSHOOT;
                // 1e-5 relative: f32 rounding of the samples and of the bound.
                let slack = 1e-5 * (1.0 + hi.abs() + lo.abs());
                let v = to_f64(c[0][0]);
                prop_assert!(v >= lo - r - slack && v <= hi + r + slack, "{v} vs [{lo}, {hi}]");
            }
            Ok(())
        }
        check::<f64>(&times, &rows, t, lo, hi)?;
        check::<f32>(&times, &rows, t, lo, hi)?;
    }
}

// 5. NaN or inf returned as Ok ------------------------------------------------------------------

#[test]
fn known_non_finite_examples_are_fixed() {
    // Shallow-water series: k = ω/√(g h) (1 + y/6); 1e-15 relative (two roundings).
    let k = wavenumber(1e-170_f64, 20.0, 9.81).unwrap();
    assert!((k / (1e-170 / (9.81_f64 * 20.0).sqrt()) - 1.0).abs() < 1e-15);
    let k = wavenumber(1e-25_f32, 20.0, 9.81).unwrap();
    assert!(k.is_finite() && k > 0.0);
    assert!(wavenumber(1e300_f64, 1e-300, 9.81).is_err());

    let e = VesselMotion::<f64>::regular_paper(10.0, 0.0, 1.0).unwrap_err();
    assert!(matches!(e, ParamError::OutOfRange { field: "ax", .. }));
    let e = VesselMotion::<f64>::regular_paper(0.05, 0.1, 1e160).unwrap_err();
    assert!(matches!(e, ParamError::OutOfRange { field: "omega", .. }));
    let m = VesselMotion::<f64>::regular_paper(0.05, 0.1, 1.0).unwrap();
    assert!(m.ship_motion(3.0).validate().is_ok());

    let v = ParametricVessel::<f64>::new(7.0, 0.05, 6.0, 0.1).unwrap();
    let (lo, hi) = v.frequency_range();
    assert!(lo.is_finite() && hi.is_finite());
    assert!(v.response(1e155, 0.0).is_err());
    assert!(v
        .response(hi, 0.3)
        .unwrap()
        .iter()
        .all(|c| c.re.is_finite() && c.im.is_finite()));

    assert!(Jonswap::<f64>::new(1e-170, 8.0, 3.3, Normalisation::Exact).is_err());
    let j = Jonswap::<f32>::new(1e-3, 8.0, 3.3, Normalisation::Exact).unwrap();
    assert!(j.normalisation_factor().is_finite());
    assert!(Torsethaugen::<f64>::new(1e-150, 8.0, Normalisation::Dnv).is_err());
    for (hs, tp) in [(1e-3, 0.1), (1e-3, 100.0), (100.0, 0.1), (100.0, 100.0)] {
        for norm in [Normalisation::Dnv, Normalisation::Exact] {
            let t = Torsethaugen::<f32>::new(hs as f32, tp as f32, norm).unwrap();
            assert!(
                t.normalisation_factors().iter().all(|a| a.is_finite()),
                "{hs} {tp}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Dispersion over magnitudes 1e-300 … 1e300: Ok inside the documented ranges (ω ≤ 1e3,
    /// any depth > 0), and every Ok finite and positive, f32 and f64.
    #[test]
    fn wavenumber_finite_over_magnitudes(ew in -300.0..3.0f64, eh in -300.0..300.0f64) {
        let (w, h) = (10f64.powf(ew), 10f64.powf(eh));
        let k = wavenumber(w, h, 9.81).unwrap();
        // k may underflow to 0 (ω = 1e-294 over 1e138 m: k ≈ 1e-363).
        prop_assert!(k.is_finite() && k >= 0.0, "{w} {h} {k}");
        // f32: the inputs may round to 0 or inf (then an error is right).
        if let Ok(k) = wavenumber(w as f32, h as f32, 9.81) {
            prop_assert!(k.is_finite() && k >= 0.0, "{w} {h} {k}");
        }
    }

    /// Vessel motion from a validated sea and model is finite everywhere, including far
    /// origins (or refused with `Overflow`).
    #[test]
    fn vessel_motion_finite_or_overflow(e_origin in -300.0..300.0f64, t in -1e6..1e6f64) {
        let sea = discretise(&jonswap::<f64>(), band(20), &SeaOptions::long_crested(0.5, 3)).unwrap();
        let v = ParametricVessel::new(7.0, 0.05, 6.0, 0.1).unwrap();
        let o = nalgebra::Vector3::new(10f64.powf(e_origin), 0.0, 0.0);
        match VesselMotion::new(&sea, &v, o) {
            Ok(m) => {
                let s = m.ship_motion(t);
                prop_assert!(s.angle.iter().chain(s.angle_acc.iter()).all(|x| x.is_finite()));
                prop_assert!(s.translation.is_finite());
            }
            Err(e) => prop_assert!(matches!(e, WaveError::Overflow { .. }), "{e:?}"),
        }
    }
}

/// The no-panic search's statics finding: a `max_condition` near `f64::MAX` admitted an inverse
/// near 1e308 and the tension family `E⁻¹ w` overflowed. Bounds above
/// `LineGeometry::MAX_CONDITION_LIMIT` are refused; at the limit every family is finite.
#[test]
fn statics_family_is_finite_at_every_accepted_condition_bound() {
    use nalgebra::Vector3;
    use ttas::payload::Payload;
    use ttas::statics::{LineGeometry, StaticsError, StaticsProblem, TensionBounds};
    let jib = Vector3::new(0.0, 0.0, 17.98409628528771);
    let payload = Vector3::new(-f64::MAX, 2.2250738585072014e-308, 1.0);
    let exits = [
        Vector3::new(-f64::MAX, 2.688717753273574, 1.0),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, 2.2250738585072014e-308, 12.826478020825592),
    ];
    assert!(matches!(
        LineGeometry::from_points(&jib, &payload, &exits, f64::MAX),
        Err(StaticsError::Param(ParamError::OutOfRange {
            field: "max_condition",
            ..
        }))
    ));
    let bounds = TensionBounds::uniform(5.0, 150.0, 0.0).unwrap();
    proptest!(ProptestConfig::with_cases(2000), |(
        p in prop::array::uniform3(-1e300_f64..1e300),
        q in prop::array::uniform9(-1e300_f64..1e300),
        e in -300_i32..=12,
    )| {
        let exits = [
            Vector3::new(q[0], q[1], q[2]),
            Vector3::new(q[3], q[4], q[5]),
            Vector3::new(q[6], q[7], q[8]),
        ];
        let kappa = 10f64.powi(e).min(LineGeometry::<f64>::MAX_CONDITION_LIMIT);
        if let Ok(g) = LineGeometry::from_points(&Vector3::zeros(), &Vector3::from(p), &exits, kappa) {
            let f = StaticsProblem::new(g, Payload::paper(), bounds).family();
            prop_assert!(f.offset.iter().chain(f.slope.iter()).all(|x| x.is_finite()));
        }
    });
}

// 6. Bounds that keep every derived quantity finite (second pass) ---------------------------

/// Regression: `WinchParams::new(1e-13, …)` was accepted and a 0.2 s line-damper run took 7.9
/// million steps. `tau` is bounded to [1 ms, 1000 s], `rate_max` to 1e9 N/s.
#[test]
fn winch_time_constant_and_rate_are_bounded() {
    use ttas::swing::WinchParams;
    let e = WinchParams::new(1e-13_f64, 1000.0).unwrap_err();
    assert!(
        matches!(e, ParamError::OutOfRange { field: "tau", min, .. } if min == 1e-3),
        "{e:?}"
    );
    assert!(e.to_string().contains("`tau` = 1e-13"), "{e}");
    let e = WinchParams::new(0.1_f64, 1e12).unwrap_err();
    assert!(
        matches!(
            e,
            ParamError::OutOfRange {
                field: "rate_max",
                ..
            }
        ),
        "{e:?}"
    );
    assert!(WinchParams::new(1e4_f64, 1000.0).is_err());
    for (tau, rate) in [(1e-3, 1e9), (1e3, 1e-300), (0.1, 1000.0)] {
        assert!(WinchParams::new(tau, rate).is_ok(), "{tau} {rate}");
        assert!(WinchParams::new(tau as f32, rate as f32).is_ok() || rate < 1e-40);
    }
}

/// Regression: `ShipMotion::validate` accepted `angle_rate.x = -2e203`, and the paper's crane
/// then gave a jib-head acceleration of −inf; values near 1e308 made `frame()` overflow. Every
/// motion at the bounds now gives a finite frame and finite crane kinematics, f32 and f64.
#[test]
fn ship_motion_bounds_keep_the_kinematics_finite() {
    use nalgebra::Vector3;
    use ttas::crane::{ChainOrder, Crane, CraneConfig, CraneGeometry, CraneGeometrySpec};
    use ttas::ship::{ShipMotion, MAX_ACCELERATION, MAX_ANGLE_ACC, MAX_ANGLE_RATE, MAX_VELOCITY};
    use ttas::validate::MAX_POSITION;
    let mut s = ShipMotion::<f64>::at_rest();
    s.angle_rate.x = -2e203;
    assert!(matches!(
        s.validate(),
        Err(ParamError::OutOfRange {
            field: "ship.angle_rate",
            ..
        })
    ));
    let mut s = ShipMotion::<f64>::at_rest();
    s.translation.acceleration.z = 1e308;
    assert!(s.validate().is_err());
    s.translation.acceleration.z = 0.0;
    s.angle_acc.y = -1e308;
    assert!(s.validate().is_err());

    fn extreme<T: Scalar>(sign: f64) {
        let h = core::f64::consts::FRAC_PI_2;
        let v = |x: f64| Vector3::new(lit::<T>(x), lit(-x), lit(x));
        let mut s = ShipMotion::<T>::at_rest();
        s.angle = Vector3::new(lit(sign * h), lit(-sign * h), lit(1e30));
        s.angle_rate = v(sign * MAX_ANGLE_RATE);
        s.angle_acc = v(sign * MAX_ANGLE_ACC);
        s.translation.position = v(sign * MAX_POSITION);
        s.translation.velocity = v(sign * MAX_VELOCITY);
        s.translation.acceleration = v(sign * MAX_ACCELERATION);
        assert!(s.validate().is_ok());
        let f = s.frame();
        assert!(f
            .omega
            .iter()
            .chain(f.alpha.iter())
            .all(|x| to_f64(*x).is_finite()));
        // The largest crane, slewing and luffing at the bounds of the rates.
        let l = lit::<T>(ttas::crane::MAX_LENGTH);
        let g = CraneGeometry::new(CraneGeometrySpec {
            l_o2d: l,
            l_oe: l,
            l_ef: l,
            l_oh: l,
            l_hm: l,
            l_mn: l,
            base_offset: Vector3::new(l, -l, l),
            ..CraneGeometrySpec::paper()
        })
        .unwrap();
        let c = CraneConfig::new(lit(0.3), lit(0.7))
            .and_then(|c| {
                c.with_rates(
                    lit(sign * MAX_ANGLE_RATE),
                    lit(sign * MAX_ANGLE_ACC),
                    lit(-sign * MAX_ANGLE_RATE),
                    lit(sign * MAX_ANGLE_ACC),
                )
            })
            .unwrap();
        for order in [ChainOrder::Paper, ChainOrder::Deck] {
            for geometry in [g, CraneGeometry::paper()] {
                let k = Crane::paper()
                    .with_geometry(geometry)
                    .with_config(c)
                    .with_order(order)
                    .kinematics(&s);
                for p in std::iter::once(&k.jib_head).chain(k.exits.iter()) {
                    assert!(p.is_finite(), "{order:?} {p:?}");
                }
            }
        }
    }
    for sign in [1.0, -1.0] {
        extreme::<f64>(sign);
        extreme::<f32>(sign);
    }
}

/// Regression: `Workspace::new` accepted `rope_length = 1e300`, and `payload(0.1, -0.1)` was
/// `Some([0.1, -0.1, -inf])`. The rope length is bounded as the hoist's (1 mm … 1 km).
#[test]
fn workspace_rope_length_is_bounded() {
    use nalgebra::Vector3;
    use ttas::payload::{Payload, MAX_ROPE_LENGTH};
    use ttas::statics::{TensionBounds, Workspace};
    let b = TensionBounds::uniform(0.0, 300.0, 0.0).unwrap();
    let ex = [Vector3::x(), Vector3::y(), -Vector3::x()];
    let e = Workspace::new(Vector3::zeros(), ex, 1e300, Payload::paper(), b, 1e6).unwrap_err();
    assert!(
        matches!(
            e,
            ttas::statics::StaticsError::Param(ParamError::OutOfRange {
                field: "rope_length",
                ..
            })
        ),
        "{e:?}"
    );
    let b32 = TensionBounds::uniform(0.0_f32, 300.0, 0.0).unwrap();
    let ex32 = [Vector3::x(), Vector3::y(), -Vector3::x()];
    let ws = Workspace::new(
        Vector3::zeros(),
        ex32,
        MAX_ROPE_LENGTH as f32,
        Payload::paper(),
        b32,
        1e6,
    )
    .unwrap();
    let p = ws.payload(0.1, -0.1).unwrap();
    assert!(p.iter().all(|x| x.is_finite()));
}

/// Regression: evaluation at extreme finite arguments gave ±inf or NaN: `HoistProfile::at`,
/// `Planar::t2`, `Sea::elevation`. Times are clamped to `±MAX_TIME` (1e10 s), the planar
/// tension to `±MAX_FORCE`; every finite argument gives a finite value, f32 and f64.
#[test]
fn evaluators_are_finite_at_extreme_finite_arguments() {
    use ttas::statics::Planar;
    use ttas::validate::MAX_TIME;
    use ttas::waves::{Sea, SeaComponent};
    let h = HoistProfile::linear(1.2_f64, 1.57).unwrap();
    assert!(h.at(f64::MAX).iter().all(|x| x.is_finite()));
    assert_eq!(h.at(f64::MAX), h.at(MAX_TIME));
    assert_eq!(h.at(-f64::MAX), h.at(-MAX_TIME));
    assert_eq!(h.at(2.0), [1.2 + 1.57 * 2.0, 1.57, 0.0]);
    let h32 = HoistProfile::linear(1.2_f32, -100.0).unwrap();
    assert!(h32.at(f32::MAX).iter().all(|x| x.is_finite()));

    let p = Planar::<f64>::paper();
    assert!(p.t2(f64::MAX).is_finite() && p.hoist(-f64::MAX).is_finite());
    assert!(p.tensions(f64::MAX).iter().all(|x| x.is_finite()));
    assert!(Planar::<f32>::paper().t2(f32::MAX).is_finite());

    let c = SeaComponent {
        omega: 2.0_f64,
        amplitude: 1.0,
        phase: 0.3,
        heading: 0.5,
        wavenumber: 0.4,
    };
    let sea = Sea::from_components(vec![c; 3]).unwrap();
    for t in [f64::MAX, -f64::MAX, 1e300] {
        let v = sea.elevation(t);
        assert!(
            v.value.is_finite() && v.rate.is_finite() && v.acc.is_finite(),
            "{t}"
        );
        assert!(sea.elevation_at(f64::MAX, -f64::MAX, t).is_finite());
    }
    assert_eq!(sea.elevation(f64::MAX), sea.elevation(MAX_TIME));
    // A component out of range is refused by the sea (its fields are public).
    let bad = SeaComponent { omega: 1e160, ..c };
    assert!(matches!(
        Sea::from_components(vec![c, bad]),
        Err(ParamError::OutOfRange { field: "omega", .. })
    ));
}

/// Regression: `HarmonicShipMotion` (public fields, never validated) with `omega = 1e160`
/// gave a −inf acceleration. Every source of harmonics now checks its components.
#[test]
fn harmonic_motion_sources_check_their_components() {
    use nalgebra::Complex;
    use ttas::ship::{FixedStepMotion, HarmonicShipMotion, MotionComponent};
    let mut a = [Complex::new(0.0_f64, 0.0); 6];
    a[1] = Complex::new(0.05, 0.02);
    let bad = [MotionComponent {
        omega: 1e160,
        amplitude: a,
    }];
    assert!(matches!(
        HarmonicShipMotion::new(&bad),
        Err(WaveError::Param(ParamError::OutOfRange {
            field: "omega",
            ..
        }))
    ));
    assert!(FixedStepMotion::<f64, 4>::new(&bad, 0.0, 0.01, 256).is_err());
    assert!(VesselMotion::from_components(bad.to_vec()).is_err());
    // Finite fields whose sum would overflow: refused as an overflow.
    let huge = [MotionComponent {
        omega: 1e3,
        amplitude: [Complex::new(1e303, 0.0); 6],
    }];
    assert!(matches!(
        HarmonicShipMotion::new(&huge),
        Err(WaveError::Overflow { .. })
    ));
    let good = [MotionComponent {
        omega: 0.9,
        amplitude: a,
    }];
    let m = HarmonicShipMotion::new(&good).unwrap();
    for t in [0.7, f64::MAX, -f64::MAX] {
        let s = m.ship_motion(t);
        assert!(s
            .angle_acc
            .iter()
            .chain(s.angle_rate.iter())
            .all(|x| x.is_finite()));
    }
    let a32 = a.map(|c| Complex::new(c.re as f32, c.im as f32));
    let g32 = [MotionComponent {
        omega: 0.9_f32,
        amplitude: a32,
    }];
    let s = HarmonicShipMotion::new(&g32).unwrap().ship_motion(f32::MAX);
    assert!(s.angle.iter().all(|x| x.is_finite()));
}

/// Regression: the rows of a damping case not selected were never read: a `deg/s` unit in
/// `potential_only` passed when the default case (`roll_5pct_critical`) was loaded.
#[test]
fn rao_rows_of_every_damping_case_are_checked() {
    let header = "omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad,damping_case\n";
    let mut good = String::from(header);
    for case in ["potential_only", "roll_5pct_critical"] {
        for w in [0.5, 1.0] {
            for (dof, unit) in [
                ("surge", "m/m"),
                ("sway", "m/m"),
                ("heave", "m/m"),
                ("roll", "deg/m"),
                ("pitch", "deg/m"),
                ("yaw", "deg/m"),
            ] {
                good.push_str(&format!("{w},90,{dof},0.5,{unit},0,{case}\n"));
            }
        }
    }
    assert!(RaoTable::<f64>::from_csv_str(&good, &RaoFormat::sample()).is_ok());
    // Line 5 is potential_only's roll at 0.5 rad/s.
    let bad = good.replacen(
        "0.5,90,roll,0.5,deg/m,0,potential_only",
        "0.5,90,roll,0.5,deg/s,0,potential_only",
        1,
    );
    assert_ne!(bad, good);
    let e = RaoTable::<f64>::from_csv_str(&bad, &RaoFormat::sample()).unwrap_err();
    assert_eq!(e, WaveError::UnknownUnit { line: 5 });
    let nan = good.replacen(
        "1,90,yaw,0.5,deg/m,0,potential_only",
        "1,90,yaw,NaN,deg/m,0,potential_only",
        1,
    );
    assert!(matches!(
        RaoTable::<f64>::from_csv_str(&nan, &RaoFormat::sample()),
        Err(WaveError::NotFinite { .. })
    ));
}

/// The held (co-simulation) ship motion extrapolates `q0 + q̇0 τ + ½ q̈0 τ²`: a sample at the
/// bounds of `ShipMotion::validate` stays finite at every finite time (times clamped to
/// `±MAX_TIME`), f32 and f64.
#[test]
fn held_motion_is_finite_at_extreme_times() {
    use nalgebra::Vector3;
    use ttas::ship::{HeldMotion, ShipMotion, MAX_ACCELERATION, MAX_ANGLE_ACC, MAX_ANGLE_RATE};
    fn check<T: Scalar>() {
        let mut m = ShipMotion::<T>::at_rest();
        m.angle_rate = Vector3::repeat(lit(MAX_ANGLE_RATE));
        m.angle_acc = Vector3::repeat(lit(-MAX_ANGLE_ACC));
        m.translation.acceleration = Vector3::repeat(lit(MAX_ACCELERATION));
        assert!(m.validate().is_ok());
        let max = T::max_value().unwrap();
        for t0 in [T::zero(), max, -max] {
            let held = HeldMotion::new(t0, m);
            for t in [T::zero(), max, -max, lit(1e10)] {
                let s = held.ship_motion(t);
                let all = s
                    .angle
                    .iter()
                    .chain(s.angle_rate.iter())
                    .chain(s.angle_acc.iter());
                assert!(all.map(|x| to_f64(*x)).all(f64::is_finite));
                assert!(s.translation.is_finite());
            }
        }
    }
    check::<f64>();
    check::<f32>();
}

// 7. Initial state and the winch against the integrator (third pass) ------------------------

/// Regression: `Plant::new` accepted `θ0 = f64::MAX` and `ψ̇0 = 6.8e38` rad/s, and one
/// `advance` then integrated for 9–20 s before the step limit. The point mass's initial state
/// is now bounded (θ in `[−π, π]`, `|ψ| ≤ acos(min_cos_psi)`, rates within
/// `PointMass::max_initial_rate`): both are refused by `Plant::new` and by `Plant::reset`,
/// before any step, f32 and f64.
#[test]
fn initial_state_is_bounded() {
    use ttas::crane::Crane;
    use ttas::payload::Payload;
    use ttas::simulation::Plant;
    use ttas::swing::{PayloadModel, PointMass, SwingModel, SwingState};
    fn check<T: Scalar>() {
        let model = || {
            SwingModel::new(
                Crane::<T>::paper(),
                Payload::paper(),
                HoistProfile::constant(lit(1.2)).unwrap(),
                SineExcitation::paper_condition(1).unwrap(),
            )
        };
        let config = SimConfig::<T>::paper(lit(1.0)).unwrap();
        let pm = PointMass::<T>::new(Payload::paper(), HoistProfile::constant(lit(1.2)).unwrap());
        // 10 √(2 g / l) at g = 9.8 (the paper's payload, below standard gravity), l = 1.2 m.
        let w = 10.0 * (2.0 * 9.806_65_f64 / 1.2).sqrt();
        assert!((to_f64(pm.max_initial_rate()) - w).abs() < 1e-5 * w);
        let max = to_f64(T::max_value().unwrap());
        let bad = [
            [max, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 6.8e38_f64.min(max)],
            [3.2, 0.0, 0.0, 0.0],
            [0.0, 1.53, 0.0, 0.0], // cos = 0.041 < 0.05
            [0.0, 0.0, -1.01 * w, 0.0],
            [0.0, 0.0, 0.0, 1.01 * w],
        ];
        for b in bad {
            let y = SwingState::<T>::from_iterator(b.iter().map(|x| lit::<T>(*x)));
            let e = pm.check_state(&y).unwrap_err();
            assert!(
                matches!(e, ParamError::OutOfRange { field: "initial_state", value, .. }
                    if b.iter().any(|x| *x != 0.0 && value == to_f64(lit::<T>(*x)))),
                "{b:?}: {e:?}"
            );
            let refused = Plant::new(model(), y, &config);
            assert!(refused.is_err(), "{b:?}");
            assert!(refused.err().unwrap().to_string().contains("initial_state"));
            // Reset refuses it at once too, and leaves the plant as it was.
            let mut plant = Plant::new(model(), SwingState::zeros(), &config).unwrap();
            plant.step([lit(20.0); 3]).unwrap();
            let (t, steps, state) = (plant.time(), plant.steps(), *plant.state());
            assert!(plant.reset(Some(y)).is_err(), "{b:?}");
            assert_eq!(
                (plant.time(), plant.steps(), *plant.state()),
                (t, steps, state)
            );
        }
        // The edges are accepted and step.
        let psi = to_f64(pm.max_initial_psi());
        for b in [
            [core::f64::consts::PI * 0.999_999, 0.0, 0.0, 0.0],
            [0.0, 0.999_999 * psi, 0.0, 0.0],
            [0.1, -0.1, 0.99 * w, -0.99 * w],
        ] {
            let y = SwingState::<T>::from_iterator(b.iter().map(|x| lit::<T>(*x)));
            assert!(pm.check_state(&y).is_ok(), "{b:?}");
            assert!(Plant::new(model(), y, &config).is_ok(), "{b:?}");
        }
    }
    check::<f64>();
    check::<f32>();
}

/// A winch lag faster than the RK4 step was accepted: at `h/τ = 20` (1 ms winch, 20 ms step)
/// RK4 multiplies the tension's error by `R(−20) ≈ 6.9e3` per step, the tensions grew without
/// bound until the step limit. `Plant::new` now refuses `τ < h` with winches and RK4, naming
/// `tau`; `τ = h`, Dopri5 and ideal actuators run; the spec names `actuator.tau`.
#[test]
fn winch_faster_than_the_rk4_step_is_refused() {
    use ttas::crane::Crane;
    use ttas::payload::Payload;
    use ttas::simulation::{Actuators, Integrator, Plant, SimError};
    use ttas::swing::{SwingModel, SwingState, WinchParams};
    fn check<T: Scalar>() {
        let model = || {
            SwingModel::new(
                Crane::<T>::paper(),
                Payload::paper(),
                HoistProfile::constant(lit(1.2)).unwrap(),
                SineExcitation::paper_condition(1).unwrap(),
            )
        };
        let step = lit::<T>(0.02);
        let rk4 = SimConfig::<T>::paper(lit(0.2))
            .unwrap()
            .with_integrator(Integrator::Rk4 { step })
            .unwrap();
        let winch = |tau: f64| WinchParams::new(lit(tau), lit(1000.0)).unwrap();
        let fast = rk4.with_winch(winch(1e-3));
        let e = Plant::new(model(), SwingState::zeros(), &fast)
            .err()
            .unwrap();
        assert!(
            matches!(e, SimError::Param(ParamError::OutOfRange { field: "tau", min, .. })
                if min == to_f64(step)),
            "{e:?}"
        );
        assert!(e.to_string().contains("`tau` = 0.001"), "{e}");
        // At τ = h the lag is resolved: the tension follows the command without overshoot.
        let mut plant =
            Plant::new(model(), SwingState::zeros(), &rk4.with_winch(winch(0.02))).unwrap();
        let mut tensions = Vec::new();
        for _ in 0..10 {
            plant.step([lit(20.0); 3]).unwrap();
            tensions.push(to_f64(plant.state()[4]));
        }
        assert!(tensions.iter().all(|t| *t <= 20.0 + 1e-4), "{tensions:?}");
        // Ideal actuators have no lag to resolve; Dopri5 chooses its own step.
        assert!(Plant::new(
            model(),
            SwingState::zeros(),
            &fast.with_actuators(Actuators::Ideal)
        )
        .is_ok());
        // Dopri5 on a 1 ms lag with a fast rate limit, the command jumping every sample: each
        // jump's transient is resolved to rtol 1e-8 in steps of a fraction of τ (570 steps
        // in 0.2 s measured, f64), a few thousand steps per simulated second; bound 5000/s.
        let fast = WinchParams::new(lit(1e-3), lit(1e6)).unwrap();
        let dopri = SimConfig::<T>::paper(lit(0.2)).unwrap().with_winch(fast);
        let mut plant = Plant::new(model(), SwingState::zeros(), &dopri).unwrap();
        for k in 0..10 {
            plant
                .step([lit(if k % 2 == 0 { 10.0 } else { 30.0 }); 3])
                .unwrap();
        }
        let s = plant.report().stats;
        assert!(s.n_accepted + s.n_rejected < 1000, "{s:?}");
    }
    check::<f64>();
    check::<f32>();
}

/// The spec path of the check above: `actuator.tau` faster than `integrator.step` is refused
/// with the key's path.
#[cfg(feature = "serde")]
#[test]
fn spec_names_actuator_tau_against_the_rk4_step() {
    let text = |tau: f64| {
        format!(
            "[simulation]\nduration = 1.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
             [ship]\nkind = \"sine\"\ncondition = 1\n[controller]\nkind = \"none\"\n\
             [actuator]\ntau = {tau}\n[integrator]\nkind = \"rk4\"\nstep = 0.01\n"
        )
    };
    let spec: ttas::spec::PlantSpec = toml::from_str(&text(0.005)).unwrap();
    let e = spec.build_in_memory().err().unwrap();
    assert_eq!(e.key().to_string(), "actuator.tau", "{e}");
    assert_eq!(
        e.to_string(),
        "key `actuator.tau`: expected a number in [0.01, 1000], got 0.005"
    );
    let spec: ttas::spec::PlantSpec = toml::from_str(&text(0.01)).unwrap();
    assert!(spec.build_in_memory().is_ok());
    // The initial state's keys are range-checked with the point mass's bounds.
    for (k, v) in [
        ("theta_deg", "1e300"),
        ("theta_deg", "181.0"),
        ("psi_dot_deg_s", "3.9e38"),
        ("theta_dot_deg_s", "-2400.0"),
    ] {
        let t = format!("{}[initial]\n{k} = {v}\n", text(0.1));
        let spec: ttas::spec::PlantSpec = toml::from_str(&t).unwrap();
        let e = spec.build_in_memory().err().unwrap();
        assert_eq!(e.key().to_string(), format!("initial.{k}"), "{e}");
    }
}

/// Regression (the seeded search): a saved `f32` plant state read back with one number out of
/// `f32`'s range (the sample's payload `z` = −1.8e308 in JSON, −∞ once read) was restored, and
/// the plant's sample was then −∞. `Plant::restore_state` now refuses a state holding a value
/// that is not finite, and leaves the plant unchanged.
#[cfg(feature = "serde")]
#[test]
fn restore_refuses_a_non_finite_state() {
    use ttas::crane::Crane;
    use ttas::payload::Payload;
    use ttas::ship::{HeldMotion, ShipMotion};
    use ttas::simulation::{Plant, PlantState, SimError};
    use ttas::swing::{SwingModel, SwingState};
    let model = SwingModel::new(
        Crane::<f32>::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        HeldMotion::new(0.0, ShipMotion::at_rest()),
    );
    let config = SimConfig::paper(0.1).unwrap();
    let mut plant = Plant::new(model, SwingState::new(0.1, -0.05, 0.0, 0.2), &config).unwrap();
    plant.step([20.0; 3]).unwrap();
    let saved = plant.save_state();
    let mut v = serde_json::to_value(&saved).unwrap();
    v["run"]["sample"]["payload"][2] = serde_json::json!(-1.797_693_134_862_315_7e308);
    let bad: PlantState<f32, HeldMotion<f32>> = serde_json::from_value(v).unwrap();
    assert_eq!(bad.sample().payload.z, f32::NEG_INFINITY);
    let before = *plant.sample();
    plant.step([20.0; 3]).unwrap();
    let (t, state) = (plant.time(), *plant.state());
    assert!(matches!(
        plant.restore_state(&bad),
        Err(SimError::State { what }) if what.contains("not finite")
    ));
    assert_eq!((plant.time(), *plant.state()), (t, state));
    assert!(plant.restore_state(&saved).is_ok());
    assert_eq!(*plant.sample(), before);
}

// 8. The work bound (fourth pass) ---------------------------------------------------------------

/// Evaluations one integrator step can add past the interval's limit before the check before
/// the next step sees it: Dopri5's initial-step trial, the first stage and six per attempt for
/// at most 100 attempts (its default `max_rejects`).
const STEP_OVERRUN: u64 = 2 + 6 * 100;

/// Finding of the seeded search (seeds 7 and 8): plants (winches, Dopri5, a linear hoist)
/// stepped under a huge command (3.9e58 N sets the winch tension: the rope angles then turn at
/// 1e28 rad/s, and Dopri5 follows with steps of 1e-31 s); before the work bound one `step`
/// ended only at the driver's 10⁶-step limit (6.4·10⁶ evaluations, 2.4 s in release; over a
/// minute with the speed-limit events located at each step in a debug build). Now the
/// interval's work limit (`SimConfig::work_limit`) ends it with `SimError::WorkBudget`, after
/// at most one step's work past the limit. The first case (a rate of 1.49 m/s) is a light
/// run: it must still succeed.
#[test]
fn advance_while_paying_out_fast_is_bounded() {
    use ttas::crane::Crane;
    use ttas::payload::Payload;
    use ttas::ship::{HeldMotion, ShipMotion};
    use ttas::simulation::{Plant, SimError};
    use ttas::swing::{SwingModel, SwingState};
    // (hoist l0, rate; initial state; first command; second command)
    type Case = (f64, f64, [f64; 4], [f64; 3], [f64; 3]);
    let cases: [Case; 2] = [
        (
            0.5 + 0.118_684_435_316_234_21,
            1.490_628_650_068_034_6,
            [
                3.063_322_564_125_286e-210,
                0.517_877_211_457_867_4,
                0.0,
                0.0,
            ],
            [3.063_322_564_125_286e-210, 0.517_877_211_457_867_4, 0.0],
            [0.0, 20.0, 20.0],
        ),
        (
            0.5,
            1.319_097_997_939_357_1,
            [0.0; 4],
            [0.018_418_623_481_516_936, -0.0, 3.853_789_993_555_233_5e58],
            [9.894_971_399_073_816, 20.0, 20.0],
        ),
    ];
    let config = SimConfig::paper(0.1).unwrap();
    let limit = config.work_limit(config.sample_period());
    for (n, (l0, rate, y0, first, second)) in cases.into_iter().enumerate() {
        let model = SwingModel::new(
            Crane::<f64>::paper(),
            Payload::paper(),
            HoistProfile::linear(l0, rate).unwrap(),
            HeldMotion::new(0.0, ShipMotion::at_rest()),
        );
        let mut plant = Plant::new(model, SwingState::from(y0), &config).unwrap();
        let mut results = Vec::new();
        let before = plant.report().stats;
        results.push((plant.step(first), plant.report().stats.since(&before)));
        let _ = plant.command(second);
        let before = plant.report().stats;
        results.push((plant.advance(), plant.report().stats.since(&before)));
        for (r, s) in results {
            // RHS evaluations alone: at most the limit and one step's overrun.
            assert!(s.n_eval <= limit + STEP_OVERRUN, "case {n}: {s:?}");
            match r {
                Ok(_) => assert_eq!(n, 0, "the huge command cannot finish its interval"),
                Err(SimError::WorkBudget {
                    evaluations,
                    simulated,
                    limit: l,
                    t,
                }) => {
                    assert_eq!(n, 1, "the light case must finish");
                    assert_eq!((l, simulated), (limit, 0.02));
                    assert!(evaluations >= limit && evaluations <= limit + STEP_OVERRUN + 505);
                    assert!((0.0..0.02).contains(&t), "{t}");
                }
                Err(e) => panic!("case {n}: {e}"),
            }
        }
    }
}

/// Finding of the seeded search: a held ship sample that `ShipMotion::validate` refuses (an
/// angle of −1.8e308 rad, outside `HeldMotion::set`'s contract) made one `Plant::step` run
/// 13.9–14.9 s. Whatever the held sample, a step is now a typed error or a bounded interval.
#[test]
fn a_held_sample_outside_the_contract_is_bounded() {
    use nalgebra::Vector3;
    use ttas::crane::Crane;
    use ttas::payload::Payload;
    use ttas::ship::{HeldMotion, ShipMotion};
    use ttas::simulation::Plant;
    use ttas::swing::{SwingModel, SwingState};
    let config = SimConfig::paper(0.1).unwrap();
    let limit = config.work_limit(config.sample_period());
    for angle in [-1.797_693_134_862_315_7e308, -1e10, 3.0, 1e3] {
        let model = SwingModel::new(
            Crane::<f64>::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            HeldMotion::new(0.0, ShipMotion::at_rest()),
        );
        let mut plant = Plant::new(model, SwingState::new(0.1, -0.05, 0.0, 0.2), &config).unwrap();
        plant.step([20.0; 3]).unwrap();
        let mut m = ShipMotion::at_rest();
        m.angle = Vector3::new(angle, 0.0, 0.0);
        m.angle_rate = Vector3::new(0.0, angle, 0.0);
        let _ = plant.update_ship(|h| h.set(0.02, m));
        for _ in 0..3 {
            let before = plant.report().stats;
            let r = plant.step([20.0; 3]);
            let s = plant.report().stats.since(&before);
            assert!(s.n_eval <= limit + STEP_OVERRUN, "{angle}: {s:?}");
            match r {
                Ok(_) => {
                    assert!(
                        plant.time().is_finite() && plant.state().iter().all(|x| x.is_finite())
                    );
                }
                Err(_) => break,
            }
        }
    }
}

/// The work budget's spec key: read into the configuration, its range error named
/// `simulation.work_budget`, and a budget too small for the integrator's fixed step ends the
/// run with `SimError::WorkBudget` (RK4 at 1 µs: 4·10⁶ evaluations per second against 10³).
#[cfg(feature = "serde")]
#[test]
fn the_work_budget_key_is_read_checked_and_named() {
    use ttas::simulation::{simulate, SimError};
    use ttas::spec::{KeyPath, PlantSpec};
    let text = |budget: &str, integrator: &str| {
        format!(
            "[simulation]\nduration = 0.1\n{budget}\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
             [ship]\nkind = \"still\"\n[controller]\nkind = \"none\"\n{integrator}"
        )
    };
    // The error as its key and message (a `SpecError` is large for a closure's `Err`).
    let build = |t: String| {
        toml::from_str::<PlantSpec>(&t)
            .unwrap()
            .build_in_memory()
            .map_err(|e| (e.key(), e.to_string()))
    };
    let b = build(text("work_budget = 50000", "")).unwrap();
    assert_eq!(b.config.work_budget(), 50_000);
    let b = build(text("", "")).unwrap();
    assert_eq!(
        b.config.work_budget(),
        SimConfig::<f64>::DEFAULT_WORK_BUDGET
    );
    for bad in ["work_budget = 999", "work_budget = 1000000000001"] {
        let (key, message) = build(text(bad, "")).err().unwrap();
        assert_eq!(key, KeyPath::new("simulation", "work_budget"), "{message}");
    }
    let rk4 = "[integrator]\nkind = \"rk4\"\nstep = 1e-6\n";
    let simulate_spec = |mut b: ttas::spec::Built| {
        simulate(&b.model, &mut b.law, b.initial, &b.config, &mut |_: &_| {})
    };
    let mut b = build(text("work_budget = 1000", rk4)).unwrap();
    let r = simulate(&b.model, &mut b.law, b.initial, &b.config, &mut |_: &_| {});
    assert!(
        matches!(r, Err(SimError::WorkBudget { limit: 10_020, .. })),
        "{r:?}"
    );
    // The default budget (10⁶ per second) runs RK4 at 5 µs (8·10⁵ per second), not at 1 µs.
    let r = simulate_spec(build(text("", rk4)).unwrap());
    assert!(
        matches!(r, Err(SimError::WorkBudget { limit: 30_000, .. })),
        "{r:?}"
    );
    let mut b = build(text("", &rk4.replace("1e-6", "5e-6"))).unwrap();
    let r = simulate(&b.model, &mut b.law, b.initial, &b.config, &mut |_: &_| {});
    assert!(r.is_ok(), "{r:?}");
}
