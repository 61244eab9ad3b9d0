//! `phugoid equivalent-system --fit p,beta`: the lateral-directional low-order equivalent
//! system (roll mode, spiral, Dutch roll, equivalent roll delay; MIL-F-8785C 3.1.12).

use nalgebra::Complex;
use serde::Serialize;

use super::equivalent_system::{EquivalentSystemArgs, high_order_table, options, report_number};
use super::{Failure, ModelArgs, load_models};
use phugoid::flight_condition::{ModelOptions, prepare_models};
use phugoid::linear::Form;
use phugoid::quality::equivalent::{self, LateralFit, LateralTargets, Options, lateral};
use phugoid::report::{self, DataTable, Format, Value};
use phugoid::state_space::{SignalKind, StateSpace};
use phugoid::transfer::OutputContext;

#[derive(Serialize)]
struct Json<'a> {
    aircraft: &'a str,
    model: &'a str,
    fit: &'a LateralFit,
}

/// The first model with a roll-rate state p and the input.
pub fn lateral_model<'a>(
    models: &'a [StateSpace],
    aileron: &str,
) -> Result<&'a StateSpace, Failure> {
    models
        .iter()
        .find(|m| {
            m.state_index(SignalKind::RollRate).is_some()
                && m.inputs.iter().any(|s| s.name == aileron)
        })
        .ok_or_else(|| {
            Failure::input(format!(
                "no model has a roll rate state p and the input {aileron:?}"
            ))
        })
}

/// The lateral model of the airframe (no laws), for the β numerator zeros.
fn airframe(args: &ModelArgs, aileron: &str) -> Result<StateSpace, Failure> {
    let (aircraft, trim) = args.trim.load(&args.file)?;
    let opts = ModelOptions {
        units: args.units,
        trim,
        ..Default::default()
    };
    let prepared = prepare_models(&aircraft, &opts).map_err(super::condition_failure)?;
    lateral_model(&prepared.models, aileron).cloned()
}

/// Fit the lateral equivalent system of `ss`, the β zeros held at those of `open` (the
/// airframe); without `rudder`, p/δ_a alone.
pub fn fit(
    ctx: &OutputContext,
    ss: &StateSpace,
    open: &StateSpace,
    aileron: &str,
    rudder: Option<&str>,
    opts: &Options,
) -> Result<(LateralFit, LateralTargets), Failure> {
    let (_, open_beta) =
        lateral::lateral_functions(open, aileron, rudder, ctx).map_err(Failure::of)?;
    let zeros: Vec<Complex<f64>> = open_beta
        .map(|b| b.zeros.iter().map(|z| z.complex()).collect())
        .unwrap_or_default();
    let (p, beta) = lateral::lateral_functions(ss, aileron, rudder, ctx).map_err(Failure::of)?;
    let targets = lateral::lateral_targets(&p, beta.as_ref(), &zeros, opts).map_err(Failure::of)?;
    let fit = equivalent::fit_lateral(&targets, opts).map_err(Failure::of)?;
    for w in &fit.warnings {
        eprintln!("warning: {w}");
    }
    Ok((fit, targets))
}

fn figure(aircraft: &str, fit: &LateralFit, targets: &LateralTargets) -> Result<String, Failure> {
    let curves = lateral::overlay_lateral(targets, fit);
    let overlays: Vec<phugoid::plot::Overlay> = targets
        .responses
        .iter()
        .zip(curves)
        .enumerate()
        .map(
            |(i, (t, [high_db, high_deg, fit_db, fit_deg]))| phugoid::plot::Overlay {
                label: format!("{}/{}", t.output, t.input),
                freq: t.freq.clone(),
                high_db,
                high_deg,
                fit_db,
                fit_deg,
                mismatch: if i == 0 {
                    fit.mismatch_p
                } else {
                    fit.mismatch_beta.unwrap_or(fit.mismatch)
                },
            },
        )
        .collect();
    phugoid::plot::equivalent_figure(
        &format!("{aircraft}: high-order and lateral equivalent system"),
        &overlays,
    )
    .map_err(Failure::of)
}

/// The unit of signal `name` among `signals`, or `default`.
pub(super) fn unit_of<'a>(
    signals: &'a [phugoid::state_space::Signal],
    name: &str,
    default: &'a str,
) -> &'a str {
    signals
        .iter()
        .find(|s| s.name == name)
        .map_or(default, |s| s.unit.as_str())
}

/// `equivalent-system --fit p` or `--fit p,beta`.
pub fn run(args: &EquivalentSystemArgs) -> Result<String, Failure> {
    if args.fix_t_theta2 {
        return Err(Failure::input(
            "--fix-t-theta2 holds a pitch zero: it applies to --fit q and q,nz",
        ));
    }
    let (aircraft, prepared) = load_models(&args.model, Form::Dimensional)?;
    let units = args.model.units.unwrap_or(aircraft.units);
    let aileron = args.aileron_input.as_str();
    let ss = lateral_model(&prepared.models, aileron)?;
    let opts = options(args)?;
    let rudder = (args.fit == "p,beta").then_some(args.rudder_input.as_str());
    let open = airframe(&args.model, aileron)?;
    let ctx = prepared.output_context(&aircraft, units, None, None);
    let (fit, targets) = fit(&ctx, ss, &open, aileron, rudder, &opts)?;
    if let Some(path) = &args.plot {
        let svg = figure(&aircraft.name, &fit, &targets)?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    let table = parameter_table(&fit, ss);
    Ok(match args.model.format {
        Format::Table => {
            let mut t = table;
            t.title = format!(
                "{}: lateral-directional equivalent system of {} over {}-{} rad/s ({} points)",
                aircraft.name,
                if rudder.is_some() { "p and beta" } else { "p" },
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

/// Mismatch, why the optimizer stopped, and the β zeros held.
pub fn summary(fit: &LateralFit) -> String {
    let num = phugoid::units::format_number;
    let mut s = format!(
        "mismatch M = (20/n) sum[dG_dB^2 + {} dPhi_deg^2] = {}",
        fit.phase_weight,
        num(fit.mismatch)
    );
    if let Some(m) = fit.mismatch_beta {
        s.push_str(&format!(" (p {}, beta {})", num(fit.mismatch_p), num(m)));
    }
    s.push_str(&format!(
        "\nstopped: {} after {} iterations (best of {} starts)\n",
        fit.stop.name(),
        fit.iterations,
        fit.starts
    ));
    let z = &fit.parameters.beta_zeros;
    if !z.is_empty() {
        let list: Vec<String> = z
            .iter()
            .map(|r| {
                if r.im == 0.0 {
                    num(r.re)
                } else {
                    format!("{}{:+}j", num(r.re), num(r.im))
                }
            })
            .collect();
        s.push_str(&format!(
            "beta numerator zeros held at the airframe's (beyond the band or complex): s = {}\n",
            list.join(", ")
        ));
    }
    s
}

/// One row per parameter (as the pitch table), the held β factors, then the mismatches; the
/// gains in the units of `ss`'s p, β and inputs (rad/s per deg for the M2-F2's degrees).
pub fn parameter_table(fit: &LateralFit, ss: &StateSpace) -> DataTable {
    let aileron_unit = unit_of(&ss.inputs, &fit.aileron, "1");
    let rudder_unit = unit_of(&ss.inputs, fit.rudder.as_deref().unwrap_or(""), "1");
    let p_unit = unit_of(&ss.states, "p", "rad/s");
    let beta_unit = unit_of(&ss.states, "beta", "rad");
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
    let mut rows: Vec<(String, String, f64, bool)> = vec![
        ("wn_d".into(), "rad/s".into(), p.wn_d, false),
        ("zeta_d".into(), "1".into(), p.zeta_d, false),
    ];
    let roll_spiral = [
        ("one_over_t_r", "1/s", p.one_over_t_r),
        ("one_over_t_s", "1/s", p.one_over_t_s),
        ("wn_rs", "rad/s", p.wn_rs),
        ("zeta_rs", "1", p.zeta_rs),
    ];
    for (name, unit, v) in roll_spiral {
        if let Some(v) = v {
            rows.push((name.into(), unit.into(), v, false));
        }
    }
    rows.push((
        "k_phi".into(),
        format!("{p_unit}/{aileron_unit}"),
        p.k_phi,
        false,
    ));
    if let (Some(w), Some(z)) = (p.wn_phi, p.zeta_phi) {
        rows.push(("wn_phi".into(), "rad/s".into(), w, false));
        rows.push(("zeta_phi".into(), "1".into(), z, false));
    }
    for (i, a) in p.one_over_t_phi.iter().enumerate() {
        rows.push((format!("one_over_t_phi{}", i + 1), "1/s".into(), *a, false));
    }
    rows.push(("tau_p_s".into(), "s".into(), p.tau_p_s, false));
    if let (Some(k), Some(tau)) = (p.k_beta, p.tau_beta_s) {
        rows.push((
            "k_beta".into(),
            format!("{beta_unit}/{rudder_unit}"),
            k,
            false,
        ));
        rows.push(("tau_beta_s".into(), "s".into(), tau, false));
        for (i, a) in p.one_over_t_beta.iter().enumerate() {
            rows.push((format!("one_over_t_beta{}", i + 1), "1/s".into(), *a, false));
        }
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
    let mut mis = vec![("mismatch_p", fit.mismatch_p)];
    if let Some(m) = fit.mismatch_beta {
        mis.push(("mismatch_beta", m));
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
