//! The front door of the library: render a [`Scene`] with a [`Method`].
//!
//! [`render`] is the one-call form: it prepares a [`Frame`] and binds the method to its
//! engine ([`Renderer`]). To render one scene with several methods, prepare the frame once
//! and call [`render_frame`] (or [`Renderer`] directly) for each.

use crate::engine::{Engine, Progress, Renderer};
use crate::error::RenderError;
use crate::film::Image;
use crate::filter::FilterSpec;
use crate::frame::Frame;
use crate::method::Method;
use crate::scene::Scene;

pub use crate::method::DEFAULT_SPP;

/// Everything that selects how a scene is rendered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Method.
    pub method: Method,
    /// Filter (ignored by `regular`).
    pub filter: FilterSpec,
    /// Seed of the stochastic methods (`point`); the image is a function of it.
    pub seed: u64,
    /// Engine; `None` for the method's fastest ([`Engine::default_for`]).
    pub engine: Option<Engine>,
}

impl Default for RenderOptions {
    /// Line sampling with the paper's filter, on its default engine.
    fn default() -> Self {
        RenderOptions {
            method: Method::Line,
            filter: FilterSpec::default(),
            seed: 0,
            engine: None,
        }
    }
}

/// Renders `scene`. `progress`, if given, is called with the number of rows finished since
/// its last call (from any thread). Everything is checked before any work: the filter, the
/// method's parameters, and that the engine runs the method with this filter.
pub fn render(
    scene: &Scene,
    options: &RenderOptions,
    progress: Progress<'_>,
) -> Result<Image, RenderError> {
    let frame = Frame::new(scene, &options.filter)?;
    render_frame(&frame, options, progress)
}

/// Renders a prepared frame with `options` (whose filter must be the frame's: a frame is set
/// up for one filter).
pub fn render_frame(
    frame: &Frame,
    options: &RenderOptions,
    progress: Progress<'_>,
) -> Result<Image, RenderError> {
    if options.filter != *frame.filter_spec() {
        return Err(RenderError::FilterMismatch);
    }
    let renderer = Renderer::new(frame, options.method, options.engine, options.seed)?;
    Ok(renderer.render(progress))
}
