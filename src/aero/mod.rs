//! Aerodynamic models: the coefficients of the forces and moments as functions of the air
//! data and the controls (Durham ch. 6).
//!
//! * [`derivatives`]: Durham's non-dimensional derivative model (eq. 6.3 dependencies; the
//!   29-entry `D` vector of Appendix A), about a steady, straight, symmetric reference, and the
//!   same model used as a global nonlinear model;
//! * [`buildup`]: a build-up of breakpoint tables and state/control factors given as data (the
//!   format of the Stevens & Lewis F-16).
//!
//! [`AeroModel`] is either; both give [`BodyCoefficients`] from [`AirData`].

use serde::Serialize;

use crate::tables::TableError;

pub mod buildup;
pub mod derivatives;

pub use buildup::BuildUp;
pub use derivatives::{DerivativeAero, Derivatives};

/// Everything an aerodynamic coefficient may depend on at one instant (SI, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AirData {
    /// True airspeed V (m/s).
    pub airspeed_m_s: f64,
    /// Angle of attack α = atan(w/u) (rad).
    pub alpha_rad: f64,
    /// Sideslip β = asin(v/V) (rad).
    pub beta_rad: f64,
    /// α̇ (rad/s).
    pub alpha_dot_rad_s: f64,
    /// Body rates p, q, r (rad/s).
    pub p: f64,
    /// Pitch rate q (rad/s).
    pub q: f64,
    /// Yaw rate r (rad/s).
    pub r: f64,
    /// Mach number.
    pub mach: f64,
    /// Geometric altitude (m).
    pub altitude_m: f64,
    /// Dynamic pressure q̄ = ½ρV² (Pa).
    pub qbar_pa: f64,
    /// Density (kg/m³).
    pub density_kg_m3: f64,
    /// Span b and chord c̄ (m), for the normalized rates.
    pub span_m: f64,
    /// Mean aerodynamic chord c̄ (m).
    pub chord_m: f64,
}

/// The six coefficients in body axes, moments about the moment reference point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BodyCoefficients {
    /// Axial force coefficient C_X = X/(q̄S), body x (forward).
    pub cx: f64,
    /// Side force coefficient C_Y = Y/(q̄S), body y (right wing).
    pub cy: f64,
    /// Normal force coefficient C_Z = Z/(q̄S), body z (down).
    pub cz: f64,
    /// Rolling-moment coefficient C_ℓ = L/(q̄Sb).
    pub c_roll: f64,
    /// Pitching-moment coefficient C_m = M/(q̄Sc̄).
    pub cm: f64,
    /// Yawing-moment coefficient C_n = N/(q̄Sb).
    pub cn: f64,
}

/// Where the aerodynamic data are declared valid (the aircraft file's `[limits]` table).
/// Nothing declared means no limit is checked beyond what the data themselves show (table
/// breakpoints, the derivative model's reference).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Envelope {
    /// Lowest angle of attack of the data (rad).
    pub alpha_min_rad: Option<f64>,
    /// Highest angle of attack of the data, e.g. the stall (rad).
    pub alpha_max_rad: Option<f64>,
    /// Maximum lift coefficient C_L,max.
    pub cl_max: Option<f64>,
    /// Highest Mach number of the data.
    pub mach_max: Option<f64>,
}

/// An aerodynamic model.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AeroModel {
    /// Tables and factors given as data (Stevens & Lewis F-16 format).
    BuildUp(BuildUp),
    /// Durham's derivative model used as a global model about its reference.
    Derivatives(DerivativeAero),
}

impl AeroModel {
    /// The first table input outside its data at this condition (table, input index, value,
    /// lowest and highest breakpoint); derivative models have no tables.
    pub fn outside_data(
        &self,
        a: &AirData,
        controls: &[f64],
    ) -> Option<(String, usize, f64, f64, f64)> {
        match self {
            AeroModel::BuildUp(b) => b.outside_data(a, controls),
            AeroModel::Derivatives(_) => None,
        }
    }

    /// Whether any coefficient depends on α̇ (then the equations of motion are implicit in α̇
    /// and [`crate::dynamics`] iterates on it).
    pub fn uses_alpha_dot(&self) -> bool {
        match self {
            AeroModel::BuildUp(b) => b.uses_alpha_dot(),
            AeroModel::Derivatives(d) => d.uses_alpha_dot(),
        }
    }

    /// The six body-axis coefficients at the air data `a` and the control vector `controls`
    /// (internal units: rad, throttle fraction), moments about the model's moment reference
    /// point. Fails only when a build-up table cannot be evaluated.
    pub fn coefficients(
        &self,
        a: &AirData,
        controls: &[f64],
    ) -> Result<BodyCoefficients, TableError> {
        match self {
            AeroModel::BuildUp(b) => b.coefficients(a, controls),
            AeroModel::Derivatives(d) => Ok(d.coefficients(a, controls)),
        }
    }
}
