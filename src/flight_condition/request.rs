//! A trim request as the user states it — values with units, lists and ranges, names of
//! variables, controls and engines — resolved against an aircraft into its nonlinear model
//! (engines out applied) and the [`TrimSpec`]s of every condition of a sweep.

use super::ConditionError;
use crate::aircraft::Aircraft;
use crate::dynamics::NonlinearModel;
use crate::effector::{ControlKind, ControlRole};
use crate::trim::{Maneuver, TrimSpec, Variable};
use crate::units::{Dimension, Quantity, ValueList, parse_si};

/// A flight condition (or a sweep of them) to trim for, as typed: every value in the
/// quantity grammar of [`crate::units`], bare lengths and speeds in the file's units, bare
/// angles in degrees, bare rates in deg/s.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrimRequest {
    /// True airspeeds (a list or range sweeps); default: the model's reference.
    pub speed: Option<ValueList>,
    /// Mach numbers instead of airspeeds.
    pub mach: Option<ValueList>,
    /// Altitudes (a list or range sweeps); default: the reference, else 0.
    pub altitude: Option<ValueList>,
    /// Flight-path angle (climb positive); default level unless a throttle is held.
    pub gamma: Option<Quantity>,
    /// Bank angle of a balanced turn.
    pub bank: Option<Quantity>,
    /// Turn rate of a balanced turn.
    pub turn_rate: Option<Quantity>,
    /// Load factor n = L/W of a turn or pull-up.
    pub load_factor: Option<f64>,
    /// Pitch rate of a steady pull-up (implies a pull-up).
    pub pitch_rate: Option<Quantity>,
    /// Steady pull-up or push-over.
    pub pull_up: bool,
    /// Sideslip of a steady-heading sideslip.
    pub beta: Option<Quantity>,
    /// Rudder held at this deflection.
    pub rudder: Option<Quantity>,
    /// Largest bank of straight flight with zero sideslip (engine out).
    pub bank_limit: Option<Quantity>,
    /// Throttle held at this setting (0–1); the flight-path angle becomes free.
    pub throttle: Option<f64>,
    /// Variables fixed to values: (name, value as typed).
    pub fix: Vec<(String, String)>,
    /// Variables made free (`gamma` drops the flight-path constraint).
    pub free: Vec<String>,
    /// Engines made inoperative.
    pub engine_out: Vec<String>,
}

/// The variable names a request may fix or free, besides the controls.
pub const VARIABLE_NAMES: [&str; 7] = [
    "alpha",
    "beta",
    "bank",
    "theta",
    "turn-rate",
    "pitch-rate",
    "airspeed",
];

impl TrimRequest {
    /// Whether the request describes a single condition (no list or range of speeds,
    /// Mach numbers or altitudes).
    pub fn is_single(&self) -> bool {
        [&self.speed, &self.mach, &self.altitude]
            .iter()
            .all(|v| v.as_ref().is_none_or(ValueList::is_single))
    }

    /// The aircraft's nonlinear model with the engines out applied, and one [`TrimSpec`]
    /// per condition (altitudes outer, speeds inner).
    pub fn resolve(
        &self,
        aircraft: &Aircraft,
    ) -> Result<(NonlinearModel, Vec<TrimSpec>), ConditionError> {
        let model = self.model(aircraft)?;
        let specs = self.specs(&model, aircraft.units)?;
        Ok((model, specs))
    }

    /// The aircraft's nonlinear model with the engines out applied.
    pub fn model(&self, aircraft: &Aircraft) -> Result<NonlinearModel, ConditionError> {
        let Some(mut model) = aircraft.nonlinear.clone() else {
            return Err(ConditionError::NotTrimmable(aircraft.name.clone()));
        };
        for name in &self.engine_out {
            match model.engines.iter_mut().find(|e| &e.name == name) {
                Some(e) => e.operating = false,
                None => {
                    return Err(ConditionError::UnknownName {
                        what: "engine",
                        name: name.clone(),
                        choices: model.engines.iter().map(|e| e.name.clone()).collect(),
                    });
                }
            }
        }
        Ok(model)
    }

    /// One [`TrimSpec`] per condition of the request (altitudes outer, speeds inner) for
    /// `model` (from [`TrimRequest::model`]), bare numbers in the unit system `fu`.
    pub fn specs(
        &self,
        model: &NonlinearModel,
        fu: crate::units::UnitSystem,
    ) -> Result<Vec<TrimSpec>, ConditionError> {
        let values = |v: &ValueList, what: &'static str, d: Dimension| {
            v.to_si(d, fu)
                .map_err(|source| ConditionError::Values { what, source })
        };
        let reference = model.reference.as_ref();
        let speeds: Vec<(Option<f64>, Option<f64>)> = match (&self.speed, &self.mach) {
            (Some(_), Some(_)) => return Err(ConditionError::Conflict("airspeed", "Mach number")),
            (Some(s), None) => values(s, "airspeed", Dimension::Speed)?
                .into_iter()
                .map(|v| (Some(v), None))
                .collect(),
            (None, Some(m)) => values(m, "Mach number", Dimension::Dimensionless)?
                .into_iter()
                .map(|m| (None, Some(m)))
                .collect(),
            (None, None) => match reference {
                Some(r) => vec![(Some(r.airspeed_m_s), None)],
                None => return Err(ConditionError::NoReference("airspeed or Mach number")),
            },
        };
        for &(v, m) in &speeds {
            let bad = |x: f64| x <= 0.0 || !x.is_finite();
            if let Some(v) = v.filter(|&v| bad(v)) {
                return Err(ConditionError::NotPhysical {
                    what: "airspeed",
                    value: format!(
                        "{} {}",
                        fu.value_from_si(v, Dimension::Speed),
                        fu.symbol(Dimension::Speed)
                    ),
                    why: "must be positive",
                });
            }
            if let Some(m) = m.filter(|&m| bad(m)) {
                return Err(ConditionError::NotPhysical {
                    what: "Mach number",
                    value: m.to_string(),
                    why: "must be positive",
                });
            }
        }
        let altitudes = match &self.altitude {
            Some(h) => values(h, "altitude", Dimension::Length)?,
            None => vec![reference.map_or(0.0, |r| r.altitude_m)],
        };
        let angle = |q: &Option<Quantity>, what: &'static str, d: Dimension| {
            q.map(|q| q.to_si(d, fu))
                .transpose()
                .map_err(|source| ConditionError::Value { what, source })
        };
        let mut base = TrimSpec::level(1.0, 0.0);
        base.gamma_rad = match (
            angle(&self.gamma, "flight-path angle", Dimension::Angle)?,
            self.throttle,
        ) {
            (Some(_), Some(_)) => {
                return Err(ConditionError::Conflict(
                    "flight-path angle",
                    "throttle (a fixed throttle sets the climb angle)",
                ));
            }
            (Some(g), None) => Some(g),
            (None, Some(_)) => None,
            (None, None) => Some(reference.map_or(0.0, |r| r.gamma_rad)),
        };
        base.bank_rad = angle(&self.bank, "bank angle", Dimension::Angle)?;
        if let Some(phi) = base.bank_rad
            && phi.abs() >= std::f64::consts::FRAC_PI_2
        {
            return Err(ConditionError::NotPhysical {
                what: "bank angle",
                value: format!("{} deg", phi.to_degrees()),
                why: "a steady turn needs |φ| < 90°",
            });
        }
        base.turn_rate_rad_s = angle(&self.turn_rate, "turn rate", Dimension::AngularRate)?;
        if let Some(n) = self.load_factor
            && (!n.is_finite() || (!self.pull_up && self.pitch_rate.is_none() && n < 1.0))
        {
            return Err(ConditionError::NotPhysical {
                what: "load factor",
                value: n.to_string(),
                why: "a steady turn has n = 1/cos φ ≥ 1 (n < 1 is a push-over: ask for a pull-up)",
            });
        }
        base.load_factor = self.load_factor;
        base.pitch_rate_rad_s = angle(&self.pitch_rate, "pitch rate", Dimension::AngularRate)?;
        base.beta_rad = angle(&self.beta, "sideslip", Dimension::Angle)?;
        base.bank_limit_rad = angle(&self.bank_limit, "bank limit", Dimension::Angle)?;
        if self.pull_up || base.pitch_rate_rad_s.is_some() {
            base.maneuver = Maneuver::PullUp;
        }
        let role_control = |role: ControlRole| {
            model
                .control_index(role)
                .ok_or(ConditionError::NoControl(role))
        };
        if let Some(r) = angle(&self.rudder, "rudder", Dimension::Angle)? {
            base.fixed_controls
                .push((role_control(ControlRole::Yaw)?, r));
        }
        if let Some(t) = self.throttle {
            base.fixed_controls
                .push((role_control(ControlRole::Thrust)?, t));
        }
        for (name, text) in &self.fix {
            let var = variable(model, name.trim())?;
            let dimension = match var {
                Variable::Airspeed => Dimension::Speed,
                Variable::Control(i) if model.controls[i].kind != ControlKind::Angle => {
                    Dimension::Dimensionless
                }
                Variable::TurnRate | Variable::PullUpRate => Dimension::AngularRate,
                _ => Dimension::Angle,
            };
            let value = parse_si(text, dimension, fu).map_err(|source| ConditionError::Value {
                what: "fixed trim variable",
                source,
            })?;
            base.overrides.push((var, Some(value)));
        }
        for name in &self.free {
            match name.trim() {
                // The flight-path angle is a constraint, not a variable: freeing it drops it.
                "gamma" => base.gamma_rad = None,
                name => base.overrides.push((variable(model, name)?, None)),
            }
        }
        for &(i, value) in &base.fixed_controls {
            within_limits(model, i, value)?;
        }
        for (var, value) in &base.overrides {
            if let (Variable::Control(i), Some(v)) = (var, value) {
                within_limits(model, *i, *v)?;
            }
        }
        let mut specs = Vec::with_capacity(altitudes.len() * speeds.len());
        for &h in &altitudes {
            for &(v, m) in &speeds {
                let mut s = base.clone();
                s.airspeed_m_s = v;
                s.mach = m;
                s.altitude_m = h;
                specs.push(s);
            }
        }
        Ok(specs)
    }
}

/// A control held at `value` must be within its limits.
fn within_limits(model: &NonlinearModel, i: usize, value: f64) -> Result<(), ConditionError> {
    let c = &model.controls[i];
    let angle = c.kind == ControlKind::Angle;
    let shown = |x: f64| if angle { x.to_degrees() } else { x };
    let (lo, hi) = (
        c.min.unwrap_or(f64::NEG_INFINITY),
        c.max.unwrap_or(f64::INFINITY),
    );
    if !value.is_finite() || value < lo || value > hi {
        return Err(ConditionError::BeyondLimit {
            control: c.name.clone(),
            value: shown(value),
            min: shown(lo),
            max: shown(hi),
            unit: if angle { "deg" } else { "" },
        });
    }
    Ok(())
}

/// A trim variable by name: one of [`VARIABLE_NAMES`] (with the aliases `speed`, `phi`,
/// `pitch`, `turn_rate`, `pitch_rate`) or a control of the model.
fn variable(model: &NonlinearModel, name: &str) -> Result<Variable, ConditionError> {
    Ok(match name {
        "airspeed" | "speed" => Variable::Airspeed,
        "alpha" => Variable::Alpha,
        "beta" => Variable::Beta,
        "bank" | "phi" => Variable::Bank,
        "theta" | "pitch" => Variable::Pitch,
        "turn-rate" | "turn_rate" => Variable::TurnRate,
        "pitch-rate" | "pitch_rate" => Variable::PullUpRate,
        other => match model.control_by_name(other) {
            Some(i) => Variable::Control(i),
            None => {
                return Err(ConditionError::UnknownName {
                    what: "trim variable",
                    name: other.to_string(),
                    choices: VARIABLE_NAMES
                        .iter()
                        .map(|s| s.to_string())
                        .chain(model.controls.iter().map(|c| c.name.clone()))
                        .collect(),
                });
            }
        },
    })
}
