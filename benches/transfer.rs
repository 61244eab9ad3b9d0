//! Transfer-function benchmarks (divan): all 8 transfer functions of the A-4 longitudinal
//! model (Durham eq. 10.3, poles + mode names + zeros + polynomials + DC gains +
//! cancellations), the same by Faddeev–LeVerrier, the zeros of one channel, a 200-point Bode
//! of θ/δe and a 1000-step ZOH step response. Results are recorded in docs/performance.md.
//! Run with `cargo bench --bench transfer`.

use divan::{Bencher, black_box};
use nalgebra::DMatrix;
use phugoid::state_space::{Signal, StateSpace};
use phugoid::transfer::{self, Method, Options, freq, time, zeros};

fn main() {
    divan::main();
}

/// Durham §10.1.1, A-4 longitudinal (printed A; B with the book's B_Long(2,2)).
fn a4() -> StateSpace {
    StateSpace {
        name: "longitudinal".into(),
        states: [
            ("u", "ft/s"),
            ("alpha", "rad"),
            ("q", "rad/s"),
            ("theta", "rad"),
        ]
        .iter()
        .map(|(n, u)| Signal::new(n, u))
        .collect(),
        inputs: vec![Signal::new("throttle", "1"), Signal::new("elevator", "rad")],
        a: DMatrix::from_row_slice(
            4,
            4,
            &[
                -1.52e-2, -2.26, 0.0, -32.2, -3.16e-4, -0.877, 0.998, 0.0, 1.08e-4, -9.47, -1.46,
                0.0, 0.0, 0.0, 1.0, 0.0,
            ],
        ),
        b: DMatrix::from_row_slice(4, 2, &[20.5, 0.0, 0.0, -1.66e-4, 0.0, -12.8, 0.0, 0.0]),
        time_unit: "s".into(),
        outputs: Vec::new(),
    }
}

/// All 8 transfer functions (2 inputs × 4 states), default state-space method.
#[divan::bench]
fn all_8_a4_longitudinal(b: Bencher) {
    let ss = a4();
    let outputs = transfer::state_outputs(&ss);
    b.bench(|| {
        transfer::transfer_functions(black_box(&ss), &[0, 1], &outputs, &Options::default())
    });
}

/// All 8 by Faddeev–LeVerrier (Durham app. D).
#[divan::bench]
fn all_8_a4_longitudinal_faddeev(b: Bencher) {
    let ss = a4();
    let outputs = transfer::state_outputs(&ss);
    let opts = Options {
        method: Method::Faddeev,
        ..Options::default()
    };
    b.bench(|| transfer::transfer_functions(black_box(&ss), &[0, 1], &outputs, &opts));
}

/// Zeros of θ/δe alone (pencil deflation + 2 × 2 eigenvalues).
#[divan::bench]
fn zeros_theta_elevator(b: Bencher) {
    let ss = a4();
    let col: Vec<f64> = (0..4).map(|i| ss.b[(i, 1)]).collect();
    b.bench(|| zeros::siso_zeros(black_box(&ss.a), &col, &[0.0, 0.0, 0.0, 1.0], 0.0));
}

/// 200-point Bode (magnitude and unwrapped phase) of θ/δe, 1e-3 to 1e2 rad/s.
#[divan::bench]
fn bode_200_theta_elevator(b: Bencher) {
    let ss = a4();
    let set = transfer::transfer_functions(
        &ss,
        &[1],
        &[transfer::state_outputs(&ss).remove(3)],
        &Options::default(),
    )
    .expect("transfer functions");
    let grid = freq::log_grid(1e-3, 1e2, 200).expect("grid");
    b.bench(|| freq::bode(black_box(&set.functions[0]), &grid));
}

/// Step response of θ to the elevator, 1000 steps of 0.1 s (ZOH discretization included).
#[divan::bench]
fn step_1000_theta_elevator(b: Bencher) {
    let ss = a4();
    let out = vec![transfer::state_outputs(&ss).remove(3)];
    b.bench(|| {
        time::time_response(
            black_box(&ss),
            &[1],
            &out,
            &time::Excitation::Step(-0.01745),
            100.0,
            0.1,
            &[None],
        )
    });
}
