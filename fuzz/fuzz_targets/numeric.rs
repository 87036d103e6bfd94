//! The numeric API families (frames, statics, waves, swing hoist profiles, ode): for any input
//! floats and sizes every call returns a typed error or an `Ok` whose floats are all finite.
#![no_main]

use arbitrary::Arbitrary;
use libfuzzer_sys::fuzz_target;
use nalgebra::{SVector, Vector3};
use ttas::crane::CraneConfig;
use ttas::crane::{Crane, CraneGeometry, CraneGeometrySpec};
use ttas::frames::PointMotion;
use ttas::ode::{integrate, Dopri5, ExplicitRk, OdeSystem, Options, Tolerances};
use ttas::payload::Payload;
use ttas::ship::tabulated::node_count;
use ttas::ship::MAX_NODES;
use ttas::ship::{response_significant_amplitude, VesselMotion};
use ttas::ship::{ShipMotionSource, SineAxis, SineExcitation};
use ttas::statics::{allocate, LineGeometry, Planar, PlanarSpec, Preference, StaticsProblem, TensionBounds};
use ttas::swing::HoistProfile;
use ttas::tagline::taglines;
use ttas::waves::{
    discretise, wavenumber, CosTwoS, DepthFunction, Discretisation, Dof, Jonswap, Normalisation,
    OchiHubble, OchiHubbleSpec, ParametricVessel, PiersonMoskowitz, ResponseModel, SeaOptions, SpectralMoments,
    Spreading, Tma, Torsethaugen, WaveSpectrum, MAX_COMPONENTS,
};
use ttas::{lit, to_f64, Scalar};

#[derive(Debug, Arbitrary)]
struct Input {
    family: u8,
    flags: u8,
    s: [f64; 12],
    n: [u64; 2],
}

fn fin<T: Scalar>(x: T) -> bool {
    to_f64(x).is_finite()
}
fn vfin<T: Scalar>(v: &Vector3<T>) -> bool {
    v.iter().all(|x| fin(*x))
}
/// Finite and at most 1e30 in magnitude: where infallible evaluators promise finite output.
fn moderate(x: f64) -> bool {
    x.is_finite() && x.abs() <= 1e30
}

struct Oscillator;
impl<T: Scalar> OdeSystem<T, 2> for Oscillator {
    type Error = core::convert::Infallible;
    fn rhs(&self, _t: T, y: &SVector<T, 2>, d: &mut SVector<T, 2>) -> Result<(), Self::Error> {
        *d = SVector::<T, 2>::new(y[1], -y[0]);
        Ok(())
    }
}

fn spectrum_ok<T: Scalar, S: WaveSpectrum<T>>(sp: &S, w: T) {
    if fin(w) {
        let d = sp.density(w);
        assert!(fin(d) && to_f64(d) >= 0.0, "density({w:?})");
    }
    let m = SpectralMoments::of(sp, lit::<T>(10.0));
    assert!(fin(m.m0) && fin(m.m2) && fin(m.m4), "moments");
}

fn waves<T: Scalar>(i: &Input, s: &[T; 12]) {
    let norm = if i.flags & 1 == 0 {
        Normalisation::Exact
    } else {
        Normalisation::Dnv
    };
    if let Ok(k) = wavenumber(s[0], s[1], s[2]) {
        assert!(fin(k) && to_f64(k) >= 0.0, "wavenumber");
    }
    match i.flags % 5 {
        0 => {
            if let Ok(sp) = PiersonMoskowitz::new(s[3], s[4]) {
                spectrum_ok(&sp, s[5]);
            }
        }
        1 => {
            if let Ok(sp) = Jonswap::new(s[3], s[4], s[5], norm) {
                assert!(fin(sp.normalisation_factor()));
                spectrum_ok(&sp, s[6]);
            }
        }
        2 => {
            let df = if i.flags & 2 == 0 {
                DepthFunction::Exact
            } else {
                DepthFunction::ThompsonVincent
            };
            if let Ok(sp) = Tma::new(s[3], s[4], s[5], s[6], df, norm) {
                assert!(fin(sp.normalisation_factor()));
                spectrum_ok(&sp, s[7]);
            }
        }
        3 => {
            if let Ok(sp) = OchiHubble::new(OchiHubbleSpec { hs1: s[3], wp1: s[4], lambda1: s[5], hs2: s[6], wp2: s[7], lambda2: s[8] }) {
                spectrum_ok(&sp, s[9]);
            }
        }
        _ => {
            if let Ok(sp) = Torsethaugen::new(s[3], s[4], norm) {
                assert!(sp.normalisation_factors().iter().all(|a| fin(*a)));
                spectrum_ok(&sp, s[5]);
            }
        }
    }
    if let Ok(sp) = CosTwoS::new(s[6], s[7]) {
        if fin(s[8]) {
            assert!(fin(sp.density(s[8])));
        }
    }
    // Synthesis at any size: huge sizes must be refused before allocation.
    let spectrum = Jonswap::new(lit::<T>(2.5), lit(8.0), lit(3.3), Normalisation::Dnv).unwrap();
    let mut o = SeaOptions::long_crested(s[9], i.n[1]);
    o.depth = s[10];
    o.directions = (i.n[1] as usize).max(1);
    let n = i.n[0] as usize;
    // Keep one execution cheap: sizes up to 2048 are built, larger ones only checked.
    let built = n.checked_mul(o.directions).is_some_and(|p| p <= 2048);
    if built
        || n.checked_mul(o.directions)
            .is_none_or(|p| p > MAX_COMPONENTS)
    {
        let d = Discretisation::EqualDeltaOmega {
            n,
            omega_min: i.s[11].abs() % 3.0,
            omega_max: i.s[0],
            jitter: i.flags & 4 != 0,
        };
        if let Ok(sea) = discretise(&spectrum, d, &o) {
            assert!(built && sea.components().len() <= MAX_COMPONENTS);
            assert!(sea
                .components()
                .iter()
                .all(|c| fin(c.amplitude) && fin(c.wavenumber) && fin(c.omega)));
            if let Ok(v) = ParametricVessel::new(s[1], s[2], s[3], s[4]) {
                if let Ok(m) = VesselMotion::new(&sea, &v, Vector3::new(s[5], s[6], s[7])) {
                    if moderate(i.s[8]) {
                        let mo = m.ship_motion(s[8]);
                        assert!(
                            vfin(&mo.angle) && vfin(&mo.angle_acc) && mo.translation.is_finite()
                        );
                    }
                }
            }
        }
    }
    if let Ok(v) = ParametricVessel::new(s[0], s[1], s[2], s[3]) {
        let (lo, hi) = v.frequency_range();
        assert!(fin(lo) && fin(hi));
        if let Ok(h) = v.response(s[4], s[5]) {
            assert!(h.iter().all(|c| fin(c.re) && fin(c.im)));
        }
        if let Ok(a) = response_significant_amplitude(&spectrum, &v, Dof::Pitch, s[6], s[7], s[8]) {
            assert!(fin(a));
        }
    }
    if let Ok(m) = VesselMotion::regular_paper(s[0], s[1], s[2]) {
        assert!(m.ship_motion(s[3]).validate().is_ok() || !moderate(i.s[3]));
    }
    if let Ok(n) = node_count(s[0], s[1], s[2]) {
        assert!((2..=MAX_NODES).contains(&n));
    }
}

fn frames_and_taglines<T: Scalar>(s: &[T; 12]) {
    let axis = |a: T, w: T, p: T| SineAxis {
        amplitude: a,
        omega: w,
        phase: p,
    };
    if let Ok(e) = SineExcitation::per_axis(axis(s[0], s[2], s[4]), axis(s[1], s[3], s[5])) {
        if fin(s[6]) {
            let m = e.ship_motion(s[6]);
            assert!(vfin(&m.angle) && vfin(&m.angle_rate) && vfin(&m.angle_acc));
        }
    }
    if let Ok(e) = SineExcitation::new(s[0], s[1], s[2]) {
        if moderate(to_f64(s[3])) {
            let m = e.ship_motion(s[3]);
            assert!(vfin(&m.angle) && vfin(&m.angle_rate) && vfin(&m.angle_acc));
        }
    }
    let g = CraneGeometry::new(CraneGeometrySpec { l_o2d: s[0], l_oe: s[1], l_ef: s[2], l_oh: s[3], l_hm: s[4], l_mn: s[5], beta1: s[6], beta2: s[7], base_offset: Vector3::new(s[8], s[9], s[10]) })
    .unwrap_or(CraneGeometry::paper());
    if let Ok(cfg) = CraneConfig::new(s[9], s[10]) {
        let crane = Crane::paper().with_geometry(g);
        let ship = SineExcitation::<T>::paper_condition(1)
            .unwrap()
            .ship_motion(s[11]);
        let k = crane.with_config(cfg).kinematics(&ship);
        let payload = PointMotion::at_rest(k.jib_head.position - Vector3::z() * s[0]);
        if let Ok(lines) = taglines(&k.exits, &payload) {
            for l in lines {
                assert!(fin(l.length) && fin(l.rate) && fin(l.acceleration) && vfin(&l.direction));
            }
        }
    }
}

fn statics<T: Scalar>(s: &[T; 12]) {
    let load = Payload::new(s[0], s[1])
        .and_then(|p| p.with_external_force(Vector3::new(s[2], s[3], s[4])));
    if let Ok(l) = &load {
        assert!(fin(l.weight()) && vfin(&l.demand()));
    }
    let jib = Vector3::new(s[5], s[6], s[7]);
    let exits = [
        Vector3::new(s[8], s[9], s[10]),
        Vector3::new(s[11], s[0], s[1]),
        Vector3::new(s[2], s[3], s[4]),
    ];
    if let Ok(g) = LineGeometry::from_points(&jib, &Vector3::zeros(), &exits, lit(1e6)) {
        assert!(fin(g.condition()) && g.inverse().iter().all(|x| fin(*x)));
        let bounds = TensionBounds::uniform(lit::<T>(5.0), lit(150.0), T::zero()).unwrap();
        let p = StaticsProblem::new(g, load.unwrap_or(Payload::paper()), bounds);
        let fam = p.family();
        assert!(vfin(&fam.offset) && vfin(&fam.slope));
        if let Some((h, m)) = p.best_margin() {
            assert!(fin(h) && fin(m));
        }
        for pref in [
            Preference::Wanted,
            Preference::MaxMargin,
            Preference::HoistTension(s[6]),
        ] {
            if let Ok(a) = allocate(&p, &Vector3::new(s[9], s[10], s[11]), pref) {
                assert!(vfin(&a.tensions) && fin(a.hoist) && fin(a.margin) && fin(a.along));
            }
        }
    }
    if let Ok(pl) = Planar::new(PlanarSpec { i1x: s[0], i1z: s[1], i2x: s[2], i2z: s[3], weight: s[4] }) {
        assert!(fin(pl.coefficient()) && pl.t1_max().is_none_or(|x| fin(x)));
    }
}

fn hoist_and_ode<T: Scalar>(s: &[T; 12], n: [u64; 2]) {
    for h in [
        HoistProfile::constant(s[0]),
        HoistProfile::linear(s[1], s[2]),
        HoistProfile::smooth(s[3], s[4], s[5], s[6]),
    ]
    .into_iter()
    .flatten()
    {
        if moderate(to_f64(s[7])) {
            assert!(h.at(s[7]).iter().all(|x| fin(*x)), "{h:?}");
        }
    }
    if let Ok(tol) = Tolerances::new(s[0], s[1]) {
        let mut st = Dopri5::<T, 2>::new(tol);
        let opts = Options::new()
            .with_max_steps((n[0] % 5000).max(1))
            .and_then(|o| o.with_max_samples((n[1] % 5000).max(1)))
            .and_then(|o| o.with_sample_period(s[2], s[3]))
            .unwrap_or_default();
        let mut y = SVector::<T, 2>::new(s[4], s[5]);
        let mut count = 0_u64;
        let mut obs = |_t: T, y: &SVector<T, 2>| {
            count += 1;
            assert!(y.iter().all(|x| fin(*x)));
        };
        if let Ok(out) = integrate(
            &mut st,
            &Oscillator,
            s[6],
            &mut y,
            s[7],
            &opts,
            &mut obs,
            &(),
        ) {
            assert!(fin(out.t) && y.iter().all(|x| fin(*x)));
        }
        assert!(
            count <= opts.max_samples() + 1 || opts.max_samples() == ttas::ode::DEFAULT_MAX_SAMPLES
        );
    }
    if let Ok(mut rk) = ExplicitRk::<T, 2, 4>::rk4(s[8]) {
        let opts = Options::new().with_max_steps(1000).unwrap();
        let mut y = SVector::<T, 2>::new(s[4], s[5]);
        if let Ok(out) = integrate(
            &mut rk,
            &Oscillator,
            s[9],
            &mut y,
            s[10],
            &opts,
            &mut (),
            &(),
        ) {
            assert!(fin(out.t) && y.iter().all(|x| fin(*x)));
        }
    }
}

fn run<T: Scalar>(i: &Input) {
    let s: [T; 12] = i.s.map(lit);
    match i.family % 4 {
        0 => waves(i, &s),
        1 => frames_and_taglines(&s),
        2 => statics(&s),
        _ => hoist_and_ode(&s, i.n),
    }
}

fuzz_target!(|i: Input| {
    run::<f64>(&i);
    run::<f32>(&i);
});
