//! From "an aircraft file and a flight condition" to the linear models every analysis reads.
//!
//! This stage sits above [`crate::trim`] and [`crate::linear`] and is what the command line
//! calls: a derivative file is linearized analytically (Durham ch. 8) in the requested
//! states, axes, form and units; a state-space file is taken as given; a nonlinear model (a
//! `[nonlinear]` table build-up, or Durham's derivatives used as a global model) is trimmed
//! for a [`TrimRequest`] and linearized numerically. A file with only a nonlinear model is
//! trimmed in steady level flight at its reference condition when no trim is requested.
//! What was adjusted or ignored is reported as typed [`Note`]s, never printed here.

mod request;

pub use request::{TrimRequest, VARIABLE_NAMES};

use std::fmt;

use crate::aircraft::{Aircraft, Axes, Model};
use crate::dynamics::DynamicsError;
use crate::dynamics::NonlinearModel;
use crate::effector::ControlRole;
use crate::error::{Classify, ErrorKind};
use crate::linear::{
    Form, LinearizeError, StateSet, body_to_stability_axes, convert_units, linearize,
    nondimensional_models, to_alpha_beta_states, to_body_axes, without_ignorable_states,
};
use crate::state_space::StateSpace;
use crate::transfer::OutputContext;
use crate::trim::{Trim, TrimError, TrimSpec};
use crate::units::{QuantityError, UnitSystem, ValuesError};

/// Why the linear models of a flight condition could not be had.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConditionError {
    /// A list or range of a condition's values is malformed.
    #[error("{what}: {source}")]
    Values {
        /// The quantity, e.g. `airspeed`.
        what: &'static str,
        /// What is wrong with it.
        source: ValuesError,
    },
    /// A single value is malformed.
    #[error("{what}: {source}")]
    Value {
        /// The quantity, e.g. `bank angle`.
        what: &'static str,
        /// What is wrong with it.
        source: QuantityError,
    },
    /// Two quantities that exclude each other were both given.
    #[error("give the {0} or the {1}, not both")]
    Conflict(&'static str, &'static str),
    /// The model has no reference condition to default to.
    #[error("the model has no reference {0}: give it")]
    NoReference(&'static str),
    /// A name that is not one of the model's.
    #[error("no {what} `{name}` ({what}s: {})", choices.join(", "))]
    UnknownName {
        /// What was named, e.g. `engine`.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names that exist.
        choices: Vec<String>,
    },
    /// A value outside what is physically possible.
    #[error("{what} {value}: {why}")]
    NotPhysical {
        /// The quantity.
        what: &'static str,
        /// Its value, with its unit, as the user gave it.
        value: String,
        /// Why it is impossible.
        why: &'static str,
    },
    /// A control held beyond its limits.
    #[error(
        "{control} = {} {unit} is beyond its limits [{}, {}] {unit}",
        crate::units::format_echo(*value),
        crate::units::format_echo(*min),
        crate::units::format_echo(*max)
    )]
    BeyondLimit {
        /// The control.
        control: String,
        /// The value asked for (deg for surfaces).
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
        /// `deg` for surfaces, empty for fractions.
        unit: &'static str,
    },
    /// A control of this role is needed but the model has none.
    #[error("the model has no {0:?} control")]
    NoControl(ControlRole),
    /// A trim was requested of a file without a nonlinear model.
    #[error("{0}: a state-space file cannot be trimmed (it has no nonlinear model)")]
    NotTrimmable(String),
    /// A nonlinear-only file has no reference condition to trim at.
    #[error(
        "the nonlinear model has no reference flight condition: give the trim condition \
         (airspeed and altitude)"
    )]
    NoTrimCondition,
    /// A single condition was needed, a sweep was given.
    #[error("the trim condition describes {0} flight conditions: give one")]
    NotSingle(usize),
    /// The trim failed.
    #[error("{0}")]
    Trim(#[from] TrimError),
    /// The linearization at the trim failed.
    #[error("linearization at the trim: {0}")]
    TrimLinearization(DynamicsError),
    /// The analytic linearization failed.
    #[error("{0}")]
    Linearize(#[from] LinearizeError),
    /// Stability axes were asked of a trim whose flight path is not straight and
    /// wings-level (the reason).
    #[error(
        "stability axes of a trimmed model need straight, wings-level flight without \
         sideslip, and {0}: use body axes (the default for trimmed models)"
    )]
    StabilityAxesCurved(String),
    /// The file defines no model at all.
    #[error("{0}: the file defines no model")]
    NoModel(String),
    /// The linear model has a NaN or infinite entry: the file's values, each finite,
    /// overflow the range of floating-point numbers in combination.
    #[error(
        "the {model} model has a non-finite entry in {matrix}: the file's values overflow the \
         range of floating-point numbers"
    )]
    NonFinite {
        /// The model.
        model: String,
        /// `A` or `B`.
        matrix: &'static str,
    },
}

impl Classify for ConditionError {
    fn kind(&self) -> ErrorKind {
        match self {
            ConditionError::Trim(e) => e.kind(),
            ConditionError::TrimLinearization(_) => ErrorKind::Analysis,
            ConditionError::Linearize(e) => e.kind(),
            _ => ErrorKind::Input,
        }
    }
}

/// How to present the linear models of an aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelOptions {
    /// (u, α, q, θ)/(β, p, r, φ) or (u, w, q, θ)/(v, p, r, φ).
    pub states: StateSet,
    /// Stability or body axes.
    pub axes: Axes,
    /// Dimensional (eqs. 8.11–8.12) or non-dimensional (eqs. 8.13–8.14).
    pub form: Form,
    /// Output unit system; `None` keeps the aircraft file's.
    pub units: Option<UnitSystem>,
    /// Trim the aircraft's nonlinear model at this condition and linearize it numerically,
    /// instead of using the file's linear models.
    pub trim: Option<TrimRequest>,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            states: StateSet::AlphaBeta,
            axes: Axes::Stability,
            form: Form::Dimensional,
            units: None,
            trim: None,
        }
    }
}

/// Something the user should know about how the models were obtained.
#[derive(Debug, Clone, PartialEq)]
pub enum Note {
    /// States nothing depends on (position, heading) were removed from a full model.
    IgnorableStatesRemoved(Vec<String>),
    /// The model is a numerical linearization at this trim.
    Trimmed {
        /// Airspeed (m/s).
        airspeed_m_s: f64,
        /// Altitude (m).
        altitude_m: f64,
        /// Flight-path angle (rad).
        gamma_rad: f64,
        /// Bank (rad).
        bank_rad: f64,
        /// Angle of attack (rad).
        alpha_rad: f64,
        /// The longitudinal and lateral blocks are coupled: one full model.
        coupled: bool,
        /// The axes the models are expressed in (body unless stability axes were asked for).
        axes: Axes,
    },
    /// State-space files are shown as given: states, axes and form were not applied.
    StateSpaceAsGiven,
    /// Durham's non-dimensional equations are in stability axes: body axes not applied.
    NondimensionalInStabilityAxes,
    /// The non-dimensional states are fixed: the velocity state set was not applied.
    NondimensionalStates,
    /// The reference angle of attack is zero: body and stability axes coincide.
    BodyAxesCoincide,
    /// A remark of the trim.
    Trim(crate::trim::TrimNote),
}

impl Note {
    /// The note in words, with lengths and speeds in `units`.
    pub fn describe(&self, units: UnitSystem) -> String {
        use crate::units::Dimension;
        match self {
            Note::IgnorableStatesRemoved(removed) => format!(
                "states nothing depends on were left out of the full model: {}",
                removed.join(", ")
            ),
            Note::Trimmed {
                airspeed_m_s,
                altitude_m,
                gamma_rad,
                bank_rad,
                alpha_rad,
                coupled,
                axes,
            } => format!(
                "trimmed at V = {:.2} {}, h = {:.0} {}, gamma = {:.2} deg, bank = {:.2} deg \
                 (alpha = {:.3} deg); numerical linearization, {} axes{}",
                units.value_from_si(*airspeed_m_s, Dimension::Speed),
                units.symbol(Dimension::Speed),
                units.value_from_si(*altitude_m, Dimension::Length),
                units.symbol(Dimension::Length),
                gamma_rad.to_degrees(),
                bank_rad.to_degrees(),
                alpha_rad.to_degrees(),
                match axes {
                    Axes::Body => "body",
                    Axes::Stability => "stability",
                },
                if *coupled {
                    "; the longitudinal and lateral blocks are coupled: full model"
                } else {
                    ""
                }
            ),
            Note::StateSpaceAsGiven => "state-space models are shown as given: the choice of \
                                        states, axes and form applies to derivative models only"
                .to_string(),
            Note::NondimensionalInStabilityAxes => "Durham's non-dimensional equations are in \
                                                    stability axes; body axes were not applied"
                .to_string(),
            Note::NondimensionalStates => "the non-dimensional states are (Vhat, alpha, qhat, \
                                           theta) and (beta, phat, rhat, phi); the velocity \
                                           states were not applied"
                .to_string(),
            Note::BodyAxesCoincide => {
                "reference.alpha_deg is 0: body axes coincide with stability axes".to_string()
            }
            Note::Trim(n) => n.to_string(),
        }
    }
}

impl fmt::Display for Note {
    /// [`Note::describe`] in SI units.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(UnitSystem::Si))
    }
}

/// Linear models of an aircraft, with notes on options that did not apply.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedModels {
    /// The models, in order (longitudinal, lateral-directional; or one full model).
    pub models: Vec<StateSpace>,
    /// Options that were ignored or adjusted, for the user's information.
    pub notes: Vec<Note>,
    /// True airspeed of the flight condition (m/s), when the file defines one.
    pub airspeed_m_s: Option<f64>,
    /// The trim the models were linearized at, for nonlinear models.
    pub trim: Option<Trim>,
    /// Actuators of the control laws closed around the models (with their limits), for
    /// time responses that apply the limits; empty for the airframe.
    pub actuators: Vec<crate::control::Actuator>,
    /// Angle of attack of the models' x axis at the reference (rad): 0 in stability axes,
    /// the reference α in body axes (`--axes body`; trimmed models unless turned by
    /// [`PreparedModels::in_stability_axes`]).
    pub alpha_axes_rad: f64,
}

impl PreparedModels {
    /// The trimmed models in stability axes at the trim's α₀ and γ₀
    /// ([`body_to_stability_axes`]; `units`: the models' unit system), for a trim in
    /// straight, wings-level flight without sideslip; the models unchanged when they are
    /// not trimmed (a derivative model's axes are a [`ModelOptions`] choice).
    pub fn in_stability_axes(mut self, units: UnitSystem) -> Result<Self, ConditionError> {
        let Some(trim) = &self.trim else {
            return Ok(self);
        };
        if let Some(why) = trim.curved() {
            return Err(ConditionError::StabilityAxesCurved(why));
        }
        let airspeed = units.value_from_si(trim.airspeed_m_s, crate::units::Dimension::Speed);
        let (alpha0, gamma0) = (trim.alpha_rad, trim.gamma_rad);
        for m in &mut self.models {
            *m = body_to_stability_axes(m, airspeed, alpha0, gamma0);
        }
        for n in &mut self.notes {
            if let Note::Trimmed { axes, .. } = n {
                *axes = Axes::Stability;
            }
        }
        self.alpha_axes_rad = 0.0;
        Ok(self)
    }

    /// The [`OutputContext`] of the derived outputs (γ, n_z, ḣ) of these models, in the
    /// models' unit system `units`: `airspeed` (in `units`) when given, else the flight
    /// condition's; γ_Ref, α₀ and the straight-flight check of the trim for trimmed models.
    pub fn output_context(
        &self,
        aircraft: &Aircraft,
        units: UnitSystem,
        airspeed: Option<f64>,
        pilot_x: Option<f64>,
    ) -> OutputContext {
        let airspeed = airspeed.or(self
            .airspeed_m_s
            .map(|v| units.value_from_si(v, crate::units::Dimension::Speed)));
        let ctx = crate::transfer::output_context(aircraft, units, airspeed, pilot_x);
        let mut ctx = match &self.trim {
            Some(trim) => ctx.at_trim(trim),
            None => ctx,
        };
        ctx.alpha_ref_rad = self.alpha_axes_rad;
        ctx
    }
}

/// The linear models of an aircraft as requested: linearized (derivative models), as given
/// (state-space files), or trimmed and linearized (nonlinear models), in the requested
/// states, axes, form and units.
///
/// ```
/// use phugoid::flight_condition::{ModelOptions, prepare_models};
/// let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
/// let prepared = prepare_models(&a4, &ModelOptions::default()).unwrap();
/// assert_eq!(prepared.models[0].name, "longitudinal");
/// ```
pub fn prepare_models(
    aircraft: &Aircraft,
    opts: &ModelOptions,
) -> Result<PreparedModels, ConditionError> {
    let units = opts.units.unwrap_or(aircraft.units);
    let mut notes = Vec::new();
    let nonlinear_only = matches!(&aircraft.model, Model::StateSpace(m) if m.is_empty());
    let trim = match (&opts.trim, &aircraft.nonlinear) {
        (Some(request), _) => Some(single_condition(aircraft, request)?),
        (None, Some(model)) if nonlinear_only => Some((model.clone(), reference_level(model)?)),
        _ => None,
    };
    let prepared = match (trim, &aircraft.model) {
        (Some((model, spec)), _) => return prepare_trimmed(&model, &spec, units, None),
        (None, Model::StateSpace(models)) => {
            if opts.axes != Axes::Stability
                || opts.form != Form::Dimensional
                || opts.states != StateSet::AlphaBeta
            {
                notes.push(Note::StateSpaceAsGiven);
            }
            PreparedModels {
                models: models.iter().map(|m| convert_units(m, units)).collect(),
                notes,
                airspeed_m_s: None,
                trim: None,
                actuators: Vec::new(),
                alpha_axes_rad: 0.0,
            }
        }
        (None, Model::Derivatives(ac)) => {
            let r = &ac.reference;
            let mut alpha_axes = 0.0;
            let models = match opts.form {
                Form::Nondimensional => {
                    if opts.axes == Axes::Body {
                        notes.push(Note::NondimensionalInStabilityAxes);
                    }
                    if opts.states == StateSet::Velocity {
                        notes.push(Note::NondimensionalStates);
                    }
                    nondimensional_models(ac)?
                }
                Form::Dimensional => {
                    let mut m = linearize(ac)?;
                    alpha_axes = match opts.axes {
                        Axes::Stability => 0.0,
                        Axes::Body => {
                            if r.alpha_body_rad == 0.0 {
                                notes.push(Note::BodyAxesCoincide);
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
            PreparedModels {
                models: vec![
                    convert_units(&models.longitudinal, units),
                    convert_units(&models.lateral, units),
                ],
                notes,
                airspeed_m_s: Some(r.airspeed_m_s),
                trim: None,
                actuators: Vec::new(),
                alpha_axes_rad: alpha_axes,
            }
        }
    };
    if prepared.models.is_empty() {
        return Err(ConditionError::NoModel(aircraft.name.clone()));
    }
    finite(prepared)
}

/// The linear models of one trim condition of a nonlinear model, in `units`: trimmed
/// (starting from `start`'s free variables when given, as a sweep continues from its
/// neighbour) and linearized numerically — the longitudinal and lateral blocks, or the full
/// model (without the states nothing depends on) when a turn or pull-up couples them.
pub fn prepare_trimmed(
    model: &NonlinearModel,
    spec: &TrimSpec,
    units: UnitSystem,
    start: Option<&Trim>,
) -> Result<PreparedModels, ConditionError> {
    let mut notes = Vec::new();
    let (trim, mut models) = trim_and_linearize(model, spec, units, start)?;
    notes.extend(trim.notes.iter().cloned().map(Note::Trim));
    if let [full] = models.as_mut_slice() {
        let (reduced, removed) = without_ignorable_states(full);
        if !removed.is_empty() {
            notes.push(Note::IgnorableStatesRemoved(removed));
            *full = reduced;
        }
    }
    notes.push(Note::Trimmed {
        airspeed_m_s: trim.airspeed_m_s,
        altitude_m: trim.altitude_m,
        gamma_rad: trim.gamma_rad,
        bank_rad: trim.bank_rad,
        alpha_rad: trim.alpha_rad,
        coupled: models.len() == 1,
        axes: Axes::Body,
    });
    finite(PreparedModels {
        models,
        notes,
        airspeed_m_s: Some(trim.airspeed_m_s),
        alpha_axes_rad: trim.alpha_rad,
        trim: Some(trim),
        actuators: Vec::new(),
    })
}

/// The models, refused when an entry is NaN or infinite.
fn finite(prepared: PreparedModels) -> Result<PreparedModels, ConditionError> {
    for m in &prepared.models {
        for (matrix, values) in [("A", &m.a), ("B", &m.b)] {
            if values.iter().any(|x| !x.is_finite()) {
                return Err(ConditionError::NonFinite {
                    model: m.name.clone(),
                    matrix,
                });
            }
        }
    }
    Ok(prepared)
}

/// The model and the one trim condition of a request (a sweep is refused).
pub fn single_condition(
    aircraft: &Aircraft,
    request: &TrimRequest,
) -> Result<(NonlinearModel, TrimSpec), ConditionError> {
    let (model, mut specs) = request.resolve(aircraft)?;
    match specs.len() {
        1 => Ok((model, specs.pop().expect("one"))),
        n => Err(ConditionError::NotSingle(n)),
    }
}

/// Steady level flight at a nonlinear model's reference airspeed and altitude.
fn reference_level(model: &NonlinearModel) -> Result<TrimSpec, ConditionError> {
    let r = model
        .reference
        .as_ref()
        .ok_or(ConditionError::NoTrimCondition)?;
    Ok(TrimSpec::level(r.airspeed_m_s, r.altitude_m))
}

/// Trim a nonlinear model and linearize it numerically: the decoupled longitudinal and
/// lateral-directional blocks, or the full model when a turn or pull-up couples them.
fn trim_and_linearize(
    model: &NonlinearModel,
    spec: &TrimSpec,
    units: UnitSystem,
    start: Option<&Trim>,
) -> Result<(Trim, Vec<StateSpace>), ConditionError> {
    let trim = crate::trim::trim_limited(model, spec, start)?;
    let lin = crate::trim::linearize::trim_models(
        model,
        &trim,
        crate::trim::linearize::Shape::Blocks,
        units,
    )
    .map_err(ConditionError::TrimLinearization)?;
    Ok((trim, lin.models))
}
