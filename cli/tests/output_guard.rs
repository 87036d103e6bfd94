//! No output of the `ttas` binary overwrites a file the run reads, however the output is
//! named: the scenario, its motion record, its RAO table, the shards of `operability --merge`,
//! reached through `..` past folders that do not exist yet, symbolic links (to the file or to
//! its folder), hard links, or the event log's `.events.csv` sibling. Each refusal exits with
//! status 2 and one message naming the output and the input; every input is byte-unchanged
//! and nothing is created (not even the missing folder). `simulate` and `operability` are the
//! subcommands that read input files; the others read none.

mod common;

use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    common::scratch(&format!("output_guard_{name}"))
}

fn manifest() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs `ttas <sub> args` in `dir`: exit status and stderr.
fn ttas(dir: &Path, sub: &str, args: &[&str]) -> (i32, String) {
    let o = common::ttas(sub)
        .current_dir(dir)
        .args(args)
        .output()
        .expect("spawn ttas");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Every file under `dir` (relative path → bytes), symbolic links as their target text.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read dir") {
            let p = e.expect("entry").path();
            let m = std::fs::symlink_metadata(&p).expect("metadata");
            let rel = p.strip_prefix(dir).expect("under dir").to_path_buf();
            if m.file_type().is_symlink() {
                let to = std::fs::read_link(&p).expect("read link");
                out.push((rel, to.to_string_lossy().into_owned().into_bytes()));
            } else if m.is_dir() {
                out.push((rel, b"<dir>".to_vec()));
                stack.push(p);
            } else {
                out.push((rel, std::fs::read(&p).expect("read")));
            }
        }
    }
    out.sort();
    out
}

/// `ttas <sub> args` in `dir` is refused: exit 2, one message naming `output` and `input`,
/// the folder exactly as it was (inputs byte-unchanged, nothing created).
fn refused(dir: &Path, sub: &str, args: &[&str], output: &str, input: &str) {
    let before = snapshot(dir);
    let (code, err) = ttas(dir, sub, args);
    assert_eq!(code, 2, "{sub} {args:?}: {err}");
    let line = err.trim_end();
    assert_eq!(line.lines().count(), 1, "{sub} {args:?}: {err}");
    assert!(
        line.contains(output) && line.contains(input) && line.contains("overwrite an input"),
        "{sub} {args:?}: the message should name {output} and {input}: {err}"
    );
    assert_eq!(snapshot(dir), before, "{sub} {args:?} changed the folder");
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).expect("write");
}

/// A short run on a recorded motion `rec.csv` (40 s of the sample record).
fn timeseries_scenario(record: &str) -> String {
    format!(
        "[simulation]\nduration = 0.2\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
         [ship]\nkind = \"timeseries\"\npath = \"{record}\"\n[controller]\nkind = \"none\"\n"
    )
}

fn sample_record() -> String {
    std::fs::read_to_string(manifest().join("scenarios/ship_motion.csv")).expect("record")
}

#[test]
fn simulate_never_overwrites_the_scenario() {
    let dir = scratch("scenario");
    write(&dir, "s.toml", &timeseries_scenario("rec.csv"));
    write(&dir, "rec.csv", &sample_record());
    let s = "s.toml";
    // Plainly, through `..` past a folder that does not exist (it would be created first),
    // through two of them, and through `..` back into the folder by name.
    for out in [
        "s.toml",
        "./x/../s.toml",
        "x/y/../../s.toml",
        "../output_guard_scenario/s.toml",
    ] {
        refused(&dir, "simulate", &[s, "--out", out], out, s);
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::symlink;
        // A symbolic link to it, a link to its folder, a hard link.
        symlink("s.toml", dir.join("link.csv")).expect("symlink");
        refused(&dir, "simulate", &[s, "--out", "link.csv"], "link.csv", s);
        symlink(".", dir.join("here")).expect("symlink");
        refused(
            &dir,
            "simulate",
            &[s, "--out", "here/s.toml"],
            "here/s.toml",
            s,
        );
        refused(
            &dir,
            "simulate",
            &[s, "--out", "here/missing/../s.toml"],
            "here/missing/../s.toml",
            s,
        );
        std::fs::hard_link(dir.join("s.toml"), dir.join("hard.csv")).expect("hard link");
        refused(&dir, "simulate", &[s, "--out", "hard.csv"], "hard.csv", s);
        // The scenario named through a link is the same file.
        refused(
            &dir,
            "simulate",
            &["link.csv", "--out", "s.toml"],
            "s.toml",
            "link.csv",
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn simulate_never_overwrites_the_motion_record() {
    let dir = scratch("record");
    std::fs::create_dir(dir.join("sub")).expect("mkdir");
    // The record is named relative to the scenario's folder.
    write(&dir.join("sub"), "s.toml", &timeseries_scenario("rec.csv"));
    write(&dir.join("sub"), "rec.csv", &sample_record());
    let s = "sub/s.toml";
    for out in [
        "sub/rec.csv",
        "sub/new/../rec.csv",
        "./missing/../sub/rec.csv",
    ] {
        refused(&dir, "simulate", &[s, "--out", out], out, "rec.csv");
    }
    // The event log (`<out>.events.csv`) would overwrite a record of that name.
    write(
        &dir.join("sub"),
        "e.toml",
        &timeseries_scenario("run.csv.events.csv"),
    );
    write(&dir.join("sub"), "run.csv.events.csv", &sample_record());
    refused(
        &dir,
        "simulate",
        &["sub/e.toml", "--out", "sub/run.csv"],
        "run.csv.events.csv",
        "run.csv.events.csv",
    );
    #[cfg(unix)]
    {
        use std::os::unix::fs::symlink;
        symlink("sub/rec.csv", dir.join("to_rec.csv")).expect("symlink");
        refused(
            &dir,
            "simulate",
            &[s, "--out", "to_rec.csv"],
            "to_rec.csv",
            "rec.csv",
        );
        std::fs::hard_link(dir.join("sub/rec.csv"), dir.join("hard.csv")).expect("hard link");
        refused(
            &dir,
            "simulate",
            &[s, "--out", "hard.csv"],
            "hard.csv",
            "rec.csv",
        );
    }
    // A path beside them is fine, and the inputs are still as they were.
    let record = std::fs::read(dir.join("sub/rec.csv")).expect("record");
    let (code, err) = ttas(&dir, "simulate", &[s, "--out", "sub/run2.csv", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read(dir.join("sub/rec.csv")).expect("record"),
        record
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn simulate_never_overwrites_the_rao_table() {
    let dir = scratch("rao");
    std::fs::copy(
        manifest().join("../data/raos_barge80.csv"),
        dir.join("raos.csv"),
    )
    .expect("copy the sample table");
    write(
        &dir,
        "s.toml",
        "[simulation]\nduration = 0.2\n[hoist]\nkind = \"constant\"\nlength = 1.2\n\
         [ship]\nkind = \"spectrum\"\ncomponents = 10\nrao = \"raos.csv\"\n\
         [controller]\nkind = \"none\"\n",
    );
    let s = "s.toml";
    for out in ["raos.csv", "./a/b/../../raos.csv"] {
        refused(&dir, "simulate", &[s, "--out", out], out, "raos.csv");
    }
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink("raos.csv", dir.join("l.csv")).expect("symlink");
        refused(
            &dir,
            "simulate",
            &[s, "--out", "l.csv"],
            "l.csv",
            "raos.csv",
        );
        std::fs::hard_link(dir.join("raos.csv"), dir.join("h.csv")).expect("hard link");
        refused(
            &dir,
            "simulate",
            &[s, "--out", "h.csv"],
            "h.csv",
            "raos.csv",
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// The smallest sweep (1 sea state, 2 runs of 2 s).
const SWEEP: &[&str] = &[
    "--hs",
    "1",
    "--tp",
    "8",
    "--heading-deg",
    "90",
    "--components",
    "5",
    "--duration",
    "2",
    "--measure-from",
    "1",
    "--quiet",
];

#[test]
fn operability_merge_never_overwrites_a_shard() {
    let dir = scratch("merge");
    let (code, err) = ttas(
        &dir,
        "operability",
        &[SWEEP, &["--shard", "0/1", "--out", "parts"]].concat(),
    );
    assert_eq!(code, 0, "{err}");
    let shard = dir.join("parts/runs.shard-0-of-1.csv");
    // A shard named as the merged table the merge writes.
    std::fs::create_dir(dir.join("m")).expect("mkdir");
    std::fs::copy(&shard, dir.join("m/runs.csv")).expect("copy");
    fn merge(out: &str) -> Vec<&str> {
        [SWEEP, &["--merge", "m/runs.csv", "--out", out]].concat()
    }
    refused(&dir, "operability", &merge("m"), "m/runs.csv", "m/runs.csv");
    refused(
        &dir,
        "operability",
        &merge("new/../m"),
        "new/../m/runs.csv",
        "m/runs.csv",
    );
    #[cfg(unix)]
    {
        use std::os::unix::fs::symlink;
        // The output folder a link to the shard's folder; the merged table a link or a hard
        // link to the shard.
        symlink("m", dir.join("alias")).expect("symlink");
        refused(
            &dir,
            "operability",
            &merge("alias"),
            "alias/runs.csv",
            "m/runs.csv",
        );
        std::fs::create_dir(dir.join("o")).expect("mkdir");
        symlink("../m/runs.csv", dir.join("o/limits.csv")).expect("symlink");
        refused(
            &dir,
            "operability",
            &merge("o"),
            "o/limits.csv",
            "m/runs.csv",
        );
        std::fs::remove_file(dir.join("o/limits.csv")).expect("rm");
        std::fs::hard_link(dir.join("m/runs.csv"), dir.join("o/operability.svg"))
            .expect("hard link");
        refused(
            &dir,
            "operability",
            &merge("o"),
            "o/operability.svg",
            "m/runs.csv",
        );
    }
    // Another folder is fine.
    let (code, err) = ttas(&dir, "operability", &merge("fresh"));
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read(dir.join("m/runs.csv")).expect("shard"),
        std::fs::read(&shard).expect("shard")
    );
    let _ = std::fs::remove_dir_all(dir);
}
