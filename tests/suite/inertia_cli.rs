//! `phugoid inertia`: principal axes of the A-4 and the F-16, and Durham problems 5.8–5.9,
//! through the command line. The book prints no numbers for these; the hand calculations
//! are in the comments and were checked with numpy 2.4 (`numpy.linalg.eigh`, T I Tᵀ).

use crate::common::run;
use phugoid::kinematics::{Dcm, Euler321};
use serde_json::Value;

fn inertia(args: &[&str]) -> Value {
    let mut all = vec!["inertia"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--format", "json"]);
    let (code, out, err) = run(&all);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

fn axes<'a>(doc: &'a Value, name: &str) -> &'a Value {
    doc["axes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["axes"] == name)
        .unwrap_or_else(|| panic!("no {name} axes"))
}

fn f(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("{key}"))
}

#[track_caller]
fn close(what: &str, ours: f64, hand: f64, tol: f64) {
    assert!(
        (ours - hand).abs() <= tol,
        "{what}: ours {ours:.10e}, hand {hand:.10e}"
    );
}

/// A-4 (Table A.2, stability axes): I_xx = 8090, I_yy = 25,900, I_zz = 29,200,
/// I_xz = 1300 slug·ft². Plane of symmetry, so one rotation about y:
/// tan 2ε = 2 I_xz/(I_zz − I_xx) = 2600/21110, ε = 3.5107°, principal x below stability x
/// (3-2-1 pitch angle −3.5107°). I_xp,zp = (I_xx + I_zz)/2 ∓ √(((I_zz − I_xx)/2)² + I_xz²)
/// = 18,645 ∓ 10,634.755 = 8010.2445, 29,279.7555 (numpy.linalg.eigh: 8010.2444786,
/// 25900, 29279.7555214).
#[test]
fn a4_principal_axes() {
    let doc = inertia(&["aircraft/a4-skyhawk.toml"]);
    assert_eq!(doc["file_axes"], "stability");
    let p = axes(&doc, "principal");
    close("I_xp", f(p, "ixx"), 8010.2444786, 1e-6);
    close("I_yp", f(p, "iyy"), 25900.0, 1e-6);
    close("I_zp", f(p, "izz"), 29279.7555214, 1e-6);
    close("I_xz principal", f(p, "ixz"), 0.0, 1e-8);
    close("pitch to principal", f(p, "pitch_deg"), -3.5107188337, 1e-9);
    close("roll", f(p, "roll_deg"), 0.0, 1e-9);
    close("yaw", f(p, "yaw_deg"), 0.0, 1e-9);
    // α_Ref = 0 in the file: body axes are the stability axes.
    let b = axes(&doc, "body");
    close("body I_xz", f(b, "ixz"), 1300.0, 1e-9);
}

/// Durham problem 5.8: F_B2 is F_P turned by ε about y. Hand: T_y(ε) I_P T_y(ε)ᵀ gives
/// I_xx = I_xp cos²ε + I_zp sin²ε, I_zz = I_xp sin²ε + I_zp cos²ε, I_yy = I_yp,
/// I_xz = (I_zp − I_xp) sin ε cos ε. With the A-4's principal moments and ε = 3.5107188°
/// that is the A-4's stability-axis inertia again: 8090, 29,200, 1300.
#[test]
fn problem_5_8_principal_axes_turned_about_y() {
    let eps = 3.5107188337113095_f64;
    let doc = inertia(&[
        "aircraft/a4-skyhawk.toml",
        "--axes",
        "principal",
        "--euler",
        &format!("0,{eps}deg,0"),
    ]);
    let p = axes(&doc, "principal");
    let (ixp, iyp, izp) = (f(p, "ixx"), f(p, "iyy"), f(p, "izz"));
    let e = axes(&doc, "euler");
    let (s, c) = eps.to_radians().sin_cos();
    close("I_xx", f(e, "ixx"), ixp * c * c + izp * s * s, 1e-8);
    close("I_yy", f(e, "iyy"), iyp, 1e-8);
    close("I_zz", f(e, "izz"), ixp * s * s + izp * c * c, 1e-8);
    close("I_xz", f(e, "ixz"), (izp - ixp) * s * c, 1e-8);
    close("I_xx = file", f(e, "ixx"), 8090.0, 1e-6);
    close("I_xz = file", f(e, "ixz"), 1300.0, 1e-6);
    close("I_zz = file", f(e, "izz"), 29200.0, 1e-6);
}

/// Durham problem 5.9: F_B ≡ F_P; I_xy in wind axes. Hand: the rows of T_{W,B} = T_{B,W}ᵀ
/// (eq. in problem 5.10) are x_W = (cα cβ, sβ, sα cβ), y_W = (−cα sβ, cβ, −sα sβ) in F_P, so
/// I_xy,W = −x_Wᵀ I_P y_W = sin β cos β (I_xp cos²α + I_zp sin²α − I_yp). At α = 8°, β = 5°
/// with the A-4's principal moments: −1517.4926 slug·ft² (numpy: −1517.49259495). The
/// wind axes are given to the command as the 3-2-1 angles of T_{W,B} (the kinematics
/// module's `Euler321::from_dcm`).
#[test]
fn problem_5_9_product_of_inertia_in_wind_axes() {
    let (alpha, beta) = (8f64.to_radians(), 5f64.to_radians());
    let t_wb: Dcm = Dcm::wind_to_body(alpha, beta).transpose();
    let e = Euler321::from_dcm(&t_wb);
    let angles = format!(
        "{}deg,{}deg,{}deg",
        e.x.to_degrees(),
        e.y.to_degrees(),
        e.z.to_degrees()
    );
    let doc = inertia(&[
        "aircraft/a4-skyhawk.toml",
        "--axes",
        "principal",
        "--euler",
        &angles,
    ]);
    let p = axes(&doc, "principal");
    let (ixp, iyp, izp) = (f(p, "ixx"), f(p, "iyy"), f(p, "izz"));
    let w = axes(&doc, "euler");
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let hand = sb * cb * (ixp * ca * ca + izp * sa * sa - iyp);
    close("I_xy,W", f(w, "ixy"), hand, 1e-8);
    close("I_xy,W numpy", f(w, "ixy"), -1517.49259495, 1e-6);
}

/// F-16 (Stevens & Lewis Table 3.2-1, body axes): J_x = 9496, J_y = 55,814, J_z = 63,100,
/// J_xz = 982 slug·ft²; numpy.linalg.eigh: 9478.01625653, 55814, 63117.98374347; pitch to
/// the principal axes −½ atan(2·982/(63100 − 9496)) = −1.04916°.
#[test]
fn f16_principal_axes_and_csv() {
    let doc = inertia(&["aircraft/f16.toml"]);
    assert_eq!(doc["file_axes"], "body");
    let p = axes(&doc, "principal");
    close("I_xp", f(p, "ixx"), 9478.01625653, 1e-6);
    close("I_zp", f(p, "izz"), 63117.98374347, 1e-6);
    close("pitch", f(p, "pitch_deg"), -1.0491623552, 1e-9);
    let (code, out, err) = run(&[
        "inertia",
        "aircraft/f16.toml",
        "--units",
        "si",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let header = out.lines().next().unwrap();
    assert_eq!(
        header,
        "axes,roll_deg,pitch_deg,yaw_deg,ixx_kg_m2,iyy_kg_m2,izz_kg_m2,ixy_kg_m2,ixz_kg_m2,iyz_kg_m2"
    );
    // Body and principal (no stability axes without α_Ref).
    assert_eq!(out.lines().count(), 3);
    let (code, _, err) = run(&["inertia", "aircraft/f16.toml", "--axes", "stability"]);
    assert_eq!(code, 2);
    assert!(err.contains("reference angle of attack"), "{err}");
}

#[test]
fn bad_euler_angles_are_input_errors() {
    for bad in ["1,2", "1,2,x", "1,2,3ft"] {
        let (code, out, err) = run(&["inertia", "aircraft/a4-skyhawk.toml", "--euler", bad]);
        assert_eq!(code, 2, "{bad}: {err}");
        assert!(out.is_empty());
        assert!(err.contains("--euler"), "{err}");
    }
}
