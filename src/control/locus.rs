//! Root locus of one loop (Durham §12.2, Figs. 12.16, 12.24–12.38): the closed-loop roots
//! of a SISO channel g(s) = y(s)/u(s) = N(s)/D(s) under the static feedback of Durham's
//! Figure 12.3, **u = K y + r** (positive feedback), as the gain varies.
//!
//! With y = c x + d u (an output of [`crate::transfer::output`], so derived outputs such as
//! n_z keep their feedthrough d), u = K y + r gives u = K/(1 − K d) (c x + r) and
//!
//! ```text
//! A_cl(K) = A + b c K/(1 − K d),      det(sI − A_cl) ∝ D(s) − K N(s)          (1)
//! ```
//!
//! The locus gain k and K are related by the sign of [`Sign`]: K = +k (Durham's convention,
//! the "180°/0°" character then depends on the sign of g) or K = −k (`negative`, u = −k y + r,
//! MATLAB's `rlocus` and python-control's `root_locus`).
//!
//! **Branches** are the eigenvalues of A_cl(K) (eq. 1) at gains chosen adaptively
//! ([`Gains`]): an interval is halved while a root moves by more than 5 % of its distance
//! from the origin (floor: 1 % of the size of the pole–zero pattern) or by more than 0.6
//! of the smallest distance between roots, so that no near-approach swaps two branches; the
//! gains of the breakaway points and jω-axis crossings are always among the gains. Roots
//! are carried from one gain to the next by the assignment that minimizes the sum of
//! squared distances (Hungarian method), so branch i is one continuous curve.
//!
//! **Features** (the construction rules, Evans 1948; Durham §12.2) come from the open-loop
//! N and D of [`crate::transfer::transfer_functions`] (zeros by pencil deflation, poles by
//! QR): asymptotes, breakaway and break-in points as the roots of N'D − N D' = 0 whose
//! K = D/N is real and in range, jω-axis crossings from Im[D(jω) conj N(jω)] = 0 with
//! K = Re[D(jω)/N(jω)], departure and arrival angles from the angle condition. These are
//! in [`features`]; the gain selections (`--at`, `--zeta`, `--wn`, `--tau`) in [`select`].
//!
//! Nothing here prints.

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use super::ControlError;
use crate::error::{Classify, ErrorKind};
use crate::modes::Root;
use crate::state_space::{Signal, StateSpace};
use crate::transfer::{self, OutputContext};

mod branches;
pub mod features;
pub mod select;

pub use branches::matched;
use branches::{adaptive, fixed};
pub use features::{Angle, Asymptotes, BreakKind, Breakaway, Crossing};
pub use select::{Selection, Target, select};

crate::choice::choice! {
    /// Sign of the loop: how the locus gain k enters u = K y + r.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
    #[serde(rename_all = "snake_case")]
    pub enum Sign {
        /// u = k y + r, Durham's positive feedback (Figure 12.3), K = k.
        Positive = "positive",
        /// u = −k y + r, negative feedback as MATLAB's rlocus draws it, K = −k.
        Negative = "negative",
    }
}

impl Sign {
    /// σ = ±1 of K = σ k.
    pub fn factor(self) -> f64 {
        match self {
            Sign::Positive => 1.0,
            Sign::Negative => -1.0,
        }
    }
}

/// Which gains the locus is computed at.
#[derive(Debug, Clone, PartialEq)]
pub enum Gains {
    /// 0 to a gain chosen from the system ([`default_gain_max`]), adaptive.
    Auto,
    /// From `from` to `to` (from < to), adaptive.
    Range {
        /// First gain.
        from: f64,
        /// Last gain.
        to: f64,
    },
    /// Exactly these gains, in this order (no refinement, no feature gains added).
    List(Vec<f64>),
}

/// Limits of the adaptive gain choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocusParams {
    /// Largest step of a root, relative to its distance from the origin (default 0.05).
    pub step: f64,
    /// Most gains computed (default 4000); the locus is then coarser, with a warning.
    pub max_points: usize,
}

impl Default for LocusParams {
    fn default() -> Self {
        LocusParams {
            step: 0.05,
            max_points: 4000,
        }
    }
}

/// Why a root locus could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LocusError {
    /// Unknown input or output (the messages of the control laws).
    #[error(transparent)]
    Control(#[from] ControlError),
    /// The open-loop transfer function could not be computed.
    #[error(transparent)]
    Transfer(#[from] transfer::TransferError),
    /// The eigen-solver failed at a gain.
    #[error("closed-loop roots at gain {gain}: {source}")]
    Eigen {
        /// The gain k.
        gain: f64,
        /// The failure.
        source: crate::eigen::EigenError,
    },
    /// The gain range is empty, inverted or not finite.
    #[error("gain range {from}..{to}: need finite FROM < TO")]
    BadRange {
        /// First gain.
        from: f64,
        /// Last gain.
        to: f64,
    },
    /// More than one input or output: a root locus is of one loop.
    #[error("a root locus is of one loop: give one input and one output (got {0})")]
    NotSiso(String),
    /// The output does not respond to the input: nothing moves.
    #[error("{output}/{input} is identically zero: the loop has no effect on the roots")]
    NoPath {
        /// Output name.
        output: String,
        /// Input name.
        input: String,
    },
    /// The gain range contains the gain at which 1 − K d = 0 (an algebraic loop).
    #[error(
        "at gain {gain} the feedthrough d = {d} makes 1 − K d = 0 (an algebraic loop, roots at \
         infinity): choose a gain range that excludes it"
    )]
    SingularGain {
        /// The gain k.
        gain: f64,
        /// The feedthrough of the output.
        d: f64,
    },
    /// A gain-selection target that is not meaningful.
    #[error("{0}")]
    BadTarget(String),
    /// No gain in the range reaches the target.
    #[error("no gain in {from}..{to} gives {target}")]
    Unreached {
        /// The target, as text.
        target: String,
        /// First gain.
        from: f64,
        /// Last gain.
        to: f64,
    },
}

impl Classify for LocusError {
    fn kind(&self) -> ErrorKind {
        match self {
            LocusError::Control(e) => e.kind(),
            LocusError::Transfer(e) => e.kind(),
            LocusError::Eigen { .. } | LocusError::Unreached { .. } => ErrorKind::Analysis,
            _ => ErrorKind::Input,
        }
    }
}

/// One loop: ẋ = A x + b u, y = c x + d u, with the names of u and y.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    /// The model it comes from.
    pub model: String,
    /// Time unit of the model (`s` or `t_hat`).
    pub time_unit: String,
    /// The input u.
    pub input: Signal,
    /// The output y.
    pub output: Signal,
    /// How y is formed (e.g. `theta - alpha`).
    pub output_definition: String,
    /// The states (for naming the closed-loop modes).
    pub states: Vec<Signal>,
    /// A.
    pub a: DMatrix<f64>,
    /// b (column of B of u).
    pub b: Vec<f64>,
    /// c (row of C of y).
    pub c: Vec<f64>,
    /// d (feedthrough of u to y).
    pub d: f64,
}

impl Loop {
    /// The loop from `input` to `output` of `ss`, y formed as [`crate::transfer::output`]
    /// forms it (so the same names as `--feedback` and `transfer --output`).
    pub fn new(
        ss: &StateSpace,
        input: &str,
        output: &str,
        ctx: &OutputContext,
    ) -> Result<Loop, LocusError> {
        for name in [input, output] {
            if name.contains(',') {
                return Err(LocusError::NotSiso(name.to_string()));
            }
        }
        let j = super::input_index(ss, input)?;
        let o = transfer::output(ss, output, ctx).map_err(|e| ControlError::UnknownOutput {
            name: output.to_string(),
            reason: e.to_string(),
        })?;
        Ok(Loop {
            model: ss.name.clone(),
            time_unit: ss.time_unit.clone(),
            input: ss.inputs[j].clone(),
            output: o.signal,
            output_definition: o.definition,
            states: ss.states.clone(),
            a: ss.a.clone(),
            b: (0..ss.n_states()).map(|i| ss.b[(i, j)]).collect(),
            c: o.c,
            d: o.d[j],
        })
    }

    /// The loop as a one-input model with the output y (for [`transfer`]).
    fn siso(&self) -> (StateSpace, transfer::Output) {
        let n = self.a.nrows();
        let ss = StateSpace {
            name: self.model.clone(),
            states: self.states.clone(),
            inputs: vec![self.input.clone()],
            a: self.a.clone(),
            b: DMatrix::from_column_slice(n, 1, &self.b),
            time_unit: self.time_unit.clone(),
            outputs: Vec::new(),
        };
        let o = transfer::Output {
            signal: self.output.clone(),
            c: self.c.clone(),
            d: vec![self.d],
            definition: self.output_definition.clone(),
        };
        (ss, o)
    }
}

/// Closed-loop roots of eq. 1 at any gain. The loop is brought once to the controller
/// Hessenberg form: an orthogonal Q (a Householder reflection taking b to β e₁, then the
/// Hessenberg reduction, whose reflections leave e₁ alone) gives Qᵀ A Q = H upper Hessenberg
/// and Qᵀ b = β e₁, so Qᵀ A_cl Q = H + κ β e₁ (Qᵀ c)ᵀ changes only the first row and stays
/// Hessenberg: each gain costs the QR iteration alone, with no reduction. A is balanced
/// (diagonal scaling by powers of two, as [`crate::eigen`] does) before the reduction.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    a: DMatrix<f64>,
    bc: DMatrix<f64>,
    /// H, row-major.
    h: Vec<f64>,
    /// β Qᵀ c: the first row of H moves by κ times it.
    row: Vec<f64>,
    d: f64,
    sign: f64,
}

impl ClosedLoop {
    /// The closed loop of `plant` with the sign `sign`.
    pub fn new(plant: &Loop, sign: Sign) -> ClosedLoop {
        let n = plant.a.nrows();
        // Balanced first (D⁻¹ A D, D⁻¹ b, c D; powers of two, exact), then reduced.
        let scale = crate::eigen::balancing_scale(&plant.a);
        let a = DMatrix::from_fn(n, n, |i, j| plant.a[(i, j)] * scale[j] / scale[i]);
        let b = nalgebra::DVector::from_fn(n, |i, _| plant.b[i] / scale[i]);
        let c = nalgebra::DVector::from_fn(n, |j, _| plant.c[j] * scale[j]);
        // Householder P = I − 2 v vᵀ/vᵀv with P b = β e₁.
        let beta = -b.norm()
            * if b.get(0).copied().unwrap_or(0.0) < 0.0 {
                -1.0
            } else {
                1.0
            };
        let mut v = b.clone();
        if n > 0 {
            v[0] -= beta;
        }
        let vv = v.norm_squared();
        let p = if vv > 0.0 {
            DMatrix::identity(n, n) - &v * v.transpose() * (2.0 / vv)
        } else {
            DMatrix::identity(n, n)
        };
        let beta = if vv > 0.0 {
            beta
        } else {
            b.get(0).copied().unwrap_or(0.0)
        };
        let a1 = &p * &a * &p;
        let hess = a1.hessenberg();
        let (q, h) = hess.unpack();
        let ct = q.transpose() * (&p * c);
        ClosedLoop {
            a: plant.a.clone(),
            bc: DMatrix::from_fn(n, n, |i, j| plant.b[i] * plant.c[j]),
            h: (0..n * n).map(|k| h[(k / n, k % n)]).collect(),
            row: ct.iter().map(|x| beta * x).collect(),
            d: plant.d,
            sign: sign.factor(),
        }
    }

    /// A_cl at locus gain k (eq. 1 with K = σ k), in the model's states; `None` when
    /// 1 − K d = 0.
    pub fn matrix(&self, k: f64) -> Option<DMatrix<f64>> {
        let big_k = self.sign * k;
        let den = 1.0 - big_k * self.d;
        (den != 0.0).then(|| &self.a + &self.bc * (big_k / den))
    }

    /// The eigenvalues of A_cl at locus gain k.
    pub fn roots(&mut self, k: f64) -> Result<Vec<Complex<f64>>, LocusError> {
        let big_k = self.sign * k;
        let den = 1.0 - big_k * self.d;
        if den == 0.0 {
            return Err(LocusError::SingularGain { gain: k, d: self.d });
        }
        let kappa = big_k / den;
        let n = self.row.len();
        let mut h = self.h.clone();
        for (x, r) in h[..n].iter_mut().zip(&self.row) {
            *x += kappa * r;
        }
        crate::eigen::hessenberg_eigenvalues_unbalanced(h, n)
            .map_err(|source| LocusError::Eigen { gain: k, source })
    }
}

/// Something the caller should know about a locus.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum LocusWarning {
    /// The adaptive refinement stopped at the point limit: steps may be coarse.
    PointLimit {
        /// The limit.
        points: usize,
    },
}

impl std::fmt::Display for LocusWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LocusWarning::PointLimit { points } => write!(
                f,
                "the locus reached its limit of {points} gains; some steps may be coarse"
            ),
        }
    }
}

/// A root locus: the features of the loop and the roots of every branch at every gain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RootLocus {
    /// The model.
    pub model: String,
    /// Time unit (`s` or `t_hat`).
    pub time_unit: String,
    /// The input u.
    pub input: Signal,
    /// The output y.
    pub output: Signal,
    /// The sign of the loop.
    pub sign: Sign,
    /// Open-loop poles (eigenvalues of A).
    pub poles: Vec<Root>,
    /// Open-loop finite zeros.
    pub zeros: Vec<Root>,
    /// High-frequency gain of N(s) = K_N Π (s − z).
    pub high_frequency_gain: f64,
    /// Feedthrough d of the output.
    pub feedthrough: f64,
    /// The gain range (first and last gain).
    pub gain_range: (f64, f64),
    /// Asymptotes (none when the relative degree is 0).
    pub asymptotes: Option<Asymptotes>,
    /// Breakaway and break-in points in the range.
    pub breakaways: Vec<Breakaway>,
    /// jω-axis crossings in the range.
    pub crossings: Vec<Crossing>,
    /// Departure angles from the poles (Im ≥ 0).
    pub departures: Vec<Angle>,
    /// Arrival angles at the zeros (Im ≥ 0).
    pub arrivals: Vec<Angle>,
    /// The gains, increasing (or as given).
    pub gains: Vec<f64>,
    /// `roots[g][i]`: root of branch i at `gains[g]`.
    pub roots: Vec<Vec<Root>>,
    /// Doubts.
    pub warnings: Vec<LocusWarning>,
}

/// Default largest gain: the far roots at ten times the size R of the pole–zero pattern,
/// k = (10 R)^r / |K_N| for relative degree r > 0 (|s|^r ≈ k |K_N| on the asymptotes), or
/// twice the largest breakaway or crossing gain if larger; with r = 0, just short of the
/// algebraic loop 1 − K d = 0 when it lies at a positive gain, else 100/|d|.
pub fn default_gain_max(
    poles: &[Complex<f64>],
    zeros: &[Complex<f64>],
    hf_gain: f64,
    d: f64,
    sign: Sign,
    feature_gains: &[f64],
) -> f64 {
    let r = poles.len() - zeros.len();
    let size = poles
        .iter()
        .chain(zeros)
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    let size = if size > 0.0 { size } else { 1.0 };
    let far = if r > 0 {
        (10.0 * size).powi(r as i32) / hf_gain.abs()
    } else {
        let singular = sign.factor() / d;
        if singular > 0.0 {
            return 0.99 * singular;
        }
        100.0 / d.abs()
    };
    let features = feature_gains
        .iter()
        .filter(|k| **k > 0.0)
        .fold(0.0, |m: f64, k| m.max(2.0 * k));
    far.max(features)
}

/// The root locus of `plant` (module docs).
pub fn root_locus(
    plant: &Loop,
    sign: Sign,
    gains: &Gains,
    params: &LocusParams,
) -> Result<RootLocus, LocusError> {
    let (ss, out) = plant.siso();
    let set = transfer::transfer_functions(&ss, &[0], &[out], &transfer::Options::default())?;
    let tf = &set.functions[0];
    if tf.gain == 0.0 || tf.identically_zero.is_some() {
        return Err(LocusError::NoPath {
            output: plant.output.name.clone(),
            input: plant.input.name.clone(),
        });
    }
    let cx = |r: &Root| Complex::new(r.re, r.im);
    let poles: Vec<Complex<f64>> = tf.poles.iter().map(cx).collect();
    let zeros: Vec<Complex<f64>> = tf.zeros.iter().map(cx).collect();
    let poly = features::Polynomials::new(&tf.numerator, &tf.denominator);
    let (from, to) = match gains {
        Gains::Auto => {
            let wide = (0.0, f64::INFINITY);
            let ks: Vec<f64> = poly
                .breakaways(sign, wide)
                .iter()
                .map(|b| b.gain)
                .chain(poly.crossings(sign, wide).iter().map(|c| c.gain))
                .collect();
            let hi = default_gain_max(&poles, &zeros, tf.gain, plant.d, sign, &ks);
            (0.0, hi)
        }
        Gains::Range { from, to } => (*from, *to),
        Gains::List(list) => {
            let lo = list.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = list.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        }
    };
    if !(from.is_finite() && to.is_finite())
        || from > to
        || (from == to && !matches!(gains, Gains::List(_)))
    {
        return Err(LocusError::BadRange { from, to });
    }
    if plant.d != 0.0 {
        let singular = sign.factor() / plant.d;
        if from <= singular && singular <= to {
            return Err(LocusError::SingularGain {
                gain: singular,
                d: plant.d,
            });
        }
    }
    let range = (from, to);
    let breakaways = poly.breakaways(sign, range);
    let crossings = poly.crossings(sign, range);
    let mut cl = ClosedLoop::new(plant, sign);
    let mut warnings = Vec::new();
    let (ks, roots) = match gains {
        Gains::List(list) => fixed(&mut cl, list)?,
        _ => {
            let mut special: Vec<f64> = breakaways
                .iter()
                .map(|b| b.gain)
                .chain(crossings.iter().map(|c| c.gain))
                .collect();
            special.retain(|k| *k > from && *k < to);
            let size = poles
                .iter()
                .chain(&zeros)
                .map(|z| z.norm())
                .fold(0.0, f64::max)
                .max(f64::MIN_POSITIVE);
            adaptive(&mut cl, range, &special, size, params, &mut warnings)?
        }
    };
    Ok(RootLocus {
        model: plant.model.clone(),
        time_unit: plant.time_unit.clone(),
        input: plant.input.clone(),
        output: plant.output.clone(),
        sign,
        poles: tf.poles.clone(),
        zeros: tf.zeros.clone(),
        high_frequency_gain: tf.gain,
        feedthrough: plant.d,
        gain_range: range,
        asymptotes: features::asymptotes(&poles, &zeros, tf.gain, sign),
        breakaways,
        crossings,
        departures: features::departures(&poles, &zeros, tf.gain, sign),
        arrivals: features::arrivals(&poles, &zeros, tf.gain, sign),
        gains: ks,
        roots: roots
            .into_iter()
            .map(|r| r.into_iter().map(Root::from).collect())
            .collect(),
        warnings,
    })
}

#[cfg(test)]
mod tests;
