//! Transfer functions against Durham, *Aircraft Flight Dynamics and Control* (2013): the A-4
//! longitudinal matrix of transfer functions (eq. 10.3) and its steady states (§10.1.5), the
//! lateral-directional G(s) (§10.2.5) and resolvent (§10.2.2, Faddeev–LeVerrier, app. D),
//! and the M2-F2 roll transfer functions (eqs. 12.38–12.40) with the aileron–rudder
//! interconnect of §12.2.4; then identities that cannot be satisfied by accident (outputs,
//! Bode against the resolvent, analytic margins, ZOH time responses).
//!
//! Tolerances are half a unit in the last printed digit (`assert_printed`) unless a comment
//! gives the reason for more. Every discrepancy with the book is explained where it is
//! asserted and listed in docs/validation.md ("Transfer functions").

use crate::common::{assert_printed, repo_path};
use nalgebra::{Complex, DMatrix};
use phugoid::aircraft::{self, Model};
use phugoid::flight_condition::ModelOptions;
use phugoid::state_space::{Signal, StateSpace};
use phugoid::transfer::{
    self, Method, Options, TransferFunction, TransferSet, faddeev, freq, time,
};

fn load(path: &str) -> aircraft::Aircraft {
    aircraft::load(&repo_path(path)).expect("aircraft loads")
}

fn models(ac: &aircraft::Aircraft) -> Vec<StateSpace> {
    phugoid::flight_condition::prepare_models(ac, &ModelOptions::default())
        .expect("models")
        .models
}

fn all_tfs(ss: &StateSpace, method: Method) -> TransferSet {
    let inputs: Vec<usize> = (0..ss.inputs.len()).collect();
    transfer::transfer_functions(
        ss,
        &inputs,
        &transfer::state_outputs(ss),
        &Options {
            method,
            ..Options::default()
        },
    )
    .expect("transfer functions")
}

fn tf<'a>(set: &'a TransferSet, output: &str, input: &str) -> &'a TransferFunction {
    set.functions
        .iter()
        .find(|f| f.output.name == output && f.input.name == input)
        .unwrap_or_else(|| panic!("{output}/{input}"))
}

/// Assert the numerator coefficients (descending powers, as many as printed, aligned at
/// s⁰) to printed precision plus `extra` × |printed| (relative).
#[track_caller]
fn assert_numerator(what: &str, f: &TransferFunction, printed: &[&str], extra_rel: f64) {
    let n = &f.numerator;
    assert!(
        n.len() >= printed.len(),
        "{what}: numerator {n:?} shorter than printed"
    );
    let offset = n.len() - printed.len();
    for (k, p) in printed.iter().enumerate() {
        let v: f64 = p.parse().expect("number");
        assert_printed(
            &format!("{what} coefficient of s^{}", printed.len() - 1 - k),
            n[offset + k],
            p,
            extra_rel * v.abs(),
        );
    }
}

/// Assert that a root printed as the factor (s + a ± j b) (b = "0" for a real factor) is
/// among `roots`, to printed precision plus `extra` (absolute).
#[track_caller]
fn assert_factor(what: &str, roots: &[phugoid::modes::Root], a: &str, b: &str, extra: f64) {
    let (av, ah) = crate::common::printed(a);
    let (bv, bh) = crate::common::printed(b);
    let hit = roots
        .iter()
        .find(|r| (-r.re - av).abs() <= ah + extra && (r.im.abs() - bv).abs() <= bh + extra);
    assert!(
        hit.is_some(),
        "{what}: no root -({a}) ± j{b} within printed precision among {roots:?}"
    );
}

const DEG: f64 = std::f64::consts::PI / 180.0;

// ---------------------------------------------------------------------------------------
// A-4 longitudinal, eq. 10.3.

/// The model behind eq. 10.3: the A-4 with C_Lδe / m (Durham's `Lin` m-file divides Z_δe
/// by the mass twice; tests/data/transfer/a4-book-elevator-lift.toml).
fn book_longitudinal() -> StateSpace {
    let ac = load("tests/data/transfer/a4-book-elevator-lift.toml");
    models(&ac).remove(0)
}

#[test]
fn book_variant_has_the_printed_b_long() {
    let ss = book_longitudinal();
    assert_printed("B_Long(2,2)", ss.b[(1, 1)], "-1.66e-4", 0.0);
    assert_printed("B_Long(3,2)", ss.b[(2, 1)], "-12.8", 0.0);
}

#[test]
fn eq_10_3_denominator_and_poles() {
    let set = all_tfs(&book_longitudinal(), Method::StateSpace);
    // §10.1.5 prints d(s) = s^4 + 2.35 s^3 + 10.76 s^2 + 0.1652 s + 0.0993.
    for (k, p) in ["1", "2.35", "10.76", "0.1652", "0.0993"]
        .iter()
        .enumerate()
    {
        assert_printed(&format!("d(s) coefficient {k}"), set.denominator[k], p, 0.0);
    }
    assert_factor("short period", &set.poles, "1.17", "3.06", 0.0);
    assert_factor("phugoid", &set.poles, "0.0067", "0.096", 0.0);
}

#[test]
fn eq_10_3_elevator_column() {
    let set = all_tfs(&book_longitudinal(), Method::StateSpace);
    let ss = book_longitudinal();
    let (a, b) = (&ss.a, &ss.b);

    // u/δe printed "44.2s + 363" and factored "44.2(s + 0.820)". Ours: 442.3 s + 362.5:
    // the printed 44.2 is 442 with the decimal point misplaced, in both forms (44.2 × 0.820
    // = 36.2 ≠ 363, while 442.3 × 0.8196 = 362.5). The constant is 362.50 against the
    // printed 363: 0.505 of a unit in the last digit, allowed one unit.
    let u = tf(&set, "u", "elevator");
    assert_eq!(u.numerator.len(), 3);
    assert_printed(
        "u/de s^1 (÷10: misprint)",
        u.numerator[1] / 10.0,
        "44.2",
        0.0,
    );
    assert_printed("u/de s^0", u.numerator[2], "363", 0.5);
    // The s² term the book does not print is the Markov parameter c A b = A(1,2) B(2,2)
    // (= 3.7e-4, from the tiny Z_δe), which puts a zero at −1.18e6.
    // (To 1e-8: a 3.7e-4 computed from entries of size ‖c‖‖A‖‖b‖ ≈ 400 carries an error of
    // about ε · 400/3.7e-4 ≈ 2.5e-10 relative.)
    assert!((u.numerator[0] - a[(0, 1)] * b[(1, 1)]).abs() < 1e-8 * u.numerator[0].abs());
    assert_factor("u/de", &u.zeros, "0.820", "0", 0.0);
    assert!(u.zeros.iter().any(|z| (z.re + 1.18e6).abs() < 0.01e6));

    // α/δe: −12.8 s² − 0.194 s − 0.131 = −12.8 (s + 0.0076 ± j0.101); the s³ term is
    // B(2,2) = −1.66e-4 (first Markov parameter), not printed.
    let al = tf(&set, "alpha", "elevator");
    assert_numerator("alpha/de", al, &["-12.8", "-0.194", "-0.131"], 0.0);
    assert!((al.numerator[0] - b[(1, 1)]).abs() < 1e-15);
    assert_factor("alpha/de", &al.zeros, "0.0076", "0.101", 0.0);

    // q/δe: −12.8 s³ − 11.5 s² − 0.162 s = −12.8 s (s + 0.877)(s + 0.0143). The polynomial
    // and factored forms look inconsistent (12.8 × 0.8913 = 11.41), but the leading
    // coefficient is −12.848, and 12.848 × 0.8920 = 11.46 → 11.5: both forms are right.
    let q = tf(&set, "q", "elevator");
    assert_numerator("q/de", q, &["-12.8", "-11.5", "-0.162", "0"], 0.0);
    assert_eq!(q.numerator[3], 0.0, "q = s θ: an exact free s");
    // The zero printed 0.877 is 0.87773 (1.5 units in the last digit): it lies next to
    // −A(2,2) = 0.877028, moved by the phugoid coupling; no variant of the model we tried
    // (book atmosphere, C_Lδe/m, C_Lδe = 0) puts it below 0.8775. Allowed one more unit.
    assert_factor("q/de", &q.zeros, "0.877", "0", 1e-3);
    assert_factor("q/de", &q.zeros, "0.0143", "0", 0.0);
    let th = tf(&set, "theta", "elevator");
    assert_numerator("theta/de", th, &["-12.8", "-11.5", "-0.162"], 0.0);
    assert_factor("theta/de", &th.zeros, "0.877", "0", 1e-3);
    assert_factor("theta/de", &th.zeros, "0.0143", "0", 0.0);
}

#[test]
fn eq_10_3_throttle_column() {
    let set = all_tfs(&book_longitudinal(), Method::StateSpace);
    let ss = book_longitudinal();
    // Every printed throttle-column coefficient is 0.18–0.27 % larger than ours (48.0 vs
    // 47.90, −6.49e-3 vs −6.479e-3, 2.22e-3 vs 2.214e-3, 0.0634 vs 0.06326, −7.26e-3 vs
    // −7.247e-3), as if the book's B_Long(1,1) were ≈ 20.54 rather than T_max/m = 20.50 (both
    // print as 20.5). The leading coefficients are exact products of the book's own printed
    // matrices — B(1,1) A(2,1) = 20.5 × −3.16e-4 = −6.478e-3, B(1,1) A(3,1) = 2.214e-3 — so
    // the printed −6.49e-3 and 2.22e-3 are not consistent with §10.1.1. Allowed 0.3 %.
    const T: f64 = 0.003;
    let u = tf(&set, "u", "throttle");
    assert_numerator("u/dT", u, &["20.5", "48.0", "220", "0"], T);
    assert_factor("u/dT", &u.zeros, "1.17", "3.06", 0.0);
    assert!(u.zeros.iter().any(|z| z.re == 0.0 && z.im == 0.0));
    let al = tf(&set, "alpha", "throttle");
    assert_numerator("alpha/dT", al, &["-6.49e-3", "-7.26e-3", "0"], T);
    assert!((al.numerator[0] - ss.b[(0, 0)] * ss.a[(1, 0)]).abs() < 1e-15);
    assert_factor("alpha/dT", &al.zeros, "1.12", "0", 0.0);
    let q = tf(&set, "q", "throttle");
    assert_numerator("q/dT", q, &["2.22e-3", "0.0634", "0"], T);
    assert!((q.numerator[0] - ss.b[(0, 0)] * ss.a[(2, 0)]).abs() < 1e-15);
    assert_factor("q/dT", &q.zeros, "28.6", "0", 0.0);
    let th = tf(&set, "theta", "throttle");
    assert_numerator("theta/dT", th, &["2.22e-3", "0.0634"], T);
    assert_factor("theta/dT", &th.zeros, "28.6", "0", 0.0);
}

#[test]
fn eq_10_3_cancellations_name_the_modes() {
    let set = all_tfs(&book_longitudinal(), Method::StateSpace);
    // "The short period mode has been cancelled by an identically placed pair of zeros."
    let u = tf(&set, "u", "throttle");
    assert_eq!(u.cancellations.len(), 1);
    assert_eq!(u.cancellations[0].mode_name, "short period");
    assert_eq!(u.cancellations[0].verdict, "cancels");
    assert!(u.cancellations[0].distance < 1e-3);
    // "... it is the phugoid mode that is (almost) canceled" (α/δe): 4.5 % apart.
    let al = tf(&set, "alpha", "elevator");
    assert_eq!(al.cancellations.len(), 1);
    assert_eq!(al.cancellations[0].mode_name, "phugoid");
    assert_eq!(al.cancellations[0].verdict, "nearly cancels");
    assert!((0.04..0.05).contains(&al.cancellations[0].distance));
    // θ/δe has no cancellation.
    assert!(tf(&set, "theta", "elevator").cancellations.is_empty());
}

#[test]
fn elevator_lift_choice_cl_dm_zero_also_reproduces_eq_10_3() {
    // Neglecting the elevator's lift (CL_dm = 0) gives B(2,2) = 0 and the same eq. 10.3 to
    // the printed figures (u/δe: 442.3 s + 362.6, α/δe: −12.82 s² − 0.1938 s − 0.1303):
    // eq. 10.3 cannot tell the two apart; §10.1.1's B(2,2) = −1.66e-4 says the book used
    // C_Lδe/m. With the correct C_Lδe = 0.36, α/δe is −0.0907 s³ − 12.92 s² − …, and the
    // printed −12.8 s² rules it out.
    let text = std::fs::read_to_string(repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let zero = text.replace("CL_dm = 0.36 ", "CL_dm = 0.0 ");
    assert_ne!(zero, text);
    let ac = aircraft::parse("a4-cldm0.toml", &zero).expect("parses");
    let ss = models(&ac).remove(0);
    assert_eq!(ss.b[(1, 1)], 0.0);
    let set = all_tfs(&ss, Method::StateSpace);
    let u = tf(&set, "u", "elevator");
    assert_eq!(u.numerator.len(), 2, "no s² term without elevator lift");
    assert_printed("u/de s^1 (÷10)", u.numerator[0] / 10.0, "44.2", 0.0);
    assert_printed("u/de s^0", u.numerator[1], "363", 0.5);
    assert_numerator(
        "alpha/de",
        tf(&set, "alpha", "elevator"),
        &["-12.8", "-0.194", "-0.131"],
        0.0,
    );
    assert_numerator(
        "theta/de",
        tf(&set, "theta", "elevator"),
        &["-12.8", "-11.5", "-0.162"],
        0.0,
    );

    let correct = all_tfs(
        &models(&load("aircraft/a4-skyhawk.toml")).remove(0),
        Method::StateSpace,
    );
    let al = tf(&correct, "alpha", "elevator");
    assert_printed("correct alpha/de s^3", al.numerator[0], "-0.0907", 0.0);
    assert_printed("correct alpha/de s^2", al.numerator[1], "-12.92", 0.0);
}

// ---------------------------------------------------------------------------------------
// §10.1.5 steady states.

fn steady(set: &TransferSet, input: &str, step: f64) -> Vec<Option<f64>> {
    transfer::steady_state(set, input, step)
        .expect("steady state")
        .values
        .iter()
        .map(|v| v.value)
        .collect()
}

#[test]
fn step_throttle_steady_state() {
    // "In response to a step throttle input of magnitude 0.1": Δu = α = q = 0, θ = 0.0638 rad.
    // Independent check: α and u return to trim and the extra thrust climbs the airplane at
    // γ = θ = ΔT/W = 0.1 × 11 200/17 578 = 0.063716 rad exactly. The printed 0.0638 is the
    // book's 0.2 % larger throttle column (see eq_10_3_throttle_column): 0.0634/0.0993 × 0.1
    // = 0.0638. Allowed one unit.
    for ss in [
        book_longitudinal(),
        models(&load("aircraft/a4-skyhawk.toml")).remove(0),
    ] {
        let set = all_tfs(&ss, Method::StateSpace);
        let x = steady(&set, "throttle", 0.1);
        assert_eq!(&x[..3], &[Some(0.0), Some(0.0), Some(0.0)]);
        let theta = x[3].expect("theta");
        assert!((theta - 0.1 * 11200.0 / 17578.0).abs() < 1e-9, "{theta}");
        assert_printed("theta_ss", theta, "0.0638", 1e-4);
    }
}

#[test]
fn step_elevator_steady_state() {
    // "In response to a −1 deg step input in the elevator": the book prints Δu = −6.37 ft/s,
    // α = 0.0231 rad, q = 0, θ = 0.0282 rad, γ = 0.292 deg.
    let ss = book_longitudinal();
    let set = all_tfs(&ss, Method::StateSpace);
    let de = -DEG;
    let x = steady(&set, "elevator", de);
    let (u, alpha, q, theta) = (x[0].unwrap(), x[1].unwrap(), x[2].unwrap(), x[3].unwrap());
    // α: pitching-moment balance C_mα α + C_mδe δe = 0 ⇒ α = −(−0.50/−0.38) δe exactly.
    assert!((alpha - (-0.50 / -0.38) * -de).abs() < 1e-12, "{alpha}");
    // u: from the α̇ row in the steady state, A21 u + A22 α + B22 δe = 0.
    let u_check = -(ss.a[(1, 1)] * alpha + ss.b[(1, 1)] * de) / ss.a[(1, 0)];
    assert!((u - u_check).abs() < 1e-9 * u.abs());
    assert_eq!(q, 0.0);
    // Δu = −63.72 ft/s: ten times the printed −6.37, which the book computed from the
    // misprinted 44.2(s + 0.820) (44.2 × 0.820/0.0993 × −0.01745 = −6.37). The polynomial's
    // own constant 363 gives −63.8.
    // (363/0.0993 × −0.01745 = −63.8: the book's arithmetic, in docs/validation.md.)
    assert_printed("u_ss / 10 (misprint)", u / 10.0, "-6.37", 0.0);
    // α = 0.02297 and θ = 0.02840 against the printed 0.0231 and 0.0282: the book evaluated
    // the limits with its rounded factors (redoing its arithmetic reproduces its numbers:
    // docs/validation.md, "steady states"), and the propagated rounding of those factors (0.101² ± 1 %, 12.8 ± 0.4 %, …) covers
    // ours: allow 1 % of the value.
    assert_printed("alpha_ss", alpha, "0.0231", 0.01 * 0.0231);
    assert_printed("theta_ss", theta, "0.0282", 0.01 * 0.0282);
    // γ = θ − α is a difference of two nearly equal numbers: 0.3116 deg against the
    // printed 0.292 deg (0.0282 − 0.0231 rad). Through the gamma output directly:
    let ctx = transfer::output_context(
        &load("tests/data/transfer/a4-book-elevator-lift.toml"),
        phugoid::units::UnitSystem::Imperial,
        None,
        None,
    );
    let g = transfer::output(&ss, "gamma", &ctx).unwrap();
    let gset = transfer::transfer_functions(&ss, &[1], &[g], &Options::default()).unwrap();
    let gamma = steady(&gset, "elevator", de)[0].unwrap();
    assert!((gamma - (theta - alpha)).abs() < 1e-12);
    assert_printed("gamma_ss (deg)", gamma / DEG, "0.312", 0.0);
}

#[test]
fn steady_state_existence_checks() {
    // Relaxed static stability (Durham ch. 12 problem 1) is unstable: no steady state.
    let ac = load("aircraft/relaxed-stability-longitudinal.toml");
    for ss in models(&ac) {
        if ss.inputs.is_empty() {
            continue;
        }
        let set = all_tfs(&ss, Method::StateSpace);
        let input = ss.inputs[0].name.clone();
        let s = transfer::steady_state(&set, &input, 1.0).unwrap();
        assert!(
            s.values.iter().any(|v| v.value.is_none()
                && v.reason.as_deref().is_some_and(|r| r.contains("unstable")))
        );
    }
    // A free integrator: ψ̇ = r. Add heading to a lateral model: ψ/δ has a pole at 0.
    let lat = models(&load("aircraft/a4-skyhawk.toml")).remove(1);
    let n = lat.n_states();
    let mut a = DMatrix::zeros(n + 1, n + 1);
    a.view_mut((0, 0), (n, n)).copy_from(&lat.a);
    a[(n, 2)] = 1.0; // ψ̇ = r (level flight)
    let mut b = DMatrix::zeros(n + 1, lat.inputs.len());
    b.view_mut((0, 0), (n, lat.inputs.len())).copy_from(&lat.b);
    let mut states = lat.states.clone();
    states.push(Signal::new("psi", "rad"));
    let ss = StateSpace {
        a,
        b,
        states,
        ..lat
    };
    let set = all_tfs(&ss, Method::StateSpace);
    let psi = tf(&set, "psi", "aileron");
    assert_eq!((psi.dc_gain, psi.integrators), (None, 1));
    let s = transfer::steady_state(&set, "aileron", 1.0).unwrap();
    let v = s.values.iter().find(|v| v.output.name == "psi").unwrap();
    assert!(v.value.is_none() && v.reason.as_deref().unwrap().contains("integrates"));
    // r/δa in the same model: the ψ pole at 0 is cancelled exactly by a zero at 0 (ψ is
    // unobservable from r), so r has a steady state.
    let r = s.values.iter().find(|v| v.output.name == "r").unwrap();
    assert!(r.value.is_some(), "{r:?}");
    // §10.2.5: lateral steady states are flagged as not meaningful.
    assert!(
        s.warnings
            .contains(&phugoid::transfer::Warning::LateralSteadyState)
    );
}

// ---------------------------------------------------------------------------------------
// A-4 lateral-directional, §10.2.2 and §10.2.5.

/// §10.2.1 A_LD and B_LD as printed (3 significant figures). The book's §10.2.2 and §10.2.5
/// were computed from these rounded matrices: e.g. c33 = … + 0.417 s + 1.66 comes out as
/// 0.41664, 1.656 from them but 0.41649, 1.655 from the full-precision linearization.
fn printed_lateral() -> StateSpace {
    StateSpace {
        name: "lateral".into(),
        states: [
            ("beta", "rad"),
            ("p", "rad/s"),
            ("r", "rad/s"),
            ("phi", "rad"),
        ]
        .iter()
        .map(|(n, u)| Signal::new(n, u))
        .collect(),
        inputs: vec![Signal::new("aileron", "rad"), Signal::new("rudder", "rad")],
        a: DMatrix::from_row_slice(
            4,
            4,
            &[
                -0.248, 0.0, -1.0, 0.072, -23.0, -1.68, 0.808, 0.0, 13.5, -0.0356, -0.589, 0.0,
                0.0, 1.0, 0.0, 0.0,
            ],
        ),
        b: DMatrix::from_row_slice(4, 2, &[0.0, 0.0429, 17.4, -21.9, 4.26, 0.884, 0.0, 0.0]),
        time_unit: "s".into(),
        outputs: Vec::new(),
    }
}

#[test]
fn resolvent_10_2_2_by_faddeev() {
    // The linearized A-4 (full precision): c12's 0.0425 is 0.04241 from the printed
    // 3-figure matrices, 0.04247 from ours; c33's 0.417 and 1.66 are 0.41649 and 1.6549 from
    // ours (0.41664, 1.656 from the printed matrices). The book's own matrices were between
    // the two; allow 0.1 % of each printed value beyond half a unit.
    let r = faddeev::resolvent(&models(&load("aircraft/a4-skyhawk.toml")).remove(1).a);
    assert!(r.residual < 1e-14);
    // d(s) = s^4 + 2.52 s^3 + 15. s^2 + 25. s + 0.190.
    for (k, p) in ["1", "2.52", "15.", "25.", "0.190"].iter().enumerate() {
        assert_printed(&format!("d{k}"), r.d[k], p, 0.0);
    }
    // (i, j, printed coefficients from s^(n−1) down, aligned at s⁰).
    let printed: [(usize, usize, &[&str]); 16] = [
        (0, 0, &["1", "2.27", "1.02", "0"]),
        (0, 1, &["0.108", "0.0425"]),
        (0, 2, &["-1", "-1.68", "0.0582"]),
        (0, 3, &["0.0720", "0.164", "0.0735"]),
        (1, 0, &["-23.0", "-2.64", "0"]),
        (1, 1, &["1", "0.837", "13.6", "0"]),
        (1, 2, &["0.808", "23.2", "0"]),
        (1, 3, &["-1.66", "-0.190"]),
        (2, 0, &["13.5", "23.5", "0"]),
        // Printed "−0.0356 s² − 8.81e-3 s + 0.972 s": the last term is a constant, 0.972.
        (2, 1, &["-0.0356", "-8.81e-3", "0.972"]),
        (2, 2, &["1", "1.93", "0.417", "1.66"]),
        (2, 3, &["0.972", "1.69"]),
        (3, 0, &["-23.0", "-2.64"]),
        (3, 1, &["1", "0.837", "13.6"]),
        (3, 2, &["0.808", "23.2"]),
        // Printed "s³ + 25.2 s² + 15.1 s + 23.8": 25.2 is 2.52 with the decimal point moved
        // (c44 = s³ + d₁ s² + …: its s² coefficient must equal d₁ = 2.52).
        (3, 3, &["1", "2.52", "15.1", "23.8"]),
    ];
    for (i, j, p) in printed {
        let c = r.entry(i, j);
        let off = c.len() - p.len();
        for (k, text) in p.iter().enumerate() {
            assert_printed(
                &format!("c{}{} term {k}", i + 1, j + 1),
                c[off + k],
                text,
                1e-3 * text.parse::<f64>().unwrap().abs(),
            );
        }
        assert!(
            c[..off].iter().all(|&x| x == 0.0),
            "c{}{} = {c:?}",
            i + 1,
            j + 1
        );
    }
    assert_eq!(r.entry(3, 3)[1], r.d[1]);
}

#[test]
fn lateral_g_of_10_2_5() {
    for (source, ss) in [
        ("printed matrices", printed_lateral()),
        (
            "linearized A-4",
            models(&load("aircraft/a4-skyhawk.toml")).remove(1),
        ),
    ] {
        // Neither the printed 3-figure matrices nor the full-precision linearization
        // reproduces every printed root to half a unit: p/δa's 4.36 is 4.3656 from the
        // printed matrices (4.361 from ours), r/δr's 2.68 is 2.6749 from ours (2.6764 from
        // the printed matrices). The book evaluated G(s) from its own unrounded matrices,
        // which differ from both in the fourth figure. Allowed: the sensitivity of the roots
        // to the third-figure rounding of the matrices (1e-3) / to the atmosphere (1e-4).
        let extra = if source == "printed matrices" {
            1e-3
        } else {
            1e-4
        };
        let set = all_tfs(&ss, Method::StateSpace);
        let g = |o: &str, i: &str| tf(&set, o, i);
        // Denominator (s + 0.340 ± j3.70)(s + 1.83)(s + 0.00751).
        assert_factor(source, &set.poles, "0.340", "3.70", extra);
        assert_factor(source, &set.poles, "1.83", "0", extra);
        assert_factor(source, &set.poles, "0.00751", "0", extra);
        // β/δa = −4.26 (s + 1.41)(s − 0.165).
        let f = g("beta", "aileron");
        assert_printed("beta/da K", f.gain, "-4.26", 0.0);
        assert_factor("beta/da", &f.zeros, "1.41", "0", extra);
        assert_factor("beta/da", &f.zeros, "-0.165", "0", extra);
        // p/δa = 17.4 s (s + 0.517 ± j4.36).
        let f = g("p", "aileron");
        assert_printed("p/da K", f.gain, "17.4", 0.0);
        assert_factor("p/da", &f.zeros, "0.517", "4.36", extra);
        assert!(f.zeros.iter().any(|z| z.re == 0.0 && z.im == 0.0));
        // r/δa printed 4.26 (s + 2.52)(s + 0.368 ± j1.45): the complex zeros are in the
        // right half-plane, (s − 0.368 ± j1.45), from the book's own printed matrices too.
        // With "+", the numerator's s² coefficient would be 4.26 × 3.256 = 13.9; it is 7.60.
        let f = g("r", "aileron");
        assert_printed("r/da K", f.gain, "4.26", 0.0);
        assert_factor("r/da", &f.zeros, "2.52", "0", extra);
        assert_factor("r/da (sign misprint)", &f.zeros, "-0.368", "1.45", extra);
        assert_printed("r/da s^2", f.numerator[1], "7.60", 0.01);
        // φ/δa = 17.4 (s + 0.517 ± j4.36).
        let f = g("phi", "aileron");
        assert_factor("phi/da", &f.zeros, "0.517", "4.36", extra);
        // β/δr = 0.0429 (s − 22.3)(s + 3.76)(s + 0.243).
        let f = g("beta", "rudder");
        assert_printed("beta/dr K", f.gain, "0.0429", 0.0);
        assert_factor("beta/dr", &f.zeros, "-22.3", "0", extra);
        assert_factor("beta/dr", &f.zeros, "3.76", "0", extra);
        assert_factor("beta/dr", &f.zeros, "0.243", "0", extra);
        // p/δr printed −21.9 (s + 0.425 ± j3.54) without the free s: p = φ̇, so p/δr is
        // exactly s · φ/δr (and the book's text counts "the free s in three numerators").
        let f = g("p", "rudder");
        let phi = g("phi", "rudder");
        assert_printed("p/dr K", f.gain, "-21.9", 0.0);
        assert_factor("p/dr", &f.zeros, "0.425", "3.54", extra);
        assert_eq!(f.numerator.len(), phi.numerator.len() + 1);
        assert_eq!(*f.numerator.last().unwrap(), 0.0);
        for (x, y) in f.numerator.iter().zip(&phi.numerator) {
            assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0));
        }
        // r/δr = 0.884 (s − 1.89)(s + 2.68 ± j2.17).
        let f = g("r", "rudder");
        assert_printed("r/dr K", f.gain, "0.884", 0.0);
        assert_factor("r/dr", &f.zeros, "-1.89", "0", extra);
        assert_factor("r/dr", &f.zeros, "2.68", "2.17", extra);
        // φ/δr = −21.9 (s + 0.425 ± j3.54).
        assert_factor("phi/dr", &phi.zeros, "0.425", "3.54", extra);
    }
}

// ---------------------------------------------------------------------------------------
// M2-F2, eqs. 12.38–12.40.

fn m2f2() -> StateSpace {
    models(&load("aircraft/m2-f2.toml")).remove(0)
}

#[test]
fn m2f2_roll_transfer_functions_12_38_12_39() {
    let ss = m2f2();
    let set = all_tfs(&ss, Method::StateSpace);
    let da = tf(&set, "phi", "aileron");
    assert_numerator("12.38 phi/da", da, &["13", "10.74", "-137.5"], 0.0);
    let dr = tf(&set, "phi", "rudder");
    assert_numerator("12.39 phi/dr", dr, &["9", "1.338", "-515.5"], 0.0);
    // "exactly one zero in the left half and one in the right half" (Descartes).
    for f in [da, dr] {
        assert_eq!(f.zeros.iter().filter(|z| z.re > 0.0).count(), 1);
        assert_eq!(f.zeros.iter().filter(|z| z.re < 0.0).count(), 1);
    }
    // Denominator printed s^4 + 2.097 s^3 + 9.745 s^2 + 2.681 s + 7.472; from eq. 12.35 as
    // printed we get 2.678 and 7.470. d4 = det A = A14 (A21 A33 − A23 A31) is proportional to
    // A(1,4): the book's d4 needs A(1,4) = 7.472/81.28 = 0.09193, which prints as 0.0919;
    // with that value d3 becomes 2.681 too, an independent confirmation (d3 contains
    // A14 A21 = −115 A14).
    assert_printed("d1", set.denominator[1], "2.097", 0.0);
    assert_printed("d2", set.denominator[2], "9.745", 0.0);
    assert_printed("d3 (printed A)", set.denominator[3], "2.678", 0.0);
    assert_printed("d4 (printed A)", set.denominator[4], "7.470", 0.0);
    let minor = ss.a[(1, 0)] * ss.a[(2, 2)] - ss.a[(1, 2)] * ss.a[(2, 0)];
    assert!((set.denominator[4] - ss.a[(0, 3)] * minor).abs() < 1e-12);
    let mut fixed = ss.clone();
    fixed.a[(0, 3)] = 7.472 / minor;
    assert_printed("A(1,4) implied", fixed.a[(0, 3)], "0.0919", 0.0);
    let set2 = all_tfs(&fixed, Method::StateSpace);
    for (k, p) in ["1", "2.097", "9.745", "2.681", "7.472"].iter().enumerate() {
        assert_printed(
            &format!("d{k} with A(1,4) = 0.09193"),
            set2.denominator[k],
            p,
            0.0,
        );
    }
    assert_numerator(
        "12.38 with 0.09193",
        tf(&set2, "phi", "aileron"),
        &["13", "10.74", "-137.5"],
        0.0,
    );
    assert_numerator(
        "12.39 with 0.09193",
        tf(&set2, "phi", "rudder"),
        &["9", "1.338", "-515.5"],
        0.0,
    );
}

#[test]
fn m2f2_aileron_rudder_interconnect_12_40() {
    // δ_r = −(2.17/5.13) δ_a = −0.423 δ_a cancels the aileron's yaw acceleration.
    let ss = m2f2();
    for k in [-2.17 / 5.13, -0.423] {
        let ari = transfer::with_combined_input(
            &ss,
            "ari",
            &[("aileron".into(), 1.0), ("rudder".into(), k)],
        )
        .unwrap();
        let b: Vec<f64> = (0..4).map(|i| ari.b[(i, 2)]).collect();
        // B_ARI printed (8.416e-3, 9.19, 0, 0): 0.0214 − 0.423 × 0.0306 = 8.456e-3, so
        // "8.416e-3" is a misprint of 8.456e-3.
        assert_printed("B_ARI(1)", b[0], "8.456e-3", 0.0);
        assert_printed("B_ARI(2)", b[1], "9.19", 0.0);
        assert!(b[2].abs() < 2e-5 && b[3] == 0.0);
        let set = transfer::transfer_functions(
            &ari,
            &[2],
            &[transfer::output(&ari, "p", &ctx_none()).unwrap()],
            &Options::default(),
        )
        .unwrap();
        let p = &set.functions[0];
        assert_numerator("12.40 p/dARI", p, &["9.193", "10.17", "80.51", "0"], 0.0);
    }
    // Parsing the CLI form.
    let (name, terms) = transfer::parse_combination("ari=aileron-0.423*rudder").unwrap();
    assert_eq!(name, "ari");
    assert_eq!(
        terms,
        vec![("aileron".to_string(), 1.0), ("rudder".to_string(), -0.423)]
    );
    let (_, t) = transfer::parse_combination("x = 2*a + 1e-3*b - c").unwrap();
    assert_eq!(
        t,
        vec![("a".into(), 2.0), ("b".into(), 1e-3), ("c".into(), -1.0)]
    );
    assert!(transfer::parse_combination("noequals").is_err());
    assert!(transfer::parse_combination("x=abc*rudder").is_err());
}

fn ctx_none() -> transfer::OutputContext {
    transfer::OutputContext {
        airspeed: None,
        g: 32.174,
        gamma_ref_rad: 0.0,
        pilot_x: None,
        speed_unit: "ft/s".into(),
        alpha_ref_rad: 0.0,
        curved_reference: None,
    }
}

// ---------------------------------------------------------------------------------------
// Methods agree; outputs; frequency and time responses.

#[test]
fn faddeev_and_state_space_methods_agree() {
    for ss in models(&load("aircraft/a4-skyhawk.toml"))
        .into_iter()
        .chain(std::iter::once(m2f2()))
        .chain(std::iter::once(book_longitudinal()))
    {
        let a = all_tfs(&ss, Method::StateSpace);
        let b = all_tfs(&ss, Method::Faddeev);
        for (x, y) in a.denominator.iter().zip(&b.denominator) {
            assert!((x - y).abs() < 1e-12 * x.abs().max(1.0), "{x} {y}");
        }
        for (f, g) in a.functions.iter().zip(&b.functions) {
            let big = f.numerator.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
            assert_eq!(
                f.numerator.len(),
                g.numerator.len(),
                "{}/{}",
                f.output.name,
                f.input.name
            );
            for (x, y) in f.numerator.iter().zip(&g.numerator) {
                assert!(
                    (x - y).abs() <= 1e-11 * big,
                    "{}/{}: {x} vs {y}",
                    f.output.name,
                    f.input.name
                );
            }
            match (f.dc_gain, g.dc_gain) {
                (Some(x), Some(y)) => assert!((x - y).abs() <= 1e-9 * x.abs().max(1e-12)),
                (x, y) => assert_eq!(x, y),
            }
        }
    }
}

/// g(jω) = c (jωI − A)⁻¹ b + d by a complex linear solve: independent of the zeros.
fn g_direct(ss: &StateSpace, j: usize, c: &[f64], d: f64, w: f64) -> Complex<f64> {
    let n = ss.n_states();
    let m = DMatrix::from_fn(n, n, |r, k| {
        Complex::new(0.0, if r == k { w } else { 0.0 }) - Complex::new(ss.a[(r, k)], 0.0)
    });
    let rhs = nalgebra::DVector::from_fn(n, |r, _| Complex::new(ss.b[(r, j)], 0.0));
    let x = m.lu().solve(&rhs).expect("regular");
    (0..n).map(|r| x[r] * c[r]).sum::<Complex<f64>>() + d
}

#[test]
fn derived_outputs_are_the_right_combinations() {
    let ac = load("aircraft/a4-skyhawk.toml");
    let ss = models(&ac).remove(0);
    let ctx = transfer::output_context(&ac, phugoid::units::UnitSystem::Imperial, None, Some(12.0));
    let v = ctx.airspeed.unwrap();
    assert_printed("V", v, "446.6", 0.0);
    let outs: Vec<_> = ["theta", "alpha", "gamma", "nz", "nz_pilot", "hdot", "q"]
        .iter()
        .map(|n| transfer::output(&ss, n, &ctx).unwrap())
        .collect();
    let set = transfer::transfer_functions(&ss, &[1], &outs, &Options::default()).unwrap();
    let at = |k: usize, w: f64| freq::evaluate(&set.functions[k], w);
    for w in [0.01, 0.1, 1.0, 3.0, 30.0] {
        let s = Complex::new(0.0, w);
        let (theta, alpha, gamma, nz, nzp, hdot, q) = (
            at(0, w),
            at(1, w),
            at(2, w),
            at(3, w),
            at(4, w),
            at(5, w),
            at(6, w),
        );
        let rel = |x: Complex<f64>, y: Complex<f64>| (x - y).norm() / y.norm();
        assert!(rel(gamma, theta - alpha) < 1e-10, "gamma at {w}");
        // Level flight: n_z = V γ̇ / g; at the pilot: + x_p q̇ / g.
        assert!(rel(nz, s * gamma * v / ctx.g) < 1e-9, "nz at {w}");
        assert!(
            rel(nzp, nz + s * q * 12.0 / ctx.g) < 1e-9,
            "nz_pilot at {w}"
        );
        assert!(rel(hdot, gamma * v) < 1e-10, "hdot at {w}");
        // Every output against the direct evaluation c (jωI − A)⁻¹ b + d.
        for (k, o) in outs.iter().enumerate() {
            let direct = g_direct(&ss, 1, &o.c, o.d[1], w);
            assert!(rel(at(k, w), direct) < 1e-10, "{} at {w}", o.signal.name);
        }
    }
    // n_z has a feedthrough from the elevator's lift: −V B(2,2)/g, so its relative degree 0.
    let nz = &set.functions[3];
    assert_eq!(nz.relative_degree, Some(0));
    assert!((nz.gain - (-v * ss.b[(1, 1)] / ctx.g)).abs() < 1e-12 * nz.gain.abs());
    // Errors are typed, never panics.
    let m2 = m2f2();
    assert!(matches!(
        transfer::output(&m2, "nz", &ctx_none()),
        Err(transfer::TransferError::Output { .. })
    ));
    assert!(matches!(
        transfer::output(&m2, "bogus", &ctx_none()),
        Err(transfer::TransferError::UnknownSignal { .. })
    ));
    assert!(
        transfer::output(
            &ss,
            "nz_pilot",
            &transfer::output_context(&ac, phugoid::units::UnitSystem::Imperial, None, None)
        )
        .is_err()
    );
}

#[test]
fn bode_matches_direct_evaluation_and_is_unwrapped() {
    let ss = book_longitudinal();
    let set = all_tfs(&ss, Method::StateSpace);
    let f = tf(&set, "theta", "elevator");
    let grid = freq::log_grid(1e-3, 1e3, 2001).unwrap();
    let b = freq::bode(f, &grid).unwrap();
    for (k, &w) in grid.iter().enumerate() {
        let g = g_direct(&ss, 1, &[0.0, 0.0, 0.0, 1.0], 0.0, w);
        assert!(
            (b.mag_db[k] - 20.0 * g.norm().log10()).abs() < 1e-9,
            "mag at {w}"
        );
        let dphi = (b.phase_deg[k] - g.arg().to_degrees()).rem_euclid(360.0);
        assert!(dphi.min(360.0 - dphi) < 1e-8, "phase at {w}");
        if k > 0 {
            assert!(
                (b.phase_deg[k] - b.phase_deg[k - 1]).abs() < 30.0,
                "jump at {w}"
            );
        }
    }
    // θ/δe = −12.8 (s + 0.878)(s + 0.0143)/d(s): ±180° at low frequency (negative DC gain);
    // two zeros and four poles, all stable, take a net −180° by high frequency.
    assert!(
        (b.phase_deg[0].abs() - 180.0).abs() < 5.0,
        "{}",
        b.phase_deg[0]
    );
    assert!(b.phase_deg[0] > -180.0 && b.phase_deg[0] <= 180.0);
    assert!(
        (b.phase_deg[2000] - b.phase_deg[0] + 180.0).abs() < 5.0,
        "{}",
        b.phase_deg[2000]
    );
    assert!(freq::log_grid(1.0, 0.5, 10).is_err());
    assert!(freq::log_grid(1.0, 10.0, 1).is_err());
}

#[test]
fn margins_of_an_analytic_loop() {
    // L(s) = 4/(s + 1)³: phase crossover at ω = √3 (each factor −60°), |L| = 4/8 → GM = 6.02
    // dB; gain crossover where (1 + ω²)^{3/2} = 4, ω = √(4^{2/3} − 1) = 1.2328, PM = 180° −
    // 3 atan ω = 27.14°.
    let ss = StateSpace {
        name: "cube".into(),
        states: vec![
            Signal::new("x1", "1"),
            Signal::new("x2", "1"),
            Signal::new("x3", "1"),
        ],
        inputs: vec![Signal::new("u", "1")],
        a: DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -1.0]),
        b: DMatrix::from_row_slice(3, 1, &[0.0, 0.0, 4.0]),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    let out = transfer::Output {
        signal: Signal::new("y", "1"),
        c: vec![1.0, 0.0, 0.0],
        d: vec![0.0],
        definition: "x1".into(),
    };
    let set = transfer::transfer_functions(&ss, &[0], &[out], &Options::default()).unwrap();
    let m = freq::margins(&set.functions[0], 1.0, 0.01, 100.0).unwrap();
    assert!((m.phase_crossover.unwrap() - 3f64.sqrt()).abs() < 1e-9);
    assert!((m.gain_margin_db.unwrap() - 20.0 * 2f64.log10()).abs() < 1e-9);
    let wg = (4f64.powf(2.0 / 3.0) - 1.0).sqrt();
    assert!((m.gain_crossover.unwrap() - wg).abs() < 1e-9);
    assert!((m.phase_margin_deg.unwrap() - (180.0 - 3.0 * wg.atan().to_degrees())).abs() < 1e-8);
    // Gain 2: GM halves to 0 dB at the same frequency (marginal).
    let m2 = freq::margins(&set.functions[0], 2.0, 0.01, 100.0).unwrap();
    assert!(m2.gain_margin_db.unwrap().abs() < 1e-9);
    assert!(freq::margins(&set.functions[0], 0.0, 0.01, 100.0).is_err());
}

#[test]
fn time_responses_by_zero_order_hold() {
    // First order ẋ = −2x + 3u, y = x: step y = 1.5 (1 − e^{−2t}); impulse y = 3 e^{−2t}.
    let ss = StateSpace {
        name: "first".into(),
        states: vec![Signal::new("x", "1")],
        inputs: vec![Signal::new("u", "1")],
        a: DMatrix::from_element(1, 1, -2.0),
        b: DMatrix::from_element(1, 1, 3.0),
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    let y = transfer::state_outputs(&ss);
    let step = time::time_response(
        &ss,
        &[0],
        &y,
        &time::Excitation::Step(1.0),
        3.0,
        0.01,
        &[None],
    )
    .unwrap();
    assert_eq!(step.t.len(), 301);
    // A step longer than the duration gives the single sample at t = 0, no panic.
    let short = time::time_response(
        &ss,
        &[0],
        &y,
        &time::Excitation::Step(1.0),
        0.01,
        0.05,
        &[None],
    )
    .unwrap();
    assert_eq!((short.t.len(), short.output(0)[0]), (1, 0.0));
    for (k, t) in step.t.iter().enumerate() {
        let yk = step.output(k);
        assert!(
            (yk[0] - 1.5 * (1.0 - (-2.0 * t).exp())).abs() < 1e-13,
            "{t}"
        );
    }
    let imp = time::time_response(
        &ss,
        &[0],
        &y,
        &time::Excitation::Impulse(1.0),
        3.0,
        0.01,
        &[None],
    )
    .unwrap();
    for (k, t) in imp.t.iter().enumerate() {
        let yk = imp.output(k);
        assert!((yk[0] - 3.0 * (-2.0 * t).exp()).abs() < 1e-13, "{t}");
    }
    // A limit clips the applied input: u = 0.5 → final value 0.75, with a warning.
    let lim = time::time_response(
        &ss,
        &[0],
        &y,
        &time::Excitation::Step(1.0),
        10.0,
        0.01,
        &[Some((-0.5, 0.5))],
    )
    .unwrap();
    assert_eq!(lim.input(0)[0], 0.5);
    assert!((lim.output(lim.len() - 1)[0] - 0.75).abs() < 1e-8);
    assert_eq!(lim.warnings.len(), 1);
    // Arbitrary samples: a pulse of height 1 for 1 s, held (ZOH).
    let csv = "t,u\n0,1\n0.5,1\n1.0,0\n1.5,0\n2.0,0\n";
    let (t, u) = time::parse_input_csv(csv, &ss.inputs).unwrap();
    let r = time::time_response(
        &ss,
        &[0],
        &y,
        &time::Excitation::Samples { t, u },
        0.0,
        0.0,
        &[None],
    )
    .unwrap();
    let at1 = 1.5 * (1.0 - (-2.0f64).exp());
    assert!((r.output(2)[0] - at1).abs() < 1e-13);
    assert!((r.output(4)[0] - at1 * (-2.0f64).exp()).abs() < 1e-13);
    assert!(time::parse_input_csv("t,bogus\n0,1\n1,1\n", &ss.inputs).is_err());
    assert!(time::parse_input_csv("t,u\n0,1\n", &ss.inputs).is_err());
    let uneven = time::Excitation::Samples {
        t: vec![0.0, 1.0, 3.0],
        u: vec![vec![1.0]; 3],
    };
    assert!(time::time_response(&ss, &[0], &y, &uneven, 0.0, 0.0, &[None]).is_err());
    assert!(
        time::time_response(
            &ss,
            &[0],
            &y,
            &time::Excitation::Step(1.0),
            -1.0,
            0.1,
            &[None]
        )
        .is_err()
    );
}

#[test]
fn a4_step_response_settles_to_the_final_value_theorem() {
    // θ after a −1° elevator step tends to the §10.1.5 steady state; 3000 s is 20 phugoid
    // time constants (1/0.0067 = 149 s): the transient is down to e^{−20} = 2e-9.
    let ss = book_longitudinal();
    let set = all_tfs(&ss, Method::StateSpace);
    let theta_ss = steady(&set, "elevator", -DEG)[3].unwrap();
    let out = vec![transfer::output(&ss, "theta", &ctx_none()).unwrap()];
    let r = time::time_response(
        &ss,
        &[1],
        &out,
        &time::Excitation::Step(-DEG),
        3000.0,
        0.1,
        &[None],
    )
    .unwrap();
    let last = r.output(r.len() - 1)[0];
    assert!(
        (last - theta_ss).abs() < 1e-7 * theta_ss.abs(),
        "{last} vs {theta_ss}"
    );
}

#[test]
fn amounts_in_an_input_unit_take_the_quantity_grammar() {
    assert!((phugoid::units::parse_in_unit("-1deg", "rad").unwrap() + DEG).abs() < 1e-17);
    assert_eq!(phugoid::units::parse_in_unit("0.1", "1").unwrap(), 0.1);
    assert_eq!(phugoid::units::parse_in_unit("2 deg", "deg").unwrap(), 2.0);
    assert!(phugoid::units::parse_in_unit("1deg", "1").is_err());
    assert!(phugoid::units::parse_in_unit("nan", "rad").is_err());
}

#[test]
fn identically_zero_channel_and_bad_models() {
    // θ does not respond to an input that drives nothing: b = 0.
    let mut ss = book_longitudinal();
    ss.b.column_mut(0).fill(0.0);
    let set = all_tfs(&ss, Method::StateSpace);
    let f = tf(&set, "theta", "throttle");
    assert_eq!(
        (f.gain, f.relative_degree, f.numerator.clone()),
        (0.0, None, vec![0.0])
    );
    assert!(freq::bode(f, &[1.0, 2.0]).is_err());
    let mut bad = book_longitudinal();
    bad.a[(0, 0)] = f64::NAN;
    assert!(
        transfer::transfer_functions(
            &bad,
            &[0],
            &transfer::state_outputs(&bad),
            &Options::default()
        )
        .is_err()
    );
    assert!(transfer::select_inputs(&book_longitudinal(), &["rudder".into()]).is_err());
    let Model::Derivatives(_) = load("aircraft/a4-skyhawk.toml").model else {
        panic!()
    };
}

#[test]
fn derived_outputs_do_not_depend_on_the_unit_system() {
    // n_z is in g's and γ in rad: the same in SI and imperial; ḣ scales by the foot.
    let ac = load("aircraft/a4-skyhawk.toml");
    let mut dc = Vec::new();
    for units in [
        phugoid::units::UnitSystem::Imperial,
        phugoid::units::UnitSystem::Si,
    ] {
        let opts = ModelOptions {
            units: Some(units),
            ..ModelOptions::default()
        };
        let ss = phugoid::flight_condition::prepare_models(&ac, &opts)
            .unwrap()
            .models
            .remove(0);
        let ctx = transfer::output_context(&ac, units, None, None);
        let outs: Vec<_> = ["nz", "gamma", "hdot"]
            .iter()
            .map(|n| transfer::output(&ss, n, &ctx).unwrap())
            .collect();
        let set = transfer::transfer_functions(&ss, &[1], &outs, &Options::default()).unwrap();
        let w = 2.0;
        dc.push((
            freq::evaluate(&set.functions[0], w),
            set.functions[1].dc_gain.unwrap(),
            set.functions[2].dc_gain.unwrap(),
        ));
    }
    let (imp, si) = (dc[0], dc[1]);
    assert!((imp.0 - si.0).norm() < 1e-10 * si.0.norm(), "nz at 2 rad/s");
    assert!((imp.1 - si.1).abs() < 1e-10 * si.1.abs(), "gamma");
    assert!((imp.2 * 0.3048 - si.2).abs() < 1e-10 * si.2.abs(), "hdot");
}
