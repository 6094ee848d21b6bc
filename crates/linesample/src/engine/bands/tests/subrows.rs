//! The sub-row path ([`crate::engine::bands::subrows`]) against the per-sample reference
//! ([`super::per_sample`]) on the grid pattern: every pixel's value (the `f64` before the
//! film's conversion) must have the same bits — on random scenes (depth ties, gradients,
//! shared edges, sub-pixel triangles, vertices snapped to pixel and stratum boundaries), every
//! filter family (Mitchell has negative lobes; radius 1.5 a two-pixel halo), square and
//! non-square sample counts, odd sizes, any window of rows; on every built-in scene and the
//! textured one; and through the `Renderer`: the bands engine's image, windows of rows, any
//! thread count.

use super::identity::{builtin, fan, filter, triangle};
use super::per_sample;
use crate::builtin::{generate, generate_textured, BuiltinOptions, BUILTINS};
use crate::engine::bands::subrows::{Plan, Subrows, MAX_BUFFER_BYTES};
use crate::engine::{Engine, Renderer};
use crate::filter::{FilterKind, FilterSpec};
use crate::frame::Frame;
use crate::method::Method;
use crate::sample::stratified::Sampler;
use crate::scene::Scene;
use crate::testutil::{on_threads, scene_2d};
use proptest::prelude::*;

/// Asserts that the sub-row path's values of rows `j0 .. j0 + rows` have the bits of the
/// per-sample reference's (`sum / weight`, or `own / N` where the weight is not positive, as
/// the bands engine finishes a pixel); returns how many differ from the background.
fn assert_identical(scene: &Scene, spec: FilterSpec, spp: u32, (j0, rows): (u32, u32)) -> usize {
    let f = spec.build().unwrap();
    let (w, h) = (scene.width, scene.height);
    let plan = Plan::new(&f, spp, (w, h)).expect("an exact plan for the built-in filters");
    let (got, slow) = per_sample::with_engine(scene, &f, (spp, Sampler::Grid, 3), |e, tris| {
        let fast = Subrows {
            tris,
            background: scene.background,
            plan: &plan,
        };
        (
            fast.values(j0..j0 + rows),
            per_sample::accumulate(e, j0, rows),
        )
    });
    assert_eq!(got.len(), slow.len());
    let what = format!("{w}×{h}, point:{spp}:grid, {spec:?}");
    let mut lit = 0;
    for (k, (a, s)) in got.iter().zip(&slow).enumerate() {
        let want = if s.weight > 0.0 {
            s.sum / s.weight
        } else {
            s.own * (1.0 / spp as f64)
        };
        let (i, j) = (k as u32 % w, j0 + k as u32 / w);
        assert_eq!(
            a.to_array().map(f64::to_bits),
            want.to_array().map(f64::to_bits),
            "{what}: rows {j0}+{rows}, pixel ({i}, {j}): {a} vs {want}"
        );
        lit += usize::from(*a != scene.background);
    }
    lit
}

const SPP: [u32; 10] = [1, 2, 3, 4, 5, 8, 9, 16, 17, 64];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn random_scenes_are_bit_identical_to_the_per_sample_loop(
        tris in prop::collection::vec(triangle(21.0, 19.0), 1..12),
        fan_at in prop::option::of((3.0..18.0f64, 3.0..16.0f64, 3..10usize, 1.0..8.0f64)),
        (w, h) in (1..22u32, 1..20u32),
        k in 0..6usize,
        s in 0..SPP.len(),
        (j0, rows) in (0..20u32, 1..20u32),
    ) {
        let mut tris = tris;
        if let Some((cx, cy, n, r)) = fan_at {
            tris.extend(fan([cx, cy], n, r));
        }
        if let Some(scene) = scene_2d(tris, w, h) {
            let j0 = j0 % h;
            let rows = rows.min(h - j0);
            assert_identical(&scene, filter(k), SPP[s], (j0, rows));
        }
    }
}

#[test]
fn every_builtin_is_bit_identical_to_the_per_sample_loop() {
    // Taller than a bin, wider than two tiles of the gather (141 px: the last tile partial
    // and not a multiple of the register block); N = 1, 4, 9, 16, 64 and a non-square 8,
    // across the filters (k ≥ 4: radius 1.5).
    for (name, _) in BUILTINS {
        let scene = builtin(name, 141);
        for (k, spp) in [(0, 16), (1, 1), (2, 9), (3, 4), (4, 64), (5, 8)] {
            let lit = assert_identical(&scene, filter(k), spp, (0, 37));
            assert!(lit > 0, "{name}: the scene should cover some pixels");
        }
        assert_identical(&scene, filter(0), 16, (5, 19));
    }
}

#[test]
fn a_textured_scene_is_bit_identical_to_the_per_sample_loop() {
    let o = BuiltinOptions {
        width: Some(41),
        height: Some(35),
        angle: 23.0,
        ..Default::default()
    };
    let scene = generate_textured("texture-checker", &o).unwrap();
    assert!(scene.triangles.iter().any(|t| t.tex.is_some()));
    for (k, spp) in [(0, 16), (1, 4), (3, 9)] {
        assert!(assert_identical(&scene, filter(k), spp, (0, 35)) > 0);
    }
}

fn frame(name: &str, w: u32, h: u32, kind: FilterKind) -> Frame {
    let o = BuiltinOptions {
        width: Some(w),
        height: Some(h),
        count: match name {
            "random" => Some(500),
            "deep" => Some(60),
            _ => None,
        },
        ..Default::default()
    };
    let scene = generate(name, &o).unwrap().validate().unwrap();
    Frame::new(&scene, &FilterSpec::of(kind)).unwrap()
}

fn grid(spp: u32) -> Method {
    Method::Point {
        spp,
        sampler: Sampler::Grid,
    }
}

fn bits(pixels: &[[f32; 3]]) -> Vec<[u32; 3]> {
    pixels.iter().map(|p| p.map(f32::to_bits)).collect()
}

#[test]
fn the_renderer_gives_the_bands_engines_image_at_any_thread_count() {
    for (name, kind) in [
        ("starburst", FilterKind::Gaussian),
        ("random", FilterKind::Mitchell),
        ("comb", FilterKind::Box),
    ] {
        let f = frame(name, 67, 45, kind);
        for spp in [1, 16] {
            let bands = Renderer::new(&f, grid(spp), Some(Engine::Bands), 0).unwrap();
            let fast = Renderer::new(&f, grid(spp), None, 0).unwrap();
            assert_eq!(Engine::default_for(grid(spp)), Engine::Subrows);
            let want = bits(&bands.render(None).pixels);
            for threads in [1, 3] {
                let got = on_threads(threads, || fast.render(None));
                assert_eq!(
                    bits(&got.pixels),
                    want,
                    "{name} point:{spp}:grid, {threads} threads"
                );
            }
        }
    }
}

#[test]
fn windows_of_rows_are_the_rows_of_the_whole_render() {
    let f = frame("starburst", 50, 77, FilterKind::Gaussian);
    let r = Renderer::new(&f, grid(9), Some(Engine::Subrows), 0).unwrap();
    let c = r.chunk_rows();
    assert_eq!(c, crate::engine::bands::subrows::BAND);
    let whole = bits(&r.render(None).pixels);
    let mut stacked = Vec::new();
    let mut j = 0;
    while j < 77 {
        let end = (j + c).min(77);
        stacked.extend(bits(&r.render_rows(j..end, None).pixels));
        j = end;
    }
    assert_eq!(stacked, whole);
}

#[test]
fn only_the_grid_pattern_runs_on_subrows_and_huge_counts_fall_back_to_bands() {
    let f = frame("starburst", 30, 20, FilterKind::Gaussian);
    for sampler in [Sampler::Stratified, Sampler::Random] {
        let m = Method::Point { spp: 4, sampler };
        assert!(!Engine::Subrows.runs(m));
        assert!(Renderer::new(&f, m, Some(Engine::Subrows), 0).is_err());
    }
    // 2¹⁶ samples at 30 px wide: 24·N·(30 + 2) bytes of colours alone exceed the budget, so
    // the plan is refused and the renderer takes the bands engine (same bits).
    let spp = 1 << 16;
    assert!(24 * spp as u64 * 32 > MAX_BUFFER_BYTES);
    assert!(Plan::new(f.filter(), spp, (30, 20)).is_none());
    let r = Renderer::new(&f, grid(spp), None, 0).unwrap();
    assert_eq!(r.chunk_rows(), crate::engine::bands::BAND);
    // The table's denominator is the midpoint rule for N·∫∫f = N over the support: within a
    // few per cent of N for 16 samples a pixel (the truncated Gaussian's jump at R costs
    // most of it), and positive, so no empty-weight rule.
    for kind in FilterKind::ALL {
        let f = frame("starburst", 30, 20, kind);
        let sum = Plan::new(f.filter(), 16, (30, 20))
            .unwrap()
            .weight_sum()
            .unwrap();
        assert!((sum / 16.0 - 1.0).abs() < 0.05, "{kind:?}: Σw = {sum}");
    }
}
