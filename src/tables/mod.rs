//! Breakpoint tables of any dimension with multilinear interpolation (Durham §6.5) and a
//! per-table edge policy, plus the reader for the CSV layout used by the bundled data.
//!
//! A table of `d` inputs holds breakpoints `x_k[0] < x_k[1] < …` for each input `k` and the
//! values at every grid point, stored row-major (the last input varies fastest). Between
//! breakpoints the value is the `2^d`-corner multilinear interpolant: with the cell
//! `[x_k[i_k], x_k[i_k+1]]` and fraction `t_k = (x_k − x_k[i_k])/(x_k[i_k+1] − x_k[i_k])`,
//! `f = Σ_corners Π_k (t_k or 1 − t_k) · f_corner` (Durham §6.5, the 1-D formula
//! `f = f_i + t (f_{i+1} − f_i)` applied along each input in turn).
//! Outside the breakpoints the [`Edge`] policy decides: clamp to the end value, extrapolate
//! linearly from the end cell (Stevens & Lewis's table routines), or refuse.

use serde::Serialize;

pub mod data;
pub mod fit;

/// What a table does when an input lies outside its breakpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Edge {
    /// Hold the end value (t clamped to 0…1 in the end cell).
    Clamp,
    /// Extend the end cell's line (t < 0 or t > 1 in the end cell).
    Linear,
    /// Evaluation outside the breakpoints is an error.
    Error,
}

impl Edge {
    /// Parse the name used in aircraft files: `clamp`, `linear`, `error`.
    pub fn from_name(name: &str) -> Option<Edge> {
        match name {
            "clamp" => Some(Edge::Clamp),
            "linear" | "extrapolate" => Some(Edge::Linear),
            "error" => Some(Edge::Error),
            _ => None,
        }
    }
}

/// Why a table could not be built or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TableError {
    /// An input has an empty list of breakpoints.
    #[error("table `{table}`: input {input} has no breakpoints")]
    NoBreakpoints {
        /// Table name.
        table: String,
        /// Input index (0-based).
        input: usize,
    },
    /// An input's breakpoints are not strictly increasing.
    #[error("table `{table}`: breakpoints of input {input} must increase strictly")]
    NotIncreasing {
        /// Table name.
        table: String,
        /// Input index (0-based).
        input: usize,
    },
    /// The number of values is not the product of the breakpoint counts.
    #[error("table `{table}`: {got} values given, the breakpoints need {expected}")]
    WrongSize {
        /// Table name.
        table: String,
        /// Values the grid needs.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A value or breakpoint is NaN or infinite.
    #[error("table `{table}`: a value or breakpoint is not finite")]
    NotFinite {
        /// Table name.
        table: String,
    },
    /// An evaluation was given the wrong number of inputs.
    #[error("table `{table}` expects {expected} inputs, got {got}")]
    WrongInputs {
        /// Table name.
        table: String,
        /// Inputs of the table.
        expected: usize,
        /// Inputs given.
        got: usize,
    },
    /// An input outside the breakpoints of a table whose edge policy is [`Edge::Error`].
    #[error(
        "table `{table}`: input {input} = {value} is outside the breakpoints {lo} … {hi} \
         (edge policy `error`)"
    )]
    OutOfRange {
        /// Table name.
        table: String,
        /// Input index (0-based).
        input: usize,
        /// The input's value.
        value: f64,
        /// First breakpoint.
        lo: f64,
        /// Last breakpoint.
        hi: f64,
    },
    /// An input is NaN or infinite.
    #[error("table input {input} is not a finite number ({value})")]
    InputNotFinite {
        /// Input index (0-based).
        input: usize,
        /// The value given.
        value: f64,
    },
}

impl crate::error::Classify for TableError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        match self {
            TableError::OutOfRange { .. } | TableError::InputNotFinite { .. } => {
                ErrorKind::Analysis
            }
            _ => ErrorKind::Input,
        }
    }
}

/// Inputs interpolated without allocation (more go through a general path).
pub const MAX_INPUTS: usize = 8;

/// Where an input lies in its breakpoints: the cell's lower index, the fraction in the cell
/// (edge policy applied) and whether the input has a single breakpoint.
pub type Cell = (usize, f64, bool);

/// A gridded table f(x_1, …, x_d).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// Name used in messages.
    pub name: String,
    /// Breakpoints of each input, strictly increasing.
    pub breakpoints: Vec<Vec<f64>>,
    /// Values at the grid points, row-major (last input fastest).
    pub values: Vec<f64>,
    /// Edge policy for every input.
    pub edge: Edge,
}

impl Table {
    /// Build and check a table.
    pub fn new(
        name: &str,
        breakpoints: Vec<Vec<f64>>,
        values: Vec<f64>,
        edge: Edge,
    ) -> Result<Table, TableError> {
        let table = name.to_string();
        let mut expected = 1usize;
        for (k, bp) in breakpoints.iter().enumerate() {
            if bp.is_empty() {
                return Err(TableError::NoBreakpoints { table, input: k });
            }
            if bp.iter().any(|x| !x.is_finite()) {
                return Err(TableError::NotFinite { table });
            }
            if bp.windows(2).any(|w| w[1] <= w[0]) {
                return Err(TableError::NotIncreasing { table, input: k });
            }
            expected *= bp.len();
        }
        if values.len() != expected {
            return Err(TableError::WrongSize {
                table,
                expected,
                got: values.len(),
            });
        }
        if values.iter().any(|x| !x.is_finite()) {
            return Err(TableError::NotFinite { table });
        }
        Ok(Table {
            name: table,
            breakpoints,
            values,
            edge,
        })
    }

    /// Number of inputs d.
    pub fn dimension(&self) -> usize {
        self.breakpoints.len()
    }

    /// The inputs (indices) of `x` that lie outside their breakpoints, where the edge policy
    /// decides the value.
    pub fn outside(&self, x: &[f64]) -> Vec<usize> {
        x.iter()
            .zip(&self.breakpoints)
            .enumerate()
            .filter(|(_, (v, bp))| **v < bp[0] || **v > bp[bp.len() - 1])
            .map(|(k, _)| k)
            .collect()
    }

    /// Multilinear interpolation at `x` (one value per input), with the edge policy.
    pub fn eval(&self, x: &[f64]) -> Result<f64, TableError> {
        let d = self.breakpoints.len();
        if x.len() != d {
            return Err(TableError::WrongInputs {
                table: self.name.clone(),
                expected: d,
                got: x.len(),
            });
        }
        // Cell index and fraction per input; at most 8 inputs on the stack.
        if d > MAX_INPUTS {
            return self.eval_general(x);
        }
        // One and two inputs (every bundled table) without the work array.
        match *x {
            [x0] => return Ok(self.interpolate(&[self.locate(0, x0)?])),
            [x0, x1] => {
                let c0 = self.locate(0, x0)?;
                return Ok(self.interpolate(&[c0, self.locate(1, x1)?]));
            }
            _ => {}
        }
        let mut cells = [(0usize, 0f64, false); MAX_INPUTS];
        for k in 0..d {
            cells[k] = self.locate(k, x[k])?;
        }
        Ok(self.interpolate(&cells[..d]))
    }

    /// The multilinear interpolant from each input's cell, fraction and single-breakpoint
    /// flag (as [`Table::locate`] gives them; at most [`MAX_INPUTS`] inputs, one per input).
    pub fn interpolate(&self, cells: &[Cell]) -> f64 {
        // One and two inputs (every bundled table) in straight lines: the corners, weights
        // and sums of the general loop below, in its order.
        match *cells {
            [(i, t, false)] => linear(&self.values, i, t),
            [(i0, t0, false), (i1, t1, false)] => {
                bilinear(&self.values, self.breakpoints[1].len(), (i0, t0), (i1, t1))
            }
            _ => self.interpolate_general(cells),
        }
    }

    /// [`Table::interpolate`] by the loop over the 2^d corners, for any d ≤ [`MAX_INPUTS`].
    fn interpolate_general(&self, cells: &[Cell]) -> f64 {
        let d = cells.len();
        // Strides of the row-major layout.
        let mut stride = [1usize; MAX_INPUTS];
        for k in (0..d.saturating_sub(1)).rev() {
            stride[k] = stride[k + 1] * self.breakpoints[k + 1].len();
        }
        let mut sum = 0.0;
        for corner in 0..(1usize << d) {
            let mut w = 1.0;
            let mut offset = 0;
            let mut skip = false;
            for (k, &(i, t, single)) in cells.iter().enumerate() {
                let hi = (corner >> k) & 1 == 1;
                if single {
                    if hi {
                        skip = true;
                        break;
                    }
                    offset += i * stride[k];
                    continue;
                }
                w *= if hi { t } else { 1.0 - t };
                offset += (i + usize::from(hi)) * stride[k];
            }
            if !skip && w != 0.0 {
                sum += w * self.values[offset];
            }
        }
        sum
    }

    fn eval_general(&self, x: &[f64]) -> Result<f64, TableError> {
        let d = self.breakpoints.len();
        let mut cells = Vec::with_capacity(d);
        for (k, &xk) in x.iter().enumerate() {
            cells.push(self.locate(k, xk)?);
        }
        let mut stride = vec![1usize; d];
        for k in (0..d - 1).rev() {
            stride[k] = stride[k + 1] * self.breakpoints[k + 1].len();
        }
        let mut sum = 0.0;
        'corner: for corner in 0..(1usize << d) {
            let mut w = 1.0;
            let mut offset = 0;
            for (k, &(i, t, one)) in cells.iter().enumerate() {
                let hi = (corner >> k) & 1 == 1;
                if one {
                    if hi {
                        continue 'corner;
                    }
                    offset += i * stride[k];
                    continue;
                }
                w *= if hi { t } else { 1.0 - t };
                offset += (i + usize::from(hi)) * stride[k];
            }
            sum += w * self.values[offset];
        }
        Ok(sum)
    }

    /// Cell (lower index), fraction and "single breakpoint" flag of input `k` at `x`, with
    /// the edge policy applied.
    pub fn locate(&self, k: usize, x: f64) -> Result<Cell, TableError> {
        if let Some(c) = self.try_locate(k, x) {
            return Ok(c);
        }
        if !x.is_finite() {
            return Err(TableError::InputNotFinite { input: k, value: x });
        }
        let bp = &self.breakpoints[k];
        Err(TableError::OutOfRange {
            table: self.name.clone(),
            input: k,
            value: x,
            lo: bp[0],
            hi: bp[bp.len() - 1],
        })
    }

    /// [`Table::locate`] without the reason for a failure: `None` for a non-finite input, or
    /// one outside the breakpoints of a table whose edge policy is an error.
    #[inline(always)]
    pub fn try_locate(&self, k: usize, x: f64) -> Option<Cell> {
        if !x.is_finite() {
            return None;
        }
        let bp = &self.breakpoints[k];
        let n = bp.len();
        if n == 1 {
            return Some((0, 0.0, true));
        }
        if (x < bp[0] || x > bp[n - 1]) && self.edge == Edge::Error {
            return None;
        }
        let i = cell_index(bp, x);
        let mut t = (x - bp[i]) / (bp[i + 1] - bp[i]);
        if self.edge == Edge::Clamp {
            t = t.clamp(0.0, 1.0);
        }
        Some((i, t, false))
    }
}

/// Index of the cell of `x` in the strictly increasing `bp` (at least two breakpoints): the
/// last i with bp[i] ≤ x, limited to 0..=n−2. Guessed from the ends as for equal spacing
/// (every bundled table) and corrected by a step either way, else found by bisection: the
/// same index either way.
#[inline(always)]
fn cell_index(bp: &[f64], x: f64) -> usize {
    let n = bp.len();
    let (lo, hi) = (bp[0], bp[n - 1]);
    // `as` saturates: a negative or NaN guess is 0 (x is finite; the span may overflow).
    let mut i = (((x - lo) / (hi - lo) * (n - 1) as f64) as usize).min(n - 2);
    if i + 2 < n && bp[i + 1] <= x {
        i += 1;
    } else if i > 0 && bp[i] > x {
        i -= 1;
    }
    if (i == 0 || bp[i] <= x) && (i + 2 == n || bp[i + 1] > x) {
        return i;
    }
    match bp.partition_point(|&b| b <= x) {
        0 => 0,
        p => (p - 1).min(n - 2),
    }
}

/// The one-input interpolant in the cell `i` at fraction `t`: Σ w·f over its two corners,
/// skipping zero weights as the general loop does (the same value, bit for bit).
#[inline(always)]
pub fn linear(values: &[f64], i: usize, t: f64) -> f64 {
    let mut sum = 0.0;
    if 1.0 - t != 0.0 {
        sum += (1.0 - t) * values[i];
    }
    if t != 0.0 {
        sum += t * values[i + 1];
    }
    sum
}

/// The two-input interpolant (second input fastest, `n1` breakpoints) in the cell
/// `(i0, t0), (i1, t1)`: the general loop's four corners, weights and sums, in its order.
#[inline(always)]
pub fn bilinear(values: &[f64], n1: usize, (i0, t0): (usize, f64), (i1, t1): (usize, f64)) -> f64 {
    let base = i0 * n1 + i1;
    let corners = [
        ((1.0 - t0) * (1.0 - t1), base),
        (t0 * (1.0 - t1), base + n1),
        ((1.0 - t0) * t1, base + 1),
        (t0 * t1, base + n1 + 1),
    ];
    let mut sum = 0.0;
    for (w, offset) in corners {
        if w != 0.0 {
            sum += w * values[offset];
        }
    }
    sum
}

/// A 2-D grid read from CSV: the header row holds the column breakpoints after a label
/// cell, each further row a row label (breakpoint or name) followed by values.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvGrid {
    /// The header's first cell, e.g. `de_deg\alpha_deg`.
    pub corner: String,
    /// Column breakpoints (header row after the first cell).
    pub columns: Vec<f64>,
    /// Row labels as written.
    pub row_labels: Vec<String>,
    /// Values, one vector per row.
    pub rows: Vec<Vec<f64>>,
}

/// Why a CSV grid could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvGridError {
    /// A line that cannot be read.
    #[error("line {line}: {message}")]
    Line {
        /// Line number (1-based).
        line: usize,
        /// What is wrong on it.
        message: String,
    },
    /// The text has no header row.
    #[error("no header row")]
    Empty,
}

impl crate::error::Classify for CsvGridError {
    fn kind(&self) -> crate::error::ErrorKind {
        crate::error::ErrorKind::Input
    }
}

/// Parse the CSV grid layout: `#` comment lines and blank lines are skipped; the first other
/// line is the header `corner,c1,c2,…`; then `label,v1,v2,…` rows with as many values as
/// columns.
pub fn parse_csv_grid(text: &str) -> Result<CsvGrid, CsvGridError> {
    let mut header: Option<(String, Vec<f64>)> = None;
    let mut row_labels = Vec::new();
    let mut rows = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let parse = |s: &str| -> Result<f64, CsvGridError> {
            s.parse::<f64>().map_err(|_| CsvGridError::Line {
                line: n + 1,
                message: format!("`{s}` is not a number"),
            })
        };
        match &header {
            None => {
                let cols = cells[1..]
                    .iter()
                    .map(|c| parse(c))
                    .collect::<Result<Vec<_>, _>>()?;
                if cols.is_empty() {
                    return Err(CsvGridError::Line {
                        line: n + 1,
                        message: "the header row has no column breakpoints".to_string(),
                    });
                }
                header = Some((cells[0].to_string(), cols));
            }
            Some((_, cols)) => {
                if cells.len() != cols.len() + 1 {
                    return Err(CsvGridError::Line {
                        line: n + 1,
                        message: format!(
                            "{} values, the header has {} columns",
                            cells.len() - 1,
                            cols.len()
                        ),
                    });
                }
                row_labels.push(cells[0].to_string());
                rows.push(
                    cells[1..]
                        .iter()
                        .map(|c| parse(c))
                        .collect::<Result<Vec<_>, _>>()?,
                );
            }
        }
    }
    let (corner, columns) = header.ok_or(CsvGridError::Empty)?;
    Ok(CsvGrid {
        corner,
        columns,
        row_labels,
        rows,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t2(edge: Edge) -> Table {
        // f(x, y) = 1 + 2x + 3y + 4xy on a 3 × 2 grid: multilinear interpolation is exact.
        let xs = vec![0.0, 1.0, 3.0];
        let ys = vec![-1.0, 2.0];
        let mut v = Vec::new();
        for &x in &xs {
            for &y in &ys {
                v.push(1.0 + 2.0 * x + 3.0 * y + 4.0 * x * y);
            }
        }
        Table::new("t", vec![xs, ys], v, edge).unwrap()
    }

    /// The one- and two-input straight lines give the corner loop's value bit for bit,
    /// inside, on breakpoints, at a single breakpoint and outside (both edge policies).
    #[test]
    fn straight_line_interpolation_is_the_corner_loop() {
        let xs: Vec<f64> = vec![-10.0, -5.0, 0.0, 7.5, 20.0];
        let ys: Vec<f64> = vec![0.0, 0.3, 0.9];
        let v1: Vec<f64> = xs.iter().map(|x| (0.37 * x).sin()).collect();
        let v2: Vec<f64> = (0..15)
            .map(|i| ((i * 37) % 11) as f64 * 0.1 - 0.4)
            .collect();
        for edge in [Edge::Linear, Edge::Clamp] {
            let one = Table::new("one", vec![xs.clone()], v1.clone(), edge).unwrap();
            let two = Table::new("two", vec![xs.clone(), ys.clone()], v2.clone(), edge).unwrap();
            for x in [-12.0, -10.0, -7.3, 0.0, 3.1, 7.5, 19.99, 20.0, 25.0] {
                let c = [one.locate(0, x).unwrap()];
                assert_eq!(one.interpolate(&c), one.interpolate_general(&c), "{x}");
                for y in [-0.1, 0.0, 0.2, 0.3, 0.9, 1.4] {
                    let c = [two.locate(0, x).unwrap(), two.locate(1, y).unwrap()];
                    assert_eq!(two.interpolate(&c), two.interpolate_general(&c), "{x} {y}");
                }
            }
        }
        // A single-breakpoint input takes the general path.
        let single = Table::new(
            "s",
            vec![vec![1.0], ys.clone()],
            vec![1.0, 2.0, 4.0],
            Edge::Linear,
        )
        .unwrap();
        let c = [
            single.locate(0, 5.0).unwrap(),
            single.locate(1, 0.6).unwrap(),
        ];
        assert_eq!(single.interpolate(&c), 3.0);
    }

    #[test]
    fn bilinear_is_exact_for_bilinear_functions() {
        let t = t2(Edge::Linear);
        for (x, y) in [(0.5, 0.0), (2.0, 1.5), (3.0, 2.0), (0.0, -1.0)] {
            let f = 1.0 + 2.0 * x + 3.0 * y + 4.0 * x * y;
            assert!((t.eval(&[x, y]).unwrap() - f).abs() < 1e-12);
        }
        // Linear extrapolation continues the end cell: exact for this function too.
        let f = 1.0 + 2.0 * 4.0 + 3.0 * 3.0 + 4.0 * 4.0 * 3.0;
        assert!((t.eval(&[4.0, 3.0]).unwrap() - f).abs() < 1e-12);
    }

    #[test]
    fn edge_policies_differ_outside() {
        let clamp = t2(Edge::Clamp);
        assert_eq!(
            clamp.eval(&[5.0, 2.0]).unwrap(),
            clamp.eval(&[3.0, 2.0]).unwrap()
        );
        let err = t2(Edge::Error);
        assert!(matches!(
            err.eval(&[-0.1, 0.0]),
            Err(TableError::OutOfRange { input: 0, .. })
        ));
        assert!(err.eval(&[f64::NAN, 0.0]).is_err());
    }

    #[test]
    fn one_dimensional_and_single_breakpoint() {
        let t = Table::new("a", vec![vec![0.0, 10.0]], vec![1.0, 3.0], Edge::Linear).unwrap();
        assert!((t.eval(&[2.5]).unwrap() - 1.5).abs() < 1e-15);
        assert!((t.eval(&[-5.0]).unwrap() - 0.0).abs() < 1e-15);
        let c = Table::new("c", vec![vec![1.0]], vec![7.0], Edge::Error).unwrap();
        assert_eq!(c.eval(&[100.0]).unwrap(), 7.0);
    }

    #[test]
    fn trilinear_is_exact_for_trilinear_functions() {
        let f = |x: f64, y: f64, z: f64| 2.0 - x + 0.5 * y * z + x * y * z;
        let (xs, ys, zs) = (vec![0.0, 1.0], vec![0.0, 2.0, 5.0], vec![-1.0, 1.0]);
        let mut v = Vec::new();
        for &x in &xs {
            for &y in &ys {
                for &z in &zs {
                    v.push(f(x, y, z));
                }
            }
        }
        let t = Table::new("3d", vec![xs, ys, zs], v, Edge::Clamp).unwrap();
        assert!((t.eval(&[0.3, 3.3, 0.2]).unwrap() - f(0.3, 3.3, 0.2)).abs() < 1e-12);
    }

    /// The guessed cell index is bisection's, on equal and unequal spacings, at and between
    /// the breakpoints, outside them, and for spans that overflow.
    #[test]
    fn cell_index_is_the_bisection_index() {
        let bisect = |bp: &[f64], x: f64| match bp.partition_point(|&b| b <= x) {
            0 => 0,
            p => (p - 1).min(bp.len() - 2),
        };
        let grids: Vec<Vec<f64>> = vec![
            vec![0.0, 1.0],
            (0..12).map(|i| -10.0 + 5.0 * i as f64).collect(),
            (0..7).map(|i| (i as f64).powi(3) * 0.1 - 3.0).collect(),
            vec![-1e300, 0.0, 1e-300, 1.0, 1e300],
            (0..40).map(|i| (1.3f64).powi(i) - 20.0).collect(),
        ];
        for bp in &grids {
            let mut xs: Vec<f64> = bp.clone();
            for w in bp.windows(2) {
                xs.extend([0.25, 0.5, 0.999].map(|f| w[0] + f * (w[1] - w[0])));
            }
            let (lo, hi) = (bp[0], bp[bp.len() - 1]);
            xs.extend([
                lo - 1.0,
                hi + 1.0,
                lo - 1e3 * (hi - lo).min(1e300),
                f64::MAX,
                f64::MIN,
            ]);
            for x in xs {
                assert_eq!(cell_index(bp, x), bisect(bp, x), "{bp:?} at {x}");
            }
        }
    }

    #[test]
    fn rejects_bad_tables() {
        assert!(matches!(
            Table::new("x", vec![vec![0.0, 0.0]], vec![1.0, 2.0], Edge::Clamp),
            Err(TableError::NotIncreasing { .. })
        ));
        assert!(matches!(
            Table::new("x", vec![vec![0.0, 1.0]], vec![1.0], Edge::Clamp),
            Err(TableError::WrongSize { .. })
        ));
    }

    #[test]
    fn csv_grid_reads_the_reference_layout() {
        let g = parse_csv_grid("# c\nde\\alpha,-10,0\n-24,1,2\n0,3,4\n").unwrap();
        assert_eq!(g.columns, vec![-10.0, 0.0]);
        assert_eq!(g.row_labels, vec!["-24", "0"]);
        assert_eq!(g.rows[1], vec![3.0, 4.0]);
        assert!(parse_csv_grid("a,1,2\nx,1\n").is_err());
    }
}
