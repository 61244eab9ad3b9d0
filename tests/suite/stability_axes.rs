//! Trimmed models in stability axes (`--axes stability` with `--trim`): the body-axis
//! linearization of the nonlinear model turned through the trim's α₀.
//!
//! * the transform is the inverse of the derivative model's stability → body path: the A-4
//!   at α₀ = 5°, γ₀ = 3° linearized in body axes and turned back is the stability-axis model;
//! * at a 5° climb of the NONLINEAR F-16, the entries fixed by the stability-axis equations'
//!   kinematics and gravity (Durham eqs. 8.11–8.12 with θ₀ = γ₀) hold: ∂V̇/∂θ = −g cos γ₀
//!   (−g cos θ₀ in body axes), ∂α̇/∂θ = −g sin γ₀/V, θ̇ = q, ∂β̇/∂φ = g cos γ₀/V and
//!   φ̇ = p + r tan γ₀ — and the eigenvalues are those of the body-axis model;
//! * through the CLI: the note and the JSON name the axes, a banked trim is refused.

use crate::common::{repo_path, run};
use crate::derived_outputs::f16_climb;
use phugoid::aircraft::{self, Axes, Model};
use phugoid::flight_condition::{ModelOptions, prepare_models, prepare_trimmed};
use phugoid::linear::body_to_stability_axes;
use phugoid::state_space::StateSpace;
use phugoid::units::{Dimension, UnitSystem};

fn assert_same(a: &StateSpace, b: &StateSpace, tol: f64) {
    assert_eq!(a.states, b.states);
    for (x, y) in [(&a.a, &b.a), (&a.b, &b.b)] {
        let scale = y.amax().max(1.0);
        let diff = (x - y).amax();
        assert!(diff <= tol * scale, "{}: {diff:e}\n{x}\n{y}", a.name);
    }
}

/// `x` within 1e-6 of `want` (relative; absolute below 1e-3).
fn close(x: f64, want: f64, what: &str) {
    assert!(
        (x - want).abs() <= 1e-6 * want.abs().max(1e-3),
        "{what}: {x} vs {want}"
    );
}

/// The eigenvalues of `a` and `b`, sorted, within `tol` (relative; absolute below 1).
fn assert_same_eigenvalues(a: &StateSpace, b: &StateSpace, tol: f64) {
    let sorted = |m: &StateSpace| {
        let mut e = phugoid::eigen::eigenvalues(&m.a).unwrap();
        e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        e
    };
    for (x, y) in sorted(a).iter().zip(&sorted(b)) {
        assert!((x - y).norm() < tol * x.norm().max(1.0), "{x} vs {y}");
    }
}

#[test]
fn a4_body_axis_model_turned_back_is_the_stability_axis_model() {
    let mut ac = aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let Model::Derivatives(d) = &mut ac.model else {
        panic!("the A-4 file is a derivative model")
    };
    let (alpha0, gamma0) = (5f64.to_radians(), 3f64.to_radians());
    d.reference.alpha_body_rad = alpha0;
    d.reference.gamma_rad = gamma0;
    let prepare = |axes| {
        prepare_models(
            &ac,
            &ModelOptions {
                axes,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let (body, stability) = (prepare(Axes::Body), prepare(Axes::Stability));
    let v = ac
        .units
        .value_from_si(body.airspeed_m_s.unwrap(), Dimension::Speed);
    for (b, s) in body.models.iter().zip(&stability.models) {
        let turned = body_to_stability_axes(b, v, alpha0, gamma0);
        assert!((b.a.clone() - &s.a).amax() > 1e-3, "the axes differ");
        assert_same(&turned, s, 1e-12);
    }
}

#[test]
fn f16_climb_in_stability_axes_has_the_stability_axis_kinematics() {
    let (_, m, spec) = f16_climb();
    let body = prepare_trimmed(&m, &spec, UnitSystem::Si, None).unwrap();
    let stab = body.clone().in_stability_axes(UnitSystem::Si).unwrap();
    let t = body.trim.clone().unwrap();
    let (g, v, gamma0, theta0) = (
        m.body.gravity_m_s2,
        t.airspeed_m_s,
        t.gamma_rad,
        t.pitch_rad,
    );
    assert!(t.alpha_rad > 0.03, "a visible α₀: {}", t.alpha_rad);
    assert_eq!(stab.alpha_axes_rad, 0.0);
    assert_eq!(body.alpha_axes_rad, t.alpha_rad);
    let (long_b, long) = (&body.models[0], &stab.models[0]);
    let names: Vec<&str> = long.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(&names[..4], ["u", "alpha", "q", "theta"]);
    close(long.a[(0, 3)], -g * gamma0.cos(), "dVdot/dtheta");
    close(long_b.a[(0, 3)], -g * theta0.cos(), "body dudot/dtheta");
    close(long.a[(1, 3)], -g * gamma0.sin() / v, "dalphadot/dtheta");
    for j in 0..long.n_states() {
        close(long.a[(3, j)], if j == 2 { 1.0 } else { 0.0 }, "thetadot");
    }
    let lat = &stab.models[1];
    let names: Vec<&str> = lat.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["beta", "p", "r", "phi"]);
    close(lat.a[(0, 3)], g * gamma0.cos() / v, "dbetadot/dphi");
    for (j, want) in [0.0, 1.0, gamma0.tan(), 0.0].into_iter().enumerate() {
        close(lat.a[(3, j)], want, "phidot");
    }
    for (b, s) in body.models.iter().zip(&stab.models) {
        assert_same_eigenvalues(b, s, 1e-9);
    }
}

const F16_TRIM: &str = "--speed 502ft/s --altitude 10000ft";

#[test]
fn cli_names_the_axes_and_refuses_a_banked_trim() {
    let json = |extra: &[&str]| {
        let mut args = vec!["linearize", "aircraft/f16.toml", "--trim", F16_TRIM];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--format", "json"]);
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        (v, err)
    };
    let (body, err) = json(&[]);
    assert_eq!(body["axes"], "body");
    assert!(err.contains("numerical linearization, body axes"), "{err}");
    let (stab, err) = json(&["--axes", "stability"]);
    assert_eq!(stab["axes"], "stability");
    assert!(
        err.contains("numerical linearization, stability axes"),
        "{err}"
    );
    // The gravity entry of the speed row: −g cos θ₀ in body axes, −g (γ₀ = 0) in stability.
    let g = 32.17;
    let a = |v: &serde_json::Value, i: usize, j: usize| v["models"][0]["A"][i][j].as_f64().unwrap();
    let theta0 = {
        let (_, out, _) = run(&[
            "trim",
            "aircraft/f16.toml",
            "--speed",
            "502ft/s",
            "--altitude",
            "10000ft",
            "--format",
            "json",
        ]);
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        v["trims"][0]["quantities"]["theta_deg"]
            .as_f64()
            .unwrap()
            .to_radians()
    };
    assert!(
        (a(&body, 0, 3) + g * theta0.cos()).abs() < 1e-5,
        "{}",
        a(&body, 0, 3)
    );
    assert!((a(&stab, 0, 3) + g).abs() < 1e-5, "{}", a(&stab, 0, 3));
    let (_, table, _) = run(&[
        "linearize",
        "aircraft/f16.toml",
        "--trim",
        F16_TRIM,
        "--axes",
        "stability",
    ]);
    assert!(
        table.contains("linearized at the trim, stability axes: A (longitudinal model)"),
        "{table}"
    );
    // A state-space file's models are as given: no axes.
    let (code, out, err) = run(&[
        "linearize",
        "aircraft/durham-problem-10-5.toml",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(v["axes"].is_null(), "{}", v["axes"]);
    let (code, _, err) = run(&[
        "modes",
        "aircraft/f16.toml",
        "--trim",
        "--speed 502ft/s --altitude 10000ft --bank 30deg",
        "--axes",
        "stability",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("need straight, wings-level flight") && err.contains("banked 30.000 deg"),
        "{err}"
    );
}

/// The full body-axis linearization (u, v, w, p, q, r, φ, θ, ψ, position, engine) of the
/// F-16's 5° climb, turned: the same eigenvalues, ∂u̇_s/∂θ = −g cos γ₀, ∂ẇ_s/∂θ = −g sin γ₀,
/// and the stability-axis Euler rates φ̇ = p + r tan γ₀, ψ̇ = r/cos γ₀ (θ_s0 = γ₀).
#[test]
fn full_model_in_stability_axes_turns_u_w_and_the_heading() {
    let (_, m, spec) = f16_climb();
    let t = phugoid::trim::trim(&m, &spec).unwrap();
    let full = phugoid::trim::linearize::linearize(&m, &t.state, &t.controls)
        .unwrap()
        .full;
    let stab = body_to_stability_axes(&full, t.airspeed_m_s, t.alpha_rad, t.gamma_rad);
    let (g, gamma0) = (m.body.gravity_m_s2, t.gamma_rad);
    let i = |name: &str| full.states.iter().position(|s| s.name == name).unwrap();
    let (u, w, p, r, phi, theta, psi) = (
        i("u"),
        i("w"),
        i("p"),
        i("r"),
        i("phi"),
        i("theta"),
        i("psi"),
    );
    close(stab.a[(u, theta)], -g * gamma0.cos(), "du_s/dtheta");
    close(stab.a[(w, theta)], -g * gamma0.sin(), "dw_s/dtheta");
    for j in 0..stab.n_states() {
        let phi_row = [(p, 1.0), (r, gamma0.tan())];
        let psi_row = [(r, 1.0 / gamma0.cos())];
        let want = |row: &[(usize, f64)]| row.iter().find(|(k, _)| *k == j).map_or(0.0, |x| x.1);
        close(stab.a[(phi, j)], want(&phi_row), "phidot");
        close(stab.a[(psi, j)], want(&psi_row), "psidot");
    }
    assert_same_eigenvalues(&full, &stab, 1e-8);
}
