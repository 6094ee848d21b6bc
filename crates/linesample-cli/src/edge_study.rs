//! `linesample edge-study`: the paper's Fig. 4, pixel value against edge distance.

use crate::args::FilterArgs;
use crate::output::write_bytes;
use crate::report::plot::{self, Plot, Series, PALETTE};
use clap::Args;
use linesample::study::{distances_through, edge_study, summarize, EdgePoint};
use linesample::{Method, RenderOptions};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Arguments of `edge-study`.
#[derive(Args)]
pub struct EdgeStudyArgs {
    /// Edge angles in degrees (from +x towards +y), comma-separated.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,22.5,45,67.5,90",
        allow_hyphen_values = true
    )]
    angles: Vec<f64>,
    /// Distance step in pixels.
    #[arg(long, default_value_t = 0.01)]
    step: f64,
    /// The method studied: line (the paper's, its Fig. 4) or line:corrected (ours, exact
    /// wherever the edge crosses both samples); any method name is accepted.
    #[arg(long, default_value = "line")]
    method: String,
    /// The reference method.
    #[arg(long, default_value = "analytic")]
    reference: String,
    #[command(flatten)]
    filter: FilterArgs,
    /// Output directory (created if missing).
    #[arg(short, long)]
    output: PathBuf,
}

/// Runs the study and writes `edge-study.csv`, `summary.json`, and the plots.
pub fn run(a: EdgeStudyArgs) -> Result<(), String> {
    if !(a.step.is_finite() && a.step >= 1e-4 && a.step <= 0.5) {
        return Err(format!("--step must be in [0.0001, 0.5], got {}", a.step));
    }
    if a.angles.is_empty() || a.angles.iter().any(|x| !x.is_finite()) {
        return Err("--angles must be a list of finite numbers".into());
    }
    let filter = a.filter.spec()?;
    let radius = filter.build().map_err(|e| format!("filter: {e}"))?.radius();
    let line = RenderOptions {
        method: a
            .method
            .parse::<Method>()
            .map_err(|e| format!("--method: {e}"))?,
        filter,
        ..Default::default()
    };
    let reference = RenderOptions {
        method: a
            .reference
            .parse::<Method>()
            .map_err(|e| format!("--reference: {e}"))?,
        filter,
        ..Default::default()
    };
    std::fs::create_dir_all(&a.output)
        .map_err(|e| format!("cannot create {}: {e}", a.output.display()))?;
    let points = edge_study(
        &a.angles,
        &distances_through(radius, a.step),
        &line,
        &reference,
    )
    .map_err(|e| e.to_string())?;
    let columns = (a.method.as_str(), a.reference.as_str());
    write_csv(&points, columns, &a.output.join("edge-study.csv"))?;
    let summary = summarize(&a.angles, &points);
    for s in &summary {
        outln!(
            "angle {:>6}°: max |{} − {}| = {:.4} at distance {:+.3}",
            s.angle_deg,
            a.method,
            a.reference,
            s.max_error,
            s.at_distance
        );
    }
    let json = serde_json::json!({
        "filter": filter_name(&filter),
        "method": a.method,
        "reference": a.reference,
        "step": a.step,
        "angles": summary.iter().map(|s| serde_json::json!({
            "angle_deg": s.angle_deg, "max_error": s.max_error, "at_distance": s.at_distance
        })).collect::<Vec<_>>(),
    });
    write_bytes(
        &a.output.join("summary.json"),
        serde_json::to_string_pretty(&json)
            .unwrap_or_default()
            .as_bytes(),
    )?;
    let (values, errors) = plots(&a.angles, &points, &a.method, &a.reference);
    for (plot, stem) in [(values, "edge-study"), (errors, "edge-study-error")] {
        write_bytes(
            &a.output.join(format!("{stem}.svg")),
            plot::to_svg(&plot).as_bytes(),
        )?;
        let img = plot::to_image(&plot);
        crate::output::write_image(
            &img,
            &a.output.join(format!("{stem}.png")),
            crate::output::Format::Png,
        )?;
    }
    Ok(())
}

fn filter_name(f: &linesample::FilterSpec) -> String {
    f.build().map(|f| f.describe()).unwrap_or_default()
}

fn plots(angles: &[f64], points: &[EdgePoint], method: &str, reference: &str) -> (Plot, Plot) {
    let mut values = vec![];
    let mut errors = vec![];
    for (k, &angle) in angles.iter().enumerate() {
        let pts: Vec<&EdgePoint> = points.iter().filter(|p| p.angle_deg == angle).collect();
        let color = PALETTE[k % PALETTE.len()];
        values.push(Series {
            name: format!("{method} {angle} deg"),
            color,
            points: pts.iter().map(|p| (p.distance, p.line)).collect(),
        });
        errors.push(Series {
            name: format!("{angle} deg"),
            color,
            points: pts.iter().map(|p| (p.distance, p.error())).collect(),
        });
    }
    if let Some(&first) = angles.first() {
        let pts = points.iter().filter(|p| p.angle_deg == first);
        values.push(Series {
            name: format!("{reference} {first} deg"),
            color: [0.0; 3],
            points: pts.map(|p| (p.distance, p.reference)).collect(),
        });
    }
    let title = |s: &str| format!("{s} (paper Fig. 4)");
    (
        Plot {
            title: title("Pixel value vs edge distance"),
            x_label: "signed distance from edge to pixel centre (px)".into(),
            y_label: "pixel value".into(),
            series: values,
        },
        Plot {
            title: title(&format!("{method} minus {reference}")),
            x_label: "signed distance from edge to pixel centre (px)".into(),
            y_label: "error".into(),
            series: errors,
        },
    )
}

/// Writes the points; the value columns are named after the method and the reference.
fn write_csv(
    points: &[EdgePoint],
    (method, reference): (&str, &str),
    path: &Path,
) -> Result<(), String> {
    let mut s = format!("angle_deg,distance,{method},{reference},error\n");
    for p in points {
        let _ = writeln!(
            s,
            "{},{:.6},{:.9},{:.9},{:.9}",
            p.angle_deg,
            p.distance,
            p.line,
            p.reference,
            p.error()
        );
    }
    write_bytes(path, s.as_bytes())
}
