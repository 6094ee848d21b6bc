//! The fast engine against the reference ([`super::per_sample`]): every band's sums must be
//! bit-identical — same samples, same visibility, same floating-point additions in the same
//! order — on random scenes (overlapping, interpenetrating, exact depth ties, shared edges,
//! sub-pixel, vertices and edges snapped to pixel and stratum boundaries), every filter
//! (radius 1.5 gives a two-pixel halo), all three samplers, awkward sample counts and image
//! sizes that are not multiples of the grid cell, and on every built-in scene.

use super::per_sample;
use crate::builtin::{generate, BuiltinOptions, BUILTINS};
use crate::engine::bands::{Accum, PointEngine, BAND};
use crate::filter::{FilterKind, FilterSpec};
use crate::sample::stratified::Sampler;
use crate::scene::{Scene, TriangleDesc};
use crate::testutil::scene_2d;
use proptest::prelude::*;

/// The bits of one pixel's sums, so that `-0.0`, `0.0` and NaNs are told apart.
pub(super) fn bits(a: &Accum) -> [u64; 7] {
    [
        a.sum.x, a.sum.y, a.sum.z, a.weight, a.own.x, a.own.y, a.own.z,
    ]
    .map(f64::to_bits)
}

/// Asserts that the engine and the reference give identical sums over `rows` rows from
/// `j0`, and over every band of the image; returns how many pixels differ from the
/// background's sums (so callers can check the scene was not trivially empty).
fn assert_identical(
    scene: &Scene,
    filter: FilterSpec,
    spp: u32,
    sampler: Sampler,
    seed: u64,
    (j0, rows): (u32, u32),
) -> usize {
    let f = filter.build().unwrap();
    let samples = (spp, sampler, seed);
    per_sample::with_engine(scene, &f, samples, |e, _| {
        sums_are_identical(e, scene, filter, samples, (j0, rows))
    })
}

/// [`assert_identical`] on the engine `e` of `scene`.
fn sums_are_identical(
    e: &PointEngine<'_>,
    scene: &Scene,
    filter: FilterSpec,
    (spp, sampler, seed): (u32, Sampler, u64),
    (j0, rows): (u32, u32),
) -> usize {
    let (w, h) = (scene.width, scene.height);
    let what = format!("{w}×{h}, {spp} {sampler:?} seed {seed}, {filter:?}");
    let mut spans: Vec<(u32, u32)> = (0..h)
        .step_by(BAND as usize)
        .map(|j| (j, BAND.min(h - j)))
        .collect();
    spans.push((j0, rows));
    let mut lit = 0;
    for (j0, rows) in spans {
        let fast = e.accumulate(j0, rows, None);
        let slow = per_sample::accumulate(e, j0, rows);
        assert_eq!(fast.len(), slow.len());
        for (k, (a, b)) in fast.iter().zip(&slow).enumerate() {
            let (i, j) = (k as u32 % w, j0 + k as u32 / w);
            assert_eq!(
                bits(a),
                bits(b),
                "{what}: rows {j0}+{rows}, pixel ({i}, {j}): {a:?} vs {b:?}"
            );
            let bg = a.sum == scene.background * a.weight;
            lit += usize::from(!bg);
        }
    }
    lit
}

/// A coordinate in `[lo, hi)`, plain or snapped to a multiple of `1/2ᵏ` for k in 0..=4
/// (pixel edges and centres, and the stratum boundaries of 4, 16 and 256 samples).
pub(super) fn coord(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi, 0..7u32).prop_map(|(v, k)| match k {
        0..=4 => {
            let s = (1u32 << k) as f64;
            (v * s).round() / s
        }
        _ => v,
    })
}

pub(super) fn colours() -> impl Strategy<Value = [[f64; 3]; 3]> {
    let c = || [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64];
    prop_oneof![
        c().prop_map(|c| [c; 3]),
        [c(), c(), c()], // a gradient: exercises the colour plane at each sample
    ]
}

/// One triangle, anywhere or sub-pixel, with constant depth (exact ties between sources)
/// from a few levels, or tilted (interpenetrating).
pub(super) fn triangle(w: f64, h: f64) -> impl Strategy<Value = TriangleDesc> {
    let anywhere = [
        (coord(-3.0, w + 3.0), coord(-3.0, h + 3.0)),
        (coord(-3.0, w + 3.0), coord(-3.0, h + 3.0)),
        (coord(-3.0, w + 3.0), coord(-3.0, h + 3.0)),
    ]
    .prop_map(|v| v.map(|(x, y)| [x, y]));
    let tiny = (
        coord(0.0, w),
        coord(0.0, h),
        [(-0.7..0.7f64, -0.7..0.7f64), (-0.7..0.7f64, -0.7..0.7f64)],
    )
        .prop_map(|(x, y, d)| [[x, y], [x + d[0].0, y + d[0].1], [x + d[1].0, y + d[1].1]]);
    let depth = prop_oneof![
        (0..3u32).prop_map(|d| [d as f64 * 0.5; 3]),
        [0.0..2.0f64, 0.0..2.0f64, 0.0..2.0f64],
    ];
    (prop_oneof![anywhere, tiny], depth, colours()).prop_map(|(p, z, colors)| TriangleDesc {
        v_end: None,
        v: [0, 1, 2].map(|k| [p[k][0], p[k][1], z[k]]),
        color: colors[0],
        colors: Some(colors),
    })
}

/// A watertight fan of `n` triangles around `c` at one depth: shared edges, where the
/// top-left rule must give each sample to exactly one triangle.
pub(super) fn fan(c: [f64; 2], n: usize, r: f64) -> Vec<TriangleDesc> {
    let at = |k: usize| {
        let a = std::f64::consts::TAU * (k % n) as f64 / n as f64 + 0.3;
        [c[0] + r * a.cos(), c[1] + r * a.sin()]
    };
    (0..n)
        .map(|k| {
            let col = [0.1 + 0.8 * (k % 2) as f64, 0.5, 0.9 - 0.1 * k as f64];
            let (p, q) = (at(k), at(k + 1));
            TriangleDesc::flat(
                [[c[0], c[1], 0.5], [p[0], p[1], 0.5], [q[0], q[1], 0.5]],
                col,
            )
        })
        .collect()
}

/// Filters: each family at its default radius, and the Gaussian and tent at radius 1.5
/// (a two-pixel halo, and splat boxes of 3 × 3 pixels).
pub(super) fn filter(k: usize) -> FilterSpec {
    let kind = FilterKind::ALL[k % FilterKind::ALL.len()];
    FilterSpec {
        radius: (k >= FilterKind::ALL.len()).then_some(1.5),
        ..FilterSpec::of(kind)
    }
}

const SPP: [u32; 9] = [1, 2, 3, 5, 8, 16, 17, 64, 256];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_scenes_are_bit_identical(
        tris in prop::collection::vec(triangle(21.0, 19.0), 1..12),
        fan_at in prop::option::of((coord(3.0, 18.0), coord(3.0, 16.0), 3..10usize, 1.0..8.0f64)),
        (w, h) in (1..22u32, 1..20u32),
        k in 0..6usize,
        s in 0..SPP.len(),
        sampler in 0..3usize,
        seed in any::<u64>(),
        (j0, rows) in (0..20u32, 1..20u32),
    ) {
        let mut tris = tris;
        if let Some((cx, cy, n, r)) = fan_at {
            tris.extend(fan([cx, cy], n, r));
        }
        if let Some(scene) = scene_2d(tris, w, h) {
            let sampler = [Sampler::Stratified, Sampler::Random, Sampler::Grid][sampler % 3];
            let j0 = j0 % h;
            let rows = rows.min(h - j0);
            assert_identical(&scene, filter(k), SPP[s], sampler, seed, (j0, rows));
        }
    }
}

/// Built-in `name` at `width × 37`, turned and shifted off the pixel grid (300 triangles for
/// `random`): the scenes of the built-in identity tests.
pub(super) fn builtin(name: &str, width: u32) -> Scene {
    let o = BuiltinOptions {
        width: Some(width),
        height: Some(37),
        angle: 17.0,
        offset: 0.25,
        count: match name {
            "random" => Some(300),
            "deep" => Some(60),
            _ => None,
        },
    };
    generate(name, &o).unwrap().validate().unwrap()
}

#[test]
fn every_builtin_is_bit_identical() {
    // Wider than one grid cell and one band, not a multiple of either, for every filter.
    for (name, _) in BUILTINS {
        let scene = builtin(name, 45);
        for (k, spp, sampler) in [
            (0, 16, Sampler::Stratified),
            (1, 5, Sampler::Random),
            (2, 17, Sampler::Stratified),
            (3, 4, Sampler::Stratified),
            (4, 9, Sampler::Stratified),
            (5, 16, Sampler::Grid),
            (1, 9, Sampler::Grid),
        ] {
            let lit = assert_identical(&scene, filter(k), spp, sampler, 7, (3, 30));
            assert!(lit > 0, "{name}: the scene should cover some pixels");
        }
    }
}
