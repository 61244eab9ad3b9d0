//! `phugoid equivalent-system`: the low-order equivalent system of the pitch response of
//! the (augmented) aircraft (MIL-F-8785C 3.1.12, Durham §11.1.2); `--fit p,beta` the
//! lateral-directional one ([`super::equivalent_lateral`]).

use clap::Args;
use serde::Serialize;

use super::{Failure, ModelArgs, load_models, model_time, quantity};
use phugoid::flight_condition::{ModelOptions, prepare_models};
use phugoid::linear::Form;
use phugoid::quality::equivalent::{self, Options, PitchFit, setup};
use phugoid::report::{self, DataTable, Format, Value};
use phugoid::state_space::{SignalKind, StateSpace};
use phugoid::transfer::OutputContext;
use phugoid::units::{Dimension, Quantity};

#[derive(Args)]
pub struct EquivalentSystemArgs {
    #[command(flatten)]
    pub(super) model: ModelArgs,
    /// The pilot's input (the reference of the closed loop).
    #[arg(long, default_value = "elevator")]
    input: String,
    /// Responses fitted together: q alone, or q and n_z with a shared short period; p alone,
    /// or p and beta with a shared roll, spiral and Dutch roll (lateral-directional).
    #[arg(long, default_value = "q", value_parser = ["q", "q,nz", "p", "p,beta"])]
    pub(super) fit: String,
    /// The pilot's roll input of a lateral fit (p/δ_a).
    #[arg(long, default_value = "aileron")]
    pub(super) aileron_input: String,
    /// The pilot's yaw input of a lateral fit (β/δ_r).
    #[arg(long, default_value = "rudder")]
    pub(super) rudder_input: String,
    /// Lowest frequency of the fit, e.g. 0.1 or 0.1rad/s (bare: rad/s).
    #[arg(long, default_value = "0.1", value_parser = quantity)]
    pub(super) freq_min: Quantity,
    /// Highest frequency of the fit (as --freq-min).
    #[arg(long, default_value = "10", value_parser = quantity)]
    pub(super) freq_max: Quantity,
    /// Number of log-spaced frequencies.
    #[arg(long, default_value_t = 50)]
    pub(super) points: usize,
    /// Hold 1/T_θ2 at the airframe's value (the q/δ zero of the model before the laws).
    #[arg(long)]
    pub(super) fix_t_theta2: bool,
    /// Iteration cap of each start of the Levenberg–Marquardt fit.
    #[arg(long, default_value_t = 200)]
    pub(super) max_iterations: usize,
    /// Write an SVG figure: the high-order and fitted Bode magnitude and phase of each
    /// response overlaid, the mismatch shaded between them.
    #[arg(long, value_name = "FILE.svg")]
    pub(super) plot: Option<std::path::PathBuf>,
}

#[derive(Serialize)]
struct Json<'a> {
    aircraft: &'a str,
    model: &'a str,
    fit: &'a PitchFit,
}

/// The first model with a q state and the input.
pub fn pitch_model<'a>(models: &'a [StateSpace], input: &str) -> Result<&'a StateSpace, Failure> {
    models
        .iter()
        .find(|m| {
            m.state_index(SignalKind::PitchRate).is_some()
                && m.inputs.iter().any(|s| s.name == input)
        })
        .ok_or_else(|| {
            Failure::input(format!(
                "no model has a pitch rate state q and the input {input:?}"
            ))
        })
}

pub(super) fn options(args: &EquivalentSystemArgs) -> Result<Options, Failure> {
    let f = |q: &Quantity, what: &str| model_time(q, what, "s", Dimension::Frequency);
    Ok(Options {
        freq_min: f(&args.freq_min, "--freq-min")?,
        freq_max: f(&args.freq_max, "--freq-max")?,
        points: args.points,
        max_iterations: args.max_iterations,
        ..Options::default()
    })
}

/// The airframe's 1/T_θ2: the q/δ zero of the model without the laws.
fn airframe_zero(args: &ModelArgs, input: &str) -> Result<f64, Failure> {
    let (aircraft, trim) = args.trim.load(&args.file)?;
    let opts = ModelOptions {
        units: args.units,
        trim,
        ..Default::default()
    };
    let prepared = prepare_models(&aircraft, &opts).map_err(super::condition_failure)?;
    let ss = pitch_model(&prepared.models, input)?;
    let units = args.units.unwrap_or(aircraft.units);
    let ctx = prepared.output_context(&aircraft, units, None, None);
    let (q, _, phugoid) = setup::pitch_functions(ss, input, &ctx, false).map_err(Failure::of)?;
    setup::one_over_t_theta2(&q, &phugoid).ok_or_else(|| {
        Failure::input(format!(
            "--fix-t-theta2: q/{input} of the airframe has no real zero 1/T_theta2"
        ))
    })
}

/// Fit the pitch equivalent system of `ss` (fixing 1/T_θ2 when `fixed` is given).
pub fn fit(
    ctx: &OutputContext,
    ss: &StateSpace,
    input: &str,
    with_nz: bool,
    opts: &Options,
) -> Result<(PitchFit, Vec<equivalent::Response>), Failure> {
    let targets = equivalent::pitch_targets(ss, input, ctx, with_nz, opts).map_err(Failure::of)?;
    let fit = equivalent::fit_pitch(&targets, opts).map_err(Failure::of)?;
    for w in &fit.warnings {
        eprintln!("warning: {w}");
    }
    Ok((fit, targets))
}

/// The overlay figure of a fit.
fn figure(
    aircraft: &str,
    fit: &PitchFit,
    targets: &[equivalent::Response],
) -> Result<String, Failure> {
    let curves = equivalent::overlay(targets, fit);
    let overlays: Vec<phugoid::plot::Overlay> = targets
        .iter()
        .zip(curves)
        .map(
            |(t, [high_db, high_deg, fit_db, fit_deg])| phugoid::plot::Overlay {
                label: format!("{}/{}", t.output, t.input),
                freq: t.freq.clone(),
                high_db,
                high_deg,
                fit_db,
                fit_deg,
                mismatch: if t.is_q {
                    fit.mismatch_q
                } else {
                    fit.mismatch_nz.unwrap_or(fit.mismatch)
                },
            },
        )
        .collect();
    phugoid::plot::equivalent_figure(
        &format!("{aircraft}: high-order and equivalent system"),
        &overlays,
    )
    .map_err(Failure::of)
}

pub fn run(args: &EquivalentSystemArgs) -> Result<String, Failure> {
    if args.fit.starts_with('p') {
        return super::equivalent_lateral::run(args);
    }
    let (aircraft, prepared) = load_models(&args.model, Form::Dimensional)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let ss = pitch_model(&prepared.models, &args.input)?;
    let mut opts = options(args)?;
    if args.fix_t_theta2 {
        opts.fixed_one_over_t_theta2 = Some(airframe_zero(&args.model, &args.input)?);
    }
    let with_nz = args.fit == "q,nz";
    let ctx = prepared.output_context(&aircraft, units, None, None);
    let (fit, targets) = fit(&ctx, ss, &args.input, with_nz, &opts)?;
    if let Some(path) = &args.plot {
        let svg = figure(&aircraft.name, &fit, &targets)?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    let table = parameter_table(&fit, ss);
    Ok(match args.model.format {
        Format::Table => {
            let mut t = table;
            t.title = format!(
                "{}: pitch equivalent system of {} over {}-{} rad/s ({} points)",
                aircraft.name,
                if with_nz { "q and nz" } else { "q" },
                report_number(opts.freq_min),
                report_number(opts.freq_max),
                opts.points
            );
            let mut out = report::render_tables(&[t, high_order_table(ss)?]);
            out.push_str(&summary(&fit));
            out
        }
        Format::Csv => report::render_csv(&table).map_err(Failure::analysis)?,
        Format::Json => report::render_json(&Json {
            aircraft: &aircraft.name,
            model: &ss.name,
            fit: &fit,
        })
        .map_err(Failure::analysis)?,
    })
}

pub(super) fn report_number(x: f64) -> String {
    phugoid::units::format_echo(x)
}

/// Mismatch, why the optimizer stopped, and the form fitted.
pub fn summary(fit: &PitchFit) -> String {
    let mut s = format!(
        "mismatch M = (20/n) sum[dG_dB^2 + {} dPhi_deg^2] = {}",
        fit.phase_weight,
        phugoid::units::format_number(fit.mismatch)
    );
    if let Some(m) = fit.mismatch_nz {
        s.push_str(&format!(
            " (q {}, nz {})",
            phugoid::units::format_number(fit.mismatch_q),
            phugoid::units::format_number(m)
        ));
    }
    s.push_str(&format!(
        "\nstopped: {} after {} iterations (best of {} starts)\n",
        fit.stop.name(),
        fit.iterations,
        fit.starts
    ));
    if !fit.fixed_poles.is_empty() {
        s.push_str(
            "the phugoid poles and the low-frequency zeros of the model are held fixed in the fitted forms\n",
        );
    }
    s
}

/// One row per parameter and mismatch: quantity, unit, value, fixed, and the mismatch
/// rise for a ±10 % change; K_θ in the units of `ss`'s q and input.
pub fn parameter_table(fit: &PitchFit, ss: &StateSpace) -> DataTable {
    let input_unit = super::equivalent_lateral::unit_of(&ss.inputs, &fit.input, "1");
    let q_unit = super::equivalent_lateral::unit_of(&ss.states, "q", "rad/s");
    let mut t = DataTable::new(
        "",
        &[
            "quantity",
            "unit",
            "value",
            "fixed",
            "mismatch_rise_plus_10pct",
            "mismatch_rise_minus_10pct",
        ],
    );
    let p = &fit.parameters;
    let k_theta_unit = format!("{q_unit}/{input_unit}");
    let k_n_unit = format!("g/{input_unit}");
    let mut rows: Vec<(&str, String, f64, bool)> = vec![
        ("wn_sp", "rad/s".into(), p.wn_sp, false),
        ("zeta_sp", "1".into(), p.zeta_sp, false),
        ("k_theta", k_theta_unit, p.k_theta, false),
        (
            "one_over_t_theta2",
            "1/s".into(),
            p.one_over_t_theta2,
            p.one_over_t_theta2_fixed,
        ),
        ("tau_theta_s", "s".into(), p.tau_theta_s, false),
    ];
    if let (Some(k), Some(tau)) = (p.k_n, p.tau_n_s) {
        rows.push(("k_n", k_n_unit, k, false));
        rows.push(("tau_n_s", "s".into(), tau, false));
    }
    for (name, unit, value, fixed) in rows {
        let sens = fit.sensitivities.iter().find(|s| s.parameter == name);
        t.rows.push(vec![
            name.into(),
            unit.into(),
            value.into(),
            if fixed { "yes" } else { "no" }.into(),
            sens.map_or(Value::Empty, |s| s.plus_10pct.into()),
            sens.map_or(Value::Empty, |s| s.minus_10pct.into()),
        ]);
    }
    let mut mis = vec![("mismatch_q", fit.mismatch_q)];
    if let Some(m) = fit.mismatch_nz {
        mis.push(("mismatch_nz", m));
    }
    mis.push(("mismatch", fit.mismatch));
    for (name, v) in mis {
        t.rows.push(vec![
            name.into(),
            "1".into(),
            v.into(),
            Value::Empty,
            Value::Empty,
            Value::Empty,
        ]);
    }
    t
}

/// The modes of the high-order model, for reference.
pub fn high_order_table(ss: &StateSpace) -> Result<DataTable, Failure> {
    let analysis = phugoid::modes::analyze(ss).map_err(Failure::of)?;
    let mut t = DataTable::new(
        format!("high-order modes ({} model)", ss.name),
        &["mode", "real_rad_s", "imag_rad_s", "wn_rad_s", "zeta"],
    );
    for m in &analysis.modes {
        let opt = |x: Option<f64>| x.map_or(Value::Empty, Value::Number);
        t.rows.push(vec![
            m.name().into(),
            m.eigenvalue.re.into(),
            m.eigenvalue.im.into(),
            opt(m.metrics.wn),
            opt(m.metrics.zeta),
        ]);
    }
    Ok(t)
}
