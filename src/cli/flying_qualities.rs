//! `phugoid flying-qualities`: MIL-F-8785C (and MIL-STD-1797A) Levels of a linear model.

use clap::Args;
use serde::Serialize;

use super::{Failure, TrimOption, choice};
use phugoid::flight_condition::{ModelOptions, prepare_models};
use phugoid::quality::{
    self, Assessment, Category, Class, FlightData, FlightPhase, Level, Mission, Request,
    SpeedRange, Standard,
};
use phugoid::report::{self, Format};
use phugoid::units::{Dimension, UnitSystem};

#[derive(Args)]
pub struct FlyingQualitiesArgs {
    /// Aircraft definition (TOML), e.g. aircraft/a4-skyhawk.toml.
    pub file: std::path::PathBuf,
    /// Airplane class (MIL-F-8785C 1.3).
    #[arg(long, value_parser = choice::<Class>(), ignore_case = true)]
    pub class: Class,
    /// Flight Phase (sets the Category; CO and GA also select Class IV's Dutch roll row and
    /// forbid a coupled roll-spiral mode).
    #[arg(
        long,
        value_parser = choice::<FlightPhase>(),
        ignore_case = true,
        required_unless_present = "category"
    )]
    pub phase: Option<FlightPhase>,
    /// Flight Phase Category directly (A, B, C), instead of --phase.
    #[arg(long, value_parser = choice::<Category>(), ignore_case = true, conflicts_with = "phase")]
    pub category: Option<Category>,
    /// Which standard's numbers to apply.
    #[arg(long, value_parser = choice::<Standard>(), ignore_case = true, default_value = "8785C")]
    pub standard: Standard,
    /// Speed range of the roll-performance tables (Class III and IV): VL, L, M, H.
    #[arg(long, value_parser = choice::<SpeedRange>(), ignore_case = true)]
    pub speed_range: Option<SpeedRange>,
    /// True airspeed for state-space files (needed for n/α), e.g. 450ft/s; bare numbers in
    /// the file's units (ft/s or m/s).
    #[arg(long, value_parser = super::quantity)]
    pub airspeed: Option<phugoid::units::Quantity>,
    #[command(flatten)]
    pub trim: TrimOption,
    /// Exit with code 1 if any criterion is worse than this Level (for CI scripts).
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=3))]
    pub require_level: Option<u8>,
    /// The augmented aircraft: control laws closed first (as on `phugoid modes`).
    #[command(flatten)]
    pub law: super::LawArgs,
    /// Apply the short-period and time-delay requirements to the low-order equivalent system
    /// fitted to q/δ, and the lateral-directional ones to the system fitted to p and β
    /// (MIL-F-8785C 3.1.12; `phugoid equivalent-system`), instead of the eigenvalues; the
    /// default whenever a law changes that axis. A file without a pitch-rate state q (the
    /// M2-F2's lateral model) gets the lateral fit only.
    #[arg(long)]
    pub equivalent_system: bool,
    /// The pilot's pitch input of the equivalent system.
    #[arg(long, default_value = "elevator")]
    pub equivalent_input: String,
    /// The pilot's roll input of the lateral equivalent system (p/δ_a); the roll-mode,
    /// spiral, Dutch-roll and 3.5.3 roll-delay rows use that fit when the lateral model is
    /// augmented (or with `--equivalent-system`).
    #[arg(long, default_value = "aileron")]
    pub aileron_input: String,
    /// The pilot's yaw input of the lateral equivalent system (β/δ_r).
    #[arg(long, default_value = "rudder")]
    pub rudder_input: String,
    /// Output format.
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
    /// Write an SVG figure: ω_sp against n/α with the CAP boundaries of the Category, and
    /// the Dutch roll ζ_d–ω_nd plane with the Level regions, with the aircraft's points.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<std::path::PathBuf>,
}

#[derive(Serialize)]
struct Json<'a> {
    aircraft: &'a str,
    source: Option<&'a str>,
    assessment: &'a Assessment,
    measured: &'a FlightData,
    #[serde(skip_serializing_if = "Option::is_none")]
    equivalent_system: Option<&'a quality::equivalent::PitchFit>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lateral_equivalent_system: Option<&'a quality::equivalent::LateralFit>,
}

pub fn run(args: &FlyingQualitiesArgs) -> Result<String, Failure> {
    let (aircraft, trim) = args.trim.load(&args.file)?;
    let category = match (args.phase, args.category) {
        (Some(p), _) => p.category(),
        (None, Some(c)) => c,
        (None, None) => return Err(Failure::input("give --phase or --category")),
    };
    let opts = ModelOptions {
        units: Some(UnitSystem::Si),
        trim,
        ..Default::default()
    };
    let prepared = prepare_models(&aircraft, &opts).map_err(super::condition_failure)?;
    for n in &prepared.notes {
        eprintln!("note: {}", n.describe(aircraft.units));
    }
    super::print_trim_warnings(&prepared);
    let open_pitch =
        super::equivalent_system::pitch_model(&prepared.models, &args.equivalent_input)
            .ok()
            .cloned();
    let open_lateral =
        super::equivalent_lateral::lateral_model(&prepared.models, &args.aileron_input)
            .ok()
            .cloned();
    let prepared =
        super::with_feedback(&args.law, &args.file, &aircraft, prepared, UnitSystem::Si)?;
    // Augmented in pitch: a law changed the longitudinal model (a yaw damper alone does not
    // call for a pitch equivalent system).
    let augmented = open_pitch.is_some_and(|open| {
        super::equivalent_system::pitch_model(&prepared.models, &args.equivalent_input)
            .is_ok_and(|closed| *closed != open)
    });
    let lateral_augmented = open_lateral.as_ref().is_some_and(|open| {
        super::equivalent_lateral::lateral_model(&prepared.models, &args.aileron_input)
            .is_ok_and(|closed| closed != open)
    });
    let given = args
        .airspeed
        .map(|q| q.to_si(Dimension::Speed, aircraft.units))
        .transpose()
        .map_err(|e| Failure::input(format!("--airspeed: {e}")))?;
    if let Some(v) = given.filter(|v| *v <= 0.0) {
        return Err(Failure::input(format!(
            "--airspeed: {} {} is not positive",
            phugoid::units::format_echo(aircraft.units.value_from_si(v, Dimension::Speed)),
            aircraft.units.symbol(Dimension::Speed)
        )));
    }
    let airspeed_m_s = prepared.airspeed_m_s.or(given);
    let request = Request {
        mission: Mission {
            standard: args.standard,
            class: args.class,
            category,
            phase: args.phase,
        },
        speed_range: args.speed_range,
        airspeed_m_s,
        alpha_axes_rad: prepared.alpha_axes_rad,
    };
    let evaluation = quality::evaluate(&aircraft, &prepared.models, &request);
    let (mut data, mut assessment) = (evaluation.data, evaluation.assessment);
    let has_q = prepared
        .models
        .iter()
        .any(|m| m.states.iter().any(|x| x.name == "q"));
    let mut loes = None;
    if (args.equivalent_system && has_q) || augmented {
        match equivalent(args, &aircraft, &prepared, airspeed_m_s) {
            Ok((fit, ss)) => {
                apply_equivalent(&mut data, &fit, airspeed_m_s);
                assessment = quality::assess(&data, &request.mission);
                loes = Some((fit, ss));
            }
            Err(f) if args.equivalent_system => return Err(f),
            Err(f) => eprintln!(
                "warning: no equivalent system ({}); the short-period criteria use the \
                 eigenvalues of the augmented model",
                f.message
            ),
        }
    }
    let mut lateral = None;
    if args.equivalent_system || lateral_augmented {
        match lateral_equivalent(
            args,
            &aircraft,
            &prepared,
            open_lateral.as_ref(),
            airspeed_m_s,
        ) {
            Ok((fit, ss)) => {
                apply_lateral(&mut data, &fit);
                assessment = quality::assess(&data, &request.mission);
                lateral = Some((fit, ss));
            }
            Err(f) => eprintln!(
                "warning: no lateral equivalent system ({}); the roll-mode, spiral and \
                 Dutch-roll criteria use the eigenvalues of the augmented model",
                f.message
            ),
        }
    }
    if let Some(path) = &args.plot {
        let svg = phugoid::plot::flying_qualities_figure(&aircraft.name, &data, &assessment)
            .map_err(Failure::analysis)?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    let output = match args.format {
        Format::Table => {
            let (mut t, notes) = phugoid::report::quality::assessment_display(&assessment);
            t.title = format!("{}: {}", aircraft.name, t.title);
            let overall = assessment.overall.map_or("none evaluated", Level::name);
            let mut tables = vec![t];
            if let Some((fit, ss)) = &loes {
                let mut p = super::equivalent_system::parameter_table(fit, ss);
                p.title = format!(
                    "low-order equivalent system of q/{} (the short-period and 3.5.3 rows use it)",
                    fit.input
                );
                tables.push(p);
                tables.push(super::equivalent_system::high_order_table(ss)?);
            }
            if let Some((fit, ss)) = &lateral {
                let mut p = super::equivalent_lateral::parameter_table(fit, ss);
                p.title = format!(
                    "lateral-directional equivalent system of p/{}{} (the roll-mode, spiral, \
                     Dutch-roll and 3.5.3 roll rows use it)",
                    fit.aileron,
                    fit.rudder
                        .as_ref()
                        .map_or(String::new(), |r| format!(" and beta/{r}"))
                );
                tables.push(p);
                tables.push(super::equivalent_system::high_order_table(ss)?);
            }
            let mut out = report::render_tables(&tables);
            if let Some((fit, _)) = &loes {
                out.push_str(&super::equivalent_system::summary(fit));
            }
            if let Some((fit, _)) = &lateral {
                out.push_str(&super::equivalent_lateral::summary(fit));
            }
            for n in notes {
                out.push_str(&n);
                out.push('\n');
            }
            out.push_str(&format!(
                "\noverall: {overall} (worst over the evaluated criteria)\n"
            ));
            out
        }
        Format::Csv => report::render_csv(&phugoid::report::quality::assessment_table(&assessment))
            .map_err(Failure::analysis)?,
        Format::Json => report::render_json(&Json {
            aircraft: &aircraft.name,
            source: aircraft.source.as_deref(),
            assessment: &assessment,
            measured: &data,
            equivalent_system: loes.as_ref().map(|(f, _)| f),
            lateral_equivalent_system: lateral.as_ref().map(|(f, _)| f),
        })
        .map_err(Failure::analysis)?,
    };
    if let Some(required) = args.require_level {
        let failing: Vec<String> = assessment
            .criteria
            .iter()
            .filter(|c| c.level.is_some_and(|l| l.number() > required))
            .map(|c| {
                format!(
                    "{} {} ({})",
                    c.paragraph,
                    c.quantity,
                    c.level.map_or("", Level::name)
                )
            })
            .collect();
        if !failing.is_empty() {
            // The report still goes to the output; the verdict to stderr, exit code 1.
            return Err(Failure::analysis(format!(
                "worse than Level {required}: {}",
                failing.join(", ")
            ))
            .with_partial(output));
        }
    }
    Ok(output)
}

/// The pitch equivalent system of the longitudinal model (q alone, default band).
fn equivalent(
    args: &FlyingQualitiesArgs,
    aircraft: &phugoid::aircraft::Aircraft,
    prepared: &phugoid::flight_condition::PreparedModels,
    airspeed_m_s: Option<f64>,
) -> Result<
    (
        quality::equivalent::PitchFit,
        phugoid::state_space::StateSpace,
    ),
    Failure,
> {
    use super::equivalent_system::{fit, pitch_model};
    let ss = pitch_model(&prepared.models, &args.equivalent_input)?;
    let opts = quality::equivalent::Options::default();
    let ctx = prepared.output_context(aircraft, UnitSystem::Si, airspeed_m_s, None);
    let (f, _) = fit(&ctx, ss, &args.equivalent_input, false, &opts)?;
    Ok((f, ss.clone()))
}

/// The short-period parameters, 1/T_θ2, n/α = (V/g)(1/T_θ2) and the equivalent delay of
/// the fit in place of the eigenvalue-based ones (MIL-F-8785C 3.1.12; the n/α identity of
/// /work/shared/reference/flying-qualities.md §2.3, 1797A form).
fn apply_equivalent(
    data: &mut FlightData,
    fit: &quality::equivalent::PitchFit,
    airspeed_m_s: Option<f64>,
) {
    let p = &fit.parameters;
    data.short_period = Ok(quality::ModeData::Oscillatory {
        wn: p.wn_sp,
        zeta: p.zeta_sp,
    });
    data.one_over_t_theta2 = Ok(p.one_over_t_theta2);
    if let Some(v) = airspeed_m_s {
        data.n_alpha = Ok(v / phugoid::units::G0 * p.one_over_t_theta2);
        data.n_alpha_method = format!(
            "equivalent system: n/alpha = (V/g)(1/T_theta2) with the fitted 1/T_theta2 \
             (mismatch {})",
            phugoid::units::format_number(fit.mismatch)
        );
    }
    data.time_delay_s = Some(p.tau_theta_s);
}

/// The lateral equivalent system of the lateral model (p and β, default band), the β zeros
/// held at the airframe's (`open`, before the laws).
fn lateral_equivalent(
    args: &FlyingQualitiesArgs,
    aircraft: &phugoid::aircraft::Aircraft,
    prepared: &phugoid::flight_condition::PreparedModels,
    open: Option<&phugoid::state_space::StateSpace>,
    airspeed_m_s: Option<f64>,
) -> Result<
    (
        quality::equivalent::LateralFit,
        phugoid::state_space::StateSpace,
    ),
    Failure,
> {
    let ss = super::equivalent_lateral::lateral_model(&prepared.models, &args.aileron_input)?;
    let open = open.unwrap_or(ss);
    let ctx = prepared.output_context(aircraft, UnitSystem::Si, airspeed_m_s, None);
    let (f, _) = super::equivalent_lateral::fit(
        &ctx,
        ss,
        open,
        &args.aileron_input,
        Some(&args.rudder_input),
        &quality::equivalent::Options::default(),
    )?;
    Ok((f, ss.clone()))
}

/// The roll, spiral and Dutch-roll roots and the roll delay of the lateral fit in place of
/// the eigenvalue-based ones (MIL-F-8785C 3.1.12): λ_R = −1/T_R, λ_S = −1/T_S, or the
/// coupled roll–spiral pair (ω_RS, ζ_RS) and no separate roots; |φ/β| stays the
/// eigenvector's.
fn apply_lateral(data: &mut FlightData, fit: &quality::equivalent::LateralFit) {
    let p = &fit.parameters;
    data.dutch_roll = Ok(Some(quality::Oscillation {
        wn: p.wn_d,
        zeta: p.zeta_d,
    }));
    data.roll_root = Ok(p.one_over_t_r.map(|x| -x));
    data.spiral_root = Ok(p.one_over_t_s.map(|x| -x));
    data.roll_spiral = Ok(match (p.wn_rs, p.zeta_rs) {
        (Some(wn), Some(zeta)) => Some(quality::Oscillation { wn, zeta }),
        _ => None,
    });
    data.roll_time_delay_s = Some(p.tau_p_s);
}
