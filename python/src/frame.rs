//! `Frame`: a scene prepared for one filter, rendered whole or by rows.

use crate::errors::{error, render_error};
use crate::render::{engine_of, filter_spec, method_of, run_released, to_numpy};
use crate::scene::Scene;
use linesample::{Frame as CoreFrame, RenderOptions};
use numpy::PyArray3;
use pyo3::prelude::*;
use std::sync::Arc;

/// A scene prepared for one filter, to render with several methods.
#[pyclass(module = "linesample._native", frozen, name = "Frame")]
pub(crate) struct Frame {
    pub(crate) inner: Arc<CoreFrame>,
    pub(crate) scene: Py<Scene>,
}

/// Prepares `scene` for the filter the CLI's `--filter/--sigma/--radius` name.
#[pyfunction]
#[pyo3(signature = (scene, filter="gaussian", sigma=None, radius=None))]
pub(crate) fn prepare(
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
