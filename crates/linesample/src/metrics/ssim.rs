//! Structural similarity (SSIM; Wang, Bovik, Sheikh & Simoncelli, "Image Quality
//! Assessment: From Error Visibility to Structural Similarity", IEEE TIP 2004).
//!
//! For windows `x`, `y` with Gaussian-weighted means `μ`, variances `σ²` and covariance
//! `σ_xy` (Eq. 13 of the paper):
//!
//! ```text
//! SSIM(x, y) = (2μₓμᵧ + C₁)(2σₓᵧ + C₂) / ((μₓ² + μᵧ² + C₁)(σₓ² + σᵧ² + C₂)),
//! C₁ = (K₁L)², C₂ = (K₂L)², K₁ = 0.01, K₂ = 0.03, L = 1,
//! ```
//!
//! with the paper's 11×11 circular-symmetric Gaussian window, σ = 1.5, normalized to sum 1.
//! The image SSIM is the mean over every window position fully inside the image (the
//! authors' `ssim.m` uses this "valid" region), so both sides must be at least 11 pixels.
//!
//! **Channel choice.** SSIM is computed on Rec. 709 luminance
//! `Y = 0.2126 R + 0.7152 G + 0.0722 B` of the *linear-light* values, with dynamic range
//! `L = 1`. (Wang et al. apply it to gamma-encoded 8-bit grey levels; in linear light dark
//! regions weigh less. Our comparisons are of renderings in linear light, so we keep one
//! space for every metric and say so.)

use super::{check_same_size, MetricError};
use crate::film::Image;

/// Window side.
pub const WINDOW: usize = 11;
/// Window standard deviation in pixels.
pub const SIGMA: f64 = 1.5;
/// `K₁`.
pub const K1: f64 = 0.01;
/// `K₂`.
pub const K2: f64 = 0.03;

/// Rec. 709 luminance of a linear RGB pixel.
#[inline]
pub fn luminance(p: [f32; 3]) -> f64 {
    0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64
}

/// The normalized 1D Gaussian of the window; the 2D window is its outer product.
pub fn window_1d() -> [f64; WINDOW] {
    let c = (WINDOW / 2) as f64;
    let mut w = [0.0; WINDOW];
    for (k, v) in w.iter_mut().enumerate() {
        let x = k as f64 - c;
        *v = (-x * x / (2.0 * SIGMA * SIGMA)).exp();
    }
    let s: f64 = w.iter().sum();
    w.map(|v| v / s)
}

/// Valid separable filtering of a `w × h` plane: `(w − 10) × (h − 10)` outputs.
fn filter_valid(plane: &[f64], w: usize, h: usize, k: &[f64; WINDOW]) -> Vec<f64> {
    let (ow, oh) = (w + 1 - WINDOW, h + 1 - WINDOW);
    let mut rows = vec![0.0; ow * h];
    for y in 0..h {
        for x in 0..ow {
            rows[y * ow + x] = (0..WINDOW).map(|t| k[t] * plane[y * w + x + t]).sum();
        }
    }
    let mut out = vec![0.0; ow * oh];
    for y in 0..oh {
        for x in 0..ow {
            out[y * ow + x] = (0..WINDOW).map(|t| k[t] * rows[(y + t) * ow + x]).sum();
        }
    }
    out
}

/// The SSIM of every valid window position, row-major, `(W − 10) × (H − 10)`.
pub fn ssim_map(a: &Image, b: &Image) -> Result<(u32, u32, Vec<f64>), MetricError> {
    check_same_size(a, b)?;
    let (w, h) = (a.width as usize, a.height as usize);
    if w < WINDOW || h < WINDOW {
        return Err(MetricError::TooSmall {
            metric: "SSIM",
            min: WINDOW as u32,
            width: a.width,
            height: a.height,
        });
    }
    let x: Vec<f64> = a.pixels.iter().map(|&p| luminance(p)).collect();
    let y: Vec<f64> = b.pixels.iter().map(|&p| luminance(p)).collect();
    let k = window_1d();
    let prod = |p: &[f64], q: &[f64]| -> Vec<f64> { p.iter().zip(q).map(|(u, v)| u * v).collect() };
    let mx = filter_valid(&x, w, h, &k);
    let my = filter_valid(&y, w, h, &k);
    let mxx = filter_valid(&prod(&x, &x), w, h, &k);
    let myy = filter_valid(&prod(&y, &y), w, h, &k);
    let mxy = filter_valid(&prod(&x, &y), w, h, &k);
    let (c1, c2) = (K1 * K1, K2 * K2);
    let map = (0..mx.len())
        .map(|i| {
            let (ux, uy) = (mx[i], my[i]);
            let sxx = mxx[i] - ux * ux;
            let syy = myy[i] - uy * uy;
            let sxy = mxy[i] - ux * uy;
            ((2.0 * ux * uy + c1) * (2.0 * sxy + c2))
                / ((ux * ux + uy * uy + c1) * (sxx + syy + c2))
        })
        .collect();
    Ok(((w + 1 - WINDOW) as u32, (h + 1 - WINDOW) as u32, map))
}

/// The mean SSIM of `a` against `b` (symmetric; 1 for identical images).
pub fn ssim(a: &Image, b: &Image) -> Result<f64, MetricError> {
    let (_, _, map) = ssim_map(a, b)?;
    Ok(map.iter().sum::<f64>() / map.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from_fn(w: u32, h: u32, f: impl Fn(u32, u32) -> f32) -> Image {
        let mut img = Image::new(w, h);
        for j in 0..h {
            for i in 0..w {
                img.set(i, j, [f(i, j); 3]);
            }
        }
        img
    }

    fn pattern(i: u32, j: u32) -> f32 {
        // A deterministic texture in [0.1, 0.9].
        0.5 + 0.4 * ((i as f32 * 1.7 + j as f32 * 0.9).sin() * (j as f32 * 0.43).cos())
    }

    #[test]
    fn identical_images_give_one() {
        let a = from_fn(20, 15, pattern);
        let s = ssim(&a, &a).unwrap();
        assert!((s - 1.0).abs() < 1e-12, "{s}");
    }

    #[test]
    fn constant_images_have_the_closed_form() {
        // σ = 0 everywhere: SSIM = (2ab + C₁)/(a² + b² + C₁) · C₂/C₂.
        let (a, b) = (0.25f32, 0.5f32);
        let s = ssim(&from_fn(11, 11, |_, _| a), &from_fn(11, 11, |_, _| b)).unwrap();
        let (a, b) = (a as f64, b as f64);
        let c1 = K1 * K1;
        let expected = (2.0 * a * b + c1) / (a * a + b * b + c1);
        assert!((s - expected).abs() < 1e-12, "{s} vs {expected}");
    }

    #[test]
    fn affine_change_of_one_window_matches_the_formula() {
        // One 11×11 window, y = α·x + β: μᵧ = αμₓ + β, σᵧ² = α²σₓ², σₓᵧ = ασₓ². The window
        // moments are computed here directly from the 2D weights.
        let (alpha, beta) = (0.5f64, 0.2f64);
        let x = from_fn(11, 11, pattern);
        let y = from_fn(11, 11, |i, j| (alpha * pattern(i, j) as f64 + beta) as f32);
        let k = window_1d();
        let (mut m, mut m2) = (0.0, 0.0);
        for j in 0..11 {
            for i in 0..11 {
                let v = x.get(i, j)[0] as f64;
                let wgt = k[i as usize] * k[j as usize];
                m += wgt * v;
                m2 += wgt * v * v;
            }
        }
        let var = m2 - m * m;
        let my = alpha * m + beta;
        let (c1, c2) = (K1 * K1, K2 * K2);
        let expected = ((2.0 * m * my + c1) * (2.0 * alpha * var + c2))
            / ((m * m + my * my + c1) * ((1.0 + alpha * alpha) * var + c2));
        let s = ssim(&x, &y).unwrap();
        // y is stored as f32 (relative rounding 6e-8): allow 1e-6.
        assert!((s - expected).abs() < 1e-6, "{s} vs {expected}");
        assert!(s < 0.99);
    }

    #[test]
    fn symmetric_bounded_and_too_small_is_an_error() {
        let a = from_fn(16, 13, pattern);
        let b = from_fn(16, 13, |i, j| pattern(j, i));
        let (s1, s2) = (ssim(&a, &b).unwrap(), ssim(&b, &a).unwrap());
        assert!((s1 - s2).abs() < 1e-12 && s1 < 1.0 && s1 > -1.0);
        let (_, _, map) = ssim_map(&a, &b).unwrap();
        assert_eq!(map.len(), 6 * 3);
        assert!(matches!(
            ssim(&from_fn(10, 30, pattern), &from_fn(10, 30, pattern)),
            Err(MetricError::TooSmall { .. })
        ));
    }
}
