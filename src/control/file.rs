//! Control laws as data: the `[control_law.NAME]` tables of an aircraft file or of a law
//! file of their own (docs/aircraft-format.md), read with located diagnostics
//! (`file:line:column`) like every other input.
//!
//! ```toml
//! [control_law.pitch_damper]
//! description = "A-4 pitch damper, Durham eq. 12.32"
//! convention = "u = K y + r"          # Durham's (the default); or "u = -K y + r"
//! feedback = ["elevator = 0.222*q"]   # the --feedback grammar, one line per equation
//! interconnect = []                   # e.g. "rudder = -0.423*aileron"
//! [control_law.pitch_damper.actuator.elevator]
//! time_constant = "0.05s"
//! min = "-25deg"
//! max = "15deg"
//! rate_limit = "60deg/s"
//! ```

use toml::{Table, Value};

use super::{Actuator, ActuatorLimits, Law, parse_feedback, parse_interconnect};
use crate::aircraft::{Diagnostic, LoadError, error_at, locate, parse_table, read_text};
use crate::suggest::did_you_mean;
use crate::units::parse_in_unit;

/// A law read from a file, with its name and provenance.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedLaw {
    /// The table's name (`pitch_damper` of `[control_law.pitch_damper]`).
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// Where the law comes from.
    pub source: Option<String>,
    /// Whether the file wrote u = −K y + r (its gains have been negated into `law`).
    pub negative_convention: bool,
    /// The law, in Durham's convention u = K y + r.
    pub law: Law,
}

/// Keys of a `[control_law.NAME]` table.
const KEYS: [&str; 6] = [
    "description",
    "source",
    "convention",
    "feedback",
    "interconnect",
    "actuator",
];
/// Keys of `[control_law.NAME.actuator.INPUT]`.
const ACTUATOR_KEYS: [&str; 4] = ["time_constant", "min", "max", "rate_limit"];

/// Read every law of a file, in the order the file writes them.
pub fn laws_in_file(path: &std::path::Path) -> Result<Vec<NamedLaw>, LoadError> {
    let text = read_text(path)?;
    parse_laws(&path.display().to_string(), &text)
}

struct Ctx<'a> {
    path: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn err(&self, key_path: &[&str], message: impl Into<String>) -> LoadError {
        error_at(self.path, self.text, key_path, message)
    }

    fn unknown_keys(&self, table: &Table, at: &[&str], keys: &[&str]) -> Result<(), LoadError> {
        for k in table.keys() {
            if !keys.contains(&k.as_str()) {
                let mut p = at.to_vec();
                p.push(k);
                let what = at.join(".");
                let mut e = Diagnostic::at(
                    self.path,
                    self.text,
                    locate(self.text, &p),
                    format!("unknown key `{k}` in [{what}]"),
                );
                e = match did_you_mean(k, keys) {
                    Some(s) => e.with_help(format!("did you mean `{s}`?")),
                    None => e.with_help(format!("valid keys: {}", keys.join(", "))),
                };
                return Err(LoadError::Invalid(Box::new(e)));
            }
        }
        Ok(())
    }
}

/// Parse the `[control_law.*]` tables of file text (`path` is used in messages only); a
/// file with no `control_law` table gives an empty list.
pub fn parse_laws(path: &str, text: &str) -> Result<Vec<NamedLaw>, LoadError> {
    let ctx = Ctx { path, text };
    let doc = parse_table(path, text)?;
    let Some(all) = doc.get("control_law") else {
        return Ok(Vec::new());
    };
    let Value::Table(all) = all else {
        return Err(ctx.err(
            &["control_law"],
            "`control_law` must be a table of named laws, [control_law.NAME]",
        ));
    };
    // File order: the position of each law's name in the text.
    let mut names: Vec<(usize, &String)> = all
        .keys()
        .map(|k| {
            let at = locate(text, &["control_law", k]).map_or(usize::MAX, |s| s.start);
            (at, k)
        })
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|(_, name)| one_law(&ctx, name, &all[name]))
        .collect()
}

fn string(ctx: &Ctx, t: &Table, at: &[&str], key: &str) -> Result<Option<String>, LoadError> {
    match t.get(key) {
        None => Ok(None),
        Some(Value::String(s)) => Ok(Some(s.clone())),
        Some(_) => Err(ctx.err(&[at, &[key]].concat(), format!("`{key}` must be a string"))),
    }
}

fn lines<'t>(ctx: &Ctx, t: &'t Table, at: &[&str], key: &str) -> Result<Vec<&'t str>, LoadError> {
    match t.get(key) {
        None => Ok(Vec::new()),
        Some(Value::Array(items)) => items
            .iter()
            .enumerate()
            .map(|(i, v)| match v {
                Value::String(s) => Ok(s.as_str()),
                _ => Err(ctx.err(
                    &[at, &[key, &i.to_string()]].concat(),
                    format!("each `{key}` entry is a string, e.g. \"elevator = 0.222*q\""),
                )),
            })
            .collect(),
        Some(_) => Err(ctx.err(
            &[at, &[key]].concat(),
            format!("`{key}` must be an array of strings, e.g. [\"elevator = 0.222*q\"]"),
        )),
    }
}

/// A quantity in `unit` (a bare number already is): `min = "-25deg"` for a surface in rad.
fn quantity(
    ctx: &Ctx,
    t: &Table,
    at: &[&str],
    key: &str,
    unit: &str,
) -> Result<Option<f64>, LoadError> {
    let here = [at, &[key]].concat();
    let v = match t.get(key) {
        None => return Ok(None),
        Some(Value::Float(x)) => *x,
        Some(Value::Integer(i)) => *i as f64,
        Some(Value::String(s)) => {
            parse_in_unit(s, unit).map_err(|e| ctx.err(&here, format!("`{key}` = {s:?}: {e}")))?
        }
        Some(_) => {
            return Err(ctx.err(&here, format!("`{key}` must be a number or a quantity")));
        }
    };
    if v.is_finite() {
        Ok(Some(v))
    } else {
        Err(ctx.err(&here, format!("`{key}` must be finite")))
    }
}

fn one_law(ctx: &Ctx, name: &str, value: &Value) -> Result<NamedLaw, LoadError> {
    let at = ["control_law", name];
    let Value::Table(t) = value else {
        return Err(ctx.err(&at, format!("`control_law.{name}` must be a table")));
    };
    ctx.unknown_keys(t, &at, &KEYS)?;
    let negative_convention = match string(ctx, t, &at, "convention")?.as_deref() {
        None => false,
        Some(c) => match c.split_whitespace().collect::<String>().as_str() {
            "u=Ky+r" | "u=+Ky+r" => false,
            "u=-Ky+r" | "u=−Ky+r" => true,
            _ => {
                return Err(ctx.err(
                    &[&at[..], &["convention"]].concat(),
                    format!(
                        "convention {c:?}: expected \"u = K y + r\" (Durham's positive \
                         feedback, the default) or \"u = -K y + r\""
                    ),
                ));
            }
        },
    };
    let sign = if negative_convention { -1.0 } else { 1.0 };
    let mut law = Law::default();
    for (i, line) in lines(ctx, t, &at, "feedback")?.into_iter().enumerate() {
        let paths = parse_feedback(line).map_err(|e| {
            ctx.err(
                &[&at[..], &["feedback", &i.to_string()]].concat(),
                e.to_string(),
            )
        })?;
        law.feedback.extend(paths.into_iter().map(|mut p| {
            p.gain *= sign;
            p
        }));
    }
    for (i, line) in lines(ctx, t, &at, "interconnect")?.into_iter().enumerate() {
        let ic = parse_interconnect(line).map_err(|e| {
            ctx.err(
                &[&at[..], &["interconnect", &i.to_string()]].concat(),
                e.to_string(),
            )
        })?;
        law.interconnects.push(ic);
    }
    match t.get("actuator") {
        None => {}
        Some(Value::Table(acts)) => {
            let mut inputs: Vec<(usize, &String)> = acts
                .keys()
                .map(|k| {
                    let p = ["control_law", name, "actuator", k];
                    (locate(ctx.text, &p).map_or(usize::MAX, |s| s.start), k)
                })
                .collect();
            inputs.sort();
            for (_, input) in inputs {
                law.actuators
                    .push(actuator(ctx, name, input, &acts[input])?);
            }
        }
        Some(_) => {
            return Err(ctx.err(
                &[&at[..], &["actuator"]].concat(),
                "`actuator` must be a table of inputs, [control_law.NAME.actuator.INPUT]",
            ));
        }
    }
    if law.is_empty() {
        return Err(ctx.err(
            &at,
            format!("control law `{name}` has no feedback, interconnect or actuator"),
        ));
    }
    Ok(NamedLaw {
        name: name.to_string(),
        description: string(ctx, t, &at, "description")?,
        source: string(ctx, t, &at, "source")?,
        negative_convention,
        law,
    })
}

fn actuator(ctx: &Ctx, law: &str, input: &str, value: &Value) -> Result<Actuator, LoadError> {
    let at = ["control_law", law, "actuator", input];
    let Value::Table(t) = value else {
        return Err(ctx.err(
            &at,
            format!("`actuator.{input}` must be a table with `time_constant`"),
        ));
    };
    ctx.unknown_keys(t, &at, &ACTUATOR_KEYS)?;
    let tau = quantity(ctx, t, &at, "time_constant", "s")?
        .ok_or_else(|| ctx.err(&at, format!("actuator `{input}` needs `time_constant`")))?;
    if tau <= 0.0 {
        return Err(ctx.err(
            &[&at[..], &["time_constant"]].concat(),
            format!("actuator `{input}`: the time constant must be positive"),
        ));
    }
    let min = quantity(ctx, t, &at, "min", "rad")?;
    let max = quantity(ctx, t, &at, "max", "rad")?;
    let position = match (min, max) {
        (None, None) => None,
        (Some(lo), Some(hi)) if lo < hi => Some((lo, hi)),
        (Some(lo), Some(hi)) => {
            return Err(ctx.err(
                &[&at[..], &["min"]].concat(),
                format!("actuator `{input}`: min ({lo} rad) is not below max ({hi} rad)"),
            ));
        }
        _ => {
            return Err(ctx.err(
                &at,
                format!("actuator `{input}`: give both `min` and `max`, or neither"),
            ));
        }
    };
    let rate = quantity(ctx, t, &at, "rate_limit", "rad/s")?;
    if rate.is_some_and(|r| r <= 0.0) {
        return Err(ctx.err(
            &[&at[..], &["rate_limit"]].concat(),
            format!("actuator `{input}`: the rate limit must be positive"),
        ));
    }
    Ok(Actuator {
        input: input.to_string(),
        time_constant: tau,
        limits: ActuatorLimits { position, rate },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = r#"
name = "laws"
[control_law.inner]
feedback = ["elevator = 0.222*q"]
[control_law.inner.actuator.elevator]
time_constant = "0.05s"
min = "-25deg"
max = 15.0e-2
rate_limit = "60deg/s"
[control_law.aardvark]
convention = "u = -K y + r"
feedback = ["throttle = 0.5*u*lag(2s) - 0.1*gamma"]
interconnect = ["rudder = -0.423*aileron"]
"#;

    #[test]
    fn reads_laws_in_file_order_with_units_and_conventions() {
        let laws = parse_laws("f.toml", FILE).unwrap();
        assert_eq!(laws.len(), 2);
        assert_eq!(laws[0].name, "inner");
        let a = &laws[0].law.actuators[0];
        assert_eq!(a.time_constant, 0.05);
        let (lo, hi) = a.limits.position.unwrap();
        assert!((lo + 25f64.to_radians()).abs() < 1e-15 && hi == 0.15);
        assert!((a.limits.rate.unwrap() - 60f64.to_radians()).abs() < 1e-15);
        // u = −K y + r: gains negated into Durham's convention.
        assert!(laws[1].negative_convention);
        let g: Vec<f64> = laws[1].law.feedback.iter().map(|p| p.gain).collect();
        assert_eq!(g, vec![-0.5, 0.1]);
        assert_eq!(laws[1].law.interconnects[0].gain, -0.423);
        assert!(parse_laws("f.toml", "name = \"x\"").unwrap().is_empty());
    }

    #[test]
    fn errors_point_at_the_line() {
        let cases = [
            (
                FILE.replace("0.222*q\"]", "0.222*q*notch(1)\"]"),
                4,
                "notch",
            ),
            (
                FILE.replace("max = 15.0e-2", "max = \"-30deg\""),
                7,
                "not below max",
            ),
            (
                FILE.replace("rate_limit", "rate_limt"),
                9,
                "did you mean `rate_limit`",
            ),
            (
                FILE.replace("\"u = -K y + r\"", "\"u = K y - r\""),
                11,
                "convention",
            ),
            (FILE.replace("\"0.05s\"", "\"5ft\""), 6, "time_constant"),
            (
                FILE.replace("-0.423*aileron", "-0.423*aileron*lag(1)"),
                13,
                "interconnect",
            ),
        ];
        for (text, line, needle) in cases {
            let e = parse_laws("f.toml", &text).unwrap_err().to_string();
            assert!(e.contains(&format!("f.toml:{line}:")), "{e}");
            assert!(e.contains(needle), "{e}");
        }
    }
}
