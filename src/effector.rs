//! Control effectors: what a control input does (its [`ControlRole`] in Durham's generic
//! notation δ_T, δ_m, δ_ℓ, δ_n), its units ([`ControlKind`]) and limits. Both the file loader
//! and the dynamics speak this vocabulary; neither owns it.

use serde::Serialize;

/// The axis of a control in Durham's generic notation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlRole {
    /// δ_T, throttle (0 to 1).
    Thrust,
    /// δ_m, pitching-moment control (elevator).
    Pitch,
    /// δ_ℓ, rolling-moment control (aileron).
    Roll,
    /// δ_n, yawing-moment control (rudder).
    Yaw,
}

/// A control effector.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Control {
    /// What the control does (δ_T, δ_m, δ_ℓ or δ_n).
    pub role: ControlRole,
    /// Name used in output, e.g. `elevator`.
    pub name: String,
    /// Sign convention in words, e.g. "trailing edge down".
    pub positive: Option<String>,
    /// Lower limit (rad for surfaces, fraction for throttle).
    pub min: Option<f64>,
    /// Upper limit (rad for surfaces, fraction for throttle).
    pub max: Option<f64>,
}

/// Units of a control.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlKind {
    /// A surface deflection, radians internally, degrees in files and output.
    Angle,
    /// A throttle or other fraction, 0…1.
    Fraction,
    /// A thrust increment (N internally), for derivative models without throttle data.
    Force,
}

impl ControlKind {
    /// The unit of its internal (SI) value: `rad`, `1` or `N`.
    pub fn si_unit(self) -> &'static str {
        match self {
            ControlKind::Angle => "rad",
            ControlKind::Fraction => "1",
            ControlKind::Force => "N",
        }
    }

    /// The dimension of its value in the quantity grammar.
    pub fn dimension(self) -> crate::units::Dimension {
        match self {
            ControlKind::Angle => crate::units::Dimension::Angle,
            ControlKind::Fraction => crate::units::Dimension::Dimensionless,
            ControlKind::Force => crate::units::Dimension::Force,
        }
    }
}

/// A control effector of a nonlinear model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlDef {
    /// Name used in files, trim variables and output, e.g. `elevator`.
    pub name: String,
    /// Units: angle (rad internally), fraction or force.
    pub kind: ControlKind,
    /// Durham's generic role, if the control has one (for trim defaults and linear inputs).
    pub role: Option<ControlRole>,
    /// Limits in internal units (rad for surfaces).
    pub min: Option<f64>,
    /// Upper limit in internal units.
    pub max: Option<f64>,
    /// The value at the reference condition / default starting guess (internal units).
    pub default: f64,
}
