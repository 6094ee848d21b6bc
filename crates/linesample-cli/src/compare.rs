//! `linesample compare` and `linesample figure`: several methods on one scene, measured
//! against a reference, written as images, error maps, a contact sheet and metric tables.

use crate::args::{load_scene, BuiltinArgs, FilterArgs, SizeArgs, ViewArgs};
use crate::output::{file_label, write_bytes, write_image, Format};
use crate::report::sheet::{contact_sheet, Panel};
use clap::Args;
use linesample::compare::{self, Outcome, Row, Stage};
use linesample::metrics::{abs_error_map, heatmap, Colormap};
use linesample::{FilterSpec, Method, Scene};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Arguments of `compare`.
#[derive(Args)]
pub struct CompareArgs {
    /// A scene JSON file, a mesh file (.obj, .gltf, .glb, .ply, .stl), or `builtin:NAME` (edge,
    /// starburst, comb, checker, tiles, random, deep; moving: spin, slide, swap).
    scene: String,
    /// Methods, comma-separated: line, line:corrected, line:hybrid, line:N[:stochastic], regular, analytic, point:N[:random].
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "line,line:corrected,regular,point:16,point:256,analytic"
    )]
    methods: Vec<String>,
    /// The method every other one is measured against.
    #[arg(long, default_value = "analytic")]
    reference: String,
    /// Seed of the point samplers.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Absolute error shown as the top colour of the error maps.
    #[arg(long, default_value_t = 0.25)]
    error_scale: f64,
    /// Panels per row of the contact sheet (default: all in one row).
    #[arg(long)]
    columns: Option<u32>,
    #[command(flatten)]
    filter: FilterArgs,
    #[command(flatten)]
    size: SizeArgs,
    #[command(flatten)]
    builtin: BuiltinArgs,
    #[command(flatten)]
    view: ViewArgs,
    /// Output directory (created if missing).
    #[arg(short, long)]
    output: PathBuf,
}

/// Arguments of `figure`.
#[derive(Args)]
pub struct FigureArgs {
    /// 5 (the starburst) or 6 (the comb).
    #[arg(value_parser = ["5", "6"])]
    number: String,
    /// Seed of the point samplers.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Output directory (created if missing).
    #[arg(short, long)]
    output: PathBuf,
}

/// What to compare and how to lay the sheet out.
pub struct Comparison<'a> {
    /// The scene.
    pub scene: &'a Scene,
    /// A name for reports.
    pub scene_name: &'a str,
    /// Methods, in sheet order.
    pub methods: Vec<Method>,
    /// The reference.
    pub reference: Method,
    /// Filter for every method.
    pub filter: FilterSpec,
    /// Seed.
    pub seed: u64,
    /// Error-map scale.
    pub error_scale: f64,
    /// Sheet columns.
    pub columns: u32,
    /// Extra notes for the Markdown report (e.g. the paper's claims).
    pub notes: String,
}

fn parse_methods(list: &[String]) -> Result<Vec<Method>, String> {
    if list.is_empty() {
        return Err("--methods is empty".into());
    }
    list.iter()
        .map(|m| {
            m.trim()
                .parse::<Method>()
                .map_err(|e| format!("--methods: {e}"))
        })
        .collect()
}

/// Runs `compare`.
pub fn run(a: CompareArgs) -> Result<(), String> {
    let scene = load_scene(&a.scene, &a.size, &a.builtin, &a.view)?;
    let methods = parse_methods(&a.methods)?;
    let cmp = Comparison {
        scene: &scene,
        scene_name: &a.scene,
        columns: a.columns.unwrap_or(methods.len() as u32),
        methods,
        reference: a
            .reference
            .parse()
            .map_err(|e| format!("--reference: {e}"))?,
        filter: a.filter.spec()?,
        seed: a.seed,
        error_scale: a.error_scale,
        notes: String::new(),
    };
    compare(&cmp, &a.output).map(|_| ())
}

/// Renders, measures and writes everything; returns the rows.
pub fn compare(c: &Comparison, dir: &Path) -> Result<Vec<Row>, String> {
    if !(c.error_scale.is_finite() && c.error_scale > 0.0) {
        return Err(format!(
            "--error-scale must be positive, got {}",
            c.error_scale
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let computation = compare::Comparison {
        scene: c.scene,
        methods: c.methods.clone(),
        reference: c.reference,
        filter: c.filter,
        seed: c.seed,
    };
    let outcome = compare::run(&computation, |stage| match stage {
        Stage::Reference(m) => eprintln!("rendering the reference ({m})"),
        Stage::Method(m) => eprintln!("rendering {m}"),
    })
    .map_err(|e| e.to_string())?;
    let Outcome {
        reference,
        images,
        rows,
        ..
    } = outcome;
    for (img, row) in images.iter().zip(&rows) {
        write_image(
            img,
            &dir.join(format!("{}.png", file_label(&row.method.to_string()))),
            Format::Png,
        )?;
    }
    write_image(&reference, &dir.join("reference.exr"), Format::Exr)?;
    // The reference among the methods has no error map: its error is zero by definition,
    // and its panel was a blank one labelled `|analytic - analytic|` (issue 33).
    let mut errors = vec![];
    for (img, row) in images.iter().zip(&rows) {
        if is_reference(row) {
            continue;
        }
        let map = abs_error_map(img, &reference).map_err(|e| e.to_string())?;
        let heat = heatmap(
            &map,
            img.width,
            img.height,
            c.error_scale,
            Colormap::Viridis,
        )?;
        write_image(
            &heat,
            &dir.join(format!("{}-error.png", file_label(&row.method.to_string()))),
            Format::Png,
        )?;
        errors.push((heat, row));
    }
    let zoom = (256 / c.scene.width.max(c.scene.height)).max(1);
    let mut panels: Vec<Panel> = images
        .iter()
        .zip(&rows)
        .map(|(img, r)| Panel {
            label: if is_reference(r) {
                format!("{} (reference)", r.method)
            } else {
                r.method.to_string()
            },
            image: img,
        })
        .collect();
    let n = panels.len() as u32;
    let columns = c.columns.clamp(1, n.max(1));
    let sheet = contact_sheet(&panels, columns, zoom);
    write_image(&sheet, &dir.join("sheet.png"), Format::Png)?;
    panels = errors
        .iter()
        .map(|(img, r)| Panel {
            label: format!("|{} - {}|", r.method, c.reference),
            image: img,
        })
        .collect();
    if !panels.is_empty() {
        let columns = c.columns.clamp(1, panels.len() as u32);
        let error_sheet = contact_sheet(&panels, columns, zoom);
        write_image(&error_sheet, &dir.join("errors.png"), Format::Png)?;
    }
    write_bytes(&dir.join("metrics.json"), metrics_json(c, &rows).as_bytes())?;
    let md = metrics_markdown(c, &rows);
    write_bytes(&dir.join("metrics.md"), md.as_bytes())?;
    out!("{md}");
    Ok(rows)
}

/// Whether `row` is the reference itself, run as one of the methods (no metrics, no map).
fn is_reference(row: &Row) -> bool {
    row.summary.is_none()
}

fn metrics_json(c: &Comparison, rows: &[Row]) -> String {
    let filter = c.filter.build().map(|f| f.describe()).unwrap_or_default();
    let methods: Vec<serde_json::Value> = rows
        .iter()
        .map(|r| {
            let mut v = serde_json::json!({"method": r.method.to_string(), "seconds": r.seconds});
            if let Some(s) = &r.summary {
                v["rmse"] = s.rmse.into();
                v["psnr_db"] = if s.psnr.is_finite() {
                    s.psnr.into()
                } else {
                    serde_json::Value::Null
                };
                v["mean_abs"] = s.mean_abs.into();
                v["max_abs"] = s.max_abs.into();
                v["ssim"] = s.ssim.map_or(serde_json::Value::Null, Into::into);
                v["flip"] = s.flip.into();
            }
            v
        })
        .collect();
    let doc = serde_json::json!({
        "scene": c.scene_name,
        "width": c.scene.width,
        "height": c.scene.height,
        "filter": filter,
        "seed": c.seed,
        "reference": c.reference.to_string(),
        "methods": methods,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

fn metrics_markdown(c: &Comparison, rows: &[Row]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Scene `{}` ({}×{}), reference `{}`, seed {}.\n",
        c.scene_name, c.scene.width, c.scene.height, c.reference, c.seed
    );
    let _ = writeln!(
        s,
        "| method | time (s) | RMSE | PSNR (dB) | mean abs | max abs | SSIM | FLIP |"
    );
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|---:|---:|");
    for r in rows {
        match &r.summary {
            Some(m) => {
                let ssim = m.ssim.map_or("–".into(), |v| format!("{v:.4}"));
                let _ = writeln!(
                    s,
                    "| {} | {:.3} | {:.5} | {:.2} | {:.5} | {:.4} | {} | {:.4} |",
                    r.method, r.seconds, m.rmse, m.psnr, m.mean_abs, m.max_abs, ssim, m.flip
                );
            }
            None => {
                let _ = writeln!(
                    s,
                    "| {} (reference) | {:.3} | – | – | – | – | – | – |",
                    r.method, r.seconds
                );
            }
        }
    }
    if !c.notes.is_empty() {
        let _ = writeln!(s, "\n{}", c.notes);
    }
    s
}

/// Runs `figure 5|6`: the paper's four panels (stochastic 256 and 16 samples, line, regular)
/// in its layout, plus line sampling's error against analytic.
pub fn figure(a: FigureArgs) -> Result<(), String> {
    let (name, columns, notes) = match a.number.as_str() {
        "5" => (
            "starburst",
            2,
            "Paper (Fig. 5, clockwise from upper left: 256 samples, line, regular, 16 samples): \
             256 samples are indistinguishable from analytic; line sampling compares well with 256 \
             (Moiré a little stronger near 45° edges); 16 samples show noise.",
        ),
        _ => (
            "comb",
            4,
            "Paper (Fig. 6, left to right: 256 samples, line, 16 samples, regular): 256 samples are \
             indistinguishable from analytic; line sampling compares well with 256; at 1 sample the \
             teeth break up and alias as large triangles.",
        ),
    };
    let scene = load_scene(
        &format!("builtin:{name}"),
        &SizeArgs::default(),
        &BuiltinArgs::default(),
        &ViewArgs::default(),
    )?;
    let methods: Vec<Method> = ["point:256", "line", "point:16", "regular"]
        .iter()
        .map(|m| m.parse::<Method>())
        .collect::<Result<_, _>>()
        .map_err(|e: linesample::MethodError| e.to_string())?;
    let cmp = Comparison {
        scene: &scene,
        scene_name: &format!("builtin:{name} (paper Fig. {})", a.number),
        methods,
        reference: Method::Analytic,
        filter: FilterSpec::default(),
        seed: a.seed,
        error_scale: 0.25,
        columns,
        notes: notes.into(),
    };
    compare(&cmp, &a.output).map(|_| ())
}
