//! `linearize --derivatives`: the dimensional derivatives of Durham eqs. 8.6, 8.9 and
//! app. B as tables (one per model), one wide CSV row (units in the column names) or JSON.

use serde::Serialize;

use super::{DataTable, Value};
use crate::linear::{DerivativeEntry, MassParameters};
use crate::units::UnitSystem;

/// Column names of the table format (docs/output.md).
pub const DERIVATIVE_TABLE_COLUMNS: [&str; 8] = [
    "derivative",
    "with_respect_to",
    "value",
    "unit",
    "divided_by",
    "value_divided",
    "unit_divided",
    "from",
];

/// One table per model: each derivative, its unit, and the derivative divided by m or I.
pub fn derivative_tables(
    entries: &[DerivativeEntry],
    params: &MassParameters,
    units: UnitSystem,
) -> Vec<DataTable> {
    let mut out = Vec::new();
    for (model, title) in [
        (
            "longitudinal",
            "Longitudinal dimensional derivatives (Durham eq. 8.9, app. B.3), stability axes",
        ),
        (
            "lateral",
            "Lateral-directional dimensional derivatives (Durham eq. 8.6), stability axes",
        ),
    ] {
        let mut t = DataTable::new(title, &DERIVATIVE_TABLE_COLUMNS);
        for e in entries.iter().filter(|e| e.model == model) {
            let divided = e.unit.divided_by(e.divisor);
            t.rows.push(vec![
                e.name.into(),
                e.with_respect_to.as_str().into(),
                Value::Number(e.value_si * e.unit.from_si(units)),
                e.unit.symbol(units).into(),
                e.divisor.symbol().into(),
                Value::Number(e.divided_si * divided.from_si(units)),
                divided.symbol(units).into(),
                e.formula.into(),
            ]);
        }
        out.push(t);
    }
    let mut t = DataTable::new(
        "Non-dimensional mass and inertias (Durham app. B.2, B.4)",
        &["parameter", "value", "definition"],
    );
    for (name, value, def) in mass_rows(params) {
        t.rows
            .push(vec![name.into(), Value::Number(value), def.into()]);
    }
    out.push(t);
    out
}

fn mass_rows(p: &MassParameters) -> [(&'static str, f64, &'static str); 5] {
    [
        ("m_hat", p.m_hat, "2m/(rho S c)"),
        ("iyy_hat", p.iyy_hat, "I_yy/(rho S (c/2)^3)"),
        ("ixx_hat", p.ixx_hat, "I_xx/(rho S (b/2)^3)"),
        ("izz_hat", p.izz_hat, "I_zz/(rho S (b/2)^3)"),
        ("ixz_hat", p.ixz_hat, "I_xz/(rho S (b/2)^3)"),
    ]
}

/// One row: every derivative as `KEY_UNIT`, then divided as `KEY_per_DIVISOR_UNIT`
/// (`x_u_lbf_s_ft`, `x_u_per_m_1_s`), then `m_hat`, `iyy_hat`, `ixx_hat`, `izz_hat`, `ixz_hat`.
pub fn derivative_csv(
    entries: &[DerivativeEntry],
    params: &MassParameters,
    units: UnitSystem,
) -> DataTable {
    let mut t = DataTable::new("", &[]);
    let mut row = Vec::new();
    for e in entries {
        t.columns
            .push(format!("{}_{}", e.key, e.unit.suffix(units)));
        row.push(Value::Number(e.value_si * e.unit.from_si(units)));
    }
    for e in entries {
        let divided = e.unit.divided_by(e.divisor);
        let by = e.divisor.symbol().to_lowercase().replace('_', "");
        t.columns
            .push(format!("{}_per_{by}_{}", e.key, divided.suffix(units)));
        row.push(Value::Number(e.divided_si * divided.from_si(units)));
    }
    for (name, value, _) in mass_rows(params) {
        t.columns.push(name.to_string());
        row.push(Value::Number(value));
    }
    t.rows.push(row);
    t
}

/// JSON shape of one derivative (docs/output.md).
#[derive(Debug, Serialize)]
pub struct DerivativeJson<'a> {
    /// `longitudinal` or `lateral`.
    pub model: &'a str,
    /// Durham's symbol (`Z_ẇ`).
    pub name: &'a str,
    /// snake_case key (`z_w_dot`).
    pub key: &'a str,
    /// Variable or control it is taken with respect to.
    pub with_respect_to: &'a str,
    /// Value in the output units.
    pub value: f64,
    /// Unit symbol (`lbf*s/ft`).
    pub unit: String,
    /// `m`, `I_xx`, `I_yy` or `I_zz`.
    pub divided_by: &'a str,
    /// Value divided by `divided_by`, output units.
    pub value_divided: f64,
    /// Unit of `value_divided` (`1/s`).
    pub unit_divided: String,
    /// Formula from the non-dimensional derivatives.
    pub from: &'a str,
}

/// The derivatives in the JSON shape, in `units`.
pub fn derivative_json(entries: &[DerivativeEntry], units: UnitSystem) -> Vec<DerivativeJson<'_>> {
    entries
        .iter()
        .map(|e| {
            let divided = e.unit.divided_by(e.divisor);
            DerivativeJson {
                model: e.model,
                name: e.name,
                key: e.key,
                with_respect_to: &e.with_respect_to,
                value: e.value_si * e.unit.from_si(units),
                unit: e.unit.symbol(units),
                divided_by: e.divisor.symbol(),
                value_divided: e.divided_si * divided.from_si(units),
                unit_divided: divided.symbol(units),
                from: e.formula,
            }
        })
        .collect()
}
