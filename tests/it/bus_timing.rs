//! The `[sensors]` keys of the bus's timing build the `BusTiming` and latency they describe,
//! and a refused value names its key.

#![cfg(feature = "serde")]

use ttas::simulation::BusTiming;
use ttas::spec::PlantSpec;

const BASE: &str = "[simulation]\nduration = 1.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
    [ship]\nkind = \"sine\"\ncondition = 1\n[controller]\nkind = \"tracking\"\n[sensors]\n";

fn build(extra: &str) -> Result<ttas::spec::Built, String> {
    let spec: PlantSpec = toml::from_str(&format!("{BASE}{extra}")).unwrap();
    spec.build_in_memory().map_err(|e| e.key().to_string())
}

#[test]
fn bus_keys_build_and_name_the_key() {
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
