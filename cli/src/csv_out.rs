//! CSV output through the `csv` crate. Every value is formatted by the caller (each column keeps
//! the `format!` it always had, so files stay byte for byte what they were) and written as a
//! record of strings; the csv crate adds the separators, quoting where a field needs it, and
//! `\n` line ends.

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::error::CliError;

/// A CSV file being written.
#[derive(Debug)]
pub struct CsvOut {
    writer: csv::Writer<File>,
    path: PathBuf,
}

impl CsvOut {
    /// Creates `path` (its folder must exist) and writes the header, given as `a,b,c`.
    /// Refuses (exit 2) a path that is a file this run read ([`crate::output_guard`]).
    pub fn create(path: &Path, header: &str) -> Result<Self, CliError> {
        crate::output_guard::check(path, "output")?;
        let file = File::create(path).map_err(CliError::io(path))?;
        let mut out = Self {
            writer: csv::WriterBuilder::new().from_writer(file),
            path: path.to_path_buf(),
        };
        out.record(header.split(','))?;
        Ok(out)
    }

    /// Writes one record.
    pub fn record<I>(&mut self, fields: I) -> Result<(), CliError>
    where
        I: IntoIterator,
        I::Item: AsRef<[u8]>,
    {
        self.writer
            .write_record(fields)
            .map_err(|source| CliError::Csv {
                path: self.path.display().to_string(),
                source,
            })
    }

    /// Flushes and closes the file.
    pub fn finish(mut self) -> Result<(), CliError> {
        self.writer.flush().map_err(CliError::io(&self.path))
    }
}

/// Writes a whole table: the header `a,b,c` and the records.
pub fn write_table<R>(path: &Path, header: &str, rows: R) -> Result<(), CliError>
where
    R: IntoIterator,
    R::Item: IntoIterator,
    <R::Item as IntoIterator>::Item: AsRef<[u8]>,
{
    let mut out = CsvOut::create(path, header)?;
    for r in rows {
        out.record(r)?;
    }
    out.finish()
}

/// Shortest round-trip text of `x`; scientific notation for very small or large magnitudes
/// (`1.857e-6` rather than `0.000001857`).
pub fn num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e16).contains(&a) || !a.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
