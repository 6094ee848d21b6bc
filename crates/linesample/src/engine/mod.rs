//! Engines: how the pixels of a frame are visited.
//!
//! An engine sweeps an estimator ([`crate::method`]) over a prepared frame
//! ([`crate::frame::Frame`]) and writes the film ([`crate::film::Image`]):
//! - [`pixel`]: each pixel on its own, from the frame's grid: any [`Estimator`] (line,
//!   regular, analytic). The reference engine.
//! - [`scanline`]: whole rows and columns, samples cut out of their visible spans (Jones &
//!   Perry §3.2): line sampling (both placements) and regular sampling, textured scenes
//!   included (textured pieces are cut like the others and read by
//!   [`crate::method::line::textured::by_cells`], as the per-pixel engine reads them). The
//!   fast one.
//! - [`bands`]: bands of rows made from the point samples of their rows and a halo, splatted
//!   through the filter: point sampling, whose samples serve several pixels.
//! - `subrows` ([`bands::subrows`]): point sampling on the grid pattern (`point:N:grid`), by
//!   sub-scanlines and a gather through one weight table; the bands engine's image bit for bit,
//!   faster.
//!
//! Which engine runs which method is the closed table of [`Renderer::new`], which refuses any
//! other pairing with a typed error before anything is computed. Every engine that runs a
//! method gives the same image (to 1e-5, the scanline engine's tests; bit for bit for
//! `regular`); they differ in speed. Every engine splits the image into independent chunks of
//! rows (`for_each_chunk`), so the image does not depend on the thread count; the scanline
//! engine's strips, few and uneven, are started largest first by an estimate of their work
//! (`for_each_chunk_weighted`), which changes only the order.
//!
//! [`Estimator`]: crate::method::Estimator

pub mod bands;
pub mod hybrid;
pub mod motion;
pub mod pixel;
pub mod scanline;

use crate::accel::TriangleGrid;
use crate::error::MethodError;
use crate::film::Image;
use crate::frame::Frame;
use crate::method::analytic::Analytic;
use crate::method::hybrid::{Hybrid, HybridMask};
use crate::method::line::directions::{self, DirectedEstimator, Directions};
use crate::method::line::{check_filter, LineEstimator};
use crate::method::motion::{LineSamples, MovingAnalytic, MovingLine};
use crate::method::placement::Placement;
use crate::method::point::MAX_SPP;
use crate::method::regular::Regular;
use crate::method::Method;
use crate::sample::line::Axis;
use crate::sample::stratified::Sampler;
use crate::visibility::cap::PieceCap;
use std::sync::{Arc, OnceLock};

/// A progress callback: called with the number of rows finished since its last call, from
/// any thread.
///
/// A callback cancels the render by panicking (with [`std::panic::resume_unwind`] to skip
/// the panic hook's message): the engines then start no further chunk of rows (the chunks
/// already running finish), and the panic reaches the caller of the render, which catches it
/// with [`std::panic::catch_unwind`]. The Python front end cancels on Ctrl-C this way.
pub type Progress<'a> = Option<&'a (dyn Fn(u64) + Sync)>;

/// An engine (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Engine {
    /// Whole scanlines (rows and columns), samples cut out of their visible spans: the fast
    /// engine of line and regular sampling (Jones & Perry §3.2).
    Scanline,
    /// Each pixel on its own, from the triangle grid: the reference engine.
    Pixel,
    /// Bands of rows, each from the point samples of its rows and halo: point sampling's.
    Bands,
    /// Point sampling on the grid pattern by sub-scanlines, the splat as a gather
    /// ([`bands::subrows`]).
    Subrows,
}

impl Engine {
    /// Every engine, fastest first: a method's default engine is the first that runs it.
    pub const ALL: [Engine; 4] = [
        Engine::Scanline,
        Engine::Subrows,
        Engine::Bands,
        Engine::Pixel,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Scanline => "scanline",
            Engine::Pixel => "pixel",
            Engine::Bands => "bands",
            Engine::Subrows => "subrows",
        }
    }

    /// Whether this engine runs `method`.
    pub fn runs(self, method: Method) -> bool {
        job(self, method).is_some()
    }

    /// The engine that runs `method` when none is asked for: the fastest that can.
    pub fn default_for(method: Method) -> Engine {
        Engine::ALL
            .into_iter()
            .find(|e| e.runs(method))
            .unwrap_or(Engine::Pixel)
    }

    /// The engine a render of `method` runs on when `engine` is asked for (`None`: the
    /// default, [`Engine::default_for`], or the pixel engine under a piece cap that changes
    /// the method, [`Renderer::with_cap`]).
    pub fn chosen(method: Method, engine: Option<Engine>, cap: Option<PieceCap>) -> Engine {
        match engine {
            Some(e) => e,
            None if cap.is_some() && caps(method) && job(Engine::Pixel, method).is_some() => {
                Engine::Pixel
            }
            None => Engine::default_for(method),
        }
    }
}

impl std::str::FromStr for Engine {
    type Err = MethodError;
    fn from_str(s: &str) -> Result<Self, MethodError> {
        Engine::ALL
            .into_iter()
            .find(|e| e.name() == s)
            .ok_or_else(|| MethodError::UnknownEngine(s.to_string()))
    }
}

/// What an engine computes for a method: the closed table of pairings.
#[derive(Clone, Copy, Debug)]
enum Job {
    /// Line sampling by scanlines.
    ScanlineLine(Placement),
    /// One sample at each pixel centre by scanlines.
    ScanlineCentres,
    /// Line sampling pixel by pixel.
    PixelLine(Placement),
    /// `N` line samples per pixel, pixel by pixel.
    PixelDirected(Placement, Directions),
    /// One sample at each pixel centre, pixel by pixel.
    PixelRegular,
    /// The exact integral, pixel by pixel.
    PixelAnalytic,
    /// `line:hybrid`: by scanlines with the flagged pixels recomputed, or pixel by pixel.
    Hybrid(Engine),
    /// Point samples splatted into bands.
    Bands { spp: u32, sampler: Sampler },
    /// Grid point samples by sub-scanlines, gathered through one weight table.
    Subrows { spp: u32 },
}

/// The job of `engine` for `method`; `None` where the engine does not run the method.
fn job(engine: Engine, method: Method) -> Option<Job> {
    Some(match (engine, method) {
        (Engine::Scanline, Method::Line | Method::LineCorrected) => {
            Job::ScanlineLine(method.placement()?)
        }
        (Engine::Scanline, Method::Regular) => Job::ScanlineCentres,
        (Engine::Pixel, Method::Line | Method::LineCorrected) => {
            Job::PixelLine(method.placement()?)
        }
        (
            Engine::Pixel,
            Method::LineDirected {
                placement,
                directions,
            },
        ) => Job::PixelDirected(placement, directions),
        (Engine::Pixel, Method::Regular) => Job::PixelRegular,
        (Engine::Pixel, Method::Analytic) => Job::PixelAnalytic,
        (Engine::Scanline | Engine::Pixel, Method::LineHybrid) => Job::Hybrid(engine),
        (Engine::Bands, Method::Point { spp, sampler }) => Job::Bands { spp, sampler },
        (
            Engine::Subrows,
            Method::Point {
                spp,
                sampler: Sampler::Grid,
            },
        ) => Job::Subrows { spp },
        _ => return None,
    })
}

/// A method bound to an engine over a frame, checked: [`Renderer::new`] refuses what cannot
/// run, [`Renderer::render`] cannot fail.
#[derive(Debug)]
pub struct Renderer<'f> {
    frame: &'f Frame,
    bound: Bound,
    seed: u64,
    cap: Option<PieceCap>,
}

/// Whether a piece cap changes `method` (it keeps more than one surface per sample).
fn caps(method: Method) -> bool {
    !matches!(method, Method::Regular | Method::Point { .. })
}

/// A [`Job`] with what it reads beyond the frame: the per-pixel and bands engines read the
/// frame's triangle grid at the margin they need (built, or shared, at construction); the
/// scanline engine bins the triangles by lines itself.
#[derive(Debug)]
enum Bound {
    /// The lists are built on the first call of [`Renderer::render_rows`] and kept for the
    /// next windows.
    ScanlineLine(Placement, OnceLock<scanline::LineLists>),
    ScanlineCentres(OnceLock<scanline::bands::LineBands>),
    PixelLine(Placement, Arc<TriangleGrid>),
    PixelDirected(Placement, Directions, Arc<TriangleGrid>),
    PixelRegular(Arc<TriangleGrid>),
    PixelAnalytic(Arc<TriangleGrid>),
    Hybrid(HybridBound),
    Bands {
        spp: u32,
        sampler: Sampler,
        grid: Arc<TriangleGrid>,
    },
    /// The sub-row path's plan (boxed: it holds the weight table).
    Subrows(Box<bands::subrows::Plan>),
    /// A method on a moving scene (issue 31), over the frame's [`crate::method::motion::Motion`].
    Motion(MotionJob),
    /// A grid job whose whole grid would exceed [`GRID_WINDOW_BYTES`]: rendered in windows of
    /// rows, each with a grid of its own rows of at most `budget` bytes where a quantum of
    /// rows allows ([`Renderer::render_windows`]; [`GRID_WINDOW_BYTES`], less in tests).
    Windowed {
        job: Job,
        budget: u64,
        /// The grid's entries per row of cells ([`TriangleGrid::entries_by_cell_row`]).
        by_row: Vec<u64>,
    },
}

/// Refuses samples per pixel outside `1..=MAX_SPP`.
fn check_spp(spp: u32) -> Result<(), MethodError> {
    if !(1..=MAX_SPP).contains(&spp) {
        return Err(MethodError::SamplesPerPixel { spp, max: MAX_SPP });
    }
    Ok(())
}

/// What renders a method on a moving scene ([`Renderer::moving`]).
#[derive(Clone, Copy, Debug)]
enum MotionJob {
    /// The exact space-time integral, pixel by pixel.
    Analytic,
    /// Line samples at stratified times, pixel by pixel: the paper's two, `N` directions or
    /// the hybrid.
    Line(Placement, LineSamples),
    /// Point samples with times, splatted into bands.
    Point { spp: u32, sampler: Sampler },
}

/// The methods that render moving scenes, as [`MethodError::Motion`] lists them.
const MOVING_METHODS: &str = "line, line:corrected, line:N and line:corrected:N (fixed or \
     stochastic), line:hybrid, point:N, analytic, and regular (one sample at mid-shutter)";

impl<'f> Renderer<'f> {
    /// The renderer of `method` over a moving frame (issue 31; `regular` is not asked here:
    /// it renders the frame's mid-shutter triangles as on a static frame). Refused: a method
    /// that does not render motion yet, an engine other than the one that does, a cap.
    fn moving(
        frame: &'f Frame,
        method: Method,
        engine: Option<Engine>,
        seed: u64,
        cap: Option<PieceCap>,
    ) -> Result<Self, MethodError> {
        if cap.is_some() {
            return Err(MethodError::MotionCap);
        }
        let (job, runs_on) = match method {
            Method::Analytic => (MotionJob::Analytic, Engine::Pixel),
            Method::Line | Method::LineCorrected => {
                let p = method.placement().expect("line methods have a placement");
                check_filter(method, p, frame.filter())?;
                (MotionJob::Line(p, LineSamples::Pair), Engine::Pixel)
            }
            Method::LineDirected {
                placement,
                directions,
            } => {
                check_filter(method, placement, frame.filter())?;
                directions::check_filter(method, frame.filter())?;
                (
                    MotionJob::Line(placement, LineSamples::Directed(directions)),
                    Engine::Pixel,
                )
            }
            Method::LineHybrid => {
                check_filter(method, Placement::Distance, frame.filter())?;
                (
                    MotionJob::Line(Placement::Distance, LineSamples::Hybrid),
                    Engine::Pixel,
                )
            }
            Method::Point { spp, sampler } => {
                check_spp(spp)?;
                (MotionJob::Point { spp, sampler }, Engine::Bands)
            }
            _ => {
                return Err(MethodError::Motion {
                    method: method.to_string(),
                    supported: MOVING_METHODS,
                })
            }
        };
        if let Some(e) = engine.filter(|&e| e != runs_on) {
            return Err(MethodError::MotionEngine {
                method: method.to_string(),
                engine: e.name(),
                supported: runs_on.name(),
            });
        }
        Ok(Renderer {
            frame,
            bound: Bound::Motion(job),
            seed,
            cap,
        })
    }

    /// Binds `method` to `engine` (the method's default engine, [`Engine::default_for`], when
    /// `None`) over `frame`. `seed` seeds the stochastic methods. Refused, before any work:
    /// an engine that does not run the method, a filter the method cannot use
    /// (`line:corrected` needs the Gaussian), parameters out of range.
    pub fn new(
        frame: &'f Frame,
        method: Method,
        engine: Option<Engine>,
        seed: u64,
    ) -> Result<Self, MethodError> {
        Self::with_cap(frame, method, engine, seed, None)
    }

    /// [`Renderer::new`] with at most `cap` pieces kept per sample
    /// ([`crate::visibility::cap`]): segments per line sample (`line`, `line:corrected`,
    /// `line:N`, and `line:hybrid`'s line part), triangles per footprint (`analytic`, and
    /// the hybrid's exact pixels). Those run on the pixel engine then (the default engine
    /// with a cap; the scanline engine, which resolves whole rows at once, is refused).
    /// `regular` and `point:N` keep one surface per sample already and do not change.
    /// `None` is [`Renderer::new`].
    pub fn with_cap(
        frame: &'f Frame,
        method: Method,
        engine: Option<Engine>,
        seed: u64,
        cap: Option<PieceCap>,
    ) -> Result<Self, MethodError> {
        if frame.motion().is_some() && method != Method::Regular {
            return Self::moving(frame, method, engine, seed, cap);
        }
        if engine == Some(Engine::Scanline) && cap.is_some() && caps(method) {
            return Err(MethodError::CapEngine {
                method: method.to_string(),
                engine: Engine::Scanline.name(),
            });
        }
        let engine = Engine::chosen(method, engine, cap);
        let job = job(engine, method).ok_or_else(|| MethodError::Engine {
            method: method.to_string(),
            engine: engine.name(),
            supported: supported_engines(method),
        })?;
        let r = frame.filter().radius();
        let bound = match job {
            Job::ScanlineLine(p) => {
                check_filter(method, p, frame.filter())?;
                Bound::ScanlineLine(p, OnceLock::new())
            }
            Job::ScanlineCentres => Bound::ScanlineCentres(OnceLock::new()),
            Job::PixelLine(p) => {
                check_filter(method, p, frame.filter())?;
                gridded(frame, job)
            }
            Job::PixelDirected(p, _) => {
                check_filter(method, p, frame.filter())?;
                directions::check_filter(method, frame.filter())?;
                gridded(frame, job)
            }
            Job::PixelRegular | Job::PixelAnalytic => gridded(frame, job),
            Job::Hybrid(engine) => {
                check_filter(method, Placement::Distance, frame.filter())?;
                Bound::Hybrid(HybridBound::new(frame, engine))
            }
            Job::Bands { spp, .. } => {
                check_spp(spp)?;
                gridded(frame, job)
            }
            Job::Subrows { spp } => {
                check_spp(spp)?;
                let size = (frame.width(), frame.height());
                match bands::subrows::Plan::new(frame.filter(), spp, size) {
                    Some(plan) => Bound::Subrows(Box::new(plan)),
                    // Inexact range tests or buffers too large: the bands engine gives
                    // the same bits (`bands::subrows`, module docs).
                    None => Bound::Bands {
                        spp,
                        sampler: Sampler::Grid,
                        grid: frame.grid(bands::grid_margin(r)),
                    },
                }
            }
        };
        Ok(Renderer {
            frame,
            bound,
            seed,
            cap,
        })
    }

    /// Renders the frame. `progress`, if given, is told of the rows finished.
    pub fn render(&self, progress: Progress<'_>) -> Image {
        self.render_rows(0..self.frame.height(), progress)
    }

    /// The rows of the engine's unit of work (its chunks: a strip, a band or one row). A
    /// window of rows that starts at a multiple of it renders as those rows of the whole
    /// image do ([`Renderer::render_rows`]).
    pub fn chunk_rows(&self) -> u32 {
        match &self.bound {
            Bound::ScanlineLine(..) => scanline::strip_rows(self.frame.width()),
            Bound::Hybrid(h) if !h.pixel => scanline::strip_rows(self.frame.width()),
            Bound::Bands { .. }
            | Bound::Windowed {
                job: Job::Bands { .. },
                ..
            } => bands::BAND,
            Bound::Subrows(_) => bands::subrows::BAND,
            Bound::Motion(MotionJob::Point { .. }) => bands::BAND,
            _ => 1,
        }
    }

    /// The rows an engine renders at once to serve bands of `band_rows` rows
    /// ([`Renderer::render_bands`]): `band_rows` rounded up to whole chunks
    /// ([`Renderer::chunk_rows`]), so that every piece starts on a chunk.
    pub fn band_unit(&self, band_rows: u32) -> u32 {
        let c = self.chunk_rows();
        band_rows.max(1).div_ceil(c).saturating_mul(c)
    }

    /// Renders the frame top to bottom in bands of `band_rows` rows (the last band may be
    /// shorter) and hands each band to `sink` as soon as it is finished, in order: its rows
    /// `j0..j1` and its pixels, `width × (j1 − j0)`, row-major. The pixels are bit for bit
    /// those rows of [`Renderer::render`]'s image, wherever the bands are cut: the engine
    /// renders whole chunks, in windows of [`Renderer::band_unit`] rows, through
    /// [`Renderer::render_rows`] (chunks are independent, so a chunk's pixels do not depend
    /// on the window it is rendered in), and a band that ends inside a chunk keeps the
    /// chunk's remaining rows for the next band.
    ///
    /// With the `parallel` feature, called from outside a thread pool, the next window is
    /// rendered (on a helper thread, through the global pool) while `sink` handles the
    /// current band on the calling thread, so an encoder in the sink overlaps the render. Memory for pixels is at most
    /// `width × (band_rows + 3 · band_unit)` pixels at once (the band with the rows kept
    /// over, one window waiting, one being rendered), not the image. The first error of
    /// `sink` stops the render and is returned; no window after the one being rendered is
    /// started. A progress callback that cancels (see [`Progress`]) panics out of this call.
    pub fn render_bands<E>(
        &self,
        band_rows: u32,
        progress: Progress<'_>,
        sink: impl FnMut(std::ops::Range<u32>, &[[f32; 3]]) -> Result<(), E>,
    ) -> Result<(), E> {
        let h = self.frame.height();
        let band = band_rows.max(1);
        let unit = self.band_unit(band);
        let windows = move || {
            let starts = (0..h).step_by(unit as usize);
            starts.map(move |j| j..j.saturating_add(unit).min(h))
        };
        let bands = Bands {
            band,
            unit,
            width: self.frame.width() as usize,
            height: h,
        };
        // Overlapped only when called from outside a thread pool, whose work goes to the
        // global pool from the helper thread as it would from here; inside a pool (one
        // installed by the caller) the helper would leave it, so the bands are sequential.
        #[cfg(feature = "parallel")]
        if rayon::current_thread_index().is_none() {
            let (tx, rx) = std::sync::mpsc::sync_channel::<Image>(1);
            return std::thread::scope(|s| {
                let producer = s.spawn(move || {
                    for rows in windows() {
                        // A closed channel: the sink failed, stop.
                        if tx.send(self.render_rows(rows, progress)).is_err() {
                            break;
                        }
                    }
                });
                let handed = bands.hand_over(rx.iter(), sink);
                drop(rx);
                if let Err(panic) = producer.join() {
                    std::panic::resume_unwind(panic);
                }
                handed
            });
        }
        let rendered = windows().map(|rows| self.render_rows(rows, progress));
        bands.hand_over(rendered, sink)
    }

    /// Renders the rows `rows` of the frame only: an image `width × rows.len()` whose values
    /// are bit for bit those rows of [`Renderer::render`]'s image (the engine computes the
    /// same chunks, and chunks are independent), for tiling one image over several machines.
    ///
    /// # Panics
    ///
    /// If `rows` is empty, ends past the image, or does not start and end on a multiple of
    /// [`Renderer::chunk_rows`] (the end may be the image's last row).
    pub fn render_rows(&self, rows: std::ops::Range<u32>, progress: Progress<'_>) -> Image {
        let f = self.frame;
        let (tris, filter, bg) = (f.triangles(), f.filter(), f.background());
        let size = (f.width(), f.height());
        let c = self.chunk_rows();
        assert!(
            rows.start < rows.end
                && rows.end <= size.1
                && rows.start % c == 0
                && (rows.end % c == 0 || rows.end == size.1),
            "render_rows: rows {rows:?} of {} are not whole chunks of {c} rows",
            size.1
        );
        match &self.bound {
            Bound::ScanlineLine(placement, lists) => {
                let lists = lists.get_or_init(|| {
                    let strip = scanline::strip_rows(size.0);
                    scanline::LineLists::new(tris, filter, *placement, size, strip)
                });
                scanline::render_line_rows_with(
                    lists, tris, filter, *placement, size, rows, bg, progress,
                )
            }
            Bound::ScanlineCentres(bands) => {
                let bands = bands.get_or_init(|| {
                    scanline::bands::LineBands::new(tris, Axis::Horizontal, size.1)
                });
                scanline::centres::render_regular_rows_with(bands, tris, size, rows, bg, progress)
            }
            Bound::PixelLine(placement, grid) => {
                let e = LineEstimator::new(tris, grid, filter, bg)
                    .with_placement(*placement)
                    .with_cap(self.cap);
                pixel::sweep_rows(&e, size, rows, progress)
            }
            Bound::PixelDirected(placement, d, grid) => {
                let line = LineEstimator::new(tris, grid, filter, bg)
                    .with_placement(*placement)
                    .with_cap(self.cap);
                let e = DirectedEstimator::new(line, *d, self.seed);
                pixel::sweep_rows(&e, size, rows, progress)
            }
            Bound::PixelRegular(grid) => {
                let e = Regular {
                    tris,
                    grid,
                    background: bg,
                };
                pixel::sweep_rows(&e, size, rows, progress)
            }
            Bound::PixelAnalytic(grid) => {
                let e = Analytic::new(tris, grid, filter, bg).with_cap(self.cap);
                pixel::sweep_rows(&e, size, rows, progress)
            }
            Bound::Hybrid(h) => h.render_rows(self.frame, rows, self.cap, progress),
            Bound::Windowed {
                job,
                budget,
                by_row,
            } => self.render_windows(*job, *budget, by_row, rows, progress),
            Bound::Bands { spp, sampler, grid } => {
                let e = bands::Supersampler {
                    tris,
                    grid,
                    filter,
                    background: bg,
                    size,
                    spp: *spp,
                    sampler: *sampler,
                    seed: self.seed,
                };
                e.render_rows(rows, progress)
            }
            Bound::Subrows(plan) => {
                let e = bands::subrows::Subrows {
                    tris,
                    background: bg,
                    plan,
                };
                e.render_rows(rows, progress)
            }
            Bound::Motion(job) => self.render_moving_rows(*job, rows, progress),
        }
    }
}

impl Renderer<'_> {
    /// [`Renderer::render_rows`] of a method on a moving scene.
    fn render_moving_rows(
        &self,
        job: MotionJob,
        rows: std::ops::Range<u32>,
        progress: Progress<'_>,
    ) -> Image {
        let f = self.frame;
        let motion = f.motion().expect("a motion job is bound to a moving frame");
        let size = (f.width(), f.height());
        match job {
            MotionJob::Analytic => {
                let e = MovingAnalytic::new(motion, f.filter());
                pixel::sweep_rows(&e, size, rows, progress)
            }
            MotionJob::Line(p, samples) => {
                let e = MovingLine::new(motion, f.filter(), p, samples, self.seed);
                pixel::sweep_rows(&e, size, rows, progress)
            }
            MotionJob::Point { spp, sampler } => motion::MovingPoints {
                motion,
                filter: f.filter(),
                spp,
                sampler,
                seed: self.seed,
            }
            .render_rows(rows, progress),
        }
    }
}

/// The most bytes of triangle grid a render builds at once (issue 30 item 4: `deep` 10⁵ at
/// 1024², triangles ±800 px wide, listed 2·10⁹ times in 8-pixel cells, held 2 GB and more
/// under `point:16` and `analytic`). A grid job whose whole grid would be larger renders in
/// windows of rows, each binning the triangles its rows meet ([`TriangleGrid::for_rows`]),
/// at most this much a window unless one quantum of rows ([`WINDOW_QUANTUM`]) alone holds
/// more: the same candidate lists, so the same image, bit for bit.
pub const GRID_WINDOW_BYTES: u64 = 128 << 20;

/// Rows a window of a windowed grid job is a multiple of: 64 (the grid's 8-row cells, the
/// bands engine's 16-row chunks).
pub const WINDOW_QUANTUM: u32 = 64;

/// The grid margin of a grid job (the farthest its samples look from a pixel centre).
fn grid_margin(frame: &Frame, job: Job) -> f64 {
    let r = frame.filter().radius();
    match job {
        Job::PixelLine(p) | Job::PixelDirected(p, _) => p.sample_half_length(r),
        Job::Bands { .. } => bands::grid_margin(r),
        _ => r,
    }
}

/// A grid job bound to the frame's whole grid, or windowed when that grid would hold more
/// than [`GRID_WINDOW_BYTES`] (counted before it is built).
fn gridded(frame: &Frame, job: Job) -> Bound {
    let margin = grid_margin(frame, job);
    let by_row = entries_by_cell_row(frame, margin);
    if entry_bytes(&by_row) <= GRID_WINDOW_BYTES || frame.height() <= WINDOW_QUANTUM {
        return with_grid(job, frame.grid(margin));
    }
    Bound::Windowed {
        job,
        budget: GRID_WINDOW_BYTES,
        by_row,
    }
}

/// [`TriangleGrid::entries_by_cell_row`] of the frame's triangles at `margin`.
fn entries_by_cell_row(frame: &Frame, margin: f64) -> Vec<u64> {
    TriangleGrid::entries_by_cell_row(frame.triangles(), frame.width(), frame.height(), margin)
}

/// The bytes of the entries of a grid holding `by_row` entries per row of cells.
fn entry_bytes(by_row: &[u64]) -> u64 {
    4 * by_row.iter().sum::<u64>()
}

/// `job` bound to `grid`.
fn with_grid(job: Job, grid: Arc<TriangleGrid>) -> Bound {
    match job {
        Job::PixelLine(p) => Bound::PixelLine(p, grid),
        Job::PixelDirected(p, d) => Bound::PixelDirected(p, d, grid),
        Job::PixelRegular => Bound::PixelRegular(grid),
        Job::PixelAnalytic => Bound::PixelAnalytic(grid),
        Job::Bands { spp, sampler } => Bound::Bands { spp, sampler, grid },
        _ => unreachable!("{job:?} reads no grid"),
    }
}

/// A window of rows of a windowed render: the rows it renders, and the rows its grids bin
/// (those and the rows its samples reach).
#[derive(Clone, Debug, PartialEq)]
struct Window {
    rows: std::ops::Range<u32>,
    cover: std::ops::Range<u32>,
}

/// The windows of `rows` for grids of margin `margin` holding `by_row` entries per row of
/// cells ([`TriangleGrid::entries_by_cell_row`]) in an image `height` rows high: whole
/// [`WINDOW_QUANTUM`]s of the image, as many as fit `budget` bytes of grid each (counted per row of cells, with the
/// rows its samples reach: the margin and a cell more, the bands engine's halo), at least
/// one quantum each.
fn plan_windows(
    (by_row, margin): (&[u64], f64),
    height: u32,
    budget: u64,
    rows: std::ops::Range<u32>,
) -> Vec<Window> {
    use crate::accel::CELL;
    let h = height;
    let reach = margin.ceil() as u32 + CELL;
    let cover = |a: u32, b: u32| a.saturating_sub(reach)..(b + reach).min(h);
    let bytes = |r: std::ops::Range<u32>| {
        let cells = r.start / CELL..r.end.div_ceil(CELL).min(by_row.len() as u32);
        4 * by_row[cells.start as usize..cells.end as usize]
            .iter()
            .sum::<u64>()
    };
    let next = |e: u32| ((e / WINDOW_QUANTUM + 1) * WINDOW_QUANTUM).min(rows.end);
    let mut windows = Vec::new();
    let mut j = rows.start;
    while j < rows.end {
        let mut end = next(j);
        while end < rows.end && bytes(cover(j, next(end))) <= budget {
            end = next(end);
        }
        windows.push(Window {
            rows: j..end,
            cover: cover(j, end),
        });
        j = end;
    }
    windows
}

/// Renders each of `windows` with `render` and stacks them into the image of `rows`.
fn stack_windows(
    width: u32,
    rows: std::ops::Range<u32>,
    windows: &[Window],
    mut render: impl FnMut(&Window) -> Image,
) -> Image {
    let mut image = Image::new(width, rows.len() as u32);
    for win in windows {
        let part = render(win);
        let at = (win.rows.start - rows.start) as usize * width as usize;
        image.pixels[at..at + part.pixels.len()].copy_from_slice(&part.pixels);
    }
    image
}

impl Renderer<'_> {
    /// [`Renderer::render_rows`] of a windowed grid job: `rows` in the windows of
    /// [`plan_windows`], each rendered with a grid of its cover, then stacked. The candidate
    /// lists do not depend on the windows, so neither does the image.
    fn render_windows(
        &self,
        job: Job,
        budget: u64,
        by_row: &[u64],
        rows: std::ops::Range<u32>,
        progress: Progress<'_>,
    ) -> Image {
        let f = self.frame;
        let margin = grid_margin(f, job);
        let windows = plan_windows((by_row, margin), f.height(), budget, rows.clone());
        stack_windows(f.width(), rows, &windows, |win| {
            let grid = TriangleGrid::for_rows(
                f.triangles(),
                f.width(),
                f.height(),
                margin,
                win.cover.clone(),
            );
            let window = Renderer {
                frame: f,
                bound: with_grid(job, Arc::new(grid)),
                seed: self.seed,
                cap: self.cap,
            };
            window.render_rows(win.rows.clone(), progress)
        })
    }
}

/// How [`Renderer::render_bands`] cuts rendered windows into bands.
struct Bands {
    band: u32,
    unit: u32,
    width: usize,
    height: u32,
}

impl Bands {
    /// Hands the image's bands to `sink` in order, from `windows`: the windows of
    /// [`Renderer::band_unit`] rows, top to bottom. Stops early, with `Ok`, only if the
    /// windows stop (their producer panicked; its panic is raised by the caller).
    fn hand_over<E>(
        &self,
        mut windows: impl Iterator<Item = Image>,
        mut sink: impl FnMut(std::ops::Range<u32>, &[[f32; 3]]) -> Result<(), E>,
    ) -> Result<(), E> {
        let &Bands {
            band,
            unit,
            width: w,
            height: h,
        } = self;
        // Bands that end inside a chunk: rows `done..rendered` of the image, computed and
        // not yet handed over: fewer than `unit` rows before a band's windows are taken,
        // fewer than `band + unit` after, so the capacity reserved below is never outgrown
        // (no reallocation holding two copies).
        let mut kept: Vec<[f32; 3]> = Vec::new();
        let (mut done, mut rendered) = (0u32, 0u32);
        while done < h {
            let end = done.saturating_add(band).min(h);
            if band == unit {
                // Bands of whole chunks: each band is one window, handed over as it is.
                let Some(window) = windows.next() else {
                    return Ok(());
                };
                sink(done..end, &window.pixels)?;
                done = end;
                continue;
            }
            kept.reserve_exact(((band + unit) as usize * w).saturating_sub(kept.len()));
            while rendered < end {
                let Some(window) = windows.next() else {
                    return Ok(());
                };
                kept.extend_from_slice(&window.pixels);
                rendered += window.height;
            }
            let n = (end - done) as usize * w;
            sink(done..end, &kept[..n])?;
            kept.drain(..n);
            done = end;
        }
        Ok(())
    }
}

/// What `line:hybrid` reads beyond the frame: the mask, the analytic grid, and on the
/// per-pixel engine the line grid (`None` on the scanline engine).
#[derive(Debug)]
struct HybridBound {
    mask: HybridMask,
    /// Pixel by pixel (else `line:corrected` by scanlines, the flagged pixels overwritten).
    pixel: bool,
    grids: HybridGrids,
    /// The most grid bytes a window holds ([`GRID_WINDOW_BYTES`], less in tests).
    budget: u64,
}

/// The hybrid's grids.
#[derive(Debug)]
enum HybridGrids {
    /// For the whole image: the analytic pixels' and, pixel by pixel, the line samples'.
    Whole(Arc<TriangleGrid>, Option<Arc<TriangleGrid>>),
    /// Where those would exceed the budget: built window by window, the mask
    /// ([`HybridMask::windowed`]) and the render, whose windows are sized by the entries per
    /// row of cells at `margin`, the larger of the two grids' margins (it covers both).
    Windowed { by_row: Vec<u64>, margin: f64 },
}

impl HybridBound {
    fn new(frame: &Frame, engine: Engine) -> Self {
        Self::with_budget(frame, engine, GRID_WINDOW_BYTES)
    }

    /// [`HybridBound::new`] with windows of at most `budget` grid bytes.
    fn with_budget(frame: &Frame, engine: Engine, budget: u64) -> Self {
        let r = frame.filter().radius();
        let (w, h) = (frame.width(), frame.height());
        let pixel = engine == Engine::Pixel;
        let line_margin = Placement::Distance.sample_half_length(r);
        let tris = frame.triangles();
        let by_row = entries_by_cell_row(frame, r);
        let line_by_row = pixel.then(|| entries_by_cell_row(frame, line_margin));
        let bytes = entry_bytes(&by_row) + line_by_row.as_deref().map_or(0, entry_bytes);
        if bytes <= budget || h <= WINDOW_QUANTUM {
            let grid = frame.grid(r);
            return HybridBound {
                mask: HybridMask::new(tris, &grid, w, h, r),
                pixel,
                grids: HybridGrids::Whole(grid, pixel.then(|| frame.grid(line_margin))),
                budget,
            };
        }
        let windows = plan_windows((&by_row, r), h, budget, 0..h);
        let rows: Vec<_> = windows.iter().map(|win| win.rows.clone()).collect();
        let grid_for = |k: usize| TriangleGrid::for_rows(tris, w, h, r, windows[k].cover.clone());
        let mask = HybridMask::windowed(tris, (w, h), r, &rows, grid_for);
        let grids = match line_by_row {
            Some(line_by_row) if line_margin > r => HybridGrids::Windowed {
                by_row: line_by_row,
                margin: line_margin,
            },
            _ => HybridGrids::Windowed { by_row, margin: r },
        };
        HybridBound {
            mask,
            pixel,
            grids,
            budget,
        }
    }

    fn render_rows(
        &self,
        f: &Frame,
        rows: std::ops::Range<u32>,
        cap: Option<PieceCap>,
        progress: Progress<'_>,
    ) -> Image {
        let (by_row, margin) = match &self.grids {
            HybridGrids::Whole(grid, line_grid) => {
                return self.render_with(f, rows, (grid, line_grid.as_deref()), cap, progress)
            }
            HybridGrids::Windowed { by_row, margin } => (by_row, *margin),
        };
        let r = f.filter().radius();
        let line_margin = Placement::Distance.sample_half_length(r);
        let (w, h) = (f.width(), f.height());
        let windows = plan_windows((by_row, margin), h, self.budget, rows.clone());
        stack_windows(w, rows, &windows, |win| {
            let grid_of = |m: f64| {
                Arc::new(TriangleGrid::for_rows(
                    f.triangles(),
                    w,
                    h,
                    m,
                    win.cover.clone(),
                ))
            };
            let grids = (grid_of(r), self.pixel.then(|| grid_of(line_margin)));
            let grids = (&*grids.0, grids.1.as_deref());
            self.render_with(f, win.rows.clone(), grids, cap, progress)
        })
    }

    /// The rows `rows` with the analytic pixels' grid and, pixel by pixel, the line
    /// samples' (each binning at least those rows).
    fn render_with(
        &self,
        f: &Frame,
        rows: std::ops::Range<u32>,
        (grid, line_grid): (&TriangleGrid, Option<&TriangleGrid>),
        cap: Option<PieceCap>,
        progress: Progress<'_>,
    ) -> Image {
        let (tris, filter, bg) = (f.triangles(), f.filter(), f.background());
        let size = (f.width(), f.height());
        match line_grid {
            Some(line_grid) => {
                let e = Hybrid::new(tris, (line_grid, grid), filter, bg, &self.mask).with_cap(cap);
                pixel::sweep_rows(&e, size, rows, progress)
            }
            None => {
                let parts = hybrid::HybridParts {
                    tris,
                    filter,
                    grid,
                    mask: &self.mask,
                    background: bg,
                };
                hybrid::render_rows(&parts, size, rows, progress)
            }
        }
    }
}

/// The engines that run `method`, comma-separated, for messages.
fn supported_engines(method: Method) -> String {
    let names: Vec<&str> = Engine::ALL
        .into_iter()
        .filter(|e| e.runs(method))
        .map(Engine::name)
        .collect();
    names.join(", ")
}

/// Runs `f(index, chunk, scratch)` over consecutive chunks of `len` items, in parallel
/// when the `parallel` feature is on, with one `scratch` per worker. Chunks are independent,
/// so the result does not depend on the thread count or the scheduling. Every engine's
/// unit of parallel work (rows, strips, bands) goes through it. After a panic in `f` (a
/// progress callback cancelling, see [`Progress`]) no further chunk is started.
pub(crate) fn for_each_chunk<T: Send, S: Default + Send>(
    items: &mut [T],
    len: usize,
    f: impl Fn(usize, &mut [T], &mut S) + Sync,
) {
    for_each_chunk_from(items, len, 0, f)
}

/// [`for_each_chunk`] over a window of an image's chunks: `items` holds the chunks
/// `first, first + 1, …`, and `f` is called with each chunk's index in the whole image (so a
/// window's chunks are computed exactly as in a whole render).
pub(crate) fn for_each_chunk_from<T: Send, S: Default + Send>(
    items: &mut [T],
    len: usize,
    first: usize,
    f: impl Fn(usize, &mut [T], &mut S) + Sync,
) {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        items
            .par_chunks_mut(len)
            .enumerate()
            .panic_fuse()
            .for_each_init(S::default, |s, (j, c)| f(first + j, c, s));
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut s = S::default();
        for (j, c) in items.chunks_mut(len).enumerate() {
            f(first + j, c, &mut s);
        }
    }
}

/// [`for_each_chunk_from`] with the chunks started in decreasing order of `cost(index)`
/// (ties in increasing index), each worker taking the next chunk of that order as it becomes
/// free: the longest-processing-time-first list schedule (Graham 1969, within 4/3 of the best
/// makespan). For engines whose chunks are few and uneven — the scanline engine's strips of
/// 32 rows on Fig. 6, where three strips hold two thirds of a render's work — the split in
/// halves of [`for_each_chunk_from`] can leave two heavy chunks to one thread while the other
/// waits. `cost` is an estimate of a chunk's work; it decides only when a chunk starts,
/// never what it computes (chunks are independent), so the image does not depend on it, on
/// the thread count or on the scheduling. One `scratch` per worker. After a panic in `f` no
/// further chunk is started.
pub(crate) fn for_each_chunk_weighted<T: Send, S: Default + Send>(
    items: &mut [T],
    len: usize,
    first: usize,
    cost: impl Fn(usize) -> u64,
    f: impl Fn(usize, &mut [T], &mut S) + Sync,
) {
    let mut chunks: Vec<(u64, usize, &mut [T])> = items
        .chunks_mut(len.max(1))
        .enumerate()
        .map(|(j, c)| (cost(first + j), first + j, c))
        .collect();
    chunks.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    #[cfg(feature = "parallel")]
    {
        use std::sync::atomic::{AtomicBool, Ordering};
        use std::sync::Mutex;
        /// Raises the flag when dropped by a panic's unwinding.
        struct StopOnPanic<'a>(&'a AtomicBool);
        impl Drop for StopOnPanic<'_> {
            fn drop(&mut self) {
                if std::thread::panicking() {
                    self.0.store(true, Ordering::SeqCst);
                }
            }
        }
        let queue = Mutex::new(chunks.into_iter());
        let stop = AtomicBool::new(false);
        let worker = || {
            let _fuse = StopOnPanic(&stop);
            let mut scratch = S::default();
            while !stop.load(Ordering::SeqCst) {
                // The lock is held only to take the next chunk (a poisoned lock is still a
                // valid queue: the panic that poisoned it stops every worker).
                let next = queue.lock().unwrap_or_else(|e| e.into_inner()).next();
                let Some((_, j, c)) = next else { break };
                f(j, c, &mut scratch);
            }
        };
        let workers = rayon::current_num_threads().min(queue_len(&queue)).max(1);
        rayon::scope(|s| {
            for _ in 1..workers {
                s.spawn(|_| worker());
            }
            worker();
        });
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut s = S::default();
        for (_, j, c) in chunks {
            f(j, c, &mut s);
        }
    }
}

/// The chunks left in a queue of [`for_each_chunk_weighted`].
#[cfg(feature = "parallel")]
fn queue_len<I: ExactSizeIterator>(queue: &std::sync::Mutex<I>) -> usize {
    queue.lock().map_or(1, |q| q.len())
}

#[cfg(test)]
mod tests;
