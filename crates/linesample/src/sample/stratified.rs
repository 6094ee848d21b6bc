//! Sample patterns over one pixel's unit square: jittered-stratified and independent random.
//!
//! **Stratified rule.** `N` samples are placed one per cell of a near-square partition of
//! the unit square into `N` cells of equal area `1/N`:
//! - `rows = round(√N)` (computed exactly in integers), so a perfect square `N = n²` gives
//!   exactly `n` rows;
//! - the first `N mod rows` rows hold `⌊N/rows⌋ + 1` cells, the others `⌊N/rows⌋`;
//! - row `r` holding `k_r` cells has height `k_r/N` and its cells width `1/k_r`, so every
//!   cell has area exactly `1/N` and the pattern stays an unbiased stratification
//!   (each cell is sampled with density `N` over its area).
//!
//! For `N = n²` this is the `n × n` jittered grid; for other `N` the cells are within a
//! factor of about 2 of square (e.g. `N = 8`: rows of 3, 3, 2). Within each cell the
//! sample is uniform (jitter). Cells are visited row by row, top to bottom.
//!
//! **Grid.** The stratified rule's cells (the same rows, the same cells), each sample at its
//! cell's centre instead of jittered: the same ordered pattern in every pixel, drawing
//! nothing from the stream. Each offset is rounded to a multiple of `2⁻²⁰` px
//! ([`GRID_STEP`]): cell `c` of a row of `k` cells has `u = round((2c + 1)·2²⁰ / 2k) / 2²⁰`,
//! and a row of `k` cells below `top` others has `v = round((2·top + k)·2²⁰ / 2N) / 2²⁰`
//! (rounding halves up, in integers). The rounding moves a centre by at most `2⁻²¹`, less
//! than half a cell's width `1/k` or height `k/N` (both at least `2⁻²⁰` for
//! `N ≤ 2²⁰`), so each sample stays inside its cell. Why round: a sample's position
//! `i + u` is then exact in `f64` for every pixel index `|i| < 2³²` (it is an integer
//! multiple of `2⁻²⁰` below `2⁵²·2⁻²⁰`), and so is its offset from any pixel centre,
//! `(i' + u) − (i + ½)` (a difference of two such multiples): every pixel sees its
//! neighbours' samples at the same offsets, to the bit, so the filter weights are one table
//! for the whole image ([`crate::engine::bands::subrows`] relies on it). Not an unbiased
//! estimator of the filtered image (a fixed ordered grid aliases on patterns at its
//! frequency), kept beside the others as the supersampler a rasterizer would use.
//!
//! **Random.** `N` independent uniform points in the square.
//!
//! Stratified and random draw from the pixel's own [`SplitMix64`] stream, so a pixel's samples depend on
//! `(seed, i, j)` only.

use super::rng::SplitMix64;

/// How the samples of a pixel are distributed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Sampler {
    /// Jittered on a near-square grid of strata (see the module docs).
    Stratified,
    /// Independent uniform.
    Random,
    /// The stratified cells' centres, the same in every pixel (see the module docs).
    Grid,
}

impl Sampler {
    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            Sampler::Stratified => "stratified",
            Sampler::Random => "random",
            Sampler::Grid => "grid",
        }
    }
}

impl std::str::FromStr for Sampler {
    type Err = crate::error::MethodError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "stratified" => Ok(Sampler::Stratified),
            "random" => Ok(Sampler::Random),
            "grid" => Ok(Sampler::Grid),
            _ => Err(crate::error::MethodError::UnknownSampler(s.to_string())),
        }
    }
}

/// `round(√n)` for `n ≥ 1`, exactly: `r = ⌊√n⌋`, plus one when `n > r² + r`
/// (because `(r + ½)² = r² + r + ¼`).
pub fn stratified_rows(n: u32) -> u32 {
    let mut r = (n as f64).sqrt() as u32;
    // Correct the float estimate so that r = ⌊√n⌋ exactly.
    while r as u64 * r as u64 > n as u64 {
        r -= 1;
    }
    while (r as u64 + 1) * (r as u64 + 1) <= n as u64 {
        r += 1;
    }
    if n as u64 > r as u64 * r as u64 + r as u64 {
        r + 1
    } else {
        r.max(1)
    }
}

/// The step every [`Sampler::Grid`] offset is a multiple of: `2⁻²⁰` px.
pub const GRID_STEP: f64 = 1.0 / (1u64 << 20) as f64;

/// One row of the [`Sampler::Grid`] pattern of `n` samples: its offset `v` and its cells'
/// offsets `u`, left to right (multiples of [`GRID_STEP`], see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct GridRow {
    /// Index of the row's first sample in the pixel's sample order.
    pub first: usize,
    /// The row's `v`, relative to the pixel's top edge.
    pub v: f64,
    /// Its cells' `u`, relative to the pixel's left edge, increasing.
    pub u: Vec<f64>,
}

/// `round(num·2²⁰ / den) · 2⁻²⁰`, halves up, in integers (`num ≤ den`, `den ≤ 2²²`).
fn grid_offset(num: u64, den: u64) -> f64 {
    ((((num << 20) + den / 2) / den) as f64) * GRID_STEP
}

/// The rows of the [`Sampler::Grid`] pattern of `n ≥ 1` samples, top to bottom: the
/// stratified rule's rows and cells, each sample at its cell's centre rounded to
/// [`GRID_STEP`].
pub fn grid_rows(n: u32) -> Vec<GridRow> {
    let n = n.max(1);
    let rows = stratified_rows(n);
    let (base, extra) = (n / rows, n % rows);
    let mut top = 0u32;
    (0..rows)
        .map(|r| {
            let k = base + u32::from(r < extra);
            let row = GridRow {
                first: top as usize,
                v: grid_offset(2 * top as u64 + k as u64, 2 * n as u64),
                u: (0..k)
                    .map(|c| grid_offset(2 * c as u64 + 1, 2 * k as u64))
                    .collect(),
            };
            top += k;
            row
        })
        .collect()
}

/// Calls `emit(u, v)` for each of the `n` samples of one pixel, `(u, v) ∈ [0, 1)²`
/// relative to the pixel's top-left corner.
pub fn for_each_sample(
    sampler: Sampler,
    n: u32,
    rng: &mut SplitMix64,
    mut emit: impl FnMut(f64, f64),
) {
    match sampler {
        Sampler::Random => {
            for _ in 0..n {
                let u = rng.next_f64();
                let v = rng.next_f64();
                emit(u, v);
            }
        }
        Sampler::Stratified => {
            let rows = stratified_rows(n);
            let (base, extra) = (n / rows, n % rows);
            let nf = n as f64;
            let mut top = 0u32; // cells above this row, so the row starts at y = top/N
            for r in 0..rows {
                let k = base + u32::from(r < extra);
                let height = k as f64 / nf;
                let y0 = top as f64 / nf;
                for c in 0..k {
                    let u = (c as f64 + rng.next_f64()) / k as f64;
                    let v = y0 + rng.next_f64() * height;
                    // Rounding could put v a hair past the row; keep it in [0, 1).
                    emit(
                        u.min(1.0 - f64::EPSILON / 2.0),
                        v.min(1.0 - f64::EPSILON / 2.0),
                    );
                }
                top += k;
            }
        }
        Sampler::Grid => {
            for row in grid_rows(n) {
                for &u in &row.u {
                    emit(u, row.v);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect(sampler: Sampler, n: u32, seed: u64) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        let mut rng = SplitMix64::new(seed);
        for_each_sample(sampler, n, &mut rng, |u, v| out.push((u, v)));
        out
    }

    #[test]
    fn rows_are_the_rounded_square_root() {
        for n in 1..=5000u32 {
            let r = stratified_rows(n);
            let exact = (n as f64).sqrt().round() as u32;
            assert_eq!(r, exact, "n = {n}");
        }
        assert_eq!(stratified_rows(16), 4);
        assert_eq!(stratified_rows(4096), 64);
    }

    #[test]
    fn perfect_squares_put_one_sample_in_each_grid_cell() {
        for n in [1u32, 4, 16, 64, 256] {
            let side = (n as f64).sqrt() as usize;
            let mut hits = vec![0; n as usize];
            for (u, v) in collect(Sampler::Stratified, n, 3) {
                let (cu, cv) = ((u * side as f64) as usize, (v * side as f64) as usize);
                hits[cv * side + cu] += 1;
            }
            assert!(hits.iter().all(|&h| h == 1), "n = {n}: {hits:?}");
        }
    }

    #[test]
    fn non_squares_have_n_samples_one_per_equal_area_cell() {
        for n in [2u32, 3, 5, 8, 10, 17, 99] {
            let s = collect(Sampler::Stratified, n, 11);
            assert_eq!(s.len(), n as usize);
            let rows = stratified_rows(n);
            let (base, extra) = (n / rows, n % rows);
            // Rebuild each cell's bounds and check its sample lies inside.
            let mut idx = 0;
            let mut top = 0;
            for r in 0..rows {
                let k = base + u32::from(r < extra);
                for c in 0..k {
                    let (u, v) = s[idx];
                    assert!(u >= c as f64 / k as f64 && u < (c + 1) as f64 / k as f64);
                    assert!(v >= top as f64 / n as f64 && v < (top + k) as f64 / n as f64);
                    idx += 1;
                }
                top += k;
            }
            assert_eq!(top, n);
        }
    }

    #[test]
    fn both_samplers_are_uniform_on_average() {
        // The mean of u over many samples is ½ (stratified: exactly in expectation).
        for sampler in [Sampler::Stratified, Sampler::Random] {
            let mut sum = (0.0, 0.0);
            let mut count = 0;
            for seed in 0..200 {
                for (u, v) in collect(sampler, 10, seed) {
                    assert!((0.0..1.0).contains(&u) && (0.0..1.0).contains(&v));
                    sum.0 += u;
                    sum.1 += v;
                    count += 1;
                }
            }
            // 2000 samples: the random mean has std 1/√(12·2000) ≈ 0.0065; allow 4 of them.
            assert!((sum.0 / count as f64 - 0.5).abs() < 0.026, "{sampler:?}");
            assert!((sum.1 / count as f64 - 0.5).abs() < 0.026, "{sampler:?}");
        }
    }

    #[test]
    fn parses_names() {
        assert_eq!("random".parse::<Sampler>(), Ok(Sampler::Random));
        assert_eq!("stratified".parse::<Sampler>(), Ok(Sampler::Stratified));
        let e = "halton".parse::<Sampler>().unwrap_err();
        assert_eq!(
            e,
            crate::error::MethodError::UnknownSampler("halton".into())
        );
        assert!(e.to_string().contains("'halton'"));
    }
}
