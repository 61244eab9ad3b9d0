//! Command-line interface: argument parsing, dispatch, and the edge where library errors
//! become messages on stderr and exit codes (0 success, 1 analysis failure, 2 usage/input).
//! The CLI never computes: it calls the library and hands results to `report`.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use serde::Serialize;

use phugoid::aircraft::{self, Aircraft, Axes, Model};
use phugoid::linear::{self, Form, ModelOptions, StateSet};
use phugoid::report::{self, Format};
use phugoid::units::{Dimension, UnitSystem};

/// Exit code for an analysis that could not be carried out.
const EXIT_ANALYSIS: i32 = 1;
/// Exit code for bad usage or bad input files.
const EXIT_INPUT: i32 = 2;

#[derive(Parser)]
#[command(
    name = "phugoid",
    version,
    about = "Aircraft flight dynamics from the command line: linear models, modes, transfer \
             functions and flying qualities from TOML aircraft definitions.",
    after_help = "Examples:\n  phugoid linearize aircraft/a4-skyhawk.toml\n  phugoid linearize \
                  aircraft/a4-skyhawk.toml --states velocity --format csv\n\nAircraft file format: \
                  docs/aircraft-format.md. Output shapes: docs/output.md."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Dimensional (or non-dimensional) longitudinal and lateral-directional A and B matrices.
    #[command(after_help = "Examples:\n  \
        phugoid linearize aircraft/a4-skyhawk.toml\n      \
            A-4 matrices of Durham §10.1.1 and §10.2.1, states (u, alpha, q, theta), (beta, p, r, phi)\n  \
        phugoid linearize aircraft/a4-skyhawk.toml --states velocity --units si\n      \
            eqs. 8.11-8.12 in (u, w, q, theta), (v, p, r, phi), SI units\n  \
        phugoid linearize aircraft/a4-skyhawk.toml --form nondimensional\n      \
            eqs. 8.13-8.14, time in units of c/2V\n  \
        phugoid linearize aircraft/a4-skyhawk.toml --format csv > a4.csv\n      \
            one row per matrix entry (docs/output.md)")]
    Linearize(LinearizeArgs),
    /// Modes: eigenvalues, natural frequency, damping, periods, identification (Durham ch. 9-10).
    #[command(after_help = "Examples:\n  \
        phugoid modes aircraft/a4-skyhawk.toml\n      \
            short period, phugoid, Dutch roll, roll, spiral (Durham Tables 10.1, 10.3)\n  \
        phugoid modes aircraft/a4-skyhawk.toml --eigenvectors --scaled --sensitivity\n      \
            eigenvectors with u/V, q c/2V, ... (§10.1.3) and the sensitivity matrix (eq. 9.13)\n  \
        phugoid modes aircraft/a4-skyhawk.toml --approximations\n      \
            §9.4.2 and literal (eqs. 10.1-10.6) approximations beside the exact roots\n  \
        phugoid modes aircraft/a4-skyhawk.toml --model longitudinal --response 2 --duration 120 --format csv\n      \
            time history of the phugoid alone (x(0) = Re v, eq. 9.8)\n  \
        phugoid modes aircraft/m2-f2.toml --format json")]
    Modes(ModesArgs),
}

/// Options shared by every command that reads an aircraft file.
#[derive(Args)]
pub struct ModelArgs {
    /// Aircraft definition (TOML), e.g. aircraft/a4-skyhawk.toml.
    pub file: PathBuf,
    /// State variables: (u, alpha, q, theta)/(beta, p, r, phi) or (u, w, q, theta)/(v, p, r, phi).
    #[arg(long, value_enum, default_value = "alpha-beta")]
    pub states: StateSet,
    /// Axis system of the output model (derivatives and states are transformed through the
    /// reference angle of attack, `reference.alpha_deg`).
    #[arg(long, value_enum, default_value = "stability")]
    pub axes: Axes,
    /// Output units for lengths and speeds; default: the aircraft file's unit system.
    #[arg(long, value_enum)]
    pub units: Option<UnitSystem>,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: Format,
}

#[derive(Args)]
struct LinearizeArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Dimensional equations (8.11-8.12) or Durham's non-dimensional form (8.13-8.14).
    #[arg(long, value_enum, default_value = "dimensional")]
    form: Form,
}

#[derive(Args)]
struct ModesArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Analyse only the model with this name (e.g. longitudinal, lateral).
    #[arg(long)]
    model_name: Option<String>,
    /// Show the eigenvectors (largest entry 1) in rectangular and polar form.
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
    /// Initial-condition response (eq. 9.8): a mode number (x(0) = Re v of that mode) or
    /// x(0) as comma-separated values in the model's units, e.g. 0,0.01,0,0.
    #[arg(long, value_name = "MODE|x0", allow_hyphen_values = true)]
    response: Option<String>,
    /// Duration of the response, in the model's time unit.
    #[arg(long, default_value_t = 10.0)]
    duration: f64,
    /// Time step of the response.
    #[arg(long, default_value_t = 0.05)]
    dt: f64,
}

/// An error reported at the CLI edge, with its exit code.
pub struct Failure {
    pub code: i32,
    pub message: String,
}

impl Failure {
    pub fn input(e: impl std::fmt::Display) -> Self {
        Failure {
            code: EXIT_INPUT,
            message: e.to_string(),
        }
    }
    pub fn analysis(e: impl std::fmt::Display) -> Self {
        Failure {
            code: EXIT_ANALYSIS,
            message: e.to_string(),
        }
    }
}

/// Parse arguments, run, and return the process exit code.
pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { EXIT_INPUT } else { 0 };
        }
    };
    let result = match cli.command {
        Command::Linearize(args) => linearize(&args),
        Command::Modes(args) => modes_command(&args),
    };
    match result {
        Ok(output) => {
            let mut stdout = std::io::stdout().lock();
            // A closed pipe (e.g. `| head`) is not an error worth reporting.
            let _ = stdout.write_all(output.as_bytes());
            let _ = stdout.flush();
            0
        }
        Err(f) => {
            eprintln!("error: {}", f.message);
            f.code
        }
    }
}

/// Load an aircraft file, printing its load-time warnings on stderr.
pub fn load_aircraft(path: &std::path::Path) -> Result<Aircraft, Failure> {
    let aircraft = aircraft::load(path).map_err(Failure::input)?;
    for w in &aircraft.warnings {
        eprintln!("warning: {w}");
    }
    Ok(aircraft)
}

/// The linear models requested by the common options, printing notes on stderr.
pub fn prepared_models(
    aircraft: &Aircraft,
    args: &ModelArgs,
    form: Form,
) -> Result<Vec<linear::StateSpace>, Failure> {
    let opts = ModelOptions {
        states: args.states,
        axes: args.axes,
        form,
        units: args.units,
    };
    let prepared = linear::prepare_models(aircraft, &opts).map_err(Failure::analysis)?;
    for n in &prepared.notes {
        eprintln!("note: {n}");
    }
    Ok(prepared.models)
}

/// One-line description of the flight condition, in the output units.
fn flight_condition_line(aircraft: &Aircraft, units: UnitSystem) -> String {
    match &aircraft.model {
        Model::StateSpace(_) => format!("{} (state-space model as given)", aircraft.name),
        Model::Derivatives(ac) => {
            let r = &ac.reference;
            format!(
                "{}: Mach {:.3}, h = {:.0} {}, V = {:.1} {}, rho = {:.5e} {}, gamma = {:.2} deg",
                aircraft.name,
                r.mach,
                units.value_from_si(r.altitude_m, Dimension::Length),
                units.symbol(Dimension::Length),
                units.value_from_si(r.airspeed_m_s, Dimension::Speed),
                units.symbol(Dimension::Speed),
                units.value_from_si(r.density_kg_m3, Dimension::Density),
                units.symbol(Dimension::Density),
                r.gamma_rad.to_degrees()
            )
        }
    }
}

#[derive(Serialize)]
struct LinearizeJson<'a> {
    aircraft: &'a str,
    source: Option<&'a str>,
    form: &'a str,
    axes: Axes,
    units: UnitSystem,
    flight_condition: Option<&'a aircraft::FlightCondition>,
    models: Vec<report::StateSpaceJson<'a>>,
}

fn linearize(args: &LinearizeArgs) -> Result<String, Failure> {
    let aircraft = load_aircraft(&args.model.file)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let models = prepared_models(&aircraft, &args.model, args.form)?;
    let form = match args.form {
        Form::Dimensional => "dimensional",
        Form::Nondimensional => "nondimensional",
    };
    match args.model.format {
        Format::Table => {
            let heading = flight_condition_line(&aircraft, units);
            let mut out = String::new();
            let description = match aircraft.model {
                Model::StateSpace(_) => "as given".to_string(),
                Model::Derivatives(_) => {
                    format!("{form}, {:?} axes", args.model.axes).to_lowercase()
                }
            };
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
                axes: args.model.axes,
                units,
                flight_condition,
                models: models.iter().map(report::StateSpaceJson::new).collect(),
            })
            .map_err(Failure::analysis)
        }
    }
}

#[derive(Serialize)]
struct ModesModelJson {
    analysis: phugoid::modes::ModalAnalysis,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    approximations: Vec<phugoid::modes::Approximation>,
    #[serde(skip_serializing_if = "Option::is_none")]
    response: Option<phugoid::modes::Response>,
}

#[derive(Serialize)]
struct ModesJson<'a> {
    aircraft: &'a str,
    source: Option<&'a str>,
    units: UnitSystem,
    models: Vec<ModesModelJson>,
}

fn modes_command(args: &ModesArgs) -> Result<String, Failure> {
    use phugoid::modes::{self, InitialCondition};
    let aircraft = load_aircraft(&args.model.file)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let mut models = prepared_models(&aircraft, &args.model, Form::Dimensional)?;
    if let Some(name) = &args.model_name {
        models.retain(|m| &m.name == name);
        if models.is_empty() {
            return Err(Failure::input(format!(
                "no model named {name:?} in the file"
            )));
        }
    }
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
    let mut tables: Vec<Vec<phugoid::report::DataTable>> = vec![Vec::new(); 5];
    let mut json = Vec::new();
    for ss in &models {
        let analysis = modes::analyze(ss).map_err(Failure::analysis)?;
        for w in &analysis.warnings {
            eprintln!("warning: {}", w.message);
        }
        let mut approximations = Vec::new();
        if args.approximations {
            let (num, warns) = modes::numerical_approximations(ss, &analysis);
            for w in &warns {
                eprintln!("warning: {}", w.message);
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
                let r = modes::initial_condition_response(ss, s, args.duration, args.dt)
                    .map_err(Failure::input)?;
                for w in &r.warnings {
                    eprintln!("warning: {}", w.message);
                }
                Some(r)
            }
            None => None,
        };
        tables[0].push(modes::modes_table(&analysis));
        if args.eigenvectors {
            tables[1].push(modes::eigenvector_table(&analysis, scaling.as_ref()));
        }
        if args.sensitivity {
            tables[2].push(modes::sensitivity_table(&analysis));
        }
        if args.approximations {
            tables[3].push(modes::approximation_table(&analysis, &approximations));
        }
        if let Some(r) = &response {
            tables[4].push(modes::response_table(r));
        }
        json.push(ModesModelJson {
            analysis,
            approximations,
            response,
        });
    }
    match args.model.format {
        Format::Table => {
            let heading = flight_condition_line(&aircraft, units);
            let all: Vec<_> = tables.into_iter().flatten().collect();
            Ok(format!("{heading}\n\n{}", report::render_tables(&all)))
        }
        Format::Csv => {
            // One flat table: the modes, or the single detail table asked for.
            let detail: Vec<usize> = (1..5).filter(|&i| !tables[i].is_empty()).collect();
            let pick = match detail.as_slice() {
                [] => 0,
                [one] => *one,
                _ => {
                    return Err(Failure::input(
                        "--format csv writes one table: choose one of --eigenvectors, \
                         --sensitivity, --approximations, --response",
                    ));
                }
            };
            let group = &tables[pick];
            let mut flat = group[0].clone();
            for t in &group[1..] {
                if t.columns != flat.columns {
                    return Err(Failure::input(
                        "the models have different states: use --model-name to choose one for CSV",
                    ));
                }
                flat.rows.extend(t.rows.iter().cloned());
            }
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
