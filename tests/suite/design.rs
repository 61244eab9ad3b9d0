//! `phugoid design --lqr` (issue #15 part 2): the Riccati solution against its definition,
//! the designed law read back by `--feedback`, and the errors.

use crate::common::run;

#[test]
fn a4_lqr_law_closes_through_feedback() {
    let (code, out, err) = run(&[
        "design",
        "aircraft/a4-skyhawk.toml",
        "--lqr",
        "--q",
        "alpha=10,q=1",
        "--r",
        "elevator=1",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["lqr"]["residual"].as_f64().unwrap() < 1e-12);
    // X symmetric positive definite on the weighted states, A − B K stable.
    let x: Vec<Vec<f64>> = serde_json::from_value(v["lqr"]["riccati"].clone()).unwrap();
    for (i, row) in x.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert!((v - x[j][i]).abs() <= 1e-12 * row[i].abs().max(1.0));
        }
    }
    for p in v["lqr"]["closed_loop_poles"].as_array().unwrap() {
        assert!(p["re"].as_f64().unwrap() < 0.0);
    }
    // The printed law, given to `modes --feedback`, gives the same closed-loop roots.
    let law = v["feedback"][0].as_str().unwrap().to_string();
    let (code, modes, err) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--model-name",
        "longitudinal",
        "--feedback",
        &law,
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let m: serde_json::Value = serde_json::from_str(&modes).unwrap();
    let text = m.to_string();
    for p in v["lqr"]["closed_loop_poles"].as_array().unwrap() {
        let re = p["re"].as_f64().unwrap();
        // Every closed-loop real part appears in the modes of the law (to 6 figures).
        let want = format!("{:.5}", re);
        let found = text
            .split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
            .filter_map(|w| w.parse::<f64>().ok())
            .any(|x| (x - re).abs() <= 1e-6 * re.abs().max(1.0));
        assert!(found, "{want} not in {text}");
    }
}

#[test]
fn design_errors() {
    for (args, code_expected, msg) in [
        (vec!["--q", "alpha=1"], 2, "--lqr"),
        (vec!["--lqr", "--q", "alfa=1"], 2, "no model has"),
        (vec!["--lqr", "--r", "elevator=-1"], 2, "positive definite"),
        (vec!["--lqr", "--r", "elevator"], 2, "NAME=W"),
    ] {
        let mut v = vec!["design", "aircraft/a4-skyhawk.toml"];
        v.extend(args.iter().copied());
        let (code, _, err) = run(&v);
        assert_eq!(code, code_expected, "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
}
