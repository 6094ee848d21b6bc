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

mod animation;
mod errors;
mod frame;
mod io;
mod loading;
mod metrics;
mod render;
mod scene;
mod wire;

use animation::{load_animation, rust_render_seconds, Animation};
use frame::{prepare, Frame};
use io::{png_bytes, read_exr, save};
use loading::{builtins, load, methods, scene_from_arrays, scene_from_json};
use metrics::{distances_through, edge_study, heatmap, metric, metric_map};
use pyo3::prelude::*;
use scene::Scene;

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
