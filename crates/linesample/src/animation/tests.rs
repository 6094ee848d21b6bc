use super::*;
use glam::DVec3;

/// Two triangles; the first track moves triangle 0 only.
const DOC: &str = r#"{
  "scene": {"width": 16, "height": 16, "triangles": [
    {"v": [[0, 0, 0], [4, 0, 0], [0, 4, 0]]},
    {"v": [[8, 8, 0], [12, 8, 0], [8, 12, 0]]}]},
  "frames": 21,
  "tracks": [{"triangles": [0], "keys": [
    {"frame": 0, "translate": [0, 0, 0]},
    {"frame": 10, "translate": [10, 0, 1]}]}]
}"#;

fn err(text: &str) -> String {
    Animation::from_json(text).unwrap_err().to_string()
}

#[test]
fn translation_is_linear_between_keys_and_held_after() {
    let a = Animation::from_json(DOC).unwrap();
    assert_eq!(a.frames(), 21);
    let v0 = |f: u32| a.frame(f).triangles[0].v[0];
    assert_eq!(v0(0), DVec3::ZERO);
    assert_eq!(v0(5), DVec3::new(5.0, 0.0, 0.5));
    assert_eq!(v0(10), DVec3::new(10.0, 0.0, 1.0));
    assert_eq!(v0(20), DVec3::new(10.0, 0.0, 1.0));
    // The triangle outside the track never moves.
    assert_eq!(a.frame(7).triangles[1], a.base().triangles[1]);
}

#[test]
fn rotation_turns_x_towards_y_about_the_point() {
    let t = Transform {
        rotate_deg: 90.0,
        about: [1.0, 1.0],
        ..Transform::IDENTITY
    };
    let p = t.apply(DVec3::new(2.0, 1.0, 3.0));
    assert!((p - DVec3::new(1.0, 2.0, 3.0)).length() < 1e-15, "{p}");
    let s = Transform {
        scale: 2.0,
        about: [1.0, 1.0],
        translate: DVec3::new(0.0, 0.0, 1.0),
        ..Transform::IDENTITY
    };
    assert_eq!(
        s.apply(DVec3::new(2.0, 3.0, 0.0)),
        DVec3::new(3.0, 5.0, 1.0)
    );
}

#[test]
fn each_parameter_interpolates_between_the_keys_that_set_it() {
    let text = DOC.replace(
        r#"{"frame": 0, "translate": [0, 0, 0]},
    {"frame": 10, "translate": [10, 0, 1]}"#,
        r#"{"frame": 0, "rotate_deg": 0, "about": [0, 0]},
    {"frame": 4, "scale": 2},
    {"frame": 10, "rotate_deg": 90}"#,
    );
    let a = Animation::from_json(&text).unwrap();
    let t = a.track_transform(0, 5.0);
    // rotate: keys at 0 and 10 only, so halfway; scale: one key, held; about: held.
    assert!((t.rotate_deg - 45.0).abs() < 1e-12);
    assert_eq!((t.scale, t.about), (2.0, [0.0, 0.0]));
    assert_eq!(a.track_transform(0, 0.0).scale, 2.0);
    assert_eq!(t.translate, DVec3::ZERO);
    // Vertex (4, 0) at frame 10: turned 90° and doubled about the origin → (0, 8).
    let v = a.frame(10).triangles[0].v[1];
    assert!((v - DVec3::new(0.0, 8.0, 0.0)).length() < 1e-12, "{v}");
}

#[test]
fn default_track_selects_every_triangle_and_ranges_are_half_open() {
    let a = Animation::from_json(&DOC.replace(r#""triangles": [0], "#, "")).unwrap();
    assert_eq!(a.frame(10).triangles[1].v[0], DVec3::new(18.0, 8.0, 1.0));
    let a = Animation::from_json(&DOC.replace(r#""triangles": [0]"#, r#""triangles": [[1, 2]]"#))
        .unwrap();
    assert_eq!(a.frame(10).triangles[0].v[0], DVec3::ZERO);
    assert_eq!(a.frame(10).triangles[1].v[0], DVec3::new(18.0, 8.0, 1.0));
}

#[test]
fn errors_name_the_field() {
    let e = err(&DOC.replace("\"frames\"", "\"frame_count\""));
    assert!(e.contains("unknown field `frame_count`"), "{e}");
    let e = err(&DOC.replace("\"translate\": [10", "\"translat\": [10"));
    assert!(e.contains("unknown field `translat`"), "{e}");
    let e = err(&DOC.replace("\"frame\": 10", "\"frame\": 0"));
    assert!(
        e.starts_with("tracks[0].keys[1].frame: 0 is not after"),
        "{e}"
    );
    let e = err(&DOC.replace("[0], \"keys\"", "[0, 2], \"keys\""));
    assert_eq!(
        e,
        "tracks[0].triangles[1]: triangle 2 does not exist: the scene has 2 triangles"
    );
    let e = err(&DOC.replace("[0], \"keys\"", "[[1, 1]], \"keys\""));
    assert!(
        e.starts_with("tracks[0].triangles[0]: range [1, 1) is empty"),
        "{e}"
    );
    let e = err(&DOC.replace("\"translate\": [0, 0, 0]", "\"scale\": 0"));
    assert_eq!(
        e,
        "tracks[0].keys[0].scale: must be positive and finite, got 0"
    );
    let e = err(&DOC.replace("\"translate\": [0, 0, 0]", "\"translate\": [1e999, 0, 0]"));
    assert!(e.starts_with("line"), "{e}");
    let e = err(&DOC.replace(", \"translate\": [0, 0, 0]", ""));
    assert!(
        e.starts_with("tracks[0].keys[0]: the key sets nothing"),
        "{e}"
    );
    let e = err(&DOC.replace("\"frames\": 21", "\"frames\": 0"));
    assert!(e.starts_with("frames: must be between 1"), "{e}");
    let e = err(&DOC.replace(
        "\"scene\":",
        "\"scene_builtin\": {\"name\": \"edge\"}, \"scene\":",
    ));
    assert!(e.contains("not both"), "{e}");
    let e = err(r#"{"frames": 3}"#);
    assert!(e.starts_with("scene: missing"), "{e}");
    let e = err(r#"{"scene_builtin": {"name": "nope"}, "frames": 3}"#);
    assert!(
        e.starts_with("scene_builtin: unknown built-in scene 'nope'"),
        "{e}"
    );
    let e = err(&DOC.replace("[0, 4, 0]]}", "[0, 4, 0]], \"color\": [-1, 0, 0]}"));
    assert!(e.starts_with("scene.triangles[0].color: "), "{e}");
}

#[test]
fn a_triangle_in_two_tracks_is_refused() {
    let two = DOC.replace(
        "]}]\n}",
        "]}, {\"keys\": [{\"frame\": 0, \"scale\": 2}]}]\n}",
    );
    let e = err(&two);
    assert!(
        e.starts_with("tracks[1].triangles: triangle 0 is already moved by tracks[0]"),
        "{e}"
    );
}

const CAMERA: &str = r#"{
  "scene": {"width": 8, "height": 8,
    "camera": {"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
               "fov_y_deg": 60},
    "triangles": [{"v": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]}]},
  "frames": 11,
  "camera_keys": [{"frame": 0, "eye": [0, 0, 5]}, {"frame": 10, "eye": [2, 0, 5], "fov_y_deg": 40}]
}"#;

#[test]
fn camera_keys_interpolate_the_eye_and_hold_unkeyed_fields() {
    let a = Animation::from_json(CAMERA).unwrap();
    let cam = a.frame(5).camera.unwrap();
    assert!((cam.eye - DVec3::new(1.0, 0.0, 5.0)).length() < 1e-12);
    // fov has one key (at 10), so it is 40° on every frame: tan(20°).
    let crate::camera::Projection::Perspective { tan_half_fov, .. } = cam.projection else {
        panic!("perspective expected")
    };
    assert!((tan_half_fov - 20f64.to_radians().tan()).abs() < 1e-12);
}

#[test]
fn camera_errors_name_the_frame_and_field() {
    let e = err(&CAMERA.replace("\"eye\": [2, 0, 5]", "\"eye\": [0, 0, -5]"));
    assert!(
        e.starts_with("camera_keys (at frame 5).camera.target: equals the eye"),
        "{e}"
    );
    let e = err(&CAMERA.replace("\"fov_y_deg\": 40", "\"height\": 4"));
    assert!(
        e.starts_with("camera_keys[1].height: does not apply to the scene's perspective camera"),
        "{e}"
    );
    let e = err(&DOC.replace(
        "\"frames\": 21",
        "\"frames\": 21, \"camera_keys\": [{\"frame\": 0, \"up\": [0, 1, 0]}]",
    ));
    assert!(
        e.starts_with("camera_keys: the base scene has no camera"),
        "{e}"
    );
}

/// A shutter blurs each frame over the tracks' motion about its time (issue 31): frame 5
/// with a 180° shutter moves from frame 4.75's place to frame 5.25's; a frame where the
/// track holds still (past its last key) does not move; untracked triangles stand still;
/// shutters outside (0, 1] are refused by name.
#[test]
fn a_shutter_moves_each_frame_over_its_interval() {
    let a = Animation::from_json(DOC)
        .unwrap()
        .with_shutter(0.5)
        .unwrap();
    let t = &a.frame(5).triangles[0];
    assert_eq!(t.v[0], DVec3::new(4.75, 0.0, 0.475));
    assert_eq!(t.v_end.unwrap()[0], DVec3::new(5.25, 0.0, 0.525));
    assert!(a.frame(5).is_moving());
    assert!(!a.frame(15).is_moving());
    assert!(!a.frame(5).triangles[1].moves());
    // Frame 0's shutter opens before the first key, where the track holds its first value.
    assert_eq!(a.frame(0).triangles[0].v[0], DVec3::ZERO);
    for bad in [0.0, -0.5, 1.5, f64::NAN] {
        let e = Animation::from_json(DOC)
            .unwrap()
            .with_shutter(bad)
            .unwrap_err();
        assert!(
            e.to_string().starts_with("shutter: must be in (0, 1]"),
            "{e}"
        );
    }
}

/// A perspective camera over two triangles at different depths, its keys given by `keys`.
fn camera_animation(keys: &str, tracks: &str) -> Animation {
    Animation::from_json(&format!(
        r#"{{
  "scene": {{"width": 24, "height": 16, "background": [0.1, 0.1, 0.1],
    "camera": {{"type": "perspective", "eye": [0, 0, 6], "target": [0, 0, 0], "up": [0, 1, 0],
               "fov_y_deg": 50}},
    "triangles": [{{"v": [[-1, -1, 0], [1, -1, 0], [0, 1, 0]], "color": [1, 0.5, 0]}},
                  {{"v": [[-2, 0, -2], [0.5, -1.5, -1], [0.5, 1.5, -1.5]], "color": [0, 0.4, 1]}}]}},
  "frames": 11,
  "camera_keys": {keys},
  "tracks": {tracks}
}}"#
    ))
    .unwrap()
}

/// Where `scene`'s triangle `k` is on screen at shutter time `t`.
fn on_screen(scene: &Scene, k: usize, t: f64) -> [DVec3; 3] {
    let cam = scene.camera.unwrap();
    scene.triangles[k]
        .vertices_at(t)
        .map(|p| cam.project(cam.to_view(p)))
}

/// A camera that moves within the shutter blurs the frame (issue 31): at each end of the
/// shutter the frame's camera sees every vertex where the camera of that end sees it, for an
/// eye that orbits, a target that moves and a zoom, to 1e-9 px (rounding of the two changes
/// of basis; depth to 1e-12).
#[test]
fn a_moving_camera_blurs_as_the_scene_moving_relative_to_it() {
    let a = camera_animation(
        r#"[{"frame": 0, "eye": [0, 0, 6], "fov_y_deg": 50},
            {"frame": 10, "eye": [4, 2, 4], "target": [0.5, 0, 0], "fov_y_deg": 35}]"#,
        "[]",
    )
    .with_shutter(0.75)
    .unwrap();
    let track = a.camera_track.as_ref().unwrap();
    for f in [0, 3, 7] {
        let frame = a.frame(f);
        assert!(frame.is_moving(), "frame {f}");
        assert_eq!(
            frame.camera,
            a.cameras.as_ref().unwrap().get(f as usize).copied()
        );
        for (end, t) in [(0.0, f as f64 - 0.375), (1.0, f as f64 + 0.375)] {
            let cam = validate::camera_at(track, t, a.base()).unwrap();
            for k in 0..2 {
                let want = a.base().triangles[k].v.map(|p| cam.project(cam.to_view(p)));
                let got = on_screen(&frame, k, end);
                for (g, w) in got.iter().zip(want) {
                    assert!((g.truncate() - w.truncate()).length() < 1e-9, "{g} {w}");
                    assert!((g.z - w.z).abs() < 1e-12, "{g} {w}");
                }
            }
        }
    }
}

/// A camera sliding sideways blurs exactly as the world sliding the other way under a still
/// camera (the two motions are the same in view space): the same screen positions at both
/// ends and mid-shutter, to 1e-9 px, and images within 1e-9 under `line` and `analytic`.
#[test]
fn a_sliding_camera_blurs_as_the_world_sliding_the_other_way() {
    let sliding_camera = camera_animation(
        r#"[{"frame": 0, "eye": [-10, 0, 6], "target": [-10, 0, 0]},
            {"frame": 10, "eye": [10, 0, 6], "target": [10, 0, 0]}]"#,
        "[]",
    )
    .with_shutter(1.0)
    .unwrap();
    let sliding_world = camera_animation(
        "[]",
        r#"[{"keys": [{"frame": 0, "translate": [10, 0, 0]}, {"frame": 10, "translate": [-10, 0, 0]}]}]"#,
    )
    .with_shutter(1.0)
    .unwrap();
    let (a, b) = (sliding_camera.frame(5), sliding_world.frame(5));
    assert!(a.is_moving() && b.is_moving());
    for k in 0..2 {
        for t in [0.0, 0.5, 1.0] {
            for (p, q) in on_screen(&a, k, t).iter().zip(on_screen(&b, k, t)) {
                assert!((*p - q).length() < 1e-9, "triangle {k} at {t}: {p} {q}");
            }
        }
    }
    for method in ["line", "analytic"] {
        let o = crate::render::RenderOptions {
            method: method.parse().unwrap(),
            ..Default::default()
        };
        let (ia, ib) = (
            crate::render::render(&a, &o, None).unwrap(),
            crate::render::render(&b, &o, None).unwrap(),
        );
        let worst = crate::metrics::max_abs_error(&ia, &ib).unwrap();
        assert!(worst < 1e-9, "{method}: {worst}");
        // And the blur is there: the front triangle moves 5.7 px within the shutter, so the
        // frame differs from its mid-shutter instant by far more than line sampling's own
        // error (measured 0.57 under line, 0.49 under analytic).
        let unblurred = a.at(0.5);
        let iu = crate::render::render(&unblurred, &o, None).unwrap();
        let blur = crate::metrics::max_abs_error(&ia, &iu).unwrap();
        assert!(blur > 0.3, "{method}: {blur}");
    }
}

/// A camera that holds still over a frame's shutter (past its last key) leaves the frame as
/// it was without a shutter, bit for bit; a camera that is invalid at a shutter's end (the
/// eye passing through the target between two frames) is refused by `with_shutter`, naming
/// the time.
#[test]
fn a_still_camera_changes_nothing_and_a_bad_shutter_camera_is_refused() {
    let keys = r#"[{"frame": 0, "eye": [0, 0, 6]}, {"frame": 4, "eye": [1, 0, 6]}]"#;
    let a = camera_animation(keys, "[]");
    let blurred = a.clone().with_shutter(0.5).unwrap();
    assert_eq!(blurred.frame(8), a.frame(8));
    assert!(!blurred.frame(8).is_moving());
    assert!(blurred.frame(2).is_moving());
    let through = camera_animation(
        r#"[{"frame": 0, "eye": [0, 0, 6]}, {"frame": 1, "eye": [0, 0, -6]}]"#,
        "[]",
    );
    let e = through.with_shutter(1.0).unwrap_err().to_string();
    assert!(
        e.starts_with("camera_keys (at frame 0.5).camera.target: equals the eye"),
        "{e}"
    );
}
