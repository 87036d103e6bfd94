//! The `serde` feature: round trips through JSON and TOML (f64 and f32), validation on
//! deserialisation (the field is named), presets for missing fields, unknown fields refused.
#![cfg(feature = "serde")]

use core::fmt::Debug;

use nalgebra::Vector3;
use proptest::prelude::*;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use ttas::control::{
    AirDamping, AllocationSettings, ConstantPretension, LineDamper, Measurement, PlantModel,
    RateReference, TensionLaw, Tracking, TrackingGains,
};
use ttas::crane::{ChainOrder, Crane, CraneConfig, CraneGeometry};
use ttas::estimation::EstimatorSettings;
use ttas::frames::{FrameMotion, PointMotion};
use ttas::metrics::SwingSummary;
use ttas::ode::{StepControl, Tolerances};
use ttas::payload::Payload;
use ttas::sensors::{ChannelSpec, MruSpec, Timing};
use ttas::ship::{ShipMotion, SineAxis, SineExcitation};
use ttas::statics::{
    Allocation, AllocationStatus, Conflict, Constraint, Feasibility, Grid, Interval, Line, Planar,
    Preference, TensionBounds,
};
use ttas::swing::{HoistProfile, SwingState, WinchParams};
use ttas::tagline::{taglines, LineState};

use ttas::waves::{
    Bretschneider, CosN, CosTwoS, DepthFunction, Discretisation, Jonswap, Normalisation,
    OchiHubble, OchiHubbleSpec, ParametricVessel, PiersonMoskowitz, Tma, Torsethaugen,
};
use ttas::wind::{Amplitudes, DragLoad, FrequencyGrid, MeanWind, WindProfile, WindSpectrum};
use ttas::{lit, Scalar};

/// TOML documents are tables: every value is wrapped.
#[derive(Debug, Serialize, Deserialize)]
struct Doc<X> {
    value: X,
}

fn json<X: Serialize + DeserializeOwned + PartialEq + Debug>(x: &X) {
    let s = serde_json::to_string(x).unwrap();
    let y: X = serde_json::from_str(&s).unwrap_or_else(|e| panic!("{e}: {s}"));
    assert_eq!(&y, x, "JSON {s}");
}

fn toml_rt<X: Serialize + DeserializeOwned + PartialEq + Debug + Clone>(x: &X) {
    let s = toml::to_string(&Doc { value: x.clone() }).unwrap();
    let y: Doc<X> = toml::from_str(&s).unwrap_or_else(|e| panic!("{e}: {s}"));
    assert_eq!(&y.value, x, "TOML {s}");
}

fn both<X: Serialize + DeserializeOwned + PartialEq + Debug + Clone>(x: X) {
    json(&x);
    toml_rt(&x);
}

/// Every derived type, with values away from the presets where the type has parameters.
fn round_trip_all<T: Scalar + Serialize + DeserializeOwned>() {
    let l = |x: f64| lit::<T>(x);
    let v = |x: f64, y: f64, z: f64| Vector3::new(l(x), l(y), l(z));

    // Payload, crane.
    let payload = Payload::new(l(30.0), l(9.81))
        .unwrap()
        .with_external_force(v(1.0, -2.0, 0.5))
        .unwrap();
    both(payload);
    both(Payload::<T>::paper());
    let geometry = CraneGeometry::<T>::paper()
        .with_l_o2d(l(1.5))
        .unwrap()
        .with_beta1(l(0.1))
        .unwrap()
        .with_base_offset(v(0.1, 0.2, 0.4))
        .unwrap();
    both(geometry);
    let config = CraneConfig::new(l(0.3), l(0.7))
        .unwrap()
        .with_rates(l(0.1), l(0.01), l(-0.2), l(0.02))
        .unwrap();
    both(config);
    both(ChainOrder::Deck);
    both(ChainOrder::Paper);
    let crane = Crane::new(geometry, ChainOrder::Deck, config);
    both(crane);
    both(Crane::<T>::paper());

    // Statics parameters and reports.
    let bounds = TensionBounds::new(
        [l(1.0), l(2.0), l(3.0)],
        [l(100.0), l(110.0), l(120.0)],
        l(7.0),
    )
    .unwrap();
    both(bounds);
    both(TensionBounds::<T>::actuator_default());
    both(Planar::<T>::paper());
    both(Grid::new(l(-1.0), l(1.0), 3, l(0.0), l(2.0), 5).unwrap());
    let interval = Interval {
        lo: l(-1.5),
        hi: l(2.5),
        lower: Constraint::Min(Line::Two),
        upper: Constraint::Hoist,
    };
    both(interval);
    let conflict = Conflict {
        lower: Constraint::Max(Line::One),
        upper: Constraint::Min(Line::Three),
        gap: l(0.25),
    };
    both(conflict);
    both(Feasibility::Feasible(interval));
    both(Feasibility::Infeasible(conflict));
    for p in [
        Preference::Wanted,
        Preference::AlongRope(l(1.0)),
        Preference::HoistTension(l(2.0)),
        Preference::MeanTension(l(3.0)),
        Preference::MaxMargin,
        Preference::Midpoint,
    ] {
        both(p);
    }
    for status in [
        AllocationStatus::Exact,
        AllocationStatus::Scaled {
            lower: Constraint::Min(Line::One),
            upper: Constraint::Max(Line::Two),
        },
        AllocationStatus::Infeasible(conflict),
    ] {
        both(Allocation {
            tensions: v(10.0, 20.0, 30.0),
            hoist: l(200.0),
            along: l(-0.5),
            lambda: l(0.75),
            saturated: true,
            margin: l(4.5),
            status,
        });
    }

    // Swing.
    both(HoistProfile::constant(l(1.2)).unwrap());
    both(HoistProfile::linear(l(1.8), l(-0.2)).unwrap());
    both(HoistProfile::smooth(l(1.8), l(0.6), l(5.0), l(10.0)).unwrap());
    both(WinchParams::new(l(0.1), l(1000.0)).unwrap());
    both(SwingState::<T>::new(l(0.1), l(-0.2), l(0.3), l(-0.4)));

    // Control.
    let plant = PlantModel::<T>::paper()
        .with_mass_error_pct(l(-20.0))
        .unwrap()
        .with_hoist_length_error_pct(l(10.0))
        .unwrap();
    both(plant);
    both(PlantModel::<T>::paper());
    let settings = AllocationSettings::new(plant, bounds, l(0.3), l(20.0)).unwrap();
    both(settings);
    both(AllocationSettings::<T>::paper());
    both(AllocationSettings::<T>::paper().with_plant(plant));
    both(
        AllocationSettings::<T>::paper()
            .with_hoist_floor(l(0.25), l(30.0))
            .and_then(|s| s.with_floor_latency(l(0.06)))
            .unwrap(),
    );
    both(AirDamping::new(settings, l(60.0)).unwrap());
    let gains = TrackingGains::default_for(l(0.1), l(0.02)).unwrap();
    both(gains);
    both(Tracking::new(settings, gains, l(0.02)).unwrap());
    both(ConstantPretension::new(l(20.0)).unwrap());
    both(ConstantPretension::per_line([l(30.0), l(20.0), l(25.0)]).unwrap());
    both(LineDamper::new(l(20.0), l(100.0), bounds).unwrap());
    both(
        LineDamper::new(l(20.0), l(100.0), bounds)
            .unwrap()
            .with_reference(RateReference::JibHead),
    );

    // States.
    let ship = ShipMotion::sine_xy(l(0.05), l(0.1), l(1.0), l(0.7));
    both(ship);
    let k = crane.kinematics(&ship);
    both(k.frame);
    both(FrameMotion::<T>::identity());
    both(k.jib_head);
    let payload_motion = PointMotion {
        position: k.jib_head.position - Vector3::z() * l(1.2),
        velocity: v(0.1, 0.2, 0.0),
        acceleration: v(0.0, -0.1, 0.05),
    };
    both(payload_motion);
    let lines = taglines(&k.exits, &payload_motion).unwrap();
    both::<LineState<T>>(lines[0]);
    let mut m = Measurement::at_rest(l(1.2));
    m.t = l(3.5);
    m.ship = ship;
    m.lines = lines;
    m.swing = SwingState::new(l(0.1), l(-0.2), l(0.3), l(-0.4));
    m.tensions = [l(10.0), l(20.0), l(30.0)];
    both(m);
    both(SwingSummary {
        theta_amplitude: l(0.1),
        psi_amplitude: l(0.2),
        extent: l(0.3),
    });

    // Sea state and ship excitation.
    both(SineExcitation::<T>::paper_condition(2).unwrap());
    let axis = SineAxis {
        amplitude: l(-0.05),
        omega: l(1.1),
        phase: l(0.0),
    };
    both(
        SineExcitation::per_axis(
            axis,
            SineAxis {
                phase: l(-1.5),
                ..axis
            },
        )
        .unwrap(),
    );
    both(
        SineExcitation::per_axis(
            axis,
            SineAxis {
                omega: l(0.7),
                ..axis
            },
        )
        .unwrap(),
    );
    both(PiersonMoskowitz::new(l(3.0), l(10.0)).unwrap());
    both::<Bretschneider<T>>(PiersonMoskowitz::new(l(2.0), l(7.0)).unwrap());
    both(Jonswap::new(l(2.5), l(8.0), l(3.3), Normalisation::Exact).unwrap());
    both(
        Jonswap::with_widths(l(2.5), l(8.0), l(2.0), l(0.08), l(0.1), Normalisation::Dnv).unwrap(),
    );
    both(
        Tma::new(
            l(2.0),
            l(9.0),
            l(3.3),
            l(10.0),
            DepthFunction::ThompsonVincent,
            Normalisation::Exact,
        )
        .unwrap(),
    );
    both(
        Tma::new(
            l(2.0),
            l(9.0),
            l(3.3),
            l(30.0),
            DepthFunction::Exact,
            Normalisation::Dnv,
        )
        .unwrap(),
    );
    both(
        OchiHubble::new(OchiHubbleSpec {
            hs1: l(2.0),
            wp1: l(0.6),
            lambda1: l(3.0),
            hs2: l(1.0),
            wp2: l(1.2),
            lambda2: l(2.0),
        })
        .unwrap(),
    );
    both(Torsethaugen::new(l(3.0), l(8.0), Normalisation::Dnv).unwrap());
    both(Torsethaugen::new(l(4.0), l(14.0), Normalisation::Exact).unwrap());
    both(
        Torsethaugen::new(l(4.0), l(8.0), Normalisation::Exact)
            .unwrap()
            .with_gravity(l(9.8))
            .unwrap(),
    );
    both(
        Tma::new(
            l(2.0),
            l(9.0),
            l(3.3),
            l(10.0),
            DepthFunction::Exact,
            Normalisation::Exact,
        )
        .unwrap()
        .with_gravity(l(9.8))
        .unwrap(),
    );
    both(
        ParametricVessel::new(l(6.96), l(0.05), l(5.67), l(0.1))
            .unwrap()
            .with_gravity(l(9.8))
            .unwrap(),
    );
    both(CosTwoS::new(l(0.5), l(10.0)).unwrap());
    both(CosN::new(l(-0.5), l(4.0)).unwrap());
    both(ParametricVessel::new(l(6.96), l(0.05), l(5.67), l(0.1)).unwrap());
    both(Normalisation::Dnv);
    both(DepthFunction::ThompsonVincent);

    // Integrator settings.
    both(Tolerances::new(l(1e-8), l(1e-10)).unwrap());
    both(StepControl::<T>::default());
    both(
        StepControl::<T>::default()
            .with_h_max(l(0.01))
            .unwrap()
            .with_h_min(l(1e-6))
            .unwrap()
            .with_beta(l(0.0))
            .unwrap()
            .with_safety(l(0.8))
            .unwrap()
            .with_fac_min(l(0.3))
            .unwrap()
            .with_fac_max(l(5.0))
            .unwrap()
            .with_max_rejects(7)
            .unwrap(),
    );

    // Sensors and estimation settings.
    let spec = ChannelSpec::new(l(0.1), l(0.2), l(0.3)).unwrap();
    both(spec);
    both(ChannelSpec::<T>::perfect());
    both(Timing::new(l(100.0), 2).unwrap());
    both(Timing::<T>::every_call());
    both(MruSpec {
        angle: spec,
        angle_rate: ChannelSpec::perfect(),
        acceleration: spec,
        point: v(1.0, 2.0, 3.0),
    });
    both(MruSpec::<T>::perfect());
    let est = EstimatorSettings::<T>::paper()
        .with_forgetting(l(0.99))
        .unwrap()
        .with_rope_angle(false);
    both(est);
    for profile in [
        WindProfile::<T>::logarithmic(l(1e-3)).unwrap(),
        WindProfile::power(l(0.14)).unwrap(),
        WindProfile::uniform(),
    ] {
        both(profile);
        both(MeanWind::new(l(12.0), l(-2.0), profile).unwrap());
    }
    both(WindSpectrum::<T>::froya(l(15.0), l(20.0)).unwrap());
    both(WindSpectrum::<T>::kaimal(l(10.0), l(1.3), l(300.0)).unwrap());
    both(
        DragLoad::new(v(0.5, 3.0, 2.0), v(0.4, 0.0, -0.1))
            .unwrap()
            .with_air_density(l(1.2))
            .unwrap(),
    );
    both(FrequencyGrid::new(300, 1.5).unwrap());
    both(Amplitudes::Rayleigh);
}

#[test]
fn round_trip_f64() {
    round_trip_all::<f64>();
    both(Discretisation::EqualDeltaOmega {
        n: 200,
        omega_min: 0.2,
        omega_max: 2.0,
        jitter: true,
    });
    both(Discretisation::EqualEnergy {
        n: 50,
        omega_min: 0.3,
        omega_max: 3.0,
    });
}

#[test]
fn round_trip_f32() {
    round_trip_all::<f32>();
}

/// The serialised form uses the public names.
#[test]
fn field_names_are_the_public_names() {
    assert_eq!(
        serde_json::to_string(&Payload::<f64>::paper()).unwrap(),
        r#"{"mass":25.0,"gravity":9.8,"external_force":[0.0,0.0,0.0]}"#
    );
    assert_eq!(
        serde_json::to_string(&HoistProfile::constant(1.2_f64).unwrap()).unwrap(),
        r#"{"Constant":{"length":1.2}}"#
    );
    assert_eq!(
        serde_json::to_string(&TensionBounds::<f64>::actuator_default()).unwrap(),
        r#"{"t_min":[5.0,5.0,5.0],"t_max":[150.0,150.0,150.0],"hoist_min":0.0}"#
    );
    // Unlimited h_max is left out (JSON has no infinity).
    let s = serde_json::to_string(&StepControl::<f64>::default()).unwrap();
    assert!(!s.contains("h_max"), "{s}");
    let s = serde_json::to_string(&Crane::<f64>::paper()).unwrap();
    assert!(
        s.contains(r#""order":"Paper""#) && s.contains(r#""geometry":{"l_o2d":1.2"#),
        "{s}"
    );
}

/// `T` refuses `json`, and the message names `field`.
fn refuses<T: DeserializeOwned + Debug>(json: &str, field: &str) {
    let e = serde_json::from_str::<T>(json).unwrap_err().to_string();
    assert!(e.contains(&format!("`{field}`")), "{json}: {e}");
}

macro_rules! refused {
    ($($name:ident: $ty:ty, $json:expr, $field:expr;)*) => {
        $(
            #[test]
            fn $name() {
                refuses::<$ty>($json, $field);
            }
        )*
    };
}

refused! {
    refuses_payload: Payload<f64>, r#"{"mass": -1, "gravity": 9.8}"#, "mass";
    refuses_crane_geometry: CraneGeometry<f64>, r#"{"beta2": 2.0}"#, "beta2";
    refuses_crane_config: CraneConfig<f64>, r#"{"luff": 3.0}"#, "luff";
    refuses_crane_part: Crane<f32>, r#"{"geometry": {"l_oh": 0}}"#, "l_oh";
    refuses_tension_bounds: TensionBounds<f64>, r#"{"t_min": [0, 200, 0]}"#, "t_min[1]";
    refuses_hoist_constant: HoistProfile<f64>, r#"{"Constant": {"length": 0}}"#, "length";
    refuses_hoist_smooth: HoistProfile<f64>, r#"{"Smooth": {"l0": 1, "l1": 2, "t0": 0, "duration": -1}}"#, "duration";
    refuses_winch: WinchParams<f64>, r#"{"tau": 0, "rate_max": 100}"#, "tau";
    refuses_plant: PlantModel<f64>, r#"{"hoist_length_scale": 3}"#, "hoist_length_scale";
    refuses_allocation_settings: AllocationSettings<f64>, r#"{"pretension": 500}"#, "pretension";
    refuses_air_damping: AirDamping<f64>, r#"{"damping": -1}"#, "damping";
    refuses_tracking_gains: TrackingGains<f64>, r#"{"kp": -1, "kd": 1, "ki": 0, "lead": 0}"#, "kp";
    refuses_tracking: Tracking<f64>, r#"{"gains": {"kp": 1, "kd": 1, "ki": 0, "lead": 0}, "sample_period": 0}"#, "sample_period";
    refuses_constant_pretension: ConstantPretension<f64>, r#"{"pretension": -5}"#, "pretension";
    refuses_line_damper: LineDamper<f64>, r#"{"pretension": 20, "damping": -1}"#, "damping";
    refuses_sine: SineExcitation<f64>, r#"{"amp_x": 0.1, "amp_y": 0.1, "omega": -1}"#, "omega";
    refuses_sine_phase: SineExcitation<f64>, r#"{"amp_x": 0.1, "amp_y": 0.1, "omega": 1, "phase_y": 7}"#, "phase_y";
    refuses_sine_without_frequency: SineExcitation<f64>, r#"{"amp_x": 0.1, "amp_y": 0.1, "omega_x": 1}"#, "omega";
    refuses_per_line_pretension: ConstantPretension<f64>, r#"{"per_line": [20, -1, 20]}"#, "pretension[1]";
    refuses_both_pretensions: ConstantPretension<f64>, r#"{"pretension": 20, "per_line": [20, 20, 20]}"#, "per_line";
    refuses_damper_reference: LineDamper<f64>, r#"{"pretension": 20, "damping": 1, "reference": "Hook"}"#, "Hook";
    refuses_tma_gravity: Tma<f64>, r#"{"hs": 2, "tp": 9, "gamma": 3.3, "depth": 10, "g": 0}"#, "g";
    refuses_torsethaugen_gravity: Torsethaugen<f64>, r#"{"hs": 3, "tp": 8, "g": -9.8}"#, "g";
    refuses_vessel_gravity: ParametricVessel<f64>, r#"{"roll_period": 7, "roll_damping": 0.1, "pitch_period": 5, "pitch_damping": 0.1, "g": 1e4}"#, "g";
    refuses_pierson_moskowitz: PiersonMoskowitz<f64>, r#"{"hs": 2, "tp": 0}"#, "tp";
    refuses_jonswap: Jonswap<f64>, r#"{"hs": 2, "tp": 8, "gamma": 0.5}"#, "gamma";
    refuses_tma: Tma<f64>, r#"{"hs": 2, "tp": 9, "gamma": 3.3, "depth": -1}"#, "depth";
    refuses_ochi_hubble: OchiHubble<f64>, r#"{"hs1": 1, "wp1": 0.5, "lambda1": -1, "hs2": 1, "wp2": 1, "lambda2": 1}"#, "lambda1";
    refuses_torsethaugen: Torsethaugen<f64>, r#"{"hs": -3, "tp": 8}"#, "hs";
    refuses_cos_2s: CosTwoS<f64>, r#"{"mean": 0, "s": 0}"#, "s";
    refuses_cos_n: CosN<f64>, r#"{"mean": 0, "n": 2000}"#, "n";
    refuses_parametric_vessel: ParametricVessel<f64>, r#"{"roll_period": 7, "roll_damping": 0, "pitch_period": 5, "pitch_damping": 0.1}"#, "roll_damping";
    refuses_tolerances: Tolerances<f64>, r#"{"rtol": 0, "atol": 0}"#, "rtol";
    refuses_step_control: StepControl<f64>, r#"{"h_min": 0.1, "h_max": 0.01}"#, "h_min";
    refuses_step_control_safety: StepControl<f32>, r#"{"safety": 1.5}"#, "safety";
    refuses_channel_spec: ChannelSpec<f64>, r#"{"sigma": -1}"#, "sigma";
    refuses_timing: Timing<f64>, r#"{"rate_hz": 0, "latency_samples": 1}"#, "rate_hz";
    refuses_timing_latency_without_rate: Timing<f64>, r#"{"latency_samples": 1}"#, "latency_samples";
    refuses_mru_spec_channel: MruSpec<f64>, r#"{"angle": {"quantum": -1}}"#, "quantum";
    refuses_planar: Planar<f64>, r#"{"weight": 0}"#, "weight";
    refuses_wind_profile: WindProfile<f64>, r#"{"Logarithmic": {"z0": 0}}"#, "z0";
    refuses_mean_wind: MeanWind<f64>, r#"{"speed": -1, "direction": 0, "profile": "Uniform"}"#, "speed";
    refuses_froya_height: WindSpectrum<f64>, r#"{"Froya": {"u0": 10, "height": 0}}"#, "height";
    refuses_kaimal: WindSpectrum<f64>, r#"{"Kaimal": {"mean_speed": 10, "sigma": 1, "length_scale": -3}}"#, "length_scale";
    refuses_drag_areas: DragLoad<f64>, r#"{"drag_areas": [1, -1, 0], "centre_of_pressure": [0, 0, 0]}"#, "drag_areas.y";
    refuses_frequency_grid: FrequencyGrid, r#"{"n": 0, "f_max": 1}"#, "n";
    refuses_grid: Grid<f64>, r#"{"x_min": 1, "x_max": 0, "nx": 3, "y_min": 0, "y_max": 1, "ny": 3}"#, "x_min";
}

/// The TOML deserialiser reports the constructor's message too.
#[test]
fn toml_refuses_with_the_field_named() {
    let e = toml::from_str::<Doc<Payload<f64>>>("[value]\nmass = -1.0\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`mass`"), "{e}");
    // TOML has infinities (JSON has not).
    let e = toml::from_str::<Doc<Payload<f64>>>("[value]\nexternal_force = [0.0, inf, 0.0]\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`external_force.y`"), "{e}");
}

#[test]
fn unknown_fields_are_refused() {
    let e = serde_json::from_str::<Payload<f64>>(r#"{"mas": 30}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `mas`"), "{e}");
    assert!(serde_json::from_str::<CraneGeometry<f64>>(r#"{"l_o2": 1}"#).is_err());
    let e = serde_json::from_str::<HoistProfile<f64>>(r#"{"Constant": {"length": 1, "l0": 1}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `l0`"), "{e}");
    assert!(serde_json::from_str::<HoistProfile<f64>>(r#"{"Constant_": {"length": 1}}"#).is_err());
    let e =
        serde_json::from_str::<AllocationSettings<f64>>(r#"{"plant": {"payload": {"mas": 1}}}"#)
            .unwrap_err()
            .to_string();
    assert!(e.contains("unknown field `mas`"), "{e}");
    assert!(serde_json::from_str::<EstimatorSettings<f64>>(r#"{"forget": 1}"#).is_err());
    assert!(serde_json::from_str::<StepControl<f64>>(r#"{"hmax": 1}"#).is_err());
}

#[test]
fn missing_fields_take_the_preset() {
    let p: Payload<f64> = serde_json::from_str(r#"{"mass": 30}"#).unwrap();
    assert_eq!(p, Payload::new(30.0, 9.8).unwrap());
    assert_eq!(
        serde_json::from_str::<Payload<f64>>("{}").unwrap(),
        Payload::paper()
    );

    let c: Crane<f64> =
        serde_json::from_str(r#"{"geometry": {"l_o2d": 1.5}, "order": "Deck"}"#).unwrap();
    assert_eq!(
        c,
        Crane::paper()
            .with_geometry(CraneGeometry::paper().with_l_o2d(1.5).unwrap())
            .with_order(ChainOrder::Deck)
    );
    let cfg: CraneConfig<f64> = serde_json::from_str(r#"{"slew": 0.3}"#).unwrap();
    assert_eq!(cfg, CraneConfig::new(0.3, 45f64.to_radians()).unwrap());

    let b: TensionBounds<f32> = serde_json::from_str(r#"{"t_max": [200, 200, 200]}"#).unwrap();
    assert_eq!(b, TensionBounds::new([5.0; 3], [200.0; 3], 0.0).unwrap());

    let plant: PlantModel<f64> = serde_json::from_str(r#"{"payload": {"mass": 20}}"#).unwrap();
    assert_eq!(
        plant,
        PlantModel::paper().with_mass_error_pct(-20.0).unwrap()
    );

    // The guard follows the plant's mass: 0.35 · 20 kg · 9.8 m/s².
    let s: AllocationSettings<f64> =
        serde_json::from_str(r#"{"plant": {"payload": {"mass": 20}}, "pretension": 30}"#).unwrap();
    assert_eq!(
        s,
        AllocationSettings::new(plant, TensionBounds::actuator_default(), 0.35, 30.0).unwrap()
    );
    let air: AirDamping<f64> = serde_json::from_str(r#"{"damping": 60}"#).unwrap();
    assert_eq!(
        air,
        AirDamping::new(AllocationSettings::paper(), 60.0).unwrap()
    );
    let d: LineDamper<f64> = serde_json::from_str(r#"{"pretension": 20, "damping": 100}"#).unwrap();
    assert_eq!(
        d,
        LineDamper::new(20.0, 100.0, TensionBounds::actuator_default()).unwrap()
    );

    let sc: StepControl<f64> = serde_json::from_str(r#"{"h_max": 0.01}"#).unwrap();
    assert_eq!(sc, StepControl::default().with_h_max(0.01).unwrap());
    let sc: StepControl<f64> = serde_json::from_str(r#"{"h_max": null}"#).unwrap();
    assert_eq!(sc, StepControl::default());

    let j: Jonswap<f64> = serde_json::from_str(r#"{"hs": 2.5, "tp": 8, "gamma": 3.3}"#).unwrap();
    assert_eq!(
        j,
        Jonswap::new(2.5, 8.0, 3.3, Normalisation::Exact).unwrap()
    );
    let t: Tma<f64> =
        serde_json::from_str(r#"{"hs": 2, "tp": 9, "gamma": 3.3, "depth": 10}"#).unwrap();
    assert_eq!(
        t,
        Tma::new(
            2.0,
            9.0,
            3.3,
            10.0,
            DepthFunction::Exact,
            Normalisation::Exact
        )
        .unwrap()
    );

    let ch: ChannelSpec<f64> = serde_json::from_str(r#"{"sigma": 0.1}"#).unwrap();
    assert_eq!(ch, ChannelSpec::new(0.1, 0.0, 0.0).unwrap());
    assert_eq!(
        serde_json::from_str::<Timing<f64>>("{}").unwrap(),
        Timing::every_call()
    );
    let mru: MruSpec<f64> = serde_json::from_str(r#"{"point": [0, 0, 1]}"#).unwrap();
    assert_eq!(
        mru,
        MruSpec {
            point: Vector3::z(),
            ..MruSpec::perfect()
        }
    );
    let est: EstimatorSettings<f64> = serde_json::from_str(r#"{"forgetting": 0.99}"#).unwrap();
    assert_eq!(
        est,
        EstimatorSettings::paper().with_forgetting(0.99).unwrap()
    );
    assert_eq!(
        serde_json::from_str::<Planar<f64>>("{}").unwrap(),
        Planar::paper()
    );
}

/// A scenario file can hold the library's own types, each table filling its gaps from the
/// library preset.
#[test]
fn scenario_file_with_library_types() {
    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Scenario {
        #[serde(default = "Payload::paper")]
        payload: Payload<f64>,
        #[serde(default = "Crane::paper")]
        crane: Crane<f64>,
        hoist: HoistProfile<f64>,
        ship: SineExcitation<f64>,
        controller: AirDamping<f64>,
        winch: WinchParams<f64>,
        #[serde(default)]
        step_control: StepControl<f64>,
    }
    let s: Scenario = toml::from_str(
        r#"
        [payload]
        mass = 30.0

        [crane.geometry]
        l_o2d = 1.5
        [crane.config]
        luff = 0.6

        [hoist.Smooth]
        l0 = 1.8
        l1 = 0.6
        t0 = 5.0
        duration = 10.0

        [ship]
        amp_x = 0.05
        amp_y = 0.1
        omega = 1.25

        [controller]
        damping = 60.0
        settings.pretension = 25.0

        [winch]
        tau = 0.1
        rate_max = 1000.0
        "#,
    )
    .unwrap();
    assert_eq!(s.payload, Payload::new(30.0, 9.8).unwrap());
    assert_eq!(s.crane.geometry().l_o2d(), 1.5);
    assert_eq!(s.crane.geometry().l_oe(), 1.2);
    assert_eq!(s.crane.config().luff(), 0.6);
    assert_eq!(s.crane.order(), ChainOrder::Paper);
    assert_eq!(s.hoist, HoistProfile::smooth(1.8, 0.6, 5.0, 10.0).unwrap());
    assert_eq!(s.ship, SineExcitation::new(0.05, 0.1, 1.25).unwrap());
    let settings = AllocationSettings::new(
        PlantModel::paper(),
        TensionBounds::actuator_default(),
        0.35,
        25.0,
    )
    .unwrap();
    assert_eq!(s.controller, AirDamping::new(settings, 60.0).unwrap());
    assert_eq!(s.winch, WinchParams::new(0.1, 1000.0).unwrap());
    assert_eq!(s.step_control, StepControl::default());
}

/// `Tracking` serialises its parameters only: a law read back starts reset.
#[test]
fn tracking_state_is_not_serialised() {
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let fresh = Tracking::new(AllocationSettings::<f64>::paper(), gains, 0.02).unwrap();
    let mut used = fresh;
    let mut m = Measurement::at_rest(1.2);
    m.swing = SwingState::new(0.1, 0.05, 0.2, -0.1);
    used.command(&m);
    used.command(&m);
    assert_ne!(used, fresh);
    let back: Tracking<f64> = serde_json::from_str(&serde_json::to_string(&used).unwrap()).unwrap();
    assert_eq!(back, fresh);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn payload_round_trips(m in 1e-3..1e6_f64, g in 0.1..30.0_f64, f in prop::array::uniform3(-1e6..1e6_f64)) {
        let p = Payload::new(m, g).unwrap().with_external_force(Vector3::from(f)).unwrap();
        json(&p);
        toml_rt(&p);
    }

    #[test]
    fn crane_config_round_trips(slew in -10.0..10.0_f32, luff in -1.5..1.5_f32, r in prop::array::uniform4(-5.0..5.0_f32)) {
        let c = CraneConfig::new(slew, luff).unwrap().with_rates(r[0], r[1], r[2], r[3]).unwrap();
        json(&c);
        toml_rt(&c);
    }

    #[test]
    fn tension_bounds_round_trip(lo in prop::array::uniform3(0.0..100.0_f64), span in prop::array::uniform3(0.0..1e4_f64), h in 0.0..1e3_f64) {
        let hi = [lo[0] + span[0], lo[1] + span[1], lo[2] + span[2]];
        let b = TensionBounds::new(lo, hi, h).unwrap();
        json(&b);
        toml_rt(&b);
    }

    #[test]
    fn allocation_settings_round_trip(mass in 1.0..100.0_f64, fraction in 0.0..1.0_f64, pre in 5.0..150.0_f64) {
        let plant = PlantModel::new(Payload::new(mass, 9.81).unwrap(), Crane::paper());
        let s = AllocationSettings::new(plant, TensionBounds::actuator_default(), fraction, pre).unwrap();
        json(&s);
        toml_rt(&s);
    }

    #[test]
    fn cos_2s_round_trips(mean in -3.0..3.0_f64, s in 0.1..500.0_f64) {
        let d = CosTwoS::new(mean, s).unwrap();
        json(&d);
        toml_rt(&d);
    }
}

/// A suite with a load IMU round-trips, its running state (clocks, rings, noise and outage
/// streams) included; one without writes no `load_imu` key, so its text is what it was before
/// the load IMU existed.
#[test]
fn sensor_suite_with_and_without_load_imu() {
    use nalgebra::{UnitQuaternion, Vector3};
    use ttas::sensors::{HeadingOutages, LoadImu, LoadTruth, SensorSuite, Truth};
    let plain = SensorSuite::<f64>::typical(3);
    assert!(!serde_json::to_string(&plain).unwrap().contains("load_imu"));
    json(&plain);
    let outages = HeadingOutages::new(20.0, 5.0).unwrap();
    let imu = LoadImu::typical(Vector3::new(0.5, 0.0, 0.1), 4).with_heading_outages(Some(outages));
    let mut fitted = plain.with_load_imu(Some(imu));
    let load = LoadTruth::still(UnitQuaternion::from_euler_angles(0.02, -0.01, 0.4), 9.81);
    for k in 0..37 {
        fitted.sample_with_load(k as f64 * 0.01, &Truth::at_rest(1.2, 245.0), Some(&load));
    }
    json(&fitted);
}
