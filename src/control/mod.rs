//! The augmented aircraft (Durham ch. 12): a control law closed around a linear model gives
//! a new linear model, which every analysis then takes as it takes the airframe.
//!
//! The sign convention is Durham's (Figure 12.3): **u = K y + r**, positive feedback. A law
//! is a list of feedback paths, each from an output y (a state or a derived output of
//! [`crate::transfer::output`]: γ, n_z, ḣ, …) through an optional filter F(s) and a gain k
//! into an input u_i, and first-order actuators on inputs:
//!
//! u_cmd,i = r_i + Σ k F(s) y,   u_i = u_cmd,i/(τ s + 1) (actuated) or u_cmd,i.
//!
//! The closed loop is assembled as a state-space model ([`close_loop`]): states are the
//! airframe's, then one per actuator (`<input>_actuator`) and the filters' states
//! (`<output>_<filter>`, `<output>_<filter>_2`, …); its inputs are the references r, named
//! as the airframe inputs. Feedthrough around a loop (D of an output, or a filter with
//! direct feedthrough) is solved exactly; a singular loop (an algebraic loop with no state)
//! is an error.

use nalgebra::DMatrix;

use crate::error::{Classify, ErrorKind};
use crate::state_space::{OutputRow, Signal, SignalKind, StateSpace};
use crate::transfer::{OutputContext, output};

pub mod design;
mod file;
mod filter;
pub mod locus;
mod parse;
pub mod place;
pub mod saturation;

pub use file::{NamedLaw, laws_in_file, parse_laws};
pub use filter::{Filter, MAX_PADE_ORDER, Realization};
pub use parse::{parse_actuator, parse_feedback, parse_interconnect};

/// One feedback path: u_input += gain · F(s) · y_output.
#[derive(Debug, Clone, PartialEq)]
pub struct Feedback {
    /// The input (control) fed.
    pub input: String,
    /// The output measured: a state or a derived output (`gamma`, `nz`, …).
    pub output: String,
    /// The gain k of u = K y + r (input units per output unit).
    pub gain: f64,
    /// An optional filter between the output and the gain.
    pub filter: Option<Filter>,
}

/// A first-order actuator 1/(τs + 1) between the commanded and the actual deflection.
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    /// The input it drives.
    pub input: String,
    /// Time constant τ (s, or the model's time unit).
    pub time_constant: f64,
    /// Position and rate limits, in the input's SI unit (rad, rad/s for surfaces). Linear
    /// analyses (modes, transfer functions, margins) do not apply them; closed-loop time
    /// responses do ([`saturation`]). They are checked (min < max, rate > 0).
    pub limits: ActuatorLimits,
}

/// Position and rate limits of an actuator (SI units of the input it drives).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ActuatorLimits {
    /// (min, max) position.
    pub position: Option<(f64, f64)>,
    /// Largest |rate|.
    pub rate: Option<f64>,
}

/// An interconnect: the command of `from` (its reference and its feedback) also drives
/// `input`, geared by `gain` (u_cmd,input = r_input + gain · u_cmd,from + …), as the
/// M2-F2's aileron–rudder interconnect δ_r = −0.423 δ_a of Durham §12.2.4 (eq. 12.40).
#[derive(Debug, Clone, PartialEq)]
pub struct Interconnect {
    /// The input that receives the geared command.
    pub input: String,
    /// The reference whose command is geared.
    pub from: String,
    /// Gear ratio (input units per `from` unit).
    pub gain: f64,
}

/// A control law: feedback paths and actuators, in Durham's convention u = K y + r.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Law {
    /// Feedback paths.
    pub feedback: Vec<Feedback>,
    /// Actuators.
    pub actuators: Vec<Actuator>,
    /// Interconnects between commands.
    pub interconnects: Vec<Interconnect>,
}

impl Law {
    /// Whether the law has no element.
    pub fn is_empty(&self) -> bool {
        self.feedback.is_empty() && self.actuators.is_empty() && self.interconnects.is_empty()
    }

    /// Every input the law names.
    fn inputs(&self) -> impl Iterator<Item = &String> {
        self.feedback
            .iter()
            .map(|f| &f.input)
            .chain(self.actuators.iter().map(|a| &a.input))
            .chain(self.interconnects.iter().flat_map(|i| [&i.input, &i.from]))
    }

    /// The first element of this law that would act outside the loops of the laws closed
    /// before it (`earlier`, inner loops first): an actuator on an input they feed (or
    /// actuate: two in series), or an interconnect geared from a command their feedback or
    /// interconnects drive. Closed after them, it would filter or gear their reference r,
    /// not the command inside their loops. (An interconnect from an input that an earlier
    /// law only actuates is the same as one law with both: commands are geared before the
    /// actuators.) Returns the kind (`"actuator"` or `"interconnect"`) and the input.
    pub fn outside_of<'a>(&'a self, earlier: &[Law]) -> Option<(&'static str, &'a str)> {
        let commanded = |name: &str| {
            earlier.iter().any(|l| {
                l.feedback.iter().any(|f| f.input == name)
                    || l.interconnects
                        .iter()
                        .any(|i| i.input == name || i.from == name)
            })
        };
        let actuated = |name: &str| {
            earlier
                .iter()
                .any(|l| l.actuators.iter().any(|a| a.input == name))
        };
        let actuator = self
            .actuators
            .iter()
            .map(|a| a.input.as_str())
            .find(|i| commanded(i) || actuated(i))
            .map(|i| ("actuator", i));
        let interconnect = || {
            self.interconnects
                .iter()
                .map(|i| i.from.as_str())
                .find(|i| commanded(i))
                .map(|i| ("interconnect", i))
        };
        actuator.or_else(interconnect)
    }
}

/// Why a law could not be closed around a model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A path or actuator names an input the model does not have.
    #[error(
        "the control law names input `{name}`, which the {model} model does not have (inputs: {known})"
    )]
    UnknownInput {
        /// The name given.
        name: String,
        /// The model.
        model: String,
        /// The model's inputs.
        known: String,
    },
    /// A path names an output that cannot be formed.
    #[error("the control law's output `{name}`: {reason}")]
    UnknownOutput {
        /// The name given.
        name: String,
        /// Why it cannot be formed.
        reason: String,
    },
    /// A filter is not a proper, finite transfer function.
    #[error("filter `{filter}`: {reason}")]
    Filter {
        /// The filter's name.
        filter: String,
        /// What is wrong.
        reason: String,
    },
    /// A gain or time constant is not usable.
    #[error("{0}")]
    Invalid(String),
    /// Feedthrough around a loop with no state makes the loop equations singular.
    #[error(
        "algebraic loop: the feedthrough around the loop makes I − (feedthrough) singular \
         (det {det:.3e}); add a filter or an actuator in the loop"
    )]
    AlgebraicLoop {
        /// The determinant of the loop equations.
        det: f64,
    },
    /// The inline actuator could not be parsed.
    #[error("actuator {text:?}: {reason}")]
    ActuatorSyntax {
        /// The text given.
        text: String,
        /// What is wrong.
        reason: String,
    },
    /// The inline law could not be parsed.
    #[error("control law {text:?}: {reason}")]
    Syntax {
        /// The text given.
        text: String,
        /// What is wrong.
        reason: String,
    },
}

impl ControlError {
    /// `name` is an input of none of `models`: the error naming them and their inputs.
    pub fn unknown_input(name: &str, models: &[StateSpace]) -> ControlError {
        ControlError::UnknownInput {
            name: name.to_string(),
            model: models
                .iter()
                .map(|m| m.name.as_str())
                .collect::<Vec<_>>()
                .join(" or "),
            known: models
                .iter()
                .flat_map(|m| m.inputs.iter().map(|s| s.name.as_str()))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }
}

/// The index of input `name` of `ss`, or [`ControlError::UnknownInput`].
pub fn input_index(ss: &StateSpace, name: &str) -> Result<usize, ControlError> {
    ss.inputs
        .iter()
        .position(|s| s.name == name)
        .ok_or_else(|| ControlError::unknown_input(name, std::slice::from_ref(ss)))
}

impl Classify for ControlError {
    fn kind(&self) -> ErrorKind {
        ErrorKind::Input
    }
}

/// Whether every input a law names is an input of `ss` (used to pick, of the longitudinal
/// and lateral models, the ones a law applies to).
pub fn applies_to(law: &Law, ss: &StateSpace) -> bool {
    let has = |name: &str| ss.inputs.iter().any(|s| s.name == name);
    law.inputs().all(|name| has(name))
}

/// The closed loop of `law` around `ss` (module docs), outputs formed with `ctx`.
pub fn close_loop(
    ss: &StateSpace,
    law: &Law,
    ctx: &OutputContext,
) -> Result<StateSpace, ControlError> {
    let n = ss.n_states();
    let m = ss.inputs.len();
    let input_index = |name: &str| input_index(ss, name);
    // Actuators.
    let mut act: Vec<(usize, f64)> = Vec::new();
    for a in &law.actuators {
        let i = input_index(&a.input)?;
        if !(a.time_constant.is_finite() && a.time_constant > 0.0) {
            return Err(ControlError::Invalid(format!(
                "actuator on `{}`: time constant {} must be positive",
                a.input, a.time_constant
            )));
        }
        if act.iter().any(|(j, _)| *j == i) {
            return Err(ControlError::Invalid(format!(
                "two actuators on `{}`",
                a.input
            )));
        }
        act.push((i, a.time_constant));
    }
    // Paths: output rows and filter realizations.
    struct Path {
        input: usize,
        gain: f64,
        c: Vec<f64>,
        d: Vec<f64>,
        fa: DMatrix<f64>,
        fb: Vec<f64>,
        fc: Vec<f64>,
        fd: f64,
        signal: Signal,
        filter: String,
    }
    let mut paths = Vec::new();
    for f in &law.feedback {
        let input = input_index(&f.input)?;
        if !f.gain.is_finite() {
            return Err(ControlError::Invalid(format!(
                "gain {} from `{}` to `{}` is not finite",
                f.gain, f.output, f.input
            )));
        }
        let o = output(ss, &f.output, ctx).map_err(|e| ControlError::UnknownOutput {
            name: f.output.clone(),
            reason: e.to_string(),
        })?;
        let (fa, fb, fc, fd) = match &f.filter {
            Some(flt) => flt.realization()?,
            None => (DMatrix::zeros(0, 0), Vec::new(), Vec::new(), 1.0),
        };
        paths.push(Path {
            input,
            gain: f.gain,
            c: o.c,
            d: o.d,
            fa,
            fb,
            fc,
            fd,
            signal: o.signal,
            filter: f.filter.as_ref().map_or(String::new(), |x| x.name.clone()),
        });
    }
    let na = act.len();
    let nf: usize = paths.iter().map(|p| p.fb.len()).sum();
    let nz = n + na + nf;
    let np = paths.len();
    // Offsets of each path's filter states.
    let mut offsets = Vec::with_capacity(np);
    let mut k = n + na;
    for p in &paths {
        offsets.push(k);
        k += p.fb.len();
    }
    // y = Cy z + Dy u.
    let cy = DMatrix::from_fn(np, nz, |r, j| if j < n { paths[r].c[j] } else { 0.0 });
    let dy = DMatrix::from_fn(np, m, |r, j| paths[r].d[j]);
    // u_cmd = r + Gc z + Gd y.
    let mut gc = DMatrix::zeros(m, nz);
    let mut gd = DMatrix::zeros(m, np);
    for (r, p) in paths.iter().enumerate() {
        for (j, c) in p.fc.iter().enumerate() {
            gc[(p.input, offsets[r] + j)] += p.gain * c;
        }
        gd[(p.input, r)] += p.gain * p.fd;
    }
    // Interconnects u_cmd,i += g u_cmd,j: u_cmd = H (r + Gc z + Gd y), H = (I − G)⁻¹.
    let mut g = DMatrix::<f64>::zeros(m, m);
    for ic in &law.interconnects {
        let (i, j) = (input_index(&ic.input)?, input_index(&ic.from)?);
        if !ic.gain.is_finite() || i == j {
            return Err(ControlError::Invalid(format!(
                "interconnect {} = {}·{}: {}",
                ic.input,
                ic.gain,
                ic.from,
                if i == j {
                    "an input cannot be geared to itself"
                } else {
                    "the gear ratio is not finite"
                }
            )));
        }
        g[(i, j)] += ic.gain;
    }
    let h = if law.interconnects.is_empty() {
        DMatrix::identity(m, m)
    } else {
        let ig = DMatrix::identity(m, m) - &g;
        let det = ig.determinant();
        if !det.is_finite() || det.abs() < 1e-12 {
            return Err(ControlError::Invalid(format!(
                "the interconnects form a loop that cannot be solved (det(I − G) = {det:.3e})"
            )));
        }
        ig.try_inverse()
            .ok_or_else(|| ControlError::Invalid("the interconnects form a loop".into()))?
    };
    let gc = &h * gc;
    let gd = &h * gd;
    // u = Sa z + P u_cmd, P = I − E (E selects actuated inputs).
    let mut sa = DMatrix::zeros(m, nz);
    let mut pm = DMatrix::identity(m, m);
    for (k, &(i, _)) in act.iter().enumerate() {
        sa[(i, n + k)] = 1.0;
        pm[(i, i)] = 0.0;
    }
    // (I − P Gd Dy) u = (Sa + P Gc + P Gd Cy) z + P r.
    let l = DMatrix::identity(m, m) - &pm * &gd * &dy;
    let det = l.determinant();
    let scale = 1.0 + (&pm * &gd * &dy).norm();
    if !det.is_finite() || det.abs() <= 1e-12 * scale.powi(m as i32) {
        return Err(ControlError::AlgebraicLoop { det });
    }
    let li = l
        .clone()
        .try_inverse()
        .ok_or(ControlError::AlgebraicLoop { det })?;
    let ku = &li * (&sa + &pm * &gc + &pm * &gd * &cy);
    let kr = &li * &pm * &h;
    let yz = &cy + &dy * &ku;
    let yr = &dy * &kr;
    let ucz = &gc + &gd * &yz;
    let ucr = &h + &gd * &yr;
    // Dynamics.
    let mut a = DMatrix::zeros(nz, nz);
    let mut b = DMatrix::zeros(nz, m);
    // Airframe: ẋ = A x + B u.
    let bu = &ss.b * &ku;
    let bur = &ss.b * &kr;
    for i in 0..n {
        for j in 0..nz {
            a[(i, j)] = bu[(i, j)] + if j < n { ss.a[(i, j)] } else { 0.0 };
        }
        for j in 0..m {
            b[(i, j)] = bur[(i, j)];
        }
    }
    // Actuators: ẋ_a = (u_cmd − x_a)/τ.
    for (k, &(i, tau)) in act.iter().enumerate() {
        let row = n + k;
        for j in 0..nz {
            a[(row, j)] = ucz[(i, j)] / tau;
        }
        a[(row, row)] -= 1.0 / tau;
        for j in 0..m {
            b[(row, j)] = ucr[(i, j)] / tau;
        }
    }
    // Filters: ẋ_f = Af x_f + bf y.
    for (r, p) in paths.iter().enumerate() {
        let o = offsets[r];
        for i in 0..p.fb.len() {
            for j in 0..p.fb.len() {
                a[(o + i, o + j)] += p.fa[(i, j)];
            }
            for j in 0..nz {
                a[(o + i, j)] += p.fb[i] * yz[(r, j)];
            }
            for j in 0..m {
                b[(o + i, j)] += p.fb[i] * yr[(r, j)];
            }
        }
    }
    let mut states = ss.states.clone();
    for &(i, _) in &act {
        states.push(element_state(
            &format!("{}_actuator", ss.inputs[i].name),
            &ss.inputs[i].unit,
        ));
    }
    for p in &paths {
        for k in 0..p.fb.len() {
            let base = format!("{}_{}", p.signal.name, p.filter);
            let name = if k == 0 {
                base
            } else {
                format!("{base}_{}", k + 1)
            };
            states.push(element_state(&name, &p.signal.unit));
        }
    }
    // The model's own outputs y = C x + D u, with u = Ku z + Kr r: (C 0 + D Ku) z + D Kr r.
    let outputs = ss
        .outputs
        .iter()
        .map(|o| {
            let d = DMatrix::from_row_slice(1, m, &o.d);
            let dz = &d * &ku;
            let dr = &d * &kr;
            OutputRow {
                signal: o.signal.clone(),
                c: (0..nz)
                    .map(|j| dz[(0, j)] + if j < n { o.c[j] } else { 0.0 })
                    .collect(),
                d: dr.iter().copied().collect(),
            }
        })
        .collect();
    Ok(StateSpace {
        name: ss.name.clone(),
        states,
        inputs: ss.inputs.clone(),
        a,
        b,
        time_unit: ss.time_unit.clone(),
        outputs,
    })
}

/// A state of a law element, marked so that `modes` names its root after it.
fn element_state(name: &str, unit: &str) -> Signal {
    Signal {
        kind: SignalKind::ControlElement,
        ..Signal::new(name, unit)
    }
}

/// Close `law` around each of `models` that has the inputs of some of its paths (the
/// longitudinal paths around the longitudinal model, the lateral around the lateral); a
/// path or actuator whose input no model has is an error.
pub fn close_loops(
    models: &[StateSpace],
    law: &Law,
    ctx: &OutputContext,
) -> Result<Vec<StateSpace>, ControlError> {
    let has = |ss: &StateSpace, name: &str| ss.inputs.iter().any(|s| s.name == name);
    for name in law.inputs() {
        if !models.iter().any(|ss| has(ss, name)) {
            return Err(ControlError::unknown_input(name, models));
        }
    }
    if let Some(ic) = law.interconnects.iter().find(|i| {
        !models
            .iter()
            .any(|ss| has(ss, &i.input) && has(ss, &i.from))
    }) {
        return Err(ControlError::Invalid(format!(
            "interconnect {} = {}·{}: no model has both inputs",
            ic.input, ic.gain, ic.from
        )));
    }
    models
        .iter()
        .map(|ss| {
            let sub = Law {
                feedback: law
                    .feedback
                    .iter()
                    .filter(|f| has(ss, &f.input))
                    .cloned()
                    .collect(),
                actuators: law
                    .actuators
                    .iter()
                    .filter(|a| has(ss, &a.input))
                    .cloned()
                    .collect(),
                interconnects: law
                    .interconnects
                    .iter()
                    .filter(|i| has(ss, &i.input) && has(ss, &i.from))
                    .cloned()
                    .collect(),
            };
            if sub.is_empty() {
                Ok(ss.clone())
            } else {
                close_loop(ss, &sub, ctx)
            }
        })
        .collect()
}

impl std::fmt::Display for Law {
    /// `u = K y + r: elevator += 0.222 q; rudder += 2 washout(s) r; elevator actuator 0.05`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut parts: Vec<String> = self
            .feedback
            .iter()
            .map(|p| {
                format!(
                    "{} += {}{} {}",
                    p.input,
                    p.gain,
                    p.filter
                        .as_ref()
                        .map_or(String::new(), |x| format!(" {}", x.name)),
                    p.output
                )
            })
            .collect();
        parts.extend(self.actuators.iter().map(|a| {
            let mut text = format!("{} actuator 1/({} s + 1)", a.input, a.time_constant);
            // Limits are angles (rad inside, as parsed): shown in degrees, to 9 decimals.
            let deg = |x: f64| (x.to_degrees() * 1e9).round() / 1e9;
            if let Some((lo, hi)) = a.limits.position {
                text.push_str(&format!(", position {}..{} deg", deg(lo), deg(hi)));
            }
            if let Some(r) = a.limits.rate {
                text.push_str(&format!(", rate ±{} deg/s", deg(r)));
            }
            if a.limits.position.is_some() || a.limits.rate.is_some() {
                text.push_str(" (limits applied by closed-loop time responses and simulate only)");
            }
            text
        }));
        parts.extend(self.interconnects.iter().map(|i| {
            format!(
                "{} += {} {} command (interconnect)",
                i.input, i.gain, i.from
            )
        }));
        write!(
            f,
            "closed loop, u = K y + r (Durham's positive feedback): {}",
            parts.join("; ")
        )
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn ctx() -> OutputContext {
        OutputContext {
            airspeed: None,
            g: 9.80665,
            gamma_ref_rad: 0.0,
            pilot_x: None,
            speed_unit: "m/s".into(),
            alpha_ref_rad: 0.0,
            curved_reference: None,
        }
    }

    fn first_order() -> StateSpace {
        StateSpace {
            name: "x".into(),
            states: vec![Signal::new("x", "1")],
            inputs: vec![Signal::new("u", "1")],
            a: DMatrix::from_element(1, 1, -1.0),
            b: DMatrix::from_element(1, 1, 1.0),
            time_unit: "s".into(),
            outputs: Vec::new(),
        }
    }

    #[test]
    fn durham_figure_12_15_positive_feedback() {
        // ẋ = −x + u with u = r + k x, k = −1: ẋ = −2x + r (time constant 0.5, x_ss 0.5).
        let law = Law {
            feedback: vec![Feedback {
                input: "u".into(),
                output: "x".into(),
                gain: -1.0,
                filter: None,
            }],
            actuators: vec![],
            interconnects: vec![],
        };
        let cl = close_loop(&first_order(), &law, &ctx()).unwrap();
        assert_eq!(cl.a[(0, 0)], -2.0);
        assert_eq!(cl.b[(0, 0)], 1.0);
    }

    #[test]
    fn unknown_input_is_an_error() {
        let unknown = Law {
            feedback: vec![Feedback {
                input: "elevator".into(),
                output: "x".into(),
                gain: 1.0,
                filter: None,
            }],
            actuators: vec![],
            interconnects: vec![],
        };
        let e = close_loop(&first_order(), &unknown, &ctx()).unwrap_err();
        assert!(matches!(e, ControlError::UnknownInput { .. }));
        assert!(e.to_string().contains("(inputs: u)"), "{e}");
    }
}
