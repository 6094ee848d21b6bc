//! The bands engine: point sampling (supersampling, [`crate::method::point`]), the
//! stochastic reference of Jones & Perry §4, splatted into bands of rows.
//!
//! Each pixel's unit square gets `N` point samples ([`crate::sample::stratified`]); each is
//! shaded with the nearest visible triangle (as [`crate::sample::nearest::shade_point`]:
//! top-left rule on edges, depth ties to the lower source index) and *splatted* into every
//! pixel whose filter covers it, with weight `f(x − cᵢⱼ)` for `cᵢⱼ` that pixel's centre. A
//! pixel's value is the weighted mean of the samples it received,
//!
//! ```text
//! I(i, j) = Σₖ f(xₖ − cᵢⱼ) · L(xₖ) / Σₖ f(xₖ − cᵢⱼ),
//! ```
//!
//! the ratio estimator of `∫∫ f(x − c) L(x) dx` used by the paper ("samples shared between
//! neighbouring pixels by the filter") and by pbrt's film. With `N` samples per unit area the
//! denominator estimates `N·∫∫ f = N`, so for `N → ∞` the value converges to the exact
//! filtered image. Samples are generated in a **halo** of `⌈R⌉` pixels outside the image too,
//! so border pixels see the same sample density as interior ones and converge to the integral
//! over the whole plane (the analytic method's definition), not to one renormalized over the
//! image.
//!
//! **Empty weight.** When no sample has positive total weight in a pixel (only possible for
//! very few samples and a filter much narrower than a pixel, or negative lobes cancelling),
//! the pixel takes the unweighted mean of its own `N` samples (a box filter) rather than
//! dividing by zero.
//!
//! **Determinism.** Source pixel `(i, j)` draws its samples from its own stream seeded by a
//! hash of `(seed, i, j)` ([`crate::sample::rng::pixel_stream`]). The image is computed in
//! fixed bands of [`BAND`] rows; each band re-generates the samples of its halo rows and
//! accumulates its own pixels in a fixed order (source pixels row-major, then sample order),
//! so every floating-point sum is the same whatever the thread count or scheduling. Cost of
//! that choice: the `2⌈R⌉` halo rows of each band are shaded twice (12.5 % more shading for
//! the paper's filter, R = 1, with 16-row bands).
//!
//! **Engine: runs of samples, triangle by triangle.** Shading each sample on its own (the
//! first engine, kept as `tests/per_sample.rs`) walks its grid cell's whole
//! triangle list once per sample. Instead each source row of a band is cut into *runs* of
//! consecutive pixels whose (clamped) position falls in one grid cell — so one candidate
//! list serves the run, the very list each pixel had — of at most [`RUN_SAMPLES`] samples
//! (at least one pixel). A run's samples are generated into a buffer (same streams, same
//! order), then `Run::resolve` (`point/raster.rs`) walks the candidate list once: for each
//! triangle and each *stratum row* its bounds reach (a sub-scanline of `k` cells across the
//! run), it computes the triangle's x-extent on that strip and tests only the samples whose
//! cells meet it, keeping the nearest per sample in a z-buffer `(depth, source, triangle)`.
//! Random samples have no strata: a triangle tests every sample of each pixel its bounds
//! reach. Finally the run is splatted sample by sample in the original order.
//!
//! **Bit-identical to the reference** (checked by `tests/identity.rs`, a property test of
//! every sum's bits). Samples: the same `pixel_stream`/`for_each_sample` calls, positions
//! `si + u`, `sj + v`. Visibility: per sample, the same triangles in the same (increasing)
//! order meet the same bounds test, [`ScreenTriangle::contains`] (top-left rule) and tuple
//! comparison of `(depth, source)` as in [`crate::sample::nearest::shade_point`]; strips and
//! cell ranges only drop samples that the bounds or the edges reject, and are widened by a
//! slack (≥ 1e-9 px, plus 1e-12 of the coordinates) far above rounding. Colour: the
//! winner's `shade(x, y)` (colour plane times texture). Sums: the same filter calls and additions, in source-pixel
//! row-major then sample order. Only samples that reach no pixel of the band may go
//! unresolved (the reference skipped them too).
//!
//! **Measured** (`linesample bench --scenes starburst-512,comb-512,random1e4-512 --methods
//! line,point:16,point:256 --runs 3 --threads 1`; `docs/benchmarks.md`, "Point sampler"):
//! 1.1–1.7× faster than the first engine on starburst and comb, 1.6–2.2× on 10⁴ random
//! triangles, at 16 and 256 samples (the range over repeated runs on a shared machine).
//! Visibility was only 14 % (starburst) to 37 % (10⁴ triangles) of the first engine's time
//! and is now 6–9 %. What remains is the splat and the sample generation, fixed by
//! bit-identity: four filter calls per sample for the paper's Gaussian (a 2 × 2 block of
//! centres in range), `exp` in π/4 of them; the filter alone is ~45 % of a render (`perf`,
//! starburst point:16 and comb point:256). `f64::ceil`/`floor` were libm calls on x86-64's
//! baseline (9 % of the first engine): the splat ranges use exact integer versions.
//!
//! **Memory.** Per band being computed: its sums (`16·width` pixels × 56 bytes) and one run,
//! `max(RUN_SAMPLES, N)` samples × 32 bytes (positions and z-buffer): 64 KiB up to N = 2048,
//! 32 MiB at [`MAX_SPP`](crate::method::point::MAX_SPP). Nothing grows with `N × image`.

mod runs;
pub mod subrows;

use super::{for_each_chunk_from, Progress};
use crate::accel::{TriangleGrid, CELL};
use crate::film::{to_pixel, Image};
use crate::filter::Filter;
use crate::sample::rng::pixel_stream;
use crate::sample::stratified::{for_each_sample, Sampler};
use crate::setup::ScreenTriangle;
use glam::DVec3;
use runs::{ceil_i64, floor_i64, Layout, Run, NONE};

/// Rows per band, the unit of parallel work (see the module docs).
pub const BAND: u32 = 16;

/// Most samples resolved together (a run of pixels of one source row, or one pixel when
/// `N` is larger). 2048 holds a whole 8-pixel grid cell up to `N = 256` in ~64 KiB of
/// buffers (positions, z-buffer), within a core's L2 cache.
pub const RUN_SAMPLES: u32 = 2048;

/// Margin of the grid the engine reads for a filter of radius `r`: `max(R, 1)`, so that the
/// cell of a sample's source pixel (clamped into the image) lists every triangle that can
/// contain a sample within R of an image pixel centre, halo pixels included (the derivation
/// is in `docs/metrics.md`, "Point sampling").
pub fn grid_margin(r: f64) -> f64 {
    r.max(1.0)
}

/// A point-sampling render: the frame's parts the engine reads and the method's parameters.
#[derive(Clone, Copy)]
pub struct Supersampler<'a> {
    /// Screen triangles.
    pub tris: &'a [ScreenTriangle],
    /// Their grid, with margin [`grid_margin`].
    pub grid: &'a TriangleGrid,
    /// The filter.
    pub filter: &'a Filter,
    /// Background colour.
    pub background: DVec3,
    /// Image size.
    pub size: (u32, u32),
    /// Samples per pixel area, in `1..=`[`crate::method::point::MAX_SPP`].
    pub spp: u32,
    /// Their pattern.
    pub sampler: Sampler,
    /// Seed of every pixel's stream.
    pub seed: u64,
}

impl Supersampler<'_> {
    /// Renders the whole image. `progress`, if given, is told of the rows finished.
    pub fn render(&self, progress: Progress<'_>) -> Image {
        self.render_rows(0..self.size.1, progress)
    }

    /// Renders the rows `rows` only (starting on a band of [`BAND`] rows, ending on one or
    /// at the last row): a `width × rows.len()` image.
    pub fn render_rows(&self, rows: std::ops::Range<u32>, progress: Progress<'_>) -> Image {
        PointEngine::new(self).render(rows, progress)
    }
}

/// The engine over a [`Supersampler`]'s parts.
struct PointEngine<'a> {
    tris: &'a [ScreenTriangle],
    grid: &'a TriangleGrid,
    filter: &'a Filter,
    background: DVec3,
    width: u32,
    height: u32,
    spp: u32,
    sampler: Sampler,
    seed: u64,
    halo: i64,
    layout: Layout,
}

/// Per-pixel sums of one band.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Accum {
    /// `Σ w·L`.
    sum: DVec3,
    /// `Σ w`.
    weight: f64,
    /// Sum of the pixel's own samples (the empty-weight fallback).
    pub(super) own: DVec3,
}

/// A band's pixels from their sums: the ratio estimator `Σ w·L / Σ w`, or the mean of the
/// pixel's own `spp` samples where no weight reached it (see the module docs).
pub(super) fn resolve_sums(acc: &[Accum], spp: u32, out: &mut [[f32; 3]]) {
    let inv_n = 1.0 / spp as f64;
    for (px, a) in out.iter_mut().zip(acc) {
        let value = if a.weight > 0.0 {
            a.sum / a.weight
        } else {
            a.own * inv_n
        };
        *px = to_pixel(value);
    }
}

/// The output pixels of a band's rows `j0..j1` (of an image `width` wide) whose centre
/// `(i + ½, j + ½)` is within `R` of a sample: columns `i0..=i1`, rows `j0..=j1` (empty
/// where it reaches none).
pub(super) struct Reach {
    i: (i64, i64),
    j: (i64, i64),
    /// The band's first row.
    top: i64,
}

impl Reach {
    /// The reach of the sample at `(x, y)` with filter radius `r`.
    pub(super) fn of((x, y): (f64, f64), r: f64, width: i64, (j0, j1): (i64, i64)) -> Reach {
        Reach {
            i: (
                ceil_i64(x - 0.5 - r).max(0),
                floor_i64(x - 0.5 + r).min(width - 1),
            ),
            j: (
                ceil_i64(y - 0.5 - r).max(j0),
                floor_i64(y - 0.5 + r).min(j1 - 1),
            ),
            top: j0,
        }
    }

    /// Whether it reaches no pixel of the band.
    pub(super) fn is_empty(&self) -> bool {
        self.i.0 > self.i.1 || self.j.0 > self.j.1
    }

    /// Adds the sample of colour `c` at `(x, y)` to the sums `acc` (rows of `w` pixels) of
    /// the pixels it reaches, weighted by `filter`, row by row.
    pub(super) fn splat(
        &self,
        filter: &Filter,
        (x, y): (f64, f64),
        c: DVec3,
        w: usize,
        acc: &mut [Accum],
    ) {
        for j in self.j.0..=self.j.1 {
            let dy = y - (j as f64 + 0.5);
            let row = (j - self.top) as usize * w;
            for i in self.i.0..=self.i.1 {
                let wgt = filter.evaluate(x - (i as f64 + 0.5), dy);
                if wgt != 0.0 {
                    let a = &mut acc[row + i as usize];
                    a.sum += c * wgt;
                    a.weight += wgt;
                }
            }
        }
    }
}

impl<'a> PointEngine<'a> {
    /// The engine of `s`.
    fn new(s: &Supersampler<'a>) -> Self {
        let spp = s.spp.max(1);
        PointEngine {
            tris: s.tris,
            grid: s.grid,
            filter: s.filter,
            background: s.background,
            width: s.size.0,
            height: s.size.1,
            spp,
            sampler: s.sampler,
            seed: s.seed,
            halo: s.filter.radius().ceil() as i64,
            layout: Layout::new(s.sampler, spp),
        }
    }

    /// Renders the whole image in bands of [`BAND`] rows.
    fn render(&self, rows: std::ops::Range<u32>, progress: Progress<'_>) -> Image {
        let mut image = Image::new(self.width, rows.len() as u32);
        if self.width == 0 || rows.is_empty() {
            return image;
        }
        let band_len = (BAND * self.width) as usize;
        let work = |b: usize, out: &mut [[f32; 3]], _: &mut ()| {
            let j0 = b as u32 * BAND;
            self.band(j0, out, progress);
            if let Some(p) = progress {
                p((out.len() / self.width as usize) as u64);
            }
        };
        let first = (rows.start / BAND) as usize;
        for_each_chunk_from(&mut image.pixels, band_len, first, work);
        image
    }

    /// Computes the rows `j0 .. j0 + out.len()/width` into `out`.
    fn band(&self, j0: u32, out: &mut [[f32; 3]], progress: Progress<'_>) {
        let rows = (out.len() / self.width as usize) as u32;
        let acc = self.accumulate(j0, rows, progress);
        resolve_sums(&acc, self.spp, out);
    }

    /// The sums of rows `j0 .. j0 + rows`: source rows of the band and its halo in order, each
    /// cut into runs ([`Self::runs`]) whose samples are generated, resolved triangle by
    /// triangle ([`Run::resolve`]) and splatted in the reference order.
    fn accumulate(&self, j0: u32, rows: u32, progress: Progress<'_>) -> Vec<Accum> {
        let w = self.width as usize;
        let mut acc = vec![Accum::default(); rows as usize * w];
        let (h, r) = (self.halo, self.filter.radius());
        let (j0i, j1i) = (j0 as i64, (j0 + rows) as i64);
        let wf = self.width as f64;
        let slack = 1e-9 * (4.0 + r + wf + j1i as f64);
        // A sample is needed when it reaches a pixel of the band (within R of a centre) or
        // is an image pixel's own: nothing outside this box, widened by a margin far above
        // rounding, is.
        let clip = [
            (0.5 - r).min(0.0) - slack,
            (j0i as f64 + 0.5 - r).min(j0i as f64) - slack,
            (wf - 0.5 + r).max(wf) + slack,
            (j1i as f64 - 0.5 + r).max(j1i as f64) + slack,
        ];
        let mut run = Run::default();
        for sj in j0i - h..j1i + h {
            let cy = sj.clamp(0, self.height as i64 - 1) as u32;
            for (si0, si1) in self.runs() {
                // Told of no rows, once a run: a callback that cancels (Python's Ctrl-C)
                // stops the band here, not after its BAND rows (5 s of `point:1024` at
                // 2048², issue 33).
                if let Some(p) = progress {
                    p(0);
                }
                let cx = si0.clamp(0, self.width as i64 - 1) as u32;
                run.clear();
                for si in si0..si1 {
                    let mut rng = pixel_stream(self.seed, si, sj);
                    for_each_sample(self.sampler, self.spp, &mut rng, |u, v| {
                        run.xs.push(si as f64 + u);
                        run.ys.push(sj as f64 + v);
                    });
                }
                let candidates = self.grid.candidates(cx, cy);
                run.resolve(self.tris, candidates, (si0, sj), &self.layout, clip);
                self.splat(&run, (si0, sj), (j0i, j1i), &mut acc);
            }
        }
        acc
    }

    /// The runs of one source row, `[si0, si1)` from `−halo` to `width + halo`: consecutive
    /// pixels whose clamped position shares a grid cell (so one candidate list serves them
    /// all, the list each had in the reference), at most [`RUN_SAMPLES`] samples (or one
    /// pixel) each.
    fn runs(&self) -> impl Iterator<Item = (i64, i64)> + '_ {
        let (h, w) = (self.halo, self.width as i64);
        let most = (RUN_SAMPLES / self.spp).max(1) as i64;
        let cell = move |si: i64| si.clamp(0, w - 1) / CELL as i64;
        let mut si0 = -h;
        std::iter::from_fn(move || {
            if si0 >= w + h {
                return None;
            }
            let mut si1 = si0 + 1;
            while si1 < w + h && si1 - si0 < most && cell(si1) == cell(si0) {
                si1 += 1;
            }
            let run = (si0, si1);
            si0 = si1;
            Some(run)
        })
    }

    /// Adds a resolved run's samples to the band's sums, in sample order: each shaded as
    /// `shade_point` would, then weighted into the pixels whose filter covers it — the
    /// reference's arithmetic in the reference's order, so every sum is bit-identical.
    fn splat(&self, run: &Run, (si0, sj): (i64, i64), (j0i, j1i): (i64, i64), acc: &mut [Accum]) {
        let (w, r, n) = (self.width as usize, self.filter.radius(), self.spp as usize);
        for (p, chunk) in run.xs.chunks(n).enumerate() {
            let si = si0 + p as i64;
            let own = (si >= 0 && si < self.width as i64 && sj >= j0i && sj < j1i)
                .then(|| (sj - j0i) as usize * w + si as usize);
            for (s, &x) in chunk.iter().enumerate() {
                let k = p * n + s;
                let y = run.ys[k];
                let reach = Reach::of((x, y), r, self.width as i64, (j0i, j1i));
                if reach.is_empty() && own.is_none() {
                    continue; // reaches no pixel of this band
                }
                let c = match run.tri[k] {
                    NONE => self.background,
                    t => self.tris[t as usize].shade(x, y),
                };
                if let Some(o) = own {
                    acc[o].own += c;
                }
                reach.splat(self.filter, (x, y), c, w, acc);
            }
        }
    }
}

#[cfg(test)]
mod tests;
