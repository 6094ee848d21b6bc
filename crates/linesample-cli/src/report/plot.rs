//! Line plots, written as SVG (by hand) and as PNG (rasterized by linesample itself: each
//! polyline segment is a thin quad rendered with line sampling, so plots are antialiased by
//! the method they document).

use super::text;
use linesample::scene::{SceneDesc, TriangleDesc};
use linesample::{render, Image, RenderOptions};
use std::fmt::Write;

/// One named series of points.
pub struct Series {
    /// Legend name.
    pub name: String,
    /// Linear RGB colour.
    pub color: [f64; 3],
    /// `(x, y)` points in data units, in drawing order.
    pub points: Vec<(f64, f64)>,
}

/// A plot: title, axis labels and series.
pub struct Plot {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
}

const W: f64 = 800.0;
const H: f64 = 500.0;
const LEFT: f64 = 70.0;
/// The margin right of the frame without a legend; the legend sits beyond it, outside the
/// frame, so that it never covers a curve (it was drawn over them, inside the frame).
const RIGHT: f64 = 20.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 50.0;
/// Legend: a 20 px stroke, 6 px, then the name in the 8 px bitmap font (the SVG's 12 px
/// sans-serif is narrower), names cut to [`LEGEND_CHARS`].
const LEGEND_STROKE: f64 = 20.0;
const LEGEND_GAP: f64 = 6.0;
const LEGEND_CHARS: usize = 24;
/// The title's room: the image's width less 10 px each side.
const TITLE_ROOM: u32 = W as u32 - 20;

/// `s` cut to `n` characters, the last three of them dots when it is longer.
fn cut(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        return s.to_string();
    }
    s.chars()
        .take(n.saturating_sub(3))
        .chain("...".chars())
        .collect()
}

/// The title as drawn, and its bitmap font scale: 2 when it fits [`TITLE_ROOM`], else 1, cut
/// to fit at 1 (a long scene path ran off both edges).
fn fitted_title(title: &str) -> (String, u32) {
    if text::width(title, 2) <= TITLE_ROOM {
        return (title.to_string(), 2);
    }
    (cut(title, (TITLE_ROOM / 8) as usize), 1)
}

/// The legend's names as drawn.
fn legend_names(plot: &Plot) -> Vec<String> {
    plot.series
        .iter()
        .map(|s| cut(&s.name, LEGEND_CHARS))
        .collect()
}

/// Where the legend starts: right of the frame, past [`RIGHT`].
fn legend_x(plot: &Plot) -> f64 {
    W - legend_width(plot)
}

/// The legend's width with its margins (0 without series).
fn legend_width(plot: &Plot) -> f64 {
    let longest = legend_names(plot)
        .iter()
        .map(|n| text::width(n, 1))
        .max()
        .unwrap_or(0);
    if plot.series.is_empty() {
        0.0
    } else {
        LEGEND_STROKE + LEGEND_GAP + f64::from(longest) + 10.0
    }
}

/// A distinguishable palette (linear RGB) for series.
pub const PALETTE: [[f64; 3]; 6] = [
    [0.0, 0.2, 0.8],
    [0.8, 0.1, 0.05],
    [0.05, 0.5, 0.1],
    [0.6, 0.2, 0.7],
    [0.8, 0.45, 0.0],
    [0.1, 0.1, 0.1],
];

struct Frame {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    /// The frame's right edge in pixels (left of the legend).
    right: f64,
}

impl Frame {
    fn of(plot: &Plot) -> Frame {
        let pts = plot.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for &(x, y) in pts {
            if x.is_finite() && y.is_finite() {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
        if x0 > x1 {
            (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
        }
        if y1 - y0 < 1e-12 {
            (y0, y1) = (y0 - 0.5, y1 + 0.5);
        }
        let pad = 0.05 * (y1 - y0);
        Frame {
            x0,
            x1: x1.max(x0 + 1e-12),
            y0: y0 - pad,
            y1: y1 + pad,
            right: W - RIGHT - legend_width(plot),
        }
    }
    fn px(&self, x: f64) -> f64 {
        LEFT + (x - self.x0) / (self.x1 - self.x0) * (self.right - LEFT)
    }
    fn py(&self, y: f64) -> f64 {
        H - BOTTOM - (y - self.y0) / (self.y1 - self.y0) * (H - TOP - BOTTOM)
    }
    fn ticks(lo: f64, hi: f64) -> Vec<f64> {
        let raw = (hi - lo) / 5.0;
        let mag = 10f64.powf(raw.log10().floor());
        let step = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * mag)
            .find(|s| *s >= raw)
            .unwrap_or(raw);
        let mut t = (lo / step).ceil() * step;
        let mut out = vec![];
        while t <= hi + 1e-9 * step {
            out.push(if t.abs() < 1e-12 * step { 0.0 } else { t });
            t += step;
        }
        out
    }
}

/// The plot as SVG text.
pub fn to_svg(plot: &Plot) -> String {
    let f = Frame::of(plot);
    let mut s = String::new();
    let rgb = |c: [f64; 3]| {
        let e = |v: f64| linesample::film::linear_to_srgb8(v as f32);
        format!("rgb({},{},{})", e(c[0]), e(c[1]), e(c[2]))
    };
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    for t in Frame::ticks(f.x0, f.x1) {
        let x = f.px(t);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.2}" y1="{TOP}" x2="{x:.2}" y2="{}" stroke="#ddd"/><text x="{x:.2}" y="{}" text-anchor="middle">{}</text>"##,
            H - BOTTOM,
            H - BOTTOM + 16.0,
            fmt_tick(t)
        );
    }
    for t in Frame::ticks(f.y0, f.y1) {
        let y = f.py(t);
        let _ = writeln!(
            s,
            r##"<line x1="{LEFT}" y1="{y:.2}" x2="{}" y2="{y:.2}" stroke="#ddd"/><text x="{}" y="{:.2}" text-anchor="end">{}</text>"##,
            f.right,
            LEFT - 6.0,
            y + 4.0,
            fmt_tick(t)
        );
    }
    let _ = writeln!(
        s,
        r#"<rect x="{LEFT}" y="{TOP}" width="{}" height="{}" fill="none" stroke="black"/>"#,
        f.right - LEFT,
        H - TOP - BOTTOM
    );
    let (names, lx) = (legend_names(plot), legend_x(plot));
    for (k, series) in plot.series.iter().enumerate() {
        let pts: Vec<String> = series
            .points
            .iter()
            .map(|&(x, y)| format!("{:.2},{:.2}", f.px(x), f.py(y)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{}" stroke-width="2" points="{}"/>"#,
            rgb(series.color),
            pts.join(" ")
        );
        let ly = TOP + 18.0 + 16.0 * k as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{}" stroke-width="2"/><text x="{}" y="{}">{}</text>"#,
            lx + LEGEND_STROKE,
            rgb(series.color),
            lx + LEGEND_STROKE + LEGEND_GAP,
            ly + 4.0,
            escape(&names[k])
        );
    }
    let (title, scale) = fitted_title(&plot.title);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="24" text-anchor="middle" font-size="{}">{}</text>"#,
        W / 2.0,
        if scale == 2 { 16 } else { 12 },
        escape(&title)
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        W / 2.0,
        H - 12.0,
        escape(&plot.x_label)
    );
    let _ = writeln!(
        s,
        r#"<text transform="translate(16,{}) rotate(-90)" text-anchor="middle">{}</text>"#,
        H / 2.0,
        escape(&plot.y_label)
    );
    s.push_str("</svg>\n");
    s
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn fmt_tick(t: f64) -> String {
    let s = format!("{t:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// A thick segment from `a` to `b` as a quad of two triangles at depth `z`.
fn segment(a: (f64, f64), b: (f64, f64), width: f64, z: f64, color: [f64; 3]) -> Vec<TriangleDesc> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = (dx * dx + dy * dy).sqrt();
    if len < 1e-9 {
        return vec![];
    }
    // Extend by half the width at both ends so consecutive segments overlap at joints.
    let (ux, uy) = (dx / len * width / 2.0, dy / len * width / 2.0);
    let (nx, ny) = (-uy, ux);
    let p =
        |s: f64, t: f64, base: (f64, f64)| [base.0 + s * ux + t * nx, base.1 + s * uy + t * ny, z];
    let (q0, q1, q2, q3) = (
        p(-1.0, -1.0, a),
        p(1.0, -1.0, b),
        p(1.0, 1.0, b),
        p(-1.0, 1.0, a),
    );
    vec![
        TriangleDesc::flat([q0, q1, q2], color),
        TriangleDesc::flat([q0, q2, q3], color),
    ]
}

/// The plot rasterized with linesample's line sampling, labels in bitmap text.
pub fn to_image(plot: &Plot) -> Image {
    let f = Frame::of(plot);
    let mut tris = vec![];
    let grey = [0.8; 3];
    for t in Frame::ticks(f.x0, f.x1) {
        tris.extend(segment(
            (f.px(t), TOP),
            (f.px(t), H - BOTTOM),
            1.0,
            3.0,
            grey,
        ));
    }
    for t in Frame::ticks(f.y0, f.y1) {
        tris.extend(segment((LEFT, f.py(t)), (f.right, f.py(t)), 1.0, 3.0, grey));
    }
    let (l, r, t, b) = (LEFT, f.right, TOP, H - BOTTOM);
    let lx = legend_x(plot);
    for (a, c) in [
        ((l, t), (r, t)),
        ((r, t), (r, b)),
        ((r, b), (l, b)),
        ((l, b), (l, t)),
    ] {
        tris.extend(segment(a, c, 1.5, 2.0, [0.0; 3]));
    }
    for (k, s) in plot.series.iter().enumerate() {
        let z = 1.0 - k as f64 * 1e-3;
        for w in s.points.windows(2) {
            tris.extend(segment(
                (f.px(w[0].0), f.py(w[0].1)),
                (f.px(w[1].0), f.py(w[1].1)),
                2.0,
                z,
                s.color,
            ));
        }
        let ly = TOP + 18.0 + 16.0 * k as f64;
        tris.extend(segment(
            (lx, ly),
            (lx + LEGEND_STROKE, ly),
            2.0,
            0.0,
            s.color,
        ));
    }
    let desc = SceneDesc {
        width: W as u32,
        height: H as u32,
        background: [1.0; 3],
        camera: None,
        cull_backfaces: false,
        meshes: Vec::new(),
        triangles: tris,
    };
    let mut img = match desc.validate() {
        Ok(scene) => render(&scene, &RenderOptions::default(), None)
            .unwrap_or_else(|_| Image::new(W as u32, H as u32)),
        Err(_) => {
            let mut blank = Image::new(W as u32, H as u32);
            blank.pixels.fill([1.0; 3]);
            blank
        }
    };
    let ink = [0.0; 3];
    let (title, scale) = fitted_title(&plot.title);
    let title_x = (W as i64 - text::width(&title, scale) as i64) / 2;
    text::draw(&mut img, title_x, 10, &title, scale, ink);
    let xl = (W as i64 - text::width(&plot.x_label, 1) as i64) / 2;
    text::draw(&mut img, xl, H as i64 - 18, &plot.x_label, 1, ink);
    text::draw(&mut img, 4, TOP as i64 - 14, &plot.y_label, 1, ink);
    for t in Frame::ticks(f.x0, f.x1) {
        let s = fmt_tick(t);
        text::draw(
            &mut img,
            f.px(t) as i64 - text::width(&s, 1) as i64 / 2,
            (H - BOTTOM) as i64 + 6,
            &s,
            1,
            ink,
        );
    }
    for t in Frame::ticks(f.y0, f.y1) {
        let s = fmt_tick(t);
        text::draw(
            &mut img,
            LEFT as i64 - 6 - text::width(&s, 1) as i64,
            f.py(t) as i64 - 4,
            &s,
            1,
            ink,
        );
    }
    for (k, name) in legend_names(plot).iter().enumerate() {
        let ly = TOP + 18.0 + 16.0 * k as f64;
        text::draw(
            &mut img,
            (lx + LEGEND_STROKE + LEGEND_GAP) as i64,
            ly as i64 - 4,
            name,
            1,
            ink,
        );
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Plot {
        Plot {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![Series {
                name: "a<b".into(),
                color: PALETTE[0],
                points: vec![(0.0, 0.0), (1.0, 2.0), (2.0, 1.0)],
            }],
        }
    }

    #[test]
    fn svg_is_well_formed_and_escaped() {
        let s = to_svg(&sample());
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert!(s.contains("a&lt;b"));
        assert_eq!(s.matches("<polyline").count(), 1);
    }

    #[test]
    fn image_draws_the_series_colour() {
        let img = to_image(&sample());
        assert_eq!((img.width, img.height), (800, 500));
        let blueish = img
            .pixels
            .iter()
            .filter(|p| p[2] > 0.6 && p[0] < 0.2)
            .count();
        assert!(blueish > 100, "{blueish}");
    }

    /// Issue 33: the pixel trace's title ran off the image and its legend covered the curves.
    /// The title fits the image at its scale, and the legend starts right of the frame (and
    /// of every curve, which stays inside it), in both the SVG and the PNG layout.
    #[test]
    fn the_title_fits_and_the_legend_is_beside_the_curves() {
        let mut plot = sample();
        plot.title = format!("{}: pixel (12, 34) over time", "/a/long/path/".repeat(12));
        plot.series.push(Series {
            name: "point:256:stochastic-with-a-long-name".into(),
            color: PALETTE[1],
            points: vec![(0.0, 1.0), (2.0, 0.5)],
        });
        let (title, scale) = fitted_title(&plot.title);
        assert_eq!(scale, 1);
        assert!(text::width(&title, scale) <= TITLE_ROOM && title.ends_with("..."));
        assert_eq!(fitted_title("short"), ("short".to_string(), 2));
        let f = Frame::of(&plot);
        assert!(f.px(f.x1) <= f.right + 1e-9 && f.right < legend_x(&plot));
        let widest = legend_names(&plot).iter().map(|n| text::width(n, 1)).max();
        assert!(legend_x(&plot) + LEGEND_STROKE + LEGEND_GAP + f64::from(widest.unwrap()) <= W);
        // In the PNG, the series' colour right of the frame is the legend's stroke alone (red
        // well above green: the 2 px stroke blends with the white around it; text is black).
        let img = to_image(&plot);
        let red = |x: u32, y: u32| {
            let p = img.pixels[(y * img.width + x) as usize];
            p[0] - p[1] > 0.3
        };
        let beside: Vec<(u32, u32)> = (0..img.height)
            .flat_map(|y| (f.right.ceil() as u32 + 2..img.width).map(move |x| (x, y)))
            .filter(|&(x, y)| red(x, y))
            .collect();
        let ly = TOP + 18.0 + 16.0;
        assert!(!beside.is_empty());
        assert!(
            beside
                .iter()
                .all(|&(x, y)| (f64::from(y) - ly).abs() < 3.0
                    && f64::from(x) >= legend_x(&plot) - 2.0),
            "{:?}",
            &beside[..beside.len().min(5)]
        );
        let svg = to_svg(&plot);
        assert!(svg.contains(&format!(r#"<line x1="{}""#, legend_x(&plot))));
        assert!(svg.contains("font-size=\"12\">") && svg.contains(&escape(&title)));
    }

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let t = Frame::ticks(-1.2, 1.2);
        assert_eq!(t, vec![-1.0, -0.5, 0.0, 0.5, 1.0]);
    }
}
