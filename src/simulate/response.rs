//! One time-response type for every simulation (after python-control's `TimeResponseData`):
//! a time vector and named channels of states, inputs and outputs, each with its unit, the
//! termination reason, the integrator's counters and typed warnings.

use serde::Serialize;

use super::integrate::{IntegratorStats, Termination};

/// One named signal over time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Channel {
    /// Stable name with its unit, e.g. `altitudeMsl_ft` or `eulerAngle_deg_Roll`.
    pub name: String,
    /// Unit symbol (`ft`, `deg/s`, `1` for dimensionless).
    pub unit: String,
    /// One value per entry of [`TimeResponse::time_s`].
    pub values: Vec<f64>,
}

impl Channel {
    /// An empty channel.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Channel {
        Channel {
            name: name.into(),
            unit: unit.into(),
            values: Vec::new(),
        }
    }
}

/// Which group a channel belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SignalGroup {
    /// An integrated state.
    State,
    /// An input (control).
    Input,
    /// A derived output.
    Output,
}

/// What a warning is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    /// The run stopped before the final time (see the termination).
    StoppedEarly,
    /// The Euler angles passed through the gimbal lock (|θ| = 90°): yaw and roll are then
    /// not separately defined (roll is reported as 0).
    GimbalLock,
    /// The airspeed was zero at some output: α and β are reported as 0 there.
    ZeroAirspeed,
    /// An output could not be computed at some time (NaN in the table).
    OutputUnavailable,
    /// A model input left the range of the vehicle's data (a table extrapolated or held
    /// at its edge): the run goes on, on the file's edge policy.
    OutsideData,
    /// An actuator of the control law reached or left a position or rate limit.
    ActuatorLimit,
}

/// A non-fatal observation about a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Warning {
    /// The kind.
    pub kind: WarningKind,
    /// The first time it applied (s), if any.
    pub time_s: Option<f64>,
    /// A sentence for people.
    pub message: String,
}

/// A name that is not a signal of the response.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown signal `{name}`{}", suggestion.as_ref().map(|s| format!(" (did you mean `{s}`?)")).unwrap_or_default())]
pub struct UnknownSignal {
    /// The name asked for.
    pub name: String,
    /// The closest signal name, if one is close.
    pub suggestion: Option<String>,
}

/// A simulated (or computed) time response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeResponse {
    /// Output times (s).
    pub time_s: Vec<f64>,
    /// States.
    pub states: Vec<Channel>,
    /// Inputs.
    pub inputs: Vec<Channel>,
    /// Outputs.
    pub outputs: Vec<Channel>,
    /// Why the run stopped.
    pub termination: Termination,
    /// Integrator counters, for simulated responses.
    pub stats: Option<IntegratorStats>,
    /// Warnings.
    pub warnings: Vec<Warning>,
    /// Every entry into and exit from an actuator limit (closed-loop runs), at the output
    /// times.
    pub saturation: Vec<crate::control::saturation::SaturationEvent>,
}

impl TimeResponse {
    /// Number of output times.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether there are no output times.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Every channel with its group, states first, then inputs, then outputs.
    pub fn channels(&self) -> impl Iterator<Item = (SignalGroup, &Channel)> {
        self.states
            .iter()
            .map(|c| (SignalGroup::State, c))
            .chain(self.inputs.iter().map(|c| (SignalGroup::Input, c)))
            .chain(self.outputs.iter().map(|c| (SignalGroup::Output, c)))
    }

    /// The channel with this name.
    pub fn channel(&self, name: &str) -> Option<&Channel> {
        self.channels().map(|(_, c)| c).find(|c| c.name == name)
    }

    /// Channels by name, in the order asked, or the first unknown name with a suggestion.
    pub fn select(&self, names: &[&str]) -> Result<Vec<&Channel>, UnknownSignal> {
        names
            .iter()
            .map(|n| {
                self.channel(n).ok_or_else(|| UnknownSignal {
                    name: n.to_string(),
                    suggestion: closest(n, self.channels().map(|(_, c)| c.name.as_str())),
                })
            })
            .collect()
    }
}

/// The closest name by case-insensitive edit distance, if within a third of its length.
fn closest<'a>(word: &str, names: impl Iterator<Item = &'a str>) -> Option<String> {
    fn distance(a: &str, b: &str) -> usize {
        let a: Vec<char> = a.to_lowercase().chars().collect();
        let b: Vec<char> = b.to_lowercase().chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for i in 1..=a.len() {
            let mut prev = row[0];
            row[0] = i;
            for j in 1..=b.len() {
                let cur = row[j];
                let cost = usize::from(a[i - 1] != b[j - 1]);
                row[j] = (row[j] + 1).min(row[j - 1] + 1).min(prev + cost);
                prev = cur;
            }
        }
        row[b.len()]
    }
    names
        .map(|n| (distance(word, n), n))
        .filter(|(d, n)| *d <= 2.max(n.len() / 3))
        .min()
        .map(|(_, n)| n.to_string())
}
