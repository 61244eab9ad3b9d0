//! `phugoid table`: interpolation and polynomial fits of tabular aerodynamic data (Durham §6.5,
//! ch. 6 problems 3–4) checked by hand, against numpy (tests/crosscheck/table_fit.py, whose
//! printed digits set the tolerances), against Stevens & Lewis's own table routines (the F-16
//! point checks) and against the nonlinear model's table objects.

use crate::common::{assert_printed, repo_path, run};
use phugoid::tables::Edge;
use phugoid::tables::data::{Layout, read_table_file};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let mut all = vec!["table"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--format", "json"]);
    let (code, out, err) = run(&all);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

const P63: &str = "tables/durham-problem-6-3.csv";
const P64: &str = "tables/durham-problem-6-4.csv";

#[test]
fn problem_6_3a_linear_interpolation() {
    // α = 12° lies in [10°, 15°]: C_D = 0.045 + (12 − 10)/(15 − 10)·(0.059 − 0.045)
    // = 0.045 + 0.4·0.014 = 0.0506 (numpy.interp: 0.0506). Part (c)'s per-interval line
    // C_1 + C_2 α on [10°, 15°]: C_2 = 0.014/5 = 0.0028, C_1 = 0.045 − 0.028 = 0.017,
    // C_D(12°) = 0.017 + 0.0336 = 0.0506: the same number.
    let doc = json(&[P63, "--at", "alpha=12deg"]);
    // 12deg in a table in deg is 12 exactly (no round trip through radians).
    assert_eq!(nums(&doc["points"][0]["at"]), [12.0]);
    let v = nums(&doc["points"][0]["values"])[0];
    assert!((v - 0.0506).abs() < 1e-15, "{v}");
    // Bare numbers are in the file's unit (deg); 0.2094395rad ≈ 12.000002°.
    let doc = json(&[P63, "--at", "alpha=12", "--at", "alpha=0.20943951rad"]);
    assert_eq!(nums(&doc["points"][0]["values"])[0], v);
    assert!((nums(&doc["points"][1]["values"])[0] - 0.0506).abs() < 1e-9);
}

#[test]
fn problem_6_3b_quadratic_least_squares_against_numpy() {
    // numpy.polyfit(alpha, CD, 2)[::-1] as table_fit.py prints it (13 significant digits).
    let doc = json(&[P63, "--fit", "polynomial:2", "--at", "alpha=12deg"]);
    let fit = &doc["fits"][0];
    let c = nums(&fit["coefficients"]);
    assert_printed("K1", c[0], "3.578571428571e-02", 0.0);
    assert_printed("K2", c[1], "-4.690476190476e-04", 0.0);
    assert_printed("K3", c[2], "1.252380952381e-04", 0.0);
    let r = nums(&fit["residuals"]);
    let numpy_r = [
        "2.738095238095e-03",
        "-3.785714285714e-03",
        "-1.571428571429e-03",
        "1.380952380952e-03",
        "2.071428571429e-03",
        "5.000000000000e-04",
        "-1.333333333333e-03",
    ];
    for (ours, np) in r.iter().zip(numpy_r) {
        assert_printed("residual", *ours, np, 0.0);
    }
    let scalar = |k: &str| fit[k].as_f64().unwrap();
    assert_printed("rms", scalar("rms_residual"), "2.155518151954e-03", 0.0);
    assert_printed("max", scalar("max_abs_residual"), "3.785714285714e-03", 0.0);
    // C_D(12°) from the quadratic, the number part (b) asks for.
    let at12 = nums(&doc["points"][0]["fit"])[0];
    assert_printed("p(12)", at12, "4.819142857143e-02", 0.0);
    assert_eq!(
        fit["coefficient_names"],
        serde_json::json!(["c0", "c1_per_deg", "c2_per_deg2"])
    );
}

#[test]
fn linear_and_cubic_fits_against_numpy() {
    let doc = json(&[P63, "--fit", "polynomial:1"]);
    let c = nums(&doc["fits"][0]["coefficients"]);
    assert_printed("c0", c[0], "3.578571428571e-02", 0.0);
    assert_printed("c1", c[1], "2.035714285714e-03", 0.0);
    let doc = json(&[P63, "--fit", "polynomial:3"]);
    let f = &doc["fits"][0];
    let c = nums(&f["coefficients"]);
    assert_printed("c0", c[0], "3.378571428571e-02", 0.0);
    // The exact c1 = −8.0238095238095…e−4 lies 4.8e−17 from this rounding's midpoint: allow
    // the round-off of either fit (~1e−17) beyond half a unit of the printed digit.
    assert_printed("c1", c[1], "-8.023809523810e-04", 2e-17);
    assert_printed("c2", c[2], "2.052380952381e-04", 0.0);
    assert_printed("c3", c[3], "-2.666666666667e-06", 0.0);
    let rms = f["rms_residual"].as_f64().unwrap();
    assert_printed("rms", rms, "1.103488592977e-03", 0.0);
    let at12 = nums(&doc["fits"][0]["fitted"]);
    assert_printed("p(10)", at12[3], "4.361904761905e-02", 0.0);
}

#[test]
fn problem_6_4_bilinear_in_alpha_and_mach() {
    // At M = 0.7: 0.035 + (8 − 5)/5·(0.045 − 0.035) = 0.041; at M = 0.8:
    // 0.038 + 0.6·(0.049 − 0.038) = 0.0446; at M = 0.72: 0.041 + 0.2·(0.0446 − 0.041) = 0.04172.
    let doc = json(&[P64, "--at", "alpha=8deg,mach=0.72"]);
    assert_eq!(doc["inputs"][0]["name"], "mach");
    let v = nums(&doc["points"][0]["values"])[0];
    assert!((v - 0.04172).abs() < 1e-15, "{v}");
    // Part (b): inside the cell [5°, 10°] × [0.7, 0.8] the interpolant is
    // C_1 + C_2 α + C_3 M + C_4 α M, with numpy.linalg.solve through the corners:
    // C_1 = 0.011, C_2 = 6e-4, C_3 = 0.02, C_4 = 2e-3.
    let k = [0.011, 6e-4, 0.02, 2e-3];
    let doc = json(&[P64, "--at", "alpha=5.5,6,9.5,mach=0.71,0.75,0.79"]);
    let points = doc["points"].as_array().unwrap();
    assert_eq!(points.len(), 9);
    for p in points {
        let at = nums(&p["at"]);
        let (m, a) = (at[0], at[1]);
        let expected = k[0] + k[1] * a + k[2] * m + k[3] * a * m;
        let ours = nums(&p["values"])[0];
        assert!(
            (ours - expected).abs() < 1e-15,
            "{at:?}: {ours} vs {expected}"
        );
    }
}

/// `--at` text listing full-precision values (Rust's `{}` of an f64 round-trips).
fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn rows(path: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(repo_path(path)).expect("csv");
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            l.split(',')
                .map(|c| c.trim().parse().expect("num"))
                .collect()
        })
        .collect()
}

fn distinct(rows: &[Vec<f64>], k: usize) -> Vec<f64> {
    let mut v: Vec<f64> = rows.iter().map(|r| r[k]).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

#[test]
fn f16_cm_matches_stevens_and_lewis_routines_inside_and_beyond_the_table() {
    // tests/data/f16/pointchecks/cm.csv: the book's Fortran CM routine on a 20 × 20 grid of
    // α ∈ [−10°, 45°], δe ∈ [−25°, 25°] (beyond ±24°: linear extrapolation).
    let pc = rows("tests/data/f16/pointchecks/cm.csv");
    let (alphas, des) = (distinct(&pc, 0), distinct(&pc, 1));
    let at = format!("alpha={},de={}", list(&alphas), list(&des));
    let (code, out, err) = run(&[
        "table",
        "aircraft/f16/CM_alpha_de.csv",
        "--at",
        &at,
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    // δe = ±25° lies outside −24…24: one warning for that input, none for α.
    assert!(
        err.contains("warning: de = -25 deg (and 39 more points) lies outside"),
        "{err}"
    );
    assert!(!err.contains("alpha ="), "{err}");
    // CSV numbers round-trip exactly (Rust's shortest representation; serde_json's reader
    // does not promise that).
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("de_deg,alpha_deg,value,outside"));
    let mut n = 0;
    for line in lines {
        let c: Vec<&str> = line.split(',').collect();
        let (de, alpha, ours): (f64, f64, f64) = (
            c[0].parse().unwrap(),
            c[1].parse().unwrap(),
            c[2].parse().unwrap(),
        );
        assert_eq!(c[3] == "de", de.abs() > 24.0, "{line}");
        let row = pc
            .iter()
            .find(|r| r[0] == alpha && r[1] == de)
            .unwrap_or_else(|| panic!("no point check at {line}"));
        assert!(
            (ours - row[2]).abs() <= 1e-12 * (1.0 + row[2].abs()),
            "Cm at {line}: point check {}",
            row[2]
        );
        n += 1;
    }
    assert_eq!(n, 400);
}

#[test]
fn f16_damping_rows_match_the_point_checks() {
    // Named rows (CXq … Cnp) over α, as the nonlinear model reads them with `row = "NAME"`.
    let pc = rows("tests/data/f16/pointchecks/damp.csv");
    let alphas: Vec<f64> = pc.iter().map(|r| r[0]).collect();
    let doc = json(&[
        "aircraft/f16/damp_3rdEd_Morelli_corrected.csv",
        "--at",
        &format!("alpha={}", list(&alphas)),
    ]);
    assert_eq!(doc["layout"], "named-rows");
    for (p, r) in doc["points"].as_array().unwrap().iter().zip(&pc) {
        for (ours, check) in nums(&p["values"]).iter().zip(&r[1..]) {
            assert!((ours - check).abs() <= 1e-12 * (1.0 + check.abs()));
        }
    }
}

#[test]
fn the_cli_reads_the_same_tables_as_the_nonlinear_model() {
    let ac = phugoid::aircraft::load(&repo_path("aircraft/f16.toml")).expect("f16");
    let nl = ac.nonlinear.expect("nonlinear");
    let phugoid::aero::AeroModel::BuildUp(b) = &nl.aero else {
        panic!("build-up expected");
    };
    let model = |name: &str| {
        &b.tables()
            .iter()
            .find(|t| t.table.name == name)
            .expect("table")
            .table
    };
    for (file, name) in [("CM_alpha_de.csv", "Cm"), ("CX_alpha_de.csv", "CX")] {
        let text = std::fs::read_to_string(repo_path(&format!("aircraft/f16/{file}"))).unwrap();
        let f = read_table_file(&text, Edge::Linear).unwrap();
        assert_eq!(f.layout, Layout::Grid);
        let (ours, theirs) = (&f.series[0], model(name));
        assert_eq!(ours.breakpoints, theirs.breakpoints);
        assert_eq!(ours.values, theirs.values);
        assert_eq!(ours.edge, theirs.edge);
        // Same interpolation code: identical bits inside and outside the breakpoints.
        for x in [[-5.0, 12.0], [30.0, 50.0], [0.1, -12.3]] {
            assert_eq!(ours.eval(&x).unwrap(), theirs.eval(&x).unwrap());
        }
    }
    let text = std::fs::read_to_string(repo_path("aircraft/f16/CZ0_alpha.csv")).unwrap();
    let f = read_table_file(&text, Edge::Linear).unwrap();
    assert_eq!(f.series[0].values, model("CZ0").values);
}

#[test]
fn edge_policies_and_warnings() {
    // α = 30° beyond 25°: linear extends the last cell, 0.077 + (30 − 20)/5·0.024 = 0.125.
    let (code, out, err) = run(&["table", P63, "--at", "alpha=30", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, "alpha_deg,CD,outside\n30,0.125,alpha\n");
    assert!(err.contains("extrapolated linearly"), "{err}");
    let (code, out, err) = run(&[
        "table", P63, "--at", "alpha=30", "--edge", "clamp", "--format", "csv",
    ]);
    assert_eq!(code, 0);
    assert_eq!(out, "alpha_deg,CD,outside\n30,0.101,alpha\n");
    assert!(err.contains("held at the end value"), "{err}");
    let (code, _, err) = run(&["table", P63, "--at", "alpha=30", "--edge", "error"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("outside the breakpoints"), "{err}");
}

fn write_temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("phugoid-table-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn malformed_files_are_located_and_exit_2() {
    for (name, text, at) in [
        ("nonnumeric.csv", "alpha_deg,CD\n0,0.1\n5,abc\n", ":3:3:"),
        ("ragged.csv", "alpha_deg,CD\n0,0.1\n5\n", ":3:1:"),
        (
            "order.csv",
            "# x\nalpha_deg,CD\n0,0.1\n10,0.2\n5,0.3\n",
            ":5:1:",
        ),
        ("grid.csv", "m\\a_deg,0,5,5\n1,1,2,3\n", ":1:13:"),
    ] {
        let p = write_temp(name, text);
        let path = p.to_str().unwrap();
        let (code, _, err) = run(&["table", path, "--at", "alpha=1"]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(&format!("{path}{at}")), "{name}: {err}");
    }
    // Too few points for the order: 7 points, order 7 needs 8.
    let (code, _, err) = run(&["table", P63, "--fit", "polynomial:7"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("needs at least 8 points, the data have 7"),
        "{err}"
    );
    let (code, _, err) = run(&["table", P64, "--fit", "polynomial:1"]);
    assert_eq!(code, 2);
    assert!(err.contains("2-D table"), "{err}");
    let (code, _, err) = run(&["table", P64, "--at", "alpha=8"]);
    assert_eq!(code, 2);
    assert!(err.contains("give a value for mach"), "{err}");
    let (code, _, err) = run(&["table", P64, "--at", "alpah=8,mach=0.7"]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean `alpha`"), "{err}");
    let (code, _, err) = run(&["table", P64, "--at", "alpha=8ft,mach=0.7"]);
    assert_eq!(code, 2, "{err}");
}
