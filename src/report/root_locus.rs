//! Tables of a root locus ([`crate::control::locus`]): the open-loop poles and zeros, the
//! construction features (asymptotes, breakaway points, jω crossings, departure and arrival
//! angles), the gains selected, and the CSV of every point (one row per gain and branch).

use super::{DataTable, Value, time_suffix};
use crate::control::locus::{RootLocus, Selection};
use crate::modes::Root;

/// ω_n = |s| and ζ = −Re s/|s| of a root (ζ empty at the origin).
fn wn_zeta(r: &Root) -> (Value, Value) {
    let wn = r.re.hypot(r.im);
    let zeta = if wn > 0.0 {
        Value::Number(-r.re / wn)
    } else {
        Value::Empty
    };
    (Value::Number(wn), zeta)
}

/// Columns of [`locus_csv`] for a time unit: `gain, branch, real_rad_s, imag_rad_s,
/// wn_rad_s, zeta`.
pub fn locus_columns(time_unit: &str) -> Vec<String> {
    let t = time_suffix(time_unit);
    vec![
        "gain".into(),
        "branch".into(),
        format!("real_rad_{t}"),
        format!("imag_rad_{t}"),
        format!("wn_rad_{t}"),
        "zeta".into(),
    ]
}

/// Every point of the locus: one row per gain and branch (branches numbered from 1).
pub fn locus_csv(rl: &RootLocus) -> DataTable {
    let mut t = DataTable {
        title: format!("Root locus of {}/{}", rl.output.name, rl.input.name),
        columns: locus_columns(&rl.time_unit),
        rows: Vec::with_capacity(rl.gains.len() * rl.poles.len()),
    };
    for (k, roots) in rl.gains.iter().zip(&rl.roots) {
        for (i, r) in roots.iter().enumerate() {
            let (wn, zeta) = wn_zeta(r);
            t.rows.push(vec![
                Value::Number(*k),
                Value::Text((i + 1).to_string()),
                Value::Number(r.re),
                Value::Number(r.im),
                wn,
                zeta,
            ]);
        }
    }
    t
}

/// The loop, the open-loop poles and zeros, and the construction features.
pub fn locus_tables(rl: &RootLocus) -> Vec<DataTable> {
    let t = time_suffix(&rl.time_unit);
    let law = match rl.sign {
        crate::control::locus::Sign::Positive => "u = k y + r (Durham Fig. 12.3)",
        crate::control::locus::Sign::Negative => "u = -k y + r (negative feedback)",
    };
    let mut pz = DataTable::new(
        format!(
            "Root locus of {}/{} ({} model), {law}, k from {} to {}: {} gains",
            rl.output.name,
            rl.input.name,
            rl.model,
            crate::units::format_number(rl.gain_range.0),
            crate::units::format_number(rl.gain_range.1),
            rl.gains.len()
        ),
        &[
            "open loop",
            &format!("real_rad_{t}"),
            &format!("imag_rad_{t}"),
            &format!("wn_rad_{t}"),
            "zeta",
        ],
    );
    for (kind, roots) in [("pole", &rl.poles), ("zero", &rl.zeros)] {
        for r in roots {
            let (wn, zeta) = wn_zeta(r);
            pz.rows.push(vec![
                kind.into(),
                Value::Number(r.re),
                Value::Number(r.im),
                wn,
                zeta,
            ]);
        }
    }
    let mut features = DataTable::new(
        "Construction features (Evans' rules)",
        &[
            "feature",
            "gain",
            &format!("real_rad_{t}"),
            &format!("imag_rad_{t}"),
            "angles_deg",
        ],
    );
    let angles = |a: &[f64]| {
        a.iter()
            .map(|x| crate::units::format_number(*x))
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Some(a) = &rl.asymptotes {
        features.rows.push(vec![
            "asymptotes (centroid)".into(),
            Value::Empty,
            Value::Number(a.centroid),
            Value::Number(0.0),
            angles(&a.angles_deg).into(),
        ]);
    }
    for b in &rl.breakaways {
        features.rows.push(vec![
            crate::choice::Choice::name(b.kind).into(),
            Value::Number(b.gain),
            Value::Number(b.point.re),
            Value::Number(b.point.im),
            Value::Empty,
        ]);
    }
    for c in &rl.crossings {
        features.rows.push(vec![
            "jw-axis crossing".into(),
            Value::Number(c.gain),
            Value::Number(0.0),
            Value::Number(c.omega),
            Value::Empty,
        ]);
    }
    for (what, list) in [("departure", &rl.departures), ("arrival", &rl.arrivals)] {
        for a in list {
            features.rows.push(vec![
                what.into(),
                Value::Empty,
                Value::Number(a.at.re),
                Value::Number(a.at.im),
                angles(&a.angles_deg).into(),
            ]);
        }
    }
    vec![pz, features]
}

/// Columns of [`selection_table`]: `target, gain, branch, selected, mode, real_rad_s, …`.
pub fn selection_columns(time_unit: &str) -> Vec<String> {
    let t = time_suffix(time_unit);
    vec![
        "target".into(),
        "gain".into(),
        "branch".into(),
        "selected".into(),
        "mode".into(),
        format!("real_rad_{t}"),
        format!("imag_rad_{t}"),
        format!("wn_rad_{t}"),
        "zeta".into(),
    ]
}

/// Every closed-loop root at each selected gain; `selected` marks the root that meets the
/// target.
pub fn selection_table(rl: &RootLocus, selections: &[Selection]) -> DataTable {
    let mut t = DataTable {
        title: "Gains selected (every closed-loop root at the gain; * meets the target)"
            .to_string(),
        columns: selection_columns(&rl.time_unit),
        rows: Vec::new(),
    };
    for s in selections {
        for (i, r) in s.roots.iter().enumerate() {
            let (wn, zeta) = wn_zeta(r);
            t.rows.push(vec![
                s.target.as_str().into(),
                Value::Number(s.gain),
                Value::Text((i + 1).to_string()),
                if i == s.branch { "*" } else { "" }.into(),
                s.modes.get(i).map_or("", String::as_str).into(),
                Value::Number(r.re),
                Value::Number(r.im),
                wn,
                zeta,
            ]);
        }
    }
    t
}
