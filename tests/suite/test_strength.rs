//! Tests aimed at mutations an audit planted that no test caught (issue #22): climb and
//! descent trims (the sign of the flight-path residual) and Faddeev–LeVerrier numerators
//! with feedthrough D ≠ 0.

use phugoid::dynamics::ALT;
use phugoid::transfer::{self, Method, Options};
use phugoid::trim::{self, TrimSpec};
use phugoid::units::FOOT;

use crate::common::repo_path;

#[test]
fn f16_climbs_and_descends_at_the_requested_flight_path_angle() {
    // The trim's flight-path equation is sin γ = ḣ/V; flipping the sign of its γ term trims a
    // 3° descent for `--gamma 3deg` (an audit's mutant that no test caught). Checked here by
    // the state derivative itself (ḣ = V sin γ), the kinematics of wings-level flight
    // (θ = α + γ at β = 0), and the energy balance: climbing needs more throttle than level
    // flight, descending less.
    let model = phugoid::aircraft::load(&repo_path("aircraft/f16.toml"))
        .unwrap()
        .nonlinear
        .unwrap();
    let at = |gamma_deg: f64| {
        let mut spec = TrimSpec::level(502.0 * FOOT, 0.0);
        spec.gamma_rad = Some(gamma_deg.to_radians());
        trim::trim(&model, &spec).unwrap()
    };
    let (climb, level, descent) = (at(3.0), at(0.0), at(-3.0));
    for (t, g) in [(&climb, 3.0_f64), (&level, 0.0), (&descent, -3.0)] {
        let hdot = t.evaluation.xdot[ALT];
        assert!(
            (hdot - t.airspeed_m_s * g.to_radians().sin()).abs() < 1e-6,
            "{g}: {hdot}"
        );
        assert!((t.gamma_rad - g.to_radians()).abs() < 1e-9);
        assert!((t.pitch_rad - (t.alpha_rad + t.gamma_rad)).abs() < 1e-9);
    }
    assert!(climb.evaluation.xdot[ALT] > 8.0); // 502 ft/s · sin 3° = 26.3 ft/s = 8.0 m/s
    assert!(descent.evaluation.xdot[ALT] < -8.0);
    assert!(climb.controls[0] > level.controls[0] && level.controls[0] > descent.controls[0]);
    // The drag–thrust balance along the path (β = 0, wings level, thrust on the body x
    // axis): T cos α = D + W sin γ, and normal to it L + T sin α = W cos γ, with the
    // model's W = m g.
    let weight = model.body.mass_kg * model.body.gravity_m_s2;
    for (t, g) in [(&climb, 3.0_f64), (&level, 0.0), (&descent, -3.0)] {
        let (e, gamma) = (&t.evaluation, g.to_radians());
        let along = e.thrust_n * t.alpha_rad.cos() - e.drag_n - weight * gamma.sin();
        let normal = e.lift_n + e.thrust_n * t.alpha_rad.sin() - weight * gamma.cos();
        assert!(along.abs() < 1e-6 * weight, "{g}°: {along} N");
        assert!(normal.abs() < 1e-6 * weight, "{g}°: {normal} N");
    }
    // Climbing 3° costs W sin 3° = 1073 lbf of thrust more than level flight.
    let extra_lbf = (climb.evaluation.thrust_n * climb.alpha_rad.cos()
        - climb.evaluation.drag_n
        - (level.evaluation.thrust_n * level.alpha_rad.cos() - level.evaluation.drag_n))
        / 4.448222;
    assert!(
        (extra_lbf - 20_500.0 * 3f64.to_radians().sin()).abs() < 0.01,
        "{extra_lbf}"
    );
}

#[test]
fn faddeev_numerators_with_feedthrough_match_the_state_space_route() {
    // n_z has a D term from the elevator (its lift): the Faddeev numerator adds d·d_k to
    // each coefficient (Durham app. D); `-=` instead of `+=` went unnoticed. Both routes
    // must give the same polynomial.
    let a4 = phugoid::aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let long = phugoid::flight_condition::prepare_models(&a4, &Default::default())
        .unwrap()
        .models
        .remove(0);
    let ctx = transfer::output_context(&a4, a4.units, None, None);
    let nz = transfer::output(&long, "nz", &ctx).unwrap();
    let e = long
        .inputs
        .iter()
        .position(|s| s.name == "elevator")
        .unwrap();
    assert!(
        nz.d[e].abs() > 1e-3,
        "n_z must have feedthrough: {}",
        nz.d[e]
    );
    let run = |method| {
        let opts = Options {
            method,
            ..Options::default()
        };
        transfer::transfer_functions(&long, &[e], std::slice::from_ref(&nz), &opts)
            .unwrap()
            .functions
            .remove(0)
            .numerator
    };
    let (ss, fd) = (run(Method::StateSpace), run(Method::Faddeev));
    assert_eq!(ss.len(), fd.len(), "{ss:?} vs {fd:?}");
    let big = ss.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    for (a, b) in ss.iter().zip(&fd) {
        assert!((a - b).abs() <= 1e-9 * big, "{ss:?} vs {fd:?}");
    }
    // The leading coefficient is the feedthrough itself (relative degree 0).
    assert!((ss[0] - nz.d[e]).abs() <= 1e-12 * big);
}

/// The F-16 of aircraft/f16.toml without the engine's angular momentum (its gyroscopic
/// moment is the model's only left–right asymmetry).
fn symmetric_f16() -> phugoid::dynamics::NonlinearModel {
    let mut model = phugoid::aircraft::load(&repo_path("aircraft/f16.toml"))
        .unwrap()
        .nonlinear
        .unwrap();
    model.engine_momentum_kg_m2_s = 0.0;
    model
}

#[test]
fn left_and_right_turns_mirror_each_other_and_obey_the_euler_kinematics() {
    // A steady turn at a given turn rate ψ̇ (the input): the body rates are the Euler-angle
    // kinematics of φ̇ = θ̇ = 0 (Durham eq. 4.11 inverted): p = −ψ̇ sin θ, q = ψ̇ sin φ cos θ,
    // r = ψ̇ cos φ cos θ; and a left turn is the mirror image of a right one (β, φ, p, r,
    // aileron, rudder change sign; α, θ, q, throttle, elevator do not).
    use phugoid::dynamics::{P, PHI, Q, R, THETA};
    let model = symmetric_f16();
    let at = |rate_deg_s: f64| {
        let mut spec = TrimSpec::level(502.0 * FOOT, 10_000.0 * FOOT);
        spec.turn_rate_rad_s = Some(rate_deg_s.to_radians());
        trim::trim(&model, &spec).unwrap()
    };
    let (right, left) = (at(5.0), at(-5.0));
    for (t, rate) in [(&right, 5f64.to_radians()), (&left, -5f64.to_radians())] {
        assert!((t.turn_rate_rad_s - rate).abs() < 1e-12);
        let (phi, theta) = (t.state[PHI], t.state[THETA]);
        assert!((t.state[P] + rate * theta.sin()).abs() < 1e-9);
        assert!((t.state[Q] - rate * phi.sin() * theta.cos()).abs() < 1e-9);
        assert!((t.state[R] - rate * phi.cos() * theta.cos()).abs() < 1e-9);
        assert!(t.gamma_rad.abs() < 1e-9);
    }
    // A right turn banks right.
    assert!(right.bank_rad > 0.3 && left.bank_rad < -0.3);
    let mirror = [
        ("alpha", right.alpha_rad, left.alpha_rad, 1.0),
        ("beta", right.beta_rad, left.beta_rad, -1.0),
        ("bank", right.bank_rad, left.bank_rad, -1.0),
        ("theta", right.pitch_rad, left.pitch_rad, 1.0),
        ("p", right.state[P], left.state[P], -1.0),
        ("q", right.state[Q], left.state[Q], 1.0),
        ("r", right.state[R], left.state[R], -1.0),
    ];
    // To 1e-7 rad (6e-6°, far below the printed 4 decimals): the two trims converge from
    // different starting residuals, and β and θ are weakly determined in a turn (they
    // differ by 1e-8 rad at residuals of 1e-12).
    for (what, a, b, sign) in mirror {
        assert!((a - sign * b).abs() < 1e-7, "{what}: {a} vs {b}");
    }
    // Controls: throttle, elevator, aileron, rudder (the file's order). Stevens & Lewis's
    // aileron and rudder effectiveness tables (dLda, dNda, dLdr, dNdr) are tabulated over
    // β = −30…30° and are not exactly odd in β: the lateral controls mirror to 1e-3 of
    // their size (they differ by 1.3e-7 rad of 3.3e-4 here), the others to 1e-7.
    for (i, sign, tol) in [
        (0, 1.0, 1e-7),
        (1, 1.0, 1e-7),
        (2, -1.0, 1e-3),
        (3, -1.0, 1e-3),
    ] {
        let (a, b) = (right.controls[i], left.controls[i]);
        assert!(
            (a - sign * b).abs() < tol * a.abs().max(1e-4),
            "control {i}: {a} vs {b}"
        );
    }
}

#[test]
fn pull_up_and_push_over_balance_the_normal_forces() {
    // Instantaneous pull-up at the bottom of a loop (γ = 0, φ = 0) with pitch rate q (the
    // input): the forces normal to the flight path give m V q = L + T sin α − W (thrust on
    // the body x axis), so the trim's load factor n = L/W must be 1 + q V/g − T sin α/W.
    // A push-over is the same with q < 0; the pull-up needs more α and more lift.
    let model = symmetric_f16();
    let g = model.body.gravity_m_s2; // the file's 32.17 ft/s²
    assert!((g - 32.17 * FOOT).abs() < 1e-12);
    let weight = model.body.mass_kg * g;
    let v = 400.0 * FOOT;
    let at = |q_deg_s: f64| {
        let mut spec = TrimSpec::level(v, 0.0);
        spec.maneuver = trim::Maneuver::PullUp;
        spec.pitch_rate_rad_s = Some(q_deg_s.to_radians());
        trim::trim(&model, &spec).unwrap()
    };
    let (pull, level, push) = (at(5.0), at(0.0), at(-5.0));
    for (t, q_deg) in [(&pull, 5.0_f64), (&level, 0.0), (&push, -5.0)] {
        let q = q_deg.to_radians();
        assert!((t.pitch_rate_rad_s - q).abs() < 1e-12);
        assert!(t.gamma_rad.abs() < 1e-9 && t.bank_rad.abs() < 1e-12);
        assert!((t.pitch_rad - t.alpha_rad).abs() < 1e-9);
        let thrust_normal = t.evaluation.thrust_n * t.alpha_rad.sin() / weight;
        let by_hand = 1.0 + q * v / g - thrust_normal;
        assert!(
            (t.load_factor - by_hand).abs() < 1e-6,
            "q {q_deg}: n {} vs {by_hand}",
            t.load_factor
        );
    }
    // 5°/s at 400 ft/s is 0.354 g of centripetal acceleration either way.
    assert!(pull.load_factor > 1.3 && push.load_factor < 0.7);
    assert!(pull.alpha_rad > level.alpha_rad && level.alpha_rad > push.alpha_rad);
}
