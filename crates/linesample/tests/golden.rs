//! Golden images: small renders of every built-in scene, checked in and compared.
//!
//! # What
//!
//! Every built-in scene ([`BUILTINS`]) at 40×32 pixels × every method (`line`,
//! `line:corrected`, `line:hybrid`, `regular`, `point:16` stratified, `point:4:random`,
//! `analytic`, `line:4`, `line:4:stochastic`) with the default Gaussian filter; `line`,
//! `line:corrected`, `line:hybrid` and `regular` on both engines. Then, for
//! `starburst` and `checker`, the `box`, `tent` and `mitchell` filters with the methods that use
//! a filter and accept it (`line` on both engines, `point:16`, `point:4:random`, `analytic`;
//! `line:corrected` and `line:hybrid` are Gaussian-only, and `regular` ignores the filter). Seed 0. [`cases`] lists
//! them; each is one file `tests/golden/<case>.exr`.
//!
//! # Storage
//!
//! OpenEXR, three `f32` channels (R, G, B), ZIP compression: the rendered linear values
//! exactly, lossless, small, and viewable in any EXR viewer. (The `exr` crate is already a
//! dependency of the CLI, so it costs no new crate.)
//!
//! # Tolerance
//!
//! A case passes when every channel of every pixel is within [`TOLERANCE`] = 1e-5 of the
//! golden value (absolute; values are in [0, 1]). On one machine the renders are
//! deterministic, so a passing run is normally bit-identical (the test prints how many cases
//! are not); the slack covers another platform's libm (`exp`, `erf`, `atan2`, … may differ in
//! the last place, and the differences propagate through tables and sums), and is the
//! tolerance to which the scanline and per-pixel engines are tested to agree
//! (`method::scanline::tests`). Set `LINESAMPLE_GOLDEN_EXACT=1` to require bit-identical
//! images instead (tolerance 0: what a pure refactoring must keep).
//!
//! A failure message gives, per case, the largest absolute difference, how many pixels
//! differ beyond the tolerance (and how many differ at all), and the worst pixel with both
//! values. It writes `<target>/golden-diff/<case>.diff.png` (an 8-bit heat map of the
//! per-pixel largest channel difference, scaled so the largest is white) and
//! `<case>.actual.exr` (the new render), and names that folder.
//!
//! # Regenerating
//!
//! ```text
//! LINESAMPLE_BLESS=1 cargo test -p linesample --test golden
//! ```
//!
//! rewrites every golden image from the current code and deletes files in `tests/golden/`
//! that no case produces. A missing golden image fails the test (it never passes silently).
//! See `docs/testing.md`.

use linesample::builtin::{self, BuiltinOptions, BUILTINS};
use linesample::{render, Engine, FilterKind, FilterSpec, Image, Method, RenderOptions};
use std::path::{Path, PathBuf};

/// Image size of every case.
const SIZE: (u32, u32) = (40, 32);

/// Largest accepted absolute difference per channel (see the module documentation).
const TOLERANCE: f32 = 1e-5;

/// Seed of the stochastic methods.
const SEED: u64 = 0;

/// The render options of one case: the only place that builds [`RenderOptions`], so that a
/// change of its fields is adapted here. `engine` is `None` for methods that have a single
/// engine (point sampling, analytic), which are then rendered with the default.
fn options(method: Method, filter: FilterKind, engine: Option<Engine>) -> RenderOptions {
    RenderOptions {
        method,
        filter: FilterSpec::of(filter),
        seed: SEED,
        engine,
        max_pieces: None,
    }
}

/// One golden image.
struct Case {
    /// Built-in scene name.
    scene: &'static str,
    /// Method, as [`Method::from_str`](std::str::FromStr) reads it.
    method: &'static str,
    /// Filter family (default parameters).
    filter: FilterKind,
    /// Engine, for the methods that have two.
    engine: Option<Engine>,
}

impl Case {
    /// The file stem: `<scene>_<method>_<filter>[_<engine>]`, `:` written as `-`.
    fn name(&self) -> String {
        let mut s = format!(
            "{}_{}_{}",
            self.scene,
            self.method.replace(':', "-"),
            self.filter.name()
        );
        if let Some(e) = self.engine {
            s.push('_');
            s.push_str(e.name());
        }
        s
    }

    fn render(&self) -> Image {
        let o = BuiltinOptions {
            width: Some(SIZE.0),
            height: Some(SIZE.1),
            // 200 deep triangles cover each pixel ~25 times: deep enough for culling to
            // drop most segments, quick in a debug build.
            count: (self.scene == "deep").then_some(200),
            ..Default::default()
        };
        let scene = builtin::generate(self.scene, &o)
            .unwrap()
            .validate()
            .unwrap();
        let method: Method = self.method.parse().unwrap();
        render(&scene, &options(method, self.filter, self.engine), None)
            .unwrap_or_else(|e| panic!("{}: {e}", self.name()))
    }
}

/// Methods with two engines.
const TWO_ENGINES: [&str; 4] = ["line", "line:corrected", "line:hybrid", "regular"];
/// Methods with one engine.
const ONE_ENGINE: [&str; 3] = ["point:16", "point:4:random", "analytic"];
/// Methods with one engine that take the Gaussian only (the `N`-direction line samples).
const GAUSSIAN_ONLY: [&str; 2] = ["line:4", "line:4:stochastic"];
/// Scenes also rendered with the other filters.
const FILTER_SCENES: [&str; 2] = ["starburst", "checker"];

/// Every case, in a fixed order.
fn cases() -> Vec<Case> {
    let mut v = Vec::new();
    let engines = [Some(Engine::Scanline), Some(Engine::Pixel)];
    for (scene, _) in BUILTINS {
        for method in TWO_ENGINES {
            for engine in engines {
                v.push(Case {
                    scene,
                    method,
                    filter: FilterKind::Gaussian,
                    engine,
                });
            }
        }
        for method in ONE_ENGINE.into_iter().chain(GAUSSIAN_ONLY) {
            v.push(Case {
                scene,
                method,
                filter: FilterKind::Gaussian,
                engine: None,
            });
        }
    }
    for scene in FILTER_SCENES {
        for filter in [FilterKind::Box, FilterKind::Tent, FilterKind::Mitchell] {
            for engine in engines {
                v.push(Case {
                    scene,
                    method: "line",
                    filter,
                    engine,
                });
            }
            for method in ONE_ENGINE {
                v.push(Case {
                    scene,
                    method,
                    filter,
                    engine: None,
                });
            }
        }
    }
    v
}

fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden")
}

/// `<target>/golden-diff`, beside cargo's `<target>/tmp`.
fn diff_dir() -> PathBuf {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    tmp.parent().unwrap_or(tmp).join("golden-diff")
}

fn env_flag(name: &str) -> bool {
    std::env::var_os(name).is_some_and(|v| !v.is_empty() && v != "0")
}

fn write_exr(image: &Image, path: &Path) {
    use exr::prelude::{Encoding, SpecificChannels, Vec2, WritableImage};
    let w = image.width as usize;
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let p = image.pixels[y * w + x];
        (p[0], p[1], p[2])
    });
    exr::prelude::Image::from_encoded_channels(
        (w, image.height as usize),
        Encoding::SMALL_LOSSLESS,
        channels,
    )
    .write()
    .non_parallel()
    .to_file(path)
    .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
}

fn read_exr(path: &Path) -> Result<Image, String> {
    let img = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |size, _| (size.width(), vec![[0f32; 3]; size.area()]),
        |px: &mut (usize, Vec<[f32; 3]>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            let w = px.0;
            px.1[pos.y() * w + pos.x()] = [r, g, b];
        },
    )
    .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let size = img.layer_data.size;
    Ok(Image {
        width: size.width() as u32,
        height: size.height() as u32,
        pixels: img.layer_data.channel_data.pixels.1,
    })
}

/// How a render differs from its golden image.
struct Diff {
    /// Largest absolute channel difference (infinite where either value is NaN).
    max: f32,
    /// Pixels with a channel difference above the tolerance.
    over: usize,
    /// Pixels not bit-identical.
    changed: usize,
    /// The worst pixel `(i, j)`.
    worst: (u32, u32),
    /// Per pixel, the largest channel difference.
    map: Vec<f32>,
}

fn compare(expected: &Image, actual: &Image, tolerance: f32) -> Diff {
    let mut d = Diff {
        max: 0.0,
        over: 0,
        changed: 0,
        worst: (0, 0),
        map: Vec::with_capacity(actual.pixels.len()),
    };
    for (k, (e, a)) in expected.pixels.iter().zip(&actual.pixels).enumerate() {
        let m = (0..3)
            .map(|c| {
                let x = (e[c] - a[c]).abs();
                if x.is_nan() {
                    f32::INFINITY
                } else {
                    x
                }
            })
            .fold(0.0, f32::max);
        let bits = |p: &[f32; 3]| p.map(f32::to_bits);
        if bits(e) != bits(a) {
            d.changed += 1;
        }
        if m > tolerance {
            d.over += 1;
        }
        if m > d.max {
            d.max = m;
            let w = actual.width as usize;
            d.worst = ((k % w) as u32, (k / w) as u32);
        }
        d.map.push(m);
    }
    d
}

/// A black → red → yellow → white ramp, `t` in [0, 1].
fn heat(t: f32) -> [u8; 3] {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        1.0
    };
    let ch = |lo: f32| ((3.0 * t - lo).clamp(0.0, 1.0) * 255.0).round() as u8;
    [ch(0.0), ch(1.0), ch(2.0)]
}

/// Writes the heat map of `d` as an 8-bit RGB PNG.
fn write_heat_map(d: &Diff, (w, h): (u32, u32), path: &Path) {
    let finite_max = d
        .map
        .iter()
        .copied()
        .filter(|x| x.is_finite())
        .fold(0.0, f32::max);
    let scale = if finite_max > 0.0 { finite_max } else { 1.0 };
    let bytes: Vec<u8> = d.map.iter().flat_map(|&m| heat(m / scale)).collect();
    let file = std::fs::File::create(path)
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().unwrap();
    writer.write_image_data(&bytes).unwrap();
    writer.finish().unwrap();
}

/// Checks one case; `Err` describes the failure (after writing the diff files).
fn check(case: &Case, actual: &Image, tolerance: f32) -> Result<bool, String> {
    let name = case.name();
    let path = golden_dir().join(format!("{name}.exr"));
    if !path.exists() {
        return Err(format!(
            "{name}: golden image {} is missing; create it with \
             LINESAMPLE_BLESS=1 cargo test -p linesample --test golden",
            path.display()
        ));
    }
    let expected = read_exr(&path)?;
    let dir = diff_dir();
    let save_actual = || {
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(format!("{name}.actual.exr"));
        write_exr(actual, &p);
        p
    };
    if (expected.width, expected.height) != (actual.width, actual.height) {
        let p = save_actual();
        return Err(format!(
            "{name}: size {}×{} differs from the golden {}×{}; render written to {}",
            actual.width,
            actual.height,
            expected.width,
            expected.height,
            p.display()
        ));
    }
    let d = compare(&expected, actual, tolerance);
    if d.over == 0 {
        return Ok(d.changed == 0);
    }
    let actual_path = save_actual();
    let heat_path = dir.join(format!("{name}.diff.png"));
    write_heat_map(&d, (actual.width, actual.height), &heat_path);
    let (i, j) = d.worst;
    Err(format!(
        "{name}: max abs difference {:e} > tolerance {tolerance:e}; {} of {} pixels differ \
         beyond it ({} not bit-identical); worst pixel ({i}, {j}): golden {:?}, rendered {:?}; \
         diff heat map {}, render {}",
        d.max,
        d.over,
        actual.pixels.len(),
        d.changed,
        expected.get(i, j),
        actual.get(i, j),
        heat_path.display(),
        actual_path.display(),
    ))
}

#[test]
fn golden_images() {
    let cases = cases();
    let dir = golden_dir();
    let names: Vec<String> = cases.iter().map(Case::name).collect();
    {
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "case names must be unique");
    }
    let stale: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.file_stem()
                        .and_then(|s| s.to_str())
                        .is_none_or(|s| !names.iter().any(|n| n == s))
                })
                .collect()
        })
        .unwrap_or_default();

    if env_flag("LINESAMPLE_BLESS") {
        std::fs::create_dir_all(&dir).unwrap();
        for case in &cases {
            write_exr(&case.render(), &dir.join(format!("{}.exr", case.name())));
        }
        for p in &stale {
            std::fs::remove_file(p).unwrap();
        }
        eprintln!(
            "blessed {} golden images in {}; removed {} stale files",
            cases.len(),
            dir.display(),
            stale.len()
        );
        return;
    }

    let tolerance = if env_flag("LINESAMPLE_GOLDEN_EXACT") {
        0.0
    } else {
        TOLERANCE
    };
    let mut failures = Vec::new();
    let mut inexact = Vec::new();
    for case in &cases {
        match check(case, &case.render(), tolerance) {
            Ok(true) => {}
            Ok(false) => inexact.push(case.name()),
            Err(e) => failures.push(e),
        }
    }
    let failed_cases = failures.len();
    for p in &stale {
        failures.push(format!(
            "{}: no case produces this file; remove it, or bless (which removes it)",
            p.display()
        ));
    }
    eprintln!(
        "golden: {} cases, {} bit-identical, {} within tolerance {tolerance:e} but not \
         bit-identical{}, {} failures",
        cases.len(),
        cases.len() - inexact.len() - failed_cases,
        inexact.len(),
        if inexact.is_empty() {
            String::new()
        } else {
            format!(" ({})", inexact.join(", "))
        },
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{failed_cases} of {} golden cases failed, {} stale files (diff images in {}; to \
         accept the new images run LINESAMPLE_BLESS=1 cargo test -p linesample --test golden):\n{}",
        cases.len(),
        stale.len(),
        diff_dir().display(),
        failures.join("\n")
    );
}

#[test]
fn comparison_reports_the_worst_pixel() {
    let a = Image::new(4, 3);
    let mut b = a.clone();
    b.set(2, 1, [0.0, 0.5, 0.0]);
    b.set(0, 2, [2e-6, 0.0, 0.0]);
    let d = compare(&a, &b, TOLERANCE);
    assert_eq!((d.max, d.over, d.changed, d.worst), (0.5, 1, 2, (2, 1)));
    b.set(3, 0, [f32::NAN, 0.0, 0.0]);
    let d = compare(&a, &b, TOLERANCE);
    assert_eq!((d.max, d.over, d.worst), (f32::INFINITY, 2, (3, 0)));
    assert_eq!(heat(0.0), [0, 0, 0]);
    assert_eq!(heat(1.0), [255, 255, 255]);
}
