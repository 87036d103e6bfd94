//! The named-field constructors: every value given by name comes back by name
//! (`new(spec).spec() == spec`), the presets are the spec presets, and a bad field is named.

use nalgebra::Vector3;
use proptest::prelude::*;
use ttas::crane::{CraneGeometry, CraneGeometrySpec};
use ttas::statics::{Planar, PlanarSpec};
use ttas::waves::{OchiHubble, OchiHubbleSpec};
use ttas::ParamError;

fn field(e: ParamError) -> &'static str {
    match e {
        ParamError::NotFinite { field, .. }
        | ParamError::NotPositive { field, .. }
        | ParamError::Negative { field, .. }
        | ParamError::OutOfRange { field, .. }
        | ParamError::Inconsistent { field, .. } => field,
        _ => "other",
    }
}

#[test]
fn presets_and_field_names() {
    assert_eq!(
        CraneGeometry::new(CraneGeometrySpec::<f64>::paper()).unwrap(),
        CraneGeometry::paper()
    );
    let p = CraneGeometrySpec::<f64>::paper();
    for (spec, name) in [
        (CraneGeometrySpec { l_oe: -1.0, ..p }, "l_oe"),
        (
            CraneGeometrySpec {
                l_hm: f64::NAN,
                ..p
            },
            "l_hm",
        ),
        (CraneGeometrySpec { beta1: 2.0, ..p }, "beta1"),
        (
            CraneGeometrySpec {
                base_offset: Vector3::new(0.0, f64::INFINITY, 0.0),
                ..p
            },
            "base_offset.y",
        ),
    ] {
        assert_eq!(field(CraneGeometry::new(spec).unwrap_err()), name);
    }
    let ok = PlanarSpec {
        i1x: 0.6,
        i1z: 0.8,
        i2x: -0.6,
        i2z: 0.8,
        weight: 100.0,
    };
    assert_eq!(
        field(Planar::new(PlanarSpec { i1z: 1.5, ..ok }).unwrap_err()),
        "i1z"
    );
    assert_eq!(
        field(Planar::new(PlanarSpec { weight: 0.0, ..ok }).unwrap_err()),
        "weight"
    );
    assert_eq!(
        Planar::new(Planar::<f64>::paper().spec()).unwrap(),
        Planar::paper()
    );
    let oh = OchiHubbleSpec {
        hs1: 2.0,
        wp1: 0.6,
        lambda1: 3.0,
        hs2: 1.0,
        wp2: 1.2,
        lambda2: 2.0,
    };
    assert_eq!(
        field(OchiHubble::new(OchiHubbleSpec { wp2: 0.0, ..oh }).unwrap_err()),
        "wp2"
    );
    assert_eq!(
        field(
            OchiHubble::new(OchiHubbleSpec {
                lambda1: 31.0,
                ..oh
            })
            .unwrap_err()
        ),
        "lambda1"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn crane_spec_round_trips(l_o2d in 0.1..3.0f64, l_oe in 0.1..3.0f64, l_ef in 0.0..1.0f64,
                              l_oh in 0.1..1.0f64, l_hm in 0.0..0.5f64, l_mn in 0.0..1.0f64,
                              beta1 in -1.5..1.5f64, beta2 in -1.5..1.5f64,
                              x in -5.0..5.0f64, z in -5.0..5.0f64) {
        let spec = CraneGeometrySpec {
            l_o2d, l_oe, l_ef, l_oh, l_hm, l_mn, beta1, beta2,
            base_offset: Vector3::new(x, 0.0, z),
        };
        let g = CraneGeometry::new(spec).unwrap();
        prop_assert_eq!(g.spec(), spec);
        prop_assert_eq!((g.l_o2d(), g.l_oe(), g.l_ef(), g.l_oh()), (l_o2d, l_oe, l_ef, l_oh));
        prop_assert_eq!((g.l_hm(), g.l_mn(), g.beta1(), g.beta2()), (l_hm, l_mn, beta1, beta2));
    }

    #[test]
    fn planar_and_ochi_hubble_specs_round_trip(i1x in -1.0..1.0f64, i1z in -1.0..1.0f64,
                                               i2x in 0.01..1.0f64, i2z in -1.0..1.0f64,
                                               weight in 1.0..1e4f64,
                                               hs1 in 0.1..10.0f64, wp1 in 0.2..3.0f64,
                                               l1 in 0.5..10.0f64, hs2 in 0.0..10.0f64,
                                               wp2 in 0.2..3.0f64, l2 in 0.5..10.0f64) {
        let p = PlanarSpec { i1x, i1z, i2x, i2z, weight };
        prop_assert_eq!(Planar::new(p).unwrap().spec(), p);
        let o = OchiHubbleSpec { hs1, wp1, lambda1: l1, hs2, wp2, lambda2: l2 };
        let s = OchiHubble::new(o).unwrap();
        prop_assert_eq!(s.spec(), o);
        prop_assert_eq!((s.hs_peaks(), s.wp_peaks(), s.lambdas()), ([hs1, hs2], [wp1, wp2], [l1, l2]));
    }
}
