//! The scene model and its JSON format (`docs/scene-format.md`, `docs/scene.schema.json`).
//!
//! [`SceneDesc`] is the serde image of the file, as written; [`Scene`] is a validated scene
//! that cannot hold bad values (finite coordinates, non-degenerate triangles, a sane image
//! size). Parsing and validation errors name the place: a JSON line and column, or a field
//! path such as `triangles[3].v[1]`.

use crate::camera::{Camera, CameraDesc};
use glam::DVec3;
use serde::{Deserialize, Serialize};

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
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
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
    /// The triangles.
    pub triangles: Vec<TriangleDesc>,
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
}

impl Triangle {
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
}

/// A scene that could not be read or is invalid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The text is not valid JSON for the scene format.
    #[error("line {line}, column {column}: {message}")]
    Json {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde_json reported.
        message: String,
    },
    /// A field holds a bad value.
    #[error("{field}: {message}")]
    Invalid {
        /// Path of the field, e.g. `triangles[3].v[1]`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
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

fn check_color(field: &str, c: [f64; 3]) -> Result<DVec3, SceneError> {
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

/// Rejects triangles whose vertices are collinear (zero area, nothing to render) to within
/// a relative `1e-12` of the longest edge squared: those are mistakes in a hand-written scene.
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
    let area2 = (v[1] - v[0]).cross(v[2] - v[0]).length();
    let longest = [(v[1] - v[0]), (v[2] - v[1]), (v[0] - v[2])]
        .iter()
        .map(|e| e.length_squared())
        .fold(0.0, f64::max);
    if area2 <= 1e-12 * longest || longest == 0.0 {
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
    Ok(Triangle { v, colors })
}

impl SceneDesc {
    /// Validates the description into a [`Scene`].
    pub fn validate(&self) -> Result<Scene, SceneError> {
        check_image_size(self.width, self.height)?;
        let background = check_color("background", self.background)?;
        if self.triangles.is_empty() {
            return Err(invalid("triangles", "the scene has no triangles"));
        }
        if self.triangles.len() > MAX_TRIANGLES {
            return Err(invalid(
                "triangles",
                format!(
                    "{} triangles exceeds the limit of {MAX_TRIANGLES}",
                    self.triangles.len()
                ),
            ));
        }
        let camera = match &self.camera {
            Some(c) => Some(c.validate(self.width, self.height)?),
            None => None,
        };
        if self.cull_backfaces && camera.is_none() {
            return Err(invalid(
                "cull_backfaces",
                "back-face culling needs a camera (pixel-space scenes render both windings)",
            ));
        }
        let triangles = self
            .triangles
            .iter()
            .enumerate()
            .map(|(i, t)| check_triangle(i, t))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Scene {
            width: self.width,
            height: self.height,
            background,
            camera,
            cull_backfaces: self.cull_backfaces,
            triangles,
        })
    }

    /// Pretty JSON text of this description.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene description always serializes")
    }
}

impl Scene {
    /// Parses and validates scene JSON text.
    pub fn from_json(text: &str) -> Result<Scene, SceneError> {
        let desc: SceneDesc = serde_json::from_str(text).map_err(|e| SceneError::Json {
            line: e.line(),
            column: e.column(),
            message: e
                .to_string()
                .split(" at line ")
                .next()
                .unwrap_or("")
                .to_string(),
        })?;
        desc.validate()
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
    fn parses_the_documented_example() {
        let s = Scene::from_json(GOOD).unwrap();
        assert_eq!((s.width, s.height), (8, 4));
        assert_eq!(s.triangles[0].colors[2], DVec3::new(1.0, 0.5, 0.0));
        assert!(s.triangles[0].is_flat());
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
        assert_eq!(e, "triangles: the scene has no triangles");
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

    #[test]
    fn json_round_trip() {
        let desc: SceneDesc = serde_json::from_str(GOOD).unwrap();
        let again: SceneDesc = serde_json::from_str(&desc.to_json()).unwrap();
        assert_eq!(desc, again);
    }
}
