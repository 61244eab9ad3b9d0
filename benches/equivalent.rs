//! Equivalent-system benchmarks (divan, issue #21): the simultaneous q + n_z pitch LOES fit of
//! the A-4 with Durham's pitch damper (k_q = 0.222) and a 20 rad/s elevator actuator, 50
//! frequencies over 0.1–10 rad/s — the responses and the fit, and the fit alone. The scipy
//! timing of the same fit is printed by tests/crosscheck/loes.py. Results are recorded in
//! docs/performance.md. Run with `cargo bench --bench equivalent`.

use divan::{Bencher, black_box};
use phugoid::control::{self, Actuator, Law};
use phugoid::flight_condition::{ModelOptions, prepare_models};
use phugoid::quality::equivalent::{self, Options};
use phugoid::units::UnitSystem;

fn main() {
    divan::main();
}

fn damped_a4() -> (
    phugoid::state_space::StateSpace,
    phugoid::transfer::OutputContext,
) {
    let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
    let si = ModelOptions {
        units: Some(UnitSystem::Si),
        ..ModelOptions::default()
    };
    let prepared = prepare_models(&a4, &si).unwrap();
    let ctx = phugoid::transfer::output_context(&a4, UnitSystem::Si, prepared.airspeed_m_s, None);
    let law = Law {
        feedback: control::parse_feedback("elevator = 0.222*q").unwrap(),
        actuators: vec![Actuator {
            input: "elevator".into(),
            time_constant: 0.05,
            limits: Default::default(),
        }],
        interconnects: Vec::new(),
    };
    let closed = control::close_loops(&prepared.models[..1], &law, &ctx).unwrap();
    (closed[0].clone(), ctx)
}

/// Transfer functions, modes, 50-point responses and the fit.
#[divan::bench]
fn q_nz_fit_from_the_model(b: Bencher) {
    let (ss, ctx) = damped_a4();
    let opts = Options::default();
    b.bench(|| {
        let t = equivalent::pitch_targets(black_box(&ss), "elevator", &ctx, true, &opts).unwrap();
        equivalent::fit_pitch(&t, &opts).unwrap()
    });
}

/// The fit alone (every start, sensitivities), on prepared responses.
#[divan::bench]
fn q_nz_fit_only(b: Bencher) {
    let (ss, ctx) = damped_a4();
    let opts = Options::default();
    let t = equivalent::pitch_targets(&ss, "elevator", &ctx, true, &opts).unwrap();
    b.bench(|| equivalent::fit_pitch(black_box(&t), &opts).unwrap());
}
