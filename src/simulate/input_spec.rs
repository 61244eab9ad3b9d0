//! The text forms of control inputs: `--input "elevator=doublet(2deg, at=1s, width=0.5s)"`
//! and a CSV table of increments (`time_s,elevator_deg,throttle`). Amplitudes use the quantity
//! grammar (a bare angle is in degrees, a bare force in the file's unit system); every input
//! is an increment added to the trim controls.

use super::inputs::{InputSignal, Shape};
use crate::units::{Dimension, UnitSystem, parse_si};

/// A control the inputs may name: its name and the dimension of its values.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlName {
    /// The name (as in the aircraft file).
    pub name: String,
    /// Angle, dimensionless (a fraction such as the throttle) or force.
    pub dimension: Dimension,
}

/// Why an input text could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputSpecError {
    /// Not `CONTROL=SHAPE(...)`.
    #[error(
        "`{text}`: expected CONTROL=SHAPE(AMPLITUDE, at=T, width=W), SHAPE one of step, pulse, \
         doublet, 3211, ramp (ramp takes duration=D), e.g. elevator=doublet(2deg, at=1s, \
         width=0.5s)"
    )]
    Syntax {
        /// The text.
        text: String,
    },
    /// The control is not one of the vehicle's.
    #[error("unknown control `{name}` (controls: {}){}", known.join(", "), suggestion.as_ref().map(|s| format!("; did you mean `{s}`?")).unwrap_or_default())]
    UnknownControl {
        /// The name given.
        name: String,
        /// The vehicle's controls.
        known: Vec<String>,
        /// The closest name, if any.
        suggestion: Option<String>,
    },
    /// The shape is not one of the known shapes.
    #[error("unknown input shape `{shape}` (step, pulse, doublet, 3211, ramp)")]
    UnknownShape {
        /// The shape given.
        shape: String,
    },
    /// A named argument is unknown, repeated, missing or not a quantity.
    #[error("`{text}`: {message}")]
    Argument {
        /// The input text.
        text: String,
        /// What is wrong.
        message: String,
    },
    /// A CSV table is not usable.
    #[error("{location}: {message}")]
    Table {
        /// `line N` or `line N, column M`.
        location: String,
        /// What is wrong.
        message: String,
    },
}

fn find_control(name: &str, controls: &[ControlName]) -> Result<usize, InputSpecError> {
    controls.iter().position(|c| c.name == name).ok_or_else(|| {
        let known: Vec<&str> = controls.iter().map(|c| c.name.as_str()).collect();
        InputSpecError::UnknownControl {
            name: name.to_string(),
            known: known.iter().map(|s| s.to_string()).collect(),
            suggestion: crate::suggest::did_you_mean(name, &known).map(str::to_string),
        }
    })
}

/// Parse `CONTROL=SHAPE(AMPLITUDE, at=T, width=W | duration=D)`; `at` defaults to 0 s.
pub fn parse_input(
    text: &str,
    controls: &[ControlName],
    units: UnitSystem,
) -> Result<InputSignal, InputSpecError> {
    let syntax = || InputSpecError::Syntax {
        text: text.to_string(),
    };
    let (name, rest) = text.split_once('=').ok_or_else(syntax)?;
    let rest = rest.trim();
    let open = rest.find('(').ok_or_else(syntax)?;
    let body = rest[open + 1..].strip_suffix(')').ok_or_else(syntax)?;
    let shape_name = rest[..open].trim().to_ascii_lowercase();
    let control = find_control(name.trim(), controls)?;
    let argument = |message: String| InputSpecError::Argument {
        text: text.to_string(),
        message,
    };
    let mut parts = body.split(',').map(str::trim);
    let amplitude_text = parts.next().filter(|p| !p.is_empty()).ok_or_else(syntax)?;
    let amplitude = parse_si(amplitude_text, controls[control].dimension, units)
        .map_err(|e| argument(format!("amplitude: {e}")))?;
    let mut named: Vec<(&str, f64)> = Vec::new();
    for part in parts {
        let (key, value) = part
            .split_once('=')
            .ok_or_else(|| argument(format!("`{part}` is not KEY=VALUE")))?;
        let key = key.trim();
        if named.iter().any(|(k, _)| *k == key) {
            return Err(argument(format!("`{key}` is given twice")));
        }
        let v = parse_si(value.trim(), Dimension::Time, UnitSystem::Si)
            .map_err(|e| argument(format!("{key}: {e}")))?;
        named.push((key, v));
    }
    let allowed: &[&str] = match shape_name.as_str() {
        "step" => &["at"],
        "pulse" | "doublet" | "3211" | "3-2-1-1" => &["at", "width"],
        "ramp" => &["at", "duration"],
        _ => {
            return Err(InputSpecError::UnknownShape {
                shape: rest[..open].trim().to_string(),
            });
        }
    };
    if let Some((k, _)) = named.iter().find(|(k, _)| !allowed.contains(k)) {
        return Err(argument(format!(
            "`{k}` is not an argument of {shape_name} (it takes {})",
            allowed.join(", ")
        )));
    }
    let get = |key: &str| named.iter().find(|(k, _)| *k == key).map(|(_, v)| *v);
    let required =
        |key: &str| get(key).ok_or_else(|| argument(format!("{shape_name} needs {key}=TIME")));
    let shape = match shape_name.as_str() {
        "step" => Shape::Step,
        "pulse" => Shape::Pulse {
            width_s: required("width")?,
        },
        "doublet" => Shape::Doublet {
            width_s: required("width")?,
        },
        "3211" | "3-2-1-1" => Shape::Multistep3211 {
            width_s: required("width")?,
        },
        _ => Shape::Ramp {
            duration_s: required("duration")?,
        },
    };
    let signal = InputSignal {
        control,
        amplitude,
        start_s: get("at").unwrap_or(0.0),
        shape,
    };
    signal.validate().map_err(|e| argument(e.to_string()))?;
    Ok(signal)
}

/// The columns of an input table: `time_s` (or `time`), then one column per control, named
/// `CONTROL` or `CONTROL_UNIT` (`elevator_deg`, `elevator_rad`, `throttle`; a bare name of an
/// angle is in degrees), each an increment added to the trim. One signal per control column.
pub fn parse_input_table(
    text: &str,
    controls: &[ControlName],
    units: UnitSystem,
) -> Result<Vec<InputSignal>, InputSpecError> {
    let table = |location: String, message: String| InputSpecError::Table { location, message };
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let header = reader
        .headers()
        .map_err(|e| table("line 1".into(), e.to_string()))?
        .clone();
    let time_col = header
        .iter()
        .position(|h| h == "time_s" || h == "time" || h == "t_s")
        .ok_or_else(|| {
            table(
                "line 1".into(),
                "no time column (name it time_s)".to_string(),
            )
        })?;
    // (column, control, factor to SI)
    let mut columns: Vec<(usize, usize, f64)> = Vec::new();
    for (j, h) in header.iter().enumerate() {
        if j == time_col {
            continue;
        }
        let (control, factor) = match controls.iter().position(|c| c.name == h) {
            Some(c) => (c, unit_factor(controls[c].dimension, None, units)),
            None => {
                let split = h.rsplit_once('_').and_then(|(n, u)| {
                    let c = controls.iter().position(|c| c.name == n)?;
                    Some((c, u))
                });
                match split {
                    Some((c, u)) => {
                        let f = unit_factor(controls[c].dimension, Some(u), units);
                        if f.is_nan() {
                            return Err(table(
                                format!("line 1, column {}", j + 1),
                                format!("`{h}`: `{u}` is not a unit of {}", controls[c].name),
                            ));
                        }
                        (c, f)
                    }
                    None => {
                        return Err(table(
                            format!("line 1, column {}", j + 1),
                            find_control(h, controls)
                                .err()
                                .map(|e| e.to_string())
                                .unwrap_or_default(),
                        ));
                    }
                }
            }
        };
        if columns.iter().any(|(_, c, _)| *c == control) {
            return Err(table(
                format!("line 1, column {}", j + 1),
                format!("a second column for {}", controls[control].name),
            ));
        }
        columns.push((j, control, factor));
    }
    let mut times: Vec<f64> = Vec::new();
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            table(format!("line {line}"), e.to_string())
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let cell = |j: usize| -> Result<f64, InputSpecError> {
            let s = record.get(j).unwrap_or("");
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(table(
                    format!("line {line}, column {}", j + 1),
                    format!("`{s}` is not a finite number"),
                )),
            }
        };
        let t = cell(time_col)?;
        if let Some(&prev) = times.last()
            && t <= prev
        {
            return Err(table(
                format!("line {line}, column {}", time_col + 1),
                format!("time {t} s does not increase (previous row: {prev} s)"),
            ));
        }
        times.push(t);
        for (k, (j, _, factor)) in columns.iter().enumerate() {
            values[k].push(cell(*j)? * factor);
        }
    }
    if times.is_empty() {
        return Err(table("line 2".into(), "the table has no rows".to_string()));
    }
    Ok(columns
        .iter()
        .zip(values)
        .map(|((_, control, _), v)| InputSignal {
            control: *control,
            amplitude: 1.0,
            start_s: 0.0,
            shape: Shape::Table {
                times_s: times.clone(),
                values: v,
            },
        })
        .collect())
}

/// The factor from a column's unit (`None`: the default unit of the dimension) to SI;
/// NaN when the unit does not fit the dimension.
fn unit_factor(dimension: Dimension, unit: Option<&str>, units: UnitSystem) -> f64 {
    let text = match unit {
        Some(u) => format!("1{u}"),
        None => "1".to_string(),
    };
    parse_si(&text, dimension, units).unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controls() -> Vec<ControlName> {
        [
            ("elevator", Dimension::Angle),
            ("throttle", Dimension::Dimensionless),
        ]
        .map(|(n, d)| ControlName {
            name: n.to_string(),
            dimension: d,
        })
        .to_vec()
    }

    #[test]
    fn shapes_parse_with_units_and_defaults() {
        let c = controls();
        let s = parse_input(
            "elevator=doublet(2deg, at=1s, width=500ms)",
            &c,
            UnitSystem::Imperial,
        )
        .unwrap();
        assert_eq!(s.control, 0);
        assert!((s.amplitude - 2f64.to_radians()).abs() < 1e-16);
        assert_eq!(s.start_s, 1.0);
        assert_eq!(s.shape, Shape::Doublet { width_s: 0.5 });
        // A bare angle is in degrees; `at` defaults to 0.
        let s = parse_input("elevator = step(-1)", &c, UnitSystem::Si).unwrap();
        assert!((s.amplitude + 1f64.to_radians()).abs() < 1e-16);
        assert_eq!(s.start_s, 0.0);
        let s = parse_input("throttle=ramp(0.1, at=2, duration=3s)", &c, UnitSystem::Si).unwrap();
        assert_eq!(s.amplitude, 0.1);
        assert_eq!(s.shape, Shape::Ramp { duration_s: 3.0 });
        let s = parse_input("elevator=3211(1deg, width=0.3s)", &c, UnitSystem::Si).unwrap();
        assert_eq!(s.shape, Shape::Multistep3211 { width_s: 0.3 });
    }

    #[test]
    fn mistakes_are_named() {
        let c = controls();
        let err = |t: &str| parse_input(t, &c, UnitSystem::Si).unwrap_err().to_string();
        assert!(err("elevatr=step(1deg)").contains("did you mean `elevator`"));
        assert!(err("elevator=wiggle(1deg)").contains("unknown input shape `wiggle`"));
        assert!(err("elevator=doublet(1deg, at=1s)").contains("doublet needs width"));
        assert!(err("elevator=step(1deg, width=1s)").contains("not an argument of step"));
        assert!(err("elevator=step(1ft)").contains("amplitude"));
        assert!(err("elevator=doublet(1deg, width=-1s)").contains("positive"));
        assert!(err("elevator").contains("expected CONTROL=SHAPE"));
        assert!(err("elevator=step(1deg, at=1s, at=2s)").contains("twice"));
    }

    #[test]
    fn tables_read_units_and_refuse_bad_rows() {
        let c = controls();
        let s = parse_input_table(
            "time_s,elevator_deg,throttle\n0,0,0\n1,2,0.1\n",
            &c,
            UnitSystem::Si,
        )
        .unwrap();
        assert_eq!(s.len(), 2);
        match &s[0].shape {
            Shape::Table { times_s, values } => {
                assert_eq!(times_s, &vec![0.0, 1.0]);
                assert!((values[1] - 2f64.to_radians()).abs() < 1e-16);
            }
            other => panic!("{other:?}"),
        }
        let err = |t: &str| {
            parse_input_table(t, &c, UnitSystem::Si)
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            err("time_s,elevator_deg\n0,0\n1,1\n1,2\n"),
            "line 4, column 1: time 1 s does not increase (previous row: 1 s)"
        );
        assert!(err("elevator_deg\n0\n").contains("no time column"));
        assert!(err("time_s,elevatr\n0,0\n").contains("did you mean `elevator`"));
        assert!(err("time_s,elevator_ft\n0,0\n").contains("not a unit of elevator"));
        assert_eq!(
            err("time_s,elevator\n0,x\n"),
            "line 2, column 2: `x` is not a finite number"
        );
        assert!(err("time_s,elevator\n0\n").starts_with("line 2"));
    }
}
