//! The film: a linear-light RGB image, and its sRGB encoding for 8-bit output.

use glam::DVec3;

/// A linear RGB image, row-major, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width × height` pixels.
    pub pixels: Vec<[f32; 3]>,
}

impl Image {
    /// A black image.
    pub fn new(width: u32, height: u32) -> Self {
        Image {
            width,
            height,
            pixels: vec![[0.0; 3]; width as usize * height as usize],
        }
    }

    /// Pixel `(i, j)` (column, row).
    #[inline]
    pub fn get(&self, i: u32, j: u32) -> [f32; 3] {
        self.pixels[j as usize * self.width as usize + i as usize]
    }

    /// Sets pixel `(i, j)`.
    #[inline]
    pub fn set(&mut self, i: u32, j: u32, c: [f32; 3]) {
        let w = self.width as usize;
        self.pixels[j as usize * w + i as usize] = c;
    }

    /// Largest absolute channel difference from another image of the same size.
    pub fn max_abs_diff(&self, other: &Image) -> f32 {
        assert_eq!((self.width, self.height), (other.width, other.height));
        self.pixels
            .iter()
            .zip(&other.pixels)
            .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs()))
            .fold(0.0, f32::max)
    }

    /// 8-bit sRGB bytes, RGB interleaved.
    pub fn to_srgb8(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|p| p.map(linear_to_srgb8))
            .collect()
    }
}

/// Converts a linear colour to the `f32` triple stored in an image.
#[inline]
pub fn to_pixel(c: DVec3) -> [f32; 3] {
    [c.x as f32, c.y as f32, c.z as f32]
}

/// The sRGB transfer function (IEC 61966-2-1), clamped to [0, 1], rounded to 8 bits.
pub fn linear_to_srgb8(v: f32) -> u8 {
    let v = v.clamp(0.0, 1.0) as f64;
    let s = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5).floor() as u8
}

/// The inverse of [`linear_to_srgb8`]'s curve (before quantization).
pub fn srgb8_to_linear(b: u8) -> f32 {
    srgb_to_linear(b as f64 / 255.0) as f32
}

/// The sRGB decoding curve (IEC 61966-2-1) on a continuous code value in [0, 1].
pub fn srgb_to_linear(s: f64) -> f64 {
    if s <= 0.040_45 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_endpoints_and_round_trip() {
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        assert_eq!(linear_to_srgb8(2.0), 255);
        assert_eq!(linear_to_srgb8(0.5), 188); // the well-known mid-grey code
        for b in 0..=255u8 {
            assert_eq!(linear_to_srgb8(srgb8_to_linear(b)), b);
        }
    }
}
