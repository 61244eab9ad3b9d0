//! Tables and rows of `phugoid allocate` (docs/output.md): one row per demand and method,
//! the attainable-moment-set summary, reach and facet tables, and the streamed forms (a CSV
//! line written into a reused buffer, fixed-width table lines, JSON row objects).

use crate::allocation::{
    self, Allocation, AllocationError, Allocator, Effectiveness, Method, PositionUnit,
};
use crate::choice::Choice;
use crate::report::{DataTable, Value};

/// The output columns: row, method, status, demand, achieved, verdicts, positions.
pub fn columns(alloc: &Allocator, unit: PositionUnit) -> Vec<String> {
    let b = &alloc.problem().b;
    let mut c: Vec<String> = ["row", "method", "status"].map(String::from).to_vec();
    c.extend(b.moments.iter().map(|m| format!("{m}_demand")));
    c.extend(b.moments.iter().cloned());
    c.extend(
        [
            "error",
            "reached",
            "admissible",
            "attainable",
            "scale",
            "saturated",
            "iterations",
        ]
        .map(String::from),
    );
    c.extend(b.surfaces.iter().map(|s| format!("{s}{}", unit.suffix())));
    c
}

/// One output row (`demand` empty and `result` an error for a bad input row).
pub fn row(
    index: usize,
    method: Method,
    demand: &[f64],
    result: Result<&Allocation, &AllocationError>,
    m: usize,
    n: usize,
) -> Vec<Value> {
    let mut r: Vec<Value> = vec![index.to_string().into(), method.name().into()];
    match result {
        Ok(a) => {
            r.push("ok".into());
            r.extend(demand.iter().map(|&x| Value::Number(x)));
            r.extend(a.achieved.iter().map(|&x| Value::Number(x)));
            r.push(a.error.into());
            r.push(a.reached.to_string().into());
            r.push(a.admissible.to_string().into());
            r.push(match a.attainable {
                Some(v) => v.to_string().into(),
                None => Value::Empty,
            });
            r.push(a.scale.map_or(Value::Empty, Value::Number));
            r.push(a.saturated.to_string().into());
            r.push(a.iterations.to_string().into());
            r.extend(a.u.iter().map(|&x| Value::Number(x)));
        }
        Err(e) => {
            r.push(e.to_string().into());
            r.extend(std::iter::repeat_n(Value::Empty, 2 * m + 7 + n));
        }
    }
    r
}

/// One CSV line appended to `line` without intermediate allocations (the streamed path).
pub fn csv_line_into(
    line: &mut String,
    index: usize,
    method: Method,
    r: Result<(&[f64], &Allocation), &AllocationError>,
    m: usize,
    n: usize,
) {
    use std::fmt::Write;
    let num = |line: &mut String, x: f64| {
        line.push(',');
        if x == 0.0 {
            line.push('0');
        } else {
            let _ = write!(line, "{x}");
        }
    };
    let _ = write!(line, "{index},{}", method.name());
    match r {
        Ok((d, a)) => {
            line.push_str(",ok");
            for &x in d.iter().chain(&a.achieved) {
                num(line, x);
            }
            num(line, a.error);
            let _ = write!(line, ",{},{}", a.reached, a.admissible);
            match a.attainable {
                Some(v) => {
                    let _ = write!(line, ",{v}");
                }
                None => line.push(','),
            }
            match a.scale {
                Some(c) => num(line, c),
                None => line.push(','),
            }
            let _ = write!(line, ",{},{}", a.saturated, a.iterations);
            for &x in &a.u {
                num(line, x);
            }
        }
        Err(e) => {
            let text = e.to_string().replace('"', "\"\"");
            let _ = write!(line, ",\"{text}\"");
            for _ in 0..2 * m + 7 + n {
                line.push(',');
            }
        }
    }
    line.push('\n');
}

/// The `--ams` results.
#[derive(serde::Serialize)]
pub struct AmsReport {
    /// The set: vertices, facets, volume.
    pub ams: allocation::Ams,
    /// Exact share of Φ the unclipped pseudo-inverse reaches.
    pub pinv_fraction_exact: f64,
    /// Each method's Monte Carlo share.
    pub reach: Vec<allocation::Reach>,
}

/// Φ, the pseudo-inverse's exact share and each method's Monte Carlo share (`samples`, a
/// fixed seed).
pub fn ams_report(alloc: &Allocator, methods: &[Method], samples: usize) -> AmsReport {
    let phi = allocation::ams(alloc.problem());
    let exact = allocation::pinv_reachable_volume(alloc) / phi.volume;
    let reach = methods
        .iter()
        .map(|&m| allocation::reach_fraction(alloc, &phi, m, samples, 16))
        .collect();
    AmsReport {
        ams: phi,
        pinv_fraction_exact: exact,
        reach,
    }
}

/// The `--ams` tables: summary, reach, facets.
pub fn ams_tables(r: &AmsReport, alloc: &Allocator) -> Vec<DataTable> {
    let b = &alloc.problem().b;
    let what = if r.ams.moments == 3 { "volume" } else { "area" };
    let mut summary = DataTable::new(
        format!(
            "Attainable moment set: {} facets, {} vertices",
            r.ams.facets.len(),
            r.ams.vertices.len()
        ),
        &["quantity", "value"],
    );
    summary.rows.push(vec![
        format!("{what} (pyramid sum)").into(),
        r.ams.volume.into(),
    ]);
    summary.rows.push(vec![
        format!("{what} (zonotope formula)").into(),
        r.ams.volume_check.into(),
    ]);
    summary.rows.push(vec![
        "pinv share (exact)".into(),
        r.pinv_fraction_exact.into(),
    ]);
    let mut reach = DataTable::new(
        "Share of the set each method reaches (Monte Carlo)",
        &[
            "method",
            "fraction",
            "std_error",
            "samples_inside",
            "volume_mc",
            "volume_mc_std_error",
        ],
    );
    for x in &r.reach {
        reach.rows.push(vec![
            x.method.name().into(),
            x.fraction.into(),
            x.std_error.into(),
            x.inside.to_string().into(),
            x.volume.into(),
            x.volume_std_error.into(),
        ]);
    }
    vec![summary, reach, facet_table(r, b)]
}

/// One row per facet: free surfaces, outward normal, offset, area, limits (`+`, `-`, `0`).
pub fn facet_table(r: &AmsReport, b: &Effectiveness) -> DataTable {
    let m = b.rows;
    let mut cols: Vec<String> = vec!["facet".into(), "free".into()];
    cols.extend(b.moments.iter().map(|x| format!("normal_{x}")));
    cols.extend(["offset".into(), "area".into(), "limits".into()]);
    let mut t = DataTable {
        title: "Facets (limits: + upper, - lower, 0 free)".into(),
        columns: cols,
        rows: Vec::new(),
    };
    for (k, f) in r.ams.facets.iter().enumerate() {
        let free = if m == 3 {
            format!("{} {}", b.surfaces[f.free[0]], b.surfaces[f.free[1]])
        } else {
            b.surfaces[f.free[0]].clone()
        };
        let mut row: Vec<Value> = vec![(k + 1).to_string().into(), free.into()];
        row.extend(f.normal[..m].iter().map(|&x| Value::Number(x)));
        row.push(f.offset.into());
        row.push(f.area.into());
        let signs: String = f
            .limits
            .iter()
            .map(|&l| match l {
                1 => '+',
                -1 => '-',
                _ => '0',
            })
            .collect();
        row.push(signs.into());
        t.rows.push(row);
    }
    t
}

/// A row as a JSON object keyed by column (booleans as booleans, counts as integers, empty
/// cells null).
pub fn json_row(columns: &[String], row: &[Value]) -> serde_json::Map<String, serde_json::Value> {
    columns
        .iter()
        .zip(row)
        .map(|(c, v)| {
            let j = match v {
                Value::Number(x) => serde_json::Value::from(*x),
                Value::Text(t) if c == "row" || c == "saturated" || c == "iterations" => t
                    .parse::<u64>()
                    .map_or(serde_json::Value::Null, serde_json::Value::from),
                Value::Text(t) if t == "true" || t == "false" => {
                    serde_json::Value::Bool(t == "true")
                }
                Value::Text(t) => serde_json::Value::from(t.clone()),
                Value::Empty => serde_json::Value::Null,
            };
            (c.clone(), j)
        })
        .collect()
}

/// A cell as CSV text (numbers round-trip exactly).
pub fn cell(v: &Value) -> String {
    match v {
        Value::Number(x) => crate::units::format_number_exact(*x),
        Value::Text(t) => t.clone(),
        Value::Empty => String::new(),
    }
}

/// A line of fixed-width columns (streamed tables cannot measure their columns first).
pub fn fixed_width(cells: &[String]) -> String {
    let mut s = String::new();
    for (i, c) in cells.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let w = if i == 2 { 6 } else { 11 };
        s.push_str(&format!("{c:>w$}"));
    }
    s.push('\n');
    s
}
