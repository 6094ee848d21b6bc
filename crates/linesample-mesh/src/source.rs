//! Scene sources as a front end names them: `builtin:NAME`, or a path to a JSON scene or a
//! mesh file (`.obj`, `.gltf`, `.glb`), with the image size, camera, culling and shading
//! options applied ([`load`], [`load_with`]).
//!
//! Rules, shared by every front end:
//! - A built-in scene is in pixel space: its shape options ([`BuiltinShape`]) and the size
//!   apply; any view option ([`LoadOptions::wants_world`]) is an error.
//! - A file's size is overridden by [`LoadOptions::width`] / [`LoadOptions::height`] and then
//!   checked ([`linesample::scene::check_image_size`]).
//! - A JSON scene without a camera and without meshes is in pixel space: view options are an
//!   error. Any other file is in world space; with no camera in the file and no eye asked for,
//!   the view is framed to the geometry ([`view::resolve`]).
//! - Back-face culling is switched on with [`LoadOptions::cull`]; [`Shade::Headlight`]
//!   shades the validated scene with [`view::shade_headlight`].
//!
//! The error messages name the command-line options of the `linesample` CLI (`--width`,
//! `--shade`, …), since that is where they are shown; every front end maps its own options
//! onto [`LoadOptions`].

use crate::view::{self, CameraRequest};
use crate::{FileKind, LoadError};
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
    /// [`view::shade_headlight`]: a Lambert term for a light at the eye, flat per triangle.
    Headlight,
}

/// What to apply to a source while loading it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// Image width override.
    pub width: Option<u32>,
    /// Image height override.
    pub height: Option<u32>,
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
    #[error(
        "built-in scene '{0}' is in pixel space: camera, --shade and --cull options do not apply"
    )]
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
    #[error("--width/--height: {0}")]
    ImageSize(SceneError),
    /// View options were given for a pixel-space JSON scene.
    #[error("{0}: the scene is in pixel space (\"camera\": null): camera, --shade and --cull options need a camera scene or meshes")]
    PixelSpaceView(String),
    /// The camera request could not be resolved.
    #[error("{0}")]
    Camera(String),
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
    mut on_warning: impl FnMut(&str),
) -> Result<Scene, SourceError> {
    let (width, height) = (options.width, options.height);
    if let Some(name) = spec.strip_prefix(BUILTIN_PREFIX) {
        if options.wants_world() {
            return Err(SourceError::BuiltinView(name.to_string()));
        }
        let desc = builtin::generate(name, &options.builtin.options(width, height))?;
        return desc
            .validate()
            .map_err(|source| SourceError::BuiltinInvalid {
                name: name.to_string(),
                source,
            });
    }
    let mut loaded = crate::load(Path::new(spec))?;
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
    linesample::scene::check_image_size(desc.width, desc.height).map_err(SourceError::ImageSize)?;
    let world = desc.camera.is_some() || !desc.meshes.is_empty() || loaded.kind != FileKind::Scene;
    if !world && options.wants_world() {
        return Err(SourceError::PixelSpaceView(spec.to_string()));
    }
    let mut req = options.view.clone();
    if world && desc.camera.is_none() && req.eye.is_none() {
        req.fit = true; // no camera anywhere: frame the geometry
    }
    let aspect = desc.width as f64 / desc.height as f64;
    let sphere = view::Sphere::around(&loaded.world_points());
    let camera = view::resolve(loaded.desc.camera.as_ref(), &req, sphere.as_ref(), aspect)
        .map_err(SourceError::Camera)?;
    loaded.desc.camera = camera;
    if options.cull {
        loaded.desc.cull_backfaces = true;
    }
    let mut scene = loaded.into_scene()?;
    if options.shade == Shade::Headlight {
        view::shade_headlight(&mut scene);
    }
    Ok(scene)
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
                "built-in scene 'edge' is in pixel space: camera, --shade and --cull options do not apply"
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
        assert!(e.to_string().starts_with("--width/--height: "), "{e}");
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

    #[test]
    fn missing_file_is_a_file_error() {
        let e = load("/nonexistent/scene.json", &LoadOptions::default()).unwrap_err();
        assert!(matches!(e, SourceError::File(_)), "{e:?}");
        assert!(
            e.to_string().starts_with("/nonexistent/scene.json: "),
            "{e}"
        );
    }
}
