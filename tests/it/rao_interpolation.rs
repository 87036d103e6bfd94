//! RAO interpolation across the sample barge's roll resonance, against a table refined there.
//!
//! # The refined reference
//! The sample table's two damping cases differ only by a linear roll damping `B44_ext` added
//! to the (4, 4) entry of the coupled 6×6 motion equation `G X = F` (`data/README.md`:
//! `B44_ext = 1.019e7 N·m·s/rad`). A rank-one update of `G` changes the roll response exactly
//! as (Sherman–Morrison, Capytaine's `e^{−iωt}` convention, `δ = −iω B44_ext`)
//!
//! ```text
//! X5(ω) = Xp(ω) / (1 + δ g(ω)),     g = (G_p⁻¹)₄₄  (the coupled roll compliance)
//! ```
//!
//! so the two columns give at each node `g = (Xp/X5 − 1)/δ` and with it `D = 1/g` and
//! `F = Xp D`: `X5 = F / (D + δ)`. `D` (≈ `C44 − ω²(I44 + A44) − iω B44_rad`) and `F` (the
//! effective roll excitation) have no resonance; natural cubic splines through the 37 nodes
//! give them between the nodes, and `F/(D + δ)` then puts the resonance back exactly. The
//! reduction is checked against the data's stated model (the same `D` from two headings, its
//! zero at the stated roll natural frequency, its radiation damping ratio) before use.

use nalgebra::Complex;
use ttas::ship::response_significant_amplitude;
use ttas::waves::{
    Dof, Jonswap, Normalisation, RaoFormat, RaoInterpolation, RaoTable, ResponseModel, Symmetry,
};

const SAMPLE: &str = include_str!("../../data/raos_barge80.csv");
/// `B44_ext` of the `roll_5pct_critical` case \[N·m·s/rad\] (data/README.md).
const B44_EXT: f64 = 1.019e7;

type C = Complex<f64>;

/// `(ω, roll)` of one damping case at one heading, in Capytaine's convention
/// `X = |X| e^{+iε}` \[rad/m\].
fn roll_column(heading_deg: f64, case: &str) -> Vec<(f64, C)> {
    SAMPLE
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let h: f64 = f[1].parse().unwrap();
            (f[2] == "roll" && f[6] == case && h == heading_deg).then(|| {
                let w: f64 = f[0].parse().unwrap();
                let amp = f[3].parse::<f64>().unwrap().to_radians();
                let eps: f64 = f[5].parse().unwrap();
                (w, C::from_polar(amp, eps))
            })
        })
        .collect()
}

/// Natural cubic spline through `(x, y)` (x ascending), evaluated at `t`.
fn spline(x: &[f64], y: &[f64], t: f64) -> f64 {
    let n = x.len();
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    // second derivatives m (m0 = m_{n-1} = 0) by the Thomas algorithm
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    let mut m = vec![0.0; n];
    for i in 1..n - 1 {
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
    }
    for i in 2..n - 1 {
        let k = h[i - 1] / diag[i - 1];
        diag[i] -= k * h[i - 1];
        rhs[i] -= k * rhs[i - 1];
    }
    for i in (1..n - 1).rev() {
        m[i] = (rhs[i] - h[i] * m[i + 1]) / diag[i];
    }
    let i = x.partition_point(|xi| *xi <= t).clamp(1, n - 1) - 1;
    let (a, b) = (x[i + 1] - t, t - x[i]);
    (m[i] * a.powi(3) + m[i + 1] * b.powi(3)) / (6.0 * h[i])
        + (y[i] / h[i] - m[i] * h[i] / 6.0) * a
        + (y[i + 1] / h[i] - m[i + 1] * h[i] / 6.0) * b
}

/// The effective roll stiffness `D(ω)` and excitation `F(ω)` at the nodes of one heading.
fn reduction(heading_deg: f64) -> (Vec<f64>, Vec<C>, Vec<C>) {
    let damped = roll_column(heading_deg, "roll_5pct_critical");
    let potential = roll_column(heading_deg, "potential_only");
    assert_eq!(damped.len(), 37);
    let mut omegas = Vec::new();
    let (mut d, mut f) = (Vec::new(), Vec::new());
    for ((w, x5), (w2, xp)) in damped.into_iter().zip(potential) {
        assert_eq!(w, w2);
        let delta = C::new(0.0, -w * B44_EXT);
        let g = (xp / x5 - 1.0) / delta;
        omegas.push(w);
        d.push(g.inv());
        f.push(xp / g);
    }
    (omegas, d, f)
}

/// The refined roll RAO `F/(D + δ)` at `w`, in the crate's convention (conjugate) [rad/m].
fn refined_roll(omegas: &[f64], d: &[C], f: &[C], w: f64) -> C {
    let part = |v: &[C], im: bool| -> Vec<f64> {
        v.iter().map(|z| if im { z.im } else { z.re }).collect()
    };
    let (dr, di, fr, fi) = (part(d, false), part(d, true), part(f, false), part(f, true));
    let dd = C::new(spline(omegas, &dr, w), spline(omegas, &di, w));
    let ff = C::new(spline(omegas, &fr, w), spline(omegas, &fi, w));
    (ff / (dd + C::new(0.0, -w * B44_EXT))).conj()
}

/// A one-heading table with the refined roll at `step` rad/s over the sample's band (the
/// other DOFs zero), written as CSV and read by the loader.
fn refined_table(heading_deg: f64, step: f64) -> RaoTable<f64> {
    let (omegas, d, f) = reduction(heading_deg);
    let mut csv = String::from("omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad\n");
    let n = ((2.0 - 0.2) / step).round() as usize;
    for i in 0..=n {
        let w = 0.2 + (2.0 - 0.2) * i as f64 / n as f64;
        let h = refined_roll(&omegas, &d, &f, w);
        for dof in Dof::ALL {
            let (amp, phase) = if dof == Dof::Roll {
                (h.norm(), -h.arg())
            } else {
                (0.0, 0.0)
            };
            let unit = if dof.is_rotation() { "rad/m" } else { "m/m" };
            csv.push_str(&format!(
                "{w:.17},{heading_deg},{},{amp:.17e},{unit},{phase:.17}\n",
                dof.name()
            ));
        }
    }
    let format = RaoFormat {
        damping_case: None,
        symmetry: Symmetry::None,
        ..RaoFormat::sample()
    };
    RaoTable::from_csv_str(&csv, &format).unwrap()
}

/// The reduction agrees with the data's stated model: one `D` whatever the heading (it is a
/// property of the hull), `Re D ≈ C44 − ω²(I44 + A44)` with the stated `C44 = 9.170e7 N·m/rad`,
/// zero at the stated roll natural frequency 0.903 rad/s with `I44 + A44 = 1.30 I44`
/// (`I44 = 8.679e7 kg·m²`); and the refined RAO reproduces the nodes.
#[test]
fn reduction_matches_the_stated_model() {
    let (omegas, d90, f90) = reduction(90.0);
    let (_, d135, _) = reduction(135.0);
    for (a, b) in d90.iter().zip(&d135) {
        // 8-digit table values: the two headings' D agree to 1e-5 relative.
        assert!((a - b).norm() < 1e-5 * a.norm(), "{a} vs {b}");
    }
    // zero of Re D between two nodes, by linear interpolation (Re D is smooth: the
    // interpolation error is h²/8 |D''| / |D'| ≈ 3e-4 rad/s)
    let i = d90
        .windows(2)
        .position(|p| p[0].re > 0.0 && p[1].re <= 0.0)
        .unwrap();
    let wn = omegas[i] + (omegas[i + 1] - omegas[i]) * d90[i].re / (d90[i].re - d90[i + 1].re);
    // the stated 6.96 s is given to 3 digits: ±0.005 rad/s
    assert!((wn - 0.903).abs() < 0.005, "{wn}");
    // the inertia at resonance M = C44/ω_n² against the stated I44 (1 + A44/I44) = 1.30 I44,
    // and Re D at the lowest node against C44 − ω² M (A44 varies slowly): within 2 % (the
    // stated ratios have 2–3 digits)
    let m = 9.170e7 / (wn * wn);
    assert!((m / (1.30 * 8.679e7) - 1.0).abs() < 0.02, "{m}");
    let c44 = d90[0].re + 0.04 * m;
    assert!((c44 / 9.170e7 - 1.0).abs() < 0.02, "{c44}");
    let k = omegas.iter().position(|w| (w - 0.9).abs() < 1e-9).unwrap();
    let zeta = -d90[k].im / 0.9 / (2.0 * (9.170e7 * m).sqrt());
    eprintln!(
        "reduction: ω_n = {wn:.4} rad/s, C44 = {c44:.4e} N·m/rad, M = {m:.4e} kg·m², coupled \
         radiation roll damping at 0.90 rad/s {:.2} % of critical",
        zeta * 100.0
    );
    // the refined RAO through the nodes is the shipped one (to the 8 digits of the file)
    let coarse = RaoTable::<f64>::sample_barge().unwrap();
    for &w in &omegas {
        let want = coarse.response(w, 90f64.to_radians()).unwrap()[Dof::Roll.index()];
        let got = refined_roll(&omegas, &d90, &f90, w);
        assert!(
            (got - want).norm() < 1e-6 * want.norm().max(1e-3),
            "{w}: {got} vs {want}"
        );
    }
}

/// JONSWAP Hs 2.5 m, Tp 8 s, γ 3.3 at 135° (and beam seas): the significant roll from the
/// 0.05 rad/s table, interpolated by modulus and phase, agrees with the refined table; the
/// complex interpolation comes out low.
#[test]
fn significant_roll_against_the_refined_table() {
    let s = Jonswap::new(2.5, 8.0, 3.3, Normalisation::Exact).unwrap();
    let polar = RaoTable::<f64>::sample_barge().unwrap();
    let complex = polar.clone().with_interpolation(RaoInterpolation::Complex);
    for heading_deg in [135.0, 90.0] {
        let b = f64::to_radians(heading_deg);
        let sig = |t: &RaoTable<f64>| {
            response_significant_amplitude(&s, t, Dof::Roll, b, 0.2, 2.0)
                .unwrap()
                .to_degrees()
        };
        let fine = refined_table(heading_deg, 0.001);
        let finer = refined_table(heading_deg, 0.0005);
        let (r_fine, r_finer) = (sig(&fine), sig(&finer));
        let (r_polar, r_complex) = (sig(&polar), sig(&complex));
        let fine_complex = sig(&fine.clone().with_interpolation(RaoInterpolation::Complex));
        eprintln!(
            "heading {heading_deg}: refined {r_fine:.5} deg (0.0005: {r_finer:.5}, complex on \
             refined {fine_complex:.5}); coarse modulus-phase {r_polar:.5} ({:+.3} %), coarse \
             complex {r_complex:.5} ({:+.3} %)",
            100.0 * (r_polar / r_fine - 1.0),
            100.0 * (r_complex / r_fine - 1.0)
        );
        // The refined reference has converged: halving its step moves it by < 1e-4 (measured
        // 3e-6), and on it the two interpolations agree to 1e-4 (the phase turns by < 0.1 rad
        // per 0.001 rad/s node).
        assert!((r_fine / r_finer - 1.0).abs() < 1e-4);
        assert!((fine_complex / r_fine - 1.0).abs() < 1e-4);
        // On the 0.05 rad/s table the modulus chord under a peak whose half-width ζ ω_n ≈
        // 0.05 rad/s equals the node spacing truncates the peak: m0 low by < 1 % (the
        // modulus is concave there, so the chord is below it: never high); the complex chord
        // also cuts inside the circle between the nodes and comes out > 2.5 % low.
        let polar_err = r_polar / r_fine - 1.0;
        let complex_err = r_complex / r_fine - 1.0;
        assert!((-0.01..0.0).contains(&polar_err), "{polar_err}");
        assert!(complex_err < -0.025, "{complex_err}");
    }
}

/// A two-frequency, one-heading table with roll `(m0, ε0)` at 0.5 rad/s and `(m1, ε1)` at
/// 0.6 rad/s (rad/m, phase lag); the other DOFs zero.
fn two_nodes(m: [f64; 2], eps: [f64; 2]) -> RaoTable<f64> {
    let mut csv = String::from("omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad\n");
    for (i, w) in [0.5, 0.6].into_iter().enumerate() {
        for dof in Dof::ALL {
            let (a, p) = if dof == Dof::Roll {
                (m[i], eps[i])
            } else {
                (0.0, 0.0)
            };
            let unit = if dof.is_rotation() { "rad/m" } else { "m/m" };
            csv.push_str(&format!("{w},90,{},{a:.17e},{unit},{p:.17}\n", dof.name()));
        }
    }
    let format = RaoFormat {
        damping_case: None,
        symmetry: Symmetry::None,
        ..RaoFormat::sample()
    };
    RaoTable::from_csv_str(&csv, &format).unwrap()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

    /// Modulus–phase: the modulus is the chord of the node moduli, the phase turns along the
    /// shorter arc (at most π over the interval, linearly), and the nodes are reproduced;
    /// complex: the chord of the complex values, `(1 − f) H0 + f H1` exactly (the formula
    /// the table always used). Tolerances: 1e-12 relative, a few ulps of `hypot`, `atan2` and
    /// `sin_cos` on values of order 1.
    #[test]
    fn interpolation_forms(m0 in 0.0f64..2.0, m1 in 0.0f64..2.0, e0 in -3.1f64..3.1,
                           e1 in -3.1f64..3.1, f in 0.0f64..=1.0) {
        let polar = two_nodes([m0, m1], [e0, e1]);
        let complex = polar.clone().with_interpolation(RaoInterpolation::Complex);
        let beam = 90f64.to_radians();
        let w = 0.5 + 0.1 * f;
        let at = |t: &RaoTable<f64>, w: f64| t.response(w, beam).unwrap()[Dof::Roll.index()];
        let h = at(&polar, w);
        // the loader's own weight (the grid step in f64 is not exactly 0.1)
        let fw = (w - 0.5) / (0.6 - 0.5);
        let m = m0 * (1.0 - fw) + m1 * fw;
        proptest::prop_assert!((h.norm() - m).abs() <= 1e-12 * (1.0 + m));
        if m0 > 1e-6 && m1 > 1e-6 && m > 1e-6 {
            let wrap = |d: f64| d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
            let turned = wrap(-h.arg() - e0);
            let arc = wrap(e1 - e0);
            proptest::prop_assert!((turned - fw * arc).abs() <= 1e-9, "{turned} vs {}", fw * arc);
        }
        for (node, (mm, ee)) in [(0.5, (m0, e0)), (0.6, (m1, e1))] {
            let want = C::from_polar(mm, -ee);
            proptest::prop_assert!((at(&polar, node) - want).norm() <= 1e-12 * (1.0 + mm));
        }
        let (h0, h1) = (at(&complex, 0.5), at(&complex, 0.6));
        let lo = h0 * (1.0 - fw) + h1 * fw;
        let want = lo * (1.0 - 0.0) + lo * 0.0;
        proptest::prop_assert_eq!(at(&complex, w), want);
    }
}
