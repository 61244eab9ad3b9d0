//! Fuzzing on stable Rust (proptest inside `cargo test`): mutated bundled aircraft files and
//! random state-space models — entries of ±1e308, 1e-310, NaN and infinities, Jordan blocks,
//! repeated roots, sizes 1..=12 — through the library calls a command-line run makes.
//!
//! Properties of every case: no panic; no hang (each case runs on its own thread and fails
//! if it takes longer than [`CASE_LIMIT`]); every `Ok` result free of NaN and infinities
//! unless the result carries a warning that says so.
//!
//! Cases per property: 64 by default (the whole harness adds a few seconds to a dev-build
//! `cargo test`); `PHUGOID_FUZZ_CASES=N` runs N per property (docs/validation.md,
//! "Robustness", records the long run).

use std::path::PathBuf;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use nalgebra::DMatrix;
use phugoid::aircraft::{self, Aircraft, Axes};
use phugoid::choice::Choice;
use phugoid::flight_condition::{ModelOptions, TrimRequest, prepare_models};
use phugoid::linear::{Form, StateSet};
use phugoid::quality::{self, Category, Class, Mission, Request, Standard};
use phugoid::state_space::{Signal, StateSpace};
use phugoid::transfer::{self, Method, Options, freq};
use phugoid::units::{UnitSystem, ValueList};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError};

use crate::common::repo_path;

/// Wall-clock limit of one case: 5 s in an optimized build; 30 s in a debug build, where a
/// legitimate case (margins over 311 decades, 62,000 frequencies) takes 2.5 s of CPU and
/// twice that on a loaded 2-core machine. A hang never ends, so either limit catches it.
pub const CASE_LIMIT: Duration = if cfg!(debug_assertions) {
    Duration::from_secs(30)
} else {
    Duration::from_secs(5)
};

/// Cases per property: `PHUGOID_FUZZ_CASES`, else `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PHUGOID_FUZZ_CASES")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(default)
}

/// proptest configuration of a fuzz property: `cases` cases, no regression files written,
/// few shrink steps (a shrink step reruns a case that may be slow).
/// The proptest configuration: `cases` cases, no persistence files, and a fixed seed so
/// that `cargo test` (CI) is deterministic; `PHUGOID_FUZZ_SEED=N` picks another seed (long
/// runs), `PHUGOID_FUZZ_SEED=random` a fresh one.
pub fn config(cases: u32) -> Config {
    use proptest::test_runner::RngSeed;
    let rng_seed = match std::env::var("PHUGOID_FUZZ_SEED")
        .ok()
        .as_deref()
        .map(str::trim)
    {
        Some("random") => RngSeed::Random,
        Some(v) => v.parse().map_or(RngSeed::Fixed(20261216), RngSeed::Fixed),
        None => RngSeed::Fixed(20261216),
    };
    Config {
        cases,
        failure_persistence: None,
        max_shrink_iters: 256,
        rng_seed,
        ..Config::default()
    }
}

/// Run `f` on its own thread: its result, a failure if it panicked (with the message) or
/// if it did not finish within [`CASE_LIMIT`] (the thread is then left behind; the test
/// fails and the process ends with it).
pub fn within<T: Send + 'static>(
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> Result<T, TestCaseError> {
    let (tx, rx) = mpsc::channel();
    let start = Instant::now();
    let handle = std::thread::Builder::new()
        .stack_size(16 << 20)
        .spawn(move || {
            let _ = tx.send(f());
        })
        .expect("thread");
    match rx.recv_timeout(CASE_LIMIT) {
        Ok(v) => {
            let _ = handle.join();
            Ok(v)
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            let payload = handle.join().err();
            let msg = payload
                .as_ref()
                .and_then(|p| {
                    p.downcast_ref::<String>()
                        .cloned()
                        .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                })
                .unwrap_or_default();
            Err(TestCaseError::fail(format!("{what}: panicked: {msg}")))
        }
        Err(mpsc::RecvTimeoutError::Timeout) => Err(TestCaseError::fail(format!(
            "{what}: no result after {:.1} s (hang?)",
            start.elapsed().as_secs_f64()
        ))),
    }
}

/// Whether the `Debug` text of a result shows a NaN or an infinity (as a number: the text
/// of strings, e.g. a message quoting `-inf`, is skipped).
pub fn shows_nonfinite(debug: &str) -> bool {
    let mut outside = String::with_capacity(debug.len());
    let mut in_string = false;
    let mut escaped = false;
    for c in debug.chars() {
        if in_string {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => in_string = false,
                _ => {}
            }
            continue;
        }
        if c == '"' {
            in_string = true;
            outside.push(' ');
        } else {
            outside.push(c);
        }
    }
    outside
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
        .any(|t| t == "NaN" || t == "inf")
}

/// A check of one `Ok` result: no NaN or infinity unless `warned`.
fn finite_or_warned(what: &str, value: &impl std::fmt::Debug, warned: bool) -> Result<(), String> {
    let text = format!("{value:?}");
    if !warned && shows_nonfinite(&text) {
        let at = text
            .find("NaN")
            .or_else(|| text.find("inf"))
            .unwrap_or_default();
        let lo = text.floor_char_boundary(at.saturating_sub(300));
        let hi = text.ceil_char_boundary((at + 100).min(text.len()));
        return Err(format!(
            "{what}: a NaN or infinity without a warning: …{}…",
            &text[lo..hi]
        ));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Mutated aircraft files
// ---------------------------------------------------------------------------------------

/// The bundled aircraft files the analyses read (the simulate-only NESC files aside).
const FILES: [&str; 8] = [
    "aircraft/a4-skyhawk.toml",
    "aircraft/twin-engine.toml",
    "aircraft/f16.toml",
    "aircraft/m2-f2.toml",
    "aircraft/relaxed-stability-lateral.toml",
    "aircraft/relaxed-stability-longitudinal.toml",
    "aircraft/etkin-vehicle.toml",
    "aircraft/nesc/brick.toml",
];

/// Values a number in a file is replaced by (TOML floats, `nan` and `inf` included).
const SPECIAL: [&str; 14] = [
    "nan", "inf", "-inf", "0", "0.0", "-0.0", "1e308", "-1e308", "1e-310", "1e-300", "1e300", "-1",
    "1e20", "1e-20",
];

/// One edit of an aircraft file.
#[derive(Debug, Clone)]
pub enum Mutation {
    /// Multiply the k-th number of a line by a factor.
    Scale { line: usize, k: usize, factor: f64 },
    /// Replace the k-th number of a line by a special value.
    Replace { line: usize, k: usize, value: usize },
    /// Negate the k-th number of a line.
    Negate { line: usize, k: usize },
    /// Delete a line (a key, a table header, a matrix row).
    Delete { line: usize },
    /// Duplicate a line.
    Duplicate { line: usize },
    /// Cut the text at a byte (rounded down to a character boundary).
    Truncate { at: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let factor = prop_oneof![
        Just(1e300),
        Just(1e-300),
        Just(1e308),
        Just(1e-308),
        Just(1e10),
        Just(1e-10),
        Just(-1.0),
        Just(0.0),
        (-3.0..3.0f64).prop_map(|e| 10f64.powf(e)),
    ];
    prop_oneof![
        4 => (any::<usize>(), 0..8usize, factor).prop_map(|(line, k, factor)| Mutation::Scale {
            line,
            k,
            factor
        }),
        4 => (any::<usize>(), 0..8usize, 0..SPECIAL.len())
            .prop_map(|(line, k, value)| Mutation::Replace { line, k, value }),
        1 => (any::<usize>(), 0..8usize).prop_map(|(line, k)| Mutation::Negate { line, k }),
        1 => any::<usize>().prop_map(|line| Mutation::Delete { line }),
        1 => any::<usize>().prop_map(|line| Mutation::Duplicate { line }),
        1 => any::<usize>().prop_map(|at| Mutation::Truncate { at }),
    ]
}

/// Byte ranges of the numeric literals of a line (outside comments and strings).
fn numbers(line: &str) -> Vec<std::ops::Range<usize>> {
    let b = line.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    let mut in_string = false;
    while i < b.len() {
        let c = b[i];
        if c == b'"' {
            in_string = !in_string;
            i += 1;
            continue;
        }
        if in_string {
            i += 1;
            continue;
        }
        if c == b'#' {
            break;
        }
        let starts = c.is_ascii_digit()
            || ((c == b'-' || c == b'+' || c == b'.')
                && b.get(i + 1).is_some_and(u8::is_ascii_digit));
        let after_word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        if starts && !after_word {
            let s = i;
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit()
                    || matches!(b[i], b'.' | b'e' | b'E' | b'_')
                    || (matches!(b[i], b'-' | b'+') && matches!(b[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            out.push(s..i);
        } else {
            i += 1;
        }
    }
    out
}

/// Apply the mutations to a file's text.
pub fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut truncate = None;
    for m in mutations {
        if lines.is_empty() {
            break;
        }
        let n = lines.len();
        let edit_number =
            |lines: &mut Vec<String>, line: usize, k: usize, f: &dyn Fn(f64) -> String| {
                // The k-th number of the first line at or after `line` that has numbers.
                for off in 0..n {
                    let l = (line % n + off) % n;
                    let ranges = numbers(&lines[l]);
                    if ranges.is_empty() {
                        continue;
                    }
                    let r = ranges[k % ranges.len()].clone();
                    let old: f64 = lines[l][r.clone()].replace('_', "").parse().unwrap_or(1.0);
                    lines[l].replace_range(r, &f(old));
                    return;
                }
            };
        match *m {
            Mutation::Scale { line, k, factor } => {
                edit_number(&mut lines, line, k, &|x| format!("{:e}", x * factor))
            }
            Mutation::Replace { line, k, value } => {
                edit_number(&mut lines, line, k, &|_| SPECIAL[value].to_string())
            }
            Mutation::Negate { line, k } => {
                edit_number(&mut lines, line, k, &|x| format!("{:e}", -x))
            }
            Mutation::Delete { line } => {
                lines.remove(line % n);
            }
            Mutation::Duplicate { line } => {
                let l = lines[line % n].clone();
                lines.insert(line % n, l);
            }
            Mutation::Truncate { at } => truncate = Some(at),
        }
    }
    let mut out = lines.join("\n");
    out.push('\n');
    if let Some(at) = truncate {
        let at = out.floor_char_boundary(at % (out.len() + 1));
        out.truncate(at);
    }
    out
}

/// How a case asks for its models (the options of the analysis commands).
#[derive(Debug, Clone)]
pub struct Run {
    states: usize,
    axes: usize,
    form: usize,
    units: usize,
    /// `--trim "--speed V"` with V in ft/s (the file's default when `Some(None)`).
    trim: Option<Option<f64>>,
    class: usize,
    category: usize,
}

fn run_options() -> impl Strategy<Value = Run> {
    (
        0..StateSet::ALL.len(),
        0..Axes::ALL.len(),
        0..Form::ALL.len(),
        0..3usize,
        prop_oneof![
            3 => Just(None),
            1 => Just(Some(None)),
            1 => prop_oneof![Just(1e-300), Just(1e308), 100.0..1500.0f64, Just(-50.0)].prop_map(|v| Some(Some(v))),
        ],
        0..Class::ALL.len(),
        0..Category::ALL.len(),
    )
        .prop_map(|(states, axes, form, units, trim, class, category)| Run {
            states,
            axes,
            form,
            units,
            trim,
            class,
            category,
        })
}

/// Every analysis of a command-line run on one aircraft text: load, prepare the models,
/// modes, transfer functions (both methods) with Bode and margins, flying qualities. `Err`
/// describes a result with unannounced NaN or infinity.
pub fn analyse_file(path: PathBuf, text: String, run: Run) -> Result<(), String> {
    let name = path.display().to_string();
    let Ok(aircraft) = aircraft::parse(&name, &text) else {
        return Ok(());
    };
    finite_or_warned("aircraft", &aircraft, !aircraft.warnings.is_empty())?;
    let trim = run.trim.map(|speed| TrimRequest {
        speed: speed.map(|v| ValueList::parse(&format!("{v:e}ft/s")).expect("speed")),
        ..Default::default()
    });
    let opts = ModelOptions {
        states: StateSet::ALL[run.states],
        axes: Axes::ALL[run.axes],
        form: Form::ALL[run.form],
        units: [None, Some(UnitSystem::Si), Some(UnitSystem::Imperial)][run.units],
        trim,
    };
    analyse_models(&aircraft, &opts, &run)
}

fn analyse_models(aircraft: &Aircraft, opts: &ModelOptions, run: &Run) -> Result<(), String> {
    let Ok(prepared) = prepare_models(aircraft, opts) else {
        return Ok(());
    };
    let noted = !prepared.notes.is_empty() || !aircraft.warnings.is_empty();
    // The models themselves must be finite: every analysis below refuses non-finite ones.
    for m in &prepared.models {
        finite_or_warned("prepared model", &(&m.a, &m.b), false)?;
    }
    if let Some(t) = &prepared.trim {
        finite_or_warned("trim", t, noted)?;
    }
    for ss in &prepared.models {
        analyse_model(ss)?;
    }
    // Flying qualities as `phugoid flying-qualities` makes them (SI models).
    let si = ModelOptions {
        units: Some(UnitSystem::Si),
        form: Form::Dimensional,
        ..opts.clone()
    };
    if let Ok(prepared) = prepare_models(aircraft, &si) {
        let request = Request {
            mission: Mission {
                standard: Standard::Mil8785C,
                class: Class::ALL[run.class],
                category: Category::ALL[run.category],
                phase: None,
            },
            speed_range: None,
            airspeed_m_s: prepared.airspeed_m_s.or(Some(100.0)),
            alpha_axes_rad: prepared.alpha_axes_rad,
        };
        let e = quality::evaluate(aircraft, &prepared.models, &request);
        finite_or_warned("flying qualities", &e, false)?;
    }
    Ok(())
}

/// Modes, transfer functions (both methods), steady states, Bode and margins of one model,
/// as `phugoid modes` and `phugoid transfer` compute them.
pub fn analyse_model(ss: &StateSpace) -> Result<(), String> {
    if let Ok(a) = phugoid::modes::analyze(ss) {
        finite_or_warned("modes", &a, !a.warnings.is_empty())?;
        let (approx, warns) = phugoid::modes::numerical_approximations(ss, &a);
        finite_or_warned("approximations", &approx, !warns.is_empty())?;
    }
    if ss.inputs.is_empty() {
        return Ok(());
    }
    let inputs: Vec<usize> = (0..ss.inputs.len()).collect();
    let outputs = transfer::state_outputs(ss);
    for method in Method::ALL {
        let opts = Options {
            method: *method,
            ..Options::default()
        };
        let Ok(set) = transfer::transfer_functions(ss, &inputs, &outputs, &opts) else {
            continue;
        };
        let warned = !set.warnings.is_empty();
        finite_or_warned("transfer functions", &set, warned)?;
        for s in &ss.inputs {
            if let Ok(st) = transfer::steady_state(&set, &s.name, 1.0) {
                finite_or_warned("steady state", &st, warned || !st.warnings.is_empty())?;
            }
        }
        let fns: Vec<&transfer::TransferFunction> =
            set.functions.iter().filter(|f| f.gain != 0.0).collect();
        let (lo, hi) = freq::default_range(&fns);
        let Ok(grid) = freq::log_grid(lo, hi, 20) else {
            continue;
        };
        for f in &fns {
            if let Ok(b) = freq::bode(f, &grid) {
                finite_or_warned("bode", &b, warned)?;
            }
            if let Ok(m) = freq::margins(f, 1.0, lo, hi) {
                finite_or_warned("margins", &m, warned)?;
            }
        }
    }
    Ok(())
}

fn file_case() -> impl Strategy<Value = (usize, Vec<Mutation>, Run)> {
    (
        0..FILES.len(),
        proptest::collection::vec(mutation(), 0..4),
        run_options(),
    )
}

proptest! {
    #![proptest_config(config(cases(64)))]

    /// Mutated bundled aircraft files through every analysis of a command-line run.
    #[test]
    fn mutated_aircraft_files((file, mutations, run) in file_case()) {
        let path = repo_path(FILES[file]);
        let text = std::fs::read_to_string(&path).expect("bundled file");
        let mutated = mutate(&text, &mutations);
        let what = format!("{} with {mutations:?}, {run:?}", FILES[file]);
        within(&what, move || analyse_file(path, mutated, run))?
            .map_err(|e| TestCaseError::fail(format!("{what}: {e}")))?;
    }
}

// ---------------------------------------------------------------------------------------
// Random state-space models
// ---------------------------------------------------------------------------------------

/// An entry of a random matrix: ordinary, tiny, huge, subnormal or not finite.
fn entry() -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => -10.0..10.0f64,
        3 => Just(0.0),
        1 => Just(1e308),
        1 => Just(-1e308),
        1 => Just(1e-310),
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(1e300),
        1 => Just(1e-300),
        1 => (-300.0..300.0f64).prop_map(|e| 10f64.powf(e)),
    ]
}

/// Structure of a random A.
#[derive(Debug, Clone)]
pub enum Shape {
    /// Entries drawn independently.
    Dense(Vec<f64>),
    /// A Jordan block of λ (defective), similarity-transformed by a random matrix.
    Jordan { lambda: f64, t: Vec<f64> },
    /// Repeated eigenvalues: diag of a few values repeated, transformed.
    Repeated { values: Vec<f64>, t: Vec<f64> },
    /// Companion matrix of (s + a)^n: all roots equal, maximally defective.
    Companion { a: f64 },
}

fn shape(n: usize) -> impl Strategy<Value = Shape> {
    let nn = n * n;
    prop_oneof![
        4 => proptest::collection::vec(entry(), nn).prop_map(Shape::Dense),
        1 => (entry(), proptest::collection::vec(-2.0..2.0f64, nn))
            .prop_map(|(lambda, t)| Shape::Jordan { lambda, t }),
        1 => (proptest::collection::vec(prop_oneof![Just(-1.0), Just(0.0), Just(2.0), entry()], 1..3),
              proptest::collection::vec(-2.0..2.0f64, nn))
            .prop_map(|(values, t)| Shape::Repeated { values, t }),
        1 => prop_oneof![Just(1.0), Just(0.0), Just(1e-3), Just(1e3), entry()]
            .prop_map(|a| Shape::Companion { a }),
    ]
}

/// T with a dominant diagonal, so that T⁻¹ exists (LU of a random T is used).
fn transform(n: usize, t: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let t = DMatrix::from_fn(n, n, |i, j| {
        t[i * n + j] + if i == j { 3.0 * n as f64 } else { 0.0 }
    });
    let inv = t
        .clone()
        .try_inverse()
        .unwrap_or_else(|| DMatrix::identity(n, n));
    (t, inv)
}

/// The A matrix of a shape.
pub fn matrix(n: usize, s: &Shape) -> DMatrix<f64> {
    match s {
        Shape::Dense(v) => DMatrix::from_row_slice(n, n, v),
        Shape::Jordan { lambda, t } => {
            let j = DMatrix::from_fn(n, n, |i, k| {
                if i == k {
                    *lambda
                } else if k == i + 1 {
                    1.0
                } else {
                    0.0
                }
            });
            let (t, inv) = transform(n, t);
            &t * j * inv
        }
        Shape::Repeated { values, t } => {
            let d = DMatrix::from_fn(n, n, |i, k| {
                if i == k {
                    values[i % values.len()]
                } else {
                    0.0
                }
            });
            let (t, inv) = transform(n, t);
            &t * d * inv
        }
        Shape::Companion { a } => {
            // Coefficients of (s + a)^n: binomial(n, k) a^k.
            let mut c = vec![1.0];
            for _ in 0..n {
                let mut next = vec![0.0; c.len() + 1];
                for (k, ck) in c.iter().enumerate() {
                    next[k] += ck;
                    next[k + 1] += ck * a;
                }
                c = next;
            }
            DMatrix::from_fn(n, n, |i, k| {
                if i + 1 == k {
                    1.0
                } else if i == n - 1 {
                    -c[n - k]
                } else {
                    0.0
                }
            })
        }
    }
}

/// A state-space model with `n` states named x1…xn and `b.len() / n` inputs.
pub fn model(a: DMatrix<f64>, n: usize, b: &[f64]) -> StateSpace {
    let m = b.len() / n;
    StateSpace {
        name: "fuzz".to_string(),
        states: (1..=n)
            .map(|i| Signal::new(&format!("x{i}"), "1"))
            .collect(),
        inputs: (1..=m)
            .map(|j| Signal::new(&format!("u{j}"), "1"))
            .collect(),
        a,
        b: DMatrix::from_row_slice(n, m, &b[..n * m]),
        time_unit: "s".to_string(),
        outputs: Vec::new(),
    }
}

fn model_case() -> impl Strategy<Value = (usize, Shape, Vec<f64>)> {
    (1..=12usize, 0..=3usize)
        .prop_flat_map(|(n, m)| (Just(n), shape(n), proptest::collection::vec(entry(), n * m)))
}

/// Eigen-solver, modes, transfer functions, Bode and margins of one model.
pub fn analyse_state_space(ss: StateSpace) -> Result<(), String> {
    if let Ok(v) = phugoid::eigen::eigenvalues(&ss.a) {
        finite_or_warned("eigenvalues", &v, false)?;
    }
    if let Ok(e) = phugoid::eigen::eigen(&ss.a) {
        finite_or_warned("eigen", &e, false)?;
    }
    analyse_model(&ss)
}

proptest! {
    #![proptest_config(config(cases(128)))]

    /// Random models with extreme, non-finite, defective and repeated structure.
    #[test]
    fn random_state_space_models((n, s, b) in model_case()) {
        let a = matrix(n, &s);
        let ss = model(a, n, &b);
        let what = format!("A = {:?}, B = {:?}", ss.a.as_slice(), ss.b.as_slice());
        within(&what.clone(), move || analyse_state_space(ss))?
            .map_err(|e| TestCaseError::fail(format!("{what}: {e}")))?;
    }
}

// ---------------------------------------------------------------------------------------
// Regressions
// ---------------------------------------------------------------------------------------

/// Issue #12, defect 4: `phugoid transfer` on a state-space file with entries near 1e308
/// never finished (the state balancing of the zeros looped on an infinite row sum).
#[test]
fn transfer_of_a_state_space_file_near_1e308_finishes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("huge.toml");
    std::fs::write(
        &path,
        "name = \"huge\"\nunits = \"si\"\n\n[state_space.longitudinal]\n\
         states = [\"u\", \"alpha\", \"q\", \"theta\"]\n\
         state_units = [\"m/s\", \"rad\", \"rad/s\", \"rad\"]\n\
         inputs = [\"elevator\"]\ninput_units = [\"rad\"]\n\
         A = [[1e308, 1e308, 0.0, -9.8], [1e308, -1e308, 1.0, 0.0], [0.0, 1e308, -1.0, 0.0], \
         [0.0, 0.0, 1.0, 0.0]]\nB = [[1e308], [1e308], [-1e308], [0.0]]\n",
    )
    .expect("write");
    let file = path.display().to_string();
    let out = assert_cmd::Command::cargo_bin("phugoid")
        .expect("binary")
        .args(["transfer", &file])
        .timeout(Duration::from_secs(20))
        .output()
        .expect("runs");
    let code = out.status.code();
    assert!(
        matches!(code, Some(0..=2)),
        "exit {code:?} (killed by the timeout?), stderr {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Found by the fuzz harness: the A-4 with `CD = 3e306` loaded, and its global nonlinear
/// model carried an infinite reference thrust and throttle into every trim. (File values
/// are now bounded by 1e300; C_D = 1e300 on a wing of 1e10 ft² still overflows q̄S C_T.)
#[test]
fn an_overflowing_reference_thrust_is_refused_on_load() {
    let path = repo_path("aircraft/a4-skyhawk.toml");
    let text = std::fs::read_to_string(&path).expect("bundled file");
    assert!(text.contains("CD = 0.03\n"));
    let text = text
        .replace("CD = 0.03\n", "CD = 1e300\n")
        .replacen("wing_area = 260.0", "wing_area = 1e10", 1)
        .replacen("weight = 17578.0", "weight = 6.7607692e11", 1); // the same C_W
    let err = aircraft::parse(&path.display().to_string(), &text)
        .expect_err("an infinite reference thrust")
        .to_string();
    assert!(err.contains("beyond the range"), "{err}");
}

/// Found by the fuzz harness: the A-4 with `Cl_p = -2.6e307` gave a lateral model of NaNs
/// (L_p overflows); the linear models of a condition are now checked as a whole. (File
/// values are now bounded by 1e300: C_lp = −1e300 with a span of 1e100 ft overflows L_p.)
#[test]
fn an_overflowing_linear_model_is_refused() {
    let path = repo_path("aircraft/a4-skyhawk.toml");
    let text = std::fs::read_to_string(&path).expect("bundled file");
    let text = text.replacen("Cl_p = -0.26", "Cl_p = -1e300", 1).replacen(
        "span = 27.5",
        "span = 1e100",
        1,
    );
    let ac = aircraft::parse(&path.display().to_string(), &text).expect("loads");
    let err = prepare_models(&ac, &ModelOptions::default()).expect_err("NaN model");
    assert!(
        matches!(
            err,
            phugoid::flight_condition::ConditionError::NonFinite { .. }
        ),
        "{err}"
    );
}

/// Found by the fuzz harness: the NESC brick with `mass = 1e308` (slug) loaded with an
/// infinite mass in kg.
#[test]
fn a_value_whose_conversion_overflows_is_refused() {
    let path = repo_path("aircraft/nesc/brick.toml");
    let text = std::fs::read_to_string(&path).expect("bundled file");
    let mutated = mutate(
        &text,
        &[Mutation::Replace {
            line: 12084244087049096225,
            k: 0,
            value: 6,
        }],
    );
    assert_ne!(mutated, text);
    let err = aircraft::parse(&path.display().to_string(), &mutated)
        .expect_err("1e308 slug is infinite in kg")
        .to_string();
    assert!(err.contains("out of range"), "{err}");
}

/// Found by the fuzz harness: a derivative of the A-4 scaled by 1e-300, non-dimensional
/// form: the margins of β/δr had a phase crossover refined onto ω = 0 with a gain margin of
/// +inf dB.
#[test]
fn margins_have_no_crossover_at_zero_frequency() {
    let path = repo_path("aircraft/a4-skyhawk.toml");
    let text = std::fs::read_to_string(&path).expect("bundled file");
    let m = [Mutation::Scale {
        line: 8556612586247613252,
        k: 0,
        factor: 1e-300,
    }];
    let run = Run {
        states: 0,
        axes: 0,
        form: 1,
        units: 0,
        trim: None,
        class: 0,
        category: 0,
    };
    analyse_file(path, mutate(&text, &m), run).unwrap();
}

/// Found by the fuzz harness: the A-4 with `CL_alpha = 0` had n/α ≤ 0 and short-period
/// frequency bounds "1 – NaN (at this n/α)".
#[test]
fn short_period_frequency_bounds_need_a_positive_n_alpha() {
    let path = repo_path("aircraft/a4-skyhawk.toml");
    let text = std::fs::read_to_string(&path).expect("bundled file");
    let text = text.replacen("CL_alpha = 3.45", "CL_alpha = 0", 1);
    let run = Run {
        states: 1,
        axes: 0,
        form: 0,
        units: 0,
        trim: None,
        class: 0,
        category: 0,
    };
    analyse_file(path, text, run).unwrap();
}

/// Found by the fuzz harness: the F-16 with `gravity = 1e-310` loaded with an infinite
/// mass W/g.
#[test]
fn a_subnormal_gravity_is_refused() {
    let path = repo_path("aircraft/f16.toml");
    let text = std::fs::read_to_string(&path).expect("bundled file");
    let text = text.replacen("gravity = 32.17 ", "gravity = 1e-310 ", 1);
    let err = aircraft::parse(&path.display().to_string(), &text)
        .expect_err("an infinite mass")
        .to_string();
    assert!(err.contains("beyond the range"), "{err}");
}

/// Found by the fuzz harness: subnormal poles put the default frequency range over 320
/// decades, and the margins took seconds on a million-point grid (the 5 s case limit).
#[test]
fn margins_over_hundreds_of_decades_are_quick() {
    let a = DMatrix::from_row_slice(
        3,
        3,
        &[
            9.9988339762016e-311,
            -5.920458055e-314,
            8.249652095e-315,
            -1.974096560051e-311,
            -2.34282495363e-313,
            1.3966790255664e-311,
            -3.4762081694e-313,
            -1.76503641571e-312,
            1.00245942733347e-310,
        ],
    );
    let ss = model(a, 3, &[1e308, 0.0, -7.119701579910414]);
    within("subnormal poles", move || analyse_state_space(ss))
        .expect("within the case limit")
        .unwrap();
}

/// Found by the fuzz harness: a 12-state chain of integrators with inputs of 4e79 and
/// 1.6e191 had |g(jω)|² = num/den overflow while num and den were finite: Bode +inf dB.
#[test]
fn bode_magnitude_of_a_huge_gain_is_finite() {
    let mut b = vec![0.0; 12];
    b[0] = 4.4650154892167995e79;
    b[1] = -5.737235425499333;
    b[2] = 1e-310;
    b[9] = -3.0726424703424686;
    b[10] = 1.599356091176866e191;
    let ss = model(matrix(12, &Shape::Companion { a: 0.0 }), 12, &b);
    within("huge gain", move || analyse_state_space(ss))
        .expect("within the case limit")
        .unwrap();
}
