//! Time integration of ẋ = f(t, x): fixed-step classical Runge–Kutta (RK4) and the adaptive
//! Dormand–Prince 5(4) pair with error control and its 4th-order continuous extension
//! (dense output), both with output at a requested interval, a stopping event located on
//! the step's interpolant, and a [`Termination`] saying why they stopped.
//!
//! References: Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.
//! (1993), §II.1 (RK4), §II.4 (step-size control, initial step, eq. 4.11–4.13), §II.6 (dense
//! output of DOPRI5, the coefficients of their code `dopri5`). The work arrays are allocated
//! once per run: a step allocates nothing.

use serde::Serialize;

/// Why a model could not evaluate its derivative (stops the integration).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelStop {
    /// What went out of range or failed.
    pub kind: ModelStopKind,
    /// A sentence for people.
    pub message: String,
}

/// The kind of a [`ModelStop`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelStopKind {
    /// The atmosphere model has no data at this altitude.
    Atmosphere,
    /// The vehicle model (e.g. an aerodynamic table) was asked outside its range.
    Vehicle,
    /// The position has no geodetic coordinates (e.g. near the centre of the Earth).
    Position,
    /// A value computed by the model is not finite.
    NotFinite,
}

/// A system ẋ = f(t, x) for the integrators.
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;
    /// Write ẋ = f(t, x) into `dx`. An `Err` stops the integration at the last accepted
    /// point.
    fn derivative(&self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelStop>;
    /// Called on every accepted state (e.g. to renormalize a quaternion). Default: nothing.
    fn project(&self, _x: &mut [f64]) {}
    /// A stopping event: the integration ends where this value crosses from positive to
    /// zero or negative (e.g. altitude above the ground). Default: none.
    fn event(&self, _t: f64, _x: &[f64]) -> Option<f64> {
        None
    }
    /// The stopping event's name, for [`Termination::Event`].
    fn event_name(&self) -> &'static str {
        "stopping event"
    }
}

/// Whether the event value crossed into the stopping region between two accepted points
/// (from positive to non-positive, or from zero to negative).
fn crossed(a: Option<f64>, b: Option<f64>) -> bool {
    matches!((a, b), (Some(ga), Some(gb)) if (ga > 0.0 && gb <= 0.0) || (ga == 0.0 && gb < 0.0))
}

/// Why an integration stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Termination {
    /// The requested final time was reached.
    ReachedEnd,
    /// The stopping event (e.g. ground contact) occurred; its time is the last output.
    Event {
        /// The event's name (e.g. "ground contact").
        name: String,
    },
    /// The model could not be evaluated (left a table's or the atmosphere's range).
    ModelStop(ModelStop),
    /// The state became NaN or infinite.
    NonFinite,
    /// The adaptive step fell below the minimum step.
    StepSizeUnderflow {
        /// The last step tried (s).
        step_s: f64,
    },
    /// The cap on the number of steps was reached.
    StepCap {
        /// Steps taken.
        steps: u64,
    },
}

impl Termination {
    /// Whether the run reached its final time.
    pub fn reached_end(&self) -> bool {
        matches!(self, Termination::ReachedEnd)
    }

    /// A short description for people.
    pub fn describe(&self) -> String {
        match self {
            Termination::ReachedEnd => "reached the final time".to_string(),
            Termination::Event { name } => format!("stopped by event: {name}"),
            Termination::ModelStop(m) => format!("stopped: {}", m.message),
            Termination::NonFinite => "stopped: the state became non-finite".to_string(),
            Termination::StepSizeUnderflow { step_s } => {
                format!("stopped: step size underflow (step {step_s:.3e} s)")
            }
            Termination::StepCap { steps } => format!("stopped: step cap reached ({steps} steps)"),
        }
    }
}

/// Counters of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct IntegratorStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (error too large; always 0 for RK4).
    pub rejected: u64,
    /// Derivative evaluations.
    pub evaluations: u64,
    /// Last time reached (s).
    pub final_time_s: f64,
}

/// What an integration returns besides the outputs it delivered.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IntegrationReport {
    /// Why it stopped.
    pub termination: Termination,
    /// Steps and evaluations.
    pub stats: IntegratorStats,
}

/// Which integrator, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "method", rename_all = "snake_case")]
pub enum Integrator {
    /// Classical 4th-order Runge–Kutta with a fixed step.
    Rk4(Rk4Options),
    /// Dormand–Prince 5(4), adaptive.
    Dopri5(Dopri5Options),
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator::Dopri5(Dopri5Options::default())
    }
}

/// Fixed-step RK4 parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rk4Options {
    /// The largest step (s). Each output interval is cut into the fewest equal steps no longer
    /// than this, so outputs fall on step boundaries.
    pub step_s: f64,
    /// Cap on the number of steps.
    pub max_steps: u64,
}

impl Default for Rk4Options {
    fn default() -> Self {
        Rk4Options {
            step_s: 0.01,
            max_steps: 100_000_000,
        }
    }
}

/// Dormand–Prince 5(4) parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Dopri5Options {
    /// Relative tolerance of the local error estimate.
    pub rtol: f64,
    /// Absolute tolerance (state units; the same for every state).
    pub atol: f64,
    /// First step (s); `None` chooses it (Hairer's `hinit`).
    pub initial_step_s: Option<f64>,
    /// Largest step (s); `None` for no limit.
    pub max_step_s: Option<f64>,
    /// Smallest step relative to the time scale, |h| ≥ `min_step_rel` · max(|t|, 1 s).
    pub min_step_rel: f64,
    /// Cap on accepted steps.
    pub max_steps: u64,
    /// Cap on consecutive rejections of one step.
    pub max_rejections: u32,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Dopri5Options {
            rtol: 1e-10,
            atol: 1e-10,
            initial_step_s: None,
            max_step_s: None,
            min_step_rel: 1e-14,
            max_steps: 10_000_000,
            max_rejections: 60,
        }
    }
}

/// Why an integration could not start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// A parameter is not positive and finite.
    #[error("{what} must be positive and finite, got {value}")]
    BadParameter {
        /// The parameter.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// The initial state has the wrong size or is not finite.
    #[error("the initial state must have {expected} finite entries")]
    BadInitialState {
        /// Expected number of states.
        expected: usize,
    },
    /// The initial state is already past the stopping event (e.g. below the ground).
    #[error("the initial state is already past the {event} (event value {value})")]
    PastEvent {
        /// The event's name.
        event: &'static str,
        /// The event function at the start (negative).
        value: f64,
    },
    /// The derivative cannot be evaluated at the initial state.
    #[error("the model cannot be evaluated at the initial state: {0}")]
    InitialState(String),
}

/// The number of output times: t₀ + k·dt for k = 0, 1, … while below t₀ + duration, and
/// t₀ + duration itself (so 30 s at 0.1 s gives 301 points, 1 s at 0.3 s gives 0, 0.3, 0.6,
/// 0.9, 1); a relative slack of 1e-9 keeps 30 s / 0.1 s from counting an extra point.
pub fn output_count(duration_s: f64, dt_s: f64) -> f64 {
    (duration_s / dt_s - 1e-9).ceil().max(1.0) + 1.0
}

/// The most output times [`integrate`] accepts (they are held in memory).
const MAX_OUTPUT_TIMES: f64 = 1e8;

/// The output times t₀ + k·dt of a run of `duration_s` (see [`output_count`]).
pub fn output_times(t0: f64, duration_s: f64, dt_s: f64) -> Vec<f64> {
    let n_out = output_count(duration_s, dt_s) as u64;
    (0..n_out)
        .map(|k| {
            if k + 1 >= n_out {
                t0 + duration_s
            } else {
                t0 + k as f64 * dt_s
            }
        })
        .collect()
}

/// Integrate from (t0, x0) for `duration_s`, calling `output(t, x)` at t0 + k·dt. The
/// stopping event, if any, adds a last output at the located event time.
pub fn integrate<S: OdeSystem, F: FnMut(f64, &[f64])>(
    system: &S,
    integrator: &Integrator,
    t0: f64,
    x0: &[f64],
    duration_s: f64,
    dt_s: f64,
    output: F,
) -> Result<IntegrationReport, IntegrateError> {
    for (what, value) in [("duration", duration_s), ("output interval", dt_s)] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(IntegrateError::BadParameter { what, value });
        }
    }
    let count = output_count(duration_s, dt_s);
    if count.is_nan() || count > MAX_OUTPUT_TIMES {
        return Err(IntegrateError::BadParameter {
            what: "number of output times (at most 1e8)",
            value: count,
        });
    }
    integrate_at(
        system,
        integrator,
        x0,
        &output_times(t0, duration_s, dt_s),
        output,
    )
}

/// Integrate from (`times[0]`, x0) to the last of `times` (strictly increasing, at least
/// two), calling `output(t, x)` at each of them; RK4 cuts each interval into the fewest
/// equal steps no longer than its step. The stopping event, if any, adds a last output at
/// the located event time.
pub fn integrate_at<S: OdeSystem, F: FnMut(f64, &[f64])>(
    system: &S,
    integrator: &Integrator,
    x0: &[f64],
    times: &[f64],
    mut output: F,
) -> Result<IntegrationReport, IntegrateError> {
    let increasing = times.len() >= 2
        && times.iter().all(|t| t.is_finite())
        && times.windows(2).all(|w| w[1] > w[0]);
    if !increasing {
        return Err(IntegrateError::BadParameter {
            what: "output times (at least two, increasing)",
            value: times.len() as f64,
        });
    }
    let t0 = times[0];
    let n = system.dim();
    if x0.len() != n || x0.iter().any(|v| !v.is_finite()) {
        return Err(IntegrateError::BadInitialState { expected: n });
    }
    let mut x = x0.to_vec();
    system.project(&mut x);
    let mut f0 = vec![0.0; n];
    system
        .derivative(t0, &x, &mut f0)
        .map_err(|e| IntegrateError::InitialState(e.message))?;
    if let Some(g) = system.event(t0, &x)
        && g < 0.0
    {
        return Err(IntegrateError::PastEvent {
            event: system.event_name(),
            value: g,
        });
    }
    match integrator {
        Integrator::Rk4(o) => {
            if !(o.step_s > 0.0 && o.step_s.is_finite()) {
                return Err(IntegrateError::BadParameter {
                    what: "RK4 step",
                    value: o.step_s,
                });
            }
            Ok(rk4(system, o, x, f0, times, &mut output))
        }
        Integrator::Dopri5(o) => {
            for (what, value) in [
                ("relative tolerance", o.rtol),
                ("absolute tolerance", o.atol),
            ] {
                if !(value > 0.0 && value.is_finite()) {
                    return Err(IntegrateError::BadParameter { what, value });
                }
            }
            Ok(dopri5(system, o, x, f0, times, &mut output))
        }
    }
}

/// Work arrays shared by both methods.
struct Work {
    k: [Vec<f64>; 7],
    tmp: Vec<f64>,
    x1: Vec<f64>,
    interp: Vec<f64>,
}

impl Work {
    fn new(n: usize) -> Work {
        Work {
            k: std::array::from_fn(|_| vec![0.0; n]),
            tmp: vec![0.0; n],
            x1: vec![0.0; n],
            interp: vec![0.0; n],
        }
    }
}

fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// Locate the zero of the event on [ta, tb] (g(ta) > 0 ≥ g(tb)) by bisection on an
/// interpolant `state(t, out)`; at most 200 halvings, to |Δt| ≤ 1e-12 (1 + |t|).
fn locate_event<S: OdeSystem>(
    system: &S,
    ta: f64,
    tb: f64,
    mut state: impl FnMut(f64, &mut [f64]),
    buf: &mut [f64],
) -> f64 {
    let (mut lo, mut hi) = (ta, tb);
    for _ in 0..200 {
        if hi - lo <= 1e-12 * (1.0 + hi.abs()) {
            break;
        }
        let mid = 0.5 * (lo + hi);
        state(mid, buf);
        match system.event(mid, buf) {
            Some(g) if g > 0.0 => lo = mid,
            _ => hi = mid,
        }
    }
    hi
}

/// Cubic Hermite interpolation between (x0, f0) at t0 and (x1, f1) at t0 + h.
fn hermite(x0: &[f64], f0: &[f64], x1: &[f64], f1: &[f64], h: f64, theta: f64, out: &mut [f64]) {
    let t2 = theta * theta;
    let t3 = t2 * theta;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + theta;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    for i in 0..out.len() {
        out[i] = h00 * x0[i] + h10 * h * f0[i] + h01 * x1[i] + h11 * h * f1[i];
    }
}

#[allow(clippy::too_many_arguments)]
fn rk4<S: OdeSystem, F: FnMut(f64, &[f64])>(
    system: &S,
    o: &Rk4Options,
    mut x: Vec<f64>,
    mut f0: Vec<f64>,
    times: &[f64],
    output: &mut F,
) -> IntegrationReport {
    let t0 = times[0];
    let n = x.len();
    let mut w = Work::new(n);
    let mut stats = IntegratorStats {
        evaluations: 1,
        final_time_s: t0,
        ..Default::default()
    };
    output(t0, &x);
    let mut g_prev = system.event(t0, &x);
    let mut t = t0;
    let finish = |termination, stats: IntegratorStats| IntegrationReport { termination, stats };
    for &t_end in &times[1..] {
        let t_start = t;
        let sub = ((t_end - t_start) / o.step_s * (1.0 - 1e-12))
            .ceil()
            .max(1.0) as u64;
        for j in 0..sub {
            if stats.steps >= o.max_steps {
                return finish(Termination::StepCap { steps: stats.steps }, stats);
            }
            let t_next = if j + 1 == sub {
                t_end
            } else {
                t_start + (j + 1) as f64 * (t_end - t_start) / sub as f64
            };
            let h = t_next - t;
            // k1 = f0 (already evaluated at (t, x)).
            let [k1, k2, k3, k4, ..] = &mut w.k;
            k1.copy_from_slice(&f0);
            let stages: Result<(), ModelStop> = (|| {
                for i in 0..n {
                    w.tmp[i] = x[i] + 0.5 * h * k1[i];
                }
                system.derivative(t + 0.5 * h, &w.tmp, k2)?;
                for i in 0..n {
                    w.tmp[i] = x[i] + 0.5 * h * k2[i];
                }
                system.derivative(t + 0.5 * h, &w.tmp, k3)?;
                for i in 0..n {
                    w.tmp[i] = x[i] + h * k3[i];
                }
                system.derivative(t + h, &w.tmp, k4)?;
                Ok(())
            })();
            stats.evaluations += 3;
            if let Err(e) = stages {
                return finish(Termination::ModelStop(e), stats);
            }
            for i in 0..n {
                w.x1[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
            }
            system.project(&mut w.x1);
            if !all_finite(&w.x1) {
                return finish(Termination::NonFinite, stats);
            }
            // f at the new point: next step's k1, and the Hermite slope for events.
            let f1 = &mut w.k[4];
            stats.evaluations += 1;
            if let Err(e) = system.derivative(t_next, &w.x1, f1) {
                // The step itself is valid: keep it, then stop.
                stats.steps += 1;
                std::mem::swap(&mut x, &mut w.x1);
                t = t_next;
                stats.final_time_s = t;
                if j + 1 == sub {
                    output(t, &x);
                }
                return finish(Termination::ModelStop(e), stats);
            }
            stats.steps += 1;
            let g_new = system.event(t_next, &w.x1);
            if crossed(g_prev, g_new) {
                let (x0s, f0s, x1s, f1s) = (&x, &f0, &w.x1, &w.k[4]);
                let te = locate_event(
                    system,
                    t,
                    t_next,
                    |tt, out| hermite(x0s, f0s, x1s, f1s, h, (tt - t) / h, out),
                    &mut w.interp,
                );
                hermite(x0s, f0s, x1s, f1s, h, (te - t) / h, &mut w.tmp);
                stats.final_time_s = te;
                output(te, &w.tmp);
                return finish(
                    Termination::Event {
                        name: system.event_name().to_string(),
                    },
                    stats,
                );
            }
            g_prev = g_new;
            std::mem::swap(&mut x, &mut w.x1);
            f0.copy_from_slice(&w.k[4]);
            t = t_next;
            stats.final_time_s = t;
        }
        output(t, &x);
    }
    finish(Termination::ReachedEnd, stats)
}

// Dormand–Prince 5(4) coefficients (Hairer, Nørsett & Wanner, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients b̂ − b.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's `dopri5`, the 4th-order continuous extension).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The dense-output polynomial of one step: y(t_old + θh) =
/// r1 + θ(r2 + (1−θ)(r3 + θ(r4 + (1−θ) r5))).
struct Dense {
    r: [Vec<f64>; 5],
}

impl Dense {
    fn eval(&self, theta: f64, out: &mut [f64]) {
        let t1 = 1.0 - theta;
        let [r1, r2, r3, r4, r5] = &self.r;
        for i in 0..out.len() {
            out[i] = r1[i] + theta * (r2[i] + t1 * (r3[i] + theta * (r4[i] + t1 * r5[i])));
        }
    }
}

fn error_norm(x: &[f64], x1: &[f64], err: &[f64], rtol: f64, atol: f64) -> f64 {
    let mut s = 0.0;
    for i in 0..x.len() {
        let sc = atol + rtol * x[i].abs().max(x1[i].abs());
        let e = err[i] / sc;
        s += e * e;
    }
    (s / x.len() as f64).sqrt()
}

/// Hairer's initial step (HNW §II.4): h from ‖x‖/‖f‖ and a second derivative estimate.
fn initial_step<S: OdeSystem>(
    system: &S,
    o: &Dopri5Options,
    t: f64,
    x: &[f64],
    f0: &[f64],
    w: &mut Work,
    hmax: f64,
) -> (f64, u64) {
    let n = x.len();
    let sc = |i: usize| o.atol + o.rtol * x[i].abs();
    let norm = |v: &[f64]| {
        (v.iter()
            .enumerate()
            .map(|(i, a)| (a / sc(i)).powi(2))
            .sum::<f64>()
            / n as f64)
            .sqrt()
    };
    let d0 = norm(x);
    let d1 = norm(f0);
    let mut h0 = if d0 < 1e-10 || d1 < 1e-10 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(hmax);
    for i in 0..n {
        w.tmp[i] = x[i] + h0 * f0[i];
    }
    let f1 = &mut w.k[1];
    if system.derivative(t + h0, &w.tmp, f1).is_err() {
        return (h0 * 1e-3, 1);
    }
    let diff: Vec<f64> = (0..n).map(|i| f1[i] - f0[i]).collect();
    let d2 = norm(&diff) / h0;
    let dm = d1.max(d2);
    let h1 = if dm <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dm).powf(1.0 / 5.0)
    };
    ((100.0 * h0).min(h1).min(hmax), 1)
}

#[allow(clippy::too_many_arguments)]
fn dopri5<S: OdeSystem, F: FnMut(f64, &[f64])>(
    system: &S,
    o: &Dopri5Options,
    mut x: Vec<f64>,
    f0: Vec<f64>,
    times: &[f64],
    output: &mut F,
) -> IntegrationReport {
    let t0 = times[0];
    let n_out = times.len();
    let n = x.len();
    let mut w = Work::new(n);
    let mut dense = Dense {
        r: std::array::from_fn(|_| vec![0.0; n]),
    };
    let mut err = vec![0.0; n];
    let mut stats = IntegratorStats {
        evaluations: 1,
        final_time_s: t0,
        ..Default::default()
    };
    let t_final = times[n_out - 1];
    let hmax = o.max_step_s.unwrap_or(f64::INFINITY).min(t_final - t0);
    w.k[0].copy_from_slice(&f0);
    let mut h = match o.initial_step_s {
        Some(h) if h > 0.0 && h.is_finite() => h.min(hmax),
        _ => {
            let (h, ev) = initial_step(system, o, t0, &x, &f0, &mut w, hmax);
            stats.evaluations += ev;
            h
        }
    };
    output(t0, &x);
    let mut next_out = 1usize;
    let mut t = t0;
    let mut g_prev = system.event(t0, &x);
    let mut rejections = 0u32;
    let mut last_rejected = false;
    let finish = |termination, stats: IntegratorStats| IntegrationReport { termination, stats };
    while t < t_final {
        if stats.steps >= o.max_steps {
            return finish(Termination::StepCap { steps: stats.steps }, stats);
        }
        let h_min = o.min_step_rel * t.abs().max(1.0);
        if h < h_min {
            return finish(Termination::StepSizeUnderflow { step_s: h }, stats);
        }
        // Do not step far past the end (keeps the last interpolation well inside a step).
        if t + 1.01 * h >= t_final {
            h = t_final - t;
        }
        let stages: Result<(), ModelStop> = (|| {
            let [k1, k2, k3, k4, k5, k6, k7] = &mut w.k;
            let tmp = &mut w.tmp;
            for i in 0..n {
                tmp[i] = x[i] + h * A21 * k1[i];
            }
            system.derivative(t + C2 * h, tmp, k2)?;
            for i in 0..n {
                tmp[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
            }
            system.derivative(t + C3 * h, tmp, k3)?;
            for i in 0..n {
                tmp[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
            }
            system.derivative(t + C4 * h, tmp, k4)?;
            for i in 0..n {
                tmp[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
            }
            system.derivative(t + C5 * h, tmp, k5)?;
            for i in 0..n {
                tmp[i] = x[i]
                    + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
            }
            system.derivative(t + h, tmp, k6)?;
            for i in 0..n {
                w.x1[i] = x[i]
                    + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
            }
            system.derivative(t + h, &w.x1, k7)?;
            Ok(())
        })();
        stats.evaluations += 6;
        if let Err(e) = stages {
            // A stage left the model's range: retry with a smaller step a bounded number of
            // times (the boundary may lie beyond the next output), then stop.
            rejections += 1;
            stats.rejected += 1;
            if rejections > o.max_rejections || h <= 4.0 * h_min {
                return finish(Termination::ModelStop(e), stats);
            }
            h *= 0.25;
            last_rejected = true;
            continue;
        }
        let [k1, _, k3, k4, k5, k6, k7] = &w.k;
        for i in 0..n {
            err[i] =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
        }
        let e = error_norm(&x, &w.x1, &err, o.rtol, o.atol);
        if !e.is_finite() {
            rejections += 1;
            stats.rejected += 1;
            if rejections > o.max_rejections {
                return finish(Termination::NonFinite, stats);
            }
            h *= 0.1;
            last_rejected = true;
            continue;
        }
        if e > 1.0 {
            rejections += 1;
            stats.rejected += 1;
            if rejections > o.max_rejections {
                return finish(Termination::StepSizeUnderflow { step_s: h }, stats);
            }
            h *= (0.9 * e.powf(-0.2)).max(0.2);
            last_rejected = true;
            continue;
        }
        // Accepted: build the dense output before moving on.
        {
            let [k1, _, k3, k4, k5, k6, k7] = &w.k;
            let [r1, r2, r3, r4, r5] = &mut dense.r;
            for i in 0..n {
                r1[i] = x[i];
                r2[i] = w.x1[i] - x[i];
                r3[i] = h * k1[i] - r2[i];
                r4[i] = r2[i] - h * k7[i] - r3[i];
                r5[i] = h
                    * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i]);
            }
        }
        stats.steps += 1;
        let t_new = if (t_final - (t + h)).abs() <= 1e-12 * t_final.abs().max(1.0) {
            t_final
        } else {
            t + h
        };
        system.project(&mut w.x1);
        if !all_finite(&w.x1) {
            return finish(Termination::NonFinite, stats);
        }
        let g_new = system.event(t_new, &w.x1);
        let event_time = if crossed(g_prev, g_new) {
            let d = &dense;
            Some(locate_event(
                system,
                t,
                t_new,
                |tt, out| d.eval((tt - t) / h, out),
                &mut w.interp,
            ))
        } else {
            None
        };
        let stop_at = event_time.unwrap_or(t_new);
        while next_out < n_out {
            let to = times[next_out];
            if to > stop_at + 1e-12 * to.abs().max(1.0) {
                break;
            }
            if to >= t_new - 1e-12 * to.abs().max(1.0) && event_time.is_none() {
                output(t_new, &w.x1);
            } else {
                dense.eval((to - t) / h, &mut w.interp);
                output(to, &w.interp);
            }
            next_out += 1;
        }
        if let Some(te) = event_time {
            dense.eval((te - t) / h, &mut w.interp);
            stats.final_time_s = te;
            output(te, &w.interp);
            return finish(
                Termination::Event {
                    name: system.event_name().to_string(),
                },
                stats,
            );
        }
        g_prev = g_new;
        std::mem::swap(&mut x, &mut w.x1);
        w.k.swap(0, 6); // FSAL: k7 of this step is k1 of the next.
        t = t_new;
        stats.final_time_s = t;
        // Step-size control (HNW eq. II.4.13 with fac = 0.9, facmin = 0.2, facmax = 10; no
        // increase right after a rejection).
        let fac_max = if last_rejected { 1.0 } else { 10.0 };
        let fac = if e == 0.0 {
            fac_max
        } else {
            (0.9 * e.powf(-0.2)).clamp(0.2, fac_max)
        };
        h = (h * fac).min(hmax);
        rejections = 0;
        last_rejected = false;
    }
    finish(Termination::ReachedEnd, stats)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator ẍ = −x: x = cos t.
    struct Oscillator;
    impl OdeSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelStop> {
            dx[0] = x[1];
            dx[1] = -x[0];
            Ok(())
        }
    }

    /// Falling from 100 m: event at h = 0.
    struct Drop;
    impl OdeSystem for Drop {
        fn dim(&self) -> usize {
            2
        }
        fn derivative(&self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), ModelStop> {
            dx[0] = x[1];
            dx[1] = -9.81;
            Ok(())
        }
        fn event(&self, _t: f64, x: &[f64]) -> Option<f64> {
            Some(x[0])
        }
    }

    fn run(
        i: &Integrator,
        s: &impl OdeSystem,
        x0: &[f64],
        dur: f64,
        dt: f64,
    ) -> (Vec<(f64, Vec<f64>)>, IntegrationReport) {
        let mut out = Vec::new();
        let r = integrate(s, i, 0.0, x0, dur, dt, |t, x| out.push((t, x.to_vec()))).unwrap();
        (out, r)
    }

    #[test]
    fn rk4_is_fourth_order() {
        let err = |h: f64| {
            let i = Integrator::Rk4(Rk4Options {
                step_s: h,
                ..Default::default()
            });
            let (out, _) = run(&i, &Oscillator, &[1.0, 0.0], 10.0, 1.0);
            let x = &out.last().unwrap().1;
            (x[0] - 10f64.cos()).hypot(x[1] + 10f64.sin())
        };
        let ratio = err(0.02) / err(0.01);
        assert!((ratio - 16.0).abs() < 0.5, "{ratio}");
    }

    #[test]
    fn dopri5_meets_its_tolerance_with_dense_output() {
        let i = Integrator::Dopri5(Dopri5Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Default::default()
        });
        let (out, r) = run(&i, &Oscillator, &[1.0, 0.0], 20.0, 0.1);
        assert_eq!(out.len(), 201);
        assert!(r.termination.reached_end());
        let worst = out
            .iter()
            .map(|(t, x)| (x[0] - t.cos()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-8, "{worst}");
        assert!(
            r.stats.steps > 0 && r.stats.evaluations == 6 * (r.stats.steps + r.stats.rejected) + 2
        );
        // At a loose tolerance, far fewer steps than outputs: outputs come from the
        // 4th-order interpolant, accurate to about the tolerance.
        let i = Integrator::Dopri5(Dopri5Options {
            rtol: 1e-6,
            atol: 1e-9,
            ..Default::default()
        });
        let (out, r) = run(&i, &Oscillator, &[1.0, 0.0], 20.0, 0.1);
        assert!(r.stats.steps < 150, "{:?}", r.stats);
        let worst = out
            .iter()
            .map(|(t, x)| (x[0] - t.cos()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-5, "{worst}");
    }

    #[test]
    fn events_are_located_on_the_interpolant() {
        let t_hit = (2.0 * 100.0 / 9.81f64).sqrt();
        for i in [
            Integrator::Rk4(Rk4Options::default()),
            Integrator::Dopri5(Dopri5Options::default()),
        ] {
            let (out, r) = run(&i, &Drop, &[100.0, 0.0], 10.0, 0.1);
            assert!(matches!(r.termination, Termination::Event { .. }), "{r:?}");
            let (t, x) = out.last().unwrap();
            assert!((t - t_hit).abs() < 1e-9, "{t} vs {t_hit}");
            assert!(x[0].abs() < 1e-8);
        }
    }

    #[test]
    fn a_partial_last_interval_ends_at_the_duration() {
        for i in [
            Integrator::Rk4(Rk4Options::default()),
            Integrator::Dopri5(Dopri5Options::default()),
        ] {
            let (out, r) = run(&i, &Oscillator, &[1.0, 0.0], 1.0, 0.3);
            let t: Vec<f64> = out.iter().map(|(t, _)| *t).collect();
            assert_eq!(t.len(), 5);
            assert_eq!(t[4], 1.0);
            assert!((t[3] - 0.9).abs() < 1e-15);
            assert!((out[4].1[0] - 1f64.cos()).abs() < 1e-8);
            assert!(r.termination.reached_end());
        }
        assert_eq!(output_count(30.0, 0.1), 301.0);
        assert_eq!(output_count(2.0, 0.5), 5.0);
    }

    #[test]
    fn bad_parameters_are_errors() {
        let i = Integrator::default();
        let r = integrate(&Oscillator, &i, 0.0, &[1.0, 0.0], 1.0, 0.0, |_, _| {});
        assert!(matches!(r, Err(IntegrateError::BadParameter { .. })));
        let r = integrate(&Oscillator, &i, 0.0, &[f64::NAN, 0.0], 1.0, 0.1, |_, _| {});
        assert!(matches!(r, Err(IntegrateError::BadInitialState { .. })));
    }

    #[test]
    fn step_cap_stops_the_run() {
        let i = Integrator::Rk4(Rk4Options {
            step_s: 0.01,
            max_steps: 10,
        });
        let (out, r) = run(&i, &Oscillator, &[1.0, 0.0], 1.0, 0.1);
        assert_eq!(r.termination, Termination::StepCap { steps: 10 });
        assert_eq!(out.len(), 2);
    }
}
