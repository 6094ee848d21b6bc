//! Bounded memory per sample: a cap on what one sample keeps (issue 30, item 3; the paper's
//! §5: "per-pixel memory requirements could be unbounded, similar to Carpenter's A-buffer").
//!
//! Without a cap, a line sample keeps every segment of every triangle that crosses it, and an
//! analytic footprint every triangle that may touch it: on a scene covered a thousand times
//! over, a thousand of each, and the clipping that follows is quadratic in them. Jouppi &
//! Chang's Z3 (1999) keeps a fixed number `K` of fragments per pixel and, when one more
//! arrives, merges the two closest in depth. The rule here is in that spirit, with what a
//! line sample can do exactly first:
//!
//! - **A line sample** ([`collect`]) keeps at most `2K` segments while it gathers them. When
//!   the buffer is full, the segments hidden everywhere by the others are dropped
//!   ([`super::cull`]; exact: a segment hidden by some of a sample's segments is hidden by
//!   all of them), and if more than `K` are left, the `K` with the least depth over their
//!   interval stay (the nearest first, as Z3 keeps the nearest; ties by source triangle,
//!   then by arrival). At the end the same is done down to `K`. So it holds at most `2K`
//!   segments, and `resolve` or the sweep then sees at most `K`.
//! - **An analytic footprint** ([`nearest_triangles`]) keeps the `K` triangles whose bounds
//!   meet its square with the least depth over it
//!   ([`ScreenTriangle::depth_lower_bound`]), after the exact region culling.
//!
//! What is dropped beyond the exact culling is a sample's farthest surfaces: where they were
//! seen, what was behind them or the background shows instead (no merge of colours: a merged
//! fragment would have no edge or depth plane to filter the boundaries with). A cap of `K` is
//! exact on any sample where at most `K` surfaces are visible at once and the nearest `K` by
//! least depth include them; `docs/benchmarks.md` ("A cap on the pieces a sample keeps")
//! measures the error it adds on deep and ordinary scenes. The cap is an option
//! (`--max-pieces`, unbounded by default), and images without it are unchanged.

use super::{cull, Scratch};
use crate::sample::line::Segment;
use crate::setup::ScreenTriangle;
use std::num::NonZeroU32;

/// The most segments (line samples) or triangles (analytic footprints) a sample keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PieceCap(NonZeroU32);

impl PieceCap {
    /// The largest cap accepted: beyond it a cap bounds nothing a render would meet.
    pub const MAX: u32 = 1 << 20;

    /// A cap of `k` pieces, `1 ≤ k ≤ MAX`.
    pub fn new(k: u32) -> Option<Self> {
        NonZeroU32::new(k)
            .filter(|k| k.get() <= Self::MAX)
            .map(PieceCap)
    }

    /// The number of pieces.
    pub fn get(self) -> usize {
        self.0.get() as usize
    }
}

/// Least depth of a segment over its interval (depth is linear along it).
fn near_depth(s: &Segment) -> f64 {
    s.depth(s.t0).min(s.depth(s.t1))
}

/// Gathers `segments` into `out` (cleared first), keeping at most `2K` at a time and `K` at
/// the end (see the module docs): the kept segments stay in their arrival order.
pub fn collect(
    segments: impl IntoIterator<Item = Segment>,
    cap: PieceCap,
    radius: f64,
    out: &mut Vec<Segment>,
    scratch: &mut Scratch,
) {
    out.clear();
    let k = cap.get();
    for s in segments {
        if out.len() >= 2 * k {
            shrink(out, k, radius, scratch);
        }
        out.push(s);
    }
    if out.len() > k {
        shrink(out, k, radius, scratch);
    }
}

/// Drops from `segs` what the others hide along `[−radius, radius]`, then, if more than `k`
/// are left, all but the `k` of least depth (ties by source, then by position).
fn shrink(segs: &mut Vec<Segment>, k: usize, radius: f64, scratch: &mut Scratch) {
    super::cull_segments(segs, radius, scratch);
    if segs.len() <= k {
        return;
    }
    let least = &mut scratch.least;
    least.keys.clear();
    least.keys.extend(
        segs.iter()
            .enumerate()
            .map(|(i, s)| (cull::ordered_bits(near_depth(s)), s.source, i)),
    );
    least.keep(segs, k);
}

/// Buffers of the piece cap's selection: sort keys (an ordered depth, a tie-break, the
/// position) and which positions go.
#[derive(Debug, Default)]
pub struct Least {
    keys: Vec<(u64, u32, usize)>,
    drop: Vec<bool>,
}

impl Least {
    /// Keeps in `items`, in their order, the `k` whose keys (in `self.keys`, one per item,
    /// positions last, so all distinct) are the least.
    fn keep<T>(&mut self, items: &mut Vec<T>, k: usize) {
        self.keys.select_nth_unstable(k - 1);
        self.drop.clear();
        self.drop.resize(items.len(), true);
        for key in &self.keys[..k] {
            self.drop[key.2] = false;
        }
        cull::retain_visible(items, &self.drop);
    }
}

/// Keeps in `candidates` (in their order) at most `cap` of the triangles that meet `square`
/// (`[x0, y0, x1, y1]`; those that miss it go first, as they add nothing): the nearest one
/// that contains the whole square, if any (so that what is dropped leaves no hole to the
/// background), then those of least [`ScreenTriangle::depth_lower_bound`] over it (ties by
/// position).
pub fn nearest_triangles(
    tris: &[ScreenTriangle],
    candidates: &mut Vec<u32>,
    square: [f64; 4],
    cap: PieceCap,
    least: &mut Least,
) {
    candidates.retain(|&k| !tris[k as usize].misses_rect(square));
    let k = cap.get();
    if candidates.len() <= k {
        return;
    }
    let cover = candidates
        .iter()
        .filter(|&&t| tris[t as usize].contains_rect(square))
        .min_by(|&&a, &&b| {
            let depth = |t: u32| tris[t as usize].depth_upper_bound(square);
            depth(a).total_cmp(&depth(b)).then(a.cmp(&b))
        })
        .copied();
    let key = |t: u32, i: usize| {
        let z = tris[t as usize].depth_lower_bound(square);
        let z = if Some(t) == cover {
            0
        } else {
            cull::ordered_bits(z)
        };
        (z, t, i)
    };
    least.keys.clear();
    least
        .keys
        .extend(candidates.iter().enumerate().map(|(i, &t)| key(t, i)));
    least.keep(candidates, k);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::rng::SplitMix64;

    fn segment(rng: &mut SplitMix64, source: u32) -> Segment {
        let t0 = -2.0 + 3.0 * rng.next_f64();
        let t1 = (t0 + 0.05 + 2.0 * rng.next_f64()).min(2.0);
        Segment {
            t0,
            t1,
            depth_c: 1.0 + 99.0 * rng.next_f64(),
            depth_slope: 10.0 * (rng.next_f64() - 0.5),
            tri: source,
            source,
            edge0: Some(0),
            edge1: Some(1),
        }
    }

    /// The cap's contract: never more than `2K` held, `K` at the end, in arrival order; the
    /// segments kept include every one that is nearest somewhere among the `K` of least
    /// depth, so the visible pieces are exact when at most `K` segments exist; with `K`
    /// above the count nothing is dropped.
    #[test]
    fn a_capped_sample_keeps_its_nearest_segments_in_order() {
        let mut rng = SplitMix64::new(7);
        let mut scratch = Scratch::default();
        for round in 0..300 {
            let n = 1 + round % 90;
            let segs: Vec<Segment> = (0..n as u32).map(|i| segment(&mut rng, i)).collect();
            for k in [1, 2, 3, 8, 16, 100] {
                let cap = PieceCap::new(k).unwrap();
                let mut out = Vec::new();
                collect(segs.iter().copied(), cap, 2.0, &mut out, &mut scratch);
                assert!(out.len() <= k as usize);
                assert!(out.windows(2).all(|w| w[0].source < w[1].source));
                if n <= k as usize {
                    assert_eq!(out, segs, "nothing to drop");
                    continue;
                }
                // The nearest segment at sampled points is kept whenever its least depth is
                // among the k least (the rest are the cap's farthest surfaces).
                let mut near: Vec<f64> = segs.iter().map(near_depth).collect();
                near.sort_by(f64::total_cmp);
                let kth = near[k as usize - 1];
                for p in 0..200 {
                    let t = -2.0 + 4.0 * (p as f64 + 0.5) / 200.0;
                    let owner = segs
                        .iter()
                        .filter(|s| s.t0 < t && t < s.t1)
                        .min_by(|a, b| a.depth(t).total_cmp(&b.depth(t)));
                    if let Some(o) = owner.filter(|o| near_depth(o) < kth) {
                        assert!(
                            out.contains(o),
                            "round {round}, k {k}: lost the owner at {t}"
                        );
                    }
                }
            }
        }
    }

    /// A capped footprint keeps at most `k` triangles, in order, each meeting the square
    /// (one that misses it is outside at every point of a dense grid), with the nearest one
    /// that contains the square among them; below the cap nothing that meets it goes.
    #[test]
    fn a_capped_footprint_keeps_what_it_meets_and_its_cover() {
        use crate::setup::flat_triangle;
        let mut rng = SplitMix64::new(11);
        let square = [8.0, 9.0, 11.0, 12.0];
        let mut least = Least::default();
        for round in 0..200 {
            let tris: Vec<ScreenTriangle> = (0..40)
                .filter_map(|i| {
                    let mut v = || {
                        let z = 1.0 + 99.0 * rng.next_f64();
                        [
                            -30.0 + 80.0 * rng.next_f64(),
                            -30.0 + 80.0 * rng.next_f64(),
                            z,
                        ]
                    };
                    flat_triangle(i, [v(), v(), v()], [0.5; 3])
                })
                .collect();
            let all: Vec<u32> = (0..tris.len() as u32).collect();
            let grid = |t: &ScreenTriangle| {
                (0..=30).any(|a| {
                    (0..=30).any(|b| {
                        let x = square[0] + (square[2] - square[0]) * a as f64 / 30.0;
                        let y = square[1] + (square[3] - square[1]) * b as f64 / 30.0;
                        t.contains(x, y)
                    })
                })
            };
            let meets: Vec<u32> = all
                .iter()
                .copied()
                .filter(|&t| !tris[t as usize].misses_rect(square))
                .collect();
            for &t in &all {
                if grid(&tris[t as usize]) {
                    assert!(meets.contains(&t), "round {round}: {t} meets the square");
                }
            }
            let cover = meets
                .iter()
                .copied()
                .filter(|&t| tris[t as usize].contains_rect(square))
                .min_by(|&a, &b| {
                    let d = |t: u32| tris[t as usize].depth_upper_bound(square);
                    d(a).total_cmp(&d(b))
                });
            for k in [1, 2, 4, 8, 64] {
                let mut kept = all.clone();
                nearest_triangles(
                    &tris,
                    &mut kept,
                    square,
                    PieceCap::new(k).unwrap(),
                    &mut least,
                );
                assert!(kept.len() <= k as usize);
                assert!(kept.windows(2).all(|w| w[0] < w[1]));
                assert!(kept.iter().all(|t| meets.contains(t)));
                if let Some(c) = cover {
                    assert!(kept.contains(&c), "round {round}, k {k}: the cover went");
                }
                if meets.len() <= k as usize {
                    assert_eq!(kept, meets);
                }
            }
        }
    }

    #[test]
    fn the_cap_is_bounded() {
        assert!(PieceCap::new(0).is_none());
        assert!(PieceCap::new(PieceCap::MAX + 1).is_none());
        assert_eq!(PieceCap::new(16).unwrap().get(), 16);
    }
}
