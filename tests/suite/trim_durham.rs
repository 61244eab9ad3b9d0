//! Durham's derivative models used as global nonlinear models: the numerical linearization
//! reproduces the analytic linear model (eqs. 8.11–8.12), and trims reproduce Durham ch. 7
//! problems 2, 3(a), 3(b) and 6, each against a derivation by hand written out below.

use crate::common::repo_path;
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use phugoid::aircraft::{self, DerivativeAircraft, Model};
use phugoid::dynamics::{self, NonlinearModel};
use phugoid::trim::{self, Maneuver, TrimSpec, Variable};
use phugoid::units::G0;

fn load(path: &str) -> (DerivativeAircraft, NonlinearModel) {
    let ac = aircraft::load(&repo_path(path)).expect("loads");
    let Model::Derivatives(d) = ac.model else {
        panic!("derivative model")
    };
    (*d, ac.nonlinear.expect("nonlinear"))
}

/// Reference state of a derivative model: u = V, θ = γ, at the reference altitude.
fn reference_state(ac: &DerivativeAircraft, m: &NonlinearModel) -> (Vec<f64>, Vec<f64>) {
    let r = &ac.reference;
    let mut x = vec![0.0; m.n_states()];
    x[dynamics::U] = r.airspeed_m_s;
    x[dynamics::THETA] = r.gamma_rad;
    x[dynamics::ALT] = r.altitude_m;
    let u = m.controls.iter().map(|c| c.default).collect();
    (x, u)
}

#[track_caller]
fn assert_matrix_close(
    what: &str,
    ours: &nalgebra::DMatrix<f64>,
    analytic: &nalgebra::DMatrix<f64>,
) {
    assert_eq!(ours.shape(), analytic.shape(), "{what}");
    for i in 0..ours.nrows() {
        let scale = analytic.row(i).iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for j in 0..ours.ncols() {
            let (a, b) = (ours[(i, j)], analytic[(i, j)]);
            assert!(
                (a - b).abs() <= 1e-6 * b.abs().max(1e-6 * scale),
                "{what}[{i}][{j}]: numerical {a:.9e}, analytic {b:.9e}"
            );
        }
    }
}

/// Acceptance: at the A-4 reference the numerical linearization equals the analytic
/// matrices of eqs. 8.11–8.12 (α̇ added-mass terms included) to 1e-6 relative.
#[test]
fn a4_numerical_linearization_equals_analytic() {
    for file in ["aircraft/a4-skyhawk.toml", "aircraft/twin-engine.toml"] {
        let (mut ac, _) = load(file);
        // Durham's equations linearize about a steady state; the printed C_L = 0.28 is 1.8 %
        // below C_W = 0.2852 (twin-engine: 0.40 vs 0.3998), so at the printed reference the
        // nonlinear model accelerates (α̇ ≠ 0 adds C_Lα̇ α̇ terms, 6e-4 relative in X_w).
        // Make the reference exactly steady, C_L,Ref = C_W, for both computations.
        let r = &ac.reference;
        ac.reference.cl =
            ac.mass.mass_kg * G0 / (r.dynamic_pressure_pa() * ac.geometry.wing_area_m2);
        let m = aircraft::from_derivatives(&ac).expect("model");
        let analytic = phugoid::linear::linearize(&ac).expect("analytic");
        let (x, u) = reference_state(&ac, &m);
        let lin = trim::linearize::linearize(&m, &x, &u).expect("numerical");
        assert!(lin.accuracy < 1e-7, "{file}: accuracy {}", lin.accuracy);
        let ours = trim::linearize::blocks(&m, &lin.full);
        assert_matrix_close("long A", &ours.longitudinal.a, &analytic.longitudinal.a);
        assert_matrix_close("lat A", &ours.lateral.a, &analytic.lateral.a);
        assert_matrix_close("lat B", &ours.lateral.b, &analytic.lateral.b);
        // The twin-engine file has no throttle data: our extra input is a thrust increment.
        let nb = analytic.longitudinal.b.ncols();
        let ours_b = ours
            .longitudinal
            .b
            .columns(ours.longitudinal.b.ncols() - nb, nb)
            .into_owned();
        assert_matrix_close("long B", &ours_b, &analytic.longitudinal.b);
        assert_eq!(
            ours.longitudinal.states[1].name,
            analytic.longitudinal.states[1].name
        );
    }
}

/// Problem 2: twin-engine, steady level balanced turn at φ = −30°, Mach 0.8, 40,000 ft;
/// α and δe with the linear C_L and C_m (reference α = q = 0).
///
/// By hand (Durham's assumptions): in a level balanced turn tan φ = ΩV/g (eq. 7.30) and
/// n = sec φ (eq. 7.32); the pitch rate is q = Ω sin φ cos θ ≈ (g/V) sin²φ/cos φ, and
/// q̂ = qc̄/2V. Then C_L,Ref + C_Lα α + C_Lδe δe = n C_W and C_mα α + C_mq q̂ + C_mδe δe = 0,
/// two linear equations for α and δe. "Ignore thrust effects" drops the thrust component
/// T sin α ≈ C_D α q̄S that also carries weight: a second hand step puts it back,
/// C_L = n C_W − (C_D,Ref + C_Dα α) α with α from the first step. The trim must agree with
/// the second step to 1e-3 (θ = α cos φ, cos θ and Y = 0 kinematics are exact in the
/// trim), and with Durham's first step to the size of the thrust term (about 1 %).
#[test]
fn problem_2_turn_at_minus_30_deg_bank() {
    let (ac, m) = load("aircraft/twin-engine.toml");
    let r = &ac.reference;
    let d = &ac.derivatives;
    let phi = (-30f64).to_radians();
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.bank_rad = Some(phi);
    let t = trim::trim(&m, &spec).expect("trims");
    let v = r.airspeed_m_s;
    let cw = ac.mass.mass_kg * G0 / (r.dynamic_pressure_pa() * ac.geometry.wing_area_m2);
    let n = 1.0 / phi.cos();
    let q_hat = G0 / v * phi.sin().powi(2) / phi.cos() * ac.geometry.chord_m / (2.0 * v);
    let lhs = Matrix2::new(d.cl_alpha, d.cl_dm, d.cm_alpha, d.cm_dm);
    let durham = lhs
        .lu()
        .solve(&Vector2::new(n * cw - r.cl, -d.cm_q * q_hat))
        .expect("solvable");
    let ct_sin_alpha = (r.cd + d.cd_alpha * durham[0]) * durham[0];
    let hand = lhs
        .lu()
        .solve(&Vector2::new(n * cw - ct_sin_alpha - r.cl, -d.cm_q * q_hat))
        .expect("solvable");
    let (alpha, de) = (t.alpha_rad, t.controls[1]);
    println!(
        "problem 2: alpha {:.5} deg (hand {:.5}, Durham's approximation {:.5}), \
         de {:.5} deg (hand {:.5}, {:.5}), n = L/W {:.5}",
        alpha.to_degrees(),
        hand[0].to_degrees(),
        durham[0].to_degrees(),
        de.to_degrees(),
        hand[1].to_degrees(),
        durham[1].to_degrees(),
        t.load_factor
    );
    assert!(
        (alpha - hand[0]).abs() < 1e-3 * hand[0].abs(),
        "alpha {alpha} vs {}",
        hand[0]
    );
    assert!(
        (de - hand[1]).abs() < 1e-3 * hand[1].abs(),
        "de {de} vs {}",
        hand[1]
    );
    assert!((alpha - durham[0]).abs() < 0.015 * durham[0].abs());
    assert!((de - durham[1]).abs() < 0.015 * durham[1].abs());
    assert!((t.bank_rad - phi).abs() < 1e-15);
    // Balanced: zero side force; tan φ = ΩV/g to O(α²).
    assert!(t.evaluation.coefficients.cy.abs() < 1e-10);
    assert!((t.turn_rate_rad_s * v / G0 - phi.tan()).abs() < 1e-4);
}

/// Lateral-directional derivatives of the twin-engine airplane (stability axes).
struct Lat {
    cy_beta: f64,
    cy_dr: f64,
    cl_beta: f64,
    cl_da: f64,
    cl_dr: f64,
    cn_beta: f64,
    cn_da: f64,
    cn_dr: f64,
    cl_r: f64,
    cn_r: f64,
    cl_p: f64,
    cn_p: f64,
}

fn lat(ac: &DerivativeAircraft) -> Lat {
    let d = &ac.derivatives;
    Lat {
        cy_beta: d.cy_beta,
        cy_dr: d.cy_dn,
        cl_beta: d.c_roll_beta,
        cl_da: d.c_roll_dl,
        cl_dr: d.c_roll_dn,
        cn_beta: d.cn_beta,
        cn_da: d.cn_dl,
        cn_dr: d.cn_dn,
        cl_r: d.c_roll_r,
        cn_r: d.cn_r,
        cl_p: d.c_roll_p,
        cn_p: d.cn_p,
    }
}

/// Problem 3(a): steady-heading sideslip with θ = 0 and β = 10° given: φ, δa, δr.
///
/// By hand (p = r = 0 in straight flight): C_ℓβ β + C_ℓδa δa + C_ℓδr δr = 0 and
/// C_nβ β + C_nδa δa + C_nδr δr = 0 give δa, δr; the side-force equation
/// C_Y q̄S + W sin φ cos θ = 0 (7.2b with v̇ = 0) gives sin φ = −(C_yβ β + C_yδr δr)/C_W.
/// These are the exact equations of the model, so the trim must agree to round-off.
#[test]
fn problem_3a_sideslip_at_beta_10_deg() {
    let (ac, m) = load("aircraft/twin-engine.toml");
    let r = &ac.reference;
    let c = lat(&ac);
    let beta = 10f64.to_radians();
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.beta_rad = Some(beta);
    spec.gamma_rad = None; // θ is given instead
    spec.overrides.push((Variable::Pitch, Some(0.0)));
    let t = trim::trim(&m, &spec).expect("trims");
    let lhs = Matrix2::new(c.cl_da, c.cl_dr, c.cn_da, c.cn_dr);
    let hand = lhs
        .lu()
        .solve(&Vector2::new(-c.cl_beta * beta, -c.cn_beta * beta))
        .expect("solvable");
    let cw = ac.mass.mass_kg * G0 / (r.dynamic_pressure_pa() * ac.geometry.wing_area_m2);
    let phi = (-(c.cy_beta * beta + c.cy_dr * hand[1]) / cw).asin();
    let (da, dr) = (t.controls[2], t.controls[3]);
    println!(
        "problem 3a: phi {:.4} deg (hand {:.4}), da {:.4} deg (hand {:.4}), dr {:.4} deg (hand {:.4})",
        t.bank_rad.to_degrees(),
        phi.to_degrees(),
        da.to_degrees(),
        hand[0].to_degrees(),
        dr.to_degrees(),
        hand[1].to_degrees()
    );
    assert!((da - hand[0]).abs() < 1e-9 && (dr - hand[1]).abs() < 1e-9);
    assert!((t.bank_rad - phi).abs() < 1e-9);
    assert!(t.pitch_rad.abs() < 1e-15 && (t.beta_rad - beta).abs() < 1e-12);
}

/// Problem 3(b): θ = 10° and δr = δr,max = 20° given: φ, β, δa.
///
/// By hand: C_ℓβ β + C_ℓδa δa = −C_ℓδr δr, C_nβ β + C_nδa δa = −C_nδr δr give β and δa;
/// sin φ = −(C_yβ β + C_yδr δr)/(C_W cos θ).
#[test]
fn problem_3b_sideslip_at_full_rudder() {
    let (ac, m) = load("aircraft/twin-engine.toml");
    let r = &ac.reference;
    let c = lat(&ac);
    let theta = 10f64.to_radians();
    let dr = 20f64.to_radians();
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.fixed_controls.push((3, dr));
    spec.gamma_rad = None;
    spec.overrides.push((Variable::Pitch, Some(theta)));
    let t = trim::trim(&m, &spec).expect("trims");
    let lhs = Matrix2::new(c.cl_beta, c.cl_da, c.cn_beta, c.cn_da);
    let hand = lhs
        .lu()
        .solve(&Vector2::new(-c.cl_dr * dr, -c.cn_dr * dr))
        .expect("solvable");
    let cw = ac.mass.mass_kg * G0 / (r.dynamic_pressure_pa() * ac.geometry.wing_area_m2);
    let phi = (-(c.cy_beta * hand[0] + c.cy_dr * dr) / (cw * theta.cos())).asin();
    println!(
        "problem 3b: phi {:.4} deg (hand {:.4}), beta {:.4} deg (hand {:.4}), da {:.4} deg (hand {:.4})",
        t.bank_rad.to_degrees(),
        phi.to_degrees(),
        t.beta_rad.to_degrees(),
        hand[0].to_degrees(),
        t.controls[2].to_degrees(),
        hand[1].to_degrees()
    );
    assert!((t.beta_rad - hand[0]).abs() < 1e-9 && (t.controls[2] - hand[1]).abs() < 1e-9);
    assert!((t.bank_rad - phi).abs() < 1e-9);
    assert!((t.controls[3] - dr).abs() < 1e-15);
}

/// Problem 6: steady level flight, wings level (φ = 0), β = −15°: a skidding turn.
///
/// By hand: with φ = 0 the turn rate Ω gives p = −Ω sin θ, r = Ω cos θ (eq. 7.4 inverted),
/// and v̇ = 0 (eq. 7.2b with v = V sin β, u = V cos α cos β, w = V sin α cos β) reads
/// C_Y q̄S/m + p w − r u = 0. With p̂ = pb/2V, r̂ = rb/2V the three lateral equations are
/// linear in (Ω, δa, δr):
///   C_yβ β + C_yδr δr − (2m/(ρSb))(r̂ u − p̂ w)/V·(2V/b)… written out in the code below,
///   C_ℓβ β + C_ℓp p̂ + C_ℓr r̂ + C_ℓδa δa + C_ℓδr δr = 0 (the I_xz terms vanish: p q = q r = 0
///   with q = 0 at φ = 0), and likewise C_n. θ and α come from the longitudinal trim.
#[test]
fn problem_6_skidding_turn_at_beta_minus_15_deg() {
    let (ac, m) = load("aircraft/twin-engine.toml");
    let r = &ac.reference;
    let c = lat(&ac);
    let beta = (-15f64).to_radians();
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.beta_rad = Some(beta);
    spec.overrides.push((Variable::Bank, Some(0.0)));
    spec.overrides.push((Variable::TurnRate, None));
    let t = trim::trim(&m, &spec).expect("trims");
    assert_eq!(spec.maneuver, Maneuver::Steady);
    let v = r.airspeed_m_s;
    let (b, s) = (ac.geometry.span_m, ac.geometry.wing_area_m2);
    let qs = r.dynamic_pressure_pa() * s;
    let mass = ac.mass.mass_kg;
    let (theta, alpha) = (t.pitch_rad, t.alpha_rad);
    let u = v * alpha.cos() * beta.cos();
    let w = v * alpha.sin() * beta.cos();
    // Per unit Ω: p = −sin θ, r = cos θ; p̂ = p b/2V, r̂ = r b/2V.
    let (ph, rh) = (-theta.sin() * b / (2.0 * v), theta.cos() * b / (2.0 * v));
    // Side force: qS (C_yβ β + C_yδr δr) + m (p w − r u) Ω = 0 (C_yp = C_yr = 0 here).
    let lhs = Matrix3::new(
        mass * (-theta.sin() * w - theta.cos() * u),
        0.0,
        qs * c.cy_dr,
        c.cl_p * ph + c.cl_r * rh,
        c.cl_da,
        c.cl_dr,
        c.cn_p * ph + c.cn_r * rh,
        c.cn_da,
        c.cn_dr,
    );
    let rhs = Vector3::new(-qs * c.cy_beta * beta, -c.cl_beta * beta, -c.cn_beta * beta);
    let hand = lhs.lu().solve(&rhs).expect("solvable");
    println!(
        "problem 6: turn rate {:.5} deg/s (hand {:.5}), da {:.4} deg (hand {:.4}), dr {:.4} deg (hand {:.4})",
        t.turn_rate_rad_s.to_degrees(),
        hand[0].to_degrees(),
        t.controls[2].to_degrees(),
        hand[1].to_degrees(),
        t.controls[3].to_degrees(),
        hand[2].to_degrees()
    );
    assert!((t.turn_rate_rad_s - hand[0]).abs() < 1e-9 * (1.0 + hand[0].abs()));
    assert!((t.controls[2] - hand[1]).abs() < 1e-9 && (t.controls[3] - hand[2]).abs() < 1e-9);
    assert!(t.bank_rad.abs() < 1e-15 && t.gamma_rad.abs() < 1e-10);
}

/// The twin-engine airplane with its thrust split between two engines at y = ±15 ft
/// (illustrative: the book gives no engine position), the right one failed.
fn twin_engine_out() -> (DerivativeAircraft, NonlinearModel, f64) {
    use phugoid::propulsion::ThrustModel;
    let (ac, mut m) = load("aircraft/twin-engine.toml");
    let y = 15.0 * phugoid::units::FOOT;
    let mut left = m.engines[0].clone();
    if let ThrustModel::Coefficient { ct_ref, ct_v, .. } = &mut left.thrust {
        // Each engine half the reference thrust; both share the thrust-increment control,
        // which the trim frees so the working engine delivers the whole thrust.
        *ct_ref *= 0.5;
        *ct_v *= 0.5;
    }
    left.name = "left".into();
    left.position_m = [0.0, -y, 0.0];
    let mut right = left.clone();
    right.name = "right".into();
    right.position_m = [0.0, y, 0.0];
    right.operating = false;
    m.engines = vec![left, right];
    (ac, m, y)
}

/// Problem 4: right engine out, steady straight symmetric flight (β = 0, p = r = 0) with θ
/// given (here from the longitudinal trim): the left engine's thrust T gives N_T = y T
/// (nose right, toward the dead engine). By hand, with linear aerodynamics:
///   C_ℓδa δa + C_ℓδr δr = 0,  C_nδa δa + C_nδr δr = −N_T/(q̄Sb)   → δa, δr;
///   side force C_yδr δr q̄S + W sin φ cos θ = 0                   → φ.
/// Possible, as Durham's problem asks: the rudder cancels N_T, the aileron the rudder's
/// rolling moment, and a bank toward the live engine balances the rudder's side force.
#[test]
fn problem_4_engine_out_straight_symmetric_flight() {
    let (ac, m, y) = twin_engine_out();
    let r = &ac.reference;
    let c = lat(&ac);
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.bank_limit_rad = Some(std::f64::consts::FRAC_PI_2); // no practical limit
    let t = trim::trim(&m, &spec).expect("trims");
    assert!(t.beta_rad.abs() < 1e-15);
    let qs = r.dynamic_pressure_pa() * ac.geometry.wing_area_m2;
    let qsb = qs * ac.geometry.span_m;
    let n_t = y * t.thrust_n;
    let hand = Matrix2::new(c.cl_da, c.cl_dr, c.cn_da, c.cn_dr)
        .lu()
        .solve(&Vector2::new(0.0, -n_t / qsb))
        .expect("solvable");
    let w = ac.mass.mass_kg * G0;
    let phi = (-c.cy_dr * hand[1] * qs / (w * t.pitch_rad.cos())).asin();
    println!(
        "problem 4: N_T {:.0} N m, da {:.4} deg (hand {:.4}), dr {:.4} deg (hand {:.4}), phi {:.4} deg (hand {:.4})",
        n_t,
        t.controls[2].to_degrees(),
        hand[0].to_degrees(),
        t.controls[3].to_degrees(),
        hand[1].to_degrees(),
        t.bank_rad.to_degrees(),
        phi.to_degrees()
    );
    assert!((t.controls[2] - hand[0]).abs() < 1e-9 && (t.controls[3] - hand[1]).abs() < 1e-9);
    assert!((t.bank_rad - phi).abs() < 1e-9);
    // The bank is toward the live (left) engine, and more than the FAR 5° (problem 5).
    assert!(t.bank_rad < -5f64.to_radians(), "{}", t.bank_rad);
}

/// Problem 5: the same with the bank limited to |φ| ≤ 5° (FAR): the zero-sideslip trim
/// needs more, so φ is held at the limit and β is free — the least |β| compatible with the
/// limit. By hand: with φ = ±5°, the three lateral equations are linear in (β, δa, δr):
///   [C_ℓβ C_ℓδa C_ℓδr; C_nβ C_nδa C_nδr; C_yβ 0 C_yδr] (β, δa, δr) =
///   (0, −N_T/(q̄Sb), −W sin φ cos θ/(q̄S)).
#[test]
fn problem_5_engine_out_with_bank_limit() {
    let (ac, m, y) = twin_engine_out();
    let r = &ac.reference;
    let c = lat(&ac);
    let limit = 5f64.to_radians();
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.bank_limit_rad = Some(limit);
    let t = trim::trim(&m, &spec).expect("trims");
    assert!((t.bank_rad.abs() - limit).abs() < 1e-15, "{}", t.bank_rad);
    assert!(!t.notes.is_empty());
    let qs = r.dynamic_pressure_pa() * ac.geometry.wing_area_m2;
    let qsb = qs * ac.geometry.span_m;
    let n_t = y * t.thrust_n;
    let w = ac.mass.mass_kg * G0;
    let lhs = Matrix3::new(
        c.cl_beta, c.cl_da, c.cl_dr, c.cn_beta, c.cn_da, c.cn_dr, c.cy_beta, 0.0, c.cy_dr,
    );
    let rhs = Vector3::new(
        0.0,
        -n_t / qsb,
        -w * t.bank_rad.sin() * t.pitch_rad.cos() / qs,
    );
    let hand = lhs.lu().solve(&rhs).expect("solvable");
    println!(
        "problem 5: phi {:.2} deg, beta {:.4} deg (hand {:.4}), da {:.4} (hand {:.4}), dr {:.4} (hand {:.4})",
        t.bank_rad.to_degrees(),
        t.beta_rad.to_degrees(),
        hand[0].to_degrees(),
        t.controls[2].to_degrees(),
        hand[1].to_degrees(),
        t.controls[3].to_degrees(),
        hand[2].to_degrees()
    );
    assert!((t.beta_rad - hand[0]).abs() < 1e-9);
    assert!((t.controls[2] - hand[1]).abs() < 1e-9 && (t.controls[3] - hand[2]).abs() < 1e-9);
}

/// Problem 5's note: the bank held at the limit and the bank the zero-sideslip trim needs —
/// problem 4's φ, by hand as there: sin φ = −C_yδr δr q̄S/(W cos θ) with δr from the ℓ and n
/// equations.
#[test]
fn problem_5_notes_the_bank_the_zero_sideslip_trim_needs() {
    let (ac, m, y) = twin_engine_out();
    let r = &ac.reference;
    let c = lat(&ac);
    let mut spec = TrimSpec::level(r.airspeed_m_s, r.altitude_m);
    spec.bank_limit_rad = Some(std::f64::consts::FRAC_PI_2);
    let zero_beta = trim::trim(&m, &spec).expect("trims");
    let qs = r.dynamic_pressure_pa() * ac.geometry.wing_area_m2;
    let qsb = qs * ac.geometry.span_m;
    let dr = Matrix2::new(c.cl_da, c.cl_dr, c.cn_da, c.cn_dr)
        .lu()
        .solve(&Vector2::new(0.0, -y * zero_beta.thrust_n / qsb))
        .expect("solvable")[1];
    let w = ac.mass.mass_kg * G0;
    let needed = (-c.cy_dr * dr * qs / (w * zero_beta.pitch_rad.cos())).asin();
    let limit = 5f64.to_radians();
    spec.bank_limit_rad = Some(limit);
    let t = trim::trim(&m, &spec).expect("trims");
    let [
        trim::TrimNote::BankLimited {
            limit_rad,
            needed_rad,
        },
    ] = t.notes[..]
    else {
        panic!("one bank-limit note: {:?}", t.notes)
    };
    assert_eq!(limit_rad, limit);
    assert!(
        (needed_rad - needed).abs() < 1e-9,
        "{needed_rad} vs {needed}"
    );
    assert!(needed < -limit, "{needed}");
    assert_eq!(
        t.notes[0].to_string(),
        format!(
            "(bank held at its limit 5.00 deg: the zero-sideslip trim needs {:.2} deg)",
            needed.to_degrees()
        )
    );
    // Within the limit there is no note.
    spec.bank_limit_rad = Some(1.01 * needed.abs());
    assert_eq!(trim::trim(&m, &spec).expect("trims").notes, vec![]);
}

/// Without a bank limit, an asymmetric airplane (engine out) trims wings level with the
/// sideslip free (Durham ch. 7 problem 4's alternative to the banked zero-sideslip trim):
/// problem 5's equations with φ = 0, i.e. the side-force row's right side zero:
///   [C_ℓβ C_ℓδa C_ℓδr; C_nβ C_nδa C_nδr; C_yβ 0 C_yδr] (β, δa, δr) = (0, −N_T/(q̄Sb), 0).
#[test]
fn engine_out_without_a_bank_limit_flies_wings_level_with_sideslip() {
    let (ac, m, y) = twin_engine_out();
    let r = &ac.reference;
    let c = lat(&ac);
    let t = trim::trim(&m, &TrimSpec::level(r.airspeed_m_s, r.altitude_m)).expect("trims");
    assert_eq!(t.bank_rad, 0.0);
    assert!(t.notes.is_empty());
    let qs = r.dynamic_pressure_pa() * ac.geometry.wing_area_m2;
    let qsb = qs * ac.geometry.span_m;
    let lhs = Matrix3::new(
        c.cl_beta, c.cl_da, c.cl_dr, c.cn_beta, c.cn_da, c.cn_dr, c.cy_beta, 0.0, c.cy_dr,
    );
    let hand = lhs
        .lu()
        .solve(&Vector3::new(0.0, -y * t.thrust_n / qsb, 0.0))
        .expect("solvable");
    println!(
        "engine out, wings level: beta {:.4} deg (hand {:.4}), da {:.4} (hand {:.4}), dr {:.4} (hand {:.4})",
        t.beta_rad.to_degrees(),
        hand[0].to_degrees(),
        t.controls[2].to_degrees(),
        hand[1].to_degrees(),
        t.controls[3].to_degrees(),
        hand[2].to_degrees()
    );
    assert!(hand[0].abs() > 1e-3, "{}", hand[0]);
    assert!((t.beta_rad - hand[0]).abs() < 1e-9);
    assert!((t.controls[2] - hand[1]).abs() < 1e-9 && (t.controls[3] - hand[2]).abs() < 1e-9);
}
