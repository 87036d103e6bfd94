//! `TtasPlantParams` is a mirror of the plant description's sections: a spec converted into
//! the struct and back is the same spec on every key the struct carries (left-out keys stay
//! left out), and the struct's plant is the spec's plant — the same description hash, and the
//! same first 1000 steps bit for bit, as built from the spec and from the spec's TOML text.

use proptest::prelude::*;
use ttas::simulation::{Actuators, Plant};
use ttas::spec::*;
use ttas_ffi::*;

fn opt<T: std::fmt::Debug + Clone + 'static>(
    s: impl Strategy<Value = T> + 'static,
) -> BoxedStrategy<Option<T>> {
    prop_oneof![Just(None), s.prop_map(Some)].boxed()
}

fn crane() -> impl Strategy<Value = CraneSpec> {
    (
        (
            opt(1.0..1.5),
            opt(0.9..1.3),
            opt(0.3..0.6),
            opt(0.25..0.4),
            opt(0.2..0.3),
            opt(0.5..0.9),
        ),
        (
            opt(-10.0..10.0),
            opt(0.0..20.0),
            opt((-0.2..0.2, -0.2..0.2, 0.3..0.5).prop_map(|(x, y, z)| [x, y, z])),
            opt(-30.0..30.0),
            opt(30.0..60.0),
            opt(prop_oneof![Just(Chain::Paper), Just(Chain::Deck)]),
        ),
    )
        .prop_map(
            |((l_o2d, l_oe, l_ef, l_oh, l_hm, l_mn), (b1, b2, base, slew, luff, chain))| {
                CraneSpec {
                    l_o2d,
                    l_oe,
                    l_ef,
                    l_oh,
                    l_hm,
                    l_mn,
                    beta1_deg: b1,
                    beta2_deg: b2,
                    base_offset: base,
                    slew_deg: slew,
                    luff_deg: luff,
                    chain,
                }
            },
        )
}

fn hoist() -> impl Strategy<Value = HoistSpec> {
    prop_oneof![
        (0.8..1.5).prop_map(|length| HoistSpec::Constant(ConstantHoist { length })),
        (1.0..1.5, -0.01..0.01).prop_map(|(l0, rate)| HoistSpec::Linear(LinearHoist { l0, rate })),
        (1.0..1.5, 0.6..1.2, opt(0.0..2.0), 2.0..8.0).prop_map(|(l0, l1, t0, duration)| {
            HoistSpec::Smooth(SmoothHoist {
                l0,
                l1,
                t0,
                duration,
            })
        }),
    ]
}

fn ship() -> impl Strategy<Value = ShipSpec> {
    prop_oneof![
        Just(ShipSpec::Still(NoKeys {})),
        (1u8..=3).prop_map(|c| ShipSpec::Sine(SineSpec {
            condition: Some(c),
            ..SineSpec::default()
        })),
        (
            (
                opt(1.0..3.0),
                opt(6.0..10.0),
                opt(1.0..5.0),
                opt(0.0..360.0)
            ),
            (opt(0u64..1000), opt(10usize..40)),
        )
            .prop_map(|((hs, tp, gamma, heading_deg), (seed, components))| {
                ShipSpec::Spectrum(SpectrumSpec {
                    spectrum: Some(SpectrumKind::Jonswap),
                    hs,
                    tp,
                    gamma,
                    heading_deg,
                    seed,
                    components,
                    ..SpectrumSpec::default()
                })
            }),
    ]
}

/// A spec of the keys `TtasPlantParams` carries, valid by the library's ranges but for the
/// combinations a build checks (kept out: every generated spec builds).
fn spec() -> impl Strategy<Value = PlantSpec> {
    (
        (
            prop_oneof![Just(10.0), Just(20.0)],
            opt(prop_oneof![Just(0.01), Just(0.02), Just(0.05)]),
            opt(0.05..0.3),
            opt(prop_oneof![Just(Actuators::Winch), Just(Actuators::Ideal)]),
        ),
        (
            opt(-10.0..10.0),
            opt(-10.0..10.0),
            opt(-5.0..5.0),
            opt(-5.0..5.0),
        ),
        crane(),
        (
            15.0..40.0,
            9.7..9.9,
            prop_oneof![Just([0.0; 3]), Just([1.0, -2.0, 0.5])],
        ),
        hoist(),
        ship(),
        (
            (
                opt(2.0..6.0),
                opt(100.0..200.0),
                opt(0.05..0.2),
                opt(500.0..1500.0),
            ),
            (opt(1.0..3.0), opt(0.0..1.0)),
        ),
        (
            opt(prop_oneof![
                Just(IntegratorKind::Dopri5),
                Just(IntegratorKind::Rk4)
            ]),
            opt(1e-9..1e-6),
            opt(1e-12..1e-9),
            1u32..4,
        ),
        (
            opt(prop_oneof![
                Just(SuiteKind::Perfect),
                Just(SuiteKind::Typical)
            ]),
            (opt(0u64..1000), opt(0u32..3), opt(any::<bool>())),
            (opt(-10.0..10.0), opt(1e-4..1e-2), opt(any::<bool>())),
        ),
    )
        .prop_map(
            |(
                (duration, ts, min_cos, actuators),
                (th, ps, thd, psd),
                crane,
                (mass, g, force),
                hoist,
                ship,
                ((t_min, t_max, tau, rate_max), (speed, slack)),
                (kind, rtol, atol, divide),
                (suite, (seed, latency, rope), (prior, noise, feedback)),
            )| {
                let mut s = PlantSpec::new(
                    SimulationSpec {
                        sample_period: ts,
                        min_cos_psi: min_cos,
                        actuators,
                        ..SimulationSpec::new(duration)
                    },
                    hoist,
                    ship,
                    ControllerSpec::None(NoKeys {}),
                );
                s.initial = InitialSpec {
                    theta_deg: th,
                    psi_deg: ps,
                    theta_dot_deg_s: thd,
                    psi_dot_deg_s: psd,
                };
                s.crane = crane;
                s.payload = ttas::payload::Payload::new(mass, g)
                    .and_then(|p| p.with_external_force(force.into()))
                    .unwrap()
                    .into();
                let winch = actuators != Some(Actuators::Ideal);
                s.actuator = ActuatorSpec {
                    t_min,
                    t_max,
                    tau: tau.filter(|_| winch),
                    rate_max: rate_max.filter(|_| winch),
                    speed_limit: speed,
                    slack_threshold: slack,
                };
                let period = ts.unwrap_or(0.02);
                s.integrator = match kind {
                    Some(IntegratorKind::Rk4) => IntegratorSpec {
                        kind,
                        rtol: None,
                        atol: None,
                        step: Some(period / f64::from(divide)),
                    },
                    _ => IntegratorSpec {
                        kind,
                        rtol,
                        atol,
                        step: None,
                    },
                };
                let typical = suite == Some(SuiteKind::Typical);
                s.sensors = SensorsSpec {
                    suite,
                    seed: seed.filter(|_| typical),
                    latency_s: latency.map(|k| f64::from(k) * period),
                    rope_angle: rope.filter(|_| typical),
                    mass_prior_error_pct: prior.filter(|_| typical),
                    process_noise: noise.filter(|_| typical),
                    mass_feedback: feedback.filter(|_| typical),
                    ..SensorsSpec::default()
                };
                s
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// spec → struct → spec is the identity on every key the struct carries.
    #[test]
    fn spec_to_struct_to_spec_is_the_identity(s in spec()) {
        let p = params_from_spec(&s).unwrap();
        prop_assert_eq!(plant_spec(&p).unwrap(), s);
    }
}

proptest! {
    // Each case builds three plants and steps them 1000 times (release: ~0.1 s a case; debug
    // about 30 times that): 8 cases.
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    /// The struct's plant is the spec's: the same hash, the same 1000 steps bit for bit, and
    /// so is the plant of the spec's TOML text.
    #[test]
    fn the_structs_plant_is_the_specs(s in spec()) {
        let p = params_from_spec(&s).unwrap();
        let from_struct = build_plant(&p);
        let text = toml::to_string(&s).unwrap();
        let from_text = plant_from_spec(&text, TTAS_SPEC_TOML, None);
        // The reference: the library's own plant of the spec (a build or a plant refused
        // alike: the typical suite with a slewed crane, say).
        let reference = s
            .build_in_memory()
            .map_err(|e| e.to_string())
            .and_then(|b| {
                let ts = b.config.sample_period();
                Plant::new(b.model, b.initial, &b.config)
                    .map(|p| (p, ts))
                    .map_err(|e| e.to_string())
            });
        match reference {
            Err(e) => {
                prop_assert_eq!(from_struct.unwrap_err().message, e.clone());
                prop_assert_eq!(from_text.unwrap_err().message, e);
            }
            Ok((mut b_plant, ts)) => {
                let mut a = from_struct.unwrap();
                let mut t = from_text.unwrap();
                prop_assert_eq!(a.params_hash(), plant_params_hash(&p).unwrap());
                prop_assert_eq!(a.params_hash(), t.params_hash());
                for k in 0..1000 {
                    let c = 20.0 + 5.0 * (k as f64 * 0.05).sin();
                    let cmd = [c, 25.0 - c / 2.0, 18.0];
                    let (ra, rb, rt) = (a.step(ts, cmd), b_plant.step(cmd), t.step(ts, cmd));
                    prop_assert_eq!(ra.is_ok(), rb.is_ok(), "step {}", k);
                    prop_assert_eq!(ra.is_ok(), rt.is_ok(), "step {}", k);
                    let bits = |y: &[f64]| y.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    let ya = bits(a.inner().state());
                    prop_assert_eq!(&ya, &bits(b_plant.state().as_slice()), "step {}", k);
                    prop_assert_eq!(&ya, &bits(t.inner().state()), "step {}", k);
                    prop_assert_eq!(a.output(), t.output(), "step {}", k);
                    if ra.is_err() || a.inner().stopped().is_some() {
                        break;
                    }
                }
            }
        }
    }
}

/// The defaults are the preset spec's build: the paper's plant (crane, winches, integrator,
/// thresholds) with the preset hoist and Condition 1, every value shown.
#[test]
fn the_defaults_are_the_preset_specs_plant() {
    let p = default_plant_params().unwrap();
    let spec = preset_spec();
    let built = spec.build_in_memory().unwrap();
    let mut ours = build_plant(&p).unwrap();
    let mut theirs = Plant::new(built.model, built.initial, &built.config).unwrap();
    assert_eq!(ours.inner().crane(), &ttas::crane::Crane::paper());
    for _ in 0..200 {
        ours.step(0.02, [20.0; 3]).unwrap();
        theirs.step([20.0; 3]).unwrap();
        assert_eq!(ours.inner().state(), theirs.state().as_slice());
    }
    // Every carried value shown, but the keys of the kinds not selected.
    assert!(
        !p.sample_period.is_nan() && !p.crane.beta2_deg.is_nan() && !p.actuator.rate_max.is_nan()
    );
    assert!(p.integrator.step.is_nan() && p.sensors.seed == TTAS_SEED_PRESET);
}

/// The struct's enumerations out of range are refused by name, never undefined behaviour.
#[test]
fn enumerations_out_of_range_are_refused() {
    let base = default_plant_params().unwrap();
    type Set = fn(&mut TtasPlantParams);
    let cases: [(&str, Set); 7] = [
        ("hoist.kind", |p| p.hoist.kind = 3),
        ("crane.chain", |p| p.crane.chain = -2),
        ("actuator.kind", |p| p.actuator.kind = 2),
        ("integrator.kind", |p| p.integrator.kind = i32::MAX),
        ("sensors.suite", |p| p.sensors.suite = 9),
        ("sensors.rope_angle", |p| p.sensors.rope_angle = 2),
        ("ship.kind", |p| p.ship.kind = i32::MIN),
    ];
    for (field, set) in cases {
        let mut p = base;
        set(&mut p);
        let e = build_plant(&p).unwrap_err();
        assert_eq!(e.status, TtasStatus::TTAS_ERR_INVALID);
        assert!(
            e.message.starts_with(&format!("{field}: expected")),
            "{}",
            e.message
        );
    }
}

/// The text constructor reads the files a spec names from the base directory (none without
/// one: the spec's refusal), and the JSON of a spec builds the TOML's plant.
#[test]
fn the_text_reads_its_files_from_the_base_directory_and_json_is_the_same_plant() {
    let dir = std::env::temp_dir().join(format!("ttas-ffi-spec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("ship.csv"),
        "t,angle_x,angle_y,angle_z,x,y,z\n0,0,0,0,0,0,0\n5,0.02,-0.01,0,0,0,0.1\n",
    )
    .unwrap();
    let toml = "[simulation]\nduration = 4.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
                [ship]\nkind = \"timeseries\"\npath = \"ship.csv\"\n\
                [controller]\nkind = \"line_damper\"\n";
    let base = std::ffi::CString::new(dir.to_str().unwrap()).unwrap();
    let mut plant = std::ptr::null_mut();
    let mut ctl = std::ptr::null_mut();
    unsafe {
        assert_eq!(
            ttas_plant_new_from_spec(
                toml.as_ptr().cast(),
                toml.len(),
                TTAS_SPEC_TOML,
                base.as_ptr(),
                &mut plant
            ),
            TtasStatus::TTAS_OK
        );
        assert_eq!(
            ttas_controller_new_from_spec(
                toml.as_ptr().cast(),
                toml.len(),
                TTAS_SPEC_TOML,
                base.as_ptr(),
                &mut ctl
            ),
            TtasStatus::TTAS_OK
        );
        let mut o = TtasPlantOutput::default();
        let mut m = TtasMeasurement::default();
        let mut cmd = [0.0; 3];
        for _ in 0..100 {
            assert_eq!(ttas_plant_measurement(plant, &mut m), TtasStatus::TTAS_OK);
            assert_eq!(
                ttas_controller_update(ctl, &m, cmd.as_mut_ptr()),
                TtasStatus::TTAS_OK
            );
            assert_eq!(
                ttas_plant_step(plant, 0.02, cmd.as_ptr(), &mut o),
                TtasStatus::TTAS_OK
            );
        }
        // The recorded roll reaches the plant: 0.02 rad over 5 s, at 2 s 0.008 rad.
        assert!(
            (o.ship_angle[0] - 0.008).abs() < 1e-12,
            "{:?}",
            o.ship_angle
        );
        ttas_plant_free(plant);
        ttas_controller_free(ctl);
    }
    let e = plant_from_spec(toml, TTAS_SPEC_TOML, None).unwrap_err();
    assert_eq!(
        e.message,
        "key `ship.path`: names a file, but the spec is built without a directory to read it from"
    );
    std::fs::remove_dir_all(&dir).unwrap();

    let toml = "[simulation]\nduration = 2.0\n[crane]\nl_mn = 0.6\nchain = \"deck\"\n\
                [hoist]\nkind = \"smooth\"\nl0 = 1.3\nl1 = 1.0\nduration = 1.5\n\
                [ship]\nkind = \"sine\"\ncondition = 3\n[controller]\nkind = \"none\"\n";
    let spec = PlantSpec::from_toml_str(toml).unwrap();
    let json = serde_json::to_string(&spec).unwrap();
    let a = plant_from_spec(toml, TTAS_SPEC_TOML, None).unwrap();
    let b = plant_from_spec(&json, TTAS_SPEC_JSON, None).unwrap();
    assert_eq!(a.params_hash(), b.params_hash());
    assert_eq!(a.output(), b.output());
    let e = plant_from_spec(&json, TTAS_SPEC_TOML, None).unwrap_err();
    assert!(
        e.message.starts_with("TOML, line 1, column"),
        "{}",
        e.message
    );
}

/// Elastic taglines reach the C ABI through the plant description's text: the plant of a
/// `[taglines]` spec steps as the library's plant of the same spec, bit for bit (its
/// tensions the lines' stretch tensions, not the commands), and its hash is not the
/// tension-controlled plant's.
#[test]
fn elastic_taglines_come_through_the_spec_text() {
    let winch = "[simulation]\nduration = 2.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
                 [ship]\nkind = \"sine\"\ncondition = 1\n[controller]\nkind = \"none\"\n";
    let elastic = format!("{winch}[taglines]\nea = 2.0e5\ndamping = 100.0\nservo_gain = 2e-3\n");
    let mut plant = plant_from_spec(&elastic, TTAS_SPEC_TOML, None).unwrap();
    let built = PlantSpec::from_toml_str(&elastic)
        .unwrap()
        .build_in_memory()
        .unwrap();
    let mut lib = built.plant().unwrap();
    for _ in 0..25 {
        plant.step(0.02, [25.0; 3]).unwrap();
        lib.step([25.0; 3]).unwrap();
        let (o, s) = (plant.output(), *lib.sample());
        assert_eq!(o.tension.map(f64::to_bits), s.tensions.map(f64::to_bits));
        assert_eq!(o.theta.to_bits(), s.swing[0].to_bits());
    }
    assert_ne!(plant.output().tension, [25.0; 3]);
    let tension_controlled = plant_from_spec(winch, TTAS_SPEC_TOML, None).unwrap();
    assert_ne!(plant.params_hash(), tension_controlled.params_hash());
}
