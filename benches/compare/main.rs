//! The phugoid side of the peer comparison (`benches/compare/run.sh`, docs/performance.md):
//! times each row's work with the same protocol as `peers.py` and prints one JSON object
//! per line: `{"row": NAME, "min_s": …, "median_s": …, "rounds": R, "iters": I}`.
//!
//! Protocol: each row's closure is calibrated to a batch of `iters` calls lasting at least
//! `PHUGOID_COMPARE_BATCH_MS` (default 20 ms, at least one call), then timed for `rounds`
//! batches (`PHUGOID_COMPARE_ROUNDS`, default 11); per-call min and median over rounds.
//! The clock is the thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`, as Python's
//! `time.thread_time`), which a shared, loaded machine inflates far less than wall time;
//! `PHUGOID_COMPARE_CLOCK=wall` uses wall time instead (both sides).
//! Inputs come from the xorshift64* generator shared with `peers.py` (bit-identical).
//!
//! Adding a row: write one function here returning [`Row`]s and one in `peers.py` with the
//! same row name (doc: docs/performance.md, "Adding a row"). A row named `NAME@variant`
//! is a phugoid-only variant compared against the peer's `NAME`.
//!
//! Run: `cargo bench --bench compare -- [FILTER]` (all rows whose name contains FILTER).

use std::hint::black_box;
use std::time::Instant;

use nalgebra::DMatrix;
use phugoid::eigen::{self, Params, Path};
use phugoid::modes;
use phugoid::state_space::{Signal, StateSpace};
use phugoid::transfer::{self, Options, Output, freq, time};

/// One line of the comparison: a name shared with the peer script and the work to time.
struct Row {
    name: String,
    work: Box<dyn FnMut() -> usize>,
}

fn row(name: impl Into<String>, work: impl FnMut() -> usize + 'static) -> Row {
    Row {
        name: name.into(),
        work: Box::new(work),
    }
}

/// xorshift64* (Vigna 2016), uniform in [−1, 1); `peers.py` implements the same.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Rng(seed.max(1))
    }
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    /// Row-major rows × cols.
    fn matrix(&mut self, rows: usize, cols: usize) -> DMatrix<f64> {
        let data: Vec<f64> = (0..rows * cols).map(|_| self.next()).collect();
        DMatrix::from_row_slice(rows, cols, &data)
    }
}

/// Seed of the random n × n matrix of the eigenvalue rows (same in peers.py).
fn eig_seed(n: usize) -> u64 {
    1000 + n as u64
}

const SIZES: [usize; 6] = [4, 12, 32, 64, 128, 256];
/// Extra orders timed on both paths only (no peer row), to place the crossover.
const CROSSOVER_SIZES: [usize; 3] = [48, 96, 160];

/// The default path and the two forced ones at the peer sizes; only the forced ones at the
/// crossover sizes.
fn path_variants(n: usize) -> Vec<(&'static str, Path)> {
    let forced = vec![("@small", Path::Small), ("@large", Path::Large)];
    if SIZES.contains(&n) {
        let mut all = vec![("", Path::Auto)];
        all.extend(forced);
        all
    } else {
        forced
    }
}

fn all_sizes() -> Vec<usize> {
    let mut all: Vec<usize> = SIZES.iter().chain(&CROSSOVER_SIZES).copied().collect();
    all.sort_unstable();
    all
}

/// Eigenvalues of a random n × n matrix: `eigen::eigenvalues` vs LAPACK `dgeev` (numpy
/// `eigvals`); `@small`/`@large` force the EISPACK or the blocked multishift path.
fn eigenvalue_rows() -> Vec<Row> {
    let mut rows = Vec::new();
    for n in all_sizes() {
        let a = Rng::new(eig_seed(n)).matrix(n, n);
        for (suffix, path) in path_variants(n) {
            let a = a.clone();
            let params = Params {
                path,
                ..Params::default()
            };
            rows.push(row(format!("eigvals_n{n}{suffix}"), move || {
                eigen::eigenvalues_with(black_box(&a), &params).map_or(0, |v| v.len())
            }));
        }
    }
    rows
}

/// Eigenvalues and right eigenvectors: `eigen::eigen` vs `dgeev` with vectors (numpy `eig`).
fn eigenvector_rows() -> Vec<Row> {
    let mut rows = Vec::new();
    for n in all_sizes() {
        let a = Rng::new(eig_seed(n)).matrix(n, n);
        for (suffix, path) in path_variants(n) {
            let a = a.clone();
            let params = Params {
                path,
                ..Params::default()
            };
            rows.push(row(format!("eigvecs_n{n}{suffix}"), move || {
                eigen::eigen_with(black_box(&a), &params).map_or(0, |e| e.len())
            }));
        }
    }
    rows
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

/// Full modal analysis of the A-4 longitudinal model vs python-control `damp` (poles,
/// natural frequencies, damping ratios).
fn modes_rows() -> Vec<Row> {
    let ss = a4();
    vec![row("modes_a4", move || {
        modes::analyze(black_box(&ss)).map_or(0, |m| m.modes.len())
    })]
}

/// The random n-state SISO system of the `tf_n{n}` rows: A from the eigenvalue seed, then
/// B (n × 1) and C (1 × n) from seed 2000 + n; D = 0.
fn random_siso(n: usize) -> (StateSpace, Output) {
    let a = Rng::new(eig_seed(n)).matrix(n, n);
    let mut rng = Rng::new(2000 + n as u64);
    let b = rng.matrix(n, 1);
    let c: Vec<f64> = (0..n).map(|_| rng.next()).collect();
    let ss = StateSpace {
        name: "random".into(),
        states: (0..n).map(|i| Signal::new(&format!("x{i}"), "1")).collect(),
        inputs: vec![Signal::new("u", "1")],
        a,
        b,
        time_unit: "s".into(),
        outputs: Vec::new(),
    };
    let out = Output {
        signal: Signal::new("y", "1"),
        c,
        d: vec![0.0],
        definition: "C x".into(),
    };
    (ss, out)
}

/// Transfer functions (numerator, denominator, zeros, poles of every pair): the 8 pairs of
/// the A-4 longitudinal model, and one random 64-state SISO system, vs python-control
/// `ss2tf` + `zeros()` + `poles()` per pair.
fn transfer_rows() -> Vec<Row> {
    let ss = a4();
    let outputs = transfer::state_outputs(&ss);
    let mut rows = vec![row("tf_a4_8pairs", move || {
        transfer::transfer_functions(black_box(&ss), &[0, 1], &outputs, &Options::default())
            .map_or(0, |s| s.functions.len())
    })];
    let (ss, out) = random_siso(64);
    rows.push(row("tf_n64", move || {
        transfer::transfer_functions(
            black_box(&ss),
            &[0],
            std::slice::from_ref(&out),
            &Options::default(),
        )
        .map_or(0, |s| s.functions.len())
    }));
    rows
}

/// Bode magnitude and unwrapped phase of θ/δe at 1000 frequencies 1e-3..1e2 rad/s vs numpy
/// `polyval` on the python-control polynomials + `unwrap`.
fn bode_rows() -> Vec<Row> {
    let ss = a4();
    let theta = transfer::state_outputs(&ss).remove(3);
    let set = transfer::transfer_functions(&ss, &[1], &[theta], &Options::default())
        .expect("A-4 transfer function");
    let f = set.functions[0].clone();
    let grid = freq::log_grid(1e-3, 1e2, 1000).expect("grid");
    vec![row("bode_a4_1000", move || {
        freq::bode(black_box(&f), &grid).map_or(0, |r| r.mag_db.len())
    })]
}

/// Step response of θ to the elevator, 1001 points over 100 s, vs python-control
/// `step_response`.
fn step_rows() -> Vec<Row> {
    let ss = a4();
    let out = vec![transfer::state_outputs(&ss).remove(3)];
    vec![row("step_a4_1001", move || {
        time::time_response(
            black_box(&ss),
            &[1],
            &out,
            &time::Excitation::Step(1.0),
            100.0,
            0.1,
            &[None],
        )
        .map_or(0, |r| r.t.len())
    })]
}

/// The Stevens & Lewis F-16 (tables, engine lag) trimmed at 502 ft/s, 10,000 ft, flown for
/// 60 s with fixed-step RK4 at 120 Hz (7200 steps) with the 6-DOF simulator, outputs every
/// second, vs JSBSim 1.x flying its own F-16 at 120 Hz for 60 s (`FGFDMExec.run`).
fn simulation_rows() -> Vec<Row> {
    use phugoid::simulate::nonlinear::{NonlinearVehicle, flat_earth_start};
    use phugoid::simulate::{Integrator, Rk4Options, simulate};
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("aircraft/f16.toml");
    let model = phugoid::aircraft::load(&path)
        .expect("f16 loads")
        .nonlinear
        .expect("nonlinear model");
    let ft = phugoid::units::FOOT;
    let spec = phugoid::trim::TrimSpec::level(502.0 * ft, 10_000.0 * ft);
    let trim = phugoid::trim::trim(&model, &spec).expect("trims");
    let (ic, mut options) = flat_earth_start(&model, &trim.state).expect("start");
    options.duration_s = 60.0;
    options.output_interval_s = 1.0;
    options.ground_altitude_m = None;
    options.integrator = Integrator::Rk4(Rk4Options {
        step_s: 1.0 / 120.0,
        ..Default::default()
    });
    let model = Box::leak(Box::new(model));
    let vehicle = NonlinearVehicle::new(model);
    vec![row("f16_sim_60s_120hz", move || {
        let r = simulate(black_box(&vehicle), &ic, &trim.controls, &options).expect("flies");
        assert_eq!(r.stats.map(|s| s.steps), Some(7200));
        r.len()
    })]
}

fn env_usize(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Seconds on the chosen clock: thread CPU time, or wall time since `origin`.
fn now(wall: bool, origin: Instant) -> f64 {
    if wall {
        return origin.elapsed().as_secs_f64();
    }
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the clock id is a constant of libc.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return origin.elapsed().as_secs_f64();
    }
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// Per-call (min, median) seconds over `rounds` batches of `iters` calls.
fn measure(
    work: &mut dyn FnMut() -> usize,
    rounds: usize,
    batch_s: f64,
    wall: bool,
) -> (f64, f64, usize) {
    let origin = Instant::now();
    let start = now(wall, origin);
    black_box(work());
    let once = (now(wall, origin) - start).max(1e-9);
    let iters = ((batch_s / once).ceil() as usize).clamp(1, 10_000_000);
    let mut per_call = Vec::with_capacity(rounds);
    for _ in 0..rounds {
        let t = now(wall, origin);
        for _ in 0..iters {
            black_box(work());
        }
        per_call.push((now(wall, origin) - t) / iters as f64);
    }
    per_call.sort_by(f64::total_cmp);
    (per_call[0], per_call[per_call.len() / 2], iters)
}

fn main() {
    // `cargo bench` passes `--bench`; anything else not starting with `-` is a filter.
    let filters: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let rounds = env_usize("PHUGOID_COMPARE_ROUNDS", 11).max(1);
    let batch_s = env_usize("PHUGOID_COMPARE_BATCH_MS", 20) as f64 / 1e3;
    let wall = std::env::var("PHUGOID_COMPARE_CLOCK").is_ok_and(|c| c == "wall");
    // One function per family of rows; add new families here.
    let families: [fn() -> Vec<Row>; 7] = [
        eigenvalue_rows,
        eigenvector_rows,
        modes_rows,
        transfer_rows,
        bode_rows,
        step_rows,
        simulation_rows,
    ];
    for family in families {
        for mut r in family() {
            if !filters.is_empty() && !filters.iter().any(|f| r.name.contains(f.as_str())) {
                continue;
            }
            let (min, median, iters) = measure(&mut r.work, rounds, batch_s, wall);
            println!(
                "{{\"row\": \"{}\", \"min_s\": {:e}, \"median_s\": {:e}, \"rounds\": {}, \"iters\": {}}}",
                r.name, min, median, rounds, iters
            );
        }
    }
}
