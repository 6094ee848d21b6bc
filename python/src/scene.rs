//! `Scene`: a validated scene shared with Python, its JSON description and its pickling.

use crate::errors::scene_error;
use crate::wire;
use linesample::camera::{CameraDesc, Projection};
use linesample::scene::{SceneDesc, TriangleDesc};
use linesample::Scene as CoreScene;
use numpy::ndarray::Array;
use numpy::PyArray3;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::sync::Arc;

/// A validated scene, shared (cheap to pass around; immutable).
#[pyclass(module = "linesample._native", frozen, name = "Scene")]
pub(crate) struct Scene {
    pub(crate) inner: Arc<CoreScene>,
}

impl Scene {
    pub(crate) fn new(scene: CoreScene) -> Self {
        Scene {
            inner: Arc::new(scene),
        }
    }
}

/// The JSON description of a validated scene: triangles as stored (world space under a
/// camera), per-vertex colours only where they differ, and the camera as eye, target (one
/// unit along the view direction), up and field of view.
pub(crate) fn describe(s: &CoreScene) -> SceneDesc {
    let camera = s.camera.as_ref().map(|c| {
        let eye = c.eye.to_array();
        let target = (c.eye + c.forward).to_array();
        let up = c.up.to_array();
        match c.projection {
            Projection::Perspective { tan_half_fov, near } => CameraDesc::Perspective {
                eye,
                target,
                up,
                fov_y_deg: (2.0 * tan_half_fov.atan()).to_degrees(),
                near: Some(near),
            },
            Projection::Orthographic { half_height } => CameraDesc::Orthographic {
                eye,
                target,
                up,
                height: 2.0 * half_height,
            },
        }
    });
    let triangles = s
        .triangles
        .iter()
        .map(|t| {
            let v = t.v.map(|p| p.to_array());
            let c = t.colors.map(|p| p.to_array());
            TriangleDesc {
                v,
                color: c[0],
                colors: (!t.is_flat()).then_some(c),
                v_end: t.v_end.map(|e| e.map(|p| p.to_array())),
            }
        })
        .collect();
    SceneDesc {
        width: s.width,
        height: s.height,
        background: s.background.to_array(),
        camera,
        cull_backfaces: s.cull_backfaces,
        triangles,
        meshes: vec![],
    }
}

#[pymethods]
impl Scene {
    /// Image width in pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.inner.width
    }

    /// Image height in pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.inner.height
    }

    /// Background colour, linear RGB.
    #[getter]
    fn background(&self) -> (f64, f64, f64) {
        let b = self.inner.background;
        (b.x, b.y, b.z)
    }

    /// Whether the scene has a camera (world space) rather than pixel-space vertices.
    #[getter]
    fn has_camera(&self) -> bool {
        self.inner.camera.is_some()
    }

    /// Whether back faces are culled.
    #[getter]
    fn cull_backfaces(&self) -> bool {
        self.inner.cull_backfaces
    }

    fn __len__(&self) -> usize {
        self.inner.triangles.len()
    }

    /// Vertices, float64 (N, 3, 3).
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let v: Vec<f64> = self
            .inner
            .triangles
            .iter()
            .flat_map(|t| t.v.iter().flat_map(|p| p.to_array()))
            .collect();
        let n = self.inner.triangles.len();
        let a = Array::from_shape_vec((n, 3, 3), v).expect("3×3 values per triangle");
        PyArray3::from_owned_array(py, a)
    }

    /// Per-vertex colours, float64 (N, 3, 3).
    fn colors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let v: Vec<f64> = self
            .inner
            .triangles
            .iter()
            .flat_map(|t| t.colors.iter().flat_map(|p| p.to_array()))
            .collect();
        let n = self.inner.triangles.len();
        let a = Array::from_shape_vec((n, 3, 3), v).expect("3×3 values per triangle");
        PyArray3::from_owned_array(py, a)
    }

    /// The scene as JSON in the scene format. A scene with textured triangles is refused with
    /// a `SceneError`: the format has no textures (a JSON scene takes them from its mesh
    /// files), and written without them the scene would render differently.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        let textured = self
            .inner
            .triangles
            .iter()
            .filter(|t| t.tex.is_some())
            .count();
        if textured > 0 {
            return Err(scene_error(
                py,
                format!(
                    "to_json: {textured} of the scene's {} triangles are textured, and the JSON \
                     scene format has no textures (a JSON scene takes them from its mesh \
                     files, under \"meshes\"); pickle the Scene to keep it whole",
                    self.inner.triangles.len()
                ),
            ));
        }
        Ok(describe(&self.inner).to_json())
    }

    /// The same scene at another size (a camera keeps its view).
    fn with_size(&self, py: Python<'_>, width: u32, height: u32) -> PyResult<Scene> {
        let s = (*self.inner).clone();
        s.with_size(width, height)
            .map(Scene::new)
            .map_err(|e| scene_error(py, format!("width/height: {e}")))
    }

    /// Exact bytes of the scene (for pickling).
    fn to_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, &wire::encode(&self.inner))
    }

    /// The scene from [`Scene::to_bytes`].
    #[staticmethod]
    fn from_bytes(py: Python<'_>, data: &[u8]) -> PyResult<Scene> {
        wire::decode(data)
            .map(Scene::new)
            .ok_or_else(|| scene_error(py, "not the bytes of a linesample scene"))
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let from_bytes = py.get_type::<Scene>().getattr("from_bytes")?;
        (from_bytes, (self.to_bytes(py),))
            .into_pyobject(py)
            .map(|t| t.into_any())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<Scene>() {
            Ok(o) => *self.inner == *o.get().inner,
            Err(_) => false,
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "<linesample.Scene {}×{}, {} triangles, {}>",
            self.inner.width,
            self.inner.height,
            self.inner.triangles.len(),
            if self.inner.camera.is_some() {
                "camera"
            } else {
                "pixel space"
            }
        )
    }
}
