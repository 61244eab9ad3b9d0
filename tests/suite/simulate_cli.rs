//! `phugoid simulate` on the command line: the examples of `--help` run, CSV columns carry
//! units, JSON has the documented shape, and bad input exits 2 with a clear message.

use crate::common::run;

#[test]
fn help_examples_run() {
    // Wide enough that clap does not wrap an example over two lines.
    let out = assert_cmd::Command::cargo_bin("phugoid")
        .unwrap()
        .env("COLUMNS", "10000")
        .args(["simulate", "--help"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let help = String::from_utf8(out.stdout).unwrap();
    let examples: Vec<&str> = help
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("phugoid simulate "))
        .collect();
    assert!(examples.len() >= 5, "{help}");
    for ex in examples {
        let words = crate::cli_ergonomics::words(ex.split(" > ").next().unwrap());
        let words: Vec<&str> = words.iter().skip(1).map(String::as_str).collect();
        let (code, out, err) = run(&words);
        assert_eq!(code, 0, "{ex}: {err}");
        assert!(!out.is_empty(), "{ex}");
    }
}

#[test]
fn csv_has_one_row_per_output_time_and_units_in_the_header() {
    let (code, out, _) = run(&[
        "simulate",
        "aircraft/nesc/sphere.toml",
        "--earth",
        "wgs84",
        "--format",
        "csv",
        "--signals",
        "altitudeMsl_ft,eulerAngle_deg_Roll",
    ]);
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "time_s,altitudeMsl_ft,eulerAngle_deg_Roll");
    assert_eq!(lines.len(), 302);
    let last: Vec<f64> = lines[301].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(last[0], 30.0);
    // NESC case 1 at 30 s: 15 598.906 (sim_01) / 15 598.904 (sim_02) ft, roll −0.1254°.
    assert!((last[1] - 15_598.905).abs() < 3e-3, "{}", last[1]);
    crate::common::assert_printed("roll", last[2], "-0.1254", 0.0);
    // --units si renames the columns.
    let (_, out, _) = run(&[
        "simulate",
        "aircraft/nesc/sphere.toml",
        "--format",
        "csv",
        "--units",
        "si",
        "--duration",
        "1s",
    ]);
    let header = out.lines().next().unwrap();
    assert!(
        header.contains("altitudeMsl_m") && header.contains("nedPosition_m_North"),
        "{header}"
    );
}

#[test]
fn json_holds_signals_termination_and_counters() {
    let (code, out, _) = run(&[
        "simulate",
        "aircraft/nesc/sphere-drag.toml",
        "--altitude",
        "1000ft",
        "--duration",
        "60s",
        "--format",
        "json",
        "--signals",
        "altitudeMsl_ft",
    ]);
    // Hitting the ground ends the run early: the data computed is written, and the exit
    // code says the run did not reach its end (issue #17).
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["termination"]["reason"], "event");
    assert_eq!(v["signals"][0]["name"], "altitudeMsl_ft");
    assert_eq!(v["signals"][0]["group"], "output");
    let h = v["signals"][0]["values"].as_array().unwrap();
    assert!(h.last().unwrap().as_f64().unwrap().abs() < 1e-6);
    assert!(v["stats"]["steps"].as_u64().unwrap() > 0);
    assert_eq!(v["warnings"][1]["kind"], "stopped_early");
}

#[test]
fn bad_input_exits_2_with_a_message() {
    for (args, needle) in [
        (vec!["--dt", "0s"], "--dt must be positive"),
        (vec!["--dt", "-1s"], "--dt must be positive"),
        (
            vec!["--duration", "1e9s", "--dt", "0.0083333s"],
            "1.200e11 output points",
        ),
        (
            vec!["--signals", "altitudeMsl_fx"],
            "did you mean `altitudeMsl_ft`",
        ),
        (vec!["--wind", "up=3"], "unknown direction `up`"),
        (vec!["--rates", "1,2"], "three comma-separated values"),
        (vec!["--rtol", "0"], "--rtol must be positive"),
    ] {
        let mut a = vec!["simulate", "aircraft/nesc/sphere.toml"];
        a.extend(args);
        let (code, _, err) = run(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(needle), "{a:?}: {err}");
    }
    let (code, _, err) = run(&["simulate", "aircraft/relaxed-stability-longitudinal.toml"]);
    assert_eq!(code, 2);
    assert!(err.contains("nothing to fly"), "{err}");
    let (code, _, err) = run(&[
        "simulate",
        "aircraft/nesc/sphere.toml",
        "--input",
        "elevator=step(1deg)",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("apply to aircraft"), "{err}");
}

/// The A-4 (Durham's derivative model as a global model) from its reference trim.
fn a4(extra: &[&str]) -> (i32, String, String) {
    let mut a = vec![
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--no-ground",
        "--duration",
        "4s",
        "--dt",
        "0.5s",
        "--format",
        "csv",
    ];
    a.extend(extra);
    run(&a)
}

fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let j = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("{name} not in {header:?}"));
    lines
        .map(|l| l.split(',').nth(j).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn an_aircraft_flies_from_its_trim_with_a_doublet() {
    let (code, out, err) = a4(&["--input", "elevator=doublet(1deg, at=1s, width=0.5s)"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("note: trimmed at V = 446.6 ft/s"), "{err}");
    let time = column(&out, "time_s");
    assert_eq!(time, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]);
    // The trim elevator, +1° from 1 s, −1° from 1.5 s, back at 2 s (right-continuous).
    let de = column(&out, "elevator_deg");
    let trim = de[0];
    let steps: Vec<f64> = de
        .iter()
        .map(|d| ((d - trim) * 1e9).round() / 1e9)
        .collect();
    assert_eq!(steps, [0.0, 0.0, 1.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    // Held trim until the doublet; the nose drops after it (positive δe is trailing edge
    // down, Durham's convention).
    let alpha = column(&out, "alpha_deg");
    assert!((alpha[1] - alpha[0]).abs() < 1e-9, "{alpha:?}");
    assert!(alpha[3] < alpha[0] - 0.1, "{alpha:?}");
}

#[test]
fn an_input_table_gives_the_same_run_as_the_shape_it_samples() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ramp.csv");
    std::fs::write(&path, "time_s,elevator_deg\n0,0\n1,0\n2,1\n").unwrap();
    let tight = ["--rtol", "1e-12", "--atol", "1e-12"];
    let (code, shaped, err) = a4(&[
        &["--input", "elevator=ramp(1deg, at=1s, duration=1s)"][..],
        &tight[..],
    ]
    .concat());
    assert_eq!(code, 0, "{err}");
    let (code, table, err) =
        a4(&[&["--input-file", path.to_str().unwrap()][..], &tight[..]].concat());
    assert_eq!(code, 0, "{err}");
    for name in ["elevator_deg", "alpha_deg", "eulerAngle_deg_Pitch"] {
        let (a, b) = (column(&shaped, name), column(&table, name));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-8, "{name}: {a:?} vs {b:?}");
        }
    }
}

#[test]
fn bad_aircraft_inputs_exit_2_with_the_name_or_line() {
    let dir = tempfile::tempdir().unwrap();
    let table = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let back = table("back.csv", "time_s,elevator_deg\n0,0\n2,1\n1,0\n");
    let no_time = table("no_time.csv", "elevator_deg\n0\n");
    let column = table("column.csv", "time_s,elevatr\n0,0\n");
    for (args, needle) in [
        (
            vec!["--input", "elevatr=step(1deg)"],
            "unknown control `elevatr`",
        ),
        (
            vec!["--input", "elevatr=step(1deg)"],
            "did you mean `elevator`",
        ),
        (
            vec!["--input", "elevator=doublet(1deg)"],
            "doublet needs width",
        ),
        (vec!["--input", "elevator=step(1ft)"], "amplitude"),
        (
            vec!["--input-file", &back],
            "line 4, column 1: time 1 s does not increase",
        ),
        (vec!["--input-file", &no_time], "no time column"),
        (vec!["--input-file", &column], "did you mean `elevator`"),
    ] {
        let (code, _, err) = a4(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    // The F-16 file has no reference condition: the trim must be given.
    let (code, _, err) = run(&["simulate", "aircraft/f16.toml"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("airspeed"), "{err}");
}

#[test]
fn a_run_that_stops_early_prints_what_it_computed_and_exits_1() {
    // The A-4's reference trim is at sea level: the doublet puts it into the ground.
    let (code, out, err) = run(&[
        "simulate",
        "aircraft/a4-skyhawk.toml",
        "--duration",
        "20s",
        "--dt",
        "0.5s",
        "--format",
        "csv",
        "--input",
        "elevator=doublet(1deg, at=1s, width=0.5s)",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("ground contact"), "{err}");
    let time = column(&out, "time_s");
    assert!(time.len() > 3 && *time.last().unwrap() < 20.0, "{time:?}");
    let h = column(&out, "altitudeMsl_ft");
    assert!(h.last().unwrap().abs() < 1e-6, "{h:?}");
}

#[test]
fn table_summarizes_peaks_steps_and_why_it_stopped() {
    let (code, out, _) = run(&[
        "simulate",
        "aircraft/nesc/cannonball-east.toml",
        "--earth",
        "wgs84",
        "--signals",
        "altitudeMsl_ft",
    ]);
    assert_eq!(code, 0);
    for needle in [
        "steps taken",
        "steps rejected",
        "stopped because",
        "reached the final time",
        "altitudeMsl_ft",
        "t_max_s",
    ] {
        assert!(out.contains(needle), "{needle}: {out}");
    }
}

#[test]
fn leaving_a_tables_data_is_reported_once_with_the_time() {
    // The F-16's tables extrapolate linearly (Stevens & Lewis's own code does): a 40°
    // elevator step is outside the ±24° of the CX table's elevator input from the step on.
    let (code, _, err) = run(&[
        "simulate",
        "aircraft/f16.toml",
        "--trim",
        "--speed 502ft/s --altitude 10000ft",
        "--input",
        "elevator=step(40deg, at=1s)",
        "--duration",
        "2s",
        "--dt",
        "0.5s",
        "--format",
        "csv",
        "--no-ground",
    ]);
    assert_eq!(code, 0, "{err}");
    let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning:")).collect();
    assert_eq!(warnings.len(), 1, "{err}");
    assert!(
        warnings[0].contains("from t = 1 s") && warnings[0].contains("table `CX` is 39.3440"),
        "{err}"
    );
    // A small doublet stays inside every table.
    let (code, _, err) = run(&[
        "simulate",
        "aircraft/f16.toml",
        "--trim",
        "--speed 502ft/s --altitude 10000ft",
        "--input",
        "elevator=doublet(1deg, at=1s, width=0.5s)",
        "--duration",
        "3s",
        "--no-ground",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning:"), "{err}");
}
