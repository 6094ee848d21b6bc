//! `linesample bench`: a fixed suite of scenes timed with every method.
//!
//! The suite, its methods and the measurements are [`linesample_bench`]'s ([`suite`],
//! [`timing`]); this module runs them and prints and writes the results.
//!
//! Each case is a scene at a fixed size (a built-in, or the 3D torus of
//! [`linesample_bench::torus`]); each method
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
//! **RMSE against the analytic reference.** For each case marked [`suite::Case::rmse`] (and unless
//! `--no-rmse`), the bench first renders the case once with `Method::Analytic` on the pixel
//! engine, with the same [`linesample::RenderOptions`] defaults as the methods (the paper's Gaussian,
//! seed 0), on the largest thread pool asked for, and prints how long it took. Each timed
//! method's *last timed image* (not an extra render) is then compared with it by
//! [`linesample::metrics::rmse`] (linear light, every channel of every pixel), printed at the end of the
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
//! The method list is [`suite::methods`]: a name and the [`linesample::RenderOptions`] it stands for.
//! Methods added to the library join the suite by adding an entry there; [`RATIOS`] lists the
//! ratios to print when both of their methods ran.

use clap::Args;
use linesample_bench::suite::{self, RATIOS};
use linesample_bench::timing::{self, Reference, Row, Speedup};

#[derive(Args)]
pub struct BenchArgs {
    /// Cases to run, comma-separated names or prefixes from the suite (default: all but the
    /// dense 1024² ones, the 4096² one and the scaling series). `--scenes list` prints the
    /// suite.
    #[arg(long, value_delimiter = ',')]
    scenes: Vec<String>,
    /// Methods to run, comma-separated (default: line, regular). Also: line:corrected (ours:
    /// edges placed at their distance from the pixel centre), line:hybrid (line:corrected
    /// with the exact integral at vertices and crossings), line-pixel and regular-pixel (the
    /// per-pixel engines, slow on the large cases), point:16, point:64 and point:256
    /// (stratified supersampling), point:16:random (the random sampler), point:16:grid (the
    /// fast supersampler: an ordered grid by sub-scanlines), point:16:grid-bands (the same
    /// pattern through the bands engine: the same image, the slow way) and analytic.
    #[arg(long, value_delimiter = ',')]
    methods: Vec<String>,
    /// Timed runs per measurement, after one warm-up (median reported).
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Thread counts to measure, comma-separated; 0 means all cores.
    #[arg(long, value_delimiter = ',', default_value = "1,0")]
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

/// Runs the bench.
pub fn run(a: BenchArgs) -> Result<(), String> {
    let suite = suite::suite();
    if a.scenes.iter().any(|s| s == "list") {
        for c in &suite {
            let r = if c.rmse { "  [rmse vs analytic]" } else { "" };
            let d = if c.default {
                ""
            } else {
                "  (not in the default selection)"
            };
            outln!("{}{r}{d}", c.name);
        }
        return Ok(());
    }
    // The JSON's folder is checked before the run, not after minutes of it.
    if let Some(path) = &a.json {
        crate::output::check_writable(path).map_err(|e| format!("--json: {e}"))?;
    }
    if a.runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    let cases = suite::select_cases(&suite, &a.scenes).map_err(|e| e.to_string())?;
    let all = suite::methods();
    let chosen = suite::select_methods(&all, &a.methods).map_err(|e| e.to_string())?;
    let cores = timing::cores();
    let pools = timing::thread_pools(&a.threads, cores).map_err(|e| e.to_string())?;
    let threads: Vec<usize> = pools.iter().map(|(n, _)| *n).collect();
    outln!(
        "# linesample bench: median of {} rounds after a warm-up, seconds; each round runs every method with every thread count; ratios are medians of per-round ratios; {cores} cores",
        a.runs
    );
    let mut rows = vec![];
    let mut speedups = vec![];
    let mut references = vec![];
    let largest = pools.iter().max_by_key(|(n, _)| *n);
    for case in cases {
        timing::reset_peak();
        let scene = case.scene().map_err(|e| e.to_string())?;
        let reference = match largest {
            Some((n, pool)) if case.rmse && !a.no_rmse => {
                let (r, image) = pool
                    .install(|| timing::render_reference(case, &scene, *n))
                    .map_err(|e| e.to_string())?;
                outln!(
                    "{:<18} analytic reference: {:.3} s on {n} thr",
                    case.name,
                    r.seconds
                );
                references.push(r);
                // The peak of the timed renders, with the reference image held.
                timing::reset_peak();
                Some(image)
            }
            _ => None,
        };
        // Every method with every thread count is timed in each round, so that a slow spell
        // of the (shared) machine slows all of them alike; ratios and speedups are medians of
        // per-round ratios.
        let t = timing::time_rounds(&scene, &chosen, &pools, a.runs, reference.as_ref())
            .map_err(|e| format!("{}: {e}", case.name))?;
        drop(reference);
        let mut case_rows = vec![];
        for (((m, per_pool), cpu_per_pool), rmse) in
            chosen.iter().zip(t.wall).zip(t.cpu).zip(t.rmse)
        {
            speedups.extend(timing::paired_speedups(
                &case.name, m.name, &threads, &per_pool,
            ));
            for ((n, times), c) in threads.iter().zip(per_pool).zip(cpu_per_pool) {
                let mut row = Row::new(case, &scene, *n, m.name, times).with_cpu(c);
                row.rmse = rmse;
                case_rows.push(row);
            }
        }
        for n in &threads {
            for row in case_rows.iter().filter(|r| r.threads == *n) {
                print_row(row);
            }
            print_ratios(&case_rows, &case.name, *n);
        }
        for s in speedups.iter().filter(|s| s.case == case.name) {
            outln!(
                "{:<18} {} thr over {} thr  {:<14} {:.2}x  (median of {} paired rounds)",
                s.case,
                s.threads,
                s.base,
                s.method,
                s.median,
                s.rounds
            );
        }
        rows.extend(case_rows);
    }
    if let Some(path) = &a.json {
        write_json(path, &rows, &speedups, &references, a.runs, cores)?;
    }
    Ok(())
}

fn print_row(r: &Row) {
    let mem = r
        .peak_mib
        .map_or("?".to_string(), |m| format!("{m:.0} MiB"));
    let rmse = r.rmse.map_or(String::new(), |e| format!("  rmse {e:.6}"));
    let cpu = r
        .cpu_median_s
        .map_or(String::new(), |c| format!("  cpu {c:.4} s"));
    outln!(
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
    for (a, b) in RATIOS {
        if let Some(r) = timing::ratio(rows, case, threads, a, b) {
            let cpu = r
                .cpu
                .map_or(String::new(), |c| format!("  (cpu time {c:.2})"));
            outln!("{:<18} {threads} thr  {a}/{b} = {:.2}{cpu}", case, r.wall);
        }
    }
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
