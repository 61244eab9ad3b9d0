//! Modal analysis against Durham, *Aircraft Flight Dynamics and Control* (2013):
//! A-4 Skyhawk longitudinal (§10.1, Tables 10.1–10.2) and lateral-directional (§10.2,
//! Tables 10.3–10.4), the M2-F2 lifting body (eqs. 12.35–12.37) and the relaxed-stability
//! airplane of ch. 12 problems 1–2. The book's printed A matrices are the inputs.
//!
//! Tolerances: the book prints its results to 3 significant figures (4 decimals for the
//! sensitivities), but computed them from matrices carried to full precision, whereas the
//! printed A matrices we feed in have 3 significant figures. A tolerance of half a unit in
//! the last printed digit is used where that suffices; where the rounding of the book's
//! own intermediate values (or of the inputs) moves the answer further, the tolerance is one
//! or two units and a comment says why.

use nalgebra::{Complex, DMatrix};
use phugoid::modes::{
    self, InitialCondition, LateralLiteral, LongitudinalLiteral, ModeKind, Scaling, Stability,
    WarningKind,
};
use phugoid::state_space::{Signal, StateSpace};

fn model(name: &str, states: &[(&str, &str)], a: &[f64]) -> StateSpace {
    let n = states.len();
    StateSpace {
        name: name.into(),
        states: states.iter().map(|(s, u)| Signal::new(s, u)).collect(),
        inputs: vec![],
        a: DMatrix::from_row_slice(n, n, a),
        b: DMatrix::zeros(n, 0),
        time_unit: "s".into(),
        outputs: Vec::new(),
    }
}

/// Durham §10.1.1, A_Long of the A-4 at sea level, Mach 0.4; states (u, α, q, θ).
fn a4_longitudinal() -> StateSpace {
    model(
        "longitudinal",
        &[
            ("u", "ft/s"),
            ("alpha", "rad"),
            ("q", "rad/s"),
            ("theta", "rad"),
        ],
        &[
            -1.52e-2, -2.26, 0.0, -32.2, //
            -3.16e-4, -0.877, 0.998, 0.0, //
            1.08e-4, -9.47, -1.46, 0.0, //
            0.0, 0.0, 1.0, 0.0,
        ],
    )
}

/// Durham §10.2.1, A_LD of the A-4; states (β, p, r, φ).
fn a4_lateral() -> StateSpace {
    model(
        "lateral",
        &[
            ("beta", "rad"),
            ("p", "rad/s"),
            ("r", "rad/s"),
            ("phi", "rad"),
        ],
        &[
            -0.248, 0.0, -1.0, 0.072, //
            -23.0, -1.68, 0.808, 0.0, //
            13.5, -0.0356, -0.589, 0.0, //
            0.0, 1.0, 0.0, 0.0,
        ],
    )
}

/// Durham eq. 12.35, the M2-F2 lateral-directional A (angles in degrees).
fn m2f2() -> StateSpace {
    model(
        "lateral",
        &[
            ("beta", "deg"),
            ("p", "deg/s"),
            ("r", "deg/s"),
            ("phi", "deg"),
        ],
        &[
            -0.4183, 0.0, -1.0, 0.0919, //
            -115.0, -0.885, 1.18, 0.0, //
            8.50, 0.136, -0.794, 0.0, //
            0.0, 1.0, 0.0, 0.0,
        ],
    )
}

/// Durham ch. 12 problem 1 (Stevens & Lewis relaxed-stability fighter); states (V, α, q, θ).
fn relaxed_longitudinal() -> StateSpace {
    model(
        "longitudinal",
        &[
            ("V", "ft/s"),
            ("alpha", "rad"),
            ("q", "rad/s"),
            ("theta", "rad"),
        ],
        &[
            -1.93e-2, 8.82, -0.575, -32.2, //
            -2.54e-4, -1.02, 0.905, 0.0, //
            2.95e-12, 0.822, -1.08, 0.0, //
            0.0, 0.0, 1.0, 0.0,
        ],
    )
}

/// Durham ch. 12 problem 2; states (β, p, r, φ).
fn problem_12_2() -> StateSpace {
    model(
        "lateral",
        &[
            ("beta", "rad"),
            ("p", "rad/s"),
            ("r", "rad/s"),
            ("phi", "rad"),
        ],
        &[
            0.322, 0.0364, -0.992, 0.064, //
            -30.6, -3.68, 0.665, 0.0, //
            8.54, -0.0254, -0.476, 0.0, //
            0.0, 1.0, 0.0, 0.0,
        ],
    )
}

#[track_caller]
fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, book {want}, tolerance {tol}"
    );
}

fn mode(a: &modes::ModalAnalysis, kind: ModeKind) -> &modes::Mode {
    a.modes
        .iter()
        .find(|m| m.kind == kind)
        .unwrap_or_else(|| panic!("no {kind:?} mode in {:?}", a.modes))
}

// ---------------------------------------------------------------------------------------
// A-4 longitudinal, §10.1.2 and Table 10.1
// ---------------------------------------------------------------------------------------

#[test]
fn a4_longitudinal_eigenvalues_and_table_10_1() {
    let a = modes::analyze(&a4_longitudinal()).unwrap();
    assert_eq!(a.modes.len(), 2);
    assert!(a.warnings.is_empty(), "{:?}", a.warnings);
    let sp = mode(&a, ModeKind::ShortPeriod);
    let ph = mode(&a, ModeKind::Phugoid);
    assert_eq!((sp.number, ph.number), (1, 2));
    // λ_1,2 = −1.17 ± j3.06, λ_3,4 = −0.0067 ± j0.096 (printed digits ± half a unit).
    close(sp.eigenvalue.re, -1.17, 0.005, "short period sigma");
    close(sp.eigenvalue.im, 3.06, 0.005, "short period omega_d");
    close(ph.eigenvalue.re, -0.0067, 0.00005, "phugoid sigma");
    close(ph.eigenvalue.im, 0.096, 0.0005, "phugoid omega_d");
    // ω_n = 3.27 rad/s, ζ = 0.357 (short period).
    close(sp.metrics.wn.unwrap(), 3.27, 0.005, "short period wn");
    close(sp.metrics.zeta.unwrap(), 0.357, 0.0005, "short period zeta");
    // Phugoid ω_n = 0.0962, ζ = 0.0696: the book read these from its rounded quadratic
    // s² + 0.0134 s + 0.00925 (√0.00925 = 0.09618, 0.0134/(2·0.09618) = 0.0697); from the
    // roots themselves ω_n = 0.09627 and ζ = 0.0698. Tolerance: one unit of the 3rd digit
    // plus the rounding of the quadratic's coefficients.
    close(ph.metrics.wn.unwrap(), 0.0962, 0.0001, "phugoid wn");
    close(ph.metrics.zeta.unwrap(), 0.0696, 0.0003, "phugoid zeta");
    // Table 10.1. The book evaluated t½ = ln(1/2)/σ with σ rounded to −1.17 (0.5924 s);
    // σ = −1.16938 gives 0.5927 s, so the tolerance is one unit of the last digit.
    close(
        sp.metrics.t_half.unwrap(),
        0.592,
        0.001,
        "short period t_half",
    );
    close(
        sp.metrics.period.unwrap(),
        2.05,
        0.005,
        "short period period",
    );
    close(
        sp.metrics.cycles_half.unwrap(),
        0.289,
        0.0005,
        "short period N_half",
    );
    close(ph.metrics.t_half.unwrap(), 103.0, 0.5, "phugoid t_half");
    close(ph.metrics.period.unwrap(), 65.4, 0.05, "phugoid period");
    // N½ = 1.57 in the book is 103/65.4 = 1.575 from the rounded entries above it; from the
    // unrounded t½ and T it is 1.577. Tolerance one unit of the last digit.
    close(
        ph.metrics.cycles_half.unwrap(),
        1.57,
        0.01,
        "phugoid N_half",
    );
    assert_eq!(sp.metrics.stability, Stability::Stable);
    assert_eq!(ph.metrics.stability, Stability::Stable);
    assert_eq!(sp.metrics.tau, None);
}

#[test]
fn a4_longitudinal_sensitivity_table_10_2() {
    let a = modes::analyze(&a4_longitudinal()).unwrap();
    let s = a.sensitivity.as_ref().unwrap();
    // Table 10.2, rows u, α, q, θ; columns λ1, λ2 (short period), λ3, λ4 (phugoid). The
    // phugoid column of the printed table is garbled ("0.0039 0.0048 0.0039"); since each
    // row sums to 1 it is 0.4995, 0.0048, 0.0039, 0.4996.
    let book = [
        [0.0005, 0.0005, 0.4995, 0.4995],
        [0.4952, 0.4952, 0.0048, 0.0048],
        [0.4961, 0.4961, 0.0039, 0.0039],
        [0.0004, 0.0004, 0.4996, 0.4996],
    ];
    for i in 0..4 {
        for j in 0..4 {
            close(s[i][j], book[i][j], 0.00005, &format!("S[{i}][{j}]"));
        }
        close(s[i].iter().sum::<f64>(), 1.0, 1e-12, "row sum");
    }
    // Durham: "approximate the short period using α and q, the phugoid using u and θ".
    assert_eq!(mode(&a, ModeKind::ShortPeriod).dominant_states, vec![1, 2]);
    assert_eq!(mode(&a, ModeKind::Phugoid).dominant_states, vec![0, 3]);
}

/// Compare an eigenvector with the book's, up to a complex scale factor: the ratios to the
/// reference entry must agree within `rel` of their magnitude (plus `abs` for tiny entries).
#[track_caller]
fn same_direction(ours: &[modes::Root], book: &[Complex<f64>], reference: usize, rel: f64) {
    let o: Vec<Complex<f64>> = ours.iter().map(|r| r.complex()).collect();
    for k in 0..book.len() {
        let ro = o[k] / o[reference];
        let rb = book[k] / book[reference];
        assert!(
            (ro - rb).norm() <= rel * rb.norm() + 1e-12,
            "entry {k}: ours {ro}, book {rb}"
        );
    }
}

#[test]
fn a4_longitudinal_eigenvectors_10_1_3() {
    let a = modes::analyze(&a4_longitudinal()).unwrap();
    let c = Complex::new;
    // §10.1.3 v1 (short period) and v3 (phugoid), MATLAB's unit-norm scaling.
    let v1 = [
        c(3.66e-2, 0.946),
        c(8.01e-2, 5.18e-2),
        c(-0.182, 0.231),
        c(8.56e-2, 2.68e-2),
    ];
    let v3 = [
        c(4.90e-2, -0.999),
        c(-3.76e-6, 3.27e-5),
        c(9.08e-6, -2.88e-4),
        c(-2.99e-3, 1.14e-4),
    ];
    // Entries printed to 3 figures: each ratio carries up to ~1% rounding.
    same_direction(&a.eigenvectors[0], &v1, 0, 0.01);
    // The phugoid α entry (3.3e-5) is a small difference of printed A entries; it agrees
    // to 1.5%, the others to 1%.
    same_direction(&a.eigenvectors[2], &v3, 0, 0.015);
    // Normalization: largest entry exactly 1 (u in both modes, unscaled).
    assert_eq!(a.eigenvectors[0][0], modes::Root { re: 1.0, im: 0.0 });
    // Polar form: v1 = 0.947∠87.8°, 0.0954∠32.9°, 0.294∠128.3°, 0.0897∠17.4°; relative to u
    // the phases are −54.9°, 40.5°, −70.4° and the magnitudes 0.1007, 0.3105, 0.0947.
    let t = phugoid::report::modes::eigenvector_table(&a, None);
    let row = |state: &str| {
        t.rows
            .iter()
            .find(|r| r[1] == "1".into() && r[3] == state.into())
            .unwrap()
            .clone()
    };
    let num = |v: &phugoid::report::Value| match v {
        phugoid::report::Value::Number(x) => *x,
        _ => panic!("not a number"),
    };
    for (state, mag, phase) in [
        ("alpha", 0.0954 / 0.947, 32.9 - 87.8),
        ("q", 0.294 / 0.947, 128.3 - 87.8),
        ("theta", 0.0897 / 0.947, 17.4 - 87.8),
    ] {
        let r = row(state);
        close(num(&r[8]), mag, 0.01 * mag, &format!("|v1 {state}|"));
        close(num(&r[9]), phase, 0.3, &format!("phase v1 {state}"));
    }
}

#[test]
fn a4_scaled_eigenvectors_show_short_period_at_constant_speed() {
    // §10.1.3: with û = u/V (V = 446.6 ft/s) and q̂ = q c̄/2V (c̄ = 10.8 ft) the short period
    // "occurs at almost constant speed, and is dominated by changes in α and θ".
    let a = modes::analyze(&a4_longitudinal()).unwrap();
    let sc = Scaling {
        airspeed: 446.6,
        chord: Some(10.8),
        span: Some(27.5),
    };
    let v = modes::eigenvector(&a, 0, Some(&sc));
    let mags: Vec<f64> = v.iter().map(|r| r.complex().norm()).collect();
    // Largest is α, then θ; û and q̂ are small.
    assert_eq!(mags[1], 1.0);
    assert!(
        mags[3] > 0.9 && mags[0] < 0.03 && mags[2] < 0.04,
        "{mags:?}"
    );
    // Phugoid: "even if u is scaled by V it is still much larger than α and q, and only
    // slightly smaller than θ".
    let p = modes::eigenvector(&a, 2, Some(&sc));
    let pm: Vec<f64> = p.iter().map(|r| r.complex().norm()).collect();
    assert_eq!(pm[3], 1.0);
    assert!(
        pm[0] > 0.7 && pm[0] < 1.0 && pm[1] < 0.02 && pm[2] < 0.01,
        "{pm:?}"
    );
}

#[test]
fn a4_longitudinal_numerical_approximations_10_1_4() {
    let ss = a4_longitudinal();
    let a = modes::analyze(&ss).unwrap();
    let (ap, w) = modes::numerical_approximations(&ss, &a);
    assert!(w.is_empty());
    let sp = ap.iter().find(|x| x.kind == ModeKind::ShortPeriod).unwrap();
    assert_eq!(sp.states, vec!["alpha", "q"]);
    // Ã_SP = [−0.877 0.998; −9.47 −1.46], λ̃ = −1.17 ± j3.06.
    assert_eq!(sp.matrix, vec![vec![-0.877, 0.998], vec![-9.47, -1.46]]);
    close(sp.root.re, -1.17, 0.005, "SP approx sigma");
    close(sp.root.im, 3.06, 0.005, "SP approx omega_d");
    let ph = ap.iter().find(|x| x.kind == ModeKind::Phugoid).unwrap();
    assert_eq!(ph.states, vec!["u", "theta"]);
    // Ã_Ph = [−1.50e−2 −32.2; 2.877e−4 0]. The book's text starts this row from "−1.51e−2"
    // (A_Long prints −1.52e−2) and subtracts 2.26 α_ss: −0.0152 + 2.26·3.295e−5 = −0.01513,
    // so our entry is −0.0151; the book's own later remark ("changed from −1.51e−2 to
    // −1.53e−2") is inconsistent with both. The q_ss entry agrees to its 4 printed digits.
    close(ph.matrix[0][0], -1.51e-2, 0.00005, "phugoid a11");
    close(ph.matrix[1][0], 2.877e-4, 0.00000005, "phugoid a21");
    // α_ss = −3.295e−5 u follows from the same solve; λ̃ = −0.0075 ± j0.096.
    close(ph.root.re, -0.0075, 0.00007, "phugoid approx sigma");
    close(ph.root.im, 0.096, 0.0005, "phugoid approx omega_d");
    // "overestimates the damping term by almost 15%".
    let over = ph.root.re / a.modes[1].eigenvalue.re - 1.0;
    assert!(over > 0.10 && over < 0.15, "{over}");
}

/// Appendix A data of the A-4 (Tables A.1, A.2; sea level, Mach 0.4, V = 446.6 ft/s),
/// reduced to dimensional derivatives exactly as Durham's `Lin` m-file does.
struct A4 {
    m: f64,
    v: f64,
    g: f64,
    qs: f64,
    qsov: f64,
    b: f64,
    c: f64,
}

fn a4_data() -> A4 {
    let g = 32.174;
    let rho = 0.0023769;
    let v = 446.6;
    let s = 260.0;
    let qs = 0.5 * rho * v * v * s;
    A4 {
        m: 17578.0 / g,
        v,
        g,
        qs,
        qsov: qs / v,
        b: 27.5,
        c: 10.8,
    }
}

#[test]
fn a4_literal_short_period_10_1() {
    let d = a4_data();
    let (cl, cd) = (0.28, 0.03);
    let lit = LongitudinalLiteral {
        airspeed: d.v,
        mass: d.m,
        i_yy: 25900.0,
        g: d.g,
        lift: d.qs * cl,
        drag: d.qs * cd,
        x_u: -2.0 * d.qsov * cd,
        t_u: 0.0,
        z_u: -2.0 * d.qsov * cl,
        z_w: -d.qsov * (cd + 3.45),
        z_q: 0.0,
        m_w: d.qsov * d.c * -0.38,
        m_q: d.qs * d.c * d.c * -3.60 / (2.0 * d.v),
    };
    let out = modes::literal_longitudinal(&lit).unwrap();
    let sp = &out[0];
    assert_eq!(sp.equation, "10.1");
    // Ã_SP = [−0.879 1.00; −9.77 −1.12], λ̃_SP = −1.00 ± j3.12, ω_n 3.28, ζ 0.307.
    let want = [[-0.879, 1.00], [-9.77, -1.12]];
    for (row, want_row) in sp.matrix.iter().zip(want) {
        for (x, w) in row.iter().zip(want_row) {
            close(*x, w, 0.005, "literal SP matrix");
        }
    }
    close(sp.root.re, -1.00, 0.005, "literal SP sigma");
    close(sp.root.im, 3.12, 0.005, "literal SP omega_d");
    let m = modes::metrics(sp.root.complex(), 0.0);
    close(m.wn.unwrap(), 3.28, 0.005, "literal SP wn");
    // The book prints ζ = 0.307, but its own root −1.00 ± j3.12 has ζ = 1.00/3.276 = 0.305,
    // as do the printed matrix (0.3047) and ours: 0.307 is not reproducible from the
    // book's numbers. We test against 0.305.
    close(m.zeta.unwrap(), 0.305, 0.0005, "literal SP zeta");
    // Phugoid 10.2e–f: ω_n = √2 L/(mV), ζ = 1/(√2 L/D); the book prints no numbers. With
    // L = q̄S C_L the exact phugoid (ω_n 0.0963, ζ 0.0698) is approximated by 0.0999, 0.0758.
    let ef = out.iter().find(|x| x.equation == "10.2e-f").unwrap();
    let m = modes::metrics(ef.root.complex(), 0.0);
    close(
        m.wn.unwrap(),
        2f64.sqrt() * lit.lift / (d.m * d.v),
        1e-12,
        "10.2e",
    );
    close(
        m.zeta.unwrap(),
        1.0 / (2f64.sqrt() * cl / cd),
        1e-12,
        "10.2f",
    );
    // 10.2c and 10.2d coincide when X_u = −2D/V and Z_u = −2L/V (Durham's derivation).
    let (c, dd) = (&out[2], &out[3]);
    assert!((c.root.complex() - dd.root.complex()).norm() < 1e-12);
    let a = modes::analyze(&a4_longitudinal()).unwrap();
    let matched = modes::match_literal(&a, &out);
    assert!(matched.iter().all(|x| x.error.is_some()));
    assert_eq!(matched[1].mode, 2);
}

#[test]
fn a4_literal_lateral_10_4_to_10_6() {
    let d = a4_data();
    let qsbov = d.qsov * d.b;
    // Appendix A derivatives (I_xz neglected, as Durham's literal forms assume).
    let unprimed = LateralLiteral {
        airspeed: d.v,
        mass: d.m,
        i_xx: 8090.0,
        i_zz: 29200.0,
        g: d.g,
        y_v: d.qsov * -0.98,
        y_p: 0.0,
        y_r: 0.0,
        l_v: qsbov * -0.12,
        l_p: qsbov * d.b * -0.26 / 2.0,
        l_r: qsbov * d.b * 0.14 / 2.0,
        n_v: qsbov * 0.25,
        n_p: qsbov * d.b * 0.022 / 2.0,
        n_r: qsbov * d.b * -0.35 / 2.0,
    };
    let out = modes::literal_lateral(&unprimed).unwrap();
    // Simplified spiral g(L_v N_r − L_r N_v)/(V L_p N_v): λ̃_S = −0.00776.
    let s = out
        .iter()
        .find(|x| x.equation == "10.6 simplified")
        .unwrap();
    close(s.root.re, -0.00776, 0.000005, "simplified spiral");
    // Simplified Dutch roll: the book's λ = −0.419 ± j3.67 is reproduced only with the
    // I_xz-coupled ("primed") derivatives that appear in A_LD itself: Y_v/m = −0.248,
    // V N_v/I_zz = 13.5, N_r/I_zz = −0.589. With the Appendix A derivatives and I_xz = 0
    // it is −0.4365 ± j3.80. So the book mixed the two sets in its two examples.
    let primed = LateralLiteral {
        airspeed: d.v,
        mass: 1.0,
        i_xx: 1.0,
        i_zz: 1.0,
        g: 0.072 * d.v,
        y_v: -0.248,
        y_p: 0.0,
        y_r: 0.0,
        l_v: -23.0 / d.v,
        l_p: -1.68,
        l_r: 0.808,
        n_v: 13.5 / d.v,
        n_p: -0.0356,
        n_r: -0.589,
    };
    let p = modes::literal_lateral(&primed).unwrap();
    let dr = p.iter().find(|x| x.equation == "10.5 simplified").unwrap();
    // σ = (−0.248 − 0.589)/2 = −0.4185 exactly, which the book rounds to −0.419.
    close(dr.root.re, -0.419, 0.0005 + 1e-12, "simplified DR sigma");
    close(dr.root.im, 3.67, 0.005, "simplified DR omega_d");
    let dr_u = out
        .iter()
        .find(|x| x.equation == "10.5 simplified")
        .unwrap();
    close(
        dr_u.root.re,
        -0.4365,
        0.00005,
        "unprimed simplified DR sigma (ours)",
    );
    // Roll 10.4 with the primed L_p is the numerical −1.68 of §10.2.4.
    close(p[0].root.re, -1.68, 1e-12, "roll 10.4");
    // The full 10.6b with the primed set reproduces the numerical spiral approximation
    // (−0.0080; see the numerical test for the book's −0.0081).
    let s6 = p.iter().find(|x| x.equation == "10.6b").unwrap();
    close(s6.root.re, -0.0080, 0.00005, "spiral 10.6b");
    // Full 10.5b equals the §9.4.2 reduction with p fast (Y_p = Y_r = 0 here).
    let db = p.iter().find(|x| x.equation == "10.5b").unwrap();
    let ss = a4_lateral();
    let a = modes::analyze(&ss).unwrap();
    let (num, _) = modes::numerical_approximations(&ss, &a);
    let ndr = num.iter().find(|x| x.kind == ModeKind::DutchRoll).unwrap();
    assert!((db.root.complex() - ndr.root.complex()).norm() < 1e-12);
}

// ---------------------------------------------------------------------------------------
// A-4 lateral-directional, §10.2.2 and Table 10.3
// ---------------------------------------------------------------------------------------

#[test]
fn a4_lateral_eigenvalues_and_table_10_3() {
    let a = modes::analyze(&a4_lateral()).unwrap();
    assert!(a.warnings.is_empty(), "{:?}", a.warnings);
    let dr = mode(&a, ModeKind::DutchRoll);
    let roll = mode(&a, ModeKind::Roll);
    let spiral = mode(&a, ModeKind::Spiral);
    // λ1,2 = −0.340 ± j3.70, λ3 = −1.83, λ4 = −7.51e−3; ω_n 3.71, ζ 0.0914.
    close(dr.eigenvalue.re, -0.340, 0.0005, "DR sigma");
    close(dr.eigenvalue.im, 3.70, 0.005, "DR omega_d");
    close(roll.eigenvalue.re, -1.83, 0.005, "roll");
    close(spiral.eigenvalue.re, -7.51e-3, 0.000005, "spiral");
    // ω_n = 3.7174 prints as 3.72; the book's 3.71 is √13.8 = 3.715 from its rounded
    // quadratic s² + 0.679 s + 13.8. One unit of the last digit.
    close(dr.metrics.wn.unwrap(), 3.71, 0.01, "DR wn");
    // ζ = 0.09134; the book's 0.0914 is 0.679/(2√13.8) from the same rounded quadratic.
    close(dr.metrics.zeta.unwrap(), 0.0914, 0.0001, "DR zeta");
    // Table 10.3.
    close(dr.metrics.t_half.unwrap(), 2.04, 0.005, "DR t_half");
    close(dr.metrics.period.unwrap(), 1.70, 0.005, "DR period");
    close(dr.metrics.cycles_half.unwrap(), 1.2, 0.05, "DR N_half");
    close(roll.metrics.t_half.unwrap(), 0.379, 0.0005, "roll t_half");
    close(spiral.metrics.t_half.unwrap(), 92.3, 0.05, "spiral t_half");
    assert_eq!(roll.metrics.period, None);
    // Time constants τ = −1/λ.
    close(roll.metrics.tau.unwrap(), 1.0 / 1.83, 0.002, "roll tau");
    close(
        spiral.metrics.tau.unwrap(),
        1.0 / 7.51e-3,
        0.1,
        "spiral tau",
    );
}

#[test]
fn a4_lateral_sensitivity_table_10_4() {
    let a = modes::analyze(&a4_lateral()).unwrap();
    let s = a.sensitivity.as_ref().unwrap();
    // Table 10.4, rows β, p, r, φ; columns λ1, λ2 (Dutch roll), λ3 (roll), λ4 (spiral). The
    // φ row prints "0.0147 0.0127": conjugate columns are equal and the row sums to 1 only
    // with 0.0147, so 0.0127 is a misprint.
    let book = [
        [0.4931, 0.4931, 0.0135, 0.0003],
        [0.0207, 0.0207, 0.9545, 0.0041],
        [0.4506, 0.4506, 0.0385, 0.0604],
        [0.0147, 0.0147, 0.0522, 0.9184],
    ];
    // Several entries differ by one unit of the 4th decimal (0.0136 vs 0.0135, 0.0208 vs
    // 0.0207, …): the book's matrix carried more digits than the printed A_LD, and moving
    // e.g. A(3,3) from −0.589 to −0.5894 shifts them by that much. Tolerance 1.5 units.
    for i in 0..4 {
        for j in 0..4 {
            close(s[i][j], book[i][j], 0.00015, &format!("S[{i}][{j}]"));
        }
    }
    // "β and r are dominant in the Dutch roll mode, p in the roll mode, and φ in the spiral".
    assert_eq!(mode(&a, ModeKind::DutchRoll).dominant_states, vec![0, 2]);
    assert_eq!(mode(&a, ModeKind::Roll).dominant_states, vec![1]);
    assert_eq!(mode(&a, ModeKind::Spiral).dominant_states, vec![3]);
}

#[test]
fn a4_lateral_eigenvectors_10_2_3() {
    let a = modes::analyze(&a4_lateral()).unwrap();
    let c = Complex::new;
    let v1 = [
        c(-0.0601, 0.126),
        c(-0.495, -0.651),
        c(0.450, 0.245),
        c(-0.162, 0.149),
    ];
    let v3 = [
        c(-0.00480, 0.0),
        c(-0.878, 0.0),
        c(0.0269, 0.0),
        c(0.479, 0.0),
    ];
    let v4 = [
        c(0.00305, 0.0),
        c(-0.00749, 0.0),
        c(0.0711, 0.0),
        c(0.997, 0.0),
    ];
    same_direction(&a.eigenvectors[0], &v1, 1, 0.01);
    // The roll vector's β entry (−0.00480) is the least accurate (1.8%: a difference of
    // printed entries), the others agree to 1%.
    same_direction(&a.eigenvectors[2], &v3, 1, 0.02);
    same_direction(&a.eigenvectors[3], &v4, 3, 0.01);
    // |φ/β| = 0.220/0.140 = 1.57 (the quotient of rounded magnitudes is 1.571; ours 1.574).
    close(a.phi_over_beta.unwrap(), 1.57, 0.005, "phi/beta");
}

#[test]
fn a4_lateral_numerical_approximations_10_2_4() {
    let ss = a4_lateral();
    let a = modes::analyze(&ss).unwrap();
    let (ap, w) = modes::numerical_approximations(&ss, &a);
    assert!(w.is_empty());
    let roll = ap.iter().find(|x| x.kind == ModeKind::Roll).unwrap();
    // ṗ = −1.68 p.
    assert_eq!(roll.states, vec!["p"]);
    close(roll.root.re, -1.68, 1e-12, "roll approx");
    let dr = ap.iter().find(|x| x.kind == ModeKind::DutchRoll).unwrap();
    assert_eq!(dr.states, vec!["beta", "r"]);
    // Ã_DR = [−0.248 −1; 14.0 −0.607], λ̃ = −0.428 ± j3.74. The book's ṙ row uses
    // A(3,3) = −0.590 where A_LD prints −0.589, giving −0.607 where we get −0.606 and
    // σ = −0.4275 where we get −0.4271: tolerance one unit of the last digit.
    close(dr.matrix[1][0], 14.0, 0.05, "DR a21");
    close(dr.matrix[1][1], -0.607, 0.001, "DR a22");
    close(dr.root.re, -0.428, 0.001, "DR approx sigma");
    close(dr.root.im, 3.74, 0.005, "DR approx omega_d");
    let damping = modes::metrics(dr.root.complex(), 0.0).zeta.unwrap();
    close(damping, 0.114, 0.0005, "DR approx zeta");
    let sp = ap.iter().find(|x| x.kind == ModeKind::Spiral).unwrap();
    // φ̇ = −0.0081 φ (book). With the printed A_LD (−0.589) we get −0.00800; with the
    // book's −0.590 the same procedure gives −0.00806, which the book rounds to −0.0081.
    close(sp.root.re, -0.0081, 0.00011, "spiral approx");
    let mut book = ss.clone();
    book.a[(2, 2)] = -0.590;
    let ab = modes::analyze(&book).unwrap();
    let (apb, _) = modes::numerical_approximations(&book, &ab);
    let spb = apb.iter().find(|x| x.kind == ModeKind::Spiral).unwrap();
    close(
        spb.root.re,
        -0.0081,
        0.00005,
        "spiral approx (A33 = -0.590)",
    );
}

// ---------------------------------------------------------------------------------------
// M2-F2, eqs. 12.35–12.37: coupled roll–spiral
// ---------------------------------------------------------------------------------------

#[test]
fn m2f2_coupled_roll_spiral_12_36() {
    let a = modes::analyze(&m2f2()).unwrap();
    assert_eq!(a.modes.len(), 2);
    let dr = mode(&a, ModeKind::DutchRoll);
    let rs = mode(&a, ModeKind::RollSpiral);
    assert_eq!(rs.name(), "coupled roll-spiral");
    // λ_DR = −0.993 ± j2.77 (ζ 0.337, ω_n 2.94).
    close(dr.eigenvalue.re, -0.993, 0.0005, "DR sigma");
    close(dr.eigenvalue.im, 2.77, 0.005, "DR omega_d");
    close(dr.metrics.zeta.unwrap(), 0.337, 0.0005, "DR zeta");
    close(dr.metrics.wn.unwrap(), 2.94, 0.005, "DR wn");
    // λ_RS = −0.0559 ± j0.927 (ζ 0.0601, ω_n 0.929). We get σ = −0.05571: the real part is
    // 1/50 of ω_n, so rounding A to its printed 3–4 figures moves it by ~0.3% (perturbing
    // A(2,1) = −115.0 by its half-unit 0.05 alone moves σ_RS by 1e−4). Tolerance 3 units.
    close(rs.eigenvalue.re, -0.0559, 0.0003, "RS sigma");
    close(rs.eigenvalue.im, 0.927, 0.0005, "RS omega_d");
    close(rs.metrics.zeta.unwrap(), 0.0601, 0.0003, "RS zeta");
    close(rs.metrics.wn.unwrap(), 0.929, 0.0005, "RS wn");
    // ζω_n = 0.0559 rad/s fails the coupled roll-spiral Level 3 limit 0.15 (Durham §12.2.4).
    assert!(-rs.eigenvalue.re < 0.15);
    // Sensitivity, eq. 12.37.
    let s = a.sensitivity.as_ref().unwrap();
    let book = [
        [0.4233, 0.4233, 0.0767, 0.0767],
        [0.1186, 0.1186, 0.3814, 0.3814],
        [0.2567, 0.2567, 0.2433, 0.2433],
        [0.1031, 0.1031, 0.3969, 0.3969],
    ];
    for i in 0..4 {
        for j in 0..4 {
            close(s[i][j], book[i][j], 0.00015, &format!("S[{i}][{j}]"));
        }
    }
    // "There is not a single state, or even a pair of states that dominate either mode":
    // no §9.4.2 reduction exists.
    let (ap, _) = modes::numerical_approximations(&m2f2(), &a);
    assert!(ap.is_empty());
}

// ---------------------------------------------------------------------------------------
// Ch. 12 problems 1–2
// ---------------------------------------------------------------------------------------

#[test]
fn relaxed_stability_real_short_period_and_phugoid_roots() {
    // Problem 12.1: "The short period and phugoid roots have combined to create two real
    // roots and one complex conjugate pair." No numbers are printed; numpy 2 gives
    // −1.91349042, −0.15153625 ± j0.11471747, +0.09726292.
    let a = modes::analyze(&relaxed_longitudinal()).unwrap();
    assert_eq!(a.modes.len(), 3);
    let real: Vec<_> = a.modes.iter().filter(|m| !m.oscillatory).collect();
    assert_eq!(real.len(), 2);
    let sp = mode(&a, ModeKind::ShortPeriodReal);
    close(
        sp.eigenvalue.re,
        -1.91349042,
        5e-9,
        "real short period root",
    );
    let ph = mode(&a, ModeKind::PhugoidReal);
    close(ph.eigenvalue.re, 0.09726292, 5e-9, "real phugoid root");
    assert_eq!(ph.metrics.stability, Stability::Unstable);
    close(
        ph.metrics.t_double.unwrap(),
        std::f64::consts::LN_2 / 0.09726292,
        1e-4,
        "t_double",
    );
    assert!(ph.metrics.tau.unwrap() < 0.0);
    let c = mode(&a, ModeKind::CoupledLongitudinal);
    close(c.eigenvalue.re, -0.15153625, 5e-9, "coupled sigma");
    close(c.eigenvalue.im, 0.11471747, 5e-9, "coupled omega_d");
}

#[test]
fn problem_12_2_lateral_modes() {
    // No roots are printed; numpy 2 gives −3.6222752, −0.09737132 ± j3.03910269,
    // −0.01698216.
    let a = modes::analyze(&problem_12_2()).unwrap();
    close(
        mode(&a, ModeKind::Roll).eigenvalue.re,
        -3.6222752,
        5e-8,
        "roll",
    );
    let dr = mode(&a, ModeKind::DutchRoll);
    close(dr.eigenvalue.re, -0.09737132, 5e-9, "DR sigma");
    close(dr.eigenvalue.im, 3.03910269, 5e-9, "DR omega_d");
    // ζ_DR ≈ 0.032 — the problem asks to raise it to ≈ 0.7.
    assert!(dr.metrics.zeta.unwrap() < 0.04);
    close(
        mode(&a, ModeKind::Spiral).eigenvalue.re,
        -0.01698216,
        5e-9,
        "spiral",
    );
}

// ---------------------------------------------------------------------------------------
// Height mode, integrators, degenerate cases
// ---------------------------------------------------------------------------------------

fn a4_with_altitude(x_h: f64, z_h: f64) -> StateSpace {
    let v = 446.6;
    model(
        "longitudinal",
        &[
            ("u", "ft/s"),
            ("alpha", "rad"),
            ("q", "rad/s"),
            ("theta", "rad"),
            ("h", "ft"),
        ],
        &[
            -1.52e-2, -2.26, 0.0, -32.2, x_h, //
            -3.16e-4, -0.877, 0.998, 0.0, z_h, //
            1.08e-4, -9.47, -1.46, 0.0, 0.0, //
            0.0, 0.0, 1.0, 0.0, 0.0, //
            0.0, -v, 0.0, v, 0.0,
        ],
    )
}

#[test]
fn altitude_integrator_and_height_mode() {
    // ḣ = V(θ − α) with no density gradient: h does not feed back, a zero root.
    let a = modes::analyze(&a4_with_altitude(0.0, 0.0)).unwrap();
    let int = mode(&a, ModeKind::Integrator);
    assert_eq!(int.name(), "integrator (h)");
    assert!(
        a.warnings
            .iter()
            .any(|w| w.kind == WarningKind::ZeroEigenvalue)
    );
    assert_eq!(int.metrics.t_half, None);
    assert_eq!(int.metrics.tau, None);
    // With the density gradient (scale height ≈ 30 000 ft: drag falls and lift falls with
    // height, X_h/m ≈ +1.1e−4 1/s², Z_h/(mV) ≈ 2.4e−6 1/(ft s)) the zero root becomes the
    // slow height mode, carried by h.
    let b = modes::analyze(&a4_with_altitude(1.13e-4, 2.4e-6)).unwrap();
    let hm = mode(&b, ModeKind::Height);
    assert!(hm.eigenvalue.re.abs() < 1e-3 && hm.eigenvalue.im == 0.0);
    assert!(hm.participation[4] > 0.9);
    mode(&b, ModeKind::ShortPeriod);
    mode(&b, ModeKind::Phugoid);
}

#[test]
fn heading_integrator() {
    let ss = model(
        "lateral",
        &[
            ("beta", "rad"),
            ("p", "rad/s"),
            ("r", "rad/s"),
            ("phi", "rad"),
            ("psi", "rad"),
        ],
        &[
            -0.248, 0.0, -1.0, 0.072, 0.0, //
            -23.0, -1.68, 0.808, 0.0, 0.0, //
            13.5, -0.0356, -0.589, 0.0, 0.0, //
            0.0, 1.0, 0.0, 0.0, 0.0, //
            0.0, 0.0, 1.0, 0.0, 0.0,
        ],
    );
    let a = modes::analyze(&ss).unwrap();
    assert_eq!(mode(&a, ModeKind::Integrator).name(), "integrator (psi)");
    mode(&a, ModeKind::DutchRoll);
    mode(&a, ModeKind::Roll);
    mode(&a, ModeKind::Spiral);
}

#[test]
fn unnamed_states_are_unidentified_not_guessed() {
    let mut ss = a4_lateral();
    for (i, s) in ss.states.iter_mut().enumerate() {
        *s = Signal::new(&format!("x{i}"), "1");
    }
    let a = modes::analyze(&ss).unwrap();
    assert!(a.modes.iter().all(|m| m.kind == ModeKind::Unidentified));
    assert!(
        a.warnings
            .iter()
            .any(|w| w.kind == WarningKind::Unidentified)
    );
    // The evidence is still there.
    assert!(a.modes.iter().all(|m| m.participation.len() == 4));
}

#[test]
fn repeated_defective_and_zero_roots_never_give_nan() {
    let cases = [
        // Double integrator (Jordan block at 0).
        vec![0.0, 1.0, 0.0, 0.0],
        // Repeated, non-defective.
        vec![-2.0, 0.0, 0.0, -2.0],
        // Undamped oscillator: neutral.
        vec![0.0, 1.0, -4.0, 0.0],
        // All zero.
        vec![0.0, 0.0, 0.0, 0.0],
    ];
    for a in cases {
        let ss = model("x", &[("theta", "rad"), ("q", "rad/s")], &a);
        let r = modes::analyze(&ss).unwrap();
        // serde_json writes NaN as null: check the numeric content directly instead.
        assert!(serde_json::to_string(&r).is_ok());
        assert!(
            r.eigenvectors
                .iter()
                .flatten()
                .all(|c| c.re.is_finite() && c.im.is_finite())
        );
        assert!(r.modal_rcond.is_finite());
        for m in &r.modes {
            for x in [
                Some(m.metrics.sigma),
                m.metrics.wn,
                m.metrics.zeta,
                m.metrics.period,
                m.metrics.t_half,
                m.metrics.tau,
            ]
            .into_iter()
            .flatten()
            {
                assert!(x.is_finite(), "{a:?}: {m:?}");
            }
            assert!(m.participation.iter().all(|p| p.is_finite()));
        }
        assert!(!r.warnings.is_empty(), "{a:?} should warn");
        let resp = modes::initial_condition_response(
            &ss,
            &InitialCondition::State(vec![1.0, 0.5]),
            2.0,
            0.1,
        )
        .unwrap();
        assert!(resp.numbers().all(|x| x.is_finite()));
        for t in [
            phugoid::report::modes::modes_table(&r),
            phugoid::report::modes::sensitivity_table(&r),
            phugoid::report::modes::eigenvector_table(&r, None),
        ] {
            let csv = phugoid::report::render_csv(&t).unwrap();
            assert!(!csv.contains("NaN") && !csv.contains("inf"), "{csv}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// Initial-condition response, eq. 9.8
// ---------------------------------------------------------------------------------------

#[test]
fn response_to_a_mode_stays_in_that_mode() {
    // x(0) = Re v_i excites only mode i (§9.4.1): the phugoid response decays as
    // e^{σt} with σ = −0.00672, its u/θ ratio fixed by the eigenvector.
    let ss = a4_longitudinal();
    let a = modes::analyze(&ss).unwrap();
    let r = modes::initial_condition_response(&ss, &InitialCondition::Mode(2), 200.0, 0.5).unwrap();
    assert_eq!(r.method, phugoid::state_space::response::Method::Modal);
    assert_eq!(r.t.len(), 401);
    assert_eq!(r.state(0)[0], 1.0);
    // After one period the amplitude has fallen by e^{σT}.
    let period = a.modes[1].metrics.period.unwrap();
    let k = (period / 0.5).round() as usize;
    let t = r.t[k];
    let lambda = a.modes[1].eigenvalue.complex();
    let v = a.eigenvectors[2][0].complex();
    let want = (v * (lambda * t).exp()).re;
    close(r.state(k)[0], want, 1e-9, "u(T)");
    // Agrees with the matrix exponential.
    let x0 = nalgebra::DVector::from_column_slice(r.state(0));
    let x = (&ss.a * 100.0).exp() * x0;
    for s in 0..4 {
        close(r.state(200)[s], x[s], 1e-9 * (1.0 + x[s].abs()), "expm");
    }
    // Tables.
    let t = phugoid::report::time_response_table(&r, "Initial-condition response");
    assert_eq!(
        t.columns,
        ["t_s", "u_ft_s", "alpha_rad", "q_rad_s", "theta_rad"]
    );
    assert!(modes::initial_condition_response(&ss, &InitialCondition::Mode(3), 1.0, 0.1).is_err());
    assert!(modes::initial_condition_response(&ss, &InitialCondition::Mode(0), 1.0, 0.1).is_err());
    assert!(
        modes::initial_condition_response(&ss, &InitialCondition::State(vec![1.0]), 1.0, 0.1)
            .is_err()
    );
    assert!(modes::initial_condition_response(&ss, &InitialCondition::Mode(1), 1.0, 0.0).is_err());
}

#[test]
fn tables_have_stable_unit_suffixed_columns() {
    let a = modes::analyze(&a4_longitudinal()).unwrap();
    let t = phugoid::report::modes::modes_table(&a);
    assert_eq!(
        t.columns,
        [
            "model",
            "mode",
            "name",
            "sigma_1_s",
            "omega_d_rad_s",
            "wn_rad_s",
            "zeta",
            "period_s",
            "t_half_s",
            "t_double_s",
            "cycles_half",
            "cycles_double",
            "tau_s",
            "stability",
            "participation"
        ]
    );
    let csv = phugoid::report::render_csv(&t).unwrap();
    assert!(
        csv.lines()
            .nth(1)
            .unwrap()
            .starts_with("longitudinal,1,short period,-1.1693")
    );
    let s = phugoid::report::modes::sensitivity_table(&a);
    assert_eq!(
        s.columns[2..],
        ["lambda_1", "lambda_2", "lambda_3", "lambda_4"]
    );
    let (ap, _) = modes::numerical_approximations(&a4_longitudinal(), &a);
    let at = phugoid::report::modes::approximation_table(&a, &ap);
    assert_eq!(at.rows.len(), 2);
    assert!(at.columns.contains(&"error_pct".to_string()));
}
