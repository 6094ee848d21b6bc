//! Textured triangles through every method and engine (issue 17, items 1–2): a minified
//! checkerboard averages to its mean under line sampling, a magnified one shows its
//! sampler, a constant texture is the untextured colour, texture coordinates are
//! perspective-correct, the engines agree, and the references converge.

use super::*;
use crate::builtin::{checkerboard, generate_textured, textured_quad};
use crate::camera::{CameraDesc, Projection};
use crate::film::Image;
use crate::filter::FilterSpec;
use crate::frame::Frame;
use crate::method::analytic::{filter_triangles_with, FilterIntegrator, Scratch as AScratch};
use crate::method::line::textured::{by_cells, Cells, PieceSpan};
use crate::render::{render, RenderOptions};
use crate::scene::{Scene, TexCoords, Triangle};
use crate::setup::{ColorPlane, ScreenTexture};
use crate::texture::{Sampler, TexelFilter, Texture, Wrap};
use glam::{DVec2, DVec3};

fn sampler(mag: TexelFilter) -> Sampler {
    Sampler {
        wrap_u: Wrap::Repeat,
        wrap_v: Wrap::Repeat,
        mag,
    }
}

/// A pixel-space scene of `triangles` over black.
fn scene(width: u32, height: u32, triangles: Vec<Triangle>, textures: Vec<Texture>) -> Scene {
    Scene {
        width,
        height,
        background: DVec3::ZERO,
        camera: None,
        cull_backfaces: false,
        triangles,
        textures: textures.into_iter().map(Arc::new).collect(),
    }
}

fn draw(scene: &Scene, method: &str, engine: Option<Engine>) -> Image {
    let options = RenderOptions {
        method: method.parse().unwrap(),
        engine,
        ..Default::default()
    };
    render(scene, &options, None).unwrap()
}

/// Mean and standard deviation of the red channel.
fn stats(image: &Image) -> (f64, f64) {
    let v: Vec<f64> = image.pixels.iter().map(|p| f64::from(p[0])).collect();
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64;
    (mean, var.sqrt())
}

/// A 1-texel checkerboard (nearest sampler) minified eight times: level-0 texel
/// coordinates are the pixel coordinates times 8, turned by 7° about the image centre (an
/// unturned one puts every pixel centre on a texel corner). The quad covers the image and
/// 3 px around it, so no pixel sees an edge.
fn minified_checker() -> Scene {
    let side = 256;
    let (sin, cos) = 7f64.to_radians().sin_cos();
    let uv = |p: DVec2| {
        let d = p - DVec2::splat(16.0);
        DVec2::new(cos * d.x + sin * d.y, -sin * d.x + cos * d.y) * 8.0 / f64::from(side)
    };
    let quad = textured_quad([-3.0, -3.0, 35.0, 35.0], 0, uv);
    let tex = checkerboard(side, [0.0; 3], [1.0; 3], sampler(TexelFilter::Nearest));
    scene(32, 32, quad.to_vec(), vec![tex])
}

/// The bar: line sampling averages a minified 1-texel checkerboard to its mean
/// 0.5 within 0.02, with a standard deviation below 0.02 across pixels (its mip level 3 is
/// the mean exactly, so both come out near 0); point-sampled lookups (`regular`) see texels
/// 0 or 1, about half each: mean near 0.5, deviation near 0.5.
#[test]
fn a_minified_checkerboard_averages_to_its_mean_under_line_sampling() {
    let s = minified_checker();
    for method in ["line", "line:corrected", "line:4", "line:hybrid"] {
        let (mean, sd) = stats(&draw(&s, method, None));
        assert!((mean - 0.5).abs() < 0.02, "{method}: mean {mean}");
        assert!(sd < 0.02, "{method}: deviation {sd}");
    }
    let regular = draw(&s, "regular", None);
    assert!(regular.pixels.iter().all(|p| p[0] == 0.0 || p[0] == 1.0));
    let (mean, sd) = stats(&regular);
    assert!((mean - 0.5).abs() < 0.15, "regular: mean {mean}");
    assert!(sd > 0.4, "regular: deviation {sd}");
}

/// An 8×8 checkerboard of 0 and 1 magnified to 8 px per texel, axis-aligned: along a row
/// through texel centres, a linear sampler ramps 0 → 1 over 8 px (steps of 1/8 at most,
/// the filter only smooths them), a nearest one jumps at each texel edge (a step above
/// 0.5 between the two pixels beside it: the filter's blur of a unit step over 1 px) and is
/// flat between (pixels 2 px or more from an edge are exactly 0 or 1).
#[test]
fn a_magnified_texture_shows_its_sampler() {
    let row = |mag, method: &str| {
        let quad = textured_quad([-3.0, -3.0, 67.0, 19.0], 0, |p| p / 64.0);
        let tex = checkerboard(8, [0.0; 3], [1.0; 3], sampler(mag));
        let image = draw(&scene(64, 16, quad.to_vec(), vec![tex]), method, None);
        // Row 4: y = 4.5, texel row 0's centre.
        (0..64)
            .map(|i| f64::from(image.get(i, 4)[0]))
            .collect::<Vec<_>>()
    };
    let max_step = |v: &[f64]| {
        v.windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .fold(0.0, f64::max)
    };
    let flat = |v: &[f64]| v.iter().filter(|&&x| x == 0.0 || x == 1.0).count();
    for method in ["line", "line:corrected", "analytic", "regular"] {
        let (linear, nearest) = (
            row(TexelFilter::Linear, method),
            row(TexelFilter::Nearest, method),
        );
        assert!(max_step(&linear) <= 0.125 + 1e-6, "{method}: {linear:?}");
        assert!(max_step(&nearest) > 0.5, "{method}: {nearest:?}");
        // Linear: exactly 0 or 1 only near texel centres (one pixel per texel at most, and
        // only where a centre falls on a pixel centre); nearest: plateaus.
        assert!(flat(&linear) <= 8, "{method}: {linear:?}");
        assert!(flat(&nearest) >= 32, "{method}: {nearest:?}");
    }
}

/// Overlapping flat triangles in pixel space, some textured with a constant texture `c`
/// (nearest sampler) and white, against the same triangles untextured with colour `c`.
fn constant_pair() -> (Scene, Scene) {
    let c = [0.5f32, 0.25, 0.75];
    let tris = [
        ([[1.0, 1.0, 0.5], [22.0, 4.0, 0.5], [6.0, 18.0, 0.5]], true),
        (
            [[4.0, 2.0, 0.2], [20.0, 16.0, 0.8], [2.0, 12.0, 0.4]],
            false,
        ),
        (
            [[10.0, 0.0, 0.3], [23.0, 19.0, 0.3], [12.0, 19.0, 0.3]],
            true,
        ),
    ];
    let mk = |textured: bool| {
        let triangles = tris
            .iter()
            .map(|&(v, tex)| {
                let v = v.map(DVec3::from_array);
                match (tex, textured) {
                    (true, true) => Triangle {
                        v_end: None,
                        v,
                        colors: [DVec3::ONE; 3],
                        tex: Some(TexCoords {
                            texture: 0,
                            uv: [
                                DVec2::new(0.1, 0.2),
                                DVec2::new(3.7, -1.0),
                                DVec2::new(0.5, 2.5),
                            ],
                        }),
                    },
                    (true, false) => Triangle::new(v, [DVec3::from_array(c.map(f64::from)); 3]),
                    (false, _) => Triangle::new(v, [DVec3::new(0.2, 0.9, 0.4); 3]),
                }
            })
            .collect();
        let tex = Texture::new(4, 4, vec![c; 16], sampler(TexelFilter::Nearest)).unwrap();
        scene(24, 20, triangles, if textured { vec![tex] } else { vec![] })
    };
    (mk(true), mk(false))
}

/// A constant texture `c` on a white triangle is the untextured colour `c`: bit for bit
/// for the point estimators and the analytic reference (the texture is `c` exactly, the
/// deviation from it exactly 0); to 1e-12 for line sampling in f64 (the textured piece's
/// exact part is summed piece by piece where untextured pieces of one colour are merged),
/// hence to one f32 rounding (6e-8) in the images.
#[test]
fn a_constant_texture_renders_as_the_untextured_colour() {
    let (textured, plain) = constant_pair();
    for (method, engine) in [
        ("regular", Some(Engine::Scanline)),
        ("regular", Some(Engine::Pixel)),
        ("point:16", None),
        ("analytic", None),
    ] {
        let (a, b) = (
            draw(&textured, method, engine),
            draw(&plain, method, engine),
        );
        assert!(a == b, "{method}: {}", a.max_abs_diff(&b));
    }
    for method in ["line", "line:corrected", "line:4", "line:hybrid"] {
        let (a, b) = (draw(&textured, method, None), draw(&plain, method, None));
        assert!(
            a.max_abs_diff(&b) <= 6e-8,
            "{method}: {}",
            a.max_abs_diff(&b)
        );
    }
    // The line estimator's f64 values.
    let spec = FilterSpec::default();
    let (fa, fb) = (
        Frame::new(&textured, &spec).unwrap(),
        Frame::new(&plain, &spec).unwrap(),
    );
    let r = fa.filter().radius();
    let (ga, gb) = (fa.grid(r), fb.grid(r));
    let ea = LineEstimator::new(fa.triangles(), &ga, fa.filter(), DVec3::ZERO);
    let eb = LineEstimator::new(fb.triangles(), &gb, fb.filter(), DVec3::ZERO);
    let (mut sa, mut sb) = Default::default();
    let mut worst = 0.0f64;
    for j in 0..20 {
        for i in 0..24 {
            let d = ea.pixel(i, j, &mut sa).value - eb.pixel(i, j, &mut sb).value;
            worst = worst.max(d.abs().max_element());
        }
    }
    assert!(worst <= 1e-12, "{worst}");
}

/// Under a perspective camera, a tilted textured quad (a floor running from behind the eye,
/// so near-plane clipping cuts it, to 40 units ahead) gives at each pixel centre the `(u, v)`
/// of the point where the pixel's ray meets it, to 1e-9; and regular sampling shows the
/// texture there.
#[test]
fn texture_coordinates_are_perspective_correct() {
    let (w, h) = (40u32, 30u32);
    let cam = CameraDesc::Perspective {
        eye: [0.0, 0.0, 0.0],
        target: [0.0, -0.4, -1.0],
        up: [0.0, 1.0, 0.0],
        fov_y_deg: 60.0,
        near: None,
    }
    .validate(w, h)
    .unwrap();
    let corners = [
        DVec3::new(-4.0, -1.0, 2.0),
        DVec3::new(4.0, -1.0, 2.0),
        DVec3::new(4.0, -1.5, -40.0),
        DVec3::new(-4.0, -1.5, -40.0),
    ];
    let uvs = [
        DVec2::new(0.0, 1.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(1.0, 0.0),
        DVec2::new(0.0, 0.0),
    ];
    let tri = |k: [usize; 3]| Triangle {
        v_end: None,
        v: k.map(|i| corners[i]),
        colors: [DVec3::ONE; 3],
        tex: Some(TexCoords {
            texture: 0,
            uv: k.map(|i| uvs[i]),
        }),
    };
    let texels = (0..64 * 64)
        .map(|k| [(k % 64) as f32 / 63.0, (k / 64) as f32 / 63.0, 0.5])
        .collect();
    let tex = Texture::new(64, 64, texels, sampler(TexelFilter::Linear)).unwrap();
    let mut s = scene(w, h, vec![tri([0, 1, 2]), tri([0, 2, 3])], vec![tex]);
    s.camera = Some(cam);
    let frame = Frame::new(&s, &FilterSpec::default()).unwrap();
    let regular = draw(&s, "regular", None);
    let Projection::Perspective { tan_half_fov, .. } = cam.projection else {
        unreachable!()
    };
    let mut checked = 0;
    for j in 0..h {
        for i in 0..w {
            let (x, y) = (f64::from(i) + 0.5, f64::from(j) + 0.5);
            let Some(t) = frame.triangles().iter().find(|t| t.contains(x, y)) else {
                continue;
            };
            let src = &s.triangles[t.source as usize];
            let ndc = DVec2::new(x / f64::from(w) * 2.0 - 1.0, 1.0 - y / f64::from(h) * 2.0);
            let dir = cam.forward
                + cam.right * (ndc.x * tan_half_fov * cam.aspect)
                + cam.up * (ndc.y * tan_half_fov);
            let [p0, p1, p2] = src.v;
            let normal = (p1 - p0).cross(p2 - p0);
            let hit = cam.eye + dir * ((p0 - cam.eye).dot(normal) / dir.dot(normal));
            // Barycentric weights of the hit in the world-space triangle.
            let area = normal.length_squared();
            let b1 = (hit - p0).cross(p2 - p0).dot(normal) / area;
            let b2 = (p1 - p0).cross(hit - p0).dot(normal) / area;
            let uv = src.tex.unwrap().uv;
            let exact = uv[0] * (1.0 - b1 - b2) + uv[1] * b1 + uv[2] * b2;
            let got = t.tex.as_ref().unwrap().uv(x, y);
            assert!(
                (got - exact).abs().max_element() < 1e-9,
                "({i}, {j}): {got} vs {exact}"
            );
            let want = s.textures[0].sample(exact.x, exact.y);
            let seen = DVec3::from_array(regular.get(i, j).map(f64::from));
            assert!((seen - want).abs().max_element() < 1e-6, "({i}, {j})");
            checked += 1;
        }
    }
    assert!(checked > 300, "{checked}");
    // Near-plane clipping cut both triangles (the two near corners are behind the eye): one
    // kept a triangle, the other a quad, set up as two.
    assert_eq!(frame.triangles().len(), 3);
}

/// The scanline engine cuts textured pieces out of its spans and reads them as the
/// per-pixel engine does ([`crate::method::line::textured::by_cells`]): on the textured
/// built-in, the line methods agree to the engines' tolerance (1e-5: the scanline engine's
/// intermediate images are `f32`, `engine::scanline::tests`), regular sampling bit for bit.
/// (Random textured scenes: `engine::scanline::tests::textured_scenes_agree`.)
#[test]
fn the_engines_agree_on_textured_scenes() {
    let o = BuiltinOptions {
        width: Some(48),
        height: Some(24),
        ..Default::default()
    };
    let s = generate_textured("texture-checker", &o).unwrap();
    for method in ["line", "line:corrected", "regular", "line:hybrid"] {
        let a = draw(&s, method, Some(Engine::Scanline));
        let b = draw(&s, method, Some(Engine::Pixel));
        let tolerance = if method == "regular" { 0.0 } else { 1e-5 };
        assert!(
            a.max_abs_diff(&b) <= tolerance,
            "{method}: {}",
            a.max_abs_diff(&b)
        );
    }
}

/// The line rule for textured pieces ([`by_cells`]) against what it approximates: the
/// filter × colour × texture integrated over the strip of the footprint the piece stands
/// for (its places along the sample, all of the filter's extent across it), by the midpoint
/// rule on 160 × 80 points (about 10 points a texel on the minified checker, so good to
/// ~1e-3 there and far better on the others). Pieces of the
/// built-in's textures: minified with a nearest sampler (a 1-texel checker at 8 texels a
/// pixel), hashed noise minified 8× (whose mip levels are not constant), magnified 8× with
/// a linear sampler and with a nearest one; at least 60 pieces each, along both axes, whole
/// and cut, whose footprints lie inside their triangle.
/// Measured (`--nocapture`): 3.3e-3 (minified checker: the reads' mip levels average it),
/// 1.7e-2 (minified noise), 1.4e-3 (magnified linear), 9.2e-2 (magnified nearest: texel
/// edges across the sample fall between the reads); asserted below twice those.
#[test]
fn textured_pieces_against_the_strip_integral() {
    let o = BuiltinOptions {
        width: Some(64),
        height: Some(32),
        ..Default::default()
    };
    let s = generate_textured("texture-checker", &o).unwrap();
    let frame = Frame::new(&s, &FilterSpec::default()).unwrap();
    let f = frame.filter();
    let cells = Cells::new(f);
    let r = f.radius();
    let nearest_mag = {
        let mut t = (*s.textures[1]).clone();
        t.sampler.mag = TexelFilter::Nearest;
        Arc::new(t)
    };
    // The strip integral of one piece, the texture on level 0 (what `analytic` reads).
    let strip = |tex: &ScreenTexture, span: &PieceSpan, colour: &ColorPlane| {
        let (t0, t1) = span.places;
        let across = DVec2::new(-span.unit.y, span.unit.x);
        let (n, m) = (160, 80);
        let mut sum = DVec3::ZERO;
        for i in 0..n {
            let t = t0 + (t1 - t0) * (f64::from(i) + 0.5) / f64::from(n);
            for k in 0..m {
                let a = -r + 2.0 * r * (f64::from(k) + 0.5) / f64::from(m);
                let w = f.evaluate(t, a);
                if w == 0.0 {
                    continue;
                }
                let p = span.center + span.unit * t + across * a;
                sum += colour.at(p.x, p.y) * tex.sample(p.x, p.y) * w;
            }
        }
        sum * ((t1 - t0) / f64::from(n)) * (2.0 * r / f64::from(m))
    };
    let piece = |tri: &crate::setup::ScreenTriangle, tex: &ScreenTexture| {
        let (mut worst, mut pieces) = (0.0f64, 0);
        for k in 0..40 {
            let c = DVec2::new(
                tri.bounds[0] + 2.0 + 0.87 * f64::from(k),
                3.0 + 0.67 * f64::from(k),
            );
            // Footprints inside the triangle only: near its edges the rule reads the texture
            // on the edge instead of past it (`an_atlas_island_is_read_only_inside_its_triangle`
            // in linesample-bench), where the strip integral reads past it.
            let inside = [(-1.5, -1.5), (1.5, -1.5), (-1.5, 1.5), (1.5, 1.5)]
                .iter()
                .all(|&(dx, dy)| tri.edges.iter().all(|e| e.eval(c.x + dx, c.y + dy) > 0.0));
            if !inside {
                continue;
            }
            pieces += 6;
            for unit in [DVec2::X, DVec2::Y] {
                for (a, b) in [(-1.0, 1.0), (-0.6, 0.3), (0.1, 0.9)] {
                    let span = PieceSpan {
                        center: c,
                        unit,
                        places: (a, b),
                        positions: (a, b),
                    };
                    // A colour gradient along the piece, with a box that never clamps it.
                    let plane = ColorPlane {
                        lo: DVec3::splat(-1e9),
                        hi: DVec3::splat(1e9),
                        base: DVec3::ONE,
                        dx: DVec3::splat(0.01),
                        dy: DVec3::splat(0.02),
                        origin: c,
                    };
                    let (c0, c1) = (plane.at(c.x, c.y), plane.dx * unit.x + plane.dy * unit.y);
                    let got = by_cells(f, &cells, (tex, &tri.edges), &span, (&plane, (c0, c1)));
                    let d = got - strip(tex, &span, &plane);
                    worst = worst.max(d.abs().max_element());
                }
            }
        }
        assert!(pieces >= 60, "{pieces} pieces inside");
        worst
    };
    let tris = frame.triangles();
    let minified = tris.iter().find(|t| t.source == 0).unwrap();
    let magnified = tris.iter().find(|t| t.source == 2).unwrap();
    let tex_min = minified.tex.as_deref().unwrap();
    let tex_mag = magnified.tex.as_deref().unwrap();
    let mut tex_near = tex_mag.clone();
    tex_near.texture = nearest_mag;
    // A minified texture whose mip levels are not constant: hashed noise, 256², on the
    // minified quad's coordinates (8 texels per pixel).
    let noise = {
        let texels = (0..256u32 * 256)
            .map(|k| {
                let h = k.wrapping_mul(2_654_435_761).rotate_left(13) ^ k;
                [
                    (h % 1000) as f32 / 999.0,
                    ((h / 1000) % 1000) as f32 / 999.0,
                    0.5,
                ]
            })
            .collect();
        Texture::new(256, 256, texels, sampler(TexelFilter::Linear)).unwrap()
    };
    let mut tex_noise = tex_min.clone();
    tex_noise.texture = Arc::new(noise);
    tex_noise.planes.base *= 2.0;
    tex_noise.planes.dx *= 2.0;
    tex_noise.planes.dy *= 2.0;
    tex_noise.planes.base.z = 1.0;
    tex_noise.planes.dx.z = 0.0;
    tex_noise.planes.dy.z = 0.0;
    let (e_min, e_noise, e_lin, e_near) = (
        piece(minified, tex_min),
        piece(minified, &tex_noise),
        piece(magnified, tex_mag),
        piece(magnified, &tex_near),
    );
    println!("textured pieces against the strip integral: minified checker {e_min:.2e}, minified noise {e_noise:.2e}, magnified linear {e_lin:.2e}, magnified nearest {e_near:.2e}");
    assert!(e_min < 6.6e-3 && e_noise < 4.0e-2, "{e_min} {e_noise}");
    assert!(e_lin < 4.0e-3 && e_near < 0.17, "{e_lin} {e_near}");
}

/// The analytic reference on textured pixels converges: refining its quadrature four times
/// changes no pixel of the textured built-in by more than 2e-4 (measured 7.8e-5, from the
/// magnified quad's linear sampler, where the remainder's panels cross the truncated
/// Gaussian's edge; the minified quad's nearest sampler is integrated exactly).
#[test]
fn the_textured_analytic_reference_converges() {
    let o = BuiltinOptions {
        width: Some(16),
        height: Some(8),
        ..Default::default()
    };
    let s = generate_textured("texture-checker", &o).unwrap();
    let frame = Frame::new(&s, &FilterSpec::default()).unwrap();
    let r = frame.filter().radius();
    let grid = frame.grid(r);
    let integ = FilterIntegrator::new(frame.filter());
    let mut scratch = AScratch::default();
    let mut worst = 0.0f64;
    for j in 0..8 {
        for i in 0..16 {
            let c = DVec2::new(f64::from(i) + 0.5, f64::from(j) + 0.5);
            let cands = grid.candidates(i, j);
            let at = |panels, scratch: &mut AScratch| {
                filter_triangles_with(
                    frame.triangles(),
                    cands.iter().copied(),
                    c,
                    &integ,
                    DVec3::ZERO,
                    panels,
                    scratch,
                )
            };
            let d = at(1, &mut scratch) - at(4, &mut scratch);
            worst = worst.max(d.abs().max_element());
        }
    }
    println!("analytic texture quadrature, refinement 1 vs 4: {worst:.2e}");
    assert!(worst < 2e-4, "{worst}");
}

/// The figures of `docs/results.md` ("Textures"): RMSE against `analytic` and render times
/// on `builtin:texture-checker`, the whole image and each half (minified, magnified), with
/// `point:1024` against `analytic` as the check on the reference. Run with
/// `cargo test --release -p linesample --lib texture_figures -- --ignored --nocapture`.
#[test]
#[ignore = "measurement: prints the figures of docs/results.md"]
fn texture_figures() {
    use crate::compare::{run, Comparison};
    use crate::metrics::rmse;
    let o = BuiltinOptions {
        width: Some(128),
        height: Some(64),
        ..Default::default()
    };
    let s = generate_textured("texture-checker", &o).unwrap();
    let methods = [
        "line",
        "line:corrected",
        "line:hybrid",
        "point:16",
        "point:1024",
        "regular",
    ];
    let c = Comparison {
        scene: &s,
        methods: methods.iter().map(|m| m.parse().unwrap()).collect(),
        reference: Method::Analytic,
        filter: FilterSpec::default(),
        seed: 1,
    };
    let out = run(&c, |_| {}).unwrap();
    let half = |image: &Image, left: bool| {
        let mut h = Image::new(64, 64);
        for j in 0..64 {
            for i in 0..64 {
                h.set(i, j, image.get(if left { i } else { i + 64 }, j));
            }
        }
        h
    };
    println!("reference analytic: {:.3} s", out.reference_seconds);
    println!("| method | RMSE | RMSE minified (left) | RMSE magnified (right) | time (s) |");
    println!("|---|---|---|---|---|");
    for (row, image) in out.rows.iter().zip(&out.images) {
        let r = |left| rmse(&half(image, left), &half(&out.reference, left)).unwrap();
        println!(
            "| `{}` | {:.5} | {:.5} | {:.5} | {:.3} |",
            row.method,
            row.summary.as_ref().unwrap().rmse,
            r(true),
            r(false),
            row.seconds
        );
    }
}

/// The memory estimate counts each textured triangle's texture planes.
#[test]
fn the_memory_estimate_counts_texture_planes() {
    use crate::frame::MemoryEstimate;
    let (textured, plain) = constant_pair();
    let (a, b) = (MemoryEstimate::of(&textured), MemoryEstimate::of(&plain));
    let planes = std::mem::size_of::<crate::setup::ScreenTexture>() as u64;
    assert_eq!(a.triangles, b.triangles + 2 * planes);
    assert_eq!((a.image, a.lists), (b.image, b.lists));
}
