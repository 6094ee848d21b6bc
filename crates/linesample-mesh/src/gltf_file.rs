//! glTF 2.0 (`.gltf` with external or embedded `data:` buffers, and `.glb`), through the
//! `gltf` crate with its default features off.
//!
//! The `gltf` crate parses and validates the JSON (indices in range, required fields); it is
//! built without `import` (which decodes images through the `image` crate) and without its
//! accessor reader: buffers and accessors are read here with explicit bounds checks, so that
//! what a file *claims* (a buffer's `byteLength`, an accessor's `count`) is checked against
//! the bytes that exist before anything is allocated.
//!
//! What is read:
//! - the default scene (or the first scene; with no scene, every node without a parent),
//!   walked from its root nodes with each node's transform (matrix or TRS) applied;
//! - primitives of mode TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN (strips and fans are
//!   unrolled with the glTF specification's vertex order, §3.7.2.1), indexed (u8, u16, u32)
//!   or not; POINTS and LINES* primitives are skipped with a warning;
//! - `POSITION` (f32 VEC3), `COLOR_0` (VEC3 or VEC4; f32, or normalized u8/u16; alpha
//!   ignored), and the material's `baseColorFactor` (alpha ignored), multiplied as the
//!   specification says. glTF colours are linear, as ours are;
//! - the material's `baseColorTexture`: its image (PNG or JPEG; a `data:` URI, a file
//!   inside the model's folder ([`texture_file::relative_path`]), or a buffer view, as GLB
//!   files hold them) decoded by [`texture_file::decode`] (sRGB to linear, as §3.9.2 says of
//!   base colour; the size checked before decoding), its sampler's `wrapS`, `wrapT` and
//!   `magFilter` (defaults REPEAT and LINEAR; `minFilter` is the renderer's own business),
//!   and the coordinates `TEXCOORD_n` of its `texCoord` (f32, or normalized u8/u16 VEC2),
//!   through `KHR_texture_transform` when the texture info has it ([`transform_uv`]). The
//!   texture multiplies the colour above. glTF's uv convention (origin at the top-left, v
//!   down) is the renderer's, so coordinates pass unchanged. A primitive without the
//!   coordinates its texture names is drawn untextured, with a warning;
//! - `NORMAL` (f32 VEC3), into world space for `--shade headlight` (without it, shading
//!   computes normals: [`crate::normals`]);
//! - the first camera met in the scene (depth-first, children in order) converted to a
//!   [`CameraDesc`]: the camera looks down its node's −z with +y up; perspective `yfov`
//!   (radians) → `fov_y_deg`, `znear` → `near`, `aspectRatio` → the default image shape;
//!   orthographic `ymag` (half the view height) → `height = 2·ymag` (`xmag` is implied by the
//!   image aspect).
//!
//! A node transform with a negative determinant mirrors the mesh; the glTF specification
//! says the winding then reverses, so such triangles are re-wound to keep front faces front.
//! Before the crate reads the file, [`crate::gltf_precheck`] refuses glTF 1.0 and required
//! extensions by name and warns of `alphaMode` MASK / BLEND (drawn opaque).
//! Sparse accessors, accessors without a buffer view, and quantized positions
//! (KHR_mesh_quantization) are errors (unsupported).

use crate::texture_file;
use crate::{gltf_precheck, read_limited, utf8, LoadError, Mesh, TriangleSink, MAX_FILE_BYTES};
use base64::Engine;
use glam::{DMat4, DVec2, DVec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::Mode;
use linesample::camera::CameraDesc;
use linesample::scene::TexCoords;
use linesample::texture::{Sampler, TexelFilter, Wrap};
use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Reads the external buffer `uri` (already percent-decoded) of which the file claims
/// `claimed` bytes; returns at least that many bytes or an error.
pub type BufferReader<'a> = dyn Fn(&str, u64) -> Result<Vec<u8>, String> + 'a;

/// Reads the external image file `rel` (a path inside the model's folder, already checked
/// by [`texture_file::relative_path`]) whole, within [`MAX_FILE_BYTES`].
pub type ImageReader<'a> = dyn Fn(&Path) -> Result<Vec<u8>, String> + 'a;

/// Loads a `.gltf` or `.glb` file; external buffers and images are read relative to its
/// folder.
pub fn load(path: &Path) -> Result<Mesh, LoadError> {
    let bytes = read_limited(path)?;
    let base = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let image_base = base.clone();
    let read_image = move |rel: &Path| -> Result<Vec<u8>, String> {
        read_limited(&image_base.join(rel)).map_err(|e| e.message)
    };
    let read = move |uri: &str, claimed: u64| -> Result<Vec<u8>, String> {
        let p = base.join(uri);
        let meta = std::fs::metadata(&p).map_err(|e| format!("cannot read '{uri}': {e}"))?;
        if meta.len() < claimed {
            return Err(format!(
                "'{uri}' has {} bytes but the file claims {claimed}",
                meta.len()
            ));
        }
        let f = std::fs::File::open(&p).map_err(|e| format!("cannot read '{uri}': {e}"))?;
        let mut data = Vec::with_capacity(claimed as usize);
        f.take(claimed)
            .read_to_end(&mut data)
            .map_err(|e| format!("cannot read '{uri}': {e}"))?;
        Ok(data)
    };
    parse_with_images(&bytes, path, &read, &read_image)
}

/// Parses glTF JSON or GLB bytes; `path` names the file in errors. External image files are
/// errors (there is no folder to read them from); [`parse_with_images`] reads them.
pub fn parse(bytes: &[u8], path: &Path, read_buffer: &BufferReader) -> Result<Mesh, LoadError> {
    let no_folder = |rel: &Path| -> Result<Vec<u8>, String> {
        Err(format!(
            "cannot read '{}': there is no folder to read image files from",
            rel.display()
        ))
    };
    parse_with_images(bytes, path, read_buffer, &no_folder)
}

/// [`parse`], reading external images with `read_image`.
pub fn parse_with_images(
    bytes: &[u8],
    path: &Path,
    read_buffer: &BufferReader,
    read_image: &ImageReader,
) -> Result<Mesh, LoadError> {
    let err = |m: String| LoadError::new(path, m);
    let mut warnings = gltf_precheck::check(bytes).map_err(err)?;
    check_container(bytes).map_err(err)?;
    let doc = parse_document(bytes).map_err(err)?;
    let buffers = resolve_buffers(&doc, read_buffer).map_err(err)?;
    let mut walker = Walker {
        buffers: &buffers,
        read_image,
        texture_ids: HashMap::new(),
        sink: TriangleSink::default(),
        camera: None,
        aspect: None,
        warnings: Vec::new(),
    };
    walker.walk(&doc).map_err(err)?;
    warnings.append(&mut walker.warnings);
    let (camera, aspect) = (walker.camera, walker.aspect);
    Ok(Mesh {
        camera,
        aspect,
        ..walker.sink.into_mesh(warnings)
    })
}

/// Parses and validates the document. The `gltf` crate's own validation indexes the
/// accessor list with each primitive's `POSITION` before checking that index (found by
/// fuzzing: `fuzz/corpus/fuzz_gltf/crash-position-accessor-out-of-range.glb`), so that index
/// is checked here first, then the crate validates the rest.
fn parse_document(bytes: &[u8]) -> Result<gltf::Gltf, String> {
    let raw = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| format!("invalid glTF: {e}"))?;
    let root = raw.document.into_json();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let pos = gltf::json::validation::Checked::Valid(gltf::Semantic::Positions);
            if let Some(i) = prim.attributes.get(&pos) {
                if i.value() >= root.accessors.len() {
                    return Err(format!(
                        "invalid glTF: meshes[{m}].primitives[{p}].attributes.POSITION: accessor {} does not exist",
                        i.value()
                    ));
                }
            }
        }
    }
    let document = gltf::Document::from_json(root).map_err(|e| format!("invalid glTF: {e}"))?;
    Ok(gltf::Gltf {
        document,
        blob: raw.blob,
    })
}

/// Checks what the `gltf` crate trusts: a GLB header's length (it subtracts 12 from it
/// unchecked) and, for JSON, that the text is UTF-8 (for a clearer message).
fn check_container(bytes: &[u8]) -> Result<(), String> {
    if bytes.starts_with(b"glTF") {
        if bytes.len() < 20 {
            return Err(format!(
                "truncated GLB: {} bytes, less than a header and a chunk header",
                bytes.len()
            ));
        }
        let word =
            |k: usize| u32::from_le_bytes([bytes[k], bytes[k + 1], bytes[k + 2], bytes[k + 3]]);
        let (version, length) = (word(4), word(8) as usize);
        if version != 2 {
            return Err(format!("GLB version {version} (only 2 is supported)"));
        }
        if length < 20 || length > bytes.len() {
            return Err(format!(
                "GLB header claims {length} bytes but the file has {}",
                bytes.len()
            ));
        }
        return Ok(());
    }
    // Neither container: say so, rather than where the bytes stop being text (random bytes
    // named `.glb` read "line 1: not UTF-8 text", issue 33).
    let first = bytes.iter().find(|b| !b.is_ascii_whitespace());
    if first != Some(&b'{') && !bytes.starts_with(b"\xEF\xBB\xBF{") {
        return Err(
            "neither a GLB (it does not start with 'glTF') nor glTF JSON (it does not start \
             with '{')"
                .into(),
        );
    }
    utf8(bytes).map(|_| ())
}

/// The bytes of every buffer, each exactly its claimed `byteLength`.
fn resolve_buffers(doc: &gltf::Gltf, read: &BufferReader) -> Result<Vec<Vec<u8>>, String> {
    let mut out = Vec::new();
    for b in doc.buffers() {
        let claimed = b.length() as u64;
        let name = format!("buffer {}", b.index());
        if claimed > MAX_FILE_BYTES {
            return Err(format!(
                "{name}: byteLength {claimed} exceeds the limit of {MAX_FILE_BYTES} bytes"
            ));
        }
        let mut data = match b.source() {
            gltf::buffer::Source::Bin => {
                let blob = doc.blob.as_deref().ok_or_else(|| {
                    format!("{name}: refers to the GLB binary chunk, which is missing")
                })?;
                if (blob.len() as u64) < claimed {
                    return Err(format!(
                        "{name}: byteLength {claimed} but the GLB binary chunk has {} bytes",
                        blob.len()
                    ));
                }
                blob[..claimed as usize].to_vec()
            }
            gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                decode_data_uri(uri, claimed).map_err(|e| format!("{name}: {e}"))?
            }
            gltf::buffer::Source::Uri(uri) => {
                let file = percent_decode(uri).map_err(|e| format!("{name}: {e}"))?;
                let rel = texture_file::relative_path(&file).map_err(|e| {
                    format!("{name}: uri '{uri}' is not a relative file path or a data: URI ({e})")
                })?;
                read(&rel.to_string_lossy(), claimed).map_err(|e| format!("{name}: {e}"))?
            }
        };
        if (data.len() as u64) < claimed {
            return Err(format!(
                "{name}: byteLength {claimed} but only {} bytes were read",
                data.len()
            ));
        }
        data.truncate(claimed as usize);
        out.push(data);
    }
    Ok(out)
}

/// Decodes a base64 `data:` URI, refusing one too short for `claimed` before decoding.
fn decode_data_uri(uri: &str, claimed: u64) -> Result<Vec<u8>, String> {
    let (header, payload) = uri.split_once(',').ok_or("data: URI without a comma")?;
    if !header.ends_with(";base64") {
        return Err("data: URI is not base64".into());
    }
    // Base64 holds 3 bytes per 4 characters: the payload bounds the decoded size.
    let most = payload.len() as u64 / 4 * 3 + 2;
    if most < claimed {
        return Err(format!(
            "byteLength {claimed} but the data: URI holds at most {most} bytes"
        ));
    }
    let engine = base64::engine::GeneralPurpose::new(
        &base64::alphabet::STANDARD,
        base64::engine::GeneralPurposeConfig::new()
            .with_decode_padding_mode(base64::engine::DecodePaddingMode::Indifferent),
    );
    engine
        .decode(payload)
        .map_err(|e| format!("bad base64 in data: URI: {e}"))
}

/// `%XX` escapes of a URI path.
fn percent_decode(s: &str) -> Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad %-escape in uri '{s}'"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("uri '{s}' is not UTF-8 once decoded"))
}

/// The bytes of buffer view `view`, bounds-checked against its buffer: `Err(None)` when the
/// buffer does not exist, `Err(Some(message))` when the view runs past its end.
fn view_bytes<'b>(
    view: &gltf::buffer::View,
    buffers: &'b [Vec<u8>],
) -> Result<&'b [u8], Option<String>> {
    let data = buffers.get(view.buffer().index()).ok_or(None)?;
    let end = view
        .offset()
        .checked_add(view.length())
        .filter(|&e| e <= data.len())
        .ok_or_else(|| {
            Some(format!(
                "buffer view {}: bytes {}..+{} run past buffer {} ({} bytes)",
                view.index(),
                view.offset(),
                view.length(),
                view.buffer().index(),
                data.len()
            ))
        })?;
    Ok(&data[view.offset()..end])
}

/// An accessor's elements as `f64` components, `comps` per element, bounds-checked.
fn read_accessor(acc: &gltf::Accessor, buffers: &[Vec<u8>]) -> Result<(Vec<f64>, usize), String> {
    let name = format!("accessor {}", acc.index());
    if acc.sparse().is_some() {
        return Err(format!("{name}: sparse accessors are not supported"));
    }
    let view = acc
        .view()
        .ok_or_else(|| format!("{name}: accessors without a buffer view are not supported"))?;
    let bytes =
        view_bytes(&view, buffers).map_err(|e| e.unwrap_or(format!("{name}: no such buffer")))?;
    let comps = acc.dimensions().multiplicity();
    let size = acc.data_type().size();
    let elem = comps * size;
    let stride = view.stride().unwrap_or(elem);
    if stride < elem {
        return Err(format!(
            "{name}: byteStride {stride} is less than the element size {elem}"
        ));
    }
    let count = acc.count();
    if count == 0 {
        return Ok((Vec::new(), comps));
    }
    let needed = (count - 1)
        .checked_mul(stride)
        .and_then(|n| n.checked_add(elem))
        .and_then(|n| n.checked_add(acc.offset()));
    if needed.is_none_or(|n| n > bytes.len()) {
        return Err(format!(
            "{name}: {count} elements of {elem} bytes (stride {stride}, offset {}) run past buffer view {} ({} bytes)",
            acc.offset(),
            view.index(),
            bytes.len()
        ));
    }
    // Bounded by the bytes that exist: count · stride ≤ view length.
    let mut out = Vec::with_capacity(count * comps);
    let normalized = acc.normalized();
    for k in 0..count {
        let at = acc.offset() + k * stride;
        for c in 0..comps {
            let p = &bytes[at + c * size..at + (c + 1) * size];
            out.push(component(acc.data_type(), p, normalized));
        }
    }
    Ok((out, comps))
}

/// One little-endian component; normalized integers map to [0, 1] (unsigned) or [−1, 1]
/// (signed, glTF §3.11: `max(c / (2ⁿ⁻¹ − 1), −1)`).
fn component(t: DataType, p: &[u8], normalized: bool) -> f64 {
    match t {
        DataType::F32 => f32::from_le_bytes([p[0], p[1], p[2], p[3]]) as f64,
        DataType::U32 => u32::from_le_bytes([p[0], p[1], p[2], p[3]]) as f64,
        DataType::U16 => {
            let v = u16::from_le_bytes([p[0], p[1]]) as f64;
            if normalized {
                v / 65535.0
            } else {
                v
            }
        }
        DataType::U8 => {
            let v = p[0] as f64;
            if normalized {
                v / 255.0
            } else {
                v
            }
        }
        DataType::I16 => {
            let v = i16::from_le_bytes([p[0], p[1]]) as f64;
            if normalized {
                (v / 32767.0).max(-1.0)
            } else {
                v
            }
        }
        DataType::I8 => {
            let v = p[0] as i8 as f64;
            if normalized {
                (v / 127.0).max(-1.0)
            } else {
                v
            }
        }
    }
}

/// Walks the scene graph, collecting triangles, their textures and the first camera.
struct Walker<'b> {
    buffers: &'b [Vec<u8>],
    read_image: &'b ImageReader<'b>,
    /// glTF texture index → index in `sink.textures` (each decoded once).
    texture_ids: HashMap<usize, u32>,
    sink: TriangleSink,
    camera: Option<CameraDesc>,
    aspect: Option<f64>,
    warnings: Vec<String>,
}

impl Walker<'_> {
    fn walk(&mut self, doc: &gltf::Gltf) -> Result<(), String> {
        let n_nodes = doc.nodes().len();
        let roots: Vec<gltf::Node> = match doc.default_scene().or_else(|| doc.scenes().next()) {
            Some(scene) => scene.nodes().collect(),
            None => {
                let mut has_parent = vec![false; n_nodes];
                for n in doc.nodes() {
                    for c in n.children() {
                        has_parent[c.index()] = true;
                    }
                }
                doc.nodes().filter(|n| !has_parent[n.index()]).collect()
            }
        };
        // Each node is visited once: a second visit means a cycle or a node with two
        // parents (both invalid glTF); either way it is refused rather than followed.
        let mut visited = vec![false; n_nodes];
        let mut stack: Vec<(gltf::Node, DMat4)> = roots
            .into_iter()
            .rev()
            .map(|n| (n, DMat4::IDENTITY))
            .collect();
        let mut skipped_modes = 0usize;
        while let Some((node, parent)) = stack.pop() {
            let i = node.index();
            if std::mem::replace(&mut visited[i], true) {
                return Err(format!(
                    "node {i} is reached twice in the scene graph (a cycle, or a node with two parents)"
                ));
            }
            let local =
                DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
            let world = parent * local;
            if !world.is_finite() {
                return Err(format!("node {i}: its transform is not finite"));
            }
            if let Some(cam) = node.camera() {
                if self.camera.is_none() {
                    self.set_camera(&cam, world);
                }
            }
            if let Some(mesh) = node.mesh() {
                for prim in mesh.primitives() {
                    let what = format!("mesh {} primitive {}", mesh.index(), prim.index());
                    match prim.mode() {
                        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan => {}
                        _ => {
                            skipped_modes += 1;
                            continue;
                        }
                    }
                    self.primitive(&prim, world, &what)
                        .map_err(|e| format!("{what} (node {i}): {e}"))?;
                }
            }
            let children: Vec<gltf::Node> = node.children().collect();
            for c in children.into_iter().rev() {
                stack.push((c, world));
            }
        }
        if skipped_modes > 0 {
            self.warnings.push(format!(
                "skipped {skipped_modes} point/line primitive(s) (only triangles are drawn)"
            ));
        }
        Ok(())
    }

    fn primitive(
        &mut self,
        prim: &gltf::Primitive,
        world: DMat4,
        what: &str,
    ) -> Result<(), String> {
        let pos_acc = prim
            .get(&gltf::Semantic::Positions)
            .ok_or("no POSITION attribute")?;
        if pos_acc.data_type() != DataType::F32 || pos_acc.dimensions() != Dimensions::Vec3 {
            return Err(
                "POSITION must be float VEC3 (quantized positions are not supported)".into(),
            );
        }
        let (pos, _) = read_accessor(&pos_acc, self.buffers)?;
        let n = pos_acc.count();
        let positions: Vec<DVec3> = pos
            .chunks_exact(3)
            .map(|p| world.transform_point3(DVec3::new(p[0], p[1], p[2])))
            .collect();
        let base = prim.material().pbr_metallic_roughness().base_color_factor();
        let base = DVec3::new(base[0] as f64, base[1] as f64, base[2] as f64);
        let colors: Vec<DVec3> = match prim.get(&gltf::Semantic::Colors(0)) {
            None => vec![base; n],
            Some(acc) => {
                let ok_type = acc.data_type() == DataType::F32
                    || (acc.normalized()
                        && matches!(acc.data_type(), DataType::U8 | DataType::U16));
                if !ok_type || !matches!(acc.dimensions(), Dimensions::Vec3 | Dimensions::Vec4) {
                    return Err("COLOR_0 must be VEC3 or VEC4 of float or normalized u8/u16".into());
                }
                if acc.count() != n {
                    return Err(format!(
                        "COLOR_0 has {} elements, POSITION {n}",
                        acc.count()
                    ));
                }
                let (c, k) = read_accessor(&acc, self.buffers)?;
                c.chunks_exact(k)
                    .map(|c| base * DVec3::new(c[0], c[1], c[2]))
                    .collect()
            }
        };
        let normals = self.normals(prim, world, n)?;
        let tex = self.base_texture(prim, n, what)?;
        let indices: Vec<usize> = match prim.indices() {
            None => (0..n).collect(),
            Some(acc) => {
                if !matches!(
                    acc.data_type(),
                    DataType::U8 | DataType::U16 | DataType::U32
                ) || acc.dimensions() != Dimensions::Scalar
                {
                    return Err("indices must be unsigned integer scalars".into());
                }
                let (ix, _) = read_accessor(&acc, self.buffers)?;
                let mut out = Vec::with_capacity(ix.len());
                for (k, &i) in ix.iter().enumerate() {
                    let i = i as usize;
                    if i >= n {
                        return Err(format!("index {k} is {i}, but there are {n} vertices"));
                    }
                    out.push(i);
                }
                out
            }
        };
        let mirror = world.determinant() < 0.0;
        for (t, mut tri) in unroll(prim.mode(), &indices).into_iter().enumerate() {
            if mirror {
                tri.swap(1, 2);
            }
            let given = normals.as_ref().map(|ns| tri.map(|i| ns[i]));
            let tc = tex.as_ref().map(|(texture, uv)| TexCoords {
                texture: *texture,
                uv: tri.map(|i| uv[i]),
            });
            self.sink.push_textured(
                tri.map(|i| positions[i]),
                tri.map(|i| colors[i]),
                given,
                tc,
                &|| format!("{what}, triangle {t}"),
            )?;
        }
        Ok(())
    }

    /// The primitive's `NORMAL`s (float VEC3, one per vertex) in world space: through the
    /// inverse transpose of `world`'s linear part, which keeps them perpendicular to the
    /// transformed surface; `None` when it has none.
    fn normals(
        &self,
        prim: &gltf::Primitive,
        world: DMat4,
        n: usize,
    ) -> Result<Option<Vec<DVec3>>, String> {
        let Some(acc) = prim.get(&gltf::Semantic::Normals) else {
            return Ok(None);
        };
        if acc.data_type() != DataType::F32 || acc.dimensions() != Dimensions::Vec3 {
            return Err("NORMAL must be float VEC3".into());
        }
        if acc.count() != n {
            return Err(format!("NORMAL has {} elements, POSITION {n}", acc.count()));
        }
        let (v, _) = read_accessor(&acc, self.buffers)?;
        let m = glam::DMat3::from_mat4(world).inverse().transpose();
        Ok(Some(
            v.chunks_exact(3)
                .map(|c| m * DVec3::new(c[0], c[1], c[2]))
                .collect(),
        ))
    }

    /// The primitive's base colour texture (its index in the sink) and the texture
    /// coordinates of its `n` vertices, transformed by `KHR_texture_transform`; `None`
    /// without a texture, or (with a warning) when the primitive lacks the coordinates.
    fn base_texture(
        &mut self,
        prim: &gltf::Primitive,
        n: usize,
        what: &str,
    ) -> Result<Option<(u32, Vec<DVec2>)>, String> {
        let Some(info) = prim
            .material()
            .pbr_metallic_roughness()
            .base_color_texture()
        else {
            return Ok(None);
        };
        let transform = info.texture_transform();
        // The extension's texCoord, when given, overrides the texture info's (its spec).
        let set = transform
            .as_ref()
            .and_then(|t| t.tex_coord())
            .unwrap_or(info.tex_coord());
        let Some(acc) = prim.get(&gltf::Semantic::TexCoords(set)) else {
            self.warnings.push(format!(
                "{what}: its base colour texture uses TEXCOORD_{set}, which it lacks; drawn untextured"
            ));
            return Ok(None);
        };
        let ok_type = acc.data_type() == DataType::F32
            || (acc.normalized() && matches!(acc.data_type(), DataType::U8 | DataType::U16));
        if !ok_type || acc.dimensions() != Dimensions::Vec2 {
            return Err(format!(
                "TEXCOORD_{set} must be VEC2 of float or normalized u8/u16"
            ));
        }
        if acc.count() != n {
            return Err(format!(
                "TEXCOORD_{set} has {} elements, POSITION {n}",
                acc.count()
            ));
        }
        let (c, _) = read_accessor(&acc, self.buffers)?;
        let t = transform.map(|t| UvTransform {
            offset: t.offset().map(f64::from),
            rotation: f64::from(t.rotation()),
            scale: t.scale().map(f64::from),
        });
        let uv = c
            .chunks_exact(2)
            .map(|c| {
                let uv = DVec2::new(c[0], c[1]);
                t.as_ref().map_or(uv, |t| transform_uv(t, uv))
            })
            .collect();
        let texture = self.texture(&info.texture())?;
        Ok(Some((texture, uv)))
    }

    /// The sink's index of glTF texture `tex`, decoding its image the first time.
    fn texture(&mut self, tex: &gltf::Texture) -> Result<u32, String> {
        if let Some(&k) = self.texture_ids.get(&tex.index()) {
            return Ok(k);
        }
        let image = tex.source();
        let (bytes, name) = self.image_bytes(&image)?;
        let what = format!("texture {}, image {}{name}", tex.index(), image.index());
        let texture =
            texture_file::decode_counted(&bytes, sampler(&tex.sampler()), &mut self.sink.texels)
                .map_err(|e| format!("{what}: {e}"))?;
        let k = self.sink.textures.len() as u32;
        self.sink.textures.push(Arc::new(texture));
        self.texture_ids.insert(tex.index(), k);
        Ok(k)
    }

    /// An image's encoded bytes and, for a file, `" 'NAME'"` for messages. A buffer view is
    /// bounds-checked against its buffer; a file must lie inside the model's folder.
    fn image_bytes(&self, image: &gltf::Image) -> Result<(Vec<u8>, String), String> {
        let what = format!("image {}", image.index());
        match image.source() {
            gltf::image::Source::View { view, .. } => {
                let bytes = view_bytes(&view, self.buffers).map_err(|e| match e {
                    Some(e) => format!("{what}: {e}"),
                    None => format!("{what}: no such buffer"),
                })?;
                Ok((bytes.to_vec(), String::new()))
            }
            gltf::image::Source::Uri { uri, .. } if uri.starts_with("data:") => {
                let bytes = decode_data_uri(uri, 0).map_err(|e| format!("{what}: {e}"))?;
                Ok((bytes, String::new()))
            }
            gltf::image::Source::Uri { uri, .. } => {
                let file = percent_decode(uri).map_err(|e| format!("{what}: {e}"))?;
                let rel: PathBuf =
                    texture_file::relative_path(&file).map_err(|e| format!("{what}: {e}"))?;
                let name = format!(" '{}'", rel.display());
                let bytes = (self.read_image)(&rel).map_err(|e| format!("{what}{name}: {e}"))?;
                Ok((bytes, name))
            }
        }
    }

    /// The camera of `node` with world matrix `world`; an unusable one is a warning.
    fn set_camera(&mut self, cam: &gltf::Camera, world: DMat4) {
        let eye = world.transform_point3(DVec3::ZERO);
        let forward = world.transform_vector3(DVec3::NEG_Z);
        let up = world.transform_vector3(DVec3::Y);
        let (Some(forward), Some(up)) = (forward.try_normalize(), up.try_normalize()) else {
            self.warnings.push(format!(
                "camera {}: its node transform is degenerate; ignored",
                cam.index()
            ));
            return;
        };
        let [eye, target, up] = [eye, eye + forward, up].map(|v| v.to_array());
        let desc = match cam.projection() {
            gltf::camera::Projection::Perspective(p) => {
                self.aspect = p.aspect_ratio().map(f64::from);
                CameraDesc::Perspective {
                    eye,
                    target,
                    up,
                    fov_y_deg: (p.yfov() as f64).to_degrees(),
                    near: Some(p.znear() as f64),
                }
            }
            gltf::camera::Projection::Orthographic(o) => CameraDesc::Orthographic {
                eye,
                target,
                up,
                height: 2.0 * o.ymag() as f64,
            },
        };
        // Validate now so a bad camera is a warning naming it, not a scene error later.
        match desc.validate(1, 1) {
            Ok(_) => self.camera = Some(desc),
            Err(e) => {
                self.aspect = None;
                self.warnings
                    .push(format!("camera {}: {e}; ignored", cam.index()));
            }
        }
    }
}

/// The sampler of a texture (glTF §5.26; defaults REPEAT, and LINEAR for an absent
/// `magFilter`).
fn sampler(s: &gltf::texture::Sampler) -> Sampler {
    use gltf::texture::{MagFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
    };
    Sampler {
        wrap_u: wrap(s.wrap_s()),
        wrap_v: wrap(s.wrap_t()),
        mag: match s.mag_filter() {
            Some(MagFilter::Nearest) => TexelFilter::Nearest,
            Some(MagFilter::Linear) | None => TexelFilter::Linear,
        },
    }
}

/// A `KHR_texture_transform`: offset, rotation (radians), scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Added last.
    pub offset: [f64; 2],
    /// Radians, counter-clockwise in the texture image seen with v down (the extension's).
    pub rotation: f64,
    /// Applied first.
    pub scale: [f64; 2],
}

/// `KHR_texture_transform` applied to `uv`: the extension's matrix `T · R · S` times
/// `(u, v, 1)`, with (from its specification) `T = [[1, 0, oₓ], [0, 1, o_y], [0, 0, 1]]`,
/// `R = [[cos r, sin r, 0], [−sin r, cos r, 0], [0, 0, 1]]`, `S = diag(sₓ, s_y, 1)`; so
/// `u' = cos r·sₓu + sin r·s_yv + oₓ`, `v' = −sin r·sₓu + cos r·s_yv + o_y`.
pub fn transform_uv(t: &UvTransform, uv: DVec2) -> DVec2 {
    let (s, c) = t.rotation.sin_cos();
    let (su, sv) = (t.scale[0] * uv.x, t.scale[1] * uv.y);
    DVec2::new(
        c * su + s * sv + t.offset[0],
        -s * su + c * sv + t.offset[1],
    )
}

/// Triangles of a primitive as vertex index triples (glTF 2.0 §3.7.2.1 vertex orders).
fn unroll(mode: Mode, ix: &[usize]) -> Vec<[usize; 3]> {
    match mode {
        Mode::Triangles => ix.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        Mode::TriangleStrip => (0..ix.len().saturating_sub(2))
            .map(|i| {
                let odd = i % 2;
                [ix[i], ix[i + 1 + odd], ix[i + 2 - odd]]
            })
            .collect(),
        Mode::TriangleFan => (0..ix.len().saturating_sub(2))
            .map(|i| [ix[i + 1], ix[i + 2], ix[0]])
            .collect(),
        _ => Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_and_fans_unroll_with_consistent_winding() {
        // A strip over a quad row 0-1-2-3 (zig-zag) gives two counter-clockwise triangles
        // when the first is; likewise a fan.
        assert_eq!(
            unroll(Mode::TriangleStrip, &[0, 1, 2, 3]),
            vec![[0, 1, 2], [1, 3, 2]]
        );
        assert_eq!(
            unroll(Mode::TriangleFan, &[0, 1, 2, 3]),
            vec![[1, 2, 0], [2, 3, 0]]
        );
        assert!(unroll(Mode::TriangleStrip, &[0, 1]).is_empty());
        assert_eq!(unroll(Mode::Triangles, &[0, 1, 2, 3]), vec![[0, 1, 2]]);
    }

    #[test]
    fn normalized_components_follow_the_specification() {
        assert_eq!(component(DataType::U8, &[255], true), 1.0);
        assert_eq!(component(DataType::U16, &[0xff, 0xff], true), 1.0);
        assert_eq!(component(DataType::I8, &[0x80], true), -1.0);
        assert_eq!(component(DataType::U8, &[7], false), 7.0);
    }

    #[test]
    fn percent_escapes_decode() {
        assert_eq!(percent_decode("a%20b.bin").unwrap(), "a b.bin");
        assert!(percent_decode("a%2").is_err());
        assert!(percent_decode("%ff").is_err());
    }
}
