//! `linearize --derivatives`: the dimensional derivatives of the A-4 (Durham ch. 10, the
//! literal approximations print them divided by m and I_yy) and of the twin-engine airplane
//! (ch. 7 tables; no printed answers: hand calculations below), through the command line.

use crate::common::{assert_printed, run};
use serde_json::Value;

fn derivatives(file: &str, extra: &[&str]) -> Value {
    let mut args = vec!["linearize", file, "--derivatives", "--format", "json"];
    args.extend_from_slice(extra);
    let (code, out, err) = run(&args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

/// (value, value_divided, unit, unit_divided) of derivative `key`.
fn entry(doc: &Value, key: &str) -> (f64, f64, String, String) {
    let d = doc["derivatives"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["key"] == key)
        .unwrap_or_else(|| panic!("no {key}"));
    (
        d["value"].as_f64().unwrap(),
        d["value_divided"].as_f64().unwrap(),
        d["unit"].as_str().unwrap().to_string(),
        d["unit_divided"].as_str().unwrap().to_string(),
    )
}

#[track_caller]
fn close(what: &str, ours: f64, hand: f64, rel: f64) {
    assert!(
        (ours - hand).abs() <= rel * hand.abs(),
        "{what}: ours {ours:.6e}, hand {hand:.6e}"
    );
}

/// Durham §10.1.4 (literal short-period approximation of the A-4) prints
/// Ã_SP = [[Z_w/m, (Z_q + mV)/(mV)], [M_w V/I_yy, M_q/I_yy]] = [[−0.879, 1.00], [−9.77, −1.12]];
/// §10.1.1 A_Long(1,1) = (X_u + T_u)/m = −1.52e-2 (T_u = 0 for the jet), A_Long(1,2) =
/// X_w V/m = −2.26 ft/s² (X_ẇ = 0), B_Long(1,1) = T_δT/m = 20.5 ft/s²; §10.2.1
/// A_LD(1,1) = Y_v/m = −0.248 1/s.
#[test]
fn a4_divided_derivatives_match_durham_ch_10() {
    let doc = derivatives("aircraft/a4-skyhawk.toml", &[]);
    let (_, zw, _, u) = entry(&doc, "z_w");
    assert_eq!(u, "1/s");
    assert_printed("Z_w/m", zw, "-0.879", 0.0);
    let (_, malpha, _, u) = entry(&doc, "m_alpha");
    assert_eq!(u, "1/s^2");
    // M_α = q̄Sc̄ C_m_α ∝ ρV²: with the 1976 atmosphere −9.7647; the book's rounded
    // ρ = 0.002377 and V = 446.6 give −9.7660 → −9.77 (the same 1.4e-4 relative as A_Long(3,2)
    // in tests/suite/linearize_a4.rs).
    assert_printed("M_w V/I_yy", malpha, "-9.77", 1.4e-4 * 9.77);
    let (_, mq, _, _) = entry(&doc, "m_q");
    assert_printed("M_q/I_yy", mq, "-1.12", 0.0);
    let (_, zq, _, _) = entry(&doc, "z_q");
    let v = doc["flight_condition"]["airspeed_m_s"].as_f64().unwrap() / phugoid::units::FOOT;
    assert_printed("(Z_q + mV)/(mV)", zq / v + 1.0, "1.00", 0.0);
    // −0.0151544 against −1.52e-2: inside half a unit (4.6e-5 of 5e-5).
    let (_, xu, _, _) = entry(&doc, "x_u");
    assert_printed("X_u/m", xu, "-1.52e-2", 0.0);
    let (_, xalpha, _, u) = entry(&doc, "x_alpha");
    assert_eq!(u, "ft/s^2");
    assert_printed("X_w V/m", xalpha, "-2.26", 0.0);
    let (_, tdt, _, _) = entry(&doc, "t_dt");
    assert_printed("T_dT/m", tdt, "20.5", 0.0);
    let (_, yv, _, _) = entry(&doc, "y_v");
    assert_printed("Y_v/m", yv, "-0.248", 0.0);
}

/// Durham problem 6.1: the A-4 (S = 260 ft², c̄ = 10.8 ft, M = 0.4 at sea level,
/// a = 1116.4 ft/s, ρ = 0.0023769) with C_m_q = −3.6: the moment of a +10 deg/s pitch rate.
/// Hand: V = 446.56 ft/s, q̄ = ½ρV² = 237.00 lbf/ft², M_q = q̄Sc̄²C_m_q/(2V)
/// = −28,970 ft·lbf·s/rad, ΔM = M_q (10π/180) = −5,056 ft·lbf. Ours uses the 1976
/// atmosphere (a = 1116.45 ft/s): agreement to 1e-4.
#[test]
fn a4_problem_6_1_pitching_moment_of_a_pitch_rate() {
    let doc = derivatives("aircraft/a4-skyhawk.toml", &[]);
    let (mq, _, unit, _) = entry(&doc, "m_q");
    assert_eq!(unit, "lbf*ft*s");
    close("M_q", mq, -28_970.37, 1e-4);
    close("Delta M", mq * 10f64.to_radians(), -5_056.28, 1e-4);
}

/// Durham problem 8.6: the twin-engine airplane (Tables 7.1–7.2, Mach 0.8 at 40,000 ft)
/// term by term. Hand (ρ = 5.8727e-4 slug/ft³, a = 968.08 ft/s from the standard
/// atmosphere, V = 774.46 ft/s, q̄ = 176.12 lbf/ft², m = 38,200/32.174 = 1187.29 slug):
/// X_u = (q̄S/V)(−2C_D − M C_D_M) = 49.348 lbf·s/ft, X_u/m = 0.041563 1/s;
/// X_w = (q̄S/V)(C_L − C_D_α) = −24.674, X_w/m = −0.020782 1/s; Z_w = −(q̄S/V)(C_D + C_L_α)
/// = −806.84, Z_w/m = −0.67956 1/s; M_q = q̄Sc̄²C_m_q/(2V) = −6779.6 ft·lbf·s,
/// M_q/I_yy = −0.049898 1/s; M_α = q̄Sc̄ C_m_α = −751,905 ft·lbf, /I_yy = −5.5340 1/s²;
/// L_p/I_xx = −0.63018, N_r/I_zz = −0.11710, N_β/I_zz = 2.7417; m̂ = 2m/(ρSc̄) = 681.92.
#[test]
fn twin_engine_derivatives_by_hand() {
    let doc = derivatives("aircraft/twin-engine.toml", &[]);
    let tol = 1e-4;
    let (xu, xu_m, _, _) = entry(&doc, "x_u");
    close("X_u", xu, 49.3479, tol);
    close("X_u/m", xu_m, 0.0415633, tol);
    let (xw, xw_m, _, _) = entry(&doc, "x_w");
    close("X_w", xw, -24.67396, tol);
    close("X_w/m", xw_m, -0.02078167, tol);
    let (zw, zw_m, _, _) = entry(&doc, "z_w");
    close("Z_w", zw, -806.838, tol);
    close("Z_w/m", zw_m, -0.679561, tol);
    let (mq, mq_i, _, _) = entry(&doc, "m_q");
    close("M_q", mq, -6779.645, tol);
    close("M_q/I_yy", mq_i, -0.0498984, tol);
    let (_, ma_i, _, _) = entry(&doc, "m_alpha");
    close("M_alpha/I_yy", ma_i, -5.534040, tol);
    close("L_p/I_xx", entry(&doc, "l_p").1, -0.6301839, tol);
    close("N_r/I_zz", entry(&doc, "n_r").1, -0.1170980, tol);
    close("N_beta/I_zz", entry(&doc, "n_beta").1, 2.741737, tol);
    close(
        "m_hat",
        doc["mass_parameters"]["m_hat"].as_f64().unwrap(),
        681.9155,
        tol,
    );
}

/// The derivatives are the ones the A matrix is built from: in SI and with (u, w, q, θ)
/// states, A_Lat(1,1) = Y_v/m and A_Long(2,2) = Z_w/(m − Z_ẇ) with m − Z_ẇ from Z_ẇ/m.
#[test]
fn si_derivatives_rebuild_a_matrix_entries() {
    let doc = derivatives("aircraft/a4-skyhawk.toml", &["--units", "si"]);
    let (_, zw_m, unit, _) = entry(&doc, "z_w");
    assert_eq!(unit, "N*s/m");
    let (_, zwdot_m, _, u) = entry(&doc, "z_w_dot");
    assert_eq!(u, "1");
    let (code, out, err) = run(&[
        "linearize",
        "aircraft/a4-skyhawk.toml",
        "--units",
        "si",
        "--states",
        "velocity",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let lin: Value = serde_json::from_str(&out).unwrap();
    let a22 = lin["models"][0]["A"][1][1].as_f64().unwrap();
    close("Z_w/(m - Z_wdot)", zw_m / (1.0 - zwdot_m), a22, 1e-12);
    let (_, yv_m, _, _) = entry(&doc, "y_v");
    let a11 = lin["models"][1]["A"][0][0].as_f64().unwrap();
    close("Y_v/m", yv_m, a11, 1e-12);
}

#[test]
fn csv_is_one_row_with_units_in_the_column_names() {
    let (code, out, err) = run(&[
        "linearize",
        "aircraft/twin-engine.toml",
        "--derivatives",
        "--units",
        "si",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2);
    let cols: Vec<&str> = lines[0].split(',').collect();
    for c in [
        "x_u_n_s_m",
        "x_u_per_m_1_s",
        "m_q_n_m_s",
        "m_q_per_iyy_1_s",
        "m_hat",
    ] {
        assert!(cols.contains(&c), "{c} missing from {cols:?}");
    }
    assert_eq!(lines[1].split(',').count(), cols.len());
}

#[test]
fn refuses_what_it_cannot_list() {
    for args in [
        vec![
            "linearize",
            "aircraft/a4-skyhawk.toml",
            "--derivatives",
            "--axes",
            "body",
        ],
        vec![
            "linearize",
            "aircraft/a4-skyhawk.toml",
            "--derivatives",
            "--form",
            "nondimensional",
        ],
        vec!["linearize", "aircraft/m2-f2.toml", "--derivatives"],
    ] {
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty());
        assert!(err.contains("--derivatives"), "{err}");
    }
}
