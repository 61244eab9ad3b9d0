//! Tables and JSON for `phugoid simulate`, built from a [`TimeResponse`]: the time history
//! (one row per output time, `time_s` then the chosen signals, units in the names), and a
//! summary (initial and final values, extremes and when they occur, the integrator's
//! counters and why the run stopped).

use serde::Serialize;

use super::{DataTable, Value};
use crate::simulate::{Channel, IntegratorStats, SignalGroup, Termination, TimeResponse, Warning};

/// The time history: `time_s` and the given channels, one row per output time.
pub fn history_table(response: &TimeResponse, channels: &[&Channel]) -> DataTable {
    let mut columns = vec!["time_s".to_string()];
    columns.extend(channels.iter().map(|c| c.name.clone()));
    let rows = (0..response.len())
        .map(|k| {
            std::iter::once(Value::Number(response.time_s[k]))
                .chain(channels.iter().map(|c| Value::Number(c.values[k])))
                .collect()
        })
        .collect();
    DataTable {
        title: "Time history".to_string(),
        columns,
        rows,
    }
}

/// Per signal: unit, initial, final, minimum and maximum with their times.
pub fn summary_table(response: &TimeResponse, channels: &[&Channel]) -> DataTable {
    let mut t = DataTable::new(
        "Signals",
        &[
            "signal", "unit", "initial", "final", "min", "t_min_s", "max", "t_max_s",
        ],
    );
    for c in channels {
        let (mut kmin, mut kmax) = (None::<usize>, None::<usize>);
        for (k, v) in c.values.iter().enumerate() {
            if !v.is_finite() {
                continue;
            }
            if kmin.is_none_or(|i| *v < c.values[i]) {
                kmin = Some(k);
            }
            if kmax.is_none_or(|i| *v > c.values[i]) {
                kmax = Some(k);
            }
        }
        let num = |k: Option<usize>, of_time: bool| match k {
            Some(k) if of_time => Value::Number(response.time_s[k]),
            Some(k) => Value::Number(c.values[k]),
            None => Value::Empty,
        };
        let first = c
            .values
            .first()
            .copied()
            .map_or(Value::Empty, Value::Number);
        let last = c.values.last().copied().map_or(Value::Empty, Value::Number);
        t.rows.push(vec![
            c.name.as_str().into(),
            c.unit.as_str().into(),
            first,
            last,
            num(kmin, false),
            num(kmin, true),
            num(kmax, false),
            num(kmax, true),
        ]);
    }
    t
}

/// How the run went: final time, steps taken and rejected, evaluations, why it stopped,
/// and the warnings.
pub fn run_table(response: &TimeResponse) -> DataTable {
    let mut t = DataTable::new("Run", &["item", "value"]);
    let stats = response.stats.unwrap_or_default();
    let count = |n: u64| Value::Text(n.to_string());
    t.rows
        .push(vec!["output rows".into(), count(response.len() as u64)]);
    t.rows.push(vec![
        "final time (s)".into(),
        Value::Number(stats.final_time_s),
    ]);
    t.rows.push(vec!["steps taken".into(), count(stats.steps)]);
    t.rows
        .push(vec!["steps rejected".into(), count(stats.rejected)]);
    t.rows.push(vec![
        "derivative evaluations".into(),
        count(stats.evaluations),
    ]);
    t.rows.push(vec![
        "stopped because".into(),
        response.termination.describe().into(),
    ]);
    for w in &response.warnings {
        t.rows
            .push(vec!["warning".into(), w.message.as_str().into()]);
    }
    t
}

/// One channel in the JSON document.
#[derive(Debug, Serialize)]
pub struct ChannelJson<'a> {
    /// Name with unit.
    pub name: &'a str,
    /// Unit symbol.
    pub unit: &'a str,
    /// State, input or output.
    pub group: SignalGroup,
    /// Values at `time_s`.
    pub values: &'a [f64],
}

/// The JSON document of `phugoid simulate --format json`.
#[derive(Debug, Serialize)]
pub struct SimulateJson<'a> {
    /// Vehicle name.
    pub vehicle: &'a str,
    /// Output times (s).
    pub time_s: &'a [f64],
    /// The chosen channels.
    pub signals: Vec<ChannelJson<'a>>,
    /// Why the run stopped.
    pub termination: &'a Termination,
    /// Integrator counters.
    pub stats: Option<IntegratorStats>,
    /// Warnings.
    pub warnings: &'a [Warning],
    /// Actuator limit entries and exits (closed-loop runs only).
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    pub saturation: &'a [crate::control::saturation::SaturationEvent],
}

impl<'a> SimulateJson<'a> {
    /// The document for a response and a choice of channels.
    pub fn new(vehicle: &'a str, response: &'a TimeResponse, channels: &[&'a Channel]) -> Self {
        let group_of = |c: &Channel| {
            response
                .channels()
                .find(|(_, x)| x.name == c.name)
                .map_or(SignalGroup::Output, |(g, _)| g)
        };
        SimulateJson {
            vehicle,
            time_s: &response.time_s,
            signals: channels
                .iter()
                .map(|c| ChannelJson {
                    name: &c.name,
                    unit: &c.unit,
                    group: group_of(c),
                    values: &c.values,
                })
                .collect(),
            termination: &response.termination,
            stats: response.stats,
            warnings: &response.warnings,
            saturation: &response.saturation,
        }
    }
}
