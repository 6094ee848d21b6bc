//! The CLI as a user meets it: exit codes, one-line errors, no stray output files.

use assert_cmd::Command;
use std::path::Path;

fn linesample() -> Command {
    Command::cargo_bin("linesample").unwrap()
}

/// Runs a render that must fail; returns stderr and checks that no image (and no temporary
/// file) was left in `dir`.
fn render_fails(dir: &Path, args: &[&str]) -> String {
    let out = dir.join("out.png");
    let assert = linesample()
        .arg("render")
        .args(args)
        .arg("-o")
        .arg(&out)
        .assert()
        .failure();
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".png"))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    stderr
}

fn write(dir: &Path, name: &str, text: &[u8]) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn renders_builtin_scenes_to_png_and_exr() {
    let dir = tempfile::tempdir().unwrap();
    for (scene, file) in [("builtin:starburst", "s.png"), ("builtin:comb", "c.exr")] {
        let out = dir.path().join(file);
        linesample()
            .args(["render", scene, "-o"])
            .arg(&out)
            .arg("-q")
            .assert()
            .success();
        let bytes = std::fs::read(&out).unwrap();
        let magic: &[u8] = if file.ends_with(".png") {
            b"\x89PNG"
        } else {
            b"\x76\x2f\x31\x01"
        };
        assert!(bytes.starts_with(magic), "{file}");
    }
}

#[test]
fn png_is_srgb_encoded() {
    let dir = tempfile::tempdir().unwrap();
    // A mid-grey full-screen triangle: linear 0.5 must be written as sRGB code 188.
    let scene = write(
        dir.path(),
        "grey.json",
        br#"{"width": 4, "height": 4, "triangles": [{"v": [[-10,-10,0],[30,-10,0],[-10,30,0]], "color": [0.5,0.5,0.5]}]}"#,
    );
    let out = dir.path().join("g.png");
    linesample()
        .args(["render", &scene, "-o"])
        .arg(&out)
        .assert()
        .success();
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&out).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert!(buf[..info.buffer_size()].iter().all(|&b| b == 188));
}

#[test]
fn scene_command_prints_json_that_renders() {
    let dir = tempfile::tempdir().unwrap();
    let out = linesample()
        .args(["scene", "edge", "--angle", "30", "--offset", "0.25"])
        .assert()
        .success();
    let json = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(json.contains("\"triangles\""));
    let scene = write(dir.path(), "edge.json", json.as_bytes());
    let img = dir.path().join("e.png");
    linesample()
        .args(["render", &scene, "-o"])
        .arg(&img)
        .assert()
        .success();
}

#[test]
fn malformed_json_names_file_and_position() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(dir.path(), "bad.json", b"{\"width\": 4,\n \"height\": ,}");
    let e = render_fails(dir.path(), &[&scene]);
    assert!(e.contains("bad.json: line 2, column"), "{e}");
}

#[test]
fn missing_field_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "m.json",
        br#"{"width": 4, "height": 4, "triangles": [{"color": [1,1,1]}]}"#,
    );
    let e = render_fails(dir.path(), &[&scene]);
    assert!(e.contains("missing field `v`"), "{e}");
}

#[test]
fn infinite_coordinate_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "inf.json",
        br#"{"width": 4, "height": 4, "triangles": [{"v": [[0,0,0],[1e400,0,0],[0,4,0]]}]}"#,
    );
    let e = render_fails(dir.path(), &[&scene]);
    assert!(e.contains("inf.json: line 1"), "{e}");
}

#[test]
fn bad_sizes_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let e = render_fails(dir.path(), &["builtin:edge", "--width", "0"]);
    assert!(e.contains("width: must be between 1 and"), "{e}");
    let e = render_fails(
        dir.path(),
        &["builtin:edge", "--width", "40000", "--height", "40000"],
    );
    assert!(e.contains("height") || e.contains("width"), "{e}");
}

#[test]
fn empty_scene_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "empty.json",
        br#"{"width": 4, "height": 4, "triangles": []}"#,
    );
    let e = render_fails(dir.path(), &[&scene]);
    assert!(e.contains("the scene has no triangles"), "{e}");
}

#[test]
fn non_utf8_and_missing_files_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(dir.path(), "bin.json", &[0xff, 0xfe, 0x00, 0x7b]);
    let e = render_fails(dir.path(), &[&scene]);
    assert!(e.contains("cannot read") && e.contains("UTF-8"), "{e}");
    let e = render_fails(dir.path(), &["/nonexistent/scene.json"]);
    assert!(e.contains("cannot read /nonexistent/scene.json"), "{e}");
}

#[test]
fn bad_filter_parameters_and_unknown_builtins_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let e = render_fails(dir.path(), &["builtin:edge", "--sigma", "-1"]);
    assert!(e.contains("sigma"), "{e}");
    let e = render_fails(
        dir.path(),
        &["builtin:edge", "--filter", "box", "--sigma", "0.3"],
    );
    assert!(e.contains("gaussian filter only"), "{e}");
    let e = render_fails(dir.path(), &["builtin:nope"]);
    assert!(e.contains("unknown built-in scene 'nope'"), "{e}");
}

#[test]
fn bad_output_paths_are_reported_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let e = linesample()
        .args(["render", "builtin:edge", "-o", "/nonexistent-dir/x.png"])
        .assert()
        .failure();
    let s = String::from_utf8(e.get_output().stderr.clone()).unwrap();
    assert!(s.contains("does not exist"), "{s}");
    let tif = dir.path().join("x.tif");
    let e = linesample()
        .args(["render", "builtin:edge", "-o"])
        .arg(&tif)
        .assert()
        .failure();
    let s = String::from_utf8(e.get_output().stderr.clone()).unwrap();
    assert!(s.contains("unsupported output format"), "{s}");
    assert!(!tif.exists());
}

#[test]
fn engine_flag_is_validated() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.png");
    let bad = linesample()
        .args(["render", "builtin:edge", "--engine", "fast", "-o"])
        .arg(&out)
        .assert()
        .failure();
    let stderr = String::from_utf8(bad.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.contains("'fast'") && stderr.contains("scanline"),
        "{stderr}"
    );
    assert!(!out.exists());
    linesample()
        .args(["render", "builtin:edge", "--engine", "pixel", "-q", "-o"])
        .arg(&out)
        .assert()
        .success();
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x89PNG"));
}

#[test]
fn bench_writes_json_and_rejects_unknown_cases() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("b.json");
    let assert = linesample()
        .args([
            "bench",
            "--scenes",
            "starburst-512",
            "--runs",
            "1",
            "--threads",
            "1",
        ])
        .arg("--json")
        .arg(&json)
        .assert()
        .success();
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    assert!(stdout.contains("line/regular"), "{stdout}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let results = doc["results"].as_array().unwrap();
    let methods: Vec<&str> = results
        .iter()
        .map(|r| r["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["line", "regular"]);
    assert!(results
        .iter()
        .all(|r| r["median_s"].as_f64().unwrap() > 0.0));
    let bad = linesample()
        .args(["bench", "--scenes", "nope"])
        .assert()
        .failure();
    let stderr = String::from_utf8(bad.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.starts_with("error: --scenes: no case named 'nope'"),
        "{stderr}"
    );
}
