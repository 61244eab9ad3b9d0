//! Linear dynamic inversion (Durham §13.2, after Elgersma 1988).
//!
//! The model ẋ = A x + B u is partitioned into the controlled variables x₁ (e.g. p and r)
//! and the rest x₂. With B₁ (the rows of B of the controlled variables) square and
//! invertible, the law
//!
//! u = B₁⁻¹ (ẋ₁,des − A₁ x),   ẋ₁,des = Ω (x₁,cmd − x₁),   Ω = diag(ω_i)
//!
//! gives ẋ₁ = Ω (x₁,cmd − x₁) exactly: each x₁,i follows ω_i/(s + ω_i) of its own command
//! and of no other. In Durham's convention u = K x + G x₁,cmd the feedback gain is
//! K = −B₁⁻¹ (A₁ + Ω P₁) (P₁ selects x₁ from x) and the command gain G = B₁⁻¹ Ω. What is
//! left is the zero dynamics (eq. 13.15): the x₂ equation after inversion,
//! ẋ₂ = (A₂₂ − B₂ B₁⁻¹ A₁₂) x₂ + (…) x₁, whose eigenvalues no choice of Ω moves.
//!
//! Outer loops ([`OuterLoop`], §13.2.2) cascade a command: x₁,cmd,i = ω (z_cmd − z) for a
//! state z (a kinematic state such as φ, whose rate is the controlled variable p).

use nalgebra::DMatrix;
use serde::Serialize;

use crate::error::{Classify, ErrorKind};
use crate::modes::{self, ModalAnalysis, ModesError};
use crate::state_space::{Signal, SignalKind, StateSpace};

mod law;
mod response;

pub use law::law_toml;
pub use response::command_transfers;

/// Zero-dynamics modes with a damping ratio below this are "lightly damped".
pub const LIGHT_DAMPING: f64 = 0.1;

/// Condition numbers of B₁ above this draw a warning.
pub const ILL_CONDITIONED: f64 = 1e3;

/// What to invert: the controlled variables and their desired first-order bandwidths.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// Controlled variables (state names) with their bandwidths ω_i (1/time unit, > 0).
    pub controlled: Vec<(String, f64)>,
    /// Outer loops, applied in order after the inversion.
    pub outer: Vec<OuterLoop>,
    /// Static feedback to the commands, closed last (§13.2.3's r_c = k_β β + β_r).
    pub command_feedback: Vec<CommandFeedback>,
}

/// A static feedback into a command, in Durham's u = K y + r: `command` += gain · `state`
/// (the command keeps its name and becomes the reference of the loop).
#[derive(Debug, Clone, PartialEq)]
pub struct CommandFeedback {
    /// The command fed (`r_c`, or `phi_c` after an outer loop).
    pub command: String,
    /// The state measured.
    pub state: String,
    /// The gain (command units per state unit).
    pub gain: f64,
}

/// An outer loop x₁,cmd,i = ω (z_cmd − z) on a state z that is not controlled (§13.2.2).
#[derive(Debug, Clone, PartialEq)]
pub struct OuterLoop {
    /// The state z commanded (e.g. `phi`).
    pub state: String,
    /// The controlled variable whose command it sets (e.g. `p`).
    pub through: String,
    /// Bandwidth ω (> 0).
    pub bandwidth: f64,
}

/// Why an inversion could not be formed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InversionError {
    /// A name that is not a state of the model.
    #[error("`{name}` is not a state of the {model} model (states: {known})")]
    UnknownState {
        /// The name given.
        name: String,
        /// The model.
        model: String,
        /// Its states.
        known: String,
    },
    /// A state named twice.
    #[error("`{0}` is named twice")]
    Duplicate(String),
    /// A bandwidth that is not positive and finite.
    #[error("the bandwidth of `{name}` is {value}: it must be positive and finite")]
    Bandwidth {
        /// The variable.
        name: String,
        /// The value given.
        value: f64,
    },
    /// More (or fewer) controlled variables than inputs.
    #[error(
        "{controlled} controlled variables but the {model} model has {inputs} inputs: B₁ must \
         be square (choose {inputs} controlled variables)"
    )]
    NotSquare {
        /// Number of controlled variables.
        controlled: usize,
        /// Number of inputs.
        inputs: usize,
        /// The model.
        model: String,
    },
    /// Nothing to control.
    #[error("no controlled variables given")]
    Empty,
    /// B₁ is singular: some combination of the controlled variables has no control power.
    #[error(
        "B₁ (rows {rows} of B) is singular (condition number {condition:.3e}): the controls \
         cannot move {combination} independently, so {rows} cannot be inverted"
    )]
    Singular {
        /// The controlled variables.
        rows: String,
        /// The uncontrollable combination (left null vector of B₁).
        combination: String,
        /// Condition number of B₁.
        condition: f64,
    },
    /// A command feedback naming a command the closed loop does not have.
    #[error("feedback into `{name}`: the closed loop's commands are {known}")]
    UnknownCommand {
        /// The name given.
        name: String,
        /// The commands.
        known: String,
    },
    /// An outer loop that is not a cascade of this inversion.
    #[error("outer loop on `{state}`: {reason}")]
    Outer {
        /// The state.
        state: String,
        /// What is wrong.
        reason: String,
    },
    /// The modal analysis of the closed loop failed.
    #[error(transparent)]
    Modes(#[from] ModesError),
}

impl Classify for InversionError {
    fn kind(&self) -> ErrorKind {
        match self {
            InversionError::Singular { .. } => ErrorKind::Analysis,
            InversionError::Modes(e) => e.kind(),
            _ => ErrorKind::Input,
        }
    }
}

/// A doubt about the inversion, as data.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Warning {
    /// A zero-dynamics root in the right half plane (or on the axis, growing).
    UnstableZeroDynamics {
        /// The mode's name.
        mode: String,
        /// Its real part.
        re: f64,
    },
    /// A zero-dynamics oscillation with ζ < [`LIGHT_DAMPING`].
    LightlyDampedZeroDynamics {
        /// The mode's name.
        mode: String,
        /// Its damping ratio.
        zeta: f64,
    },
    /// B₁ is ill-conditioned (condition number above [`ILL_CONDITIONED`]).
    IllConditioned {
        /// Its condition number.
        condition: f64,
    },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::UnstableZeroDynamics { mode, re } => write!(
                f,
                "the zero dynamics are unstable: {mode} has Re λ = {re:.4} — the inversion \
                 holds x₁ while the rest diverges"
            ),
            Warning::LightlyDampedZeroDynamics { mode, zeta } => write!(
                f,
                "the zero dynamics are lightly damped: {mode} has ζ = {zeta:.3} < {LIGHT_DAMPING}"
            ),
            Warning::IllConditioned { condition } => write!(
                f,
                "B₁ is ill-conditioned (condition number {condition:.3e}): the law needs large, \
                 model-sensitive deflections"
            ),
        }
    }
}

/// The inversion of one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Inversion {
    /// The model inverted.
    pub model: String,
    /// Indices of the controlled variables x₁ in the model's states.
    pub controlled: Vec<usize>,
    /// Indices of the other states x₂.
    pub others: Vec<usize>,
    /// Bandwidths ω_i.
    pub bandwidths: Vec<f64>,
    /// B₁ (rows of B of x₁).
    pub b1: DMatrix<f64>,
    /// B₁⁻¹.
    pub b1_inv: DMatrix<f64>,
    /// 2-norm condition number of B₁.
    pub condition: f64,
    /// B₁⁻¹ A₁ (Durham's second matrix of eq. 13.12: u = B₁⁻¹ ẋ₁,des − B₁⁻¹ A₁ x).
    pub b1_inv_a1: DMatrix<f64>,
    /// K of u = K x + G x₁,cmd: −B₁⁻¹(A₁ + Ω P₁) (inputs × states).
    pub feedback: DMatrix<f64>,
    /// G = B₁⁻¹ Ω (inputs × commands).
    pub command_gain: DMatrix<f64>,
    /// The closed loop: the model's states, the commands `<x>_c` as inputs (after the outer
    /// loops, their commands replace the cascaded ones).
    pub closed_loop: StateSpace,
    /// The zero dynamics A₂₂ − B₂B₁⁻¹A₁₂ (eq. 13.15's x₂ block), states x₂, no inputs.
    pub zero_dynamics: StateSpace,
    /// Modes of the closed loop.
    pub closed_loop_modes: ModalAnalysis,
    /// Modes of the zero dynamics (empty states: none).
    pub zero_dynamics_modes: Option<ModalAnalysis>,
    /// Doubts.
    pub warnings: Vec<Warning>,
}

fn state_index(ss: &StateSpace, name: &str) -> Result<usize, InversionError> {
    ss.states
        .iter()
        .position(|s| s.name == name)
        .ok_or_else(|| InversionError::UnknownState {
            name: name.to_string(),
            model: ss.name.clone(),
            known: ss
                .states
                .iter()
                .map(|s| s.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

fn command_signal(state: &Signal) -> Signal {
    Signal {
        name: format!("{}_c", state.name),
        unit: state.unit.clone(),
        kind: SignalKind::Other,
    }
}

/// Invert `ss` as `spec` says (module docs).
pub fn invert(ss: &StateSpace, spec: &Spec) -> Result<Inversion, InversionError> {
    let n = ss.n_states();
    let m = ss.inputs.len();
    if spec.controlled.is_empty() {
        return Err(InversionError::Empty);
    }
    let mut controlled = Vec::new();
    let mut bandwidths = Vec::new();
    for (name, w) in &spec.controlled {
        let i = state_index(ss, name)?;
        if controlled.contains(&i) {
            return Err(InversionError::Duplicate(name.clone()));
        }
        if !(w.is_finite() && *w > 0.0) {
            return Err(InversionError::Bandwidth {
                name: name.clone(),
                value: *w,
            });
        }
        controlled.push(i);
        bandwidths.push(*w);
    }
    let k = controlled.len();
    if k != m {
        return Err(InversionError::NotSquare {
            controlled: k,
            inputs: m,
            model: ss.name.clone(),
        });
    }
    let others: Vec<usize> = (0..n).filter(|i| !controlled.contains(i)).collect();
    let b1 = DMatrix::from_fn(k, m, |i, j| ss.b[(controlled[i], j)]);
    let a1 = DMatrix::from_fn(k, n, |i, j| ss.a[(controlled[i], j)]);
    let names = |idx: &[usize]| {
        idx.iter()
            .map(|&i| ss.states[i].name.as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let svd = b1.clone().svd(true, false);
    let (smax, smin, imin) = svd.singular_values.iter().enumerate().fold(
        (0.0_f64, f64::INFINITY, 0),
        |(mx, mn, im), (i, &s)| {
            if s < mn {
                (mx.max(s), s, i)
            } else {
                (mx.max(s), mn, im)
            }
        },
    );
    let condition = if smin > 0.0 {
        smax / smin
    } else {
        f64::INFINITY
    };
    if smax == 0.0 || !condition.is_finite() || condition > 1e12 {
        // The left singular vector of the smallest singular value: the combination of
        // ẋ₁ no input reaches.
        let u = svd.u.as_ref().expect("computed");
        let col = u.column(imin);
        let big = col.amax();
        let combination = controlled
            .iter()
            .zip(col.iter())
            .filter(|(_, c)| c.abs() > 1e-6 * big)
            .map(|(&i, c)| format!("{:+.3}·{}", c / big, ss.states[i].name))
            .collect::<Vec<_>>()
            .join(" ");
        return Err(InversionError::Singular {
            rows: names(&controlled),
            combination: format!("ẋ of {combination}"),
            condition,
        });
    }
    let b1_inv = b1
        .clone()
        .try_inverse()
        .ok_or_else(|| InversionError::Singular {
            rows: names(&controlled),
            combination: "the controlled variables".into(),
            condition,
        })?;
    let b1_inv_a1 = &b1_inv * &a1;
    // Ω P₁ (k × n).
    let omega_p = DMatrix::from_fn(k, n, |i, j| {
        if j == controlled[i] {
            bandwidths[i]
        } else {
            0.0
        }
    });
    let feedback = -(&b1_inv * (&a1 + &omega_p));
    let omega = DMatrix::from_fn(k, k, |i, j| if i == j { bandwidths[i] } else { 0.0 });
    let command_gain = &b1_inv * &omega;
    let mut closed_loop = StateSpace {
        name: ss.name.clone(),
        states: ss.states.clone(),
        inputs: controlled
            .iter()
            .map(|&i| command_signal(&ss.states[i]))
            .collect(),
        a: &ss.a + &ss.b * &feedback,
        b: &ss.b * &command_gain,
        time_unit: ss.time_unit.clone(),
        outputs: Vec::new(),
    };
    // The x₁ rows are A₁ + B₁K = −ΩP₁ and B₁G = Ω exactly; written so, without roundoff.
    for (r, &i) in controlled.iter().enumerate() {
        for j in 0..n {
            closed_loop.a[(i, j)] = -omega_p[(r, j)];
        }
        for j in 0..k {
            closed_loop.b[(i, j)] = omega[(r, j)];
        }
    }
    for outer in &spec.outer {
        cascade(&mut closed_loop, ss, outer, &controlled)?;
    }
    for f in &spec.command_feedback {
        let z = state_index(ss, &f.state)?;
        let j = closed_loop
            .inputs
            .iter()
            .position(|s| s.name == f.command)
            .ok_or_else(|| InversionError::UnknownCommand {
                name: f.command.clone(),
                known: closed_loop
                    .inputs
                    .iter()
                    .map(|s| s.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", "),
            })?;
        if !f.gain.is_finite() {
            return Err(InversionError::Outer {
                state: f.state.clone(),
                reason: format!("gain {} is not finite", f.gain),
            });
        }
        for i in 0..n {
            closed_loop.a[(i, z)] += closed_loop.b[(i, j)] * f.gain;
        }
    }
    let a12 = DMatrix::from_fn(k, others.len(), |i, j| ss.a[(controlled[i], others[j])]);
    let a22 = DMatrix::from_fn(others.len(), others.len(), |i, j| {
        ss.a[(others[i], others[j])]
    });
    let b2 = DMatrix::from_fn(others.len(), m, |i, j| ss.b[(others[i], j)]);
    let zero_dynamics = StateSpace {
        name: format!("{} zero dynamics", ss.name),
        states: others.iter().map(|&i| ss.states[i].clone()).collect(),
        inputs: Vec::new(),
        a: a22 - b2 * &b1_inv * a12,
        b: DMatrix::zeros(others.len(), 0),
        time_unit: ss.time_unit.clone(),
        outputs: Vec::new(),
    };
    let closed_loop_modes = modes::analyze(&closed_loop)?;
    let zero_dynamics_modes = if others.is_empty() {
        None
    } else {
        Some(modes::analyze(&zero_dynamics)?)
    };
    let mut warnings = Vec::new();
    if condition > ILL_CONDITIONED {
        warnings.push(Warning::IllConditioned { condition });
    }
    if let Some(zd) = &zero_dynamics_modes {
        for mode in &zd.modes {
            let (re, zeta) = (mode.eigenvalue.re, mode.metrics.zeta);
            if re > 0.0 {
                warnings.push(Warning::UnstableZeroDynamics {
                    mode: mode.name(),
                    re,
                });
            } else if let Some(zeta) = zeta.filter(|z| mode.oscillatory && *z < LIGHT_DAMPING) {
                warnings.push(Warning::LightlyDampedZeroDynamics {
                    mode: mode.name(),
                    zeta,
                });
            }
        }
    }
    Ok(Inversion {
        model: ss.name.clone(),
        controlled,
        others,
        bandwidths,
        b1,
        b1_inv,
        condition,
        b1_inv_a1,
        feedback,
        command_gain,
        closed_loop,
        zero_dynamics,
        closed_loop_modes,
        zero_dynamics_modes,
        warnings,
    })
}

/// Close x₁,cmd,i = ω (z_cmd − z) around the closed loop: the input `<through>_c` becomes
/// `<state>_c`.
fn cascade(
    cl: &mut StateSpace,
    ss: &StateSpace,
    outer: &OuterLoop,
    controlled: &[usize],
) -> Result<(), InversionError> {
    let err = |reason: String| InversionError::Outer {
        state: outer.state.clone(),
        reason,
    };
    let z = state_index(ss, &outer.state)?;
    if controlled.contains(&z) {
        return Err(err("it is a controlled variable".into()));
    }
    state_index(ss, &outer.through)?;
    let command = format!("{}_c", outer.through);
    let j = cl
        .inputs
        .iter()
        .position(|s| s.name == command)
        .ok_or_else(|| {
            err(format!(
                "`{}` is not a controlled variable (or its command is already cascaded)",
                outer.through
            ))
        })?;
    if !(outer.bandwidth.is_finite() && outer.bandwidth > 0.0) {
        return Err(InversionError::Bandwidth {
            name: outer.state.clone(),
            value: outer.bandwidth,
        });
    }
    let w = outer.bandwidth;
    let col = cl.b.column(j).clone_owned();
    for i in 0..cl.n_states() {
        cl.a[(i, z)] -= col[i] * w;
        cl.b[(i, j)] = col[i] * w;
    }
    cl.inputs[j] = command_signal(&ss.states[z]);
    Ok(())
}
