//! Integration tests of `ttas::statics`: equilibrium residual, bounds, tightness of the feasible
//! interval, independent confirmation of empty intervals, allocation exactness and maximality of
//! the scaling, the paper's planar closed forms and Table 1 numbers, invalid inputs.
//!
//! Independent checks never use the crate's `E⁻¹` or family: tagline directions are recomputed
//! from the points, tensions come from nalgebra's LU solve of `E·T = w − s·h`, slacks are written
//! out here, and emptiness is decided by enumerating every breakpoint of the 1-D constraints
//! (where some constraint is active): a non-empty interval always has a breakpoint as an end, so
//! an empty set of feasible breakpoints proves emptiness.

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use ttas::crane::{ChainOrder, CraneConfig};
use ttas::crane::{Crane, CraneGeometry, CraneGeometrySpec};
use ttas::payload::Payload;
use ttas::ship::ShipMotion;
use ttas::statics::{
    allocate, AllocationStatus, Constraint, Feasibility, LineGeometry, Planar, Preference,
    StaticsError, StaticsProblem, TensionBounds,
};
use ttas::ParamError;

/// Relative tolerance of the issue: equilibrium residual ≤ 1e-9·m·g (f64). The closed-form
/// inverse with κ_F ≤ 1e6 leaves residuals of order 1e-13·m·g, so this is not loose.
const REL: f64 = 1e-9;

/// A random static state: crane geometry, ship attitude, slew/luff, payload anywhere on a
/// sphere below D, load and bounds (all inertial points).
#[derive(Debug, Clone)]
struct State {
    d: Vector3<f64>,
    p: Vector3<f64>,
    q: [Vector3<f64>; 3],
    load: Payload<f64>,
    bounds: TensionBounds<f64>,
}

fn crane_geometry() -> impl Strategy<Value = CraneGeometry<f64>> {
    (
        0.8..2.0f64,
        0.8..2.0f64,
        0.2..0.8f64,
        0.2..0.6f64,
        0.1..0.4f64,
        0.4..1.0f64,
        -0.3..0.3f64,
        0.0..0.5f64,
    )
        .prop_map(|(o2d, oe, ef, oh, hm, mn, b1, b2)| {
            CraneGeometry::new(CraneGeometrySpec {
                l_o2d: o2d,
                l_oe: oe,
                l_ef: ef,
                l_oh: oh,
                l_hm: hm,
                l_mn: mn,
                beta1: b1,
                beta2: b2,
                base_offset: Vector3::new(0.0, 0.0, 0.42),
            })
            .unwrap()
        })
}

fn state() -> impl Strategy<Value = State> {
    let pose = (
        crane_geometry(),
        -0.2..0.2f64,
        -0.2..0.2f64,
        -0.2..0.2f64,
        -3.1..3.1f64,
        0.3..1.2f64,
        any::<bool>(),
    );
    let payload = (0.5..2.5f64, -0.5..0.5f64, -0.5..0.5f64);
    let load = (
        1.0..500.0f64,
        9.0..10.0f64,
        -0.15..0.15f64,
        -0.15..0.15f64,
        -0.15..0.15f64,
    );
    let bounds = (0.0..0.2f64, 0.01..3.0f64, 0.0..0.3f64);
    (pose, payload, load, bounds).prop_map(
        |((geo, ax, ay, az, slew, luff, deck), (l, dx, dy), (m, g, fx, fy, fz), (t0, dt, h0))| {
            let crane = Crane::paper().with_geometry(geo).with_order(if deck {
                ChainOrder::Deck
            } else {
                ChainOrder::Paper
            });
            let mut ship = ShipMotion::at_rest();
            ship.angle = Vector3::new(ax, ay, az);
            let k = crane
                .with_config(CraneConfig::new(slew, luff).unwrap())
                .kinematics(&ship);
            let r2 = (dx * dx + dy * dy).min(0.49);
            let p = k.jib_head.position + Vector3::new(dx, dy, -(1.0 - r2).sqrt()) * l;
            let mg = m * g;
            State {
                d: k.jib_head.position,
                p,
                q: [
                    k.exits[0].position,
                    k.exits[1].position,
                    k.exits[2].position,
                ],
                load: Payload::new(m, g)
                    .unwrap()
                    .with_external_force(Vector3::new(fx, fy, fz) * mg)
                    .unwrap(),
                bounds: TensionBounds::uniform(t0 * mg, (t0 + dt) * mg, h0 * mg).unwrap(),
            }
        },
    )
}

/// The independent formulation: directions recomputed, LU solves.
struct Indep {
    e: Matrix3<f64>,
    h: Vector3<f64>,
    w: Vector3<f64>,
    mg: f64,
    t_min: [f64; 3],
    t_max: [f64; 3],
    f_min: f64,
}

impl Indep {
    fn new(st: &State) -> Self {
        let dir = |a: Vector3<f64>| (a - st.p) / (a - st.p).norm();
        let mg = st.load.mass() * st.load.gravity();
        Self {
            e: Matrix3::from_columns(&[dir(st.q[0]), dir(st.q[1]), dir(st.q[2])]),
            h: dir(st.d),
            w: Vector3::new(0.0, 0.0, mg) - st.load.external_force(),
            mg,
            t_min: st.bounds.t_min(),
            t_max: st.bounds.t_max(),
            f_min: st.bounds.hoist_min(),
        }
    }
    /// Tensions balancing `rhs` (LU with partial pivoting).
    fn solve(&self, rhs: &Vector3<f64>) -> Vector3<f64> {
        self.e.lu().solve(rhs).expect("test geometries are regular")
    }
    /// Static family member at hoist tension `s`.
    fn static_t(&self, s: f64) -> Vector3<f64> {
        self.solve(&(self.w - self.h * s))
    }
    /// Allocation member: `E T = λ f⊥ + (w·h − F) h`.
    fn alloc_t(&self, f_perp: &Vector3<f64>, lambda: f64, f: f64) -> Vector3<f64> {
        self.solve(&(f_perp * lambda + self.h * (self.w.dot(&self.h) - f)))
    }
    /// Smallest slack of the seven constraints, written out independently.
    fn min_slack(&self, t: &Vector3<f64>, f: f64) -> f64 {
        let mut m = f - self.f_min;
        for i in 0..3 {
            m = m.min(t[i] - self.t_min[i]).min(self.t_max[i] - t[i]);
        }
        m
    }
    /// Slack of one named constraint.
    fn slack(&self, c: Constraint, t: &Vector3<f64>, f: f64) -> f64 {
        match c {
            Constraint::Min(l) => t[l.index()] - self.t_min[l.index()],
            Constraint::Max(l) => self.t_max[l.index()] - t[l.index()],
            Constraint::Hoist => f - self.f_min,
        }
    }
    /// Every breakpoint of a family `t(F)` (affine in F): where a constraint is active.
    ///
    /// A breakpoint extrapolated from `t(0)` carries the error of `t(0)`, which can be far larger
    /// than the tensions near the interval (a nearly parallel family has `|t(0)|` of 500 m g
    /// and more, and one LU solve of it is off by ~1e-6 m g in absolute terms). Each breakpoint
    /// is therefore polished by two Newton steps on `t_i(F) − bound` with `t` solved afresh at
    /// the current `F`: the family is affine, so a step is exact up to the error of that solve,
    /// which is of the size of the tensions there, not of `t(0)`.
    fn breakpoints(&self, t: impl Fn(f64) -> Vector3<f64>) -> Vec<f64> {
        let t0 = t(0.0);
        let slope = t(1.0) - t0;
        let mut out = vec![self.f_min];
        for i in 0..3 {
            if slope[i] != 0.0 {
                for bound in [self.t_min[i], self.t_max[i]] {
                    let mut f = (bound - t0[i]) / slope[i];
                    for _ in 0..2 {
                        f += (bound - t(f)[i]) / slope[i];
                    }
                    out.push(f);
                }
            }
        }
        out
    }
    /// Best smallest slack over the breakpoints of family `t(F)`.
    fn best_vertex(&self, t: impl Fn(f64) -> Vector3<f64> + Copy) -> f64 {
        self.breakpoints(t)
            .into_iter()
            .map(|f| self.min_slack(&t(f), f))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

fn problem(st: &State) -> Result<StaticsProblem<f64>, StaticsError> {
    let g = LineGeometry::from_points(&st.d, &st.p, &st.q, 1e6)?;
    Ok(StaticsProblem::new(g, st.load, st.bounds))
}

fn preference() -> impl Strategy<Value = Preference<f64>> {
    prop_oneof![
        Just(Preference::Wanted),
        Just(Preference::MaxMargin),
        Just(Preference::Midpoint),
        (-300.0..300.0f64).prop_map(Preference::AlongRope),
        (0.0..600.0f64).prop_map(Preference::HoistTension),
        (0.0..300.0f64).prop_map(Preference::MeanTension),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Every member of a feasible interval balances the load (residual ≤ 1e-9 m g, independent
    /// directions) and satisfies every bound to 1e-9 m g (the ends are active constraints, so
    /// rounding of `a + s b` can put them an ulp outside; allocation output clamps that away).
    #[test]
    fn feasible_members_balance_and_respect_bounds(st in state(), u in 0.0..1.0f64) {
        let Ok(p) = problem(&st) else { return Ok(()) };
        let ind = Indep::new(&st);
        if let Feasibility::Feasible(iv) = p.feasibility() {
            prop_assert!(iv.lo <= iv.hi);
            let fam = p.family();
            for s in [iv.lo, iv.hi, iv.lo + u * (iv.hi - iv.lo)] {
                let t = fam.tensions(s);
                let r = ind.e * t + ind.h * s + st.load.external_force()
                    - Vector3::new(0.0, 0.0, ind.mg);
                prop_assert!(r.norm() <= REL * ind.mg, "residual {} at s {}", r.norm(), s);
                prop_assert!(ind.min_slack(&t, s) >= -REL * ind.mg);
                prop_assert!(s >= st.bounds.hoist_min());
            }
        }
    }

    /// Tightness: a step of 1e-9 m g outside either end violates the named binding constraint
    /// (checked with LU tensions), and that constraint is active at the end.
    ///
    /// Restricted to κ_F ≤ 100 and a binding line with |dT/ds| ≥ 1e-2: only then does the
    /// 1e-9 m g step change the binding tension (≥ 1e-11 m g) by more than the rounding of the
    /// independent LU check (≈ κ·ε·|T| ≲ 1e-13 m g).
    #[test]
    fn interval_is_tight(st in state()) {
        let Ok(p) = problem(&st) else { return Ok(()) };
        prop_assume!(p.geometry().condition() <= 100.0);
        let ind = Indep::new(&st);
        let Feasibility::Feasible(iv) = p.feasibility() else { return Ok(()) };
        let slope = ind.static_t(1.0) - ind.static_t(0.0);
        let sens = |c: Constraint| match c {
            Constraint::Min(l) | Constraint::Max(l) => slope[l.index()].abs(),
            Constraint::Hoist => 1.0,
        };
        prop_assume!(sens(iv.lower) >= 1e-2 && sens(iv.upper) >= 1e-2);
        let delta = REL * ind.mg;
        for (s, c, out) in [(iv.lo, iv.lower, iv.lo - delta), (iv.hi, iv.upper, iv.hi + delta)] {
            let at = ind.slack(c, &ind.static_t(s), s);
            prop_assert!(at.abs() <= REL * ind.mg, "{c:?} not active at end: {at}");
            let beyond = ind.slack(c, &ind.static_t(out), out);
            prop_assert!(beyond < 0.0, "{c:?} not violated outside: {beyond}");
        }
    }

    /// An interval reported empty is empty by vertex enumeration of the 1-D constraints; a
    /// non-empty one has ends that agree with the enumeration.
    ///
    /// The enumeration accepts a breakpoint with smallest slack ≥ −1e-9 m g; the assertion is
    /// made when the reported gap, in slack units, exceeds 10× that (smaller gaps are below the
    /// resolution of either verdict).
    #[test]
    fn empty_interval_confirmed_by_vertex_enumeration(st in state()) {
        let Ok(p) = problem(&st) else { return Ok(()) };
        prop_assume!(p.geometry().condition() <= 1e4);
        let ind = Indep::new(&st);
        let tol = REL * ind.mg;
        let slope = ind.static_t(1.0) - ind.static_t(0.0);
        let sens = |c: Constraint| match c {
            Constraint::Min(l) | Constraint::Max(l) => slope[l.index()].abs(),
            Constraint::Hoist => 1.0,
        };
        match p.feasibility() {
            Feasibility::Infeasible(c) => {
                prop_assert!(c.gap > 0.0 && c.gap.is_finite());
                let gap_slack = if c.lower == c.upper {
                    c.gap
                } else {
                    c.gap * sens(c.lower).min(sens(c.upper))
                };
                prop_assume!(gap_slack > 10.0 * tol);
                let best = ind.best_vertex(|s| ind.static_t(s));
                prop_assert!(best < -tol, "enumeration found a feasible vertex: {best}");
            }
            Feasibility::Feasible(iv) => {
                let feasible: Vec<f64> = ind
                    .breakpoints(|s| ind.static_t(s))
                    .into_iter()
                    .filter(|&s| ind.min_slack(&ind.static_t(s), s) >= -tol)
                    .collect();
                let lo = feasible.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = feasible.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                // Ends in s-units: a slack tolerance of 1e-9 m g moves a breakpoint by at most
                // tol/|slope|; 1e-6 m g covers |slope| ≥ 1e-3.
                prop_assume!(slope.iter().all(|b| b.abs() >= 1e-3));
                prop_assert!((lo - iv.lo).abs() <= 1e-6 * ind.mg, "lo {lo} vs {}", iv.lo);
                prop_assert!((hi - iv.hi).abs() <= 1e-6 * ind.mg, "hi {hi} vs {}", iv.hi);
            }
        }
    }

    /// Allocation: tensions always within bounds exactly and F_R ≥ F_R,min; when exact, the
    /// produced resultant's orthogonal part is f_des⊥ (≤ 1e-9 m g) and the hoist relation
    /// F_R = w·h − f·h holds; when scaled, λ is feasible and λ + 1e-6 is not (independent
    /// vertex enumeration); "exact" iff λ = 1 is independently feasible.
    #[test]
    fn allocation_exact_or_maximal(
        st in state(),
        dir in (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64),
        mag in 0.0..2.0f64,
        pref in preference(),
    ) {
        let Ok(p) = problem(&st) else { return Ok(()) };
        prop_assume!(p.geometry().condition() <= 1e4);
        let ind = Indep::new(&st);
        let tol = REL * ind.mg;
        let f_des = Vector3::new(dir.0, dir.1, dir.2) * (mag * ind.mg);
        let a = allocate(&p, &f_des, pref).unwrap();
        for i in 0..3 {
            prop_assert!(a.tensions[i] >= ind.t_min[i] && a.tensions[i] <= ind.t_max[i]);
        }
        prop_assert!(a.hoist >= ind.f_min);
        prop_assert!((0.0..=1.0).contains(&a.lambda));
        let f_perp = f_des - ind.h * f_des.dot(&ind.h);
        let f = ind.e * a.tensions;
        let produced_perp = f - ind.h * f.dot(&ind.h);
        match a.status {
            AllocationStatus::Infeasible(c) => {
                prop_assert!(c.gap > 0.0 && a.saturated && a.margin < 0.0);
                // Even λ = 0 is infeasible: confirm (when resolvable) by enumeration.
                let slope = ind.alloc_t(&f_perp, 0.0, 1.0) - ind.alloc_t(&f_perp, 0.0, 0.0);
                prop_assume!(c.gap * slope.iter().fold(1.0f64, |m, b| m.min(b.abs())) > 10.0 * tol);
                prop_assert!(ind.best_vertex(|x| ind.alloc_t(&f_perp, 0.0, x)) < -tol);
            }
            AllocationStatus::Exact => {
                prop_assert!(!a.saturated);
                prop_assert_eq!(a.lambda, 1.0);
                prop_assert!((produced_perp - f_perp).norm() <= tol,
                    "f⊥ error {}", (produced_perp - f_perp).norm());
                // Hoist relation: the net force f + F_R h − w has no component along the rope
                // and its orthogonal part is f⊥ − w⊥ (what moves the payload).
                let r = f + ind.h * a.hoist - ind.w;
                let w_perp = ind.w - ind.h * ind.w.dot(&ind.h);
                let net = f_perp - w_perp;
                prop_assert!((r - net).norm() <= tol, "net force error {}", (r - net).norm());
                prop_assert!((a.along - f.dot(&ind.h)).abs() <= tol);
                prop_assert!(a.margin >= -tol);
                if pref == Preference::Wanted && a.margin > tol {
                    // Inside the interval the whole f_des is reproduced.
                    prop_assert!((f - f_des).norm() <= tol);
                }
            }
            AllocationStatus::Scaled { .. } => {
                prop_assert!(a.saturated && a.lambda < 1.0);
                prop_assert!((produced_perp - f_perp * a.lambda).norm() <= tol);
                let at = ind.best_vertex(|x| ind.alloc_t(&f_perp, a.lambda, x));
                prop_assert!(at >= -tol, "λ* infeasible: {at}");
                let up = (a.lambda + 1e-6).min(1.0);
                // Resolution: a λ step of 1e-6 must move tensions by ≫ tol.
                prop_assume!((ind.solve(&f_perp) * 1e-6).norm() > 100.0 * tol);
                let beyond = ind.best_vertex(|x| ind.alloc_t(&f_perp, up, x));
                prop_assert!(beyond < 0.0, "λ*+1e-6 still feasible: {beyond}");
            }
        }
        // Exact iff λ = 1 independently feasible (clear-cut cases only).
        let at_one = ind.best_vertex(|x| ind.alloc_t(&f_perp, 1.0, x));
        if at_one > 10.0 * tol {
            prop_assert_eq!(a.status, AllocationStatus::Exact);
        } else if at_one < -10.0 * tol {
            prop_assert!(a.saturated);
        }
    }

    /// The maximal-margin hoist tension is no worse than any point of a dense scan.
    #[test]
    fn best_margin_beats_dense_scan(st in state()) {
        let Ok(p) = problem(&st) else { return Ok(()) };
        let ind = Indep::new(&st);
        let Feasibility::Feasible(iv) = p.feasibility() else { return Ok(()) };
        let (s_best, m_best) = p.best_margin().unwrap();
        prop_assert!(iv.contains(s_best));
        let m_indep = ind.min_slack(&ind.static_t(s_best), s_best);
        prop_assert!((m_indep - m_best).abs() <= REL * ind.mg);
        for j in 0..=200 {
            let s = iv.lo + (iv.hi - iv.lo) * f64::from(j) / 200.0;
            prop_assert!(ind.min_slack(&ind.static_t(s), s) <= m_best + REL * ind.mg);
        }
    }

    /// Random symmetric planar configurations: the paper's closed forms equal the general
    /// solver (T1 = a1 + s b1 gives T2 = T3 and F_Rz by Eq. 37–38), and the hoist bound of
    /// Eq. 40 is the general interval's end.
    #[test]
    fn planar_closed_forms_match_general_solver(
        a1 in 0.1..1.4f64, a2 in 1.8..3.0f64, el2 in 0.1..1.2f64, m in 1.0..100.0f64,
        u in 0.0..1.0f64,
    ) {
        let e1 = Vector3::new(a1.cos(), 0.0, a1.sin());
        let e2 = Vector3::new(a2.cos() * el2.cos(), -el2.sin(), a2.sin() * el2.cos());
        let e3 = Vector3::new(e2.x, -e2.y, e2.z);
        let g = LineGeometry::from_directions(&Vector3::z(), &[e1, e2, e3], 1e6).unwrap();
        let load = Payload::new(m, 9.8).unwrap();
        let mg = m * 9.8;
        let planar = Planar::from_geometry(&g, &load, 1e-12).unwrap();
        let p = StaticsProblem::new(g, load, TensionBounds::uniform(0.0, 1e3 * mg, 0.0).unwrap());
        let fam = p.family();
        let s = u * mg;
        let t = fam.tensions(s);
        prop_assert!((t.y - t.z).abs() <= REL * mg);
        prop_assert!((planar.t2(t.x) - t.y).abs() <= REL * mg);
        prop_assert!((planar.hoist(t.x) - s).abs() <= REL * mg);
        if let (Some(t1_max), Feasibility::Feasible(iv)) = (planar.t1_max(), p.feasibility()) {
            // T1 at the hoist limit s = 0 is the Eq. 40 bound when T1 rises as F_R falls.
            if fam.slope.x < 0.0 && iv.lower == Constraint::Hoist {
                prop_assert!((fam.tensions(iv.lo).x - t1_max).abs() <= REL * mg);
            }
        }
    }
}

/// The generator reaches both verdicts often (a property test on a strategy that never makes
/// an infeasible state could not fail).
#[test]
fn strategy_covers_feasible_infeasible_and_singular() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let (mut feas, mut infeas, mut err) = (0, 0, 0);
    for _ in 0..2000 {
        let st = state().new_tree(&mut runner).unwrap().current();
        match problem(&st).map(|p| p.feasibility()) {
            Ok(Feasibility::Feasible(_)) => feas += 1,
            Ok(Feasibility::Infeasible(_)) => infeas += 1,
            Err(_) => err += 1,
        }
    }
    eprintln!("coverage: feasible {feas}, infeasible {infeas}, error {err}");
    assert!(
        feas > 200 && infeas > 200,
        "feasible {feas}, infeasible {infeas}, error {err}"
    );
}

/// Table 1, hand-derived (paper Eq. 11–14, docs/model.md §3): D = (1.2 c45, 0, 0.42 + 1.2 s45), P = D − 1.2 z0,
/// F − P = (0.5, 0, 1.2) ⇒ i1 = (5/13, 0, 12/13);
/// N − P = ((0.32 + 0.75 sin10° − 1.2) c45, −(0.25 + 0.75 cos10°), (0.32 + 0.75 sin10° − 1.2)
/// s45 + 1.2) = (−0.530163, −0.988606, 0.669837), |N − P| = 1.306559,
/// i2 = (−0.405771, −0.756649, 0.512673);
/// κ = i1z − i1x i2z / i2x = 0.923077 + 0.485944 = 1.409021;
/// T1 ≤ m g / κ = 245 / 1.409021 = 173.880 N; T2 = T3 = 0.473932 T1 = 82.407 N at the bound;
/// F_Rz = 245 − 1.409021 T1.
#[test]
fn table1_planar_numbers() {
    let p = Planar::<f64>::paper();
    // Hand values carry 6–7 significant digits: tolerance 1e-5 relative.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-5 * b.abs().max(1.0);
    assert!(close(p.i1().x, 5.0 / 13.0) && close(p.i1().y, 12.0 / 13.0));
    assert!(close(p.i2().x, -0.405771) && close(p.i2().y, 0.512673));
    assert!(close(p.coefficient(), 1.409021));
    let t1_max = p.t1_max().unwrap();
    assert!(close(t1_max, 173.880), "{t1_max}");
    assert!(close(p.t2(t1_max), 82.407));
    assert!(close(p.hoist(100.0), 245.0 - 140.9021));
    assert!(p.hoist(t1_max).abs() < 1e-12);

    // The general solver on the same configuration: F_R ∈ [0, m g] ⇔ T1 ∈ [0, 173.88 N].
    let k = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
    let pay = ttas::frames::PointMotion::at_rest(k.jib_head.position - Vector3::z() * 1.2);
    let g = LineGeometry::from_kinematics(&k, &pay, 1e6).unwrap();
    let prob = StaticsProblem::new(
        g,
        Payload::paper(),
        TensionBounds::uniform(0.0, 1e4, 0.0).unwrap(),
    );
    let Feasibility::Feasible(iv) = prob.feasibility() else {
        panic!("paper configuration must be feasible")
    };
    assert_eq!(iv.lower, Constraint::Hoist);
    assert!(matches!(iv.upper, Constraint::Min(_)));
    assert!(iv.lo.abs() < 1e-12 && close(iv.hi, 245.0));
    let t = prob.family().tensions(iv.lo);
    assert!(close(t.x, 173.880) && close(t.y, 82.407) && close(t.z, 82.407));
    assert!(prob.family().tensions(iv.hi).norm() < 1e-9);
}

/// f32: the same Table 1 statement and an exact allocation, with f32 tolerances (1e-4 relative:
/// about 1000 ulps of the κ ≈ 8 paper geometry).
#[test]
fn table1_and_allocation_in_f32() {
    let p = Planar::<f32>::paper();
    assert!((p.t1_max().unwrap() - 173.880).abs() < 173.88 * 1e-4);
    let k = Crane::<f32>::paper().kinematics(&ShipMotion::at_rest());
    let pay = ttas::frames::PointMotion::at_rest(k.jib_head.position - Vector3::z() * 1.2);
    let g = LineGeometry::from_kinematics(&k, &pay, 1e3).unwrap();
    let prob = StaticsProblem::new(
        g,
        Payload::paper(),
        TensionBounds::uniform(5.0, 200.0, 10.0).unwrap(),
    );
    let f_des = Vector3::new(15.0f32, -10.0, 0.0);
    let a = allocate(&prob, &f_des, Preference::MaxMargin).unwrap();
    assert_eq!(a.status, AllocationStatus::Exact);
    let f = g.directions() * a.tensions;
    let perp = f - g.hoist() * f.dot(&g.hoist());
    assert!((perp - f_des).norm() < 245.0 * 1e-4);
    assert!(a.margin > 0.0);
}

#[test]
fn invalid_inputs_are_typed_errors() {
    let d = Vector3::new(0.0, 0.0, 2.0);
    let q = [
        Vector3::new(1.0, 0.0, 1.5),
        Vector3::new(-1.0, -1.0, 1.5),
        Vector3::new(-1.0, 1.0, 1.5),
    ];
    let nan = Vector3::new(0.0, f64::NAN, 0.0);
    assert_eq!(
        LineGeometry::from_points(&d, &nan, &q, 1e6).unwrap_err(),
        StaticsError::NonFinite { field: "payload" }
    );
    assert_eq!(
        LineGeometry::from_points(&nan, &Vector3::zeros(), &q, 1e6).unwrap_err(),
        StaticsError::NonFinite { field: "jib_head" }
    );
    assert_eq!(
        Payload::new(-25.0, 9.8).unwrap_err(),
        ParamError::NotPositive {
            field: "mass",
            value: -25.0
        }
    );
    assert_eq!(
        TensionBounds::new([0.0, 0.0, 60.0], [50.0, 50.0, 50.0], 0.0).unwrap_err(),
        ParamError::Inconsistent {
            field: "t_min[2]",
            value: 60.0,
            other: "t_max[2]",
            other_value: 50.0
        }
    );
    assert!(matches!(
        TensionBounds::uniform(0.0, 10.0, -1.0),
        Err(ParamError::Negative {
            field: "hoist_min",
            ..
        })
    ));
    assert!(matches!(
        LineGeometry::from_points(&d, &Vector3::zeros(), &q, f64::NAN),
        Err(StaticsError::Param(ParamError::NotFinite {
            field: "max_condition",
            ..
        }))
    ));
    // Zero-length tagline: payload at exit 2.
    assert!(matches!(
        LineGeometry::from_points(&d, &q[1], &q, 1e6),
        Err(StaticsError::ZeroLength {
            member: ttas::statics::Member::Tagline(ttas::statics::Line::Two),
            ..
        })
    ));
    // Payload above the jib head, with the elevation sine reported.
    match LineGeometry::from_points(&d, &Vector3::new(0.0, 0.0, 3.0), &q, 1e6) {
        Err(StaticsError::PayloadAboveJibHead { elevation }) => {
            assert!((elevation - 1.0).abs() < 1e-15)
        }
        other => panic!("{other:?}"),
    }
    // Payload in the plane of the three exits: singular, condition reported.
    let p_flat = Vector3::new(0.0, 0.0, 1.5);
    match LineGeometry::from_points(&d, &p_flat, &q, 1e6) {
        Err(StaticsError::Singular { condition, .. }) => assert!(condition > 1e6),
        other => panic!("{other:?}"),
    }
    // Nearly coplanar (1 µm below the plane): still rejected at κ_F ≤ 1e6, accepted at 1e9,
    // and κ_F grows as 1/offset (independent check: halving the offset doubles κ_F).
    let near = |dz: f64| LineGeometry::from_points(&d, &(p_flat - Vector3::z() * dz), &q, 1e12);
    let (k1, k2) = (
        near(1e-6).unwrap().condition(),
        near(0.5e-6).unwrap().condition(),
    );
    assert!(k1 > 1e6 && (k2 / k1 - 2.0).abs() < 1e-3, "{k1} {k2}");
    let g = LineGeometry::from_points(&d, &Vector3::zeros(), &q, 1e6).unwrap();
    let prob = StaticsProblem::new(
        g,
        Payload::paper(),
        TensionBounds::uniform(0.0, 1e3, 0.0).unwrap(),
    );
    assert_eq!(
        allocate(&prob, &Vector3::new(f64::NAN, 0.0, 0.0), Preference::Wanted).unwrap_err(),
        StaticsError::NonFinite { field: "f_des" }
    );
    assert_eq!(
        allocate(
            &prob,
            &Vector3::zeros(),
            Preference::HoistTension(f64::INFINITY)
        )
        .unwrap_err(),
        StaticsError::NonFinite { field: "preferred" }
    );
}

/// A conflict names the constraints: 250 N pretension on a 245 N payload (hoist vs. a line
/// minimum), and allocation then reports infeasibility with clamped tensions.
#[test]
fn named_conflict_and_infeasible_allocation() {
    let s3 = 3f64.sqrt();
    let g = LineGeometry::from_directions(
        &Vector3::z(),
        &[
            Vector3::new(1.0, 0.0, 1.0),
            Vector3::new(-1.0, -s3, 2.0),
            Vector3::new(-1.0, s3, 2.0),
        ],
        1e6,
    )
    .unwrap();
    let prob = StaticsProblem::new(
        g,
        Payload::paper(),
        TensionBounds::uniform(250.0, 1e3, 0.0).unwrap(),
    );
    let Feasibility::Infeasible(c) = prob.feasibility() else {
        panic!()
    };
    assert_eq!(c.lower, Constraint::Hoist);
    assert!(matches!(c.upper, Constraint::Min(_)));
    let a = allocate(&prob, &Vector3::x(), Preference::Midpoint).unwrap();
    assert!(matches!(a.status, AllocationStatus::Infeasible(_)));
    assert!(a.saturated && a.lambda == 0.0 && a.margin < 0.0);
    assert!(a.tensions.iter().all(|&t| (250.0..=1e3).contains(&t)));
}
