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
fn point_sampling_is_seeded_and_thread_count_independent() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, extra: &[&str]| {
        let out = dir.path().join(name);
        linesample()
            .args("render builtin:starburst --width 48 --height 40 -q".split(' '))
            .args("--method point --spp 9 --sampler random".split(' '))
            .args(extra)
            .arg("-o")
            .arg(&out)
            .assert()
            .success();
        std::fs::read(&out).unwrap()
    };
    let one = run("a.exr", &["--seed", "5", "--threads", "1"]);
    assert_eq!(one, run("b.exr", &["--seed", "5", "--threads", "3"]));
    assert_ne!(one, run("c.exr", &["--seed", "6", "--threads", "3"]));
    let err = render_fails(
        dir.path(),
        &["builtin:edge", "--method", "point", "--spp", "0"],
    );
    assert!(err.contains("samples per pixel"), "{err}");
}

#[test]
fn edge_study_reproduces_the_papers_errors() {
    // Issue bar: max error below 1e-6 at 0° and 90°, 0.09 ± 0.005 at 45°, 0.03 ± 0.005 at
    // 22.5° and 67.5°, with the paper's filter and the analytic method as reference.
    let dir = tempfile::tempdir().unwrap();
    linesample()
        .args([
            "edge-study",
            "--angles",
            "0,22.5,45,67.5,90",
            "--step",
            "0.02",
            "-o",
        ])
        .arg(dir.path())
        .assert()
        .success();
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("summary.json")).unwrap()).unwrap();
    let expect = [
        (0.0, 0.0, 1e-6),
        (22.5, 0.03, 0.005),
        (45.0, 0.09, 0.005),
        (67.5, 0.03, 0.005),
        (90.0, 0.0, 1e-6),
    ];
    for (k, (angle, value, tol)) in expect.iter().enumerate() {
        let a = &summary["angles"][k];
        assert_eq!(a["angle_deg"].as_f64().unwrap(), *angle);
        let e = a["max_error"].as_f64().unwrap();
        assert!((e - value).abs() <= *tol, "{angle}°: {e}");
    }
    let csv = std::fs::read_to_string(dir.path().join("edge-study.csv")).unwrap();
    assert!(csv.starts_with("angle_deg,distance,line,analytic,error\n"));
    for f in [
        "edge-study.png",
        "edge-study.svg",
        "edge-study-error.png",
        "edge-study-error.svg",
    ] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
}

#[test]
fn compare_writes_images_error_maps_sheet_and_metrics() {
    let dir = tempfile::tempdir().unwrap();
    linesample()
        .args([
            "compare",
            "builtin:starburst",
            "--width",
            "24",
            "--height",
            "24",
            "--methods",
            "line,regular,point:4",
            "-o",
        ])
        .arg(dir.path())
        .assert()
        .success();
    for f in [
        "line.png",
        "regular.png",
        "point-4.png",
        "line-error.png",
        "sheet.png",
        "errors.png",
        "metrics.md",
        "reference.exr",
    ] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["reference"], "analytic");
    let rmse = |k: usize| m["methods"][k]["rmse"].as_f64().unwrap();
    // On thin spikes, regular sampling is far worse than line sampling.
    assert!(rmse(0) < rmse(1), "line {} vs regular {}", rmse(0), rmse(1));
}
