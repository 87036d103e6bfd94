//! The operability sweep (feature `std`): the paper's payload on the paper's crane in
//! irregular seas, over a grid Hs × Tp × heading × hoist length × seed, each sea state run
//! without control ([`NoControl`]) and with the tracking law ([`Tracking`]), and its verdicts:
//! per run whether it is operable, per (heading, Tp, hoist length, law) the limiting Hs.
//!
//! Each run's sea is a JONSWAP spectrum ([`Jonswap`], exact normalisation, peak enhancement
//! `γ`) discretised in equal `Δω` with jitter over the sample barge's RAO band
//! ([`RaoTable::sample_barge`]), long-crested at the heading, its phases seeded from the run's
//! indices ([`Case::seed`]); the ship's motion is the RAO response ([`VesselMotion`]), evaluated
//! directly or through a quintic Hermite table ([`SeaEval`], [`tabulate`]). A run measures over
//! `t ≥ measure_from`: the largest `|θ|`, `|ψ|`, the trajectory extent and the swing amplitudes
//! ([`measure`]); over the whole run the smallest hoist tension, the saturated samples and
//! the speed-limit crossings ([`Outcome`]).
//!
//! A run is operable ([`Outcome::operable`]) when it finished, the hoist rope never went slack,
//! `max(|θ|, |ψ|) ≤ max_swing_deg` and (when a limit is set) the extent `≤ max_extent`. The
//! limiting Hs of a (heading, Tp, hoist length, law) ([`limits`]) is the largest Hs of the grid
//! such that every run at this or a smaller Hs (all seeds) is operable.
//!
//! **Determinism.** Run `i` is a pure function of the [`Sweep`] and `i`: its seed is mixed
//! from its indices (SplitMix64, Steele, Lea & Flood 2014), never from the order runs are
//! executed in, so any executor, thread count or sharding gives the same outcomes.
//!
//! ```
//! use ttas::operability::{cases, limits, run_case, Sweep};
//! let sweep = Sweep::new(vec![0.5], vec![8.0], vec![180.0], vec![1.2])?
//!     .with_duration(4.0, 1.0)?;
//! let table = ttas::waves::RaoTable::<f64>::sample_barge()?;
//! let runs = cases(&sweep);
//! assert_eq!(runs.len(), 2); // without and with control
//! let operable: Vec<bool> = runs
//!     .iter()
//!     .map(|c| run_case(&sweep, &table, c).is_ok_and(|o| o.operable(&sweep)))
//!     .collect();
//! let lim = limits(&sweep, &runs, &operable);
//! assert_eq!(lim.len(), 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::collections::BTreeMap;
use std::vec::Vec;

use crate::control::{AllocationSettings, NoControl, TensionLaw, Tracking, TrackingGains};
use crate::crane::Crane;
use crate::payload::Payload;
use crate::ship::{MotionNode, ShipMotionSource, TabulatedMotion, VesselMotion};
use crate::simulation::{measure, Centre, Sample, SimConfig, SimError, StopReason, Window};
use crate::swing::{HoistProfile, SwingModel, SwingState};
use crate::validate::{check, ParamError};
use crate::waves::{
    discretise, Discretisation, Jonswap, Normalisation, RaoTable, ResponseModel, SeaOptions,
    WaveError,
};

/// Node spacing of the ship-motion table \[s\] ([`SeaEval::Tabulated`]).
pub const TABLE_DT: f64 = 0.2;

/// The harmonics a table build takes by the phasor recurrence (beyond: sampled directly).
const RECURRENCE_CAPACITY: usize = 512;

/// Largest number of seeds per sea state and of harmonic components per sea.
pub const MAX_COUNT: usize = 100_000;

/// How a run evaluates its irregular sea's ship motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeaEval {
    /// A quintic Hermite table at [`TABLE_DT`], built once per run (error ≤ 3e-10 of each
    /// channel's scale in position, 7e-9 in rate, 3e-7 in acceleration).
    Tabulated,
    /// The harmonic sum at every evaluation.
    Direct,
}

/// The ship motion of `sea` tabulated over `[0, duration + 1 s]` at [`TABLE_DT`] (the margin
/// covers the last step's stages): nodes by the phasor recurrence up to 512 harmonics, sampled
/// beyond.
///
/// # Errors
/// As [`TabulatedMotion::harmonics_span`] and [`TabulatedMotion::sample_span`].
pub fn tabulate(
    sea: &VesselMotion<f64>,
    duration: f64,
) -> Result<TabulatedMotion<f64, Vec<MotionNode<f64>>>, WaveError> {
    let end = duration + 1.0;
    if sea.components().len() <= RECURRENCE_CAPACITY {
        TabulatedMotion::harmonics_span::<RECURRENCE_CAPACITY>(sea.components(), 0.0, end, TABLE_DT)
    } else {
        TabulatedMotion::sample_span(sea, 0.0, end, TABLE_DT)
    }
}

/// The sweep: its grid and its settings, valid by construction ([`Sweep::new`] and the
/// `with_*` methods).
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    hs: Vec<f64>,
    tp: Vec<f64>,
    heading_deg: Vec<f64>,
    hoist: Vec<f64>,
    seeds: usize,
    base_seed: u64,
    gamma: f64,
    components: usize,
    sea: SeaEval,
    duration: f64,
    measure_from: f64,
    max_swing_deg: f64,
    max_extent: Option<f64>,
}

fn grid(field: &'static str, v: Vec<f64>) -> Result<Vec<f64>, ParamError> {
    if v.is_empty() {
        return Err(ParamError::OutOfRange {
            field,
            value: 0.0,
            min: 1.0,
            max: f64::INFINITY,
        });
    }
    for &x in &v {
        check::finite(field, x)?;
    }
    Ok(v)
}

fn count(field: &'static str, n: usize) -> Result<usize, ParamError> {
    // Counts up to 1e5: exact as f64.
    #[allow(clippy::cast_precision_loss)]
    let value = n as f64;
    if (1..=MAX_COUNT).contains(&n) {
        Ok(n)
    } else {
        Err(ParamError::OutOfRange {
            field,
            value,
            min: 1.0,
            #[allow(clippy::cast_precision_loss)]
            max: MAX_COUNT as f64,
        })
    }
}

impl Sweep {
    /// The grid (significant wave heights \[m\], peak periods \[s\], wave headings \[deg\]
    /// — travelling towards, from the bow towards port: 90 beam, 180 head seas — and hoist rope
    /// lengths \[m\]), each non-empty and finite (a value no run can take gives that run's
    /// error, not a refusal), with the defaults of `ttas operability`: one seed, base seed
    /// 1146, `γ = 3.3`, 100 components, a tabulated sea, 60 s measured from 10 s, operable
    /// below 2° without an extent limit.
    ///
    /// # Errors
    /// [`ParamError`] naming the grid (`hs`, `tp`, `heading_deg`, `hoist`): empty, or a value
    /// not finite.
    pub fn new(
        hs: Vec<f64>,
        tp: Vec<f64>,
        heading_deg: Vec<f64>,
        hoist: Vec<f64>,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            hs: grid("hs", hs)?,
            tp: grid("tp", tp)?,
            heading_deg: grid("heading_deg", heading_deg)?,
            hoist: grid("hoist", hoist)?,
            seeds: 1,
            base_seed: 1146,
            gamma: 3.3,
            components: 100,
            sea: SeaEval::Tabulated,
            duration: 60.0,
            measure_from: 10.0,
            max_swing_deg: 2.0,
            max_extent: None,
        })
    }

    /// With `n` wave realisations per sea state (`1..=100 000`).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] (`seeds`).
    pub fn with_seeds(mut self, n: usize) -> Result<Self, ParamError> {
        self.seeds = count("seeds", n)?;
        Ok(self)
    }

    /// With the base seed mixed into every realisation's seed.
    #[must_use]
    pub fn with_base_seed(mut self, seed: u64) -> Self {
        self.base_seed = seed;
        self
    }

    /// With the JONSWAP peak enhancement `γ` (finite; a value the spectrum refuses gives each
    /// run's error).
    ///
    /// # Errors
    /// [`ParamError::NotFinite`] (`gamma`).
    pub fn with_gamma(mut self, gamma: f64) -> Result<Self, ParamError> {
        self.gamma = check::finite("gamma", gamma)?;
        Ok(self)
    }

    /// With `n` harmonic components per sea (`1..=100 000`).
    ///
    /// # Errors
    /// [`ParamError::OutOfRange`] (`components`).
    pub fn with_components(mut self, n: usize) -> Result<Self, ParamError> {
        self.components = count("components", n)?;
        Ok(self)
    }

    /// With the ship motion evaluated as `sea` says.
    #[must_use]
    pub fn with_sea(mut self, sea: SeaEval) -> Self {
        self.sea = sea;
        self
    }

    /// With `duration` \[s\] (> 0) simulated per run, the swing measured over
    /// `t ≥ measure_from` (`0 ≤ measure_from < duration`).
    ///
    /// # Errors
    /// [`ParamError`] naming `duration` or `measure_from`.
    pub fn with_duration(mut self, duration: f64, measure_from: f64) -> Result<Self, ParamError> {
        check::positive("duration", duration)?;
        check::non_negative("measure_from", measure_from)?;
        if measure_from >= duration {
            return Err(ParamError::Inconsistent {
                field: "measure_from",
                value: measure_from,
                other: "duration",
                other_value: duration,
            });
        }
        self.duration = duration;
        self.measure_from = measure_from;
        Ok(self)
    }

    /// With the operability limits: `max(|θ|, |ψ|) ≤ max_swing_deg` \[deg\] (finite) and, when
    /// given, the trajectory extent `≤ max_extent` \[m\] (> 0).
    ///
    /// # Errors
    /// [`ParamError`] naming `max_swing_deg` or `max_extent`.
    pub fn with_limits(
        mut self,
        max_swing_deg: f64,
        max_extent: Option<f64>,
    ) -> Result<Self, ParamError> {
        self.max_swing_deg = check::finite("max_swing_deg", max_swing_deg)?;
        self.max_extent = max_extent
            .map(|e| check::positive("max_extent", e))
            .transpose()?;
        Ok(self)
    }

    /// Significant wave heights \[m\].
    #[must_use]
    pub fn hs(&self) -> &[f64] {
        &self.hs
    }
    /// Peak periods \[s\].
    #[must_use]
    pub fn tp(&self) -> &[f64] {
        &self.tp
    }
    /// Wave headings \[deg\].
    #[must_use]
    pub fn heading_deg(&self) -> &[f64] {
        &self.heading_deg
    }
    /// Hoist rope lengths \[m\].
    #[must_use]
    pub fn hoist(&self) -> &[f64] {
        &self.hoist
    }
    /// Wave realisations per sea state.
    #[must_use]
    pub fn seeds(&self) -> usize {
        self.seeds
    }
    /// The base seed.
    #[must_use]
    pub fn base_seed(&self) -> u64 {
        self.base_seed
    }
    /// The JONSWAP peak enhancement.
    #[must_use]
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// Harmonic components per sea.
    #[must_use]
    pub fn components(&self) -> usize {
        self.components
    }
    /// How the ship motion is evaluated.
    #[must_use]
    pub fn sea(&self) -> SeaEval {
        self.sea
    }
    /// Simulated time per run \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }
    /// The swing is measured over `t ≥` this \[s\].
    #[must_use]
    pub fn measure_from(&self) -> f64 {
        self.measure_from
    }
    /// The swing limit \[deg\].
    #[must_use]
    pub fn max_swing_deg(&self) -> f64 {
        self.max_swing_deg
    }
    /// The extent limit \[m\], if any.
    #[must_use]
    pub fn max_extent(&self) -> Option<f64> {
        self.max_extent
    }
}

/// The two laws compared in every sea state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Control {
    /// Taglines slack ([`NoControl`]).
    None,
    /// [`Tracking`] with the paper's allocation and the default gains.
    Tracking,
}

impl Control {
    /// Both, in a sweep's order.
    pub const ALL: [Control; 2] = [Control::None, Control::Tracking];

    /// `"none"`, `"tracking"`.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Control::None => "none",
            Control::Tracking => "tracking",
        }
    }
}

/// One run of the sweep, identified by its index ([`cases`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    /// Its index in the sweep.
    pub index: usize,
    /// Significant wave height \[m\].
    pub hs: f64,
    /// Peak period \[s\].
    pub tp: f64,
    /// Wave heading \[deg\].
    pub heading_deg: f64,
    /// Hoist rope length \[m\].
    pub hoist: f64,
    /// The realisation of the sea state.
    pub seed_index: usize,
    /// Seed of the wave phases: a function of (Tp, heading, seed index) only, so the law, the
    /// hoist length and Hs (which scales the same record) are compared on the same waves.
    pub seed: u64,
    /// The law.
    pub control: Control,
}

/// SplitMix64 (Steele, Lea & Flood 2014): a fixed, portable mixing function for seeds.
///
/// # Example
/// ```
/// assert_eq!(ttas::operability::splitmix64(0), 0xE220_A839_7B1D_CDAF);
/// ```
#[must_use]
pub fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// Every run of the sweep in index order: Hs slowest, then Tp, heading, hoist length, seed,
/// and the law fastest (so a run and its counterpart are neighbours).
#[must_use]
pub fn cases(sweep: &Sweep) -> Vec<Case> {
    let mut out = Vec::new();
    for &hs in &sweep.hs {
        for (itp, &tp) in sweep.tp.iter().enumerate() {
            for (ih, &heading_deg) in sweep.heading_deg.iter().enumerate() {
                for &hoist in &sweep.hoist {
                    for seed_index in 0..sweep.seeds {
                        let sea = ((itp * sweep.heading_deg.len() + ih) * sweep.seeds + seed_index)
                            as u64;
                        let seed = splitmix64(sweep.base_seed ^ splitmix64(sea));
                        for control in Control::ALL {
                            out.push(Case {
                                index: out.len(),
                                hs,
                                tp,
                                heading_deg,
                                hoist,
                                seed_index,
                                seed,
                                control,
                            });
                        }
                    }
                }
            }
        }
    }
    out
}

/// Why the run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// It reached the duration.
    Finished,
    /// The hoist rope went slack.
    Slack,
    /// Singular coordinates.
    Singular,
}

impl Stop {
    /// `"finished"`, `"slack"`, `"singular"`.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Stop::Finished => "finished",
            Stop::Slack => "slack",
            Stop::Singular => "singular",
        }
    }
}

/// What one run gives (the swing measures over `t ≥ measure_from`, `None` when the run ended
/// before; the rest over the whole run).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Why it ended.
    pub stop: Stop,
    /// Time reached \[s\].
    pub t_end: f64,
    /// Largest `|θ|` \[deg\].
    pub max_theta_deg: Option<f64>,
    /// Largest `|ψ|` \[deg\].
    pub max_psi_deg: Option<f64>,
    /// The larger of the x, y ranges of payload − jib head \[m\].
    pub extent: Option<f64>,
    /// Mean `|θ|` over its extrema \[deg\].
    pub theta_amp_deg: Option<f64>,
    /// Mean `|ψ|` over its extrema \[deg\].
    pub psi_amp_deg: Option<f64>,
    /// Smallest hoist tension \[N\].
    pub min_hoist: f64,
    /// The hoist rope went slack (the run stops there).
    pub slack: bool,
    /// Controller samples with a non-zero command at `T_min` or `T_max`.
    pub saturated: u64,
    /// Located crossings of the winch speed limit.
    pub speed_limit: u64,
}

impl Outcome {
    /// Finished, no slack, the largest swing within `sweep`'s limit and the extent within
    /// its limit (if any).
    #[must_use]
    pub fn operable(&self, sweep: &Sweep) -> bool {
        let swing = match (self.max_theta_deg, self.max_psi_deg) {
            (Some(a), Some(b)) => a.max(b) <= sweep.max_swing_deg,
            _ => false,
        };
        let extent = match (sweep.max_extent, self.extent) {
            (None, _) => true,
            (Some(lim), Some(e)) => e <= lim,
            (Some(_), None) => false,
        };
        self.stop == Stop::Finished && !self.slack && swing && extent
    }
}

/// A run that could not be made: its sea, its model or its integration refused (the sweep
/// records it and goes on).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum CaseError {
    /// A parameter of the run.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// Its sea.
    #[error(transparent)]
    Wave(#[from] WaveError),
    /// Its integration.
    #[error(transparent)]
    Simulation(#[from] SimError),
}

/// Runs one case of `sweep` on the RAOs `table` (the sample barge's in `ttas operability`).
///
/// # Errors
/// [`CaseError`]: the spectrum, the discretisation, the vessel motion, the hoist length or
/// the integration refused.
pub fn run_case(sweep: &Sweep, table: &RaoTable<f64>, case: &Case) -> Result<Outcome, CaseError> {
    let spectrum = Jonswap::new(case.hs, case.tp, sweep.gamma, Normalisation::Exact)?;
    let (lo, hi) = table.frequency_range();
    let sea = discretise(
        &spectrum,
        Discretisation::EqualDeltaOmega {
            n: sweep.components,
            omega_min: lo,
            omega_max: hi,
            jitter: true,
        },
        &SeaOptions::long_crested(case.heading_deg.to_radians(), case.seed),
    )?;
    let ship = VesselMotion::new(&sea, table, table.reference_point())?;
    match sweep.sea {
        SeaEval::Direct => simulate_case(sweep, case, ship),
        SeaEval::Tabulated => {
            let table = tabulate(&ship, sweep.duration)?;
            simulate_case(sweep, case, table)
        }
    }
}

/// One case's closed-loop run over the ship motion `ship`.
fn simulate_case<S: ShipMotionSource<f64>>(
    sweep: &Sweep,
    case: &Case,
    ship: S,
) -> Result<Outcome, CaseError> {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(case.hoist)?,
        ship,
    );
    let sim = SimConfig::paper(sweep.duration)?;
    let mut none = NoControl;
    let mut tracking;
    let law: &mut dyn TensionLaw<f64> = match case.control {
        Control::None => &mut none,
        Control::Tracking => {
            tracking = Tracking::new(
                AllocationSettings::paper(),
                TrackingGains::default_for(0.1, sim.sample_period())?,
                sim.sample_period(),
            )?;
            &mut tracking
        }
    };
    let measured = measure(
        &model,
        law,
        SwingState::zeros(),
        &sim,
        Window::at(sweep.measure_from),
        &mut |_: &Sample<f64>| {},
    )?;
    let summary = measured.summary(Centre::Zero);
    let max_abs = measured.max_abs_angles();
    let report = measured.report;
    let (stop, slack) = match report.stop {
        StopReason::Finished => (Stop::Finished, false),
        StopReason::SlackRope { .. } => (Stop::Slack, true),
        StopReason::Singular { .. } => (Stop::Singular, false),
    };
    Ok(Outcome {
        stop,
        t_end: report.t_end,
        max_theta_deg: max_abs.map(|m| m[0].to_degrees()),
        max_psi_deg: max_abs.map(|m| m[1].to_degrees()),
        extent: summary.map(|s| s.extent),
        theta_amp_deg: summary.map(|s| s.theta_amplitude.to_degrees()),
        psi_amp_deg: summary.map(|s| s.psi_amplitude.to_degrees()),
        min_hoist: report.min_hoist_tension,
        slack,
        saturated: report.saturated_samples,
        speed_limit: report.speed_limit_events,
    })
}

/// The limiting Hs of one (heading, Tp, hoist length, law): the largest Hs of the grid such
/// that every run at this or a smaller Hs (all seeds) is operable; `None` when the smallest Hs
/// already fails.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limit {
    /// The limiting Hs \[m\].
    pub hs: Option<f64>,
    /// Every Hs of the grid passed (the limit is at least the largest Hs).
    pub all_pass: bool,
}

/// A limit's key: indices into the sweep's headings, peak periods, hoist lengths, and the law
/// (0 none, 1 tracking).
pub type LimitKey = (usize, usize, usize, usize);

/// The limits of every (heading, Tp, hoist length, law) from the runs `runs` (any subset of
/// [`cases`], e.g. shards merged) and whether each was operable (`operable[i]` of `runs[i]`; a
/// failed run is not), in key order.
#[must_use]
pub fn limits(sweep: &Sweep, runs: &[Case], operable: &[bool]) -> BTreeMap<LimitKey, Limit> {
    let pos = |v: &[f64], x: f64| v.iter().position(|&y| y.to_bits() == x.to_bits());
    // Per key: Hs value -> all runs operable?
    let mut ok: BTreeMap<LimitKey, Vec<(f64, bool)>> = BTreeMap::new();
    for (case, &pass) in runs.iter().zip(operable) {
        let (Some(h), Some(t), Some(l)) = (
            pos(&sweep.heading_deg, case.heading_deg),
            pos(&sweep.tp, case.tp),
            pos(&sweep.hoist, case.hoist),
        ) else {
            continue;
        };
        let c = usize::from(case.control == Control::Tracking);
        let entry = ok.entry((h, t, l, c)).or_default();
        match entry
            .iter_mut()
            .find(|(hs, _)| hs.to_bits() == case.hs.to_bits())
        {
            Some((_, p)) => *p &= pass,
            None => entry.push((case.hs, pass)),
        }
    }
    ok.into_iter()
        .map(|(k, mut v)| {
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            let n_pass = v.iter().take_while(|(_, p)| *p).count();
            let hs = n_pass.checked_sub(1).map(|i| v[i].0);
            (
                k,
                Limit {
                    hs,
                    all_pass: n_pass == v.len(),
                },
            )
        })
        .collect()
}

/// The smallest limit over Tp of (heading `h`, hoist length `l`, law `c`) and the Tp index
/// that sets it (the first such Tp).
#[must_use]
pub fn governing(
    sweep: &Sweep,
    lim: &BTreeMap<LimitKey, Limit>,
    h: usize,
    l: usize,
    c: usize,
) -> Option<(usize, Limit)> {
    let rank = |v: &Limit| v.hs.map_or(f64::NEG_INFINITY, |x| x);
    (0..sweep.tp.len())
        .filter_map(|t| lim.get(&(h, t, l, c)).map(|v| (t, *v)))
        .min_by(|a, b| rank(&a.1).total_cmp(&rank(&b.1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_refuses_by_field() {
        let e = Sweep::new(vec![], vec![8.0], vec![180.0], vec![1.2]).unwrap_err();
        assert!(e.to_string().contains("hs"), "{e}");
        let e = Sweep::new(vec![1.0], vec![f64::NAN], vec![180.0], vec![1.2]).unwrap_err();
        assert!(e.to_string().contains("tp"), "{e}");
        let s = Sweep::new(vec![1.0], vec![8.0], vec![180.0], vec![1.2]).unwrap();
        assert!(s.clone().with_duration(5.0, 5.0).is_err());
        assert!(s.clone().with_seeds(0).is_err());
        assert!(s.clone().with_components(MAX_COUNT + 1).is_err());
        assert!(s.clone().with_limits(2.0, Some(-1.0)).is_err());
        assert_eq!(s.with_seeds(3).unwrap().seeds(), 3);
    }

    #[test]
    fn cases_pair_the_laws_on_the_same_waves() {
        let s = Sweep::new(vec![1.0, 2.0], vec![6.0, 8.0], vec![90.0], vec![1.2])
            .unwrap()
            .with_seeds(2)
            .unwrap();
        let c = cases(&s);
        assert_eq!(c.len(), 2 * 2 * 2 * 2);
        for (i, pair) in c.chunks(2).enumerate() {
            assert_eq!(pair[0].index, 2 * i);
            assert_eq!(pair[0].seed, pair[1].seed);
            assert_eq!(
                (pair[0].control, pair[1].control),
                (Control::None, Control::Tracking)
            );
        }
        // Hs scales the same record: the same seed at both heights.
        assert_eq!(c[0].seed, c[8].seed);
        assert_ne!(c[0].seed, c[2].seed);
    }

    #[test]
    fn the_limit_is_the_largest_hs_below_the_first_failure() {
        let s = Sweep::new(vec![1.0, 2.0, 3.0], vec![8.0], vec![90.0], vec![1.2]).unwrap();
        let c = cases(&s);
        // Without control: passes at 1 and 3, fails at 2 → limit 1; tracking passes all.
        let ok = [true, true, false, true, true, true];
        let lim = limits(&s, &c, &ok);
        assert_eq!(
            lim[&(0, 0, 0, 0)],
            Limit {
                hs: Some(1.0),
                all_pass: false
            }
        );
        assert_eq!(
            lim[&(0, 0, 0, 1)],
            Limit {
                hs: Some(3.0),
                all_pass: true
            }
        );
        let none = limits(&s, &c, &[false; 6]);
        assert_eq!(none[&(0, 0, 0, 0)].hs, None);
        assert_eq!(governing(&s, &lim, 0, 0, 0), Some((0, lim[&(0, 0, 0, 0)])));
    }
}
