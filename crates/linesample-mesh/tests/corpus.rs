//! Replays the fuzz corpus (`fuzz/corpus/TARGET/*`) through the same entry points the
//! cargo-fuzz targets call (`linesample_mesh::fuzz_support`), on stable, in the normal test
//! suite: every file must load or fail cleanly, none may panic. Seeds, hostile cases and any
//! input a fuzz run ever crashed on live there.

use linesample_mesh::fuzz_support;
use std::path::{Path, PathBuf};

fn corpus(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/corpus")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
}

/// Runs `f` on every file of `target`'s corpus; returns how many loaded successfully and
/// fails naming every file that panicked.
fn replay(target: &str, f: impl Fn(&[u8]) -> bool + std::panic::RefUnwindSafe) -> usize {
    let files = corpus(target);
    assert!(!files.is_empty(), "empty corpus for {target}");
    let mut panicked = Vec::new();
    let mut ok = 0;
    for p in &files {
        let data = std::fs::read(p).unwrap();
        match std::panic::catch_unwind(|| f(&data)) {
            Ok(true) => ok += 1,
            Ok(false) => {}
            Err(_) => panicked.push(p.display().to_string()),
        }
    }
    assert!(panicked.is_empty(), "{target}: panicked on {panicked:?}");
    ok
}

#[test]
fn json_corpus_replays_cleanly() {
    assert!(replay("fuzz_json", fuzz_support::json) >= 1);
}

#[test]
fn obj_corpus_replays_cleanly() {
    assert!(replay("fuzz_obj", |d| fuzz_support::obj(d).is_ok()) >= 3);
}

#[test]
fn gltf_corpus_replays_cleanly() {
    // The seeds include valid files, so the loader is exercised, not only its errors.
    assert!(replay("fuzz_gltf", |d| fuzz_support::gltf(d).is_ok()) >= 2);
}

#[test]
fn ply_corpus_replays_cleanly() {
    assert!(replay("fuzz_ply", |d| fuzz_support::ply(d).is_ok()) >= 3);
}

#[test]
fn stl_corpus_replays_cleanly() {
    assert!(replay("fuzz_stl", |d| fuzz_support::stl(d).is_ok()) >= 2);
}

#[test]
fn texture_corpus_replays_cleanly() {
    // One seed is a valid PNG; the others are hostile (a 100000² claim, truncated).
    assert!(replay("fuzz_texture", |d| fuzz_support::texture(d).is_ok()) >= 1);
}

#[test]
fn render_corpus_replays_cleanly() {
    let ok = replay("fuzz_render", |d| match fuzz_support::soup(d) {
        Some(img) => {
            assert!(img.pixels.iter().flatten().all(|v| v.is_finite()));
            true
        }
        None => false,
    });
    assert!(ok >= 2);
}
