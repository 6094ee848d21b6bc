//! Hostile and broken files: each ends in an error naming the file and the problem, never a
//! panic and never an allocation sized by what the file claims.

mod common;

use common::*;
use linesample_mesh::gltf_file;
use linesample_mesh::{load_mesh, load_scene, obj, LoadError};
use std::path::Path;

fn no_mtl(_: &str) -> Result<Vec<u8>, String> {
    Err("not available".into())
}

fn no_buffer(_: &str, _: u64) -> Result<Vec<u8>, String> {
    Err("not available".into())
}

fn gltf(bytes: &[u8]) -> Result<linesample_mesh::Mesh, LoadError> {
    gltf_file::parse(bytes, Path::new("x.gltf"), &no_buffer)
}

/// A valid one-triangle glTF body with the pieces hostile tests change.
fn body(count: u32, byte_length: u64, nodes: &str, view_len: u32) -> String {
    let bin: Vec<u8> = [0f32, 0., 0., 1., 0., 0., 0., 1., 0.]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": {nodes},
        "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
        "accessors": [{{"bufferView": 0, "componentType": 5126, "count": {count}, "type": "VEC3",
                       "min": [0,0,0], "max": [1,1,0]}}],
        "bufferViews": [{{"buffer": 0, "byteLength": {view_len}}}],
        "buffers": [{{"byteLength": {byte_length}, "uri": "data:application/octet-stream;base64,{}"}}]}}"#,
        b64(&bin)
    )
}

fn err(r: Result<linesample_mesh::Mesh, LoadError>) -> String {
    r.expect_err("must fail").to_string()
}

#[test]
fn the_valid_body_loads() {
    let m = gltf(body(3, 36, "[{\"mesh\": 0}]", 36).as_bytes()).unwrap();
    assert_eq!(m.triangles.len(), 1);
}

#[test]
fn a_ten_gigabyte_buffer_claim_is_refused_before_allocating() {
    let e = err(gltf(
        body(3, 10_000_000_000, "[{\"mesh\": 0}]", 36).as_bytes(),
    ));
    assert_eq!(
        e,
        "x.gltf: buffer 0: byteLength 10000000000 exceeds the limit of 2147483648 bytes"
    );
    // Under the limit but far more than the data URI holds.
    let e = err(gltf(
        body(3, 1_000_000_000, "[{\"mesh\": 0}]", 36).as_bytes(),
    ));
    assert!(
        e.contains("byteLength 1000000000 but the data: URI holds at most"),
        "{e}"
    );
    // In a GLB: more than the binary chunk.
    let (j, bin) = gltf_json(&tiny_gltf_parts(), &[], &Storage::Glb);
    let j = j.replace(
        &format!("\"byteLength\": {}}}]", bin.len()),
        "\"byteLength\": 2000000000}]",
    );
    let e = err(gltf(&glb(&j, &bin)));
    assert!(
        e.contains("byteLength 2000000000 but the GLB binary chunk has"),
        "{e}"
    );
    // An external file shorter than claimed (checked from its size, not by reading it).
    let dir = tempfile::tempdir().unwrap();
    let (j, bin) = gltf_json(&tiny_gltf_parts(), &[], &Storage::External("t.bin"));
    write(dir.path(), "t.bin", &bin[..10]);
    let e = load_mesh(&write(dir.path(), "t.gltf", j.as_bytes())).unwrap_err();
    assert!(
        e.message
            .contains("'t.bin' has 10 bytes but the file claims 48"),
        "{e}"
    );
}

#[test]
fn absurd_accessor_counts_and_views_are_refused() {
    let e = err(gltf(
        body(4_000_000_000, 36, "[{\"mesh\": 0}]", 36).as_bytes(),
    ));
    assert!(
        e.contains("accessor 0: 4000000000 elements of 12 bytes"),
        "{e}"
    );
    let e = err(gltf(body(3, 36, "[{\"mesh\": 0}]", 4_000_000).as_bytes()));
    assert!(
        e.contains("buffer view 0: bytes 0..+4000000 run past buffer 0 (36 bytes)"),
        "{e}"
    );
}

#[test]
fn bad_indices_are_refused() {
    let mut bin: Vec<u8> = [0f32, 0., 0., 1., 0., 0., 0., 1., 0.]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    bin.extend([0u8, 1, 7, 0]);
    let text = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
        "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
        "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0,0,0], "max": [1,1,0]}},
                      {{"bufferView": 1, "componentType": 5121, "count": 3, "type": "SCALAR"}}],
        "bufferViews": [{{"buffer": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 4}}],
        "buffers": [{{"byteLength": 40, "uri": "data:application/octet-stream;base64,{}"}}]}}"#,
        b64(&bin)
    );
    let e = err(gltf(text.as_bytes()));
    assert_eq!(
        e,
        "x.gltf: mesh 0 primitive 0 (node 0): index 2 is 7, but there are 3 vertices"
    );
    // An index to a missing accessor is caught by the gltf crate's validation.
    let e = err(gltf(
        text.replace("\"indices\": 1", "\"indices\": 9").as_bytes(),
    ));
    assert!(e.starts_with("x.gltf: invalid glTF"), "{e}");
}

#[test]
fn cyclic_and_shared_nodes_are_refused() {
    // 0 → 1 → 0: a cycle.
    let e = err(gltf(
        body(
            3,
            36,
            r#"[{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
            36,
        )
        .as_bytes(),
    ));
    assert!(e.contains("node 0 is reached twice"), "{e}");
    // A self-loop.
    let e = err(gltf(
        body(3, 36, r#"[{"mesh": 0, "children": [0]}]"#, 36).as_bytes(),
    ));
    assert!(e.contains("node 0 is reached twice"), "{e}");
    // A node listed twice: a "diamond" that would double the work at each level.
    let e = err(gltf(
        body(3, 36, r#"[{"children": [1, 1]}, {"mesh": 0}]"#, 36).as_bytes(),
    ));
    assert!(e.contains("node 1 is reached twice"), "{e}");
    // A deep chain is fine (no recursion, so no stack overflow).
    let n = 5000;
    let nodes: Vec<String> = (0..n)
        .map(|i| {
            if i + 1 < n {
                format!(r#"{{"children": [{}]}}"#, i + 1)
            } else {
                r#"{"mesh": 0}"#.to_string()
            }
        })
        .collect();
    let m = gltf(body(3, 36, &format!("[{}]", nodes.join(",")), 36).as_bytes()).unwrap();
    assert_eq!(m.triangles.len(), 1);
}

#[test]
fn nan_positions_are_refused() {
    let bin: Vec<u8> = [0f32, 0., 0., f32::NAN, 0., 0., 0., 1., 0.]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let text = body(3, 36, "[{\"mesh\": 0}]", 36).replace(
        &b64(&[0f32, 0., 0., 1., 0., 0., 0., 1., 0.]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect::<Vec<u8>>()),
        &b64(&bin),
    );
    let e = err(gltf(text.as_bytes()));
    assert!(
        e.contains(
            "mesh 0 primitive 0 (node 0): mesh 0 primitive 0, triangle 0: a vertex is not finite"
        ),
        "{e}"
    );
}

#[test]
fn truncated_and_corrupt_glb_never_panics() {
    let m = icosphere(1);
    let (j, bin) = gltf_json(&m, &[([0.5, 0.5, 0.5], 0, 80)], &Storage::Glb);
    let full = glb(&j, &bin);
    assert_eq!(gltf(&full).unwrap().triangles.len(), 80);
    // Every prefix, and every single-byte corruption of the header and chunk headers.
    for k in 0..full.len() {
        let _ = gltf(&full[..k]);
    }
    for k in 0..28 {
        for v in [0u8, 1, 0x7f, 0xff] {
            let mut b = full.clone();
            b[k] = v;
            let _ = gltf(&b);
        }
    }
    // The header length field below 12 (the gltf crate subtracts 12 from it unchecked).
    let mut b = full.clone();
    b[8..12].copy_from_slice(&3u32.to_le_bytes());
    let e = err(gltf(&b));
    assert!(e.contains("GLB header claims 3 bytes"), "{e}");
    let e = err(gltf(&full[..15]));
    assert!(e.contains("truncated GLB"), "{e}");
    // Issue 33: random bytes named `.glb` read "line 1: not UTF-8 text".
    let noise: Vec<u8> = (0u32..200)
        .map(|k| (k.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    let e = err(gltf(&noise));
    assert!(
        e.contains("neither a GLB (it does not start with 'glTF') nor glTF JSON"),
        "{e}"
    );
}

#[test]
fn non_utf8_files_name_the_place() {
    let e = err(gltf(b"{\"asset\": {\"version\": \"2.0\xff\"}}"));
    assert_eq!(
        e,
        "x.gltf: line 1: not UTF-8 text (invalid byte at offset 26)"
    );
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "s.json",
        b"{\"width\": 4,\n \"height\": 4, \xc3\x28}",
    );
    let e = load_scene(&p).unwrap_err();
    assert!(
        e.to_string()
            .ends_with("s.json: line 2: not UTF-8 text (invalid byte at offset 27)"),
        "{e}"
    );
    // OBJ text is decoded lossily instead (names and comments from other tools), with one
    // warning naming the line; a bad byte in a number is still an error.
    let m = obj::parse(b"v 0 0 0\n# \xff\n", Path::new("o.obj"), &no_mtl).unwrap();
    assert_eq!(
        m.warnings,
        ["line 2: not UTF-8 (byte 0xFF); decoded lossily (bad bytes shown as U+FFFD)"]
    );
    let e = obj::parse(b"v 0 0 0\xff\n", Path::new("o.obj"), &no_mtl).unwrap_err();
    assert!(e.to_string().starts_with("o.obj: line 1: "), "{e}");
}

#[test]
fn truncated_obj_never_panics() {
    let text = obj_text(&icosphere(1), Some("x.mtl"), &[("a", 0, 40), ("b", 40, 80)]);
    let bytes = text.as_bytes();
    for k in (0..bytes.len()).step_by(7) {
        let _ = obj::parse(&bytes[..k], Path::new("o.obj"), &no_mtl);
    }
    let m = obj::parse(bytes, Path::new("o.obj"), &no_mtl).unwrap();
    assert_eq!(m.triangles.len(), 80);
}

#[test]
fn missing_files_directories_and_empty_meshes_are_clear() {
    let dir = tempfile::tempdir().unwrap();
    let e = load_mesh(&dir.path().join("none.glb")).unwrap_err();
    assert!(e.message.starts_with("cannot read"), "{e}");
    std::fs::create_dir(dir.path().join("d.obj")).unwrap();
    let e = load_mesh(&dir.path().join("d.obj")).unwrap_err();
    assert_eq!(e.message, "is a directory, not a file");
    let p = write(dir.path(), "empty.obj", b"# nothing\n");
    let e = load_scene(&p).unwrap_err();
    assert!(
        e.to_string()
            .ends_with("empty.obj: nothing to draw: the file has no faces"),
        "{e}"
    );
    let e = load_mesh(&write(dir.path(), "bad.gltf", b"{\"asset\": 1}")).unwrap_err();
    assert!(e.message.starts_with("invalid glTF"), "{e}");
}

#[test]
fn data_uri_problems_are_named() {
    let ok = body(3, 36, "[{\"mesh\": 0}]", 36);
    let e = err(gltf(ok.replace(";base64,", ";base64,!!").as_bytes()));
    assert!(e.contains("buffer 0: bad base64"), "{e}");
    let e = err(gltf(ok.replace(";base64,", ",").as_bytes()));
    assert!(e.contains("buffer 0: data: URI is not base64"), "{e}");
    let e = err(gltf(
        ok.replace(
            "data:application/octet-stream;base64,",
            "http://example.invalid/",
        )
        .as_bytes(),
    ));
    assert!(
        e.contains("is not a relative file path or a data: URI"),
        "{e}"
    );
}

/// Regression: the first crash cargo-fuzz found. A primitive whose POSITION names an
/// accessor that does not exist made the `gltf-json` validator index out of bounds.
#[test]
fn fuzz_crash_position_accessor_out_of_range() {
    let data = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fuzz/corpus/fuzz_gltf/crash-position-accessor-out-of-range.glb"
    ))
    .unwrap();
    let e = err(gltf(&data));
    assert!(
        e.contains("meshes[0].primitives[1].attributes.POSITION: accessor 5 does not exist"),
        "{e}"
    );
    let text = body(3, 36, "[{\"mesh\": 0}]", 36).replace("\"POSITION\": 0", "\"POSITION\": 99");
    let e = err(gltf(text.as_bytes()));
    assert!(e.contains("accessor 99 does not exist"), "{e}");
}

/// Regression: `linesample render /dev/zero` read without bound (20 GB resident after 20 s):
/// a device has no size to check first. It is refused by its type, before any read.
#[cfg(unix)]
#[test]
fn devices_are_refused_before_reading() {
    for dev in ["/dev/zero", "/dev/urandom"] {
        if !Path::new(dev).exists() {
            continue;
        }
        let e = linesample_mesh::load(Path::new(dev)).unwrap_err();
        assert_eq!(e.to_string(), format!("{dev}: is a device, not a file"));
    }
}
