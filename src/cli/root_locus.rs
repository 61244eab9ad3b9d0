//! `phugoid root-locus`: the closed-loop roots of one loop u = k y + r as the gain varies
//! (Durham §12.2), with the gains read off it. Parsing and rendering only: every number
//! comes from `phugoid::control::locus`.

use clap::Args;
use serde::Serialize;

use super::{Failure, ModelArgs, choice, finite, flight_condition_line, load_models};
use phugoid::control::ControlError;
use phugoid::control::locus::{
    self, Gains, LocusError, LocusParams, Loop, RootLocus, Selection, Sign, Target,
};
use phugoid::linear::Form;
use phugoid::report::{self, Format};
use phugoid::units::{Range, UnitSystem};

#[derive(Args)]
pub struct RootLocusArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Use only the model with this name (e.g. longitudinal, lateral).
    #[arg(long)]
    model_name: Option<String>,
    /// The input u of the loop (one), e.g. elevator.
    #[arg(long)]
    input: String,
    /// The output y of the loop (one): a state, or gamma, nz, nz_pilot, hdot as in `transfer`.
    #[arg(long)]
    output: String,
    /// Add a geared input NAME = k1*input1 + k2*input2 (as in `transfer`), e.g.
    /// ari=aileron-0.423*rudder. Repeatable.
    #[arg(long, value_name = "NAME=EXPR", allow_hyphen_values = true)]
    combine: Vec<String>,
    /// Gains: FROM..TO (adaptive steps) or FROM..TO:STEP (exactly those); default 0 to a
    /// gain at which the far roots are ten times the size of the pole-zero pattern.
    #[arg(long, value_name = "FROM..TO[:STEP]", allow_hyphen_values = true)]
    gain: Option<String>,
    /// positive: u = k y + r (Durham Fig. 12.3); negative: u = -k y + r (MATLAB rlocus).
    #[arg(long, value_parser = choice::<Sign>(), ignore_case = true, default_value = "positive")]
    sign: Sign,
    /// The gain placing a root nearest this point, e.g. "-2+2j" (MATLAB rlocfind). Repeatable.
    #[arg(long, value_name = "POINT", allow_hyphen_values = true)]
    at: Vec<String>,
    /// The gains at which a root has this damping ratio. Repeatable.
    #[arg(long, value_parser = finite, allow_hyphen_values = true)]
    zeta: Vec<f64>,
    /// The gains at which a root has this natural frequency (rad per model time unit).
    #[arg(long, value_parser = finite)]
    wn: Vec<f64>,
    /// The gains at which a real root has this time constant (model time unit).
    #[arg(long, value_parser = finite)]
    tau: Vec<f64>,
    /// Keep only the gains at which the root meeting --zeta/--wn/--tau/--at belongs to this
    /// mode, as `phugoid modes` names it (e.g. "short period", phugoid).
    #[arg(long, value_name = "NAME")]
    mode: Option<String>,
    /// Write an SVG figure: branches, poles, zeros, asymptotes, zeta and wn grid, selections.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<std::path::PathBuf>,
}

#[derive(Serialize)]
struct LocusJson<'a> {
    aircraft: &'a str,
    source: Option<&'a str>,
    units: UnitSystem,
    root_locus: &'a RootLocus,
    selections: &'a [Selection],
}

/// `FROM..TO` or `FROM..TO:STEP`.
fn parse_gains(text: &str) -> Result<Gains, Failure> {
    let bad = |why: &str| Failure::input(format!("--gain {text:?}: {why}"));
    let (from, rest) = text
        .split_once("..")
        .ok_or_else(|| bad("expected FROM..TO or FROM..TO:STEP, e.g. 0..2"))?;
    let (to, step) = match rest.split_once(':') {
        Some((t, s)) => (t, Some(s)),
        None => (rest, None),
    };
    let num = |s: &str| finite(s).map_err(|e| bad(&e));
    let (from, to) = (num(from)?, num(to)?);
    if from >= to {
        return Err(bad("the range is empty or inverted: need FROM < TO"));
    }
    match step {
        None => Ok(Gains::Range { from, to }),
        Some(s) => {
            let r = Range::new(from, to, num(s)?).map_err(|e| bad(&e.to_string()))?;
            Ok(Gains::List(r.values().collect()))
        }
    }
}

pub fn run(args: &RootLocusArgs) -> Result<String, Failure> {
    let gains = match &args.gain {
        Some(text) => parse_gains(text)?,
        None => Gains::Auto,
    };
    let mut targets = Vec::new();
    for a in &args.at {
        targets.push(Target::At(Target::parse_point(a).map_err(Failure::of)?));
    }
    targets.extend(args.zeta.iter().map(|z| Target::Zeta(*z)));
    targets.extend(args.wn.iter().map(|w| Target::Wn(*w)));
    targets.extend(args.tau.iter().map(|t| Target::Tau(*t)));
    let (aircraft, prepared) = load_models(&args.model, Form::Dimensional)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let ctx = prepared.output_context(&aircraft, units, None, None);
    let mut models = super::named_models(prepared.models, args.model_name.as_deref())?;
    super::apply_combinations(&mut models, &args.combine)?;
    // The model with the input (the longitudinal for elevator, the lateral for aileron).
    let with_input: Vec<_> = models
        .iter()
        .filter(|m| m.inputs.iter().any(|s| s.name == args.input))
        .collect();
    let ss = match with_input.first() {
        Some(m) => *m,
        None => models
            .first()
            .ok_or_else(|| Failure::input("the file has no models"))?,
    };
    let plant = Loop::new(ss, &args.input, &args.output, &ctx).map_err(|e| match e {
        // Name every model's inputs when none has the input.
        LocusError::Control(ControlError::UnknownInput { .. }) if with_input.is_empty() => {
            Failure::of(ControlError::unknown_input(&args.input, &models))
        }
        e => Failure::of(e),
    })?;
    let rl = locus::root_locus(&plant, args.sign, &gains, &LocusParams::default())
        .map_err(Failure::of)?;
    for w in &rl.warnings {
        eprintln!("warning: {w}");
    }
    let mut selections = Vec::new();
    for t in &targets {
        let mut found = locus::select(&rl, &plant, t).map_err(Failure::of)?;
        if let Some(name) = &args.mode {
            let name = name.to_lowercase();
            found.retain(|s| {
                s.modes
                    .get(s.branch)
                    .is_some_and(|m| m.to_lowercase().contains(&name))
            });
            if found.is_empty() {
                return Err(Failure::analysis(format!(
                    "no gain in {}..{} gives {t} on the {name} mode",
                    rl.gain_range.0, rl.gain_range.1
                )));
            }
        }
        selections.extend(found);
    }
    if let Some(path) = &args.plot {
        let svg = phugoid::plot::root_locus_figure(&rl, &selections).map_err(Failure::of)?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    match args.model.format {
        Format::Table => {
            let mut tables = report::root_locus::locus_tables(&rl);
            if !selections.is_empty() {
                tables.push(report::root_locus::selection_table(&rl, &selections));
            }
            Ok(format!(
                "{}\n\n{}\nEvery point of the locus: --format csv (one row per gain and branch).\n",
                flight_condition_line(&aircraft, units),
                report::render_tables(&tables)
            ))
        }
        Format::Csv => {
            let table = if selections.is_empty() {
                report::root_locus::locus_csv(&rl)
            } else {
                report::root_locus::selection_table(&rl, &selections)
            };
            report::render_csv(&table).map_err(Failure::analysis)
        }
        Format::Json => report::render_json(&LocusJson {
            aircraft: &aircraft.name,
            source: aircraft.source.as_deref(),
            units,
            root_locus: &rl,
            selections: &selections,
        })
        .map_err(Failure::analysis),
    }
}
