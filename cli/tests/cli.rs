//! The command line of every subcommand, through `assert_cmd`: `--help` exits 0 and lists the
//! options, a bad argument exits 2 with a message naming that argument, an unknown subcommand
//! exits 2, and a write failure exits 1.

use assert_cmd::Command;
use predicates::prelude::*;

/// Every subcommand, an option its `--help` must list, and a bad argument with the name the
/// error message must carry.
const CASES: &[(&str, &str, &[&str], &str)] = &[
    (
        "reproduce-paper",
        "--quick",
        &["--lengths", "0"],
        "--lengths",
    ),
    ("simulate", "--duration", &["x.toml", "--out"], "--out"),
    ("replay", "--csv", &["x.toml", "--csv"], "--csv"),
    ("operability", "--merge", &["--tp", "8,x"], "--tp"),
    ("envelope", "--seeds", &["--noise", "0"], "--noise"),
    ("statics-map", "--angle-x-deg", &["--n", "1"], "--n"),
    ("wave-spectra", "--gamma", &["--hs", "-1"], "--hs"),
    (
        "crane-geometry",
        "--condition",
        &["--condition", "4"],
        "--condition",
    ),
    ("embed-bench", "--precision", &["--steps", "0"], "--steps"),
    ("bias-estimation", "ARG", &["--bogus"], "--bogus"),
    ("bus-timing", "Usage", &["extra"], "extra"),
    ("noise-budget", "Usage", &["extra"], "extra"),
    ("hoist-floor", "ARG", &["--bogus"], "--bogus"),
    ("sensing-errors", "CASE", &["--bogus"], "--bogus"),
    (
        "load-attitude",
        "--seconds",
        &["--seconds", "5"],
        "--seconds",
    ),
    (
        "heading-design",
        "--yaw-step-deg",
        &["--yaw-step-deg", "0"],
        "--yaw-step-deg",
    ),
];

fn ttas() -> Command {
    Command::cargo_bin("ttas").expect("the ttas binary")
}

#[test]
fn every_subcommand_has_help() {
    for (sub, option, _, _) in CASES {
        ttas()
            .args([sub, "--help"])
            .assert()
            .success()
            .stdout(predicate::str::contains(format!("Usage: ttas {sub}")))
            .stdout(predicate::str::contains(*option));
    }
    let top = ttas().arg("--help").assert().success();
    let out = String::from_utf8_lossy(&top.get_output().stdout).into_owned();
    for (sub, _, _, _) in CASES {
        assert!(out.contains(sub), "`ttas --help` lists {sub}:\n{out}");
    }
}

#[test]
fn a_bad_argument_exits_2_and_is_named() {
    for (sub, _, bad, named) in CASES {
        ttas()
            .arg(sub)
            .args(*bad)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(*named))
            .stdout(predicate::str::is_empty());
    }
    // An unknown option, on every subcommand.
    for (sub, _, _, _) in CASES {
        ttas()
            .args([sub, "--no-such-option"])
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--no-such-option"));
    }
    ttas()
        .arg("no-such-command")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no-such-command"));
    ttas().assert().code(2);
}

#[test]
fn a_write_failure_exits_1() {
    // The output prefix lies under a regular file: its folder cannot be created.
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_write_failure");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let file = dir.join("a_file");
    std::fs::write(&file, "x").expect("write");
    ttas()
        .args(["statics-map", "--n", "5", "--out"])
        .arg(file.join("map"))
        .assert()
        .code(1)
        .stderr(predicate::str::contains("a_file"));
    let _ = std::fs::remove_dir_all(&dir);
}
