//! The vocabulary of linear time-invariant systems ẋ = A x + B u: named, unit-labelled
//! signals ([`Signal`], with their physical [`SignalKind`]) and the [`StateSpace`] model.
//! This is the bottom layer of the crate: it imports nothing of phugoid's, and every other
//! module (the file loader, the dynamics, trim, the analyses, control laws) speaks it.

use nalgebra::DMatrix;
use serde::Serialize;

pub mod discrete;
pub mod response;

pub use discrete::{ZeroOrderHold, discretize};
pub use response::TimeResponse;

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
    /// A state of a control-law element (actuator, filter, integrator) added by closing a
    /// loop around the airframe.
    ControlElement,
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
    /// Named outputs y = C x + D u that come with the model (the `C` and `D` of a
    /// state-space file, carried through closed loops); the derived outputs (γ, n_z, ḣ, …)
    /// are formed on demand by `transfer::output` and are not listed here.
    pub outputs: Vec<OutputRow>,
}

/// One named output y = c x + d u of a [`StateSpace`].
#[derive(Debug, Clone, PartialEq)]
pub struct OutputRow {
    /// Name, unit and kind.
    pub signal: Signal,
    /// Row of C (one entry per state).
    pub c: Vec<f64>,
    /// Row of D (one entry per input).
    pub d: Vec<f64>,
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
            // y = C x = (C T⁻¹) x'.
            outputs: self
                .outputs
                .iter()
                .map(|o| OutputRow {
                    signal: o.signal.clone(),
                    c: (0..t_inv.ncols())
                        .map(|j| (0..o.c.len()).map(|i| o.c[i] * t_inv[(i, j)]).sum())
                        .collect(),
                    d: o.d.clone(),
                })
                .collect(),
        }
    }
}
