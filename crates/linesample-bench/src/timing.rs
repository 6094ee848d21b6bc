//! The bench's measurements: interleaved timing rounds ([`time_rounds`]), medians and paired
//! ratios ([`median`], [`paired_median`], [`paired_speedups`]), the analytic reference
//! ([`render_reference`]) and peak memory ([`reset_peak`], [`peak_mib`]).
//!
//! Each method renders once per thread pool to warm up; then `runs` rounds each time one
//! render of every method with every pool in turn, the methods' order turning by one each
//! round. Ratios between methods, and the speedup of more threads over the fewest, are
//! medians of the per-round ratios: on a shared machine a slow spell then slows both sides
//! of a ratio instead of one method's whole series. Each render's process CPU time (all
//! threads together) is recorded beside its wall time where the platform gives it.
//!
//! **RMSE against the analytic reference.** With a reference image, each method's *last
//! timed image* (not an extra render) is compared with it by [`metrics::rmse`] (linear
//! light, every channel of every pixel). The reference is rendered with `Method::Analytic`
//! on the pixel engine with the same [`RenderOptions`] defaults as the methods (the paper's
//! Gaussian, seed 0).
//!
//! Peak memory is the process's resident high-water mark (`VmHWM` in `/proc/self/status`),
//! reset through `/proc/self/clear_refs` where the kernel allows it.

use crate::suite::{Case, MethodSpec};
use crate::BenchError;
use linesample::film::Image;
use linesample::{metrics, Engine, Method, RenderOptions, Scene};
use std::time::Instant;

/// A rayon pool and its thread count.
pub type Pool = (usize, rayon::ThreadPool);

/// The number of cores (at least 1).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// One pool per entry of `threads`, in order; 0 means `cores` threads.
pub fn thread_pools(threads: &[usize], cores: usize) -> Result<Vec<Pool>, BenchError> {
    threads
        .iter()
        .map(|&t| {
            let n = if t == 0 { cores } else { t };
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map(|pool| (n, pool))
                .map_err(|e| BenchError::Threads {
                    threads: n,
                    message: e.to_string(),
                })
        })
        .collect()
}

/// What [`time_rounds`] measured.
#[derive(Clone, Debug, PartialEq)]
pub struct Timings {
    /// Wall-clock seconds per method, per pool, in round order.
    pub wall: Vec<Vec<Vec<f64>>>,
    /// Process CPU seconds per method, per pool, in round order (empty where the platform
    /// gives none).
    pub cpu: Vec<Vec<Vec<f64>>>,
    /// Per method, the RMSE of its last timed image against the reference, if one was given.
    pub rmse: Vec<Option<f64>>,
}

/// One warm-up of every method on every pool, then `runs` rounds, each timing one render of
/// every method on every pool in turn (the methods' order turning by one each round). Every
/// pool's image is the same (output does not depend on the thread count), so the RMSE is
/// taken of the last image of the last round.
pub fn time_rounds(
    scene: &Scene,
    methods: &[&MethodSpec],
    pools: &[Pool],
    runs: usize,
    reference: Option<&Image>,
) -> Result<Timings, BenchError> {
    let render = |m: &MethodSpec, pool: &rayon::ThreadPool| {
        pool.install(|| linesample::render(scene, &m.options, None))
            .map_err(|source| BenchError::Render {
                method: m.name.to_string(),
                source,
            })
    };
    for m in methods {
        for (_, pool) in pools {
            drop(render(m, pool)?);
        }
    }
    let mut wall = vec![vec![Vec::with_capacity(runs); pools.len()]; methods.len()];
    let mut cpu = wall.clone();
    let mut rmse = vec![None; methods.len()];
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
                wall[i][k].push(start.elapsed().as_secs_f64());
                if let Some(Ok(c)) = cpu_start.map(|c| c.try_elapsed()) {
                    cpu[i][k].push(c.as_secs_f64());
                }
                if let (Some(r), true) = (reference, round + 1 == runs && k + 1 == pools.len()) {
                    let e = metrics::rmse(&image, r).map_err(|source| BenchError::Rmse {
                        method: m.name.to_string(),
                        source,
                    })?;
                    rmse[i] = Some(e);
                }
            }
        }
    }
    Ok(Timings { wall, cpu, rmse })
}

/// One measurement: a method on a case with one thread count.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Process CPU time of each timed run, in round order (empty where not available).
    pub cpu_times: Vec<f64>,
    /// Their median.
    pub cpu_median_s: Option<f64>,
    /// The timed runs, in round order.
    pub times: Vec<f64>,
    /// The case's name.
    pub case: String,
    /// Triangles of the case's scene.
    pub triangles: usize,
    /// Pixels of the image.
    pub pixels: u64,
    /// Thread count.
    pub threads: usize,
    /// The method's name.
    pub method: &'static str,
    /// Median wall time, seconds.
    pub median_s: f64,
    /// Fastest run, seconds.
    pub min_s: f64,
    /// Slowest run, seconds.
    pub max_s: f64,
    /// Peak resident memory so far, MiB ([`peak_mib`]).
    pub peak_mib: Option<f64>,
    /// RMSE of the last timed image against the analytic reference, where computed.
    pub rmse: Option<f64>,
}

impl Row {
    /// The row of `times` (wall seconds, not empty) of `method` on `case`, with the peak
    /// memory read now; CPU times and RMSE are left empty.
    pub fn new(
        case: &Case,
        scene: &Scene,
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
            pixels: scene.width as u64 * scene.height as u64,
            threads,
            method,
            min_s,
            max_s,
            peak_mib: peak_mib(),
            rmse: None,
        }
    }

    /// Sets the CPU times (and their median, where there are any).
    pub fn with_cpu(mut self, cpu: Vec<f64>) -> Row {
        self.cpu_median_s = (!cpu.is_empty()).then(|| median(cpu.clone()));
        self.cpu_times = cpu;
        self
    }

    /// True when every timed run has its CPU time.
    pub fn cpu_complete(&self) -> bool {
        self.cpu_times.len() == self.times.len()
    }
}

/// The median of `x / y` of the [`Row`]s of methods `a` and `b` of `case` at `threads`, when
/// both ran, with the median CPU-time ratio where both rows have every CPU time.
pub fn ratio(rows: &[Row], case: &str, threads: usize, a: &str, b: &str) -> Option<Ratio> {
    let row = |m: &str| {
        rows.iter()
            .find(|r| r.case == case && r.threads == threads && r.method == m)
    };
    let (x, y) = (row(a)?, row(b)?);
    Some(Ratio {
        wall: paired_median(&x.times, &y.times),
        cpu: (x.cpu_complete() && y.cpu_complete())
            .then(|| paired_median(&x.cpu_times, &y.cpu_times)),
    })
}

/// A ratio of two methods' times ([`ratio`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ratio {
    /// Median of the per-round wall-time ratios.
    pub wall: f64,
    /// Median of the per-round CPU-time ratios, where every run has one.
    pub cpu: Option<f64>,
}

/// The speedup of one thread count over the smallest, from interleaved rounds.
#[derive(Clone, Debug, PartialEq)]
pub struct Speedup {
    /// The case's name.
    pub case: String,
    /// The method's name.
    pub method: &'static str,
    /// The smallest thread count.
    pub base: usize,
    /// This thread count.
    pub threads: usize,
    /// Median over rounds of `time(base) / time(threads)`.
    pub median: f64,
    /// Rounds paired.
    pub rounds: usize,
}

/// For each pool but the one with the fewest threads (and any other of that count), the
/// median over rounds of the ratio of the fewest threads' time to its time, round by round.
/// `threads[k]` is pool `k`'s thread count and `times[k]` its times.
pub fn paired_speedups(
    case: &str,
    method: &'static str,
    threads: &[usize],
    times: &[Vec<f64>],
) -> Vec<Speedup> {
    let Some(base) = (0..threads.len()).min_by_key(|&k| threads[k]) else {
        return vec![];
    };
    (0..threads.len())
        .filter(|&k| threads[k] != threads[base])
        .map(|k| Speedup {
            case: case.to_string(),
            method,
            base: threads[base],
            threads: threads[k],
            median: paired_median(&times[base], &times[k]),
            rounds: times[k].len(),
        })
        .collect()
}

/// The median over rounds of `x[round] / y[round]`.
pub fn paired_median(x: &[f64], y: &[f64]) -> f64 {
    median(x.iter().zip(y).map(|(x, y)| x / y).collect())
}

/// The median of `v` (not empty): the middle value, or the mean of the two middle ones.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// When and how the analytic reference of one case was rendered.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// The case's name.
    pub case: String,
    /// Threads of the pool it rendered on.
    pub threads: usize,
    /// Its render wall time, seconds.
    pub seconds: f64,
}

/// The options of the analytic reference: [`Method::Analytic`] on the pixel engine, every
/// other option at the methods' defaults.
pub fn reference_options() -> RenderOptions {
    RenderOptions {
        method: Method::Analytic,
        engine: Some(Engine::Pixel),
        ..Default::default()
    }
}

/// Renders the analytic reference of `case` (on the current thread pool; `threads` is
/// recorded).
pub fn render_reference(
    case: &Case,
    scene: &Scene,
    threads: usize,
) -> Result<(Reference, Image), BenchError> {
    let start = Instant::now();
    let image = linesample::render(scene, &reference_options(), None).map_err(|source| {
        BenchError::Reference {
            case: case.name.clone(),
            source,
        }
    })?;
    let r = Reference {
        case: case.name.clone(),
        threads,
        seconds: start.elapsed().as_secs_f64(),
    };
    Ok((r, image))
}

/// Resets the resident-set high-water mark (Linux ≥ 4.0); silently does nothing elsewhere.
pub fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// `VmHWM` in MiB, if the system reports it.
pub fn peak_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib / 1024.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::suite::{methods, Source};
    use linesample::builtin::BuiltinOptions;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
        // Per-round ratios, not the ratio of medians: 2/1, 2/2, 9/3 → 1, 2, 3.
        assert_eq!(paired_median(&[2.0, 2.0, 9.0], &[1.0, 2.0, 3.0]), 2.0);
    }

    #[test]
    fn speedups_are_over_the_fewest_threads() {
        let times = vec![
            vec![2.0, 4.0, 6.0],
            vec![4.0, 4.0, 4.0],
            vec![1.0, 2.0, 3.0],
        ];
        let s = paired_speedups("c", "line", &[4, 1, 2], &times);
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].base, s[0].threads), (1, 4));
        assert_eq!(s[0].median, 1.0); // 4/2, 4/4, 4/6
        assert_eq!((s[1].base, s[1].threads, s[1].rounds), (1, 2, 3));
        assert_eq!(s[1].median, 2.0);
        assert!(paired_speedups("c", "line", &[1], &times[..1]).is_empty());
    }

    fn tiny_case() -> Case {
        Case {
            name: "tiny".into(),
            source: Source::Builtin(
                "starburst",
                BuiltinOptions {
                    width: Some(24),
                    height: Some(24),
                    ..Default::default()
                },
            ),
            default: false,
            rmse: true,
        }
    }

    #[test]
    fn rounds_time_every_method_on_every_pool_and_measure_rmse() {
        let case = tiny_case();
        let scene = case.scene().unwrap();
        let all = methods();
        let chosen: Vec<&MethodSpec> = all
            .iter()
            .filter(|m| m.name == "line" || m.name == "analytic")
            .collect();
        let pools = thread_pools(&[1, 2], 2).unwrap();
        let (r, image) = render_reference(&case, &scene, 2).unwrap();
        assert_eq!((r.case.as_str(), r.threads), ("tiny", 2));
        let t = time_rounds(&scene, &chosen, &pools, 3, Some(&image)).unwrap();
        assert_eq!(t.wall.len(), 2);
        for per_method in &t.wall {
            assert_eq!(per_method.len(), 2);
            assert!(per_method.iter().all(|runs| runs.len() == 3));
        }
        let line = t.rmse[0].unwrap();
        assert!(line > 0.0 && line < 0.1, "{line}");
        assert_eq!(t.rmse[1], Some(0.0), "analytic against itself");
        let row =
            Row::new(&case, &scene, 1, "line", t.wall[0][0].clone()).with_cpu(t.cpu[0][0].clone());
        assert_eq!(row.pixels, 24 * 24);
        assert!(row.min_s <= row.median_s && row.median_s <= row.max_s);
        let none = time_rounds(&scene, &chosen, &pools, 1, None).unwrap();
        assert_eq!(none.rmse, [None, None]);
    }

    #[test]
    fn ratios_need_both_rows() {
        let case = tiny_case();
        let scene = case.scene().unwrap();
        let rows = vec![
            Row::new(&case, &scene, 1, "line", vec![2.0, 3.0]).with_cpu(vec![2.0, 3.0]),
            Row::new(&case, &scene, 1, "regular", vec![1.0, 1.0]).with_cpu(vec![1.0]),
        ];
        let r = ratio(&rows, "tiny", 1, "line", "regular").unwrap();
        assert_eq!(r.wall, 2.5);
        assert_eq!(r.cpu, None, "one CPU time missing");
        assert!(ratio(&rows, "tiny", 2, "line", "regular").is_none());
        assert!(ratio(&rows, "tiny", 1, "line", "analytic").is_none());
    }

    #[test]
    fn zero_threads_means_all_cores() {
        let pools = thread_pools(&[0, 1], 3).unwrap();
        let n: Vec<usize> = pools.iter().map(|p| p.0).collect();
        assert_eq!(n, [3, 1]);
    }
}
