//! `phugoid transfer`: transfer functions, zeros, steady states, Bode, margins and time
//! responses (Durham §9.5, §10.1.5, §10.2.5, app. D). Parsing and dispatch only: every
//! number comes from `phugoid::transfer`.

use clap::Args;
use serde::Serialize;

use super::{
    Failure, ModelArgs, choice, finite, flight_condition_line, load_models, model_time, quantity,
    single_detail, stack_tables,
};
use phugoid::linear::Form;
use phugoid::report::{self, DataTable, Format};
use phugoid::state_space::StateSpace;
use phugoid::transfer::{self, Method, Options, SteadyState, TransferSet, faddeev, freq, time};
use phugoid::units::{Dimension, Quantity, UnitSystem, parse_in_unit};

#[derive(Args)]
pub struct TransferArgs {
    #[command(flatten)]
    model: ModelArgs,
    /// Analyse only the model with this name (e.g. longitudinal, lateral).
    #[arg(long)]
    model_name: Option<String>,
    /// Input(s) to use (repeat or comma-separate); default: all. Models without any of
    /// them are skipped, so `--input elevator` selects the longitudinal model.
    #[arg(long, value_delimiter = ',')]
    input: Vec<String>,
    /// Output(s): state names, or gamma (theta - alpha), nz (normal load factor at the c.g.),
    /// nz_pilot (at --pilot-x), hdot (rate of climb); default: every state.
    #[arg(long, value_delimiter = ',')]
    output: Vec<String>,
    /// Add a geared input NAME = k1*input1 + k2*input2, e.g. the M2-F2 aileron-rudder
    /// interconnect `ari=aileron-0.423*rudder` (Durham §12.2.4). Repeatable.
    #[arg(long, value_name = "NAME=EXPR", allow_hyphen_values = true)]
    combine: Vec<String>,
    /// How numerators and zeros are computed.
    #[arg(long, value_parser = choice::<Method>(), ignore_case = true, default_value = "state-space")]
    method: Method,
    /// Show complex pairs as (s^2 + 2 zeta wn s + wn^2) instead of (s + a ± jb).
    #[arg(long)]
    quadratic: bool,
    /// Relative distance |z - p|/|p| below which a zero "nearly cancels" a mode.
    #[arg(long, default_value_t = 0.1, value_parser = finite)]
    cancellation_tol: f64,
    /// Pilot station ahead of the c.g. (for nz_pilot), e.g. 15ft; bare numbers in the output
    /// length unit.
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pilot_x: Option<Quantity>,
    /// Reference airspeed (needed by nz, hdot for state-space files), e.g. 446.6ft/s; bare
    /// numbers in the output speed unit.
    #[arg(long, value_parser = quantity)]
    airspeed: Option<Quantity>,
    /// Show the resolvent [sI - A]^-1 = C(s)/d(s) by Faddeev-LeVerrier (Durham app. D).
    #[arg(long)]
    resolvent: bool,
    /// Steady states after a step of this size in each chosen input (final-value theorem),
    /// in the input's unit or with a deg/rad suffix, e.g. 0.1 or -1deg.
    #[arg(long, value_name = "SIZE", allow_hyphen_values = true)]
    steady_state: Option<String>,
    /// Bode magnitude (dB) and unwrapped phase (deg) on a log grid.
    #[arg(long)]
    bode: bool,
    /// Gain and phase margins of each loop L = k g (negative feedback).
    #[arg(long)]
    margins: bool,
    /// Pitch-attitude bandwidth and phase delay of each response (MIL-STD-1797A 4.2.1.2,
    /// the alternative short-term pitch criterion): omega_180, the phase (-135 deg) and gain
    /// (6 dB above the gain at omega_180) bandwidths, and tau_p, found from the transfer
    /// function above 3x the phugoid frequency (or above --freq-min).
    #[arg(long)]
    bandwidth: bool,
    /// Loop gain k for --margins (e.g. -1 for a negative transfer function).
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true, value_parser = finite)]
    loop_gain: f64,
    /// Lowest frequency of the grid, e.g. 0.01Hz or 0.1 (bare: rad per time unit); default: a
    /// decade below the roots.
    #[arg(long, value_parser = quantity)]
    freq_min: Option<Quantity>,
    /// Highest frequency of the grid (as --freq-min); default: a decade above the roots.
    #[arg(long, value_parser = quantity)]
    freq_max: Option<Quantity>,
    /// Number of frequencies (log-spaced).
    #[arg(long, default_value_t = 200)]
    points: usize,
    /// Time response: `step`, `impulse`, or a CSV file of input samples (header t,NAME,...).
    #[arg(long, value_name = "step|impulse|FILE")]
    response: Option<String>,
    /// Size of the step or area of the impulse (input unit, or with a deg/rad suffix).
    #[arg(long, default_value = "1", allow_hyphen_values = true)]
    amplitude: String,
    /// Duration of a step or impulse response, e.g. 60s (bare: the model's time unit).
    #[arg(long, default_value = "10", value_parser = quantity)]
    duration: Quantity,
    /// Time step of a step or impulse response, e.g. 0.01s (bare: the model's time unit).
    #[arg(long, default_value = "0.05", value_parser = quantity)]
    dt: Quantity,
    /// Limit an input of the time response: NAME=MIN:MAX, e.g. elevator=-5deg:5deg (bare
    /// numbers in the input's unit). Repeatable.
    #[arg(long, value_name = "NAME=MIN:MAX", allow_hyphen_values = true)]
    limit: Vec<String>,
    /// Write an SVG figure: the pole-zero map of each model, with Bode magnitude and phase
    /// (--bode) and the time response (--response) when asked for.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<std::path::PathBuf>,
}

#[derive(Serialize)]
struct ModelJson {
    transfer_functions: TransferSet,
    #[serde(skip_serializing_if = "Option::is_none")]
    resolvent: Option<faddeev::ResolventJson>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    steady_states: Vec<SteadyState>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    bode: Vec<freq::FrequencyResponse>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    margins: Vec<freq::Margins>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    bandwidth: Vec<transfer::bandwidth::Bandwidth>,
    #[serde(skip_serializing_if = "Option::is_none")]
    response: Option<phugoid::state_space::TimeResponse>,
    /// Actuator limits reached by the closed-loop response.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    saturation_events: Vec<phugoid::control::saturation::SaturationEvent>,
}

#[derive(Serialize)]
struct TransferJson<'a> {
    aircraft: &'a str,
    source: Option<&'a str>,
    units: UnitSystem,
    models: Vec<ModelJson>,
}

fn parse_limit(text: &str) -> Result<(String, String, String), Failure> {
    let bad = || {
        Failure::input(format!(
            "--limit {text:?}: expected NAME=MIN:MAX, e.g. elevator=-5deg:5deg"
        ))
    };
    let (name, range) = text.split_once('=').ok_or_else(bad)?;
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    Ok((name.trim().to_string(), lo.to_string(), hi.to_string()))
}

/// The limits of one input, in its unit: finite, MIN < MAX.
fn limit_in_unit(text: (&str, &str), name: &str, unit: &str) -> Result<(f64, f64), Failure> {
    let value = |t: &str| {
        parse_in_unit(t, unit).map_err(|e| Failure::input(format!("--limit {name}: {e}")))
    };
    let (lo, hi) = (value(text.0)?, value(text.1)?);
    if lo >= hi {
        return Err(Failure::input(format!(
            "--limit {name}={}:{}: need MIN < MAX",
            text.0, text.1
        )));
    }
    Ok((lo, hi))
}

pub fn run(args: &TransferArgs) -> Result<String, Failure> {
    let (aircraft, prepared) = load_models(&args.model, Form::Dimensional)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let actuators = prepared.actuators.clone();
    let in_output_units = |q: &Option<Quantity>, what: &str, d: Dimension| {
        q.map(|q| {
            q.to_si(d, units)
                .map(|si| units.value_from_si(si, d))
                .map_err(|e| Failure::input(format!("{what}: {e}")))
        })
        .transpose()
    };
    let airspeed = in_output_units(&args.airspeed, "--airspeed", Dimension::Speed)?;
    if airspeed.is_some_and(|v| v <= 0.0) {
        return Err(Failure::input("--airspeed: must be positive"));
    }
    let pilot_x = in_output_units(&args.pilot_x, "--pilot-x", Dimension::Length)?;
    let ctx = prepared.output_context(&aircraft, units, airspeed, pilot_x);
    let mut models = super::named_models(prepared.models, args.model_name.as_deref())?;
    super::apply_combinations(&mut models, &args.combine)?;
    let opts = Options {
        method: args.method,
        cancellation_tol: args.cancellation_tol,
    };
    if !(args.cancellation_tol.is_finite() && args.cancellation_tol >= 0.0) {
        return Err(Failure::input(
            "--cancellation-tol must be finite and non-negative",
        ));
    }
    let limits: Vec<(String, String, String)> = args
        .limit
        .iter()
        .map(|l| parse_limit(l))
        .collect::<Result<_, _>>()?;

    // Which models, inputs and outputs.
    let mut chosen: Vec<(StateSpace, Vec<usize>, Vec<transfer::Output>)> = Vec::new();
    let mut inputs_seen = vec![false; args.input.len()];
    let mut outputs_seen = vec![false; args.output.len()];
    let mut last_output_error = None;
    for m in &models {
        if m.inputs.is_empty() {
            continue;
        }
        let names: Vec<String> = args
            .input
            .iter()
            .enumerate()
            .filter(|(_, n)| m.inputs.iter().any(|s| &s.name == *n))
            .map(|(k, n)| {
                inputs_seen[k] = true;
                n.clone()
            })
            .collect();
        if !args.input.is_empty() && names.is_empty() {
            continue;
        }
        let inputs = transfer::select_inputs(m, &names).map_err(Failure::of)?;
        let outputs = if args.output.is_empty() {
            transfer::select_outputs(m, &[], &ctx).map_err(Failure::of)?
        } else {
            let mut outs = Vec::new();
            for (k, n) in args.output.iter().enumerate() {
                match transfer::output(m, n, &ctx) {
                    Ok(o) => {
                        outputs_seen[k] = true;
                        outs.push(o);
                    }
                    Err(e) => last_output_error = Some(e),
                }
            }
            if outs.is_empty() {
                continue;
            }
            outs
        };
        chosen.push((m.clone(), inputs, outputs));
    }
    if let Some(k) = inputs_seen.iter().position(|s| !s) {
        let all: Vec<&str> = models
            .iter()
            .flat_map(|m| m.inputs.iter().map(|s| s.name.as_str()))
            .collect();
        return Err(Failure::input(format!(
            "no model has an input named {:?} (inputs: {})",
            args.input[k],
            all.join(", ")
        )));
    }
    if let Some(k) = outputs_seen.iter().position(|s| !s) {
        return Err(match last_output_error {
            Some(e) => Failure::input(e),
            None => Failure::input(format!("no model has an output named {:?}", args.output[k])),
        });
    }
    if chosen.is_empty() {
        return Err(Failure::input(
            "the file has no model with inputs: no transfer functions",
        ));
    }
    if args.response.is_some() && chosen.len() > 1 {
        return Err(Failure::input(
            "--response needs one model: choose it with --input or --model-name",
        ));
    }

    let mut tables: Vec<Vec<DataTable>> = vec![Vec::new(); 7];
    let mut json = Vec::new();
    for (ss, inputs, outputs) in &chosen {
        let set = transfer::transfer_functions(ss, inputs, outputs, &opts).map_err(Failure::of)?;
        for w in &set.warnings {
            eprintln!("warning: {w}");
        }
        tables[0].extend(phugoid::report::transfer::transfer_tables(
            &set,
            args.quadratic,
        ));
        let resolvent = if args.resolvent {
            let r = faddeev::resolvent(&ss.a);
            if args.model.format == Format::Csv {
                tables[1].push(phugoid::report::transfer::resolvent_csv(ss, &r));
            } else {
                tables[1].push(phugoid::report::transfer::resolvent_table(ss, &r));
            }
            Some(faddeev::ResolventJson {
                model: ss.name.clone(),
                states: ss.states.iter().map(|s| s.name.clone()).collect(),
                numerators: (0..ss.n_states())
                    .map(|i| (0..ss.n_states()).map(|j| r.entry(i, j)).collect())
                    .collect(),
                denominator: r.d.clone(),
                residual: r.residual,
            })
        } else {
            None
        };
        let mut steady_states = Vec::new();
        if let Some(size) = &args.steady_state {
            for &j in inputs {
                let step = parse_in_unit(size, &ss.inputs[j].unit)
                    .map_err(|e| Failure::input(format!("--steady-state: {e}")))?;
                let s = transfer::steady_state(&set, &ss.inputs[j].name, step)
                    .map_err(Failure::input)?;
                for w in &s.warnings {
                    eprintln!("warning: {w}");
                }
                steady_states.push(s);
            }
            tables[2].push(phugoid::report::transfer::steady_state_table(
                &steady_states,
            ));
        }
        let fns: Vec<&transfer::TransferFunction> =
            set.functions.iter().filter(|f| f.gain != 0.0).collect();
        let (lo, hi) = freq::default_range(&fns);
        let lo = match &args.freq_min {
            Some(q) => model_time(q, "--freq-min", &ss.time_unit, Dimension::Frequency)?,
            None => lo,
        };
        let hi = match &args.freq_max {
            Some(q) => model_time(q, "--freq-max", &ss.time_unit, Dimension::Frequency)?,
            None => hi,
        };
        let mut bode = Vec::new();
        if args.bode {
            let grid = freq::log_grid(lo, hi, args.points).map_err(Failure::input)?;
            for f in &fns {
                bode.push(freq::bode(f, &grid).map_err(Failure::analysis)?);
            }
            tables[3].push(phugoid::report::transfer::bode_table(
                &ss.name,
                &ss.time_unit,
                &bode,
            ));
        }
        let mut margins = Vec::new();
        if args.margins {
            freq::log_grid(lo, hi, 2).map_err(Failure::input)?;
            for f in &fns {
                let mut m = freq::margins(f, args.loop_gain, lo, hi).map_err(Failure::input)?;
                let input = ss.inputs.iter().position(|s| s.name == f.input.name);
                let out = outputs.iter().find(|o| o.signal.name == f.output.name);
                if let (Some(j), Some(o)) = (input, out) {
                    let closed = transfer::nyquist::closed_loop_poles(ss, j, o, args.loop_gain)
                        .map_err(Failure::analysis)?;
                    let st = transfer::nyquist::loop_stability(f, args.loop_gain, &closed);
                    if !st.agrees {
                        eprintln!(
                            "warning: {}/{}: the Nyquist count ({}) and the closed-loop \
                             eigenvalues (Z = {}, P = {}) do not satisfy Z = N + P",
                            f.output.name,
                            f.input.name,
                            st.encirclements
                                .map_or("none".to_string(), |n| n.to_string()),
                            st.closed_loop_unstable,
                            st.open_loop_unstable
                        );
                    }
                    m.stability = Some(st);
                }
                margins.push(m);
            }
            tables[4].push(phugoid::report::transfer::margins_table(
                &ss.name,
                &ss.time_unit,
                &margins,
            ));
        }
        let mut bandwidth = Vec::new();
        if args.bandwidth {
            let from = match &args.freq_min {
                Some(_) => lo,
                None => bandwidth_start(&set).unwrap_or(lo),
            };
            let top = hi.max(100.0 * from);
            use phugoid::state_space::SignalKind::{Bank, FlightPathAngle, Heading, PitchAttitude};
            let attitudes: Vec<_> = fns
                .iter()
                .filter(|f| {
                    matches!(
                        f.output.kind,
                        PitchAttitude | FlightPathAngle | Bank | Heading
                    )
                })
                .collect();
            if attitudes.is_empty() {
                return Err(Failure::input(format!(
                    "--bandwidth is a criterion on attitude responses: choose an output among \
                     theta, gamma, phi or psi of the {} model",
                    ss.name
                )));
            }
            for f in attitudes {
                bandwidth
                    .push(transfer::bandwidth::bandwidth(f, from, top).map_err(Failure::input)?);
            }
            tables[5].push(phugoid::report::transfer::bandwidth_table(
                &ss.name,
                &ss.time_unit,
                &bandwidth,
            ));
        }
        let mut saturation_events = Vec::new();
        let response = match &args.response {
            None => None,
            Some(kind) => {
                let lim: Vec<Option<(f64, f64)>> = inputs
                    .iter()
                    .map(|&j| {
                        let s = &ss.inputs[j];
                        limits
                            .iter()
                            .find(|(n, _, _)| *n == s.name)
                            .map(|(n, lo, hi)| limit_in_unit((lo, hi), n, &s.unit))
                            .transpose()
                    })
                    .collect::<Result<_, _>>()?;
                if let Some((n, _, _)) = limits
                    .iter()
                    .find(|(n, _, _)| !inputs.iter().any(|&j| &ss.inputs[j].name == n))
                {
                    return Err(Failure::input(format!(
                        "--limit: {n:?} is not a chosen input"
                    )));
                }
                let excitation = match kind.as_str() {
                    "step" | "impulse" => {
                        if inputs.len() > 1 {
                            return Err(Failure::input(format!(
                                "--response {kind} drives one input: choose it with --input"
                            )));
                        }
                        let a = parse_in_unit(&args.amplitude, &ss.inputs[inputs[0]].unit)
                            .map_err(|e| Failure::input(format!("--amplitude: {e}")))?;
                        if kind == "step" {
                            time::Excitation::Step(a)
                        } else {
                            time::Excitation::Impulse(a)
                        }
                    }
                    path => {
                        let text = std::fs::read_to_string(path)
                            .map_err(|e| Failure::input(format!("--response {path}: {e}")))?;
                        let chosen_inputs: Vec<_> =
                            inputs.iter().map(|&j| ss.inputs[j].clone()).collect();
                        let (t, u) = time::parse_input_csv(&text, &chosen_inputs)
                            .map_err(|e| Failure::input(format!("{path}: {e}")))?;
                        time::Excitation::Samples { t, u }
                    }
                };
                let duration =
                    model_time(&args.duration, "--duration", &ss.time_unit, Dimension::Time)?;
                let dt = model_time(&args.dt, "--dt", &ss.time_unit, Dimension::Time)?;
                let limited = phugoid::control::saturation::limited_actuators(ss, &actuators);
                let r = if limited.is_empty() {
                    time::time_response(ss, inputs, outputs, &excitation, duration, dt, &lim)
                        .map_err(Failure::input)?
                } else {
                    if lim.iter().any(Option::is_some) {
                        return Err(Failure::input(
                            "--limit clips the reference; with actuator limits in the law, \
                             give the limits in the law only",
                        ));
                    }
                    let (r, events) = phugoid::control::saturation::saturating_response(
                        ss,
                        inputs,
                        outputs,
                        &excitation,
                        duration,
                        dt,
                        &limited,
                    )
                    .map_err(Failure::analysis)?;
                    eprintln!(
                        "note: closed-loop response with the law's actuator limits applied \
                         (fixed-step RK4); {} saturation event(s)",
                        events.len()
                    );
                    for e in &events {
                        use phugoid::control::saturation::LimitKind;
                        let what = match e.limit {
                            LimitKind::PositionMax => "its maximum position",
                            LimitKind::PositionMin => "its minimum position",
                            LimitKind::Rate => "its rate limit",
                        };
                        let per = if e.limit == LimitKind::Rate { "/s" } else { "" };
                        eprintln!(
                            "note: t = {:.4} {}: {} {} {what} ({:.6} deg{per})",
                            e.time,
                            ss.time_unit,
                            e.element,
                            if e.entered { "reaches" } else { "leaves" },
                            e.value.to_degrees()
                        );
                    }
                    saturation_events.extend(events);
                    r
                };
                for w in &r.warnings {
                    eprintln!("warning: {w}");
                }
                tables[6].push(phugoid::report::time_response_table(&r, "Time response"));
                Some(r)
            }
        };
        json.push(ModelJson {
            transfer_functions: set,
            resolvent,
            steady_states,
            bode,
            margins,
            bandwidth,
            response,
            saturation_events,
        });
    }

    if let Some(path) = &args.plot {
        let items: Vec<_> = json
            .iter()
            .map(|m| phugoid::plot::TransferPlot {
                set: &m.transfer_functions,
                bode: &m.bode,
                response: m.response.as_ref(),
            })
            .collect();
        let svg = phugoid::plot::transfer_figure(&items).map_err(Failure::of)?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    match args.model.format {
        Format::Table => {
            let heading = flight_condition_line(&aircraft, units);
            let all: Vec<DataTable> = tables.into_iter().flatten().collect();
            Ok(format!("{heading}\n\n{}", report::render_tables(&all)))
        }
        Format::Csv => {
            let detail = single_detail(
                &tables,
                "--resolvent, --steady-state, --bode, --margins, --response, --bandwidth",
            )?;
            let flat = match detail {
                None => phugoid::report::transfer::transfer_csv(
                    &json
                        .iter()
                        .map(|m| m.transfer_functions.clone())
                        .collect::<Vec<_>>(),
                ),
                Some(i) => stack_tables(&tables[i])?,
            };
            report::render_csv(&flat).map_err(Failure::analysis)
        }
        Format::Json => report::render_json(&TransferJson {
            aircraft: &aircraft.name,
            source: aircraft.source.as_deref(),
            units,
            models: json,
        })
        .map_err(Failure::analysis),
    }
}

/// Where the bandwidth search starts by default: three times the phugoid's natural
/// frequency, above which a pitch-attitude response is its short-term part (None without
/// an identified phugoid).
fn bandwidth_start(set: &TransferSet) -> Option<f64> {
    let phugoid = set.modes.iter().find(|m| m.name == "phugoid")?;
    let wn = phugoid
        .roots
        .iter()
        .map(|&i| set.poles[i].complex().norm())
        .fold(0.0_f64, f64::max);
    (wn > 0.0).then_some(3.0 * wn)
}
