//! Point sampling of a moving scene (issue 31): the bands engine's splat
//! ([`crate::engine::bands`]) with a time on every sample.
//!
//! Each source pixel draws its `N` positions exactly as the static sampler does (the same
//! stream [`pixel_stream`]`(seed, i, j)` and pattern [`for_each_sample`]), then from the
//! same stream their times, stratified in `t` and shuffled across the positions (a Latin
//! hypercube in `t`: sample `k` gets `(π(k) + ξₖ)/N` for a random permutation `π`), as pbrt's
//! and Mitsuba's samplers pair a separately stratified time dimension with the image
//! dimensions. Each sample is shaded where the scene is at its time
//! ([`crate::method::motion::shade_at`]) and splatted with the filter into every pixel whose
//! footprint covers it; a pixel's value is the ratio estimator `Σ f·L / Σ f` (with the
//! unweighted mean of its own samples where no weight reached it), so for `N → ∞` it
//! converges to the box-shutter average of the filtered image.
//!
//! **Determinism.** Fixed bands of [`BAND`] rows, each regenerating its halo rows' samples
//! and summing in source-pixel row-major, then sample, order: the image does not depend on
//! the thread count.

use super::bands::{resolve_sums, Accum, Reach, BAND};
use super::{for_each_chunk_from, Progress};
use crate::film::Image;
use crate::filter::Filter;
use crate::method::motion::{shade_at, Motion};
use crate::sample::rng::{pixel_stream, SplitMix64};
use crate::sample::stratified::{for_each_sample, Sampler};

/// A point-sampling render of a moving scene.
pub struct MovingPoints<'a> {
    /// The moving scene.
    pub motion: &'a Motion,
    /// The filter.
    pub filter: &'a Filter,
    /// Samples per pixel area.
    pub spp: u32,
    /// Their pattern in the pixel.
    pub sampler: Sampler,
    /// Seed of every pixel's stream.
    pub seed: u64,
}

/// The times of `n` samples: `(π(k) + ξₖ)/n`, `π` a Fisher–Yates permutation, from `rng`.
fn times(n: u32, rng: &mut SplitMix64, out: &mut Vec<f64>) {
    out.clear();
    out.extend((0..n).map(f64::from));
    for k in (1..n as usize).rev() {
        let m = (rng.next_u64() % (k as u64 + 1)) as usize;
        out.swap(k, m);
    }
    for s in out.iter_mut() {
        *s = ((*s + rng.next_f64()) / n as f64).min(1.0);
    }
}

impl MovingPoints<'_> {
    /// Renders the rows `rows` (starting on a band of [`BAND`] rows, ending on one or at the
    /// last row).
    pub fn render_rows(&self, rows: std::ops::Range<u32>, progress: Progress<'_>) -> Image {
        let scene = self.motion.scene();
        let width = scene.width;
        let mut image = Image::new(width, rows.len() as u32);
        if width == 0 || rows.is_empty() {
            return image;
        }
        let band_len = (BAND * width) as usize;
        let work = |b: usize, out: &mut [[f32; 3]], _: &mut ()| {
            let j0 = b as u32 * BAND;
            let n_rows = (out.len() / width as usize) as u32;
            let acc = self.accumulate(j0, n_rows, progress);
            resolve_sums(&acc, self.spp, out);
            if let Some(p) = progress {
                p(n_rows as u64);
            }
        };
        for_each_chunk_from(
            &mut image.pixels,
            band_len,
            (rows.start / BAND) as usize,
            work,
        );
        image
    }

    /// The sums of rows `j0 .. j0 + rows` from the samples of those rows and a halo.
    fn accumulate(&self, j0: u32, rows: u32, progress: Progress<'_>) -> Vec<Accum> {
        let scene = self.motion.scene();
        let (w, h) = (scene.width as i64, scene.height as i64);
        let mut acc = vec![Accum::default(); rows as usize * w as usize];
        let r = self.filter.radius();
        let halo = r.ceil() as i64;
        let (j0, j1) = (j0 as i64, (j0 + rows) as i64);
        let setup = self.motion.setup();
        let (mut pos, mut ts, mut tris) = (Vec::new(), Vec::new(), Vec::new());
        for sj in j0 - halo..j1 + halo {
            if let Some(p) = progress {
                p(0);
            }
            let cy = sj.clamp(0, h - 1) as u32;
            for si in -halo..w + halo {
                let cx = si.clamp(0, w - 1) as u32;
                let candidates = self.motion.grid().candidates(cx, cy);
                let mut rng = pixel_stream(self.seed, si, sj);
                pos.clear();
                for_each_sample(self.sampler, self.spp, &mut rng, |u, v| {
                    pos.push((si as f64 + u, sj as f64 + v));
                });
                times(self.spp, &mut rng, &mut ts);
                let own = (si >= 0 && si < w && sj >= j0 && sj < j1)
                    .then(|| (sj - j0) as usize * w as usize + si as usize);
                for (&(x, y), &t) in pos.iter().zip(&ts) {
                    let reach = Reach::of((x, y), r, w, (j0, j1));
                    if reach.is_empty() && own.is_none() {
                        continue; // reaches no pixel of this band
                    }
                    let c = shade_at(self.motion, &setup, (x, y, t), candidates, &mut tris);
                    if let Some(o) = own {
                        acc[o].own += c;
                    }
                    reach.splat(self.filter, (x, y), c, w as usize, &mut acc);
                }
            }
        }
        acc
    }
}
