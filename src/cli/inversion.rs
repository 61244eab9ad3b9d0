//! `phugoid inversion`: linear dynamic inversion (Durham §13.2, issue #16). Parsing and
//! rendering only: the law, closed loop and zero dynamics come from `phugoid::inversion`,
//! the transfer functions from `phugoid::transfer`.

use std::path::PathBuf;

use clap::Args;
use nalgebra::DMatrix;
use serde::Serialize;

use super::output::write_file;
use super::{Failure, ModelArgs, finite, flight_condition_line, load_models};
use phugoid::inversion::{self, CommandFeedback, OuterLoop, Spec};
use phugoid::linear::Form;
use phugoid::report::{self, DataTable, Format, StateSpaceJson, Value};
use phugoid::state_space::{Signal, StateSpace};
use phugoid::transfer::TransferFunction;
use phugoid::units::UnitSystem;

#[derive(Args)]
pub struct InversionArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Use only the model with this name (e.g. lateral). Default: the model that has every
    /// controlled variable.
    #[arg(long)]
    model_name: Option<String>,
    /// Controlled variables x1 (states), as many as the model has inputs, e.g. p,r.
    #[arg(long, value_delimiter = ',', required = true, value_name = "STATE")]
    controlled: Vec<String>,
    /// Desired first-order bandwidths, NAME=W (1/time unit, > 0): x1_i follows
    /// W/(s + W) of its command. Controlled variables not named get 1 (Durham's Omega = I).
    #[arg(long, value_delimiter = ',', value_name = "STATE=W")]
    bandwidth: Vec<String>,
    /// Outer loop STATE:THROUGH=W (Durham §13.2.2): the command of the controlled variable
    /// THROUGH becomes W (STATE_c - STATE), e.g. phi:p=0.5 (bank angle through roll rate).
    /// Repeatable.
    #[arg(long, value_name = "STATE:THROUGH=W")]
    outer: Vec<String>,
    /// Static feedback into a command, closed last, in Durham's u = K y + r:
    /// COMMAND = GAIN*STATE (± more terms), e.g. "r_c = 0.520*beta" (§13.2.3's sideslip
    /// loop). Repeatable.
    #[arg(long, value_name = "LAW", allow_hyphen_values = true)]
    command_feedback: Vec<String>,
    /// Write the law u = K x + r as a [control_law.NAME] file (docs/aircraft-format.md).
    #[arg(long, value_name = "FILE")]
    write_law: Option<PathBuf>,
    /// NAME of the written law.
    #[arg(long, default_value = "inversion", value_name = "NAME")]
    law_name: String,
    /// Overwrite the --write-law file if it exists.
    #[arg(long)]
    force: bool,
}

#[derive(Serialize)]
struct InversionJson<'a> {
    aircraft: &'a str,
    units: UnitSystem,
    model: &'a str,
    controlled: Vec<&'a str>,
    bandwidths: &'a [f64],
    others: Vec<&'a str>,
    inputs: Vec<&'a str>,
    condition_number: f64,
    b1_inv: Vec<Vec<f64>>,
    b1_inv_a1: Vec<Vec<f64>>,
    feedback_gain: Vec<Vec<f64>>,
    command_gain: Vec<Vec<f64>>,
    closed_loop: StateSpaceJson<'a>,
    closed_loop_modes: &'a phugoid::modes::ModalAnalysis,
    zero_dynamics: StateSpaceJson<'a>,
    zero_dynamics_modes: Option<&'a phugoid::modes::ModalAnalysis>,
    transfer_functions: &'a [TransferFunction],
    warnings: &'a [inversion::Warning],
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn bandwidth(text: &str) -> Result<(String, f64), Failure> {
    let (name, w) = text
        .split_once('=')
        .ok_or_else(|| Failure::input(format!("--bandwidth {text:?}: expected STATE=W")))?;
    let w = finite(w).map_err(|e| Failure::input(format!("--bandwidth {text:?}: {e}")))?;
    Ok((name.trim().to_string(), w))
}

fn outer(text: &str) -> Result<OuterLoop, Failure> {
    let bad = || Failure::input(format!("--outer {text:?}: expected STATE:THROUGH=W"));
    let (names, w) = text.split_once('=').ok_or_else(bad)?;
    let (state, through) = names.split_once(':').ok_or_else(bad)?;
    let w = finite(w).map_err(|e| Failure::input(format!("--outer {text:?}: {e}")))?;
    Ok(OuterLoop {
        state: state.trim().to_string(),
        through: through.trim().to_string(),
        bandwidth: w,
    })
}

/// The specification from the flags (names checked against the model by the library).
fn spec(args: &InversionArgs) -> Result<Spec, Failure> {
    let bws: Vec<(String, f64)> = args
        .bandwidth
        .iter()
        .map(|t| bandwidth(t))
        .collect::<Result<_, _>>()?;
    for (name, _) in &bws {
        if !args.controlled.iter().any(|c| c.trim() == name) {
            return Err(Failure::input(format!(
                "--bandwidth names `{name}`, which is not a --controlled variable ({})",
                args.controlled.join(", ")
            )));
        }
    }
    let controlled = args
        .controlled
        .iter()
        .map(|c| {
            let c = c.trim().to_string();
            let w = bws.iter().find(|(n, _)| *n == c).map_or(1.0, |(_, w)| *w);
            (c, w)
        })
        .collect();
    let outer = args
        .outer
        .iter()
        .map(|t| outer(t))
        .collect::<Result<_, _>>()?;
    let mut command_feedback = Vec::new();
    for text in &args.command_feedback {
        for f in phugoid::control::parse_feedback(text).map_err(Failure::of)? {
            if f.filter.is_some() {
                return Err(Failure::input(format!(
                    "--command-feedback {text:?}: only static gains (no filters)"
                )));
            }
            command_feedback.push(CommandFeedback {
                command: f.input,
                state: f.output,
                gain: f.gain,
            });
        }
    }
    Ok(Spec {
        controlled,
        outer,
        command_feedback,
    })
}

fn matrix_table(title: String, m: &DMatrix<f64>, rows: &[&str], cols: &[&str]) -> DataTable {
    let mut columns = vec!["row"];
    columns.extend_from_slice(cols);
    let mut t = DataTable::new(title, &columns);
    for (i, r) in rows.iter().enumerate() {
        let mut row: Vec<Value> = vec![(*r).into()];
        row.extend((0..m.ncols()).map(|j| Value::Number(m[(i, j)])));
        t.rows.push(row);
    }
    t
}

fn names(signals: &[Signal]) -> Vec<&str> {
    signals.iter().map(|s| s.name.as_str()).collect()
}

pub fn run(args: &InversionArgs) -> Result<String, Failure> {
    let spec = spec(args)?;
    let (aircraft, prepared) = load_models(&args.model, Form::Dimensional)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let models = super::named_models(prepared.models, args.model_name.as_deref())?;
    let has_all = |m: &StateSpace| {
        spec.controlled
            .iter()
            .all(|(c, _)| m.states.iter().any(|s| &s.name == c))
    };
    let ss = match models.iter().find(|m| has_all(m)) {
        Some(ss) => ss,
        None => models.first().ok_or_else(|| {
            Failure::input(format!(
                "no model named {:?}",
                args.model_name.as_deref().unwrap_or("")
            ))
        })?,
    };
    let inv = inversion::invert(ss, &spec).map_err(Failure::of)?;
    for w in &inv.warnings {
        eprintln!("warning: {w}");
    }
    let cl = &inv.closed_loop;
    let tfs = inversion::command_transfers(cl).map_err(Failure::of)?;
    if let Some(path) = &args.write_law {
        let description = format!(
            "dynamic inversion of {} ({}): controlled {}",
            aircraft.name,
            ss.name,
            spec.controlled
                .iter()
                .map(|(c, w)| format!("{c} (bandwidth {w})"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let text = inversion::law_toml(&inv, ss, &args.law_name, &description);
        write_file(path, text.as_bytes(), args.force)?;
        eprintln!(
            "note: wrote the law u = K x + r to {} (the command gain G = B1^-1 Omega is in its \
             comments: `--law` closes the feedback only, with the airframe inputs as references)",
            path.display()
        );
    }
    let controlled: Vec<&str> = inv
        .controlled
        .iter()
        .map(|&i| ss.states[i].name.as_str())
        .collect();
    let others: Vec<&str> = inv
        .others
        .iter()
        .map(|&i| ss.states[i].name.as_str())
        .collect();
    let inputs = names(&ss.inputs);
    let states = names(&ss.states);
    let command_names: Vec<String> = controlled.iter().map(|c| format!("{c}_c")).collect();
    let command_names: Vec<&str> = command_names.iter().map(String::as_str).collect();
    let matrices = [
        ("b1_inv", &inv.b1_inv, &inputs, &controlled),
        ("b1_inv_a1", &inv.b1_inv_a1, &inputs, &states),
        ("feedback_gain", &inv.feedback, &inputs, &states),
        ("command_gain", &inv.command_gain, &inputs, &command_names),
    ];
    let cl_inputs = names(&cl.inputs);
    match args.model.format {
        Format::Json => report::render_json(&InversionJson {
            aircraft: &aircraft.name,
            units,
            model: &ss.name,
            controlled: controlled.clone(),
            bandwidths: &inv.bandwidths,
            others,
            inputs,
            condition_number: inv.condition,
            b1_inv: rows(&inv.b1_inv),
            b1_inv_a1: rows(&inv.b1_inv_a1),
            feedback_gain: rows(&inv.feedback),
            command_gain: rows(&inv.command_gain),
            closed_loop: StateSpaceJson::new(cl),
            closed_loop_modes: &inv.closed_loop_modes,
            zero_dynamics: StateSpaceJson::new(&inv.zero_dynamics),
            zero_dynamics_modes: inv.zero_dynamics_modes.as_ref(),
            transfer_functions: &tfs,
            warnings: &inv.warnings,
        })
        .map_err(Failure::analysis),
        Format::Csv => {
            let mut t = DataTable::new(
                "dynamic inversion matrices",
                &["matrix", "row", "column", "value"],
            );
            let zd_states = names(&inv.zero_dynamics.states);
            let cl_states = names(&cl.states);
            let all = matrices.iter().copied().chain([
                ("closed_loop_a", &cl.a, &cl_states, &cl_states),
                ("closed_loop_b", &cl.b, &cl_states, &cl_inputs),
                (
                    "zero_dynamics_a",
                    &inv.zero_dynamics.a,
                    &zd_states,
                    &zd_states,
                ),
            ]);
            for (name, m, r, c) in all {
                for (i, rn) in r.iter().enumerate() {
                    for (j, cn) in c.iter().enumerate() {
                        t.rows.push(vec![
                            name.into(),
                            (*rn).into(),
                            (*cn).into(),
                            Value::Number(m[(i, j)]),
                        ]);
                    }
                }
            }
            report::render_csv(&t).map_err(Failure::analysis)
        }
        Format::Table => {
            let mut tables = vec![
                matrix_table(
                    format!(
                        "B1^-1 of the {} model (rows of {}; condition number of B1 {:.4})",
                        ss.name,
                        controlled.join(", "),
                        inv.condition
                    ),
                    &inv.b1_inv,
                    &inputs,
                    &controlled,
                ),
                matrix_table(
                    "B1^-1 A1 (u = B1^-1 x1dot_des - B1^-1 A1 x, Durham eq. 13.12)".into(),
                    &inv.b1_inv_a1,
                    &inputs,
                    &states,
                ),
                matrix_table(
                    "Law u = K x + G x1_c: feedback gain K".into(),
                    &inv.feedback,
                    &inputs,
                    &states,
                ),
                matrix_table(
                    "command gain G = B1^-1 Omega".into(),
                    &inv.command_gain,
                    &inputs,
                    &command_names,
                ),
                matrix_table(
                    "Closed-loop A (Durham eq. 13.15)".into(),
                    &cl.a,
                    &names(&cl.states),
                    &names(&cl.states),
                ),
                matrix_table(
                    "Closed-loop B (Durham eq. 13.16), inputs the commands".into(),
                    &cl.b,
                    &names(&cl.states),
                    &cl_inputs,
                ),
                report::modes::modes_table(&inv.closed_loop_modes),
            ];
            tables.push(matrix_table(
                "Zero dynamics A22 - B2 B1^-1 A12".into(),
                &inv.zero_dynamics.a,
                &names(&inv.zero_dynamics.states),
                &names(&inv.zero_dynamics.states),
            ));
            if let Some(zd) = &inv.zero_dynamics_modes {
                tables.push(report::modes::modes_table(zd));
            }
            let mut t = DataTable::new(
                format!(
                    "Transfer functions from the commands (minimal realizations; time in {})",
                    cl.time_unit
                ),
                &[
                    "output/input",
                    "numerator",
                    "denominator",
                    "zeros",
                    "poles",
                    "dc_gain",
                ],
            );
            for f in &tfs {
                let zero = f.identically_zero.is_some();
                t.rows.push(vec![
                    format!("{}/{}", f.output.name, f.input.name).into(),
                    if zero {
                        "0".into()
                    } else {
                        report::transfer::poly_text(&f.numerator).into()
                    },
                    if zero {
                        "1".into()
                    } else {
                        report::transfer::poly_text(&f.denominator).into()
                    },
                    report::transfer::roots_text(&f.zeros).into(),
                    if zero {
                        "none".into()
                    } else {
                        report::transfer::roots_text(&f.poles).into()
                    },
                    f.dc_gain
                        .map_or(Value::Text("infinite".into()), Value::Number),
                ]);
            }
            tables.push(t);
            Ok(format!(
                "{}\n\n{}",
                flight_condition_line(&aircraft, units),
                report::render_tables(&tables)
            ))
        }
    }
}
