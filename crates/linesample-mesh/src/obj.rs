//! Wavefront OBJ with MTL materials, through `tobj`.
//!
//! What is read: vertex positions (`v x y z`, `v x y z w`), vertex colours (`v x y z r g b`,
//! used when *every* vertex has one; otherwise ignored with a warning), faces (`f`, any
//! number of vertices, relative and absolute indices, `v/vt/vn` forms), groups and objects,
//! `mtllib` / `usemtl` with the diffuse colour `Kd` and the diffuse texture `map_Kd`, vertex
//! normals (`vn`, used when every face vertex names one, as vertex colours are; else
//! computed, with a warning, for `--shade headlight`: [`crate::normals`]), texture
//! coordinates (`vt`, used under the same rule). Lines (`l`) and points (`p`) are skipped.
//!
//! Textures: a face whose material has a `map_Kd` is textured with that image (PNG or JPEG,
//! a file inside the OBJ's folder, [`texture_file::relative_path`], read relative to that
//! folder as material libraries are; decoded by [`texture_file::decode`] from sRGB to
//! linear, since image files hold display colours), times `Kd` (or white). OBJ's `v` runs
//! *up* from the bottom of the image while ours runs down from the top, so
//! `v_ours = 1 − v_obj` (and `u` is unchanged). The `map_Kd` options `-o u v` (offset) and
//! `-s u v` (scale) apply in OBJ's coordinates first (`uv·s + o`), `-clamp on` clamps to the
//! edge (else the texture repeats); other options are skipped. A texture file that cannot
//! be read (missing, as when a model is copied without its images) is a *warning* and its
//! faces are drawn untextured, as a missing material library is; a file that is there but
//! is not a usable image (corrupt, truncated, too large), or a name outside the folder, is
//! an error naming it, since drawing white would hide a broken asset.
//!
//! Colour of a face: its vertex colours if the file has them, else its material's `Kd`, else
//! white. `Kd` and vertex colours are taken as linear RGB (OBJ does not say; this is what
//! Blender writes).
//!
//! Polygons are triangulated by ear clipping on their best-fit plane ([`crate::triangulate`])
//! rather than by `tobj`'s fan, which is wrong for concave polygons.
//!
//! Material libraries are resolved relative to the OBJ file's folder. A missing or unreadable
//! MTL file, and a `usemtl` naming no known material, are *warnings*, not errors: the geometry
//! is still right, and exporters often leave a stale `mtllib` line behind; the faces get the
//! default white (and `--shade headlight` still shows their shape).
//!
//! Text that is not UTF-8 (a Latin-1 material name) is decoded lossily with a warning, and
//! UTF-16 is read ([`crate::tolerant`]).
//!
//! Robustness: before `tobj` sees the text, one pass checks it line by line (numbers
//! finite, face indices in range, face sizes bounded) and rewrites faces to plain absolute
//! position indices. That gives errors with line numbers and keeps inputs away from `tobj`
//! paths that panic (an overflow on texture index 0, `Kd` with fewer than three numbers).
//! MTL files get the same treatment: only `newmtl` and a checked `Kd` are passed on (and
//! `map_Kd` is read here, not by `tobj`).

use crate::texture_file;
use crate::triangulate::{triangulate, MAX_FACE_VERTICES};
use crate::{read_limited, tolerant, LoadError, Mesh, TriangleSink};
use glam::{DVec2, DVec3};
use linesample::scene::TexCoords;
use linesample::texture::{Sampler, Wrap};
use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;
use std::sync::Arc;

/// Reads a file the OBJ names (a material library, or a texture image named by one), by
/// its name as written, and returns its bytes.
pub type MtlReader<'a> = dyn Fn(&str) -> Result<Vec<u8>, String> + 'a;

/// Loads an OBJ file; material libraries are read relative to its folder.
pub fn load(path: &Path) -> Result<Mesh, LoadError> {
    let bytes = read_limited(path)?;
    let base = path.parent().unwrap_or(Path::new("")).to_path_buf();
    let read_mtl = move |name: &str| -> Result<Vec<u8>, String> {
        read_limited(&base.join(name)).map_err(|e| e.message)
    };
    parse(&bytes, path, &read_mtl)
}

/// Parses OBJ bytes; `path` names the file in errors; `read_mtl` reads material libraries.
pub fn parse(bytes: &[u8], path: &Path, read_mtl: &MtlReader) -> Result<Mesh, LoadError> {
    let err = |m: String| LoadError::new(path, m);
    let mut decoded = Vec::new();
    let text = tolerant::text(bytes, &mut decoded).map_err(err)?;
    let mut clean = sanitize(&text).map_err(err)?;
    clean.warnings.splice(0..0, decoded);
    let warnings = RefCell::new(clean.warnings);
    let mut material_names: BTreeSet<String> = BTreeSet::new();
    let names = RefCell::new(&mut material_names);
    let diffuse_maps: RefCell<BTreeMap<String, MapKd>> = RefCell::new(BTreeMap::new());
    let loader = |p: &Path| -> tobj::MTLLoadResult {
        let name = p.to_string_lossy().into_owned();
        let fail = |w: String| {
            warnings.borrow_mut().push(w);
            Err(tobj::LoadError::OpenFileFailed)
        };
        let bytes = match read_mtl(&name) {
            Ok(b) => b,
            Err(e) => {
                return fail(format!(
                    "material library '{name}' not loaded ({e}); its faces are white"
                ))
            }
        };
        let mut decoded = Vec::new();
        let text = match tolerant::text(&bytes, &mut decoded) {
            Ok(t) => {
                for w in decoded {
                    warnings
                        .borrow_mut()
                        .push(format!("material library '{name}': {w}"));
                }
                t
            }
            Err(e) => {
                return fail(format!(
                    "material library '{name}': {e}; its faces are white"
                ))
            }
        };
        let mtl = match sanitize_mtl(&text) {
            Ok((m, maps)) => {
                diffuse_maps.borrow_mut().extend(maps);
                m
            }
            Err(e) => {
                return fail(format!(
                    "material library '{name}': {e}; its faces are white"
                ))
            }
        };
        let result = tobj::load_mtl_buf(&mut mtl.as_bytes());
        if let Ok((mats, _)) = &result {
            names
                .borrow_mut()
                .extend(mats.iter().map(|m| m.name.clone()));
        }
        result
    };
    let options = tobj::LoadOptions {
        triangulate: false,
        single_index: false,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, materials) = tobj::load_obj_buf(&mut clean.text.as_bytes(), &options, loader)
        .map_err(|e| err(format!("{e}")))?;
    let materials = materials.unwrap_or_default();
    let mut warnings = warnings.into_inner();
    for used in &clean.used_materials {
        if !material_names.contains(used) {
            warnings.push(format!(
                "material '{used}' is not defined in any material library; its faces are white"
            ));
        }
    }
    let mut sink = TriangleSink::default();
    let diffuse_maps = diffuse_maps.into_inner();
    let mut textures = Textures::default();
    for model in &models {
        let material = model.mesh.material_id.and_then(|i| materials.get(i));
        let kd = material.and_then(|m| m.diffuse).map(DVec3::from_array);
        let map = material.and_then(|m| diffuse_maps.get(&m.name));
        let tex = match map {
            Some(map) if model.mesh.texcoord_indices.is_empty() => {
                warnings.push(format!(
                    "object '{}': its material has map_Kd '{}' but not every face vertex of the file has texture coordinates (vt); drawn untextured",
                    model.name, map.file
                ));
                None
            }
            Some(map) => textures
                .get(map, read_mtl, &mut sink, &mut warnings)
                .map_err(err)?
                .map(|k| (k, map)),
            None => None,
        };
        add_model(&model.mesh, &model.name, kd, tex, &mut sink).map_err(err)?;
    }
    if !clean.colors_used && clean.some_colors {
        warnings.push("only some vertices have colours; vertex colours ignored".into());
    }
    Ok(sink.into_mesh(warnings))
}

/// A material's `map_Kd`: the file and the options we apply.
#[derive(Clone, Debug, PartialEq)]
struct MapKd {
    /// The file name as written (options removed).
    file: String,
    /// `-o u v`: added to the coordinates after the scale.
    offset: DVec2,
    /// `-s u v`: multiplies the coordinates.
    scale: DVec2,
    /// `-clamp on`.
    clamp: bool,
}

impl MapKd {
    /// Our texture coordinates of OBJ coordinates `vt` (see the module doc).
    fn uv(&self, vt: DVec2) -> DVec2 {
        let t = vt * self.scale + self.offset;
        DVec2::new(t.x, 1.0 - t.y)
    }

    fn sampler(&self) -> Sampler {
        let wrap = if self.clamp {
            Wrap::ClampToEdge
        } else {
            Wrap::Repeat
        };
        Sampler {
            wrap_u: wrap,
            wrap_v: wrap,
            ..Sampler::default()
        }
    }
}

/// The textures read so far, by file name and clamping (each decoded once).
#[derive(Default)]
struct Textures {
    /// `None`: the file could not be read (warned once).
    ids: HashMap<(String, bool), Option<u32>>,
}

impl Textures {
    /// The sink's index of the texture of `map`, reading and decoding it the first time;
    /// `None` (with a warning) when the file cannot be read; an error when it is not a
    /// usable image or lies outside the OBJ's folder.
    fn get(
        &mut self,
        map: &MapKd,
        read: &MtlReader,
        sink: &mut TriangleSink,
        warnings: &mut Vec<String>,
    ) -> Result<Option<u32>, String> {
        let key = (map.file.clone(), map.clamp);
        if let Some(&k) = self.ids.get(&key) {
            return Ok(k);
        }
        let what = format!("map_Kd '{}'", map.file);
        let rel = texture_file::relative_path(&map.file).map_err(|e| format!("{what}: {e}"))?;
        let k = match read(&rel.to_string_lossy()) {
            Err(e) => {
                warnings.push(format!(
                    "{what} not loaded ({e}); its faces are drawn untextured"
                ));
                None
            }
            Ok(bytes) => {
                let t = texture_file::decode_counted(&bytes, map.sampler(), &mut sink.texels)
                    .map_err(|e| format!("{what}: {e}"))?;
                sink.textures.push(Arc::new(t));
                Some(sink.textures.len() as u32 - 1)
            }
        };
        self.ids.insert(key, k);
        Ok(k)
    }
}

/// Turns one `tobj` mesh (untriangulated) into triangles; `tex` is its texture (the sink's
/// index) and `map_Kd`, when it has one and the mesh has texture coordinates.
fn add_model(
    mesh: &tobj::Mesh,
    name: &str,
    kd: Option<DVec3>,
    tex: Option<(u32, &MapKd)>,
    sink: &mut TriangleSink,
) -> Result<(), String> {
    let vertex = |i: u32| -> Result<(DVec3, Option<DVec3>), String> {
        let i = i as usize;
        let p = mesh
            .positions
            .get(3 * i..3 * i + 3)
            .ok_or_else(|| format!("object '{name}': vertex index {i} out of range"))?;
        let c = mesh
            .vertex_color
            .get(3 * i..3 * i + 3)
            .map(|c| DVec3::new(c[0], c[1], c[2]));
        Ok((DVec3::new(p[0], p[1], p[2]), c))
    };
    let normal = |k: u32| -> Result<DVec3, String> {
        let k = k as usize;
        let n = mesh
            .normals
            .get(3 * k..3 * k + 3)
            .ok_or_else(|| format!("object '{name}': normal index {k} out of range"))?;
        Ok(DVec3::new(n[0], n[1], n[2]))
    };
    let texcoord = |k: u32, map: &MapKd| -> Result<DVec2, String> {
        let k = k as usize;
        let t = mesh
            .texcoords
            .get(2 * k..2 * k + 2)
            .ok_or_else(|| format!("object '{name}': texture coordinate index {k} out of range"))?;
        Ok(map.uv(DVec2::new(t[0], t[1])))
    };
    let default = kd.unwrap_or(DVec3::ONE);
    let mut start = 0usize;
    let arities: Vec<usize> = if mesh.face_arities.is_empty() {
        vec![3; mesh.indices.len() / 3]
    } else {
        mesh.face_arities.iter().map(|&a| a as usize).collect()
    };
    for (f, &n) in arities.iter().enumerate() {
        let ids = mesh
            .indices
            .get(start..start + n)
            .ok_or_else(|| format!("object '{name}': face {f} runs past the index list"))?;
        start += n;
        let mut pts = Vec::with_capacity(n);
        let mut cols = Vec::with_capacity(n);
        for &i in ids {
            let (p, c) = vertex(i)?;
            pts.push(p);
            cols.push(c.unwrap_or(default));
        }
        // The sanitizer passes normals on for every face vertex or for none.
        let normals: Option<Vec<DVec3>> = mesh
            .normal_indices
            .get(start - n..start)
            .map(|ns| ns.iter().map(|&k| normal(k)).collect())
            .transpose()?;
        // Likewise texture coordinates, for every face vertex or none.
        let uvs: Option<(u32, Vec<DVec2>)> =
            match (tex, mesh.texcoord_indices.get(start - n..start)) {
                (Some((k, map)), Some(ts)) => Some((
                    k,
                    ts.iter()
                        .map(|&t| texcoord(t, map))
                        .collect::<Result<_, _>>()?,
                )),
                _ => None,
            };
        for t in triangulate(&pts) {
            let given = normals.as_ref().map(|ns| t.map(|k| ns[k]));
            let tc = uvs.as_ref().map(|(texture, uv)| TexCoords {
                texture: *texture,
                uv: t.map(|k| uv[k]),
            });
            sink.push_textured(t.map(|k| pts[k]), t.map(|k| cols[k]), given, tc, &|| {
                format!("object '{name}', face {f}")
            })?;
        }
    }
    Ok(())
}

/// The checked, rewritten OBJ text and what the check learned.
struct Clean {
    text: String,
    warnings: Vec<String>,
    used_materials: BTreeSet<String>,
    /// Some vertex had a colour.
    some_colors: bool,
    /// Every vertex had one, so colours were passed on.
    colors_used: bool,
}

/// Checks OBJ text line by line and rewrites it for `tobj` (see the module doc).
fn sanitize(text: &str) -> Result<Clean, String> {
    // First pass: vertices, to know whether all of them have colours.
    let mut n_vertices = 0usize;
    let mut n_colored = 0usize;
    for (lineno, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("v") {
            let nums = numbers(words, lineno + 1)?;
            match nums.len() {
                3 => {}
                4 if nums[3] == 0.0 => {
                    return Err(format!("line {}: vertex weight w is zero", lineno + 1))
                }
                4 => {}
                6 => n_colored += 1,
                k => {
                    return Err(format!(
                    "line {}: a vertex has {k} numbers (expected x y z, x y z w or x y z r g b)",
                    lineno + 1
                ))
                }
            }
            n_vertices += 1;
        }
    }
    let colors_used = n_colored > 0 && n_colored == n_vertices;
    let normals = of_every_face(text, 2);
    let texcoords = of_every_face(text, 1);
    let mut out = String::with_capacity(text.len());
    let (mut seen, mut seen_normals, mut seen_texcoords) = (0usize, 0usize, 0usize);
    let (mut skipped_faces, mut lines_points) = (0usize, 0usize);
    let mut used_materials = BTreeSet::new();
    for (lineno, line) in text.lines().enumerate() {
        let at = lineno + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                seen += 1;
                let w: Vec<&str> = words.collect();
                let keep = if w.len() == 6 && !colors_used {
                    3
                } else {
                    w.len()
                };
                out.push_str("v ");
                out.push_str(&w[..keep].join(" "));
            }
            Some("f") => {
                let refs: Vec<&str> = words.collect();
                if refs.len() < 3 {
                    skipped_faces += 1;
                } else if refs.len() > MAX_FACE_VERTICES {
                    return Err(format!(
                        "line {at}: a face with {} vertices exceeds the limit of {MAX_FACE_VERTICES}",
                        refs.len()
                    ));
                } else {
                    out.push('f');
                    for r in refs {
                        let i = face_index(r, seen).map_err(|e| format!("line {at}: {e}"))?;
                        out.push_str(&format!(" {i}"));
                        let t = if texcoords == Attribute::Used {
                            let t = attribute_index(r, 1, "texture coordinate", seen_texcoords)
                                .map_err(|e| format!("line {at}: {e}"))?;
                            t.to_string()
                        } else {
                            String::new()
                        };
                        if normals == Attribute::Used {
                            let n = attribute_index(r, 2, "normal", seen_normals)
                                .map_err(|e| format!("line {at}: {e}"))?;
                            out.push_str(&format!("/{t}/{n}"));
                        } else if !t.is_empty() {
                            out.push_str(&format!("/{t}"));
                        }
                    }
                }
            }
            Some("vn") => {
                seen_normals += 1;
                let n = numbers(words, at)?;
                if n.len() != 3 {
                    return Err(format!(
                        "line {at}: a normal has {} numbers (expected x y z)",
                        n.len()
                    ));
                }
                if normals == Attribute::Used {
                    out.push_str(&format!("vn {} {} {}", n[0], n[1], n[2]));
                }
            }
            Some("vt") => {
                seen_texcoords += 1;
                let t = numbers(words, at)?;
                if t.is_empty() || t.len() > 3 {
                    return Err(format!(
                        "line {at}: a texture coordinate has {} numbers (expected u [v [w]])",
                        t.len()
                    ));
                }
                if texcoords == Attribute::Used {
                    // `v` defaults to 0 (the MTL/OBJ specification); `w` is not used.
                    out.push_str(&format!("vt {} {}", t[0], t.get(1).unwrap_or(&0.0)));
                }
            }
            Some("vp") => {}
            Some("l" | "p") => lines_points += 1,
            Some("usemtl") => {
                let name = line.trim_start()["usemtl".len()..].trim();
                if !name.is_empty() {
                    used_materials.insert(name.to_string());
                    out.push_str("usemtl ");
                    out.push_str(name);
                }
            }
            Some("mtllib") => {
                let name = line.trim_start()["mtllib".len()..].trim();
                if !name.is_empty() {
                    out.push_str("mtllib ");
                    out.push_str(name);
                }
            }
            Some(k @ ("o" | "g")) => {
                out.push_str(k);
                out.push(' ');
                out.push_str(line.trim_start()[1..].trim());
            }
            // Comments, smoothing groups and unknown statements carry nothing we draw.
            _ => {}
        }
        out.push('\n');
    }
    let mut warnings = Vec::new();
    if normals == Attribute::Partial {
        warnings.push(
            "only some face vertices have normals (vn); normals are computed from the faces instead"
                .into(),
        );
    }

    if skipped_faces > 0 {
        warnings.push(format!(
            "skipped {skipped_faces} face(s) with fewer than three vertices"
        ));
    }
    if lines_points > 0 {
        warnings.push(format!(
            "skipped {lines_points} line/point element(s) (only faces are drawn)"
        ));
    }
    Ok(Clean {
        text: out,
        warnings,
        used_materials,
        some_colors: n_colored > 0,
        colors_used,
    })
}

/// Whether a file's faces give normals (`v//vn`, `v/vt/vn`) or texture coordinates
/// (`v/vt`, `v/vt/vn`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Attribute {
    /// No face vertex names one.
    None,
    /// Some do and some do not: the given ones are dropped (as partial vertex colours are),
    /// since `tobj` makes up a missing index from the previous one.
    Partial,
    /// Every vertex of every face names one: they are passed on.
    Used,
}

/// Looks at the faces of `text` (those of three or more vertices, which are drawn) for the
/// attribute in `slot` of their `v/vt/vn` references (1: `vt`, 2: `vn`).
fn of_every_face(text: &str, slot: usize) -> Attribute {
    let (mut with, mut without) = (false, false);
    for line in text.lines() {
        let mut words = line.split_whitespace();
        if words.next() != Some("f") {
            continue;
        }
        let refs: Vec<&str> = words.collect();
        if refs.len() < 3 {
            continue;
        }
        for r in refs {
            match r.split('/').nth(slot) {
                Some(n) if !n.is_empty() => with = true,
                _ => without = true,
            }
        }
    }
    match (with, without) {
        (false, _) => Attribute::None,
        (true, true) => Attribute::Partial,
        (true, false) => Attribute::Used,
    }
}

/// Parses finite numbers.
fn numbers<'a>(words: impl Iterator<Item = &'a str>, line: usize) -> Result<Vec<f64>, String> {
    words
        .map(|w| match w.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(format!("line {line}: '{w}' is not a finite number")),
            Err(_) => Err(format!("line {line}: '{w}' is not a number")),
        })
        .collect()
}

/// A face vertex reference `v`, `v/vt`, `v//vn` or `v/vt/vn` → absolute 1-based position
/// index, given `seen` vertices so far (OBJ indices refer to vertices defined before).
fn face_index(r: &str, seen: usize) -> Result<usize, String> {
    let v = r.split('/').next().unwrap_or("");
    absolute_index(v, seen).map_err(|e| match e {
        None => format!("face vertex '{r}' is not an index"),
        Some(i) => {
            format!("face vertex index {i} is out of range ({seen} vertices defined so far)")
        }
    })
}

/// The absolute 1-based index of the attribute in `slot` (1: texture coordinate `vt`,
/// 2: normal `vn`; named `what`) of a face vertex `v/vt/vn`, given `seen` of them so far.
fn attribute_index(r: &str, slot: usize, what: &str, seen: usize) -> Result<usize, String> {
    let n = r.split('/').nth(slot).unwrap_or("");
    absolute_index(n, seen).map_err(|e| match e {
        None => format!("face vertex '{r}': its {what} is not an index"),
        Some(i) => format!(
            "face vertex '{r}': {what} index {i} is out of range ({seen} {what}s defined so far)"
        ),
    })
}

/// An OBJ index (1-based, or negative counting back from the last of `seen` elements) →
/// absolute 1-based index; `Err(None)` when it is not a number, `Err(Some(i))` when it is
/// out of range.
fn absolute_index(text: &str, seen: usize) -> Result<usize, Option<i64>> {
    let i: i64 = text.parse().map_err(|_| None)?;
    let abs = if i > 0 {
        i as u64
    } else if i < 0 {
        (seen as i64 + i + 1).max(0) as u64
    } else {
        0
    };
    if abs == 0 || abs > seen as u64 {
        return Err(Some(i));
    }
    Ok(abs as usize)
}

/// Keeps `newmtl NAME` and checked `Kd r g b` lines of an MTL file, and reads each
/// material's `map_Kd` (by material name).
fn sanitize_mtl(text: &str) -> Result<(String, BTreeMap<String, MapKd>), String> {
    let mut out = String::new();
    let mut maps = BTreeMap::new();
    let mut current: Option<String> = None;
    for (lineno, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        match words.next() {
            Some("newmtl") => {
                let name = line.trim_start()["newmtl".len()..].trim();
                if name.is_empty() {
                    return Err(format!("line {}: newmtl without a name", lineno + 1));
                }
                current = Some(name.to_string());
                out.push_str("newmtl ");
                out.push_str(name);
                out.push('\n');
            }
            Some("Kd") => {
                let k = numbers(words, lineno + 1)?;
                if k.len() != 3 || k.iter().any(|&x| x < 0.0) {
                    return Err(format!(
                        "line {}: Kd needs three non-negative numbers, got {k:?}",
                        lineno + 1
                    ));
                }
                out.push_str(&format!("Kd {} {} {}\n", k[0], k[1], k[2]));
            }
            Some("map_Kd") => {
                let map = map_kd(words.collect(), lineno + 1)?;
                if let Some(m) = &current {
                    maps.insert(m.clone(), map);
                }
            }
            _ => {}
        }
    }
    Ok((out, maps))
}

/// A `map_Kd` statement's words after the keyword: options, then the file name (which may
/// hold spaces). Numbers of `-o`/`-s` are those that follow (one to three; `v` defaults to
/// the `u` default: 0 for the offset, 1 for the scale).
fn map_kd(words: Vec<&str>, line: usize) -> Result<MapKd, String> {
    let mut map = MapKd {
        file: String::new(),
        offset: DVec2::ZERO,
        scale: DVec2::ONE,
        clamp: false,
    };
    let mut i = 0;
    while i < words.len() && words[i].starts_with('-') {
        let opt = words[i];
        i += 1;
        let nums: Vec<f64> = words[i..]
            .iter()
            .take(3)
            .map_while(|w| w.parse::<f64>().ok().filter(|x| x.is_finite()))
            .collect();
        match opt {
            "-o" | "-s" | "-t" => {
                if nums.is_empty() {
                    return Err(format!("line {line}: map_Kd {opt} needs numbers"));
                }
                let uv = DVec2::new(
                    nums[0],
                    nums.get(1)
                        .copied()
                        .unwrap_or(if opt == "-s" { 1.0 } else { 0.0 }),
                );
                match opt {
                    "-o" => map.offset = uv,
                    "-s" => map.scale = uv,
                    _ => {}
                }
                i += nums.len();
            }
            "-clamp" => {
                map.clamp = words.get(i) == Some(&"on");
                i += 1;
            }
            // Options with one argument, then `-mm base gain` with two.
            "-blendu" | "-blendv" | "-bm" | "-boost" | "-cc" | "-imfchan" | "-texres" => i += 1,
            "-mm" => i += 2,
            _ => return Err(format!("line {line}: map_Kd option '{opt}' is not known")),
        }
    }
    let file = words.get(i..).unwrap_or_default().join(" ");
    if file.is_empty() {
        return Err(format!("line {line}: map_Kd without a file name"));
    }
    map.file = file;
    Ok(map)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_mtl(_: &str) -> Result<Vec<u8>, String> {
        Err("not found".into())
    }

    fn parse_str(text: &str) -> Result<Mesh, LoadError> {
        parse(text.as_bytes(), Path::new("t.obj"), &no_mtl)
    }

    #[test]
    fn relative_and_slash_indices_resolve() {
        let m =
            parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\nf -3/1/1 -2//1 3/1\n").unwrap();
        assert_eq!(m.triangles.len(), 1);
        assert_eq!(m.triangles[0].v[1], DVec3::X);
        // The last vertex names no normal, so none are used (and that is said).
        assert_eq!(m.normals, [None]);
        assert_eq!(m.warnings.len(), 1, "{:?}", m.warnings);
        assert!(m.warnings[0].contains("only some face vertices have normals"));
    }

    #[test]
    fn normals_pass_through_when_every_face_vertex_names_one() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 2\nvn 0 1 1\n\
                    f 1//1 2//-1 3//1\nf 2//2 4//2 3//1\n";
        let m = parse_str(text).unwrap();
        assert!(m.warnings.is_empty(), "{:?}", m.warnings);
        let (z, yz) = (DVec3::Z, DVec3::new(0.0, 1.0, 1.0).normalize());
        assert_eq!(m.normals, [Some([z, yz, z]), Some([yz, yz, z])]);
        let bad = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n");
        assert_eq!(
            bad.unwrap_err().to_string(),
            "t.obj: line 5: face vertex '2//2': normal index 2 is out of range (1 normals defined so far)"
        );
    }

    #[test]
    fn index_zero_and_forward_references_are_errors_with_lines() {
        let e = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.obj: line 4: face vertex index 0 is out of range (3 vertices defined so far)"
        );
        let e = parse_str("v 0 0 0\nf 1 2 3\nv 1 0 0\nv 0 1 0\n").unwrap_err();
        assert!(e.message.starts_with("line 2: face vertex index 2"), "{e}");
        let e = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -99999999999999999999\n").unwrap_err();
        assert!(e.message.contains("not an index"), "{e}");
        // The tobj overflow path: texture index 0 with texture coordinates present (now
        // checked like a normal index, so an error with its line rather than tobj's panic).
        let e = parse_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/0 2/0 3/0\n").unwrap_err();
        assert_eq!(
            e.message,
            "line 5: face vertex '1/0': texture coordinate index 0 is out of range (1 texture coordinates defined so far)"
        );
    }

    #[test]
    fn non_finite_and_malformed_numbers_are_errors() {
        for (text, want) in [
            ("v nan 0 0\n", "line 1: 'nan' is not a finite number"),
            (
                "v 0 0 0\nv inf 0 0\n",
                "line 2: 'inf' is not a finite number",
            ),
            ("v 1e999 0 0\n", "line 1: '1e999' is not a finite number"),
            ("v 0 zero 0\n", "line 1: 'zero' is not a number"),
            ("v 0 0\n", "line 1: a vertex has 2 numbers"),
            ("v 0 0 0 0\n", "line 1: vertex weight w is zero"),
        ] {
            let e = parse_str(text).unwrap_err().to_string();
            assert!(e.starts_with(&format!("t.obj: {want}")), "{e}");
        }
    }

    #[test]
    fn latin1_material_names_load_with_one_warning_naming_the_line() {
        // One Latin-1 byte in the names (as an old Windows exporter writes "Café") once
        // refused the whole file; now the names decode the same way in OBJ and MTL, so the
        // face still gets its material's colour.
        let mtl = |_: &str| Ok(b"newmtl Caf\xe9\nKd 1 0 0\n".to_vec());
        let m = parse(
            b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Caf\xe9\nf 1 2 3\n",
            Path::new("t.obj"),
            &mtl,
        )
        .unwrap();
        assert_eq!(m.triangles.len(), 1);
        assert_eq!(m.triangles[0].colors[0], DVec3::X, "the material's Kd");
        assert_eq!(
            m.warnings,
            [
                "line 5: not UTF-8 (byte 0xE9); decoded lossily (bad bytes shown as U+FFFD)",
                "material library 'm.mtl': line 1: not UTF-8 (byte 0xE9); decoded lossily (bad bytes shown as U+FFFD)"
            ]
        );
    }

    #[test]
    fn utf16_obj_is_read() {
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let bytes: Vec<u8> = [0xFF, 0xFE]
            .into_iter()
            .chain(text.encode_utf16().flat_map(u16::to_le_bytes))
            .collect();
        let m = parse(&bytes, Path::new("t.obj"), &no_mtl).unwrap();
        assert_eq!(m.triangles.len(), 1);
        assert_eq!(m.warnings, ["read as UTF-16 (little endian)"]);
    }

    #[test]
    fn mtl_kd_with_two_numbers_is_an_error_not_a_panic() {
        // tobj's MTL parser unwraps a three-element conversion; we check first.
        let mtl = |_: &str| Ok(b"newmtl red\nKd 1 0\n".to_vec());
        let m = parse(
            b"mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n",
            Path::new("t.obj"),
            &mtl,
        )
        .unwrap();
        assert!(
            m.warnings.iter().any(|w| w.contains("Kd needs three")),
            "{:?}",
            m.warnings
        );
        assert_eq!(m.triangles[0].colors[0], DVec3::ONE);
    }

    #[test]
    fn partial_vertex_colours_are_ignored_with_a_warning() {
        let m = parse_str("v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0 0 0 1\nf 1 2 3\n").unwrap();
        assert_eq!(m.triangles[0].colors, [DVec3::ONE; 3]);
        assert!(
            m.warnings[0].contains("only some vertices"),
            "{:?}",
            m.warnings
        );
    }

    #[test]
    fn degenerate_faces_are_skipped_and_counted() {
        let m = parse_str("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\nf 1 2\n").unwrap();
        assert_eq!(m.triangles.len(), 1);
        assert!(
            m.warnings.iter().any(|w| w.contains("1 degenerate")),
            "{:?}",
            m.warnings
        );
        assert!(
            m.warnings.iter().any(|w| w.contains("fewer than three")),
            "{:?}",
            m.warnings
        );
    }
}
