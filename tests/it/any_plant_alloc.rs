//! Stepping either payload model through `AnyPlant` allocates nothing (counted per thread by
//! the binary's allocator, `common::counting_alloc`). The plant is built
//! from a plant description, so the test needs the `serde` feature (as `spec.rs`).
#![cfg(feature = "serde")]

use ttas::spec::{
    ConstantHoist, ControllerSpec, HoistSpec, NoKeys, PayloadKind, PlantSpec, ShipSpec,
    SimulationSpec, SineSpec,
};

use crate::common::counting_alloc;

fn allocations(f: impl FnOnce()) -> usize {
    let before = counting_alloc::count();
    f();
    counting_alloc::count() - before
}

#[test]
fn stepping_either_payload_model_allocates_nothing() {
    assert!(allocations(|| drop(std::hint::black_box(vec![1_u8; 16]))) >= 1);
    for rigid in [false, true] {
        let mut spec = PlantSpec::new(
            SimulationSpec::new(2.0),
            HoistSpec::Constant(ConstantHoist { length: 1.2 }),
            ShipSpec::Sine(SineSpec {
                condition: Some(1),
                ..SineSpec::default()
            }),
            ControllerSpec::None(NoKeys {}),
        );
        if rigid {
            spec.payload.model = PayloadKind::Rigid;
            spec.payload.rigid.box_sides = Some([1.2, 0.4, 0.4]);
            spec.payload.rigid.hook = Some([0.0, 0.0, 0.3]);
            spec.payload.rigid.attachments =
                Some([[0.6, 0.0, 0.0], [-0.6, 0.0, 0.0], [0.0, 0.2, 0.0]]);
        }
        let mut plant = spec.build_in_memory().unwrap().plant().unwrap();
        plant.step([20.0; 3]).unwrap(); // warm-up outside the counted region
        let mut sum = 0.0;
        let n = allocations(|| {
            for _ in 0..50 {
                let m = plant.measurement();
                plant.step([20.0 + m.hoist[0], 20.0, 20.0]).unwrap();
                sum += plant.sample().swing[0] + plant.state()[0];
                if let Some(p) = plant.pose() {
                    sum += p.yaw();
                }
            }
        });
        assert_eq!(n, 0, "rigid: {rigid}");
        assert!(sum.is_finite());
        assert_eq!(plant.steps(), 51);
    }
}
