//! The derived outputs γ, n_z and ḣ (Durham §10.1.5) are physical quantities, the same
//! whatever axes and states the linear model is written in:
//!
//! * a derivative file linearized in stability axes and in body axes, with (u, w) or
//!   (u, α) states, at a reference α₀ = 5° and γ₀ = 3°, gives one set of transfer functions
//!   (the body-axis (u, w) rows once read α as w/V, wrong by O(tan α₀));
//! * at a climbing trim of the nonlinear F-16, the rows C and D of each output equal the
//!   derivatives of the quantity computed from the NONLINEAR equations of motion — the
//!   specific force along the trim's stability z axis, asin of the climb rate over V, and
//!   the climb rate ḣ itself — by central differences, for the (u, α, q, θ) blocks the CLI
//!   analyses and for the full (u, v, w, …) body-axis linearization.

use crate::common::repo_path;
use phugoid::aircraft::{self, Aircraft, Axes, Model};
use phugoid::dynamics::{self, NonlinearModel};
use phugoid::flight_condition::{ModelOptions, prepare_models, prepare_trimmed};
use phugoid::linear::{Form, StateSet};
use phugoid::state_space::StateSpace;
use phugoid::transfer::{self, Options, Output};
use phugoid::trim::{self, TrimSpec};
use phugoid::units::{FOOT, UnitSystem};

const DERIVED: [&str; 3] = ["gamma", "nz", "hdot"];

/// The A-4 derivative file at α₀ = 5° (body x axis above the velocity) and γ₀ = 3°.
fn a4_climbing() -> Aircraft {
    let mut ac = aircraft::load(&repo_path("aircraft/a4-skyhawk.toml")).unwrap();
    let Model::Derivatives(d) = &mut ac.model else {
        panic!("the A-4 file is a derivative model")
    };
    d.reference.alpha_body_rad = 5f64.to_radians();
    d.reference.gamma_rad = 3f64.to_radians();
    ac
}

/// Numerators of γ, n_z, ḣ from the elevator of the longitudinal model in `axes`/`states`,
/// and the (monic) denominator.
fn numerators(ac: &Aircraft, axes: Axes, states: StateSet) -> (Vec<Vec<f64>>, Vec<f64>) {
    let opts = ModelOptions {
        axes,
        states,
        form: Form::Dimensional,
        ..Default::default()
    };
    let prepared = prepare_models(ac, &opts).unwrap();
    let ctx = prepared.output_context(ac, ac.units, None, None);
    assert_eq!(
        ctx.alpha_ref_rad,
        if axes == Axes::Body {
            5f64.to_radians()
        } else {
            0.0
        }
    );
    let ss = &prepared.models[0];
    let outputs: Vec<Output> = DERIVED
        .iter()
        .map(|n| transfer::output(ss, n, &ctx).unwrap())
        .collect();
    let elevator = ss.inputs.iter().position(|s| s.name == "elevator").unwrap();
    let set = transfer::transfer_functions(ss, &[elevator], &outputs, &Options::default()).unwrap();
    let den = set.functions[0].denominator.clone();
    (
        set.functions.iter().map(|f| f.numerator.clone()).collect(),
        den,
    )
}

#[test]
fn derived_outputs_are_the_same_in_stability_and_body_axes() {
    let ac = a4_climbing();
    let (reference, den0) = numerators(&ac, Axes::Stability, StateSet::Velocity);
    for (axes, states) in [
        (Axes::Stability, StateSet::AlphaBeta),
        (Axes::Body, StateSet::Velocity),
        (Axes::Body, StateSet::AlphaBeta),
    ] {
        let (got, den) = numerators(&ac, axes, states);
        for (a, b) in den.iter().zip(&den0) {
            assert!(
                (a - b).abs() <= 1e-10 * b.abs().max(1.0),
                "{axes:?} {states:?}: d(s)"
            );
        }
        for ((name, g), r) in DERIVED.iter().zip(&got).zip(&reference) {
            let scale = r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert_eq!(g.len(), r.len(), "{name}");
            for (k, (a, b)) in g.iter().zip(r).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-10 * scale,
                    "{name}/elevator in {axes:?} axes, {states:?} states: coefficient {k} \
                     {a} against {b} in stability axes"
                );
            }
        }
    }
}

/// (n_z, γ, ḣ) of the nonlinear model at (x, u): the specific force f = v̇ + ω × v − g
/// along the stability z axis of `alpha0` over −g; asin(ḣ/V); ḣ (wings level, v = 0).
fn nonlinear_outputs(m: &NonlinearModel, x: &[f64], u: &[f64], alpha0: f64) -> [f64; 3] {
    let e = m.evaluate(x, u).unwrap();
    let (g, xd) = (m.body.gravity_m_s2, &e.xdot);
    let (th, ph) = (x[dynamics::THETA], x[dynamics::PHI]);
    let (uu, v, w) = (x[dynamics::U], x[dynamics::V], x[dynamics::W]);
    let (p, q, r) = (x[dynamics::P], x[dynamics::Q], x[dynamics::R]);
    let fx = xd[dynamics::U] + q * w - r * v + g * th.sin();
    let fz = xd[dynamics::W] + p * v - q * uu - g * th.cos() * ph.cos();
    let (s, c) = alpha0.sin_cos();
    let nz = -(fz * c - fx * s) / g;
    let hdot = xd[dynamics::ALT];
    [nz, (hdot / e.airspeed_m_s).asin(), hdot]
}

/// `perturb(x, u, j, h)`: move state j (j < n) or input j − n of (x, u) by h.
type Perturb<'a> = dyn Fn(&mut Vec<f64>, &mut Vec<f64>, usize, f64) + 'a;

/// Compare the rows of γ, n_z and ḣ of `ss` with central differences of
/// [`nonlinear_outputs`], `perturb(x, u, j, h)` moving state j (j < n) or input j − n.
fn check_rows(
    m: &NonlinearModel,
    ss: &StateSpace,
    ctx: &transfer::OutputContext,
    alpha0: f64,
    perturb: &Perturb<'_>,
    x0: &[f64],
    u0: &[f64],
) {
    let n = ss.n_states();
    let rows: Vec<Output> = ["nz", "gamma", "hdot"]
        .iter()
        .map(|k| transfer::output(ss, k, ctx).unwrap())
        .collect();
    for j in 0..n + ss.inputs.len() {
        let h = 1e-5;
        let at = |sign: f64| {
            let (mut x, mut u) = (x0.to_vec(), u0.to_vec());
            perturb(&mut x, &mut u, j, sign * h);
            nonlinear_outputs(m, &x, &u, alpha0)
        };
        let (plus, minus) = (at(1.0), at(-1.0));
        for (k, row) in rows.iter().enumerate() {
            let fd = (plus[k] - minus[k]) / (2.0 * h);
            let lin = if j < n { row.c[j] } else { row.d[j - n] };
            let scale = row
                .c
                .iter()
                .chain(&row.d)
                .fold(0.0f64, |a, b| a.max(b.abs()));
            let name = if j < n {
                &ss.states[j].name
            } else {
                &ss.inputs[j - n].name
            };
            assert!(
                (lin - fd).abs() <= 2e-5 * scale,
                "{} by {name}: linear {lin}, nonlinear {fd} ({})",
                row.signal.name,
                row.definition
            );
        }
    }
}

/// The nonlinear F-16 and a 5° climb at 502 ft/s, 5,000 ft.
pub(crate) fn f16_climb() -> (Aircraft, NonlinearModel, TrimSpec) {
    let ac = aircraft::load(&repo_path("aircraft/f16.toml")).unwrap();
    let m = ac.nonlinear.clone().unwrap();
    let mut spec = TrimSpec::level(502.0 * FOOT, 5_000.0 * FOOT);
    spec.gamma_rad = Some(5f64.to_radians());
    (ac, m, spec)
}

#[test]
fn trimmed_derived_outputs_are_the_nonlinear_ones_differentiated() {
    let (ac, m, spec) = f16_climb();
    let prepared = prepare_trimmed(&m, &spec, UnitSystem::Si, None).unwrap();
    let t = prepared.trim.clone().unwrap();
    assert!(
        t.alpha_rad > 0.03,
        "a trim with a visible α₀: {}",
        t.alpha_rad
    );
    let ctx = prepared.output_context(&ac, UnitSystem::Si, None, None);
    assert_eq!(ctx.gamma_ref_rad, t.gamma_rad);
    assert_eq!(ctx.g, m.body.gravity_m_s2);
    let ss = &prepared.models[0];
    let names: Vec<&str> = ss.states.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(&names[..4], ["u", "alpha", "q", "theta"]);
    // (u, α, q, θ, engine states): α at constant body u, so w = u tan α.
    let engine0 = dynamics::N_RIGID;
    let controls: Vec<usize> = ss
        .inputs
        .iter()
        .map(|s| m.control_by_name(&s.name).unwrap())
        .collect();
    let n = ss.n_states();
    let perturb = |x: &mut Vec<f64>, u: &mut Vec<f64>, j: usize, h: f64| {
        let alpha = x[dynamics::W].atan2(x[dynamics::U]);
        match j {
            0 => {
                x[dynamics::U] += h;
                x[dynamics::W] = x[dynamics::U] * alpha.tan();
            }
            1 => x[dynamics::W] = x[dynamics::U] * (alpha + h).tan(),
            2 => x[dynamics::Q] += h,
            3 => x[dynamics::THETA] += h,
            j if j < n => x[engine0 + j - 4] += h,
            j => u[controls[j - n]] += h,
        }
    };
    check_rows(&m, ss, &ctx, t.alpha_rad, &perturb, &t.state, &t.controls);
}

#[test]
fn full_body_axis_linearization_reads_alpha_from_u_and_w() {
    let (ac, m, spec) = f16_climb();
    let t = trim::trim(&m, &spec).unwrap();
    let full = trim::linearize::linearize(&m, &t.state, &t.controls)
        .unwrap()
        .full;
    let ctx = transfer::output_context(&ac, UnitSystem::Si, Some(t.airspeed_m_s), None).at_trim(&t);
    let n = full.n_states();
    let perturb = |x: &mut Vec<f64>, u: &mut Vec<f64>, j: usize, h: f64| {
        if j < n { x[j] += h } else { u[j - n] += h }
    };
    check_rows(
        &m,
        &full,
        &ctx,
        t.alpha_rad,
        &perturb,
        &t.state,
        &t.controls,
    );
}

#[test]
fn derived_outputs_are_refused_in_a_banked_turn() {
    let (ac, m, mut spec) = f16_climb();
    spec.gamma_rad = Some(0.0);
    spec.bank_rad = Some(30f64.to_radians());
    let prepared = prepare_trimmed(&m, &spec, UnitSystem::Si, None).unwrap();
    let ctx = prepared.output_context(&ac, UnitSystem::Si, None, None);
    for name in DERIVED {
        let e = transfer::output(&prepared.models[0], name, &ctx).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("wings-level") && text.contains("banked 30.000 deg"),
            "{name}: {text}"
        );
    }
    // The states stay available.
    transfer::output(&prepared.models[0], "q", &ctx).unwrap();
}

#[test]
fn flight_path_slope_of_a_trim_is_that_of_neighbouring_nonlinear_trims() {
    // MIL-F-8785C 3.2.1.3's dγ/dV: the steady change of γ over V after a pitch-control
    // change at fixed throttle. Independently: two trims of the NONLINEAR F-16 with the
    // elevator held at its level-trim value ± h and the throttle at its level-trim value,
    // γ and V free; central difference (deg/kt), −0.0270473 deg/kt at 502 ft/s, 5,000 ft.
    // The linear slope of the body-axis model
    // must read ΔV = (Δu + V sin α₀ Δα)/cos α₀, not Δu.
    use phugoid::quality::{self, Category, Class, Mission, Request, Standard};
    let (ac, m, mut spec) = f16_climb();
    spec.gamma_rad = Some(0.0);
    let prepared = prepare_trimmed(&m, &spec, UnitSystem::Si, None).unwrap();
    let t = prepared.trim.clone().unwrap();
    let request = Request {
        mission: Mission {
            standard: Standard::Mil8785C,
            class: Class::IV,
            category: Category::C,
            phase: None,
        },
        speed_range: None,
        airspeed_m_s: prepared.airspeed_m_s,
        alpha_axes_rad: prepared.alpha_axes_rad,
    };
    let linear = quality::evaluate(&ac, &prepared.models, &request)
        .data
        .flight_path_slope
        .unwrap();
    let (throttle, elevator) = (
        m.control_by_name("throttle").unwrap(),
        m.control_by_name("elevator").unwrap(),
    );
    let at = |dh: f64| {
        let mut s = spec.clone();
        s.gamma_rad = None;
        s.overrides.push((trim::Variable::Airspeed, None));
        s.fixed_controls = vec![
            (throttle, t.controls[throttle]),
            (elevator, t.controls[elevator] + dh),
        ];
        let n = trim::trim(&m, &s).unwrap();
        (n.gamma_rad.to_degrees(), n.airspeed_m_s / (1852.0 / 3600.0))
    };
    // 1e-5 rad of elevator moves V by 0.5 kt; the difference is second order in h (1e-4
    // rad: 3.5e-4 relative from the linear slope, 1e-5: 3.4e-6). The old Δu-for-ΔV slope,
    // −0.026896 deg/kt, is 5.6e-3 off.
    let h = 1e-5;
    let ((g1, v1), (g0, v0)) = (at(h), at(-h));
    let nonlinear = (g1 - g0) / (v1 - v0);
    assert!(
        (linear - nonlinear).abs() <= 2e-5 * nonlinear.abs(),
        "dγ/dV linear {linear} deg/kt, nonlinear trims {nonlinear} (α₀ = {:.3}°)",
        t.alpha_rad.to_degrees()
    );
}
