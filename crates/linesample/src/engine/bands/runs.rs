//! Visibility for a run of samples, triangle by triangle: for each candidate triangle (in
//! increasing index), only the samples its bounding box can reach are tested, and each
//! sample keeps the nearest one in a small z-buffer.
//!
//! **Why this equals [`shade_point`](crate::sample::nearest::shade_point) bit for bit.** For
//! one sample, `shade_point` walks the candidate list in increasing index, skips triangles
//! whose bounds exclude it or whose edges do not [`contain`](crate::setup::ScreenTriangle::contains)
//! it, and replaces its best key `(depth, source)` when the new one compares smaller.
//! [`Run::resolve`] walks the *same* list in the *same* order and applies the *same* tests and
//! the same comparison to each sample; it only skips samples that the triangle's bounds
//! exclude, which `shade_point` would have skipped too. The sub-ranges are found with a
//! margin ([`Run::resolve`]'s `slack`) far above the rounding of a sample's coordinates, so
//! no sample the exact bounds test admits is left out.

use crate::sample::stratified::{stratified_rows, Sampler};
use crate::setup::{ScreenTriangle, DEPTH_BOUND_SLACK};
use crate::visibility::cull::{from_ordered_bits, ordered_bits};
use glam::DVec2;
use std::ops::Range;

/// No triangle (the sample sees the background).
pub(super) const NONE: u32 = u32::MAX;

/// `t.ceil() as i64` without a call: x86-64's baseline has no rounding instruction, so
/// `f64::ceil` is a libm call, which was 6 % of a point render. Exact for every `f64`
/// (truncation is exact; non-integers below 2⁵² step up by one; larger values are integers;
/// NaN gives 0 and the infinities saturate, as the cast of `ceil` does).
#[inline]
pub(super) fn ceil_i64(t: f64) -> i64 {
    let f = t as i64;
    if (f as f64) < t {
        f.saturating_add(1)
    } else {
        f
    }
}

/// `t.floor() as i64` without a call (see [`ceil_i64`]).
#[inline]
pub(super) fn floor_i64(t: f64) -> i64 {
    let f = t as i64;
    if (f as f64) > t {
        f.saturating_sub(1)
    } else {
        f
    }
}

/// Where each of a pixel's samples can lie, so a triangle visits only the samples its
/// bounds reach. For the stratified and grid patterns ([`crate::sample::stratified`]) sample `first + c`
/// of a row lies in the cell `[c/k, (c+1)/k] × [first/N, (first+k)/N]`; random samples may
/// lie anywhere.
pub(super) struct Layout {
    n: usize,
    /// Per stratum row: (index of its first sample, cells `k`); empty for random samples.
    rows: Vec<(usize, usize)>,
}

impl Layout {
    /// The layout of `n` samples from `sampler`, mirroring `for_each_sample`'s order.
    pub(super) fn new(sampler: Sampler, n: u32) -> Self {
        let mut rows = Vec::new();
        if matches!(sampler, Sampler::Stratified | Sampler::Grid) {
            let r = stratified_rows(n);
            let (base, extra) = (n / r, n % r);
            let mut first = 0;
            for row in 0..r {
                let k = (base + u32::from(row < extra)) as usize;
                rows.push((first, k));
                first += k;
            }
        }
        Layout {
            n: n as usize,
            rows,
        }
    }
}

/// The samples of a run of consecutive source pixels of one source row, and the nearest
/// triangle of each.
#[derive(Default)]
pub(super) struct Run {
    /// Sample x, pixel by pixel in sample order.
    pub(super) xs: Vec<f64>,
    /// Sample y.
    pub(super) ys: Vec<f64>,
    /// Depth of the nearest triangle so far.
    depth: Vec<f64>,
    /// Its source index.
    source: Vec<u32>,
    /// Its index in the triangle list, or [`NONE`].
    pub(super) tri: Vec<u32>,
    /// Buffers of [`Run::visit_front_to_back`].
    order: Vec<u128>,
    needed_buf: Vec<usize>,
}

/// Where a run is: its first source pixel, its length in pixels, the region whose samples
/// it needs and the slack of its bounds tests.
struct Place {
    si0: i64,
    sj: i64,
    pixels: i64,
    clip: [f64; 4],
    slack: f64,
}

/// Fewest candidate triangles for which a run is resolved front to back
/// ([`Run::visit_front_to_back`]); below it the sort costs more than it saves.
pub(super) const CULL_MIN_CANDIDATES: usize = 16;

/// Triangles between two looks at the run's farthest nearest depth (each look reads every
/// sample).
const CULL_CHECK: usize = 8;

impl Run {
    /// Empties the run, keeping its storage.
    pub(super) fn clear(&mut self) {
        self.xs.clear();
        self.ys.clear();
    }

    /// Finds the nearest triangle of every sample that lies in `clip` (`[x0, y0, x1, y1]`;
    /// samples outside it are not needed and may be left unresolved), for a run starting at
    /// source pixel `(si0, sj)` whose samples were pushed pixel by pixel, `layout.n` each.
    pub(super) fn resolve(
        &mut self,
        tris: &[ScreenTriangle],
        candidates: &[u32],
        (si0, sj): (i64, i64),
        layout: &Layout,
        clip: [f64; 4],
    ) {
        let len = self.xs.len();
        let pixels = (len / layout.n) as i64;
        self.tri.clear();
        self.tri.resize(len, NONE);
        self.depth.resize(len, 0.0);
        self.source.resize(len, 0);
        // Far above the rounding of `si + u` and of the bounds' differences (≈ 1e-16 of the
        // coordinates' size), far below a stratum: only costs a few extra tests.
        let slack = 1e-9 * (4.0 + si0.abs() as f64 + pixels as f64 + sj.abs() as f64);
        let at = Place {
            si0,
            sj,
            pixels,
            clip,
            slack,
        };
        if candidates.len() < CULL_MIN_CANDIDATES {
            for &idx in candidates {
                self.visit(&tris[idx as usize], idx, &at, layout);
            }
            return;
        }
        self.visit_front_to_back(tris, candidates, &at, layout);
    }

    /// [`Self::resolve`]'s walk in increasing order of each triangle's smallest depth over
    /// the run, stopping once every sample the run needs has a triangle nearer than the
    /// smallest depth of every triangle left (early z; issue 30's deep scenes, where a
    /// run's cell lists hundreds of triangles over one another and all but a few are
    /// hidden).
    ///
    /// The z-buffer is the same bit for bit: each sample keeps the least `(depth, source,
    /// index)` over the triangles that contain it, whatever the order in which they come
    /// (in increasing index, as [`Self::resolve`] walks otherwise, a later triangle with an
    /// equal `(depth, source)` never replaced the first, which is the least index); and a
    /// triangle left out is behind every needed sample's nearest by more than the rounding
    /// of either depth ([`ScreenTriangle::depth_lower_bound`]), so it would have replaced none.
    fn visit_front_to_back(
        &mut self,
        tris: &[ScreenTriangle],
        candidates: &[u32],
        at: &Place,
        layout: &Layout,
    ) {
        let x1 = (at.si0 + at.pixels) as f64;
        let (y0, y1) = (at.sj as f64, at.sj as f64 + 1.0);
        let region = [
            (at.si0 as f64).max(at.clip[0]),
            y0.max(at.clip[1]),
            x1.min(at.clip[2]),
            y1.min(at.clip[3]),
        ];
        let mut order = std::mem::take(&mut self.order);
        order.clear();
        order.extend(candidates.iter().map(|&idx| {
            let z = tris[idx as usize].depth_lower_bound(region);
            (ordered_bits(z) as u128) << 64 | idx as u128
        }));
        order.sort_unstable();
        let needed = self.needed(at.clip);
        let mut nearest_needed = f64::INFINITY;
        for (done, &key) in order.iter().enumerate() {
            // The key holds the bound it was sorted by, bit for bit.
            let (lower, idx) = (from_ordered_bits((key >> 64) as u64), key as u32);
            if done % CULL_CHECK == 0 && done > 0 {
                nearest_needed = self.farthest_needed(&needed);
            }
            if lower > nearest_needed {
                break;
            }
            self.visit(&tris[idx as usize], idx, at, layout);
        }
        self.needed_buf = needed;
        self.order = order;
    }

    /// The samples the run must resolve: those inside `clip`.
    fn needed(&mut self, clip: [f64; 4]) -> Vec<usize> {
        let mut out = std::mem::take(&mut self.needed_buf);
        out.clear();
        out.extend((0..self.xs.len()).filter(|&k| {
            let (x, y) = (self.xs[k], self.ys[k]);
            x >= clip[0] && x <= clip[2] && y >= clip[1] && y <= clip[3]
        }));
        out
    }

    /// The largest nearest depth over the needed samples, plus the rounding of its
    /// evaluation; infinite while one of them has no triangle yet.
    fn farthest_needed(&self, needed: &[usize]) -> f64 {
        let mut far = f64::NEG_INFINITY;
        for &k in needed {
            if self.tri[k] == NONE {
                return f64::INFINITY;
            }
            let z = self.depth[k];
            far = far.max(z + DEPTH_BOUND_SLACK * (1.0 + z.abs()));
        }
        far
    }

    /// One triangle's tests on the samples its bounds reach (see [`Self::resolve`]).
    fn visit(&mut self, t: &ScreenTriangle, idx: u32, at: &Place, layout: &Layout) {
        let Place {
            si0,
            sj,
            pixels,
            clip,
            slack,
        } = *at;
        let (yf, n, nf) = (sj as f64, layout.n, layout.n as f64);
        let b = t.bounds;
        let (bx0, bx1) = (b[0].max(clip[0]) - slack, b[2].min(clip[2]) + slack);
        let (by0, by1) = (b[1].max(clip[1]) - slack, b[3].min(clip[3]) + slack);
        if bx0 > bx1 || by0 > by1 || by1 < yf || by0 > yf + 1.0 {
            return;
        }
        if layout.rows.is_empty() {
            // Random samples may lie anywhere in their pixel: test all of each pixel
            // the bounds reach.
            for p in pixel_range(bx0, bx1, si0, pixels) {
                for k in p * n..(p + 1) * n {
                    self.test(t, idx, k);
                }
            }
            return;
        }
        // The clipped strip's extent is computed from the vertices: allow for its
        // rounding (≈ 1e-15 of the coordinates) and for `contains` admitting points that
        // far outside.
        let size =
            t.p.iter()
                .fold(0.0f64, |m, q| m.max(q.x.abs()).max(q.y.abs()));
        let s = slack + 1e-12 * size;
        for &(first, k) in &layout.rows {
            // The stratum row: its samples have y in [sj + first/N, sj + (first + k)/N].
            let ya = (yf + first as f64 / nf - slack).max(by0);
            if ya > by1 {
                break; // rows go down the pixel
            }
            let yb = (yf + (first + k) as f64 / nf + slack).min(by1);
            let Some((xa, xb)) = (ya <= yb).then(|| x_extent(&t.p, ya, yb)).flatten() else {
                continue;
            };
            let (xa, xb) = ((xa - s).max(bx0), (xb + s).min(bx1));
            let kf = k as f64;
            for p in pixel_range(xa, xb, si0, pixels) {
                let xf = (si0 + p as i64) as f64;
                // Cell c spans [c/k, (c + 1)/k]: it meets [xa, xb] when
                // c ≤ (xb − si)·k and c + 1 ≥ (xa − si)·k.
                let lo = ceil_i64((xa - xf) * kf - 1.0).max(0) as usize;
                let hi = floor_i64((xb - xf) * kf).min(k as i64 - 1);
                let base = p * n + first;
                for c in lo as i64..=hi {
                    self.test(t, idx, base + c as usize);
                }
            }
        }
    }

    /// `shade_point`'s step for one triangle and one sample, on the z-buffer.
    #[inline]
    fn test(&mut self, t: &ScreenTriangle, idx: u32, k: usize) {
        let (x, y) = (self.xs[k], self.ys[k]);
        if x < t.bounds[0] || x > t.bounds[2] || y < t.bounds[1] || y > t.bounds[3] {
            return;
        }
        if !t.contains(x, y) {
            return;
        }
        let key = (t.depth_at(x, y), t.source, idx);
        if self.tri[k] == NONE || key < (self.depth[k], self.source[k], self.tri[k]) {
            self.depth[k] = key.0;
            self.source[k] = key.1;
            self.tri[k] = idx;
        }
    }
}

/// The pixels of a run (indices from its first, `si0`) holding samples with x in `[x0, x1]`:
/// pixel `si` holds x in `[si, si + 1]`.
#[inline]
fn pixel_range(x0: f64, x1: f64, si0: i64, pixels: i64) -> Range<usize> {
    let lo = (ceil_i64(x0) - 1 - si0).max(0);
    let hi = (floor_i64(x1) - si0).min(pixels - 1);
    lo as usize..(hi + 1).max(lo) as usize
}

/// The x-extent of the triangle `p` within the strip `ya ≤ y ≤ yb`, or `None` when it misses
/// the strip: the clipped polygon's corners are the vertices inside the strip and the
/// crossings of the edges with its two lines (convexity), up to the rounding of the
/// crossings.
fn x_extent(p: &[DVec2; 3], ya: f64, yb: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..3 {
        let (a, b) = (p[k], p[(k + 1) % 3]);
        if a.y >= ya && a.y <= yb {
            lo = lo.min(a.x);
            hi = hi.max(a.x);
        }
        for yl in [ya, yb] {
            if (a.y < yl) != (b.y < yl) {
                let x = a.x + (yl - a.y) * (b.x - a.x) / (b.y - a.y);
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_ceil_and_floor_match_the_library() {
        let mut vals = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            1.5,
            -1.5,
            f64::EPSILON,
            -f64::EPSILON,
            1.0 - f64::EPSILON,
            4503599627370495.5,
            -4503599627370495.5,
            4503599627370496.0,
            9.3e18,
            -9.3e18,
            f64::MAX,
            f64::MIN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut s = crate::sample::rng::SplitMix64::new(1);
        for _ in 0..10_000 {
            vals.push((s.next_f64() - 0.5) * 4000.0);
        }
        for t in vals {
            assert_eq!(ceil_i64(t), t.ceil() as i64, "ceil {t}");
            assert_eq!(floor_i64(t), t.floor() as i64, "floor {t}");
        }
    }

    #[test]
    fn every_sample_lies_in_its_layout_cell() {
        // The strips rely on sample `first + c` of a stratum row lying in the cell
        // [c/k, (c+1)/k] × [first/N, (first+k)/N]: check it on the generator itself, for
        // squares and non-squares, up to a margin far below `resolve`'s slack.
        let e = 1e-14;
        for n in [1u32, 2, 5, 8, 16, 17, 99, 256] {
            let layout = Layout::new(Sampler::Stratified, n);
            let mut pts = Vec::new();
            let mut rng = crate::sample::rng::SplitMix64::new(n as u64);
            crate::sample::stratified::for_each_sample(Sampler::Stratified, n, &mut rng, |u, v| {
                pts.push((u, v))
            });
            assert_eq!(layout.rows.iter().map(|r| r.1).sum::<usize>(), pts.len());
            for &(first, k) in &layout.rows {
                let (v0, v1) = (first as f64 / n as f64, (first + k) as f64 / n as f64);
                for c in 0..k {
                    let (u, v) = pts[first + c];
                    let (u0, u1) = (c as f64 / k as f64, (c + 1) as f64 / k as f64);
                    assert!(
                        u >= u0 - e && u <= u1 + e,
                        "n = {n}, sample {}: u {u}",
                        first + c
                    );
                    assert!(
                        v >= v0 - e && v <= v1 + e,
                        "n = {n}, sample {}: v {v}",
                        first + c
                    );
                }
            }
        }
    }

    #[test]
    fn strip_extent_is_that_of_the_clipped_triangle() {
        let p = [
            DVec2::new(0.0, 0.0),
            DVec2::new(4.0, 2.0),
            DVec2::new(1.0, 4.0),
        ];
        // y in [1, 3]: crossings of edge 0→1 at y = 1 (x = 2) and edge 2→0 at y = 1
        // (x = 0.25), vertex (4, 2) inside, edge 1→2 at y = 3 (x = 2.5), edge 2→0 at y = 3
        // (x = 0.75).
        assert_eq!(x_extent(&p, 1.0, 3.0), Some((0.25, 4.0)));
        assert_eq!(x_extent(&p, 4.0, 5.0), Some((1.0, 1.0)));
        assert_eq!(x_extent(&p, 4.5, 5.0), None);
        // A strip inside the triangle's span with no vertex: only crossings.
        let (lo, hi) = x_extent(&p, 0.5, 0.5).unwrap();
        assert!(
            (lo - 0.125).abs() < 1e-15 && (hi - 1.0).abs() < 1e-15,
            "{lo} {hi}"
        );
    }
}
