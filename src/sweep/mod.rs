//! Batch analysis over many flight conditions: envelopes (the Cartesian product of axes of
//! trim quantities and aircraft-file keys, or a table of cases) and Monte Carlo dispersions
//! of file keys, each condition trimmed, linearized and analysed (modes, flying qualities)
//! as `trim`, `modes` and `flying-qualities` do one condition.
//!
//! Conditions are numbered 0, 1, … in a fixed order (the last axis varies fastest, as in
//! nested loops written in axis order; samples innermost), and are evaluated in blocks of
//! [`BLOCK`] consecutive rows. Within a block each trim starts from the previous converged
//! trim of the same aircraft (continuation); a block's results depend only on its rows, so
//! the output is the same for any number of threads and for any split into shards
//! ([`shard_range`] cuts at block boundaries). A condition that cannot be trimmed or
//! analysed is an [`Outcome`] with its [`Failed`] stage and message: it never stops the
//! sweep. The module never prints and never formats: `report::sweep` lays the rows out.

mod axis;
mod evaluate;
mod random;
mod run;
mod summary;

pub use axis::{Axis, AxisKey, TrimKey, file_number};
pub use evaluate::{Analyses, Condition, Failed, Outcome, Stage, Sweep};
pub use random::{Apply, Distribution, SplitMix64, Vary};
pub use run::{BLOCK, Shard, run_blocks, run_blocks_until, shard_range};
pub use summary::{fingerprint, quantile};

use crate::error::{Classify, ErrorKind};

/// Sweeps larger than this many conditions need an explicit confirmation.
pub const CONFIRM_ABOVE: u128 = 1_000_000_000;

/// Why a sweep cannot be set up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A key that is neither a trim quantity nor a key of the file.
    #[error(
        "`{key}` is neither a trim quantity (speed, mach, altitude, gamma, bank, turn-rate, \
         load-factor, pitch-rate, beta, rudder, bank-limit, throttle) nor a key of the \
         aircraft file{}",
        suggestion.as_ref().map_or(String::new(), |s| format!("; did you mean `{s}`?"))
    )]
    UnknownKey {
        /// The key as given.
        key: String,
        /// The nearest known key.
        suggestion: Option<String>,
    },
    /// A file key whose value is not a number.
    #[error("`{0}` is not a number in the aircraft file")]
    NotNumeric(String),
    /// Text that does not have the expected shape.
    #[error("`{text}`: expected {expected}")]
    Malformed {
        /// The text.
        text: String,
        /// Its expected shape.
        expected: &'static str,
    },
    /// An axis without values.
    #[error("`{0}` has no values")]
    EmptyAxis(String),
    /// The same key twice.
    #[error("`{0}` is given twice")]
    Duplicate(String),
    /// A list or range of an axis is malformed.
    #[error("`{key}`: {why}")]
    Values {
        /// The axis.
        key: String,
        /// What is wrong.
        why: String,
    },
    /// One value is malformed.
    #[error("`{key}`: {why}")]
    Value {
        /// The key.
        key: String,
        /// What is wrong.
        why: String,
    },
    /// A dispersion is malformed.
    #[error("`{text}`: {why}")]
    Vary {
        /// The dispersion as given.
        text: String,
        /// What is wrong.
        why: String,
    },
    /// A table of cases is malformed.
    #[error("{path}:{line}: {why}")]
    Cases {
        /// The file.
        path: String,
        /// The 1-based line.
        line: usize,
        /// What is wrong.
        why: String,
    },
    /// The aircraft file does not load (with its diagnostic).
    #[error("{0}")]
    Aircraft(String),
    /// The base trim condition is not one condition.
    #[error("the base trim condition describes several conditions: sweep them as axes instead")]
    BaseNotSingle,
    /// Too many conditions without confirmation.
    #[error(
        "the sweep has {count} conditions, more than {}: confirm to run it",
        CONFIRM_ABOVE
    )]
    TooLarge {
        /// The number of conditions.
        count: u128,
    },
    /// A shard that does not exist.
    #[error("shard {k}/{n}: {why}")]
    Shard {
        /// The shard (1-based).
        k: u64,
        /// The number of shards.
        n: u64,
        /// What is wrong.
        why: &'static str,
    },
}

impl Classify for SweepError {
    fn kind(&self) -> ErrorKind {
        ErrorKind::Input
    }
}
