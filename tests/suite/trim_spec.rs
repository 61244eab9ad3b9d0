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
