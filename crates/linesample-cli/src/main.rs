//! `linesample`: render triangle scenes with line sampling and the reference methods.

/// `print!` to standard output through [`stdout::write`]: a closed pipe ends the program
/// quietly, any other write error (a full disk) with one line on stderr and status 1.
macro_rules! out {
    ($($arg:tt)*) => { $crate::stdout::write(format_args!($($arg)*), false) };
}

/// `println!` through [`stdout::write`] (see [`out!`]).
macro_rules! outln {
    ($($arg:tt)*) => { $crate::stdout::write(format_args!($($arg)*), true) };
}

mod stdout;

mod animate;
mod args;
mod bench;
mod budget;
mod compare;
mod edge_study;
mod frontier;
mod output;
mod report;
mod temporal_study;

use args::{load_scene, BuiltinArgs, FilterArgs, SizeArgs, ViewArgs};
use budget::{check_memory, parse_bytes};
use clap::{Args, Parser, Subcommand};
use linesample::builtin;
use linesample::visibility::cap::PieceCap;
use linesample::{Engine, Method, RenderOptions};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(Parser)]
#[command(
    name = "linesample",
    version,
    about = "Antialias triangle scenes with line samples (Jones & Perry 2000)",
    long_about = "Renders scenes of triangles with line sampling: two perpendicular line \
                  samples per pixel, intersected with the triangles, visibility resolved along \
                  each, filtered exactly in 1D and blended by the orientation of the edges \
                  they cross. Point supersampling, regular sampling and the exact analytic method are \
                  there to measure it against.\n\n\
                  Quick start:\n  linesample render builtin:starburst -o starburst.png"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Every subcommand takes negative numbers as values (`--offset -0.3`, and `--width -5`
/// reaches the value's own check instead of clap's `-- -5` tip, which does not work).
#[derive(Subcommand)]
enum Command {
    /// Render a scene to a PNG (8-bit sRGB) or OpenEXR (linear f32) image.
    #[command(allow_negative_numbers = true)]
    Render(Box<RenderArgs>),
    /// Print a built-in scene as JSON (edit it, then render the file).
    #[command(allow_negative_numbers = true)]
    Scene(SceneArgs),
    /// Render a scene with several methods; write images, error maps, a contact sheet and
    /// metrics against a reference.
    #[command(allow_negative_numbers = true)]
    Compare(compare::CompareArgs),
    /// The paper's Fig. 4: one pixel's value against its distance from a straight edge.
    #[command(allow_negative_numbers = true)]
    EdgeStudy(edge_study::EdgeStudyArgs),
    /// The paper's Figures 5 (starburst) and 6 (comb), with metrics against analytic.
    #[command(allow_negative_numbers = true)]
    Figure(compare::FigureArgs),
    /// Render an animation's frames (PNG/EXR), an animated PNG, and an MP4 with ffmpeg.
    #[command(allow_negative_numbers = true)]
    Animate(animate::AnimateArgs),
    /// Measure each method's flicker on an animation against a reference sequence.
    #[command(allow_negative_numbers = true)]
    TemporalStudy(temporal_study::StudyArgs),
    /// Time every method on a fixed suite of scenes (see docs/benchmarks.md).
    #[command(allow_negative_numbers = true)]
    Bench(bench::BenchArgs),
    /// Every method's RMSE against analytic against its render time (see docs/results.md).
    #[command(allow_negative_numbers = true)]
    Frontier(frontier::FrontierArgs),
}

/// `--max-pieces`: a whole number of pieces in `1..=PieceCap::MAX`.
fn parse_max_pieces(s: &str) -> Result<PieceCap, String> {
    s.parse::<u32>()
        .ok()
        .and_then(PieceCap::new)
        .ok_or_else(|| format!("'{s}' is not a number of pieces in 1..={}", PieceCap::MAX))
}

#[derive(Args)]
struct RenderArgs {
    /// A scene JSON file, a mesh file (.obj, .gltf, .glb, .ply, .stl), or `builtin:NAME` (edge,
    /// starburst, comb, checker, tiles, random, deep; moving: spin, slide, swap).
    scene: String,
    /// Output image; the extension picks the format: .png or .exr.
    #[arg(short, long)]
    output: PathBuf,
    /// Antialiasing method: line, line:corrected, regular, point[:SPP[:SAMPLER]] or analytic
    /// (`--help` says what each computes).
    #[arg(long, default_value = "line", long_help = method_help())]
    method: String,
    /// Engine: scanline (whole rows and columns: the fast one, for line, line:corrected and
    /// regular), pixel (each pixel on its own: the reference; line, line:corrected, regular
    /// and analytic), bands (point sampling's) or subrows (point sampling on the grid
    /// pattern, by sub-scanlines). Default: the fastest that runs the method.
    /// Engines that run a method give the same image.
    #[arg(long, value_parser = ["scanline", "pixel", "bands", "subrows"])]
    engine: Option<String>,
    /// Samples per pixel area of `--method point` (default 16).
    #[arg(long)]
    spp: Option<u32>,
    /// Sample pattern of `--method point`: stratified (jittered grid, the default), random,
    /// or grid (the cells' centres, the same in every pixel; the fast subrows engine).
    #[arg(long, value_parser = ["stratified", "random", "grid"])]
    sampler: Option<String>,
    /// Seed of point sampling's samples (default 0); the image is identical for a given seed.
    #[arg(long)]
    seed: Option<u64>,
    #[command(flatten)]
    filter: FilterArgs,
    #[command(flatten)]
    size: SizeArgs,
    /// Memory the render may use, estimated before it starts (image, screen triangles, the
    /// lists that find them: grid or scanline bands), e.g. 512M, 8G, or bytes; a larger
    /// render is refused with the estimate.
    #[arg(long, default_value = "8G", value_parser = parse_bytes)]
    max_memory: u64,
    /// The most pieces one sample keeps (bounded memory per sample, as Jouppi & Chang's Z3
    /// keeps K fragments): segments per line sample, triangles per analytic footprint. On
    /// overflow a sample drops what its others hide, then its farthest surfaces
    /// (docs/benchmarks.md measures the error). Line methods and analytic then run on the
    /// pixel engine; regular and point keep one surface per sample and do not change.
    /// Default: unbounded (exact).
    #[arg(long, value_parser = parse_max_pieces)]
    max_pieces: Option<PieceCap>,
    /// Worker threads; 0 or none: all cores, and never more than the cores (a warning says
    /// so). The image is identical for every count.
    #[arg(long)]
    threads: Option<usize>,
    /// Stream the image to the file in bands of rows as they finish, holding about 32 MiB of
    /// pixels at a time instead of the image (for images larger than memory; --max-memory
    /// then counts the bands). The same pixels as without it.
    #[arg(long)]
    stream: bool,
    /// Rows per band of --stream (default: about 32 MiB of pixels, in multiples of 64 rows).
    #[arg(long, requires = "stream", value_parser = clap::value_parser!(u32).range(1..))]
    band_rows: Option<u32>,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    builtin: BuiltinArgs,
    #[command(flatten)]
    view: ViewArgs,
}

#[derive(Args)]
#[command(after_help = scene_list())]
struct SceneArgs {
    /// Built-in scene name (`deep`, or `builtin:deep` as `render` takes it).
    name: String,
    /// Image width (default per scene).
    #[arg(long)]
    width: Option<u32>,
    /// Image height (default per scene).
    #[arg(long)]
    height: Option<u32>,
    #[command(flatten)]
    builtin: BuiltinArgs,
}

/// The long help of `--method`, from the library's registry of methods.
fn method_help() -> String {
    let mut s = String::from("Antialiasing method, one of:\n");
    for m in linesample::method::METHODS {
        s.push_str(&format!("  {:<24} {}\n", m.syntax, m.about));
    }
    s.push_str("`point` alone takes its samples per pixel and pattern from --spp and --sampler.");
    s
}

fn scene_list() -> String {
    let mut s = String::from("Built-in scenes:\n");
    for (name, what) in builtin::BUILTINS {
        s.push_str(&format!("  {name:<10} {what}\n"));
    }
    for (name, what) in builtin::MOVING_BUILTINS {
        s.push_str(&format!(
            "  {name:<10} {what} (moving: blurred over the shutter)\n"
        ));
    }
    for (name, what) in builtin::TEXTURED_BUILTINS {
        s.push_str(&format!(
            "  {name} {what} (textured: `scene` cannot print it as JSON)\n"
        ));
    }
    s
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // SIGINT and SIGTERM (and SIGHUP) end the program at once, but first remove the
    // temporary files being written, so that an interrupted write leaves neither a
    // `.linesample-*` file nor a changed output: outputs are replaced only by a rename.
    // Without a handler the signal killed the process mid-write and left the temporary file.
    let _ = ctrlc::set_handler(|| {
        linesample_io::remove_temporary_files();
        eprintln!("interrupted");
        std::process::exit(130);
    });
    let result = match cli.command {
        Command::Render(a) => render(*a),
        Command::Scene(a) => print_scene(a),
        Command::Compare(a) => compare::run(a),
        Command::EdgeStudy(a) => edge_study::run(a),
        Command::Figure(a) => compare::figure(a),
        Command::Animate(a) => animate::run(a),
        Command::TemporalStudy(a) => temporal_study::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Frontier(a) => frontier::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn print_scene(mut a: SceneArgs) -> Result<(), String> {
    // `render` names built-ins `builtin:NAME`; the same spelling works here.
    if let Some(name) = a.name.strip_prefix("builtin:") {
        a.name = name.to_string();
    }
    if builtin::TEXTURED_BUILTINS.iter().any(|b| b.0 == a.name) {
        return Err(format!(
            "builtin:{0} holds texels, which the JSON scene format cannot: render it \
             (linesample render builtin:{0} -o out.png) or load it in Python or the page",
            a.name
        ));
    }
    a.builtin.note_unused(&format!("builtin:{}", a.name));
    let desc = builtin::generate(&a.name, &a.builtin.shape().options(a.width, a.height))
        .map_err(|e| e.to_string())?;
    desc.validate()
        .map_err(|e| format!("built-in scene '{}': {e}", a.name))?;
    outln!("{}", desc.to_json());
    Ok(())
}

/// Says once on stderr which sampling options do nothing to `method`.
fn note_unused_sampling(a: &RenderArgs, method: Method) {
    let pattern = [
        ("--spp", a.spp.is_some()),
        ("--sampler", a.sampler.is_some()),
    ];
    let mut unused: Vec<&str> = pattern
        .iter()
        .filter(|(_, given)| *given && a.method != "point")
        .map(|(name, _)| *name)
        .collect();
    if a.seed.is_some() && !method.is_stochastic() {
        unused.push("--seed");
    }
    if !unused.is_empty() {
        let why = if method.is_stochastic() {
            format!("{method} names its own samples")
        } else {
            format!("{method} takes no samples at random")
        };
        let verb = if unused.len() == 1 { "does" } else { "do" };
        eprintln!(
            "note: {} {verb} nothing here ({why}); ignored",
            unused.join(", ")
        );
    }
}

fn render(a: RenderArgs) -> Result<(), String> {
    let format = output::format_of(&a.output)?;
    output::check_writable(&a.output)?;
    animate::set_threads(a.threads)?;
    let method = match a.method.as_str() {
        "point" => Method::Point {
            spp: a.spp.unwrap_or(linesample::render::DEFAULT_SPP),
            sampler: a
                .sampler
                .as_deref()
                .unwrap_or("stratified")
                .parse()
                .map_err(|e| format!("--sampler: {e}"))?,
        },
        m => m.parse::<Method>().map_err(|e| format!("--method: {e}"))?,
    };
    note_unused_sampling(&a, method);
    let scene = load_scene(&a.scene, &a.size, &a.builtin, &a.view)?;
    let band_rows = a
        .band_rows
        .unwrap_or_else(|| linesample::render::band_rows_for(scene.width));
    let options = RenderOptions {
        method,
        seed: a.seed.unwrap_or(0),
        filter: a.filter.spec()?,
        engine: a
            .engine
            .as_deref()
            .map(str::parse::<Engine>)
            .transpose()
            .map_err(|e| e.to_string())?,
        max_pieces: a.max_pieces,
    };
    check_memory(&scene, &options, a.max_memory, a.stream, band_rows)?;
    let bar = Progress::new(scene.height as u64, a.quiet);
    let progress = |n| bar.advance(n);
    if a.stream {
        let size = (scene.width, scene.height);
        let written = linesample_io::write_streamed(&a.output, format, size, |sink| {
            linesample::render::render_bands(
                &scene,
                &options,
                band_rows,
                Some(&progress),
                |_, px| sink.write_rows(px),
            )
        });
        bar.finish();
        return written.map_err(|e| e.to_string());
    }
    let image = linesample::render(&scene, &options, Some(&progress)).map_err(|e| e.to_string())?;
    bar.finish();
    output::write_image(&image, &a.output, format)
}

/// A progress bar on stderr that appears only once a render has run for a second, and
/// never when stderr is not a terminal or with `--quiet`.
struct Progress {
    bar: indicatif::ProgressBar,
    start: Instant,
    enabled: bool,
    shown: std::sync::atomic::AtomicBool,
}

impl Progress {
    fn new(rows: u64, quiet: bool) -> Self {
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(rows),
            indicatif::ProgressDrawTarget::hidden(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} rows  {elapsed} (eta {eta})",
        ) {
            bar.set_style(style);
        }
        Progress {
            bar,
            start: Instant::now(),
            enabled: !quiet && std::io::stderr().is_terminal(),
            shown: false.into(),
        }
    }

    fn advance(&self, n: u64) {
        use std::sync::atomic::Ordering;
        self.bar.inc(n);
        if self.enabled
            && !self.shown.load(Ordering::Relaxed)
            && self.start.elapsed() > Duration::from_secs(1)
            && !self.shown.swap(true, Ordering::Relaxed)
        {
            self.bar
                .set_draw_target(indicatif::ProgressDrawTarget::stderr());
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
