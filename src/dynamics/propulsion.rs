//! Propulsion: named thrust laws, tabular thrust, the Stevens & Lewis F-16 engine (throttle
//! gearing, first-order power lag with a variable time constant, idle/military/maximum
//! thrust tables) and Durham's thrust-coefficient model; engine position and thrust-line
//! angle give the thrust moment, and an engine may be inoperative (engine out).

use serde::Serialize;

use super::aero::{AirData, BoundTable};
use crate::tables::TableError;

/// How an engine's thrust depends on the flight condition and its throttle.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ThrustModel {
    /// T = δ_T · T_max · (ρ/ρ_ref)^n · (V/V_ref)^m. n = m = 0 is constant thrust; m = −1 is
    /// constant power (T V constant, propellers).
    Law {
        max_thrust_n: f64,
        density_exponent: f64,
        speed_exponent: f64,
        reference_density_kg_m3: f64,
        reference_speed_m_s: f64,
    },
    /// Thrust (N) from a table whose inputs may include the throttle.
    Table { table: Box<BoundTable> },
    /// Stevens & Lewis F-16 engine: power level `pow` (percent) lags the commanded power
    /// `cpow = tgear(δ_T)`; thrust interpolated between idle, military and maximum tables.
    StevensLewis {
        idle: Box<BoundTable>,
        mil: Box<BoundTable>,
        max: Box<BoundTable>,
    },
    /// Durham's thrust coefficient about a reference: T = q̄S [C_T,Ref + C_T_V (V − V_Ref)/V_Ref]
    /// + T_δT (δ_T − δ_T,Ref) (app. B.1, B.3).
    Coefficient {
        ct_ref: f64,
        ct_v: f64,
        reference_speed_m_s: f64,
        /// Thrust per unit throttle (N) when the throttle effectiveness is a maximum thrust.
        thrust_per_throttle_n: f64,
        /// C_T_δT when given as a coefficient (then T_δT = q̄ S C_T_δT).
        ct_dt: f64,
        wing_area_m2: f64,
        /// Throttle setting at reference (the throttle is absolute, 0…1).
        reference_throttle: f64,
    },
}

/// One engine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Engine {
    pub name: String,
    pub thrust: ThrustModel,
    /// Index of its throttle in the control vector (None: no throttle, δ_T = 0).
    pub throttle: Option<usize>,
    /// Position of the thrust line's point of application relative to the c.g., body axes (m).
    pub position_m: [f64; 3],
    /// Thrust-line angle ε_T in the x–z plane: thrust (T cos ε, 0, T sin ε) (Durham eq. 7.1).
    pub angle_rad: f64,
    /// Whether the engine is running (an inoperative engine gives no thrust).
    pub operating: bool,
    /// First-order lag time constant of the throttle (s), for law and table engines; the
    /// engine then has a state, the effective throttle.
    pub time_constant_s: Option<f64>,
}

impl Engine {
    /// Number of states of this engine (0 or 1).
    pub fn n_states(&self) -> usize {
        match self.thrust {
            ThrustModel::StevensLewis { .. } => 1,
            _ => usize::from(self.time_constant_s.is_some()),
        }
    }

    /// Name and unit of the engine state, if any.
    pub fn state_label(&self) -> Option<(String, &'static str)> {
        match self.thrust {
            ThrustModel::StevensLewis { .. } => Some((format!("{}_power", self.name), "percent")),
            _ if self.time_constant_s.is_some() => Some((format!("{}_level", self.name), "1")),
            _ => None,
        }
    }

    /// The steady value of the engine state for a throttle setting.
    pub fn steady_state(&self, throttle: f64) -> f64 {
        match self.thrust {
            ThrustModel::StevensLewis { .. } => tgear(throttle),
            _ => throttle,
        }
    }

    /// Thrust magnitude (N) and the engine-state derivative, given the throttle and the
    /// engine state (ignored without one).
    pub fn thrust(
        &self,
        a: &AirData,
        controls: &[f64],
        state: Option<f64>,
    ) -> Result<(f64, Option<f64>), TableError> {
        let throttle = self
            .throttle
            .and_then(|i| controls.get(i).copied())
            .unwrap_or(0.0);
        let (level, dstate) = match (&self.thrust, self.time_constant_s, state) {
            (ThrustModel::StevensLewis { .. }, _, Some(pow)) => {
                (pow, Some(power_rate(pow, tgear(throttle))))
            }
            (ThrustModel::StevensLewis { .. }, _, None) => (tgear(throttle), None),
            (_, Some(tau), Some(x)) => (x, Some((throttle - x) / tau)),
            _ => (throttle, None),
        };
        if !self.operating {
            return Ok((0.0, dstate));
        }
        let t = match &self.thrust {
            ThrustModel::Law {
                max_thrust_n,
                density_exponent,
                speed_exponent,
                reference_density_kg_m3,
                reference_speed_m_s,
            } => {
                let mut t = level * max_thrust_n;
                if *density_exponent != 0.0 {
                    t *= (a.density_kg_m3 / reference_density_kg_m3).powf(*density_exponent);
                }
                if *speed_exponent != 0.0 {
                    t *= (a.airspeed_m_s / reference_speed_m_s).powf(*speed_exponent);
                }
                t
            }
            ThrustModel::Table { table } => {
                // The table's throttle input sees the lagged level.
                let mut c = controls.to_vec();
                if let Some(i) = self.throttle
                    && i < c.len()
                {
                    c[i] = level;
                }
                table.eval(a, &c)?
            }
            ThrustModel::StevensLewis { idle, mil, max } => {
                let t_mil = mil.eval(a, controls)?;
                if level < 50.0 {
                    let t_idle = idle.eval(a, controls)?;
                    t_idle + (t_mil - t_idle) * level * 0.02
                } else {
                    let t_max = max.eval(a, controls)?;
                    t_mil + (t_max - t_mil) * (level - 50.0) * 0.02
                }
            }
            ThrustModel::Coefficient {
                ct_ref,
                ct_v,
                reference_speed_m_s,
                thrust_per_throttle_n,
                ct_dt,
                wing_area_m2,
                reference_throttle,
            } => {
                let qs = a.qbar_pa * wing_area_m2;
                qs * (ct_ref + ct_v * (a.airspeed_m_s - reference_speed_m_s) / reference_speed_m_s)
                    + (thrust_per_throttle_n + qs * ct_dt) * (throttle - reference_throttle)
            }
        };
        Ok((t, dstate))
    }
}

/// Stevens & Lewis throttle gearing (function TGEAR): commanded power (percent) for a
/// throttle 0…1: 64.94 δ_T up to δ_T = 0.77, else 217.38 δ_T − 117.38.
pub fn tgear(thtl: f64) -> f64 {
    if thtl <= 0.77 {
        64.94 * thtl
    } else {
        217.38 * thtl - 117.38
    }
}

/// Stevens & Lewis reciprocal time constant (function RTAU) for a power change `dp`
/// (percent): 1.0 s⁻¹ up to 25, 0.1 s⁻¹ from 50, linear 1.9 − 0.036 dp between.
pub fn rtau(dp: f64) -> f64 {
    if dp <= 25.0 {
        1.0
    } else if dp >= 50.0 {
        0.1
    } else {
        1.9 - 0.036 * dp
    }
}

/// Stevens & Lewis power-level rate (function PDOT) for the actual power `p3` and the
/// commanded power `p1` (percent per second). Afterburner (≥ 50 %) and dry ranges have
/// separate dynamics: crossing between them goes through 60 % or 40 %.
pub fn power_rate(p3: f64, p1: f64) -> f64 {
    let (p2, t) = if p1 >= 50.0 {
        if p3 >= 50.0 {
            (p1, 5.0)
        } else {
            (60.0, rtau(60.0 - p3))
        }
    } else if p3 >= 50.0 {
        (40.0, 5.0)
    } else {
        (p1, rtau(p1 - p3))
    };
    t * (p2 - p3)
}
