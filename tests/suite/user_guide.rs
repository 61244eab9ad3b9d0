//! docs/user-guide.md shows real output: every `$ phugoid …` console block whose command
//! only prints is run again here and must print exactly what the guide shows, so the guide
//! cannot drift from the tool.

use crate::common::repo_path;
use assert_cmd::Command;

/// (command line, expected output) for each `$ phugoid` line of the guide's console blocks.
fn examples(guide: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut in_console = false;
    let mut current: Option<(String, Vec<String>)> = None;
    for line in guide.lines() {
        if line.starts_with("```") {
            if let Some((cmd, lines)) = current.take() {
                out.push((cmd, lines.join("\n")));
            }
            in_console = line.trim() == "```console";
            continue;
        }
        if !in_console {
            continue;
        }
        if let Some(cmd) = line.strip_prefix("$ ") {
            if let Some((c, lines)) = current.take() {
                out.push((c, lines.join("\n")));
            }
            current = Some((cmd.trim().to_string(), Vec::new()));
        } else if let Some((_, lines)) = current.as_mut() {
            lines.push(line.to_string());
        }
    }
    out
}

/// Commands that write files or need a shell are shown, not re-run.
fn is_pure(cmd: &str) -> bool {
    cmd.starts_with("phugoid ")
        && ![
            "init",
            "--plot",
            " man",
            "completions",
            ">",
            "|",
            "$(",
            "&&",
            "cargo",
        ]
        .iter()
        .any(|s| cmd.contains(s))
}

#[test]
fn every_console_example_prints_what_the_guide_shows() {
    let guide = std::fs::read_to_string(repo_path("docs/user-guide.md")).unwrap();
    let all = examples(&guide);
    let runnable: Vec<_> = all.iter().filter(|(c, _)| is_pure(c)).collect();
    assert!(
        runnable.len() >= 5,
        "the guide should have runnable examples"
    );
    for (cmd, expected) in runnable {
        // Quoted words ("elevator=doublet(1deg, at=1s, width=0.5s)") stay one argument.
        let words = crate::cli_ergonomics::words(cmd);
        let args: Vec<&str> = words.iter().skip(1).map(String::as_str).collect();
        let out = Command::cargo_bin("phugoid")
            .unwrap()
            .current_dir(repo_path(""))
            .args(&args)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        let stderr = String::from_utf8_lossy(&out.stderr);
        // A terminal shows both streams; the guide may show either or both.
        let shown = |text: &str| text.trim_end().to_string();
        let expected = shown(expected);
        let candidates = [
            shown(&stdout),
            shown(&format!("{stderr}{stdout}")),
            shown(&format!("{stdout}{stderr}")),
        ];
        assert!(
            candidates.contains(&expected),
            "docs/user-guide.md: `{cmd}` now prints\n{stdout}{stderr}\nbut the guide shows\n{expected}"
        );
    }
}
