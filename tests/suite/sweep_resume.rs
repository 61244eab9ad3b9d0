//! `phugoid sweep` interrupted and resumed (issue #18): SIGINT/SIGTERM leave whole rows in
//! order and exit 128 + signal; `--resume FILE` completes a truncated file (after k rows,
//! mid-line, inside the header, a shard) to the bytes of an uninterrupted run, and refuses
//! the file of another sweep or format with exit code 2, leaving it as it was.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::{repo_path, run};

/// 2 × 31 = 62 rows: four blocks of 16, the last one short.
fn args(format: &str, extra: &[&str]) -> Vec<String> {
    let mut a: Vec<String> = [
        "sweep",
        "aircraft/f16.toml",
        "--over",
        "altitude=0,10000ft",
        "--over",
        "speed=300..900ft/s:20ft/s",
        "--format",
        format,
    ]
    .map(String::from)
    .to_vec();
    a.extend(extra.iter().map(|s| s.to_string()));
    a
}

fn run_owned(args: &[String]) -> (i32, String, String) {
    run(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

fn resume(format: &str, file: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut a = args(format, extra);
    a.extend(["--resume".to_string(), file.display().to_string()]);
    run_owned(&a)
}

/// The first `k` rows of `full` (after `header_lines` lines), and `cut` bytes of the next.
fn truncated(full: &str, header_lines: usize, k: usize, cut: usize) -> String {
    let lines: Vec<&str> = full.split_inclusive('\n').collect();
    let mut s: String = lines[..header_lines + k].concat();
    if let Some(next) = lines.get(header_lines + k) {
        s.push_str(&next[..cut.min(next.len() - 1)]);
    }
    s
}

#[test]
fn a_truncated_file_resumes_to_the_bytes_of_one_run() {
    let dir = tempfile::tempdir().unwrap();
    for format in ["csv", "jsonl"] {
        let (c, full, e) = run_owned(&args(format, &[]));
        assert_eq!(c, 0, "{e}");
        let header = usize::from(format == "csv");
        assert_eq!(full.lines().count(), 62 + header);
        let file = dir.path().join(format!("out.{format}"));
        // Rows kept × bytes of the next row (a run killed mid-write).
        for (k, cut) in [
            (0, 0),
            (0, 7),
            (1, 0),
            (15, 3),
            (16, 0),
            (16, 40),
            (37, 9),
            (62, 0),
        ] {
            std::fs::write(&file, truncated(&full, header, k, cut)).unwrap();
            let (c, out, e) = resume(format, &file, &[]);
            assert_eq!(c, 0, "{format} k={k} cut={cut}: {e}");
            assert!(out.is_empty(), "rows go to the file, not stdout");
            let got = std::fs::read_to_string(&file).unwrap();
            assert!(
                got == full,
                "{format} k={k} cut={cut}: resumed file differs"
            );
        }
        // An empty file, and one that stops inside the CSV header.
        for keep in [0, 5] {
            let keep = if format == "jsonl" { 0 } else { keep };
            std::fs::write(&file, &full[..keep]).unwrap();
            let (c, _, e) = resume(format, &file, &["--jobs", "2"]);
            assert_eq!(c, 0, "{e}");
            assert!(
                std::fs::read_to_string(&file).unwrap() == full,
                "{format} {keep}"
            );
        }
    }
}

#[test]
fn a_truncated_shard_resumes_and_merges() {
    let dir = tempfile::tempdir().unwrap();
    let (c, full, e) = run_owned(&args("csv", &["--shard", "2/3"]));
    assert_eq!(c, 0, "{e}");
    // Shard line, header, then rows 16..32 (row 16 starts the shard).
    assert!(full.lines().nth(2).unwrap().starts_with("16,"), "{full}");
    let file = dir.path().join("part2.csv");
    std::fs::write(&file, truncated(&full, 2, 5, 11)).unwrap();
    let (c, _, e) = resume("csv", &file, &["--shard", "2/3"]);
    assert_eq!(c, 0, "{e}");
    assert_eq!(std::fs::read_to_string(&file).unwrap(), full);
    // The same file is not shard 1/3 (its shard line says 2/3).
    std::fs::write(&file, truncated(&full, 2, 5, 11)).unwrap();
    let before = std::fs::read(&file).unwrap();
    let (c, _, e) = resume("csv", &file, &["--shard", "1/3"]);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("shard line is not this sweep's shard"), "{e}");
    assert_eq!(std::fs::read(&file).unwrap(), before);
}

#[test]
fn resume_refuses_the_file_of_another_sweep_and_leaves_it() {
    let dir = tempfile::tempdir().unwrap();
    let (_, csv, _) = run_owned(&args("csv", &[]));
    let (_, jsonl, _) = run_owned(&args("jsonl", &[]));
    let file = dir.path().join("other");
    let cases: [(&str, String, Vec<&str>, &str); 6] = [
        // Another format.
        ("jsonl", truncated(&csv, 1, 20, 5), vec![], "not JSON Lines"),
        (
            "csv",
            truncated(&jsonl, 0, 20, 5),
            vec![],
            "JSON Lines, not CSV",
        ),
        // Other columns (another analysis).
        (
            "csv",
            truncated(&csv, 1, 20, 5),
            vec!["--analysis", "trim"],
            "first line is not",
        ),
        // The same conditions, computed otherwise (rows 32..40 are computed again).
        (
            "jsonl",
            truncated(&jsonl, 0, 40, 5),
            vec!["--trim", "--gamma 1deg"],
            "row 32 differs",
        ),
        // More rows than the sweep has.
        (
            "csv",
            format!("{csv}{}\n", csv.lines().last().unwrap()),
            vec![],
            "more rows than",
        ),
        // Another file altogether.
        (
            "csv",
            "name,value\n1,2\n".to_string(),
            vec![],
            "first line is not",
        ),
    ];
    for (format, text, extra, why) in cases {
        std::fs::write(&file, &text).unwrap();
        let (c, _, e) = resume(format, &file, &extra);
        assert_eq!(c, 2, "{why}: {e}");
        assert!(e.contains(why), "expected `{why}` in: {e}");
        assert_eq!(std::fs::read_to_string(&file).unwrap(), text, "{why}");
    }
    // Rows of other conditions: the same axes with another second altitude.
    std::fs::write(&file, truncated(&jsonl, 0, 40, 5)).unwrap();
    let mut other = args("jsonl", &[]);
    other[3] = "altitude=0,12000ft".into();
    other.extend(["--resume".into(), file.display().to_string()]);
    let (c, _, e) = run_owned(&other);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("line 32 is not row 31 of this sweep"), "{e}");
    // No file, a table, -o elsewhere.
    let missing = dir.path().join("missing.csv");
    let (c, _, e) = resume("csv", &missing, &[]);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("cannot read it"), "{e}");
    let (c, _, e) = resume("table", &file, &[]);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("--resume continues a streamed sweep"), "{e}");
    let elsewhere = dir.path().join("x.csv").display().to_string();
    let mut a = vec!["-o".to_string(), elsewhere];
    a.extend(args("jsonl", &["--resume", &file.display().to_string()]));
    let (c, _, e) = run_owned(&a);
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("give no -o"), "{e}");
}

/// A sweep of 30,001 × 31 = 930,031 rows: minutes of work, interrupted after its first rows.
fn long_sweep(format: &str) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_phugoid"));
    cmd.current_dir(repo_path("")).args([
        "sweep",
        "aircraft/f16.toml",
        "--over",
        "altitude=0..30000ft:1ft",
        "--over",
        "speed=300..900ft/s:20ft/s",
        "--jobs",
        "1",
        "--format",
        format,
    ]);
    cmd
}

/// Wait for the child to exit (killing it after a minute, so a broken stop cannot hang
/// the tests): its exit code.
fn wait(child: &mut std::process::Child) -> Option<i32> {
    let t0 = Instant::now();
    loop {
        if let Some(s) = child.try_wait().unwrap() {
            return s.code();
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The first rows of the long sweep: the same conditions as its first 93 rows (altitudes
/// 0, 1, 2 ft), in the same blocks, so the same bytes.
fn first_rows(format: &str) -> String {
    let (c, out, e) = run(&[
        "sweep",
        "aircraft/f16.toml",
        "--over",
        "altitude=0..2ft:1ft",
        "--over",
        "speed=300..900ft/s:20ft/s",
        "--format",
        format,
    ]);
    assert_eq!(c, 0, "{e}");
    out
}

#[test]
fn sigint_writes_the_rows_done_renames_the_file_and_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("long.csv");
    let mut child = long_sweep("csv")
        .arg("-o")
        .arg(&target)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The rows go to a temporary file beside the target until the end: interrupt once the
    // first buffer of rows has reached it.
    let t0 = Instant::now();
    while !std::fs::read_dir(dir.path()).unwrap().any(|e| {
        let e = e.unwrap();
        e.file_name().to_string_lossy().ends_with(".tmp") && e.metadata().unwrap().len() > 0
    }) {
        assert!(t0.elapsed() < Duration::from_secs(60), "no rows after 60 s");
        std::thread::sleep(Duration::from_millis(10));
    }
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let code = wait(&mut child);
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert_eq!(code, Some(130), "{err}");
    let text = std::fs::read_to_string(&target).expect("the partial file is in place");
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["long.csv"], "no temporary file is left");
    assert!(text.ends_with('\n'), "whole rows only");
    let rows = text.lines().count() - 1;
    assert!(
        rows >= 93 && rows.is_multiple_of(16),
        "{rows} rows: whole blocks"
    );
    let first = first_rows("csv");
    assert!(
        text.starts_with(&first),
        "the first rows are those of one run"
    );
    for (i, line) in text.lines().skip(1).enumerate() {
        assert!(line.starts_with(&format!("{i},")), "row {i}: {line}");
    }
    let expected = format!(
        "error: interrupted by SIGINT: {rows} of 930031 rows written to {} (whole rows, in \
         order); continue with the same command and --resume {}",
        target.display(),
        target.display()
    );
    assert!(err.contains(&expected), "{err}");
}

#[test]
fn sigterm_ends_a_stream_to_stdout_on_a_whole_row_and_exits_143() {
    let mut child = long_sweep("jsonl")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let mut got = vec![0u8; 1024];
    stdout.read_exact(&mut got).unwrap(); // the sweep is running
    unsafe { libc::kill(child.id() as i32, libc::SIGTERM) };
    stdout.read_to_end(&mut got).unwrap();
    let code = wait(&mut child);
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert_eq!(code, Some(143), "{err}");
    let text = String::from_utf8(got).unwrap();
    assert!(text.ends_with("}\n"), "whole rows only");
    let rows = text.lines().count();
    assert!(text.starts_with(&first_rows("jsonl")) || rows < 93);
    for line in text.lines() {
        serde_json::from_str::<serde_json::Value>(line).expect("each line is JSON");
    }
    assert!(
        err.contains(&format!(
            "interrupted by SIGTERM: {rows} of 930031 rows written to stdout"
        )) && err.contains("--resume the file stdout went to"),
        "{err}"
    );
}

/// The progress bar is drawn on a terminal (a pseudo-terminal from util-linux `script`)
/// and nowhere else: a piped stderr only has the closing note.
#[test]
fn a_progress_bar_shows_on_a_terminal_only() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.csv");
    let mut a = args("csv", &["-o", &out.display().to_string()]);
    let (c, _, e) = run_owned(&a);
    assert_eq!(c, 0, "{e}");
    assert!(
        e.lines().all(|l| l.starts_with("note: ")) && !e.contains("rows/s"),
        "{e}"
    );
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("note: no `script` command: the terminal half of this test is skipped");
        return;
    }
    a.insert(0, env!("CARGO_BIN_EXE_phugoid").to_string());
    let line: Vec<String> = a.iter().map(|s| format!("'{s}'")).collect();
    // indicatif draws nothing on a `dumb` terminal or without TERM (as CI may run).
    let tty = Command::new("script")
        .current_dir(repo_path(""))
        .env("TERM", "xterm")
        .args(["-qec", &line.join(" "), "/dev/null"])
        .output()
        .unwrap();
    let shown = String::from_utf8_lossy(&tty.stdout);
    assert_eq!(tty.status.code(), Some(0), "{shown}");
    assert!(
        shown.contains("/62 rows") && shown.contains("rows/s"),
        "{shown}"
    );
}
