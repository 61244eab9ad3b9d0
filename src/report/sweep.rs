//! The rows of a sweep (`phugoid sweep`): one row per condition with stable column names —
//! the condition, `status` and `message`, the trim (`trim_*`, the quantities of
//! `phugoid trim`), mode metrics by mode name, and the flying-qualities Level of each
//! criterion (`level_*`, 1–3, 4 for worse than Level 3) — as CSV lines, JSON Lines or a
//! table; and the summary of a Monte Carlo sweep (quantiles and the share at each Level).

use super::{DataTable, Value, cell_text};
use crate::choice::Choice;
use crate::modes::{ModalAnalysis, ModeKind};
use crate::quality::{self, Level};
use crate::sweep::{AxisKey, Condition, Outcome, Sweep};
use crate::units::{Dimension, UnitSystem};

crate::choice::choice! {
    /// Output format of a sweep.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub enum SweepFormat {
        /// An aligned table (small sweeps: the rows are held until the end).
        Table = "table",
        /// Comma-separated values, one header row, streamed.
        Csv = "csv",
        /// JSON Lines: one JSON object per row, streamed.
        Jsonl = "jsonl",
    }
}

/// Mode metrics, by mode: (column, mode, metric).
const MODE_COLUMNS: [(&str, ModeKind, Metric); 10] = [
    ("short_period_wn_rad_s", ModeKind::ShortPeriod, Metric::Wn),
    ("short_period_zeta", ModeKind::ShortPeriod, Metric::Zeta),
    ("phugoid_wn_rad_s", ModeKind::Phugoid, Metric::Wn),
    ("phugoid_zeta", ModeKind::Phugoid, Metric::Zeta),
    ("phugoid_period_s", ModeKind::Phugoid, Metric::Period),
    ("dutch_roll_wn_rad_s", ModeKind::DutchRoll, Metric::Wn),
    ("dutch_roll_zeta", ModeKind::DutchRoll, Metric::Zeta),
    ("roll_tau_s", ModeKind::Roll, Metric::Tau),
    ("spiral_tau_s", ModeKind::Spiral, Metric::Tau),
    ("spiral_t2_s", ModeKind::Spiral, Metric::TDouble),
];

#[derive(Debug, Clone, Copy)]
enum Metric {
    Wn,
    Zeta,
    Period,
    Tau,
    TDouble,
}

/// The columns of a sweep and how to fill them.
#[derive(Debug, Clone)]
pub struct Layout {
    /// Column names, in order.
    pub columns: Vec<String>,
    units: UnitSystem,
    keys: Vec<AxisKey>,
    samples: bool,
    varied: usize,
    trim: Option<Vec<String>>,
    modes: bool,
    criteria: Option<Vec<String>>,
}

/// Column name of an axis, with its unit in `units`: `speed_ft_s`, `altitude_m`,
/// `gamma_deg`, `mach`, or the file key as written (`nonlinear.x_cg_cbar`).
pub fn axis_column(key: &AxisKey, units: UnitSystem) -> String {
    match key {
        AxisKey::File(k) => k.clone(),
        AxisKey::Trim(k) => {
            let base = k.name().replace('-', "_");
            match k.dimension() {
                Dimension::Dimensionless => base,
                Dimension::Angle => format!("{base}_deg"),
                Dimension::AngularRate => format!("{base}_deg_s"),
                d => format!("{base}_{}", units.symbol(d).replace('/', "_")),
            }
        }
    }
}

/// An axis value (SI for trim keys) in the column's unit, rounded to 12 significant
/// digits so that a typed `440ft/s` shows as 440 (not 439.99999999999994 after the round
/// trip through m/s).
fn axis_value(key: &AxisKey, v: f64, units: UnitSystem) -> f64 {
    let tidy = |x: f64| format!("{x:.11e}").parse().unwrap_or(x);
    match key {
        AxisKey::File(_) => v,
        AxisKey::Trim(k) => match k.dimension() {
            Dimension::Dimensionless => v,
            Dimension::Angle | Dimension::AngularRate => tidy(v.to_degrees()),
            d => tidy(units.value_from_si(v, d)),
        },
    }
}

/// The `level_*` names of the criteria a mission checks (a repeated quantity gets its
/// paragraph appended).
fn criterion_names(criteria: &[quality::CriterionResult]) -> Vec<String> {
    let mut names: Vec<String> = Vec::with_capacity(criteria.len());
    for c in criteria {
        let mut n = format!("level_{}", c.quantity);
        if names.contains(&n) {
            n = format!("{n}_{}", c.paragraph.replace('.', "_"));
        }
        names.push(n);
    }
    names
}

/// The criteria of a mission, from an assessment of nothing measured.
fn mission_criteria(request: &quality::Request) -> Vec<String> {
    let data = quality::FlightData {
        short_period: Err(String::new()),
        phugoid: Err(String::new()),
        speed_divergence: None,
        n_alpha: Err(String::new()),
        n_alpha_method: String::new(),
        n_alpha_approx: None,
        one_over_t_theta2: Err(String::new()),
        flight_path_slope: Err(String::new()),
        dutch_roll: Err(String::new()),
        phi_over_beta: None,
        roll_root: Err(String::new()),
        spiral_root: Err(String::new()),
        roll_spiral: Err(String::new()),
        step_roll: Err(String::new()),
        roll_time: Err(String::new()),
        time_delay_s: None,
        roll_time_delay_s: None,
    };
    criterion_names(&quality::assess(&data, &request.mission).criteria)
}

impl Layout {
    /// The columns of `sweep`, with lengths, speeds and forces in `units`.
    pub fn new(sweep: &Sweep, units: UnitSystem) -> Layout {
        let keys = sweep.keys().to_vec();
        let mut columns = vec!["index".to_string()];
        let samples = sweep.samples() > 0;
        if samples {
            columns.push("sample".to_string());
        }
        columns.extend(keys.iter().map(|k| axis_column(k, units)));
        columns.extend(sweep.vary().iter().map(|v| v.key.clone()));
        columns.extend(["status".to_string(), "message".to_string()]);
        let trim = match (
            sweep.analyses().trim && sweep.trims(),
            sweep.reference_model(),
        ) {
            (true, Some(m)) => Some(super::trim::quantity_names(m, units)),
            _ => None,
        };
        if let Some(t) = &trim {
            columns.extend(t.iter().map(|n| format!("trim_{n}")));
            columns.push("trim_iterations".to_string());
        }
        let modes = sweep.analyses().modes;
        if modes {
            columns.extend(MODE_COLUMNS.iter().map(|(c, _, _)| c.to_string()));
        }
        let criteria = sweep.analyses().quality.as_ref().map(mission_criteria);
        if let Some(c) = &criteria {
            columns.extend(c.iter().cloned());
            columns.push("level_overall".to_string());
        }
        Layout {
            columns,
            units,
            keys,
            samples,
            varied: sweep.vary().len(),
            trim,
            modes,
            criteria,
        }
    }

    /// The leading cells of a row that name its condition (index, sample, axis values,
    /// drawn dispersions): what `sweep --resume` checks in the rows of a file.
    pub fn condition_cells(&self, c: &Condition) -> Vec<Value> {
        let mut row: Vec<Value> = Vec::with_capacity(self.columns.len());
        row.push(Value::Number(c.index as f64));
        if self.samples {
            row.push(Value::Number(c.sample as f64));
        }
        for (k, &v) in self.keys.iter().zip(&c.values) {
            row.push(Value::Number(axis_value(k, v, self.units)));
        }
        row.extend(c.varied.iter().take(self.varied).map(|&v| Value::Number(v)));
        row
    }

    /// The cells of one row (as long as [`Layout::columns`]).
    pub fn cells(&self, c: &Condition, o: &Outcome) -> Vec<Value> {
        let mut row = self.condition_cells(c);
        match &o.failure {
            Some(f) => {
                row.push(Value::Text(f.stage.name().to_string()));
                row.push(Value::Text(f.message.clone()));
            }
            None => {
                row.push(Value::Text("ok".to_string()));
                let warnings: Vec<String> = o
                    .trim
                    .iter()
                    .flat_map(|t| &t.warnings)
                    .map(ToString::to_string)
                    .collect();
                row.push(if warnings.is_empty() {
                    Value::Empty
                } else {
                    Value::Text(format!("warning: {}", warnings.join("; ")))
                });
            }
        }
        if let Some(names) = &self.trim {
            match (&o.trim, &o.model) {
                (Some(t), Some(m)) => {
                    let q = super::trim::quantities(t, m, self.units);
                    for n in names {
                        row.push(
                            q.iter()
                                .find(|(name, _)| name == n)
                                .map_or(Value::Empty, |(_, v)| Value::Number(*v)),
                        );
                    }
                    row.push(Value::Number(t.iterations as f64));
                }
                _ => row.extend(std::iter::repeat_n(Value::Empty, names.len() + 1)),
            }
        }
        if self.modes {
            for (_, kind, metric) in MODE_COLUMNS {
                row.push(mode_metric(&o.modes, kind, metric).map_or(Value::Empty, Value::Number));
            }
        }
        if let Some(names) = &self.criteria {
            match &o.assessment {
                Some(a) => {
                    let got = criterion_names(&a.criteria);
                    for n in names {
                        let level = got
                            .iter()
                            .position(|g| g == n)
                            .and_then(|i| a.criteria[i].level);
                        row.push(level_cell(level));
                    }
                    row.push(level_cell(a.overall));
                }
                None => row.extend(std::iter::repeat_n(Value::Empty, names.len() + 1)),
            }
        }
        row
    }

    /// A layout of plain columns (for rendering another table of cells as JSON Lines).
    pub fn plain(columns: &[String]) -> Layout {
        Layout {
            columns: columns.to_vec(),
            units: UnitSystem::Si,
            keys: Vec::new(),
            samples: false,
            varied: 0,
            trim: None,
            modes: false,
            criteria: None,
        }
    }

    /// The CSV header line.
    pub fn csv_header(&self) -> String {
        csv_line(self.columns.iter().cloned())
    }

    /// One row as a CSV line (numbers at full precision, as every CSV of phugoid).
    pub fn csv_row(&self, cells: &[Value]) -> String {
        csv_line(cells.iter().map(|v| cell_text(v, true)))
    }

    /// One row as a JSON object on one line, keys in column order; empty cells are null.
    pub fn jsonl_row(&self, cells: &[Value]) -> String {
        let mut s = String::with_capacity(64 * cells.len());
        s.push('{');
        for (i, (name, v)) in self.columns.iter().zip(cells).enumerate() {
            if i > 0 {
                s.push(',');
            }
            s.push_str(&serde_json::to_string(name).unwrap_or_default());
            s.push(':');
            match v {
                Value::Number(x) => s.push_str(&crate::units::format_number_exact(*x)),
                Value::Text(t) => s.push_str(&serde_json::to_string(t).unwrap_or_default()),
                Value::Empty => s.push_str("null"),
            }
        }
        s.push_str("}\n");
        s
    }
}

fn level_cell(level: Option<Level>) -> Value {
    level.map_or(Value::Empty, |l| Value::Number(f64::from(l.number())))
}

fn mode_metric(analyses: &[ModalAnalysis], kind: ModeKind, metric: Metric) -> Option<f64> {
    let mode = analyses
        .iter()
        .flat_map(|a| a.modes.iter().map(move |m| (a, m)))
        .find(|(_, m)| m.kind == kind)?;
    let (a, m) = mode;
    // Metrics in seconds only for models in seconds.
    if a.time_unit != "s" {
        return None;
    }
    let x = &m.metrics;
    match metric {
        Metric::Wn => x.wn,
        Metric::Zeta => x.zeta,
        Metric::Period => x.period,
        Metric::Tau => x.tau,
        Metric::TDouble => x.t_double,
    }
}

fn csv_line(cells: impl Iterator<Item = String>) -> String {
    let mut w = csv::WriterBuilder::new().from_writer(Vec::with_capacity(256));
    let v: Vec<String> = cells.collect();
    let _ = w.write_record(&v);
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// The summary of a Monte Carlo sweep, accumulated row by row: the numbers of every
/// output column (memory grows with the number of samples: 8 bytes per number).
#[derive(Debug, Clone)]
pub struct Summary {
    columns: Vec<(usize, String, bool)>,
    values: Vec<Vec<f64>>,
    rows: usize,
}

/// Quantiles of the summary, in its column order.
const QUANTILES: [(&str, f64); 5] = [
    ("p05", 0.05),
    ("p25", 0.25),
    ("p50", 0.5),
    ("p75", 0.75),
    ("p95", 0.95),
];

impl Summary {
    /// A summary of the output columns of `layout` (every column after `message`).
    pub fn new(layout: &Layout) -> Summary {
        let first = layout
            .columns
            .iter()
            .position(|c| c == "message")
            .map_or(0, |i| i + 1);
        let columns: Vec<(usize, String, bool)> = layout
            .columns
            .iter()
            .enumerate()
            .skip(first)
            .map(|(i, c)| (i, c.clone(), c.starts_with("level_")))
            .collect();
        Summary {
            values: vec![Vec::new(); columns.len()],
            columns,
            rows: 0,
        }
    }

    /// Add one row's cells.
    pub fn add(&mut self, cells: &[Value]) {
        self.rows += 1;
        for (j, (i, _, _)) in self.columns.iter().enumerate() {
            if let Some(Value::Number(x)) = cells.get(*i) {
                self.values[j].push(*x);
            }
        }
    }

    /// The summary table: per output, the count of values, mean, min, quantiles (type 7),
    /// max, and for Level columns the fraction of all rows at each Level (and unevaluated).
    pub fn table(&self, title: &str) -> DataTable {
        let mut columns = vec!["output", "count", "mean", "min"];
        columns.extend(QUANTILES.iter().map(|(n, _)| *n));
        columns.extend([
            "max",
            "level_1",
            "level_2",
            "level_3",
            "level_worse_than_3",
            "not_evaluated",
        ]);
        let mut t = DataTable::new(title, &columns);
        let n_rows = self.rows.max(1) as f64;
        for ((_, name, is_level), values) in self.columns.iter().zip(&self.values) {
            let mut sorted = values.clone();
            sorted.sort_by(f64::total_cmp);
            let mut row: Vec<Value> = vec![name.clone().into(), (sorted.len() as f64).into()];
            let num = |x: Option<f64>| x.map_or(Value::Empty, Value::Number);
            if *is_level || sorted.is_empty() {
                row.extend(std::iter::repeat_n(Value::Empty, 3 + QUANTILES.len()));
            } else {
                let mean = sorted.iter().sum::<f64>() / sorted.len() as f64;
                row.push(Value::Number(mean));
                row.push(num(sorted.first().copied()));
                for (_, p) in QUANTILES {
                    row.push(num(crate::sweep::quantile(&sorted, p)));
                }
                row.push(num(sorted.last().copied()));
            }
            if *is_level {
                for l in 1..=4 {
                    let k = sorted.iter().filter(|&&x| x == f64::from(l)).count();
                    row.push(Value::Number(k as f64 / n_rows));
                }
                row.push(Value::Number((self.rows - sorted.len()) as f64 / n_rows));
            } else {
                row.extend(std::iter::repeat_n(Value::Empty, 5));
            }
            t.rows.push(row);
        }
        t
    }
}
