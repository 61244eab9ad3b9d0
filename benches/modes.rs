//! Modal analysis benchmarks (divan): one 4 × 4 model (the A-4 longitudinal of Durham
//! §10.1.1) and 10,000 random 4 × 4 models. Results are recorded in docs/performance.md.
//! Run with `cargo bench --bench modes`.

use divan::{Bencher, black_box};
use nalgebra::DMatrix;
use phugoid::state_space::{Signal, StateSpace};
use phugoid::{eigen, modes};

fn main() {
    divan::main();
}

fn longitudinal(a: DMatrix<f64>) -> StateSpace {
    StateSpace {
        name: "longitudinal".into(),
        states: ["u", "alpha", "q", "theta"]
            .iter()
            .map(|s| Signal::new(s, "1"))
            .collect(),
        inputs: vec![],
        a,
        b: DMatrix::zeros(4, 0),
        time_unit: "s".into(),
        outputs: Vec::new(),
    }
}

fn a4() -> StateSpace {
    longitudinal(DMatrix::from_row_slice(
        4,
        4,
        &[
            -1.52e-2, -2.26, 0.0, -32.2, -3.16e-4, -0.877, 0.998, 0.0, 1.08e-4, -9.47, -1.46, 0.0,
            0.0, 0.0, 1.0, 0.0,
        ],
    ))
}

/// Deterministic pseudo-random 4 × 4 models (xorshift64*, entries uniform in [−2, 2)).
fn random_models(count: usize) -> Vec<StateSpace> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        let x = state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    };
    (0..count)
        .map(|_| longitudinal(DMatrix::from_fn(4, 4, |_, _| next())))
        .collect()
}

/// Full modal analysis (eigenvalues, eigenvectors, M⁻¹, sensitivity, metrics,
/// identification) of the A-4 longitudinal model.
#[divan::bench]
fn modes_a4_longitudinal(b: Bencher) {
    let ss = a4();
    b.bench(|| modes::analyze(black_box(&ss)));
}

/// Eigenvalues and eigenvectors only, A-4 longitudinal.
#[divan::bench]
fn eigen_a4_longitudinal(b: Bencher) {
    let a = a4().a;
    b.bench(|| eigen::eigen(black_box(&a)));
}

/// Eigenvalues only, A-4 longitudinal.
#[divan::bench]
fn eigenvalues_a4_longitudinal(b: Bencher) {
    let a = a4().a;
    b.bench(|| eigen::eigenvalues(black_box(&a)));
}

/// Full modal analysis of 10,000 random 4 × 4 models (one iteration = all 10,000).
#[divan::bench(sample_count = 20, sample_size = 1)]
fn modes_10000_random_4x4(b: Bencher) {
    let models = random_models(10_000);
    b.bench(|| {
        let mut failures = 0usize;
        for m in &models {
            if black_box(modes::analyze(black_box(m))).is_err() {
                failures += 1;
            }
        }
        failures
    });
}
