//! Images out and in: PNG and EXR as the CLI writes them.

use crate::errors::error;
use crate::render::{from_numpy, to_numpy};
use numpy::{PyArray3, PyReadonlyArray3};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// Writes an image as the CLI does (PNG 8-bit sRGB or EXR f32 by extension, atomically).
#[pyfunction]
pub(crate) fn save(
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
pub(crate) fn png_bytes<'py>(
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
pub(crate) fn read_exr(
    py: Python<'_>,
    path: std::path::PathBuf,
) -> PyResult<Bound<'_, PyArray3<f32>>> {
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
