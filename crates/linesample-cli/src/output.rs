//! Image output: PNG (8-bit, sRGB-encoded) and OpenEXR (linear f32 RGB), written to a
//! temporary file beside the target and renamed into place, so a failed or interrupted write
//! never leaves a broken image.

use linesample::Image;
use std::io::BufWriter;
use std::path::Path;

/// An output format, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// 8-bit sRGB PNG.
    Png,
    /// 32-bit float linear OpenEXR.
    Exr,
}

impl Format {
    /// The format for `path`'s extension.
    pub fn from_path(path: &Path) -> Result<Format, String> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("exr") => Ok(Format::Exr),
            _ => Err(format!(
                "{}: unsupported output format (use a .png or .exr extension)",
                path.display()
            )),
        }
    }
}

fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Fails early, before rendering, if the output's directory does not exist.
pub fn check_writable(path: &Path) -> Result<(), String> {
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(format!(
            "{}: directory {} does not exist",
            path.display(),
            dir.display()
        ));
    }
    if path.is_dir() {
        return Err(format!("{}: is a directory", path.display()));
    }
    Ok(())
}

/// Writes `image` to `path` atomically.
pub fn write_image(image: &Image, path: &Path, format: Format) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let tmp = tempfile::Builder::new()
        .prefix(".linesample-")
        .suffix(match format {
            Format::Png => ".png",
            Format::Exr => ".exr",
        })
        .tempfile_in(parent_dir(path))
        .map_err(|e| err(&e))?;
    match format {
        Format::Png => write_png(image, tmp.as_file()).map_err(|e| err(&e))?,
        Format::Exr => write_exr(image, tmp.path()).map_err(|e| err(&e))?,
    }
    finish(tmp, path)
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), String> {
    write_with(path, |f| std::io::Write::write_all(f, bytes))
}

/// Writes `path` atomically through `write`, which fills a temporary file beside it.
pub fn write_with(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let mut tmp = tempfile::Builder::new()
        .prefix(".linesample-")
        .tempfile_in(parent_dir(path))
        .map_err(|e| err(&e))?;
    write(tmp.as_file_mut()).map_err(|e| err(&e))?;
    finish(tmp, path)
}

/// Gives the temporary file ordinary permissions and renames it over `path`.
fn finish(tmp: tempfile::NamedTempFile, path: &Path) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    // tempfile creates 0600 files; an image is an ordinary document.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644))
            .map_err(|e| err(&e))?;
    }
    tmp.persist(path).map_err(|e| err(&e.error))?;
    Ok(())
}

fn write_png(image: &Image, file: &std::fs::File) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(BufWriter::new(file), image.width, image.height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut w = enc.write_header()?;
    w.write_image_data(&image.to_srgb8())?;
    w.finish()
}

fn write_exr(image: &Image, path: &Path) -> Result<(), exr::error::Error> {
    let w = image.width as usize;
    exr::prelude::write_rgb_file(path, w, image.height as usize, |x, y| {
        let p = image.pixels[y * w + x];
        (p[0], p[1], p[2])
    })
}

/// A label usable in a file name (`point:16` → `point-16`).
pub fn file_label(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '-'
            }
        })
        .collect()
}
