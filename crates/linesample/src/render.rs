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
use crate::error::{MethodError, RenderError};
use crate::film::Image;
use crate::filter::FilterSpec;
use crate::frame::{Frame, MemoryEstimate};
use crate::method::Method;
use crate::scene::Scene;
use crate::visibility::cap::PieceCap;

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
    /// The most pieces one sample keeps ([`crate::visibility::cap`], issue 30's bounded
    /// memory per sample); `None`, the default, keeps all (the exact methods).
    pub max_pieces: Option<PieceCap>,
}

impl Default for RenderOptions {
    /// Line sampling with the paper's filter, on its default engine.
    fn default() -> Self {
        RenderOptions {
            method: Method::Line,
            filter: FilterSpec::default(),
            seed: 0,
            engine: None,
            max_pieces: None,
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
    Ok(renderer_for(frame, options)?.render(progress))
}

/// The renderer of `options` over `frame` (checked as [`Renderer::with_cap`] checks).
fn renderer_for<'f>(
    frame: &'f Frame,
    options: &RenderOptions,
) -> Result<Renderer<'f>, MethodError> {
    Renderer::with_cap(
        frame,
        options.method,
        options.engine,
        options.seed,
        options.max_pieces,
    )
}

/// What a render of `scene` with `options` will hold in memory at the most, before anything
/// is set up: the image and the screen triangles ([`MemoryEstimate::with_lists`]) and the
/// lists the chosen engine builds ([`Engine::chosen`]; issue 30 item 4, "a budget that
/// counts everything"):
/// - the **scanline** engine: the row bands of [`crate::engine::scanline::bands::BAND`] rows (20 bytes an entry and 8 while
///   binned, 8 a triangle for its band range, [`crate::frame::band_entries`] with the
///   widest reach), and for the line methods the strips' column lists (4 bytes an entry and
///   8 while binned);
/// - the **pixel** and **bands** engines: the triangle grid ([`crate::frame::grid_bytes`]),
///   or where it exceeds [`crate::engine::GRID_WINDOW_BYTES`] the window of rows they build
///   it in at a time ([`crate::frame::grid_window_bytes`]);
/// - **`line:hybrid`**: its mask (two flags a pixel), the grid of its exact pixels, the cells
///   that pair its triangles (counted as another grid) and its line part's lists (on the
///   pixel engine a second grid), each grid a window's where they are windowed;
/// - the **subrows** engine: [`MemoryEstimate::of`]'s lists, the larger of both kinds.
///
/// Per-thread buffers (`O(width)` and a sample's pieces, which `max_pieces` bounds) are not
/// counted. A test renders every method under a counting allocator and checks that the
/// estimate holds what was allocated (`tests/memory_estimate.rs`).
pub fn memory_estimate(scene: &Scene, options: &RenderOptions) -> MemoryEstimate {
    use crate::frame::{band_entries, grid_window_bytes, GRID_REACH};
    let engine = Engine::chosen(options.method, options.engine, options.max_pieces);
    let n = scene.triangles.len() as u64;
    let pixels = scene.width as u64 * scene.height as u64;
    let row_bands = || {
        let band = crate::engine::scanline::bands::BAND;
        let bands = scene.height.div_ceil(band) as u64;
        band_entries(scene, band, GRID_REACH) * (20 + 8) + n * 8 + (bands + 1) * 4
    };
    let strips = || {
        let rows = crate::engine::scanline::strip_rows(scene.width);
        band_entries(scene, rows, GRID_REACH + 2.0) * (4 + 8) + n * 8
    };
    // The grid jobs' grids are built in windows of rows above the engines' budget.
    let windowed = || {
        let halo = (GRID_REACH.ceil() as u32) + crate::accel::CELL;
        let (budget, quantum) = (
            crate::engine::GRID_WINDOW_BYTES,
            crate::engine::WINDOW_QUANTUM,
        );
        grid_window_bytes(scene, budget, quantum, halo)
    };
    let (lists, mask) = match (options.method, engine) {
        (Method::LineHybrid, Engine::Pixel) => (3 * windowed(), 2 * pixels),
        (Method::LineHybrid, _) => (2 * windowed() + row_bands() + strips(), 2 * pixels),
        (Method::Regular, Engine::Scanline) => (row_bands(), 0),
        (_, Engine::Scanline) => (row_bands() + strips(), 0),
        (_, Engine::Pixel | Engine::Bands) => (windowed(), 0),
        (_, Engine::Subrows) => (MemoryEstimate::of(scene).lists, 0),
    };
    // A moving scene (issue 31): the frame's copy of the scene and the grid of its swept
    // boxes ([`crate::method::motion::Motion`]; GRID_REACH bounds every filter's reach, as
    // for the static grids), beside the static lists (those of `regular`, which renders the
    // mid-shutter triangles, counted for every method).
    let lists = lists + crate::method::motion::Motion::estimate_bytes(scene, GRID_REACH);
    MemoryEstimate::with_lists(scene, lists, mask)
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
    let renderer = renderer_for(frame, options).map_err(RenderError::from)?;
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
