//! SVG figures of the analyses' results: pole maps, Argand diagrams, time histories and the
//! MIL-F-8785C charts. Each function takes analysis results and returns a complete SVG
//! document as a `String`; nothing here prints or writes files (the CLI does that).
//!
//! Rendering uses `plotters` with its SVG backend only: text is emitted as SVG `<text>`
//! elements in the generic `sans-serif` family, so no font file or system library is needed
//! to build or run. Output is deterministic: the same results give the same bytes.

use plotters::prelude::*;
use plotters::style::RGBColor;
use thiserror::Error;

pub mod modes;
pub mod orbital;
pub mod quality;
pub mod transfer;

pub use modes::{ModelPlot, modes_figure};
pub use quality::flying_qualities_figure;
pub use transfer::{TransferPlot, transfer_figure};

/// Why a figure could not be drawn.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlotError {
    /// The Argand diagram asked for a mode that no model has.
    #[error(
        "--plot-argand {mode}: no model has a mode {mode} (modes are numbered from 1 in each model; see `phugoid modes FILE`)"
    )]
    NoSuchMode {
        /// Mode number asked for.
        mode: usize,
    },
    /// Nothing to draw.
    #[error("nothing to plot: {0}")]
    Empty(String),
    /// A value that cannot be drawn (NaN or infinite).
    #[error("cannot plot {0}: not a finite number")]
    NotFinite(String),
    /// The drawing backend failed (should not happen with an in-memory SVG).
    #[error("SVG rendering failed: {0}")]
    Render(String),
}

/// Converts backend errors into [`PlotError::Render`].
pub(crate) trait Rendered<T> {
    fn rendered(self) -> Result<T, PlotError>;
}

impl<T, E: std::fmt::Display> Rendered<T> for Result<T, E> {
    fn rendered(self) -> Result<T, PlotError> {
        self.map_err(|e| PlotError::Render(e.to_string()))
    }
}

/// Font family of every text element.
pub(crate) const FONT: &str = "sans-serif";
/// Size of panel titles (px).
pub(crate) const TITLE_SIZE: u32 = 18;
/// Size of axis descriptions (px).
pub(crate) const LABEL_SIZE: u32 = 15;
/// Size of tick labels and legends (px).
pub(crate) const TICK_SIZE: u32 = 13;

/// A colour-blind-safe palette (Okabe–Ito), cycled by series index.
pub(crate) const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
    RGBColor(0, 0, 0),
];

/// Colour of series `i`.
pub(crate) fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Range `[lo, hi]` padded by `pad` of its width, widened when degenerate.
pub(crate) fn padded(lo: f64, hi: f64, pad: f64) -> (f64, f64) {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let w = hi - lo;
    if w <= f64::EPSILON * lo.abs().max(hi.abs()).max(1e-300) {
        let d = if lo == 0.0 { 1.0 } else { 0.5 * lo.abs() };
        return (lo - d, hi + d);
    }
    (lo - pad * w, hi + pad * w)
}

/// Checks that every value is finite, naming the quantity otherwise.
pub(crate) fn check_finite<'a>(
    what: &str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), PlotError> {
    if values.into_iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(PlotError::NotFinite(what.to_string()))
    }
}

/// Legend box style shared by every chart.
pub(crate) fn draw_legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, TICK_SIZE))
        .draw()
        .rendered()
}
