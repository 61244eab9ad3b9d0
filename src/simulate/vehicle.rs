//! The vehicle interface of the 6-DOF simulator: given the air-relative state (an explicit
//! input struct, as JSBSim's `FGAerodynamics::Inputs`) and the controls, a vehicle returns
//! body-axis forces and moments about the c.g. Gravity is added by the equations of motion,
//! not by the vehicle.

use serde::Serialize;

use crate::dynamics::rigid_body::{ConstantCoefficientBody, MassProperties};
use crate::kinematics::Vec3;

/// Everything a vehicle may need from the flight condition at one instant (SI, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AirState {
    /// Time (s).
    pub time_s: f64,
    /// Geometric altitude (m) above the ellipsoid, sphere or flat ground.
    pub altitude_m: f64,
    /// Velocity of the c.g. relative to the air, body axes (u, v, w) (m/s).
    pub velocity_air_body_m_s: Vec3,
    /// True airspeed V = |(u, v, w)| (m/s).
    pub airspeed_m_s: f64,
    /// Angle of attack α = atan2(w, u) (rad); 0 when V = 0.
    pub alpha_rad: f64,
    /// Sideslip β = asin(v/V) (rad); 0 when V = 0.
    pub beta_rad: f64,
    /// Body rates relative to inertial space (p, q, r) (rad/s).
    pub rates_rad_s: Vec3,
    /// Rate of change of the angle of attack α̇ (rad/s); 0 unless the vehicle
    /// [uses it](Vehicle::uses_alpha_dot), when the equations find it by iteration.
    pub alpha_dot_rad_s: f64,
    /// Mach number V/a.
    pub mach: f64,
    /// Dynamic pressure q̄ = ½ρV² (Pa).
    pub qbar_pa: f64,
    /// Air density ρ (kg/m³).
    pub density_kg_m3: f64,
    /// Speed of sound a (m/s).
    pub speed_of_sound_m_s: f64,
    /// Static pressure (Pa).
    pub pressure_pa: f64,
    /// Static temperature (K).
    pub temperature_k: f64,
}

/// Body-axis force and moment about the c.g. from aerodynamics and propulsion.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Loads {
    /// (X, Y, Z) in body axes (N).
    pub force_body_n: Vec3,
    /// (L, M, N) about the c.g., body axes (N·m).
    pub moment_body_n_m: Vec3,
}

/// Why a vehicle could not give its loads.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VehicleError {
    /// A model input is outside the range of the vehicle's data (e.g. a table).
    #[error("{quantity} = {value} is outside the vehicle's data range {min} to {max}")]
    OutOfRange {
        /// The quantity (e.g. "alpha (deg)").
        quantity: String,
        /// Its value.
        value: f64,
        /// Lowest value with data.
        min: f64,
        /// Highest value with data.
        max: f64,
    },
    /// The vehicle's own model failed.
    #[error("{0}")]
    Model(String),
}

/// A flight vehicle for the 6-DOF equations.
pub trait Vehicle {
    /// Mass properties (constant over a run).
    fn mass_properties(&self) -> MassProperties;
    /// Number of the vehicle's own states (e.g. engine power lags); default 0.
    fn n_states(&self) -> usize {
        0
    }
    /// Names and units of those states.
    fn state_labels(&self) -> Vec<(String, String)> {
        Vec::new()
    }
    /// Names of the controls, in the order of the control vector.
    fn control_labels(&self) -> Vec<(String, String)> {
        Vec::new()
    }
    /// Whether the loads depend on α̇ (`air.alpha_dot_rad_s`): the equations are then
    /// implicit and solved by fixed-point iteration. Default: no.
    fn uses_alpha_dot(&self) -> bool {
        false
    }
    /// Where the vehicle's data end: a sentence naming the first model input outside the
    /// range of its data at `air` and `controls` (e.g. a table extrapolated), if any. Asked
    /// once per output row, for a warning. Default: none.
    fn outside_data(&self, _air: &AirState, _controls: &[f64]) -> Option<String> {
        None
    }
    /// Forces and moments at `air` with controls `controls` and the vehicle's states
    /// `states`; writes the rates of those states into `state_rates`. Must not allocate:
    /// it is called four times per RK4 step.
    fn loads(
        &self,
        air: &AirState,
        controls: &[f64],
        states: &[f64],
        state_rates: &mut [f64],
    ) -> Result<Loads, VehicleError>;
}

impl Vehicle for ConstantCoefficientBody {
    fn mass_properties(&self) -> MassProperties {
        self.mass
    }

    fn loads(
        &self,
        air: &AirState,
        _controls: &[f64],
        _states: &[f64],
        _state_rates: &mut [f64],
    ) -> Result<Loads, VehicleError> {
        let rho_v_s = air.density_kg_m3 * air.airspeed_m_s * self.reference_area_m2;
        let force = -0.5 * rho_v_s * self.cd * air.velocity_air_body_m_s;
        let (b, c) = (self.span_m, self.chord_m);
        let w = &air.rates_rad_s;
        let moment = 0.25
            * rho_v_s
            * Vec3::new(
                b * b * self.cl_p * w.x,
                c * c * self.cm_q * w.y,
                b * b * self.cn_r * w.z,
            );
        Ok(Loads {
            force_body_n: force,
            moment_body_n_m: moment,
        })
    }
}
