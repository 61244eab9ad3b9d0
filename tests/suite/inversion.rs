//! `phugoid inversion` (issue #16, Durham §13.2): the M2-F2 examples against the printed
//! numbers (tolerance half a unit in the last printed digit), the printed numbers that
//! disagree with the book's own data (docs/validation.md), the law file read back by
//! `modes --law`, and the errors.

use nalgebra::DMatrix;
use phugoid::inversion::{self, CommandFeedback, Inversion, OuterLoop, Spec};
use phugoid::state_space::StateSpace;

use crate::common::{assert_printed, repo_path, run};

fn m2f2() -> StateSpace {
    let ac = phugoid::aircraft::load(&repo_path("aircraft/m2-f2.toml")).unwrap();
    let models = phugoid::flight_condition::prepare_models(&ac, &Default::default())
        .unwrap()
        .models;
    models.into_iter().find(|m| m.name == "lateral").unwrap()
}

fn spec(outer: Vec<OuterLoop>, command_feedback: Vec<CommandFeedback>) -> Spec {
    Spec {
        controlled: vec![("p".into(), 1.0), ("r".into(), 1.0)],
        outer,
        command_feedback,
    }
}

fn bank_loop() -> Vec<OuterLoop> {
    vec![OuterLoop {
        state: "phi".into(),
        through: "p".into(),
        bandwidth: 0.5,
    }]
}

fn eigen(inv: &Inversion) -> Vec<(f64, f64)> {
    let mut e: Vec<(f64, f64)> = inv
        .closed_loop_modes
        .eigenvalues
        .iter()
        .map(|r| (r.re, r.im))
        .collect();
    e.sort_by(|a, b| (a.0, a.1).partial_cmp(&(b.0, b.1)).unwrap());
    e
}

/// The 2 × 2 inverse by the cofactor formula, from the file's B (independent of the code).
fn b2_inverse(ss: &StateSpace) -> DMatrix<f64> {
    let (a, b, c, d) = (ss.b[(1, 0)], ss.b[(1, 1)], ss.b[(2, 0)], ss.b[(2, 1)]);
    let det = a * d - b * c;
    DMatrix::from_row_slice(2, 2, &[d / det, -b / det, -c / det, a / det])
}

#[test]
fn m2f2_b2_inverse_and_eq_13_12_with_its_two_misprints() {
    let ss = m2f2();
    let inv = inversion::invert(&ss, &spec(vec![], vec![])).unwrap();
    // Eq. 13.12's first matrix, B₂⁻¹.
    for (i, j, text) in [
        (0, 0, "0.109"),
        (0, 1, "0.191"),
        (1, 0, "-0.0460"),
        (1, 1, "-0.276"),
    ] {
        assert_printed(&format!("B2^-1[{i}][{j}]"), inv.b1_inv[(i, j)], text, 0.0);
    }
    // Its second matrix, B₂⁻¹A₂: four entries as printed ...
    let m = &inv.b1_inv_a1;
    for (i, j, text) in [
        (0, 0, "-10.89"),
        (0, 1, "-0.0703"),
        (1, 0, "2.95"),
        (1, 1, "3.23e-3"),
    ] {
        assert_printed(&format!("B2^-1 A2[{i}][{j}]"), m[(i, j)], text, 0.0);
    }
    // ... and two that are not the product of the book's own B₂⁻¹ and A₂ (eq. 13.10):
    // −0.0203 is −0.0232 with digits swapped, 0.0165 is 0.165 a decade off.
    let by_hand = b2_inverse(&ss) * DMatrix::from_fn(2, 4, |i, j| ss.a[(i + 1, j)]);
    for (i, j, printed) in [(0, 2, -0.0203), (1, 2, 0.0165)] {
        assert!((m[(i, j)] - by_hand[(i, j)]).abs() < 1e-12);
        assert!(
            (m[(i, j)] - printed).abs() > 20.0 * 5e-5,
            "eq. 13.12 [{i}][{j}] printed {printed} now agrees: revisit docs/validation.md"
        );
    }
    assert_printed("B2^-1 A2[0][2] (corrected)", m[(0, 2)], "-0.0232", 0.0);
    assert_printed("B2^-1 A2[1][2] (corrected)", m[(1, 2)], "0.165", 0.0);
    // The closed loop still gives ṗ = −p + p_c, ṙ = −r + r_c with the correct entries.
    assert!((inv.condition - 5.786).abs() < 5e-4);
}

#[test]
fn m2f2_closed_loop_eq_13_15_13_16_and_its_roots() {
    let inv = inversion::invert(&m2f2(), &spec(vec![], vec![])).unwrap();
    let (a, b) = (&inv.closed_loop.a, &inv.closed_loop.b);
    // Row β of eq. 13.15; the p entry printed 4.88e-4 is 4.86e-4 (eq. 13.25 prints 4.8597e-4).
    assert_printed("A[beta][beta]", a[(0, 0)], "-0.276", 0.0);
    assert_printed("A[beta][p] (eq. 13.25)", a[(0, 1)], "4.8597e-4", 0.0);
    assert!((a[(0, 1)] - 4.88e-4).abs() > 1e-6, "eq. 13.15's 4.88e-4");
    assert_printed("A[beta][r]", a[(0, 2)], "-1.00", 0.0);
    assert_printed("A[beta][phi]", a[(0, 3)], "0.0919", 0.0);
    let rest = [
        [0.0, -1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ];
    for (i, row) in rest.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            assert_eq!(a[(i + 1, j)], *v, "A[{}][{j}]", i + 1);
        }
    }
    // Eq. 13.16 prints 9.15e-4 and -4.36e-3; eq. 13.26 (the same B₁B₂⁻¹) 9.1985e-4, -4.3511e-3.
    assert_printed("B[beta][p_c]", b[(0, 0)], "9.1985e-4", 0.0);
    assert_printed("B[beta][r_c]", b[(0, 1)], "-4.3511e-3", 0.0);
    assert!((b[(0, 0)] - 9.15e-4).abs() > 5e-7 && (b[(0, 1)] + 4.36e-3).abs() > 5e-6);
    assert_eq!(
        (b[(1, 0)], b[(1, 1)], b[(2, 0)], b[(2, 1)]),
        (1.0, 0.0, 0.0, 1.0)
    );
    // "two roots at λ = −1 … a root at λ = 0 … a root at λ = −0.276".
    let e = eigen(&inv);
    assert!((e[0].0 + 1.0).abs() < 1e-6 && (e[1].0 + 1.0).abs() < 1e-6);
    assert_printed("beta root", e[2].0, "-0.276", 0.0);
    assert!(e[3].0.abs() < 1e-12 && e.iter().all(|r| r.1 == 0.0));
    // The zero dynamics: β and φ, roots −0.276 and 0; no warning (stable, not oscillatory).
    let zd = inv.zero_dynamics_modes.as_ref().unwrap();
    let names: Vec<&str> = inv
        .zero_dynamics
        .states
        .iter()
        .map(|s| s.name.as_str())
        .collect();
    assert_eq!(names, ["beta", "phi"]);
    let mut roots: Vec<f64> = zd.eigenvalues.iter().map(|r| r.re).collect();
    roots.sort_by(f64::total_cmp);
    assert_printed("zero dynamics", roots[0], "-0.276", 0.0);
    assert!(roots[1].abs() < 1e-12);
    assert!(inv.warnings.is_empty(), "{:?}", inv.warnings);
}

#[test]
fn m2f2_beta_per_r_c_is_eq_13_27_and_the_commands_decouple() {
    let inv = inversion::invert(&m2f2(), &spec(bank_loop(), vec![])).unwrap();
    let tfs = inversion::command_transfers(&inv.closed_loop).unwrap();
    let tf = |y: &str, u: &str| {
        tfs.iter()
            .find(|f| f.output.name == y && f.input.name == u)
            .unwrap()
    };
    let g = tf("beta", "r_c");
    assert_eq!(g.numerator.len(), 2);
    assert_printed("num s", g.numerator[0], "-0.004351", 0.0);
    assert_printed("num 1", g.numerator[1], "-1.005", 0.0);
    assert_eq!(g.denominator.len(), 3);
    assert_printed("den s", g.denominator[1], "1.276", 0.0);
    assert_printed("den 1", g.denominator[2], "0.2755", 0.0);
    // r/r_c = 1/(s + 1) exactly; no cross-coupling into p, r from the other command.
    let r = tf("r", "r_c");
    assert!((r.numerator[0] - 1.0).abs() < 1e-12 && (r.denominator[1] - 1.0).abs() < 1e-12);
    assert!(tf("p", "r_c").identically_zero.is_some());
    assert!(tf("r", "phi_c").identically_zero.is_some());
}

#[test]
fn m2f2_bank_angle_loop_corrects_eq_13_24() {
    // p_c = Ω₂(φ_c − φ), Ω₂ = 0.5. Eq. 13.25's p row is right; its φ row (0, 0, 0, −0.5)
    // and B (0.5) take φ̇ = Ω₂(φ_c − φ), the desired, for φ̇ = p, the kinematics.
    let inv = inversion::invert(&m2f2(), &spec(bank_loop(), vec![])).unwrap();
    let (a, b) = (&inv.closed_loop.a, &inv.closed_loop.b);
    assert_eq!(
        (a[(1, 1)], a[(1, 3)], b[(1, 0)]),
        (-1.0, -0.5, 0.5),
        "eq. 13.25 row p"
    );
    assert_eq!((a[(3, 1)], a[(3, 3)], b[(3, 0)]), (1.0, 0.0, 0.0), "φ̇ = p");
    // Row β picks up −Ω₂ B₁B₂⁻¹ φ: 0.0919 − 0.5 · 9.1985e-4, printed unchanged in 13.25.
    assert_printed("A[beta][phi]", a[(0, 3)], "0.09144", 0.0);
    assert_printed("B[beta][phi_c]", b[(0, 0)], "4.5992e-4", 0.0);
    // Roots: −1, −0.276 and s² + s + 0.5 = 0 (−0.5 ± j0.5), not the printed −1, −0.5.
    let e = eigen(&inv);
    assert!((e[0].0 + 1.0).abs() < 1e-9);
    assert!((e[1].0 + 0.5).abs() < 1e-9 && (e[1].1 + 0.5).abs() < 1e-9);
    assert!((e[2].0 + 0.5).abs() < 1e-9 && (e[2].1 - 0.5).abs() < 1e-9);
    assert_printed("beta root", e[3].0, "-0.276", 0.0);
    // φ/φ_c = Ω₂/(s² + s + Ω₂), p/φ_c = Ω₂ s/(s² + s + Ω₂): the book's Ω₂/(s + Ω₂) would
    // need p = p_c instantly.
    let tfs = inversion::command_transfers(&inv.closed_loop).unwrap();
    let phi = tfs
        .iter()
        .find(|f| f.output.name == "phi" && f.input.name == "phi_c")
        .unwrap();
    let close = |x: &[f64], y: &[f64]| {
        x.len() == y.len() && x.iter().zip(y).all(|(a, b)| (a - b).abs() < 1e-9)
    };
    assert!(close(&phi.numerator, &[0.5]), "{:?}", phi.numerator);
    assert!(close(&phi.denominator, &[1.0, 1.0, 0.5]));
    let p = tfs
        .iter()
        .find(|f| f.output.name == "p" && f.input.name == "phi_c")
        .unwrap();
    assert!(close(&p.numerator, &[0.5, 0.0]) && close(&p.denominator, &[1.0, 1.0, 0.5]));
}

#[test]
fn m2f2_sideslip_feedback_of_section_13_2_3() {
    // r_c = 0.520 β + β_r (the sign of MATLAB's k_β changed, as the text says).
    let fb = vec![CommandFeedback {
        command: "r_c".into(),
        state: "beta".into(),
        gain: 0.520,
    }];
    let inv = inversion::invert(&m2f2(), &spec(bank_loop(), fb)).unwrap();
    let a = &inv.closed_loop.a;
    assert_printed("eq. 13.28 [1][1]", a[(0, 0)], "-0.278", 0.0);
    assert_printed("eq. 13.28 [3][1]", a[(2, 0)], "0.520", 0.0);
    let e = eigen(&inv);
    let pair = e.iter().find(|r| r.1 > 0.0 && r.0 < -0.55).unwrap();
    assert_printed("Re", pair.0, "-0.639", 0.0);
    assert_printed("Im", pair.1, "0.624", 0.0);
}

#[test]
fn cli_law_file_reproduces_the_closed_loop_roots() {
    let dir = tempfile::tempdir().unwrap();
    let law = dir.path().join("inv.toml");
    let law = law.to_str().unwrap();
    let (code, out, err) = run(&[
        "inversion",
        "aircraft/m2-f2.toml",
        "--controlled",
        "p,r",
        "--bandwidth",
        "p=2,r=1.5",
        "--write-law",
        law,
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let roots = |v: &serde_json::Value| {
        let mut r: Vec<(f64, f64)> = v
            .as_array()
            .unwrap()
            .iter()
            .map(|e| (e["re"].as_f64().unwrap(), e["im"].as_f64().unwrap()))
            .collect();
        r.sort_by(|a, b| a.partial_cmp(b).unwrap());
        r
    };
    let ours = roots(&v["closed_loop_modes"]["eigenvalues"]);
    assert!((ours[0].0 + 2.0).abs() < 1e-9 && (ours[1].0 + 1.5).abs() < 1e-9);
    let (code, out, err) = run(&[
        "modes",
        "aircraft/m2-f2.toml",
        "--law",
        law,
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let m: serde_json::Value = serde_json::from_str(&out).unwrap();
    let theirs = roots(&m["models"][0]["analysis"]["eigenvalues"]);
    assert_eq!(ours.len(), theirs.len());
    for (a, b) in ours.iter().zip(&theirs) {
        assert!(
            (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9,
            "{ours:?} {theirs:?}"
        );
    }
    // Written once; a second write without --force is refused.
    let (code, _, err) = run(&[
        "inversion",
        "aircraft/m2-f2.toml",
        "--controlled",
        "p,r",
        "--write-law",
        law,
    ]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn cli_errors_are_clear() {
    let m2 = "aircraft/m2-f2.toml";
    // φ has no control power: B₁ singular, an analysis failure naming φ.
    let (code, _, err) = run(&["inversion", m2, "--controlled", "p,phi"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("singular") && err.contains("phi"), "{err}");
    let (code, _, err) = run(&["inversion", m2, "--controlled", "p,q"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`q` is not a state"), "{err}");
    let (code, _, err) = run(&["inversion", m2, "--controlled", "p,r", "--bandwidth", "p=0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("positive"), "{err}");
    let (code, _, err) = run(&["inversion", m2, "--controlled", "p,r,beta"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("3 controlled variables") && err.contains("2 inputs"),
        "{err}"
    );
    let (code, _, err) = run(&["inversion", m2, "--controlled", "p,r", "--bandwidth", "q=1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a --controlled"), "{err}");
}

fn synthetic(a: &[f64], b: &[f64], n: usize) -> StateSpace {
    use phugoid::state_space::Signal;
    StateSpace {
        name: "synthetic".into(),
        states: (0..n).map(|i| Signal::new(&format!("x{i}"), "1")).collect(),
        inputs: vec![Signal::new("u", "1")],
        a: DMatrix::from_row_slice(n, n, a),
        b: DMatrix::from_row_slice(n, 1, b),
        time_unit: "s".into(),
        outputs: vec![],
    }
}

#[test]
fn unstable_and_lightly_damped_zero_dynamics_are_warned_about() {
    let one = |ss: &StateSpace| {
        let s = Spec {
            controlled: vec![("x0".into(), 3.0)],
            outer: vec![],
            command_feedback: vec![],
        };
        inversion::invert(ss, &s).unwrap()
    };
    use inversion::Warning;
    // Zero dynamics 0 − B₂B₁⁻¹A₁₂ = −(b₂/b₁)·a₁₂: −(−1)(2) = +2, unstable; with b₂ = 3, −6.
    let inv = one(&synthetic(&[-1.0, 2.0, 1.0, 0.0], &[1.0, -1.0], 2));
    assert!((inv.zero_dynamics.a[(0, 0)] - 2.0).abs() < 1e-12);
    assert!(
        matches!(inv.warnings[..], [Warning::UnstableZeroDynamics { .. }]),
        "{:?}",
        inv.warnings
    );
    let inv = one(&synthetic(&[-1.0, 2.0, 1.0, 0.0], &[1.0, 3.0], 2));
    assert!((inv.zero_dynamics.a[(0, 0)] + 6.0).abs() < 1e-12 && inv.warnings.is_empty());
    // An oscillation ω_n = 2, ζ = 0.025 left alone by the inversion: lightly damped.
    #[rustfmt::skip]
    let a = [
        -1.0, 0.0, 0.0,
        0.0, 0.0, 1.0,
        0.0, -4.0, -0.1,
    ];
    let inv = one(&synthetic(&a, &[1.0, 0.0, 0.0], 3));
    match &inv.warnings[..] {
        [Warning::LightlyDampedZeroDynamics { zeta, .. }] => assert!((zeta - 0.025).abs() < 1e-9),
        w => panic!("{w:?}"),
    }
    // x0/x0_c = 3/(s + 3) whatever the rest does.
    let tfs = inversion::command_transfers(&inv.closed_loop).unwrap();
    let g = tfs.iter().find(|f| f.output.name == "x0").unwrap();
    assert!((g.numerator[0] - 3.0).abs() < 1e-12 && (g.denominator[1] - 3.0).abs() < 1e-12);
}
