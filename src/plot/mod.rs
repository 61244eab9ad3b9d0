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

pub mod equivalent;
pub mod modes;
pub mod orbital;
pub mod quality;
pub mod root_locus;
pub mod simulate;
pub mod transfer;

pub use equivalent::{Overlay, equivalent_figure};
pub use modes::{ModelPlot, modes_figure};
pub use quality::flying_qualities_figure;
pub use root_locus::root_locus_figure;
pub use transfer::{TransferPlot, transfer_figure};

/// Why a figure could not be drawn.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlotError {
    /// The Argand diagram asked for a mode that no model has.
    #[error(
        "no model has a mode {mode} (modes are numbered from 1 in each model; see `phugoid modes FILE`)"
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

impl crate::error::Classify for PlotError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        match self {
            PlotError::NoSuchMode { .. } => ErrorKind::Input,
            _ => ErrorKind::Analysis,
        }
    }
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

/// Axis ranges of a complex-plane chart showing `points` (re, im): the real range padded,
/// the imaginary range symmetric about the real axis with head-room above the highest point
/// for a legend of `legend_px` pixels in a plot area about `plot_px` high.
pub(crate) fn plane_ranges(
    points: impl Iterator<Item = (f64, f64)> + Clone,
    legend_px: usize,
    plot_px: f64,
) -> ((f64, f64), f64) {
    let (mut x0, mut x1) = points
        .clone()
        .fold((0.0f64, 0.0f64), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
    if x1 - x0 <= 0.0 {
        (x0, x1) = (-1.0, 1.0);
    }
    let (x0, x1) = padded(x0, x1, 0.12);
    let ymax = points.fold(0.0f64, |m, p| m.max(p.1.abs()));
    let legend = (legend_px as f64 / plot_px).min(0.4);
    let ymax = if ymax > 0.0 {
        ymax / (2.0 * (0.47 - legend))
    } else {
        0.5 * (x1 - x0)
    };
    ((x0, x1), ymax)
}

/// A complex-plane chart (pole maps, pole–zero maps): caption, labelled axes with the
/// model's time unit, grid, and the real and imaginary axes drawn.
pub(crate) fn complex_plane<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    caption: String,
    (x0, x1): (f64, f64),
    ymax: f64,
    (x_desc, y_desc): (String, String),
) -> Result<
    ChartContext<
        'a,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    PlotError,
>
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(area)
        .caption(caption, (FONT, TITLE_SIZE))
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, -ymax..ymax)
        .rendered()?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .x_label_formatter(&|v| modes::tick(*v))
        .y_label_formatter(&|v| modes::tick(*v))
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .draw()
        .rendered()?;
    let axis = BLACK.mix(0.5);
    chart
        .draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], axis))
        .rendered()?;
    chart
        .draw_series(LineSeries::new([(0.0, -ymax), (0.0, ymax)], axis))
        .rendered()?;
    Ok(chart)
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
