//! Fixture writers for the tests. They are deliberately independent of the readers under
//! test: OBJ text and glTF JSON are formatted by hand, binary buffers are packed by hand,
//! and base64 is encoded by the small encoder below (not the `base64` crate the reader uses).

#![allow(dead_code)]

use std::fmt::Write;
use std::path::Path;

/// A triangle mesh: positions and counter-clockwise (outward) faces.
#[derive(Clone, Debug)]
pub struct TriMesh {
    pub verts: Vec<[f64; 3]>,
    pub faces: Vec<[u32; 3]>,
}

impl TriMesh {
    /// The same mesh with every face wound the other way.
    pub fn flipped(&self) -> TriMesh {
        TriMesh {
            verts: self.verts.clone(),
            faces: self.faces.iter().map(|f| [f[0], f[2], f[1]]).collect(),
        }
    }

    /// Positions rounded to f32 (so OBJ text, glTF f32 buffers and JSON all hold the very
    /// same numbers).
    pub fn f32_exact(&self) -> TriMesh {
        TriMesh {
            verts: self
                .verts
                .iter()
                .map(|v| v.map(|x| x as f32 as f64))
                .collect(),
            faces: self.faces.clone(),
        }
    }
}

/// A unit icosphere: the icosahedron with each face split `n` times into four, vertices
/// pushed onto the sphere; shared midpoints are shared vertices, so the mesh is closed.
pub fn icosphere(n: u32) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut verts: Vec<[f64; 3]> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|v| normalize(*v))
    .collect();
    let mut faces: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..n {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::new();
        let mut midpoint = |a: u32, b: u32, verts: &mut Vec<[f64; 3]>| -> u32 {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (verts[a as usize], verts[b as usize]);
                verts.push(normalize([p[0] + q[0], p[1] + q[1], p[2] + q[2]]));
                verts.len() as u32 - 1
            })
        };
        for [a, b, c] in faces {
            let ab = midpoint(a, b, &mut verts);
            let bc = midpoint(b, c, &mut verts);
            let ca = midpoint(c, a, &mut verts);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        faces = next;
    }
    TriMesh { verts, faces }
}

fn normalize(v: [f64; 3]) -> [f64; 3] {
    let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / l)
}

/// OBJ text: `v` lines, then faces; faces `[start, end)` of each group get `usemtl NAME`.
pub fn obj_text(m: &TriMesh, mtllib: Option<&str>, groups: &[(&str, usize, usize)]) -> String {
    let mut s = String::from("# written by the test's own writer\n");
    if let Some(lib) = mtllib {
        writeln!(s, "mtllib {lib}").unwrap();
    }
    for v in &m.verts {
        // `{:?}` prints the shortest text that reads back as the same f64.
        writeln!(s, "v {:?} {:?} {:?}", v[0], v[1], v[2]).unwrap();
    }
    if groups.is_empty() {
        for f in &m.faces {
            writeln!(s, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1).unwrap();
        }
    }
    for (name, a, b) in groups {
        writeln!(s, "usemtl {name}").unwrap();
        for f in &m.faces[*a..*b] {
            writeln!(s, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1).unwrap();
        }
    }
    s
}

/// OBJ text with one normal per vertex: `v` and `vn` lines, faces `a//a b//b c//c`.
pub fn obj_text_with_normals(m: &TriMesh, normals: &[[f64; 3]]) -> String {
    let mut s = String::from("# written by the test's own writer\n");
    for v in &m.verts {
        writeln!(s, "v {:?} {:?} {:?}", v[0], v[1], v[2]).unwrap();
    }
    for n in normals {
        writeln!(s, "vn {:?} {:?} {:?}", n[0], n[1], n[2]).unwrap();
    }
    for f in &m.faces {
        let [a, b, c] = f.map(|i| i + 1);
        writeln!(s, "f {a}//{a} {b}//{b} {c}//{c}").unwrap();
    }
    s
}

/// glTF JSON with an embedded buffer for one white primitive with `POSITION`, `NORMAL`
/// (one per vertex) and u32 indices.
pub fn gltf_with_normals(m: &TriMesh, normals: &[[f64; 3]]) -> String {
    let mut bin = Vec::new();
    for v in m.verts.iter().chain(normals) {
        for x in v {
            bin.extend((*x as f32).to_le_bytes());
        }
    }
    let n = m.verts.len();
    for f in &m.faces {
        for i in f {
            bin.extend(i.to_le_bytes());
        }
    }
    let (lo, hi) = f32_bounds(m);
    format!(
        r#"{{"asset": {{"version": "2.0", "generator": "test writer"}},
  "scene": 0, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1}}, "indices": 2}}]}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": {n}, "type": "VEC3", "min": {lo:?}, "max": {hi:?}}},
    {{"bufferView": 0, "byteOffset": {}, "componentType": 5126, "count": {n}, "type": "VEC3"}},
    {{"bufferView": 1, "componentType": 5125, "count": {}, "type": "SCALAR"}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": {}}},
                  {{"buffer": 0, "byteOffset": {}, "byteLength": {}}}],
  "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}]}}"#,
        n * 12,
        m.faces.len() * 3,
        n * 24,
        n * 24,
        m.faces.len() * 12,
        bin.len(),
        b64(&bin)
    )
}

/// The bounds of the positions rounded to f32, as a glTF accessor's `min` and `max`.
fn f32_bounds(m: &TriMesh) -> ([f64; 3], [f64; 3]) {
    m.verts
        .iter()
        .fold(([f64::MAX; 3], [f64::MIN; 3]), |(lo, hi), v| {
            (
                [0, 1, 2].map(|k| lo[k].min(v[k] as f32 as f64)),
                [0, 1, 2].map(|k| hi[k].max(v[k] as f32 as f64)),
            )
        })
}

/// Standard base64 with padding.
pub fn b64(data: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in data.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// Packs f32 positions then u32 indices; returns (bytes, index byte offset).
pub fn pack(m: &TriMesh) -> (Vec<u8>, usize) {
    let mut b = Vec::new();
    for v in &m.verts {
        for x in v {
            b.extend((*x as f32).to_le_bytes());
        }
    }
    let off = b.len();
    for f in &m.faces {
        for i in f {
            b.extend(i.to_le_bytes());
        }
    }
    (b, off)
}

/// How the glTF buffer is stored.
pub enum Storage<'a> {
    /// Base64 in a `data:` URI.
    DataUri,
    /// A separate file of that name.
    External(&'a str),
    /// The GLB binary chunk (use [`glb`] on the JSON).
    Glb,
}

/// glTF JSON for one mesh, one primitive per material group `(r, g, b, first face, end)`
/// (or one white primitive when `groups` is empty), one node, the default scene.
pub fn gltf_json(
    m: &TriMesh,
    groups: &[([f64; 3], usize, usize)],
    storage: &Storage,
) -> (String, Vec<u8>) {
    let (bin, ioff) = pack(m);
    let n = m.verts.len();
    let (lo, hi) = f32_bounds(m);
    let whole = [([1.0, 1.0, 1.0], 0, m.faces.len())];
    let groups: &[([f64; 3], usize, usize)] = if groups.is_empty() { &whole } else { groups };
    let mut accessors = vec![format!(
        r#"{{"bufferView": 0, "componentType": 5126, "count": {n}, "type": "VEC3", "min": {lo:?}, "max": {hi:?}}}"#
    )];
    let mut prims = Vec::new();
    let mut materials = Vec::new();
    for (k, (c, a, b)) in groups.iter().enumerate() {
        accessors.push(format!(
            r#"{{"bufferView": 1, "byteOffset": {}, "componentType": 5125, "count": {}, "type": "SCALAR"}}"#,
            a * 12,
            (b - a) * 3
        ));
        materials.push(format!(
            r#"{{"pbrMetallicRoughness": {{"baseColorFactor": [{:?}, {:?}, {:?}, 1.0]}}}}"#,
            c[0], c[1], c[2]
        ));
        prims.push(format!(
            r#"{{"attributes": {{"POSITION": 0}}, "indices": {}, "material": {k}}}"#,
            k + 1
        ));
    }
    let uri = match storage {
        Storage::DataUri => format!(
            r#", "uri": "data:application/octet-stream;base64,{}""#,
            b64(&bin)
        ),
        Storage::External(name) => format!(r#", "uri": "{name}""#),
        Storage::Glb => String::new(),
    };
    let json = format!(
        r#"{{"asset": {{"version": "2.0", "generator": "test writer"}},
  "scene": 0, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{}]}}],
  "materials": [{}],
  "accessors": [{}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": {ioff}}},
                  {{"buffer": 0, "byteOffset": {ioff}, "byteLength": {}}}],
  "buffers": [{{"byteLength": {}{uri}}}]}}"#,
        prims.join(", "),
        materials.join(", "),
        accessors.join(", "),
        bin.len() - ioff,
        bin.len()
    );
    (json, bin)
}

/// A GLB container: header, JSON chunk (space-padded), BIN chunk (zero-padded).
pub fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while b.len() % 4 != 0 {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + if b.is_empty() { 0 } else { 8 + b.len() };
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((j.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(j);
    if !b.is_empty() {
        out.extend((b.len() as u32).to_le_bytes());
        out.extend(b"BIN\0");
        out.extend(b);
    }
    out
}

/// Writes `bytes` to `dir/name`, creating folders; returns the path.
pub fn write(dir: &Path, name: &str, bytes: &[u8]) -> std::path::PathBuf {
    let p = dir.join(name);
    if let Some(parent) = p.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&p, bytes).unwrap();
    p
}

/// One triangle's glTF with positions given as raw f32 bytes and custom JSON pieces, for
/// hostile-input tests: `extra_json` is spliced into the root object.
pub fn tiny_gltf_parts() -> TriMesh {
    TriMesh {
        verts: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        faces: vec![[0, 1, 2]],
    }
}

/// A PNG of 8-bit RGB `pixels` (row-major from the top), written by hand: the chunks with
/// their CRC-32, the image data as zlib *stored* blocks with its Adler-32 (no compressor, so
/// nothing is shared with the decoders under test). `claim` overrides the header's size.
pub fn png_rgb(width: u32, height: u32, pixels: &[[u8; 3]], claim: Option<(u32, u32)>) -> Vec<u8> {
    let mut raw = Vec::new();
    for row in pixels.chunks(width as usize) {
        raw.push(0); // filter type None
        raw.extend(row.iter().flatten());
    }
    let mut z = vec![0x78, 0x01];
    let blocks: Vec<&[u8]> = if raw.is_empty() {
        vec![&[]]
    } else {
        raw.chunks(65535).collect()
    };
    for (k, b) in blocks.iter().enumerate() {
        z.push(u8::from(k + 1 == blocks.len()));
        z.extend((b.len() as u16).to_le_bytes());
        z.extend((!(b.len() as u16)).to_le_bytes());
        z.extend(*b);
    }
    let (mut a, mut s) = (1u32, 0u32);
    for &x in &raw {
        a = (a + x as u32) % 65521;
        s = (s + a) % 65521;
    }
    z.extend(((s << 16) | a).to_be_bytes());
    let (w, h) = claim.unwrap_or((width, height));
    let mut ihdr = Vec::new();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 2, 0, 0, 0]);
    let mut out = vec![0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];
    for (kind, data) in [(b"IHDR", ihdr), (b"IDAT", z), (b"IEND", vec![])] {
        out.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend(&data);
        out.extend(&body);
        out.extend(crc32(&body).to_be_bytes());
    }
    out
}

/// CRC-32 (ISO 3309, as PNG uses), bit by bit.
fn crc32(data: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in data {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}
