//! `phugoid root-locus` (issue #15): Durham's loci of §12.2 reproduced, the locus against
//! the closed loop built by `control::close_loop`, and the command line's errors.

use nalgebra::{Complex, DMatrix};
use phugoid::control::locus::{self, BreakKind, Gains, LocusParams, Loop, Sign, Target};
use phugoid::state_space::{Signal, StateSpace};
use phugoid::transfer::OutputContext;

use crate::common::{assert_printed, repo_path, run};

fn ctx() -> OutputContext {
    crate::common::imperial_ctx()
}

fn short_period() -> StateSpace {
    crate::common::a4_short_period()
}

#[test]
fn a4_pitch_damper_gain_read_off_the_locus() {
    // §12.2.2: rlocus and rlocfind on eq. 12.32 give k_q = 0.222 and λ = −2.59 ± j2.55.
    // In u = K y + r the damping gain is positive (M_δe < 0; the printed law's minus sign
    // is a misprint, docs/validation.md).
    let plant = Loop::new(&short_period(), "elevator", "q", &ctx()).unwrap();
    let rl = locus::root_locus(
        &plant,
        Sign::Positive,
        &Gains::Auto,
        &LocusParams::default(),
    )
    .unwrap();
    let at = locus::select(&rl, &plant, &Target::At(Complex::new(-2.59, 2.55))).unwrap();
    // The gain is printed to 3 decimals; the point to 3 figures, which moves the nearest
    // gain by up to ~1e-3 (dλ/dk ≈ 6.4 per unit gain on this locus).
    assert_printed("k_q at -2.59+j2.55", at[0].gain, "0.222", 1e-3);
    // At the printed gain the roots are the printed ones, and ζ is 0.7136 (not 0.72).
    let mut cl = locus::ClosedLoop::new(&plant, Sign::Positive);
    let roots = cl.roots(0.222).unwrap();
    let upper = roots.iter().find(|r| r.im > 0.0).unwrap();
    assert_printed("Re λ_SP", upper.re, "-2.59", 0.0);
    assert_printed("Im λ_SP", upper.im, "2.55", 0.0);
    let zeta = locus::select(&rl, &plant, &Target::Zeta(-upper.re / upper.norm())).unwrap();
    assert!((zeta[0].gain - 0.222).abs() < 1e-9, "{zeta:?}");
    // Relative degree 1 with K_N = −12.85 < 0: one asymptote at 180°, no breakaway before
    // the pair reaches the real axis (a break-in on it).
    let asy = rl.asymptotes.as_ref().unwrap();
    assert_eq!(asy.angles_deg, vec![180.0]);
    assert!(rl.breakaways.iter().any(|b| b.kind == BreakKind::BreakIn));
}

#[test]
fn a4_speed_loop_one_printed_pair_is_off() {
    // §12.2.3, Fig. 12.24: u/δT with negative feedback, "roots −0.060 ± j0.066 with
    // k_v = 6.09e-3; ζ = 0.727, ω = 0.0962 rad/s". The printed ζ and ω belong to
    // −0.0700 ± j0.0661 (ζ ω = 0.070), not to −0.060 ± j0.066 (ζ 0.673, ω 0.089): the
    // real part is misprinted. The gain at ζ = 0.727 is 6.17e-3, 1.3 % above the printed
    // 6.09e-3 (a gain read with rlocfind's cross-hairs).
    let a4 = phugoid::aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let long = phugoid::flight_condition::prepare_models(&a4, &Default::default())
        .unwrap()
        .models
        .remove(0);
    let plant = Loop::new(&long, "throttle", "u", &ctx()).unwrap();
    let rl = locus::root_locus(
        &plant,
        Sign::Negative,
        &Gains::Range {
            from: 0.0,
            to: 0.05,
        },
        &LocusParams::default(),
    )
    .unwrap();
    let sel = locus::select(&rl, &plant, &Target::Zeta(0.727)).unwrap();
    let s = &sel[0];
    assert_printed(
        "ω_n at ζ = 0.727",
        s.root.re.hypot(s.root.im),
        "0.0962",
        0.0,
    );
    assert_printed("Im λ", s.root.im, "0.066", 0.0);
    assert_printed("Re λ (printed -0.060)", s.root.re, "-0.070", 0.0);
    assert!((s.gain / 6.09e-3 - 1.0).abs() < 0.02, "{s:?}");
    // "selecting roots on the real axis at −0.185 and −0.050 (gain k_v = 0.0108)": the
    // gains that put a root at each printed point agree with the printed gain.
    for point in [-0.185, -0.050] {
        let at = locus::select(&rl, &plant, &Target::At(Complex::new(point, 0.0))).unwrap();
        assert!(at[0].distance.unwrap() < 1e-9, "{at:?}");
        assert_printed(&format!("k_v at {point}"), at[0].gain, "0.0108", 0.0);
    }
}

#[test]
fn m2f2_roll_rate_to_ari_locus() {
    // §12.2.4, Fig. 12.38: p → δ_ARI with MATLAB's negative feedback; "k_ARI = 0.240,
    // spiral −0.428, roll −2.47, Dutch roll −0.7 ± j2.56". The coupled roll–spiral pair
    // comes to the real axis (a break-in) and splits into roll and spiral.
    let m2 = phugoid::aircraft::load(&repo_path("aircraft/m2-f2.toml")).unwrap();
    let lat = phugoid::flight_condition::prepare_models(&m2, &Default::default())
        .unwrap()
        .models
        .remove(0);
    let ari = phugoid::transfer::with_combined_input(
        &lat,
        "ari",
        &[("aileron".to_string(), 1.0), ("rudder".to_string(), -0.423)],
    )
    .unwrap();
    let plant = Loop::new(&ari, "ari", "p", &ctx()).unwrap();
    let rl = locus::root_locus(
        &plant,
        Sign::Negative,
        &Gains::Range { from: 0.0, to: 1.0 },
        &LocusParams::default(),
    )
    .unwrap();
    let b: Vec<_> = rl
        .breakaways
        .iter()
        .filter(|b| b.kind == BreakKind::BreakIn)
        .collect();
    assert_eq!(b.len(), 1, "{:?}", rl.breakaways);
    assert!(b[0].gain < 0.240 && b[0].point.re < -0.428 && b[0].point.re > -2.47);
    // rlocfind at the printed roll and spiral roots. As in control_durham.rs, the printed
    // roots are within a unit of their last digit of ours at 0.240 (roll −2.4778 printed
    // −2.47: the book truncates; spiral −0.4267 printed −0.428): the gains over a unit
    // either side of each printed root must meet 0.240 to its printed digit.
    for (lo, hi) in [(-2.48, -2.46), (-0.429, -0.427)] {
        let k =
            |p: f64| locus::select(&rl, &plant, &Target::At(Complex::new(p, 0.0))).unwrap()[0].gain;
        let (a, b) = (k(lo), k(hi));
        let (a, b) = (a.min(b), a.max(b));
        assert!(
            a - 5e-4 <= 0.240 && 0.240 <= b + 5e-4,
            "{lo}..{hi}: {a}..{b}"
        );
    }
    // At the printed gain, the Dutch roll to its printed precision.
    let mut cl = locus::ClosedLoop::new(&plant, Sign::Negative);
    let dr = cl
        .roots(0.240)
        .unwrap()
        .into_iter()
        .find(|r| r.im > 0.0)
        .unwrap();
    assert_printed("Re λ_DR", dr.re, "-0.7", 0.0);
    assert_printed("Im λ_DR", dr.im, "2.56", 0.0);
}

#[test]
fn locus_points_equal_modes_of_the_closed_loop_law() {
    // Each point against control::close_loop + eigenvalues with the gain as a law, on the
    // full A-4 and on n_z (an output with feedthrough, K/(1 − K d)).
    let a4 = phugoid::aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let long = phugoid::flight_condition::prepare_models(&a4, &Default::default())
        .unwrap()
        .models
        .remove(0);
    let ctx = phugoid::transfer::output_context(&a4, a4.units, None, None);
    for (output, range) in [("q", (0.0, 2.0)), ("nz", (-0.05, 0.05))] {
        let plant = Loop::new(&long, "elevator", output, &ctx).unwrap();
        let gains: Vec<f64> = (0..=20)
            .map(|i| range.0 + (range.1 - range.0) * i as f64 / 20.0)
            .collect();
        let rl = locus::root_locus(
            &plant,
            Sign::Positive,
            &Gains::List(gains.clone()),
            &LocusParams::default(),
        )
        .unwrap();
        for (k, roots) in gains.iter().zip(&rl.roots) {
            let law = phugoid::control::Law {
                feedback: vec![phugoid::control::Feedback {
                    input: "elevator".into(),
                    output: output.into(),
                    gain: *k,
                    filter: None,
                }],
                actuators: vec![],
                interconnects: Vec::new(),
            };
            let cl = phugoid::control::close_loop(&long, &law, &ctx).unwrap();
            let exact = phugoid::eigen::eigenvalues(&cl.a).unwrap();
            for r in roots {
                let d = exact
                    .iter()
                    .map(|e| (e - Complex::new(r.re, r.im)).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    d <= 1e-9 * (1.0 + r.re.hypot(r.im)),
                    "{output} k={k}: {r:?}"
                );
            }
        }
    }
}

#[test]
fn inner_loop_is_closed_first() {
    // --feedback closes the pitch damper first: the α-loop locus starts at its roots.
    let (code, out, err) = run(&[
        "root-locus",
        "aircraft/a4-skyhawk.toml",
        "--feedback",
        "elevator = 0.222*q",
        "--input",
        "elevator",
        "--output",
        "alpha",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("elevator += 0.222 q"), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let first = &v["root_locus"]["roots"][0];
    let (code, modes, _) = run(&[
        "modes",
        "aircraft/a4-skyhawk.toml",
        "--model-name",
        "longitudinal",
        "--feedback",
        "elevator = 0.222*q",
        "--format",
        "csv",
    ]);
    assert_eq!(code, 0);
    let sp = modes.lines().find(|l| l.contains("short period")).unwrap();
    let sigma: f64 = sp.split(',').nth(3).unwrap().parse().unwrap();
    assert!(
        first
            .as_array()
            .unwrap()
            .iter()
            .any(|r| (r["re"].as_f64().unwrap() - sigma).abs() < 1e-9),
        "{first} vs {sp}"
    );
}

#[test]
fn cli_csv_json_plot_and_errors() {
    let base = [
        "root-locus",
        "aircraft/a4-skyhawk.toml",
        "--input",
        "elevator",
        "--output",
        "q",
    ];
    let with = |extra: &[&str]| {
        let mut v: Vec<&str> = base.to_vec();
        v.extend_from_slice(extra);
        run(&v)
    };
    let (code, out, err) = with(&["--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "gain,branch,real_rad_s,imag_rad_s,wn_rad_s,zeta");
    assert_eq!((lines.len() - 1) % 4, 0);
    assert!(lines[1].starts_with("0,1,"), "{}", lines[1]);
    let (code, out, err) = with(&["--zeta", "0.7", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["root_locus"]["sign"], "positive");
    assert!(v["root_locus"]["gains"].as_array().unwrap().len() > 50);
    let k = v["selections"][0]["gain"].as_f64().unwrap();
    assert!((k - 0.2099).abs() < 5e-4, "{k}");
    // --mode keeps the short-period gain only (ζ = 0.7 is also met by the phugoid).
    let (code, out, err) = with(&["--zeta", "0.7", "--mode", "short period", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<&str> = out.lines().skip(1).filter(|l| l.contains(",*,")).collect();
    assert_eq!(rows.len(), 1, "{out}");
    assert!(rows[0].contains(",*,short period,"), "{out}");
    let (code, _, err) = with(&["--zeta", "0.7", "--mode", "dutch roll"]);
    assert_eq!(code, 1, "{err}");
    // The figure.
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("locus.svg");
    let (code, _, err) = with(&["--zeta", "0.7", "--plot", svg.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("Root locus of q/elevator"));
    // Errors: usage 2, analysis 1.
    for (extra, code_expected, msg) in [
        (vec!["--gain", "1..1"], 2, "empty or inverted"),
        (vec!["--gain", "2..1"], 2, "empty or inverted"),
        (vec!["--gain", "0..x"], 2, "not a number"),
        (vec!["--zeta", "1.5"], 2, "(-1, 1)"),
        (vec!["--at", "left"], 2, "not a point"),
        (vec!["--tau", "100", "--gain", "0..0.001"], 1, "no gain in"),
        (vec!["--plot", "aircraft/a4-skyhawk.toml"], 2, ""),
    ] {
        let (code, _, err) = with(&extra);
        assert_eq!(code, code_expected, "{extra:?}: {err}");
        assert!(err.contains(msg), "{extra:?}: {err}");
    }
    for (input, output, msg) in [
        ("elevon", "q", "names input `elevon`"),
        ("elevator", "qq", "output `qq`"),
        ("elevator,throttle", "q", "one input and one output"),
    ] {
        let (code, _, err) = run(&[
            "root-locus",
            "aircraft/a4-skyhawk.toml",
            "--input",
            input,
            "--output",
            output,
        ]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(msg), "{err}");
    }
}

#[test]
fn seeded_random_loops_against_eigenvalues_formed_by_hand() {
    // 25 random 4-state loops (a fixed-seed LCG), both signs, default gains: every point is
    // an eigenvalue of A + σ k b cᵀ formed here and solved by the general eigen-solver (the
    // locus uses the Hessenberg form), to 1e-9.
    let mut seed: u64 = 0x15_2026;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for case in 0..25 {
        let n = 4;
        let a = DMatrix::from_fn(n, n, |i, j| 2.0 * next() - if i == j { 1.0 } else { 0.0 });
        let b = DMatrix::from_fn(n, 1, |_, _| next());
        let j = case % n;
        let ss = StateSpace {
            name: "random".into(),
            states: (0..n).map(|i| Signal::new(&format!("x{i}"), "1")).collect(),
            inputs: vec![Signal::new("u", "1")],
            a: a.clone(),
            b: b.clone(),
            time_unit: "s".into(),
            outputs: Vec::new(),
        };
        let plant = Loop::new(&ss, "u", &format!("x{j}"), &ctx()).unwrap();
        let sign = if case % 2 == 0 {
            Sign::Positive
        } else {
            Sign::Negative
        };
        let rl = locus::root_locus(&plant, sign, &Gains::Auto, &LocusParams::default()).unwrap();
        for (k, roots) in rl.gains.iter().zip(&rl.roots).step_by(5) {
            let mut m = a.clone();
            for i in 0..n {
                m[(i, j)] += sign.factor() * k * b[(i, 0)];
            }
            let exact = phugoid::eigen::eigenvalues(&m).unwrap();
            for (i, r) in roots.iter().enumerate() {
                let s = Complex::new(r.re, r.im);
                let d = exact
                    .iter()
                    .map(|e| (e - s).norm())
                    .fold(f64::INFINITY, f64::min);
                // At a breakaway gain (a double root, always among the gains) the roots are
                // only defined to about √ε ‖A‖ by any solver.
                let double = roots.iter().enumerate().any(|(j, o)| {
                    j != i && (Complex::new(o.re, o.im) - s).norm() <= 1e-5 * (1.0 + s.norm())
                });
                let tol = if double { 1e-6 } else { 1e-9 };
                assert!(d <= tol * (1.0 + s.norm()), "case {case}, k = {k}: {r:?}");
            }
        }
    }
}

#[test]
fn feedthrough_loop_refuses_the_algebraic_gain() {
    // n_z has a D term (Z_δe ≠ 0): u = K n_z + r is singular at K = 1/d.
    let a4 = phugoid::aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let long = phugoid::flight_condition::prepare_models(&a4, &Default::default())
        .unwrap()
        .models
        .remove(0);
    let ctx = phugoid::transfer::output_context(&a4, a4.units, None, None);
    let plant = Loop::new(&long, "elevator", "nz", &ctx).unwrap();
    assert!(plant.d != 0.0);
    let k = 1.0 / plant.d;
    let e = locus::root_locus(
        &plant,
        Sign::Positive,
        &Gains::Range {
            from: k - 1.0,
            to: k + 1.0,
        },
        &LocusParams::default(),
    )
    .unwrap_err();
    assert!(matches!(e, locus::LocusError::SingularGain { .. }), "{e}");
    // The default range stops short of it.
    let rl = locus::root_locus(
        &plant,
        Sign::Positive,
        &Gains::Auto,
        &LocusParams::default(),
    )
    .unwrap();
    assert!(rl.gain_range.1 < k.abs() || k < 0.0);
}
