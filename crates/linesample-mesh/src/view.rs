//! Cameras for mesh scenes: building one from command-line choices, framing a scene's
//! bounds (`--fit`), and headlight shading (`--shade headlight`).
//!
//! Framing uses a bounding sphere (centre of the axis-aligned box, radius the farthest
//! vertex from it: not the smallest sphere, but within a factor √3 of it and stable), keeps
//! the view direction and up vector, and places the eye so the sphere fits the narrower of
//! the two fields of view: distance `d = r / sin(θ/2)` for the half-angle θ/2 of the narrower
//! field (a sphere seen from distance `d` subtends the half-angle `asin(r/d)`), with `r` the
//! sphere's radius times [`FRAME_MARGIN`] so that the model keeps a margin from the border.
//! The near plane goes to half the distance to the sphere, so nothing in the scene is clipped.

use crate::normals;
use glam::DVec3;
use linesample::camera::CameraDesc;
use linesample::Scene;

/// A bounding sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre.
    pub center: DVec3,
    /// Radius (positive).
    pub radius: f64,
}

impl Sphere {
    /// The sphere around `points` (see the module doc); `None` for no points or one point.
    pub fn around(points: &[DVec3]) -> Option<Sphere> {
        let first = *points.first()?;
        let (lo, hi) = points
            .iter()
            .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let center = (lo + hi) / 2.0;
        let radius = points
            .iter()
            .map(|p| p.distance(center))
            .fold(0.0, f64::max);
        (radius > 0.0 && radius.is_finite()).then_some(Sphere { center, radius })
    }
}

/// The projection kind asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Perspective.
    Perspective,
    /// Orthographic.
    Orthographic,
}

/// Camera choices from the command line; `None` keeps the scene's value (or the default).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CameraRequest {
    /// Projection kind.
    pub kind: Option<Kind>,
    /// Eye position.
    pub eye: Option<[f64; 3]>,
    /// Point looked at.
    pub target: Option<[f64; 3]>,
    /// Up hint.
    pub up: Option<[f64; 3]>,
    /// Vertical field of view, degrees (perspective).
    pub fov_y_deg: Option<f64>,
    /// Frame the scene's bounds.
    pub fit: bool,
    /// A named view (`--view`), applied by [`crate::source`] through
    /// [`crate::view_preset::apply`] before [`resolve`].
    pub preset: Option<ViewPreset>,
}

impl CameraRequest {
    /// True when nothing was asked.
    pub fn is_empty(&self) -> bool {
        *self == CameraRequest::default()
    }
}

/// Default vertical field of view, degrees.
pub const DEFAULT_FOV_Y_DEG: f64 = 45.0;

/// The default view of a mesh without a camera: looking down −z (from +z), +y up, framed.
pub fn default_camera(sphere: &Sphere, aspect: f64) -> CameraDesc {
    let base = CameraDesc::Perspective {
        eye: (sphere.center + DVec3::Z).to_array(),
        target: sphere.center.to_array(),
        up: [0.0, 1.0, 0.0],
        fov_y_deg: DEFAULT_FOV_Y_DEG,
        near: None,
    };
    fit(&base, sphere, aspect)
}

fn parts(c: &CameraDesc) -> (DVec3, DVec3, DVec3) {
    match c {
        CameraDesc::Perspective {
            eye, target, up, ..
        }
        | CameraDesc::Orthographic {
            eye, target, up, ..
        } => (
            DVec3::from_array(*eye),
            DVec3::from_array(*target),
            DVec3::from_array(*up),
        ),
    }
}

/// How much larger than the bounding sphere the framing is: the sphere fills 1/1.1 of the
/// narrower field, so that a model framed by default, by `--fit` or by `--view` keeps a
/// small margin from the image border (a box seen along its diagonal touched it: its
/// corners lie on the sphere).
pub const FRAME_MARGIN: f64 = 1.1;

/// `camera` moved (same direction, up and field of view) to frame `sphere`, widened by
/// [`FRAME_MARGIN`], at `aspect` (width / height).
pub fn fit(camera: &CameraDesc, sphere: &Sphere, aspect: f64) -> CameraDesc {
    let (eye, target, up) = parts(camera);
    let dir = (target - eye).try_normalize().unwrap_or(DVec3::NEG_Z);
    let (c, r) = (sphere.center, sphere.radius * FRAME_MARGIN);
    match camera {
        CameraDesc::Perspective { fov_y_deg, .. } => {
            let half_y = fov_y_deg.to_radians() / 2.0;
            let half_x = (half_y.tan() * aspect).atan();
            let d = r / half_y.min(half_x).sin();
            CameraDesc::Perspective {
                eye: (c - dir * d).to_array(),
                target: c.to_array(),
                up: up.to_array(),
                fov_y_deg: *fov_y_deg,
                near: Some(((d - r) / 2.0).max(d * 1e-6)),
            }
        }
        CameraDesc::Orthographic { .. } => CameraDesc::Orthographic {
            eye: (c - dir * 2.0 * r).to_array(),
            target: c.to_array(),
            up: up.to_array(),
            height: 2.0 * r * (1.0 / aspect).max(1.0),
        },
    }
}

/// The camera from the scene's `base` (if any) and the request. `sphere` bounds the
/// world-space geometry (needed for `fit` and when there is no camera at all, which implies
/// framing). Returns `Ok(None)` when there is no camera and none is needed.
pub fn resolve(
    base: Option<&CameraDesc>,
    req: &CameraRequest,
    sphere: Option<&Sphere>,
    aspect: f64,
) -> Result<Option<CameraDesc>, String> {
    if req.is_empty() {
        return Ok(base.cloned());
    }
    // Checked here, before framing divides by tan(fov/2): a zero field of view would put the
    // eye at infinity and be blamed on it ("camera.eye: [NaN, NaN, inf]").
    if let Some(fov) = req.fov_y_deg {
        if !(fov.is_finite() && fov > 0.0 && fov < 180.0) {
            return Err(format!("fov must be in (0, 180) degrees, got {fov}"));
        }
    }
    let default_target = sphere.map_or(DVec3::ZERO, |s| s.center);
    let (b_eye, b_target, b_up) = match base {
        Some(c) => {
            let (e, t, u) = parts(c);
            (Some(e), t, u)
        }
        None => (None, default_target, DVec3::Y),
    };
    let target = req.target.map_or(b_target, DVec3::from_array);
    let eye = req.eye.map(DVec3::from_array).or(b_eye);
    // Without an eye from anywhere, look down −z and frame the bounds.
    let must_fit = req.fit || eye.is_none();
    let eye = eye.unwrap_or(target + DVec3::Z);
    let up = req.up.map_or(b_up, DVec3::from_array);
    let base_kind = match base {
        Some(CameraDesc::Orthographic { .. }) => Kind::Orthographic,
        _ => Kind::Perspective,
    };
    let kind = req.kind.unwrap_or(base_kind);
    let fov = req.fov_y_deg.or(match base {
        Some(CameraDesc::Perspective { fov_y_deg, .. }) => Some(*fov_y_deg),
        _ => None,
    });
    let cam = match kind {
        Kind::Perspective => CameraDesc::Perspective {
            eye: eye.to_array(),
            target: target.to_array(),
            up: up.to_array(),
            fov_y_deg: fov.unwrap_or(DEFAULT_FOV_Y_DEG),
            near: match base {
                Some(CameraDesc::Perspective { near, .. }) => *near,
                _ => None,
            },
        },
        Kind::Orthographic => {
            if req.fov_y_deg.is_some() {
                return Err("fov applies to a perspective camera".into());
            }
            // Keep the framing at the target: the perspective view's height there.
            let height = match base {
                Some(CameraDesc::Orthographic { height, .. }) => *height,
                _ => {
                    let f = fov.unwrap_or(DEFAULT_FOV_Y_DEG).to_radians() / 2.0;
                    2.0 * eye.distance(target) * f.tan()
                }
            };
            CameraDesc::Orthographic {
                eye: eye.to_array(),
                target: target.to_array(),
                up: up.to_array(),
                height,
            }
        }
    };
    if must_fit {
        let s = sphere.ok_or("cannot frame the scene: it has no world-space geometry")?;
        return Ok(Some(fit(&cam, s, aspect)));
    }
    Ok(Some(cam))
}

/// Ambient term of headlight shading, so faces seen edge-on stay visible.
pub const HEADLIGHT_AMBIENT: f64 = 0.1;

/// Where the headlight sits, in the camera's frame: `l ∝ back + UP·up − SIDE·right`, a
/// distant light behind the eye, raised and to the left of the view axis by
/// `atan(√(UP² + SIDE²)) ≈ 27°`, as viewers and studio lights place it. At the eye itself
/// (`l = back`) the three faces of a box seen along its diagonal, the default view of
/// many models, are at one angle to the light and shade alike: a flat grey hexagon
/// (issue 29). Raised and to the side, they take three shades (tested).
pub const HEADLIGHT_UP: f64 = 0.4;
/// See [`HEADLIGHT_UP`].
pub const HEADLIGHT_SIDE: f64 = 0.3;

/// The unit direction towards the headlight for camera `cam` (see [`HEADLIGHT_UP`]).
pub fn headlight_direction(cam: &linesample::camera::Camera) -> DVec3 {
    (-cam.forward + cam.up * HEADLIGHT_UP - cam.right * HEADLIGHT_SIDE).normalize()
}

/// Headlight shading: every vertex colour is multiplied by
/// `HEADLIGHT_AMBIENT + (1 − HEADLIGHT_AMBIENT)·max(0, n·l)`, with `n` the vertex's unit
/// normal and `l` the [`headlight_direction`], back along the view axis, raised and to the
/// left: Lambert's cosine law for a distant light behind the eye, evaluated per vertex. The engines integrate vertex
/// colours exactly as affine colour planes (perspective-correct through
/// `linesample::setup`), so curved meshes shade smoothly (Gouraud). Normals are
/// `given[i]` for triangle `i` where it is `Some` (the file's), else computed with
/// [`normals::DEFAULT_CREASE_DEG`] ([`normals::vertex_normals`]).
///
/// Two-sided, because both windings render: a normal is first turned to the side of its
/// triangle's face normal (files whose normals disagree with their winding still shade),
/// and for a triangle facing away from the light the whole side is flipped, so a back face
/// is lit as its front would be (for a flat triangle this is `|n·l|`).
///
/// The light has one direction for the whole scene, so a flat face (whose corners all have
/// its own normal) gets one factor however it is triangulated (a light at the eye, seen
/// from each triangle's centroid, showed a cube face's diagonal: 190 against 205 in red).
/// Does nothing to a pixel-space scene.
pub fn shade_headlight(scene: &mut Scene, given: &[Option<[DVec3; 3]>]) {
    let Some(cam) = scene.camera else { return };
    let l = headlight_direction(&cam);
    let normals = normals::vertex_normals(&scene.triangles, given, normals::DEFAULT_CREASE_DEG);
    for (t, n) in scene.triangles.iter_mut().zip(normals) {
        let face = normals::face_normal(&t.v);
        let side = if face.dot(l) < 0.0 { -1.0 } else { 1.0 };
        for (c, n) in t.colors.iter_mut().zip(n) {
            let n = if n.dot(face) < 0.0 { -n } else { n };
            let lambert = (side * n.dot(l)).max(0.0);
            *c *= HEADLIGHT_AMBIENT + (1.0 - HEADLIGHT_AMBIENT) * lambert;
        }
    }
}

/// A named view direction; [`crate::view_preset`] frames it (directions and up axes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ViewPreset {
    /// From +Z (the model's front), +Y up.
    Front,
    /// From −Z.
    Back,
    /// From −X.
    Left,
    /// From +X.
    Right,
    /// From +Y, looking down.
    Top,
    /// From −Y, looking up.
    Bottom,
    /// From (1, 1, 1): above front-right, the three-quarter view (the default).
    #[default]
    Iso,
}

/// The names [`ViewPreset::parse`] accepts, in order, for messages.
pub const VIEW_NAMES: &str = "front, back, left, right, top, bottom, iso";

impl ViewPreset {
    /// The preset called `name`, or an error listing the names.
    pub fn parse(name: &str) -> Result<ViewPreset, String> {
        Ok(match name {
            "front" => ViewPreset::Front,
            "back" => ViewPreset::Back,
            "left" => ViewPreset::Left,
            "right" => ViewPreset::Right,
            "top" => ViewPreset::Top,
            "bottom" => ViewPreset::Bottom,
            "iso" => ViewPreset::Iso,
            _ => {
                return Err(format!(
                    "unknown view '{name}' (expected one of {VIEW_NAMES})"
                ))
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linesample::scene::Triangle;
    use linesample::SceneDesc;

    fn cube_corners() -> Vec<DVec3> {
        (0..8)
            .map(|i| {
                DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * 2.0 - 1.0
            })
            .collect()
    }

    #[test]
    fn fitted_perspective_camera_sees_the_whole_sphere() {
        let s = Sphere::around(&cube_corners()).unwrap();
        assert_eq!(s.center, DVec3::ZERO);
        assert!((s.radius - 3f64.sqrt()).abs() < 1e-15);
        for aspect in [0.5, 1.0, 2.0] {
            let cam = default_camera(&s, aspect);
            let (w, h) = ((100.0 * aspect) as u32, 100);
            let c = cam.validate(w, h).unwrap();
            // Every corner projects inside the image and in front of the near plane.
            for p in cube_corners() {
                let v = c.to_view(p);
                assert!(v.z > c.near());
                let q = c.project(v);
                assert!(
                    q.x > 0.0 && q.x < w as f64 && q.y > 0.0 && q.y < h as f64,
                    "{q}"
                );
            }
            // And the sphere, widened by the margin, touches the narrower side: the eye is
            // at 1.1·r / sin(half fov).
            let d = c.eye.length();
            let half_y = 22.5f64.to_radians();
            let half = half_y.min((half_y.tan() * aspect).atan());
            assert!((d - FRAME_MARGIN * s.radius / half.sin()).abs() < 1e-12);
        }
    }

    #[test]
    fn resolve_keeps_the_view_direction_when_fitting() {
        let s = Sphere {
            center: DVec3::new(5.0, 0.0, 0.0),
            radius: 1.0,
        };
        let base = CameraDesc::Perspective {
            eye: [0.0, 0.0, 0.0],
            target: [1.0, 0.0, 0.0],
            up: [0.0, 0.0, 1.0],
            fov_y_deg: 60.0,
            near: None,
        };
        let req = CameraRequest {
            fit: true,
            ..Default::default()
        };
        let cam = resolve(Some(&base), &req, Some(&s), 1.0).unwrap().unwrap();
        let CameraDesc::Perspective {
            eye,
            target,
            up,
            fov_y_deg,
            ..
        } = cam
        else {
            panic!()
        };
        assert_eq!(target, [5.0, 0.0, 0.0]);
        // r·1.1 / sin 30° = 2.2 from the centre.
        assert!(
            (eye[0] - (5.0 - 2.0 * FRAME_MARGIN)).abs() < 1e-12 && eye[1] == 0.0 && eye[2] == 0.0,
            "{eye:?}"
        );
        assert_eq!((up, fov_y_deg), ([0.0, 0.0, 1.0], 60.0));
        // Nothing asked: the scene's camera stands.
        assert_eq!(
            resolve(Some(&base), &CameraRequest::default(), Some(&s), 1.0).unwrap(),
            Some(base.clone())
        );
        // Orthographic from a perspective base keeps the framing at the target.
        let req = CameraRequest {
            kind: Some(Kind::Orthographic),
            ..Default::default()
        };
        let CameraDesc::Orthographic { height, .. } =
            resolve(Some(&base), &req, Some(&s), 1.0).unwrap().unwrap()
        else {
            panic!()
        };
        // Eye to target is 1 in the base camera.
        assert!((height - 2.0 * 30f64.to_radians().tan()).abs() < 1e-12);
        let req = CameraRequest {
            kind: Some(Kind::Orthographic),
            fov_y_deg: Some(30.0),
            ..Default::default()
        };
        assert!(resolve(Some(&base), &req, Some(&s), 1.0).is_err());
        // No camera and no geometry: nothing to frame.
        let req = CameraRequest {
            fov_y_deg: Some(30.0),
            ..Default::default()
        };
        assert!(resolve(None, &req, None, 1.0).is_err());
    }

    #[test]
    fn headlight_is_lambert_per_face() {
        let desc = SceneDesc {
            width: 4,
            height: 4,
            background: [0.0; 3],
            camera: Some(CameraDesc::Orthographic {
                eye: [0.0, 0.0, 5.0],
                target: [0.0, 0.0, 0.0],
                up: [0.0, 1.0, 0.0],
                height: 4.0,
            }),
            cull_backfaces: false,
            triangles: Vec::new(),
            meshes: Vec::new(),
        };
        let facing = Triangle {
            v_end: None,
            v: [DVec3::ZERO, DVec3::X, DVec3::Y],
            colors: [DVec3::ONE; 3],
            tex: None,
        };
        // Tilted 60° away from the view direction: cos = 1/2.
        let tilt = 60f64.to_radians();
        let tilted = Triangle {
            v_end: None,
            v: [
                DVec3::ZERO,
                DVec3::Y,
                DVec3::new(tilt.cos(), 0.0, -tilt.sin()),
            ],
            colors: [DVec3::new(0.5, 1.0, 0.0); 3],
            tex: None,
        };
        let mut scene = desc.validate_with(vec![facing, tilted]).unwrap();
        let l = headlight_direction(&scene.camera.unwrap());
        shade_headlight(&mut scene, &[]);
        // The light is raised and to the left of the view axis (+z here): `l` in the camera
        // frame is (−SIDE, UP, 1), normalized, and the camera frame is the world's.
        let want = DVec3::new(-HEADLIGHT_SIDE, HEADLIGHT_UP, 1.0).normalize();
        assert!((l - want).length() < 1e-15, "{l}");
        let k = |n: DVec3| HEADLIGHT_AMBIENT + (1.0 - HEADLIGHT_AMBIENT) * n.dot(l).max(0.0);
        let facing_k = k(DVec3::Z);
        assert!((scene.triangles[0].colors[0] - DVec3::splat(facing_k)).length() < 1e-12);
        // The tilted face's normal: (sin 60°, 0, cos 60°), facing the eye.
        let n = DVec3::new(tilt.sin(), 0.0, tilt.cos());
        let want = DVec3::new(0.5, 1.0, 0.0) * k(n);
        assert!((scene.triangles[1].colors[2] - want).length() < 1e-12);
    }

    /// A unit cube's six faces as quads `[a, b, c, d]` (counter-clockwise seen from outside),
    /// each split along diagonal `ac` or `bd`.
    fn cube(along_bd: bool, cull: bool) -> Scene {
        let p = |x: f64, y: f64, z: f64| [x, y, z];
        let faces = [
            [p(0., 0., 1.), p(1., 0., 1.), p(1., 1., 1.), p(0., 1., 1.)],
            [p(1., 0., 0.), p(0., 0., 0.), p(0., 1., 0.), p(1., 1., 0.)],
            [p(1., 0., 1.), p(1., 0., 0.), p(1., 1., 0.), p(1., 1., 1.)],
            [p(0., 0., 0.), p(0., 0., 1.), p(0., 1., 1.), p(0., 1., 0.)],
            [p(0., 1., 1.), p(1., 1., 1.), p(1., 1., 0.), p(0., 1., 0.)],
            [p(0., 0., 0.), p(1., 0., 0.), p(1., 0., 1.), p(0., 0., 1.)],
        ];
        let red = [1.0, 0.2, 0.1];
        let mut triangles = vec![];
        for [a, b, c, d] in faces {
            let (t1, t2) = if along_bd {
                ([a, b, d], [b, c, d])
            } else {
                ([a, b, c], [a, c, d])
            };
            triangles.push(linesample::scene::TriangleDesc::flat(t1, red));
            triangles.push(linesample::scene::TriangleDesc::flat(t2, red));
        }
        SceneDesc {
            width: 48,
            height: 40,
            background: [0.0; 3],
            camera: Some(CameraDesc::Perspective {
                eye: [2.6, 1.9, 3.1],
                target: [0.5, 0.5, 0.5],
                up: [0.0, 1.0, 0.0],
                fov_y_deg: 40.0,
                near: None,
            }),
            cull_backfaces: cull,
            triangles,
            meshes: vec![],
        }
        .validate()
        .unwrap()
    }

    /// Regression: each triangle was lit from its own centroid, so a cube's flat faces
    /// showed their diagonal (190 against 205 in red). Coplanar triangles now get one factor,
    /// so the two triangulations shade alike and render alike. Tolerance 1e-6: the images
    /// differ only in how the rasterizer sums a face's two pieces (rounding, ~1e-7), since a
    /// diagonal between equal colours is not an image edge.
    #[test]
    fn a_cube_shades_and_renders_the_same_whichever_diagonal_splits_its_faces() {
        let (mut a, mut b) = (cube(false, true), cube(true, true));
        shade_headlight(&mut a, &[]);
        shade_headlight(&mut b, &[]);
        for f in 0..6 {
            let ka = a.triangles[2 * f].colors;
            assert_eq!(ka, a.triangles[2 * f + 1].colors, "face {f}");
            assert_eq!(ka, b.triangles[2 * f].colors, "face {f}");
            assert_eq!(ka, b.triangles[2 * f + 1].colors, "face {f}");
        }
        let faces: std::collections::BTreeSet<u64> = a
            .triangles
            .iter()
            .map(|t| t.colors[0].x.to_bits())
            .collect();
        assert!(
            faces.len() >= 3,
            "three visible faces of different brightness"
        );
        for method in [linesample::Method::Line, linesample::Method::Analytic] {
            let worst = largest_difference(&a, &b, method);
            assert!(worst < 1e-6, "{method}: {worst}");
        }
        // With the hidden faces kept, the exact method still cannot tell the diagonals
        // apart; line sampling can (0.033 at pixels where a hidden face's triangles meet
        // the visible ones along the cube's edges: noted in ARCHITECTURE.md's awkward spots).
        let (mut a, mut b) = (cube(false, false), cube(true, false));
        shade_headlight(&mut a, &[]);
        shade_headlight(&mut b, &[]);
        let worst = largest_difference(&a, &b, linesample::Method::Analytic);
        assert!(worst < 1e-6, "analytic with hidden faces: {worst}");
    }

    /// Regression (issue 29): a box seen along its diagonal, lit from the eye, showed its
    /// three faces at one angle to the light, one flat grey hexagon. With the light raised
    /// and to the side, each visible face takes its own shade, apart by at least 0.05.
    #[test]
    fn a_box_seen_along_its_diagonal_shows_three_shades() {
        let mut scene = cube(false, true);
        scene.camera = Some(
            CameraDesc::Perspective {
                eye: [3.0, 3.0, 3.0],
                target: [0.5, 0.5, 0.5],
                up: [0.0, 1.0, 0.0],
                fov_y_deg: 40.0,
                near: None,
            }
            .validate(48, 40)
            .unwrap(),
        );
        shade_headlight(&mut scene, &[]);
        let cam = scene.camera.unwrap();
        let mut visible: Vec<f64> = scene
            .triangles
            .iter()
            .step_by(2)
            .filter(|t| normals::face_normal(&t.v).dot(cam.eye - t.v[0]) > 0.0)
            .map(|t| t.colors[0].x)
            .collect();
        visible.sort_by(f64::total_cmp);
        assert_eq!(visible.len(), 3, "{visible:?}");
        assert!(
            visible[1] - visible[0] > 0.05 && visible[2] - visible[1] > 0.05,
            "{visible:?}"
        );
    }

    /// The largest channel difference between the renders of `a` and `b` by `method`.
    fn largest_difference(a: &Scene, b: &Scene, method: linesample::Method) -> f32 {
        let o = linesample::RenderOptions {
            method,
            ..Default::default()
        };
        let (ia, ib) = (
            linesample::render(a, &o, None).unwrap(),
            linesample::render(b, &o, None).unwrap(),
        );
        ia.pixels
            .iter()
            .flatten()
            .zip(ib.pixels.iter().flatten())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0f32, f32::max)
    }
}
