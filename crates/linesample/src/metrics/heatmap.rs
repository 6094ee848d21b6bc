//! Error heat maps: per-pixel errors as a colour image with an explicit scale.
//!
//! The colour map is **viridis** (van der Walt & Smith, matplotlib 1.5, released under CC0),
//! perceptually uniform and ordered from dark purple (0) through teal to yellow (1). We keep
//! 17 of its 256 entries (indices 0, 16, …, 240 and 255, sRGB-encoded as published) and
//! interpolate linearly between them in sRGB. Measured against the full table the ramp is
//! within 0.008 (2/255) per channel except near the yellow end (indices 240–255, where
//! viridis' blue channel dips and rises again), where it is off by up to 0.02 (5/255); its
//! lightness still increases monotonically (tested), which is what an error scale needs. The result is stored in linear
//! light like every [`Image`], so that writing it as an sRGB PNG gives viridis' published
//! colours.
//!
//! A second map, [`Colormap::Heat`], runs black → red → yellow → white, piecewise linear in
//! the sRGB code values. It is the temporal study's ramp for `σ_p` maps
//! ([`crate::temporal::heat_rgb8`]): there most pixels have no temporal error, and a black
//! background with bright flicker reads like the white-on-black scenes it comes from, where
//! viridis' purple floor would not. The two are different ramps by design (viridis at 0 is
//! (68, 1, 84), the heat ramp black; at 1 (253, 231, 37) and white), so both are kept, as
//! variants of one [`Colormap`].
//!
//! **Scale.** [`heatmap`] maps `value / scale`, clamped to [0, 1], to the colour map: 0 is
//! the darkest colour and every value `≥ scale` the brightest. The caller chooses the
//! scale and should print it beside the image (the `compare` command does).

use super::{check_same_size, MetricError};
use crate::film::{srgb_to_linear, Image};

/// Viridis at indices 0, 16, …, 240, 255 of the 256-entry table (sRGB-encoded).
const VIRIDIS: [(f64, [f64; 3]); 17] = [
    (0.0, [0.267004, 0.004874, 0.329415]),
    (16.0, [0.282327, 0.094955, 0.417331]),
    (32.0, [0.278826, 0.175490, 0.483397]),
    (48.0, [0.258965, 0.251537, 0.524736]),
    (64.0, [0.229739, 0.322361, 0.545706]),
    (80.0, [0.199430, 0.387607, 0.554642]),
    (96.0, [0.172719, 0.448791, 0.557885]),
    (112.0, [0.149039, 0.508051, 0.557250]),
    (128.0, [0.127568, 0.566949, 0.550556]),
    (144.0, [0.120638, 0.625828, 0.533488]),
    (160.0, [0.157851, 0.683765, 0.501686]),
    (176.0, [0.246070, 0.738910, 0.452024]),
    (192.0, [0.369214, 0.788888, 0.382914]),
    (208.0, [0.515992, 0.831158, 0.294279]),
    (224.0, [0.678489, 0.863742, 0.189503]),
    (240.0, [0.845561, 0.887322, 0.099702]),
    (255.0, [0.993248, 0.906157, 0.143936]),
];

/// A colour map from [0, 1] to colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Colormap {
    /// Viridis (see the module docs).
    #[default]
    Viridis,
    /// Black (0), red (1/3), yellow (2/3), white (1), linear between them in sRGB code
    /// values, so that the steps look evenly spaced (see the module docs).
    Heat,
}

impl Colormap {
    /// The sRGB-encoded colour (components in [0, 1]) at `t`, clamped to [0, 1]; NaN maps
    /// to the top colour so that it stands out.
    pub fn srgb(self, t: f64) -> [f64; 3] {
        let t = if t.is_nan() { 1.0 } else { t.clamp(0.0, 1.0) };
        match self {
            Colormap::Viridis => viridis(t),
            Colormap::Heat => [0.0, 1.0, 2.0].map(|lo| (3.0 * t - lo).clamp(0.0, 1.0)),
        }
    }

    /// The 8-bit sRGB code values at `t` (each component of [`Colormap::srgb`] times 255,
    /// rounded).
    pub fn srgb8(self, t: f64) -> [u8; 3] {
        self.srgb(t).map(|c| (c * 255.0).round() as u8)
    }

    /// The linear-light colour at `t`, as stored in an [`Image`].
    pub fn linear(self, t: f64) -> [f32; 3] {
        self.srgb(t).map(|v| srgb_to_linear(v) as f32)
    }
}

/// Viridis at `t` in [0, 1], sRGB-encoded: linear between the kept entries of [`VIRIDIS`].
fn viridis(t: f64) -> [f64; 3] {
    let x = t * 255.0;
    let k = VIRIDIS
        .windows(2)
        .position(|w| x <= w[1].0)
        .unwrap_or(VIRIDIS.len() - 2);
    let ((x0, c0), (x1, c1)) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let s = (x - x0) / (x1 - x0);
    [0, 1, 2].map(|c| c0[c] + s * (c1[c] - c0[c]))
}

/// A heat map of `values` (row-major, `width × height`): each value divided by `scale`,
/// clamped to [0, 1], through `map`. `scale` must be positive and finite.
pub fn heatmap(
    values: &[f64],
    width: u32,
    height: u32,
    scale: f64,
    map: Colormap,
) -> Result<Image, String> {
    if values.len() != width as usize * height as usize {
        return Err(format!(
            "heat map: {} values for a {width}×{height} image",
            values.len()
        ));
    }
    if !(scale.is_finite() && scale > 0.0) {
        return Err(format!(
            "heat map scale must be positive and finite, got {scale}"
        ));
    }
    let mut img = Image::new(width, height);
    for (px, v) in img.pixels.iter_mut().zip(values) {
        *px = map.linear(v / scale);
    }
    Ok(img)
}

/// The per-pixel absolute error, the largest over the three channels, of `test` against
/// `reference` (row-major), ready for [`heatmap`].
pub fn abs_error_map(test: &Image, reference: &Image) -> Result<Vec<f64>, MetricError> {
    check_same_size(test, reference)?;
    Ok(test
        .pixels
        .iter()
        .zip(&reference.pixels)
        .map(|(a, b)| {
            (0..3)
                .map(|c| (a[c] as f64 - b[c] as f64).abs())
                .fold(0.0, f64::max)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::film::linear_to_srgb8;
    use crate::metrics::tests::grey;

    #[test]
    fn endpoints_and_stops_are_viridis() {
        let m = Colormap::Viridis;
        assert_eq!(m.srgb(0.0), VIRIDIS[0].1);
        assert_eq!(m.srgb(1.0), VIRIDIS[16].1);
        assert_eq!(m.srgb(-3.0), VIRIDIS[0].1);
        assert_eq!(m.srgb(7.0), VIRIDIS[16].1);
        assert_eq!(m.srgb(f64::NAN), VIRIDIS[16].1);
        let mid = m.srgb(128.0 / 255.0);
        for (m, v) in mid.iter().zip(VIRIDIS[8].1) {
            assert!((m - v).abs() < 1e-12);
        }
        // Written as sRGB, the top colour is viridis' (253, 231, 37).
        let top = m.linear(1.0).map(linear_to_srgb8);
        assert_eq!(top, [253, 231, 37]);
    }

    #[test]
    fn heat_runs_black_red_yellow_white() {
        let m = Colormap::Heat;
        assert_eq!(m.srgb8(0.0), [0, 0, 0]);
        assert_eq!(m.srgb8(1.0 / 3.0), [255, 0, 0]);
        assert_eq!(m.srgb8(2.0 / 3.0), [255, 255, 0]);
        assert_eq!(m.srgb8(1.0), [255, 255, 255]);
        assert_eq!(m.srgb8(0.5), [255, 128, 0]);
        assert_eq!(m.srgb8(-1.0), [0, 0, 0]);
        assert_eq!(Colormap::Viridis.srgb8(0.0), [68, 1, 84]);
    }

    #[test]
    fn perceptually_ordered_lightness_increases() {
        // Viridis is monotone in lightness: the luminance of the map increases along t.
        let lum = |t: f64| crate::metrics::ssim::luminance(Colormap::Viridis.linear(t));
        for k in 0..100 {
            assert!(
                lum((k + 1) as f64 / 100.0) > lum(k as f64 / 100.0),
                "at {k}"
            );
        }
    }

    #[test]
    fn heatmap_scale_is_explicit() {
        // Values exactly representable in f32, so that value/scale is exact.
        let a = grey(&[&[0.0, 0.125, 0.25, 0.5]]);
        let b = grey(&[&[0.0, 0.0, 0.0, 0.0]]);
        let e = abs_error_map(&a, &b).unwrap();
        assert_eq!(e[3], 0.5);
        let img = heatmap(&e, 4, 1, 0.25, Colormap::Viridis).unwrap();
        assert_eq!(img.get(0, 0), Colormap::Viridis.linear(0.0));
        assert_eq!(img.get(2, 0), Colormap::Viridis.linear(1.0));
        assert_eq!(img.get(3, 0), Colormap::Viridis.linear(1.0)); // above scale: clamped
        assert_eq!(img.get(1, 0), Colormap::Viridis.linear(0.5));
        assert!(heatmap(&e, 4, 1, 0.0, Colormap::Viridis).is_err());
        assert!(heatmap(&e, 3, 1, 1.0, Colormap::Viridis).is_err());
    }
}
