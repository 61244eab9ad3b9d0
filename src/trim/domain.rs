//! Whether a trim lies where the aerodynamic data hold: inside every table's breakpoints,
//! within the declared `[limits]`, and, for Durham's derivative model (a first-order
//! expansion about its reference, eq. 6.3), near that reference.

use serde::Serialize;

use super::Trim;
use crate::aero::buildup::{BoundTable, VARIABLE_NAMES, Var};
use crate::aero::{AeroModel, AirData};
use crate::dynamics::{NonlinearModel, P, Q, R};
use crate::propulsion::ThrustModel;

/// Angle of attack from the reference beyond which the derivative model's linear
/// aerodynamics are taken as extrapolated (rad): 10°, about where the lift curves of
/// conventional wings stop being straight.
pub const DERIVATIVE_ALPHA_RANGE_RAD: f64 = 10.0 * std::f64::consts::PI / 180.0;

/// Relative change of the compressibility factor √|1 − M²| (Prandtl–Glauert below Mach 1,
/// Ackeret above; lift-curve slopes scale with its inverse) between the reference and the
/// trim beyond which the derivative model is taken as extrapolated in Mach: 10 %.
/// For Durham's A-4 (M_Ref = 0.4) the band is M = 0 to 0.56.
pub const DERIVATIVE_COMPRESSIBILITY_CHANGE: f64 = 0.1;

/// The change of the compressibility factor from `reference_mach` to `mach`, as the ratio
/// √|1 − M_Ref²| / √|1 − M²| − 1 (infinite across Mach 1).
pub fn compressibility_change(mach: f64, reference_mach: f64) -> f64 {
    if (mach < 1.0) != (reference_mach < 1.0) {
        return f64::INFINITY;
    }
    let factor = |m: f64| (1.0 - m * m).abs().sqrt();
    factor(reference_mach) / factor(mach) - 1.0
}

/// A trim outside the domain of the aerodynamic data. The numbers are still the model's,
/// but the model no longer describes the airplane there.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TrimWarning {
    /// A table input lies outside the tables' breakpoints (the tables clamped or
    /// extrapolated it). Tables sharing the input and the breakpoint range are listed in
    /// one warning.
    OutsideTable {
        /// The tables' names in the file.
        tables: Vec<String>,
        /// The variable feeding the input (its name carries its unit).
        input: String,
        /// Its value at the trim.
        value: f64,
        /// Lowest breakpoint.
        low: f64,
        /// Highest breakpoint.
        high: f64,
    },
    /// The angle of attack is beyond the declared `limits.alpha_min_deg`/`alpha_max_deg`.
    AlphaBeyondLimit {
        /// Angle of attack at the trim (rad).
        alpha_rad: f64,
        /// The limit passed (rad).
        limit_rad: f64,
    },
    /// The lift coefficient exceeds the declared `limits.CL_max`.
    LiftBeyondMaximum {
        /// C_L at the trim.
        cl: f64,
        /// The declared C_L,max.
        cl_max: f64,
    },
    /// The Mach number exceeds the declared `limits.mach_max`.
    MachBeyondLimit {
        /// Mach number at the trim.
        mach: f64,
        /// The declared highest Mach number.
        mach_max: f64,
    },
    /// A derivative model trimmed more than [`DERIVATIVE_ALPHA_RANGE_RAD`] from its
    /// reference angle of attack.
    AlphaFarFromReference {
        /// Angle of attack from the reference (rad).
        alpha_rad: f64,
    },
    /// A derivative model trimmed at a Mach number where the compressibility factor differs
    /// from the reference's by more than [`DERIVATIVE_COMPRESSIBILITY_CHANGE`].
    MachFarFromReference {
        /// Mach number at the trim.
        mach: f64,
        /// The reference Mach number of the derivatives.
        reference_mach: f64,
    },
}

impl std::fmt::Display for TrimWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TrimWarning::OutsideTable {
                tables,
                input,
                value,
                low,
                high,
            } => write!(
                f,
                "{input} = {value:.4} is outside the breakpoints [{low}, {high}] of {} `{}`; \
                 the trim uses extrapolated data",
                if tables.len() == 1 { "table" } else { "tables" },
                tables.join("`, `")
            ),
            TrimWarning::AlphaBeyondLimit {
                alpha_rad,
                limit_rad,
            } => write!(
                f,
                "alpha = {:.2} deg is beyond the declared limit {:.2} deg (limits)",
                alpha_rad.to_degrees(),
                limit_rad.to_degrees()
            ),
            TrimWarning::LiftBeyondMaximum { cl, cl_max } => write!(
                f,
                "C_L = {cl:.3} exceeds the declared maximum lift coefficient {cl_max} \
                 (limits.CL_max): the airplane is stalled"
            ),
            TrimWarning::MachBeyondLimit { mach, mach_max } => write!(
                f,
                "Mach {mach:.3} is beyond the declared limit {mach_max} (limits.mach_max)"
            ),
            TrimWarning::AlphaFarFromReference { alpha_rad } => write!(
                f,
                "alpha is {:.2} deg from the reference of the derivatives (more than {:.0} \
                 deg): the linear aerodynamics are extrapolated",
                alpha_rad.to_degrees(),
                DERIVATIVE_ALPHA_RANGE_RAD.to_degrees()
            ),
            TrimWarning::MachFarFromReference {
                mach,
                reference_mach,
            } => write!(
                f,
                "Mach {mach:.3} is far from the reference Mach {reference_mach:.3} of the \
                 derivatives (the compressibility factor √|1 − M²| changes by {:.0} %, more \
                 than {:.0} %): they are extrapolated",
                100.0 * compressibility_change(*mach, *reference_mach).abs(),
                100.0 * DERIVATIVE_COMPRESSIBILITY_CHANGE
            ),
        }
    }
}

/// Every way the trim `t` of `model` leaves the domain of its aerodynamic data.
pub fn check(model: &NonlinearModel, t: &Trim) -> Vec<TrimWarning> {
    let mut out = Vec::new();
    let env = &model.envelope;
    if let Some(lo) = env.alpha_min_rad.filter(|lo| t.alpha_rad < *lo) {
        out.push(TrimWarning::AlphaBeyondLimit {
            alpha_rad: t.alpha_rad,
            limit_rad: lo,
        });
    }
    if let Some(hi) = env.alpha_max_rad.filter(|hi| t.alpha_rad > *hi) {
        out.push(TrimWarning::AlphaBeyondLimit {
            alpha_rad: t.alpha_rad,
            limit_rad: hi,
        });
    }
    if let Some(cl_max) = env.cl_max.filter(|m| t.cl > *m) {
        out.push(TrimWarning::LiftBeyondMaximum { cl: t.cl, cl_max });
    }
    if let Some(mach_max) = env.mach_max.filter(|m| t.mach > *m) {
        out.push(TrimWarning::MachBeyondLimit {
            mach: t.mach,
            mach_max,
        });
    }
    match &model.aero {
        AeroModel::Derivatives(d) => {
            // Body axes of the derivative model are the reference stability axes: α is
            // the departure from the reference.
            if t.alpha_rad.abs() > DERIVATIVE_ALPHA_RANGE_RAD {
                out.push(TrimWarning::AlphaFarFromReference {
                    alpha_rad: t.alpha_rad,
                });
            }
            let change = compressibility_change(t.mach, d.mach_ref);
            if change.is_nan() || change.abs() > DERIVATIVE_COMPRESSIBILITY_CHANGE {
                out.push(TrimWarning::MachFarFromReference {
                    mach: t.mach,
                    reference_mach: d.mach_ref,
                });
            }
        }
        AeroModel::BuildUp(b) => outside_tables(model, t, b.tables().iter(), &mut out),
    }
    // Engine tables (e.g. the F-16's thrust vs Mach and altitude).
    let engine_tables = model.engines.iter().flat_map(|e| match &e.thrust {
        ThrustModel::Table { table } => vec![table.as_ref()],
        ThrustModel::StevensLewis { idle, mil, max, .. } => {
            vec![idle.as_ref(), mil.as_ref(), max.as_ref()]
        }
        _ => Vec::new(),
    });
    outside_tables(model, t, engine_tables, &mut out);
    out
}

/// An [`TrimWarning::OutsideTable`] for every input of `tables` outside its breakpoints,
/// tables sharing the input and the range merged into one warning.
fn outside_tables<'a>(
    model: &NonlinearModel,
    t: &Trim,
    tables: impl Iterator<Item = &'a BoundTable>,
    out: &mut Vec<TrimWarning>,
) {
    let a = air_data(model, t);
    for bound in tables {
        for (k, var) in bound.inputs.iter().enumerate() {
            let Some(bp) = bound.table.breakpoints.get(k) else {
                continue;
            };
            let (Some(&low), Some(&high)) = (bp.first(), bp.last()) else {
                continue;
            };
            let value = var.value(&a, &t.controls);
            if (low..=high).contains(&value) {
                continue;
            }
            let input = input_name(*var, model);
            let name = bound.table.name.clone();
            match out.iter_mut().find(|w| {
                matches!(w, TrimWarning::OutsideTable { input: i, low: l, high: h, .. }
                    if *i == input && *l == low && *h == high)
            }) {
                Some(TrimWarning::OutsideTable { tables, .. }) => {
                    if !tables.contains(&name) {
                        tables.push(name);
                    }
                }
                _ => out.push(TrimWarning::OutsideTable {
                    tables: vec![name],
                    input,
                    value,
                    low,
                    high,
                }),
            }
        }
    }
}

/// The name of a table input as the file spells it (controls by name, with their unit).
fn input_name(var: Var, model: &NonlinearModel) -> String {
    match var {
        Var::Control { index, scale } => {
            let name = model
                .controls
                .get(index)
                .map_or_else(|| format!("control {index}"), |c| c.name.clone());
            if scale == 1.0 {
                name
            } else if (scale - 1f64.to_degrees()).abs() <= 1e-9 * scale.abs() {
                format!("{name} (deg)")
            } else {
                format!("{scale} × {name}")
            }
        }
        other => VARIABLE_NAMES
            .iter()
            .find(|n| Var::builtin(n) == Some(other))
            .map_or_else(|| format!("{other:?}"), |n| (*n).to_string()),
    }
}

/// The air data of the trim, as the aerodynamics saw them.
fn air_data(model: &NonlinearModel, t: &Trim) -> AirData {
    let e = &t.evaluation;
    AirData {
        airspeed_m_s: e.airspeed_m_s,
        alpha_rad: e.alpha_rad,
        beta_rad: e.beta_rad,
        alpha_dot_rad_s: e.alpha_dot_rad_s,
        p: t.state[P],
        q: t.state[Q],
        r: t.state[R],
        mach: e.mach,
        altitude_m: t.altitude_m,
        qbar_pa: e.qbar_pa,
        density_kg_m3: e.density_kg_m3,
        span_m: model.geometry.span_m,
        chord_m: model.geometry.chord_m,
    }
}
