//! The scene model and its JSON format (`docs/scene-format.md`, `docs/scene.schema.json`).
//!
//! [`SceneDesc`] is the serde image of the file, as written; [`Scene`] is a validated scene
//! that cannot hold bad values (finite coordinates, non-degenerate triangles, a sane image
//! size). Parsing and validation errors name the place: a JSON line and column, or a field
//! path such as `triangles[3].v[1]`.
//!
//! Mesh files (`meshes`) are described here but read elsewhere: the core reads no files (it
//! must build for wasm32 with lean dependencies), so [`SceneDesc::validate`] refuses a scene
//! with meshes and a loader (the `linesample-mesh` crate) reads them, turns them into
//! [`Triangle`]s with [`MeshDesc::matrix`] and [`MeshDesc::color_override`], and hands them
//! to [`SceneDesc::validate_with`].

use crate::camera::{Camera, CameraDesc};
pub use crate::error::SceneError;
use crate::texture::Texture;
use glam::{DMat3, DMat4, DVec2, DVec3, DVec4};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Largest accepted image side, in pixels.
pub const MAX_SIDE: u32 = 32_768;
/// Largest accepted pixel count (2²⁸ ≈ 268 M pixels, 3 GiB of f32 RGB).
pub const MAX_PIXELS: u64 = 1 << 28;
/// Largest accepted triangle count.
pub const MAX_TRIANGLES: usize = 50_000_000;

/// A scene file as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneDesc {
    /// Image width in pixels (a whole number; `8.0` reads as 8, as JSON Schema's `integer`
    /// does).
    #[serde(deserialize_with = "whole_pixels")]
    pub width: u32,
    /// Image height in pixels (a whole number, as `width`).
    #[serde(deserialize_with = "whole_pixels")]
    pub height: u32,
    /// Linear RGB colour where no triangle is visible (default black).
    #[serde(default)]
    pub background: [f64; 3],
    /// `null` for pixel-space vertices, or a camera for world-space vertices.
    #[serde(default)]
    pub camera: Option<CameraDesc>,
    /// Drop back-facing triangles (under a camera only; front faces wind counter-clockwise as
    /// seen by the camera, the OpenGL/glTF convention). Default false: both windings render.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub cull_backfaces: bool,
    /// The triangles (may be empty when there are meshes).
    #[serde(default)]
    pub triangles: Vec<TriangleDesc>,
    /// Mesh files (OBJ, glTF, GLB) placed in the world; they need a camera.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub meshes: Vec<MeshDesc>,
}

/// Reads an image side: any JSON number with no fractional part that fits a `u32`. JSON
/// Schema counts `8.0` as an `integer` (draft 2020-12, §6.1.1 of its validation vocabulary:
/// "a number with a zero fractional part"), so the schema in `docs/` accepts it and the
/// parser must too; `8.5`, `-1` and `"8"` are refused with the value named. The range
/// `1..=MAX_SIDE` is checked by validation, which names the field.
fn whole_pixels<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    struct Whole;
    impl serde::de::Visitor<'_> for Whole {
        type Value = u32;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a whole number of pixels")
        }
        fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<u32, E> {
            u32::try_from(v)
                .map_err(|_| E::invalid_value(serde::de::Unexpected::Unsigned(v), &self))
        }
        fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<u32, E> {
            u32::try_from(v).map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(v), &self))
        }
        fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<u32, E> {
            if v.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&v) {
                Ok(v as u32)
            } else {
                Err(E::invalid_value(serde::de::Unexpected::Float(v), &self))
            }
        }
    }
    d.deserialize_any(Whole)
}

/// A mesh file placed in a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshDesc {
    /// Path of an `.obj`, `.gltf` or `.glb` file, relative to the scene file.
    pub path: String,
    /// Model → world transform (default identity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transform: Option<TransformDesc>,
    /// One linear RGB colour for the whole mesh, replacing the file's colours.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color: Option<[f64; 3]>,
}

/// A model → world transform: a 4×4 matrix or translate / rotate / scale.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TransformDesc {
    /// Row-major 4×4 matrix acting on column vectors `(x, y, z, 1)`: the translation is the
    /// last column, `m[0][3], m[1][3], m[2][3]`; the last row must be `[0, 0, 0, 1]`.
    Matrix([[f64; 4]; 4]),
    /// Scale, then rotate, then translate.
    Trs(TrsDesc),
}

/// Translate / rotate / scale, applied to a point as `T · Rz · Ry · Rx · S`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrsDesc {
    /// Translation (default zero).
    #[serde(default)]
    pub translate: [f64; 3],
    /// Rotations about the world x, y and z axes in degrees, applied in that order
    /// (counter-clockwise looking down each axis towards the origin; default zero).
    #[serde(default)]
    pub rotate_deg: [f64; 3],
    /// Scale factors along x, y, z (default one).
    #[serde(default = "ones")]
    pub scale: [f64; 3],
}

fn ones() -> [f64; 3] {
    [1.0; 3]
}

impl TransformDesc {
    /// The matrix, for a transform that is finite and invertible; `field` names it in errors.
    pub fn matrix(&self, field: &str) -> Result<DMat4, SceneError> {
        let m = match self {
            TransformDesc::Matrix(rows) => {
                if rows[3] != [0.0, 0.0, 0.0, 1.0] {
                    return Err(invalid(
                        field,
                        format!(
                            "the last row must be [0, 0, 0, 1] (no projection), got {:?}",
                            rows[3]
                        ),
                    ));
                }
                // glam is column-major: the columns are the rows of the transpose.
                DMat4::from_cols_array_2d(rows).transpose()
            }
            TransformDesc::Trs(t) => {
                let r = t.rotate_deg.map(f64::to_radians);
                let rot = DMat3::from_rotation_z(r[2])
                    * DMat3::from_rotation_y(r[1])
                    * DMat3::from_rotation_x(r[0]);
                let lin = rot * DMat3::from_diagonal(DVec3::from_array(t.scale));
                let mut m = DMat4::from_mat3(lin);
                m.w_axis = DVec4::new(t.translate[0], t.translate[1], t.translate[2], 1.0);
                m
            }
        };
        if !m.is_finite() {
            return Err(invalid(field, "the transform is not finite"));
        }
        let det = m.determinant();
        if !(det.is_finite() && det != 0.0) {
            return Err(invalid(
                field,
                "the transform is singular (it flattens the mesh)",
            ));
        }
        Ok(m)
    }
}

impl MeshDesc {
    /// The model → world matrix of mesh `index` (identity when absent).
    pub fn matrix(&self, index: usize) -> Result<DMat4, SceneError> {
        match &self.transform {
            None => Ok(DMat4::IDENTITY),
            Some(t) => t.matrix(&format!("meshes[{index}].transform")),
        }
    }

    /// The validated colour override of mesh `index`, if any.
    pub fn color_override(&self, index: usize) -> Result<Option<DVec3>, SceneError> {
        self.color
            .map(|c| check_color(&format!("meshes[{index}].color"), c))
            .transpose()
    }
}

/// One triangle as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TriangleDesc {
    /// Vertices: `[x, y, z]` in pixels (z the depth, smaller nearer) or world units.
    pub v: [[f64; 3]; 3],
    /// Linear RGB colour (default white).
    #[serde(default = "white")]
    pub color: [f64; 3],
    /// Optional per-vertex colours, interpolated across the triangle; overrides `color`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub colors: Option<[[f64; 3]; 3]>,
    /// Optional vertices at shutter close (issue 31, `docs/motion-blur.md`), in the same space
    /// as `v`: the triangle moves linearly from `v` at `t = 0` to `v_end` at `t = 1`, depth
    /// included. Absent, it stands still.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v_end: Option<[[f64; 3]; 3]>,
}

fn white() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}

impl TriangleDesc {
    /// A flat-coloured triangle.
    pub fn flat(v: [[f64; 3]; 3], color: [f64; 3]) -> Self {
        TriangleDesc {
            v,
            color,
            colors: None,
            v_end: None,
        }
    }
}

/// A validated triangle: finite, non-degenerate, with one colour per vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct Triangle {
    /// Vertices in pixel space (no camera) or world space.
    pub v: [DVec3; 3],
    /// Linear RGB at each vertex (all three equal for a flat triangle).
    pub colors: [DVec3; 3],
    /// Its texture, if it has one: the colour is then the vertex colour times the texture.
    pub tex: Option<TexCoords>,
    /// Its vertices at shutter close, if it moves: it moves linearly from `v` at `t = 0` to
    /// these at `t = 1` (issue 31; [`Triangle::at`]). Finite; they may be degenerate (a
    /// triangle may shrink to a line at the end of its motion).
    pub v_end: Option<[DVec3; 3]>,
}

/// A triangle's texture: which of the scene's [`Scene::textures`], and the texture
/// coordinates at each vertex (in [`crate::texture`]'s convention: `(0, 0)` the top-left
/// corner of the image, `v` down; any transform such as glTF's `KHR_texture_transform`
/// already applied). They are interpolated perspective-correctly (affinely in world space).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TexCoords {
    /// Index into [`Scene::textures`].
    pub texture: u32,
    /// `(u, v)` at each vertex, finite.
    pub uv: [DVec2; 3],
}

impl Triangle {
    /// An untextured triangle.
    pub fn new(v: [DVec3; 3], colors: [DVec3; 3]) -> Self {
        Triangle {
            v,
            colors,
            tex: None,
            v_end: None,
        }
    }

    /// Whether it moves over the shutter: it has end vertices that differ from `v`.
    pub fn moves(&self) -> bool {
        self.v_end.is_some_and(|e| e != self.v)
    }

    /// Its vertices at shutter time `t ∈ [0, 1]`: `v + t·(v_end − v)` (linear motion, issue
    /// 31), exactly `v` at `t = 0` and `v_end` at `t = 1`.
    pub fn vertices_at(&self, t: f64) -> [DVec3; 3] {
        match self.v_end {
            Some(e) if e != self.v => [0, 1, 2].map(|k| lerp(self.v[k], e[k], t)),
            _ => self.v,
        }
    }

    /// The triangle standing still where it is at shutter time `t` ([`Self::vertices_at`]).
    pub fn at(&self, t: f64) -> Triangle {
        Triangle {
            v: self.vertices_at(t),
            v_end: None,
            ..*self
        }
    }

    /// True when the vertices are collinear or coincide to within a relative `1e-12` of the
    /// longest edge squared (zero area: nothing to render), or are not finite.
    pub fn is_degenerate(v: &[DVec3; 3]) -> bool {
        let area2 = (v[1] - v[0]).cross(v[2] - v[0]).length();
        let longest = [(v[1] - v[0]), (v[2] - v[1]), (v[0] - v[2])]
            .iter()
            .map(|e| e.length_squared())
            .fold(0.0, f64::max);
        !(area2.is_finite() && longest.is_finite()) || area2 <= 1e-12 * longest || longest == 0.0
    }

    /// True when the three vertex colours are equal.
    pub fn is_flat(&self) -> bool {
        self.colors[0] == self.colors[1] && self.colors[1] == self.colors[2]
    }
}

/// A validated scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Image width in pixels, `1..=MAX_SIDE`.
    pub width: u32,
    /// Image height in pixels, `1..=MAX_SIDE`.
    pub height: u32,
    /// Background colour, linear RGB.
    pub background: DVec3,
    /// The camera, or `None` for pixel space.
    pub camera: Option<Camera>,
    /// Whether back faces are culled.
    pub cull_backfaces: bool,
    /// The triangles, in file order (the order breaks exact depth ties).
    pub triangles: Vec<Triangle>,
    /// The textures that triangles' [`TexCoords::texture`] index (shared, so that frames and
    /// threads do not copy texels).
    pub textures: Vec<Arc<Texture>>,
}

impl From<serde_json::Error> for SceneError {
    /// The serde_json error as [`SceneError::Json`], its position moved into the fields.
    fn from(e: serde_json::Error) -> Self {
        let text = e.to_string();
        SceneError::Json {
            line: e.line(),
            column: e.column(),
            message: text.split(" at line ").next().unwrap_or("").to_string(),
        }
    }
}

/// `text` without a leading UTF-8 byte-order mark (U+FEFF).
pub fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> SceneError {
    SceneError::Invalid {
        field: field.into(),
        message: message.into(),
    }
}

/// Checks an image size against the limits; shared by scenes and CLI overrides.
pub fn check_image_size(width: u32, height: u32) -> Result<(), SceneError> {
    for (name, v) in [("width", width), ("height", height)] {
        if v == 0 || v > MAX_SIDE {
            return Err(invalid(
                name,
                format!("must be between 1 and {MAX_SIDE}, got {v}"),
            ));
        }
    }
    let pixels = width as u64 * height as u64;
    if pixels > MAX_PIXELS {
        return Err(invalid(
            "width×height",
            format!("{width}×{height} = {pixels} pixels exceeds the limit of {MAX_PIXELS}"),
        ));
    }
    Ok(())
}

/// Checks a colour: finite, no negative component.
pub fn check_color(field: &str, c: [f64; 3]) -> Result<DVec3, SceneError> {
    if c.iter().any(|x| !x.is_finite()) {
        return Err(invalid(field, format!("colour {c:?} is not finite")));
    }
    if c.iter().any(|&x| x < 0.0) {
        return Err(invalid(
            field,
            format!("colour {c:?} has a negative component"),
        ));
    }
    Ok(DVec3::from_array(c))
}

/// Rejects triangles whose vertices are collinear (zero area, nothing to render, see
/// [`Triangle::is_degenerate`]): those are mistakes in a hand-written scene.
fn check_triangle(i: usize, t: &TriangleDesc) -> Result<Triangle, SceneError> {
    let mut v = [DVec3::ZERO; 3];
    for (k, p) in t.v.iter().enumerate() {
        if p.iter().any(|x| !x.is_finite()) {
            return Err(invalid(
                format!("triangles[{i}].v[{k}]"),
                format!("vertex {p:?} is not finite"),
            ));
        }
        v[k] = DVec3::from_array(*p);
    }
    if Triangle::is_degenerate(&v) {
        return Err(invalid(
            format!("triangles[{i}]"),
            "degenerate triangle: its vertices are collinear or coincide",
        ));
    }
    let colors = match t.colors {
        Some(cs) => {
            let mut out = [DVec3::ZERO; 3];
            for (k, c) in cs.iter().enumerate() {
                out[k] = check_color(&format!("triangles[{i}].colors[{k}]"), *c)?;
            }
            out
        }
        None => [check_color(&format!("triangles[{i}].color"), t.color)?; 3],
    };
    let v_end = match &t.v_end {
        None => None,
        Some(end) => {
            let mut out = [DVec3::ZERO; 3];
            for (k, p) in end.iter().enumerate() {
                if p.iter().any(|x| !x.is_finite()) {
                    return Err(invalid(
                        format!("triangles[{i}].v_end[{k}]"),
                        format!("vertex {p:?} is not finite"),
                    ));
                }
                out[k] = DVec3::from_array(*p);
            }
            Some(out)
        }
    };
    Ok(Triangle {
        v_end,
        ..Triangle::new(v, colors)
    })
}

/// `a` at `t = 0` to `b` at `t = 1`, written `(1 − t)·a + t·b` so that both ends are exact.
fn lerp(a: DVec3, b: DVec3, t: f64) -> DVec3 {
    a * (1.0 - t) + b * t
}

impl SceneDesc {
    /// A 2D scene: `triangles` in pixel coordinates (no camera), no culling, no meshes.
    pub fn screen(
        width: u32,
        height: u32,
        background: [f64; 3],
        triangles: Vec<TriangleDesc>,
    ) -> SceneDesc {
        SceneDesc {
            width,
            height,
            background,
            camera: None,
            cull_backfaces: false,
            triangles,
            meshes: Vec::new(),
        }
    }

    /// Parses scene JSON text into a description (not yet validated). A leading UTF-8
    /// byte-order mark, which some editors write, is skipped (JSON forbids it, serde refuses
    /// it with "expected value"); line and column numbers stay those of the text.
    pub fn from_json(text: &str) -> Result<SceneDesc, SceneError> {
        serde_json::from_str(without_bom(text)).map_err(SceneError::from)
    }

    /// Validates the description into a [`Scene`]. A scene with `meshes` is refused: the
    /// core reads no files, a loader resolves them and calls [`SceneDesc::validate_with`].
    pub fn validate(&self) -> Result<Scene, SceneError> {
        if !self.meshes.is_empty() {
            return Err(invalid(
                "meshes",
                "mesh files must be read by a loader (linesample-mesh); the core library reads no files",
            ));
        }
        self.validate_with(Vec::new())
    }

    /// Validates the description with `mesh_triangles` (world space, already validated, read
    /// from `self.meshes` by a loader) appended after the file's own triangles.
    pub fn validate_with(&self, mesh_triangles: Vec<Triangle>) -> Result<Scene, SceneError> {
        self.validate_with_textures(mesh_triangles, Vec::new())
    }

    /// [`SceneDesc::validate_with`] for mesh triangles that may be textured: each
    /// [`TexCoords::texture`] must index `textures` and every coordinate be finite.
    pub fn validate_with_textures(
        &self,
        mesh_triangles: Vec<Triangle>,
        textures: Vec<Arc<Texture>>,
    ) -> Result<Scene, SceneError> {
        check_texture_refs(&mesh_triangles, textures.len())?;
        check_image_size(self.width, self.height)?;
        let background = check_color("background", self.background)?;
        if self.triangles.is_empty() && self.meshes.is_empty() && mesh_triangles.is_empty() {
            return Err(invalid(
                "triangles",
                "the scene has no triangles and no meshes",
            ));
        }
        if self.triangles.is_empty() && mesh_triangles.is_empty() {
            return Err(invalid("meshes", "the meshes hold no triangles"));
        }
        let total = self.triangles.len().saturating_add(mesh_triangles.len());
        if total > MAX_TRIANGLES {
            return Err(invalid(
                "triangles",
                format!("{total} triangles exceeds the limit of {MAX_TRIANGLES}"),
            ));
        }
        let camera = match &self.camera {
            Some(c) => Some(c.validate(self.width, self.height)?),
            None => None,
        };
        if camera.is_none() && !(self.meshes.is_empty() && mesh_triangles.is_empty()) {
            return Err(invalid(
                "camera",
                "meshes are in world space and need a camera",
            ));
        }
        if self.cull_backfaces && camera.is_none() {
            return Err(invalid(
                "cull_backfaces",
                "back-face culling needs a camera (pixel-space scenes render both windings)",
            ));
        }
        let mut triangles = self
            .triangles
            .iter()
            .enumerate()
            .map(|(i, t)| check_triangle(i, t))
            .collect::<Result<Vec<_>, _>>()?;
        triangles.extend(mesh_triangles);
        Ok(Scene {
            width: self.width,
            height: self.height,
            background,
            camera,
            cull_backfaces: self.cull_backfaces,
            triangles,
            textures,
        })
    }

    /// Resizes the image by `factor` (`--scale`), content and all: the size becomes
    /// `round(width·factor) × round(height·factor)` (at least 1), and pixel-space vertices
    /// (no camera, no meshes) are scaled about the image origin by the ratio of the new to
    /// the old side, x and y apart, so the picture fills the new frame exactly as it filled
    /// the old (the ratios differ from `factor` only by the rounding). Depths are kept. A
    /// camera keeps its view: only the image grows. Setting `width` or `height` instead
    /// keeps pixel-space vertices where they are (a crop or a wider view).
    ///
    /// The new size is checked against the limits before anything changes.
    pub fn scale(&mut self, factor: f64) -> Result<(), SceneError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(invalid(
                "scale",
                format!("must be a finite number above 0, got {factor}"),
            ));
        }
        let side = |v: u32| (v as f64 * factor).round().max(1.0);
        let (w, h) = (side(self.width), side(self.height));
        if w > MAX_SIDE as f64 || h > MAX_SIDE as f64 {
            return Err(invalid(
                "scale",
                format!(
                    "{factor} makes the image {w}×{h}, beyond the limit of {MAX_SIDE} per side"
                ),
            ));
        }
        check_image_size(w as u32, h as u32).map_err(|e| invalid("scale", e.to_string()))?;
        if self.camera.is_none() && self.meshes.is_empty() {
            let (sx, sy) = (w / self.width as f64, h / self.height as f64);
            for t in &mut self.triangles {
                for v in t.v.iter_mut().chain(t.v_end.iter_mut().flatten()) {
                    v[0] *= sx;
                    v[1] *= sy;
                }
            }
        }
        (self.width, self.height) = (w as u32, h as u32);
        Ok(())
    }

    /// Pretty JSON text of this description.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene description always serializes")
    }
}

impl Scene {
    /// Parses and validates scene JSON text.
    pub fn from_json(text: &str) -> Result<Scene, SceneError> {
        SceneDesc::from_json(text)?.validate()
    }

    /// Whether anything moves over the shutter ([`Triangle::moves`]): then the image is the
    /// box-shutter average over `t ∈ [0, 1]` (issue 31, `docs/motion-blur.md`).
    pub fn is_moving(&self) -> bool {
        self.triangles.iter().any(Triangle::moves)
    }

    /// The scene standing still as it is at shutter time `t ∈ [0, 1]` ([`Triangle::at`]).
    pub fn at(&self, t: f64) -> Scene {
        Scene {
            triangles: self.triangles.iter().map(|tri| tri.at(t)).collect(),
            textures: self.textures.clone(),
            ..*self
        }
    }

    /// The same scene at another image size. A camera keeps its view (its aspect follows the
    /// new size); pixel-space vertices stay where they are.
    pub fn with_size(mut self, width: u32, height: u32) -> Result<Scene, SceneError> {
        check_image_size(width, height)?;
        self.width = width;
        self.height = height;
        Ok(self)
    }
}

/// Checks that every textured triangle indexes one of `count` textures with finite
/// coordinates (mesh triangles come from loaders; the message names the first bad one).
fn check_texture_refs(triangles: &[Triangle], count: usize) -> Result<(), SceneError> {
    for (i, t) in triangles.iter().enumerate() {
        let Some(tex) = &t.tex else { continue };
        if tex.texture as usize >= count {
            return Err(invalid(
                "meshes",
                format!("mesh triangle {i} uses texture {} of {count}", tex.texture),
            ));
        }
        if !tex.uv.iter().all(|p| p.is_finite()) {
            return Err(invalid(
                "meshes",
                format!("mesh triangle {i} has texture coordinates that are not finite"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"{"width": 8, "height": 4, "background": [0, 0, 0], "camera": null,
        "triangles": [{"v": [[0, 0, 0], [8, 0, 0], [0, 4, 0]], "color": [1, 0.5, 0],
                       "colors": null}]}"#;

    fn err(text: &str) -> String {
        Scene::from_json(text).unwrap_err().to_string()
    }

    #[test]
    fn scaling_resizes_the_frame_with_its_pixel_space_content() {
        let mut d = SceneDesc::from_json(GOOD).unwrap();
        d.scale(2.5).unwrap();
        assert_eq!((d.width, d.height), (20, 10));
        assert_eq!(
            d.triangles[0].v,
            [[0.0; 3], [20.0, 0.0, 0.0], [0.0, 10.0, 0.0]]
        );
        // Rounding: 8·0.3 = 2.4 → 2 and 4·0.3 = 1.2 → 1; the vertices follow the frame.
        let mut d = SceneDesc::from_json(GOOD).unwrap();
        d.scale(0.3).unwrap();
        assert_eq!((d.width, d.height), (2, 1));
        assert_eq!(d.triangles[0].v[1], [2.0, 0.0, 0.0]);
        assert_eq!(d.triangles[0].v[2], [0.0, 1.0, 0.0]);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = SceneDesc::from_json(GOOD).unwrap().scale(bad).unwrap_err();
            assert!(e
                .to_string()
                .starts_with("scale: must be a finite number above 0"));
        }
        let e = SceneDesc::from_json(GOOD).unwrap().scale(1e9).unwrap_err();
        assert!(e.to_string().contains("beyond the limit of 32768"), "{e}");
    }

    #[test]
    fn scaling_a_camera_scene_keeps_its_view() {
        let text = r#"{"width": 8, "height": 4, "camera": {"type": "perspective",
            "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40},
            "triangles": [{"v": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]}"#;
        let mut d = SceneDesc::from_json(text).unwrap();
        let before = d.clone();
        d.scale(2.0).unwrap();
        assert_eq!((d.width, d.height), (16, 8));
        assert_eq!((d.triangles, d.camera), (before.triangles, before.camera));
    }

    /// `v_end` (issue 31): read, checked as `v` is, exact at both ends of the shutter,
    /// scaled with the frame; a triangle whose end is its start does not move.
    #[test]
    fn moving_triangles_are_read_checked_and_interpolated() {
        let text = r#"{"width": 8, "height": 4, "triangles": [
            {"v": [[0, 0, 1], [4, 0, 1], [0, 2, 1]], "v_end": [[2, 1, 3], [6, 1, 3], [2, 3, 3]]},
            {"v": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "v_end": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}]}"#;
        let s = Scene::from_json(text).unwrap();
        assert!(s.is_moving());
        let t = &s.triangles[0];
        assert_eq!(t.vertices_at(0.0), t.v);
        assert_eq!(t.vertices_at(1.0), t.v_end.unwrap());
        assert_eq!(t.vertices_at(0.5)[1], DVec3::new(5.0, 0.5, 2.0));
        assert!(!s.triangles[1].moves());
        assert!(!s.at(0.25).is_moving());
        assert_eq!(s.at(0.25).triangles[1], s.triangles[1].at(0.0));
        let mut d = SceneDesc::from_json(text).unwrap();
        d.scale(2.0).unwrap();
        assert_eq!(d.triangles[0].v_end.unwrap()[1], [12.0, 2.0, 3.0]);
        // Not finite: named by field; a degenerate end is a motion, not an error.
        let mut bad = SceneDesc::from_json(text).unwrap();
        bad.triangles[0].v_end.as_mut().unwrap()[1][1] = f64::NAN;
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("triangles[0].v_end[1]"), "{e}");
        let flat_end = text.replace("[2, 3, 3]]}", "[4, 2, 3]]}");
        assert!(Scene::from_json(&flat_end).is_ok());
        let two = text.replace(", [2, 3, 3]]}", "]}");
        assert!(err(&two).contains("line 2"), "{}", err(&two));
    }

    #[test]
    fn parses_the_documented_example() {
        let s = Scene::from_json(GOOD).unwrap();
        assert_eq!((s.width, s.height), (8, 4));
        assert_eq!(s.triangles[0].colors[2], DVec3::new(1.0, 0.5, 0.0));
        assert!(s.triangles[0].is_flat());
    }

    #[test]
    fn a_byte_order_mark_is_skipped_and_positions_stay_those_of_the_text() {
        let text = "\u{feff}{\"width\": 2, \"height\": 2, \"triangles\": []}";
        let d = SceneDesc::from_json(text).unwrap();
        assert_eq!((d.width, d.height), (2, 2));
        let e = SceneDesc::from_json("\u{feff}{\n  \"width\": x}").unwrap_err();
        assert!(matches!(e, SceneError::Json { line: 2, .. }), "{e}");
        let a = crate::animation::AnimationDesc::from_json("\u{feff}{\"frames\": 2}");
        assert!(
            !matches!(
                a,
                Err(SceneError::Json {
                    line: 1,
                    column: 1,
                    ..
                })
            ),
            "{a:?}"
        );
    }

    #[test]
    fn malformed_json_names_line_and_column() {
        let e = err("{\"width\": 8,\n \"height\": }");
        assert!(e.starts_with("line 2, column"), "{e}");
    }

    #[test]
    fn missing_field_is_named() {
        let e = err(r#"{"width": 8, "height": 4, "triangles": [{"color": [1,1,1]}]}"#);
        assert!(e.contains("missing field `v`"), "{e}");
    }

    #[test]
    fn unknown_field_is_named() {
        let e = err(r#"{"width": 8, "height": 4, "triangels": []}"#);
        assert!(e.contains("unknown field `triangels`"), "{e}");
    }

    #[test]
    fn infinite_coordinates_are_rejected() {
        // JSON has no NaN or Infinity literal; an out-of-range number is the way to write one.
        let e = err(&GOOD.replace("[8, 0, 0]", "[1e999, 0, 0]"));
        assert!(e.contains("line"), "{e}");
        let mut desc: SceneDesc = serde_json::from_str(GOOD).unwrap();
        desc.triangles[0].v[1][0] = f64::NAN;
        let e = desc.validate().unwrap_err().to_string();
        assert_eq!(e, "triangles[0].v[1]: vertex [NaN, 0.0, 0.0] is not finite");
        desc.triangles[0].v[1][0] = f64::INFINITY;
        assert!(desc.validate().is_err());
    }

    #[test]
    fn bad_image_sizes_are_rejected() {
        assert!(err(&GOOD.replace("\"width\": 8", "\"width\": 0")).starts_with("width: must be"));
        assert!(err(&GOOD.replace("\"height\": 4", "\"height\": 100000")).starts_with("height"));
        let e = err(&GOOD
            .replace("\"width\": 8", "\"width\": 30000")
            .replace("\"height\": 4", "\"height\": 30000"));
        assert!(e.contains("exceeds the limit"), "{e}");
        assert!(err(&GOOD.replace("\"width\": 8", "\"width\": -3")).contains("line"));
    }

    #[test]
    fn empty_scene_is_rejected() {
        let e = err(r#"{"width": 8, "height": 4, "triangles": []}"#);
        assert_eq!(e, "triangles: the scene has no triangles and no meshes");
        let e = err(r#"{"width": 8, "height": 4}"#);
        assert_eq!(e, "triangles: the scene has no triangles and no meshes");
    }

    #[test]
    fn degenerate_triangle_is_rejected() {
        let e = err(&GOOD.replace("[0, 4, 0]", "[16, 0, 0]"));
        assert!(e.starts_with("triangles[0]: degenerate"), "{e}");
    }

    #[test]
    fn bad_colours_are_rejected() {
        assert!(err(&GOOD.replace("[1, 0.5, 0]", "[1, -0.5, 0]")).contains("negative"));
        assert!(err(&GOOD.replace("\"colors\": null", "\"colors\": [[1,1,1]]")).contains("line"));
    }

    const MESHES: &str = r#"{"width": 8, "height": 4,
        "camera": {"type": "perspective", "eye": [0,0,5], "target": [0,0,0], "up": [0,1,0], "fov_y_deg": 40},
        "meshes": [{"path": "a.obj"},
                   {"path": "b.glb", "color": [1, 0, 0],
                    "transform": {"translate": [1, 2, 3], "rotate_deg": [0, 0, 90], "scale": [2, 2, 2]}},
                   {"path": "c.gltf", "transform": [[1,0,0,5],[0,1,0,6],[0,0,1,7],[0,0,0,1]]}]}"#;

    #[test]
    fn meshes_parse_but_the_core_does_not_read_them() {
        let desc = SceneDesc::from_json(MESHES).unwrap();
        assert_eq!(desc.meshes.len(), 3);
        assert!(desc.triangles.is_empty());
        let e = desc.validate().unwrap_err().to_string();
        assert!(
            e.starts_with("meshes: mesh files must be read by a loader"),
            "{e}"
        );
        // The loader found no triangles in them.
        let e = desc.validate_with(Vec::new()).unwrap_err().to_string();
        assert_eq!(e, "meshes: the meshes hold no triangles");
        let again = SceneDesc::from_json(&desc.to_json()).unwrap();
        assert_eq!(desc, again);
    }

    #[test]
    fn mesh_transforms_map_points_as_documented() {
        let desc = SceneDesc::from_json(MESHES).unwrap();
        assert_eq!(desc.meshes[0].matrix(0).unwrap(), DMat4::IDENTITY);
        // Scale 2, then 90° about z (x → y), then translate (1, 2, 3): (1, 0, 0) → (1, 4, 3).
        let p = desc.meshes[1].matrix(1).unwrap().transform_point3(DVec3::X);
        assert!((p - DVec3::new(1.0, 4.0, 3.0)).length() < 1e-12, "{p}");
        assert_eq!(
            desc.meshes[1].color_override(1).unwrap(),
            Some(DVec3::new(1.0, 0.0, 0.0))
        );
        // Row-major: the translation is the last column.
        let q = desc.meshes[2]
            .matrix(2)
            .unwrap()
            .transform_point3(DVec3::ONE);
        assert_eq!(q, DVec3::new(6.0, 7.0, 8.0));
    }

    #[test]
    fn bad_mesh_descriptions_are_named() {
        let mut desc = SceneDesc::from_json(MESHES).unwrap();
        desc.meshes[2].transform = Some(TransformDesc::Matrix([[0.0; 4]; 4]));
        let e = desc.meshes[2].matrix(2).unwrap_err().to_string();
        assert!(e.starts_with("meshes[2].transform: the last row"), "{e}");
        let mut singular = [[0.0; 4]; 4];
        singular[3][3] = 1.0;
        desc.meshes[2].transform = Some(TransformDesc::Matrix(singular));
        let e = desc.meshes[2].matrix(2).unwrap_err().to_string();
        assert!(e.contains("singular"), "{e}");
        desc.meshes[1].color = Some([f64::NAN, 0.0, 0.0]);
        assert!(desc.meshes[1].color_override(1).is_err());
        let e = SceneDesc::from_json(&MESHES.replace("\"path\": \"a.obj\"", "\"paht\": 1"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `paht`"), "{e}");
        // A mesh triangle in a pixel-space scene is refused.
        let mut px = desc.clone();
        px.camera = None;
        px.meshes[1].color = None;
        let t = Triangle {
            v_end: None,
            v: [DVec3::ZERO, DVec3::X, DVec3::Y],
            colors: [DVec3::ONE; 3],
            tex: None,
        };
        let e = px.validate_with(vec![t]).unwrap_err().to_string();
        assert_eq!(e, "camera: meshes are in world space and need a camera");
    }

    #[test]
    fn json_round_trip() {
        let desc: SceneDesc = serde_json::from_str(GOOD).unwrap();
        let again: SceneDesc = serde_json::from_str(&desc.to_json()).unwrap();
        assert_eq!(desc, again);
    }
}
