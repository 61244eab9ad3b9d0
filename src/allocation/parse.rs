//! The text forms of an allocation problem (used by the command line, also by files):
//!
//! * matrix: `[[b11, b12, …], [b21, …], …]`, one bracketed list per moment (row);
//! * demand: `l=0.1, m=-0.2, n=0` (a moment not named is 0) or `0.1, -0.2, 0` (every
//!   moment, in order);
//! * limits: `MIN..MAX` for every surface, `MIN..MAX, MIN..MAX, …` one per surface in
//!   order, or `NAME=MIN..MAX, …` naming every surface; each value a quantity of the
//!   grammar of [`crate::units`] (`-25deg..25deg`, `-25..25deg`: a bare end takes the other
//!   end's unit) — a bare number is in the [`PositionUnit`];
//! * rates: `R`, `R, R, …` or `NAME=R, …`, a bare number in the position unit per second,
//!   or with a unit (`100deg/s`).

use super::{AllocationError, Effectiveness, PositionUnit};
use crate::units::{Dimension, Quantity, UnitSystem};

fn syntax(text: &str, reason: impl Into<String>) -> AllocationError {
    AllocationError::Syntax {
        text: text.to_string(),
        reason: reason.into(),
    }
}

fn number(text: &str, whole: &str) -> Result<f64, AllocationError> {
    let t = text.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(AllocationError::NonFinite {
            what: format!("`{t}` in `{whole}`"),
        }),
        Err(_) => Err(syntax(whole, format!("`{t}` is not a number"))),
    }
}

/// The rows of `[[…], […]]`.
pub fn parse_matrix(text: &str) -> Result<Vec<Vec<f64>>, AllocationError> {
    let t: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    let inner = t
        .strip_prefix("[[")
        .and_then(|s| s.strip_suffix("]]"))
        .ok_or_else(|| syntax(text, "expected [[b11, b12, ...], [b21, ...], ...]"))?;
    inner
        .split("],[")
        .map(|row| {
            if row.contains(['[', ']']) {
                return Err(syntax(text, "expected [[b11, b12, ...], [b21, ...], ...]"));
            }
            row.split(',').map(|x| number(x, text)).collect()
        })
        .collect()
}

/// A demand (m values, in B's moment units) from `l=0.1, m=-0.2, n=0` or `0.1, -0.2, 0`.
pub fn parse_demand(text: &str, moments: &[String]) -> Result<Vec<f64>, AllocationError> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let mut d = vec![0.0; moments.len()];
    if !text.contains('=') {
        if parts.len() != moments.len() {
            return Err(AllocationError::Count {
                what: format!("the demand `{text}`"),
                found: parts.len(),
                expected: moments.len(),
            });
        }
        for (x, p) in d.iter_mut().zip(&parts) {
            *x = number(p, text)?;
        }
        return Ok(d);
    }
    let mut seen = vec![false; moments.len()];
    for p in parts {
        let (name, value) = p
            .split_once('=')
            .ok_or_else(|| syntax(text, format!("`{p}`: expected NAME=VALUE")))?;
        let name = name.trim();
        let i = moments
            .iter()
            .position(|m| m.eq_ignore_ascii_case(name))
            .ok_or_else(|| AllocationError::UnknownMoment {
                name: name.to_string(),
                known: moments.join(", "),
            })?;
        if seen[i] {
            return Err(syntax(text, format!("{name} is given twice")));
        }
        seen[i] = true;
        d[i] = number(value, text)?;
    }
    Ok(d)
}

/// A position quantity in `unit`.
fn position(q: Quantity, unit: PositionUnit, whole: &str) -> Result<f64, AllocationError> {
    if !q.has_unit() {
        return Ok(q
            .to_si(Dimension::Dimensionless, UnitSystem::Si)
            .unwrap_or(0.0));
    }
    let per_rad = unit.per_rad().ok_or_else(|| {
        syntax(
            whole,
            "positions are pure numbers here (position unit `none`): give bare numbers",
        )
    })?;
    let rad = q
        .to_si(Dimension::Angle, UnitSystem::Si)
        .map_err(|e| syntax(whole, e.to_string()))?;
    Ok(rad * per_rad)
}

fn quantity(text: &str, whole: &str) -> Result<Quantity, AllocationError> {
    Quantity::parse(text).map_err(|e| syntax(whole, e.to_string()))
}

fn range(text: &str, unit: PositionUnit, whole: &str) -> Result<(f64, f64), AllocationError> {
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| syntax(whole, format!("`{}`: expected MIN..MAX", text.trim())))?;
    let (qa, qb) = (quantity(a, whole)?, quantity(b, whole)?);
    let (qa, qb) = (qa.with_unit_of(&qb), qb.with_unit_of(&qa));
    Ok((position(qa, unit, whole)?, position(qb, unit, whole)?))
}

/// Per-surface values from `V`, `V, V, …` or `NAME=V, …`.
fn per_surface<T: Clone>(
    text: &str,
    b: &Effectiveness,
    what: &str,
    mut one: impl FnMut(&str) -> Result<T, AllocationError>,
) -> Result<Vec<T>, AllocationError> {
    let n = b.surfaces_len();
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if !text.contains('=') {
        return match parts.len() {
            1 => Ok(vec![one(parts[0])?; n]),
            k if k == n => parts.iter().map(|p| one(p)).collect(),
            k => Err(AllocationError::Count {
                what: format!("{what} `{text}`"),
                found: k,
                expected: n,
            }),
        };
    }
    let mut out: Vec<Option<T>> = vec![None; n];
    for p in parts {
        let (name, value) = p
            .split_once('=')
            .ok_or_else(|| syntax(text, format!("`{p}`: expected NAME=VALUE")))?;
        let j = b.surface_index(name.trim())?;
        if out[j].is_some() {
            return Err(syntax(text, format!("{} is given twice", name.trim())));
        }
        out[j] = Some(one(value)?);
    }
    out.into_iter()
        .enumerate()
        .map(|(j, v)| v.ok_or_else(|| syntax(text, format!("no {what} for {}", b.surfaces[j]))))
        .collect()
}

/// Position limits (min, max) per surface, in `unit`.
pub fn parse_limits(
    text: &str,
    b: &Effectiveness,
    unit: PositionUnit,
) -> Result<(Vec<f64>, Vec<f64>), AllocationError> {
    let pairs = per_surface(text, b, "limits", |t| range(t, unit, text))?;
    Ok(pairs.into_iter().unzip())
}

/// Rate limits per surface, in `unit` per second.
pub fn parse_rates(
    text: &str,
    b: &Effectiveness,
    unit: PositionUnit,
) -> Result<Vec<f64>, AllocationError> {
    per_surface(text, b, "rate limit", |t| {
        let q = quantity(t, text)?;
        if !q.has_unit() {
            return Ok(q
                .to_si(Dimension::Dimensionless, UnitSystem::Si)
                .unwrap_or(0.0));
        }
        let per_rad = unit
            .per_rad()
            .ok_or_else(|| syntax(text, "positions are pure numbers: give bare rates"))?;
        let r = q
            .to_si(Dimension::AngularRate, UnitSystem::Si)
            .map_err(|e| syntax(text, e.to_string()))?;
        Ok(r * per_rad)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b3() -> Effectiveness {
        Effectiveness::from_rows(&parse_matrix("[[1,0,0,1],[0,1,0,1],[0,0,1,1]]").unwrap()).unwrap()
    }

    #[test]
    fn matrix_demand_limits() {
        assert_eq!(
            parse_matrix("[[1, 2], [3, -4e-1]]").unwrap(),
            vec![vec![1.0, 2.0], vec![3.0, -0.4]]
        );
        assert!(parse_matrix("[1,2]").is_err());
        let b = b3();
        let m = &b.moments;
        assert_eq!(
            parse_demand("l=0.1, n=-1", m).unwrap(),
            vec![0.1, 0.0, -1.0]
        );
        assert_eq!(parse_demand("1,2,3", m).unwrap(), vec![1.0, 2.0, 3.0]);
        assert!(matches!(
            parse_demand("x=1", m),
            Err(AllocationError::UnknownMoment { .. })
        ));
        assert!(parse_demand("l=NaN", m).is_err());
        let (lo, hi) = parse_limits("-1..1", &b, PositionUnit::None).unwrap();
        assert_eq!((lo[3], hi[3]), (-1.0, 1.0));
        let (lo, hi) = parse_limits("-30..30deg", &b, PositionUnit::Rad).unwrap();
        assert!((lo[0] + 30f64.to_radians()).abs() < 1e-15 && hi[0] > 0.5);
        let (lo, _) = parse_limits(
            "u1=-1..1, u2=-2..2, u3=0..1, u4=-0.5..0.5",
            &b,
            PositionUnit::Deg,
        )
        .unwrap();
        assert_eq!(lo, vec![-1.0, -2.0, 0.0, -0.5]);
        assert!(matches!(
            parse_limits("u5=-1..1", &b, PositionUnit::Deg),
            Err(AllocationError::UnknownSurface { .. })
        ));
        assert!(parse_limits("-1deg..1", &b, PositionUnit::None).is_err());
        let r = parse_rates("60deg/s", &b, PositionUnit::Deg).unwrap();
        assert!((r[0] - 60.0).abs() < 1e-12);
    }
}
