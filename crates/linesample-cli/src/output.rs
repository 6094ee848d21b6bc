//! Image output through [`linesample_io`] (PNG 8-bit sRGB, OpenEXR linear f32, written
//! atomically), with its typed errors turned into the CLI's one-line messages.

use linesample::Image;
use std::path::Path;

pub use linesample_io::Format;

/// The format for `path`'s extension.
pub fn format_of(path: &Path) -> Result<Format, String> {
    Format::from_path(path).map_err(|e| e.to_string())
}

/// Fails early, before rendering, if the output's directory does not exist.
pub fn check_writable(path: &Path) -> Result<(), String> {
    linesample_io::check_writable(path).map_err(|e| e.to_string())
}

/// Writes `image` to `path` atomically.
pub fn write_image(image: &Image, path: &Path, format: Format) -> Result<(), String> {
    linesample_io::write_image(image, path, format).map_err(|e| e.to_string())
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), String> {
    linesample_io::write_bytes(path, bytes).map_err(|e| e.to_string())
}

/// Writes `path` atomically through `write`, which fills a temporary file beside it.
pub fn write_with(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<(), String> {
    linesample_io::write_with(path, write).map_err(|e| e.to_string())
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
