//! Triangles binned by bands of scanlines, so each line visits only the triangles that can
//! reach it, and lines can be processed in parallel in any order.
//!
//! A classic scanline renderer keeps one active-edge table and steps it from line to line;
//! that serializes the lines. Here every band of [`BAND`] consecutive lines has its own list
//! (CSR, increasing triangle order), each triangle listed in the bands its bounds reach; a
//! line filters its band's list by the exact test the per-pixel engine uses
//! ([`crate::sample::line::LineSample::may_hit`]'s across-the-line part). Storage is one
//! entry per (triangle, band) pair: `O(triangles)` for triangles shorter than a band,
//! `O(triangles × height / BAND)` at worst.

use crate::sample::line::Axis;
use crate::setup::ScreenTriangle;

/// Lines per band. Sixteen keeps the per-line filtering cheap (a triangle listed in a band
/// is active on most of its lines once triangles are taller than a few pixels) while the
/// lists stay short.
pub const BAND: u32 = 16;

/// Triangle lists per band of lines `(j + 0.5)`, `j` in `0..lines`.
///
/// Each entry keeps its triangle's across-the-line bounds beside it (`across`, parallel to
/// `items`), so that the per-line test of [`Self::active`] reads the band's list front to
/// back instead of loading each triangle. On dense scenes a band's triangles are scattered
/// over the triangle list and that load missed the cache: 36 % of `regular`'s row loop on
/// 10⁶ triangles at 1024², and, before the line engine read a copy of the bounds, two thirds
/// of its `sweep_line` (`perf`).
#[derive(Clone, Debug)]
pub struct LineBands {
    offsets: Vec<u32>,
    items: Vec<u32>,
    /// Per entry its triangle's [`across_bounds`] `[lo, hi]`.
    across: Vec<[f64; 2]>,
}

/// How many places ahead [`prefetching`] asks for a triangle: enough for a load from memory
/// to arrive while the triangles between are visited (not tuned).
const PREFETCH_AHEAD: usize = 8;

/// The triangles `list` of `tris`, in order, each visit asking for the triangle eight places
/// on ([`crate::simd::prefetch`]). A line's triangles are scattered over `tris` in index
/// order, and on dense scenes their loads missed the caches: asking ahead took about 14 % off
/// a one-thread `line` render of 10⁶ triangles at 1024² (whole processes) and 20–27 % off
/// `regular`'s at 10⁵ and 10⁶ (`bench`; docs/benchmarks.md). The same triangles in the same
/// order: nothing computed depends on it.
#[inline]
pub fn prefetching<'a>(
    tris: &'a [ScreenTriangle],
    list: &'a [u32],
) -> impl Iterator<Item = u32> + 'a {
    list.iter().enumerate().map(move |(n, &k)| {
        if let Some(&ahead) = list.get(n + PREFETCH_AHEAD) {
            if let Some(t) = tris.get(ahead as usize) {
                crate::simd::prefetch(t);
            }
        }
        k
    })
}

/// The across-the-line bounds `[lo, hi]` of a triangle for lines of `axis`.
#[inline]
pub fn across_bounds(t: &ScreenTriangle, axis: Axis) -> (f64, f64) {
    match axis {
        Axis::Horizontal => (t.bounds[1], t.bounds[3]),
        Axis::Vertical => (t.bounds[0], t.bounds[2]),
    }
}

/// The along-the-line bounds `[lo, hi]` of a triangle for lines of `axis`.
#[inline]
pub fn along_bounds(t: &ScreenTriangle, axis: Axis) -> (f64, f64) {
    across_bounds(t, axis.other())
}

impl LineBands {
    /// Bins `tris` for `lines` lines along `axis` (rows for horizontal lines).
    ///
    /// With the `parallel` feature this is set up on the threads ([`bin_all`]): the same
    /// lists as [`Self::from_indices`] of every triangle.
    pub fn new(tris: &[ScreenTriangle], axis: Axis, lines: u32) -> Self {
        let bands = lines.div_ceil(BAND).max(1);
        let range = |k: u32| band_range(&tris[k as usize], axis, lines);
        let (offsets, items) = bin_all(tris.len() as u32, bands as usize, range);
        Self::with_bounds(tris, axis, offsets, items, true)
    }

    /// Bins the triangles `indices` (increasing) of `tris` for `lines` lines along `axis`.
    pub fn from_indices(
        tris: &[ScreenTriangle],
        indices: impl Iterator<Item = u32>,
        axis: Axis,
        lines: u32,
    ) -> Self {
        let bands = lines.div_ceil(BAND).max(1);
        let range = |k: u32| band_range(&tris[k as usize], axis, lines);
        let (offsets, items) = bin(indices, bands as usize, range, |_, _| true);
        Self::with_bounds(tris, axis, offsets, items, false)
    }

    /// [`Self::from_indices`] for pieces of line that run only over `along` (the lines'
    /// coordinate range): a triangle is listed in a band only if it meets the band's
    /// rectangle, widened by a pixel against rounding. A thin triangle crossing a band's
    /// bounding box diagonally (a starburst wedge) is listed only where it really is, which
    /// matters when the pieces are short.
    pub fn from_indices_within(
        tris: &[ScreenTriangle],
        indices: impl Iterator<Item = u32>,
        axis: Axis,
        lines: u32,
        along: (f64, f64),
    ) -> Self {
        let count = lines.div_ceil(BAND).max(1) as usize;
        let range = |k: u32| band_range(&tris[k as usize], axis, lines);
        let meets = |k: u32, b: u32| {
            let across = ((b * BAND) as f64 - 1.0, ((b + 1) * BAND) as f64 + 1.0);
            let (x, y) = match axis {
                Axis::Horizontal => ((along.0 - 1.0, along.1 + 1.0), across),
                Axis::Vertical => (across, (along.0 - 1.0, along.1 + 1.0)),
            };
            meets_rectangle(&tris[k as usize], x, y)
        };
        let (offsets, items) = bin(indices, count, range, meets);
        Self::with_bounds(tris, axis, offsets, items, false)
    }

    /// The lists `offsets`, `items` of [`bin`] with each entry's bounds copied beside it;
    /// `on_threads` (with the `parallel` feature) copies them on the threads, for the lists of
    /// a whole image (the per-strip lists are made on a worker already).
    fn with_bounds(
        tris: &[ScreenTriangle],
        axis: Axis,
        offsets: Vec<u32>,
        items: Vec<u32>,
        on_threads: bool,
    ) -> Self {
        let bounds = |&k: &u32| {
            let (lo, hi) = across_bounds(&tris[k as usize], axis);
            [lo, hi]
        };
        #[cfg(feature = "parallel")]
        let across = if on_threads {
            use rayon::prelude::*;
            items.par_iter().map(bounds).collect()
        } else {
            items.iter().map(bounds).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let across = {
            let _ = on_threads;
            items.iter().map(bounds).collect()
        };
        LineBands {
            offsets,
            items,
            across,
        }
    }

    /// The entries of the band holding line `j`.
    #[inline]
    fn band(&self, j: u32) -> std::ops::Range<usize> {
        let b = ((j / BAND) as usize).min(self.offsets.len() - 2);
        self.offsets[b] as usize..self.offsets[b + 1] as usize
    }

    /// The triangles that may reach line `j`, in increasing order.
    #[inline]
    pub fn candidates(&self, j: u32) -> &[u32] {
        &self.items[self.band(j)]
    }

    /// The triangles active on line `j` (the line `j + 0.5` lies within their bounds), in
    /// increasing order.
    #[inline]
    pub fn active(&self, j: u32) -> impl Iterator<Item = u32> + '_ {
        let line = j as f64 + 0.5;
        let band = self.band(j);
        let (items, across) = (&self.items[band.clone()], &self.across[band]);
        items
            .iter()
            .zip(across)
            .filter(move |(_, &[lo, hi])| line >= lo && line <= hi)
            .map(|(&k, _)| k)
    }

    /// Number of stored (triangle, band) entries, for memory reports.
    pub fn entries(&self) -> usize {
        self.items.len()
    }
}

/// The bands of lines `j` with `lo ≤ j + 0.5 ≤ hi` for the triangle's across-the-line
/// bounds, widened by one line against rounding (the exact test is made per line).
fn band_range(t: &ScreenTriangle, axis: Axis, lines: u32) -> Option<(u32, u32)> {
    let (lo, hi) = across_bounds(t, axis);
    let j0 = ((lo - 0.5).ceil() - 1.0).max(0.0);
    let j1 = ((hi - 0.5).floor() + 1.0).min(lines as f64 - 1.0);
    (j0 <= j1).then_some((j0 as u32 / BAND, j1 as u32 / BAND))
}

/// Whether the triangle may meet the rectangle `x × y`: false only when all four corners are
/// strictly outside one edge (its bounding box is tested by the caller's band range).
fn meets_rectangle(t: &ScreenTriangle, x: (f64, f64), y: (f64, f64)) -> bool {
    let corners = [(x.0, y.0), (x.1, y.0), (x.0, y.1), (x.1, y.1)];
    t.edges
        .iter()
        .all(|e| corners.iter().any(|&(cx, cy)| e.eval(cx, cy) >= 0.0))
}

/// [`bin`] of the items `0..count`, none filtered out; with the `parallel` feature, on the
/// threads, with the same lists.
///
/// The serial [`bin`] reads each item's range twice, and for triangles each read is a cache
/// miss into a 328-byte struct: 7.6–11 ms of a 190 ms `regular` render of 10⁵ triangles at
/// 2048², and 103–127 ms of 10⁶ at 1024², all of it on one thread. Here the ranges are taken once in
/// parallel into 8 bytes an item; the counts are one pass over those; and the lists are
/// filled by groups of consecutive bins, each group its own slice of the output, scanning
/// all the ranges in item order and keeping the bins it owns, so every list is in item order
/// as in [`bin`].
pub fn bin_all(
    count: u32,
    bins: usize,
    range: impl Fn(u32) -> Option<(u32, u32)> + Sync,
) -> (Vec<u32>, Vec<u32>) {
    #[cfg(feature = "parallel")]
    if rayon::current_num_threads() > 1 && count >= BIN_ALL_PARALLEL_MIN {
        return bin_all_parallel(count, bins, range);
    }
    bin(0..count, bins, range, |_, _| true)
}

/// Fewest items for which [`bin_all`] goes parallel (below it the threads' start costs more
/// than the pass).
#[cfg_attr(not(feature = "parallel"), allow(dead_code))]
const BIN_ALL_PARALLEL_MIN: u32 = 4096;

/// [`bin_all`] on the threads.
#[cfg(feature = "parallel")]
fn bin_all_parallel(
    count: u32,
    bins: usize,
    range: impl Fn(u32) -> Option<(u32, u32)> + Sync,
) -> (Vec<u32>, Vec<u32>) {
    use rayon::prelude::*;
    // An item in no bin as the empty range (1, 0).
    let ranges: Vec<(u32, u32)> = (0..count)
        .into_par_iter()
        .map(|k| range(k).unwrap_or((1, 0)))
        .collect();
    // Entries per bin by differences (+1 at the first bin, −1 after the last), then their
    // running sums as the offsets.
    let mut starts = vec![0i64; bins + 1];
    for &(b0, b1) in ranges.iter().filter(|(b0, b1)| b0 <= b1) {
        starts[b0 as usize] += 1;
        starts[b1 as usize + 1] -= 1;
    }
    let mut offsets = vec![0u32; bins + 1];
    let mut in_bin = 0i64;
    for b in 0..bins {
        in_bin += starts[b];
        offsets[b + 1] = offsets[b] + in_bin as u32;
    }
    // Groups of consecutive bins with about equal entries, a few per thread for balance.
    let total = offsets[bins] as u64;
    let groups = (4 * rayon::current_num_threads()) as u64;
    let mut cuts = vec![0usize];
    for g in 1..groups {
        let target = (total * g / groups) as u32;
        let b = offsets.partition_point(|&o| o < target).min(bins);
        if b > *cuts.last().unwrap() {
            cuts.push(b);
        }
    }
    if *cuts.last().unwrap() < bins {
        cuts.push(bins);
    }
    let mut items = vec![0u32; total as usize];
    let mut slices = Vec::with_capacity(cuts.len());
    let mut rest = items.as_mut_slice();
    for w in cuts.windows(2) {
        let len = (offsets[w[1]] - offsets[w[0]]) as usize;
        let (group, tail) = rest.split_at_mut(len);
        slices.push((w[0]..w[1], group));
        rest = tail;
    }
    slices.into_par_iter().for_each(|(owned, out)| {
        let base = offsets[owned.start];
        let mut fill: Vec<u32> = offsets[owned.clone()].iter().map(|o| o - base).collect();
        let (first, last) = (owned.start as u32, owned.end as u32 - 1);
        for (k, &(b0, b1)) in ranges.iter().enumerate() {
            for b in b0.max(first)..=b1.min(last) {
                let f = &mut fill[(b - first) as usize];
                out[*f as usize] = k as u32;
                *f += 1;
            }
        }
    });
    (offsets, items)
}

/// Lists `items` (in their order) in every bin `b` of the inclusive range `range(item)` gives
/// for which `keep(item, b)`: compressed rows, `offsets[b]..offsets[b + 1]` indexing bin `b`'s
/// part of the items.
///
/// One pass over the items evaluates `range` and `keep` once per item and pair and keeps the
/// pairs; a counting sort by bin, stable, then lists each bin's items in their order. (Two
/// passes, one to count and one to fill, evaluated both twice: for the line engine's column
/// bins `keep` is a triangle's rectangle test, and `range` a load from its 328-byte struct.)
pub fn bin(
    items: impl Iterator<Item = u32>,
    bins: usize,
    range: impl Fn(u32) -> Option<(u32, u32)>,
    keep: impl Fn(u32, u32) -> bool,
) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; bins + 1];
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    for k in items {
        if let Some((b0, b1)) = range(k) {
            for b in (b0..=b1).filter(|&b| keep(k, b)) {
                offsets[b as usize + 1] += 1;
                pairs.push((b, k));
            }
        }
    }
    for b in 1..offsets.len() {
        offsets[b] += offsets[b - 1];
    }
    let mut fill = offsets.clone();
    let mut out = vec![0u32; pairs.len()];
    for (b, k) in pairs {
        out[fill[b as usize] as usize] = k;
        fill[b as usize] += 1;
    }
    (offsets, out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::on_threads;
    use proptest::prelude::*;

    /// The binning as it was before the pairs were kept, for reference: one pass to count each
    /// bin's items, a second to fill them in, `range` and `keep` evaluated in both.
    fn bin_in_two_passes(
        items: impl Iterator<Item = u32> + Clone,
        bins: usize,
        range: impl Fn(u32) -> Option<(u32, u32)>,
        keep: impl Fn(u32, u32) -> bool,
    ) -> (Vec<u32>, Vec<u32>) {
        let mut offsets = vec![0u32; bins + 1];
        for k in items.clone() {
            if let Some((b0, b1)) = range(k) {
                for b in (b0..=b1).filter(|&b| keep(k, b)) {
                    offsets[b as usize + 1] += 1;
                }
            }
        }
        for b in 1..offsets.len() {
            offsets[b] += offsets[b - 1];
        }
        let mut fill = offsets.clone();
        let mut out = vec![0u32; offsets[bins] as usize];
        for k in items {
            if let Some((b0, b1)) = range(k) {
                for b in (b0..=b1).filter(|&b| keep(k, b)) {
                    out[fill[b as usize] as usize] = k;
                    fill[b as usize] += 1;
                }
            }
        }
        (offsets, out)
    }

    /// `count` pseudo-random ranges over `bins` bins from `seed`, spans up to `span` bins, one in
    /// eight items in none.
    fn random_ranges(seed: u64, count: u32, bins: usize, span: u32) -> Vec<Option<(u32, u32)>> {
        let mut state = seed;
        (0..count)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let r = state >> 16;
                let b0 = (r % bins as u64) as u32;
                let b1 = (b0 + ((r >> 20) % span as u64) as u32).min(bins as u32 - 1);
                (r >> 40 & 7 != 0).then_some((b0, b1))
            })
            .collect()
    }

    /// The memory estimate's allowance for the scanline lists
    /// ([`crate::frame::LIST_BYTES_PER_TRIANGLE`]) covers what they hold, and what binning
    /// holds while they are built, on the dense random scenes it was taken from.
    #[test]
    fn the_memory_estimate_covers_the_band_lists_of_dense_scenes() {
        use crate::builtin::{generate, BuiltinOptions};
        use crate::engine::scanline::{strip_rows, StripColumns};
        use std::mem::size_of;
        for size in [1024, 2048] {
            let o = BuiltinOptions {
                width: Some(size),
                height: Some(size),
                angle: 0.0,
                offset: 0.0,
                count: Some(20_000),
            };
            let scene = generate("random", &o).unwrap().validate().unwrap();
            let tris = crate::setup::prepare(&scene, 3.0);
            let rows = LineBands::new(&tris, Axis::Horizontal, size);
            let strip = strip_rows(size);
            let strips = StripColumns::new(&tris, strip, size.div_ceil(strip), 4.0);
            let entry = size_of::<u32>() + size_of::<[f64; 2]>();
            let held = rows.entries() * entry + strips.items.len() * size_of::<u32>();
            let building = tris.len() * size_of::<(u32, u32)>() + rows.entries() * 8;
            let allowed = tris.len() as u64 * crate::frame::LIST_BYTES_PER_TRIANGLE;
            assert!(
                ((held + building) as u64) <= allowed,
                "{size}²: {held} + {building} bytes, {allowed} allowed"
            );
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        /// One pass keeping the pairs lists what counting and filling in two passes did, with
        /// a `keep` that drops pairs, over a subset of the items.
        #[test]
        fn binning_in_one_pass_lists_what_two_passes_listed(
            seed in any::<u64>(),
            bins in 1..48usize,
            count in 1..600u32,
            span in 1..48u32,
            drop_one_in in 2..6u32,
        ) {
            let ranges = random_ranges(seed, count, bins, span);
            let range = |k: u32| ranges[k as usize];
            let keep = |k: u32, b: u32| (k.wrapping_mul(31) ^ b) % drop_one_in != 0;
            let items = (0..count).filter(|k| k % 3 != 1);
            prop_assert_eq!(
                bin(items.clone(), bins, range, keep),
                bin_in_two_passes(items, bins, range, keep)
            );
        }

        /// The parallel binning gives [`bin`]'s lists exactly, on any thread count: items
        /// above the parallel threshold, some in no bin, spans from one bin to all of them.
        #[test]
        fn bin_all_on_threads_lists_what_bin_lists(
            seed in any::<u64>(),
            bins in 1..48usize,
            extra in 0..3000u32,
            span in 1..48u32,
        ) {
            let count = BIN_ALL_PARALLEL_MIN + extra;
            let ranges = random_ranges(seed, count, bins, span);
            let range = |k: u32| ranges[k as usize];
            let serial = bin(0..count, bins, range, |_, _| true);
            for threads in [1, 2, 3] {
                let parallel = on_threads(threads, || bin_all(count, bins, range));
                prop_assert_eq!(&parallel, &serial, "{} threads", threads);
            }
        }
    }
}
