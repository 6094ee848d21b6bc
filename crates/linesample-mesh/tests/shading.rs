//! Smooth headlight shading (`--shade headlight`) from files written by the tests' own
//! writers: vertex normals from OBJ `vn` and glTF `NORMAL`, or computed with the crease
//! angle, against ray-cast shading of the true surface.

mod common;

use common::*;
use linesample::{render, Image, Method, RenderOptions};
use linesample_mesh::source::{load, LoadOptions, Shade};
use linesample_mesh::view::{HEADLIGHT_AMBIENT, HEADLIGHT_SIDE, HEADLIGHT_UP};
use std::path::Path;

/// Image size, and the orthographic view's height in world units (the sphere has radius 1).
const SIZE: u32 = 40;
const VIEW: f64 = 2.5;

/// A JSON scene around one mesh file, seen orthographically down −z (light along +z).
fn scene_file(dir: &Path, mesh: &str) -> String {
    let json = format!(
        r#"{{"width": {SIZE}, "height": {SIZE}, "background": [0, 0, 0],
  "camera": {{"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "height": {VIEW}}},
  "meshes": [{{"path": "{mesh}"}}]}}"#
    );
    write(dir, &format!("{mesh}.json"), json.as_bytes())
        .display()
        .to_string()
}

fn render_shaded(scene: &str, method: Method) -> Image {
    let options = LoadOptions {
        shade: Shade::Headlight,
        ..Default::default()
    };
    let loaded = load(scene, &options).unwrap();
    let o = RenderOptions {
        method,
        ..Default::default()
    };
    render(&loaded.scene, &o, None).unwrap()
}

/// The unit sphere ray-cast at the centre of pixel (i, j) (+0.5, y down): the headlight's
/// factor `a + (1 − a)·max(0, n·l)` with `n` the true normal at the hit and `l` the light's
/// direction, raised and to the left of the view axis `+z` (`view::headlight_direction`:
/// the camera's frame is the world's here); `None` off the sphere or within 0.15 of its
/// silhouette, where the polygon's outline differs from the circle's.
fn ray_cast(i: u32, j: u32) -> Option<f64> {
    let s = VIEW / SIZE as f64;
    let x = (i as f64 + 0.5) * s - VIEW / 2.0;
    let y = VIEW / 2.0 - (j as f64 + 0.5) * s;
    let r2 = x * x + y * y;
    let l = [-HEADLIGHT_SIDE, HEADLIGHT_UP, 1.0];
    let norm = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
    (r2 < 0.85f64.powi(2)).then(|| {
        let z = (1.0 - r2).sqrt();
        let cos = (x * l[0] + y * l[1] + z * l[2]) / norm;
        HEADLIGHT_AMBIENT + (1.0 - HEADLIGHT_AMBIENT) * cos.max(0.0)
    })
}

/// The largest difference between `image` (red channel; the sphere is white) and the
/// ray-cast shading at pixel centres, over the pixels `ray_cast` covers.
fn worst_against_ray_cast(image: &Image) -> f64 {
    let mut worst = 0.0f64;
    let mut n = 0;
    for j in 0..SIZE {
        for i in 0..SIZE {
            if let Some(want) = ray_cast(i, j) {
                let got = image.pixels[(j * SIZE + i) as usize][0] as f64;
                worst = worst.max((got - want).abs());
                n += 1;
            }
        }
    }
    assert!(n > 500, "{n} pixels compared");
    worst
}

/// Per-vertex Lambert, interpolated across a face (Gouraud), against the true sphere at
/// pixel centres (the regular method samples exactly there). Interpolating `n·l = z =
/// √(1 − r²)` linearly over an edge of length h ≈ 0.08 (icosphere(3)) misses by about
/// (1 − a)·h²/8·|d²z/dr²| with |d²z/dr²| = 1/z³ ≈ 6.8 at the compared disc's rim (r = 0.85):
/// 0.005 (measured 0.0057 with the file's normals, OBJ or glTF). Tolerance 0.01 for the
/// file's normals; 0.015 for normals computed with the crease angle (angle-weighted face
/// normals lean off the sphere's; measured 0.0091). Flat shading of the same mesh misses by
/// 0.049 (asserted above 0.02, so the test tells the two apart).
#[test]
fn a_smooth_sphere_matches_ray_cast_shading_at_pixel_centres() {
    let dir = tempfile::tempdir().unwrap();
    let m = icosphere(3).f32_exact();
    // On a unit sphere the normal is the position.
    let normals = m.verts.clone();
    write(
        dir.path(),
        "given.obj",
        obj_text_with_normals(&m, &normals).as_bytes(),
    );
    write(
        dir.path(),
        "computed.obj",
        obj_text(&m, None, &[]).as_bytes(),
    );
    write(
        dir.path(),
        "given.gltf",
        gltf_with_normals(&m, &normals).as_bytes(),
    );
    // Flat: every face its own vertices, its normal the face normal.
    let mut flat = TriMesh {
        verts: vec![],
        faces: vec![],
    };
    let mut flat_normals = vec![];
    for f in &m.faces {
        let [a, b, c] = f.map(|i| glam::DVec3::from_array(m.verts[i as usize]));
        let n = (b - a).cross(c - a).normalize().to_array();
        let k = flat.verts.len() as u32;
        flat.verts.extend([a, b, c].map(|p| p.to_array()));
        flat.faces.push([k, k + 1, k + 2]);
        flat_normals.extend([n; 3]);
    }
    write(
        dir.path(),
        "flat.obj",
        obj_text_with_normals(&flat, &flat_normals).as_bytes(),
    );
    let mut images = vec![];
    for (mesh, tolerance) in [
        ("given.obj", 0.01),
        ("computed.obj", 0.015),
        ("given.gltf", 0.01),
    ] {
        let image = render_shaded(&scene_file(dir.path(), mesh), Method::Regular);
        let worst = worst_against_ray_cast(&image);
        eprintln!("{mesh}: worst {worst}");
        assert!(worst < tolerance, "{mesh}: {worst}");
        images.push(image);
    }
    let flat = worst_against_ray_cast(&render_shaded(
        &scene_file(dir.path(), "flat.obj"),
        Method::Regular,
    ));
    eprintln!("flat: worst {flat}");
    assert!(flat > 0.02, "flat shading: {flat}");
    // OBJ and glTF hold the same f32 numbers: the same image, to rounding (1e-6).
    let d = largest_difference(&images[0], &images[2]);
    assert!(d < 1e-6, "OBJ against glTF: {d}");
}

/// A box with one normal per face corner (as exporters write a flat-shaded box), each face
/// split along either diagonal: the two render the same image under line sampling and the
/// exact method (tolerance 1e-6: a diagonal between equal colours is no image edge, so only
/// the sum of a face's two pieces rounds differently).
#[test]
fn a_flat_box_renders_the_same_whichever_diagonal_splits_its_faces() {
    let dir = tempfile::tempdir().unwrap();
    for (name, along_bd) in [("ac.obj", false), ("bd.obj", true)] {
        let (m, normals) = boxed(along_bd);
        write(
            dir.path(),
            name,
            obj_text_with_normals(&m, &normals).as_bytes(),
        );
    }
    let perspective = |mesh: &str| {
        let json = format!(
            r#"{{"width": 36, "height": 30, "background": [0, 0, 0],
  "camera": {{"type": "perspective", "eye": [2.6, 1.9, 3.1], "target": [0.5, 0.5, 0.5], "up": [0, 1, 0], "fov_y_deg": 40}},
  "cull_backfaces": true, "meshes": [{{"path": "{mesh}"}}]}}"#
        );
        write(dir.path(), &format!("{mesh}.json"), json.as_bytes())
            .display()
            .to_string()
    };
    for method in [Method::Line, Method::Analytic] {
        let a = render_shaded(&perspective("ac.obj"), method);
        let b = render_shaded(&perspective("bd.obj"), method);
        let d = largest_difference(&a, &b);
        assert!(d < 1e-6, "{method}: {d}");
        let lit: std::collections::BTreeSet<u32> =
            a.pixels.iter().map(|p| p[0].to_bits()).collect();
        assert!(lit.len() > 3, "the faces are shaded differently");
    }
}

/// A unit box: four vertices per face (so each face has its own normals), each quad
/// `[a, b, c, d]` split along `ac` or `bd`.
fn boxed(along_bd: bool) -> (TriMesh, Vec<[f64; 3]>) {
    let faces: [([f64; 3], [[f64; 3]; 4]); 6] = [
        (
            [0., 0., 1.],
            [[0., 0., 1.], [1., 0., 1.], [1., 1., 1.], [0., 1., 1.]],
        ),
        (
            [0., 0., -1.],
            [[1., 0., 0.], [0., 0., 0.], [0., 1., 0.], [1., 1., 0.]],
        ),
        (
            [1., 0., 0.],
            [[1., 0., 1.], [1., 0., 0.], [1., 1., 0.], [1., 1., 1.]],
        ),
        (
            [-1., 0., 0.],
            [[0., 0., 0.], [0., 0., 1.], [0., 1., 1.], [0., 1., 0.]],
        ),
        (
            [0., 1., 0.],
            [[0., 1., 1.], [1., 1., 1.], [1., 1., 0.], [0., 1., 0.]],
        ),
        (
            [0., -1., 0.],
            [[0., 0., 0.], [1., 0., 0.], [1., 0., 1.], [0., 0., 1.]],
        ),
    ];
    let mut m = TriMesh {
        verts: vec![],
        faces: vec![],
    };
    let mut normals = vec![];
    for (n, quad) in faces {
        let k = m.verts.len() as u32;
        m.verts.extend(quad);
        normals.extend([n; 4]);
        let [a, b, c, d] = [k, k + 1, k + 2, k + 3];
        if along_bd {
            m.faces.extend([[a, b, d], [b, c, d]]);
        } else {
            m.faces.extend([[a, b, c], [a, c, d]]);
        }
    }
    (m, normals)
}

fn largest_difference(a: &Image, b: &Image) -> f64 {
    a.pixels
        .iter()
        .flatten()
        .zip(b.pixels.iter().flatten())
        .map(|(x, y)| (x - y).abs() as f64)
        .fold(0.0, f64::max)
}
