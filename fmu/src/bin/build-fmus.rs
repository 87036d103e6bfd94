//! Builds `ttas_plant.fmu` and `ttas_controller.fmu` (FMI 2.0 Co-Simulation, linux64): first
//! the shared library `libttas_fmu.so` itself (`cargo build -p ttas-fmu --lib` with this
//! binary's profile and target directory, through the cargo of `$CARGO`: `cargo run` does not
//! build a package's cdylib for its binary), then writes each `modelDescription.xml` from the
//! variable tables of `ttas_fmu::vars`, copies the library as
//! `binaries/linux64/<modelIdentifier>.so`, adds the plant's RAO table as a resource
//! (`resources/raos_barge80.csv`, read when `excitation = 4`) and zips each FMU (stored
//! entries, written with `std`). Beside the FMUs: each `<modelIdentifier>_OspModelDescription.xml`
//! (OSP-IS variable groups, read by libcosim) and `OspSystemStructure.xml` (the pair).
//!
//! ```text
//! cargo run --release -p ttas-fmu --bin build-fmus -- --out target/fmu
//! ```
//!
//! `--lib PATH` packages a library built elsewhere instead (nothing is built); `--no-build`
//! packages the library beside this binary as it is.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use ttas_fmu::vars::{model_description, osp_model_description, Model};
use ttas_fmu::{model_variables, osp_system_structure};

/// The bundled RAO table (the library's sample barge).
const RAO_CSV: &str = include_str!("../../../data/raos_barge80.csv");

fn crc32(data: &[u8]) -> u32 {
    let mut table = [0u32; 256];
    for (i, e) in table.iter_mut().enumerate() {
        let mut c = i as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
        *e = c;
    }
    let mut c = !0u32;
    for &b in data {
        c = table[((c ^ u32::from(b)) & 0xFF) as usize] ^ (c >> 8);
    }
    !c
}

/// A zip archive of stored (uncompressed) entries, with a fixed timestamp (reproducible).
fn zip(entries: &[(String, Vec<u8>)]) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let mut central = Vec::new();
    let (time, date): (u16, u16) = (0, ((2020 - 1980) << 9) | (1 << 5) | 1);
    for (name, data) in entries {
        let size = u32::try_from(data.len()).map_err(|_| format!("{name} is too large"))?;
        let offset = u32::try_from(out.len()).map_err(|_| "archive too large".to_string())?;
        let crc = crc32(data);
        let n = u16::try_from(name.len()).map_err(|_| "name too long".to_string())?;
        let fields = |v: &mut Vec<u8>| {
            v.extend(20u16.to_le_bytes()); // version needed
            v.extend(0u16.to_le_bytes()); // flags
            v.extend(0u16.to_le_bytes()); // stored
            v.extend(time.to_le_bytes());
            v.extend(date.to_le_bytes());
            v.extend(crc.to_le_bytes());
            v.extend(size.to_le_bytes());
            v.extend(size.to_le_bytes());
            v.extend(n.to_le_bytes());
            v.extend(0u16.to_le_bytes()); // extra
        };
        out.extend(0x0403_4b50u32.to_le_bytes());
        fields(&mut out);
        out.extend(name.as_bytes());
        out.extend(data);
        central.extend(0x0201_4b50u32.to_le_bytes());
        central.extend((3u16 << 8 | 20).to_le_bytes()); // made by: Unix
        fields(&mut central);
        central.extend(0u16.to_le_bytes()); // comment
        central.extend(0u16.to_le_bytes()); // disk
        central.extend(0u16.to_le_bytes()); // internal attributes
        let mode: u32 = if name.ends_with(".so") {
            0o100_755
        } else {
            0o100_644
        };
        central.extend((mode << 16).to_le_bytes());
        central.extend(offset.to_le_bytes());
        central.extend(name.as_bytes());
    }
    let cd_offset = u32::try_from(out.len()).map_err(|_| "archive too large".to_string())?;
    let cd_size = u32::try_from(central.len()).map_err(|_| "archive too large".to_string())?;
    let count = u16::try_from(entries.len()).map_err(|_| "too many entries".to_string())?;
    out.extend(central);
    out.extend(0x0605_4b50u32.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    out.extend(count.to_le_bytes());
    out.extend(count.to_le_bytes());
    out.extend(cd_size.to_le_bytes());
    out.extend(cd_offset.to_le_bytes());
    out.extend(0u16.to_le_bytes());
    Ok(out)
}

fn build(model: Model, lib: &[u8], out: &Path) -> Result<PathBuf, String> {
    let vars = model_variables(model);
    let xml = model_description(model, &vars, env!("CARGO_PKG_VERSION"));
    let id = model.identifier();
    let mut entries = vec![
        ("modelDescription.xml".to_string(), xml.into_bytes()),
        (format!("binaries/linux64/{id}.so"), lib.to_vec()),
    ];
    if model == Model::Plant {
        entries.push((
            "resources/raos_barge80.csv".into(),
            RAO_CSV.as_bytes().to_vec(),
        ));
    }
    let path = out.join(format!("{id}.fmu"));
    std::fs::write(&path, zip(&entries)?).map_err(|e| format!("{}: {e}", path.display()))?;
    let osp = out.join(format!("{id}_OspModelDescription.xml"));
    std::fs::write(&osp, osp_model_description(model, &vars))
        .map_err(|e| format!("{}: {e}", osp.display()))?;
    println!("{}", osp.display());
    Ok(path)
}

/// Builds `libttas_fmu.so` into `dir` (this binary's directory, `<target dir>/<profile>`):
/// `$CARGO build -p ttas-fmu --lib` with the same profile and target directory.
fn build_cdylib(dir: &Path) -> Result<(), String> {
    let profile = dir
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or("the executable's directory has no name")?;
    let target_dir = dir
        .parent()
        .ok_or("the executable has no target directory")?;
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let manifest = concat!(env!("CARGO_MANIFEST_DIR"), "/../Cargo.toml");
    let mut cmd = std::process::Command::new(&cargo);
    cmd.args([
        "build",
        "-p",
        "ttas-fmu",
        "--lib",
        "--manifest-path",
        manifest,
    ])
    .arg("--target-dir")
    .arg(target_dir)
    .args([
        "--profile",
        if profile == "debug" { "dev" } else { profile },
    ]);
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {}: {e}", cargo.to_string_lossy()))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!(
            "`{} build -p ttas-fmu --lib` failed ({status})",
            cargo.to_string_lossy()
        ))
    }
}

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let mut out = PathBuf::from("target/fmu");
    let mut lib: Option<PathBuf> = None;
    let mut build_lib = true;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = args.next().ok_or("--out needs a directory")?.into(),
            "--lib" => lib = Some(args.next().ok_or("--lib needs a path")?.into()),
            "--no-build" => build_lib = false,
            "-h" | "--help" => {
                println!("build-fmus [--out DIR] [--lib PATH/libttas_fmu.so | --no-build]");
                return Ok(());
            }
            other => return Err(format!("unknown argument {other:?} (try --help)")),
        }
    }
    let lib = match lib {
        Some(l) => l,
        None => {
            let dir = std::env::current_exe()
                .map_err(|e| e.to_string())?
                .parent()
                .ok_or("no directory of the executable")?
                .to_path_buf();
            if build_lib {
                build_cdylib(&dir)?;
            }
            dir.join("libttas_fmu.so")
        }
    };
    let bytes = std::fs::read(&lib).map_err(|e| format!("cannot read {}: {e}", lib.display()))?;
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    for model in Model::ALL {
        println!("{}", build(model, &bytes, &out)?.display());
    }
    let osp = out.join("OspSystemStructure.xml");
    std::fs::write(&osp, osp_system_structure()).map_err(|e| format!("{}: {e}", osp.display()))?;
    println!("{}", osp.display());
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("build-fmus: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_check_value() {
        // The CRC-32 (IEEE) check value of the ASCII digits 1–9.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn zip_layout() {
        let z = zip(&[("a.txt".into(), b"hello".to_vec())]).unwrap();
        assert_eq!(&z[..4], &[0x50, 0x4b, 0x03, 0x04]);
        // Local header (30 + 5 name + 5 data), central entry (46 + 5), end record (22).
        assert_eq!(z.len(), 40 + 51 + 22);
        assert_eq!(&z[z.len() - 22..z.len() - 18], &[0x50, 0x4b, 0x05, 0x06]);
    }
}
