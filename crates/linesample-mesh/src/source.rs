//! Scene sources as a front end names them: `builtin:NAME`, or a path to a JSON scene or a
//! mesh file (`.obj`, `.gltf`, `.glb`, `.ply`, `.stl`), with the image size, camera, culling and shading
//! options applied ([`load`], [`load_with`]).
//!
//! Rules, shared by every front end:
//! - A built-in scene is in pixel space: its shape options ([`BuiltinShape`]) and the size
//!   apply; any view option ([`LoadOptions::wants_world`]) is an error.
//! - A file's size is overridden by [`LoadOptions::width`] / [`LoadOptions::height`] and then
//!   checked ([`linesample::scene::check_image_size`]); pixel-space vertices stay in place (a
//!   crop or a wider view). [`LoadOptions::scale`] then resizes any source, content and all.
//! - A JSON scene without a camera and without meshes is in pixel space: view options are an
//!   error. Any other file is in world space; with no camera in the file and no eye asked for,
//!   the view is the three-quarter view ([`view_preset::ViewPreset::Iso`], with the format's
//!   up axis [`view_preset::UpAxis::of`]) framed to the geometry ([`view::resolve`]); a
//!   named view ([`CameraRequest::preset`], `--view`) replaces the file's camera the same way.
//! - Back-face culling is switched on with [`LoadOptions::cull`]; [`Shade::Headlight`]
//!   shades the validated scene with [`view::shade_headlight`].
//!
//! The error messages name the command-line options of the `linesample` CLI (`--width`,
//! `--shade`, …), since that is where they are shown; every front end maps its own options
//! onto [`LoadOptions`].

use crate::view::{self, CameraRequest};
use crate::view_preset;
use crate::{FileKind, LoadError};
use linesample::animation::{builtin_animation, Animation, AnimationDesc, AnimationOptions};
use linesample::builtin::{self, BuiltinOptions};
use linesample::BuiltinError;
use linesample::{Scene, SceneError};
use std::path::Path;

/// The prefix of a built-in scene's name in a source spec.
pub const BUILTIN_PREFIX: &str = "builtin:";

/// Options that shape a built-in scene (besides its size): see
/// [`linesample::builtin::BuiltinOptions`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BuiltinShape {
    /// Rotation or edge direction in degrees, from +x towards +y.
    pub angle: f64,
    /// Sub-pixel shift in pixels.
    pub offset: f64,
    /// Spikes, teeth, square size, cell size or triangles, per scene.
    pub count: Option<u32>,
}

impl BuiltinShape {
    /// The built-in options for this shape at the given size (`None`: the scene's default).
    pub fn options(&self, width: Option<u32>, height: Option<u32>) -> BuiltinOptions {
        BuiltinOptions {
            width,
            height,
            angle: self.angle,
            offset: self.offset,
            count: self.count,
        }
    }
}

/// Shading applied after loading.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Shade {
    /// The scene's own colours.
    #[default]
    None,
    /// [`view::shade_headlight`]: a Lambert term for a light behind the eye, raised and to
    /// the left ([`view::headlight_direction`]), per vertex (the files' normals, or normals
    /// computed with a crease angle).
    Headlight,
}

/// What to apply to a source while loading it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// Image width override.
    pub width: Option<u32>,
    /// Image height override.
    pub height: Option<u32>,
    /// Resize the image by this factor, content and all, after the size overrides
    /// ([`linesample::SceneDesc::scale`]): a pixel-space scene's vertices follow the frame, a
    /// camera keeps its view. The overrides instead keep pixel-space vertices in place.
    pub scale: Option<f64>,
    /// Shape of a built-in scene (ignored for files).
    pub builtin: BuiltinShape,
    /// Camera choices (world-space sources only).
    pub view: CameraRequest,
    /// Drop back faces (world-space sources only).
    pub cull: bool,
    /// Shading (world-space sources only).
    pub shade: Shade,
}

impl LoadOptions {
    /// True when any option that needs world-space geometry is given: a camera choice,
    /// culling or shading.
    pub fn wants_world(&self) -> bool {
        !self.view.is_empty() || self.cull || self.shade != Shade::None
    }
}

/// A loaded source: the validated scene and the loaders' warnings.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The scene, validated, with every option applied.
    pub scene: Scene,
    /// Warnings from the file loaders, each naming its file (none for built-ins).
    pub warnings: Vec<String>,
}

/// Why a source could not be loaded. The messages are the CLI's (`error: …`).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SourceError {
    /// View options were given for a built-in scene.
    #[error("built-in scene '{0}' is in pixel space: camera, shade and cull options do not apply")]
    BuiltinView(String),
    /// The built-in scene could not be generated (unknown name, bad option).
    #[error(transparent)]
    Builtin(#[from] BuiltinError),
    /// The built-in scene was generated but does not validate.
    #[error("built-in scene '{name}': {source}")]
    BuiltinInvalid {
        /// The built-in's name.
        name: String,
        /// What is wrong.
        source: SceneError,
    },
    /// The file could not be read, parsed or validated.
    #[error("{0}")]
    File(#[from] LoadError),
    /// The image size (after the overrides) is invalid.
    #[error("{0}")]
    ImageSize(SceneError),
    /// The file's own image size is invalid.
    #[error("{path}: {source}")]
    FileImageSize {
        /// The file as given.
        path: String,
        /// What is wrong.
        source: SceneError,
    },
    /// View options were given for a pixel-space JSON scene.
    #[error("{0}: the scene is in pixel space (\"camera\": null): camera, shade and cull options need a camera scene or meshes")]
    PixelSpaceView(String),
    /// The camera request could not be resolved.
    #[error("{0}")]
    Camera(String),
    /// The scale factor is invalid or makes the image too large.
    #[error("{0}")]
    Scale(SceneError),
}

/// Loads `spec` (`builtin:NAME` or a file path) with `options` applied; see the module docs.
pub fn load(spec: &str, options: &LoadOptions) -> Result<Loaded, SourceError> {
    let mut warnings = vec![];
    let scene = load_with(spec, options, |w| warnings.push(w.to_string()))?;
    Ok(Loaded { scene, warnings })
}

/// [`load`], handing each loader warning to `on_warning` as soon as the file is read (so a
/// front end shows them even when a later step fails).
pub fn load_with(
    spec: &str,
    options: &LoadOptions,
    on_warning: impl FnMut(&str),
) -> Result<Scene, SourceError> {
    let (width, height) = (options.width, options.height);
    if let Some(name) = spec.strip_prefix(BUILTIN_PREFIX) {
        if options.wants_world() {
            return Err(SourceError::BuiltinView(name.to_string()));
        }
        if builtin::TEXTURED_BUILTINS.iter().any(|b| b.0 == name) {
            return textured_builtin(name, options);
        }
        let mut desc = builtin::generate(name, &options.builtin.options(width, height))?;
        if let Some(factor) = options.scale {
            desc.scale(factor).map_err(SourceError::Scale)?;
        }
        return desc
            .validate()
            .map_err(|source| SourceError::BuiltinInvalid {
                name: name.to_string(),
                source,
            });
    }
    let loaded = crate::load(Path::new(spec))?;
    finish(spec, loaded, options, on_warning)
}

/// A textured built-in ([`builtin::generate_textured`]: its textures cannot be written as
/// a [`SceneDesc`]), with `--scale` applied to its size (default 128 × 64), the content
/// framed as at that size.
fn textured_builtin(name: &str, options: &LoadOptions) -> Result<Scene, SourceError> {
    let (mut width, mut height) = (options.width, options.height);
    if let Some(f) = options.scale {
        let side = |s: Option<u32>, default: u32| {
            let v = (f64::from(s.unwrap_or(default)) * f).round();
            Some(if v.is_finite() && v >= 1.0 {
                v.min(f64::from(u32::MAX)) as u32
            } else {
                1
            })
        };
        (width, height) = (side(width, 128), side(height, 64));
    }
    Ok(builtin::generate_textured(
        name,
        &options.builtin.options(width, height),
    )?)
}

/// [`load_with`] for a file handed over as bytes, with the files it names among
/// `companions` (see [`crate::load_bytes_with`] for what it reads): `name` names it in
/// messages, `kind` says what it is; the same options apply, with the same rules.
pub fn load_bytes_with(
    name: &str,
    kind: FileKind,
    bytes: &[u8],
    companions: crate::Companions<'_>,
    options: &LoadOptions,
    on_warning: impl FnMut(&str),
) -> Result<Scene, SourceError> {
    let loaded = crate::load_bytes_with(name, kind, bytes, companions)?;
    finish(name, loaded, options, on_warning)
}

/// The options applied to a file read by [`crate::load`] or [`crate::load_bytes`]: its
/// warnings handed on, the size overridden and checked, the view resolved, culling and
/// shading applied.
fn finish(
    spec: &str,
    mut loaded: crate::Loaded,
    options: &LoadOptions,
    mut on_warning: impl FnMut(&str),
) -> Result<Scene, SourceError> {
    let (width, height) = (options.width, options.height);
    for w in &loaded.warnings {
        on_warning(w);
    }
    let desc = &mut loaded.desc;
    if let Some(w) = width {
        desc.width = w;
    }
    if let Some(h) = height {
        desc.height = h;
    }
    // A bad size is blamed on the options when they set it, else on the file.
    linesample::scene::check_image_size(desc.width, desc.height).map_err(|e| {
        if width.is_some() || height.is_some() {
            SourceError::ImageSize(e)
        } else {
            SourceError::FileImageSize {
                path: spec.to_string(),
                source: e,
            }
        }
    })?;
    if let Some(factor) = options.scale {
        desc.scale(factor).map_err(SourceError::Scale)?;
    }
    let world = desc.camera.is_some() || !desc.meshes.is_empty() || loaded.kind != FileKind::Scene;
    if !world && options.wants_world() {
        return Err(SourceError::PixelSpaceView(spec.to_string()));
    }
    let mut req = options.view.clone();
    let no_view = world && desc.camera.is_none() && req.eye.is_none();
    let aspect = desc.width as f64 / desc.height as f64;
    let sphere = view::Sphere::around(&loaded.world_points());
    let preset = req.preset.take();
    if preset.is_some() || no_view {
        // No camera anywhere: the three-quarter view (or the one asked for), framed.
        let up = view_preset::UpAxis::of(loaded.kind);
        view_preset::apply(&mut req, preset.unwrap_or_default(), up, sphere.as_ref())
            .map_err(SourceError::Camera)?;
    }
    let camera = view::resolve(loaded.desc.camera.as_ref(), &req, sphere.as_ref(), aspect)
        .map_err(SourceError::Camera)?;
    loaded.desc.camera = camera;
    if options.cull {
        loaded.desc.cull_backfaces = true;
    }
    // The scene's triangles are its own (no normals) followed by the meshes'.
    let given: Vec<_> = std::iter::repeat_n(None, loaded.desc.triangles.len())
        .chain(std::mem::take(&mut loaded.mesh_normals))
        .collect();
    let mut scene = loaded.into_scene()?;
    if options.shade == Shade::Headlight {
        view::shade_headlight(&mut scene, &given);
    }
    Ok(scene)
}

/// Why an animation could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum AnimationSourceError {
    /// The built-in animation could not be generated.
    #[error(transparent)]
    Builtin(#[from] BuiltinError),
    /// An option of the built-in animations was given for a file.
    #[error("{0} applies to built-in animations only (edit the file's keys instead)")]
    BuiltinOnly(&'static str),
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The path as given.
        path: String,
        /// What the system reported.
        message: String,
    },
    /// The file is not a valid animation (JSON line and column, or the field).
    #[error("{path}: {source}")]
    Invalid {
        /// The path (or `builtin:NAME`) as given.
        path: String,
        /// What is wrong.
        source: linesample::animation::AnimationError,
    },
    /// The file is a scene, not an animation.
    #[error("{0} is a scene, not an animation (an animation names its base scene in `scene` or `scene_builtin` and moves it with `tracks`; see docs/animation-format.md); render a scene with `linesample render`")]
    SceneNotAnimation(String),
    /// A mesh of the inline base scene could not be loaded.
    #[error("{0}")]
    Mesh(#[from] LoadError),
}

/// The description of animation `spec` (`builtin:NAME` or a JSON file). Of `request`, the
/// frame count applies to both; the other options shape built-in animations only and are
/// refused for a file.
pub fn animation_desc(
    spec: &str,
    request: &AnimationOptions,
) -> Result<AnimationDesc, AnimationSourceError> {
    let mut desc = if let Some(name) = spec.strip_prefix("builtin:") {
        builtin_animation(name, request)?
    } else {
        let given = [
            ("width", request.width.is_some()),
            ("height", request.height.is_some()),
            ("angle", request.angle.is_some()),
            ("step", request.step.is_some()),
            ("count", request.count.is_some()),
        ];
        if let Some((flag, _)) = given.iter().find(|g| g.1) {
            return Err(AnimationSourceError::BuiltinOnly(flag));
        }
        let text = std::fs::read_to_string(spec).map_err(|e| AnimationSourceError::Read {
            path: spec.to_string(),
            message: e.to_string(),
        })?;
        AnimationDesc::from_json(&text).map_err(|source| {
            // A scene file given for an animation fails on its first scene field; say what
            // it is rather than only "unknown field `width`".
            if linesample::SceneDesc::from_json(&text).is_ok() {
                AnimationSourceError::SceneNotAnimation(spec.to_string())
            } else {
                AnimationSourceError::Invalid {
                    path: spec.to_string(),
                    source,
                }
            }
        })?
    };
    if let Some(n) = request.frames {
        desc.frames = n;
    }
    Ok(desc)
}

/// The validated animation `spec` and its description; the meshes of an inline base scene
/// load relative to the animation file, their warnings handed to `on_warning`.
pub fn load_animation(
    spec: &str,
    request: &AnimationOptions,
    mut on_warning: impl FnMut(&str),
) -> Result<(Animation, AnimationDesc), AnimationSourceError> {
    let desc = animation_desc(spec, request)?;
    let (mesh_triangles, textures) = match &desc.scene {
        Some(scene) if !scene.meshes.is_empty() => {
            let placed = crate::resolve_meshes_textured(scene, Path::new(spec))?;
            for w in &placed.warnings {
                on_warning(w);
            }
            (placed.triangles, placed.textures)
        }
        _ => (Vec::new(), Vec::new()),
    };
    let anim = desc
        .validate_with_textures(mesh_triangles, textures)
        .map_err(|source| AnimationSourceError::Invalid {
            path: spec.to_string(),
            source,
        })?;
    Ok((anim, desc))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::Kind;

    fn write(dir: &Path, name: &str, text: &str) -> String {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.display().to_string()
    }

    const PIXEL_SCENE: &str = r#"{"width": 8, "height": 6, "triangles": [
        {"v": [[0,0,0],[8,0,0],[0,6,0]], "color": [1,1,1]}]}"#;

    const CUBE_CORNER_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\n";

    #[test]
    fn builtin_size_overrides_apply() {
        let o = LoadOptions {
            width: Some(37),
            height: Some(21),
            ..Default::default()
        };
        let l = load("builtin:edge", &o).unwrap();
        assert_eq!((l.scene.width, l.scene.height), (37, 21));
        assert!(l.warnings.is_empty());
    }

    #[test]
    fn figure_scenes_load_with_default_options() {
        // Regression: default view options once read as a shading request, which pixel-space
        // scenes refuse, so `figure` failed before rendering anything.
        for name in ["starburst", "comb"] {
            let s = load(&format!("builtin:{name}"), &LoadOptions::default());
            assert!(s.is_ok(), "{name}: {:?}", s.err());
        }
    }

    #[test]
    fn builtin_shape_reaches_the_generator() {
        let few = LoadOptions {
            builtin: BuiltinShape {
                count: Some(10),
                ..Default::default()
            },
            ..Default::default()
        };
        let many = LoadOptions {
            builtin: BuiltinShape {
                count: Some(40),
                ..Default::default()
            },
            ..Default::default()
        };
        let a = load("builtin:random", &few).unwrap().scene;
        let b = load("builtin:random", &many).unwrap().scene;
        assert!(a.triangles.len() < b.triangles.len());
    }

    #[test]
    fn unknown_builtin_is_a_typed_error() {
        let e = load("builtin:nope", &LoadOptions::default()).unwrap_err();
        assert!(matches!(e, SourceError::Builtin(_)), "{e:?}");
        assert!(e.to_string().contains("nope"), "{e}");
    }

    #[test]
    fn view_options_on_a_builtin_are_refused_with_the_cli_message() {
        for o in [
            LoadOptions {
                cull: true,
                ..Default::default()
            },
            LoadOptions {
                shade: Shade::Headlight,
                ..Default::default()
            },
            LoadOptions {
                view: CameraRequest {
                    kind: Some(Kind::Orthographic),
                    ..Default::default()
                },
                ..Default::default()
            },
        ] {
            let e = load("builtin:edge", &o).unwrap_err();
            assert_eq!(e, SourceError::BuiltinView("edge".into()));
            assert_eq!(
                e.to_string(),
                "built-in scene 'edge' is in pixel space: camera, shade and cull options do not apply"
            );
        }
    }

    #[test]
    fn pixel_space_json_refuses_view_options_and_takes_sizes() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(dir.path(), "s.json", PIXEL_SCENE);
        let o = LoadOptions {
            width: Some(16),
            ..Default::default()
        };
        let s = load(&path, &o).unwrap().scene;
        assert_eq!((s.width, s.height), (16, 6));
        assert!(s.camera.is_none());
        let o = LoadOptions {
            cull: true,
            ..Default::default()
        };
        let e = load(&path, &o).unwrap_err();
        assert_eq!(e, SourceError::PixelSpaceView(path.clone()));
        assert!(e.to_string().starts_with(&format!(
            "{path}: the scene is in pixel space (\"camera\": null)"
        )));
    }

    #[test]
    fn bad_size_override_is_an_image_size_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(dir.path(), "s.json", PIXEL_SCENE);
        let o = LoadOptions {
            width: Some(0),
            ..Default::default()
        };
        let e = load(&path, &o).unwrap_err();
        assert!(matches!(e, SourceError::ImageSize(_)), "{e:?}");
        assert!(e.to_string().starts_with("width: "), "{e}");
    }

    #[test]
    fn mesh_without_camera_is_framed_and_options_apply() {
        let dir = tempfile::tempdir().unwrap();
        let path = write(dir.path(), "m.obj", CUBE_CORNER_OBJ);
        let plain = load(&path, &LoadOptions::default()).unwrap().scene;
        assert!(plain.camera.is_some(), "framed by default");
        assert!(!plain.cull_backfaces);
        let o = LoadOptions {
            cull: true,
            shade: Shade::Headlight,
            ..Default::default()
        };
        let s = load(&path, &o).unwrap().scene;
        assert!(s.cull_backfaces);
        assert_ne!(
            s.triangles.iter().map(|t| t.colors).collect::<Vec<_>>(),
            plain.triangles.iter().map(|t| t.colors).collect::<Vec<_>>(),
            "headlight shading changes the colours"
        );
    }

    const NONE: crate::Companions<'static> = crate::Companions::NONE;

    #[test]
    fn bytes_load_as_the_same_file_does() {
        let dir = tempfile::tempdir().unwrap();
        let o = LoadOptions {
            width: Some(24),
            shade: Shade::Headlight,
            ..Default::default()
        };
        let obj = write(dir.path(), "m.obj", CUBE_CORNER_OBJ);
        let from_file = load(&obj, &o).unwrap().scene;
        let from_bytes = load_bytes_with(
            &obj,
            FileKind::Obj,
            CUBE_CORNER_OBJ.as_bytes(),
            NONE,
            &o,
            |_| {},
        )
        .unwrap();
        assert_eq!(from_bytes, from_file);
        let json = write(dir.path(), "s.json", PIXEL_SCENE);
        let o = LoadOptions {
            height: Some(9),
            ..Default::default()
        };
        let from_file = load(&json, &o).unwrap().scene;
        let from_bytes = load_bytes_with(
            &json,
            FileKind::Scene,
            PIXEL_SCENE.as_bytes(),
            NONE,
            &o,
            |_| {},
        )
        .unwrap();
        assert_eq!(from_bytes, from_file);
        // The same rules: view options on a pixel-space scene are refused, naming it.
        let e = load_bytes_with(
            "s.json",
            FileKind::Scene,
            PIXEL_SCENE.as_bytes(),
            NONE,
            &LoadOptions {
                cull: true,
                ..Default::default()
            },
            |_| {},
        )
        .unwrap_err();
        assert_eq!(e, SourceError::PixelSpaceView("s.json".into()));
    }

    #[test]
    fn bytes_read_no_other_file() {
        // A material library is a warning (the geometry is right), as a missing one is.
        let with_mtl = format!("mtllib m.mtl\n{CUBE_CORNER_OBJ}");
        let mut warnings = vec![];
        let s = load_bytes_with(
            "m.obj",
            FileKind::Obj,
            with_mtl.as_bytes(),
            NONE,
            &LoadOptions::default(),
            |w| warnings.push(w.to_string()),
        )
        .unwrap();
        assert_eq!(s.triangles.len(), 2);
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0]
                .starts_with("m.obj: material library 'm.mtl' not loaded (a file given as bytes"),
            "{warnings:?}"
        );
        // An external glTF buffer and a JSON scene's meshes are errors naming the file.
        let gltf =
            r#"{"asset": {"version": "2.0"}, "buffers": [{"uri": "b.bin", "byteLength": 4}]}"#;
        let e = load_bytes_with(
            "t.gltf",
            FileKind::Gltf,
            gltf.as_bytes(),
            NONE,
            &LoadOptions::default(),
            |_| {},
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.gltf: buffer 0: cannot read 'b.bin': a file given as bytes has no folder to read other files from"
        );
        let json = r#"{"width": 8, "height": 8, "meshes": [{"path": "m.obj"}]}"#;
        let e = load_bytes_with(
            "s.json",
            FileKind::Scene,
            json.as_bytes(),
            NONE,
            &LoadOptions::default(),
            |_| {},
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("s.json: meshes[0].path: cannot read 'm.obj': "),
            "{e}"
        );
        // A broken file is the parser's error, named as given.
        let e = load_bytes_with(
            "bad.obj",
            FileKind::Obj,
            b"f 1 2 3\n",
            NONE,
            &LoadOptions::default(),
            |_| {},
        )
        .unwrap_err();
        assert!(e.to_string().starts_with("bad.obj: line 1"), "{e}");
    }

    #[test]
    fn missing_file_is_a_file_error() {
        let e = load("/nonexistent/scene.json", &LoadOptions::default()).unwrap_err();
        assert!(matches!(e, SourceError::File(_)), "{e:?}");
        assert!(
            e.to_string().starts_with("/nonexistent/scene.json: "),
            "{e}"
        );
    }

    #[test]
    fn animations_load_by_name_or_file_and_refuse_builtin_options_on_files() {
        let request = AnimationOptions {
            frames: Some(3),
            width: Some(20),
            height: Some(10),
            ..Default::default()
        };
        let (anim, desc) = load_animation("builtin:edge-creep", &request, |_| {}).unwrap();
        assert_eq!((desc.frames, anim.frames()), (3, 3));
        assert_eq!(anim.frame(0).width, 20);
        let e = load_animation("builtin:nope", &request, |_| {}).unwrap_err();
        assert!(matches!(e, AnimationSourceError::Builtin(_)), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.json");
        std::fs::write(&path, desc.to_json()).unwrap();
        let spec = path.to_string_lossy();
        let e = load_animation(&spec, &request, |_| {}).unwrap_err();
        assert_eq!(
            e.to_string(),
            "width applies to built-in animations only (edit the file's keys instead)"
        );
        let from_file = AnimationOptions {
            frames: Some(2),
            ..Default::default()
        };
        let (anim, _) = load_animation(&spec, &from_file, |_| {}).unwrap();
        assert_eq!(anim.frames(), 2);
        std::fs::write(&path, "{\"frames\": 2, \"width\": 9}").unwrap();
        let e = load_animation(&spec, &from_file, |_| {}).unwrap_err();
        assert!(e.to_string().starts_with(&format!("{spec}: ")), "{e}");
        let e = load_animation("/nonexistent/a.json", &from_file, |_| {}).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("cannot read /nonexistent/a.json: "),
            "{e}"
        );
    }
}
