//! The sweep: the runs it is made of (enumerated by index, so any slice of it can be run
//! anywhere), the sea of each run (seeded from its indices), and one closed-loop run.

use ttas::control::{AllocationSettings, NoControl, TensionLaw, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::metrics::SwingMeter;
use ttas::payload::Payload;
use ttas::ship::{ShipMotionSource, VesselMotion};

use crate::sea::SeaEval;
use ttas::simulation::{simulate, Sample, SimConfig, StopReason};
use ttas::swing::{HoistProfile, SwingModel, SwingState};
use ttas::waves::{
    discretise, Discretisation, Jonswap, Normalisation, RaoTable, ResponseModel, SeaOptions,
};

use super::output::Row;
use super::Config;

/// The two laws compared in every sea state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Taglines slack (`NoControl`).
    None,
    /// `Tracking` with the defaults.
    Tracking,
}

impl Control {
    pub const ALL: [Control; 2] = [Control::None, Control::Tracking];

    pub fn label(self) -> &'static str {
        match self {
            Control::None => "none",
            Control::Tracking => "tracking",
        }
    }
}

/// One run of the sweep, identified by its index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Case {
    pub index: usize,
    pub hs: f64,
    pub tp: f64,
    pub heading_deg: f64,
    pub hoist: f64,
    pub seed_index: usize,
    /// Seed of the wave phases: a function of (Tp, heading, seed index) only, so the law, the
    /// hoist length and Hs (which scales the same record) are compared on the same waves.
    pub seed: u64,
    pub control: Control,
}

impl Case {
    /// The key columns of the CSV row (also used to check shards against the configuration).
    pub fn key(&self) -> [String; 8] {
        [
            self.index.to_string(),
            format!("{}", self.hs),
            format!("{}", self.tp),
            format!("{}", self.heading_deg),
            format!("{}", self.hoist),
            self.seed_index.to_string(),
            self.seed.to_string(),
            self.control.label().to_string(),
        ]
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a fixed, portable mixing function for seeds.
pub fn splitmix64(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

/// Every run of the sweep in index order: Hs slowest, then Tp, heading, hoist length, seed,
/// and the law fastest (so a run and its counterpart are neighbours).
pub fn cases(cfg: &Config) -> Vec<Case> {
    let mut out = Vec::new();
    for &hs in &cfg.hs {
        for (itp, &tp) in cfg.tp.iter().enumerate() {
            for (ih, &heading_deg) in cfg.heading_deg.iter().enumerate() {
                for &hoist in &cfg.hoist {
                    for seed_index in 0..cfg.seeds {
                        let sea =
                            ((itp * cfg.heading_deg.len() + ih) * cfg.seeds + seed_index) as u64;
                        let seed = splitmix64(cfg.base_seed ^ splitmix64(sea));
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

/// What one run gives (swing measures over `t ≥ measure_from`; the rest over the whole run).
#[derive(Debug, Clone, Copy)]
pub struct Outcome {
    pub stop: &'static str,
    pub t_end: f64,
    pub max_theta_deg: Option<f64>,
    pub max_psi_deg: Option<f64>,
    pub extent: Option<f64>,
    pub theta_amp_deg: Option<f64>,
    pub psi_amp_deg: Option<f64>,
    pub min_hoist: Option<f64>,
    pub slack: bool,
    pub saturated: u64,
    pub speed_limit: u64,
}

impl Outcome {
    fn failed(stop: &'static str) -> Self {
        Self {
            stop,
            t_end: 0.0,
            max_theta_deg: None,
            max_psi_deg: None,
            extent: None,
            theta_amp_deg: None,
            psi_amp_deg: None,
            min_hoist: None,
            slack: false,
            saturated: 0,
            speed_limit: 0,
        }
    }

    /// Finished, largest swing below the threshold, extent below its threshold (if any).
    pub fn operable(&self, cfg: &Config) -> bool {
        let swing = match (self.max_theta_deg, self.max_psi_deg) {
            (Some(a), Some(b)) => a.max(b) <= cfg.max_swing_deg,
            _ => false,
        };
        let extent = match (cfg.max_extent, self.extent) {
            (None, _) => true,
            (Some(lim), Some(e)) => e <= lim,
            (Some(_), None) => false,
        };
        self.stop == "finished" && !self.slack && swing && extent
    }
}

pub const HEADER: &str = "run,hs_m,tp_s,heading_deg,hoist_m,seed_index,seed,control,\
stop,t_end_s,max_theta_deg,max_psi_deg,extent_m,theta_amp_deg,psi_amp_deg,min_hoist_n,\
slack,saturated_samples,speed_limit_events,operable,detail";

/// The CSV row of a run (floats by `Display`: shortest round-trip, platform independent).
pub fn row(cfg: &Config, case: &Case, o: &Outcome, detail: &str) -> Row {
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v}"));
    let mut r: Row = case.key().into();
    r.extend([
        o.stop.to_string(),
        format!("{}", o.t_end),
        opt(o.max_theta_deg),
        opt(o.max_psi_deg),
        opt(o.extent),
        opt(o.theta_amp_deg),
        opt(o.psi_amp_deg),
        opt(o.min_hoist),
        u8::from(o.slack).to_string(),
        o.saturated.to_string(),
        o.speed_limit.to_string(),
        u8::from(o.operable(cfg)).to_string(),
        // One line, no separators: the table stays plain (unquoted) CSV.
        detail.replace([',', '\n', '"'], ";"),
    ]);
    r
}

/// Runs one case; errors are recorded in the row, never abort the sweep.
pub fn run(cfg: &Config, table: &RaoTable<f64>, case: &Case) -> Row {
    match try_run(cfg, table, case) {
        Ok(o) => row(cfg, case, &o, ""),
        Err(e) => row(cfg, case, &Outcome::failed("error"), &e.to_string()),
    }
}

fn try_run(cfg: &Config, table: &RaoTable<f64>, case: &Case) -> Result<Outcome, ttas::Error> {
    let spectrum = Jonswap::new(case.hs, case.tp, cfg.gamma, Normalisation::Exact)?;
    let (lo, hi) = table.frequency_range();
    let sea = discretise(
        &spectrum,
        Discretisation::EqualDeltaOmega {
            n: cfg.components,
            omega_min: lo,
            omega_max: hi,
            jitter: true,
        },
        &SeaOptions::long_crested(case.heading_deg.to_radians(), case.seed),
    )?;
    let ship = VesselMotion::new(&sea, table, table.reference_point())?;
    match cfg.sea {
        SeaEval::Direct => simulate_case(cfg, case, ship),
        SeaEval::Tabulated => {
            let table = crate::sea::tabulate(&ship, cfg.duration)?;
            simulate_case(cfg, case, table)
        }
    }
}

/// One case's closed-loop run over the ship motion `ship`.
fn simulate_case<S: ShipMotionSource<f64>>(
    cfg: &Config,
    case: &Case,
    ship: S,
) -> Result<Outcome, ttas::Error> {
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(case.hoist)?,
        ship,
    );
    let sim = SimConfig::paper(cfg.duration)?;
    let mut law: Box<dyn TensionLaw<f64>> = match case.control {
        Control::None => Box::new(NoControl),
        Control::Tracking => Box::new(Tracking::new(
            AllocationSettings::paper(),
            TrackingGains::default_for(0.1, sim.sample_period())?,
            sim.sample_period(),
        )?),
    };
    let mut meter = SwingMeter::new();
    let (mut max_theta, mut max_psi, mut seen) = (0.0_f64, 0.0_f64, false);
    let from = cfg.measure_from;
    let report = simulate(
        &model,
        &mut *law,
        SwingState::zeros(),
        &sim,
        &mut |s: &Sample<f64>| {
            if s.t >= from {
                seen = true;
                max_theta = max_theta.max(s.swing[0].abs());
                max_psi = max_psi.max(s.swing[1].abs());
                let d = s.payload - s.jib_head;
                meter.push(s.swing[0], s.swing[1], d.x, d.y);
            }
        },
    )
    .map_err(ttas::Error::from)?;
    let summary = meter.summary();
    let (stop, slack) = match report.stop {
        StopReason::Finished => ("finished", false),
        StopReason::SlackRope { .. } => ("slack", true),
        StopReason::Singular { .. } => ("singular", false),
    };
    Ok(Outcome {
        stop,
        t_end: report.t_end,
        max_theta_deg: seen.then(|| max_theta.to_degrees()),
        max_psi_deg: seen.then(|| max_psi.to_degrees()),
        extent: summary.map(|s| s.extent),
        theta_amp_deg: summary.map(|s| s.theta_amplitude.to_degrees()),
        psi_amp_deg: summary.map(|s| s.psi_amplitude.to_degrees()),
        min_hoist: Some(report.min_hoist_tension),
        slack,
        saturated: report.saturated_samples,
        speed_limit: report.speed_limit_events,
    })
}
