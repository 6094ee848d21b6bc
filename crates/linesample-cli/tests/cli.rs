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
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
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

/// The textured built-in renders from the CLI: the left half (a 1-texel checker minified
/// eight times) reads its mean 0.5 with `line`; regular sampling there sees single texels
/// (the issue's "about 0.5" on average, far from it pixel by pixel). EXR, so the values are
/// linear f32.
#[test]
fn the_textured_builtin_renders_and_line_sampling_filters_its_minified_checker() {
    let dir = tempfile::tempdir().unwrap();
    let read = |method: &str| {
        let out = dir.path().join(format!("{}.exr", method.replace(':', "_")));
        linesample()
            .args([
                "render",
                "builtin:texture-checker",
                "--method",
                method,
                "-q",
                "-o",
            ])
            .arg(&out)
            .assert()
            .success();
        use exr::prelude::*;
        let img = read_first_rgba_layer_from_file(
            &out,
            |size, _| (size.width(), vec![0f32; size.area()]),
            |px: &mut (usize, Vec<f32>), pos, (r, _g, _b, _a): (f32, f32, f32, f32)| {
                px.1[pos.y() * px.0 + pos.x()] = r;
            },
        )
        .unwrap();
        let (w, red) = img.layer_data.channel_data.pixels;
        // The middle of the left quad, away from its edges.
        (40..56usize)
            .flat_map(|x| (24..40usize).map(move |y| (x, y)))
            .map(|(x, y)| red[y * w + x] as f64)
            .collect::<Vec<_>>()
    };
    let stats = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64;
        (mean, var.sqrt())
    };
    let (mean, sd) = stats(&read("line"));
    assert!(
        (mean - 0.5).abs() < 0.02 && sd < 0.02,
        "line: {mean} ± {sd}"
    );
    let (_, sd) = stats(&read("regular"));
    assert!(sd > 0.3, "regular: sd {sd}");
    linesample()
        .args(["scene", "texture-checker"])
        .assert()
        .failure();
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

/// A deep scene whose triangle grid alone is beyond the budget is refused at once, naming
/// the lists (the estimate counted four grid cells a triangle, and 10⁵ triangles ±800 px
/// wide at 1024² hold 2 GB of them: issue 30; built in windows of rows now, a window and
/// the largest quantum of rows, about 360 MiB, are counted).
#[test]
fn a_deep_scene_beyond_the_memory_budget_is_refused_before_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("deep.png");
    let assert = linesample()
        .args([
            "render",
            "builtin:deep",
            "--count",
            "100000",
            "--width",
            "1024",
        ])
        .args([
            "--height",
            "1024",
            "--method",
            "point:16",
            "--max-memory",
            "256M",
            "-o",
        ])
        .arg(&out)
        .assert()
        .failure();
    let err = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
    assert!(
        err.contains("more than --max-memory 256 MiB") && err.contains("lists"),
        "{err}"
    );
    assert!(!out.exists());
}

/// `scene builtin:NAME` (the spelling `render` takes) prints the same scene as `scene NAME`
/// (it was refused as an unknown built-in 'builtin:deep').
#[test]
fn scene_command_takes_the_builtin_prefix_too() {
    let print = |name: &str| {
        let out = linesample()
            .args(["scene", name, "--count", "5"])
            .assert()
            .success();
        out.get_output().stdout.clone()
    };
    let plain = print("deep");
    assert!(String::from_utf8_lossy(&plain).contains("\"triangles\""));
    assert_eq!(plain, print("builtin:deep"));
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
    assert!(e.contains("bin.json: line 1: not UTF-8 text"), "{e}");
    let e = render_fails(dir.path(), &["/nonexistent/scene.json"]);
    assert!(e.contains("/nonexistent/scene.json: cannot read"), "{e}");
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

const PYRAMID: &[u8] = b"v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 0 0 1\n\
f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nf 4 3 2 1\n";

/// Decodes an 8-bit PNG into RGB(A) bytes and its channel count.
fn read_png(path: &Path) -> (Vec<u8>, usize) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (buf, info.color_type.samples())
}

#[test]
fn mesh_files_render_directly_with_camera_options() {
    let dir = tempfile::tempdir().unwrap();
    let obj = write(dir.path(), "pyr.obj", PYRAMID);
    let out = dir.path().join("p.png");
    let run = |extra: &[&str]| {
        linesample()
            .args([
                "render", &obj, "-q", "--width", "32", "--height", "24", "-o",
            ])
            .arg(&out)
            .args(extra)
            .assert()
            .success();
        read_png(&out)
    };
    // Default view: framed from +z, looking at the apex; white (uncoloured) faces.
    let (plain, n) = run(&[]);
    let centre = (12 * 32 + 16) * n;
    assert_eq!(&plain[centre..centre + 3], &[255, 255, 255]);
    assert_eq!(&plain[..3], &[0, 0, 0], "corner is background");
    // A field of view out of range is named as the option, not as the eye it would make
    // infinite ("camera.eye: [NaN, NaN, inf] is not finite").
    let elsewhere = tempfile::tempdir().unwrap();
    for fov in ["0", "180", "-5"] {
        let err = render_fails(elsewhere.path(), &[&obj, &format!("--fov={fov}")]);
        assert!(
            err.contains("error: fov must be in (0, 180) degrees, got"),
            "{err}"
        );
    }
    // Vectors that start with a minus sign are values, not flags (`--eye -3,2,4` was
    // refused as "unexpected argument '-3'"), and give the image of `--eye=-3,2,4`.
    let (spaced, _) = run(&["--eye", "-3,2,4", "--target", "-0.5,0,0", "--fit"]);
    let (joined, _) = run(&["--eye=-3,2,4", "--target=-0.5,0,0", "--fit"]);
    assert_eq!(spaced, joined);
    assert_ne!(spaced, plain);
    // Headlight from an oblique eye: the faces differ in brightness, none is white.
    let (lit, n) = run(&["--eye", "3,-4,4", "--fit", "--shade", "headlight"]);
    let mut greys: Vec<u8> = lit.chunks(n).map(|p| p[0]).filter(|&g| g > 0).collect();
    greys.sort();
    greys.dedup();
    assert!(greys.len() > 3 && *greys.last().unwrap() < 255, "{greys:?}");
    // Orthographic with culling from below: only the base (wound to face -z) is seen.
    let (under, _) = run(&[
        "--camera",
        "orthographic",
        "--eye",
        "0,0,-5",
        "--target",
        "0,0,0",
        "--fit",
        "--cull",
    ]);
    assert_eq!(&under[centre..centre + 3], &[255, 255, 255]);
    // A triangle wound clockwise as seen from the front (+z; the default is the three-quarter
    // view, which sees it slanted) is culled, else drawn.
    let back = write(
        dir.path(),
        "back.obj",
        b"v 0 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\n",
    );
    for (cull, want) in [(false, 255u8), (true, 0)] {
        let mut cmd = linesample();
        cmd.args([
            "render", &back, "-q", "--width", "8", "--height", "8", "--view", "front",
        ])
        .arg("-o")
        .arg(&out);
        if cull {
            cmd.arg("--cull");
        }
        cmd.assert().success();
        let (px, n) = read_png(&out);
        assert_eq!(px[(4 * 8 + 3) * n], want, "cull {cull}");
    }
}

#[test]
fn gltf_and_json_mesh_scenes_render() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "m/pyr.obj", PYRAMID);
    let scene = write(
        dir.path(),
        "s.json",
        br#"{"width": 16, "height": 16,
             "camera": {"type": "perspective", "eye": [0,0,5], "target": [0,0,0], "up": [0,1,0], "fov_y_deg": 45},
             "meshes": [{"path": "m/pyr.obj", "color": [1, 0, 0]}]}"#,
    );
    let out = dir.path().join("s.png");
    linesample()
        .args(["render", &scene, "-q", "-o"])
        .arg(&out)
        .assert()
        .success();
    let (px, n) = read_png(&out);
    let centre = (8 * 16 + 8) * n;
    assert_eq!(&px[centre..centre + 3], &[255, 0, 0]);
    // A GLB with a triangle, embedded buffer.
    let pos: Vec<u8> = [0f32, 0., 0., 1., 0., 0., 0., 1., 0.]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let json = br#"{"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
        "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],
        "bufferViews":[{"buffer":0,"byteLength":36}],"buffers":[{"byteLength":36}]}"#;
    let mut j = json.to_vec();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut glb = b"glTF".to_vec();
    glb.extend(2u32.to_le_bytes());
    glb.extend(((12 + 8 + j.len() + 8 + 36) as u32).to_le_bytes());
    glb.extend((j.len() as u32).to_le_bytes());
    glb.extend(b"JSON");
    glb.extend(&j);
    glb.extend(36u32.to_le_bytes());
    glb.extend(b"BIN\0");
    glb.extend(&pos);
    let glb_path = write(dir.path(), "t.glb", &glb);
    let out = dir.path().join("t.png");
    linesample()
        .args([
            "render", &glb_path, "-q", "--width", "16", "--height", "16", "-o",
        ])
        .arg(&out)
        .assert()
        .success();
}

#[test]
fn bad_meshes_and_misplaced_camera_options_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let obj = write(
        dir.path(),
        "bad.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n",
    );
    let e = render_fails(dir.path(), &[&obj]);
    assert!(
        e.contains("bad.obj: line 4: face vertex index 4 is out of range"),
        "{e}"
    );
    let glb = write(
        dir.path(),
        "bad.glb",
        b"glTF\x02\x00\x00\x00\xff\xff\xff\x7f",
    );
    let e = render_fails(dir.path(), &[&glb]);
    assert!(e.contains("bad.glb: truncated GLB"), "{e}");
    let e = render_fails(dir.path(), &["builtin:edge", "--fit"]);
    assert!(e.contains("is in pixel space"), "{e}");
    let px = write(
        dir.path(),
        "px.json",
        br#"{"width": 4, "height": 4, "triangles": [{"v": [[0,0,0],[4,0,0],[0,4,0]]}]}"#,
    );
    let e = render_fails(dir.path(), &[&px, "--shade", "headlight"]);
    assert!(e.contains("px.json: the scene is in pixel space"), "{e}");
    let pyr = write(dir.path(), "pyr.obj", PYRAMID);
    let e = render_fails(
        dir.path(),
        &[&pyr, "--camera", "orthographic", "--fov", "30"],
    );
    assert!(
        e.contains("error: fov applies to a perspective camera"),
        "{e}"
    );
}

/// Issue 33: `--threads 5000` on a 256² image ran for minutes. More threads than cores are
/// not started, with a warning, and the image is the one of any other count.
#[test]
fn more_threads_than_cores_are_not_started() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str, threads: &str| {
        let out = dir.path().join(name);
        let a = linesample()
            .args("render builtin:starburst --width 48 --height 40 -q --threads".split(' '))
            .arg(threads)
            .arg("-o")
            .arg(&out)
            .assert()
            .success();
        let stderr = String::from_utf8(a.get_output().stderr.clone()).unwrap();
        (std::fs::read(&out).unwrap(), stderr)
    };
    let (many, warning) = run("many.exr", "5000");
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    assert!(
        warning.contains(&format!(
            "--threads 5000: using {cores}, the machine's cores"
        )),
        "{warning}"
    );
    let (one, quiet) = run("one.exr", "1");
    assert_eq!(many, one);
    assert!(quiet.is_empty(), "{quiet}");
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
    // 0 means all cores in every command, as in `bench --threads` (render refused it).
    assert_eq!(one, run("z.exr", &["--seed", "5", "--threads", "0"]));
    assert_ne!(one, run("c.exr", &["--seed", "6", "--threads", "3"]));
    let err = render_fails(
        dir.path(),
        &["builtin:edge", "--method", "point", "--spp", "0"],
    );
    assert!(err.contains("samples per pixel"), "{err}");
}

#[test]
fn corrected_line_sampling_is_exact_in_the_edge_study() {
    // Distance placement filters every straight edge exactly: the Fig. 4 errors (up to 0.09
    // for the paper's line sampling) drop below 1e-5 (f32 images, tables within 1e-11).
    let dir = tempfile::tempdir().unwrap();
    linesample()
        .args(["edge-study", "--method", "line:corrected", "--angles"])
        .args(["0,22.5,45,67.5,90,130", "--step", "0.02", "-o"])
        .arg(dir.path())
        .assert()
        .success();
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["method"], "line:corrected");
    for a in summary["angles"].as_array().unwrap() {
        let e = a["max_error"].as_f64().unwrap();
        assert!(e < 1e-5, "{}°: {e}", a["angle_deg"]);
    }
    let csv = std::fs::read_to_string(dir.path().join("edge-study.csv")).unwrap();
    assert!(csv.starts_with("angle_deg,distance,line:corrected,analytic,error\n"));
}

#[test]
fn corrected_line_sampling_refuses_a_separable_filter() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("c.png");
    let bad = linesample()
        .args(["render", "builtin:edge", "--method", "line:corrected"])
        .args(["--filter", "box", "-o"])
        .arg(&out)
        .assert()
        .failure();
    let stderr = String::from_utf8(bad.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.contains("line:corrected") && stderr.contains("radially symmetric"),
        "{stderr}"
    );
    assert!(!out.exists(), "no output on failure");
    linesample()
        .args(["render", "builtin:starburst", "--method", "line:corrected"])
        .args(["--width", "32", "--height", "32", "-q", "-o"])
        .arg(&out)
        .assert()
        .success();
    assert!(out.exists());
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

/// Issue 33: with the reference among the methods (`analytic` both), its error panel was a
/// blank one labelled `|analytic - analytic|`. It has no error map now, and its image panel
/// says it is the reference; the error sheet holds the other methods alone.
#[test]
fn compare_draws_no_error_map_for_the_reference_itself() {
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
            "line,analytic",
            "--reference",
            "analytic",
            "-o",
        ])
        .arg(dir.path())
        .assert()
        .success();
    assert!(dir.path().join("line-error.png").exists());
    assert!(!dir.path().join("analytic-error.png").exists());
    let width = |f: &str| {
        let d = png::Decoder::new(std::fs::File::open(dir.path().join(f)).unwrap());
        d.read_info().unwrap().info().width
    };
    // Two panels in the image sheet, one in the error sheet.
    assert!(
        width("sheet.png") > width("errors.png") * 3 / 2,
        "{} {}",
        width("sheet.png"),
        width("errors.png")
    );
    // Only the reference: no error sheet at all.
    let only = dir.path().join("only");
    linesample()
        .args([
            "compare",
            "builtin:starburst",
            "--width",
            "24",
            "--height",
            "24",
            "--methods",
            "analytic",
            "-o",
        ])
        .arg(&only)
        .assert()
        .success();
    assert!(only.join("sheet.png").exists() && !only.join("errors.png").exists());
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
fn an_engine_that_does_not_run_the_method_is_refused_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    for (method, named, engine, runs_on) in [
        ("analytic", "analytic", "scanline", "pixel"),
        ("point", "point:16", "pixel", "bands"),
        ("line", "line", "bands", "scanline, pixel"),
    ] {
        let err = render_fails(
            dir.path(),
            &["builtin:edge", "--method", method, "--engine", engine],
        );
        assert!(
            err.contains(&format!(
                "{named} does not run on the {engine} engine (it runs on: {runs_on})"
            )),
            "{err}"
        );
    }
    // Every registered method name is read, with its parameters; unknown ones are refused
    // with the registry's list.
    let err = render_fails(dir.path(), &["builtin:edge", "--method", "lines"]);
    assert!(
        err.contains(
            "--method: unknown method 'lines' (expected line, line:corrected, line:hybrid, regular"
        ),
        "{err}"
    );
    let out = dir.path().join("p.png");
    linesample()
        .args([
            "render",
            "builtin:edge",
            "--width",
            "8",
            "--height",
            "8",
            "--method",
            "point:4:random",
            "-q",
            "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    // Without --engine every method gets the fastest engine that runs it.
    for method in ["line", "line:corrected", "regular", "point", "analytic"] {
        let out = dir.path().join(format!("{}.png", method.replace(':', "-")));
        linesample()
            .args([
                "render",
                "builtin:edge",
                "--width",
                "16",
                "--height",
                "12",
                "--method",
                method,
                "-q",
                "-o",
            ])
            .arg(&out)
            .assert()
            .success();
    }
}

/// Regressions: a too-large size inside a JSON file was blamed on "--width/--height";
/// `animate scene.json` said only "unknown field `width`".
#[test]
fn sizes_are_blamed_where_they_were_set_and_a_scene_is_not_an_animation() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "big.json",
        br#"{"width": 40000, "height": 4, "triangles": [{"v": [[0,0,0],[4,0,0],[0,4,0]]}]}"#,
    );
    let err = render_fails(dir.path(), &[&scene]);
    assert!(
        err.starts_with(&format!("error: {scene}: width: must be between 1 and ")),
        "{err}"
    );
    let err = render_fails(dir.path(), &[&scene, "--width", "50000"]);
    // The option's size: no file named, and the option by its name (every front end has it).
    assert!(
        err.starts_with("error: width: must be between 1 and "),
        "{err}"
    );
    linesample()
        .args(["render", &scene, "--width", "30", "-q", "-o"])
        .arg(dir.path().join("ok.exr"))
        .assert()
        .success();
    let a = linesample()
        .args(["animate", &scene, "-q", "-o"])
        .arg(dir.path().join("anim"))
        .assert()
        .failure();
    let err = String::from_utf8(a.get_output().stderr.clone()).unwrap();
    assert!(
        err.starts_with(&format!("error: {scene} is a scene, not an animation")),
        "{err}"
    );
}

/// Regression: options that do nothing were taken silently (`render builtin:comb --angle
/// 30`, `--spp` with line). Each says so once on stderr; the render goes on.
#[test]
fn options_that_do_nothing_say_so_once() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write(
        dir.path(),
        "s.json",
        br#"{"width": 4, "height": 4, "triangles": [{"v": [[0,0,0],[4,0,0],[0,4,0]]}]}"#,
    );
    let out = dir.path().join("o.png");
    let note = |args: &[&str]| {
        let a = linesample()
            .arg("render")
            .args(args)
            .args(["--width", "8", "--height", "8", "-q", "-o"])
            .arg(&out)
            .assert()
            .success();
        String::from_utf8(a.get_output().stderr.clone()).unwrap()
    };
    for (args, said) in [
        (
            &["builtin:comb", "--angle", "30"][..],
            "note: --angle does not shape builtin:comb; ignored\n",
        ),
        (
            &["builtin:edge", "--count", "3", "--offset", "0.2"][..],
            "note: --count does not shape builtin:edge; ignored\n",
        ),
        (
            &[scene.as_str(), "--angle", "3", "--count", "2"][..],
            "note: --angle, --count shape built-in scenes only; ignored\n",
        ),
        (
            &["builtin:edge", "--spp", "4", "--seed", "2"][..],
            "note: --spp, --seed do nothing here (line takes no samples at random); ignored\n",
        ),
        (
            &["builtin:edge", "--method", "point:4", "--sampler", "random"][..],
            "note: --sampler does nothing here (point:4 names its own samples); ignored\n",
        ),
    ] {
        assert_eq!(note(args), said, "{args:?}");
    }
    // Options that do something say nothing.
    for args in [
        &["builtin:starburst", "--angle", "30", "--count", "9"][..],
        &[
            "builtin:edge",
            "--method",
            "point",
            "--spp",
            "4",
            "--seed",
            "3",
        ][..],
    ] {
        assert_eq!(note(args), "", "{args:?}");
    }
}

/// A render beyond the memory budget is refused before it starts, with the estimate; the
/// budget is `--max-memory`. (`line` runs on the scanline engine, whose lists for the one
/// triangle are its 512 row bands and 2048 strips, under 1 MiB; the triangles part is the
/// filter's tables. On the pixel engine the lists are the grid's 4096 × 1024 cells, their
/// offsets twice while it is built, and an entry in each of the half it covers.)
#[test]
fn renders_beyond_the_memory_budget_are_refused_up_front() {
    let dir = tempfile::tempdir().unwrap();
    let big = ["builtin:edge", "--width", "32768", "--height", "8192"];
    let err = render_fails(dir.path(), &[&big[..], &["--max-memory", "1G"]].concat());
    assert_eq!(
        err.trim_end(),
        "error: the render would need about 3841 MiB (image 3840, triangles 1, lists 0), more than --max-memory 1024 MiB; with --stream it would need about 169 MiB"
    );
    let pixel = [&big[..], &["--max-memory", "1G", "--engine", "pixel"]].concat();
    assert!(
        render_fails(dir.path(), &pixel).contains("(image 3840, triangles 1, lists 40)"),
        "the grid counted"
    );
    // Streamed, the budget counts the bands held at once (here 64 + 3·127 + 1 rows of
    // 32768 12-byte pixels), not the image.
    let err = render_fails(
        dir.path(),
        &[&big[..], &["--max-memory", "100M", "--stream"]].concat(),
    );
    assert_eq!(
        err.trim_end(),
        "error: the streamed render would need about 169 MiB (bands 167, triangles 1, lists 0), more than --max-memory 100 MiB"
    );
    let bad = linesample()
        .args(["render", "builtin:edge", "--max-memory", "12Q", "-o"])
        .arg(dir.path().join("x.png"))
        .assert()
        .failure();
    let err = String::from_utf8(bad.get_output().stderr.clone()).unwrap();
    assert!(err.contains("the suffix must be K, M, G or T"), "{err}");
    linesample()
        .args([
            "render",
            "builtin:random",
            "--max-memory",
            "64M",
            "-q",
            "-o",
        ])
        .arg(dir.path().join("ok.exr"))
        .assert()
        .success();
}

/// Regression: `bench --json nodir/x.json` failed only after the whole run.
#[test]
fn bench_checks_the_json_folder_before_running() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("nodir").join("x.json");
    let a = linesample()
        .args([
            "bench",
            "--scenes",
            "starburst-2048",
            "--runs",
            "50",
            "--json",
        ])
        .arg(&json)
        .assert()
        .failure();
    let err = String::from_utf8(a.get_output().stderr.clone()).unwrap();
    assert!(
        err.starts_with("error: --json: ") && err.contains("does not exist"),
        "{err}"
    );
    // 50 rounds at 2048² would print rows for a minute; refused before the first.
    assert!(a.get_output().stdout.is_empty());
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

/// Runs `linesample bench` with `args` and `--json`; returns stdout and the JSON document.
fn bench_json(args: &[&str]) -> (String, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("b.json");
    let assert = linesample()
        .arg("bench")
        .args(args)
        .arg("--json")
        .arg(&json)
        .assert()
        .success();
    let stdout = String::from_utf8(assert.get_output().stdout.clone()).unwrap();
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    (stdout, doc)
}

#[test]
fn bench_reports_rmse_against_analytic() {
    let (stdout, doc) = bench_json(&[
        "--scenes",
        "starburst-512",
        "--runs",
        "1",
        "--threads",
        "1",
        "--methods",
        "line,regular,analytic",
    ]);
    let results = doc["results"].as_array().unwrap();
    let refs = doc["references"].as_array().unwrap();
    assert_eq!(refs.len(), 1);
    assert_eq!(refs[0]["case"], "starburst-512");
    assert!(refs[0]["seconds"].as_f64().unwrap() > 0.0);
    assert!(
        stdout.contains("starburst-512      analytic reference:"),
        "{stdout}"
    );
    let rmse = |m: &str| {
        let r = results.iter().find(|r| r["method"] == m).unwrap();
        r["rmse_vs_analytic"].as_f64().unwrap()
    };
    let (line, regular, analytic) = (rmse("line"), rmse("regular"), rmse("analytic"));
    assert!(line.is_finite() && regular.is_finite(), "{line} {regular}");
    // Line sampling antialiases the thin spikes; one point per pixel does not.
    assert!(
        line > 0.0 && line < regular,
        "line {line}, regular {regular}"
    );
    // The reference is rendered with the methods' own defaults, and the render is
    // deterministic: the timed analytic image equals it exactly.
    assert_eq!(analytic, 0.0);
    // The text rows carry the same values.
    let rows: Vec<&str> = stdout.lines().filter(|l| l.contains(" tris ")).collect();
    assert_eq!(rows.len(), 3, "{stdout}");
    assert!(rows.iter().all(|l| l.contains("  rmse ")), "{stdout}");
    assert!(rows[0].ends_with(&format!("rmse {line:.6}")), "{}", rows[0]);
}

#[test]
fn bench_interleaves_thread_counts_and_reports_paired_speedups() {
    let (stdout, doc) = bench_json(&[
        "--scenes",
        "starburst-512",
        "--runs",
        "3",
        "--threads",
        "1,2",
        "--methods",
        "line",
        "--no-rmse",
    ]);
    let results = doc["results"].as_array().unwrap();
    let threads: Vec<u64> = results
        .iter()
        .map(|r| r["threads"].as_u64().unwrap())
        .collect();
    assert_eq!(threads, [1, 2]);
    let speedups = doc["speedups"].as_array().unwrap();
    assert_eq!(speedups.len(), 1, "{doc}");
    let s = &speedups[0];
    assert_eq!(
        (s["method"].as_str(), s["base_threads"].as_u64()),
        (Some("line"), Some(1))
    );
    assert_eq!(
        (s["threads"].as_u64(), s["rounds"].as_u64()),
        (Some(2), Some(3))
    );
    let x = s["median_speedup"].as_f64().unwrap();
    assert!(x.is_finite() && x > 0.0, "{x}");
    assert!(
        stdout.contains(&format!("2 thr over 1 thr  line           {x:.2}x")),
        "{stdout}"
    );
}

#[test]
fn bench_no_rmse_skips_the_reference() {
    let (stdout, doc) = bench_json(&[
        "--scenes",
        "starburst-512",
        "--runs",
        "1",
        "--threads",
        "1",
        "--no-rmse",
    ]);
    let results = doc["results"].as_array().unwrap();
    assert!(doc["references"].as_array().unwrap().is_empty());
    assert!(
        !stdout.contains("rmse") && !stdout.contains("analytic"),
        "{stdout}"
    );
    assert_eq!(results.len(), 2);
    // The field is there, null.
    assert!(results.iter().all(|r| r["rmse_vs_analytic"].is_null()));
    assert!(results
        .iter()
        .all(|r| r.as_object().unwrap().contains_key("rmse_vs_analytic")));
}

#[test]
fn bench_has_the_mesh_case_and_renders_it() {
    let list = linesample()
        .args(["bench", "--scenes", "list"])
        .assert()
        .success();
    let list = String::from_utf8(list.get_output().stdout.clone()).unwrap();
    for name in ["torus1e5-512", "torus1e5-2048"] {
        let line = list.lines().find(|l| l.starts_with(name)).unwrap();
        // In the default selection, with a reference.
        assert!(!line.contains("not in the default"), "{line}");
        assert!(line.contains("[rmse vs analytic]"), "{line}");
    }
    // Timing only: the 512² reference alone takes seconds.
    let (_, doc) = bench_json(&[
        "--scenes",
        "torus1e5-512",
        "--runs",
        "1",
        "--threads",
        "1",
        "--methods",
        "line",
        "--no-rmse",
    ]);
    let results = doc["results"].as_array().unwrap();
    assert_eq!(results.len(), 1);
    assert!(results[0]["triangles"].as_u64().unwrap() >= 100_000);
    assert_eq!(results[0]["pixels"].as_u64().unwrap(), 512 * 512);
    assert!(results[0]["median_s"].as_f64().unwrap() > 0.0);
}

/// Regression: `scene random | head -1` and `scene random > /dev/full` exited 101 with a
/// panic. A closed pipe ends quietly; a write error is one line and a non-zero exit.
#[cfg(unix)]
#[test]
fn closed_pipes_end_quietly_and_full_disks_are_one_line() {
    use std::io::Read;
    use std::process::{Command as Std, Stdio};
    let bin = assert_cmd::cargo::cargo_bin("linesample");
    let mut child = Std::new(&bin)
        .args(["scene", "random", "--count", "20000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.take().unwrap().read_exact(&mut first).unwrap(); // then closed
    let out = child.wait_with_output().unwrap();
    assert!(first.starts_with(b"{"));
    assert!(out.status.success(), "{:?}", out.status);
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    if std::path::Path::new("/dev/full").exists() {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = Std::new(&bin)
            .args(["scene", "random"])
            .stdout(full)
            .output()
            .unwrap();
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.starts_with("error: cannot write to standard output: "),
            "{err}"
        );
    }
}

/// Regression: SIGINT or SIGTERM during the write left the hidden temporary file (up to
/// 210 MB at 8192²). Signals are sent at eleven points, during the render and from the
/// moment the temporary file appears to 100 ms into the write; every time nothing but the
/// output is left, and the output is either the previous file, untouched, or the whole new
/// image.
#[cfg(unix)]
#[test]
fn interrupts_leave_no_temporary_file_and_the_previous_output_intact() {
    use std::process::{Command as Std, Stdio};
    use std::time::{Duration, Instant};
    let bin = assert_cmd::cargo::cargo_bin("linesample");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("big.exr");
    let temporary = || {
        std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .any(|e| e.file_name().to_string_lossy().starts_with(".linesample-"))
    };
    let (mut interrupted, mut writes) = (0, 0);
    // Eleven signal points, alternating SIGINT and SIGTERM: three while rendering (ms after
    // the start), eight while writing (ms after the temporary file appears).
    let points = [(None, 5), (None, 40), (None, 120)]
        .into_iter()
        .chain([0, 2, 5, 10, 20, 40, 70, 100].map(|ms| (Some(ms), 0)));
    for (k, (after_temporary, before)) in points.enumerate() {
        let signal = if k % 2 == 0 { "INT" } else { "TERM" };
        std::fs::write(&out, b"previous").unwrap();
        let mut child = Std::new(&bin)
            .args(["render", "builtin:edge", "--method", "regular", "-q"])
            .args(["--width", "3072", "--height", "3072", "-o"])
            .arg(&out)
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let start = Instant::now();
        match after_temporary {
            None => std::thread::sleep(Duration::from_millis(before)),
            Some(ms) => {
                while !temporary() && start.elapsed() < Duration::from_secs(60) {
                    if child.try_wait().unwrap().is_some() {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(1));
                }
                std::thread::sleep(Duration::from_millis(ms));
            }
        }
        let during_write = temporary();
        let _ = Std::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status();
        let status = child.wait().unwrap();
        writes += usize::from(during_write && !status.success());
        assert!(
            !temporary(),
            "{signal} after {after_temporary:?} ms left a temporary file"
        );
        let bytes = std::fs::read(&out).unwrap();
        if status.success() {
            assert!(bytes.starts_with(b"\x76\x2f\x31\x01"), "a whole EXR");
        } else {
            assert_eq!(status.code(), Some(130), "{signal}: {status:?}");
            assert_eq!(bytes, b"previous", "{signal} after {after_temporary:?} ms");
            interrupted += 1;
        }
    }
    assert!(
        interrupted >= 6,
        "only {interrupted} of 11 renders were interrupted"
    );
    eprintln!("11 signal points: {interrupted} interrupted, {writes} of them while writing");
    assert!(
        writes >= 1,
        "no signal arrived while the temporary file was being written"
    );
}

/// `--count 0` means one thing on every built-in that reads a count: a one-line refusal
/// naming what the count is and its minimum (`comb` and `random` failed with "no
/// triangles", the others raised it silently to 1 or 2).
#[test]
fn count_zero_is_refused_alike_by_every_builtin_that_reads_it() {
    let dir = tempfile::tempdir().unwrap();
    for (scene, meaning, min) in [
        ("starburst", "spikes", 1),
        ("comb", "teeth", 1),
        ("checker", "the square size in pixels", 1),
        ("tiles", "the cell size in pixels", 2),
        ("random", "triangles", 1),
    ] {
        let below = (min - 1).to_string();
        let e = render_fails(
            dir.path(),
            &[&format!("builtin:{scene}"), "--count", &below, "-q"],
        );
        assert_eq!(
            e.trim_end(),
            format!(
                "error: built-in scene '{scene}': count is {meaning} and must be at least {min} (got {below})"
            )
        );
    }
}

/// Help texts that misled: `scene --help` sent `--offset` readers to `scene --help`;
/// `bench --help` printed the default of `--threads` twice; `compare --help` left out mesh
/// files, which compare renders.
#[test]
fn help_texts_say_what_they_mean_once() {
    let help = |cmd: &str| {
        let out = linesample().args([cmd, "--help"]).assert().success();
        String::from_utf8(out.get_output().stdout.clone()).unwrap()
    };
    let scene = help("scene");
    assert!(!scene.contains("see `linesample scene --help`"), "{scene}");
    assert!(scene.contains("along (1, 1)"), "{scene}");
    let bench = help("bench");
    let threads = bench
        .lines()
        .find(|l| l.trim_start().starts_with("--threads"))
        .unwrap();
    assert_eq!(threads.matches("default").count(), 1, "{threads}");
    assert!(help("compare").contains("a mesh file (.obj, .gltf, .glb, .ply, .stl)"));
}

/// `--count` help names the minimum the scenes enforce.
#[test]
fn count_help_names_its_minimum() {
    let out = linesample().args(["render", "--help"]).assert().success();
    let text = String::from_utf8(out.get_output().stdout.clone()).unwrap();
    assert!(text.contains("at least 1 (tiles: 2)"), "{text}");
}

/// `--width` on a JSON scene in pixel space crops (the vertices stay put); `--scale` resizes
/// the picture with its frame: `--scale 2` gives the same image as the scene written at
/// twice the size, byte for byte.
#[test]
fn scale_enlarges_a_pixel_space_scene_where_width_crops_it() {
    let dir = tempfile::tempdir().unwrap();
    let scene = |w: u32, h: u32, k: f64| {
        format!(
            r#"{{"width": {w}, "height": {h}, "triangles": [
                {{"v": [[{a},{b},0],[{c},{d},0],[{e},{f},0]], "color": [1, 0.5, 0.25]}}]}}"#,
            a = 1.3 * k,
            b = 0.7 * k,
            c = 7.2 * k,
            d = 2.1 * k,
            e = 2.4 * k,
            f = 5.9 * k
        )
    };
    let small = write(dir.path(), "small.json", scene(8, 6, 1.0).as_bytes());
    let big = write(dir.path(), "big.json", scene(16, 12, 2.0).as_bytes());
    let render = |args: &[&str], out: &str| {
        let out = dir.path().join(out);
        linesample()
            .arg("render")
            .args(args)
            .arg("-o")
            .arg(&out)
            .arg("-q")
            .assert()
            .success();
        let (px, samples) = read_png(&out);
        assert_eq!(samples, 3);
        let decoder = png::Decoder::new(std::fs::File::open(&out).unwrap());
        let width = decoder.read_info().unwrap().info().width as usize;
        (px, width)
    };
    let scaled = render(&[&small, "--scale", "2"], "scaled.png");
    let written = render(&[&big], "written.png");
    assert_eq!(scaled.1, 16);
    assert_eq!(scaled, written);
    let cropped = render(&[&small, "--width", "4"], "cropped.png");
    let whole = render(&[&small], "whole.png");
    assert_eq!((cropped.1, whole.1), (4, 8));
    // The crop shows the left half: the triangle's part there, not the whole triangle
    // squeezed (a squeezed one would cover more of the 4 columns).
    let lit = |(px, w): &(Vec<u8>, usize), cols: usize| {
        px.chunks(w * 3)
            .flat_map(|row| row[..cols * 3].iter().step_by(3))
            .filter(|&&r| r > 0)
            .count()
    };
    assert_eq!(lit(&cropped, 4), lit(&whole, 4));
    let fails = tempfile::tempdir().unwrap();
    let e = render_fails(fails.path(), &[&small, "--scale", "0", "-q"]);
    assert!(
        e.starts_with("error: scale: must be a finite number above 0"),
        "{e}"
    );
}

/// The memory rule holds for animations too: `temporal-study` keeps every frame of every
/// method, and 100000 frames of 2048² grew without bound until killed; `animate` renders a
/// frame per thread. Both refuse up front, with the estimate, and create nothing.
#[test]
fn studies_and_animations_beyond_the_memory_budget_are_refused_before_starting() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let a = linesample()
        .args(["temporal-study", "builtin:comb-slide", "--frames", "100000"])
        .args([
            "--width",
            "2048",
            "--height",
            "2048",
            "--methods",
            "regular",
            "-q",
            "-o",
        ])
        .arg(&out)
        .assert()
        .failure();
    let err = String::from_utf8(a.get_output().stderr.clone()).unwrap();
    // 2 sequences × 100000 frames × 60 MiB (a 2048² image as MemoryEstimate counts it),
    // and one render (its filter tables are the 2 MiB of triangles).
    assert!(
        err.starts_with("error: the study would need about 12000062 MiB")
            && err.contains("frames kept 12000000")
            && err.contains("more than --max-memory 8192 MiB"),
        "{err}"
    );
    assert!(!out.exists());
    let out = dir.path().join("anim");
    let a = linesample()
        .args([
            "animate",
            "builtin:edge-creep",
            "--frames",
            "4",
            "--threads",
            "2",
        ])
        .args([
            "--width",
            "4096",
            "--height",
            "4096",
            "--max-memory",
            "300M",
            "-q",
            "-o",
        ])
        .arg(&out)
        .assert()
        .failure();
    let err = String::from_utf8(a.get_output().stderr.clone()).unwrap();
    assert!(
        err.starts_with("error: rendering 2 frames at once would need about 48")
            && err.contains("image 480")
            && err.contains("more than --max-memory 300 MiB"),
        "{err}"
    );
    assert!(!out.exists());
}

/// PLY and STL render from the command line, `--view` names its choices, and a glTF 1.0
/// file and a PLY with an extra element say what they are on stderr.
#[test]
fn ply_stl_views_and_asset_messages() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.png");
    let stl = write(
        dir.path(),
        "t.stl",
        b"solid\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n",
    );
    linesample()
        .args([
            "render", &stl, "-q", "--width", "8", "--height", "8", "--view", "top", "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    let (px, n) = read_png(&out);
    assert!(px.chunks(n).any(|p| p[0] > 0), "the triangle is drawn");
    let ply = write(
        dir.path(),
        "t.ply",
        b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nelement edge 1\nproperty int a\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n7\n",
    );
    let o = linesample()
        .args(["render", &ply, "--width", "8", "--height", "8", "-o"])
        .arg(&out)
        .assert()
        .success();
    let err = String::from_utf8(o.get_output().stderr.clone()).unwrap();
    let warning = format!("warning: {ply}: element 'edge' (1 item) skipped");
    assert_eq!(err.matches(&warning).count(), 1, "{err}");
    let o = linesample()
        .args(["render", &stl, "--view", "side", "-o"])
        .arg(&out)
        .assert()
        .failure();
    let err = String::from_utf8(o.get_output().stderr.clone()).unwrap();
    assert!(
        err.contains(
            "unknown view 'side' (expected one of front, back, left, right, top, bottom, iso)"
        ),
        "{err}"
    );
    let gltf = write(dir.path(), "old.gltf", br#"{"asset": {"version": "1.0"}}"#);
    let o = linesample()
        .args(["render", &gltf, "-o"])
        .arg(&out)
        .assert()
        .failure();
    let err = String::from_utf8(o.get_output().stderr.clone()).unwrap();
    assert!(
        err.contains("glTF 1.0 is not supported (only 2.0)"),
        "{err}"
    );
}

/// Decodes an EXR's RGB as `f32` bits, row-major.
fn read_exr_bits(path: &Path) -> Vec<[u32; 3]> {
    let back = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |size, _| (size.width(), vec![[0u32; 3]; size.area()]),
        |(w, px): &mut (usize, Vec<[u32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = [r, g, b].map(f32::to_bits);
        },
    )
    .unwrap();
    back.layer_data.channel_data.pixels.1
}

/// `render --stream` writes the same pixels as the in-memory render, to PNG and EXR, for a
/// line method (strips) and point sampling (bands with halos): in one band (the default
/// band, 32 MiB of pixels, is taller than the image) and in bands of 23 rows, which end
/// inside the engines' chunks and leave a short last band.
#[test]
fn streamed_renders_are_the_in_memory_renders() {
    let dir = tempfile::tempdir().unwrap();
    for method in ["line", "point:4"] {
        let run = |out: &Path, stream: &[&str]| {
            linesample()
                .args(["render", "builtin:starburst", "--method", method, "-q"])
                .args(["--width", "300", "--height", "200", "-o"])
                .arg(out)
                .args(stream)
                .assert()
                .success();
        };
        for stream in [&["--stream"][..], &["--stream", "--band-rows", "23"]] {
            let (a, b) = (dir.path().join("a.png"), dir.path().join("b.png"));
            run(&a, &[]);
            run(&b, stream);
            assert_eq!(read_png(&a), read_png(&b), "{method} PNG {stream:?}");
            let (a, b) = (dir.path().join("a.exr"), dir.path().join("b.exr"));
            run(&a, &[]);
            run(&b, stream);
            let bits = read_exr_bits(&b);
            assert_eq!(bits.len(), 300 * 200);
            assert_eq!(read_exr_bits(&a), bits, "{method} EXR {stream:?}");
        }
    }
}

/// Issue 33, item 14: messages that named the wrong problem. Each says what is wrong.
#[test]
fn messages_name_the_problem_not_a_neighbour() {
    let dir = tempfile::tempdir().unwrap();
    let fails = |args: &[&str]| {
        let a = linesample().args(args).assert().failure();
        String::from_utf8(a.get_output().stderr.clone()).unwrap()
    };
    let ok = |args: &[&str]| {
        let a = linesample().args(args).assert().success();
        String::from_utf8(a.get_output().stdout.clone()).unwrap()
    };
    // A textured built-in is not "unknown": it cannot be JSON.
    let e = fails(&["scene", "texture-checker"]);
    assert!(
        e.contains("holds texels, which the JSON scene format cannot"),
        "{e}"
    );
    // `frontier --scenes list` lists the cases (it said "no case named 'list'").
    let out = dir.path().join("f");
    let listed = ok(&["frontier", "--scenes", "list", "-o", out.to_str().unwrap()]);
    for case in [
        "fig5",
        "dense",
        "smooth-torus",
        "textured-torus",
        "spin",
        "moving-cube",
    ] {
        assert!(listed.contains(case), "{listed}");
    }
    assert!(!out.exists(), "listing made the output folder");
    // `--scale` too large names `--scale`, not `--width/--height`.
    let e = fails(&[
        "frontier",
        "--scale",
        "100",
        "--scenes",
        "fig5",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        e.contains("--scale 100: scene fig5 would be 25600×25600"),
        "{e}"
    );
    // A file where a folder of the output should be.
    let notes = dir.path().join("notes.json");
    std::fs::write(&notes, "{}").unwrap();
    let e = fails(&[
        "render",
        "builtin:edge",
        "-o",
        notes.join("x.png").to_str().unwrap(),
    ]);
    assert!(e.contains("notes.json is a file, not a directory"), "{e}");
    // Random bytes named `.glb`.
    let glb = dir.path().join("noise.glb");
    let noise: Vec<u8> = (0u32..200)
        .map(|k| (k.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    std::fs::write(&glb, noise).unwrap();
    let e = render_fails(dir.path(), &[glb.to_str().unwrap()]);
    assert!(e.contains("neither a GLB"), "{e}");
    // A negative size reaches the value's check, not clap's `-- -5` tip.
    let e = fails(&["render", "builtin:edge", "--width", "-5", "-o", "x.png"]);
    assert!(e.contains("invalid value '-5' for '--width"), "{e}");
    assert!(!e.contains("-- -5"), "{e}");
}

/// `frontier` on a moving scene (issue 31): every line method is measured against the exact
/// space-time reference (the hybrid too), into the table, the CSV and the plot.
#[test]
fn frontier_on_a_moving_scene_measures_every_line_method() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f");
    linesample()
        .args([
            "frontier", "--scenes", "swap", "--scale", "0.25", "--runs", "1",
        ])
        .args([
            "--methods",
            "line,line:hybrid,line:4:stochastic,point:16",
            "-o",
        ])
        .arg(&out)
        .assert()
        .success();
    let md = std::fs::read_to_string(out.join("frontier.md")).unwrap();
    assert!(
        md.contains("**swap**") && md.contains("| line:hybrid |"),
        "{md}"
    );
    let csv = std::fs::read_to_string(out.join("frontier.csv")).unwrap();
    let mut methods: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    methods.sort();
    assert_eq!(
        methods,
        ["line", "line:4:stochastic", "line:hybrid", "point:16"],
        "{csv}"
    );
    assert!(out.join("frontier-swap.svg").exists());
}

/// `--max-pieces`: out of range is refused by its own check, naming the range; a capped
/// line render runs (on the pixel engine) and a capped scanline render is refused with the
/// reason, before any file is written.
#[test]
fn max_pieces_is_checked_and_caps_on_the_pixel_engine() {
    let dir = tempfile::tempdir().unwrap();
    let deep = ["builtin:deep", "--count", "50", "--width", "16"];
    let deep = [&deep[..], &["--height", "16", "--quiet"]].concat();
    for bad in ["0", "-3", "x", "1048577"] {
        let out = dir.path().join("bad.png");
        let assert = linesample()
            .arg("render")
            .args(&deep)
            .args(["--max-pieces", bad, "-o"])
            .arg(&out)
            .assert()
            .failure();
        let err = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
        assert!(
            err.contains("--max-pieces") && err.contains("1..=1048576"),
            "{bad}: {err}"
        );
        assert!(!out.exists());
    }
    let out = dir.path().join("capped.exr");
    linesample()
        .arg("render")
        .args(&deep)
        .args(["--method", "line", "--max-pieces", "2", "-o"])
        .arg(&out)
        .assert()
        .success();
    assert!(out.exists());
    let args = [&deep[..], &["--engine", "scanline", "--max-pieces", "2"]].concat();
    let err = render_fails(dir.path(), &args);
    assert!(
        err.contains("cap on the pieces") && err.contains("pixel engine"),
        "{err}"
    );
}
