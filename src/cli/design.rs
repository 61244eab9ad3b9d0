//! `phugoid design`: state-feedback design by LQR (issue #15 part 2). Parsing and rendering
//! only: the gain comes from `phugoid::control::design`, the closed loop from
//! `phugoid::control::close_loop` (the designed law as `--feedback` would give it) and its
//! modes from `phugoid::modes`.

use clap::Args;
use nalgebra::DMatrix;
use serde::Serialize;

use super::{Failure, ModelArgs, finite, flight_condition_line, load_models};
use phugoid::control::design::{self, Lqr};
use phugoid::control::{self, Feedback, Law};
use phugoid::linear::Form;
use phugoid::report::{self, DataTable, Format, Value};
use phugoid::units::UnitSystem;

#[derive(Args)]
pub struct DesignArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Use only the model with this name (e.g. longitudinal, lateral).
    #[arg(long)]
    model_name: Option<String>,
    /// Linear-quadratic regulator u = -K x minimizing the integral of x'Qx + u'Ru.
    #[arg(long)]
    lqr: bool,
    /// State weights, diagonal of Q: NAME=W, comma-separated (states not named weigh 0;
    /// none given: Q = I), e.g. alpha=10,q=1.
    #[arg(long, value_delimiter = ',', value_name = "STATE=W")]
    q: Vec<String>,
    /// Input weights, diagonal of R: NAME=W (these are the inputs designed for; none given:
    /// every input of the model with weight 1), e.g. elevator=1.
    #[arg(long, value_delimiter = ',', value_name = "INPUT=W")]
    r: Vec<String>,
}

#[derive(Serialize)]
struct DesignJson<'a> {
    aircraft: &'a str,
    units: UnitSystem,
    model: &'a str,
    states: Vec<&'a str>,
    inputs: Vec<&'a str>,
    lqr: &'a Lqr,
    /// The law in `--feedback` form (Durham's u = K y + r, K = −K_lqr).
    feedback: &'a [String],
    closed_loop: &'a phugoid::modes::ModalAnalysis,
}

fn weight(text: &str, what: &str) -> Result<(String, f64), Failure> {
    let (name, w) = text
        .split_once('=')
        .ok_or_else(|| Failure::input(format!("--{what} {text:?}: expected NAME=W")))?;
    let w = finite(w).map_err(|e| Failure::input(format!("--{what} {text:?}: {e}")))?;
    Ok((name.trim().to_string(), w))
}

pub fn run(args: &DesignArgs) -> Result<String, Failure> {
    if !args.lqr {
        return Err(Failure::input(
            "choose a design method: --lqr (pole placement is not implemented yet)",
        ));
    }
    let q_w: Vec<(String, f64)> = args
        .q
        .iter()
        .map(|t| weight(t, "q"))
        .collect::<Result<_, _>>()?;
    let r_w: Vec<(String, f64)> = args
        .r
        .iter()
        .map(|t| weight(t, "r"))
        .collect::<Result<_, _>>()?;
    let (aircraft, prepared) = load_models(&args.model, Form::Dimensional)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let mut models = prepared.models;
    if let Some(name) = &args.model_name {
        models.retain(|m| &m.name == name);
    }
    // The model that has every weighted input (or the only model with inputs).
    let ss = models
        .iter()
        .find(|m| {
            !m.inputs.is_empty()
                && r_w
                    .iter()
                    .all(|(n, _)| m.inputs.iter().any(|s| &s.name == n))
                && q_w
                    .iter()
                    .all(|(n, _)| m.states.iter().any(|s| &s.name == n))
        })
        .ok_or_else(|| {
            Failure::input(format!(
                "no model has all of the states and inputs named (states: {}; inputs: {})",
                models
                    .iter()
                    .flat_map(|m| m.states.iter().map(|s| s.name.as_str()))
                    .collect::<Vec<_>>()
                    .join(", "),
                models
                    .iter()
                    .flat_map(|m| m.inputs.iter().map(|s| s.name.as_str()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
    let n = ss.n_states();
    let inputs: Vec<usize> = if r_w.is_empty() {
        (0..ss.inputs.len()).collect()
    } else {
        r_w.iter()
            .map(|(name, _)| ss.inputs.iter().position(|s| &s.name == name).unwrap_or(0))
            .collect()
    };
    let q = if q_w.is_empty() {
        DMatrix::identity(n, n)
    } else {
        let mut q = DMatrix::zeros(n, n);
        for (name, w) in &q_w {
            let i = ss.states.iter().position(|s| &s.name == name).unwrap_or(0);
            q[(i, i)] = *w;
        }
        q
    };
    let m = inputs.len();
    let r = DMatrix::from_fn(m, m, |i, j| {
        if i != j {
            0.0
        } else if r_w.is_empty() {
            1.0
        } else {
            r_w[i].1
        }
    });
    let b = DMatrix::from_fn(n, m, |i, j| ss.b[(i, inputs[j])]);
    let lqr = design::lqr(&ss.a, &b, &q, &r).map_err(Failure::of)?;
    // The law, u = K_D x + r with K_D = −K, closed by the same code as --feedback.
    let mut law = Law::default();
    let mut feedback = Vec::new();
    for (row, &j) in lqr.gain.iter().zip(&inputs) {
        let input = &ss.inputs[j].name;
        // Plain decimals (Rust's shortest round-trip form has no exponent), signs between.
        let mut text = String::new();
        for (k, s) in row.iter().zip(&ss.states).filter(|(k, _)| **k != 0.0) {
            let g = -k;
            if text.is_empty() {
                text = format!("{g}*{}", s.name);
            } else {
                let sign = if g < 0.0 { '-' } else { '+' };
                text.push_str(&format!(" {sign} {}*{}", g.abs(), s.name));
            }
        }
        feedback.push(format!("{input} = {text}"));
        for (k, s) in row.iter().zip(&ss.states) {
            law.feedback.push(Feedback {
                input: input.clone(),
                output: s.name.clone(),
                gain: -k,
                filter: None,
            });
        }
    }
    let ctx = phugoid::transfer::output_context(&aircraft, units, None, None);
    let closed = control::close_loop(ss, &law, &ctx).map_err(Failure::of)?;
    let modes = phugoid::modes::analyze(&closed).map_err(Failure::of)?;
    match args.model.format {
        Format::Json => report::render_json(&DesignJson {
            aircraft: &aircraft.name,
            units,
            model: &ss.name,
            states: ss.states.iter().map(|s| s.name.as_str()).collect(),
            inputs: inputs.iter().map(|&j| ss.inputs[j].name.as_str()).collect(),
            lqr: &lqr,
            feedback: &feedback,
            closed_loop: &modes,
        })
        .map_err(Failure::analysis),
        fmt => {
            let mut k = DataTable::new(
                format!(
                    "LQR of the {} model: u = -K x (Durham's K = -K); Riccati residual {:.1e}, \
                     {} sign iterations, {} refinements",
                    ss.name, lqr.residual, lqr.iterations, lqr.refinements
                ),
                &["input", "state", "k_lqr", "k_durham"],
            );
            for (row, &j) in lqr.gain.iter().zip(&inputs) {
                for (v, s) in row.iter().zip(&ss.states) {
                    k.rows.push(vec![
                        ss.inputs[j].name.as_str().into(),
                        s.name.as_str().into(),
                        Value::Number(*v),
                        Value::Number(-v),
                    ]);
                }
            }
            if fmt == Format::Csv {
                return report::render_csv(&k).map_err(Failure::analysis);
            }
            let tables = vec![k, report::modes::modes_table(&modes)];
            Ok(format!(
                "{}\n\n{}\nThe law for other commands: {}\n",
                flight_condition_line(&aircraft, units),
                report::render_tables(&tables),
                feedback
                    .iter()
                    .map(|f| format!("--feedback \"{f}\""))
                    .collect::<Vec<_>>()
                    .join(" ")
            ))
        }
    }
}
