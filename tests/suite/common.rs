//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// Run the `phugoid` binary in the repository root: (exit code, stdout, stderr).
pub fn run(args: &[&str]) -> (i32, String, String) {
    let out = assert_cmd::Command::cargo_bin("phugoid")
        .expect("binary")
        .current_dir(repo_path(""))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Path of a file in the repository.
pub fn repo_path(relative: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(relative)
}

/// A printed number and half a unit in its last printed digit: "-1.52e-2" → (-0.0152, 5e-5),
/// "0.998" → (0.998, 5e-4), "-32.2" → (-32.2, 0.05), "20.5" → (20.5, 0.05).
pub fn printed(text: &str) -> (f64, f64) {
    let value: f64 = text.parse().expect("printed number");
    let (mantissa, exponent) = match text.split_once(['e', 'E']) {
        Some((m, e)) => (m, e.parse::<i32>().expect("exponent")),
        None => (text, 0),
    };
    let decimals = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    (value, 0.5 * 10f64.powi(exponent - decimals))
}

/// Assert that `ours` agrees with a number printed as `text` to its printed precision
/// (half a unit in the last digit), plus `extra` (absolute) where a test explains why.
#[track_caller]
pub fn assert_printed(what: &str, ours: f64, text: &str, extra: f64) {
    let (value, half_unit) = printed(text);
    let err = (ours - value).abs();
    assert!(
        err <= half_unit + extra,
        "{what}: ours {ours:.6e}, printed {text} (tolerance {:.1e}, error {err:.2e})",
        half_unit + extra
    );
}

#[test]
fn printed_precision_is_half_a_unit_in_the_last_digit() {
    let (v, t) = printed("-1.52e-2");
    assert_eq!(v, -0.0152);
    assert!((t - 0.5e-4).abs() < 1e-18);
    let (v, t) = printed("0.998");
    assert_eq!(v, 0.998);
    assert!((t - 5e-4).abs() < 1e-18);
    let (_, t) = printed("-32.2");
    assert!((t - 0.05).abs() < 1e-15);
    let (_, t) = printed("13.5");
    assert!((t - 0.05).abs() < 1e-15);
}

/// The flying-qualities evaluation as the command line makes it: the models in SI (the
/// nonlinear model trimmed at `trim` when given), the condition's airspeed unless the
/// request gives one, then `quality::evaluate`; with the notes of the model preparation.
pub fn flying_qualities(
    ac: &phugoid::aircraft::Aircraft,
    req: &phugoid::quality::Request,
    trim: Option<phugoid::flight_condition::TrimRequest>,
) -> Result<(phugoid::quality::Evaluation, Vec<String>), phugoid::flight_condition::ConditionError>
{
    let opts = phugoid::flight_condition::ModelOptions {
        units: Some(phugoid::units::UnitSystem::Si),
        trim,
        ..Default::default()
    };
    let prepared = phugoid::flight_condition::prepare_models(ac, &opts)?;
    let mut req = req.clone();
    req.airspeed_m_s = req.airspeed_m_s.or(prepared.airspeed_m_s);
    req.alpha_axes_rad = prepared.alpha_axes_rad;
    let notes = prepared.notes.iter().map(ToString::to_string).collect();
    Ok((
        phugoid::quality::evaluate(ac, &prepared.models, &req),
        notes,
    ))
}

/// The transfer function y/u of ẋ = A x + b u, y = c x (A row-major, one input `u`, states
/// `x1 … xn`), by the default method.
pub fn siso_tf(a: &[f64], b: &[f64], c: &[f64]) -> phugoid::transfer::TransferFunction {
    let (ss, out) = siso(a, b, c);
    phugoid::transfer::transfer_functions(&ss, &[0], &[out], &Default::default())
        .unwrap()
        .functions
        .remove(0)
}

/// The model ẋ = A x + b u (A row-major, states `x1 … xn`, input `u`) and its output
/// y = c x.
pub fn siso(
    a: &[f64],
    b: &[f64],
    c: &[f64],
) -> (phugoid::state_space::StateSpace, phugoid::transfer::Output) {
    use phugoid::state_space::{Signal, StateSpace};
    let n = b.len();
    let ss = StateSpace {
        name: "sys".into(),
        states: (0..n)
            .map(|i| Signal::new(&format!("x{}", i + 1), "1"))
            .collect(),
        inputs: vec![Signal::new("u", "1")],
        a: nalgebra::DMatrix::from_row_slice(n, n, a),
        b: nalgebra::DMatrix::from_row_slice(n, 1, b),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    let out = phugoid::transfer::Output {
        signal: Signal::new("y", "1"),
        c: c.to_vec(),
        d: vec![0.0],
        definition: "y".into(),
    };
    (ss, out)
}

/// The output context of Durham's imperial examples with no airspeed (g = 32.174 ft/s²).
pub fn imperial_ctx() -> phugoid::transfer::OutputContext {
    phugoid::transfer::OutputContext {
        airspeed: None,
        g: 32.174,
        gamma_ref_rad: 0.0,
        pilot_x: None,
        speed_unit: "ft/s".into(),
        alpha_ref_rad: 0.0,
        curved_reference: None,
    }
}

/// Eq. 12.32: the A-4 short-period approximation, states (α, q), input δe.
pub fn a4_short_period() -> phugoid::state_space::StateSpace {
    use phugoid::state_space::{Signal, StateSpace};
    StateSpace {
        name: "short period".into(),
        states: vec![Signal::new("alpha", "rad"), Signal::new("q", "rad/s")],
        inputs: vec![Signal::new("elevator", "rad")],
        a: nalgebra::DMatrix::from_row_slice(2, 2, &[-0.877, 0.9978, -9.464, -1.46]),
        b: nalgebra::DMatrix::from_row_slice(2, 1, &[0.0, -12.85]),
        time_unit: "s".into(),
        outputs: Vec::new(),
    }
}
