//! `linesample animate` and `linesample temporal-study` as a user meets them.

use assert_cmd::Command;
use std::path::Path;

fn linesample() -> Command {
    Command::cargo_bin("linesample").unwrap()
}

fn stdout_of(a: &assert_cmd::assert::Assert) -> String {
    String::from_utf8(a.get_output().stdout.clone()).unwrap()
}

fn stderr_of(a: &assert_cmd::assert::Assert) -> String {
    String::from_utf8(a.get_output().stderr.clone()).unwrap()
}

fn animate(out: &Path, extra: &[&str]) -> assert_cmd::assert::Assert {
    linesample()
        .args([
            "animate",
            "builtin:edge-creep",
            "--frames",
            "3",
            "--width",
            "8",
        ])
        .args(["--height", "8", "--fps", "10", "-o"])
        .arg(out)
        .args(extra)
        .assert()
}

/// The number of frames in an APNG, and its size.
fn apng_frames(path: &Path) -> (u32, u32, u32) {
    let dec = png::Decoder::new(std::fs::File::open(path).unwrap());
    let reader = dec.read_info().unwrap();
    let info = reader.info();
    let actl = info.animation_control.expect("an animated PNG");
    (actl.num_frames, info.width, info.height)
}

#[test]
fn animate_writes_numbered_frames_and_an_apng_and_resumes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("anim");
    let a = animate(&out, &["--quiet"]).success();
    assert!(
        stdout_of(&a).contains("3 rendered, 0 already there"),
        "{}",
        stdout_of(&a)
    );
    for f in [
        "frame-0000.png",
        "frame-0001.png",
        "frame-0002.png",
        "run.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    assert_eq!(apng_frames(&out.join("animation.png")), (3, 8, 8));
    // The edge moves, so frames differ.
    assert_ne!(
        std::fs::read(out.join("frame-0000.png")).unwrap(),
        std::fs::read(out.join("frame-0002.png")).unwrap()
    );
    // Resume: only the missing frame is rendered, and it comes back identical.
    let before = std::fs::read(out.join("frame-0001.png")).unwrap();
    std::fs::remove_file(out.join("frame-0001.png")).unwrap();
    let a = animate(&out, &[]).success();
    assert!(
        stdout_of(&a).contains("1 rendered, 2 already there"),
        "{}",
        stdout_of(&a)
    );
    assert_eq!(std::fs::read(out.join("frame-0001.png")).unwrap(), before);
    // No temporary files are left behind.
    let stray: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(stray.is_empty(), "{stray:?}");
    // Another method into the same directory is refused; --force re-renders all.
    let a = animate(&out, &["--method", "regular"]).failure();
    assert!(stderr_of(&a).contains("different run"), "{}", stderr_of(&a));
    let a = animate(&out, &["--method", "regular", "--force"]).success();
    assert!(stdout_of(&a).contains("3 rendered"), "{}", stdout_of(&a));
}

#[test]
fn animate_exr_frames_and_mp4_note() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("exr");
    let a = animate(&out, &["--format", "exr", "--mp4"]).success();
    assert!(out.join("frame-0002.exr").is_file());
    assert_eq!(apng_frames(&out.join("animation.png")).0, 3);
    let has_ffmpeg = std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())
        .any(|d| d.join("ffmpeg").is_file());
    if has_ffmpeg {
        assert!(out.join("animation.mp4").is_file());
    } else {
        assert!(
            stderr_of(&a).contains("ffmpeg is not on the PATH"),
            "{}",
            stderr_of(&a)
        );
        assert!(!out.join("animation.mp4").exists());
    }
}

#[test]
fn animate_errors_are_one_clear_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(
        &bad,
        r#"{"scene_builtin": {"name": "edge"}, "frames": 4,
            "tracks": [{"keys": [{"frame": 2, "scale": -1}]}]}"#,
    )
    .unwrap();
    let a = linesample()
        .args(["animate"])
        .arg(&bad)
        .arg("-o")
        .arg(dir.path().join("o"))
        .assert()
        .failure();
    let e = stderr_of(&a);
    assert!(
        e.contains("tracks[0].keys[0].scale: must be positive"),
        "{e}"
    );
    assert!(
        !dir.path().join("o").exists(),
        "output made before validation"
    );
    let a = animate(&dir.path().join("o"), &["--method", "bogus"]).failure();
    assert!(
        stderr_of(&a).contains("--method: unknown method 'bogus'"),
        "{}",
        stderr_of(&a)
    );
    let a = linesample()
        .args(["animate", "builtin:nope", "-o"])
        .arg(dir.path().join("o"))
        .assert()
        .failure();
    assert!(stderr_of(&a).contains("unknown built-in animation 'nope'"));
    // Issue 33: `--fps 0` was accepted and wrote 1000 ms frames.
    for fps in ["0", "1001"] {
        let a = linesample()
            .args(["animate", "builtin:edge-creep", "--fps", fps, "-o"])
            .arg(dir.path().join("o"))
            .assert()
            .failure();
        let e = stderr_of(&a);
        assert!(e.contains("--fps") && e.contains("1..=1000"), "{e}");
        assert!(
            !dir.path().join("o").exists(),
            "output made for --fps {fps}"
        );
    }
}

#[test]
fn temporal_study_writes_the_table_plots_and_side_by_side() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let a = linesample()
        .args([
            "temporal-study",
            "builtin:edge-creep",
            "--frames",
            "6",
            "--width",
            "8",
        ])
        .args(["--height", "8", "--methods", "line,regular", "-o"])
        .arg(&out)
        .assert()
        .success();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("flicker.json")).unwrap()).unwrap();
    let reference = json["reference"].as_str().unwrap();
    assert!(
        ["analytic", "edge-exact"].contains(&reference),
        "{reference}"
    );
    if reference == "edge-exact" {
        assert!(stderr_of(&a).contains("analytic method is not available"));
    }
    let methods = json["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 2);
    let f = |k: usize| methods[k]["flicker"].as_f64().unwrap();
    assert_eq!(methods[0]["method"], "line");
    assert!(f(0) < f(1), "line {} regular {}", f(0), f(1));
    for name in [
        "flicker.md",
        "tstd-line.png",
        "tstd-regular.png",
        "pixel-trace.svg",
        "pixel-trace.csv",
        "pixel-trace.png",
    ] {
        assert!(out.join(name).is_file(), "{name} missing");
    }
    let csv = std::fs::read_to_string(out.join("pixel-trace.csv")).unwrap();
    assert!(
        csv.starts_with(&format!("frame,{reference},line,regular\n")),
        "{csv}"
    );
    assert_eq!(csv.lines().count(), 7);
    // Reference + two methods, 8 px each, two 2-px gaps.
    assert_eq!(apng_frames(&out.join("side-by-side.png")), (6, 28, 8));
    let md = std::fs::read_to_string(out.join("flicker.md")).unwrap();
    assert!(
        md.contains("| line |") && md.contains("| regular |"),
        "{md}"
    );
}

#[test]
fn temporal_study_refuses_unknown_methods_given_explicitly() {
    let dir = tempfile::tempdir().unwrap();
    let a = linesample()
        .args([
            "temporal-study",
            "builtin:edge-creep",
            "--methods",
            "line,bogus",
            "-o",
        ])
        .arg(dir.path().join("s"))
        .assert()
        .failure();
    let e = stderr_of(&a);
    assert!(
        e.contains("error: methods: entry 2 'bogus': unknown method"),
        "{e}"
    );
    let a = linesample()
        .args([
            "temporal-study",
            "builtin:edge-creep",
            "--reference",
            "grid:0",
            "-o",
        ])
        .arg(dir.path().join("s"))
        .assert()
        .failure();
    assert!(
        stderr_of(&a).contains("K must be between"),
        "{}",
        stderr_of(&a)
    );
}

#[test]
fn animation_with_a_mesh_scene_moves_the_mesh() {
    // The base scene's meshes load relative to the animation file, and tracks index them
    // after the scene's own triangles (here: none, so the mesh is triangles 0 and 1).
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("m")).unwrap();
    std::fs::write(
        dir.path().join("m/quad.obj"),
        "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n",
    )
    .unwrap();
    let anim = dir.path().join("a.json");
    std::fs::write(
        &anim,
        r#"{"scene": {"width": 16, "height": 16,
             "camera": {"type": "orthographic", "eye": [0,0,5], "target": [0,0,0], "up": [0,1,0], "height": 8},
             "meshes": [{"path": "m/quad.obj", "color": [1, 0, 0]}]},
            "frames": 2,
            "tracks": [{"keys": [{"frame": 0, "translate": [0, 0, 0]}, {"frame": 1, "translate": [2, 0, 0]}]}]}"#,
    )
    .unwrap();
    let out = dir.path().join("out");
    linesample()
        .args(["animate"])
        .arg(&anim)
        .args(["--quiet", "-o"])
        .arg(&out)
        .assert()
        .success();
    let read = |f: &str| std::fs::read(out.join(f)).unwrap();
    let (a, b) = (read("frame-0000.png"), read("frame-0001.png"));
    assert_ne!(a, b, "the mesh should have moved");
    // A missing mesh file is an error naming it.
    std::fs::remove_file(dir.path().join("m/quad.obj")).unwrap();
    let e = linesample()
        .args(["animate"])
        .arg(&anim)
        .args(["--quiet", "--force", "-o"])
        .arg(&out)
        .assert()
        .failure();
    assert!(stderr_of(&e).contains("quad.obj"), "{}", stderr_of(&e));
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Regressions: a refused method left a run.json that then refused the corrected command;
/// a run.json without frames blocked a new run; `--force` with another `--format` kept the
/// old frames beside the new ones.
#[test]
fn failed_or_empty_runs_do_not_block_and_force_replaces_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a");
    let refused = animate(
        &out,
        &["--method", "line:corrected", "--filter", "mitchell"],
    )
    .failure();
    assert!(stderr_of(&refused).contains("needs a radially symmetric filter"));
    assert!(!out.exists(), "nothing is written before the run can start");
    animate(&out, &["--method", "line:corrected"]).success();
    // A run.json alone (a run that never wrote a frame) does not block another run.
    let other = dir.path().join("b");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("run.json"), "{\"method\": \"line\"}\n").unwrap();
    animate(&other, &["--method", "regular"]).success();
    // Frames of another run still block it, and --force with another format replaces them.
    let blocked = animate(&other, &["--method", "line"]).failure();
    assert!(stderr_of(&blocked).contains("holds frames of a different run"));
    animate(&other, &["--method", "line", "--format", "exr", "--force"]).success();
    let frames: Vec<String> = names(&other)
        .into_iter()
        .filter(|n| n.starts_with("frame-"))
        .collect();
    assert_eq!(
        frames,
        ["frame-0000.exr", "frame-0001.exr", "frame-0002.exr"]
    );
}

/// An EXR's red channel, row-major.
fn read_exr_red(path: &Path) -> Vec<f32> {
    let back = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |size, _| (size.width(), vec![0.0f32; size.area()]),
        |(w, px): &mut (usize, Vec<f32>), pos, (r, _g, _b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = r;
        },
    )
    .unwrap();
    back.layer_data.channel_data.pixels.1
}

/// A perspective camera over one triangle, moved by the camera keys `keys`, in `dir/camera.json`.
fn camera_animation(dir: &Path, keys: &str) -> std::path::PathBuf {
    let p = dir.join("camera.json");
    std::fs::write(
        &p,
        format!(
            r#"{{"scene": {{"width": 16, "height": 12,
  "camera": {{"type": "perspective", "eye": [0, 0, 6], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 50}},
  "triangles": [{{"v": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]], "color": [1, 1, 1]}}]}},
  "frames": 3, "camera_keys": {keys}}}"#
        ),
    )
    .unwrap();
    p
}

/// `animate --shutter` blurs a frame whose camera moves (issue 31): frame 1's pixels change
/// from the unblurred run's, and a camera that is invalid only at a shutter's end is refused
/// naming the file, the time and `--shutter`, before any output.
#[test]
fn animate_shutter_blurs_a_moving_camera_and_names_a_bad_one() {
    let dir = tempfile::tempdir().unwrap();
    let file = camera_animation(
        dir.path(),
        r#"[{"frame": 0, "eye": [-2, 0, 6], "target": [-2, 0, 0]},
            {"frame": 2, "eye": [2, 0, 6], "target": [2, 0, 0]}]"#,
    );
    let frame1 = |out: &str, extra: &[&str]| {
        linesample()
            .arg("animate")
            .arg(&file)
            .args(["--format", "exr", "--quiet", "-o"])
            .arg(dir.path().join(out))
            .args(extra)
            .assert()
            .success();
        read_exr_red(&dir.path().join(out).join("frame-0001.exr"))
    };
    let (still, blurred) = (frame1("still", &[]), frame1("blurred", &["--shutter", "1"]));
    let worst = still
        .iter()
        .zip(&blurred)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    // The triangle slides 2 units (5.7 px) within the shutter: its edges smear by far more
    // than line sampling's own error.
    assert!(
        worst > 0.3,
        "frame 1 barely changed with --shutter 1: {worst}"
    );

    // The eye passes through the target at frame 0.5 only: every frame's own camera is
    // valid, and the shutter's end between frames 0 and 1 is not.
    let bad = camera_animation(
        dir.path(),
        r#"[{"frame": 0, "eye": [0, 0, 6]}, {"frame": 1, "eye": [0, 0, -6]}]"#,
    );
    linesample()
        .arg("animate")
        .arg(&bad)
        .args(["--quiet", "-o"])
        .arg(dir.path().join("fine"))
        .assert()
        .success();
    let a = linesample()
        .arg("animate")
        .arg(&bad)
        .args(["--shutter", "1", "-o"])
        .arg(dir.path().join("bad"))
        .assert()
        .failure();
    let e = stderr_of(&a);
    assert!(
        e.contains("camera.json: camera_keys (at frame 0.5).camera.target: equals the eye"),
        "{e}"
    );
    assert!(e.contains("(with --shutter 1)"), "{e}");
    assert!(
        !dir.path().join("bad").exists(),
        "output made before validation"
    );
}
