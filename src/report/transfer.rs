//! Tables and text forms of transfer functions ([`crate::transfer`]): polynomials and
//! factored forms, the transfer-function, steady-state, resolvent, Bode, margins and
//! time-response tables.

use super::{DataTable, Value, time_suffix};
use crate::modes::Root;
use crate::state_space::StateSpace;
use crate::transfer::*;
use crate::units::format_number;

/// A polynomial for people: `20.50 s^3 + 47.90 s^2 + 219.8 s`.
pub fn poly_text(p: &[f64]) -> String {
    let deg = p.len().saturating_sub(1);
    let mut out = String::new();
    for (k, &c) in p.iter().enumerate() {
        if c == 0.0 {
            continue;
        }
        let power = deg - k;
        let mag = format_number(c.abs());
        let term = match (power, mag.as_str()) {
            (0, _) => mag.clone(),
            (_, "1") | (_, "1.000") => s_power(power),
            _ => format!("{mag} {}", s_power(power)),
        };
        if out.is_empty() {
            if c < 0.0 {
                out.push('-');
            }
        } else {
            out.push_str(if c < 0.0 { " - " } else { " + " });
        }
        out.push_str(&term);
    }
    if out.is_empty() { "0".to_string() } else { out }
}

fn s_power(k: usize) -> String {
    match k {
        0 => String::new(),
        1 => "s".to_string(),
        _ => format!("s^{k}"),
    }
}

/// Factored form K s^k (s + a)(s + a ± jb)…, or with `quadratic` the complex pairs as
/// (s^2 + 2ζω s + ω²).
pub fn factored_text(gain: f64, roots: &[Root], quadratic: bool) -> String {
    if gain == 0.0 {
        return "0".to_string();
    }
    let mut parts = Vec::new();
    let lead = format_number(gain);
    if lead != "1" && lead != "1.000" || roots.is_empty() {
        parts.push(lead);
    }
    let origin = roots.iter().filter(|r| r.re == 0.0 && r.im == 0.0).count();
    if origin > 0 {
        parts.push(s_power(origin));
    }
    for r in roots {
        if r.re == 0.0 && r.im == 0.0 || r.im < 0.0 {
            continue;
        }
        let a = -r.re;
        let sign = |x: f64| if x < 0.0 { "-" } else { "+" };
        if r.im > 0.0 {
            if quadratic {
                let w2 = r.re * r.re + r.im * r.im;
                let two_zw = -2.0 * r.re;
                parts.push(format!(
                    "(s^2 {} {} s + {})",
                    sign(two_zw),
                    format_number(two_zw.abs()),
                    format_number(w2)
                ));
            } else {
                parts.push(format!(
                    "(s {} {} ± j{})",
                    sign(a),
                    format_number(a.abs()),
                    format_number(r.im)
                ));
            }
        } else {
            parts.push(format!("(s {} {})", sign(a), format_number(a.abs())));
        }
    }
    parts.join(" ")
}

/// Roots for people: `-1.000, -0.5000 ± j0.5000` (one of each conjugate pair), `none`.
pub fn roots_text(roots: &[Root]) -> String {
    if roots.is_empty() {
        return "none".to_string();
    }
    roots
        .iter()
        .filter(|r| r.im >= 0.0)
        .map(|r| {
            if r.im > 0.0 {
                format!("{} ± j{}", format_number(r.re), format_number(r.im))
            } else {
                format_number(r.re)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Tables for a terminal: the denominator, then one row per transfer function, then the
/// cancellations.
pub fn transfer_tables(set: &TransferSet, quadratic: bool) -> Vec<DataTable> {
    let poles: Vec<Root> = set.poles.clone();
    let mut t = DataTable::new(
        format!(
            "Transfer functions of the {} model ({}): d(s) = {} = {}",
            set.model,
            match set.method {
                Method::StateSpace => "state-space zeros",
                Method::Faddeev => "Faddeev-LeVerrier",
            },
            poly_text(&set.denominator),
            factored_text(1.0, &poles, quadratic)
        ),
        &[
            "output/input",
            "numerator n(s)",
            "factored",
            "zeros",
            "DC gain",
        ],
    );
    for f in &set.functions {
        t.rows.push(vec![
            format!("{}/{}", f.output.name, f.input.name).into(),
            poly_text(&f.numerator).into(),
            factored_text(f.gain, &f.zeros, quadratic).into(),
            roots_text(&f.zeros).into(),
            match f.dc_gain {
                Some(g) => Value::Number(g),
                None => "infinite".into(),
            },
        ]);
    }
    let mut tables = vec![t];
    let mut c = DataTable::new(
        format!("Pole-zero cancellations in the {} model", set.model),
        &[
            "output/input",
            "mode",
            "pole",
            "zero",
            "distance",
            "verdict",
        ],
    );
    for f in &set.functions {
        for k in &f.cancellations {
            c.rows.push(vec![
                format!("{}/{}", f.output.name, f.input.name).into(),
                format!("{} ({})", k.mode_name, k.mode).into(),
                roots_text(&[k.pole]).into(),
                roots_text(&[k.zero]).into(),
                Value::Number(k.distance),
                k.verdict.clone().into(),
            ]);
        }
    }
    if !c.rows.is_empty() {
        tables.push(c);
    }
    tables
}

/// Columns of [`transfer_csv`] (docs/output.md).
pub const TRANSFER_CSV_COLUMNS: [&str; 10] = [
    "model",
    "input",
    "input_unit",
    "output",
    "output_unit",
    "time_unit",
    "item",
    "index",
    "re",
    "im",
];

/// All transfer functions as one long CSV table: one row per coefficient (`numerator`,
/// `denominator`, index = power of s), root (`zero`, `pole`, index 1…), `gain` and
/// `dc_gain` (empty `re` when infinite).
pub fn transfer_csv(sets: &[TransferSet]) -> DataTable {
    let mut t = DataTable::new("", &TRANSFER_CSV_COLUMNS);
    for set in sets {
        for f in &set.functions {
            let head = |item: &str, index: Value, re: Value, im: Value| {
                vec![
                    set.model.as_str().into(),
                    f.input.name.as_str().into(),
                    f.input.unit.as_str().into(),
                    f.output.name.as_str().into(),
                    f.output.unit.as_str().into(),
                    set.time_unit.as_str().into(),
                    item.into(),
                    index,
                    re,
                    im,
                ]
            };
            for (item, p) in [("numerator", &f.numerator), ("denominator", &f.denominator)] {
                let deg = p.len() - 1;
                for (k, &c) in p.iter().enumerate() {
                    t.rows.push(head(
                        item,
                        Value::Number((deg - k) as f64),
                        c.into(),
                        0.0.into(),
                    ));
                }
            }
            for (item, roots) in [("zero", &f.zeros), ("pole", &f.poles)] {
                for (k, r) in roots.iter().enumerate() {
                    t.rows.push(head(
                        item,
                        Value::Number((k + 1) as f64),
                        r.re.into(),
                        r.im.into(),
                    ));
                }
            }
            t.rows
                .push(head("gain", Value::Empty, f.gain.into(), Value::Empty));
            t.rows.push(head(
                "dc_gain",
                Value::Empty,
                f.dc_gain.map_or(Value::Empty, Value::Number),
                Value::Empty,
            ));
        }
    }
    t
}

/// Steady states as a table (`steady_state` CSV: model, input, step, output, unit, value).
pub fn steady_state_table(states: &[SteadyState]) -> DataTable {
    let mut t = DataTable::new(
        "Steady states after a step input (final-value theorem)",
        &[
            "model",
            "input",
            "input_unit",
            "step",
            "output",
            "output_unit",
            "value",
            "note",
        ],
    );
    for s in states {
        for v in &s.values {
            t.rows.push(vec![
                s.model.as_str().into(),
                s.input.name.as_str().into(),
                s.input.unit.as_str().into(),
                s.step.into(),
                v.output.name.as_str().into(),
                v.output.unit.as_str().into(),
                v.value.map_or(Value::Empty, Value::Number),
                v.reason.clone().map_or(Value::Empty, Value::Text),
            ]);
        }
    }
    t
}

/// The resolvent as a table: one row per entry c_ij(s), and d(s).
pub fn resolvent_table(ss: &StateSpace, r: &faddeev::Resolvent) -> DataTable {
    let mut t = DataTable::new(
        format!(
            "Resolvent [sI - A]^-1 = C(s)/d(s) of the {} model (Faddeev-LeVerrier, Durham app. D); \
             d(s) = {}; Cayley-Hamilton residual {:.1e}",
            ss.name,
            poly_text(&r.d),
            r.residual
        ),
        &["entry", "c_ij(s)"],
    );
    let n = ss.n_states();
    for i in 0..n {
        for j in 0..n {
            t.rows.push(vec![
                format!(
                    "c{}{} ({}, {})",
                    i + 1,
                    j + 1,
                    ss.states[i].name,
                    ss.states[j].name
                )
                .into(),
                poly_text(&poly::trim(&r.entry(i, j), 0.0)).into(),
            ]);
        }
    }
    t
}

/// Bode responses as one long table: model, input, output, `freq_rad_s`, `mag_db`,
/// `phase_deg` (`freq_rad_t_hat` for a non-dimensional model).
pub fn bode_table(
    model: &str,
    time_unit: &str,
    responses: &[freq::FrequencyResponse],
) -> DataTable {
    let freq_col = format!("freq_rad_{}", time_suffix(time_unit));
    let mut t = DataTable::new(
        format!("Frequency response of the {model} model (Bode, phase unwrapped)"),
        &["model", "input", "output", &freq_col, "mag_db", "phase_deg"],
    );
    for r in responses {
        for k in 0..r.freq.len() {
            t.rows.push(vec![
                model.into(),
                r.input.name.as_str().into(),
                r.output.name.as_str().into(),
                r.freq[k].into(),
                r.mag_db[k].into(),
                r.phase_deg[k].into(),
            ]);
        }
    }
    t
}

/// Margins as a table, one row per loop.
pub fn margins_table(model: &str, time_unit: &str, margins: &[freq::Margins]) -> DataTable {
    let u = time_suffix(time_unit);
    let pc = format!("phase_crossover_rad_{u}");
    let gc = format!("gain_crossover_rad_{u}");
    let mut t = DataTable::new(
        format!("Stability margins of the loops L = k g of the {model} model (negative feedback)"),
        &[
            "model",
            "input",
            "output",
            "loop_gain",
            "gain_margin_db",
            &pc,
            "phase_margin_deg",
            &gc,
            "closed_loop",
            "rhp_poles_open_loop",
            "rhp_poles_closed_loop",
            "encirclements",
        ],
    );
    let opt = |x: Option<f64>| x.map_or(Value::Empty, Value::Number);
    for m in margins {
        let st = m.stability.as_ref();
        let count = |x: Option<usize>| x.map_or(Value::Empty, |v| Value::Number(v as f64));
        t.rows.push(vec![
            model.into(),
            m.input.name.as_str().into(),
            m.output.name.as_str().into(),
            m.loop_gain.into(),
            opt(m.gain_margin_db),
            opt(m.phase_crossover),
            opt(m.phase_margin_deg),
            opt(m.gain_crossover),
            st.map_or(Value::Empty, |s| {
                if s.stable {
                    "stable"
                } else if s.closed_loop_marginal > 0 {
                    "marginal"
                } else {
                    "unstable"
                }
                .into()
            }),
            count(st.map(|s| s.open_loop_unstable)),
            count(st.map(|s| s.closed_loop_unstable)),
            st.and_then(|s| s.encirclements)
                .map_or(Value::Empty, |n| Value::Number(n as f64)),
        ]);
    }
    t
}

/// The pitch-attitude bandwidth criterion of each response (MIL-STD-1797A 4.2.1.2, the
/// alternative criterion; [`bandwidth`]): one row per input/output pair.
pub fn bandwidth_table(model: &str, time_unit: &str, rows: &[bandwidth::Bandwidth]) -> DataTable {
    let u = time_suffix(time_unit);
    let names = [
        format!("from_rad_{u}"),
        format!("omega_180_rad_{u}"),
        format!("omega_bw_phase_rad_{u}"),
        format!("omega_bw_gain_rad_{u}"),
        format!("omega_bw_rad_{u}"),
        format!("tau_p_{u}"),
    ];
    let mut t = DataTable::new(
        format!(
            "Bandwidth and phase delay of the {model} model (MIL-STD-1797A 4.2.1.2: phase -135 \
             deg, gain 6 dB above the gain at -180 deg; tau_p from the phase at 2 omega_180)"
        ),
        &[
            "model",
            "input",
            "output",
            &names[0],
            "sign",
            &names[1],
            "gain_180_db",
            &names[2],
            &names[3],
            &names[4],
            "limited_by",
            "phase_2w180_deg",
            &names[5],
        ],
    );
    let opt = |x: Option<f64>| x.map_or(Value::Empty, Value::Number);
    for b in rows {
        t.rows.push(vec![
            model.into(),
            b.input.name.as_str().into(),
            b.output.name.as_str().into(),
            b.from.into(),
            b.sign.into(),
            opt(b.omega_180),
            opt(b.gain_180_db),
            opt(b.omega_bw_phase),
            opt(b.omega_bw_gain),
            opt(b.omega_bw),
            match (b.gain_limited, b.omega_bw_phase) {
                (Some(true), _) => "gain".into(),
                (Some(false), _) | (None, Some(_)) => "phase".into(),
                (None, None) => Value::Empty,
            },
            opt(b.phase_2w180_deg),
            opt(b.phase_delay),
        ]);
    }
    t
}

/// The resolvent in long CSV form: `model,row,column,power,value`, one row per coefficient of
/// each c_ij(s), then d(s) with `row` = `d` and an empty `column`.
pub fn resolvent_csv(ss: &StateSpace, r: &faddeev::Resolvent) -> DataTable {
    let mut t = DataTable::new("", &["model", "row", "column", "power", "value"]);
    let n = ss.n_states();
    for i in 0..n {
        for j in 0..n {
            for (k, c) in r.entry(i, j).iter().enumerate() {
                t.rows.push(vec![
                    ss.name.as_str().into(),
                    ss.states[i].name.as_str().into(),
                    ss.states[j].name.as_str().into(),
                    Value::Number((n - 1 - k) as f64),
                    Value::Number(*c),
                ]);
            }
        }
    }
    for (k, c) in r.d.iter().enumerate() {
        t.rows.push(vec![
            ss.name.as_str().into(),
            "d".into(),
            Value::Empty,
            Value::Number((n - k) as f64),
            Value::Number(*c),
        ]);
    }
    t
}
