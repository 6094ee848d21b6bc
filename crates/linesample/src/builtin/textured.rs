//! Built-in textured scenes. A [`SceneDesc`](crate::scene::SceneDesc) cannot hold texels, so
//! these are made as validated [`Scene`]s directly, their textures procedural
//! ([`Texture::new`]).

use super::BuiltinOptions;
use crate::error::BuiltinError;
use crate::scene::{check_image_size, Scene, TexCoords, Triangle};
use crate::texture::{Sampler, TexelFilter, Texture, Wrap};
use glam::{DVec2, DVec3};
use std::sync::Arc;

/// The textured built-ins: name and one-line description.
pub const TEXTURED_BUILTINS: [(&str, &str); 1] = [(
    "texture-checker",
    "two textured quads: a 1-texel checkerboard minified 8× (left) and an 8×8 one magnified 8× with a linear sampler (right), both turned by 7° + angle",
)];

/// Level-0 texels per pixel of the minified quad (the "minified eight times").
pub const MINIFICATION: f64 = 8.0;

/// Pixels per texel of the magnified quad.
pub const MAGNIFICATION: f64 = 8.0;

/// The turn of both textures against the pixel grid, in degrees, before `--angle`: an
/// unturned 1-texel checker minified by a whole factor puts every pixel centre on a texel
/// corner, which point sampling sees as one colour; turned, it sees moiré.
pub const TURN_DEG: f64 = 7.0;

/// Side of the minified checkerboard texture, in texels (it repeats beyond).
const MINIFIED_SIDE: u32 = 512;

/// Generates the textured built-in `name` (see [`TEXTURED_BUILTINS`]) at the size of `o`
/// (default 128 × 64), turned by `o.angle`.
pub fn generate_textured(name: &str, o: &BuiltinOptions) -> Result<Scene, BuiltinError> {
    if !o.angle.is_finite() {
        return Err(BuiltinError::NotFinite("angle"));
    }
    let (width, height) = (o.width.unwrap_or(128), o.height.unwrap_or(64));
    check_image_size(width, height).map_err(|e| BuiltinError::Size(e.to_string()))?;
    match name {
        "texture-checker" => Ok(texture_checker(width, height, o.angle)),
        _ => Err(super::unknown("scene", name, &TEXTURED_BUILTINS)),
    }
}

/// A checkerboard of `side × side` texels, `a` and `b` alternating, texel (0, 0) `a`.
pub fn checkerboard(side: u32, a: [f32; 3], b: [f32; 3], sampler: Sampler) -> Texture {
    let texels = (0..side)
        .flat_map(|j| (0..side).map(move |i| if (i + j) % 2 == 0 { a } else { b }))
        .collect();
    Texture::new(side, side, texels, sampler).expect("a checkerboard within the limits")
}

/// Two triangles covering the rectangle `[x0, x1] × [y0, y1]` (pixel space, depth 0),
/// textured with texture `texture`: `uv(x, y)` at each corner.
pub fn textured_quad(
    [x0, y0, x1, y1]: [f64; 4],
    texture: u32,
    uv: impl Fn(DVec2) -> DVec2,
) -> [Triangle; 2] {
    let corners = [
        DVec2::new(x0, y0),
        DVec2::new(x1, y0),
        DVec2::new(x1, y1),
        DVec2::new(x0, y1),
    ];
    let tri = |k: [usize; 3]| Triangle {
        v_end: None,
        v: k.map(|i| corners[i].extend(0.0)),
        colors: [DVec3::ONE; 3],
        tex: Some(TexCoords {
            texture,
            uv: k.map(|i| uv(corners[i])),
        }),
    };
    [tri([0, 1, 2]), tri([0, 2, 3])]
}

/// `builtin:texture-checker` (see [`TEXTURED_BUILTINS`]). The quads reach 2 px beyond the
/// image (past any filter's reach) so that their only visible edge is the seam between them.
fn texture_checker(width: u32, height: u32, angle: f64) -> Scene {
    let (w, h) = (f64::from(width), f64::from(height));
    let (sin, cos) = (TURN_DEG + angle).to_radians().sin_cos();
    let centre = DVec2::new(0.5 * w, 0.5 * h);
    // Texel coordinates turned about the image centre, at `scale` texels per pixel.
    let turned = move |p: DVec2, scale: f64| {
        let d = p - centre;
        DVec2::new(cos * d.x + sin * d.y, -sin * d.x + cos * d.y) * scale
    };
    let repeat = Sampler {
        wrap_u: Wrap::Repeat,
        wrap_v: Wrap::Repeat,
        mag: TexelFilter::Nearest,
    };
    let minified = checkerboard(MINIFIED_SIDE, [0.0; 3], [1.0; 3], repeat);
    let magnified = checkerboard(
        8,
        [0.9, 0.25, 0.05],
        [0.05, 0.2, 0.8],
        Sampler {
            mag: TexelFilter::Linear,
            ..repeat
        },
    );
    let n = f64::from(MINIFIED_SIDE);
    let mut triangles = Vec::with_capacity(4);
    triangles.extend(textured_quad([-2.0, -2.0, 0.5 * w, h + 2.0], 0, |p| {
        turned(p, MINIFICATION) / n
    }));
    triangles.extend(textured_quad([0.5 * w, -2.0, w + 2.0, h + 2.0], 1, |p| {
        turned(p, 1.0 / MAGNIFICATION) / 8.0
    }));
    Scene {
        width,
        height,
        background: DVec3::ZERO,
        camera: None,
        cull_backfaces: false,
        triangles,
        textures: vec![Arc::new(minified), Arc::new(magnified)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scene validates as a loader's would (texture indices and coordinates), has its
    /// size, and the two halves are the two textures; bad options are refused by name.
    #[test]
    fn the_texture_checker_is_a_valid_textured_scene() {
        let o = BuiltinOptions {
            width: Some(40),
            height: Some(20),
            ..Default::default()
        };
        let s = generate_textured("texture-checker", &o).unwrap();
        assert_eq!((s.width, s.height), (40, 20));
        assert_eq!(s.textures.len(), 2);
        assert_eq!(s.textures[0].size(), (MINIFIED_SIDE, MINIFIED_SIDE));
        let used: Vec<u32> = s.triangles.iter().map(|t| t.tex.unwrap().texture).collect();
        assert_eq!(used, [0, 0, 1, 1]);
        // 8 level-0 texels per pixel on the left, 1/8 on the right.
        let t = &s.triangles[0];
        let d = (t.tex.unwrap().uv[1] - t.tex.unwrap().uv[0]) * f64::from(MINIFIED_SIDE);
        let px = (t.v[1] - t.v[0]).length();
        assert!((d.length() / px - MINIFICATION).abs() < 1e-12);
        let default = generate_textured("texture-checker", &BuiltinOptions::default()).unwrap();
        assert_eq!((default.width, default.height), (128, 64));
        let e = generate_textured("nope", &o).unwrap_err().to_string();
        assert!(
            e.contains("unknown built-in scene 'nope'") && e.contains("texture-checker"),
            "{e}"
        );
        let bad = BuiltinOptions {
            angle: f64::NAN,
            ..o
        };
        assert!(matches!(
            generate_textured("texture-checker", &bad),
            Err(BuiltinError::NotFinite(_))
        ));
        let huge = BuiltinOptions {
            width: Some(1 << 30),
            ..o
        };
        assert!(matches!(
            generate_textured("texture-checker", &huge),
            Err(BuiltinError::Size(_))
        ));
    }
}
