//! The options several commands share (a built-in's shape, the image size, the view, the
//! filter) and the scene loader they feed.

use clap::Args;
use linesample::builtin;
use linesample::filter::{FilterKind, FilterSpec};
use linesample::Scene;
use linesample_mesh::source::{self, BuiltinShape, LoadOptions, Shade};
use linesample_mesh::view::{CameraRequest, Kind};
use linesample_mesh::view_preset::ViewPreset;

/// Options that shape a built-in scene.
#[derive(Args, Clone, Default)]
pub struct BuiltinArgs {
    /// Rotation or edge direction in degrees, from +x towards +y (clockwise on screen);
    /// default 0.
    #[arg(long, allow_negative_numbers = true)]
    pub angle: Option<f64>,
    /// Sub-pixel shift in pixels: of the edge along its normal (edge), along x (comb, slide), along
    /// (1, 1) (starburst, spin, checker, tiles, random, deep, swap); default 0.
    #[arg(long, allow_negative_numbers = true)]
    pub offset: Option<f64>,
    /// Spikes (starburst, spin), teeth (comb, slide), square size in pixels (checker), cell size in pixels
    /// (tiles) or triangles (random, deep); at least 1 (tiles: 2).
    #[arg(long)]
    pub count: Option<u32>,
}

/// The image size of a scene that is loaded (render, compare).
#[derive(Args, Clone, Default)]
pub struct SizeArgs {
    /// Image width in pixels. A built-in is generated at this size; a JSON scene in pixel
    /// space keeps its vertices where they are, so a smaller width crops it and a larger
    /// one shows more of the plane (to enlarge the picture, use --scale); under a camera the
    /// view keeps its vertical extent.
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (as --width).
    #[arg(long)]
    pub height: Option<u32>,
    /// Resize the image by this factor, content and all, after --width/--height: pixel-space
    /// vertices follow the frame (--scale 2 renders a scene at twice its resolution), a
    /// camera keeps its view. Sides are rounded to whole pixels.
    #[arg(long)]
    pub scale: Option<f64>,
}

/// Camera and shading options for world-space scenes (JSON with a camera or meshes, and
/// mesh files).
#[derive(Args, Clone, Default)]
pub struct ViewArgs {
    /// Projection (default: the scene's, else perspective).
    #[arg(long, value_parser = ["perspective", "orthographic"])]
    pub camera: Option<String>,
    /// A named view, framed: `front` (from +Z, or −Y for STL), `back`, `left`, `right`,
    /// `top`, `bottom`, or `iso` (above front-right, the three-quarter view that a mesh
    /// without a camera gets by default). Up is +Y, or +Z for STL; replaces the file's camera.
    #[arg(long, value_parser = ViewPreset::parse, conflicts_with = "eye")]
    pub view: Option<ViewPreset>,
    /// Eye position, `x,y,z` (default: the scene's; without one, framed with --fit).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub eye: Option<[f64; 3]>,
    /// Point looked at, `x,y,z` (default: the scene's, else the centre of its bounds).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub target: Option<[f64; 3]>,
    /// Up direction, `x,y,z` (default: the scene's, else 0,1,0).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub up: Option<[f64; 3]>,
    /// Vertical field of view in degrees (perspective; default: the scene's, else 45).
    #[arg(long)]
    pub fov: Option<f64>,
    /// Frame the whole scene (its bounding sphere, with a 10% margin), keeping the view
    /// direction.
    #[arg(long)]
    pub fit: bool,
    /// Shading: `headlight` multiplies each vertex colour by a Lambert term for a distant
    /// light behind the eye, raised and to the left of the view axis by about 27° (so that
    /// faces at one angle to the eye still differ), smooth, from the file's vertex normals
    /// or normals computed with a 30° crease angle; flat faces shade evenly. Uncoloured
    /// meshes show their shape.
    #[arg(long, value_parser = ["none", "headlight"], default_value = "none")]
    pub shade: String,
    /// Drop back faces (counter-clockwise is front, as in OBJ and glTF).
    #[arg(long)]
    pub cull: bool,
}

pub fn parse_vec3(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| {
            x.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{x}' is not a number"))
        })
        .collect::<Result<_, _>>()?;
    match v[..] {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok([x, y, z]),
        _ => Err(format!("expected three finite numbers x,y,z, got '{s}'")),
    }
}

impl ViewArgs {
    pub fn request(&self) -> CameraRequest {
        CameraRequest {
            kind: self.camera.as_deref().map(|k| match k {
                "orthographic" => Kind::Orthographic,
                _ => Kind::Perspective,
            }),
            eye: self.eye,
            target: self.target,
            up: self.up,
            fov_y_deg: self.fov,
            fit: self.fit,
            preset: self.view,
        }
    }

    /// The shading asked for. `shade` is "none" from the command line and empty from
    /// `Default`; only a real shading request counts.
    pub fn shade(&self) -> Shade {
        if self.shade == "headlight" {
            Shade::Headlight
        } else {
            Shade::None
        }
    }
}

impl BuiltinArgs {
    pub fn shape(&self) -> BuiltinShape {
        BuiltinShape {
            angle: self.angle.unwrap_or(0.0),
            offset: self.offset.unwrap_or(0.0),
            count: self.count,
        }
    }

    /// Says once on stderr which of the given options do nothing to `spec`: all of them for
    /// a file, those the built-in does not read for a built-in.
    pub fn note_unused(&self, spec: &str) {
        let given = [
            ("--angle", self.angle.is_some()),
            ("--offset", self.offset.is_some()),
            ("--count", self.count.is_some()),
        ];
        let reads = match spec.strip_prefix("builtin:").map(builtin::shaping) {
            Some(Some(s)) => [s.angle, s.offset, s.count],
            Some(None) => return, // an unknown name is an error of its own
            None => [false; 3],
        };
        let unused: Vec<&str> = given
            .iter()
            .zip(reads)
            .filter(|((_, g), r)| *g && !r)
            .map(|((name, _), _)| *name)
            .collect();
        if !unused.is_empty() {
            let one = unused.len() == 1;
            let what = if spec.starts_with("builtin:") {
                format!("{} not shape {spec}", if one { "does" } else { "do" })
            } else {
                format!(
                    "{} built-in scenes only",
                    if one { "shapes" } else { "shape" }
                )
            };
            eprintln!("note: {} {what}; ignored", unused.join(", "));
        }
    }
}

/// Filter selection, shared by every command that filters.
#[derive(Args, Clone)]
pub struct FilterArgs {
    /// Filter: gaussian (the paper's: sigma 0.5, radius 1), box, tent, mitchell.
    #[arg(long, default_value = "gaussian", value_parser = ["gaussian", "box", "tent", "mitchell"])]
    pub filter: String,
    /// Gaussian standard deviation in pixels (gaussian only).
    #[arg(long, allow_negative_numbers = true)]
    pub sigma: Option<f64>,
    /// Filter radius in pixels (default: gaussian 1, box 0.5, tent 1, mitchell 2).
    #[arg(long, allow_negative_numbers = true)]
    pub radius: Option<f64>,
}

impl FilterArgs {
    /// The filter these arguments select, with its parameters validated.
    pub fn spec(&self) -> Result<FilterSpec, String> {
        let kind: FilterKind = self.filter.parse().map_err(|e| format!("--filter: {e}"))?;
        FilterSpec::checked(kind, self.sigma, self.radius).map_err(|e| format!("filter: {e}"))
    }
}

/// Loads `builtin:NAME`, a JSON scene or a mesh file, applying size, camera and shading
/// options ([`linesample_mesh::source`]). Loader warnings go to stderr.
pub fn load_scene(
    spec: &str,
    size: &SizeArgs,
    shape: &BuiltinArgs,
    view: &ViewArgs,
) -> Result<Scene, String> {
    shape.note_unused(spec);
    let options = LoadOptions {
        width: size.width,
        height: size.height,
        scale: size.scale,
        builtin: shape.shape(),
        view: view.request(),
        cull: view.cull,
        shade: view.shade(),
    };
    source::load_with(spec, &options, |w| eprintln!("warning: {w}")).map_err(|e| e.to_string())
}
