//! Closing a control law around the A-4 (divan): the pitch damper with a washout and an
//! elevator actuator (three elements: gain, filter, actuator) closed around the A-4
//! longitudinal model, then its modes. The peer is python-control's `series`, `feedback`
//! and `damp` on the same work (benches/compare/control_peer.py). Results in
//! docs/performance.md. Run with `cargo bench --bench control`.

use divan::{Bencher, black_box};
use phugoid::control::{self, Actuator, Feedback, Filter, Law};
use phugoid::flight_condition::{ModelOptions, prepare_models};
use phugoid::modes;

fn main() {
    divan::main();
}

#[divan::bench]
fn a4_pitch_damper_close_and_modes(bencher: Bencher) {
    let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
    let long = prepare_models(&a4, &ModelOptions::default())
        .unwrap()
        .models
        .remove(0);
    let ctx = phugoid::transfer::output_context(&a4, a4.units, None, None);
    let law = Law {
        feedback: vec![Feedback {
            input: "elevator".into(),
            output: "q".into(),
            gain: 0.222,
            filter: Some(Filter::washout(1.0)),
        }],
        actuators: vec![Actuator {
            input: "elevator".into(),
            time_constant: 0.05,
            limits: Default::default(),
        }],
        interconnects: vec![],
    };
    bencher.bench(|| {
        let cl = control::close_loop(black_box(&long), black_box(&law), &ctx).unwrap();
        modes::analyze(&cl).unwrap()
    });
}
