//! `phugoid modes` end to end on the bundled A-4 (Durham §10.1–10.2).

use assert_cmd::Command;

fn phugoid() -> Command {
    Command::cargo_bin("phugoid").expect("binary")
}

#[test]
fn modes_table_names_the_a4_modes() {
    let out = phugoid()
        .args(["modes", "aircraft/a4-skyhawk.toml"])
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    for name in [
        "short period",
        "phugoid",
        "Dutch roll",
        "roll",
        "spiral",
        "wn_rad_s",
    ] {
        assert!(text.contains(name), "missing {name}:\n{text}");
    }
    // Short period −1.17 ± j3.06 (Durham §10.1.2), printed with 4 significant figures.
    assert!(text.contains("-1.169"), "{text}");
}

#[test]
fn modes_csv_has_stable_columns_and_book_values() {
    let out = phugoid()
        .args(["modes", "aircraft/a4-skyhawk.toml", "--format", "csv"])
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "model,mode,name,sigma_1_s,omega_d_rad_s,wn_rad_s,zeta,period_s,t_half_s,t_double_s,\
         cycles_half,cycles_double,tau_s,stability,participation"
    );
    let rows: Vec<Vec<String>> = lines
        .map(|l| {
            csv::ReaderBuilder::new()
                .has_headers(false)
                .from_reader(l.as_bytes())
                .records()
                .next()
                .unwrap()
                .unwrap()
                .iter()
                .map(str::to_string)
                .collect()
        })
        .collect();
    let find = |name: &str| rows.iter().find(|r| r[2] == name).unwrap().clone();
    let num = |r: &[String], i: usize| r[i].parse::<f64>().unwrap();
    // Table 10.1: short period t½ 0.592 s, T 2.05 s; Table 10.3: roll t½ 0.379 s, spiral
    // 92.3 s. The linearized A-4 differs from the book's printed matrices in the 3rd digit,
    // so one unit of the last printed digit is allowed.
    let sp = find("short period");
    assert!((num(&sp, 8) - 0.592).abs() < 0.002, "{sp:?}");
    assert!((num(&sp, 7) - 2.05).abs() < 0.01, "{sp:?}");
    let roll = find("roll");
    assert!((num(&roll, 8) - 0.379).abs() < 0.002, "{roll:?}");
    let spiral = find("spiral");
    assert!((num(&spiral, 8) - 92.3).abs() < 0.2, "{spiral:?}");
    assert_eq!(rows.len(), 5);
}

#[test]
fn modes_detail_tables_and_response() {
    phugoid()
        .args([
            "modes",
            "aircraft/a4-skyhawk.toml",
            "--eigenvectors",
            "--scaled",
            "--sensitivity",
            "--approximations",
        ])
        .assert()
        .success()
        .stdout(predicates::str::contains("Modal sensitivity"))
        .stdout(predicates::str::contains("eq. 10.1"))
        .stdout(predicates::str::contains("phase_deg"));
    let out = phugoid()
        .args([
            "modes",
            "aircraft/a4-skyhawk.toml",
            "--model-name",
            "longitudinal",
            "--response",
            "2",
            "--duration",
            "10",
            "--dt",
            "1",
            "--format",
            "csv",
        ])
        .assert()
        .success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(
        text.starts_with("t_s,u_ft_s,alpha_rad,q_rad_s,theta_rad\n0,1,"),
        "{text}"
    );
    assert_eq!(text.lines().count(), 12);
    // Two detail tables cannot share one CSV.
    phugoid()
        .args([
            "modes",
            "aircraft/a4-skyhawk.toml",
            "--sensitivity",
            "--eigenvectors",
            "--format",
            "csv",
        ])
        .assert()
        .code(2);
}

#[test]
fn modes_json_and_m2f2() {
    phugoid()
        .args(["modes", "aircraft/m2-f2.toml", "--format", "json"])
        .assert()
        .success()
        .stdout(predicates::str::contains("\"kind\": \"roll_spiral\""));
}

/// (model, name, σ, ω_d) of every mode in `phugoid ... --format csv`.
fn mode_rows(args: &[&str]) -> Vec<(String, String, f64, f64)> {
    let out = phugoid().args(args).assert().success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let mut rdr = csv::Reader::from_reader(text.as_bytes());
    rdr.records()
        .map(|r| {
            let r = r.unwrap();
            (
                r[0].to_string(),
                r[2].to_string(),
                r[3].parse().unwrap(),
                r[4].parse().unwrap(),
            )
        })
        .collect()
}

#[test]
fn f16_at_low_speed_is_identified_the_same_by_trim_and_modes() {
    // Issue #13 item 6: at 250 ft/s `trim --modes` listed every mode "unidentified" with "no
    // participation data" (the navigation states made the modal matrix singular), and at
    // 200 ft/s (α ≈ 20°) every lateral mode was unidentified.
    for speed in ["250ft/s", "200ft/s"] {
        let via_trim = mode_rows(&[
            "trim",
            "aircraft/f16.toml",
            "--speed",
            speed,
            "--modes",
            "--format",
            "csv",
        ]);
        let trim_flags = format!("--speed {speed}");
        let via_modes = mode_rows(&[
            "modes",
            "aircraft/f16.toml",
            "--trim",
            &trim_flags,
            "--format",
            "csv",
        ]);
        assert_eq!(
            via_trim.len(),
            via_modes.len(),
            "{via_trim:?}\n{via_modes:?}"
        );
        for (a, b) in via_trim.iter().zip(&via_modes) {
            assert_eq!((&a.0, &a.1), (&b.0, &b.1));
            assert!((a.2 - b.2).abs() <= 1e-9 * (1.0 + a.2.abs()) && (a.3 - b.3).abs() <= 1e-9);
        }
        let names: Vec<&str> = via_trim.iter().map(|r| r.1.as_str()).collect();
        for expected in ["Dutch roll", "roll", "spiral", "phugoid", "engine lag"] {
            assert!(names.contains(&expected), "{speed}: {names:?}");
        }
    }
    // At 200 ft/s the lateral modes, body axes at α ≈ 20°: the Dutch roll is the one
    // oscillation, the roll the faster real root, the spiral the slower.
    let rows = mode_rows(&[
        "modes",
        "aircraft/f16.toml",
        "--trim",
        "--speed 200ft/s",
        "--format",
        "csv",
    ]);
    let lat = |name: &str| {
        rows.iter()
            .find(|r| r.0 == "lateral" && r.1 == name)
            .unwrap()
    };
    assert!(lat("Dutch roll").3 > 1.0);
    assert!(lat("roll").2 < lat("spiral").2 && lat("spiral").2 < 0.0);
}

#[test]
fn axes_and_states_with_a_trim_are_not_ignored_silently() {
    // Issue #13 item 7: `--axes stability` with `--trim` was dropped without a word. It now
    // applies (tests/suite/stability_axes.rs) and the note says so; `--states` is noted.
    let out = phugoid()
        .args([
            "modes",
            "aircraft/f16.toml",
            "--trim",
            "--speed 502ft/s",
            "--axes",
            "stability",
            "--states",
            "velocity",
        ])
        .assert()
        .success();
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(
        err.contains("numerical linearization, stability axes"),
        "{err}"
    );
    assert!(
        err.contains("note: --states applies to derivative models"),
        "{err}"
    );
    let out = phugoid()
        .args(["modes", "aircraft/f16.toml", "--trim", "--speed 502ft/s"])
        .assert()
        .success();
    let err = String::from_utf8(out.get_output().stderr.clone()).unwrap();
    assert!(err.contains("numerical linearization, body axes"), "{err}");
    assert!(!err.contains("--states"), "{err}");
}
