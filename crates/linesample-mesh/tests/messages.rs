//! No library message names a CLI flag (issue 33 item 8; issue 32 item 1): the core, the mesh
//! crate and the I/O crate are called by the CLI, the Python package and the page alike, so a
//! message that says `--width/--height`, `--scale` or `--count` tells a Python or JavaScript
//! user about an option they do not have. Library messages name an option by its name, as
//! the Python keyword and the JS option spell it (`width`, `scale`, `count`); a front end may
//! say it in its own words.
//!
//! Checked from the sources: every string literal in library code (test files and the
//! `#[cfg(test)] mod tests` block that ends a file left out, comment lines skipped) that holds
//! `--` followed by a letter fails, with the file and line.

use std::path::{Path, PathBuf};

/// The library crates' sources, from this crate's folder.
const LIBRARIES: &[&str] = &["../linesample/src", "src", "../linesample-io/src"];

/// Files that hold only tests.
const TEST_FILES: &[&str] = &["tests.rs", "testutil.rs"];

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "tests") {
                sources(&p, out);
            }
        } else if p.extension().is_some_and(|e| e == "rs")
            && !TEST_FILES.iter().any(|t| p.ends_with(t))
        {
            out.push(p);
        }
    }
}

/// The text before the file's test block, comment lines blanked (line numbers kept).
fn library_code(text: &str) -> String {
    let end = [
        "#[cfg(test)]\nmod tests",
        "#[cfg(test)]\npub(crate) mod tests",
    ]
    .iter()
    .filter_map(|p| text.find(p))
    .min()
    .unwrap_or(text.len());
    text[..end]
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("//") {
                ""
            } else {
                l
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The string literals of `code` (plain, escaped and raw), each with its first line (1-based).
fn string_literals(code: &str) -> Vec<(usize, String)> {
    let b = code.as_bytes();
    let (mut i, mut line, mut out) = (0, 1, Vec::new());
    while i < b.len() {
        match b[i] {
            b'\n' => line += 1,
            // A char literal ('"', '\'', 'x'); a lifetime ('a) is left as it is.
            b'\'' if b.get(i + 2) == Some(&b'\'') => i += 2,
            b'\'' if b.get(i + 1) == Some(&b'\\') => {
                while i + 1 < b.len() && b[i + 1] != b'\'' {
                    i += 1;
                }
                i += 1;
            }
            b'r' if matches!(b.get(i + 1), Some(b'"' | b'#'))
                && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) =>
            {
                let hashes = b[i + 1..].iter().take_while(|&&c| c == b'#').count();
                if b.get(i + 1 + hashes) == Some(&b'"') {
                    let start = i + 2 + hashes;
                    let close = format!("\"{}", "#".repeat(hashes));
                    let len = code[start..].find(&close).unwrap_or(code.len() - start);
                    let text = &code[start..start + len];
                    out.push((line, text.to_string()));
                    line += text.matches('\n').count();
                    i = start + len + close.len();
                    continue;
                }
            }
            b'"' => {
                let start = i + 1;
                let mut j = start;
                while j < b.len() && b[j] != b'"' {
                    j += if b[j] == b'\\' { 2 } else { 1 };
                }
                let text = &code[start..j.min(b.len())];
                out.push((line, text.to_string()));
                line += text.matches('\n').count();
                i = j + 1;
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// Whether `s` holds a CLI flag: `--` and a letter or a `{` (a flag formatted in), not after
/// another `-` (a rule `---`).
fn names_a_flag(s: &str) -> bool {
    let b = s.as_bytes();
    (0..b.len().saturating_sub(2)).any(|k| {
        b[k] == b'-'
            && b[k + 1] == b'-'
            && (b[k + 2].is_ascii_alphabetic() || b[k + 2] == b'{')
            && (k == 0 || b[k - 1] != b'-')
    })
}

#[test]
fn the_scanner_finds_flags_in_every_kind_of_literal() {
    let code = "let a = '\"'; let b = \"--width: {x}\";\nlet c = r#\"x \"--scale\"\"#;\n\
                fn f<'a>(s: &'a str) {}\nlet d = \"|---|\"; let e = \"\\\"--count\\\"\";";
    let lits = string_literals(code);
    let flagged: Vec<_> = lits.iter().filter(|(_, s)| names_a_flag(s)).collect();
    assert_eq!(flagged.len(), 3, "{lits:?}");
    assert_eq!(flagged[0].0, 1);
    assert_eq!(flagged[1].0, 2);
    assert_eq!(flagged[2].0, 4);
    assert!(!names_a_flag("|---|") && !names_a_flag("a -- b") && names_a_flag("(--angle)"));
    assert!(names_a_flag("--{0}"));
    assert_eq!(
        library_code("a\n// \"--x\"\n#[cfg(test)]\nmod tests {\"--y\"}"),
        "a\n"
    );
}

#[test]
fn no_library_message_names_a_cli_flag() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in LIBRARIES {
        sources(&root.join(dir), &mut files);
    }
    assert!(files.len() > 50, "the sources were found: {}", files.len());
    let mut found = Vec::new();
    for f in &files {
        let code = library_code(&std::fs::read_to_string(f).unwrap());
        for (line, s) in string_literals(&code) {
            if names_a_flag(&s) {
                let rel = f.strip_prefix(root).unwrap_or(f);
                found.push(format!("{}:{line}: \"{s}\"", rel.display()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "library messages that name CLI flags (name the option instead: `width`, not \
         `--width`):\n{}",
        found.join("\n")
    );
}
