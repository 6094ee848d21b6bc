//! The exceptions this module raises: the classes of `linesample.errors`, by name.

use linesample_mesh::source::{self};
use pyo3::prelude::*;
use pyo3::types::PyType;

/// The exception `class` of `linesample.errors` with `message`.
pub(crate) fn error(py: Python<'_>, class: &str, message: impl Into<String>) -> PyErr {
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

pub(crate) fn scene_error(py: Python<'_>, m: impl ToString) -> PyErr {
    error(py, "SceneError", m.to_string())
}

/// A source error: a file that cannot be read or parsed is a `FormatError` (an `OSError`),
/// anything else about the scene a `SceneError`.
pub(crate) fn source_error(py: Python<'_>, e: source::SourceError) -> PyErr {
    match e {
        source::SourceError::File(_) => error(py, "FormatError", e.to_string()),
        e => scene_error(py, e),
    }
}

pub(crate) fn render_error(py: Python<'_>, e: linesample::RenderError) -> PyErr {
    use linesample::RenderError as E;
    let class = match e {
        E::Filter(_) | E::FilterMismatch => "FilterError",
        E::Method(_) => "MethodError",
    };
    error(py, class, e.to_string())
}
