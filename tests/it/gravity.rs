//! Gravity as a parameter of the sea-state models: `with_gravity(G_STANDARD)` is the default
//! bit for bit, and another `g` enters where the model's equations put it (the dispersion
//! relation of TMA's depth function, the steepness of Torsethaugen's γ, the wave slope of the
//! parametric vessel, the wavenumbers of a synthesised sea).

use ttas::waves::*;

#[test]
fn standard_gravity_is_the_default() {
    let tma = Tma::new(
        2.0_f64,
        9.0,
        3.3,
        10.0,
        DepthFunction::Exact,
        Normalisation::Exact,
    )
    .unwrap();
    assert_eq!(tma.with_gravity(G_STANDARD).unwrap(), tma);
    assert_eq!(tma.g(), G_STANDARD);
    let tor = Torsethaugen::new(3.0_f64, 7.0, Normalisation::Dnv).unwrap();
    assert_eq!(tor.with_gravity(G_STANDARD).unwrap(), tor);
    let v = ParametricVessel::new(6.96_f64, 0.05, 5.67, 0.1).unwrap();
    assert_eq!(v.with_gravity(G_STANDARD).unwrap(), v);
    assert_eq!(SeaOptions::<f64>::long_crested(0.0, 1).g, G_STANDARD);
}

#[test]
fn tma_depth_function_uses_its_gravity() {
    let (h, g) = (8.0_f64, 9.8);
    let tma = Tma::new(2.0, 9.0, 3.3, h, DepthFunction::Exact, Normalisation::Dnv)
        .unwrap()
        .with_gravity(g)
        .unwrap();
    for w in [0.3, 0.7, 1.5] {
        let kh = wavenumber(w, h, g).unwrap() * h;
        let want = kh.tanh().powi(2) / (1.0 + 2.0 * kh / (2.0 * kh).sinh());
        // the same formula in another order: a few ulps
        assert!((tma.phi(w) - want).abs() < 1e-14, "{w}");
    }
    let tv = Tma::new(
        2.0,
        9.0,
        3.3,
        h,
        DepthFunction::ThompsonVincent,
        Normalisation::Dnv,
    )
    .unwrap()
    .with_gravity(g)
    .unwrap();
    let wh = 0.3 * (h / g).sqrt();
    assert!((tv.phi(0.3) - 0.5 * wh * wh).abs() < 1e-15);
    assert!(tma.with_gravity(0.0).is_err() && tma.with_gravity(f64::NAN).is_err());
}

#[test]
fn torsethaugen_steepness_uses_its_gravity() {
    // Wind dominated (Tp = 6 s < Tpf = 6.6·3^(1/3) = 9.5 s): γ = 35 (2π H1/(g Tp²))^0.857.
    let (hs, tp, g) = (3.0_f64, 6.0, 9.8);
    let s = Torsethaugen::new(hs, tp, Normalisation::Dnv)
        .unwrap()
        .with_gravity(g)
        .unwrap();
    let (h1, tp1, gamma) = s.primary();
    assert_eq!(tp1, tp);
    let want = 35.0 * (2.0 * std::f64::consts::PI * h1 / (g * tp * tp)).powf(0.857);
    assert!(
        (gamma - want.max(1.0)).abs() < 1e-12 * want,
        "{gamma} vs {want}"
    );
    assert!(s.with_gravity(-1.0).is_err());
}

#[test]
fn sea_wavenumbers_use_the_options_gravity() {
    let s = Jonswap::new(2.5_f64, 8.0, 3.3, Normalisation::Exact).unwrap();
    let d = Discretisation::EqualDeltaOmega {
        n: 20,
        omega_min: 0.3,
        omega_max: 2.0,
        jitter: false,
    };
    let mut o = SeaOptions::long_crested(0.0, 7);
    o.g = 9.8;
    let sea = discretise(&s, d, &o).unwrap();
    for c in sea.components() {
        assert!((c.wavenumber - c.omega * c.omega / 9.8).abs() < 1e-15 * c.wavenumber);
    }
    o.g = 0.0;
    assert!(discretise(&s, d, &o).is_err());
}
