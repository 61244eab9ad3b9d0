//! One condition of a sweep: its aircraft (the file with the condition's file keys set),
//! its trim and linear models (`flight_condition`), and the analyses asked for.

use std::collections::HashMap;
use std::ops::Range;
use std::sync::Arc;

use super::{Axis, AxisKey, SplitMix64, SweepError, Vary};
use crate::aircraft::Aircraft;
use crate::control::Law;
use crate::dynamics::NonlinearModel;
use crate::flight_condition::{
    ConditionError, ModelOptions, PreparedModels, TrimRequest, prepare_models, prepare_trimmed,
};
use crate::modes::ModalAnalysis;
use crate::quality::{self, Assessment};
use crate::trim::Trim;
use crate::units::UnitSystem;

/// Distinct file-key combinations loaded once, up front, when there are at most this many.
const CACHED_AIRCRAFT: usize = 256;

/// What to compute at each condition besides the trim.
#[derive(Debug, Clone, PartialEq)]
pub struct Analyses {
    /// Report the trim (its values as columns); conditions are trimmed when needed either way.
    pub trim: bool,
    /// The modal analysis of each linear model.
    pub modes: bool,
    /// MIL-F-8785C flying qualities for this mission (the airspeed is the condition's).
    pub quality: Option<quality::Request>,
}

/// Where a condition failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The aircraft file with the condition's keys does not load.
    Aircraft,
    /// The condition is not a valid trim condition (e.g. a bank of 90°).
    Condition,
    /// The trim did not converge (or is over-constrained).
    Trim,
    /// The numerical linearization at the trim failed.
    Linearize,
    /// A control law could not be closed around the models.
    Law,
    /// The modal analysis failed.
    Modes,
}

impl Stage {
    /// Stable machine name (the `status` column).
    pub fn name(self) -> &'static str {
        match self {
            Stage::Aircraft => "aircraft_failed",
            Stage::Condition => "condition_failed",
            Stage::Trim => "trim_failed",
            Stage::Linearize => "linearize_failed",
            Stage::Law => "law_failed",
            Stage::Modes => "modes_failed",
        }
    }
}

/// A failure of one condition.
#[derive(Debug, Clone, PartialEq)]
pub struct Failed {
    /// Where.
    pub stage: Stage,
    /// Why, on one line.
    pub message: String,
}

/// One condition: its index and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// Row number, from 0.
    pub index: u64,
    /// The value of each axis ([`Sweep::keys`]): SI for trim keys, file units for file keys.
    pub values: Vec<f64>,
    /// The drawn value of each dispersion ([`Sweep::vary`]), in the file's units.
    pub varied: Vec<f64>,
    /// Sample number within its grid point (0 without samples).
    pub sample: u64,
}

/// What was computed at one condition.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outcome {
    /// The trim, for trimmed conditions.
    pub trim: Option<Trim>,
    /// The modal analysis of each linear model (when asked for).
    pub modes: Vec<ModalAnalysis>,
    /// The flying-qualities assessment (when asked for).
    pub assessment: Option<Assessment>,
    /// The nonlinear model the condition was trimmed with (its controls and states name
    /// the trim's values: a file key may reorder them).
    pub model: Option<Arc<NonlinearModel>>,
    /// Why the condition (or one of its analyses) failed; what was computed before stays.
    pub failure: Option<Failed>,
}

/// An aircraft variant of the sweep, with its nonlinear model (engines out applied).
#[derive(Debug)]
struct Variant {
    aircraft: Result<Aircraft, String>,
    model: Option<Result<Arc<NonlinearModel>, String>>,
}

/// The grid of conditions: the product of axes or a table of cases.
#[derive(Debug, Clone, PartialEq)]
enum Design {
    Grid(Vec<Axis>),
    Cases(Vec<AxisKey>, Vec<Vec<f64>>),
}

/// A sweep, ready to evaluate any range of its rows.
#[derive(Debug)]
pub struct Sweep {
    name: String,
    text: String,
    base_overrides: Vec<(String, String)>,
    base: Option<TrimRequest>,
    units: UnitSystem,
    design: Design,
    vary: Vec<Vary>,
    samples: u64,
    seed: u64,
    analyses: Analyses,
    laws: Vec<Law>,
    cache: HashMap<Vec<u64>, Arc<Variant>>,
    reference: Arc<Variant>,
    keys: Vec<AxisKey>,
}

fn one_line(s: impl std::fmt::Display) -> String {
    s.to_string()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// A number as TOML text that reads back as the same float.
fn toml_number(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{v:.1}")
    } else {
        format!("{v}")
    }
}

impl Sweep {
    /// A sweep of the aircraft file `text` (named `name`, with the overrides
    /// `base_overrides` always applied) over the product of `axes`, at the base trim
    /// condition `base` (`None`: as `modes` does without `--trim`), with `samples` draws of
    /// the dispersions `vary` per grid point (0: no Monte Carlo), the analyses and the
    /// control laws closed before them.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: &str,
        text: &str,
        base_overrides: Vec<(String, String)>,
        base: Option<TrimRequest>,
        axes: Vec<Axis>,
        vary: Vec<Vary>,
        samples: u64,
        seed: u64,
        analyses: Analyses,
        laws: Vec<Law>,
    ) -> Result<Sweep, SweepError> {
        Self::build(
            name,
            text,
            base_overrides,
            base,
            Design::Grid(axes),
            (vary, samples, seed),
            analyses,
            laws,
        )
    }

    /// A sweep of the conditions of a table of cases (`keys` its columns, one condition per
    /// row of `rows`); otherwise as [`Sweep::new`].
    #[allow(clippy::too_many_arguments)]
    pub fn with_cases(
        name: &str,
        text: &str,
        base_overrides: Vec<(String, String)>,
        base: Option<TrimRequest>,
        keys: Vec<AxisKey>,
        rows: Vec<Vec<f64>>,
        vary: Vec<Vary>,
        samples: u64,
        seed: u64,
        analyses: Analyses,
        laws: Vec<Law>,
    ) -> Result<Sweep, SweepError> {
        Self::build(
            name,
            text,
            base_overrides,
            base,
            Design::Cases(keys, rows),
            (vary, samples, seed),
            analyses,
            laws,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn build(
        name: &str,
        text: &str,
        base_overrides: Vec<(String, String)>,
        base: Option<TrimRequest>,
        design: Design,
        (vary, samples, seed): (Vec<Vary>, u64, u64),
        analyses: Analyses,
        laws: Vec<Law>,
    ) -> Result<Sweep, SweepError> {
        let keys = design_keys(&design);
        let mut seen: Vec<String> = Vec::new();
        for k in keys
            .iter()
            .map(AxisKey::name)
            .chain(vary.iter().map(|v| v.key.clone()))
        {
            if seen.contains(&k) {
                return Err(SweepError::Duplicate(k));
            }
            seen.push(k);
        }
        if let Some(b) = &base
            && !b.is_single()
        {
            return Err(SweepError::BaseNotSingle);
        }
        let mut sweep = Sweep {
            name: name.to_string(),
            text: text.to_string(),
            base_overrides,
            base,
            units: UnitSystem::Si,
            design,
            vary,
            samples,
            seed,
            analyses,
            laws,
            cache: HashMap::new(),
            keys: keys.clone(),
            reference: Arc::new(Variant {
                aircraft: Err(String::new()),
                model: None,
            }),
        };
        let reference = sweep.variant(&[]);
        match &reference.aircraft {
            Ok(a) => sweep.units = a.units,
            Err(e) => return Err(SweepError::Aircraft(e.clone())),
        }
        sweep.reference = reference;
        if sweep.vary.is_empty() {
            sweep.fill_cache();
        }
        Ok(sweep)
    }

    /// The axes (columns of the conditions), in order.
    pub fn keys(&self) -> &[AxisKey] {
        &self.keys
    }

    /// The dispersions.
    pub fn vary(&self) -> &[Vary] {
        &self.vary
    }

    /// Samples per grid point (0: no Monte Carlo).
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// The aircraft file's unit system (bare numbers, file keys).
    pub fn units(&self) -> UnitSystem {
        self.units
    }

    /// The analyses.
    pub fn analyses(&self) -> &Analyses {
        &self.analyses
    }

    /// The nonlinear model of the file as given (for the names of controls and states).
    pub fn reference_model(&self) -> Option<&NonlinearModel> {
        self.reference
            .model
            .as_ref()
            .and_then(|m| m.as_ref().ok())
            .map(|m| &**m)
    }

    /// The aircraft file as given (with the base overrides).
    pub fn reference_aircraft(&self) -> Option<&Aircraft> {
        self.reference.aircraft.as_ref().ok()
    }

    /// Whether the conditions are trimmed (a trim axis or a base trim condition, or a file
    /// with only a nonlinear model), rather than linearized from the file's derivatives.
    pub fn trims(&self) -> bool {
        let trim_axis = self.keys().iter().any(|k| matches!(k, AxisKey::Trim(_)));
        let nonlinear_only = self.reference_aircraft().is_some_and(
            |a| matches!(&a.model, crate::aircraft::Model::StateSpace(m) if m.is_empty()),
        );
        trim_axis || self.base.is_some() || nonlinear_only
    }

    /// The number of conditions (grid points × samples), without overflow.
    pub fn len(&self) -> u128 {
        let grid: u128 = match &self.design {
            Design::Grid(axes) => axes
                .iter()
                .map(|a| a.values.len() as u128)
                .fold(1u128, |p, n| p.saturating_mul(n)),
            Design::Cases(_, rows) => rows.len() as u128,
        };
        grid.saturating_mul(u128::from(self.samples.max(1)))
    }

    /// Whether the sweep has no condition.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Condition `index` (below [`Sweep::len`]).
    pub fn condition(&self, index: u64) -> Condition {
        let per = self.samples.max(1);
        let (mut point, sample) = (index / per, index % per);
        let values = match &self.design {
            Design::Grid(axes) => {
                let mut v = vec![0.0; axes.len()];
                for (i, a) in axes.iter().enumerate().rev() {
                    let n = a.values.len() as u64;
                    v[i] = a.values[(point % n) as usize];
                    point /= n;
                }
                v
            }
            Design::Cases(_, rows) => rows[point as usize].clone(),
        };
        let varied = if self.vary.is_empty() {
            Vec::new()
        } else {
            let mut rng = SplitMix64::for_row(self.seed, index);
            self.vary.iter().map(|v| v.sample(&mut rng)).collect()
        };
        Condition {
            index,
            values,
            varied,
            sample,
        }
    }

    /// The file overrides of a condition: (key, value) of its file axes and dispersions.
    fn file_values(&self, c: &Condition) -> Vec<(String, f64)> {
        let mut out: Vec<(String, f64)> = self
            .keys()
            .iter()
            .zip(&c.values)
            .filter_map(|(k, &v)| match k {
                AxisKey::File(name) => Some((name.clone(), v)),
                AxisKey::Trim(_) => None,
            })
            .collect();
        out.extend(
            self.vary
                .iter()
                .map(|v| v.key.clone())
                .zip(c.varied.iter().copied()),
        );
        out
    }

    /// Load the aircraft with these file values.
    fn variant(&self, values: &[(String, f64)]) -> Arc<Variant> {
        let mut overrides = self.base_overrides.clone();
        overrides.extend(values.iter().map(|(k, v)| (k.clone(), toml_number(*v))));
        let aircraft =
            crate::aircraft::parse_with_overrides(&self.name, &self.text, &overrides, "sweep")
                .map_err(one_line);
        let model = match &aircraft {
            Ok(a) if a.nonlinear.is_some() => Some(
                self.base
                    .clone()
                    .unwrap_or_default()
                    .model(a)
                    .map(Arc::new)
                    .map_err(one_line),
            ),
            _ => None,
        };
        Arc::new(Variant { aircraft, model })
    }

    /// Load every distinct file-key combination of the grid once, when there are few.
    fn fill_cache(&mut self) {
        let file_axes: Vec<(String, Vec<f64>)> = match &self.design {
            Design::Grid(axes) => axes
                .iter()
                .filter_map(|a| match &a.key {
                    AxisKey::File(k) => Some((k.clone(), a.values.clone())),
                    AxisKey::Trim(_) => None,
                })
                .collect(),
            Design::Cases(keys, rows) => {
                let idx: Vec<usize> = (0..keys.len())
                    .filter(|&i| matches!(keys[i], AxisKey::File(_)))
                    .collect();
                let mut combos: Vec<Vec<f64>> = Vec::new();
                for r in rows {
                    let c: Vec<f64> = idx.iter().map(|&i| r[i]).collect();
                    if !combos.contains(&c) {
                        combos.push(c);
                        if combos.len() > CACHED_AIRCRAFT {
                            return;
                        }
                    }
                }
                for c in combos {
                    let vals: Vec<(String, f64)> =
                        idx.iter().map(|&i| keys[i].name()).zip(c).collect();
                    let bits = vals.iter().map(|(_, v)| v.to_bits()).collect();
                    let v = self.variant(&vals);
                    self.cache.insert(bits, v);
                }
                return;
            }
        };
        let count: usize = file_axes.iter().map(|(_, v)| v.len()).product();
        if count > CACHED_AIRCRAFT {
            return;
        }
        for mut i in 0..count {
            let mut vals = Vec::with_capacity(file_axes.len());
            for (k, v) in file_axes.iter().rev() {
                vals.push((k.clone(), v[i % v.len()]));
                i /= v.len();
            }
            vals.reverse();
            let bits = vals.iter().map(|(_, v)| v.to_bits()).collect();
            let v = self.variant(&vals);
            self.cache.insert(bits, v);
        }
    }

    /// Evaluate rows `rows` in order, each trim continuing from the previous converged trim
    /// of the same aircraft variant within the range.
    pub fn evaluate(&self, rows: Range<u64>) -> Vec<(Condition, Outcome)> {
        let mut out = Vec::with_capacity((rows.end - rows.start) as usize);
        let mut last: Option<(Arc<Variant>, Trim)> = None;
        let mut current: Option<(Vec<u64>, Arc<Variant>)> = None;
        for index in rows {
            let c = self.condition(index);
            let values = self.file_values(&c);
            let bits: Vec<u64> = values.iter().map(|(_, v)| v.to_bits()).collect();
            let variant = if values.is_empty() {
                self.reference.clone()
            } else if let Some(v) = self.cache.get(&bits) {
                v.clone()
            } else {
                match &current {
                    Some((b, v)) if *b == bits => v.clone(),
                    _ => {
                        let v = self.variant(&values);
                        current = Some((bits, v.clone()));
                        v
                    }
                }
            };
            let start = match &last {
                Some((v, t)) if Arc::ptr_eq(v, &variant) => Some(t),
                _ => None,
            };
            let outcome = self.evaluate_one(&variant, &c, start);
            if let Some(t) = &outcome.trim {
                last = Some((variant.clone(), t.clone()));
            }
            out.push((c, outcome));
        }
        out
    }

    fn evaluate_one(&self, variant: &Variant, c: &Condition, start: Option<&Trim>) -> Outcome {
        let mut outcome = Outcome::default();
        let fail = |mut o: Outcome, stage: Stage, message: String| {
            o.failure = Some(Failed { stage, message });
            o
        };
        let aircraft = match &variant.aircraft {
            Ok(a) => a,
            Err(e) => return fail(outcome, Stage::Aircraft, e.clone()),
        };
        let prepared = if self.trims() {
            match self.trimmed(variant, c, start) {
                Ok(p) => p,
                Err((stage, message)) => return fail(outcome, stage, message),
            }
        } else {
            let opts = ModelOptions {
                units: Some(UnitSystem::Si),
                ..Default::default()
            };
            match prepare_models(aircraft, &opts) {
                Ok(p) => p,
                Err(e) => return fail(outcome, stage_of(&e), one_line(e)),
            }
        };
        let ctx = (!self.laws.is_empty())
            .then(|| prepared.output_context(aircraft, UnitSystem::Si, None, None));
        let PreparedModels {
            mut models,
            airspeed_m_s,
            trim,
            alpha_axes_rad,
            ..
        } = prepared;
        outcome.trim = trim;
        if outcome.trim.is_some() {
            outcome.model = variant
                .model
                .as_ref()
                .and_then(|m| m.as_ref().ok())
                .cloned();
        }
        if let Some(ctx) = &ctx {
            for law in &self.laws {
                match crate::control::close_loops(&models, law, ctx) {
                    Ok(m) => models = m,
                    Err(e) => return fail(outcome, Stage::Law, one_line(e)),
                }
            }
        }
        if self.analyses.modes {
            for m in &models {
                match crate::modes::analyze(m) {
                    Ok(a) => outcome.modes.push(a),
                    Err(e) => return fail(outcome, Stage::Modes, one_line(e)),
                }
            }
        }
        if let Some(request) = &self.analyses.quality {
            let mut r = request.clone();
            r.airspeed_m_s = airspeed_m_s.or(r.airspeed_m_s);
            r.alpha_axes_rad = alpha_axes_rad;
            outcome.assessment = Some(quality::evaluate(aircraft, &models, &r).assessment);
        }
        outcome
    }

    /// Trim and linearize one condition (SI units).
    fn trimmed(
        &self,
        variant: &Variant,
        c: &Condition,
        start: Option<&Trim>,
    ) -> Result<PreparedModels, (Stage, String)> {
        let model = match &variant.model {
            Some(Ok(m)) => m,
            Some(Err(e)) => return Err((Stage::Condition, e.clone())),
            None => {
                return Err((
                    Stage::Condition,
                    format!("{}: the file has no nonlinear model to trim", self.name),
                ));
            }
        };
        let mut request = self.base.clone().unwrap_or_default();
        for (k, &v) in self.keys().iter().zip(&c.values) {
            if let AxisKey::Trim(k) = k {
                k.set(&mut request, v);
            }
        }
        let mut specs = request
            .specs(model, self.units)
            .map_err(|e| (Stage::Condition, one_line(e)))?;
        let spec = match specs.len() {
            1 => specs.pop().expect("one"),
            n => return Err((Stage::Condition, format!("{n} conditions, not one"))),
        };
        prepare_trimmed(model, &spec, UnitSystem::Si, start)
            .map_err(|e| (stage_of(&e), one_line(e)))
    }
}

fn stage_of(e: &ConditionError) -> Stage {
    match e {
        ConditionError::Trim(_) => Stage::Trim,
        ConditionError::TrimLinearization(_) | ConditionError::NonFinite { .. } => Stage::Linearize,
        _ => Stage::Condition,
    }
}

fn design_keys(d: &Design) -> Vec<AxisKey> {
    match d {
        Design::Grid(axes) => axes.iter().map(|a| a.key.clone()).collect(),
        Design::Cases(keys, _) => keys.clone(),
    }
}
