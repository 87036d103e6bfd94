//! Regression tests of the fuzz/fault campaign: `simulate`'s output files (signals, the
//! scenario as `--out`, symlinks, devices, read-only files, both files or neither), strict
//! `operability --merge`, and one-line human messages (BOM, CR line ends, missing table,
//! `--duration`), `embed-bench`'s bad options.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

fn scratch(name: &str) -> PathBuf {
    common::scratch(&format!("reliability_{name}"))
}

fn scenario_text() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/condition1.toml");
    std::fs::read_to_string(p).expect("sample scenario")
}

/// The sample scenario copied into `dir` (its CSV references, if any, are not needed).
fn scenario_in(dir: &Path) -> PathBuf {
    let p = dir.join("scenario.toml");
    std::fs::write(&p, scenario_text()).expect("write scenario");
    p
}

fn simulate(dir: &Path, args: &[&str]) -> (i32, String) {
    let o: Output = common::ttas("simulate")
        .current_dir(dir)
        .args(args)
        .output()
        .expect("spawn ttas");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Hidden temporaries (`.NAME.PID.tmp` / `.bak`) left in `dir`.
fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .expect("read dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.') && (n.ends_with(".tmp") || n.ends_with(".bak")))
        .collect()
}

#[cfg(unix)]
#[test]
fn a_termination_signal_removes_the_temporary_files() {
    for (sig, code) in [
        (libc::SIGTERM, 143),
        (libc::SIGINT, 130),
        (libc::SIGHUP, 129),
    ] {
        let dir = scratch(&format!("signal_{sig}"));
        scenario_in(&dir);
        // An hour of simulated time: minutes of work, interrupted after its first rows.
        let mut child = common::ttas("simulate")
            .current_dir(&dir)
            .args([
                "scenario.toml",
                "--out",
                "run.csv",
                "--duration",
                "3600",
                "--quiet",
            ])
            .stderr(std::process::Stdio::null())
            .spawn()
            .expect("spawn ttas");
        let started = std::time::Instant::now();
        while leftovers(&dir).is_empty() {
            assert!(
                started.elapsed().as_secs() < 30,
                "no temporary file appeared"
            );
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        let pid = libc::pid_t::try_from(child.id()).expect("pid");
        // SAFETY: sending a signal to our own child process.
        assert_eq!(unsafe { libc::kill(pid, sig) }, 0);
        let status = child.wait().expect("wait");
        assert_eq!(status.code(), Some(code), "signal {sig}: {status:?}");
        assert!(leftovers(&dir).is_empty(), "left: {:?}", leftovers(&dir));
        assert!(
            !dir.join("run.csv").exists(),
            "an interrupted run wrote run.csv"
        );
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn out_naming_the_scenario_is_refused() {
    let dir = scratch("out_is_scenario");
    scenario_in(&dir);
    let before = scenario_text();
    let (code, err) = simulate(&dir, &["scenario.toml", "--out", "scenario.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--out") && err.lines().count() == 1, "{err}");
    // The same file by another path, and by a hard link (same inode).
    let (code, err) = simulate(
        &dir,
        &[
            "scenario.toml",
            "--out",
            "./../reliability_out_is_scenario/scenario.toml",
        ],
    );
    assert_eq!(code, 2, "{err}");
    std::fs::hard_link(dir.join("scenario.toml"), dir.join("linked.csv")).expect("hard link");
    let (code, err) = simulate(&dir, &["scenario.toml", "--out", "linked.csv"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--out"), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("scenario.toml")).unwrap(),
        before
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[cfg(unix)]
#[test]
fn a_symlink_is_written_through_and_kept() {
    let dir = scratch("symlink");
    scenario_in(&dir);
    std::os::unix::fs::symlink("target.csv", dir.join("link.csv")).expect("symlink");
    let (code, err) = simulate(
        &dir,
        &[
            "scenario.toml",
            "--out",
            "link.csv",
            "--duration",
            "0.2",
            "--quiet",
        ],
    );
    assert_eq!(code, 0, "{err}");
    let meta = std::fs::symlink_metadata(dir.join("link.csv")).expect("link");
    assert!(meta.file_type().is_symlink(), "the link was replaced");
    let text = std::fs::read_to_string(dir.join("target.csv")).expect("target written");
    assert!(text.starts_with("t,theta,psi"), "{text}");
    assert!(dir.join("link.csv.events.csv").is_file());
    assert!(leftovers(&dir).is_empty());
    // A link to the scenario is the scenario.
    std::os::unix::fs::symlink("scenario.toml", dir.join("to_scenario.csv")).expect("symlink");
    let (code, err) = simulate(&dir, &["scenario.toml", "--out", "to_scenario.csv"]);
    assert_eq!(code, 2, "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[cfg(unix)]
#[test]
fn a_device_or_directory_is_not_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("device");
    scenario_in(&dir);
    let (code, err) = simulate(
        &dir,
        &["scenario.toml", "--out", "/dev/null", "--duration", "0.2"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--out /dev/null") && err.contains("regular"),
        "{err}"
    );
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    // The event log's path taken by a directory: refused before running, nothing written
    // (run.csv is not replaced while its event log cannot be).
    std::fs::create_dir(dir.join("run.csv.events.csv")).expect("mkdir");
    std::fs::write(dir.join("run.csv"), "old\n").expect("write");
    let (code, err) = simulate(
        &dir,
        &["scenario.toml", "--out", "run.csv", "--duration", "0.2"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("run.csv.events.csv") && err.contains("directory"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("run.csv")).unwrap(),
        "old\n"
    );
    assert!(leftovers(&dir).is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

#[cfg(unix)]
#[test]
fn a_read_only_output_needs_force_and_keeps_its_mode() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("read_only");
    scenario_in(&dir);
    let out = dir.join("run.csv");
    std::fs::write(&out, "old\n").expect("write");
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o444)).expect("chmod");
    let (code, err) = simulate(
        &dir,
        &["scenario.toml", "--out", "run.csv", "--duration", "0.2"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--out") && err.contains("--force"), "{err}");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old\n");
    let (code, err) = simulate(
        &dir,
        &[
            "scenario.toml",
            "--out",
            "run.csv",
            "--duration",
            "0.2",
            "--force",
            "--quiet",
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read_to_string(&out)
        .unwrap()
        .starts_with("t,theta"));
    let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o444);
    assert!(leftovers(&dir).is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn messages_name_the_argument_file_and_table() {
    let dir = scratch("messages");
    scenario_in(&dir);
    // --duration shorter than a controller period: blame --duration, not the file.
    let (code, err) = simulate(
        &dir,
        &["scenario.toml", "--duration", "0.015", "--out", "a.csv"],
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("key `--duration`") && err.lines().count() == 1,
        "{err}"
    );
    // A missing [simulation] table is named, whatever the first line holds.
    let text = scenario_text();
    let start = text.find("[simulation]").unwrap();
    let end = text.find("[initial]").unwrap();
    let no_sim = format!("{}{}", &text[..start], &text[end..]);
    std::fs::write(dir.join("nosim.toml"), no_sim).unwrap();
    let (code, err) = simulate(&dir, &["nosim.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("key `simulation`") && !err.contains("`title`"),
        "{err}"
    );
    // An unreadable file is named.
    let (code, err) = simulate(&dir, &["absent.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("absent.toml"), "{err}");
    // CR-only, CRLF line ends and a UTF-8 byte-order mark are accepted.
    for (name, t) in [
        ("cr.toml", text.replace('\n', "\r")),
        ("crlf.toml", text.replace('\n', "\r\n")),
        ("bom.toml", format!("\u{feff}{text}")),
    ] {
        std::fs::write(dir.join(name), t).unwrap();
        let (code, err) = simulate(
            &dir,
            &[name, "--duration", "0.1", "--out", "x.csv", "--quiet"],
        );
        assert_eq!(code, 0, "{name}: {err}");
    }
    // A bad key in a CR-only file still gets its line number.
    std::fs::write(
        dir.join("crbad.toml"),
        text.replace("mass = 25.0", "mass = -1.0")
            .replace('\n', "\r"),
    )
    .unwrap();
    let (code, err) = simulate(&dir, &["crbad.toml"]);
    assert_eq!(code, 2, "{err}");
    let line = text.lines().position(|l| l.starts_with("mass =")).unwrap() + 1;
    assert!(err.contains(&format!("crbad.toml:{line}")), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_run_failure_is_one_readable_line() {
    let dir = scratch("run_failure");
    // Tolerances no step can meet (valid numbers, refused by no check; an absurd initial state
    // is refused by the scenario's bounds instead): the integrator's step underflows at the
    // start; the message has no debug form and no long digit strings.
    let text = scenario_text()
        .replace("rtol = 1e-8", "rtol = 1e-300")
        .replace("atol = 1e-10", "atol = 1e-300");
    assert!(text.contains("rtol = 1e-300") && text.contains("atol = 1e-300"));
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let (code, err) = simulate(
        &dir,
        &["s.toml", "--duration", "0.1", "--out", "a.csv", "--quiet"],
    );
    assert_eq!(code, 1, "{err}");
    let last = err.lines().last().unwrap_or_default();
    assert!(last.starts_with("error: simulation failed: "), "{err}");
    assert!(!last.contains(" { "), "debug formatting: {last}");
    let longest = last
        .split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0);
    assert!(longest <= 8, "a long number: {last}");
    assert!(leftovers(&dir).is_empty() && !dir.join("a.csv").exists());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_spent_work_budget_is_one_readable_line() {
    let dir = scratch("work_budget");
    // RK4 at 1 µs spends 4·10⁶ evaluations per simulated second: the smallest budget (10³ per
    // second, 10⁴ + 20 per 0.02 s interval) is spent within the first interval.
    let text =
        scenario_text().replace("law = \"sampled\"", "law = \"sampled\"\nwork_budget = 1000");
    let text = text.replace(
        "kind = \"dopri5\"\nrtol = 1e-8\natol = 1e-10",
        "kind = \"rk4\"\nstep = 1e-6",
    );
    assert!(text.contains("work_budget = 1000") && text.contains("step = 1e-6"));
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let (code, err) = simulate(
        &dir,
        &["s.toml", "--duration", "0.1", "--out", "a.csv", "--quiet"],
    );
    assert_eq!(code, 1, "{err}");
    let last = err.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("error: simulation failed: integrator: work budget spent at t = "),
        "{err}"
    );
    assert!(
        last.contains("limit 10020") && last.contains("simulation.work_budget"),
        "{last}"
    );
    assert!(!last.contains(" { "), "debug formatting: {last}");
    assert!(leftovers(&dir).is_empty() && !dir.join("a.csv").exists());
    // Out of its range, the key is refused as bad input (exit 2), named.
    let text = scenario_text().replace("law = \"sampled\"", "law = \"sampled\"\nwork_budget = 10");
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let (code, err) = simulate(&dir, &["s.toml", "--duration", "0.1", "--out", "b.csv"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("work_budget"), "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn embed_bench_bad_options_exit_2() {
    let o = common::ttas("embed-bench")
        .arg("--bogus")
        .output()
        .expect("spawn");
    assert_eq!(o.status.code(), Some(2));
    let o = common::ttas("embed-bench")
        .arg("--help")
        .output()
        .expect("spawn");
    let help = String::from_utf8_lossy(&o.stdout);
    assert!(help.contains("2 on bad options"), "{help}");
}

// ---- operability --merge -------------------------------------------------------------------

const SWEEP: &[&str] = &[
    "--hs",
    "1,2",
    "--tp",
    "8",
    "--heading-deg",
    "90",
    "--components",
    "20",
    "--duration",
    "4",
    "--measure-from",
    "1",
    "--quiet",
];

fn operability(args: &[&str], out: &Path) -> (i32, String) {
    let o = common::ttas("operability")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("spawn ttas");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `SWEEP` with `option` set to `value` (replacing or appending).
fn with(option: &str, value: &str) -> Vec<String> {
    let mut v: Vec<String> = SWEEP.iter().map(|s| s.to_string()).collect();
    match v.iter().position(|a| a == option) {
        Some(i) => v[i + 1] = value.to_string(),
        None => v.extend([option.to_string(), value.to_string()]),
    }
    v
}

#[test]
fn merge_refuses_other_sweeps_and_malformed_rows() {
    let dir = scratch("merge");
    let (code, err) = operability(&[SWEEP, &["--shard", "0/1"]].concat(), &dir);
    assert_eq!(code, 0, "{err}");
    let shard = dir.join("runs.shard-0-of-1.csv");
    let shard_s = shard.display().to_string();
    let merge = |args: &[String], file: &str| {
        let mut a: Vec<&str> = vec!["--merge", file];
        a.extend(args.iter().map(String::as_str));
        operability(&a, &dir.join("merged"))
    };
    let (code, err) = merge(&with("--duration", "4"), &shard_s);
    assert_eq!(code, 0, "{err}");
    for (option, value) in [
        ("--duration", "5"),
        ("--components", "21"),
        ("--measure-from", "2"),
        ("--gamma", "2"),
        ("--max-swing-deg", "3"),
    ] {
        let (code, err) = merge(&with(option, value), &shard_s);
        assert_eq!(code, 2, "{option}: {err}");
        assert!(
            err.contains(&format!("{option} ")) && err.contains(&format!("{shard_s}:1")),
            "{option}: {err}"
        );
    }
    let text = std::fs::read_to_string(&shard).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let edited = |f: &dyn Fn(&str) -> String| {
        let mut t = String::new();
        for (i, l) in lines.iter().enumerate() {
            t.push_str(&if i == 2 { f(l) } else { l.to_string() });
            t.push('\n');
        }
        let p = dir.join("edited.csv");
        std::fs::write(&p, t).unwrap();
        p.display().to_string()
    };
    let sweep = with("--duration", "4");
    // An extra field, a missing field, NaN, a bad flag: file and line 3 named, exit 2.
    for (what, f) in [
        (
            "extra field",
            &(|l: &str| format!("{l},x")) as &dyn Fn(&str) -> String,
        ),
        ("missing field", &|l: &str| {
            l.rsplit_once(',').unwrap().0.to_string()
        }),
        ("NaN", &|l: &str| {
            let mut f: Vec<&str> = l.split(',').collect();
            f[9] = "NaN";
            f.join(",")
        }),
        ("bad flag", &|l: &str| {
            let mut f: Vec<&str> = l.split(',').collect();
            f[16] = "7";
            f.join(",")
        }),
    ] {
        let p = edited(f);
        let (code, err) = merge(&sweep, &p);
        assert_eq!(code, 2, "{what}: {err}");
        assert!(err.contains(&format!("{p}:3")), "{what}: {err}");
        assert_eq!(err.lines().count(), 1, "{what}: {err}");
    }
    // A run table without the options line (not written by --shard) is refused.
    let p = dir.join("bare.csv");
    std::fs::write(&p, lines[1..].join("\n") + "\n").unwrap();
    let (code, err) = merge(&sweep, &p.display().to_string());
    assert_eq!(code, 2, "{err}");
    let _ = std::fs::remove_dir_all(dir);
}
