//! A run's output, in one place for every front end: the columns of a trajectory (each
//! column's name, unit, long name and its value from a [`Sample`] or a rigid payload's
//! [`Pose`]) and the run's logged events (tension saturation and winch speed limit, each a
//! start and an end, and the run's end).
//!
//! The point-mass columns are, after the time `t` \[s\]:
//!
//! ```text
//! theta, psi [rad], theta_dot, psi_dot [rad/s]   rope angles (inertial frame) and rates
//! xP, yP, zP [m]                                 the payload (a rigid body's centre of mass)
//! F_R [N]                                        the hoist tension
//! L1, L2, L3 [m]                                 the tagline lengths
//! T1, T2, T3 [N]                                 the actual tagline tensions
//! C1, C2, C3 [N]                                 the commanded tensions
//! ```
//!
//! A run on elastic taglines has the paid-out lengths as well ([`PAY_OUT_COLUMNS`]).
//!
//! A rigid payload adds its attitude ([`POSE_COLUMNS`]): the yaw (unwrapped along the run by
//! [`PoseColumns`]) and its rate, roll and pitch (`R = Rz(yaw) Ry(pitch) Rx(roll)`), the unit
//! quaternion `(w, x, y, z)` (body to inertial) and the body angular velocity.
//!
//! The events are detected on the controller samples ([`EventDetector`], no allocation): a
//! line's command at or beyond a tension bound (`c ≤ T_min` or `c ≥ T_max`, when the law uses
//! the bounds) starts a saturation, the command back inside ends it; a winch rate with
//! `|L̇_i| > v_max` starts a speed-limit interval. [`stop_event`] closes the log with the run's
//! end. With `std`, [`EventLog`] collects them.
//!
//! [`run_observed`] runs a plant of either payload model to its end handing every sample and
//! the pose (of a rigid payload) to an observer: what a trajectory's rows are made of.

use super::any_plant::AnyPlant;
use super::config::{LawEvaluation, SimConfig};
use super::plant::Advance;
use super::report::{SimError, SimReport, StopReason};
use super::sample::Sample;
use crate::control::TensionLaw;
use crate::scalar::Scalar;
use crate::ship::ShipMotionSource;
use crate::statics::TensionBounds;
use crate::swing::{unwrap_angle, Pose};

/// One output column: its name (the trajectory file's header), unit and long name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// The name (`"theta"`).
    pub name: &'static str,
    /// The unit (`"rad"`).
    pub unit: &'static str,
    /// What it is, in words.
    pub long_name: &'static str,
}

const fn col(name: &'static str, unit: &'static str, long_name: &'static str) -> Column {
    Column {
        name,
        unit,
        long_name,
    }
}

/// The time column (the sample's time \[s\]).
pub const TIME_COLUMN: Column = col("t", "s", "time");

/// The columns of every payload model after the time, in the order of [`sample_values`].
///
/// # Example
/// ```
/// use ttas::simulation::columns::{SAMPLE_COLUMNS, TIME_COLUMN};
/// let header: Vec<&str> = std::iter::once(TIME_COLUMN).chain(SAMPLE_COLUMNS).map(|c| c.name).collect();
/// assert_eq!(header.join(","), "t,theta,psi,theta_dot,psi_dot,xP,yP,zP,F_R,L1,L2,L3,T1,T2,T3,C1,C2,C3");
/// assert_eq!(SAMPLE_COLUMNS[7].unit, "N");
/// ```
pub const SAMPLE_COLUMNS: [Column; 17] = [
    col("theta", "rad", "rope angle theta (inertial frame)"),
    col("psi", "rad", "rope angle psi (inertial frame)"),
    col("theta_dot", "rad/s", "rate of theta"),
    col("psi_dot", "rad/s", "rate of psi"),
    col("xP", "m", "payload position x (inertial)"),
    col("yP", "m", "payload position y (inertial)"),
    col("zP", "m", "payload position z (inertial)"),
    col("F_R", "N", "hoist rope tension"),
    col("L1", "m", "tagline 1 length"),
    col("L2", "m", "tagline 2 length"),
    col("L3", "m", "tagline 3 length"),
    col("T1", "N", "tagline 1 tension (actual)"),
    col("T2", "N", "tagline 2 tension (actual)"),
    col("T3", "N", "tagline 3 tension (actual)"),
    col("C1", "N", "tagline 1 tension (commanded)"),
    col("C2", "N", "tagline 2 tension (commanded)"),
    col("C3", "N", "tagline 3 tension (commanded)"),
];

/// A rigid payload's attitude columns, after [`SAMPLE_COLUMNS`], in the order of
/// [`pose_values`].
///
/// # Example
/// ```
/// use ttas::simulation::columns::POSE_COLUMNS;
/// assert_eq!(POSE_COLUMNS.map(|c| c.name).join(","), "yaw,yaw_rate,roll,pitch,qw,qx,qy,qz,wx,wy,wz");
/// ```
pub const POSE_COLUMNS: [Column; 11] = [
    col("yaw", "rad", "payload yaw (unwrapped)"),
    col("yaw_rate", "rad/s", "rate of the payload yaw"),
    col("roll", "rad", "payload roll (z-y-x Euler angles)"),
    col("pitch", "rad", "payload pitch (z-y-x Euler angles)"),
    col("qw", "1", "attitude quaternion w (body to inertial)"),
    col("qx", "1", "attitude quaternion x (body to inertial)"),
    col("qy", "1", "attitude quaternion y (body to inertial)"),
    col("qz", "1", "attitude quaternion z (body to inertial)"),
    col("wx", "rad/s", "body angular velocity x (body axes)"),
    col("wy", "rad/s", "body angular velocity y (body axes)"),
    col("wz", "rad/s", "body angular velocity z (body axes)"),
];

/// The elastic taglines' columns ([`Actuators::Elastic`](super::Actuators::Elastic) only, after
/// the others), in the order of [`pay_out_values`]: each line's paid-out (unstretched)
/// length.
///
/// # Example
/// ```
/// use ttas::simulation::columns::PAY_OUT_COLUMNS;
/// assert_eq!(PAY_OUT_COLUMNS.map(|c| c.name).join(","), "pay_out_1,pay_out_2,pay_out_3");
/// ```
pub const PAY_OUT_COLUMNS: [Column; 3] = [
    col("pay_out_1", "m", "tagline 1 paid-out (unstretched) length"),
    col("pay_out_2", "m", "tagline 2 paid-out (unstretched) length"),
    col("pay_out_3", "m", "tagline 3 paid-out (unstretched) length"),
];

/// The values of [`PAY_OUT_COLUMNS`] of one sample: `None` unless the run is on elastic
/// taglines (its columns are then left out).
///
/// # Example
/// ```
/// use ttas::{crane::Crane, payload::Payload, ship::ShipMotion};
/// use ttas::simulation::{columns::pay_out_values, Plant, SimConfig};
/// use ttas::swing::{ElasticRope, ElasticTaglines, HoistProfile, SwingModel, SwingState};
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, ShipMotion::at_rest());
/// let lines = ElasticTaglines::new(ElasticRope::new(2e5, 0.0)?, 1e-3, 1.0)?;
/// let mut plant = Plant::new(model.clone(), SwingState::zeros(), &SimConfig::<f64>::paper(1.0)?)?;
/// assert_eq!(pay_out_values(&plant.command([20.0; 3])), None);
/// let cfg = SimConfig::<f64>::paper(1.0)?.with_taglines(lines);
/// let mut plant = Plant::new(model, SwingState::zeros(), &cfg)?;
/// let s = plant.command([20.0; 3]);
/// let pay = pay_out_values(&s).unwrap();
/// // Paid out a little short of the line: the stretch pulls with the command.
/// assert!((0..3).all(|i| pay[i] < s.lengths[i] && (s.tensions[i] - 20.0).abs() < 1e-6));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use]
pub fn pay_out_values<T: Scalar>(s: &Sample<T>) -> Option<[T; 3]> {
    s.pay_out
}

/// The values of [`SAMPLE_COLUMNS`] of one sample, in order (the time is `s.t`).
///
/// # Example
/// ```
/// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
/// use ttas::simulation::{Plant, SimConfig};
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let config = SimConfig::paper(1.0)?; // bounds [0, 150] N, speed limit 2 m/s
/// let mut plant = Plant::new(model, SwingState::zeros(), &config)?;
/// use ttas::simulation::columns::sample_values;
/// let s = plant.command([1.0, 2.0, 3.0]);
/// let v = sample_values(&s);
/// assert_eq!(v[7], s.hoist_tension);
/// assert_eq!(&v[14..], &[1.0, 2.0, 3.0]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use]
pub fn sample_values<T: Scalar>(s: &Sample<T>) -> [T; 17] {
    let q = &s.swing;
    let p = &s.payload;
    [
        q[0],
        q[1],
        q[2],
        q[3],
        p.x,
        p.y,
        p.z,
        s.hoist_tension,
        s.lengths[0],
        s.lengths[1],
        s.lengths[2],
        s.tensions[0],
        s.tensions[1],
        s.tensions[2],
        s.commands[0],
        s.commands[1],
        s.commands[2],
    ]
}

/// The values of [`POSE_COLUMNS`] of one pose, `yaw` the yaw to write (unwrapped by the
/// caller, [`PoseColumns`]).
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use ttas::simulation::columns::pose_values;
/// let pose = ttas::swing::Pose { position: Vector3::zeros(), velocity: Vector3::zeros(),
///     attitude: UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3_f64),
///     angular_velocity: Vector3::new(0.0, 0.0, 0.4) };
/// let v = pose_values(&pose, pose.yaw());
/// assert!((v[0] - 0.3).abs() < 1e-12 && (v[2] - 0.1).abs() < 1e-12 && (v[3] + 0.2).abs() < 1e-12);
/// assert_eq!(v[10], 0.4);
/// ```
#[must_use]
pub fn pose_values<T: Scalar>(p: &Pose<T>, yaw: T) -> [T; 11] {
    let (roll, pitch, _) = p.attitude.euler_angles();
    let q = p.attitude.quaternion();
    let w = p.angular_velocity;
    [
        yaw,
        p.yaw_rate(),
        roll,
        pitch,
        q.w,
        q.i,
        q.j,
        q.k,
        w.x,
        w.y,
        w.z,
    ]
}

/// The attitude columns along a run: [`pose_values`] with the yaw unwrapped from one row to
/// the next ([`unwrap_angle`]), so it runs on past ±π.
///
/// # Example
/// ```
/// use nalgebra::{UnitQuaternion, Vector3};
/// use ttas::simulation::columns::PoseColumns;
/// let pose = |yaw: f64| ttas::swing::Pose { position: Vector3::zeros(), velocity: Vector3::zeros(),
///     attitude: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw),
///     angular_velocity: Vector3::zeros() };
/// let mut cols = PoseColumns::new();
/// assert!((cols.values(&pose(3.1))[0] - 3.1).abs() < 1e-12);
/// // The wrapped yaw jumps to −3.1; the column goes on past π.
/// let next = cols.values(&pose(3.2))[0];
/// assert!((next - 3.2).abs() < 1e-12, "{next}");
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct PoseColumns<T: Scalar> {
    yaw: Option<T>,
}

impl<T: Scalar> PoseColumns<T> {
    /// Before the first row.
    #[must_use]
    pub fn new() -> Self {
        Self { yaw: None }
    }

    /// The next row's attitude columns.
    pub fn values(&mut self, p: &Pose<T>) -> [T; 11] {
        let y = match self.yaw {
            Some(prev) => unwrap_angle(prev, p.yaw()),
            None => p.yaw(),
        };
        self.yaw = Some(y);
        pose_values(p, y)
    }
}

/// What a logged event is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventKind {
    /// A line's command reached a tension bound.
    SaturationStart,
    /// A line's command back inside the bounds.
    SaturationEnd,
    /// A winch's rate beyond the speed limit.
    SpeedLimitStart,
    /// A winch's rate back within the speed limit.
    SpeedLimitEnd,
    /// The run reached its duration.
    Finished,
    /// The run stopped at a slack (inextensible) hoist rope.
    SlackRope,
    /// The run stopped at singular coordinates.
    Singular,
}

impl EventKind {
    /// Its name in an event log (`"saturation_start"`, …, `"slack_rope"`, `"singular"`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::SaturationStart => "saturation_start",
            Self::SaturationEnd => "saturation_end",
            Self::SpeedLimitStart => "speed_limit_start",
            Self::SpeedLimitEnd => "speed_limit_end",
            Self::Finished => "finished",
            Self::SlackRope => "slack_rope",
            Self::Singular => "singular",
        }
    }
}

/// One logged event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event<T: Scalar> {
    /// When \[s\] (a sample's time; the run's end for the last event).
    pub t: T,
    /// What.
    pub kind: EventKind,
    /// The tagline (1..=3), for an event about one.
    pub line: Option<u8>,
    /// The command \[N\] (saturation), the rate \[m/s\] (speed limit), the end time \[s\]
    /// (finished), the hoist tension \[N\] (slack rope) or ψ \[rad\] (singular).
    pub value: T,
}

/// Turns each controller sample's conditions into start and end events (no allocation).
///
/// # Example
/// ```
/// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
/// use ttas::simulation::{Plant, SimConfig};
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let config = SimConfig::paper(1.0)?; // bounds [0, 150] N, speed limit 2 m/s
/// let mut plant = Plant::new(model, SwingState::zeros(), &config)?;
/// use ttas::simulation::columns::{EventDetector, EventKind};
/// let mut d = EventDetector::new(&config, true);
/// let mut s = plant.command([150.0, 30.0, 30.0]);
/// let mut seen = Vec::new();
/// d.sample(&s, |e| seen.push(e));
/// assert_eq!((seen[0].kind, seen[0].line, seen[0].value), (EventKind::SaturationStart, Some(1), 150.0));
/// s.commands[0] = 100.0;
/// s.rates[2] = -2.5;
/// d.sample(&s, |e| seen.push(e));
/// assert_eq!(seen[1].kind, EventKind::SaturationEnd);
/// assert_eq!((seen[2].kind, seen[2].line), (EventKind::SpeedLimitStart, Some(3)));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct EventDetector<T: Scalar> {
    law_uses_bounds: bool,
    bounds: TensionBounds<T>,
    speed_limit: T,
    saturated: [bool; 3],
    fast: [bool; 3],
}

impl<T: Scalar> EventDetector<T> {
    /// For a run of `config` (its tension bounds and speed limit) under a law that uses the
    /// bounds or not (`AnyLaw::uses_bounds`: a law that ignores them has no saturation
    /// events).
    #[must_use]
    pub fn new(config: &SimConfig<T>, law_uses_bounds: bool) -> Self {
        Self {
            law_uses_bounds,
            bounds: config.bounds(),
            speed_limit: config.speed_limit(),
            saturated: [false; 3],
            fast: [false; 3],
        }
    }

    /// The events of the next sample, each handed to `emit` (line by line: saturation, then
    /// speed limit).
    pub fn sample(&mut self, s: &Sample<T>, mut emit: impl FnMut(Event<T>)) {
        let (lo, hi) = (self.bounds.t_min(), self.bounds.t_max());
        for i in 0..3 {
            // At most three lines: the index fits.
            #[allow(clippy::cast_possible_truncation)]
            let line = Some(i as u8 + 1);
            if self.law_uses_bounds {
                let c = s.commands[i];
                let sat = c <= lo[i] || c >= hi[i];
                if sat != self.saturated[i] {
                    self.saturated[i] = sat;
                    emit(Event {
                        t: s.t,
                        kind: if sat {
                            EventKind::SaturationStart
                        } else {
                            EventKind::SaturationEnd
                        },
                        line,
                        value: c,
                    });
                }
            }
            let fast = s.rates[i].abs() > self.speed_limit;
            if fast != self.fast[i] {
                self.fast[i] = fast;
                emit(Event {
                    t: s.t,
                    kind: if fast {
                        EventKind::SpeedLimitStart
                    } else {
                        EventKind::SpeedLimitEnd
                    },
                    line,
                    value: s.rates[i],
                });
            }
        }
    }
}

/// The run's last event: its end (`report.t_end`) and why — finished (value: the end time),
/// a slack rope (the last sample's hoist tension) or singular coordinates (its ψ); `last` the
/// run's last sample (0 without one).
///
/// # Example
/// ```
/// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
/// use ttas::simulation::{Plant, SimConfig};
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let config = SimConfig::paper(1.0)?; // bounds [0, 150] N, speed limit 2 m/s
/// let mut plant = Plant::new(model, SwingState::zeros(), &config)?;
/// use ttas::simulation::columns::{stop_event, EventKind};
/// plant.step([30.0; 3])?;
/// let e = stop_event(&plant.report(), Some(plant.sample()));
/// let t = plant.report().t_end;
/// assert_eq!((e.t, e.kind, e.line, e.value), (t, EventKind::Finished, None, t));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use]
pub fn stop_event<T: Scalar>(report: &SimReport<T>, last: Option<&Sample<T>>) -> Event<T> {
    let (kind, value) = match report.stop {
        StopReason::Finished => (EventKind::Finished, report.t_end),
        StopReason::SlackRope { .. } => (
            EventKind::SlackRope,
            last.map_or(T::zero(), |s| s.hoist_tension),
        ),
        StopReason::Singular { .. } => {
            (EventKind::Singular, last.map_or(T::zero(), |s| s.swing[1]))
        }
    };
    Event {
        t: report.t_end,
        kind,
        line: None,
        value,
    }
}

/// A run's events collected ([`EventDetector`] on every sample, [`stop_event`] at the end).
///
/// # Example
/// ```
/// use ttas::{crane::Crane, payload::Payload, ship::SineExcitation};
/// use ttas::simulation::{Plant, SimConfig};
/// use ttas::swing::{HoistProfile, SwingModel, SwingState};
/// let model = SwingModel::new(Crane::paper(), Payload::paper(),
///     HoistProfile::constant(1.2)?, SineExcitation::paper_condition(1)?);
/// let config = SimConfig::paper(1.0)?; // bounds [0, 150] N, speed limit 2 m/s
/// let mut plant = Plant::new(model, SwingState::zeros(), &config)?;
/// use ttas::simulation::columns::EventLog;
/// let mut log = EventLog::new(&config, true);
/// log.sample(&plant.command([30.0, 0.0, 30.0]));
/// plant.advance()?;
/// log.finish(&plant.report(), Some(plant.sample()));
/// let kinds: Vec<_> = log.events().iter().map(|e| e.kind.name()).collect();
/// assert_eq!(kinds, ["saturation_start", "finished"]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[cfg(feature = "std")]
#[derive(Debug, Clone)]
pub struct EventLog<T: Scalar> {
    detector: EventDetector<T>,
    events: Vec<Event<T>>,
}

#[cfg(feature = "std")]
impl<T: Scalar> EventLog<T> {
    /// Empty, for a run of `config` ([`EventDetector::new`]).
    #[must_use]
    pub fn new(config: &SimConfig<T>, law_uses_bounds: bool) -> Self {
        Self {
            detector: EventDetector::new(config, law_uses_bounds),
            events: Vec::new(),
        }
    }

    /// The events of the next sample.
    pub fn sample(&mut self, s: &Sample<T>) {
        let events = &mut self.events;
        self.detector.sample(s, |e| events.push(e));
    }

    /// Closes the log with the run's end ([`stop_event`]).
    pub fn finish(&mut self, report: &SimReport<T>, last: Option<&Sample<T>>) {
        self.events.push(stop_event(report, last));
    }

    /// The events so far, in order.
    #[must_use]
    pub fn events(&self) -> &[Event<T>] {
        &self.events
    }
}

/// Runs `plant` under `law` for the configuration's duration, handing `observer` every
/// controller sample (and a located event's final sample) with the payload's pose (`None` for
/// the point mass), and returns the report. The point mass (and any continuously evaluated
/// law) runs through [`AnyPlant::run_to_end`] itself; a rigid payload one sample and one
/// interval at a time ([`AnyPlant::run`] for no interval samples the law, observes and checks
/// a holding stop; [`AnyPlant::advance`] integrates), so the observer sees each sample's pose.
/// The samples are the engine's: the same as `run_to_end`'s, bit for bit.
///
/// # Errors
/// As [`AnyPlant::run`]; [`SimError::Unsupported`] for a rigid payload under a continuously
/// evaluated law.
///
/// # Example
/// ```
/// use ttas::spec::PlantSpec;
/// let text = r#"
///     [simulation]
///     duration = 0.2
///     [payload]
///     model = "rigid"
///     mass = 400.0
///     box_sides = [6.0, 0.4, 0.4]
///     hook = [0.0, 0.0, 0.5]
///     attachments = [[3.0, 0.0, 0.0], [-3.0, 0.0, 0.0], [0.0, 0.2, 0.0]]
///     [hoist]
///     kind = "constant"
///     length = 1.5
///     [ship]
///     kind = "sine"
///     condition = 1
///     [controller]
///     kind = "pretension"
///     tension = 30.0
/// "#;
/// let spec: PlantSpec = toml::from_str(text)?;
/// let mut built = spec.build(std::path::Path::new("."))?;
/// let mut plant = built.plant()?;
/// let mut rows = 0;
/// let report = ttas::simulation::columns::run_observed(&mut plant, &mut built.law, &mut |_s, pose| {
///     assert!(pose.is_some());
///     rows += 1;
/// })?;
/// assert_eq!(rows, 11);
/// assert!((report.t_end - 0.2).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn run_observed<T, S, L, O>(
    plant: &mut AnyPlant<T, S>,
    law: &mut L,
    observer: &mut O,
) -> Result<SimReport<T>, SimError>
where
    T: Scalar,
    S: ShipMotionSource<T>,
    L: TensionLaw<T> + ?Sized,
    O: FnMut(&Sample<T>, Option<Pose<T>>) + ?Sized,
{
    if plant.pose().is_none() {
        return plant.run_to_end(law, &mut |s: &Sample<T>| observer(s, None));
    }
    if plant.config().law_evaluation() == LawEvaluation::Continuous {
        return Err(SimError::Unsupported {
            setting: "simulation.law = \"continuous\"",
            with: "the rigid payload's run observed sample by sample",
        });
    }
    let intervals = plant.intervals();
    loop {
        let mut sampled: Option<Sample<T>> = None;
        plant.run(law, 0, &mut |s: &Sample<T>| sampled = Some(*s))?;
        if let Some(s) = sampled {
            observer(&s, plant.pose());
        }
        if plant.stopped().is_some() || plant.steps() >= intervals {
            break;
        }
        if let Advance::Event(_) = plant.advance()? {
            observer(plant.sample(), plant.pose());
        }
    }
    Ok(plant.report())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::SineExcitation;
    use crate::simulation::Plant;
    use crate::swing::{HoistProfile, SwingModel, SwingState};

    fn plant_sample(c: [f64; 3]) -> (SimConfig<f64>, Sample<f64>) {
        let model = SwingModel::new(
            Crane::paper(),
            Payload::paper(),
            HoistProfile::constant(1.2).unwrap(),
            SineExcitation::paper_condition(1).unwrap(),
        );
        let config = SimConfig::paper(1.0).unwrap();
        let mut plant = Plant::new(model, SwingState::zeros(), &config).unwrap();
        let s = plant.command(c);
        (config, s)
    }

    #[test]
    fn a_law_that_ignores_the_bounds_has_no_saturation_events() {
        let (config, s) = plant_sample([0.0, 150.0, 30.0]);
        let mut n = 0;
        EventDetector::new(&config, false).sample(&s, |_| n += 1);
        assert_eq!(n, 0);
        // With the bounds: a command at either bound (0 is T_min) starts a saturation.
        let mut lines: Vec<u8> = Vec::new();
        EventDetector::new(&config, true).sample(&s, |e| {
            assert_eq!(e.kind, EventKind::SaturationStart);
            lines.push(e.line.unwrap());
        });
        assert_eq!(lines, [1, 2]);
    }

    #[test]
    fn a_held_condition_gives_one_start_and_one_end() {
        let (config, mut s) = plant_sample([30.0; 3]);
        let mut d = EventDetector::new(&config, true);
        let mut kinds = Vec::new();
        for rate in [0.0, 2.5, 3.0, -2.1, 1.0, 1.0] {
            s.rates[1] = rate;
            d.sample(&s, |e| kinds.push((e.kind, e.line)));
        }
        assert_eq!(
            kinds,
            [
                (EventKind::SpeedLimitStart, Some(2)),
                (EventKind::SpeedLimitEnd, Some(2))
            ]
        );
    }
}
