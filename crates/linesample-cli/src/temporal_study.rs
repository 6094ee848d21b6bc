//! `linesample temporal-study`: how much each method flickers on an animation, against a
//! reference sequence (metrics: [`linesample::temporal`]).
//!
//! Writes into `DIR`:
//! - `flicker.md`, `flicker.json`: per method the flicker error `F`, the mean and largest
//!   per-pixel temporal standard deviation of the error `σ_p`, the RMSE, the largest
//!   frame-to-frame change of one pixel, and the render time;
//! - `tstd-METHOD.png`: the `σ_p` heat maps, all on one scale (stated in `flicker.md`; ramp
//!   black → red → yellow → white, [`linesample::temporal::heat_rgb8`]);
//! - `pixel-trace.svg`, `pixel-trace.csv`: one pixel's value over time per method and for the
//!   reference (`--pixel I,J`, default the pixel whose reference value varies most);
//!   `pixel-trace.png`: the same plot, rendered by linesample itself (each polyline segment
//!   a thin quad of two triangles, line-sampled; its text in a bitmap font);
//! - `side-by-side.png`: an animated PNG, the reference then each method left to right.
//!
//! The computation (reference choice, method lists, rendering every frame) is
//! [`linesample::temporal::study`]; this module writes the reports.
//!
//! **Methods by name.** `--methods` is a comma-separated list of method specs, each parsed
//! by `Method::from_str` (so every method `render` knows plugs in: `point:16`, `analytic`
//! once they exist). The default list names `point:16` and `point:256` too; a default entry
//! this build does not know is skipped with a note, an entry given explicitly is an error.
//!
//! **Reference.** `--reference` is a method spec (default `analytic`), or one of the stand-ins
//! of [`linesample::temporal::reference`]: `edge-exact` (exact for one straight edge under the
//! Gaussian) or `grid:K` (K×K filter-weighted regular supersampling). When the default
//! `analytic` is not available in this build, the study falls back to `edge-exact` where it
//! applies and to `grid:32` otherwise, and says so in its output.

use crate::animate::{frame_bar, set_threads, write_apng, AnimationSource};
use crate::args::FilterArgs;
use crate::output::{file_label, write_bytes};
use crate::report::plot::{self, Plot, Series, PALETTE};
use clap::Args;
use linesample::animation::Animation;
use linesample::filter::FilterSpec;
use linesample::temporal::study::{
    busiest_pixel, choose_reference, parse_methods, render_all, render_options, Run,
};
use linesample::temporal::{self, TemporalStats};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

const DEFAULT_METHODS: &str = "line,regular,point:16,point:256";

#[derive(Args)]
pub struct StudyArgs {
    #[command(flatten)]
    source: AnimationSource,
    /// Output directory (created if missing).
    #[arg(short, long)]
    output: PathBuf,
    /// Methods to compare, comma-separated method specs [default: line,regular,point:16,point:256]
    #[arg(long)]
    methods: Option<String>,
    /// Reference: a method spec (default analytic), edge-exact, or grid:K.
    #[arg(long)]
    reference: Option<String>,
    #[command(flatten)]
    filter: FilterArgs,
    /// The pixel to trace over time, `I,J` (column, row).
    #[arg(long)]
    pixel: Option<String>,
    /// Frames per second of side-by-side.png.
    #[arg(long, default_value_t = 12)]
    fps: u16,
    /// Worker threads; 0 or none: all cores. Results are identical for every count.
    #[arg(long)]
    threads: Option<usize>,
    /// Memory the study may use, estimated before it starts: every method's frames and the
    /// reference's are kept (frames × image, for each), plus one render's working memory;
    /// e.g. 512M, 8G. A larger study is refused with the estimate.
    #[arg(long, default_value = "8G", value_parser = crate::budget::parse_bytes)]
    max_memory: u64,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

/// Parses `I,J` and checks it lies in the image.
fn parse_pixel(s: &str, w: u32, h: u32) -> Result<(u32, u32), String> {
    let bad = || format!("--pixel {s}: expected I,J (column, row) inside the {w}×{h} image");
    let (i, j) = s.split_once(',').ok_or_else(bad)?;
    let (i, j): (u32, u32) = (
        i.trim().parse().map_err(|_| bad())?,
        j.trim().parse().map_err(|_| bad())?,
    );
    if i >= w || j >= h {
        return Err(bad());
    }
    Ok((i, j))
}

/// Runs the `temporal-study` subcommand.
pub fn run(a: StudyArgs) -> Result<(), String> {
    let (anim, _) = a.source.load()?;
    let filter = a.filter.spec()?;
    let (methods, skipped) = match &a.methods {
        Some(list) => parse_methods(list, false),
        None => parse_methods(DEFAULT_METHODS, true),
    }
    .map_err(|e| e.to_string())?;
    let mut notes: Vec<String> = skipped
        .iter()
        .map(|s| format!("method {s} is not available in this build; skipped"))
        .collect();
    let (reference, note) =
        choose_reference(a.reference.as_deref(), &anim, &filter).map_err(|e| e.to_string())?;
    notes.extend(note);
    if anim.frames() < 2 {
        return Err("a temporal study needs at least 2 frames (--frames)".into());
    }
    let (w, h) = (anim.base().width, anim.base().height);
    let pixel = a
        .pixel
        .as_deref()
        .map(|s| parse_pixel(s, w, h))
        .transpose()?;
    // One method renders at a time: the largest of their estimates, and of any method's
    // lists for the reference (`MemoryEstimate::of`).
    let one = methods
        .iter()
        .map(|(_, m)| linesample::render::memory_estimate(anim.base(), &render_options(*m, filter)))
        .chain([linesample::frame::MemoryEstimate::of(anim.base())])
        .max_by_key(|e| e.total())
        .expect("one estimate at least");
    let sequences = (methods.len() as u64 + 1) * anim.frames() as u64;
    let mut parts = vec![("frames kept", one.image.saturating_mul(sequences))];
    parts.extend(crate::budget::estimate_parts(&one, 1));
    crate::budget::check_budget("the study", &parts, a.max_memory)?;
    set_threads(a.threads)?;
    std::fs::create_dir_all(&a.output)
        .map_err(|e| format!("cannot create {}: {e}", a.output.display()))?;
    for n in &notes {
        eprintln!("note: {n}");
    }

    let total = anim.frames() as u64 * (methods.len() as u64 + 1);
    let bar = frame_bar(total, a.quiet, "frames (all methods)");
    let progress = |n: u64| bar.inc(n);
    let refrun = render_all(
        &anim,
        reference.label(),
        |s| reference.render(s, &filter),
        &progress,
    )
    .map_err(|e| e.to_string())?;
    let mut runs = vec![];
    for (label, m) in &methods {
        let opts = render_options(*m, filter);
        let run = render_all(
            &anim,
            label.clone(),
            |s| linesample::render(s, &opts, None),
            &progress,
        )
        .map_err(|e| e.to_string())?;
        runs.push(run);
    }
    bar.finish_and_clear();

    let mut stats = vec![];
    for run in &runs {
        let (s, sd) = temporal::stats(&run.lum, &refrun.lum).map_err(|e| e.to_string())?;
        stats.push((s, sd));
    }
    let pixel = pixel.unwrap_or_else(|| busiest_pixel(&refrun.lum, w));
    let scale = stats.iter().map(|(s, _)| s.tstd_max).fold(0.0, f64::max);
    let ctx = Report {
        scene: &a.source.scene,
        anim: &anim,
        filter: &filter,
        reference: &refrun,
        runs: &runs,
        stats: &stats,
        pixel,
        scale,
        notes: &notes,
    };
    let dir = &a.output;
    write_bytes(&dir.join("flicker.md"), ctx.markdown().as_bytes())?;
    write_bytes(&dir.join("flicker.json"), ctx.json()?.as_bytes())?;
    for (run, (_, sd)) in runs.iter().zip(&stats) {
        let rgb: Vec<u8> = sd
            .iter()
            .flat_map(|&v| temporal::heat_rgb8(v, scale))
            .collect();
        let name = format!("tstd-{}.png", file_label(&run.label));
        write_rgb_png(&dir.join(name), w, h, &rgb)?;
    }
    let traces = ctx.traces();
    write_bytes(&dir.join("pixel-trace.csv"), traces_csv(&traces).as_bytes())?;
    let title = format!(
        "{}: pixel ({}, {}) over time",
        a.source.scene, pixel.0, pixel.1
    );
    // SVG, and PNG rasterized by linesample itself (line sampling), with the same layout.
    let plot = trace_plot(&traces, &title);
    write_bytes(&dir.join("pixel-trace.svg"), plot::to_svg(&plot).as_bytes())?;
    let png = dir.join("pixel-trace.png");
    crate::output::write_image(&plot::to_image(&plot), &png, crate::output::Format::Png)?;
    write_side_by_side(&dir.join("side-by-side.png"), &refrun, &runs, a.fps)?;
    out!("{}", ctx.table());
    outln!("wrote {}", dir.display());
    Ok(())
}

fn write_rgb_png(path: &Path, w: u32, h: u32, rgb: &[u8]) -> Result<(), String> {
    let mut bytes = vec![];
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(|e| e.to_string())?;
        wr.write_image_data(rgb).map_err(|e| e.to_string())?;
        wr.finish().map_err(|e| e.to_string())?;
    }
    write_bytes(path, &bytes)
}

/// The reference and the methods side by side, 2-pixel grey gaps, as an APNG.
fn write_side_by_side(path: &Path, r: &Run, runs: &[Run], fps: u16) -> Result<(), String> {
    let (w, h) = (r.images[0].width as usize, r.images[0].height as usize);
    let panels = 1 + runs.len();
    let gap = 2;
    let total_w = panels * w + (panels - 1) * gap;
    let frames = (0..r.images.len()).map(|t| {
        let mut out = vec![128u8; total_w * h * 3];
        let all = std::iter::once(r).chain(runs);
        for (k, run) in all.enumerate() {
            let src = run.images[t].to_srgb8();
            for y in 0..h {
                let dst = (y * total_w + k * (w + gap)) * 3;
                out[dst..dst + w * 3].copy_from_slice(&src[y * w * 3..(y + 1) * w * 3]);
            }
        }
        Ok(out)
    });
    write_apng(
        path,
        total_w as u32,
        h as u32,
        fps,
        frames.collect::<Vec<_>>().into_iter(),
    )
}

struct Report<'a> {
    scene: &'a str,
    anim: &'a Animation,
    filter: &'a FilterSpec,
    reference: &'a Run,
    runs: &'a [Run],
    stats: &'a [(TemporalStats, Vec<f64>)],
    pixel: (u32, u32),
    scale: f64,
    notes: &'a [String],
}

impl Report<'_> {
    fn filter_name(&self) -> String {
        self.filter
            .build()
            .map(|f| f.describe())
            .unwrap_or_else(|e| e.to_string())
    }

    /// `t→t+1: (i, j)` for a frame pair and a pixel index.
    fn at(&self, (t, k): (usize, usize)) -> String {
        let w = self.anim.base().width as usize;
        format!("{t}→{}: ({}, {})", t + 1, k % w, k / w)
    }

    fn table(&self) -> String {
        let mut s = String::from(
            "| method | flicker F | mean σ_p | max σ_p | RMSE | max step | at frame: pixel | time (s) |\n\
             |---|---|---|---|---|---|---|---|\n",
        );
        for (run, (st, _)) in self.runs.iter().zip(self.stats) {
            let _ = writeln!(
                s,
                "| {} | {:.5} | {:.5} | {:.5} | {:.5} | {:.5} | {} | {:.2} |",
                run.label,
                st.flicker,
                st.tstd_mean,
                st.tstd_max,
                st.rmse,
                st.max_step,
                self.at(st.max_step_at),
                run.seconds
            );
        }
        let _ = writeln!(
            s,
            "| {} (reference) | — | — | — | — | {:.5} | {} | {:.2} |",
            self.reference.label,
            temporal::max_step(&self.reference.lum),
            temporal::max_step_location(&self.reference.lum)
                .map_or("—".into(), |(_, t, k)| self.at((t, k))),
            self.reference.seconds
        );
        s
    }

    fn markdown(&self) -> String {
        let base = self.anim.base();
        let mut s = format!(
            "# Temporal study: {}\n\n{} frames of {}×{}, filter {}, reference {}.\n\n",
            self.scene,
            self.anim.frames(),
            base.width,
            base.height,
            self.filter_name(),
            self.reference.label
        );
        for n in self.notes {
            let _ = writeln!(s, "Note: {n}.\n");
        }
        s.push_str(&self.table());
        let _ = write!(
            s,
            "\nF: RMS over pixels and frame pairs of (m[t+1] − m[t]) − (r[t+1] − r[t]); σ_p: \
             per-pixel temporal standard deviation of m − r; max step: largest |m[t+1] − m[t]| \
             of one pixel (luminance, linear), and where (frames t→t+1: pixel (i, j)).\n\n\
             Heat maps `tstd-*.png`: σ_p on the ramp black (0) → red → yellow → white \
             ({:.5} and above), one scale for all methods.\n\n\
             Pixel trace: pixel ({}, {}), `pixel-trace.svg` / `.csv`. \
             `side-by-side.png`: {} then {}, left to right.\n",
            self.scale,
            self.pixel.0,
            self.pixel.1,
            self.reference.label,
            self.runs
                .iter()
                .map(|r| r.label.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
        s
    }

    fn json(&self) -> Result<String, String> {
        let base = self.anim.base();
        let methods: Vec<serde_json::Value> = self
            .runs
            .iter()
            .zip(self.stats)
            .map(|(run, (st, _))| {
                serde_json::json!({
                    "method": run.label,
                    "flicker": st.flicker,
                    "tstd_mean": st.tstd_mean,
                    "tstd_max": st.tstd_max,
                    "rmse": st.rmse,
                    "max_step": st.max_step,
                    "max_step_at": {
                        "from_frame": st.max_step_at.0,
                        "pixel": [st.max_step_at.1 % base.width as usize,
                                  st.max_step_at.1 / base.width as usize],
                    },
                    "render_seconds": run.seconds,
                })
            })
            .collect();
        let v = serde_json::json!({
            "scene": self.scene,
            "frames": self.anim.frames(),
            "width": base.width,
            "height": base.height,
            "filter": self.filter_name(),
            "reference": self.reference.label,
            "reference_max_step": temporal::max_step(&self.reference.lum),
            "reference_render_seconds": self.reference.seconds,
            "heat_map_scale": self.scale,
            "pixel": [self.pixel.0, self.pixel.1],
            "notes": self.notes,
            "methods": methods,
        });
        serde_json::to_string_pretty(&v)
            .map(|s| s + "\n")
            .map_err(|e| e.to_string())
    }

    /// `(label, values over time)` of the traced pixel: the reference first.
    fn traces(&self) -> Vec<(String, Vec<f64>)> {
        let w = self.anim.base().width as usize;
        let k = self.pixel.1 as usize * w + self.pixel.0 as usize;
        std::iter::once(self.reference)
            .chain(self.runs)
            .map(|r| (r.label.clone(), r.lum.iter().map(|f| f[k]).collect()))
            .collect()
    }
}

fn traces_csv(traces: &[(String, Vec<f64>)]) -> String {
    let mut s = String::from("frame");
    for (l, _) in traces {
        let _ = write!(s, ",{l}");
    }
    s.push('\n');
    for t in 0..traces[0].1.len() {
        let _ = write!(s, "{t}");
        for (_, v) in traces {
            let _ = write!(s, ",{:.9}", v[t]);
        }
        s.push('\n');
    }
    s
}

/// The pixel-trace plot: frames on x, value on y, the reference first.
fn trace_plot(traces: &[(String, Vec<f64>)], title: &str) -> Plot {
    let series = traces
        .iter()
        .enumerate()
        .map(|(k, (name, values))| Series {
            name: name.clone(),
            color: PALETTE[(k + PALETTE.len() - 1) % PALETTE.len()],
            points: values
                .iter()
                .enumerate()
                .map(|(f, &v)| (f as f64, v))
                .collect(),
        })
        .collect();
    Plot {
        title: title.into(),
        x_label: "frame".into(),
        y_label: "pixel value (luminance)".into(),
        series,
    }
}
