//! `phugoid trim` from the command line: flags with units, formats, sweeps, `--set`,
//! failures with residuals (exit 1), usage errors (exit 2).

use crate::common::run;

fn csv_column(out: &str, name: &str) -> Vec<String> {
    let mut lines = out.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("{name}"));
    lines
        .map(|l| l.split(',').nth(k).unwrap().to_string())
        .collect()
}

#[test]
fn f16_nominal_trim_in_every_format() {
    let (code, out, err) = run(&["trim", "aircraft/f16.toml", "--speed", "502ft/s"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("throttle") && out.contains("0.1386") && out.contains("-0.7586"));
    assert!(out.contains("Residuals"));
    let (code, csv, _) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "502",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0);
    let thtl: f64 = csv_column(&csv, "throttle")[0].parse().unwrap();
    assert!((thtl - 0.13856).abs() < 5e-6, "{thtl}");
    let (code, json, _) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "502ft/s",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let el = v["trims"][0]["quantities"]["elevator_deg"]
        .as_f64()
        .unwrap();
    assert!((el + 0.75864).abs() < 5e-6, "{el}");
}

#[test]
fn sweep_is_one_row_per_condition() {
    let (code, csv, err) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "130ft/s,300ft/s,800ft/s",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let alpha = csv_column(&csv, "alpha_deg");
    assert_eq!(alpha.len(), 3);
    let a: Vec<f64> = alpha.iter().map(|s| s.parse().unwrap()).collect();
    // Table 3.6-2 (exactly converged): 45.597, 8.497, -0.0440 deg.
    assert!(
        (a[0] - 45.597).abs() < 5e-4 && (a[1] - 8.497).abs() < 5e-4 && (a[2] + 0.044).abs() < 5e-5
    );
}

#[test]
fn set_overrides_the_cg_and_misspelled_keys_are_caught() {
    let (code, csv, _) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "502ft/s",
        "--set",
        "nonlinear.x_cg_cbar=0.30",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0);
    let el: f64 = csv_column(&csv, "elevator_deg")[0].parse().unwrap();
    // A forward c.g. needs more nose-up (negative) elevator than the nominal −0.7586°
    // (Table 3.6-3): −1.93094° at x_cg = 0.30 c̄ (ours; the book gives no 0.30 trim).
    assert!((el + 1.930937).abs() < 5e-7, "{el}");
    let (code, _, err) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--set",
        "nonlinear.x_gc_cbar=0.3",
        "--speed",
        "502",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean `x_cg_cbar`"), "{err}");
}

#[test]
fn impossible_trim_fails_with_residuals_and_exit_1() {
    let (code, out, err) = run(&["trim", "aircraft/f16.toml", "--speed", "90ft/s"]);
    assert_eq!(code, 1, "{err}");
    assert!(out.is_empty());
    assert!(
        err.contains("trim failed") && err.contains("residuals") && err.contains("q_dot"),
        "{err}"
    );
    assert!(err.contains("saturated: elevator"), "{err}");
}

#[test]
fn free_and_fixed_variables_and_counts() {
    // Durham ch. 7 problem 3(a) from the command line: θ = 0 given, γ free.
    let (code, csv, err) = run(&[
        "trim",
        "aircraft/twin-engine.toml",
        "--beta",
        "10deg",
        "--fix",
        "theta=0",
        "--free",
        "gamma",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let phi: f64 = csv_column(&csv, "phi_deg")[0].parse().unwrap();
    assert!((phi - 8.7886).abs() < 1e-3, "{phi}");
    // Fixing θ without freeing γ leaves too few free variables: the request's mistake,
    // exit 2.
    let (code, _, err) = run(&[
        "trim",
        "aircraft/twin-engine.toml",
        "--beta",
        "10deg",
        "--fix",
        "theta=0",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("too few free variables"), "{err}");
    let (code, _, err) = run(&["trim", "aircraft/f16.toml", "--speed", "502parsecs"]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown unit"), "{err}");
}

#[test]
fn turn_pull_up_and_linearize() {
    let (code, csv, err) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "502ft/s",
        "--altitude",
        "10000ft",
        "--bank",
        "60deg",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let n: f64 = csv_column(&csv, "load_factor")[0].parse().unwrap();
    // Level balanced turn at 60°: n ≈ sec 60° = 2 less the thrust's share of the lift
    // (T sin α/W = 4407 sin 7.65°/20,500 = 0.0286) and the bank's tilt against the wind
    // axes; the turn's kinematics are checked exactly in
    // test_strength::left_and_right_turns_mirror_each_other_and_obey_the_euler_kinematics.
    assert!((n - 1.957845).abs() < 5e-7, "{n}");
    let (code, csv, err) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "400ft/s",
        "--pull-up",
        "--load-factor",
        "3",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let col = |name: &str| -> f64 { csv_column(&csv, name)[0].parse().unwrap() };
    // Wings-level pull-up, normal to the path: m V q = L + T sin α − W, so
    // q = g (n − 1 + T sin α/W)/V with the model's g = 32.17 ft/s², W = 20,500 lbf.
    let q = col("q_deg_s").to_radians();
    assert!((col("load_factor") - 3.0).abs() < 1e-12);
    let t_sin_a = col("thrust_lbf") * col("alpha_deg").to_radians().sin() / 20_500.0;
    let by_hand = 32.17 * (col("load_factor") - 1.0 + t_sin_a) / 400.0;
    assert!((q - by_hand).abs() < 1e-9, "{q} vs {by_hand}");
    let (code, out, err) = run(&[
        "trim",
        "aircraft/a4-skyhawk.toml",
        "--linearize",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("model,matrix,row"), "{out}");
    assert!(out.contains("longitudinal,A,u,ft/s,alpha,rad"));
}

#[test]
fn engine_out_of_a_single_engine_fighter_cannot_hold_level_flight() {
    let (code, _, err) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "502ft/s",
        "--engine-out",
        "f100",
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("trim failed") && err.contains("flight_path"),
        "{err}"
    );
    let (code, _, err) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--engine-out",
        "left",
        "--speed",
        "502",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("engines: f100"), "{err}");
    // Gliding with the engine out (γ free at idle): a descent.
    let (code, csv, err) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "502ft/s",
        "--engine-out",
        "f100",
        "--throttle",
        "0",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let col = |name: &str| -> f64 { csv_column(&csv, name)[0].parse().unwrap() };
    // No thrust: along the path W sin γ = −D, normal to it L = W cos γ, with D = q̄ S C_D,
    // L = q̄ S C_L, S = 300 ft², W = 20,500 lbf (Stevens & Lewis).
    let (gamma, qbar) = (col("gamma_deg").to_radians(), col("qbar_lbf_ft2"));
    assert_eq!(col("thrust_lbf"), 0.0);
    let drag = qbar * 300.0 * col("cd");
    assert!((gamma.sin() + drag / 20_500.0).abs() < 1e-9, "{gamma}");
    assert!((qbar * 300.0 * col("cl") / 20_500.0 - gamma.cos()).abs() < 1e-9);
    // S&L's L/D of about 9.7 at this α: a 5.87° glide.
    assert!((gamma.to_degrees() + 5.8734).abs() < 5e-5, "{gamma}");
}

#[test]
fn ranges_sweep() {
    let (code, csv, err) = run(&[
        "trim",
        "aircraft/f16.toml",
        "--speed",
        "300ft/s..400ft/s:50ft/s",
        "--altitude",
        "0,10000ft",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = csv_column(&csv, "airspeed_ft_s");
    let h = csv_column(&csv, "altitude_ft");
    assert_eq!(v.len(), 6);
    assert_eq!(h[0], "0");
    let v1: f64 = v[1].parse().unwrap();
    assert!((v1 - 350.0).abs() < 1e-9, "{v:?}");
    let (code, _, err) = run(&["trim", "aircraft/f16.toml", "--speed", "400..300:10"]);
    assert_eq!(code, 2, "{err}");
}

/// `--modes` analyses the linearized trim. The A-4 trimmed at its reference speed
/// (C_L = C_W = 0.2852, not the printed 0.28) has nearly the modes of Durham's linear model
/// at the printed reference, −1.16938 ± 3.05911j and −0.00672 ± 0.09604j (the same numbers
/// from nalgebra and faer, shared/reference/rust-dependencies.md): the short period to 1e-3,
/// the phugoid, which scales with C_W, to 2 %.
#[test]
fn modes_of_the_trim() {
    let (code, csv, err) = run(&[
        "trim",
        "aircraft/a4-skyhawk.toml",
        "--modes",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let names = csv_column(&csv, "name");
    let sigma: Vec<f64> = csv_column(&csv, "sigma_1_s")
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let omega: Vec<f64> = csv_column(&csv, "omega_d_rad_s")
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let sp = names
        .iter()
        .position(|n| n == "short period")
        .expect("short period");
    let ph = names.iter().position(|n| n == "phugoid").expect("phugoid");
    assert!((sigma[sp] + 1.16938).abs() < 1e-3 * 1.17 && (omega[sp] - 3.05911).abs() < 1e-3 * 3.06);
    assert!(
        (sigma[ph] + 0.00672).abs() < 0.02 * 0.00672 && (omega[ph] - 0.09604).abs() < 0.02 * 0.096
    );
}
