//! Vessel motion for the crane: the ship's 6-DOF motion as a harmonic sum with exact first and
//! second time derivatives, in the paper's ship frame, at a chosen ship origin O1.
//!
//! ```text
//! wave component i:       η = Re(Aᵢ e^{iωᵢt}),  Aᵢ = aᵢ e^{iφᵢ}
//! table-frame response:   t_ref = H_trans Aᵢ,  θ = H_rot Aᵢ              (complex 3-vectors)
//! point transfer:         t_O1 = t_ref + θ × (r_O1 − r_ref)             (linear, small angle)
//! paper frame:            angle = (−θ_Y, θ_X, θ_Z),  translation = (−t_Y, t_X, t_Z)
//! channel c:              q_c(t)  = Σᵢ Re(C_ci e^{iωᵢt})
//!                         q̇_c(t)  = Σᵢ Re(iωᵢ C_ci e^{iωᵢt}),  q̈_c = Σᵢ Re(−ωᵢ² C_ci e^{iωᵢt})
//! ```
//! Channels in order: `[θ1x, θ1y, θ1z, x1, y1, z1]` (rad, m).
//!
//! The fixed-step evaluator ([`FixedStepMotion`]) advances the unit phasors by the recurrence
//! `zᵢ ← zᵢ · e^{iωᵢΔt}` (no sin/cos per component per step) and re-anchors them from exact
//! `sin/cos(ωᵢ t_k)` every `M` steps, `t_k = t0 + k Δt`.

use nalgebra::{Complex, Vector3};

use crate::frames::PointMotion;
use crate::scalar::{lit, Scalar};
use crate::ship::{ShipMotion, ShipMotionSource};
use crate::validate::{check, ParamError};

use crate::waves::WaveError;

/// Maps a vector from the RAO table frame (X forward, Y port, Z up) to the paper's ship frame
/// (x1 starboard, y1 forward, z1 up): `(−Y, X, Z)`. Also maps small rotation vectors
/// (roll, pitch, yaw) to `(θ1x, θ1y, θ1z) = (−pitch, roll, yaw)`.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// let p = ttas::ship::paper_from_table(Vector3::new(1.0_f64, 2.0, 3.0));
/// assert_eq!(p, Vector3::new(-2.0, 1.0, 3.0));
/// ```
#[must_use]
pub fn paper_from_table<T: Scalar>(v: Vector3<T>) -> Vector3<T> {
    Vector3::new(-v.y, v.x, v.z)
}

/// The inverse of [`paper_from_table`]: `(X, Y, Z) = (y1, −x1, z1)`.
///
/// # Example
/// ```
/// use nalgebra::Vector3;
/// use ttas::ship::{paper_from_table, table_from_paper};
/// let v = Vector3::new(1.0_f64, 2.0, 3.0);
/// assert_eq!(table_from_paper(paper_from_table(v)), v);
/// ```
#[must_use]
pub fn table_from_paper<T: Scalar>(v: Vector3<T>) -> Vector3<T> {
    Vector3::new(v.y, -v.x, v.z)
}

/// One harmonic of the ship motion: angular frequency and the complex amplitudes of the six
/// paper-frame channels `[θ1x, θ1y, θ1z, x1, y1, z1]` (rad, m), `q(t) = Re(C e^{iωt})`.
///
/// # Example
/// ```
/// use nalgebra::{Complex, Vector3};
/// use ttas::ship::MotionComponent;
/// // a 1 m amplitude wave on a ship with roll RAO 0.1 rad/m (lag 0): θ1y = 0.1 cos ωt
/// let mut h = [Complex::new(0.0_f64, 0.0); 6];
/// h[3] = Complex::new(0.1, 0.0);
/// let c = MotionComponent::from_table(0.8, &h, Complex::new(1.0, 0.0), &Vector3::zeros());
/// assert_eq!(c.amplitude[1], Complex::new(0.1, 0.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionComponent<T: Scalar> {
    /// Angular frequency ω [rad/s].
    pub omega: T,
    /// Complex amplitudes of `[θ1x, θ1y, θ1z, x1, y1, z1]` [rad, m].
    pub amplitude: [Complex<T>; 6],
}

impl<T: Scalar> MotionComponent<T> {
    /// Checks the component: `omega` in `[0,` [`MAX_OMEGA`](crate::waves::MAX_OMEGA)`]` rad/s
    /// and every amplitude finite. The fields are public (a plain record); every source that
    /// takes components ([`HarmonicShipMotion::new`], [`FixedStepMotion::new`],
    /// `VesselMotion::from_components`) checks them and bounds their sum as well.
    ///
    /// # Errors
    /// [`ParamError`] naming `omega` or `amplitude`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Complex;
    /// use ttas::ship::MotionComponent;
    /// let c = MotionComponent { omega: 1e160_f64, amplitude: [Complex::new(0.1, 0.0); 6] };
    /// assert!(c.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), ParamError> {
        check::in_range("omega", self.omega, 0.0, crate::waves::MAX_OMEGA)?;
        for a in &self.amplitude {
            check::finite("amplitude", a.re)?;
            check::finite("amplitude", a.im)?;
        }
        Ok(())
    }

    /// Builds the component from table-frame RAOs `rao` (surge…yaw, SI, lag form), the wave's
    /// complex amplitude `wave = a e^{iφ}` \[m\] and the lever `r_O1 − r_ref` \[m\] in table
    /// coordinates.
    #[must_use]
    pub fn from_table(
        omega: T,
        rao: &[Complex<T>; 6],
        wave: Complex<T>,
        lever: &Vector3<T>,
    ) -> Self {
        let t = [rao[0] * wave, rao[1] * wave, rao[2] * wave];
        let r = [rao[3] * wave, rao[4] * wave, rao[5] * wave];
        let (lx, ly, lz) = (lever.x, lever.y, lever.z);
        // t_O1 = t_ref + θ × lever
        let tx = t[0] + r[1] * lz - r[2] * ly;
        let ty = t[1] + r[2] * lx - r[0] * lz;
        let tz = t[2] + r[0] * ly - r[1] * lx;
        Self {
            omega,
            amplitude: [-r[1], r[0], r[2], -ty, tx, tz],
        }
    }
}

/// Checks a list of harmonics: every component valid ([`MotionComponent::validate`]) and the
/// bound `Σ |C| (1 + ω + ω²)` of the value, rate and acceleration of every channel at every
/// `t` within a quarter of the largest `T`, so the motion is finite at every finite `t`.
pub(crate) fn check_harmonics<T: Scalar>(
    components: &[MotionComponent<T>],
) -> Result<(), WaveError> {
    let mut bound = 0.0_f64;
    for c in components {
        c.validate()?;
        let w = crate::scalar::to_f64(c.omega);
        for a in &c.amplitude {
            let mag = crate::scalar::to_f64(a.re).abs() + crate::scalar::to_f64(a.im).abs();
            bound += mag * (1.0 + w + w * w);
        }
    }
    let limit = T::max_value().map_or(f64::MAX, crate::scalar::to_f64) * 0.25;
    if bound.is_nan() || bound > limit {
        return Err(WaveError::Overflow {
            quantity: "vessel motion",
        });
    }
    Ok(())
}

/// Direct evaluation of the ship motion of `components` at `t` \[s\] (core, no allocation),
/// `t` clamped to the crate's time range.
fn evaluate<T: Scalar>(components: &[MotionComponent<T>], t: T) -> ShipMotion<T> {
    let t = check::clamp_time(t);
    let mut q = [[T::zero(); 6]; 3];
    for c in components {
        let (s, co) = crate::trig::sin_cos(c.omega * t);
        let w = c.omega;
        for (ch, a) in c.amplitude.iter().enumerate() {
            let v = a.re * co - a.im * s;
            q[0][ch] += v;
            q[1][ch] -= w * (a.re * s + a.im * co);
            q[2][ch] -= w * w * v;
        }
    }
    to_ship_motion(&q)
}

fn to_ship_motion<T: Scalar>(q: &[[T; 6]; 3]) -> ShipMotion<T> {
    let v = |d: usize, o: usize| Vector3::new(q[d][o], q[d][o + 1], q[d][o + 2]);
    ShipMotion {
        angle: v(0, 0),
        angle_rate: v(1, 0),
        angle_acc: v(2, 0),
        translation: PointMotion {
            position: v(0, 3),
            velocity: v(1, 3),
            acceleration: v(2, 3),
        },
    }
}

/// A borrowed list of motion harmonics evaluated directly (core, `no_std`, no allocation).
///
/// # Example
/// ```
/// use nalgebra::Complex;
/// use ttas::ship::{ShipMotionSource, SineExcitation};
/// use ttas::ship::{HarmonicShipMotion, MotionComponent};
/// // the paper's Condition 1 as two channels of one harmonic: θ = A sin ωt = Re(−iA e^{iωt})
/// let w = core::f64::consts::PI / 3.0;
/// let mut a = [Complex::new(0.0, 0.0); 6];
/// a[0] = Complex::new(0.0, -3f64.to_radians());
/// a[1] = Complex::new(0.0, -6f64.to_radians());
/// let comps = [MotionComponent { omega: w, amplitude: a }];
/// let s = HarmonicShipMotion::new(&comps)?.ship_motion(0.7);
/// let r = SineExcitation::paper_condition(1)?.ship_motion(0.7);
/// assert!((s.angle - r.angle).norm() < 1e-15 && (s.angle_acc - r.angle_acc).norm() < 1e-15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct HarmonicShipMotion<'a, T: Scalar>(&'a [MotionComponent<T>]);

impl<'a, T: Scalar> HarmonicShipMotion<'a, T> {
    /// The motion of `components`, checked: each component valid
    /// ([`MotionComponent::validate`]) and their sum bounded so that the motion and its
    /// derivatives are finite at every finite `t` (exact for `|t| ≤`
    /// [`MAX_TIME`](crate::validate::MAX_TIME), beyond it the motion at the clamped time).
    ///
    /// # Errors
    /// [`WaveError::Param`] naming `omega` or `amplitude`; [`WaveError::Overflow`] if the
    /// amplitudes times `1 + ω + ω²`, summed, are not finite in `T`.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Complex;
    /// use ttas::ship::{HarmonicShipMotion, MotionComponent};
    /// let c = [MotionComponent { omega: 1e160_f64, amplitude: [Complex::new(0.1, 0.0); 6] }];
    /// assert!(HarmonicShipMotion::new(&c).is_err());
    /// ```
    pub fn new(components: &'a [MotionComponent<T>]) -> Result<Self, WaveError> {
        check_harmonics(components)?;
        Ok(Self(components))
    }

    /// The components.
    #[must_use]
    pub fn components(&self) -> &'a [MotionComponent<T>] {
        self.0
    }
}

impl<T: Scalar> ShipMotionSource<T> for HarmonicShipMotion<'_, T> {
    fn ship_motion(&self, t: T) -> ShipMotion<T> {
        evaluate(self.0, t)
    }
}

/// Fixed-step evaluator of a motion harmonic sum by phasor recurrence, with capacity `N`
/// components (used in multiples of 4), allocation-free (`no_std`). Its memory is about
/// `30 N` scalars; box it (`Box::new`) for large `N` on small stacks.
///
/// Matches direct evaluation at its grid times `t_k = t0 + k Δt` to ≈ 1e-13 of the channel's
/// amplitude sum over 3.6·10⁵ steps with re-anchoring every 256 steps (see `tests/it/waves.rs`).
///
/// [`advance_and_motion`](Self::advance_and_motion) is the fast path of a time-stepping loop:
/// it advances the phasors and sums the motion in the same pass over the data. `advance`
/// followed by `motion` gives the same result bit for bit, at the cost of a second pass.
///
/// Each step costs, per component, one complex multiply for the recurrence and, per channel,
/// 5 multiplications and 5 additions: `p = Re(C z)` from `c_r, c_i`, which gives the value
/// and, times `−ω²`, the acceleration; the rate term `−ω Im(C z)` from the precomputed
/// `−ω c_r, −ω c_i`. The components are processed two at a time (one SSE2 register per
/// quantity in f64), three channels per pass, the first pass fused with the recurrence.
///
/// # Example
/// ```
/// use nalgebra::Complex;
/// use ttas::ship::ShipMotionSource;
/// use ttas::ship::{FixedStepMotion, HarmonicShipMotion, MotionComponent};
/// let mut a = [Complex::new(0.0, 0.0); 6];
/// a[1] = Complex::new(0.05_f64, 0.02);
/// let comps = [MotionComponent { omega: 0.9, amplitude: a }];
/// let mut f = FixedStepMotion::<f64, 4>::new(&comps, 0.0, 0.01, 256)?;
/// for _ in 0..999 { f.advance(); }
/// let m = f.advance_and_motion();
/// let direct = HarmonicShipMotion::new(&comps)?.ship_motion(f.time());
/// assert!((m.angle - direct.angle).norm() < 1e-14);
/// assert_eq!(m, f.motion());
/// # Ok::<(), ttas::waves::WaveError>(())
/// ```
#[derive(Debug, Clone)]
pub struct FixedStepMotion<T: Scalar, const N: usize> {
    used: usize,
    /// Phasors in blocks of two components: `[z_r(2k), z_r(2k+1), z_i(2k), z_i(2k+1)]`.
    z: Aligned<[[T; 2]; N]>,
    /// The step rotation `e^{iωΔt}`, same layout as `z`.
    rot: Aligned<[[T; 2]; N]>,
    /// Angular frequencies ω (for re-anchoring).
    omega: [T; N],
    /// The acceleration weights `−ω²`.
    w: Aligned<[T; N]>,
    /// Channel coefficients, `K` = 4 per channel and component: pass `p` (channels `G p` to
    /// `G p + G − 1`) owns `K G N` scalars from `K G N p`, in blocks of two components of
    /// [`COEF_BLOCK`] scalars, `[channel][c_r, c_i, −ω c_r, −ω c_i][lane]`.
    coef: Aligned<[[T; CPC]; N]>,
    t0: T,
    dt: T,
    step: u64,
    reanchor: u64,
}

/// Channels summed per pass over the components.
const G: usize = 3;
/// Scalars per block of two components of one pass in `FixedStepMotion::coef`
/// (`G` channels × `K` coefficients × 2 lanes).
const COEF_BLOCK: usize = 2 * K * G;
/// Coefficients per channel and component.
const K: usize = 4;
/// Coefficients per component.
const CPC: usize = 6 * K;

impl<T: Scalar, const N: usize> FixedStepMotion<T, N> {
    /// Starts at `t0` \[s\] (`|t0| ≤` [`MAX_TIME`](crate::validate::MAX_TIME)) with step `dt`
    /// \[s\] in `(0, MAX_TIME]`, re-anchoring every `reanchor_every` steps (≥ 1; 256 keeps f64
    /// errors near 1e-13). The components are checked as by [`HarmonicShipMotion::new`], so
    /// the motion is finite at every step.
    ///
    /// # Errors
    /// [`WaveError::Capacity`] if `components.len()` rounded up to a multiple of 4 exceeds `N`;
    /// [`WaveError::Param`] for a bad `t0`, `dt`, `reanchor_every` or component;
    /// [`WaveError::Overflow`] as [`HarmonicShipMotion::new`].
    pub fn new(
        components: &[MotionComponent<T>],
        t0: T,
        dt: T,
        reanchor_every: usize,
    ) -> Result<Self, WaveError> {
        let max_t = crate::validate::MAX_TIME;
        check::in_range("t0", t0, -max_t, max_t)?;
        check::positive("dt", dt)?;
        check::in_range("dt", dt, 0.0, max_t)?;
        if reanchor_every == 0 {
            return Err(ParamError::NotPositive {
                field: "reanchor_every",
                value: 0.0,
            }
            .into());
        }
        let used = components.len().div_ceil(4) * 4;
        if used > N {
            return Err(WaveError::Capacity {
                count: components.len(),
                capacity: N,
            });
        }
        check_harmonics(components)?;
        let z = T::zero();
        let mut s = Self {
            used,
            z: Aligned([[z; 2]; N]),
            rot: Aligned([[z; 2]; N]),
            omega: [z; N],
            w: Aligned([z; N]),
            coef: Aligned([[z; CPC]; N]),
            t0,
            dt,
            step: 0,
            reanchor: reanchor_every as u64,
        };
        {
            let rot = s.rot.0.as_flattened_mut();
            let w = &mut s.w.0;
            for (i, c) in components.iter().enumerate() {
                let (b, l) = (4 * (i / 2), i % 2);
                let om = c.omega;
                let (sn, cs) = (om * dt).sin_cos();
                rot[b + l] = cs;
                rot[b + 2 + l] = sn;
                s.omega[i] = om;
                w[i] = -(om * om);
            }
        }
        let coef = s.coef.0.as_flattened_mut();
        for (i, c) in components.iter().enumerate() {
            for (ch, a) in c.amplitude.iter().enumerate() {
                let (p, k) = (ch / G, ch % G);
                let b = K * G * N * p + COEF_BLOCK * (i / 2) + 2 * K * k + i % 2;
                let w = -c.omega;
                coef[b] = a.re;
                coef[b + 2] = a.im;
                coef[b + 4] = w * a.re;
                coef[b + 6] = w * a.im;
            }
        }
        s.anchor();
        Ok(s)
    }

    /// The current grid time `t_k = t0 + k Δt` \[s\].
    #[must_use]
    pub fn time(&self) -> T {
        self.t0 + self.dt * lit::<T>(self.step as f64)
    }

    /// The number of steps taken.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.step
    }

    fn anchor(&mut self) {
        let t = self.time();
        let n = 2 * self.used;
        for (z, om) in self.z.0.as_flattened_mut()[..n]
            .chunks_exact_mut(4)
            .zip(self.omega.chunks_exact(2))
        {
            for l in 0..2 {
                let (s, c) = crate::trig::sin_cos(om[l] * t);
                z[l] = c;
                z[2 + l] = s;
            }
        }
    }

    /// Counts one step; `true` if this step re-anchors the phasors.
    fn tick(&mut self) -> bool {
        self.step += 1;
        self.step.is_multiple_of(self.reanchor)
    }

    /// Advances one step `Δt`.
    #[inline]
    pub fn advance(&mut self) {
        if self.tick() {
            self.anchor();
            return;
        }
        let n = 2 * self.used;
        for (z, r) in self.z.0.as_flattened_mut()[..n]
            .chunks_exact_mut(4)
            .zip(self.rot.0.as_flattened()[..n].chunks_exact(4))
        {
            rotate(z, r);
        }
    }

    /// Advances one step `Δt` and returns the ship motion at the new grid time: the same
    /// result as [`advance`](Self::advance) then [`motion`](Self::motion), with the phasor
    /// update fused into the first pass of the sums.
    #[inline]
    pub fn advance_and_motion(&mut self) -> ShipMotion<T> {
        if self.tick() {
            self.anchor();
            return self.motion();
        }
        let used = self.used;
        let mut out = [[T::zero(); 6]; 3];
        for p in 0..6 / G {
            let acc = if p == 0 {
                rotate_and_sums(&mut self.z, &self.rot, &self.w, &self.coef, used)
            } else {
                sums(&self.z, &self.w, &self.coef, used, p)
            };
            acc.store(&mut out, G * p);
        }
        to_ship_motion(&out)
    }

    /// The ship motion at the current grid time (positions, rates, accelerations).
    #[inline]
    #[must_use]
    pub fn motion(&self) -> ShipMotion<T> {
        let mut out = [[T::zero(); 6]; 3];
        for p in 0..6 / G {
            sums(&self.z, &self.w, &self.coef, self.used, p).store(&mut out, G * p);
        }
        to_ship_motion(&out)
    }
}

/// `z ← z · r` for a block of two phasors (layout of `FixedStepMotion::z`).
#[inline(always)]
fn rotate<T: Scalar>(z: &mut [T], r: &[T]) {
    for l in 0..2 {
        let (a, b) = (z[l], z[2 + l]);
        let (c, s) = (r[l], r[2 + l]);
        z[l] = a * c - b * s;
        z[2 + l] = a * s + b * c;
    }
}

/// A 16-byte aligned array, so that SSE2 instructions may take their operands from memory.
#[derive(Debug, Clone)]
#[repr(C, align(16))]
struct Aligned<A>(A);

/// The coefficients of pass `p` for the first `used` components.
#[inline(always)]
fn pass_coefficients<T: Scalar, const N: usize>(
    coef: &Aligned<[[T; CPC]; N]>,
    used: usize,
    p: usize,
) -> &[T] {
    let start = K * G * N * p;
    &coef.0.as_flattened()[start..start + K * G * used]
}

/// Two-lane accumulators of value, rate and acceleration of the `G` channels of one pass.
///
/// The passes return them with their lanes unsummed, from functions that are not inlined:
/// adjacent lanes stored side by side are what makes LLVM pack the two lanes of every
/// operation into one SSE2 register (`mulpd`, `addpd`); summing the lanes in the same function
/// leads it to pack the channels instead, with a shuffle per operand.
struct Acc<T> {
    v: [[T; 2]; G],
    r: [[T; 2]; G],
    a: [[T; 2]; G],
}

impl<T: Scalar> Acc<T> {
    #[inline(always)]
    fn new() -> Self {
        let z = [[T::zero(); 2]; G];
        Self { v: z, r: z, a: z }
    }

    /// Adds one block of two components (`z`: 4 scalars, `w`: 2, `c`: [`COEF_BLOCK`]).
    #[inline(always)]
    fn add(&mut self, z: &[T], w: &[T], c: &[T]) {
        let zr = [z[0], z[1]];
        let zi = [z[2], z[3]];
        let w2 = [w[0], w[1]];
        for k in 0..G {
            let c = &c[2 * K * k..2 * K * k + 2 * K];
            let re = [c[0] * zr[0] - c[2] * zi[0], c[1] * zr[1] - c[3] * zi[1]];
            let im = [c[4] * zi[0] + c[6] * zr[0], c[5] * zi[1] + c[7] * zr[1]];
            for l in 0..2 {
                self.v[k][l] += re[l];
                self.r[k][l] += im[l];
                self.a[k][l] += w2[l] * re[l];
            }
        }
    }

    /// Writes the lane sums into `out`, channels from `ch`.
    #[inline(always)]
    fn store(&self, out: &mut [[T; 6]; 3], ch: usize) {
        for k in 0..G {
            out[0][ch + k] = self.v[k][0] + self.v[k][1];
            out[1][ch + k] = self.r[k][0] + self.r[k][1];
            out[2][ch + k] = self.a[k][0] + self.a[k][1];
        }
    }
}

/// One pass of the sums over the first `used` components: channels `G p` to `G p + G − 1`.
#[inline(never)]
fn sums<T: Scalar, const N: usize>(
    z: &Aligned<[[T; 2]; N]>,
    w: &Aligned<[T; N]>,
    coef: &Aligned<[[T; CPC]; N]>,
    used: usize,
    p: usize,
) -> Acc<T> {
    let n = 2 * used;
    let mut acc = Acc::new();
    // two blocks per iteration (`used` is a multiple of 4): half the loop overhead
    for ((z, w), c) in z.0.as_flattened()[..n]
        .chunks_exact(8)
        .zip(w.0[..used].chunks_exact(4))
        .zip(pass_coefficients(coef, used, p).chunks_exact(2 * COEF_BLOCK))
    {
        acc.add(&z[..4], &w[..2], &c[..COEF_BLOCK]);
        acc.add(&z[4..], &w[2..], &c[COEF_BLOCK..]);
    }
    acc
}

/// The phasor update `z ← z · r` fused with the first pass of the sums.
#[inline(never)]
fn rotate_and_sums<T: Scalar, const N: usize>(
    z: &mut Aligned<[[T; 2]; N]>,
    r: &Aligned<[[T; 2]; N]>,
    w: &Aligned<[T; N]>,
    coef: &Aligned<[[T; CPC]; N]>,
    used: usize,
) -> Acc<T> {
    let n = 2 * used;
    let mut acc = Acc::new();
    for (((z, r), w), c) in z.0.as_flattened_mut()[..n]
        .chunks_exact_mut(8)
        .zip(r.0.as_flattened()[..n].chunks_exact(8))
        .zip(w.0[..used].chunks_exact(4))
        .zip(pass_coefficients(coef, used, 0).chunks_exact(2 * COEF_BLOCK))
    {
        let (z0, z1) = z.split_at_mut(4);
        rotate(z0, &r[..4]);
        rotate(z1, &r[4..]);
        acc.add(z0, &w[..2], &c[..COEF_BLOCK]);
        acc.add(z1, &w[2..], &c[COEF_BLOCK..]);
    }
    acc
}

#[cfg(feature = "std")]
#[cfg_attr(docsrs, doc(cfg(feature = "std")))]
pub use self::heap::{response_significant_amplitude, VesselMotion};

#[cfg(feature = "std")]
mod heap {
    use std::vec::Vec;

    use nalgebra::{Complex, Vector3};

    use super::{check_harmonics, evaluate, FixedStepMotion, MotionComponent};
    use crate::scalar::{lit, Scalar};
    use crate::ship::{ShipMotion, ShipMotionSource};
    use crate::validate::{check, ParamError};
    use crate::waves::quad::integrate;
    use crate::waves::response::{Dof, ResponseModel};
    use crate::waves::spectrum::{Jonswap, Normalisation, WaveSpectrum};
    use crate::waves::synthesis::{discretise, Discretisation, Sea, SeaOptions};
    use crate::waves::{RaoTable, WaveError};

    /// The ship's motion in an irregular (or regular) sea: motion harmonics in the paper's
    /// ship frame at the ship origin O1; implements [`ShipMotionSource`].
    ///
    /// O1 is chosen by the caller in *table* coordinates (X forward, Y port, Z up, origin on
    /// the waterline midships). Two ways to place the crane:
    /// - O1 = the RAO reference point (the sample table's CoG, `(0, 0, −2)`), and the crane's
    ///   `CraneGeometry::base_offset` (`1P2`) = `paper_from_table(r_base − r_CoG)`;
    /// - O1 = the crane base's deck point, and `base_offset = 0`.
    ///
    /// Both give the same crane-base motion to first order in the angles.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::ShipMotionSource;
    /// use ttas::ship::VesselMotion;
    /// let v = VesselMotion::<f64>::paper_irregular(VesselMotion::<f64>::PAPER_IRREGULAR_SEED)?;
    /// assert_eq!(v.components().len(), 200);
    /// let s = v.ship_motion(100.0);
    /// assert!(s.angle.norm() < 0.5);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    #[derive(Debug, Clone, PartialEq)]
    pub struct VesselMotion<T: Scalar> {
        components: Vec<MotionComponent<T>>,
    }

    impl<T: Scalar> VesselMotion<T> {
        /// Seed of the documented irregular case ([`VesselMotion::paper_irregular`]).
        pub const PAPER_IRREGULAR_SEED: u64 = 1146;
        /// Significant wave height of the documented irregular case \[m\].
        pub const PAPER_IRREGULAR_HS: f64 = 2.5;
        /// Peak period of the documented irregular case \[s\].
        pub const PAPER_IRREGULAR_TP: f64 = 8.0;
        /// JONSWAP peak enhancement γ of the documented irregular case.
        pub const PAPER_IRREGULAR_GAMMA: f64 = 3.3;
        /// Wave heading of the documented irregular case \[deg\] (direction of travel, see
        /// `docs/waves.md`).
        pub const PAPER_IRREGULAR_HEADING_DEG: f64 = 135.0;
        /// Number of equal-Δω components of the documented irregular case.
        pub const PAPER_IRREGULAR_COMPONENTS: usize = 200;

        /// The motion of O1 (`origin`, table coordinates \[m\]) for the sea `sea` and the
        /// response model `model`.
        ///
        /// # Errors
        /// [`WaveError::OutOfTable`] if a component lies outside the model's range,
        /// [`WaveError::Param`] for a non-finite origin, [`WaveError::Overflow`] if the motion
        /// (amplitudes times `1 + ω + ω²`, summed) would not be finite in `T` (a huge lever or
        /// sea): every `Ok` motion is finite at every finite `t`.
        pub fn new<M: ResponseModel<T> + ?Sized>(
            sea: &Sea<T>,
            model: &M,
            origin: Vector3<T>,
        ) -> Result<Self, WaveError> {
            for (f, v) in [
                ("origin.x", origin.x),
                ("origin.y", origin.y),
                ("origin.z", origin.z),
            ] {
                check::finite(f, v)?;
            }
            let lever = origin - model.reference_point();
            let mut components = Vec::with_capacity(sea.components().len());
            for c in sea.components() {
                let h = model.response(c.omega, c.heading)?;
                let (s, co) = c.phase.sin_cos();
                let wave = Complex::new(c.amplitude * co, c.amplitude * s);
                components.push(MotionComponent::from_table(c.omega, &h, wave, &lever));
            }
            // Σ |C| (1 + ω + ω²) bounds the value, rate and acceleration of the motion at
            // every t: finite ⇒ `ship_motion` is finite (checked in f64).
            check_harmonics(&components)?;
            Ok(Self { components })
        }

        /// A motion from explicit harmonics (e.g. recorded or hand-made), checked as by
        /// [`HarmonicShipMotion::new`](super::HarmonicShipMotion::new).
        ///
        /// # Errors
        /// As [`HarmonicShipMotion::new`](super::HarmonicShipMotion::new).
        pub fn from_components(components: Vec<MotionComponent<T>>) -> Result<Self, WaveError> {
            check_harmonics(&components)?;
            Ok(Self { components })
        }

        /// The paper's regular excitation (§5) as a one-component motion:
        /// `θ1x = ax sin ωt`, `θ1y = ay sin ωt` (amplitudes \[rad\] in `[−π/2, π/2]`, so the
        /// motion passes [`ShipMotion::validate`](crate::ship::ShipMotion::validate); ω [rad/s]
        /// in `(0,` [`MAX_OMEGA`](crate::waves::MAX_OMEGA)`]`, so `ax ω²` is finite).
        ///
        /// # Errors
        /// [`ParamError`] naming `ax`, `ay` or `omega` (not finite or out of range).
        ///
        /// # Example
        /// ```
        /// use ttas::ship::{ShipMotionSource, SineExcitation};
        /// use ttas::ship::VesselMotion;
        /// let w = core::f64::consts::PI / 3.0;
        /// let v = VesselMotion::regular_paper(6f64.to_radians(), 3f64.to_radians(), w)?;
        /// let r = SineExcitation::paper_condition(2)?;
        /// let (a, b) = (v.ship_motion(1.1), r.ship_motion(1.1));
        /// assert!((a.angle_rate - b.angle_rate).norm() < 1e-15);
        /// # Ok::<(), ttas::ParamError>(())
        /// ```
        pub fn regular_paper(ax: T, ay: T, omega: T) -> Result<Self, ParamError> {
            let half_pi = core::f64::consts::FRAC_PI_2;
            check::in_range("ax", ax, -half_pi, half_pi)?;
            check::in_range("ay", ay, -half_pi, half_pi)?;
            check::positive("omega", omega)?;
            check::in_range("omega", omega, 0.0, crate::waves::MAX_OMEGA)?;
            let z = Complex::new(T::zero(), T::zero());
            let mut a = [z; 6];
            a[0] = Complex::new(T::zero(), -ax);
            a[1] = Complex::new(T::zero(), -ay);
            Ok(Self {
                components: vec![MotionComponent {
                    omega,
                    amplitude: a,
                }],
            })
        }

        /// The irregular case used by the dynamics: JONSWAP Hs = 2.5 m, Tp = 8 s, γ = 3.3
        /// (exact normalisation), long-crested, heading 135° (towards; quartering from
        /// starboard aft… see `docs/waves.md`), the sample barge's `roll_5pct_critical` RAOs,
        /// 200 equal-Δω components with jittered frequencies on the table's band
        /// 0.2–2.0 rad/s, deterministic amplitudes, random phases from `seed`
        /// ([`Self::PAPER_IRREGULAR_SEED`] = 1146 for the documented case), O1 at the CoG.
        ///
        /// # Errors
        /// Never for the embedded table (kept fallible for symmetry with [`Self::new`]).
        pub fn paper_irregular(seed: u64) -> Result<Self, WaveError> {
            let table = RaoTable::<T>::sample_barge()?;
            let spec = Jonswap::new(
                lit(Self::PAPER_IRREGULAR_HS),
                lit(Self::PAPER_IRREGULAR_TP),
                lit(Self::PAPER_IRREGULAR_GAMMA),
                Normalisation::Exact,
            )?;
            let (lo, hi) = table.frequency_range();
            let sea = discretise(
                &spec,
                Discretisation::EqualDeltaOmega {
                    n: Self::PAPER_IRREGULAR_COMPONENTS,
                    omega_min: crate::scalar::to_f64(lo),
                    omega_max: crate::scalar::to_f64(hi),
                    jitter: true,
                },
                &SeaOptions::long_crested(
                    lit(Self::PAPER_IRREGULAR_HEADING_DEG.to_radians()),
                    seed,
                ),
            )?;
            let origin = table.reference_point();
            Self::new(&sea, &table, origin)
        }

        /// The harmonics.
        #[must_use]
        pub fn components(&self) -> &[MotionComponent<T>] {
            &self.components
        }

        /// Variance `Σ |C|²/2` of each channel `[θ1x, θ1y, θ1z, x1, y1, z1]` [rad², m²].
        #[must_use]
        pub fn variances(&self) -> [T; 6] {
            let mut v = [T::zero(); 6];
            for c in &self.components {
                for (vi, a) in v.iter_mut().zip(c.amplitude.iter()) {
                    *vi += a.norm_sqr() * lit::<T>(0.5);
                }
            }
            v
        }

        /// A fixed-step evaluator of capacity `N` starting at `t0` with step `dt`
        /// (re-anchoring every 256 steps).
        ///
        /// # Errors
        /// As [`FixedStepMotion::new`].
        pub fn fixed_step<const N: usize>(
            &self,
            t0: T,
            dt: T,
        ) -> Result<FixedStepMotion<T, N>, WaveError> {
            FixedStepMotion::new(&self.components, t0, dt, 256)
        }
    }

    impl<T: Scalar> ShipMotionSource<T> for VesselMotion<T> {
        fn ship_motion(&self, t: T) -> ShipMotion<T> {
            evaluate(&self.components, t)
        }
    }

    /// Significant amplitude `2√m0` of one table-frame DOF for a long-crested sea
    /// `spectrum` at `heading` \[rad\], `m0 = ∫ |H(ω)|² S(ω) dω` over `[omega_min, omega_max]`
    /// [rad/s] (composite Gauss–Legendre, 1024 panels). The standard deviation is half of it.
    ///
    /// The result is in the model's units per metre of wave amplitude times metres: metres for
    /// surge, sway, heave and radians for roll, pitch, yaw (a [`RaoTable`](crate::waves::RaoTable)
    /// converts a deg/m file to rad/m on load, so `to_degrees()` gives degrees). `|H|` between
    /// the table's nodes is the table's interpolation
    /// ([`RaoInterpolation`](crate::waves::RaoInterpolation)).
    ///
    /// # Errors
    /// [`WaveError::OutOfTable`] if the band leaves the model's range; [`WaveError::Param`]
    /// for a bad band.
    ///
    /// # Example
    /// ```
    /// use ttas::ship::response_significant_amplitude;
    /// use ttas::waves::{Dof, Jonswap, Normalisation, RaoTable};
    /// let t = RaoTable::<f64>::sample_barge()?;
    /// let s = Jonswap::new(2.5, 8.0, 3.3, Normalisation::Exact)?;
    /// let beam = core::f64::consts::FRAC_PI_2;
    /// let roll = response_significant_amplitude(&s, &t, Dof::Roll, beam, 0.2, 2.0)?;
    /// // the data README: roll standard deviation ≈ 6.5° in beam seas
    /// assert!(((roll / 2.0).to_degrees() - 6.5).abs() < 0.3);
    /// # Ok::<(), ttas::waves::WaveError>(())
    /// ```
    pub fn response_significant_amplitude<T, S, M>(
        spectrum: &S,
        model: &M,
        dof: Dof,
        heading: T,
        omega_min: T,
        omega_max: T,
    ) -> Result<T, WaveError>
    where
        T: Scalar,
        S: WaveSpectrum<T> + ?Sized,
        M: ResponseModel<T> + ?Sized,
    {
        check::non_negative("omega_min", omega_min)?;
        check::positive("omega_max", omega_max)?;
        check::finite("heading", heading)?;
        if omega_max <= omega_min {
            return Err(ParamError::Inconsistent {
                field: "omega_min",
                value: crate::scalar::to_f64(omega_min),
                other: "omega_max",
                other_value: crate::scalar::to_f64(omega_max),
            }
            .into());
        }
        // Check the band ends once so the integrand can be infallible.
        model.response(omega_min, heading)?;
        model.response(omega_max, heading)?;
        let f = |w: T| match model.response(w, heading) {
            Ok(h) => h[dof.index()].norm_sqr() * spectrum.density(w),
            Err(_) => T::zero(),
        };
        let m0 = integrate(&f, omega_min, omega_max, 1024);
        Ok(lit::<T>(2.0) * m0.sqrt())
    }
}
