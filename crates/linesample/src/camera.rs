//! Cameras: world space → view space → pixel space.
//!
//! View space is right-handed with the camera looking down `+z_view` (`z_view` = distance in
//! front of the eye along the view direction), `x_view` to the right and `y_view` up. Pixel
//! space has y down: `x_px = (x_ndc + 1)/2 · W`, `y_px = (1 − y_ndc)/2 · H`.
//!
//! Depth must be an affine function of pixel position so that it is linear along a line
//! sample (Jones & Perry §2, citing Blinn): for a perspective camera we use
//! `depth = 1 − near / z_view` (affine in `1/z_view`, hence in pixel space; 0 at the near plane,
//! → 1 at infinity), for an orthographic camera `depth = z_view`. Both are smaller for nearer
//! points.

use crate::error::SceneError;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Default distance of the near clipping plane for a perspective camera, in world units.
pub const DEFAULT_NEAR: f64 = 0.01;

/// A camera as written in a scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum CameraDesc {
    /// A pinhole camera with a vertical field of view.
    Perspective {
        /// Eye position.
        eye: [f64; 3],
        /// Point looked at.
        target: [f64; 3],
        /// Up hint (need not be orthogonal to the view direction).
        up: [f64; 3],
        /// Vertical field of view in degrees, in (0, 180).
        fov_y_deg: f64,
        /// Near clipping distance (default [`DEFAULT_NEAR`]).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        near: Option<f64>,
    },
    /// A parallel projection.
    Orthographic {
        /// Eye position (points behind it are clipped).
        eye: [f64; 3],
        /// Point looked at.
        target: [f64; 3],
        /// Up hint.
        up: [f64; 3],
        /// Height of the view in world units.
        height: f64,
    },
}

/// How view space maps to the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Projection {
    /// `tan(fov_y / 2)` and the near distance.
    Perspective {
        /// Tangent of half the vertical field of view.
        tan_half_fov: f64,
        /// Near clipping distance.
        near: f64,
    },
    /// Half the view height in world units.
    Orthographic {
        /// Half the view height.
        half_height: f64,
    },
}

/// A validated camera with an orthonormal basis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: DVec3,
    /// Unit view direction.
    pub forward: DVec3,
    /// Unit right vector.
    pub right: DVec3,
    /// Unit up vector, orthogonal to `forward` and `right`.
    pub up: DVec3,
    /// Projection.
    pub projection: Projection,
    /// Image width over height.
    pub aspect: f64,
    /// Image size in pixels.
    pub size: (u32, u32),
}

fn vec3(field: &str, v: [f64; 3]) -> Result<DVec3, SceneError> {
    if v.iter().any(|x| !x.is_finite()) {
        return Err(SceneError::Invalid {
            field: format!("camera.{field}"),
            message: format!("{v:?} is not finite"),
        });
    }
    Ok(DVec3::from_array(v))
}

fn bad(field: &str, message: impl Into<String>) -> SceneError {
    SceneError::Invalid {
        field: format!("camera.{field}"),
        message: message.into(),
    }
}

impl CameraDesc {
    /// Validates into a [`Camera`] for an image of the given size.
    pub fn validate(&self, width: u32, height: u32) -> Result<Camera, SceneError> {
        let (eye, target, up) = match self {
            CameraDesc::Perspective {
                eye, target, up, ..
            }
            | CameraDesc::Orthographic {
                eye, target, up, ..
            } => (eye, target, up),
        };
        let eye = vec3("eye", *eye)?;
        let target = vec3("target", *target)?;
        let up_hint = vec3("up", *up)?;
        let forward = (target - eye)
            .try_normalize()
            .ok_or_else(|| bad("target", "equals the eye"))?;
        let right = forward
            .cross(up_hint)
            .try_normalize()
            .ok_or_else(|| bad("up", "is zero or parallel to the view direction"))?;
        let up = right.cross(forward);
        let projection = match self {
            CameraDesc::Perspective {
                fov_y_deg, near, ..
            } => {
                if !(fov_y_deg.is_finite() && *fov_y_deg > 0.0 && *fov_y_deg < 180.0) {
                    return Err(bad(
                        "fov_y_deg",
                        format!("must be in (0, 180), got {fov_y_deg}"),
                    ));
                }
                let near = near.unwrap_or(DEFAULT_NEAR);
                if !(near.is_finite() && near > 0.0) {
                    return Err(bad("near", format!("must be positive, got {near}")));
                }
                Projection::Perspective {
                    tan_half_fov: (fov_y_deg.to_radians() / 2.0).tan(),
                    near,
                }
            }
            CameraDesc::Orthographic { height, .. } => {
                if !(height.is_finite() && *height > 0.0) {
                    return Err(bad("height", format!("must be positive, got {height}")));
                }
                Projection::Orthographic {
                    half_height: height / 2.0,
                }
            }
        };
        Ok(Camera {
            eye,
            forward,
            right,
            up,
            projection,
            aspect: width as f64 / height as f64,
            size: (width, height),
        })
    }
}

impl Camera {
    /// The same camera for another image size.
    pub fn resized(mut self, width: u32, height: u32) -> Camera {
        self.aspect = width as f64 / height as f64;
        self.size = (width, height);
        self
    }

    /// World → view space (`z` = distance along the view direction).
    pub fn to_view(&self, p: DVec3) -> DVec3 {
        let d = p - self.eye;
        DVec3::new(d.dot(self.right), d.dot(self.up), d.dot(self.forward))
    }

    /// View → world space, the inverse of [`Self::to_view`] (the basis is orthonormal).
    pub fn to_world(&self, v: DVec3) -> DVec3 {
        self.eye + self.right * v.x + self.up * v.y + self.forward * v.z
    }

    /// How much of view space's `x` and `y` the image spans per unit: `tan(fov_y/2)` at unit
    /// depth for a perspective camera, half the view height for an orthographic one. A view
    /// point `(x, y, z)` projects for this camera where `(x, y)·s'/s` does for another of
    /// the same kind, size and near plane with `s'` ([`Self::project`]).
    pub fn view_scale(&self) -> f64 {
        match self.projection {
            Projection::Perspective { tan_half_fov, .. } => tan_half_fov,
            Projection::Orthographic { half_height } => half_height,
        }
    }

    /// The smallest view-space `z` kept by clipping.
    pub fn near(&self) -> f64 {
        match self.projection {
            Projection::Perspective { near, .. } => near,
            Projection::Orthographic { .. } => 0.0,
        }
    }

    /// View space → `(x_px, y_px, depth)`. Only valid for `z ≥ near()` (after clipping).
    pub fn project(&self, v: DVec3) -> DVec3 {
        let (w, h) = (self.size.0 as f64, self.size.1 as f64);
        let (x_ndc, y_ndc, depth) = match self.projection {
            Projection::Perspective { tan_half_fov, near } => {
                let s = 1.0 / (v.z * tan_half_fov);
                (v.x * s / self.aspect, v.y * s, 1.0 - near / v.z)
            }
            Projection::Orthographic { half_height } => {
                (v.x / (half_height * self.aspect), v.y / half_height, v.z)
            }
        };
        DVec3::new((x_ndc + 1.0) * 0.5 * w, (1.0 - y_ndc) * 0.5 * h, depth)
    }
}
