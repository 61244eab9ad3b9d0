//! `phugoid rotate`: the ch. 3–4 problems of tests/suite/kinematics_durham.rs (hand
//! calculations and scipy values there) through the command line.

use crate::common::{assert_printed, run};
use serde_json::Value;

fn rotate(args: &[&str]) -> Value {
    let mut all = vec!["rotate"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--format", "json"]);
    let (code, out, err) = run(&all);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

fn arr(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn problem_3_2_thirty_degrees_about_y() {
    // T = [[cos 30°, 0, −sin 30°], [0, 1, 0], [sin 30°, 0, cos 30°]],
    // q = (cos 15°, 0, sin 15°, 0), eigenaxis y, η = 30°.
    let doc = rotate(&["--rotation", "euler:0,30deg,0"]);
    let t: Vec<Vec<f64>> = doc["dcm"].as_array().unwrap().iter().map(arr).collect();
    assert_printed("t11", t[0][0], "0.866025403784", 0.0);
    assert_printed("t13", t[0][2], "-0.5", 0.0);
    assert_printed("t31", t[2][0], "0.5", 0.0);
    let q = arr(&doc["quaternion"]);
    assert_printed("q0", q[0], "0.965925826289", 0.0); // cos 15°
    assert_printed("q2", q[2], "0.258819045103", 0.0); // sin 15°
    assert_printed(
        "η",
        doc["angle_deg"].as_f64().unwrap(),
        "30.000000000000",
        0.0,
    );
    assert_eq!(arr(&doc["axis"]), vec![0.0, 1.0, 0.0]);
    // The same rotation given as Euler parameters and as axis-angle.
    for spec in [
        "quaternion:0.965925826289,0,0.258819045103,0",
        "axis-angle:0,2,0,30deg",
    ] {
        let other = rotate(&["--rotation", spec]);
        let e = arr(&other["euler_deg"]);
        assert!(
            (e[1] - 30.0).abs() < 1e-9 && e[0].abs() < 1e-9 && e[2].abs() < 1e-9,
            "{spec}: {e:?}"
        );
    }
}

#[test]
fn problem_3_8_eigenaxis_and_angle_of_a_printed_matrix() {
    // tr T = 2 → η = 60°; e = (1, −1, 1)/√3; q = (0.866025, 0.288675, −0.288675, 0.288675).
    let doc = rotate(&[
        "--rotation",
        "dcm:0.666667,0.333333,0.666667,-0.666667,0.666667,0.333333,-0.333333,-0.666667,0.666667",
    ]);
    let q = arr(&doc["quaternion"]);
    for (ours, printed) in q
        .iter()
        .zip(["0.866025", "0.288675", "-0.288675", "0.288675"])
    {
        assert_printed("3.8 q", *ours, printed, 0.0);
    }
    assert_printed("3.8 η", doc["angle_deg"].as_f64().unwrap(), "60.0000", 0.0);
    for (ours, printed) in arr(&doc["axis"])
        .iter()
        .zip(["0.577350", "-0.577350", "0.577350"])
    {
        assert_printed("3.8 e", *ours, printed, 0.0);
    }
}

#[test]
fn problem_3_9_composition_gives_the_wind_tunnel_angles() {
    // T_{B,WT} = T_x(30°) T_y(10°): the wind along x_WT is the first column of T in F_B,
    // α = atan(tan θ_y cos θ_x) = 8.682203901046°, β = asin(sin θ_y sin θ_x) = 4.980925321929°.
    let doc = rotate(&[
        "--rotation",
        "euler:0,10deg,0",
        "--rotation",
        "euler:30deg,0,0",
    ]);
    let t: Vec<Vec<f64>> = doc["dcm"].as_array().unwrap().iter().map(arr).collect();
    let (u, v, w) = (t[0][0], t[1][0], t[2][0]);
    assert_printed("α", w.atan2(u).to_degrees(), "8.682203901046", 0.0);
    assert_printed("β", v.asin().to_degrees(), "4.980925321929", 0.0);
}

#[test]
fn eqs_3_8_and_3_9_euler_angles_to_parameters_and_back() {
    // ψ = 250°, θ = −35°, φ = 120° (scipy, q₀ ≥ 0).
    let doc = rotate(&["--rotation", "euler:120,-35,250"]);
    let q = arr(&doc["quaternion"]);
    for (ours, printed) in q.iter().zip([
        "0.486837427666",
        "0.350579618956",
        "-0.762811865302",
        "-0.241249472438",
    ]) {
        assert_printed("q", *ours, printed, 0.0);
    }
    let back = rotate(&[
        "--rotation",
        "quaternion:0.486837427666,0.350579618956,-0.762811865302,-0.241249472438",
    ]);
    for (ours, printed) in
        arr(&back["euler_deg"])
            .iter()
            .zip(["120.000000", "-35.000000", "250.000000"])
    {
        assert_printed("euler", *ours, printed, 0.0);
    }
}

#[test]
fn problem_4_5_rates_of_a_spin() {
    // φ = θ = −50°, ψ̇ = 30°/s (eq. 4.5): p = −sin θ ψ̇ = 22.981333°/s,
    // q = sin φ cos θ ψ̇ = −14.772116°/s, r = cos φ cos θ ψ̇ = 12.395277°/s; back through
    // eq. 4.6 to (0, 0, 30); and the parameter rates satisfy ω = 2 Ξ(q)ᵀ q̇ (problem 4.4).
    let doc = rotate(&["--rotation", "euler:-50,-50,0", "--euler-rates", "0,0,30"]);
    let w = arr(&doc["body_rates_deg_s"]);
    assert_printed("p", w[0], "22.981333", 0.0);
    assert_printed("q", w[1], "-14.772116", 0.0);
    assert_printed("r", w[2], "12.395277", 0.0);
    let back = rotate(&[
        "--rotation",
        "euler:-50,-50,0",
        "--body-rates",
        &format!("{},{},{}", w[0], w[1], w[2]),
    ]);
    let er = arr(&back["euler_rates_deg_s"]);
    assert!(
        er[0].abs() < 1e-9 && er[1].abs() < 1e-9 && (er[2] - 30.0).abs() < 1e-9,
        "{er:?}"
    );
    let [q0, q1, q2, q3]: [f64; 4] = arr(&doc["quaternion"]).try_into().unwrap();
    let [d0, d1, d2, d3]: [f64; 4] = arr(&doc["quaternion_rates_1_s"]).try_into().unwrap();
    let wx = 2.0 * (q0 * d1 - q1 * d0 + q3 * d2 - q2 * d3);
    let wy = 2.0 * (q0 * d2 - q2 * d0 + q1 * d3 - q3 * d1);
    let wz = 2.0 * (q0 * d3 - q3 * d0 + q2 * d1 - q1 * d2);
    for (a, b) in [wx, wy, wz].iter().zip(&w) {
        assert!((a.to_degrees() - b).abs() < 1e-9);
    }
}

#[test]
fn gimbal_lock_and_bad_input() {
    let (code, out, err) = run(&[
        "rotate",
        "--rotation",
        "euler:10,90,0",
        "--body-rates",
        "1,2,3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("gimbal lock"), "{err}");
    assert!(!out.contains("euler_deg_s"));
    for bad in [
        "euler:1,2",
        "dcm:1,0,0,0,1,0,0,0,-1",
        "quaternion:0,0,0,0",
        "axis-angle:0,0,0,10",
        "spin:1,2,3",
        "30deg",
    ] {
        let (code, out, err) = run(&["rotate", "--rotation", bad]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(out.is_empty(), "{bad}");
        assert!(err.contains("--rotation"), "{bad}: {err}");
    }
}
