//! `linesample frontier`: every method's RMSE against `analytic` against its render time,
//! on Fig. 5, Fig. 6, a dense random scene, the torus, real meshes, deep scenes and moving
//! scenes (the measurement is [`linesample_bench::frontier`]'s); writes a markdown table, a
//! CSV and one log–log SVG plot per scene.

use crate::output::write_bytes;
use crate::report::plot::{to_svg, Plot, Series, PALETTE};

/// The plot's palette (linear RGB): the report's six, then three more, so that the default
/// method families each get their own colour.
const COLOURS: [[f64; 3]; 9] = [
    PALETTE[0],
    PALETTE[1],
    PALETTE[2],
    PALETTE[3],
    PALETTE[4],
    PALETTE[5],
    [0.0, 0.55, 0.6],
    [0.85, 0.1, 0.5],
    [0.45, 0.45, 0.0],
];
use clap::Args;
use linesample_bench::frontier::{self, Point};
use linesample_bench::timing::thread_pools;
use std::fmt::Write;
use std::path::PathBuf;

#[derive(Args)]
pub struct FrontierArgs {
    /// Scenes, comma-separated: fig5, fig6, dense, torus, the real meshes smooth-torus,
    /// scanned, textured-torus, textured-box, the deep scenes deep and boxes, and the moving
    /// scenes spin, slide, swap and moving-cube, blurred over the shutter (default: all;
    /// `list` prints them with their sizes).
    #[arg(long, value_delimiter = ',')]
    scenes: Vec<String>,
    /// Method strings, comma-separated (default: regular, point:4…1024 stratified and
    /// random, line with 2, 4, 8 directions fixed and stochastic, line:corrected with 2 and
    /// 4, and every other registered method).
    #[arg(long, value_delimiter = ',')]
    methods: Vec<String>,
    /// Threads of the one pool every render runs on.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// Timed rounds per method (median reported).
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Multiplies every scene's width and height (1: Fig. 5 at 256², Fig. 6 at 128×112,
    /// dense at 1024², the torus, the real meshes and the deep scenes at 256², spin and
    /// moving-cube at 96², slide at 48×42, swap at 64²).
    #[arg(long, default_value_t = 1.0)]
    scale: f64,
    /// Directory for frontier.md, frontier.csv and frontier-SCENE.svg (made if missing).
    #[arg(long, short)]
    output: PathBuf,
}

pub fn run(a: FrontierArgs) -> Result<(), String> {
    if !(a.scale > 0.0 && a.scale.is_finite()) {
        return Err(format!(
            "--scale must be a positive number, not {}",
            a.scale
        ));
    }
    let all = frontier::cases(a.scale);
    if a.scenes.iter().any(|s| s == "list") {
        for c in &all {
            let (w, h) = c.size();
            outln!("{}  ({w}×{h} at --scale {})", c.name, a.scale);
        }
        return Ok(());
    }
    let cases = frontier::select_cases(&all, &a.scenes).map_err(|e| e.to_string())?;
    // Sizes are checked here, so that the error names the option that made them.
    for c in &cases {
        let (w, h) = c.size();
        linesample::scene::check_image_size(w, h).map_err(|e| {
            format!(
                "--scale {}: scene {} would be {w}×{h}: {e}",
                a.scale, c.name
            )
        })?;
    }
    std::fs::create_dir_all(&a.output)
        .map_err(|e| format!("--output: cannot create {}: {e}", a.output.display()))?;
    let methods = frontier::parse_methods(&a.methods).map_err(|e| e.to_string())?;
    let pools = thread_pools(&[a.threads], 1).map_err(|e| e.to_string())?;
    let pool = &pools[0].1;
    let mut points = vec![];
    for case in &cases {
        let mut m = pool
            .install(|| frontier::measure(case, &methods, a.runs))
            .map_err(|e| e.to_string())?;
        eprintln!("{}: analytic reference {:.2} s", case.name, m.reference_s);
        let svg = to_svg(&plot(case.name, &m.points));
        write_bytes(
            &a.output.join(format!("frontier-{}.svg", case.name)),
            svg.as_bytes(),
        )?;
        points.append(&mut m.points);
    }
    let table = markdown(&points, a.threads);
    print!("{table}");
    write_bytes(&a.output.join("frontier.md"), table.as_bytes())?;
    write_bytes(&a.output.join("frontier.csv"), csv(&points).as_bytes())
}

/// One table per scene, fastest first; `*` marks the Pareto front.
fn markdown(points: &[Point], threads: usize) -> String {
    let front = frontier::pareto(points);
    let mut s = String::new();
    let mut cases: Vec<&str> = points.iter().map(|p| p.case).collect();
    cases.dedup();
    for case in cases {
        let _ = writeln!(
            s,
            "\n**{case}** ({threads} thread{})\n\n| method | time (s) | RMSE | max abs | front |\n|---|---:|---:|---:|:-:|",
            if threads == 1 { "" } else { "s" }
        );
        let mut rows: Vec<&Point> = points.iter().filter(|p| p.case == case).collect();
        rows.sort_by(|a, b| a.seconds.total_cmp(&b.seconds));
        for p in rows {
            let on = front.iter().any(|q| std::ptr::eq(*q, p));
            let _ = writeln!(
                s,
                "| {} | {:.4} | {:.5} | {:.4} | {} |",
                p.method,
                p.seconds,
                p.rmse,
                p.max_abs,
                if on { "*" } else { "" }
            );
        }
    }
    s
}

fn csv(points: &[Point]) -> String {
    let mut s = String::from("scene,method,seconds,rmse,max_abs\n");
    for p in points {
        let (case, method, t, rmse, max) = (p.case, &p.method, p.seconds, p.rmse, p.max_abs);
        let _ = writeln!(s, "{case},{method},{t:.6},{rmse:.9},{max:.9}");
    }
    s
}

/// log₁₀ RMSE against log₁₀ seconds, one series per method family (its points joined in
/// order of cost). `analytic` (RMSE 0) has no logarithm and is left out.
fn plot(case: &str, points: &[Point]) -> Plot {
    let mut families: Vec<String> = vec![];
    for p in points {
        let f = frontier::family(&p.method);
        if !families.contains(&f) {
            families.push(f);
        }
    }
    let mut series = vec![];
    for (k, fam) in families.iter().enumerate() {
        let mut pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| &frontier::family(&p.method) == fam && p.rmse > 0.0)
            .map(|p| (p.seconds.log10(), p.rmse.log10()))
            .collect();
        if pts.is_empty() {
            continue;
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        series.push(Series {
            name: fam.clone(),
            color: COLOURS[k % COLOURS.len()],
            points: pts,
        });
    }
    Plot {
        title: format!("{case}: RMSE against analytic vs render time"),
        x_label: "log10 render time (s)".into(),
        y_label: "log10 RMSE".into(),
        series,
    }
}
