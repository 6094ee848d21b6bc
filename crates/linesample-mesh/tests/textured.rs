//! Textured assets through the loaders, from fixtures written here by other means than the
//! readers: glTF JSON built with `serde_json`, GLB and binary buffers packed by hand, PNGs
//! written by hand (`common::png_rgb`, stored zlib blocks) or by the `image` crate's JPEG
//! encoder, OBJ and MTL as text. A textured quad and a textured box in glTF (external PNG;
//! data URIs), GLB (the image in a buffer view) and OBJ+MTL: the triangles' texture
//! coordinates, the decoded texels and the sampler are checked; `KHR_texture_transform`
//! against the matrices of its specification; hostile images and names are clear errors
//! naming the image.
//!
//! Coordinates written as f32 read back exactly (f32 → f64 is exact), so those comparisons
//! are exact; transformed ones are compared to 1e-6 (the extension's parameters are f32).

mod common;

use common::{b64, glb, png_rgb, write};
use glam::{DMat3, DVec2, DVec3};
use linesample::texture::{srgb_to_linear, Sampler, TexelFilter, Wrap};
use linesample_mesh::{load, load_mesh, Mesh};
use serde_json::{json, Value};
use std::path::Path;

/// A mesh with one texture coordinate pair per vertex.
struct UvMesh {
    pos: Vec<[f32; 3]>,
    uv: Vec<[f32; 2]>,
    idx: Vec<u32>,
}

/// A unit quad in the z = 0 plane facing +z, uv (0, 0) at its top-left corner (glTF's
/// convention: the image's first row at the top).
fn quad() -> UvMesh {
    UvMesh {
        pos: vec![[0., 0., 0.], [2., 0., 0.], [2., 1., 0.], [0., 1., 0.]],
        uv: vec![[0., 1.], [1., 1.], [1., 0.], [0., 0.]],
        idx: vec![0, 1, 2, 0, 2, 3],
    }
}

/// A cube of side 2 around the origin, four vertices per face (so each face has its own
/// uv square), faces counter-clockwise seen from outside.
fn cube() -> UvMesh {
    let mut m = UvMesh {
        pos: vec![],
        uv: vec![],
        idx: vec![],
    };
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let n = [0, 1, 2].map(|k| if k == axis { sign } else { 0.0 });
            // Two tangents with t1 × t2 = n.
            let t1 = [0, 1, 2].map(|k| if k == (axis + 1) % 3 { 1.0 } else { 0.0 });
            let t2 = cross(n, t1);
            let base = m.pos.len() as u32;
            for (a, b, uv) in [
                (-1., -1., [0., 1.]),
                (1., -1., [1., 1.]),
                (1., 1., [1., 0.]),
                (-1., 1., [0., 0.]),
            ] {
                m.pos.push([0, 1, 2].map(|k| n[k] + a * t1[k] + b * t2[k]));
                m.uv.push(uv);
            }
            m.idx.extend([0, 1, 2, 0, 2, 3].map(|k: u32| base + k));
        }
    }
    m
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A 4×2 RGB image, row-major from the top: red, green, blue, white / black, grey 128,
/// yellow, cyan.
const PIXELS: [[u8; 3]; 8] = [
    [255, 0, 0],
    [0, 255, 0],
    [0, 0, 255],
    [255, 255, 255],
    [0, 0, 0],
    [128, 128, 128],
    [255, 255, 0],
    [0, 255, 255],
];

fn checker_png() -> Vec<u8> {
    png_rgb(4, 2, &PIXELS, None)
}

/// Checks the decoded texels of [`PIXELS`] at their centres (u right, v down; sRGB
/// decoded to linear), which any sampler returns exactly at a centre.
fn assert_texels(mesh: &Mesh) {
    assert_eq!(mesh.textures.len(), 1);
    let t = &mesh.textures[0];
    assert_eq!(t.size(), (4, 2));
    for (k, p) in PIXELS.iter().enumerate() {
        let (i, j) = (k % 4, k / 4);
        let got = t.sample((i as f64 + 0.5) / 4.0, (j as f64 + 0.5) / 2.0);
        let want = DVec3::from_array(p.map(|c| f64::from(srgb_to_linear(c))));
        assert!(
            (got - want).abs().max_element() < 1e-6,
            "texel {i},{j}: {got} vs {want}"
        );
    }
}

/// Where the glTF buffer lives.
enum Buf {
    DataUri,
    File(&'static str),
    Glb,
}

/// Where the image lives.
enum Img<'a> {
    DataUri(&'a [u8]),
    File(&'a str),
    /// Appended to the buffer, in its own buffer view.
    View(&'a [u8]),
}

/// glTF JSON (and the binary buffer) for `m` with TEXCOORD_0 and a material whose
/// baseColorTexture is texture 0; `tex_info` is merged into the texture info, `root` into
/// the document (samplers, extensions, more attributes).
fn gltf_doc(m: &UvMesh, buf: Buf, img: Img, tex_info: Value, root: Value) -> (Value, Vec<u8>) {
    let mut bin = Vec::new();
    for p in &m.pos {
        p.iter().for_each(|x| bin.extend(x.to_le_bytes()));
    }
    let uv_at = bin.len();
    for t in &m.uv {
        t.iter().for_each(|x| bin.extend(x.to_le_bytes()));
    }
    let idx_at = bin.len();
    m.idx.iter().for_each(|i| bin.extend(i.to_le_bytes()));
    let mut views = vec![
        json!({"buffer": 0, "byteOffset": 0, "byteLength": uv_at}),
        json!({"buffer": 0, "byteOffset": uv_at, "byteLength": idx_at - uv_at}),
        json!({"buffer": 0, "byteOffset": idx_at, "byteLength": bin.len() - idx_at}),
    ];
    let image = match img {
        Img::DataUri(bytes) => json!({"uri": format!("data:image/png;base64,{}", b64(bytes))}),
        Img::File(name) => json!({"uri": name}),
        Img::View(bytes) => {
            while bin.len() % 4 != 0 {
                bin.push(0);
            }
            views.push(json!({"buffer": 0, "byteOffset": bin.len(), "byteLength": bytes.len()}));
            bin.extend(bytes);
            json!({"bufferView": 3, "mimeType": "image/png"})
        }
    };
    let mut buffer = json!({"byteLength": bin.len()});
    match buf {
        Buf::DataUri => {
            buffer["uri"] = json!(format!(
                "data:application/octet-stream;base64,{}",
                b64(&bin)
            ))
        }
        Buf::File(name) => buffer["uri"] = json!(name),
        Buf::Glb => {}
    }
    let lo = [0, 1, 2].map(|k| m.pos.iter().map(|p| p[k]).fold(f32::MAX, f32::min));
    let hi = [0, 1, 2].map(|k| m.pos.iter().map(|p| p[k]).fold(f32::MIN, f32::max));
    let mut info = json!({"index": 0});
    merge(&mut info, tex_info);
    let mut doc = json!({
        "asset": {"version": "2.0", "generator": "serde_json in the test"},
        "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
        "materials": [{"pbrMetallicRoughness": {
            "baseColorFactor": [1.0, 0.5, 0.25, 1.0], "baseColorTexture": info}}],
        "textures": [{"source": 0}],
        "images": [image],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": m.pos.len(), "type": "VEC3",
             "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5126, "count": m.uv.len(), "type": "VEC2"},
            {"bufferView": 2, "componentType": 5125, "count": m.idx.len(), "type": "SCALAR"}],
        "bufferViews": views,
        "buffers": [buffer],
    });
    merge(&mut doc, root);
    (doc, bin)
}

/// Merges the object `b` into `a`, recursively.
fn merge(a: &mut Value, b: Value) {
    match (a, b) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in b {
                merge(a.entry(k).or_insert(Value::Null), v);
            }
        }
        (a, b) => *a = b,
    }
}

/// The loaded triangles are the written ones in order, each with texture 0 and the
/// written coordinates, coloured by the base colour factor.
fn assert_triangles(mesh: &Mesh, m: &UvMesh, uv_of: impl Fn([f32; 2]) -> DVec2) {
    assert_eq!(mesh.triangles.len(), m.idx.len() / 3);
    for (t, f) in mesh.triangles.iter().zip(m.idx.chunks(3)) {
        let v = [0, 1, 2].map(|k| DVec3::from_array(m.pos[f[k] as usize].map(f64::from)));
        assert_eq!(t.v, v);
        let tex = t.tex.expect("textured");
        assert_eq!(tex.texture, 0);
        assert_eq!(tex.uv, [0, 1, 2].map(|k| uv_of(m.uv[f[k] as usize])));
    }
}

fn same_uv(uv: [f32; 2]) -> DVec2 {
    DVec2::new(uv[0].into(), uv[1].into())
}

#[test]
fn gltf_quad_with_an_external_png_and_its_sampler() {
    let dir = tempfile::tempdir().unwrap();
    let m = quad();
    let sampler = json!({"samplers": [{"wrapS": 33071, "wrapT": 33648, "magFilter": 9728}],
                         "textures": [{"source": 0, "sampler": 0}]});
    let (doc, bin) = gltf_doc(
        &m,
        Buf::File("quad.bin"),
        Img::File("tex/checker%20a.png"),
        json!({}),
        sampler,
    );
    write(dir.path(), "quad.bin", &bin);
    write(dir.path(), "tex/checker a.png", &checker_png());
    let path = write(dir.path(), "quad.gltf", doc.to_string().as_bytes());
    let mesh = load_mesh(&path).unwrap();
    assert!(mesh.warnings.is_empty(), "{:?}", mesh.warnings);
    assert_triangles(&mesh, &m, same_uv);
    assert_texels(&mesh);
    assert_eq!(
        mesh.textures[0].sampler,
        Sampler {
            wrap_u: Wrap::ClampToEdge,
            wrap_v: Wrap::MirroredRepeat,
            mag: TexelFilter::Nearest
        }
    );
    // The base colour factor stays the vertex colour (the texture multiplies it).
    assert_eq!(mesh.triangles[0].colors, [DVec3::new(1.0, 0.5, 0.25); 3]);
    // The validated scene carries the texture.
    let scene = linesample_mesh::load_scene(&path).unwrap();
    assert_eq!(scene.textures.len(), 1);
    assert!(scene.triangles.iter().all(|t| t.tex.is_some()));
}

#[test]
fn gltf_box_with_data_uris_and_the_default_sampler() {
    let png = checker_png();
    let m = cube();
    let (doc, _) = gltf_doc(&m, Buf::DataUri, Img::DataUri(&png), json!({}), json!({}));
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "box.gltf", doc.to_string().as_bytes());
    let mesh = load_mesh(&path).unwrap();
    assert_triangles(&mesh, &m, same_uv);
    assert_texels(&mesh);
    // No sampler: REPEAT both ways, LINEAR magnification (glTF's defaults).
    assert_eq!(mesh.textures[0].sampler, Sampler::default());
    assert_eq!(Sampler::default().wrap_u, Wrap::Repeat);
    assert_eq!(Sampler::default().mag, TexelFilter::Linear);
}

#[test]
fn glb_box_with_the_image_in_a_buffer_view() {
    let png = checker_png();
    let m = cube();
    let (doc, bin) = gltf_doc(&m, Buf::Glb, Img::View(&png), json!({}), json!({}));
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "box.glb", &glb(&doc.to_string(), &bin));
    let mesh = load_mesh(&path).unwrap();
    assert_triangles(&mesh, &m, same_uv);
    assert_texels(&mesh);
    // Also a GLB quad, and through `load_bytes` (nothing outside the file is needed).
    let q = quad();
    let (doc, bin) = gltf_doc(&q, Buf::Glb, Img::View(&png), json!({}), json!({}));
    let bytes = glb(&doc.to_string(), &bin);
    let l = linesample_mesh::load_bytes("q.glb", linesample_mesh::FileKind::Glb, &bytes).unwrap();
    assert_eq!(l.mesh_textures.len(), 1);
    assert_eq!(l.mesh_triangles.len(), 2);
}

/// The transform of `KHR_texture_transform` as its specification writes it: the matrices
/// `T`, `R`, `S` multiplied in that order, applied to `(u, v, 1)`.
fn spec_transform(offset: [f64; 2], rotation: f64, scale: [f64; 2], uv: DVec2) -> DVec2 {
    let t = DMat3::from_cols_array_2d(&[[1., 0., 0.], [0., 1., 0.], [offset[0], offset[1], 1.]]);
    let (s, c) = rotation.sin_cos();
    // Rows [c, s, 0], [−s, c, 0], [0, 0, 1], written here as columns.
    let r = DMat3::from_cols_array_2d(&[[c, -s, 0.], [s, c, 0.], [0., 0., 1.]]);
    let sc = DMat3::from_diagonal(DVec3::new(scale[0], scale[1], 1.));
    let p = t * r * sc * DVec3::new(uv.x, uv.y, 1.0);
    DVec2::new(p.x, p.y)
}

#[test]
fn khr_texture_transform_maps_uv_as_its_specification_says() {
    // A known point first: uv (0.25, 0.5), offset (0.5, 0), rotation π/2, scale (2, 3):
    // S gives (0.5, 1.5); R (rows [0, 1], [−1, 0]) gives (1.5, −0.5); T gives (2, −0.5).
    let known = spec_transform(
        [0.5, 0.0],
        std::f64::consts::FRAC_PI_2,
        [2.0, 3.0],
        DVec2::new(0.25, 0.5),
    );
    assert!((known - DVec2::new(2.0, -0.5)).length() < 1e-12, "{known}");
    let png = checker_png();
    let mut m = quad();
    // TEXCOORD_1 holds other coordinates; the extension's texCoord 1 picks them over the
    // texture info's texCoord 0.
    let uv1: Vec<[f32; 2]> = vec![[0.25, 0.5], [0.75, 0.5], [0.75, 0.0], [0.125, 1.0]];
    let (offset, rotation, scale) = ([0.5f32, -0.25], 0.3f32, [2.0f32, 3.0]);
    let ext = json!({"extensions": {"KHR_texture_transform": {
        "offset": offset, "rotation": rotation, "scale": scale, "texCoord": 1}}});
    let (mut doc, mut bin) = gltf_doc(
        &m,
        Buf::Glb,
        Img::View(&png),
        ext,
        json!({
        "extensionsUsed": ["KHR_texture_transform"],
        "extensionsRequired": ["KHR_texture_transform"]}),
    );
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let at = bin.len();
    uv1.iter()
        .flatten()
        .for_each(|x| bin.extend(x.to_le_bytes()));
    doc["bufferViews"]
        .as_array_mut()
        .unwrap()
        .push(json!({"buffer": 0, "byteOffset": at, "byteLength": 32}));
    doc["accessors"].as_array_mut().unwrap().push(json!(
        {"bufferView": 4, "componentType": 5126, "count": 4, "type": "VEC2"}));
    doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = json!(3);
    doc["buffers"][0]["byteLength"] = json!(bin.len());
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "t.glb", &glb(&doc.to_string(), &bin));
    let mesh = load_mesh(&path).unwrap();
    m.uv = uv1;
    let f = |a: [f32; 2]| a.map(f64::from);
    for (t, face) in mesh.triangles.iter().zip(m.idx.chunks(3)) {
        let uv = t.tex.unwrap().uv;
        for k in 0..3 {
            let want = spec_transform(
                f(offset),
                rotation.into(),
                f(scale),
                same_uv(m.uv[face[k] as usize]),
            );
            assert!((uv[k] - want).length() < 1e-6, "{} vs {want}", uv[k]);
        }
    }
}

#[test]
fn a_texture_without_its_coordinates_draws_untextured_with_a_warning() {
    let png = checker_png();
    let (doc, bin) = gltf_doc(
        &quad(),
        Buf::Glb,
        Img::View(&png),
        json!({"texCoord": 2}),
        json!({}),
    );
    let m = linesample_mesh::gltf_file::parse(
        &glb(&doc.to_string(), &bin),
        Path::new("q.glb"),
        &|_, _| Err("none".into()),
    )
    .unwrap();
    assert!(m.triangles.iter().all(|t| t.tex.is_none()));
    assert_eq!(
        m.warnings,
        ["mesh 0 primitive 0: its base colour texture uses TEXCOORD_2, which it lacks; drawn untextured"]
    );
}

/// OBJ text for `m` (v, vt with v flipped to OBJ's upward convention, f v/vt), one
/// material `tex` from `lib`.
fn obj_text(m: &UvMesh, lib: &str) -> String {
    let mut s = format!("# written by the test\nmtllib {lib}\n");
    for p in &m.pos {
        s += &format!("v {:?} {:?} {:?}\n", p[0], p[1], p[2]);
    }
    for t in &m.uv {
        // Ours has v down from the top, OBJ's v up from the bottom.
        s += &format!("vt {:?} {:?}\n", t[0], 1.0 - t[1]);
    }
    s += "usemtl tex\n";
    for f in m.idx.chunks(3) {
        let [a, b, c] = [f[0] + 1, f[1] + 1, f[2] + 1];
        s += &format!("f {a}/{a} {b}/{b} {c}/{c}\n");
    }
    s
}

#[test]
fn obj_quad_and_box_with_map_kd() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "checker.png", &checker_png());
    write(
        dir.path(),
        "m.mtl",
        b"newmtl tex\nKd 0.5 0.5 0.5\nmap_Kd -clamp on checker.png\n",
    );
    for m in [quad(), cube()] {
        let path = write(dir.path(), "m.obj", obj_text(&m, "m.mtl").as_bytes());
        let mesh = load_mesh(&path).unwrap();
        assert!(mesh.warnings.is_empty(), "{:?}", mesh.warnings);
        // 1 − (1 − v) is v again to within an f32 rounding of the text: compare to 1e-7.
        assert_eq!(mesh.triangles.len(), m.idx.len() / 3);
        for (t, f) in mesh.triangles.iter().zip(m.idx.chunks(3)) {
            let tex = t.tex.unwrap();
            assert_eq!(tex.texture, 0);
            for (got, &i) in tex.uv.iter().zip(f) {
                let want = same_uv(m.uv[i as usize]);
                assert!((*got - want).length() < 1e-7, "{got} vs {want}");
            }
            assert_eq!(t.colors, [DVec3::splat(0.5); 3]);
        }
        assert_texels(&mesh);
        assert_eq!(mesh.textures[0].sampler.wrap_u, Wrap::ClampToEdge);
    }
}

#[test]
fn obj_map_kd_offset_and_scale_apply_before_the_flip() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "c.png", &checker_png());
    write(
        dir.path(),
        "m.mtl",
        b"newmtl tex\nmap_Kd -s 2 4 -o 0.5 0.25 c.png\n",
    );
    let obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl tex\nf 1/1 2/2 3/3\n";
    let mesh = load_mesh(&write(dir.path(), "t.obj", obj.as_bytes())).unwrap();
    // (u, v) ↦ (2u + 0.5, 1 − (4v + 0.25)).
    let uv = mesh.triangles[0].tex.unwrap().uv;
    assert_eq!(
        uv,
        [
            DVec2::new(0.5, 0.75),
            DVec2::new(2.5, 0.75),
            DVec2::new(0.5, -3.25)
        ]
    );
    assert_eq!(mesh.textures[0].sampler.wrap_u, Wrap::Repeat);
}

#[test]
fn a_missing_obj_texture_is_a_warning_and_draws_untextured() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "m.mtl",
        b"newmtl tex\nKd 1 0 0\nmap_Kd gone.png\n",
    );
    let path = write(dir.path(), "m.obj", obj_text(&quad(), "m.mtl").as_bytes());
    let mesh = load_mesh(&path).unwrap();
    assert!(mesh.textures.is_empty());
    assert!(mesh
        .triangles
        .iter()
        .all(|t| t.tex.is_none() && t.colors[0] == DVec3::X));
    assert_eq!(mesh.warnings.len(), 1, "{:?}", mesh.warnings);
    assert!(
        mesh.warnings[0].starts_with("map_Kd 'gone.png' not loaded (cannot read: "),
        "{:?}",
        mesh.warnings
    );
    assert!(mesh.warnings[0].ends_with("; its faces are drawn untextured"));
}

#[test]
fn meshes_of_a_scene_append_their_textures_and_offset_the_indices() {
    let dir = tempfile::tempdir().unwrap();
    let png = checker_png();
    let (doc, bin) = gltf_doc(&quad(), Buf::Glb, Img::View(&png), json!({}), json!({}));
    write(dir.path(), "q.glb", &glb(&doc.to_string(), &bin));
    write(
        dir.path(),
        "grey.png",
        &png_rgb(1, 1, &[[128, 128, 128]], None),
    );
    write(dir.path(), "m.mtl", b"newmtl tex\nmap_Kd grey.png\n");
    write(dir.path(), "m.obj", obj_text(&quad(), "m.mtl").as_bytes());
    // The second mesh is mirrored (scale −1 in x), which re-winds its triangles: the
    // texture coordinates must follow their vertices.
    let scene = r#"{"width": 16, "height": 16, "meshes": [
        {"path": "m.obj"}, {"path": "q.glb", "transform": {"scale": [-1, 1, 1]}}]}"#;
    let path = write(dir.path(), "s.json", scene.as_bytes());
    let loaded = load(&path).unwrap();
    assert_eq!(loaded.mesh_textures.len(), 2);
    assert_eq!(loaded.mesh_textures[0].size(), (1, 1));
    assert_eq!(loaded.mesh_textures[1].size(), (4, 2));
    let (obj, gltf) = loaded.mesh_triangles.split_at(2);
    assert!(obj.iter().all(|t| t.tex.unwrap().texture == 0));
    assert!(gltf.iter().all(|t| t.tex.unwrap().texture == 1));
    let q = quad();
    for (t, f) in gltf.iter().zip(q.idx.chunks(3)) {
        // Vertices 1 and 2 swapped by the mirror; each keeps its own coordinates.
        let order = [f[0], f[2], f[1]];
        let uv = order.map(|i| same_uv(q.uv[i as usize]));
        assert_eq!(t.tex.unwrap().uv, uv);
        let x = order.map(|i| -f64::from(q.pos[i as usize][0]));
        assert_eq!(t.v.map(|p| p.x), x);
    }
    let scene = linesample_mesh::load_scene(&path).unwrap();
    assert_eq!(scene.textures.len(), 2);
}

#[test]
fn headlight_shading_keeps_the_texture() {
    let dir = tempfile::tempdir().unwrap();
    let png = checker_png();
    let (doc, bin) = gltf_doc(&cube(), Buf::Glb, Img::View(&png), json!({}), json!({}));
    let path = write(dir.path(), "b.glb", &glb(&doc.to_string(), &bin));
    let options = linesample_mesh::source::LoadOptions {
        shade: linesample_mesh::source::Shade::Headlight,
        ..Default::default()
    };
    let l = linesample_mesh::source::load(&path.to_string_lossy(), &options).unwrap();
    assert_eq!(l.scene.textures.len(), 1);
    assert_eq!(l.scene.triangles.len(), 12);
    assert!(l.scene.triangles.iter().all(|t| t.tex.is_some()));
}

// ---- hostile textures through the loaders ----

/// A glTF quad whose image is the external file `name` (written with `bytes` when given);
/// the load error's text.
fn gltf_image_error(name: &str, file: Option<(&str, &[u8])>) -> String {
    let dir = tempfile::tempdir().unwrap();
    let (doc, _) = gltf_doc(&quad(), Buf::DataUri, Img::File(name), json!({}), json!({}));
    if let Some((f, bytes)) = file {
        write(dir.path(), f, bytes);
    }
    let path = write(dir.path(), "m.gltf", doc.to_string().as_bytes());
    load_mesh(&path).unwrap_err().to_string()
}

/// An OBJ quad whose material's `map_Kd` is `name`; the load error's text.
fn obj_image_error(name: &str, file: Option<(&str, &[u8])>) -> String {
    let dir = tempfile::tempdir().unwrap();
    if let Some((f, bytes)) = file {
        write(dir.path(), f, bytes);
    }
    write(
        dir.path(),
        "m.mtl",
        format!("newmtl tex\nmap_Kd {name}\n").as_bytes(),
    );
    let path = write(dir.path(), "m.obj", obj_text(&quad(), "m.mtl").as_bytes());
    load_mesh(&path).unwrap_err().to_string()
}

fn truncated_jpeg() -> Vec<u8> {
    let mut jpeg = Vec::new();
    let img = image::RgbImage::from_fn(64, 64, |i, j| image::Rgb([i as u8 * 4, j as u8 * 4, 0]));
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut jpeg, 90)
        .encode_image(&img)
        .unwrap();
    jpeg.truncate(jpeg.len() / 2);
    jpeg
}

#[test]
fn a_png_claiming_100000_squared_pixels_is_an_error_naming_it() {
    let huge = png_rgb(1, 1, &[[0; 3]], Some((100_000, 100_000)));
    let e = gltf_image_error("huge.png", Some(("huge.png", &huge)));
    assert!(e.contains("m.gltf: mesh 0 primitive 0 (node 0): texture 0, image 0 'huge.png': the image is 100000×100000 pixels"), "{e}");
    let e = obj_image_error("huge.png", Some(("huge.png", &huge)));
    assert!(
        e.contains("m.obj: map_Kd 'huge.png': the image is 100000×100000 pixels"),
        "{e}"
    );
    // In a GLB buffer view too (named by image and texture).
    let (doc, bin) = gltf_doc(&quad(), Buf::Glb, Img::View(&huge), json!({}), json!({}));
    let e = linesample_mesh::gltf_file::parse(
        &glb(&doc.to_string(), &bin),
        Path::new("h.glb"),
        &|_, _| Err("none".into()),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains(
            "h.glb: mesh 0 primitive 0 (node 0): texture 0, image 0: the image is 100000×100000"
        ),
        "{e}"
    );
}

#[test]
fn a_truncated_jpeg_is_an_error_naming_it() {
    let jpeg = truncated_jpeg();
    let e = gltf_image_error("cut.jpg", Some(("cut.jpg", &jpeg)));
    assert!(
        e.contains("texture 0, image 0 'cut.jpg': cannot decode the image"),
        "{e}"
    );
    let e = obj_image_error("cut.jpg", Some(("cut.jpg", &jpeg)));
    assert!(
        e.contains("m.obj: map_Kd 'cut.jpg': cannot decode the image"),
        "{e}"
    );
}

#[test]
fn image_names_outside_the_models_folder_are_errors() {
    for name in ["../x.png", "/etc/passwd", "sub/../../x.png"] {
        let e = gltf_image_error(name, None);
        assert!(
            e.contains(&format!(
                "image 0: '{name}' is not a file inside the model's folder"
            )),
            "{e}"
        );
        let e = obj_image_error(name, None);
        assert!(
            e.contains(&format!(
                "m.obj: map_Kd '{name}': '{name}' is not a file inside the model's folder"
            )),
            "{e}"
        );
    }
    // glTF buffer URIs follow the same rule.
    let (doc, _) = gltf_doc(
        &quad(),
        Buf::File("../b.bin"),
        Img::File("x.png"),
        json!({}),
        json!({}),
    );
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "m.gltf", doc.to_string().as_bytes());
    let e = load_mesh(&path).unwrap_err().to_string();
    assert!(e.contains("buffer 0: uri '../b.bin' is not a relative file path or a data: URI ('../b.bin' is not a file inside the model's folder)"), "{e}");
}

/// An animation's base scene with a textured mesh animates it with its texture: every
/// frame carries the texture, a track moves the vertices with their coordinates attached,
/// and no warning is given.
#[test]
fn an_animated_textured_mesh_keeps_its_texture_in_every_frame() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "c.png", &checker_png());
    write(dir.path(), "m.mtl", b"newmtl tex\nmap_Kd c.png\n");
    write(dir.path(), "m.obj", obj_text(&quad(), "m.mtl").as_bytes());
    let anim = r#"{"frames": 2, "scene": {"width": 8, "height": 8,
        "camera": {"type": "orthographic", "eye": [1, 0.5, 5], "target": [1, 0.5, 0],
                   "up": [0, 1, 0], "height": 2},
        "meshes": [{"path": "m.obj"}]},
        "tracks": [{"keys": [
            {"frame": 0, "translate": [0, 0, 0]}, {"frame": 1, "translate": [0.25, 0, 0]}]}]}"#;
    let path = write(dir.path(), "a.json", anim.as_bytes());
    let spec = path.to_string_lossy().into_owned();
    let mut warnings = Vec::new();
    let (a, _) = linesample_mesh::source::load_animation(&spec, &Default::default(), |w| {
        warnings.push(w.to_string())
    })
    .unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    let (f0, f1) = (a.frame(0), a.frame(1));
    for f in [&f0, &f1] {
        assert_eq!(f.triangles.len(), 2);
        assert_eq!(f.textures.len(), 1);
        assert!(f.triangles.iter().all(|t| t.tex.is_some()));
    }
    // The track moved the vertices and kept each one's coordinates.
    for (t0, t1) in f0.triangles.iter().zip(&f1.triangles) {
        assert_eq!(t0.tex, t1.tex);
        assert!((t1.v[0].x - t0.v[0].x - 0.25).abs() < 1e-12);
    }
}

/// The files of a folder (`path`, bytes), as a web page receives several dropped files.
type Folder = Vec<(String, Vec<u8>)>;

/// A folder of textured models: a glTF cube with its external buffer and a PNG in `tex/`
/// (a percent-encoded name), an OBJ cube in `models/` with its MTL beside it and the
/// texture in `models/maps/`, and a JSON scene at the top naming both.
fn textured_folder() -> Folder {
    let m = cube();
    let (doc, bin) = gltf_doc(
        &m,
        Buf::File("cube.bin"),
        Img::File("tex/checker%20a.png"),
        json!({}),
        json!({}),
    );
    let scene = json!({"width": 48, "height": 40, "meshes": [
        {"path": "cube.gltf"},
        {"path": "models/m.obj", "transform": {"translate": [3, 0, 0]}}]});
    let files: [(&str, Vec<u8>); 7] = [
        ("cube.gltf", doc.to_string().into_bytes()),
        ("cube.bin", bin),
        ("tex/checker a.png", checker_png()),
        ("models/m.obj", obj_text(&m, "m.mtl").into_bytes()),
        (
            "models/m.mtl",
            b"newmtl tex\nKd 0.5 0.5 0.5\nmap_Kd maps/checker.png\n".to_vec(),
        ),
        ("models/maps/checker.png", checker_png()),
        ("scene.json", scene.to_string().into_bytes()),
    ];
    files.map(|(n, b)| (n.to_string(), b)).into()
}

/// [`linesample_mesh::source::load_bytes_with`] of `main` among `files`, `flatten`ed to
/// file names (as a drop gives them) or by their paths from the folder's top.
/// Returns the scene and the loader's warnings.
fn load_among(
    files: &Folder,
    main: &str,
    flatten: bool,
) -> Result<(linesample::Scene, Vec<String>), String> {
    use linesample_mesh::source::{load_bytes_with, LoadOptions};
    let name = |n: &str| {
        if flatten {
            n.rsplit('/').next().unwrap().to_string()
        } else {
            n.to_string()
        }
    };
    let names: Vec<String> = files.iter().map(|(n, _)| name(n)).collect();
    let list: Vec<(&str, &[u8])> = names
        .iter()
        .zip(files)
        .filter(|(_, (n, _))| n != main)
        .map(|(k, (_, b))| (k.as_str(), b.as_slice()))
        .collect();
    let bytes = &files.iter().find(|(n, _)| n == main).unwrap().1;
    let companions = linesample_mesh::Companions::new(&list);
    let kind = linesample_mesh::FileKind::of(Path::new(main));
    let mut warnings = vec![];
    let scene = load_bytes_with(
        &name(main),
        kind,
        bytes,
        companions,
        &LoadOptions::default(),
        |w| warnings.push(w.to_string()),
    )
    .map_err(|e| e.to_string())?;
    Ok((scene, warnings))
}

/// Several files handed over as bytes (issue 33: a page took only the first dropped file):
/// each model loads from its bytes and the others as it loads from the folder, textures
/// included, whether the companions keep their paths or arrive flattened to file names.
#[test]
fn companion_files_load_as_the_folder_does() {
    let dir = tempfile::tempdir().unwrap();
    let files = textured_folder();
    for (n, b) in &files {
        write(dir.path(), n, b);
    }
    for main in ["cube.gltf", "models/m.obj", "scene.json"] {
        let path = dir.path().join(main);
        let on_disk = linesample_mesh::source::load(
            path.to_str().unwrap(),
            &linesample_mesh::source::LoadOptions::default(),
        )
        .unwrap();
        assert!(on_disk.warnings.is_empty(), "{:?}", on_disk.warnings);
        assert!(!on_disk.scene.textures.is_empty(), "{main} is textured");
        for flatten in [false, true] {
            let (given, warnings) = load_among(&files, main, flatten).unwrap();
            assert!(warnings.is_empty(), "{main}: {warnings:?}");
            assert_eq!(given, on_disk.scene, "{main}, flattened: {flatten}");
        }
    }
}

/// A reference missing from the files handed over is what a file missing from the folder
/// is (an error for a glTF buffer or a scene's mesh, a warning for an OBJ's texture), with
/// the files that were given; two files that a flattened reference could mean are refused,
/// naming both.
#[test]
fn a_companion_missing_or_ambiguous_is_named() {
    let mut files = textured_folder();
    files.retain(|(n, _)| n != "cube.bin");
    let e = load_among(&files, "cube.gltf", true).unwrap_err();
    assert!(
        e.starts_with("cube.gltf: buffer 0: cannot read 'cube.bin': not among the files given (checker a.png, m.obj,"),
        "{e}"
    );
    let e = load_among(&files, "scene.json", false).unwrap_err();
    assert!(
        e.starts_with("cube.gltf: buffer 0: cannot read 'cube.bin'"),
        "{e}"
    );
    let mut files = textured_folder();
    files.retain(|(n, _)| n != "models/m.obj");
    let e = load_among(&files, "scene.json", false).unwrap_err();
    assert!(
        e.starts_with("scene.json: meshes[1].path: cannot read 'models/m.obj': not among"),
        "{e}"
    );
    // Two checker.png, flattened: the OBJ's maps/checker.png could be either.
    let mut files = textured_folder();
    files.push(("other/checker.png".into(), checker_png()));
    let (scene, warnings) = load_among(&files, "models/m.obj", true).unwrap();
    assert!(scene.textures.is_empty());
    assert_eq!(
        warnings,
        [
            "m.obj: map_Kd 'maps/checker.png' not loaded (more than one file has that name: \
          'checker.png', 'checker.png' (give the files their folders to tell them apart)); \
          its faces are drawn untextured"
        ]
    );
    // With their folders, the OBJ's own one is found.
    let (scene, warnings) = load_among(&files, "models/m.obj", false).unwrap();
    assert!(
        warnings.is_empty() && scene.textures.len() == 1,
        "{warnings:?}"
    );
    let list: Vec<(&str, &[u8])> = vec![("a/checker.png", b"1"), ("b/checker.png", b"2")];
    let c = linesample_mesh::Companions::new(&list);
    let e = c.in_folder("models").find("maps/checker.png").unwrap_err();
    assert!(e.contains("'a/checker.png', 'b/checker.png'"), "{e}");
}
