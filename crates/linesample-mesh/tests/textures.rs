//! Texture images from files written by the tests' own writers (a hand-made PNG; a JPEG from
//! the `image` crate's encoder, which the reader does not use), and hostile ones.

mod common;

use common::*;
use linesample::texture::{Sampler, TexelFilter, Wrap};
use linesample_mesh::texture_file::decode;

/// Nearest sampling, clamped, so a texel reads back as itself.
const EXACT: Sampler = Sampler {
    wrap_u: Wrap::ClampToEdge,
    wrap_v: Wrap::ClampToEdge,
    mag: TexelFilter::Nearest,
};

/// The first row is the top (v = 0), u runs right, and 8-bit sRGB is decoded to linear
/// (128 ↦ 0.2159, IEC 61966-2-1).
#[test]
fn a_png_decodes_to_linear_texels_top_row_first() {
    let px = [[0, 128, 255], [255, 0, 0], [10, 10, 10], [0, 0, 0]];
    let t = decode(&png_rgb(2, 2, &px, None), EXACT).unwrap();
    assert_eq!(t.size(), (2, 2));
    let top_left = t.sample(0.25, 0.25);
    assert_eq!(top_left.x, 0.0);
    assert!((top_left.y - 0.215_860_5).abs() < 1e-6, "{top_left}");
    assert_eq!(top_left.z, 1.0);
    assert_eq!(t.sample(0.75, 0.25).to_array(), [1.0, 0.0, 0.0]);
    assert!((t.sample(0.25, 0.75).x - 10.0 / 255.0 / 12.92).abs() < 1e-7);
}

#[test]
fn a_jpeg_decodes() {
    let mut bytes = Vec::new();
    let img = image::RgbImage::from_fn(16, 8, |_, _| image::Rgb([200, 200, 200]));
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, 95)
        .encode_image(&img)
        .unwrap();
    let t = decode(&bytes, EXACT).unwrap();
    assert_eq!(t.size(), (16, 8));
    // A flat JPEG decodes to within a step of its value.
    let want = linesample::texture::srgb_to_linear(200) as f64;
    assert!((t.sample(0.5, 0.5).x - want).abs() < 0.01);
}

/// A 100000² claim in a few dozen bytes is refused from the header, before decoding (the
/// decoded image would need 30 GB).
#[test]
fn a_png_claiming_100000_squared_pixels_is_refused_before_decoding() {
    let bytes = png_rgb(1, 1, &[[0; 3]], Some((100_000, 100_000)));
    assert!(bytes.len() < 100);
    let e = decode(&bytes, EXACT).unwrap_err();
    assert!(
        e.starts_with(
            "the image is 100000×100000 pixels: a 100000×100000 texture exceeds the limits"
        ),
        "{e}"
    );
}

#[test]
fn truncated_images_are_errors_that_say_so() {
    let mut jpeg = Vec::new();
    let img = image::RgbImage::from_fn(64, 64, |i, j| image::Rgb([i as u8 * 4, j as u8 * 4, 0]));
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut jpeg, 90)
        .encode_image(&img)
        .unwrap();
    jpeg.truncate(jpeg.len() / 2);
    let e = decode(&jpeg, EXACT).map(|_| ()).unwrap_err();
    assert!(e.starts_with("cannot decode the image"), "{e}");
    let mut png = png_rgb(8, 8, &[[7; 3]; 64], None);
    png.truncate(png.len() - 30);
    let e = decode(&png, EXACT).map(|_| ()).unwrap_err();
    assert!(e.starts_with("cannot decode the image"), "{e}");
}

/// A PNG with a bad checksum is one plain line naming the chunk, not the decoder's `Debug`
/// dump of it (`ChunkType { type: IHDR, critical: true, … }`, issue 33).
#[test]
fn a_bad_png_checksum_is_one_plain_line() {
    let mut png = png_rgb(2, 2, &[[9; 3]; 4], None);
    png[29] ^= 0xff; // the IHDR chunk's CRC
    let e = decode(&png, EXACT).map(|_| ()).unwrap_err();
    assert!(e.contains("CRC") && e.contains("IHDR chunk"), "{e}");
    assert!(!e.contains('{') && !e.contains('\n'), "{e}");
}

/// A model's textures share one budget, checked from each header before decoding: with
/// the budget all but used, a 1×1 image fits exactly and a 2×1 one is refused.
#[test]
fn a_models_textures_share_a_texel_budget() {
    use linesample_mesh::texture_file::{decode_counted, MAX_MODEL_TEXELS};
    let mut used = MAX_MODEL_TEXELS - 1;
    let e = decode_counted(&png_rgb(2, 1, &[[0; 3]; 2], None), EXACT, &mut used).unwrap_err();
    assert_eq!(
        e,
        format!("the image is 2×1 pixels, which takes the model's textures past {MAX_MODEL_TEXELS} texels in all")
    );
    assert_eq!(used, MAX_MODEL_TEXELS - 1, "a refused image counts nothing");
    decode_counted(&png_rgb(1, 1, &[[0; 3]], None), EXACT, &mut used).unwrap();
    assert_eq!(used, MAX_MODEL_TEXELS);
}
