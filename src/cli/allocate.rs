//! `phugoid allocate`: control allocation (Durham §13.3). Reads the problem (a TOML file's
//! `[allocation]` table and/or `--matrix`, `--limits`, …), calls
//! [`phugoid::allocation`] for each demand and method, and renders one row per demand and
//! method. `--demands FILE.csv` is streamed: a row is read, allocated and written before the
//! next is read, so memory stays flat; a bad row gets its error in the `status` column and
//! the stream goes on (exit code 2 at the end).

use std::io::BufRead;
use std::path::PathBuf;

use clap::Args;
use serde::Deserialize;

use super::output::{self, Stream};
use super::{Failure, choice};
use phugoid::allocation::{
    self, Allocation, AllocationError, Allocator, Effectiveness, Method, Params, PositionUnit,
    Problem, RateLimits, Termination, Verdict, Workspace,
};
use phugoid::choice::Choice;
use phugoid::report::allocation::{
    AmsReport, ams_report, ams_tables, cell, columns, csv_line_into, facet_table, fixed_width,
    json_row, row,
};
use phugoid::report::{self, DataTable, Format, Value};
use phugoid::units::{Dimension, Quantity, UnitSystem};

#[derive(Args)]
pub struct AllocateArgs {
    /// Problem file (TOML) with an [allocation] table (docs/output.md); flags override it.
    pub file: Option<PathBuf>,
    /// Build B from a derivative aircraft file's moment control derivatives (rows Cl, Cm,
    /// Cn; columns its pitch, roll and yaw controls, per rad) and take the limits it gives.
    #[arg(long, value_name = "AIRCRAFT.toml", conflicts_with = "matrix")]
    pub aircraft: Option<PathBuf>,
    /// The effectiveness matrix B, one bracketed row per moment: "[[b11,b12,...],[b21,...]]"
    /// (moments per unit of surface position, see --position-unit).
    #[arg(long, allow_hyphen_values = true)]
    pub matrix: Option<String>,
    /// Surface names, comma-separated (default u1, u2, ...).
    #[arg(long)]
    pub surfaces: Option<String>,
    /// Moment names, comma-separated (default l,m,n; l,n for two rows).
    #[arg(long)]
    pub moments: Option<String>,
    /// Position limits: MIN..MAX for every surface, a list of them in surface order, or
    /// NAME=MIN..MAX, ... (quantities: -25deg..25deg; bare numbers in --position-unit).
    #[arg(long, allow_hyphen_values = true)]
    pub limits: Option<String>,
    /// Rate limits for frame-wise allocation (R, a list, or NAME=R; 100deg/s, bare numbers
    /// in position unit per second); needs --dt. Each demand row is one frame.
    #[arg(long, allow_hyphen_values = true)]
    pub rate_limits: Option<String>,
    /// Frame time step with --rate-limits, e.g. 0.01s.
    #[arg(long, allow_hyphen_values = true, value_parser = super::quantity)]
    pub dt: Option<Quantity>,
    /// Unit of surface positions: B is per this unit, bare limits are in it, positions are
    /// printed in it [default: rad, or the file's position_unit].
    #[arg(long, value_parser = choice::<PositionUnit>(), ignore_case = true)]
    pub position_unit: Option<PositionUnit>,
    /// One demanded moment, "l=0.1, m=-0.2, n=0" (unnamed moments 0) or "0.1,-0.2,0";
    /// repeatable (one frame each).
    #[arg(long, allow_hyphen_values = true)]
    pub moment: Vec<String>,
    /// A CSV file of demands (`-`: stdin), one per row, columns named by moment (a header
    /// row) or in moment order; streamed, one output row per input row and method.
    #[arg(long, value_name = "FILE.csv")]
    pub demands: Option<PathBuf>,
    /// Method: pinv, clip, cgi, direct, wls, lp (least l1 error, then least l1 control), or
    /// all (comma-separated for several).
    #[arg(long, default_value = "all", value_parser = method_list)]
    pub method: MethodList,
    /// Diagonal control weights W of u'Wu (weighted pseudo-inverse eq. 13.45; wls uses
    /// W_u = W^1/2, the same norm): one value, a list, or NAME=W.
    #[arg(long)]
    pub weights: Option<String>,
    /// WLS: weight gamma of the moment error against the control size.
    #[arg(long, default_value_t = 1e6, value_parser = super::finite)]
    pub gamma: f64,
    /// Iteration cap of the iterative methods (wls: active-set changes, default 100; lp:
    /// simplex pivots and bound flips, default 1000). A demand that reaches it keeps the
    /// last, admissible iterate, and a warning on stderr counts such demands.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub max_iterations: Option<u32>,
    /// The attainable moment set: volume, vertices, facets (eqs. 13.46-13.58) and the share
    /// of it each method reaches (pinv exactly, the others by Monte Carlo).
    #[arg(long)]
    pub ams: bool,
    /// Monte Carlo samples of --ams (fixed seed: deterministic).
    #[arg(long, default_value_t = 20_000)]
    pub samples: usize,
    /// Output format.
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
}

/// The methods of `--method`.
#[derive(Clone, Debug)]
pub struct MethodList(pub Vec<Method>);

fn method_list(text: &str) -> Result<MethodList, String> {
    if text.eq_ignore_ascii_case("all") {
        return Ok(MethodList(Method::ALL.to_vec()));
    }
    text.split(',')
        .map(|t| {
            Method::from_name(t.trim())
                .ok_or_else(|| format!("`{t}`: methods are pinv, clip, cgi, direct, wls, lp, all"))
        })
        .collect::<Result<_, _>>()
        .map(MethodList)
}

/// The `[allocation]` table of a problem file.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FileProblem {
    #[serde(rename = "B")]
    b: Option<Vec<Vec<f64>>>,
    surfaces: Option<Vec<String>>,
    moments: Option<Vec<String>>,
    position_unit: Option<String>,
    min: Option<Vec<f64>>,
    max: Option<Vec<f64>>,
    limits: Option<String>,
    rate: Option<Vec<f64>>,
    dt_s: Option<f64>,
    weights: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    allocation: FileProblem,
}

fn names(text: &str) -> Vec<String> {
    text.split(',').map(|s| s.trim().to_string()).collect()
}

fn lib(e: AllocationError) -> Failure {
    Failure::of(e)
}

/// The allocator and the position unit of the arguments.
fn build(args: &AllocateArgs) -> Result<(Allocator, PositionUnit), Failure> {
    let file = match &args.file {
        Some(path) => {
            let (name, text) = output::read_input(path)?;
            toml::from_str::<File>(&text)
                .map_err(|e| Failure::input(format!("{name}: {e}")))?
                .allocation
        }
        None => FileProblem::default(),
    };
    let unit = match (args.position_unit, &file.position_unit) {
        (Some(u), _) => u,
        (None, Some(t)) => PositionUnit::from_name(t)
            .ok_or_else(|| Failure::input(format!("position_unit `{t}`: one of rad, deg, none")))?,
        (None, None) => PositionUnit::Rad,
    };
    let (mut b, file_limits) = match (&args.aircraft, &args.matrix, file.b) {
        (Some(path), _, _) => from_aircraft(path, unit)?,
        (None, Some(t), _) => (
            Effectiveness::from_rows(&allocation::parse_matrix(t).map_err(lib)?).map_err(lib)?,
            None,
        ),
        (None, None, Some(b)) => (Effectiveness::from_rows(&b).map_err(lib)?, None),
        (None, None, None) => {
            return Err(Failure::input(
                "no effectiveness matrix: give --matrix \"[[...],[...]]\", --aircraft FILE or a \
                 file with [allocation] B = [[...]]",
            ));
        }
    };
    if let Some(s) = args.surfaces.as_deref().map(names).or(file.surfaces) {
        b = b.with_surfaces(s).map_err(lib)?;
    }
    if let Some(m) = args.moments.as_deref().map(names).or(file.moments) {
        b = b.with_moments(m).map_err(lib)?;
    }
    let (min, max) = match (
        args.limits.as_deref().or(file.limits.as_deref()),
        file.min,
        file.max,
    ) {
        (Some(t), _, _) => allocation::parse_limits(t, &b, unit).map_err(lib)?,
        (None, Some(lo), Some(hi)) => (lo, hi),
        _ if file_limits.is_some() => file_limits.unwrap_or_default(),
        _ => {
            return Err(Failure::input(
                "no position limits: give --limits MIN..MAX (or min/max in the file)",
            ));
        }
    };
    let mut problem = Problem::new(b, min, max).map_err(lib)?;
    let rates = match (&args.rate_limits, file.rate) {
        (Some(t), _) => Some(allocation::parse_rates(t, &problem.b, unit).map_err(lib)?),
        (None, r) => r,
    };
    if let Some(rate) = rates {
        let dt = match (&args.dt, file.dt_s) {
            (Some(q), _) => q
                .to_si(Dimension::Time, UnitSystem::Si)
                .map_err(|e| Failure::input(format!("--dt: {e}")))?,
            (None, Some(dt)) => dt,
            (None, None) => return Err(Failure::input("rate limits need a frame time step: --dt")),
        };
        problem = problem.with_rates(RateLimits { rate, dt }).map_err(lib)?;
    }
    let mut params = Params {
        weights: match (&args.weights, file.weights) {
            (Some(t), _) => Some(weights(t, &problem.b)?),
            (None, w) => w,
        },
        ..Default::default()
    };
    params.wls.gamma = args.gamma;
    if let Some(cap) = args.max_iterations {
        params.wls.max_iterations = cap as usize;
        params.lp.max_iterations = cap as usize;
    }
    Ok((Allocator::new(problem, params).map_err(lib)?, unit))
}

/// Lower and upper limits.
type Limits = (Vec<f64>, Vec<f64>);

/// B and limits from a derivative aircraft file, in `unit` (B per rad or per deg).
fn from_aircraft(
    path: &std::path::Path,
    unit: PositionUnit,
) -> Result<(Effectiveness, Option<Limits>), Failure> {
    let aircraft = super::load_aircraft(path, &[])?;
    let phugoid::aircraft::Model::Derivatives(ac) = &aircraft.model else {
        return Err(Failure::input(format!(
            "{}: --aircraft needs a derivative model ([derivatives] with control derivatives)",
            path.display()
        )));
    };
    let (mut b, limits) = allocation::from_derivatives(ac);
    let per_rad = unit.per_rad().unwrap_or(1.0);
    for c in &mut b.columns {
        for x in c.iter_mut() {
            *x /= per_rad;
        }
    }
    let all: Option<Vec<(f64, f64)>> = limits.into_iter().collect();
    Ok((
        b,
        all.map(|l| {
            l.into_iter()
                .map(|(a, z)| (a * per_rad, z * per_rad))
                .unzip()
        }),
    ))
}

fn weights(text: &str, b: &Effectiveness) -> Result<Vec<f64>, Failure> {
    // Same shapes as rates, pure numbers.
    allocation::parse_rates(text, b, PositionUnit::None).map_err(lib)
}

/// Allocates rows with every method, keeping each method's previous positions (frames).
struct Runner<'a> {
    alloc: &'a Allocator,
    methods: &'a [Method],
    previous: Vec<Vec<f64>>,
    out: Allocation,
    ws: Workspace,
    framewise: bool,
    /// Per method: demands that stopped at the iteration cap, at a breakdown, and the first
    /// demand that did.
    unconverged: Vec<Unconverged>,
    /// The demand being allocated (1-based), for the warnings.
    index: usize,
}

/// Demands on which one method did not converge.
#[derive(Default, Clone, Copy)]
struct Unconverged {
    cap: usize,
    breakdown: usize,
    first: Option<usize>,
}

impl<'a> Runner<'a> {
    fn new(alloc: &'a Allocator, methods: &'a [Method]) -> Self {
        let p = alloc.problem();
        let (m, n) = (p.b.rows, p.b.surfaces_len());
        let start: Vec<f64> = (0..n).map(|j| 0.0f64.clamp(p.min[j], p.max[j])).collect();
        Runner {
            alloc,
            methods,
            previous: vec![start; methods.len()],
            out: Allocation::new(n, m),
            ws: Workspace::new(n),
            framewise: p.rate.is_some(),
            unconverged: vec![Unconverged::default(); methods.len()],
            index: 0,
        }
    }

    /// One warning per method that stopped short on some demand: how many, why, the first.
    fn warnings(&self) -> Vec<String> {
        let caps = &self.alloc.params();
        self.methods
            .iter()
            .zip(&self.unconverged)
            .filter_map(|(method, u)| {
                let first = u.first?;
                let cap = match method {
                    Method::Wls => caps.wls.max_iterations,
                    _ => caps.lp.max_iterations,
                };
                let mut why = Vec::new();
                if u.cap > 0 {
                    why.push(format!("{} at the iteration cap of {cap}", u.cap));
                }
                if u.breakdown > 0 {
                    why.push(format!("{} at a numerical breakdown", u.breakdown));
                }
                Some(format!(
                    "{}: {} demand(s) stopped before optimality ({}), the first at demand \
                     {first}; their positions are the last admissible iterate (raise \
                     --max-iterations)",
                    method.name(),
                    u.cap + u.breakdown,
                    why.join(", ")
                ))
            })
            .collect()
    }

    /// The rows of one demand (or of a bad input row).
    /// Allocate one demand (or a bad input row) with every method, handing each result to
    /// `f`; returns whether the row was bad.
    fn each(
        &mut self,
        demand: &Result<Vec<f64>, AllocationError>,
        mut f: impl FnMut(Method, Result<(&[f64], &Allocation), &AllocationError>),
    ) -> bool {
        let mut bad = false;
        for (k, &method) in self.methods.iter().enumerate() {
            let previous = self.framewise.then_some(self.previous[k].as_slice());
            let r = demand.as_ref().map_err(Clone::clone).and_then(|d| {
                self.alloc.allocate_into(
                    method,
                    d,
                    previous,
                    Verdict::Compute,
                    &mut self.out,
                    &mut self.ws,
                )
            });
            match (r, demand) {
                (Ok(()), Ok(d)) => {
                    let u = &mut self.unconverged[k];
                    match self.out.termination {
                        Termination::Converged => {}
                        Termination::MaxIterations => u.cap += 1,
                        Termination::Breakdown => u.breakdown += 1,
                    }
                    if self.out.termination != Termination::Converged && u.first.is_none() {
                        u.first = Some(self.index);
                    }
                    f(method, Ok((d, &self.out)));
                    self.previous[k].copy_from_slice(&self.out.u);
                }
                (Err(e), _) => {
                    bad = true;
                    f(method, Err(&e));
                }
                (Ok(()), Err(e)) => {
                    bad = true;
                    f(method, Err(e));
                }
            }
        }
        bad
    }

    /// The rows of one demand (or of a bad input row).
    fn rows(
        &mut self,
        index: usize,
        demand: Result<Vec<f64>, AllocationError>,
    ) -> (Vec<Vec<Value>>, bool) {
        self.index = index;
        let p = self.alloc.problem();
        let (m, n) = (p.b.rows, p.b.surfaces_len());
        let mut rows = Vec::with_capacity(self.methods.len());
        let bad = self.each(&demand, |method, r| match r {
            Ok((d, a)) => rows.push(row(index, method, d, Ok(a), m, n)),
            Err(e) => rows.push(row(index, method, &[], Err(e), m, n)),
        });
        (rows, bad)
    }
}

pub fn run(
    args: &AllocateArgs,
    output_file: Option<&std::path::Path>,
) -> Result<Option<String>, Failure> {
    let (alloc, unit) = build(args)?;
    if let Some(path) = &args.demands {
        if !args.moment.is_empty() || args.ams {
            return Err(Failure::input(
                "--demands streams its rows alone: leave out --moment and --ams",
            ));
        }
        stream(args, &alloc, unit, path, output_file)?;
        return Ok(None);
    }
    let moments = &alloc.problem().b.moments;
    let mut table = DataTable {
        title: "Allocation (Durham §13.3)".into(),
        columns: columns(&alloc, unit),
        rows: Vec::new(),
    };
    let mut runner = Runner::new(&alloc, &args.method.0);
    for (i, text) in args.moment.iter().enumerate() {
        let d = allocation::parse_demand(text, moments).map_err(lib)?;
        let (rows, _) = runner.rows(i + 1, Ok(d));
        table.rows.extend(rows);
    }
    if !args.ams && table.rows.is_empty() {
        return Err(Failure::input(
            "nothing to do: give --moment \"l=..., m=..., n=...\", --demands FILE.csv or --ams",
        ));
    }
    for w in runner.warnings() {
        eprintln!("warning: {w}");
    }
    let ams = args
        .ams
        .then(|| ams_report(&alloc, &args.method.0, args.samples));
    Ok(Some(render(args.format, &table, ams.as_ref(), &alloc)?))
}

fn render(
    format: Format,
    table: &DataTable,
    ams: Option<&AmsReport>,
    alloc: &Allocator,
) -> Result<String, Failure> {
    match format {
        Format::Table => {
            let mut tables = Vec::new();
            if !table.rows.is_empty() {
                tables.push(table.clone());
            }
            if let Some(r) = ams {
                tables.extend(ams_tables(r, alloc));
            }
            Ok(report::render_tables(&tables))
        }
        Format::Csv => {
            let t = match ams {
                Some(_) if !table.rows.is_empty() => {
                    return Err(Failure::input(
                        "--format csv writes one table: give --ams or --moment, not both",
                    ));
                }
                Some(r) => facet_table(r, &alloc.problem().b),
                None => table.clone(),
            };
            report::render_csv(&t).map_err(Failure::analysis)
        }
        Format::Json => {
            let rows: Vec<serde_json::Map<String, serde_json::Value>> = table
                .rows
                .iter()
                .map(|r| json_row(&table.columns, r))
                .collect();
            let mut doc = serde_json::Map::new();
            doc.insert("allocations".into(), rows.into());
            if let Some(r) = ams {
                let v = serde_json::to_value(r).map_err(Failure::analysis)?;
                if let serde_json::Value::Object(o) = v {
                    doc.extend(o);
                }
            }
            report::render_json(&doc).map_err(Failure::analysis)
        }
    }
}

/// Stream `--demands`: read a row, allocate, write, repeat.
fn stream(
    args: &AllocateArgs,
    alloc: &Allocator,
    unit: PositionUnit,
    path: &std::path::Path,
    output_file: Option<&std::path::Path>,
) -> Result<(), Failure> {
    let name = path.display().to_string();
    let reader: Box<dyn BufRead> = if name == "-" {
        Box::new(std::io::BufReader::new(std::io::stdin()))
    } else {
        output::register_input(path);
        Box::new(std::io::BufReader::new(std::fs::File::open(path).map_err(
            |e| Failure::input(format!("cannot read {name}: {e}")),
        )?))
    };
    let moments = alloc.problem().b.moments.clone();
    let m = moments.len();
    let columns = columns(alloc, unit);
    let mut out = Stream::open(output_file)?;
    let csv_line = |cells: &mut dyn Iterator<Item = String>| -> String {
        let mut w = csv::WriterBuilder::new().from_writer(Vec::with_capacity(256));
        let v: Vec<String> = cells.collect();
        let _ = w.write_record(&v);
        String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
    };
    match args.format {
        Format::Csv => out.write(&csv_line(&mut columns.iter().cloned()))?,
        Format::Table => out.write(&fixed_width(&columns))?,
        Format::Json => out.write("[\n")?,
    }
    let mut runner = Runner::new(alloc, &args.method.0);
    let n = alloc.problem().b.surfaces_len();
    let mut line_buf = String::with_capacity(512);
    let mut order: Option<Vec<usize>> = None; // input column of each moment
    let (mut index, mut bad_rows, mut first_json) = (0usize, 0usize, true);
    for (line_no, line) in reader.lines().enumerate() {
        let line = line.map_err(|e| Failure::input(format!("cannot read {name}: {e}")))?;
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if line.trim().is_empty() {
            continue;
        }
        if line_no == 0 && fields.iter().any(|f| f.parse::<f64>().is_err()) {
            // A header: moment columns by name.
            let idx = moments
                .iter()
                .map(|mo| {
                    fields
                        .iter()
                        .position(|f| f.eq_ignore_ascii_case(mo))
                        .ok_or_else(|| {
                            Failure::input(format!("{name}: the header has no column `{mo}`"))
                        })
                })
                .collect::<Result<Vec<_>, _>>()?;
            order = Some(idx);
            continue;
        }
        if out.is_closed() {
            break; // `| head`: the reader has gone, stop reading
        }
        index += 1;
        let demand = parse_row(&fields, order.as_deref(), m, &moments, index);
        if args.format == Format::Csv {
            let mut written = Ok(());
            runner.index = index;
            let bad = runner.each(&demand, |method, r| {
                line_buf.clear();
                csv_line_into(&mut line_buf, index, method, r, m, n);
                if written.is_ok() {
                    written = out.write(&line_buf);
                }
            });
            written?;
            bad_rows += bad as usize;
            continue;
        }
        let (rows, bad) = runner.rows(index, demand);
        bad_rows += bad as usize;
        for r in rows {
            match args.format {
                Format::Csv => out.write(&csv_line(&mut r.iter().map(cell)))?,
                Format::Table => {
                    let cells: Vec<String> = r
                        .iter()
                        .map(|v| match v {
                            Value::Number(x) => phugoid::units::format_number(*x),
                            v => cell(v),
                        })
                        .collect();
                    out.write(&fixed_width(&cells))?
                }
                Format::Json => {
                    let obj = serde_json::Value::Object(json_row(&columns, &r));
                    let sep = if first_json { "" } else { ",\n" };
                    first_json = false;
                    out.write(&format!("{sep}  {obj}"))?
                }
            }
        }
    }
    if args.format == Format::Json {
        out.write(if first_json { "]\n" } else { "\n]\n" })?;
    }
    out.finish()?;
    for w in runner.warnings() {
        eprintln!("warning: {w}");
    }
    if bad_rows > 0 {
        return Err(Failure::input(format!(
            "{bad_rows} of {index} rows of {name} could not be allocated (see the status column)"
        )));
    }
    Ok(())
}

fn parse_row(
    fields: &[&str],
    order: Option<&[usize]>,
    m: usize,
    moments: &[String],
    index: usize,
) -> Result<Vec<f64>, AllocationError> {
    let needed = order.map_or(m, |o| o.iter().max().map_or(0, |x| x + 1));
    if fields.len() < needed {
        return Err(AllocationError::Count {
            what: format!("row {index}"),
            found: fields.len(),
            expected: needed,
        });
    }
    (0..m)
        .map(|i| {
            let f = fields[order.map_or(i, |o| o[i])];
            match f.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(AllocationError::NonFinite {
                    what: format!("row {index}: the demanded {}", moments[i]),
                }),
                Err(_) => Err(AllocationError::Syntax {
                    text: f.to_string(),
                    reason: format!("row {index}: not a number"),
                }),
            }
        })
        .collect()
}
