//! Choosing inputs and outputs by name, and geared inputs (`ari = aileron − 0.423 rudder`,
//! Durham eq. 12.40).

use super::*;

/// Indices of the inputs named (all inputs when `names` is empty).
pub fn select_inputs(ss: &StateSpace, names: &[String]) -> Result<Vec<usize>, TransferError> {
    if ss.inputs.is_empty() {
        return Err(TransferError::NoInputs {
            model: ss.name.clone(),
        });
    }
    if names.is_empty() {
        return Ok((0..ss.inputs.len()).collect());
    }
    names
        .iter()
        .map(|n| {
            ss.inputs.iter().position(|s| &s.name == n).ok_or_else(|| {
                TransferError::UnknownSignal {
                    what: "input".to_string(),
                    name: n.clone(),
                    model: ss.name.clone(),
                    choices: ss
                        .inputs
                        .iter()
                        .map(|s| s.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", "),
                }
            })
        })
        .collect()
}

/// The outputs named (every state when `names` is empty).
pub fn select_outputs(
    ss: &StateSpace,
    names: &[String],
    ctx: &OutputContext,
) -> Result<Vec<Output>, TransferError> {
    if names.is_empty() {
        let mut all = state_outputs(ss);
        all.extend(super::outputs::model_outputs(ss));
        return Ok(all);
    }
    names.iter().map(|n| output(ss, n, ctx)).collect()
}

/// The model with one more input, `name` = Σ k_i · input_i: a mechanical gearing such as
/// the M2-F2's aileron–rudder interconnect δ_r = −0.423 δ_a (Durham §12.2.4), whose B
/// column is B[:, aileron] − 0.423 B[:, rudder]. The new input has the unit and kind of the
/// first term's input.
pub fn with_combined_input(
    ss: &StateSpace,
    name: &str,
    terms: &[(String, f64)],
) -> Result<StateSpace, TransferError> {
    check_model(ss)?;
    if terms.is_empty() {
        return Err(TransferError::Invalid(format!(
            "input combination {name:?} has no terms"
        )));
    }
    if ss.inputs.iter().any(|s| s.name == name) {
        return Err(TransferError::Invalid(format!(
            "the {} model already has an input named {name:?}",
            ss.name
        )));
    }
    let names: Vec<String> = terms.iter().map(|(n, _)| n.clone()).collect();
    let idx = select_inputs(ss, &names)?;
    if terms.iter().any(|(_, k)| !k.is_finite()) {
        return Err(TransferError::Invalid(format!(
            "input combination {name:?} has a non-finite coefficient"
        )));
    }
    let n = ss.n_states();
    let m = ss.inputs.len();
    let mut b = DMatrix::zeros(n, m + 1);
    b.view_mut((0, 0), (n, m)).copy_from(&ss.b);
    for (&j, (_, k)) in idx.iter().zip(terms) {
        for i in 0..n {
            b[(i, m)] += k * ss.b[(i, j)];
        }
    }
    let first = &ss.inputs[idx[0]];
    let mut out = ss.clone();
    out.inputs.push(Signal {
        name: name.to_string(),
        unit: first.unit.clone(),
        kind: first.kind,
    });
    out.b = b;
    for o in &mut out.outputs {
        let d = idx.iter().zip(terms).map(|(&j, (_, k))| k * o.d[j]).sum();
        o.d.push(d);
    }
    Ok(out)
}

/// Parse `NAME=EXPR`, EXPR a sum of `[k*]input` terms: `ari=aileron-0.423*rudder`.
pub fn parse_combination(text: &str) -> Result<(String, Vec<(String, f64)>), TransferError> {
    let bad = |why: &str| {
        TransferError::Invalid(format!(
            "input combination {text:?}: {why} (expected NAME=k1*input1+k2*input2, e.g. \
             ari=aileron-0.423*rudder)"
        ))
    };
    let (name, expr) = text.split_once('=').ok_or_else(|| bad("no '='"))?;
    let name = name.trim();
    if name.is_empty() {
        return Err(bad("empty name"));
    }
    // Split at '+'/'-' that start a term (not inside a number's exponent).
    let mut terms = Vec::new();
    let mut current = String::new();
    let chars: Vec<char> = expr.chars().filter(|c| !c.is_whitespace()).collect();
    for (i, &ch) in chars.iter().enumerate() {
        let exponent =
            i > 0 && matches!(chars[i - 1], 'e' | 'E') && i > 1 && chars[i - 2].is_ascii_digit();
        if (ch == '+' || ch == '-') && !current.is_empty() && !current.ends_with('*') && !exponent {
            terms.push(std::mem::take(&mut current));
        }
        current.push(ch);
    }
    if !current.is_empty() {
        terms.push(current);
    }
    let mut out = Vec::new();
    for t in terms {
        let (coef, input) = match t.split_once('*') {
            Some((k, input)) => (
                k.parse::<f64>()
                    .map_err(|_| bad(&format!("{k:?} is not a number")))?,
                input.to_string(),
            ),
            None => match t.strip_prefix('-') {
                Some(rest) => (-1.0, rest.to_string()),
                None => (1.0, t.trim_start_matches('+').to_string()),
            },
        };
        let input = input.trim_start_matches('+').to_string();
        if input.is_empty() {
            return Err(bad("a term has no input name"));
        }
        out.push((input, coef));
    }
    if out.is_empty() {
        return Err(bad("no terms"));
    }
    Ok((name.to_string(), out))
}
