//! The axes of a sweep: a trim condition (the flags of a trim request: speed, altitude,
//! flight-path angle, …) or a numeric key of the aircraft file (`nonlinear.x_cg_cbar`,
//! `mass.weight`), each with its values.

use super::SweepError;
use crate::flight_condition::TrimRequest;
use crate::units::{Dimension, Quantity, UnitSystem, ValueList};

crate::choice::choice! {
    /// A quantity of the trim condition that a sweep can vary.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
    pub enum TrimKey {
        /// True airspeed.
        Speed = "speed",
        /// Mach number (instead of the airspeed).
        Mach = "mach",
        /// Altitude.
        Altitude = "altitude",
        /// Flight-path angle (climb positive).
        Gamma = "gamma",
        /// Bank angle of a steady balanced turn.
        Bank = "bank",
        /// Turn rate of a steady balanced turn.
        TurnRate = "turn-rate",
        /// Load factor of a turn or pull-up.
        LoadFactor = "load-factor",
        /// Pitch rate of a steady pull-up.
        PitchRate = "pitch-rate",
        /// Sideslip of a steady-heading sideslip.
        Beta = "beta",
        /// Rudder held at a deflection.
        Rudder = "rudder",
        /// Largest bank of straight flight with zero sideslip.
        BankLimit = "bank-limit",
        /// Throttle held at a setting (the flight-path angle becomes free).
        Throttle = "throttle",
    }
}

impl TrimKey {
    /// The dimension of its values.
    pub fn dimension(self) -> Dimension {
        match self {
            TrimKey::Speed => Dimension::Speed,
            TrimKey::Altitude => Dimension::Length,
            TrimKey::Gamma
            | TrimKey::Bank
            | TrimKey::Beta
            | TrimKey::Rudder
            | TrimKey::BankLimit => Dimension::Angle,
            TrimKey::TurnRate | TrimKey::PitchRate => Dimension::AngularRate,
            TrimKey::Mach | TrimKey::LoadFactor | TrimKey::Throttle => Dimension::Dimensionless,
        }
    }

    /// The key by name, with `_` accepted for `-` (`turn_rate`) and `airspeed` for `speed`.
    pub fn parse(name: &str) -> Option<TrimKey> {
        use crate::choice::Choice;
        match name {
            "airspeed" => Some(TrimKey::Speed),
            n => TrimKey::from_name(&n.replace('_', "-")),
        }
    }

    /// Set this quantity of `request` to `si` (SI units), as one value.
    pub fn set(self, request: &mut TrimRequest, si: f64) {
        // Written with the SI unit, whose factor is exactly 1: the value reads back unchanged.
        let q = |unit: &str| Quantity::parse(&format!("{si}{unit}")).ok();
        let list = |unit: &str| ValueList::parse(&format!("{si}{unit}")).ok();
        match self {
            TrimKey::Speed => {
                request.speed = list("m/s");
                request.mach = None;
            }
            TrimKey::Mach => {
                request.mach = list("");
                request.speed = None;
            }
            TrimKey::Altitude => request.altitude = list("m"),
            TrimKey::Gamma => request.gamma = q("rad"),
            TrimKey::Bank => request.bank = q("rad"),
            TrimKey::TurnRate => request.turn_rate = q("rad/s"),
            TrimKey::LoadFactor => request.load_factor = Some(si),
            TrimKey::PitchRate => request.pitch_rate = q("rad/s"),
            TrimKey::Beta => request.beta = q("rad"),
            TrimKey::Rudder => request.rudder = q("rad"),
            TrimKey::BankLimit => request.bank_limit = q("rad"),
            TrimKey::Throttle => {
                request.throttle = Some(si);
                request.gamma = None;
            }
        }
    }
}

/// What an axis varies.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum AxisKey {
    /// A quantity of the trim condition (values in SI).
    Trim(TrimKey),
    /// A numeric key of the aircraft file, dotted (values as numbers in the file's units).
    File(String),
}

impl AxisKey {
    /// The key as the user writes it.
    pub fn name(&self) -> String {
        use crate::choice::Choice;
        match self {
            AxisKey::Trim(k) => k.name().to_string(),
            AxisKey::File(k) => k.clone(),
        }
    }

    /// Resolve a key against the trim quantities and the aircraft file's document `doc`:
    /// a file key must name a number of the file.
    pub fn parse(name: &str, doc: &toml::Table) -> Result<AxisKey, SweepError> {
        let name = name.trim();
        if let Some(k) = TrimKey::parse(name) {
            return Ok(AxisKey::Trim(k));
        }
        file_number(doc, name)?;
        Ok(AxisKey::File(name.to_string()))
    }

    /// A value as typed (a quantity; a bare number in the file's units) in the axis's
    /// units: SI for trim keys, the file's units for file keys.
    pub fn value(&self, text: &str, system: UnitSystem) -> Result<f64, SweepError> {
        let q = Quantity::parse(text).map_err(|e| SweepError::Value {
            key: self.name(),
            why: e.to_string(),
        })?;
        let dimension = match self {
            AxisKey::Trim(k) => k.dimension(),
            AxisKey::File(_) => Dimension::Dimensionless,
        };
        q.to_si(dimension, system).map_err(|e| SweepError::Value {
            key: self.name(),
            why: e.to_string(),
        })
    }
}

/// The number at a dotted key of the aircraft file (integers read as numbers); an unknown
/// key is refused with the nearest key of the file (or trim quantity) as a suggestion.
pub fn file_number(doc: &toml::Table, key: &str) -> Result<f64, SweepError> {
    use crate::choice::Choice;
    let parts: Vec<&str> = key.split('.').collect();
    // The key with its `at`-th part replaced by the nearest name of `table`.
    let unknown = |table: &toml::Table, at: usize| {
        let mut candidates: Vec<&str> = table.keys().map(String::as_str).collect();
        if parts.len() == 1 {
            candidates.extend(TrimKey::ALL.iter().map(|k| k.name()));
        }
        let suggestion = crate::suggest::did_you_mean(parts[at], &candidates).map(|s| {
            let mut fixed = parts.clone();
            fixed[at] = s;
            fixed.join(".")
        });
        SweepError::UnknownKey {
            key: key.to_string(),
            suggestion,
        }
    };
    let mut table = doc;
    for (at, p) in parts.iter().enumerate() {
        match table.get(*p) {
            Some(toml::Value::Table(t)) if at + 1 < parts.len() => table = t,
            Some(toml::Value::Float(x)) if at + 1 == parts.len() => return Ok(*x),
            Some(toml::Value::Integer(i)) if at + 1 == parts.len() => return Ok(*i as f64),
            Some(_) if at + 1 == parts.len() => {
                return Err(SweepError::NotNumeric(key.to_string()));
            }
            _ => return Err(unknown(table, at)),
        }
    }
    Err(unknown(doc, 0))
}

/// One `--over` axis: `KEY=VALUES`, the values a list or range of the quantity grammar
/// (`130..900ft/s:10ft/s`, `0.25,0.30,0.35`).
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// What it varies.
    pub key: AxisKey,
    /// Its values: SI for trim keys, the file's units for file keys.
    pub values: Vec<f64>,
}

impl Axis {
    /// Read `KEY=VALUES` against the aircraft document, bare numbers in `system`.
    pub fn parse(text: &str, doc: &toml::Table, system: UnitSystem) -> Result<Axis, SweepError> {
        let (name, values) = text.split_once('=').ok_or_else(|| SweepError::Malformed {
            text: text.to_string(),
            expected: "KEY=VALUES",
        })?;
        let key = AxisKey::parse(name, doc)?;
        if values.trim().is_empty() {
            return Err(SweepError::EmptyAxis(key.name()));
        }
        let list = ValueList::parse(values.trim()).map_err(|e| SweepError::Values {
            key: key.name(),
            why: e.to_string(),
        })?;
        let dimension = match &key {
            AxisKey::Trim(k) => k.dimension(),
            AxisKey::File(_) => Dimension::Dimensionless,
        };
        let values = list
            .to_si(dimension, system)
            .map_err(|e| SweepError::Values {
                key: key.name(),
                why: e.to_string(),
            })?;
        if values.is_empty() {
            return Err(SweepError::EmptyAxis(key.name()));
        }
        Ok(Axis { key, values })
    }
}
