//! LDR-FLIP against values computed by NVIDIA's reference implementation.
//!
//! The reference values below come from NVIDIA's C++ FLIP (FLIP.h as bundled by the
//! `nv-flip-sys` 0.1.1 crate, called through `nv-flip` 0.1.2's `flip(reference, test, ppd)`
//! on `FlipImageRgb8` inputs) on the same 8-bit sRGB images, which are generated here and in
//! the generator script in `docs/metrics.md` by integer formulas. Our side decodes the same
//! bytes with [`srgb8_to_linear`]. The reference computes in `f32`; we allow 2e-4.

use super::*;
use crate::film::srgb8_to_linear;

/// An image from a function giving 8-bit sRGB values.
fn srgb8(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> Image {
    let mut img = Image::new(w, h);
    for j in 0..h {
        for i in 0..w {
            img.set(i, j, f(i, j).map(srgb8_to_linear));
        }
    }
    img
}

/// A white square `[16 + shift, 48 + shift) × [16, 48)` on black, 64 × 64.
fn square(shift: u32) -> Image {
    srgb8(64, 64, |i, j| {
        let v = if (16 + shift..48 + shift).contains(&i) && (16..48).contains(&j) {
            255
        } else {
            0
        };
        [v; 3]
    })
}

/// A colourful 32 × 32 integer texture, and a perturbed copy.
fn texture(perturbed: bool) -> Image {
    srgb8(32, 32, |i, j| {
        let c = [
            (i * 37 + j * 11) % 256,
            (i * 13 + j * 29) % 256,
            (i * i + j * j) % 256,
        ];
        let o = if perturbed { (i * 7 + j * 3) % 31 } else { 0 };
        [(c[0] + o).min(255), c[1].saturating_sub(o), c[2]].map(|v| v as u8)
    })
}

const TOL: f64 = 2e-4;

fn check(test: &Image, reference: &Image, ppd: f64, mean: f64, pixels: &[(usize, f64)]) {
    let map = flip_map(test, reference, ppd).unwrap();
    let m = map.iter().sum::<f64>() / map.len() as f64;
    eprintln!(
        "FLIP mean {m:.9} vs NVIDIA {mean:.9}: {:.1e}",
        (m - mean).abs()
    );
    assert!((m - mean).abs() < TOL, "mean {m} vs NVIDIA {mean}");
    for &(k, v) in pixels {
        assert!(
            (map[k] - v).abs() < TOL,
            "pixel {k}: {} vs NVIDIA {v}",
            map[k]
        );
    }
}

#[test]
fn identical_images_give_zero() {
    let a = texture(false);
    assert_eq!(flip(&a, &a, DEFAULT_PIXELS_PER_DEGREE).unwrap(), 0.0);
}

#[test]
fn black_against_white_matches_the_closed_form_and_nvidia() {
    // Uniform images have no features (ΔE_f = 0), so FLIP = the remapped colour term. With
    // textbook CIELab values of white (100, 0, 0) and of the sRGB primaries green
    // (87.735, −86.183, 83.179) and blue (32.297, 79.188, −107.860):
    // HyAB(white, black) = 100; c = 100^0.7; c_max = HyAB(Hunt(green), Hunt(blue))^0.7;
    // FLIP = pt + (c − pc·c_max)/(c_max − pc·c_max)·(1 − pt).
    let hunt = |l: f64, a: f64, b: f64| [l, 0.01 * l * a, 0.01 * l * b];
    let g = hunt(87.735, -86.183, 83.179);
    let b = hunt(32.297, 79.188, -107.860);
    let cmax =
        ((g[0] - b[0]).abs() + ((g[1] - b[1]).powi(2) + (g[2] - b[2]).powi(2)).sqrt()).powf(QC);
    let c = 100f64.powf(QC);
    let closed = PT + (c - PC * cmax) / (cmax - PC * cmax) * (1.0 - PT);
    let white = srgb8(8, 8, |_, _| [255; 3]);
    let black = srgb8(8, 8, |_, _| [0; 3]);
    let map = flip_map(&black, &white, DEFAULT_PIXELS_PER_DEGREE).unwrap();
    // Rounded textbook Lab values: agree to 1e-4.
    assert!(
        map.iter().all(|v| (v - closed).abs() < 1e-4),
        "{} vs {closed}",
        map[0]
    );
    check(
        &black,
        &white,
        DEFAULT_PIXELS_PER_DEGREE,
        0.967388332,
        &[(0, 0.967388332)],
    );
    // Symmetric.
    let back = flip(&white, &black, DEFAULT_PIXELS_PER_DEGREE).unwrap();
    assert!((back - map[0]).abs() < 1e-12);
}

#[test]
fn shifted_square_matches_nvidia() {
    // Row 32 crosses the left edge at x = 16 (reference) and 17 (test).
    let pixels = [
        (32 * 64 + 15, 0.772916555),
        (32 * 64 + 16, 0.538264751),
        (32 * 64 + 17, 0.497552931),
        (16 * 64 + 16, 0.593254089),
        (32 * 64 + 48, 0.538264751),
    ];
    check(
        &square(1),
        &square(0),
        DEFAULT_PIXELS_PER_DEGREE,
        0.055226475,
        &pixels,
    );
}

#[test]
fn colour_texture_matches_nvidia_at_two_viewing_distances() {
    let (t, r) = (texture(true), texture(false));
    check(
        &t,
        &r,
        DEFAULT_PIXELS_PER_DEGREE,
        0.316943451,
        &[
            (0, 0.101741962),
            (33, 0.217824295),
            (500, 0.402462929),
            (1023, 0.366100818),
        ],
    );
    check(
        &t,
        &r,
        30.0,
        0.320088918,
        &[
            (0, 0.023446735),
            (33, 0.181491107),
            (500, 0.525399804),
            (1023, 0.373484761),
        ],
    );
}

#[test]
fn values_are_in_the_unit_interval_and_sizes_must_match() {
    assert!(flip_map(&texture(true), &Image::new(31, 32), 67.0).is_err());
    let map = flip_map(&texture(true), &texture(false), 10.0).unwrap();
    assert!(map.iter().all(|v| (0.0..=1.0).contains(v)));
}
