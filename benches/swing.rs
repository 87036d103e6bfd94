//! Swing-dynamics benches: the RHS (three taglines), the tracking law's command, 60 s of the
//! paper's Condition 1 with RK4 at 1 ms and Dopri5 at rtol 1e-8, the same with the irregular sea
//! of 200 harmonics, and a hand-written flat-f64 RHS of the same physics as the floor to
//! compare against. Figures are logged in `docs/benchmarks.md`.
//!
//! Run: `cargo bench --bench swing -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use ttas::control::{
    AllocationSettings, LineDamper, Measurement, TensionLaw, Tracking, TrackingGains,
};
use ttas::crane::CraneConfig;
use ttas::crane::{Crane, PointId};
use ttas::estimation::EstimatorSettings;
use ttas::ode::{integrate, Dopri5, ExplicitRk, OdeSystem, Options, Tolerances};
use ttas::payload::Payload;
use ttas::sensors::SensorSuite;
use ttas::ship::{MotionNode, TabulatedMotion, VesselMotion};
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::{
    simulate, Actuators, ContinuousLaw, Integrator, LawEvaluation, Sample, Sensing, SimConfig,
};
use ttas::statics::TensionBounds;
use ttas::swing::{
    HoistProfile, SwingModel, SwingState, SwingSystem, SwingWithWinches, WinchParams, WinchState,
};

const TENSIONS: [f64; 3] = [20.0, 15.0, 12.0];

fn model<S: ShipMotionSource<f64>>(ship: S) -> SwingModel<f64, S> {
    SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        ship,
    )
}

fn condition1() -> SineExcitation<f64> {
    SineExcitation::paper_condition(1).unwrap()
}

/// The same physics written flat in f64 for the paper chain with θ2z = 0, a fixed crane,
/// constant hoist length and the Condition 1 sine law: the floor the generic code is compared
/// with. Written as a competent hand-coder would: the crane points precomputed in ship
/// coordinates (crane-frame point + base offset), `1/m` and the specific force `f_ext/m − g z0`
/// precomputed, the crate's inlined `sin_cos` (the fastest available; the platform's two calls
/// cost twice as much). It keeps the library RHS's contract — an error instead of a value for
/// |cos ψ| below 0.05, a tagline shorter than 1e-9 m, or a non-finite result — but none of its
/// generality (no yaw, ship translation, slew, luff rates, hoist profile, tension clamping).
struct Flat {
    /// Points D, F, N, S at θ2y = 45° in ship coordinates (base offset included).
    local: [[f64; 3]; 4],
    /// F − D, N − D, S − D in ship coordinates.
    offsets: [[f64; 3]; 3],
    ax: f64,
    ay: f64,
    w: f64,
    l: f64,
    inv_l: f64,
    inv_m: f64,
    specific_force: [f64; 3],
    tensions: [f64; 3],
}

impl Flat {
    fn new() -> Self {
        let g = *Crane::<f64>::paper().geometry();
        let luff = CraneConfig::<f64>::paper().luff();
        let base = g.base_offset();
        let p = |id| {
            let v = g.point(id).position(luff) + base;
            [v.x, v.y, v.z]
        };
        let s = condition1();
        let local = [p(PointId::D), p(PointId::F), p(PointId::N), p(PointId::S)];
        let offset = |k: usize| {
            [
                local[k][0] - local[0][0],
                local[k][1] - local[0][1],
                local[k][2] - local[0][2],
            ]
        };
        Self {
            local,
            offsets: [offset(1), offset(2), offset(3)],
            ax: s.amp_x(),
            ay: s.amp_y(),
            w: s.omega(),
            l: 1.2,
            inv_l: 1.0 / 1.2,
            inv_m: 1.0 / 25.0,
            specific_force: [0.0, 0.0, -9.8],
            tensions: TENSIONS,
        }
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64; 4]) -> Result<[f64; 4], ()> {
        self.rhs_impl::<false>(t, y)
    }

    /// The same with the damper law `T_i = clamp(30 + 200·L̇_i, 5, 150)` in the right-hand
    /// side: `L̇_i = e_i·(ω × R(Q_i − D) − (Ṗ − Ḋ))`, `Ṗ − Ḋ = l (e_θ θ̇ + e_ψ ψ̇)`.
    #[inline]
    fn rhs_damper(&self, t: f64, y: &[f64; 4]) -> Result<[f64; 4], ()> {
        self.rhs_impl::<true>(t, y)
    }

    #[inline(always)]
    fn rhs_impl<const DAMPER: bool>(&self, t: f64, y: &[f64; 4]) -> Result<[f64; 4], ()> {
        let (s, c) = ttas::trig::sin_cos(self.w * t);
        let w2 = self.w * self.w;
        let (a, ad, add) = (self.ax * s, self.ax * self.w * c, -self.ax * w2 * s);
        let (b, bd, bdd) = (self.ay * s, self.ay * self.w * c, -self.ay * w2 * s);
        let (sa, ca) = ttas::trig::sin_cos(a);
        let (sb, cb) = ttas::trig::sin_cos(b);
        // R = Ry(b) Rx(a), row-major.
        let r = [
            [cb, sb * sa, sb * ca],
            [0.0, ca, -sa],
            [-sb, cb * sa, cb * ca],
        ];
        // ω = ḃ y0 + ȧ Ry(b) x0; α = b̈ y0 + ä Ry x0 + ȧ ḃ (y0 × Ry x0).
        let ex = [cb, 0.0, -sb];
        let om = [ad * ex[0], bd, ad * ex[2]];
        let y_cross_ex = [-sb, 0.0, -cb];
        let al = [
            add * ex[0] + ad * bd * y_cross_ex[0],
            bdd,
            add * ex[2] + ad * bd * y_cross_ex[2],
        ];
        let cross = |u: [f64; 3], v: [f64; 3]| {
            [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ]
        };
        let rot = |v: [f64; 3]| {
            [
                r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
                r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
                r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
            ]
        };
        // Crane points relative to the rotation centre: R p (a fixed crane); the exits seen
        // from the jib head, R (Q_i − D), for the lines Q_i − P = R (Q_i − D) − l u.
        let d = rot(self.local[0]);
        let offsets = self.offsets.map(rot);
        let wd = cross(om, d);
        let d_vel = wd;
        let wwd = cross(om, wd);
        let ad_ = cross(al, d);
        let d_acc = [ad_[0] + wwd[0], ad_[1] + wwd[1], ad_[2] + wwd[2]];
        let (st, ct) = ttas::trig::sin_cos(y[0]);
        let (sp, cp) = ttas::trig::sin_cos(y[1]);
        if cp.abs() < 0.05 {
            return Err(()); // the library's singularity threshold
        }
        let u = [st * cp, -sp, -ct * cp];
        let et = [ct * cp, 0.0, st * cp];
        let ep = [-st * sp, -cp, ct * sp];
        let _ = d_vel;
        let lu = [self.l * u[0], self.l * u[1], self.l * u[2]];
        // Off the force path: 1/(l cos²ψ) depends on ψ only.
        let inv_l_cp2 = self.inv_l / (cp * cp);
        let mut f = [0.0; 3];
        for (k, o) in offsets.iter().enumerate() {
            let v = [o[0] - lu[0], o[1] - lu[1], o[2] - lu[2]];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let long_enough = n >= 1e-9; // the library's minimum line length; false for NaN
            if !long_enough {
                return Err(());
            }
            let tension = if DAMPER {
                // Exit velocity relative to D minus the payload's: ω × v_o − l (e_θ θ̇ + e_ψ ψ̇).
                let ov = cross(om, *o);
                let rel = [
                    ov[0] - self.l * (et[0] * y[2] + ep[0] * y[3]),
                    ov[1] - self.l * (et[1] * y[2] + ep[1] * y[3]),
                    ov[2] - self.l * (et[2] * y[2] + ep[2] * y[3]),
                ];
                let rate = (v[0] * rel[0] + v[1] * rel[1] + v[2] * rel[2]) / n;
                (30.0 + 200.0 * rate).clamp(5.0, 150.0)
            } else {
                self.tensions[k]
            };
            let tk = tension / n;
            f[0] += v[0] * tk;
            f[1] += v[1] * tk;
            f[2] += v[2] * tk;
        }
        // The constant specific force f_ext/m − g z0 (f_ext = 0 here, a parameter as in the
        // library).
        let c = self.specific_force;
        let acc = [
            f[0] * self.inv_m + (c[0] - d_acc[0]),
            f[1] * self.inv_m + (c[1] - d_acc[1]),
            f[2] * self.inv_m + (c[2] - d_acc[2]),
        ];
        let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        let theta_acc = dot(acc, et) * inv_l_cp2 + 2.0 * sp / cp * y[2] * y[3];
        let psi_acc = dot(acc, ep) * self.inv_l - sp * cp * y[2] * y[2];
        if !(theta_acc.is_finite() && psi_acc.is_finite()) {
            return Err(());
        }
        Ok([y[2], y[3], theta_acc, psi_acc])
    }
}

fn rhs(c: &mut Criterion) {
    let y4 = SwingState::new(0.05, -0.03, 0.1, 0.2);
    let sys4 = SwingSystem {
        model: model(condition1()),
        tensions: TENSIONS,
    };
    let mut d4 = SwingState::zeros();
    c.bench_function("swing rhs, 4 states, 3 taglines (f64)", |b| {
        b.iter(|| {
            sys4.rhs(black_box(1.3), black_box(&y4), &mut d4).unwrap();
            black_box(d4)
        })
    });
    let sys7 = SwingWithWinches {
        model: model(condition1()),
        winch: WinchParams::new(0.1, 1000.0).unwrap(),
        command: TENSIONS,
    };
    let mut y7 = WinchState::zeros();
    y7.fixed_rows_mut::<4>(0).copy_from(&y4);
    y7[4] = 18.0;
    y7[5] = 14.0;
    y7[6] = 13.0;
    let mut d7 = WinchState::zeros();
    c.bench_function("swing rhs, 7 states with winches (f64)", |b| {
        b.iter(|| {
            sys7.rhs(black_box(1.3), black_box(&y7), &mut d7).unwrap();
            black_box(d7)
        })
    });
    let flat = Flat::new();
    let yf = [y4[0], y4[1], y4[2], y4[3]];
    // The floor must compute the same thing (checked here so the bench cannot drift).
    let ref_d = flat.rhs(1.3, &yf).unwrap();
    sys4.rhs(1.3, &y4, &mut d4).unwrap();
    for k in 0..4 {
        assert!(
            (ref_d[k] - d4[k]).abs() < 1e-10,
            "floor differs: {ref_d:?} vs {d4:?}"
        );
    }
    c.bench_function("swing rhs, flat f64 floor", |b| {
        b.iter(|| black_box(flat.rhs(black_box(1.3), black_box(&yf))))
    });
    let m32 = SwingModel::new(
        Crane::<f32>::paper(),
        Payload::paper(),
        HoistProfile::constant(1.2).unwrap(),
        SineExcitation::<f32>::paper_condition(1).unwrap(),
    );
    let sys32 = SwingSystem {
        model: m32,
        tensions: [20.0f32, 15.0, 12.0],
    };
    let y32 = SwingState::<f32>::new(0.05, -0.03, 0.1, 0.2);
    let mut d32 = SwingState::<f32>::zeros();
    c.bench_function("swing rhs, 4 states, 3 taglines (f32)", |b| {
        b.iter(|| {
            sys32
                .rhs(black_box(1.3), black_box(&y32), &mut d32)
                .unwrap();
            black_box(d32)
        })
    });
}

fn controller(c: &mut Criterion) {
    let m = model(condition1());
    let out = m
        .evaluate(1.3, &SwingState::new(0.05, -0.03, 0.1, 0.2), &TENSIONS)
        .unwrap();
    let meas = Measurement {
        t: 1.3,
        swing: SwingState::new(0.05, -0.03, 0.1, 0.2),
        ship: condition1().ship_motion(1.3),
        hoist: out.hoist,
        lines: out.lines,
        tensions: TENSIONS,
        pose: None,
    };
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
    c.bench_function("tracking law command (f64)", |b| {
        b.iter(|| black_box(law.command(black_box(&meas))))
    });
}

/// 60 s of free swing plus constant tensions, one driver call (Dopri5 at rtol 1e-8 with
/// atol 1e-10, or RK4 at 1 ms).
fn run60<S: ShipMotionSource<f64>>(ship: S, dopri: bool) -> SwingState<f64> {
    run60_tol(ship, dopri, 1e-10)
}

fn run60_tol<S: ShipMotionSource<f64>>(ship: S, dopri: bool, atol: f64) -> SwingState<f64> {
    let sys = SwingSystem {
        model: model(ship),
        tensions: TENSIONS,
    };
    let mut y = SwingState::new(0.05, 0.03, 0.0, 0.0);
    let opts = Options::new();
    if dopri {
        let mut s = Dopri5::new(Tolerances::new(1e-8, atol).unwrap());
        integrate(&mut s, &sys, 0.0, &mut y, 60.0, &opts, &mut (), &()).unwrap();
    } else {
        let mut s = ExplicitRk::<f64, 4, 4>::rk4(1e-3).unwrap();
        integrate(&mut s, &sys, 0.0, &mut y, 60.0, &opts, &mut (), &()).unwrap();
    }
    y
}

/// Node spacing of the quintic Hermite motion table [s]. ω ≤ 2 rad/s in the documented sea:
/// measured errors against direct evaluation (`tests/it/waves_tabulated.rs`) at 0.2 s: 3e-10
/// (position), 7e-9 (rate), 2.7e-7 (acceleration) of each channel's scale; over 60 s of swing
/// they move θ, ψ by 5.2e-10 rad, ten times less than integrating at rtol 1e-8 instead of
/// 1e-10 does (5.1e-9 rad; same test). 0.1 s (errors 5e-12, 2e-10, 1.7e-8; 2.8e-11 rad) doubles
/// the build, which is then most of a Dopri5 run's cost (`docs/benchmarks.md`, swing table).
const TABLE_DT: f64 = 0.2;

/// The irregular sea tabulated over the 60 s run plus 1 s margin, nodes by the phasor
/// recurrence (`FixedStepMotion`, as `VesselMotion::fixed_step` builds it).
fn quintic_table(sea: &VesselMotion<f64>) -> TabulatedMotion<f64, Vec<MotionNode<f64>>> {
    TabulatedMotion::harmonics_span::<256>(sea.components(), 0.0, 61.0, TABLE_DT).unwrap()
}

fn runs(c: &mut Criterion) {
    let mut g = c.benchmark_group("60 s run");
    g.sample_size(10);
    g.bench_function("Condition 1, RK4 h = 1 ms", |b| {
        b.iter(|| black_box(run60(condition1(), false)))
    });
    g.bench_function("Condition 1, Dopri5 rtol 1e-8", |b| {
        b.iter(|| black_box(run60(condition1(), true)))
    });
    g.bench_function("Condition 1, Dopri5 rtol = atol = 1e-8", |b| {
        b.iter(|| black_box(run60_tol(condition1(), true, 1e-8)))
    });
    let sea =
        VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED).unwrap();
    g.bench_function("irregular sea 200 harmonics, RK4 h = 1 ms, direct", |b| {
        b.iter(|| black_box(run60(&sea, false)))
    });
    g.bench_function(
        "irregular sea 200 harmonics, Dopri5 rtol 1e-8, direct",
        |b| b.iter(|| black_box(run60(&sea, true))),
    );
    g.bench_function(
        "irregular sea 200 harmonics, RK4 h = 1 ms, quintic table incl. build",
        |b| b.iter(|| black_box(run60(quintic_table(&sea), false))),
    );
    g.bench_function(
        "irregular sea 200 harmonics, Dopri5 rtol 1e-8, quintic table incl. build",
        |b| b.iter(|| black_box(run60(quintic_table(&sea), true))),
    );
    g.bench_function(
        "irregular sea 200 harmonics, quintic table build only",
        |b| b.iter(|| black_box(quintic_table(black_box(&sea)))),
    );
    g.finish();
}

/// Hand-written RK4 at 1 ms over 60 s on the flat damper RHS (the floor of the continuous law).
fn flat_damper_run60(flat: &Flat) -> [f64; 4] {
    let h = 1e-3;
    let mut y = [0.05, 0.03, 0.0, 0.0];
    let add = |y: &[f64; 4], k: &[f64; 4], a: f64| {
        [
            y[0] + a * k[0],
            y[1] + a * k[1],
            y[2] + a * k[2],
            y[3] + a * k[3],
        ]
    };
    for i in 0..60_000 {
        let t = i as f64 * h;
        let k1 = flat.rhs_damper(t, &y).unwrap();
        let k2 = flat
            .rhs_damper(t + h / 2.0, &add(&y, &k1, h / 2.0))
            .unwrap();
        let k3 = flat
            .rhs_damper(t + h / 2.0, &add(&y, &k2, h / 2.0))
            .unwrap();
        let k4 = flat.rhs_damper(t + h, &add(&y, &k3, h)).unwrap();
        for j in 0..4 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    y
}

/// The library's continuous-law RHS ([`ContinuousLaw`]) under the crate's RK4 driver, same run.
fn library_damper_run60<S: ShipMotionSource<f64>>(model: &SwingModel<f64, S>) -> SwingState<f64> {
    let law = LineDamper::new(
        30.0,
        200.0,
        TensionBounds::uniform(5.0, 150.0, 0.0).unwrap(),
    )
    .unwrap();
    let sys = ContinuousLaw::new(model, &law).unwrap();
    let mut y = SwingState::new(0.05, 0.03, 0.0, 0.0);
    let mut s = ExplicitRk::<f64, 4, 4>::rk4(1e-3).unwrap();
    integrate(
        &mut s,
        &sys,
        0.0,
        &mut y,
        60.0,
        &Options::new(),
        &mut (),
        &(),
    )
    .unwrap();
    y
}

/// The flat damper RHS as an ODE system, for the same-driver comparison.
struct FlatDamper(Flat);

impl OdeSystem<f64, 4> for FlatDamper {
    type Error = ();
    #[inline]
    fn rhs(&self, t: f64, y: &SwingState<f64>, d: &mut SwingState<f64>) -> Result<(), ()> {
        let r = self.0.rhs_damper(t, &[y[0], y[1], y[2], y[3]])?;
        *d = SwingState::new(r[0], r[1], r[2], r[3]);
        Ok(())
    }
}

/// Times `lib` and `floor` alternating (in both orders) within every iteration; reports the
/// library's time and prints the ratio of the totals.
fn interleaved(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    lib: &mut dyn FnMut(),
    floor: &mut dyn FnMut(),
) {
    let mut totals = [std::time::Duration::ZERO; 2];
    g.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut this = [std::time::Duration::ZERO; 2];
            for i in 0..iters {
                for k in 0..2 {
                    let which = ((i + k) % 2) as usize;
                    let t0 = std::time::Instant::now();
                    if which == 0 {
                        lib();
                    } else {
                        floor();
                    }
                    this[which] += t0.elapsed();
                }
            }
            totals[0] += this[0];
            totals[1] += this[1];
            this[0]
        })
    });
    eprintln!(
        "{name}: library / floor = {:.3}",
        totals[0].as_secs_f64() / totals[1].as_secs_f64()
    );
}

/// The damper law `clamp(30 + 200·L̇_i, 5, 150)` evaluated in the right-hand side: the library's
/// [`ContinuousLaw`] against the flat floor, per call and over a 60 s RK4 run.
fn continuous_law(c: &mut Criterion) {
    let flat = Flat::new();
    let m = model(condition1());
    let law = LineDamper::new(
        30.0,
        200.0,
        TensionBounds::uniform(5.0, 150.0, 0.0).unwrap(),
    )
    .unwrap();
    let sys = ContinuousLaw::new(&m, &law).unwrap();
    let y4 = SwingState::new(0.05, -0.03, 0.1, 0.2);
    let yf = [y4[0], y4[1], y4[2], y4[3]];
    let mut d4 = SwingState::zeros();
    // Same computation (checked here so the bench cannot drift): per call and over 60 s.
    let ref_d = flat.rhs_damper(1.3, &yf).unwrap();
    sys.rhs(1.3, &y4, &mut d4).unwrap();
    for k in 0..4 {
        assert!((ref_d[k] - d4[k]).abs() < 1e-10, "{ref_d:?} vs {d4:?}");
    }
    let (yl, yh) = (library_damper_run60(&m), flat_damper_run60(&flat));
    for k in 0..2 {
        assert!((yl[k] - yh[k]).abs() < 1e-13, "60 s: {yl:?} vs {yh:?}");
    }
    let mut g = c.benchmark_group("continuous damper law");
    g.bench_function("rhs, library ContinuousLaw", |b| {
        b.iter(|| {
            sys.rhs(black_box(1.3), black_box(&y4), &mut d4).unwrap();
            black_box(d4)
        })
    });
    g.bench_function("rhs, flat f64 floor", |b| {
        b.iter(|| black_box(flat.rhs_damper(black_box(1.3), black_box(&yf))))
    });
    g.sample_size(10);
    g.bench_function("60 s RK4 1 ms, library ContinuousLaw", |b| {
        b.iter(|| black_box(library_damper_run60(black_box(&m))))
    });
    g.bench_function("60 s RK4 1 ms, flat f64 floor", |b| {
        b.iter(|| black_box(flat_damper_run60(black_box(&flat))))
    });
    // On a shared machine the load changes between two benches of a few seconds each: the
    // ratios are also measured interleaved, library and floor alternating (in both orders)
    // within each iteration, so both see the same load. Reported: the library's time; the
    // ratio to the floor over all iterations goes to stderr.
    interleaved(
        &mut g,
        "60 s RK4 1 ms, library vs hand-written RK4 on the floor",
        &mut || {
            black_box(library_damper_run60(black_box(&m)));
        },
        &mut || {
            black_box(flat_damper_run60(black_box(&flat)));
        },
    );
    let flat_sys = FlatDamper(Flat::new());
    interleaved(
        &mut g,
        "60 s RK4 1 ms, library vs the floor under the crate's driver",
        &mut || {
            black_box(library_damper_run60(black_box(&m)));
        },
        &mut || {
            let mut y = SwingState::new(0.05, 0.03, 0.0, 0.0);
            let mut s = ExplicitRk::<f64, 4, 4>::rk4(1e-3).unwrap();
            integrate(
                &mut s,
                &flat_sys,
                0.0,
                &mut y,
                60.0,
                &Options::new(),
                &mut (),
                &(),
            )
            .unwrap();
            black_box(y);
        },
    );
    g.sample_size(30);
    interleaved(
        &mut g,
        "rhs x 10k, library vs floor",
        &mut || {
            for _ in 0..10_000 {
                sys.rhs(black_box(1.3), black_box(&y4), &mut d4).unwrap();
                black_box(d4);
            }
        },
        &mut || {
            for _ in 0..10_000 {
                black_box(flat.rhs_damper(black_box(1.3), black_box(&yf)).unwrap());
            }
        },
    );
    g.finish();
}

/// `simulate` with ideal actuators and the damper law inside the right-hand side, RK4 1 ms,
/// 60 s: the engine's general driver on the raw path's problem (plus its events, samples and
/// report).
fn engine_continuous<S: ShipMotionSource<f64>>(model: &SwingModel<f64, S>) -> SwingState<f64> {
    let mut law = LineDamper::new(
        30.0,
        200.0,
        TensionBounds::uniform(5.0, 150.0, 0.0).unwrap(),
    )
    .unwrap();
    let cfg = SimConfig::paper(60.0)
        .unwrap()
        .with_integrator(Integrator::Rk4 { step: 1e-3 })
        .unwrap()
        .with_actuators(Actuators::Ideal)
        .with_law_evaluation(LawEvaluation::Continuous);
    let mut last = SwingState::zeros();
    simulate(
        model,
        &mut law,
        SwingState::new(0.05, 0.03, 0.0, 0.0),
        &cfg,
        &mut |s: &Sample<f64>| last = s.swing,
    )
    .unwrap();
    last
}

/// The tracking law in the realistic loop (winches, 50 Hz, Dopri5 at the defaults) for 60 s of
/// Condition 1, with perfect sensing or the typical suite and 60 ms of loop latency.
fn engine_tracking<S: ShipMotionSource<f64>>(model: &SwingModel<f64, S>, sensed: bool) -> u64 {
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
    let mut cfg = SimConfig::paper(60.0).unwrap();
    if sensed {
        cfg = cfg
            .with_sensing(
                Sensing::perfect()
                    .with_suite(SensorSuite::typical(1146), EstimatorSettings::paper()),
            )
            .with_loop_latency(0.06)
            .unwrap();
    }
    let report = simulate(
        model,
        &mut law,
        SwingState::new(0.087, 0.052, 0.0, 0.0),
        &cfg,
        &mut |_: &Sample<f64>| {},
    )
    .unwrap();
    report.stats.n_eval
}

fn engine(c: &mut Criterion) {
    let m = model(condition1());
    // The same problem: the engine and the raw path agree to rounding after 60 s.
    let (a, b) = (engine_continuous(&m), library_damper_run60(&m));
    assert!((a - b).amax() < 1e-12, "{a:?} vs {b:?}");
    let mut g = c.benchmark_group("engine");
    g.sample_size(10);
    interleaved(
        &mut g,
        "60 s RK4 1 ms, simulate (ideal, continuous) vs raw ContinuousLaw",
        &mut || {
            black_box(engine_continuous(black_box(&m)));
        },
        &mut || {
            black_box(library_damper_run60(black_box(&m)));
        },
    );
    eprintln!(
        "tracking 60 s, Dopri5: RHS evaluations perfect {}, typical sensors + 60 ms {}",
        engine_tracking(&m, false),
        engine_tracking(&m, true)
    );
    interleaved(
        &mut g,
        "60 s tracking, Dopri5, typical sensors + 60 ms vs perfect sensing",
        &mut || {
            black_box(engine_tracking(black_box(&m), true));
        },
        &mut || {
            black_box(engine_tracking(black_box(&m), false));
        },
    );
    g.finish();
}

/// The point mass's sensed plant (the typical suite, 60 ms latency, Condition 1) after 2 s of
/// the tracking law, and the law.
fn sensed_point_mass() -> (
    ttas::simulation::Plant<f64, SineExcitation<f64>>,
    Tracking<f64>,
) {
    let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
    let mut law = Tracking::new(AllocationSettings::paper(), gains, 0.02).unwrap();
    let cfg = SimConfig::paper(10.0)
        .unwrap()
        .with_sensing(
            Sensing::perfect().with_suite(SensorSuite::typical(1146), EstimatorSettings::paper()),
        )
        .with_loop_latency(0.06)
        .unwrap();
    let mut plant = ttas::simulation::Plant::new(
        model(condition1()),
        SwingState::new(0.087, 0.052, 0.0, 0.0),
        &cfg,
    )
    .unwrap();
    for _ in 0..100 {
        plant.step_law(&mut law).unwrap();
    }
    (plant, law)
}

type RigidPlant =
    ttas::simulation::Plant<f64, SineExcitation<f64>, ttas::swing::RigidBody<f64>, 13, 16>;

/// The heading study's rigid load.
fn study_load() -> ttas::swing::RigidLoad<f64> {
    use nalgebra::Vector3;
    use ttas::swing::{Inertia, RigidLoad};
    RigidLoad::new(
        Payload::paper(),
        Inertia::solid_box(25.0, [2.0, 0.2, 0.2]).unwrap(),
    )
    .with_hook(Vector3::new(0.0, 0.0, 0.6))
    .unwrap()
    .with_attachments([
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(-1.0, 0.0, 0.0),
        Vector3::new(0.0, 0.1, 0.0),
    ])
    .unwrap()
}

/// The heading study's rigid load on the typical suite with the typical load IMU (60 ms
/// latency, Condition 1) after 2 s of the heading law, and the law.
fn sensed_rigid() -> (RigidPlant, ttas::control::HeadingTracking<f64>) {
    let load = study_load();
    let settings = AllocationSettings::paper().with_plant(ttas::control::PlantModel::new(
        Payload::paper(),
        Crane::paper(),
    ));
    let law = ttas::control::HeadingTracking::new(
        settings,
        &load,
        ttas::control::HeadingTracking::<f64>::default_swing_gains(),
        ttas::control::HeadingGains::paper(),
        0.02,
    )
    .unwrap()
    .with_setpoint(50f64.to_radians())
    .unwrap();
    sensed_rigid_with(law, true)
}

/// The same with the LQR heading law as the plant description sets it up with a suite: the
/// measurement unforecast, the law predicting across the 3 samples of latency itself, the
/// hook's estimate out of its cost (the heading study's sensed runs).
fn sensed_rigid_lqr() -> (RigidPlant, ttas::control::HeadingLqr<f64>) {
    let settings = AllocationSettings::paper().with_plant(ttas::control::PlantModel::new(
        Payload::paper(),
        Crane::paper(),
    ));
    let weights = ttas::control::LqrWeights::default()
        .with_position(1000.0)
        .unwrap()
        .with_velocity(1000.0)
        .unwrap();
    let law = ttas::control::HeadingLqr::new(settings, &study_load(), 2f64.to_radians(), 0.02)
        .unwrap()
        .with_weights(weights)
        .with_latency(3)
        .unwrap()
        .with_setpoint(50f64.to_radians())
        .unwrap();
    sensed_rigid_with(law, false)
}

/// The study's load at its setpoint on the typical suite with the load IMU, 60 ms, Condition 1,
/// after 2 s of `law` (the pipeline's forecast on or off).
fn sensed_rigid_with<L: TensionLaw<f64>>(mut law: L, forecast: bool) -> (RigidPlant, L) {
    use nalgebra::{UnitQuaternion, Vector3};
    use ttas::swing::RigidBody;
    let load = study_load();
    let body = RigidBody::new(load, HoistProfile::constant(1.2).unwrap());
    let y0 = body.state_from_rope(
        0.0,
        &SwingState::zeros(),
        &UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 50f64.to_radians()),
        &Vector3::zeros(),
    );
    let suite = SensorSuite::typical(1146)
        .with_load_imu(Some(ttas::sensors::LoadImu::typical(Vector3::zeros(), 7)));
    let cfg = SimConfig::paper(10.0)
        .unwrap()
        .with_sensing(
            Sensing::perfect()
                .with_suite(suite, EstimatorSettings::paper())
                .with_forecast(forecast),
        )
        .with_loop_latency(0.06)
        .unwrap();
    let mut plant = RigidPlant::with_model(
        ttas::crane::CraneRig::new(Crane::paper()),
        body,
        condition1(),
        y0,
        &cfg,
    )
    .unwrap();
    for _ in 0..100 {
        plant.step_law(&mut law).unwrap();
    }
    (plant, law)
}

/// One 50 Hz sample of sensors + estimator + law (no integration): the point mass's sensed
/// sample against the rigid load's with the load IMU, its attitude filter and the heading law
/// (the target: at most twice the point mass's). Each iteration starts from a clone of the
/// plant at t = 2 s (the clone is outside the timing).
fn sensed_sample(c: &mut Criterion) {
    let (pm, pm_law) = sensed_point_mass();
    let (rigid, rigid_law) = sensed_rigid();
    let (lqr, lqr_law) = sensed_rigid_lqr();
    // The LQR law commands from the estimated pose (not its pretension fallback).
    let mut probe = (lqr.clone(), lqr_law);
    let m = probe.0.measure().expect("a measurement");
    assert!(m.pose.is_some());
    probe.1.command(&m);
    assert_ne!(probe.1.last_limit(), ttas::control::CommandLimit::Fallback);
    assert!(rigid.load_attitude().is_some());
    let mut g = c.benchmark_group("sensed sample");
    g.bench_function(
        "point mass: typical suite + estimator + tracking law",
        |b| {
            b.iter_batched(
                || (pm.clone(), pm_law),
                |(mut p, mut l)| p.measure().map(|m| l.command(&m)),
                criterion::BatchSize::SmallInput,
            );
        },
    );
    g.bench_function(
        "rigid load: typical suite + load IMU + estimator + attitude filter + heading law",
        |b| {
            b.iter_batched(
                || (rigid.clone(), rigid_law),
                |(mut p, mut l)| p.measure().map(|m| l.command(&m)),
                criterion::BatchSize::SmallInput,
            );
        },
    );
    g.bench_function(
        "rigid load: typical suite + load IMU + estimator + attitude filter + LQR heading law",
        |b| {
            b.iter_batched(
                || (lqr.clone(), lqr_law),
                |(mut p, mut l)| p.measure().map(|m| l.command(&m)),
                criterion::BatchSize::SmallInput,
            );
        },
    );
    g.finish();
}

criterion_group!(
    benches,
    rhs,
    controller,
    runs,
    continuous_law,
    engine,
    sensed_sample
);
criterion_main!(benches);
