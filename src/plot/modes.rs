//! Figures of [`crate::modes`] results: the pole map of each model, the Argand diagram of a
//! mode's eigenvector (Durham fig. 10.1) and initial-condition time histories (eq. 9.8;
//! Durham figs. 10.2, 10.3, 10.5).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::RGBColor;

use super::{
    FONT, LABEL_SIZE, PlotError, Rendered, TICK_SIZE, TITLE_SIZE, check_finite, color, draw_legend,
    padded,
};
use crate::modes::{self, ModalAnalysis, Scaling};
use crate::state_space::TimeResponse;

/// One model's results to draw.
#[derive(Debug, Clone, Copy)]
pub struct ModelPlot<'a> {
    /// Its modal analysis (poles, eigenvectors, modes).
    pub analysis: &'a ModalAnalysis,
    /// Its initial-condition response, when one was computed.
    pub response: Option<&'a TimeResponse>,
}

/// Width of one model's column (px).
const COLUMN_W: u32 = 600;
/// Height of a pole map or Argand panel (px).
const PANEL_H: u32 = 460;
/// Height of one state's time-history panel (px).
const TRACE_H: u32 = 190;

/// Tick label: up to 4 significant figures, exponent form for very small or large values.
pub(crate) fn tick(v: f64) -> String {
    let a = v.abs();
    if a < 1e-12 {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.1e}")
    } else {
        let digits = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// λ as text, e.g. `-1.169 ± 3.059j` or `-0.0133`.
fn root_text(re: f64, im: f64) -> String {
    if im.abs() > 0.0 {
        format!("{} ± {}j", tick(re), tick(im.abs()))
    } else {
        tick(re)
    }
}

/// The figure of `phugoid modes --plot`: one column per model with its pole map, then (when
/// `argand` is a mode number) the Argand diagram of that mode's eigenvector in every model
/// that has it, then each state's initial-condition response where one was computed.
/// `scaling` scales the eigenvector states as in Durham §10.1.3.
pub fn modes_figure(
    models: &[ModelPlot<'_>],
    argand: Option<usize>,
    scaling: Option<&Scaling>,
) -> Result<String, PlotError> {
    if models.is_empty() {
        return Err(PlotError::Empty("no linear model".to_string()));
    }
    for m in models {
        check_finite(
            &format!("the eigenvalues of the {} model", m.analysis.model),
            m.analysis.eigenvalues.iter().flat_map(|r| [&r.re, &r.im]),
        )?;
        if let Some(r) = m.response {
            check_finite(
                &format!("the response of the {} model", r.model),
                r.numbers(),
            )?;
        }
    }
    if let Some(n) = argand
        && !models
            .iter()
            .any(|m| m.analysis.modes.iter().any(|md| md.number == n))
    {
        return Err(PlotError::NoSuchMode { mode: n });
    }
    let cols = models.len();
    let traces = models
        .iter()
        .filter_map(|m| m.response.map(|r| r.states.len()))
        .max()
        .unwrap_or(0);
    let argand_h = if argand.is_some() { PANEL_H } else { 0 };
    let zooms: Vec<Option<f64>> = models.iter().map(|m| zoom_radius(m.analysis)).collect();
    let zoom_h = if zooms.iter().any(Option::is_some) {
        PANEL_H
    } else {
        0
    };
    let width = COLUMN_W * cols as u32;
    let height = PANEL_H + zoom_h + argand_h + TRACE_H * traces as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).rendered()?;
        let columns = root.split_evenly((1, cols));
        for ((m, column), zoom) in models.iter().zip(&columns).zip(&zooms) {
            let (poles, rest) = column.split_vertically(PANEL_H);
            pole_map(&poles, m.analysis, None)?;
            let (zoom_area, rest) = rest.split_vertically(zoom_h);
            if zoom.is_some() {
                pole_map(&zoom_area, m.analysis, *zoom)?;
            }
            let (argand_area, responses) = rest.split_vertically(argand_h);
            if let Some(n) = argand {
                match m.analysis.modes.iter().find(|md| md.number == n) {
                    Some(mode) => argand_diagram(&argand_area, m.analysis, mode, scaling)?,
                    None => absent(
                        &argand_area,
                        &format!("{} model: no mode {n}", m.analysis.model),
                    )?,
                }
            }
            if let Some(r) = m.response {
                response_traces(&responses, r)?;
            }
        }
        root.present().rendered()?;
    }
    Ok(svg)
}

/// A panel that only says why it is empty.
fn absent<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, why: &str) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        why.to_string(),
        (w as i32 / 6, h as i32 / 2),
        (FONT, LABEL_SIZE),
    ))
    .rendered()
}

/// Ratio of the largest |λ| to a slow mode's above which the pole map gets a zoomed panel.
const ZOOM_RATIO: f64 = 20.0;

/// The radius of the zoomed pole map: the largest |λ| among the non-zero roots more than
/// [`ZOOM_RATIO`] times slower than the fastest, if any.
fn zoom_radius(a: &ModalAnalysis) -> Option<f64> {
    let mags: Vec<f64> = a.eigenvalues.iter().map(|r| r.re.hypot(r.im)).collect();
    let big = mags.iter().copied().fold(0.0f64, f64::max);
    let r = mags
        .iter()
        .copied()
        .filter(|&m| m > 0.0 && m * ZOOM_RATIO < big)
        .fold(0.0f64, f64::max);
    (r > 0.0).then_some(r)
}

/// Pole map: every eigenvalue in the complex plane, one legend entry per mode; with `zoom`,
/// only the modes within that radius of the origin.
fn pole_map<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: &ModalAnalysis,
    zoom: Option<f64>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let inside = |r: &crate::modes::Root| zoom.is_none_or(|z| r.re.hypot(r.im) <= z * (1.0 + 1e-9));
    let shown: Vec<&modes::Mode> = a.modes.iter().filter(|m| inside(&m.eigenvalue)).collect();
    let roots: Vec<&crate::modes::Root> = shown
        .iter()
        .flat_map(|m| m.roots.iter().filter_map(|&k| a.eigenvalues.get(k)))
        .collect();
    // Head-room above the highest pole for the legend: about 20 px per mode in a plot area
    // of about 360 px.
    let (x, ymax) = super::plane_ranges(
        roots.iter().map(|r| (r.re, r.im)),
        20 * shown.len() + 36,
        360.0,
    );
    let unit = &a.time_unit;
    let caption = match zoom {
        None => format!("{} model: poles (eigenvalues)", a.model),
        Some(_) => format!("{} model: slow poles (zoom near the origin)", a.model),
    };
    let mut chart = super::complex_plane(
        area,
        caption,
        x,
        ymax,
        (
            format!("real part σ (1/{unit})"),
            format!("imaginary part ω_d (rad/{unit})"),
        ),
    )?;
    for (i, mode) in a.modes.iter().enumerate() {
        if !inside(&mode.eigenvalue) {
            continue;
        }
        let c = color(i);
        let pts: Vec<(f64, f64)> = mode
            .roots
            .iter()
            .filter_map(|&k| a.eigenvalues.get(k))
            .map(|r| (r.re, r.im))
            .collect();
        let label = format!(
            "{} {}: λ = {}",
            mode.number,
            mode.name(),
            root_text(mode.eigenvalue.re, mode.eigenvalue.im)
        );
        chart
            .draw_series(
                pts.iter()
                    .map(|&p| Cross::new(p, 7, ShapeStyle::from(c).stroke_width(3))),
            )
            .rendered()?
            .label(label)
            .legend(move |(x, y)| Cross::new((x, y), 5, ShapeStyle::from(c).stroke_width(2)));
        chart
            .draw_series(pts.iter().filter(|p| p.1 >= 0.0).map(|&p| {
                EmptyElement::at(p)
                    + Text::new(
                        mode.number.to_string(),
                        (7, -20),
                        (FONT, LABEL_SIZE).into_font().color(&c),
                    )
            }))
            .rendered()?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)
}

/// Argand diagram: each state's eigenvector component as a phasor from the origin.
fn argand_diagram<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    a: &ModalAnalysis,
    mode: &modes::Mode,
    scaling: Option<&Scaling>,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let root = mode.roots.first().copied().unwrap_or(0);
    let v = modes::eigenvector(a, root, scaling);
    check_finite(
        &format!("the eigenvector of mode {}", mode.number),
        v.iter().flat_map(|r| [&r.re, &r.im]),
    )?;
    let lim = 1.25;
    // Equal scales on both axes, so that the unit circle is round.
    let (w, h) = area.dim_in_pixel();
    let aspect = (w.saturating_sub(98) as f64 / h.saturating_sub(110).max(1) as f64).max(1.0);
    let how = if scaling.is_some() {
        "scaled states (Durham §10.1.3)"
    } else {
        "states in model units"
    };
    let mut chart = ChartBuilder::on(area)
        .caption(
            format!(
                "{} model: mode {} ({}) eigenvector, {how}",
                a.model,
                mode.number,
                mode.name()
            ),
            (FONT, TITLE_SIZE - 2),
        )
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(70)
        .build_cartesian_2d(-lim * aspect..lim * aspect, -lim..lim)
        .rendered()?;
    chart
        .configure_mesh()
        .x_desc("real part (largest component = 1)")
        .y_desc("imaginary part")
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .draw()
        .rendered()?;
    let circle: Vec<(f64, f64)> = (0..=120)
        .map(|k| {
            let t = k as f64 * std::f64::consts::TAU / 120.0;
            (t.cos(), t.sin())
        })
        .collect();
    chart
        .draw_series(LineSeries::new(circle, BLACK.mix(0.25)))
        .rendered()?;
    for (j, (c, s)) in v.iter().zip(&a.states).enumerate() {
        let col = color(j);
        let (mag, phase) = (c.re.hypot(c.im), c.im.atan2(c.re).to_degrees());
        let tip = (c.re, c.im);
        chart
            .draw_series(LineSeries::new(
                [(0.0, 0.0), tip],
                ShapeStyle::from(col).stroke_width(3),
            ))
            .rendered()?
            .label(format!("{}: {} ∠ {:.1}°", s.name, tick(mag), phase))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x - 8, y), (x + 8, y)], col.stroke_width(3))
            });
        chart
            .draw_series([Circle::new(tip, 4, col.filled())])
            .rendered()?;
        chart
            .draw_series([EmptyElement::at(tip)
                + Text::new(
                    s.name.clone(),
                    (6, 4),
                    (FONT, LABEL_SIZE).into_font().color(&col),
                )])
            .rendered()?;
    }
    draw_legend(&mut chart, SeriesLabelPosition::LowerLeft)
}

/// One panel per state: x_j(t).
fn response_traces<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    r: &TimeResponse,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let n = r.states.len();
    let (rows, _) = area.split_vertically(TRACE_H * n as u32);
    let panels = rows.split_evenly((n.max(1), 1));
    for (j, (s, panel)) in r.states.iter().zip(&panels).enumerate() {
        let series = r.state_series(j);
        let title = (j == 0).then(|| format!("{} model: initial-condition response", r.model));
        trace_panel(
            panel,
            title,
            &series,
            &format!("{} ({})", s.name, s.unit),
            &r.time_unit,
            color(j),
        )?;
    }
    Ok(())
}

/// One time-history panel: `series` against time, labelled `label` on the y axis and in
/// the legend, with an optional caption.
pub(crate) fn trace_panel<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    title: Option<String>,
    series: &[(f64, f64)],
    label: &str,
    time_unit: &str,
    col: RGBColor,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let t_end = series.last().map_or(0.0, |p| p.0);
    let (t0, t1) = if t_end > 0.0 {
        (series.first().map_or(0.0, |p| p.0.min(0.0)), t_end)
    } else {
        (0.0, 1.0)
    };
    let (lo, hi) = series
        .iter()
        .fold((0.0f64, 0.0f64), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
    trace_panel_in(
        panel,
        title,
        series,
        (label, label),
        (t0, t1),
        (lo, hi),
        time_unit,
        col,
    )
}

/// [`trace_panel`] with the time range `t` and a value range `y` (padded by 8 %) given, and
/// the value axis labelled `axis` and the trace `legend`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn trace_panel_in<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    title: Option<String>,
    series: &[(f64, f64)],
    (axis, legend): (&str, &str),
    (t0, t1): (f64, f64),
    (lo, hi): (f64, f64),
    time_unit: &str,
    col: RGBColor,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = padded(lo, hi, 0.08);
    let mut builder = ChartBuilder::on(panel);
    builder
        .margin_left(14)
        .margin_right(14)
        .margin_top(6)
        .x_label_area_size(40)
        .y_label_area_size(70);
    if let Some(t) = title {
        builder.caption(t, (FONT, TITLE_SIZE - 2));
    }
    let mut chart = builder.build_cartesian_2d(t0..t1, lo..hi).rendered()?;
    chart
        .configure_mesh()
        .x_desc(format!("time t ({time_unit})"))
        .y_desc(axis)
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .y_labels(5)
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .draw()
        .rendered()?;
    chart
        .draw_series(LineSeries::new(series.iter().copied(), col.stroke_width(2)))
        .rendered()?
        .label(legend)
        .legend(move |(x, y)| PathElement::new(vec![(x - 8, y), (x + 8, y)], col.stroke_width(2)));
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

#[cfg(test)]
mod tests {
    use super::tick;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(1.5), "1.5");
        assert_eq!(tick(-0.25), "-0.25");
        assert_eq!(tick(1234.0), "1234");
        assert_eq!(tick(3.0591), "3.059");
        assert_eq!(tick(2.0e-5), "2.0e-5");
        assert_eq!(tick(1e-15), "0");
    }
}
