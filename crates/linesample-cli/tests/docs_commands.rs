//! Every command the README and `docs/` show keeps running: the commands are read out of the
//! Markdown (fenced blocks other than `text`, which holds synopses), shrunk to small sizes,
//! and run with this build's `linesample` in a scratch folder. A command that no longer
//! parses, names a scene or method that is gone, or fails, fails this test with the file
//! and the command.
//!
//! What is run, and how it is shrunk (the flags stay as written, only sizes and counts
//! change, so a renamed or removed option still fails):
//! - `linesample …`, `target/release/linesample …` and `cargo run … -- …` run the binary;
//!   `render`, `compare` and `temporal-study` get `--width 24 --height 24` (replacing the
//!   document's), `temporal-study` also `--frames 3`; `figure` and `edge-study` run as
//!   written (fixed small sizes).
//! - `bench`: each name in `--scenes` must match a case of `bench --scenes list`; the command
//!   then runs on the smallest case (`starburst-512`) with `--runs 1 --threads 1 --no-rmse`
//!   and `point:256` as `point:16` (a 512² point:256 render takes seconds).
//! - `frontier`: Fig. 5 at 16² (`--scenes fig5 --scale 0.0625 --runs 1`), its methods as
//!   written (default: `regular,line,line:4:stochastic,analytic`) with `point:1024` and
//!   `point:256` as `point:16`.
//! - `printf … > FILE` lines (making inputs) run in `sh`.
//! - Not run: `cargo build`/`test`/`bench`, `scripts/…`, `valgrind` and environment-prefixed
//!   commands: tools, not the renderer's interface (`scripts/test.sh` runs the tests itself).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The files whose commands are kept running.
fn documents() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = vec![root.join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root.join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

/// The command lines of the fenced blocks of `text` that are not `text` blocks, with `\`
/// continuations joined and `# comments` dropped.
fn commands(markdown: &str) -> Vec<String> {
    let mut out = vec![];
    let mut block: Option<String> = None;
    let mut lines = markdown.lines();
    while let Some(line) = lines.next() {
        let trimmed = line.trim();
        if let Some(lang) = trimmed.strip_prefix("```") {
            block = match block {
                Some(_) => None,
                None => Some(lang.trim().to_string()),
            };
            continue;
        }
        let Some(lang) = &block else { continue };
        if !matches!(lang.as_str(), "" | "sh" | "bash") {
            continue;
        }
        let mut cmd = trimmed.to_string();
        while cmd.ends_with('\\') {
            cmd.pop();
            cmd.push(' ');
            cmd.push_str(lines.next().unwrap_or("").trim());
        }
        let cmd = strip_comment(&cmd);
        if !cmd.is_empty() {
            out.push(cmd);
        }
    }
    out
}

/// `cmd` without a trailing `# comment` (outside quotes).
fn strip_comment(cmd: &str) -> String {
    let mut quoted = false;
    for (i, c) in cmd.char_indices() {
        match c {
            '\'' => quoted = !quoted,
            '#' if !quoted && (i == 0 || cmd[..i].ends_with(' ')) => {
                return cmd[..i].trim().to_string()
            }
            _ => {}
        }
    }
    cmd.trim().to_string()
}

/// The arguments after the program, if `cmd` runs linesample.
fn linesample_args(cmd: &str) -> Option<Vec<String>> {
    let words: Vec<String> = cmd.split_whitespace().map(str::to_string).collect();
    match words.first()?.as_str() {
        "linesample" | "target/release/linesample" => Some(words[1..].to_vec()),
        "cargo" if words.get(1).map(String::as_str) == Some("run") => {
            let dashes = words.iter().position(|w| w == "--")?;
            Some(words[dashes + 1..].to_vec())
        }
        _ => None,
    }
}

/// Sets `--flag value` in `args`, replacing the document's value if it has one.
fn set(args: &mut Vec<String>, flag: &str, value: &str) {
    match args.iter().position(|a| a == flag) {
        Some(i) => args[i + 1] = value.to_string(),
        None => args.extend([flag.to_string(), value.to_string()]),
    }
}

fn value<'a>(args: &'a [String], flag: &str) -> Option<&'a str> {
    let i = args.iter().position(|a| a == flag)?;
    args.get(i + 1).map(String::as_str)
}

/// `args` shrunk as the module docs say; checks a bench command's scene names on the way.
fn shrink(mut args: Vec<String>, bench_cases: &[String], what: &str) -> Vec<String> {
    match args[0].as_str() {
        "render" | "compare" => {
            set(&mut args, "--width", "24");
            set(&mut args, "--height", "24");
        }
        "temporal-study" => {
            set(&mut args, "--width", "24");
            set(&mut args, "--height", "24");
            set(&mut args, "--frames", "3");
        }
        "bench" => {
            for name in value(&args, "--scenes").unwrap_or("").split(',') {
                assert!(
                    name.is_empty() || bench_cases.iter().any(|c| c.starts_with(name)),
                    "{what}: bench case '{name}' is not in the suite"
                );
            }
            set(&mut args, "--scenes", "starburst-512");
            set(&mut args, "--runs", "1");
            set(&mut args, "--threads", "1");
            if let Some(m) = value(&args, "--methods") {
                let m = m.replace("point:256", "point:16");
                set(&mut args, "--methods", &m);
            }
            if !args.iter().any(|a| a == "--no-rmse") {
                args.push("--no-rmse".into());
            }
        }
        "frontier" => {
            // Fig. 5 at 16², one round, no supersampling beyond 16 samples.
            set(&mut args, "--scenes", "fig5");
            set(&mut args, "--scale", "0.0625");
            set(&mut args, "--runs", "1");
            let m = value(&args, "--methods").unwrap_or("regular,line,line:4:stochastic,analytic");
            let m = m
                .replace("point:1024", "point:16")
                .replace("point:256", "point:16");
            set(&mut args, "--methods", &m);
        }
        "figure" | "edge-study" | "scene" => {}
        other => panic!("{what}: no shrinking rule for `linesample {other}`; add one here"),
    }
    args
}

fn bench_cases(bin: &str) -> Vec<String> {
    let out = Command::new(bin)
        .args(["bench", "--scenes", "list"])
        .output()
        .unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .collect()
}

#[test]
fn every_command_in_the_readme_and_docs_runs() {
    let bin = env!("CARGO_BIN_EXE_linesample");
    let cases = bench_cases(bin);
    let dir = tempfile::tempdir().unwrap();
    // Inputs the documents assume: a scene file of their own.
    let scene = Command::new(bin).args(["scene", "edge"]).output().unwrap();
    std::fs::write(dir.path().join("scene.json"), scene.stdout).unwrap();

    let (mut ran, mut seen) = (0, std::collections::BTreeSet::new());
    for doc in documents() {
        let text = std::fs::read_to_string(&doc).unwrap();
        let name = doc.file_name().unwrap().to_string_lossy().into_owned();
        for cmd in commands(&text) {
            if !seen.insert(cmd.clone()) {
                continue; // the same command shown twice
            }
            let what = format!("{name}: `{cmd}`");
            let out = if let Some(args) = linesample_args(&cmd) {
                let mut args = shrink(args, &cases, &what);
                let quiet = ["render", "temporal-study", "animate"].contains(&args[0].as_str());
                if quiet && !args.iter().any(|a| a == "-q" || a == "--quiet") {
                    args.push("-q".into()); // no progress bars in the test's output
                }
                Command::new(bin)
                    .args(&args)
                    .current_dir(dir.path())
                    .output()
                    .unwrap()
            } else if cmd.starts_with("printf ") {
                Command::new("sh")
                    .args(["-c", &cmd])
                    .current_dir(dir.path())
                    .output()
                    .unwrap()
            } else {
                continue; // a tool command (see the module docs)
            };
            assert!(
                out.status.success(),
                "{what} failed:\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
            ran += 1;
        }
    }
    eprintln!("ran {ran} documented commands");
    // The documents show this many runnable commands today; far fewer means the extraction
    // broke, not that the docs shrank.
    assert!(ran >= 25, "only {ran} commands found");
}
