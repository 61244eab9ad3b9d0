//! Tables of the modal analysis ([`crate::modes`]): modes, eigenvectors, sensitivity,
//! approximations, responses and warnings.

use super::{DataTable, Value, time_suffix};
use crate::modes::*;

fn opt(x: Option<f64>) -> Value {
    x.map_or(Value::Empty, Value::Number)
}

/// Column names of [`modes_table`] for a time unit (`s` gives `wn_rad_s`, `t_half_s`, …).
pub fn modes_columns(time_unit: &str) -> Vec<String> {
    let t = time_suffix(time_unit);
    vec![
        "model".to_string(),
        "mode".to_string(),
        "name".to_string(),
        format!("sigma_1_{t}"),
        format!("omega_d_rad_{t}"),
        format!("wn_rad_{t}"),
        "zeta".to_string(),
        format!("period_{t}"),
        format!("t_half_{t}"),
        format!("t_double_{t}"),
        "cycles_half".to_string(),
        "cycles_double".to_string(),
        format!("tau_{t}"),
        "stability".to_string(),
        "participation".to_string(),
    ]
}

/// One row per mode: eigenvalue, metrics, stability and the participation evidence.
pub fn modes_table(a: &ModalAnalysis) -> DataTable {
    let mut t = DataTable {
        title: format!("Modes of the {} model (Durham Tables 10.1, 10.3)", a.model),
        columns: modes_columns(&a.time_unit),
        rows: Vec::new(),
    };
    for m in &a.modes {
        let x = &m.metrics;
        t.rows.push(vec![
            a.model.as_str().into(),
            Value::Text(m.number.to_string()),
            m.name().into(),
            Value::Number(x.sigma),
            Value::Number(x.omega_d),
            opt(x.wn),
            opt(x.zeta),
            opt(x.period),
            opt(x.t_half),
            opt(x.t_double),
            opt(x.cycles_half),
            opt(x.cycles_double),
            opt(x.tau),
            x.stability.label().into(),
            participation_text(m, &a.states).into(),
        ]);
    }
    t
}

/// Column names of [`eigenvector_table`].
pub const EIGENVECTOR_COLUMNS: [&str; 10] = [
    "model",
    "mode",
    "name",
    "state",
    "unit",
    "scaled",
    "re",
    "im",
    "magnitude",
    "phase_deg",
];

/// Eigenvectors (root with Im ≥ 0 of each mode), normalized to a largest entry of 1, in
/// rectangular and polar form; one row per mode and state. With `scaling`, states are
/// scaled as in §10.1.3 (û = u/V, q̂ = q c̄/2V, …) before normalizing.
pub fn eigenvector_table(a: &ModalAnalysis, scaling: Option<&Scaling>) -> DataTable {
    let mut t = DataTable::new(
        format!(
            "Eigenvectors of the {} model, largest entry 1{}",
            a.model,
            if scaling.is_some() {
                " (states scaled: u/V, q c/2V, p b/2V, r b/2V)"
            } else {
                ""
            }
        ),
        &EIGENVECTOR_COLUMNS,
    );
    for m in &a.modes {
        let v = eigenvector(a, m.roots[0], scaling);
        for (s, c) in a.states.iter().zip(v) {
            let z = c.complex();
            let scaled = scaling.is_some_and(|sc| sc.factor(s) != 1.0);
            t.rows.push(vec![
                a.model.as_str().into(),
                Value::Text(m.number.to_string()),
                m.name().into(),
                s.name.as_str().into(),
                if scaled {
                    "1".into()
                } else {
                    s.unit.as_str().into()
                },
                if scaled { "yes" } else { "no" }.into(),
                Value::Number(z.re),
                Value::Number(z.im),
                Value::Number(z.norm()),
                Value::Number(if z.norm() == 0.0 {
                    0.0
                } else {
                    z.arg().to_degrees()
                }),
            ]);
        }
    }
    t
}

/// Column names of [`approximation_eigenvector_table`].
pub const APPROXIMATION_EIGENVECTOR_COLUMNS: [&str; 15] = [
    "model",
    "mode",
    "name",
    "method",
    "state",
    "unit",
    "scaled",
    "approx_re",
    "approx_im",
    "approx_magnitude",
    "approx_phase_deg",
    "exact_re",
    "exact_im",
    "exact_magnitude",
    "exact_phase_deg",
];

/// Rectangular and polar parts of an eigenvector entry (phase 0 for a zero entry).
fn polar(r: &Root) -> [Value; 4] {
    let z = r.complex();
    let phase = if z.norm() == 0.0 {
        0.0
    } else {
        z.arg().to_degrees()
    };
    [z.re, z.im, z.norm(), phase].map(Value::Number)
}

/// The approximations' eigenvectors beside the exact ones on the same states, each with
/// its largest entry on those states 1 (Durham problem 10.5); one row per approximation and
/// state.
pub fn approximation_eigenvector_table(
    a: &ModalAnalysis,
    vectors: &[ApproximateEigenvector],
) -> DataTable {
    let mut t = DataTable::new(
        format!(
            "Eigenvectors of the approximations of the {} model beside the exact ones \
             (largest entry on the approximation's states 1)",
            a.model
        ),
        &APPROXIMATION_EIGENVECTOR_COLUMNS,
    );
    for v in vectors {
        for k in 0..v.states.len() {
            let mut row: Vec<Value> = vec![
                a.model.as_str().into(),
                Value::Text(v.mode.to_string()),
                v.kind.label().into(),
                v.method.as_str().into(),
                v.states[k].as_str().into(),
                v.units[k].as_str().into(),
                if v.scaled[k] { "yes" } else { "no" }.into(),
            ];
            row.extend(polar(&v.approximate[k]));
            row.extend(polar(&v.exact[k]));
            t.rows.push(row);
        }
    }
    t
}

/// The sensitivity matrix of eq. 9.13 (rows normalized), one row per state and one column
/// per eigenvalue (`lambda_1`, `lambda_2`, …; the title names the mode of each). Empty rows
/// for a defective model.
pub fn sensitivity_table(a: &ModalAnalysis) -> DataTable {
    let n = a.eigenvalues.len();
    let mut columns = vec!["model".to_string(), "state".to_string()];
    columns.extend((1..=n).map(|i| format!("lambda_{i}")));
    let names: Vec<String> = a
        .modes
        .iter()
        .map(|m| {
            let roots: Vec<String> = m.roots.iter().map(|r| (r + 1).to_string()).collect();
            format!("lambda_{} {}", roots.join(","), m.name())
        })
        .collect();
    let mut t = DataTable {
        title: format!(
            "Modal sensitivity of the {} model (Durham eq. 9.13, rows normalized): {}",
            a.model,
            names.join("; ")
        ),
        columns,
        rows: Vec::new(),
    };
    if let Some(s) = &a.sensitivity {
        for (st, row) in a.states.iter().zip(s) {
            let mut r = vec![a.model.as_str().into(), st.name.as_str().into()];
            r.extend(row.iter().map(|&x| Value::Number(x)));
            t.rows.push(r);
        }
    }
    t
}

/// Column names of [`approximation_table`] for a time unit.
pub fn approximation_columns(time_unit: &str) -> Vec<String> {
    let t = time_suffix(time_unit);
    vec![
        "model".to_string(),
        "mode".to_string(),
        "name".to_string(),
        "method".to_string(),
        "states".to_string(),
        format!("approx_sigma_1_{t}"),
        format!("approx_omega_d_rad_{t}"),
        format!("exact_sigma_1_{t}"),
        format!("exact_omega_d_rad_{t}"),
        format!("approx_wn_rad_{t}"),
        "approx_zeta".to_string(),
        "error_pct".to_string(),
    ]
}

/// Approximations beside the exact roots, with the relative error of the root in percent.
pub fn approximation_table(a: &ModalAnalysis, approximations: &[Approximation]) -> DataTable {
    let mut t = DataTable {
        title: format!(
            "Mode approximations of the {} model (Durham §9.4.2, eqs. 10.1-10.6)",
            a.model
        ),
        columns: approximation_columns(&a.time_unit),
        rows: Vec::new(),
    };
    for ap in approximations {
        let m = metrics(ap.root.complex(), 0.0);
        t.rows.push(vec![
            a.model.as_str().into(),
            if ap.mode > 0 {
                Value::Text(ap.mode.to_string())
            } else {
                Value::Empty
            },
            ap.kind.label().into(),
            ap.method.as_str().into(),
            ap.states.join(" ").into(),
            Value::Number(ap.root.re),
            Value::Number(ap.root.im),
            opt(ap.exact.map(|e| e.re)),
            opt(ap.exact.map(|e| e.im)),
            opt(m.wn),
            opt(m.zeta),
            opt(ap.error.map(|e| 100.0 * e)),
        ]);
    }
    t
}

/// Warnings as a table (`model`, `kind`, `message`).
pub fn warnings_table(model: &str, warnings: &[Warning]) -> DataTable {
    let mut t = DataTable::new(format!("Warnings ({model})"), &["model", "kind", "message"]);
    for w in warnings {
        let kind = serde_json::to_value(w.kind)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        t.rows
            .push(vec![model.into(), kind.into(), w.message.as_str().into()]);
    }
    t
}

/// The real modal form for a terminal: M (rows: states), M⁻¹AM and M⁻¹B (rows: modal
/// coordinates), titled with the model name.
pub fn modal_form_tables(
    ss: &crate::state_space::StateSpace,
    form: &crate::modes::ModalForm,
) -> Vec<DataTable> {
    let table = |title: String, corner: &str, rows: &[String], cols: &[String], m: &[Vec<f64>]| {
        let mut columns = vec![corner.to_string()];
        columns.extend(cols.iter().cloned());
        let mut t = DataTable {
            title,
            columns,
            rows: Vec::new(),
        };
        for (name, r) in rows.iter().zip(m) {
            let mut row: Vec<Value> = vec![name.as_str().into()];
            row.extend(r.iter().map(|&x| Value::Number(x)));
            t.rows.push(row);
        }
        t
    };
    let states: Vec<String> = ss.states.iter().map(|s| s.label()).collect();
    let inputs: Vec<String> = ss.inputs.iter().map(|s| s.label()).collect();
    vec![
        table(
            format!("Modal matrix M, x = M z ({} model)", ss.name),
            "state",
            &states,
            &form.coordinates,
            &form.m,
        ),
        table(
            format!(
                "M^-1 A M, real block form ({} model; off-block residual {:.1e})",
                ss.name, form.off_block_residual
            ),
            "d/dt",
            &form.coordinates,
            &form.coordinates,
            &form.lambda,
        ),
        table(
            format!(
                "M^-1 B: each input's drive of each mode ({} model)",
                ss.name
            ),
            "d/dt",
            &form.coordinates,
            &inputs,
            &form.m_inv_b,
        ),
    ]
}

/// Column names of [`modal_form_csv`] (docs/output.md).
pub const MODAL_FORM_CSV_COLUMNS: [&str; 5] = ["model", "matrix", "row", "column", "value"];

/// The real modal form as one long table: one row per entry of M, M^-1 A M and M^-1 B.
pub fn modal_form_csv(
    ss: &crate::state_space::StateSpace,
    form: &crate::modes::ModalForm,
) -> DataTable {
    let mut t = DataTable::new("", &MODAL_FORM_CSV_COLUMNS);
    let states: Vec<String> = ss.states.iter().map(|s| s.name.clone()).collect();
    let inputs: Vec<String> = ss.inputs.iter().map(|s| s.name.clone()).collect();
    let coords: Vec<String> = form
        .coordinates
        .iter()
        .map(|c| c.replace(' ', "_"))
        .collect();
    for (matrix, rows, cols, m) in [
        ("M", &states, &coords, &form.m),
        ("M_inv_A_M", &coords, &coords, &form.lambda),
        ("M_inv_B", &coords, &inputs, &form.m_inv_b),
    ] {
        for (r, row) in rows.iter().zip(m) {
            for (c, &x) in cols.iter().zip(row) {
                t.rows.push(vec![
                    ss.name.as_str().into(),
                    matrix.into(),
                    r.as_str().into(),
                    c.as_str().into(),
                    Value::Number(x),
                ]);
            }
        }
    }
    t
}
