//! The front door of the library: render a [`Scene`] with a [`Method`].

use crate::accel::TriangleGrid;
use crate::film::{to_pixel, Image};
use crate::filter::{Filter, FilterError, FilterSpec};
use crate::method::{line_pixel, regular, scanline};
use crate::scene::Scene;
use crate::setup::{prepare, ScreenTriangle};
use std::sync::Arc;

/// An antialiasing method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Line sampling with two perpendicular samples and the cubic blend (the paper's).
    Line,
    /// One point sample at each pixel centre (no antialiasing).
    Regular,
}

impl Method {
    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Method::Line => "line",
            Method::Regular => "regular",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "line" => Ok(Method::Line),
            "regular" => Ok(Method::Regular),
            _ => Err(format!("unknown method '{s}' (expected line or regular)")),
        }
    }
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
    /// Engine (scanline by default).
    pub engine: Engine,
}

impl Default for RenderOptions {
    /// Line sampling with the paper's filter.
    fn default() -> Self {
        RenderOptions {
            method: Method::Line,
            filter: FilterSpec::default(),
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
        let filter = spec.build()?;
        let margin = filter.radius();
        let tris = prepare(scene, margin);
        let grid = TriangleGrid::new(&tris, scene.width, scene.height, margin);
        Ok(Prepared { tris, grid, filter })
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
        let filter = options.filter.build()?;
        let tris = prepare(scene, filter.radius());
        let (w, h, bg) = (scene.width, scene.height, scene.background);
        return Ok(match options.method {
            Method::Line => scanline::render_line(&tris, filter.as_ref(), w, h, bg, progress),
            Method::Regular => scanline::regular::render_regular(&tris, w, h, bg, progress),
        });
    }
    let prepared = Prepared::new(scene, &options.filter)?;
    let mut image = Image::new(scene.width, scene.height);
    let engine = prepared.line_engine(scene);
    let width = scene.width;
    let row = |j: u32, out: &mut [[f32; 3]], scratch: &mut line_pixel::Scratch| {
        for (i, px) in out.iter_mut().enumerate() {
            let i = i as u32;
            let c = match options.method {
                Method::Line => engine.pixel(i, j, scratch).value,
                Method::Regular => {
                    regular::pixel(&prepared.tris, &prepared.grid, i, j, scene.background)
                }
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
