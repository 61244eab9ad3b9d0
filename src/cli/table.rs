//! `phugoid table FILE.csv`: interpolation in 1-D and 2-D tables of aerodynamic data with
//! the nonlinear model's own [`Table`] (Durham §6.5, problems 6.3–6.4) and least-squares
//! polynomial fits of 1-D data with their residuals (problem 6.3b).

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::{Failure, choice};
use phugoid::report::{self, DataTable, Format, Value};
use phugoid::tables::data::{Axis, Layout, TableFile, read_table_file};
use phugoid::tables::fit::{PolynomialFit, polynomial_fit};
use phugoid::tables::{Edge, Table};
use phugoid::units::{MAX_POINTS, ValueList};

#[derive(Args)]
pub struct TableArgs {
    /// Table file (CSV): `alpha_deg,CD,...` columns (1-D) or a grid `ROW\COLUMN,c1,c2,...`
    /// with one row per row breakpoint (2-D) or per named series (1-D); docs/output.md.
    pub file: PathBuf,
    /// Interpolate at these inputs: NAME=VALUES for every input of the table, comma
    /// separated, e.g. alpha=12deg or alpha=12deg,de=-5deg; VALUES may be a list or a range
    /// START..END:STEP (alpha=-10..45deg:5deg,de=0). Bare numbers are in the file's unit.
    /// Repeat the flag for more points.
    #[arg(long, value_name = "NAME=VALUES,...", allow_hyphen_values = true)]
    pub at: Vec<String>,
    /// Least-squares fit of each series of a 1-D table: polynomial:N (order N), with
    /// coefficients c0..cN, the residual at each breakpoint, RMS and largest residual.
    #[arg(long, value_name = "polynomial:N")]
    pub fit: Option<String>,
    /// Outside the breakpoints: linear (extend the end cell, as the F-16 model's tables and
    /// Stevens & Lewis's routines do), clamp (hold the end value) or error.
    #[arg(long, default_value = "linear", value_parser = ["linear", "clamp", "error"])]
    pub edge: String,
    /// Output format.
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
}

/// One `--at` point: inputs in the file's units, the value of each series, the fit's
/// value of each series (with --fit) and the inputs outside the breakpoints.
struct Point {
    at: Vec<f64>,
    values: Vec<f64>,
    fit: Vec<f64>,
    outside: Vec<usize>,
}

/// `NAME=VALUES,NAME=VALUES`: a part without `=` continues the list of the name before it.
fn parse_at(text: &str, inputs: &[Axis]) -> Result<Vec<Vec<f64>>, Failure> {
    let mut groups: Vec<(String, String)> = Vec::new();
    for part in text.split(',') {
        match part.split_once('=') {
            Some((k, v)) => groups.push((k.trim().to_string(), v.trim().to_string())),
            None => match groups.last_mut() {
                Some((_, v)) => {
                    v.push(',');
                    v.push_str(part.trim());
                }
                None => {
                    return Err(Failure::input(format!(
                        "--at {text:?}: give NAME=VALUE for each input ({})",
                        names(inputs)
                    )));
                }
            },
        }
    }
    let mut lists: Vec<Option<Vec<f64>>> = vec![None; inputs.len()];
    for (key, values) in &groups {
        let Some(k) = inputs
            .iter()
            .position(|a| a.name.eq_ignore_ascii_case(key) || a.header.eq_ignore_ascii_case(key))
        else {
            let known: Vec<&str> = inputs.iter().map(|a| a.name.as_str()).collect();
            let hint = phugoid::suggest::did_you_mean(key, &known)
                .map_or(String::new(), |s| format!(" (did you mean `{s}`?)"));
            return Err(Failure::input(format!(
                "--at {text:?}: the table has no input `{key}`{hint}; its inputs: {}",
                names(inputs)
            )));
        };
        if lists[k].is_some() {
            return Err(Failure::input(format!(
                "--at {text:?}: `{key}` is given twice"
            )));
        }
        let v = ValueList::parse(values)
            .and_then(|l| l.in_unit(&inputs[k].unit))
            .map_err(|e| Failure::input(format!("--at {text:?}: {key}: {e}")))?;
        lists[k] = Some(v);
    }
    let missing: Vec<&str> = inputs
        .iter()
        .zip(&lists)
        .filter(|(_, l)| l.is_none())
        .map(|(a, _)| a.name.as_str())
        .collect();
    if !missing.is_empty() {
        return Err(Failure::input(format!(
            "--at {text:?}: give a value for {} too (the table's inputs: {})",
            missing.join(", "),
            names(inputs)
        )));
    }
    Ok(lists.into_iter().flatten().collect())
}

fn names(inputs: &[Axis]) -> String {
    inputs
        .iter()
        .map(|a| match a.unit.as_str() {
            "1" => a.name.clone(),
            u => format!("{} ({u})", a.name),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Every combination of the per-input lists, the first input outermost.
fn product(lists: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = vec![Vec::new()];
    for l in lists {
        out = out
            .iter()
            .flat_map(|p| {
                l.iter().map(move |&v| {
                    let mut q = p.clone();
                    q.push(v);
                    q
                })
            })
            .collect();
    }
    out
}

fn parse_fit(text: &str) -> Result<usize, Failure> {
    let bad = || {
        Failure::input(format!(
            "--fit {text:?}: give polynomial:N with N the order (0, 1, 2, ...), e.g. polynomial:2"
        ))
    };
    let (kind, n) = text.split_once(':').ok_or_else(bad)?;
    if !kind.trim().eq_ignore_ascii_case("polynomial") {
        return Err(bad());
    }
    n.trim().parse::<usize>().map_err(|_| bad())
}

fn edge_text(edge: Edge) -> &'static str {
    match edge {
        Edge::Linear => {
            "extrapolated linearly from the end cell (--edge linear, the policy of the F-16 \
             model's tables)"
        }
        Edge::Clamp => "held at the end value (--edge clamp)",
        Edge::Error => "refused (--edge error)",
    }
}

/// One warning per input that some points put outside its breakpoints.
fn warn_outside(points: &[Point], file: &TableFile, edge: Edge) {
    for (k, axis) in file.inputs.iter().enumerate() {
        let out: Vec<f64> = points
            .iter()
            .filter(|p| p.outside.contains(&k))
            .map(|p| p.at[k])
            .collect();
        let Some(first) = out.first() else { continue };
        let bp = &file.series[0].breakpoints[k];
        let unit = if axis.unit == "1" {
            String::new()
        } else {
            format!(" {}", axis.unit)
        };
        let more = match out.len() {
            1 => String::new(),
            n => format!(" (and {} more points)", n - 1),
        };
        eprintln!(
            "warning: {} = {first}{unit}{more} lies outside the breakpoints {} … {}{unit}: {}",
            axis.name,
            bp[0],
            bp[bp.len() - 1],
            edge_text(edge)
        );
    }
}

fn coefficient_names(order: usize, axis: &Axis) -> Vec<String> {
    let unit: String = axis
        .unit
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    (0..=order)
        .map(|k| match (k, axis.unit.as_str()) {
            (0, _) | (_, "1") => format!("c{k}"),
            (1, _) => format!("c1_per_{unit}"),
            _ => format!("c{k}_per_{unit}{k}"),
        })
        .collect()
}

fn points_table(file: &TableFile, points: &[Point], fits: &[PolynomialFit]) -> DataTable {
    let mut columns: Vec<String> = file.inputs.iter().map(|a| a.header.clone()).collect();
    columns.extend(file.series.iter().map(|s| s.name.clone()));
    if !fits.is_empty() {
        columns.extend(file.series.iter().map(|s| format!("{}_fit", s.name)));
    }
    columns.push("outside".to_string());
    let mut t = DataTable {
        title: "Interpolated values (linear between breakpoints, Durham §6.5)".to_string(),
        columns,
        rows: Vec::with_capacity(points.len()),
    };
    for p in points {
        let mut row: Vec<Value> = p.at.iter().map(|&x| Value::Number(x)).collect();
        row.extend(p.values.iter().chain(&p.fit).map(|&v| Value::Number(v)));
        let out: Vec<&str> = p
            .outside
            .iter()
            .map(|&k| file.inputs[k].name.as_str())
            .collect();
        row.push(Value::Text(out.join(" ")));
        t.rows.push(row);
    }
    t
}

fn fit_tables(file: &TableFile, fits: &[PolynomialFit]) -> (DataTable, DataTable) {
    let order = fits[0].order;
    let axis = &file.inputs[0];
    let mut columns: Vec<String> = vec!["series".into(), "order".into(), "points".into()];
    columns.extend(coefficient_names(order, axis));
    columns.extend(["rms_residual".into(), "max_abs_residual".into()]);
    let mut coeffs = DataTable {
        title: "Least-squares polynomial fit c0 + c1 x + ... (QR of the scaled Vandermonde matrix)"
            .to_string(),
        columns,
        rows: Vec::new(),
    };
    let mut res = DataTable::new(
        "Residuals (value - fit) at the breakpoints",
        &["series", &axis.header, "value", "fit", "residual"],
    );
    for (s, f) in file.series.iter().zip(fits) {
        let mut row: Vec<Value> = vec![
            s.name.as_str().into(),
            f.order.to_string().into(),
            s.values.len().to_string().into(),
        ];
        row.extend(f.coefficients.iter().map(|&c| Value::Number(c)));
        row.extend([f.rms_residual.into(), f.max_abs_residual.into()]);
        coeffs.rows.push(row);
        for (i, x) in s.breakpoints[0].iter().enumerate() {
            res.rows.push(vec![
                s.name.as_str().into(),
                (*x).into(),
                s.values[i].into(),
                f.fitted[i].into(),
                f.residuals[i].into(),
            ]);
        }
    }
    (coeffs, res)
}

fn inputs_table(file: &TableFile) -> DataTable {
    let series: Vec<&str> = file.series.iter().map(|s| s.name.as_str()).collect();
    let mut t = DataTable::new(
        format!("Inputs (series: {})", series.join(", ")),
        &["input", "header", "unit", "breakpoints", "first", "last"],
    );
    for (k, a) in file.inputs.iter().enumerate() {
        let bp = &file.series[0].breakpoints[k];
        t.rows.push(vec![
            a.name.as_str().into(),
            a.header.as_str().into(),
            a.unit.as_str().into(),
            bp.len().to_string().into(),
            bp[0].into(),
            bp[bp.len() - 1].into(),
        ]);
    }
    t
}

#[derive(Serialize)]
struct AxisJson<'a> {
    #[serde(flatten)]
    axis: &'a Axis,
    breakpoints: &'a [f64],
}

#[derive(Serialize)]
struct PointJson<'a> {
    at: &'a [f64],
    values: &'a [f64],
    #[serde(skip_serializing_if = "<[f64]>::is_empty")]
    fit: &'a [f64],
    outside: Vec<&'a str>,
}

#[derive(Serialize)]
struct FitJson<'a> {
    series: &'a str,
    coefficient_names: Vec<String>,
    #[serde(flatten)]
    fit: &'a PolynomialFit,
}

#[derive(Serialize)]
struct TableJson<'a> {
    file: String,
    layout: Layout,
    edge: Edge,
    inputs: Vec<AxisJson<'a>>,
    series: Vec<&'a str>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    points: Vec<PointJson<'a>>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    fits: Vec<FitJson<'a>>,
}

fn evaluate(file: &TableFile, at: &[f64], fits: &[PolynomialFit]) -> Result<Point, Failure> {
    let values = file
        .series
        .iter()
        .map(|s: &Table| s.eval(at))
        .collect::<Result<Vec<f64>, _>>()
        .map_err(Failure::of)?;
    Ok(Point {
        at: at.to_vec(),
        values,
        fit: fits.iter().map(|f| f.eval(at[0])).collect(),
        outside: file.series[0].outside(at),
    })
}

pub fn run(args: &TableArgs) -> Result<String, Failure> {
    let path = args.file.display().to_string();
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| Failure::input(format!("cannot read {path}: {e}")))?;
    let edge = Edge::from_name(&args.edge).unwrap_or(Edge::Linear);
    let file = read_table_file(&text, edge).map_err(|e| Failure::input(format!("{path}:{e}")))?;
    let fits = match &args.fit {
        None => Vec::new(),
        Some(spec) => {
            let order = parse_fit(spec)?;
            if file.inputs.len() != 1 {
                return Err(Failure::input(format!(
                    "--fit: {path} is a 2-D table; polynomial fits are for 1-D data"
                )));
            }
            file.series
                .iter()
                .map(|s| polynomial_fit(&s.breakpoints[0], &s.values, order))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| Failure::input(format!("--fit {spec}: {path}: {e}")))?
        }
    };
    let mut points = Vec::new();
    for spec in &args.at {
        let combos = product(&parse_at(spec, &file.inputs)?);
        if points.len() + combos.len() > MAX_POINTS {
            return Err(Failure::input(format!(
                "--at: more than {MAX_POINTS} points in all"
            )));
        }
        for at in combos {
            points.push(evaluate(&file, &at, &fits)?);
        }
    }
    warn_outside(&points, &file, edge);
    let mut tables = Vec::new();
    if !points.is_empty() {
        tables.push(points_table(&file, &points, &fits));
    }
    if !fits.is_empty() {
        let (c, r) = fit_tables(&file, &fits);
        tables.extend([c, r]);
    }
    if tables.is_empty() {
        tables.push(inputs_table(&file));
    }
    match args.format {
        Format::Table => {
            let layout = match file.layout {
                Layout::Columns => "1-D table (breakpoint column, value columns)",
                Layout::NamedRows => "1-D tables (named rows over the column breakpoints)",
                Layout::Grid => "2-D table (grid: row breakpoints down, column breakpoints across)",
            };
            Ok(format!(
                "{path}: {layout}; inputs {}; outside the breakpoints values are {}\n\n{}",
                names(&file.inputs),
                edge_text(edge),
                report::render_tables(&tables)
            ))
        }
        // CSV holds one table: the points when --at is given, else the fit's coefficients,
        // else the inputs.
        Format::Csv => report::render_csv(&tables[0]).map_err(Failure::analysis),
        Format::Json => {
            let json = TableJson {
                file: path,
                layout: file.layout,
                edge,
                inputs: file
                    .inputs
                    .iter()
                    .enumerate()
                    .map(|(k, a)| AxisJson {
                        axis: a,
                        breakpoints: &file.series[0].breakpoints[k],
                    })
                    .collect(),
                series: file.series.iter().map(|s| s.name.as_str()).collect(),
                points: points
                    .iter()
                    .map(|p| PointJson {
                        at: &p.at,
                        values: &p.values,
                        fit: &p.fit,
                        outside: p
                            .outside
                            .iter()
                            .map(|&k| file.inputs[k].name.as_str())
                            .collect(),
                    })
                    .collect(),
                fits: file
                    .series
                    .iter()
                    .zip(&fits)
                    .map(|(s, f)| FitJson {
                        series: &s.name,
                        coefficient_names: coefficient_names(f.order, &file.inputs[0]),
                        fit: f,
                    })
                    .collect(),
            };
            report::render_json(&json).map_err(Failure::analysis)
        }
    }
}
