//! A prepared frame: a scene set up once for sampling with one filter, rendered by any number
//! of methods.
//!
//! Setting a scene up — projecting and clipping its triangles, building their edge
//! equations and depth planes ([`crate::setup`]), binning them ([`crate::accel`]), building
//! the filter's tables ([`crate::filter`]) — is the same work for every method, so a
//! [`Frame`] does it once and the estimators and engines read it ([`crate::engine`]). A front
//! end that renders one scene with five methods builds one frame.
//!
//! **Reach.** Methods look at triangles out to different distances beyond the image: every
//! method to the filter's radius `R`, `line:corrected` to its longer samples' `R·√2`
//! ([`Placement::sample_half_length`]). The frame keeps the triangles out to the widest reach
//! that any method can use with its filter ([`Frame::reach`]); a method that looks less far
//! gets the triangles beyond its own reach too, which lie outside all of its samples and
//! change nothing (`frame_reach_does_not_change_images` in the engine tests renders a scene
//! with triangles between `R` and `R·√2` outside the image both ways and compares the bits).
//! Grids are built on first use, one per margin, and kept ([`Frame::grid`]).

use crate::accel::TriangleGrid;
use crate::filter::{Filter, FilterError, FilterSpec};
use crate::method::motion::Motion;
use crate::method::placement::Placement;
use crate::scene::Scene;
use crate::setup::{prepare, ScreenTexture, ScreenTriangle};
use glam::DVec3;
use std::sync::{Arc, Mutex};

/// A scene set up for sampling with one filter (see the module docs).
#[derive(Debug)]
pub struct Frame {
    width: u32,
    height: u32,
    background: DVec3,
    spec: FilterSpec,
    filter: Filter,
    reach: f64,
    triangles: Vec<ScreenTriangle>,
    /// Whether any screen triangle is textured (the scanline engine then hands line
    /// sampling to the per-pixel engine, [`crate::engine`]).
    textured: bool,
    /// Grids by margin (its bits), built on first use.
    grids: Mutex<Vec<(u64, Arc<TriangleGrid>)>>,
    /// The moving scene, where something moves ([`Frame::motion`]).
    motion: Option<Motion>,
}

impl Frame {
    /// Sets `scene` up for the filter `spec` (validated: an invalid filter is refused here).
    pub fn new(scene: &Scene, spec: &FilterSpec) -> Result<Frame, FilterError> {
        let filter = spec.build()?;
        Ok(Frame::with_filter(scene, *spec, filter))
    }

    /// Sets `scene` up for `filter`, built from `spec`.
    fn with_filter(scene: &Scene, spec: FilterSpec, filter: Filter) -> Frame {
        let reach = widest_reach(&filter);
        // A moving scene's static triangles are where they are at mid-shutter (what
        // `regular` shows, issue 31), set up before the motion's copy of the scene is made,
        // so that the two copies are not held at once.
        let triangles = if scene.is_moving() {
            prepare(&scene.at(0.5), reach)
        } else {
            prepare(scene, reach)
        };
        let motion = Motion::new(scene, reach);
        Frame {
            width: scene.width,
            height: scene.height,
            background: scene.background,
            spec,
            textured: triangles.iter().any(|t| t.tex.is_some()),
            triangles,
            filter,
            reach,
            grids: Mutex::new(Vec::new()),
            motion,
        }
    }

    /// The moving scene prepared for motion blur, or `None` when nothing moves (issue 31;
    /// [`crate::method::motion`]). Where it is `Some`, [`Frame::triangles`] are the scene at
    /// mid-shutter.
    pub fn motion(&self) -> Option<&Motion> {
        self.motion.as_ref()
    }

    /// Image width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Background colour (linear RGB), where no triangle is.
    pub fn background(&self) -> DVec3 {
        self.background
    }

    /// The filter as it was asked for.
    pub fn filter_spec(&self) -> &FilterSpec {
        &self.spec
    }

    /// The filter, with its tables.
    pub fn filter(&self) -> &Filter {
        &self.filter
    }

    /// How far beyond the image triangles were kept, in pixels.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// The screen-space triangles, in source order.
    pub fn triangles(&self) -> &[ScreenTriangle] {
        &self.triangles
    }

    /// Whether any of [`Frame::triangles`] is textured.
    pub fn is_textured(&self) -> bool {
        self.textured
    }

    /// The triangles binned with bounds expanded by `margin`, built on first use and shared
    /// afterwards (the triangles themselves reach only [`Frame::reach`] beyond the image).
    pub fn grid(&self, margin: f64) -> Arc<TriangleGrid> {
        let key = margin.to_bits();
        let mut grids = self.grids.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, g)) = grids.iter().find(|(k, _)| *k == key) {
            return g.clone();
        }
        let g = Arc::new(TriangleGrid::new(
            &self.triangles,
            self.width,
            self.height,
            margin,
        ));
        grids.push((key, g.clone()));
        g
    }
}

/// What a render of a scene will hold in memory at the most, estimated before anything is
/// set up, so that a front end can refuse a render beyond its budget up front.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MemoryEstimate {
    /// The film (linear RGB `f32`) and an 8-bit copy for PNG output.
    pub image: u64,
    /// The screen triangles: one per source triangle (clipping and perspective colour
    /// subdivision can make more; most scenes make fewer, outside the view), and a textured
    /// one's texture planes ([`crate::setup::ScreenTexture`], boxed), with the filter's
    /// tables ([`FILTER_TABLE_BYTES`]). The textures' texels are the scene's, shared, and
    /// not counted.
    pub triangles: u64,
    /// The lists that find a pixel's or a line's triangles, whichever an engine builds: the
    /// triangle grid of the per-pixel engines (its cell offsets and an entry per 8-pixel
    /// cell each triangle's bounds meet, [`grid_entries`]) or the scanline engines' band
    /// lists ([`LIST_BYTES_PER_TRIANGLE`] a triangle of a few pixels), the larger; for one
    /// method on one engine (`crate::render::memory_estimate`), what that engine builds.
    pub lists: u64,
    /// Per-pixel flags beyond the image: `line:hybrid`'s mask (two bytes a pixel), else 0.
    pub mask: u64,
}

/// The most bytes a filter's tables hold ([`Filter`]): the Gaussian's two angle tables
/// of at most 16 384 middle cubics (32 bytes each) and 1 025 ends, about 1.08 MiB; the
/// separable profiles' are smaller. Counted with the triangles, as part of the frame.
pub const FILTER_TABLE_BYTES: u64 = 5 << 18;

/// How far beyond a triangle's bounds the grids reach, in pixels, counted by
/// [`grid_entries`]: the farthest any method looks (`widest_reach`: 2.2 px for the
/// Gaussian under distance placement), rounded up.
pub const GRID_REACH: f64 = 3.0;

/// The entries of a triangle grid of `scene` (8-pixel cells, [`crate::accel::CELL`]): for each
/// triangle, the cells its screen bounds, grown by [`GRID_REACH`], meet inside the image. A
/// triangle of a few pixels meets one to four cells, a large one thousands (issue 30: the
/// `deep` built-in's 10⁵ triangles ±800 px wide at 1024² make 2·10⁹ entries, 8 GB, where the
/// estimate counted four a triangle). Under a camera the vertices are projected; a triangle
/// reaching behind the near plane counts as covering the image. `O(triangles)`, before
/// anything is set up.
pub fn grid_entries(scene: &Scene) -> u64 {
    grid_entries_by_row(scene)
        .into_iter()
        .fold(0u64, u64::saturating_add)
}

/// [`grid_entries`] per row of 8-pixel cells (`O(triangles + rows)`): what
/// [`grid_window_bytes`] sizes a window of rows by.
fn grid_entries_by_row(scene: &Scene) -> Vec<u64> {
    let cell = crate::accel::CELL as f64;
    let (cols, rows) = (
        (scene.width as f64 / cell).ceil(),
        (scene.height as f64 / cell).ceil(),
    );
    // The cells `lo..=hi` along a side of `n` cells that `[a, b]`, grown by the reach, meets.
    let span = |a: f64, b: f64, n: f64| {
        let lo = ((a - GRID_REACH) / cell).floor().max(0.0);
        let hi = ((b + GRID_REACH) / cell).floor().min(n - 1.0);
        (lo <= hi).then_some((lo, hi))
    };
    // A box not known to be finite covers the whole image.
    let spans = screen_boxes(scene).filter_map(|b| {
        let Some([x0, y0, x1, y1]) = b else {
            return (rows > 0.0).then(|| (0..=rows as u32 - 1, cols as u64));
        };
        let ((lo, hi), (r0, r1)) = (span(x0, x1, cols)?, span(y0, y1, rows)?);
        Some((r0 as u32..=r1 as u32, (hi - lo + 1.0) as u64))
    });
    crate::accel::per_row(rows as usize, spans)
}

/// The entries of lists of triangles by bands of `rows` image rows (the scanline engines'
/// row bands and strips): for each triangle, the bands its screen bounds, grown by `reach`
/// pixels, meet inside the image (a triangle reaching behind a camera's near plane, all of
/// them). `O(triangles)`, before anything is set up.
pub fn band_entries(scene: &Scene, rows: u32, reach: f64) -> u64 {
    let h = scene.height as f64;
    let rows = rows.max(1) as f64;
    let all = (h / rows).ceil();
    screen_boxes(scene)
        .map(|b| match b {
            None => all as u64,
            Some([_, y0, _, y1]) => {
                let lo = ((y0 - reach) / rows).floor().max(0.0);
                let hi = ((y1 + reach) / rows).floor().min(all - 1.0);
                (hi - lo + 1.0).max(0.0) as u64
            }
        })
        .fold(0u64, u64::saturating_add)
}

/// Each triangle's screen bounds `[x0, y0, x1, y1]` before clipping (under a camera its
/// projected vertices'), or `None` where they are not known to be finite (a vertex behind
/// the near plane): what the estimates count as covering the whole image.
fn screen_boxes(scene: &Scene) -> impl Iterator<Item = Option<[f64; 4]>> + '_ {
    scene.triangles.iter().map(|t| {
        let p = match &scene.camera {
            None => t.v.map(|v| (v.x, v.y)),
            Some(cam) => {
                let view = t.v.map(|v| cam.to_view(v));
                if !view.iter().all(|v| v.z >= cam.near() && v.z > 0.0) {
                    return None;
                }
                view.map(|v| {
                    let p = cam.project(v);
                    (p.x, p.y)
                })
            }
        };
        let b = [
            p[0].0.min(p[1].0).min(p[2].0),
            p[0].1.min(p[1].1).min(p[2].1),
            p[0].0.max(p[1].0).max(p[2].0),
            p[0].1.max(p[1].1).max(p[2].1),
        ];
        b.iter().all(|x| x.is_finite()).then_some(b)
    })
}

/// The bytes of a triangle grid of `scene` ([`crate::accel::TriangleGrid`]): its cell
/// offsets, built twice (counts, and the fill cursor), and an entry per cell each triangle
/// meets ([`grid_entries`]).
pub fn grid_bytes(scene: &Scene) -> u64 {
    grid_bytes_with(scene, grid_entries(scene))
}

/// [`grid_bytes`] of a grid of `scene` holding `entries` entries.
fn grid_bytes_with(scene: &Scene, entries: u64) -> u64 {
    let cells = (scene.width as u64).div_ceil(8) * (scene.height as u64).div_ceil(8);
    (cells + 1) * 8 + entries.saturating_mul(4)
}

/// The most grid bytes a render holds at once when grids larger than `budget` are built in
/// windows of whole `quantum`s of rows that fit `budget` (the engines' windowed grid jobs,
/// `engine::GRID_WINDOW_BYTES`): the whole grid where it fits, else `budget` plus the
/// largest quantum's entries with `halo` rows of cells on each side (a window of one quantum
/// may exceed the budget), plus the cell offsets. Counted per row of cells from the
/// triangles' bounds grown by [`GRID_REACH`], as [`grid_entries`] counts.
pub fn grid_window_bytes(scene: &Scene, budget: u64, quantum: u32, halo: u32) -> u64 {
    let per_row = grid_entries_by_row(scene);
    let whole = grid_bytes_with(scene, per_row.iter().copied().fold(0, u64::saturating_add));
    if whole <= budget {
        return whole;
    }
    let cell = crate::accel::CELL;
    let rows = per_row.len();
    let span = (quantum.div_ceil(cell) + 2 * halo.div_ceil(cell) + 1) as usize;
    let largest = per_row
        .windows(span.min(rows).max(1))
        .map(|r| r.iter().sum::<u64>())
        .max()
        .unwrap_or(0);
    (grid_bytes_with(scene, largest) + budget).min(whole)
}

/// The scanline engines' band lists per triangle of a few pixels, in bytes: the row bands'
/// entries (an index and the across-the-line bounds, 20 bytes; 1.62 entries a triangle on the
/// dense random scenes at 1024² and 2048², counted as 2), the line engine's strip lists (4
/// bytes; 3.1–3.5 entries there, counted as 4), and while they are built each triangle's band
/// range (8 bytes) and the binning's (bin, item) pairs (8 bytes an entry).
pub const LIST_BYTES_PER_TRIANGLE: u64 = 2 * 20 + 4 * 4 + 8 + 2 * 8;

impl MemoryEstimate {
    /// The estimate for rendering `scene` (the per-thread buffers of every engine are
    /// `O(width)` and not counted).
    pub fn of(scene: &Scene) -> MemoryEstimate {
        let n = scene.triangles.len() as u64;
        let cells = (scene.width as u64).div_ceil(8) * (scene.height as u64).div_ceil(8);
        let lists = (cells + 1) * 4 + (grid_entries(scene) * 4).max(n * LIST_BYTES_PER_TRIANGLE);
        MemoryEstimate::with_lists(scene, lists, 0)
    }

    /// The image and the triangles of rendering `scene`, with `lists` and `mask` bytes as a
    /// caller that knows the engine counts them (`crate::render::memory_estimate`).
    pub fn with_lists(scene: &Scene, lists: u64, mask: u64) -> MemoryEstimate {
        let pixels = scene.width as u64 * scene.height as u64;
        let n = scene.triangles.len() as u64;
        let textured = scene.triangles.iter().filter(|t| t.tex.is_some()).count() as u64;
        MemoryEstimate {
            image: pixels * (12 + 3),
            triangles: n * std::mem::size_of::<ScreenTriangle>() as u64
                + textured * std::mem::size_of::<ScreenTexture>() as u64
                + FILTER_TABLE_BYTES,
            lists,
            mask,
        }
    }

    /// The estimate for rendering `scene` in bands of `band_rows` rows streamed to a file
    /// ([`crate::render::render_bands`]): the image part is the pixels held at once instead
    /// of the image, `band_rows + 3 · band_unit` rows of 12 bytes a pixel
    /// ([`crate::Renderer::render_bands`]: the band and the rows kept over, one window
    /// waiting, one being rendered), where a band's unit is at most `band_rows + 63`
    /// rows (it is rounded up to whole chunks, and no engine's chunk exceeds 64 rows), plus
    /// one row of the encoder (12 bytes a pixel). Capped at the in-memory figure.
    pub fn streamed(scene: &Scene, band_rows: u32) -> MemoryEstimate {
        MemoryEstimate::of(scene).in_bands(scene.width, band_rows)
    }

    /// This estimate with the image part of [`MemoryEstimate::streamed`]: the rows held at
    /// once by a render `width` pixels wide streamed in bands of `band_rows` rows.
    pub fn in_bands(self, width: u32, band_rows: u32) -> MemoryEstimate {
        let band = band_rows.max(1) as u64;
        let rows = band + 3 * (band + 63) + 1;
        MemoryEstimate {
            image: (rows * width as u64 * 12).min(self.image),
            ..self
        }
    }

    /// The sum.
    pub fn total(&self) -> u64 {
        self.image
            .saturating_add(self.triangles)
            .saturating_add(self.lists)
            .saturating_add(self.mask)
    }
}

/// The farthest any method looks beyond the image with `filter`: the longer samples of
/// distance placement where the filter admits it, else the filter's radius.
fn widest_reach(filter: &Filter) -> f64 {
    let r = filter.radius();
    if Placement::Distance.accepts(filter) {
        Placement::Distance.sample_half_length(r)
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin::{generate, BuiltinOptions};

    /// A streamed render counts the rows it holds, not the image: at 16384² with bands of
    /// 128 rows (`band_rows_for`: 32 MiB is 170 rows, rounded down to 64s), 128 + 3·191 + 1
    /// rows of 12-byte pixels, 132 MiB against the image's 3.75 GiB; a band taller than the
    /// image counts the image.
    #[test]
    fn a_streamed_estimate_counts_the_band_not_the_image() {
        let o = BuiltinOptions {
            width: Some(16384),
            height: Some(16384),
            ..Default::default()
        };
        let scene = generate("starburst", &o).unwrap().validate().unwrap();
        let band = crate::render::band_rows_for(16384);
        assert_eq!(band, 128);
        let whole = MemoryEstimate::of(&scene);
        let streamed = MemoryEstimate::streamed(&scene, band);
        assert_eq!(whole.image, 16384 * 16384 * 15);
        assert_eq!(streamed.image, (128 + 3 * 191 + 1) * 16384 * 12);
        assert_eq!(crate::render::band_rows_for(300), 9280);
        assert_eq!(crate::render::band_rows_for(u32::MAX), 64);
        assert_eq!(
            (streamed.triangles, streamed.lists),
            (whole.triangles, whole.lists)
        );
        assert_eq!(MemoryEstimate::streamed(&scene, 1 << 20).image, whole.image);
    }

    /// The estimate counts the grid's entries at least as the grid holds them, for large
    /// triangles too (it counted four cells a triangle, and the `deep` built-in's 10⁵
    /// triangles at 1024² hold ~10⁴ each: issue 30), within a small factor, on scenes in
    /// pixel space of large, thin and tiling triangles: the grid at the widest reach any
    /// method builds is inside it.
    #[test]
    fn the_estimate_counts_the_grid_of_large_triangles() {
        let sized = |w: u32, count: u32| BuiltinOptions {
            width: Some(w),
            height: Some(w),
            count: Some(count),
            ..Default::default()
        };
        let deep = generate("deep", &sized(256, 2000))
            .unwrap()
            .validate()
            .unwrap();
        let thin = generate("random", &sized(256, 2000))
            .unwrap()
            .validate()
            .unwrap();
        let tiles = generate("tiles", &sized(64, 4))
            .unwrap()
            .validate()
            .unwrap();
        for scene in [&deep, &thin, &tiles] {
            let frame = Frame::new(scene, &crate::filter::FilterSpec::default()).unwrap();
            let reach = widest_reach(frame.filter());
            let built = frame.grid(reach).entries() as u64;
            let counted = grid_entries(scene);
            assert!(
                built <= counted && counted <= 3 * built.max(1),
                "{built} {counted}"
            );
        }
        // Every deep triangle meets hundreds of cells; a thin one one to four.
        assert!(grid_entries(&deep) > 2000 * 100);
        assert!(grid_entries(&thin) <= 2000 * 9);
        let e = MemoryEstimate::of(&deep);
        assert!(e.lists >= grid_entries(&deep) * 4);
    }
}
