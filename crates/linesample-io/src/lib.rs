//! Image files of linesample: PNG (8-bit, sRGB-encoded) and OpenEXR (linear f32 RGB), the
//! two formats every front end writes, the same bytes from each.
//!
//! Rendering is in linear light ([`linesample::Image`]); sRGB is applied only when writing
//! 8-bit PNG ([`linesample::Image::to_srgb8`]). Every file is written to a temporary file
//! beside the target (named `.linesample-*`) and renamed into place, so a failed write never
//! leaves a broken or half-written image, and an existing file is replaced only by a whole
//! one. The temporary files being written are registered, so that a front end interrupted
//! by a signal can remove them before it exits ([`remove_temporary_files`]).
//!
//! **Images larger than memory.** [`write_streamed`] writes an image whose rows arrive in
//! order, band by band (from `linesample::render::render_bands`), holding one band at a
//! time: PNG through the `png` crate's stream writer (the rows are sRGB-encoded as they come,
//! with [`linesample::film::linear_to_srgb8`], the curve of [`linesample::Image::to_srgb8`]),
//! OpenEXR as one RLE-compressed scan-line block per row, in increasing order (the `exr`
//! crate's chunk writer). The same temporary file and rename as [`write_image`]: an image
//! whose rows stop coming (an error, an interrupt) leaves nothing behind. The files decode to
//! the same values as [`write_image`]'s (PNG bytes, EXR floats); their bytes differ (the
//! in-memory EXR is written in 64-pixel tiles, the PNG's compressed stream is cut otherwise).

use linesample::film::linear_to_srgb8;
use linesample::Image;
use std::io::{BufWriter, Write};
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
    /// A file is where the output's path needs a folder (`-o notes.txt/x.png`).
    #[error("{}: {} is a file, not a directory", path.display(), file.display())]
    FileInTheWay {
        /// The output path.
        path: PathBuf,
        /// The file that stands where a folder of the path should be.
        file: PathBuf,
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

/// Fails early, before any rendering, if the output's directory does not exist (or a file
/// stands where one of its folders should be), the output is a directory, or it is a
/// read-only file (a symbolic link is judged by its target).
pub fn check_writable(path: &Path) -> Result<(), OutputError> {
    let target = destination(path);
    check_not_read_only(&target)?;
    let path = target.as_path();
    let dir = parent_dir(path);
    if let Some(file) = dir.ancestors().find(|a| a.is_file()) {
        return Err(OutputError::FileInTheWay {
            path: path.to_path_buf(),
            file: file.to_path_buf(),
        });
    }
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

/// Where a [`RowSink`] sends whole rows: the format's encoder, which reports its errors as text.
type RowWriter<'a> = &'a mut dyn FnMut(&[[f32; 3]]) -> Result<(), String>;

/// Receives the rows of an image written by [`write_streamed`], top to bottom.
pub struct RowSink<'a> {
    path: &'a Path,
    width: usize,
    height: u32,
    rows: u32,
    write: RowWriter<'a>,
}

impl RowSink<'_> {
    /// Writes the next rows of the image: `pixels` is whole rows (a multiple of the width),
    /// row-major, linear RGB. Refused: a partial row, and rows past the image's height.
    pub fn write_rows(&mut self, pixels: &[[f32; 3]]) -> Result<(), OutputError> {
        let w = self.width;
        if w == 0 || pixels.len() % w != 0 {
            let message = format!("{} pixels are not whole rows of {w}", pixels.len());
            return Err(write_error(self.path, &message));
        }
        let n = (pixels.len() / w) as u64;
        if self.rows as u64 + n > self.height as u64 {
            let message = format!(
                "{n} more rows after {} would pass the image's {} rows",
                self.rows, self.height
            );
            return Err(write_error(self.path, &message));
        }
        (self.write)(pixels).map_err(|m| write_error(self.path, &m))?;
        self.rows += n as u32;
        Ok(())
    }

    /// The rows written so far.
    pub fn rows_written(&self) -> u32 {
        self.rows
    }

    /// Refuses an image whose rows stopped before its last.
    fn check_complete(&self) -> Result<(), OutputError> {
        if self.rows == self.height {
            return Ok(());
        }
        let message = format!("only {} of {} rows were written", self.rows, self.height);
        Err(write_error(self.path, &message))
    }
}

/// Why a streamed write ([`write_streamed`]) failed.
#[derive(Debug, thiserror::Error)]
pub enum StreamError<E> {
    /// The file could not be created, encoded, written or renamed.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The producer of the rows failed (with its own error, which may be an
    /// [`OutputError`] that [`RowSink::write_rows`] returned to it).
    #[error(transparent)]
    Source(E),
}

/// Writes a `width × height` image to `path` in `format`, atomically, from rows that
/// `produce` hands to the [`RowSink`] in order, so that only the rows being handed over are
/// in memory (see the crate docs). The file is renamed into place only if `produce` succeeds
/// and every row was written; otherwise the temporary file is removed and the target is as
/// it was. A symbolic link at `path` is written through; a read-only file is refused.
pub fn write_streamed<E>(
    path: &Path,
    format: Format,
    (width, height): (u32, u32),
    produce: impl FnOnce(&mut RowSink<'_>) -> Result<(), E>,
) -> Result<(), StreamError<E>> {
    let path = &destination(path);
    check_not_read_only(path)?;
    let mut tmp = Temporary::new(path, format.extension())?;
    let file = tmp.file().as_file();
    match format {
        Format::Png => stream_png(file, path, (width, height), produce)?,
        Format::Exr => stream_exr(file, path, (width, height), produce)?,
    }
    Ok(tmp.persist(path)?)
}

/// [`write_streamed`]'s PNG: the header of [`encode_png`], then the rows through the
/// encoder's stream writer (which filters and compresses them as they come).
fn stream_png<E>(
    file: &std::fs::File,
    path: &Path,
    (width, height): (u32, u32),
    produce: impl FnOnce(&mut RowSink<'_>) -> Result<(), E>,
) -> Result<(), StreamError<E>> {
    let fail = |e: png::EncodingError| StreamError::Output(write_error(path, &e));
    let mut writer = png_encoder(BufWriter::new(file), width, height)
        .write_header()
        .map_err(fail)?;
    let mut stream = writer.stream_writer_with_size(1 << 18).map_err(fail)?;
    let mut bytes = Vec::new();
    let mut write = |px: &[[f32; 3]]| -> Result<(), String> {
        bytes.clear();
        bytes.extend(px.iter().flat_map(|p| p.map(linear_to_srgb8)));
        stream.write_all(&bytes).map_err(|e| e.to_string())
    };
    let mut sink = RowSink {
        path,
        width: width as usize,
        height,
        rows: 0,
        write: &mut write,
    };
    produce(&mut sink).map_err(StreamError::Source)?;
    sink.check_complete()?;
    stream.finish().map_err(fail)?;
    writer.finish().map_err(fail)
}

/// [`write_streamed`]'s EXR: linear `f32` B, G, R (the channels in the alphabetical order
/// the format requires), RLE-compressed scan-line blocks of one row, in increasing order.
fn stream_exr<E>(
    file: &std::fs::File,
    path: &Path,
    (width, height): (u32, u32),
    produce: impl FnOnce(&mut RowSink<'_>) -> Result<(), E>,
) -> Result<(), StreamError<E>> {
    use exr::block::writer::ChunksWriter;
    use exr::block::{BlockIndex, UncompressedBlock};
    use exr::math::Vec2;
    use exr::meta::attribute::{ChannelDescription, LineOrder, SampleType};
    use exr::meta::header::{Header, LayerAttributes};
    use exr::meta::BlockDescription;
    let w = width as usize;
    let channels = ["B", "G", "R"].map(|c| ChannelDescription::named(c, SampleType::F32));
    let channels = exr::prelude::SmallVec::from_vec(channels.to_vec());
    let header = Header::new("rgb".into(), (w, height as usize), channels)
        .with_attributes(LayerAttributes::default())
        .with_encoding(
            exr::compression::Compression::RLE,
            BlockDescription::ScanLines,
            LineOrder::Increasing,
        );
    let mut produced = None;
    let mut out = BufWriter::new(file);
    let written = exr::block::write(
        &mut out,
        exr::prelude::SmallVec::from_vec(vec![header]),
        true,
        |meta, chunks| {
            let mut y = 0usize;
            let mut write = |px: &[[f32; 3]]| -> Result<(), String> {
                for row in px.chunks(w) {
                    // One row: all its B samples, then G, then R, native-endian (the crate
                    // converts to little-endian when it compresses).
                    let mut data = Vec::with_capacity(w * 12);
                    for c in [2, 1, 0] {
                        data.extend(row.iter().flat_map(|p| p[c].to_ne_bytes()));
                    }
                    let block = UncompressedBlock {
                        index: BlockIndex {
                            layer: 0,
                            pixel_position: Vec2(0, y),
                            pixel_size: Vec2(w, 1),
                            level: Vec2(0, 0),
                        },
                        data,
                    };
                    let chunk = block
                        .compress_to_chunk(&meta.headers)
                        .map_err(|e| e.to_string())?;
                    chunks.write_chunk(y, chunk).map_err(|e| e.to_string())?;
                    y += 1;
                }
                Ok(())
            };
            let mut sink = RowSink {
                path,
                width: w,
                height,
                rows: 0,
                write: &mut write,
            };
            let result = produce(&mut sink).map_err(StreamError::Source);
            let result = result.and_then(|()| Ok(sink.check_complete()?));
            result.map_err(|e| {
                produced = Some(e);
                exr::error::Error::Aborted
            })
        },
    );
    if let Some(e) = produced {
        return Err(e);
    }
    written.map_err(|e| write_error(path, &e))?;
    out.flush().map_err(|e| write_error(path, &e))?;
    Ok(())
}

fn write_png(image: &Image, file: &std::fs::File) -> Result<(), png::EncodingError> {
    encode_png(image, BufWriter::new(file))
}

/// PNG, 8-bit RGB, sRGB-encoded and tagged so (rendering intent perceptual).
fn encode_png(image: &Image, out: impl std::io::Write) -> Result<(), png::EncodingError> {
    let mut w = png_encoder(out, image.width, image.height).write_header()?;
    w.write_image_data(&image.to_srgb8())?;
    w.finish()
}

/// The PNG encoder of every PNG written here: 8-bit RGB, tagged sRGB (perceptual).
fn png_encoder<W: std::io::Write>(out: W, width: u32, height: u32) -> png::Encoder<'static, W> {
    let mut enc = png::Encoder::new(out, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    enc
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
        // Issue 33: a file in the way was "directory … does not exist".
        let notes = dir.path().join("notes.json");
        std::fs::write(&notes, "{}").unwrap();
        let e = check_writable(&notes.join("sub").join("x.png")).unwrap_err();
        assert!(matches!(e, OutputError::FileInTheWay { .. }), "{e}");
        assert!(
            e.to_string()
                .ends_with("notes.json is a file, not a directory"),
            "{e}"
        );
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

    /// A small built-in starburst, for the streamed writers.
    fn starburst(width: u32, height: u32) -> linesample::Scene {
        let o = linesample::builtin::BuiltinOptions {
            width: Some(width),
            height: Some(height),
            ..Default::default()
        };
        let desc = linesample::builtin::generate("starburst", &o).unwrap();
        desc.validate().unwrap()
    }

    fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
        let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
        let mut reader = png::Decoder::new(file).read_info().unwrap();
        let mut bytes = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut bytes).unwrap();
        bytes.truncate(info.buffer_size());
        (info.width, info.height, bytes)
    }

    fn decode_exr(path: &Path) -> (usize, usize, Vec<[f32; 3]>) {
        let back = exr::prelude::read_first_rgba_layer_from_file(
            path,
            |size, _| (size.width(), vec![[0f32; 3]; size.area()]),
            |(w, px): &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                px[pos.y() * *w + pos.x()] = [r, g, b];
            },
        )
        .unwrap();
        let size = back.layer_data.size;
        (
            size.width(),
            size.height(),
            back.layer_data.channel_data.pixels.1,
        )
    }

    /// Rows streamed in bands of 7 (ending inside the render's strips and not dividing the
    /// 50 rows) make files that decode to exactly what the in-memory writer's files decode
    /// to: the same sRGB bytes for PNG, the same `f32` bits for EXR. Nothing else is left in
    /// the folder.
    #[test]
    fn streamed_files_decode_to_the_in_memory_images() {
        let (w, h) = (40, 50);
        let scene = starburst(w, h);
        let whole = linesample::render(&scene, &Default::default(), None).unwrap();
        let dir = tempfile::tempdir().unwrap();
        for format in [Format::Png, Format::Exr] {
            let ext = format.extension();
            let memory = dir.path().join(format!("memory{ext}"));
            let streamed = dir.path().join(format!("streamed{ext}"));
            write_image(&whole, &memory, format).unwrap();
            write_streamed(&streamed, format, (w, h), |sink| {
                let options = Default::default();
                linesample::render::render_bands(&scene, &options, 7, None, |_, px| {
                    sink.write_rows(px)
                })
            })
            .unwrap();
            match format {
                Format::Png => {
                    let (a, b) = (decode_png(&memory), decode_png(&streamed));
                    assert_eq!((b.0, b.1), (w, h));
                    assert_eq!(b.2, whole.to_srgb8());
                    assert_eq!(a, b);
                }
                Format::Exr => {
                    let (a, b) = (decode_exr(&memory), decode_exr(&streamed));
                    assert_eq!((b.0, b.1), (w as usize, h as usize));
                    let bits = |px: &[[f32; 3]]| -> Vec<[u32; 3]> {
                        px.iter().map(|p| p.map(f32::to_bits)).collect()
                    };
                    assert_eq!(bits(&b.2), bits(&whole.pixels));
                    assert_eq!(bits(&a.2), bits(&b.2));
                }
            }
        }
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 4, "{names:?}");
    }

    /// A producer that fails, stops early or hands over too many rows leaves the target as
    /// it was and no temporary file; each error says what happened.
    #[test]
    fn a_stream_that_fails_or_stops_early_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let row = vec![[0.5f32; 3]; 4];
        for format in [Format::Png, Format::Exr] {
            let target = dir.path().join(format!("x{}", format.extension()));
            std::fs::write(&target, b"old").unwrap();
            let e = write_streamed(&target, format, (4, 3), |sink| {
                sink.write_rows(&row)?;
                Err(OutputError::Write {
                    path: "producer".into(),
                    message: "gave up".into(),
                })
            })
            .unwrap_err();
            assert!(matches!(e, StreamError::Source(_)), "{e}");
            assert!(e.to_string().ends_with("gave up"), "{e}");
            let e =
                write_streamed(&target, format, (4, 3), |sink| sink.write_rows(&row)).unwrap_err();
            assert!(
                e.to_string().ends_with("only 1 of 3 rows were written"),
                "{e}"
            );
            let e = write_streamed(&target, format, (4, 3), |sink| {
                sink.write_rows(&row[..3])?;
                Ok::<(), OutputError>(())
            })
            .unwrap_err();
            assert!(
                e.to_string().ends_with("3 pixels are not whole rows of 4"),
                "{e}"
            );
            let e = write_streamed(&target, format, (4, 1), |sink| {
                sink.write_rows(&[row.clone(), row.clone()].concat())
            })
            .unwrap_err();
            assert!(
                e.to_string()
                    .ends_with("2 more rows after 0 would pass the image's 1 rows"),
                "{e}"
            );
            assert_eq!(std::fs::read(&target).unwrap(), b"old");
        }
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
