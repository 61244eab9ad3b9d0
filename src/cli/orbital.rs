//! `phugoid orbital`, `phugoid orbital-sweep`, `phugoid engine-plane`: the spherical-Earth
//! long-period analysis of Markopoulos, Mease & Vinh on the `[orbital]` table of a file.

use phugoid::choice::Choice;
use std::path::PathBuf;

use super::{choice, finite, quantity};
use clap::{Args, ValueEnum};
use serde::Serialize;

use super::Failure;
use phugoid::atmosphere::AtmosphereModel;
use phugoid::orbital::{OrbitalError, ThrustLaw, Vehicle, file, linear, plane, sweep};
use phugoid::report::{self, Format};
use phugoid::units::{Dimension, Quantity, Range, UnitSystem};

/// A named engine (the paper's two points of the plane of engine possibilities).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Engine {
    /// Constant thrust: X_u = -2, X_r = 1.
    Rocket,
    /// Thrust proportional to density: X_u = -2, X_r = 0.
    Turbojet,
}

/// Options shared by the three commands.
#[derive(Args)]
pub struct VehicleArgs {
    /// Aircraft file with an [orbital] table, e.g. aircraft/etkin-vehicle.toml.
    pub file: PathBuf,
    /// Atmosphere model (default: the file's `atmosphere`, else ussa1976).
    #[arg(long, value_parser = choice::<AtmosphereModel>(), ignore_case = true)]
    pub atmosphere: Option<AtmosphereModel>,
    /// Output format.
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
}

/// The thrust law options.
#[derive(Args)]
pub struct ThrustArgs {
    /// X_u = (u0/T0) d(T - D)/du (eq. 25); with --xr, overrides the file's [orbital.thrust].
    #[arg(long, allow_hyphen_values = true, requires = "xr", value_parser = finite)]
    pub xu: Option<f64>,
    /// X_r = (r0/(|sigma1| T0)) d(T - D)/dr (eq. 26).
    #[arg(long, allow_hyphen_values = true, requires = "xu", value_parser = finite)]
    pub xr: Option<f64>,
    /// A named engine instead of --xu/--xr.
    #[arg(long, value_enum, conflicts_with_all = ["xu", "xr"])]
    pub engine: Option<Engine>,
}

#[derive(Args)]
pub struct OrbitalArgs {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Altitude of the circular reference flight, e.g. 50km (bare numbers in m).
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pub altitude: Quantity,
    #[command(flatten)]
    pub thrust: ThrustArgs,
}

#[derive(Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Altitudes START..END:STEP, e.g. 0..200km:1km (bare numbers in m).
    #[arg(long)]
    pub altitude: String,
    #[command(flatten)]
    pub thrust: ThrustArgs,
    /// Write an SVG figure of the sweep: the 5x5 frequencies and each mode's real part
    /// against altitude, beside approximations (59), (60), (62).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

#[derive(Args)]
pub struct PlaneArgs {
    #[command(flatten)]
    pub vehicle: VehicleArgs,
    /// Altitude, e.g. 50km (bare numbers in m).
    #[arg(long, allow_hyphen_values = true, value_parser = quantity)]
    pub altitude: Quantity,
    /// X_u grid START..END:STEP, e.g. -10..10:0.1.
    #[arg(long, allow_hyphen_values = true)]
    pub xu: String,
    /// X_r grid START..END:STEP.
    #[arg(long, allow_hyphen_values = true)]
    pub xr: String,
    /// Write an SVG figure: maps of the number of right-half-plane roots and of the root
    /// types, with lines A and B.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

/// Input errors (bad ranges, altitudes outside the atmosphere) exit 2, the rest 1.
pub(super) fn failure(e: OrbitalError) -> Failure {
    match e {
        OrbitalError::Atmosphere(_) | OrbitalError::Range(_) => Failure::input(e),
        _ => Failure::analysis(e),
    }
}

/// Read the vehicle through the common input path: the size cap, `-` for stdin, and the
/// registration that keeps `-o`/`--plot` from writing over the file.
fn load(args: &VehicleArgs) -> Result<Vehicle, Failure> {
    let (name, text) = super::output::read_input(&args.file)?;
    let mut v = file::parse(&name, &text).map_err(Failure::of)?;
    if let Some(m) = args.atmosphere {
        v.atmosphere = m;
    }
    Ok(v)
}

/// The thrust law of the flags, else of the file.
pub(super) fn thrust_law(args: &ThrustArgs, vehicle: &Vehicle) -> Result<ThrustLaw, Failure> {
    let alpha = vehicle.thrust.map_or(0.0, |t| t.thrust_alpha);
    match (args.xu, args.xr, args.engine, vehicle.thrust) {
        (Some(x_u), Some(x_r), _, _) => Ok(ThrustLaw {
            x_u,
            x_r,
            thrust_alpha: alpha,
        }),
        (_, _, Some(Engine::Rocket), _) => Ok(ThrustLaw {
            thrust_alpha: alpha,
            ..ThrustLaw::ROCKET
        }),
        (_, _, Some(Engine::Turbojet), _) => Ok(ThrustLaw {
            thrust_alpha: alpha,
            ..ThrustLaw::TURBOJET
        }),
        (_, _, None, Some(t)) => Ok(t),
        _ => Err(Failure::input(
            "no thrust law: give --xu and --xr, or --engine rocket|turbojet, or an \
             [orbital.thrust] table in the file",
        )),
    }
}

#[derive(Serialize)]
struct OrbitalJson<'a> {
    vehicle: &'a Vehicle,
    analysis: &'a linear::Analysis,
}

pub fn run_orbital(args: &OrbitalArgs) -> Result<String, Failure> {
    let v = load(&args.vehicle)?;
    let law = thrust_law(&args.thrust, &v)?;
    let a = linear::analyze(&v, altitude_m(&args.altitude)?, &law).map_err(failure)?;
    match args.vehicle.format {
        Format::Table => {
            let heading = format!(
                "{}; X_u = {}, X_r = {}",
                report::orbital::heading(&v, &a.orbit),
                law.x_u,
                law.x_r
            );
            let tables = [
                report::orbital::parameter_table(&a),
                report::orbital::jacobian_table(&a),
                report::orbital::modes_table(&a),
                report::orbital::approximation_table(&a),
            ];
            let routh = format!(
                "Routh: {} root(s) of (43) in the right half plane{}; discriminant D3 = {} ({})\n",
                a.routh.right_half_plane,
                if a.routh.on_axis {
                    " (a root on the imaginary axis)"
                } else {
                    ""
                },
                phugoid::units::format_number(a.discriminant.d3),
                if a.discriminant.d3 > 0.0 {
                    "one real root and a complex pair"
                } else {
                    "three real roots"
                }
            );
            Ok(format!(
                "{heading}\n\n{}\n{routh}",
                report::render_tables(&tables)
            ))
        }
        Format::Csv => {
            report::render_csv(&report::orbital::modes_table(&a)).map_err(Failure::analysis)
        }
        Format::Json => report::render_json(&OrbitalJson {
            vehicle: &v,
            analysis: &a,
        })
        .map_err(Failure::analysis),
    }
}

#[derive(Serialize)]
struct SweepJson<'a> {
    vehicle: &'a Vehicle,
    sweep: &'a sweep::Sweep,
}

/// An altitude in m (the orbital analysis is in SI).
fn altitude_m(q: &Quantity) -> Result<f64, Failure> {
    q.to_si(Dimension::Length, UnitSystem::Si)
        .map_err(|e| Failure::input(format!("--altitude: {e}")))
}

pub fn run_sweep(args: &SweepArgs) -> Result<String, Failure> {
    let v = load(&args.vehicle)?;
    let law = thrust_law(&args.thrust, &v)?;
    let steps = Range::parse(&args.altitude, Dimension::Length, UnitSystem::Si)
        .map_err(|e| Failure::input(format!("--altitude: {e}")))?;
    let s = sweep::sweep(&v, &steps, &law).map_err(failure)?;
    if let Some(path) = &args.plot {
        let svg = phugoid::plot::orbital::sweep_figure(&v.name, &s).map_err(Failure::of)?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    match args.vehicle.format {
        Format::Table => Ok(format!(
            "{} ({}); X_u = {}, X_r = {}\n\n{}\n{}",
            v.name,
            v.atmosphere.name(),
            law.x_u,
            law.x_r,
            report::render_tables(&[report::orbital::sweep_summary_table(&s)]),
            report::orbital::sweep_summary(&s)
        )),
        Format::Csv => {
            report::render_csv(&report::orbital::sweep_table(&s)).map_err(Failure::analysis)
        }
        Format::Json => report::render_json(&SweepJson {
            vehicle: &v,
            sweep: &s,
        })
        .map_err(Failure::analysis),
    }
}

pub fn run_plane(args: &PlaneArgs) -> Result<String, Failure> {
    let v = load(&args.vehicle)?;
    let xu = Range::parse(&args.xu, Dimension::Dimensionless, UnitSystem::Si)
        .map_err(|e| Failure::input(format!("--xu: {e}")))?;
    let xr = Range::parse(&args.xr, Dimension::Dimensionless, UnitSystem::Si)
        .map_err(|e| Failure::input(format!("--xr: {e}")))?;
    if xu.len() * xr.len() > phugoid::units::MAX_POINTS {
        return Err(Failure::input(format!(
            "--xu × --xr: {} × {} = {} points, more than the limit of {}",
            xu.len(),
            xr.len(),
            xu.len() * xr.len(),
            phugoid::units::MAX_POINTS
        )));
    }
    let p = plane::engine_plane(&v, altitude_m(&args.altitude)?, &xu, &xr).map_err(failure)?;
    if let Some(path) = &args.plot {
        let svg = phugoid::plot::orbital::engine_plane_figure(&v.name, &p).map_err(Failure::of)?;
        super::output::write_file(path, svg.as_bytes(), true)?;
    }
    match args.vehicle.format {
        Format::Table => Ok(format!(
            "{}\n\n{}",
            report::orbital::heading(&v, &p.orbit),
            report::orbital::engine_plane_map(&p)
        )),
        Format::Csv => Ok(report::orbital::engine_plane_csv(&p)),
        Format::Json => report::render_json(&p).map_err(Failure::analysis),
    }
}
