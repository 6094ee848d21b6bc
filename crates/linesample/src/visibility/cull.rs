//! Occlusion culling along a line: which segments are hidden everywhere along their interval
//! by segments nearer than them, found front to back with a 1D hierarchical depth bound
//! (issue 30; Greene, Kass & Miller 1993's hierarchical z-buffer, in one dimension).
//!
//! **Why.** Both visibility algorithms along a line cost more than linear in the segments
//! that overlap: the reference [`super::resolve`] is `O(k² log k)` in a sample's `k`
//! segments, the scanline sweep's envelope `O(k)` per interval. On a scene where a point is
//! covered a hundred or a thousand times over (interiors, assemblies, foliage, the `deep`
//! built-in), nearly all of those segments are hidden, and paying for them was 94 % of a
//! line render (`perf`, docs/benchmarks.md). Dropping them first leaves the visible result
//! as it was: a hidden segment is never the nearest anywhere, so it owns no piece, starts or
//! ends none, and crosses no owner inside the line's domain.
//!
//! **How.** The line's domain `[lo, hi]` is cut into `n` equal bins (a power of two, about a
//! pixel each, at most [`MAX_BINS`]). A bin holds an upper bound of the nearest depth over
//! it: the smallest, over the kept segments that cover the *whole* bin, of that segment's
//! largest depth on the bin (depth is linear along a segment, so it is the larger of the
//! bin's two ends). A max-tree over the bins bounds whole ranges. Segments are taken in
//! increasing order of their smallest depth; a segment is hidden if, in every bin it
//! touches, its smallest depth over its part of the bin is above the bin's bound, tested
//! top-down in the tree (a node whose bound is below the segment's smallest depth over the
//! node answers for all its bins); otherwise it is kept and lowers the bounds of the bins it
//! covers. Front to back, the bounds fall fast and most segments are refused at a node or
//! two. The result is conservative: only segments strictly hidden are dropped (segments
//! shorter than a bin never hide anything, which costs only time).
//!
//! **Rounding.** Depths are evaluated with the callers' own expression
//! `base + slope·(x − origin)`, and a segment counts as hidden only if it is behind by more
//! than [`MARGIN`] times the size of the terms of both evaluations (`|base| + |slope·(x −
//! origin)|`), which bounds the rounding of that expression at any point inside a bin (the
//! term is convex in `x`, so its largest value on a bin is at an end). So wherever a caller
//! evaluates a hidden segment's depth, a kept one is nearer by far more than a rounding.

/// A segment `[x0, x1]` along a line whose depth is `base + slope·(x − origin)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthSpan {
    /// Start.
    pub x0: f64,
    /// End, `> x0`.
    pub x1: f64,
    /// Depth at `origin`.
    pub base: f64,
    /// Depth slope along the line.
    pub slope: f64,
    /// Where `base` is taken.
    pub origin: f64,
}

/// Relative margin of the hidden test: a depth is trusted to `MARGIN·(|base| + |slope·(x −
/// origin)|)`, far above the few ulps its evaluation may be off by.
pub const MARGIN: f64 = 1e-9;

/// Most bins in the tree (a line of 2048 px gets bins of 2 px).
pub const MAX_BINS: usize = 1024;

/// Fewest segments on a line worth culling: below it the visibility algorithms are cheap.
pub const MIN_SEGMENTS: usize = 16;

/// Least average depth complexity (the segments' total length over the line's) worth
/// culling: on shallower lines little is hidden (a mesh's back faces behind its front ones),
/// and at 2 the torus lines paid for it (1.58× on `torus1e5-2048`, docs/benchmarks.md).
pub const MIN_DEPTH: f64 = 6.0;

/// Whether a line of `length` holding `count` segments of total length `covered` is worth
/// culling: at least [`MIN_SEGMENTS`] of them, covering it [`MIN_DEPTH`] times on average.
/// The one rule of both line visibilities (the scanline sweep's and the per-pixel
/// `resolve`'s callers).
pub fn worth_culling(count: usize, covered: f64, length: f64) -> bool {
    count >= MIN_SEGMENTS && covered >= MIN_DEPTH * length
}

/// Reusable buffers of [`cull`].
#[derive(Debug, Default)]
pub struct CullScratch {
    /// Sort keys: the smallest depth's ordered bits above the index.
    order: Vec<u128>,
    /// The max-tree: node `k`'s children are `2k` and `2k + 1`, leaves at `n..2n`.
    tree: Vec<f64>,
}

impl DepthSpan {
    /// The depth at `x`, the callers' expression.
    #[inline]
    pub fn depth(&self, x: f64) -> f64 {
        self.base + self.slope * (x - self.origin)
    }

    /// How far the computed depth at `x` may be trusted.
    #[inline]
    fn slack(&self, x: f64) -> f64 {
        MARGIN * (self.base.abs() + (self.slope * (x - self.origin)).abs())
    }

    /// A lower bound of the depth over `[a, b]` (`a ≤ b` inside the span).
    #[inline]
    fn lower(&self, a: f64, b: f64) -> f64 {
        (self.depth(a) - self.slack(a)).min(self.depth(b) - self.slack(b))
    }

    /// An upper bound of the depth over `[a, b]`.
    #[inline]
    fn upper(&self, a: f64, b: f64) -> f64 {
        (self.depth(a) + self.slack(a)).max(self.depth(b) + self.slack(b))
    }
}

/// The bins of a domain `[lo, hi]`.
#[derive(Clone, Copy, Debug)]
struct Bins {
    lo: f64,
    width: f64,
    n: usize,
}

impl Bins {
    fn new(lo: f64, hi: f64) -> Self {
        let n = ((hi - lo).ceil().max(1.0) as usize)
            .next_power_of_two()
            .min(MAX_BINS);
        let mut bins = Bins {
            lo,
            width: (hi - lo) / n as f64,
            n,
        };
        // The last edge at or past `hi`, so that a segment clipped to the domain is inside.
        while bins.edge(n) < hi {
            bins.width *= 1.0 + f64::EPSILON;
        }
        bins
    }

    /// The left end of bin `b` (`b = n` gives the domain's end, up to rounding: every test
    /// reads the ends through this one expression, so bins tile the domain exactly).
    #[inline]
    fn edge(&self, b: usize) -> f64 {
        self.lo + b as f64 * self.width
    }

    /// The bins `[b0, b1]` that `[x0, x1]` touches: `edge(b0) ≤ x0` and `x1 ≤ edge(b1 + 1)`;
    /// `None` if it reaches outside the domain.
    fn touched(&self, x0: f64, x1: f64) -> Option<(usize, usize)> {
        if x0 < self.edge(0) || x1 > self.edge(self.n) {
            return None;
        }
        let guess = |x: f64| (((x - self.lo) / self.width).max(0.0) as usize).min(self.n - 1);
        let mut b0 = guess(x0);
        while b0 > 0 && self.edge(b0) > x0 {
            b0 -= 1;
        }
        while b0 + 1 < self.n && self.edge(b0 + 1) <= x0 {
            b0 += 1;
        }
        let mut b1 = guess(x1).max(b0);
        while b1 + 1 < self.n && self.edge(b1 + 1) < x1 {
            b1 += 1;
        }
        while b1 > b0 && self.edge(b1) >= x1 {
            b1 -= 1;
        }
        Some((b0, b1))
    }

    /// The bins wholly inside `[x0, x1]`, as `b0..b1` (possibly empty).
    fn covered(&self, x0: f64, x1: f64) -> std::ops::Range<usize> {
        let Some((mut b0, mut b1)) = self.touched(x0, x1) else {
            return 0..0;
        };
        if self.edge(b0) < x0 {
            b0 += 1;
        }
        if self.edge(b1 + 1) <= x1 {
            b1 += 1;
        }
        b0..b1.max(b0)
    }
}

/// Marks in `hidden[k]` whether `spans[k]` is hidden everywhere along it by nearer spans (see
/// the module docs); spans reaching outside `[lo, hi]` are never hidden. Returns how many are
/// hidden. Exact depth ties hide nothing. The answer does not depend on the order of `spans`.
pub fn cull(
    spans: &[DepthSpan],
    (lo, hi): (f64, f64),
    scratch: &mut CullScratch,
    hidden: &mut Vec<bool>,
) -> usize {
    hidden.clear();
    hidden.resize(spans.len(), false);
    if hi <= lo || hi.is_nan() || lo.is_nan() {
        return 0;
    }
    let bins = Bins::new(lo, hi);
    let CullScratch { order, tree } = scratch;
    tree.clear();
    tree.resize(2 * bins.n, f64::INFINITY);
    order.clear();
    order.extend(spans.iter().enumerate().map(|(k, s)| {
        let z = s.lower(s.x0, s.x1);
        (ordered_bits(z) as u128) << 64 | k as u128
    }));
    // Ties of the key are broken by the index, so the order (and the answer) is fixed.
    order.sort_unstable();
    let mut count = 0;
    for &key in order.iter() {
        let k = key as u64 as usize;
        let s = &spans[k];
        if hidden_by(tree, &bins, s) {
            hidden[k] = true;
            count += 1;
        } else {
            lower_bounds(tree, &bins, s);
        }
    }
    count
}

/// Keeps the items of `items` whose verdict in `hidden` (one per item, from [`cull`]) is
/// false, in their order.
pub fn retain_visible<T>(items: &mut Vec<T>, hidden: &[bool]) {
    let mut k = 0;
    items.retain(|_| {
        k += 1;
        !hidden[k - 1]
    });
}

/// `x`'s bits mapped so that unsigned order is `total_cmp`'s (sort keys of depths and
/// positions).
#[inline]
pub fn ordered_bits(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | 1 << 63
    }
}

/// The number back from [`ordered_bits`], bit for bit.
#[inline]
pub fn from_ordered_bits(ordered: u64) -> f64 {
    f64::from_bits(if ordered >> 63 == 1 {
        ordered & !(1 << 63)
    } else {
        !ordered
    })
}

/// Whether `s` is behind the bounds in every bin it touches.
fn hidden_by(tree: &[f64], bins: &Bins, s: &DepthSpan) -> bool {
    let Some((b0, b1)) = bins.touched(s.x0, s.x1) else {
        return false;
    };
    // Top-down over the nodes that meet [b0, b1]: (node, its first bin, its bin count).
    let mut stack = [(0usize, 0usize, 0usize); 64];
    stack[0] = (1, 0, bins.n);
    let mut len = 1;
    while len > 0 {
        len -= 1;
        let (node, first, count) = stack[len];
        let last = first + count - 1;
        if last < b0 || first > b1 {
            continue;
        }
        let a = s.x0.max(bins.edge(first));
        let b = s.x1.min(bins.edge(last + 1));
        if s.lower(a, b) > tree[node] {
            continue;
        }
        if count == 1 {
            return false;
        }
        let half = count / 2;
        stack[len] = (2 * node + 1, first + half, half);
        stack[len + 1] = (2 * node, first, half);
        len += 2;
    }
    true
}

/// Lowers the bounds of the bins `s` covers wholly to its largest depth on each, and the
/// tree above them.
fn lower_bounds(tree: &mut [f64], bins: &Bins, s: &DepthSpan) {
    let range = bins.covered(s.x0, s.x1);
    if range.is_empty() {
        return;
    }
    let n = bins.n;
    let mut changed = false;
    for b in range.clone() {
        let z = s.upper(bins.edge(b), bins.edge(b + 1));
        if z < tree[n + b] {
            tree[n + b] = z;
            changed = true;
        }
    }
    if !changed {
        return;
    }
    let (mut l, mut r) = (n + range.start, n + range.end - 1);
    while l > 1 {
        (l, r) = (l / 2, r / 2);
        for p in l..=r {
            tree[p] = tree[2 * p].max(tree[2 * p + 1]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::rng::SplitMix64;

    fn span(x0: f64, x1: f64, z0: f64, z1: f64) -> DepthSpan {
        DepthSpan {
            x0,
            x1,
            base: z0,
            slope: (z1 - z0) / (x1 - x0),
            origin: x0,
        }
    }

    fn run(spans: &[DepthSpan], lo: f64, hi: f64) -> Vec<bool> {
        let mut hidden = Vec::new();
        cull(spans, (lo, hi), &mut CullScratch::default(), &mut hidden);
        hidden
    }

    #[test]
    fn a_segment_behind_a_longer_nearer_one_is_hidden_and_ties_are_not() {
        let spans = [
            span(0.0, 100.0, 1.0, 1.0),
            span(10.0, 50.0, 2.0, 3.0),
            span(10.0, 50.0, 1.0, 1.0),  // a tie: not hidden
            span(-5.0, 50.0, 5.0, 5.0),  // reaches outside the domain
            span(60.0, 99.5, 0.5, 1.5),  // in front at its start
            span(40.0, 100.0, 9.0, 9.0), // behind everywhere
        ];
        assert_eq!(
            run(&spans, -1.0, 100.0),
            [false, true, false, false, false, true]
        );
        // The domain's own end: a span reaching past `hi` is kept.
        assert!(!run(&spans, 0.0, 100.0)[3]);
    }

    #[test]
    fn segments_shorter_than_a_bin_hide_nothing_but_can_be_hidden() {
        // Bins of 5000/1024 ≈ 4.9: the short near segment covers no whole bin.
        let spans = [span(10.0, 12.0, 0.0, 0.0), span(10.5, 11.5, 1.0, 1.0)];
        assert_eq!(run(&spans, 0.0, 5000.0), [false, false]);
        let spans = [span(0.0, 100.0, 0.0, 0.0), span(10.5, 11.5, 1.0, 1.0)];
        assert_eq!(run(&spans, 0.0, 5000.0), [false, true]);
    }

    /// The property that makes culling safe: at every point of a hidden segment some kept
    /// segment is strictly nearer (checked densely, at each segment's ends and at points in
    /// between, with the depths as the callers compute them). And it pays: on deep random
    /// lines most segments go.
    #[test]
    fn hidden_segments_are_behind_a_kept_one_everywhere() {
        let mut rng = SplitMix64::new(30);
        let mut dropped = 0;
        let mut total = 0;
        for round in 0..200 {
            let n = 1 + round % 60;
            let len = 20.0 + 300.0 * rng.next_f64();
            let spans: Vec<DepthSpan> = (0..n)
                .map(|_| {
                    let a = len * rng.next_f64();
                    let b = a + 1e-3 + (len - a) * rng.next_f64();
                    let (z0, z1) = if rng.next_f64() < 0.3 {
                        let z = 100.0 * rng.next_f64();
                        (z, z)
                    } else {
                        (100.0 * rng.next_f64(), 100.0 * rng.next_f64())
                    };
                    span(a, b.min(len), z0, z1)
                })
                .filter(|s| s.x1 > s.x0)
                .collect();
            let hidden = run(&spans, 0.0, len);
            for (k, s) in spans.iter().enumerate() {
                total += 1;
                if !hidden[k] {
                    continue;
                }
                dropped += 1;
                for q in 0..=64 {
                    let x = s.x0 + (s.x1 - s.x0) * q as f64 / 64.0;
                    let nearer = spans
                        .iter()
                        .zip(&hidden)
                        .any(|(o, &h)| !h && o.x0 <= x && x <= o.x1 && o.depth(x) < s.depth(x));
                    assert!(nearer, "round {round}: span {k} {s:?} is not hidden at {x}");
                }
            }
        }
        assert!(dropped * 3 > total, "{dropped} of {total} dropped");
    }

    #[test]
    fn the_answer_does_not_depend_on_the_order_of_the_segments() {
        let mut rng = SplitMix64::new(7);
        let spans: Vec<DepthSpan> = (0..80)
            .map(|_| {
                let a = 200.0 * rng.next_f64();
                let b = a + 1.0 + 50.0 * rng.next_f64();
                span(
                    a,
                    b.min(200.0),
                    10.0 * rng.next_f64(),
                    10.0 * rng.next_f64(),
                )
            })
            .collect();
        let forward = run(&spans, 0.0, 200.0);
        let reversed: Vec<DepthSpan> = spans.iter().rev().copied().collect();
        let mut backward = run(&reversed, 0.0, 200.0);
        backward.reverse();
        assert_eq!(forward, backward);
        assert!(forward.iter().any(|&h| h));
    }

    #[test]
    fn ordered_bits_sort_as_total_cmp_and_come_back() {
        let xs = [
            f64::NEG_INFINITY,
            -2.5,
            -0.0,
            0.0,
            1e-300,
            3.0,
            f64::INFINITY,
        ];
        for w in xs.windows(2) {
            assert!(ordered_bits(w[0]) < ordered_bits(w[1]), "{w:?}");
        }
        for x in xs {
            assert_eq!(from_ordered_bits(ordered_bits(x)).to_bits(), x.to_bits());
        }
    }

    #[test]
    fn bins_tile_the_domain_and_find_their_ranges() {
        for (lo, hi) in [(0.0, 1.0), (-3.25, 260.5), (0.0, 5000.0), (1e6, 1e6 + 7.0)] {
            let bins = Bins::new(lo, hi);
            assert!(bins.n.is_power_of_two() && bins.n <= MAX_BINS);
            assert!(bins.edge(bins.n) >= hi);
            assert_eq!(bins.touched(lo - 0.1, hi), None);
            for (x0, x1) in [(lo, hi), (lo + 0.3, lo + 0.7), (bins.edge(1), bins.edge(3))] {
                if x1 > hi {
                    continue;
                }
                let (b0, b1) = bins.touched(x0, x1).unwrap();
                assert!(bins.edge(b0) <= x0 && x1 <= bins.edge(b1 + 1), "{x0} {x1}");
                for b in bins.covered(x0, x1) {
                    assert!(x0 <= bins.edge(b) && bins.edge(b + 1) <= x1);
                }
            }
            if bins.n >= 4 {
                assert_eq!(bins.covered(bins.edge(1), bins.edge(3)), 1..3);
            }
        }
    }
}
