//! The figure of a root locus ([`crate::control::locus`]): the branches, the open-loop
//! poles (×) and zeros (○), the asymptotes from their centroid, a grid of constant damping
//! ratio ζ (rays) and natural frequency ω_n (circles), and the roots at each selected gain
//! (filled squares). The view is the pole–zero pattern, the features and the root that meets
//! each selection's target, padded; branches leave it on their way to the asymptotes.

use plotters::prelude::*;

use super::{FONT, PlotError, Rendered, TICK_SIZE, check_finite, color, draw_legend};
use crate::control::locus::{RootLocus, Selection};

const WIDTH: u32 = 760;
const HEIGHT: u32 = 620;
/// Damping ratios of the grid rays.
const ZETAS: [f64; 6] = [0.2, 0.4, 0.6, 0.7, 0.8, 0.9];

/// The SVG of `phugoid root-locus --plot`.
pub fn root_locus_figure(rl: &RootLocus, selections: &[Selection]) -> Result<String, PlotError> {
    check_finite(
        "the open-loop poles",
        rl.poles.iter().flat_map(|r| [&r.re, &r.im]),
    )?;
    check_finite(
        "the open-loop zeros",
        rl.zeros.iter().flat_map(|r| [&r.re, &r.im]),
    )?;
    if rl.gains.is_empty() {
        return Err(PlotError::Empty("the locus has no gains".into()));
    }
    // The view: every feature, and the selected roots.
    let mut pts: Vec<(f64, f64)> = rl
        .poles
        .iter()
        .chain(&rl.zeros)
        .chain(rl.breakaways.iter().map(|b| &b.point))
        .map(|r| (r.re, r.im))
        .collect();
    pts.extend(rl.crossings.iter().map(|c| (0.0, c.omega)));
    if let Some(a) = &rl.asymptotes {
        pts.push((a.centroid, 0.0));
    }
    // The root that meets each target (the others at that gain may be far off).
    pts.extend(selections.iter().map(|s| (s.root.re, s.root.im)));
    let size = pts
        .iter()
        .map(|p| p.0.hypot(p.1))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let size = if size > 0.0 { size } else { 1.0 };
    let (mut x0, mut x1) = pts
        .iter()
        .fold((0.0f64, 0.0f64), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
    let pad = 0.25 * size;
    x0 -= pad;
    x1 += pad;
    let ymax = pts.iter().map(|p| p.1.abs()).fold(0.0, f64::max) + pad;
    let unit = &rl.time_unit;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).rendered()?;
        let mut chart = super::complex_plane(
            &root,
            format!(
                "Root locus of {}/{} ({} model), k from {} to {}",
                rl.output.name,
                rl.input.name,
                rl.model,
                crate::units::format_number(rl.gain_range.0),
                crate::units::format_number(rl.gain_range.1)
            ),
            (x0, x1),
            ymax,
            (
                format!("real part (1/{unit})"),
                format!("imaginary part (rad/{unit})"),
            ),
        )?;
        let grid = BLACK.mix(0.18);
        let reach = x0.abs().hypot(ymax);
        for z in ZETAS {
            let th = z.acos();
            for sgn in [1.0, -1.0] {
                chart
                    .draw_series(LineSeries::new(
                        [(0.0, 0.0), (-reach * z, sgn * reach * th.sin())],
                        grid,
                    ))
                    .rendered()?;
            }
            let r = 0.92 * x0.abs().min(ymax / th.sin().max(1e-9));
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("ζ={z}"),
                    (-r * z, r * th.sin()),
                    (FONT, TICK_SIZE - 2).into_font().color(&BLACK.mix(0.5)),
                )))
                .rendered()?;
        }
        let step = nice_step(size / 3.0);
        let mut wn = step;
        while wn <= reach {
            chart
                .draw_series(LineSeries::new(
                    (0..=90).map(|i| {
                        let a =
                            std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 90.0;
                        (wn * a.cos(), wn * a.sin())
                    }),
                    grid,
                ))
                .rendered()?;
            wn += step;
        }
        if let Some(a) = &rl.asymptotes {
            for (n, ang) in a.angles_deg.iter().enumerate() {
                let t = ang.to_radians();
                let s = chart
                    .draw_series(DashedLineSeries::new(
                        [
                            (a.centroid, 0.0),
                            (a.centroid + 3.0 * reach * t.cos(), 3.0 * reach * t.sin()),
                        ],
                        6,
                        4,
                        BLACK.mix(0.55).into(),
                    ))
                    .rendered()?;
                if n == 0 {
                    s.label(format!(
                        "asymptotes from σ = {}",
                        crate::units::format_number(a.centroid)
                    ))
                    .legend(|(x, y)| PathElement::new([(x - 8, y), (x + 8, y)], BLACK.mix(0.55)));
                }
            }
        }
        let branches = rl.roots.first().map_or(0, Vec::len);
        for b in 0..branches {
            let c = color(b);
            let line: Vec<(f64, f64)> = rl
                .roots
                .iter()
                .map(|r| (r[b].re, r[b].im))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let s = chart
                .draw_series(LineSeries::new(line, c.stroke_width(2)))
                .rendered()?;
            if b == 0 {
                s.label(format!("{branches} branches, {} gains", rl.gains.len()))
                    .legend(move |(x, y)| {
                        PathElement::new([(x - 8, y), (x + 8, y)], c.stroke_width(2))
                    });
            }
        }
        chart
            .draw_series(
                rl.poles
                    .iter()
                    .map(|r| Cross::new((r.re, r.im), 7, BLACK.stroke_width(3))),
            )
            .rendered()?
            .label("open-loop poles")
            .legend(|(x, y)| Cross::new((x, y), 5, BLACK.stroke_width(2)));
        if !rl.zeros.is_empty() {
            chart
                .draw_series(
                    rl.zeros
                        .iter()
                        .map(|z| Circle::new((z.re, z.im), 6, BLACK.stroke_width(2))),
                )
                .rendered()?
                .label("open-loop zeros")
                .legend(|(x, y)| Circle::new((x, y), 5, BLACK.stroke_width(2)));
        }
        for (i, s) in selections.iter().enumerate() {
            let c = color(i + 5);
            chart
                .draw_series(
                    s.roots
                        .iter()
                        .filter(|r| r.re >= x0 && r.re <= x1 && r.im.abs() <= ymax)
                        .map(|r| {
                            Rectangle::new([(r.re, r.im), (r.re, r.im)], c.filled().stroke_width(9))
                        }),
                )
                .rendered()?
                .label(format!(
                    "k = {} ({})",
                    crate::units::format_number(s.gain),
                    s.target
                ))
                .legend(move |(x, y)| Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], c.filled()));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
        root.present().rendered()?;
    }
    Ok(svg)
}

/// 1, 2 or 5 times a power of ten, at least `x`.
fn nice_step(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|v| *v >= x)
        .unwrap_or(10.0 * p)
}
