//! `linesample bench`: a fixed suite of scenes timed with every method.
//!
//! Each case is a built-in scene at a fixed size; each method renders it once to warm up and
//! then `--runs` times (default 5), and the median is reported, single-threaded and with all
//! threads (two rayon pools, never the global one). Ratios between methods are taken within
//! one run of the bench, so machine noise affects both sides alike. Peak memory is the
//! process's resident high-water mark (`VmHWM` in `/proc/self/status`), reset before each
//! case through `/proc/self/clear_refs` where the kernel allows it, so it covers the scene,
//! its setup and the render of that case.
//!
//! The method list is [`methods`]: a name and the [`RenderOptions`] it stands for. Methods
//! added to the library (point sampling, the analytic reference) join the suite by adding an
//! entry there; [`RATIOS`] lists the ratios to print when both of their methods ran.

use clap::Args;
use linesample::builtin::{self, BuiltinOptions};
use linesample::{Engine, Method, RenderOptions, Scene};
use std::time::Instant;

#[derive(Args)]
pub struct BenchArgs {
    /// Cases to run, comma-separated names or prefixes from the suite (default: all but the
    /// 4096² one). `--scenes list` prints the suite.
    #[arg(long, value_delimiter = ',')]
    scenes: Vec<String>,
    /// Methods to run, comma-separated (default: line, regular; line-pixel is the per-pixel
    /// engine, slow on the large cases).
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
}

/// One case of the suite.
pub struct Case {
    /// Name shown and selected with `--scenes`.
    pub name: String,
    /// Built-in scene.
    pub scene: &'static str,
    /// Its options (size, count).
    pub options: BuiltinOptions,
    /// In the default selection.
    pub default: bool,
}

/// The fixed suite: the paper's Fig. 5 and Fig. 6 scenes and random thin triangles.
pub fn suite() -> Vec<Case> {
    let mut cases = vec![];
    let sized = |w: u32, count: Option<u32>| BuiltinOptions {
        width: Some(w),
        height: Some(w),
        count,
        ..Default::default()
    };
    for size in [512, 2048] {
        for scene in ["starburst", "comb"] {
            cases.push(Case {
                name: format!("{scene}-{size}"),
                scene,
                options: sized(size, None),
                default: true,
            });
        }
    }
    for size in [512, 2048] {
        for count in [1_000u32, 10_000, 100_000, 1_000_000] {
            cases.push(Case {
                name: format!("random{}-{size}", count_name(count)),
                scene: "random",
                options: sized(size, Some(count)),
                default: true,
            });
        }
    }
    cases.push(Case {
        name: "random1e6-4096".into(),
        scene: "random",
        options: sized(4096, Some(1_000_000)),
        default: false,
    });
    // Scaling series (not in the default selection), each doubling one quantity: pixels
    // (Fig. 5 at 256² … 2048²), triangles (random at 1024², 12.5k … 200k), and edge
    // crossings per line at a fixed image and coverage pattern (the comb's tooth count).
    for size in [256u32, 512, 1024, 2048] {
        cases.push(Case {
            name: format!("scale-pixels-{size}"),
            scene: "starburst",
            options: sized(size, None),
            default: false,
        });
    }
    for count in [12_500u32, 25_000, 50_000, 100_000, 200_000] {
        cases.push(Case {
            name: format!("scale-tris-{count}"),
            scene: "random",
            options: sized(1024, Some(count)),
            default: false,
        });
    }
    for count in [128u32, 256, 512, 1024, 2023] {
        cases.push(Case {
            name: format!("scale-crossings-{count}"),
            scene: "comb",
            options: BuiltinOptions {
                width: Some(2048),
                height: Some(512),
                count: Some(count),
                ..Default::default()
            },
            default: false,
        });
    }
    cases
}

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
            options: with(Method::Line, Engine::Scanline),
            default: true,
        },
        MethodSpec {
            name: "regular",
            options: with(Method::Regular, Engine::Scanline),
            default: true,
        },
        MethodSpec {
            name: "line-pixel",
            options: with(Method::Line, Engine::Pixel),
            default: false,
        },
        MethodSpec {
            name: "regular-pixel",
            options: with(Method::Regular, Engine::Pixel),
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
                Engine::Pixel,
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
                Engine::Pixel,
            ),
            default: false,
        },
        MethodSpec {
            name: "analytic",
            options: with(Method::Analytic, Engine::Pixel),
            default: false,
        },
    ]
}

/// Ratios `a / b` of median times printed when both methods ran.
pub const RATIOS: [(&str, &str); 4] = [
    ("line", "regular"),
    ("line-pixel", "line"),
    ("point:16", "line"),
    ("point:256", "line"),
];

/// One measurement.
struct Row {
    case: String,
    triangles: usize,
    pixels: u64,
    threads: usize,
    method: &'static str,
    median_s: f64,
    min_s: f64,
    max_s: f64,
    peak_mib: Option<f64>,
}

/// Runs the bench.
pub fn run(a: BenchArgs) -> Result<(), String> {
    let suite = suite();
    if a.scenes.iter().any(|s| s == "list") {
        for c in &suite {
            let d = if c.default {
                ""
            } else {
                "  (not in the default selection)"
            };
            println!("{}{d}", c.name);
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
        "# linesample bench: median of {} runs after a warm-up, seconds; {cores} cores",
        a.runs
    );
    let mut rows = vec![];
    for case in cases {
        reset_peak();
        let scene: Scene = builtin::generate(case.scene, &case.options)?
            .validate()
            .map_err(|e| format!("{}: {e}", case.name))?;
        let pixels = scene.width as u64 * scene.height as u64;
        for (n, pool) in &pools {
            for m in &chosen {
                let times = pool.install(|| time_runs(&scene, &m.options, a.runs))?;
                let row = summarize(case, &scene, pixels, *n, m.name, times);
                print_row(&row);
                rows.push(row);
            }
            print_ratios(&rows, &case.name, *n);
        }
    }
    if let Some(path) = &a.json {
        write_json(path, &rows, a.runs, cores)?;
    }
    Ok(())
}

fn time_runs(scene: &Scene, options: &RenderOptions, runs: usize) -> Result<Vec<f64>, String> {
    linesample::render(scene, options, None).map_err(|e| e.to_string())?;
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let start = Instant::now();
        let image = linesample::render(scene, options, None).map_err(|e| e.to_string())?;
        times.push(start.elapsed().as_secs_f64());
        std::hint::black_box(image);
    }
    Ok(times)
}

fn summarize(
    case: &Case,
    scene: &Scene,
    pixels: u64,
    threads: usize,
    method: &'static str,
    mut t: Vec<f64>,
) -> Row {
    t.sort_by(f64::total_cmp);
    let median = if t.len() % 2 == 1 {
        t[t.len() / 2]
    } else {
        0.5 * (t[t.len() / 2 - 1] + t[t.len() / 2])
    };
    Row {
        case: case.name.clone(),
        triangles: scene.triangles.len(),
        pixels,
        threads,
        method,
        median_s: median,
        min_s: t[0],
        max_s: t[t.len() - 1],
        peak_mib: peak_mib(),
    }
}

fn print_row(r: &Row) {
    let mem = r
        .peak_mib
        .map_or("?".to_string(), |m| format!("{m:.0} MiB"));
    println!(
        "{:<18} {:>8} tris  {} thr  {:<14} {:>9.4} s  (min {:.4}, max {:.4})  {:>7.1} Mpx/s  peak {mem}",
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

fn print_ratios(rows: &[Row], case: &str, threads: usize) {
    let t = |m: &str| {
        rows.iter()
            .find(|r| r.case == case && r.threads == threads && r.method == m)
            .map(|r| r.median_s)
    };
    for (a, b) in RATIOS {
        if let (Some(x), Some(y)) = (t(a), t(b)) {
            println!("{:<18} {threads} thr  {a}/{b} = {:.2}", case, x / y);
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
    runs: usize,
    cores: usize,
) -> Result<(), String> {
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
                "min_s": r.min_s,
                "max_s": r.max_s,
                "peak_mib": r.peak_mib,
            })
        })
        .collect();
    let doc = serde_json::json!({ "runs": runs, "cores": cores, "results": results });
    let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))
}
