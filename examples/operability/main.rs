//! Operability sweep: Hs × Tp × heading × hoist length × seed, each without control
//! (`NoControl`) and with the tracking law, in an irregular sea (JONSWAP + the sample barge's
//! RAOs through `VesselMotion::new`). Per run: largest |θ|, |ψ|, trajectory extent, smallest
//! hoist tension, slack / saturation / winch speed-limit events; per heading: the limiting sea
//! state with and without control. CSV + an SVG heat map; runs in parallel (rayon) with a
//! progress bar (indicatif).
//!
//! ```sh
//! cargo run --release --example operability                         # the default sweep, ~1 min
//! cargo run --release --example operability -- --hs 0.5:3:0.5 --tp 6,8,10 --heading-deg 90,135,180
//! ```
//!
//! **Determinism.** Run `i` of the sweep is a pure function of the configuration and `i`
//! (its sea-state seed is mixed from its indices, never from thread order); results are
//! collected in index order, so the outputs are byte-identical whatever `RAYON_NUM_THREADS`.
//!
//! **Sharding.** `--shard K/N` runs the runs with `index % N == K` and writes
//! `<out>/runs.shard-K-of-N.csv`; `--merge FILE…` (with the same sweep options) checks that the
//! shards hold every run of the sweep once, with matching keys, and writes the same files as the
//! unsharded run, byte for byte. A Slurm array job or a Kubernetes Indexed Job runs the shards
//! unchanged (`docs/jobs/`, `docs/operability.md`).
//!
//! Outputs (in `--out`, default `out/operability/`):
//!
//! ```text
//! runs.csv             one row per run, in run-index order:
//!   run, hs_m, tp_s, heading_deg, hoist_m, seed_index, seed, control   the run's key
//!   stop               finished | slack | singular | error
//!   t_end_s            time reached [s]
//!   max_theta_deg, max_psi_deg   largest |θ|, |ψ| over t >= measure-from [deg]
//!   extent_m           larger of the x, y ranges of payload − jib head over that window [m]
//!   theta_amp_deg, psi_amp_deg   mean |θ|, |ψ| over their extrema in that window [deg]
//!   min_hoist_n        smallest hoist tension over the run [N]
//!   slack              1 if the hoist rope went slack (the run stops there)
//!   saturated_samples  controller samples with a non-zero command at T_min or T_max
//!                      (0 without control: a zero command is a slack line)
//!   speed_limit_events located crossings of the 2 m/s winch speed limit
//!   operable           1: finished, no slack, max(|θ|,|ψ|) <= --max-swing-deg (and extent
//!                      <= --max-extent-m if given)
//!   detail             error text for stop = error
//! limits.csv           limiting Hs per heading, Tp, hoist length and law
//! limits_heading.csv   per heading, hoist length and law: the smallest limit over Tp
//! operability.svg      heat map of the limiting Hs over Tp × heading
//! ```

mod output;
mod sweep;

use std::process::ExitCode;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use ttas::waves::RaoTable;

/// Everything the example can be told on the command line.
#[derive(Debug, Clone)]
pub struct Config {
    /// Significant wave heights [m].
    pub hs: Vec<f64>,
    /// Peak periods [s].
    pub tp: Vec<f64>,
    /// Wave headings [deg] (travelling towards, from the bow towards port; 180 = head seas).
    pub heading_deg: Vec<f64>,
    /// Hoist rope lengths [m].
    pub hoist: Vec<f64>,
    /// Wave realisations per sea state.
    pub seeds: usize,
    /// Base seed mixed into every realisation's seed.
    pub base_seed: u64,
    /// JONSWAP peak enhancement.
    pub gamma: f64,
    /// Harmonic components per sea.
    pub components: usize,
    /// Simulated time per run [s].
    pub duration: f64,
    /// Swing measures are taken over t >= this [s].
    pub measure_from: f64,
    /// Operability threshold on max(|θ|, |ψ|) [deg].
    pub max_swing_deg: f64,
    /// Optional threshold on the trajectory extent [m].
    pub max_extent: Option<f64>,
    /// `(K, N)`: run the K-th of N slices.
    pub shard: Option<(usize, usize)>,
    /// Merge these shard files instead of running.
    pub merge: Option<Vec<String>>,
    /// Worker threads (default: rayon's, i.e. RAYON_NUM_THREADS or the core count).
    pub threads: Option<usize>,
    /// No progress bar.
    pub quiet: bool,
    /// Output folder.
    pub out: String,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            hs: vec![1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0],
            tp: vec![6.0, 8.0, 10.0],
            heading_deg: vec![90.0, 135.0, 180.0],
            hoist: vec![1.2],
            seeds: 1,
            base_seed: 1146,
            gamma: 3.3,
            components: 100,
            duration: 60.0,
            measure_from: 10.0,
            max_swing_deg: 2.0,
            max_extent: None,
            shard: None,
            merge: None,
            threads: None,
            quiet: false,
            out: "out/operability".into(),
        }
    }
}

const HELP: &str = "operability: Hs x Tp x heading x hoist-length sweep, with and without control

sweep (a list `a,b,c` or a range `start:stop:step`; defaults in brackets):
  --hs LIST             significant wave heights, m [1:5:0.5]
  --tp LIST             peak periods, s [6,8,10]
  --heading-deg LIST    wave headings (towards; 90 beam, 180 head seas), deg [90,135,180]
  --hoist LIST          hoist rope lengths, m [1.2]
  --seeds N             wave realisations per sea state [1]
  --base-seed S         base seed [1146]
  --gamma G             JONSWAP peak enhancement [3.3]
  --components N        harmonics per sea [100]
  --duration S          simulated time per run, s [60]
  --measure-from S      swing measured over t >= S, s [10]
limits:
  --max-swing-deg A     operable if max(|theta|,|psi|) <= A and no slack [2]
  --max-extent-m E      and the trajectory extent <= E, m [no limit]
running:
  --shard K/N           run only the runs with index % N == K (0 <= K < N)
  --merge FILE...       merge shard files (all further arguments) into the unsharded outputs;
                        give the same sweep options as the shards
  --threads N           worker threads [RAYON_NUM_THREADS or all cores]
  --quiet               no progress bar
  --out DIR             output folder [out/operability]
  --help                this text";

fn list(flag: &str, v: &str) -> Result<Vec<f64>, String> {
    let bad = |e: &dyn std::fmt::Display| format!("{flag} {v}: {e}");
    let num = |s: &str| match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(bad(&"expected a finite number")),
        Err(e) => Err(bad(&e)),
    };
    let out: Vec<f64> = if v.contains(':') {
        let parts: Vec<&str> = v.split(':').collect();
        let [a, b, h] = parts.as_slice() else {
            return Err(bad(&"expected start:stop:step"));
        };
        let (a, b, h) = (num(a)?, num(b)?, num(h)?);
        // `num` returns only finite numbers, so these comparisons are total.
        if h <= 0.0 || b < a || (b - a) / h > 1e5 {
            return Err(bad(&"need step > 0, stop >= start, at most 1e5 values"));
        }
        let n = ((b - a) / h + 1e-9).floor() as usize;
        // Each value from its index (no accumulated rounding), rounded to 12 digits.
        (0..=n)
            .map(|i| ((a + h * i as f64) * 1e12).round() / 1e12)
            .collect()
    } else {
        v.split(',').map(num).collect::<Result<_, _>>()?
    };
    if out.is_empty() || out.iter().any(|x| !x.is_finite()) {
        return Err(bad(&"empty or not finite"));
    }
    Ok(out)
}

fn parse() -> Result<Option<Config>, String> {
    let mut c = Config::default();
    let mut args = std::env::args().skip(1).peekable();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--help" | "-h" => return Ok(None),
            "--quiet" => {
                c.quiet = true;
                continue;
            }
            "--merge" => {
                // Files up to the next option; sweep options may follow them.
                let mut files = Vec::new();
                while let Some(f) = args.next_if(|f| !f.starts_with("--")) {
                    files.push(f);
                }
                if files.is_empty() {
                    return Err("--merge needs at least one file".into());
                }
                c.merge = Some(files);
                continue;
            }
            _ => {}
        }
        let v = args.next().ok_or(format!("missing value after {a}"))?;
        let num = || v.parse::<f64>().map_err(|e| format!("{a} {v}: {e}"));
        let int = || v.parse::<usize>().map_err(|e| format!("{a} {v}: {e}"));
        match a.as_str() {
            "--hs" => c.hs = list(&a, &v)?,
            "--tp" => c.tp = list(&a, &v)?,
            "--heading-deg" => c.heading_deg = list(&a, &v)?,
            "--hoist" => c.hoist = list(&a, &v)?,
            "--seeds" => c.seeds = int()?,
            "--base-seed" => c.base_seed = v.parse().map_err(|e| format!("{a} {v}: {e}"))?,
            "--gamma" => c.gamma = num()?,
            "--components" => c.components = int()?,
            "--duration" => c.duration = num()?,
            "--measure-from" => c.measure_from = num()?,
            "--max-swing-deg" => c.max_swing_deg = num()?,
            "--max-extent-m" => c.max_extent = Some(num()?),
            "--threads" => c.threads = Some(int()?),
            "--out" => c.out = v.clone(),
            "--shard" => {
                let (k, n) = v
                    .split_once('/')
                    .and_then(|(k, n)| Some((k.parse().ok()?, n.parse().ok()?)))
                    .ok_or(format!("--shard {v}: expected K/N"))?;
                if n == 0 || k >= n {
                    return Err(format!("--shard {v}: need 0 <= K < N"));
                }
                c.shard = Some((k, n));
            }
            _ => return Err(format!("unknown option {a} (try --help)")),
        }
    }
    if c.seeds == 0 || c.components == 0 {
        return Err("--seeds and --components must be at least 1".into());
    }
    if !c.duration.is_finite()
        || !c.measure_from.is_finite()
        || c.duration <= 0.0
        || c.measure_from < 0.0
        || c.measure_from >= c.duration
    {
        return Err("need duration > 0 and 0 <= measure-from < duration".into());
    }
    if c.shard.is_some() && c.merge.is_some() {
        return Err("--shard and --merge exclude each other".into());
    }
    Ok(Some(c))
}

fn write(path: &str, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("writing {path}: {e}"))
}

/// Writes the full outputs from the rows of the whole sweep (run mode or merge mode).
fn finish(cfg: &Config, cases: &[sweep::Case], rows: &[String]) -> Result<(), String> {
    let lim = output::limits(cfg, cases, rows);
    let (by_tp, by_heading) = output::limit_tables(cfg, &lim);
    let out = &cfg.out;
    write(&format!("{out}/runs.csv"), &output::table(rows))?;
    write(&format!("{out}/limits.csv"), &by_tp)?;
    write(&format!("{out}/limits_heading.csv"), &by_heading)?;
    let svg = format!("{out}/operability.svg");
    output::heat_map(cfg, &lim, &svg).map_err(|e| format!("writing {svg}: {e}"))?;
    print!("{}", output::summary(cfg, &lim));
    println!("  wrote {out}/runs.csv, limits.csv, limits_heading.csv, operability.svg");
    Ok(())
}

fn real_main(cfg: &Config) -> Result<(), String> {
    std::fs::create_dir_all(&cfg.out).map_err(|e| format!("creating {}: {e}", cfg.out))?;
    let cases = sweep::cases(cfg);
    if let Some(files) = &cfg.merge {
        let inputs = files
            .iter()
            .map(|f| {
                std::fs::read_to_string(f)
                    .map(|t| (f.clone(), t))
                    .map_err(|e| format!("reading {f}: {e}"))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let rows = output::merge(&cases, &inputs)?;
        println!(
            "operability: merged {} runs from {} file(s)",
            rows.len(),
            files.len()
        );
        return finish(cfg, &cases, &rows);
    }
    if let Some(n) = cfg.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| format!("--threads: {e}"))?;
    }
    let mine: Vec<&sweep::Case> = match cfg.shard {
        Some((k, n)) => cases.iter().filter(|c| c.index % n == k).collect(),
        None => cases.iter().collect(),
    };
    let table = RaoTable::<f64>::sample_barge().map_err(|e| e.to_string())?;
    let bar = if cfg.quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(mine.len() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs  {elapsed} (eta {eta})")
            .map_err(|e| e.to_string())?,
    );
    let start = Instant::now();
    // `collect` on an indexed parallel iterator keeps the input order.
    let rows: Vec<String> = mine
        .par_iter()
        .map(|c| {
            let r = sweep::run(cfg, &table, c);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    println!(
        "operability: {} runs ({} sea states x 2 laws) in {:.1} s on {} thread(s)",
        rows.len(),
        rows.len() / 2,
        start.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
    match cfg.shard {
        Some((k, n)) => {
            let path = format!("{}/runs.shard-{k}-of-{n}.csv", cfg.out);
            write(&path, &output::table(&rows))?;
            println!("  wrote {path} (merge the {n} shards with --merge)");
            Ok(())
        }
        None => finish(cfg, &cases, &rows),
    }
}

fn main() -> ExitCode {
    let cfg = match parse() {
        Ok(Some(c)) => c,
        Ok(None) => {
            println!("{HELP}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("operability: {e}");
            return ExitCode::from(2);
        }
    };
    match real_main(&cfg) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("operability: {e}");
            ExitCode::FAILURE
        }
    }
}
