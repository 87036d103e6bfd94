//! Laws that compute a wanted tagline resultant and turn it into bounded tensions through the
//! statics allocation ([`crate::statics::allocate`]): the paper's air-damping principle and the
//! tracking law.
//!
//! Both work from the sensors only: rope angles and rates, the MRU's ship motion, the hoist
//! length and rate. With their own [`PlantModel`] they compute the jib head's motion `D, Ḋ, D̈`
//! and the exit points, the rope basis `u, e_θ, e_ψ` (see [`crate::swing`]) and the relative
//! motion of the payload with respect to the plumb line under D:
//!
//! ```text
//! r   = l (u + z0)                         offset from hanging plumb (≈ horizontal)
//! ṙ⊥  = l (e_θ θ̇ + e_ψ ψ̇)                   swing velocity relative to D
//! ```
//!
//! The allocation's hoist guard uses the dynamic hoist tension: the law passes
//! `f_ext = −m̂ D̈ − (m̂ l ω² − m̂ l̈) h` (`h = −u`, `ω² = cos²ψ θ̇² + ψ̇²`) as the load's external
//! force, so `F_R = (m̂ g z0 − f_ext)·h − f·h` is the model's
//! `F_R = m(A·u) + m l ω² − m l̈` (`docs/model.md` §8).

use nalgebra::Vector3;

use super::{CommandLimit, Measurement, PlantModel, TensionLaw};
use crate::scalar::{lit, Scalar};
use crate::statics::{
    allocate, AllocationStatus, Constraint, LineGeometry, Preference, StaticsProblem, TensionBounds,
};
use crate::swing::rope_basis;
use crate::validate::{check, ParamError};

/// Condition-number limit of the tagline direction matrix above which a law refuses to
/// allocate and falls back to its pretension (near-coplanar taglines).
const MAX_CONDITION: f64 = 1e6;

/// What both allocated laws need besides their gains: the plant model, bounds, the hoist guard
/// and the pretension level the free along-rope share is set to.
///
/// # Example
/// ```
/// use ttas::control::{AllocationSettings, PlantModel};
/// use ttas::statics::TensionBounds;
/// let s = AllocationSettings::new(PlantModel::<f64>::paper(), TensionBounds::actuator_default(),
///                                 0.3, 20.0).unwrap();
/// assert!((s.hoist_min() - 0.3 * 25.0 * 9.8).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllocationSettings<T: Scalar> {
    plant: PlantModel<T>,
    /// The tagline bounds, with the hoist guard as their `hoist_min`.
    bounds: TensionBounds<T>,
    /// The guard's fraction of `m̂ g` (the guard is always `fraction·m̂·g`, so that a
    /// serialised settings value rebuilds the same guard bit for bit).
    hoist_min_fraction: T,
    pretension: T,
    /// The hard hoist floor's fraction of the true `m g` (see
    /// [`AllocationSettings::with_hoist_floor`]).
    floor_fraction: T,
    /// The mass uncertainty `100 u` \[%\] the floor holds for: true mass in
    /// `[m̂/(1+u), m̂(1+u)]`.
    mass_uncertainty_pct: T,
    /// The loop latency \[s\] the floor looks ahead by (besides the winch lag).
    floor_latency: T,
    /// The error \[m/s²\] the floor allows in the law's demand along the hoist (see
    /// [`AllocationSettings::with_floor_margin`]).
    floor_margin: T,
}

/// Default hard hoist floor: `F_R ≥ 0.3 m g` of the true mass.
pub const DEFAULT_HOIST_FLOOR_FRACTION: f64 = 0.3;

impl<T: Scalar> AllocationSettings<T> {
    /// `bounds`: the tagline bounds (their `hoist_min` is replaced by the guard);
    /// `hoist_min_fraction` ∈ [0, 1]: the hoist guard `F_R ≥ fraction·m̂ g`; `pretension` \[N\]:
    /// the preferred mean tagline tension (within every tagline's bounds).
    ///
    /// # Errors
    /// [`ParamError`] naming `hoist_min_fraction` or `pretension`.
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AllocationSettings, PlantModel};
    /// use ttas::statics::TensionBounds;
    /// assert!(AllocationSettings::new(PlantModel::<f64>::paper(),
    ///     TensionBounds::actuator_default(), 0.3, 500.0).is_err());
    /// ```
    pub fn new(
        plant: PlantModel<T>,
        bounds: TensionBounds<T>,
        hoist_min_fraction: T,
        pretension: T,
    ) -> Result<Self, ParamError> {
        check::in_range("hoist_min_fraction", hoist_min_fraction, 0.0, 1.0)?;
        let (t_min, t_max) = (bounds.t_min(), bounds.t_max());
        let lowest = t_min[0].max(t_min[1]).max(t_min[2]);
        let highest = t_max[0].min(t_max[1]).min(t_max[2]);
        check::in_range(
            "pretension",
            pretension,
            crate::scalar::to_f64(lowest),
            crate::scalar::to_f64(highest),
        )?;
        let guard = hoist_min_fraction * plant.payload().mass() * plant.payload().gravity();
        Ok(Self {
            plant,
            bounds: bounds.with_hoist_min(guard)?,
            hoist_min_fraction,
            pretension,
            floor_fraction: lit(DEFAULT_HOIST_FLOOR_FRACTION),
            mass_uncertainty_pct: T::zero(),
            floor_latency: T::zero(),
            floor_margin: T::zero(),
        })
    }

    /// The same settings with the hard hoist floor `F_R ≥ fraction·m g` holding for every true
    /// mass `m` in `[m̂/(1+u), m̂(1+u)]`, `u = mass_uncertainty_pct/100` (`m̂` the law's mass,
    /// prior or online estimate).
    ///
    /// The hoist tension of the law's model is `F_R = m a_h − s` (`a_h = w·h/m̂` the load's
    /// acceleration demand along the hoist, `s = f·h` the taglines' along-rope share), linear
    /// in the unknown mass. The floor `m (a_h − fraction·g) ≥ s` is therefore met for the whole
    /// interval when it is met at both ends:
    ///
    /// ```text
    /// s ≤ min(m_lo (a_h − φ g), m_hi (a_h − φ g))            φ = fraction
    /// ```
    ///
    /// an upper bound on `s`, i.e. a lower bound on the model's `F_R`, taken together with the
    /// guard `hoist_min_fraction·m̂ g` (whichever is higher). The allocation then scales the
    /// swing-reducing force down (`λ < 1`) before it lets the taglines take the hoist below
    /// the floor; if not even `λ = 0` reaches the floor within the tension bounds, it commands
    /// the tensions that give the highest hoist tension the bounds allow
    /// ([`CommandLimit::FloorOutOfReach`]). The default, `fraction` = 0.3 and `u` = 0, adds
    /// nothing to the crate's 0.35 guard, and a guard fraction of 0.3 is the floor itself, bit
    /// for bit. [`Tracking`] carries the demand forward over its lead horizon (and
    /// [`AllocationSettings::with_floor_latency`]) only when a mass interval or a latency is
    /// stated: the look-ahead belongs to the hard floor, and the defaults change no command.
    ///
    /// # Errors
    /// [`ParamError`] naming `hoist_floor_fraction` unless in `[0, 1]`, or
    /// `mass_uncertainty_pct` unless in `[0, 100]`.
    ///
    /// # Example
    /// ```
    /// use ttas::control::AllocationSettings;
    /// let s = AllocationSettings::<f64>::paper().with_hoist_floor(0.3, 30.0)?;
    /// assert_eq!(s.hoist_floor(), (0.3, 30.0));
    /// assert!(AllocationSettings::<f64>::paper().with_hoist_floor(0.3, 150.0).is_err());
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_hoist_floor(
        mut self,
        fraction: T,
        mass_uncertainty_pct: T,
    ) -> Result<Self, ParamError> {
        self.floor_fraction = check::in_range("hoist_floor_fraction", fraction, 0.0, 1.0)?;
        self.mass_uncertainty_pct =
            check::in_range("mass_uncertainty_pct", mass_uncertainty_pct, 0.0, 100.0)?;
        Ok(self)
    }

    /// The same settings with the loop latency `latency` ≥ 0 \[s\] (measurement to action,
    /// beyond the winch lag) over which the [`Tracking`] law carries the load's demand along the
    /// hoist forward for its floor (default 0).
    ///
    /// # Errors
    /// [`ParamError`] naming `floor_latency` unless finite and in `[0, 10]` s.
    ///
    /// # Example
    /// ```
    /// let s = ttas::control::AllocationSettings::<f64>::paper().with_floor_latency(0.06)?;
    /// assert_eq!(s.floor_latency(), 0.06);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_floor_latency(mut self, latency: T) -> Result<Self, ParamError> {
        self.floor_latency = check::in_range("floor_latency", latency, 0.0, 10.0)?;
        Ok(self)
    }

    /// The same settings with the hard floor holding for a demand along the hoist up to
    /// `margin` ≥ 0 \[m/s²\] below the law's (default 0): the law's `a_h` is computed from
    /// measured or estimated quantities (the jib-head acceleration from the MRU, the swing
    /// rates from the filter), and the true hoist tension is `m a_h,true − s`, so an `a_h` read
    /// `δ` too high takes the true hoist `m δ` below the floor. The floor then holds
    /// `m (a_h − margin − fraction·g) ≥ s` over the mass interval; a margin of `z σ`, `σ` the
    /// standard deviation of the law's `a_h` error, holds it but for a `z`-sigma error.
    /// A margin engages the floor's look-ahead as a mass interval or a latency does.
    ///
    /// # Errors
    /// [`ParamError`] naming `floor_margin` unless finite and in `[0, 10]` m/s².
    ///
    /// # Example
    /// ```
    /// let s = ttas::control::AllocationSettings::<f64>::paper().with_floor_margin(0.04)?;
    /// assert_eq!(s.floor_margin(), 0.04);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    pub fn with_floor_margin(mut self, margin: T) -> Result<Self, ParamError> {
        self.floor_margin = check::in_range("floor_margin", margin, 0.0, 10.0)?;
        Ok(self)
    }

    /// The demand error the floor allows \[m/s²\] ([`AllocationSettings::with_floor_margin`]).
    #[must_use]
    pub fn floor_margin(&self) -> T {
        self.floor_margin
    }

    /// The loop latency the floor looks ahead by \[s\] ([`AllocationSettings::with_floor_latency`]).
    #[must_use]
    pub fn floor_latency(&self) -> T {
        self.floor_latency
    }

    /// The hard hoist floor: its fraction of `m g` and the mass uncertainty \[%\] it holds for
    /// (example: [`AllocationSettings::with_hoist_floor`]).
    #[must_use]
    pub fn hoist_floor(&self) -> (T, T) {
        (self.floor_fraction, self.mass_uncertainty_pct)
    }

    /// The crate's actuator defaults (`docs/model.md` §9): `\[5, 150\]` N, hoist guard `F_R ≥ 0.35 m̂ g`,
    /// pretension 20 N.
    ///
    /// # Example
    /// ```
    /// let s = ttas::control::AllocationSettings::<f64>::paper();
    /// assert_eq!(s.pretension(), 20.0);
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        let plant = PlantModel::paper();
        let bounds = TensionBounds::actuator_default();
        let fraction = lit::<T>(0.35);
        let guard = fraction * plant.payload().mass() * plant.payload().gravity();
        Self {
            plant,
            // 0.35·25·9.8 N is finite and positive: the fallback is never taken.
            bounds: bounds.with_hoist_min(guard).unwrap_or(bounds),
            hoist_min_fraction: fraction,
            pretension: lit(20.0),
            floor_fraction: lit(DEFAULT_HOIST_FLOOR_FRACTION),
            mass_uncertainty_pct: T::zero(),
            floor_latency: T::zero(),
            floor_margin: T::zero(),
        }
    }

    /// The same settings with another plant model (e.g. a wrong mass estimate); the hoist guard
    /// keeps its fraction of the new `m̂ g`.
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AllocationSettings, PlantModel};
    /// let p = PlantModel::<f64>::paper().with_mass_error_pct(20.0).unwrap();
    /// let s = AllocationSettings::paper().with_plant(p);
    /// assert!((s.hoist_min() - 0.35 * 30.0 * 9.8).abs() < 1e-9);
    /// ```
    #[must_use]
    pub fn with_plant(mut self, plant: PlantModel<T>) -> Self {
        let guard = self.hoist_min_fraction * plant.payload().mass() * plant.payload().gravity();
        // The fraction of a valid guard times a valid weight is finite and ≥ 0.
        self.bounds = self.bounds.with_hoist_min(guard).unwrap_or(self.bounds);
        self.plant = plant;
        self
    }

    /// The same settings with the plant's payload mass replaced by `mass` \[kg\] (the hoist
    /// guard follows); unchanged for a non-finite or non-positive mass.
    fn with_mass_estimate(self, mass: T) -> Self {
        let gravity = self.plant.payload().gravity();
        match crate::payload::Payload::new(mass, gravity) {
            Ok(payload) => {
                let mut plant = self.plant;
                plant.payload = payload;
                self.with_plant(plant)
            }
            Err(_) => self,
        }
    }

    /// The law's plant model.
    #[must_use]
    pub fn plant(&self) -> &PlantModel<T> {
        &self.plant
    }
    /// Tension bounds.
    #[must_use]
    pub fn bounds(&self) -> TensionBounds<T> {
        self.bounds
    }
    /// Hoist guard `F_R,min` \[N\].
    #[must_use]
    pub fn hoist_min(&self) -> T {
        self.bounds.hoist_min()
    }
    /// Preferred mean tagline tension \[N\].
    #[must_use]
    pub fn pretension(&self) -> T {
        self.pretension
    }
    /// The hoist guard's fraction of `m̂ g` (the guard is [`AllocationSettings::hoist_min`]).
    ///
    /// # Example
    /// ```
    /// let s = ttas::control::AllocationSettings::<f64>::paper();
    /// assert_eq!(s.hoist_min_fraction(), 0.35);
    /// ```
    #[must_use]
    pub fn hoist_min_fraction(&self) -> T {
        self.hoist_min_fraction
    }

    /// What the law's model says about the current sample.
    fn estimate(&self, m: &Measurement<T>) -> Estimate<T> {
        let kin = self.plant.crane().kinematics(&m.ship);
        let scale = self.plant.hoist_length_scale();
        let (l, l_dd) = (m.hoist[0] * scale, m.hoist[2] * scale);
        let (theta, psi, theta_dot, psi_dot) = (m.swing[0], m.swing[1], m.swing[2], m.swing[3]);
        let (u, e_theta, e_psi) = rope_basis(theta, psi);
        let cos_psi = psi.cos();
        let omega2 = cos_psi * cos_psi * theta_dot * theta_dot + psi_dot * psi_dot;
        let payload = kin.jib_head.position + u * l;
        let exits = kin.exits.map(|q| q.position - payload);
        Estimate {
            d_acc: kin.jib_head.acceleration,
            u,
            offset: (u + Vector3::z()) * l,
            rel_vel: (e_theta * theta_dot + e_psi * psi_dot) * l,
            exits,
            omega2,
            l,
            l_dd,
        }
    }

    /// The hoist bound of the allocation at this sample: the guard `hoist_min_fraction·m̂ g`,
    /// raised where the hard floor over the mass interval asks more (see
    /// [`AllocationSettings::with_hoist_floor`]). `a_h = w·h/m̂` is the load's acceleration
    /// demand along the hoist now, `a_ahead` its value where the command will act (the
    /// smaller of the two is used).
    fn hoist_bound(&self, a_h: T, a_ahead: T) -> T {
        let guard = self.bounds.hoist_min();
        let m = self.plant.payload().mass();
        let g = self.plant.payload().gravity();
        let one = T::one();
        let a_min = if self.floor_margin.is_zero() {
            a_h.min(a_ahead)
        } else {
            a_h.min(a_ahead) - self.floor_margin
        };
        let excess = a_min - self.floor_fraction * g;
        let k = one + self.mass_uncertainty_pct / lit::<T>(100.0);
        // The mass of the interval `[m̂/k, m̂ k]` that takes the most along-rope share
        // `s_max = min(m·excess)`: the lightest while the demand exceeds the floor's.
        let m_x = if excess >= T::zero() { m / k } else { m * k };
        // floor = m̂ a_h − m_x (a_min − f g), summed as (m̂ a_h − m_x a_min) + f m_x g: with no
        // mass interval and no trend the first term is exactly 0 and the floor is f·m̂·g, the
        // guard's own product, so a floor fraction equal to the guard's adds nothing (bit for
        // bit) and cannot win a tie by rounding.
        let floor = (m * a_h - m_x * a_min) + self.floor_fraction * m_x * g;
        if floor.is_finite() && floor > guard {
            floor
        } else {
            guard
        }
    }

    /// Bounded tensions producing `f_des⊥` (or the largest feasible scaling of it); the
    /// pretension on every line if the geometry is degenerate or the inputs non-finite.
    /// `trend`: the previous sample's `a_h` and the horizon in samples over which its change
    /// is carried forward (the floor then holds for the demand the command will meet).
    /// Returns the tensions, what limited them and the load's `a_h` at this sample.
    fn allocate(
        &self,
        est: &Estimate<T>,
        f_des: &Vector3<T>,
        trend: Option<(T, T)>,
    ) -> ([T; 3], CommandLimit, Option<T>) {
        let fallback = (
            self.bounds.clamp_lines([self.pretension; 3]),
            CommandLimit::Fallback,
            None,
        );
        let Ok(geometry) = LineGeometry::from_directions(&(-est.u), &est.exits, lit(MAX_CONDITION))
        else {
            return fallback;
        };
        let Ok(load) = self
            .plant
            .payload()
            .swinging(&est.d_acc, &est.u, est.l, est.l_dd, est.omega2)
        else {
            return fallback;
        };
        let a_h = -load.demand().dot(&est.u) / self.plant.payload().mass();
        let a_ahead = match trend {
            Some((previous, horizon)) if previous.is_finite() => a_h + (a_h - previous) * horizon,
            _ => a_h,
        };
        let hoist_min = self.hoist_bound(a_h, a_ahead);
        let Ok(bounds) = self.bounds.with_hoist_min(hoist_min) else {
            return fallback;
        };
        let problem = StaticsProblem::new(geometry, load, bounds);
        let a = match allocate(&problem, f_des, Preference::MeanTension(self.pretension)) {
            Ok(a) => a,
            Err(_) => return fallback,
        };
        let limit = match a.status {
            AllocationStatus::Exact => CommandLimit::None,
            AllocationStatus::Scaled { lower, upper } => {
                if lower == Constraint::Hoist || upper == Constraint::Hoist {
                    CommandLimit::HoistFloor
                } else {
                    CommandLimit::Saturated
                }
            }
            AllocationStatus::Infeasible(c) if c.lower == Constraint::Hoist => {
                // Not even λ = 0 holds the floor within the tension bounds: the tensions that
                // give the highest hoist tension the bounds allow (no swing reduction).
                let Ok(free) = bounds.with_hoist_min(T::zero()) else {
                    return fallback;
                };
                let problem = StaticsProblem::new(geometry, load, free);
                let best = allocate(
                    &problem,
                    &Vector3::zeros(),
                    Preference::HoistTension(lit(crate::statics::MAX_FORCE)),
                );
                return match best {
                    Ok(b) => (
                        self.bounds
                            .clamp_lines([b.tensions[0], b.tensions[1], b.tensions[2]]),
                        CommandLimit::FloorOutOfReach,
                        Some(a_h),
                    ),
                    Err(_) => fallback,
                };
            }
            // Two tension bounds conflict (the hoist is not the limit): clamped, as allocated.
            AllocationStatus::Infeasible(_) => CommandLimit::Saturated,
        };
        (
            self.bounds
                .clamp_lines([a.tensions[0], a.tensions[1], a.tensions[2]]),
            limit,
            Some(a_h),
        )
    }
}

/// The law's model-based picture of one sample.
#[derive(Debug, Clone, Copy)]
struct Estimate<T: Scalar> {
    d_acc: Vector3<T>,
    u: Vector3<T>,
    offset: Vector3<T>,
    rel_vel: Vector3<T>,
    exits: [Vector3<T>; 3],
    /// `ω² = cos²ψ θ̇² + ψ̇²`, the rope length and its second derivative (the law's estimates):
    /// the swinging load's inputs.
    omega2: T,
    l: T,
    l_dd: T,
}

/// The paper's principle ("air damping"): a tagline resultant `f = −c·ṙ⊥` opposing the swing
/// velocity relative to the jib head, turned into bounded tensions by the statics allocation.
///
/// The paper gives neither its gain nor its tension range; this crate's default is
/// `c = 60 N·s/m` (about 0.4 of critical damping for the 1.2 m, 25 kg pendulum) with the
/// actuator range `\[5, 150\]` N and a 20 N pretension.
///
/// # Example
/// ```
/// use ttas::control::{AirDamping, AllocationSettings, Measurement, TensionLaw};
/// let mut law = AirDamping::new(AllocationSettings::<f64>::paper(), 60.0).unwrap();
/// let t = law.command(&Measurement::at_rest(1.2));
/// // No swing: only the pretension, balanced horizontally.
/// assert!(t.iter().all(|&x| (5.0..=150.0).contains(&x)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirDamping<T: Scalar> {
    settings: AllocationSettings<T>,
    damping: T,
    limit: CommandLimit,
}

impl<T: Scalar> AirDamping<T> {
    /// Damping coefficient `c` ≥ 0 \[N·s/m\].
    ///
    /// # Errors
    /// [`ParamError`] naming `damping`.
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AirDamping, AllocationSettings};
    /// assert!(AirDamping::new(AllocationSettings::<f64>::paper(), f64::NAN).is_err());
    /// ```
    pub fn new(settings: AllocationSettings<T>, damping: T) -> Result<Self, ParamError> {
        Ok(Self {
            settings,
            damping: check::non_negative("damping", damping)?,
            limit: CommandLimit::None,
        })
    }

    /// The crate's preset: [`AllocationSettings::paper`] and `c` = 60 N·s/m (a value the
    /// paper does not give; see `docs/reproduction.md` for what it does).
    ///
    /// # Example
    /// ```
    /// let law = ttas::control::AirDamping::<f64>::paper();
    /// assert_eq!(law.damping(), 60.0);
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self {
            settings: AllocationSettings::paper(),
            damping: lit(60.0),
            limit: CommandLimit::None,
        }
    }

    /// Damping coefficient `c` \[N·s/m\].
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AirDamping, AllocationSettings};
    /// let law = AirDamping::new(AllocationSettings::<f64>::paper(), 250.0).unwrap();
    /// assert_eq!(law.damping(), 250.0);
    /// ```
    #[must_use]
    pub fn damping(&self) -> T {
        self.damping
    }

    /// The allocation settings.
    ///
    /// # Example
    /// ```
    /// let law = ttas::control::AirDamping::<f64>::paper();
    /// assert_eq!(law.settings().pretension(), 20.0);
    /// ```
    #[must_use]
    pub fn settings(&self) -> &AllocationSettings<T> {
        &self.settings
    }
}

impl<T: Scalar> TensionLaw<T> for AirDamping<T> {
    fn name(&self) -> &'static str {
        "air damping (paper principle)"
    }
    // Memoryless: `command` reads only the measurement (the copy is the law's parameters).
    fn memoryless_command(&self, m: &Measurement<T>) -> Option<[T; 3]> {
        let mut law = *self;
        Some(law.command(m))
    }
    fn command(&mut self, m: &Measurement<T>) -> [T; 3] {
        let est = self.settings.estimate(m);
        let f_des = -est.rel_vel * self.damping;
        let (tensions, limit, _) = self.settings.allocate(&est, &f_des, None);
        self.limit = limit;
        tensions
    }
    fn set_mass_estimate(&mut self, mass: T) {
        self.settings = self.settings.with_mass_estimate(mass);
    }
    fn last_limit(&self) -> CommandLimit {
        self.limit
    }
}

/// Gains of the [`Tracking`] law, in acceleration units (independent of the mass):
/// `a_des = −kp·r − kd·ṙ⊥ − ki·∫r`, and the lead factor `k_lead` applied to the sample-to-sample
/// change of the wanted force (`f_cmd = f + k_lead (f − f_prev)`), which compensates the winch lag
/// and the sample-and-hold delay: `k_lead ≈ (τ + T_s/2)/T_s`.
///
/// # Example
/// ```
/// use ttas::control::TrackingGains;
/// let g = TrackingGains::<f64>::default_for(0.1, 0.02).unwrap();
/// assert!((g.lead() - 5.5).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingGains<T: Scalar> {
    kp: T,
    kd: T,
    ki: T,
    lead: T,
}

impl<T: Scalar> TrackingGains<T> {
    /// All gains finite and ≥ 0: `kp` \[1/s²\], `kd` \[1/s\], `ki` \[1/s³\], `lead` \[–\].
    ///
    /// # Errors
    /// [`ParamError`] naming the gain.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::control::TrackingGains::new(-1.0_f64, 1.0, 0.0, 0.0).is_err());
    /// ```
    pub fn new(kp: T, kd: T, ki: T, lead: T) -> Result<Self, ParamError> {
        Ok(Self {
            kp: check::non_negative("kp", kp)?,
            kd: check::non_negative("kd", kd)?,
            ki: check::non_negative("ki", ki)?,
            lead: check::non_negative("lead", lead)?,
        })
    }

    /// This crate's tuning for a winch time constant `tau` and sample period `ts` \[s\]:
    /// closed-loop `kp = 64 s⁻²` (8 rad/s), `kd = 12 s⁻¹` (ζ ≈ 0.75), `ki = 0`,
    /// `lead = (τ + T_s/2)/T_s`.
    ///
    /// # Errors
    /// [`ParamError`] for non-positive `tau` or `ts`.
    ///
    /// # Example
    /// ```
    /// assert!(ttas::control::TrackingGains::<f64>::default_for(0.1, 0.0).is_err());
    /// ```
    pub fn default_for(tau: T, ts: T) -> Result<Self, ParamError> {
        check::positive("tau", tau)?;
        check::positive("sample_period", ts)?;
        Self::new(
            lit(64.0),
            lit(12.0),
            T::zero(),
            (tau + ts * lit::<T>(0.5)) / ts,
        )
    }
    /// No feedback and no lead (every gain zero).
    pub(crate) fn zero() -> Self {
        Self {
            kp: T::zero(),
            kd: T::zero(),
            ki: T::zero(),
            lead: T::zero(),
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
    /// Lead factor \[–\].
    #[must_use]
    pub fn lead(&self) -> T {
        self.lead
    }
}

/// The tracking law: holds the payload under the jib head.
///
/// ```text
/// a_des = −kp r − kd ṙ⊥ − ki ∫r dt                 (relative to the plumb line under D)
/// f     = m̂ (D̈ + a_des)                            (feedforward of the force to follow D)
/// f_cmd = f + k_lead (f − f_prev)                   (winch-lag and hold-delay lead)
/// T     = allocate(f_cmd⊥; T ∈ [T_min, T_max], F_R ≥ F_R,min, mean T → pretension)
/// ```
///
/// Anti-windup: the integral is frozen while the allocation saturates.
///
/// # Example
/// ```
/// use ttas::control::{AllocationSettings, Measurement, TensionLaw, Tracking, TrackingGains};
/// let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
/// let mut law = Tracking::new(AllocationSettings::<f64>::paper(), gains, 0.02).unwrap();
/// let t = law.command(&Measurement::at_rest(1.2));
/// assert!(t.iter().all(|&x| (5.0..=150.0).contains(&x)));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracking<T: Scalar> {
    settings: AllocationSettings<T>,
    gains: TrackingGains<T>,
    sample_period: T,
    previous: Option<Vector3<T>>,
    /// `previous` before the last command (restored when that command is missed).
    before: Option<Vector3<T>>,
    integral: Vector3<T>,
    /// The load's acceleration demand along the hoist `a_h` at the last sample.
    demand: Option<T>,
    limit: CommandLimit,
}

impl<T: Scalar> Tracking<T> {
    /// The law with its settings, gains and controller sample period `sample_period` > 0 \[s\]
    /// (used by the integral term).
    ///
    /// # Errors
    /// [`ParamError`] naming `sample_period`.
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AllocationSettings, Tracking, TrackingGains};
    /// let g = TrackingGains::default_for(0.1, 0.02).unwrap();
    /// assert!(Tracking::new(AllocationSettings::<f64>::paper(), g, -0.02).is_err());
    /// ```
    pub fn new(
        settings: AllocationSettings<T>,
        gains: TrackingGains<T>,
        sample_period: T,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            settings,
            gains,
            sample_period: check::positive("sample_period", sample_period)?,
            previous: None,
            before: None,
            integral: Vector3::zeros(),
            demand: None,
            limit: CommandLimit::None,
        })
    }
}

impl<T: Scalar> Tracking<T> {
    /// The law's memory between samples (what [`TensionLaw::reset`] clears): a snapshot to
    /// restore with [`Tracking::set_memory`], beside a plant's
    /// [`PlantState`](crate::simulation::PlantState).
    ///
    /// # Example
    /// ```
    /// use ttas::control::{AllocationSettings, Measurement, TensionLaw, Tracking, TrackingGains};
    /// let gains = TrackingGains::default_for(0.1, 0.02)?;
    /// let mut law = Tracking::new(AllocationSettings::<f64>::paper(), gains, 0.02)?;
    /// let mut m = Measurement::at_rest(1.2);
    /// m.swing[0] = 0.05;
    /// law.command(&m);
    /// let saved = law.memory();
    /// let next = law.command(&m);
    /// law.set_memory(saved)?;
    /// assert_eq!(law.command(&m), next);
    /// # Ok::<(), ttas::ParamError>(())
    /// ```
    #[must_use]
    pub fn memory(&self) -> TrackingMemory<T> {
        TrackingMemory {
            previous: self.previous,
            integral: self.integral,
            demand: self.demand,
        }
    }

    /// Sets the law's memory (see [`Tracking::memory`]).
    ///
    /// # Errors
    /// [`ParamError::NotFinite`] naming `previous` or `integral` for a non-finite component;
    /// the law is then unchanged.
    pub fn set_memory(&mut self, memory: TrackingMemory<T>) -> Result<(), ParamError> {
        if let Some(p) = memory.previous {
            for x in p.iter() {
                check::finite("previous", *x)?;
            }
        }
        for x in memory.integral.iter() {
            check::finite("integral", *x)?;
        }
        if let Some(a) = memory.demand {
            check::finite("demand", a)?;
        }
        self.previous = memory.previous;
        self.before = memory.previous;
        self.integral = memory.integral;
        self.demand = memory.demand;
        Ok(())
    }
}

/// The memory of a [`Tracking`] law between samples ([`Tracking::memory`]).
///
/// # Example
/// See [`Tracking::memory`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TrackingMemory<T: Scalar> {
    /// The last sample's wanted tagline resultant (before the lead) \[N\], `None` before the
    /// first command.
    pub previous: Option<Vector3<T>>,
    /// The integral of the payload's offset from the jib head \[m·s\] (anti-windup: not
    /// integrated while the allocation saturates).
    pub integral: Vector3<T>,
    /// The load's acceleration demand along the hoist at the last sample \[m/s²\] (the hoist
    /// floor carries its change forward), `None` before the first command.
    #[cfg_attr(feature = "serde", serde(default))]
    pub demand: Option<T>,
}

impl<T: Scalar> TensionLaw<T> for Tracking<T> {
    fn name(&self) -> &'static str {
        "tracking"
    }
    fn command(&mut self, m: &Measurement<T>) -> [T; 3] {
        let est = self.settings.estimate(m);
        let g = &self.gains;
        let a_des = -(est.offset * g.kp + est.rel_vel * g.kd + self.integral * g.ki);
        let f = (est.d_acc + a_des) * self.settings.plant.payload().mass();
        let f = f - est.u * f.dot(&est.u);
        let f_cmd = match self.previous {
            Some(prev) => f + (f - prev) * g.lead,
            None => f,
        };
        self.before = self.previous;
        self.previous = Some(f);
        let horizon = g.lead + self.settings.floor_latency / self.sample_period;
        // The look-ahead is the hard floor's, engaged with a stated mass interval or latency;
        // without them the floor is the fraction of the believed weight, as the guard is.
        let engaged = self.settings.mass_uncertainty_pct > T::zero()
            || self.settings.floor_latency > T::zero()
            || self.settings.floor_margin > T::zero();
        let trend = if engaged {
            self.demand.map(|a| (a, horizon))
        } else {
            None
        };
        let (tensions, limit, demand) = self.settings.allocate(&est, &f_cmd, trend);
        self.demand = demand;
        if limit == CommandLimit::None {
            self.integral += est.offset * self.sample_period;
        }
        self.limit = limit;
        tensions
    }
    fn reset(&mut self) {
        self.previous = None;
        self.before = None;
        self.integral = Vector3::zeros();
        self.demand = None;
        self.limit = CommandLimit::None;
    }
    fn last_limit(&self) -> CommandLimit {
        self.limit
    }
    fn set_mass_estimate(&mut self, mass: T) {
        self.settings = self.settings.with_mass_estimate(mass);
    }
    /// The lead's next step is taken against the wanted force of the last command that acts.
    fn command_missed(&mut self) {
        self.previous = self.before;
    }
}

/// `serde` (feature `serde`), each validated by its constructor:
///
/// - [`AllocationSettings`]: `{plant, bounds, hoist_min_fraction, pretension,
///   hoist_floor_fraction, mass_uncertainty_pct, floor_latency, floor_margin}` (`floor_margin`
///   written only when not zero); missing fields
///   take [`AllocationSettings::paper`]. `bounds.hoist_min` is written out (it is the guard
///   `hoist_min_fraction·m̂·g`) but replaced by the guard on reading, as
///   [`AllocationSettings::new`] does.
/// - [`AirDamping`]: `{settings, damping}`; `damping` required, `settings` defaults to
///   [`AllocationSettings::paper`].
/// - [`TrackingGains`]: `{kp, kd, ki, lead}`, all required.
/// - [`Tracking`]: its parameters `{settings, gains, sample_period}` only (`settings` defaults
///   to [`AllocationSettings::paper`]); the runtime state (previous command, integral) is not
///   serialised: a deserialised law starts reset.
#[cfg(feature = "serde")]
mod serde_impl {
    use serde::{Deserialize, Serialize};

    use super::{AirDamping, AllocationSettings, PlantModel, Tracking, TrackingGains};
    use crate::scalar::Scalar;
    use crate::statics::TensionBounds;
    use crate::validate::ParamError;

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "AllocationSettings",
        default,
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct SettingsRepr<T: Scalar> {
        plant: PlantModel<T>,
        bounds: TensionBounds<T>,
        hoist_min_fraction: T,
        pretension: T,
        hoist_floor_fraction: T,
        mass_uncertainty_pct: T,
        floor_latency: T,
        #[serde(skip_serializing_if = "is_zero")]
        floor_margin: T,
    }

    fn is_zero<T: Scalar>(x: &T) -> bool {
        x.is_zero()
    }

    impl<T: Scalar> From<&AllocationSettings<T>> for SettingsRepr<T> {
        fn from(s: &AllocationSettings<T>) -> Self {
            let (hoist_floor_fraction, mass_uncertainty_pct) = s.hoist_floor();
            Self {
                plant: s.plant,
                bounds: s.bounds,
                hoist_min_fraction: s.hoist_min_fraction,
                pretension: s.pretension,
                hoist_floor_fraction,
                mass_uncertainty_pct,
                floor_latency: s.floor_latency,
                floor_margin: s.floor_margin,
            }
        }
    }

    impl<T: Scalar> Default for SettingsRepr<T> {
        fn default() -> Self {
            Self::from(&AllocationSettings::paper())
        }
    }

    impl<T: Scalar> SettingsRepr<T> {
        fn build(self) -> Result<AllocationSettings<T>, ParamError> {
            AllocationSettings::new(
                self.plant,
                self.bounds,
                self.hoist_min_fraction,
                self.pretension,
            )?
            .with_hoist_floor(self.hoist_floor_fraction, self.mass_uncertainty_pct)?
            .with_floor_latency(self.floor_latency)?
            .with_floor_margin(self.floor_margin)
        }
    }

    crate::serde_impls::via_repr!(AllocationSettings, SettingsRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "AirDamping",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct AirRepr<T: Scalar> {
        #[serde(default = "AllocationSettings::paper")]
        settings: AllocationSettings<T>,
        damping: T,
    }

    impl<T: Scalar> From<&AirDamping<T>> for AirRepr<T> {
        fn from(a: &AirDamping<T>) -> Self {
            Self {
                settings: a.settings,
                damping: a.damping,
            }
        }
    }

    impl<T: Scalar> AirRepr<T> {
        fn build(self) -> Result<AirDamping<T>, ParamError> {
            AirDamping::new(self.settings, self.damping)
        }
    }

    crate::serde_impls::via_repr!(AirDamping, AirRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "TrackingGains",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct GainsRepr<T: Scalar> {
        kp: T,
        kd: T,
        ki: T,
        lead: T,
    }

    impl<T: Scalar> From<&TrackingGains<T>> for GainsRepr<T> {
        fn from(g: &TrackingGains<T>) -> Self {
            Self {
                kp: g.kp,
                kd: g.kd,
                ki: g.ki,
                lead: g.lead,
            }
        }
    }

    impl<T: Scalar> GainsRepr<T> {
        fn build(self) -> Result<TrackingGains<T>, ParamError> {
            TrackingGains::new(self.kp, self.kd, self.ki, self.lead)
        }
    }

    crate::serde_impls::via_repr!(TrackingGains, GainsRepr);

    #[derive(Serialize, Deserialize)]
    #[serde(
        rename = "Tracking",
        deny_unknown_fields,
        bound(
            serialize = "T: Scalar + Serialize",
            deserialize = "T: Scalar + Deserialize<'de>"
        )
    )]
    struct TrackingRepr<T: Scalar> {
        #[serde(default = "AllocationSettings::paper")]
        settings: AllocationSettings<T>,
        gains: TrackingGains<T>,
        sample_period: T,
    }

    impl<T: Scalar> From<&Tracking<T>> for TrackingRepr<T> {
        fn from(t: &Tracking<T>) -> Self {
            Self {
                settings: t.settings,
                gains: t.gains,
                sample_period: t.sample_period,
            }
        }
    }

    impl<T: Scalar> TrackingRepr<T> {
        fn build(self) -> Result<Tracking<T>, ParamError> {
            Tracking::new(self.settings, self.gains, self.sample_period)
        }
    }

    crate::serde_impls::via_repr!(Tracking, TrackingRepr);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::payload::Payload;
    use proptest::prelude::*;

    /// The true hoist tension `F_R = w(m)·h − f·h` the law's tensions give for a payload of
    /// mass `m` in the state the law measured (its own exact geometry).
    fn true_hoist(
        settings: &AllocationSettings<f64>,
        meas: &Measurement<f64>,
        t: [f64; 3],
        m: f64,
    ) -> f64 {
        let est = settings.estimate(meas);
        let g = settings.plant().payload().gravity();
        let load = Payload::new(m, g)
            .unwrap()
            .swinging(&est.d_acc, &est.u, est.l, est.l_dd, est.omega2)
            .unwrap();
        let h = -est.u;
        let f: Vector3<f64> = (0..3).map(|i| est.exits[i].normalize() * t[i]).sum();
        load.demand().dot(&h) - f.dot(&h)
    }

    fn measurement(swing: [f64; 4], acc: [f64; 3], roll: f64, l: f64) -> Measurement<f64> {
        let mut m = Measurement::at_rest(l);
        m.swing = crate::swing::SwingState::new(swing[0], swing[1], swing[2], swing[3]);
        m.ship.angle.x = roll;
        m.ship.translation.acceleration = Vector3::new(acc[0], acc[1], acc[2]);
        m
    }

    fn tracking(settings: AllocationSettings<f64>) -> Tracking<f64> {
        let gains = TrackingGains::default_for(0.1, 0.02).unwrap();
        Tracking::new(settings, gains, 0.02).unwrap()
    }

    /// With the defaults the floor adds nothing to the guard on a first command (no trend):
    /// the bound is the guard itself, bit for bit.
    #[test]
    #[allow(clippy::float_cmp)] // the same value, passed through
    fn default_floor_is_the_guard() {
        let s = AllocationSettings::<f64>::paper();
        for a_h in [2.0, 9.8, 15.0] {
            assert_eq!(s.hoist_bound(a_h, a_h), s.hoist_min());
        }
        // A falling demand ahead raises the bound: 0.3 m g + m (a_h − a_ahead) = 73.5 + 50.
        let raised = s.hoist_bound(9.8, 7.8);
        assert!(
            (raised - (0.3 * 25.0 * 9.8 + 25.0 * 2.0)).abs() < 1e-9,
            "{raised}"
        );
    }

    /// A jib head falling at 6 m/s² with a swing to correct: the law gives up swing reduction
    /// for the floor, and the hoist keeps 0.3 m g for every mass of the interval.
    #[test]
    fn the_floor_scales_the_force_down_first() {
        let s = AllocationSettings::paper()
            .with_hoist_floor(0.3, 30.0)
            .unwrap();
        let meas = measurement([0.2, -0.1, 0.8, 0.5], [0.0, 0.0, -6.0], 0.0, 1.2);
        let mut law = tracking(s);
        let t = law.command(&meas);
        assert!(
            law.last_limit().gave_up_for_floor(),
            "{:?}",
            law.last_limit()
        );
        for m in [25.0 / 1.3, 25.0, 25.0 * 1.3] {
            let f_r = true_hoist(&s, &meas, t, m);
            assert!(f_r >= 0.3 * m * 9.8 - 1e-9, "m = {m}: F_R = {f_r}");
        }
        // Where the load's demand is high (a jib head rising at 4 m/s²), the lightest payload
        // of the interval needs more than the guard: `F_R,model ≥ m̂ a_h − m_lo (a_h − φ g)`.
        let (a_h, m_lo) = (9.8 + 4.0, 25.0 / 1.3);
        let bound = s.hoist_bound(a_h, a_h);
        let expected = 25.0 * a_h - m_lo * (a_h - 0.3 * 9.8);
        assert!(
            (bound - expected).abs() < 1e-9 && bound > s.hoist_min(),
            "{bound}"
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// Whatever the measured swing, ship attitude and jib-head acceleration, and whatever
        /// the true mass within the stated interval: the law's first command keeps the hoist at
        /// or above `φ m g` (1e-9 N: the clamp of the tensions into their bounds, a rounding),
        /// or says the floor was out of reach, and every tension is within its bounds.
        #[test]
        fn the_floor_holds_over_the_mass_interval(
            th in -0.4..0.4_f64, ps in -0.4..0.4_f64,
            thd in -1.5..1.5_f64, psd in -1.5..1.5_f64,
            ax in -3.0..3.0_f64, ay in -3.0..3.0_f64, az in -7.0..5.0_f64,
            roll in -0.15..0.15_f64, l in 0.6..1.8_f64,
            u in 0.0..40.0_f64, frac in 0.0..1.0_f64, fraction in 0.1..0.5_f64,
            err in -25.0..25.0_f64,
        ) {
            let plant = PlantModel::paper().with_mass_error_pct(err).unwrap();
            let s = AllocationSettings::paper()
                .with_plant(plant)
                .with_hoist_floor(fraction, u)
                .unwrap();
            let meas = measurement([th, ps, thd, psd], [ax, ay, az], roll, l);
            let mut law = tracking(s);
            let t = law.command(&meas);
            prop_assert!(t.iter().all(|&x| (5.0..=150.0).contains(&x)));
            let m_hat = s.plant().payload().mass();
            let k = 1.0 + u / 100.0;
            let m = m_hat / k + frac * (m_hat * k - m_hat / k);
            match law.last_limit() {
                CommandLimit::FloorOutOfReach | CommandLimit::Fallback => {}
                _ => {
                    let f_r = true_hoist(&s, &meas, t, m);
                    prop_assert!(f_r >= fraction * m * 9.8 - 1e-9, "F_R {} < {}", f_r, fraction * m * 9.8);
                }
            }
        }

        /// With a floor margin `μ`, a jib-head acceleration measured up to `μ` off the truth (in
        /// any direction) still leaves the true hoist at or above `φ m g` over the mass interval;
        /// without the margin the same error can take it below.
        #[test]
        fn the_floor_margin_covers_a_measured_acceleration_error(
            th in -0.4..0.4_f64, ps in -0.4..0.4_f64,
            thd in -1.5..1.5_f64, psd in -1.5..1.5_f64,
            ax in -3.0..3.0_f64, ay in -3.0..3.0_f64, az in -7.0..5.0_f64,
            l in 0.6..1.8_f64, u in 0.0..40.0_f64, frac in 0.0..1.0_f64,
            margin in 0.01..0.5_f64, dir in prop::array::uniform3(-1.0..1.0_f64),
        ) {
            let s = AllocationSettings::paper()
                .with_hoist_floor(0.3, u)
                .unwrap()
                .with_floor_margin(margin)
                .unwrap();
            let meas = measurement([th, ps, thd, psd], [ax, ay, az], 0.0, l);
            let d = Vector3::from(dir);
            prop_assume!(d.norm() > 1e-3);
            let d = d.normalize() * margin;
            let truth = measurement([th, ps, thd, psd], [ax + d.x, ay + d.y, az + d.z], 0.0, l);
            let mut law = tracking(s);
            let t = law.command(&meas);
            let m_hat = s.plant().payload().mass();
            let k = 1.0 + u / 100.0;
            let m = m_hat / k + frac * (m_hat * k - m_hat / k);
            if !matches!(law.last_limit(), CommandLimit::FloorOutOfReach | CommandLimit::Fallback) {
                let f_r = true_hoist(&s, &truth, t, m);
                prop_assert!(f_r >= 0.3 * m * 9.8 - 1e-9, "F_R {} < {}", f_r, 0.3 * m * 9.8);
            }
        }
    }

    /// The margin lowers the demand the floor holds for by exactly `μ`: the bound rises by
    /// `m_lo μ` where the lightest mass of the interval takes the most along-rope share.
    #[test]
    fn the_floor_margin_raises_the_bound_by_the_lightest_mass_times_the_margin() {
        let s = AllocationSettings::<f64>::paper()
            .with_hoist_floor(0.3, 30.0)
            .unwrap();
        let with = s.with_floor_margin(0.04).unwrap();
        let a_h = 9.8 + 4.0;
        let rise = with.hoist_bound(a_h, a_h) - s.hoist_bound(a_h, a_h);
        assert!((rise - 25.0 / 1.3 * 0.04).abs() < 1e-9, "{rise}");
        assert!(AllocationSettings::<f64>::paper()
            .with_floor_margin(-0.1)
            .is_err());
        assert!(AllocationSettings::<f64>::paper()
            .with_floor_margin(f64::NAN)
            .is_err());
    }
}
