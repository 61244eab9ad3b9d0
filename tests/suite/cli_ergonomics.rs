//! Ergonomics: the starter aircraft file of `phugoid init` loads and analyses cleanly;
//! completions and man pages are generated from the CLI definition; every subcommand's
//! `--help` carries a worked example.

use assert_cmd::Command;
use predicates::prelude::*;

fn phugoid() -> Command {
    Command::cargo_bin("phugoid").unwrap()
}

#[test]
fn init_writes_a_file_that_linearizes_without_warnings() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("starter.toml");
    phugoid()
        .arg("init")
        .arg(&file)
        .assert()
        .success()
        .stdout(predicate::str::contains("phugoid linearize"));
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.starts_with("# Starter aircraft file"));
    assert!(text.contains("ILLUSTRATIVE"));
    phugoid()
        .arg("linearize")
        .arg(&file)
        .assert()
        .success()
        .stderr(predicate::str::is_empty())
        .stdout(predicate::str::contains("Starter airplane"));
    // The analyses run on it too, and find the classical modes.
    phugoid().arg("modes").arg(&file).assert().success().stdout(
        predicate::str::contains("short period")
            .and(predicate::str::contains("phugoid"))
            .and(predicate::str::contains("Dutch roll"))
            .and(predicate::str::contains("spiral")),
    );
    phugoid()
        .arg("flying-qualities")
        .arg(&file)
        .args(["--class", "I", "--phase", "CR"])
        .assert()
        .success();
    // It loads through the library as well, as a derivative model.
    let ac = phugoid::aircraft::load(&file).unwrap();
    assert!(ac.warnings.is_empty(), "{:?}", ac.warnings);
    assert!(matches!(ac.model, phugoid::aircraft::Model::Derivatives(_)));
}

#[test]
fn init_does_not_overwrite_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("mine.toml");
    std::fs::write(&file, "precious").unwrap();
    phugoid()
        .arg("init")
        .arg(&file)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--force"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "precious");
    phugoid()
        .arg("init")
        .arg(&file)
        .arg("--force")
        .assert()
        .success();
    assert!(
        std::fs::read_to_string(&file)
            .unwrap()
            .contains("[derivatives]")
    );
}

#[test]
fn init_dash_prints_the_same_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a.toml");
    phugoid().arg("init").arg(&file).assert().success();
    let out = phugoid().args(["init", "-"]).assert().success();
    assert_eq!(
        String::from_utf8(out.get_output().stdout.clone()).unwrap(),
        std::fs::read_to_string(&file).unwrap()
    );
}

#[test]
fn completions_cover_every_subcommand() {
    for shell in ["bash", "zsh", "fish", "powershell", "elvish"] {
        let out = phugoid().args(["completions", shell]).assert().success();
        let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
        for sub in listed_subcommands() {
            assert!(text.contains(&sub), "{shell} completion lacks {sub}");
        }
        assert!(text.contains("--plot"), "{shell} completion lacks --plot");
    }
    phugoid().args(["completions", "tcsh"]).assert().code(2);
}

#[test]
fn man_pages_are_generated() {
    phugoid().arg("man").assert().success().stdout(
        predicate::str::contains(".TH phugoid 1").and(predicate::str::contains("linearize")),
    );
    let dir = tempfile::tempdir().unwrap();
    phugoid()
        .arg("man")
        .arg("--out-dir")
        .arg(dir.path())
        .assert()
        .success();
    let listed = listed_subcommands();
    assert!(listed.len() >= 12, "{listed:?}");
    for sub in listed.iter().filter(|s| *s != "help") {
        let page = dir.path().join(format!("phugoid-{sub}.1"));
        let text = std::fs::read_to_string(&page).unwrap();
        assert!(
            text.contains(&format!(".TH phugoid-{sub} 1")),
            "{sub}: {text}"
        );
    }
}

/// The subcommands `phugoid --help` lists (every one, as they are added).
fn listed_subcommands() -> Vec<String> {
    let out = phugoid().arg("--help").assert().success();
    let top = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    let commands = top
        .split("Commands:")
        .nth(1)
        .and_then(|rest| rest.split("Options:").next())
        .unwrap_or("");
    commands
        .lines()
        .filter(|l| l.starts_with("  ") && !l.starts_with("   "))
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect()
}

#[test]
fn every_subcommand_help_has_a_worked_example() {
    let listed = listed_subcommands();
    for sub in [
        "linearize",
        "modes",
        "transfer",
        "trim",
        "orbital",
        "init",
        "man",
    ] {
        assert!(
            listed.iter().any(|l| l == sub),
            "phugoid --help does not list {sub}"
        );
    }
    for sub in listed.iter().filter(|s| *s != "help") {
        phugoid()
            .args([sub.as_str(), "--help"])
            .assert()
            .success()
            .stdout(
                predicate::str::contains("Examples:")
                    .and(predicate::str::contains(format!("phugoid {sub}"))),
            );
    }
}

/// The example command lines of a help text (the lines under "Examples:" that start with
/// `phugoid `), split into words; lines that need a shell (redirection, pipes, `&&`, `~`)
/// are left out.
fn examples(help: &str) -> Vec<Vec<String>> {
    let Some(section) = help.split("Examples:").nth(1) else {
        return Vec::new();
    };
    section
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("phugoid "))
        .filter(|l| !l.contains(['>', '|', '&', '~', '$']))
        .map(|l| words(l.trim_start_matches("phugoid ")))
        .collect()
}

/// The arguments of an example line: quoted words ("--speed 502ft/s --bank 60deg") stay one
/// argument.
pub fn words(line: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut rest = line.trim();
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix('"') {
            let end = r.find('"').unwrap_or(r.len());
            words.push(r[..end].to_string());
            rest = r[(end + 1).min(r.len())..].trim_start();
        } else {
            let end = rest.find(' ').unwrap_or(rest.len());
            words.push(rest[..end].to_string());
            rest = rest[end..].trim_start();
        }
    }
    words
}

/// Every example in every `--help` runs and prints data (issue #12: an example that fails
/// is a defect).
#[test]
fn every_help_example_runs() {
    let mut ran = 0;
    for sub in listed_subcommands().iter().filter(|s| *s != "help") {
        // Wide enough that clap does not wrap an example over two lines.
        let out = phugoid()
            .env("COLUMNS", "10000")
            .args([sub.as_str(), "--help"])
            .assert()
            .success();
        let help = String::from_utf8(out.get_output().stdout.clone()).unwrap();
        for words in examples(&help) {
            let (code, stdout, stderr) =
                crate::common::run(&words.iter().map(String::as_str).collect::<Vec<_>>());
            // `--require-level` examples show the CI verdict: exit 1 with the report.
            let expected = if words.iter().any(|w| w == "--require-level") && code == 1 {
                1
            } else {
                0
            };
            assert_eq!(code, expected, "phugoid {}: {stderr}", words.join(" "));
            assert!(
                !stdout.is_empty(),
                "phugoid {} printed nothing",
                words.join(" ")
            );
            ran += 1;
        }
    }
    assert!(ran >= 20, "only {ran} examples found");
}
