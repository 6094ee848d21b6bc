//! `linesample bench`: a fixed suite of scenes timed with every method.
//!
//! Each case is a scene at a fixed size (a built-in, or the 3D torus of [`mesh`]); each method
//! renders it once per thread count to warm up, and then the case runs `--runs` rounds
//! (default 5), each timing one render of every method with every thread count in turn (by
//! default single-threaded and with all threads: two rayon pools, never the global one); the
//! median per method and thread count is reported. Ratios between methods, and the speedup of
//! more threads over the fewest (`speedups` in the JSON), are medians of the per-round
//! ratios: on a shared machine a slow spell then slows both sides of a ratio instead of one
//! method's whole series. Each row also gives the median process CPU time of its renders
//! (`cpu`, `cpu_median_s` in the JSON; all threads together), and each ratio its CPU-time
//! ratio. On one thread it has matched the wall-clock time within 1 % on the bench machine,
//! loaded or not, so it does not take the host's contention out; on several it shows whether
//! the threads added work. Peak memory is the process's resident high-water mark (`VmHWM` in
//! `/proc/self/status`), reset before each case through `/proc/self/clear_refs` where the
//! kernel allows it, so it covers the scene, its setup and the renders of that case: with
//! several methods it is the largest of them (run one method alone for its own figure).
//!
//! **RMSE against the analytic reference.** For each case marked [`Case::rmse`] (and unless
//! `--no-rmse`), the bench first renders the case once with `Method::Analytic` on the pixel
//! engine, with the same [`RenderOptions`] defaults as the methods (the paper's Gaussian,
//! seed 0), on the largest thread pool asked for, and prints how long it took. Each timed
//! method's *last timed image* (not an extra render) is then compared with it by
//! [`metrics::rmse`] (linear light, every channel of every pixel), printed at the end of the
//! method's row and written as `rmse_vs_analytic` in the JSON (`null` where not computed).
//! The peak-memory mark is reset after the reference is rendered, so with RMSE on a case's
//! peak includes the reference image held during the timings (12 B per pixel: 48 MiB at
//! 2048²) but not the reference render itself nor the transient of building the scene; use
//! `--no-rmse` for memory figures.
//!
//! *Which cases are affordable* is a per-case flag, not a formula of the triangle count: the
//! analytic method integrates the filter exactly over every visible triangle piece in each
//! pixel's support, so its cost follows the depth complexity and the number of pieces per
//! pixel, which one count does not capture. The rule: a case gets a reference when its
//! analytic render was measured at **at most 15 s** with 2 threads in a release build on the
//! 2-core bench machine (`docs/benchmarks.md`). Measured (load average ≈ 2.7):
//! starburst-512 0.21 s, starburst-2048 2.4 s, comb-2048 1.2 s, torus1e5-512 3.8 s,
//! torus1e5-2048 13.3 s; random 10⁴ at 2048² 2.0 s (render command). Random 10⁵ at 512² took
//! 32 s, so random 10⁵ and 10⁶, the 4096² case and the scaling series (built to time cost
//! growth) are timing-only.
//!
//! The method list is [`methods`]: a name and the [`RenderOptions`] it stands for. Methods
//! added to the library join the suite by adding an entry there; [`RATIOS`] lists the ratios
//! to print when both of their methods ran.

use clap::Args;
use linesample::builtin::{self, BuiltinOptions};
use linesample::film::Image;
use linesample::{metrics, Engine, Method, RenderOptions, Scene};
use std::time::Instant;

mod mesh;

#[derive(Args)]
pub struct BenchArgs {
    /// Cases to run, comma-separated names or prefixes from the suite (default: all but the
    /// 4096² one and the scaling series). `--scenes list` prints the suite.
    #[arg(long, value_delimiter = ',')]
    scenes: Vec<String>,
    /// Methods to run, comma-separated (default: line, regular). Also: line:corrected (ours:
    /// edges placed at their distance from the pixel centre), line-pixel and
    /// regular-pixel (the per-pixel engines, slow on the large cases), point:16 and point:256
    /// (stratified supersampling), point:16:random (the random sampler) and analytic.
    #[arg(long, value_delimiter = ',')]
    methods: Vec<String>,
    /// Timed runs per measurement, after one warm-up (median reported).
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Thread counts to measure, comma-separated; 0 means all cores (default: 1,0).
    #[arg(long, value_delimiter = ',', default_values_t = [1usize, 0])]
    threads: Vec<usize>,
    /// Also write the results as JSON to this file.
    #[arg(long)]
    json: Option<std::path::PathBuf>,
    /// Skip the analytic reference and the RMSE column (timing-only runs). By default each
    /// case whose analytic render is affordable (measured at ≤ 15 s on 2 threads, release
    /// build: Fig. 5/6 and the torus at 512² and 2048², random 10³ and 10⁴; `--scenes list`
    /// marks them) is rendered once with `analytic` (pixel engine, default filter and seed)
    /// on the largest thread pool, and each method's last timed image is compared with it.
    #[arg(long)]
    no_rmse: bool,
}

/// One case of the suite.
pub struct Case {
    /// Name shown and selected with `--scenes`.
    pub name: String,
    /// What it renders.
    pub source: Source,
    /// In the default selection.
    pub default: bool,
    /// The analytic reference is affordable: each method's RMSE against it is reported
    /// (unless `--no-rmse`). See the module doc for the rule.
    pub rmse: bool,
}

/// Where a case's scene comes from.
pub enum Source {
    /// A built-in scene and its options (size, count).
    Builtin(&'static str, BuiltinOptions),
    /// The torus of [`mesh`] at `width × height` with `major × minor` quads.
    Torus {
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// Segments around the axis.
        major: u32,
        /// Segments around the tube.
        minor: u32,
    },
}

impl Case {
    /// The scene, validated.
    pub fn scene(&self) -> Result<Scene, String> {
        let desc = match &self.source {
            Source::Builtin(name, options) => builtin::generate(name, options)?,
            Source::Torus {
                width,
                height,
                major,
                minor,
            } => mesh::torus(*width, *height, *major, *minor),
        };
        desc.validate().map_err(|e| format!("{}: {e}", self.name))
    }
}

/// The fixed suite: the paper's Fig. 5 and Fig. 6 scenes, random thin triangles, a 3D mesh.
pub fn suite() -> Vec<Case> {
    let mut cases = vec![];
    let sized = |w: u32, count: Option<u32>| BuiltinOptions {
        width: Some(w),
        height: Some(w),
        count,
        ..Default::default()
    };
    let builtin = |name: String, scene, options, default, rmse| Case {
        name,
        source: Source::Builtin(scene, options),
        default,
        rmse,
    };
    for size in [512, 2048] {
        for scene in ["starburst", "comb"] {
            let name = format!("{scene}-{size}");
            cases.push(builtin(name, scene, sized(size, None), true, true));
        }
    }
    for size in [512, 2048] {
        for count in [1_000u32, 10_000, 100_000, 1_000_000] {
            let name = format!("random{}-{size}", count_name(count));
            let rmse = count <= RMSE_MAX_RANDOM;
            cases.push(builtin(
                name,
                "random",
                sized(size, Some(count)),
                true,
                rmse,
            ));
        }
    }
    for size in [512, 2048] {
        cases.push(Case {
            name: format!("torus1e5-{size}"),
            source: Source::Torus {
                width: size,
                height: size,
                major: mesh::MAJOR,
                minor: mesh::MINOR,
            },
            default: true,
            rmse: true,
        });
    }
    let random = sized(4096, Some(1_000_000));
    cases.push(builtin(
        "random1e6-4096".into(),
        "random",
        random,
        false,
        false,
    ));
    // Scaling series (not in the default selection), each doubling one quantity: pixels
    // (Fig. 5 at 256² … 2048²), triangles (random at 1024², 12.5k … 200k), and edge
    // crossings per line at a fixed image and coverage pattern (the comb's tooth count).
    // Timing only: no reference.
    for size in [256u32, 512, 1024, 2048] {
        let name = format!("scale-pixels-{size}");
        cases.push(builtin(name, "starburst", sized(size, None), false, false));
    }
    for count in [12_500u32, 25_000, 50_000, 100_000, 200_000] {
        let name = format!("scale-tris-{count}");
        cases.push(builtin(
            name,
            "random",
            sized(1024, Some(count)),
            false,
            false,
        ));
    }
    for count in [128u32, 256, 512, 1024, 2023] {
        let options = BuiltinOptions {
            width: Some(2048),
            height: Some(512),
            count: Some(count),
            ..Default::default()
        };
        let name = format!("scale-crossings-{count}");
        cases.push(builtin(name, "comb", options, false, false));
    }
    cases
}

/// Largest random-triangle count with a reference (module doc: 10⁵ at 512² took 32 s).
const RMSE_MAX_RANDOM: u32 = 10_000;

fn count_name(n: u32) -> String {
    format!("1e{}", (n as f64).log10().round() as u32)
}

/// A method of the bench: a name and what it renders with.
pub struct MethodSpec {
    /// Name in tables and `--methods`.
    pub name: &'static str,
    /// Render options.
    pub options: RenderOptions,
    /// In the default selection.
    pub default: bool,
}

/// Every method the bench knows. Add new methods here.
pub fn methods() -> Vec<MethodSpec> {
    let with = |method, engine| RenderOptions {
        method,
        engine,
        ..Default::default()
    };
    vec![
        MethodSpec {
            name: "line",
            options: with(Method::Line, Some(Engine::Scanline)),
            default: true,
        },
        MethodSpec {
            name: "regular",
            options: with(Method::Regular, Some(Engine::Scanline)),
            default: true,
        },
        // Ours: the paper's method with every image edge placed at its distance from the
        // pixel centre (exact for straight edges); opt-in, so that the default suite stays
        // the paper's comparison.
        MethodSpec {
            name: "line:corrected",
            options: with(Method::LineCorrected, Some(Engine::Scanline)),
            default: false,
        },
        MethodSpec {
            name: "line-pixel",
            options: with(Method::Line, Some(Engine::Pixel)),
            default: false,
        },
        MethodSpec {
            name: "regular-pixel",
            options: with(Method::Regular, Some(Engine::Pixel)),
            default: false,
        },
        // Supersampling and the exact reference: opt-in (`--methods`), since point:256 and
        // analytic take minutes at 2048² on the large scenes.
        MethodSpec {
            name: "point:16",
            options: with(
                Method::Point {
                    spp: 16,
                    sampler: linesample::sample::stratified::Sampler::Stratified,
                },
                Some(Engine::Bands),
            ),
            default: false,
        },
        // The paper's Fig. 5 and 6 compare with "stochastic supersampling": the random
        // sampler, beside the stratified default.
        MethodSpec {
            name: "point:16:random",
            options: with(
                Method::Point {
                    spp: 16,
                    sampler: linesample::sample::stratified::Sampler::Random,
                },
                Some(Engine::Bands),
            ),
            default: false,
        },
        MethodSpec {
            name: "point:256",
            options: with(
                Method::Point {
                    spp: 256,
                    sampler: linesample::sample::stratified::Sampler::Stratified,
                },
                Some(Engine::Bands),
            ),
            default: false,
        },
        MethodSpec {
            name: "analytic",
            options: with(Method::Analytic, Some(Engine::Pixel)),
            default: false,
        },
    ]
}

/// Ratios `a / b` of median times printed when both methods ran.
pub const RATIOS: [(&str, &str); 6] = [
    ("line", "regular"),
    ("line:corrected", "regular"),
    ("line-pixel", "line"),
    ("point:16", "line"),
    ("point:16:random", "line"),
    ("point:256", "line"),
];

/// One measurement.
struct Row {
    /// Process CPU time of each timed run, in round order (empty where not available).
    cpu_times: Vec<f64>,
    /// Their median.
    cpu_median_s: Option<f64>,
    /// The timed runs, in round order.
    times: Vec<f64>,
    case: String,
    triangles: usize,
    pixels: u64,
    threads: usize,
    method: &'static str,
    median_s: f64,
    min_s: f64,
    max_s: f64,
    peak_mib: Option<f64>,
    /// RMSE of the last timed image against the analytic reference, where computed.
    rmse: Option<f64>,
}

/// When and how the analytic reference of one case was rendered (its image lives only while
/// its case runs).
struct Reference {
    case: String,
    threads: usize,
    seconds: f64,
}

/// Runs the bench.
pub fn run(a: BenchArgs) -> Result<(), String> {
    let suite = suite();
    if a.scenes.iter().any(|s| s == "list") {
        for c in &suite {
            let r = if c.rmse { "  [rmse vs analytic]" } else { "" };
            let d = if c.default {
                ""
            } else {
                "  (not in the default selection)"
            };
            println!("{}{r}{d}", c.name);
        }
        return Ok(());
    }
    if a.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    let cases: Vec<&Case> = if a.scenes.is_empty() {
        suite.iter().filter(|c| c.default).collect()
    } else {
        let mut v = vec![];
        for s in &a.scenes {
            let hits: Vec<&Case> = suite
                .iter()
                .filter(|c| c.name.starts_with(s.as_str()))
                .collect();
            if hits.is_empty() {
                return Err(format!("--scenes: no case named '{s}' (see --scenes list)"));
            }
            v.extend(hits);
        }
        v
    };
    let all = methods();
    let chosen: Vec<&MethodSpec> = if a.methods.is_empty() {
        all.iter().filter(|m| m.default).collect()
    } else {
        let mut v = vec![];
        for name in &a.methods {
            let m = all.iter().find(|m| m.name == name).ok_or_else(|| {
                let names: Vec<&str> = all.iter().map(|m| m.name).collect();
                format!(
                    "--methods: unknown method '{name}' (expected one of: {})",
                    names.join(", ")
                )
            })?;
            v.push(m);
        }
        v
    };
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut pools = vec![];
    for &t in &a.threads {
        let n = if t == 0 { cores } else { t };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| format!("cannot start {n} threads: {e}"))?;
        pools.push((n, pool));
    }
    println!(
        "# linesample bench: median of {} rounds after a warm-up, seconds; each round runs every method with every thread count; ratios are medians of per-round ratios; {cores} cores",
        a.runs
    );
    let mut rows = vec![];
    let mut speedups = vec![];
    let mut references = vec![];
    let largest = pools.iter().max_by_key(|(n, _)| *n);
    for case in cases {
        reset_peak();
        let scene = case.scene()?;
        let pixels = scene.width as u64 * scene.height as u64;
        let reference = match largest {
            Some((n, pool)) if case.rmse && !a.no_rmse => {
                let (r, image) = pool.install(|| reference(case, &scene, *n))?;
                println!(
                    "{:<18} analytic reference: {:.3} s on {n} thr",
                    case.name, r.seconds
                );
                references.push(r);
                // The peak of the timed renders, with the reference image held.
                reset_peak();
                Some(image)
            }
            _ => None,
        };
        // Every method with every thread count is timed in each round, so that a slow spell
        // of the (shared) machine slows all of them alike; ratios and speedups are medians of
        // per-round ratios.
        let (times, cpu, rmses) = time_rounds(&scene, &chosen, &pools, a.runs, reference.as_ref())
            .map_err(|e| format!("{}: {e}", case.name))?;
        drop(reference);
        let mut case_rows = vec![];
        for (((m, per_pool), cpu_per_pool), rmse) in chosen.iter().zip(times).zip(cpu).zip(rmses) {
            speedups.extend(paired_speedups(&case.name, m.name, &pools, &per_pool));
            for (((n, _), t), c) in pools.iter().zip(per_pool).zip(cpu_per_pool) {
                let mut row = summarize(case, &scene, pixels, *n, m.name, t);
                row.rmse = rmse;
                row.cpu_median_s = (!c.is_empty()).then(|| median(c.clone()));
                row.cpu_times = c;
                case_rows.push(row);
            }
        }
        for (n, _) in &pools {
            for row in case_rows.iter().filter(|r| r.threads == *n) {
                print_row(row);
            }
            print_ratios(&case_rows, &case.name, *n);
        }
        for s in speedups.iter().filter(|s| s.case == case.name) {
            println!(
                "{:<18} {} thr over {} thr  {:<14} {:.2}x  (median of {} paired rounds)",
                s.case, s.threads, s.base, s.method, s.median, s.rounds
            );
        }
        rows.extend(case_rows);
    }
    if let Some(path) = &a.json {
        write_json(path, &rows, &speedups, &references, a.runs, cores)?;
    }
    Ok(())
}

/// The speedup of one thread count over the smallest, from interleaved rounds.
struct Speedup {
    case: String,
    method: &'static str,
    base: usize,
    threads: usize,
    /// Median over rounds of `time(base) / time(threads)`.
    median: f64,
    rounds: usize,
}

/// For each pool but the one with the fewest threads, the median over rounds of the ratio of
/// the fewest threads' time to its time, round by round.
fn paired_speedups(
    case: &str,
    method: &'static str,
    pools: &[(usize, rayon::ThreadPool)],
    times: &[Vec<f64>],
) -> Vec<Speedup> {
    let Some(base) = (0..pools.len()).min_by_key(|&k| pools[k].0) else {
        return vec![];
    };
    (0..pools.len())
        .filter(|&k| pools[k].0 != pools[base].0)
        .map(|k| Speedup {
            case: case.to_string(),
            method,
            base: pools[base].0,
            threads: pools[k].0,
            median: paired_median(&times[base], &times[k]),
            rounds: times[k].len(),
        })
        .collect()
}

/// The median over rounds of `x[round] / y[round]`.
fn paired_median(x: &[f64], y: &[f64]) -> f64 {
    median(x.iter().zip(y).map(|(x, y)| x / y).collect())
}

/// The median of `v` (not empty).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Renders the analytic reference of `case` (same filter and seed defaults as the methods).
fn reference(case: &Case, scene: &Scene, threads: usize) -> Result<(Reference, Image), String> {
    let options = RenderOptions {
        method: Method::Analytic,
        engine: Some(Engine::Pixel),
        ..Default::default()
    };
    let start = Instant::now();
    let image = linesample::render(scene, &options, None)
        .map_err(|e| format!("{}: analytic reference: {e}", case.name))?;
    let r = Reference {
        case: case.name.clone(),
        threads,
        seconds: start.elapsed().as_secs_f64(),
    };
    Ok((r, image))
}

/// One warm-up of every method on every pool, then `runs` rounds, each timing one render of
/// every method on every pool in turn (the methods' order turning by one each round).
/// Returns the wall-clock and the process CPU times per method and pool, in round order (the
/// CPU times empty where the platform gives none), and per method the RMSE of its last timed
/// image against `reference`, if given (every pool's image is the same: output does not
/// depend on the thread count).
#[allow(clippy::type_complexity)]
fn time_rounds(
    scene: &Scene,
    methods: &[&MethodSpec],
    pools: &[(usize, rayon::ThreadPool)],
    runs: usize,
    reference: Option<&Image>,
) -> Result<(Vec<Vec<Vec<f64>>>, Vec<Vec<Vec<f64>>>, Vec<Option<f64>>), String> {
    let render = |m: &MethodSpec, pool: &rayon::ThreadPool| {
        pool.install(|| linesample::render(scene, &m.options, None))
            .map_err(|e| format!("{}: {e}", m.name))
    };
    for m in methods {
        for (_, pool) in pools {
            drop(render(m, pool)?);
        }
    }
    let mut times = vec![vec![Vec::with_capacity(runs); pools.len()]; methods.len()];
    let mut cpu = times.clone();
    let mut rmses = vec![None; methods.len()];
    for round in 0..runs {
        // The order turns by one method a round, so that no method always follows the same
        // one (a fast render timed right after a slow, memory-hungry one ran measurably
        // slower: line/regular 1.88 instead of 1.56 on Fig. 5 at 2048²).
        let order = (0..methods.len()).map(|i| (i + round) % methods.len());
        for i in order {
            let m = methods[i];
            for (k, (_, pool)) in pools.iter().enumerate() {
                // Each image is freed before the next render starts, as in a plain loop.
                let cpu_start = cpu_time::ProcessTime::try_now().ok();
                let start = Instant::now();
                let image = std::hint::black_box(render(m, pool)?);
                times[i][k].push(start.elapsed().as_secs_f64());
                if let Some(Ok(c)) = cpu_start.map(|c| c.try_elapsed()) {
                    cpu[i][k].push(c.as_secs_f64());
                }
                if let (Some(r), true) = (reference, round + 1 == runs && k + 1 == pools.len()) {
                    let e =
                        metrics::rmse(&image, r).map_err(|e| format!("rmse of {}: {e}", m.name))?;
                    rmses[i] = Some(e);
                }
            }
        }
    }
    Ok((times, cpu, rmses))
}

fn summarize(
    case: &Case,
    scene: &Scene,
    pixels: u64,
    threads: usize,
    method: &'static str,
    times: Vec<f64>,
) -> Row {
    let min_s = times.iter().copied().fold(f64::INFINITY, f64::min);
    let max_s = times.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    Row {
        median_s: median(times.clone()),
        times,
        cpu_times: Vec::new(),
        cpu_median_s: None,
        case: case.name.clone(),
        triangles: scene.triangles.len(),
        pixels,
        threads,
        method,
        min_s,
        max_s,
        peak_mib: peak_mib(),
        rmse: None,
    }
}

fn print_row(r: &Row) {
    let mem = r
        .peak_mib
        .map_or("?".to_string(), |m| format!("{m:.0} MiB"));
    let rmse = r.rmse.map_or(String::new(), |e| format!("  rmse {e:.6}"));
    let cpu = r
        .cpu_median_s
        .map_or(String::new(), |c| format!("  cpu {c:.4} s"));
    println!(
        "{:<18} {:>8} tris  {} thr  {:<14} {:>9.4} s  (min {:.4}, max {:.4})  {:>7.1} Mpx/s  peak {mem}{cpu}{rmse}",
        r.case,
        r.triangles,
        r.threads,
        r.method,
        r.median_s,
        r.min_s,
        r.max_s,
        r.pixels as f64 / r.median_s / 1e6,
    );
}

/// Prints the [`RATIOS`] whose methods both ran: medians of the per-round ratios.
fn print_ratios(rows: &[Row], case: &str, threads: usize) {
    let row = |m: &str| {
        rows.iter()
            .find(|r| r.case == case && r.threads == threads && r.method == m)
    };
    for (a, b) in RATIOS {
        if let (Some(x), Some(y)) = (row(a), row(b)) {
            let ratio = paired_median(&x.times, &y.times);
            let complete = |r: &Row| r.cpu_times.len() == r.times.len();
            let cpu = if complete(x) && complete(y) {
                format!(
                    "  (cpu time {:.2})",
                    paired_median(&x.cpu_times, &y.cpu_times)
                )
            } else {
                String::new()
            };
            println!("{:<18} {threads} thr  {a}/{b} = {ratio:.2}{cpu}", case);
        }
    }
}

/// Resets the resident-set high-water mark (Linux ≥ 4.0); silently does nothing elsewhere.
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// `VmHWM` in MiB, if the system reports it.
fn peak_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

fn write_json(
    path: &std::path::Path,
    rows: &[Row],
    speedups: &[Speedup],
    references: &[Reference],
    runs: usize,
    cores: usize,
) -> Result<(), String> {
    let speedups: Vec<serde_json::Value> = speedups
        .iter()
        .map(|s| {
            serde_json::json!({
                "case": s.case, "method": s.method, "base_threads": s.base,
                "threads": s.threads, "median_speedup": s.median, "rounds": s.rounds,
            })
        })
        .collect();
    let results: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            serde_json::json!({
                "case": r.case,
                "triangles": r.triangles,
                "pixels": r.pixels,
                "threads": r.threads,
                "method": r.method,
                "median_s": r.median_s,
                "cpu_median_s": r.cpu_median_s,
                "min_s": r.min_s,
                "max_s": r.max_s,
                "peak_mib": r.peak_mib,
                "rmse_vs_analytic": r.rmse,
            })
        })
        .collect();
    let references: Vec<serde_json::Value> = references
        .iter()
        .map(|r| serde_json::json!({ "case": r.case, "threads": r.threads, "seconds": r.seconds }))
        .collect();
    let doc = serde_json::json!({
        "runs": runs,
        "cores": cores,
        "results": results,
        "speedups": speedups,
        "references": references,
    });
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))
}
