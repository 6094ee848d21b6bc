//! The metrics, error maps, heat maps and the edge study.

use crate::errors::{error, render_error};
use crate::render::{filter_spec, from_numpy, method_of, run_released, to_numpy};
use linesample::metrics::{self, Colormap};
use linesample::RenderOptions;
use numpy::ndarray::Array;
use numpy::{PyArray1, PyArray2, PyArray3, PyReadonlyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;

/// One metric of `test` against `reference`: rmse, psnr, ssim, flip, mean_abs, max_abs.
#[pyfunction]
#[pyo3(signature = (name, test, reference, ppd=None))]
pub(crate) fn metric(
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
pub(crate) fn metric_map<'py>(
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
pub(crate) fn heatmap<'py>(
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
pub(crate) fn edge_study<'py>(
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
pub(crate) fn distances_through<'py>(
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
