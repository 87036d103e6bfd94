//! The plant specification (`ttas::spec`): a spec written out and read back builds the same
//! plant (a property over generated specs, TOML; one JSON document); every key's refusal names
//! that key's path; a crane that is not the paper's, given as text, is the crane the library
//! API builds from the same values; a spec that names a file needs a base directory.
#![cfg(feature = "serde")]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use proptest::prelude::*;
use ttas::control::{AnyLaw, TensionLaw};
use ttas::crane::{ChainOrder, Crane, CraneConfig, CraneGeometry, CraneGeometrySpec};
use ttas::payload::Payload;
use ttas::simulation::{Actuators, LawEvaluation};
use ttas::spec::*;

/// A minimal valid spec, to be changed by each check.
const BASE: &str = r#"
[simulation]
duration = 1.0

[hoist]
kind = "constant"
length = 1.2

[ship]
kind = "sine"
condition = 1

[controller]
kind = "tracking"
"#;

/// A folder with a motion record covering 0–40 s (the files a spec may name).
fn data_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("it-spec");
        std::fs::create_dir_all(&dir).expect("scratch folder");
        let mut csv = String::from("t,angle_x,angle_y\n");
        for k in 0..=200 {
            let t = 0.2 * f64::from(k);
            csv.push_str(&format!(
                "{t},{},{}\n",
                0.05 * (0.9 * t).sin(),
                0.03 * (1.1 * t).sin()
            ));
        }
        std::fs::write(dir.join("motion.csv"), csv).expect("write the record");
        dir
    })
}

fn parse(text: &str) -> PlantSpec {
    toml::from_str(text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The outcome of a build, comparable: the built objects' exact `Debug` (shortest round-trip
/// floats: equal text is equal bits), or the key and message of the refusal.
fn outcome(spec: &PlantSpec) -> Result<String, (String, String)> {
    spec.build(data_dir())
        .map(|b| format!("{b:?}"))
        .map_err(|e| (e.key().to_string(), e.problem().to_string()))
}

// ---- generated specs ----------------------------------------------------------------------
//
// Each generator takes `bad`: `false` gives values every constructor accepts (most such specs
// build), `true` mixes in refused values and keys that exclude each other (most are refused:
// the round trip must keep the refusal too).

/// Inside `lo..hi`, or (with `bad`) sometimes a refused value.
fn num(lo: f64, hi: f64, bad: bool) -> BoxedStrategy<f64> {
    if bad {
        prop_oneof![
            24 => lo..hi,
            1 => Just(-1.0),
            1 => Just(0.0),
            1 => Just(f64::NAN),
            1 => Just(f64::INFINITY),
        ]
        .boxed()
    } else {
        (lo..hi).boxed()
    }
}

fn opt<T: core::fmt::Debug + Clone + 'static>(s: BoxedStrategy<T>) -> BoxedStrategy<Option<T>> {
    proptest::option::of(s).boxed()
}

/// One of `good`, or (with `bad`) also one of `refused`.
fn pick<T: core::fmt::Debug + Clone + 'static>(
    good: &[T],
    refused: &[T],
    bad: bool,
) -> BoxedStrategy<T> {
    let mut all = good.to_vec();
    if bad {
        all.extend_from_slice(refused);
    }
    proptest::sample::select(all).boxed()
}

/// A key only a refused spec sets (with `bad`, sometimes one of `refused`; otherwise absent).
fn only_bad<T: core::fmt::Debug + Clone + 'static>(
    refused: &[T],
    bad: bool,
) -> BoxedStrategy<Option<T>> {
    if bad {
        opt(proptest::sample::select(refused.to_vec()).boxed())
    } else {
        Just(None).boxed()
    }
}

fn simulation(bad: bool) -> impl Strategy<Value = SimulationSpec> {
    (
        pick(&[0.5, 1.0, 2.0], &[1.01, -1.0], bad),
        opt(pick(&[0.01, 0.02, 0.025], &[0.0, 3.0], bad)),
        opt(num(0.01, 0.99, bad)),
        opt(pick(&[Actuators::Winch], &[Actuators::Ideal], bad)),
        opt(pick(
            &[LawEvaluation::Sampled],
            &[LawEvaluation::Continuous],
            bad,
        )),
    )
        .prop_map(
            |(duration, sample_period, min_cos_psi, actuators, law)| SimulationSpec {
                duration,
                sample_period,
                min_cos_psi,
                actuators,
                law,
                work_budget: None,
            },
        )
}

fn initial(bad: bool) -> impl Strategy<Value = InitialSpec> {
    (
        opt(num(-10.0, 10.0, bad)),
        opt(pick(&[-20.0, 0.0, 7.5], &[85.0], bad)),
        opt(num(-5.0, 5.0, bad)),
        opt(num(-5.0, 5.0, bad)),
    )
        .prop_map(
            |(theta_deg, psi_deg, theta_dot_deg_s, psi_dot_deg_s)| InitialSpec {
                theta_deg,
                psi_deg,
                theta_dot_deg_s,
                psi_dot_deg_s,
            },
        )
}

fn crane(bad: bool) -> impl Strategy<Value = CraneSpec> {
    (
        (
            opt(num(0.5, 2.0, bad)),
            opt(num(0.5, 2.0, bad)),
            opt(num(0.1, 1.0, bad)),
            opt(num(0.1, 0.5, bad)),
            opt(num(0.1, 0.4, bad)),
            opt(num(0.3, 1.0, bad)),
        ),
        (
            opt(num(-20.0, 20.0, bad)),
            opt(num(-20.0, 20.0, bad)),
            opt(pick(
                &[[0.0, 0.0, 0.42], [0.1, -0.2, 0.5]],
                &[[0.0, f64::NAN, 0.0]],
                bad,
            )),
            opt(num(-30.0, 30.0, bad)),
            opt(pick(&[30.0, 45.0, 60.0], &[95.0], bad)),
            opt(pick(&[Chain::Paper, Chain::Deck], &[], bad)),
        ),
    )
        .prop_map(
            |((l_o2d, l_oe, l_ef, l_oh, l_hm, l_mn), (b1, b2, base_offset, slew, luff, chain))| {
                CraneSpec {
                    l_o2d,
                    l_oe,
                    l_ef,
                    l_oh,
                    l_hm,
                    l_mn,
                    beta1_deg: b1,
                    beta2_deg: b2,
                    base_offset,
                    slew_deg: slew,
                    luff_deg: luff,
                    chain,
                }
            },
        )
}

fn payload() -> impl Strategy<Value = Payload<f64>> {
    (1.0..100.0_f64, 9.0..10.0_f64, -5.0..5.0_f64).prop_map(|(m, g, fx)| {
        Payload::new(m, g)
            .and_then(|p| p.with_external_force([fx, 0.0, 0.0].into()))
            .expect("a valid payload")
    })
}

fn hoist(bad: bool) -> impl Strategy<Value = HoistSpec> {
    prop_oneof![
        num(0.3, 2.0, bad).prop_map(|length| HoistSpec::Constant(ConstantHoist { length })),
        (
            num(0.5, 2.0, bad),
            pick(&[-0.1, 0.0, 0.2], &[-1.0, 1e9], bad)
        )
            .prop_map(|(l0, rate)| HoistSpec::Linear(LinearHoist { l0, rate })),
        (
            num(0.5, 2.0, bad),
            num(0.5, 2.0, bad),
            opt(num(0.0, 1.0, bad)),
            num(0.1, 2.0, bad)
        )
            .prop_map(|(l0, l1, t0, duration)| HoistSpec::Smooth(SmoothHoist {
                l0,
                l1,
                t0,
                duration
            })),
    ]
}

fn sine(bad: bool) -> BoxedStrategy<ShipSpec> {
    let amps = (opt(num(-8.0, 8.0, bad)), opt(num(-8.0, 8.0, bad)));
    let per_axis = (
        opt(num(0.3, 2.0, bad)),
        opt(num(0.3, 2.0, bad)),
        opt(num(-90.0, 90.0, bad)),
        opt(num(-90.0, 90.0, bad)),
    );
    if bad {
        // Any combination: conditions out of range, keys that exclude each other.
        (
            opt((0u8..5).boxed()),
            amps,
            (opt(num(0.3, 2.0, bad)), opt(num(3.0, 12.0, bad))),
            per_axis,
        )
            .prop_map(|(condition, (ax, ay), (omega, period), (wx, wy, px, py))| {
                ShipSpec::Sine(SineSpec {
                    condition,
                    amp_x_deg: ax,
                    amp_y_deg: ay,
                    omega,
                    period,
                    omega_x: wx,
                    omega_y: wy,
                    phase_x_deg: px,
                    phase_y_deg: py,
                })
            })
            .boxed()
    } else {
        let condition = (1u8..=3).prop_map(|c| {
            ShipSpec::Sine(SineSpec {
                condition: Some(c),
                ..SineSpec::default()
            })
        });
        // One frequency for both axes (`omega` or `period`), per-axis keys on top.
        let frequency = prop_oneof![
            (0.3..2.0_f64).prop_map(|w| (Some(w), None)),
            (3.0..12.0_f64).prop_map(|t| (None, Some(t))),
        ];
        let amplitudes = (amps, frequency, per_axis).prop_map(
            |((ax, ay), (omega, period), (wx, wy, px, py))| {
                ShipSpec::Sine(SineSpec {
                    condition: None,
                    amp_x_deg: ax,
                    amp_y_deg: ay,
                    omega,
                    period,
                    omega_x: wx,
                    omega_y: wy,
                    phase_x_deg: px,
                    phase_y_deg: py,
                })
            },
        );
        prop_oneof![condition, amplitudes].boxed()
    }
}

fn spectrum(bad: bool) -> impl Strategy<Value = ShipSpec> {
    let name = |s: &[&str]| s.iter().map(|x| (*x).to_string()).collect::<Vec<_>>();
    let kind = if bad {
        opt(pick(
            &[
                SpectrumKind::Jonswap,
                SpectrumKind::PiersonMoskowitz,
                SpectrumKind::Torsethaugen,
            ],
            &[],
            bad,
        ))
    } else {
        // `gamma` is given below: JONSWAP only.
        opt(pick(&[SpectrumKind::Jonswap], &[], bad))
    };
    (
        (
            kind,
            opt(num(0.5, 3.0, bad)),
            opt(num(5.0, 12.0, bad)),
            opt(num(1.0, 5.0, bad)),
            opt(pick(&[NormKind::Exact, NormKind::Dnv], &[], bad)),
        ),
        (
            opt(num(0.0, 180.0, bad)),
            opt(any::<u64>().boxed()),
            pick(&[1usize, 3, 8], &[0, 6000], bad),
            opt(num(0.2, 0.5, bad)),
            opt(num(1.5, 2.0, bad)),
            opt(any::<bool>().boxed()),
        ),
        (
            opt(pick(
                &name(&["sample_barge"]),
                &name(&["no_such_table.csv"]),
                bad,
            )),
            opt(pick(
                &name(&["potential_only", "roll_5pct_critical"]),
                &name(&["neither"]),
                bad,
            )),
            opt(pick(
                &[InterpolationKind::ModulusPhase, InterpolationKind::Complex],
                &[],
                bad,
            )),
            opt(pick(&[[0.0, 0.0, -2.0], [1.0, 0.5, 0.0]], &[], bad)),
        ),
    )
        .prop_map(
            |(
                (spectrum, hs, tp, gamma, normalisation),
                (heading_deg, seed, components, omega_min, omega_max, jitter),
                (rao, damping_case, rao_interpolation, origin),
            )| {
                ShipSpec::Spectrum(SpectrumSpec {
                    spectrum,
                    hs,
                    tp,
                    gamma,
                    normalisation,
                    heading_deg,
                    seed,
                    // Always a few components: the sea is synthesised for every case.
                    components: Some(components),
                    omega_min,
                    omega_max,
                    jitter,
                    rao,
                    damping_case,
                    rao_interpolation,
                    origin,
                })
            },
        )
}

fn ship(bad: bool) -> impl Strategy<Value = ShipSpec> {
    let series = pick(&["motion.csv"], &["missing.csv"], bad).prop_map(|p| {
        ShipSpec::Timeseries(TimeseriesSpec {
            path: p.to_string(),
        })
    });
    prop_oneof![
        1 => Just(ShipSpec::Still(NoKeys {})),
        4 => sine(bad),
        2 => spectrum(bad),
        1 => series,
    ]
}

fn controller(bad: bool) -> impl Strategy<Value = ControllerSpec> {
    // Pretensions within the bounds `actuator()` allows (t_min ≤ 20 N, t_max ≥ 100 N).
    let allocated = (
        opt(num(0.0, 200.0, bad)),
        opt(num(20.0, 100.0, bad)),
        opt(num(0.0, 1.0, bad)),
        opt(num(-50.0, 50.0, bad)),
    );
    let pretension = if bad {
        (
            opt(num(0.0, 50.0, bad)),
            opt(pick(&[[10.0, 20.0, 30.0]], &[[1.0, -2.0, 3.0]], bad)),
        )
            .boxed()
    } else {
        prop_oneof![
            opt(num(0.0, 50.0, bad)).prop_map(|t| (t, None)),
            Just((None, Some([10.0, 20.0, 30.0]))),
        ]
        .boxed()
    };
    prop_oneof![
        Just(ControllerSpec::None(NoKeys {})),
        pretension.prop_map(
            |(tension, tensions)| ControllerSpec::Pretension(PretensionSpec { tension, tensions })
        ),
        (
            opt(num(5.0, 150.0, bad)),
            opt(num(0.0, 300.0, bad)),
            opt(pick(
                &[RateReferenceKind::ExitPoint, RateReferenceKind::JibHead],
                &[],
                bad
            ))
        )
            .prop_map(|(pretension, damping, rate_reference)| {
                ControllerSpec::LineDamper(LineDamperSpec {
                    pretension,
                    damping,
                    rate_reference,
                })
            }),
        allocated.clone().prop_map(
            |(damping, pretension, hoist_min_fraction, mass_error_pct)| {
                ControllerSpec::AirDamping(AirDampingSpec {
                    damping,
                    pretension,
                    hoist_min_fraction,
                    mass_error_pct,
                    ..AirDampingSpec::default()
                })
            }
        ),
        (
            (
                opt(num(10.0, 100.0, bad)),
                opt(num(1.0, 20.0, bad)),
                opt(num(0.0, 5.0, bad)),
                opt(num(0.0, 10.0, bad))
            ),
            allocated
        )
            .prop_map(
                |((kp, kd, ki, lead), (_, pretension, hoist_min_fraction, mass_error_pct))| {
                    ControllerSpec::Tracking(TrackingSpec {
                        kp,
                        kd,
                        ki,
                        lead,
                        pretension,
                        hoist_min_fraction,
                        mass_error_pct,
                        ..TrackingSpec::default()
                    })
                }
            ),
    ]
}

fn actuator(bad: bool) -> impl Strategy<Value = ActuatorSpec> {
    (
        opt(num(0.0, 20.0, bad)),
        opt(num(100.0, 200.0, bad)),
        opt(num(0.01, 0.5, bad)),
        opt(num(100.0, 2000.0, bad)),
        opt(num(0.5, 3.0, bad)),
        opt(num(0.0, 10.0, bad)),
    )
        .prop_map(
            |(t_min, t_max, tau, rate_max, speed_limit, slack_threshold)| ActuatorSpec {
                t_min,
                t_max,
                tau,
                rate_max,
                speed_limit,
                slack_threshold,
            },
        )
}

fn integrator(bad: bool) -> BoxedStrategy<IntegratorSpec> {
    let dopri5 = (
        opt(pick(&[IntegratorKind::Dopri5], &[IntegratorKind::Rk4], bad)),
        opt(num(1e-10, 1e-6, bad)),
        opt(num(1e-12, 1e-8, bad)),
        only_bad(&[0.001, 0.003], bad),
    )
        .prop_map(|(kind, rtol, atol, step)| IntegratorSpec {
            kind,
            rtol,
            atol,
            step,
        });
    // Steps dividing every controller period `simulation()` gives.
    let rk4 = opt(pick(&[0.001, 0.005], &[0.003], bad)).prop_map(|step| IntegratorSpec {
        kind: Some(IntegratorKind::Rk4),
        rtol: None,
        atol: None,
        step,
    });
    prop_oneof![dopri5, rk4].boxed()
}

fn sensors(bad: bool) -> BoxedStrategy<SensorsSpec> {
    let latency = opt(pick(&[0.0], &[-0.02, 0.5], bad));
    let typical = (
        opt(any::<u64>().boxed()),
        latency.clone(),
        opt(any::<bool>().boxed()),
        opt(num(-50.0, 50.0, bad)),
        opt(num(1e-6, 1e-2, bad)),
        opt(any::<bool>().boxed()),
    )
        .prop_map(
            |(seed, latency_s, rope_angle, mass_prior_error_pct, process_noise, mass_feedback)| {
                SensorsSpec {
                    suite: Some(SuiteKind::Typical),
                    seed,
                    latency_s,
                    rope_angle,
                    mass_prior_error_pct,
                    process_noise,
                    mass_feedback,
                    ..SensorsSpec::default()
                }
            },
        );
    let perfect = (
        opt(pick(&[SuiteKind::Perfect], &[], bad)),
        latency,
        only_bad(&[7u64], bad),
    )
        .prop_map(|(suite, latency_s, seed)| SensorsSpec {
            suite,
            latency_s,
            seed,
            ..SensorsSpec::default()
        });
    prop_oneof![perfect, typical].boxed()
}

fn plant_spec(bad: bool) -> impl Strategy<Value = PlantSpec> {
    (
        (
            opt(pick(
                &["a run".to_string(), "ü \" # '".to_string()],
                &[],
                bad,
            )),
            simulation(bad),
            initial(bad),
            crane(bad),
            payload(),
            hoist(bad),
        ),
        (
            ship(bad),
            controller(bad),
            actuator(bad),
            integrator(bad),
            opt(pick(&[50.0, 10.0], &[7.0], bad)),
            sensors(bad),
        ),
    )
        .prop_map(
            |(
                (title, simulation, initial, crane, payload, hoist),
                (ship, controller, actuator, integrator, rate_hz, sensors),
            )| {
                PlantSpec {
                    title,
                    simulation,
                    initial,
                    crane,
                    payload: payload.into(),
                    hoist,
                    hoist_rope: None,
                    ship,
                    controller,
                    actuator,
                    taglines: None,
                    integrator,
                    output: OutputSpec { rate_hz },
                    sensors,
                    wind: None,
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Serialise → deserialise gives a spec that writes the same text and builds the same
    /// plant (or is refused at the same key with the same message).
    #[test]
    fn written_and_read_back_builds_the_same(spec in prop_oneof![plant_spec(false), plant_spec(true)]) {
        let text = toml::to_string(&spec).unwrap();
        let back: PlantSpec = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        prop_assert_eq!(toml::to_string(&back).unwrap(), text.clone());
        prop_assert_eq!(outcome(&back), outcome(&spec), "{}", text);
    }
}

/// The generators reach both sides: most specs without refused values build, most with
/// them are refused (so the round trip above is checked on built plants and on refusals).
#[test]
fn generated_specs_build_and_are_refused() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    for (bad, lo, hi) in [(false, 0.6, 1.0), (true, 0.0, 0.4)] {
        let strategy = plant_spec(bad);
        let n = 200;
        let built = (0..n)
            .filter(|_| {
                let spec = strategy.new_tree(&mut runner).unwrap().current();
                outcome(&spec).is_ok()
            })
            .count();
        let share = built as f64 / f64::from(n);
        println!("bad = {bad}: {built} of {n} built");
        assert!(
            (lo..=hi).contains(&share),
            "bad = {bad}: {built} of {n} built"
        );
    }
}

/// A valid spec of every table through JSON: equal spec, equal build.
#[test]
fn json_round_trip() {
    let text = format!(
        "title = \"json\"\n{}\n[initial]\npsi_deg = 3.0\n[crane]\nl_mn = 0.6\nchain = \"deck\"\n\
         [payload]\nmass = 30.0\n[actuator]\ntau = 0.2\n[integrator]\nkind = \"rk4\"\nstep = 0.002\n\
         [output]\nrate_hz = 25.0\n[sensors]\nsuite = \"typical\"\nlatency_s = 0.04\n",
        BASE.replace("condition = 1", "amp_x_deg = 3.0\nomega_x = 1.0\nomega_y = 0.8")
    );
    let spec = parse(&text);
    let json = serde_json::to_string(&spec).unwrap();
    let back: PlantSpec = serde_json::from_str(&json).unwrap();
    assert_eq!(back, spec);
    assert_eq!(outcome(&back), outcome(&spec));
    assert!(outcome(&spec).is_ok(), "{:?}", outcome(&spec));
}

/// Writing back leaves out what the text left out.
#[test]
fn keys_left_out_stay_out() {
    let spec = parse(BASE);
    let text = toml::to_string(&spec).unwrap();
    for absent in [
        "sample_period",
        "amp_x_deg",
        "kp",
        "[crane]\nl_",
        "tau",
        "rate_hz",
        "title",
    ] {
        assert!(!text.contains(absent), "{absent} in {text}");
    }
    assert_eq!(parse(&text), spec);
}

// ---- every key's refusal names its key ----------------------------------------------------

/// `BASE` with `edit` applied: `(table, line)` appends `line` to the table (written anew when
/// `BASE` has none); `(table, line)` with `table` = "" replaces the whole text.
fn with(table: &str, lines: &str) -> String {
    let header = format!("[{table}]\n");
    match BASE.find(&header) {
        Some(i) => {
            let at = i + header.len();
            format!("{}{lines}\n{}", &BASE[..at], &BASE[at..])
        }
        None => format!("{BASE}\n{header}{lines}\n"),
    }
}

/// `BASE` with the tagged table `table` replaced by `body` (its `kind` line included).
fn tagged(table: &str, body: &str) -> String {
    let header = format!("[{table}]\n");
    let i = BASE.find(&header).unwrap() + header.len();
    let end = BASE[i..].find("\n\n").map_or(BASE.len(), |j| i + j);
    format!("{}{body}{}", &BASE[..i], &BASE[end..])
}

/// Every key that can hold a refused value, with one such value: the refusal names exactly
/// that key. (Keys of an enumeration — `chain`, `actuators`, `law` alone, `suite`, `kind`,
/// `rate_reference`, `spectrum`, `normalisation`, `rao_interpolation` — and `seed`, `jitter`
/// cannot hold a refused value once read; `[payload]` is refused while it is read.)
#[test]
fn every_refused_key_is_named() {
    let cases: Vec<(String, &str)> = vec![
        (
            BASE.replace("duration = 1.0", "duration = -1.0"),
            "simulation.duration",
        ),
        (
            BASE.replace("duration = 1.0", "duration = 1.01"),
            "simulation.duration",
        ),
        (
            with("crane", "base_offset = [0.0, 0.0, nan]"),
            "crane.base_offset.z",
        ),
        (
            tagged("hoist", "kind = \"constant\"\nlength = 0.0"),
            "hoist.length",
        ),
        (
            tagged("hoist", "kind = \"linear\"\nl0 = 0.0\nrate = 0.0"),
            "hoist.l0",
        ),
        (
            tagged("hoist", "kind = \"linear\"\nl0 = 1.0\nrate = -1.0"),
            "hoist.rate",
        ),
        (
            tagged("hoist", "kind = \"linear\"\nl0 = 1.0\nrate = 1e9"),
            "hoist.rate",
        ),
        (
            tagged(
                "hoist",
                "kind = \"smooth\"\nl0 = -1.0\nl1 = 1.0\nduration = 1.0",
            ),
            "hoist.l0",
        ),
        (
            tagged(
                "hoist",
                "kind = \"smooth\"\nl0 = 1.0\nl1 = 0.0\nduration = 1.0",
            ),
            "hoist.l1",
        ),
        (
            tagged(
                "hoist",
                "kind = \"smooth\"\nl0 = 1.0\nl1 = 1.0\nt0 = nan\nduration = 1.0",
            ),
            "hoist.t0",
        ),
        (
            tagged(
                "hoist",
                "kind = \"smooth\"\nl0 = 1.0\nl1 = 1.0\nduration = 0.0",
            ),
            "hoist.duration",
        ),
        (
            with("actuator", "t_min = 20.0\nt_max = 10.0"),
            "actuator.t_min",
        ),
        (
            with("actuator", "tau = 0.2")
                .replace("duration = 1.0", "duration = 1.0\nactuators = \"ideal\""),
            "actuator.tau",
        ),
        (
            with("actuator", "rate_max = 10.0")
                .replace("duration = 1.0", "duration = 1.0\nactuators = \"ideal\""),
            "actuator.rate_max",
        ),
        (
            tagged("ship", "kind = \"sine\"\ncondition = 4"),
            "ship.condition",
        ),
        (
            tagged("ship", "kind = \"sine\"\ncondition = 1\namp_y_deg = 1.0"),
            "ship.amp_y_deg",
        ),
        (
            tagged("ship", "kind = \"sine\"\ncondition = 1\nphase_y_deg = 1.0"),
            "ship.phase_y_deg",
        ),
        (
            tagged("ship", "kind = \"sine\"\nomega = 1.0\nperiod = 6.0"),
            "ship.period",
        ),
        (
            tagged("ship", "kind = \"sine\"\nperiod = -6.0"),
            "ship.period",
        ),
        (tagged("ship", "kind = \"sine\"\namp_x_deg = 3.0"), "ship"),
        (
            tagged("ship", "kind = \"sine\"\namp_x_deg = 95.0\nomega = 1.0"),
            "ship.amp_x_deg",
        ),
        (
            tagged("ship", "kind = \"sine\"\namp_y_deg = -95.0\nomega = 1.0"),
            "ship.amp_y_deg",
        ),
        (tagged("ship", "kind = \"sine\"\nomega = 0.0"), "ship.omega"),
        (
            tagged("ship", "kind = \"sine\"\nomega = 1.0\nomega_x = -1.0"),
            "ship.omega_x",
        ),
        (
            tagged("ship", "kind = \"sine\"\nomega = 1.0\nomega_y = nan"),
            "ship.omega_y",
        ),
        (
            tagged("ship", "kind = \"sine\"\nomega = 1.0\nphase_x_deg = 400.0"),
            "ship.phase_x_deg",
        ),
        (
            tagged("ship", "kind = \"sine\"\nomega = 1.0\nphase_y_deg = -400.0"),
            "ship.phase_y_deg",
        ),
        (tagged("ship", "kind = \"spectrum\"\nhs = -1.0"), "ship.hs"),
        (tagged("ship", "kind = \"spectrum\"\ntp = 0.0"), "ship.tp"),
        (
            tagged("ship", "kind = \"spectrum\"\ngamma = 0.5"),
            "ship.gamma",
        ),
        (
            tagged(
                "ship",
                "kind = \"spectrum\"\nspectrum = \"torsethaugen\"\ngamma = 2.0",
            ),
            "ship.gamma",
        ),
        (
            tagged("ship", "kind = \"spectrum\"\nheading_deg = nan"),
            "ship.heading_deg",
        ),
        (
            tagged("ship", "kind = \"spectrum\"\ncomponents = 0"),
            "ship.components",
        ),
        (
            tagged("ship", "kind = \"spectrum\"\ncomponents = 6000"),
            "ship.components",
        ),
        (
            tagged("ship", "kind = \"spectrum\"\nomega_min = 0.01"),
            "ship.omega_min",
        ),
        (
            tagged("ship", "kind = \"spectrum\"\nomega_max = 9.0"),
            "ship.omega_max",
        ),
        (
            tagged("ship", "kind = \"spectrum\"\ndamping_case = \"x\""),
            "ship.damping_case",
        ),
        (
            tagged("ship", "kind = \"spectrum\"\nrao = \"missing.csv\""),
            "ship.rao",
        ),
        (
            tagged("ship", "kind = \"spectrum\"\nrao = \"motion.csv\""),
            "ship.rao",
        ),
        (
            tagged("ship", "kind = \"timeseries\"\npath = \"missing.csv\""),
            "ship.path",
        ),
        (
            tagged("ship", "kind = \"timeseries\"\npath = \"motion.csv\"")
                .replace("duration = 1.0", "duration = 50.0"),
            "ship.path",
        ),
        (
            tagged("controller", "kind = \"pretension\"\ntension = -1.0"),
            "controller.tension",
        ),
        (
            tagged(
                "controller",
                "kind = \"pretension\"\ntensions = [1.0, -2.0, 3.0]",
            ),
            "controller.tensions",
        ),
        (
            tagged(
                "controller",
                "kind = \"pretension\"\ntension = 1.0\ntensions = [1.0, 2.0, 3.0]",
            ),
            "controller.tensions",
        ),
        (
            tagged("controller", "kind = \"line_damper\"\npretension = -1.0"),
            "controller.pretension",
        ),
        (
            tagged("controller", "kind = \"line_damper\"\ndamping = -1.0"),
            "controller.damping",
        ),
        (
            tagged("controller", "kind = \"air_damping\"\ndamping = -1.0"),
            "controller.damping",
        ),
        (
            tagged("controller", "kind = \"air_damping\"\npretension = 500.0"),
            "controller.pretension",
        ),
        (
            tagged(
                "controller",
                "kind = \"air_damping\"\nhoist_min_fraction = 2.0",
            ),
            "controller.hoist_min_fraction",
        ),
        (
            tagged(
                "controller",
                "kind = \"air_damping\"\nmass_error_pct = -100.0",
            ),
            "controller.mass_error_pct",
        ),
        (
            tagged("controller", "kind = \"tracking\"\nkp = -1.0"),
            "controller.kp",
        ),
        (
            tagged("controller", "kind = \"tracking\"\nkd = -1.0"),
            "controller.kd",
        ),
        (
            tagged("controller", "kind = \"tracking\"\nki = -1.0"),
            "controller.ki",
        ),
        (
            tagged("controller", "kind = \"tracking\"\nlead = nan"),
            "controller.lead",
        ),
        (
            tagged("controller", "kind = \"tracking\"\npretension = 1.0"),
            "controller.pretension",
        ),
        (
            tagged(
                "controller",
                "kind = \"tracking\"\nhoist_min_fraction = -0.1",
            ),
            "controller.hoist_min_fraction",
        ),
        (
            tagged("controller", "kind = \"tracking\"\nmass_error_pct = 2000.0"),
            "controller.mass_error_pct",
        ),
    ];
    // Keys set in a table (appended to it by `with`): the refusal names the last key set.
    let last_key_set: &[(&str, &str)] = &[
        ("simulation", "sample_period = 0.0"),
        ("simulation", "min_cos_psi = 1.5"),
        ("simulation", "law = \"continuous\""),
        ("initial", "theta_deg = nan"),
        ("initial", "psi_deg = 81.0"),
        ("initial", "theta_dot_deg_s = inf"),
        ("initial", "psi_dot_deg_s = nan"),
        ("crane", "l_o2d = 0.0"),
        ("crane", "l_oe = -1.0"),
        ("crane", "l_ef = -1.0"),
        ("crane", "l_oh = 0.0"),
        ("crane", "l_hm = -1.0"),
        ("crane", "l_mn = -1.0"),
        ("crane", "beta1_deg = 100.0"),
        ("crane", "beta2_deg = -100.0"),
        ("crane", "slew_deg = inf"),
        ("crane", "luff_deg = 95.0"),
        ("actuator", "t_min = -1.0"),
        ("actuator", "t_max = nan"),
        ("actuator", "tau = 0.0"),
        ("actuator", "rate_max = 0.0"),
        ("actuator", "speed_limit = 0.0"),
        ("actuator", "slack_threshold = -1.0"),
        ("integrator", "rtol = 0.0"),
        ("integrator", "atol = nan"),
        ("integrator", "step = 0.001"),
        ("integrator", "kind = \"rk4\"\nstep = 0.003"),
        ("integrator", "kind = \"rk4\"\nstep = 0.0"),
        ("integrator", "kind = \"rk4\"\nrtol = 1e-6"),
        ("integrator", "kind = \"rk4\"\natol = 1e-6"),
        ("output", "rate_hz = 7.0"),
        ("controller", "hoist_floor_fraction = 1.5"),
        ("controller", "mass_uncertainty_pct = -1.0"),
        ("controller", "floor_latency_s = 20.0"),
        ("controller", "floor_margin = nan"),
        ("sensors", "seed = 3"),
        ("sensors", "rope_angle = false"),
        ("sensors", "mass_prior_error_pct = 5.0"),
        ("sensors", "process_noise = 1e-5"),
        ("sensors", "input_noise = 0.0"),
        ("sensors", "mass_feedback = false"),
        (
            "sensors",
            "suite = \"typical\"\nmass_prior_error_pct = -100.0",
        ),
        ("sensors", "suite = \"typical\"\nprocess_noise = -1.0"),
        ("sensors", "suite = \"typical\"\ninput_noise = -1.0"),
        ("sensors", "latency_s = -0.02"),
        ("sensors", "latency_s = 0.5"),
        ("taglines", "ea = 0.0"),
        ("taglines", "ea = 1e5\ndamping = -1.0"),
        ("taglines", "ea = 1e5\nservo_gain = 2.0"),
        ("taglines", "ea = 1e5\nmax_speed = 0.0"),
    ];
    fn last_key(lines: &str) -> &str {
        lines
            .lines()
            .last()
            .and_then(|l| l.split(" = ").next())
            .unwrap()
    }
    let cases =
        cases
            .into_iter()
            .map(|(text, want)| (text, want.to_owned()))
            .chain(last_key_set.iter().map(|&(table, lines)| {
                (with(table, lines), format!("{table}.{}", last_key(lines)))
            }));
    let mut wrong = Vec::new();
    for (text, want) in cases {
        match parse(&text).build(data_dir()) {
            Ok(_) => wrong.push(format!("{want}: accepted\n{text}")),
            Err(e) if e.key().to_string() == want => {
                // The message is in the file's terms, never the library's debug form.
                let m = e.problem().to_string();
                assert!(!m.is_empty() && !m.contains("ParamError"), "{want}: {m}");
                assert_eq!(e.to_string(), format!("key `{want}`: {m}"));
            }
            Err(e) => wrong.push(format!("{want}: got {e}")),
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// `[taglines]`: elastic lines on length-controlled tuggers (the actuators `"elastic"`, given
/// or implied), each key's value in the built configuration, the defaults, and the
/// combinations refused at the key that conflicts.
#[test]
fn elastic_taglines_keys() {
    let text = with(
        "taglines",
        "ea = 2.0e5\ndamping = 30.0\nservo_gain = 1e-3\nmax_speed = 0.5",
    );
    let built = parse(&text).build(data_dir()).unwrap();
    assert_eq!(built.config.actuators(), Actuators::Elastic);
    let lines = built.config.taglines().unwrap();
    assert_eq!(
        (
            lines.rope().axial_rigidity(),
            lines.rope().damping(),
            lines.servo_gain(),
            lines.max_speed()
        ),
        (2.0e5, 30.0, 1e-3, 0.5)
    );
    let explicit = text.replace("duration = 1.0", "duration = 1.0\nactuators = \"elastic\"");
    let same = parse(&explicit).build(data_dir()).unwrap();
    assert_eq!(same.config.taglines(), Some(lines));
    let defaults = parse(&with("taglines", "ea = 1e5"))
        .build(data_dir())
        .unwrap();
    let d = defaults.config.taglines().unwrap();
    assert_eq!(
        (d.rope().damping(), d.servo_gain(), d.max_speed()),
        (0.0, 0.0, TaglinesSpec::DEFAULT_MAX_SPEED)
    );
    // The text written back is the text's spec.
    let spec = parse(&text);
    assert_eq!(parse(&toml::to_string(&spec).unwrap()), spec);
    let refused = [
        (
            BASE.replace("duration = 1.0", "duration = 1.0\nactuators = \"elastic\""),
            "simulation.actuators",
        ),
        (
            text.replace("duration = 1.0", "duration = 1.0\nactuators = \"ideal\""),
            "taglines",
        ),
        (
            text.replace("duration = 1.0", "duration = 1.0\nlaw = \"continuous\"")
                .replace("kind = \"tracking\"", "kind = \"pretension\""),
            "simulation.law",
        ),
        (format!("{text}\n[actuator]\ntau = 0.2\n"), "actuator.tau"),
    ];
    for (t, want) in refused {
        let e = parse(&t).build(data_dir()).unwrap_err();
        assert_eq!(e.key().to_string(), want, "{e}\n{t}");
    }
}

/// A library constructor's refusal is kept (the `ParamError` names the library's field); a
/// `_deg` key's message is in degrees.
#[test]
fn the_library_error_is_wrapped() {
    let e = parse(&with("crane", "beta1_deg = 100.0"))
        .build(data_dir())
        .unwrap_err();
    assert!(matches!(
        e.param_error(),
        Some(ttas::ParamError::OutOfRange { field: "beta1", .. })
    ));
    assert_eq!(
        e.problem().to_string(),
        "expected a number in [-90, 90], got 100"
    );
    let source = std::error::Error::source(&e).expect("the problem");
    assert!(
        std::error::Error::source(source).is_some(),
        "the ParamError"
    );
    let e = parse(&with("actuator", "t_min = 20.0\nt_max = 10.0"))
        .build(data_dir())
        .unwrap_err();
    assert_eq!(
        e.problem().to_string(),
        "20 is inconsistent with `actuator.t_max` = 10 (expected t_min <= t_max)"
    );
    // A file the spec names is located in that file.
    let dir = data_dir().join("bad-record");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("m.csv"), "t,angle_x\n0,0\n0.5,zz\n").unwrap();
    let e = parse(&tagged("ship", "kind = \"timeseries\"\npath = \"m.csv\""))
        .build(&dir)
        .unwrap_err();
    assert_eq!(e.file(), Some(dir.join("m.csv").as_path()));
    assert_eq!(e.line(), Some(3));
}

// ---- any crane ----------------------------------------------------------------------------

/// A crane that is not the paper's, written as text, is exactly the crane the library API
/// builds from the same values: in the model and in the law's plant model.
#[test]
fn a_non_paper_crane_from_text_is_the_library_crane() {
    let text = with(
        "crane",
        "l_o2d = 2.5\nl_oe = 2.1\nl_ef = 0.7\nl_oh = 0.5\nl_hm = 0.3\nl_mn = 0.9\n\
         beta1_deg = 5.0\nbeta2_deg = 15.0\nbase_offset = [0.1, -0.2, 0.8]\nchain = \"deck\"\n\
         slew_deg = 20.0\nluff_deg = 40.0",
    )
    .replace("kind = \"tracking\"", "kind = \"air_damping\"");
    let built = parse(&text).build(data_dir()).unwrap();
    let geometry = CraneGeometry::new(CraneGeometrySpec {
        l_o2d: 2.5,
        l_oe: 2.1,
        l_ef: 0.7,
        l_oh: 0.5,
        l_hm: 0.3,
        l_mn: 0.9,
        beta1: 5f64.to_radians(),
        beta2: 15f64.to_radians(),
        base_offset: [0.1, -0.2, 0.8].into(),
    })
    .unwrap();
    let config = CraneConfig::new(20f64.to_radians(), 40f64.to_radians()).unwrap();
    let crane = Crane::new(geometry, ChainOrder::Deck, config);
    assert_ne!(crane, Crane::paper());
    assert_eq!(*built.model.crane(), crane);
    match built.law {
        AnyLaw::AirDamping(law) => assert_eq!(*law.settings().plant().crane(), crane),
        other => panic!("{other:?}"),
    }
    // Keys left out are Table 1's.
    let one = parse(&with("crane", "l_mn = 0.6"))
        .build(data_dir())
        .unwrap();
    let want = CraneGeometry::new(CraneGeometrySpec {
        l_mn: 0.6,
        ..CraneGeometrySpec::paper()
    })
    .unwrap();
    assert_eq!(*one.model.crane(), Crane::paper().with_geometry(want));
}

// ---- no files -----------------------------------------------------------------------------

/// `build_in_memory` builds what names no file, the same as `build`, and refuses a file.
#[test]
fn in_memory_builds_need_no_files() {
    let spec = parse(BASE);
    assert_eq!(
        format!("{:?}", spec.build_in_memory().unwrap()),
        format!("{:?}", spec.build(data_dir()).unwrap())
    );
    let spectrum = parse(&tagged("ship", "kind = \"spectrum\"\ncomponents = 4"));
    assert!(
        spectrum.build_in_memory().is_ok(),
        "the sample barge is built in"
    );
    for body in [
        "kind = \"spectrum\"\nrao = \"motion.csv\"",
        "kind = \"timeseries\"\npath = \"motion.csv\"",
    ] {
        let e = parse(&tagged("ship", body)).build_in_memory().unwrap_err();
        assert!(matches!(e.problem(), Problem::NeedsFiles), "{e}");
    }
    let law = spec.build_in_memory().unwrap().law;
    assert_eq!(law.name(), "tracking");
}

/// `[sensors.load_imu]`: with the typical suite and a rigid payload the plant runs a load
/// attitude filter and the heading law is accepted; a point mass, or perfect sensing, refuses
/// the table by name; a reversed outage window is refused naming its key.
#[test]
fn the_load_imu_table_builds_a_filter_or_is_refused_by_name() {
    let rigid = "[simulation]\nduration = 1.0\n[payload]\nmodel = \"rigid\"\nmass = 25.0\n\
                 box_sides = [2.0, 0.2, 0.2]\nhook = [0.0, 0.0, 0.6]\n\
                 attachments = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.1, 0.0]]\n\
                 [hoist]\nkind = \"constant\"\nlength = 1.2\n[ship]\nkind = \"sine\"\ncondition = 1\n\
                 [controller]\nkind = \"heading\"\nyaw_deg = 10.0\n";
    let with = |sensors: &str| parse(&format!("{rigid}[sensors]\n{sensors}"));
    let built = with("suite = \"typical\"\n[sensors.load_imu]\npoint = [0.5, 0.0, 0.1]\nheading_outage_s = [0.2, 0.6]")
        .build(data_dir())
        .unwrap();
    let plant = built.plant().unwrap();
    assert!(plant.load_attitude().is_some());
    assert_eq!(plant.config().sensing().heading_outage(), Some((0.2, 0.6)));
    let e = with("suite = \"typical\"").build(data_dir()).unwrap_err();
    assert_eq!(e.key().to_string(), "controller.kind", "{e}");
    let e = with("[sensors.load_imu]").build(data_dir()).unwrap_err();
    assert_eq!(e.key().to_string(), "sensors.load_imu", "{e}");
    let e = with("suite = \"typical\"\n[sensors.load_imu]\nheading_outage_s = [0.6, 0.2]")
        .build(data_dir())
        .unwrap_err();
    assert!(e.to_string().contains("heading_outage_s"), "{e}");
    let point = parse(&format!(
        "{BASE}[sensors]\nsuite = \"typical\"\n[sensors.load_imu]\n"
    ));
    let e = point.build(data_dir()).unwrap_err();
    assert_eq!(e.key().to_string(), "sensors.load_imu", "{e}");
}

/// `controller.kind = "heading_lqr"`: the LQR heading law with its weights and setpoint from
/// the keys (checked against the law built by hand: the same first command bit for bit); a
/// point mass refuses the kind, a sensor suite without a load IMU refuses it naming
/// `controller.kind`, and a weight out of range is refused naming its key.
#[test]
#[allow(clippy::float_cmp)] // the same law on the same measurement: bit for bit
fn the_lqr_heading_law_builds_from_its_keys_or_is_refused_by_name() {
    use nalgebra::Vector3;
    use ttas::control::{
        AllocationSettings, HeadingLqr, LqrWeights, Measurement, PlantModel, TensionLaw,
    };
    use ttas::swing::{Inertia, RigidLoad};
    let rigid = "[simulation]\nduration = 1.0\n[payload]\nmodel = \"rigid\"\nmass = 25.0\n\
                 box_sides = [2.0, 0.2, 0.2]\nhook = [0.0, 0.0, 0.6]\n\
                 attachments = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.1, 0.0]]\n\
                 [hoist]\nkind = \"constant\"\nlength = 1.2\n[ship]\nkind = \"sine\"\ncondition = 1\n";
    let with = |controller: &str| {
        parse(&format!(
            "{rigid}[controller]\nkind = \"heading_lqr\"\n{controller}"
        ))
    };
    let built =
        with("yaw_deg = 50.0\nyaw_rate_max_deg_s = 3.0\nsigma_position = 0.01\nsigma_hoist = 15.0")
            .build_in_memory()
            .unwrap();
    let mut from_spec = built.law;
    assert_eq!(from_spec.name(), "heading_lqr");
    let load = RigidLoad::new(
        ttas::payload::Payload::paper(),
        Inertia::solid_box(25.0, [2.0, 0.2, 0.2]).unwrap(),
    )
    .with_hook(Vector3::new(0.0, 0.0, 0.6))
    .unwrap()
    .with_attachments([
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(-1.0, 0.0, 0.0),
        Vector3::new(0.0, 0.1, 0.0),
    ])
    .unwrap();
    let settings = AllocationSettings::paper().with_plant(PlantModel::new(
        ttas::payload::Payload::paper(),
        ttas::crane::Crane::paper(),
    ));
    let weights = LqrWeights::default()
        .with_position(0.01)
        .unwrap()
        .with_hoist(15.0)
        .unwrap();
    let mut by_hand = HeadingLqr::new(settings, &load, 3f64.to_radians(), 0.02)
        .unwrap()
        .with_weights(weights)
        .with_setpoint(50f64.to_radians())
        .unwrap();
    let mut plant = built.plant().unwrap();
    let m: Measurement<f64> = plant.measure().expect("perfect sensing");
    assert!(m.pose.is_some());
    let (a, b) = (from_spec.command(&m), by_hand.command(&m));
    assert_eq!(a, b);
    assert!(a.iter().all(|t| (5.0..=150.0).contains(t)), "{a:?}");

    let e = with("sigma_yaw = 0.0").build_in_memory().unwrap_err();
    assert_eq!(e.key().to_string(), "controller.sigma_yaw", "{e}");
    let e = with("sigma_command = 2e6").build_in_memory().unwrap_err();
    assert_eq!(e.key().to_string(), "controller.sigma_command", "{e}");
    let text = format!("{rigid}[controller]\nkind = \"heading_lqr\"\nkp = 3.0\n");
    let e = toml::from_str::<PlantSpec>(&text).unwrap_err();
    assert!(e.to_string().contains("kp"), "{e}");
    let e = parse(&format!(
        "{rigid}[controller]\nkind = \"heading_lqr\"\n[sensors]\nsuite = \"typical\"\n"
    ))
    .build_in_memory()
    .unwrap_err();
    assert_eq!(e.key().to_string(), "controller.kind", "{e}");
    let point = parse(&BASE.replace("kind = \"tracking\"", "kind = \"heading_lqr\""));
    let e = point.build_in_memory().unwrap_err();
    assert_eq!(e.key().to_string(), "controller.kind", "{e}");
}

/// The LQR heading law with a sensor suite: the plant description hands it the unforecast
/// estimate (`Sensing::with_forecast(false)`) and tells it the loop latency (3 samples at
/// 60 ms), so that it carries its state across the latency through its own rigid-body model.
/// In still water with the steady 10 m/s wind at the load, turning the load from 40° to the
/// 50° setpoint from a 2° swing, that runs the 12 s through and holds the yaw (measured:
/// within 5.8° of the setpoint from 5 s on, bound 8°); the pipeline's point-mass forecast with
/// the law told nothing (the other laws' arrangement) loses the load (measured: the plant stops
/// at 2.09 s, bound 5 s). The hoist is not judged here (the law's point-mass hoist model on
/// the sensed pose lets it fall below 0.3 m g).
#[test]
fn the_lqr_heading_law_predicts_across_the_latency_itself() {
    use ttas::control::AnyLaw;
    use ttas::simulation::columns::run_observed;
    let text = "[simulation]\nduration = 12.0\n[payload]\nmodel = \"rigid\"\nmass = 25.0\n\
                box_sides = [2.0, 0.2, 0.2]\nhook = [0.0, 0.0, 0.6]\n\
                attachments = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.1, 0.0]]\n\
                initial_yaw_deg = 40.0\n[initial]\ntheta_deg = 2.0\n\
                [hoist]\nkind = \"constant\"\nlength = 1.2\n[ship]\nkind = \"still\"\n\
                [wind]\nspeed = 10.0\ndirection_deg = -45.0\nprofile = \"uniform\"\n\
                drag_areas = [0.042, 0.48, 0.48]\ncentre_of_pressure = [0.1, 0.0, 0.0]\n\
                [controller]\nkind = \"heading_lqr\"\nyaw_deg = 50.0\n\
                sigma_position = 1000.0\nsigma_velocity = 1000.0\nhoist_min_fraction = 0.35\n\
                [sensors]\nsuite = \"typical\"\nseed = 1146\nlatency_s = 0.06\n[sensors.load_imu]\n";
    let built = parse(text).build_in_memory().unwrap();
    assert!(!built.config.sensing().forecast());
    let worst = |mut built: ttas::spec::Built| -> (f64, f64) {
        let mut plant = built.plant().unwrap();
        let mut worst = 0.0_f64;
        let report = run_observed(&mut plant, &mut built.law, &mut |s, pose| {
            if let Some(p) = pose
                && s.t >= 5.0
            {
                let err =
                    ttas::swing::unwrap_angle(50f64.to_radians(), p.yaw()) - 50f64.to_radians();
                worst = worst.max(err.to_degrees().abs());
            }
        })
        .unwrap();
        (worst, report.t_end)
    };
    let mut forecast = built.clone();
    forecast.config = forecast
        .config
        .with_sensing(forecast.config.sensing().with_forecast(true));
    let AnyLaw::HeadingLqr(l) = forecast.law else {
        panic!("{:?}", forecast.law.name());
    };
    forecast.law = AnyLaw::HeadingLqr(l.with_latency(0).unwrap());
    let (own, pipeline) = (worst(built), worst(forecast));
    println!("own prediction {own:?}, the pipeline's forecast {pipeline:?}");
    assert!(own.0 <= 8.0 && own.1 >= 12.0 - 1e-9, "{own:?}");
    assert!(pipeline.1 < 5.0, "{pipeline:?}");
}
