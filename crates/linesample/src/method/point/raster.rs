//! Visibility for a run of samples, triangle by triangle: for each candidate triangle (in
//! increasing index), only the samples its bounding box can reach are tested, and each
//! sample keeps the nearest one in a small z-buffer.
//!
//! **Why this equals [`shade_point`](crate::sample::point::shade_point) bit for bit.** For
//! one sample, `shade_point` walks the candidate list in increasing index, skips triangles
//! whose bounds exclude it or whose edges do not [`contain`](crate::setup::ScreenTriangle::contains)
//! it, and replaces its best key `(depth, source)` when the new one compares smaller.
//! [`Run::resolve`] walks the *same* list in the *same* order and applies the *same* tests and
//! the same comparison to each sample; it only skips samples that the triangle's bounds
//! exclude, which `shade_point` would have skipped too. The sub-ranges are found with a
//! margin ([`Run::resolve`]'s `slack`) far above the rounding of a sample's coordinates, so
//! no sample the exact bounds test admits is left out.

use crate::sample::stratified::{stratified_rows, Sampler};
use crate::setup::ScreenTriangle;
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
/// bounds reach. For the stratified pattern ([`crate::sample::stratified`]) sample `first + c`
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
        if sampler == Sampler::Stratified {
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

    /// Calls `f` with the index ranges of a pixel's samples whose cells meet
    /// `[u0, u1] × [v0, v1]` (pixel-local coordinates, already widened by the caller).
    #[inline]
    fn for_each_range(&self, u0: f64, u1: f64, v0: f64, v1: f64, mut f: impl FnMut(Range<usize>)) {
        if self.rows.is_empty() {
            return f(0..self.n);
        }
        let nf = self.n as f64;
        for &(first, k) in &self.rows {
            if (first + k) as f64 / nf < v0 {
                continue;
            }
            if first as f64 / nf > v1 {
                break; // rows go down the pixel
            }
            // Cell c meets [u0, u1] when c ≤ u1·k and c + 1 ≥ u0·k.
            let kf = k as f64;
            let lo = ceil_i64(u0 * kf - 1.0).max(0);
            let hi = floor_i64(u1 * kf).min(k as i64 - 1);
            if lo <= hi {
                f(first + lo as usize..first + hi as usize + 1);
            }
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
}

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
        let (yf, n) = (sj as f64, layout.n);
        for &idx in candidates {
            let t = &tris[idx as usize];
            let b = t.bounds;
            let (bx0, bx1) = (b[0].max(clip[0]) - slack, b[2].min(clip[2]) + slack);
            let (by0, by1) = (b[1].max(clip[1]) - slack, b[3].min(clip[3]) + slack);
            if bx0 > bx1 || by0 > by1 || by1 < yf || by0 > yf + 1.0 {
                continue;
            }
            // Pixel si holds samples with x in [si, si + 1].
            let p_lo = (ceil_i64(bx0) - 1 - si0).max(0);
            let p_hi = (floor_i64(bx1) - si0).min(pixels - 1);
            for p in p_lo..=p_hi {
                let xf = (si0 + p) as f64;
                let base = p as usize * n;
                layout.for_each_range(bx0 - xf, bx1 - xf, by0 - yf, by1 - yf, |range| {
                    for k in base + range.start..base + range.end {
                        self.test(t, idx, k);
                    }
                });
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
        let key = (t.depth_at(x, y), t.source);
        if self.tri[k] == NONE || key < (self.depth[k], self.source[k]) {
            self.depth[k] = key.0;
            self.source[k] = key.1;
            self.tri[k] = idx;
        }
    }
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
        // The sub-ranges rely on sample `first + c` of a row lying in its cell: check it on
        // the generator itself, for squares and non-squares.
        for n in [1u32, 2, 5, 8, 16, 17, 99, 256] {
            let layout = Layout::new(Sampler::Stratified, n);
            let mut pts = Vec::new();
            let mut rng = crate::sample::rng::SplitMix64::new(n as u64);
            crate::sample::stratified::for_each_sample(Sampler::Stratified, n, &mut rng, |u, v| {
                pts.push((u, v))
            });
            for (k, &(u, v)) in pts.iter().enumerate() {
                // A degenerate box at the sample must list it.
                let mut found = false;
                let e = 1e-12; // the margin `resolve` adds, much smaller here
                layout.for_each_range(u - e, u + e, v - e, v + e, |r| found |= r.contains(&k));
                assert!(found, "n = {n}, sample {k} at ({u}, {v})");
            }
        }
    }
}
