//! Linear time-invariant state-space models ẋ = A x + B u, with named, unit-labelled
//! states and inputs, and the linearization of Durham's derivative model (ch. 8, app. A/B).

mod derivative_model;
mod transform;

pub use derivative_model::{
    DimensionalDerivatives, LinearModels, LinearizeError, dimensional_derivatives, linearize,
    nondimensional_models,
};
pub use transform::{
    StateSet, convert_units, nondimensionalize, to_alpha_beta_states, to_body_axes,
    without_ignorable_states,
};

use nalgebra::DMatrix;
use serde::Serialize;

/// A named signal of a linear model: a state, an input or an output.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Signal {
    /// Short name in the field's notation, e.g. `alpha`, `q`, `theta`, `elevator`.
    pub name: String,
    /// Unit of the signal, e.g. `rad`, `ft/s`, `rad/s`, `deg`, `1` (non-dimensional).
    pub unit: String,
    /// What the signal physically is, when known; mode identification relies on this.
    pub kind: SignalKind,
}

impl Signal {
    /// A signal whose kind is inferred from its name (see [`SignalKind::from_name`]).
    pub fn new(name: &str, unit: &str) -> Self {
        Signal {
            name: name.to_string(),
            unit: unit.to_string(),
            kind: SignalKind::from_name(name),
        }
    }

    /// `name (unit)`, as used in row and column labels.
    pub fn label(&self) -> String {
        format!("{} ({})", self.name, self.unit)
    }
}

/// The physical meaning of a state or input, independent of its unit and scaling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SignalKind {
    /// Axial velocity perturbation u, or airspeed V (dimensional or V̂ = ΔV/V).
    Speed,
    /// Normal velocity w (body or stability axes).
    NormalVelocity,
    /// Angle of attack α.
    AngleOfAttack,
    /// Pitch rate q (or q̂).
    PitchRate,
    /// Pitch attitude θ.
    PitchAttitude,
    /// Flight-path angle γ.
    FlightPathAngle,
    /// Altitude h (or a height perturbation).
    Altitude,
    /// Lateral velocity v.
    SideVelocity,
    /// Sideslip angle β.
    Sideslip,
    /// Roll rate p (or p̂).
    RollRate,
    /// Yaw rate r (or r̂).
    YawRate,
    /// Bank angle φ.
    Bank,
    /// Heading ψ.
    Heading,
    /// An engine state (spool speed, power level) of a nonlinear model with engine lag.
    EngineState,
    /// Pitch-axis control δ_m (elevator).
    PitchControl,
    /// Roll-axis control δ_ℓ (aileron).
    RollControl,
    /// Yaw-axis control δ_n (rudder).
    YawControl,
    /// Thrust control δ_T (throttle).
    ThrustControl,
    /// Anything else.
    Other,
}

impl SignalKind {
    /// Infer the kind from a conventional name (case-insensitive): `u`, `V`, `Vhat`, `w`,
    /// `alpha`, `q`, `qhat`, `theta`, `gamma`, `h`, `v`, `beta`, `p`, `phat`, `r`, `rhat`,
    /// `phi`, `psi`, and the control names `elevator`/`dm`, `aileron`/`dl`, `rudder`/`dn`,
    /// `throttle`/`dT`.
    pub fn from_name(name: &str) -> Self {
        // `V` (airspeed) and `v` (side velocity) differ only by case.
        match name {
            "V" | "Vhat" | "V_hat" | "dV" => return SignalKind::Speed,
            "v" => return SignalKind::SideVelocity,
            "dT" | "delta_T" => return SignalKind::ThrustControl,
            _ => {}
        }
        match name.to_ascii_lowercase().as_str() {
            "u" | "uhat" | "u_hat" | "speed" | "airspeed" | "tas" => SignalKind::Speed,
            "w" => SignalKind::NormalVelocity,
            "alpha" | "aoa" => SignalKind::AngleOfAttack,
            "q" | "qhat" | "q_hat" => SignalKind::PitchRate,
            "theta" => SignalKind::PitchAttitude,
            "gamma" => SignalKind::FlightPathAngle,
            "h" | "altitude" | "height" => SignalKind::Altitude,
            "beta" => SignalKind::Sideslip,
            "p" | "phat" | "p_hat" => SignalKind::RollRate,
            "r" | "rhat" | "r_hat" => SignalKind::YawRate,
            "phi" => SignalKind::Bank,
            "psi" => SignalKind::Heading,
            "elevator" | "dm" | "delta_m" | "de" | "delta_e" | "stabilator" => {
                SignalKind::PitchControl
            }
            "aileron" | "dl" | "delta_l" | "da" | "delta_a" => SignalKind::RollControl,
            "rudder" | "dn" | "delta_n" | "dr" | "delta_r" => SignalKind::YawControl,
            "throttle" | "thrust" | "delta_t" | "power" => SignalKind::ThrustControl,
            _ => SignalKind::Other,
        }
    }
}

/// A linear time-invariant model ẋ = A x + B u.
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    /// Which subsystem this is, e.g. `longitudinal` or `lateral`.
    pub name: String,
    /// The states x, in order.
    pub states: Vec<Signal>,
    /// The inputs u, in order.
    pub inputs: Vec<Signal>,
    /// System matrix A (n × n).
    pub a: DMatrix<f64>,
    /// Control matrix B (n × m).
    pub b: DMatrix<f64>,
    /// Time unit of the model: `s` for dimensional models, `t_hat` (t / (c̄/2V)) for
    /// Durham's non-dimensional form.
    pub time_unit: String,
}

impl StateSpace {
    /// Number of states n.
    pub fn n_states(&self) -> usize {
        self.states.len()
    }

    /// Index of the first state of the given kind.
    pub fn state_index(&self, kind: SignalKind) -> Option<usize> {
        self.states.iter().position(|s| s.kind == kind)
    }

    /// The same model in the states x' = T x (A' = T A T⁻¹, B' = T B; Durham eq. 3.10 with
    /// a general invertible T). `T` must be invertible; the caller supplies T⁻¹ as well so
    /// that no numerical inversion is needed for the structured transformations used here.
    pub fn transformed(
        &self,
        t: &DMatrix<f64>,
        t_inv: &DMatrix<f64>,
        states: Vec<Signal>,
    ) -> StateSpace {
        StateSpace {
            name: self.name.clone(),
            states,
            inputs: self.inputs.clone(),
            a: t * &self.a * t_inv,
            b: t * &self.b,
            time_unit: self.time_unit.clone(),
        }
    }
}

/// Which form of Durham's linear equations to produce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Form {
    /// Dimensional equations 8.11–8.12 (time in seconds).
    Dimensional,
    /// Non-dimensional equations 8.13–8.14 (time t̂ = t/(c̄/2V)); stability axes only.
    Nondimensional,
}

/// How to present the linear models of an aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelOptions {
    pub states: StateSet,
    pub axes: crate::aircraft::Axes,
    pub form: Form,
    /// Output unit system; `None` keeps the aircraft file's.
    pub units: Option<crate::units::UnitSystem>,
    /// Trim the aircraft's nonlinear model at this condition and linearize it numerically,
    /// instead of using the file's linear models. A file that holds only a nonlinear model is
    /// trimmed in steady level flight at its reference condition when this is `None`.
    pub trim: Option<crate::trim::TrimSpec>,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            states: StateSet::AlphaBeta,
            axes: crate::aircraft::Axes::Stability,
            form: Form::Dimensional,
            units: None,
            trim: None,
        }
    }
}

/// Linear models of an aircraft, with notes on options that did not apply.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedModels {
    pub models: Vec<StateSpace>,
    /// Options that were ignored or adjusted, for the user's information.
    pub notes: Vec<String>,
    /// True airspeed of the flight condition (m/s), when the file defines one.
    pub airspeed_m_s: Option<f64>,
}

/// The linear models of an aircraft as requested: linearized (derivative models) or as
/// given (state-space files), in the requested states, axes, form and units.
pub fn prepare_models(
    aircraft: &crate::aircraft::Aircraft,
    opts: &ModelOptions,
) -> Result<PreparedModels, LinearizeError> {
    use crate::aircraft::{Axes, Model};
    let units = opts.units.unwrap_or(aircraft.units);
    let mut notes = Vec::new();
    let mut airspeed_m_s = None;
    let nonlinear_only = matches!(&aircraft.model, Model::StateSpace(m) if m.is_empty());
    let trim_spec = match (&opts.trim, &aircraft.nonlinear) {
        (Some(spec), _) => Some(spec.clone()),
        (None, Some(model)) if nonlinear_only => Some(reference_level_flight(model)?),
        _ => None,
    };
    let models = match (&trim_spec, &aircraft.model) {
        (Some(spec), _) => {
            let model = aircraft.nonlinear.as_ref().ok_or_else(|| {
                LinearizeError::MissingInput(
                    "--trim needs a nonlinear model: this file holds state-space matrices only"
                        .to_string(),
                )
            })?;
            let (trim, mut models) = trim_and_linearize(model, spec, units)?;
            if let [full] = models.as_mut_slice() {
                let (reduced, removed) = without_ignorable_states(full);
                if !removed.is_empty() {
                    notes.push(format!(
                        "states nothing depends on were left out of the full model: {}",
                        removed.join(", ")
                    ));
                    *full = reduced;
                }
            }
            notes.push(format!(
                "trimmed at V = {:.2} m/s, h = {:.0} m, gamma = {:.2} deg, bank = {:.2} deg \
                 (alpha = {:.3} deg); numerical linearization, body axes{}",
                trim.airspeed_m_s,
                trim.altitude_m,
                trim.gamma_rad.to_degrees(),
                trim.bank_rad.to_degrees(),
                trim.alpha_rad.to_degrees(),
                if models.len() == 1 {
                    "; the longitudinal and lateral blocks are coupled: full model"
                } else {
                    ""
                }
            ));
            airspeed_m_s = Some(trim.airspeed_m_s);
            models
        }
        (None, Model::StateSpace(models)) => {
            if opts.axes != Axes::Stability
                || opts.form != Form::Dimensional
                || opts.states != StateSet::AlphaBeta
            {
                notes.push(
                    "state-space models are shown as given: --states, --axes and --form \
                     apply to derivative models only"
                        .to_string(),
                );
            }
            models.iter().map(|m| convert_units(m, units)).collect()
        }
        (None, Model::Derivatives(ac)) => {
            let r = &ac.reference;
            airspeed_m_s = Some(r.airspeed_m_s);
            let models = match opts.form {
                Form::Nondimensional => {
                    if opts.axes == Axes::Body {
                        notes.push(
                            "Durham's non-dimensional equations are in stability axes; \
                             --axes body was not applied"
                                .to_string(),
                        );
                    }
                    if opts.states == StateSet::Velocity {
                        notes.push(
                            "the non-dimensional states are (Vhat, alpha, qhat, theta) and \
                             (beta, phat, rhat, phi); --states velocity was not applied"
                                .to_string(),
                        );
                    }
                    nondimensional_models(ac)?
                }
                Form::Dimensional => {
                    let mut m = linearize(ac)?;
                    let alpha_axes = match opts.axes {
                        Axes::Stability => 0.0,
                        Axes::Body => {
                            if r.alpha_body_rad == 0.0 {
                                notes.push(
                                    "reference.alpha_deg is 0: body axes coincide with \
                                     stability axes"
                                        .to_string(),
                                );
                            }
                            m = to_body_axes(&m, r.alpha_body_rad, r.gamma_rad);
                            r.alpha_body_rad
                        }
                    };
                    if opts.states == StateSet::AlphaBeta {
                        m = to_alpha_beta_states(&m, r.airspeed_m_s, alpha_axes);
                    }
                    m
                }
            };
            vec![
                convert_units(&models.longitudinal, units),
                convert_units(&models.lateral, units),
            ]
        }
    };
    Ok(PreparedModels {
        models,
        notes,
        airspeed_m_s,
    })
}

/// Steady level flight at a nonlinear model's reference airspeed and altitude.
fn reference_level_flight(
    model: &crate::dynamics::NonlinearModel,
) -> Result<crate::trim::TrimSpec, LinearizeError> {
    let r = model.reference.as_ref().ok_or_else(|| {
        LinearizeError::MissingInput(
            "the nonlinear model has no reference flight condition: give the trim, e.g. \
             --trim \"--speed 502ft/s --altitude 0ft\" (the flags of `phugoid trim`)"
                .to_string(),
        )
    })?;
    Ok(crate::trim::TrimSpec::level(r.airspeed_m_s, r.altitude_m))
}

/// Trim a nonlinear model and linearize it numerically: the decoupled longitudinal and
/// lateral-directional blocks, or the full model when a turn or pull-up couples them.
fn trim_and_linearize(
    model: &crate::dynamics::NonlinearModel,
    spec: &crate::trim::TrimSpec,
    units: crate::units::UnitSystem,
) -> Result<(crate::trim::Trim, Vec<StateSpace>), LinearizeError> {
    let trim = crate::trim::trim(model, spec).map_err(|e| LinearizeError::Trim(e.to_string()))?;
    let lin = crate::trim::linearize::trim_models(model, &trim, false, units)
        .map_err(|e| LinearizeError::Trim(format!("linearization at the trim: {e}")))?;
    Ok((trim, lin.models))
}
