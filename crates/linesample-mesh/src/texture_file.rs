//! Texture images for the mesh readers: PNG and JPEG bytes decoded with the `image` crate
//! into the core's [`Texture`] (linear RGB texels: 8-bit sRGB decoded, as glTF specifies for
//! base colour textures; alpha is ignored), and the rule for the file names a model gives.
//!
//! Hostile input: the format is taken from the bytes (PNG or JPEG, nothing else); the size
//! is read from the header and checked against [`linesample::texture::check_size`] *before*
//! decoding, and the decoder runs under `image::Limits` for that size, so a small file that
//! claims 100000² pixels is an error, not a 30 GB allocation; a truncated or corrupt image is
//! the decoder's error, named. The textures of one model share a budget of
//! [`MAX_MODEL_TEXELS`] (checked from each header before decoding, [`decode_counted`]), so a
//! small file naming many large, highly compressible images cannot demand unbounded memory
//! either. A file name must stay inside the model's folder ([`relative_path`]).

use linesample::texture::{check_size, srgb_to_linear, Sampler, Texture};
use std::io::Cursor;
use std::path::{Component, Path, PathBuf};

/// The most level-0 texels all the textures of one model (a mesh file, or the meshes of a
/// JSON scene together) may have: four of the largest texture, 2²⁶ (768 MiB of f32 RGB, a
/// gigabyte with the mip chains).
pub const MAX_MODEL_TEXELS: u64 = 4 * linesample::texture::MAX_TEXELS;

/// A decoder's message in plain words: the PNG decoder names a chunk by its `Debug` form
/// (`ChunkType { type: IHDR, critical: true, … }`), which is shown as its name (`IHDR`), and
/// the message is one line (issue 33).
fn plain(message: &str) -> String {
    let mut out = String::new();
    let mut rest = message;
    while let Some(at) = rest.find("ChunkType { type: ") {
        out.push_str(&rest[..at]);
        let after = &rest[at + "ChunkType { type: ".len()..];
        let name_end = after.find([',', ' ', '}']).unwrap_or(after.len());
        out.push_str(&after[..name_end]);
        rest = after.find('}').map_or("", |close| &after[close + 1..]);
    }
    out.push_str(rest);
    out.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Decodes a PNG or JPEG image into a texture with `sampler`; the error says what is wrong
/// (the caller names the image).
pub fn decode(bytes: &[u8], sampler: Sampler) -> Result<Texture, String> {
    decode_counted(bytes, sampler, &mut 0)
}

/// [`decode`] within a model's budget: `used` counts the level-0 texels of the model's
/// textures decoded so far; an image that would take it past [`MAX_MODEL_TEXELS`] is refused
/// from its header, before decoding.
pub fn decode_counted(bytes: &[u8], sampler: Sampler, used: &mut u64) -> Result<Texture, String> {
    let reader = || {
        image::ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| format!("cannot read the image: {}", plain(&e.to_string())))
    };
    let format = match reader()?.format() {
        Some(f @ (image::ImageFormat::Png | image::ImageFormat::Jpeg)) => f,
        Some(f) => return Err(format!("{f:?} images are not supported (PNG or JPEG)")),
        None => return Err("not a PNG or JPEG image".into()),
    };
    if format == image::ImageFormat::Jpeg && !ends_with_jpeg_eoi(bytes) {
        // The decoder fills a truncated JPEG with grey rather than failing.
        return Err("cannot decode the image: a truncated JPEG (no end-of-image marker)".into());
    }
    let (width, height) = reader()?
        .into_dimensions()
        .map_err(|e| format!("cannot read the image header: {}", plain(&e.to_string())))?;
    check_size(width, height).map_err(|e| format!("the image is {width}×{height} pixels: {e}"))?;
    let count = u64::from(width) * u64::from(height);
    if *used + count > MAX_MODEL_TEXELS {
        return Err(format!(
            "the image is {width}×{height} pixels, which takes the model's textures past {MAX_MODEL_TEXELS} texels in all"
        ));
    }
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(width);
    limits.max_image_height = Some(height);
    // The decoded image (at most 16-bit RGBA) and the decoder's own buffers.
    limits.max_alloc = Some(u64::from(width) * u64::from(height) * 8 * 2 + (1 << 20));
    let mut r = reader()?;
    r.limits(limits);
    let image = r
        .decode()
        .map_err(|e| format!("cannot decode the image: {}", plain(&e.to_string())))?;
    let table: Vec<f32> = (0..=255).map(srgb_to_linear).collect();
    let texels = image
        .to_rgb8()
        .pixels()
        .map(|p| p.0.map(|c| table[c as usize]))
        .collect();
    let texture = Texture::new(width, height, texels, sampler).map_err(|e| e.to_string())?;
    *used += count;
    Ok(texture)
}

/// A whole JPEG ends with the end-of-image marker `FF D9` (ITU T.81 §B.2.1), possibly
/// followed by zero padding.
fn ends_with_jpeg_eoi(bytes: &[u8]) -> bool {
    let end = bytes.iter().rposition(|&b| b != 0).map_or(0, |k| k + 1);
    bytes[..end].ends_with(&[0xFF, 0xD9])
}

/// The file a model names with `name` (already percent-decoded), relative to the model's
/// folder: refused when it is absolute, has a scheme or a drive (`http://`, `C:`), or
/// climbs out of the folder with `..`, so a model cannot make the renderer read files
/// beside or above it.
pub fn relative_path(name: &str) -> Result<PathBuf, String> {
    let outside = || format!("'{name}' is not a file inside the model's folder");
    if name.is_empty() || name.contains(':') || name.starts_with('/') || name.starts_with('\\') {
        return Err(outside());
    }
    let path = Path::new(name);
    if path
        .components()
        .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
        || name.split(['/', '\\']).any(|part| part == "..")
    {
        return Err(outside());
    }
    Ok(path.to_path_buf())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_outside_the_folder_are_refused() {
        for bad in [
            "../secret.png",
            "tex/../../secret.png",
            "..\\secret.png",
            "/etc/passwd",
            "C:/x.png",
            "http://example.com/x.png",
            "",
        ] {
            let e = relative_path(bad).unwrap_err();
            assert!(
                e.contains("is not a file inside the model's folder"),
                "{bad}: {e}"
            );
        }
        assert_eq!(
            relative_path("tex/./wood.png").unwrap(),
            Path::new("tex/./wood.png")
        );
    }

    #[test]
    fn other_bytes_are_not_images() {
        assert_eq!(
            decode(b"not an image at all", Sampler::default()).unwrap_err(),
            "not a PNG or JPEG image"
        );
    }
}
