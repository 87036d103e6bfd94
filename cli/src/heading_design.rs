//! `ttas heading-design`: where to attach the three taglines on a slender rigid load, and which
//! yaw to hold, so that the lines hold it with every line pulling and can resist the most yaw
//! disturbance (`docs/statics.md` §8).
//!
//! The load is the heading study's (`cli/scenarios/rigid_heading.toml`): a 2 m × 0.2 m × 0.2 m
//! box of 25 kg (g = 9.8 m/s²) hung from a sling apex `b = (0, 0, 0.6)` m above its centre of
//! mass on a rope of length `l` below the jib head `D` of `Crane::paper()` at rest, lines 1, 2,
//! 3 to the exits F, N, S, in a steady wind `w` on the drag `C_dA = (0.042, 0.48, 0.48)` m² at
//! the centre of pressure `c = (0.1, 0, 0)` m, tensions bounded to `[t_min, t_max]` and the
//! hoist to at least `hoist_min_fraction · m g`. For each candidate attachment layout
//! `(a_1, a_2, a_3)` and each yaw `ψ` of a grid over `[0°, 360°)`:
//!
//! ```text
//! held pose   τ*(ψ) = argmin_τ |T(ψ, τ) − T0 1|     RigidHold::nearest (40 steps), from τ = 0
//!             and continued from the neighbouring yaws' τ* (extrapolated through two, else
//!             from one), forward from 0°, then backward and forward again round the circle,
//!             the nearer kept; T, F_R, H, r, R from its pose
//! margin      μ = min_i min(T_i − t_min, t_max − T_i, F_R − F_min)   (< 0: not holdable)
//! lean        λ = ∠(D − H, z0)                       the rope's steady lean from the vertical
//! authority   [M−, M+]: the extra steady yaw moment M z0 (a couple on the load,
//!             RigidHold::with_external_moment) under which the pose nearest T0 (τ searched
//!             again, continued in M from the held τ*) still has μ ≥ 0; each end bracketed by
//!             doubling from ±0.25 N m (steps of at most max(4 N m, |M|/2), to ±1024 N m)
//!             and bisected to 0.01 N m, the held end reported
//! wind's yaw  M_w = ((r + R c − H) × F_w)·z0 at the held pose (the drag's moment about the
//!             vertical through the hook, at rest); a gust of g× the speed adds
//!             (g² − 1) M_w at the same attitude (quadratic drag; its extra force not counted)
//! ```
//!
//! The wind velocity at the load is `U (cos β, sin β, 0)`, `U` the `--wind-speed`, `β` the
//! direction it blows towards from x0 towards y0: the speed is taken at the load. With
//! `--wind-profile open-sea` it is instead the scenario files' default, the open-sea
//! logarithmic profile with `U` at 10 m above the still-water level (`z = 0`), evaluated at the
//! height of the centre of mass hanging plumb and level below the jib head, `D_z − l − b_z`;
//! the paper's crane at rest hangs the load there about 0.5 m below `z = 0`, where the profile
//! gives no wind at all.
//!
//! Every moment reported held was held: a pose within the bounds was found under it. Where
//! the search misses a pose that exists (the statics' fixed point starts plumb and does not
//! converge from every tilt), a range comes out smaller, never larger; the held tilt moves
//! nearly linearly in `M`, which is why each trial starts from the extrapolation of the last
//! two held.
//!
//! The layouts (all on or inside the box, |x| ≤ 1, |y| ≤ 0.1, |z| ≤ 0.1 m): line 1 at the
//! `+x` end `(1, y_1, z_1)`, line 2 at the `−x` end `(−1, y_2, z_2)`, `y_1, y_2 ∈ --end-y`,
//! `z_1, z_2 ∈ --end-z`; line 3 at `(x_3, y_3, z_3)`, `x_3 ∈ --mid-x`, `y_3 ∈ --mid-y`,
//! `z_3 ∈ --mid-z` (defaults: the ends at `y = z = 0`, line 3 at `x_3 ∈ {−1, −0.75, …, 1}`,
//! `y_3 = ±0.1` (on the sides), `z_3 ∈ {−0.1, 0, 0.1}`: 54 layouts); the study's layout
//! `(1, 0, 0), (−1, 0, 0), (0, 0.1, 0)` always included and named `current`. The best setpoint of a layout is the holdable yaw with the largest
//! `min(−M−, M+)` (the yaw disturbance resisted either way); layouts rank by it.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- heading-design --out out/heading_design
//! ```
//!
//! `PREFIX.csv`, one row per layout × yaw:
//!
//! ```text
//! layout, name                 index, `current` or empty
//! a1x_m … a3z_m                the attachments (body, from the centre of mass) [m]
//! yaw_deg                      ψ
//! holdable                     1 when a pose was found and μ ≥ 0, else 0
//! margin_n                     μ [N] (empty: no pose)
//! t1_n, t2_n, t3_n, hoist_n    tensions and hoist force [N]
//! roll_deg, pitch_deg          the tilt τ* (R = R_z(ψ) R_x(τ1) R_y(τ2)) [deg]
//! lean_deg                     λ [deg]
//! m_minus_nm, m_plus_nm        M−, M+ [N m] (holdable rows only)
//! wind_moment_nm               M_w [N m]
//! hook_x_m … hook_z_m          H (inertial) [m]
//! centre_x_m … centre_z_m      the centre of mass r (inertial) [m]
//! qw, qx, qy, qz               the attitude R (unit quaternion, body → inertial)
//! ```
//!
//! `PREFIX_summary.csv`, one row per layout, best first: the holdable yaw intervals, the best
//! setpoint, its margin, lean, `[M−, M+]`, the wind's moment there, the gust's extra moment and
//! whether `[M−, M+]` covers it (and the wind's falling to nothing, `−M_w`). `PREFIX.svg`: μ and
//! `min(−M−, M+)` against ψ for the current layout and the best three.

use std::path::PathBuf;
use std::time::Instant;

use nalgebra::{Vector2, Vector3};
use plotters::prelude::*;
use rayon::prelude::*;
use ttas::crane::Crane;
use ttas::payload::Payload;
use ttas::ship::ShipMotion;
use ttas::statics::{HeldPose, RigidHold, TensionBounds};
use ttas::wind::{DragLoad, MeanWind, WindProfile};

use crate::args::Grid;
use crate::csv_out::{write_table, CsvOut};
use crate::error::{create_parent, CliError};
use crate::plot::figure;

/// The box's half-sides \[m\]: every attachment lies within them.
pub const HALF_SIDES: [f64; 3] = [1.0, 0.1, 0.1];
/// The study's layout (lines 1, 2, 3; body coordinates \[m\]).
pub const CURRENT: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.1, 0.0]];
/// The bisection's tolerance on `M±` \[N m\]: the bracket's width when it stops.
pub const MOMENT_TOLERANCE: f64 = 1e-2;
/// The first trial moment of the outward doubling \[N m\].
pub const FIRST_MOMENT: f64 = 0.25;
/// The largest growth of the trial moment from one held moment to the next \[N m\] (the
/// held tilt is continued from it).
pub const MAX_GROWTH: f64 = 4.0;
/// The largest moment tried \[N m\] (150 N on a 1 m arm is far below it).
pub const MAX_MOMENT: f64 = 1024.0;
/// Gauss–Newton steps of each held-pose search ([`RigidHold::nearest`]).
pub const NEAREST_STEPS: usize = 40;

/// `ttas heading-design`: the command line.
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "Tagline attachment layouts and yaw setpoints of the heading study's rigid load: margin, rope lean, yaw authority (CSV + SVG)"
)]
pub struct Args {
    /// Output prefix: writes PREFIX.csv, PREFIX_summary.csv and PREFIX.svg.
    #[arg(long, value_name = "PREFIX", default_value = "out/heading_design")]
    out: PathBuf,
    /// Hoist rope length, jib head to hook [m].
    #[arg(long, value_name = "L", default_value_t = 1.2, value_parser = crate::args::positive)]
    rope_length: f64,
    /// Mean wind speed at 10 m [m/s].
    #[arg(long, value_name = "U", default_value_t = 10.0, value_parser = crate::args::non_negative)]
    wind_speed: f64,
    /// Direction the wind blows towards, from x0 towards y0 [deg].
    #[arg(long, value_name = "A", default_value_t = -45.0, allow_negative_numbers = true, value_parser = crate::args::finite)]
    wind_direction_deg: f64,
    /// Where the wind speed is taken: at the load, or at 10 m of the open-sea profile.
    #[arg(long, value_enum, default_value_t = WindAt::Load)]
    wind_profile: WindAt,
    /// Gust factor on the wind speed for the gust check.
    #[arg(long, value_name = "G", default_value_t = 1.3, value_parser = crate::args::positive)]
    gust_factor: f64,
    /// Pretension the held pose is nearest [N].
    #[arg(long, value_name = "T", default_value_t = 20.0, value_parser = crate::args::positive)]
    pretension: f64,
    /// Lower tagline bound [N].
    #[arg(long, value_name = "T", default_value_t = 5.0, value_parser = crate::args::non_negative)]
    t_min: f64,
    /// Upper tagline bound [N].
    #[arg(long, value_name = "T", default_value_t = 150.0, value_parser = crate::args::positive)]
    t_max: f64,
    /// Hoist minimum as a fraction of the weight.
    #[arg(long, value_name = "F", default_value_t = 0.3, value_parser = crate::args::non_negative)]
    hoist_min_fraction: f64,
    /// Yaw step [deg] (the yaws 0, step, … below 360).
    #[arg(long, value_name = "DEG", default_value_t = 1.0, value_parser = crate::args::positive)]
    yaw_step_deg: f64,
    /// y offsets of lines 1 and 2 at the ends [m] (list a,b or range start:stop:step).
    #[arg(long, value_name = "GRID", default_value = "0", allow_negative_numbers = true, value_parser = crate::args::grid)]
    end_y: Grid,
    /// z offsets of lines 1 and 2 at the ends [m].
    #[arg(long, value_name = "GRID", default_value = "0", allow_negative_numbers = true, value_parser = crate::args::grid)]
    end_z: Grid,
    /// x positions of line 3 [m].
    #[arg(long, value_name = "GRID", default_value = "-1:1:0.25", allow_negative_numbers = true, value_parser = crate::args::grid)]
    mid_x: Grid,
    /// y positions of line 3 [m].
    #[arg(long, value_name = "GRID", default_value = "-0.1,0.1", allow_negative_numbers = true, value_parser = crate::args::grid)]
    mid_y: Grid,
    /// z positions of line 3 [m].
    #[arg(long, value_name = "GRID", default_value = "-0.1,0,0.1", allow_negative_numbers = true, value_parser = crate::args::grid)]
    mid_z: Grid,
}

/// Where `--wind-speed` is taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum WindAt {
    /// The speed at the load.
    Load,
    /// The speed at 10 m above the still-water level, the open-sea profile down to the load.
    OpenSea,
}

/// One attachment layout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// Lines 1, 2, 3 (body coordinates from the centre of mass \[m\]).
    pub points: [Vector3<f64>; 3],
    /// The study's layout.
    pub current: bool,
}

/// The layout family of the [module](self) docs: every combination of the grids, in the order
/// `y_1, z_1, y_2, z_2, x_3, y_3, z_3` (the last fastest), the current layout appended when
/// the grids miss it.
///
/// # Errors
/// [`CliError::Usage`] naming the flag whose value lies outside the box.
pub fn layouts(
    end_y: &[f64],
    end_z: &[f64],
    mid_x: &[f64],
    mid_y: &[f64],
    mid_z: &[f64],
) -> Result<Vec<Layout>, CliError> {
    let check = |name: &str, v: &[f64], half: f64| match v.iter().find(|x| x.abs() > half + 1e-12) {
        Some(x) => Err(CliError::Usage(format!(
            "{name}: {x} m lies outside the load (|{}| <= {half} m)",
            &name[name.len() - 1..]
        ))),
        None => Ok(()),
    };
    check("--end-y", end_y, HALF_SIDES[1])?;
    check("--end-z", end_z, HALF_SIDES[2])?;
    check("--mid-x", mid_x, HALF_SIDES[0])?;
    check("--mid-y", mid_y, HALF_SIDES[1])?;
    check("--mid-z", mid_z, HALF_SIDES[2])?;
    let current = CURRENT.map(Vector3::from);
    let mut out = Vec::new();
    for &y1 in end_y {
        for &z1 in end_z {
            for &y2 in end_y {
                for &z2 in end_z {
                    for &x3 in mid_x {
                        for &y3 in mid_y {
                            for &z3 in mid_z {
                                let points = [
                                    Vector3::new(1.0, y1, z1),
                                    Vector3::new(-1.0, y2, z2),
                                    Vector3::new(x3, y3, z3),
                                ];
                                out.push(Layout {
                                    points,
                                    current: points == current,
                                });
                            }
                        }
                    }
                }
            }
        }
    }
    if !out.iter().any(|l| l.current) {
        out.push(Layout {
            points: current,
            current: true,
        });
    }
    Ok(out)
}

/// The largest `m ∈ [0, cap]` for which `holds(m)` is known true with `holds` false within
/// `tol` above it: doubling from `first` (the growth at most [`MAX_GROWTH`] or half the
/// moment, whichever is larger) while `holds`
/// stays true (to at most `cap`, returned when `holds(cap)`), then bisection of the bracket
/// until it is narrower than `tol`. `holds(0)`
/// is assumed true (the caller checks it). Where `holds` is not monotone this is the first
/// boundary the doubling brackets.
pub fn reach(mut holds: impl FnMut(f64) -> bool, first: f64, cap: f64, tol: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, first.min(cap));
    loop {
        if !holds(hi) {
            break;
        }
        if hi >= cap {
            return cap;
        }
        lo = hi;
        hi = (hi * 2.0).min(hi + MAX_GROWTH.max(0.5 * hi)).min(cap);
    }
    while hi - lo > tol {
        let mid = 0.5 * (lo + hi);
        if holds(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The fixed parts of the problem: the load without its attachments, the crane at rest, the
/// wind and the bounds.
struct Setup {
    payload: Payload<f64>,
    hook: Vector3<f64>,
    drag: DragLoad<f64>,
    wind: Vector3<f64>,
    jib_head: Vector3<f64>,
    exits: [Vector3<f64>; 3],
    length: f64,
    pretension: f64,
    bounds: TensionBounds<f64>,
    yaws_deg: Vec<f64>,
    step_deg: f64,
}

/// One layout at one yaw.
#[derive(Debug, Clone, Copy)]
struct Row {
    yaw_deg: f64,
    held: Option<(HeldPose<f64>, Vector2<f64>)>,
    margin: f64,
    lean_deg: f64,
    range: Option<(f64, f64)>,
    wind_moment: f64,
}

impl Row {
    fn holdable(&self) -> bool {
        self.held.is_some() && self.margin >= 0.0
    }
    /// `min(−M−, M+)`.
    fn authority(&self) -> Option<f64> {
        self.range.map(|(lo, hi)| (-lo).min(hi))
    }
}

impl Setup {
    fn hold(&self, layout: &Layout) -> Result<RigidHold<f64>, ttas::Error> {
        Ok(RigidHold::new(self.payload, self.hook, layout.points)?
            .with_wind(self.drag, self.wind)?)
    }

    fn geometry(&self) -> (&Vector3<f64>, &[Vector3<f64>; 3], f64) {
        (&self.jib_head, &self.exits, self.length)
    }

    fn miss(&self, pose: &HeldPose<f64>) -> f64 {
        (pose.tensions - Vector3::repeat(self.pretension)).norm()
    }

    /// The held pose nearest the pretension at `yaw` \[rad\] from the tilt `start`.
    fn nearest(
        &self,
        hold: &RigidHold<f64>,
        yaw: f64,
        start: Vector2<f64>,
    ) -> Option<(HeldPose<f64>, Vector2<f64>)> {
        hold.nearest(self.geometry(), yaw, self.pretension, start, NEAREST_STEPS)
    }

    fn margin(&self, pose: &HeldPose<f64>) -> f64 {
        self.bounds.margin(&pose.tensions, pose.hoist_tension)
    }

    /// The drag's moment about the vertical through the hook at `pose` (at rest).
    fn wind_moment(&self, pose: &HeldPose<f64>) -> f64 {
        let rot = pose.attitude.to_rotation_matrix().into_inner();
        match self.drag.wrench(&rot, &Vector3::zeros(), &self.wind) {
            Ok(w) => {
                (pose.centre + rot * self.drag.centre_of_pressure() - pose.hook)
                    .cross(&w.force)
                    .z
            }
            Err(_) => f64::NAN,
        }
    }

    /// `[M−, M+]` at yaw `yaw` \[rad\] from the held tilt `tilt`.
    fn authority(&self, hold: &RigidHold<f64>, yaw: f64, tilt: Vector2<f64>) -> (f64, f64) {
        let side = |sign: f64| {
            // Each trial starts from the linear extrapolation of the tilts of the two largest
            // moments that held (the held tilt moves nearly linearly with the moment, and the
            // statics' fixed point cannot start far from it), failing that from the last.
            let (mut last, mut before) = ((0.0, tilt), None::<(f64, Vector2<f64>)>);
            let holds = |m: f64| {
                let Ok(h) = hold.with_external_moment(Vector3::new(0.0, 0.0, sign * m)) else {
                    return false;
                };
                let mut starts = Vec::with_capacity(2);
                if let Some((m0, t0)) = before {
                    starts.push(last.1 + (last.1 - t0) * ((m - last.0) / (last.0 - m0)));
                }
                starts.push(last.1);
                let found = starts.iter().find_map(|s| {
                    self.nearest(&h, yaw, *s)
                        .filter(|(pose, _)| self.margin(pose) >= 0.0)
                });
                match found {
                    Some((pose, t)) if self.margin(&pose) >= 0.0 => {
                        if m > last.0 {
                            before = Some(last);
                            last = (m, t);
                        }
                        true
                    }
                    _ => false,
                }
            };
            sign * reach(holds, FIRST_MOMENT, MAX_MOMENT, MOMENT_TOLERANCE)
        };
        (side(-1.0), side(1.0))
    }

    /// The held pose at `yaw` \[rad\] continued from the tilts at the two yaws before it on
    /// the path (`prev` the nearer): extrapolated through both, failing that from `prev`.
    fn continued(
        &self,
        hold: &RigidHold<f64>,
        yaw: f64,
        prev: Option<Vector2<f64>>,
        before: Option<Vector2<f64>>,
    ) -> Option<(HeldPose<f64>, Vector2<f64>)> {
        match (prev, before) {
            (Some(p), Some(b)) => self
                .nearest(hold, yaw, p + (p - b))
                .or_else(|| self.nearest(hold, yaw, p)),
            (Some(p), None) => self.nearest(hold, yaw, p),
            _ => None,
        }
    }

    /// Every yaw of one layout. The held pose at each yaw is the nearer to the pretension of
    /// the searches from zero tilt and continued along the yaw grid: forward from 0°, then
    /// (when the grid closes the circle) backward and forward again across 0°, each keeping
    /// the nearer pose; the authority is then found at every holdable yaw.
    fn sweep(&self, layout: &Layout) -> Result<Vec<Row>, ttas::Error> {
        let hold = self.hold(layout)?;
        let n = self.yaws_deg.len();
        let yaw = |k: usize| self.yaws_deg[k].to_radians();
        let mut held: Vec<Option<(HeldPose<f64>, Vector2<f64>)>> = Vec::with_capacity(n);
        for k in 0..n {
            let zero = self.nearest(&hold, yaw(k), Vector2::zeros());
            let tilt = |j: Option<usize>| {
                j.and_then(|j| held.get(j).copied().flatten())
                    .map(|h: (HeldPose<f64>, Vector2<f64>)| h.1)
            };
            let c = self.continued(
                &hold,
                yaw(k),
                tilt(k.checked_sub(1)),
                tilt(k.checked_sub(2)),
            );
            held.push(self.nearer(zero, c));
        }
        let closes = n > 2 && (self.yaws_deg[n - 1] + self.step_deg - 360.0).abs() < 1e-6;
        if closes {
            // Backward from the last yaw round to the first, then forward across 0°.
            let order: Vec<(usize, usize, usize)> = (0..n)
                .rev()
                .map(|k| (k, (k + 1) % n, (k + 2) % n))
                .chain((0..n).map(|k| (k, (k + n - 1) % n, (k + n - 2) % n)))
                .collect();
            for (k, p, b) in order {
                let c = self.continued(&hold, yaw(k), held[p].map(|h| h.1), held[b].map(|h| h.1));
                held[k] = self.nearer(held[k], c);
            }
        }
        let mut rows = Vec::with_capacity(n);
        for (k, held) in held.into_iter().enumerate() {
            let mut row = Row {
                yaw_deg: self.yaws_deg[k],
                held,
                margin: f64::NAN,
                lean_deg: f64::NAN,
                range: None,
                wind_moment: f64::NAN,
            };
            if let Some((pose, tilt)) = held {
                row.margin = self.margin(&pose);
                let rope = self.jib_head - pose.hook;
                row.lean_deg = rope.xy().norm().atan2(rope.z).to_degrees();
                row.wind_moment = self.wind_moment(&pose);
                if row.margin >= 0.0 {
                    row.range = Some(self.authority(&hold, yaw(k), tilt));
                }
            }
            rows.push(row);
        }
        Ok(rows)
    }

    /// The nearer to the pretension of two searches' poses.
    fn nearer(
        &self,
        a: Option<(HeldPose<f64>, Vector2<f64>)>,
        b: Option<(HeldPose<f64>, Vector2<f64>)>,
    ) -> Option<(HeldPose<f64>, Vector2<f64>)> {
        match (a, b) {
            (Some(x), Some(y)) => Some(if self.miss(&y.0) < self.miss(&x.0) {
                y
            } else {
                x
            }),
            (x, None) => x,
            (None, y) => y,
        }
    }
}

/// The holdable yaws of `rows` as intervals `(a, b)` \[deg\], joined across 0° when the grid
/// closes the circle (then `b` > 360°).
fn intervals(rows: &[Row], step_deg: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<f64> = None;
    for (k, r) in rows.iter().enumerate() {
        match (r.holdable(), open) {
            (true, None) => open = Some(r.yaw_deg),
            (false, Some(a)) => {
                out.push((a, rows[k - 1].yaw_deg));
                open = None;
            }
            _ => {}
        }
    }
    if let (Some(a), Some(last)) = (open, rows.last()) {
        out.push((a, last.yaw_deg));
    }
    let closes = rows
        .last()
        .is_some_and(|l| (l.yaw_deg + step_deg - 360.0).abs() < 1e-9);
    if closes && out.len() > 1 {
        let (first, last) = (out[0], out[out.len() - 1]);
        if first.0 == rows[0].yaw_deg && rows.last().is_some_and(|l| last.1 == l.yaw_deg) {
            out[0] = (last.0, first.1 + 360.0);
            out.pop();
        }
    }
    out
}

/// A figure's point: yaw \[deg\], margin \[N\], `min(−M−, M+)` \[N m\] where holdable.
type Point = (f64, f64, Option<f64>);

/// One layout's result.
struct Outcome {
    layout: Layout,
    rows: Vec<Row>,
    best: Option<usize>,
}

impl Outcome {
    fn best_row(&self) -> Option<&Row> {
        self.best.map(|k| &self.rows[k])
    }
    fn score(&self) -> f64 {
        self.best_row()
            .and_then(Row::authority)
            .unwrap_or(f64::NEG_INFINITY)
    }
}

/// Intervals as `a-b;c-d` (an interval across 0° as `350-10`).
fn interval_text(iv: &[(f64, f64)], sep: &str) -> String {
    iv.iter()
        .map(|(a, b)| format!("{a}-{}", b % 360.0))
        .collect::<Vec<_>>()
        .join(sep)
}

fn f(x: f64, digits: usize) -> String {
    if x.is_finite() {
        // + 0.0: a negative zero is written 0.
        format!("{:.digits$}", x + 0.0)
    } else {
        String::new()
    }
}

fn point_text(p: &Vector3<f64>) -> String {
    format!("({:.2}, {:.2}, {:.2})", p.x, p.y, p.z)
}

/// Runs the design sweep and writes the files.
pub fn run(cfg: Args) -> Result<(), CliError> {
    if cfg.t_min >= cfg.t_max {
        return Err(CliError::Usage(format!(
            "--t-min {} must be below --t-max {}",
            cfg.t_min, cfg.t_max
        )));
    }
    if cfg.yaw_step_deg > 360.0 {
        return Err(CliError::Usage("--yaw-step-deg: at most 360".into()));
    }
    let family = layouts(
        &cfg.end_y.0,
        &cfg.end_z.0,
        &cfg.mid_x.0,
        &cfg.mid_y.0,
        &cfg.mid_z.0,
    )?;
    let payload = Payload::new(25.0, 9.8).map_err(ttas::Error::from)?;
    let hoist_min = cfg.hoist_min_fraction * payload.mass() * payload.gravity();
    let bounds =
        TensionBounds::uniform(cfg.t_min, cfg.t_max, hoist_min).map_err(ttas::Error::from)?;
    let rest = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
    let jib_head = rest.jib_head.position;
    let hook = Vector3::new(0.0, 0.0, 0.6);
    let height = jib_head.z - cfg.rope_length - hook.z;
    let mean = MeanWind::new(
        cfg.wind_speed,
        cfg.wind_direction_deg.to_radians(),
        WindProfile::open_sea(),
    )
    .map_err(ttas::Error::from)?;
    let drag = DragLoad::new(Vector3::new(0.042, 0.48, 0.48), Vector3::new(0.1, 0.0, 0.0))
        .map_err(ttas::Error::from)?;
    let n_yaw = (360.0 / cfg.yaw_step_deg - 1e-9).ceil().max(1.0) as usize;
    let setup = Setup {
        payload,
        hook,
        drag,
        wind: match cfg.wind_profile {
            WindAt::Load => mean.unit() * cfg.wind_speed,
            WindAt::OpenSea => mean.velocity(height.max(0.0)),
        },
        jib_head,
        exits: rest.exits.map(|q| q.position),
        length: cfg.rope_length,
        pretension: cfg.pretension,
        bounds,
        step_deg: cfg.yaw_step_deg,
        yaws_deg: (0..n_yaw)
            .map(|k| ((k as f64 * cfg.yaw_step_deg) * 1e9).round() / 1e9)
            .collect(),
    };

    let start = Instant::now();
    let swept: Vec<Result<Vec<Row>, ttas::Error>> =
        family.par_iter().map(|l| setup.sweep(l)).collect();
    let elapsed = start.elapsed();
    let mut outcomes = Vec::with_capacity(family.len());
    for (layout, rows) in family.iter().zip(swept) {
        let rows = rows?;
        let best = rows
            .iter()
            .enumerate()
            .filter_map(|(k, r)| r.authority().map(|a| (k, a)))
            .fold(None, |b: Option<(usize, f64)>, (k, a)| match b {
                Some((_, ba)) if ba >= a => b,
                _ => Some((k, a)),
            })
            .map(|(k, _)| k);
        outcomes.push(Outcome {
            layout: *layout,
            rows,
            best,
        });
    }

    // The rows.
    let with = |suffix: &str| {
        let mut p = cfg.out.clone().into_os_string();
        p.push(suffix);
        PathBuf::from(p)
    };
    let csv_path = with(".csv");
    create_parent(&csv_path)?;
    let mut csv = CsvOut::create(
        &csv_path,
        "layout,name,a1x_m,a1y_m,a1z_m,a2x_m,a2y_m,a2z_m,a3x_m,a3y_m,a3z_m,yaw_deg,holdable,\
         margin_n,t1_n,t2_n,t3_n,hoist_n,roll_deg,pitch_deg,lean_deg,m_minus_nm,m_plus_nm,\
         wind_moment_nm,hook_x_m,hook_y_m,hook_z_m,centre_x_m,centre_y_m,centre_z_m,qw,qx,qy,qz",
    )?;
    let name = |l: &Layout| if l.current { "current" } else { "" };
    for (id, o) in outcomes.iter().enumerate() {
        let points: Vec<String> = o
            .layout
            .points
            .iter()
            .flat_map(|p| p.iter().map(|x| f(*x, 4)).collect::<Vec<_>>())
            .collect();
        for r in &o.rows {
            let mut rec = vec![id.to_string(), name(&o.layout).into()];
            rec.extend(points.iter().cloned());
            rec.push(f(r.yaw_deg, 3));
            rec.push(u8::from(r.holdable()).to_string());
            match r.held {
                Some((p, tilt)) => {
                    rec.push(f(r.margin, 6));
                    rec.extend(p.tensions.iter().map(|t| f(*t, 9)));
                    rec.push(f(p.hoist_tension, 9));
                    rec.push(f(tilt.x.to_degrees(), 9));
                    rec.push(f(tilt.y.to_degrees(), 9));
                    rec.push(f(r.lean_deg, 6));
                    let (lo, hi) = r.range.map_or((f64::NAN, f64::NAN), |x| x);
                    rec.push(f(lo, 4));
                    rec.push(f(hi, 4));
                    rec.push(f(r.wind_moment, 9));
                    rec.extend(p.hook.iter().map(|x| f(*x, 12)));
                    rec.extend(p.centre.iter().map(|x| f(*x, 12)));
                    let q = p.attitude.quaternion();
                    rec.extend([q.w, q.i, q.j, q.k].iter().map(|x| f(*x, 15)));
                }
                None => rec.extend(std::iter::repeat_n(String::new(), 21)),
            }
            csv.record(&rec)?;
        }
    }
    csv.finish()?;

    // The ranking.
    let mut order: Vec<usize> = (0..outcomes.len()).collect();
    order.sort_by(|&a, &b| outcomes[b].score().total_cmp(&outcomes[a].score()));
    let gust = cfg.gust_factor * cfg.gust_factor - 1.0;
    let summary_path = with("_summary.csv");
    let summary = order.iter().enumerate().map(|(rank, &id)| {
        let o = &outcomes[id];
        let mut rec = vec![
            (rank + 1).to_string(),
            id.to_string(),
            name(&o.layout).into(),
        ];
        rec.extend(
            o.layout
                .points
                .iter()
                .flat_map(|p| p.iter().map(|x| f(*x, 4)).collect::<Vec<_>>()),
        );
        rec.push(interval_text(&intervals(&o.rows, cfg.yaw_step_deg), ";"));
        let holdable = o.rows.iter().filter(|r| r.holdable()).count();
        rec.push(f(holdable as f64 * cfg.yaw_step_deg, 3));
        match o.best_row() {
            Some(r) => {
                let (lo, hi) = r.range.unwrap_or((f64::NAN, f64::NAN));
                let extra = gust * r.wind_moment;
                rec.extend([
                    f(r.yaw_deg, 3),
                    f(r.margin, 4),
                    f(r.lean_deg, 4),
                    f(lo, 4),
                    f(hi, 4),
                    f(r.authority().unwrap_or(f64::NAN), 4),
                    f(r.wind_moment, 4),
                    f(extra, 4),
                    u8::from(lo <= extra && extra <= hi).to_string(),
                    u8::from(lo <= -r.wind_moment && -r.wind_moment <= hi).to_string(),
                ]);
            }
            None => rec.extend(std::iter::repeat_n(String::new(), 10)),
        }
        rec
    });
    write_table(
        &summary_path,
        "rank,layout,name,a1x_m,a1y_m,a1z_m,a2x_m,a2y_m,a2z_m,a3x_m,a3y_m,a3z_m,\
         holdable_yaws_deg,holdable_span_deg,best_yaw_deg,margin_n,lean_deg,m_minus_nm,m_plus_nm,\
         authority_nm,wind_moment_nm,gust_extra_nm,covers_gust,covers_calm",
        summary,
    )?;

    // The figure: the current layout and the best three.
    let current = outcomes.iter().position(|o| o.layout.current);
    let mut shown: Vec<usize> = order
        .iter()
        .copied()
        .filter(|&i| Some(i) != current)
        .take(3)
        .collect();
    shown.extend(current);
    let svg_path = with(".svg");
    let lines: Vec<(String, Vec<Point>)> = shown
        .iter()
        .map(|&i| {
            let o = &outcomes[i];
            let label = if o.layout.current {
                "current".to_string()
            } else {
                let p = &o.layout.points;
                format!(
                    "layout {i}: {} {} {}",
                    point_text(&p[0]),
                    point_text(&p[1]),
                    point_text(&p[2])
                )
            };
            let pts = o
                .rows
                .iter()
                .filter(|r| r.held.is_some())
                .map(|r| (r.yaw_deg, r.margin, r.authority()))
                .collect();
            (label, pts)
        })
        .collect();
    figure(&svg_path, |file| {
        let root = SVGBackend::new(file, (900, 700)).into_drawing_area();
        root.fill(&WHITE)?;
        let (top, bottom) = root.split_vertically(350);
        let finite = |v: f64| v.is_finite().then_some(v);
        let span = |g: &dyn Fn(&Point) -> Option<f64>| {
            lines
                .iter()
                .flat_map(|(_, p)| p.iter().filter_map(g))
                .fold((0.0_f64, 1.0_f64), |(a, b), v| (a.min(v), b.max(v)))
        };
        let (m_lo, m_hi) = span(&|p| finite(p.1));
        let (a_lo, a_hi) = span(&|p| p.2);
        for (area, (lo, hi), what, desc) in [
            (&top, (m_lo.max(-150.0), m_hi), 0, "margin [N]"),
            (&bottom, (a_lo, a_hi), 1, "min(-M-, M+) [N m]"),
        ] {
            let mut chart = ChartBuilder::on(area)
                .caption(
                    if what == 0 {
                        "Held pose nearest the pretension: margin"
                    } else {
                        "Yaw authority (holdable yaws)"
                    },
                    ("sans-serif", 16),
                )
                .margin(10)
                .x_label_area_size(35)
                .y_label_area_size(55)
                .build_cartesian_2d(0.0..360.0, lo..hi * 1.05)?;
            chart
                .configure_mesh()
                .x_desc("yaw [deg]")
                .y_desc(desc)
                .draw()?;
            for (k, (label, pts)) in lines.iter().enumerate() {
                let colour = Palette99::pick(k).to_rgba();
                let series = pts.iter().filter_map(|p| {
                    let v = if what == 0 { finite(p.1) } else { p.2 };
                    v.map(|v| Circle::new((p.0, v.max(lo)), 2, colour.filled()))
                });
                chart
                    .draw_series(series)?
                    .label(label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 3, colour.filled()));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE)
                .border_style(BLACK)
                .draw()?;
        }
        root.present()?;
        Ok(())
    })?;

    // The table.
    println!(
        "heading_design: {} layouts × {} yaws ({}° steps), l = {} m, wind {} m/s towards {}° \
         ({:.3} m/s at the load, z = {:.2} m), T0 = {} N, T ∈ [{}, {}] N, F_R ≥ {:.2} N ({:.2} s)",
        outcomes.len(),
        setup.yaws_deg.len(),
        cfg.yaw_step_deg,
        cfg.rope_length,
        cfg.wind_speed,
        cfg.wind_direction_deg,
        setup.wind.norm(),
        height,
        cfg.pretension,
        cfg.t_min,
        cfg.t_max,
        hoist_min,
        elapsed.as_secs_f64()
    );
    println!(
        "  {:>4} {:>5}  {:<20} {:<20} {:<20} {:>16} {:>6} {:>7} {:>6} {:>17} {:>8} {:>6}",
        "rank",
        "id",
        "line 1",
        "line 2",
        "line 3",
        "holdable [deg]",
        "best",
        "margin",
        "lean",
        "[M-, M+] [N m]",
        "M_w",
        "gust ok"
    );
    let mut table: Vec<usize> = order.iter().copied().take(10).collect();
    if let Some(c) = current {
        if !table.contains(&c) {
            table.push(c);
        }
    }
    for &id in &table {
        let o = &outcomes[id];
        let rank = order.iter().position(|&x| x == id).unwrap_or(0) + 1;
        let iv = interval_text(&intervals(&o.rows, cfg.yaw_step_deg), ",");
        let p = &o.layout.points;
        let tail = match o.best_row() {
            Some(r) => {
                let (lo, hi) = r.range.unwrap_or((f64::NAN, f64::NAN));
                let extra = gust * r.wind_moment;
                format!(
                    "{:>6} {:>7.2} {:>6.2} {:>17} {:>8.3} {:>6}",
                    r.yaw_deg,
                    r.margin,
                    r.lean_deg,
                    format!("[{lo:.2}, {hi:.2}]"),
                    r.wind_moment + 0.0,
                    if lo <= extra && extra <= hi {
                        "yes"
                    } else {
                        "no"
                    }
                )
            }
            None => "   (no holdable yaw)".into(),
        };
        println!(
            "  {rank:>4} {id:>5}{} {:<20} {:<20} {:<20} {:>16} {tail}",
            if o.layout.current { "*" } else { " " },
            point_text(&p[0]),
            point_text(&p[1]),
            point_text(&p[2]),
            if iv.is_empty() { "-".into() } else { iv },
        );
    }
    println!("  (* the current layout; M_w the wind's yaw moment at the best yaw, \"gust ok\": [M-, M+] covers {gust:.2} M_w)");
    println!(
        "  wrote {}, {} and {}",
        csv_path.display(),
        summary_path.display(),
        svg_path.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn the_family_holds_every_combination_and_the_current_layout() {
        let fam = layouts(
            &[0.0],
            &[-0.1, 0.0, 0.1],
            &[-1.0, 0.0, 1.0],
            &[-0.1, 0.1],
            &[0.0],
        )
        .unwrap();
        // 1 × 3 × 1 × 3 × 3 × 2 × 1, the current layout among them (y3 = 0.1, x3 = 0, z = 0).
        assert_eq!(fam.len(), 54);
        assert_eq!(fam.iter().filter(|l| l.current).count(), 1);
        for l in &fam {
            assert_eq!((l.points[0].x, l.points[1].x), (1.0, -1.0));
            for p in &l.points {
                for k in 0..3 {
                    assert!(p[k].abs() <= HALF_SIDES[k]);
                }
            }
        }
        // The last coordinate varies fastest; no duplicates.
        assert_eq!(fam[0].points[2], Vector3::new(-1.0, -0.1, 0.0));
        assert_eq!(fam[1].points[2], Vector3::new(-1.0, 0.1, 0.0));
        for (i, a) in fam.iter().enumerate() {
            assert!(fam[i + 1..].iter().all(|b| b.points != a.points));
        }
        // A grid that misses it: appended, last.
        let fam = layouts(&[0.1], &[0.0], &[0.5], &[0.1], &[0.1]).unwrap();
        assert_eq!(fam.len(), 2);
        assert!(fam[1].current && !fam[0].current);
        assert_eq!(fam[1].points, CURRENT.map(Vector3::from));
        // Outside the box: refused, the flag named.
        let e = layouts(&[0.0], &[0.0], &[1.5], &[0.1], &[0.0]).unwrap_err();
        assert!(e.to_string().contains("--mid-x"), "{e}");
        let e = layouts(&[0.2], &[0.0], &[0.0], &[0.1], &[0.0]).unwrap_err();
        assert!(e.to_string().contains("--end-y"), "{e}");
    }

    #[test]
    fn reach_finds_the_threshold_within_the_tolerance() {
        for limit in [0.0004, 0.3, 1.0, 3.21, 100.0, 1000.5] {
            let mut calls = 0;
            let m = reach(
                |m| {
                    calls += 1;
                    m <= limit
                },
                FIRST_MOMENT,
                MAX_MOMENT,
                MOMENT_TOLERANCE,
            );
            // The held end: at or below the threshold, within the tolerance.
            assert!(m <= limit && limit - m <= MOMENT_TOLERANCE, "{limit}: {m}");
            assert!(calls <= 40, "{calls}");
        }
        // Holds all the way: the cap.
        assert_eq!(reach(|_| true, 1.0, 64.0, 1e-3), 64.0);
        // Holds nowhere above zero: zero.
        assert_eq!(reach(|m| m <= 0.0, 1.0, 64.0, 1e-3), 0.0);
    }

    fn row(yaw_deg: f64, ok: bool) -> Row {
        let pose = HeldPose {
            hook: Vector3::zeros(),
            centre: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            tensions: Vector3::zeros(),
            hoist_tension: 1.0,
        };
        Row {
            yaw_deg,
            held: Some((pose, Vector2::zeros())),
            margin: if ok { 1.0 } else { -1.0 },
            lean_deg: 0.0,
            range: None,
            wind_moment: 0.0,
        }
    }

    #[test]
    fn intervals_join_across_zero_on_a_closed_circle() {
        let rows: Vec<Row> = (0..8)
            .map(|k| {
                row(
                    45.0 * k as f64,
                    [true, false, true, true, false, false, true, true][k],
                )
            })
            .collect();
        assert_eq!(intervals(&rows, 45.0), vec![(270.0, 360.0), (90.0, 135.0)]);
        assert_eq!(interval_text(&intervals(&rows, 45.0), ";"), "270-0;90-135");
        // Not closed (the grid stops short of 360 − step): not joined.
        assert_eq!(
            intervals(&rows[..7], 45.0),
            vec![(0.0, 0.0), (90.0, 135.0), (270.0, 270.0)]
        );
    }
}
