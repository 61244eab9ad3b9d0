//! `phugoid inertia FILE`: the inertia tensor in body, stability, principal and any other
//! axes given by 3-2-1 Euler angles (Durham §5.4, problems 5.8–5.9).

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use super::{Failure, choice};
use phugoid::aircraft::{Aircraft, Axes, Model};
use phugoid::dynamics::inertia::{Inertia, InertiaAxes, principal_axes};
use phugoid::kinematics::{Dcm, Euler321};
use phugoid::report::{self, DataTable, Format, Value};
use phugoid::units::{Dimension, Quantity, UnitSystem};

#[derive(Args)]
pub struct InertiaArgs {
    /// Aircraft definition (TOML) with mass properties.
    pub file: PathBuf,
    /// Only these axes [default: body, stability (derivative models) and principal].
    #[arg(long, value_parser = choice::<InertiaAxes>(), ignore_case = true)]
    pub axes: Option<InertiaAxes>,
    /// Also the tensor in the axes reached from --axes (default body) by these 3-2-1 Euler
    /// angles ROLL,PITCH,YAW (θ_x, θ_y, θ_z: first θ_z about z, then θ_y, then θ_x; bare
    /// numbers in degrees), e.g. --euler 0,5deg,0.
    #[arg(long, value_name = "ROLL,PITCH,YAW", allow_hyphen_values = true)]
    pub euler: Option<String>,
    /// Output units; default: the file's unit system.
    #[arg(long, value_parser = choice::<UnitSystem>(), ignore_case = true)]
    pub units: Option<UnitSystem>,
    /// Output format.
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
}

/// One axis system: its name, T from the file's axes, and the inertia in it (SI).
struct Row {
    axes: String,
    from_file: Dcm,
    inertia: Inertia,
}

/// The inertia as given in the file, the file's axes, and T_{S,B} when α_Ref is known.
fn file_inertia(aircraft: &Aircraft) -> Result<(Inertia, Axes, Option<Dcm>), Failure> {
    if let Model::Derivatives(ac) = &aircraft.model {
        let m = &ac.mass;
        let stability = Inertia {
            ixx: m.ixx_kg_m2,
            iyy: m.iyy_kg_m2,
            izz: m.izz_kg_m2,
            ixy: m.ixy_kg_m2,
            ixz: m.ixz_kg_m2,
            iyz: m.iyz_kg_m2,
        };
        // Stability x is α_Ref below body x: T_{S,B} = T_y(−α_Ref).
        let t_sb = Dcm::rot_y(-ac.reference.alpha_body_rad);
        return Ok(match ac.declared_axes {
            Axes::Stability => (stability, Axes::Stability, Some(t_sb)),
            Axes::Body => (stability.in_axes(&t_sb.transpose()), Axes::Body, Some(t_sb)),
        });
    }
    if let Some(nl) = &aircraft.nonlinear {
        let b = &nl.body;
        let i = Inertia {
            ixx: b.ixx_kg_m2,
            iyy: b.iyy_kg_m2,
            izz: b.izz_kg_m2,
            ixy: 0.0,
            ixz: b.ixz_kg_m2,
            iyz: 0.0,
        };
        return Ok((i, Axes::Body, None));
    }
    if let Some(rb) = &aircraft.rigid_body {
        let i = Inertia::from_tensor(&rb.vehicle.mass.inertia_kg_m2);
        return Ok((i, Axes::Body, None));
    }
    Err(Failure::input(
        "the file gives no mass properties (a state-space model): nothing to transform",
    ))
}

fn parse_euler(text: &str) -> Result<Euler321, Failure> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(Failure::input(format!(
            "--euler {text}: give three angles ROLL,PITCH,YAW, e.g. 0,5deg,0"
        )));
    }
    let mut a = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        a[k] = Quantity::parse(p)
            .and_then(|q| q.to_si(Dimension::Angle, UnitSystem::Si))
            .map_err(|e| Failure::input(format!("--euler {text}: {e}")))?;
    }
    Ok(Euler321::new(a[0], a[1], a[2]))
}

fn rows(args: &InertiaArgs, aircraft: &Aircraft) -> Result<(Vec<Row>, Axes), Failure> {
    let (given, file_axes, t_sb) = file_inertia(aircraft)?;
    let to = |t: Dcm, name: &str| Row {
        axes: name.to_string(),
        inertia: given.in_axes(&t),
        from_file: t,
    };
    let ident = Dcm::identity();
    // T from the file's axes to body and to stability axes.
    let (t_body, t_stab) = match (file_axes, t_sb) {
        (Axes::Stability, Some(t)) => (Some(t.transpose()), Some(ident)),
        (_, Some(t)) => (Some(ident), Some(t)),
        (_, None) => (Some(ident), None),
    };
    let principal = principal_axes(&given).to_principal;
    let mut out = Vec::new();
    let wanted = |a: InertiaAxes| args.axes.is_none_or(|w| w == a);
    if wanted(InertiaAxes::Body) {
        out.extend(t_body.map(|t| to(t, "body")));
    }
    if wanted(InertiaAxes::Stability) {
        match t_stab {
            Some(t) => out.push(to(t, "stability")),
            None if args.axes.is_some() => {
                return Err(Failure::input(
                    "stability axes need the reference angle of attack: only derivative models \
                     have one",
                ));
            }
            None => {}
        }
    }
    if wanted(InertiaAxes::Principal) {
        out.push(to(principal, "principal"));
    }
    if let Some(text) = &args.euler {
        let e = parse_euler(text)?;
        let base = match args.axes.unwrap_or(InertiaAxes::Body) {
            InertiaAxes::Body => t_body.unwrap_or(ident),
            InertiaAxes::Stability => t_stab.unwrap_or(ident),
            InertiaAxes::Principal => principal,
        };
        let t = Dcm(e.to_dcm().0 * base.0);
        out.push(to(t, "euler"));
    }
    Ok((out, file_axes))
}

const ANGLES: [&str; 3] = ["roll_deg", "pitch_deg", "yaw_deg"];

fn table(rows: &[Row], file_axes: Axes, units: UnitSystem) -> DataTable {
    let u = units.symbol(Dimension::Inertia);
    let suffix = u.replace("^2", "2").replace('*', "_");
    let mut cols: Vec<String> = vec!["axes".into()];
    cols.extend(ANGLES.iter().map(|s| s.to_string()));
    for k in ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"] {
        cols.push(format!("{k}_{suffix}"));
    }
    let mut t = DataTable {
        title: format!(
            "Inertia tensor (products +∫xy dm, entering the tensor with −; angles: 3-2-1 Euler \
             angles from the file's {} axes)",
            format!("{file_axes:?}").to_lowercase()
        ),
        columns: cols,
        rows: Vec::new(),
    };
    let f = 1.0 / units.to_si(Dimension::Inertia);
    for r in rows {
        let e = Euler321::from_dcm(&r.from_file);
        let i = &r.inertia;
        let mut row: Vec<Value> = vec![r.axes.as_str().into()];
        row.extend([e.x, e.y, e.z].map(|a| Value::Number(clean(a.to_degrees()))));
        row.extend([i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz].map(|v| Value::Number(clean(v * f))));
        t.rows.push(row);
    }
    t
}

/// Round-off below 1e-9 of the largest moment shows as 0 (a product that vanishes exactly).
fn clean(x: f64) -> f64 {
    if x.abs() < 1e-9 { 0.0 } else { x }
}

#[derive(Serialize)]
struct AxesJson {
    axes: String,
    /// 3-2-1 Euler angles from the file's axes, degrees.
    roll_deg: f64,
    pitch_deg: f64,
    yaw_deg: f64,
    /// T from the file's axes (rows: these axes in the file's components).
    dcm_from_file: [[f64; 3]; 3],
    /// The tensor, row-major, output units.
    tensor: [[f64; 3]; 3],
    ixx: f64,
    iyy: f64,
    izz: f64,
    ixy: f64,
    ixz: f64,
    iyz: f64,
}

#[derive(Serialize)]
struct InertiaJson<'a> {
    aircraft: &'a str,
    file_axes: Axes,
    units: UnitSystem,
    unit: &'a str,
    axes: Vec<AxesJson>,
}

pub fn run(args: &InertiaArgs) -> Result<String, Failure> {
    let aircraft = super::load_aircraft(&args.file, &[])?;
    let units = args.units.unwrap_or(aircraft.units);
    let (rows, file_axes) = rows(args, &aircraft)?;
    match args.format {
        Format::Table => Ok(format!(
            "{}\n\n{}",
            aircraft.name,
            report::render_tables(&[table(&rows, file_axes, units)])
        )),
        Format::Csv => {
            report::render_csv(&table(&rows, file_axes, units)).map_err(Failure::analysis)
        }
        Format::Json => {
            let f = 1.0 / units.to_si(Dimension::Inertia);
            let axes = rows
                .iter()
                .map(|r| {
                    let e = Euler321::from_dcm(&r.from_file);
                    let i = &r.inertia;
                    let m = |x: &nalgebra::Matrix3<f64>, s: f64| {
                        [0, 1, 2].map(|a| [0, 1, 2].map(|b| x[(a, b)] * s))
                    };
                    AxesJson {
                        axes: r.axes.clone(),
                        roll_deg: e.x.to_degrees(),
                        pitch_deg: e.y.to_degrees(),
                        yaw_deg: e.z.to_degrees(),
                        dcm_from_file: m(&r.from_file.0, 1.0),
                        tensor: m(&i.tensor(), f),
                        ixx: i.ixx * f,
                        iyy: i.iyy * f,
                        izz: i.izz * f,
                        ixy: i.ixy * f,
                        ixz: i.ixz * f,
                        iyz: i.iyz * f,
                    }
                })
                .collect();
            report::render_json(&InertiaJson {
                aircraft: &aircraft.name,
                file_axes,
                units,
                unit: units.symbol(Dimension::Inertia),
                axes,
            })
            .map_err(Failure::analysis)
        }
    }
}
