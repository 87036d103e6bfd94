//! `[payload]` with its model (`model = "point_mass" | "rigid"`), `[hoist_rope]` (an elastic
//! hoist rope for the rigid payload) and `[wind]` (the mean wind, its turbulence spectrum and
//! the load's drag): the plain data of the scenario file and their builders into the library
//! types ([`RigidBody`], [`ElasticRope`], [`Wind`](crate::wind::Wind),
//! [`DragLoad`](crate::wind::DragLoad)).
//!
//! The point-mass part of `[payload]` (`mass`, `gravity`, `external_force`) is the library's
//! [`Payload`], validated by its constructors while the table is read (as it always was); the
//! rigid keys are validated when the spec is built, each refusal naming its key
//! (`payload.inertia`, `payload.attachments`, `hoist_rope.ea`, `wind.speed` …).
//!
//! Body axes (`docs/conventions.md`): the rigid payload's coordinates are body coordinates
//! from its centre of mass \[m\]; at the identity attitude the body axes are the inertial
//! `x0, y0, z0` (`z0` up), so a hook at `[0, 0, h]` with `h > 0` hangs the body below it.

#[cfg(feature = "std")]
use serde::Deserialize;
use serde::Serialize;

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use super::error::param;
use super::{key, Problem, SpecError};
use crate::payload::Payload;
use crate::swing::{
    ElasticRope, HoistProfile, HoistRope, Inertia, RigidBody, RigidLoad, RigidState, SwingState,
};
#[cfg(feature = "std")]
use crate::wind::DragLoad;

/// `payload.model`: which payload model the plant runs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename_all = "snake_case")]
pub enum PayloadKind {
    /// The paper's point mass on an inextensible rope (the default; state `[θ, ψ, θ̇, ψ̇]`).
    #[default]
    PointMass,
    /// A rigid body hung by its hook point, the taglines at three body points
    /// ([`RigidBody`]; state `[r, v, q, ω]`).
    Rigid,
}

optional_keys! {
    /// The keys of `[payload]` only the rigid model reads (every one optional; see
    /// `docs/scenarios.md`).
    pub struct RigidSpec {
        /// Principal moments of inertia about the body x, y, z axes \[kg m²\]
        /// ([`Inertia::from_principal`]).
        pub inertia: Option<[f64; 3]>,
        /// The full inertia tensor about the centre of mass, body axes, rows \[kg m²\]
        /// ([`Inertia::new`]: symmetric, positive definite).
        pub inertia_matrix: Option<[[f64; 3]; 3]>,
        /// A homogeneous box of these sides along body x, y, z \[m\] ([`Inertia::solid_box`]).
        pub box_sides: Option<[f64; 3]>,
        /// A homogeneous cylinder `[radius, length]` \[m\], its axis along body z
        /// ([`Inertia::solid_cylinder`]).
        pub cylinder: Option<[f64; 2]>,
        /// The hook point, body coordinates \[m\] (default: the centre of mass).
        pub hook: Option<[f64; 3]>,
        /// The attachment points of taglines 1, 2, 3, body coordinates \[m\] (default: the centre
        /// of mass, each).
        pub attachments: Option<[[f64; 3]; 3]>,
        /// The initial yaw about `z0` \[deg\] (default 0: body axes along the inertial ones).
        pub initial_yaw_deg: Option<f64>,
        /// The constraint's Baumgarte rate \[1/s\] (inextensible rope; default
        /// [`RigidBody::DEFAULT_BAUMGARTE`]).
        pub baumgarte: Option<f64>,
    }
}

impl RigidSpec {
    /// The keys given, by name (a point-mass payload refuses each).
    fn given(&self) -> [(&'static str, bool); 8] {
        [
            ("inertia", self.inertia.is_some()),
            ("inertia_matrix", self.inertia_matrix.is_some()),
            ("box_sides", self.box_sides.is_some()),
            ("cylinder", self.cylinder.is_some()),
            ("hook", self.hook.is_some()),
            ("attachments", self.attachments.is_some()),
            ("initial_yaw_deg", self.initial_yaw_deg.is_some()),
            ("baumgarte", self.baumgarte.is_some()),
        ]
    }
}

/// `[payload]`: the payload model, the load (mass, gravity, external force: the library's
/// [`Payload`], missing keys from [`Payload::paper`]) and the rigid model's keys.
///
/// # Example
/// ```
/// use ttas::spec::{PayloadKind, PayloadSpec};
/// let p: PayloadSpec = toml::from_str("mass = 30.0")?;
/// assert_eq!((p.model, p.payload.mass()), (PayloadKind::PointMass, 30.0));
/// let r: PayloadSpec = toml::from_str(
///     "model = \"rigid\"\nmass = 400.0\nbox_sides = [6.0, 0.4, 0.4]\nhook = [0.0, 0.0, 0.2]")?;
/// assert_eq!((r.model, r.rigid.hook), (PayloadKind::Rigid, Some([0.0, 0.0, 0.2])));
/// assert!(toml::from_str::<PayloadSpec>("gravity = 0.0").is_err()); // Payload::new refuses
/// # Ok::<(), toml::de::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[cfg_attr(feature = "std", serde(try_from = "Repr"))]
#[serde(into = "Repr")]
pub struct PayloadSpec {
    /// `model` (default point mass).
    pub model: PayloadKind,
    /// `mass`, `gravity`, `external_force`.
    pub payload: Payload<f64>,
    /// The rigid model's keys.
    pub rigid: RigidSpec,
}

impl Default for PayloadSpec {
    fn default() -> Self {
        Self::from(Payload::paper())
    }
}

impl From<Payload<f64>> for PayloadSpec {
    /// The point mass `payload`, no rigid key.
    fn from(payload: Payload<f64>) -> Self {
        Self {
            model: PayloadKind::PointMass,
            payload,
            rigid: RigidSpec::default(),
        }
    }
}

/// The table as written: every key of either model in one flat table (serde's `flatten`
/// cannot refuse unknown keys).
#[derive(Debug, Clone, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename = "Payload", deny_unknown_fields)]
struct Repr {
    #[serde(default, skip_serializing_if = "is_point_mass")]
    model: PayloadKind,
    #[serde(default = "paper_mass")]
    mass: f64,
    #[serde(default = "paper_gravity")]
    gravity: f64,
    #[serde(default)]
    external_force: [f64; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    inertia: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    inertia_matrix: Option<[[f64; 3]; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    box_sides: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    cylinder: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    hook: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    attachments: Option<[[f64; 3]; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    initial_yaw_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    baumgarte: Option<f64>,
}

#[allow(clippy::trivially_copy_pass_by_ref)] // serde's `skip_serializing_if` passes a reference
fn is_point_mass(k: &PayloadKind) -> bool {
    *k == PayloadKind::PointMass
}

#[cfg(feature = "std")]
fn paper_mass() -> f64 {
    Payload::<f64>::paper().mass()
}

#[cfg(feature = "std")]
fn paper_gravity() -> f64 {
    Payload::<f64>::paper().gravity()
}

impl From<PayloadSpec> for Repr {
    fn from(p: PayloadSpec) -> Self {
        let f = p.payload.external_force();
        let r = p.rigid;
        Self {
            model: p.model,
            mass: p.payload.mass(),
            gravity: p.payload.gravity(),
            external_force: [f.x, f.y, f.z],
            inertia: r.inertia,
            inertia_matrix: r.inertia_matrix,
            box_sides: r.box_sides,
            cylinder: r.cylinder,
            hook: r.hook,
            attachments: r.attachments,
            initial_yaw_deg: r.initial_yaw_deg,
            baumgarte: r.baumgarte,
        }
    }
}

#[cfg(feature = "std")]
impl TryFrom<Repr> for PayloadSpec {
    type Error = crate::validate::ParamError;

    fn try_from(r: Repr) -> Result<Self, Self::Error> {
        let payload = Payload::new(r.mass, r.gravity)?
            .with_external_force(Vector3::from(r.external_force))?;
        Ok(Self {
            model: r.model,
            payload,
            rigid: RigidSpec {
                inertia: r.inertia,
                inertia_matrix: r.inertia_matrix,
                box_sides: r.box_sides,
                cylinder: r.cylinder,
                hook: r.hook,
                attachments: r.attachments,
                initial_yaw_deg: r.initial_yaw_deg,
                baumgarte: r.baumgarte,
            },
        })
    }
}

/// `[hoist_rope]`: an elastic hoist rope ([`ElasticRope`]: the pull `EA (ρ − l)/l` plus a
/// dashpot while taut), read by the rigid payload only.
///
/// # Example
/// ```
/// let r: ttas::spec::HoistRopeSpec = toml::from_str("ea = 2.0e7\ndamping = 5.0e3")?;
/// assert_eq!((r.ea, r.damping), (2.0e7, Some(5.0e3)));
/// # Ok::<(), toml::de::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct HoistRopeSpec {
    /// Axial rigidity `EA` \[N\] (required).
    pub ea: f64,
    /// Damping `c` \[N s/m\] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
}

/// `wind.profile`: the mean wind's vertical profile ([`WindProfile`](crate::wind::WindProfile)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename_all = "snake_case")]
pub enum WindProfileKind {
    /// Logarithmic, roughness `z0` (default: the open sea's).
    Logarithmic,
    /// Power law, exponent `alpha`.
    Power,
    /// The same speed at every height above the sea.
    Uniform,
}

/// `wind.spectrum`: the along-wind turbulence ([`WindSpectrum`](crate::wind::WindSpectrum)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(rename_all = "snake_case")]
pub enum WindSpectrumKind {
    /// No turbulence: the steady mean wind (the default).
    None,
    /// Frøya (DNV-RP-C205 §2.3.4), from the 10 m mean speed.
    Froya,
    /// Kaimal, standard deviation `sigma` and length scale `length_scale` (default: IEC
    /// 61400-1's at `height`).
    Kaimal,
}

/// `[wind]`: the wind on the rigid payload and its drag (see `docs/scenarios.md`).
///
/// # Example
/// ```
/// let w: ttas::spec::WindSpec = toml::from_str(
///     "speed = 12.0\ndirection_deg = 90.0\nspectrum = \"froya\"\ndrag_areas = [0.5, 5.0, 5.0]")?;
/// assert_eq!(w.speed, 12.0);
/// # Ok::<(), toml::de::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "std", derive(Deserialize))]
#[serde(deny_unknown_fields)]
pub struct WindSpec {
    /// Mean speed at 10 m above the still-water level \[m/s\] (required).
    pub speed: f64,
    /// The direction the wind blows towards, from `x0` towards `y0` \[deg\] (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction_deg: Option<f64>,
    /// Vertical profile (default logarithmic over the open sea).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub profile: Option<WindProfileKind>,
    /// Roughness length of the logarithmic profile \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z0: Option<f64>,
    /// Exponent of the power-law profile.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Turbulence spectrum (default none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<WindSpectrumKind>,
    /// The spectrum's height above the still-water level \[m\] (default 10).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Kaimal: the turbulence's standard deviation \[m/s\] (required with Kaimal).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// Kaimal: the integral length scale \[m\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_scale: Option<f64>,
    /// Seed of the turbulence's phases (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Drag areas `C_d A` along body x, y, z \[m²\] (required).
    pub drag_areas: [f64; 3],
    /// Centre of pressure, body coordinates \[m\] (default: the centre of mass).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centre_of_pressure: Option<[f64; 3]>,
    /// Air density \[kg/m³\] (default [`AIR_DENSITY`](crate::wind::AIR_DENSITY)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub air_density: Option<f64>,
}

impl WindSpec {
    /// The default turbulence seed.
    pub const DEFAULT_SEED: u64 = 1;
}

/// The wind a `[wind]` table builds: the field and the load's drag.
#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltWind {
    /// The wind field (mean and turbulence).
    pub wind: crate::wind::Wind<f64>,
    /// The load's drag.
    pub drag: DragLoad<f64>,
}

#[cfg(feature = "std")]
impl WindSpec {
    /// The wind objects, each value through its library constructor.
    ///
    /// # Errors
    /// [`SpecError`] naming the `wind.*` key refused.
    pub fn build(&self) -> Result<BuiltWind, SpecError> {
        use crate::wind::{
            Amplitudes, FrequencyGrid, MeanWind, Wind, WindProfile, WindSpectrum, REFERENCE_HEIGHT,
        };
        const KEYS: &[(&str, &str)] = &[
            ("u0", "speed"),
            ("mean_speed", "speed"),
            ("direction", "direction_deg"),
            ("drag_areas.x", "drag_areas"),
            ("drag_areas.y", "drag_areas"),
            ("drag_areas.z", "drag_areas"),
            ("centre_of_pressure.x", "centre_of_pressure"),
            ("centre_of_pressure.y", "centre_of_pressure"),
            ("centre_of_pressure.z", "centre_of_pressure"),
        ];
        let wk = |e| param("wind", KEYS, e);
        let kind = self.profile.unwrap_or(WindProfileKind::Logarithmic);
        let foreign = match kind {
            WindProfileKind::Logarithmic => [("alpha", self.alpha.is_some())],
            WindProfileKind::Power => [("z0", self.z0.is_some())],
            WindProfileKind::Uniform => [("z0", self.z0.is_some() || self.alpha.is_some())],
        };
        if let Some((k, _)) = foreign.iter().find(|(_, set)| *set) {
            return Err(SpecError::new(
                key("wind", k),
                Problem::Conflict("the key belongs to another `wind.profile`"),
            ));
        }
        let profile = match kind {
            WindProfileKind::Logarithmic => match self.z0 {
                Some(z0) => WindProfile::logarithmic(z0).map_err(wk)?,
                None => WindProfile::open_sea(),
            },
            WindProfileKind::Power => {
                WindProfile::power(self.alpha.ok_or_else(|| missing("alpha"))?).map_err(wk)?
            }
            WindProfileKind::Uniform => WindProfile::uniform(),
        };
        let direction = self.direction_deg.unwrap_or(0.0);
        if !direction.is_finite() {
            return Err(SpecError::new(
                key("wind", "direction_deg"),
                Problem::NotFinite { value: direction },
            ));
        }
        let mean = MeanWind::new(self.speed, direction.to_radians(), profile).map_err(wk)?;
        let spectrum = self.spectrum.unwrap_or(WindSpectrumKind::None);
        let only_turbulent = [
            ("height", self.height.is_some()),
            ("seed", self.seed.is_some()),
        ];
        let only_kaimal = [
            ("sigma", self.sigma.is_some()),
            ("length_scale", self.length_scale.is_some()),
        ];
        let refused = match spectrum {
            WindSpectrumKind::None => only_turbulent.iter().chain(&only_kaimal).find(|(_, s)| *s),
            WindSpectrumKind::Froya => only_kaimal.iter().find(|(_, s)| *s),
            WindSpectrumKind::Kaimal => None,
        };
        if let Some((k, _)) = refused {
            return Err(SpecError::new(
                key("wind", k),
                Problem::Conflict("the key belongs to another `wind.spectrum`"),
            ));
        }
        let height = self.height.unwrap_or(REFERENCE_HEIGHT);
        let seed = self.seed.unwrap_or(Self::DEFAULT_SEED);
        let series = |s: WindSpectrum<f64>| {
            Wind::new(
                mean,
                &s,
                FrequencyGrid::standard(),
                seed,
                Amplitudes::Deterministic,
            )
            .map_err(wk)
        };
        let wind = match spectrum {
            WindSpectrumKind::None => Wind::steady(mean),
            WindSpectrumKind::Froya => {
                series(WindSpectrum::froya(self.speed, height).map_err(wk)?)?
            }
            WindSpectrumKind::Kaimal => {
                let sigma = self.sigma.ok_or_else(|| missing("sigma"))?;
                let at = mean.speed_at(height);
                series(
                    match self.length_scale {
                        Some(l) => WindSpectrum::kaimal(at, sigma, l),
                        None => WindSpectrum::kaimal_iec(at, sigma, height),
                    }
                    .map_err(wk)?,
                )?
            }
        };
        let mut drag = DragLoad::new(
            Vector3::from(self.drag_areas),
            Vector3::from(self.centre_of_pressure.unwrap_or([0.0; 3])),
        )
        .map_err(wk)?;
        if let Some(rho) = self.air_density {
            drag = drag.with_air_density(rho).map_err(wk)?;
        }
        Ok(BuiltWind { wind, drag })
    }
}

#[cfg(feature = "std")]
fn missing(k: &'static str) -> SpecError {
    SpecError::new(key("wind", k), Problem::Missing { key: k })
}

/// The rigid payload a spec builds: the model and its initial state.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltRigid {
    /// The rigid body (load, hoist profile, hoist rope).
    pub body: RigidBody<f64>,
    /// Its initial state: the hook on the rope at `[initial]`'s angles and rates (an elastic
    /// rope stretched by the load's weight, `m g l / EA`), the body at
    /// `payload.initial_yaw_deg`, not rotating.
    pub initial: RigidState<f64>,
}

/// Library fields of the rigid constructors → the file's keys.
const RIGID_KEYS: &[(&str, &str)] = &[
    ("inertia_xy", "inertia_matrix"),
    ("inertia_xz", "inertia_matrix"),
    ("inertia_yz", "inertia_matrix"),
    ("inertia_largest_moment", "inertia"),
    ("sides", "box_sides"),
    ("radius", "cylinder"),
    ("height", "cylinder"),
    ("hook.x", "hook"),
    ("hook.y", "hook"),
    ("hook.z", "hook"),
    ("attachment_1.x", "attachments"),
    ("attachment_1.y", "attachments"),
    ("attachment_1.z", "attachments"),
    ("attachment_2.x", "attachments"),
    ("attachment_2.y", "attachments"),
    ("attachment_2.z", "attachments"),
    ("attachment_3.x", "attachments"),
    ("attachment_3.y", "attachments"),
    ("attachment_3.z", "attachments"),
];

impl PayloadSpec {
    /// Refuses a rigid key on a point-mass payload.
    pub(super) fn check_point_mass(&self) -> Result<(), SpecError> {
        if let Some((k, _)) = self.rigid.given().iter().find(|(_, set)| *set) {
            return Err(SpecError::new(
                key("payload", k),
                Problem::RigidOnly { key: k },
            ));
        }
        Ok(())
    }

    /// The rigid body on `hoist` with the rope `rope`, at the rope state `swing`.
    pub(super) fn rigid_body(
        &self,
        hoist: HoistProfile<f64>,
        rope: Option<&HoistRopeSpec>,
        swing: &SwingState<f64>,
    ) -> Result<BuiltRigid, SpecError> {
        let r = &self.rigid;
        let pk = |e| param("payload", RIGID_KEYS, e);
        let mass = self.payload.mass();
        let given: [(&'static str, bool); 4] = [
            ("inertia", r.inertia.is_some()),
            ("inertia_matrix", r.inertia_matrix.is_some()),
            ("box_sides", r.box_sides.is_some()),
            ("cylinder", r.cylinder.is_some()),
        ];
        let mut set = given.iter().filter(|(_, s)| *s);
        let inertia = match (set.next(), set.next()) {
            (None, _) => {
                return Err(SpecError::new(
                    key("payload", "inertia"),
                    Problem::Conflict(
                        "a rigid payload needs one of `inertia`, `inertia_matrix`, `box_sides`, \
                         `cylinder`",
                    ),
                ));
            }
            (Some(_), Some((k, _))) => {
                return Err(SpecError::new(
                    key("payload", k),
                    Problem::Conflict(
                        "expected one of `inertia`, `inertia_matrix`, `box_sides`, `cylinder`, \
                         not two",
                    ),
                ));
            }
            (Some(_), None) => {
                if let Some(m) = r.inertia {
                    Inertia::from_principal(m)
                } else if let Some(m) = r.inertia_matrix {
                    Inertia::new(Matrix3::from_row_slice(&[
                        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1],
                        m[2][2],
                    ]))
                } else if let Some(s) = r.box_sides {
                    Inertia::solid_box(mass, s)
                } else {
                    let [radius, length] = r.cylinder.unwrap_or_default();
                    Inertia::solid_cylinder(mass, radius, length)
                }
            }
        }
        .map_err(pk)?;
        let load = RigidLoad::new(self.payload, inertia)
            .with_hook(Vector3::from(r.hook.unwrap_or([0.0; 3])))
            .map_err(pk)?
            .with_attachments(r.attachments.unwrap_or([[0.0; 3]; 3]).map(Vector3::from))
            .map_err(pk)?;
        let mut body = RigidBody::new(load, hoist);
        if let Some(a) = r.baumgarte {
            body = body.with_baumgarte(a).map_err(pk)?;
        }
        if let Some(rope) = rope {
            let elastic = ElasticRope::new(rope.ea, rope.damping.unwrap_or(0.0))
                .map_err(|e| param("hoist_rope", &[("axial_rigidity", "ea")], e))?;
            body = body.with_hoist_rope(HoistRope::Elastic(elastic));
        }
        let yaw = r.initial_yaw_deg.unwrap_or(0.0);
        if !(-360.0..=360.0).contains(&yaw) {
            return Err(SpecError::new(
                key("payload", "initial_yaw_deg"),
                if yaw.is_finite() {
                    Problem::OutOfRange {
                        value: yaw,
                        min: -360.0,
                        max: 360.0,
                    }
                } else {
                    Problem::NotFinite { value: yaw }
                },
            ));
        }
        let attitude = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians());
        let mut initial = body.state_from_rope(0.0, swing, &attitude, &Vector3::zeros());
        if let HoistRope::Elastic(e) = body.hoist_rope() {
            // The rope stretched by the load's weight, `δ = m g l / EA`, along the rope: the
            // hook starts where the static pull carries the weight.
            let hook = Vector3::new(initial[0], initial[1], initial[2])
                + attitude * Vector3::from(r.hook.unwrap_or([0.0; 3]));
            let stretch = self.payload.weight() * hook.norm() / e.axial_rigidity();
            let shift = hook.normalize() * stretch;
            for k in 0..3 {
                initial[k] += shift[k];
            }
        }
        Ok(BuiltRigid { body, initial })
    }
}

#[cfg(all(test, feature = "std"))]
// The values compared are stored as given or copied: exact equality is the claim.
#[allow(clippy::float_cmp)]
mod tests {
    use super::super::PlantSpec;
    use super::*;

    const BASE: &str = "[simulation]\nduration = 1.0\n[hoist]\nkind = \"constant\"\nlength = 1.5\n\
                        [ship]\nkind = \"still\"\n[controller]\nkind = \"none\"\n";
    const RIGID: &str = "[payload]\nmodel = \"rigid\"\nmass = 400.0\nbox_sides = [6.0, 0.4, 0.4]\n\
                         hook = [0.0, 0.0, 0.5]\n";

    fn build(text: &str) -> Result<super::super::Built, SpecError> {
        let spec: PlantSpec = toml::from_str(text).unwrap_or_else(|e| panic!("{e}\n{text}"));
        spec.build(std::path::Path::new("."))
    }

    fn refused(text: &str) -> String {
        let e = build(text).expect_err(text);
        format!("{}: {}", e.key(), e.problem())
    }

    #[test]
    fn the_rigid_payload_builds_from_its_keys() {
        let b = build(&format!(
            "{BASE}{RIGID}attachments = [[3.0, 0.0, 0.0], [-3.0, 0.0, 0.0], [0.0, 0.2, 0.0]]\n\
             initial_yaw_deg = 90.0\n[hoist_rope]\nea = 2.0e7\ndamping = 1.0e3\n"
        ))
        .unwrap();
        let r = b.rigid.clone().unwrap();
        let i = r.body.load().inertia().matrix();
        // The box helper: I_xx = m (b² + c²)/12 about the long axis x.
        assert!((i[(0, 0)] - 400.0 * (0.16 + 0.16) / 12.0).abs() < 1e-9);
        assert_eq!(r.body.load().hook(), Vector3::new(0.0, 0.0, 0.5));
        assert!(
            matches!(r.body.hoist_rope(), HoistRope::Elastic(e) if e.axial_rigidity() == 2.0e7)
        );
        // Yawed by 90°: the body x axis along y0; the hook 1.5 m below the jib head (D = 0 here).
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            r.initial[6],
            r.initial[7],
            r.initial[8],
            r.initial[9],
        ));
        assert!(((q * Vector3::x()) - Vector3::y()).norm() < 1e-15);
        // The elastic rope stretched by m g l / EA.
        let stretch = 400.0 * 9.8 * 1.5 / 2.0e7;
        assert!((r.initial[2] - (-1.5 - stretch - 0.5)).abs() < 1e-15);
        let plant = b.plant().unwrap();
        assert_eq!((plant.state_dim(), plant.model_name()), (16, "rigid body"));
    }

    #[test]
    fn each_inertia_form_is_its_constructor() {
        let with = |k: &str| {
            let text = format!("{BASE}[payload]\nmodel = \"rigid\"\n{k}\n");
            build(&text).map(|b| b.rigid.unwrap().body.load().inertia().matrix())
        };
        let p = with("inertia = [1.0, 2.0, 2.5]").unwrap();
        assert_eq!((p[(0, 0)], p[(1, 1)], p[(2, 2)]), (1.0, 2.0, 2.5));
        let m =
            with("inertia_matrix = [[2.0, 0.1, 0.0], [0.1, 2.0, 0.0], [0.0, 0.0, 3.0]]").unwrap();
        assert_eq!(m[(0, 1)], 0.1);
        let c = with("cylinder = [0.5, 2.0]").unwrap();
        assert!((c[(2, 2)] - 25.0 * 0.25 / 2.0).abs() < 1e-12);
    }

    #[test]
    fn refusals_name_the_key() {
        let cases = [
            (format!("{BASE}[payload]\nmodel = \"rigid\"\n"), "payload.inertia: a rigid payload needs"),
            (
                format!("{BASE}[payload]\nmodel = \"rigid\"\ninertia = [1.0, 1.0, 1.0]\ncylinder = [0.5, 2.0]\n"),
                "payload.cylinder: expected one of",
            ),
            (
                format!("{BASE}[payload]\nmodel = \"rigid\"\ninertia = [1.0, 1.0, 3.0]\n"),
                "payload.inertia:",
            ),
            (
                format!("{BASE}[payload]\nmodel = \"rigid\"\ninertia_matrix = [[2.0, 0.1, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]]\n"),
                "payload.inertia_matrix:",
            ),
            (format!("{BASE}{RIGID}hook = [0.0, 0.0, 2000.0]\n").replacen("hook = [0.0, 0.0, 0.5]\n", "", 1), "payload.hook:"),
            (
                format!("{BASE}{RIGID}attachments = [[0.0, 0.0, 0.0], [0.0, nan, 0.0], [0.0, 0.0, 0.0]]\n"),
                "payload.attachments: expected a finite number",
            ),
            (format!("{BASE}{RIGID}initial_yaw_deg = 400.0\n"), "payload.initial_yaw_deg:"),
            (format!("{BASE}{RIGID}baumgarte = -1.0\n"), "payload.baumgarte:"),
            (format!("{BASE}{RIGID}[hoist_rope]\nea = 0.0\n"), "hoist_rope.ea: expected a number > 0"),
            (format!("{BASE}{RIGID}[hoist_rope]\nea = 1e7\ndamping = -1.0\n"), "hoist_rope.damping:"),
            (format!("{BASE}[payload]\nhook = [0.0, 0.0, 0.1]\n"), "payload.hook: `hook` applies to the rigid payload"),
            (format!("{BASE}[hoist_rope]\nea = 1e7\n"), "hoist_rope: `hoist_rope` applies to the rigid payload"),
            (format!("{BASE}[wind]\nspeed = 10.0\ndrag_areas = [1.0, 1.0, 1.0]\n"), "wind: `wind` applies to the rigid payload"),
            (format!("{BASE}{RIGID}[wind]\nspeed = 200.0\ndrag_areas = [1.0, 1.0, 1.0]\n"), "wind.speed:"),
            (format!("{BASE}{RIGID}[wind]\nspeed = 10.0\ndrag_areas = [1.0, -1.0, 1.0]\n"), "wind.drag_areas:"),
            (format!("{BASE}{RIGID}[wind]\nspeed = 10.0\nspectrum = \"kaimal\"\ndrag_areas = [1.0, 1.0, 1.0]\n"), "wind.sigma: `sigma` is required"),
            (format!("{BASE}{RIGID}[wind]\nspeed = 10.0\nsigma = 1.0\ndrag_areas = [1.0, 1.0, 1.0]\n"), "wind.sigma: the key belongs to another"),
            (format!("{BASE}{RIGID}[wind]\nspeed = 10.0\nprofile = \"power\"\ndrag_areas = [1.0, 1.0, 1.0]\n"), "wind.alpha: `alpha` is required"),
            (format!("{BASE}{RIGID}[wind]\nspeed = 10.0\nz0 = 5.0\ndrag_areas = [1.0, 1.0, 1.0]\n"), "wind.z0:"),
            (format!("{BASE}{RIGID}[wind]\nspeed = 10.0\ndirection_deg = inf\ndrag_areas = [1.0, 1.0, 1.0]\n"), "wind.direction_deg:"),
        ];
        for (text, want) in &cases {
            let got = refused(text);
            assert!(got.starts_with(want), "{got}\nwanted {want}\n{text}");
        }
    }

    #[test]
    fn a_valid_wind_is_built_and_carried_by_the_rigid_body() {
        for extra in [
            "",
            "spectrum = \"froya\"\nheight = 20.0\nseed = 7\n",
            "spectrum = \"kaimal\"\nsigma = 1.5\nprofile = \"power\"\nalpha = 0.12\n",
            "spectrum = \"kaimal\"\nsigma = 1.5\nlength_scale = 300.0\nprofile = \"uniform\"\n",
        ] {
            let text = format!(
                "{BASE}{RIGID}[wind]\nspeed = 12.0\ndirection_deg = 45.0\n{extra}\
                 drag_areas = [0.5, 5.0, 5.0]\ncentre_of_pressure = [0.5, 0.0, 0.0]\n\
                 air_density = 1.2\n"
            );
            let spec: PlantSpec = toml::from_str(&text).unwrap();
            let w = spec.wind.unwrap().build().unwrap();
            assert_eq!(w.drag.air_density(), 1.2);
            assert_eq!(w.wind.mean().speed(), 12.0);
            assert_eq!(w.wind.components().is_empty(), extra.is_empty());
            // The wind reaches the rigid body's right-hand side.
            let b = build(&text).unwrap();
            let body = b.rigid.as_ref().unwrap().body.clone();
            let load = body.wind().expect("the rigid body carries the wind");
            assert_eq!(load.drag().air_density(), 1.2);
        }
    }

    #[test]
    fn a_point_mass_payload_writes_and_reads_as_before() {
        let p = PayloadSpec::default();
        let text = toml::to_string(&p).unwrap();
        assert_eq!(
            text,
            "mass = 25.0\ngravity = 9.8\nexternal_force = [0.0, 0.0, 0.0]\n"
        );
        let r: PayloadSpec = toml::from_str(RIGID.trim_start_matches("[payload]\n")).unwrap();
        let back: PayloadSpec = toml::from_str(&toml::to_string(&r).unwrap()).unwrap();
        assert_eq!(back, r);
        assert!(toml::from_str::<PayloadSpec>("model = \"rigid\"\ncolour = 1").is_err());
    }
}
