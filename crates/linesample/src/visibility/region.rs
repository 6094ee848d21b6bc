//! Occlusion culling over a rectangle of the image (a pixel's footprint, a cell of pixels):
//! which triangles may be seen in it at all (issue 30).
//!
//! A triangle `O` that contains the whole rectangle hides, everywhere in it, every triangle
//! whose least depth over its own part of the rectangle is above `O`'s greatest depth over
//! the rectangle. So the **cover depth** of a rectangle is the least, over the triangles
//! that contain it ([`ScreenTriangle::contains_rect`]), of their greatest depth over it
//! ([`ScreenTriangle::depth_upper_bound`]; infinite when none contains it), and a triangle
//! whose [lower bound](ScreenTriangle::depth_lower_bound) there is above the cover depth is
//! hidden in the whole rectangle. The bounds carry the rounding of the depth planes'
//! evaluation, so a triangle dropped is behind by more than any rounding: every method that
//! integrates or samples inside the rectangle gets the same visible image from what is
//! kept. In a deep scene (a point covered a hundred times over) a footprint is nearly
//! always inside some large triangle, and a few of its candidates are kept.

use crate::setup::ScreenTriangle;

/// Fewest candidates worth culling: below it, the work it saves is less than its own.
pub const MIN_CANDIDATES: usize = 16;

/// The cover depth of `region` (`[x0, y0, x1, y1]`) over `candidates` (see the module docs).
pub fn cover_depth(tris: &[ScreenTriangle], candidates: &[u32], region: [f64; 4]) -> f64 {
    candidates
        .iter()
        .map(|&k| &tris[k as usize])
        .filter(|t| t.contains_rect(region))
        .map(|t| t.depth_upper_bound(region))
        .fold(f64::INFINITY, f64::min)
}

/// The candidates that may be seen in `region`, in their order, into `out`: all of them when
/// nothing contains the region, else those not behind its cover depth (the containing
/// triangle that sets it among them). Returns whether the region is covered.
pub fn visible_candidates(
    tris: &[ScreenTriangle],
    candidates: &[u32],
    region: [f64; 4],
    out: &mut Vec<u32>,
) -> bool {
    out.clear();
    let cover = cover_depth(tris, candidates, region);
    if cover == f64::INFINITY {
        out.extend_from_slice(candidates);
        return false;
    }
    out.extend(candidates.iter().copied().filter(|&k| {
        let t = &tris[k as usize];
        // The plane's bound first: most of a deep footprint's candidates are behind by it.
        t.corner_lower_bound(region) <= cover && t.depth_lower_bound(region) <= cover
    }));
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sample::rng::SplitMix64;
    use crate::setup::flat_triangle;

    /// Large sloped triangles over a small rectangle: what is dropped is behind what is kept
    /// at every point of the rectangle (a dense grid of points, the depths as the methods
    /// compute them), the kept set includes every triangle nearest somewhere, and most go.
    #[test]
    fn dropped_triangles_are_hidden_everywhere_in_the_region() {
        let mut rng = SplitMix64::new(31);
        let (mut kept, mut total, mut covered) = (0, 0, 0);
        for round in 0..100 {
            let tris: Vec<ScreenTriangle> = (0..60)
                .filter_map(|i| {
                    let mut v = || {
                        let z = if round % 4 == 0 {
                            (1 + rng.next_u64() % 3) as f64
                        } else {
                            1.0 + 99.0 * rng.next_f64()
                        };
                        [
                            -40.0 + 100.0 * rng.next_f64(),
                            -40.0 + 100.0 * rng.next_f64(),
                            z,
                        ]
                    };
                    flat_triangle(i, [v(), v(), v()], [0.5; 3])
                })
                .collect();
            let all: Vec<u32> = (0..tris.len() as u32).collect();
            let region = [8.0, 9.0, 11.0, 12.0];
            let mut out = Vec::new();
            covered += usize::from(visible_candidates(&tris, &all, region, &mut out));
            kept += out.len();
            total += all.len();
            for a in 0..=20 {
                for b in 0..=20 {
                    let x = region[0] + (region[2] - region[0]) * a as f64 / 20.0;
                    let y = region[1] + (region[3] - region[1]) * b as f64 / 20.0;
                    let nearest = |set: &[u32]| {
                        set.iter()
                            .map(|&k| &tris[k as usize])
                            .filter(|t| t.contains(x, y))
                            .map(|t| t.depth_at(x, y))
                            .fold(f64::INFINITY, f64::min)
                    };
                    let near_kept = nearest(&out);
                    for &k in all.iter().filter(|k| !out.contains(k)) {
                        let t = &tris[k as usize];
                        if t.contains(x, y) {
                            assert!(
                                t.depth_at(x, y) > near_kept,
                                "round {round}: {k} at {x} {y}"
                            );
                        }
                    }
                    assert_eq!(near_kept, nearest(&all));
                }
            }
        }
        assert!(covered > 80, "{covered} of 100 regions covered");
        assert!(4 * kept < total, "{kept} of {total} kept");
    }

    #[test]
    fn an_uncovered_region_keeps_every_candidate() {
        let tris = vec![
            flat_triangle(
                0,
                [[0.0, 0.0, 1.0], [4.0, 0.0, 1.0], [0.0, 4.0, 1.0]],
                [1.0; 3],
            )
            .unwrap(),
            flat_triangle(
                1,
                [[0.0, 0.0, 5.0], [9.0, 0.0, 5.0], [0.0, 9.0, 5.0]],
                [1.0; 3],
            )
            .unwrap(),
        ];
        let mut out = Vec::new();
        // Across the far triangle's long edge: nothing covers it.
        assert!(!visible_candidates(
            &tris,
            &[0, 1],
            [4.4, 4.4, 4.6, 4.6],
            &mut out
        ));
        assert_eq!(out, [0, 1]);
        // Inside the far one only, across the near one's edge: both stay.
        assert!(visible_candidates(
            &tris,
            &[0, 1],
            [1.5, 1.5, 2.5, 2.5],
            &mut out
        ));
        assert_eq!(out, [0, 1]);
        // Inside both: the far one goes.
        assert!(visible_candidates(
            &tris,
            &[0, 1],
            [0.5, 0.5, 1.0, 1.0],
            &mut out
        ));
        assert_eq!(out, [0]);
    }
}
