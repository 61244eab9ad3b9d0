//! Nonlinear 6-DOF simulation of a rigid vehicle over a flat, spherical or WGS-84 Earth
//! (`phugoid simulate`), verified against the NESC check cases (NASA TM-2015-218675).
//!
//! * [`input_spec`] — their text forms (`elevator=doublet(2deg, at=1s, width=0.5s)`, CSV);
//! * [`inputs`] — control inputs as functions of time (steps, doublets, 3-2-1-1, ramps,
//!   tables) with their breakpoints;
//! * [`integrate`] — RK4 and Dormand–Prince 5(4) with dense output and events;
//! * [`earth`] — Earth models, gravity, geodetic coordinates, local NED;
//! * [`air`], [`wind`] — the air mass along the trajectory;
//! * [`vehicle`] — the vehicle interface (air-relative state in, body loads out) and the
//!   constant-coefficient rigid body of the NESC spheres and bricks;
//! * [`rigid_body`] — the equations of motion with quaternion attitude;
//! * [`law`], [`closed_loop`] — a control law (filters, actuators with limits) closed
//!   around them;
//! * [`nonlinear`] — the tabular/build-up aircraft models (`[nonlinear]`, e.g. the F-16) as
//!   vehicles;
//! * [`signals`], [`response`] — named outputs with units and the [`TimeResponse`].
//!
//! [`simulate`] wires them: set up, integrate, and record one row per output time. The
//! theory note is docs/theory/simulation.md.

pub mod air;
pub mod closed_loop;
pub mod earth;
pub mod input_spec;
pub mod inputs;
pub mod integrate;
pub mod law;
pub mod nonlinear;
pub mod orbital_vehicle;
pub mod response;
pub mod rigid_body;
pub mod signals;
pub mod vehicle;
pub mod wind;

pub use crate::dynamics::rigid_body::{
    ConstantCoefficientBody, InitialCondition, MassProperties, RateFrame,
};
pub use air::{AirProperties, Atmosphere, AtmosphereTable};
pub use closed_loop::ClosedLoopSystem;
pub use earth::{EarthModel, Ellipsoid, Flat, Sphere};
pub use inputs::{ControlSchedule, InputError, InputSignal, Shape};
pub use integrate::{Dopri5Options, Integrator, IntegratorStats, Rk4Options, Termination};
pub use law::NonlinearLaw;
pub use orbital_vehicle::OrbitalVehicle;
pub use response::{Channel, SignalGroup, TimeResponse, Warning, WarningKind};
pub use rigid_body::{RigidBodySystem, Snapshot};
pub use vehicle::{AirState, Loads, Vehicle};
pub use wind::Wind;

/// A 3-vector (SI).
pub use crate::kinematics::Vec3;

use serde::Serialize;

use crate::control::saturation;
use crate::units::{FOOT, UnitSystem};
use integrate::IntegrateError;
use rigid_body::{N_RIGID, SetupError};

/// Default cap on the number of output rows.
pub const DEFAULT_MAX_OUTPUT_POINTS: u64 = 1_000_000;

/// How to run a simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationOptions {
    /// The Earth.
    pub earth: EarthModel,
    /// The atmosphere.
    pub atmosphere: Atmosphere,
    /// The wind.
    pub wind: Wind,
    /// The integrator and its parameters.
    pub integrator: Integrator,
    /// Length of the run (s).
    pub duration_s: f64,
    /// Interval between output rows (s).
    pub output_interval_s: f64,
    /// Stop when the altitude falls to this value (m); `None` never stops on altitude.
    pub ground_altitude_m: Option<f64>,
    /// Units of the output signals.
    pub units: UnitSystem,
    /// Refuse runs with more output rows than this.
    pub max_output_points: u64,
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            earth: EarthModel::default(),
            atmosphere: Atmosphere::Ussa1976,
            wind: Wind::calm(),
            integrator: Integrator::default(),
            duration_s: 30.0,
            output_interval_s: 0.1,
            ground_altitude_m: Some(0.0),
            units: UnitSystem::Imperial,
            max_output_points: DEFAULT_MAX_OUTPUT_POINTS,
        }
    }
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulateError {
    /// The vehicle or initial condition is invalid.
    #[error("{0}")]
    Setup(#[from] SetupError),
    /// The integrator could not start.
    #[error("{0}")]
    Integrate(#[from] IntegrateError),
    /// An input signal is not usable.
    #[error("input signal: {0}")]
    Input(#[from] InputError),
    /// The run would produce too many rows.
    #[error(
        "a duration of {duration_s} s at an output interval of {interval_s} s gives {points:.3e} \
         output points; the limit is {max}: lengthen the output interval or shorten the run"
    )]
    TooManyPoints {
        /// The duration (s).
        duration_s: f64,
        /// The output interval (s).
        interval_s: f64,
        /// Points requested.
        points: f64,
        /// The cap.
        max: u64,
    },
}

/// Simulate `vehicle` from `initial` with constant `controls`.
pub fn simulate<V: Vehicle + ?Sized>(
    vehicle: &V,
    initial: &InitialCondition,
    controls: &[f64],
    options: &SimulationOptions,
) -> Result<TimeResponse, SimulateError> {
    simulate_inputs(
        vehicle,
        initial,
        &ControlSchedule::constant(controls),
        options,
    )
}

/// Simulate `vehicle` from `initial` with the controls of `schedule`: the run is integrated
/// piece by piece between the schedule's breakpoints (every jump of a step, pulse, doublet
/// or multistep, every kink of a ramp), so that no step straddles a discontinuity.
pub fn simulate_inputs<V: Vehicle + ?Sized>(
    vehicle: &V,
    initial: &InitialCondition,
    schedule: &ControlSchedule,
    options: &SimulationOptions,
) -> Result<TimeResponse, SimulateError> {
    simulate_closed_loop(vehicle, initial, schedule, None, options)
}

/// A control law to close around the vehicle, and the state its measurements are
/// perturbations from (the trim).
#[derive(Debug, Clone, Copy)]
pub struct LawRun<'a> {
    /// The law.
    pub law: &'a NonlinearLaw,
    /// The reference state (usually the trim the run starts from).
    pub reference: &'a InitialCondition,
}

/// [`simulate_inputs`] with a control law closed around the vehicle ([`law`]): the
/// schedule's increments on its base controls (the trim) are the references r, the
/// actuators' states are the actual controls, every entry into and exit from an actuator
/// limit is in [`TimeResponse::saturation`] (at the output times) and in the warnings.
pub fn simulate_closed_loop<V: Vehicle + ?Sized>(
    vehicle: &V,
    initial: &InitialCondition,
    schedule: &ControlSchedule,
    law: Option<LawRun<'_>>,
    options: &SimulationOptions,
) -> Result<TimeResponse, SimulateError> {
    for (what, value) in [
        ("duration", options.duration_s),
        ("output interval", options.output_interval_s),
    ] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(IntegrateError::BadParameter { what, value }.into());
        }
    }
    let points = integrate::output_count(options.duration_s, options.output_interval_s);
    if points.is_nan() || points > options.max_output_points as f64 {
        return Err(SimulateError::TooManyPoints {
            duration_s: options.duration_s,
            interval_s: options.output_interval_s,
            points,
            max: options.max_output_points,
        });
    }
    schedule.validate()?;
    let system = |piece_s: f64| {
        RigidBodySystem::with_schedule(
            vehicle,
            options.earth,
            &options.atmosphere,
            options.wind,
            schedule,
            piece_s,
            options.ground_altitude_m,
        )
    };
    let first = system(0.0)?;
    let mut x0 = first.initial_state(initial)?;
    let law: Option<NonlinearLaw> = match law {
        Some(run) => {
            let mut l = run.law.clone();
            let x_ref = first.initial_state(run.reference)?;
            let k = first
                .kinematics(0.0, &x_ref)
                .map_err(|e| SetupError::Reference(e.message))?;
            // The loads only for a load-factor path (the trim's own n_z, and q̇ for n_z at
            // the pilot).
            let (loads, qdot) = if l.measures_nz() {
                let mut dx = vec![0.0; x_ref.len()];
                let loads = first
                    .derivative_and_loads(0.0, &x_ref, &schedule.base, &mut dx)
                    .map_err(|e| SetupError::Reference(e.message))?;
                (loads, dx[rigid_body::OMEGA + 1])
            } else {
                (Loads::default(), 0.0)
            };
            l.set_reference(&k, &loads, qdot, first.mass().mass_kg);
            x0.extend(l.initial_states(&schedule.base));
            Some(l)
        }
        None => None,
    };
    let closed = |piece_s: f64| {
        Ok::<_, SimulateError>(ClosedLoopSystem::new(
            system(piece_s)?,
            law.as_ref(),
            &schedule.base,
        ))
    };
    let units = options.units;
    let signals = signals::output_signals(&options.earth, units, first.mass().mass_kg);
    let mut response = TimeResponse {
        time_s: Vec::with_capacity(points as usize),
        states: state_channels(vehicle, units),
        inputs: Vec::new(),
        outputs: signals
            .iter()
            .map(|s| Channel::new(s.name.clone(), s.unit))
            .collect(),
        termination: Termination::ReachedEnd,
        stats: None,
        warnings: Vec::new(),
        saturation: Vec::new(),
    };
    let mut input_scale = Vec::new();
    let labels = vehicle.control_labels();
    for (name, unit) in &labels {
        let (channel, scale) = input_channel(name, unit, units);
        response.inputs.push(channel);
        input_scale.push(scale);
    }
    let n_body = x0.len() - law.as_ref().map_or(0, NonlinearLaw::n_states);
    let actuators = law.as_ref().map_or(&[][..], |l| l.actuators());
    for a in actuators {
        let (name, unit) = &labels[a.input];
        let (state, _) = input_channel(&a.name, unit, units);
        response.states.push(state);
        let (command, _) = input_channel(&format!("{name}_cmd"), unit, units);
        response.inputs.push(command);
    }
    let mut on_limit: Vec<Option<saturation::LimitKind>> = vec![None; actuators.len()];
    let mut limits_now = on_limit.clone();
    let mut events: Vec<saturation::SaturationEvent> = Vec::new();
    let mut cmd = vec![0.0; schedule.base.len()];
    let length = 1.0 / units_length(units);
    let mut first_lock: Option<f64> = None;
    let mut first_still: Option<f64> = None;
    let mut first_unavailable: Option<(f64, String)> = None;
    let mut first_outside: Option<(f64, String)> = None;
    let mut u = vec![0.0; schedule.base.len()];
    let mut record = |sys: &ClosedLoopSystem<'_, V>, t: f64, x: &[f64]| {
        response.time_s.push(t);
        for (i, c) in response.states.iter_mut().enumerate() {
            let scale = match i {
                0..6 => length,
                _ if i >= n_body => input_scale[actuators[i - n_body].input],
                _ => 1.0,
            };
            c.values.push(x[i] * scale);
        }
        if let Err(e) = sys.controls(t, x, &mut cmd, &mut u) {
            // The law could not measure: the scheduled controls are shown.
            sys.body().controls_at(t, &mut u);
            cmd.copy_from_slice(&u);
            if first_unavailable.is_none() {
                first_unavailable = Some((t, e.message));
            }
        }
        let m = u.len();
        for ((c, v), k) in response.inputs[..m].iter_mut().zip(&u).zip(&input_scale) {
            c.values.push(v * k);
        }
        for (c, a) in response.inputs[m..].iter_mut().zip(actuators) {
            c.values.push(cmd[a.input] * input_scale[a.input]);
        }
        if !actuators.is_empty() && sys.limits_at(t, x, &mut limits_now).is_ok() {
            for (k, a) in actuators.iter().enumerate() {
                if limits_now[k] == on_limit[k] {
                    continue;
                }
                let value = |kind: saturation::LimitKind| match kind {
                    saturation::LimitKind::PositionMax => a.limits.position.map_or(0.0, |p| p.1),
                    saturation::LimitKind::PositionMin => a.limits.position.map_or(0.0, |p| p.0),
                    saturation::LimitKind::Rate => a.limits.rate.unwrap_or(0.0),
                };
                for (kind, entered) in [(on_limit[k], false), (limits_now[k], true)] {
                    if let Some(kind) = kind {
                        events.push(saturation::SaturationEvent {
                            time: t,
                            element: a.name.clone(),
                            limit: kind,
                            value: value(kind),
                            entered,
                        });
                    }
                }
                on_limit[k] = limits_now[k];
            }
        }
        match sys.body().snapshot_with(t, &x[..n_body], &u) {
            Ok(s) => {
                if s.gimbal_locked && first_lock.is_none() {
                    first_lock = Some(t);
                }
                if s.air.airspeed_m_s == 0.0 && first_still.is_none() {
                    first_still = Some(t);
                }
                if first_outside.is_none()
                    && let Some(m) = vehicle.outside_data(&s.air, &u)
                {
                    first_outside = Some((t, m));
                }
                for (c, sig) in response.outputs.iter_mut().zip(&signals) {
                    c.values.push(sig.value(&s));
                }
            }
            Err(e) => {
                if first_unavailable.is_none() {
                    first_unavailable = Some((t, e.message));
                }
                for c in response.outputs.iter_mut() {
                    c.values.push(f64::NAN);
                }
            }
        }
    };
    // The output grid, cut at the breakpoints: each segment ends at a breakpoint or at the
    // end of the run, and rows are recorded only at the grid's times (and at a stopping
    // event).
    let grid = integrate::output_times(0.0, options.duration_s, options.output_interval_s);
    let mut ends = schedule.breakpoints(0.0, options.duration_s);
    ends.push(options.duration_s);
    let mut x = x0;
    let mut t_start = 0.0;
    let mut next = 0usize; // next grid time to record
    let mut start_on_grid = false;
    let mut stats = IntegratorStats::default();
    let mut termination = Termination::ReachedEnd;
    for (segment, &t_end) in ends.iter().enumerate() {
        let sys = closed(0.5 * (t_start + t_end))?;
        let mut times = vec![t_start];
        let first_inside = next + usize::from(next < grid.len() && grid[next] <= t_start);
        let mut k = first_inside;
        while k < grid.len() && grid[k] < t_end {
            times.push(grid[k]);
            k += 1;
        }
        times.push(t_end);
        let end_on_grid = k < grid.len() && grid[k] == t_end;
        let last_segment = segment + 1 == ends.len();
        let mut last = x.clone();
        let mut calls = 0usize;
        let run = integrate::integrate_at(&sys, &options.integrator, &x, &times, |t, xs| {
            let is_start = calls == 0;
            calls += 1;
            // A grid time at a breakpoint is recorded at the start of the next segment, so
            // that its controls are the values from then on (steps are right-continuous).
            let record_it = if is_start {
                segment == 0 || start_on_grid
            } else {
                t != t_end || (end_on_grid && last_segment)
            };
            if record_it {
                record(&sys, t, xs);
            }
            last.copy_from_slice(xs);
        });
        let report = match run {
            Ok(r) => r,
            Err(e) if segment == 0 => return Err(e.into()),
            // A later segment that cannot start (the new input drives the model out of its
            // data at once): the run stops there, keeping what was computed.
            Err(e) => {
                termination = Termination::ModelStop(integrate::ModelStop {
                    kind: integrate::ModelStopKind::Vehicle,
                    message: format!("at the input change at t = {t_start} s: {e}"),
                });
                stats.final_time_s = t_start;
                break;
            }
        };
        next = if end_on_grid { k + 1 } else { k };
        start_on_grid = end_on_grid;
        stats.steps += report.stats.steps;
        stats.rejected += report.stats.rejected;
        stats.evaluations += report.stats.evaluations;
        stats.final_time_s = report.stats.final_time_s;
        if !report.termination.reached_end() {
            termination = report.termination;
            break;
        }
        x = last;
        t_start = t_end;
    }
    if let Some(t) = first_lock {
        response.warnings.push(Warning {
            kind: WarningKind::GimbalLock,
            time_s: Some(t),
            message: format!(
                "the pitch angle reached ±90° at t = {t} s: yaw and roll are not separately \
                 defined there (roll reported as 0)"
            ),
        });
    }
    if let Some(t) = first_still {
        response.warnings.push(Warning {
            kind: WarningKind::ZeroAirspeed,
            time_s: Some(t),
            message: format!(
                "the airspeed was zero at t = {t} s: alpha and beta are reported as 0"
            ),
        });
    }
    if let Some((t, m)) = first_outside {
        response.warnings.push(Warning {
            kind: WarningKind::OutsideData,
            time_s: Some(t),
            message: format!("from t = {t} s (first output row): {m}"),
        });
    }
    if let Some((t, m)) = first_unavailable {
        response.warnings.push(Warning {
            kind: WarningKind::OutputUnavailable,
            time_s: Some(t),
            message: format!("outputs could not be computed at t = {t} s ({m}): NaN"),
        });
    }
    if !termination.reached_end() {
        response.warnings.push(Warning {
            kind: WarningKind::StoppedEarly,
            time_s: Some(stats.final_time_s),
            message: format!(
                "the run ended at t = {} s of {} s: {}",
                stats.final_time_s,
                options.duration_s,
                termination.describe()
            ),
        });
    }
    for e in &events {
        let a = actuators.iter().find(|a| a.name == e.element);
        let (scale, unit) = a.map_or((1.0, String::new()), |a| {
            let (c, k) = input_channel("", &labels[a.input].1, units);
            (k, c.unit)
        });
        response.warnings.push(Warning {
            kind: WarningKind::ActuatorLimit,
            time_s: Some(e.time),
            message: e.describe(scale, &unit),
        });
    }
    response.saturation = events;
    response.termination = termination;
    response.stats = Some(stats);
    Ok(response)
}

/// The output channel of a control (angles in degrees, forces in lbf or N, fractions as
/// they are: `elevator_deg`, `throttle`) and the factor from its SI value.
fn input_channel(name: &str, unit: &str, units: UnitSystem) -> (Channel, f64) {
    match (unit, units) {
        ("rad", _) => (
            Channel::new(format!("{name}_deg"), "deg"),
            1f64.to_degrees(),
        ),
        ("N", UnitSystem::Imperial) => (
            Channel::new(format!("{name}_lbf"), "lbf"),
            1.0 / crate::units::POUND_FORCE,
        ),
        ("N", UnitSystem::Si) => (Channel::new(format!("{name}_N"), "N"), 1.0),
        _ => (Channel::new(name, unit), 1.0),
    }
}

fn units_length(units: UnitSystem) -> f64 {
    match units {
        UnitSystem::Imperial => FOOT,
        UnitSystem::Si => 1.0,
    }
}

/// State channels: inertial position and velocity in the integration frame, q₀…q₃, body
/// rates (rad/s), then the vehicle's states.
fn state_channels<V: Vehicle + ?Sized>(vehicle: &V, units: UnitSystem) -> Vec<Channel> {
    let (l, s) = match units {
        UnitSystem::Imperial => (("ft", "ft"), ("ft_s", "ft/s")),
        UnitSystem::Si => (("m", "m"), ("m_s", "m/s")),
    };
    let mut out = Vec::with_capacity(N_RIGID + vehicle.n_states());
    for axis in ["X", "Y", "Z"] {
        out.push(Channel::new(format!("eiPosition_{}_{axis}", l.0), l.1));
    }
    for axis in ["X", "Y", "Z"] {
        out.push(Channel::new(format!("eiVelocity_{}_{axis}", s.0), s.1));
    }
    for q in ["q0", "q1", "q2", "q3"] {
        out.push(Channel::new(q, "1"));
    }
    for r in ["p_rad_s", "q_rad_s", "r_rad_s"] {
        out.push(Channel::new(r, "rad/s"));
    }
    for (n, u) in vehicle.state_labels() {
        out.push(Channel::new(n, u));
    }
    out
}
