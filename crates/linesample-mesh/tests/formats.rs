//! What each format reads, on fixtures written by the tests' own writers.

mod common;

use common::*;
use glam::DVec3;
use linesample::camera::CameraDesc;
use linesample_mesh::{load, load_mesh, load_scene, FileKind};

fn area(t: &linesample::scene::Triangle) -> f64 {
    (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).length() / 2.0
}

#[test]
fn obj_concave_polygons_quads_materials_and_relative_mtl() {
    let dir = tempfile::tempdir().unwrap();
    // The MTL lives in a subfolder and is named relative to the OBJ, which is itself in a
    // subfolder of where the test runs from.
    write(
        dir.path(),
        "models/mats/m.mtl",
        b"# mtl\nnewmtl red\nKa 0 0 0\nKd 1 0 0\nNs 10\nnewmtl blue\nKd 0 0 0.5\nmap_Kd tex.png\n",
    );
    let obj = "mtllib mats/m.mtl\n\
               v 0 0 0\nv 3 0 0\nv 3 1 0\nv 1 1 0\nv 1 3 0\nv 0 3 0\n\
               v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
               vn 0 0 1\nvt 0 0\n\
               o lshape\nusemtl red\nf 1/1/1 2/1/1 3/1/1 4/1/1 5/1/1 6/1/1\n\
               o quad\nusemtl blue\nf 7//1 8//1 9//1 10//1\n";
    let p = write(dir.path(), "models/shape.obj", obj.as_bytes());
    let m = load_mesh(&p).unwrap();
    // The quad's material names a texture, but its faces give no texture coordinates.
    assert_eq!(
        m.warnings,
        ["object 'quad': its material has map_Kd 'tex.png' but not every face vertex of the file has texture coordinates (vt); drawn untextured"]
    );
    // The L (area 5) becomes 4 triangles, the quad 2; colours from Kd.
    assert_eq!(m.triangles.len(), 6);
    let red: Vec<_> = m
        .triangles
        .iter()
        .filter(|t| t.colors[0] == DVec3::X)
        .collect();
    let blue: Vec<_> = m
        .triangles
        .iter()
        .filter(|t| t.colors[0] == DVec3::new(0.0, 0.0, 0.5))
        .collect();
    assert_eq!((red.len(), blue.len()), (4, 2));
    let red_area: f64 = red.iter().map(|t| area(t)).sum();
    assert!((red_area - 5.0).abs() < 1e-12, "{red_area}");
    // No triangle of the L covers the notch (2, 2) (a fan from vertex 1 would).
    for t in &red {
        let c = (t.v[0] + t.v[1] + t.v[2]) / 3.0;
        assert!(!(c.x > 1.0 && c.y > 1.0), "triangle in the notch: {t:?}");
    }
}

#[test]
fn obj_vertex_colours_and_missing_mtl_warning() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "c.obj",
        b"mtllib nowhere.mtl\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nusemtl ghost\nf 1 2 3\n",
    );
    let m = load_mesh(&p).unwrap();
    assert_eq!(m.triangles[0].colors, [DVec3::X, DVec3::Y, DVec3::Z]);
    assert!(
        m.warnings
            .iter()
            .any(|w| w.starts_with("material library 'nowhere.mtl' not loaded")),
        "{:?}",
        m.warnings
    );
    assert!(
        m.warnings.iter().any(|w| w.contains("material 'ghost'")),
        "{:?}",
        m.warnings
    );
    // Through `load`, warnings name the file.
    let l = load(&p).unwrap();
    assert!(
        l.warnings[0].starts_with(&p.display().to_string()),
        "{:?}",
        l.warnings
    );
}

fn quad_mesh() -> TriMesh {
    TriMesh {
        verts: vec![
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [2.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
        faces: vec![[0, 1, 2], [0, 2, 3]],
    }
}

#[test]
fn gltf_embedded_external_and_glb_read_the_same_triangles() {
    let dir = tempfile::tempdir().unwrap();
    let m = quad_mesh();
    let groups = [([0.5, 0.25, 1.0], 0, 1), ([1.0, 1.0, 1.0], 1, 2)];
    let (j1, _) = gltf_json(&m, &groups, &Storage::DataUri);
    let (j2, bin) = gltf_json(&m, &groups, &Storage::External("sub%20dir/q.bin"));
    let (j3, _) = gltf_json(&m, &groups, &Storage::Glb);
    write(dir.path(), "sub dir/q.bin", &bin);
    let a = load_mesh(&write(dir.path(), "a.gltf", j1.as_bytes())).unwrap();
    let b = load_mesh(&write(dir.path(), "b.gltf", j2.as_bytes())).unwrap();
    let c = load_mesh(&write(dir.path(), "c.glb", &glb(&j3, &bin))).unwrap();
    assert_eq!(a.triangles.len(), 2);
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert_eq!(a.triangles[0].v[1], DVec3::new(2.0, 0.0, 0.0));
    assert_eq!(a.triangles[0].colors[0], DVec3::new(0.5, 0.25, 1.0));
    assert_eq!(a.triangles[1].colors[0], DVec3::ONE);
}

/// A glTF document around one raw buffer, for tests that need unusual accessors.
fn doc(body: &str, bin: &[u8]) -> String {
    format!(
        r#"{{"asset": {{"version": "2.0"}}, {body},
            "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}]}}"#,
        bin.len(),
        b64(bin)
    )
}

fn f32s(xs: &[f32]) -> Vec<u8> {
    xs.iter().flat_map(|x| x.to_le_bytes()).collect()
}

#[test]
fn gltf_node_graph_transforms_strips_and_colours() {
    let dir = tempfile::tempdir().unwrap();
    // Positions (4 × VEC3 f32, 48 bytes), u8 RGB normalized colours (4 × 4 bytes padded
    // with stride 4), u16 strip indices.
    let mut bin = f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0., 1., 1., 0.]);
    bin.extend([255, 0, 0, 0, 0, 255, 0, 0, 0, 0, 255, 0, 255, 255, 255, 0]);
    bin.extend([0u16, 1, 2, 3].iter().flat_map(|i| i.to_le_bytes()));
    let body = r#""scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
          {"translation": [10, 0, 0], "children": [1, 2]},
          {"mesh": 0, "scale": [2, 2, 2]},
          {"mesh": 1, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1]},
          {"mesh": 0, "translation": [99, 99, 99]}
        ],
        "meshes": [
          {"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "indices": 2, "mode": 5,
                           "material": 0}]},
          {"primitives": [{"attributes": {"POSITION": 0}}, {"attributes": {"POSITION": 0}, "mode": 1}]}
        ],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 0.2]}}],
        "accessors": [
          {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
           "min": [0,0,0], "max": [1,1,0]},
          {"bufferView": 1, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC3"},
          {"bufferView": 2, "componentType": 5123, "count": 4, "type": "SCALAR"}
        ],
        "bufferViews": [
          {"buffer": 0, "byteOffset": 0, "byteLength": 48},
          {"buffer": 0, "byteOffset": 48, "byteLength": 16, "byteStride": 4},
          {"buffer": 0, "byteOffset": 64, "byteLength": 8}
        ]"#;
    let text = doc(body, &bin);
    let m = load_mesh(&write(dir.path(), "g.gltf", text.as_bytes())).unwrap();
    // Mesh 0 (strip of 4 → 2 triangles) under node 1: scale 2 then the parent's +10 x.
    // Mesh 1 (non-indexed: 4 vertices → 1 triangle; the line primitive skipped) at z = 5.
    // Node 3 is not in the scene.
    assert_eq!(m.triangles.len(), 3, "{:?}", m.triangles);
    assert_eq!(
        m.triangles[0].v,
        [
            DVec3::new(10.0, 0.0, 0.0),
            DVec3::new(12.0, 0.0, 0.0),
            DVec3::new(10.0, 2.0, 0.0)
        ]
    );
    // Strip's second triangle is (1, 3, 2).
    assert_eq!(m.triangles[1].v[1], DVec3::new(12.0, 2.0, 0.0));
    // COLOR_0 × baseColorFactor (alpha ignored).
    assert_eq!(
        m.triangles[0].colors,
        [
            DVec3::new(0.5, 0.0, 0.0),
            DVec3::new(0.0, 0.5, 0.0),
            DVec3::new(0.0, 0.0, 0.5)
        ]
    );
    assert_eq!(m.triangles[2].v[0], DVec3::new(10.0, 0.0, 5.0));
    assert_eq!(m.triangles[2].colors[0], DVec3::ONE);
    assert!(
        m.warnings.iter().any(|w| w.contains("point/line")),
        "{:?}",
        m.warnings
    );
}

#[test]
fn gltf_mirroring_transform_keeps_front_faces_front() {
    let dir = tempfile::tempdir().unwrap();
    let bin = f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0.]);
    let body = r#""scenes": [{"nodes": [0, 1]}],
        "nodes": [{"mesh": 0}, {"mesh": 0, "scale": [-1, 1, 1]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0,0,0], "max": [1,1,0]}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}]"#;
    let m = load_mesh(&write(dir.path(), "m.gltf", doc(body, &bin).as_bytes())).unwrap();
    let n = |t: &linesample::scene::Triangle| (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]);
    // Both face +z (counter-clockwise seen from +z) although one is mirrored in x.
    assert!(n(&m.triangles[0]).z > 0.0 && n(&m.triangles[1]).z > 0.0);
    assert_eq!(m.triangles[1].v[0], DVec3::ZERO);
    assert!(m.triangles[1].v.contains(&DVec3::new(-1.0, 0.0, 0.0)));
}

#[test]
fn gltf_float_and_u16_colours() {
    let dir = tempfile::tempdir().unwrap();
    let mut bin = f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0.]);
    bin.extend(f32s(&[
        0.25, 0.5, 1.0, 0.0, 1.0, 0.0, 0.0, 0.5, 0.0, 0.0, 1.0, 1.0,
    ]));
    bin.extend(
        [65535u16, 0, 0, 0, 0, 65535, 0, 0, 0, 0, 65535, 0]
            .iter()
            .flat_map(|x| x.to_le_bytes()),
    );
    let body = r#""scenes": [{"nodes": [0, 1]}],
        "nodes": [{"mesh": 0}, {"mesh": 1}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}}]},
                   {"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 2}}]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0,0,0], "max": [1,1,0]},
                      {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC4"},
                      {"bufferView": 2, "componentType": 5123, "normalized": true, "count": 3, "type": "VEC4"}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 48},
                        {"buffer": 0, "byteOffset": 84, "byteLength": 24}]"#;
    let m = load_mesh(&write(dir.path(), "c.gltf", doc(body, &bin).as_bytes())).unwrap();
    assert_eq!(m.triangles[0].colors[0], DVec3::new(0.25, 0.5, 1.0));
    assert_eq!(m.triangles[0].colors[2], DVec3::new(0.0, 0.0, 1.0));
    assert_eq!(m.triangles[1].colors, [DVec3::X, DVec3::Y, DVec3::Z]);
}

#[test]
fn gltf_cameras_become_camera_descriptions() {
    let dir = tempfile::tempdir().unwrap();
    let bin = f32s(&[0., 0., 0., 1., 0., 0., 0., 1., 0.]);
    let body = |cam: &str| {
        format!(
            r#""scenes": [{{"nodes": [0, 1]}}],
            "nodes": [{{"mesh": 0}}, {{"camera": 0, "translation": [0, 0, 5]}}],
            "cameras": [{cam}],
            "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
            "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                           "min": [0,0,0], "max": [1,1,0]}}],
            "bufferViews": [{{"buffer": 0, "byteLength": 36}}]"#
        )
    };
    let persp = r#"{"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1, "aspectRatio": 2.0}}"#;
    let p = write(dir.path(), "p.gltf", doc(&body(persp), &bin).as_bytes());
    let m = load_mesh(&p).unwrap();
    let Some(CameraDesc::Perspective {
        eye,
        target,
        up,
        fov_y_deg,
        near,
    }) = m.camera
    else {
        panic!("{:?}", m.camera)
    };
    assert_eq!(
        (eye, target, up),
        ([0.0, 0.0, 5.0], [0.0, 0.0, 4.0], [0.0, 1.0, 0.0])
    );
    assert!((fov_y_deg - 0.5f64.to_degrees()).abs() < 1e-5);
    assert!((near.unwrap() - 0.1).abs() < 1e-7);
    // The aspect ratio shapes the default image; the camera frames the file as authored.
    let l = load(&p).unwrap();
    assert_eq!((l.desc.width, l.desc.height), (512, 256));
    let scene = load_scene(&p).unwrap();
    assert!(scene.camera.is_some());
    let ortho = r#"{"type": "orthographic", "orthographic": {"xmag": 3, "ymag": 1.5, "znear": 0, "zfar": 10}}"#;
    let m = load_mesh(&write(
        dir.path(),
        "o.gltf",
        doc(&body(ortho), &bin).as_bytes(),
    ))
    .unwrap();
    assert!(matches!(m.camera, Some(CameraDesc::Orthographic { height, .. }) if height == 3.0));
}

#[test]
fn json_scene_places_meshes_with_transforms_and_colour() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "m/tri.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    );
    let (j, _) = gltf_json(&quad_mesh(), &[], &Storage::DataUri);
    write(dir.path(), "m/quad.gltf", j.as_bytes());
    let scene = r#"{"width": 16, "height": 16,
        "camera": {"type": "perspective", "eye": [0,0,10], "target": [0,0,0], "up": [0,1,0], "fov_y_deg": 40},
        "triangles": [{"v": [[0,0,-1],[1,0,-1],[0,1,-1]], "color": [0, 1, 0]}],
        "meshes": [{"path": "m/tri.obj", "transform": {"translate": [5, 0, 0], "scale": [2, 2, 2]}},
                   {"path": "m/quad.gltf", "color": [0.5, 0, 0],
                    "transform": [[-1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}]}"#;
    let p = write(dir.path(), "scene.json", scene.as_bytes());
    let s = load_scene(&p).unwrap();
    assert_eq!(s.triangles.len(), 4);
    assert_eq!(s.triangles[0].colors[0], DVec3::Y);
    assert_eq!(
        s.triangles[1].v,
        [
            DVec3::new(5.0, 0.0, 0.0),
            DVec3::new(7.0, 0.0, 0.0),
            DVec3::new(5.0, 2.0, 0.0)
        ]
    );
    assert_eq!(s.triangles[2].colors, [DVec3::new(0.5, 0.0, 0.0); 3]);
    // The mirror (x → −x) keeps the quad's winding counter-clockwise seen from +z.
    let t = &s.triangles[2];
    assert!((t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).z > 0.0);
    assert!(t.v.iter().all(|v| v.x <= 0.0));
    assert_eq!(FileKind::of(&p), FileKind::Scene);
    // Errors name the scene file and the field, or the mesh file.
    let bad = scene.replace("m/tri.obj", "m/none.obj");
    let e = load_scene(&write(dir.path(), "bad.json", bad.as_bytes())).unwrap_err();
    assert!(
        e.path.ends_with("none.obj") && e.message.starts_with("cannot read"),
        "{e}"
    );
    let bad = scene.replace("m/tri.obj", "scene.json");
    let e = load_scene(&write(dir.path(), "bad2.json", bad.as_bytes())).unwrap_err();
    assert!(
        e.to_string()
            .contains("meshes[0].path: 'scene.json' is not a mesh file"),
        "{e}"
    );
    let bad = scene.replace("\"scale\": [2, 2, 2]", "\"scale\": [0, 2, 2]");
    let e = load_scene(&write(dir.path(), "bad3.json", bad.as_bytes())).unwrap_err();
    assert!(
        e.to_string()
            .contains("meshes[0].transform: the transform is singular"),
        "{e}"
    );
    let bad = scene.replace("\"camera\": {", "\"camera\": null, \"x\": {");
    let e = load_scene(&write(dir.path(), "bad4.json", bad.as_bytes())).unwrap_err();
    assert!(e.to_string().contains("unknown field `x`"), "{e}");
}
