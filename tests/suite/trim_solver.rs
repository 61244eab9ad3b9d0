//! The trim solver's assembly and report (src/trim/solve.rs), aimed at the survivors of
//! `cargo mutants` on it (issue #22, docs/validation.md): the engine states of a model with
//! more than one lagged engine, the power and lift-to-drag outputs, and a failed trim's
//! residuals (in their units) and saturated variables. Expected values by hand from the
//! model's data (Durham's derivatives, Stevens & Lewis's engine tables), not from output.

use phugoid::aircraft::{self, DerivativeAircraft, Model};
use phugoid::dynamics::{self, NonlinearModel};
use phugoid::trim::{self, Maneuver, TrimError, TrimSpec, Variable};
use phugoid::units::{FOOT, POUND_FORCE};

use crate::common::repo_path;

fn f16() -> NonlinearModel {
    aircraft::load(&repo_path("aircraft/f16.toml"))
        .unwrap()
        .nonlinear
        .unwrap()
}

/// Stevens & Lewis's F100 below military power at sea level (their subroutine THRUST):
/// pow = TGEAR(δ_T) = 64.94 δ_T (δ_T ≤ 0.77) and T = T_idle + (T_mil − T_idle) pow/50, the
/// h = 0 columns of the idle and military tables interpolated between Mach 0.4 (60, 12,610
/// lbf) and 0.6 (−1020, 12,640 lbf). Returns (pow in percent, T in lbf).
fn f100_at_sea_level(throttle: f64, mach: f64) -> (f64, f64) {
    assert!((0.4..=0.6).contains(&mach) && throttle <= 0.77);
    let t = (mach - 0.4) / 0.2;
    let idle = 60.0 + (-1020.0 - 60.0) * t;
    let mil = 12610.0 + (12640.0 - 12610.0) * t;
    let pow = 64.94 * throttle;
    (pow, idle + (mil - idle) * pow / 50.0)
}

/// Power = thrust × airspeed, with the thrust of the nominal trim (502 ft/s, sea level)
/// from the engine tables by hand.
#[test]
fn the_trim_power_is_the_thrust_times_the_airspeed() {
    let m = f16();
    let v = 502.0 * FOOT;
    let t = trim::trim(&m, &TrimSpec::level(v, 0.0)).unwrap();
    let (_, thrust_lbf) = f100_at_sea_level(t.controls[0], t.mach);
    let thrust = thrust_lbf * POUND_FORCE;
    assert!(
        (t.thrust_n - thrust).abs() < 1e-9 * thrust,
        "{} vs {thrust}",
        t.thrust_n
    );
    let power = thrust * v;
    assert!(
        (t.power_w - power).abs() < 1e-9 * power,
        "{} vs {power}",
        t.power_w
    );
    // No starting guess is a trim: at least one Newton iteration, at most 60 for each of
    // the six starting guesses.
    assert!((1..=360).contains(&t.iterations), "{}", t.iterations);
}

/// Two F100s on one throttle (the second a copy of the first): each engine state is the
/// steady power TGEAR(δ_T) of the shared throttle, the altitude state is the trim's, and the
/// thrust is twice one engine's by hand (a state written to the wrong slot leaves the second
/// engine at zero power, or overwrites the altitude).
#[test]
fn each_lagged_engine_holds_the_steady_power_of_its_throttle() {
    let mut m = f16();
    let mut second = m.engines[0].clone();
    second.name = "f100_2".into();
    m.engines.push(second);
    assert_eq!(m.n_states(), dynamics::N_RIGID + 2);
    let t = trim::trim(&m, &TrimSpec::level(502.0 * FOOT, 0.0)).unwrap();
    let (pow, thrust_lbf) = f100_at_sea_level(t.controls[0], t.mach);
    for k in [dynamics::N_RIGID, dynamics::N_RIGID + 1] {
        assert!(
            (t.state[k] - pow).abs() < 1e-12 * pow,
            "state {k}: {} vs {pow}",
            t.state[k]
        );
    }
    assert_eq!(t.state[dynamics::ALT], 0.0);
    let thrust = 2.0 * thrust_lbf * POUND_FORCE;
    assert!(
        (t.thrust_n - thrust).abs() < 1e-9 * thrust,
        "{} vs {thrust}",
        t.thrust_n
    );
}

/// A glide (engine out, throttle held, γ free): along the path W sin γ = −D and normal to it
/// W cos γ = L, so L/D = −1/tan γ.
#[test]
fn a_glide_s_lift_to_drag_ratio_is_the_cotangent_of_its_descent() {
    let mut m = f16();
    m.engines[0].operating = false;
    let mut spec = TrimSpec::level(502.0 * FOOT, 0.0);
    spec.gamma_rad = None;
    spec.fixed_controls.push((0, 0.0));
    let t = trim::trim(&m, &spec).unwrap();
    assert_eq!(t.thrust_n, 0.0);
    assert_eq!(t.power_w, 0.0);
    assert!(t.gamma_rad < -0.05, "{}", t.gamma_rad);
    let by_hand = -1.0 / t.gamma_rad.tan();
    assert!(
        (t.lift_to_drag - by_hand).abs() < 1e-8 * by_hand,
        "{} vs {by_hand}",
        t.lift_to_drag
    );
}

fn twin_engine() -> (DerivativeAircraft, NonlinearModel) {
    let ac = aircraft::load(&repo_path("aircraft/twin-engine.toml")).unwrap();
    let Model::Derivatives(d) = ac.model else {
        panic!("derivative model")
    };
    (*d, ac.nonlinear.unwrap())
}

/// A trim that cannot start (`max_iterations = 0`) reports the residuals of its best
/// starting guess, in their units, and the variables at a limit. Durham's twin-engine
/// airplane at its reference speed and altitude with θ = 0 held and the airspeed free
/// instead; the aileron held at an upper limit δa = −0.03 rad and the rudder at a lower limit
/// δr = 0.02 rad (limits that exclude zero), the elevator at δe = −0.01 rad below an upper
/// limit of −0.001 rad, the rest starting at zero. The starting guesses
/// differ only in α (0.05, 0.2, 0, 0.45, 0.7, −0.1 rad); the best is α = 0, where
/// the ẇ residual is −g C_Lα α/C_W smaller than at any other by ≥ 0.8 g. There, by hand with
/// the linear derivatives (stability axes = body axes at α = 0, no rates):
///   v̇ = q̄S C_yδr δr/m,  ẇ = g (1 − (C_L,Ref + C_Lδe δe)/C_W)  (Z = −L),
///   [I_xx −I_xz; −I_xz I_zz] (ṗ, ṙ) = q̄Sb (C_ℓδa δa + C_ℓδr δr, C_nδa δa + C_nδr δr).
#[test]
fn a_failed_trim_reports_its_best_start_s_residuals_in_their_units_and_its_limits() {
    let (ac, mut m) = twin_engine();
    let (da, dr) = (-0.03, 0.02);
    m.controls[2].max = Some(da);
    m.controls[2].default = da;
    m.controls[3].min = Some(dr);
    m.controls[3].default = dr;
    // The elevator below a negative upper limit, not at it.
    let de = -0.01;
    m.controls[1].max = Some(-0.001);
    m.controls[1].default = de;
    let r = &ac.reference;
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.overrides
        .extend([(Variable::Pitch, Some(0.0)), (Variable::Airspeed, None)]);
    spec.solver.max_iterations = 0;
    let Err(TrimError::NotConverged(f)) = trim::trim(&m, &spec) else {
        panic!("a trim with no iterations fails")
    };
    assert_eq!(f.iterations, 0);
    let d = &ac.derivatives;
    let b = &m.body;
    let g = b.gravity_m_s2;
    let qs = r.dynamic_pressure_pa() * ac.geometry.wing_area_m2;
    let qsb = qs * ac.geometry.span_m;
    let cw = b.mass_kg * g / qs;
    let roll = qsb * (d.c_roll_dl * da + d.c_roll_dn * dr);
    let yaw = qsb * (d.cn_dl * da + d.cn_dn * dr);
    let det = b.ixx_kg_m2 * b.izz_kg_m2 - b.ixz_kg_m2 * b.ixz_kg_m2;
    let expected = [
        (
            "v_dot",
            "m/s^2",
            qs * (d.cy_dl * da + d.cy_dn * dr) / b.mass_kg,
        ),
        ("w_dot", "m/s^2", g * (1.0 - (r.cl + d.cl_dm * de) / cw)),
        (
            "p_dot",
            "rad/s^2",
            (b.izz_kg_m2 * roll + b.ixz_kg_m2 * yaw) / det,
        ),
        (
            "r_dot",
            "rad/s^2",
            (b.ixz_kg_m2 * roll + b.ixx_kg_m2 * yaw) / det,
        ),
    ];
    let names: Vec<&str> = f.residuals.iter().map(|x| x.equation.as_str()).collect();
    assert_eq!(
        names,
        [
            "u_dot",
            "v_dot",
            "w_dot",
            "p_dot",
            "q_dot",
            "r_dot",
            "flight_path"
        ]
    );
    for (name, unit, value) in expected {
        let res = f.residuals.iter().find(|x| x.equation == name).unwrap();
        assert_eq!(res.unit, unit, "{name}");
        assert!(value.abs() > 1e-3, "{name}: {value}");
        assert!(
            (res.value - value).abs() < 1e-9 * value.abs(),
            "{name}: {} vs {value}",
            res.value
        );
    }
    assert_eq!(
        f.saturated,
        ["aileron at its upper limit", "rudder at its lower limit"]
    );
}

/// The side-force residual of a balanced turn is Y/W = C_Y q̄S/W, dimensionless. Problem 2's
/// turn (φ = −30°) that cannot start, the rudder starting at 0.02 rad: at every starting
/// guess (β = 0, the turn's rates, any α) the twin-engine's C_Y is C_yδr δr (its C_yp, C_yr
/// and C_yδa are zero), so the residual is C_yδr δr/C_W.
#[test]
fn a_failed_turn_reports_its_side_force_over_the_weight() {
    let (ac, mut m) = twin_engine();
    let dr = 0.02;
    m.controls[3].default = dr;
    let r = &ac.reference;
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.bank_rad = Some((-30f64).to_radians());
    spec.solver.max_iterations = 0;
    let Err(TrimError::NotConverged(f)) = trim::trim(&m, &spec) else {
        panic!("a trim with no iterations fails")
    };
    let d = &ac.derivatives;
    assert_eq!(d.cy_p, 0.0);
    assert_eq!(d.cy_r, 0.0);
    assert_eq!(d.cy_dl, 0.0);
    let qs = r.dynamic_pressure_pa() * ac.geometry.wing_area_m2;
    let cw = m.body.mass_kg * m.body.gravity_m_s2 / qs;
    let by_hand = d.cy_dn * dr / cw;
    let res = f.residuals.last().unwrap();
    assert_eq!(
        (res.equation.as_str(), res.unit.as_str()),
        ("side_force", "1")
    );
    assert!(
        (res.value - by_hand).abs() < 1e-9 * by_hand.abs(),
        "{} vs {by_hand}",
        res.value
    );
}

/// Too many free variables is refused with the hint to fix some: level flight at a free
/// airspeed has 8 unknowns (V, α, θ, β and the four controls) for 7 equations (six
/// accelerations and the flight path).
#[test]
fn too_many_free_variables_are_refused_with_the_hint_to_fix_some() {
    let m = f16();
    let mut spec = TrimSpec::level(502.0 * FOOT, 0.0);
    spec.overrides.push((Variable::Airspeed, None));
    match trim::trim(&m, &spec) {
        Err(TrimError::Count {
            free,
            equations,
            hint,
            ..
        }) => {
            assert_eq!((free, equations), (8, 7));
            assert!(hint.starts_with("too many free variables"), "{hint}");
        }
        other => panic!("expected a count error, got {other:?}"),
    }
}

/// Every starting guess of a climb lies on its flight path: θ = α₀ + γ with β = φ = 0
/// gives ḣ = V sin(θ − α) = V sin γ, so the flight-path residual ḣ/V − sin γ of a trim that
/// cannot start is zero to round-off whichever guess is best (the twin-engine airplane at
/// γ = 3°).
#[test]
fn every_starting_guess_of_a_climb_is_on_its_flight_path() {
    let (ac, m) = twin_engine();
    let r = &ac.reference;
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.gamma_rad = Some(3f64.to_radians());
    spec.solver.max_iterations = 0;
    let Err(TrimError::NotConverged(f)) = trim::trim(&m, &spec) else {
        panic!("a trim with no iterations fails")
    };
    let res = f
        .residuals
        .iter()
        .find(|x| x.equation == "flight_path")
        .unwrap();
    assert!(res.value.abs() < 1e-12, "{}", res.value);
}

/// A push-over to n = −1 starts from the negative angle of attack of the guesses
/// (α₀ = −0.1 rad): the twin-engine airplane's trim needs α = (n C_W − C_L,Ref)/C_Lα =
/// −0.123 rad, and at a trim that cannot start the best guess is the nearest, −0.1 (its
/// scaled residuals about 0.8 against at least 2.8 at α₀ = 0, the next). There, with
/// C_Lq = C_Dq = C_Lα̇ = 0, δe = 0, β = 0, θ₀ = α₀ and the pull-up rate's starting guess
/// q₀ = g (n − 1)/V (m V q = (n − 1) W at the bottom of a loop): L/W − n =
/// (C_L,Ref + C_Lα α₀)/C_W + 1, and ẇ = q₀ V cos α₀ + q̄S (−C_D sin α₀ − C_L cos α₀)/m +
/// g cos θ₀ (the body z force equation with p = 0, the thrust on the body x axis).
#[test]
fn a_push_over_starts_from_the_negative_angle_of_attack() {
    let (ac, m) = twin_engine();
    let r = &ac.reference;
    let d = &ac.derivatives;
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.maneuver = Maneuver::PullUp;
    spec.load_factor = Some(-1.0);
    spec.solver.max_iterations = 0;
    let Err(TrimError::NotConverged(f)) = trim::trim(&m, &spec) else {
        panic!("a trim with no iterations fails")
    };
    let qs = r.dynamic_pressure_pa() * ac.geometry.wing_area_m2;
    let cw = m.body.mass_kg * m.body.gravity_m_s2 / qs;
    assert_eq!((d.cl_q, d.cl_alpha_dot), (0.0, 0.0));
    let trim_alpha = (-cw - r.cl) / d.cl_alpha;
    assert!((trim_alpha + 0.123).abs() < 1e-3, "{trim_alpha}");
    let by_hand = (r.cl + d.cl_alpha * -0.1) / cw + 1.0;
    let res = f
        .residuals
        .iter()
        .find(|x| x.equation == "load_factor")
        .unwrap();
    assert!(
        (res.value - by_hand).abs() < 1e-9 * by_hand.abs(),
        "{} vs {by_hand}",
        res.value
    );
    assert_eq!((d.cd_q, ac.geometry.thrust_angle_rad), (0.0, 0.0));
    let (a0, n, v, g) = (-0.1f64, -1.0, r.airspeed_m_s, m.body.gravity_m_s2);
    let (cl, cd) = (r.cl + d.cl_alpha * a0, r.cd + d.cd_alpha * a0);
    let q0 = g * (n - 1.0) / v;
    let w_dot =
        q0 * v * a0.cos() + qs * (-cd * a0.sin() - cl * a0.cos()) / m.body.mass_kg + g * a0.cos();
    let res = f.residuals.iter().find(|x| x.equation == "w_dot").unwrap();
    assert!(
        (res.value - w_dot).abs() < 1e-9 * w_dot.abs(),
        "{} vs {w_dot}",
        res.value
    );
}

/// A trim started from its own solution is converged before the first Newton step (0
/// iterations), and one started elsewhere takes at least one: convergence is tested at the
/// top of every iteration, not only once the damping stalls.
#[test]
fn a_trim_started_at_its_solution_takes_no_iteration() {
    let model = f16();
    let spec = TrimSpec::level(502.0 * FOOT, 10_000.0 * FOOT);
    // The sweep starts each condition from the previous solution (continuation).
    let next = TrimSpec::level(510.0 * FOOT, 10_000.0 * FOOT);
    let out = trim::sweep(&model, &[spec.clone(), spec, next]);
    let [t, again, moved] = [0, 1, 2].map(|i| out[i].as_ref().unwrap());
    assert!(t.iterations >= 1, "{}", t.iterations);
    assert_eq!(again.iterations, 0);
    // The same trim, to the last bits of the round trip through the free variables.
    assert!(
        (again.alpha_rad - t.alpha_rad).abs() < 1e-15,
        "{}",
        again.alpha_rad
    );
    for (a, b) in again.controls.iter().zip(&t.controls) {
        assert!((a - b).abs() < 1e-14 * (1.0 + b.abs()), "{a} vs {b}");
    }
    // A neighbouring condition from it: a few Newton steps.
    assert!((1..=10).contains(&moved.iterations), "{}", moved.iterations);
}
