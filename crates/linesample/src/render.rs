//! The front door of the library: render a [`Scene`] with a [`Method`].
//!
//! [`render`] is the one-call form: it prepares a [`Frame`] and binds the method to its
//! engine ([`Renderer`]). To render one scene with several methods, prepare the frame once
//! and call [`render_frame`] (or [`Renderer`] directly) for each.
//!
//! [`render_bands`] renders an image larger than memory: it hands the rows over in bands as
//! they finish (to a streaming file writer, `linesample_io::write_streamed`), holding
//! `O(width × band)` pixels instead of the image, with the same pixels as [`render`].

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

/// Rows per band of a streamed render ([`render_bands`]) of an image `width` pixels wide:
/// about [`BAND_BYTES`] of linear pixels (12 bytes each), rounded down to a multiple of 64
/// rows and at least 64. Every engine's chunk (strips, point bands, rows) divides 64, so each
/// band is then one window of whole chunks, handed over without a copy, and holds several
/// chunks for the threads to share.
pub fn band_rows_for(width: u32) -> u32 {
    let rows = BAND_BYTES / (12 * width.max(1) as u64);
    (rows / 64 * 64).clamp(64, u32::MAX as u64 / 64 * 64) as u32
}

/// The pixel bytes a band of a streamed render aims at ([`band_rows_for`]): small beside any
/// image worth streaming, large enough that per-band overheads (each window of rows re-bins
/// the triangles it meets) stay small.
pub const BAND_BYTES: u64 = 32 << 20;

/// Why a banded render ([`render_bands`]) stopped.
#[derive(Debug, thiserror::Error)]
pub enum BandsError<E> {
    /// The options were refused before any work.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The sink failed (the first error it returned; no further rows were computed).
    #[error(transparent)]
    Sink(E),
}

/// Renders `scene` in bands of `band_rows` rows, top to bottom, and hands each finished band
/// to `sink` (its rows `j0..j1` and its `width × (j1 − j0)` pixels): the same pixels, bit
/// for bit, as [`render`]'s image, wherever the bands are cut (see
/// [`Renderer::render_bands`]), with memory for `O(width × band_rows)` pixels instead of the
/// image. Everything is checked before any work, as for [`render`].
pub fn render_bands<E>(
    scene: &Scene,
    options: &RenderOptions,
    band_rows: u32,
    progress: Progress<'_>,
    sink: impl FnMut(std::ops::Range<u32>, &[[f32; 3]]) -> Result<(), E>,
) -> Result<(), BandsError<E>> {
    let frame = Frame::new(scene, &options.filter).map_err(RenderError::from)?;
    render_frame_bands(&frame, options, band_rows, progress, sink)
}

/// [`render_bands`] of a prepared frame (whose filter must be `options`' filter).
pub fn render_frame_bands<E>(
    frame: &Frame,
    options: &RenderOptions,
    band_rows: u32,
    progress: Progress<'_>,
    sink: impl FnMut(std::ops::Range<u32>, &[[f32; 3]]) -> Result<(), E>,
) -> Result<(), BandsError<E>> {
    if options.filter != *frame.filter_spec() {
        return Err(RenderError::FilterMismatch.into());
    }
    let renderer = Renderer::new(frame, options.method, options.engine, options.seed)
        .map_err(RenderError::from)?;
    renderer
        .render_bands(band_rows, progress, sink)
        .map_err(BandsError::Sink)
}

/// The worker threads a pool for renders should have when `requested` are asked for: at most
/// the machine's ([`std::thread::available_parallelism`], 1 if unknown). Every render gives
/// the same image at any thread count, so threads beyond the cores only cost: each one a
/// stack and a share of every frame's per-thread scratch, and 5 000 of them on a 256² image
/// ran for minutes (issue 33). Front ends start this many and say so when it is fewer.
pub fn useful_threads(requested: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    requested.clamp(1, cores.max(1))
}

#[cfg(test)]
mod thread_tests {
    use crate::render::useful_threads;

    #[test]
    fn thread_counts_are_clamped_to_the_machine() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        assert_eq!(useful_threads(5000), cores);
        assert_eq!(useful_threads(1), 1);
        assert_eq!(useful_threads(0), 1);
        assert_eq!(useful_threads(cores), cores);
    }
}
