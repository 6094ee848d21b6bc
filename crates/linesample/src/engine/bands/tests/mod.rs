//! Point sampling against exact values: constant regions, straight edges (whose exact
//! filtered value is the filter's `cdf` of the signed distance), convergence rates and
//! determinism; and, in [`identity`], the engine against the per-sample engine it replaced
//! ([`per_sample`]), bit for bit.

mod identity;
mod per_sample;
mod subrows;

use crate::builtin::{generate, BuiltinOptions};
use crate::filter::{Filter, FilterKind, FilterSpec};
use crate::method::Method;
use crate::quadrature::integrate;
use crate::render::{render, RenderOptions};
use crate::sample::stratified::Sampler;
use crate::scene::{Scene, SceneDesc, TriangleDesc};
use crate::testutil::on_threads;
use crate::Image;

const SIZE: u32 = 16;

/// The built-in edge at `angle` degrees through the centre of a `SIZE × SIZE` image.
fn edge_scene(angle: f64, offset: f64) -> Scene {
    let o = BuiltinOptions {
        width: Some(SIZE),
        height: Some(SIZE),
        angle,
        offset,
        count: None,
    };
    generate("edge", &o).unwrap().validate().unwrap()
}

/// Signed distance from pixel `(i, j)`'s centre into the lit side of [`edge_scene`]
/// (the lit side is `+n`, `n = (−sin θ, cos θ)`, through the centre shifted by `offset·n`).
fn distance(angle: f64, offset: f64, i: u32, j: u32) -> f64 {
    let th = angle.to_radians();
    let n = [-th.sin(), th.cos()];
    let p = [
        SIZE as f64 / 2.0 + offset * n[0],
        SIZE as f64 / 2.0 + offset * n[1],
    ];
    n[0] * (i as f64 + 0.5 - p[0]) + n[1] * (j as f64 + 0.5 - p[1])
}

fn point(spp: u32, sampler: Sampler, seed: u64) -> RenderOptions {
    RenderOptions {
        method: Method::Point { spp, sampler },
        seed,
        ..Default::default()
    }
}

/// Mean of |point − exact| over the pixels whose footprint the edge crosses (the others are
/// exact, see `fully_covered_and_empty_pixels_are_exact`), and their count.
fn edge_error(img: &Image, f: &Filter, angle: f64, offset: f64) -> (f64, usize) {
    let mut sum = 0.0;
    let mut count = 0;
    for j in 0..SIZE {
        for i in 0..SIZE {
            let d = distance(angle, offset, i, j);
            if d.abs() < f.radius() {
                sum += (img.get(i, j)[0] as f64 - f.cdf(d)).abs();
                count += 1;
            }
        }
    }
    (sum / count as f64, count)
}

#[test]
fn fully_covered_and_empty_pixels_are_exact() {
    // A triangle far larger than the image: every pixel, borders included, is exactly its
    // colour (the weighted mean of equal values), for every filter and both samplers.
    let color = [0.3, 0.6, 0.9];
    let desc = SceneDesc::screen(
        12,
        9,
        [0.0; 3],
        vec![TriangleDesc::flat(
            [
                [-50.0, -50.0, 0.0],
                [200.0, -50.0, 0.0],
                [-50.0, 200.0, 0.0],
            ],
            color,
        )],
    );
    let scene = desc.validate().unwrap();
    let expected = color.map(|c| c as f32);
    for kind in FilterKind::ALL {
        for sampler in [Sampler::Stratified, Sampler::Random] {
            let opts = RenderOptions {
                filter: FilterSpec::of(kind),
                ..point(5, sampler, 1)
            };
            let img = render(&scene, &opts, None).unwrap();
            assert!(img.pixels.iter().all(|p| *p == expected), "{kind:?}");
        }
    }
    // Far from the edge (beyond the radius) pixels are exactly 0 or 1.
    let img = render(&edge_scene(30.0, 0.0), &point(16, Sampler::Random, 0), None).unwrap();
    for j in 0..SIZE {
        for i in 0..SIZE {
            let d = distance(30.0, 0.0, i, j);
            if d.abs() > 1.0 + 1e-9 {
                assert_eq!(img.get(i, j)[0], if d > 0.0 { 1.0 } else { 0.0 });
            }
        }
    }
}

#[test]
fn axis_aligned_edge_matches_the_cdf_row_by_row() {
    // A horizontal edge at y = 8.25 (offset 0.25): every pixel of a row has the same exact
    // value cdf(j + 0.5 − 8.25). With 1024 stratified samples (32 × 32 strata) the rows
    // crossing the edge deviate by ≲ 0.62·N^(−3/4) ≈ 3.2e-3 (one standard deviation, see
    // the derivation in `stratified_4096_is_within_its_noise_of_exact`); allow 4 of them.
    let f = FilterSpec::default().build().unwrap();
    let img = render(
        &edge_scene(0.0, 0.25),
        &point(1024, Sampler::Stratified, 9),
        None,
    )
    .unwrap();
    for j in 0..SIZE {
        let exact = f.cdf(distance(0.0, 0.25, 0, j));
        for i in 0..SIZE {
            let v = img.get(i, j)[0] as f64;
            assert!(
                (v - exact).abs() < 4.0 * 3.2e-3,
                "({i}, {j}): {v} vs {exact}"
            );
        }
    }
}

/// Expected standard deviation, for `N` random samples, of one pixel's estimate at distance
/// `d` from an edge between 0 and 1 (radially symmetric filter). Linearizing the ratio
/// estimator, `e ≈ (1/N)·Σ f(xₖ)(L(xₖ) − v)` over a Poisson-like field of density `N`, so
/// `Var e ≈ (1/N)·∫∫ f²·(L − v)²` with `v = cdf(d)`: `(1 − v)²` on the lit side, `v²` on
/// the dark side.
fn random_std(f: &Filter, d: f64, n: u32) -> f64 {
    let r = f.radius();
    let v = f.cdf(d);
    let f2 = |t: f64| {
        let h = (r * r - t * t).max(0.0).sqrt();
        integrate(&|s| f.evaluate(t, s).powi(2), -h, h, 1e-12)
    };
    // The lit side is t > −d in the frame where the edge normal is +t.
    let lit = integrate(&f2, (-d).max(-r), r, 1e-10);
    let total = integrate(&f2, -r, r, 1e-10);
    (((1.0 - v).powi(2) * lit + v * v * (total - lit)) / n as f64).sqrt()
}

#[test]
fn random_error_matches_its_predicted_noise_and_shrinks_as_one_over_root_n() {
    // For a Gaussian-distributed error, E|e| = √(2/π)·σ. The mean over ~40 edge pixels of
    // neighbouring (correlated) pixels fluctuates by ~15 %; allow ±35 %.
    let f = FilterSpec::default().build().unwrap();
    let (angle, offset) = (30.0, 0.1);
    let scene = edge_scene(angle, offset);
    let mut measured = Vec::new();
    for n in [64u32, 1024] {
        let img = render(&scene, &point(n, Sampler::Random, 5), None).unwrap();
        let (err, count) = edge_error(&img, &f, angle, offset);
        let mut predicted = 0.0;
        for j in 0..SIZE {
            for i in 0..SIZE {
                let d = distance(angle, offset, i, j);
                if d.abs() < f.radius() {
                    predicted += random_std(&f, d, n);
                }
            }
        }
        predicted *= (2.0 / std::f64::consts::PI).sqrt() / count as f64;
        eprintln!("random N={n}: mean |err| {err:.3e}, predicted {predicted:.3e}, {count} px");
        assert!(
            (err / predicted - 1.0).abs() < 0.35,
            "N = {n}: {err} vs {predicted}"
        );
        measured.push(err);
    }
    // 16× the samples: 4× smaller error (1/√N), within the same ±35 % on each.
    let ratio = measured[0] / measured[1];
    assert!((4.0 / 1.8..=4.0 * 1.8).contains(&ratio), "ratio {ratio}");
}

#[test]
fn stratified_4096_is_within_its_noise_of_exact() {
    // Noise bound for N stratified samples per pixel (h = N^(−1/2) strata), the paper's
    // filter (f_max = 1/Z = 0.736, f(R) = 0.0996, max |∇f| = 0.893), one edge:
    // - strata cut by the edge: the sample's value is Bernoulli, variance ≤ ¼·f_max²·(1/N)²
    //   each, and a chord of length ≤ 2R cuts ≤ 2R·√2·√N of them: σ₁ ≤ 0.619·N^(−3/4);
    // - strata cut by the truncation circle r = R (the filter jumps by f(R)): ≤ 8R·√N of
    //   them: σ₂ ≤ √2·f(R)·N^(−3/4) = 0.141·N^(−3/4);
    // - smooth variation of f inside the ~πR²N uncut strata: σ₃ ≤ √(π/12)·0.893/N.
    // So σ ≤ 0.635·N^(−3/4) + 0.46/N = 1.35e-3 at N = 4096, and E|e| ≤ √(2/π)·σ = 1.08e-3.
    // The measured mean over the edge pixels must stay below that worst-case bound.
    let f = FilterSpec::default().build().unwrap();
    let bound = |n: f64| (2.0 / std::f64::consts::PI).sqrt() * (0.635 * n.powf(-0.75) + 0.46 / n);
    let mut errs = Vec::new();
    for angle in [0.0, 30.0, 45.0] {
        let offset = 0.1;
        let scene = edge_scene(angle, offset);
        for n in [256u32, 4096] {
            let img = render(&scene, &point(n, Sampler::Stratified, 2), None).unwrap();
            let (err, count) = edge_error(&img, &f, angle, offset);
            eprintln!(
                "stratified {angle}° N={n}: mean |err| {err:.3e} over {count} px, bound {:.3e}",
                bound(n as f64)
            );
            assert!(err < bound(n as f64), "{angle}°, N = {n}: {err}");
            assert!(err > 0.0, "noise-free estimate is implausible");
            errs.push(err);
        }
    }
    // O(N^(−3/4)): 16× the samples give 8× less error, where random sampling would give 4×.
    // Summed over the three angles (~115 pixels, so the ratio's noise is ~10 %), the ratio
    // must be clearly above 4.
    let coarse: f64 = errs.iter().step_by(2).sum();
    let fine: f64 = errs.iter().skip(1).step_by(2).sum();
    let ratio = coarse / fine;
    eprintln!("stratified error ratio N=256 / N=4096: {ratio}");
    assert!(ratio > 5.5, "ratio {ratio}");
}

#[test]
fn border_pixels_converge_to_the_integral_over_the_plane() {
    // A vertical edge at x = 0.3 lights x > 0.3: the first column's footprint reaches
    // outside the image, where the halo's samples must stand in for the plane. Without the
    // halo the weights would renormalize over the image (which here drops only dark area)
    // and column 0 would read well above cdf(0.2).
    let desc = SceneDesc::screen(
        4,
        4,
        [0.0; 3],
        vec![TriangleDesc::flat(
            [[0.3, -50.0, 0.0], [80.0, 2.0, 0.0], [0.3, 50.0, 0.0]],
            [1.0; 3],
        )],
    );
    let scene = desc.validate().unwrap();
    let f = FilterSpec::default().build().unwrap();
    let img = render(&scene, &point(4096, Sampler::Stratified, 0), None).unwrap();
    for j in 0..4 {
        let v = img.get(0, j)[0] as f64;
        // One pixel, σ ≤ 1.35e-3 (see above): allow 4σ.
        assert!(
            (v - f.cdf(0.2)).abs() < 5.4e-3,
            "row {j}: {v} vs {}",
            f.cdf(0.2)
        );
    }
}

#[test]
fn same_output_for_any_thread_count_and_different_for_another_seed() {
    let o = BuiltinOptions {
        width: Some(40),
        height: Some(37),
        count: Some(9),
        ..Default::default()
    };
    let scene = generate("starburst", &o).unwrap().validate().unwrap();
    for sampler in [Sampler::Stratified, Sampler::Random] {
        let opts = RenderOptions {
            filter: FilterSpec::of(FilterKind::Mitchell),
            ..point(7, sampler, 42)
        };
        let run = |threads| on_threads(threads, || render(&scene, &opts, None).unwrap());
        let one = run(1);
        assert_eq!(one, run(2));
        assert_eq!(one, run(5));
        let other = RenderOptions { seed: 43, ..opts };
        assert_ne!(one, render(&scene, &other, None).unwrap());
    }
}

#[test]
fn method_names_round_trip() {
    for s in ["point:16", "point:256", "point:7:random", "line", "regular"] {
        let m: Method = s.parse().unwrap();
        assert_eq!(m.to_string(), s);
    }
    assert_eq!(
        "point".parse::<Method>(),
        Ok(Method::Point {
            spp: crate::render::DEFAULT_SPP,
            sampler: Sampler::Stratified
        })
    );
    for bad in ["point:0", "point:x", "point:4:halton", "point:4:random:1"] {
        assert!(bad.parse::<Method>().is_err(), "{bad}");
    }
    let scene = edge_scene(0.0, 0.0);
    assert!(render(&scene, &point(0, Sampler::Random, 0), None).is_err());
}

#[test]
fn every_filter_converges_on_an_axis_aligned_edge() {
    // For an edge along x, the exact value of any filter is its marginal's cdf of the
    // signed distance, border columns included (their footprints reach into the halo). Per
    // pixel, the cut-strata term dominates the noise: σ ≤ f_max·√(√2·2R/4)·N^(−3/4) (the
    // derivation of `stratified_4096_is_within_its_noise_of_exact` with a chord ≤ 2R, for
    // the square supports as well since an axis-aligned chord is at most 2R long), plus
    // 0.5/N for the smooth variation of f. Allow 5σ on every pixel. A missing halo or a
    // wrong normalization would be off by ≥ 0.05 at the borders.
    let n = 1024u32;
    let (angle, offset) = (0.0, 0.1);
    let scene = edge_scene(angle, offset);
    for kind in FilterKind::ALL {
        let spec = FilterSpec::of(kind);
        let f = spec.build().unwrap();
        let r = f.radius();
        let f_max = f.evaluate(0.0, 0.0);
        let sigma =
            f_max * (std::f64::consts::SQRT_2 * 2.0 * r / 4.0).sqrt() * (n as f64).powf(-0.75)
                + 0.5 / n as f64;
        let opts = RenderOptions {
            filter: spec,
            ..point(n, Sampler::Stratified, 4)
        };
        let img = render(&scene, &opts, None).unwrap();
        let mut worst: f64 = 0.0;
        for j in 0..SIZE {
            for i in 0..SIZE {
                let exact = f.cdf(distance(angle, offset, i, j));
                worst = worst.max((img.get(i, j)[0] as f64 - exact).abs());
            }
        }
        eprintln!(
            "{kind:?}: worst |err| {worst:.2e}, 5σ = {:.2e}",
            5.0 * sigma
        );
        assert!(worst < 5.0 * sigma, "{kind:?}: {worst}");
    }
}
