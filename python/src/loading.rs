//! Scenes in: from the Python half's arrays, from JSON text, and from files and built-ins
//! with the CLI's options.

use crate::errors::{scene_error, source_error};
use crate::scene::Scene;
use linesample::camera::CameraDesc;
use linesample::scene::{SceneDesc, TriangleDesc};
use linesample::Scene as CoreScene;
use linesample_mesh::source::{self, BuiltinShape, LoadOptions, Shade};
use linesample_mesh::view::{CameraRequest, Kind};
use linesample_mesh::view_preset::ViewPreset;
use numpy::PyReadonlyArray3;
use pyo3::prelude::*;

/// A scene from arrays already checked and converted by the Python half: `vertices` and
/// `colors` float64 (N, 3, 3), C order. Validated as the same scene in JSON would be.
#[pyfunction]
#[pyo3(signature = (vertices, colors, width, height, background, camera_json=None, cull_backfaces=false, vertices_end=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn scene_from_arrays(
    py: Python<'_>,
    vertices: PyReadonlyArray3<'_, f64>,
    colors: PyReadonlyArray3<'_, f64>,
    width: u32,
    height: u32,
    background: [f64; 3],
    camera_json: Option<&str>,
    cull_backfaces: bool,
    vertices_end: Option<PyReadonlyArray3<'_, f64>>,
) -> PyResult<Scene> {
    let v = vertices.as_slice().map_err(|e| scene_error(py, e))?;
    let c = colors.as_slice().map_err(|e| scene_error(py, e))?;
    if v.len() != c.len() || v.len() % 9 != 0 {
        return Err(scene_error(py, "vertices and colors differ in length"));
    }
    let ends = match &vertices_end {
        None => None,
        Some(e) => Some(e.as_slice().map_err(|e| scene_error(py, e))?),
    };
    if ends.is_some_and(|e| e.len() != v.len()) {
        return Err(scene_error(
            py,
            "vertices and vertices_end differ in length",
        ));
    }
    let camera = camera_json
        .map(serde_json::from_str::<CameraDesc>)
        .transpose()
        .map_err(|e| scene_error(py, format!("camera: {e}")))?;
    let triple = |s: &[f64]| [s[0], s[1], s[2]];
    let nine = |s: &[f64]| [triple(&s[0..3]), triple(&s[3..6]), triple(&s[6..9])];
    let triangles = v
        .chunks_exact(9)
        .zip(c.chunks_exact(9))
        .enumerate()
        .map(|(k, (v, c))| {
            let vv = nine(v);
            let cc = nine(c);
            let v_end = ends.map(|e| nine(&e[9 * k..9 * k + 9]));
            if cc[0] == cc[1] && cc[1] == cc[2] {
                TriangleDesc {
                    v_end,
                    ..TriangleDesc::flat(vv, cc[0])
                }
            } else {
                TriangleDesc {
                    v: vv,
                    color: cc[0],
                    colors: Some(cc),
                    v_end,
                }
            }
        })
        .collect();
    let desc = SceneDesc {
        width,
        height,
        background,
        camera,
        cull_backfaces,
        triangles,
        meshes: vec![],
    };
    py.detach(|| desc.validate())
        .map(Scene::new)
        .map_err(|e| scene_error(py, e))
}

/// A scene parsed and validated from JSON text.
#[pyfunction]
pub(crate) fn scene_from_json(py: Python<'_>, text: &str) -> PyResult<Scene> {
    CoreScene::from_json(text)
        .map(Scene::new)
        .map_err(|e| scene_error(py, e))
}

/// Loads `builtin:NAME` or a file with the CLI's options; returns the scene and the loader's
/// warnings.
#[pyfunction]
#[pyo3(signature = (spec, width=None, height=None, angle=None, offset=None, count=None,
    camera=None, eye=None, target=None, up=None, fov=None, fit=false, shade="none", cull=false,
    scale=None, view=None))]
pub(crate) fn load(
    py: Python<'_>,
    spec: &str,
    width: Option<u32>,
    height: Option<u32>,
    angle: Option<f64>,
    offset: Option<f64>,
    count: Option<u32>,
    camera: Option<&str>,
    eye: Option<[f64; 3]>,
    target: Option<[f64; 3]>,
    up: Option<[f64; 3]>,
    fov: Option<f64>,
    fit: bool,
    shade: &str,
    cull: bool,
    scale: Option<f64>,
    view: Option<&str>,
) -> PyResult<(Scene, Vec<String>)> {
    // As the CLI's `--view` (which conflicts with `--eye`).
    let preset = match view {
        None => None,
        Some(_) if eye.is_some() => {
            return Err(scene_error(py, "view: give either view or eye, not both"))
        }
        Some(name) => {
            Some(ViewPreset::parse(name).map_err(|e| scene_error(py, format!("view: {e}")))?)
        }
    };
    let kind = match camera {
        None => None,
        Some("perspective") => Some(Kind::Perspective),
        Some("orthographic") => Some(Kind::Orthographic),
        Some(k) => {
            return Err(scene_error(
                py,
                format!("camera: '{k}' is not a projection (expected perspective or orthographic)"),
            ))
        }
    };
    let shade = match shade {
        "none" => Shade::None,
        "headlight" => Shade::Headlight,
        s => {
            return Err(scene_error(
                py,
                format!("shade: '{s}' is not a shading (expected none or headlight)"),
            ))
        }
    };
    let options = LoadOptions {
        width,
        height,
        builtin: BuiltinShape {
            angle: angle.unwrap_or(0.0),
            offset: offset.unwrap_or(0.0),
            count,
        },
        view: CameraRequest {
            kind,
            eye,
            target,
            up,
            fov_y_deg: fov,
            fit,
            preset,
        },
        cull,
        shade,
        scale,
    };
    let loaded = py
        .detach(|| source::load(spec, &options))
        .map_err(|e| source_error(py, e))?;
    Ok((Scene::new(loaded.scene), loaded.warnings))
}

/// The built-in scenes: (name, description).
#[pyfunction]
pub(crate) fn builtins() -> Vec<(&'static str, &'static str)> {
    let b = linesample::builtin::BUILTINS.iter();
    b.chain(&linesample::builtin::MOVING_BUILTINS)
        .copied()
        .collect()
}

/// The method registry: (syntax, description).
#[pyfunction]
pub(crate) fn methods() -> Vec<(&'static str, &'static str)> {
    linesample::method::METHODS
        .iter()
        .map(|m| (m.syntax, m.about))
        .collect()
}
