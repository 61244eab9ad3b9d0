//! The measurements of `quality::extract` on small synthetic models whose answers are known
//! in closed form (issue #22): n/α and 1/T_θ2 from −A⁻¹B by hand, dγ/dV in each speed unit,
//! the 3.3.2.2 step-roll ratio of second-order roll-rate responses, and the 3.3.4 time to
//! bank of a roll that is linear in time. Each aims at mutants of src/quality/extract.rs that
//! the models of the aircraft files (SI units, elevator and aileron first) cannot tell apart.

use phugoid::quality::{Category, Class, ExtractOptions, FlightData, extract};
use phugoid::state_space::{Signal, StateSpace};
use std::f64::consts::PI;

fn model(
    name: &str,
    states: &[(&str, &str)],
    inputs: &[(&str, &str)],
    a: &[f64],
    b: &[f64],
) -> StateSpace {
    let n = states.len();
    StateSpace {
        name: name.into(),
        states: states.iter().map(|(s, u)| Signal::new(s, u)).collect(),
        inputs: inputs.iter().map(|(s, u)| Signal::new(s, u)).collect(),
        a: nalgebra::DMatrix::from_row_slice(n, n, a),
        b: nalgebra::DMatrix::from_row_slice(n, inputs.len(), b),
        time_unit: "s".into(),
        outputs: Vec::new(),
    }
}

fn options(airspeed_m_s: Option<f64>, roll_deflection_rad: Option<f64>) -> ExtractOptions {
    ExtractOptions {
        airspeed_m_s,
        alpha_axes_rad: 0.0,
        n_alpha_approx: None,
        roll_deflection_rad,
        speed_range: None,
        class: Class::I,
        category: Category::A,
    }
}

/// A short-period (α, q) model in `alpha_unit`/`q_unit` with the throttle as input 0 and
/// the elevator as input 1: A = [−2 1; −10 −3], B_δe = (−0.2, −8), B_δT = (0.5, 0).
fn short_period(alpha_unit: &str, q_unit: &str) -> StateSpace {
    model(
        "longitudinal",
        &[("alpha", alpha_unit), ("q", q_unit)],
        &[("throttle", "1"), ("elevator", "deg")],
        &[-2.0, 1.0, -10.0, -3.0],
        &[0.5, -0.2, 0.0, -8.0],
    )
}

/// A lateral model whose bank grows linearly under the aileron: states β (rad), p (deg/s),
/// φ (deg) with A = diag(−1, −2, 0); inputs rudder (input 0, no bank) and aileron (input
/// 1) with ṗ = `b_p` δa and φ̇ = `c` δa (deg/s per deg).
fn linear_roll(b_p: f64, c: f64) -> StateSpace {
    model(
        "lateral",
        &[("beta", "rad"), ("p", "deg/s"), ("phi", "deg")],
        &[("rudder", "deg"), ("aileron", "deg")],
        &[-1.0, 0.0, 0.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0],
        &[0.1, 0.0, 0.7, b_p, 0.0, c],
    )
}

/// (α, q) = −A⁻¹B δe by hand: A⁻¹ = [−3 −1; 10 −2]/16, so α = −8.6/16 = −0.5375 and
/// q = −14/16 = −0.875 (in the states' units) per unit elevator; 1/T_θ2 = q/α = 70/43 1/s
/// with both in degrees, n/α = V (1/T_θ2)/g = 16.60003 g/rad at V = 100 m/s. The throttle
/// column (input 0) would give q/α = −10/3.
#[test]
fn n_alpha_and_one_over_t_theta2_in_degrees_by_hand() {
    let by_hand = 70.0 / 43.0;
    let lat = linear_roll(2.0, 2.3);
    for models in [
        vec![short_period("deg", "deg/s"), lat.clone()],
        vec![lat.clone(), short_period("deg", "deg/s")],
    ] {
        let d = extract(&models, &options(Some(100.0), None));
        let inv_t = d.one_over_t_theta2.clone().unwrap();
        assert!((inv_t - by_hand).abs() < 1e-12, "{inv_t}");
        let n_alpha = d.n_alpha.clone().unwrap();
        assert!(
            (n_alpha - 100.0 * by_hand / 9.80665).abs() < 1e-11,
            "{n_alpha}"
        );
        assert!((n_alpha - 16.60003).abs() < 5e-6);
    }
    // α in rad and q in deg/s: q/α = (70/43)(π/180) = 0.02841234 1/s.
    let d = extract(&[short_period("rad", "deg/s")], &options(Some(100.0), None));
    let inv_t = d.one_over_t_theta2.unwrap();
    assert!((inv_t - by_hand * PI / 180.0).abs() < 1e-14, "{inv_t}");
    assert!((inv_t - 0.02841234).abs() < 5e-9);
}

/// The speed state in m/s and in kt (the existing test has ft/s): with A = diag(−1, −2, −3,
/// −0.5) the steady state is x = (B_u, 0.25°, 0, 0.4°), Δγ = θ − α = 0.15°. B_u = 1 kt
/// gives dγ/dV = 0.15 deg/kt; B_u = 1 m/s = 3600/1852 kt gives 0.15·1852/3600 = 0.0771667.
#[test]
fn flight_path_slope_with_the_speed_in_m_s_and_in_knots() {
    for (unit, by_hand) in [("kt", 0.15), ("m/s", 0.15 * 1852.0 / 3600.0)] {
        let d = extract(&[slope_model(unit, 1.0)], &options(None, None));
        let slope = d.flight_path_slope.unwrap();
        assert!(
            (slope - by_hand).abs() < 1e-13,
            "{unit}: {slope} vs {by_hand}"
        );
    }
    assert!((0.15 * 1852.0 / 3600.0 - 0.0771667_f64).abs() < 5e-8);
}

fn slope_model(speed_unit: &str, b_u: f64) -> StateSpace {
    model(
        "longitudinal",
        &[
            ("u", speed_unit),
            ("alpha", "deg"),
            ("q", "deg/s"),
            ("theta", "deg"),
        ],
        &[("elevator", "deg")],
        &[
            -1.0, 0.0, 0.0, 0.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.0, -0.5,
        ],
        &[b_u, 0.5, 0.0, 0.2],
    )
}

/// No steady change is no measurement, said as such (not an infinite quotient caught later):
/// A = diag(−2, −3), B = (0, 6) gives α = 0, q = 2; B_u = 0 gives Δu = 0.
#[test]
fn a_zero_steady_change_is_reported_as_none() {
    let ss = model(
        "longitudinal",
        &[("alpha", "rad"), ("q", "rad/s")],
        &[("elevator", "rad")],
        &[-2.0, 0.0, 0.0, -3.0],
        &[0.0, 6.0],
    );
    let d = extract(&[ss], &options(Some(100.0), None));
    for r in [&d.n_alpha, &d.one_over_t_theta2] {
        let why = r.clone().unwrap_err();
        assert!(why.contains("no steady angle-of-attack change"), "{why}");
    }
    let d = extract(&[slope_model("m/s", 0.0)], &options(None, None));
    let why = d.flight_path_slope.unwrap_err();
    assert!(why.contains("no steady speed change"), "{why}");
}

/// A steady change of 1e-315 (subnormal) makes q/α and dγ/dV overflow to infinity: an error,
/// not a measurement.
#[test]
fn an_overflowing_quotient_is_an_error() {
    let d = extract(&[slope_model("m/s", 1e-315)], &options(None, None));
    let why = d.flight_path_slope.unwrap_err();
    assert!(
        why.contains("beyond the range of floating-point numbers"),
        "{why}"
    );
    let ss = model(
        "longitudinal",
        &[("alpha", "rad"), ("q", "rad/s")],
        &[("elevator", "rad")],
        &[-2.0, 0.0, 0.0, -3.0],
        &[2e-315, 6.0],
    );
    let d = extract(&[ss], &options(Some(100.0), None));
    for r in [&d.n_alpha, &d.one_over_t_theta2] {
        let why = r.clone().unwrap_err();
        assert!(
            why.contains("beyond the range of floating-point numbers"),
            "{why}"
        );
    }
}

/// ÿ + 2σẏ + ω²y = b₁u̇ + b₂u as states (β, p), p = y: ṗ = −2σp + β + b₁u, β̇ = −ω²p + b₂u.
fn second_order_roll(sigma: f64, wd: f64, b1: f64, b2: f64) -> StateSpace {
    let w2 = wd * wd + sigma * sigma;
    model(
        "lateral",
        &[("beta", "rad"), ("p", "rad/s")],
        &[("aileron", "rad")],
        &[0.0, -w2, 1.0, -2.0 * sigma],
        &[b2, b1],
    )
}

fn step_ratio(d: &FlightData) -> f64 {
    d.step_roll.as_ref().unwrap().p_min_over_p_peak
}

/// 3.3.2.2 p_min/p_peak. For p/δa = ω²/(s² + 2σs + ω²), p(t) = 1 − e^{−σt}(cos ω_d t +
/// (σ/ω_d) sin ω_d t) peaks at t = π/ω_d at 1 + M and has its first minimum at 2π/ω_d at
/// 1 − M², M = e^{−σπ/ω_d}: the ratio is 1 − M. With σ = 0.5, ω_d = π both fall on the
/// 0.01 s samples (k = 100, 200): 1 − e^{−0.5} = 0.3934693.
#[test]
fn step_roll_ratio_of_a_second_order_roll_rate_is_one_minus_the_overshoot() {
    let w2 = PI * PI + 0.25;
    let d = extract(&[second_order_roll(0.5, PI, 0.0, w2)], &options(None, None));
    let ratio = step_ratio(&d);
    assert!((ratio - (1.0 - (-0.5f64).exp())).abs() < 1e-9, "{ratio}");
    assert!((ratio - 0.3934693).abs() < 5e-8);
}

/// A negative aileron effectiveness (b₁ = −1, b₂ = −(π + σ)) is rolled the other way: the
/// response to −δa is p/δa = (s + π + σ)/(s² + 2σs + ω²), whose step response p(t) =
/// K[1 − e^{−σt}(cos πt + (σ/π) sin πt)] + e^{−σt} sin(πt)/π, K = (π + σ)/ω², has
/// ṗ ∝ e^{−σt}(sin πt + cos πt): the peak at t = 0.75 s and the minimum at 1.75 s, both on
/// samples. σ = 0.5: p(0.75) = 0.6616008, p(1.75) = 0.1768373, ratio 0.2672870
/// (scipy.signal.step on the 0.01 s grid: 0.26728700361).
#[test]
fn step_roll_of_a_negative_aileron_derivative_rolls_the_right_way() {
    let (sigma, b) = (0.5f64, PI + 0.5);
    let w2 = PI * PI + sigma * sigma;
    let k = b / w2;
    let p = |t: f64| {
        k * (1.0 - (-sigma * t).exp() * ((PI * t).cos() + sigma / PI * (PI * t).sin()))
            + (-sigma * t).exp() * (PI * t).sin() / PI
    };
    let by_hand = p(1.75) / p(0.75);
    assert!((p(0.75) - 0.6616008).abs() < 5e-8 && (p(1.75) - 0.1768373).abs() < 5e-8);
    let d = extract(
        &[second_order_roll(sigma, PI, -1.0, -b)],
        &options(None, None),
    );
    let ratio = step_ratio(&d);
    assert!((ratio - by_hand).abs() < 1e-9, "{ratio} vs {by_hand}");
    assert!((ratio - 0.2672870).abs() < 5e-8);
}

/// A peak with no minimum within the 10 s simulated: σ = 0.1, ω_d = π/6 peaks at 6 s
/// (1 + e^{−0.6} = 1.548812) and is still falling at 10 s, p(10) = 1 − e^{−1}(cos(5π/3) +
/// (0.6/π) sin(5π/3)) = 0.8769070: the ratio is p(10)/p(6) = 0.5661806.
#[test]
fn step_roll_without_a_minimum_in_ten_seconds_uses_the_last_value() {
    let (sigma, wd) = (0.1f64, PI / 6.0);
    let p = |t: f64| 1.0 - (-sigma * t).exp() * ((wd * t).cos() + sigma / wd * (wd * t).sin());
    let by_hand = p(10.0) / p(6.0);
    assert!((p(6.0) - (1.0 + (-0.6f64).exp())).abs() < 1e-12);
    assert!((by_hand - 0.5661806).abs() < 5e-8);
    let w2 = wd * wd + sigma * sigma;
    let d = extract(
        &[second_order_roll(sigma, wd, 0.0, w2)],
        &options(None, None),
    );
    let ratio = step_ratio(&d);
    assert!((ratio - by_hand).abs() < 1e-9, "{ratio} vs {by_hand}");
}

/// A first-order roll rate (ṗ = −2p + 3δa) rises monotonically: no peak, ratio 1.
#[test]
fn step_roll_of_a_monotonic_roll_rate_is_one() {
    let ss = model(
        "lateral",
        &[("beta", "rad"), ("p", "rad/s")],
        &[("aileron", "rad")],
        &[-1.0, 0.0, 0.0, -2.0],
        &[0.0, 3.0],
    );
    let d = extract(&[ss], &options(None, None));
    assert_eq!(step_ratio(&d), 1.0);
}

/// 3.3.4 by hand: φ̇ = c δa with δa = 20° (the roll limit) and c = 2.3 deg/s per deg is a
/// bank rate of 46 deg/s, so Class I Category A's 60° (Table IXa: 1.3 / 1.7 / 2.6 s) takes
/// 60/46 = 1.304348 s, found between the 0.005 s samples 260 and 261. An aileron whose
/// ṗ/δa is negative (b_p = −2, c = −2.3) is deflected the other way and banks the same.
#[test]
fn time_to_bank_of_a_linear_roll_by_hand() {
    for (b_p, c) in [(2.0, 2.3), (-2.0, -2.3)] {
        let d = extract(
            &[linear_roll(b_p, c)],
            &options(None, Some(20f64.to_radians())),
        );
        let rt = d.roll_time.unwrap();
        assert_eq!(rt.requirement.bank_deg, 60.0);
        assert_eq!(rt.requirement.time_s, [1.3, 1.7, 2.6]);
        assert_eq!(rt.control, "aileron");
        assert!((rt.deflection_deg - 20.0).abs() < 1e-12);
        let t = rt
            .time_s
            .unwrap_or_else(|| panic!("b_p = {b_p}: 60° not reached"));
        assert!((t - 60.0 / 46.0).abs() < 1e-10, "b_p = {b_p}: {t}");
        assert!((t - 1.304348).abs() < 5e-7);
    }
}

/// The A-4 of Durham ch. 11 problem 1 with ±20° of aileron, once as printed (Cl_dl = 0.08,
/// Cn_dl = 0.06) and once with the opposite aileron sign convention (Cl_dl = −0.08, Cn_dl =
/// −0.06): the same airplane, deflected the other way, so the same time to 90° (Table IXb,
/// Class IV, Category A, range M) — the printed file's time is the one
/// `quality::roll_performance_time_to_bank_matches_an_independent_integration` checks
/// against RK4.
#[test]
fn a_reversed_aileron_sign_convention_banks_in_the_same_time() {
    use phugoid::quality::{FlightPhase, Mission, Request, SpeedRange, Standard};
    let text = std::fs::read_to_string(crate::common::repo_path("aircraft/a4-skyhawk.toml"))
        .unwrap()
        .replace(
            "roll = { name = \"aileron\", positive = \"right roll (sign of Cl_dl in Table A.1)\" }",
            "roll = { name = \"aileron\", min = -20.0, max = 20.0 }",
        );
    let reversed = text
        .replace("Cl_dl = 0.08", "Cl_dl = -0.08")
        .replace("Cn_dl = 0.06", "Cn_dl = -0.06");
    assert!(reversed.contains("Cl_dl = -0.08") && reversed.contains("Cn_dl = -0.06"));
    assert!(text.contains("min = -20.0, max = 20.0"));
    let req = Request {
        mission: Mission {
            standard: Standard::Mil8785C,
            class: Class::IV,
            category: Category::A,
            phase: Some(FlightPhase::Ga),
        },
        speed_range: Some(SpeedRange::Medium),
        airspeed_m_s: None,
        alpha_axes_rad: 0.0,
    };
    let time = |text: &str| {
        let ac = phugoid::aircraft::parse("a4-limits.toml", text).unwrap();
        let e = crate::common::flying_qualities(&ac, &req, None).unwrap().0;
        e.data.roll_time.unwrap().time_s
    };
    let printed = time(&text).expect("the printed A-4 reaches 90°");
    let other_way = time(&reversed).expect("the reversed-sign A-4 reaches 90°");
    assert!(
        (printed - other_way).abs() < 1e-12,
        "{printed} vs {other_way}"
    );
}

/// A roll rate that peaks within the first 0.01 s sample and washes out: p/δa =
/// c s/((s + c)(s + a)), c = 1000, a = 1, p(t) = c/(c − a) (e^{−at} − e^{−ct}) peaks at
/// ln(c/a)/(c − a) = 6.9 ms, so the first sample is the peak, and p falls without a minimum
/// for the 10 s simulated: the ratio is p(10)/p(0.01) = (e^{−10} − e^{−10⁴})/(e^{−0.01} −
/// e^{−10}) = 4.585831e-5 (scipy.signal.step on the same grid: 4.5858309545e-5).
#[test]
fn step_roll_of_a_roll_rate_that_peaks_at_the_first_sample() {
    let (c, a) = (1000.0f64, 1.0f64);
    let p = |t: f64| c / (c - a) * ((-a * t).exp() - (-c * t).exp());
    let by_hand = p(10.0) / p(0.01);
    assert!((by_hand - 4.585831e-5).abs() < 5e-12, "{by_hand}");
    assert!(p(0.01) > p(0.02) && p(0.01) > p(0.0));
    // ṗ = −(a + c) p + β + c δa, β̇ = −a c p (observer form of c s/(s² + (a + c) s + a c)).
    let ss = model(
        "lateral",
        &[("beta", "rad"), ("p", "rad/s")],
        &[("aileron", "rad")],
        &[0.0, -a * c, 1.0, -(a + c)],
        &[0.0, c],
    );
    let ratio = step_ratio(&extract(&[ss], &options(None, None)));
    assert!(
        (ratio - by_hand).abs() < 1e-9 * by_hand,
        "{ratio} vs {by_hand}"
    );
}

/// An aileron whose ṗ/δa is zero but whose roll rate follows it one integration later (here
/// b₁ = 0, b₂ = −ω²: p/δa = −ω²/(s² + 2σs + ω²)) is rolled by the sign of its first nonzero
/// Markov parameter C_p A B = b₂: deflected the other way, it gives the ratio of the
/// positive case, 1 − e^{−0.5} = 0.3934693. Read as positive, the first peak of −p would
/// be p's first minimum and the ratio (1 + M³)/(1 − M²) = 1.935.
#[test]
fn step_roll_of_an_aileron_reaching_the_roll_rate_through_sideslip_rolls_the_right_way() {
    let w2 = PI * PI + 0.25;
    let d = extract(
        &[second_order_roll(0.5, PI, 0.0, -w2)],
        &options(None, None),
    );
    let ratio = step_ratio(&d);
    assert!((ratio - (1.0 - (-0.5f64).exp())).abs() < 1e-9, "{ratio}");
}

/// The actuated roll below: states β (decoupled), p (deg/s), φ (deg), δa (deg) with
/// ṗ = −2p + L δa + `b_p` u, φ̇ = p, δ̇a = 10(u − δa).
#[rustfmt::skip]
fn actuated(l: f64, b_p: f64) -> StateSpace {
    model(
        "lateral",
        &[("beta", "rad"), ("p", "deg/s"), ("phi", "deg"), ("da", "deg")],
        &[("aileron", "deg")],
        &[
            -1.0, 0.0, 0.0, 0.0,
            0.0, -2.0, 0.0, l,
            0.0, 1.0, 0.0, 0.0,
            0.0, 0.0, 0.0, -10.0,
        ],
        &[0.0, b_p, 0.0, 10.0],
    )
}

/// The 3.3.4 time to bank (Class I, Category A: 60°) with ±20° of aileron.
fn time_to_bank(ss: StateSpace) -> Option<f64> {
    let d = extract(&[ss], &options(None, Some(20f64.to_radians())));
    d.roll_time.unwrap().time_s
}

/// 3.3.4 through a first-order actuator: states β (rad, decoupled), p (deg/s), φ (deg), δa (deg) with
/// ṗ = −2p + L δa, φ̇ = p, δ̇a = 10(u − δa), so ṗ/u = 0 and the sign is that of C_p A B = 10 L.
/// For a step u = U: φ(t) = L U (t/2 − 0.3 + 0.3125 e^{−2t} − 0.0125 e^{−10t}) (partial
/// fractions of 10 L U/(s²(s + 2)(s + 10))). With |L| = 3 and U = 20°, 60° (Class I,
/// Category A) is reached at t = 2.596528 s, solved here by bisection; L = −3 is deflected
/// the other way and banks in the same time (it used to roll away and never reach it).
#[test]
fn time_to_bank_through_an_actuator_by_hand() {
    let phi =
        |t: f64| 60.0 * (t / 2.0 - 0.3 + 0.3125 * (-2.0 * t).exp() - 0.0125 * (-10.0 * t).exp());
    let (mut lo, mut hi) = (1.0, 4.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if phi(mid) < 60.0 { lo = mid } else { hi = mid }
    }
    let by_hand = 0.5 * (lo + hi);
    assert!((by_hand - 2.596528).abs() < 5e-7, "{by_hand}");
    for l in [3.0, -3.0] {
        let t = time_to_bank(actuated(l, 0.0));
        let t = t.unwrap_or_else(|| panic!("L = {l}: 60° not reached"));
        assert!((t - by_hand).abs() < 1e-6, "L = {l}: {t} vs {by_hand}");
    }
}

/// The actuated roll above with a round-off ṗ/δa of the wrong sign, 1e-12 against B's
/// largest entry 10 (below 1e-12 of it, it does not decide the sign): L = ±3 still bank to 60°
/// in 2.596528 s (read as the sign, it would roll both away).
#[test]
fn a_round_off_roll_rate_entry_does_not_decide_the_sign() {
    for l in [3.0, -3.0] {
        let t = time_to_bank(actuated(l, -l.signum() * 1e-12));
        let t = t.unwrap_or_else(|| panic!("L = {l}: 60° not reached"));
        assert!((t - 2.596528).abs() < 1e-6, "L = {l}: {t}");
    }
}

/// Nine first-order lags (τ = 0.1 s) between the aileron and the roll rate: the first
/// nonzero Markov parameter C_p A⁹ B has the sign of L, found with the powers of A
/// normalized at each step (unnormalized, B's 10 and A's 10s would overflow on the way).
/// L = ±3 bank the same: the same time, reached within the 10 s simulated.
#[test]
fn time_to_bank_through_nine_lags_is_the_same_for_either_sign() {
    let time = |l: f64| {
        // States β, p, φ, a1 … a9: ṗ = −2p + L a1, ȧ_k = 10(a_{k+1} − a_k), ȧ9 = 10(u − a9).
        let n = 12;
        let mut a = vec![0.0; n * n];
        let mut at = |i: usize, j: usize, v: f64| a[i * n + j] = v;
        at(0, 0, -1.0);
        at(1, 1, -2.0);
        at(1, 3, l);
        at(2, 1, 1.0);
        for k in 3..n {
            at(k, k, -10.0);
            if k + 1 < n {
                at(k, k + 1, 10.0);
            }
        }
        let mut b = vec![0.0; n];
        b[n - 1] = 10.0;
        let mut states = vec![("beta", "rad"), ("p", "deg/s"), ("phi", "deg")];
        let lags: Vec<String> = (1..=9).map(|k| format!("a{k}")).collect();
        states.extend(lags.iter().map(|s| (s.as_str(), "deg")));
        time_to_bank(model("lateral", &states, &[("aileron", "deg")], &a, &b))
    };
    let (up, down) = (time(3.0), time(-3.0));
    let up = up.expect("L = 3 reaches 60°");
    assert!(up > 2.596528 + 0.5, "the lags delay the bank: {up}");
    assert_eq!(down, Some(up));
}
