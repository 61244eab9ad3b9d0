//! Root locus of the A-4 pitch loop (divan): elevator → q on the full longitudinal model
//! (Durham §12.2.2), u = k q + r, at 2,000 given gains from 0 to 2 (eigenvalues of
//! A + k b c at each, branches by assignment, and the features), and with the adaptive gains
//! of the default range. The peer is python-control's `root_locus_map` on the same loop and
//! gains (benches/compare/root_locus_peer.py). Results in docs/performance.md. Run with
//! `cargo bench --bench root_locus`.

use divan::{Bencher, black_box};
use phugoid::control::locus::{self, Gains, LocusParams, Loop, Sign};
use phugoid::flight_condition::{ModelOptions, prepare_models};

fn main() {
    divan::main();
}

fn pitch_loop() -> Loop {
    let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
    let long = prepare_models(&a4, &ModelOptions::default())
        .unwrap()
        .models
        .remove(0);
    let ctx = phugoid::transfer::output_context(&a4, a4.units, None, None);
    Loop::new(&long, "elevator", "q", &ctx).unwrap()
}

#[divan::bench]
fn a4_pitch_loop_2000_gains(bencher: Bencher) {
    let plant = pitch_loop();
    let gains = Gains::List((0..2000).map(|i| 2.0 * i as f64 / 1999.0).collect());
    bencher.bench(|| {
        locus::root_locus(
            black_box(&plant),
            Sign::Positive,
            black_box(&gains),
            &LocusParams::default(),
        )
        .unwrap()
    });
}

#[divan::bench]
fn a4_pitch_loop_adaptive(bencher: Bencher) {
    let plant = pitch_loop();
    bencher.bench(|| {
        locus::root_locus(
            black_box(&plant),
            Sign::Positive,
            &Gains::Auto,
            &LocusParams::default(),
        )
        .unwrap()
    });
}
