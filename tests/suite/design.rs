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
        (vec!["--q", "alpha=1"], 2, "--lqr or --place"),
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

/// A fresh path in the temporary directory.
fn temp(name: &str) -> std::path::PathBuf {
    let p = std::env::temp_dir().join(format!("phugoid-design-{}-{name}", std::process::id()));
    let _ = std::fs::remove_file(&p);
    p
}

fn eigenvalues(v: &serde_json::Value) -> Vec<(f64, f64)> {
    let list = v["closed_loop"]["eigenvalues"]
        .as_array()
        .or_else(|| v["models"][0]["analysis"]["eigenvalues"].as_array())
        .unwrap_or_else(|| panic!("no eigenvalues in {v}"));
    let mut out: Vec<(f64, f64)> = list
        .iter()
        .map(|p| (p["re"].as_f64().unwrap(), p["im"].as_f64().unwrap()))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    out
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

/// Every root of `want` is within `tol` (relative) of a root of `got`, and vice versa.
#[track_caller]
fn same_roots(want: &[(f64, f64)], got: &[(f64, f64)], tol: f64) {
    assert_eq!(want.len(), got.len(), "{want:?} vs {got:?}");
    for w in want {
        let near = got.iter().any(|g| {
            let d = ((w.0 - g.0).powi(2) + (w.1 - g.1).powi(2)).sqrt();
            d <= tol * (w.0.hypot(w.1)).max(1e-3)
        });
        assert!(near, "{w:?} not in {got:?}");
    }
}

/// The modes of the law file read back with --law FILE equal the closed-loop modes the
/// design printed: the file carries every digit of the gains.
#[track_caller]
fn round_trip(file: &str, design: &[&str], name: &str) -> serde_json::Value {
    let law = temp(name);
    let law_s = law.to_str().unwrap();
    let mut args = vec!["design", file];
    args.extend_from_slice(design);
    args.extend_from_slice(&["--write-law", law_s, "--format", "json"]);
    let d = json(&args);
    let text = std::fs::read_to_string(&law).unwrap();
    assert!(text.contains("convention = \"u = K y + r\""), "{text}");
    assert!(
        text.contains("source = \"phugoid design: phugoid design "),
        "{text}"
    );
    let model = d["model"].as_str().unwrap().to_string();
    let m = json(&[
        "modes",
        file,
        "--model-name",
        &model,
        "--law",
        law_s,
        "--format",
        "json",
    ]);
    same_roots(&eigenvalues(&d), &eigenvalues(&m), 1e-12);
    let _ = std::fs::remove_file(&law);
    d
}

#[test]
fn placed_poles_are_reached_and_the_law_file_reads_back() {
    // SISO (Ackermann), relaxed-stability airplane: all four poles.
    let want = [(-2.0, 2.0), (-2.0, -2.0), (-0.5, 0.0), (-0.1, 0.0)];
    let d = round_trip(
        "aircraft/relaxed-stability-longitudinal.toml",
        &["--place", "--poles", "-2+2j,-2-2j,-0.5,-0.1"],
        "siso.toml",
    );
    assert_eq!(d["place"]["method"], "ackermann");
    same_roots(&want, &eigenvalues(&d), 1e-10);
    // Two inputs (KNV), relaxed-stability lateral model.
    let want = [(-2.0, 2.0), (-2.0, -2.0), (-3.5, 0.0), (-0.05, 0.0)];
    let d = round_trip(
        "aircraft/relaxed-stability-lateral.toml",
        &["--place", "--poles", "-2-2j, -3.5, -2+2j, -0.05"],
        "mimo.toml",
    );
    assert_eq!(d["place"]["method"], "knv0");
    assert_eq!(d["inputs"].as_array().unwrap().len(), 2);
    same_roots(&want, &eigenvalues(&d), 1e-10);
    // The LQR law too.
    round_trip(
        "aircraft/a4-skyhawk.toml",
        &["--lqr", "--q", "alpha=10,q=1", "--r", "elevator=1"],
        "lqr.toml",
    );
}

#[test]
fn problem_12_1b_alpha_and_q_to_elevator_reach_minus_2_plus_minus_2j() {
    // Durham ch. 12 problem 1(b): two gains, one complex pair: two real equations, exact.
    let d = round_trip(
        "aircraft/relaxed-stability-longitudinal.toml",
        &[
            "--place",
            "--poles",
            "-2+2j,-2-2j",
            "--measure",
            "alpha,q",
            "--inputs",
            "elevator",
        ],
        "p12_1.toml",
    );
    let o = &d["output_feedback"];
    assert_eq!(o["solution"], "exact", "{o}");
    let roots = eigenvalues(&d);
    for w in [(-2.0, 2.0), (-2.0, -2.0)] {
        assert!(
            roots
                .iter()
                .any(|r| (r.0 - w.0).abs() < 1e-10 && (r.1 - w.1).abs() < 1e-10),
            "{w:?} not in {roots:?}"
        );
    }
    // The law is on alpha and q only.
    let law = d["feedback"][0].as_str().unwrap();
    assert!(law.starts_with("elevator = ") && law.contains("*alpha") && law.contains("*q"));
    assert!(!law.contains("*V") && !law.contains("*theta"), "{law}");
    // One gain cannot place a complex pair: least squares, said so.
    let d = json(&[
        "design",
        "aircraft/relaxed-stability-longitudinal.toml",
        "--place",
        "--poles",
        "-2+2j,-2-2j",
        "--measure",
        "q",
        "--format",
        "json",
    ]);
    assert_eq!(d["output_feedback"]["solution"], "least squares");
}

#[test]
fn problem_12_2b_yaw_damper_gives_dutch_roll_zeta_0_7() {
    // Durham ch. 12 problem 2(b): rudder from r and beta, the Dutch roll moved to ζ = 0.7 at
    // its open-loop natural frequency.
    let open = json(&[
        "modes",
        "aircraft/relaxed-stability-lateral.toml",
        "--format",
        "json",
    ]);
    let dr = open["models"][0]["analysis"]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["kind"] == "dutch_roll")
        .expect("a Dutch roll")
        .clone();
    let wn = dr["metrics"]["wn"].as_f64().unwrap();
    let (re, im) = (-0.7 * wn, wn * (1.0f64 - 0.49).sqrt());
    let poles = format!("{re}+{im}j,{re}-{im}j");
    let d = round_trip(
        "aircraft/relaxed-stability-lateral.toml",
        &[
            "--place",
            "--poles",
            &poles,
            "--measure",
            "r,beta",
            "--inputs",
            "rudder",
        ],
        "p12_2.toml",
    );
    assert_eq!(d["output_feedback"]["solution"], "exact");
    let modes = d["closed_loop"]["modes"].as_array().unwrap();
    let dr = modes
        .iter()
        .find(|m| m["kind"] == "dutch_roll")
        .expect("the Dutch roll stays a Dutch roll");
    let zeta = dr["metrics"]["zeta"].as_f64().unwrap();
    assert!((zeta - 0.7).abs() < 1e-10, "{zeta}");
}

#[test]
fn placement_errors() {
    let dir = temp("uncontrollable.toml");
    std::fs::write(
        &dir,
        "name = \"uncontrollable\"\nunits = \"imperial\"\n[state_space.long]\n\
         states = [\"alpha\", \"q\"]\nstate_units = [\"rad\", \"rad/s\"]\n\
         inputs = [\"elevator\"]\ninput_units = [\"deg\"]\n\
         A = [[-0.5, 0.0], [0.0, -2.0]]\nB = [[0.0], [1.0]]\n",
    )
    .unwrap();
    let (code, _, err) = run(&[
        "design",
        dir.to_str().unwrap(),
        "--place",
        "--poles",
        "-1,-3",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("not controllable") && err.contains("λ = -0.5000"),
        "{err}"
    );
    let _ = std::fs::remove_file(&dir);
    let long = "aircraft/relaxed-stability-longitudinal.toml";
    for (args, code_expected, msg) in [
        (
            vec!["--place", "--poles", "-2+2j,-2-1j,-1,-3"],
            2,
            "conjugate",
        ),
        (vec!["--place", "--poles", "-2+2j,-2-2j"], 2, "places all 4"),
        (
            vec!["--place", "--poles", "-2+2k,-2-2j,-1,-3"],
            2,
            "not a complex number",
        ),
        (vec!["--place"], 2, "--poles"),
        (
            vec!["--place", "--poles", "-1,-2,-3,-4", "--inputs", "rudder"],
            2,
            "no model has",
        ),
        (
            vec!["--place", "--poles", "-1", "--measure", "alfa"],
            2,
            "no model has",
        ),
        (vec!["--lqr", "--poles", "-1"], 2, "go with --place"),
        (
            vec!["--place", "--poles", "-1,-2,-3,-4", "--r", "elevator=1"],
            2,
            "go with --lqr",
        ),
        (
            vec!["--place", "--poles", "-1,-2,-3,-4", "--write-law", long],
            2,
            "refusing",
        ),
        (
            vec![
                "--place",
                "--poles",
                "-1,-2,-3,-4",
                "--write-law",
                "x.toml",
                "--law-name",
                "a b",
            ],
            2,
            "--law-name",
        ),
    ] {
        let mut v = vec!["design", long];
        v.extend(args.iter().copied());
        let (code, _, err) = run(&v);
        assert_eq!(code, code_expected, "{args:?}: {err}");
        assert!(err.contains(msg), "{args:?}: {err}");
    }
    // Output feedback is single-input; an existing law file needs --force.
    let lat = "aircraft/relaxed-stability-lateral.toml";
    let (code, _, err) = run(&["design", lat, "--place", "--poles", "-1", "--measure", "r"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("one input"), "{err}");
    let law = temp("exists.toml");
    std::fs::write(&law, "").unwrap();
    let args = [
        "design",
        long,
        "--place",
        "--poles",
        "-1,-2,-3,-4",
        "--write-law",
    ];
    let (code, _, err) = run(&[&args[..], &[law.to_str().unwrap()]].concat());
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--force"), "{err}");
    let (code, _, err) = run(&[&args[..], &[law.to_str().unwrap(), "--force"]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::read_to_string(&law)
            .unwrap()
            .contains("[control_law.place]")
    );
    let _ = std::fs::remove_file(&law);
}
