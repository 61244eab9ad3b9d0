//! Propulsion: named thrust laws, tabular thrust, the Stevens & Lewis F-16 engine (throttle
//! gearing, first-order power lag with a variable time constant, idle/military/maximum
//! thrust tables) and Durham's thrust-coefficient model; engine position and thrust-line
//! angle give the thrust moment, and an engine may be inoperative (engine out).

use serde::Serialize;

use crate::aero::AirData;
use crate::aero::buildup::BoundTable;
use crate::tables::TableError;

/// How an engine's thrust depends on the flight condition and its throttle.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ThrustModel {
    /// T = δ_T · T_max · (ρ/ρ_ref)^n · (V/V_ref)^m. n = m = 0 is constant thrust; m = −1 is
    /// constant power (T V constant, propellers).
    Law {
        /// T_max (N): thrust at full throttle at ρ_ref and V_ref.
        max_thrust_n: f64,
        /// Density exponent n.
        density_exponent: f64,
        /// Speed exponent m.
        speed_exponent: f64,
        /// ρ_ref (kg/m³), the density at the engine's reference altitude.
        reference_density_kg_m3: f64,
        /// V_ref (m/s).
        reference_speed_m_s: f64,
    },
    /// Thrust (N) from a table whose inputs may include the throttle.
    Table {
        /// The thrust table (N); its throttle input sees the lagged level.
        table: Box<BoundTable>,
    },
    /// Stevens & Lewis F-16 engine: power level `pow` (percent) lags the commanded power
    /// `cpow = tgear(δ_T)`; thrust interpolated between idle, military and maximum tables.
    StevensLewis {
        /// Thrust at idle power (N), e.g. vs altitude and Mach.
        idle: Box<BoundTable>,
        /// Thrust at military power (N).
        mil: Box<BoundTable>,
        /// Thrust at maximum (afterburner) power (N).
        max: Box<BoundTable>,
    },
    /// Durham's thrust coefficient about a reference: T = q̄S [C_T,Ref + C_T_V (V − V_Ref)/V_Ref]
    /// + T_δT (δ_T − δ_T,Ref) (app. B.1, B.3).
    Coefficient {
        /// C_T,Ref, the thrust coefficient T/(q̄S) at the reference.
        ct_ref: f64,
        /// C_T_V = ∂C_T/∂V̂ (Durham app. B.1).
        ct_v: f64,
        /// V_Ref (m/s).
        reference_speed_m_s: f64,
        /// Thrust per unit throttle (N) when the throttle effectiveness is a maximum thrust.
        thrust_per_throttle_n: f64,
        /// C_T_δT when given as a coefficient (then T_δT = q̄ S C_T_δT).
        ct_dt: f64,
        /// Wing reference area S (m²).
        wing_area_m2: f64,
        /// Throttle setting at reference (the throttle is absolute, 0…1).
        reference_throttle: f64,
    },
}

/// One engine.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Engine {
    /// Engine name (its state is `<name>_power` or `<name>_level`).
    pub name: String,
    /// How its thrust is computed.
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
                if level < 50.0 {
                    let (t_mil, t_idle) = mil.eval_pair(idle, a, controls)?;
                    t_idle + (t_mil - t_idle) * level * 0.02
                } else {
                    let (t_mil, t_max) = mil.eval_pair(max, a, controls)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn air(rho: f64, v: f64) -> AirData {
        AirData {
            airspeed_m_s: v,
            alpha_rad: 0.0,
            beta_rad: 0.0,
            alpha_dot_rad_s: 0.0,
            p: 0.0,
            q: 0.0,
            r: 0.0,
            mach: 0.3,
            altitude_m: 0.0,
            qbar_pa: 0.5 * rho * v * v,
            density_kg_m3: rho,
            span_m: 10.0,
            chord_m: 1.5,
        }
    }

    fn law(n: f64, m: f64, tau: Option<f64>) -> Engine {
        Engine {
            name: "e".into(),
            thrust: ThrustModel::Law {
                max_thrust_n: 1000.0,
                density_exponent: n,
                speed_exponent: m,
                reference_density_kg_m3: 1.2,
                reference_speed_m_s: 50.0,
            },
            throttle: Some(0),
            position_m: [0.0; 3],
            angle_rad: 0.0,
            operating: true,
            time_constant_s: tau,
        }
    }

    #[test]
    fn thrust_laws() {
        // T = δT T_max (ρ/ρ_ref)^n (V/V_ref)^m: 0.5 · 1000 · 0.5^0.7 · 2^-1.
        let (t, d) = law(0.7, -1.0, None)
            .thrust(&air(0.6, 100.0), &[0.5], None)
            .unwrap();
        assert!((t - 500.0 * 0.5f64.powf(0.7) / 2.0).abs() < 1e-9 && d.is_none());
        // Constant power: T V constant.
        let e = law(0.0, -1.0, None);
        let t1 = e.thrust(&air(1.2, 40.0), &[1.0], None).unwrap().0;
        let t2 = e.thrust(&air(1.2, 80.0), &[1.0], None).unwrap().0;
        assert!((t1 * 40.0 - t2 * 80.0).abs() < 1e-9);
        // Inoperative engine: no thrust, but its state still evolves.
        let mut off = law(0.0, 0.0, Some(2.0));
        off.operating = false;
        let (t, d) = off.thrust(&air(1.2, 50.0), &[1.0], Some(0.2)).unwrap();
        assert_eq!(t, 0.0);
        assert!((d.unwrap() - 0.4).abs() < 1e-15);
    }

    #[test]
    fn first_order_lag() {
        // ẋ = (δT − x)/τ, thrust from the lagged level x.
        let e = law(0.0, 0.0, Some(0.5));
        assert_eq!(e.n_states(), 1);
        let (t, d) = e.thrust(&air(1.2, 50.0), &[0.8], Some(0.3)).unwrap();
        assert!((t - 300.0).abs() < 1e-12 && (d.unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(e.steady_state(0.8), 0.8);
    }

    #[test]
    fn stevens_lewis_engine_rules() {
        // The book's two TGEAR lines nearly meet at 0.77 (50.0038 vs 50.0026 %).
        assert!((tgear(0.77) - 64.94 * 0.77).abs() < 1e-12);
        assert!((217.38 * 0.77 - 117.38 - tgear(0.77)).abs() < 2e-3);
        // Steady power equals the commanded power in each range.
        for p in [10.0, 49.0, 50.0, 80.0] {
            assert!(power_rate(p, p).abs() < 1e-12);
        }
        // Dry to afterburner goes toward 60 % at RTAU(60 − p3).
        assert!((power_rate(30.0, 90.0) - rtau(30.0) * 30.0).abs() < 1e-12);
    }
}
