//! Meshes through the renderer: the same mesh renders the same image from OBJ, glTF, GLB and
//! JSON; closed meshes render without cracks under perspective with near-plane clipping.

mod common;

use common::*;
use glam::DVec3;
use linesample::camera::CameraDesc;
use linesample::scene::TriangleDesc;
use linesample::{render, Image, Method, RenderOptions, Scene, SceneDesc};
use linesample_mesh::load;
use std::path::Path;

fn camera() -> CameraDesc {
    CameraDesc::Perspective {
        eye: [1.5, 1.0, 3.0],
        target: [0.0, 0.0, 0.0],
        up: [0.0, 1.0, 0.0],
        fov_y_deg: 50.0,
        near: Some(0.1),
    }
}

/// Loads `path`, puts the shared camera and size on it, and renders it.
fn render_file(path: &Path, method: Method) -> Image {
    let mut l = load(path).unwrap();
    l.desc.width = 40;
    l.desc.height = 32;
    l.desc.background = [0.1, 0.2, 0.3];
    l.desc.camera = Some(camera());
    let scene = l.into_scene().unwrap();
    render(
        &scene,
        &RenderOptions {
            method,
            ..Default::default()
        },
        None,
    )
    .unwrap()
}

#[test]
fn obj_gltf_glb_and_json_render_the_same_image() {
    let dir = tempfile::tempdir().unwrap();
    // Positions rounded to f32 so that every format holds exactly the same numbers; colours
    // are exact in f32 too.
    let m = icosphere(1).f32_exact();
    let (red, blue) = ([1.0, 0.25, 0.0], [0.0, 0.5, 0.75]);
    write(
        dir.path(),
        "m.mtl",
        format!(
            "newmtl red\nKd {} {} {}\nnewmtl blue\nKd {} {} {}\n",
            red[0], red[1], red[2], blue[0], blue[1], blue[2]
        )
        .as_bytes(),
    );
    let obj = write(
        dir.path(),
        "m.obj",
        obj_text(&m, Some("m.mtl"), &[("red", 0, 30), ("blue", 30, 80)]).as_bytes(),
    );
    let groups = [(red, 0, 30), (blue, 30, 80)];
    let (gj, _) = gltf_json(&m, &groups, &Storage::DataUri);
    let gltf = write(dir.path(), "m.gltf", gj.as_bytes());
    let (bj, bin) = gltf_json(&m, &groups, &Storage::Glb);
    let glb_path = write(dir.path(), "m.glb", &glb(&bj, &bin));
    // The JSON scene lists the triangles themselves.
    let triangles = m
        .faces
        .iter()
        .enumerate()
        .map(|(k, f)| {
            TriangleDesc::flat(
                f.map(|i| m.verts[i as usize]),
                if k < 30 { red } else { blue },
            )
        })
        .collect();
    let desc = SceneDesc {
        width: 40,
        height: 32,
        background: [0.1, 0.2, 0.3],
        camera: Some(camera()),
        cull_backfaces: false,
        triangles,
        meshes: Vec::new(),
    };
    let json = write(dir.path(), "m.json", desc.to_json().as_bytes());
    // A JSON scene that places the OBJ as a mesh.
    let mut with_mesh: SceneDesc = desc.clone();
    with_mesh.triangles.clear();
    with_mesh.meshes = vec![linesample::scene::MeshDesc {
        path: "m.obj".into(),
        transform: None,
        color: None,
    }];
    let json_mesh = write(dir.path(), "mesh.json", with_mesh.to_json().as_bytes());

    for method in [Method::Line, Method::Regular] {
        let want = render_file(&json, method);
        // Not a trivial image: both colours and the background appear.
        let has = |c: [f32; 3]| {
            want.pixels
                .iter()
                .any(|p| p.iter().zip(c).all(|(a, b)| (a - b).abs() < 1e-6))
        };
        assert!(has([1.0, 0.25, 0.0]) && has([0.0, 0.5, 0.75]) && has([0.1, 0.2, 0.3]));
        for p in [&obj, &gltf, &glb_path, &json_mesh] {
            let got = render_file(p, method);
            // Exactly equal: the same triangles in the same order with the same numbers.
            assert!(
                got.pixels == want.pixels,
                "{} differs ({method:?})",
                p.display()
            );
        }
    }
}

/// A scene of one icosphere mesh under a camera.
fn sphere_scene(
    m: &TriMesh,
    cam: CameraDesc,
    size: (u32, u32),
    color: [f64; 3],
    bg: [f64; 3],
) -> Scene {
    let triangles = m
        .faces
        .iter()
        .map(|f| TriangleDesc::flat(f.map(|i| m.verts[i as usize]), color))
        .collect();
    SceneDesc {
        width: size.0,
        height: size.1,
        background: bg,
        camera: Some(cam),
        cull_backfaces: false,
        triangles,
        meshes: Vec::new(),
    }
    .validate()
    .unwrap()
}

/// How many triangles cross the near plane (some vertex nearer than `near`, some farther).
fn straddling(scene: &Scene) -> usize {
    let cam = scene.camera.unwrap();
    scene
        .triangles
        .iter()
        .filter(|t| {
            let z = t.v.map(|p| cam.to_view(p).z);
            z.iter().any(|&z| z < cam.near()) && z.iter().any(|&z| z >= cam.near())
        })
        .count()
}

#[test]
fn inside_a_closed_sphere_the_image_is_one_colour() {
    // Eye at the centre; the near plane (0.38) cuts the sphere in a circle at 67.7° off the
    // view axis, just outside the image's corner rays (65° for fov 100°, aspect 1.5), so
    // every pixel's ray meets the sphere beyond the near plane, while the triangles that
    // straddle the plane are clipped and partly visible near the image border.
    let color = [0.25, 0.5, 0.75];
    let cam = CameraDesc::Perspective {
        eye: [0.0, 0.0, 0.0],
        target: [0.3, -0.2, -1.0],
        up: [0.0, 1.0, 0.0],
        fov_y_deg: 100.0,
        near: Some(0.38),
    };
    let base = icosphere(3);
    for mesh in [base.clone(), base.flipped()] {
        let scene = sphere_scene(&mesh, cam.clone(), (48, 32), color, [1.0, 0.0, 0.0]);
        let clipped = straddling(&scene);
        assert!(
            clipped > 20,
            "only {clipped} triangles cross the near plane"
        );
        for method in [Method::Line, Method::Regular] {
            let img = render(
                &scene,
                &RenderOptions {
                    method,
                    ..Default::default()
                },
                None,
            )
            .unwrap();
            let worst = img
                .pixels
                .iter()
                .map(|p| {
                    (0..3)
                        .map(|c| (p[c] as f64 - color[c]).abs())
                        .fold(0.0, f64::max)
                })
                .fold(0.0, f64::max);
            // f32 pixels: 1e-6 is a few ulps at these values; a crack shows red (≥ 1e-3
            // for any gap wider than a thousandth of a pixel along a line sample).
            assert!(worst < 1e-6, "{method:?}: deviation {worst}");
        }
    }
}

#[test]
fn a_sphere_seen_from_outside_has_no_background_inside_its_silhouette() {
    let color = [0.9, 0.8, 0.1];
    let bg = [0.0, 0.0, 1.0];
    // Eye at distance 1.6; the near plane (0.75) cuts the front of the sphere, opening it:
    // through the hole one sees the inside of the far side, which is the same colour.
    let eye = DVec3::new(0.0, 0.3, 1.0).normalize() * 1.6;
    let cam = CameraDesc::Perspective {
        eye: eye.to_array(),
        target: [0.0, 0.0, 0.0],
        up: [0.0, 1.0, 0.0],
        fov_y_deg: 80.0,
        near: Some(0.75),
    };
    let (w, h) = (40u32, 40u32);
    let base = icosphere(3);
    for mesh in [base.clone(), base.flipped()] {
        let scene = sphere_scene(&mesh, cam.clone(), (w, h), color, bg);
        assert!(straddling(&scene) > 20);
        let c = scene.camera.unwrap();
        let img = render(&scene, &RenderOptions::default(), None).unwrap();
        // Angular radius of the silhouette of the inscribed sphere (radius ≥ cos of the
        // largest vertex-to-face-centre angle; 0.995 is safe for 3 subdivisions).
        let inner = (0.995f64 / 1.6).asin();
        // One pixel subtends at most this angle; the filter reaches 1 pixel from the centre.
        let px = (40f64.to_radians().tan() * 2.0 / h as f64).atan();
        let mut inside = 0;
        let mut outside_bg = 0;
        for j in 0..h {
            for i in 0..w {
                // The pixel centre's ray, in world space.
                let x = ((i as f64 + 0.5) / w as f64 * 2.0 - 1.0) * 40f64.to_radians().tan();
                let y = (1.0 - (j as f64 + 0.5) / h as f64 * 2.0) * 40f64.to_radians().tan();
                let d = (c.forward + c.right * x + c.up * y).normalize();
                let angle = d.dot(-c.eye.normalize()).acos();
                let p = img.pixels[(j * w + i) as usize];
                if angle < inner - 2.0 * px {
                    inside += 1;
                    let dev = (0..3)
                        .map(|k| (p[k] as f64 - color[k]).abs())
                        .fold(0.0, f64::max);
                    assert!(dev < 1e-6, "pixel ({i}, {j}) deviates by {dev}");
                } else if angle > (1.0f64 / 1.6).asin() + 2.0 * px {
                    outside_bg += 1;
                    assert!(
                        (p[2] - 1.0).abs() < 1e-6,
                        "pixel ({i}, {j}) is not background"
                    );
                }
            }
        }
        assert!(
            inside > 300 && outside_bg > 100,
            "{inside} inside, {outside_bg} outside"
        );
    }
}
