//! LQR of the A-4 longitudinal model (divan): 4 states, both inputs (throttle, elevator),
//! Q = I, R = I: the Riccati equation by the matrix sign function with refinement, the gain,
//! and the closed-loop poles (`control::design::lqr`). The peer is
//! `scipy.linalg.solve_continuous_are` on the same matrices (benches/compare/lqr_peer.py).
//! Also pole placement on the same 4 × 2 model (`control::place::place`, KNV method 0) at
//! −2 ± 2j, −0.5, −0.1; its peer is `scipy.signal.place_poles` (benches/compare/place_peer.py).
//! Results in docs/performance.md. Run with `cargo bench --bench design`.

use divan::{Bencher, black_box};
use nalgebra::DMatrix;
use phugoid::control::{design, place};
use phugoid::flight_condition::{ModelOptions, prepare_models};

fn main() {
    divan::main();
}

#[divan::bench]
fn a4_lqr_4_states_2_inputs(bencher: Bencher) {
    let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
    let long = prepare_models(&a4, &ModelOptions::default())
        .unwrap()
        .models
        .remove(0);
    let (n, m) = (long.n_states(), long.inputs.len());
    let q = DMatrix::identity(n, n);
    let r = DMatrix::identity(m, m);
    bencher.bench(|| design::lqr(black_box(&long.a), black_box(&long.b), &q, &r).unwrap());
}

/// The closed-loop poles of the placement bench (and of benches/compare/place_peer.py).
const POLES: [(f64, f64); 4] = [(-2.0, 2.0), (-2.0, -2.0), (-0.5, 0.0), (-0.1, 0.0)];

#[divan::bench]
fn a4_place_4_states_2_inputs(bencher: Bencher) {
    let a4 = phugoid::aircraft::load(std::path::Path::new("aircraft/a4-skyhawk.toml")).unwrap();
    let long = prepare_models(&a4, &ModelOptions::default())
        .unwrap()
        .models
        .remove(0);
    let poles: Vec<nalgebra::Complex<f64>> = POLES
        .iter()
        .map(|&(re, im)| nalgebra::Complex::new(re, im))
        .collect();
    bencher.bench(|| place::place(black_box(&long.a), black_box(&long.b), &poles).unwrap());
}
