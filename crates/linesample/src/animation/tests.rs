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
