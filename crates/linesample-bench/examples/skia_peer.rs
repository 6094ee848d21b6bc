//! tiny-skia beside linesample: time at equal RMSE against `analytic`, box filter, one
//! thread each (issue 18, item 6; `scripts/peers/skia_peer.sh` runs it).
//!
//! ```text
//! cargo run --release -p linesample-bench --example skia_peer -- \
//!     [--scenes fig5,fig6,dense] [--scales 1,2,4,8] [--methods line,regular,point:16] [--runs 3]
//!     [--clock wall|cpu]
//! ```
//!
//! For each scene (the Mitsuba peer's: `scripts/peers/mitsuba_peer.py`):
//! - the reference is `analytic` with the box filter (tiny-skia's coverage antialiasing
//!   estimates the box-filtered image, so this is its fairest reference);
//! - each linesample method renders with the box filter through [`linesample::render`] in a
//!   one-thread pool (setup included);
//! - tiny-skia fills one path per triangle, back to front by depth (its painter's order: the
//!   scenes' triangles have constant depths, so this is exact visibility), into an 8-bit
//!   pixmap `s` times the image's size, which is then averaged over `s × s` blocks: its
//!   antialiased fill, supersampled `s²` times, to give an error–time curve. Path building,
//!   fill and the block average are timed.
//! - RMSE is over every pixel and channel of the linear image; tiny-skia's 8-bit pixels
//!   quantize linear values to 1/255, an error floor of about `1/255/√12 ≈ 0.0011`.
//!
//! Timing: one warm-up, then the median of `--runs`, wall time (or `--clock cpu`: the
//! process's CPU seconds, for a shared machine), one thread. "tiny-skia at
//! this RMSE" is tiny-skia's time interpolated log–log between the two scales whose RMSEs
//! bracket the method's (`>` past the largest scale, `<` before the smallest).

use cpu_time::ProcessTime;
use linesample::builtin::{generate, BuiltinOptions};
use linesample::{FilterKind, FilterSpec, Image, Method, RenderOptions, Scene};
use std::time::Instant;
use tiny_skia::{FillRule, Paint, PathBuilder, Pixmap, Transform};

/// One scene of the comparison: name, built-in, size, count.
struct Case {
    name: &'static str,
    builtin: &'static str,
    width: u32,
    height: u32,
    count: Option<u32>,
}

const CASES: [Case; 3] = [
    Case {
        name: "fig5",
        builtin: "starburst",
        width: 256,
        height: 256,
        count: None,
    },
    Case {
        name: "fig6",
        builtin: "comb",
        width: 128,
        height: 112,
        count: None,
    },
    Case {
        name: "dense",
        builtin: "random",
        width: 1024,
        height: 1024,
        count: Some(20_000),
    },
];

fn main() {
    if let Err(e) = run() {
        eprintln!("skia_peer: {e}");
        std::process::exit(2);
    }
}

struct Args {
    scenes: Vec<String>,
    scales: Vec<u32>,
    methods: Vec<String>,
    runs: usize,
    cpu: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        scenes: vec!["fig5".into(), "fig6".into(), "dense".into()],
        scales: vec![1, 2, 4, 8],
        methods: ["line", "regular", "point:4", "point:16", "point:64"]
            .map(String::from)
            .to_vec(),
        runs: 3,
        cpu: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or(format!("{flag} needs a value"))?;
        let list = || value.split(',').map(String::from).collect::<Vec<_>>();
        match flag.as_str() {
            "--scenes" => a.scenes = list(),
            "--methods" => a.methods = list(),
            "--scales" => {
                a.scales = list()
                    .iter()
                    .map(|s| s.parse().ok().filter(|&n: &u32| (1..=16).contains(&n)))
                    .collect::<Option<_>>()
                    .ok_or("--scales: integers in 1..=16")?
            }
            "--runs" => a.runs = value.parse().ok().filter(|&n| n > 0).ok_or("--runs: ≥ 1")?,
            "--clock" => {
                a.cpu = match value.as_str() {
                    "wall" => false,
                    "cpu" => true,
                    _ => return Err("--clock: wall or cpu".into()),
                }
            }
            _ => return Err(format!("unknown option {flag} (see the doc comment)")),
        }
    }
    Ok(a)
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| e.to_string())?;
    let box_filter = FilterSpec {
        kind: FilterKind::Box,
        sigma: None,
        radius: None,
    };
    println!(
        "| scene | renderer / method | time (s) | RMSE | tiny-skia at this RMSE (s) | ratio |"
    );
    println!("|---|---|---:|---:|---:|---:|");
    for name in &args.scenes {
        let case = CASES
            .iter()
            .find(|c| c.name == name)
            .ok_or(format!("unknown scene {name} (fig5, fig6, dense)"))?;
        let scene = build(case)?;
        let render = |method: Method| {
            let opts = RenderOptions {
                method,
                filter: box_filter,
                ..Default::default()
            };
            pool.install(|| linesample::render(&scene, &opts, None))
                .map_err(|e| format!("{name}: {method}: {e}"))
        };
        let reference = render(Method::Analytic)?;
        let mut curve = Vec::new();
        for &s in &args.scales {
            let image = skia_render(&scene, s);
            let time = median_time(args.runs, args.cpu, || {
                std::hint::black_box(skia_render(&scene, s));
            });
            curve.push((time, rmse(&image, &reference)?));
        }
        let times: Vec<String> = curve.iter().map(|c| format!("{:.4}", c.0)).collect();
        let errors: Vec<String> = curve.iter().map(|c| format!("{:.5}", c.1)).collect();
        let scales: Vec<String> = args.scales.iter().map(|s| format!("{}²", s)).collect();
        println!(
            "| {name} | tiny-skia × {} | {} | {} | | |",
            scales.join(" / "),
            times.join(" / "),
            errors.join(" / ")
        );
        for m in &args.methods {
            let method: Method = m.parse().map_err(|e| format!("{m}: {e}"))?;
            let image = render(method)?;
            let time = median_time(args.runs, args.cpu, || {
                std::hint::black_box(render(method).ok());
            });
            let error = rmse(&image, &reference)?;
            let (at, ratio) = match time_at(&curve, error) {
                Interp::At(t) => (format!("{t:.4}"), format!("{:.1}×", t / time)),
                Interp::Beyond(t) => (format!("> {t:.4}"), format!("> {:.1}×", t / time)),
                Interp::Before(t) => (format!("< {t:.4}"), format!("< {:.1}×", t / time)),
            };
            println!("| {name} | {m} | {time:.4} | {error:.5} | {at} | {ratio} |");
        }
    }
    Ok(())
}

fn build(case: &Case) -> Result<Scene, String> {
    let o = BuiltinOptions {
        width: Some(case.width),
        height: Some(case.height),
        count: case.count,
        ..Default::default()
    };
    generate(case.builtin, &o)
        .map_err(|e| e.to_string())?
        .validate()
        .map_err(|e| e.to_string())
}

/// tiny-skia's antialiased fill of `scene` at `s×` its size, averaged over `s × s` blocks
/// into a linear image (8-bit values / 255: the colours were given linear).
fn skia_render(scene: &Scene, s: u32) -> Image {
    let (w, h) = (scene.width, scene.height);
    let mut pixmap = Pixmap::new(w * s, h * s).expect("non-empty image");
    let rgba = |c: [f64; 3]| {
        tiny_skia::Color::from_rgba(c[0] as f32, c[1] as f32, c[2] as f32, 1.0)
            .expect("colour in range")
    };
    pixmap.fill(rgba(scene.background.to_array()));
    // Back to front: larger depth is farther; among equal depths the lower index wins in
    // linesample, so it is drawn last.
    let mut order: Vec<usize> = (0..scene.triangles.len()).collect();
    let depth = |t: &linesample::scene::Triangle| (t.v[0].z + t.v[1].z + t.v[2].z) / 3.0;
    order.sort_by(|&a, &b| {
        depth(&scene.triangles[b])
            .total_cmp(&depth(&scene.triangles[a]))
            .then(b.cmp(&a))
    });
    let mut paint = Paint {
        anti_alias: true,
        ..Default::default()
    };
    let scale = Transform::from_scale(s as f32, s as f32);
    for k in order {
        let t = &scene.triangles[k];
        let mut pb = PathBuilder::new();
        pb.move_to(t.v[0].x as f32, t.v[0].y as f32);
        pb.line_to(t.v[1].x as f32, t.v[1].y as f32);
        pb.line_to(t.v[2].x as f32, t.v[2].y as f32);
        pb.close();
        if let Some(path) = pb.finish() {
            let c = (t.colors[0] + t.colors[1] + t.colors[2]) / 3.0;
            paint.set_color(rgba(c.to_array()));
            pixmap.fill_path(&path, &paint, FillRule::Winding, scale, None);
        }
    }
    downsample(&pixmap, w, h, s)
}

/// The mean of each `s × s` block of `pixmap` (opaque, so premultiplied = straight).
fn downsample(pixmap: &Pixmap, w: u32, h: u32, s: u32) -> Image {
    let mut image = Image::new(w, h);
    let px = pixmap.pixels();
    let norm = 1.0 / (255.0 * (s * s) as f32);
    for j in 0..h {
        for i in 0..w {
            let mut sum = [0u32; 3];
            for y in j * s..(j + 1) * s {
                for x in i * s..(i + 1) * s {
                    let p = px[(y * w * s + x) as usize];
                    sum[0] += p.red() as u32;
                    sum[1] += p.green() as u32;
                    sum[2] += p.blue() as u32;
                }
            }
            image.pixels[(j * w + i) as usize] = sum.map(|v| v as f32 * norm);
        }
    }
    image
}

fn rmse(a: &Image, b: &Image) -> Result<f64, String> {
    linesample::metrics::rmse(a, b).map_err(|e| e.to_string())
}

/// The median of `runs` timings of `f` after a warm-up: wall seconds, or with `cpu` the
/// process's CPU seconds (one thread renders, so on a quiet machine they are the wall time;
/// on a shared one they move far less).
fn median_time(runs: usize, cpu: bool, mut f: impl FnMut()) -> f64 {
    f();
    let mut t: Vec<f64> = (0..runs)
        .map(|_| {
            if cpu {
                let t0 = ProcessTime::now();
                f();
                t0.elapsed().as_secs_f64()
            } else {
                let t0 = Instant::now();
                f();
                t0.elapsed().as_secs_f64()
            }
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

enum Interp {
    At(f64),
    Beyond(f64),
    Before(f64),
}

/// The time of `curve` (time, rmse), errors falling as time grows, at error `target`:
/// log–log interpolation between the bracketing points.
fn time_at(curve: &[(f64, f64)], target: f64) -> Interp {
    let first = curve[0];
    if target >= first.1 {
        return Interp::Before(first.0);
    }
    for w in curve.windows(2) {
        let ((t0, e0), (t1, e1)) = (w[0], w[1]);
        if target <= e0 && target >= e1 {
            let f = (target.ln() - e0.ln()) / (e1.ln() - e0.ln());
            return Interp::At((t0.ln() + f * (t1.ln() - t0.ln())).exp());
        }
    }
    Interp::Beyond(curve[curve.len() - 1].0)
}
