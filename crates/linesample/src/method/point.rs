//! Point sampling (supersampling): the stochastic reference of Jones & Perry §4.
//!
//! Each pixel's unit square gets `N` point samples ([`crate::sample::stratified`]); each is
//! shaded with the nearest visible triangle ([`shade_point`]: top-left rule on edges, depth
//! ties to the lower source index) and *splatted* into every pixel whose filter covers it,
//! with weight `f(x − cᵢⱼ)` for `cᵢⱼ` that pixel's centre. A pixel's value is the weighted
//! mean of the samples it received,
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

use crate::accel::TriangleGrid;
use crate::film::{to_pixel, Image};
use crate::filter::Filter;
use crate::sample::point::shade_point;
use crate::sample::rng::pixel_stream;
use crate::sample::stratified::{for_each_sample, Sampler};
use crate::setup::ScreenTriangle;
use glam::DVec3;

/// Rows per band, the unit of parallel work (see the module docs).
pub const BAND: u32 = 16;

/// Largest accepted samples per pixel (2²⁰): beyond it a render takes hours, and a typo is
/// likelier than intent.
pub const MAX_SPP: u32 = 1 << 20;

/// The supersampling engine over a set of screen triangles.
pub struct PointEngine<'a> {
    tris: &'a [ScreenTriangle],
    grid: TriangleGrid,
    filter: &'a dyn Filter,
    background: DVec3,
    width: u32,
    height: u32,
    spp: u32,
    sampler: Sampler,
    seed: u64,
    halo: i64,
}

/// Per-pixel sums of one band.
#[derive(Clone, Copy, Default)]
struct Accum {
    /// `Σ w·L`.
    sum: DVec3,
    /// `Σ w`.
    weight: f64,
    /// Sum of the pixel's own samples (the empty-weight fallback).
    own: DVec3,
}

impl<'a> PointEngine<'a> {
    /// An engine for a `width × height` image. `spp` must be in `1..=MAX_SPP` (checked by
    /// [`crate::render::render`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        tris: &'a [ScreenTriangle],
        filter: &'a dyn Filter,
        background: DVec3,
        width: u32,
        height: u32,
        spp: u32,
        sampler: Sampler,
        seed: u64,
    ) -> Self {
        let r = filter.radius();
        // Its own grid, with margin max(R, 1): then the cell of a sample's source pixel
        // (clamped into the image) lists every triangle that can contain a sample within R
        // of an image pixel centre, halo pixels included (the derivation is in
        // `docs/metrics.md`, "Point sampling").
        let grid = TriangleGrid::new(tris, width, height, r.max(1.0));
        PointEngine {
            tris,
            grid,
            filter,
            background,
            width,
            height,
            spp: spp.max(1),
            sampler,
            seed,
            halo: r.ceil() as i64,
        }
    }

    /// Renders the whole image. `progress`, if given, is called with the rows finished.
    pub fn render(&self, progress: Option<&(dyn Fn(u64) + Sync)>) -> Image {
        let mut image = Image::new(self.width, self.height);
        let band_len = (BAND * self.width) as usize;
        let work = |b: usize, out: &mut [[f32; 3]]| {
            let j0 = b as u32 * BAND;
            self.band(j0, out);
            if let Some(p) = progress {
                p((out.len() / self.width as usize) as u64);
            }
        };
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            image
                .pixels
                .par_chunks_mut(band_len)
                .enumerate()
                .for_each(|(b, out)| work(b, out));
        }
        #[cfg(not(feature = "parallel"))]
        for (b, out) in image.pixels.chunks_mut(band_len).enumerate() {
            work(b, out);
        }
        image
    }

    /// Computes the rows `j0 .. j0 + out.len()/width` into `out`.
    fn band(&self, j0: u32, out: &mut [[f32; 3]]) {
        let w = self.width as usize;
        let rows = (out.len() / w) as u32;
        let mut acc = vec![Accum::default(); out.len()];
        let (h, r) = (self.halo, self.filter.radius());
        let (j0i, j1i) = (j0 as i64, (j0 + rows) as i64);
        for sj in j0i - h..j1i + h {
            for si in -h..self.width as i64 + h {
                let candidates = self.grid.candidates(
                    si.clamp(0, self.width as i64 - 1) as u32,
                    sj.clamp(0, self.height as i64 - 1) as u32,
                );
                let own = (si >= 0 && si < self.width as i64 && sj >= j0i && sj < j1i)
                    .then(|| (sj - j0i) as usize * w + si as usize);
                let mut rng = pixel_stream(self.seed, si, sj);
                for_each_sample(self.sampler, self.spp, &mut rng, |u, v| {
                    let (x, y) = (si as f64 + u, sj as f64 + v);
                    // Output pixels whose centre (i + ½, j + ½) is within R of the sample.
                    let i_lo = ((x - 0.5 - r).ceil() as i64).max(0);
                    let i_hi = ((x - 0.5 + r).floor() as i64).min(self.width as i64 - 1);
                    let j_lo = ((y - 0.5 - r).ceil() as i64).max(j0i);
                    let j_hi = ((y - 0.5 + r).floor() as i64).min(j1i - 1);
                    if (i_lo > i_hi || j_lo > j_hi) && own.is_none() {
                        return; // reaches no pixel of this band: no need to shade it
                    }
                    let c =
                        shade_point(self.tris, candidates.iter().copied(), x, y, self.background);
                    if let Some(k) = own {
                        acc[k].own += c;
                    }
                    for j in j_lo..=j_hi {
                        let dy = y - (j as f64 + 0.5);
                        let row = (j - j0i) as usize * w;
                        for i in i_lo..=i_hi {
                            let wgt = self.filter.evaluate(x - (i as f64 + 0.5), dy);
                            if wgt != 0.0 {
                                let a = &mut acc[row + i as usize];
                                a.sum += c * wgt;
                                a.weight += wgt;
                            }
                        }
                    }
                });
            }
        }
        let inv_n = 1.0 / self.spp as f64;
        for (px, a) in out.iter_mut().zip(&acc) {
            let value = if a.weight > 0.0 {
                a.sum / a.weight
            } else {
                a.own * inv_n
            };
            *px = to_pixel(value);
        }
    }
}

#[cfg(test)]
mod tests;
