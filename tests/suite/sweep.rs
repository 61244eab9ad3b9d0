//! `phugoid sweep` and `phugoid merge` (issue #18): an F-16 envelope reproduces the
//! single-condition `trim` and `modes` results row by row; rows do not depend on the number
//! of threads; shards merge to the single-process bytes; Monte Carlo rows are reproducible;
//! bad input is refused with exit code 2.

use std::collections::HashMap;

use crate::common::{repo_path, run};

/// The speeds of Stevens & Lewis Table 3.6-2 (ft/s).
const TABLE_3_6_2: [f64; 16] = [
    130.0, 140.0, 150.0, 170.0, 200.0, 260.0, 300.0, 350.0, 400.0, 440.0, 500.0, 540.0, 600.0,
    640.0, 700.0, 800.0,
];

/// CSV text as rows of (column → cell).
fn csv_rows(text: &str) -> Vec<HashMap<String, String>> {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = r
        .headers()
        .expect("header")
        .iter()
        .map(String::from)
        .collect();
    r.records()
        .map(|rec| {
            let rec = rec.expect("record");
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, col: &str) -> Option<f64> {
    row.get(col)
        .unwrap_or_else(|| panic!("no column {col}"))
        .parse()
        .ok()
}

#[track_caller]
fn close(what: &str, a: f64, b: f64, rel: f64) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(1e-3),
        "{what}: sweep {a} vs single {b}"
    );
}

fn speeds() -> String {
    TABLE_3_6_2.map(|v| format!("{v}")).join(",") + "ft/s"
}

/// The acceptance test of issue #18: Table 3.6-2's speeds at four altitudes and three c.g.s
/// (192 conditions), every row against `phugoid trim` and `phugoid modes --trim` run alone.
/// Warm-started and cold-started trims converge to the same point within the solver's
/// tolerance (1e-11 scaled residual), so values agree to 1e-6 relative.
#[test]
fn f16_envelope_reproduces_single_condition_trim_and_modes() {
    let speeds = speeds();
    let (code, out, err) = run(&[
        "sweep",
        "aircraft/f16.toml",
        "--over",
        "nonlinear.x_cg_cbar=0.30,0.35,0.38",
        "--over",
        "altitude=0,10000ft,20000ft,30000ft",
        "--over",
        &format!("speed={speeds}"),
        "--jobs",
        "2",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let rows = csv_rows(&out);
    assert_eq!(rows.len(), 3 * 4 * 16);
    let mut trimmed = 0;
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(num(row, "index"), Some(i as f64));
        let x = num(row, "nonlinear.x_cg_cbar").unwrap();
        let h = num(row, "altitude_ft").unwrap();
        let v = num(row, "speed_ft_s").unwrap();
        assert_eq!(x, [0.30, 0.35, 0.38][i / 64]);
        assert_eq!(h, [0.0, 10000.0, 20000.0, 30000.0][(i / 16) % 4]);
        assert_eq!(v, TABLE_3_6_2[i % 16]);
        let set = format!("nonlinear.x_cg_cbar={x}");
        let cond = format!("--speed {v}ft/s --altitude {h}ft --set {set}");
        let (tcode, tout, terr) = run(&[
            "trim",
            "aircraft/f16.toml",
            "--speed",
            &format!("{v}ft/s"),
            "--altitude",
            &format!("{h}ft"),
            "--set",
            &set,
            "--format",
            "csv",
        ]);
        let status = row["status"].as_str();
        if tcode != 0 {
            assert_eq!(status, "trim_failed", "{cond}: trim alone failed ({terr})");
            assert!(row["message"].contains("trim failed"), "{cond}");
            assert_eq!(num(row, "trim_alpha_deg"), None);
            continue;
        }
        assert_eq!(status, "ok", "{cond}: {}", row["message"]);
        trimmed += 1;
        let single = &csv_rows(&tout)[0];
        for col in [
            "alpha_deg",
            "throttle",
            "elevator_deg",
            "theta_deg",
            "thrust_lbf",
        ] {
            close(
                &format!("{cond} {col}"),
                num(row, &format!("trim_{col}")).unwrap(),
                num(single, col).unwrap(),
                1e-6,
            );
        }
        let (mcode, mout, merr) = run(&[
            "modes",
            "aircraft/f16.toml",
            "--trim",
            &cond,
            "--format",
            "csv",
        ]);
        assert_eq!(mcode, 0, "{cond}: {merr}");
        let modes = csv_rows(&mout);
        let find = |name: &str| modes.iter().find(|m| m["name"] == name);
        for (mode, col, metric) in [
            ("short period", "short_period_wn_rad_s", "wn_rad_s"),
            ("short period", "short_period_zeta", "zeta"),
            ("phugoid", "phugoid_wn_rad_s", "wn_rad_s"),
            ("phugoid", "phugoid_zeta", "zeta"),
            ("Dutch roll", "dutch_roll_wn_rad_s", "wn_rad_s"),
            ("Dutch roll", "dutch_roll_zeta", "zeta"),
            ("roll", "roll_tau_s", "tau_s"),
            ("spiral", "spiral_tau_s", "tau_s"),
        ] {
            match (find(mode).and_then(|m| num(m, metric)), num(row, col)) {
                (Some(single), Some(swept)) => close(&format!("{cond} {col}"), swept, single, 1e-5),
                (None, None) => {}
                (a, b) => panic!("{cond} {col}: single {a:?}, sweep {b:?}"),
            }
        }
    }
    // Most of the envelope trims (the slowest speeds high up do not).
    assert!(trimmed >= 150, "only {trimmed} conditions trimmed");
    // Sea level at x_cg = 0.35 is Table 3.6-2 itself: α to the book's stated tolerance.
    let book: Vec<Vec<f64>> = std::fs::read_to_string(repo_path(
        "tests/data/f16/PUBLISHED_trim_table_3_6_2_level_flight.csv",
    ))
    .unwrap()
    .lines()
    .filter(|l| !l.starts_with('#'))
    .skip(1)
    .filter(|l| !l.trim().is_empty())
    .map(|l| l.split(',').map(|c| c.trim().parse().unwrap()).collect())
    .collect();
    for (k, b) in book.iter().enumerate() {
        let row = &rows[64 + k];
        let tol = if b[0] >= 170.0 { 0.015 } else { 0.05 };
        let alpha = num(row, "trim_alpha_deg").unwrap();
        assert!(
            (alpha - b[2]).abs() <= tol,
            "{} ft/s: alpha {alpha} vs {}",
            b[0],
            b[2]
        );
    }
}

fn sweep_args(extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "sweep",
        "aircraft/f16.toml",
        "--over",
        "altitude=0,15000ft",
        "--over",
        "speed=150..800ft/s:50ft/s",
        "--analysis",
        "trim,modes,flying-qualities",
        "--class",
        "IV",
        "--phase",
        "CO",
    ]
    .map(String::from)
    .to_vec();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

fn run_owned(args: &[String]) -> (i32, String, String) {
    run(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

/// The rows are the same bytes with 1 and 3 threads, in CSV and JSON Lines; three shards
/// merge (in any order given) to the single-process bytes.
#[test]
fn rows_do_not_depend_on_jobs_and_shards_merge_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    for format in ["csv", "jsonl"] {
        let (c1, one, e1) = run_owned(&sweep_args(&["--format", format, "--jobs", "1"]));
        assert_eq!(c1, 0, "{e1}");
        let (c3, three, e3) = run_owned(&sweep_args(&["--format", format, "--jobs", "3"]));
        assert_eq!(c3, 0, "{e3}");
        assert_eq!(one, three, "{format}: --jobs 1 and --jobs 3 differ");
        assert_eq!(one.lines().count(), 28 + usize::from(format == "csv"));
        let mut parts = Vec::new();
        for k in [3, 1, 2] {
            let (c, shard, e) = run_owned(&sweep_args(&[
                "--format",
                format,
                "--shard",
                &format!("{k}/3"),
            ]));
            assert_eq!(c, 0, "{e}");
            let p = dir.path().join(format!("part{k}.{format}"));
            std::fs::write(&p, shard).unwrap();
            parts.push(p.display().to_string());
        }
        let mut args = vec!["merge"];
        args.extend(parts.iter().map(String::as_str));
        let (c, merged, e) = run(&args);
        assert_eq!(c, 0, "{e}");
        assert_eq!(
            merged, one,
            "{format}: merged shards differ from one process"
        );
        // A missing shard and a repeated one are refused.
        let (c, _, e) = run(&["merge", &parts[0], &parts[1]]);
        assert_eq!(c, 2);
        assert!(e.contains("missing shard(s): 2/3"), "{e}");
        let (c, _, e) = run(&["merge", &parts[0], &parts[0], &parts[1], &parts[2]]);
        assert_eq!(c, 2);
        assert!(e.contains("given twice"), "{e}");
    }
    // Shards of a different sweep do not merge.
    let other = dir.path().join("other.csv");
    let (_, shard, _) = run(&[
        "sweep",
        "aircraft/f16.toml",
        "--over",
        "speed=300,400ft/s",
        "--format",
        "csv",
        "--shard",
        "2/3",
    ]);
    std::fs::write(&other, shard).unwrap();
    let p = |k: usize| {
        dir.path()
            .join(format!("part{k}.csv"))
            .display()
            .to_string()
    };
    let (c, _, e) = run(&["merge", &p(1), &other.display().to_string(), &p(3)]);
    assert_eq!(c, 2);
    assert!(e.contains("different sweeps"), "{e}");
}

/// Flying-qualities Levels are those of `phugoid flying-qualities` at the same trim.
#[test]
fn levels_match_flying_qualities_alone() {
    let (c, out, e) = run_owned(&sweep_args(&["--format", "csv"]));
    assert_eq!(c, 0, "{e}");
    let rows = csv_rows(&out);
    for row in rows.iter().filter(|r| r["status"] == "ok").step_by(5) {
        let v = num(row, "speed_ft_s").unwrap();
        let h = num(row, "altitude_ft").unwrap();
        let (fc, fout, fe) = run(&[
            "flying-qualities",
            "aircraft/f16.toml",
            "--class",
            "IV",
            "--phase",
            "CO",
            "--trim",
            &format!("--speed {v}ft/s --altitude {h}ft"),
            "--format",
            "json",
        ]);
        assert_eq!(fc, 0, "{fe}");
        let j: serde_json::Value = serde_json::from_str(&fout).unwrap();
        let overall = j["assessment"]["overall"].as_str().map(|l| match l {
            "worse than 3" => 4.0,
            n => n.parse::<f64>().unwrap(),
        });
        assert_eq!(num(row, "level_overall"), overall, "{v} ft/s {h} ft");
        for c in j["assessment"]["criteria"].as_array().unwrap() {
            let q = c["quantity"].as_str().unwrap();
            let level = c["level"].as_str().map(|l| match l {
                "worse than 3" => 4.0,
                n => n.parse::<f64>().unwrap(),
            });
            assert_eq!(
                num(row, &format!("level_{q}")),
                level,
                "{v} ft/s {h} ft {q}"
            );
        }
    }
}

/// A condition that cannot be trimmed is a row with its reason, not an abort.
#[test]
fn a_failed_condition_is_a_row() {
    let (c, out, e) = run(&[
        "sweep",
        "aircraft/f16.toml",
        "--over",
        "speed=20,500ft/s",
        "--format",
        "csv",
    ]);
    assert_eq!(c, 0, "{e}");
    let rows = csv_rows(&out);
    assert_eq!(rows[0]["status"], "trim_failed");
    assert!(!rows[0]["message"].is_empty());
    assert_eq!(rows[0]["trim_alpha_deg"], "");
    assert_eq!(rows[0]["short_period_zeta"], "");
    assert_eq!(rows[1]["status"], "ok");
    assert!(e.contains("1 of 2 conditions failed"), "{e}");
}

/// Monte Carlo: the same seed gives the same rows for any --jobs, another seed other rows;
/// the dispersed values have the distribution asked for.
#[test]
fn monte_carlo_is_reproducible_and_dispersed_as_asked() {
    let mc = |seed: &str, jobs: &str| {
        let (c, out, e) = run(&[
            "sweep",
            "aircraft/a4-skyhawk.toml",
            "--samples",
            "2000",
            "--seed",
            seed,
            "--vary",
            "derivatives.Cm_alpha=normal(1,0.1)*",
            "--vary",
            "mass.weight=uniform(-5%,+5%)",
            "--jobs",
            jobs,
            "--format",
            "csv",
        ]);
        assert_eq!(c, 0, "{e}");
        out
    };
    let a = mc("7", "1");
    assert_eq!(a, mc("7", "2"));
    assert_ne!(a, mc("8", "2"));
    let rows = csv_rows(&a);
    assert_eq!(rows.len(), 2000);
    let cm: Vec<f64> = rows
        .iter()
        .map(|r| num(r, "derivatives.Cm_alpha").unwrap())
        .collect();
    let w: Vec<f64> = rows
        .iter()
        .map(|r| num(r, "mass.weight").unwrap())
        .collect();
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let sd = |x: &[f64]| {
        let m = mean(x);
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
    };
    // Cm_alpha = -0.38 N(1, 0.1): mean -0.38 (standard error 0.00085), sd 0.038.
    assert!((mean(&cm) + 0.38).abs() < 5.0 * 0.00085, "{}", mean(&cm));
    assert!((sd(&cm) - 0.038).abs() < 0.004, "{}", sd(&cm));
    // W = 17578 lbf U(-5 %, +5 %): within the bounds, mean 17578 (standard error 5.9 lbf).
    assert!(w.iter().all(|&x| (16699.1..=18456.9).contains(&x)));
    assert!((mean(&w) - 17578.0).abs() < 5.0 * 5.86, "{}", mean(&w));
    assert!(rows.iter().all(|r| r["status"] == "ok"));
    // The summary has a row per output with its quantiles.
    let (c, s, e) = run(&[
        "sweep",
        "aircraft/a4-skyhawk.toml",
        "--samples",
        "200",
        "--vary",
        "derivatives.Cm_alpha=normal(1,0.1)*",
        "--summary",
        "--format",
        "csv",
    ]);
    assert_eq!(c, 0, "{e}");
    let summary = csv_rows(&s);
    let sp = summary
        .iter()
        .find(|r| r["output"] == "short_period_zeta")
        .unwrap();
    assert_eq!(num(sp, "count"), Some(200.0));
    assert!(num(sp, "p05").unwrap() < num(sp, "p50").unwrap());
    assert!(num(sp, "p50").unwrap() < num(sp, "p95").unwrap());
}

/// Bad input: exit code 2 with a message that says what to do.
#[test]
fn bad_sweeps_are_refused_with_exit_code_2() {
    let cases: [(&[&str], &str); 8] = [
        (&["--over", "speeed=300ft/s"], "did you mean `speed`?"),
        (
            &["--over", "nonlinear.x_cg_cbr=0.3"],
            "did you mean `nonlinear.x_cg_cbar`?",
        ),
        (&["--over", "speed="], "`speed` has no values"),
        (&["--over", "speed=600..300ft/s:10ft/s"], "END ≥ START"),
        (
            &[
                "--over",
                "speed=100..1000099ft/s:1ft/s",
                "--over",
                "altitude=0..9999ft:1ft",
            ],
            "the sweep has 10000000000 conditions, more than 1000000000",
        ),
        (
            &["--over", "speed=300ft/s", "--shard", "5/4"],
            "K must be between 1 and N",
        ),
        (
            &["--over", "nonlinear.tables=1"],
            "not a number in the aircraft file",
        ),
        (
            &["--vary", "mass.weight=gauss(1,2)"],
            "distributions are normal",
        ),
    ];
    for (extra, message) in cases {
        let mut args = vec!["sweep", "aircraft/f16.toml", "--format", "csv"];
        args.extend_from_slice(extra);
        let (c, out, e) = run(&args);
        assert_eq!(c, 2, "{extra:?}: {e}");
        assert!(out.is_empty(), "{extra:?}");
        assert!(e.contains(message), "{extra:?}: {e}");
    }
}

/// `--cases`: one condition per row of a CSV table, values with units, in file order; the
/// rows equal the same conditions given as `--over` axes.
#[test]
fn cases_table_rows_are_conditions() {
    let dir = tempfile::tempdir().unwrap();
    let cases = dir.path().join("cases.csv");
    std::fs::write(
        &cases,
        "altitude,speed\n0ft,400ft/s\n0,500\n10000ft,400ft/s\n10000,500\n",
    )
    .unwrap();
    let (c, out, e) = run(&[
        "sweep",
        "aircraft/f16.toml",
        "--cases",
        &cases.display().to_string(),
        "--format",
        "csv",
    ]);
    assert_eq!(c, 0, "{e}");
    let (c, grid, e) = run(&[
        "sweep",
        "aircraft/f16.toml",
        "--over",
        "altitude=0,10000ft",
        "--over",
        "speed=400,500ft/s",
        "--format",
        "csv",
    ]);
    assert_eq!(c, 0, "{e}");
    assert_eq!(out, grid);
    // A misspelt key in the header, and a row of the wrong length, are refused.
    std::fs::write(&cases, "altitud,speed\n0,400\n").unwrap();
    let (c, _, e) = run(&[
        "sweep",
        "aircraft/f16.toml",
        "--cases",
        &cases.display().to_string(),
    ]);
    assert_eq!(c, 2);
    assert!(e.contains("did you mean `altitude`?"), "{e}");
    std::fs::write(&cases, "altitude,speed\n0,400,3\n").unwrap();
    let (c, _, e) = run(&[
        "sweep",
        "aircraft/f16.toml",
        "--cases",
        &cases.display().to_string(),
    ]);
    assert_eq!(c, 2);
    assert!(e.contains(":2: 3 values for 2 keys"), "{e}");
}
