//! The bench suite's large 3D mesh case: a flat-shaded torus of ≥ 10⁵ triangles seen through a
//! perspective camera, built in code (deterministic, no files).
//!
//! Design (why this scene):
//! - **A camera and world-space triangles**, so the bench covers the perspective setup path
//!   (`setup::prepare`: view transform, near clipping, projection), which none of the
//!   pixel-space built-ins reach.
//! - **Edges everywhere.** Each triangle has one colour, a tile colour times a wrapped
//!   ("half-") Lambert term of its face normal, which differs between any two faces of
//!   different normal, so every quad edge is a small colour step (each quad is an isosceles
//!   trapezoid, hence planar, so its diagonal carries none); the tiles (a checker of
//!   [`TILE`]×[`TILE`] quads in two colours) add strong edges, and the silhouette against the
//!   background adds more. Flat triangles are never split by the perspective colour setup
//!   (`docs/scene-format.md`), so the renderer sees exactly `2·major·minor` triangles.
//! - **Depth complexity about 2**: back faces are kept (`cull_backfaces: false`), so the far
//!   half of the torus is set up and binned and must lose on depth, as in a real scene without
//!   culling; the inner ring also hides parts of the far side.
//! - **Triangle size spans the interesting range**: at 512² the ≈ 10⁵ triangles cover about
//!   1.5 px² each on average (many sub-pixel), at 2048² about 16 times more.
//!
//! Geometry: a torus about the world `y` axis (y up), major radius [`MAJOR_RADIUS`], tube
//! radius [`MINOR_RADIUS`], `P(u, v) = ((R + r cos v) cos u, r sin v, (R + r cos v) sin u)`
//! with `u = 2π a/major`, `v = 2π b/minor`. Quad `(a, b)` is split into the triangles
//! `(P₀₀, P₀₁, P₁₁)` and `(P₀₀, P₁₁, P₁₀)` (indices `(Δa, Δb)`), whose normals
//! `(P₀₁ − P₀₀) × (P₁₁ − P₀₀)` point out of the tube (∂P/∂v × ∂P/∂u is outward), so front
//! faces wind counter-clockwise as seen from outside, the scene format's convention.

use linesample::camera::CameraDesc;
use linesample::scene::{SceneDesc, TriangleDesc};
use std::f64::consts::PI;

/// Segments around the torus axis in the bench case.
pub const MAJOR: u32 = 400;
/// Segments around the tube in the bench case (`2·MAJOR·MINOR` = 102 400 triangles).
pub const MINOR: u32 = 128;
/// Distance from the torus axis to the tube's centre (world units).
pub const MAJOR_RADIUS: f64 = 1.0;
/// Tube radius (world units).
pub const MINOR_RADIUS: f64 = 0.4;
/// Quads per side of a checker tile.
pub const TILE: u32 = 8;
/// Eye of the camera: above and in front of the torus, looking at its centre.
pub const EYE: [f64; 3] = [0.0, 2.0, 3.0];
/// Vertical field of view in degrees: the bounding sphere (radius 1.4 at distance √13 ≈ 3.61,
/// half-angle ≈ 22.8°) fits in the 25° half-angle with a margin.
pub const FOV_Y_DEG: f64 = 50.0;

/// Light direction (towards the light) for the Lambert term, normalized at use.
const LIGHT: [f64; 3] = [0.4, 1.0, 0.6];
/// The two tile colours (linear RGB).
const COLORS: [[f64; 3]; 2] = [[0.9, 0.35, 0.1], [0.1, 0.45, 0.85]];
/// Ambient part of the shade.
const AMBIENT: f64 = 0.15;

/// The torus scene at `width × height`, with `major × minor` quads (two triangles each).
pub fn torus(width: u32, height: u32, major: u32, minor: u32) -> SceneDesc {
    let (major, minor) = (major.max(3), minor.max(3));
    let point = |a: u32, b: u32| {
        let u = 2.0 * PI * (a % major) as f64 / major as f64;
        let v = 2.0 * PI * (b % minor) as f64 / minor as f64;
        let ring = MAJOR_RADIUS + MINOR_RADIUS * v.cos();
        [ring * u.cos(), MINOR_RADIUS * v.sin(), ring * u.sin()]
    };
    let mut triangles = Vec::with_capacity(2 * (major * minor) as usize);
    for a in 0..major {
        for b in 0..minor {
            let tile = ((a / TILE + b / TILE) % 2) as usize;
            let (p00, p01, p11, p10) = (
                point(a, b),
                point(a, b + 1),
                point(a + 1, b + 1),
                point(a + 1, b),
            );
            for v in [[p00, p01, p11], [p00, p11, p10]] {
                triangles.push(TriangleDesc::flat(v, shade(&v, COLORS[tile])));
            }
        }
    }
    SceneDesc {
        width,
        height,
        background: [0.05; 3],
        camera: Some(CameraDesc::Perspective {
            eye: EYE,
            target: [0.0; 3],
            up: [0.0, 1.0, 0.0],
            fov_y_deg: FOV_Y_DEG,
            near: None,
        }),
        cull_backfaces: false,
        triangles,
        meshes: Vec::new(),
    }
}

/// `color · (AMBIENT + (1 − AMBIENT)·(1 + n·l)/2)` with `n` the unit face normal and `l`
/// the unit light direction: the wrapped Lambert term, never clamped, so faces turned away
/// from the light still differ from each other (a clamped term would give them all one
/// colour and hide their edges).
fn shade(v: &[[f64; 3]; 3], color: [f64; 3]) -> [f64; 3] {
    let n = normal(v);
    let l = LIGHT;
    let len = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
    let wrapped = 0.5 * (1.0 + (n[0] * l[0] + n[1] * l[1] + n[2] * l[2]) / len);
    color.map(|c| c * (AMBIENT + (1.0 - AMBIENT) * wrapped))
}

/// Unit normal `(v₁ − v₀) × (v₂ − v₀)` normalized (counter-clockwise front).
pub fn normal(v: &[[f64; 3]; 3]) -> [f64; 3] {
    let e1 = [0, 1, 2].map(|k| v[1][k] - v[0][k]);
    let e2 = [0, 1, 2].map(|k| v[2][k] - v[0][k]);
    let n = [
        e1[1] * e2[2] - e1[2] * e2[1],
        e1[2] * e2[0] - e1[0] * e2[2],
        e1[0] * e2[1] - e1[1] * e2[0],
    ];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|x| x / len)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_size_has_over_1e5_triangles_all_valid() {
        let desc = torus(64, 64, MAJOR, MINOR);
        assert_eq!(desc.triangles.len(), 2 * (MAJOR * MINOR) as usize);
        assert!(desc.triangles.len() >= 100_000);
        // Validation rejects degenerate triangles and bad colours: all must pass.
        let scene = desc.validate().unwrap();
        assert_eq!(scene.triangles.len(), desc.triangles.len());
    }

    #[test]
    fn every_vertex_in_front_of_the_camera_and_inside_the_image() {
        // A small tessellation has the same bounding shape; 3% of a side of margin.
        let (w, h) = (300, 200);
        let scene = torus(w, h, 40, 16).validate().unwrap();
        let cam = scene.camera.unwrap();
        for t in &scene.triangles {
            for &v in &t.v {
                let view = cam.to_view(v);
                assert!(view.z > cam.near(), "{v} behind the near plane");
                let p = cam.project(view);
                assert!(
                    p.x > 0.03 * w as f64 && p.x < 0.97 * w as f64,
                    "{v} → x {}",
                    p.x
                );
                assert!(
                    p.y > 0.03 * h as f64 && p.y < 0.97 * h as f64,
                    "{v} → y {}",
                    p.y
                );
            }
        }
    }

    #[test]
    fn faces_wind_outward_and_quad_edges_carry_colour_steps() {
        let (major, minor) = (24, 12);
        let desc = torus(64, 64, major, minor);
        for t in &desc.triangles {
            // Outward: the normal points away from the tube's centre circle.
            let c = [0, 1, 2].map(|k| (t.v[0][k] + t.v[1][k] + t.v[2][k]) / 3.0);
            let r = (c[0] * c[0] + c[2] * c[2]).sqrt();
            let centre = [c[0] / r * MAJOR_RADIUS, 0.0, c[2] / r * MAJOR_RADIUS];
            let n = normal(&t.v);
            let out: f64 = (0..3).map(|k| n[k] * (c[k] - centre[k])).sum();
            assert!(out > 0.0, "inward face {:?}", t.v);
        }
        // Triangles are pushed quad by quad, b fastest: quad (a, b) starts at 2(a·minor + b).
        // Its neighbour across the edge b + 1 has another normal, hence another colour.
        let quad = |a: u32, b: u32| &desc.triangles[2 * (a * minor + b % minor) as usize];
        let mut same = 0;
        for a in 0..major {
            for b in 0..minor {
                if quad(a, b).color == quad(a, b + 1).color {
                    same += 1;
                }
            }
        }
        assert_eq!(same, 0, "tube-direction edges without a colour step");
    }
}
