//! `phugoid rotate`: one rotation (or a composition) as 3-2-1 Euler angles, direction-cosine
//! matrix, Euler parameters and eigenaxis–angle, and the rate relations, with the conventions
//! of `phugoid::kinematics` (Durham ch. 3–4, app. C: frame to frame, passive).

use clap::Args;
use serde::Serialize;

use super::{Failure, choice};
use phugoid::kinematics::{
    AxisAngle, Dcm, Euler321, EulerParameters, Vec3, body_rates_from_euler_rates,
    euler_rates_from_body_rates,
};
use phugoid::report::{self, DataTable, Format, Value};
use phugoid::units::{Dimension, Quantity, UnitSystem};

#[derive(Args)]
pub struct RotateArgs {
    /// A rotation T_{2,1} from F1 to F2, as euler:ROLL,PITCH,YAW (3-2-1: yaw about z1 first;
    /// bare numbers in degrees), dcm:T11,T12,...,T33 (rows of T_{2,1}), quaternion:Q0,Q1,Q2,Q3
    /// (Euler parameters, normalized) or axis-angle:EX,EY,EZ,ANGLE. Repeat to compose: the
    /// second is T_{3,2}, and the result is T_{3,1} = T_{3,2} T_{2,1}.
    #[arg(
        long,
        value_name = "KIND:VALUES",
        required = true,
        allow_hyphen_values = true
    )]
    pub rotation: Vec<String>,
    /// Body rates p,q,r = {ω_21}_2 (bare numbers in deg/s): gives the Euler-angle rates
    /// (eq. 4.6) and the Euler-parameter rates (§4.4) at the resulting attitude.
    #[arg(
        long,
        value_name = "P,Q,R",
        allow_hyphen_values = true,
        conflicts_with = "euler_rates"
    )]
    pub body_rates: Option<String>,
    /// Euler-angle rates ROLL_DOT,PITCH_DOT,YAW_DOT (deg/s when bare): gives the body rates
    /// (eq. 4.5) and the Euler-parameter rates.
    #[arg(
        long,
        value_name = "PHI_DOT,THETA_DOT,PSI_DOT",
        allow_hyphen_values = true
    )]
    pub euler_rates: Option<String>,
    /// Output format.
    #[arg(long, value_parser = choice::<Format>(), ignore_case = true, default_value = "table")]
    pub format: Format,
}

fn numbers(what: &str, text: &str, n: usize, dim: Dimension) -> Result<Vec<f64>, Failure> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != n {
        return Err(Failure::input(format!(
            "{what} `{text}`: give {n} comma-separated values"
        )));
    }
    parts
        .iter()
        .map(|p| {
            Quantity::parse(p)
                .and_then(|q| q.to_si(dim, UnitSystem::Si))
                .map_err(|e| Failure::input(format!("{what} `{text}`: {e}")))
        })
        .collect()
}

/// One `--rotation KIND:VALUES` as T_{2,1}.
fn parse_rotation(spec: &str) -> Result<Dcm, Failure> {
    let (kind, values) = spec.split_once(':').ok_or_else(|| {
        Failure::input(format!(
            "--rotation {spec}: write KIND:VALUES with KIND euler, dcm, quaternion or axis-angle"
        ))
    })?;
    let what = format!("--rotation {kind}");
    let bad = |e: phugoid::kinematics::KinematicsError| Failure::input(format!("{what}: {e}"));
    match kind.trim() {
        "euler" => {
            let a = numbers(&what, values, 3, Dimension::Angle)?;
            Ok(Euler321::new(a[0], a[1], a[2]).to_dcm())
        }
        "dcm" => {
            let t = numbers(&what, values, 9, Dimension::Dimensionless)?;
            let rows = [[t[0], t[1], t[2]], [t[3], t[4], t[5]], [t[6], t[7], t[8]]];
            // Printed matrices carry a few digits: accept 1e-4 and orthonormalize.
            let t = Dcm::from_rows(rows, 1e-4).map_err(bad)?;
            t.orthonormalized().map_err(bad)
        }
        "quaternion" => {
            let q = numbers(&what, values, 4, Dimension::Dimensionless)?;
            let q = EulerParameters::new(q[0], q[1], q[2], q[3])
                .normalized()
                .map_err(bad)?;
            Ok(q.to_dcm())
        }
        "axis-angle" => {
            let parts: Vec<&str> = values.split(',').collect();
            if parts.len() != 4 {
                return Err(Failure::input(format!(
                    "{what} `{values}`: give EX,EY,EZ,ANGLE"
                )));
            }
            let e = numbers(&what, &parts[..3].join(","), 3, Dimension::Dimensionless)?;
            let angle = numbers(&what, parts[3], 1, Dimension::Angle)?[0];
            let r = AxisAngle::new(Vec3::new(e[0], e[1], e[2]), angle).map_err(bad)?;
            Ok(r.to_dcm())
        }
        other => Err(Failure::input(format!(
            "--rotation {spec}: unknown kind `{other}` (euler, dcm, quaternion, axis-angle)"
        ))),
    }
}

/// Rates at the attitude: (body rates, Euler-angle rates, Euler-parameter rates), SI.
type Rates = (Vec3, Option<Vec3>, [f64; 4]);

fn rates(args: &RotateArgs, e: &Euler321, q: &EulerParameters) -> Result<Option<Rates>, Failure> {
    let omega = if let Some(text) = &args.body_rates {
        numbers("--body-rates", text, 3, Dimension::AngularRate)
            .map(|w| Vec3::new(w[0], w[1], w[2]))?
    } else if let Some(text) = &args.euler_rates {
        let r = numbers("--euler-rates", text, 3, Dimension::AngularRate)?;
        body_rates_from_euler_rates(e, &Vec3::new(r[0], r[1], r[2]))
    } else {
        return Ok(None);
    };
    let euler_rates = match euler_rates_from_body_rates(e, &omega) {
        Ok(r) => Some(r),
        Err(err) => {
            eprintln!("warning: {err}");
            None
        }
    };
    Ok(Some((omega, euler_rates, q.rates(&omega))))
}

#[derive(Serialize)]
struct RotateJson {
    /// 3-2-1 Euler angles (deg): roll θ_x, pitch θ_y, yaw θ_z.
    euler_deg: [f64; 3],
    gimbal_lock: bool,
    /// T_{2,1}, row-major.
    dcm: [[f64; 3]; 3],
    /// (q0, q1, q2, q3), q0 ≥ 0.
    quaternion: [f64; 4],
    axis: [f64; 3],
    angle_deg: f64,
    body_rates_deg_s: Option<[f64; 3]>,
    euler_rates_deg_s: Option<[f64; 3]>,
    quaternion_rates_1_s: Option<[f64; 4]>,
}

pub fn run(args: &RotateArgs) -> Result<String, Failure> {
    let mut t = Dcm::identity();
    for spec in &args.rotation {
        t = parse_rotation(spec)? * t;
    }
    let e = Euler321::from_dcm(&t);
    let locked = Euler321::is_gimbal_locked(&t);
    if locked {
        eprintln!("note: gimbal lock (pitch ±90 deg): roll is set to 0 and yaw carries roll ∓ yaw");
    }
    let q = EulerParameters::from_dcm(&t);
    let r = AxisAngle::from_euler_parameters(&q);
    let rates = rates(args, &e, &q)?;
    let deg = |v: &Vec3| [v.x, v.y, v.z].map(|x| clean(x.to_degrees()));
    let json = RotateJson {
        euler_deg: [e.x, e.y, e.z].map(|x| clean(x.to_degrees())),
        gimbal_lock: locked,
        dcm: [0, 1, 2].map(|i| [0, 1, 2].map(|j| t.0[(i, j)])),
        quaternion: q.to_array(),
        axis: [r.axis.x, r.axis.y, r.axis.z],
        angle_deg: r.angle.to_degrees(),
        body_rates_deg_s: rates.as_ref().map(|(w, _, _)| deg(w)),
        euler_rates_deg_s: rates.as_ref().and_then(|(_, er, _)| er.as_ref().map(deg)),
        quaternion_rates_1_s: rates.as_ref().map(|(_, _, qd)| *qd),
    };
    match args.format {
        Format::Json => report::render_json(&json).map_err(Failure::analysis),
        Format::Csv => report::render_csv(&csv_row(&json)).map_err(Failure::analysis),
        Format::Table => Ok(report::render_tables(&tables(&json))),
    }
}

/// Round-off below 1e-12 (deg, deg/s) shows as 0: e.g. a roll rate that is 0 by eq. 4.6.
fn clean(x: f64) -> f64 {
    if x.abs() < 1e-12 { 0.0 } else { x }
}

fn csv_row(j: &RotateJson) -> DataTable {
    let mut t = DataTable::new("", &[]);
    let mut row = Vec::new();
    let mut push = |name: &str, v: f64| {
        t.columns.push(name.to_string());
        row.push(Value::Number(v));
    };
    for (n, v) in ["roll_deg", "pitch_deg", "yaw_deg"].iter().zip(j.euler_deg) {
        push(n, v);
    }
    for i in 0..3 {
        for k in 0..3 {
            push(&format!("t{}{}", i + 1, k + 1), j.dcm[i][k]);
        }
    }
    for (n, v) in ["q0", "q1", "q2", "q3"].iter().zip(j.quaternion) {
        push(n, v);
    }
    for (n, v) in ["axis_x", "axis_y", "axis_z"].iter().zip(j.axis) {
        push(n, v);
    }
    push("angle_deg", j.angle_deg);
    if let Some(w) = j.body_rates_deg_s {
        for (n, v) in ["p_deg_s", "q_deg_s", "r_deg_s"].iter().zip(w) {
            push(n, v);
        }
    }
    if let Some(w) = j.euler_rates_deg_s {
        for (n, v) in ["roll_dot_deg_s", "pitch_dot_deg_s", "yaw_dot_deg_s"]
            .iter()
            .zip(w)
        {
            push(n, v);
        }
    }
    if let Some(w) = j.quaternion_rates_1_s {
        for (n, v) in ["q0_dot_1_s", "q1_dot_1_s", "q2_dot_1_s", "q3_dot_1_s"]
            .iter()
            .zip(w)
        {
            push(n, v);
        }
    }
    t.rows.push(row);
    t
}

fn tables(j: &RotateJson) -> Vec<DataTable> {
    let mut out = Vec::new();
    let mut t = DataTable::new(
        "T_{2,1} (passive, frame to frame: {v}_2 = T_{2,1} {v}_1; rows are F2's axes in F1)",
        &["T_{2,1}", "x1", "y1", "z1"],
    );
    for (i, name) in ["x2", "y2", "z2"].iter().enumerate() {
        let mut row: Vec<Value> = vec![(*name).into()];
        row.extend(j.dcm[i].map(Value::Number));
        t.rows.push(row);
    }
    out.push(t);
    let mut t = DataTable::new(
        "The same rotation (3-2-1: yaw about z1, then pitch, then roll; eq. 3.12 ranges)",
        &["representation", "1", "2", "3", "4"],
    );
    let row = |name: &str, v: &[f64]| {
        let mut r: Vec<Value> = vec![name.into()];
        r.extend(v.iter().map(|&x| Value::Number(x)));
        r.resize(5, Value::Empty);
        r
    };
    t.rows
        .push(row("euler_deg (roll, pitch, yaw)", &j.euler_deg));
    t.rows
        .push(row("quaternion (q0, q1, q2, q3)", &j.quaternion));
    let mut aa = j.axis.to_vec();
    aa.push(j.angle_deg);
    t.rows.push(row("axis_angle (ex, ey, ez, angle_deg)", &aa));
    out.push(t);
    if let Some(w) = j.body_rates_deg_s {
        let mut t = DataTable::new(
            "Rates (body rates {ω_21}_2; eqs. 4.5-4.6, §4.4)",
            &["rates", "1", "2", "3", "4"],
        );
        t.rows.push(row("body_deg_s (p, q, r)", &w));
        if let Some(er) = j.euler_rates_deg_s {
            t.rows.push(row("euler_deg_s (roll, pitch, yaw)", &er));
        }
        if let Some(qd) = j.quaternion_rates_1_s {
            t.rows.push(row("quaternion_1_s (q0, q1, q2, q3)", &qd));
        }
        out.push(t);
    }
    out
}
