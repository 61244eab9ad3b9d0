//! The figure of `phugoid equivalent-system --plot`: for each fitted response, the
//! high-order and the equivalent system's Bode magnitude and phase overlaid, the band
//! between them (the mismatch) shaded.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::modes::tick;
use super::{
    FONT, LABEL_SIZE, PlotError, Rendered, TICK_SIZE, TITLE_SIZE, check_finite, draw_legend, padded,
};

/// One response to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Overlay {
    /// `q/elevator`, `nz/elevator`.
    pub label: String,
    /// Frequencies (rad/s).
    pub freq: Vec<f64>,
    /// High-order magnitude (dB).
    pub high_db: Vec<f64>,
    /// High-order phase (deg).
    pub high_deg: Vec<f64>,
    /// Equivalent system's magnitude (dB).
    pub fit_db: Vec<f64>,
    /// Equivalent system's phase (deg).
    pub fit_deg: Vec<f64>,
    /// Its mismatch.
    pub mismatch: f64,
}

const COLUMN_W: u32 = 640;
const PANEL_H: u32 = 340;

/// Magnitude over phase, one column per response.
pub fn equivalent_figure(title: &str, overlays: &[Overlay]) -> Result<String, PlotError> {
    if overlays.is_empty() {
        return Err(PlotError::Empty("no fitted response".into()));
    }
    for o in overlays {
        check_finite(
            &format!("the responses of {}", o.label),
            o.freq
                .iter()
                .chain(&o.high_db)
                .chain(&o.high_deg)
                .chain(&o.fit_db)
                .chain(&o.fit_deg),
        )?;
    }
    let mut svg = String::new();
    {
        let size = (COLUMN_W * overlays.len() as u32, 2 * PANEL_H + 40);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).rendered()?;
        let root = root.titled(title, (FONT, TITLE_SIZE)).rendered()?;
        let columns = root.split_evenly((1, overlays.len()));
        for (o, column) in overlays.iter().zip(&columns) {
            let (mag, phase) = column.split_vertically(PANEL_H);
            panel(&mag, o, true)?;
            panel(&phase, o, false)?;
        }
        root.present().rendered()?;
    }
    Ok(svg)
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    o: &Overlay,
    magnitude: bool,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (high, fit) = if magnitude {
        (&o.high_db, &o.fit_db)
    } else {
        (&o.high_deg, &o.fit_deg)
    };
    let (w0, w1) = (o.freq[0], o.freq[o.freq.len() - 1]);
    let lo = high
        .iter()
        .chain(fit)
        .copied()
        .fold(f64::INFINITY, f64::min);
    let hi = high
        .iter()
        .chain(fit)
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let step = if magnitude { 10.0 } else { 45.0 };
    let (a, b) = padded(lo, hi, 0.08);
    let (y0, y1) = (step * (a / step).floor(), step * (b / step).ceil());
    let title = if magnitude {
        format!("{}: magnitude (mismatch {:.3})", o.label, o.mismatch)
    } else {
        format!("{}: phase", o.label)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, TITLE_SIZE - 2))
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(70)
        .build_cartesian_2d((w0..w1).log_scale(), y0..y1)
        .rendered()?;
    chart
        .configure_mesh()
        .x_desc("frequency ω (rad/s)")
        .y_desc(if magnitude {
            "magnitude (dB)"
        } else {
            "phase (deg)"
        })
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .bold_line_style(BLACK.mix(0.15))
        .light_line_style(BLACK.mix(0.05))
        .draw()
        .rendered()?;
    let band: Vec<(f64, f64)> = o
        .freq
        .iter()
        .zip(high)
        .map(|(&w, &y)| (w, y))
        .chain(o.freq.iter().zip(fit).rev().map(|(&w, &y)| (w, y)))
        .collect();
    let shade = RGBColor(230, 120, 30);
    chart
        .draw_series(std::iter::once(Polygon::new(
            band,
            shade.mix(0.25).filled(),
        )))
        .rendered()?
        .label("mismatch (difference)")
        .legend(move |(x, y)| {
            Rectangle::new([(x - 8, y - 5), (x + 8, y + 5)], shade.mix(0.25).filled())
        });
    let pts =
        |ys: &[f64]| -> Vec<(f64, f64)> { o.freq.iter().zip(ys).map(|(&w, &y)| (w, y)).collect() };
    chart
        .draw_series(LineSeries::new(pts(high), BLACK.stroke_width(2)))
        .rendered()?
        .label("high-order model")
        .legend(|(x, y)| PathElement::new(vec![(x - 8, y), (x + 8, y)], BLACK.stroke_width(2)));
    let blue = RGBColor(31, 119, 180);
    chart
        .draw_series(LineSeries::new(pts(fit), blue.stroke_width(2)))
        .rendered()?
        .label("equivalent system (○ fit frequencies)")
        .legend(move |(x, y)| PathElement::new(vec![(x - 8, y), (x + 8, y)], blue.stroke_width(2)));
    chart
        .draw_series(
            pts(fit)
                .into_iter()
                .map(|p| Circle::new(p, 2, blue.stroke_width(1))),
        )
        .rendered()?;
    draw_legend(&mut chart, SeriesLabelPosition::LowerLeft)
}
