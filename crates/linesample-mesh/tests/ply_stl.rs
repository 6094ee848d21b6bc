//! PLY and STL, ASCII and binary, from fixtures written here by hand (byte by byte, not by
//! the `ply-rs-bw` / `stl_io` writers the readers come with): the triangles read back are
//! the mesh written, colours decode as the module docs say, hostile headers are refused
//! before anything is read, and the default view of an STL (+Z up) looks from above.

mod common;

use common::*;
use glam::DVec3;
use linesample_mesh::source::{self, LoadOptions};
use linesample_mesh::{load_mesh, ply, stl};
use std::path::Path;

/// The mesh's triangles as vertex triples, f32-exact, in face order.
fn expected(m: &TriMesh) -> Vec<[DVec3; 3]> {
    m.faces
        .iter()
        .map(|f| f.map(|i| DVec3::from_array(m.verts[i as usize])))
        .collect()
}

fn read(mesh: &linesample_mesh::Mesh) -> Vec<[DVec3; 3]> {
    mesh.triangles.iter().map(|t| t.v).collect()
}

/// ASCII PLY: float x y z, uchar colours per vertex (vertex `i` gets red `i % 256`), faces
/// as `uchar int` lists.
fn ply_ascii(m: &TriMesh) -> String {
    let mut s = format!(
        "ply\nformat ascii 1.0\ncomment written by hand\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        m.verts.len(),
        m.faces.len()
    );
    for (i, v) in m.verts.iter().enumerate() {
        s += &format!(
            "{} {} {} {} 0 255\n",
            v[0] as f32,
            v[1] as f32,
            v[2] as f32,
            i % 256
        );
    }
    for f in &m.faces {
        s += &format!("3 {} {} {}\n", f[0], f[1], f[2]);
    }
    s
}

/// Binary PLY: double x y z, faces as `uchar uint` lists, then an `edge` element to be
/// skipped; `big` picks the byte order.
fn ply_binary(m: &TriMesh, big: bool) -> Vec<u8> {
    let order = if big { "big" } else { "little" };
    let mut b = format!(
        "ply\nformat binary_{order}_endian 1.0\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar uint vertex_indices\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n",
        m.verts.len(),
        m.faces.len()
    )
    .into_bytes();
    let f64b = |x: f64| {
        if big {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        }
    };
    let u32b = |x: u32| {
        if big {
            x.to_be_bytes()
        } else {
            x.to_le_bytes()
        }
    };
    for v in &m.verts {
        for c in v {
            b.extend_from_slice(&f64b(*c));
        }
    }
    for f in &m.faces {
        b.push(3);
        for i in f {
            b.extend_from_slice(&u32b(*i));
        }
    }
    b.extend_from_slice(&u32b(0));
    b.extend_from_slice(&u32b(1));
    b
}

/// ASCII STL with no solid name (`solid` alone, as several exporters write it).
fn stl_ascii(m: &TriMesh) -> String {
    let mut s = "solid\n".to_string();
    for t in expected(m) {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for p in t {
            s += &format!(
                "      vertex {} {} {}\n",
                p.x as f32, p.y as f32, p.z as f32
            );
        }
        s += "    endloop\n  endfacet\n";
    }
    s + "endsolid\n"
}

/// Binary STL whose 80-byte header starts with "solid " (as CAD exporters often write).
fn stl_binary(m: &TriMesh) -> Vec<u8> {
    let mut b = b"solid exported by a CAD tool".to_vec();
    b.resize(80, b' ');
    b.extend_from_slice(&(m.faces.len() as u32).to_le_bytes());
    for t in expected(m) {
        b.extend_from_slice(&[0; 12]); // normal, unused
        for p in t {
            for c in p.to_array() {
                b.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&[0; 2]);
    }
    b
}

#[test]
fn ply_ascii_and_binary_read_the_mesh_written() {
    let m = icosphere(1).f32_exact();
    let want = expected(&m);
    let a = ply::parse(ply_ascii(&m).as_bytes(), Path::new("a.ply")).unwrap();
    assert_eq!(read(&a), want);
    assert!(a.warnings.is_empty(), "{:?}", a.warnings);
    for big in [false, true] {
        let b = ply::parse(&ply_binary(&m, big), Path::new("b.ply")).unwrap();
        assert_eq!(read(&b), want, "big endian: {big}");
        assert_eq!(
            b.warnings,
            ["element 'edge' (1 item) skipped: only vertices and faces are drawn"]
        );
    }
}

#[test]
fn ply_colours_are_srgb_codes_decoded_and_polygons_triangulated() {
    let m = icosphere(0).f32_exact();
    let a = ply::parse(ply_ascii(&m).as_bytes(), Path::new("a.ply")).unwrap();
    for (t, f) in a.triangles.iter().zip(&m.faces) {
        for (c, &i) in t.colors.iter().zip(f) {
            // red = i/255 as an sRGB code, green 0, blue 255 (linear 1).
            let red = linesample::film::srgb_to_linear(i as f64 / 255.0);
            assert_eq!(*c, DVec3::new(red, 0.0, 1.0));
        }
    }
    // A quad with a face colour (vertices uncoloured): two triangles, the face's colour.
    let quad = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_index\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 255 0\n";
    let q = ply::parse(quad.as_bytes(), Path::new("q.ply")).unwrap();
    assert_eq!(q.triangles.len(), 2);
    let area: f64 = q
        .triangles
        .iter()
        .map(|t| (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).length() / 2.0)
        .sum();
    assert!((area - 1.0).abs() < 1e-12, "{area}");
    assert!(q
        .triangles
        .iter()
        .all(|t| t.colors == [DVec3::new(1.0, 1.0, 0.0); 3]));
}

#[test]
fn stl_ascii_and_binary_read_the_mesh_written() {
    let m = icosphere(1).f32_exact();
    let want = expected(&m);
    let a = stl::parse(stl_ascii(&m).as_bytes(), Path::new("a.stl")).unwrap();
    assert_eq!(read(&a), want);
    let b = stl::parse(&stl_binary(&m), Path::new("b.stl")).unwrap();
    assert_eq!(read(&b), want);
    assert!(a.warnings.is_empty() && b.warnings.is_empty());
    // Trailing bytes after the declared triangles: read, with a warning.
    let mut extra = stl_binary(&m);
    extra.extend_from_slice(b"xyz");
    let e = stl::parse(&extra, Path::new("e.stl")).unwrap();
    assert_eq!(read(&e), want);
    assert_eq!(
        e.warnings,
        ["3 bytes after the 80 declared triangles ignored"]
    );
}

#[test]
fn hostile_counts_are_refused_before_reading() {
    let huge = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0";
    let e = ply::parse(huge.as_bytes(), Path::new("h.ply")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "h.ply: element 'vertex' declares 1000000000 items, more than the 4 bytes after the header can hold"
    );
    let empty = "ply\nformat ascii 1.0\nelement nothing 5\nend_header\n";
    let e = ply::parse(empty.as_bytes(), Path::new("n.ply")).unwrap_err();
    assert!(
        e.message.contains("declares 5 items but no properties"),
        "{e}"
    );
    let mut stl = vec![0u8; 80];
    stl.extend_from_slice(&100_000u32.to_le_bytes());
    stl.extend_from_slice(&[0; 50]);
    let e = stl::parse(&stl, Path::new("h.stl")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "h.stl: binary STL header declares 100000 triangles (5000084 bytes) but the file has 134 bytes"
    );
    // Out-of-range and negative face indices name the face.
    let m = icosphere(0).f32_exact();
    let bad = ply_ascii(&m).replace("3 0 11 5\n", "3 0 11 99\n");
    let e = ply::parse(bad.as_bytes(), Path::new("i.ply")).unwrap_err();
    assert!(e.message.contains("vertex index 99 out of range"), "{e}");
}

#[test]
fn point_clouds_say_there_is_nothing_to_draw() {
    let dir = tempfile::tempdir().unwrap();
    let cloud = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 1 1\n";
    let p = write(dir.path(), "cloud.ply", cloud.as_bytes());
    let e = load_mesh(&p).unwrap_err();
    assert_eq!(
        e.message,
        "nothing to draw: no faces: 2 vertices (a point cloud) have nothing to draw"
    );
}

#[test]
fn default_view_is_from_above_front_right_with_the_format_up_axis() {
    let dir = tempfile::tempdir().unwrap();
    let m = icosphere(1).f32_exact();
    let stl_path = write(dir.path(), "m.stl", &stl_binary(&m));
    let ply_path = write(dir.path(), "m.ply", ply_ascii(&m).as_bytes());
    let o = LoadOptions::default();
    for (path, up) in [(&stl_path, DVec3::Z), (&ply_path, DVec3::Y)] {
        let s = source::load(&path.to_string_lossy(), &o).unwrap().scene;
        let cam = s.camera.unwrap();
        // Seen from above (the eye on the up side) at 45° of elevation's cousin: the iso
        // direction (1,1,1)/√3 makes the up component 1/√3 of the distance.
        let d = cam.eye.normalize();
        assert!(
            (d.dot(up) - 1.0 / 3f64.sqrt()).abs() < 1e-9,
            "{path:?}: {d}"
        );
        assert!(cam.up.dot(up) > 0.0, "{path:?}: image up is world up");
        assert_eq!(s.triangles.len(), 80);
    }
}

#[test]
fn a_latin1_header_comment_loads_with_a_warning() {
    let m = icosphere(0).f32_exact();
    let text = ply_ascii(&m).replace("comment written by hand", "comment caf\u{e9}");
    let latin1: Vec<u8> = text.chars().map(|c| c as u32 as u8).collect();
    let a = ply::parse(&latin1, Path::new("l.ply")).unwrap();
    assert_eq!(read(&a), expected(&m));
    assert_eq!(
        a.warnings,
        ["line 3: not UTF-8 (byte 0xE9); decoded lossily (bad bytes shown as U+FFFD)"]
    );
}

/// Issue 33: old exporters write free text in the header ("Created by …"), which was
/// refused whole; it is read as a comment, with a warning naming the line, and the mesh is
/// the same as without it (blank header lines too, silently).
#[test]
fn a_header_line_of_free_text_is_read_as_a_comment() {
    let m = icosphere(0).f32_exact();
    let text = ply_ascii(&m).replace(
        "comment written by hand",
        "Created by FooScan 2.1\n\ncomment written by hand",
    );
    let a = ply::parse(text.as_bytes(), Path::new("free.ply")).unwrap();
    assert_eq!(read(&a), expected(&m));
    assert_eq!(
        a.warnings,
        ["PLY header line 3: 'Created by FooScan 2.1' is not a header keyword; read as a comment"]
    );
}

/// A binary PLY cut short says the file ends early, in one plain line without the inner
/// error's `Debug` dump (`Error { kind: UnexpectedEof, … }`, issue 33).
#[test]
fn a_truncated_binary_ply_says_it_ends_early() {
    let m = icosphere(0).f32_exact();
    let full = ply_binary(&m, false);
    let e = ply::parse(&full[..full.len() - 5], Path::new("cut.ply"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("element '") && e.contains("the file ends early"),
        "{e}"
    );
    assert!(!e.contains('\n') && !e.contains("kind:"), "{e}");
}

/// A header the parser refuses is named in one plain line, without the parser's `Debug`
/// dump (issue 33).
#[test]
fn a_bad_header_is_one_plain_line() {
    let bad = "ply\nformat ascii 1.0\nelement vertex two\nend_header\n";
    let e = ply::parse(bad.as_bytes(), Path::new("bad.ply"))
        .unwrap_err()
        .to_string();
    assert!(
        !e.contains('\n') && !e.contains("ParseError") && !e.contains('{'),
        "{e}"
    );
    assert!(
        e.contains("bad.ply") && e.contains("PLY header") && e.contains("element vertex two"),
        "{e}"
    );
}

/// PLY vertex normals (`nx ny nz` on every vertex) reach the shading as OBJ's `vn` do: one
/// unit normal per triangle corner, the vertex's own (normalized); a file where they are
/// zero gets none (computed instead).
#[test]
fn ply_vertex_normals_are_passed_to_the_shading() {
    let header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    let text = format!("{header}0 0 0 0 0 2\n1 0 0 0 1 1\n0 1 0 1 0 0\n3 0 1 2\n");
    let m = ply::parse(text.as_bytes(), Path::new("n.ply")).unwrap();
    let yz = DVec3::new(0.0, 1.0, 1.0).normalize();
    assert_eq!(m.normals, [Some([DVec3::Z, yz, DVec3::X])]);
    let zero = format!("{header}0 0 0 0 0 0\n1 0 0 0 1 1\n0 1 0 1 0 0\n3 0 1 2\n");
    let m = ply::parse(zero.as_bytes(), Path::new("z.ply")).unwrap();
    assert_eq!(m.normals, [None]);
    // Without the properties, none.
    let plain = ply::parse(ply_ascii(&icosphere(0)).as_bytes(), Path::new("p.ply")).unwrap();
    assert!(plain.normals.iter().all(Option::is_none));
}
