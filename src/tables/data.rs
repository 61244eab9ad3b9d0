//! Table files for `phugoid table`: the two CSV layouts of aerodynamic data (Durham §6.5)
//! read into [`Table`]s — the same type, and so the same interpolation, as the nonlinear
//! model's tables — with every mistake reported at its line and column.
//!
//! * **Columns (1-D)**: a header `alpha_deg,CD[,CL…]` — the breakpoint's name with its unit,
//!   then one or more value names — and one row per breakpoint: `12,0.0506[,…]`.
//! * **Grid**: the layout of the bundled F-16 data. The header is a corner cell
//!   `ROW\COLUMN` (`de_deg\alpha_deg`) then the column breakpoints; each further row starts
//!   with its row breakpoint (a 2-D table f(row, column), the nonlinear model's
//!   `inputs = [row, column]`) or with a name (`CZ0`, `Cmq`: each named row is a 1-D table
//!   over the column breakpoints, the nonlinear model's `row = "NAME"`).
//!
//! Lines that are blank or start with `#` are skipped. Breakpoints must increase strictly.
//! A breakpoint's header `name_unit` splits at the last `_` when what follows is a unit
//! (`alpha_deg` → alpha in deg; `v_ft_s` → v in ft/s); otherwise it is a pure number (`mach`).

use super::{Edge, Table};
use crate::units::check_unit_label;

/// One input (breakpoint axis) of a table file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Axis {
    /// The header as written (`alpha_deg`).
    pub header: String,
    /// The name without its unit (`alpha`).
    pub name: String,
    /// The unit label (`deg`, `ft/s`; `1` for a pure number).
    pub unit: String,
}

impl Axis {
    /// Split `name_unit` (module docs).
    pub fn from_header(header: &str) -> Axis {
        let h = header.trim();
        let parts: Vec<&str> = h.split('_').collect();
        for take in [2usize, 1] {
            if parts.len() > take {
                let unit = parts[parts.len() - take..].join("/");
                if unit != "1" && check_unit_label(&unit).is_ok() {
                    return Axis {
                        header: h.to_string(),
                        name: parts[..parts.len() - take].join("_"),
                        unit,
                    };
                }
            }
        }
        Axis {
            header: h.to_string(),
            name: h.to_string(),
            unit: "1".to_string(),
        }
    }
}

/// Which layout a file used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Layout {
    /// Breakpoints down the first column, one value column per series.
    Columns,
    /// A grid whose rows are named series over the column breakpoints.
    NamedRows,
    /// A 2-D grid f(row, column).
    Grid,
}

/// A table file: its inputs and one [`Table`] per value series (all on the same inputs).
#[derive(Debug, Clone, PartialEq)]
pub struct TableFile {
    /// Layout found.
    pub layout: Layout,
    /// The inputs, in the order [`Table::eval`] takes them.
    pub inputs: Vec<Axis>,
    /// One table per series, named by the series.
    pub series: Vec<Table>,
}

/// A mistake in a table file, at a 1-based line and column.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{line}:{column}: {message}")]
pub struct TableFileError {
    /// Line (1-based).
    pub line: usize,
    /// Column (1-based, in characters).
    pub column: usize,
    /// What is wrong there.
    pub message: String,
}

impl crate::error::Classify for TableFileError {
    fn kind(&self) -> crate::error::ErrorKind {
        crate::error::ErrorKind::Input
    }
}

/// A cell with its position.
struct Cell<'a> {
    text: &'a str,
    line: usize,
    column: usize,
}

impl Cell<'_> {
    fn error(&self, message: impl Into<String>) -> TableFileError {
        TableFileError {
            line: self.line,
            column: self.column,
            message: message.into(),
        }
    }
    fn number(&self) -> Result<f64, TableFileError> {
        match self.text.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(self.error(format!("`{}` is not a finite number", self.text))),
            Err(_) if self.text.is_empty() => Err(self.error("empty cell: a number is needed")),
            Err(_) => Err(self.error(format!("`{}` is not a number", self.text))),
        }
    }
}

/// The data lines of the text, split into cells with positions.
fn lines(text: &str) -> Vec<Vec<Cell<'_>>> {
    let mut out = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let t = raw.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let mut cells = Vec::new();
        let mut start = 0usize;
        for piece in raw.split(',') {
            let lead = piece.len() - piece.trim_start().len();
            let column = raw[..start + lead].chars().count() + 1;
            cells.push(Cell {
                text: piece.trim(),
                line: n + 1,
                column,
            });
            start += piece.len() + 1;
        }
        out.push(cells);
    }
    out
}

/// Check that a row has `want` cells; a short row is reported after its last cell, a long
/// one at its first extra cell.
fn check_width(row: &[Cell<'_>], want: usize, header_line: usize) -> Result<(), TableFileError> {
    if row.len() == want {
        return Ok(());
    }
    let message = format!(
        "{} cells, the header (line {header_line}) has {want}: rows must all be as wide",
        row.len()
    );
    let at = if row.len() > want {
        &row[want]
    } else {
        &row[row.len() - 1]
    };
    Err(at.error(message))
}

/// Breakpoints from cells, which must increase strictly.
fn breakpoints(cells: &[&Cell<'_>], what: &str) -> Result<Vec<f64>, TableFileError> {
    let mut out: Vec<f64> = Vec::with_capacity(cells.len());
    for c in cells {
        let x = c.number()?;
        if let Some(&prev) = out.last()
            && x <= prev
        {
            return Err(c.error(format!(
                "{what} breakpoint {x} does not increase (the one before is {prev}): \
                 breakpoints must increase strictly"
            )));
        }
        out.push(x);
    }
    Ok(out)
}

/// Read a table file (module docs) with the edge policy `edge` for every series.
pub fn read_table_file(text: &str, edge: Edge) -> Result<TableFile, TableFileError> {
    let rows = lines(text);
    let Some((header, body)) = rows.split_first() else {
        return Err(TableFileError {
            line: 1,
            column: 1,
            message: "no header row (the file is empty or only comments)".to_string(),
        });
    };
    let header_line = header[0].line;
    if header.len() < 2 {
        return Err(header[0].error(
            "the header needs a breakpoint name and at least one value column \
             (`alpha_deg,CD`) or a grid corner and column breakpoints (`de_deg\\alpha_deg,-10,0`)",
        ));
    }
    if body.is_empty() {
        return Err(header[0].error("the header has no data rows under it"));
    }
    for row in body {
        check_width(row, header.len(), header_line)?;
    }
    let grid = header[1..].iter().all(|c| c.text.parse::<f64>().is_ok());
    let build = |name: &str, bp: Vec<Vec<f64>>, values: Vec<f64>| {
        Table::new(name, bp, values, edge).map_err(|e| header[0].error(e.to_string()))
    };
    if !grid {
        // Columns: breakpoints down column 1, one series per further column.
        let first: Vec<&Cell> = body.iter().map(|r| &r[0]).collect();
        let bp = breakpoints(&first, header[0].text)?;
        let mut series = Vec::new();
        for (k, name) in header.iter().enumerate().skip(1) {
            if name.text.is_empty() {
                return Err(name.error("empty column name"));
            }
            let values = body
                .iter()
                .map(|r| r[k].number())
                .collect::<Result<Vec<f64>, _>>()?;
            series.push(build(name.text, vec![bp.clone()], values)?);
        }
        return Ok(TableFile {
            layout: Layout::Columns,
            inputs: vec![Axis::from_header(header[0].text)],
            series,
        });
    }
    let head: Vec<&Cell> = header[1..].iter().collect();
    let columns = breakpoints(&head, "column")?;
    let corner = header[0].text;
    let numeric = body[0][0].text.parse::<f64>().is_ok();
    for row in body {
        if row[0].text.parse::<f64>().is_ok() != numeric {
            return Err(row[0].error(format!(
                "row label `{}`: the first row's label is {}, so every row label must be {}",
                row[0].text,
                if numeric { "a breakpoint" } else { "a name" },
                if numeric {
                    "a number"
                } else {
                    "a name (a grid's rows are all breakpoints or all named series)"
                }
            )));
        }
    }
    let values = |r: &[Cell]| {
        r[1..]
            .iter()
            .map(Cell::number)
            .collect::<Result<Vec<f64>, _>>()
    };
    if numeric {
        let Some((row_name, col_name)) = corner.split_once('\\') else {
            return Err(header[0].error(format!(
                "the corner cell `{corner}` of a 2-D grid must name both inputs as ROW\\COLUMN \
                 (e.g. de_deg\\alpha_deg)"
            )));
        };
        let labels: Vec<&Cell> = body.iter().map(|r| &r[0]).collect();
        let rows = breakpoints(&labels, "row")?;
        let mut all = Vec::with_capacity(rows.len() * columns.len());
        for r in body {
            all.extend(values(r)?);
        }
        return Ok(TableFile {
            layout: Layout::Grid,
            inputs: vec![Axis::from_header(row_name), Axis::from_header(col_name)],
            series: vec![build("value", vec![rows, columns], all)?],
        });
    }
    let col_name = corner.split_once('\\').map_or(corner, |(_, c)| c);
    let mut series: Vec<Table> = Vec::new();
    for r in body {
        if series.iter().any(|s| s.name == r[0].text) {
            return Err(r[0].error(format!("row `{}` appears twice", r[0].text)));
        }
        series.push(build(r[0].text, vec![columns.clone()], values(r)?)?);
    }
    Ok(TableFile {
        layout: Layout::NamedRows,
        inputs: vec![Axis::from_header(col_name)],
        series,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_headers_split_at_a_unit() {
        let a = Axis::from_header("abs_beta_deg");
        assert_eq!((a.name.as_str(), a.unit.as_str()), ("abs_beta", "deg"));
        let v = Axis::from_header("v_ft_s");
        assert_eq!((v.name.as_str(), v.unit.as_str()), ("v", "ft/s"));
        let m = Axis::from_header("mach");
        assert_eq!((m.name.as_str(), m.unit.as_str()), ("mach", "1"));
        let x = Axis::from_header("x_cg");
        assert_eq!((x.name.as_str(), x.unit.as_str()), ("x_cg", "1"));
    }

    #[test]
    fn three_layouts() {
        let c = read_table_file("# c\nalpha_deg, CD, CL\n0,1,2\n5,3,4\n", Edge::Linear).unwrap();
        assert_eq!(c.layout, Layout::Columns);
        assert_eq!(c.series[1].name, "CL");
        // Halfway between 2 and 4 at alpha = 2.5.
        assert_eq!(c.series[1].eval(&[2.5]).unwrap(), 3.0);
        let g = read_table_file("m\\a_deg,0,10\n1,0,10\n2,20,30\n", Edge::Clamp).unwrap();
        assert_eq!(g.layout, Layout::Grid);
        assert_eq!(g.inputs[0].name, "m");
        // f(1.5, 5) = mean of the four corners 0, 10, 20, 30 = 15.
        assert_eq!(g.series[0].eval(&[1.5, 5.0]).unwrap(), 15.0);
        let n = read_table_file("row\\alpha_deg,0,10\nA,0,1\nB,2,4\n", Edge::Linear).unwrap();
        assert_eq!(n.layout, Layout::NamedRows);
        assert_eq!(n.series[1].eval(&[5.0]).unwrap(), 3.0);
    }

    #[test]
    fn mistakes_have_lines_and_columns() {
        let e = read_table_file("a_deg,CD\n0,1\n5, x\n", Edge::Linear).unwrap_err();
        assert_eq!((e.line, e.column), (3, 4), "{e}");
        let e = read_table_file("a_deg,CD\n0,1\n5,1,2\n", Edge::Linear).unwrap_err();
        assert_eq!((e.line, e.column), (3, 5), "{e}");
        let e = read_table_file("a_deg,CD\n0,1\n\n0,2\n", Edge::Linear).unwrap_err();
        assert_eq!((e.line, e.column), (4, 1), "{e}");
        let e = read_table_file("r\\c,0,10,5\n1,1,2,3\n", Edge::Linear).unwrap_err();
        assert_eq!((e.line, e.column), (1, 10), "{e}");
        let e = read_table_file("rc,0,10\n1,1,2\n", Edge::Linear).unwrap_err();
        assert_eq!((e.line, e.column), (1, 1), "{e}");
        let e = read_table_file("r\\c,0,10\n1,1,2\nB,1,2\n", Edge::Linear).unwrap_err();
        assert_eq!((e.line, e.column), (3, 1), "{e}");
        assert!(read_table_file("# only\n", Edge::Linear).is_err());
    }
}
