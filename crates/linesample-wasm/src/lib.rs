//! # linesample-wasm
//!
//! The renderer for the browser. [`render`] takes a scene (a built-in's name, a scene-format
//! JSON text, or the bytes of an OBJ, glTF or GLB file) and the options of the CLI's
//! `render` command as JSON, and returns the image both as 8-bit sRGB RGBA (encoded exactly
//! as the CLI's PNG: [`linesample::Image::to_srgb8`]) and as linear RGB floats.
//!
//! It holds no rendering, loading or encoding logic of its own: scenes load through
//! [`linesample_mesh::source`] (the one loader every front end calls), images render through
//! [`linesample::render()`]. The `#[wasm_bindgen]` exports are thin wrappers in `bindings`;
//! `web/linesample.js` wraps them in turn into the JS API (`render(scene, options)`).
//!
//! Everything here builds and is tested on the host too; only the `.wasm` is built for
//! `wasm32-unknown-unknown` (`scripts/build-web.sh`).

use linesample::builtin;
use linesample::filter::FilterKind;
use linesample::method::{Method, METHODS};
use linesample::render::memory_estimate;
use linesample::{FilterSpec, RenderOptions, Scene};
use linesample_mesh::source::{self, BuiltinShape, LoadOptions, Shade};
use linesample_mesh::view::{CameraRequest, Kind, Sphere};
use linesample_mesh::view_preset::UpAxis;
use linesample_mesh::{Companions, FileKind};
use serde::Deserialize;

mod bindings;

/// The largest render accepted, by [`memory_estimate`]: a wasm32 module has at most 4 GiB of
/// memory, and running out aborts the module (a trap, not an error), so a render whose
/// estimate is over half of that is refused up front with the estimate.
pub const MAX_MEMORY: u64 = 2 << 30;

/// A scene as the page hands it over.
#[derive(Clone, Copy, Debug)]
pub enum Input<'a> {
    /// A built-in scene, by name (`starburst`, without `builtin:`).
    Builtin(&'a str),
    /// A file's bytes: a scene-format JSON text ([`FileKind::Scene`]) or a mesh file.
    File {
        /// What the bytes are.
        kind: FileKind,
        /// The bytes.
        bytes: &'a [u8],
        /// The files handed over beside it (several dropped at once), which its references
        /// (an OBJ's MTL and textures, a glTF's buffers and images, a scene's meshes) are
        /// looked up among ([`linesample_mesh::companions`]).
        companions: Companions<'a>,
    },
}

impl<'a> Input<'a> {
    /// The input named by the JS API's `kind`: `builtin` (the bytes are the name, UTF-8),
    /// `json`, `obj`, `gltf`, `glb`, `ply` or `stl`, with the files handed over beside it.
    pub fn from_kind(
        kind: &str,
        bytes: &'a [u8],
        companions: Companions<'a>,
    ) -> Result<Input<'a>, String> {
        let file = |kind| {
            Ok(Input::File {
                kind,
                bytes,
                companions,
            })
        };
        match kind {
            "builtin" if !companions.is_empty() => {
                Err("files: a built-in scene reads no other files".to_string())
            }
            "builtin" => std::str::from_utf8(bytes)
                .map(Input::Builtin)
                .map_err(|_| "a built-in scene's name must be UTF-8 text".to_string()),
            "json" => file(FileKind::Scene),
            "obj" => file(FileKind::Obj),
            "gltf" => file(FileKind::Gltf),
            "glb" => file(FileKind::Glb),
            "ply" => file(FileKind::Ply),
            "stl" => file(FileKind::Stl),
            _ => Err(format!(
                "format: unknown format '{kind}' (expected json, obj, gltf, glb, ply or stl)"
            )),
        }
    }
}

/// The companion files of a request, from the JS API's packing (one buffer for all their
/// bytes, so that a call crosses into wasm with two arguments whatever their number):
/// `index` is the JSON text of `[[name, length], …]` in the order of their bytes in
/// `blob`, which holds nothing else. Empty text: none.
pub fn unpack_files<'a>(
    index: &'a str,
    blob: &'a [u8],
) -> Result<Vec<(&'a str, &'a [u8])>, String> {
    if index.trim().is_empty() {
        return Ok(Vec::new());
    }
    let entries: Vec<(&str, u64)> =
        serde_json::from_str(index).map_err(|e| format!("files: {e}"))?;
    let mut rest = blob;
    let mut files = Vec::with_capacity(entries.len());
    for (name, len) in entries {
        let len = usize::try_from(len)
            .ok()
            .filter(|&l| l <= rest.len())
            .ok_or_else(|| {
                format!(
                    "files: '{name}' claims {len} bytes, more than the {} left",
                    rest.len()
                )
            })?;
        let (bytes, tail) = rest.split_at(len);
        files.push((name, bytes));
        rest = tail;
    }
    if !rest.is_empty() {
        return Err(format!(
            "files: {} bytes beyond the files listed",
            rest.len()
        ));
    }
    Ok(files)
}

/// The options of a render: the CLI's `render` options under the same names and with the
/// same defaults (`method` line, `filter` gaussian, `seed` 0, `spp` 16, `sampler`
/// stratified, the scene's own size), the built-in shaping options (`angle`, `offset`,
/// `count`), the view options for world-space scenes (`camera`, `eye`, `target`, `up`,
/// `fov`, `fit`, `shade`, `cull`), and two of the page's: `name`, the file named in messages,
/// and `orbit`, `[azimuth, elevation]` in degrees, a camera circling a mesh's bounds.
/// Unknown names are errors, so that a misspelt option is not silently ignored.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Options {
    /// Antialiasing method: `line`, `line:corrected`, `regular`, `point[:SPP[:SAMPLER]]`,
    /// `analytic`.
    pub method: Option<String>,
    /// Samples per pixel of `method: "point"` (default 16).
    pub spp: Option<u32>,
    /// Sample pattern of `method: "point"`: `stratified` (default), `random` or `grid`.
    pub sampler: Option<String>,
    /// Seed of point sampling's samples (default 0).
    pub seed: Option<u64>,
    /// Filter: `gaussian` (default), `box`, `tent`, `mitchell`.
    pub filter: Option<String>,
    /// Gaussian standard deviation in pixels.
    pub sigma: Option<f64>,
    /// Filter radius in pixels.
    pub radius: Option<f64>,
    /// Image width override.
    pub width: Option<u32>,
    /// Image height override.
    pub height: Option<u32>,
    /// Resize the image by this factor, content and all (the CLI's `--scale`).
    pub scale: Option<f64>,
    /// Built-in scenes: rotation or edge direction in degrees.
    pub angle: Option<f64>,
    /// Built-in scenes: sub-pixel shift in pixels.
    pub offset: Option<f64>,
    /// Built-in scenes: spikes, teeth, square size, cell size or triangles.
    pub count: Option<u32>,
    /// Projection: `perspective` or `orthographic`.
    pub camera: Option<String>,
    /// Eye position.
    pub eye: Option<[f64; 3]>,
    /// Point looked at.
    pub target: Option<[f64; 3]>,
    /// Up direction.
    pub up: Option<[f64; 3]>,
    /// Vertical field of view in degrees.
    pub fov: Option<f64>,
    /// Frame the whole scene, keeping the view direction.
    #[serde(default)]
    pub fit: bool,
    /// Shading: `none` (default) or `headlight`.
    pub shade: Option<String>,
    /// Drop back faces.
    #[serde(default)]
    pub cull: bool,
    /// The file's name in messages (default: what was given, `the JSON scene`, `the OBJ
    /// bytes`, …).
    pub name: Option<String>,
    /// A camera on a sphere around the scene's bounds, looking at their centre:
    /// `[azimuth, elevation]` in degrees (azimuth 0 looks down −z; elevation clamped to ±89°).
    pub orbit: Option<[f64; 2]>,
}

impl Options {
    /// Parses the JSON options object (empty text: all defaults).
    pub fn from_json(text: &str) -> Result<Options, String> {
        if text.trim().is_empty() {
            return Ok(Options::default());
        }
        serde_json::from_str(text).map_err(|e| format!("options: {e}"))
    }

    /// The method, as the CLI reads it: `point` alone takes `spp` and `sampler`.
    pub fn method(&self) -> Result<Method, String> {
        let name = self.method.as_deref().unwrap_or("line");
        if name == "point" {
            return Ok(Method::Point {
                spp: self.spp.unwrap_or(linesample::render::DEFAULT_SPP),
                sampler: self
                    .sampler
                    .as_deref()
                    .unwrap_or("stratified")
                    .parse()
                    .map_err(|e| format!("sampler: {e}"))?,
            });
        }
        name.parse().map_err(|e| format!("method: {e}"))
    }

    /// The filter, validated.
    pub fn filter(&self) -> Result<FilterSpec, String> {
        let kind: FilterKind = self
            .filter
            .as_deref()
            .unwrap_or("gaussian")
            .parse()
            .map_err(|e| format!("filter: {e}"))?;
        FilterSpec::checked(kind, self.sigma, self.radius).map_err(|e| format!("filter: {e}"))
    }

    fn load_options(&self) -> Result<LoadOptions, String> {
        let kind = match self.camera.as_deref() {
            None => None,
            Some("perspective") => Some(Kind::Perspective),
            Some("orthographic") => Some(Kind::Orthographic),
            Some(k) => {
                return Err(format!(
                    "camera: unknown projection '{k}' (expected perspective or orthographic)"
                ))
            }
        };
        let shade = match self.shade.as_deref() {
            None | Some("none") => Shade::None,
            Some("headlight") => Shade::Headlight,
            Some(s) => {
                return Err(format!(
                    "shade: unknown shading '{s}' (expected none or headlight)"
                ))
            }
        };
        Ok(LoadOptions {
            width: self.width,
            height: self.height,
            scale: self.scale,
            builtin: BuiltinShape {
                angle: self.angle.unwrap_or(0.0),
                offset: self.offset.unwrap_or(0.0),
                count: self.count,
            },
            view: CameraRequest {
                kind,
                eye: self.eye,
                target: self.target,
                up: self.up,
                fov_y_deg: self.fov,
                fit: self.fit,
                preset: None,
            },
            cull: self.cull,
            shade,
        })
    }
}

/// A rendered image.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// 8-bit sRGB RGBA, rows top to bottom, alpha 255: the CLI's PNG bytes with an alpha.
    pub rgba: Vec<u8>,
    /// Linear RGB, `f32`, rows top to bottom.
    pub linear: Vec<f32>,
    /// The loaders' warnings (a material library not read, degenerate triangles skipped).
    pub warnings: Vec<String>,
}

/// Loads `input` with the options applied; the loaders' warnings go to `warnings`.
pub fn load(
    input: Input<'_>,
    options: &Options,
    warnings: &mut Vec<String>,
) -> Result<Scene, String> {
    let mut load = options.load_options()?;
    match input {
        Input::Builtin(name) => {
            if options.orbit.is_some() {
                return Err(format!(
                    "orbit: built-in scene '{name}' is in pixel space and has no camera to move"
                ));
            }
            source::load(&format!("{}{name}", source::BUILTIN_PREFIX), &load)
                .map(|l| l.scene)
                .map_err(|e| e.to_string())
        }
        Input::File {
            kind,
            bytes,
            companions,
        } => {
            // Without a name, messages say what was given, not a file the caller never named
            // (they read "scene.json: …" for JSON text, issue 33).
            let name = options.name.clone().unwrap_or_else(|| {
                match kind {
                    FileKind::Scene => "the JSON scene",
                    FileKind::Obj => "the OBJ bytes",
                    FileKind::Gltf => "the glTF bytes",
                    FileKind::Glb => "the GLB bytes",
                    FileKind::Ply => "the PLY bytes",
                    FileKind::Stl => "the STL bytes",
                }
                .to_string()
            });
            if let Some([azimuth, elevation]) = options.orbit {
                let file = (kind, bytes, companions);
                load.view = orbit(&name, file, azimuth, elevation, load.view)?;
            }
            source::load_bytes_with(&name, kind, bytes, companions, &load, |w| {
                warnings.push(w.into())
            })
            .map_err(|e| e.to_string())
        }
    }
}

/// The camera of `orbit`: the eye on a sphere about the bounds' centre, three radii away,
/// framed to the bounds (`fit`) with the other view options kept. Elevation is above the
/// file's up axis as the CLI's views take it (`view_preset::UpAxis::of`: +Z for STL, +Y
/// for the others): a positive elevation puts the eye above the model, looking down (it
/// was below, and STL was taken as +Y-up; issue 33). Azimuth 0 looks along −Z (Y-up).
fn orbit(
    name: &str,
    (kind, bytes, companions): (FileKind, &[u8], Companions<'_>),
    azimuth: f64,
    elevation: f64,
    view: CameraRequest,
) -> Result<CameraRequest, String> {
    if !azimuth.is_finite() || !elevation.is_finite() {
        return Err("orbit: azimuth and elevation must be finite".into());
    }
    let loaded = linesample_mesh::load_bytes_with(name, kind, bytes, companions)
        .map_err(|e| e.to_string())?;
    let Some(sphere) = Sphere::around(&loaded.world_points()) else {
        return Err(format!(
            "orbit: {name} has no world-space geometry to orbit (a pixel-space scene, or too few points)"
        ));
    };
    let (az, el) = (
        azimuth.to_radians(),
        elevation.clamp(-89.0, 89.0).to_radians(),
    );
    // From the target to the eye, in a +Y-up world, then in the file's.
    let up = UpAxis::of(kind);
    let y_up = glam::DVec3::new(-el.cos() * az.sin(), el.sin(), el.cos() * az.cos());
    let eye = sphere.center + up.from_y_up(y_up) * (3.0 * sphere.radius);
    Ok(CameraRequest {
        eye: Some(eye.to_array()),
        target: Some(sphere.center.to_array()),
        up: view.up.or(Some(up.vector().to_array())),
        fit: true,
        ..view
    })
}

/// The scene and the render options of a request, checked (the estimate of the memory the
/// render needs included) but not rendered.
pub fn prepare(input: Input<'_>, options: &Options) -> Result<Prepared, String> {
    let method = options.method()?;
    let filter = options.filter()?;
    let mut warnings = Vec::new();
    let scene = load(input, options, &mut warnings)?;
    let options = RenderOptions {
        method,
        filter,
        seed: options.seed.unwrap_or(0),
        engine: None,
        max_pieces: None,
    };
    let estimate = memory_estimate(&scene, &options);
    if estimate.total() > MAX_MEMORY {
        let mib = |b: u64| b as f64 / (1u64 << 20) as f64;
        return Err(format!(
            "the render would need about {:.0} MiB, more than the {:.0} MiB a web page may use",
            mib(estimate.total()),
            mib(MAX_MEMORY)
        ));
    }
    Ok(Prepared {
        scene,
        options,
        warnings,
    })
}

/// A request ready to render ([`prepare`]).
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The validated scene.
    pub scene: Scene,
    /// The method, filter and seed.
    pub options: RenderOptions,
    /// The loaders' warnings.
    pub warnings: Vec<String>,
}

impl Prepared {
    /// The linear image ([`linesample::render()`]: frame setup and the render).
    pub fn image(&self) -> Result<linesample::Image, String> {
        linesample::render(&self.scene, &self.options, None).map_err(|e| e.to_string())
    }
}

/// Renders `input` with `options`; the error is the library's message, as the CLI prints it
/// after `error: ` (with the option named as the JS API names it).
pub fn render(input: Input<'_>, options: &Options) -> Result<Rendered, String> {
    let prepared = prepare(input, options)?;
    let image = prepared.image()?;
    let srgb = image.to_srgb8();
    let mut rgba = Vec::with_capacity(srgb.len() / 3 * 4);
    for p in srgb.chunks_exact(3) {
        rgba.extend_from_slice(&[p[0], p[1], p[2], 255]);
    }
    Ok(Rendered {
        width: image.width,
        height: image.height,
        rgba,
        linear: image.pixels.iter().flatten().copied().collect(),
        warnings: prepared.warnings,
    })
}

/// Method strings of the `line:N[:ORIENTATION]` forms listed in the catalog after the
/// registry's names, each with a line for the menu's tooltip.
pub const DIRECTED_PRESETS: [(&str, &str); 5] = [
    (
        "line:4",
        "line sampling with 4 fixed directions (0°, 45°, 90°, 135°), blended by edge orientation",
    ),
    (
        "line:4:stochastic",
        "line sampling with 4 directions turned by a random angle per pixel",
    ),
    ("line:8", "line sampling with 8 fixed directions"),
    ("line:corrected:4", "line:corrected with 4 fixed directions"),
    (
        "line:corrected:4:stochastic",
        "line:corrected with 4 directions turned by a random angle per pixel",
    ),
];

/// What the page offers, from the library's registries, as JSON: `methods` (name, syntax,
/// one line: the registry's, then [`DIRECTED_PRESETS`]), `filters` (name, default radius),
/// `scenes` (the built-ins, then the textured ones: name, one line, and which of `angle`,
/// `offset`, `count` shape it), and `defaultSpp`.
pub fn catalog() -> String {
    let mut methods: Vec<_> = METHODS
        .iter()
        .map(|m| serde_json::json!({"name": m.name, "syntax": m.syntax, "about": m.about}))
        .collect();
    // The directed-sample forms, which the registry names only by their syntax
    // (`line[:N[:ORIENTATION]]`), so that the page's menu offers them (issue 33).
    for (name, about) in DIRECTED_PRESETS {
        methods.push(serde_json::json!({"name": name, "syntax": name, "about": about}));
    }
    let filters: Vec<_> = FilterKind::ALL
        .iter()
        .map(|k| serde_json::json!({"name": k.name(), "radius": k.default_radius()}))
        .collect();
    let scenes: Vec<_> = builtin::BUILTINS
        .iter()
        .chain(builtin::TEXTURED_BUILTINS.iter())
        .map(|(name, about)| {
            let s = builtin::shaping(name);
            serde_json::json!({
                "name": name,
                "about": about,
                "angle": s.is_some_and(|s| s.angle),
                "offset": s.is_some_and(|s| s.offset),
                "count": s.is_some_and(|s| s.count),
            })
        })
        .collect();
    serde_json::json!({
        "methods": methods,
        "filters": filters,
        "scenes": scenes,
        "defaultSpp": linesample::render::DEFAULT_SPP,
    })
    .to_string()
}

#[cfg(test)]
mod tests;
