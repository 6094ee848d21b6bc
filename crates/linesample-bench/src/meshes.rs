//! Real meshes in code (issue 29): a smooth-shaded torus, a fan seen edge-on, a sphere
//! full of slivers as old scanners' exporters leave them, a texture to put on them and a
//! cube moving over the shutter (issue 31), so that the frontier's mesh cases and the tests
//! need no files. Each of issue 29's is shaded as `--shade headlight` shades a mesh with
//! normals, Gouraud: a vertex's colour is a tint times `max(0, n·l)`, `n` its analytic normal and `l` the unit direction to the eye, so that
//! the colour planes of slivers seen edge-on at the silhouette are steep (the case that
//! made `line:corrected` overshoot). Back faces are kept.

use glam::{DVec2, DVec3};
use linesample::camera::CameraDesc;
use linesample::scene::{TexCoords, TriangleDesc};
use linesample::texture::{Sampler, TexelFilter, Texture};
use linesample::{Scene, SceneDesc};
use std::f64::consts::PI;
use std::sync::Arc;

/// `tint·max(0, n·l)` with `l` the unit direction from `p` to the eye: Lambert for a point
/// light at the eye (the headlight before it was raised off the view axis; the steepest
/// gradients at a silhouette, where `n·l` goes to 0).
fn headlight(n: DVec3, p: DVec3, eye: DVec3) -> DVec3 {
    DVec3::new(0.9, 0.8, 0.7) * n.dot((eye - p).normalize()).max(0.0)
}

/// A torus about the `z` axis seen by a perspective camera, smooth-shaded as `--shade
/// headlight` shades: each vertex's colour is `tint·max(0, n·l)` with `n` its analytic
/// normal and `l` the unit direction to the eye, back faces kept.
pub fn smooth_torus(size: u32, major: u32, minor: u32, eye: [f64; 3]) -> SceneDesc {
    let (big, small) = (1.0, 0.35);
    let eye_v = DVec3::from_array(eye);
    let vertex = |a: u32, b: u32| {
        let u = 2.0 * PI * f64::from(a % major) / f64::from(major);
        let v = 2.0 * PI * f64::from(b % minor) / f64::from(minor);
        let n = DVec3::new(v.cos() * u.cos(), v.cos() * u.sin(), v.sin());
        let centre = DVec3::new(big * u.cos(), big * u.sin(), 0.0);
        let p = centre + n * small;
        (p, headlight(n, p, eye_v))
    };
    let mut triangles = Vec::new();
    for a in 0..major {
        for b in 0..minor {
            let q = [
                vertex(a, b),
                vertex(a + 1, b),
                vertex(a + 1, b + 1),
                vertex(a, b + 1),
            ];
            for idx in [[0, 1, 2], [0, 2, 3]] {
                triangles.push(TriangleDesc {
                    v_end: None,
                    v: idx.map(|k| q[k].0.to_array()),
                    color: [1.0; 3],
                    colors: Some(idx.map(|k| q[k].1.to_array())),
                });
            }
        }
    }
    camera_scene(size, eye, [0.0, 0.0, 1.0], triangles)
}

/// `n` boxes (12 flat triangles each) of random sizes and colours packed into the cube
/// `[−1, 1]³`, overlapping and nested, seen in perspective from outside with back faces kept:
/// a CAD assembly with its insides, the 3D deep scene of issue 30 (a ray from the eye passes
/// through many boxes; nearly everything a sample meets is hidden). Each face is its box's
/// colour times a fixed shade per axis, so that faces read apart. Deterministic (SplitMix64
/// of the box index); the first `k` boxes of a larger count are the scene of count `k`.
pub fn boxes(size: u32, n: u32) -> SceneDesc {
    let hash = |x: u64| {
        let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut triangles = Vec::with_capacity(12 * n as usize);
    for k in 0..u64::from(n) {
        let r = |m: u64| hash(k.wrapping_mul(16).wrapping_add(m) ^ 0xB0C5_0000);
        let half = DVec3::new(0.05 + 0.3 * r(0), 0.05 + 0.3 * r(1), 0.05 + 0.3 * r(2));
        let centre = DVec3::new(2.0 * r(3) - 1.0, 2.0 * r(4) - 1.0, 2.0 * r(5) - 1.0);
        let tint = DVec3::new(0.2 + 0.8 * r(6), 0.2 + 0.8 * r(7), 0.2 + 0.8 * r(8));
        let corner = |i: usize| (centre + half * DVec3::from_array(cube_corner(i))).to_array();
        for (q, shade) in BOX_FACES {
            let color = (tint * shade).to_array();
            for idx in [[0, 1, 2], [0, 2, 3]] {
                triangles.push(TriangleDesc {
                    v_end: None,
                    v: idx.map(|j| corner(q[j])),
                    color,
                    colors: None,
                });
            }
        }
    }
    camera_scene(size, [2.6, 1.9, 3.4], [0.0, 1.0, 0.0], triangles)
}

/// A box's faces by axis and side, as corner indices (bit 0 of an index is x, 1 is y, 2 is
/// z), each with its shade (0.6, 0.8, 1 by axis) so that the faces read apart.
const BOX_FACES: [([usize; 4], f64); 6] = [
    ([0, 2, 6, 4], 0.6),
    ([1, 3, 7, 5], 0.6),
    ([0, 1, 5, 4], 0.8),
    ([2, 3, 7, 6], 0.8),
    ([0, 1, 3, 2], 1.0),
    ([4, 5, 7, 6], 1.0),
];

/// Corner `i` of the cube `[−1, 1]³`: bit 0 of `i` sets x, bit 1 y, bit 2 z (1: +1, 0: −1),
/// as [`BOX_FACES`] numbers them.
fn cube_corner(i: usize) -> [f64; 3] {
    let s = |b: usize| if i >> b & 1 == 1 { 1.0 } else { -1.0 };
    [s(0), s(1), s(2)]
}

/// The cube `[−1, 1]³` seen from a corner in perspective, each face its own copy of
/// `texture` (`(u, v)` from 0 to 1 across it) times a shade per axis (0.6, 0.8, 1), back
/// faces kept: 12 textured triangles, the textured box of issue 29.
pub fn textured_box(size: u32, texture: Arc<Texture>) -> Result<Scene, linesample::SceneError> {
    let quad_uv = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)].map(|(u, v)| DVec2::new(u, v));
    let split = [[0, 1, 2], [0, 2, 3]];
    let mut triangles = Vec::with_capacity(12);
    for (q, shade) in BOX_FACES {
        for idx in split {
            triangles.push(TriangleDesc {
                v_end: None,
                v: idx.map(|j| cube_corner(q[j])),
                color: [shade; 3],
                colors: None,
            });
        }
    }
    let mut scene = camera_scene(size, [2.6, 1.9, 3.4], [0.0, 1.0, 0.0], triangles).validate()?;
    for (k, t) in scene.triangles.iter_mut().enumerate() {
        t.tex = Some(TexCoords {
            texture: 0,
            uv: split[k % 2].map(|j| quad_uv[j]),
        });
    }
    scene.textures = vec![texture];
    Ok(scene)
}

/// A fan of `n` triangles about the `y` axis (each from the axis out to radius 1, at angles
/// spread over a half turn), seen along `z`: the ones near 90° are seen edge-on, as slivers
/// whose vertex colours differ strongly across a width of a fraction of a pixel.
pub fn edge_on_fan(size: u32, n: u32) -> SceneDesc {
    let mut triangles = Vec::new();
    for k in 0..n {
        let a = PI * (f64::from(k) + 0.5) / f64::from(n);
        let out = [a.cos(), 0.0, a.sin()];
        let colors = [
            [1.0, 0.0, 0.2],
            [0.0, 1.0, 0.9],
            [f64::from(k % 2), 0.5, 1.0 - f64::from(k % 2)],
        ];
        triangles.push(TriangleDesc {
            v_end: None,
            v: [[0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [out[0], 0.2, out[2]]],
            color: [1.0; 3],
            colors: Some(colors),
        });
    }
    camera_scene(size, [0.3, 0.2, 4.0], [0.0, 1.0, 0.0], triangles)
}

/// A square `size²` scene of `triangles` seen from `eye` towards the origin with the `up`
/// hint, 45° vertical field of view, on a dark blue background.
pub fn camera_scene(
    size: u32,
    eye: [f64; 3],
    up: [f64; 3],
    triangles: Vec<TriangleDesc>,
) -> SceneDesc {
    SceneDesc {
        width: size,
        height: size,
        background: [0.05, 0.1, 0.2],
        camera: Some(CameraDesc::Perspective {
            eye,
            target: [0.0; 3],
            up,
            fov_y_deg: 45.0,
            near: None,
        }),
        cull_backfaces: false,
        triangles,
        meshes: Vec::new(),
    }
}

/// A sphere of radius about 1 (a gentle bump on it), `major × minor` quads of two triangles,
/// each triangle split into three at a point a fraction `1e-4`, `1e-3` or `0.02` of the way
/// from a point of one edge to the opposite vertex, as old scanners' exporters left them:
/// two of the three are slivers, which the silhouette shows edge-on. Smooth-shaded by the
/// headlight with the sphere's analytic normals at the vertices, so that a sliver's colours
/// differ across a width far below a pixel (the colour gradient is steep).
pub fn scanned_sphere(size: u32, major: u32, minor: u32, eye: [f64; 3]) -> SceneDesc {
    let eye_v = DVec3::from_array(eye);
    let point = |a: f64, b: f64| {
        let (u, v) = (2.0 * PI * a / f64::from(major), PI * b / f64::from(minor));
        let r = 1.0 + 0.05 * (5.0 * u).sin() * (3.0 * v).sin();
        DVec3::new(v.sin() * u.cos(), v.cos(), v.sin() * u.sin()) * r
    };
    // The sphere's normal (the bump's is left out: it only has to be smooth).
    let shade = |p: DVec3| headlight(p.normalize(), p, eye_v);
    let fractions = [1e-4, 1e-3, 0.02];
    let mut triangles = Vec::new();
    let mut k = 0usize;
    for a in 0..major {
        for b in 0..minor {
            let (a, b) = (f64::from(a), f64::from(b));
            let q = [
                point(a, b),
                point(a + 1.0, b),
                point(a + 1.0, b + 1.0),
                point(a, b + 1.0),
            ];
            for idx in [[0, 1, 2], [0, 2, 3]] {
                let [p, r, s] = idx.map(|i| q[i]);
                k += 1;
                let along = 0.2 + 0.6 * ((k * 7) % 11) as f64 / 10.0;
                let m = p.lerp(r, along);
                let split = m.lerp(s, fractions[k % 3]);
                for tri in [[p, r, split], [r, s, split], [s, p, split]] {
                    // The poles' quads have a side of zero length.
                    if (tri[1] - tri[0]).cross(tri[2] - tri[0]).length() < 1e-12 {
                        continue;
                    }
                    triangles.push(TriangleDesc {
                        v_end: None,
                        v: tri.map(|v| v.to_array()),
                        color: [1.0; 3],
                        colors: Some(tri.map(|v| shade(v).to_array())),
                    });
                }
            }
        }
    }
    camera_scene(size, eye, [0.0, 1.0, 0.0], triangles)
}

/// `scene` with every triangle textured by `texture`, its texture coordinates those of a
/// torus about `z` (the angle about `z` and the angle about the tube's centre line, each a
/// turn per unit; the seam's triangles run back across the texture, which is still only
/// its texels).
pub fn textured(mut scene: Scene, texture: Arc<Texture>) -> Scene {
    let uv = |p: DVec3| {
        let around = p.y.atan2(p.x);
        let tube = p.z.atan2(p.truncate().length() - 1.0);
        DVec2::new(around / (2.0 * PI), tube / (2.0 * PI))
    };
    for t in &mut scene.triangles {
        t.tex = Some(TexCoords {
            texture: 0,
            uv: t.v.map(uv),
        });
    }
    scene.textures = vec![texture];
    scene
}

/// A `size²` texture of hashed texels in `[0.1, 1]` (each channel its own byte of a
/// multiplicative hash of the texel's index), sampled by `mag`, repeating.
pub fn noise_texture(size: u32, mag: TexelFilter) -> Arc<Texture> {
    let texels = (0..size * size)
        .map(|k| {
            let h = k.wrapping_mul(2_654_435_761);
            [0, 8, 16].map(|s| 0.1 + 0.9 * ((h >> s) & 255) as f32 / 255.0)
        })
        .collect();
    let sampler = Sampler {
        mag,
        ..Sampler::default()
    };
    Arc::new(Texture::new(size, size, texels, sampler).expect("a valid texture"))
}

/// The cube `[−1, 1]³` of [`textured_box`]'s view, untextured (its faces shaded 0.6, 0.8, 1
/// by axis), moving over the shutter (issue 31): it turns 30° about its vertical axis, from
/// −15° to +15°, while it slides 0.8 units along `x`, from −0.4 to +0.4 (each vertex
/// linearly between its two ends, as `v_end` moves it; its silhouette travels about a
/// tenth of the image). A moving mesh under a camera, for the frontier.
pub fn moving_cube(size: u32) -> SceneDesc {
    let corner = |i: usize, turn: f64, slide: f64| {
        let [x, y, z] = cube_corner(i);
        let (sin, cos) = turn.to_radians().sin_cos();
        [cos * x + sin * z + slide, y, -sin * x + cos * z]
    };
    let mut triangles = Vec::with_capacity(12);
    for (q, shade) in BOX_FACES {
        for idx in [[0, 1, 2], [0, 2, 3]] {
            triangles.push(TriangleDesc {
                v: idx.map(|j| corner(q[j], -15.0, -0.4)),
                v_end: Some(idx.map(|j| corner(q[j], 15.0, 0.4))),
                color: [shade; 3],
                colors: None,
            });
        }
    }
    camera_scene(size, [2.6, 1.9, 3.4], [0.0, 1.0, 0.0], triangles)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_meshes_are_valid_scenes_of_the_sizes_asked() {
        let torus = smooth_torus(32, 12, 6, [0.0, -3.2, 1.6])
            .validate()
            .unwrap();
        assert_eq!(torus.triangles.len(), 2 * 12 * 6);
        let fan = edge_on_fan(32, 5).validate().unwrap();
        assert_eq!(fan.triangles.len(), 5);
        let cube = textured_box(32, noise_texture(4, TexelFilter::Linear)).unwrap();
        assert_eq!(cube.triangles.len(), 12);
        assert!(cube.triangles.iter().all(|t| t.tex.is_some()));
        // Two quads a row at each pole lose one of their three triangles' worth of area:
        // the triangles there with a side of zero length are left out.
        let sphere = scanned_sphere(32, 8, 4, [0.4, 0.9, 3.2])
            .validate()
            .unwrap();
        assert!(sphere.triangles.len() < 3 * 2 * 8 * 4);
        assert!(sphere.triangles.len() >= 3 * 2 * 8 * 2);
        // Headlight colours: the tint times a cosine, never above the tint.
        for t in &torus.triangles {
            for c in t.colors {
                assert!(c.x >= 0.0 && c.x <= 0.9 && c.y <= 0.8 && c.z <= 0.7, "{c}");
            }
        }
        let textured = textured(torus, noise_texture(8, TexelFilter::Linear));
        assert!(textured.triangles.iter().all(|t| t.tex.is_some()));
        assert_eq!(textured.textures.len(), 1);
    }
}
