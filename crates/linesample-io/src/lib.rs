//! Image files of linesample: PNG (8-bit, sRGB-encoded) and OpenEXR (linear f32 RGB), the
//! two formats every front end writes, the same bytes from each.
//!
//! Rendering is in linear light ([`linesample::Image`]); sRGB is applied only when writing
//! 8-bit PNG ([`linesample::Image::to_srgb8`]). Every file is written to a temporary file
//! beside the target (named `.linesample-*`) and renamed into place, so a failed write never
//! leaves a broken or half-written image, and an existing file is replaced only by a whole
//! one. The temporary files being written are registered, so that a front end interrupted
//! by a signal can remove them before it exits ([`remove_temporary_files`]).

use linesample::Image;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporary files being written now, by any thread.
static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes every temporary file being written now, and keeps new ones from being renamed
/// into place: for a signal handler (SIGINT, SIGTERM) that exits next; after it, every write
/// waits for that exit. The outputs that
/// existed stay as they were: a temporary file replaces its target only by a rename, which
/// is either done or not.
pub fn remove_temporary_files() {
    let mut files = IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
    for p in files.drain(..) {
        let _ = std::fs::remove_file(p);
    }
    // The lock is kept (leaked) so that no write can register or rename after this.
    std::mem::forget(files);
}

/// A temporary file beside `path`, registered in [`IN_FLIGHT`] while it exists.
struct Temporary {
    file: Option<tempfile::NamedTempFile>,
}

impl Temporary {
    fn new(path: &Path, suffix: &str) -> Result<Temporary, OutputError> {
        let mut files = IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
        let file = tempfile::Builder::new()
            .prefix(".linesample-")
            .suffix(suffix)
            .tempfile_in(parent_dir(path))
            .map_err(|e| write_error(path, &e))?;
        files.push(file.path().to_path_buf());
        Ok(Temporary { file: Some(file) })
    }

    fn file(&mut self) -> &mut tempfile::NamedTempFile {
        self.file.as_mut().expect("present until persisted")
    }

    /// Gives the file ordinary permissions and renames it over `path`.
    fn persist(mut self, path: &Path) -> Result<(), OutputError> {
        let tmp = self.file.take().expect("present until persisted");
        let mut files = IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
        files.retain(|p| p != tmp.path());
        // tempfile creates 0600 files; an image is an ordinary document.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(tmp.path(), std::fs::Permissions::from_mode(0o644))
                .map_err(|e| write_error(path, &e))?;
        }
        tmp.persist(path).map_err(|e| write_error(path, &e.error))?;
        Ok(())
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if let Some(tmp) = self.file.take() {
            let mut files = IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner());
            files.retain(|p| p != tmp.path());
            drop(tmp); // removes the file
        }
    }
}

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The extension names no format this crate writes.
    #[error("{}: unsupported output format (use a .png or .exr extension)", path.display())]
    UnsupportedFormat {
        /// The output path.
        path: PathBuf,
    },
    /// The output's folder does not exist.
    #[error("{}: directory {} does not exist", path.display(), dir.display())]
    NoDirectory {
        /// The output path.
        path: PathBuf,
        /// Its folder.
        dir: PathBuf,
    },
    /// The output path is a folder.
    #[error("{}: is a directory", path.display())]
    IsDirectory {
        /// The output path.
        path: PathBuf,
    },
    /// The output exists and is read-only: it is not replaced.
    #[error("{}: is read-only (make it writable, or remove it, to replace it)", path.display())]
    ReadOnly {
        /// The output path.
        path: PathBuf,
    },
    /// Creating, encoding, writing or renaming failed.
    #[error("cannot write {}: {message}", path.display())]
    Write {
        /// The output path.
        path: PathBuf,
        /// What the system or the encoder reported.
        message: String,
    },
}

/// An output format, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// 8-bit sRGB PNG.
    Png,
    /// 32-bit float linear OpenEXR.
    Exr,
}

impl Format {
    /// The format for `path`'s extension (case-insensitive `.png` or `.exr`).
    pub fn from_path(path: &Path) -> Result<Format, OutputError> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("png") => Ok(Format::Png),
            Some("exr") => Ok(Format::Exr),
            _ => Err(OutputError::UnsupportedFormat {
                path: path.to_path_buf(),
            }),
        }
    }

    /// The file extension, with its dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => ".png",
            Format::Exr => ".exr",
        }
    }
}

fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

fn write_error(path: &Path, e: &dyn std::fmt::Display) -> OutputError {
    OutputError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Where a write to `path` goes: `path` itself, or the file a symbolic link at `path` points
/// to (followed to the end), so that writing through a link replaces its target, not the
/// link.
fn destination(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::read_link(&p) {
                Ok(target) => p = parent_dir(&p).join(target),
                Err(_) => break,
            },
            _ => break,
        }
    }
    p
}

/// Refuses to replace an existing read-only file.
fn check_not_read_only(path: &Path) -> Result<(), OutputError> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() && m.permissions().readonly() => Err(OutputError::ReadOnly {
            path: path.to_path_buf(),
        }),
        _ => Ok(()),
    }
}

/// Fails early, before any rendering, if the output's directory does not exist, the output
/// is a directory, or it is a read-only file (a symbolic link is judged by its target).
pub fn check_writable(path: &Path) -> Result<(), OutputError> {
    let target = destination(path);
    check_not_read_only(&target)?;
    let path = target.as_path();
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(OutputError::NoDirectory {
            path: path.to_path_buf(),
            dir: dir.to_path_buf(),
        });
    }
    if path.is_dir() {
        return Err(OutputError::IsDirectory {
            path: path.to_path_buf(),
        });
    }
    Ok(())
}

/// Writes `image` to `path` in `format`, atomically. A symbolic link at `path` is written
/// through (its target is replaced); a read-only file is refused.
pub fn write_image(image: &Image, path: &Path, format: Format) -> Result<(), OutputError> {
    let path = &destination(path);
    check_not_read_only(path)?;
    let mut tmp = Temporary::new(path, format.extension())?;
    let file = tmp.file();
    match format {
        Format::Png => write_png(image, file.as_file()).map_err(|e| write_error(path, &e))?,
        Format::Exr => write_exr(image, file.path()).map_err(|e| write_error(path, &e))?,
    }
    tmp.persist(path)
}

/// The bytes of the PNG that [`write_image`] writes for `image` (for front ends that hand
/// images over in memory).
pub fn png_bytes(image: &Image) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    encode_png(image, &mut out)?;
    Ok(out)
}

/// Writes `bytes` to `path` atomically (through a symbolic link; a read-only file refused).
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_with(path, |f| std::io::Write::write_all(f, bytes))
}

/// Writes `path` atomically through `write`, which fills a temporary file beside it.
pub fn write_with(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<(), OutputError> {
    let path = &destination(path);
    check_not_read_only(path)?;
    let mut tmp = Temporary::new(path, "")?;
    write(tmp.file().as_file_mut()).map_err(|e| write_error(path, &e))?;
    tmp.persist(path)
}

fn write_png(image: &Image, file: &std::fs::File) -> Result<(), png::EncodingError> {
    encode_png(image, BufWriter::new(file))
}

/// PNG, 8-bit RGB, sRGB-encoded and tagged so (rendering intent perceptual).
fn encode_png(image: &Image, out: impl std::io::Write) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(out, image.width, image.height);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn image() -> Image {
        let mut img = Image::new(3, 2);
        img.pixels = vec![
            [0.0, 0.5, 1.0],
            [0.25, 0.75, 0.125],
            [1.0, 1.0, 1.0],
            [0.0, 0.0, 0.0],
            [0.9, 0.1, 0.2],
            [0.3, 0.3, 0.3],
        ];
        img
    }

    #[test]
    fn formats_by_extension_and_refusals_name_the_path() {
        assert_eq!(
            Format::from_path(Path::new("a/b.PNG")).unwrap(),
            Format::Png
        );
        assert_eq!(Format::from_path(Path::new("b.exr")).unwrap(), Format::Exr);
        let e = Format::from_path(Path::new("out.jpg")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "out.jpg: unsupported output format (use a .png or .exr extension)"
        );
        let e = check_writable(Path::new("/nonexistent-dir/x.png")).unwrap_err();
        assert!(matches!(e, OutputError::NoDirectory { .. }), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let e = check_writable(dir.path()).unwrap_err();
        assert!(matches!(e, OutputError::IsDirectory { .. }), "{e}");
    }

    #[test]
    fn the_file_is_the_bytes_and_exr_keeps_the_floats() {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("x.png");
        write_image(&image(), &png, Format::Png).unwrap();
        assert_eq!(std::fs::read(&png).unwrap(), png_bytes(&image()).unwrap());
        let exr = dir.path().join("x.exr");
        write_image(&image(), &exr, Format::Exr).unwrap();
        let back = exr::prelude::read_first_rgba_layer_from_file(
            &exr,
            |size, _| vec![[0f32; 3]; size.area()],
            |px: &mut Vec<[f32; 3]>, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                px[pos.y() * 3 + pos.x()] = [r, g, b];
            },
        )
        .unwrap();
        assert_eq!(back.layer_data.channel_data.pixels, image().pixels);
        // Nothing but the two images is left in the folder (no temporary files).
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 2, "{names:?}");
    }

    /// Regressions: a read-only output was replaced silently, and a symbolic link was
    /// replaced by a file.
    #[cfg(unix)]
    #[test]
    fn read_only_outputs_are_refused_and_links_are_written_through() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let locked = dir.path().join("locked.png");
        std::fs::write(&locked, b"keep").unwrap();
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o444)).unwrap();
        let e = write_image(&image(), &locked, Format::Png).unwrap_err();
        assert!(matches!(e, OutputError::ReadOnly { .. }), "{e}");
        assert!(
            e.to_string().ends_with(
                "locked.png: is read-only (make it writable, or remove it, to replace it)"
            ),
            "{e}"
        );
        assert!(matches!(
            check_writable(&locked),
            Err(OutputError::ReadOnly { .. })
        ));
        assert_eq!(std::fs::read(&locked).unwrap(), b"keep");
        let target = dir.path().join("real.png");
        std::fs::write(&target, b"old").unwrap();
        let link = dir.path().join("link.png");
        std::os::unix::fs::symlink("real.png", &link).unwrap();
        write_image(&image(), &link, Format::Png).unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(
            std::fs::read(&target).unwrap(),
            png_bytes(&image()).unwrap()
        );
    }
}
