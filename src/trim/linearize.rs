//! Numerical linearization of the nonlinear equations of motion about any state and control
//! (Durham ch. 8: A = ∂f/∂x, B = ∂f/∂u at the reference), by central differences.
//!
//! Step choice: h_j = 10⁻⁵ · max(|x_j|, s_j) with s_j a typical magnitude of the variable
//! (1 m/s for velocities, 0.1 rad/s for rates, 0.1 rad for angles, 100 m for positions, 1
//! for engine states and fractions, 0.01 rad for surfaces, 1 N for thrust increments). The
//! central-difference truncation error is O(h²) ≈ 10⁻¹⁰ relative, round-off ≈ ε/h ≈ 10⁻¹¹;
//! [`Linearization::accuracy`] estimates the actual error as the largest change of any
//! entry when the steps are halved (Richardson), relative to the largest entry of its row.
//! Across a table breakpoint the model has a kink and the derivative is the mean of the
//! one-sided slopes. The presented models ([`trim_models`], [`jacobian_model`]) use the
//! halved step alone: the same matrices as [`Linearization::full`], at half the cost.
//!
//! The equations are those of a flat Earth: ẋ does not depend on the north and east
//! positions (Durham eqs. 7.2–7.5 never read them), so their columns of A are zero and are
//! not differenced.

use nalgebra::DMatrix;

use crate::dynamics::{self, DynamicsError, NonlinearModel};
use crate::effector::ControlKind;
use crate::linear::LinearModels;
use crate::state_space::{Signal, SignalKind, StateSpace};

/// The full Jacobians and their accuracy estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// Full model: all states (rigid body and engines), all controls.
    pub full: StateSpace,
    /// Largest estimated error of an entry, relative to the largest entry of its row.
    pub accuracy: f64,
}

fn state_scale(j: usize) -> f64 {
    match j {
        0..=2 => 1.0,
        3..=5 => 0.1,
        6..=8 => 0.1,
        9..=11 => 100.0,
        _ => 1.0,
    }
}

fn jacobians(
    model: &NonlinearModel,
    x: &[f64],
    u: &[f64],
    factor: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), DynamicsError> {
    let n = x.len();
    let m = u.len();
    let mut a = DMatrix::zeros(n, n);
    let mut b = DMatrix::zeros(n, m);
    let mut xs = x.to_vec();
    for j in 0..n {
        if j == dynamics::NORTH || j == dynamics::EAST {
            continue;
        }
        let h = factor * x[j].abs().max(state_scale(j));
        xs[j] = x[j] + h;
        let fp = model.evaluate(&xs, u)?.xdot;
        xs[j] = x[j] - h;
        let fm = model.evaluate(&xs, u)?.xdot;
        xs[j] = x[j];
        for i in 0..n {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let mut us = u.to_vec();
    for j in 0..m {
        let s = match model.controls[j].kind {
            ControlKind::Angle => 0.01,
            ControlKind::Fraction => 1.0,
            ControlKind::Force => 1.0,
        };
        let h = factor * u[j].abs().max(s);
        us[j] = u[j] + h;
        let fp = model.evaluate(x, &us)?.xdot;
        us[j] = u[j] - h;
        let fm = model.evaluate(x, &us)?.xdot;
        us[j] = u[j];
        for i in 0..n {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    Ok((a, b))
}

fn control_signal(model: &NonlinearModel, j: usize) -> Signal {
    let c = &model.controls[j];
    let mut s = Signal::new(&c.name, c.kind.si_unit());
    if let Some(role) = c.role {
        s.kind = match role {
            crate::effector::ControlRole::Thrust => SignalKind::ThrustControl,
            crate::effector::ControlRole::Pitch => SignalKind::PitchControl,
            crate::effector::ControlRole::Roll => SignalKind::RollControl,
            crate::effector::ControlRole::Yaw => SignalKind::YawControl,
        };
    }
    s
}

/// The step factor of the presented Jacobians (the halved step of the accuracy estimate).
const STEP: f64 = 0.5e-5;

/// Linearize ẋ = f(x, u) about (x, u): the full model with all states and controls, and
/// the accuracy estimate (twice the model evaluations of [`jacobian_model`]).
pub fn linearize(
    model: &NonlinearModel,
    x: &[f64],
    u: &[f64],
) -> Result<Linearization, DynamicsError> {
    let (a, b) = jacobians(model, x, u, 2.0 * STEP)?;
    let full = jacobian_model(model, x, u)?;
    let (a2, b2) = (&full.a, &full.b);
    let mut accuracy: f64 = 0.0;
    for i in 0..a.nrows() {
        let scale = a
            .row(i)
            .iter()
            .chain(b.row(i).iter())
            .fold(0.0f64, |s, v| s.max(v.abs()));
        if scale == 0.0 {
            continue;
        }
        for j in 0..a.ncols() {
            accuracy = accuracy.max((a[(i, j)] - a2[(i, j)]).abs() / scale);
        }
        for j in 0..b.ncols() {
            accuracy = accuracy.max((b[(i, j)] - b2[(i, j)]).abs() / scale);
        }
    }
    Ok(Linearization { full, accuracy })
}

/// The full linear model ẋ = A x + B u about (x, u), all states and controls, without the
/// accuracy estimate: the same matrices as [`linearize`]'s [`Linearization::full`].
pub fn jacobian_model(
    model: &NonlinearModel,
    x: &[f64],
    u: &[f64],
) -> Result<StateSpace, DynamicsError> {
    let (a, b) = jacobians(model, x, u, STEP)?;
    let states = model
        .state_labels()
        .iter()
        .enumerate()
        .map(|(k, (n, u))| {
            let mut s = Signal::new(n, u);
            if k >= crate::dynamics::N_RIGID {
                s.kind = crate::state_space::SignalKind::EngineState;
            }
            s
        })
        .collect();
    let inputs = (0..u.len()).map(|j| control_signal(model, j)).collect();
    Ok(StateSpace {
        name: "full".to_string(),
        states,
        inputs,
        a,
        b,
        time_unit: "s".to_string(),
        outputs: Vec::new(),
    })
}

/// The body-axis longitudinal (u, w, q, θ, then any engine states) and lateral-directional
/// (v, p, r, φ) blocks of a full linearization, with inputs (thrust, pitch) and (roll, yaw)
/// controls — the shape of [`crate::linear::linearize`] (without engine states). Valid as a decoupled pair when the trim is symmetric
/// (straight, wings-level, no sideslip); use [`Linearization::full`] otherwise.
pub fn blocks(model: &NonlinearModel, full: &StateSpace) -> LinearModels {
    use crate::effector::ControlRole::*;
    let pick = |name: &str, si: &[usize], roles: &[crate::effector::ControlRole]| {
        let ui: Vec<usize> = roles
            .iter()
            .filter_map(|&r| model.control_index(r))
            .collect();
        StateSpace {
            name: name.to_string(),
            states: si.iter().map(|&i| full.states[i].clone()).collect(),
            inputs: ui.iter().map(|&j| full.inputs[j].clone()).collect(),
            a: DMatrix::from_fn(si.len(), si.len(), |r, c| full.a[(si[r], si[c])]),
            b: DMatrix::from_fn(si.len(), ui.len(), |r, c| full.b[(si[r], ui[c])]),
            time_unit: "s".to_string(),
            outputs: Vec::new(),
        }
    };
    // Engine states (e.g. the F-16's power level) belong to the longitudinal block: through
    // them the throttle acts.
    let mut long = vec![dynamics::U, dynamics::W, dynamics::Q, dynamics::THETA];
    long.extend(dynamics::N_RIGID..full.states.len());
    LinearModels {
        longitudinal: pick("longitudinal", &long, &[Thrust, Pitch]),
        lateral: pick(
            "lateral",
            &[dynamics::V, dynamics::P, dynamics::R, dynamics::PHI],
            &[Roll, Yaw],
        ),
    }
}

/// The largest coupling between the longitudinal and lateral-directional blocks of a full
/// linearization, relative to the largest entry of the row: ≈ 0 when they decouple.
pub fn coupling(full: &StateSpace) -> f64 {
    let long = [dynamics::U, dynamics::W, dynamics::Q, dynamics::THETA];
    let lat = [dynamics::V, dynamics::P, dynamics::R, dynamics::PHI];
    let a = &full.a;
    let mut worst: f64 = 0.0;
    for (rows, cols) in [(&long, &lat), (&lat, &long)] {
        for &i in rows.iter() {
            let scale = a.row(i).iter().fold(0.0f64, |s, v| s.max(v.abs()));
            if scale == 0.0 {
                continue;
            }
            for &j in cols.iter() {
                worst = worst.max(a[(i, j)].abs() / scale);
            }
        }
    }
    worst
}

/// Replace w by α and v by β in body-axis blocks from [`blocks`] (any number of extra
/// longitudinal states after θ): Δα = (u₀Δw − w₀Δu)/V², Δβ = Δv/V (Durham app. A), with
/// (u₀, w₀) = V(cos α₀, sin α₀) at the trim; A' = T A T⁻¹, B' = T B.
pub fn to_alpha_beta(models: &LinearModels, airspeed: f64, alpha: f64) -> LinearModels {
    let (u0, w0) = (airspeed * alpha.cos(), airspeed * alpha.sin());
    let v2 = airspeed * airspeed;
    let n = models.longitudinal.n_states();
    let mut t = DMatrix::identity(n, n);
    t[(1, 0)] = -w0 / v2;
    t[(1, 1)] = u0 / v2;
    let mut t_inv = DMatrix::identity(n, n);
    t_inv[(1, 0)] = w0 / u0;
    t_inv[(1, 1)] = v2 / u0;
    let mut long_states = models.longitudinal.states.clone();
    long_states[1] = Signal::new("alpha", "rad");
    let nl = models.lateral.n_states();
    let mut lt = DMatrix::identity(nl, nl);
    lt[(0, 0)] = 1.0 / airspeed;
    let mut lt_inv = DMatrix::identity(nl, nl);
    lt_inv[(0, 0)] = airspeed;
    let mut lat_states = models.lateral.states.clone();
    lat_states[0] = Signal::new("beta", "rad");
    LinearModels {
        longitudinal: models.longitudinal.transformed(&t, &t_inv, long_states),
        lateral: models.lateral.transformed(&lt, &lt_inv, lat_states),
    }
}

/// The linear models of a trim, ready for `modes`, `transfer` and output.
#[derive(Debug, Clone, PartialEq)]
pub struct TrimModels {
    /// Longitudinal (u, α, q, θ, engine states) and lateral (β, p, r, φ) body-axis models,
    /// or the single full model.
    pub models: Vec<StateSpace>,
    /// Largest relative coupling between the blocks ([`coupling`]).
    pub coupling: f64,
}

/// Which linear models of a trim to present.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// The longitudinal and lateral-directional blocks, unless they couple by more than 1 %.
    Blocks,
    /// The full coupled model, always.
    Full,
}

/// Linearize a trimmed condition and present it: the decoupled blocks in (u, α, q, θ)/(β, p,
/// r, φ) when they couple by at most 1 % (relative, see [`coupling`]) and `shape` is
/// [`Shape::Blocks`], else the full coupled model (turns and pull-ups); units converted to
/// `units`.
pub fn trim_models(
    model: &NonlinearModel,
    trim: &super::Trim,
    shape: Shape,
    units: crate::units::UnitSystem,
) -> Result<TrimModels, DynamicsError> {
    let full = jacobian_model(model, &trim.state, &trim.controls)?;
    let coupling = coupling(&full);
    let models = if shape == Shape::Full || coupling > 1e-2 {
        vec![crate::linear::convert_units(&full, units)]
    } else {
        let ab = to_alpha_beta(&blocks(model, &full), trim.airspeed_m_s, trim.alpha_rad);
        vec![
            crate::linear::convert_units(&ab.longitudinal, units),
            crate::linear::convert_units(&ab.lateral, units),
        ]
    };
    Ok(TrimModels { models, coupling })
}
