//! `phugoid sweep`: many flight conditions — the product of `--over` axes, a table of
//! `--cases`, or Monte Carlo `--samples` of `--vary` dispersions — each trimmed,
//! linearized and analysed, streamed one row per condition in a fixed order, in parallel
//! (`--jobs`), optionally as one `--shard` of several, stopped on a whole row by Ctrl-C or
//! SIGTERM (src/cli/interrupt.rs) and continued by `--resume FILE` (src/cli/resume.rs);
//! `phugoid merge` (src/cli/merge.rs) joins the shards back into the single-process output.

use clap::Args;

use super::output::{self, Stream};
use super::{Failure, LawArgs, TrimOption, choice};
use super::{interrupt, resume};
use phugoid::quality::{Category, Class, FlightPhase, Mission, Request, SpeedRange, Standard};
use phugoid::report::sweep::{Layout, Summary, SweepFormat};
use phugoid::report::{self, Value};
use phugoid::sweep::{self, Analyses, Axis, AxisKey, Shard, Sweep, Vary};
use phugoid::units::UnitSystem;

/// Rows of a `--format table` sweep (held in memory until the end).
const TABLE_ROWS: u128 = 10_000;

#[derive(Args)]
pub struct SweepArgs {
    /// Aircraft definition (TOML), e.g. aircraft/f16.toml.
    pub file: std::path::PathBuf,
    /// An axis KEY=VALUES: a trim quantity (speed, mach, altitude, gamma, bank, turn-rate,
    /// load-factor, pitch-rate, beta, rudder, bank-limit, throttle) or a numeric key of the
    /// file (nonlinear.x_cg_cbar, mass.weight), values a list or range
    /// (130..900ft/s:10ft/s, 0.25,0.30,0.35). Repeatable: the product, last axis fastest.
    #[arg(long, value_name = "KEY=VALUES", allow_hyphen_values = true)]
    pub over: Vec<String>,
    /// A CSV table of conditions instead of --over: a header of keys (as --over), one
    /// condition per row (values with units allowed).
    #[arg(long, value_name = "FILE.csv", conflicts_with = "over")]
    pub cases: Option<std::path::PathBuf>,
    /// The analyses of each condition: trim, modes, flying-qualities (comma-separated).
    #[arg(
        long,
        value_name = "LIST",
        default_value = "trim,modes",
        value_delimiter = ','
    )]
    pub analysis: Vec<String>,
    #[command(flatten)]
    pub trim: TrimOption,
    /// Override a quantity of the aircraft file for every condition, e.g.
    /// --set nonlinear.engine_angular_momentum=0.
    #[arg(long, value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Airplane class for flying-qualities (MIL-F-8785C 1.3).
    #[arg(long, value_parser = choice::<Class>(), ignore_case = true)]
    pub class: Option<Class>,
    /// Flight Phase for flying-qualities (sets the Category).
    #[arg(long, value_parser = choice::<FlightPhase>(), ignore_case = true)]
    pub phase: Option<FlightPhase>,
    /// Flight Phase Category directly (A, B, C), instead of --phase.
    #[arg(long, value_parser = choice::<Category>(), ignore_case = true, conflicts_with = "phase")]
    pub category: Option<Category>,
    /// Which standard's numbers to apply.
    #[arg(long, value_parser = choice::<Standard>(), ignore_case = true, default_value = "8785C")]
    pub standard: Standard,
    /// Speed range of the roll-performance tables (Class III and IV).
    #[arg(long, value_parser = choice::<SpeedRange>(), ignore_case = true)]
    pub speed_range: Option<SpeedRange>,
    /// Control laws closed before the analyses (as on `phugoid modes`).
    #[command(flatten)]
    pub law: LawArgs,
    /// Monte Carlo: this many samples per condition of the grid (one condition without
    /// --over), each with its own draw of every --vary.
    #[arg(long, value_name = "N")]
    pub samples: Option<u64>,
    /// Seed of the dispersions (same seed, same rows, on any machine and any --jobs).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// A dispersion of a numeric file key: KEY=normal(MEAN,SD) or KEY=uniform(LOW,HIGH);
    /// a trailing * multiplies the file's value (normal(1,0.1)*), percentages change it
    /// relatively (uniform(-5%,+5%)), otherwise the draw is the value. Repeatable.
    #[arg(long, value_name = "KEY=DIST", allow_hyphen_values = true)]
    pub vary: Vec<String>,
    /// With --samples: print the summary (count, mean, quantiles, share at each Level per
    /// output) instead of the rows.
    #[arg(long)]
    pub summary: bool,
    /// Threads [default: the machine's cores]. The rows do not depend on it.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Run the K-th of N slices of the sweep (whole blocks of rows); default from
    /// SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT when set. `phugoid merge` joins them.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Continue the interrupted sweep written to FILE (csv or jsonl): the rows already
    /// there are checked to be this sweep's and kept, the rest are computed and appended;
    /// the file ends as an uninterrupted run would have written it. Give the same command
    /// as the interrupted run plus --resume (instead of -o FILE).
    #[arg(long, value_name = "FILE")]
    pub resume: Option<std::path::PathBuf>,
    /// Run a sweep of more than 10^9 conditions.
    #[arg(long)]
    pub yes: bool,
    /// Output units of lengths, speeds and forces; default: the aircraft file's.
    #[arg(long, value_parser = choice::<UnitSystem>(), ignore_case = true)]
    pub units: Option<UnitSystem>,
    /// Output format: table (small sweeps), csv or jsonl (streamed).
    #[arg(long, value_parser = choice::<SweepFormat>(), ignore_case = true, default_value = "table")]
    pub format: SweepFormat,
}

/// The analyses named by `--analysis`.
fn analyses(args: &SweepArgs) -> Result<Analyses, Failure> {
    let mut modes = false;
    let mut quality = false;
    let mut trim = false;
    for a in &args.analysis {
        match a.trim() {
            "trim" => trim = true,
            "modes" => modes = true,
            "flying-qualities" | "flying_qualities" => quality = true,
            other => {
                let known = ["trim", "modes", "flying-qualities"];
                let mut msg =
                    format!("--analysis {other}: the analyses are trim, modes, flying-qualities");
                if let Some(s) = phugoid::suggest::did_you_mean(other, &known) {
                    msg.push_str(&format!("; did you mean `{s}`?"));
                }
                return Err(Failure::input(msg));
            }
        }
    }
    let quality = if quality {
        let class = args.class.ok_or_else(|| {
            Failure::input("--analysis flying-qualities needs --class and --phase (or --category)")
        })?;
        let category = match (args.phase, args.category) {
            (Some(p), _) => p.category(),
            (None, Some(c)) => c,
            (None, None) => {
                return Err(Failure::input(
                    "--analysis flying-qualities needs --phase or --category",
                ));
            }
        };
        Some(Request {
            mission: Mission {
                standard: args.standard,
                class,
                category,
                phase: args.phase,
            },
            speed_range: args.speed_range,
            airspeed_m_s: None,
            alpha_axes_rad: 0.0,
        })
    } else {
        None
    };
    Ok(Analyses {
        trim,
        modes,
        quality,
    })
}

/// The shard to run: `--shard`, else Slurm's array variables, else the whole sweep.
fn shard(args: &SweepArgs) -> Result<Option<Shard>, Failure> {
    if let Some(text) = &args.shard {
        return Shard::parse(text)
            .map(Some)
            .map_err(|e| Failure::input(format!("--shard: {e}")));
    }
    let var = |name: &str| std::env::var(name).ok();
    match (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
        (Some(id), Some(count)) => {
            let num = |name: &str, t: &str| {
                t.trim()
                    .parse::<u64>()
                    .map_err(|_| Failure::input(format!("{name}={t}: not a non-negative integer")))
            };
            let id = num("SLURM_ARRAY_TASK_ID", &id)?;
            let min = match var("SLURM_ARRAY_TASK_MIN") {
                Some(m) => num("SLURM_ARRAY_TASK_MIN", &m)?,
                None => 0,
            };
            let count = num("SLURM_ARRAY_TASK_COUNT", &count)?;
            let k = id.checked_sub(min).map_or(0, |k| k + 1);
            Shard::new(k, count)
                .map(Some)
                .map_err(|e| Failure::input(format!("SLURM_ARRAY_TASK_ID/COUNT: {e}")))
        }
        _ => Ok(None),
    }
}

/// The base trim condition (`--trim`) and the file overrides every condition has.
type Base = (
    Option<phugoid::flight_condition::TrimRequest>,
    Vec<(String, String)>,
);

/// The base condition's flags and the sweep's base overrides (`--trim "… --set …"` and
/// `--set`).
fn base(args: &SweepArgs) -> Result<Base, Failure> {
    let flags = args.trim.flags(&args.file)?;
    let mut overrides = Vec::new();
    if let Some(f) = &flags {
        overrides.extend(super::trim::overrides(&f.set)?);
    }
    overrides.extend(super::trim::overrides(&args.set)?);
    Ok((flags.map(|f| f.request()), overrides))
}

/// Read a table of cases: a header of keys, one condition per line.
fn cases(
    path: &std::path::Path,
    doc: &toml::Table,
    units: UnitSystem,
) -> Result<(Vec<AxisKey>, Vec<Vec<f64>>), Failure> {
    let (name, text) = output::read_input(path)?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines
        .next()
        .ok_or_else(|| Failure::input(format!("{name}: no header row of keys")))?;
    let keys = header
        .split(',')
        .map(|k| AxisKey::parse(k, doc))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Failure::input(format!("{name}: {e}")))?;
    let mut rows = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != keys.len() {
            return Err(Failure::of(sweep::SweepError::Cases {
                path: name.clone(),
                line: i + 1,
                why: format!("{} values for {} keys", cells.len(), keys.len()),
            }));
        }
        let row = keys
            .iter()
            .zip(&cells)
            .map(|(k, c)| k.value(c, units))
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| {
                Failure::of(sweep::SweepError::Cases {
                    path: name.clone(),
                    line: i + 1,
                    why: e.to_string(),
                })
            })?;
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(Failure::input(format!(
            "{name}: no conditions below the header"
        )));
    }
    Ok((keys, rows))
}

/// The sweep the arguments describe, and its fingerprint (for shards).
fn build(args: &SweepArgs) -> Result<(Sweep, String), Failure> {
    let (name, text) = output::read_input(&args.file)?;
    let doc = phugoid::aircraft::parse_table(&name, &text).map_err(Failure::of)?;
    let (base, overrides) = base(args)?;
    let probe = super::load_aircraft(&args.file, &overrides)?;
    let units = probe.units;
    let analyses = analyses(args)?;
    let laws: Vec<phugoid::control::Law> = super::law_sequence(&args.law, &args.file)?
        .into_iter()
        .map(|(_, l)| l)
        .collect();
    let vary = args
        .vary
        .iter()
        .map(|v| Vary::parse(v, &doc))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| Failure::input(format!("--vary {e}")))?;
    let samples = match (args.samples, vary.is_empty()) {
        (Some(0), _) => return Err(Failure::input("--samples 0: give at least one sample")),
        (Some(n), _) => n,
        (None, false) => return Err(Failure::input("--vary needs --samples N")),
        (None, true) => 0,
    };
    if args.summary && samples == 0 {
        return Err(Failure::input(
            "--summary summarizes a Monte Carlo sweep: give --samples",
        ));
    }
    let mut id_parts: Vec<String> = vec![
        "phugoid sweep 1".into(),
        text.clone(),
        format!("{:?}", args.over),
        format!("{:?}", args.analysis),
        format!("{:?}", args.trim.trim),
        format!("{:?}", args.set),
        format!(
            "{:?} {:?} {:?} {:?} {:?}",
            args.class.map(phugoid::choice::Choice::name),
            args.phase.map(phugoid::choice::Choice::name),
            args.category.map(phugoid::choice::Choice::name),
            phugoid::choice::Choice::name(args.standard),
            args.speed_range.map(phugoid::choice::Choice::name)
        ),
        format!(
            "{:?} {:?} {:?}",
            args.law.law, args.law.feedback, args.law.actuator
        ),
        format!(
            "{:?} {} {:?} {}",
            args.samples, args.seed, args.vary, args.summary
        ),
        format!(
            "{:?} {}",
            args.units.map(phugoid::choice::Choice::name),
            phugoid::choice::Choice::name(args.format)
        ),
    ];
    let sweep = if let Some(path) = &args.cases {
        let (keys, rows) = cases(path, &doc, units)?;
        id_parts.push(output::read_input(path)?.1);
        Sweep::with_cases(
            &name, &text, overrides, base, keys, rows, vary, samples, args.seed, analyses, laws,
        )
    } else {
        let axes = args
            .over
            .iter()
            .map(|o| Axis::parse(o, &doc, units))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| Failure::input(format!("--over {e}")))?;
        Sweep::new(
            &name, &text, overrides, base, axes, vary, samples, args.seed, analyses, laws,
        )
    }
    .map_err(Failure::of)?;
    let refs: Vec<&str> = id_parts.iter().map(String::as_str).collect();
    Ok((sweep, sweep::fingerprint(&refs)))
}

/// Whether two paths name the same file (or the same path when one does not exist).
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

/// The first line of a shard: what it is a part of.
fn shard_line(
    format: SweepFormat,
    id: &str,
    shard: Shard,
    rows: &std::ops::Range<u64>,
    total: u64,
) -> String {
    let meta = format!(
        "{{\"sweep\":\"{id}\",\"shard\":{},\"of\":{},\"first\":{},\"end\":{},\"total\":{total}}}",
        shard.k, shard.n, rows.start, rows.end
    );
    match format {
        SweepFormat::Jsonl => format!("{{\"phugoid_shard\":{meta}}}\n"),
        _ => format!("# phugoid-shard {meta}\n"),
    }
}

pub fn run(
    args: &SweepArgs,
    output_file: Option<&std::path::Path>,
) -> Result<Option<String>, Failure> {
    let (sweep, id) = build(args)?;
    let total = sweep.len();
    if total > sweep::CONFIRM_ABOVE && !args.yes {
        return Err(Failure::input(format!(
            "{}; give --yes to run it",
            sweep::SweepError::TooLarge { count: total }
        )));
    }
    let total = u64::try_from(total).map_err(|_| {
        Failure::input(format!(
            "the sweep has {total} conditions: too many to number"
        ))
    })?;
    let shard = shard(args)?;
    let rows = match shard {
        Some(s) => sweep::shard_range(total, s),
        None => 0..total,
    };
    if args.format == SweepFormat::Table
        && (rows.end - rows.start) as u128 > TABLE_ROWS
        && !args.summary
    {
        return Err(Failure::input(format!(
            "--format table holds the rows until the end: {} rows is more than {TABLE_ROWS}; \
             use --format csv or jsonl (streamed)",
            rows.end - rows.start
        )));
    }
    if shard.is_some() && (args.format == SweepFormat::Table || args.summary) {
        return Err(Failure::input(
            "a shard is written as --format csv or jsonl (without --summary), for `phugoid merge`",
        ));
    }
    let units = args.units.unwrap_or(sweep.units());
    let layout = Layout::new(&sweep, units);
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(Failure::input("--jobs 0: give at least one thread"));
    }
    let streamed = args.format != SweepFormat::Table && !args.summary;
    let mut header = String::new();
    if let (true, Some(s)) = (streamed, shard) {
        header.push_str(&shard_line(args.format, &id, s, &rows, total));
    }
    if let (true, SweepFormat::Csv) = (streamed, args.format) {
        header.push_str(&layout.csv_header());
    }
    let existing = match &args.resume {
        None => None,
        Some(path) => {
            if !streamed {
                return Err(Failure::input(
                    "--resume continues a streamed sweep: --format csv or jsonl, without --summary",
                ));
            }
            if output_file.is_some_and(|o| !same_file(o, path)) {
                return Err(Failure::input(
                    "--resume FILE writes to FILE: give no -o (or the same file)",
                ));
            }
            let e = resume::read(path, &header, rows.clone(), args.format, &sweep, &layout)?;
            Some((path.clone(), e))
        }
    };
    let (start, next) = existing
        .as_ref()
        .map_or((rows.start, rows.start), |(_, e)| (e.start, e.next));
    let mut out = match (&existing, streamed) {
        (None, true) => {
            let mut o = Stream::open(output_file)?;
            o.write(&header)?;
            Some(o)
        }
        _ => None,
    };
    // A resumed file is only touched once the rows computed again match it.
    let mut pending = existing
        .as_ref()
        .map(|(p, e)| (p.clone(), e.keep, e.write_header));
    let stop = if streamed {
        interrupt::catch()
    } else {
        &std::sync::atomic::AtomicBool::new(false)
    };
    let progress = if streamed {
        interrupt::Progress::new(rows.end - next)
    } else {
        interrupt::Progress::new(0)
    };
    let resume_shown = args
        .resume
        .as_ref()
        .map_or(String::new(), |p| p.display().to_string());
    let tail: &[String] = existing.as_ref().map_or(&[], |(_, e)| &e.tail);
    let mut table = report::DataTable {
        title: format!(
            "{}: sweep of {} conditions",
            sweep.reference_aircraft().map_or("", |a| a.name.as_str()),
            total
        ),
        columns: layout.columns.clone(),
        rows: Vec::new(),
    };
    let mut summary = args.summary.then(|| Summary::new(&layout));
    let (mut failed, mut trims, mut iterations) = (0u64, 0u64, 0u64);
    let format = args.format;
    let compute = |range: std::ops::Range<u64>| -> Vec<(Vec<Value>, String, bool, usize)> {
        sweep
            .evaluate(range)
            .into_iter()
            .map(|(c, o)| {
                let cells = layout.cells(&c, &o);
                let line = match format {
                    SweepFormat::Csv if streamed => layout.csv_row(&cells),
                    SweepFormat::Jsonl if streamed => layout.jsonl_row(&cells),
                    _ => String::new(),
                };
                let iters = o.trim.as_ref().map_or(0, |t| t.iterations);
                (cells, line, o.failure.is_some(), iters)
            })
            .collect()
    };
    let mut row = start;
    sweep::run_blocks_until(start..rows.end, jobs, stop, compute, |block| {
        for (cells, line, fail, iters) in block {
            row += 1;
            if row - 1 < next {
                if tail[(row - 1 - start) as usize] != line {
                    return Err(Failure::input(format!(
                        "--resume {resume_shown}: row {} differs from the row this sweep \
                         computes (another aircraft file, trim condition, analysis or phugoid \
                         version?); the file is left as it is",
                        row - 1
                    )));
                }
                continue;
            }
            failed += u64::from(fail);
            if iters > 0 {
                trims += 1;
                iterations += iters as u64;
            }
            if let Some((path, keep, write_header)) = pending.take() {
                let mut o = Stream::append(&path, keep)?;
                if write_header {
                    o.write(&header)?;
                }
                out = Some(o);
            }
            match (&mut out, &mut summary) {
                (Some(o), _) => {
                    o.write(&line)?;
                    progress.inc(1);
                    if o.is_closed() {
                        return Ok(false);
                    }
                }
                (None, Some(s)) => s.add(&cells),
                (None, None) => {
                    // Row numbers as integers in the table.
                    let mut cells = cells;
                    if let Some(Value::Number(i)) = cells.first() {
                        cells[0] = Value::Text(format!("{i}"));
                    }
                    table.rows.push(cells)
                }
            }
        }
        Ok::<bool, Failure>(true)
    })?;
    progress.clear();
    if let Some((path, keep, write_header)) = pending.take()
        && (write_header || row >= rows.end)
    {
        // Nothing new to add, or interrupted before: the file still drops a partial line
        // or gets its header when the sweep is complete.
        let mut o = Stream::append(&path, keep)?;
        if write_header {
            o.write(&header)?;
        }
        out = Some(o);
    }
    let n = row.max(next) - next;
    if sweep.trims() && trims > 0 {
        eprintln!(
            "note: {trims} trims in {iterations} iterations ({:.1} per trim; each block of {} \
             conditions continues from its neighbour)",
            iterations as f64 / trims as f64,
            sweep::BLOCK
        );
    }
    if failed > 0 {
        eprintln!(
            "warning: {failed} of {n} conditions failed (see the status and message columns)"
        );
    }
    if let Some(o) = out {
        o.finish()?;
    }
    if let Some((name, code)) = interrupt::caught() {
        let done = row.max(next) - rows.start;
        let dest = match (&existing, output_file) {
            (Some((p, _)), _) => p.display().to_string(),
            (None, Some(p)) => p.display().to_string(),
            (None, None) => "stdout".to_string(),
        };
        let again = match dest.as_str() {
            "stdout" => "the file stdout went to".to_string(),
            d => d.to_string(),
        };
        return Err(Failure {
            code,
            message: format!(
                "interrupted by {name}: {done} of {} rows written to {dest} (whole rows, in \
                 order); continue with the same command and --resume {again}",
                rows.end - rows.start
            ),
            partial: None,
        });
    }
    if streamed {
        return Ok(None);
    }
    let shown = match &summary {
        Some(s) => s.table(&format!(
            "{}: summary of {total} samples",
            table.title.split(':').next().unwrap_or("")
        )),
        None => table,
    };
    Ok(Some(match format {
        SweepFormat::Table => report::render_tables(&[shown]),
        SweepFormat::Csv => report::render_csv(&shown).map_err(Failure::analysis)?,
        SweepFormat::Jsonl => {
            let l = Layout::plain(&shown.columns);
            shown.rows.iter().map(|r| l.jsonl_row(r)).collect()
        }
    }))
}
