//! Modal analysis of a linear model ẋ = A x (Durham ch. 9–10): per-mode metrics, mode
//! identification from the modal sensitivity matrix, eigenvectors in rectangular and polar
//! form, the sensitivity matrix of eq. 9.13, numerical (§9.4.2) and literal (eqs. 10.1–10.6)
//! mode approximations, and the initial-condition response of eq. 9.8.
//!
//! Everything here is a pure function of its inputs; degenerate cases (repeated, zero or
//! neutrally stable roots, defective matrices) are reported as [`Warning`]s in the result,
//! never printed and never turned into NaN.
//!
//! **Identification.** The sensitivity matrix S (eq. 9.13, rows normalized) is invariant
//! under any diagonal scaling of the states (S_ij = M_ij (M⁻¹)_ji, and D M, M⁻¹ D⁻¹ cancel),
//! so it answers "which states dominate this mode" without having to decide whether 1 ft/s
//! is large compared with 0.01 rad/s (Durham §9.4.1). Each mode's column of S, normalized to
//! sum to one, is its *participation*; a mode is named when one physical group of states
//! carries a clear majority of it (thresholds in [`identify`]), otherwise it is
//! `unidentified`. The ordering of the roots by magnitude is never used.
//!
//! Files: [`analysis`] (eigen-decomposition, sensitivity, metrics), [`identify`] (naming the
//! modes), [`eigenvectors`] (scaled eigenvectors), [`approximation`] (§9.4.2 numerical
//! approximations), [`literal`] (eqs. 10.1–10.6), [`approx_eigenvectors`] (their
//! eigenvectors beside the exact ones), [`response`] (eq. 9.8 initial-condition
//! response). The tables of these results are built in `crate::report::modes`.
//!
//! [`identify`]: mod@identify

use nalgebra::Complex;
use serde::Serialize;
use thiserror::Error;

use crate::eigen::EigenError;
use crate::state_space::Signal;

pub mod analysis;
pub mod approx_eigenvectors;
pub mod approximation;
pub mod eigenvectors;
pub mod identify;
pub mod literal;
pub mod modal_form;
pub mod response;

pub use analysis::analyze;
pub use approx_eigenvectors::{ApproximateEigenvector, approximation_eigenvectors};
pub use approximation::{Approximation, numerical_approximations};
pub use eigenvectors::{Scaling, eigenvector};
pub use identify::{COUPLED_SHARE, GROUP_SHARE, SINGLE_SHARE, identify, participation_text};
pub use literal::{
    LateralLiteral, LiteralApproximation, LongitudinalLiteral, literal_inputs, literal_lateral,
    literal_longitudinal, match_literal,
};
pub use modal_form::{ModalForm, modal_form};
pub use response::{InitialCondition, MAX_SAMPLES, initial_condition_response};

/// rcond of M below which the matrix counts as defective.
pub(crate) const DEFECTIVE_RCOND: f64 = 1e-10;

/// Relative magnitude (of ‖A‖∞) below which a root or a real part counts as zero.
pub(crate) const ZERO_REL: f64 = 1e-9;

/// Why a modal analysis could not be carried out.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModesError {
    /// The eigen-decomposition failed.
    #[error("eigen-analysis of the {model} model failed: {source}")]
    Eigen {
        /// Model name.
        model: String,
        /// Underlying failure.
        source: EigenError,
    },
    /// The state list does not match the size of A.
    #[error("the {model} model has {states} states but A is {rows} × {cols}")]
    Shape {
        /// Model name.
        model: String,
        /// Number of named states.
        states: usize,
        /// Rows of A.
        rows: usize,
        /// Columns of A.
        cols: usize,
    },
    /// An initial condition of the wrong length.
    #[error("the initial condition has {got} entries but the model has {want} states")]
    InitialCondition {
        /// Entries given.
        got: usize,
        /// States in the model.
        want: usize,
    },
    /// There is no mode with this number.
    #[error("there is no mode {mode} (the model has {count} modes)")]
    NoSuchMode {
        /// Mode number asked for (1-based).
        mode: usize,
        /// Number of modes.
        count: usize,
    },
    /// Bad duration or time step for a response.
    #[error(
        "invalid time grid: duration {duration} and step {dt} must be finite, positive, with at most {max} samples"
    )]
    TimeGrid {
        /// Duration asked for.
        duration: f64,
        /// Time step asked for.
        dt: f64,
        /// Largest number of samples allowed.
        max: usize,
    },
    /// A non-finite value in an input.
    #[error("{what} is not finite")]
    NonFinite {
        /// What was not finite.
        what: String,
    },
}

impl crate::error::Classify for ModesError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        match self {
            ModesError::Eigen { .. } => ErrorKind::Analysis,
            _ => ErrorKind::Input,
        }
    }
}

/// A complex number in a serializable form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Root {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl From<Complex<f64>> for Root {
    fn from(c: Complex<f64>) -> Self {
        Root { re: c.re, im: c.im }
    }
}

impl Root {
    /// As a complex number.
    pub fn complex(self) -> Complex<f64> {
        Complex::new(self.re, self.im)
    }
}

/// The physical identity of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    /// Longitudinal short-period oscillation (α and q dominate; Durham §10.1).
    ShortPeriod,
    /// Phugoid oscillation (u and θ, and h if present, dominate).
    Phugoid,
    /// A real root carried by α and q: the short period split into real roots by relaxed
    /// static stability (Durham ch. 12 problem 1).
    ShortPeriodReal,
    /// A real root carried by u and θ: the phugoid split into real roots.
    PhugoidReal,
    /// An oscillation carried by the short-period and phugoid states together, neither
    /// group dominating: with relaxed static stability the short period and phugoid split
    /// into real roots and one real root of each pairs into this "third oscillatory mode"
    /// (Durham ch. 12 problem 1).
    CoupledLongitudinal,
    /// Real root dominated by h in a model with altitude: the height mode.
    Height,
    /// Roll subsidence (p dominates; Durham §10.2).
    Roll,
    /// Spiral (φ dominates).
    Spiral,
    /// Dutch roll oscillation (β and r dominate).
    DutchRoll,
    /// Roll and spiral combined into an oscillation dominated by p and φ (the "lateral
    /// phugoid" of the M2-F2, Durham eq. 12.36).
    RollSpiral,
    /// A zero root belonging to a state that does not feed back (θ, ψ, h, …).
    Integrator,
    /// Real root carried by an engine state: the engine's lag (e.g. the F-16's power lag).
    EngineLag,
    /// A root carried by a state of a control-law element (an actuator, filter or
    /// integrator of a closed loop), named after the element.
    ControlElement,
    /// No group of states carries a clear majority of the mode.
    Unidentified,
}

impl ModeKind {
    /// Human name.
    pub fn label(self) -> &'static str {
        match self {
            ModeKind::ShortPeriod => "short period",
            ModeKind::Phugoid => "phugoid",
            ModeKind::ShortPeriodReal => "short period (real root)",
            ModeKind::PhugoidReal => "phugoid (real root)",
            ModeKind::CoupledLongitudinal => "coupled short period-phugoid",
            ModeKind::Height => "height mode",
            ModeKind::Roll => "roll",
            ModeKind::Spiral => "spiral",
            ModeKind::DutchRoll => "Dutch roll",
            ModeKind::RollSpiral => "coupled roll-spiral",
            ModeKind::Integrator => "integrator",
            ModeKind::EngineLag => "engine lag",
            ModeKind::ControlElement => "law element",
            ModeKind::Unidentified => "unidentified",
        }
    }
}

/// Stability of a mode from the sign of its real part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Stability {
    /// σ < 0.
    Stable,
    /// σ > 0.
    Unstable,
    /// σ = 0 within the zero tolerance: neither converges nor diverges.
    Neutral,
}

impl Stability {
    /// Human name.
    pub fn label(self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Unstable => "unstable",
            Stability::Neutral => "neutral",
        }
    }
}

/// Time-domain metrics of one mode (Durham Tables 10.1 and 10.3). Quantities that do not
/// apply (period of a real root, time to half of an unstable mode, …) are `None`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeMetrics {
    /// Real part σ (1/time).
    pub sigma: f64,
    /// Damped frequency ω_d = |Im λ| (rad/time); 0 for real roots.
    pub omega_d: f64,
    /// Natural frequency ω_n = |λ| of an oscillatory mode.
    pub wn: Option<f64>,
    /// Damping ratio ζ = −σ/ω_n of an oscillatory mode.
    pub zeta: Option<f64>,
    /// Period T = 2π/ω_d.
    pub period: Option<f64>,
    /// Time to half amplitude t½ = ln(1/2)/σ (σ < 0).
    pub t_half: Option<f64>,
    /// Time to double amplitude t₂ = ln 2/σ (σ > 0).
    pub t_double: Option<f64>,
    /// Cycles to half amplitude N½ = t½/T.
    pub cycles_half: Option<f64>,
    /// Cycles to double amplitude N₂ = t₂/T.
    pub cycles_double: Option<f64>,
    /// Time constant τ = −1/λ of a real root (negative for a divergence).
    pub tau: Option<f64>,
    /// Stable, unstable or neutral.
    pub stability: Stability,
}

/// Metrics of a root λ = σ + jω_d (take either root of a pair). `zero_tol` is the magnitude
/// below which σ (or λ) counts as zero.
pub fn metrics(lambda: Complex<f64>, zero_tol: f64) -> ModeMetrics {
    let sigma = lambda.re;
    let omega_d = lambda.im.abs();
    let oscillatory = omega_d > zero_tol;
    let stability = if sigma.abs() <= zero_tol {
        Stability::Neutral
    } else if sigma < 0.0 {
        Stability::Stable
    } else {
        Stability::Unstable
    };
    let ln2 = std::f64::consts::LN_2;
    let (t_half, t_double) = match stability {
        Stability::Stable => (Some(-ln2 / sigma), None),
        Stability::Unstable => (None, Some(ln2 / sigma)),
        Stability::Neutral => (None, None),
    };
    let (wn, zeta, period) = if oscillatory {
        let wn = lambda.norm();
        (
            Some(wn),
            Some(-sigma / wn),
            Some(2.0 * std::f64::consts::PI / omega_d),
        )
    } else {
        (None, None, None)
    };
    let cycles = |t: Option<f64>| match (t, period) {
        (Some(t), Some(p)) => Some(t / p),
        _ => None,
    };
    let tau = if !oscillatory && stability != Stability::Neutral {
        Some(-1.0 / sigma)
    } else {
        None
    };
    ModeMetrics {
        sigma,
        omega_d,
        wn,
        zeta,
        period,
        t_half,
        t_double,
        cycles_half: cycles(t_half),
        cycles_double: cycles(t_double),
        tau,
        stability,
    }
}

/// What was degenerate or doubtful in an analysis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    /// Two or more eigenvalues coincide (within 1e-8 relative).
    RepeatedEigenvalue,
    /// A root is zero (an integrator) within tolerance.
    ZeroEigenvalue,
    /// A mode is neutrally stable: no time to half or double amplitude.
    NeutralMode,
    /// The modal matrix is singular or nearly so: A is defective (a Jordan block), and the
    /// eigenvectors, sensitivity and approximations are unreliable.
    Defective,
    /// A mode could not be identified.
    Unidentified,
    /// Two modes were given the same name.
    DuplicateName,
    /// An approximation could not be formed (singular fast-state block, …).
    Approximation,
    /// A multiple root with fewer eigenvectors than its multiplicity (a Jordan block), from
    /// [`crate::eigen::clusters`].
    MultipleRoot,
}

/// A warning about the analysis, as data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// Category.
    pub kind: WarningKind,
    /// Human-readable explanation.
    pub message: String,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

/// One mode: a real root or a complex-conjugate pair.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Mode number, 1-based, in the order of [`ModalAnalysis::eigenvalues`].
    pub number: usize,
    /// Indices (0-based) of its root(s) in [`ModalAnalysis::eigenvalues`]; the first has
    /// Im λ ≥ 0.
    pub roots: Vec<usize>,
    /// The root with non-negative imaginary part.
    pub eigenvalue: Root,
    /// Whether the mode is a complex pair.
    pub oscillatory: bool,
    /// Identified kind.
    pub kind: ModeKind,
    /// For [`ModeKind::Integrator`]: the state it integrates; for
    /// [`ModeKind::ControlElement`]: the element's state.
    pub integrates: Option<String>,
    /// Metrics.
    pub metrics: ModeMetrics,
    /// Participation of each state (column of the row-normalized S, normalized to sum 1):
    /// the evidence for `kind`. Empty when S could not be formed.
    pub participation: Vec<f64>,
    /// States (indices) whose sensitivity exceeds 10% of the largest in this mode — those
    /// not ignorable in Durham's §9.4.1 step 4 sense.
    pub dominant_states: Vec<usize>,
}

impl Mode {
    /// Name for people, e.g. `short period`, `integrator (psi)`.
    pub fn name(&self) -> String {
        match (&self.kind, &self.integrates) {
            (ModeKind::Integrator, Some(s)) => format!("integrator ({s})"),
            (ModeKind::ControlElement, Some(s)) => format!("law element ({s})"),
            (k, _) => k.label().to_string(),
        }
    }
}

/// The full modal analysis of one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalAnalysis {
    /// Model name (`longitudinal`, `lateral`, …).
    pub model: String,
    /// Time unit of the model (`s` or `t_hat`).
    pub time_unit: String,
    /// States of the model.
    pub states: Vec<Signal>,
    /// All eigenvalues, grouped by mode (pairs adjacent, Im > 0 first), by decreasing |λ|.
    pub eigenvalues: Vec<Root>,
    /// Eigenvectors (column i for eigenvalue i, stored as `eigenvectors[i][state]`), each
    /// normalized to a largest entry of 1 + 0j.
    pub eigenvectors: Vec<Vec<Root>>,
    /// Sensitivity matrix S of eq. 9.13, |entries|, rows normalized to sum 1:
    /// `sensitivity[state][eigenvalue]`. `None` when the modal matrix is singular.
    pub sensitivity: Option<Vec<Vec<f64>>>,
    /// Reciprocal condition number of the modal matrix M (1-norm); near 0 means defective.
    pub modal_rcond: f64,
    /// The modes.
    pub modes: Vec<Mode>,
    /// |φ/β| of the Dutch roll eigenvector (Durham §10.2.3), when both states and the mode
    /// exist.
    pub phi_over_beta: Option<f64>,
    /// Degenerate cases and doubts.
    pub warnings: Vec<Warning>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state_space::StateSpace;
    use nalgebra::DMatrix;

    #[test]
    fn metrics_of_real_and_complex_roots() {
        let m = metrics(Complex::new(-1.0, 2.0), 1e-12);
        assert_eq!(m.stability, Stability::Stable);
        assert!((m.wn.unwrap() - 5f64.sqrt()).abs() < 1e-15);
        assert!((m.zeta.unwrap() - 1.0 / 5f64.sqrt()).abs() < 1e-15);
        assert!((m.period.unwrap() - std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(m.tau, None);
        let r = metrics(Complex::new(0.5, 0.0), 1e-12);
        assert_eq!(r.stability, Stability::Unstable);
        assert!((r.t_double.unwrap() - 2.0 * std::f64::consts::LN_2).abs() < 1e-15);
        assert_eq!(r.tau, Some(-2.0));
        assert_eq!(r.period, None);
        let z = metrics(Complex::new(0.0, 0.0), 1e-12);
        assert_eq!(z.stability, Stability::Neutral);
        assert_eq!(
            (z.t_half, z.t_double, z.tau, z.wn),
            (None, None, None, None)
        );
    }

    #[test]
    fn defective_matrix_is_flagged_not_nan() {
        let ss = StateSpace {
            name: "jordan".into(),
            states: vec![Signal::new("x1", "1"), Signal::new("x2", "1")],
            inputs: vec![],
            a: DMatrix::from_row_slice(2, 2, &[-1.0, 1.0, 0.0, -1.0]),
            b: DMatrix::zeros(2, 0),
            time_unit: "s".into(),
            outputs: Vec::new(),
        };
        let a = analyze(&ss).unwrap();
        assert!(a.warnings.iter().any(|w| w.kind == WarningKind::Defective));
        assert!(a.sensitivity.is_none());
        let r = initial_condition_response(&ss, &InitialCondition::State(vec![0.0, 1.0]), 1.0, 0.5)
            .unwrap();
        assert_eq!(
            r.method,
            crate::state_space::response::Method::MatrixExponential
        );
        // x2 = e^{-t}, x1 = t e^{-t}.
        let e = (-1.0f64).exp();
        let x = r.state(2);
        assert!((x[0] - e).abs() < 1e-12 && (x[1] - e).abs() < 1e-12);
    }
}
