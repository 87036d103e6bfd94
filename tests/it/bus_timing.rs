//! A sensor's latency as a duration with jitter (`Timing::with_latency_s`, `with_jitter_s`):
//! each sample is the output of the first call at or after its arrival, overtaken samples are
//! superseded, and the jitter has the mean and spread it is given; the `[sensors]` keys of the
//! bus's timing build the `BusTiming` and latency they describe, and a refused value names its
//! key.

use ttas::sensors::{ChannelSpec, Sensor, Timing};

/// A 100 Hz sensor with a latency of 13 ms, called every 5 ms: sample `i` (taken at 10 i ms)
/// is the output of the call at 10 i + 15 ms, the first at or after 10 i + 13 ms; the outputs
/// carry the time stamps of their samples.
#[test]
fn a_duration_latency_is_used_at_the_first_call_after_arrival() {
    let timing = Timing::new(100.0_f64, 0)
        .unwrap()
        .with_latency_s(0.013)
        .unwrap();
    let mut s: Sensor<f64, 1> = Sensor::new([ChannelSpec::perfect()], timing, 1).unwrap();
    let mut outputs = Vec::new();
    for k in 0..40 {
        let t = k as f64 * 0.005;
        if let Some(o) = s.sample(t, &[t]) {
            outputs.push((t, o.t, o.values[0]));
        }
    }
    assert!(!outputs.is_empty());
    for &(at, stamp, value) in &outputs {
        assert_eq!(value, stamp);
        let want = stamp + 0.015;
        assert!(
            (at - want).abs() < 1e-12,
            "sample of {stamp} out at {at}, not {want}"
        );
    }
    // Every sample taken up to 0.18 s came out.
    assert_eq!(outputs.len(), 19);
    // Too long for the ring (16 samples: at most 15 periods), and refused on every-call timing.
    let long = Timing::new(100.0_f64, 0)
        .unwrap()
        .with_latency_s(0.2)
        .unwrap();
    assert!(matches!(
        Sensor::<f64, 1>::new([ChannelSpec::perfect()], long, 1),
        Err(ttas::ParamError::OutOfRange {
            field: "latency_s",
            ..
        })
    ));
    assert!(Timing::<f64>::every_call().with_jitter_s(0.01).is_err());
}

/// Jitter U[0, 30 ms) on a 100 Hz sensor called at 1 kHz: samples overtake each other; the
/// outputs' stamps only grow (an overtaken sample is superseded, never output late); every
/// output comes at the first call at or after its arrival; and over 20 000 samples the
/// arrival delays `Sensor::arrival_delay` have mean 15 ms and standard deviation 30/√12 ms
/// within 4.5 standard errors (σ/√n; σ √0.8 / (2√n) for the spread, the uniform's kurtosis
/// being 1.8).
#[test]
fn jitter_supersedes_overtaken_samples_and_has_its_statistics() {
    let j = 0.03;
    let timing = Timing::new(100.0_f64, 0).unwrap().with_jitter_s(j).unwrap();
    let mut s: Sensor<f64, 1> = Sensor::new([ChannelSpec::perfect()], timing, 8).unwrap();
    let mut last = f64::NEG_INFINITY;
    let (mut outs, mut taken) = (0, 0);
    for k in 0..20_000 {
        let t = k as f64 * 0.001;
        if k % 10 == 0 {
            taken += 1;
        }
        if let Some(o) = s.sample(t, &[t]) {
            assert!(o.t > last, "stamp {} after {last}", o.t);
            last = o.t;
            outs += 1;
            let i = (o.t * 100.0).round() as u64;
            let arrival = o.t + s.arrival_delay(i);
            assert!(
                arrival <= t + 1e-5 + 1e-12 && arrival > t - 0.001,
                "{arrival} at {t}"
            );
        }
    }
    // Some samples were overtaken (with 30 ms of jitter at 10 ms periods), most were not.
    assert!(outs < taken && outs > taken / 2, "{outs} of {taken}");
    let n = 20_000_u64;
    let d: Vec<f64> = (0..n).map(|i| s.arrival_delay(i)).collect();
    let mean = d.iter().sum::<f64>() / n as f64;
    let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64).sqrt();
    let sigma = j / 12.0_f64.sqrt();
    let nf = n as f64;
    assert!(
        (mean - j / 2.0).abs() < 4.5 * sigma / nf.sqrt(),
        "mean {mean}"
    );
    assert!(
        (sd - sigma).abs() < 4.5 * sigma * (0.8 / (4.0 * nf)).sqrt(),
        "sd {sd}"
    );
    assert!(d.iter().all(|&x| (0.0..j).contains(&x)));
}

#[cfg(feature = "serde")]
const BASE: &str = "[simulation]\nduration = 1.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
    [ship]\nkind = \"sine\"\ncondition = 1\n[controller]\nkind = \"tracking\"\n[sensors]\n";

#[cfg(feature = "serde")]
fn build(extra: &str) -> Result<ttas::spec::Built, String> {
    let spec: ttas::spec::PlantSpec = toml::from_str(&format!("{BASE}{extra}")).unwrap();
    spec.build_in_memory().map_err(|e| e.key().to_string())
}

#[cfg(feature = "serde")]
#[test]
fn bus_keys_build_and_name_the_key() {
    use ttas::simulation::BusTiming;
    let built = build(
        "suite = \"typical\"\nlatency_s = 0.15\njitter_s = 0.02\nmissed_commands = 0.1\n\
         dropped_frames = 0.05\ndropped_readings = 0.01\nbus_seed = 9\nknown_latency = false\n",
    )
    .unwrap();
    let want = BusTiming::ideal()
        .with_loop_jitter(0.02)
        .unwrap()
        .with_missed_commands(0.1)
        .unwrap()
        .with_dropped_frames(0.05)
        .unwrap()
        .with_dropped_readings(0.01)
        .unwrap()
        .with_seed(9)
        .with_known_latency(false);
    assert_eq!(built.config.sensing().bus_timing(), want);
    assert_eq!(built.config.loop_latency(), 0.15);
    // Without the keys: the ideal bus; with the perfect suite the loop's keys are taken.
    assert_eq!(
        build("suite = \"typical\"")
            .unwrap()
            .config
            .sensing()
            .bus_timing(),
        BusTiming::ideal()
    );
    let perfect = build("latency_s = 0.05\njitter_s = 0.01\nmissed_commands = 0.2").unwrap();
    let bus = perfect.config.sensing().bus_timing();
    assert_eq!((bus.loop_jitter(), bus.missed_commands()), (0.01, 0.2));
    for (extra, key) in [
        ("jitter_s = -0.01", "sensors.jitter_s"),
        ("jitter_s = nan", "sensors.jitter_s"),
        ("latency_s = 0.3\njitter_s = 0.05", "sensors.jitter_s"),
        ("latency_s = 0.4", "sensors.latency_s"),
        ("missed_commands = 1.5", "sensors.missed_commands"),
        (
            "suite = \"typical\"\ndropped_frames = -0.1",
            "sensors.dropped_frames",
        ),
        (
            "suite = \"typical\"\ndropped_readings = 2",
            "sensors.dropped_readings",
        ),
        // Drops and the forecast's knowledge act on the sensed loop only.
        ("dropped_frames = 0.1", "sensors.dropped_frames"),
        ("known_latency = false", "sensors.known_latency"),
    ] {
        assert_eq!(build(extra).err().as_deref(), Some(key), "{extra}");
    }
}
