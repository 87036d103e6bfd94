//! The heading law: holds a rigid load's yaw at a setpoint (tracking a slow change of it) and,
//! with swing gains given (none by default: [`HeadingTracking::default_swing_gains`]), damps
//! its swing with the three taglines, through the rigid load's statics
//! ([`crate::statics::RigidHold`], `docs/statics.md` §7).
//!
//! A rigid load on the hoist rope has six degrees of freedom; the rope takes the force along
//! it and exerts no moment about the hook, so the taglines' three tensions act on five: the
//! lateral force (2), the yaw moment about the vertical through the hook (1) and the tilt
//! moments (2). The law spends its three tensions on the first three and leaves the tilt to
//! the statics:
//!
//! ```text
//! hold      τ* = argmin_τ |T_s(R(ψ_ref, τ)) − T0 1|     R(ψ, τ) = R_z(ψ) R_x(τ_1) R_y(τ_2)
//!           T_s(R): the tensions that balance the moments about the hook at attitude R
//!           (RigidHold::hold on the measured jib head, exits, rope length); the held pose
//!           P* = its centre of mass r*, its tensions T* = T_s(R(ψ_ref, τ*))
//! swing     a  = −kp (r − r*)_h − kd (ṙ − Ḋ)_h − ki ∫(r − r*)_h dt   (horizontal, _h)
//!           f  = m̂ (D̈_h + a)         (f = 0 without swing gains: no feedforward either)
//! yaw       e  = ψ − ψ_ref,  α = −kψp e − kψd (ψ̇ − ψ̇_ref) − kψi ∫e dt,  M = I_z α
//! command   w  = [f_x, f_y, M],  w_c = w + k_lead (w − w_prev)
//!           G ΔT = w_c,   G = [e_i·x0; e_i·y0; ((A_i − H) × e_i)·z0]   (measured pose)
//!           T  = T* + λ_s ΔT_swing + λ_y ΔT_yaw
//! ```
//!
//! `ψ_ref` moves to the setpoint at most at the setpoint rate (from the measured yaw at the
//! first sample); `τ*` is found by Gauss–Newton over the statics (forward differences, warm
//! started from the last sample's tilt: to convergence at the first sample, two steps at
//! every later one). At the held pose, at rest, with no error, the law commands the statics'
//! tensions `T*`.
//!
//! Saturation: **swing first**. `λ_s ∈ [0, 1]` is the largest share of the swing correction
//! that keeps every tension within its bounds and the hoist at its floor (the guard
//! `F_R ≥ fraction·m̂ g` and the hard floor's fraction of [`AllocationSettings`], the model's
//! dynamic hoist tension `F_R = m̂ (g z0 + D̈)·h + m̂ |v⊥|²/l − m̂ l̈ − (E T)·h`, `h` up the
//! rope), then `λ_y` the largest share of the yaw correction on top of it. The swing is what
//! the taglines are for (a swinging load is the hazard the system exists to remove, and it is
//! pumped by the ship at the pendulum's period), while the yaw is slow (the load's inertia
//! about the vertical) and an error in it is recovered once the swing correction leaves room;
//! so the yaw gives way. The integrals are frozen while either share is below one
//! (anti-windup).
//!
//! Without a pose ([`Measurement::pose`] `None`: a point mass, or a sensor suite, which does not
//! measure the load's attitude yet) the law does not guess: it commands its pretension, clamped
//! into the bounds, and reports [`CommandLimit::Fallback`]; so it does where the statics cannot
//! hold the setpoint (coincident attachment points, a singular `G`, a line too short).
//!
//! The allocation solves `G ΔT = w_c` by damped least squares,
//! `(GᵀG + δ² tr(GᵀG)/3 I) ΔT = Gᵀ w_c` with `δ` = [`HEADING_DAMPING`]: where the lines'
//! horizontal pulls nearly balance, `G` is near-singular and an exact solve would answer a
//! small wrench with large tensions. The held tensions and centre are blended in from the first
//! sample's measured tensions and position over [`START_RAMP_S`].
//!
//! Sources: the statics of a rigid body (J. L. Meriam, L. G. Kraige, *Engineering Mechanics:
//! Statics*, Wiley, ch. 3); the PD law with feedforward and the winch-lag lead of the crate's
//! [`super::Tracking`]; Gauss–Newton (J. Nocedal, S. J. Wright, *Numerical Optimization*,
//! Springer, 2nd ed., §10.3).

use nalgebra::{Matrix3, Vector2, Vector3};

use super::{AllocationSettings, CommandLimit, Measurement, TensionLaw, TrackingGains};
use crate::scalar::{lit, Scalar};
use crate::statics::{HeldPose, RigidHold, TensionBounds};
use crate::swing::{unwrap_angle, Pose, RigidLoad};
use crate::validate::{check, ParamError};

/// Largest Frobenius condition number of `G` before the law falls back to its pretension.
pub const MAX_HEADING_CONDITION: f64 = 1e6;
/// The relative damping `δ` of the allocation's least squares
/// `(GᵀG + δ² tr(GᵀG)/3 I) ΔT = Gᵀ w`.
pub const HEADING_DAMPING: f64 = 0.1;
/// The soft start \[s\]: the held tensions and the held centre of mass are blended in from the
/// measured tensions and position of the first sample over this time (the load is not jerked
/// from wherever it hangs into the held pose).
pub const START_RAMP_S: f64 = 2.0;
/// Gauss–Newton steps of the holding search at the first sample and at every later one.
pub(super) const FIRST_STEPS: usize = 40;
pub(super) const LATER_STEPS: usize = 2;

/// The yaw gains of [`HeadingTracking`]: `kp` \[1/s²\], `kd` \[1/s\], `ki` \[1/s³\] on the yaw
/// error, and the setpoint's largest rate `max_rate` \[rad/s\].
///
/// # Example
/// ```
/// let g = ttas::control::HeadingGains::<f64>::paper();
/// assert_eq!(g.kp(), 36.0);
/// assert!(ttas::control::HeadingGains::new(1.0_f64, -1.0, 0.0, 0.1).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingGains<T: Scalar> {
    kp: T,
    kd: T,
    ki: T,
    max_rate: T,
}

impl<T: Scalar> HeadingGains<T> {
    /// Gains finite and ≥ 0, `max_rate` finite and > 0 (at most 10 rad/s).
    ///
    /// # Errors
    /// [`ParamError`] naming `kp_yaw`, `kd_yaw`, `ki_yaw` or `yaw_rate_max`.
    pub fn new(kp: T, kd: T, ki: T, max_rate: T) -> Result<Self, ParamError> {
        check::positive("yaw_rate_max", max_rate)?;
        Ok(Self {
            kp: check::non_negative("kp_yaw", kp)?,
            kd: check::non_negative("kd_yaw", kd)?,
            ki: check::non_negative("ki_yaw", ki)?,
            max_rate: check::in_range("yaw_rate_max", max_rate, 0.0, 10.0)?,
        })
    }

    /// The crate's tuning for the paper's winches (τ = 0.1 s, 50 Hz): 6 rad/s, ζ ≈ 0.8
    /// (`kp = 36 s⁻²`, `kd = 10 s⁻¹`), `ki = 40 s⁻³` (the steady yaw moment of a mean wind is
    /// taken out in about a second), the setpoint moving at most 10°/s.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            kp: lit(36.0),
            kd: lit(10.0),
            ki: lit(40.0),
            max_rate: lit(10f64.to_radians()),
        }
    }
    /// Proportional gain \[1/s²\].
    #[must_use]
    pub fn kp(&self) -> T {
        self.kp
    }
    /// Derivative gain \[1/s\].
    #[must_use]
    pub fn kd(&self) -> T {
        self.kd
    }
    /// Integral gain \[1/s³\].
    #[must_use]
    pub fn ki(&self) -> T {
        self.ki
    }
    /// The setpoint's largest rate \[rad/s\].
    #[must_use]
    pub fn max_rate(&self) -> T {
        self.max_rate
    }
}

/// The heading law for a rigid load (see the module docs (`src/control/heading.rs`)).
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::control::{AllocationSettings, HeadingGains, HeadingTracking, Measurement};
/// use ttas::control::{CommandLimit, TensionLaw, TrackingGains};
/// use ttas::{payload::Payload, swing::{Inertia, RigidLoad}};
/// let load = RigidLoad::new(Payload::<f64>::paper(), Inertia::solid_box(25.0, [2.0, 0.2, 0.2])?)
///     .with_hook(Vector3::new(0.0, 0.0, 0.6))?
///     .with_attachments([Vector3::new(1.0, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0),
///                        Vector3::new(0.0, 0.1, 0.0)])?;
/// let mut law = HeadingTracking::new(AllocationSettings::paper(), &load,
///     TrackingGains::default_for(0.1, 0.02)?, HeadingGains::paper(), 0.02)?.with_setpoint(0.2)?;
/// // No pose measured: the law says so and holds its pretension.
/// assert_eq!(law.command(&Measurement::at_rest(1.2)), [20.0; 3]);
/// assert_eq!(law.last_limit(), CommandLimit::Fallback);
/// # Ok::<(), ttas::ParamError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingTracking<T: Scalar> {
    settings: AllocationSettings<T>,
    hook: Vector3<T>,
    attachments: [Vector3<T>; 3],
    hold: RigidHold<T>,
    /// `I_z` about the vertical through the hook at a level attitude \[kg m²\].
    yaw_inertia: T,
    lateral: TrackingGains<T>,
    heading: HeadingGains<T>,
    sample_period: T,
    setpoint: T,
    memory: Memory<T>,
    limit: CommandLimit,
}

/// What the law keeps between samples.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Memory<T: Scalar> {
    /// The moving reference `ψ_ref` (unwrapped) \[rad\].
    reference: Option<T>,
    /// The last measured yaw, unwrapped \[rad\].
    yaw: Option<T>,
    /// The held tilt `τ*` \[rad\].
    tilt: Vector2<T>,
    /// Whether `tilt` has been searched for (the first sample searches to convergence).
    searched: bool,
    /// The last wanted wrench `w` (before the lead).
    previous: Option<Vector3<T>>,
    /// `∫(r − r*)_h dt` \[m s\].
    integral: Vector2<T>,
    /// `∫e dt` \[rad s\].
    yaw_integral: T,
    /// The last sample's held pose.
    held: Option<HeldPose<T>>,
    /// The first sample's measured tensions and centre of mass, and the samples since.
    start: Option<(Vector3<T>, Vector3<T>)>,
    samples: u32,
}

impl<T: Scalar> Memory<T> {
    fn new() -> Self {
        Self {
            reference: None,
            yaw: None,
            tilt: Vector2::zeros(),
            searched: false,
            previous: None,
            integral: Vector2::zeros(),
            yaw_integral: T::zero(),
            held: None,
            start: None,
            samples: 0,
        }
    }
}

impl<T: Scalar> HeadingTracking<T> {
    /// The law with the allocation `settings` (the law's plant: mass, crane, bounds, the hoist
    /// guard and floor, the pretension `T0` the holding search aims at), the law's model of the
    /// load `load` (its hook, attachment points and inertia; the mass is the settings'), the
    /// swing gains `lateral` (as [`super::Tracking`]'s: `kp`, `kd`, `ki`, `lead`), the yaw
    /// gains `heading` and the controller's sample period `sample_period` > 0 \[s\]. The
    /// setpoint is 0 (see [`HeadingTracking::with_setpoint`]).
    ///
    /// # Errors
    /// [`ParamError`] naming `sample_period`.
    pub fn new(
        settings: AllocationSettings<T>,
        load: &RigidLoad<T>,
        lateral: TrackingGains<T>,
        heading: HeadingGains<T>,
        sample_period: T,
    ) -> Result<Self, ParamError> {
        check::positive("sample_period", sample_period)?;
        let (hook, attachments) = (load.hook(), load.attachments());
        let hold = RigidHold::new(*settings.plant().payload(), hook, attachments)?;
        let mass = settings.plant().payload().mass();
        let yaw_inertia =
            load.inertia().matrix()[(2, 2)] + mass * (hook.x * hook.x + hook.y * hook.y);
        Ok(Self {
            settings,
            hook,
            attachments,
            hold,
            yaw_inertia,
            lateral,
            heading,
            sample_period,
            setpoint: T::zero(),
            memory: Memory::new(),
            limit: CommandLimit::None,
        })
    }

    /// The default swing gains: none (`kp = kd = ki = 0`, no lead), the yaw alone held.
    ///
    /// The swing loop is there (the module docs (`src/control/heading.rs`)' `a`), but with the crate's rigid
    /// load on the paper's exits its feedback destabilises the load's tilt about the hook
    /// (measured in the closed loop: `kd` = 3 s⁻¹ alone, on the centre of mass's or on the
    /// hook's velocity, lets the pitch grow to 10–25° within 5 s, with or without the
    /// allocation's damping up to `δ` = 3): the lines' horizontal pulls nearly balance, so a
    /// lateral force takes large tension changes, whose vertical shares rock the load on its
    /// sling. Swing gains are the caller's to set, and to check in the closed loop.
    #[must_use]
    pub fn default_swing_gains() -> TrackingGains<T> {
        TrackingGains::zero()
    }

    /// The same law with the yaw setpoint `yaw` \[rad\] (any finite angle within ±100 rad: the
    /// reference turns to it the short or the long way as the number says).
    ///
    /// # Errors
    /// [`ParamError`] naming `yaw_setpoint`.
    pub fn with_setpoint(mut self, yaw: T) -> Result<Self, ParamError> {
        self.set_setpoint(yaw)?;
        Ok(self)
    }

    /// Changes the yaw setpoint \[rad\] during a run: the reference moves to it at most at the
    /// gains' `max_rate`.
    ///
    /// # Errors
    /// [`ParamError`] naming `yaw_setpoint` (the law unchanged).
    pub fn set_setpoint(&mut self, yaw: T) -> Result<(), ParamError> {
        self.setpoint = check::in_range("yaw_setpoint", yaw, -100.0, 100.0)?;
        Ok(())
    }

    /// The yaw setpoint \[rad\].
    #[must_use]
    pub fn setpoint(&self) -> T {
        self.setpoint
    }

    /// The moving yaw reference `ψ_ref` \[rad\] (`None` before the first pose).
    #[must_use]
    pub fn reference(&self) -> Option<T> {
        self.memory.reference
    }

    /// The held pose of the last sample (`None` before the first, or where it fell back).
    #[must_use]
    pub fn held_pose(&self) -> Option<HeldPose<T>> {
        self.memory.held
    }

    /// The allocation settings.
    #[must_use]
    pub fn settings(&self) -> &AllocationSettings<T> {
        &self.settings
    }

    /// The law's yaw inertia about the vertical through the hook \[kg m²\].
    #[must_use]
    pub fn yaw_inertia(&self) -> T {
        self.yaw_inertia
    }

    fn fallback(&mut self) -> [T; 3] {
        self.limit = CommandLimit::Fallback;
        self.memory.held = None;
        let b = self.settings.bounds();
        let p = self.settings.pretension();
        [0, 1, 2].map(|i| b.clamp_line(i, p))
    }

    /// The holding search at `yaw` from the memory's tilt ([`RigidHold::nearest`]).
    fn search(
        &mut self,
        jib_head: &Vector3<T>,
        exits: &[Vector3<T>; 3],
        length: T,
        yaw: T,
    ) -> Option<HeldPose<T>> {
        let steps = if self.memory.searched {
            LATER_STEPS
        } else {
            FIRST_STEPS
        };
        let (pose, tilt) = self.hold.nearest(
            (jib_head, exits, length),
            yaw,
            self.settings.pretension(),
            self.memory.tilt,
            steps,
        )?;
        self.memory.tilt = tilt;
        self.memory.searched = true;
        Some(pose)
    }

    fn allocate(&mut self, m: &Measurement<T>, pose: &Pose<T>) -> Option<[T; 3]> {
        let plant = *self.settings.plant();
        let kin = plant.crane().kinematics(&m.ship);
        let d = kin.jib_head.position;
        let exits = kin.exits.map(|q| q.position);
        let length = m.hoist[0] * plant.hoist_length_scale();
        let ts = self.sample_period;
        // The reference: from the measured yaw at the first sample, to the setpoint at most at
        // the setpoint rate.
        let measured = pose.yaw();
        let yaw = match self.memory.yaw {
            Some(prev) => unwrap_angle(prev, measured),
            None => measured,
        };
        let reference = self.memory.reference.unwrap_or(yaw);
        let max_move = self.heading.max_rate * ts;
        let moved = (self.setpoint - reference).max(-max_move).min(max_move);
        let reference = reference + moved;
        let reference_rate = moved / ts;
        let held = self.search(&d, &exits, length, reference)?;
        let rot = pose.attitude.to_rotation_matrix().into_inner();
        let hook_w = rot * self.hook;
        let hook = pose.position + hook_w;
        let hook_vel = pose.velocity + (rot * pose.angular_velocity).cross(&hook_w);
        let bounds = self.settings.bounds();
        let (start_t, start_r) = *self.memory.start.get_or_insert_with(|| {
            let t = Vector3::from_fn(|i, _| bounds.clamp_line(i, m.tensions[i]));
            (t, pose.position)
        });
        let ramp =
            (lit::<T>(f64::from(self.memory.samples)) * ts / lit::<T>(START_RAMP_S)).min(T::one());
        self.memory.samples = self.memory.samples.saturating_add(1);
        let held_tensions = start_t + (held.tensions - start_t) * ramp;
        let held_centre = start_r + (held.centre - start_r) * ramp;

        // The geometry at the measured pose.
        let mut g = Matrix3::zeros();
        let mut e = Matrix3::zeros();
        for i in 0..3 {
            let a = pose.position + rot * self.attachments[i];
            let v = exits[i] - a;
            let n = v.norm();
            let long_enough = n > lit(crate::tagline::MIN_LINE_LENGTH); // false for NaN
            if !long_enough {
                return None;
            }
            let e_i = v / n;
            e.set_column(i, &e_i);
            g[(0, i)] = e_i.x;
            g[(1, i)] = e_i.y;
            g[(2, i)] = (a - hook).cross(&e_i).z;
        }
        let g_inv = g.try_inverse()?;
        let condition = crate::scalar::to_f64(g.norm() * g_inv.norm());
        let conditioned = condition <= MAX_HEADING_CONDITION; // false for NaN
        if !conditioned {
            return None;
        }

        // The wanted wrench.
        let mass = plant.payload().mass();
        let lat = &self.lateral;
        let offset = Vector2::new(
            pose.position.x - held_centre.x,
            pose.position.y - held_centre.y,
        );
        let rel = pose.velocity - kin.jib_head.velocity;
        let rel = Vector2::new(rel.x, rel.y);
        let a = -(offset * lat.kp() + rel * lat.kd() + self.memory.integral * lat.ki());
        let dd = kin.jib_head.acceleration;
        // The feedforward of the jib head's acceleration belongs to the swing loop: without
        // swing gains the law does not make the load follow D (it holds the yaw alone).
        let follow = if lat.kp() > T::zero() || lat.kd() > T::zero() || lat.ki() > T::zero() {
            Vector2::new(dd.x, dd.y)
        } else {
            Vector2::zeros()
        };
        let f = (follow + a) * mass;
        let err = yaw - reference;
        let hg = &self.heading;
        let alpha = -(err * hg.kp
            + (pose.yaw_rate() - reference_rate) * hg.kd
            + self.memory.yaw_integral * hg.ki);
        let w = Vector3::new(f.x, f.y, self.yaw_inertia * alpha);
        let w_cmd = match self.memory.previous {
            Some(prev) => w + (w - prev) * lat.lead(),
            None => w,
        };
        // Damped least squares (G is near-singular where the lines' horizontal pulls nearly
        // balance: a small wrench in its weak direction would take large tensions).
        let gtg = g.transpose() * g;
        let mu = lit::<T>(HEADING_DAMPING * HEADING_DAMPING) * gtg.trace() / lit::<T>(3.0);
        let solve = (gtg + Matrix3::identity() * mu).try_inverse()? * g.transpose();
        let swing = solve * Vector3::new(w_cmd.x, w_cmd.y, T::zero());
        let turn = solve * Vector3::new(T::zero(), T::zero(), w_cmd.z);

        // The hoist: the model's dynamic tension along h (up the rope) and the floor.
        let up = d - hook;
        let rope = up.norm();
        let taut = rope > T::zero(); // false for NaN
        if !taut {
            return None;
        }
        let h = up / rope;
        let v = hook_vel - kin.jib_head.velocity;
        let v_perp = v - h * v.dot(&h);
        let gravity = plant.payload().gravity();
        let dynamic = (Vector3::z() * gravity + dd).dot(&h) * mass
            + mass * v_perp.norm_squared() / rope
            - mass * m.hoist[2] * plant.hoist_length_scale();
        let (fraction, _) = self.settings.hoist_floor();
        let floor = self.settings.hoist_min().max(fraction * mass * gravity);
        let along = |t: &Vector3<T>| (e * t).dot(&h);

        let base = Vector3::from_fn(|i, _| bounds.clamp_line(i, held_tensions[i]));
        let hoist_base = dynamic - along(&base);
        if hoist_base < floor {
            // Not even the held tensions keep the hoist at its floor: the tensions that give
            // the highest hoist tension the bounds allow.
            let (lo, hi) = (bounds.t_min(), bounds.t_max());
            self.limit = CommandLimit::FloorOutOfReach;
            self.memory.held = Some(held);
            self.memory.reference = Some(reference);
            self.memory.yaw = Some(yaw);
            self.memory.previous = Some(w);
            return Some([0, 1, 2].map(|i| {
                if e.column(i).dot(&h) > T::zero() {
                    lo[i]
                } else {
                    hi[i]
                }
            }));
        }
        let (ls, floor_s) = share(&bounds, &base, &swing, hoist_base, along(&swing), floor);
        let mid = base + swing * ls;
        let hoist_mid = dynamic - along(&mid);
        let (ly, floor_y) = share(&bounds, &mid, &turn, hoist_mid, along(&turn), floor);
        let tensions = mid + turn * ly;
        let full = ls >= T::one() && ly >= T::one();
        self.limit = if full {
            CommandLimit::None
        } else if (ls < T::one() && floor_s) || (ly < T::one() && floor_y) {
            CommandLimit::HoistFloor
        } else {
            CommandLimit::Saturated
        };
        if full {
            self.memory.integral += offset * ts;
            self.memory.yaw_integral += err * ts;
        }
        self.memory.held = Some(held);
        self.memory.reference = Some(reference);
        self.memory.yaw = Some(yaw);
        self.memory.previous = Some(w);
        // Within the bounds exactly (the shares reach them up to rounding).
        let out = [0, 1, 2].map(|i| bounds.clamp_line(i, tensions[i]));
        out.iter().all(|x| x.is_finite()).then_some(out)
    }
}

impl<T: Scalar> TensionLaw<T> for HeadingTracking<T> {
    fn name(&self) -> &'static str {
        "heading"
    }
    fn command(&mut self, m: &Measurement<T>) -> [T; 3] {
        let Some(pose) = m.pose else {
            return self.fallback();
        };
        match self.allocate(m, &pose) {
            Some(t) => t,
            None => self.fallback(),
        }
    }
    fn reset(&mut self) {
        self.memory = Memory::new();
        self.limit = CommandLimit::None;
    }
    fn set_mass_estimate(&mut self, mass: T) {
        let gravity = self.settings.plant().payload().gravity();
        let Ok(payload) = crate::payload::Payload::new(mass, gravity) else {
            return;
        };
        let Ok(hold) = RigidHold::new(payload, self.hook, self.attachments) else {
            return;
        };
        let old = self.settings.plant().payload().mass();
        let mut plant = *self.settings.plant();
        plant = plant_with(plant, payload);
        self.settings = self.settings.with_plant(plant);
        self.hold = hold;
        // The parallel-axis share of the yaw inertia follows the mass.
        let offset = self.hook.x * self.hook.x + self.hook.y * self.hook.y;
        self.yaw_inertia += (mass - old) * offset;
    }
    fn last_limit(&self) -> CommandLimit {
        self.limit
    }
}

/// The largest `λ ∈ [0, 1]` with `lo ≤ base + λ d ≤ hi` per line and
/// `hoist − λ hd ≥ floor`, and whether the floor was what bound it (both heading laws' share
/// of a correction).
pub(super) fn share<T: Scalar>(
    bounds: &TensionBounds<T>,
    base: &Vector3<T>,
    d: &Vector3<T>,
    hoist: T,
    hd: T,
    floor: T,
) -> (T, bool) {
    let (lo, hi) = (bounds.t_min(), bounds.t_max());
    let mut lambda = T::one();
    let eps = lit::<T>(1e-12);
    for i in 0..3 {
        if d[i] > eps {
            lambda = lambda.min(((hi[i] - base[i]) / d[i]).max(T::zero()));
        } else if d[i] < -eps {
            lambda = lambda.min(((lo[i] - base[i]) / d[i]).max(T::zero()));
        }
    }
    let mut by_floor = false;
    if hd > eps {
        let l = ((hoist - floor) / hd).max(T::zero());
        if l < lambda {
            lambda = l;
            by_floor = true;
        }
    }
    (lambda, by_floor)
}

/// `plant` with `payload` in place of its own.
pub(super) fn plant_with<T: Scalar>(
    plant: super::PlantModel<T>,
    payload: crate::payload::Payload<T>,
) -> super::PlantModel<T> {
    let scale = plant.hoist_length_scale();
    let mut p = super::PlantModel::new(payload, *plant.crane());
    p.length_scale = scale;
    p
}

#[cfg(test)]
pub(super) mod tests {
    //! Also the fixtures of [`super::super::HeadingLqr`]'s tests (the study's load, a measurement
    //! at rest in a held pose, the held pose a law finds).
    use super::*;
    use crate::crane::Crane;
    use crate::payload::Payload;
    use crate::ship::ShipMotion;
    use crate::swing::{Inertia, SwingState};
    use proptest::prelude::*;

    /// The study's load: a 2 m box, the sling apex 0.6 m above its centre of mass, lines 1
    /// and 2 at its ends, 3 at its middle.
    pub(in crate::control) fn load(apex: f64, mass: f64) -> RigidLoad<f64> {
        RigidLoad::new(
            Payload::new(mass, 9.8).unwrap(),
            Inertia::solid_box(mass, [2.0, 0.2, 0.2]).unwrap(),
        )
        .with_hook(Vector3::new(0.0, 0.0, apex))
        .unwrap()
        .with_attachments([
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.0, 0.1, 0.0),
        ])
        .unwrap()
    }

    fn law(load: &RigidLoad<f64>, yaw: f64) -> HeadingTracking<f64> {
        let plant = super::super::PlantModel::new(*load.payload(), Crane::paper());
        let settings = AllocationSettings::paper().with_plant(plant);
        HeadingTracking::new(
            settings,
            load,
            TrackingGains::default_for(0.1, 0.02).unwrap(),
            HeadingGains::paper(),
            0.02,
        )
        .unwrap()
        .with_setpoint(yaw)
        .unwrap()
    }

    /// A measurement of the load at rest in the pose `pose` (the hook on a rope of length `l`).
    pub(in crate::control) fn at_rest(pose: &HeldPose<f64>, l: f64) -> Measurement<f64> {
        let d = Crane::<f64>::paper()
            .kinematics(&ShipMotion::at_rest())
            .jib_head
            .position;
        let u = (pose.hook - d) / l;
        let swing = SwingState::new(u.x.atan2(-u.z), (-u.y).asin(), 0.0, 0.0);
        let mut m = Measurement::at_rest(l);
        m.swing = swing;
        m.tensions = [pose.tensions.x, pose.tensions.y, pose.tensions.z];
        m.with_pose(Some(Pose {
            position: pose.centre,
            velocity: Vector3::zeros(),
            attitude: pose.attitude,
            angular_velocity: Vector3::zeros(),
        }))
    }

    /// A heading law under the tests shared by both heading laws.
    pub(in crate::control) trait UnderTest: TensionLaw<f64> + Sized {
        /// The law for `load`, its setpoint `yaw`.
        fn for_load(load: &RigidLoad<f64>, yaw: f64) -> Self;
        /// The held pose it holds.
        fn held(&self) -> Option<HeldPose<f64>>;
        /// A new setpoint.
        fn turn_to(&mut self, yaw: f64);
    }

    impl UnderTest for HeadingTracking<f64> {
        fn for_load(load: &RigidLoad<f64>, yaw: f64) -> Self {
            law(load, yaw)
        }
        fn held(&self) -> Option<HeldPose<f64>> {
            self.held_pose()
        }
        fn turn_to(&mut self, yaw: f64) {
            self.set_setpoint(yaw).unwrap();
        }
    }

    /// The held pose a heading law finds for `yaw` after 20 samples at rest near the hook's
    /// place on a 1.2 m rope (its search run to convergence from any pose); the law reset after.
    pub(in crate::control) fn held_by<L: UnderTest>(
        law: &mut L,
        load: &RigidLoad<f64>,
        yaw: f64,
    ) -> HeldPose<f64> {
        let d = Crane::<f64>::paper()
            .kinematics(&ShipMotion::at_rest())
            .jib_head
            .position;
        let apex = load.hook().z;
        let start = HeldPose {
            hook: d - Vector3::z() * 1.2,
            centre: d - Vector3::z() * (1.2 + apex),
            attitude: RigidHold::level(yaw),
            tensions: Vector3::zeros(),
            hoist_tension: 245.0,
        };
        for _ in 0..20 {
            law.command(&at_rest(&start, 1.2));
        }
        let p = law.held().expect("held");
        law.reset();
        p
    }

    /// At the statics' held pose, at rest and on the setpoint, the law commands the statics'
    /// tensions at that attitude (computed again here by `RigidHold::hold`), to 1e-6 N: the
    /// corrections vanish and the allocation is the statics' (the fixed point converges to
    /// 1e-12 l, the tensions to well below a micronewton).
    pub(in crate::control) fn commands_the_statics_tensions<L: UnderTest>(
        yaw_deg: f64,
        apex: f64,
        mass: f64,
    ) -> Result<(), TestCaseError> {
        let load = load(apex, mass);
        let yaw = yaw_deg.to_radians();
        let mut law = L::for_load(&load, yaw);
        let pose = held_by(&mut law, &load, yaw);
        let seen = Pose {
            position: pose.centre,
            velocity: Vector3::zeros(),
            attitude: pose.attitude,
            angular_velocity: Vector3::zeros(),
        }
        .yaw();
        prop_assert!((seen - yaw).abs() < 1e-12);
        let m = at_rest(&pose, 1.2);
        let kin = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
        let hold = RigidHold::new(*load.payload(), load.hook(), load.attachments()).unwrap();
        let wide = TensionBounds::uniform(0.0, 1e9, 0.0).unwrap();
        let statics = *hold
            .hold(
                &kin.jib_head.position,
                &kin.exits.map(|e| e.position),
                1.2,
                &pose.attitude,
                &wide,
            )
            .unwrap()
            .pose()
            .unwrap();
        // Over this range of yaws the holding search reaches tensions inside the bounds.
        prop_assert!(
            statics.tensions.iter().all(|t| (5.0..=150.0).contains(t)),
            "{statics:?}"
        );
        for _ in 0..3 {
            let t = law.command(&m);
            for i in 0..3 {
                prop_assert!(
                    (t[i] - statics.tensions[i]).abs() < 1e-6,
                    "{t:?} {statics:?}"
                );
            }
            prop_assert_eq!(law.last_limit(), CommandLimit::None);
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// [`commands_the_statics_tensions`] over yaws, sling heights and masses.
        #[test]
        fn at_the_held_pose_the_law_commands_the_statics_tensions(
            yaw_deg in 48.0..52.0_f64,
            apex in 0.5..0.7_f64,
            mass in 22.0..28.0_f64,
        ) {
            commands_the_statics_tensions::<HeadingTracking<f64>>(yaw_deg, apex, mass)?;
        }
    }

    /// The held tensions are near the pretension where the geometry allows it (the search
    /// converges), and a yaw error is answered by a yaw moment against it.
    pub(in crate::control) fn a_yaw_error_turns_it_back<L: UnderTest>() {
        let load = load(0.6, 25.0);
        let yaw = 50f64.to_radians();
        let mut law = L::for_load(&load, yaw);
        let pose = held_by(&mut law, &load, yaw);
        assert!(
            (pose.tensions - Vector3::repeat(20.0)).norm() < 5.0,
            "{pose:?}"
        );
        let kin = Crane::<f64>::paper().kinematics(&ShipMotion::at_rest());
        let exits = kin.exits.map(|e| e.position);
        let moment = |m: &Measurement<f64>, t: [f64; 3]| {
            let p = m.pose.unwrap();
            let rot = p.attitude.to_rotation_matrix().into_inner();
            let hook = p.position + rot * load.hook();
            (0..3)
                .map(|i| {
                    let a = p.position + rot * load.attachments()[i];
                    ((a - hook).cross(&(exits[i] - a).normalize()) * t[i]).z
                })
                .sum::<f64>()
        };
        for (d, sign) in [(2.0_f64, -1.0), (-2.0, 1.0)] {
            let mut turned = pose;
            turned.attitude = RigidHold::level(d.to_radians()) * pose.attitude;
            let m = at_rest(&turned, 1.2);
            law.reset();
            law.turn_to(yaw + d.to_radians()); // the reference starts at the measured yaw
            law.command(&m);
            law.turn_to(yaw);
            let t = law.command(&m);
            let held_moment = moment(&m, [pose.tensions.x, pose.tensions.y, pose.tensions.z]);
            assert!(sign * (moment(&m, t) - held_moment) > 0.0, "{d}: {t:?}");
        }
    }

    #[test]
    fn a_yaw_error_turns_the_load_back() {
        a_yaw_error_turns_it_back::<HeadingTracking<f64>>();
    }

    /// No pose, a point mass, degenerate attachment points: the pretension, reported as a
    /// fallback, never NaN.
    #[allow(clippy::float_cmp)] // the pretension itself, clamped into bounds it lies within
    pub(in crate::control) fn falls_back_without_a_pose<L: UnderTest>() {
        let good = load(0.6, 25.0);
        let mut l = L::for_load(&good, 0.5);
        assert_eq!(l.command(&Measurement::at_rest(1.2)), [20.0; 3]);
        assert_eq!(l.last_limit(), CommandLimit::Fallback);
        let degenerate =
            RigidLoad::new(Payload::paper(), Inertia::from_principal([1.0; 3]).unwrap());
        let mut l = L::for_load(&degenerate, 0.5);
        let pose = HeldPose {
            hook: Vector3::new(0.85, 0.0, 0.07),
            centre: Vector3::new(0.85, 0.0, 0.07),
            attitude: RigidHold::level(0.5),
            tensions: Vector3::zeros(),
            hoist_tension: 245.0,
        };
        let t = l.command(&at_rest(&pose, 1.2));
        assert!(t.iter().all(|x| x.is_finite()));
        assert_eq!(l.last_limit(), CommandLimit::Fallback);
        let mut nan = at_rest(&pose, 1.2);
        nan.pose.as_mut().unwrap().position.x = f64::NAN;
        let t = L::for_load(&good, 0.5).command(&nan);
        assert!(t.iter().all(|x| x.is_finite()), "{t:?}");
    }

    #[test]
    fn without_a_pose_or_with_degenerate_points_it_falls_back() {
        falls_back_without_a_pose::<HeadingTracking<f64>>();
    }
}
