//! The figure of a [`crate::simulate`] run (`phugoid simulate --plot`): one panel per chosen
//! signal against time, in the order chosen.

use plotters::prelude::*;

use super::modes::trace_panel_in;
use super::{FONT, PlotError, Rendered, TITLE_SIZE, check_finite, color};
use crate::simulate::Channel;

const WIDTH: u32 = 760;
const TRACE_H: u32 = 170;

/// Most panels in one figure (a taller figure is unreadable; choose with `--signals`).
pub const MAX_PANELS: usize = 16;

/// Each of `channels` against `time_s` (s), one panel each, under `title`.
pub fn simulation_figure(
    title: &str,
    time_s: &[f64],
    channels: &[&Channel],
) -> Result<String, PlotError> {
    if channels.is_empty() || time_s.is_empty() {
        return Err(PlotError::Empty("no signal or no sample".into()));
    }
    check_finite("the time", time_s)?;
    for c in channels {
        check_finite(&format!("the signal {}", c.name), &c.values)?;
    }
    let n = channels.len().min(MAX_PANELS);
    let mut svg = String::new();
    {
        let size = (WIDTH, TRACE_H * n as u32 + 40);
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).rendered()?;
        let root = root.titled(title, (FONT, TITLE_SIZE)).rendered()?;
        let panels = root.split_evenly((n, 1));
        for (k, (c, panel)) in channels.iter().zip(&panels).enumerate() {
            let series: Vec<(f64, f64)> = time_s
                .iter()
                .copied()
                .zip(c.values.iter().copied())
                .collect();
            // The signal's own range (an altitude of 10,000 ft is not drawn from 0).
            let (lo, hi) = c
                .values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(*v), hi.max(*v))
                });
            let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
            let t = (time_s[0], time_s[time_s.len() - 1].max(time_s[0] + 1e-9));
            let axis = if c.unit == "1" { "-" } else { c.unit.as_str() };
            trace_panel_in(
                panel,
                None,
                &series,
                (axis, &c.name),
                t,
                (lo, hi),
                "s",
                color(k),
            )?;
        }
        root.present().rendered()?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_panel_per_signal_and_no_nan() {
        let mut a = Channel::new("alpha_deg", "deg");
        a.values = vec![0.0, 1.0, 0.5];
        let mut b = Channel::new("elevator_deg", "deg");
        b.values = vec![0.0, -2.0, 0.0];
        let svg = simulation_figure("run", &[0.0, 0.5, 1.0], &[&a, &b]).unwrap();
        assert!(svg.contains("alpha_deg") && svg.contains("elevator_deg"));
        assert!(svg.starts_with("<svg"));
        b.values[1] = f64::NAN;
        assert!(matches!(
            simulation_figure("run", &[0.0, 0.5, 1.0], &[&a, &b]),
            Err(PlotError::NotFinite(_))
        ));
        assert!(simulation_figure("run", &[], &[&a]).is_err());
    }
}
