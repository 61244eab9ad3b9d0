//! Tables of trim results for the renderers in [`crate::report`]: one trim as a quantity /
//! value / unit table, the residuals, and a sweep as one flat table with stable,
//! unit-suffixed column names (docs/output.md, `phugoid trim`).

use super::{DataTable, Value};
use crate::dynamics::NonlinearModel;
use crate::effector::ControlKind;
use crate::units::{Dimension, UnitSystem};

use crate::trim::{Trim, TrimError};

/// (column name, value) pairs of a trim in the given units; angles in degrees.
pub fn quantities(t: &Trim, model: &NonlinearModel, units: UnitSystem) -> Vec<(String, f64)> {
    let len = units.symbol(Dimension::Length).replace('/', "_");
    let spd = units.symbol(Dimension::Speed).replace('/', "_");
    let force = units.symbol(Dimension::Force);
    let (power_unit, power) = match units {
        UnitSystem::Si => ("w", t.power_w),
        UnitSystem::Imperial => (
            "ft_lbf_s",
            t.power_w / (crate::units::FOOT * crate::units::POUND_FORCE),
        ),
    };
    let qbar_unit = match units {
        UnitSystem::Si => "pa",
        UnitSystem::Imperial => "lbf_ft2",
    };
    let qbar = match units {
        UnitSystem::Si => t.qbar_pa,
        UnitSystem::Imperial => {
            t.qbar_pa * crate::units::FOOT * crate::units::FOOT / crate::units::POUND_FORCE
        }
    };
    let x = &t.state;
    let mut q = vec![
        (
            format!("airspeed_{spd}"),
            units.value_from_si(t.airspeed_m_s, Dimension::Speed),
        ),
        ("mach".to_string(), t.mach),
        (
            format!("altitude_{len}"),
            units.value_from_si(t.altitude_m, Dimension::Length),
        ),
        ("alpha_deg".to_string(), t.alpha_rad.to_degrees()),
        ("beta_deg".to_string(), t.beta_rad.to_degrees()),
        ("gamma_deg".to_string(), t.gamma_rad.to_degrees()),
        ("phi_deg".to_string(), t.bank_rad.to_degrees()),
        ("theta_deg".to_string(), t.pitch_rad.to_degrees()),
        (
            "turn_rate_deg_s".to_string(),
            t.turn_rate_rad_s.to_degrees(),
        ),
        ("p_deg_s".to_string(), x[crate::dynamics::P].to_degrees()),
        ("q_deg_s".to_string(), x[crate::dynamics::Q].to_degrees()),
        ("r_deg_s".to_string(), x[crate::dynamics::R].to_degrees()),
    ];
    for (c, &u) in model.controls.iter().zip(&t.controls) {
        match c.kind {
            ControlKind::Angle => q.push((format!("{}_deg", c.name), u.to_degrees())),
            ControlKind::Fraction => q.push((c.name.clone(), u)),
            ControlKind::Force => q.push((
                format!("{}_{force}", c.name),
                units.value_from_si(u, Dimension::Force),
            )),
        }
    }
    for (k, (name, unit)) in model
        .state_labels()
        .iter()
        .enumerate()
        .skip(crate::dynamics::N_RIGID)
    {
        q.push((format!("{name}_{unit}"), x[k]));
    }
    q.extend([
        ("load_factor".to_string(), t.load_factor),
        ("cl".to_string(), t.cl),
        ("cd".to_string(), t.cd),
        ("lift_to_drag".to_string(), t.lift_to_drag),
        (
            format!("thrust_{force}"),
            units.value_from_si(t.thrust_n, Dimension::Force),
        ),
        (format!("power_{power_unit}"), power),
        (format!("qbar_{qbar_unit}"), qbar),
    ]);
    q
}

/// The names of [`quantities`] for a model, without a trim (the columns of a sweep are
/// known before its first row).
pub fn quantity_names(model: &NonlinearModel, units: UnitSystem) -> Vec<String> {
    let len = units.symbol(Dimension::Length).replace('/', "_");
    let spd = units.symbol(Dimension::Speed).replace('/', "_");
    let force = units.symbol(Dimension::Force);
    let (power_unit, qbar_unit) = match units {
        UnitSystem::Si => ("w", "pa"),
        UnitSystem::Imperial => ("ft_lbf_s", "lbf_ft2"),
    };
    let mut q: Vec<String> = vec![
        format!("airspeed_{spd}"),
        "mach".into(),
        format!("altitude_{len}"),
    ];
    q.extend(
        [
            "alpha_deg",
            "beta_deg",
            "gamma_deg",
            "phi_deg",
            "theta_deg",
            "turn_rate_deg_s",
            "p_deg_s",
            "q_deg_s",
            "r_deg_s",
        ]
        .map(String::from),
    );
    for c in &model.controls {
        q.push(match c.kind {
            ControlKind::Angle => format!("{}_deg", c.name),
            ControlKind::Fraction => c.name.clone(),
            ControlKind::Force => format!("{}_{force}", c.name),
        });
    }
    for (name, unit) in model.state_labels().iter().skip(crate::dynamics::N_RIGID) {
        q.push(format!("{name}_{unit}"));
    }
    q.extend(
        ["load_factor", "cl", "cd", "lift_to_drag"]
            .map(String::from)
            .into_iter()
            .chain([
                format!("thrust_{force}"),
                format!("power_{power_unit}"),
                format!("qbar_{qbar_unit}"),
            ]),
    );
    q
}

/// One trim as a table of quantity, value, unit.
pub fn trim_table(t: &Trim, model: &NonlinearModel, units: UnitSystem) -> DataTable {
    let mut table = DataTable::new(
        format!("Trim (free: {})", t.free.join(", ")),
        &["quantity", "value", "unit"],
    );
    for (name, v) in quantities(t, model, units) {
        let (q, unit) = split_unit(&name);
        table
            .rows
            .push(vec![q.into(), Value::Number(v), unit.into()]);
    }
    table
}

fn split_unit(name: &str) -> (String, String) {
    const UNITS: [(&str, &str); 14] = [
        ("_deg_s", "deg/s"),
        ("_deg", "deg"),
        ("_ft_lbf_s", "ft*lbf/s"),
        ("_lbf_ft2", "lbf/ft^2"),
        ("_ft_s", "ft/s"),
        ("_m_s", "m/s"),
        ("_ft", "ft"),
        ("_m", "m"),
        ("_lbf", "lbf"),
        ("_N", "N"),
        ("_w", "W"),
        ("_pa", "Pa"),
        ("_percent", "percent"),
        ("_1", "1"),
    ];
    for (suffix, unit) in UNITS {
        if let Some(q) = name.strip_suffix(suffix) {
            return (q.to_string(), unit.to_string());
        }
    }
    (name.to_string(), "1".to_string())
}

/// The residual of every equation at the trim.
pub fn residual_table(t: &Trim) -> DataTable {
    let mut table = DataTable::new("Residuals", &["equation", "residual", "unit"]);
    for r in &t.residuals {
        table.rows.push(vec![
            r.equation.as_str().into(),
            Value::Number(r.value),
            r.unit.as_str().into(),
        ]);
    }
    table
}

/// A sweep as one flat table: one row per flight condition, `status` `ok` or `failed`, the
/// quantities of [`quantities`], the largest residual and the iteration count.
pub fn sweep_table(
    results: &[Result<Trim, TrimError>],
    model: &NonlinearModel,
    units: UnitSystem,
) -> DataTable {
    let columns: Vec<String> = results
        .iter()
        .find_map(|r| r.as_ref().ok())
        .map(|t| {
            quantities(t, model, units)
                .into_iter()
                .map(|(n, _)| n)
                .collect()
        })
        .unwrap_or_default();
    let mut names = vec!["status".to_string()];
    names.extend(columns.iter().cloned());
    names.extend([
        "max_residual".to_string(),
        "iterations".to_string(),
        "message".to_string(),
    ]);
    let mut table = DataTable {
        title: "Trims".to_string(),
        columns: names,
        rows: Vec::new(),
    };
    for r in results {
        let mut row: Vec<Value> = Vec::new();
        match r {
            Ok(t) => {
                row.push("ok".into());
                row.extend(
                    quantities(t, model, units)
                        .into_iter()
                        .map(|(_, v)| Value::Number(v)),
                );
                let worst = t.residuals.iter().fold(0.0f64, |m, r| m.max(r.value.abs()));
                row.push(Value::Number(worst));
                row.push(Value::Number(t.iterations as f64));
                row.push(Value::Empty);
            }
            Err(e) => {
                row.push("failed".into());
                row.extend(columns.iter().map(|_| Value::Empty));
                row.push(Value::Empty);
                row.push(Value::Empty);
                row.push(e.to_string().replace('\n', " ").into());
            }
        }
        table.rows.push(row);
    }
    table
}
