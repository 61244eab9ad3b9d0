//! The inline law of `--feedback` (and of a law file's `feedback` lines):
//! `INPUT = TERM (± TERM)*`, a term being `[GAIN *] OUTPUT (* FILTER)*` with the filters
//! `washout(T)`, `lag(T)`, `lead_lag(T1, T2)`, `pi(T)`, `integral`, `second_order(WN, ZETA)`,
//! `notch(WN, ZETA_ZERO, ZETA_POLE)`, `delay(T[, ORDER])` (Padé, order 2 by default) and
//! `tf([NUM], [DEN])` (descending powers of s). Times are in the model's time unit (an
//! optional trailing `s`), frequencies in rad per time unit (optional `rad/s`). Examples:
//! `elevator = 0.222*q`, `rudder = 2*r*washout(1s) - 0.5*beta`,
//! `elevator = 0.1*q*tf([1, 2], [1, 4, 8])*delay(0.05s, 3)`.

use super::{
    Actuator, ActuatorLimits, ControlError, Feedback, Filter, Interconnect, MAX_PADE_ORDER,
};

/// The actuator of `--actuator INPUT=T[,min=LO,max=HI][,rate=R]` (T in the model's time
/// unit, an optional trailing `s`; its sign is checked where the loop is closed; the
/// limits as in a law file's actuator table: `min`/`max` in rad unless a unit is given
/// (`-25deg`), `rate` (or `rate_limit`) in rad/s unless a unit is given (`60deg/s`)).
pub fn parse_actuator(text: &str) -> Result<Actuator, ControlError> {
    let err = |reason: String| ControlError::ActuatorSyntax {
        text: text.to_string(),
        reason,
    };
    let mut parts = text.split(',');
    let first = parts.next().unwrap_or_default();
    let (input, tau) = first
        .split_once('=')
        .ok_or_else(|| err("expected INPUT=T, e.g. elevator=0.05s".into()))?;
    let t = tau.trim();
    let t = t.strip_suffix('s').unwrap_or(t).trim();
    let time_constant: f64 = t
        .parse()
        .map_err(|_| err(format!("`{tau}` is not a time constant")))?;
    let (mut min, mut max, mut rate) = (None, None, None);
    for part in parts {
        let (key, value) = part
            .split_once('=')
            .ok_or_else(|| err(format!("`{part}`: expected KEY=VALUE (min, max, rate)")))?;
        let (slot, unit) = match key.trim() {
            "min" => (&mut min, "rad"),
            "max" => (&mut max, "rad"),
            "rate" | "rate_limit" => (&mut rate, "rad/s"),
            other => {
                return Err(err(format!(
                    "unknown actuator limit `{other}` (use min, max, rate)"
                )));
            }
        };
        let v = crate::units::parse_in_unit(value.trim(), unit)
            .map_err(|e| err(format!("`{}`: {e}", value.trim())))?;
        if !v.is_finite() {
            return Err(err(format!("`{}` is not finite", value.trim())));
        }
        *slot = Some(v);
    }
    let position = match (min, max) {
        (None, None) => None,
        (Some(lo), Some(hi)) if lo < hi => Some((lo, hi)),
        (Some(lo), Some(hi)) => {
            return Err(err(format!("min ({lo} rad) is not below max ({hi} rad)")));
        }
        _ => return Err(err("give both min and max, or neither".into())),
    };
    if rate.is_some_and(|r| r <= 0.0) {
        return Err(err("the rate limit must be positive".into()));
    }
    Ok(Actuator {
        input: input.trim().to_string(),
        time_constant,
        limits: ActuatorLimits { position, rate },
    })
}

/// A reference interconnect `INPUT = GAIN*FROM` (e.g. `rudder = -0.423*aileron`).
pub fn parse_interconnect(text: &str) -> Result<Interconnect, ControlError> {
    let paths = parse_feedback(text)?;
    match paths.as_slice() {
        [p] if p.filter.is_none() => Ok(Interconnect {
            input: p.input.clone(),
            from: p.output.clone(),
            gain: p.gain,
        }),
        _ => Err(ControlError::Syntax {
            text: text.to_string(),
            reason: "an interconnect is one geared input, INPUT = GAIN*FROM, with no filter".into(),
        }),
    }
}

/// The feedback paths of one inline law.
pub fn parse_feedback(text: &str) -> Result<Vec<Feedback>, ControlError> {
    let err = |reason: String| ControlError::Syntax {
        text: text.to_string(),
        reason,
    };
    let (input, rhs) = text
        .split_once('=')
        .ok_or_else(|| err("expected INPUT = GAIN*OUTPUT, e.g. `elevator = 0.222*q`".into()))?;
    let input = input.trim();
    if input.is_empty() || !is_name(input) {
        return Err(err(format!("`{input}` is not an input name")));
    }
    // Split into signed terms at top-level + and − (not inside parentheses, not an
    // exponent's sign).
    let mut terms: Vec<(f64, String)> = Vec::new();
    let mut depth = 0i32;
    let mut current = String::new();
    let mut sign = 1.0;
    for ch in rhs.chars() {
        let prev = current.trim_end().chars().last();
        let exponent = matches!(prev, Some('e' | 'E'))
            && current
                .trim()
                .trim_end_matches(['e', 'E'])
                .chars()
                .last()
                .is_some_and(|c| c.is_ascii_digit() || c == '.');
        match ch {
            '(' => depth += 1,
            ')' => depth -= 1,
            _ => {}
        }
        if (ch == '+' || ch == '-') && depth == 0 && !exponent {
            if current.trim().is_empty() {
                if ch == '-' {
                    sign = -sign;
                }
                continue;
            }
            terms.push((sign, std::mem::take(&mut current)));
            sign = if ch == '-' { -1.0 } else { 1.0 };
            continue;
        }
        current.push(ch);
    }
    if !current.trim().is_empty() {
        terms.push((sign, current));
    } else {
        return Err(err("a term is missing after the last sign".into()));
    }
    terms
        .into_iter()
        .map(|(sign, t)| term(input, sign, t.trim()).map_err(err))
        .collect()
}

fn is_name(s: &str) -> bool {
    s.chars()
        .all(|c| c.is_alphanumeric() || c == '_' || c == '.')
        && s.chars()
            .next()
            .is_some_and(|c| c.is_alphabetic() || c == '_')
}

fn time(arg: &str) -> Result<f64, String> {
    let a = arg.trim();
    let a = a.strip_suffix('s').unwrap_or(a).trim();
    let v: f64 = a
        .parse()
        .map_err(|_| format!("`{arg}` is not a time (e.g. 0.5s)"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("time `{arg}` must be positive"))
    }
}

fn rate(arg: &str) -> Result<f64, String> {
    let a = arg.trim();
    let a = a.strip_suffix("rad/s").unwrap_or(a).trim();
    let v: f64 = a
        .parse()
        .map_err(|_| format!("`{arg}` is not a frequency (e.g. 10rad/s)"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("frequency `{arg}` must be positive"))
    }
}

fn damping(arg: &str) -> Result<f64, String> {
    let v: f64 = arg
        .trim()
        .parse()
        .map_err(|_| format!("`{arg}` is not a damping ratio"))?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(format!("damping ratio `{arg}` must be zero or positive"))
    }
}

/// `[c, c, …]`: polynomial coefficients, descending powers.
fn coefficients(arg: &str) -> Result<Vec<f64>, String> {
    let inner = arg
        .trim()
        .strip_prefix('[')
        .and_then(|a| a.strip_suffix(']'))
        .ok_or_else(|| format!("`{arg}`: coefficients are written [c1, c2, …]"))?;
    let c: Vec<f64> = inner
        .split(',')
        .map(|c| {
            c.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("`{}` is not a finite coefficient", c.trim()))
        })
        .collect::<Result<_, _>>()?;
    if c.iter().all(|v| *v == 0.0) {
        return Err(format!("`{arg}` is the zero polynomial"));
    }
    Ok(c)
}

/// Split at top-level `sep` (outside parentheses and brackets).
fn split_top(t: &str, sep: char) -> Vec<String> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut cur = String::new();
    for ch in t.chars() {
        match ch {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            c if c == sep && depth == 0 => {
                out.push(std::mem::take(&mut cur));
                continue;
            }
            _ => {}
        }
        cur.push(ch);
    }
    out.push(cur);
    out
}

fn filter(f: &str) -> Result<Filter, String> {
    let (name, args) = match f.split_once('(') {
        Some((n, rest)) => (
            n.trim(),
            rest.strip_suffix(')')
                .ok_or_else(|| format!("`{f}`: missing `)`"))?,
        ),
        None => (f.trim(), ""),
    };
    let args: Vec<String> = if args.trim().is_empty() {
        Vec::new()
    } else {
        split_top(args, ',')
    };
    let want = |k: usize| {
        if args.len() == k {
            Ok(())
        } else {
            Err(format!(
                "`{name}` takes {k} argument(s), got {}",
                args.len()
            ))
        }
    };
    match name {
        "washout" => want(1).and_then(|_| Ok(Filter::washout(time(&args[0])?))),
        "lag" => want(1).and_then(|_| Ok(Filter::lag(time(&args[0])?))),
        "lead_lag" => want(2).and_then(|_| Ok(Filter::lead_lag(time(&args[0])?, time(&args[1])?))),
        "pi" => want(1).and_then(|_| Ok(Filter::pi(time(&args[0])?))),
        "integral" => want(0).map(|_| Filter::integral()),
        "second_order" => {
            want(2).and_then(|_| Ok(Filter::second_order(rate(&args[0])?, damping(&args[1])?)))
        }
        "notch" => want(3).and_then(|_| {
            Ok(Filter::notch(
                rate(&args[0])?,
                damping(&args[1])?,
                damping(&args[2])?,
            ))
        }),
        "delay" => {
            let order = match args.len() {
                1 => 2,
                2 => args[1]
                    .trim()
                    .parse::<usize>()
                    .ok()
                    .filter(|n| (1..=MAX_PADE_ORDER).contains(n))
                    .ok_or_else(|| {
                        format!(
                            "Padé order `{}` must be a whole number from 1 to {MAX_PADE_ORDER}",
                            args[1].trim()
                        )
                    })?,
                k => return Err(format!("`delay` takes 1 or 2 arguments, got {k}")),
            };
            Ok(Filter::delay(time(&args[0])?, order))
        }
        "tf" => want(2).and_then(|_| {
            Ok(Filter::transfer(
                coefficients(&args[0])?,
                coefficients(&args[1])?,
            ))
        }),
        other => Err(format!(
            "unknown filter `{other}` (washout(T), lag(T), lead_lag(T1, T2), pi(T), integral, \
             second_order(WN, ZETA), notch(WN, ZETA_ZERO, ZETA_POLE), delay(T[, ORDER]), \
             tf([NUM], [DEN]))"
        )),
    }
}

fn term(input: &str, sign: f64, t: &str) -> Result<Feedback, String> {
    let mut gain = sign;
    let mut output: Option<String> = None;
    let mut filters: Vec<Filter> = Vec::new();
    for factor in split_top(t, '*') {
        let f = factor.trim();
        if f.is_empty() {
            return Err(format!("empty factor in `{t}`"));
        }
        if let Ok(v) = f.parse::<f64>() {
            if !v.is_finite() {
                return Err(format!("gain `{f}` is not finite"));
            }
            gain *= v;
        } else if f.contains('(') || f == "integral" {
            filters.push(filter(f)?);
        } else if is_name(f) {
            if let Some(o) = &output {
                return Err(format!("`{t}` names two outputs, `{o}` and `{f}`"));
            }
            output = Some(f.to_string());
        } else {
            return Err(format!("`{f}` is neither a number, an output nor a filter"));
        }
    }
    let output = output.ok_or_else(|| format!("`{t}` names no output"))?;
    // Several filters in series: multiply the polynomials.
    let filter = filters.into_iter().reduce(|a, b| Filter {
        name: format!("{}_{}", a.name, b.name),
        num: crate::transfer::poly::mul(&a.num, &b.num),
        den: crate::transfer::poly::mul(&a.den, &b.den),
    });
    Ok(Feedback {
        input: input.to_string(),
        output,
        gain,
        filter,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_gains_signs_and_filters() {
        let f = parse_feedback("elevator = 0.222*q").unwrap();
        assert_eq!(f.len(), 1);
        assert_eq!(
            (f[0].input.as_str(), f[0].output.as_str(), f[0].gain),
            ("elevator", "q", 0.222)
        );
        let f = parse_feedback("rudder = 2*r*washout(1s) - 0.5*beta + 1e-3*p").unwrap();
        assert_eq!(f.len(), 3);
        assert_eq!(f[0].filter.as_ref().unwrap(), &Filter::washout(1.0));
        assert_eq!((f[1].output.as_str(), f[1].gain), ("beta", -0.5));
        assert_eq!((f[2].output.as_str(), f[2].gain), ("p", 1e-3));
        let f = parse_feedback("elevator = -q").unwrap();
        assert_eq!(f[0].gain, -1.0);
        let f = parse_feedback("throttle = 0.1*u*lag(0.5)*integral").unwrap();
        let flt = f[0].filter.as_ref().unwrap();
        assert_eq!(flt.den, vec![0.5, 1.0, 0.0]);
    }

    #[test]
    fn rejects_what_it_cannot_read() {
        for bad in [
            "elevator 0.2*q",
            "= 0.2*q",
            "elevator = 0.2",
            "elevator = 0.2*q*r",
            "elevator = 0.2*q*washout(0)",
            "elevator = 0.2*q*notch(1)",
            "elevator = 0.2*q +",
            "elevator = inf*q",
            "elevator = 0.2*q*delay(0.1, 11)",
            "elevator = 0.2*q*delay(0.1, 1.5)",
            "elevator = 0.2*q*tf([1], [0, 0])",
            "elevator = 0.2*q*tf(1, [1, 1])",
            "elevator = 0.2*q*second_order(-1, 0.7)",
            "elevator = 0.2*q*notch(10, 0.1)",
        ] {
            assert!(parse_feedback(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn parses_the_higher_order_elements() {
        let f = parse_feedback("elevator = 0.1*q*tf([1, 2], [1, 4, 8])*delay(0.05s, 3)").unwrap();
        let flt = f[0].filter.as_ref().unwrap();
        assert_eq!(flt.name, "tf_delay");
        // (s + 2)·Padé-3 numerator: degree 4 over degree 5.
        assert_eq!((flt.num.len(), flt.den.len()), (5, 6));
        let f = parse_feedback("aileron = 0.5*p*second_order(20rad/s, 0.7)*notch(30, 0.02, 0.5)")
            .unwrap();
        assert_eq!(f[0].filter.as_ref().unwrap().den.len(), 5);
        assert_eq!(
            parse_feedback("elevator = q*delay(0.1)").unwrap()[0]
                .filter
                .as_ref()
                .unwrap(),
            &Filter::delay(0.1, 2)
        );
        let i = parse_interconnect("rudder = -0.423*aileron").unwrap();
        assert_eq!(
            (i.input.as_str(), i.from.as_str(), i.gain),
            ("rudder", "aileron", -0.423)
        );
        assert!(parse_interconnect("rudder = 0.4*aileron*lag(1)").is_err());
        assert!(parse_interconnect("rudder = 0.4*aileron + p").is_err());
    }
}
