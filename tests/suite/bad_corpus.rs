//! The bad-input corpus (issue #12): every case of tests/bad/corpus/cases.toml run against the
//! built binary. Each case states the exit code and the stderr fragments that matter (the
//! key or flag named, file:line:column); on top of those, for every case: no panic, nothing on
//! stdout when the run fails, no input modified, and an end within the case's timeout.
//! All failures are collected and reported together. Cases marked `known_defect` are listed,
//! not run. See tests/bad/corpus/README.md.

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use crate::common::repo_path;
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    case: Vec<Case>,
}

#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct Case {
    /// Unique name, shown in failures.
    id: String,
    /// Arguments after the binary. `PROJECT/` stands for the repository root; `{long_name}`
    /// for 5000 × `a`, `{long_path}` for 30 components of 200 × `d`.
    args: Vec<String>,
    /// Expected exit code.
    exit: i32,
    /// Fragments that stderr must contain.
    #[serde(default)]
    stderr: Vec<String>,
    /// Fragments that stderr must not contain.
    #[serde(default)]
    stderr_lacks: Vec<String>,
    /// Fragments that stdout must not contain (`\u001b`: no raw escape sequences).
    #[serde(default)]
    stdout_lacks: Vec<String>,
    /// Whether stdout must be empty (default: when `exit` is not 0).
    stdout_empty: Option<bool>,
    /// A file (same placeholders) fed on stdin.
    stdin: Option<String>,
    /// Files to generate in the working directory before the run (see `generate`).
    #[serde(default)]
    generate: Vec<String>,
    /// Set-up steps: `chmod000:FILE`, `copy:FROM:TO`, `symlink:TARGET:LINK`.
    #[serde(default)]
    setup: Vec<String>,
    /// Files that must be unchanged besides the existing files named in `args`.
    #[serde(default)]
    unchanged: Vec<String>,
    /// Files that must not exist after the run.
    #[serde(default)]
    absent: Vec<String>,
    /// Skip when running as root (permission cases).
    #[serde(default)]
    skip_if_root: bool,
    /// Why the current binary does not meet the expectation: listed, not run.
    known_defect: Option<String>,
    /// Why the case is too slow for a dev-build `cargo test`: listed, run only with
    /// PHUGOID_SLOW_CORPUS=1.
    slow: Option<String>,
    /// Seconds before the run counts as hung (default 20).
    timeout_s: Option<u64>,
    /// Why this expectation (free text, for the reader).
    #[allow(dead_code)]
    note: Option<String>,
}

const DEFAULT_TIMEOUT_S: u64 = 20;
const THREADS: usize = 4;

fn load() -> Vec<Case> {
    let path = repo_path("tests/bad/corpus/cases.toml");
    let text = std::fs::read_to_string(&path).expect("cases.toml");
    let table: Table = toml::from_str(&text).expect("cases.toml parses");
    table.case
}

/// The corpus input files copied into a fresh directory (the working directory of every
/// case), and the repository's aircraft/ copied under `project/` (what `PROJECT/` names), so
/// that a defect that writes over an input cannot damage the repository.
fn working_copy() -> tempfile::TempDir {
    let dir = tempfile::Builder::new()
        .prefix("phugoid-bad-corpus")
        .tempdir()
        .expect("temp dir");
    for entry in std::fs::read_dir(repo_path("tests/bad/corpus")).expect("corpus dir") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml")
            && path.file_name().is_some_and(|n| n != "cases.toml")
        {
            std::fs::copy(&path, dir.path().join(path.file_name().unwrap())).expect("copy");
        }
    }
    copy_tree(&repo_path("aircraft"), &dir.path().join("project/aircraft"));
    dir
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for entry in std::fs::read_dir(from).expect("read dir") {
        let entry = entry.expect("entry");
        let target = to.join(entry.file_name());
        if entry.file_type().expect("type").is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).expect("copy");
        }
    }
}

/// An argument with its placeholders replaced, relative to the working directory.
fn expand(arg: &str) -> String {
    arg.replace("PROJECT/", "project/")
        .replace("{long_name}", &"a".repeat(5000))
        .replace("{long_path}", &vec!["d".repeat(200); 30].join("/"))
}

/// A deterministic generator (splitmix64) for the generated state-space models.
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Generate one of the large inputs in `dir` (once): `ss_N` (an N-state model with uniform
/// random entries in [−1, 1]), `big50mb_comments` (the A-4 with 50 MB of comments),
/// `big50mb_string` (the A-4 with a 50 MB description).
fn generate(dir: &Path, name: &str) -> Result<(), String> {
    let path = dir.join(format!("{name}.toml"));
    if path.exists() {
        return Ok(());
    }
    let text = if let Some(n) = name.strip_prefix("ss_") {
        let n: usize = n.parse().map_err(|_| format!("bad generator {name}"))?;
        let mut r = SplitMix(n as u64);
        let list = |f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>().join(", ");
        let mut s = String::from("name = \"ss\"\nunits = \"imperial\"\n[state_space.m]\n");
        s += &format!("states = [{}]\n", list(&|i| format!("\"x{i}\"")));
        s += &format!("state_units = [{}]\n", list(&|_| "\"rad\"".to_string()));
        s += "inputs = [\"elevator\"]\ninput_units = [\"rad\"]\n";
        let rows: Vec<String> = (0..n)
            .map(|_| {
                let row: Vec<String> = (0..n).map(|_| format!("{:?}", r.uniform())).collect();
                format!("[{}]", row.join(", "))
            })
            .collect();
        s += &format!("A = [{}]\n", rows.join(",\n"));
        let b: Vec<String> = (0..n).map(|_| format!("[{:?}]", r.uniform())).collect();
        s += &format!("B = [{}]\n", b.join(",\n"));
        s
    } else {
        let base = std::fs::read_to_string(dir.join("project/aircraft/a4-skyhawk.toml"))
            .map_err(|e| e.to_string())?;
        match name {
            "big50mb_comments" => {
                let line = format!("# {}\n", "x".repeat(77));
                base + &line.repeat(50_000_000 / line.len())
            }
            "big50mb_string" => {
                // The top-level description only (the laws have descriptions too).
                let mut done = false;
                base.lines()
                    .map(|l| {
                        if !done && l.starts_with("description =") {
                            done = true;
                            format!("description = \"{}\"\n", "x".repeat(50_000_000))
                        } else {
                            format!("{l}\n")
                        }
                    })
                    .collect()
            }
            _ => return Err(format!("unknown generator {name}")),
        }
    };
    std::fs::write(&path, text).map_err(|e| e.to_string())
}

fn setup(dir: &Path, step: &str) -> Result<(), String> {
    let parts: Vec<&str> = step.split(':').collect();
    let p = |s: &str| dir.join(expand(s));
    match parts.as_slice() {
        ["chmod000", file] => {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(p(file), std::fs::Permissions::from_mode(0o000))
                .map_err(|e| format!("{step}: {e}"))
        }
        ["copy", from, to] => std::fs::copy(p(from), p(to))
            .map(|_| ())
            .map_err(|e| format!("{step}: {e}")),
        ["symlink", target, link] => {
            std::os::unix::fs::symlink(p(target), p(link)).map_err(|e| format!("{step}: {e}"))
        }
        _ => Err(format!("unknown set-up step `{step}`")),
    }
}

fn hash_file(path: &Path) -> Option<u64> {
    let meta = std::fs::metadata(path).ok()?;
    if !meta.is_file() {
        return None;
    }
    let bytes = std::fs::read(path).ok()?;
    let mut h = DefaultHasher::new();
    bytes.hash(&mut h);
    Some(h.finish())
}

/// The files a case must leave as they were: every existing regular file named by an
/// argument (or after `=` in one), the stdin file and the case's `unchanged` list.
fn watched(dir: &Path, case: &Case) -> Vec<(PathBuf, u64)> {
    let mut names: Vec<String> = Vec::new();
    for a in &case.args {
        let a = expand(a);
        if let Some((_, v)) = a.split_once('=') {
            names.push(v.to_string());
        }
        names.push(a);
    }
    names.extend(case.stdin.iter().map(|s| expand(s)));
    names.extend(case.unchanged.iter().map(|s| expand(s)));
    let mut out = Vec::new();
    for n in names {
        if n.starts_with("/dev/") || n.len() > 255 {
            continue;
        }
        let path = dir.join(&n);
        if let Some(h) = hash_file(&path) {
            out.push((path, h));
        }
    }
    out
}

fn is_root() -> bool {
    // SAFETY: geteuid has no preconditions.
    unsafe { libc::geteuid() == 0 }
}

/// Run one case: the list of what went wrong (empty when it passed).
fn run_case(dir: &Path, case: &Case) -> Vec<String> {
    let mut problems = Vec::new();
    for s in &case.setup {
        if let Err(e) = setup(dir, s) {
            return vec![format!("set-up: {e}")];
        }
    }
    let before = watched(dir, case);
    let timeout = Duration::from_secs(case.timeout_s.unwrap_or(DEFAULT_TIMEOUT_S));
    let mut cmd = assert_cmd::Command::cargo_bin("phugoid").expect("binary");
    cmd.current_dir(dir)
        .args(case.args.iter().map(|a| expand(a)))
        .env_remove("RUST_BACKTRACE")
        .timeout(timeout);
    if let Some(stdin) = &case.stdin {
        match std::fs::read(dir.join(expand(stdin))) {
            Ok(bytes) => {
                cmd.write_stdin(bytes);
            }
            Err(e) => return vec![format!("stdin {stdin}: {e}")],
        }
    }
    let start = Instant::now();
    let out = match cmd.output() {
        Ok(out) => out,
        Err(e) => return vec![format!("cannot run: {e}")],
    };
    let elapsed = start.elapsed();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let code = out.status.code();
    if code.is_none() && elapsed >= timeout {
        problems.push(format!("hung: killed after {} s", timeout.as_secs()));
    } else if code != Some(case.exit) {
        problems.push(format!("exit {code:?}, expected {}", case.exit));
    }
    for bad in ["panicked", "RUST_BACKTRACE"] {
        if stderr.contains(bad) {
            problems.push(format!("panic text `{bad}` in stderr"));
        }
    }
    for want in &case.stderr {
        if !stderr.contains(want.as_str()) {
            problems.push(format!("stderr lacks `{want}`"));
        }
    }
    for unwanted in &case.stderr_lacks {
        if stderr.contains(unwanted.as_str()) {
            problems.push(format!("stderr contains `{unwanted}`"));
        }
    }
    for unwanted in &case.stdout_lacks {
        if stdout.contains(unwanted.as_str()) {
            problems.push(format!("stdout contains {unwanted:?}"));
        }
    }
    if case.stdout_empty.unwrap_or(case.exit != 0) && !out.stdout.is_empty() {
        let head: String = stdout.chars().take(200).collect();
        problems.push(format!(
            "stdout not empty ({} bytes): {head}",
            out.stdout.len()
        ));
    }
    for (path, h) in before {
        if hash_file(&path) != Some(h) {
            problems.push(format!("input modified: {}", path.display()));
        }
    }
    for a in &case.absent {
        if dir.join(expand(a)).symlink_metadata().is_ok() {
            problems.push(format!("{a} exists after the run"));
        }
    }
    if !problems.is_empty() {
        let head: String = stderr.chars().take(600).collect();
        problems.push(format!("stderr was:\n{head}"));
    }
    problems
}

#[test]
fn every_bad_input_gets_the_expected_outcome() {
    let cases = load();
    let mut ids = std::collections::HashSet::new();
    for c in &cases {
        assert!(ids.insert(c.id.clone()), "duplicate case id {}", c.id);
    }
    let dir = working_copy();
    let root = is_root();
    let run_slow = std::env::var_os("PHUGOID_SLOW_CORPUS").is_some();
    let (known, runnable): (Vec<&Case>, Vec<&Case>) =
        cases.iter().partition(|c| c.known_defect.is_some());
    let skip = |c: &Case| (c.skip_if_root && root) || (c.slow.is_some() && !run_slow);
    let skipped: Vec<&&Case> = runnable.iter().filter(|c| skip(c)).collect();
    let to_run: Vec<&&Case> = runnable.iter().filter(|c| !skip(c)).collect();

    // Generated inputs are made before the runs start: cases sharing one run in parallel.
    let mut generate_failures = Vec::new();
    for case in &to_run {
        for g in &case.generate {
            if let Err(e) = generate(dir.path(), g) {
                generate_failures.push((case.id.clone(), vec![format!("generate: {e}")]));
            }
        }
    }

    let next = AtomicUsize::new(0);
    let failures: Mutex<Vec<(String, Vec<String>)>> = Mutex::new(generate_failures);
    let slow: Mutex<Vec<(String, f64)>> = Mutex::new(Vec::new());
    let start = Instant::now();
    std::thread::scope(|s| {
        for _ in 0..THREADS {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    let Some(case) = to_run.get(i) else { break };
                    let t = Instant::now();
                    let problems = run_case(dir.path(), case);
                    let secs = t.elapsed().as_secs_f64();
                    if secs > 5.0 {
                        slow.lock().unwrap().push((case.id.clone(), secs));
                    }
                    if !problems.is_empty() {
                        failures.lock().unwrap().push((case.id.clone(), problems));
                    }
                }
            });
        }
    });
    let total = start.elapsed().as_secs_f64();

    eprintln!(
        "bad corpus: {} cases, {} run in {total:.1} s, {} known defects, {} skipped",
        cases.len(),
        to_run.len(),
        known.len(),
        skipped.len()
    );
    for c in &known {
        eprintln!(
            "  known defect {}: {}",
            c.id,
            c.known_defect.as_deref().unwrap_or("")
        );
    }
    for c in &skipped {
        match &c.slow {
            Some(why) if !run_slow => eprintln!("  skipped (slow: {why}) {}", c.id),
            _ => eprintln!("  skipped (running as root) {}", c.id),
        }
    }
    for (id, secs) in slow.lock().unwrap().iter() {
        eprintln!("  slow: {id} {secs:.1} s");
    }
    let mut failures = failures.into_inner().unwrap();
    failures.sort();
    if !failures.is_empty() {
        let mut report = format!("{} of {} cases failed:\n", failures.len(), to_run.len());
        for (id, problems) in &failures {
            report += &format!("\n== {id}\n");
            for p in problems {
                report += &format!("   {p}\n");
            }
        }
        panic!("{report}");
    }
}
