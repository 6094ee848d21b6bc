//! # linesample-mesh
//!
//! Mesh files in, [`linesample::Scene`]s out: Wavefront OBJ with MTL materials ([`obj`]),
//! glTF 2.0 as `.gltf` (external or embedded buffers) and `.glb` ([`gltf_file`]), PLY
//! ([`ply`]) and STL ([`stl`]), ASCII or binary, JSON scenes whose `meshes` name such files
//! ([`load`]), and the camera helpers a front end needs for them ([`view`]: framing,
//! headlight shading; [`view_preset`]: the named views and each format's up axis).
//!
//! A mesh file with no triangles to draw is an error that says what was skipped (points,
//! lines, degenerate triangles, other PLY elements), not an empty image.
//!
//! The core crate reads no files (it must build for wasm32 with lean dependencies), so
//! everything that touches the file system or a file format lives here.
//!
//! ## Hostile input
//!
//! Every input is untrusted. Design decisions, each tested in `tests/robust.rs`:
//! - Files are read with a size limit ([`MAX_FILE_BYTES`]) checked against the file's
//!   metadata before reading; a glTF buffer's claimed `byteLength` is checked against the
//!   bytes that really exist (file size, data-URI length, GLB chunk) *before* anything is
//!   allocated, so a 10 GB claim in a 1 kB file is an error, not an allocation.
//! - Accessors are read with explicit bounds checks (never the `gltf` crate's reader), so a
//!   bad offset, stride or count is an error naming the accessor.
//! - The glTF node graph is walked with an explicit stack and a visited set: a cycle or a
//!   node with two parents is an error, and depth is bounded by the node count.
//! - OBJ text is checked line by line before `tobj` sees it (UTF-8, finite numbers, face
//!   indices in range), which gives errors with line numbers and keeps inputs away from
//!   `tobj` code paths that overflow on some indices.
//! - Non-finite coordinates are errors; degenerate (zero-area) triangles, common in real
//!   meshes, are skipped and counted in a warning.
//! - The triangle total is capped at [`linesample::scene::MAX_TRIANGLES`].
//! - Texture images ([`texture_file`]) are sized from their headers before decoding, each
//!   within the core's texture limits and a model's together within
//!   [`texture_file::MAX_MODEL_TEXELS`]; an image or buffer file named by a model must lie
//!   inside its folder ([`texture_file::relative_path`]).
//!
//! Errors are [`LoadError`]s: the file and what is wrong with it, one line.

pub mod companions;
#[doc(hidden)]
pub mod fuzz_support;
pub mod gltf_file;
pub mod gltf_precheck;
pub mod normals;
pub mod obj;
pub mod ply;
pub mod source;
pub mod stl;
pub mod texture_file;
pub mod tolerant;
pub mod triangulate;
pub mod view;
pub mod view_preset;

pub use companions::Companions;
use glam::{DMat4, DVec3};
use linesample::camera::CameraDesc;
use linesample::scene::{TexCoords, Triangle, MAX_TRIANGLES};
use linesample::texture::Texture;
use linesample::{Scene, SceneDesc};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Largest file (scene, mesh, MTL, glTF buffer) read, in bytes: 2 GiB.
pub const MAX_FILE_BYTES: u64 = 2 << 30;

/// Default image size for a mesh file rendered directly (no JSON scene around it).
pub const DEFAULT_SIZE: u32 = 512;

/// A file that could not be loaded: which file, and what is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct LoadError {
    /// The file, as given (or as resolved against the scene file).
    pub path: String,
    /// What is wrong, with a line, field or glTF object where one applies.
    pub message: String,
}

impl LoadError {
    /// An error about `path`.
    pub fn new(path: &Path, message: impl Into<String>) -> Self {
        LoadError {
            path: path.display().to_string(),
            message: message.into(),
        }
    }
}

/// Triangles read from one mesh file, in world space of that file (before any transform from
/// a JSON scene).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// The triangles, in file order, validated (finite, non-degenerate, colours ≥ 0;
    /// texture coordinates finite, each [`TexCoords::texture`] indexing [`Mesh::textures`]).
    pub triangles: Vec<Triangle>,
    /// Unit vertex normals from the file, one entry per triangle (`None`: the file gives
    /// none for it; shading computes them, [`normals`]).
    pub normals: Vec<Option<[DVec3; 3]>>,
    /// The decoded textures the triangles index (glTF base colour textures, OBJ `map_Kd`).
    pub textures: Vec<Arc<Texture>>,
    /// The file's camera, if it has one (glTF only).
    pub camera: Option<CameraDesc>,
    /// The file's camera aspect ratio (width / height), if it states one.
    pub aspect: Option<f64>,
    /// Things the loader skipped or assumed (a missing MTL file, degenerate triangles, …).
    pub warnings: Vec<String>,
}

/// Collects triangles with the shared checks: finite, non-degenerate (skipped and counted),
/// colours finite and non-negative, total within [`MAX_TRIANGLES`].
#[derive(Debug, Default)]
pub(crate) struct TriangleSink {
    pub(crate) triangles: Vec<Triangle>,
    /// One entry per triangle: its vertex normals from the file, unit length.
    pub(crate) normals: Vec<Option<[DVec3; 3]>>,
    /// The textures the triangles' [`TexCoords::texture`] index.
    pub(crate) textures: Vec<Arc<Texture>>,
    /// Their level-0 texels, against [`texture_file::MAX_MODEL_TEXELS`].
    pub(crate) texels: u64,
    pub(crate) degenerate: usize,
}

impl TriangleSink {
    /// Adds a triangle with no normals from the file; `what` names it for errors (e.g.
    /// `face at line 12`). For readers of formats without normals (STL).
    pub(crate) fn push(
        &mut self,
        v: [DVec3; 3],
        colors: [DVec3; 3],
        what: &dyn Fn() -> String,
    ) -> Result<(), String> {
        self.push_smooth(v, colors, None, what)
    }

    /// [`TriangleSink::push`] with the file's vertex normals, if it gives them. A normal
    /// that is not finite is an error; one of zero length drops the triangle's normals
    /// (they are computed instead), since exporters write zeros for "none".
    pub(crate) fn push_smooth(
        &mut self,
        v: [DVec3; 3],
        colors: [DVec3; 3],
        normals: Option<[DVec3; 3]>,
        what: &dyn Fn() -> String,
    ) -> Result<(), String> {
        self.push_textured(v, colors, normals, None, what)
    }

    /// [`TriangleSink::push_smooth`] with texture coordinates into [`TriangleSink::textures`]
    /// (the reader adds the texture first); coordinates that are not finite are an error.
    pub(crate) fn push_textured(
        &mut self,
        v: [DVec3; 3],
        colors: [DVec3; 3],
        normals: Option<[DVec3; 3]>,
        tex: Option<TexCoords>,
        what: &dyn Fn() -> String,
    ) -> Result<(), String> {
        if let Some(t) = &tex {
            if !t.uv.iter().all(|p| p.is_finite()) {
                return Err(format!(
                    "{}: a texture coordinate is not finite: {:?}",
                    what(),
                    t.uv
                ));
            }
            debug_assert!((t.texture as usize) < self.textures.len());
        }
        if let Some(n) = normals {
            if n.iter().any(|n| !n.is_finite()) {
                return Err(format!("{}: a normal is not finite: {n:?}", what()));
            }
        }
        let normals = normals.and_then(|n| {
            let [a, b, c] = n.map(DVec3::try_normalize);
            Some([a?, b?, c?])
        });
        if v.iter().any(|p| !p.is_finite()) {
            return Err(format!("{}: a vertex is not finite: {v:?}", what()));
        }
        if colors
            .iter()
            .any(|c| !c.is_finite() || c.min_element() < 0.0)
        {
            return Err(format!(
                "{}: a colour is not finite or is negative: {colors:?}",
                what()
            ));
        }
        if Triangle::is_degenerate(&v) {
            self.degenerate += 1;
            return Ok(());
        }
        if self.triangles.len() >= MAX_TRIANGLES {
            return Err(format!(
                "more than {MAX_TRIANGLES} triangles (the renderer's limit)"
            ));
        }
        self.triangles.push(Triangle {
            v,
            colors,
            tex,
            v_end: None,
        });
        self.normals.push(normals);
        Ok(())
    }

    /// The mesh the triangles make, with the reader's `warnings` followed by the count of
    /// skipped degenerate triangles; no camera (a reader that finds one sets it after).
    /// Every reader ends with this.
    pub(crate) fn into_mesh(self, mut warnings: Vec<String>) -> Mesh {
        if self.degenerate > 0 {
            warnings.push(format!(
                "skipped {} degenerate (zero-area) triangle{}",
                self.degenerate,
                if self.degenerate == 1 { "" } else { "s" }
            ));
        }
        Mesh {
            triangles: self.triangles,
            normals: self.normals,
            textures: self.textures,
            camera: None,
            aspect: None,
            warnings,
        }
    }
}

/// Reads a whole file, refusing one larger than [`MAX_FILE_BYTES`]: by its size before
/// reading, and by what it yields while reading (a device or a pipe has no size: reading
/// `/dev/zero` whole held 20 GB after 20 s). Devices are refused outright.
pub(crate) fn read_limited(path: &Path) -> Result<Vec<u8>, LoadError> {
    use std::io::Read;
    let cannot = |e: std::io::Error| LoadError::new(path, format!("cannot read: {e}"));
    let meta = std::fs::metadata(path).map_err(cannot)?;
    if meta.is_dir() {
        return Err(LoadError::new(path, "is a directory, not a file"));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_char_device() || t.is_block_device() {
            return Err(LoadError::new(path, "is a device, not a file"));
        }
    }
    let too_large = |n: u64| {
        LoadError::new(
            path,
            format!("{n} bytes exceeds the limit of {MAX_FILE_BYTES} bytes"),
        )
    };
    if meta.len() > MAX_FILE_BYTES {
        return Err(too_large(meta.len()));
    }
    let file = std::fs::File::open(path).map_err(cannot)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(LoadError::new(
            path,
            format!("more than the limit of {MAX_FILE_BYTES} bytes"),
        ));
    }
    Ok(bytes)
}

/// UTF-8 text, or an error naming the line of the first bad byte.
pub(crate) fn utf8(bytes: &[u8]) -> Result<&str, String> {
    std::str::from_utf8(bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        format!("line {line}: not UTF-8 text (invalid byte at offset {at})")
    })
}

/// The kinds of file [`load`] accepts, by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// A JSON scene (`.json`, or any extension not listed below).
    Scene,
    /// Wavefront OBJ (`.obj`).
    Obj,
    /// glTF 2.0 JSON (`.gltf`).
    Gltf,
    /// Binary glTF 2.0 (`.glb`).
    Glb,
    /// PLY, ASCII or binary (`.ply`).
    Ply,
    /// STL, ASCII or binary (`.stl`).
    Stl,
}

impl FileKind {
    /// The kind of `path`, from its extension (case-insensitive).
    pub fn of(path: &Path) -> FileKind {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("obj") => FileKind::Obj,
            Some("gltf") => FileKind::Gltf,
            Some("glb") => FileKind::Glb,
            Some("ply") => FileKind::Ply,
            Some("stl") => FileKind::Stl,
            _ => FileKind::Scene,
        }
    }
}

/// The mesh file extensions, for messages.
pub const MESH_EXTENSIONS: &str = ".obj, .gltf, .glb, .ply or .stl";

/// Loads one mesh file (see [`MESH_EXTENSIONS`]); one with nothing to draw is an error
/// ([`something_to_draw`]).
pub fn load_mesh(path: &Path) -> Result<Mesh, LoadError> {
    let mesh = match FileKind::of(path) {
        FileKind::Obj => obj::load(path),
        FileKind::Gltf | FileKind::Glb => gltf_file::load(path),
        FileKind::Ply => ply::load(path),
        FileKind::Stl => stl::load(path),
        FileKind::Scene => Err(LoadError::new(
            path,
            format!("not a mesh file (expected {MESH_EXTENSIONS})"),
        )),
    }?;
    something_to_draw(path, mesh)
}

/// `mesh` if it has a triangle; otherwise an error saying what its loader skipped (its
/// warnings), so a file of points or lines does not render as an empty image unexplained.
pub fn something_to_draw(path: &Path, mesh: Mesh) -> Result<Mesh, LoadError> {
    if !mesh.triangles.is_empty() {
        return Ok(mesh);
    }
    let why = if mesh.warnings.is_empty() {
        "the file has no faces".to_string()
    } else {
        mesh.warnings.join("; ")
    };
    Err(LoadError::new(path, format!("nothing to draw: {why}")))
}

/// A scene read from a file, before validation: the description (camera, size, the file's
/// own triangles) and the triangles of its meshes, so a front end can still change the
/// camera or the image size (and frame the bounds) before [`Loaded::into_scene`].
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    /// The file that was loaded.
    pub path: PathBuf,
    /// What kind of file it was.
    pub kind: FileKind,
    /// The scene description. For a mesh file: [`DEFAULT_SIZE`] square (or the glTF
    /// camera's aspect ratio), black background, the file's camera or none, no triangles.
    pub desc: SceneDesc,
    /// World-space triangles of the meshes (transforms and colour overrides applied).
    pub mesh_triangles: Vec<Triangle>,
    /// Their world-space unit vertex normals from the files, one entry per mesh triangle
    /// (`None` where a file gives none).
    pub mesh_normals: Vec<Option<[DVec3; 3]>>,
    /// The textures the mesh triangles index, those of every mesh in mesh order (each
    /// mesh's [`TexCoords::texture`] indices offset by the textures of the meshes before).
    pub mesh_textures: Vec<Arc<Texture>>,
    /// Warnings from the loaders, each naming its file.
    pub warnings: Vec<String>,
}

impl Loaded {
    /// All world-space vertices (file triangles and mesh triangles), for framing. File
    /// triangles are included only when the scene has a camera (otherwise they are pixels).
    pub fn world_points(&self) -> Vec<DVec3> {
        let mut pts: Vec<DVec3> = self.mesh_triangles.iter().flat_map(|t| t.v).collect();
        if self.desc.camera.is_some()
            || !self.desc.meshes.is_empty()
            || self.kind != FileKind::Scene
        {
            pts.extend(
                self.desc
                    .triangles
                    .iter()
                    .flat_map(|t| t.v.map(DVec3::from_array)),
            );
        }
        pts
    }

    /// Validates into a scene (with the meshes' textures).
    pub fn into_scene(self) -> Result<Scene, LoadError> {
        let path = self.path;
        self.desc
            .validate_with_textures(self.mesh_triangles, self.mesh_textures)
            .map_err(|e| LoadError::new(&path, e.to_string()))
    }
}

/// Loads a JSON scene (resolving its `meshes` against the scene file's folder) or a mesh
/// file, without validating it yet.
pub fn load(path: &Path) -> Result<Loaded, LoadError> {
    let kind = FileKind::of(path);
    if kind != FileKind::Scene {
        return Ok(mesh_loaded(path, kind, load_mesh(path)?));
    }
    let bytes = read_limited(path)?;
    scene_loaded(path, &bytes, |desc| place_meshes(desc, path))
}

/// [`load`] for a file handed over as bytes rather than read from disk (a file dropped on a
/// web page): `name` names it in errors and warnings, `kind` says what it is. Nothing else
/// is read: an OBJ's material library is a warning (the faces get the default white), as a
/// missing one is for [`load`]; a glTF file's external buffer, and the `meshes` of a JSON
/// scene, are errors. Embedded data (`data:` URIs, GLB chunks) is read as usual.
/// [`load_bytes_with`] takes the other files too.
pub fn load_bytes(name: &str, kind: FileKind, bytes: &[u8]) -> Result<Loaded, LoadError> {
    load_bytes_with(name, kind, bytes, Companions::NONE)
}

/// [`load_bytes`] with the files handed over beside it (several files dropped at once): the
/// material libraries and textures an OBJ names, the buffers and images of a `.gltf` file,
/// the meshes of a JSON scene and their own files are read from `companions` (see
/// [`companions`] for how a reference finds its file), each within [`MAX_FILE_BYTES`]. A
/// reference to a file that is not among them is what it is for a file missing from a
/// folder: a warning for an OBJ's material library or texture, else an error naming it.
pub fn load_bytes_with(
    name: &str,
    kind: FileKind,
    bytes: &[u8],
    companions: Companions<'_>,
) -> Result<Loaded, LoadError> {
    let path = Path::new(name);
    check_bytes_size(path, bytes)?;
    // A file's references are relative to its own folder (`name` may hold one).
    let folder_of = |p: &Path| {
        p.parent()
            .map_or(String::new(), |f| f.to_string_lossy().into())
    };
    let folder = folder_of(path);
    let beside = companions.in_folder(&folder);
    if kind != FileKind::Scene {
        let mesh = mesh_from_bytes(path, kind, bytes, beside)?;
        return Ok(mesh_loaded(path, kind, something_to_draw(path, mesh)?));
    }
    scene_loaded(path, bytes, |desc| {
        place_meshes_by(desc, path, |i, mesh_path| {
            let reference = &desc.meshes[i].path;
            let found = if companions.is_empty() {
                Err(BYTES_HAVE_NO_FOLDER.to_string())
            } else {
                beside.find(reference)
            };
            let mesh_bytes = found.map_err(|e| {
                LoadError::new(
                    path,
                    format!("meshes[{i}].path: cannot read '{reference}': {e}"),
                )
            })?;
            check_bytes_size(mesh_path, mesh_bytes)?;
            let mesh_folder = folder_of(mesh_path);
            let kind = FileKind::of(mesh_path);
            let mesh = mesh_from_bytes(
                mesh_path,
                kind,
                mesh_bytes,
                companions.in_folder(&mesh_folder),
            )?;
            something_to_draw(mesh_path, mesh)
        })
    })
}

/// A file handed over as bytes is within [`MAX_FILE_BYTES`], as one read from disk.
fn check_bytes_size(path: &Path, bytes: &[u8]) -> Result<(), LoadError> {
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(LoadError::new(
            path,
            format!(
                "{} bytes exceeds the limit of {MAX_FILE_BYTES} bytes",
                bytes.len()
            ),
        ));
    }
    Ok(())
}

/// A mesh file's bytes parsed (not yet checked for something to draw), the files it names
/// read from `companions`.
fn mesh_from_bytes(
    path: &Path,
    kind: FileKind,
    bytes: &[u8],
    companions: Companions<'_>,
) -> Result<Mesh, LoadError> {
    let read = |reference: &str| -> Result<Vec<u8>, String> {
        if companions.is_empty() {
            return Err(BYTES_HAVE_NO_FOLDER.to_string());
        }
        let found = companions.find(reference)?;
        if found.len() as u64 > MAX_FILE_BYTES {
            return Err(format!(
                "{} bytes exceeds the limit of {MAX_FILE_BYTES} bytes",
                found.len()
            ));
        }
        Ok(found.to_vec())
    };
    match kind {
        FileKind::Obj => obj::parse(bytes, path, &read),
        FileKind::Gltf | FileKind::Glb => {
            // A buffer shorter than its `byteLength` is refused by the reader itself
            // (`gltf_file::resolve_buffers`); a file is read whole here, within the limit.
            let buffer = |uri: &str, _claimed: u64| -> Result<Vec<u8>, String> {
                read(uri).map_err(|e| format!("cannot read '{uri}': {e}"))
            };
            let image = |rel: &Path| -> Result<Vec<u8>, String> {
                let rel = rel.to_string_lossy();
                read(&rel).map_err(|e| format!("cannot read '{rel}': {e}"))
            };
            gltf_file::parse_with_images(bytes, path, &buffer, &image)
        }
        FileKind::Ply => ply::parse(bytes, path),
        FileKind::Stl => stl::parse(bytes, path),
        FileKind::Scene => Err(LoadError::new(
            path,
            format!("is not a mesh file (expected {MESH_EXTENSIONS})"),
        )),
    }
}

/// Why [`load_bytes`] reads no file that another one names.
const BYTES_HAVE_NO_FOLDER: &str = "a file given as bytes has no folder to read other files from";

/// A mesh file as a [`Loaded`] scene: [`DEFAULT_SIZE`] wide (the glTF camera's aspect ratio,
/// else square), black, the file's camera or none, its warnings prefixed with its name.
fn mesh_loaded(path: &Path, kind: FileKind, mesh: Mesh) -> Loaded {
    let (width, height) = match mesh.aspect {
        Some(a) if a.is_finite() && a > 0.0 => {
            let h = (DEFAULT_SIZE as f64 / a)
                .round()
                .clamp(1.0, 8.0 * DEFAULT_SIZE as f64);
            (DEFAULT_SIZE, h as u32)
        }
        _ => (DEFAULT_SIZE, DEFAULT_SIZE),
    };
    let desc = SceneDesc {
        width,
        height,
        background: [0.0; 3],
        camera: mesh.camera.clone(),
        cull_backfaces: false,
        triangles: Vec::new(),
        meshes: Vec::new(),
    };
    let warnings = mesh
        .warnings
        .iter()
        .map(|w| format!("{}: {w}", path.display()))
        .collect();
    Loaded {
        path: path.to_path_buf(),
        kind,
        desc,
        mesh_triangles: mesh.triangles,
        mesh_normals: mesh.normals,
        mesh_textures: mesh.textures,
        warnings,
    }
}

/// A JSON scene's bytes as a [`Loaded`] scene, its `meshes` loaded by `resolve`.
fn scene_loaded(
    path: &Path,
    bytes: &[u8],
    resolve: impl FnOnce(&SceneDesc) -> Result<Placed, LoadError>,
) -> Result<Loaded, LoadError> {
    let text = utf8(bytes).map_err(|e| LoadError::new(path, e))?;
    let desc = SceneDesc::from_json(text).map_err(|e| LoadError::new(path, e.to_string()))?;
    let placed = resolve(&desc)?;
    Ok(Loaded {
        path: path.to_path_buf(),
        kind: FileKind::Scene,
        desc,
        mesh_triangles: placed.triangles,
        mesh_normals: placed.normals,
        mesh_textures: placed.textures,
        warnings: placed.warnings,
    })
}

/// The meshes of a scene, placed in world space.
#[derive(Debug, Default)]
struct Placed {
    triangles: Vec<Triangle>,
    /// One entry per triangle, as [`Mesh::normals`], transformed with the triangles.
    normals: Vec<Option<[DVec3; 3]>>,
    /// The textures of all the meshes, indexed by the triangles' [`TexCoords::texture`].
    textures: Vec<Arc<Texture>>,
    /// Their level-0 texels.
    texels: u64,
    warnings: Vec<String>,
}

/// The meshes of a scene description, placed in world space: see [`resolve_meshes_textured`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlacedMeshes {
    /// World-space triangles, in mesh order.
    pub triangles: Vec<Triangle>,
    /// The textures the triangles index.
    pub textures: Vec<Arc<Texture>>,
    /// The loaders' warnings, each naming its file.
    pub warnings: Vec<String>,
}

/// [`resolve_meshes`] with the meshes' textures.
pub fn resolve_meshes_textured(desc: &SceneDesc, path: &Path) -> Result<PlacedMeshes, LoadError> {
    let placed = place_meshes(desc, path)?;
    Ok(PlacedMeshes {
        triangles: placed.triangles,
        textures: placed.textures,
        warnings: placed.warnings,
    })
}

/// Loads the `meshes` of a scene description written in the file `path` (mesh paths are
/// relative to its folder): their triangles, transformed and coloured, in mesh order, and the
/// loaders' warnings. Used for scene files and for the scenes embedded in animation files.
pub fn resolve_meshes(
    desc: &SceneDesc,
    path: &Path,
) -> Result<(Vec<Triangle>, Vec<String>), LoadError> {
    let placed = place_meshes(desc, path)?;
    Ok((placed.triangles, placed.warnings))
}

/// [`resolve_meshes`], keeping the files' vertex normals.
fn place_meshes(desc: &SceneDesc, path: &Path) -> Result<Placed, LoadError> {
    place_meshes_by(desc, path, |_, mesh_path| load_mesh(mesh_path))
}

/// [`place_meshes`] with each mesh loaded by `load_mesh(i, path)`: `i` its index in
/// `desc.meshes`, `path` its path beside the scene's (`path`'s folder joined to its own),
/// which names it in messages.
fn place_meshes_by(
    desc: &SceneDesc,
    path: &Path,
    mut load_mesh: impl FnMut(usize, &Path) -> Result<Mesh, LoadError>,
) -> Result<Placed, LoadError> {
    let base = path.parent().unwrap_or(Path::new(""));
    let mut placed = Placed::default();
    for (i, m) in desc.meshes.iter().enumerate() {
        let matrix = m
            .matrix(i)
            .map_err(|e| LoadError::new(path, e.to_string()))?;
        let color = m
            .color_override(i)
            .map_err(|e| LoadError::new(path, e.to_string()))?;
        let mesh_path = base.join(&m.path);
        if FileKind::of(&mesh_path) == FileKind::Scene {
            return Err(LoadError::new(
                path,
                format!(
                    "meshes[{i}].path: '{}' is not a mesh file (expected {MESH_EXTENSIONS})",
                    m.path
                ),
            ));
        }
        let mesh = load_mesh(i, &mesh_path)?;
        placed.warnings.extend(
            mesh.warnings
                .iter()
                .map(|w| format!("{}: {w}", mesh_path.display())),
        );
        // Each mesh's textures are within the budget (checked before decoding); so are
        // the scene's together, so that many meshes cannot add up to more.
        placed.texels += mesh
            .textures
            .iter()
            .map(|t| u64::from(t.size().0) * u64::from(t.size().1))
            .sum::<u64>();
        if placed.texels > texture_file::MAX_MODEL_TEXELS {
            return Err(LoadError::new(
                path,
                format!(
                    "meshes[{i}]: the meshes' textures hold more than {} texels in all",
                    texture_file::MAX_MODEL_TEXELS
                ),
            ));
        }
        if mesh.triangles.len() > MAX_TRIANGLES - placed.triangles.len().min(MAX_TRIANGLES) {
            return Err(LoadError::new(
                path,
                format!("the meshes hold more than {MAX_TRIANGLES} triangles"),
            ));
        }
        place(&mut placed, mesh, matrix, color);
    }
    Ok(placed)
}

/// Appends the triangles of `mesh` transformed by `m` (a mirroring transform reverses the
/// winding back, so front faces stay front faces) with an optional colour override; normals
/// go through the inverse transpose of `m`'s linear part (which keeps them perpendicular to
/// the transformed surface) and are normalized again. The mesh's textures are appended to
/// `out`'s, so its triangles' texture indices are offset by the textures already there; a
/// colour override replaces the vertex colours and keeps the texture (it multiplies it).
fn place(out: &mut Placed, mesh: Mesh, m: DMat4, color: Option<DVec3>) {
    let mirror = m.determinant() < 0.0;
    let first_texture = out.textures.len() as u32;
    out.textures.extend(mesh.textures);
    let normal_matrix = glam::DMat3::from_mat4(m).inverse().transpose();
    let normals = mesh.normals.into_iter().chain(std::iter::repeat(None));
    for (t, n) in mesh.triangles.into_iter().zip(normals) {
        let mut v = t.v.map(|p| m.transform_point3(p));
        let mut colors = color.map_or(t.colors, |c| [c; 3]);
        let mut n = n.and_then(|n| {
            let [a, b, c] = n.map(|n| (normal_matrix * n).try_normalize());
            Some([a?, b?, c?])
        });
        let mut tex = t.tex.map(|tc| TexCoords {
            texture: tc.texture + first_texture,
            uv: tc.uv,
        });
        if mirror {
            v.swap(1, 2);
            colors.swap(1, 2);
            if let Some(n) = &mut n {
                n.swap(1, 2);
            }
            if let Some(tc) = &mut tex {
                tc.uv.swap(1, 2);
            }
        }
        // A valid transform keeps a valid triangle valid unless it is extreme; re-check.
        if v.iter().all(|p| p.is_finite()) && !Triangle::is_degenerate(&v) {
            out.triangles.push(Triangle {
                v,
                colors,
                tex,
                v_end: None,
            });
            out.normals.push(n);
        }
    }
}

/// Loads and validates a scene or mesh file with no options: [`source::load`]'s rules (a
/// mesh file, or a JSON scene with meshes, that has no camera gets the three-quarter view
/// with its format's up axis, framed to its bounds).
pub fn load_scene(path: &Path) -> Result<Scene, LoadError> {
    let spec = path.to_string_lossy();
    source::load(&spec, &source::LoadOptions::default())
        .map(|l| l.scene)
        .map_err(|e| match e {
            source::SourceError::File(e) => e,
            e => LoadError::new(path, e.to_string()),
        })
}
