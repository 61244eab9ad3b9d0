//! `phugoid trim`: trim a nonlinear model for a steady flight condition (or a sweep of them),
//! print the state, controls, derived quantities and residuals, and optionally the linear
//! model at the trim.

use clap::Args;
use serde::Serialize;

use super::{Failure, choice, quantity, value_list};
use phugoid::flight_condition::TrimRequest;
use phugoid::report::{self, Format};
use phugoid::trim::{self, Trim};
use phugoid::units::{Quantity, UnitSystem, ValueList};

#[derive(Args)]
pub struct TrimArgs {
    /// Aircraft definition (TOML) with a nonlinear model or derivatives, e.g. aircraft/f16.toml.
    pub file: std::path::PathBuf,
    /// True airspeed, e.g. 502ft/s, 150m/s, 300kt; a comma-separated list or a range
    /// START..END:STEP (130ft/s..800ft/s:10ft/s) sweeps. Default: the file's reference.
    #[arg(long, value_name = "V[,V...]", allow_hyphen_values = true, value_parser = value_list)]
    pub speed: Option<ValueList>,
    /// Mach number instead of the airspeed (list allowed).
    #[arg(long, value_name = "M[,M...]", value_parser = value_list)]
    pub mach: Option<ValueList>,
    /// Altitude, e.g. 10000ft, 3km (list allowed). Default: the file's reference, else 0.
    #[arg(long, value_name = "H[,H...]", allow_hyphen_values = true, value_parser = value_list)]
    pub altitude: Option<ValueList>,
    /// Flight-path angle (climb > 0), e.g. 3deg. Default 0 (level) unless --throttle is given.
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pub gamma: Option<Quantity>,
    /// Bank angle of a steady balanced turn, e.g. 30deg.
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pub bank: Option<Quantity>,
    /// Turn rate of a steady balanced turn, e.g. 5deg/s.
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pub turn_rate: Option<Quantity>,
    /// Load factor n = L/W of a turn (or, with --pull-up, of a pull-up).
    #[arg(long)]
    pub load_factor: Option<f64>,
    /// Pitch rate of a steady pull-up (negative: push-over), e.g. 3deg/s; implies --pull-up.
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pub pitch_rate: Option<Quantity>,
    /// Steady pull-up or push-over (with --load-factor or --pitch-rate).
    #[arg(long)]
    pub pull_up: bool,
    /// Sideslip of a steady-heading sideslip (bank free), e.g. 5deg.
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pub beta: Option<Quantity>,
    /// Rudder held at this deflection (sideslip and bank free), e.g. 10deg.
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pub rudder: Option<Quantity>,
    /// Make an engine inoperative for this run (engine name in the file; derivative models
    /// have one engine, `engine`). Repeatable.
    #[arg(long, value_name = "ENGINE")]
    pub engine_out: Vec<String>,
    /// Straight flight with zero sideslip and free bank, but |bank| at most this (e.g. 5deg);
    /// beyond it the bank is held at the limit and sideslip is free (Durham ch. 7 problem 5).
    #[arg(long, value_parser = quantity)]
    pub bank_limit: Option<Quantity>,
    /// Throttle held at this setting (0-1): the flight-path angle becomes free.
    #[arg(long)]
    pub throttle: Option<f64>,
    /// Fix a trim variable: alpha, beta, bank, theta, turn-rate, pitch-rate, airspeed or a
    /// control name, e.g. --fix theta=0deg --fix aileron=0deg.
    #[arg(long, value_name = "VAR=VALUE", allow_hyphen_values = true)]
    pub fix: Vec<String>,
    /// Free a trim variable (same names as --fix, and `gamma` to drop the flight-path
    /// constraint), e.g. --fix theta=0deg --free gamma.
    #[arg(long, value_name = "VAR")]
    pub free: Vec<String>,
    /// Override any quantity of the aircraft file for this run, e.g.
    /// --set nonlinear.x_cg_cbar=0.40 or --set nonlinear.engines.left.operating=false.
    #[arg(long, value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Also print the linear model at the trim (numerical linearization).
    #[arg(long)]
    pub linearize: bool,
    /// Modes of the linearized trim (eigenvalues, frequency, damping, identification), as
    /// `phugoid modes` prints them.
    #[arg(long)]
    pub modes: bool,
    /// With --linearize: the full coupled model instead of the longitudinal/lateral blocks.
    #[arg(long)]
    pub full_model: bool,
    /// Output units; default: the aircraft file's.
    #[arg(long, value_parser = choice::<UnitSystem>(), ignore_case = true)]
    pub units: Option<UnitSystem>,
    /// Output format.
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
}

impl TrimArgs {
    /// The trim condition the flags describe, for the library to resolve.
    pub fn request(&self) -> TrimRequest {
        TrimRequest {
            speed: self.speed.clone(),
            mach: self.mach.clone(),
            altitude: self.altitude.clone(),
            gamma: self.gamma,
            bank: self.bank,
            turn_rate: self.turn_rate,
            load_factor: self.load_factor,
            pitch_rate: self.pitch_rate,
            pull_up: self.pull_up,
            beta: self.beta,
            rudder: self.rudder,
            bank_limit: self.bank_limit,
            throttle: self.throttle,
            fix: self
                .fix
                .iter()
                .map(|f| {
                    let (k, v) = f.split_once('=').unwrap_or((f.as_str(), ""));
                    (k.trim().to_string(), v.trim().to_string())
                })
                .collect(),
            free: self.free.clone(),
            engine_out: self.engine_out.clone(),
        }
    }
}

/// `--set KEY=VALUE` pairs.
pub fn overrides(set: &[String]) -> Result<Vec<(String, String)>, Failure> {
    set.iter()
        .map(|kv| {
            kv.split_once('=')
                .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                .ok_or_else(|| Failure::input(format!("--set {kv}: expected KEY=VALUE")))
        })
        .collect()
}

#[derive(Serialize)]
struct TrimJson<'a> {
    aircraft: &'a str,
    units: UnitSystem,
    trims: Vec<TrimEntry<'a>>,
}

#[derive(Serialize)]
struct TrimEntry<'a> {
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    message: Option<String>,
    /// Quantities in the output units (names as the CSV columns).
    #[serde(skip_serializing_if = "Option::is_none")]
    quantities: Option<std::collections::BTreeMap<String, f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    residuals: Option<&'a [trim::Residual]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    free: Option<&'a [String]>,
    /// Where the trim leaves the domain of the aerodynamic data.
    #[serde(skip_serializing_if = "Option::is_none")]
    warnings: Option<&'a [trim::TrimWarning]>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    models: Vec<report::StateSpaceJson<'a>>,
    /// The modal analysis of each model (`--modes`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    modes: Vec<phugoid::modes::ModalAnalysis>,
}

pub fn run(args: &TrimArgs) -> Result<String, Failure> {
    for f in &args.fix {
        if !f.contains('=') {
            return Err(Failure::input(format!("--fix {f}: expected VAR=VALUE")));
        }
    }
    let aircraft = super::load_aircraft(&args.file, &overrides(&args.set)?)?;
    let (model, specs) = args.request().resolve(&aircraft).map_err(Failure::of)?;
    let model = &model;
    let fu = aircraft.units;
    let units = args.units.unwrap_or(fu);
    let results = trim::sweep(model, &specs);
    for t in results.iter().flatten() {
        for n in &t.notes {
            eprintln!("note: {n}");
        }
        for w in &t.warnings {
            eprintln!("warning: {w}");
        }
    }
    let failures: Vec<String> = results
        .iter()
        .filter_map(|r| r.as_ref().err().map(ToString::to_string))
        .collect();
    let linear_models = |t: &Trim| -> Result<Vec<phugoid::state_space::StateSpace>, Failure> {
        let m = trim::linearize::trim_models(
            model,
            t,
            if args.full_model {
                trim::linearize::Shape::Full
            } else {
                trim::linearize::Shape::Blocks
            },
            units,
        )
        .map_err(Failure::analysis)?;
        if m.models.len() == 2 && m.coupling > 1e-9 {
            eprintln!(
                "note: the longitudinal and lateral blocks are coupled (largest relative \
                 coupling {:.1e}, e.g. engine angular momentum); --full-model shows it",
                m.coupling
            );
        }
        Ok(m.models)
    };
    // For modes, the states nothing depends on (north, east, ψ) leave a full model, as in
    // `phugoid modes --trim`, so both commands identify the same modes.
    let modal_models = |t: &Trim| -> Result<Vec<phugoid::state_space::StateSpace>, Failure> {
        Ok(linear_models(t)?
            .into_iter()
            .map(|ss| phugoid::linear::without_ignorable_states(&ss).0)
            .collect())
    };
    let out = match args.format {
        Format::Table => {
            let mut out = String::new();
            for t in results.iter().flatten() {
                out.push_str(&format!("{}\n\n", aircraft.name));
                let mut tables = vec![
                    report::trim::trim_table(t, model, units),
                    report::trim::residual_table(t),
                ];
                if args.linearize || args.modes {
                    for ss in linear_models(t)? {
                        if args.linearize {
                            tables.extend(report::state_space_tables(
                                &ss,
                                "at trim, body axes (numerical linearization)",
                            ));
                        }
                        if args.modes {
                            let reduced = phugoid::linear::without_ignorable_states(&ss).0;
                            let a = phugoid::modes::analyze(&reduced).map_err(Failure::of)?;
                            tables.push(phugoid::report::modes::modes_table(&a));
                        }
                    }
                }
                out.push_str(&report::render_tables(&tables));
                out.push('\n');
            }
            out
        }
        Format::Csv if args.modes && args.linearize => {
            return Err(Failure::input(
                "--format csv writes one table: give --linearize or --modes, not both",
            ));
        }
        Format::Csv => {
            if args.modes {
                // One flat modes table: every model of every trim.
                let mut flat: Option<phugoid::report::DataTable> = None;
                for t in results.iter().flatten() {
                    for ss in modal_models(t)? {
                        let a = phugoid::modes::analyze(&ss).map_err(Failure::of)?;
                        let table = phugoid::report::modes::modes_table(&a);
                        match &mut flat {
                            None => flat = Some(table),
                            Some(f) => f.rows.extend(table.rows),
                        }
                    }
                }
                match flat {
                    Some(f) => report::render_csv(&f).map_err(Failure::analysis)?,
                    None => String::new(),
                }
            } else if args.linearize {
                let mut models = Vec::new();
                for t in results.iter().flatten() {
                    models.extend(linear_models(t)?);
                }
                report::render_csv(&report::state_space_csv(&models)).map_err(Failure::analysis)?
            } else {
                report::render_csv(&report::trim::sweep_table(&results, model, units))
                    .map_err(Failure::analysis)?
            }
        }
        Format::Json => {
            let mut all_models = Vec::new();
            let mut all_modes = Vec::new();
            for r in &results {
                let models = match r {
                    Ok(t) if args.linearize || args.modes => linear_models(t)?,
                    _ => Vec::new(),
                };
                let mut modes = Vec::new();
                if args.modes {
                    for ss in &models {
                        let reduced = phugoid::linear::without_ignorable_states(ss).0;
                        modes.push(phugoid::modes::analyze(&reduced).map_err(Failure::of)?);
                    }
                }
                all_modes.push(modes);
                all_models.push(if args.linearize { models } else { Vec::new() });
            }
            let trims = results
                .iter()
                .zip(all_models.iter().zip(all_modes))
                .map(|(r, (models, modes))| match r {
                    Ok(t) => TrimEntry {
                        status: "ok",
                        message: None,
                        quantities: Some(
                            report::trim::quantities(t, model, units)
                                .into_iter()
                                .collect(),
                        ),
                        residuals: Some(&t.residuals),
                        free: Some(&t.free),
                        warnings: Some(&t.warnings),
                        models: models.iter().map(report::StateSpaceJson::new).collect(),
                        modes,
                    },
                    Err(e) => TrimEntry {
                        status: "failed",
                        message: Some(e.to_string()),
                        quantities: None,
                        residuals: None,
                        free: None,
                        warnings: None,
                        models: Vec::new(),
                        modes: Vec::new(),
                    },
                })
                .collect();
            report::render_json(&TrimJson {
                aircraft: &aircraft.name,
                units,
                trims,
            })
            .map_err(Failure::analysis)?
        }
    };
    if failures.is_empty() {
        Ok(out)
    } else {
        // Data for the conditions that trimmed go to the output; the failure, with its
        // residuals, to stderr; the exit code is 2 when every failure is the request's
        // (contradictory or over-constrained flags), 1 otherwise.
        let all_input = results
            .iter()
            .filter_map(|r| r.as_ref().err())
            .all(|e| phugoid::error::Classify::kind(e) == phugoid::error::ErrorKind::Input);
        let fail = if all_input {
            Failure::input
        } else {
            Failure::analysis
        };
        Err(fail(if failures.len() == 1 {
            failures[0].clone()
        } else {
            format!(
                "{} of {} trims failed; first: {}",
                failures.len(),
                results.len(),
                failures[0]
            )
        })
        .with_partial(out))
    }
}
