//! The library's errors, one type per concern, and [`Error`], which holds any of them.
//!
//! Every message is the text the CLI prints after `error: `, with the place named: the
//! JSON line and column, the field path (`triangles[3].v[1]`), the option or the method.
//! This module is the bottom layer: it imports nothing from the crate, so every layer can
//! return its errors (a filter's own error, [`crate::filter::FilterError`], lives with the
//! filters, which are as low).

pub use crate::filter::FilterError;

/// A scene that could not be read or is invalid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The text is not valid JSON for the scene format.
    #[error("line {line}, column {column}: {message}")]
    Json {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde_json reported.
        message: String,
    },
    /// A field holds a bad value.
    #[error("{field}: {message}")]
    Invalid {
        /// Path of the field, e.g. `triangles[3].v[1]`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

/// A method that cannot be parsed, or cannot run as asked.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MethodError {
    /// No method has this name.
    #[error("unknown method '{0}' (expected {expected})", expected = METHOD_NAMES)]
    Unknown(String),
    /// The method's parameters are malformed or out of range (`point:0`).
    #[error("method '{method}': {message}")]
    Parameters {
        /// The method as written.
        method: String,
        /// What is wrong with it.
        message: String,
    },
    /// `point` with a sample count out of range.
    #[error("point: samples per pixel must be in 1..={max}, got {spp}")]
    SamplesPerPixel {
        /// The count asked for.
        spp: u32,
        /// The largest accepted.
        max: u32,
    },
    /// No point pattern has this name.
    #[error("unknown sampler '{0}' (expected stratified, random or grid)")]
    UnknownSampler(String),
    /// No engine has this name.
    #[error("unknown engine '{0}' (expected {expected})", expected = ENGINE_NAMES)]
    UnknownEngine(String),
    /// The method needs a radially symmetric filter and was given another.
    #[error("{method} needs a radially symmetric filter (gaussian); {filter} is separable")]
    NeedsRadialFilter {
        /// The method's name.
        method: String,
        /// The filter, described.
        filter: String,
    },
    /// The method does not run on this engine.
    #[error("{method} does not run on the {engine} engine (it runs on: {supported})")]
    Engine {
        /// The method's name.
        method: String,
        /// The engine asked for.
        engine: &'static str,
        /// The engines that run it, comma-separated.
        supported: String,
    },
    /// A piece cap was asked of an engine that does not keep pieces per sample.
    #[error(
        "{method} on the {engine} engine resolves whole rows at once, so a cap on the pieces \
         of one sample cannot apply there (a capped render runs on the pixel engine)"
    )]
    CapEngine {
        /// The method's name.
        method: String,
        /// The engine asked for.
        engine: &'static str,
    },
    /// The scene moves and the method does not render motion blur (issue 31).
    #[error(
        "the scene moves (some triangle has `v_end`) and {method} does not render motion blur \
         yet; these do: {supported}"
    )]
    Motion {
        /// The method's name.
        method: String,
        /// The methods that render moving scenes, comma-separated.
        supported: &'static str,
    },
    /// The scene moves and the engine asked for does not render motion blur.
    #[error(
        "the scene moves and {method} renders motion blur on the {supported} engine, not on \
         the {engine} engine"
    )]
    MotionEngine {
        /// The method's name.
        method: String,
        /// The engine asked for.
        engine: &'static str,
        /// The engine that renders it on moving scenes.
        supported: &'static str,
    },
    /// A piece cap on a moving scene.
    #[error(
        "the scene moves and a cap on the pieces per sample does not apply to motion blur yet"
    )]
    MotionCap,
}

/// The method names as [`MethodError::Unknown`] lists them (the registry, `crate::method`,
/// is a layer above; a test there checks that they agree).
pub(crate) const METHOD_NAMES: &str =
    "line, line:corrected, line:hybrid, regular, analytic, point or point:SPP[:SAMPLER]";

/// The engine names as [`MethodError::UnknownEngine`] lists them (`crate::engine::Engine::ALL`
/// is a layer above; a test there checks that they agree: the list once left out `subrows`).
pub(crate) const ENGINE_NAMES: &str = "scanline, subrows, bands or pixel";

/// Why a render could not start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// The filter parameters are invalid.
    #[error("filter: {0}")]
    Filter(#[from] FilterError),
    /// The method's parameters are invalid, or it cannot run with this filter or engine.
    #[error("method: {0}")]
    Method(#[from] MethodError),
    /// The options name another filter than the frame was prepared for.
    #[error("the options' filter is not the one the frame was prepared for")]
    FilterMismatch,
}

/// A built-in scene or animation that cannot be generated as asked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BuiltinError {
    /// No built-in has this name.
    #[error("unknown built-in {what} '{name}' (expected one of: {expected})")]
    Unknown {
        /// `scene` or `animation`.
        what: &'static str,
        /// The name asked for.
        name: String,
        /// The names there are, comma-separated.
        expected: String,
    },
    /// A shaping parameter that must be finite is not; names the options as every front end
    /// calls them (`angle and offset`, `step`).
    #[error("{0} must be finite")]
    NotFinite(&'static str),
    /// A size override is out of range (checked before generating).
    #[error("{0}")]
    Size(String),
    /// A count below the scene's minimum (every built-in that reads `count` refuses one the
    /// same way).
    #[error(
        "built-in scene '{name}': count is {meaning} and must be at least {min} (got {count})"
    )]
    Count {
        /// The built-in's name.
        name: String,
        /// What the count means for this scene ("spikes", "the cell size in pixels").
        meaning: &'static str,
        /// The smallest count it takes.
        min: u32,
        /// The count asked for.
        count: u32,
    },
    /// The scene would have more triangles than a scene may (checked before generating).
    #[error(
        "built-in scene '{name}' would have {count:.0} triangles, more than the limit of {max}"
    )]
    TooManyTriangles {
        /// The built-in's name.
        name: String,
        /// How many it would have.
        count: f64,
        /// The limit, [`crate::scene::MAX_TRIANGLES`].
        max: usize,
    },
}

/// Any error of the library, for front ends that handle them in one place; each variant
/// keeps its own type so that a caller can tell a bad scene from a bad filter.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// A scene that cannot be read or is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// An invalid filter request.
    #[error(transparent)]
    Filter(#[from] FilterError),
    /// A method that cannot be parsed or run as asked.
    #[error(transparent)]
    Method(#[from] MethodError),
    /// A render that could not start.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A built-in that cannot be generated.
    #[error(transparent)]
    Builtin(#[from] BuiltinError),
}
