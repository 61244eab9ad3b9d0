//! Figures of [`crate::orbital`] results: altitude sweeps of the long-period roots and the
//! plane of engine possibilities (X_u, X_r).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::RGBColor;

use super::modes::tick;
use super::{
    FONT, LABEL_SIZE, PlotError, Rendered, TICK_SIZE, TITLE_SIZE, color, draw_legend, padded,
};
use crate::orbital::linear::ModeName;
use crate::orbital::plane::EnginePlane;
use crate::orbital::sweep::{RootSet, Sweep};

const WIDTH: u32 = 900;
const PANEL_H: u32 = 340;
/// Largest number of cells drawn along each axis of an engine-plane map (the grid is
/// sub-sampled beyond this, keeping the SVG small).
const MAX_CELLS: usize = 150;

/// A line series of `(altitude km, value)` with a legend entry; `dashed` for approximations.
struct Line {
    label: String,
    points: Vec<(f64, f64)>,
    color: RGBColor,
    dashed: bool,
}

/// One panel of the sweep figure.
struct Panel {
    title: String,
    y_desc: String,
    lines: Vec<Line>,
    log_y: bool,
}

/// The figure of an altitude sweep: the two oscillation frequencies of the 5×5 matrix with
/// the second-order phugoid approximation (eq. 62), then the real part of each mode's root
/// beside its approximation (eqs. 59, 60), against altitude; the ω² = 2 and near-resonance
/// altitudes are marked.
pub fn sweep_figure(vehicle: &str, sweep: &Sweep) -> Result<String, PlotError> {
    if sweep.points.is_empty() {
        return Err(PlotError::Empty("the sweep has no altitude".to_string()));
    }
    let km = |p: &crate::orbital::sweep::SweepPoint| p.orbit.altitude_m / 1000.0;
    let series = |mode: ModeName, imag: bool| -> Vec<(f64, f64)> {
        sweep
            .points
            .iter()
            .filter_map(|p| {
                let r = p.root(RootSet::Full, mode)?;
                let v = if imag { r.imag } else { r.real };
                (v.is_finite() && (!imag || r.imag > 0.0)).then_some((km(p), v))
            })
            .collect()
    };
    let approx = |f: fn(&crate::orbital::linear::Approximations) -> f64| -> Vec<(f64, f64)> {
        sweep
            .points
            .iter()
            .map(|p| (km(p), f(&p.approximations)))
            .filter(|q| q.1.is_finite())
            .collect()
    };
    let line = |label: &str, points, i, dashed| Line {
        label: label.to_string(),
        points,
        color: color(i),
        dashed,
    };
    let mut marks: Vec<(f64, String)> = Vec::new();
    if let Some(h) = sweep.omega_sq_two_altitude_m {
        marks.push((h / 1000.0, format!("ω² = 2 at {} km", tick(h / 1000.0))));
    }
    if let Some(r) = &sweep.near_resonance {
        marks.push((
            r.altitude_m / 1000.0,
            format!("near resonance at {} km", tick(r.altitude_m / 1000.0)),
        ));
    }
    let panels: Vec<Panel> = vec![
        Panel {
            title: format!("{vehicle}: oscillation frequencies of the 5×5 system"),
            y_desc: "frequency (rad per unit τ)".to_string(),
            lines: vec![
                line("phugoid", series(ModeName::Phugoid, true), 0, false),
                line(
                    "angle of attack",
                    series(ModeName::AngleOfAttack, true),
                    1,
                    false,
                ),
                line(
                    "phugoid, eq. 62 (second order)",
                    approx(|a| a.phugoid_frequency_second_order),
                    0,
                    true,
                ),
            ],
            log_y: true,
        },
        Panel {
            title: format!("{vehicle}: height mode"),
            y_desc: "real part (1/unit τ)".to_string(),
            lines: vec![
                line("height mode", series(ModeName::Height, false), 2, false),
                line("eq. 59", approx(|a| a.height), 2, true),
            ],
            log_y: false,
        },
        Panel {
            title: format!("{vehicle}: phugoid damping"),
            y_desc: "real part (1/unit τ)".to_string(),
            lines: vec![
                line("phugoid", series(ModeName::Phugoid, false), 0, false),
                line("eq. 60", approx(|a| a.phugoid_real), 0, true),
            ],
            log_y: false,
        },
        Panel {
            title: format!("{vehicle}: angle-of-attack mode damping"),
            y_desc: "real part (1/unit τ)".to_string(),
            lines: vec![line(
                "angle of attack",
                series(ModeName::AngleOfAttack, false),
                1,
                false,
            )],
            log_y: false,
        },
    ];
    let (h0, h1) = sweep
        .points
        .iter()
        .map(km)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), h| {
            (a.min(h), b.max(h))
        });
    let (h0, h1) = if h1 > h0 {
        (h0, h1)
    } else {
        padded(h0, h1, 0.1)
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, PANEL_H * panels.len() as u32))
            .into_drawing_area();
        root.fill(&WHITE).rendered()?;
        let areas = root.split_evenly((panels.len(), 1));
        for (panel, area) in panels.iter().zip(&areas) {
            line_panel(area, panel, "altitude h (km)", (h0, h1), &marks)?;
        }
        root.present().rendered()?;
    }
    Ok(svg)
}

/// A panel of line series against altitude, with vertical marks.
fn line_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x_desc: &str,
    (x0, x1): (f64, f64),
    marks: &[(f64, String)],
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let (title, y_desc, lines) = (panel.title.as_str(), panel.y_desc.as_str(), &panel.lines);
    let (lo, hi) = lines
        .iter()
        .flat_map(|l| &l.points)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let (lo, hi) = if lo.is_finite() {
        (lo, hi)
    } else {
        (-1.0, 1.0)
    };
    if panel.log_y && lo > 0.0 {
        let (lo, hi) = (lo * 0.8, hi * 1.25);
        let chart = ChartBuilder::on(area)
            .caption(title, (FONT, TITLE_SIZE - 2))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(76)
            .build_cartesian_2d(x0..x1, (lo..hi).log_scale())
            .rendered()?;
        draw_lines(chart, x_desc, y_desc, (lo, hi), lines, marks, true)
    } else {
        let (lo, hi) = padded(lo, hi, 0.08);
        let chart = ChartBuilder::on(area)
            .caption(title, (FONT, TITLE_SIZE - 2))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(76)
            .build_cartesian_2d(x0..x1, lo..hi)
            .rendered()?;
        draw_lines(chart, x_desc, y_desc, (lo, hi), lines, marks, false)
    }
}

/// Mesh, series, marks and legend of a [`line_panel`].
fn draw_lines<'a, DB, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    x_desc: &str,
    y_desc: &str,
    (lo, hi): (f64, f64),
    lines: &[Line],
    marks: &[(f64, String)],
    log_y: bool,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let (x0, x1) = {
        let r = chart.x_range();
        (r.start, r.end)
    };
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(if log_y { 0.0 } else { 0.04 }))
        .draw()
        .rendered()?;
    for l in lines {
        let c = l.color;
        let anno = if l.dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    l.points.iter().copied(),
                    6,
                    4,
                    c.stroke_width(2),
                ))
                .rendered()?
        } else {
            chart
                .draw_series(LineSeries::new(l.points.iter().copied(), c.stroke_width(2)))
                .rendered()?
        };
        let dashed = l.dashed;
        anno.label(l.label.clone()).legend(move |(x, y)| {
            let pts = if dashed {
                vec![(x - 9, y), (x - 3, y)]
            } else {
                vec![(x - 9, y), (x + 9, y)]
            };
            PathElement::new(pts, c.stroke_width(2))
        });
    }
    for (k, (h, label)) in marks.iter().enumerate() {
        if !(x0..=x1).contains(h) {
            continue;
        }
        let c = if k == 0 {
            RGBColor(120, 120, 120)
        } else {
            RGBColor(0, 0, 0)
        };
        chart
            .draw_series(DashedLineSeries::new(
                [(*h, lo), (*h, hi)],
                3,
                3,
                c.stroke_width(1),
            ))
            .rendered()?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x - 9, y), (x + 9, y)], c));
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight)
}

/// Colours of 0, 1, 2, 3 right-half-plane roots.
const RHP: [RGBColor; 4] = [
    RGBColor(178, 223, 178),
    RGBColor(253, 236, 166),
    RGBColor(250, 190, 150),
    RGBColor(220, 120, 120),
];

/// The plane of engine possibilities at one altitude: the number of right-half-plane roots
/// of the cubic (43) (Routh), and the root types (sign of D₃, eq. 48), with lines A and B
/// (eq. 47).
pub fn engine_plane_figure(vehicle: &str, plane: &EnginePlane) -> Result<String, PlotError> {
    let (nu, nr) = (plane.x_u.len(), plane.x_r.len());
    if nu == 0 || nr == 0 || plane.points.len() != nu * nr {
        return Err(PlotError::Empty("the engine plane has no grid".to_string()));
    }
    let range = |v: &[f64]| {
        let (a, b) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(*x), b.max(*x))
            });
        let d = if v.len() > 1 {
            (b - a) / (v.len() - 1) as f64
        } else {
            1.0
        };
        (a - 0.5 * d, b + 0.5 * d)
    };
    let (u0, u1) = range(&plane.x_u);
    let (r0, r1) = range(&plane.x_r);
    if !(u0.is_finite() && u1.is_finite() && r0.is_finite() && r1.is_finite()) {
        return Err(PlotError::NotFinite("the engine-plane grid".to_string()));
    }
    let su = nu.div_ceil(MAX_CELLS);
    let sr = nr.div_ceil(MAX_CELLS);
    let du = (u1 - u0) / nu as f64 * su as f64;
    let dr = (r1 - r0) / nr as f64 * sr as f64;
    let h_km = plane.orbit.altitude_m / 1000.0;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (2 * 620, 600)).into_drawing_area();
        root.fill(&WHITE).rendered()?;
        let areas = root.split_evenly((1, 2));
        for (k, area) in areas.iter().enumerate() {
            let title = if k == 0 {
                format!("{vehicle}, h = {} km: right-half-plane roots", tick(h_km))
            } else {
                format!("{vehicle}, h = {} km: root types (D₃)", tick(h_km))
            };
            let mut chart = ChartBuilder::on(area)
                .caption(title, (FONT, TITLE_SIZE - 2))
                .margin(12)
                .x_label_area_size(46)
                .y_label_area_size(64)
                .build_cartesian_2d(u0..u1, r0..r1)
                .rendered()?;
            chart
                .configure_mesh()
                .x_desc("X_u = ∂T̂/∂û − 2")
                .y_desc("X_r = (∂T̂/∂r̂)/|σ₁| + 1")
                .axis_desc_style((FONT, LABEL_SIZE))
                .label_style((FONT, TICK_SIZE))
                .x_label_formatter(&|v| tick(*v))
                .y_label_formatter(&|v| tick(*v))
                .disable_mesh()
                .draw()
                .rendered()?;
            let fill = |p: &crate::orbital::plane::PlanePoint| -> RGBColor {
                if k == 0 {
                    RHP[(p.right_half_plane as usize).min(3)]
                } else if p.oscillatory {
                    RGBColor(170, 200, 240)
                } else {
                    RGBColor(235, 235, 235)
                }
            };
            let cells = (0..nr).step_by(sr).flat_map(|j| {
                (0..nu).step_by(su).filter_map(move |i| {
                    let p = plane.at(i, j)?;
                    Some((p.x_u, p.x_r, p))
                })
            });
            chart
                .draw_series(cells.map(|(x, y, p)| {
                    Rectangle::new(
                        [(x - 0.5 * du, y - 0.5 * dr), (x + 0.5 * du, y + 0.5 * dr)],
                        fill(p).filled(),
                    )
                }))
                .rendered()?;
            // Legend entries of the colours that occur.
            if k == 0 {
                for (n, c) in RHP.iter().enumerate() {
                    if plane
                        .points
                        .iter()
                        .any(|p| p.right_half_plane as usize == n)
                    {
                        let c = *c;
                        chart
                            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                            .rendered()?
                            .label(format!(
                                "{n} unstable root{}",
                                if n == 1 { "" } else { "s" }
                            ))
                            .legend(move |(x, y)| {
                                Rectangle::new([(x - 8, y - 6), (x + 8, y + 6)], c.filled())
                            });
                    }
                }
            } else {
                for (osc, label, c) in [
                    (
                        true,
                        "one real root and a pair (D₃ > 0)",
                        RGBColor(170, 200, 240),
                    ),
                    (false, "three real roots", RGBColor(235, 235, 235)),
                ] {
                    if plane.points.iter().any(|p| p.oscillatory == osc) {
                        chart
                            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                            .rendered()?
                            .label(label)
                            .legend(move |(x, y)| {
                                Rectangle::new([(x - 8, y - 6), (x + 8, y + 6)], c.filled())
                            });
                    }
                }
            }
            for (i, (name, slope)) in [("line A", plane.slope_a), ("line B", plane.slope_b)]
                .into_iter()
                .enumerate()
            {
                if !slope.is_finite() {
                    continue;
                }
                let c = color(i + 6);
                let pts: Vec<(f64, f64)> = (0..=200)
                    .map(|k| u0 + (u1 - u0) * k as f64 / 200.0)
                    .map(|u| (u, slope * u))
                    .filter(|p| (r0..=r1).contains(&p.1))
                    .collect();
                chart
                    .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                    .rendered()?
                    .label(format!("{name}: X_r = {} X_u (eq. 47)", tick(slope)))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x - 9, y), (x + 9, y)], c.stroke_width(2))
                    });
            }
            draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        }
        root.present().rendered()?;
    }
    Ok(svg)
}
