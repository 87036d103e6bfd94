//! What the figures of the subcommands share: the error boundary to [`CliError`], a linear
//! colour ramp and the thinning of long series (the SVGs stay small).

use std::path::Path;

use plotters::style::RGBColor;

use crate::error::CliError;

/// What a drawing function returns (plotters' errors are generic over the backend).
pub type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Draws the figure at `path` with `draw`, mapping its error to [`CliError::Plot`]; refuses
/// (exit 2) a path that is a file this run read ([`crate::output_guard`]).
pub fn figure(path: &Path, draw: impl FnOnce(&Path) -> DrawResult) -> Result<(), CliError> {
    crate::output_guard::check(path, "output")?;
    draw(path).map_err(|e| CliError::Plot {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

/// The colour at `x` ∈ [0, 1] on the straight ramp `from` → `to` (clamped, rounded).
pub fn ramp(from: (f64, f64, f64), to: (f64, f64, f64), x: f64) -> RGBColor {
    let x = x.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * x).round() as u8;
    RGBColor(lerp(from.0, to.0), lerp(from.1, to.1), lerp(from.2, to.2))
}

/// Every `stride`-th item, so a line has at most `max` points.
pub fn thin<T: Copy>(rows: &[T], max: usize) -> impl Iterator<Item = T> + '_ {
    let stride = rows.len().div_ceil(max.max(1)).max(1);
    rows.iter().step_by(stride).copied()
}
