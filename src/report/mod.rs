//! Renderers: human tables (comfy-table), CSV (one flat table with unit-suffixed column
//! names) and JSON (serde). Analyses build [`DataTable`]s or serializable structs; this
//! module only formats them. Output is deterministic: no timestamps, fixed ordering.

use comfy_table::{Cell, CellAlignment, ContentArrangement, Table, presets};
use serde::Serialize;

use crate::state_space::{Signal, TimeResponse};

use crate::units::{format_number, format_number_exact};

crate::choice::choice! {
    /// Output format selected with `--format`.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum Format {
        /// Aligned tables for people at a terminal.
        Table = "table",
        /// Comma-separated values, one header row, for spreadsheets and scripts.
        Csv = "csv",
        /// JSON document, for scripts.
        Json = "json",
    }
}

/// One cell of a [`DataTable`].
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A number, printed with 4 significant figures in tables and full precision in CSV.
    Number(f64),
    /// Text.
    Text(String),
    /// No value (printed empty).
    Empty,
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Number(x)
    }
}

impl From<&str> for Value {
    fn from(s: &str) -> Self {
        Value::Text(s.to_string())
    }
}

impl From<String> for Value {
    fn from(s: String) -> Self {
        Value::Text(s)
    }
}

/// A titled table with named columns.
#[derive(Debug, Clone, PartialEq)]
pub struct DataTable {
    /// Title printed above the table in `table` format.
    pub title: String,
    /// Column names (for CSV, stable names with units: `wn_rad_s`).
    pub columns: Vec<String>,
    /// Rows, each as long as `columns`.
    pub rows: Vec<Vec<Value>>,
}

impl DataTable {
    /// An empty table with the given title and columns.
    pub fn new(title: impl Into<String>, columns: &[&str]) -> Self {
        DataTable {
            title: title.into(),
            columns: columns.iter().map(|c| c.to_string()).collect(),
            rows: Vec::new(),
        }
    }
}

/// Column name of a state in a response table: `name_unit` with `/` as `_` (`u_ft_s`).
pub fn state_column(s: &Signal) -> String {
    let unit: String = s
        .unit
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if unit.is_empty() || unit == "1" {
        s.name.clone()
    } else {
        format!("{}_{}", s.name, unit)
    }
}

/// A time response as a wide table: `t_s` (or `t_t_hat`), then each recorded state, input
/// and output as `name_unit`; titled "{heading} of the {model} model ({method})".
pub fn time_response_table(r: &TimeResponse, heading: &str) -> DataTable {
    let mut columns = vec![format!("t_{}", time_suffix(&r.time_unit))];
    for signals in [&r.states, &r.inputs, &r.outputs] {
        columns.extend(signals.iter().map(state_column));
    }
    let mut t = DataTable {
        title: format!(
            "{heading} of the {} model ({})",
            r.model,
            r.method.describe()
        ),
        columns,
        rows: Vec::with_capacity(r.len()),
    };
    for k in 0..r.len() {
        let mut row: Vec<Value> = vec![r.t[k].into()];
        for v in [r.state(k), r.input(k), r.output(k)] {
            row.extend(v.iter().map(|&v| Value::Number(v)));
        }
        t.rows.push(row);
    }
    t
}

/// Time unit as a column-name suffix: `s`, or the model's unit with non-alphanumerics as `_`
/// (`t_hat` for Durham's non-dimensional time).
pub fn time_suffix(time_unit: &str) -> String {
    time_unit
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

fn cell_text(v: &Value, exact: bool) -> String {
    match v {
        Value::Number(x) if exact => format_number_exact(*x),
        Value::Number(x) => format_number(*x),
        Value::Text(s) => s.clone(),
        Value::Empty => String::new(),
    }
}

/// Render tables for a terminal, each preceded by its title.
pub fn render_tables(tables: &[DataTable]) -> String {
    let mut out = String::new();
    for (i, t) in tables.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        if !t.title.is_empty() {
            out.push_str(&t.title);
            out.push('\n');
        }
        let mut table = Table::new();
        table
            .load_style(presets::UTF8_FULL_CONDENSED)
            .set_content_arrangement(ContentArrangement::Disabled)
            .set_header(t.columns.iter().map(Cell::new));
        for row in &t.rows {
            table.add_row(row.iter().map(|v| {
                let cell = Cell::new(cell_text(v, false));
                match v {
                    Value::Number(_) => cell.set_alignment(CellAlignment::Right),
                    _ => cell,
                }
            }));
        }
        out.push_str(&table.to_string());
        out.push('\n');
    }
    out
}

/// Render one table as CSV (header row, then data; numbers at full precision).
pub fn render_csv(table: &DataTable) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&table.columns)?;
    for row in &table.rows {
        w.write_record(row.iter().map(|v| cell_text(v, true)))?;
    }
    let bytes = w.into_inner().map_err(|e| e.into_error())?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Render any serializable result as pretty JSON with a trailing newline.
pub fn render_json<T: Serialize>(value: &T) -> Result<String, serde_json::Error> {
    let mut s = serde_json::to_string_pretty(value)?;
    s.push('\n');
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_have_four_significant_figures() {
        assert_eq!(format_number(-0.0151634), "-0.01516");
        assert_eq!(format_number(-32.174), "-32.17");
        assert_eq!(format_number(20.502), "20.50");
        assert_eq!(format_number(-3.1623e-4), "-3.162e-4");
        assert_eq!(format_number(123456.0), "1.235e5");
        assert_eq!(format_number(0.0), "0");
    }

    #[test]
    fn csv_has_header_and_exact_numbers() {
        let mut t = DataTable::new("x", &["name", "value_rad_s"]);
        t.rows.push(vec!["a".into(), 0.1.into()]);
        t.rows.push(vec!["b".into(), (-0.0).into()]);
        assert_eq!(
            render_csv(&t).unwrap(),
            "name,value_rad_s\na,0.1\nb,0\n".to_string()
        );
    }
}

/// Tables of a state-space model for a terminal: A then B, rows and columns labelled
/// `name (unit)`.
pub fn state_space_tables(ss: &crate::state_space::StateSpace, heading: &str) -> Vec<DataTable> {
    let time = if ss.time_unit == "s" {
        "d/dt".to_string()
    } else {
        format!("d/d{}", ss.time_unit)
    };
    let matrix_table =
        |title: String, m: &nalgebra::DMatrix<f64>, cols: &[crate::state_space::Signal]| {
            let mut columns = vec![time.clone()];
            columns.extend(cols.iter().map(|c| c.label()));
            let mut t = DataTable {
                title,
                columns,
                rows: Vec::new(),
            };
            for (i, s) in ss.states.iter().enumerate() {
                let mut row = vec![Value::Text(s.label())];
                row.extend((0..m.ncols()).map(|j| Value::Number(m[(i, j)])));
                t.rows.push(row);
            }
            t
        };
    vec![
        matrix_table(
            format!("{heading}: A ({} model)", ss.name),
            &ss.a,
            &ss.states,
        ),
        matrix_table(
            format!("{heading}: B ({} model)", ss.name),
            &ss.b,
            &ss.inputs,
        ),
    ]
}

/// Column names of [`state_space_csv`], documented in docs/output.md.
pub const STATE_SPACE_CSV_COLUMNS: [&str; 8] = [
    "model",
    "matrix",
    "row",
    "row_unit",
    "column",
    "column_unit",
    "time_unit",
    "value",
];

/// All matrices of several models as one long CSV table: one row per matrix entry.
pub fn state_space_csv(models: &[crate::state_space::StateSpace]) -> DataTable {
    let mut t = DataTable::new("", &STATE_SPACE_CSV_COLUMNS);
    for ss in models {
        for (matrix, m, cols) in [("A", &ss.a, &ss.states), ("B", &ss.b, &ss.inputs)] {
            for (i, r) in ss.states.iter().enumerate() {
                for (j, c) in cols.iter().enumerate() {
                    t.rows.push(vec![
                        ss.name.as_str().into(),
                        matrix.into(),
                        r.name.as_str().into(),
                        r.unit.as_str().into(),
                        c.name.as_str().into(),
                        c.unit.as_str().into(),
                        ss.time_unit.as_str().into(),
                        Value::Number(m[(i, j)]),
                    ]);
                }
            }
        }
    }
    t
}

/// JSON shape of one state-space model (docs/output.md).
#[derive(Debug, Serialize)]
pub struct StateSpaceJson<'a> {
    /// Model name (`longitudinal`, `lateral`, ...).
    pub name: &'a str,
    /// Time unit (`s`, or `t_hat` for Durham's non-dimensional models).
    pub time_unit: &'a str,
    /// States, with names, units and kinds.
    pub states: &'a [crate::state_space::Signal],
    /// Inputs, with names, units and kinds.
    pub inputs: &'a [crate::state_space::Signal],
    /// A, row-major.
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// B, row-major.
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
}

impl<'a> StateSpaceJson<'a> {
    /// Row-major view of a model.
    pub fn new(ss: &'a crate::state_space::StateSpace) -> Self {
        let rows = |m: &nalgebra::DMatrix<f64>| {
            (0..m.nrows())
                .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
                .collect()
        };
        StateSpaceJson {
            name: &ss.name,
            time_unit: &ss.time_unit,
            states: &ss.states,
            inputs: &ss.inputs,
            a: rows(&ss.a),
            b: rows(&ss.b),
        }
    }
}
pub mod allocation;
pub mod derivatives;
pub mod modes;
pub mod orbital;
pub mod quality;
pub mod root_locus;
pub mod simulate;
pub mod sweep;
pub mod transfer;
pub mod trim;
