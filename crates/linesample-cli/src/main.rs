//! `linesample`: render triangle scenes with line sampling and the reference methods.

mod bench;
mod output;

use clap::{Args, Parser, Subcommand};
use linesample::builtin::{self, BuiltinOptions};
use linesample::filter::{FilterKind, FilterSpec};
use linesample::{Engine, Method, RenderOptions, Scene};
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
                  they cross. Regular sampling is there for comparison.\n\n\
                  Quick start:\n  linesample render builtin:starburst -o starburst.png"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to a PNG (8-bit sRGB) or OpenEXR (linear f32) image.
    Render(RenderArgs),
    /// Print a built-in scene as JSON (edit it, then render the file).
    Scene(SceneArgs),
    /// Time every method on a fixed suite of scenes (see docs/benchmarks.md).
    Bench(bench::BenchArgs),
}

/// Options that shape a built-in scene.
#[derive(Args, Clone)]
struct BuiltinArgs {
    /// Rotation or edge direction in degrees, from +x towards +y (clockwise on screen).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    angle: f64,
    /// Sub-pixel shift in pixels (see `linesample scene --help`).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    offset: f64,
    /// Spikes (starburst), teeth (comb), square size (checker), cell size (tiles) or
    /// triangles (random).
    #[arg(long)]
    count: Option<u32>,
}

#[derive(Args)]
struct RenderArgs {
    /// A scene JSON file, or `builtin:NAME` (edge, starburst, comb, checker, tiles, random).
    scene: String,
    /// Output image; the extension picks the format: .png or .exr.
    #[arg(short, long)]
    output: PathBuf,
    /// Antialiasing method.
    #[arg(long, default_value = "line", value_parser = ["line", "regular"])]
    method: String,
    /// Engine: scanline (whole rows and columns, the fast one) or pixel (each pixel on its
    /// own, the reference); both give the same image.
    #[arg(long, default_value = "scanline", value_parser = ["scanline", "pixel"])]
    engine: String,
    /// Filter: gaussian (the paper's: sigma 0.5, radius 1), box, tent, mitchell.
    #[arg(long, default_value = "gaussian", value_parser = ["gaussian", "box", "tent", "mitchell"])]
    filter: String,
    /// Gaussian standard deviation in pixels (gaussian only).
    #[arg(long, allow_negative_numbers = true)]
    sigma: Option<f64>,
    /// Filter radius in pixels (default: gaussian 1, box 0.5, tent 1, mitchell 2).
    #[arg(long, allow_negative_numbers = true)]
    radius: Option<f64>,
    /// Override the image width.
    #[arg(long)]
    width: Option<u32>,
    /// Override the image height.
    #[arg(long)]
    height: Option<u32>,
    /// Worker threads (default: all cores). The image is identical for every count.
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
    #[command(flatten)]
    builtin: BuiltinArgs,
}

#[derive(Args)]
#[command(after_help = scene_list())]
struct SceneArgs {
    /// Built-in scene name.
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

fn scene_list() -> String {
    let mut s = String::from("Built-in scenes:\n");
    for (name, what) in builtin::BUILTINS {
        s.push_str(&format!("  {name:<10} {what}\n"));
    }
    s
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(a) => render(a),
        Command::Scene(a) => print_scene(a),
        Command::Bench(a) => bench::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn builtin_options(b: &BuiltinArgs, width: Option<u32>, height: Option<u32>) -> BuiltinOptions {
    BuiltinOptions {
        width,
        height,
        angle: b.angle,
        offset: b.offset,
        count: b.count,
    }
}

fn print_scene(a: SceneArgs) -> Result<(), String> {
    let desc = builtin::generate(&a.name, &builtin_options(&a.builtin, a.width, a.height))?;
    desc.validate()
        .map_err(|e| format!("built-in scene '{}': {e}", a.name))?;
    println!("{}", desc.to_json());
    Ok(())
}

/// Loads `builtin:NAME` or a JSON file, applying size overrides.
fn load_scene(spec: &str, a: &RenderArgs) -> Result<Scene, String> {
    if let Some(name) = spec.strip_prefix("builtin:") {
        let desc = builtin::generate(name, &builtin_options(&a.builtin, a.width, a.height))?;
        return desc
            .validate()
            .map_err(|e| format!("built-in scene '{name}': {e}"));
    }
    let text = std::fs::read_to_string(spec).map_err(|e| format!("cannot read {spec}: {e}"))?;
    let scene = Scene::from_json(&text).map_err(|e| format!("{spec}: {e}"))?;
    let (w, h) = (
        a.width.unwrap_or(scene.width),
        a.height.unwrap_or(scene.height),
    );
    scene
        .with_size(w, h)
        .map_err(|e| format!("--width/--height: {e}"))
}

fn render(a: RenderArgs) -> Result<(), String> {
    let format = output::Format::from_path(&a.output)?;
    output::check_writable(&a.output)?;
    if let Some(n) = a.threads {
        if n == 0 {
            return Err("--threads must be at least 1".into());
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| format!("cannot start {n} threads: {e}"))?;
    }
    let scene = load_scene(&a.scene, &a)?;
    let kind: FilterKind = a.filter.parse().map_err(|e| format!("--filter: {e}"))?;
    let options = RenderOptions {
        method: a.method.parse::<Method>()?,
        filter: FilterSpec {
            kind,
            sigma: a.sigma,
            radius: a.radius,
        },
        engine: a.engine.parse::<Engine>()?,
    };
    let bar = Progress::new(scene.height as u64, a.quiet);
    let image = linesample::render(&scene, &options, Some(&|n| bar.advance(n)))
        .map_err(|e| e.to_string())?;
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
