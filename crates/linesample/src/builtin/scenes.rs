//! The seven built-in scenes' generators (registered in [`super::BUILTINS`]).

use super::{scene, tri, BuiltinOptions};
use crate::sample::rng::SplitMix64;
use crate::scene::{SceneDesc, TriangleDesc};
use std::f64::consts::PI;

/// Default image sizes of the scenes (width, height).
const EDGE_SIZE: (u32, u32) = (64, 64);
const STARBURST_SIZE: (u32, u32) = (256, 256);
const COMB_SIZE: (u32, u32) = (128, 112);
const CHECKER_SIZE: (u32, u32) = (128, 128);
const TILES_SIZE: (u32, u32) = (64, 64);
const RANDOM_SIZE: (u32, u32) = (256, 256);
const DEEP_SIZE: (u32, u32) = (256, 256);
const SWAP_SIZE: (u32, u32) = (64, 64);

/// The image size of `o`, each side defaulting to `default`'s.
fn size(o: &BuiltinOptions, default: (u32, u32)) -> (u32, u32) {
    (o.width.unwrap_or(default.0), o.height.unwrap_or(default.1))
}

/// `√(w² + h²)`, exactly as `((w·w + h·h) as f64).sqrt()` (the squares are exact in `f64`),
/// without the `u32` overflow of that form beyond 46341 px.
fn diagonal(w: u32, h: u32) -> f64 {
    let (w, h) = (w as f64, h as f64);
    (w * w + h * h).sqrt()
}

/// What `count` means for scene `name` and the smallest value it may take: every built-in
/// refuses a count below its minimum the same way (`--count 0` emptied `comb` and `random`,
/// and was silently raised to 1 or 2 on the others). `tiles` needs cells of 2 px or more:
/// its jitter moves odd vertices by up to a fifth of a cell, and smaller cells would put
/// every vertex within a fraction of a pixel of its neighbours. `None` for a scene that
/// reads no count or an unknown name.
pub(super) fn count_meaning(name: &str) -> Option<(&'static str, u32)> {
    Some(match name {
        "starburst" | "spin" => ("spikes", 1),
        "comb" | "slide" => ("teeth", 1),
        "checker" => ("the square size in pixels", 1),
        "tiles" => ("the cell size in pixels", 2),
        "random" | "deep" => ("triangles", 1),
        _ => return None,
    })
}

/// How many triangles scene `name` will have with `o`, computed as its generator counts them
/// but without generating them, so that a count far beyond the limit is refused before
/// anything is allocated (`random --count 100000000` took 17 GB and 40 s to be refused).
/// `None` for an unknown name.
pub(super) fn triangle_count(name: &str, o: &BuiltinOptions) -> Option<f64> {
    let half_diagonal = |(w, h): (u32, u32)| diagonal(w, h) / 2.0;
    Some(match name {
        "edge" => 1.0,
        "starburst" | "spin" => o.count.unwrap_or(72) as f64,
        "swap" => 2.0,
        "comb" | "slide" => match o.count {
            Some(n) => n as f64,
            None => comb_teeth(size(o, COMB_SIZE).0) as f64,
        },
        "checker" => {
            let cell = o.count.unwrap_or(8) as f64;
            let k = ((half_diagonal(size(o, CHECKER_SIZE)) + 2.0 * cell) / cell).ceil();
            4.0 * k * k
        }
        "tiles" => {
            let cell = o.count.unwrap_or(4) as f64;
            let k = ((half_diagonal(size(o, TILES_SIZE)) + 4.0 + 2.0 * cell) / cell).ceil();
            8.0 * k * k
        }
        "random" | "deep" => o.count.unwrap_or(1000) as f64,
        _ => return None,
    })
}

/// One edge: a huge triangle whose one edge passes through the image centre shifted by
/// `offset` along the normal `n = (−sin θ, cos θ)`; the lit side is the `+n` side. Its other
/// edges lie 10 image sizes away.
pub(super) fn edge(o: &BuiltinOptions) -> SceneDesc {
    let (w, h) = size(o, EDGE_SIZE);
    let th = o.angle.to_radians();
    let (d, n) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
    let big = 10.0 * w.max(h) as f64;
    let p = [
        w as f64 / 2.0 + o.offset * n[0],
        h as f64 / 2.0 + o.offset * n[1],
    ];
    let at = |s: f64, u: f64| [p[0] + s * d[0] + u * n[0], p[1] + s * d[1] + u * n[1]];
    scene(
        w,
        h,
        vec![tri(at(-big, 0.0), at(big, 0.0), at(0.0, big), [1.0; 3])],
    )
}

/// Spikes from a common apex: spike `k` points at angle `angle + 360°·k/N`, has half-angle
/// 1.2° and length `L·(0.35 + 0.65·frac(0.618034·k))`, so lengths (the "scale") vary.
pub(super) fn starburst(o: &BuiltinOptions) -> SceneDesc {
    let (w, h) = size(o, STARBURST_SIZE);
    let n = o.count.unwrap_or(72);
    let c = [w as f64 / 2.0 + o.offset, h as f64 / 2.0 + o.offset];
    let reach = 0.48 * w.min(h) as f64;
    let half = 1.2f64.to_radians();
    let tris = (0..n)
        .map(|k| {
            let a = o.angle.to_radians() + 2.0 * PI * k as f64 / n as f64;
            let len = reach * (0.35 + 0.65 * (0.618_034 * k as f64).fract());
            let ray = |phi: f64| [c[0] + len * phi.cos(), c[1] + len * phi.sin()];
            tri(c, ray(a - half), ray(a + half), [1.0; 3])
        })
        .collect();
    scene(w, h, tris)
}

/// How far `spin` turns over the shutter, in degrees (clockwise on screen).
pub const SPIN_DEG: f64 = 8.0;

/// How far `slide` moves over the shutter, in pixels along x.
pub const SLIDE_PX: f64 = 9.5;

/// The starburst turning by [`SPIN_DEG`] about its centre over the shutter (issue 31):
/// each vertex moves on the chord from where the starburst at `--angle` has it to where the
/// starburst at `--angle + SPIN_DEG` has it (linear vertex motion, so a spike's far end
/// comes in by `1 − cos 4°` ≈ 0.24 % mid-shutter).
pub(super) fn spin(o: &BuiltinOptions) -> SceneDesc {
    let end = starburst(&BuiltinOptions {
        angle: o.angle + SPIN_DEG,
        ..*o
    });
    with_ends(starburst(o), end.triangles.iter().map(|t| t.v))
}

/// The comb sliding [`SLIDE_PX`] to the right over the shutter (issue 31).
pub(super) fn slide(o: &BuiltinOptions) -> SceneDesc {
    let s = comb(o);
    let ends: Vec<_> = s
        .triangles
        .iter()
        .map(|t| t.v.map(|p| [p[0] + SLIDE_PX, p[1], p[2]]))
        .collect();
    with_ends(s, ends)
}

/// Two triangles that swap depth order mid-shutter while they pass each other (issue 31):
/// a red one tilted in depth one way at `t = 0` and the other way at `t = 1`, moving right,
/// over a green one at constant depth moving left. `--offset` shifts both.
pub(super) fn swap(o: &BuiltinOptions) -> SceneDesc {
    let (w, h) = size(o, SWAP_SIZE);
    let (sx, sy) = (w as f64 / 64.0, h as f64 / 64.0);
    let at = |x: f64, y: f64, z: f64| [x * sx + o.offset, y * sy + o.offset, z];
    let red = TriangleDesc {
        v_end: Some([at(14.0, 8.0, 9.0), at(62.0, 16.0, 1.0), at(26.0, 58.0, 9.0)]),
        ..TriangleDesc::flat(
            [at(4.0, 8.0, 1.0), at(52.0, 16.0, 9.0), at(16.0, 58.0, 1.0)],
            [0.9, 0.15, 0.1],
        )
    };
    let green = TriangleDesc {
        v_end: Some([at(4.0, 50.0, 5.0), at(48.0, 44.0, 5.0), at(28.0, 4.0, 5.0)]),
        ..TriangleDesc::flat(
            [at(14.0, 50.0, 5.0), at(58.0, 44.0, 5.0), at(38.0, 4.0, 5.0)],
            [0.1, 0.8, 0.3],
        )
    };
    scene(w, h, vec![red, green])
}

/// `s` with its triangles' `v_end` set from `ends`, in order.
fn with_ends(mut s: SceneDesc, ends: impl IntoIterator<Item = [[f64; 3]; 3]>) -> SceneDesc {
    for (t, e) in s.triangles.iter_mut().zip(ends) {
        t.v_end = Some(e);
    }
    s
}

/// The comb's default number of teeth for an image `w` wide: as many as fit, 2 px from
/// each side.
fn comb_teeth(w: u32) -> u32 {
    ((w as f64 - 4.0) / 1.01).floor().max(1.0) as u32
}

/// Teeth side by side: tooth `k` has its base `[x₀ + 1.01k, x₀ + 1.01(k+1)]` on the line
/// `y = H − 6` and its apex 100 px above the base's midpoint.
pub(super) fn comb(o: &BuiltinOptions) -> SceneDesc {
    let (w, h) = size(o, COMB_SIZE);
    let pitch = 1.01;
    let n = o.count.unwrap_or(comb_teeth(w));
    let x0 = (w as f64 - n as f64 * pitch) / 2.0 + o.offset;
    let base = h as f64 - 6.0;
    let tris = (0..n)
        .map(|k| {
            let a = x0 + pitch * k as f64;
            tri(
                [a, base],
                [a + pitch, base],
                [a + pitch / 2.0, base - 100.0],
                [1.0; 3],
            )
        })
        .collect();
    scene(w, h, tris)
}

/// Rotates `p` by `angle` degrees about `c`, then shifts it by `(offset, offset)`.
fn place(p: [f64; 2], c: [f64; 2], o: &BuiltinOptions) -> [f64; 2] {
    let (s, co) = o.angle.to_radians().sin_cos();
    let (x, y) = (p[0] - c[0], p[1] - c[1]);
    [
        c[0] + co * x - s * y + o.offset,
        c[1] + s * x + co * y + o.offset,
    ]
}

/// White squares of a checkerboard of `count`-pixel squares (default 8), covering the image
/// at any rotation about its centre.
pub(super) fn checker(o: &BuiltinOptions) -> SceneDesc {
    let (w, h) = size(o, CHECKER_SIZE);
    let size = o.count.unwrap_or(8) as f64;
    let c = [w as f64 / 2.0, h as f64 / 2.0];
    let reach = diagonal(w, h) / 2.0 + 2.0 * size;
    let k = (reach / size).ceil() as i64;
    let mut tris = vec![];
    for iy in -k..k {
        for ix in -k..k {
            if (ix + iy).rem_euclid(2) != 0 {
                continue;
            }
            let corner = |dx: i64, dy: i64| {
                place(
                    [
                        c[0] + (ix + dx) as f64 * size,
                        c[1] + (iy + dy) as f64 * size,
                    ],
                    c,
                    o,
                )
            };
            let (a, b, cc, d) = (corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1));
            tris.push(tri(a, b, cc, [1.0; 3]));
            tris.push(tri(a, cc, d, [1.0; 3]));
        }
    }
    scene(w, h, tris)
}

/// A uniform number in `[0, 1)` as a fixed function of `x`, for deterministic jitter: the
/// first output of a SplitMix64 stream from state `x`.
fn hash(x: u64) -> f64 {
    SplitMix64::new(x).next_f64()
}

/// The colour of the `tiles` scene.
pub const TILES_COLOR: [f64; 3] = [0.8, 0.45, 0.2];

/// A watertight mesh over a grid of `count`-pixel cells (default 4), vertices at pixel
/// centres `(i + 0.5, j + 0.5)` before rotation; vertices with odd `i + j` are jittered by up
/// to a fifth of a cell, the others stay on pixel centres, so many edges lie exactly on pixel
/// centres. Cells split along alternating diagonals; every interior edge is shared by exactly
/// two triangles, which reference the identical vertex coordinates.
pub(super) fn tiles(o: &BuiltinOptions) -> SceneDesc {
    let (w, h) = size(o, TILES_SIZE);
    let cell = o.count.unwrap_or(4) as f64;
    let c = [w as f64 / 2.0, h as f64 / 2.0];
    let reach = diagonal(w, h) / 2.0 + 4.0 + 2.0 * cell;
    let k = (reach / cell).ceil() as i64;
    let n = (2 * k + 1) as usize;
    let mut verts = Vec::with_capacity(n * n);
    for iy in -k..=k {
        for ix in -k..=k {
            let mut p = [
                c[0].floor() + 0.5 + ix as f64 * cell,
                c[1].floor() + 0.5 + iy as f64 * cell,
            ];
            if (ix + iy).rem_euclid(2) == 1 {
                let seed = ((ix + 1000) as u64) << 32 | (iy + 1000) as u64;
                p[0] += (hash(seed) - 0.5) * 0.4 * cell;
                p[1] += (hash(seed ^ 0xABCD) - 0.5) * 0.4 * cell;
            }
            verts.push(place(p, c, o));
        }
    }
    let at = |x: usize, y: usize| verts[y * n + x];
    let mut tris = vec![];
    for y in 0..n - 1 {
        for x in 0..n - 1 {
            let (a, b, cc, d) = (at(x, y), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1));
            if (x + y) % 2 == 0 {
                tris.push(tri(a, b, cc, TILES_COLOR));
                tris.push(tri(a, cc, d, TILES_COLOR));
            } else {
                tris.push(tri(a, b, d, TILES_COLOR));
                tris.push(tri(b, cc, d, TILES_COLOR));
            }
        }
    }
    scene(w, h, tris)
}

/// `count` thin triangles (default 1000) scattered over the image, the benchmark's stress
/// scene: each has its apex at a uniformly random point, a random direction, a length of
/// 4–24 px and a base 0.2–1.2 px wide (so most cross several pixels but cover little of
/// each), a random constant depth in `[0, 1)` and a random grey-to-colour tint. The sequence
/// is a fixed function of the triangle index (SplitMix64), so the scene is the same on every
/// machine; the first `n` triangles of a larger count are the scene of count `n`.
pub(super) fn random(o: &BuiltinOptions) -> SceneDesc {
    let (w, h) = size(o, RANDOM_SIZE);
    let n = o.count.unwrap_or(1000);
    let tris = (0..n as u64)
        .map(|k| {
            let r = |m: u64| hash(k.wrapping_mul(8).wrapping_add(m) ^ 0x5EED_0000_0000);
            let apex = [r(0) * w as f64 + o.offset, r(1) * h as f64 + o.offset];
            let dir = r(2) * 2.0 * PI;
            let len = 4.0 + 20.0 * r(3);
            let half = 0.5 * (0.2 + r(4)) / len; // half-angle giving the base width
            let ray = |phi: f64| [apex[0] + len * phi.cos(), apex[1] + len * phi.sin()];
            let (b0, b1) = (ray(dir - half), ray(dir + half));
            let depth = r(5);
            let color = [0.2 + 0.8 * r(6), 0.2 + 0.8 * r(7), 0.6];
            TriangleDesc::flat(
                [
                    [apex[0], apex[1], depth],
                    [b0[0], b0[1], depth],
                    [b1[0], b1[1], depth],
                ],
                color,
            )
        })
        .collect();
    scene(w, h, tris)
}

/// `count` large triangles (default 1000) that overlap many times, the deep-scene stress
/// case of issue 30: each has a centre uniformly random in the image and its three vertices
/// uniformly within ±200/256 of the image's width and height of it (±200 px at 256²), a
/// random depth in `[1, 100]` at each vertex (so the triangles slope and interpenetrate) and a
/// random colour in `[0, 1]³`. A point of the image is covered by about an eighth of the
/// triangles (~120 at the default count). Interiors, CAD assemblies, foliage and particles
/// have this shape: most of what a sample meets is hidden. Deterministic as [`random`]
/// (SplitMix64 of the triangle index; the first `n` triangles are the scene of count `n`);
/// `offset` shifts every vertex along x and y.
pub(super) fn deep(o: &BuiltinOptions) -> SceneDesc {
    let (w, h) = size(o, DEEP_SIZE);
    let n = o.count.unwrap_or(1000);
    let (w, h) = (w as f64, h as f64);
    let spread = 200.0 / 256.0;
    let tris = (0..n as u64)
        .map(|k| {
            let r = |m: u64| hash(k.wrapping_mul(16).wrapping_add(m) ^ 0xDEE9_0000_0000);
            let centre = [r(0) * w + o.offset, r(1) * h + o.offset];
            let vertex = |m: u64| {
                [
                    centre[0] + (2.0 * r(m) - 1.0) * spread * w,
                    centre[1] + (2.0 * r(m + 1) - 1.0) * spread * h,
                    1.0 + 99.0 * r(m + 2),
                ]
            };
            TriangleDesc::flat([vertex(2), vertex(5), vertex(8)], [r(11), r(12), r(13)])
        })
        .collect();
    scene(w as u32, h as u32, tris)
}

#[cfg(test)]
mod tests {
    use super::super::{generate, BuiltinOptions, BUILTINS, MOVING_BUILTINS};

    #[test]
    fn every_builtin_validates() {
        for (name, _) in BUILTINS.iter().chain(&MOVING_BUILTINS) {
            for angle in [0.0, 17.0, 45.0] {
                let o = BuiltinOptions {
                    angle,
                    offset: 0.25,
                    ..Default::default()
                };
                let desc = generate(name, &o).unwrap();
                let scene = desc.validate().unwrap_or_else(|e| panic!("{name}: {e}"));
                let moves = MOVING_BUILTINS.iter().any(|b| b.0 == *name);
                assert_eq!(scene.is_moving(), moves, "{name}");
            }
        }
        let e = generate("nope", &BuiltinOptions::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "unknown built-in scene 'nope' (expected one of: edge, starburst, comb, checker, tiles, random, deep, spin, slide, swap)"
        );
        let nan = BuiltinOptions {
            angle: f64::NAN,
            ..Default::default()
        };
        let e = generate("edge", &nan).unwrap_err();
        assert_eq!(e.to_string(), "angle and offset must be finite");
    }

    #[test]
    fn comb_teeth_have_the_papers_size() {
        let d = generate("comb", &BuiltinOptions::default()).unwrap();
        let t = &d.triangles[3];
        assert!((t.v[1][0] - t.v[0][0] - 1.01).abs() < 1e-12);
        assert!((t.v[0][1] - t.v[2][1] - 100.0).abs() < 1e-12);
    }

    #[test]
    fn random_scene_is_deterministic_and_thin() {
        let o = |count| BuiltinOptions {
            count: Some(count),
            ..Default::default()
        };
        let small = generate("random", &o(10)).unwrap();
        let large = generate("random", &o(100)).unwrap();
        assert_eq!(small.triangles[..], large.triangles[..10]);
        for t in &large.triangles {
            let [a, b, c] = t.v;
            let area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs();
            let len = ((b[0] - a[0]).hypot(b[1] - a[1])).max((c[0] - a[0]).hypot(c[1] - a[1]));
            assert!((4.0..=24.0 + 1e-9).contains(&len), "{len}");
            // Base at most 1.2 px: area ≤ len · 1.2 / 2.
            assert!(area <= 0.6 * len + 1e-9, "{area} {len}");
        }
    }

    #[test]
    fn tiles_keep_some_vertices_on_pixel_centres() {
        let d = generate("tiles", &BuiltinOptions::default()).unwrap();
        let on_centre = d
            .triangles
            .iter()
            .flat_map(|t| t.v)
            .filter(|v| (v[0] - 0.5).fract() == 0.0 && (v[1] - 0.5).fract() == 0.0)
            .count();
        assert!(on_centre > 100);
    }
}
