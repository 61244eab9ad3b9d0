//! `phugoid transfer` end to end: exit codes, CSV column names and JSON shapes
//! (docs/output.md), and the book's numbers through the command line.

use crate::common::{assert_printed, run};

fn csv_rows(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    (header, rows)
}

const BOOK: &str = "tests/data/transfer/a4-book-elevator-lift.toml";

#[test]
fn table_lists_all_eight_longitudinal_transfer_functions() {
    let (code, out, err) = run(&["transfer", BOOK, "--model-name", "longitudinal"]);
    assert_eq!(code, 0, "{err}");
    for pair in [
        "u/throttle",
        "u/elevator",
        "alpha/throttle",
        "alpha/elevator",
        "q/throttle",
        "q/elevator",
        "theta/throttle",
        "theta/elevator",
    ] {
        assert!(out.contains(pair), "{pair} missing:\n{out}");
    }
    // Eq. 10.3's u/δT = 20.5 s (s + 1.17 ± j3.06) and the cancellation naming the mode.
    assert!(out.contains("20.50 s (s + 1.168 ± j3.059)"), "{out}");
    assert!(
        out.contains("short period (1)") && out.contains("cancels"),
        "{out}"
    );
    let (code, out, _) = run(&[
        "transfer",
        BOOK,
        "--model-name",
        "longitudinal",
        "--quadratic",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("(s^2 + 2.337 s + 10.72)"), "{out}");
}

#[test]
fn csv_has_one_row_per_coefficient_and_root() {
    let (code, out, err) = run(&[
        "transfer", BOOK, "--input", "elevator", "--output", "theta", "--format", "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let (header, rows) = csv_rows(&out);
    assert_eq!(
        header,
        [
            "model",
            "input",
            "input_unit",
            "output",
            "output_unit",
            "time_unit",
            "item",
            "index",
            "re",
            "im"
        ]
    );
    let get = |item: &str, index: &str| -> f64 {
        rows.iter()
            .find(|r| r[6] == item && r[7] == index)
            .unwrap_or_else(|| panic!("{item} {index}"))[8]
            .parse()
            .unwrap()
    };
    // θ/δe = −12.8 s² − 11.5 s − 0.162 (eq. 10.3), d(s) constant 0.0993.
    assert_printed("theta/de s^2", get("numerator", "2"), "-12.8", 0.0);
    assert_printed("theta/de s^1", get("numerator", "1"), "-11.5", 0.0);
    assert_printed("theta/de s^0", get("numerator", "0"), "-0.162", 0.0);
    assert_printed("d(0)", get("denominator", "0"), "0.0993", 0.0);
    assert!(rows.iter().filter(|r| r[6] == "zero").count() == 2);
    assert!(rows.iter().filter(|r| r[6] == "pole").count() == 4);
}

#[test]
fn steady_states_of_10_1_5() {
    let (code, out, err) = run(&[
        "transfer",
        BOOK,
        "--input",
        "throttle",
        "--steady-state",
        "0.1",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let (header, rows) = csv_rows(&out);
    assert_eq!(header[6], "value");
    let theta: f64 = rows.iter().find(|r| r[4] == "theta").unwrap()[6]
        .parse()
        .unwrap();
    assert!((theta - 0.1 * 11200.0 / 17578.0).abs() < 1e-9);
    let (code, out, err) = run(&[
        "transfer",
        BOOK,
        "--input",
        "elevator",
        "--steady-state",
        "-1deg",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let ss = &v["models"][0]["steady_states"][0];
    assert!((ss["step"].as_f64().unwrap() + 1f64.to_radians()).abs() < 1e-15);
    let alpha = ss["values"][1]["value"].as_f64().unwrap();
    assert!((alpha - 0.5 / 0.38 * 1f64.to_radians()).abs() < 1e-12);
}

#[test]
fn lateral_steady_state_warns_10_2_5() {
    let (code, _, err) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "aileron",
        "--steady-state",
        "1deg",
    ]);
    assert_eq!(code, 0);
    assert!(err.contains("warning:") && err.contains("10.2.5"), "{err}");
}

/// Bode, margins and step response through the CLI, by value: python-control and scipy on
/// the model `phugoid linearize` prints (tests/crosscheck/transfer_cli_values.py): θ/δe at
/// 0.01, 1, 100 rad/s is 5.3098194384 dB ∠−145.2084261509°, 4.4352936958 dB
/// ∠127.3888580857° (−232.611… unwrapped), −57.8368500131 dB ∠0.8758994720° (−359.124…);
/// the loop −θ/δe has PM 40.6092198624° at 4.3467795254 rad/s and no phase crossover; a
/// −1° step gives θ = 0.018500281118, 0.039071326179 rad and γ = 0.002134850007,
/// 0.011683581176 rad at 0.5 and 1 s.
#[test]
fn bode_margins_and_response_values() {
    let value = |row: &[String], i: usize| -> f64 { row[i].parse().unwrap() };
    let (code, out, err) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator",
        "--output",
        "theta",
        "--bode",
        "--freq-min",
        "0.01",
        "--freq-max",
        "100",
        "--points",
        "5",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let (header, rows) = csv_rows(&out);
    assert_eq!(
        header,
        [
            "model",
            "input",
            "output",
            "freq_rad_s",
            "mag_db",
            "phase_deg"
        ]
    );
    assert_eq!(rows.len(), 5);
    for (i, w, mag, phase) in [
        (0, 0.01, 5.3098194384, -145.2084261509),
        (2, 1.0, 4.4352936958, 127.3888580857 - 360.0),
        (4, 100.0, -57.8368500131, 0.8758994720 - 360.0),
    ] {
        assert!((value(&rows[i], 3) - w).abs() < 1e-12 * w);
        assert!((value(&rows[i], 4) - mag).abs() < 1e-9, "{:?}", rows[i]);
        assert!((value(&rows[i], 5) - phase).abs() < 1e-9, "{:?}", rows[i]);
    }
    let (code, out, _) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator",
        "--output",
        "theta",
        "--margins",
        "--loop-gain",
        "-1",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0);
    let (header, rows) = csv_rows(&out);
    assert_eq!(
        header.join(","),
        "model,input,output,loop_gain,gain_margin_db,phase_crossover_rad_s,phase_margin_deg,gain_crossover_rad_s,closed_loop,rhp_poles_open_loop,rhp_poles_closed_loop,encirclements"
    );
    assert_eq!(rows.len(), 1);
    let r = &rows[0];
    assert_eq!((r[4].as_str(), r[5].as_str()), ("", ""), "{r:?}");
    assert!((value(r, 6) - 40.6092198624).abs() < 1e-8, "{r:?}");
    assert!((value(r, 7) - 4.3467795254).abs() < 1e-8, "{r:?}");
    assert_eq!(&r[8..], ["stable", "0", "0", "0"]);
    let (code, out, err) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator",
        "--output",
        "theta,nz,gamma",
        "--response",
        "step",
        "--amplitude",
        "-1deg",
        "--duration",
        "1",
        "--dt",
        "0.5",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let (header, rows) = csv_rows(&out);
    assert_eq!(
        header,
        ["t_s", "elevator_rad", "theta_rad", "nz", "gamma_rad"]
    );
    assert_eq!(rows.len(), 3);
    for (i, theta, gamma) in [
        (1, 0.018500281118, 0.002134850007),
        (2, 0.039071326179, 0.011683581176),
    ] {
        assert!((value(&rows[i], 1) + 1f64.to_radians()).abs() < 1e-15);
        assert!((value(&rows[i], 2) - theta).abs() < 1e-11, "{:?}", rows[i]);
        assert!((value(&rows[i], 4) - gamma).abs() < 1e-11, "{:?}", rows[i]);
    }
    // n_z at t = 0 is the feedthrough −(V/g)·Z_δe·δe = −(V/g)·B_α·δe (no state yet):
    // V = Mach 0.4 × 340.294 m/s (USSA 1976 sea level) = 446.580 ft/s, g = 32.17405 ft/s²,
    // B_α = −0.0907270615 /s (the linearize output) → −0.0219790 for −1°.
    let nz0 = value(&rows[0], 3);
    let v = 0.4 * 340.294 / 0.3048;
    let by_hand = -(v / (9.80665 / 0.3048)) * -0.09072706149497399 * -1f64.to_radians();
    assert!(
        (nz0 - by_hand).abs() < 1e-5 * by_hand.abs(),
        "{nz0} vs {by_hand}"
    );
}

#[test]
fn response_from_a_csv_of_inputs_with_limits() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("doublet.csv");
    std::fs::write(&path, "t,elevator\n0,0.05\n0.5,0.05\n1.0,-0.05\n1.5,0\n").unwrap();
    let (code, out, err) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator",
        "--output",
        "q",
        "--response",
        path.to_str().unwrap(),
        "--limit",
        "elevator=-0.02:0.02",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("limits"), "{err}");
    let (_, rows) = csv_rows(&out);
    assert_eq!(rows[0][1], "0.02");
    assert_eq!(rows[2][1], "-0.02");
}

#[test]
fn m2f2_ari_through_the_cli() {
    let (code, out, err) = run(&[
        "transfer",
        "aircraft/m2-f2.toml",
        "--combine",
        "ari=aileron-0.423*rudder",
        "--input",
        "ari",
        "--output",
        "p",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("9.193 s^3 + 10.17 s^2 + 80.51 s"), "{out}");
}

#[test]
fn resolvent_table_and_faddeev_method() {
    let (code, out, err) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--model-name",
        "lateral",
        "--resolvent",
        "--method",
        "faddeev",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("Faddeev-LeVerrier"));
    let (code, csv, _) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--model-name",
        "lateral",
        "--resolvent",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0);
    let (header, rows) = csv_rows(&csv);
    assert_eq!(header, ["model", "row", "column", "power", "value"]);
    assert_eq!(rows.len(), 16 * 4 + 5);
    // c44's s² coefficient is d₁ = 2.52 (printed "25.2" in §10.2.2).
    let c44 = rows
        .iter()
        .find(|r| r[1] == "phi" && r[2] == "phi" && r[3] == "2")
        .unwrap();
    assert_printed("c44 s^2", c44[4].parse().unwrap(), "2.52", 0.0);
    assert!(
        out.contains("c21 (p, beta)") && out.contains("-22.97 s^2 - 2.639 s"),
        "{out}"
    );
}

#[test]
fn usage_and_input_errors_exit_2() {
    for args in [
        vec!["transfer", "aircraft/m2-f2.toml", "--input", "bogus"],
        vec!["transfer", "aircraft/m2-f2.toml", "--output", "nz"],
        vec![
            "transfer",
            "aircraft/m2-f2.toml",
            "--combine",
            "x=nothing*aileron",
        ],
        vec!["transfer", "aircraft/a4-skyhawk.toml", "--response", "step"],
        vec![
            "transfer",
            "aircraft/a4-skyhawk.toml",
            "--bode",
            "--margins",
            "--format",
            "csv",
        ],
        vec![
            "transfer",
            "aircraft/a4-skyhawk.toml",
            "--input",
            "elevator",
            "--steady-state",
            "abc",
        ],
        vec![
            "transfer",
            "aircraft/a4-skyhawk.toml",
            "--freq-min",
            "10",
            "--freq-max",
            "1",
            "--bode",
        ],
        vec!["transfer", "no-such-file.toml"],
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.starts_with("error:"), "{args:?}: {err}");
    }
    // Relaxed static stability: an analysis that succeeds but has no steady state reports
    // it per output, exit 0.
    let (code, out, _) = run(&[
        "transfer",
        "aircraft/relaxed-stability-longitudinal.toml",
        "--steady-state",
        "1",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0);
    assert!(out.contains("unstable"), "{out}");
}

/// MIL-STD-1797A pitch-attitude bandwidth (`transfer --bandwidth`) of θ/δe of the A-4, bare
/// and with the pitch damper δe = 0.222 q through a 0.05 s actuator, against
/// tests/crosscheck/bandwidth.py (python-control's frequency response on a 20,000-per-decade
/// grid, unwrapped, crossings by brentq: agreement ~3e-9 relative, the script's
/// interpolation). The bare airframe's phase never reaches −180° (relative degree 2): no
/// ω₁₈₀, no τ_p, ω_BW = ω_BW,phase.
#[test]
fn pitch_attitude_bandwidth_values() {
    let row = |extra: &[&str]| -> std::collections::HashMap<String, String> {
        let mut args = vec![
            "transfer",
            "aircraft/a4-skyhawk.toml",
            "--input",
            "elevator",
            "--output",
            "theta",
            "--bandwidth",
            "--format",
            "csv",
        ];
        args.extend_from_slice(extra);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let mut lines = out.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let cells: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert!(lines.next().is_none());
        head.iter()
            .zip(cells)
            .map(|(h, c)| (h.to_string(), c.to_string()))
            .collect()
    };
    let close = |r: &std::collections::HashMap<String, String>, key: &str, want: f64| {
        let got: f64 = r[key]
            .parse()
            .unwrap_or_else(|_| panic!("{key}: {:?}", r[key]));
        assert!(
            (got - want).abs() <= 1e-8 * want.abs(),
            "{key}: {got} against {want}"
        );
    };
    let bare = row(&[]);
    close(&bare, "from_rad_s", 0.288734971904504);
    assert_eq!(bare["sign"], "-1");
    assert_eq!(bare["omega_180_rad_s"], "");
    assert_eq!(bare["tau_p_s"], "");
    close(&bare, "omega_bw_phase_rad_s", 4.154079878170539);
    close(&bare, "omega_bw_rad_s", 4.154079878170539);
    assert_eq!(bare["limited_by"], "phase");

    let damped = row(&[
        "--feedback",
        "elevator=0.222*q",
        "--actuator",
        "elevator=0.05s",
    ]);
    close(&damped, "from_rad_s", 0.26180610611793487);
    close(&damped, "omega_180_rad_s", 9.920471388661847);
    close(&damped, "gain_180_db", -17.569268929115637);
    close(&damped, "omega_bw_phase_rad_s", 5.136289095700714);
    close(&damped, "omega_bw_gain_rad_s", 7.100486934294888);
    close(&damped, "omega_bw_rad_s", 5.136289095700714);
    assert_eq!(damped["limited_by"], "phase");
    close(&damped, "phase_2w180_deg", -215.33987744748637);
    close(&damped, "tau_p_s", 0.031087092263320626);

    // Only attitude responses have a bandwidth in this sense.
    let (code, out, err) = run(&[
        "transfer",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator",
        "--output",
        "q",
        "--bandwidth",
    ]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(err.contains("attitude responses"), "{err}");
}
