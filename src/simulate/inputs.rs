//! Control inputs of a run as functions of time: the trim (or any constant) controls plus
//! increments shaped as steps, pulses, doublets, 3-2-1-1 multisteps, ramps or a sampled table
//! (flight-test practice; Durham §9.5 uses steps and doublets to excite the modes).
//!
//! Discontinuities are handled exactly: [`ControlSchedule::breakpoints`] lists the times where
//! an increment jumps or kinks, the run is integrated segment by segment between them, and
//! inside a segment each increment is evaluated with the formula of that segment's piece
//! ([`ControlSchedule::evaluate`]), so no step straddles a jump and both integrators keep
//! their order.

use serde::Serialize;

/// The shape of an increment, in units of its amplitude, starting at its start time.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Shape {
    /// 0 before the start, 1 after.
    Step,
    /// 1 for `width_s`, then 0.
    Pulse {
        /// Duration of the pulse (s).
        width_s: f64,
    },
    /// +1 for `width_s`, −1 for `width_s`, then 0.
    Doublet {
        /// Duration of each half (s).
        width_s: f64,
    },
    /// The 3-2-1-1 multistep: +1 for 3w, −1 for 2w, +1 for w, −1 for w, then 0.
    Multistep3211 {
        /// The unit duration w (s).
        width_s: f64,
    },
    /// Rises linearly from 0 to 1 over `duration_s`, then holds 1.
    Ramp {
        /// Rise time (s).
        duration_s: f64,
    },
    /// Piecewise-linear interpolation of samples (times relative to the start), holding the
    /// first value before the first sample and the last after the last.
    Table {
        /// Sample times (s), strictly increasing.
        times_s: Vec<f64>,
        /// Values (in units of the amplitude, which is 1 for a table).
        values: Vec<f64>,
    },
}

/// One shaped increment on one control.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputSignal {
    /// Index of the control in the vehicle's control vector.
    pub control: usize,
    /// Amplitude (SI: rad, fraction or N).
    pub amplitude: f64,
    /// When the shape starts (s).
    pub start_s: f64,
    /// The shape.
    pub shape: Shape,
}

/// Why a signal is not usable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A parameter is not finite, or a duration is not positive.
    #[error("{what} must be {need}, got {value}")]
    BadParameter {
        /// The parameter.
        what: &'static str,
        /// What it must be.
        need: &'static str,
        /// Its value.
        value: f64,
    },
    /// A table's times are not strictly increasing, or its columns differ in length.
    #[error("the input table's times must be strictly increasing (row {row})")]
    NotIncreasing {
        /// The first offending row (1-based, counting samples).
        row: usize,
    },
    /// A table has no samples.
    #[error("the input table has no samples")]
    Empty,
    /// The signal names a control index the vehicle does not have.
    #[error("input signal on control {control}, but the vehicle has {count} controls")]
    UnknownControl {
        /// The index asked for.
        control: usize,
        /// How many controls there are.
        count: usize,
    },
}

impl InputSignal {
    /// Check that the parameters describe a signal.
    pub fn validate(&self) -> Result<(), InputError> {
        let finite = |what, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(InputError::BadParameter {
                    what,
                    need: "finite",
                    value,
                })
            }
        };
        let positive = |what, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(InputError::BadParameter {
                    what,
                    need: "positive and finite",
                    value,
                })
            }
        };
        finite("amplitude", self.amplitude)?;
        finite("start time", self.start_s)?;
        match &self.shape {
            Shape::Step => Ok(()),
            Shape::Pulse { width_s }
            | Shape::Doublet { width_s }
            | Shape::Multistep3211 { width_s } => positive("width", *width_s),
            Shape::Ramp { duration_s } => positive("ramp duration", *duration_s),
            Shape::Table { times_s, values } => {
                if times_s.is_empty() {
                    return Err(InputError::Empty);
                }
                if times_s.len() != values.len() {
                    return Err(InputError::NotIncreasing {
                        row: times_s.len().min(values.len()) + 1,
                    });
                }
                for (i, (t, v)) in times_s.iter().zip(values).enumerate() {
                    finite("table time", *t)?;
                    finite("table value", *v)?;
                    if i > 0 && *t <= times_s[i - 1] {
                        return Err(InputError::NotIncreasing { row: i + 1 });
                    }
                }
                Ok(())
            }
        }
    }

    /// Switching times relative to the start, with the value (in units of the amplitude)
    /// that holds from each switching time on, and how many there are (tables have none:
    /// they are continuous). A fixed array: evaluated inside the integrator, it must not
    /// allocate.
    fn pieces(&self) -> ([(f64, f64); 5], usize) {
        let mut p = [(0.0, 0.0); 5];
        let list: &[(f64, f64)] = match &self.shape {
            Shape::Step => &[(0.0, 1.0)],
            Shape::Pulse { width_s: w } => &[(0.0, 1.0), (*w, 0.0)],
            Shape::Doublet { width_s: w } => &[(0.0, 1.0), (*w, -1.0), (2.0 * w, 0.0)],
            Shape::Multistep3211 { width_s: w } => &[
                (0.0, 1.0),
                (3.0 * w, -1.0),
                (5.0 * w, 1.0),
                (6.0 * w, -1.0),
                (7.0 * w, 0.0),
            ],
            Shape::Ramp { duration_s } => &[(0.0, 0.0), (*duration_s, 1.0)],
            Shape::Table { .. } => &[],
        };
        p[..list.len()].copy_from_slice(list);
        (p, list.len())
    }

    /// The times (s) where this signal jumps or kinks.
    pub fn breakpoints(&self) -> Vec<f64> {
        let (p, n) = self.pieces();
        p[..n].iter().map(|(t, _)| self.start_s + t).collect()
    }

    /// The increment at time `t`, with the formula of the piece that holds at `piece_s`
    /// (so that a segment ending at a jump sees the value before it, its left limit).
    pub fn value(&self, t: f64, piece_s: f64) -> f64 {
        let rel = piece_s - self.start_s;
        let unit = match &self.shape {
            Shape::Ramp { duration_s } => {
                if rel < 0.0 {
                    0.0
                } else if rel < *duration_s {
                    (t - self.start_s) / duration_s
                } else {
                    1.0
                }
            }
            Shape::Table { times_s, values } => interpolate(times_s, values, t - self.start_s),
            _ => {
                let (p, n) = self.pieces();
                p[..n]
                    .iter()
                    .take_while(|(s, _)| *s <= rel)
                    .last()
                    .map_or(0.0, |(_, v)| *v)
            }
        };
        self.amplitude * unit
    }
}

/// Linear interpolation in (times, values), held constant outside.
fn interpolate(times: &[f64], values: &[f64], t: f64) -> f64 {
    let k = times.partition_point(|&s| s <= t);
    if k == 0 {
        return values[0];
    }
    if k == times.len() {
        return values[k - 1];
    }
    let (t0, t1) = (times[k - 1], times[k]);
    let th = (t - t0) / (t1 - t0);
    values[k - 1] + th * (values[k] - values[k - 1])
}

/// The controls of a run: a constant base (e.g. the trim) plus shaped increments.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct ControlSchedule {
    /// The base controls (SI).
    pub base: Vec<f64>,
    /// Increments added to the base.
    pub signals: Vec<InputSignal>,
}

impl ControlSchedule {
    /// Constant controls.
    pub fn constant(base: &[f64]) -> ControlSchedule {
        ControlSchedule {
            base: base.to_vec(),
            signals: Vec::new(),
        }
    }

    /// Check every signal and that it names one of the `count` controls.
    pub fn validate(&self) -> Result<(), InputError> {
        for s in &self.signals {
            s.validate()?;
            if s.control >= self.base.len() {
                return Err(InputError::UnknownControl {
                    control: s.control,
                    count: self.base.len(),
                });
            }
        }
        Ok(())
    }

    /// Sorted, distinct times strictly inside (t0, t1) where some increment jumps or kinks.
    pub fn breakpoints(&self, t0: f64, t1: f64) -> Vec<f64> {
        let mut b: Vec<f64> = self
            .signals
            .iter()
            .flat_map(InputSignal::breakpoints)
            .filter(|t| *t > t0 && *t < t1)
            .collect();
        b.sort_by(f64::total_cmp);
        b.dedup();
        b
    }

    /// The controls at `t`, with each increment on the piece holding at `piece_s`, into
    /// `out` (length = the number of controls). Does not allocate.
    pub fn evaluate(&self, t: f64, piece_s: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.base);
        for s in &self.signals {
            out[s.control] += s.value(t, piece_s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(shape: Shape) -> InputSignal {
        InputSignal {
            control: 0,
            amplitude: 2.0,
            start_s: 1.0,
            shape,
        }
    }

    #[test]
    fn shapes_switch_at_their_breakpoints() {
        let d = signal(Shape::Doublet { width_s: 0.5 });
        assert_eq!(d.breakpoints(), vec![1.0, 1.5, 2.0]);
        let at = |s: &InputSignal, t: f64| s.value(t, t);
        assert_eq!(
            [0.99, 1.0, 1.49, 1.5, 1.99, 2.0].map(|t| at(&d, t)),
            [0.0, 2.0, 2.0, -2.0, -2.0, 0.0]
        );
        // The left limit at a jump: a segment ending at 1.5 s sees the first half.
        assert_eq!(d.value(1.5, 1.25), 2.0);
        let m = signal(Shape::Multistep3211 { width_s: 1.0 });
        let v: Vec<f64> = (0..9).map(|k| at(&m, 1.5 + k as f64)).collect();
        assert_eq!(v, vec![2.0, 2.0, 2.0, -2.0, -2.0, 2.0, -2.0, 0.0, 0.0]);
        let p = signal(Shape::Pulse { width_s: 0.25 });
        assert_eq!([at(&p, 1.1), at(&p, 1.3)], [2.0, 0.0]);
        let s = signal(Shape::Step);
        assert_eq!([at(&s, 0.5), at(&s, 7.0)], [0.0, 2.0]);
    }

    #[test]
    fn ramp_and_table_interpolate() {
        let r = signal(Shape::Ramp { duration_s: 2.0 });
        assert_eq!(
            [0.5, 1.5, 2.0, 3.0, 9.0].map(|t| r.value(t, t)),
            [0.0, 0.5, 1.0, 2.0, 2.0]
        );
        let t = InputSignal {
            amplitude: 1.0,
            start_s: 0.0,
            ..signal(Shape::Table {
                times_s: vec![0.0, 1.0, 3.0],
                values: vec![0.0, 1.0, -1.0],
            })
        };
        assert_eq!(
            [-1.0, 0.5, 2.0, 5.0].map(|x| t.value(x, x)),
            [0.0, 0.5, 0.0, -1.0]
        );
        assert!(t.breakpoints().is_empty());
    }

    #[test]
    fn schedule_adds_increments_to_the_base_and_lists_breakpoints_once() {
        let mut sched = ControlSchedule::constant(&[0.1, 0.5]);
        sched.signals.push(signal(Shape::Doublet { width_s: 0.5 }));
        sched.signals.push(InputSignal {
            control: 1,
            ..signal(Shape::Step)
        });
        sched.validate().unwrap();
        assert_eq!(sched.breakpoints(0.0, 10.0), vec![1.0, 1.5, 2.0]);
        assert_eq!(sched.breakpoints(1.0, 1.9), vec![1.5]);
        let mut u = [0.0; 2];
        sched.evaluate(1.2, 1.2, &mut u);
        assert_eq!(u, [2.1, 2.5]);
        sched.signals[1].control = 2;
        assert!(matches!(
            sched.validate(),
            Err(InputError::UnknownControl { .. })
        ));
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(signal(Shape::Doublet { width_s: 0.0 }).validate().is_err());
        assert!(signal(Shape::Ramp { duration_s: -1.0 }).validate().is_err());
        let t = signal(Shape::Table {
            times_s: vec![0.0, 1.0, 1.0],
            values: vec![0.0; 3],
        });
        assert_eq!(t.validate(), Err(InputError::NotIncreasing { row: 3 }));
        let mut nan = signal(Shape::Step);
        nan.amplitude = f64::NAN;
        assert!(nan.validate().is_err());
    }
}
