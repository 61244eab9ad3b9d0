//! Lists and ranges of quantities, the one grammar of every sweep: `130ft/s,200ft/s`,
//! `START..END:STEP` (`0..40000ft:5000ft`, `130..900ft/s:10`), or a mix of both separated
//! by commas. A bare number takes the unit written elsewhere in the same value (so
//! `0..40000ft:5000` is in feet throughout), else the default unit of the quantity.
//! Every list is capped at [`MAX_POINTS`] values, counted before anything is allocated.

use super::quantity::{Quantity, QuantityError};
use super::{Dimension, UnitSystem};

/// Most values one list or range may expand to.
pub const MAX_POINTS: usize = 1_000_000;

/// A checked range START..END:STEP in SI: finite, STEP > 0, END ≥ START, at most
/// [`MAX_POINTS`] values; END is included when it lies within 10⁻⁹ STEP of a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// First value.
    pub start: f64,
    /// Last value (included when on the grid).
    pub end: f64,
    /// Spacing.
    pub step: f64,
}

/// Why a list or range is not usable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValuesError {
    /// An element is not a quantity of the right kind.
    #[error("{0}")]
    Quantity(#[from] QuantityError),
    /// `START..END` without `:STEP`, or another malformed range.
    #[error("a range is START..END:STEP, got `{0}`")]
    Malformed(String),
    /// STEP ≤ 0, END < START or a non-finite bound.
    #[error("`{0}` needs END ≥ START and a positive STEP")]
    Direction(String),
    /// More than [`MAX_POINTS`] values.
    #[error("`{text}` has {count:.3e} values, more than the limit of {max}", max = MAX_POINTS)]
    TooMany {
        /// The list as typed.
        text: String,
        /// How many values it describes.
        count: f64,
    },
    /// Nothing to sweep.
    #[error("the list is empty")]
    Empty,
}

impl crate::error::Classify for ValuesError {
    fn kind(&self) -> crate::error::ErrorKind {
        use crate::error::ErrorKind;
        ErrorKind::Input
    }
}

impl Range {
    /// A checked range (see the type docs).
    pub fn new(start: f64, end: f64, step: f64) -> Result<Range, ValuesError> {
        let text = || format!("{start}..{end}:{step}");
        if !(start.is_finite() && end.is_finite() && step.is_finite()) || step <= 0.0 || end < start
        {
            return Err(ValuesError::Direction(text()));
        }
        let count = ((end - start) / step + 1e-9).floor() + 1.0;
        if count > MAX_POINTS as f64 {
            return Err(ValuesError::TooMany {
                text: text(),
                count,
            });
        }
        Ok(Range { start, end, step })
    }

    /// Read one `START..END:STEP` in the quantity grammar (a bare number takes the unit
    /// written elsewhere in the range, else the default unit of `dimension`).
    ///
    /// ```
    /// use phugoid::units::{Dimension, Range, UnitSystem};
    /// let r = Range::parse("0..200km:50", Dimension::Length, UnitSystem::Si).unwrap();
    /// assert_eq!(r.values().collect::<Vec<_>>(), vec![0.0, 50e3, 100e3, 150e3, 200e3]);
    /// ```
    pub fn parse(
        text: &str,
        dimension: Dimension,
        system: UnitSystem,
    ) -> Result<Range, ValuesError> {
        let list = ValueList::parse(text)?;
        let [Item::Range(a, b, c)] = list.items.as_slice() else {
            return Err(ValuesError::Malformed(text.to_string()));
        };
        let unit = list.written_unit();
        let si = |q: &Quantity| -> Result<f64, ValuesError> {
            Ok(unit
                .map_or(*q, |u| q.with_unit_of(&u))
                .to_si(dimension, system)?)
        };
        Range::new(si(a)?, si(b)?, si(c)?).map_err(|e| match e {
            ValuesError::TooMany { count, .. } => ValuesError::TooMany {
                text: text.to_string(),
                count,
            },
            _ => ValuesError::Direction(text.to_string()),
        })
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        ((self.end - self.start) / self.step + 1e-9).floor() as usize + 1
    }

    /// Whether the range is empty (never, for a checked range; for clippy's `len` rule).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The values START, START + STEP, …
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        (0..self.len()).map(|k| self.start + k as f64 * self.step)
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Item {
    One(Quantity),
    Range(Quantity, Quantity, Quantity),
}

/// A list of values and ranges as typed, to be converted once the dimension and the unit
/// system of bare numbers are known.
#[derive(Debug, Clone, PartialEq)]
pub struct ValueList {
    text: String,
    items: Vec<Item>,
}

impl ValueList {
    /// Read comma-separated values and `START..END:STEP` ranges (module docs).
    ///
    /// ```
    /// use phugoid::units::{Dimension, UnitSystem, ValueList};
    /// let h = ValueList::parse("0..10000ft:5000").unwrap();
    /// let si = h.to_si(Dimension::Length, UnitSystem::Si).unwrap();
    /// assert_eq!(si, vec![0.0, 1524.0, 3048.0]);
    /// ```
    pub fn parse(text: &str) -> Result<ValueList, ValuesError> {
        let mut items = Vec::new();
        for part in text.split(',') {
            let part = part.trim();
            if part.is_empty() {
                return Err(ValuesError::Empty);
            }
            // `..` cannot occur in a single number, so it marks a range.
            if let Some((start, rest)) = part.split_once("..") {
                let (end, step) = rest
                    .split_once(':')
                    .ok_or_else(|| ValuesError::Malformed(part.to_string()))?;
                items.push(Item::Range(
                    Quantity::parse(start)?,
                    Quantity::parse(end)?,
                    Quantity::parse(step)?,
                ));
            } else {
                items.push(Item::One(Quantity::parse(part)?));
            }
        }
        Ok(ValueList {
            text: text.to_string(),
            items,
        })
    }

    /// Whether the list holds exactly one value (no range, no comma).
    pub fn is_single(&self) -> bool {
        matches!(self.items.as_slice(), [Item::One(_)])
    }

    /// The first unit written anywhere in the list, as a quantity to borrow it from.
    fn written_unit(&self) -> Option<Quantity> {
        self.items.iter().find_map(|i| match i {
            Item::One(q) if q.has_unit() => Some(*q),
            Item::Range(a, b, c) => [a, b, c].into_iter().find(|q| q.has_unit()).copied(),
            _ => None,
        })
    }

    /// The values in SI (see [`Quantity::to_si`]), bare numbers in the unit written
    /// elsewhere in the list or else the default unit; at most [`MAX_POINTS`] in all.
    pub fn to_si(&self, dimension: Dimension, system: UnitSystem) -> Result<Vec<f64>, ValuesError> {
        let unit = self.written_unit();
        self.values_by(|q| {
            let q = unit.map_or(*q, |u| q.with_unit_of(&u));
            Ok(q.to_si(dimension, system)?)
        })
    }

    /// The values in the unit labelled `unit` (a table's breakpoint unit: `deg`, `ft`,
    /// `1`, …), bare numbers in the unit written elsewhere in the list or else in `unit`
    /// itself; at most [`MAX_POINTS`] in all.
    ///
    /// ```
    /// use phugoid::units::ValueList;
    /// let a = ValueList::parse("-10..0:5").unwrap().in_unit("deg").unwrap();
    /// assert_eq!(a, [-10.0, -5.0, 0.0]);
    /// // A unit written anywhere in the list is the unit of its bare numbers too.
    /// let b = ValueList::parse("0.1rad, 0.2").unwrap().in_unit("deg").unwrap();
    /// assert!((b[1] - 0.2f64.to_degrees()).abs() < 1e-12);
    /// ```
    pub fn in_unit(&self, unit: &str) -> Result<Vec<f64>, ValuesError> {
        let written = self.written_unit();
        self.values_by(|q| Ok(written.map_or(*q, |u| q.with_unit_of(&u)).in_unit(unit)?))
    }

    /// Every value of the list, each written quantity converted by `conv` (range ends and
    /// steps before the range is expanded); at most [`MAX_POINTS`] in all.
    fn values_by(
        &self,
        conv: impl Fn(&Quantity) -> Result<f64, ValuesError>,
    ) -> Result<Vec<f64>, ValuesError> {
        let mut count = 0.0;
        let mut ranges = Vec::with_capacity(self.items.len());
        for item in &self.items {
            let r = match item {
                Item::One(q) => {
                    let v = conv(q)?;
                    Range::new(v, v, 1.0)?
                }
                Item::Range(a, b, c) => {
                    Range::new(conv(a)?, conv(b)?, conv(c)?).map_err(|e| match e {
                        ValuesError::TooMany { count, .. } => ValuesError::TooMany {
                            text: self.text.clone(),
                            count,
                        },
                        _ => ValuesError::Direction(self.text.clone()),
                    })?
                }
            };
            count += r.len() as f64;
            ranges.push(r);
        }
        if count > MAX_POINTS as f64 {
            return Err(ValuesError::TooMany {
                text: self.text.clone(),
                count,
            });
        }
        Ok(ranges.iter().flat_map(|r| r.values()).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::FOOT;

    #[test]
    fn lists_ranges_and_borrowed_units() {
        let v = ValueList::parse("130..150ft/s:10, 200")
            .unwrap()
            .to_si(Dimension::Speed, UnitSystem::Si)
            .unwrap();
        assert_eq!(
            v,
            vec![130.0 * FOOT, 140.0 * FOOT, 150.0 * FOOT, 200.0 * FOOT]
        );
        let a = ValueList::parse("-10..10:10")
            .unwrap()
            .to_si(Dimension::Angle, UnitSystem::Imperial)
            .unwrap();
        assert_eq!(a.len(), 3);
        assert!((a[0] + 10f64.to_radians()).abs() < 1e-15);
        assert!(ValueList::parse("5").unwrap().is_single());
    }

    #[test]
    fn point_cap_is_checked_before_allocating() {
        // 7e18 points: must be refused, not overflow a usize or allocate.
        let e = ValueList::parse("100ft/s..800ft/s:1e-16ft/s")
            .unwrap()
            .to_si(Dimension::Speed, UnitSystem::Imperial)
            .unwrap_err();
        assert!(matches!(e, ValuesError::TooMany { .. }), "{e}");
        let e = ValueList::parse("0..1:1e-6, 0..1:1e-6")
            .unwrap()
            .to_si(Dimension::Dimensionless, UnitSystem::Si)
            .unwrap_err();
        assert!(matches!(e, ValuesError::TooMany { .. }), "{e}");
        assert!(Range::new(0.0, 999_999.0, 1.0).is_ok());
        assert!(Range::new(0.0, 1_000_000.0, 1.0).is_err());
    }

    #[test]
    fn malformed_ranges_are_errors() {
        assert!(matches!(
            ValueList::parse("1..2"),
            Err(ValuesError::Malformed(_))
        ));
        assert!(matches!(
            ValueList::parse("2..1:1")
                .unwrap()
                .to_si(Dimension::Length, UnitSystem::Si),
            Err(ValuesError::Direction(_))
        ));
        assert!(matches!(
            ValueList::parse("1..2:0")
                .unwrap()
                .to_si(Dimension::Length, UnitSystem::Si),
            Err(ValuesError::Direction(_))
        ));
        assert!(matches!(ValueList::parse("1,,2"), Err(ValuesError::Empty)));
        assert!(ValueList::parse("1..2:1ft/s").is_ok());
    }
}
