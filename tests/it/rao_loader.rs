//! The RAO loader's messages: a byte-order mark, unknown or repeated header columns, headings
//! equal modulo 360°, an unreadable file and the three line endings, each with the example
//! input that used to give a misleading message and a property over its class.

use proptest::prelude::*;
use ttas::waves::{Dof, RaoFormat, RaoTable, WaveError, RAO_COLUMNS};

const HEADER: &str = "omega_rad_s,heading_deg,dof,amplitude,amplitude_unit,phase_rad";

/// A complete two-frequency table at the given headings, one row per line, `\n`-ended.
fn table(header: &str, headings: &[f64]) -> String {
    let mut s = format!("{header}\n");
    for h in headings {
        for w in [0.5, 0.6] {
            for d in Dof::ALL {
                let unit = if d.is_rotation() { "deg/m" } else { "m/m" };
                s.push_str(&format!("{w},{h},{},1.5,{unit},0.25\n", d.name()));
            }
        }
    }
    s
}

fn format() -> RaoFormat<'static> {
    RaoFormat {
        damping_case: None,
        ..RaoFormat::sample()
    }
}

fn load(text: &str) -> Result<RaoTable<f64>, WaveError> {
    RaoTable::from_csv_str(text, &format())
}

#[test]
fn byte_order_mark_is_not_part_of_the_header() {
    // Used to give "missing column `omega_rad_s`".
    let plain = table(HEADER, &[0.0, 90.0]);
    let with_bom = format!("\u{feff}{plain}");
    assert_eq!(load(&with_bom).unwrap(), load(&plain).unwrap());
    // The shipped table, as a Windows editor would save it.
    let sample = include_str!("../../data/raos_barge80.csv");
    let t = RaoTable::<f64>::from_csv_str(&format!("\u{feff}{sample}"), &RaoFormat::sample());
    assert_eq!(t.unwrap(), RaoTable::sample_barge().unwrap());
}

#[test]
fn unknown_and_repeated_columns_are_refused() {
    // A misnamed unit column used to be ignored (rotations then read in deg/m by default).
    let misnamed = table(
        "omega_rad_s,heading_deg,dof,amplitude,amp_unit,phase_rad",
        &[90.0],
    );
    assert_eq!(
        load(&misnamed).unwrap_err(),
        WaveError::BadColumn {
            line: 1,
            position: 5
        }
    );
    let repeated = table(&format!("{HEADER},dof"), &[90.0]);
    assert_eq!(
        load(&repeated).unwrap_err(),
        WaveError::BadColumn {
            line: 1,
            position: 7
        }
    );
    let both = table(&format!("{HEADER},phase_deg"), &[90.0]);
    assert!(matches!(
        load(&both).unwrap_err(),
        WaveError::BadColumn { position: 7, .. }
    ));
    // after a comment line the header is line 2
    let commented = format!("# barge\n{misnamed}");
    assert_eq!(
        load(&commented).unwrap_err(),
        WaveError::BadColumn {
            line: 2,
            position: 5
        }
    );
    let msg = load(&misnamed).unwrap_err().to_string();
    assert!(msg.contains("header column 5"), "{msg}");
}

#[test]
fn heading_360_is_the_same_direction_as_0() {
    // Used to be reported as a frequency ordering error on the 360° block.
    let t = table(HEADER, &[0.0, 90.0, 360.0]);
    let e = load(&t).unwrap_err();
    assert_eq!(
        e,
        WaveError::SameHeading {
            line: 26,
            heading_deg: 360.0,
            other_deg: 0.0,
            other_line: 2,
        }
    );
    assert!(e
        .to_string()
        .contains("heading 360 deg is the same direction as heading 0 deg"));
    // −0 and 0 are one heading, not two
    let signed_zero = table(HEADER, &[0.0, 90.0]).replacen(",0,surge", ",-0,surge", 1);
    assert!(load(&signed_zero).is_ok());
}

#[test]
fn unreadable_file_names_the_file() {
    let path = std::path::Path::new("/nonexistent/dir/barge_raos.csv");
    let e = RaoTable::<f64>::from_csv_file(path, &format()).unwrap_err();
    assert_eq!(e.path, path);
    assert!(matches!(e.error, WaveError::Unreadable { .. }));
    assert!(
        e.to_string().contains("/nonexistent/dir/barge_raos.csv"),
        "{e}"
    );
    // a content error of a readable file names the file and the line
    let dir = std::env::temp_dir().join(format!("ttas-rao-loader-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.csv");
    std::fs::write(&file, table(HEADER, &[0.0, 360.0])).unwrap();
    let e = RaoTable::<f64>::from_csv_file(&file, &format()).unwrap_err();
    assert!(matches!(e.error, WaveError::SameHeading { .. }));
    assert!(
        e.to_string().contains("bad.csv") && e.to_string().contains("line 14"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn carriage_return_line_endings() {
    // Used to give "no usable data" (the whole file one header line).
    let plain = table(HEADER, &[0.0, 90.0]);
    let cr = plain.replace('\n', "\r");
    assert_eq!(load(&cr).unwrap(), load(&plain).unwrap());
    let crlf = plain.replace('\n', "\r\n");
    assert_eq!(load(&crlf).unwrap(), load(&plain).unwrap());
    // line numbers count each ending once: the bad number on line 3 of a CR file
    let bad = cr.replacen("0.5,0,sway,1.5", "0.5,0,sway,x", 1);
    assert_eq!(
        load(&bad).unwrap_err(),
        WaveError::BadNumber {
            line: 3,
            column: "amplitude"
        }
    );
}

/// One of `\n`, `\r\n`, `\r`.
fn ending() -> impl Strategy<Value = &'static str> {
    prop_oneof![Just("\n"), Just("\r\n"), Just("\r")]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any mix of line endings, an optional byte-order mark, blank and comment lines: the same
    /// table as the plain `\n` text, and an error on the same line number.
    #[test]
    fn line_endings_and_bom_do_not_matter(
        endings in proptest::collection::vec(ending(), 30),
        bom in any::<bool>(),
        bad_row in 0usize..24,
    ) {
        let plain = table(HEADER, &[45.0, 135.0]);
        let lines: Vec<&str> = plain.lines().collect();
        let mut mixed = String::from(if bom { "\u{feff}" } else { "" });
        mixed.push_str("# comment");
        mixed.push_str(endings[0]);
        for (i, l) in lines.iter().enumerate() {
            mixed.push_str(l);
            mixed.push_str(endings[(i + 1) % endings.len()]);
        }
        prop_assert_eq!(load(&mixed).unwrap(), load(&plain).unwrap());
        // Break row `bad_row` (file line bad_row + 3: comment, header, then rows).
        let broken_line = lines[bad_row + 1].replacen("1.5", "NaNx", 1);
        let broken = mixed.replacen(lines[bad_row + 1], &broken_line, 1);
        prop_assert_eq!(
            load(&broken).unwrap_err(),
            WaveError::BadNumber { line: bad_row + 3, column: "amplitude" }
        );
    }

    /// A heading and the same heading plus a non-zero multiple of 360° are refused as one
    /// direction given twice, whatever the heading.
    #[test]
    fn headings_equal_modulo_360_are_refused(h in 0.0f64..360.0, k in -3i32..3) {
        prop_assume!(k != 0);
        let other = h + 360.0 * f64::from(k);
        prop_assume!((other.rem_euclid(360.0) - h).abs() == 0.0);
        let e = load(&table(HEADER, &[h, other])).unwrap_err();
        let same_heading = matches!(e, WaveError::SameHeading { line: 14, other_line: 2, .. });
        prop_assert!(same_heading, "{e:?}");
    }

    /// Any header name outside the known columns is refused at its position.
    #[test]
    fn unknown_names_are_refused(name in "[a-z_]{1,12}", at in 0usize..7) {
        prop_assume!(!RAO_COLUMNS.iter().any(|c| c.eq_ignore_ascii_case(&name)));
        let mut names: Vec<&str> = HEADER.split(',').collect();
        names.insert(at, &name);
        let text = table(&names.join(","), &[90.0]);
        prop_assert_eq!(load(&text).unwrap_err(), WaveError::BadColumn { line: 1, position: at + 1 });
    }
}
