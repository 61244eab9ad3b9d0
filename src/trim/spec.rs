//! Which variables a flight condition fixes and which it leaves free (Durham §7.4).

use super::solve::variable_name;
use super::*;
use crate::dynamics::NonlinearModel;
use crate::effector::{ControlKind, ControlRole};

impl TrimSpec {
    /// Whether this is a steady turn (a bank angle, turn rate or load factor given).
    pub fn is_turn(&self) -> bool {
        self.maneuver == Maneuver::Steady
            && (self.turn_rate_rad_s.is_some_and(|w| w != 0.0)
                || self.bank_rad.is_some_and(|b| b != 0.0)
                || self.load_factor.is_some())
    }

    /// The variables with their values (fixed) or starting guesses (free), whether each is
    /// free, and the airspeed (m/s).
    pub fn variables(&self, model: &NonlinearModel) -> Result<(Vec<TrimVariable>, f64), TrimError> {
        let air = model
            .atmosphere
            .air(self.altitude_m)
            // The altitude is the request's: an input error, not a failed analysis.
            .map_err(|e| TrimError::Spec(format!("atmosphere: {e}")))?;
        let vt = match (self.airspeed_m_s, self.mach) {
            (Some(v), None) => v,
            (None, Some(m)) => m * air.speed_of_sound_m_s,
            _ => return Err(TrimError::Speed),
        };
        if !(vt > 0.0 && vt.is_finite()) {
            return Err(TrimError::Spec(format!(
                "airspeed must be positive, got {vt} m/s"
            )));
        }
        let g = model.body.gravity_m_s2;
        let mut vars: Vec<TrimVariable> = Vec::new();
        vars.push((Variable::Airspeed, vt, false));
        vars.push((Variable::Alpha, 0.05, true));
        let gamma0 = self.gamma_rad.unwrap_or(0.0);
        vars.push((Variable::Pitch, 0.05 + gamma0, true));
        let turning = self.is_turn();
        match self.maneuver {
            Maneuver::PullUp => {
                if self.bank_rad.is_some_and(|b| b != 0.0)
                    || self.turn_rate_rad_s.is_some_and(|w| w != 0.0)
                {
                    return Err(TrimError::Spec(
                        "a pull-up is wings-level: give no bank angle or turn rate".into(),
                    ));
                }
                vars.push((Variable::Bank, 0.0, false));
                vars.push((Variable::TurnRate, 0.0, false));
                match (self.pitch_rate_rad_s, self.load_factor) {
                    (Some(q), None) => vars.push((Variable::PullUpRate, q, false)),
                    (None, Some(n)) => vars.push((Variable::PullUpRate, g * (n - 1.0) / vt, true)),
                    _ => {
                        return Err(TrimError::Spec(
                            "a pull-up needs either the pitch rate or the load factor".into(),
                        ));
                    }
                }
                vars.push((
                    Variable::Beta,
                    self.beta_rad.unwrap_or(0.0),
                    self.beta_rad.is_none(),
                ));
            }
            Maneuver::Steady => {
                vars.push((Variable::PullUpRate, 0.0, false));
                if turning {
                    let given = [
                        self.bank_rad.is_some(),
                        self.turn_rate_rad_s.is_some(),
                        self.load_factor.is_some(),
                    ]
                    .iter()
                    .filter(|&&b| b)
                    .count();
                    if given != 1 {
                        return Err(TrimError::Spec(
                            "a turn needs exactly one of the bank angle, the turn rate and the \
                             load factor"
                                .into(),
                        ));
                    }
                    let (phi, omega, phi_free, omega_free) =
                        match (self.bank_rad, self.turn_rate_rad_s, self.load_factor) {
                            (Some(phi), _, _) => (phi, g * phi.tan() / vt, false, true),
                            (_, Some(w), _) => ((w * vt / g).atan(), w, true, false),
                            (_, _, Some(n)) => {
                                if n < 1.0 {
                                    return Err(TrimError::Spec(format!(
                                        "a level turn needs a load factor above 1, got {n}"
                                    )));
                                }
                                let phi = (1.0 / n).acos();
                                (phi, g * phi.tan() / vt, true, true)
                            }
                            _ => (0.0, 0.0, false, false),
                        };
                    vars.push((Variable::Bank, phi, phi_free));
                    vars.push((Variable::TurnRate, omega, omega_free));
                    // Balanced (Y = 0, β free) unless β is given.
                    vars.push((
                        Variable::Beta,
                        self.beta_rad.unwrap_or(0.0),
                        self.beta_rad.is_none(),
                    ));
                } else {
                    vars.push((Variable::TurnRate, 0.0, false));
                    let rudder_fixed = model
                        .control_index(ControlRole::Yaw)
                        .is_some_and(|i| self.fixed_controls.iter().any(|(j, _)| *j == i));
                    match (self.beta_rad, rudder_fixed) {
                        // Steady-heading sideslip at a given β: bank free.
                        (Some(b), _) => {
                            vars.push((Variable::Beta, b, false));
                            vars.push((Variable::Bank, 0.0, true));
                        }
                        // At a given rudder: β and bank free.
                        (None, true) => {
                            vars.push((Variable::Beta, 0.0, true));
                            vars.push((Variable::Bank, 0.0, true));
                        }
                        // Zero sideslip, bank free (engine out, problem 4).
                        (None, false) if self.bank_limit_rad.is_some() => {
                            vars.push((Variable::Beta, 0.0, false));
                            vars.push((Variable::Bank, 0.0, true));
                        }
                        // Wings level.
                        (None, false) => {
                            vars.push((Variable::Beta, 0.0, true));
                            vars.push((Variable::Bank, 0.0, false));
                        }
                    }
                }
            }
        }
        for (i, c) in model.controls.iter().enumerate() {
            let fixed = self.fixed_controls.iter().find(|(j, _)| *j == i);
            let guess = match (c.min, c.max) {
                _ if c.default != 0.0 => c.default,
                (Some(lo), Some(hi)) if c.kind == ControlKind::Fraction => 0.5 * (lo + hi),
                _ => 0.0,
            };
            vars.push((
                Variable::Control(i),
                fixed.map_or(guess, |(_, v)| *v),
                fixed.is_none(),
            ));
        }
        for &(var, value) in &self.overrides {
            match vars.iter_mut().find(|(v, _, _)| *v == var) {
                Some(entry) => match value {
                    Some(x) => {
                        entry.1 = x;
                        entry.2 = false;
                    }
                    None => entry.2 = true,
                },
                None => {
                    return Err(TrimError::Spec(format!(
                        "unknown trim variable {}",
                        variable_name(model, var)
                    )));
                }
            }
        }
        Ok((vars, vt))
    }
}
