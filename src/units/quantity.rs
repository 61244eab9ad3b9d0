//! The quantity grammar: one syntax for every physical value a user types, on any flag, in
//! any command — a number and an optional unit, `502ft/s`, `10000 ft`, `-3deg`, `0.5Hz`,
//! `60s`, `300kt`.
//!
//! * The number is a decimal or scientific literal (`1e3`, `-0.5`, `+2`, `.25`); it must be
//!   finite.
//! * The unit follows, with or without a space, matched without regard to case (`FT/S`,
//!   `Deg`); the common spellings are accepted (`kt`, `kts`, `kn`, `knots`; `deg`, `°`,
//!   `degrees`; `s`, `sec`). An unknown unit is an error that suggests the nearest known one.
//! * A bare number means the *default unit* of the quantity's [`Dimension`]: the unit
//!   system's unit for lengths, speeds, masses, forces (the aircraft file's units), degrees
//!   for angles, deg/s for angular rates, seconds for times, rad/s for frequencies.
//!
//! [`Quantity::parse`] reads the text; [`Quantity::to_si`] checks the dimension and converts.

use std::fmt;

use super::{Dimension, FOOT, G0, POUND_FORCE, SLUG, UnitSystem};
use crate::suggest::did_you_mean;

/// A unit the grammar knows: its spellings (the first is canonical), dimension and factor
/// to SI (multiply).
struct UnitDef {
    names: &'static [&'static str],
    dimension: Dimension,
    to_si: f64,
}

const DEG: f64 = std::f64::consts::PI / 180.0;
const KNOT: f64 = 1852.0 / 3600.0;

/// Every unit the grammar accepts.
const UNITS: &[UnitDef] = &[
    UnitDef {
        names: &["m", "meter", "meters", "metre", "metres"],
        dimension: Dimension::Length,
        to_si: 1.0,
    },
    UnitDef {
        names: &["km"],
        dimension: Dimension::Length,
        to_si: 1000.0,
    },
    UnitDef {
        names: &["ft", "feet", "foot"],
        dimension: Dimension::Length,
        to_si: FOOT,
    },
    UnitDef {
        names: &["in", "inch", "inches"],
        dimension: Dimension::Length,
        to_si: FOOT / 12.0,
    },
    UnitDef {
        names: &["nmi"],
        dimension: Dimension::Length,
        to_si: 1852.0,
    },
    UnitDef {
        names: &["m/s", "mps"],
        dimension: Dimension::Speed,
        to_si: 1.0,
    },
    UnitDef {
        names: &["km/h", "kph", "kmh"],
        dimension: Dimension::Speed,
        to_si: 1.0 / 3.6,
    },
    UnitDef {
        names: &["ft/s", "fps", "ft/sec"],
        dimension: Dimension::Speed,
        to_si: FOOT,
    },
    UnitDef {
        names: &["kt", "kts", "kn", "knot", "knots"],
        dimension: Dimension::Speed,
        to_si: KNOT,
    },
    UnitDef {
        names: &["mph"],
        dimension: Dimension::Speed,
        to_si: 1609.344 / 3600.0,
    },
    UnitDef {
        names: &["m/s^2", "m/s2"],
        dimension: Dimension::Acceleration,
        to_si: 1.0,
    },
    UnitDef {
        names: &["ft/s^2", "ft/s2"],
        dimension: Dimension::Acceleration,
        to_si: FOOT,
    },
    UnitDef {
        names: &["g", "g0"],
        dimension: Dimension::Acceleration,
        to_si: G0,
    },
    UnitDef {
        names: &["kg"],
        dimension: Dimension::Mass,
        to_si: 1.0,
    },
    UnitDef {
        names: &["slug", "slugs"],
        dimension: Dimension::Mass,
        to_si: SLUG,
    },
    UnitDef {
        names: &["lbm"],
        dimension: Dimension::Mass,
        to_si: 0.453_592_37,
    },
    UnitDef {
        names: &["n", "newton", "newtons"],
        dimension: Dimension::Force,
        to_si: 1.0,
    },
    UnitDef {
        names: &["lbf", "lb"],
        dimension: Dimension::Force,
        to_si: POUND_FORCE,
    },
    UnitDef {
        names: &["deg", "°", "degree", "degrees"],
        dimension: Dimension::Angle,
        to_si: DEG,
    },
    UnitDef {
        names: &["rad", "radian", "radians"],
        dimension: Dimension::Angle,
        to_si: 1.0,
    },
    UnitDef {
        names: &["deg/s", "°/s", "dps"],
        dimension: Dimension::AngularRate,
        to_si: DEG,
    },
    UnitDef {
        names: &["rad/s"],
        dimension: Dimension::AngularRate,
        to_si: 1.0,
    },
    UnitDef {
        names: &["s", "sec", "secs", "second", "seconds"],
        dimension: Dimension::Time,
        to_si: 1.0,
    },
    UnitDef {
        names: &["ms"],
        dimension: Dimension::Time,
        to_si: 1e-3,
    },
    UnitDef {
        names: &["min"],
        dimension: Dimension::Time,
        to_si: 60.0,
    },
    UnitDef {
        names: &["h", "hr", "hour", "hours"],
        dimension: Dimension::Time,
        to_si: 3600.0,
    },
    UnitDef {
        names: &["hz"],
        dimension: Dimension::Frequency,
        to_si: 2.0 * std::f64::consts::PI,
    },
    UnitDef {
        names: &["%", "percent"],
        dimension: Dimension::Dimensionless,
        to_si: 0.01,
    },
];

/// A value as typed: the number and the unit written after it, if any.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantity {
    /// The number as written.
    pub value: f64,
    unit: Option<usize>,
}

/// Why a typed value is not a quantity of the expected kind.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QuantityError {
    /// Nothing that reads as a number.
    #[error("`{text}` is not a number with an optional unit")]
    NotANumber {
        /// The text as typed.
        text: String,
    },
    /// NaN or infinite.
    #[error("`{text}` is not a finite number")]
    NotFinite {
        /// The text as typed.
        text: String,
    },
    /// A unit the grammar does not know.
    #[error("unknown unit `{unit}`{}", suggestion.map_or(String::new(), |s| format!(" (did you mean `{s}`?)")))]
    UnknownUnit {
        /// The unit as typed.
        unit: String,
        /// The nearest known unit, when one is close.
        suggestion: Option<&'static str>,
    },
    /// A known unit of another dimension (`--speed 10ft`).
    #[error("`{unit}` is a unit of {found}, not of {expected} (use {})", units_of(*expected).join(", "))]
    WrongDimension {
        /// The unit as typed.
        unit: String,
        /// The dimension of the unit written.
        found: Dimension,
        /// The dimension the value must have.
        expected: Dimension,
    },
}

impl crate::error::Classify for QuantityError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        ErrorKind::Input
    }
}

/// The canonical spellings of the units of a dimension (for messages and `--help`).
pub fn units_of(dimension: Dimension) -> Vec<&'static str> {
    UNITS
        .iter()
        .filter(|u| u.dimension == dimension)
        .map(|u| u.names[0])
        .collect()
}

fn lookup(unit: &str) -> Option<usize> {
    let u = unit.trim();
    UNITS
        .iter()
        .position(|d| d.names.iter().any(|n| n.eq_ignore_ascii_case(u)))
}

impl Quantity {
    /// Read `NUMBER[UNIT]` (see the module docs).
    ///
    /// ```
    /// use phugoid::units::{Dimension, Quantity, UnitSystem};
    /// let v = Quantity::parse("300 KT").unwrap();
    /// let si = v.to_si(Dimension::Speed, UnitSystem::Imperial).unwrap();
    /// assert!((si - 154.333).abs() < 1e-3);
    /// ```
    pub fn parse(text: &str) -> Result<Quantity, QuantityError> {
        let t = text.trim();
        let split = number_prefix_len(t);
        let (num, unit) = t.split_at(split);
        let value: f64 = num.parse().map_err(|_| QuantityError::NotANumber {
            text: text.to_string(),
        })?;
        if !value.is_finite() {
            return Err(QuantityError::NotFinite {
                text: text.to_string(),
            });
        }
        let unit = unit.trim();
        if unit.is_empty() {
            return Ok(Quantity { value, unit: None });
        }
        match lookup(unit) {
            Some(i) => Ok(Quantity {
                value,
                unit: Some(i),
            }),
            None => {
                let all: Vec<&'static str> =
                    UNITS.iter().flat_map(|u| u.names.iter().copied()).collect();
                Err(QuantityError::UnknownUnit {
                    unit: unit.to_string(),
                    suggestion: did_you_mean(unit, &all),
                })
            }
        }
    }

    /// A bare number (no unit written).
    pub fn bare(value: f64) -> Quantity {
        Quantity { value, unit: None }
    }

    /// Whether a unit was written.
    pub fn has_unit(&self) -> bool {
        self.unit.is_some()
    }

    /// The same number with the unit of `other` (a bare number in a list or range takes the
    /// unit written elsewhere in it).
    pub fn with_unit_of(self, other: &Quantity) -> Quantity {
        Quantity {
            value: self.value,
            unit: self.unit.or(other.unit),
        }
    }

    /// The value in SI units (angles in rad, rates in rad/s, frequencies in rad/s), for a
    /// quantity of dimension `dimension`; a bare number is in the default unit (module docs),
    /// with lengths, speeds, masses and forces in the unit system `system`.
    pub fn to_si(&self, dimension: Dimension, system: UnitSystem) -> Result<f64, QuantityError> {
        match self.unit {
            None => Ok(self.value * default_factor(dimension, system)),
            Some(i) => {
                let u = &UNITS[i];
                // Angular rates and frequencies share rad/s; deg/s reads as a frequency too.
                let compatible = u.dimension == dimension
                    || matches!(
                        (u.dimension, dimension),
                        (Dimension::AngularRate, Dimension::Frequency)
                            | (Dimension::Frequency, Dimension::AngularRate)
                    );
                if compatible {
                    Ok(self.value * u.to_si)
                } else {
                    Err(QuantityError::WrongDimension {
                        unit: u.names[0].to_string(),
                        found: u.dimension,
                        expected: dimension,
                    })
                }
            }
        }
    }
}

/// Factor to SI of a bare number of `dimension` in `system`.
fn default_factor(dimension: Dimension, system: UnitSystem) -> f64 {
    match dimension {
        Dimension::Angle | Dimension::AngularRate => DEG,
        Dimension::Time | Dimension::Frequency | Dimension::Dimensionless => 1.0,
        d => system.to_si(d),
    }
}

/// The unit a bare number of `dimension` is read in, for `--help` texts and messages.
pub fn default_unit(dimension: Dimension, system: UnitSystem) -> &'static str {
    match dimension {
        Dimension::Angle => "deg",
        Dimension::AngularRate => "deg/s",
        Dimension::Time => "s",
        Dimension::Frequency => "rad/s",
        Dimension::Dimensionless => "1",
        d => system.symbol(d),
    }
}

/// Parse `text` as a quantity of `dimension` and convert it to SI (see [`Quantity::to_si`]).
pub fn parse_si(
    text: &str,
    dimension: Dimension,
    system: UnitSystem,
) -> Result<f64, QuantityError> {
    Quantity::parse(text)?.to_si(dimension, system)
}

/// Whether `label` names a unit the grammar knows (or is `1`, a pure number), and if not,
/// the nearest known unit for a "did you mean".
pub fn check_unit_label(label: &str) -> Result<(), Option<&'static str>> {
    if label == "1" || lookup(label).is_some() {
        return Ok(());
    }
    let all: Vec<&'static str> = UNITS.iter().flat_map(|u| u.names.iter().copied()).collect();
    Err(did_you_mean(label, &all))
}

/// The value of `text` in the unit `unit` of a signal (its label: `rad`, `deg`, `ft/s`,
/// `rad/s`, `1`, …): a bare number is already in that unit; a number with a unit is converted
/// when the two have the same dimension (`-1deg` for an input in rad is −0.017453…).
///
/// ```
/// use phugoid::units::parse_in_unit;
/// assert!((parse_in_unit("-1deg", "rad").unwrap() + 1f64.to_radians()).abs() < 1e-17);
/// assert_eq!(parse_in_unit("0.1", "1").unwrap(), 0.1);
/// assert!(parse_in_unit("5ft", "rad").is_err());
/// ```
pub fn parse_in_unit(text: &str, unit: &str) -> Result<f64, QuantityError> {
    Quantity::parse(text)?.in_unit(unit)
}

impl Quantity {
    /// The value in the unit labelled `unit` (`deg`, `ft/s`, `1`, …): a bare number is
    /// already in that unit; a number with a unit is converted when the dimensions agree
    /// (see [`parse_in_unit`]).
    pub fn in_unit(&self, unit: &str) -> Result<f64, QuantityError> {
        in_unit(*self, unit)
    }
}

fn in_unit(q: Quantity, unit: &str) -> Result<f64, QuantityError> {
    let Some(i) = q.unit else {
        return Ok(q.value);
    };
    let given = &UNITS[i];
    match lookup(unit) {
        // The same unit (`30deg` for a table in deg) keeps the number exactly.
        Some(j) if UNITS[j].to_si == given.to_si && UNITS[j].dimension == given.dimension => {
            Ok(q.value)
        }
        Some(j) if UNITS[j].dimension == given.dimension => {
            Ok(q.value * given.to_si / UNITS[j].to_si)
        }
        Some(j) => Err(QuantityError::WrongDimension {
            unit: given.names[0].to_string(),
            found: given.dimension,
            expected: UNITS[j].dimension,
        }),
        None => Err(QuantityError::WrongDimension {
            unit: given.names[0].to_string(),
            found: given.dimension,
            expected: Dimension::Dimensionless,
        }),
    }
}

/// Length of the numeric prefix of `t`: digits, one decimal point, a sign at the start or
/// after an exponent marker, and an exponent `e`/`E` only when a digit follows it (so that
/// a unit may not start with a digit, and `1e3ft` is 1000 ft).
fn number_prefix_len(t: &str) -> usize {
    let b = t.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    // `inf` and `nan` are read as numbers so that they are reported as not finite.
    let rest = &t[i..];
    if i <= 1 {
        for word in ["infinity", "inf", "nan"] {
            if rest.len() >= word.len() && rest[..word.len()].eq_ignore_ascii_case(word) {
                return i + word.len();
            }
        }
    }
    i
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.unit {
            Some(i) => write!(f, "{}{}", self.value, UNITS[i].names[0]),
            None => write!(f, "{}", self.value),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn si(text: &str, d: Dimension) -> f64 {
        parse_si(text, d, UnitSystem::Imperial).unwrap()
    }

    #[test]
    fn spellings_and_case() {
        let kt = 1852.0 / 3600.0;
        for t in ["300kt", "300 KT", "300kts", "300 knots", "300kn"] {
            assert!((si(t, Dimension::Speed) - 300.0 * kt).abs() < 1e-12, "{t}");
        }
        assert_eq!(si("502FT/S", Dimension::Speed), 502.0 * FOOT);
        assert_eq!(si("502", Dimension::Speed), 502.0 * FOOT);
        assert_eq!(
            parse_si("502", Dimension::Speed, UnitSystem::Si).unwrap(),
            502.0
        );
        assert_eq!(si("30°", Dimension::Angle), 30.0 * DEG);
        assert_eq!(si("30", Dimension::Angle), 30.0 * DEG);
        assert_eq!(si("0.5rad", Dimension::Angle), 0.5);
        assert_eq!(si("-1000ft", Dimension::Length), -1000.0 * FOOT);
        assert_eq!(si("1e3ft", Dimension::Length), 1000.0 * FOOT);
        assert_eq!(si("50km", Dimension::Length), 50_000.0);
        assert_eq!(si("2min", Dimension::Time), 120.0);
        assert!((si("1Hz", Dimension::Frequency) - 2.0 * std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(si("10deg/s", Dimension::Frequency), 10.0 * DEG);
        assert_eq!(si("15ft", Dimension::Length), 15.0 * FOOT);
    }

    #[test]
    fn errors_name_the_problem() {
        let e = Quantity::parse("300knts").unwrap_err();
        assert_eq!(e.to_string(), "unknown unit `knts` (did you mean `kts`?)");
        let e = parse_si("10ft", Dimension::Speed, UnitSystem::Si).unwrap_err();
        assert!(
            e.to_string()
                .contains("`ft` is a unit of length, not of speed"),
            "{e}"
        );
        assert!(matches!(
            Quantity::parse("nan"),
            Err(QuantityError::NotFinite { .. })
        ));
        assert!(matches!(
            Quantity::parse("-inf deg"),
            Err(QuantityError::NotFinite { .. })
        ));
        assert!(matches!(
            Quantity::parse("fast"),
            Err(QuantityError::NotANumber { .. })
        ));
        assert!(matches!(
            Quantity::parse(""),
            Err(QuantityError::NotANumber { .. })
        ));
    }

    #[test]
    fn round_trip_through_si_is_exact_for_exact_factors() {
        for (t, d) in [
            ("1ft", Dimension::Length),
            ("1slug", Dimension::Mass),
            ("1lbf", Dimension::Force),
        ] {
            let v = si(t, d);
            assert_eq!(UnitSystem::Imperial.value_from_si(v, d), 1.0, "{t}");
        }
    }
}
