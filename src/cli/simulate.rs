//! `phugoid simulate`: nonlinear 6-DOF time history of a `[rigid_body]` vehicle, of an
//! aircraft's nonlinear (or derivative) model flown from a trim with control inputs, or of an
//! `[orbital]` vehicle from its circular flight, over a flat, spherical or WGS-84 Earth. Parses the options, builds the library's
//! [`SimulationOptions`], initial condition and control schedule, calls
//! [`simulate::simulate_inputs`] and renders.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::{Failure, choice};
use phugoid::kinematics::Euler321;
use phugoid::report::simulate::{SimulateJson, history_table, run_table, summary_table};
use phugoid::report::{self, Format};
use phugoid::simulate::{
    self, Dopri5Options, EarthModel, Ellipsoid, Flat, Integrator, RateFrame, Rk4Options,
    SimulateError, SimulationOptions, Sphere, Wind,
};
use phugoid::units::{Dimension, UnitSystem, parse_si};

/// The Earth model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EarthArg {
    /// Flat, non-rotating, uniform gravity g0 (Durham ch. 7).
    Flat,
    /// Spherical, non-rotating, inverse-square gravity (R = 6 378 137 m).
    Sphere,
    /// WGS-84 ellipsoid, rotating, J2 gravity (the NESC check cases).
    Wgs84,
}

/// The integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// Fixed-step classical Runge-Kutta (--step).
    Rk4,
    /// Adaptive Dormand-Prince 5(4) with dense output (--rtol, --atol).
    Dopri5,
}

/// What the initial body rates are relative to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RateFrameArg {
    /// Inertial space.
    Inertial,
    /// The rotating Earth.
    Earth,
}

#[derive(Args)]
pub struct SimulateArgs {
    /// Vehicle file: a [rigid_body] vehicle (aircraft/nesc/sphere.toml), an aircraft with
    /// a nonlinear or derivative model (aircraft/f16.toml, aircraft/a4-skyhawk.toml), flown
    /// from a trim, or an [orbital] vehicle (aircraft/etkin-vehicle.toml), flown from the
    /// circular flight at --altitude that `phugoid orbital` analyses.
    pub file: PathBuf,
    /// Thrust law of an [orbital] vehicle (T = T0 (V/u0)^(X_u+2) (rho/rho0)^(1-X_r)).
    #[command(flatten)]
    pub thrust: super::orbital::ThrustArgs,
    #[command(flatten)]
    pub trim: super::TrimOption,
    #[command(flatten)]
    pub law: super::LawArgs,
    /// Pilot station ahead of the c.g., for a law that feeds back nz_pilot, e.g. 15ft (a
    /// bare number in the run's length unit).
    #[arg(long, allow_hyphen_values = true, value_parser = super::quantity)]
    pub pilot_x: Option<phugoid::units::Quantity>,
    /// Control input added to the trim controls: CONTROL=SHAPE(AMPLITUDE, at=T, width=W),
    /// SHAPE step, pulse, doublet, 3211 (3-2-1-1 multistep, unit width W) or ramp (with
    /// duration=D instead of width); `at` defaults to 0 s; a bare angle is in degrees.
    /// Repeatable, e.g. --input "elevator=doublet(2deg, at=1s, width=0.5s)".
    #[arg(long, value_name = "CONTROL=SHAPE(...)", allow_hyphen_values = true)]
    pub input: Vec<String>,
    /// Control increments from a CSV file: a time_s column and one column per control
    /// (elevator_deg, elevator_rad, throttle, ...), linearly interpolated, added to the trim.
    #[arg(long, value_name = "FILE.csv")]
    pub input_file: Option<PathBuf>,
    /// Earth model [default: flat; for an [orbital] vehicle, the sphere of the file's
    /// earth_radius and surface_gravity].
    #[arg(long, value_enum)]
    pub earth: Option<EarthArg>,
    /// Length of the run, e.g. 30s, 2min (bare numbers are seconds).
    #[arg(long, allow_hyphen_values = true, default_value = "30s")]
    pub duration: String,
    /// Output interval, e.g. 0.1s, 10ms.
    #[arg(long, allow_hyphen_values = true, default_value = "0.1s")]
    pub dt: String,
    /// Integrator.
    #[arg(long, value_enum, default_value = "dopri5")]
    pub integrator: IntegratorArg,
    /// RK4 step (each output interval is cut into equal steps no longer than this).
    #[arg(long, allow_hyphen_values = true, default_value = "0.01s")]
    pub step: String,
    /// DOPRI5 relative tolerance.
    #[arg(long, allow_hyphen_values = true, default_value_t = 1e-10)]
    pub rtol: f64,
    /// DOPRI5 absolute tolerance (SI state units).
    #[arg(long, allow_hyphen_values = true, default_value_t = 1e-10)]
    pub atol: f64,
    /// Initial geodetic latitude (deg unless a unit is given); default: the file's.
    #[arg(long, allow_hyphen_values = true)]
    pub latitude: Option<String>,
    /// Initial longitude.
    #[arg(long, allow_hyphen_values = true)]
    pub longitude: Option<String>,
    /// Initial altitude above the ellipsoid/ground, e.g. 30000ft (bare: the file's units);
    /// for an [orbital] vehicle, the altitude of its circular flight (required).
    #[arg(long, allow_hyphen_values = true)]
    pub altitude: Option<String>,
    /// Initial velocity relative to the Earth, north,east,down, e.g. "0,1000ft/s,-1000ft/s".
    #[arg(long, allow_hyphen_values = true, value_name = "N,E,D")]
    pub velocity_ned: Option<String>,
    /// Initial attitude relative to local NED, roll,pitch,yaw (deg unless a unit is given).
    #[arg(long, allow_hyphen_values = true, value_name = "ROLL,PITCH,YAW")]
    pub euler: Option<String>,
    /// Initial body rates p,q,r (deg/s unless a unit is given).
    #[arg(long, allow_hyphen_values = true, value_name = "P,Q,R")]
    pub rates: Option<String>,
    /// What the initial rates are relative to.
    #[arg(long, value_enum)]
    pub rates_relative_to: Option<RateFrameArg>,
    /// Steady wind (where the air moves to), e.g. "east=20ft/s" or "north=5m/s,east=3m/s".
    #[arg(long, allow_hyphen_values = true)]
    pub wind: Option<String>,
    /// Linear wind shear added to --wind, per unit altitude, e.g. "east=0.003" (1/s).
    #[arg(long, allow_hyphen_values = true)]
    pub wind_shear: Option<String>,
    /// Stop when the altitude falls to this value (default 0).
    #[arg(long, allow_hyphen_values = true, default_value = "0")]
    pub ground: String,
    /// Do not stop at the ground.
    #[arg(long, conflicts_with = "ground")]
    pub no_ground: bool,
    /// Output units (default: the file's).
    #[arg(long, value_parser = choice::<UnitSystem>(), ignore_case = true)]
    pub units: Option<UnitSystem>,
    /// Signals to output, comma-separated (default: all outputs; names as in the CSV header).
    #[arg(long, value_delimiter = ',')]
    pub signals: Vec<String>,
    /// Output format: csv (one row per output time), json, or table (a summary).
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
    /// Write an SVG figure: one panel per signal of --signals against time (default: the
    /// altitude, airspeed, alpha, beta, pitch and bank angles, pitch and roll rates, and each
    /// control given an --input); at most 16. A run that stops early is drawn as far as it
    /// went.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<std::path::PathBuf>,
}

/// The signals `--plot` draws without `--signals`: those of these names (or prefixes, for
/// names that carry the unit system's length unit) that the run has.
const PLOT_DEFAULT: [&str; 8] = [
    "altitudeMsl_",
    "trueAirspeed_",
    "alpha_deg",
    "beta_deg",
    "eulerAngle_deg_Pitch",
    "eulerAngle_deg_Roll",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Roll",
];

/// One value in the quantity grammar, in SI (bare lengths and speeds in `units`).
fn value(text: &str, what: &str, dim: Dimension, units: UnitSystem) -> Result<f64, Failure> {
    parse_si(text, dim, units).map_err(|e| Failure::input(format!("{what}: {e}")))
}

/// A positive time such as `30s`, `100ms`, `2min`, `1h`, or a bare number of seconds.
fn time(text: &str, what: &str) -> Result<f64, Failure> {
    let v = value(text, what, Dimension::Time, UnitSystem::Si)?;
    if v <= 0.0 {
        return Err(Failure::input(format!(
            "{what} must be positive, got `{text}`"
        )));
    }
    Ok(v)
}

/// Three comma-separated values with optional units.
fn triple(text: &str, what: &str, dim: Dimension, units: UnitSystem) -> Result<[f64; 3], Failure> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 3 {
        return Err(Failure::input(format!(
            "{what}: expected three comma-separated values, got `{text}`"
        )));
    }
    let mut out = [0.0; 3];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = value(p, what, dim, units)?;
    }
    Ok(out)
}

/// `north=…,east=…,down=…` (any subset) as an NED vector; `per_altitude` takes bare numbers
/// (1/s) for the shear.
fn ned(text: &str, what: &str, units: UnitSystem, per_altitude: bool) -> Result<[f64; 3], Failure> {
    let mut v = [0.0; 3];
    for part in text.split(',').filter(|p| !p.trim().is_empty()) {
        let (k, val) = part.split_once('=').ok_or_else(|| {
            Failure::input(format!(
                "{what}: expected DIRECTION=VALUE (north, east, down), got `{part}`"
            ))
        })?;
        let i = match k.trim() {
            "north" | "n" => 0,
            "east" | "e" => 1,
            "down" | "d" => 2,
            other => {
                return Err(Failure::input(format!(
                    "{what}: unknown direction `{other}` (use north, east, down)"
                )));
            }
        };
        v[i] = if per_altitude {
            let x: f64 =
                val.trim().trim_end_matches("/s").parse().map_err(|_| {
                    Failure::input(format!("{what}: `{val}` is not a number (1/s)"))
                })?;
            if !x.is_finite() {
                return Err(Failure::input(format!("{what}: `{val}` is not finite")));
            }
            x
        } else {
            value(val, what, Dimension::Speed, units)?
        };
    }
    Ok(v)
}

pub fn run(args: &SimulateArgs) -> Result<String, Failure> {
    let (name, text) = super::output::read_input(&args.file)?;
    if let Some(units) = orbital_only(&name, &text)? {
        return run_orbital(args, &name, &text, units);
    }
    let (ac, request) = args.trim.load_text(&args.file, &name, &text)?;
    if ac.rigid_body.is_none() && ac.nonlinear.is_some() {
        refuse_thrust_flags(args, "an aircraft")?;
        return run_aircraft(args, &ac, request);
    }
    let Some(rb) = &ac.rigid_body else {
        return Err(Failure::input(format!(
            "{}: nothing to fly: `phugoid simulate` flies a [rigid_body] vehicle, an \
             aircraft with a [nonlinear] or derivative model, or an [orbital] vehicle \
             (docs/aircraft-format.md)",
            args.file.display()
        )));
    };
    refuse_aircraft_flags(
        args,
        request.is_some(),
        "a [rigid_body] vehicle starts from its [rigid_body.initial] state",
    )?;
    refuse_thrust_flags(args, "a [rigid_body] vehicle")?;
    let file_units = ac.units;
    let mut ic = rb.initial.clone().unwrap_or_default();
    initial_overrides(args, &mut ic, file_units)?;
    let options = run_options(args, file_units, None)?;
    // Every refusal (bad values, too many points, an initial state outside the atmosphere or
    // below the ground) is about the input.
    let response = simulate::simulate(&rb.vehicle, &ic, &[], &options)
        .map_err(|e: SimulateError| Failure::input(e))?;
    let outputs: Vec<&str> = response.outputs.iter().map(|c| c.name.as_str()).collect();
    render(args, &ac.name, &options, &response, &outputs)
}

/// The file's unit system if it defines an `[orbital]` vehicle and nothing else to fly.
fn orbital_only(name: &str, text: &str) -> Result<Option<UnitSystem>, Failure> {
    use phugoid::choice::Choice;
    let table = phugoid::aircraft::parse_table(name, text).map_err(Failure::of)?;
    let only = table.contains_key("orbital")
        && ["rigid_body", "nonlinear", "derivatives", "state_space"]
            .iter()
            .all(|k| !table.contains_key(*k));
    // A missing or bad `units` is reported by the orbital file's parser.
    let units = table.get("units").and_then(|u| u.as_str());
    Ok(only.then(|| {
        units
            .and_then(UnitSystem::from_name)
            .unwrap_or(UnitSystem::Si)
    }))
}

/// Refuse the flags that only an aircraft (a trim, control inputs, laws) can use.
fn refuse_aircraft_flags(args: &SimulateArgs, trim: bool, why: &str) -> Result<(), Failure> {
    let law = &args.law;
    if trim
        || !args.input.is_empty()
        || args.input_file.is_some()
        || args.pilot_x.is_some()
        || !(law.law.is_empty() && law.feedback.is_empty() && law.actuator.is_empty())
    {
        return Err(Failure::input(format!(
            "--trim, --input, --input-file, --law, --feedback, --actuator and --pilot-x apply \
             to aircraft (a nonlinear or derivative model); {why}"
        )));
    }
    Ok(())
}

/// Refuse the thrust-law flags, which only an `[orbital]` vehicle uses.
fn refuse_thrust_flags(args: &SimulateArgs, what: &str) -> Result<(), Failure> {
    let t = &args.thrust;
    if t.xu.is_some() || t.xr.is_some() || t.engine.is_some() {
        return Err(Failure::input(format!(
            "--xu, --xr and --engine are the thrust law of an [orbital] vehicle, not of {what}"
        )));
    }
    Ok(())
}

/// Fly an `[orbital]` vehicle (Markopoulos, Mease & Vinh) from its circular flight at
/// `--altitude` over the file's spherical Earth, with the thrust law of `--engine`,
/// `--xu`/`--xr` or the file; the other initial-condition flags disturb that equilibrium.
fn run_orbital(
    args: &SimulateArgs,
    name: &str,
    text: &str,
    units: UnitSystem,
) -> Result<String, Failure> {
    use phugoid::simulate::OrbitalVehicle;
    refuse_aircraft_flags(
        args,
        args.trim.trim.is_some(),
        "an [orbital] vehicle starts from its circular flight at --altitude",
    )?;
    let data = phugoid::orbital::file::parse(name, text).map_err(Failure::of)?;
    let Some(altitude) = &args.altitude else {
        return Err(Failure::input(
            "an [orbital] vehicle needs --altitude: the altitude of its circular flight, e.g. \
             --altitude 50km",
        ));
    };
    let altitude_m = value(altitude, "--altitude", Dimension::Length, units)?;
    if matches!(args.earth, Some(EarthArg::Flat | EarthArg::Wgs84)) {
        return Err(Failure::input(
            "an [orbital] vehicle flies over the spherical, non-rotating Earth of its file \
             (earth_radius, surface_gravity): leave out --earth or give --earth sphere",
        ));
    }
    let law = super::orbital::thrust_law(&args.thrust, &data)?;
    let vehicle = OrbitalVehicle::new(&data, altitude_m, law).map_err(super::orbital::failure)?;
    let o = vehicle.orbit();
    eprintln!(
        "note: circular flight at h = {}: u0 = {:.2} {}, alpha = 0, q0 = {} rad/s, T0/m = {} \
         m/s^2; thrust T0 (V/u0)^{} (rho/rho0)^{} (X_u = {}, X_r = {})",
        fmt_si(o.altitude_m, Dimension::Length, units),
        units.value_from_si(o.speed_m_s, Dimension::Speed),
        units.symbol(Dimension::Speed),
        phugoid::units::format_number(o.pitch_rate_rad_s),
        phugoid::units::format_number(o.thrust_per_mass_m_s2),
        phugoid::units::format_number(law.x_u + 2.0),
        phugoid::units::format_number(1.0 - law.x_r),
        phugoid::units::format_number(law.x_u),
        phugoid::units::format_number(law.x_r),
    );
    let mut ic = vehicle.equilibrium();
    initial_overrides(args, &mut ic, units)?;
    let base = SimulationOptions {
        earth: EarthModel::Sphere(vehicle.earth()),
        atmosphere: vehicle.atmosphere(),
        ..Default::default()
    };
    let options = run_options(args, units, Some(base))?;
    let response = simulate::simulate(&vehicle, &ic, &[], &options)
        .map_err(|e: SimulateError| Failure::input(e))?;
    let outputs: Vec<&str> = response.outputs.iter().map(|c| c.name.as_str()).collect();
    render(args, &data.name, &options, &response, &outputs)
}

/// Fly an aircraft's nonlinear model from a trim (`--trim`, else level flight at the file's
/// reference), with the `--input` and `--input-file` increments on the trim controls.
fn run_aircraft(
    args: &SimulateArgs,
    ac: &phugoid::aircraft::Aircraft,
    request: Option<phugoid::flight_condition::TrimRequest>,
) -> Result<String, Failure> {
    use phugoid::simulate::input_spec::{self, ControlName};
    use phugoid::simulate::nonlinear::{NonlinearVehicle, flat_earth_start};
    let file_units = ac.units;
    let request = request.unwrap_or_default();
    let (model, spec) = phugoid::flight_condition::single_condition(ac, &request)
        .map_err(super::condition_failure)?;
    let trim = phugoid::trim::trim(&model, &spec).map_err(Failure::of)?;
    let names: Vec<ControlName> = model
        .controls
        .iter()
        .map(|c| ControlName {
            name: c.name.clone(),
            dimension: c.kind.dimension(),
        })
        .collect();
    let mut schedule = simulate::ControlSchedule::constant(&trim.controls);
    for text in &args.input {
        schedule.signals.push(
            input_spec::parse_input(text, &names, file_units)
                .map_err(|e| Failure::input(format!("--input {e}")))?,
        );
    }
    if let Some(path) = &args.input_file {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Failure::input(format!("{}: {e}", path.display())))?;
        schedule.signals.extend(
            input_spec::parse_input_table(&text, &names, file_units)
                .map_err(|e| Failure::input(format!("{}: {e}", path.display())))?,
        );
    }
    let (mut ic, flat) = flat_earth_start(&model, &trim.state).map_err(Failure::analysis)?;
    let reference = ic.clone();
    initial_overrides(args, &mut ic, file_units)?;
    let options = run_options(args, file_units, Some(flat))?;
    let units = options.units;
    let law = nonlinear_law(args, ac, &model, &trim, units)?;
    eprintln!(
        "note: trimmed at V = {}, h = {}, alpha = {} deg; controls {}",
        fmt_si(trim.airspeed_m_s, Dimension::Speed, units),
        fmt_si(trim.state[phugoid::dynamics::ALT], Dimension::Length, units),
        phugoid::units::format_number(trim.alpha_rad.to_degrees()),
        model
            .controls
            .iter()
            .zip(&trim.controls)
            .map(|(c, v)| match c.kind {
                phugoid::effector::ControlKind::Angle => {
                    format!(
                        "{} {} deg",
                        c.name,
                        phugoid::units::format_number(v.to_degrees())
                    )
                }
                _ => format!("{} {}", c.name, phugoid::units::format_number(*v)),
            })
            .collect::<Vec<_>>()
            .join(", ")
    );
    let vehicle = NonlinearVehicle::new(&model);
    let run = law.as_ref().map(|law| simulate::LawRun {
        law,
        reference: &reference,
    });
    let response = simulate::simulate_closed_loop(&vehicle, &ic, &schedule, run, &options)
        .map_err(|e: SimulateError| Failure::input(e))?;
    let outputs: Vec<&str> = response
        .outputs
        .iter()
        .chain(&response.inputs)
        .map(|c| c.name.as_str())
        .collect();
    render(args, &ac.name, &options, &response, &outputs)
}

/// The laws of `--law`, `--feedback` and `--actuator` for the nonlinear run, or `None`.
/// Each is first closed around the linear models of the trim (the models `modes --trim`
/// analyses, in `units`), so that a law that names an unknown input or output fails as
/// in every other command (exit 2).
fn nonlinear_law(
    args: &SimulateArgs,
    ac: &phugoid::aircraft::Aircraft,
    model: &phugoid::dynamics::NonlinearModel,
    trim: &phugoid::trim::Trim,
    units: UnitSystem,
) -> Result<Option<simulate::NonlinearLaw>, Failure> {
    let sequence = super::law_sequence(&args.law, &args.file)?;
    if sequence.is_empty() {
        if args.pilot_x.is_some() {
            return Err(Failure::input(
                "--pilot-x: no control law given (it places the nz_pilot of --feedback or --law)",
            ));
        }
        return Ok(None);
    }
    let linear = phugoid::trim::linearize::trim_models(
        model,
        trim,
        phugoid::trim::linearize::Shape::Blocks,
        units,
    )
    .map_err(Failure::analysis)?;
    let pilot_x_m = args
        .pilot_x
        .map(|q| {
            q.to_si(Dimension::Length, units)
                .map_err(|e| Failure::input(format!("--pilot-x: {e}")))
        })
        .transpose()?;
    let mut ctx = phugoid::transfer::output_context(
        ac,
        units,
        Some(units.value_from_si(trim.airspeed_m_s, Dimension::Speed)),
        pilot_x_m.map(|x| units.value_from_si(x, Dimension::Length)),
    )
    .at_trim(trim);
    // These linear loops only check the law's names; the nonlinear law measures n_z, γ and
    // ḣ itself, in turns too.
    ctx.curved_reference = None;
    let mut models = linear.models;
    let mut laws = Vec::new();
    for (label, law) in sequence {
        let label = if label.is_empty() {
            String::new()
        } else {
            format!("{label}: ")
        };
        models = phugoid::control::close_loops(&models, &law, &ctx)
            .map_err(|e| Failure::input(format!("{label}{e}")))?;
        eprintln!("note: {label}{law}");
        laws.push(law);
    }
    let names: Vec<String> = model.controls.iter().map(|c| c.name.clone()).collect();
    let law =
        simulate::NonlinearLaw::with_pilot(&laws, &names, units, pilot_x_m).map_err(Failure::of)?;
    // The actuators start at the trim deflection: it must lie within their stops.
    for a in law.actuators() {
        let u = trim.controls[a.input];
        if let Some((lo, hi)) = a.limits.position
            && !(lo..=hi).contains(&u)
        {
            return Err(Failure::input(format!(
                "the trim {} ({u} SI) lies outside its actuator's stops {lo}..{hi}: the run \
                 would not start from the trim",
                names[a.input]
            )));
        }
    }
    Ok(Some(law))
}

/// `value` (SI) in the output units, with the unit symbol.
fn fmt_si(value: f64, dim: Dimension, units: UnitSystem) -> String {
    format!(
        "{} {}",
        phugoid::units::format_number(units.value_from_si(value, dim)),
        units.symbol(dim)
    )
}

/// The initial-condition flags (`--latitude`, `--altitude`, `--euler`, …) applied to `ic`.
fn initial_overrides(
    args: &SimulateArgs,
    ic: &mut phugoid::simulate::InitialCondition,
    file_units: UnitSystem,
) -> Result<(), Failure> {
    if let Some(t) = &args.latitude {
        ic.latitude_rad = value(t, "--latitude", Dimension::Angle, file_units)?;
        if ic.latitude_rad.abs() > std::f64::consts::FRAC_PI_2 {
            return Err(Failure::input("--latitude must be within ±90 deg"));
        }
    }
    if let Some(t) = &args.longitude {
        ic.longitude_rad = value(t, "--longitude", Dimension::Angle, file_units)?;
    }
    if let Some(t) = &args.altitude {
        ic.altitude_m = value(t, "--altitude", Dimension::Length, file_units)?;
    }
    if let Some(t) = &args.velocity_ned {
        ic.velocity_ned_m_s = triple(t, "--velocity-ned", Dimension::Speed, file_units)?;
    }
    if let Some(t) = &args.euler {
        let e = triple(t, "--euler", Dimension::Angle, file_units)?;
        ic.attitude = Euler321::new(e[0], e[1], e[2]);
    }
    if let Some(t) = &args.rates {
        ic.rates_rad_s = triple(t, "--rates", Dimension::AngularRate, file_units)?;
    }
    if let Some(f) = args.rates_relative_to {
        ic.rates_relative_to = match f {
            RateFrameArg::Inertial => RateFrame::Inertial,
            RateFrameArg::Earth => RateFrame::Earth,
        };
    }
    Ok(())
}

/// The run's options from the flags; `base`: an aircraft's own (its gravity on the flat
/// Earth and its atmosphere).
fn run_options(
    args: &SimulateArgs,
    file_units: UnitSystem,
    base: Option<SimulationOptions>,
) -> Result<SimulationOptions, Failure> {
    let units = args.units.unwrap_or(file_units);
    let wind = Wind {
        base_ned_m_s: match &args.wind {
            Some(t) => ned(t, "--wind", file_units, false)?,
            None => [0.0; 3],
        },
        shear_ned_per_s: match &args.wind_shear {
            Some(t) => ned(t, "--wind-shear", file_units, true)?,
            None => [0.0; 3],
        },
    };
    let integrator = match args.integrator {
        IntegratorArg::Rk4 => Integrator::Rk4(Rk4Options {
            step_s: time(&args.step, "--step")?,
            ..Default::default()
        }),
        IntegratorArg::Dopri5 => {
            for (what, v) in [("--rtol", args.rtol), ("--atol", args.atol)] {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(Failure::input(format!("{what} must be positive, got {v}")));
                }
            }
            Integrator::Dopri5(Dopri5Options {
                rtol: args.rtol,
                atol: args.atol,
                ..Default::default()
            })
        }
    };
    let base = base.unwrap_or_default();
    Ok(SimulationOptions {
        // The vehicle's own Earth of the kind asked for, else the standard one.
        earth: match (args.earth, base.earth) {
            (None, e) => e,
            (Some(EarthArg::Flat), EarthModel::Flat(f)) => EarthModel::Flat(f),
            (Some(EarthArg::Flat), _) => EarthModel::Flat(Flat::default()),
            (Some(EarthArg::Sphere), EarthModel::Sphere(s)) => EarthModel::Sphere(s),
            (Some(EarthArg::Sphere), _) => EarthModel::Sphere(Sphere::default()),
            (Some(EarthArg::Wgs84), _) => EarthModel::Wgs84(Ellipsoid::WGS84),
        },
        wind,
        integrator,
        duration_s: time(&args.duration, "--duration")?,
        output_interval_s: time(&args.dt, "--dt")?,
        ground_altitude_m: if args.no_ground {
            None
        } else {
            Some(value(
                &args.ground,
                "--ground",
                Dimension::Length,
                file_units,
            )?)
        },
        units,
        ..base
    })
}

/// The run rendered as `--format` asks: `outputs` are the signals shown when `--signals`
/// is not given. A run that stopped early prints what it computed and fails (exit 1).
fn render(
    args: &SimulateArgs,
    name: &str,
    options: &SimulationOptions,
    response: &simulate::TimeResponse,
    outputs: &[&str],
) -> Result<String, Failure> {
    let names: Vec<&str> = if args.signals.is_empty() {
        outputs.to_vec()
    } else {
        args.signals.iter().map(|s| s.trim()).collect()
    };
    let channels = response.select(&names).map_err(|e| {
        Failure::input(format!(
            "--signals: {e}; `--format csv` lists every name in its header"
        ))
    })?;
    for w in &response.warnings {
        eprintln!("warning: {}", w.message);
    }
    if let Some(path) = &args.plot {
        let plotted: Vec<&simulate::Channel> = if args.signals.is_empty() {
            // The default signals, then each control given an --input.
            let controls = args
                .input
                .iter()
                .filter_map(|i| i.split_once('='))
                .map(|(n, _)| {
                    let n = n.trim();
                    (n, format!("{n}_"))
                });
            let mut names: Vec<&str> = PLOT_DEFAULT
                .iter()
                .filter_map(|p| outputs.iter().copied().find(|o| o.starts_with(p)))
                .collect();
            for (n, prefix) in controls {
                if let Some(o) = outputs
                    .iter()
                    .copied()
                    .find(|o| *o == n || o.starts_with(&prefix))
                {
                    names.push(o);
                }
            }
            names.dedup();
            names
                .iter()
                .filter_map(|name| response.channel(name))
                .collect()
        } else {
            channels.clone()
        };
        if plotted.len() > phugoid::plot::simulate::MAX_PANELS {
            return Err(Failure::input(format!(
                "--plot draws at most {} signals ({} chosen): choose them with --signals",
                phugoid::plot::simulate::MAX_PANELS,
                plotted.len()
            )));
        }
        let title = format!("{name}: {} Earth", options.earth.name());
        let svg = phugoid::plot::simulate::simulation_figure(&title, &response.time_s, &plotted)
            .map_err(Failure::of)?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    let out = match args.format {
        Format::Csv => {
            report::render_csv(&history_table(response, &channels)).map_err(Failure::analysis)?
        }
        Format::Json => report::render_json(&SimulateJson::new(name, response, &channels))
            .map_err(Failure::analysis)?,
        Format::Table => {
            let mut run = run_table(response);
            run.title = format!(
                "{}: {} Earth, {}",
                name,
                options.earth.name(),
                match args.integrator {
                    IntegratorArg::Rk4 => "RK4",
                    IntegratorArg::Dopri5 => "Dormand-Prince 5(4)",
                }
            );
            report::render_tables(&[run, summary_table(response, &channels)])
        }
    };
    if !response.termination.reached_end() {
        let stats = response.stats.unwrap_or_default();
        return Err(Failure::analysis(format!(
            "the run stopped at t = {} s of {} s: {}",
            stats.final_time_s,
            options.duration_s,
            response.termination.describe()
        ))
        .with_partial(out));
    }
    Ok(out)
}
