//! `phugoid modes`: eigen-analysis, mode identification and approximations.

use clap::Args;
use serde::Serialize;

use super::{Failure, ModelArgs, flight_condition_line, load_models, single_detail, stack_tables};
use phugoid::aircraft::Model;
use phugoid::linear::Form;
use phugoid::report::{self, Format};
use phugoid::units::{Dimension, UnitSystem};

#[derive(Args)]
pub struct ModesArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Analyse only the model with this name (e.g. longitudinal, lateral).
    #[arg(long)]
    model_name: Option<String>,
    /// Show the eigenvectors (largest entry 1) in rectangular and polar form; with
    /// --approximations also each approximation's eigenvector beside the exact one on the
    /// same states (Durham problem 10.5).
    #[arg(long)]
    eigenvectors: bool,
    /// Scale the eigenvector states as in Durham §10.1.3 (u/V, q c/2V, p b/2V, r b/2V).
    #[arg(long)]
    scaled: bool,
    /// Show the modal sensitivity matrix (Durham eq. 9.13, rows normalized).
    #[arg(long)]
    sensitivity: bool,
    /// Show mode approximations (§9.4.2 numerical, eqs. 10.1-10.6 literal) beside the exact roots.
    #[arg(long)]
    approximations: bool,
    /// The real modal form (Durham §9.3): modal matrix M, M^-1 A M in real block form
    /// (σ, ω; −ω, σ for a pair) and M^-1 B, how strongly each input drives each mode.
    #[arg(long)]
    modal_form: bool,
    /// Initial-condition response (eq. 9.8): a mode number (x(0) = Re v of that mode) or
    /// x(0) as comma-separated values in the model's units, e.g. 0,0.01,0,0.
    #[arg(long, value_name = "MODE|x0", allow_hyphen_values = true)]
    response: Option<String>,
    /// Duration of the response, e.g. 120s (bare: the model's time unit).
    #[arg(long, default_value = "10", value_parser = super::quantity)]
    duration: phugoid::units::Quantity,
    /// Time step of the response, e.g. 0.1s (bare: the model's time unit).
    #[arg(long, default_value = "0.05", value_parser = super::quantity)]
    dt: phugoid::units::Quantity,
    /// Write an SVG figure: the pole map of each model, the --plot-argand diagram and the
    /// --response time history.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<std::path::PathBuf>,
    /// Add to --plot the Argand diagram of this mode's eigenvector (Durham fig. 10.1);
    /// --scaled scales its states.
    #[arg(long, value_name = "MODE", requires = "plot")]
    plot_argand: Option<usize>,
}

#[derive(Serialize)]
struct ModesModelJson {
    analysis: phugoid::modes::ModalAnalysis,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    approximations: Vec<phugoid::modes::Approximation>,
    #[serde(skip_serializing_if = "Option::is_none")]
    response: Option<phugoid::state_space::TimeResponse>,
    #[serde(skip_serializing_if = "Option::is_none")]
    modal_form: Option<phugoid::modes::ModalForm>,
    /// With --approximations --eigenvectors.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    approximation_eigenvectors: Vec<phugoid::modes::ApproximateEigenvector>,
}

#[derive(Serialize)]
struct ModesJson<'a> {
    aircraft: &'a str,
    source: Option<&'a str>,
    units: UnitSystem,
    models: Vec<ModesModelJson>,
}

pub fn run(args: &ModesArgs) -> Result<String, Failure> {
    use phugoid::modes::{self, InitialCondition};
    let (aircraft, prepared) = load_models(&args.model, Form::Dimensional)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let models = super::named_models(prepared.models, args.model_name.as_deref())?;
    let start = match args.response.as_deref() {
        None => None,
        Some(text) => Some(match text.trim().parse::<usize>() {
            Ok(n) => InitialCondition::Mode(n),
            Err(_) => InitialCondition::State(
                text.split(',')
                    .map(|v| v.trim().parse::<f64>())
                    .collect::<Result<Vec<f64>, _>>()
                    .map_err(|e| Failure::input(format!("--response {text:?}: {e}")))?,
            ),
        }),
    };
    let (scaling, literal) = match &aircraft.model {
        Model::Derivatives(ac) => (
            Some(modes::Scaling {
                airspeed: units.value_from_si(ac.reference.airspeed_m_s, Dimension::Speed),
                chord: Some(units.value_from_si(ac.geometry.chord_m, Dimension::Length)),
                span: Some(units.value_from_si(ac.geometry.span_m, Dimension::Length)),
            }),
            Some(modes::literal_inputs(ac)),
        ),
        Model::StateSpace(_) => (None, None),
    };
    if args.scaled && scaling.is_none() {
        eprintln!(
            "note: --scaled needs the airspeed, chord and span of a derivative model; eigenvectors are unscaled"
        );
    }
    let scaling = scaling.filter(|_| args.scaled);
    let mut tables: Vec<Vec<phugoid::report::DataTable>> = vec![Vec::new(); 7];
    let mut modal_tables = Vec::new();
    let mut json = Vec::new();
    for ss in &models {
        let analysis = modes::analyze(ss).map_err(Failure::of)?;
        for w in &analysis.warnings {
            eprintln!("warning: {w}");
        }
        let mut approximations = Vec::new();
        if args.approximations {
            let (num, warns) = modes::numerical_approximations(ss, &analysis);
            for w in &warns {
                eprintln!("warning: {w}");
            }
            approximations.extend(num);
            if let Some((lon, lat)) = &literal
                && ss.time_unit == "s"
            {
                let lit = match ss.name.as_str() {
                    "longitudinal" => modes::literal_longitudinal(lon),
                    "lateral" => modes::literal_lateral(lat),
                    _ => None,
                };
                approximations.extend(modes::match_literal(&analysis, &lit.unwrap_or_default()));
            }
        }
        let response = match &start {
            Some(s) => {
                use phugoid::units::Dimension::Time;
                let duration =
                    super::model_time(&args.duration, "--duration", &ss.time_unit, Time)?;
                let dt = super::model_time(&args.dt, "--dt", &ss.time_unit, Time)?;
                let r = modes::initial_condition_response(ss, s, duration, dt)
                    .map_err(Failure::input)?;
                for w in &r.warnings {
                    eprintln!("warning: {w}");
                }
                Some(r)
            }
            None => None,
        };
        tables[0].push(phugoid::report::modes::modes_table(&analysis));
        if args.eigenvectors {
            tables[1].push(phugoid::report::modes::eigenvector_table(
                &analysis,
                scaling.as_ref(),
            ));
        }
        if args.sensitivity {
            tables[2].push(phugoid::report::modes::sensitivity_table(&analysis));
        }
        if args.approximations {
            tables[3].push(phugoid::report::modes::approximation_table(
                &analysis,
                &approximations,
            ));
        }
        let approximation_eigenvectors = if args.approximations && args.eigenvectors {
            let v = modes::approximation_eigenvectors(&analysis, &approximations, scaling.as_ref());
            tables[6].push(phugoid::report::modes::approximation_eigenvector_table(
                &analysis, &v,
            ));
            v
        } else {
            Vec::new()
        };
        if let Some(r) = &response {
            tables[4].push(phugoid::report::time_response_table(
                r,
                "Initial-condition response",
            ));
        }
        let modal_form = if args.modal_form {
            let f = modes::modal_form(ss, &analysis).ok_or_else(|| {
                Failure::analysis(format!(
                    "{} model: the modal matrix is singular (a defective A): no modal form",
                    ss.name
                ))
            })?;
            modal_tables.extend(phugoid::report::modes::modal_form_tables(ss, &f));
            tables[5].push(phugoid::report::modes::modal_form_csv(ss, &f));
            Some(f)
        } else {
            None
        };
        json.push(ModesModelJson {
            analysis,
            approximations,
            response,
            modal_form,
            approximation_eigenvectors,
        });
    }
    if let Some(path) = &args.plot {
        let items: Vec<_> = json
            .iter()
            .map(|m| phugoid::plot::ModelPlot {
                analysis: &m.analysis,
                response: m.response.as_ref(),
            })
            .collect();
        let svg = phugoid::plot::modes_figure(&items, args.plot_argand, scaling.as_ref()).map_err(
            |e| match e {
                phugoid::plot::PlotError::NoSuchMode { mode } => {
                    Failure::input(format!("--plot-argand {mode}: {e}"))
                }
                _ => Failure::analysis(e),
            },
        )?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    match args.model.format {
        Format::Table => {
            let heading = flight_condition_line(&aircraft, units);
            tables[5] = modal_tables;
            // The approximations' eigenvectors after the approximations.
            let beside = std::mem::take(&mut tables[6]);
            tables.insert(4, beside);
            let all: Vec<_> = tables.into_iter().flatten().collect();
            Ok(format!("{heading}\n\n{}", report::render_tables(&all)))
        }
        Format::Csv => {
            // One flat table: the modes, or the single detail table asked for;
            // --eigenvectors with --approximations is the side-by-side table.
            if args.eigenvectors && args.approximations {
                tables[1].clear();
                tables[3].clear();
            }
            let pick = single_detail(
                &tables,
                "--eigenvectors, --sensitivity, --approximations, --response, --modal-form",
            )?
            .unwrap_or(0);
            let flat = stack_tables(&tables[pick])?;
            report::render_csv(&flat).map_err(Failure::analysis)
        }
        Format::Json => report::render_json(&ModesJson {
            aircraft: &aircraft.name,
            source: aircraft.source.as_deref(),
            units,
            models: json,
        })
        .map_err(Failure::analysis),
    }
}
