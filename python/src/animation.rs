//! `Animation`: a base scene moved frame by frame, and the render-time benchmark's entry.

use crate::errors::{error, render_error, scene_error};
use crate::render::{method_of, run_released};
use crate::scene::Scene;
use linesample::animation::{Animation as CoreAnimation, AnimationOptions};
use linesample::{Frame as CoreFrame, RenderOptions};
use linesample_mesh::source::{self};

use pyo3::prelude::*;
use std::sync::Arc;

/// An animation: a base scene moved frame by frame.
#[pyclass(module = "linesample._native", frozen, name = "Animation")]
pub(crate) struct Animation {
    pub(crate) inner: Arc<CoreAnimation>,
    pub(crate) json: String,
    /// Whether the base scene loads mesh files (then the JSON alone does not rebuild it).
    pub(crate) meshes: bool,
}

/// Loads `builtin:NAME` or an animation file, as `linesample animate` does.
#[pyfunction]
#[pyo3(signature = (spec, frames=None, width=None, height=None, angle=None, step=None, count=None))]
pub(crate) fn load_animation(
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
pub(crate) fn rust_render_seconds(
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
