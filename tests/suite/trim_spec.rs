//! Which conditions the trim accepts and refuses (src/trim/spec.rs), aimed at the survivors of
//! `cargo mutants` on src/trim/ (issue #22, docs/validation.md): the library's own checks,
//! which the command line's earlier checks hide from the CLI tests.

use phugoid::dynamics::NonlinearModel;
use phugoid::trim::{self, Maneuver, TrimError, TrimSpec};
use phugoid::units::FOOT;

use crate::common::repo_path;

fn f16() -> NonlinearModel {
    phugoid::aircraft::load(&repo_path("aircraft/f16.toml"))
        .unwrap()
        .nonlinear
        .unwrap()
}

/// The message of a refused condition (`TrimError::Spec`); any other outcome fails.
#[track_caller]
fn refused(model: &NonlinearModel, spec: &TrimSpec) -> String {
    match trim::trim(model, spec) {
        Err(TrimError::Spec(msg)) => msg,
        other => panic!("expected a refused condition, got {other:?}"),
    }
}

#[test]
fn a_non_positive_or_non_finite_airspeed_is_refused() {
    let m = f16();
    for v in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        let msg = refused(&m, &TrimSpec::level(v, 0.0));
        assert!(
            msg.starts_with("airspeed must be positive, got "),
            "{v}: {msg}"
        );
    }
    // The smallest positive airspeed passes the check (and then fails to trim: no lift).
    assert!(!matches!(
        trim::trim(&m, &TrimSpec::level(1e-3, 0.0)),
        Err(TrimError::Spec(_))
    ));
}

#[test]
fn speed_is_the_airspeed_or_the_mach_number_not_both() {
    let m = f16();
    let mut both = TrimSpec::level(502.0 * FOOT, 0.0);
    both.mach = Some(0.45);
    assert_eq!(trim::trim(&m, &both), Err(TrimError::Speed));
    let mut neither = both.clone();
    (neither.airspeed_m_s, neither.mach) = (None, None);
    assert_eq!(trim::trim(&m, &neither), Err(TrimError::Speed));
}

/// A pull-up is wings-level (Durham §7.4, Ω = φ = 0): a bank angle or a turn rate, either
/// one, is refused; zeros are the pull-up itself.
#[test]
fn a_pull_up_refuses_a_bank_or_a_turn_rate_and_accepts_zeros() {
    let m = f16();
    let mut pull = TrimSpec::level(502.0 * FOOT, 0.0);
    pull.maneuver = Maneuver::PullUp;
    pull.pitch_rate_rad_s = Some(2f64.to_radians());
    let plain = trim::trim(&m, &pull).expect("pull-up trims");
    let wings_level = "a pull-up is wings-level: give no bank angle or turn rate";
    let mut banked = pull.clone();
    banked.bank_rad = Some(30f64.to_radians());
    assert_eq!(refused(&m, &banked), wings_level);
    let mut turning = pull.clone();
    turning.turn_rate_rad_s = Some(5f64.to_radians());
    assert_eq!(refused(&m, &turning), wings_level);
    let mut zeros = pull.clone();
    (zeros.bank_rad, zeros.turn_rate_rad_s) = (Some(0.0), Some(0.0));
    let t = trim::trim(&m, &zeros).expect("zero bank and turn rate are a pull-up");
    assert_eq!(t.controls, plain.controls);
    assert_eq!(t.bank_rad, 0.0);
    assert_eq!(t.turn_rate_rad_s, 0.0);
    assert_eq!(t.pitch_rate_rad_s, 2f64.to_radians());
}

/// A level turn has n = 1/cos φ ≥ 1 (Durham eq. 7.31 with L cos φ = W): n just below 1 is
/// refused by the library itself (the CLI checks first, so its tests never reach this), n
/// = 1 is the limit and is accepted.
#[test]
fn a_level_turn_needs_a_load_factor_of_at_least_one() {
    let m = f16();
    let mut spec = TrimSpec::level(502.0 * FOOT, 0.0);
    spec.load_factor = Some(0.999);
    assert_eq!(
        refused(&m, &spec),
        "a level turn needs a load factor above 1, got 0.999"
    );
    spec.load_factor = Some(1.0);
    let t = trim::trim(&m, &spec).expect("n = 1 trims");
    // L/W = 1 exactly is the load-factor equation; the thrust's lift share T sin α/W makes
    // it a shallow turn rather than straight flight.
    assert!((t.load_factor - 1.0).abs() < 1e-12, "{}", t.load_factor);
    assert!(t.gamma_rad.abs() < 1e-12);
}

/// A level turn given by its load factor is the turn given by the bank that has that load
/// factor: the F-16 at 502 ft/s, 10,000 ft, banked 60° has n = 1.957845 (trim_cli pins it);
/// asked for that n it banks 60° and turns at the same rate (Durham eq. 7.31, n = L/W).
#[test]
fn a_turn_by_load_factor_is_the_turn_by_the_bank_that_gives_it() {
    let m = f16();
    let mut by_bank = TrimSpec::level(502.0 * FOOT, 10_000.0 * FOOT);
    by_bank.bank_rad = Some(60f64.to_radians());
    let banked = trim::trim(&m, &by_bank).expect("bank-angle turn trims");
    assert!((banked.load_factor - 1.957845).abs() < 5e-7);
    let mut by_n = TrimSpec::level(502.0 * FOOT, 10_000.0 * FOOT);
    by_n.load_factor = Some(banked.load_factor);
    let t = trim::trim(&m, &by_n).expect("load-factor turn trims");
    assert!((t.load_factor - banked.load_factor).abs() < 1e-12);
    assert!(
        (t.bank_rad - 60f64.to_radians()).abs() < 1e-8,
        "{}",
        t.bank_rad
    );
    assert!((t.turn_rate_rad_s - banked.turn_rate_rad_s).abs() < 1e-9);
    assert!(t.free.iter().any(|v| v == "bank") && t.free.iter().any(|v| v == "turn_rate"));
}

/// The starting value (the value, if fixed) and the freedom of `var` in `spec`.
#[track_caller]
fn start(model: &NonlinearModel, spec: &TrimSpec, var: trim::Variable) -> (f64, bool) {
    let (vars, _) = spec.variables(model).unwrap();
    let (_, x, free) = vars.into_iter().find(|(v, _, _)| *v == var).unwrap();
    (x, free)
}

#[test]
fn a_turn_or_pull_up_starts_from_its_coordinated_kinematics() {
    // The Newton iteration starts on the level coordinated turn tan φ = ΩV/g, n = 1/cos φ
    // (Durham eq. 7.31), and the pull-up n = 1 + Vθ̇/g: the guesses the solver converges from.
    use trim::Variable::{Bank, PullUpRate, TurnRate};
    let m = f16();
    let g = m.body.gravity_m_s2;
    let v = 502.0 * FOOT;
    let turn = |f: &dyn Fn(&mut TrimSpec)| {
        let mut s = TrimSpec::level(v, 10_000.0 * FOOT);
        f(&mut s);
        s
    };
    // By the bank, 60°: n = 2, Ω = g √3/V; Ω free, φ fixed.
    let s = turn(&|s| s.bank_rad = Some(60f64.to_radians()));
    let (omega, omega_free) = start(&m, &s, TurnRate);
    assert!(
        (omega * v / (g * 3f64.sqrt()) - 1.0).abs() < 1e-14,
        "{omega}"
    );
    assert_eq!((omega_free, start(&m, &s, Bank).1), (true, false));
    // By the turn rate, 0.2 rad/s: φ = atan(0.2 V/g), free; Ω fixed.
    let s = turn(&|s| s.turn_rate_rad_s = Some(0.2));
    let (phi, phi_free) = start(&m, &s, Bank);
    assert!((phi.tan() * g / (0.2 * v) - 1.0).abs() < 1e-14, "{phi}");
    assert_eq!((phi_free, start(&m, &s, TurnRate)), (true, (0.2, false)));
    // By the load factor, 2.5: cos φ = 1/2.5, Ω = g tan φ/V = g √(n² − 1)/V, both free.
    let s = turn(&|s| s.load_factor = Some(2.5));
    let (phi, phi_free) = start(&m, &s, Bank);
    let (omega, omega_free) = start(&m, &s, TurnRate);
    assert!((phi.cos() * 2.5 - 1.0).abs() < 1e-14, "{phi}");
    assert!((omega * v / (g * (2.5f64.powi(2) - 1.0).sqrt()) - 1.0).abs() < 1e-14);
    assert!(phi_free && omega_free);
    // A pull-up at n = 3: θ̇ = 2g/V, free.
    let mut s = turn(&|s| s.load_factor = Some(3.0));
    s.maneuver = Maneuver::PullUp;
    let (q, q_free) = start(&m, &s, PullUpRate);
    assert!((q * v / (2.0 * g) - 1.0).abs() < 1e-14, "{q}");
    assert!(q_free);
}

#[test]
fn a_free_control_starts_at_its_default_else_mid_range_of_a_fraction_else_zero() {
    use trim::Variable::Control;
    let mut m = f16();
    let spec = TrimSpec::level(502.0 * FOOT, 10_000.0 * FOOT);
    let throttle = m.control_by_name("throttle").unwrap();
    let elevator = m.control_by_name("elevator").unwrap();
    // The file's throttle default, 0.2; the elevator (an angle, default 0) at 0.
    assert_eq!(start(&m, &spec, Control(throttle)), (0.2, true));
    assert_eq!(start(&m, &spec, Control(elevator)), (0.0, true));
    // Without a default, a fraction starts mid-range: (0.2 + 0.9)/2.
    let c = &mut m.controls[throttle];
    (c.default, c.min, c.max) = (0.0, Some(0.2), Some(0.9));
    let (x, free) = start(&m, &spec, Control(throttle));
    assert!((x - 0.55).abs() < 1e-15 && free, "{x}");
    // An angle with stops does not: it starts at 0.
    let c = &mut m.controls[elevator];
    (c.min, c.max) = (Some(-5.0), Some(25.0));
    assert_eq!(start(&m, &spec, Control(elevator)), (0.0, true));
    // A fixed control is held at its value.
    let mut fixed = spec.clone();
    fixed.fixed_controls.push((throttle, 0.7));
    assert_eq!(start(&m, &fixed, Control(throttle)), (0.7, false));
}
