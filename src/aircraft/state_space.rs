//! Loading `[state_space.NAME]` models: named, unit-labelled states, inputs and (optionally)
//! outputs, and the A, B, C and D matrices, checked for shape and finiteness.

use nalgebra::DMatrix;

use crate::state_space::{OutputRow, Signal, StateSpace};

use super::context::{Checked, Context};
use super::schema;
use super::*;

impl Context<'_> {
    pub(super) fn state_space_models(
        &self,
        models: std::collections::BTreeMap<String, schema::StateSpaceSchema>,
    ) -> Checked<Vec<StateSpace>> {
        let mut out = Vec::new();
        // Keep the file's order of tables (BTreeMap sorts; the document knows the order).
        let mut names: Vec<(usize, String)> = models
            .keys()
            .map(|k| {
                let pos = key_span_of(self.doc.get_ref(), &["state_space", k])
                    .map_or(usize::MAX, |s| s.start);
                (pos, k.clone())
            })
            .collect();
        names.sort();
        let mut models = models;
        for (_, name) in names {
            let Some(m) = models.remove(&name) else {
                continue;
            };
            let at = |key: &'static str| -> [&str; 3] { ["state_space", name.as_str(), key] };
            let n = m.states.len();
            if n == 0 {
                return Err(self.error_at(&at("states"), "a model needs at least one state"));
            }
            if m.state_units.len() != n {
                return Err(self.error_at(
                    &at("state_units"),
                    format!("{} state units given for {n} states", m.state_units.len()),
                ));
            }
            let nu = m.inputs.len();
            if m.input_units.len() != nu {
                return Err(self.error_at(
                    &at("input_units"),
                    format!("{} input units given for {nu} inputs", m.input_units.len()),
                ));
            }
            for (key, names, unit_key, unit_list) in [
                ("states", &m.states, "state_units", &m.state_units),
                ("inputs", &m.inputs, "input_units", &m.input_units),
            ] {
                for (k, n1) in names.iter().enumerate() {
                    if names[..k].contains(n1) {
                        return Err(self.error_at(
                            &at(key),
                            format!("`{n1}` is named twice in {key}: signal names must differ"),
                        ));
                    }
                }
                self.check_units(&at(unit_key), unit_key, unit_list)?;
            }
            if let Some(t) = &m.time_unit
                && t != "s"
                && t != "t_hat"
            {
                return Err(self.error_at(
                    &at("time_unit"),
                    format!("time_unit `{t}`: use `s` (dimensional) or `t_hat` (t/(c̄/2V))"),
                ));
            }
            let a = self.matrix(
                &at("A"),
                &m.a,
                n,
                n,
                "A must be square, n × n with n = number of states",
            )?;
            let b = self.matrix(&at("B"), &m.b, n, nu, "B must be n × m (states × inputs)")?;
            let outputs = self.outputs(&name, &m, n, nu)?;
            out.push(StateSpace {
                name: name.clone(),
                states: m
                    .states
                    .iter()
                    .zip(&m.state_units)
                    .map(|(s, u)| Signal::new(s, u))
                    .collect(),
                inputs: m
                    .inputs
                    .iter()
                    .zip(&m.input_units)
                    .map(|(s, u)| Signal::new(s, u))
                    .collect(),
                a,
                b,
                time_unit: m.time_unit.unwrap_or_else(|| "s".to_string()),
                outputs,
            });
        }
        Ok(out)
    }

    /// The named outputs y = C x + D u of a model: `outputs`, `output_units`, `C` (p × n)
    /// and `D` (p × m, zeros when absent), all or none.
    fn outputs(
        &self,
        name: &str,
        m: &schema::StateSpaceSchema,
        n: usize,
        nu: usize,
    ) -> Checked<Vec<OutputRow>> {
        let at = |key: &'static str| -> [&str; 3] { ["state_space", name, key] };
        let (names, c) = match (&m.outputs, &m.c) {
            (None, None) => {
                for (key, given) in [
                    ("output_units", m.output_units.is_some()),
                    ("D", m.d.is_some()),
                ] {
                    if given {
                        return Err(
                            self.error_at(&at(key), format!("`{key}` needs `outputs` and `C`"))
                        );
                    }
                }
                return Ok(Vec::new());
            }
            (Some(_), None) => {
                return Err(self.error_at(
                    &at("outputs"),
                    "`outputs` needs `C`, the p × n output matrix",
                ));
            }
            (None, Some(_)) => {
                return Err(self.error_at(&at("C"), "`C` needs `outputs`, one name per row"));
            }
            (Some(o), Some(c)) => (o, c),
        };
        let p = names.len();
        let units = m.output_units.clone().unwrap_or_default();
        if units.len() != p {
            return Err(self.error_at(
                &at("output_units"),
                format!("{} output units given for {p} outputs", units.len()),
            ));
        }
        for (k, o) in names.iter().enumerate() {
            if names[..k].contains(o) || m.states.contains(o) || m.inputs.contains(o) {
                return Err(self.error_at(
                    &at("outputs"),
                    format!("output `{o}` is named twice (outputs, states and inputs must differ)"),
                ));
            }
        }
        self.check_units(&at("output_units"), "output_units", &units)?;
        let c = self.matrix(&at("C"), c, p, n, "C must be p × n (outputs × states)")?;
        let d = match &m.d {
            Some(d) => self.matrix(&at("D"), d, p, nu, "D must be p × m (outputs × inputs)")?,
            None => DMatrix::zeros(p, nu),
        };
        Ok((0..p)
            .map(|i| OutputRow {
                signal: Signal::new(&names[i], &units[i]),
                c: c.row(i).iter().copied().collect(),
                d: d.row(i).iter().copied().collect(),
            })
            .collect())
    }

    /// Every unit label of `units` (the list at `path`, key `unit_key`) is one the grammar
    /// knows.
    fn check_units(&self, path: &[&str], unit_key: &str, units: &[String]) -> Checked<()> {
        for u in units {
            if let Err(suggestion) = crate::units::check_unit_label(u) {
                let mut e = format!(
                    "unknown unit `{u}` in {unit_key} (units: m, ft, m/s, ft/s, kt, rad, \
                     deg, rad/s, deg/s, s, g, 1 for a pure number)"
                );
                if let Some(s) = suggestion {
                    e.push_str(&format!("; did you mean `{s}`?"));
                }
                return Err(self.error_at(path, e));
            }
        }
        Ok(())
    }

    pub(super) fn matrix(
        &self,
        path: &[&str],
        rows: &[Vec<f64>],
        n_rows: usize,
        n_cols: usize,
        rule: &str,
    ) -> Checked<DMatrix<f64>> {
        let name = path.last().copied().unwrap_or("matrix");
        if rows.len() != n_rows {
            return Err(self.error_at(
                path,
                format!("{name} has {} rows, expected {n_rows}: {rule}", rows.len()),
            ));
        }
        for (i, row) in rows.iter().enumerate() {
            if row.len() != n_cols {
                return Err(self.error_at(
                    path,
                    format!(
                        "{name} row {} has {} entries, expected {n_cols}: {rule}",
                        i + 1,
                        row.len()
                    ),
                ));
            }
            if let Some(j) = row.iter().position(|x| !x.is_finite()) {
                return Err(self.error_at(
                    path,
                    format!("{name}[{}][{}] is not a finite number", i + 1, j + 1),
                ));
            }
        }
        Ok(DMatrix::from_fn(n_rows, n_cols, |i, j| rows[i][j]))
    }
}
