//! A build-up of breakpoint tables and state/control factors given as data (the format of
//! the Stevens & Lewis F-16): each coefficient is a sum of terms gain × Π factors × Π tables.

use serde::Serialize;

use super::{AirData, BodyCoefficients};
use crate::tables::{Cell, MAX_INPUTS, Table, TableError};

mod plan;

/// Shared table inputs located once per evaluation, at most this many (more: none shared).
const MAX_SHARED: usize = 64;

/// A variable that a table input or a term factor may name. Names carry their unit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Var {
    /// Angle of attack α (rad).
    AlphaRad,
    /// Angle of attack α (deg).
    AlphaDeg,
    /// Sideslip β (rad).
    BetaRad,
    /// Sideslip β (deg).
    BetaDeg,
    /// |β| (rad).
    AbsBetaRad,
    /// |β| (deg).
    AbsBetaDeg,
    /// sign(β): +1 for β ≥ 0, −1 otherwise (for tables tabulated in |β| and odd in β).
    SignBeta,
    /// p̂ = p b/(2V).
    Phat,
    /// q̂ = q c̄/(2V).
    Qhat,
    /// r̂ = r b/(2V).
    Rhat,
    /// α̇̂ = α̇ c̄/(2V).
    AlphaDotHat,
    /// Mach number M.
    Mach,
    /// Geometric altitude h (m).
    AltitudeM,
    /// Geometric altitude h (ft).
    AltitudeFt,
    /// True airspeed V (m/s).
    AirspeedMs,
    /// True airspeed V (ft/s).
    AirspeedFts,
    /// Control `i` (radians for surfaces, fraction for throttles) times `scale`.
    Control {
        /// Position of the control in the control vector.
        index: usize,
        /// Factor applied to the internal value (e.g. 180/π for a table in degrees).
        scale: f64,
    },
}

/// Names of the built-in variables, for documentation and did-you-mean suggestions.
pub const VARIABLE_NAMES: [&str; 16] = [
    "alpha_rad",
    "alpha_deg",
    "beta_rad",
    "beta_deg",
    "abs_beta_rad",
    "abs_beta_deg",
    "sign_beta",
    "phat",
    "qhat",
    "rhat",
    "alpha_dot_hat",
    "mach",
    "altitude_m",
    "altitude_ft",
    "airspeed_m_s",
    "airspeed_ft_s",
];

impl Var {
    /// The built-in variable with this name (controls are resolved by the loader).
    pub fn builtin(name: &str) -> Option<Var> {
        Some(match name {
            "alpha_rad" => Var::AlphaRad,
            "alpha_deg" => Var::AlphaDeg,
            "beta_rad" => Var::BetaRad,
            "beta_deg" => Var::BetaDeg,
            "abs_beta_rad" => Var::AbsBetaRad,
            "abs_beta_deg" => Var::AbsBetaDeg,
            "sign_beta" => Var::SignBeta,
            "phat" => Var::Phat,
            "qhat" => Var::Qhat,
            "rhat" => Var::Rhat,
            "alpha_dot_hat" => Var::AlphaDotHat,
            "mach" => Var::Mach,
            "altitude_m" => Var::AltitudeM,
            "altitude_ft" => Var::AltitudeFt,
            "airspeed_m_s" => Var::AirspeedMs,
            "airspeed_ft_s" => Var::AirspeedFts,
            _ => return None,
        })
    }

    /// Value of the variable.
    pub fn value(self, a: &AirData, controls: &[f64]) -> f64 {
        let v = a.airspeed_m_s;
        match self {
            Var::AlphaRad => a.alpha_rad,
            Var::AlphaDeg => a.alpha_rad.to_degrees(),
            Var::BetaRad => a.beta_rad,
            Var::BetaDeg => a.beta_rad.to_degrees(),
            Var::AbsBetaRad => a.beta_rad.abs(),
            Var::AbsBetaDeg => a.beta_rad.abs().to_degrees(),
            Var::SignBeta => {
                if a.beta_rad >= 0.0 {
                    1.0
                } else {
                    -1.0
                }
            }
            Var::Phat => a.p * a.span_m / (2.0 * v),
            Var::Qhat => a.q * a.chord_m / (2.0 * v),
            Var::Rhat => a.r * a.span_m / (2.0 * v),
            Var::AlphaDotHat => a.alpha_dot_rad_s * a.chord_m / (2.0 * v),
            Var::Mach => a.mach,
            Var::AltitudeM => a.altitude_m,
            Var::AltitudeFt => a.altitude_m / crate::units::FOOT,
            Var::AirspeedMs => v,
            Var::AirspeedFts => v / crate::units::FOOT,
            Var::Control { index, scale } => controls.get(index).copied().unwrap_or(0.0) * scale,
        }
    }
}

/// A table with the variables feeding its inputs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundTable {
    /// The breakpoint table.
    pub table: Table,
    /// The variable feeding each input, in the table's input order.
    pub inputs: Vec<Var>,
}

impl BoundTable {
    /// Evaluate with the inputs taken from the air data and controls.
    pub fn eval(&self, a: &AirData, controls: &[f64]) -> Result<f64, TableError> {
        let mut x = [0.0; 8];
        let d = self.inputs.len().min(8);
        for (k, var) in self.inputs.iter().take(8).enumerate() {
            x[k] = var.value(a, controls);
        }
        if self.inputs.len() > 8 {
            let xs: Vec<f64> = self.inputs.iter().map(|v| v.value(a, controls)).collect();
            return self.table.eval(&xs);
        }
        self.table.eval(&x[..d])
    }

    /// This table and `other` at this condition, their inputs located once when the two
    /// share their variables, breakpoints and edge policy (the engine's thrust tables): the
    /// same values as two calls of [`BoundTable::eval`].
    pub fn eval_pair(
        &self,
        other: &BoundTable,
        a: &AirData,
        controls: &[f64],
    ) -> Result<(f64, f64), TableError> {
        let (s, o) = (&self.table, &other.table);
        let same_grid = self.inputs.len() == 2
            && s.dimension() == 2
            && s.edge == o.edge
            && self.inputs == other.inputs
            && s.breakpoints == o.breakpoints;
        let located = same_grid
            .then(|| {
                let c0 = s.try_locate(0, self.inputs[0].value(a, controls))?;
                Some((c0, s.try_locate(1, self.inputs[1].value(a, controls))?))
            })
            .flatten();
        Ok(match located {
            // Not located (the reason comes from evaluating the tables one by one).
            None => (self.eval(a, controls)?, other.eval(a, controls)?),
            Some((c0, c1)) => (s.interpolate(&[c0, c1]), o.interpolate(&[c0, c1])),
        })
    }
}

/// One term of a coefficient: gain × Π factors × Π tables.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Term {
    /// Constant factor of the term.
    pub gain: f64,
    /// Variables multiplying the term (e.g. q̂ for a damping term C_m_q(α) q̂).
    pub factors: Vec<Var>,
    /// Indices into [`BuildUp::tables`].
    pub tables: Vec<usize>,
}

/// Axes of the force coefficients of a build-up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ForceAxes {
    /// CX, CY, CZ along the body axes.
    Body,
    /// CD, CY, CL: drag and lift along and normal to the projection of the velocity on the
    /// plane of symmetry (stability axes); CY along body y.
    Stability,
}

/// Coefficients as sums of terms (index order CX|CD, CY, CZ|CL, Cl, Cm, Cn). Build it
/// with [`BuildUp::new`], which finds the inputs the tables share and compiles the terms for
/// evaluation; read it with [`BuildUp::tables`], [`BuildUp::axes`] and [`BuildUp::terms`]
/// (a changed build-up is a new one).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BuildUp {
    /// The breakpoint tables the terms refer to by index.
    tables: Vec<BoundTable>,
    /// Axes of the force coefficients: body (C_X, C_Z) or stability (C_D, C_L).
    axes: ForceAxes,
    /// Terms of the six coefficients; an empty list is a zero coefficient.
    coefficients: [Vec<Term>; 6],
    /// For each table, for each input, its shared input (empty: nothing shared).
    #[serde(skip)]
    shared: Vec<Vec<usize>>,
    /// Whether any term depends on α̇.
    #[serde(skip)]
    alpha_dot: bool,
    /// The build-up compiled for evaluation (none: evaluated term by term).
    #[serde(skip)]
    plan: Option<plan::Plan>,
}

/// The shared inputs of tables: inputs fed by the same variable, with the same breakpoints
/// and an edge policy that never fails (the located cell is then the same), are one; an
/// empty list when there are more than [`MAX_SHARED`] or a table has more than
/// [`MAX_INPUTS`] inputs.
fn shared_inputs(tables: &[BoundTable]) -> Vec<Vec<usize>> {
    let mut keys: Vec<(Var, &[f64], crate::tables::Edge)> = Vec::new();
    let mut out = Vec::with_capacity(tables.len());
    for t in tables {
        if t.inputs.len() > MAX_INPUTS || t.table.dimension() != t.inputs.len() {
            return Vec::new();
        }
        let mut groups = Vec::with_capacity(t.inputs.len());
        for (k, &var) in t.inputs.iter().enumerate() {
            let key = (var, t.table.breakpoints[k].as_slice(), t.table.edge);
            let found = (t.table.edge != crate::tables::Edge::Error)
                .then(|| keys.iter().position(|k| *k == key))
                .flatten();
            groups.push(found.unwrap_or_else(|| {
                keys.push(key);
                keys.len() - 1
            }));
        }
        out.push(groups);
    }
    if keys.len() > MAX_SHARED {
        return Vec::new();
    }
    out
}

impl BuildUp {
    /// A build-up of `tables` and the terms of the six `coefficients`, force coefficients
    /// along `axes`.
    pub fn new(tables: Vec<BoundTable>, axes: ForceAxes, coefficients: [Vec<Term>; 6]) -> Self {
        let uses = |v: &Var| *v == Var::AlphaDotHat;
        let alpha_dot = coefficients
            .iter()
            .flatten()
            .any(|t| t.factors.iter().any(uses))
            || tables.iter().any(|t| t.inputs.iter().any(uses));
        let shared = shared_inputs(&tables);
        BuildUp {
            plan: plan::Plan::new(&tables, &shared, &coefficients),
            shared,
            tables,
            axes,
            coefficients,
            alpha_dot,
        }
    }

    /// The breakpoint tables the terms refer to by index.
    pub fn tables(&self) -> &[BoundTable] {
        &self.tables
    }

    /// Axes of the force coefficients: body (C_X, C_Z) or stability (C_D, C_L).
    pub fn axes(&self) -> ForceAxes {
        self.axes
    }

    /// Terms of the six coefficients (index order CX|CD, CY, CZ|CL, Cl, Cm, Cn).
    pub fn terms(&self) -> &[Vec<Term>; 6] {
        &self.coefficients
    }

    /// Whether any term depends on α̇ (then the equations of motion are implicit in α̇).
    pub fn uses_alpha_dot(&self) -> bool {
        self.alpha_dot
    }

    /// Table `ti` at this condition, each shared input located once per evaluation
    /// (`cells`): the same value as [`BoundTable::eval`].
    fn eval_table(
        &self,
        ti: usize,
        a: &AirData,
        controls: &[f64],
        cells: &mut [Option<Cell>; MAX_SHARED],
    ) -> Result<f64, TableError> {
        let t = &self.tables[ti];
        let Some(groups) = self.shared.get(ti) else {
            return t.eval(a, controls);
        };
        let mut cell = |k: usize, g: usize| -> Result<Cell, TableError> {
            match cells[g] {
                Some(c) => Ok(c),
                None => {
                    let c = t.table.locate(k, t.inputs[k].value(a, controls))?;
                    cells[g] = Some(c);
                    Ok(c)
                }
            }
        };
        // One and two inputs (every bundled table) without the work array.
        match *groups.as_slice() {
            [g0] => Ok(t.table.interpolate(&[cell(0, g0)?])),
            [g0, g1] => {
                let c0 = cell(0, g0)?;
                Ok(t.table.interpolate(&[c0, cell(1, g1)?]))
            }
            _ => {
                let mut located = [(0usize, 0f64, false); MAX_INPUTS];
                for (k, &g) in groups.iter().enumerate() {
                    located[k] = cell(k, g)?;
                }
                Ok(t.table.interpolate(&located[..groups.len()]))
            }
        }
    }

    /// The first table input outside its breakpoints at this condition, as (table, input
    /// index, value, lowest, highest): where a table with `edge = "linear"` or `"clamp"`
    /// extrapolates or holds its edge instead of using data.
    pub fn outside_data(
        &self,
        a: &AirData,
        controls: &[f64],
    ) -> Option<(String, usize, f64, f64, f64)> {
        for t in &self.tables {
            for (k, var) in t.inputs.iter().enumerate() {
                let bp = &t.table.breakpoints[k];
                let x = var.value(a, controls);
                let (lo, hi) = (bp[0], bp[bp.len() - 1]);
                if bp.len() > 1 && (x < lo || x > hi) {
                    return Some((t.table.name.clone(), k, x, lo, hi));
                }
            }
        }
        None
    }

    /// Evaluate the build-up and express it in body axes.
    pub fn coefficients(
        &self,
        a: &AirData,
        controls: &[f64],
    ) -> Result<BodyCoefficients, TableError> {
        let c = match self
            .plan
            .as_ref()
            .and_then(|p| p.eval(&self.tables, a, controls))
        {
            Some(c) => c,
            None => self.coefficients_by_term(a, controls)?,
        };
        Ok(self.in_body_axes(c, a))
    }

    /// The six coefficients in the build-up's axes, term by term (each shared input located
    /// once, each table interpolated once): the definition that the compiled plan follows.
    fn coefficients_by_term(&self, a: &AirData, controls: &[f64]) -> Result<[f64; 6], TableError> {
        let mut c = [0.0; 6];
        let mut table_values: [Option<f64>; 32] = [None; 32];
        let mut cells: [Option<Cell>; MAX_SHARED] = [None; MAX_SHARED];
        for (k, terms) in self.coefficients.iter().enumerate() {
            let mut sum = 0.0;
            for term in terms {
                let mut v = term.gain;
                for f in &term.factors {
                    v *= f.value(a, controls);
                }
                if v == 0.0 {
                    continue;
                }
                for &ti in &term.tables {
                    let tv = match table_values.get(ti).copied().flatten() {
                        Some(x) => x,
                        None => {
                            let x = self.eval_table(ti, a, controls, &mut cells)?;
                            if ti < table_values.len() {
                                table_values[ti] = Some(x);
                            }
                            x
                        }
                    };
                    v *= tv;
                }
                sum += v;
            }
            c[k] = sum;
        }
        Ok(c)
    }

    /// Coefficients in the build-up's axes (index order CX|CD, CY, CZ|CL, Cl, Cm, Cn) in body
    /// axes.
    fn in_body_axes(&self, c: [f64; 6], a: &AirData) -> BodyCoefficients {
        let (cx, cz) = match self.axes {
            ForceAxes::Body => (c[0], c[2]),
            ForceAxes::Stability => {
                let (s, co) = a.alpha_rad.sin_cos();
                let (cd, cl) = (c[0], c[2]);
                (-cd * co + cl * s, -cd * s - cl * co)
            }
        };
        BodyCoefficients {
            cx,
            cy: c[1],
            cz,
            c_roll: c[3],
            cm: c[4],
            cn: c[5],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tables::Edge;

    fn air(alpha_deg: f64, beta_deg: f64) -> AirData {
        AirData {
            airspeed_m_s: 150.0,
            alpha_rad: alpha_deg.to_radians(),
            beta_rad: beta_deg.to_radians(),
            alpha_dot_rad_s: 0.0,
            p: 0.1,
            q: 0.05,
            r: -0.02,
            mach: 0.45,
            altitude_m: 3000.0,
            qbar_pa: 1e4,
            density_kg_m3: 0.9,
            span_m: 9.0,
            chord_m: 3.0,
        }
    }

    fn table(name: &str, bps: Vec<Vec<f64>>, edge: Edge, inputs: Vec<Var>) -> BoundTable {
        let n: usize = bps.iter().map(Vec::len).product();
        let values = (0..n)
            .map(|i| ((i * 7919) % 113) as f64 * 0.01 - 0.5)
            .collect();
        BoundTable {
            table: Table::new(name, bps, values, edge).unwrap(),
            inputs,
        }
    }

    /// A pair on different grids is evaluated one by one, failing where either fails; on
    /// one grid each value is its table's.
    #[test]
    fn a_pair_of_tables_fails_where_either_does() {
        let alpha = vec![0.0, 10.0];
        let grid = vec![alpha.clone(), vec![-1.0, 1.0]];
        let inputs = vec![Var::AlphaDeg, Var::Mach];
        let strict = table("s", vec![alpha.clone()], Edge::Error, vec![Var::AlphaDeg]);
        let loose = table("l", vec![alpha], Edge::Linear, vec![Var::AlphaDeg]);
        let mut two = table("t", grid.clone(), Edge::Linear, inputs.clone());
        two.table.values = vec![1.0, 2.0, 3.0, 5.0];
        let other = table("o", grid, Edge::Linear, inputs);
        let a = air(15.0, 0.0);
        assert!(loose.eval_pair(&strict, &a, &[]).is_err());
        assert!(strict.eval_pair(&loose, &a, &[]).is_err());
        let each = (loose.eval(&a, &[]).unwrap(), loose.eval(&a, &[]).unwrap());
        assert_eq!(loose.eval_pair(&loose, &a, &[]).unwrap(), each);
        let each = (two.eval(&a, &[]).unwrap(), other.eval(&a, &[]).unwrap());
        assert_eq!(two.eval_pair(&other, &a, &[]).unwrap(), each);
        assert!(each.0 != each.1);
        // A single breakpoint in an input.
        let grid = vec![vec![0.3], vec![-5.0, 5.0, 20.0]];
        let inputs = vec![Var::Mach, Var::AlphaDeg];
        let mut one = table("1", grid.clone(), Edge::Linear, inputs.clone());
        one.table.values = vec![1.0, 2.0, 4.0];
        let mut other = table("2", grid, Edge::Linear, inputs);
        other.table.values = vec![-1.0, 0.5, 3.0];
        let each = (one.eval(&a, &[]).unwrap(), other.eval(&a, &[]).unwrap());
        assert_eq!(one.eval_pair(&other, &a, &[]).unwrap(), each);
        // α = 15° is 2/3 of the way from 5° to 20°.
        assert!((each.0 - 10.0 / 3.0).abs() < 1e-15 && (each.1 - 13.0 / 6.0).abs() < 1e-15);
    }

    /// Tables with a single breakpoint in an input (constant in it) go through the general
    /// interpolation, and the plan still gives the terms' values.
    #[test]
    fn single_breakpoint_inputs_in_the_plan() {
        let alpha: Vec<f64> = (0..6).map(|i| -5.0 + 4.0 * i as f64).collect();
        let tables = vec![
            table("flat", vec![vec![3.0]], Edge::Error, vec![Var::AlphaDeg]),
            table("a", vec![alpha.clone()], Edge::Clamp, vec![Var::AlphaDeg]),
            table(
                "b",
                vec![vec![0.0], alpha.clone()],
                Edge::Linear,
                vec![Var::Mach, Var::AlphaDeg],
            ),
            table(
                "c",
                vec![alpha.clone(), vec![0.2]],
                Edge::Linear,
                vec![Var::AlphaDeg, Var::Mach],
            ),
        ];
        let term = |t: usize| Term {
            gain: 2.0,
            factors: vec![Var::Phat],
            tables: vec![t, 1],
        };
        let coefficients = [
            vec![term(0)],
            vec![term(1)],
            vec![term(2)],
            vec![term(3)],
            vec![],
            vec![term(2), term(3)],
        ];
        let b = BuildUp::new(tables, ForceAxes::Body, coefficients);
        let plan = b.plan.as_ref().unwrap();
        for al in [-9.0, -5.0, 0.5, 7.0, 15.0, 30.0] {
            let a = air(al, 0.0);
            let got = plan.eval(&b.tables, &a, &[]).unwrap();
            assert_eq!(got, b.coefficients_by_term(&a, &[]).unwrap(), "{al}");
            assert!(got.iter().filter(|c| **c != 0.0).count() >= 4, "{got:?}");
        }
    }

    /// A table that refuses to extrapolate fails the same way through the plan, and only
    /// when a term needs it; a three-input table is evaluated term by term.
    #[test]
    fn the_plan_fails_where_the_terms_do_and_falls_back_for_three_inputs() {
        let alpha: Vec<f64> = (0..5).map(|i| 5.0 * i as f64).collect();
        let tables = vec![
            table(
                "lift",
                vec![alpha.clone()],
                Edge::Linear,
                vec![Var::AlphaDeg],
            ),
            table(
                "damp",
                vec![alpha.clone()],
                Edge::Error,
                vec![Var::AlphaDeg],
            ),
        ];
        let term = |t: usize, factors: Vec<Var>| Term {
            gain: 1.0,
            factors,
            tables: vec![t],
        };
        let coefficients = [
            vec![],
            vec![],
            vec![term(0, vec![])],
            vec![],
            vec![term(1, vec![Var::Qhat])],
            vec![],
        ];
        let b = BuildUp::new(tables, ForceAxes::Stability, coefficients);
        let plan = b.plan.as_ref().unwrap();
        let mut a = air(25.0, 0.0);
        assert_eq!(plan.eval(&b.tables, &a, &[]), None);
        assert_eq!(
            b.coefficients(&a, &[]),
            Err(TableError::OutOfRange {
                table: "damp".to_string(),
                input: 0,
                value: 25.0f64.to_radians().to_degrees(),
                lo: 0.0,
                hi: 20.0
            })
        );
        // With q = 0 the damping table is not needed: the plan gives way, the terms succeed.
        a.q = 0.0;
        assert_eq!(plan.eval(&b.tables, &a, &[]), None);
        let c = b.coefficients(&a, &[]).unwrap();
        assert_eq!(c.cm, 0.0);
        assert_eq!(
            Ok(c),
            b.coefficients_by_term(&a, &[])
                .map(|c| b.in_body_axes(c, &a))
        );
        // Inside the data the plan and the terms agree.
        (a.q, a.alpha_rad) = (0.05, 12.0f64.to_radians());
        let got = plan.eval(&b.tables, &a, &[]).unwrap();
        assert_eq!(got, b.coefficients_by_term(&a, &[]).unwrap());
        assert!(got[2] != 0.0 && got[4] != 0.0);
        a.alpha_rad = f64::NAN;
        assert_eq!(plan.eval(&b.tables, &a, &[]), None);
        assert!(matches!(
            b.coefficients(&a, &[]),
            Err(TableError::InputNotFinite { .. })
        ));

        let three = vec![table(
            "cube",
            vec![alpha.clone(), vec![-10.0, 10.0], vec![0.0, 1.0]],
            Edge::Linear,
            vec![Var::AlphaDeg, Var::BetaDeg, Var::Mach],
        )];
        let coefficients = [
            vec![term(0, vec![])],
            vec![],
            vec![],
            vec![],
            vec![],
            vec![],
        ];
        let b = BuildUp::new(three, ForceAxes::Body, coefficients);
        assert!(b.plan.is_none());
        let a = air(7.0, 3.0);
        let direct = b.tables[0].eval(&a, &[]).unwrap();
        assert_eq!(b.coefficients(&a, &[]).unwrap().cx, direct);
    }

    /// Shared inputs change nothing: each coefficient equals the sum of its terms with
    /// every table evaluated on its own, bit for bit, inside, at and outside the data.
    #[test]
    fn shared_inputs_give_each_table_its_own_value() {
        let alpha: Vec<f64> = (0..12).map(|i| -10.0 + 5.0 * i as f64).collect();
        let beta = vec![-30.0, -10.0, 0.0, 10.0, 30.0];
        let tables = vec![
            table("a", vec![alpha.clone()], Edge::Linear, vec![Var::AlphaDeg]),
            table("b", vec![alpha.clone()], Edge::Linear, vec![Var::AlphaDeg]),
            table("c", vec![alpha.clone()], Edge::Clamp, vec![Var::AlphaDeg]),
            table(
                "d",
                vec![beta.clone(), alpha.clone()],
                Edge::Linear,
                vec![Var::BetaDeg, Var::AlphaDeg],
            ),
            table(
                "e",
                vec![beta.clone(), alpha.clone()],
                Edge::Linear,
                vec![Var::AbsBetaDeg, Var::AlphaDeg],
            ),
        ];
        let shared = shared_inputs(&tables);
        // a, b and d's α are one input; c (clamped) and e's |β| are their own.
        assert_eq!(
            shared,
            vec![vec![0], vec![0], vec![1], vec![2, 0], vec![3, 0]]
        );
        let term = |t: usize, factors: Vec<Var>| Term {
            gain: 1.0 + t as f64,
            factors,
            tables: vec![t],
        };
        let coefficients = [
            vec![term(0, vec![]), term(3, vec![Var::Qhat])],
            vec![term(1, vec![])],
            vec![term(2, vec![]), term(4, vec![])],
            vec![term(3, vec![]), term(0, vec![Var::Phat])],
            vec![term(4, vec![Var::Rhat])],
            vec![],
        ];
        let b = BuildUp::new(tables, ForceAxes::Body, coefficients);
        for (al, be) in [(3.3, 4.0), (-10.0, 0.0), (47.5, -35.0), (-12.0, 31.0)] {
            let a = air(al, be);
            let got = b.coefficients(&a, &[]).unwrap();
            let direct = |k: usize| -> f64 {
                b.coefficients[k]
                    .iter()
                    .map(|t| {
                        let f: f64 = t.factors.iter().map(|v| v.value(&a, &[])).product();
                        let tv: f64 = t
                            .tables
                            .iter()
                            .map(|&i| b.tables[i].eval(&a, &[]).unwrap())
                            .product();
                        t.gain * f * tv
                    })
                    .sum()
            };
            assert_eq!(
                [got.cx, got.cy, got.cz, got.c_roll, got.cm, got.cn],
                [
                    direct(0),
                    direct(1),
                    direct(2),
                    direct(3),
                    direct(4),
                    direct(5)
                ],
                "alpha {al}, beta {be}"
            );
        }
    }
}
