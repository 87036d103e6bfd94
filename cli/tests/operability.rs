//! Runs `ttas operability` on tiny sweeps: byte-identical outputs whatever the thread count,
//! shards that merge into the unsharded outputs byte for byte, merge refusing incomplete or
//! mismatched shards, and the limiting-Hs logic checked on a hand-made run table.

mod common;

use std::path::{Path, PathBuf};

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    common::scratch(&format!("operability_{name}"))
}

/// The tiny sweep: 2 Hs × 1 Tp × 2 headings × 1 hoist length, 2 laws = 8 runs of 6 s with 20
/// harmonics (well under a second in release).
const TINY: &[&str] = &[
    "--hs",
    "1,3",
    "--tp",
    "8",
    "--heading-deg",
    "90,180",
    "--hoist",
    "1.2",
    "--components",
    "20",
    "--duration",
    "6",
    "--measure-from",
    "2",
    "--quiet",
];

fn run(args: &[&str], out: &Path, threads: Option<&str>) -> (i32, String, String) {
    let mut cmd = common::ttas("operability");
    cmd.args(args).arg("--out").arg(out);
    if let Some(n) = threads {
        cmd.env("RAYON_NUM_THREADS", n);
    }
    let o = cmd.output().expect("spawn ttas");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

const OUTPUTS: [&str; 4] = [
    "runs.csv",
    "limits.csv",
    "limits_heading.csv",
    "operability.svg",
];

#[test]
fn identical_bytes_whatever_the_thread_count() {
    let (a, b) = (scratch("t1"), scratch("t2"));
    for (dir, n) in [(&a, "1"), (&b, "2")] {
        let (code, out, err) = run(TINY, dir, Some(n));
        assert_eq!(code, 0, "{out}{err}");
        assert!(out.contains(&format!("on {n} thread(s)")), "{out}");
    }
    for f in OUTPUTS {
        assert_eq!(read(&a.join(f)), read(&b.join(f)), "{f} differs");
    }
    // The run table is complete and sane: 8 runs in index order, all finished.
    let text = String::from_utf8(read(&a.join("runs.csv"))).expect("utf-8");
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 8);
    for (i, r) in rows.iter().enumerate() {
        let f: Vec<&str> = r.split(',').collect();
        assert_eq!(f[0], i.to_string());
        assert_eq!(f[8], "finished", "{r}");
        assert_eq!(f[7], if i % 2 == 0 { "none" } else { "tracking" });
    }
    // With and without control see the same waves (same seed column).
    for pair in rows.chunks(2) {
        assert_eq!(pair[0].split(',').nth(6), pair[1].split(',').nth(6));
    }
    let _ = (std::fs::remove_dir_all(a), std::fs::remove_dir_all(b));
}

#[test]
fn shards_merge_into_the_unsharded_run() {
    let whole = scratch("whole");
    let (code, out, err) = run(TINY, &whole, None);
    assert_eq!(code, 0, "{out}{err}");
    // 3 shards of 8 runs (3 + 3 + 2): uneven slices, all in one folder as a job array would.
    let parts = scratch("parts");
    let mut files = Vec::new();
    for k in 0..3 {
        let shard = format!("{k}/3");
        let mut args = TINY.to_vec();
        args.extend(["--shard", &shard]);
        let (code, out, err) = run(&args, &parts, None);
        assert_eq!(code, 0, "{out}{err}");
        files.push(parts.join(format!("runs.shard-{k}-of-3.csv")));
    }
    assert!(
        !parts.join("runs.csv").exists(),
        "a shard must not write the merged table"
    );
    let merged = scratch("merged");
    // Shards given out of order: the merge sorts by run index.
    let names: Vec<String> = [2, 0, 1]
        .iter()
        .map(|&i| files[i].display().to_string())
        .collect();
    let mut args = vec!["--merge"];
    args.extend(names.iter().map(String::as_str));
    args.extend(TINY);
    let (code, out, err) = run(&args, &merged, None);
    assert_eq!(code, 0, "{out}{err}");
    for f in OUTPUTS {
        assert_eq!(read(&whole.join(f)), read(&merged.join(f)), "{f} differs");
    }

    // A missing shard, a duplicated shard, or shards of another sweep are refused.
    let bad = scratch("bad");
    let two: Vec<&str> = names[..2].iter().map(String::as_str).collect();
    for (files, tail, what) in [
        (two.clone(), TINY.to_vec(), "missing"),
        ([two.clone(), vec![two[0]]].concat(), TINY.to_vec(), "twice"),
        (
            names.iter().map(String::as_str).collect(),
            [TINY, &["--base-seed", "7"]].concat(),
            "another sweep",
        ),
    ] {
        let mut args = vec!["--merge"];
        args.extend(files);
        args.extend(tail);
        let (code, out, err) = run(&args, &bad, None);
        assert_eq!(code, 2, "{what}: {out}{err}");
        assert!(err.contains(what), "{what}: {err}");
    }
    for d in [whole, parts, merged, bad] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// The limit logic on a hand-made table (through `--merge`, which recomputes every output from
/// the rows): the limit is the largest Hs below which *every* Hs passes, so a failure at a small
/// Hs caps it even when a larger Hs passes again.
#[test]
fn limiting_hs_from_a_hand_made_table() {
    let dir = scratch("limits");
    // Sweep: Hs 1,2,3 × Tp 8 × heading 90, two laws → runs 0..6 (Hs slowest, law fastest).
    let sweep = [
        "--hs",
        "1,2,3",
        "--tp",
        "8",
        "--heading-deg",
        "90",
        "--components",
        "20",
        "--duration",
        "6",
        "--measure-from",
        "2",
        "--quiet",
    ];
    // First get the exact key columns (seeds) from a real shard of the same sweep.
    let (code, out, err) = run(&[&sweep[..], &["--shard", "0/1"]].concat(), &dir, None);
    assert_eq!(code, 0, "{out}{err}");
    let real = String::from_utf8(read(&dir.join("runs.shard-0-of-1.csv"))).expect("utf-8");
    let mut lines = real.lines();
    let options = lines.next().expect("options line");
    assert!(
        options.starts_with("# ttas operability sweep:"),
        "{options}"
    );
    let header = lines.next().expect("header");
    // Operable pattern: without control pass, fail, pass (limit 1 m); with control all pass
    // (limit >= 3 m, all_pass = 1).
    let pattern = [1, 1, 0, 1, 1, 1];
    let mut table = format!("{options}\n{header}\n");
    for (row, ok) in lines.zip(pattern) {
        let mut f: Vec<String> = row.split(',').map(String::from).collect();
        let n = f.len();
        f[n - 2] = ok.to_string();
        table.push_str(&f.join(","));
        table.push('\n');
    }
    let hand = dir.join("hand.csv");
    std::fs::write(&hand, table).expect("write");
    let hand = hand.display().to_string();
    let (code, out, err) = run(
        &[&["--merge", hand.as_str()], &sweep[..]].concat(),
        &dir,
        None,
    );
    assert_eq!(code, 0, "{out}{err}");
    let limits = String::from_utf8(read(&dir.join("limits.csv"))).expect("utf-8");
    assert_eq!(
        limits,
        "heading_deg,tp_s,hoist_m,control,limit_hs_m,all_pass\n\
         90,8,1.2,none,1,0\n\
         90,8,1.2,tracking,3,1\n"
    );
    let by_heading = String::from_utf8(read(&dir.join("limits_heading.csv"))).expect("utf-8");
    assert!(by_heading.contains("90,1.2,none,1,0,8\n"), "{by_heading}");
    assert!(
        out.contains("Hs 1 m (Tp 8 s)") && out.contains("Hs >=3 m (Tp 8 s)"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn help_and_usage_errors() {
    let dir = scratch("help");
    let (code, out, _) = run(&["--help"], &dir, None);
    assert_eq!(code, 0);
    assert!(
        out.contains("--shard <K/N>") && out.contains("--merge"),
        "{out}"
    );
    for (bad, named) in [
        (&["--shard", "2/2"][..], "--shard"),
        (&["--hs", "3:1:0.5"], "--hs"),
        (&["--frobnicate", "1"], "--frobnicate"),
        (&["--seeds", "0"], "--seeds"),
        (
            &["--duration", "6", "--measure-from", "6"],
            "--measure-from",
        ),
        (&["--shard", "0/2", "--merge", "a.csv"], "--merge"),
    ] {
        let (code, _, err) = run(bad, &dir, None);
        assert_eq!(code, 2, "{bad:?}: {err}");
        assert!(err.contains(named), "{bad:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// `--sea tabulated` (the default) against `--sea direct` on the small sweep: the same stops,
/// slack and operable flags; the swing measures to the table's accuracy (its error moves θ, ψ
/// by ~1e-9 rad over these runs; 1e-6° leaves room for runs that saturate, where the bounds
/// amplify it, and is far below any threshold a sweep uses).
#[test]
fn tabulated_sea_matches_the_direct_sum() {
    let dir = scratch("sea");
    let (mut rows, mut fields) = (Vec::new(), Vec::new());
    for sea in ["direct", "tabulated"] {
        let out = dir.join(sea);
        let (code, o, e) = run(&[TINY, &["--sea", sea]].concat(), &out, None);
        assert_eq!(code, 0, "{o}{e}");
        let text = String::from_utf8(read(&out.join("runs.csv"))).unwrap();
        let header: Vec<String> = text
            .lines()
            .next()
            .unwrap()
            .split(',')
            .map(String::from)
            .collect();
        fields = header;
        rows.push(
            text.lines()
                .skip(1)
                .map(|l| l.split(',').map(String::from).collect::<Vec<_>>())
                .collect::<Vec<_>>(),
        );
    }
    let col = |name: &str| fields.iter().position(|f| f == name).unwrap();
    let mut differs = false;
    for (d, t) in rows[0].iter().zip(&rows[1]) {
        for name in ["stop", "slack", "operable"] {
            assert_eq!(d[col(name)], t[col(name)], "{name}: {d:?} vs {t:?}");
        }
        for name in ["max_theta_deg", "max_psi_deg"] {
            let (x, y): (f64, f64) = (d[col(name)].parse().unwrap(), t[col(name)].parse().unwrap());
            assert!((x - y).abs() < 1e-6, "{name}: {x} vs {y}");
            differs |= x != y;
        }
    }
    assert!(differs, "the tabulated runs use the table");
    let _ = std::fs::remove_dir_all(&dir);
}
