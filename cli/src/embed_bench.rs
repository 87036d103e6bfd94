//! `ttas embed-bench`: the 50 Hz control loop crane software embeds, with fixed-size types and
//! no allocation, for `f32` and `f64` (one generic function), measured: per-step latency
//! percentiles and the allocations made inside the loop. (`examples/embed_realtime.rs` is the
//! same loop in one screenful, without the measurements.)
//!
//! Each controller step does what the crane's control task does, in order:
//!
//! ```text
//! 1. read the sensors        rope angles/rates, ship motion (MRU), hoist encoder, tagline
//!                            encoders and load cells → ttas::control::Measurement
//! 2. call the tension law    Tracking::command(&measurement) → three tension set points
//! 3. write the set points    to the winch drives (here: the plant's held command)
//! ```
//!
//! The "sensors" read a plant simulated alongside: `SwingWithWinches` (payload swing, hoist
//! rope, three winches with lag and rate limit) stepped over each 20 ms sample by classical RK4
//! (`ExplicitRk::rk4`, fixed step, landing exactly on the sample instant). The plant step is
//! timed separately: on a crane it is the real world.
//!
//! The binary's `#[global_allocator]` (this module's) counts every allocation; the loop must
//! make none. The subcommand prints the count and exits with status 1 if it is not zero
//! (`--inject-alloc` allocates inside the loop on purpose, to show the check works).
//!
//! By default the loop runs as fast as it can (latency is measured per step); `--realtime`
//! paces it at the sample period with `std::thread::sleep` and reports the wake-up lateness.
//!
//! ```sh
//! cargo run --release -p ttas-cli -- embed-bench --steps 3000 --precision both
//! ```
//!
//! Output (`<out>/latency_<f32|f64>.csv`, one row per step):
//!
//! ```text
//! step, t_s                  step index and sample time [s]
//! theta_rad, psi_rad         rope angles read at the step
//! cmd1_n, cmd2_n, cmd3_n     tension set points [N]
//! sensor_ns, control_ns      time to build the measurement / to run the law [ns]
//! plant_ns                   time to step the simulated plant over the sample [ns]
//! loop_ns                    sensor + control (what runs on the crane) [ns]
//! late_ns                    wake-up lateness with --realtime (0 otherwise) [ns]
//! ```
//!
//! See `docs/embedding.md` for the error handling and the no_std build.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use ttas::control::{AllocationSettings, Measurement, TensionLaw, Tracking, TrackingGains};
use ttas::crane::Crane;
use ttas::ode::{ExplicitRk, Stepper};
use ttas::payload::Payload;
use ttas::ship::{ShipMotionSource, SineExcitation};
use ttas::simulation::SimError;
use ttas::swing::{
    HoistProfile, SwingModel, SwingState, SwingWithWinches, WinchParams, WinchState, TENSION,
};
use ttas::{lit, to_f64, Scalar};

use crate::csv_out::CsvOut;
use crate::error::CliError;

/// Counts allocations (and reallocations) made through the global allocator, per thread: the
/// loop's own thread is measured, whatever another thread of the process (a signal handler's,
/// the runtime's) allocates meanwhile.
struct CountingAlloc;

thread_local! {
    /// Allocations so far on this thread (const-initialised: touching it never allocates).
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: during thread teardown the slot may be gone; such allocations are not ours.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards every call unchanged to `System`, only counting.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

/// Allocations made so far by the calling thread.
fn allocations() -> u64 {
    ALLOCATIONS.try_with(Cell::get).unwrap_or(0)
}

/// Which float types to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Precision {
    /// `f32` only.
    F32,
    /// `f64` only.
    F64,
    /// Both, and their difference.
    Both,
}

/// `ttas embed-bench`: the command line.
#[derive(Debug, Clone, clap::Args)]
#[command(
    about = "A 50 Hz tension-control loop without allocation (f32/f64): allocations, latency percentiles",
    after_help = "exit status: 0 on success, 1 if the loop allocated or a call failed, 2 on bad options"
)]
pub struct Args {
    /// Controller steps (3000 = 60 s).
    #[arg(long, value_name = "N", default_value_t = 3000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    steps: u64,
    /// Controller sample period [s].
    #[arg(long, value_name = "S", default_value_t = 0.02, allow_negative_numbers = true, value_parser = crate::args::positive)]
    sample_period: f64,
    /// RK4 step of the simulated plant [s] (the sample period should be a multiple of it).
    #[arg(long, value_name = "H", default_value_t = 0.005, allow_negative_numbers = true, value_parser = crate::args::positive)]
    plant_step: f64,
    /// The paper's regular ship motion.
    #[arg(long, value_name = "C", default_value_t = 2, value_parser = clap::value_parser!(u8).range(1..=3))]
    condition: u8,
    /// Initial rope angle theta [deg].
    #[arg(long, value_name = "A", default_value_t = 5.0, allow_negative_numbers = true, value_parser = crate::args::finite)]
    theta0_deg: f64,
    /// Initial rope angle psi [deg].
    #[arg(long, value_name = "A", default_value_t = -3.0, allow_negative_numbers = true, value_parser = crate::args::finite)]
    psi0_deg: f64,
    /// Hoist rope length [m].
    #[arg(long, value_name = "L", default_value_t = 1.2, allow_negative_numbers = true, value_parser = crate::args::positive)]
    rope_length: f64,
    /// Float types to run.
    #[arg(long, value_enum, default_value_t = Precision::Both)]
    precision: Precision,
    /// Pace the loop at the sample period (sleep) and report the wake-up lateness.
    #[arg(long)]
    realtime: bool,
    /// Allocate inside the loop on purpose (the run must then fail with status 1).
    #[arg(long)]
    inject_alloc: bool,
    /// Output folder.
    #[arg(long, value_name = "DIR", default_value = "out/embed_realtime")]
    out: PathBuf,
}

/// The settings of a run, the command line resolved.
#[derive(Debug, Clone)]
struct Config {
    steps: usize,
    sample_period: f64,
    plant_step: f64,
    condition: u8,
    theta0_deg: f64,
    psi0_deg: f64,
    rope_length: f64,
    precision: Precision,
    realtime: bool,
    inject_alloc: bool,
    out: PathBuf,
}

impl From<Args> for Config {
    fn from(a: Args) -> Self {
        Self {
            steps: usize::try_from(a.steps).unwrap_or(usize::MAX),
            sample_period: a.sample_period,
            plant_step: a.plant_step,
            condition: a.condition,
            theta0_deg: a.theta0_deg,
            psi0_deg: a.psi0_deg,
            rope_length: a.rope_length,
            precision: a.precision,
            realtime: a.realtime,
            inject_alloc: a.inject_alloc,
            out: a.out,
        }
    }
}

/// Timings of one step [ns] and what was read and commanded.
#[derive(Debug, Clone, Copy, Default)]
struct StepRecord {
    t: f64,
    theta: f64,
    psi: f64,
    command: [f64; 3],
    sensor_ns: u64,
    control_ns: u64,
    plant_ns: u64,
    late_ns: u64,
}

/// What one run (one float type) gives.
#[derive(Debug)]
struct RunResult {
    name: &'static str,
    records: Vec<StepRecord>,
    allocations_in_loop: u64,
}

/// Step 1 on the crane: read the sensors. Here they read the simulated plant (perfect sensors);
/// on a crane this is the MRU, the winch encoders and the load cells.
fn read_sensors<T: Scalar, S: ShipMotionSource<T>>(
    plant: &SwingWithWinches<T, S>,
    t: T,
    y: &WinchState<T>,
) -> Result<Measurement<T>, ttas::swing::SwingError> {
    let swing = SwingState::new(y[0], y[1], y[2], y[3]);
    let tensions = [y[TENSION], y[TENSION + 1], y[TENSION + 2]];
    Measurement::perfect(&plant.model, t, &swing, &tensions)
}

fn ns(d: Duration) -> u64 {
    u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)
}

/// The control loop for one float type. Everything is built before the loop; the loop itself
/// only reads, computes and writes fixed-size values.
fn run_loop<T: Scalar>(cfg: &Config, name: &'static str) -> Result<RunResult, ttas::Error> {
    // --- set-up (may allocate; runs once at start-up) ---
    let ship = SineExcitation::<T>::paper_condition(cfg.condition)?;
    let model = SwingModel::new(
        Crane::paper(),
        Payload::paper(),
        HoistProfile::constant(lit(cfg.rope_length))?,
        ship,
    );
    let ts: T = lit(cfg.sample_period);
    let mut plant = SwingWithWinches {
        model,
        winch: WinchParams::new(lit(0.1), lit(1000.0))?,
        command: [T::zero(); 3],
    };
    let mut rk4 = ExplicitRk::<T, 7, 4>::rk4(lit(cfg.plant_step))?;
    let gains = TrackingGains::default_for(lit(0.1), ts)?;
    let mut law = Tracking::new(AllocationSettings::paper(), gains, ts)?;
    let mut y = WinchState::<T>::zeros();
    y[0] = lit(cfg.theta0_deg.to_radians());
    y[1] = lit(cfg.psi0_deg.to_radians());
    let mut t = T::zero();
    let mut records = vec![StepRecord::default(); cfg.steps];
    let mut leak: Vec<Box<u8>> = Vec::new();
    let period = Duration::from_secs_f64(cfg.sample_period);

    // --- the loop: no allocation from here on ---
    let before = allocations();
    let start = Instant::now();
    for (k, rec) in records.iter_mut().enumerate() {
        let mut late_ns = 0;
        if cfg.realtime {
            let deadline = start + period * u32::try_from(k).unwrap_or(u32::MAX);
            let now = Instant::now();
            if deadline > now {
                std::thread::sleep(deadline - now);
            }
            late_ns = ns(Instant::now().saturating_duration_since(deadline));
        }
        let t0 = Instant::now();
        // 1. sensors. On a crane: a failed read (here a model error, e.g. singular
        //    coordinates) means the measurement cannot be trusted: hold the safe set point.
        let m = read_sensors(&plant, t, &y)?;
        let t1 = Instant::now();
        // 2. the law (infallible; returns bounded, finite tensions).
        let command = law.command(&m);
        let t2 = Instant::now();
        // 3. write the set points; the plant holds them over the sample.
        plant.command = command;
        if cfg.inject_alloc {
            leak.push(Box::new(0));
        }
        // The simulated world: RK4 over [t, t + ts], landing exactly on t + ts.
        let t_next = ts * lit::<T>((k + 1) as f64);
        rk4.reset(); // the held command changed: forget the cached derivative
        while t < t_next {
            rk4.step(&plant, &mut t, &mut y, t_next)
                .map_err(SimError::from)?;
        }
        let t3 = Instant::now();
        *rec = StepRecord {
            t: to_f64(m.t),
            theta: to_f64(m.swing[0]),
            psi: to_f64(m.swing[1]),
            command: command.map(to_f64),
            sensor_ns: ns(t1 - t0),
            control_ns: ns(t2 - t1),
            plant_ns: ns(t3 - t2),
            late_ns,
        };
    }
    let allocations_in_loop = allocations() - before;
    drop(leak);
    Ok(RunResult {
        name,
        records,
        allocations_in_loop,
    })
}

/// Nearest-rank percentile `p` ∈ (0, 100] of sorted values.
fn percentile(sorted: &[u64], p: f64) -> u64 {
    if sorted.is_empty() {
        return 0;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// `p50 p90 p99 max` of a column, in µs.
fn row(label: &str, mut v: Vec<u64>) -> String {
    v.sort_unstable();
    let us = |x: u64| x as f64 / 1000.0;
    format!(
        "  {label:<22}{:>9.2}{:>9.2}{:>9.2}{:>10.2}",
        us(percentile(&v, 50.0)),
        us(percentile(&v, 90.0)),
        us(percentile(&v, 99.0)),
        us(v.last().copied().unwrap_or(0))
    )
}

/// Largest |θ|, |ψ| [deg] over the records with `t` in `[from, to)`.
fn max_swing(r: &[StepRecord], from: f64, to: f64) -> (f64, f64) {
    let (a, b) = r
        .iter()
        .filter(|s| s.t >= from && s.t < to)
        .fold((0.0_f64, 0.0_f64), |(a, b), s| {
            (a.max(s.theta.abs()), b.max(s.psi.abs()))
        });
    (a.to_degrees(), b.to_degrees())
}

fn report(cfg: &Config, r: &RunResult) -> Result<String, CliError> {
    let rec = &r.records;
    let col = |f: fn(&StepRecord) -> u64| rec.iter().map(f).collect::<Vec<_>>();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} steps at {} Hz, plant RK4 h = {} s",
        r.name,
        rec.len(),
        1.0 / cfg.sample_period,
        cfg.plant_step
    );
    let _ = writeln!(
        s,
        "  latency [us]               p50      p90      p99       max"
    );
    let _ = writeln!(s, "{}", row("sensors", col(|x| x.sensor_ns)));
    let _ = writeln!(s, "{}", row("tension law", col(|x| x.control_ns)));
    let _ = writeln!(
        s,
        "{}",
        row("loop (sensors+law)", col(|x| x.sensor_ns + x.control_ns))
    );
    let _ = writeln!(s, "{}", row("plant (simulated)", col(|x| x.plant_ns)));
    if cfg.realtime {
        let _ = writeln!(s, "{}", row("wake-up lateness", col(|x| x.late_ns)));
    }
    let period_ns = (cfg.sample_period * 1e9) as u64;
    let overruns = rec
        .iter()
        .filter(|x| x.sensor_ns + x.control_ns + x.plant_ns > period_ns)
        .count();
    let _ = writeln!(s, "  steps over the sample period: {overruns}");
    let t_end = rec.last().map_or(0.0, |x| x.t);
    let (a0, b0) = max_swing(rec, 0.0, 2.0);
    let (a1, b1) = max_swing(rec, t_end / 2.0, f64::INFINITY);
    let _ = writeln!(
        s,
        "  swing max |theta|, |psi| [deg]: first 2 s {a0:.3}, {b0:.3}; second half {a1:.4}, {b1:.4}"
    );
    let _ = writeln!(s, "  allocations in the loop: {}", r.allocations_in_loop);

    std::fs::create_dir_all(&cfg.out).map_err(CliError::io(&cfg.out))?;
    let path = cfg.out.join(format!("latency_{}.csv", r.name));
    let mut csv = CsvOut::create(
        &path,
        "step,t_s,theta_rad,psi_rad,cmd1_n,cmd2_n,cmd3_n,sensor_ns,control_ns,plant_ns,loop_ns,late_ns",
    )?;
    for (k, x) in rec.iter().enumerate() {
        csv.record([
            k.to_string(),
            format!("{}", x.t),
            format!("{}", x.theta),
            format!("{}", x.psi),
            format!("{}", x.command[0]),
            format!("{}", x.command[1]),
            format!("{}", x.command[2]),
            x.sensor_ns.to_string(),
            x.control_ns.to_string(),
            x.plant_ns.to_string(),
            (x.sensor_ns + x.control_ns).to_string(),
            x.late_ns.to_string(),
        ])?;
    }
    csv.finish()?;
    let _ = writeln!(s, "  wrote {}", path.display());
    Ok(s)
}

/// Runs the loop for the chosen float types and reports.
pub fn run(args: Args) -> Result<(), CliError> {
    let cfg = Config::from(args);
    let mut results = Vec::new();
    if cfg.precision != Precision::F64 {
        results.push(run_loop::<f32>(&cfg, "f32"));
    }
    if cfg.precision != Precision::F32 {
        results.push(run_loop::<f64>(&cfg, "f64"));
    }
    let mut failed = false;
    let mut ok = Vec::new();
    for r in results {
        match r {
            Ok(r) => {
                match report(&cfg, &r) {
                    Ok(text) => print!("{text}"),
                    Err(e) => {
                        eprintln!("embed-bench: writing output: {e}");
                        failed = true;
                    }
                }
                failed |= r.allocations_in_loop > 0;
                ok.push(r);
            }
            Err(e) => {
                eprintln!("embed-bench: {e}");
                failed = true;
            }
        }
    }
    if let [a, b] = ok.as_slice() {
        let d = a
            .records
            .iter()
            .zip(&b.records)
            .map(|(x, y)| (x.theta - y.theta).abs().max((x.psi - y.psi).abs()))
            .fold(0.0_f64, f64::max);
        println!(
            "f32 vs f64: largest |d theta|, |d psi| over the run = {:.3e} deg",
            d.to_degrees()
        );
    }
    let total: u64 = ok.iter().map(|r| r.allocations_in_loop).sum();
    println!("allocations inside the control loops: {total}");
    if failed {
        Err(CliError::Failed(if total > 0 {
            format!("the control loops allocated {total} time(s)")
        } else {
            "a run failed (see above)".into()
        }))
    } else {
        Ok(())
    }
}
