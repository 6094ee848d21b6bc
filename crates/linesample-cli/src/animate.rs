//! `linesample animate`: render every frame of an animation (`docs/animation-format.md`).
//!
//! Output layout in the directory `OUT` (decided here, documented in the format doc):
//! - `frame-NNNN.png` (8-bit sRGB) or `frame-NNNN.exr` (linear f32): frame `N` of the
//!   animation, **0-based** like the frame numbers of the keys, zero-padded to 4 digits (more when
//!   the last frame number needs them, from 10 001 frames);
//! - `animation.png`: an animated PNG (APNG) of all frames at `--fps`, for quick viewing;
//! - `animation.mp4` with `--mp4`, encoded by `ffmpeg` from the APNG when `ffmpeg` is on the
//!   `PATH` (a note says so and nothing else fails when it is not);
//! - `run.json`: what was rendered (animation, method, filter, format), so a rerun knows
//!   whether the frames already there belong to it.
//!
//! **Resuming.** Every frame is written atomically (a temporary file in `OUT`, renamed into
//! place when complete), so a frame file that exists is complete. A rerun with the same
//! `run.json` content renders only missing frames; one with different settings refuses,
//! unless `--force` re-renders everything.
//!
//! **Parallelism.** Frames are rendered in parallel (rayon), each frame's rows in parallel
//! too (nested in the same pool); every frame is a pure function of its scene and options,
//! so the output does not depend on the thread count.

use crate::args::FilterArgs;
use crate::output;
use clap::Args;
use linesample::animation::AnimationOptions;
use linesample::animation::{Animation, AnimationDesc};
use linesample::scene::SceneError;
use linesample::temporal::study::render_options;
use linesample::Method;
use linesample_mesh::source;
use rayon::prelude::*;
use std::io::{BufWriter, IsTerminal};
use std::path::{Path, PathBuf};

/// Which animation, and the options of the built-in ones.
#[derive(Args, Clone, Debug)]
pub struct AnimationSource {
    /// An animation JSON file, or `builtin:NAME` (starburst-rotate, comb-slide, corner-enter,
    /// checker-45, edge-creep).
    pub scene: String,
    /// Number of frames (default: the file's, or the built-in animation's).
    #[arg(long)]
    pub frames: Option<u32>,
    /// Image width (built-in animations only).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height (built-in animations only).
    #[arg(long)]
    pub height: Option<u32>,
    /// Angle in degrees (built-in animations: the edge direction of edge-creep, the starting
    /// rotation of the others).
    #[arg(long, allow_negative_numbers = true)]
    pub angle: Option<f64>,
    /// Motion per frame (built-in animations: degrees for starburst-rotate, pixels otherwise).
    #[arg(long, allow_negative_numbers = true)]
    pub step: Option<f64>,
    /// Spikes, teeth or square size of the built-in animation's scene.
    #[arg(long)]
    pub count: Option<u32>,
    /// Motion blur: each frame is the average over a shutter of this fraction of the frame
    /// interval, centred on the frame's time, in (0, 1] (0.5 is a 180° shutter, as film
    /// cameras and Blender have it); the tracks' and the camera keys' motion within one
    /// shutter is taken as linear (a moving camera blurs the whole scene). See
    /// docs/motion-blur.md for which methods render it.
    #[arg(long)]
    pub shutter: Option<f64>,
}

impl AnimationSource {
    fn request(&self) -> AnimationOptions {
        AnimationOptions {
            frames: self.frames,
            width: self.width,
            height: self.height,
            angle: self.angle,
            step: self.step,
            count: self.count,
        }
    }

    /// The validated animation (with its shutter, `--shutter`) and its description.
    pub fn load(&self) -> Result<(Animation, AnimationDesc), String> {
        let (anim, desc) =
            source::load_animation(&self.scene, &self.request(), |w| eprintln!("warning: {w}"))
                .map_err(|e| e.to_string())?;
        let anim = match self.shutter {
            None => anim,
            Some(s) => anim.with_shutter(s).map_err(|e| match &e {
                // The fraction itself is the option's fault; a camera invalid at a shutter's
                // end is the file's, found only because of the shutter.
                SceneError::Invalid { field, .. } if field == "shutter" => format!("--{e}"),
                _ => format!("{}: {e} (with --shutter {s})", self.scene),
            })?,
        };
        Ok((anim, desc))
    }
}

/// Sets the global thread count (before any parallel work).
/// `0` means all cores, as in `bench --threads` (and as no `--threads` at all).
pub fn set_threads(threads: Option<usize>) -> Result<(), String> {
    if let Some(asked) = threads.filter(|&n| n > 0) {
        let n = linesample::render::useful_threads(asked);
        if n < asked {
            eprintln!(
                "warning: --threads {asked}: using {n}, the machine's cores (the image is the \
                 same at any count)"
            );
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| format!("cannot start {n} threads: {e}"))?;
    }
    Ok(())
}

/// A progress bar over frames on stderr, never drawn when stderr is not a terminal or with
/// `--quiet`.
pub fn frame_bar(len: u64, quiet: bool, what: &str) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:40}} {{pos}}/{{len}} {what}  {{elapsed}} (eta {{eta}})"
    )) {
        bar.set_style(style);
    }
    bar
}

#[derive(Args)]
pub struct AnimateArgs {
    #[command(flatten)]
    source: AnimationSource,
    /// Output directory (created if missing): frame-NNNN.png or .exr, animation.png (APNG).
    #[arg(short, long)]
    output: PathBuf,
    /// Antialiasing method, as for `render` (line, regular, and the methods of this build).
    #[arg(long, default_value = "line")]
    method: String,
    #[command(flatten)]
    filter: FilterArgs,
    /// Frames per second of animation.png and animation.mp4, 1 to 1000.
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u16).range(1..=1000))]
    fps: u16,
    /// Frame file format: png (8-bit sRGB) or exr (linear f32).
    #[arg(long, default_value = "png", value_parser = ["png", "exr"])]
    format: String,
    /// Also encode animation.mp4 with ffmpeg (a note, not an error, when it is missing).
    #[arg(long)]
    mp4: bool,
    /// Re-render every frame, even those already written by an earlier run.
    #[arg(long)]
    force: bool,
    /// Worker threads; 0 or none: all cores. The frames are identical for every count.
    #[arg(long)]
    threads: Option<usize>,
    /// Memory the frames being rendered at once may use (one per worker thread), estimated
    /// before any is rendered; e.g. 512M, 8G. A larger run is refused with the estimate
    /// (fewer --threads need less).
    #[arg(long, default_value = "8G", value_parser = crate::budget::parse_bytes)]
    max_memory: u64,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

/// Whether `dir` holds a frame file of an earlier run (`frame-*.png` or `frame-*.exr`).
fn any_frame(dir: &Path) -> Result<bool, String> {
    Ok(!frame_files(dir)?.is_empty())
}

/// The frame files in `dir` (none if it does not exist).
fn frame_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(format!("cannot read {}: {e}", dir.display())),
    };
    Ok(entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            name.is_some_and(|n| {
                n.starts_with("frame-") && (n.ends_with(".png") || n.ends_with(".exr"))
            })
        })
        .collect())
}

/// Removes the frame files in `dir`.
fn remove_frames(dir: &Path) -> Result<(), String> {
    for p in frame_files(dir)? {
        std::fs::remove_file(&p).map_err(|e| format!("cannot remove {}: {e}", p.display()))?;
    }
    Ok(())
}

/// The file name of frame `f` of `n`.
pub fn frame_name(f: u32, n: u32, ext: &str) -> String {
    let digits = (n.saturating_sub(1).max(1).ilog10() as usize + 1).max(4);
    format!("frame-{f:0digits$}.{ext}")
}

use crate::output::{write_bytes, write_with};

/// An animated PNG of 8-bit sRGB RGB frames, all `width × height`, at `fps`, looping.
pub fn write_apng(
    path: &Path,
    width: u32,
    height: u32,
    fps: u16,
    frames: impl ExactSizeIterator<Item = Result<Vec<u8>, String>>,
) -> Result<(), String> {
    let n = frames.len() as u32;
    let mut result = Ok(());
    write_with(path, |file| {
        let io = |e: png::EncodingError| std::io::Error::other(e.to_string());
        let mut enc = png::Encoder::new(BufWriter::new(file), width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        enc.set_animated(n, 0).map_err(io)?;
        enc.set_frame_delay(1, fps.max(1)).map_err(io)?;
        let mut w = enc.write_header().map_err(io)?;
        for frame in frames {
            match frame {
                Ok(data) => w.write_image_data(&data).map_err(io)?,
                Err(e) => {
                    result = Err(e);
                    return Err(std::io::Error::other("a frame could not be read"));
                }
            }
        }
        w.finish().map_err(io)
    })
    .map_err(|e| result.clone().err().unwrap_or(e))
}

/// Reads a PNG written by [`output::write_image`] back as 8-bit RGB.
fn read_png(path: &Path) -> Result<Vec<u8>, String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot read {}: {e}", path.display());
    let file = std::fs::File::open(path).map_err(|e| err(&e))?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| err(&e))?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(|e| err(&e))?;
    if info.color_type != png::ColorType::Rgb || info.bit_depth != png::BitDepth::Eight {
        return Err(err(&"not an 8-bit RGB PNG written by linesample"));
    }
    buf.truncate(info.buffer_size());
    Ok(buf)
}

/// Reads an EXR frame back as linear RGB.
fn read_exr(path: &Path) -> Result<linesample::Image, String> {
    use exr::prelude::*;
    let img = read_first_rgba_layer_from_file(
        path,
        |size, _| (size.width(), size.height(), vec![[0f32; 3]; size.area()]),
        |px: &mut (usize, usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            let w = px.0;
            px.2[pos.y() * w + pos.x()] = [r, g, b];
        },
    )
    .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let (w, h, pixels) = img.layer_data.channel_data.pixels;
    Ok(linesample::Image {
        width: w as u32,
        height: h as u32,
        pixels,
    })
}

/// Finds `name` on the `PATH`.
pub fn find_on_path(name: &str) -> Option<PathBuf> {
    std::env::split_paths(&std::env::var_os("PATH")?)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// Runs the `animate` subcommand.
pub fn run(a: AnimateArgs) -> Result<(), String> {
    let (anim, desc) = a.source.load()?;
    let method: Method = a.method.parse().map_err(|e| format!("--method: {e}"))?;
    let options = render_options(method, a.filter.spec()?);
    set_threads(a.threads)?;
    // Frame 0 rather than the base: with a shutter, it moves (the motion's lists count).
    let one = linesample::render::memory_estimate(&anim.frame(0), &options);
    let at_once = rayon::current_num_threads().min(anim.frames() as usize) as u64;
    crate::budget::check_budget(
        &format!("rendering {at_once} frames at once"),
        &crate::budget::estimate_parts(&one, at_once),
        a.max_memory,
    )?;
    // Everything that can refuse the run is checked on the first frame, before the folder or
    // its run.json is written (a refused method left a run.json that then blocked the
    // corrected command).
    let first = linesample::Frame::new(&anim.frame(0), &options.filter)
        .map_err(|e| format!("filter: {e}"))?;
    linesample::Renderer::new(&first, options.method, options.engine, options.seed)
        .map_err(|e| format!("method: {e}"))?;
    drop(first);
    std::fs::create_dir_all(&a.output)
        .map_err(|e| format!("cannot create {}: {e}", a.output.display()))?;
    let manifest = serde_json::json!({
        "animation": serde_json::from_str::<serde_json::Value>(&desc.to_json())
            .map_err(|e| e.to_string())?,
        "method": a.method,
        "filter": a.filter.spec()?.build().map(|f| f.describe()).map_err(|e| format!("filter: {e}"))?,
        "format": a.format,
    });
    let mut manifest = manifest;
    if let Some(s) = anim.shutter() {
        manifest["shutter"] = serde_json::json!(s);
    }
    let manifest = serde_json::to_string_pretty(&manifest).map_err(|e| e.to_string())? + "\n";
    let run_json = a.output.join("run.json");
    let n = anim.frames();
    if !a.force && any_frame(&a.output)? {
        if let Ok(old) = std::fs::read_to_string(&run_json) {
            if old != manifest {
                return Err(format!(
                    "{} holds frames of a different run (see its run.json); use another \
                     directory, or --force to re-render every frame",
                    a.output.display()
                ));
            }
        }
    }
    if a.force {
        // Re-render every frame: the frames of an earlier run go first, in either format,
        // so that a run with another --format does not leave the old frames beside the new.
        remove_frames(&a.output)?;
    }
    write_bytes(&run_json, manifest.as_bytes())?;

    let format = if a.format == "exr" {
        output::Format::Exr
    } else {
        output::Format::Png
    };
    let path = |f: u32| a.output.join(frame_name(f, n, &a.format));
    let bar = frame_bar(n as u64, a.quiet, "frames");
    let skipped = std::sync::atomic::AtomicU32::new(0);
    (0..n).into_par_iter().try_for_each(|f| {
        let p = path(f);
        if p.is_file() && !a.force {
            skipped.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        } else {
            let image =
                linesample::render(&anim.frame(f), &options, None).map_err(|e| e.to_string())?;
            output::write_image(&image, &p, format)?;
        }
        bar.inc(1);
        Ok::<(), String>(())
    })?;
    bar.finish_and_clear();

    let base = anim.base();
    let preview = a.output.join("animation.png");
    let frames = (0..n).map(|f| match format {
        output::Format::Png => read_png(&path(f)),
        output::Format::Exr => read_exr(&path(f)).map(|img| img.to_srgb8()),
    });
    write_apng(&preview, base.width, base.height, a.fps, frames)?;
    let skipped = skipped.into_inner();
    outln!(
        "{} frames in {} ({} rendered, {skipped} already there); preview {}",
        n,
        a.output.display(),
        n - skipped,
        preview.display()
    );
    if a.mp4 {
        encode_mp4(&preview, &a.output.join("animation.mp4"), a.fps)?;
    }
    Ok(())
}

/// Encodes `apng` to `mp4` with ffmpeg (H.264, yuv420p, sizes padded to even), or prints a
/// note when ffmpeg is not installed.
pub fn encode_mp4(apng: &Path, mp4: &Path, fps: u16) -> Result<(), String> {
    let Some(ffmpeg) = find_on_path("ffmpeg") else {
        eprintln!(
            "note: ffmpeg is not on the PATH, so no {} was written (install ffmpeg, or view {})",
            mp4.display(),
            apng.display()
        );
        return Ok(());
    };
    let tmp = mp4.with_file_name(".linesample-animation.mp4");
    let status = std::process::Command::new(ffmpeg)
        .args(["-y", "-loglevel", "error", "-f", "apng", "-i"])
        .arg(apng)
        .args(["-r", &fps.to_string()])
        .args(["-c:v", "libx264", "-pix_fmt", "yuv420p"])
        .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"])
        .arg(&tmp)
        .status()
        .map_err(|e| format!("cannot run ffmpeg: {e}"))?;
    if !status.success() {
        let _ = std::fs::remove_file(&tmp);
        return Err(format!(
            "ffmpeg failed ({status}) encoding {}",
            mp4.display()
        ));
    }
    std::fs::rename(&tmp, mp4).map_err(|e| format!("cannot write {}: {e}", mp4.display()))?;
    outln!("wrote {}", mp4.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_names_are_zero_based_and_wide_enough() {
        assert_eq!(frame_name(0, 1, "png"), "frame-0000.png");
        assert_eq!(frame_name(9999, 10_000, "exr"), "frame-9999.exr");
        assert_eq!(frame_name(5, 10_001, "png"), "frame-00005.png");
        assert_eq!(frame_name(10_000, 10_001, "png"), "frame-10000.png");
    }
}
