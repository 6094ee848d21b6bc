//! The front door of the library: render a [`Scene`] with a [`Method`].

use crate::accel::TriangleGrid;
use crate::film::{to_pixel, Image};
use crate::filter::{Filter, FilterError, FilterSpec};
use crate::method::placement::Placement;
use crate::method::{analytic, line_pixel, point, regular, scanline};
use crate::sample::stratified::Sampler;
use crate::scene::Scene;
use crate::setup::{prepare, ScreenTriangle};
use std::sync::Arc;

/// An antialiasing method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Line sampling with two perpendicular samples and the cubic blend (the paper's).
    Line,
    /// Line sampling with every image edge looked up in the filter table at its distance from
    /// the pixel centre ([`Placement::Distance`]): exact for every straight edge, otherwise
    /// the paper's method. Needs a radially symmetric filter (the Gaussian).
    LineCorrected,
    /// One point sample at each pixel centre (no antialiasing).
    Regular,
    /// Supersampling: `spp` point samples per pixel area, splatted through the filter
    /// ([`point`]). Seeded by [`RenderOptions::seed`].
    Point {
        /// Samples per pixel area, `1..=`[`point::MAX_SPP`].
        spp: u32,
        /// Their pattern.
        sampler: Sampler,
    },
    /// The exact filter integral over the visible parts of the triangles (the reference).
    Analytic,
}

/// Samples per pixel of `point` when not given (`"point"`, or the CLI's `--spp` default).
pub const DEFAULT_SPP: u32 = 16;

impl Method {
    /// Where a line-sampling method places its boundaries; `None` for the other methods.
    pub fn placement(self) -> Option<Placement> {
        match self {
            Method::Line => Some(Placement::AlongSample),
            Method::LineCorrected => Some(Placement::Distance),
            _ => None,
        }
    }

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Method::Line => "line",
            Method::LineCorrected => "line:corrected",
            Method::Regular => "regular",
            Method::Analytic => "analytic",
            Method::Point { .. } => "point",
        }
    }
}

/// The name with parameters, as [`Method::from_str`](std::str::FromStr) reads it back:
/// `line`, `line:corrected`, `regular`, `point:16`, `point:16:random`.
impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Method::Point { spp, sampler } => {
                write!(f, "point:{spp}")?;
                if *sampler != Sampler::Stratified {
                    write!(f, ":{}", sampler.name())?;
                }
                Ok(())
            }
            m => f.write_str(m.name()),
        }
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "line" => Ok(Method::Line),
            "line:corrected" => Ok(Method::LineCorrected),
            "regular" => Ok(Method::Regular),
            "analytic" => Ok(Method::Analytic),
            _ if s == "point" || s.starts_with("point:") => parse_point(s),
            _ => Err(format!(
                "unknown method '{s}' (expected line, line:corrected, regular, analytic, point or point:SPP[:SAMPLER])"
            )),
        }
    }
}

/// Parses `point`, `point:SPP` or `point:SPP:SAMPLER` (stratified by default).
fn parse_point(s: &str) -> Result<Method, String> {
    let mut parts = s.split(':').skip(1);
    let spp = match parts.next() {
        None => DEFAULT_SPP,
        Some(n) => n
            .parse::<u32>()
            .ok()
            .filter(|n| (1..=point::MAX_SPP).contains(n))
            .ok_or_else(|| {
                format!(
                    "method '{s}': samples per pixel must be an integer in 1..={}",
                    point::MAX_SPP
                )
            })?,
    };
    let sampler = match parts.next() {
        None => Sampler::Stratified,
        Some(name) => name.parse().map_err(|e| format!("method '{s}': {e}"))?,
    };
    if parts.next().is_some() {
        return Err(format!(
            "method '{s}': expected point, point:SPP or point:SPP:SAMPLER"
        ));
    }
    Ok(Method::Point { spp, sampler })
}

/// How a method is computed; every engine gives the same image (see the tests of
/// [`crate::method::scanline`]), they differ in speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Engine {
    /// Whole scanlines (rows and columns), samples cut out of their visible spans: the fast
    /// engine (Jones & Perry §3.2).
    #[default]
    Scanline,
    /// Each pixel on its own, from the triangle grid: the reference engine.
    Pixel,
}

impl Engine {
    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Scanline => "scanline",
            Engine::Pixel => "pixel",
        }
    }
}

impl std::str::FromStr for Engine {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "scanline" => Ok(Engine::Scanline),
            "pixel" => Ok(Engine::Pixel),
            _ => Err(format!("unknown engine '{s}' (expected scanline or pixel)")),
        }
    }
}

/// Everything that selects how a scene is rendered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Method.
    pub method: Method,
    /// Filter (ignored by `regular`).
    pub filter: FilterSpec,
    /// Seed of the stochastic methods (`point`); the image is a function of it.
    pub seed: u64,
    /// Engine (scanline by default).
    pub engine: Engine,
}

impl Default for RenderOptions {
    /// Line sampling with the paper's filter.
    fn default() -> Self {
        RenderOptions {
            method: Method::Line,
            filter: FilterSpec::default(),
            seed: 0,
            engine: Engine::Scanline,
        }
    }
}

/// Why a render could not start.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// The filter parameters are invalid.
    #[error("filter: {0}")]
    Filter(#[from] FilterError),
    /// The method's parameters are invalid.
    #[error("method: {0}")]
    Method(String),
}

/// A scene set up for sampling: screen triangles, their grid, and the filter.
pub struct Prepared {
    /// Screen-space triangles.
    pub tris: Vec<ScreenTriangle>,
    /// Their grid.
    pub grid: TriangleGrid,
    /// The filter.
    pub filter: Arc<dyn Filter>,
}

impl Prepared {
    /// Sets up `scene` for the filter `spec`.
    pub fn new(scene: &Scene, spec: &FilterSpec) -> Result<Prepared, RenderError> {
        Ok(Prepared::with_filter(scene, spec.build()?))
    }

    /// Sets up `scene` for samples of `filter`: triangles are kept, and binned, out to its
    /// radius (the samples' half-length).
    pub fn with_filter(scene: &Scene, filter: Arc<dyn Filter>) -> Prepared {
        let margin = filter.radius();
        let tris = prepare(scene, margin);
        let grid = TriangleGrid::new(&tris, scene.width, scene.height, margin);
        Prepared { tris, grid, filter }
    }

    /// A per-pixel line-sampling engine over this setup.
    pub fn line_engine(&self, scene: &Scene) -> line_pixel::LineEngine<'_> {
        line_pixel::LineEngine::new(
            &self.tris,
            &self.grid,
            self.filter.as_ref(),
            scene.background,
        )
    }
}

/// Renders `scene`. `progress`, if given, is called with the number of rows finished since
/// its last call (from any thread).
pub fn render(
    scene: &Scene,
    options: &RenderOptions,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<Image, RenderError> {
    if options.engine == Engine::Scanline {
        // Only the scanline methods set the scene up here: point sampling and the analytic
        // method have one engine each, below, which sets it up itself.
        let screen = || -> Result<(Arc<dyn Filter>, Vec<ScreenTriangle>), RenderError> {
            let filter = sample_filter(options)?;
            let tris = prepare(scene, filter.radius());
            Ok((filter, tris))
        };
        let (w, h, bg) = (scene.width, scene.height, scene.background);
        match options.method {
            Method::Line | Method::LineCorrected => {
                let (filter, tris) = screen()?;
                let placement = options.method.placement().unwrap_or_default();
                let f = filter.as_ref();
                return Ok(scanline::render_line(
                    &tris,
                    f,
                    placement,
                    (w, h),
                    bg,
                    progress,
                ));
            }
            Method::Regular => {
                let (_, tris) = screen()?;
                return Ok(scanline::regular::render_regular(&tris, w, h, bg, progress));
            }
            Method::Point { .. } | Method::Analytic => {}
        }
    }
    let prepared = Prepared::with_filter(scene, sample_filter(options)?);
    // Methods that are not computed pixel by pixel return here.
    match options.method {
        Method::Point { spp, sampler } => {
            return render_point(&prepared, scene, spp, sampler, options.seed, progress)
        }
        Method::Line | Method::LineCorrected | Method::Regular | Method::Analytic => {}
    }
    let mut image = Image::new(scene.width, scene.height);
    let placement = options.method.placement().unwrap_or_default();
    let engine = prepared.line_engine(scene).with_placement(placement);
    let exact = match options.method {
        Method::Analytic => Some(analytic::Analytic::new(&prepared, scene)?),
        _ => None,
    };
    let width = scene.width;
    let row = |j: u32, out: &mut [[f32; 3]], scratch: &mut RowScratch| {
        for (i, px) in out.iter_mut().enumerate() {
            let i = i as u32;
            let c = match options.method {
                Method::Line | Method::LineCorrected => engine.pixel(i, j, &mut scratch.line).value,
                Method::Analytic => exact
                    .as_ref()
                    .map_or(scene.background, |a| a.pixel(i, j, &mut scratch.analytic)),
                Method::Regular => {
                    regular::pixel(&prepared.tris, &prepared.grid, i, j, scene.background)
                }
                Method::Point { .. } => unreachable!("point sampling returned above"),
            };
            *px = to_pixel(c);
        }
        if let Some(p) = progress {
            p(1);
        }
    };
    for_each_row(&mut image.pixels, width as usize, row);
    Ok(image)
}

/// The filter of `options`, with the longer samples of [`Placement::Distance`] where the
/// method places boundaries so. Distance placement is exact only for a radially symmetric
/// filter (see [`crate::method::placement`]); any other is refused, by name.
fn sample_filter(options: &RenderOptions) -> Result<Arc<dyn Filter>, RenderError> {
    let filter = options.filter.build()?;
    let Some(placement) = options.method.placement() else {
        return Ok(filter);
    };
    let name = filter.describe();
    placement.sample_filter(filter).ok_or_else(|| {
        RenderError::Method(format!(
            "{} needs a radially symmetric filter (gaussian); {name} is separable",
            options.method
        ))
    })
}

/// Per-thread buffers of every method.
#[derive(Default)]
struct RowScratch {
    line: line_pixel::Scratch,
    analytic: analytic::Scratch,
}

/// Supersampling ([`point`]): validates the sample count and runs the engine.
fn render_point(
    prepared: &Prepared,
    scene: &Scene,
    spp: u32,
    sampler: Sampler,
    seed: u64,
    progress: Option<&(dyn Fn(u64) + Sync)>,
) -> Result<Image, RenderError> {
    if !(1..=point::MAX_SPP).contains(&spp) {
        return Err(RenderError::Method(format!(
            "point: samples per pixel must be in 1..={}, got {spp}",
            point::MAX_SPP
        )));
    }
    let engine = point::PointEngine::new(
        &prepared.tris,
        prepared.filter.as_ref(),
        scene.background,
        scene.width,
        scene.height,
        spp,
        sampler,
        seed,
    );
    Ok(engine.render(progress))
}

/// Runs `f(row index, row pixels, scratch)` over every row, in parallel when the `parallel`
/// feature is on. Rows are independent, so the result does not depend on the thread count.
fn for_each_row<S: Default + Send>(
    pixels: &mut [[f32; 3]],
    width: usize,
    f: impl Fn(u32, &mut [[f32; 3]], &mut S) + Sync,
) {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        pixels
            .par_chunks_mut(width)
            .enumerate()
            .for_each_init(S::default, |s, (j, row)| f(j as u32, row, s));
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut s = S::default();
        for (j, row) in pixels.chunks_mut(width).enumerate() {
            f(j as u32, row, &mut s);
        }
    }
}
