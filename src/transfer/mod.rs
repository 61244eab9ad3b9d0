//! Transfer functions of a linear model ẋ = A x + B u, y = C x + D u (Durham §9.5, §10.1.5,
//! §10.2.5, app. D): for each input/output pair g(s) = n(s)/d(s) with its zeros, poles,
//! high-frequency gain, DC gain and (near) pole–zero cancellations naming the cancelled
//! mode; steady states of step inputs by the final-value theorem with an existence check;
//! the resolvent [sI − A]⁻¹ by Faddeev–LeVerrier ([`faddeev`]); Bode responses and
//! stability margins ([`freq`]); and time responses by exact zero-order-hold discretization
//! ([`time`]).
//!
//! **Default method** ([`Method::StateSpace`]): poles are the eigenvalues of A
//! ([`crate::modes::analyze`], which also names the modes); zeros and the high-frequency
//! gain K come from the state-space data by orthogonal deflation of the system pencil
//! ([`zeros`]); the polynomials are then n(s) = K Π (s − z_i) and d(s) = Π (s − p_i),
//! expanded in real arithmetic. No badly scaled polynomial is ever rooted.
//! **Option** ([`Method::Faddeev`]): Durham's route — the resolvent by Faddeev–LeVerrier,
//! n(s) = c C(s) b + d d(s), and the zeros as roots of n(s).
//!
//! Roots within 100 ε ‖·‖ of the origin (‖A‖ for poles, ‖A − b c/d‖ for zeros) are
//! reported as exactly 0, so that the free s of Durham's q/δ and p/δ numerators is exact.
//!
//! Analyses return data and warnings; nothing here prints.

pub mod bandwidth;
pub mod faddeev;
pub mod freq;
pub mod margins;
pub mod minimal;
pub mod nyquist;
pub mod outputs;
pub mod poly;
mod select;
mod steady;
pub mod time;
pub mod zeros;

pub use select::{parse_combination, select_inputs, select_outputs, with_combined_input};
pub use steady::{SteadyState, SteadyValue, steady_state};

use nalgebra::{Complex, DMatrix};
use serde::Serialize;
use thiserror::Error;

use crate::modes::{self, Root};
use crate::state_space::{Signal, SignalKind, StateSpace};
use crate::units::format_number;
pub use outputs::{DERIVED_OUTPUTS, Output, OutputContext, model_outputs, output, state_outputs};

/// Why a transfer-function analysis could not be carried out.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TransferError {
    /// A, B, C, D of inconsistent sizes.
    #[error("the {model} model is inconsistent: {reason}")]
    Shape {
        /// Model name.
        model: String,
        /// What is wrong.
        reason: String,
    },
    /// A NaN or infinity in the model.
    #[error("the {model} model has a non-finite entry in {matrix}")]
    NonFinite {
        /// Model name.
        model: String,
        /// Which matrix.
        matrix: String,
    },
    /// The model has no inputs.
    #[error("the {model} model has no inputs, so it has no transfer functions")]
    NoInputs {
        /// Model name.
        model: String,
    },
    /// Unknown input or output name.
    #[error("the {model} model has no {what} named {name:?} (choices: {choices})")]
    UnknownSignal {
        /// `input` or `output`.
        what: String,
        /// Name asked for.
        name: String,
        /// Model name.
        model: String,
        /// Valid names.
        choices: String,
    },
    /// A derived output that cannot be formed for this model.
    #[error("output {output:?}: {reason}")]
    Output {
        /// Output name.
        output: String,
        /// Why.
        reason: String,
    },
    /// The modal analysis (poles) failed.
    #[error(transparent)]
    Modes(#[from] modes::ModesError),
    /// The eigen-solver failed on the zero-dynamics matrix.
    #[error("zeros of {output}/{input}: {source}")]
    Zeros {
        /// Output name.
        output: String,
        /// Input name.
        input: String,
        /// Underlying failure.
        source: crate::eigen::EigenError,
    },
    /// A transfer function whose coefficients, gain or roots are beyond the range of f64
    /// (e.g. a zero near 1e308 of a model with entries near f64::MAX).
    #[error(
        "{output}/{input}: the transfer function is beyond the range of floating-point numbers \
         (the model is too badly scaled; rescale its states or inputs)"
    )]
    Overflow {
        /// Output name.
        output: String,
        /// Input name.
        input: String,
    },
    /// An invalid argument (step size, frequency grid, time grid, input combination…).
    #[error("{0}")]
    Invalid(String),
}

impl crate::error::Classify for TransferError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        match self {
            TransferError::Modes(e) => e.kind(),
            TransferError::Zeros { .. } | TransferError::Overflow { .. } => ErrorKind::Analysis,
            _ => ErrorKind::Input,
        }
    }
}

crate::choice::choice! {
    /// How the polynomials and zeros are computed.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "snake_case")]
    pub enum Method {
        /// Zeros by orthogonal deflation of the system pencil, poles by QR (default).
        StateSpace = "state-space",
        /// Durham's app. D: resolvent by Faddeev–LeVerrier, zeros as roots of the numerator.
        Faddeev = "faddeev",
    }
}

/// Options of [`transfer_functions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Computation route.
    pub method: Method,
    /// A zero within this fraction of |λ| of a pole λ "nearly cancels" its mode
    /// (default 0.1); within a tenth of it, it "cancels".
    pub cancellation_tol: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::StateSpace,
            cancellation_tol: 0.1,
        }
    }
}

/// A pole–zero (near) cancellation in one transfer function.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cancellation {
    /// Mode number (as in `phugoid modes`).
    pub mode: usize,
    /// Mode name, e.g. `short period`.
    pub mode_name: String,
    /// The pole (Im ≥ 0).
    pub pole: Root,
    /// The nearest zero.
    pub zero: Root,
    /// |zero − pole| / |pole|.
    pub distance: f64,
    /// `cancels` (distance ≤ tol/10) or `nearly cancels` (≤ tol).
    pub verdict: String,
}

/// One transfer function g(s) = n(s)/d(s) = K Π(s − z)/Π(s − p).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferFunction {
    /// The input.
    pub input: Signal,
    /// The output.
    pub output: Signal,
    /// How the output is defined (a state name, or e.g. `theta - alpha`).
    pub output_definition: String,
    /// n(s), descending powers, leading coefficient K (`[0]` when g ≡ 0).
    pub numerator: Vec<f64>,
    /// d(s), descending powers, monic.
    pub denominator: Vec<f64>,
    /// High-frequency gain K (leading coefficient of n).
    pub gain: f64,
    /// Relative degree (poles − zeros); `None` when g ≡ 0.
    pub relative_degree: Option<usize>,
    /// Finite zeros, conjugate pairs adjacent (Im > 0 first).
    pub zeros: Vec<Root>,
    /// Poles, as in `phugoid modes`.
    pub poles: Vec<Root>,
    /// g(0), when finite (and within the range of f64).
    pub dc_gain: Option<f64>,
    /// Excess of poles over zeros at s = 0 (> 0: the DC gain is infinite).
    pub integrators: usize,
    /// (Near) cancellations, one per mode at most.
    pub cancellations: Vec<Cancellation>,
    /// Why g ≡ 0, when it is (decided from the minimal realization, not from rounded
    /// coefficients).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub identically_zero: Option<String>,
}

/// A mode of the model, for naming cancellations.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeInfo {
    /// Mode number.
    pub number: usize,
    /// Name (`short period`, `phugoid`, …).
    pub name: String,
    /// Indices of its poles.
    pub roots: Vec<usize>,
}

/// All requested transfer functions of one model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferSet {
    /// Model name.
    pub model: String,
    /// Time unit (`s` or `t_hat`).
    pub time_unit: String,
    /// Method used.
    pub method: Method,
    /// Poles (eigenvalues of A).
    pub poles: Vec<Root>,
    /// d(s), descending powers.
    pub denominator: Vec<f64>,
    /// The modes.
    pub modes: Vec<ModeInfo>,
    /// The transfer functions, output-major (all inputs of the first output first).
    pub functions: Vec<TransferFunction>,
    /// Doubts.
    pub warnings: Vec<Warning>,
}

/// A doubt about a transfer-function result.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Warning {
    /// Faddeev–LeVerrier lost accuracy (the Cayley–Hamilton residual is large).
    FaddeevInaccurate {
        /// The model.
        model: String,
        /// ‖A^n + a₁A^{n−1} + … + a_n I‖ relative.
        residual: f64,
    },
    /// Lateral-directional steady states omit the longitudinal coupling (Durham §10.2.5).
    LateralSteadyState,
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::FaddeevInaccurate { model, residual } => write!(
                f,
                "Faddeev-LeVerrier lost accuracy on the {model} model (Cayley-Hamilton residual \
                 {residual:.1e}); prefer the state-space method"
            ),
            Warning::LateralSteadyState => f.write_str(
                "lateral-directional steady states are not meaningful (Durham §10.2.5): a steady \
                 bank angle tilts the lift and couples the longitudinal motion, which this model \
                 omits",
            ),
        }
    }
}

fn check_model(ss: &StateSpace) -> Result<(usize, usize), TransferError> {
    let n = ss.n_states();
    let m = ss.inputs.len();
    let shape = |reason: String| TransferError::Shape {
        model: ss.name.clone(),
        reason,
    };
    if ss.a.shape() != (n, n) {
        return Err(shape(format!("{n} states but A is {:?}", ss.a.shape())));
    }
    if ss.b.shape() != (n, m) {
        return Err(shape(format!(
            "{n} states, {m} inputs but B is {:?}",
            ss.b.shape()
        )));
    }
    for (name, mat) in [("A", &ss.a), ("B", &ss.b)] {
        if mat.iter().any(|x| !x.is_finite()) {
            return Err(TransferError::NonFinite {
                model: ss.name.clone(),
                matrix: name.to_string(),
            });
        }
    }
    Ok((n, m))
}

/// Transfer functions from the chosen inputs (indices into `ss.inputs`) to the chosen
/// outputs, output-major.
///
/// ```
/// use phugoid::flight_condition::{ModelOptions, prepare_models};
/// use phugoid::transfer::{self, Options};
///
/// let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
/// let long = &prepare_models(&a4, &ModelOptions::default()).unwrap().models[0];
/// let inputs: Vec<usize> = (0..long.inputs.len()).collect(); // throttle, elevator
/// let outputs = transfer::state_outputs(long); // u, α, q, θ
/// let set = transfer::transfer_functions(long, &inputs, &outputs, &Options::default()).unwrap();
/// // Durham §10.1.5: d(s) = s⁴ + 2.35 s³ + 10.76 s² + 0.1652 s + 0.0993.
/// let printed = [(1.0, 0.0), (2.35, 5e-3), (10.76, 5e-3), (0.1652, 5e-5), (0.0993, 5e-5)];
/// for (d, (p, half)) in set.denominator.iter().zip(printed) {
///     assert!((d - p).abs() <= half + 1e-12, "{d} vs {p}");
/// }
/// // "The short period mode has been cancelled by an identically placed pair of zeros" (u/δ_T).
/// let tf = |y: &str, u: &str| {
///     let f = |f: &&transfer::TransferFunction| f.output.name == y && f.input.name == u;
///     set.functions.iter().find(f).unwrap()
/// };
/// let u_throttle = tf("u", "throttle");
/// assert_eq!(u_throttle.cancellations[0].mode_name, "short period");
/// // Its high-frequency gain is T_max/m = 11,200 lbf/(17,578 lbf/g₀) = 20.5 ft/s² (eq. 10.3).
/// assert!((u_throttle.gain - 20.5).abs() <= 0.05);
/// ```
pub fn transfer_functions(
    ss: &StateSpace,
    inputs: &[usize],
    outputs: &[Output],
    opts: &Options,
) -> Result<TransferSet, TransferError> {
    let (n, m) = check_model(ss)?;
    if m == 0 {
        return Err(TransferError::NoInputs {
            model: ss.name.clone(),
        });
    }
    if let Some(&j) = inputs.iter().find(|&&j| j >= m) {
        return Err(TransferError::Invalid(format!(
            "input index {j} out of range"
        )));
    }
    for o in outputs {
        if o.c.len() != n || o.d.len() != m || o.c.iter().chain(&o.d).any(|x| !x.is_finite()) {
            return Err(TransferError::Output {
                output: o.signal.name.clone(),
                reason: "its C/D rows do not match the model or are not finite".to_string(),
            });
        }
    }
    let analysis = modes::analyze(ss)?;
    // Largest entry times √n bounds the Frobenius norm without overflowing it.
    let norm_a = (ss.a.amax() * (n as f64).sqrt()).min(f64::MAX);
    let origin_tol = 100.0 * f64::EPSILON * norm_a;
    let poles: Vec<Complex<f64>> = analysis
        .eigenvalues
        .iter()
        .map(|r| snap(r.complex(), origin_tol))
        .collect();
    let mode_info: Vec<ModeInfo> = analysis
        .modes
        .iter()
        .map(|md| ModeInfo {
            number: md.number,
            name: md.name(),
            roots: md.roots.clone(),
        })
        .collect();
    let resolvent = match opts.method {
        Method::Faddeev => Some(faddeev::resolvent(&ss.a)),
        Method::StateSpace => None,
    };
    let denominator = match &resolvent {
        Some(r) => r.d.clone(),
        None => poly::from_roots(1.0, &poles),
    };
    let mut warnings = Vec::new();
    if let Some(r) = &resolvent
        && r.residual > 1e-8
    {
        warnings.push(Warning::FaddeevInaccurate {
            model: ss.name.clone(),
            residual: r.residual,
        });
    }
    let mut functions = Vec::with_capacity(outputs.len() * inputs.len());
    for o in outputs {
        for &j in inputs {
            let b: Vec<f64> = (0..n).map(|i| ss.b[(i, j)]).collect();
            let d = o.d[j];
            // Decided structurally: g ≡ 0, the integrators and the DC gain.
            let min = minimal::minimal(&ss.a, &b, &o.c);
            let identically_zero = (min.order() == 0 && d == 0.0).then(|| {
                if min.reachable == 0 {
                    format!("{} moves no state", ss.inputs[j].name)
                } else {
                    format!(
                        "{} depends on no state that {} reaches",
                        o.signal.name, ss.inputs[j].name
                    )
                }
            });
            let (numerator, gain, relative_degree, zeros) = match &resolvent {
                _ if identically_zero.is_some() => (vec![0.0], 0.0, None, Vec::new()),
                None => {
                    let z = zeros::siso_zeros(&ss.a, &b, &o.c, d).map_err(|source| {
                        TransferError::Zeros {
                            output: o.signal.name.clone(),
                            input: ss.inputs[j].name.clone(),
                            source,
                        }
                    })?;
                    let scale = zero_scale(&ss.a, &b, &o.c, d);
                    let zs: Vec<Complex<f64>> = z
                        .zeros
                        .iter()
                        .map(|&c| snap(c, 100.0 * f64::EPSILON * scale))
                        .collect();
                    let num = if z.gain == 0.0 {
                        vec![0.0]
                    } else {
                        poly::from_roots(z.gain, &zs)
                    };
                    (num, z.gain, z.relative_degree, zs)
                }
                Some(r) => {
                    let mut num: Vec<f64> = vec![d];
                    for ck in &r.c {
                        let cb: f64 = (0..n)
                            .map(|i| o.c[i] * (0..n).map(|k| ck[(i, k)] * b[k]).sum::<f64>())
                            .sum();
                        num.push(cb);
                    }
                    for (k, dk) in r.d.iter().enumerate().skip(1) {
                        num[k] += d * dk;
                    }
                    // Coefficients below rounding of the largest term are structural zeros.
                    let big = num.iter().fold(0.0_f64, |a, c| a.max(c.abs()));
                    let tol = 1e3 * f64::EPSILON * big.max(f64::MIN_POSITIVE);
                    for c in num.iter_mut() {
                        if c.abs() <= tol {
                            *c = 0.0;
                        }
                    }
                    let num = poly::trim(&num, 0.0);
                    let gain = num[0];
                    let zs = if gain == 0.0 {
                        Vec::new()
                    } else {
                        poly::roots(&num).ok_or_else(|| TransferError::Zeros {
                            output: o.signal.name.clone(),
                            input: ss.inputs[j].name.clone(),
                            source: crate::eigen::EigenError::NoConvergence { iterations: 0 },
                        })?
                    };
                    let rd = (gain != 0.0).then(|| n - (num.len() - 1));
                    (num, gain, rd, zs)
                }
            };
            let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
            let roots_finite = zeros
                .iter()
                .chain(&poles)
                .all(|z| z.re.is_finite() && z.im.is_finite());
            if !(finite(&numerator) && finite(&denominator) && gain.is_finite() && roots_finite) {
                return Err(TransferError::Overflow {
                    output: o.signal.name.clone(),
                    input: ss.inputs[j].name.clone(),
                });
            }
            // g(0) beyond the range of f64 (a gain of 1e300 over a pole at −1e-300) is None.
            let (dc_gain, integrators) = minimal::dc_gain(&min, d);
            let dc_gain = dc_gain.filter(|g| g.is_finite());
            let cancellations = cancellations(&zeros, &poles, &mode_info, opts.cancellation_tol);
            functions.push(TransferFunction {
                input: ss.inputs[j].clone(),
                output: o.signal.clone(),
                output_definition: o.definition.clone(),
                numerator,
                denominator: denominator.clone(),
                gain,
                relative_degree,
                zeros: zeros.iter().map(|&z| Root::from(z)).collect(),
                poles: poles.iter().map(|&p| Root::from(p)).collect(),
                dc_gain,
                integrators,
                cancellations,
                identically_zero,
            });
        }
    }
    Ok(TransferSet {
        model: ss.name.clone(),
        time_unit: ss.time_unit.clone(),
        method: opts.method,
        poles: poles.iter().map(|&p| Root::from(p)).collect(),
        denominator,
        modes: mode_info,
        functions,
        warnings,
    })
}

/// Frobenius norm of the zero-dynamics matrix scale, for snapping zeros to the origin.
fn zero_scale(a: &DMatrix<f64>, b: &[f64], c: &[f64], d: f64) -> f64 {
    let nb: f64 = b.iter().map(|x| x * x).sum::<f64>().sqrt();
    let nc: f64 = c.iter().map(|x| x * x).sum::<f64>().sqrt();
    if d != 0.0 {
        a.norm() + nb * nc / d.abs()
    } else {
        a.norm()
    }
}

fn snap(z: Complex<f64>, tol: f64) -> Complex<f64> {
    if z.norm() <= tol {
        Complex::new(0.0, 0.0)
    } else {
        z
    }
}

fn cancellations(
    zeros: &[Complex<f64>],
    poles: &[Complex<f64>],
    modes: &[ModeInfo],
    tol: f64,
) -> Vec<Cancellation> {
    let mut out = Vec::new();
    for md in modes {
        let Some(&k) = md.roots.first() else { continue };
        let Some(&p) = poles.get(k) else { continue };
        let scale = p.norm();
        if scale == 0.0 {
            continue; // a free integrator: handled by the DC gain and steady states
        }
        let nearest = zeros
            .iter()
            .map(|z| (*z, (z - p).norm() / scale))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((z, dist)) = nearest
            && dist <= tol
        {
            out.push(Cancellation {
                mode: md.number,
                mode_name: md.name.clone(),
                pole: p.into(),
                zero: z.into(),
                distance: dist,
                verdict: if dist <= tol / 10.0 {
                    "cancels".to_string()
                } else {
                    "nearly cancels".to_string()
                },
            });
        }
    }
    out
}

/// The [`OutputContext`] of an aircraft's models in the output unit system `units`: the
/// reference airspeed and γ of a derivative model (or `airspeed`, in `units`, for a
/// state-space file, which overrides), g (the file's `reference.gravity`, or the nonlinear
/// model's `nonlinear.gravity`, default 9.80665 m/s²: n_z = −Z/W is in units of the model's
/// weight), and the pilot station. The models are taken in stability axes at straight,
/// wings-level flight: `PreparedModels::output_context` knows their axes and trim.
pub fn output_context(
    aircraft: &crate::aircraft::Aircraft,
    units: crate::units::UnitSystem,
    airspeed: Option<f64>,
    pilot_x: Option<f64>,
) -> OutputContext {
    use crate::units::Dimension;
    let (v, gamma, g) = match &aircraft.model {
        crate::aircraft::Model::Derivatives(ac) => (
            Some(units.value_from_si(ac.reference.airspeed_m_s, Dimension::Speed)),
            ac.reference.gamma_rad,
            ac.gravity_m_s2,
        ),
        _ => (
            None,
            0.0,
            aircraft
                .nonlinear
                .as_ref()
                .map_or(crate::atmosphere::G0_M_S2, |m| m.body.gravity_m_s2),
        ),
    };
    OutputContext {
        airspeed: airspeed.or(v),
        g: units.value_from_si(g, Dimension::Acceleration),
        gamma_ref_rad: gamma,
        pilot_x,
        speed_unit: units.symbol(Dimension::Speed).to_string(),
        alpha_ref_rad: 0.0,
        curved_reference: None,
    }
}

impl OutputContext {
    /// The context at a trim of the nonlinear model whose models are in body axes: γ_Ref and
    /// α₀ of the trim, and the derived outputs refused for a banked, sideslipping, turning or
    /// pulling-up trim.
    pub fn at_trim(mut self, trim: &crate::trim::Trim) -> Self {
        self.gamma_ref_rad = trim.gamma_rad;
        self.alpha_ref_rad = trim.alpha_rad;
        self.curved_reference = trim.curved();
        self
    }
}

#[cfg(test)]
mod dc_gain_tests {
    use super::*;

    /// Found by the fuzz harness: x2/u1 of A = [0 −1e6; 1 −2000], b = (−1e308, 5) has the
    /// numerator 5 s − 1e308; the deflation lost the zero near 2e307 and returned K = inf as
    /// a result. A result beyond f64 is an analysis error.
    #[test]
    fn a_transfer_function_beyond_f64_is_an_error() {
        let ss = StateSpace {
            name: "fuzz".to_string(),
            states: vec![Signal::new("x1", "1"), Signal::new("x2", "1")],
            inputs: vec![Signal::new("u1", "1")],
            a: DMatrix::from_row_slice(2, 2, &[0.0, -1e6, 1.0, -2000.0]),
            b: DMatrix::from_row_slice(2, 1, &[-1e308, 5.000740652079735]),
            time_unit: "s".to_string(),
            outputs: Vec::new(),
        };
        let outputs = state_outputs(&ss);
        match transfer_functions(&ss, &[0], &outputs, &Options::default()) {
            Ok(set) => {
                for f in &set.functions {
                    assert!(f.gain.is_finite() && f.numerator.iter().all(|c| c.is_finite()));
                }
            }
            Err(e) => assert!(matches!(e, TransferError::Overflow { .. }), "{e}"),
        }
    }

    /// Found by the fuzz harness: A = [1e-300], B = [1e300] gave g(0) = −inf as a finite
    /// DC gain.
    #[test]
    fn a_dc_gain_beyond_f64_is_not_reported_as_a_number() {
        let dc = |a: f64, b: f64| {
            let ss = StateSpace {
                name: "m".into(),
                states: vec![Signal::new("x", "1")],
                inputs: vec![Signal::new("u", "1")],
                a: DMatrix::from_element(1, 1, a),
                b: DMatrix::from_element(1, 1, b),
                time_unit: "s".into(),
                outputs: Vec::new(),
            };
            let f = &transfer_functions(&ss, &[0], &state_outputs(&ss), &Options::default())
                .unwrap()
                .functions[0];
            (f.dc_gain, f.integrators)
        };
        assert_eq!(dc(1e-300, 1e300), (None, 0));
        assert_eq!(dc(-2.0, 3.0), (Some(1.5), 0));
    }
}
