//! Time responses of ẋ = A x + B u, y = C x + D u from x(0) = 0 by exact zero-order-hold
//! discretization: with the input held constant over each step h,
//!
//! ```text
//! x_{k+1} = Φ x_k + Γ u_k,   exp([A B; 0 0] h) = [Φ Γ; 0 I]
//! ```
//!
//! (Van Loan's block matrix exponential; nalgebra's `exp`). This is exact for a step and
//! for any piecewise-constant input sampled at the grid, with no integration error. An
//! impulse of area a in input j is exact too: x(0⁺) = a B_j, then free motion x_{k+1} =
//! Φ x_k (its D δ(t) term, if any, is not representable and is omitted with a warning).
//! Control limits clip each input sample to [min, max] before it is applied (a
//! saturating actuator on the perturbation input).

use nalgebra::DMatrix;

use super::{Output, TransferError};
use crate::state_space::response::{Method, Warning};
use crate::state_space::{Signal, StateSpace, TimeResponse, ZeroOrderHold};

/// Largest number of samples in a response.
pub const MAX_SAMPLES: usize = 1_000_000;

/// What drives the model.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// A step of this size in every chosen input at t = 0.
    Step(f64),
    /// An impulse of this area in the chosen input at t = 0.
    Impulse(f64),
    /// Samples u(t_k) (one row per time, one column per chosen input), held between samples;
    /// the times must be evenly spaced.
    Samples {
        /// Sample times.
        t: Vec<f64>,
        /// Inputs at each time.
        u: Vec<Vec<f64>>,
    },
}

/// Parse a CSV of input samples: a header `t, NAME, …` (each NAME one of `inputs`, unlisted
/// inputs are zero) and one row per time. Returns times and, per time, the values of all
/// `inputs` in order.
pub fn parse_input_csv(
    text: &str,
    inputs: &[Signal],
) -> Result<(Vec<f64>, Vec<Vec<f64>>), TransferError> {
    let bad = |why: String| TransferError::Invalid(format!("input samples: {why}"));
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header = rdr.headers().map_err(|e| bad(e.to_string()))?.clone();
    let mut cols = Vec::new();
    for (k, h) in header.iter().enumerate().skip(1) {
        let name = h.split_once(" (").map_or(h, |(n, _)| n);
        let j = inputs.iter().position(|s| s.name == name).ok_or_else(|| {
            bad(format!(
                "column {h:?} is not an input (choices: {})",
                inputs
                    .iter()
                    .map(|s| s.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        cols.push((k, j));
    }
    if header.is_empty() {
        return Err(bad("no header row".to_string()));
    }
    let mut t = Vec::new();
    let mut u = Vec::new();
    for (line, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let num = |k: usize| -> Result<f64, TransferError> {
            let s = rec.get(k).unwrap_or("");
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("row {}: {s:?} is not a finite number", line + 2)))
        };
        t.push(num(0)?);
        let mut row = vec![0.0; inputs.len()];
        for &(k, j) in &cols {
            row[j] = num(k)?;
        }
        u.push(row);
    }
    if t.len() < 2 {
        return Err(bad("need at least two rows".to_string()));
    }
    Ok((t, u))
}

/// The time grid and the input samples of `excitation` (one row per time, `n_inputs`
/// columns): 0, dt, …, ≤ duration for a step (level `a`) or an impulse (zeros: the impulse is
/// the initial state), or the given samples, checked to be evenly spaced.
pub fn input_samples(
    excitation: &Excitation,
    duration: f64,
    dt: f64,
    n_inputs: usize,
) -> Result<(Vec<f64>, Vec<Vec<f64>>), TransferError> {
    Ok(match excitation {
        Excitation::Samples { t, u } => {
            if t.len() < 2 || u.len() != t.len() || u.iter().any(|r| r.len() != n_inputs) {
                return Err(TransferError::Invalid(
                    "input samples: need at least two times and one value per chosen input"
                        .to_string(),
                ));
            }
            let h = t[1] - t[0];
            let uniform = h > 0.0
                && t.windows(2)
                    .all(|w| ((w[1] - w[0]) - h).abs() <= 1e-9 * h.max(w[1].abs()));
            if !uniform || t.len() > MAX_SAMPLES {
                return Err(TransferError::Invalid(format!(
                    "input samples: times must increase in equal steps (at most {MAX_SAMPLES} rows)"
                )));
            }
            (t.clone(), u.clone())
        }
        Excitation::Step(a) | Excitation::Impulse(a) => {
            let ok = duration.is_finite()
                && dt.is_finite()
                && dt > 0.0
                && duration > 0.0
                && a.is_finite()
                && duration / dt < MAX_SAMPLES as f64;
            if !ok {
                return Err(TransferError::Invalid(format!(
                    "time grid: duration {duration} and step {dt} must be finite and positive with \
                     at most {MAX_SAMPLES} samples; amplitude {a} finite"
                )));
            }
            let count = (duration / dt * (1.0 + 1e-12)).floor() as usize + 1;
            let t: Vec<f64> = (0..count).map(|k| k as f64 * dt).collect();
            let level = if matches!(excitation, Excitation::Step(_)) {
                *a
            } else {
                0.0
            };
            let u = vec![vec![level; n_inputs]; count];
            (t, u)
        }
    })
}

/// Response of `outputs` to `excitation` of the inputs `inputs` (indices), from x(0) = 0.
/// For `Step`/`Impulse` the grid is 0, dt, …, ≤ duration; for `Samples` it is theirs.
/// `limits[j]` = Some((min, max)) clips input j (index into `inputs`).
pub fn time_response(
    ss: &StateSpace,
    inputs: &[usize],
    outputs: &[Output],
    excitation: &Excitation,
    duration: f64,
    dt: f64,
    limits: &[Option<(f64, f64)>],
) -> Result<TimeResponse, TransferError> {
    let (n, m_all) = super::check_model(ss)?;
    if inputs.is_empty() || inputs.iter().any(|&j| j >= m_all) {
        return Err(TransferError::Invalid("no valid input chosen".to_string()));
    }
    let (t, u_raw) = input_samples(excitation, duration, dt, inputs.len())?;
    let h = match excitation {
        Excitation::Samples { t, .. } => t[1] - t[0],
        _ => dt,
    };
    let b_sel = DMatrix::from_fn(n, inputs.len(), |i, j| ss.b[(i, inputs[j])]);
    let zoh = ZeroOrderHold::new(&ss.a, &b_sel, h);
    let input_signals: Vec<Signal> = inputs.iter().map(|&j| ss.inputs[j].clone()).collect();
    let mut r = TimeResponse::new(
        &ss.name,
        &ss.time_unit,
        Method::ZeroOrderHold,
        Vec::new(),
        input_signals,
        outputs.iter().map(|o| o.signal.clone()).collect(),
        t.len(),
    );
    let mut clipped_at: Vec<Option<f64>> = vec![None; inputs.len()];
    let impulse = matches!(excitation, Excitation::Impulse(_));
    let mut x = vec![0.0; n];
    let mut next = vec![0.0; n];
    if let Excitation::Impulse(a) = excitation {
        for j in 0..inputs.len() {
            for (i, xi) in x.iter_mut().enumerate() {
                *xi += b_sel[(i, j)] * *a;
            }
        }
        if outputs
            .iter()
            .any(|o| inputs.iter().any(|&j| o.d[j] != 0.0))
        {
            r.warnings.push(Warning::ImpulseFeedthroughOmitted);
        }
    }
    let mut uk = vec![0.0; inputs.len()];
    let mut yk = vec![0.0; outputs.len()];
    for (k, raw) in u_raw.iter().enumerate() {
        for (j, (u, &v)) in uk.iter_mut().zip(raw).enumerate() {
            *u = match limits.get(j).copied().flatten() {
                Some((lo, hi)) => {
                    let c = v.clamp(lo, hi);
                    if c != v && clipped_at[j].is_none() {
                        clipped_at[j] = Some(t[k]);
                    }
                    c
                }
                None => v,
            };
        }
        for (y, o) in yk.iter_mut().zip(outputs) {
            let cx: f64 = (0..n).map(|i| o.c[i] * x[i]).sum();
            let du: f64 = if impulse {
                0.0
            } else {
                inputs.iter().zip(&uk).map(|(&j, v)| o.d[j] * v).sum()
            };
            *y = cx + du;
        }
        r.push(t[k], &[], &uk, &yk);
        if k + 1 < u_raw.len() {
            if impulse {
                uk.iter_mut().for_each(|u| *u = 0.0);
            }
            zoh.step(&x, &uk, &mut next);
            std::mem::swap(&mut x, &mut next);
        }
    }
    for (j, at) in clipped_at.iter().enumerate() {
        if let Some(first_time) = at {
            r.warnings.push(Warning::Saturated {
                input: r.inputs[j].name.clone(),
                first_time: *first_time,
            });
        }
    }
    Ok(r)
}
