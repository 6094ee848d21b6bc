//! `linesample._native`: the Rust half of the `linesample` Python package.
//!
//! Thin bindings over the libraries, as the CLI is: scenes load through
//! [`linesample_mesh::source`], render through [`linesample::Frame`] and
//! [`linesample::render_frame`], and are written through [`linesample_io`]. The Python half
//! (`python/linesample/*.py`) checks and converts arguments (numpy dtypes and orders, shapes,
//! NaN) and holds the exception hierarchy, which this module raises by name
//! (`linesample.errors`), so that an exception can derive from two Python built-ins.
//!
//! Renders release the GIL and run on a helper thread while the calling thread waits; on the
//! main thread that wait polls for signals, and a `KeyboardInterrupt` cancels the render
//! through its progress callback (see [`linesample::engine::Progress`]).

// Python functions take the CLI's options as keyword arguments, one Rust parameter each.
#![allow(clippy::too_many_arguments)]

use linesample::animation::{Animation as CoreAnimation, AnimationOptions};
use linesample::camera::{CameraDesc, Projection};
use linesample::engine::Progress;
use linesample::filter::{FilterKind, FilterSpec};
use linesample::metrics::{self, Colormap};
use linesample::scene::{SceneDesc, TriangleDesc};
use linesample::{Engine, Frame as CoreFrame, Image, Method, RenderOptions, Scene as CoreScene};
use linesample_mesh::source::{self, BuiltinShape, LoadOptions, Shade};
use linesample_mesh::view::{CameraRequest, Kind};
use linesample_mesh::view_preset::ViewPreset;
use numpy::ndarray::Array;
use numpy::{PyArray1, PyArray2, PyArray3, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyType};
use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The exception `class` of `linesample.errors` with `message`.
fn error(py: Python<'_>, class: &str, message: impl Into<String>) -> PyErr {
    let message = message.into();
    match py
        .import("linesample.errors")
        .and_then(|m| m.getattr(class))
        .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from))
    {
        Ok(ty) => PyErr::from_type(ty, message),
        Err(e) => e,
    }
}

fn scene_error(py: Python<'_>, m: impl ToString) -> PyErr {
    error(py, "SceneError", m.to_string())
}

/// A source error: a file that cannot be read or parsed is a `FormatError` (an `OSError`),
/// anything else about the scene a `SceneError`.
fn source_error(py: Python<'_>, e: source::SourceError) -> PyErr {
    match e {
        source::SourceError::File(_) => error(py, "FormatError", e.to_string()),
        e => scene_error(py, e),
    }
}

fn render_error(py: Python<'_>, e: linesample::RenderError) -> PyErr {
    use linesample::RenderError as E;
    let class = match e {
        E::Filter(_) | E::FilterMismatch => "FilterError",
        E::Method(_) => "MethodError",
    };
    error(py, class, e.to_string())
}

/// A validated scene, shared (cheap to pass around; immutable).
#[pyclass(module = "linesample._native", frozen, name = "Scene")]
struct Scene {
    inner: Arc<CoreScene>,
}

impl Scene {
    fn new(scene: CoreScene) -> Self {
        Scene {
            inner: Arc::new(scene),
        }
    }
}

/// Little-endian serialisation of a scene, exact (every `f64` as its bits), for pickling.
///
/// Textures travel too (a textured scene pickles whole, so Dask workers render it as the
/// client would): after the triangles (each with a texture tag, 0 for none or `k + 1`, and
/// its three uv pairs), the texture count, and per texture its width, height, wrap modes,
/// magnification filter and level-0 texels as `f32` bits (the mip chain is rebuilt from
/// them, deterministically). Every count is checked against the bytes left before anything
/// is allocated, and texture sizes against the core's limits.
mod wire {
    use glam::{DVec2, DVec3};
    use linesample::camera::{Camera, Projection};
    use linesample::scene::{Scene, TexCoords, Triangle};
    use linesample::texture::{Sampler, TexelFilter, Texture, Wrap};
    use std::sync::Arc;

    const MAGIC: &[u8; 8] = b"lsscene2";

    /// Bytes per triangle: 18 `f64` (vertices, colours), the texture tag, 6 `f64` (uv).
    const TRIANGLE_BYTES: usize = 25 * 8;

    fn wrap_code(w: Wrap) -> u64 {
        match w {
            Wrap::Repeat => 0,
            Wrap::ClampToEdge => 1,
            Wrap::MirroredRepeat => 2,
        }
    }

    fn wrap_of(k: u64) -> Option<Wrap> {
        [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat]
            .get(usize::try_from(k).ok()?)
            .copied()
    }

    /// Level-0 texels, row-major from the top: each read back exactly by a nearest,
    /// clamped lookup at its centre (`f32` → `f64` → `f32` is exact).
    fn texels(t: &Texture) -> Vec<[f32; 3]> {
        let mut exact = t.clone();
        exact.sampler = Sampler {
            wrap_u: Wrap::ClampToEdge,
            wrap_v: Wrap::ClampToEdge,
            mag: TexelFilter::Nearest,
        };
        let (w, h) = t.size();
        let (fw, fh) = (f64::from(w), f64::from(h));
        (0..h)
            .flat_map(|j| (0..w).map(move |i| (i, j)))
            .map(|(i, j)| {
                let c = exact.sample((f64::from(i) + 0.5) / fw, (f64::from(j) + 0.5) / fh);
                [c.x as f32, c.y as f32, c.z as f32]
            })
            .collect()
    }

    pub fn encode(s: &Scene) -> Vec<u8> {
        let mut b = Vec::with_capacity(64 + s.triangles.len() * TRIANGLE_BYTES);
        b.extend_from_slice(MAGIC);
        let u = |b: &mut Vec<u8>, x: u64| b.extend_from_slice(&x.to_le_bytes());
        let f = |b: &mut Vec<u8>, x: f64| b.extend_from_slice(&x.to_le_bytes());
        let v = |b: &mut Vec<u8>, x: DVec3| x.to_array().iter().for_each(|&c| f(b, c));
        u(&mut b, s.width as u64);
        u(&mut b, s.height as u64);
        v(&mut b, s.background);
        u(&mut b, s.cull_backfaces as u64);
        match &s.camera {
            None => u(&mut b, 0),
            Some(c) => {
                match c.projection {
                    Projection::Perspective { tan_half_fov, near } => {
                        u(&mut b, 1);
                        f(&mut b, tan_half_fov);
                        f(&mut b, near);
                    }
                    Projection::Orthographic { half_height } => {
                        u(&mut b, 2);
                        f(&mut b, half_height);
                        f(&mut b, 0.0);
                    }
                }
                for x in [c.eye, c.forward, c.right, c.up] {
                    v(&mut b, x);
                }
                f(&mut b, c.aspect);
                u(&mut b, c.size.0 as u64);
                u(&mut b, c.size.1 as u64);
            }
        }
        u(&mut b, s.triangles.len() as u64);
        for t in &s.triangles {
            t.v.iter().chain(&t.colors).for_each(|&x| v(&mut b, x));
            let (tag, uv) = match &t.tex {
                None => (0, [DVec2::ZERO; 3]),
                Some(tc) => (u64::from(tc.texture) + 1, tc.uv),
            };
            u(&mut b, tag);
            uv.iter().for_each(|p| {
                f(&mut b, p.x);
                f(&mut b, p.y);
            });
        }
        u(&mut b, s.textures.len() as u64);
        for t in &s.textures {
            let (w, h) = t.size();
            u(&mut b, w.into());
            u(&mut b, h.into());
            u(&mut b, wrap_code(t.sampler.wrap_u));
            u(&mut b, wrap_code(t.sampler.wrap_v));
            u(&mut b, (t.sampler.mag == TexelFilter::Nearest).into());
            for c in texels(t).iter().flatten() {
                b.extend_from_slice(&c.to_bits().to_le_bytes());
            }
        }
        b
    }

    struct Reader<'a>(&'a [u8]);

    impl Reader<'_> {
        fn u(&mut self) -> Option<u64> {
            let (head, rest) = self.0.split_first_chunk::<8>()?;
            self.0 = rest;
            Some(u64::from_le_bytes(*head))
        }
        fn f(&mut self) -> Option<f64> {
            self.u().map(f64::from_bits)
        }
        fn v(&mut self) -> Option<DVec3> {
            Some(DVec3::new(self.f()?, self.f()?, self.f()?))
        }
        fn f32(&mut self) -> Option<f32> {
            let (head, rest) = self.0.split_first_chunk::<4>()?;
            self.0 = rest;
            Some(f32::from_bits(u32::from_le_bytes(*head)))
        }
        fn texture(&mut self) -> Option<Texture> {
            let w = u32::try_from(self.u()?).ok()?;
            let h = u32::try_from(self.u()?).ok()?;
            let sampler = Sampler {
                wrap_u: wrap_of(self.u()?)?,
                wrap_v: wrap_of(self.u()?)?,
                mag: if self.u()? == 1 {
                    TexelFilter::Nearest
                } else {
                    TexelFilter::Linear
                },
            };
            linesample::texture::check_size(w, h).ok()?;
            let n = usize::try_from(u64::from(w) * u64::from(h)).ok()?;
            if self.0.len() < n.checked_mul(12)? {
                return None;
            }
            let mut texels = Vec::with_capacity(n);
            for _ in 0..n {
                texels.push([self.f32()?, self.f32()?, self.f32()?]);
            }
            Texture::new(w, h, texels, sampler).ok()
        }
    }

    pub fn decode(bytes: &[u8]) -> Option<Scene> {
        let mut r = Reader(bytes.strip_prefix(MAGIC)?);
        let width = u32::try_from(r.u()?).ok()?;
        let height = u32::try_from(r.u()?).ok()?;
        let background = r.v()?;
        let cull_backfaces = r.u()? != 0;
        let camera = match r.u()? {
            0 => None,
            k => {
                let (a, b) = (r.f()?, r.f()?);
                let projection = match k {
                    1 => Projection::Perspective {
                        tan_half_fov: a,
                        near: b,
                    },
                    _ => Projection::Orthographic { half_height: a },
                };
                Some(Camera {
                    eye: r.v()?,
                    forward: r.v()?,
                    right: r.v()?,
                    up: r.v()?,
                    projection,
                    aspect: r.f()?,
                    size: (u32::try_from(r.u()?).ok()?, u32::try_from(r.u()?).ok()?),
                })
            }
        };
        let n = usize::try_from(r.u()?).ok()?;
        if r.0.len() < n.checked_mul(TRIANGLE_BYTES)? {
            return None;
        }
        let mut triangles = Vec::with_capacity(n);
        for _ in 0..n {
            let (v, colors) = ([r.v()?, r.v()?, r.v()?], [r.v()?, r.v()?, r.v()?]);
            let tag = r.u()?;
            let mut uv = [DVec2::ZERO; 3];
            for p in &mut uv {
                *p = DVec2::new(r.f()?, r.f()?);
            }
            let tex = match tag {
                0 => None,
                k => Some(TexCoords {
                    texture: u32::try_from(k - 1).ok()?,
                    uv,
                }),
            };
            triangles.push(Triangle {
                v,
                colors,
                tex,
                v_end: None,
            });
        }
        let count = usize::try_from(r.u()?).ok()?;
        // Each texture takes at least its five words and one texel.
        if r.0.len() < count.checked_mul(5 * 8 + 12)? {
            return None;
        }
        let mut textures = Vec::with_capacity(count);
        for _ in 0..count {
            textures.push(Arc::new(r.texture()?));
        }
        let refs_ok = triangles.iter().all(|t| {
            t.tex.is_none_or(|tc| {
                (tc.texture as usize) < count && tc.uv.iter().all(|p| p.is_finite())
            })
        });
        if !r.0.is_empty() || !refs_ok {
            return None;
        }
        Some(Scene {
            width,
            height,
            background,
            camera,
            cull_backfaces,
            triangles,
            textures,
        })
    }
}

/// The JSON description of a validated scene: triangles as stored (world space under a
/// camera), per-vertex colours only where they differ, and the camera as eye, target (one
/// unit along the view direction), up and field of view.
fn describe(s: &CoreScene) -> SceneDesc {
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

/// A scene from arrays already checked and converted by the Python half: `vertices` and
/// `colors` float64 (N, 3, 3), C order. Validated as the same scene in JSON would be.
#[pyfunction]
#[pyo3(signature = (vertices, colors, width, height, background, camera_json=None, cull_backfaces=false, vertices_end=None))]
#[allow(clippy::too_many_arguments)]
fn scene_from_arrays(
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
fn scene_from_json(py: Python<'_>, text: &str) -> PyResult<Scene> {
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
fn load(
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
fn builtins() -> Vec<(&'static str, &'static str)> {
    let b = linesample::builtin::BUILTINS.iter();
    b.chain(&linesample::builtin::MOVING_BUILTINS)
        .copied()
        .collect()
}

/// The method registry: (syntax, description).
#[pyfunction]
fn methods() -> Vec<(&'static str, &'static str)> {
    linesample::method::METHODS
        .iter()
        .map(|m| (m.syntax, m.about))
        .collect()
}

/// The filter request the CLI's `--filter/--sigma/--radius` make, validated.
fn filter_spec(
    py: Python<'_>,
    filter: &str,
    sigma: Option<f64>,
    radius: Option<f64>,
) -> PyResult<FilterSpec> {
    let kind: FilterKind = filter
        .parse()
        .map_err(|e| error(py, "FilterError", format!("filter: {e}")))?;
    FilterSpec::checked(kind, sigma, radius)
        .map_err(|e| error(py, "FilterError", format!("filter: {e}")))
}

/// The method the CLI's `--method/--spp/--sampler` select: `point` alone takes `spp` and
/// `sampler`; any other name is parsed by the registry.
fn method_of(
    py: Python<'_>,
    method: &str,
    spp: Option<u32>,
    sampler: Option<&str>,
) -> PyResult<Method> {
    let bad =
        |e: &dyn std::fmt::Display, what: &str| error(py, "MethodError", format!("{what}: {e}"));
    match method {
        "point" => Ok(Method::Point {
            spp: spp.unwrap_or(linesample::render::DEFAULT_SPP),
            sampler: sampler
                .unwrap_or("stratified")
                .parse()
                .map_err(|e| bad(&e, "sampler"))?,
        }),
        m => m.parse::<Method>().map_err(|e| bad(&e, "method")),
    }
}

fn engine_of(py: Python<'_>, engine: Option<&str>) -> PyResult<Option<Engine>> {
    engine
        .map(str::parse::<Engine>)
        .transpose()
        .map_err(|e| error(py, "MethodError", format!("engine: {e}")))
}

/// A rayon pool of `threads` threads for renders called from this (Python) thread, built
/// once per calling thread and count. One pool per calling thread, not one per count for the
/// whole process: two Python threads rendering with `threads=1` each shared one pool of one
/// thread, so their renders ran one after the other (measured 1.00× on an idle 2-core
/// machine; `python/bench/gil.py`). The pools go with their thread.
fn pool(threads: usize) -> Result<Arc<rayon::ThreadPool>, String> {
    thread_local! {
        static POOLS: std::cell::RefCell<HashMap<usize, Arc<rayon::ThreadPool>>> =
            Default::default();
    }
    POOLS.with(|pools| {
        if let Some(p) = pools.borrow().get(&threads) {
            return Ok(p.clone());
        }
        let p = Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| format!("cannot start {threads} threads: {e}"))?,
        );
        pools.borrow_mut().insert(threads, p.clone());
        Ok(p)
    })
}

/// The payload of the panic with which a progress callback cancels a render.
struct Cancelled;

/// Runs `job` with the GIL released, on `threads` worker threads (`None` or 0: all cores),
/// on a helper thread while this one waits; a pending signal (Ctrl-C) raises its exception
/// here and cancels the job through its progress callback within one chunk of rows.
fn run_released<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    job: impl FnOnce(Progress<'_>) -> T + Send,
) -> PyResult<T> {
    // More threads than cores are not started (`useful_threads`): the image is the same.
    let threads = threads.map(|n| {
        if n == 0 {
            0
        } else {
            linesample::render::useful_threads(n)
        }
    });
    let pool = match threads.filter(|&n| n > 0) {
        Some(n) => Some(pool(n).map_err(|e| error(py, "ArgumentError", format!("threads: {e}")))?),
        None => None,
    };
    let cancel = AtomicBool::new(false);
    let check = |_rows: u64| {
        if cancel.load(Ordering::Relaxed) {
            std::panic::resume_unwind(Box::new(Cancelled));
        }
    };
    let mut interrupt: Option<PyErr> = None;
    let outcome = py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = std::sync::mpsc::channel();
            let (job, check, pool) = (job, &check, &pool);
            s.spawn(move || {
                let run = || job(Some(check));
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match pool {
                    Some(p) => p.install(run),
                    None => run(),
                }));
                let _ = tx.send(r);
            });
            loop {
                match rx.recv_timeout(Duration::from_millis(50)) {
                    Ok(r) => return r,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if interrupt.is_none() {
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                interrupt = Some(e);
                                cancel.store(true, Ordering::Relaxed);
                            }
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                        unreachable!("the helper thread always sends its outcome")
                    }
                }
            }
        })
    });
    match (outcome, interrupt) {
        (_, Some(e)) => Err(e),
        (Ok(v), None) => Ok(v),
        (Err(p), None) => std::panic::resume_unwind(p),
    }
}

/// An image as a float32 numpy array (H, W, 3), handed over without a copy.
fn to_numpy(py: Python<'_>, image: Image) -> Bound<'_, PyArray3<f32>> {
    let (w, h) = (image.width as usize, image.height as usize);
    let flat: Vec<f32> = bytemuck::cast_vec(image.pixels);
    let a = Array::from_shape_vec((h, w, 3), flat).expect("three channels per pixel");
    PyArray3::from_owned_array(py, a)
}

/// An image from a float32 C-order array (H, W, 3) (checked by the Python half).
fn from_numpy(py: Python<'_>, a: &PyReadonlyArray3<'_, f32>) -> PyResult<Image> {
    let shape = a.shape();
    let (h, w) = (shape[0], shape[1]);
    let data = a
        .as_slice()
        .map_err(|e| error(py, "ImageError", e.to_string()))?;
    let pixels = data.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    let dim = |n: usize| u32::try_from(n).map_err(|_| error(py, "ImageError", "image too large"));
    Ok(Image {
        width: dim(w)?,
        height: dim(h)?,
        pixels,
    })
}

/// A scene prepared for one filter, to render with several methods.
#[pyclass(module = "linesample._native", frozen, name = "Frame")]
struct Frame {
    inner: Arc<CoreFrame>,
    scene: Py<Scene>,
}

/// Prepares `scene` for the filter the CLI's `--filter/--sigma/--radius` name.
#[pyfunction]
#[pyo3(signature = (scene, filter="gaussian", sigma=None, radius=None))]
fn prepare(
    py: Python<'_>,
    scene: Py<Scene>,
    filter: &str,
    sigma: Option<f64>,
    radius: Option<f64>,
) -> PyResult<Frame> {
    let spec = filter_spec(py, filter, sigma, radius)?;
    let s = scene.get().inner.clone();
    let frame = run_released(py, None, move |_| CoreFrame::new(&s, &spec))?
        .map_err(|e| error(py, "FilterError", format!("filter: {e}")))?;
    Ok(Frame {
        inner: Arc::new(frame),
        scene,
    })
}

#[pymethods]
impl Frame {
    /// Renders the frame with a method; see `linesample.render`.
    #[pyo3(signature = (method="line", spp=None, sampler=None, seed=0, engine=None, threads=None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        method: &str,
        spp: Option<u32>,
        sampler: Option<&str>,
        seed: u64,
        engine: Option<&str>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let options = RenderOptions {
            method: method_of(py, method, spp, sampler)?,
            filter: *self.inner.filter_spec(),
            seed,
            engine: engine_of(py, engine)?,
            max_pieces: None,
        };
        let frame = self.inner.clone();
        let image = run_released(py, threads, move |p| {
            linesample::render_frame(&frame, &options, p)
        })?
        .map_err(|e| render_error(py, e))?;
        Ok(to_numpy(py, image))
    }

    /// The rows of `method`'s unit of work on its engine: `render_rows` windows start and
    /// end on multiples of it (or at the last row).
    #[pyo3(signature = (method="line", spp=None, sampler=None, engine=None))]
    fn chunk_rows(
        &self,
        py: Python<'_>,
        method: &str,
        spp: Option<u32>,
        sampler: Option<&str>,
        engine: Option<&str>,
    ) -> PyResult<u32> {
        let method = method_of(py, method, spp, sampler)?;
        let engine = engine_of(py, engine)?;
        linesample::Renderer::new(&self.inner, method, engine, 0)
            .map(|r| r.chunk_rows())
            .map_err(|e| render_error(py, e.into()))
    }

    /// Renders the rows `start..stop` only: those rows of `render`'s image, bit for bit.
    #[pyo3(signature = (start, stop, method="line", spp=None, sampler=None, seed=0, engine=None, threads=None))]
    fn render_rows<'py>(
        &self,
        py: Python<'py>,
        start: u32,
        stop: u32,
        method: &str,
        spp: Option<u32>,
        sampler: Option<&str>,
        seed: u64,
        engine: Option<&str>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray3<f32>>> {
        let method = method_of(py, method, spp, sampler)?;
        let engine = engine_of(py, engine)?;
        let frame = self.inner.clone();
        let r = linesample::Renderer::new(&frame, method, engine, seed)
            .map_err(|e| render_error(py, e.into()))?;
        let (c, h) = (r.chunk_rows(), frame.height());
        if !(start < stop && stop <= h && start % c == 0 && (stop % c == 0 || stop == h)) {
            return Err(error(
                py,
                "ArgumentError",
                format!(
                    "rows {start}..{stop}: must be whole chunks of {c} rows within the image's {h}"
                ),
            ));
        }
        drop(r);
        let image = run_released(py, threads, move |p| {
            linesample::Renderer::new(&frame, method, engine, seed)
                .map(|r| r.render_rows(start..stop, p))
        })?
        .map_err(|e| render_error(py, e.into()))?;
        Ok(to_numpy(py, image))
    }

    /// The scene this frame was prepared from.
    #[getter]
    fn scene(&self, py: Python<'_>) -> Py<Scene> {
        self.scene.clone_ref(py)
    }

    /// The filter, described.
    #[getter]
    fn filter(&self) -> String {
        self.inner.filter().describe()
    }

    /// The filter's radius in pixels.
    #[getter]
    fn radius(&self) -> f64 {
        self.inner.filter().radius()
    }

    /// Image width.
    #[getter]
    fn width(&self) -> u32 {
        self.inner.width()
    }

    /// Image height.
    #[getter]
    fn height(&self) -> u32 {
        self.inner.height()
    }

    fn __repr__(&self) -> String {
        format!(
            "<linesample.Frame {}×{}, {}>",
            self.inner.width(),
            self.inner.height(),
            self.inner.filter().describe()
        )
    }
}

/// Writes an image as the CLI does (PNG 8-bit sRGB or EXR f32 by extension, atomically).
#[pyfunction]
fn save(
    py: Python<'_>,
    path: std::path::PathBuf,
    image: PyReadonlyArray3<'_, f32>,
) -> PyResult<()> {
    let image = from_numpy(py, &image)?;
    py.detach(|| {
        let format = linesample_io::Format::from_path(&path)?;
        linesample_io::check_writable(&path)?;
        linesample_io::write_image(&image, &path, format)
    })
    .map_err(|e| error(py, "FormatError", e.to_string()))
}

/// The bytes of the PNG that `save` writes.
#[pyfunction]
fn png_bytes<'py>(
    py: Python<'py>,
    image: PyReadonlyArray3<'_, f32>,
) -> PyResult<Bound<'py, PyBytes>> {
    let image = from_numpy(py, &image)?;
    let bytes =
        linesample_io::png_bytes(&image).map_err(|e| error(py, "FormatError", e.to_string()))?;
    Ok(PyBytes::new(py, &bytes))
}

/// Reads an RGB OpenEXR file (as `save` writes) into a float32 (H, W, 3) array.
#[pyfunction]
fn read_exr(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Bound<'_, PyArray3<f32>>> {
    use exr::prelude::*;
    let img = py
        .detach(|| {
            read_first_rgba_layer_from_file(
                &path,
                |size, _| (size.width(), vec![[0f32; 3]; size.area()], size.height()),
                |px: &mut (usize, Vec<[f32; 3]>, usize),
                 pos,
                 (r, g, b, _a): (f32, f32, f32, f32)| {
                    let w = px.0;
                    px.1[pos.y() * w + pos.x()] = [r, g, b];
                },
            )
        })
        .map_err(|e| {
            error(
                py,
                "FormatError",
                format!("cannot read {}: {e}", path.display()),
            )
        })?;
    let (w, pixels, h) = img.layer_data.channel_data.pixels;
    Ok(to_numpy(
        py,
        linesample::Image {
            width: w as u32,
            height: h as u32,
            pixels,
        },
    ))
}

/// One metric of `test` against `reference`: rmse, psnr, ssim, flip, mean_abs, max_abs.
#[pyfunction]
#[pyo3(signature = (name, test, reference, ppd=None))]
fn metric(
    py: Python<'_>,
    name: &str,
    test: PyReadonlyArray3<'_, f32>,
    reference: PyReadonlyArray3<'_, f32>,
    ppd: Option<f64>,
) -> PyResult<f64> {
    let (a, b) = (from_numpy(py, &test)?, from_numpy(py, &reference)?);
    let ppd = ppd.unwrap_or(metrics::DEFAULT_PIXELS_PER_DEGREE);
    py.detach(|| match name {
        "rmse" => metrics::rmse(&a, &b),
        "psnr" => metrics::psnr(&a, &b),
        "ssim" => metrics::ssim(&a, &b),
        "flip" => metrics::flip(&a, &b, ppd),
        "mean_abs" => metrics::mean_abs_error(&a, &b),
        _ => metrics::max_abs_error(&a, &b),
    })
    .map_err(|e| error(py, "ImageError", e.to_string()))
}

/// A per-pixel map of `test` against `reference`: abs (largest channel difference), flip or
/// ssim (the SSIM map is smaller by the window: its (height, width) come with it).
#[pyfunction]
#[pyo3(signature = (name, test, reference, ppd=None))]
fn metric_map<'py>(
    py: Python<'py>,
    name: &str,
    test: PyReadonlyArray3<'_, f32>,
    reference: PyReadonlyArray3<'_, f32>,
    ppd: Option<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (a, b) = (from_numpy(py, &test)?, from_numpy(py, &reference)?);
    let ppd = ppd.unwrap_or(metrics::DEFAULT_PIXELS_PER_DEGREE);
    let (w, h, values) = py
        .detach(|| match name {
            "abs" => metrics::abs_error_map(&a, &b).map(|v| (a.width, a.height, v)),
            "flip" => metrics::flip_map(&a, &b, ppd).map(|v| (a.width, a.height, v)),
            _ => metrics::ssim::ssim_map(&a, &b),
        })
        .map_err(|e| error(py, "ImageError", e.to_string()))?;
    let arr = Array::from_shape_vec((h as usize, w as usize), values)
        .map_err(|e| error(py, "ImageError", e.to_string()))?;
    Ok(PyArray2::from_owned_array(py, arr))
}

/// A heat map (linear RGB float32 image) of a 2D float64 map: values / scale through a
/// colour map (viridis or heat).
#[pyfunction]
fn heatmap<'py>(
    py: Python<'py>,
    values: numpy::PyReadonlyArray2<'_, f64>,
    scale: f64,
    colormap: &str,
) -> PyResult<Bound<'py, PyArray3<f32>>> {
    let map = match colormap {
        "viridis" => Colormap::Viridis,
        "heat" => Colormap::Heat,
        m => {
            return Err(error(
                py,
                "ArgumentError",
                format!("colormap: '{m}' is not a colour map (expected viridis or heat)"),
            ))
        }
    };
    let shape = values.shape();
    let (h, w) = (shape[0] as u32, shape[1] as u32);
    let data = values
        .as_slice()
        .map_err(|e| error(py, "ImageError", e.to_string()))?;
    let img =
        metrics::heatmap(data, w, h, scale, map).map_err(|e| error(py, "ArgumentError", e))?;
    Ok(to_numpy(py, img))
}

/// Two float64 2D arrays.
type ArrayPair<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// Fig. 4's edge study: the value of pixel (1, 1) of a 3×3 edge scene by `method` and by
/// `reference` at every angle and distance; returns two float64 arrays (angles, distances).
#[pyfunction]
#[pyo3(signature = (angles, distances, method="line", reference="analytic", filter="gaussian",
    sigma=None, radius=None, seed=0))]
fn edge_study<'py>(
    py: Python<'py>,
    angles: Vec<f64>,
    distances: Vec<f64>,
    method: &str,
    reference: &str,
    filter: &str,
    sigma: Option<f64>,
    radius: Option<f64>,
    seed: u64,
) -> PyResult<ArrayPair<'py>> {
    let spec = filter_spec(py, filter, sigma, radius)?;
    let opts = |m: &str| -> PyResult<RenderOptions> {
        Ok(RenderOptions {
            method: method_of(py, m, None, None)?,
            filter: spec,
            seed,
            engine: None,
            max_pieces: None,
        })
    };
    let (line, refr) = (opts(method)?, opts(reference)?);
    let points = run_released(py, None, |_| {
        linesample::study::edge_study(&angles, &distances, &line, &refr)
    })?
    .map_err(|e| render_error(py, e))?;
    let shape = (angles.len(), distances.len());
    let l = Array::from_shape_vec(shape, points.iter().map(|p| p.line).collect());
    let r = Array::from_shape_vec(shape, points.iter().map(|p| p.reference).collect());
    match (l, r) {
        (Ok(l), Ok(r)) => Ok((
            PyArray2::from_owned_array(py, l),
            PyArray2::from_owned_array(py, r),
        )),
        _ => Err(error(py, "ArgumentError", "edge study: no points")),
    }
}

/// Distances through a filter of radius `r` and past it, in steps of `step`.
#[pyfunction]
fn distances_through<'py>(
    py: Python<'py>,
    r: f64,
    step: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    if !(r.is_finite() && r > 0.0 && step.is_finite() && step > 0.0) {
        return Err(error(
            py,
            "ArgumentError",
            "radius and step must be positive and finite",
        ));
    }
    Ok(PyArray1::from_vec(
        py,
        linesample::study::distances_through(r, step),
    ))
}

/// An animation: a base scene moved frame by frame.
#[pyclass(module = "linesample._native", frozen, name = "Animation")]
struct Animation {
    inner: Arc<CoreAnimation>,
    json: String,
    /// Whether the base scene loads mesh files (then the JSON alone does not rebuild it).
    meshes: bool,
}

/// Loads `builtin:NAME` or an animation file, as `linesample animate` does.
#[pyfunction]
#[pyo3(signature = (spec, frames=None, width=None, height=None, angle=None, step=None, count=None))]
fn load_animation(
    py: Python<'_>,
    spec: &str,
    frames: Option<u32>,
    width: Option<u32>,
    height: Option<u32>,
    angle: Option<f64>,
    step: Option<f64>,
    count: Option<u32>,
) -> PyResult<(Animation, Vec<String>)> {
    let request = AnimationOptions {
        frames,
        width,
        height,
        angle,
        step,
        count,
    };
    let mut warnings = vec![];
    let (anim, desc) = source::load_animation(spec, &request, |w| warnings.push(w.to_string()))
        .map_err(|e| match e {
            source::AnimationSourceError::Read { .. } | source::AnimationSourceError::Mesh(_) => {
                error(py, "FormatError", e.to_string())
            }
            e => scene_error(py, e),
        })?;
    let meshes = desc.scene.as_ref().is_some_and(|s| !s.meshes.is_empty());
    Ok((
        Animation {
            inner: Arc::new(anim),
            json: desc.to_json(),
            meshes,
        },
        warnings,
    ))
}

#[pymethods]
impl Animation {
    /// The number of frames.
    #[getter]
    fn frames(&self) -> u32 {
        self.inner.frames()
    }

    fn __len__(&self) -> usize {
        self.inner.frames() as usize
    }

    /// The scene of frame `i` (0-based; negative counts from the end).
    fn frame(&self, py: Python<'_>, i: i64) -> PyResult<Scene> {
        let n = self.inner.frames() as i64;
        let k = if i < 0 { i + n } else { i };
        if !(0..n).contains(&k) {
            return Err(error(
                py,
                "ArgumentError",
                format!("frame {i} out of range (the animation has {n} frames)"),
            ));
        }
        Ok(Scene::new(self.inner.frame(k as u32)))
    }

    /// The base scene.
    #[getter]
    fn base(&self) -> Scene {
        Scene::new(self.inner.base().clone())
    }

    /// The animation's description as JSON.
    fn to_json(&self) -> String {
        self.json.clone()
    }

    /// The same animation with each frame blurred over a shutter of `fraction` of the frame
    /// interval, centred on the frame's time (`animate --shutter`; `docs/motion-blur.md`).
    fn with_shutter(&self, py: Python<'_>, fraction: f64) -> PyResult<Animation> {
        let anim = (*self.inner)
            .clone()
            .with_shutter(fraction)
            .map_err(|e| scene_error(py, e))?;
        Ok(Animation {
            inner: Arc::new(anim),
            json: self.json.clone(),
            meshes: self.meshes,
        })
    }

    /// The shutter, a fraction of the frame interval, or None (no motion blur).
    #[getter]
    fn shutter(&self) -> Option<f64> {
        self.inner.shutter()
    }

    /// The animation from its JSON description (no mesh files), with a shutter if given.
    #[staticmethod]
    #[pyo3(signature = (text, shutter=None))]
    fn from_json(py: Python<'_>, text: &str, shutter: Option<f64>) -> PyResult<Animation> {
        let desc = linesample::animation::AnimationDesc::from_json(text)
            .map_err(|e| scene_error(py, e))?;
        let meshes = desc.scene.as_ref().is_some_and(|s| !s.meshes.is_empty());
        let mut anim = desc.validate().map_err(|e| scene_error(py, e))?;
        if let Some(f) = shutter {
            anim = anim.with_shutter(f).map_err(|e| scene_error(py, e))?;
        }
        Ok(Animation {
            inner: Arc::new(anim),
            json: text.to_string(),
            meshes,
        })
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        if self.meshes {
            return Err(error(
                py,
                "ArgumentError",
                "an animation whose base scene loads mesh files cannot be pickled (load it \
                 on each worker instead)",
            ));
        }
        let from_json = py.get_type::<Animation>().getattr("from_json")?;
        (from_json, (self.json.clone(), self.inner.shutter()))
            .into_pyobject(py)
            .map(|t| t.into_any())
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        match other.cast::<Animation>() {
            Ok(o) => *self.inner == *o.get().inner,
            Err(_) => false,
        }
    }

    fn __repr__(&self) -> String {
        let b = self.inner.base();
        format!(
            "<linesample.Animation {} frames, {}×{}>",
            self.inner.frames(),
            b.width,
            b.height
        )
    }
}

/// Seconds the Rust library takes to render `scene` with `method`, timed inside Rust (GIL
/// released, no Python in between; the image is freed after the clock stops): with
/// `prepared`, `linesample::render_frame` on a frame prepared beforehand (untimed), else
/// `linesample::render` (frame and render). For the call-overhead benchmark
/// (`python/bench/gil.py`).
#[pyfunction]
#[pyo3(signature = (scene, method="line", prepared=false, threads=None))]
fn rust_render_seconds(
    py: Python<'_>,
    scene: &Scene,
    method: &str,
    prepared: bool,
    threads: Option<usize>,
) -> PyResult<f64> {
    let options = RenderOptions {
        method: method_of(py, method, None, None)?,
        ..RenderOptions::default()
    };
    let s = scene.inner.clone();
    let (elapsed, result) = run_released(py, threads, move |_| {
        let frame = match prepared {
            true => match CoreFrame::new(&s, &options.filter) {
                Ok(f) => Some(f),
                Err(e) => return (0.0, Err(e.into())),
            },
            false => None,
        };
        let t = std::time::Instant::now();
        let r = match &frame {
            Some(f) => linesample::render_frame(f, &options, None),
            None => linesample::render(&s, &options, None),
        };
        let elapsed = t.elapsed().as_secs_f64();
        (elapsed, r.map(drop))
    })?;
    result.map_err(|e| render_error(py, e))?;
    Ok(elapsed)
}

/// The `linesample._native` module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scene>()?;
    m.add_class::<Frame>()?;
    m.add_class::<Animation>()?;
    m.add_function(wrap_pyfunction!(scene_from_arrays, m)?)?;
    m.add_function(wrap_pyfunction!(scene_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(builtins, m)?)?;
    m.add_function(wrap_pyfunction!(methods, m)?)?;
    m.add_function(wrap_pyfunction!(prepare, m)?)?;
    m.add_function(wrap_pyfunction!(save, m)?)?;
    m.add_function(wrap_pyfunction!(png_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(read_exr, m)?)?;
    m.add_function(wrap_pyfunction!(metric, m)?)?;
    m.add_function(wrap_pyfunction!(metric_map, m)?)?;
    m.add_function(wrap_pyfunction!(heatmap, m)?)?;
    m.add_function(wrap_pyfunction!(edge_study, m)?)?;
    m.add_function(wrap_pyfunction!(distances_through, m)?)?;
    m.add_function(wrap_pyfunction!(load_animation, m)?)?;
    m.add_function(wrap_pyfunction!(rust_render_seconds, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // The largest image side, for the package's own checks (the core's limit).
    m.add("MAX_SIDE", linesample::scene::MAX_SIDE)?;
    m.add("MAX_SPP", linesample::method::point::MAX_SPP)?;
    Ok(())
}
