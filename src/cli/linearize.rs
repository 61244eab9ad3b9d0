//! `phugoid linearize`: Durham's linear models as tables, CSV or JSON.

use clap::Args;
use serde::Serialize;

use super::{Failure, ModelArgs, choice, flight_condition_line, load_models};
use phugoid::aircraft::{self, Axes, Model};
use phugoid::linear::Form;
use phugoid::report::{self, Format};
use phugoid::units::UnitSystem;

#[derive(Args)]
pub struct LinearizeArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Dimensional equations (8.11-8.12) or Durham's non-dimensional form (8.13-8.14).
    #[arg(long, value_parser = choice::<Form>(), ignore_case = true, default_value = "dimensional")]
    pub form: Form,
    /// The dimensional stability and control derivatives behind A and B instead (Durham
    /// eqs. 8.6, 8.9, app. B; stability axes): X_u, Z_w, M_q, L_p, N_r, ... as ∂X/∂y and
    /// divided by m, I_xx, I_yy or I_zz, with m-hat and the I-hats. Derivative models only.
    #[arg(long)]
    pub derivatives: bool,
}

#[derive(Serialize)]
struct DerivativesJson<'a> {
    aircraft: &'a str,
    source: Option<&'a str>,
    axes: Axes,
    units: UnitSystem,
    flight_condition: &'a aircraft::FlightCondition,
    mass_parameters: phugoid::linear::MassParameters,
    derivatives: Vec<report::derivatives::DerivativeJson<'a>>,
}

/// `--derivatives`: the dimensional derivatives of a derivative model.
fn run_derivatives(args: &LinearizeArgs) -> Result<String, Failure> {
    let m = &args.model;
    if m.trim.trim.is_some()
        || m.states.is_some()
        || args.form != Form::Dimensional
        || !m.law.law.is_empty()
        || !m.law.feedback.is_empty()
        || !m.law.actuator.is_empty()
    {
        return Err(Failure::input(
            "--derivatives lists the derivatives of the file's reference condition: it takes \
             no --trim, --states, --form, --law, --feedback or --actuator",
        ));
    }
    if m.axes.is_some_and(|a| a != Axes::Stability) {
        return Err(Failure::input(
            "--derivatives are stability-axis derivatives (Durham §8.5): --axes body is not \
             available for them",
        ));
    }
    let aircraft = super::load_aircraft(&m.file, &[])?;
    let Model::Derivatives(ac) = &aircraft.model else {
        return Err(Failure::input(format!(
            "{}: --derivatives needs a [derivatives] model (this file gives its linear models \
             directly)",
            m.file.display()
        )));
    };
    let units = m.units.unwrap_or(aircraft.units);
    let entries = phugoid::linear::derivative_table(ac);
    let params = phugoid::linear::mass_parameters(ac);
    match m.format {
        Format::Table => {
            let heading = flight_condition_line(&aircraft, units);
            let tables = report::derivatives::derivative_tables(&entries, &params, units);
            Ok(format!("{heading}\n\n{}", report::render_tables(&tables)))
        }
        Format::Csv => report::render_csv(&report::derivatives::derivative_csv(
            &entries, &params, units,
        ))
        .map_err(Failure::analysis),
        Format::Json => report::render_json(&DerivativesJson {
            aircraft: &aircraft.name,
            source: aircraft.source.as_deref(),
            axes: Axes::Stability,
            units,
            flight_condition: &ac.reference,
            mass_parameters: params,
            derivatives: report::derivatives::derivative_json(&entries, units),
        })
        .map_err(Failure::analysis),
    }
}

#[derive(Serialize)]
struct LinearizeJson<'a> {
    aircraft: &'a str,
    source: Option<&'a str>,
    form: &'a str,
    axes: Option<Axes>,
    units: UnitSystem,
    flight_condition: Option<&'a aircraft::FlightCondition>,
    models: Vec<report::StateSpaceJson<'a>>,
}

pub fn run(args: &LinearizeArgs) -> Result<String, Failure> {
    if args.derivatives {
        return run_derivatives(args);
    }
    let (aircraft, prepared) = load_models(&args.model, args.form)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    // The axes the models are in: a derivative model's as asked, a trimmed model's body
    // axes unless stability axes were asked, none for a state-space file's models as given.
    let trimmed = prepared.trim.is_some();
    let axes = if trimmed {
        Some(args.model.axes.unwrap_or(Axes::Body))
    } else {
        match aircraft.model {
            Model::StateSpace(_) => None,
            Model::Derivatives(_) => Some(args.model.axes.unwrap_or(Axes::Stability)),
        }
    };
    let models = prepared.models;
    let form = match args.form {
        Form::Dimensional => "dimensional",
        Form::Nondimensional => "nondimensional",
    };
    match args.model.format {
        Format::Table => {
            let heading = flight_condition_line(&aircraft, units);
            let mut out = String::new();
            let description = match axes {
                None => "as given".to_string(),
                Some(axes) if trimmed => format!("linearized at the trim, {axes:?} axes"),
                Some(axes) => format!("{form}, {axes:?} axes"),
            }
            .to_lowercase();
            for ss in &models {
                out.push_str(&report::render_tables(&report::state_space_tables(
                    ss,
                    &description,
                )));
                out.push('\n');
            }
            Ok(format!("{heading}\n\n{}", out.trim_end_matches('\n')) + "\n")
        }
        Format::Csv => {
            report::render_csv(&report::state_space_csv(&models)).map_err(Failure::analysis)
        }
        Format::Json => {
            let flight_condition = match &aircraft.model {
                Model::Derivatives(ac) => Some(&ac.reference),
                Model::StateSpace(_) => None,
            };
            report::render_json(&LinearizeJson {
                aircraft: &aircraft.name,
                source: aircraft.source.as_deref(),
                form,
                axes,
                units,
                flight_condition,
                models: models.iter().map(report::StateSpaceJson::new).collect(),
            })
            .map_err(Failure::analysis)
        }
    }
}
